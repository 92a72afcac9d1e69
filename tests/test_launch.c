/* test_launch.c: the launch-load check (launch.h, docs/model.md section 14) against closed
 * forms and independent truth: a prismatic petal (N linear in xi), the mass aft of a station
 * against a shorter petal's mass from geometry.c's own integration, the equilibrium of every
 * shipped petal and of its launch package, the issue's hand values for the reference petals
 * (issue #24, the model contract's section 11), the trends the design variables must show, and
 * the located messages of bad inputs. Prints the figures of the four shipped designs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sabot/geometry.h"
#include "sabot/launch.h"
#include "sabot/robust.h"
#include "sabot/units.h"
#include "kernel_testutil.h"

/* Relative tolerance of results that are exact up to rounding. */
#define TOL_EXACT 1e-12
/* The issue's hand values are rounded ("about 245 MPa", "37.9 mm"): 1 % on tau, 0.05 mm on l_g. */
#define TOL_HAND_TAU 0.01
#define TOL_HAND_LG_MM 0.05

/* The issue's inputs: peak base pressure 350 MPa, 7075-T6 (tensile yield 503 MPa, MMPDS
 * typical 73 ksi: shear yield 503 / sqrt(3) = 290 MPa, "near 290 MPa"), the discard's default
 * dart (robust.h: 0.191 kg for r_p = 4 mm). */
#define P_B_REF 350e6
#define SIGMA_Y_7075_T6 503e6

static const char *const shipped[] = {"conventional", "lift", "lift-hole", "hvp016"};
#define NSHIPPED (sizeof shipped / sizeof shipped[0])

static void build(const sb_design *d, sb_petal *p)
{
    char err[1024];
    if (sb_petal_build(d, p, err, sizeof err) != SB_OK) {
        print_error("sb_petal_build(%s): %s\n", d->name, err);
        fail();
    }
}

/* The issue's inputs on petal p of design d, the rest the defaults. */
static void issue_inputs(const sb_design *d, const sb_petal *p, sb_launch_in *in)
{
    sb_launch_defaults(p, in);
    sb_dart none = {0}, dart;
    sb_dart_resolve(&none, d, &dart);
    in->p_b = P_B_REF;
    in->m_d = dart.mass;
    in->sigma_y = SIGMA_Y_7075_T6;
}

static void check_ok(const sb_petal *p, const sb_launch_in *in, sb_launch_out *out)
{
    char err[1024];
    if (sb_launch_check(p, in, out, err, sizeof err) != SB_OK) {
        print_error("sb_launch_check: %s\n", err);
        fail();
    }
}

/* A design, its petal, the check's inputs and what it gives. */
typedef struct checked {
    sb_design d;
    sb_petal p;
    sb_launch_in in;
    sb_launch_out out;
} checked;

/* c->d built, then checked under the issue's inputs. */
static void check_design(checked *c)
{
    build(&c->d, &c->p);
    issue_inputs(&c->d, &c->p, &c->in);
    check_ok(&c->p, &c->in, &c->out);
}

/* designs/NAME.yaml, built and checked under the issue's inputs. */
static void check_named(const char *name, checked *c)
{
    load(name, &c->d);
    check_design(c);
}

/* ---- a prismatic petal: closed forms ---- */

#define PRISM_RP (4.0 * SB_M_PER_MM)
#define PRISM_RB (12.5 * SB_M_PER_MM)
#define PRISM_L (45.0 * SB_M_PER_MM)
#define PRISM_RHO 2800.0

/* The rectangle [0, L] x [r_p, R_b] over a 120 deg sector, by hand (clockwise as geometry.h). */
static void prismatic(sb_petal *p)
{
    memset(p, 0, sizeof *p);
    p->zeta = SB_PI / 3.0;
    p->r_p = PRISM_RP;
    const double xi[4] = {0.0, 0.0, PRISM_L, PRISM_L},
                 r[4] = {PRISM_RP, PRISM_RB, PRISM_RB, PRISM_RP};
    p->nverts = 4;
    for (int k = 0; k < 4; k++) {
        p->vxi[k] = xi[k];
        p->vr[k] = r[k];
    }
    p->xi_w0 = 0.0;
    p->xi_heel = PRISM_L;
    assert_int_equal(sb_section_massprops(p, PRISM_RHO, 0.0, 0.0, 0.0, 0.0, 0.0, &p->mp), SB_OK);
}

