/* test_robust.c: robust design (robust.h). The discard: symmetric petals give the dart no
 * impulse to round-off; one perturbed petal pushes the dart along its own plane; the same
 * perturbation on another petal gives the same impulse turned by that petal's azimuth; the
 * impulse converges with the output interval (second order); the dispersion proxy is J / m.
 * The sampling: the Sobol points against the published first points, the stratification of
 * the sequence and of its digitally shifted form, Latin-hypercube strata. The distributions
 * against closed forms (libm's erfc). The statistics against order statistics. The Saltelli
 * estimators on the Ishigami function. Studies: the same table on 1 and 2 threads, and indices
 * of petal 1's metrics to other petals' inputs exactly 0. Uncertainty and perturbation files:
 * located messages. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/objective.h"
#include "sabot/optimizer.h"
#include "sabot/robust.h"
#include "kernel_testutil.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/sabot-test-robust.XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

/* A discard of a shipped design, short and fine enough for the tests. */
static void discard_of(const char *name, sb_mode mode, double until_m, double interval_m,
                       sb_discard *c)
{
    sb_design d;
    load(name, &d);
    char err[1024];
    assert_int_equal(sb_discard_init(c, &d, 0, mode, err, sizeof err), SB_OK);
    for (int i = 0; i < c->npetals; i++) {
        c->petal[i].run.until_downrange = until_m;
        c->petal[i].run.output_interval = interval_m;
    }
}

static void run_discard(const sb_discard *c, sb_discard_result *r)
{
    char err[1024];
    int rc = sb_discard_run(c, 0, r, err, sizeof err);
    if (rc != SB_OK) print_error("%s\n", err);
    assert_int_equal(rc, SB_OK);
}

static void set(sb_discard *c, int petal, const char *key, double v)
{
    char err[512];
    assert_int_equal(sb_discard_set(c, petal, key, v, err, sizeof err), SB_OK);
}

/* Three identical petals cancel: |J| / (sum of the petals' radial impulses) < 1e-14, and the
 * lateral force at every sample below 1e-13 of the largest radial force. In contact mode (the
 * conventional petal touches for 0.37 ms) and in cg mode (gap loads only). */
static void symmetric_discard_gives_no_impulse(void **state)
{
    (void)state;
    static const struct {
        const char *design;
        sb_mode mode;
    } cases[] = {{"conventional", SB_MODE_CONTACT}, {"lift-hole", SB_MODE_CG}};
    for (size_t k = 0; k < 2; k++) {
        sb_discard c;
        discard_of(cases[k].design, cases[k].mode, 0.6, 1e-3, &c);
        assert_int_equal(c.npetals, 3);
        sb_discard_result r;
        run_discard(&c, &r);
        double Rmax = 0.0;
        for (size_t i = 0; i < r.n * 3; i++)
            Rmax = fmax(Rmax, fabs(r.radial[i]));
        assert_true(r.J_radial_sum > 1e-3); /* the petals do push on the dart */
        assert_true(r.J < 1e-14 * r.J_radial_sum);
        assert_true(r.F_peak < 1e-13 * Rmax);
        sb_discard_result_free(&r);
    }
}

/* Petal 1 alone perturbed: petals 2 and 3 mirror each other about azimuth 0, so the impulse lies
 * along azimuth 0 or 180 deg (|J_az90| < 1e-12 |J|). The same perturbation on petal 2 gives the
 * same magnitude (1e-12) turned by 120 deg (1e-9 rad). */
