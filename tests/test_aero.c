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

#include "sabot/aero.h"
#include "sabot/design.h"
#include "sabot/geometry.h"
#include "sabot/gasdyn.h"
#include "sabot/kernel.h"

#define DEG (M_PI / 180.0)
#define G 1.4

static void assert_close(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s: got %.10g, want %.10g +- %.3g\n", what, got, want, tol);
        fail();
    }
}

/* The gap flow at inlet Mach M and p1 = 1e5 Pa with the given geometry and flags (the flow
 * itself has no viscous limit: the loads fade it, test_gap_blocked_below_viscous_limit). */
static int solve(double M, double h_in, double h_e, double Lw, sb_gap_venting venting, int started,
                 int max_cells, sb_gap_flow *g)
{
    sb_gap_in in = {M, 1e5, G, h_in, h_e, Lw, venting, started, max_cells, 0, 0, NULL};
    return sb_gap_solve(&in, g);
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
    assert_int_equal(solve(3.0, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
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
    /* laterally vented and detached (alpha = 40 deg > theta_max = 34.07 deg): the normal-shock
     * pressure of the inlet flow, p1 (p2/p1)_n(3) = 10.333 p1 (NACA 1135 Table II), uniform to
     * the heel, the Mach stem's limit at the front end */
    sb_gap_flow g;
    double Lw = 0.01, h_in = 10e-3, h_e = h_in - Lw * tan(40 * DEG);
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_DETACHED);
    assert_close(sb_gap_pressure_at(&g, G, 0.0) / 1e5, 10.333, 1e-3, "detached: normal shock");
    assert_close(sb_gap_pressure_at(&g, G, Lw) / 1e5, 10.333, 1e-3, "detached: to the heel");
    /* just below theta_max the stem stands next to the front end with nearly that pressure */
    h_e = h_in - Lw * tan(tmax * (1 - 1e-7));
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_true(g.x_mr >= 0.0 && g.x_mr < 1e-3 * Lw);
    assert_close(sb_gap_pressure_at(&g, G, 0.5 * Lw) / 1e5, 10.333, 2e-3, "stem at theta_max-");
    /* a sealed, unstarted inlet: the subsonic distribution with the sonic exit, p(Lw) = p02
     * (p/p0)(1) */
    h_in = 2e-3;
    h_e = 1e-3;
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_NONE, 0, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_UNSTARTED);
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

/* Margin theta_max(M) - alpha of a reflection in a flow of Mach M. */
static double margin(double M, double alpha)
{
    double tm, bm;
    if (M <= 1.0 || sb_gas_theta_max(M, G, &tm, &bm) != SB_OK) return -alpha;
    return tm - alpha;
}

/* The continuous Mach stem, worked by hand from the shock relations: alpha = 20 deg at M = 3.
 * Point 1 (face front end, M = 3, theta_max 34.07 deg): regular; point 2 (projectile, M2 = 1.99,
 * theta_max 22.7 deg): regular; point 3 (face, M3 ~ 1.2): cannot be. The stem stands at
 * x2 + s (x3 - x2), s = m2 / (m2 - m3), with (1 - s) pN2 + s pN3 behind it, held to the heel. */
static void test_mach_stem_between_reflections_at_margin_fraction(void **st)
{
    (void)st;
    double alpha = 20 * DEG, M = 3.0, ta = tan(alpha);
    double h_in = 4e-3, Lw = 0.009, h_e = h_in - Lw * ta;
    assert_true(h_e > 0);
    sb_oblique_shock o1, o2;
    assert_int_equal(sb_gas_oblique_shock(M, alpha, G, 0, &o1), SB_OK);
    assert_int_equal(sb_gas_oblique_shock(o1.M2, alpha, G, 0, &o2), SB_OK);
    double x2 = h_in / tan(o1.beta), tb = tan(o2.beta - alpha);
    double x3 = (h_in + x2 * tb) / (tb + ta);
    double m2 = margin(o1.M2, alpha), m3 = margin(o2.M2, alpha);
    assert_true(m2 > 0 && m3 < 0);
    double sfr = m2 / (m2 - m3);
    double p2 = 1e5 * o1.p2_p1, p3 = p2 * o2.p2_p1;
    sb_normal_shock n2, n3;
    sb_gas_normal_shock(o1.M2, G, &n2);
    sb_gas_normal_shock(o2.M2, G, &n3);
    double p_mr = (1 - sfr) * p2 * n2.p2_p1 + sfr * p3 * n3.p2_p1;
    sb_gap_flow g;
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_MACH_REFLECTION);
    assert_close(g.x_mr, x2 + sfr * (x3 - x2), 1e-15, "stem position");
    assert_close(g.s_stem, sfr, 1e-12, "stem fraction");
    assert_close(sb_gap_pressure_at(&g, G, 0.5 * g.x_mr) / 1e5, o1.p2_p1, 1e-12,
                 "ahead of the stem: the first cell");
    assert_close(sb_gap_pressure_at(&g, G, 0.5 * (g.x_mr + Lw)) / p_mr, 1.0, 1e-12,
                 "behind the stem: blended normal-shock pressure");
    assert_close(sb_gap_pressure_at(&g, G, Lw * 0.999999) / p_mr, 1.0, 1e-12, "held to the heel");
    assert_int_equal(g.reflections, 1);
}