static sb_launch_in prism_inputs(const sb_petal *p)
{
    sb_launch_in in;
    sb_launch_defaults(p, &in);
    in.p_b = P_B_REF;
    in.m_d = 0.191;
    in.sigma_y = SIGMA_Y_7075_T6;
    return in;
}

/* Grooves over the whole length: t L = F - m a, so N(xi) = F - a rho A (L - xi) - t (L - xi)
 * = F xi / L for any a, and sigma = p_b xi / L. */
static void test_prismatic_petal_axial_force_is_linear_in_xi(void **state)
{
    (void)state;
    sb_petal p;
    prismatic(&p);
    sb_launch_in in = prism_inputs(&p);
    assert_int_equal(in.n, 3);
    assert_rel(in.l_intro, PRISM_RB - PRISM_RP, TOL_EXACT, "default l_intro: the wall");
    sb_launch_out out;
    check_ok(&p, &in, &out);
    double A = p.zeta * (PRISM_RB * PRISM_RB - PRISM_RP * PRISM_RP), F = P_B_REF * A;
    double m = PRISM_RHO * A * PRISM_L;
    double a = P_B_REF * SB_PI * PRISM_RB * PRISM_RB / (0.191 + 3.0 * m);
    assert_rel(out.m_petal, m, TOL_EXACT, "prism mass");
    assert_rel(out.a, a, TOL_EXACT, "setback");
    assert_rel(out.l_g, PRISM_L, TOL_EXACT, "groove length");
    assert_rel(out.t, (F - m * a) / PRISM_L, TOL_EXACT, "traction");
    assert_rel(out.tau, out.t / (2.0 * p.zeta * PRISM_RP * 0.5), TOL_EXACT, "groove shear");
    for (int k = 0; k < SB_LAUNCH_NSTATIONS; k++) {
        double x = PRISM_L * k / (SB_LAUNCH_NSTATIONS - 1);
        assert_abs(out.xi[k], x, TOL_EXACT * PRISM_L, "station");
        assert_rel(out.area[k], A, TOL_EXACT, "area");
        assert_abs(out.m_behind[k], PRISM_RHO * A * (PRISM_L - x), TOL_EXACT * m, "m_behind");
        assert_abs(out.N[k], F * x / PRISM_L, TOL_EXACT * F, "N = F xi / L");
        assert_abs(out.sigma[k], P_B_REF * x / PRISM_L, TOL_EXACT * P_B_REF, "sigma");
    }
    /* the wall check: sigma rises to the rear, so it peaks where the checked zone ends */
    double x_end = PRISM_L - in.l_intro;
    assert_rel(out.xi_wall, x_end, TOL_EXACT, "governing station at L - l_intro");
    assert_rel(out.sigma_max, P_B_REF * x_end / PRISM_L, TOL_EXACT, "largest sigma");
    assert_rel(out.wall_stress_margin, SIGMA_Y_7075_T6 / out.sigma_max - 1.0, TOL_EXACT,
               "wall margin");
}

/* Grooves over [g0, g1] only: N(xi) = F - a rho A (L - xi) - t |[max(xi, g0), g1]|, piecewise
 * linear, with its kinks at the grooves' ends. */
