/* test_optimizer.c: the NLopt driver (optimizer.h) on analytic problems with known optima,
 * through the same evaluation callback the kernel objective uses; and the objective layer
 * (objective.h) on an analytic metric runner, so a whole objective file is optimised without
 * the trajectory kernel. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sys/stat.h>

#include "sabot/campaign.h"
#include "sabot/objective.h"
#include "sabot/optimizer.h"

#include "campaign_testutil.h"

/* ---- problem 1: min (x0 - 1)^2 + (x1 - 2)^2 subject to the mass-like budget
 * x0 + x1 <= 2 (margin 2 - x0 - x1 >= 0). Optimum: the projection of (1, 2) on the budget
 * line, x* = (0.5, 1.5), f* = 0.5, with the constraint active. ---- */

typedef struct quad_ud {
    int calls;
    int stop_after; /* sets *flag after this many calls (0: never) */
    atomic_int *flag;
    int fail_above; /* kernel-failure status for x0 > 2.5 when set */
} quad_ud;

static int quad_eval(sb_eval *ev, void *user_data)
{
    quad_ud *u = user_data;
    u->calls++;
    if (u->stop_after && u->calls >= u->stop_after) atomic_store(u->flag, 1);
    double x0 = ev->x[0], x1 = ev->x[1];
    ev->metrics[0] = x0 + x1; /* the "mass" */
    ev->reached[0] = 1;
    ev->margins[0] = 2.0 - (x0 + x1);
    if (u->fail_above && x0 > 2.5) {
        ev->status = SB_EVAL_FAILURE;
        snprintf(ev->reason, sizeof ev->reason, "analytic failure region x0 > 2.5");
        ev->objective = 100.0;
        return SB_OK;
    }
    ev->objective = (x0 - 1) * (x0 - 1) + (x1 - 2) * (x1 - 2);
    return SB_OK;
}

