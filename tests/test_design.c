/* test_design.c: design files (design.h): the shipped designs load to the reference values of
 * docs/model.md s11 in SI, the defaults, the write/load round trip is bit-identical, get/set by key
 * path, the flight condition by velocity (written back as the Mach number), and a catalogue of
 * bad inputs each reported at its exact FILE:LINE:COL with its field. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "sabot/design.h"
#include "sabot/units.h"

/* Tolerance on SI values from the shipped files: they are exact decimal conversions, so a few
 * ulps at most. */
#define TOL 1e-15

static char err[1024];

static const char *source_dir(void)
{
    const char *s = getenv("SABOT_SOURCE_DIR");
    return s && *s ? s : ".";
}

static void load_shipped(const char *name, sb_design *d)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/designs/%s.yaml", source_dir(), name);
    int rc = sb_design_load(path, d, err, sizeof err);
    if (rc != SB_OK) fail_msg("%s: %s", path, err);
    assert_string_equal(d->source, path);
}

static void assert_near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol)) fail_msg("got %.17g, want %.17g (tol %g)", got, want, tol);
}

/* Bitwise equality of doubles (so -0 != 0 and NaN == NaN with the same payload). */
static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

#define EXPECT_SAME(field)                                                                         \
    do {                                                                                           \
        if (!same_bits((double)a->field, (double)b->field))                                        \
            fail_msg("%s: %.17g != %.17g", #field, (double)a->field, (double)b->field);            \
    } while (0)

/* Every field of sb_design but source, listed here independently of design.c's key table. */
static void assert_same_design(const sb_design *a, const sb_design *b)
{
    assert_string_equal(a->name, b->name);
    EXPECT_SAME(geom.r_p);
    EXPECT_SAME(geom.R_b);
    EXPECT_SAME(geom.L);
    EXPECT_SAME(geom.sector);
    EXPECT_SAME(geom.density);
    EXPECT_SAME(geom.leading_edge);
    EXPECT_SAME(geom.xi_ls);
    EXPECT_SAME(geom.r_s);
    EXPECT_SAME(geom.delta_s);
    EXPECT_SAME(geom.chamfer_angle);
    EXPECT_SAME(geom.chamfer_side);
    EXPECT_SAME(geom.chamfer_height);
    EXPECT_SAME(geom.web_fraction);
    EXPECT_SAME(geom.has_cavity);
    EXPECT_SAME(geom.xi_c);
    EXPECT_SAME(geom.cav_l);
    EXPECT_SAME(geom.cav_h);
    EXPECT_SAME(geom.cav_pressurised);
    EXPECT_SAME(mass.petal_mass);
    EXPECT_SAME(mass.has_explicit);
    EXPECT_SAME(mass.mass);
    EXPECT_SAME(mass.xi_cg);
    EXPECT_SAME(mass.r_cg);
    EXPECT_SAME(mass.Iyy);
    EXPECT_SAME(flight.mach);
    EXPECT_SAME(flight.p_inf);
    EXPECT_SAME(flight.T_inf);
    EXPECT_SAME(flight.gamma);
    EXPECT_SAME(flight.R_gas);
    EXPECT_SAME(model.windward);
    EXPECT_SAME(model.venting);
    EXPECT_SAME(model.eta);
    EXPECT_SAME(model.expansion);
    EXPECT_SAME(model.max_cells);
    EXPECT_SAME(model.gap_threshold);
    EXPECT_SAME(contact.stiffness);
    EXPECT_SAME(contact.damping);
    EXPECT_SAME(init.u);
    EXPECT_SAME(init.w);
    EXPECT_SAME(init.q);
    EXPECT_SAME(launch.has_launch);
    EXPECT_SAME(launch.p_b);
    EXPECT_SAME(launch.m_d);
    EXPECT_SAME(launch.sigma_y);
    EXPECT_SAME(launch.SF);
    EXPECT_SAME(launch.xi_g0);
    EXPECT_SAME(launch.xi_g1);
    EXPECT_SAME(launch.f_e);
    EXPECT_SAME(launch.l_intro);
    EXPECT_SAME(launch.n);
    EXPECT_SAME(run.mode);
    EXPECT_SAME(run.integrator);
    EXPECT_SAME(run.until_downrange);
    EXPECT_SAME(run.separation_clearance);
    EXPECT_SAME(run.rtol);
    EXPECT_SAME(run.atol_length);
    EXPECT_SAME(run.rk4_step);
    EXPECT_SAME(run.output_interval);
    if (a->run.max_steps != b->run.max_steps)
        fail_msg("run.max_steps: %ld != %ld", a->run.max_steps, b->run.max_steps);
}

/* Writes d into memory and loads it back. */
static void round_trip(const sb_design *d, sb_design *back)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    assert_int_equal(sb_design_write(d, f, err, sizeof err), SB_OK);
    fclose(f);
    int rc = sb_design_load_string(buf, "written.yaml", back, err, sizeof err);
    if (rc != SB_OK) fail_msg("reloading the written design failed: %s\n%s", err, buf);
    free(buf);
}

/* The run settings every shipped design uses (the defaults, until_downrange 6 m). */
static void assert_default_run(const sb_design *d)
{
    assert_int_equal(d->run.mode, SB_MODE_CG);
    assert_int_equal(d->run.integrator, SB_INTEGRATOR_CVODE);
    assert_near(d->run.until_downrange, 6.0, 0);
    assert_near(d->run.separation_clearance, 1e-3, TOL);
    assert_near(d->flight.gamma, 1.4, 0);
    assert_near(d->flight.R_gas, 287.05, 0);
    assert_int_equal(d->model.windward, SB_WINDWARD_SHOCK_TRAIN);
    assert_int_equal(d->model.venting, SB_VENT_LATERAL);
    assert_near(d->model.eta, 1.0, 0);
    assert_int_equal(d->model.expansion, 0);
    assert_int_equal(d->mass.has_explicit, 0);
    assert_near(d->mass.petal_mass, 0.0, 0);
}