static void test_prismatic_petal_with_partial_grooves_is_piecewise_linear(void **state)
{
    (void)state;
    sb_petal p;
    prismatic(&p);
    sb_launch_in in = prism_inputs(&p);
    const double g0 = 10.0 * SB_M_PER_MM, g1 = 30.0 * SB_M_PER_MM;
    in.xi_g0 = g0;
    in.xi_g1 = g1;
    in.l_intro = 0.0;
    sb_launch_out out;
    check_ok(&p, &in, &out);
    double A = p.zeta * (PRISM_RB * PRISM_RB - PRISM_RP * PRISM_RP), F = P_B_REF * A;
    double m = PRISM_RHO * A * PRISM_L, a = out.a, t = (F - m * a) / (g1 - g0);
    assert_rel(out.t, t, TOL_EXACT, "traction over 20 mm");
    double smax = 0.0, at = 0.0;
    for (int k = 0; k < SB_LAUNCH_NSTATIONS; k++) {
        double x = out.xi[k];
        double lg = fmax(0.0, g1 - fmax(x, g0));
        double N = F - a * PRISM_RHO * A * (PRISM_L - x) - t * lg;
        assert_abs(out.lg_behind[k], lg, TOL_EXACT * PRISM_L, "groove aft of xi");
        assert_abs(out.N[k], N, TOL_EXACT * F, "N piecewise linear");
        if (fabs(N / A) > smax) {
            smax = fabs(N / A);
            at = x;
        }
    }
    /* with l_intro = 0 the rear face itself, sigma = p_b, is the largest (the grooves unload
     * faster than the inertia loads) */
    assert_rel(out.sigma[SB_LAUNCH_NSTATIONS - 1], P_B_REF, TOL_EXACT, "sigma at the rear");
    assert_rel(out.sigma_max, smax, TOL_EXACT, "largest sigma");
    assert_rel(out.xi_wall, at, TOL_EXACT, "its station");
}

/* ---- mass aft of a station: the front part is a shorter petal ---- */

/* Cut at xi behind the scoop's foot and the cavity, the part ahead of xi is the same design
 * with petal_length xi: its mass, from geometry.c's Green's-theorem integration, is
 * m_petal - m_behind(xi). */
static void test_mass_behind_equals_mass_less_shorter_petal(void **state)
{
    (void)state;
    const char *names[] = {"conventional", "lift-hole"};
    for (size_t i = 0; i < 2; i++) {
        checked c;
        check_named(names[i], &c);
        const sb_geometry *g = &c.d.geom;
        double behind_of = g->has_cavity ? g->xi_c + g->cav_l : c.p.xi_w0;
        int stations = 0;
        for (int k = 1; k < SB_LAUNCH_NSTATIONS - 1; k++) {
            if (!(c.out.xi[k] > behind_of + SB_M_PER_MM)) continue;
            sb_design short_d = c.d;
            short_d.geom.L = c.out.xi[k];
            sb_petal sp;
            build(&short_d, &sp);
            assert_abs(c.out.m_behind[k], c.p.mp.mass - sp.mp.mass, TOL_EXACT * c.p.mp.mass,
                       names[i]);
            stations++;
        }
        assert_true(stations > 40);
    }
}

/* ---- equilibrium of every petal and of the package ---- */

static void print_figures(const char *name, const sb_launch_out *o)
{
    printf("%s: m %.2f g, setback %.4g m/s^2 = %.0f g, l_g %.3f mm, t %.4g N/m, tau %.1f MPa, "
           "groove_shear_margin %.3f, sigma_max %.1f MPa at %.2f mm (zone to %.2f mm), "
           "wall_stress_margin %.3f, strength_margin %.3f (%s at %.2f mm)\n",
           name, o->m_petal * SB_G_PER_KG, o->a, o->a_g, o->l_g * SB_MM_PER_M, o->t, o->tau * 1e-6,
           o->groove_shear_margin, o->sigma_max * 1e-6, o->xi_wall * SB_MM_PER_M,
           o->xi_check_end * SB_MM_PER_M, o->wall_stress_margin, o->strength_margin,
           sb_launch_governing_name(o->governing), o->xi_governing * SB_MM_PER_M);
}

static void assert_equilibrium(const char *name, const checked *c)
{
    const sb_petal *p = &c->p;
    const sb_launch_in *in = &c->in;
    const sb_launch_out *o = &c->out;
    assert_abs(o->residual_petal, 0.0, TOL_EXACT, name);
    assert_abs(o->residual_package, 0.0, TOL_EXACT, name);
    assert_rel(o->m_behind_front, p->mp.mass, TOL_EXACT, name);
    /* N at the front vanishes, at the rear it is the rear face's load: sigma = p_b */
    assert_abs(o->N[0], 0.0, TOL_EXACT * o->F_rear, name);
    assert_rel(o->N[SB_LAUNCH_NSTATIONS - 1], o->F_rear, TOL_EXACT, name);
    assert_rel(o->sigma[SB_LAUNCH_NSTATIONS - 1], in->p_b, TOL_EXACT, name);
    /* the package: n t l_g + p_b pi r_p^2 = m_d a, and the setback from the total mass */
    double n = in->n, drive = in->p_b * SB_PI * o->R_b * o->R_b;
    assert_rel(o->a * (in->m_d + n * o->m_petal), drive, TOL_EXACT, name);
    assert_rel(n * o->t * o->l_g + in->p_b * SB_PI * p->r_p * p->r_p, in->m_d * o->a, TOL_EXACT,
               name);
}