static void one_perturbed_petal_pushes_along_its_plane(void **state)
{
    (void)state;
    sb_discard c1, c2;
    discard_of("conventional", SB_MODE_CONTACT, 0.6, 1e-3, &c1);
    c2 = c1;
    set(&c1, 0, "initial.q_degps", 200.0);
    set(&c2, 1, "initial.q_degps", 200.0);
    sb_discard_result r1, r2;
    run_discard(&c1, &r1);
    run_discard(&c2, &r2);
    assert_true(r1.J > 1e-5);
    assert_true(fabs(r1.J_az90) < 1e-12 * r1.J);
    assert_true(fabs(r2.J - r1.J) < 1e-12 * r1.J);
    double turn = remainder(r2.J_azimuth - r1.J_azimuth, 2.0 * M_PI);
    assert_true(fabs(turn - 2.0 * M_PI / 3.0) < 1e-9);
    /* dispersion proxy: J / m, the default dart (tungsten alloy, L/D 27 on r_p = 4 mm) */
    double L = 27.0 * 8e-3, m = 17600.0 * M_PI * 4e-3 * 4e-3 * L;
    assert_true(fabs(r1.dart.mass - m) < 1e-12 * m);
    assert_true(fabs(r1.dart.length - L) < 1e-15);
    assert_true(fabs(r1.kick - r1.J / m) < 1e-12 * r1.kick);
    assert_true(fabs(r1.kick_angle - atan(r1.kick / r1.velocity)) < 1e-15);
    sb_discard_result_free(&r1);
    sb_discard_result_free(&r2);
}

/* The impulse against the output interval (2, 1, 0.5, 0.25 mm; the contact's onset placed
 * within its interval, docs/robust.md), two petals perturbed (one re-contacts at 0.08 m): the
 * change from 2 to 1 mm is the largest, and the changes relative to the 0.25 mm value fall
 * below 8%, 1% and 1% (measured with revision 4's continuous viscous fade: 5.5%, 0.31%, 0.56%;
 * the fade's ramp, h_in from 0.42 to 1.25 mm, spans only a few 2 mm samples, and below 1 mm
 * the value moves within the solver's floor of about 0.5%). Runs to 0.6 m (the conventional
 * petal's contact, 0.37 m, and its gap's opening, 0.39 m). */
static void impulse_converges_with_the_output_interval(void **state)
{
    (void)state;
    static const double h[] = {2e-3, 1e-3, 5e-4, 2.5e-4};
    double J[4];
    for (int k = 0; k < 4; k++) {
        sb_discard c;
        discard_of("conventional", SB_MODE_CONTACT, 0.6, h[k], &c);
        set(&c, 0, "initial.q_degps", 200.0);
        set(&c, 2, "initial.w_mps", 0.3);
        sb_discard_result r;
        run_discard(&c, &r);
        J[k] = r.J;
        sb_discard_result_free(&r);
    }
    double d1 = fabs(J[1] - J[0]), d2 = fabs(J[2] - J[1]), d3 = fabs(J[3] - J[2]);
    print_message("impulse %.6e %.6e %.6e %.6e N s; changes %.3e %.3e %.3e\n", J[0], J[1], J[2],
                  J[3], d1, d2, d3);
    assert_true(d1 > d2 && d1 > d3);
    assert_true(d1 < 0.08 * J[3]);
    assert_true(d2 < 0.01 * J[3]);
    assert_true(d3 < 0.01 * J[3]);
}

/* Bad discards: overlapping petals, mode heel, a shared key on one petal, an unknown key. */
static void discard_refuses_what_it_cannot_compute(void **state)
{
    (void)state;
    sb_design d;
    load("conventional", &d);
    sb_discard c;
    char err[512];
    assert_int_equal(sb_discard_init(&c, &d, 4, SB_MODE_CONTACT, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "overlap"));
    assert_int_equal(sb_discard_init(&c, &d, 0, SB_MODE_HEEL, err, sizeof err), SB_ERR_INPUT);
    assert_int_equal(sb_discard_init(&c, &d, 0, SB_MODE_CONTACT, err, sizeof err), SB_OK);
    assert_int_equal(sb_discard_set(&c, 1, "flight.mach", 3.1, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "shared"));
    assert_int_equal(sb_discard_set(&c, 1, "initial.q_dgps", 3.1, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "did you mean 'initial.q_degps'"));
}

/* ---- sampling ---- */

/* The first eight points of dimensions 1 and 2 of the Sobol sequence (the origin left out), as
 * tabulated by Bratley & Fox (ACM TOMS 659, 1988) and Joe & Kuo (2008), exactly. */
