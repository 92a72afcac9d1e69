/* test_units.c: the table of quantities the tables and figures share (units.h sb_quantity_of,
 * sb_quantity_header): the unit a value has in the files (the name's suffix: SI, or a design
 * key's own mm, deg, MPa), the stem a table's header names it by, the header "STEM [UNIT]" in
 * the display unit, and the figures' sb_plot_quantity_of reading the same row. The expected
 * units are stated here, independently of the table. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "sabot/plot.h"
#include "sabot/units.h"

static void expect(const char *name, const char *si, const char *stem, const char *header,
                   double factor)
{
    sb_quantity q;
    char h[256];
    sb_quantity_of(name, NULL, &q);
    sb_quantity_header(&q, h, sizeof h);
    if (strcmp(q.si_unit, si)) fail_msg("%s: file unit '%s', expected '%s'", name, q.si_unit, si);
    if (strcmp(q.stem, stem)) fail_msg("%s: stem '%s', expected '%s'", name, q.stem, stem);
    if (strcmp(h, header)) fail_msg("%s: header '%s', expected '%s'", name, h, header);
    assert_float_equal(q.factor, factor, 1e-12 * factor);
}

static void test_metrics_have_their_file_unit_and_display_header(void **state)
{
    (void)state;
    expect("contact_time_s", "s", "contact_time", "contact_time [ms]", 1e3);
    expect("separation_distance_m", "m", "separation_distance", "separation_distance [m]", 1.0);
    expect("min_contact_clearance_m", "m", "min_contact_clearance", "min_contact_clearance [mm]",
           1e3);
    expect("mass_kg", "kg", "mass", "mass [g]", 1e3);
    expect("Iyy_kg_m2", "kg m^2", "Iyy", "Iyy [kg mm²]", 1e6);
    expect("penetration_integral_m_s", "m s", "penetration_integral",
           "penetration_integral [mm ms]", 1e6);
    expect("groove_shear_MPa", "MPa", "groove_shear", "groove_shear [MPa]", 1.0);
    expect("setback_mps2", "m/s^2", "setback", "setback [km/s²]", 1e-3);
    expect("setback_g", "g", "setback_g", "setback_g [g]", 1.0); /* standard gravities */
    expect("strength_margin", "", "strength_margin", "strength_margin", 1.0);
    expect("approaching_at_end", "", "approaching_at_end", "approaching_at_end", 1.0);
    expect("dart_kick_angle_mrad", "mrad", "dart_kick_angle", "dart_kick_angle [mrad]", 1.0);
}

static void test_decorations_are_kept_in_the_stem(void **state)
{
    (void)state;
    expect("contact_time_s@cg", "s", "contact_time@cg", "contact_time@cg [ms]", 1e3);
    expect("petal2.contact_time_s", "s", "petal2.contact_time", "petal2.contact_time [ms]", 1e3);
    expect("dart_impulse_Ns.p95@heel", "N s", "dart_impulse.p95@heel",
           "dart_impulse.p95@heel [N s]", 1.0);
}

static void test_a_campaign_uncertainty_study_reads_in_N_s_and_as_a_probability(void **state)
{
    (void)state;
    expect("dart_impulse_mean_Ns", "N s", "dart_impulse_mean", "dart_impulse_mean [N s]", 1.0);
    expect("dart_impulse_p95_Ns", "N s", "dart_impulse_p95", "dart_impulse_p95 [N s]", 1.0);
    expect("contact_probability", "", "contact_probability", "contact_probability", 1.0);
    sb_quantity q;
    sb_quantity_of("contact_probability", NULL, &q);
    assert_string_equal(q.label, "probability of contact");
}

static void test_design_keys_lose_their_section_and_show_grams(void **state)
{
    (void)state;
    expect("geometry.scoop.position_mm", "mm", "geometry.scoop.position", "scoop.position [mm]",
           1.0);
    expect("geometry.scoop.angle_deg", "deg", "geometry.scoop.angle", "scoop.angle [deg]", 1.0);
    expect("mass.petal_mass_kg", "kg", "mass.petal_mass", "mass.petal_mass [g]", 1e3);
    expect("geometry.density_kg_m3", "kg/m^3", "geometry.density", "density [kg/m^3]", 1.0);
    expect("contact.damping_Ns_m", "N s/m", "contact.damping", "contact.damping [N s/m]", 1.0);
    expect("flight.p_inf_Pa", "Pa", "flight.p_inf", "flight.p_inf [Pa]", 1.0);
    expect("initial.q_degps", "deg/s", "initial.q", "initial.q [deg/s]", 1.0);
}

static void test_an_unknown_name_keeps_the_unit_given(void **state)
{
    (void)state;
    sb_quantity q;
    sb_quantity_of("roughness", "kg", &q);
    assert_string_equal(q.si_unit, "kg");
    assert_string_equal(q.unit, "kg");
    assert_string_equal(q.stem, "roughness");
    assert_float_equal(q.factor, 1.0, 0.0);
    sb_quantity_of("index", NULL, &q);
    assert_string_equal(q.si_unit, "");
}

/* The figures read the same row: label, unit and factor agree for every name asked here. */
static void test_figures_and_tables_share_one_row(void **state)
{
    (void)state;
    const char *names[] = {"contact_time_s", "mass_kg", "dart_impulse_Ns.mean@heel",
                           "min_clearance_after_separation_m", "strength_margin"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        sb_quantity a;
        sb_plot_quantity b;
        sb_quantity_of(names[i], NULL, &a);
        sb_plot_quantity_of(names[i], NULL, &b);
        assert_string_equal(a.label, b.label);
        assert_string_equal(a.unit, b.unit);
        assert_float_equal(a.factor, b.factor, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_metrics_have_their_file_unit_and_display_header),
        cmocka_unit_test(test_decorations_are_kept_in_the_stem),
        cmocka_unit_test(test_a_campaign_uncertainty_study_reads_in_N_s_and_as_a_probability),
        cmocka_unit_test(test_design_keys_lose_their_section_and_show_grams),
        cmocka_unit_test(test_an_unknown_name_keeps_the_unit_given),
        cmocka_unit_test(test_figures_and_tables_share_one_row),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