/* Continuity through a change of reflection count in the gap solver alone: the integrated face
 * pressure along a sweep of the convergence angle has no step at the count changes beyond what
 * the neighbouring slope explains (revision 2 jumped by up to a third of the load there). */
static void test_gap_force_continuous_through_count_changes(void **st)
{
    (void)st;
    double Machs[2] = {3.0, 7.5};
    for (int im = 0; im < 2; im++) {
        double M = Machs[im], h_in = 3e-3, Lw = 0.02;
        int N = 4000, changes = 0;
        double F[4000];
        int nref[4000];
        for (int i = 0; i < N; i++) {
            double alpha = (3.0 + 5.0 * i / (N - 1)) * DEG;
            double h_e = h_in - Lw * tan(alpha);
            sb_gap_flow g;
            assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 1000, &g), SB_OK);
            assert_true(g.regime == SB_REGIME_ATTACHED || g.regime == SB_REGIME_MACH_REFLECTION ||
                        g.regime == SB_REGIME_CLOSED);
            double f = 0;
            int K = 4000;
            for (int k = 0; k < K; k++)
                f += (sb_gap_pressure_at(&g, G, (k + 0.5) * Lw / K) - 1e5) * Lw / K;
            F[i] = f;
            nref[i] = g.reflections;
        }
        for (int i = 2; i + 2 < N; i++) {
            if (nref[i] == nref[i + 1]) continue;
            changes++;
            double d = fabs(F[i + 1] - F[i]);
            double slope = fmax(fabs(F[i] - F[i - 1]), fabs(F[i + 2] - F[i + 1]));
            if (!(d <= 3.0 * slope + 1e-9 * fabs(F[i]))) {
                print_error("M %g: step %.4g at count %d -> %d (alpha %.4f deg), neighbours %.4g\n",
                            M, d, nref[i], nref[i + 1], 3.0 + 5.0 * i / (N - 1), slope);
                fail();
            }
        }
        print_message("M %g: %d reflection-count changes crossed without a jump\n", M, changes);
        assert_true(changes >= 3);
    }
}

/* The same through the whole load model: the conventional petal's F_x, F_z, M_y along a sweep
 * of the pitch (the inner face's front end held 2 mm clear, so the gap converges at alpha ~
 * theta and closes on the heel beyond theta ~ 3 deg) at Mach 3 and 7.5
 * have no step at a change of reflection count beyond what the neighbouring slope explains. */