static void sobol_first_points_are_the_published_ones(void **state)
{
    (void)state;
    static const double pub[8][2] = {{0.5, 0.5},     {0.75, 0.25},    {0.25, 0.75},
                                     {0.375, 0.375}, {0.875, 0.875},  {0.625, 0.125},
                                     {0.125, 0.625}, {0.1875, 0.3125}};
    double u[8 * 2];
    char err[256];
    assert_int_equal(sb_unit_points(SB_SAMPLING_SOBOL, 0, 8, 2, u, err, sizeof err), SB_OK);
    for (int i = 0; i < 8; i++) {
        assert_true(u[2 * i] == pub[i][0]);
        assert_true(u[2 * i + 1] == pub[i][1]);
    }
}

/* The points 1 .. 2^m - 1 of every one of the 40 dimensions lie one in each interval of width
 * 2^-m but the one of the origin (the sequence's first 2^m points, origin included, are a
 * (0, m, 1)-net), for m = 1 .. 12; digitally shifted, one in each but the shifted origin's. */
static void sobol_points_stratify_every_dimension(void **state)
{
    (void)state;
    enum { M = 12, N = (1 << M) - 1, D = SB_SOBOL_MAX_DIMS };
    double *u = malloc((size_t)N * D * sizeof *u);
    unsigned char *seen = malloc(1u << M);
    char err[256];
    for (int shifted = 0; shifted < 2; shifted++) {
        assert_int_equal(
            sb_unit_points(SB_SAMPLING_SOBOL, shifted ? 7 : 0, N, D, u, err, sizeof err), SB_OK);
        for (int j = 0; j < D; j++)
            for (int m = 1; m <= M; m++) {
                size_t cells = (size_t)1 << m, n = cells - 1;
                memset(seen, 0, cells);
                size_t distinct = 0;
                for (size_t i = 0; i < n; i++) {
                    size_t c = (size_t)(u[i * D + (size_t)j] * (double)cells);
                    assert_true(c < cells);
                    distinct += !seen[c];
                    seen[c] = 1;
                }
                assert_int_equal(distinct, n);
                if (!shifted) assert_false(seen[0]);
            }
    }
    assert_int_equal(sb_unit_points(SB_SAMPLING_SOBOL, 0, 4, 41, u, err, sizeof err), SB_ERR_INPUT);
    free(u);
    free(seen);
}

/* A Latin hypercube has one point in each of the n strata of every dimension, is the same for
 * the same seed and differs for another. */
static void latin_hypercube_fills_each_stratum_once(void **state)
{
    (void)state;
    enum { N = 97, D = 5 };
    double u[N * D], v[N * D], w[N * D];
    char err[256];
    assert_int_equal(sb_unit_points(SB_SAMPLING_LHS, 3, N, D, u, err, sizeof err), SB_OK);
    sb_unit_points(SB_SAMPLING_LHS, 3, N, D, v, err, sizeof err);
    sb_unit_points(SB_SAMPLING_LHS, 4, N, D, w, err, sizeof err);
    assert_memory_equal(u, v, sizeof u);
    assert_memory_not_equal(u, w, sizeof u);
    for (int j = 0; j < D; j++) {
        int count[N] = {0};
        for (int i = 0; i < N; i++) {
            double x = u[i * D + j];
            assert_true(x > 0.0 && x < 1.0);
            count[(int)(x * N)]++;
        }
        for (int s = 0; s < N; s++)
            assert_int_equal(count[s], 1);
    }
}

/* ---- distributions ---- */

static double Q(double x) /* the standard normal's upper tail, by libm */
{
    return 0.5 * erfc(x / sqrt(2.0));
}

/* Quantiles against the CDF in closed form (libm's erfc, not GSL): normal, uniform, a
 * symmetric truncation, the half-normal, and a far tail (a = 8 sd), to 1e-12 in probability. */