static void test_equilibrium_of_every_shipped_petal_and_package(void **state)
{
    (void)state;
    for (size_t i = 0; i < NSHIPPED; i++) {
        checked c;
        check_named(shipped[i], &c);
        const sb_geometry *g = &c.d.geom;
        assert_int_equal(c.in.n, 3);
        assert_rel(c.out.R_b, g->R_b, TOL_EXACT, "bore radius");
        double wf = g->leading_edge == SB_LE_RING && g->xi_ls > 0 ? g->web_fraction : 0;
        assert_abs(c.out.web_fraction, wf, TOL_EXACT, "web fraction recovered");
        assert_equilibrium(shipped[i], &c);
        print_figures(shipped[i], &c.out);
    }
}

/* A mass set directly is a uniform density scale: the integrated mass follows it. */
static void test_mass_set_directly_scales_the_mass_behind(void **state)
{
    (void)state;
    for (int variant = 0; variant < 2; variant++) {
        checked c;
        load("lift-hole", &c.d);
        sb_mass_override *m = &c.d.mass;
        if (variant == 0) {
            m->petal_mass = 0.010;
        } else {
            m->has_explicit = 1;
            m->mass = 0.012;
            m->xi_cg = 25.0 * SB_M_PER_MM;
            m->r_cg = 8.0 * SB_M_PER_MM;
            m->Iyy = 2e-6;
        }
        check_design(&c);
        assert_rel(c.out.m_petal, variant == 0 ? 0.010 : 0.012, TOL_EXACT, "mass set");
        assert_equilibrium(variant == 0 ? "petal_mass" : "explicit", &c);
        assert_abs(c.out.web_fraction, 0.2, TOL_EXACT, "web fraction under a scaled density");
    }
}

/* ---- the issue's hand values ---- */

/* Issue #24: with p_b 350 MPa, the 0.191 kg dart and 7075-T6, the conventional reference petal
 * (designs/conventional.yaml, the model contract's section 9 table) has 37.9 mm of grooves and
 * tau about 245 MPa; the lift-hole reference (designs/lift-hole.yaml: scoop foot at 22.0 mm,
 * cavity 22.2-30.2 mm) 15 mm and about 660 MPa. */
static void test_issue_hand_values_from_the_reference_designs(void **state)
{
    (void)state;
    const struct {
        const char *name;
        double l_g_mm, tau_MPa;
    } ref[] = {{"conventional", 37.9, 245.0}, {"lift-hole", 15.0, 660.0}};
    for (size_t i = 0; i < 2; i++) {
        checked c;
        check_named(ref[i].name, &c);
        assert_abs(c.in.m_d, 0.191, 0.0005, "the discard's default dart");
        const sb_geometry *g = &c.d.geom;
        /* the grooves: the inner face from the scoop's foot to the heel, less the cavity */
        double xi_a = g->xi_ls + (g->r_s - g->r_p) / tan(g->delta_s);
        double l_g = g->L - xi_a - (g->has_cavity ? g->cav_l : 0.0);
        assert_rel(c.out.l_g, l_g, TOL_EXACT, "l_g from the reference dimensions");
        assert_abs(c.out.l_g * SB_MM_PER_M, ref[i].l_g_mm, TOL_HAND_LG_MM, ref[i].name);
        /* the model's equations by hand, on geometry.c's mass */
        double zeta = g->sector / 2.0, m = c.p.mp.mass;
        double a = P_B_REF * SB_PI * g->R_b * g->R_b / (c.in.m_d + 3.0 * m);
        double t = (P_B_REF * zeta * (g->R_b * g->R_b - g->r_p * g->r_p) - m * a) / l_g;
        double tau = t / (2.0 * zeta * g->r_p * 0.5);
        assert_rel(c.out.tau, tau, TOL_EXACT, "tau by hand");
        assert_rel(c.out.tau * 1e-6, ref[i].tau_MPa, TOL_HAND_TAU, ref[i].name);
        assert_rel(c.out.groove_shear_margin, SIGMA_Y_7075_T6 / (sqrt(3.0) * tau) - 1.0, TOL_EXACT,
                   "groove margin");
    }
}

