/* test_gasdyn.c: the gas-dynamics library (gasdyn.h) against published tables, plus round trips,
 * limits and the domain errors. gamma = 1.4 unless a test says otherwise.
 *
 * Sources of the numbers written below:
 *  [T1]  NACA Report 1135 (Ames Research Staff, 1953), Table I, isentropic flow and
 *        Prandtl-Meyer angle, five significant figures.
 *  [T2]  NACA Report 1135, Table II, normal shock (p2/p1, rho2/rho1, T2/T1, pt2/pt1, p1/pt2, M2),
 *        five significant figures.
 *  [A1]  Anderson, Modern Compressible Flow, Appendix A (isentropic; p0/p, rho0/rho, T0/T, A/A*)
 *        and Appendix B (normal shock, p02/p1), four significant figures.
 *  [BM]  Bar-Meir, Fundamentals of Compressible Fluid Mechanics (Potto project), table of the
 *        maximum deflection of the oblique shock, delta_max in degrees to four decimals.
 *  [SY]  University of Sydney Compressible Flow Tables, Part 4, oblique shock waves, weak
 *        solution, gamma = 7/5: wave angle to 0.01 deg, M2 and p2/p1 to three decimals
 *        (computed from the NACA 1135 relations; NACA 1135 itself gives oblique shocks as charts
 *        only). Rows near detachment included (M1 = 1.3, 6 deg: 0.2 deg below theta_max); four rows
 *        of the table that the 40-digit recomputation contradicts beyond their printed digits
 *        (1.10/1, 1.15/2, 1.25/5 and 1.30/2 deg) are left out.
 *  [CC]  Cengel & Cimbala, Fluid Mechanics, example "Oblique shock calculations": M1 = 2,
 *        theta = 10 deg: beta 39.3 / 83.7 deg, p2 = 128 / 333 kPa from p1 = 75.0 kPa, M2 = 1.64.
 *  [HW]  the project's hand-worked values (issue): M1 = 3, theta = 10 deg: beta = 27.38 deg,
 *        p2/p1 = 2.0545, M2 = 2.505; regular reflection at 10 deg: p3/p1 = 3.83.
 * Every value was also recomputed independently (40-digit arithmetic) before being written here;
 * the tests compare against the numbers as printed, to half a unit of their last digit. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "sabot/gasdyn.h"

#define G SB_GAMMA_AIR
#define DEG (3.14159265358979323846 / 180.0)

/* |x - want| <= tol, with a readable failure. */
#define assert_near(x, want, tol, what) check_near((x), (want), (tol), (what), __FILE__, __LINE__)

static void check_near(double x, double want, double tol, const char *what, const char *file,
                       int line)
{
    if (!(fabs(x - want) <= tol)) {
        print_error("%s:%d: %s = %.12g, expected %.12g +- %.3g (off by %.3g)\n", file, line, what,
                    x, want, tol, x - want);
        fail();
    }
}

/* A table entry printed with `digits` significant figures: within half a unit of the last one. */
#define assert_table(x, want, digits, what)                                                        \
    check_near((x), (want), table_tol((want), (digits)), (what), __FILE__, __LINE__)

static double table_tol(double want, int digits)
{
    double e = floor(log10(fabs(want)));
    return 0.5 * pow(10.0, e - digits + 1) * (1.0 + 1e-9);
}

/* A table entry printed with a fixed number of decimals. */
#define assert_decimals(x, want, decimals, what)                                                   \
    check_near((x), (want), 0.5 * pow(10.0, -(decimals)) * (1.0 + 1e-9), (what), __FILE__, __LINE__)

/* ---- isentropic flow ---- */

static void test_isentropic_matches_naca1135_table_I(void **state)
{
    (void)state;
    /* [T1]: M, p/pt, rho/rhot, T/Tt, A/A* */
    static const struct {
        double M, p, rho, T, A;
    } row[] = {
        {0.50, 0.84302, 0.88517, 0.95238, 1.3398},   {1.10, 0.46835, 0.58170, 0.80515, 1.0079},
        {1.50, 0.27240, 0.39498, 0.68966, 1.1762},   {2.00, 0.12780, 0.23005, 0.55556, 1.6875},
        {3.00, 0.027224, 0.076226, 0.35714, 4.2346}, {5.00, 0.0018900, 0.011340, 0.16667, 25.000},
    };
    for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
        sb_isentropic r;
        assert_int_equal(sb_gas_isentropic(row[i].M, G, &r), SB_OK);
        assert_table(r.p_p0, row[i].p, 5, "p/p0");
        assert_table(r.rho_rho0, row[i].rho, 5, "rho/rho0");
        assert_table(r.T_T0, row[i].T, 5, "T/T0");
        assert_table(r.A_Astar, row[i].A, 5, "A/A*");
    }
}

static void test_isentropic_M10_matches_anderson_appendix_A(void **state)
{
    (void)state;
    /* [A1] M = 10: p0/p = 0.4244e5, rho0/rho = 0.2021e4, T0/T = 21.00, A/A* = 0.5359e3 */
    sb_isentropic r;
    assert_int_equal(sb_gas_isentropic(10.0, G, &r), SB_OK);
    assert_table(1.0 / r.p_p0, 0.4244e5, 4, "p0/p");
    assert_table(1.0 / r.rho_rho0, 0.2021e4, 4, "rho0/rho");
    assert_table(1.0 / r.T_T0, 21.00, 4, "T0/T");
    assert_table(r.A_Astar, 0.5359e3, 4, "A/A*");
}

static void test_isentropic_at_rest_and_sonic(void **state)
{
    (void)state;
    sb_isentropic r;
    assert_int_equal(sb_gas_isentropic(0.0, G, &r), SB_OK);
    assert_near(r.p_p0, 1.0, 0.0, "p/p0 at M = 0");
    assert_true(isinf(r.A_Astar) && r.A_Astar > 0.0);
    assert_int_equal(sb_gas_isentropic(1.0, G, &r), SB_OK);
    assert_near(r.A_Astar, 1.0, 1e-15, "A/A* at M = 1");
    /* [T1] M = 1: p/pt = 0.52828, T/Tt = 0.83333 */
    assert_table(r.p_p0, 0.52828, 5, "p*/p0");
    assert_table(r.T_T0, 0.83333, 5, "T*/T0");
}