static void test_petal_loads_continuous_through_count_changes(void **st)
{
    (void)st;
    double Machs[2] = {3.0, 7.5}, theta_hi[2] = {8.0, 12.0}; /* deg */
    for (int im = 0; im < 2; im++) {
        sb_design d;
        char err[512];
        assert_int_equal(sb_design_load("designs/conventional.yaml", &d, err, sizeof err), SB_OK);
        d.flight.mach = Machs[im];
        static sb_petal p;
        assert_int_equal(sb_petal_build(&d, &p, err, sizeof err), SB_OK);
        sb_aero_ctx c;
        assert_int_equal(sb_aero_ctx_init(&c, &d, &p, err, sizeof err), SB_OK);
        enum { N = 3000 };
        static double F[3][N];
        static int nref[N];
        int changes = 0;
        for (int i = 0; i < N; i++) {
            sb_pose s = {0};
            s.theta = (2.0 + (theta_hi[im] - 2.0) * i / (N - 1)) * DEG;
            s.z = 0.0;
            s.z = 2e-3 - sb_point_clearance(&p, &s, p.xi_w0, p.r_p);
            sb_aero_mode m = {1};
            sb_loads L;
            assert_int_equal(sb_aero_loads(&c, &s, &m, &L), SB_OK);
            assert_true(L.regime == SB_REGIME_ATTACHED || L.regime == SB_REGIME_MACH_REFLECTION);
            F[0][i] = L.Fx;
            F[1][i] = L.Fz;
            F[2][i] = L.My;
            nref[i] = L.reflections;
        }
        for (int i = 2; i + 2 < N; i++) {
            if (nref[i] == nref[i + 1]) continue;
            changes++;
            for (int q = 0; q < 3; q++) {
                double dq = fabs(F[q][i + 1] - F[q][i]);
                double slope = fmax(fabs(F[q][i] - F[q][i - 1]), fabs(F[q][i + 2] - F[q][i + 1]));
                if (!(dq <= 3.0 * slope + 1e-9 * fabs(F[q][i]))) {
                    print_error("M %g, load %d: step %.4g at count %d -> %d (theta %.4f deg), "
                                "neighbouring steps %.4g\n",
                                Machs[im], q, dq, nref[i], nref[i + 1],
                                2.0 + (theta_hi[im] - 2.0) * i / (N - 1), slope);
                    fail();
                }
            }
        }
        print_message("conventional petal, M %g: %d reflection-count changes, F_x F_z M_y "
                      "continuous\n",
                      Machs[im], changes);
        assert_true(changes >= 3);
    }
}

/* The viscous limit (revision 4): the gap flow itself has no viscous switch; the loads fade its
 * gauge pressure out with beta(h_in) = S((h_in - h_v/2)/h_v), so a converging gap thinner than
 * h_v/2 is at p_inf (regime blocked), one thicker than 3 h_v/2 carries the whole train, and the
 * force between is continuous in h_in; h_v = 0 restores the inviscid gap. */