/* ---- the trends of the design variables ---- */

/* Moving the lift petal's scoop aft shortens the grooves and lightens the petal: tau rises. */
static void test_groove_shear_rises_as_the_scoop_moves_aft(void **state)
{
    (void)state;
    checked c;
    load("lift", &c.d);
    double prev_tau = 0.0, prev_lg = INFINITY;
    for (double pos_mm = 4.0; pos_mm <= 20.0; pos_mm += 2.0) {
        c.d.geom.xi_ls = pos_mm * SB_M_PER_MM;
        check_design(&c);
        assert_true(c.out.l_g < prev_lg);
        assert_true(c.out.tau > prev_tau);
        prev_tau = c.out.tau;
        prev_lg = c.out.l_g;
    }
}

static void test_groove_shear_rises_as_the_cavity_lengthens(void **state)
{
    (void)state;
    checked c;
    load("lift-hole", &c.d);
    double prev_tau = 0.0;
    for (double len_mm = 2.0; len_mm <= 14.0; len_mm += 2.0) {
        c.d.geom.cav_l = len_mm * SB_M_PER_MM;
        check_design(&c);
        assert_rel(c.out.l_g, c.d.geom.L - c.p.xi_w0 - c.d.geom.cav_l, TOL_EXACT,
                   "l_g less the cavity");
        assert_true(c.out.tau > prev_tau);
        prev_tau = c.out.tau;
    }
}

/* A shallow cavity leaves the largest stress at the end of the checked zone; a deep one thins
 * the wall until its station governs the wall check. The lift-hole cavity lies ahead of most of
 * the grooves, where little axial force is left, so there the groove shear still governs the
 * strength margin; the same cavity aft on the conventional petal, where the grooves behind it
 * have not yet unloaded the wall, governs the strength margin too. */
static void assert_wall_station_in_cavity(const checked *c)
{
    const sb_geometry *g = &c->d.geom;
    const sb_launch_out *o = &c->out;
    assert_true(o->xi_wall > g->xi_c && o->xi_wall < g->xi_c + g->cav_l);
    /* the largest |sigma| is a maximum: no station of the profile exceeds it */
    for (int k = 0; k < SB_LAUNCH_NSTATIONS; k++)
        if (o->xi[k] <= o->xi_check_end) assert_true(fabs(o->sigma[k]) <= o->sigma_max);
}

static void test_a_deep_cavity_governs_the_wall_check(void **state)
{
    (void)state;
    checked c;
    load("lift-hole", &c.d);
    c.d.geom.cav_h = 1.0 * SB_M_PER_MM;
    check_design(&c);
    assert_rel(c.out.xi_wall, c.out.xi_check_end, TOL_EXACT, "shallow: the zone's end");
    c.d.geom.cav_h = 7.5 * SB_M_PER_MM; /* a 1 mm wall over the cavity */
    check_design(&c);
    assert_wall_station_in_cavity(&c);
    assert_int_equal(c.out.governing, SB_LAUNCH_GROOVE_SHEAR);
    print_figures("lift-hole, 1 mm wall", &c.out);

    load("conventional", &c.d);
    c.d.geom.has_cavity = 1;
    c.d.geom.xi_c = 30.0 * SB_M_PER_MM;
    c.d.geom.cav_l = 6.0 * SB_M_PER_MM;
    c.d.geom.cav_h = 6.0 * SB_M_PER_MM; /* a 2.5 mm wall */
    check_design(&c);
    assert_wall_station_in_cavity(&c);
    const sb_launch_out *o = &c.out;
    assert_int_equal(o->governing, SB_LAUNCH_WALL_STRESS);
    assert_rel(o->xi_governing, o->xi_wall, 0.0, "governing station");
    assert_rel(o->strength_margin, o->wall_stress_margin, 0.0, "strength margin");
    assert_true(o->wall_stress_margin < o->groove_shear_margin);
    print_figures("conventional, cavity 30-36 mm, 2.5 mm wall", o);
}