static void quantiles_invert_their_distributions(void **state)
{
    (void)state;
    sb_dist n = {SB_DIST_NORMAL, 2.0, 0.5, -INFINITY, INFINITY, 0, 0.0};
    assert_true(fabs(sb_dist_quantile(&n, 0.0, 0.975) - (2.0 + 0.5 * 1.959963984540054)) < 1e-12);
    n.centred = 1;
    assert_true(fabs(sb_dist_quantile(&n, 10.0, 0.5) - 10.0) < 1e-14);
    sb_dist uni = {SB_DIST_UNIFORM, 0, 0, -1.0, 3.0, 0, 0.0};
    assert_true(fabs(sb_dist_quantile(&uni, 0.0, 0.25) - 0.0) < 1e-15);
    uni.half_width = 0.5;
    assert_true(fabs(sb_dist_quantile(&uni, 3.0, 0.75) - 3.25) < 1e-15);
    sb_dist t = {SB_DIST_TRUNCNORMAL, 1.0, 2.0, -1.0, 3.0, 0, 0.0};
    assert_true(fabs(sb_dist_quantile(&t, 0.0, 0.5) - 1.0) < 1e-12);
    sb_dist half = {SB_DIST_TRUNCNORMAL, 0.0, 1.0, 0.0, INFINITY, 0, 0.0};
    for (double u = 0.05; u < 1.0; u += 0.1) {
        double x = sb_dist_quantile(&half, 0.0, u);
        assert_true(fabs((0.5 - Q(x)) / 0.5 - u) < 1e-12);
    }
    sb_dist tail = {SB_DIST_TRUNCNORMAL, 0.0, 1.0, 8.0, INFINITY, 0, 0.0};
    for (double u = 0.1; u < 1.0; u += 0.2) {
        double x = sb_dist_quantile(&tail, 0.0, u);
        assert_true(x > 8.0);
        assert_true(fabs(1.0 - Q(x) / Q(8.0) - u) < 1e-10);
    }
}

/* Statistics of 1..100 and a NAN: mean 50.5, sd sqrt(841.67), type-7 percentiles 5.95, 50.5,
 * 95.05 (Hyndman & Fan), the NAN counted as missing. */
static void statistics_follow_the_order_statistics(void **state)
{
    (void)state;
    double x[101];
    for (int i = 0; i < 100; i++)
        x[i] = 100 - i;
    x[100] = NAN;
    sb_stats s;
    sb_stats_compute(x, 101, 1, &s);
    assert_int_equal(s.n, 100);
    assert_int_equal(s.nmissing, 1);
    assert_true(fabs(s.mean - 50.5) < 1e-12);
    assert_true(fabs(s.sd - sqrt(101.0 * 100.0 / 12.0)) < 1e-12);
    assert_true(fabs(s.p5 - 5.95) < 1e-12);
    assert_true(fabs(s.p50 - 50.5) < 1e-12);
    assert_true(fabs(s.p95 - 95.05) < 1e-12);
    assert_true(s.min == 1.0 && s.max == 100.0);
}

/* ---- Sobol indices ---- */

static double ishigami(const double *u)
{
    double x1 = M_PI * (2 * u[0] - 1), x2 = M_PI * (2 * u[1] - 1), x3 = M_PI * (2 * u[2] - 1);
    return sin(x1) + 7.0 * sin(x2) * sin(x2) + 0.1 * pow(x3, 4) * sin(x1);
}

static void ishigami_indices(sb_sampling m, uint64_t seed, size_t n, double tol)
{
    static const double S1[3] = {0.3139, 0.4424, 0.0}, ST[3] = {0.5576, 0.4424, 0.2437};
    size_t k = 3, rows = n * (k + 2);
    double *u2 = malloc(n * 2 * k * sizeof *u2), *x = malloc(rows * k * sizeof *x);
    double *y = malloc(rows * sizeof *y);
    char err[256];
    assert_int_equal(sb_unit_points(m, seed, n, 2 * k, u2, err, sizeof err), SB_OK);
    sb_saltelli_points(u2, n, k, x);
    for (size_t r = 0; r < rows; r++)
        y[r] = ishigami(x + r * k);
    sb_sobol_index idx[3];
    size_t used;
    double V;
    assert_int_equal(sb_sobol_indices(y, n, k, 200, 0.95, 1, idx, &used, &V), SB_OK);
    assert_int_equal(used, n);
    double V_exact = 49.0 / 8.0 + 0.1 * pow(M_PI, 4) / 5.0 + 0.01 * pow(M_PI, 8) / 18.0 + 0.5;
    assert_true(fabs(V - V_exact) < 0.01 * V_exact);
    for (size_t i = 0; i < k; i++) {
        print_message("%s N %zu: S%zu %.4f [%.4f, %.4f] (exact %.4f), ST %.4f [%.4f, %.4f] "
                      "(exact %.4f)\n",
                      m == SB_SAMPLING_SOBOL ? "sobol" : "lhs", n, i + 1, idx[i].S1, idx[i].S1_lo,
                      idx[i].S1_hi, S1[i], idx[i].ST, idx[i].ST_lo, idx[i].ST_hi, ST[i]);
        assert_true(fabs(idx[i].S1 - S1[i]) < tol);
        assert_true(fabs(idx[i].ST - ST[i]) < tol);
        assert_true(idx[i].S1_lo <= S1[i] && S1[i] <= idx[i].S1_hi);
        assert_true(idx[i].ST_lo <= ST[i] && ST[i] <= idx[i].ST_hi);
    }
    free(u2);
    free(x);
    free(y);
}