static sb_optimizer *quad_problem(const char *alg, const char *local, int maxeval, quad_ud *ud)
{
    char err[4096] = "";
    sb_optimizer *o = sb_optimizer_create(2, 1, 1);
    assert_non_null(o);
    assert_int_equal(sb_optimizer_set_variable(o, 0, "x0", -2, 3, 0, err, sizeof err), SB_OK);
    assert_int_equal(sb_optimizer_set_variable(o, 1, "x1", -2, 3, 0, err, sizeof err), SB_OK);
    sb_optimizer_set_metric_name(o, 0, "mass");
    assert_int_equal(sb_optimizer_set_constraint(o, 0, "budget", 1.0, err, sizeof err), SB_OK);
    int st = sb_optimizer_set_algorithm(o, alg, local, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    sb_optimizer_set_stopping(o, maxeval, 0, 1e-8, 0);
    sb_optimizer_set_eval(o, quad_eval, ud);
    return o;
}

static void assert_quad_optimum(sb_optimizer *o, double xtol, double ftol)
{
    int start = -1, feasible = 0;
    double viol = -1;
    const sb_eval *b = sb_optimizer_best(o, &start, &feasible, &viol);
    assert_non_null(b);
    assert_true(feasible);
    assert_true(viol <= 1e-6);
    assert_true(fabs(b->x[0] - 0.5) < xtol);
    assert_true(fabs(b->x[1] - 1.5) < xtol);
    assert_true(fabs(b->objective - 0.5) < ftol);
    /* re-evaluated at the end, to the same numbers */
    const sb_eval *f = sb_optimizer_final(o);
    assert_non_null(f);
    assert_int_equal(f->task, SB_TASK_FINAL);
    assert_true(f->objective == b->objective);
}

static void cobyla_finds_active_budget_optimum_to_1em4(void **state)
{
    (void)state;
    quad_ud ud = {0};
    sb_optimizer *o = quad_problem("LN_COBYLA", NULL, 400, &ud);
    char err[1024];
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
    assert_false(sb_optimizer_wrapped(o));
    assert_string_equal(sb_optimizer_algorithm_desc(o), "LN_COBYLA");
    assert_quad_optimum(o, 1e-4, 1e-4);
    size_t n, fails, inf;
    sb_optimizer_counts(o, &n, &fails, &inf);
    assert_int_equal(n, sb_optimizer_nrecords(o, 0));
    assert_true(n <= 400);
    /* every evaluation of the callback is one record, plus the final re-evaluation */
    assert_int_equal((size_t)ud.calls, n + 1);
    sb_optimizer_free(o);
}

static void bobyqa_is_wrapped_in_auglag_and_finds_optimum_to_1em3(void **state)
{
    (void)state;
    quad_ud ud = {0};
    sb_optimizer *o = quad_problem("LN_BOBYQA", NULL, 3000, &ud);
    char err[1024];
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
    assert_true(sb_optimizer_wrapped(o));
    assert_string_equal(sb_optimizer_algorithm_desc(o), "AUGLAG(LN_BOBYQA)");
    assert_non_null(strstr(sb_optimizer_algorithm_note(o), "AUGLAG"));
    assert_quad_optimum(o, 1e-3, 1e-3);
    sb_optimizer_free(o);
}

static void sbplx_through_explicit_auglag_finds_optimum_to_1em3(void **state)
{
    (void)state;
    quad_ud ud = {0};
    sb_optimizer *o = quad_problem("AUGLAG", "LN_SBPLX", 6000, &ud);
    char err[1024];
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
    assert_false(sb_optimizer_wrapped(o));
    assert_string_equal(sb_optimizer_algorithm_desc(o), "AUGLAG(LN_SBPLX)");
    assert_quad_optimum(o, 1e-3, 1e-3);
    sb_optimizer_free(o);
}

static void isres_with_seed_finds_optimum_to_0p05_and_repeats(void **state)
{
    (void)state;
    double x[2][2];
    for (int rep = 0; rep < 2; rep++) {
        quad_ud ud = {0};
        sb_optimizer *o = quad_problem("GN_ISRES", NULL, 3000, &ud);
        sb_optimizer_set_seed(o, 7);
        char err[1024];
        assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
        const sb_eval *b = sb_optimizer_best(o, NULL, NULL, NULL);
        assert_non_null(b);
        x[rep][0] = b->x[0];
        x[rep][1] = b->x[1];
        assert_true(fabs(b->x[0] - 0.5) < 0.05 && fabs(b->x[1] - 1.5) < 0.05);
        sb_optimizer_free(o);
    }
    assert_true(x[0][0] == x[1][0] && x[0][1] == x[1][1]);
}

/* The driver's best is the best feasible record, whatever NLopt ended on. */
static void best_is_lowest_feasible_record(void **state)
{
    (void)state;
    quad_ud ud = {0};
    sb_optimizer *o = quad_problem("LN_COBYLA", NULL, 25, &ud);
    char err[1024];
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
    const sb_eval *b = sb_optimizer_best(o, NULL, NULL, NULL);
    assert_non_null(b);
    int nfeas = 0;
    for (size_t i = 0; i < sb_optimizer_nrecords(o, 0); i++) {
        const sb_eval *r = sb_optimizer_record(o, 0, i);
        assert_int_equal(r->index, (int)i);
        if (!sb_optimizer_feasible(o, r)) continue;
        nfeas++;
        assert_true(b->objective <= r->objective);
    }
    assert_true(nfeas > 0);
    assert_true(sb_optimizer_feasible(o, b));
    sb_optimizer_free(o);
}

static void same_seed_same_history_over_three_starts(void **state)
{
    (void)state;
    sb_optimizer *run[3];
    unsigned long seeds[3] = {11, 11, 12};
    for (int r = 0; r < 3; r++) {
        quad_ud ud = {0};
        run[r] = quad_problem("LN_COBYLA", NULL, 40, &ud);
        char err[1024];
        assert_int_equal(sb_optimizer_set_starts(run[r], 3, err, sizeof err), SB_OK);
        sb_optimizer_set_seed(run[r], seeds[r]);
        assert_int_equal(sb_optimizer_run(run[r], err, sizeof err), SB_OK);
    }
    for (int k = 0; k < 3; k++) {
        size_t n = sb_optimizer_nrecords(run[0], k);
        assert_true(n > 0);
        assert_int_equal(n, sb_optimizer_nrecords(run[1], k));
        for (size_t i = 0; i < n; i++) {
            const sb_eval *a = sb_optimizer_record(run[0], k, i);
            const sb_eval *b = sb_optimizer_record(run[1], k, i);
            assert_int_equal(a->task, k);
            assert_memory_equal(a->x, b->x, 2 * sizeof(double));
            assert_true(a->objective == b->objective);
        }
    }
    /* start 0 is the initial point whatever the seed; later starts move with it */
    assert_memory_equal(sb_optimizer_record(run[0], 0, 0)->x, sb_optimizer_record(run[2], 0, 0)->x,
                        2 * sizeof(double));
    assert_true(sb_optimizer_record(run[0], 1, 0)->x[0] != sb_optimizer_record(run[2], 1, 0)->x[0]);
    for (int r = 0; r < 3; r++)
        sb_optimizer_free(run[r]);
}

static void failures_are_recorded_and_counted(void **state)
{
    (void)state;
    quad_ud ud = {0};
    ud.fail_above = 1;
    sb_optimizer *o = quad_problem("GN_DIRECT_L", NULL, 200, &ud);
    char err[1024];
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
    size_t n, fails, inf, counted = 0;
    sb_optimizer_counts(o, &n, &fails, &inf);
    for (size_t i = 0; i < n; i++) {
        const sb_eval *r = sb_optimizer_record(o, 0, i);
        if (r->status == SB_EVAL_FAILURE) {
            counted++;
            assert_true(r->x[0] > 2.5);
            assert_non_null(strstr(r->reason, "failure region"));
        }
    }
    assert_true(fails > 0);
    assert_int_equal(fails, counted);
    int feasible = 0;
    const sb_eval *b = sb_optimizer_best(o, NULL, &feasible, NULL);
    assert_int_equal(b->status, SB_EVAL_OK);
    assert_true(feasible);
    sb_optimizer_free(o);
}

static void stop_flag_ends_run_as_interrupted_after_5_evaluations(void **state)
{
    (void)state;
    atomic_int flag = 0;
    quad_ud ud = {0};
    ud.stop_after = 5;
    ud.flag = &flag;
    sb_optimizer *o = quad_problem("LN_COBYLA", NULL, 400, &ud);
    sb_optimizer_set_stop_flag(o, &flag);
    char err[1024];
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_ERR_INTERRUPTED);
    assert_true(sb_optimizer_interrupted(o));
    assert_int_equal(sb_optimizer_nrecords(o, 0), 5);
    assert_null(sb_optimizer_final(o)); /* no re-evaluation once stopped */
    assert_non_null(sb_optimizer_best(o, NULL, NULL, NULL));
    sb_optimizer_free(o);
}

