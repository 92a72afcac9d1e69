/* test_train_table.c: the reflection train from the table over (M1, alpha) (src/physics/
 * train_table.c) against the same train solved shock by shock: exact at the table's nodes,
 * within a stated error between them over the whole table, no step in the loads that the exact
 * train does not have, the same results whichever thread builds the nodes and whichever table
 * object holds them (a table shared by threads, two tables, a freed and recreated one, the
 * default), and the shipped designs' metrics within 1e-5 of the exact train at tight
 * tolerances. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "physics/aero_impl.h"
#include "sabot/aero.h"
#include "sabot/design.h"
#include "sabot/kernel.h"

#include "kernel_testutil.h"

#define DEG (M_PI / 180.0)
#define G 1.4
#define LW 0.02 /* m, the face length of every gap below */

/* The gap flow at inlet Mach M (p1 = 1e5 Pa) through a converging gap of turn alpha, h_in at
 * the front end, vented laterally, with the table or without; the moments int p ds and
 * int p s ds over the face into mo (NULL: not wanted). */
static void gap(double M, double alpha, double h_in, double gamma, int table, sb_gap_flow *g,
                double mo[2])
{
    sb_gap_in in;
    memset(&in, 0, sizeof in);
    in.M1 = M;
    in.p1 = 1e5;
    in.gamma = gamma;
    in.h_in = h_in;
    in.h_e = h_in - LW * tan(alpha);
    in.Lw = LW;
    in.venting = SB_VENT_LATERAL;
    in.max_cells = 200;
    in.skip_totals = 1;
    in.train_table = table;
    assert_int_equal(sb_gap_solve(&in, g), SB_OK);
    if (mo) sb_gap_pressure_moments(g, gamma, 0.0, 0.0, LW, &mo[0], &mo[1]);
}