/* The Ishigami function (a = 7, b = 0.1; Ishigami & Homma 1990), whose indices are known in
 * closed form: S1 = 0.3139, S2 = 0.4424, S3 = 0, ST1 = 0.5576, ST2 = 0.4424, ST3 = 0.2437. At
 * N = 8192 every index within 0.01 on the Sobol sequence (measured: 0.0004), 0.03 on a Latin
 * hypercube (measured: 0.009), and every 95% bootstrap interval holds the exact value. */
static void saltelli_estimators_recover_the_ishigami_indices(void **state)
{
    (void)state;
    ishigami_indices(SB_SAMPLING_SOBOL, 0, 8192, 0.01);
    ishigami_indices(SB_SAMPLING_LHS, 3, 8192, 0.03);
}

/* ---- studies and files ---- */

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* A small study: 8 base rows of the Saltelli design, per-petal pitch rates and a shared Mach,
 * short runs. */
static void small_spec(const char *path)
{
    char text[2048];
    const char *src = getenv("SABOT_SOURCE_DIR");
    snprintf(text, sizeof text,
             "design: %s/designs/conventional.yaml\n"
             "discard: {output_interval_mm: 2}\n"
             "shared: {run.until_downrange_m: 0.45}\n"
             "inputs:\n"
             "  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 100}\n"
             "  - {key: flight.mach, distribution: uniform, half_width: 0.05}\n"
             "sampling: {method: sobol, samples: 8, seed: 2}\n"
             "sensitivity: {enabled: true, bootstrap: 20, outputs: [dart_impulse_Ns, "
             "petal1.contact_time_s]}\n",
             src ? src : ".");
    write_file(path, text);
}

/* The table of a study is the same to the bit on 1 and 2 threads; petal 1's contact time does
 * not depend on petals 2 and 3's pitch rates, so its indices to them are exactly 0. */
static void study_is_the_same_on_any_jobs(void **state)
{
    (void)state;
    char path[400], err[1024];
    snprintf(path, sizeof path, "%s/small.yaml", tmpdir);
    small_spec(path);
    sb_uq_spec *s = malloc(sizeof *s);
    int rc = sb_uq_spec_load(path, s, err, sizeof err);
    if (rc != SB_OK) print_error("%s\n", err);
    assert_int_equal(rc, SB_OK);
    assert_int_equal(sb_uq_dims(s, 3), 4);
    sb_uq_study a, b;
    assert_int_equal(sb_uq_study_run(s, 0, 1, NULL, NULL, &a, err, sizeof err), SB_OK);
    assert_int_equal(sb_uq_study_run(s, 0, 2, NULL, NULL, &b, err, sizeof err), SB_OK);
    assert_int_equal(a.table.nrows, 8 * 6);
    for (size_t r = 0; r < a.table.nrows; r++)
        assert_int_equal(a.table.status[r], SB_OK);
    assert_memory_equal(a.table.values, b.table.values,
                        a.table.nrows * a.table.nout * sizeof(double));
    /* outputs: dart_impulse_Ns (0), petal1.contact_time_s (1); dims: q[petal1..3], mach */
    for (size_t j = 1; j < 3; j++) {
        assert_true(a.idx[1 * a.dims + j].S1 == 0.0);
        assert_true(a.idx[1 * a.dims + j].ST == 0.0);
    }
    assert_true(a.idx[1 * a.dims + 0].ST > 0.0);
    char out[400];
    snprintf(out, sizeof out, "%s/study", tmpdir);
    assert_int_equal(sb_uq_write_outputs(&a, out, 0, err, sizeof err), SB_OK);
    assert_int_equal(sb_uq_write_outputs(&a, out, 0, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "--force"));
    sb_uq_study_free(&a);
    sb_uq_study_free(&b);
    free(s);
}