/* r_p 4, R_b 12.5, L 45 mm, 120 deg, aluminium, scoop at 35 deg, Mach 3 at sea level (the
 * reference designs of docs/model.md). */
static void assert_reference_mach3(const sb_design *d)
{
    assert_near(d->geom.r_p, 4.0e-3, TOL);
    assert_near(d->geom.R_b, 12.5e-3, TOL);
    assert_near(d->geom.L, 45e-3, TOL);
    assert_near(d->geom.sector, 120 * SB_RAD_PER_DEG, TOL);
    assert_near(d->geom.density, 2800, 0);
    assert_near(d->geom.delta_s, 35 * SB_RAD_PER_DEG, TOL);
    assert_near(d->flight.mach, 3.0, 0);
    assert_near(d->flight.p_inf, 101325, 0);
    assert_near(d->flight.T_inf, 288.15, 0);
    assert_default_run(d);
}

static void test_conventional_loads_reference_values_in_si(void **state)
{
    (void)state;
    sb_design d;
    load_shipped("conventional", &d);
    assert_string_equal(d.name, "conventional");
    assert_reference_mach3(&d);
    assert_int_equal(d.geom.leading_edge, SB_LE_BLUNT);
    assert_near(d.geom.xi_ls, 0.0, 0);
    assert_near(d.geom.r_s, 9.0e-3, TOL);
    assert_int_equal(d.geom.has_cavity, 0);
    assert_near(d.geom.chamfer_height, 3.5e-3, TOL); /* default: full ring height */
}

static void test_lift_loads_ring_values_in_si(void **state)
{
    (void)state;
    sb_design d;
    load_shipped("lift", &d);
    assert_string_equal(d.name, "lift");
    assert_reference_mach3(&d);
    assert_int_equal(d.geom.leading_edge, SB_LE_RING);
    assert_near(d.geom.xi_ls, 12e-3, TOL);
    assert_near(d.geom.r_s, 11.0e-3, TOL);
    assert_near(d.geom.chamfer_angle, 25 * SB_RAD_PER_DEG, TOL);
    assert_int_equal(d.geom.chamfer_side, SB_CHAMFER_OUTER);
    assert_near(d.geom.chamfer_height, 1.5e-3, TOL); /* the full ring height R_b - r_s */
    assert_near(d.geom.web_fraction, 0.2, 0);
    assert_int_equal(d.geom.has_cavity, 0);
}

static void test_lift_hole_loads_cavity_values_in_si(void **state)
{
    (void)state;
    sb_design d;
    load_shipped("lift-hole", &d);
    assert_string_equal(d.name, "lift-hole");
    assert_reference_mach3(&d);
    assert_int_equal(d.geom.leading_edge, SB_LE_RING);
    assert_near(d.geom.xi_ls, 12e-3, TOL);
    assert_near(d.geom.r_s, 11.0e-3, TOL);
    assert_near(d.geom.web_fraction, 0.2, 0);
    assert_int_equal(d.geom.has_cavity, 1);
    assert_near(d.geom.xi_c, 22.2e-3, TOL);
    assert_near(d.geom.cav_l, 8e-3, TOL);
    assert_near(d.geom.cav_h, 3e-3, TOL);
    assert_int_equal(d.geom.cav_pressurised, 1);
}

static void test_hvp016_loads_scaled_geometry_at_mach_7_5(void **state)
{
    (void)state;
    sb_design d;
    load_shipped("hvp016", &d);
    assert_string_equal(d.name, "hvp016");
    /* The conventional reference x1.2 (30 mm bore). */
    assert_near(d.geom.r_p, 1.2 * 4.0e-3, TOL);
    assert_near(d.geom.R_b, 1.2 * 12.5e-3, TOL);
    assert_near(d.geom.L, 1.2 * 45e-3, TOL);
    assert_near(d.geom.r_s, 1.2 * 9.0e-3, TOL);
    assert_near(d.geom.delta_s, 35 * SB_RAD_PER_DEG, TOL);
    assert_near(d.geom.sector, 120 * SB_RAD_PER_DEG, TOL);
    assert_int_equal(d.geom.leading_edge, SB_LE_BLUNT);
    assert_near(d.geom.xi_ls, 0, 0);
    assert_int_equal(d.geom.has_cavity, 0);
    assert_near(d.flight.mach, 7.5, 0);
    assert_near(d.flight.p_inf, 67000, 0);
    assert_near(d.flight.T_inf, 288.15, 0);
    assert_default_run(&d);
}

static void test_defaults_are_reference_conventional_in_si(void **state)
{
    (void)state;
    sb_design d;
    sb_design_defaults(&d);
    assert_string_equal(d.name, "default");
    assert_string_equal(d.source, "");
    assert_reference_mach3(&d);
    assert_int_equal(d.geom.leading_edge, SB_LE_BLUNT);
    assert_near(d.geom.xi_ls, 0, 0);
    assert_near(d.geom.r_s, 9.0e-3, TOL);
    assert_near(d.geom.chamfer_angle, 25 * SB_RAD_PER_DEG, TOL);
    assert_int_equal(d.geom.chamfer_side, SB_CHAMFER_OUTER);
    assert_near(d.geom.chamfer_height, 3.5e-3, TOL);
    assert_near(d.geom.web_fraction, 0.2, 0);
    assert_int_equal(d.geom.has_cavity, 0);
    assert_int_equal(d.geom.cav_pressurised, 1);
    assert_near(d.contact.stiffness, 0, 0);
    assert_near(d.contact.damping, -1, 0);
    assert_near(d.init.u, 0, 0);
    assert_near(d.init.w, 0, 0);
    assert_near(d.init.q, 0, 0);
    assert_near(d.run.rtol, 1e-5, 0);
    assert_near(d.run.atol_length, 3e-10, 0);
    assert_near(d.run.rk4_step, 2e-7, 0);
    assert_near(d.run.output_interval, 0.01, 0);
    assert_int_equal(d.run.max_steps, 50000);
    assert_int_equal(d.model.max_cells, 200);
    assert_true(d.model.gap_threshold == SB_AUTO);
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_OK);
}