static void algorithm_errors_name_the_problem(void **state)
{
    (void)state;
    char err[4096];
    sb_optimizer *o = sb_optimizer_create(2, 1, 1);
    assert_int_equal(sb_optimizer_set_algorithm(o, "LN_COBYLO", NULL, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "did you mean 'LN_COBYLA'"));
    assert_int_equal(sb_optimizer_set_algorithm(o, "LD_MMA", NULL, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "needs gradients"));
    assert_int_equal(sb_optimizer_set_algorithm(o, "LN_COBYLA", "LN_SBPLX", err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "only AUGLAG and MLSL use a local optimizer"));
    /* a global algorithm needs a budget */
    quad_ud ud = {0};
    sb_optimizer_set_eval(o, quad_eval, &ud);
    assert_int_equal(sb_optimizer_set_algorithm(o, "GN_ISRES", NULL, err, sizeof err), SB_OK);
    sb_optimizer_set_stopping(o, 0, 0, 1e-6, 0);
    assert_int_equal(sb_optimizer_check(o, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "maxeval"));
    sb_optimizer_set_stopping(o, 100, 0, 0, 0);
    assert_int_equal(sb_optimizer_check(o, err, sizeof err), SB_OK);
    /* MLSL over a bound-only local, wrapped in AUGLAG for the constraint */
    assert_int_equal(sb_optimizer_set_algorithm(o, "G_MLSL_LDS", "LN_BOBYQA", err, sizeof err),
                     SB_OK);
    assert_string_equal(sb_optimizer_algorithm_desc(o), "AUGLAG(G_MLSL_LDS(LN_BOBYQA))");
    sb_optimizer_free(o);
}

/* The algorithms by name through the public functions alone (the table is the driver's): the
 * derivative-free names, and what each is. */