/* A scattered base pressure gives the probability of failure the closed form gives. Every
 * force of the launch check is linear in p_b, so strength_margin + 1 is proportional to 1 / p_b
 * and the petal fails exactly when p_b > p_crit = p_b0 (1 + strength_margin(p_b0)). For p_b
 * normal (mean mu, sd s), P(fail) = Q((p_crit - mu) / s). The study draws N = 256 Sobol points;
 * the tolerance is three binomial standard deviations sqrt(P (1 - P) / N) (about 0.08), the
 * error of independent random draws, which the Sobol points' stratified draw of one input
 * beats. */
static void scattered_base_pressure_gives_the_normal_failure_probability(void **state)
{
    (void)state;
    const double mu = 400.0, sd = 20.0;
    const size_t N = 256;
    const char *src = getenv("SABOT_SOURCE_DIR");
    char path[400], text[2048], err[1024];
    snprintf(path, sizeof path, "%s/designs/conventional.yaml", src ? src : ".");
    sb_design d;
    assert_int_equal(sb_design_load(path, &d, err, sizeof err), SB_OK);
    assert_true(d.launch.has_launch);
    sb_petal *p = malloc(sizeof *p);
    sb_launch_out *lo = malloc(sizeof *lo);
    sb_launch_in in;
    assert_int_equal(sb_petal_build(&d, p, err, sizeof err), SB_OK);
    sb_launch_from_design(&d, p, &in);
    in.n = 3; /* the discard's petals and (auto) dart */
    assert_int_equal(sb_launch_check(p, &in, lo, err, sizeof err), SB_OK);
    double p_crit = d.launch.p_b * SB_MPA_PER_PA * (1.0 + lo->strength_margin);
    double want = 0.5 * erfc((p_crit - mu) / sd / sqrt(2.0));
    free(p);
    free(lo);

    snprintf(path, sizeof path, "%s/pfail.yaml", tmpdir);
    snprintf(text, sizeof text,
             "design: %s/designs/conventional.yaml\n"
             "discard: {output_interval_mm: 2}\n"
             "shared: {run.until_downrange_m: 0.05}\n"
             "inputs:\n"
             "  - {key: launch.base_pressure_MPa, distribution: normal, mean: %g, sd: %g}\n"
             "sampling: {method: sobol, samples: %zu, seed: 1}\n"
             "sensitivity: {enabled: false}\n",
             src ? src : ".", mu, sd, N);
    write_file(path, text);
    sb_uq_spec *s = malloc(sizeof *s);
    int rc = sb_uq_spec_load(path, s, err, sizeof err);
    if (rc != SB_OK) print_error("%s\n", err);
    assert_int_equal(rc, SB_OK);
    sb_uq_study st;
    assert_int_equal(sb_uq_study_run(s, 0, 2, NULL, NULL, &st, err, sizeof err), SB_OK);
    size_t ok = 0;
    double got = sb_uq_study_failure(&st, "sabot_strength_margin", &ok);
    assert_int_equal(ok, N);
    double tol = 3.0 * sqrt(want * (1.0 - want) / (double)N);
    if (fabs(got - want) > tol)
        print_error("P(fail) %g, closed form %g (p_crit %g MPa), tolerance %g\n", got, want, p_crit,
                    tol);
    assert_true(fabs(got - want) <= tol);
    assert_true(want > 0.1 && want < 0.9); /* the case tests the count, not a tail */
    sb_uq_study_free(&st);
    free(s);
}

/* Mistakes in uncertainty and perturbation files: "FILE:LINE:COL: error: FIELD: ..." at the
 * place of the mistake. */
