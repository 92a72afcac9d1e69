/* test_strategy.c: the sample-polish strategy, the diagnostics, the sensitivities and the
 * report tables of a campaign (campaign.h), on analytic metric runners with known answers in
 * place of the kernel (the same evaluation code as the kernel's):
 * - a plateau with one narrow basin: a local search from the initial point learns nothing
 *   (status flat, every evaluation the same), sample-polish finds the basin's minimum; its
 *   tables do not depend on --jobs;
 * - a response constraint that is active at the optimum, found to 1e-3 of the optimum a
 *   one-dimensional reduction gives, and reported active with the mass constraint first;
 * - the sensitivities of a known function, central inside the bounds and one-sided at a
 *   bound, against its derivatives;
 * - wall_time_s after a resume is the time the evaluations took, read back from the journal;
 * - campaign.csv: one column per variable, no string in a numeric column. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/campaign.h"
#include "sabot/objective.h"

#include "campaign_testutil.h"

static char dir[256];

/* name in the test's folder. */
static void write_in(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    write_file(path, text);
}

/* An output table under the test's folder (the test fails when it is missing). */
static char *read_out(const char *rel)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, rel);
    char *t = slurp(path);
    assert_non_null(t);
    return t;
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/sabot-test-strategy-XXXXXX");
    assert_non_null(mkdtemp(dir));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    return 0;
}

/* An objective file over the lift design: scoop position and petal mass. */
static void objective_file(const char *name, const char *objective, const char *extra,
                           const char *method)
{
    const char *src = getenv("SABOT_SOURCE_DIR");
    char text[4096];
    snprintf(text, sizeof text,
             "base_design: %s/designs/lift.yaml\n"
             "variables:\n"
             "  geometry.scoop.position_mm: {lower: 8, upper: 30, initial: 12}\n"
             "  mass.petal_mass_kg: {lower: 0.005, upper: 0.015, initial: 0.007}\n"
             "objective:\n%s"
             "penalties: {infeasible: 1000, kernel_failure: 1000}\n"
             "%s"
             "method: %s\n",
             src ? src : ".", objective, extra, method);
    write_in(name, text);
}

static int run(const char *campaign, const char *out, int jobs, int resume, sb_metric_runner fn,
               sb_campaign **keep)
{
    char path[512], od[512], err[4096] = "";
    snprintf(path, sizeof path, "%s/%s", dir, campaign);
    snprintf(od, sizeof od, "%s/%s", dir, out);
    int st = run_campaign_file(path, od, jobs, resume, fn, keep, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    return st;
}

static void set_metric(const char *const *names, size_t n, double *values, const char *name,
                       double v)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(names[i], name)) values[i] = v;
}

static void zero_metrics(size_t n, double *values, int *reached)
{
    for (size_t i = 0; i < n; i++) {
        values[i] = 0;
        reached[i] = 1;
    }
}

/* ---- a plateau with a narrow basin ----
 * contact_time_s = 1e-3 outside the disc of radius 0.2 (in the scaled variables) about
 * u* = (0.75, 0.70), inside 1e-3 (r / 0.2)^2: minimum 0 at xi = 24.5 mm, m = 0.012 kg (the
 * disc covers 13 % of the square: a space-filling sample of 24 points has points in it). The
 * initial point (12 mm, 7 g) lies on the plateau. */
#define BASIN_XI 24.5
#define BASIN_M 0.012

static int basin_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                        size_t n, double *values, int *reached, char *err, size_t errlen, void *ud)
{
    (void)opts;
    (void)err;
    (void)errlen;
    (void)ud;
    double u = (d->geom.xi_ls * 1e3 - 8) / 22 - 0.75, v = (d->mass.petal_mass - 0.005) / 0.01 - 0.7;
    double r = sqrt(u * u + v * v) / 0.2;
    zero_metrics(n, values, reached);
    set_metric(names, n, values, "contact_time_s", 1e-3 * (r < 1 ? r * r : 1));
    set_metric(names, n, values, "mass_kg", d->mass.petal_mass);
    return SB_OK;
}

