/* test_objective_metrics.c: the metrics an objective records beyond the kernel's (objective.h,
 * src/opt/objective_metrics.c). A discard output named as a term or a response constraint is
 * recorded after the kernel's metrics and equals, to the bit, what `sabot discard DESIGN
 * [--perturb FILE]` computes for the point's design (its calls made here independently: the
 * design file, the set-up, a full sb_discard_run); with several cases each case's discard is
 * of the case's design. A robust statistic (OUTPUT.mean, .sd, .p95, .mean_plus_k_sigma) is the
 * statistic of a closed-form scatter (petal 1's mass, uniform +-1 g about the candidate's) and
 * the robust term reuses the same sample (the objective equals the recorded statistic / scale
 * to the bit). Bad names give one located line each. A file that names none records exactly
 * the kernel's list, as before. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/kernel.h"
#include "sabot/objective.h"
#include "sabot/robust.h"
#include "kernel_testutil.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/sabot-test-objmetrics.XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *src_dir(void)
{
    const char *s = getenv("SABOT_SOURCE_DIR");
    return s ? s : ".";
}

static void write_file(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static size_t nkernel(void)
{
    size_t n = 0;
    while (sb_metric_names()[n])
        n++;
    return n;
}

static sb_objective *load_ok(const char *text)
{
    char err[2048] = "";
    sb_objective *o = NULL;
    int st = sb_objective_load_string(text, "m.yaml", tmpdir, &o, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, SB_OK);
    return o;
}

/* One evaluation at x that must be ok; the caller frees ev's arrays with eval_free. */
static sb_eval eval_ok(const sb_objective *o, const double *x)
{
    size_t nm = sb_objective_nmetrics(o), nc = sb_objective_ncons(o);
    sb_eval ev = {.x = x,
                  .metrics = calloc(nm, sizeof(double)),
                  .reached = calloc(nm, sizeof(int)),
                  .margins = calloc(nc ? nc : 1, sizeof(double))};
    assert_int_equal(sb_objective_evaluate(&ev, (void *)o), SB_OK);
    if (ev.status != SB_EVAL_OK) print_error("%s\n", ev.reason);
    assert_int_equal(ev.status, SB_EVAL_OK);
    return ev;
}

static void eval_free(sb_eval *ev)
{
    free(ev->metrics);
    free(ev->reached);
    free(ev->margins);
}

/* What `sabot discard` computes for the conventional design with the scoop angle at angle_deg
 * (and flight.mach at mach when > 0), under perturbation file pert (NULL: the default set-up):
 * the output name. */
static double sabot_discard(double angle_deg, double mach, const char *pert, const char *name)
{
    sb_design d;
    load("conventional", &d);
    char err[1024], path[512];
    assert_int_equal(
        sb_design_set_number(&d, "geometry.scoop.angle_deg", angle_deg, err, sizeof err), SB_OK);
    if (mach > 0)
        assert_int_equal(sb_design_set_number(&d, "flight.mach", mach, err, sizeof err), SB_OK);
    sb_discard_setup s;
    sb_discard_setup_defaults(&s);
    snprintf(path, sizeof path, "%s/%s", tmpdir, pert ? pert : "");
    if (pert) assert_int_equal(sb_discard_setup_load(path, &s, err, sizeof err), SB_OK);
    sb_discard *c = malloc(sizeof *c);
    assert_non_null(c);
    assert_int_equal(sb_discard_build(&s, &d, c, err, sizeof err), SB_OK);
    sb_discard_result r;
    memset(&r, 0, sizeof r);
    int st = sb_discard_run(c, 1, &r, err, sizeof err); /* full: as sabot discard runs it */
    if (st) print_error("%s\n", err);
    assert_int_equal(st, SB_OK);
    double v = NAN;
    assert_int_equal(sb_discard_metric(&r, name, &v), SB_OK);
    sb_discard_result_free(&r);
    free(c);
    return v;
}

static void assert_bits(double got, double want, const char *what)
{
    if (memcmp(&got, &want, sizeof got)) {
        print_error("%s: %.17g, sabot discard %.17g\n", what, got, want);
        fail();
    }
}

/* A term, a weight-0 term and a response constraint on discard outputs, under a perturbation
 * file (one petal pitching, another pushed: a lateral impulse of some mN s). */