/* A fixed pseudo-random sequence in [0, 1) (the test draws the same points every run). */
static double draw(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Two results bit for bit the same: the counts, two metrics and every sample. */
static void assert_same_run(const sb_result *a, const sb_result *b)
{
    assert_int_equal(a->rhs_evals, b->rhs_evals);
    assert_int_equal(a->nsamples, b->nsamples);
    assert_memory_equal(&a->separation_distance, &b->separation_distance, sizeof(double));
    assert_memory_equal(&a->max_theta, &b->max_theta, sizeof(double));
    assert_memory_equal(a->samples, b->samples, b->nsamples * sizeof(sb_sample));
}

/* First in the file, while no node of the default table is built: two threads running the same
 * lift trajectory share one new table and build its nodes at once; both give what a third run,
 * on the default table (built by that run alone), gives, bit for bit (a node's content depends
 * on its (M1, alpha) alone). The shared table holds each node once: as many nodes as the
 * default table, which one thread built, and a run on the built table adds none. */
static void test_threads_sharing_a_table_give_identical_results(void **st)
{
    (void)st;
    sb_train_table *t = sb_train_table_create();
    assert_non_null(t);
    size_t n0 = 1, nd = 0;
    sb_train_table_stats(t, &n0, NULL);
    assert_int_equal(n0, 0);
    static run_job j[4];
    for (int i = 0; i < 4; i++) {
        memset(&j[i], 0, sizeof j[i]);
        load("lift", &j[i].d);
        j[i].metrics_only = 1;
        j[i].table = i == 2 ? NULL : t;
    }
    pthread_t th[2];
    for (int i = 0; i < 2; i++)
        assert_int_equal(pthread_create(&th[i], NULL, run_job_thread, &j[i]), 0);
    for (int i = 0; i < 2; i++)
        assert_int_equal(pthread_join(th[i], NULL), 0);
    size_t n1 = 0, bytes = 0;
    sb_train_table_stats(t, &n1, &bytes);
    run_job_thread(&j[2]);
    sb_train_table_stats(NULL, &nd, NULL);
    run_job_thread(&j[3]);
    size_t n2 = 0;
    sb_train_table_stats(t, &n2, NULL);
    print_message("lift cg: %zu nodes (%.1f MB) in the shared table, %zu in the default\n", n1,
                  bytes / 1e6, nd);
    assert_true(n1 > 0);
    assert_int_equal(n1, nd);
    assert_int_equal(n2, n1);
    for (int i = 0; i < 4; i++)
        assert_int_equal(j[i].rc, SB_OK);
    for (int i = 0; i < 4; i++)
        if (i != 2) assert_same_run(&j[i].r, &j[2].r);
    for (int i = 0; i < 4; i++)
        sb_result_free(&j[i].r);
    sb_train_table_free(t);
}

/* Full runs (samples with the loads) on two tables, on a table created after freeing the
 * first (its address may be the freed one's: the thread's last lookup must not be taken from
 * the freed table), on the default table, and on the default table recreated after
 * sb_train_table_free_default: bit for bit the same. And one gap flow on a given table and on
 * the default: the same cells. */
static void test_two_tables_and_recreated_ones_give_identical_results(void **st)
{
    (void)st;
    enum { RUNS = 5 };
    static run_job j[RUNS];
    sb_train_table *t1 = sb_train_table_create(), *t2 = sb_train_table_create();
    assert_non_null(t1);
    assert_non_null(t2);
    for (int i = 0; i < RUNS; i++) {
        memset(&j[i], 0, sizeof j[i]);
        load("conventional", &j[i].d);
    }
    j[0].table = t1;
    run_job_thread(&j[0]);
    j[1].table = t2;
    run_job_thread(&j[1]);
    sb_train_table_free(t1);
    sb_train_table *t3 = sb_train_table_create();
    assert_non_null(t3);
    j[2].table = t3;
    run_job_thread(&j[2]);
    run_job_thread(&j[3]); /* the default */
    sb_train_table_free_default();
    size_t nd = 1;
    sb_train_table_stats(NULL, &nd, NULL);
    assert_int_equal(nd, 0);
    run_job_thread(&j[4]); /* the default, recreated */
    sb_train_table_stats(NULL, &nd, NULL);
    assert_true(nd > 0);
    for (int i = 0; i < RUNS; i++)
        assert_int_equal(j[i].rc, SB_OK);
    for (int i = 1; i < RUNS; i++)
        assert_same_run(&j[i].r, &j[0].r);
    for (int i = 0; i < RUNS; i++)
        sb_result_free(&j[i].r);

    sb_gap_in in;
    memset(&in, 0, sizeof in);
    in.M1 = 4.0;
    in.p1 = 1e5;
    in.gamma = G;
    in.h_in = 1e-3;
    in.h_e = in.h_in - LW * tan(3.0 * DEG);
    in.Lw = LW;
    in.venting = SB_VENT_LATERAL;
    in.max_cells = 200;
    in.skip_totals = 1;
    in.train_table = 1;
    sb_gap_flow g0, g1;
    assert_int_equal(sb_gap_solve(&in, &g0), SB_OK);
    in.table = t2;
    assert_int_equal(sb_gap_solve(&in, &g1), SB_OK);
    assert_int_equal(g0.ncells, g1.ncells);
    assert_true(g0.ncells > 2);
    assert_memory_equal(g0.xb, g1.xb, (size_t)(g0.ncells + 1) * sizeof(double));
    assert_memory_equal(g0.pc, g1.pc, (size_t)g0.ncells * sizeof(double));
    sb_train_table_free(t2);
    sb_train_table_free(t3);
}

/* At a node of the grid the bicubic weights are (0, 1, 0, 0) in each direction: the table's
 * train is the exact train there, to rounding (1e-12 relative on the moments). */
static void test_table_is_the_exact_train_at_its_nodes(void **st)
{
    (void)st;
    /* nodes: M1 = 1.5 + 0.025 i, alpha = 0.2 deg exp(0.01 j) (train_table.c) */
    const int is[4] = {40, 100, 160, 260}, js[5] = {100, 180, 250, 300, 350};
    int served = 0;
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 5; b++) {
            double M = 1.5 + 0.025 * is[a], alpha = 0.2 * DEG * exp(0.01 * js[b]);
            train_interp ti;
            if (sbi_train_table_lookup(NULL, M, alpha, G, &ti) < 3) continue;
            served++;
            sb_gap_flow g0, g1;
            double m0[2], m1[2];
            gap(M, alpha, 1e-3, G, 0, &g0, m0);
            gap(M, alpha, 1e-3, G, 1, &g1, m1);
            assert_int_equal(g0.regime, g1.regime);
            assert_int_equal(g0.ncells, g1.ncells);
            for (int q = 0; q < 2; q++)
                if (!(fabs(m1[q] - m0[q]) <= 1e-12 * fabs(m0[q]))) {
                    print_error("node M %g alpha %.4f deg: moment %d %.15g, exact %.15g\n", M,
                                alpha / DEG, q, m1[q], m0[q]);
                    fail();
                }
        }
    print_message("%d of 20 nodes served by the table, each exact to 1e-12\n", served);
    assert_true(served >= 12);
}