/* The smallest valid design file: the required keys only. */
#define MINIMAL_DESIGN                                                                             \
    "name: t\n"                                                                                    \
    "geometry:\n"                                                                                  \
    "  projectile_radius_mm: 4\n"                                                                  \
    "  bore_radius_mm: 12.5\n"                                                                     \
    "  petal_length_mm: 45\n"                                                                      \
    "  density_kg_m3: 2800\n"                                                                      \
    "  leading_edge: blunt\n"                                                                      \
    "  scoop: {position_mm: 0, radius_mm: 9, angle_deg: 35}\n"                                     \
    "flight: {mach: 3, p_inf_Pa: 101325, T_inf_K: 288.15}\n"

static void test_minimal_file_takes_the_defaults(void **state)
{
    (void)state;
    static const char text[] = MINIMAL_DESIGN;
    sb_design d, def;
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_OK);
    sb_design_defaults(&def);
    snprintf(def.name, sizeof def.name, "t");
    assert_same_design(&d, &def);
    assert_string_equal(d.source, "t.yaml");
}

/* model.gap_threshold_mm takes a length in mm or the word auto; anything else is refused with
 * its location and the allowed values. */
static void test_gap_threshold_takes_a_number_or_auto(void **state)
{
    (void)state;
    static const char base[] = MINIMAL_DESIGN "model:\n"
                                              "  gap_threshold_mm: %s\n";
    char text[1024];
    sb_design d;
    snprintf(text, sizeof text, base, "auto");
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_OK);
    assert_true(d.model.gap_threshold == SB_AUTO);
    snprintf(text, sizeof text, base, "0.5");
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_OK);
    assert_near(d.model.gap_threshold, 0.5e-3, 1e-18);
    snprintf(text, sizeof text, base, "0");
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_OK);
    assert_near(d.model.gap_threshold, 0.0, 0);
    snprintf(text, sizeof text, base, "automatic");
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "t.yaml:11:21: error: model.gap_threshold_mm: "));
    assert_non_null(strstr(err, "or auto"));
    snprintf(text, sizeof text, base, "-1");
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "model.gap_threshold_mm"));
    assert_non_null(strstr(err, "[0, 100] or auto"));
    snprintf(text, sizeof text, base, "-1000"); /* -1 m in SI: not to be read as auto */
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "-1000 is out of range"));
    double v;
    sb_design_defaults(&d);
    assert_int_equal(sb_design_get_number(&d, "model.gap_threshold_mm", &v), SB_OK);
    assert_near(v, SB_AUTO, 0);
    assert_int_equal(sb_design_set_number(&d, "model.gap_threshold_mm", 0.25, err, sizeof err),
                     SB_OK);
    assert_near(d.model.gap_threshold, 0.25e-3, 1e-18);
}

static void test_write_load_round_trip_is_bit_identical_for_shipped_designs(void **state)
{
    (void)state;
    const char *const names[] = {"conventional", "lift", "lift-hole", "hvp016"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        sb_design d, back;
        load_shipped(names[i], &d);
        round_trip(&d, &back);
        assert_same_design(&d, &back);
    }
    sb_design d, back;
    sb_design_defaults(&d);
    round_trip(&d, &back);
    assert_same_design(&d, &back);
}

static void test_round_trip_keeps_every_optional_setting(void **state)
{
    (void)state;
    sb_design d, back;
    load_shipped("lift-hole", &d);
    snprintf(d.name, sizeof d.name, "odd \"name\" \\ with: colon");
    /* Values that are not short decimals in SI, set in file units as the optimizer does. */
    static const struct {
        const char *key;
        double v;
    } set[] = {
        {"geometry.scoop.position_mm", 11.3333333333333333},
        {"model.gap_threshold_mm", 0.4321},
        {"geometry.cavity.amplitude_mm", 2.7182818284590452},
        {"geometry.cavity.length_mm", 0.1 + 0.2},
        {"geometry.scoop.angle_deg", 33.3},
        {"mass.petal_mass_kg", 0.0123456789},
        {"mass.explicit.mass_kg", 0.02},
        {"mass.explicit.xi_cg_mm", 22.1},
        {"mass.explicit.r_cg_mm", 8.3},
        {"mass.explicit.Iyy_kg_m2", 3.3e-6},
        {"initial.q_degps", -1234.5678},
        {"initial.u_mps", 1e-300},
        {"contact.stiffness_N_m", 2.5e8},
        {"contact.damping_Ns_m", 17.25},
        {"model.max_reflection_cells", 7},
        {"run.max_steps", 12345678},
        {"run.rtol", 3e-9},
        {"launch.base_pressure_MPa", 123.456789},
        {"launch.dart_mass_kg", 0.1 + 0.2},
        {"launch.yield_strength_MPa", 480.1},
        {"launch.safety_factor", 1.25},
        {"launch.groove_start_mm", 23.3},
        {"launch.groove_end_mm", 44.9},
        {"launch.engagement_factor", 0.37},
        {"launch.load_introduction_mm", 7.77},
        {"launch.petals", 2},
    };
    for (size_t i = 0; i < sizeof set / sizeof set[0]; i++)
        assert_int_equal(sb_design_set_number(&d, set[i].key, set[i].v, err, sizeof err), SB_OK);
    d.geom.cav_pressurised = 0;
    d.geom.chamfer_side = SB_CHAMFER_INNER;
    d.model.windward = SB_WINDWARD_NONE;
    d.model.venting = SB_VENT_NONE;
    d.model.expansion = 1;
    d.run.mode = SB_MODE_CONTACT;
    d.run.integrator = SB_INTEGRATOR_RK4;
    assert_int_equal(d.mass.has_explicit, 1);
    round_trip(&d, &back);
    assert_same_design(&d, &back);
}