static void discard_outputs_equal_sabot_discard_to_the_bit(void **state)
{
    (void)state;
    write_file("pert.yaml",
               "shared: {run.until_downrange_m: 1.5}\n"
               "petal:\n  - {initial.q_degps: 200}\n  - {}\n  - {initial.w_mps: 0.3}\n");
    char text[2048];
    snprintf(text, sizeof text,
             "base_design: %s/designs/conventional.yaml\n"
             "variables: {geometry.scoop.angle_deg: {lower: 20, upper: 60, initial: 35}}\n"
             "discard: {perturb: pert.yaml}\n"
             "objective:\n"
             "  dart_impulse_Ns: {weight: 1, scale: 0.01}\n"
             "  petal3.contact_time_s: {weight: 0, scale: 1.0e-3}\n"
             "response_constraints: {dart_peak_force_N: {max: 500, scale: 100}}\n"
             "penalties: {infeasible: 100, kernel_failure: 100}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n",
             src_dir());
    sb_objective *o = load_ok(text);
    size_t nk = nkernel();
    assert_int_equal(sb_objective_nmetrics(o), nk + 3);
    assert_string_equal(sb_objective_metric_name(o, nk), "dart_impulse_Ns");
    assert_string_equal(sb_objective_metric_name(o, nk + 1), "petal3.contact_time_s");
    assert_string_equal(sb_objective_metric_name(o, nk + 2), "dart_peak_force_N");
    assert_non_null(sb_objective_discard_text(o));
    double x[1] = {41.5};
    sb_eval ev = eval_ok(o, x);
    const char *names[] = {"dart_impulse_Ns", "petal3.contact_time_s", "dart_peak_force_N"};
    double want[3];
    for (int i = 0; i < 3; i++) {
        want[i] = sabot_discard(41.5, 0, "pert.yaml", names[i]);
        assert_bits(ev.metrics[nk + (size_t)i], want[i], names[i]);
        assert_int_equal(ev.reached[nk + (size_t)i], 1);
    }
    assert_true(want[0] > 1e-4); /* a real impulse, not the round-off of a symmetric discard */
    assert_bits(ev.objective, 1.0 * want[0] / 0.01 + 0.0 * want[1] / 1.0e-3, "objective");
    size_t nc = sb_objective_ncons(o);
    assert_string_equal(sb_objective_con_name(o, nc - 1), "dart_peak_force_N_max");
    assert_bits(ev.margins[nc - 1], 500 - want[2], "margin");
    double scale, nr;
    int has_nr;
    assert_int_equal(sb_objective_term_for(o, "dart_impulse_Ns", &scale, &has_nr, &nr), 1);
    assert_true(scale == 0.01);
    eval_free(&ev);
    sb_objective_free(o);
}

/* Two cases at different Mach numbers: each case's discard is of its own design, recorded as
 * OUTPUT@CASE after that case's kernel metrics. Without a perturbation file the discard is
 * symmetric: the petals' contact times, not the dart's impulse, carry the information. */
static void each_case_records_the_discard_of_its_design(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text,
             "base_design: %s/designs/conventional.yaml\n"
             "fixed: {run.until_downrange_m: 1.5}\n"
             "variables: {geometry.scoop.angle_deg: {lower: 20, upper: 60, initial: 35}}\n"
             "evaluate: {cases: [{name: slow, flight.mach: 2.5}, {name: fast, flight.mach: 3.5}]}\n"
             "objective: {sabot_contact_time_s: {weight: 1, scale: 1.0e-3}}\n"
             "penalties: {infeasible: 100, kernel_failure: 100}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n",
             src_dir());
    sb_objective *o = load_ok(text);
    size_t nk = nkernel();
    assert_int_equal(sb_objective_nmetrics(o), 2 * (nk + 1));
    assert_int_equal(sb_objective_metric_index(o, "sabot_contact_time_s@slow"), (int)nk);
    assert_int_equal(sb_objective_metric_index(o, "sabot_contact_time_s@fast"), (int)(2 * nk + 1));
    assert_int_equal(sb_objective_metric_index(o, "contact_time_s@fast"), (int)(nk + 1));
    assert_null(sb_objective_discard_text(o));
    /* the design file's run length, as the objective's fixed sets it */
    double x[1] = {35};
    sb_eval ev = eval_ok(o, x);
    write_file("short.yaml", "shared: {run.until_downrange_m: 1.5}\n");
    double slow = sabot_discard(35, 2.5, "short.yaml", "sabot_contact_time_s");
    double fast = sabot_discard(35, 3.5, "short.yaml", "sabot_contact_time_s");
    assert_bits(ev.metrics[nk], slow, "sabot_contact_time_s@slow");
    assert_bits(ev.metrics[2 * nk + 1], fast, "sabot_contact_time_s@fast");
    assert_true(slow != fast);
    assert_true(fabs(sabot_discard(35, 3.5, "short.yaml", "dart_impulse_Ns")) < 1e-12);
    eval_free(&ev);
    sb_objective_free(o);
}