static void test_gap_blocked_below_viscous_limit(void **st)
{
    (void)st;
    sb_design d;
    char err[512];
    assert_int_equal(sb_design_load("designs/conventional.yaml", &d, err, sizeof err), SB_OK);
    static sb_petal p;
    assert_int_equal(sb_petal_build(&d, &p, err, sizeof err), SB_OK);
    sb_aero_ctx c;
    assert_int_equal(sb_aero_ctx_init(&c, &d, &p, err, sizeof err), SB_OK);
    double h_v = c.h_v, theta = 2 * DEG, prev = 0.0;
    sb_aero_mode m = {1};
    /* the windward face's force at front-end gaps h_in from 0.3 h_v to 2 h_v */
    double F_lo = 0.0, F_hi = 0.0;
    for (int i = 0; i <= 170; i++) {
        double h_in = (0.3 + 0.01 * i) * h_v;
        sb_pose s = {0};
        s.theta = theta;
        s.z = h_in - sb_point_clearance(&p, &s, p.xi_w0, p.r_p);
        sb_loads L;
        assert_int_equal(sb_aero_loads(&c, &s, &m, &L), SB_OK);
        double beta = h_in < 0.5 * h_v ? 0.0 : h_in > 1.5 * h_v ? 1.0 : -1.0;
        if (beta == 0.0) {
            assert_int_equal(L.regime, SB_REGIME_BLOCKED);
            assert_close(L.F_windward, 0.0, 0.0, "blocked: p_inf on the inner face");
            assert_close(L.viscous_weight, 0.0, 0.0, "beta below h_v / 2");
        } else if (beta == 1.0) {
            assert_close(L.viscous_weight, 1.0, 0.0, "beta above 3 h_v / 2");
        }
        /* no step: S's slope is at most 1.5 / h_v, so a step of 0.01 h_v moves the force by at
         * most 1.5 % of the full cushion plus the train's own change (the old switch: 100 %) */
        if (i > 0) assert_true(fabs(L.F_windward - prev) <= 0.05 * fmax(fabs(prev), 50.0));
        if (i == 0) F_lo = L.F_windward;
        F_hi = L.F_windward;
        prev = L.F_windward;
    }
    assert_true(F_lo == 0.0 && F_hi > 50.0);
    /* the gap flow alone, at 0.5 mm: the train (the viscous weight is the caller's) */
    sb_gap_flow g;
    double alpha = 5 * DEG, Lw = 0.02, h_in = 0.5e-3, h_e = h_in - Lw * tan(alpha);
    assert_int_equal(solve(3.0, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_true(g.regime != SB_REGIME_BLOCKED);
    assert_true(sb_gap_pressure_at(&g, G, 0.1 * g.x_end) > 1.3e5); /* p2/p1(3, 5 deg) = 1.45 */
    /* sealed and closed: the dead-end cavity */
    assert_int_equal(solve(3.0, h_in, h_e, Lw, SB_VENT_NONE, 0, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_CLOSED);
}

/* The auto threshold: h_v = 0.37 L Re_L^(-1/5), Sutherland viscosity. Independent value worked
 * by hand for the reference petal (L = 45 mm, Mach 3, 101325 Pa, 288.15 K): mu = 1.7894e-5 Pa s,
 * rho = 1.2250 kg/m3, V = 1020.9 m/s, Re_L = 3.145e6, h_v = 0.835 mm. */
static void test_gap_threshold_auto_is_boundary_layer_thickness(void **st)
{
    (void)st;
    sb_design d;
    char err[512];
    assert_int_equal(sb_design_load("designs/conventional.yaml", &d, err, sizeof err), SB_OK);
    assert_true(d.model.gap_threshold == SB_AUTO);
    assert_close(sb_gap_threshold(&d) * 1e3, 0.835, 0.0005, "h_v auto, mm");
    d.model.gap_threshold = 0.4e-3;
    assert_close(sb_gap_threshold(&d), 0.4e-3, 0, "h_v set");
    d.model.gap_threshold = 0.0;
    assert_close(sb_gap_threshold(&d), 0.0, 0, "h_v inviscid");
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
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 1000, &fine), SB_OK);
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 1, &q1), SB_OK);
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

/* ---- pressure moments of the continuous distributions ---- */