static void algorithm_names_and_properties(void **state)
{
    (void)state;
    char err[4096];
    size_t n = 0, cobyla = 0;
    for (const char *s; (s = sb_algo_name(n)) != NULL; n++) {
        assert_true(s[1] == 'N' || s[0] == 'G' || s[0] == 'A');
        unsigned p = 99;
        assert_int_equal(sb_algo_properties(s, &p, err, sizeof err), SB_OK);
        cobyla += !strcmp(s, "LN_COBYLA");
    }
    assert_true(n >= 20);
    assert_int_equal(cobyla, 1);
    unsigned p = 0;
    assert_int_equal(sb_algo_properties("LN_COBYLA", &p, err, sizeof err), SB_OK);
    assert_int_equal(p, SB_ALGO_CONSTRAINTS);
    assert_int_equal(sb_algo_properties("LN_BOBYQA", &p, err, sizeof err), SB_OK);
    assert_int_equal(p, 0);
    assert_int_equal(sb_algo_properties("GN_ISRES", &p, err, sizeof err), SB_OK);
    assert_int_equal(p, SB_ALGO_GLOBAL | SB_ALGO_CONSTRAINTS);
    assert_int_equal(sb_algo_properties("AUGLAG", &p, err, sizeof err), SB_OK);
    assert_true(p & SB_ALGO_USES_LOCAL);
    assert_int_equal(sb_algo_properties("G_MLSL_LDS", &p, err, sizeof err), SB_OK);
    assert_int_equal(p & (SB_ALGO_USES_LOCAL | SB_ALGO_GLOBAL),
                     SB_ALGO_USES_LOCAL | SB_ALGO_GLOBAL);
    assert_int_equal(sb_algo_properties("LD_MMA", &p, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "needs gradients"));
    assert_int_equal(p, 0);
    assert_int_equal(sb_algo_properties("LN_COBYLO", &p, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "did you mean 'LN_COBYLA'"));
}

static void bad_bounds_and_initial_are_refused(void **state)
{
    (void)state;
    char err[1024];
    sb_optimizer *o = sb_optimizer_create(1, 0, 0);
    assert_int_equal(sb_optimizer_set_variable(o, 0, "a", 2, 1, 1.5, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "lower < upper"));
    assert_int_equal(sb_optimizer_set_variable(o, 0, "a", 0, 1, 1.5, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "outside the bounds"));
    sb_optimizer_free(o);
}

/* ---- problem 2: a whole objective file, on the shipped lift design, with an analytic
 * metric runner in place of the kernel:
 *   contact_time_s        = 1e-4 (1 + ((xi_ls - 20 mm) / 10 mm)^2)
 *   separation_distance_m = 0.01 kg m / m_petal, not reached when xi_ls > 30 mm
 * objective contact/1e-4 + separation/1 with petal_mass_max_kg = 0.010, so the optimum is
 * xi_ls = 20 mm, m = 0.010 kg (mass constraint active), objective 2.0. ---- */

typedef struct an_ud {
    int calls;
} an_ud;

static int analytic_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                           size_t n, double *values, int *reached, char *err, size_t errlen,
                           void *user_data)
{
    (void)opts;
    (void)err;
    (void)errlen;
    an_ud *u = user_data;
    u->calls++;
    double xi = d->geom.xi_ls * 1e3, m = d->mass.petal_mass;
    for (size_t i = 0; i < n; i++) {
        values[i] = 0;
        reached[i] = 1;
        if (!strcmp(names[i], "contact_time_s"))
            values[i] = 1e-4 * (1 + pow((xi - 20) / 10, 2));
        else if (!strcmp(names[i], "separation_distance_m")) {
            values[i] = 0.01 / m;
            reached[i] = xi <= 30;
        } else if (!strcmp(names[i], "mass_kg"))
            values[i] = m;
    }
    return SB_OK;
}