static void test_round_trip_of_many_values_in_scaled_units(void **state)
{
    (void)state;
    /* Values reached through set_number (file units * scale) must come back bit for bit. */
    sb_design d, back;
    sb_design_defaults(&d);
    uint64_t x = 88172645463325252ull;
    for (int i = 0; i < 300; i++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        double u = (double)(x >> 11) / 9007199254740992.0; /* [0, 1) */
        double mag = pow(10.0, (double)(i % 35) - 20.0);
        assert_int_equal(
            sb_design_set_number(&d, "contact.stiffness_N_m", (u + 0.01) * mag, err, sizeof err),
            SB_OK); /* within the key's range, [0, 1e15] N/m */
        assert_int_equal(sb_design_set_number(&d, "initial.q_degps", (u - 0.5) * fmin(mag, 1e7),
                                              err, sizeof err),
                         SB_OK); /* within the key's range, [-1e7, 1e7] deg/s */
        round_trip(&d, &back);
        assert_same_design(&d, &back);
    }
}

static void test_get_and_set_by_key_in_file_units(void **state)
{
    (void)state;
    sb_design d;
    load_shipped("lift", &d);
    double v = 0;
    assert_int_equal(sb_design_get_number(&d, "geometry.scoop.position_mm", &v), SB_OK);
    assert_near(v, 12, 1e-12);
    assert_int_equal(sb_design_get_number(&d, "geometry.scoop.angle_deg", &v), SB_OK);
    assert_near(v, 35, 1e-12);
    assert_int_equal(sb_design_get_number(&d, "flight.mach", &v), SB_OK);
    assert_near(v, 3, 0);
    assert_int_equal(sb_design_get_number(&d, "run.max_steps", &v), SB_OK);
    assert_near(v, 50000, 0);

    /* Setting a cavity key on a design without a cavity turns the cavity on. */
    assert_int_equal(d.geom.has_cavity, 0);
    assert_int_equal(sb_design_set_number(&d, "geometry.cavity.amplitude_mm", 2.5, err, sizeof err),
                     SB_OK);
    assert_int_equal(d.geom.has_cavity, 1);
    assert_near(d.geom.cav_h, 2.5e-3, TOL);
    assert_int_equal(sb_design_get_number(&d, "geometry.cavity.amplitude_mm", &v), SB_OK);
    assert_true(v == 2.5);
    assert_int_equal(sb_design_set_number(&d, "geometry.scoop.angle_deg", 40, err, sizeof err),
                     SB_OK);
    assert_near(d.geom.delta_s, 40 * SB_RAD_PER_DEG, TOL);
    assert_int_equal(sb_design_set_number(&d, "initial.q_degps", 180, err, sizeof err), SB_OK);
    assert_near(d.init.q, 3.14159265358979323846, 1e-15);
    assert_int_equal(sb_design_set_number(&d, "mass.petal_mass_kg", 0.021, err, sizeof err), SB_OK);
    assert_near(d.mass.petal_mass, 0.021, 0);
    assert_int_equal(d.mass.has_explicit, 0); /* petal_mass is not in a flagged section */
    /* The default cavity placement is the lift-hole reference, so the design stays valid. */
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_OK);
    /* No physical validation in set: a negative length is stored and validate catches it. */
    assert_int_equal(sb_design_set_number(&d, "geometry.petal_length_mm", -1, err, sizeof err),
                     SB_OK);
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(
        strstr(err, "geometry.petal_length_mm: -1 is out of range (allowed: [0.01, 1000])"));

    assert_int_equal(sb_design_set_number(&d, "geometry.cavty.amplitude_mm", 1, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "did you mean 'geometry.cavity.amplitude_mm'"));
    assert_int_equal(sb_design_set_number(&d, "flight.mach", NAN, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "not a finite number"));
    assert_int_equal(sb_design_set_number(&d, "flight.mach", INFINITY, err, sizeof err),
                     SB_ERR_INPUT);
    assert_int_equal(sb_design_set_number(&d, "run.max_steps", 1.5, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "not an integer"));
    assert_int_equal(sb_design_set_number(&d, "geometry.leading_edge", 1, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "not a numeric parameter"));
    assert_int_equal(sb_design_get_number(&d, "geometry.leading_edge", &v), SB_ERR_INPUT);
    assert_int_equal(sb_design_get_number(&d, "nonsense", &v), SB_ERR_INPUT);
}

static void test_number_keys_cover_the_optimizer_variables(void **state)
{
    (void)state;
    const char *const *k = sb_design_number_keys();
    const char *const want[] = {"geometry.scoop.position_mm", "geometry.cavity.amplitude_mm",
                                "geometry.cavity.length_mm",  "geometry.scoop.angle_deg",
                                "mass.petal_mass_kg",         "flight.mach",
                                "launch.base_pressure_MPa",   "launch.yield_strength_MPa"};
    size_t n = 0;
    while (k[n])
        n++;
    assert_int_equal(n, 51); /* the numeric keys of the design-file schema */
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        int found = 0;
        for (size_t j = 0; j < n; j++)
            found |= strcmp(k[j], want[i]) == 0;
        if (!found) fail_msg("%s not in sb_design_number_keys()", want[i]);
    }
    sb_design d;
    sb_design_defaults(&d);
    for (size_t j = 0; j < n; j++) {
        double v;
        if (sb_design_get_number(&d, k[j], &v) != SB_OK) fail_msg("cannot get %s", k[j]);
        if (sb_design_set_number(&d, k[j], v, err, sizeof err) != SB_OK)
            fail_msg("cannot set %s: %s", k[j], err);
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < j; i++)
            if (strcmp(k[i], k[j]) == 0) fail_msg("%s listed twice", k[j]);
}