static void test_mass_flow_ratio_is_inverse_area_ratio(void **state)
{
    (void)state;
    double q;
    assert_int_equal(sb_gas_mass_flow_ratio(0.0, G, &q), SB_OK);
    assert_near(q, 0.0, 0.0, "A*/A at M = 0");
    static const double Ms[] = {0.05, 0.5, 1.0, 2.0, 7.0};
    for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
        sb_isentropic r;
        assert_int_equal(sb_gas_isentropic(Ms[i], G, &r), SB_OK);
        assert_int_equal(sb_gas_mass_flow_ratio(Ms[i], G, &q), SB_OK);
        assert_near(q * r.A_Astar, 1.0, 1e-14, "(A*/A)(A/A*)");
    }
}

/* ---- area-Mach inverse ---- */

static void test_area_mach_inverse_recovers_table_I_mach(void **state)
{
    (void)state;
    double M;
    /* A/A* = 1.6875 and 25.000 are exact at M = 2 and 5 ([T1]; 27/16 and 25 in closed form) */
    assert_int_equal(sb_gas_area_mach_inverse(1.6875, G, 1, &M), SB_OK);
    assert_near(M, 2.0, 1e-13, "M(A/A* = 1.6875, supersonic)");
    assert_int_equal(sb_gas_area_mach_inverse(25.0, G, 1, &M), SB_OK);
    assert_near(M, 5.0, 1e-12, "M(A/A* = 25, supersonic)");
    /* [T1] A/A* = 4.2346 at M = 3 (dM/d(A/A*) ~ 0.36 there, table half-unit 5e-5) */
    assert_int_equal(sb_gas_area_mach_inverse(4.2346, G, 1, &M), SB_OK);
    assert_near(M, 3.0, 2e-5, "M(A/A* = 4.2346, supersonic)");
    /* [T1] subsonic: A/A* = 1.3398 at M = 0.50 and 2.9635 at M = 0.20 */
    assert_int_equal(sb_gas_area_mach_inverse(1.3398, G, 0, &M), SB_OK);
    assert_near(M, 0.5, 3e-5, "M(A/A* = 1.3398, subsonic)");
    assert_int_equal(sb_gas_area_mach_inverse(2.9635, G, 0, &M), SB_OK);
    assert_near(M, 0.2, 1e-5, "M(A/A* = 2.9635, subsonic)");
    /* the throat */
    assert_int_equal(sb_gas_area_mach_inverse(1.0, G, 0, &M), SB_OK);
    assert_near(M, 1.0, 0.0, "M(A/A* = 1)");
}

static void test_area_mach_inverse_round_trips_both_branches(void **state)
{
    (void)state;
    static const double gammas[] = {1.4, 1.1, 5.0 / 3.0};
    static const double Ms[] = {1e-4, 0.01, 0.3, 0.9, 0.999, 1.001, 1.2, 3.0, 10.0, 50.0};
    for (size_t j = 0; j < sizeof gammas / sizeof gammas[0]; j++)
        for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
            sb_isentropic r;
            double M;
            assert_int_equal(sb_gas_isentropic(Ms[i], gammas[j], &r), SB_OK);
            assert_int_equal(sb_gas_area_mach_inverse(r.A_Astar, gammas[j], Ms[i] > 1.0, &M),
                             SB_OK);
            assert_near(M, Ms[i], 1e-11 * Ms[i], "area-Mach round trip");
        }
}

/* ---- normal shock ---- */

static void test_normal_shock_matches_naca1135_table_II(void **state)
{
    (void)state;
    /* [T2]: M1, p2/p1, rho2/rho1, T2/T1, pt2/pt1, p1/pt2, M2 */
    static const struct {
        double M1, p, rho, T, pt, p1_pt2, M2;
    } row[] = {
        {1.10, 1.2450, 1.1691, 1.0649, 0.99893, 0.46886, 0.91177},
        {1.50, 2.4583, 1.8621, 1.3202, 0.92979, 0.29297, 0.70109},
        {2.00, 4.5000, 2.6667, 1.6875, 0.72087, 0.17729, 0.57735},
        {3.00, 10.333, 3.8571, 2.6790, 0.32834, 0.082912, 0.47519},
        {5.00, 29.000, 5.0000, 5.8000, 0.061716, 0.030625, 0.41523},
    };
    for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
        sb_normal_shock r;
        assert_int_equal(sb_gas_normal_shock(row[i].M1, G, &r), SB_OK);
        assert_table(r.p2_p1, row[i].p, 5, "p2/p1");
        assert_table(r.rho2_rho1, row[i].rho, 5, "rho2/rho1");
        assert_table(r.T2_T1, row[i].T, 5, "T2/T1");
        assert_table(r.p02_p01, row[i].pt, 5, "p02/p01");
        assert_table(1.0 / r.p02_p1, row[i].p1_pt2, 5, "p1/p02");
        assert_table(r.M2, row[i].M2, 5, "M2");
    }
    /* [T2] M1 = 10: p2/p1 = 116.50, rho2/rho1 = 5.7143, pt2/pt1 = 0.0030448, p1/pt2 = 0.0077389,
     * M2 = 0.38758 */
    sb_normal_shock r;
    assert_int_equal(sb_gas_normal_shock(10.0, G, &r), SB_OK);
    assert_table(r.p2_p1, 116.50, 5, "p2/p1 at M1 = 10");
    assert_table(r.rho2_rho1, 5.7143, 5, "rho2/rho1 at M1 = 10");
    assert_table(r.p02_p01, 0.0030448, 5, "p02/p01 at M1 = 10");
    assert_table(1.0 / r.p02_p1, 0.0077389, 5, "p1/p02 at M1 = 10");
    assert_table(r.M2, 0.38758, 5, "M2 at M1 = 10");
}