/* tau and |sigma| are proportional to p_b (the setback is): the margins fall as p_b rises and
 * rise with sigma_y, tau unchanged by it. */
static void test_margins_monotonic_in_base_pressure_and_yield_strength(void **state)
{
    (void)state;
    for (size_t i = 0; i < NSHIPPED; i++) {
        checked c;
        check_named(shipped[i], &c);
        sb_launch_in *in = &c.in;
        const sb_launch_out *o = &c.out;
        double prev_tau = 0.0, prev_margin = INFINITY;
        for (double pb = 50e6; pb <= 800e6; pb += 50e6) {
            in->p_b = pb;
            check_ok(&c.p, in, &c.out);
            assert_true(o->tau > prev_tau);
            assert_true(o->strength_margin < prev_margin);
            assert_rel(o->tau / pb, o->t / pb / (2.0 * c.p.zeta * c.p.r_p * in->f_e), TOL_EXACT,
                       "tau linear");
            prev_tau = o->tau;
            prev_margin = o->strength_margin;
        }
        in->p_b = P_B_REF;
        double tau0 = 0.0;
        prev_margin = -INFINITY;
        for (double sy = 200e6; sy <= 800e6; sy += 50e6) {
            in->sigma_y = sy;
            check_ok(&c.p, in, &c.out);
            if (tau0 == 0.0) tau0 = o->tau;
            assert_rel(o->tau, tau0, 0.0, "tau independent of sigma_y");
            assert_true(o->strength_margin > prev_margin);
            prev_margin = o->strength_margin;
        }
    }
}

/* ---- bad inputs: one located line each ---- */

typedef struct bad_case {
    const char *design;
    void (*set)(sb_launch_in *in);
    const char *message;
} bad_case;

static void pb_negative(sb_launch_in *in)
{
    in->p_b = -1e6;
}
static void pb_unset(sb_launch_in *in)
{
    in->p_b = 0.0;
}
static void md_unset(sb_launch_in *in)
{
    in->m_d = 0.0;
}
static void md_nan(sb_launch_in *in)
{
    in->m_d = NAN;
}
static void n_overlap(sb_launch_in *in)
{
    in->n = 4;
}
static void n_zero(sb_launch_in *in)
{
    in->n = 0;
}
static void sy_negative(sb_launch_in *in)
{
    in->sigma_y = -5e6;
}
static void sf_below_one(sb_launch_in *in)
{
    in->SF = 0.5;
}
static void groove_ahead(sb_launch_in *in)
{
    in->xi_g0 = 2.0 * SB_M_PER_MM;
}
static void groove_behind_heel(sb_launch_in *in)
{
    in->xi_g1 = 50.0 * SB_M_PER_MM;
}
static void groove_reversed(sb_launch_in *in)
{
    in->xi_g0 = 30.0 * SB_M_PER_MM;
    in->xi_g1 = 20.0 * SB_M_PER_MM;
}
static void groove_in_cavity(sb_launch_in *in)
{
    in->xi_g0 = 23.0 * SB_M_PER_MM;
    in->xi_g1 = 29.0 * SB_M_PER_MM;
}
static void fe_zero(sb_launch_in *in)
{
    in->f_e = 0.0;
}
static void fe_above_one(sb_launch_in *in)
{
    in->f_e = 1.5;
}
static void intro_whole_petal(sb_launch_in *in)
{
    in->l_intro = 45.0 * SB_M_PER_MM;
}
static void intro_negative(sb_launch_in *in)
{
    in->l_intro = -1.0 * SB_M_PER_MM;
}