static char *analytic_objective_text(const char *alg, int maxeval)
{
    const char *src = getenv("SABOT_SOURCE_DIR");
    static char buf[4096];
    snprintf(buf, sizeof buf,
             "name: analytic\n"
             "base_design: %s/designs/lift.yaml\n"
             "variables:\n"
             "  geometry.scoop.position_mm: {lower: 8, upper: 34, initial: 12}\n"
             "  mass.petal_mass_kg: {lower: 0.005, upper: 0.015, initial: 0.007}\n"
             "objective:\n"
             "  contact_time_s: {weight: 1, scale: 1.0e-4}\n"
             "  separation_distance_m: {weight: 1, scale: 1.0, if_not_reached: 50}\n"
             "penalties: {infeasible: 1000, kernel_failure: 1000}\n"
             "constraints:\n"
             "  petal_mass_max_kg: 0.010\n"
             "  sabot_mass_max_kg: 0.033\n"
             "method: {algorithm: %s, maxeval: %d, xtol_rel: 1.0e-7, seed: 3}\n",
             src ? src : ".", alg, maxeval);
    return buf;
}

static sb_optimizer *optimizer_for(const sb_objective *obj)
{
    char err[1024];
    sb_optimizer *o = sb_optimizer_create(sb_objective_nvars(obj), sb_objective_nmetrics(obj),
                                          sb_objective_ncons(obj));
    assert_non_null(o);
    for (size_t i = 0; i < sb_objective_nvars(obj); i++) {
        double lo, hi, x0;
        sb_objective_var_bounds(obj, i, &lo, &hi, &x0);
        assert_int_equal(sb_optimizer_set_variable(o, i, sb_objective_var_key(obj, i), lo, hi, x0,
                                                   err, sizeof err),
                         SB_OK);
    }
    for (size_t i = 0; i < sb_objective_nmetrics(obj); i++)
        sb_optimizer_set_metric_name(o, i, sb_objective_metric_name(obj, i));
    for (size_t i = 0; i < sb_objective_ncons(obj); i++)
        assert_int_equal(sb_optimizer_set_constraint(o, i, sb_objective_con_name(obj, i),
                                                     sb_objective_con_scale(obj, i), err,
                                                     sizeof err),
                         SB_OK);
    const sb_method *m = sb_objective_method(obj);
    assert_int_equal(
        sb_optimizer_set_algorithm(o, m->algorithm, m->local_algorithm, err, sizeof err), SB_OK);
    sb_optimizer_set_stopping(o, m->maxeval, m->maxtime, m->xtol_rel, m->ftol_rel);
    sb_optimizer_set_seed(o, m->seed);
    sb_optimizer_set_eval(o, sb_objective_evaluate, (void *)obj);
    return o;
}