static void test_normal_shock_pitot_matches_anderson_appendix_B(void **state)
{
    (void)state;
    /* [A1] Appendix B, p02/p1: 5.640 at M1 = 2, 12.06 at M1 = 3, 129.2 at M1 = 10 */
    sb_normal_shock r;
    assert_int_equal(sb_gas_normal_shock(2.0, G, &r), SB_OK);
    assert_table(r.p02_p1, 5.640, 4, "p02/p1 at M1 = 2");
    assert_int_equal(sb_gas_normal_shock(3.0, G, &r), SB_OK);
    assert_table(r.p02_p1, 12.06, 4, "p02/p1 at M1 = 3");
    assert_int_equal(sb_gas_normal_shock(10.0, G, &r), SB_OK);
    assert_table(r.p02_p1, 129.2, 4, "p02/p1 at M1 = 10");
}

static void test_normal_shock_at_M1_is_identity_and_continuous(void **state)
{
    (void)state;
    sb_normal_shock r;
    assert_int_equal(sb_gas_normal_shock(1.0, G, &r), SB_OK);
    assert_near(r.M2, 1.0, 1e-15, "M2 at M1 = 1");
    assert_near(r.p2_p1, 1.0, 1e-15, "p2/p1 at M1 = 1");
    assert_near(r.rho2_rho1, 1.0, 1e-15, "rho2/rho1 at M1 = 1");
    assert_near(r.T2_T1, 1.0, 1e-15, "T2/T1 at M1 = 1");
    assert_near(r.p02_p01, 1.0, 1e-15, "p02/p01 at M1 = 1");
    /* the pitot pressure of a sonic stream is its total pressure: 1 / 0.52828 ([T1]) */
    assert_table(1.0 / r.p02_p1, 0.52828, 5, "p1/p02 at M1 = 1");
    /* M1 -> 1: ratios -> 1 linearly (p02/p01 to third order) */
    assert_int_equal(sb_gas_normal_shock(1.0 + 1e-7, G, &r), SB_OK);
    assert_near(r.M2, 1.0, 2e-7, "M2 at M1 = 1 + 1e-7");
    assert_near(r.p2_p1, 1.0, 3e-7, "p2/p1 at M1 = 1 + 1e-7");
    assert_near(r.p02_p01, 1.0, 1e-15, "p02/p01 at M1 = 1 + 1e-7");
    /* strong-shock limit: rho2/rho1 -> (g+1)/(g-1), M2 -> sqrt((g-1)/(2g)), both O(1/M1^2) */
    static const double gammas[] = {1.4, 1.2, 5.0 / 3.0};
    for (size_t i = 0; i < 3; i++) {
        double g = gammas[i];
        assert_int_equal(sb_gas_normal_shock(1e5, g, &r), SB_OK);
        assert_near(r.rho2_rho1, (g + 1.0) / (g - 1.0), 1e-6, "rho2/rho1 at M1 = 1e5");
        assert_near(r.M2, sqrt((g - 1.0) / (2.0 * g)), 1e-6, "M2 at M1 = 1e5");
    }
}

/* ---- Prandtl-Meyer ---- */

static void test_prandtl_meyer_matches_naca1135_table_I(void **state)
{
    (void)state;
    /* [T1]: M, nu (deg), mu (deg) */
    static const struct {
        double M, nu, mu;
    } row[] = {
        {1.10, 1.3362, 65.380}, {1.50, 11.905, 41.810}, {2.00, 26.380, 30.000},
        {3.00, 49.757, 19.471}, {5.00, 76.920, 11.537}, {10.0, 102.32, 5.7392},
    };
    for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
        double nu, mu;
        assert_int_equal(sb_gas_prandtl_meyer(row[i].M, G, &nu), SB_OK);
        assert_int_equal(sb_gas_mach_angle(row[i].M, &mu), SB_OK);
        assert_table(nu / DEG, row[i].nu, 5, "nu (deg)");
        assert_table(mu / DEG, row[i].mu, 5, "mu (deg)");
    }
    double nu;
    assert_int_equal(sb_gas_prandtl_meyer(1.0, G, &nu), SB_OK);
    assert_near(nu, 0.0, 0.0, "nu(1)");
}

static void test_prandtl_meyer_inverse_recovers_table_and_round_trips(void **state)
{
    (void)state;
    double M;
    /* [T1]: nu = 26.380 deg at M = 2.00 and 49.757 deg at M = 3.00 (dM/dnu ~ 0.035 and 0.071 per
     * deg there: the table's half-unit 5e-4 deg gives < 4e-5 in M) */
    assert_int_equal(sb_gas_prandtl_meyer_inverse(26.380 * DEG, G, &M), SB_OK);
    assert_near(M, 2.0, 4e-5, "M(nu = 26.380 deg)");
    assert_int_equal(sb_gas_prandtl_meyer_inverse(49.757 * DEG, G, &M), SB_OK);
    assert_near(M, 3.0, 4e-5, "M(nu = 49.757 deg)");
    assert_int_equal(sb_gas_prandtl_meyer_inverse(0.0, G, &M), SB_OK);
    assert_near(M, 1.0, 0.0, "M(nu = 0)");
    static const double gammas[] = {1.4, 1.15, 5.0 / 3.0};
    static const double Ms[] = {1.0 + 1e-8, 1.0 + 1e-5, 1.001, 1.1, 1.5, 2.5, 6.0, 20.0, 100.0};
    for (size_t j = 0; j < sizeof gammas / sizeof gammas[0]; j++)
        for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
            double nu, back;
            assert_int_equal(sb_gas_prandtl_meyer(Ms[i], gammas[j], &nu), SB_OK);
            assert_int_equal(sb_gas_prandtl_meyer_inverse(nu, gammas[j], &back), SB_OK);
            /* the forward map loses (M-1) below 1e-8 relative; above, M^2 dnu amplification */
            assert_near(back, Ms[i], 1e-12 * Ms[i] * Ms[i], "Prandtl-Meyer round trip");
        }
}