static void test_mode_and_integrator_names(void **state)
{
    (void)state;
    assert_string_equal(sb_mode_name(SB_MODE_CG), "cg");
    assert_string_equal(sb_mode_name(SB_MODE_HEEL), "heel");
    assert_string_equal(sb_mode_name(SB_MODE_CONTACT), "contact");
    assert_string_equal(sb_integrator_name(SB_INTEGRATOR_CVODE), "cvode");
    assert_string_equal(sb_integrator_name(SB_INTEGRATOR_RK4), "rk4");
    sb_mode m = SB_MODE_CG;
    assert_int_equal(sb_mode_parse("heel", &m), SB_OK);
    assert_int_equal(m, SB_MODE_HEEL);
    assert_int_equal(sb_mode_parse("Heel", &m), SB_ERR_INPUT);
    sb_integrator it = SB_INTEGRATOR_CVODE;
    assert_int_equal(sb_integrator_parse("rk4", &it), SB_OK);
    assert_int_equal(it, SB_INTEGRATOR_RK4);
    assert_int_equal(sb_integrator_parse("euler", &it), SB_ERR_INPUT);
}

/* ---- the catalogue of bad inputs ---- */

/* A valid minimal design; the cases replace lines of it (1-based line numbers shown). */
static const char *const base_lines[] = {
    "name: t",                   /* 1 */
    "geometry:",                 /* 2 */
    "  projectile_radius_mm: 4", /* 3 */
    "  bore_radius_mm: 12.5",    /* 4 */
    "  petal_length_mm: 45",     /* 5 */
    "  density_kg_m3: 2800",     /* 6 */
    "  leading_edge: blunt",     /* 7 */
    "  scoop:",                  /* 8 */
    "    position_mm: 0",        /* 9 */
    "    radius_mm: 9",          /* 10 */
    "    angle_deg: 35",         /* 11 */
    "flight:",                   /* 12 */
    "  mach: 3",                 /* 13 */
    "  p_inf_Pa: 101325",        /* 14 */
    "  T_inf_K: 288.15",         /* 15 */
};
#define NBASE (sizeof base_lines / sizeof base_lines[0])

/* The base with lines [line, line + count) replaced by text (count 0: insert before line;
 * line 0: append at the end); text may hold several lines. */
static void build(char *buf, size_t len, int line, int count, const char *text)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 1; i <= (int)NBASE + 1; i++) {
        if (i == line && text) k += (size_t)snprintf(buf + k, len - k, "%s\n", text);
        if (i > (int)NBASE) break;
        if (line > 0 && i >= line && i < line + count) continue;
        k += (size_t)snprintf(buf + k, len - k, "%s\n", base_lines[i - 1]);
    }
    if (line == 0 && text) snprintf(buf + k, len - k, "%s\n", text);
}

/* A cavity section after line 11 (lines 12-15: cavity, start, length, amplitude). */
#define CAVITY(start, length, amp)                                                                 \
    "    angle_deg: 35\n  cavity:\n    start_mm: " start "\n    length_mm: " length                \
    "\n    amplitude_mm: " amp

typedef struct bad_case {
    const char *what;
    int line, count;
    const char *text;
    const char *prefix; /* exact start of the message: FILE:LINE:COL: error: FIELD: */
    const char *phrase; /* what is wrong */
} bad_case;