static void objective_file_with_analytic_runner(const char *alg, int maxeval, double xtol_mm,
                                                double mtol, double ftol)
{
    char err[4096] = "";
    sb_objective *obj = NULL;
    int st = sb_objective_load_string(analytic_objective_text(alg, maxeval), "analytic.yaml", ".",
                                      &obj, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    an_ud ud = {0};
    sb_objective_set_runner(obj, analytic_runner, &ud);
    sb_optimizer *o = optimizer_for(obj);
    assert_int_equal(sb_optimizer_run(o, err, sizeof err), SB_OK);
    int feasible = 0;
    const sb_eval *b = sb_optimizer_best(o, NULL, &feasible, NULL);
    assert_non_null(b);
    assert_true(feasible);
    assert_true(fabs(b->x[0] - 20.0) < xtol_mm);
    assert_true(fabs(b->x[1] - 0.010) < mtol);
    assert_true(fabs(b->objective - 2.0) < ftol);
    int im = sb_objective_metric_index(obj, "mass_kg");
    assert_true(im >= 0);
    assert_true(fabs(b->metrics[im] - b->x[1]) < 1e-15);
    sb_optimizer_free(o);
    sb_objective_free(obj);
}

static void cobyla_optimises_objective_file_to_0p01mm_and_1em6kg(void **state)
{
    (void)state;
    objective_file_with_analytic_runner("LN_COBYLA", 300, 0.01, 1e-6, 1e-4);
}

static void bobyqa_via_auglag_optimises_objective_file_to_0p05mm_and_1em5kg(void **state)
{
    (void)state;
    objective_file_with_analytic_runner("LN_BOBYQA", 3000, 0.05, 1e-5, 1e-3);
}

/* A point with a negative geometric margin never reaches the runner. */
static void geometric_infeasible_point_skips_kernel_with_stated_penalty(void **state)
{
    (void)state;
    char err[4096] = "";
    sb_objective *obj = NULL;
    assert_int_equal(sb_objective_load_string(analytic_objective_text("LN_COBYLA", 10),
                                              "analytic.yaml", ".", &obj, err, sizeof err),
                     SB_OK);
    an_ud ud = {0};
    sb_objective_set_runner(obj, analytic_runner, &ud);
    sb_optimizer *o = optimizer_for(obj);
    sb_eval ev = {0};
    /* xi_ls = 34 mm: the scoop's foot 34 + 7/tan(35 deg) = 44.0 mm... still on the petal */
    double x_ok[2] = {34.0, 0.008};
    assert_int_equal(sb_optimizer_eval_point(o, 0, 0, x_ok, &ev, err, sizeof err), SB_OK);
    assert_int_equal(ev.status, SB_EVAL_OK);
    assert_int_equal(ud.calls, 1);
    /* ... not reached beyond 30 mm: the stated value 50 m is counted */
    assert_true(fabs(ev.objective - (1 + 1.4 * 1.4 + 50.0)) < 1e-9);
    /* xi_ls = 3 mm: the 25 deg chamfer of height 1.5 mm (3.2 mm long) no longer fits ahead */
    double x_bad[2] = {3.0, 0.008};
    assert_int_equal(sb_optimizer_eval_point(o, 0, 1, x_bad, &ev, err, sizeof err), SB_OK);
    assert_int_equal(ev.status, SB_EVAL_INFEASIBLE);
    assert_int_equal(ud.calls, 1);
    assert_true(ev.objective == 1000.0);
    assert_non_null(strstr(ev.reason, "chamfer_length_mm"));
    int ic = -1;
    for (size_t i = 0; i < sb_objective_ncons(obj); i++)
        if (!strcmp(sb_objective_con_name(obj, i), "chamfer_length_mm")) ic = (int)i;
    assert_true(ic >= 0);
    /* margin = xi_ls - 1.5 / tan(25 deg) mm */
    assert_true(fabs(ev.margins[ic] - (3.0 - 1.5 / tan(25 * M_PI / 180))) < 1e-9);
    assert_true(isnan(ev.metrics[0]));
    sb_eval_release(&ev);
    sb_optimizer_free(o);
    sb_objective_free(obj);
}

/* ---- campaigns with an analytic runner: tables independent of the thread count, and a
 * resumed campaign (journal cut part-way, with a torn last line) ends with the same tables,
 * recomputing only what the journal lacks. Trade-off for the Pareto front:
 *   contact_time_s = 1e-4 (1 + ((xi - 20)/10)^2),
 *   separation_distance_m = 0.01/m + 0.0005 (xi - 10)^2. ---- */

static atomic_int tradeoff_calls;

static int tradeoff_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                           size_t n, double *values, int *reached, char *err, size_t errlen,
                           void *user_data)
{
    (void)opts;
    (void)err;
    (void)errlen;
    (void)user_data;
    atomic_fetch_add(&tradeoff_calls, 1);
    double xi = d->geom.xi_ls * 1e3, m = d->mass.petal_mass;
    for (size_t i = 0; i < n; i++) {
        values[i] = 0;
        reached[i] = 1;
        if (!strcmp(names[i], "contact_time_s"))
            values[i] = 1e-4 * (1 + pow((xi - 20) / 10, 2));
        else if (!strcmp(names[i], "separation_distance_m"))
            values[i] = 0.01 / m + 0.0005 * (xi - 10) * (xi - 10);
        else if (!strcmp(names[i], "mass_kg"))
            values[i] = m;
    }
    return SB_OK;
}

static char camp_dir[256];