static void test_prandtl_meyer_nu_max(void **state)
{
    (void)state;
    double nu_max;
    /* (pi/2)(sqrt(6) - 1) = 130.45 deg for gamma = 1.4 ([A1], chapter 4); exactly 90 deg for 5/3 */
    assert_int_equal(sb_gas_nu_max(G, &nu_max), SB_OK);
    assert_table(nu_max / DEG, 130.45, 5, "nu_max (deg)");
    assert_int_equal(sb_gas_nu_max(5.0 / 3.0, &nu_max), SB_OK);
    assert_near(nu_max / DEG, 90.0, 1e-12, "nu_max (deg), gamma = 5/3");
    /* nu(M) approaches it from below */
    double nu;
    assert_int_equal(sb_gas_prandtl_meyer(1e6, G, &nu), SB_OK);
    assert_true(nu < 130.4541 * DEG && nu > 130.45 * DEG);
    double M;
    assert_int_equal(sb_gas_prandtl_meyer_inverse(130.0 * DEG, G, &M), SB_OK);
    assert_true(M > 10.0 && isfinite(M));
    assert_int_equal(sb_gas_prandtl_meyer(M, G, &nu), SB_OK);
    assert_near(nu / DEG, 130.0, 1e-10, "nu(M(130 deg))");
}

/* ---- oblique shock ---- */

static void test_theta_max_matches_bar_meir_table(void **state)
{
    (void)state;
    /* [BM]: M1, delta_max (deg) */
    static const struct {
        double M, theta_max;
    } row[] = {
        {1.1, 1.5152},  {1.5, 12.1127}, {2.0, 22.9735},
        {3.0, 34.0734}, {5.0, 41.1177}, {10.0, 44.4290},
    };
    for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
        double t, b;
        assert_int_equal(sb_gas_theta_max(row[i].M, G, &t, &b), SB_OK);
        assert_decimals(t / DEG, row[i].theta_max, 4, "theta_max (deg)");
    }
}

static void test_theta_max_is_a_true_maximum_and_branches_meet(void **state)
{
    (void)state;
    static const double Ms[] = {1.05, 1.5, 2.0, 3.0, 5.0, 10.0};
    for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
        double tmax, bmax, t_lo, t_hi, t_lo2, t_hi2;
        assert_int_equal(sb_gas_theta_max(Ms[i], G, &tmax, &bmax), SB_OK);
        const double h = 1e-3;
        assert_int_equal(sb_gas_oblique_deflection(Ms[i], bmax - h, G, &t_lo), SB_OK);
        assert_int_equal(sb_gas_oblique_deflection(Ms[i], bmax + h, G, &t_hi), SB_OK);
        assert_int_equal(sb_gas_oblique_deflection(Ms[i], bmax - 2 * h, G, &t_lo2), SB_OK);
        assert_int_equal(sb_gas_oblique_deflection(Ms[i], bmax + 2 * h, G, &t_hi2), SB_OK);
        assert_true(t_lo < tmax && t_hi < tmax);
        assert_true(t_lo2 < t_lo && t_hi2 < t_hi);
        /* a smooth maximum: theta falls quadratically, not linearly, away from beta_max */
        assert_true(tmax - t_lo < 0.3 * (tmax - t_lo2) && tmax - t_hi < 0.3 * (tmax - t_hi2));
        /* at theta_max the weak and strong branches meet at beta_max */
        sb_oblique_shock w, s;
        assert_int_equal(sb_gas_oblique_shock(Ms[i], tmax, G, 0, &w), SB_OK);
        assert_int_equal(sb_gas_oblique_shock(Ms[i], tmax, G, 1, &s), SB_OK);
        assert_near(w.beta, bmax, 1e-7, "weak beta at theta_max");
        assert_near(s.beta, bmax, 1e-7, "strong beta at theta_max");
        assert_near(w.theta_max, tmax, 0.0, "theta_max carried by the oblique shock");
        /* just below it they are close and on either side of beta_max */
        assert_int_equal(sb_gas_oblique_shock(Ms[i], tmax * (1.0 - 1e-9), G, 0, &w), SB_OK);
        assert_int_equal(sb_gas_oblique_shock(Ms[i], tmax * (1.0 - 1e-9), G, 1, &s), SB_OK);
        assert_true(w.beta <= bmax && s.beta >= bmax);
        assert_near(s.beta - w.beta, 0.0, 1e-3, "branch gap just below theta_max");
    }
}

static void test_sonic_deflection_gives_M2_of_one(void **state)
{
    (void)state;
    static const double Ms[] = {1.2, 1.5, 2.0, 3.0, 5.0, 10.0};
    for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
        double ts, bs, tmax, bmax;
        assert_int_equal(sb_gas_theta_sonic(Ms[i], G, &ts, &bs), SB_OK);
        assert_int_equal(sb_gas_theta_max(Ms[i], G, &tmax, &bmax), SB_OK);
        assert_true(ts < tmax && bs < bmax);
        sb_oblique_shock r;
        assert_int_equal(sb_gas_oblique_shock(Ms[i], ts, G, 0, &r), SB_OK);
        assert_near(r.beta, bs, 1e-10, "weak beta at theta_sonic");
        assert_near(r.M2, 1.0, 1e-10, "M2 at theta_sonic");
    }
}

static void test_oblique_matches_sydney_tables(void **state)
{
    (void)state;
    /* [SY]: M1, theta (deg), beta (deg), M2, p2/p1 (weak) */
    static const struct {
        double M, theta, beta, M2, p;
    } row[] = {
        {1.15, 1.0, 63.16, 1.102, 1.062}, {1.20, 1.0, 58.55, 1.158, 1.056},
        {1.20, 3.0, 64.34, 1.056, 1.198}, {1.25, 3.0, 59.13, 1.124, 1.176},
        {1.30, 5.0, 59.96, 1.090, 1.311}, {1.30, 6.0, 63.46, 1.027, 1.411},
        {1.35, 3.0, 52.22, 1.239, 1.162}, {1.35, 4.0, 53.97, 1.199, 1.224},
    };
    for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
        sb_oblique_shock r;
        assert_int_equal(sb_gas_oblique_shock(row[i].M, row[i].theta * DEG, G, 0, &r), SB_OK);
        assert_decimals(r.beta / DEG, row[i].beta, 2, "beta (deg)");
        assert_decimals(r.M2, row[i].M2, 3, "M2");
        assert_decimals(r.p2_p1, row[i].p, 3, "p2/p1");
    }
}

