/* test_plot_quantity.c: how the figures show a metric (plot.h sb_plot_quantity_of, _axis,
 * _pad): every run metric and discard output in the engineering unit a design review reads it
 * in (stated here, independently of the table), the factor from SI, the decorated names of the
 * objective's namespace (petalK., .mean / .sd / .p95, @CASE), the unit-suffix fallback, and the
 * axis range of a single value (never -1..1). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sabot/kernel.h"
#include "sabot/plot.h"
#include "sabot/robust.h"

/* The display unit and factor of each metric, as the brief for the figures gives them: times
 * in ms, distances flown in m, small lengths in mm, angles in deg, N s, N, m/s, MPa, margins
 * dimensionless. */
static const struct {
    const char *name, *unit;
    double factor;
} expected[] = {
    {"contact_time_s", "ms", 1e3},
    {"contact_distance_m", "m", 1.0},
    {"separation_distance_m", "m", 1.0},
    {"separation_time_s", "ms", 1e3},
    {"max_theta_deg", "deg", 1.0},
    {"max_theta_to_separation_deg", "deg", 1.0},
    {"final_downrange_m", "m", 1.0},
    {"axial_velocity_lost_mps", "m/s", 1.0},
    {"contact_impulse_Ns", "N s", 1.0},
    {"peak_contact_force_N", "N", 1.0},
    {"penetration_integral_m_s", "mm ms", 1e6},
    {"min_contact_clearance_m", "mm", 1e3},
    {"min_clearance_after_separation_m", "mm", 1e3},
    {"reapproach_distance_m", "m", 1.0},
    {"approaching_at_end", "", 1.0},
    {"mass_kg", "g", 1e3},
    {"Iyy_kg_m2", "kg mm²", 1e6},
    {"x_cg_m", "mm", 1e3},
    {"r_cg_m", "mm", 1e3},
    {"groove_shear_margin", "", 1.0},
    {"wall_stress_margin", "", 1.0},
    {"strength_margin", "", 1.0},
    {"strength_governing", "", 1.0},
    {"strength_station_m", "mm", 1e3},
    {"groove_shear_MPa", "MPa", 1.0},
    {"wall_stress_MPa", "MPa", 1.0},
    {"setback_mps2", "km/s²", 1e-3},
    {"setback_g", "g", 1.0},
    {"dart_impulse_Ns", "N s", 1.0},
    {"dart_impulse_az0_Ns", "N s", 1.0},
    {"dart_impulse_az90_Ns", "N s", 1.0},
    {"dart_impulse_azimuth_deg", "deg", 1.0},
    {"dart_contact_impulse_Ns", "N s", 1.0},
    {"dart_gap_impulse_Ns", "N s", 1.0},
    {"dart_asymmetry", "", 1.0},
    {"dart_peak_force_N", "N", 1.0},
    {"dart_peak_force_time_s", "ms", 1e3},
    {"dart_kick_mps", "m/s", 1.0},
    {"dart_kick_angle_mrad", "mrad", 1.0},
    {"sabot_contact_time_s", "ms", 1e3},
    {"sabot_separation_distance_m", "m", 1.0},
    {"sabot_strength_margin", "", 1.0},
};

static int expected_index(const char *name)
{
    for (size_t i = 0; i < sizeof expected / sizeof expected[0]; i++)
        if (!strcmp(expected[i].name, name)) return (int)i;
    return -1;
}

/* The metric's unit and factor are the expected ones; its label is words, not the name. */
static void check_listed(const char *name)
{
    int i = expected_index(name);
    if (i < 0) fail_msg("metric '%s' has no expected unit in this test: add it", name);
    sb_plot_quantity q;
    sb_plot_quantity_of(name, NULL, &q);
    if (strcmp(q.unit, expected[i].unit))
        fail_msg("%s: unit '%s', expected '%s'", name, q.unit, expected[i].unit);
    assert_float_equal(q.factor, expected[i].factor, 1e-12 * expected[i].factor);
    if (!strchr(q.label, ' ') && strlen(q.label) < 6)
        fail_msg("%s: label '%s' is not words", name, q.label);
    if (!strcmp(q.label, name)) fail_msg("%s: labelled with its name", name);
    assert_true(q.min_span > 0.0);
}

static void test_every_run_metric_has_its_engineering_unit(void **state)
{
    (void)state;
    for (const char *const *m = sb_metric_names(); *m; m++)
        check_listed(*m);
}

static void test_every_discard_output_has_its_engineering_unit(void **state)
{
    (void)state;
    char **names = sb_discard_metric_names(0); /* the dart's and the sabot's, no petals */
    assert_non_null(names);
    for (size_t i = 0; names[i]; i++)
        check_listed(names[i]);
    sb_discard_metric_names_free(names);
}