static void make_campaign_files(void)
{
    snprintf(camp_dir, sizeof camp_dir, "/tmp/sabot-test-opt-XXXXXX");
    assert_non_null(mkdtemp(camp_dir));
    const char *src = getenv("SABOT_SOURCE_DIR");
    char path[512], text[4096];
    snprintf(text, sizeof text,
             "base_design: %s/designs/lift.yaml\n"
             "variables:\n"
             "  geometry.scoop.position_mm: {lower: 8, upper: 30, initial: 12}\n"
             "  mass.petal_mass_kg: {lower: 0.005, upper: 0.015, initial: 0.007}\n"
             "objective:\n"
             "  contact_time_s: {weight: 1, scale: 1.0e-4}\n"
             "  separation_distance_m: {weight: 1, scale: 1.0, if_not_reached: 50}\n"
             "penalties: {infeasible: 1000, kernel_failure: 1000}\n"
             "constraints: {petal_mass_max_kg: 0.010}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 25, seed: 4}\n",
             src ? src : ".");
    snprintf(path, sizeof path, "%s/obj.yaml", camp_dir);
    write_file(path, text);
    snprintf(path, sizeof path, "%s/camp.yaml", camp_dir);
    write_file(path, "name: t\n"
                     "studies:\n"
                     "  - {name: opt, kind: optimize, objective: obj.yaml, starts: 3}\n"
                     "  - name: sweep\n"
                     "    kind: parameter\n"
                     "    objective: obj.yaml\n"
                     "    sampling: lhs\n"
                     "    points: 7\n"
                     "    seed: 9\n"
                     "    variables:\n"
                     "      geometry.scoop.position_mm: {lower: 8, upper: 30}\n"
                     "      mass.petal_mass_kg: {lower: 0.005, upper: 0.015}\n"
                     "  - {name: front, kind: pareto, objective: obj.yaml, points: 2}\n");
}

static int run_campaign(const char *out, int jobs, int resume, char *err, size_t errlen)
{
    char path[512];
    snprintf(path, sizeof path, "%s/camp.yaml", camp_dir);
    return run_campaign_file(path, out, jobs, resume, tradeoff_runner, NULL, err, errlen);
}

static const char *const tables[] = {"campaign.csv",      "opt/history.csv",  "sweep/history.csv",
                                     "front/history.csv", "front/pareto.csv", NULL};

static void assert_same_tables(const char *a, const char *b)
{
    for (size_t i = 0; tables[i]; i++) {
        char pa[512], pb[512];
        snprintf(pa, sizeof pa, "%s/%s", a, tables[i]);
        snprintf(pb, sizeof pb, "%s/%s", b, tables[i]);
        char *ta = slurp(pa), *tb = slurp(pb);
        assert_non_null(ta);
        assert_non_null(tb);
        if (strcmp(ta, tb)) fprintf(stderr, "%s and %s differ\n", pa, pb);
        assert_string_equal(ta, tb);
        free(ta);
        free(tb);
    }
}

static size_t count_lines(const char *text)
{
    size_t n = 0;
    for (; *text; text++)
        n += *text == '\n';
    return n;
}

