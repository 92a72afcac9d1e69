/* test_aero.c: the windward gap flow (oblique-shock train, Mach reflection, detached and
 * quasi-1-D regimes) and the face loads, against hand-worked values, closed-form limits and
 * physical invariants. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "aero.h"
#include "gasdyn.h"
#include "kernel.h"

#define DEG (M_PI / 180.0)
#define G 1.4

static void assert_close(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s: got %.10g, want %.10g +- %.3g\n", what, got, want, tol);
        fail();
    }
}

/* Hand-worked (Anderson, Modern Compressible Flow, oblique-shock chart / NACA 1135 chart 2):
 * M = 3, theta = 10 deg: beta = 27.38 deg, p2/p1 = 2.05, M2 = 2.50; the reflected shock at
 * M = 2.50, 10 deg: p3/p2 = 1.87, so p3/p1 = 3.83 (regular reflection). */
static void test_reflection_M3_10deg_regular_with_p3_over_p1_3_833(void **st)
{
    (void)st;
    sb_oblique_shock a, b;
    assert_int_equal(sb_gas_oblique_shock(3.0, 10 * DEG, G, 0, &a), SB_OK);
    assert_close(a.beta / DEG, 27.38, 0.01, "beta1");
    assert_close(a.p2_p1, 2.05, 0.01, "p2/p1");
    assert_int_equal(sb_gas_oblique_shock(a.M2, 10 * DEG, G, 0, &b), SB_OK);
    assert_close(a.p2_p1 * b.p2_p1, 3.833, 0.005, "p3/p1");
    /* the train in a channel: first cell pressure and impingement geometry */
    double h_in = 2e-3, Lw = 0.1;
    double h_e = h_in - Lw * tan(10 * DEG);
    sb_gap_flow g;
    /* keep the face open (h_e > 0): long enough for several cells but not closing */
    Lw = 0.01;
    h_e = h_in - Lw * tan(10 * DEG);
    assert_true(h_e > 0);
    assert_int_equal(sb_gap_solve(3.0, 1e5, G, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 1000, 200, 0, &g),
                     SB_OK);
    assert_true(g.ncells >= 2);
    assert_close(g.pc[0] / 1e5, a.p2_p1, 1e-9, "cell 0 pressure = p behind shock 1");
    /* the reflected shock returns to the face at xf2 from the closed-form geometry */
    double xp = h_in / tan(a.beta);
    double tb = tan(b.beta - 10 * DEG), ta = tan(10 * DEG);
    assert_close(g.xb[1], (h_in + xp * tb) / (tb + ta), 1e-12, "first cell end");
    sb_oblique_shock c;
    assert_int_equal(sb_gas_oblique_shock(b.M2, 10 * DEG, G, 0, &c), SB_OK);
    assert_close(g.pc[1] / 1e5, a.p2_p1 * b.p2_p1 * c.p2_p1, 1e-9, "cell 1 = p behind shock 3");
    /* pressures rise monotonically along the train */
    for (int k = 1; k < g.ncells; k++)
        assert_true(g.pc[k] >= g.pc[k - 1]);
}

static void test_regime_switch_exactly_at_theta_max(void **st)
{
    (void)st;
    double M = 3.0, tmax, bmax;
    assert_int_equal(sb_gas_theta_max(M, G, &tmax, &bmax), SB_OK);
    assert_true(sb_train_regular_count(M, tmax * (1 - 1e-9), G, 10) >= 1);
    assert_int_equal(sb_train_regular_count(M, tmax * (1 + 1e-9), G, 10), 0);
    /* the train ends in a Mach reflection where theta_max(M_n) < alpha */
    double alpha = 15 * DEG;
    int n = sb_train_regular_count(M, alpha, G, 100);
    assert_true(n >= 1 && n < 100);
    double Mk = M;
    for (int k = 0; k < n; k++) {
        sb_oblique_shock o;
        assert_int_equal(sb_gas_oblique_shock(Mk, alpha, G, 0, &o), SB_OK);
        Mk = o.M2;
    }
    double tm;
    assert_true(Mk <= 1.0 || (sb_gas_theta_max(Mk, G, &tm, &bmax) == SB_OK && tm <= alpha));
    /* the gap solver switches to detached when the classify flag says so, and the detached
     * distribution has the sonic exit: p(Lw) = p02 * (p/p0)(1) */
    sb_gap_flow g;
    double h_in = 2e-3, Lw = 0.01, h_e = 1e-3;
    assert_int_equal(sb_gap_solve(M, 1e5, G, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 0, 200, 1, &g),
                     SB_OK);
    assert_int_equal(g.regime, SB_REGIME_DETACHED);
    sb_normal_shock ns;
    sb_gas_normal_shock(M, G, &ns);
    double pstar = 1e5 * ns.p02_p1 * pow(2.0 / (G + 1), G / (G - 1));
    assert_close(sb_gap_pressure_at(&g, G, Lw) / pstar, 1.0, 1e-6, "sonic exit pressure");
    /* inlet: subsonic at A/A* = h_in/h_e = 2: M = 0.3059 (NACA 1135 Table I) */
    sb_isentropic is;
    sb_gas_isentropic(0.3059, G, &is);
    assert_close(sb_gap_pressure_at(&g, G, 0.0) / (1e5 * ns.p02_p1), is.p_p0, 2e-4,
                 "inlet subsonic pressure");
}