static void test_axis_labels_read_label_and_unit(void **state)
{
    (void)state;
    sb_plot_quantity q;
    char buf[256];
    sb_plot_quantity_of("contact_time_s", "s", &q);
    sb_plot_quantity_axis(&q, buf, sizeof buf);
    assert_string_equal(buf, "contact time (ms)");
    sb_plot_quantity_of("separation_distance_m", "m", &q);
    sb_plot_quantity_axis(&q, buf, sizeof buf);
    assert_string_equal(buf, "separation distance (m)");
    sb_plot_quantity_of("strength_margin", "", &q);
    sb_plot_quantity_axis(&q, buf, sizeof buf);
    assert_string_equal(buf, "strength margin (-)");
    sb_plot_quantity_of("max_theta_to_separation_deg", "deg", &q);
    sb_plot_quantity_axis(&q, buf, sizeof buf);
    assert_string_equal(buf, "pitch reached at separation (deg)");
}

static void test_decorated_names_keep_the_base_unit(void **state)
{
    (void)state;
    sb_plot_quantity q;
    sb_plot_quantity_of("dart_impulse_Ns.mean", "N s", &q);
    assert_string_equal(q.label, "mean dart lateral impulse");
    assert_string_equal(q.unit, "N s");
    sb_plot_quantity_of("dart_peak_force_N.p95@heel", "N", &q);
    assert_string_equal(q.label, "95th percentile of dart peak lateral force, case heel");
    assert_string_equal(q.unit, "N");
    sb_plot_quantity_of("dart_kick_mps.mean_plus_k_sigma", "m/s", &q);
    assert_string_equal(q.label, "mean + k s.d. of dart lateral kick");
    sb_plot_quantity_of("petal2.contact_time_s", "s", &q);
    assert_string_equal(q.label, "petal 2 contact time");
    assert_string_equal(q.unit, "ms");
    assert_float_equal(q.factor, 1e3, 1e-9);
    sb_plot_quantity_of("contact_time_s@mach3", "s", &q);
    assert_string_equal(q.label, "contact time, case mach3");
    sb_plot_quantity_of("petal3.min_clearance_after_separation_m.sd", "m", &q);
    assert_string_equal(q.label, "s.d. of petal 3 minimum clearance after separation");
    assert_string_equal(q.unit, "mm");
    assert_true(q.nonnegative); /* a standard deviation, whatever the output */
}

static void test_unlisted_names_fall_back_on_their_unit_suffix(void **state)
{
    (void)state;
    sb_plot_quantity q;
    sb_plot_quantity_of("gap_flow_time_s", "s", &q);
    assert_string_equal(q.label, "gap flow time");
    assert_string_equal(q.unit, "ms");
    assert_float_equal(q.factor, 1e3, 1e-9);
    sb_plot_quantity_of("nose_load_N", NULL, &q);
    assert_string_equal(q.label, "nose load");
    assert_string_equal(q.unit, "N");
    sb_plot_quantity_of("roughness", "kg", &q); /* no suffix: the files' unit, as written */
    assert_string_equal(q.label, "roughness");
    assert_string_equal(q.unit, "kg");
    assert_float_equal(q.factor, 1.0, 0.0);
    sb_plot_quantity_of("index", NULL, &q);
    assert_string_equal(q.unit, "");
}

static void test_a_single_value_gets_ten_percent_or_the_smallest_span(void **state)
{
    (void)state;
    sb_plot_quantity q;
    sb_plot_quantity_of("separation_distance_m", "m", &q);
    double lo = 0.4, hi = 0.4;
    sb_plot_quantity_pad(&q, &lo, &hi, 0.07);
    assert_float_equal(lo, 0.36, 1e-12);
    assert_float_equal(hi, 0.44, 1e-12);
    /* contact time 0 ms: not -1..1, and at most 5 % of the span below zero */
    sb_plot_quantity_of("contact_time_s", "s", &q);
    lo = hi = 0.0;
    sb_plot_quantity_pad(&q, &lo, &hi, 0.07);
    assert_float_equal(hi - lo, q.min_span, 1e-12);
    assert_float_equal(lo, -0.05 * q.min_span, 1e-12);
    assert_true(hi < 1.0);
    /* a margin may be negative: centred */
    sb_plot_quantity_of("strength_margin", "", &q);
    lo = hi = 0.0;
    sb_plot_quantity_pad(&q, &lo, &hi, 0.07);
    assert_float_equal(lo, -0.5 * q.min_span, 1e-12);
    assert_float_equal(hi, 0.5 * q.min_span, 1e-12);
    /* rounding noise is a single value too */
    lo = 2.0, hi = 2.0 + 1e-13;
    sb_plot_quantity_pad(&q, &lo, &hi, 0.07);
    assert_float_equal(hi - lo, 0.4, 1e-9);
}