static void campaign_tables_do_not_depend_on_jobs_and_resume_replays(void **state)
{
    (void)state;
    make_campaign_files();
    char a[512], b[512], c[512], err[4096] = "";
    snprintf(a, sizeof a, "%s/a", camp_dir);
    snprintf(b, sizeof b, "%s/b", camp_dir);
    snprintf(c, sizeof c, "%s/c", camp_dir);
    atomic_store(&tradeoff_calls, 0);
    int st = run_campaign(a, 1, 0, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    int calls_a = atomic_load(&tradeoff_calls);
    assert_int_equal(run_campaign(b, 3, 0, err, sizeof err), SB_OK);
    assert_same_tables(a, b);
    /* the journal: a header and one line per evaluation that reached the runner, with no
     * geometric infeasibility in these bounds */
    char pj[600];
    snprintf(pj, sizeof pj, "%s/journal.jsonl", a);
    char *ja = slurp(pj);
    size_t lines = count_lines(ja);
    assert_int_equal(lines, (size_t)calls_a + 1);
    /* the pareto front is a real trade-off: more than one non-dominated point */
    char pp[600];
    snprintf(pp, sizeof pp, "%s/front/pareto.csv", a);
    char *tp = slurp(pp);
    assert_non_null(tp);
    assert_true(count_lines(tp) >= 3);
    free(tp);
    /* cut the journal after half its lines and add a torn line, as a kill would */
    size_t keep = lines / 2, k = 0;
    const char *p = ja;
    while (k < keep)
        k += *p++ == '\n';
    assert_int_equal(mkdir(c, 0777), 0);
    char *cut = calloc(strlen(ja) + 32, 1);
    assert_non_null(cut);
    size_t nb = (size_t)(p - ja);
    memcpy(cut, ja, nb);
    memcpy(cut + nb, p, 25); /* 25 bytes of the next line, no newline */
    cut[nb + 25] = '\0';
    snprintf(pj, sizeof pj, "%s/journal.jsonl", c);
    write_file(pj, cut);
    free(cut);
    atomic_store(&tradeoff_calls, 0);
    st = run_campaign(c, 2, 1, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    /* only what the journal lacked was computed, and the tables are the same */
    assert_int_equal(atomic_load(&tradeoff_calls), (int)(lines - keep));
    assert_same_tables(a, c);
    char *jc = slurp(pj);
    assert_int_equal(count_lines(jc), lines);
    free(jc);
    free(ja);
    /* a journal from other files is refused */
    char po[512];
    snprintf(po, sizeof po, "%s/obj.yaml", camp_dir);
    FILE *f = fopen(po, "a");
    fputs("# edited\n", f);
    fclose(f);
    assert_int_equal(run_campaign(c, 1, 1, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "written for other files"));
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", camp_dir);
    assert_int_equal(system(cmd), 0);
}

/* sb_campaign_single over one objective file: an optimisation and a front take it, a parameter
 * or an uncertainty study refuses it (it needs a campaign file), an unknown kind is refused;
 * the kinds' names. */
static void single_study_kinds_take_or_refuse_an_objective_file(void **state)
{
    (void)state;
    const char *src = getenv("SABOT_SOURCE_DIR");
    char path[512], err[4096] = "";
    snprintf(path, sizeof path, "%s/objectives/balanced.yaml", src ? src : ".");
    static const struct {
        sb_study_kind kind;
        int status;
        const char *name, *message;
    } want[] = {
        {SB_STUDY_OPTIMIZE, SB_OK, "optimize", NULL},
        {SB_STUDY_PARAMETER, SB_ERR_INPUT, "parameter", "a parameter study needs a campaign file"},
        {SB_STUDY_PARETO, SB_OK, "pareto", NULL},
        {SB_STUDY_UNCERTAINTY, SB_ERR_INPUT, "uncertainty",
         "an uncertainty study needs a campaign file"},
        {(sb_study_kind)7, SB_ERR_INPUT, "?", "study kind 7 (allowed: an sb_study_kind, 0 .. 3)"},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        sb_campaign *c = NULL;
        err[0] = '\0';
        assert_string_equal(sb_study_kind_name(want[i].kind), want[i].name);
        int st = sb_campaign_single(path, want[i].kind, 0, &c, err, sizeof err);
        assert_int_equal(st, want[i].status);
        if (want[i].message) {
            assert_null(c);
            assert_non_null(strstr(err, want[i].message));
            continue;
        }
        assert_non_null(c);
        assert_int_equal(sb_campaign_nstudies(c), 1);
        assert_string_equal(sb_campaign_study_name(c, 0), "balanced");
        sb_campaign_free(c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cobyla_finds_active_budget_optimum_to_1em4),
        cmocka_unit_test(bobyqa_is_wrapped_in_auglag_and_finds_optimum_to_1em3),
        cmocka_unit_test(sbplx_through_explicit_auglag_finds_optimum_to_1em3),
        cmocka_unit_test(isres_with_seed_finds_optimum_to_0p05_and_repeats),
        cmocka_unit_test(best_is_lowest_feasible_record),
        cmocka_unit_test(same_seed_same_history_over_three_starts),
        cmocka_unit_test(failures_are_recorded_and_counted),
        cmocka_unit_test(stop_flag_ends_run_as_interrupted_after_5_evaluations),
        cmocka_unit_test(algorithm_errors_name_the_problem),
        cmocka_unit_test(algorithm_names_and_properties),
        cmocka_unit_test(bad_bounds_and_initial_are_refused),
        cmocka_unit_test(cobyla_optimises_objective_file_to_0p01mm_and_1em6kg),
        cmocka_unit_test(bobyqa_via_auglag_optimises_objective_file_to_0p05mm_and_1em5kg),
        cmocka_unit_test(geometric_infeasible_point_skips_kernel_with_stated_penalty),
        cmocka_unit_test(campaign_tables_do_not_depend_on_jobs_and_resume_replays),
        cmocka_unit_test(single_study_kinds_take_or_refuse_an_objective_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