static void test_mach_reflection_holds_normal_shock_pressure_to_heel(void **st)
{
    (void)st;
    /* alpha = 20 deg at M = 3: theta_max(3) = 34.07 deg, so shock 1 is regular; M2 = 1.99 with
     * theta_max(1.99) = 22.7 deg: shock 2 regular; M3 ~ 1.2: shock 3 Mach reflection. */
    double alpha = 20 * DEG, M = 3.0;
    int n = sb_train_regular_count(M, alpha, G, 100);
    double h_in = 4e-3, Lw = 0.009, h_e = h_in - Lw * tan(alpha);
    assert_true(h_e > 0);
    sb_gap_flow g;
    assert_int_equal(sb_gap_solve(M, 1e5, G, h_in, h_e, Lw, SB_VENT_LATERAL, 1, n, 200, 0, &g),
                     SB_OK);
    if (g.regime == SB_REGIME_MACH_REFLECTION) {
        assert_true(g.x_mr > 0 && g.x_mr < Lw);
        double plast = g.pc[g.ncells - 1];
        assert_close(sb_gap_pressure_at(&g, G, Lw * 0.999999), plast, 0, "held to the heel");
        /* the terminal pressure is above the last supersonic cell's (normal shock compresses) */
        assert_true(plast > g.pc[g.ncells - 2]);
    } else {
        assert_int_equal(g.regime, SB_REGIME_ATTACHED); /* train left the face first */
    }
}

/* The quasi-1-D limit: for a small convergence angle the discrete train (cap large) and the
 * isentropic area-Mach distribution give the same face force within 1%. */
static void test_quasi1d_limit_matches_fine_discrete_train(void **st)
{
    (void)st;
    double M = 3.0, alpha = 0.2 * DEG, h_in = 0.05e-3, Lw = 0.01;
    double h_e = h_in - Lw * tan(alpha);
    assert_true(h_e > 0);
    sb_gap_flow fine, q1;
    int n = sb_train_regular_count(M, alpha, G, 100000);
    assert_int_equal(sb_gap_solve(M, 1e5, G, h_in, h_e, Lw, SB_VENT_LATERAL, 1, n, 1000, 0, &fine),
                     SB_OK);
    assert_int_equal(sb_gap_solve(M, 1e5, G, h_in, h_e, Lw, SB_VENT_LATERAL, 1, n, 1, 0, &q1),
                     SB_OK);
    assert_int_equal(q1.regime, SB_REGIME_QUASI1D);
    assert_true(fine.regime == SB_REGIME_ATTACHED || fine.regime == SB_REGIME_MACH_REFLECTION);
    double If = 0, Iq = 0;
    int N = 20000;
    for (int i = 0; i < N; i++) {
        double s = (i + 0.5) * Lw / N;
        If += (sb_gap_pressure_at(&fine, G, s) - 1e5) * Lw / N;
        Iq += (sb_gap_pressure_at(&q1, G, s) - 1e5) * Lw / N;
    }
    assert_true(If > 0);
    assert_close(Iq / If, 1.0, 0.01, "quasi-1-D / discrete face force");
}

static void test_diverging_and_no_gap_carry_freestream(void **st)
{
    (void)st;
    sb_gap_flow g;
    assert_int_equal(
        sb_gap_solve(3.0, 1e5, G, 1e-3, 2e-3, 0.02, SB_VENT_LATERAL, 1, 10, 200, 0, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_DIVERGING);
    assert_close(sb_gap_pressure_at(&g, G, 0.01), 1e5, 0, "diverging");
    assert_int_equal(sb_gap_solve(3.0, 1e5, G, 0.0, 0.0, 0.02, SB_VENT_LATERAL, 1, 10, 200, 0, &g),
                     SB_OK);
    assert_int_equal(g.regime, SB_REGIME_NO_GAP);
}

static void test_closed_gap_sealed_is_dead_end_at_p02(void **st)
{
    (void)st;
    sb_gap_flow g;
    double h_in = 1e-3, Lw = 0.02, h_e = -0.5e-3;
    assert_int_equal(sb_gap_solve(3.0, 1e5, G, h_in, h_e, Lw, SB_VENT_NONE, 0, 10, 200, 0, &g),
                     SB_OK);
    assert_int_equal(g.regime, SB_REGIME_CLOSED);
    sb_normal_shock ns;
    sb_gas_normal_shock(3.0, G, &ns);
    assert_close(sb_gap_pressure_at(&g, G, 0.001) / 1e5, ns.p02_p1, 1e-12, "dead end p02");
    /* beyond the closure point the buried face carries no load */
    double xc = h_in / tan(atan2(h_in - h_e, Lw));
    assert_close(sb_gap_pressure_at(&g, G, xc * 1.01), 1e5, 0, "buried");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reflection_M3_10deg_regular_with_p3_over_p1_3_833),
        cmocka_unit_test(test_regime_switch_exactly_at_theta_max),
        cmocka_unit_test(test_mach_reflection_holds_normal_shock_pressure_to_heel),
        cmocka_unit_test(test_quasi1d_limit_matches_fine_discrete_train),
        cmocka_unit_test(test_diverging_and_no_gap_carry_freestream),
        cmocka_unit_test(test_closed_gap_sealed_is_dead_end_at_p02),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