static void plateau_stalls_local_search_and_sample_polish_finds_the_basin(void **state)
{
    (void)state;
    objective_file("basin-sp.yaml", "  contact_time_s: {weight: 1, scale: 1.0e-3}\n", "",
                   "{algorithm: LN_COBYLA, sample_points: 24, polish: 3, maxeval: 60, "
                   "xtol_rel: 1e-6, seed: 2}");
    objective_file("basin-st.yaml", "  contact_time_s: {weight: 1, scale: 1.0e-3}\n", "",
                   "{algorithm: LN_COBYLA, strategy: starts, maxeval: 60, xtol_rel: 1e-6}");
    write_in("basin.yaml", "name: basin\nstudies:\n"
                           "  - {name: sp, kind: optimize, objective: basin-sp.yaml}\n"
                           "  - {name: st, kind: optimize, objective: basin-st.yaml}\n");
    sb_campaign *c = NULL;
    assert_int_equal(run("basin.yaml", "b1", 1, 0, basin_runner, &c), SB_OK);
    const sb_study_result *sp = sb_campaign_study_result(c, 0),
                          *st = sb_campaign_study_result(c, 1);
    /* the local search from the initial point: every evaluation 1, flagged flat */
    assert_string_equal(st->status, "flat");
    assert_true(st->flat);
    assert_true(st->objective == 1.0);
    assert_non_null(strstr(st->nlopt_explained, "flat"));
    /* sample-polish: the basin's minimum (the objective is r^2: 1e-6 means r < 1e-3) */
    print_message("sample-polish: %s, objective %g at (%g, %g)\n", sp->status, sp->objective,
                  sp->best_x[0], sp->best_x[1]);
    assert_string_equal(sp->status, "ok");
    assert_string_equal(sp->strategy, "sample-polish");
    assert_true(sp->objective < 1e-6);
    assert_true(fabs(sp->best_x[0] - BASIN_XI) < 0.05);
    assert_true(fabs(sp->best_x[1] - BASIN_M) < 3e-5);
    assert_int_equal(sp->nat_bounds, 0);
    sb_campaign_free(c);
    /* the tables do not depend on the threads */
    assert_int_equal(run("basin.yaml", "b3", 3, 0, basin_runner, NULL), SB_OK);
    const char *tables[] = {"campaign.csv",   "campaign.md",        "sp/history.csv",
                            "st/history.csv", "sp/sensitivity.csv", NULL};
    for (int i = 0; tables[i]; i++) {
        char a[300], b[300];
        snprintf(a, sizeof a, "b1/%s", tables[i]);
        snprintf(b, sizeof b, "b3/%s", tables[i]);
        char *ta = read_out(a), *tb = read_out(b);
        assert_string_equal(ta, tb);
        free(ta);
        free(tb);
    }
}

/* ---- an active response constraint ----
 * contact_time_s = 1e-4 (1 + ((xi - 20)/10)^2), separation_distance_m = 0.01/m + 0.0005
 * (xi - 10)^2; minimise contact/1e-4 + mass/0.01 kg with separation_distance_m <= 0.75 and
 * petal_mass_max_kg 0.0145. For each xi the least mass meeting the bound is
 * m(xi) = 0.01 / (0.75 - 0.0005 (xi - 10)^2); the optimum minimises F(xi) = 1 + ((xi - 20)/10)^2
 * + m(xi)/0.01 (found here by a golden-section search), where the response constraint is
 * active; the mass bound is active too when m(xi*) > 0.0145, which it is not here. */
static int tradeoff_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                           size_t n, double *values, int *reached, char *err, size_t errlen,
                           void *ud)
{
    (void)opts;
    (void)err;
    (void)errlen;
    (void)ud;
    double xi = d->geom.xi_ls * 1e3, m = d->mass.petal_mass;
    zero_metrics(n, values, reached);
    set_metric(names, n, values, "contact_time_s", 1e-4 * (1 + pow((xi - 20) / 10, 2)));
    set_metric(names, n, values, "separation_distance_m",
               0.01 / m + 0.0005 * (xi - 10) * (xi - 10));
    set_metric(names, n, values, "mass_kg", m);
    return SB_OK;
}

static double reduced_objective(double xi)
{
    double m = 0.01 / (0.75 - 0.0005 * (xi - 10) * (xi - 10));
    return 1 + pow((xi - 20) / 10, 2) + m / 0.01;
}

static void active_response_constraint_is_met_and_reported(void **state)
{
    (void)state;
    objective_file("resp.yaml",
                   "  contact_time_s: {weight: 1, scale: 1.0e-4}\n"
                   "  mass_kg: {weight: 1, scale: 0.01}\n"
                   "  separation_distance_m: {weight: 0, scale: 1, if_not_reached: 50}\n",
                   "constraints: {petal_mass_max_kg: 0.0145}\n"
                   "response_constraints:\n"
                   "  separation_distance_m: {max: 0.75, if_not_reached: 50, scale: 0.1}\n",
                   "{algorithm: LN_COBYLA, sample_points: 20, polish: 2, maxeval: 200, "
                   "xtol_rel: 1e-8, seed: 5}");
    write_in("resp-c.yaml", "studies:\n  - {name: r, kind: optimize, objective: resp.yaml}\n");
    /* the truth: golden section on F over xi in [8, 30] (F is unimodal there) */
    double a = 8, b = 30, g = (sqrt(5) - 1) / 2;
    for (int i = 0; i < 200; i++) {
        double x1 = b - g * (b - a), x2 = a + g * (b - a);
        if (reduced_objective(x1) < reduced_objective(x2))
            b = x2;
        else
            a = x1;
    }
    double xi_star = 0.5 * (a + b), f_star = reduced_objective(xi_star);
    sb_campaign *c = NULL;
    assert_int_equal(run("resp-c.yaml", "r", 2, 0, tradeoff_runner, &c), SB_OK);
    const sb_study_result *r = sb_campaign_study_result(c, 0);
    print_message("response-constrained optimum: F %.8f at xi %.4f (truth %.8f at %.4f)\n",
                  r->objective, r->best_x[0], f_star, xi_star);
    assert_true(r->feasible);
    assert_true(fabs(r->objective - f_star) < 1e-3 * f_star);
    assert_true(fabs(r->best_x[0] - xi_star) < 0.05);
    int found = 0;
    for (size_t i = 0; i < r->nactive; i++)
        if (!strcmp(r->active_constraints[i], "separation_distance_m_max")) {
            assert_string_equal(r->active_kinds[i], "response");
            found = 1;
        }
    assert_true(found);
    sb_campaign_free(c);
}