static void test_a_span_is_padded_by_its_fraction(void **state)
{
    (void)state;
    sb_plot_quantity q;
    sb_plot_quantity_of("peak_contact_force_N", "N", &q);
    double lo = 430.0, hi = 8500.0;
    sb_plot_quantity_pad(&q, &lo, &hi, 0.1);
    assert_float_equal(lo, 430.0 - 807.0, 1e-9);
    assert_float_equal(hi, 8500.0 + 807.0, 1e-9);
    lo = NAN, hi = 1.0;
    sb_plot_quantity_pad(&q, &lo, &hi, 0.1);
    assert_float_equal(lo, 0.0, 0.0);
    assert_float_equal(hi, q.min_span, 0.0);
}

/* Numbers in titles: significant digits in plain decimals, the rounding carried. */
static void test_title_numbers_are_plain_decimals(void **state)
{
    (void)state;
    static const struct {
        double v;
        int sig;
        const char *text;
    } cases[] = {
        {1100.0, 3, "1100"}, {1.1e3, 2, "1100"},        {0.0118, 3, "0.0118"},
        {9.96, 2, "10"},     {-0.00042, 2, "-0.00042"}, {0.0, 3, "0"},
        {2.97, 3, "2.97"},   {75534.09, 3, "75534"},    {1.0, 3, "1.00"},
        {-0.0, 2, "0"},
    };
    char buf[64];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sb_plot_format(buf, sizeof buf, cases[i].v, cases[i].sig);
        assert_string_equal(buf, cases[i].text);
        assert_null(strchr(buf, 'e'));
    }
    sb_plot_quantity q;
    sb_plot_quantity_of("mass_kg", NULL, &q); /* the "mass 1.1e+03 g" */
    sb_plot_quantity_text(&q, 1.1, 3, buf, sizeof buf);
    assert_string_equal(buf, "1100 g");
    sb_plot_quantity_of("Iyy_kg_m2", NULL, &q);
    sb_plot_quantity_text(&q, 1.92e-6, 3, buf, sizeof buf);
    assert_string_equal(buf, "1.92 kg mm²");
    sb_plot_quantity_of("strength_margin", NULL, &q);
    sb_plot_quantity_text(&q, 0.186, 3, buf, sizeof buf);
    assert_string_equal(buf, "0.186");
}

/* Ticks: 1, 2 or 5 x 10^k, about five over the span, labels with the step's decimals and no
 * exponent (the "(x10^-2) ms" axis: contact times of 0.2 to 0.35 ms). */
static void test_ticks_are_round_steps_labelled_plainly(void **state)
{
    (void)state;
    static const struct {
        double span, step;
        int decimals;
    } steps[] = {
        {0.35, 0.05, 2},   {6.0, 1.0, 0},     {190.0, 50.0, 0}, {0.011, 0.002, 3},
        {540.0, 100.0, 0}, {2.5e-5, 5e-6, 6}, {1.0, 0.2, 1},
    };
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++) {
        assert_float_equal(sb_plot_tick_step(steps[i].span), steps[i].step, 1e-12 * steps[i].step);
        assert_int_equal(sb_plot_tick_decimals(steps[i].step), steps[i].decimals);
    }
    assert_float_equal(sb_plot_tick_step(0.0), 1.0, 0.0);
    assert_float_equal(sb_plot_tick_step(NAN), 1.0, 0.0);
    char buf[32];
    sb_plot_tick_text(0.30000000000000004, 0.05, buf, sizeof buf);
    assert_string_equal(buf, "0.30");
    sb_plot_tick_text(-1e-17, 0.05, buf, sizeof buf); /* never "-0.00" */
    assert_string_equal(buf, "0.00");
    sb_plot_tick_text(0.002, 0.002, buf, sizeof buf);
    assert_string_equal(buf, "0.002");
    sb_plot_tick_text(-1500.0, 500.0, buf, sizeof buf);
    assert_string_equal(buf, "-1500");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_run_metric_has_its_engineering_unit),
        cmocka_unit_test(test_every_discard_output_has_its_engineering_unit),
        cmocka_unit_test(test_axis_labels_read_label_and_unit),
        cmocka_unit_test(test_decorated_names_keep_the_base_unit),
        cmocka_unit_test(test_unlisted_names_fall_back_on_their_unit_suffix),
        cmocka_unit_test(test_a_single_value_gets_ten_percent_or_the_smallest_span),
        cmocka_unit_test(test_a_span_is_padded_by_its_fraction),
        cmocka_unit_test(test_title_numbers_are_plain_decimals),
        cmocka_unit_test(test_ticks_are_round_steps_labelled_plainly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