/* Petal 1's mass uniform +-1 g about the candidate's m over n = 16 Sobol draws, one in each
 * 1/n of the range: mean m (0.1 %), sd 1 g / sqrt(3) (2 %), p95 the type-7 quantile of n
 * stratified points, m + (2 u - 1) g with u = ((n - 1) 0.95 + 1/2) / n (within half a
 * stratum, g / n), mean_plus_k_sigma mean + 2 sd exactly; the robust term (the same statistic of
 * the same output) is the recorded mean_plus_k_sigma / scale to the bit: one sample serves both. */
static void robust_statistics_are_those_of_the_draws(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text,
             "design: %s/designs/lift.yaml\n"
             "discard: {output_interval_mm: 2}\n"
             "shared: {run.until_downrange_m: 0.3}\n"
             "inputs:\n"
             "  - {key: mass.petal_mass_kg, distribution: uniform, half_width: 0.001}\n"
             "sampling: {method: sobol, samples: 8, seed: 3}\n",
             src_dir());
    write_file("mass-uq.yaml", text);
    snprintf(text, sizeof text,
             "base_design: %s/designs/lift.yaml\n"
             "variables: {mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0136}}\n"
             "objective:\n"
             "  contact_time_s: {weight: 0, scale: 1.0e-3}\n"
             "  petal1.mass_kg.mean: {weight: 0, scale: 0.001}\n"
             "response_constraints:\n"
             "  petal1.mass_kg.p95: {max: 0.02}\n"
             "  petal1.mass_kg.sd: {max: 0.01}\n"
             "  petal1.mass_kg.mean_plus_k_sigma: {max: 0.02}\n"
             "penalties: {infeasible: 100, kernel_failure: 100}\n"
             "robust: {uncertainty: mass-uq.yaml, samples: 16, metric: petal1.mass_kg,\n"
             "         statistic: mean_plus_k_sigma, k: 2, scale: 0.001}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n",
             src_dir());
    sb_objective *o = load_ok(text);
    size_t nk = nkernel();
    assert_int_equal(sb_objective_nmetrics(o), nk + 4);
    int im = sb_objective_metric_index(o, "petal1.mass_kg.mean"),
        ip = sb_objective_metric_index(o, "petal1.mass_kg.p95"),
        is = sb_objective_metric_index(o, "petal1.mass_kg.sd"),
        ik = sb_objective_metric_index(o, "petal1.mass_kg.mean_plus_k_sigma");
    assert_true(im == (int)nk && ip == im + 1 && is == im + 2 && ik == im + 3);
    double m = 0.0125, x[1] = {m}, g = 1e-3;
    sb_eval ev = eval_ok(o, x);
    double mean = ev.metrics[im], sd = ev.metrics[is], p95 = ev.metrics[ip], mk = ev.metrics[ik];
    assert_rel(mean, m, 1e-3, "mean");
    assert_rel(sd, g / sqrt(3.0), 0.02, "sd");
    double n = 16, u = ((n - 1) * 0.95 + 0.5) / n;
    assert_abs(p95, m + (2 * u - 1) * g, g / n, "p95");
    assert_bits(mk, mean + 2.0 * sd, "mean_plus_k_sigma");
    assert_bits(ev.objective, 1.0 * mk / 0.001, "objective (the robust term)");
    size_t nc = sb_objective_ncons(o);
    assert_bits(ev.margins[nc - 3], 0.02 - p95, "p95 margin");
    assert_bits(ev.margins[nc - 2], 0.01 - sd, "sd margin");
    eval_free(&ev);
    sb_objective_free(o);
}

/* The conventional objective with line 5 (the second term) replaced. */
static void bad_name(const char *line5, const char *extra, const char *want)
{
    char text[2048], err[2048] = "";
    snprintf(text, sizeof text,
             "base_design: %s/designs/conventional.yaml\n"          /* 1 */
             "variables:\n"                                         /* 2 */
             "  geometry.scoop.angle_deg: {lower: 20, upper: 60}\n" /* 3 */
             "objective:\n"                                         /* 4 */
             "%s\n"                                                 /* 5 */
             "  contact_time_s: {weight: 1, scale: 1.0e-3}\n"       /* 6 */
             "penalties: {infeasible: 100, kernel_failure: 100}\n"  /* 7 */
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n"        /* 8 */
             "%s",                                                  /* 9 */
             src_dir(), line5, extra);
    sb_objective *o = NULL;
    int st = sb_objective_load_string(text, "bad.yaml", tmpdir, &o, err, sizeof err);
    if (st != SB_ERR_INPUT || strncmp(err, want, strlen(want)) || strchr(err, '\n')) {
        print_error("got:  %s\nwant: %s...\n", err, want);
        fail();
    }
    assert_null(o);
}