/* ---- sensitivities of a known function ----
 * separation_distance_m = 0.01/m + 0.0005 (xi - 10)^2 at the best point of a grid study whose
 * best is (xi = 10 + 4, m = 0.015, at its upper bound): d/dxi = 0.001 (xi - 10), d/dm =
 * -0.01/m^2 (one-sided, second order: error ~ h^2 f'''/3 relative 3e-5 with h = 1e-4 kg). */
static void sensitivities_match_the_derivatives(void **state)
{
    (void)state;
    objective_file("sens.yaml",
                   "  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 50}\n", "",
                   "{algorithm: LN_COBYLA, maxeval: 10, sensitivity_step: 0.01}");
    write_in("sens-c.yaml", "studies:\n"
                            "  - name: g\n"
                            "    kind: parameter\n"
                            "    objective: sens.yaml\n"
                            "    variables:\n"
                            "      geometry.scoop.position_mm: {lower: 6, upper: 14, points: 3}\n"
                            "      mass.petal_mass_kg: {lower: 0.005, upper: 0.015, points: 3}\n");
    sb_campaign *c = NULL;
    assert_int_equal(run("sens-c.yaml", "s", 1, 0, tradeoff_runner, &c), SB_OK);
    const sb_study_result *r = sb_campaign_study_result(c, 0);
    /* the grid's best: xi 10 (the middle), m 0.015 (its upper bound) */
    assert_true(r->best_x[0] == 10 && r->best_x[1] == 0.015);
    assert_int_equal(r->nat_bounds, 1);
    assert_string_equal(r->at_bound_vars[0], "mass.petal_mass_kg");
    assert_string_equal(r->at_bound_sides[0], "upper");
    assert_non_null(r->sensitivity_objective);
    /* objective = separation distance: d/dxi = 0 (central, exact for a quadratic), d/dm */
    assert_true(fabs(r->sensitivity_objective[0]) < 1e-12);
    double dm = -0.01 / (0.015 * 0.015);
    assert_true(fabs(r->sensitivity_objective[1] / dm - 1) < 1e-4);
    char *t = read_out("s/g/sensitivity.csv");
    assert_non_null(strstr(t, "variable,value,lower,upper,step,scheme,quantity,quantity_value,"
                              "derivative,unit,change_over_range\n"));
    assert_non_null(strstr(t, "geometry.scoop.position_mm,10,6,14,0.08,central,"));
    assert_non_null(strstr(t, "mass.petal_mass_kg,0.015,0.005,0.015,0.0001,backward,"));
    assert_non_null(strstr(t, ",separation_distance_m,")); /* a metric row, units m/kg */
    assert_non_null(strstr(t, "m/kg"));
    free(t);
    sb_campaign_free(c);
}

/* ---- wall time after a resume, and the report table ---- */