static const bad_case bad_cases[] = {
    {"malformed YAML", 4, 1, "  bore_radius_mm: 12.5: 3",
     "t.yaml:4:23: error: yaml:", "mapping values are not allowed"},
    {"tab indentation", 3, 1, "\tprojectile_radius_mm: 4",
     "t.yaml:3:1: error: yaml:", "tabs cannot indent YAML"},
    {"unterminated flow list", 13, 1, "  mach: [3", "t.yaml:14:", "did not find expected"},
    {"wrong type: mapping for a number", 10, 1, "    radius_mm: {a: 1}",
     "t.yaml:10:16: error: geometry.scoop.radius_mm: ", "expected a number, found a mapping"},
    {"wrong type: list for a number", 5, 1, "  petal_length_mm: [45]",
     "t.yaml:5:20: error: geometry.petal_length_mm: ", "expected a number, found a list"},
    {"wrong type: scalar for a section", 12, 4, "flight: 3",
     "t.yaml:12:9: error: flight: ", "expected a section (a mapping of keys), found a scalar"},
    {"wrong type: quoted number", 13, 1, "  mach: \"3\"",
     "t.yaml:13:9: error: flight.mach: ", "expected a number, found a quoted string"},
    {"missing required field", 5, 1, NULL,
     "t.yaml:3:3: error: geometry.petal_length_mm: ", "missing required field"},
    {"missing required section", 12, 4, NULL,
     "t.yaml:1:1: error: flight: ", "missing required section"},
    {"missing required scoop field", 11, 1, NULL,
     "t.yaml:9:5: error: geometry.scoop.angle_deg: ", "missing required field"},
    {"unknown key with suggestion", 10, 1, "    radiuss_mm: 9",
     "t.yaml:10:5: error: geometry.scoop.radiuss_mm: ",
     "unknown key 'radiuss_mm': did you mean 'radius_mm'?"},
    {"unknown section with suggestion", 11, 1, "    angle_deg: 35\n  cavty:\n    start_mm: 22",
     "t.yaml:12:3: error: geometry.cavty: ", "unknown key 'cavty': did you mean 'cavity'?"},
    {"unknown cavity key with suggestion", 11, 1,
     "    angle_deg: 35\n  cavity:\n    start_mm: 22\n    length_mm: 12\n    amplitud_mm: 3",
     "t.yaml:15:5: error: geometry.cavity.amplitud_mm: ", "did you mean 'amplitude_mm'?"},
    {"unknown top-level key", 0, 0, "flihgt:\n  mach: 3",
     "t.yaml:16:1: error: flihgt: ", "did you mean 'flight'?"},
    {"duplicated key", 14, 1, "  mach: 4",
     "t.yaml:14:3: error: flight.mach: ", "duplicated key 'mach' (first given at line 13"},
    {"number with a unit", 5, 1, "  petal_length_mm: 12mm",
     "t.yaml:5:20: error: geometry.petal_length_mm: ", "'12mm' is not a number"},
    {"nan", 13, 1, "  mach: nan",
     "t.yaml:13:9: error: flight.mach: ", "'nan' is not a finite number"},
    {"inf", 14, 1, "  p_inf_Pa: .inf",
     "t.yaml:14:13: error: flight.p_inf_Pa: ", "'.inf' is not a finite number"},
    {"1e999", 15, 1, "  T_inf_K: 1e999",
     "t.yaml:15:12: error: flight.T_inf_K: ", "'1e999' is not a finite number"},
    {"Mach 0.8", 13, 1, "  mach: 0.8",
     "t.yaml:13:9: error: flight.mach: ", "0.8 is out of range (allowed: (1, 30])"},
    {"negative length", 5, 1, "  petal_length_mm: -45",
     "t.yaml:5:20: error: geometry.petal_length_mm: ",
     "-45 is out of range (allowed: [0.01, 1000])"},
    {"zero density", 6, 1, "  density_kg_m3: 0",
     "t.yaml:6:18: error: geometry.density_kg_m3: ", "0 is out of range (allowed: [1, 30000])"},
    {"bore inside the projectile", 4, 1, "  bore_radius_mm: 3",
     "t.yaml:4:19: error: geometry.bore_radius_mm: ", "must exceed projectile_radius_mm = 4"},
    {"r_s >= R_b", 10, 1, "    radius_mm: 12.5", "t.yaml:10:16: error: geometry.scoop.radius_mm: ",
     "must lie between projectile_radius_mm and bore_radius_mm (allowed: (4, 12.5))"},
    {"r_s <= r_p", 10, 1, "    radius_mm: 4",
     "t.yaml:10:16: error: geometry.scoop.radius_mm: ", "(allowed: (4, 12.5))"},
    {"sector angle above 180", 6, 1, "  density_kg_m3: 2800\n  sector_angle_deg: 190",
     "t.yaml:7:21: error: geometry.sector_angle_deg: ", "(allowed: [1, 180])"},
    {"scoop angle 90", 11, 1, "    angle_deg: 90",
     "t.yaml:11:16: error: geometry.scoop.angle_deg: ", "(allowed: (0, 90))"},
    {"scoop off the petal", 9, 1, "    position_mm: 40",
     "t.yaml:9:18: error: geometry.scoop.position_mm: ", "the scoop runs off the petal"},
    {"cavity deeper than the wall", 11, 1, CAVITY("21.5", "12", "9"),
     "t.yaml:15:19: error: geometry.cavity.amplitude_mm: ",
     "the cavity is deeper than the wall: 9 mm >= bore_radius_mm - projectile_radius_mm = 8.5"},
    {"cavity off the inner face (ahead of the scoop's foot)", 11, 1, CAVITY("5", "12", "3"),
     "t.yaml:13:15: error: geometry.cavity.start_mm: ", "the cavity starts off the inner face"},
    {"cavity off the inner face (past the base)", 11, 1, CAVITY("40", "12", "3"),
     "t.yaml:14:16: error: geometry.cavity.length_mm: ", "the cavity runs off the inner face"},
    {"cavity with a missing field", 11, 1, "    angle_deg: 35\n  cavity:\n    start_mm: 22",
     "t.yaml:13:5: error: geometry.cavity.length_mm: ", "missing required field"},
    {"cavity not pressurised: bad boolean", 11, 1,
     CAVITY("21.5", "12", "3") "\n    pressurised: maybe",
     "t.yaml:16:18: error: geometry.cavity.pressurised: ",
     "'maybe' is not a boolean (allowed: true, false, yes, no)"},
    {"bad enum", 7, 1, "  leading_edge: rign", "t.yaml:7:17: error: geometry.leading_edge: ",
     "unknown value 'rign': did you mean 'ring'? (allowed: blunt, ring)"},
    {"bad windward word", 0, 0, "model:\n  windward: shocktrain",
     "t.yaml:17:13: error: model.windward: ", "did you mean 'shock-train'?"},
    {"max_steps 1.5", 0, 0, "run:\n  max_steps: 1.5",
     "t.yaml:17:14: error: run.max_steps: ", "'1.5' is not an integer"},
    {"max_steps below 100", 0, 0, "run:\n  max_steps: 99",
     "t.yaml:17:14: error: run.max_steps: ", "out of range (allowed: [100, "},
    {"rtol too loose", 0, 0, "run:\n  rtol: 0.1",
     "t.yaml:17:9: error: run.rtol: ", "0.1 is out of range (allowed: [1e-14, 0.01])"},
    {"explicit mass with a missing field", 0, 0,
     "mass:\n  explicit:\n    mass_kg: 0.02\n    xi_cg_mm: 20\n    r_cg_mm: 8",
     "t.yaml:18:5: error: mass.explicit.Iyy_kg_m2: ", "missing required field"},
    {"explicit CG off the petal", 0, 0,
     "mass:\n  explicit:\n    mass_kg: 0.02\n    xi_cg_mm: 50\n    r_cg_mm: 8\n    Iyy_kg_m2: 1e-6",
     "t.yaml:19:15: error: mass.explicit.xi_cg_mm: ", "is not on the petal (allowed: [0, 45])"},
    {"petal mass zero", 0, 0, "mass:\n  petal_mass_kg: 0",
     "t.yaml:17:18: error: mass.petal_mass_kg: ", "leave the key out"},
    {"ring chamfer taller than the ring", 7, 1,
     "  leading_edge: ring\n  ring:\n    chamfer_height_mm: 5",
     "t.yaml:9:24: error: geometry.ring.chamfer_height_mm: ", "taller than the ring"},
    /* the ring's chamfer lies on the ring, ahead of the scoop (geometry.h: chamfer_length_mm),
     * inner or outer: reported at its angle, the key sb_petal_build names */
    {"inner ring chamfer longer than the ring", 7, 5,
     "  leading_edge: ring\n  scoop:\n    position_mm: 2\n    radius_mm: 9\n    angle_deg: 35\n"
     "  ring:\n    chamfer_angle_deg: 20\n    chamfer_side: inner\n    chamfer_height_mm: 2",
     "t.yaml:13:24: error: geometry.ring.chamfer_angle_deg: ",
     "20 deg makes the inner chamfer of height 2 mm 5.49495 mm long, longer than the ring"},
    {"outer ring chamfer longer than the ring", 7, 5,
     "  leading_edge: ring\n  scoop:\n    position_mm: 3\n    radius_mm: 11\n    angle_deg: 35\n"
     "  ring:\n    chamfer_angle_deg: 25\n    chamfer_height_mm: 1.5",
     "t.yaml:13:24: error: geometry.ring.chamfer_angle_deg: ",
     "the outer chamfer of height 1.5 mm 3.21676 mm long, longer than the ring ahead of the "
     "scoop, scoop.position_mm = 3"},
    {"zero-depth cavity still placed on the inner face", 11, 1, CAVITY("5", "12", "0"),
     "t.yaml:13:15: error: geometry.cavity.start_mm: ", "the cavity starts off the inner face"},
    {"empty name", 1, 1, "name: \"\"", "t.yaml:1:7: error: name: ", "empty"},
    {"velocity with mach", 13, 1, "  mach: 3\n  velocity_mps: 1000",
     "t.yaml:14:17: error: flight.velocity_mps: ", "given with flight.mach (line 13)"},
    /* 340.29 m/s is Mach 1 at 288.15 K (gamma 1.4, R 287.05): below it, and above Mach 30 */
    {"velocity below Mach 1", 13, 1, "  velocity_mps: 300",
     "t.yaml:13:17: error: flight.velocity_mps: ",
     "300 m/s is Mach 0.8816 at T_inf = 288.15 K (a_inf = 340.29 m/s) (allowed: above 340.3 and "
     "at most 10208.8 m/s here, Mach (1, 30])"},
    {"velocity above Mach 30", 13, 1, "  velocity_mps: 10300",
     "t.yaml:13:17: error: flight.velocity_mps: ", "10300 m/s is Mach 30.27"},
    {"velocity not a number", 13, 1, "  velocity_mps: fast",
     "t.yaml:13:17: error: flight.velocity_mps: ", "'fast' is not a number"},
    {"neither mach nor velocity", 13, 1, NULL, "t.yaml:13:3: error: flight.mach: ",
     "missing required field (allowed: flight.mach, or flight.velocity_mps)"},
    {"a velocity written as a Mach number", 13, 1, "  mach: 1650",
     "t.yaml:13:9: error: flight.mach: ",
     "1650 is out of range (allowed: (1, 30]); did you mean flight.velocity_mps: 1650 (Mach 4.85 "
     "at T_inf = 288.15 K)?"},
    {"top level is a list", 1, 15, "- a\n- b",
     "t.yaml:1:1: error: document: ", "expected a design (a mapping of sections), found a list"},
};