static void files_locate_their_mistakes(void **state)
{
    (void)state;
    const char *src = getenv("SABOT_SOURCE_DIR");
    static const struct {
        const char *body, *want;
    } cases[] = {
        {"inputs:\n  - {key: initial.q_dgps, distribution: normal, sd: 1}\n",
         ":3:11: error: inputs[1].key: unknown key 'initial.q_dgps': did you mean "
         "'initial.q_degps'?"},
        {"inputs:\n  - {key: flight.mach, petals: each, distribution: normal, sd: 1}\n",
         "inputs[1]: flight.mach is shared by every petal"},
        {"inputs:\n  - {key: initial.w_mps, distribution: uniform, min: 0}\n",
         ":3:5: error: inputs[1]: a uniform distribution needs min and max"},
        {"inputs:\n  - {key: initial.w_mps, distribution: normal, sd: 1, min: 0}\n",
         "'min' is not a parameter of a normal distribution"},
        {"inputs:\n  - {key: initial.w_mps, petals: 4, distribution: normal, sd: 1}\n",
         "inputs[1].petals: petal 4: the sabot has 3 petals"},
        {"petal:\n  - {flight.mach: 3}\ninputs:\n  - {key: initial.w_mps, distribution: "
         "normal, sd: 1}\n",
         ":3:6: error: petal[1].flight.mach: shared by every petal"},
        {"discard: {mode: heel}\ninputs:\n  - {key: initial.w_mps, distribution: normal, sd: "
         "1}\n",
         "discard.mode: 'heel' puts no computed force on the dart"},
        {"shared: {geometry.scoop.radius_mm: 20}\ninputs:\n  - {key: initial.w_mps, "
         "distribution: normal, sd: 1}\n",
         ":2:36: error: petal 1: its design is not valid"},
    };
    char path[400], text[1024], err[2048];
    snprintf(path, sizeof path, "%s/bad.yaml", tmpdir);
    sb_uq_spec *s = malloc(sizeof *s);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        snprintf(text, sizeof text, "design: %s/designs/conventional.yaml\n%s", src ? src : ".",
                 cases[k].body);
        write_file(path, text);
        assert_int_equal(sb_uq_spec_load(path, s, err, sizeof err), SB_ERR_INPUT);
        if (!strstr(err, cases[k].want) || strncmp(err, path, strlen(path)))
            print_error("case %zu: got '%s', want '%s'\n", k, err, cases[k].want);
        assert_non_null(strstr(err, cases[k].want));
        assert_memory_equal(err, path, strlen(path));
    }
    free(s);
    /* a perturbation file: values reach their petals */
    write_file(path, "discard: {petals: 3, output_interval_mm: 0.25}\ndart: {mass_kg: 0.2}\n"
                     "shared: {run.until_downrange_m: 1}\npetal:\n  - {initial.q_degps: 50}\n"
                     "  - {}\n  - {initial.w_mps: 0.1}\n");
    sb_discard_setup st;
    assert_int_equal(sb_discard_setup_load(path, &st, err, sizeof err), SB_OK);
    sb_design d;
    load("conventional", &d);
    sb_discard c;
    assert_int_equal(sb_discard_build(&st, &d, &c, err, sizeof err), SB_OK);
    assert_true(c.petal[0].init.q == 50.0 * M_PI / 180.0);
    assert_true(c.petal[1].init.q == 0.0 && c.petal[2].init.w == 0.1);
    assert_true(c.petal[2].run.until_downrange == 1.0 && c.petal[0].run.output_interval == 2.5e-4);
    assert_true(c.dart.mass == 0.2);
}

/* The objective of a robust objective file at petal mass m (kg), statistic the text of its
 * statistic (and k); the file's uncertainty is the
 * shared petal mass, uniform +-1 g about the candidate's own, so the robust term is known in
 * closed form: petal 1's mass has mean m and sd 1 g / sqrt(3). */