static const double GL6X[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                               0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
static const double GL6W[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                               0.4679139345726910, 0.3607615730481386, 0.1713244923791704};

/* Converged reference of int p ds and int p s ds over [s1, s2] from sb_gap_pressure_at (an
 * area-Mach inversion at every node), in xi = sqrt(s_t - s), which removes the square-root
 * behaviour at a sonic throat s_t: 256 panels of 6 Gauss points. */
static void reference_moments(const sb_gap_flow *g, double s_t, double s1, double s2, double *P0,
                              double *P1)
{
    double x1 = sqrt(s_t - s1), x2 = sqrt(s_t - s2), h = (x1 - x2) / 256.0;
    *P0 = *P1 = 0.0;
    for (int i = 0; i < 256; i++)
        for (int j = 0; j < 6; j++) {
            double xi = x2 + (i + 0.5 + 0.5 * GL6X[j]) * h, s = s_t - xi * xi;
            double w = 0.5 * h * GL6W[j] * 2.0 * xi, p = sb_gap_pressure_at(g, G, s);
            *P0 += w * p;
            *P1 += w * p * s;
        }
}

/* The previous quadrature of the loads: 8 panels of 4 Gauss points in s. */
static void previous_moments(const sb_gap_flow *g, double s1, double s2, double *P0, double *P1)
{
    static const double X4[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                 0.8611363115940526};
    static const double W4[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                 0.3478548451374538};
    double hp = (s2 - s1) / 8.0;
    *P0 = *P1 = 0.0;
    for (int k = 0; k < 8; k++)
        for (int q = 0; q < 4; q++) {
            double s = s1 + (k + 0.5 + 0.5 * X4[q]) * hp, w = 0.5 * hp * W4[q];
            double p = sb_gap_pressure_at(g, G, s);
            *P0 += w * p;
            *P1 += w * p * s;
        }
}

/* The subsonic distribution with a sonic exit (a sealed, unstarted inlet) integrated in Mach-number
 * space: its pressure moments over the whole face and over an inner piece agree with a converged
 * reference to 1e-7 relative for area ratios h_in/h_e from 1.01 to 100; the previous
 * quadrature (8 x 4 Gauss points in s) was within 2e-3 only, worst next to the sonic exit. */
static void test_detached_moments_match_converged_reference(void **st)
{
    (void)st;
    static const double ratios[] = {1.01, 1.1, 1.5, 2.6, 10.0, 100.0};
    double Lw = 0.03, worst = 0.0, worst_prev = 0.0;
    for (size_t i = 0; i < sizeof ratios / sizeof ratios[0]; i++) {
        double h_e = 2e-3, h_in = ratios[i] * h_e;
        sb_gap_flow g;
        assert_int_equal(solve(3.0, h_in, h_e, Lw, SB_VENT_NONE, 0, 200, &g), SB_OK);
        assert_int_equal(g.regime, SB_REGIME_UNSTARTED);
        const double pieces[3][2] = {{0.0, Lw}, {0.3 * Lw, 0.7 * Lw}, {0.6 * Lw, Lw}};
        for (int k = 0; k < 3; k++) {
            double s1 = pieces[k][0], s2 = pieces[k][1], P0, P1, R0, R1, Q0, Q1;
            sb_gap_pressure_moments(&g, G, 0.0, s1, s2, &P0, &P1);
            reference_moments(&g, Lw, s1, s2, &R0, &R1);
            previous_moments(&g, s1, s2, &Q0, &Q1);
            assert_close(P0, R0, 1e-7 * R0, "int p ds (Mach space) vs reference");
            assert_close(P1, R1, 1e-7 * R1, "int p s ds (Mach space) vs reference");
            assert_close(Q0, R0, 2e-3 * R0, "int p ds (previous quadrature) vs reference");
            assert_close(Q1, R1, 2e-3 * R1, "int p s ds (previous quadrature) vs reference");
            worst = fmax(worst, fmax(fabs(P0 - R0) / R0, fabs(P1 - R1) / R1));
            worst_prev = fmax(worst_prev, fmax(fabs(Q0 - R0) / R0, fabs(Q1 - R1) / R1));
        }
    }
    print_message("detached moments: worst relative error %.2e (previous quadrature %.2e)\n", worst,
                  worst_prev);
}

/* The quasi-1-D distribution's moments (supersonic branch up to the Mach reflection at s_mr,
 * p_mr after it, a closed gap buried beyond its closure point) agree with a converged reference
 * to 1e-8 relative. */
static void test_quasi1d_moments_match_converged_reference(void **st)
{
    (void)st;
    double M = 3.0, alpha = 1.0 * DEG, h_in = 0.5e-3, Lw = 0.03;
    double h_e = h_in - Lw * tan(alpha);
    sb_gap_flow g;
    assert_int_equal(solve(M, h_in, h_e, Lw, SB_VENT_LATERAL, 1, 1, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_QUASI1D);
    assert_true(g.s_mr > 0.0 && g.s_mr < g.x_end && g.x_end < Lw);
    const double pieces[3][2] = {{0.0, Lw}, {0.0, 0.5 * g.s_mr}, {0.5 * g.s_mr, Lw}};
    for (int k = 0; k < 3; k++) {
        double s1 = pieces[k][0], s2 = pieces[k][1], P0, P1, R0 = 0, R1 = 0;
        sb_gap_pressure_moments(&g, G, 0.0, s1, s2, &P0, &P1);
        /* reference: the isentropic part has no throat; the constant part is exact */
        double e = fmin(s2, g.s_mr), h = (e - s1) / 512.0;
        for (int i = 0; i < 512 && e > s1; i++)
            for (int j = 0; j < 6; j++) {
                double s = s1 + (i + 0.5 + 0.5 * GL6X[j]) * h, w = 0.5 * h * GL6W[j];
                double p = sb_gap_pressure_at(&g, G, s);
                R0 += w * p;
                R1 += w * p * s;
            }
        /* p_mr from s_mr to the closure point x_end, p1 (buried) beyond */
        const double cut[3] = {g.s_mr, g.x_end, Lw}, pu[2] = {g.p_mr, 1e5};
        for (int u = 0; u < 2; u++) {
            double a = fmax(s1, cut[u]), b = fmin(s2, cut[u + 1]);
            if (b <= a) continue;
            R0 += pu[u] * (b - a);
            R1 += 0.5 * pu[u] * (b * b - a * a);
        }
        assert_close(P0, R0, 1e-8 * R0, "quasi-1-D int p ds");
        assert_close(P1, R1, 1e-8 * R1, "quasi-1-D int p s ds");
    }
}

/* The moments of a piecewise-constant train are its cells' sums, relative to p_ref; a regime
 * without cells (diverging) carries p1 (no gauge load at p_ref = p1). */
static void test_cell_moments_are_the_cells_sums(void **st)
{
    (void)st;
    sb_gap_flow g;
    assert_int_equal(solve(3.0, 2e-3, 1e-3, 0.03, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_true(!g.continuous && g.ncells >= 2);
    double s1 = 0.1 * g.x_end, s2 = 0.9 * g.x_end, G0, G1, R0 = 0.0, R1 = 0.0;
    sb_gap_pressure_moments(&g, G, 1e5, s1, s2, &G0, &G1);
    for (int k = 0; k < g.ncells; k++) {
        double a = fmax(s1, g.xb[k]), b = fmin(s2, g.xb[k + 1]);
        if (b <= a) continue;
        R0 += (g.pc[k] - 1e5) * (b - a);
        R1 += 0.5 * (g.pc[k] - 1e5) * (b * b - a * a);
    }
    assert_close(G0, R0, 1e-12 * fabs(R0), "cells: int (p - p_ref) ds");
    assert_close(G1, R1, 1e-12 * fabs(R1), "cells: int (p - p_ref) s ds");
    assert_int_equal(solve(3.0, 1e-3, 2e-3, 0.03, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_DIVERGING);
    sb_gap_pressure_moments(&g, G, 1e5, 0.0, 0.03, &G0, &G1);
    assert_close(G0, 0.0, 0.0, "diverging: no gauge load");
    assert_close(G1, 0.0, 0.0, "diverging: no gauge moment");
}

static void test_diverging_and_no_gap_carry_freestream(void **st)
{
    (void)st;
    sb_gap_flow g;
    assert_int_equal(solve(3.0, 1e-3, 2e-3, 0.02, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_DIVERGING);
    assert_close(sb_gap_pressure_at(&g, G, 0.01), 1e5, 0, "diverging");
    assert_int_equal(solve(3.0, 0.0, 0.0, 0.02, SB_VENT_LATERAL, 1, 200, &g), SB_OK);
    assert_int_equal(g.regime, SB_REGIME_NO_GAP);
}

static void test_closed_gap_sealed_is_dead_end_at_p02(void **st)
{
    (void)st;
    sb_gap_flow g;
    double h_in = 1e-3, Lw = 0.02, h_e = -0.5e-3;
    assert_int_equal(solve(3.0, h_in, h_e, Lw, SB_VENT_NONE, 0, 200, &g), SB_OK);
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
        cmocka_unit_test(test_mach_stem_between_reflections_at_margin_fraction),
        cmocka_unit_test(test_gap_force_continuous_through_count_changes),
        cmocka_unit_test(test_petal_loads_continuous_through_count_changes),
        cmocka_unit_test(test_gap_blocked_below_viscous_limit),
        cmocka_unit_test(test_gap_threshold_auto_is_boundary_layer_thickness),
        cmocka_unit_test(test_quasi1d_limit_matches_fine_discrete_train),
        cmocka_unit_test(test_detached_moments_match_converged_reference),
        cmocka_unit_test(test_quasi1d_moments_match_converged_reference),
        cmocka_unit_test(test_cell_moments_are_the_cells_sums),
        cmocka_unit_test(test_diverging_and_no_gap_carry_freestream),
        cmocka_unit_test(test_closed_gap_sealed_is_dead_end_at_p02),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