/* flight.velocity_mps in place of flight.mach: the Mach number V / sqrt(gamma R T_inf)
 * (1000 m/s at 288.15 K, gamma 1.4, R 287.05 J/(kg K): a_inf = 340.29228686527705 m/s, Mach
 * 2.93865020924175, computed apart), the rest of the design as with the Mach number; the design
 * written back gives flight.mach (the one value the design holds), not the velocity, and reads
 * back to the same bits. */
static void test_velocity_gives_the_mach_number_and_writes_back_as_mach(void **state)
{
    (void)state;
    char text[4096];
    build(text, sizeof text, 13, 1, "  velocity_mps: 1000");
    sb_design d, back, ref;
    int rc = sb_design_load_string(text, "t.yaml", &d, err, sizeof err);
    if (rc != SB_OK) fail_msg("%s", err);
    assert_near(d.flight.mach, 2.93865020924175, 1e-14);
    build(text, sizeof text, 13, 1, "  mach: 2.93865020924175");
    assert_int_equal(sb_design_load_string(text, "t.yaml", &ref, err, sizeof err), SB_OK);
    ref.flight.mach = d.flight.mach; /* the rest as with a Mach number */
    assert_same_design(&d, &ref);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    assert_int_equal(sb_design_write(&d, f, err, sizeof err), SB_OK);
    fclose(f);
    assert_non_null(strstr(buf, "\n  mach: 2.93865020924175"));
    assert_null(strstr(buf, "velocity_mps:"));
    free(buf);
    round_trip(&d, &back);
    assert_same_design(&d, &back);
    assert_true(same_bits(d.flight.mach, back.flight.mach));
}