static double robust_objective_at(const char *statistic, double m)
{
    char uq[400], text[2048], err[1024];
    const char *src = getenv("SABOT_SOURCE_DIR");
    snprintf(uq, sizeof uq, "%s/robust-mass.yaml", tmpdir);
    snprintf(text, sizeof text,
             "design: %s/designs/lift.yaml\n"
             "discard: {output_interval_mm: 2}\n"
             "shared: {run.until_downrange_m: 0.3}\n"
             "inputs:\n"
             "  - {key: mass.petal_mass_kg, distribution: uniform, half_width: 0.001}\n"
             "sampling: {method: sobol, samples: 8, seed: 3}\n",
             src ? src : ".");
    write_file(uq, text);
    snprintf(text, sizeof text,
             "base_design: %s/designs/lift.yaml\n"
             "variables:\n"
             "  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0136}\n"
             "objective:\n"
             "  contact_time_s: {weight: 0, scale: 1.0e-3}\n"
             "penalties: {infeasible: 100, kernel_failure: 100}\n"
             "constraints: {petals_per_sabot: 3}\n"
             "robust: {uncertainty: robust-mass.yaml, samples: 16, metric: petal1.mass_kg,\n"
             "         statistic: %s, scale: 0.001}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n",
             src ? src : ".", statistic);
    sb_objective *o = NULL;
    int st =
        sb_objective_load_string(text, "robust-mass-objective.yaml", tmpdir, &o, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, SB_OK);
    size_t nm = sb_objective_nmetrics(o), nc = sb_objective_ncons(o);
    double x[1] = {m}, *metrics = calloc(nm, sizeof *metrics),
           *margins = calloc(nc ? nc : 1, sizeof *margins);
    int *reached = calloc(nm, sizeof *reached);
    sb_eval ev = {.x = x, .metrics = metrics, .reached = reached, .margins = margins};
    assert_int_equal(sb_objective_evaluate(&ev, o), SB_OK);
    if (ev.status != SB_EVAL_OK) print_error("%s\n", ev.reason);
    assert_int_equal(ev.status, SB_EVAL_OK);
    free(metrics);
    free(margins);
    free(reached);
    sb_objective_free(o);
    return ev.objective;
}

/* mean + 2 sd of a uniform +-1 g about m, in g: m + 2 / sqrt(3) (16 Sobol points: the sample
 * mean is within 0.1 % of m, the sample sd within 2 % of 1/sqrt(3) g); the mean alone is m; the
 * same point twice gives the same value to the bit (common random numbers). */
static void robust_objective_has_its_closed_form(void **state)
{
    (void)state;
    double m = 0.0125, g = 1e3 * m;
    double f = robust_objective_at("mean_plus_k_sigma, k: 2", m);
    double want = g + 2.0 / sqrt(3.0);
    assert_true(fabs(f - want) < 0.02 * 2.0 / sqrt(3.0));
    double fm = robust_objective_at("mean", m);
    assert_true(fabs(fm - g) < 1e-3 * g);
    double f2 = robust_objective_at("mean_plus_k_sigma, k: 2", m);
    assert_memory_equal(&f, &f2, sizeof f);
    /* another design on the same points: the term moves by the mass difference exactly */
    double f3 = robust_objective_at("mean_plus_k_sigma, k: 2", m + 0.001);
    assert_true(fabs((f3 - f) - 1.0) < 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(symmetric_discard_gives_no_impulse),
        cmocka_unit_test(one_perturbed_petal_pushes_along_its_plane),
        cmocka_unit_test(impulse_converges_with_the_output_interval),
        cmocka_unit_test(discard_refuses_what_it_cannot_compute),
        cmocka_unit_test(sobol_first_points_are_the_published_ones),
        cmocka_unit_test(sobol_points_stratify_every_dimension),
        cmocka_unit_test(latin_hypercube_fills_each_stratum_once),
        cmocka_unit_test(quantiles_invert_their_distributions),
        cmocka_unit_test(statistics_follow_the_order_statistics),
        cmocka_unit_test(saltelli_estimators_recover_the_ishigami_indices),
        cmocka_unit_test(study_is_the_same_on_any_jobs),
        cmocka_unit_test(scattered_base_pressure_gives_the_normal_failure_probability),
        cmocka_unit_test(files_locate_their_mistakes),
        cmocka_unit_test(robust_objective_has_its_closed_form),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