static void test_oblique_matches_cengel_example_both_branches(void **state)
{
    (void)state;
    /* [CC] M1 = 2, theta = 10 deg, p1 = 75.0 kPa */
    sb_oblique_shock w, s;
    assert_int_equal(sb_gas_oblique_shock(2.0, 10.0 * DEG, G, 0, &w), SB_OK);
    assert_int_equal(sb_gas_oblique_shock(2.0, 10.0 * DEG, G, 1, &s), SB_OK);
    assert_decimals(w.beta / DEG, 39.3, 1, "weak beta (deg)");
    assert_decimals(s.beta / DEG, 83.7, 1, "strong beta (deg)");
    assert_decimals(75.0 * w.p2_p1, 128.0, 0, "weak p2 (kPa)");
    assert_decimals(75.0 * s.p2_p1, 333.0, 0, "strong p2 (kPa)");
    assert_decimals(w.M2, 1.64, 2, "weak M2");
    assert_true(s.M2 < 1.0);
}

static void test_oblique_matches_hand_worked_M3_10deg_and_reflection(void **state)
{
    (void)state;
    /* [HW] incident shock: M1 = 3, theta = 10 deg */
    sb_oblique_shock a, b;
    assert_int_equal(sb_gas_oblique_shock(3.0, 10.0 * DEG, G, 0, &a), SB_OK);
    assert_decimals(a.beta / DEG, 27.38, 2, "beta (deg)");
    assert_decimals(a.p2_p1, 2.0545, 4, "p2/p1");
    assert_decimals(a.M2, 2.505, 3, "M2");
    assert_decimals(a.theta_max / DEG, 34.07, 2, "theta_max (deg)");
    /* [HW] regular reflection off a wall: the reflected shock turns the flow back by 10 deg */
    assert_int_equal(sb_gas_oblique_shock(a.M2, 10.0 * DEG, G, 0, &b), SB_OK);
    assert_near(a.p2_p1 * b.p2_p1, 3.83, 0.01, "p3/p1");
    assert_true(b.beta > a.beta);
}

static void test_oblique_round_trips_to_theta_on_both_branches(void **state)
{
    (void)state;
    static const double gammas[] = {1.4, 1.2, 5.0 / 3.0};
    static const double Ms[] = {1.0001, 1.01, 1.1, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0};
    static const double fractions[] = {1e-9, 1e-6, 1e-3, 0.1, 0.3, 0.5, 0.8, 0.95, 0.999};
    for (size_t k = 0; k < sizeof gammas / sizeof gammas[0]; k++)
        for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
            double tmax, bmax;
            assert_int_equal(sb_gas_theta_max(Ms[i], gammas[k], &tmax, &bmax), SB_OK);
            for (size_t j = 0; j < sizeof fractions / sizeof fractions[0]; j++) {
                double theta = fractions[j] * tmax;
                for (int strong = 0; strong <= 1; strong++) {
                    sb_oblique_shock r;
                    double back;
                    assert_int_equal(sb_gas_oblique_shock(Ms[i], theta, gammas[k], strong, &r),
                                     SB_OK);
                    assert_true(strong ? r.beta >= bmax : r.beta <= bmax);
                    assert_true(strong ? r.M2 < 1.0 : r.M2 <= Ms[i] * (1.0 + 1e-12));
                    assert_int_equal(sb_gas_oblique_deflection(Ms[i], r.beta, gammas[k], &back),
                                     SB_OK);
                    assert_near(back, theta, 1e-12 * theta + 1e-15, "theta(beta(theta))");
                }
            }
        }
}

static void test_oblique_zero_deflection_is_mach_wave_or_normal_shock(void **state)
{
    (void)state;
    static const double Ms[] = {1.0, 1.5, 3.0, 10.0};
    for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
        sb_oblique_shock w, s;
        sb_normal_shock n;
        assert_int_equal(sb_gas_oblique_shock(Ms[i], 0.0, G, 0, &w), SB_OK);
        assert_near(w.beta, asin(1.0 / Ms[i]), 0.0, "Mach angle");
        assert_near(w.p2_p1, 1.0, 1e-14, "p2/p1 of a Mach wave");
        assert_near(w.p02_p01, 1.0, 1e-14, "p02/p01 of a Mach wave");
        assert_near(w.M2, Ms[i], 1e-13 * Ms[i], "M2 of a Mach wave");
        assert_int_equal(sb_gas_oblique_shock(Ms[i], 0.0, G, 1, &s), SB_OK);
        assert_int_equal(sb_gas_normal_shock(Ms[i], G, &n), SB_OK);
        assert_near(s.beta, 2.0 * atan(1.0), 0.0, "strong beta at theta = 0");
        assert_near(s.p2_p1, n.p2_p1, 1e-13 * n.p2_p1, "strong p2/p1 at theta = 0");
        assert_near(s.M2, n.M2, 1e-13, "strong M2 at theta = 0");
    }
    /* theta -> 0+: continuous onto the Mach wave (p2/p1 - 1 ~ theta) */
    sb_oblique_shock r;
    assert_int_equal(sb_gas_oblique_shock(3.0, 1e-9, G, 0, &r), SB_OK);
    assert_near(r.beta, asin(1.0 / 3.0), 1e-8, "beta at theta = 1e-9");
    assert_near(r.p2_p1, 1.0, 1e-8, "p2/p1 at theta = 1e-9");
    assert_true(r.p2_p1 > 1.0);
    /* the weak-shock pressure rise tends to the linear (Ackeret) value g M^2 theta/sqrt(M^2-1) */
    assert_near((r.p2_p1 - 1.0) / 1e-9, 1.4 * 9.0 / sqrt(8.0), 1e-5, "d(p2/p1)/dtheta at 0");
}