static void test_bad_inputs_report_file_line_col_and_field(void **state)
{
    (void)state;
    char text[4096];
    assert_true(sizeof bad_cases / sizeof bad_cases[0] >= 25);
    for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        const bad_case *c = &bad_cases[i];
        build(text, sizeof text, c->line, c->count, c->text);
        sb_design d;
        err[0] = '\0';
        int rc = sb_design_load_string(text, "t.yaml", &d, err, sizeof err);
        if (rc != SB_ERR_INPUT)
            fail_msg("case '%s': status %d (%s), want SB_ERR_INPUT\n%s", c->what, rc, err, text);
        if (strncmp(err, c->prefix, strlen(c->prefix)) != 0)
            fail_msg("case '%s': message '%s' does not start with '%s'", c->what, err, c->prefix);
        if (!strstr(err, c->phrase))
            fail_msg("case '%s': message '%s' lacks '%s'", c->what, err, c->phrase);
        if (strchr(err, '\n')) fail_msg("case '%s': message is not one line: '%s'", c->what, err);
    }
}

static void test_base_of_the_catalogue_is_valid(void **state)
{
    (void)state;
    /* Otherwise every case above could fail for the wrong reason. */
    char text[4096];
    build(text, sizeof text, 0, 0, NULL);
    sb_design d;
    int rc = sb_design_load_string(text, "t.yaml", &d, err, sizeof err);
    if (rc != SB_OK) fail_msg("base: %s", err);
    build(text, sizeof text, 11, 1, CAVITY("21.5", "12", "3"));
    rc = sb_design_load_string(text, "t.yaml", &d, err, sizeof err);
    if (rc != SB_OK) fail_msg("base with cavity: %s", err);
    assert_int_equal(d.geom.has_cavity, 1);
    /* Amplitude 0 is a valid point of the family (no depth). */
    build(text, sizeof text, 11, 1, CAVITY("21.5", "12", "0"));
    assert_int_equal(sb_design_load_string(text, "t.yaml", &d, err, sizeof err), SB_OK);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_bad_files_report_their_path(void **state)
{
    (void)state;
    sb_design d;
    assert_int_equal(sb_design_load("/nonexistent-dir/none.yaml", &d, err, sizeof err),
                     SB_ERR_INPUT);
    assert_string_equal(
        err, "/nonexistent-dir/none.yaml: error: cannot open: No such file or directory");

    char dir[] = "/tmp/sabot-design-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256], text[4096], prefix[320];
    snprintf(path, sizeof path, "%s/bad.yaml", dir);

    build(text, sizeof text, 3, 1, "\tprojectile_radius_mm: 4");
    write_file(path, text);
    assert_int_equal(sb_design_load(path, &d, err, sizeof err), SB_ERR_INPUT);
    snprintf(prefix, sizeof prefix, "%s:3:1: error: yaml:", path);
    assert_int_equal(strncmp(err, prefix, strlen(prefix)), 0);

    build(text, sizeof text, 13, 1, "  mach: 0.8");
    write_file(path, text);
    assert_int_equal(sb_design_load(path, &d, err, sizeof err), SB_ERR_INPUT);
    snprintf(prefix, sizeof prefix, "%s:13:9: error: flight.mach: 0.8 is out of range", path);
    assert_int_equal(strncmp(err, prefix, strlen(prefix)), 0);

    build(text, sizeof text, 11, 1, CAVITY("21.5", "12", "9"));
    write_file(path, text);
    assert_int_equal(sb_design_load(path, &d, err, sizeof err), SB_ERR_INPUT);
    snprintf(prefix, sizeof prefix, "%s:15:19: error: geometry.cavity.amplitude_mm:", path);
    assert_int_equal(strncmp(err, prefix, strlen(prefix)), 0);

    unlink(path);
    rmdir(dir);
}

static void test_validate_reports_designs_built_in_code(void **state)
{
    (void)state;
    sb_design d;
    sb_design_defaults(&d);
    d.flight.mach = NAN;
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(
        err, "design 'default': error: flight.mach: not a finite number (allowed: (1, 30])");
    sb_design_defaults(&d);
    d.geom.has_cavity = 1;
    d.geom.cav_h = d.geom.R_b - d.geom.r_p; /* exactly the wall: not strictly inside */
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(
        strstr(err, "geometry.cavity.amplitude_mm: the cavity is deeper than the wall"));
    /* A disabled cavity is not checked. */
    d.geom.has_cavity = 0;
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_OK);
    /* Explicit mass properties are checked only when they are on. */
    d.mass.has_explicit = 1;
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(
        strstr(err, "mass.explicit.mass_kg: 0 is out of range (allowed: [1e-06, 1000])"));
    snprintf(d.source, sizeof d.source, "x.yaml");
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_ERR_INPUT);
    assert_int_equal(strncmp(err, "x.yaml: error: mass.explicit.mass_kg:", 37), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conventional_loads_reference_values_in_si),
        cmocka_unit_test(test_lift_loads_ring_values_in_si),
        cmocka_unit_test(test_lift_hole_loads_cavity_values_in_si),
        cmocka_unit_test(test_hvp016_loads_scaled_geometry_at_mach_7_5),
        cmocka_unit_test(test_defaults_are_reference_conventional_in_si),
        cmocka_unit_test(test_minimal_file_takes_the_defaults),
        cmocka_unit_test(test_write_load_round_trip_is_bit_identical_for_shipped_designs),
        cmocka_unit_test(test_gap_threshold_takes_a_number_or_auto),
        cmocka_unit_test(test_round_trip_keeps_every_optional_setting),
        cmocka_unit_test(test_round_trip_of_many_values_in_scaled_units),
        cmocka_unit_test(test_get_and_set_by_key_in_file_units),
        cmocka_unit_test(test_velocity_gives_the_mach_number_and_writes_back_as_mach),
        cmocka_unit_test(test_number_keys_cover_the_optimizer_variables),
        cmocka_unit_test(test_mode_and_integrator_names),
        cmocka_unit_test(test_base_of_the_catalogue_is_valid),
        cmocka_unit_test(test_bad_inputs_report_file_line_col_and_field),
        cmocka_unit_test(test_bad_files_report_their_path),
        cmocka_unit_test(test_validate_reports_designs_built_in_code),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