static void bad_metric_names_are_located(void **state)
{
    (void)state;
    const char *ok = "  mass_kg: {weight: 0, scale: 1}";
    bad_name("  dart_impulse_N: {weight: 1, scale: 0.1}", "",
             "bad.yaml:5:3: error: objective.dart_impulse_N: unknown metric 'dart_impulse_N': did "
             "you mean 'dart_impulse_Ns'? (allowed: a metric of the run (contact_time_s, ");
    bad_name(ok, "response_constraints: {dart_peak_forse_N: {max: 5}}\n",
             "bad.yaml:9:24: error: response_constraints.dart_peak_forse_N: unknown metric "
             "'dart_peak_forse_N': did you mean 'dart_peak_force_N'?");
    bad_name(ok, "response_constraints: {dart_impulse_Ns.p95: {max: 5}}\n",
             "bad.yaml:9:24: error: response_constraints.dart_impulse_Ns.p95: "
             "'dart_impulse_Ns.p95' is a statistic over the draws of a robust section, and the "
             "file has none");
    bad_name("  dart_impulse_Ns.p59: {weight: 1, scale: 0.1}", "",
             "bad.yaml:5:3: error: objective.dart_impulse_Ns.p59: unknown metric "
             "'dart_impulse_Ns.p59': did you mean 'dart_impulse_Ns.p95'?");
    bad_name("  petal4.contact_time_s: {weight: 1, scale: 0.1}", "",
             "bad.yaml:5:3: error: objective.petal4.contact_time_s: unknown metric "
             "'petal4.contact_time_s': did you mean 'petal1.contact_time_s'?");
    bad_name("  sabot_separation_distance_m: {weight: 1, scale: 1}", "",
             "bad.yaml:5:3: error: objective.sabot_separation_distance_m: missing if_not_reached");
    bad_name("  petal2.separation_distance_m: {weight: 1, scale: 1}", "",
             "bad.yaml:5:3: error: objective.petal2.separation_distance_m: missing "
             "if_not_reached");
    bad_name(ok, "discard: {perturb: nope.yaml}\n", "bad.yaml:9:20: error: discard.perturb: ");
    bad_name(ok, "discard: {pertrub: p.yaml}\n",
             "bad.yaml:9:11: error: discard.pertrub: unknown key 'pertrub': did you mean "
             "'perturb'?");
}

/* Every shipped objective file names none of the new metrics: it records the kernel's list,
 * METRIC@CASE case by case, as before. */
static void files_without_them_record_the_kernel_list(void **state)
{
    (void)state;
    const char *files[] = {"balanced",      "conventional-balanced", "conventional-robust",
                           "lift-balanced", "lift-hole-strength",    "lift-robust",
                           "min-contact",   "min-separation",        NULL};
    const char *const *k = sb_metric_names();
    size_t nk = nkernel();
    for (size_t f = 0; files[f]; f++) {
        char path[512], err[2048];
        snprintf(path, sizeof path, "%s/objectives/%s.yaml", src_dir(), files[f]);
        sb_objective *o = NULL;
        int st = sb_objective_load(path, &o, err, sizeof err);
        if (st) print_error("%s\n", err);
        assert_int_equal(st, SB_OK);
        size_t nc = sb_objective_ncases(o);
        assert_int_equal(sb_objective_nmetrics(o), nk * nc);
        assert_null(sb_objective_discard_text(o));
        for (size_t c = 0; c < nc; c++)
            for (size_t i = 0; i < nk; i++) {
                char want[256];
                if (nc == 1)
                    snprintf(want, sizeof want, "%s", k[i]);
                else
                    snprintf(want, sizeof want, "%s@%s", k[i], sb_objective_case_name(o, c));
                assert_string_equal(sb_objective_metric_name(o, c * nk + i), want);
            }
        sb_objective_free(o);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(discard_outputs_equal_sabot_discard_to_the_bit),
        cmocka_unit_test(each_case_records_the_discard_of_its_design),
        cmocka_unit_test(robust_statistics_are_those_of_the_draws),
        cmocka_unit_test(bad_metric_names_are_located),
        cmocka_unit_test(files_without_them_record_the_kernel_list),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