static void test_hypersonic_limits_are_finite(void **state)
{
    (void)state;
    /* M1 -> infinity: sin^2 beta_max -> (g+1)/(2g); theta_max -> 45.58 deg for air */
    double tmax, bmax;
    assert_int_equal(sb_gas_theta_max(1e150, G, &tmax, &bmax), SB_OK);
    assert_near(bmax, asin(sqrt(2.4 / 2.8)), 1e-14, "beta_max at M1 = 1e150");
    assert_decimals(tmax / DEG, 45.58, 2, "theta_max at M1 = 1e150");
    sb_oblique_shock r;
    assert_int_equal(sb_gas_oblique_shock(1e150, 20.0 * DEG, G, 0, &r), SB_OK);
    assert_true(isfinite(r.beta) && isfinite(r.p2_p1) && isfinite(r.M2));
    /* beyond the range of a double the answer is an error, not an infinity or a NaN */
    sb_normal_shock n;
    assert_int_equal(sb_gas_normal_shock(1e200, G, &n), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_shock(1e200, 20.0 * DEG, G, 0, &r), SB_ERR_DOMAIN);
    double nu;
    assert_int_equal(sb_gas_prandtl_meyer(1e300, G, &nu), SB_OK);
    assert_true(nu < 130.4541 * DEG && nu > 130.45 * DEG);
}

/* ---- domain errors ---- */