static void test_bad_inputs_give_located_messages(void **state)
{
    (void)state;
    const bad_case cases[] = {
        {"conventional", pb_negative, "launch.base_pressure_MPa = -1: out of range (allowed: > 0)"},
        {"conventional", pb_unset, "launch.base_pressure_MPa: not set (allowed: > 0)"},
        {"conventional", md_unset, "launch.dart_mass_kg: not set (allowed: > 0)"},
        {"conventional", md_nan, "launch.dart_mass_kg = nan: out of range (allowed: > 0)"},
        {"conventional", n_overlap,
         "launch.petals = 4: out of range (allowed: 1 to 3, petals x geometry.sector_angle_deg "
         "120 <= 360)"},
        {"conventional", n_zero,
         "launch.petals = 0: out of range (allowed: 1 to 3, petals x geometry.sector_angle_deg "
         "120 <= 360)"},
        {"conventional", sy_negative,
         "launch.yield_strength_MPa = -5: out of range (allowed: > 0)"},
        {"conventional", sf_below_one, "launch.safety_factor = 0.5: out of range (allowed: >= 1)"},
        /* the conventional inner face runs from 5 / tan(35 deg) = 7.14074 mm to 45 mm */
        {"conventional", groove_ahead,
         "launch.groove_start_mm = 2: off the inner face (allowed: 7.14074 to 45)"},
        {"conventional", groove_behind_heel,
         "launch.groove_end_mm = 50: off the inner face (allowed: 7.14074 to 45)"},
        {"conventional", groove_reversed,
         "launch.groove_end_mm = 20: not behind launch.groove_start_mm = 30 (allowed: > 30)"},
        {"lift-hole", groove_in_cavity,
         "launch.groove_end_mm = 29: the grooves from 23 mm lie under the cavity (22.2 to 30.2 "
         "mm), which has no groove contact (allowed: grooves reaching past the cavity)"},
        {"conventional", fe_zero,
         "launch.engagement_factor = 0: out of range (allowed: 0 < f_e <= 1)"},
        {"conventional", fe_above_one,
         "launch.engagement_factor = 1.5: out of range (allowed: 0 < f_e <= 1)"},
        {"conventional", intro_whole_petal,
         "launch.load_introduction_mm = 45: out of range (allowed: 0 <= l < 45, the petal's "
         "length)"},
        {"conventional", intro_negative,
         "launch.load_introduction_mm = -1: out of range (allowed: 0 <= l < 45, the petal's "
         "length)"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        checked c;
        check_named(cases[i].design, &c);
        cases[i].set(&c.in);
        char err[1024] = "";
        assert_int_equal(sb_launch_check(&c.p, &c.in, &c.out, err, sizeof err), SB_ERR_INPUT);
        assert_string_equal(err, cases[i].message);
    }
    /* a petal that was not built */
    sb_petal none;
    memset(&none, 0, sizeof none);
    sb_launch_in in;
    sb_launch_defaults(&none, &in);
    in.p_b = P_B_REF;
    in.m_d = 0.191;
    in.sigma_y = SIGMA_Y_7075_T6;
    sb_launch_out out;
    char err[1024] = "";
    assert_int_equal(sb_launch_check(&none, &in, &out, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(err, "petal: not a built petal (0 vertices, mass 0 kg) (allowed: a petal "
                             "from sb_petal_build)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_prismatic_petal_axial_force_is_linear_in_xi),
        cmocka_unit_test(test_prismatic_petal_with_partial_grooves_is_piecewise_linear),
        cmocka_unit_test(test_mass_behind_equals_mass_less_shorter_petal),
        cmocka_unit_test(test_equilibrium_of_every_shipped_petal_and_package),
        cmocka_unit_test(test_mass_set_directly_scales_the_mass_behind),
        cmocka_unit_test(test_issue_hand_values_from_the_reference_designs),
        cmocka_unit_test(test_groove_shear_rises_as_the_scoop_moves_aft),
        cmocka_unit_test(test_groove_shear_rises_as_the_cavity_lengthens),
        cmocka_unit_test(test_a_deep_cavity_governs_the_wall_check),
        cmocka_unit_test(test_margins_monotonic_in_base_pressure_and_yield_strength),
        cmocka_unit_test(test_bad_inputs_give_located_messages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