/* Between the nodes, over the whole table (M1 1.6 to 9.8, alpha 0.3 to 40 deg, h_in 0.1 to 3
 * mm, attached trains only): the moments of the face pressure within 2e-5 of the exact
 * train's (measured: median 2.6e-8, 99 % 9.8e-7, max 4.7e-6); most trains
 * are served by the table. */
static void test_table_within_2e_5_of_exact_train_between_nodes(void **st)
{
    (void)st;
    enum { N = 20000 };
    static double err[2 * N];
    int n = 0, served = 0, tried = 0;
    uint64_t s = 12345;
    while (n < 2 * N) {
        double M = 1.6 + 8.2 * draw(&s), alpha = (0.3 + 39.7 * draw(&s)) * DEG;
        double h_in = 1e-4 + 2.9e-3 * draw(&s), tmax;
        sb_gas_theta_max(M, G, &tmax, NULL);
        if (alpha > tmax) continue;
        tried++;
        train_interp ti;
        if (sbi_train_table_lookup(NULL, M, alpha, G, &ti) >= 3) served++;
        sb_gap_flow g0, g1;
        double m0[2], m1[2];
        gap(M, alpha, h_in, G, 0, &g0, m0);
        gap(M, alpha, h_in, G, 1, &g1, m1);
        for (int q = 0; q < 2; q++)
            err[n++] = fabs(m1[q] - m0[q]) / fabs(m0[q]);
    }
    qsort(err, (size_t)n, sizeof err[0], cmp_double);
    print_message("moments vs exact train, %d values: median %.2g, 99 %% %.2g, max %.2g; "
                  "%d of %d trains served by the table\n",
                  n, err[n / 2], err[n * 99 / 100], err[n - 1], served, tried);
    assert_true(err[n - 1] <= 2e-5);
    assert_true(err[n * 99 / 100] <= 2e-6);
    assert_true(served >= tried / 2);
}

/* The load along a fine sweep of alpha (0.001 deg steps, 17 to 60 of them per table cell) has
 * no step the exact train does not have (a step: a change between neighbours more than 3 times
 * the larger neighbouring change), at the table's cells, its guard and the hand-over to the
 * exact shocks; and it stays within 1e-5 of the exact load all along. */
static void test_table_load_has_no_step_of_its_own(void **st)
{
    (void)st;
    const double Ms[3] = {3.0, 5.0, 7.5}, hs[2] = {3e-3, 5e-4};
    enum { N = 20000 };
    static double F[2][N];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 2; b++) {
            int steps[2] = {0, 0};
            double worst = 0.0;
            for (int t = 0; t < 2; t++) {
                for (int i = 0; i < N; i++) {
                    sb_gap_flow g;
                    double mo[2];
                    gap(Ms[a], (1.0 + 19.0 * i / (N - 1)) * DEG, hs[b], G, t, &g, mo);
                    F[t][i] = mo[0] - 1e5 * LW; /* the gauge force per unit width */
                }
                for (int i = 2; i + 2 < N; i++) {
                    double d = fabs(F[t][i + 1] - F[t][i]);
                    double s = fmax(fabs(F[t][i] - F[t][i - 1]), fabs(F[t][i + 2] - F[t][i + 1]));
                    if (d > 3.0 * s) steps[t]++;
                }
            }
            for (int i = 0; i < N; i++)
                worst = fmax(worst, fabs(F[1][i] - F[0][i]) / fabs(F[0][i]));
            print_message("M %g h_in %g mm: steps %d exact, %d table; largest difference %.2g\n",
                          Ms[a], 1e3 * hs[b], steps[0], steps[1], worst);
            assert_true(steps[1] <= steps[0]);
            assert_true(worst <= 1e-5);
        }
}