static void test_invalid_requests_return_domain_error_and_leave_outputs(void **state)
{
    (void)state;
    const double nan = NAN, inf = INFINITY;
    double x = -12345.0, y = -12345.0;
    sb_isentropic is;
    sb_normal_shock ns;
    sb_oblique_shock os = {.beta = -1.0};
    double tmax, bmax;
    assert_int_equal(sb_gas_theta_max(3.0, G, &tmax, &bmax), SB_OK);

    /* shocks below M = 1, negative or non-finite Mach numbers */
    assert_int_equal(sb_gas_normal_shock(0.99, G, &ns), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_normal_shock(-2.0, G, &ns), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_normal_shock(nan, G, &ns), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_normal_shock(inf, G, &ns), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_shock(0.9, 0.0, G, 0, &os), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_theta_max(0.5, G, &x, &y), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_theta_sonic(0.5, G, &x, &y), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_isentropic(-0.1, G, &is), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_isentropic(nan, G, &is), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_mass_flow_ratio(-1.0, G, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_prandtl_meyer(0.99, G, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_mach_angle(0.5, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_mach_angle(inf, &x), SB_ERR_DOMAIN);
    /* detached, negative and non-finite deflections */
    assert_int_equal(sb_gas_oblique_shock(3.0, tmax * (1.0 + 1e-12), G, 0, &os), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_shock(3.0, 40.0 * DEG, G, 1, &os), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_shock(1.0, 1e-6, G, 0, &os), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_shock(3.0, -1e-9, G, 0, &os), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_shock(3.0, nan, G, 0, &os), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_oblique_deflection(3.0, 0.1, G, &x), SB_ERR_DOMAIN); /* < mu */
    assert_int_equal(sb_gas_oblique_deflection(3.0, 2.0, G, &x), SB_ERR_DOMAIN); /* > 90 deg */
    /* area ratio below 1, Prandtl-Meyer angle outside [0, nu_max) */
    double nu_max;
    assert_int_equal(sb_gas_nu_max(G, &nu_max), SB_OK);
    assert_int_equal(sb_gas_area_mach_inverse(0.999, G, 1, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_area_mach_inverse(inf, G, 0, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_area_mach_inverse(nan, G, 0, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_prandtl_meyer_inverse(-1e-12, G, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_prandtl_meyer_inverse(nu_max, G, &x), SB_ERR_DOMAIN);
    assert_int_equal(sb_gas_prandtl_meyer_inverse(nan, G, &x), SB_ERR_DOMAIN);
    /* gamma <= 1 or not finite, on every function that takes it */
    static const double bad_gamma[] = {1.0, 0.5, -1.4, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_gamma / sizeof bad_gamma[0]; i++) {
        double g = bad_gamma[i];
        assert_int_equal(sb_gas_isentropic(2.0, g, &is), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_area_mach_inverse(2.0, g, 1, &x), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_mass_flow_ratio(2.0, g, &x), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_normal_shock(2.0, g, &ns), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_oblique_shock(2.0, 0.1, g, 0, &os), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_theta_max(2.0, g, &x, &y), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_theta_sonic(2.0, g, &x, &y), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_prandtl_meyer(2.0, g, &x), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_prandtl_meyer_inverse(0.1, g, &x), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_nu_max(g, &x), SB_ERR_DOMAIN);
        assert_int_equal(sb_gas_oblique_deflection(2.0, 1.0, g, &x), SB_ERR_DOMAIN);
    }
    /* outputs are written only on success */
    assert_true(x == -12345.0 && y == -12345.0);
    assert_true(os.beta == -1.0);
}

static void test_error_messages_say_what_and_what_is_allowed(void **state)
{
    (void)state;
    char err[256] = "";
    sb_oblique_shock os;
    assert_int_equal(sb_gas_oblique_shock_msg(3.0, 40.0 * DEG, G, 0, &os, err, sizeof err),
                     SB_ERR_DOMAIN);
    assert_non_null(strstr(err, "40 deg"));
    assert_non_null(strstr(err, "theta_max = 34.07"));
    assert_non_null(strstr(err, "detached"));
    assert_non_null(strstr(err, "allowed"));
    assert_null(strchr(err, '\n'));
    sb_normal_shock ns;
    assert_int_equal(sb_gas_normal_shock_msg(0.5, G, &ns, err, sizeof err), SB_ERR_DOMAIN);
    assert_non_null(strstr(err, "0.5"));
    assert_non_null(strstr(err, "M1 >= 1"));
    double M;
    assert_int_equal(sb_gas_area_mach_inverse_msg(0.5, G, 1, &M, err, sizeof err), SB_ERR_DOMAIN);
    assert_non_null(strstr(err, "A/A* >= 1"));
    assert_int_equal(sb_gas_prandtl_meyer_inverse_msg(140.0 * DEG, G, &M, err, sizeof err),
                     SB_ERR_DOMAIN);
    assert_non_null(strstr(err, "130.454"));
    assert_int_equal(sb_gas_isentropic_msg(2.0, 1.0, NULL, err, sizeof err), SB_ERR_DOMAIN);
    assert_non_null(strstr(err, "gamma"));
    /* a tiny buffer is truncated, never overrun; NULL is allowed */
    char small[8];
    assert_int_equal(sb_gas_normal_shock_msg(0.5, G, &ns, small, sizeof small), SB_ERR_DOMAIN);
    assert_int_equal((int)strlen(small), 7);
    assert_int_equal(sb_gas_normal_shock_msg(0.5, G, &ns, NULL, 0), SB_ERR_DOMAIN);
}

/* The static-pressure variant of the oblique shock is the same solver: beta, p2/p1, rho2/rho1,
 * T2/T1, M2 and theta_max bit for bit over a sweep of M1 in [1.05, 10] and theta in
 * (0, theta_max), with the total-pressure ratio left out (NAN). */
static void test_oblique_static_is_bit_identical_to_full(void **st)
{
    (void)st;
    int n = 0;
    for (int i = 0; i <= 60; i++) {
        double M = 1.05 + (10.0 - 1.05) * i / 60.0, tmax, bmax;
        assert_int_equal(sb_gas_theta_max(M, 1.4, &tmax, &bmax), SB_OK);
        for (int k = 1; k < 40; k++) {
            double th = tmax * k / 40.0;
            sb_oblique_shock a, b;
            assert_int_equal(sb_gas_oblique_shock(M, th, 1.4, 0, &a), SB_OK);
            assert_int_equal(sb_gas_oblique_shock_static(M, th, 1.4, &b), SB_OK);
            assert_memory_equal(&a.beta, &b.beta, sizeof a.beta);
            assert_memory_equal(&a.p2_p1, &b.p2_p1, sizeof a.p2_p1);
            assert_memory_equal(&a.rho2_rho1, &b.rho2_rho1, sizeof a.rho2_rho1);
            assert_memory_equal(&a.T2_T1, &b.T2_T1, sizeof a.T2_T1);
            assert_memory_equal(&a.M2, &b.M2, sizeof a.M2);
            assert_memory_equal(&a.theta_max, &b.theta_max, sizeof a.theta_max);
            assert_true(isnan(b.p02_p01) && isfinite(a.p02_p01));
            n++;
        }
    }
    assert_int_equal(n, 61 * 39);
    sb_oblique_shock c;
    assert_int_equal(sb_gas_oblique_shock_static(3.0, 1.0, 1.4, &c), SB_ERR_DOMAIN); /* > tmax */
}

/* ---- the previous oblique-shock solver, kept here as a reference ---- */

/* The solver of sabot up to commit 6aaf6b3: beta from the trigonometric closed form of the
 * cubic, polished by Newton steps on the theta-beta-M relation in beta itself (sines and
 * cosines at every step) on [mu, beta_max] (weak) or [beta_max, pi/2] (strong). */
static double prev_deflection(double M, double beta, double g)
{
    double s = sin(beta), c = cos(beta), im2 = 1.0 / (M * M);
    return atan2(2.0 * c * (s * s - im2), s * (g + cos(2.0 * beta) + 2.0 * im2));
}

static double prev_oblique_beta(double M, double theta, double g, int strong)
{
    double im2 = 1.0 / (M * M);
    double sm = ((g + 1.0) - 4.0 * im2 +
                 sqrt((g + 1.0) * ((g + 1.0) + 8.0 * (g - 1.0) * im2 + 16.0 * im2 * im2))) /
                (4.0 * g);
    double bmax = asin(sqrt(fmin(sm, 1.0)));
    double st = sin(theta), ct = cos(theta), s2 = st * st;
    double b = -(1.0 + 2.0 * im2) - g * s2;
    double c = (2.0 + im2) * im2 + (0.25 * (g + 1.0) * (g + 1.0) + (g - 1.0) * im2) * s2;
    double d = -ct * ct * im2 * im2;
    double p = c - b * b / 3.0, q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
    double arg = fmax(-1.0, fmin(1.0, 1.5 * q / p * sqrt(-3.0 / p)));
    double phi = acos(arg) / 3.0, r = 2.0 * sqrt(-p / 3.0);
    double x =
        (strong ? r * cos(phi) : r * cos(phi - 2.0 * 3.14159265358979323846 / 3.0)) - b / 3.0;
    double beta = asin(sqrt(fmax(0.0, fmin(1.0, x))));
    double lo = strong ? bmax : asin(1.0 / M), hi = strong ? 2.0 * atan(1.0) : bmax;
    double tt = tan(theta);
    for (int it = 0; it < 30; it++) {
        double s = sin(beta), co = cos(beta), c2b = (co - s) * (co + s), s2b = 2.0 * s * co;
        double f = 2.0 * co / s * (s * s - im2) - tt * (g + c2b + 2.0 * im2);
        double df = 2.0 * (c2b + im2 / (s * s)) + 2.0 * tt * s2b;
        if ((f < 0.0) == !strong)
            lo = beta;
        else
            hi = beta;
        double bn = beta - f / df;
        if (!(bn >= lo && bn <= hi)) bn = 0.5 * (lo + hi);
        if (fabs(bn - beta) <= 1e-14) return bn;
        beta = bn;
    }
    return beta;
}

/* The solver (closed form + polish on the cubic in u = sin^2 beta - 1/M^2 or w = cos^2 beta)
 * agrees with the previous one (polish in beta with sines and cosines) to 1e-12 in beta,
 * p2/p1 and M2, both branches, gamma 1.2 / 1.4 / 5/3, M1 from 1.05 to 10, theta from 1e-3 to
 * 0.99 of theta_max (nearer theta_max beta is ill-conditioned for both: a rounding of theta
 * moves it by ~sqrt(eps)). */
static void test_oblique_matches_the_previous_solver_to_1e_12(void **st)
{
    (void)st;
    static const double gammas[] = {1.4, 1.2, 5.0 / 3.0};
    static const double Ms[] = {1.05, 1.2, 1.5, 2.0, 3.0, 4.5, 7.0, 10.0};
    static const double fr[] = {1e-3, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99};
    double worst = 0.0;
    for (size_t k = 0; k < sizeof gammas / sizeof gammas[0]; k++)
        for (size_t i = 0; i < sizeof Ms / sizeof Ms[0]; i++) {
            double g = gammas[k], M = Ms[i], tmax, bmax;
            assert_int_equal(sb_gas_theta_max(M, g, &tmax, &bmax), SB_OK);
            assert_near(tmax, prev_deflection(M, bmax, g), 1e-12 * tmax, "theta_max");
            for (size_t j = 0; j < sizeof fr / sizeof fr[0]; j++)
                for (int strong = 0; strong <= 1; strong++) {
                    double th = fr[j] * tmax, beta = prev_oblique_beta(M, th, g, strong);
                    sb_oblique_shock r;
                    assert_int_equal(sb_gas_oblique_shock(M, th, g, strong, &r), SB_OK);
                    double mn = M * sin(beta), m2 = mn * mn;
                    double p = 1.0 + 2.0 * g / (g + 1.0) * (m2 - 1.0);
                    double M2 =
                        sqrt((2.0 + (g - 1.0) * m2) / (2.0 * g * m2 - (g - 1.0))) / sin(beta - th);
                    assert_near(r.beta, beta, 1e-12 * beta, "beta vs the previous solver");
                    assert_near(r.p2_p1, p, 1e-12 * p, "p2/p1 vs the previous solver");
                    assert_near(r.M2, M2, 1e-12 * M2, "M2 vs the previous solver");
                    worst = fmax(worst, fabs(r.beta - beta) / beta);
                }
        }
    print_message("worst relative difference in beta: %.2e\n", worst);
}

/* The train's form of the weak shock (a prepared turn, tangents for beta) is the same solver:
 * p2/p1 and M2 bit for bit, tan(beta), tan(beta - theta) and tan(theta_max) to 1e-14. */
static void test_oblique_weak_turn_is_the_static_solver(void **st)
{
    (void)st;
    for (int i = 0; i <= 40; i++) {
        double M = 1.02 + (8.0 - 1.02) * i / 40.0, tmax;
        assert_int_equal(sb_gas_theta_max(M, G, &tmax, NULL), SB_OK);
        for (int k = 1; k < 30; k++) {
            double th = tmax * k / 30.0;
            sb_gas_turn turn;
            sb_gas_turn_init(th, &turn);
            sb_oblique_shock a;
            sb_oblique_weak b;
            assert_int_equal(sb_gas_oblique_shock_static(M, th, G, &a), SB_OK);
            assert_int_equal(sb_gas_oblique_weak_turn(M, G, &turn, &b), SB_OK);
            assert_memory_equal(&a.p2_p1, &b.p2_p1, sizeof a.p2_p1);
            assert_memory_equal(&a.M2, &b.M2, sizeof a.M2);
            assert_near(b.tan_beta, tan(a.beta), 1e-14 * tan(a.beta), "tan beta");
            assert_near(b.tan_beta_rel, tan(a.beta - th), 1e-13 * tan(a.beta - th),
                        "tan(beta - theta)");
            assert_near(b.tan_theta_max, tan(tmax), 1e-14 * tan(tmax), "tan theta_max");
            assert_true(b.tan_theta_max >= turn.tan_t);
        }
    }
    sb_gas_turn turn;
    sb_oblique_weak w;
    sb_gas_turn_init(0.1, &turn);
    assert_int_equal(sb_gas_oblique_weak_turn(0.9, G, &turn, &w), SB_ERR_DOMAIN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_oblique_static_is_bit_identical_to_full),
        cmocka_unit_test(test_oblique_matches_the_previous_solver_to_1e_12),
        cmocka_unit_test(test_oblique_weak_turn_is_the_static_solver),
        cmocka_unit_test(test_isentropic_matches_naca1135_table_I),
        cmocka_unit_test(test_isentropic_M10_matches_anderson_appendix_A),
        cmocka_unit_test(test_isentropic_at_rest_and_sonic),
        cmocka_unit_test(test_mass_flow_ratio_is_inverse_area_ratio),
        cmocka_unit_test(test_area_mach_inverse_recovers_table_I_mach),
        cmocka_unit_test(test_area_mach_inverse_round_trips_both_branches),
        cmocka_unit_test(test_normal_shock_matches_naca1135_table_II),
        cmocka_unit_test(test_normal_shock_pitot_matches_anderson_appendix_B),
        cmocka_unit_test(test_normal_shock_at_M1_is_identity_and_continuous),
        cmocka_unit_test(test_prandtl_meyer_matches_naca1135_table_I),
        cmocka_unit_test(test_prandtl_meyer_inverse_recovers_table_and_round_trips),
        cmocka_unit_test(test_prandtl_meyer_nu_max),
        cmocka_unit_test(test_theta_max_matches_bar_meir_table),
        cmocka_unit_test(test_theta_max_is_a_true_maximum_and_branches_meet),
        cmocka_unit_test(test_sonic_deflection_gives_M2_of_one),
        cmocka_unit_test(test_oblique_matches_sydney_tables),
        cmocka_unit_test(test_oblique_matches_cengel_example_both_branches),
        cmocka_unit_test(test_oblique_matches_hand_worked_M3_10deg_and_reflection),
        cmocka_unit_test(test_oblique_round_trips_to_theta_on_both_branches),
        cmocka_unit_test(test_oblique_zero_deflection_is_mach_wave_or_normal_shock),
        cmocka_unit_test(test_hypersonic_limits_are_finite),
        cmocka_unit_test(test_invalid_requests_return_domain_error_and_leave_outputs),
        cmocka_unit_test(test_error_messages_say_what_and_what_is_allowed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