static void resumed_wall_time_is_the_computation_and_tables_hold_numbers(void **state)
{
    (void)state;
    objective_file("w.yaml",
                   "  contact_time_s: {weight: 1, scale: 1.0e-4}\n"
                   "  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 50}\n",
                   "constraints: {petal_mass_max_kg: 0.010}\n",
                   "{algorithm: LN_COBYLA, sample_points: 12, polish: 2, maxeval: 20}");
    write_in("w-c.yaml", "studies:\n"
                         "  - {name: o, kind: optimize, objective: w.yaml}\n"
                         "  - name: p\n"
                         "    kind: parameter\n"
                         "    objective: w.yaml\n"
                         "    variables:\n"
                         "      geometry.scoop.position_mm: {lower: 10, upper: 30, points: 3}\n");
    sb_campaign *c = NULL;
    assert_int_equal(run("w-c.yaml", "w", 1, 0, tradeoff_runner, &c), SB_OK);
    double w1 = sb_campaign_study_result(c, 0)->wall_time_s;
    assert_true(w1 > 0);
    sb_campaign_free(c);
    /* every evaluation answered from the journal: the same computation time */
    assert_int_equal(run("w-c.yaml", "w", 1, 1, tradeoff_runner, &c), SB_OK);
    double w2 = sb_campaign_study_result(c, 0)->wall_time_s;
    print_message("wall_time_s %.9g, after a resume %.9g\n", w1, w2);
    assert_true(w1 == w2);
    sb_campaign_free(c);
    char *t = read_out("w/campaign.csv");
    /* a column per variable (the parameter study does not vary the mass: an empty cell), the
     * coefficients, the metrics with their reached flags */
    assert_non_null(strstr(t, ",active_constraints,geometry.scoop.position_mm,mass.petal_mass_kg,"
                              "C_D,C_L,C_M,contact_time_s,"));
    assert_non_null(strstr(t, ",separation_distance_m_reached"));
    assert_null(strstr(t, "not_reached"));
    assert_null(strstr(t, "="));
    assert_non_null(strstr(t, "\no,optimize,sample-polish,ok,1,"));
    assert_non_null(strstr(t, "petal_mass_max_kg")); /* active at the optimum (mass first) */
    free(t);
}

/* ---- a budget set in code is part of the journal's fingerprint ----
 * A campaign run under sb_campaign_set_maxeval(6) resumes under the same budget (nothing to
 * redo: the runner is not called) and is refused at once, before any evaluation, under
 * another budget or none, with a message naming sb_campaign_set_maxeval; the refused resumes
 * leave the complete set byte for byte. */
static atomic_int budget_calls;
static int counting_basin(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                          size_t n, double *values, int *reached, char *err, size_t errlen,
                          void *ud)
{
    atomic_fetch_add(&budget_calls, 1);
    return basin_runner(d, opts, names, n, values, reached, err, errlen, ud);
}

static int run_budget(int maxeval, int resume, char *err, size_t errlen)
{
    char path[512], od[512];
    snprintf(path, sizeof path, "%s/b.yaml", dir);
    snprintf(od, sizeof od, "%s/b-out", dir);
    sb_campaign *c = NULL;
    int st = sb_campaign_load(path, &c, err, errlen);
    if (st) return st;
    sb_campaign_set_runner(c, counting_basin, NULL);
    if (maxeval > 0) sb_campaign_set_maxeval(c, maxeval);
    sb_campaign_opts o;
    sb_campaign_opts_default(&o);
    o.jobs = 2;
    o.resume = resume;
    o.force = !resume;
    o.log = NULL;
    st = sb_campaign_run(c, od, &o, err, errlen);
    sb_campaign_free(c);
    return st;
}

static void a_resume_under_another_budget_is_refused_at_once(void **state)
{
    (void)state;
    objective_file("bo.yaml", "  contact_time_s: {weight: 1, scale: 1.0e-3}\n", "",
                   "{algorithm: LN_COBYLA, strategy: starts, maxeval: 30, seed: 3}");
    write_in("b.yaml", "name: b\nstudies:\n  - {name: o, kind: optimize, objective: bo.yaml}\n");
    char err[4096] = "";
    int st = run_budget(6, 0, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    char *csv = read_out("b-out/campaign.csv"), *hist = read_out("b-out/o/history.csv");
    assert_true(atomic_load(&budget_calls) > 0);
    atomic_store(&budget_calls, 0);
    assert_int_equal(run_budget(6, 1, err, sizeof err), SB_OK);
    assert_int_equal(atomic_load(&budget_calls), 0);
    const int other[] = {4, 0};
    for (size_t i = 0; i < 2; i++) {
        err[0] = '\0';
        st = run_budget(other[i], 1, err, sizeof err);
        print_message("maxeval %d: status %d: %s\n", other[i], st, err);
        assert_int_equal(st, SB_ERR_INPUT);
        assert_non_null(strstr(err, "sb_campaign_set_maxeval"));
        assert_int_equal(atomic_load(&budget_calls), 0);
        char *c2 = read_out("b-out/campaign.csv"), *h2 = read_out("b-out/o/history.csv");
        assert_string_equal(c2, csv);
        assert_string_equal(h2, hist);
        free(c2);
        free(h2);
    }
    free(csv);
    free(hist);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(
            plateau_stalls_local_search_and_sample_polish_finds_the_basin, setup, teardown),
        cmocka_unit_test_setup_teardown(active_response_constraint_is_met_and_reported, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(sensitivities_match_the_derivatives, setup, teardown),
        cmocka_unit_test_setup_teardown(
            resumed_wall_time_is_the_computation_and_tables_hold_numbers, setup, teardown),
        cmocka_unit_test_setup_teardown(a_resume_under_another_budget_is_refused_at_once, setup,
                                        teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