/* Another gas than the table's (gamma 1.3): every shock solved, bit for bit the train without
 * the table. */
static void test_other_gamma_solves_every_shock(void **st)
{
    (void)st;
    const double Ms[3] = {2.5, 4.0, 7.0}, as[3] = {2.0, 6.0, 12.0};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            sb_gap_flow g0, g1;
            gap(Ms[a], as[b] * DEG, 1e-3, 1.3, 0, &g0, NULL);
            gap(Ms[a], as[b] * DEG, 1e-3, 1.3, 1, &g1, NULL);
            assert_int_equal(g0.ncells, g1.ncells);
            assert_memory_equal(g0.xb, g1.xb, (size_t)(g0.ncells + 1) * sizeof(double));
            assert_memory_equal(g0.pc, g1.pc, (size_t)g0.ncells * sizeof(double));
        }
}

/* The shipped designs in every mode at rtol 1e-10 and atol 1e-12 m (so that the integrator's
 * own error, about 1e-4 at the default atol whatever rtol, is below the table's): separation
 * distance, contact time (mode heel: pinned time), max pitch (whole run and to separation),
 * contact impulse within 1e-5
 * of the exact train (floors 1 mm, 1 us, 0.01 deg, 1e-6 N s; measured: 8.6e-7 at most). */
static void test_shipped_metrics_within_1e_5_of_exact_train(void **st)
{
    (void)st;
    const char *names[4] = {"conventional", "lift", "lift-hole", "hvp016"};
    double worst = 0.0;
    for (int i = 0; i < 4; i++)
        for (int mode = 0; mode < 3; mode++) {
            double v[2][5];
            for (int t = 0; t < 2; t++) {
                run_job j = {0};
                load(names[i], &j.d);
                j.metrics_only = 1;
                j.d.run.mode = (sb_mode)mode;
                j.d.run.rtol = 1e-10;
                j.d.run.atol_length = 1e-12;
                j.d.model.train_table = t;
                run_job_thread(&j);
                assert_int_equal(j.rc, SB_OK);
                v[t][0] = j.r.separation_distance;
                /* mode heel: the pinned time (the grazing re-contact after the release is the
                 * integrator's noise, not the table's: tests/test_kernel.c) */
                v[t][1] = mode == SB_MODE_HEEL ? j.r.pinned_time : j.r.contact_time;
                v[t][2] = j.r.max_theta / DEG;
                v[t][3] = j.r.max_theta_to_sep / DEG;
                v[t][4] = j.r.contact_impulse;
                sb_result_free(&j.r);
            }
            const double floor[5] = {1e-3, 1e-6, 1e-2, 1e-2, 1e-6};
            for (int q = 0; q < 5; q++) {
                double e = fabs(v[1][q] - v[0][q]) / fmax(fabs(v[0][q]), floor[q]);
                worst = fmax(worst, e);
                if (!(e <= 1e-5)) {
                    print_error("%s mode %d metric %d: table %.10g, exact %.10g (%.2g)\n", names[i],
                                mode, q, v[1][q], v[0][q], e);
                    fail();
                }
            }
        }
    print_message("12 shipped runs: every metric within %.2g of the exact train\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threads_sharing_a_table_give_identical_results),
        cmocka_unit_test(test_two_tables_and_recreated_ones_give_identical_results),
        cmocka_unit_test(test_table_is_the_exact_train_at_its_nodes),
        cmocka_unit_test(test_table_within_2e_5_of_exact_train_between_nodes),
        cmocka_unit_test(test_table_load_has_no_step_of_its_own),
        cmocka_unit_test(test_other_gamma_solves_every_shock),
        cmocka_unit_test(test_shipped_metrics_within_1e_5_of_exact_train),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    sb_train_table_free_default();
    return failed;
}
