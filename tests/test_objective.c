/* test_objective.c: the objective-file parser (objective.h): the shipped objective files load,
 * and every kind of mistake gives its one-line "FILE:LINE:COL: error: FIELD: ..." message with
 * the right position and wording; the key-table parser (core/keytable.h) those sections are
 * read with; the geometric margins are the relations of the sb_design fields they name; and
 * the objective, the design validation and the petal builder agree on what can be built. */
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

#include "sabot/campaign.h"
#include "sabot/geometry.h"
#include "sabot/kernel.h"
#include "sabot/launch.h"
#include "sabot/objective.h"
#include "core/keytable.h"
#include "core/yamlutil.h"
#include "core/util.h"

static const char *src_dir(void)
{
    const char *s = getenv("SABOT_SOURCE_DIR");
    return s ? s : ".";
}

static char objdir[1024];

/* The valid file every case edits: line numbers below refer to it. */
static const char *const base_lines[] = {
    "name: t",                                                             /* 1 */
    "base_design: ../designs/lift-hole.yaml",                              /* 2 */
    "variables:",                                                          /* 3 */
    "  geometry.scoop.position_mm: {lower: 4, upper: 12, initial: 12}",    /* 4 */
    "  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0136}", /* 5 */
    "objective:",                                                          /* 6 */
    "  contact_time_s: {weight: 1, scale: 1.0e-3}",                        /* 7 */
    "  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 8}",   /* 8 */
    "penalties: {infeasible: 100, kernel_failure: 100}",                   /* 9 */
    "constraints: {petal_mass_min_kg: 0.011, petal_mass_max_kg: 0.017}",   /* 10 */
    "method: {algorithm: LN_COBYLA, maxeval: 10}",                         /* 11 */
    NULL};

/* The base file with line `line` replaced by `text` (NULL: deleted). */
static void edited(char *buf, size_t len, int line, const char *text)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; base_lines[i]; i++) {
        const char *l = i + 1 == line ? text : base_lines[i];
        if (!l) continue;
        int w = snprintf(buf + used, len - used, "%s\n", l);
        if (w > 0) used += (size_t)w;
    }
}

static int load(const char *text, sb_objective **o, char *err, size_t errlen)
{
    return sb_objective_load_string(text, "bad.yaml", objdir, o, err, errlen);
}

static int setup(void **state)
{
    (void)state;
    snprintf(objdir, sizeof objdir, "%s/objectives", src_dir());
    return 0;
}

static void base_file_is_valid(void **state)
{
    (void)state;
    char text[4096], err[4096] = "";
    edited(text, sizeof text, 0, NULL);
    sb_objective *o = NULL;
    int st = load(text, &o, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    assert_int_equal(sb_objective_nvars(o), 2);
    assert_string_equal(sb_objective_var_key(o, 0), "geometry.scoop.position_mm");
    double lo, hi, x0;
    sb_objective_var_bounds(o, 1, &lo, &hi, &x0);
    assert_true(lo == 0.010 && hi == 0.018 && x0 == 0.0136);
    assert_int_equal(sb_objective_nterms(o), 2);
    assert_int_equal(sb_objective_method(o)->maxeval, 10);
    assert_int_equal(sb_objective_method(o)->starts, 1);
    /* lift-hole: 2 mass margins, 3 cavity margins, 4 scoop/face margins, the ring chamfer */
    assert_int_equal(sb_objective_ncons(o), 10);
    sb_objective_free(o);
}

/* line 11 as it is, for cases that add a line 12 */
#define M11 "method: {algorithm: LN_COBYLA, maxeval: 10}"

typedef struct bad_case {
    const char *what;
    int line;          /* the line replaced */
    const char *text;  /* its replacement (NULL: deleted) */
    const char *where; /* expected "bad.yaml:L:C: error: FIELD:" prefix */
    const char *says;  /* expected part of the message */
} bad_case;

static const bad_case cases[] = {
    {"unknown top-level key, suggested", 11, "methd: {algorithm: LN_COBYLA, maxeval: 10}",
     "bad.yaml:11:1: error: methd:", "unknown key 'methd': did you mean 'method'?"},
    {"inverted bounds", 4, "  geometry.scoop.position_mm: {lower: 16, upper: 8}",
     "bad.yaml:4:50: error: variables.geometry.scoop.position_mm:",
     "upper 8 is not above lower 16 (allowed: lower < upper)"},
    {"initial outside the bounds", 4,
     "  geometry.scoop.position_mm: {lower: 8, upper: 16, initial: 30}",
     "bad.yaml:4:62: error: variables.geometry.scoop.position_mm:",
     "initial 30 lies outside the bounds (allowed: 8 .. 16)"},
    {"unknown algorithm, nearest suggested", 11, "method: {algorithm: LN_COBYLO, maxeval: 10}",
     "bad.yaml:11:21: error: method.algorithm:",
     "unknown NLopt algorithm 'LN_COBYLO', did you mean 'LN_COBYLA'?"},
    {"unknown metric, nearest suggested", 7, "  contact_tme_s: {weight: 1, scale: 1.0e-3}",
     "bad.yaml:7:3: error: objective.contact_tme_s:",
     "unknown metric 'contact_tme_s': did you mean 'contact_time_s'?"},
    {"unknown design key, nearest suggested", 4,
     "  geometry.scoop.positon_mm: {lower: 8, upper: 16}",
     "bad.yaml:4:3: error: variables.geometry.scoop.positon_mm:",
     "did you mean 'geometry.scoop.position_mm'?"},
    {"missing base design path", 2, NULL,
     "bad.yaml:1:1: error: base_design:", "missing required field"},
    {"base design file not found", 2, "base_design: ../designs/nope.yaml",
     "bad.yaml:2:14: error: base_design:", "cannot read '../designs/nope.yaml'"},
    {"separation term without a not-reached value", 8,
     "  separation_distance_m: {weight: 1, scale: 1}",
     "bad.yaml:8:3: error: objective.separation_distance_m:", "missing if_not_reached"},
    {"global algorithm without a budget", 11, "method: {algorithm: GN_ISRES, xtol_rel: 1e-4}",
     "bad.yaml:11:9: error: method:",
     "GN_ISRES is a global algorithm and needs a stopping budget (allowed: maxeval >= 1 or "
     "maxtime_s > 0)"},
    {"gradient-based algorithm", 11, "method: {algorithm: LD_MMA, maxeval: 10}",
     "bad.yaml:11:21: error: method.algorithm:", "LD_MMA needs gradients"},
    {"non-positive scale", 7, "  contact_time_s: {weight: 1, scale: 0}",
     "bad.yaml:7:38: error: objective.contact_time_s:", "scale 0 (allowed: > 0"},
    {"missing penalties", 9, NULL, "bad.yaml:1:1: error: penalties:", "missing required section"},
    {"local algorithm for a method that has none", 11,
     "method: {algorithm: LN_COBYLA, local_algorithm: LN_SBPLX, maxeval: 10}",
     "bad.yaml:11:49: error: method.local_algorithm:",
     "only AUGLAG and MLSL use a local optimizer"},
    {"mass bounds inverted", 10, "constraints: {petal_mass_min_kg: 0.02, petal_mass_max_kg: 0.01}",
     "bad.yaml:10:59: error: constraints.petal_mass_max_kg:",
     "0.01 is not above petal_mass_min_kg 0.02"},
    {"misspelt field of a variable", 4,
     "  geometry.scoop.position_mm: {lower: 8, upper: 16, initail: 14}",
     "bad.yaml:4:53: error: variables.geometry.scoop.position_mm.initail:",
     "did you mean 'initial'?"},
    {"maxeval not a whole number", 11, "method: {algorithm: LN_COBYLA, maxeval: 10.5}",
     "bad.yaml:11:41: error: method.maxeval:", "10.5"},
    {"every weight zero", 7, "  contact_time_s: {weight: 0, scale: 1.0e-3}", NULL, NULL},
    {"starts below 1", 11, "method: {algorithm: LN_COBYLA, maxeval: 10, starts: 0}",
     "bad.yaml:11:53: error: method.starts:", "out of range"},
    /* fixed, evaluate and response_constraints (a line 12 after the method) */
    {"fixed enum word misspelt, suggested", 11, M11 "\nfixed: {run.mode: contat}",
     "bad.yaml:12:19: error: fixed:", "run.mode: unknown value 'contat', did you mean 'contact'?"},
    {"fixed boolean not a boolean", 11, M11 "\nfixed: {model.expansion: maybe}",
     "bad.yaml:12:26: error: fixed:", "'maybe' is not a boolean"},
    {"evaluate mode misspelt, suggested", 11, M11 "\nevaluate: {modes: [cg, hel]}",
     "bad.yaml:12:24: error: evaluate.modes:", "did you mean 'heel'?"},
    {"evaluate case setting the geometry", 11,
     M11 "\nevaluate: {cases: [{name: a, geometry.scoop.radius_mm: 9}]}",
     "bad.yaml:12:30: error: evaluate.cases[0]:",
     "geometry.scoop.radius_mm is not a condition of the run"},
    {"evaluate with modes and cases", 11,
     M11 "\nevaluate: {modes: [cg], cases: [{name: a, run.mode: cg}]}",
     "bad.yaml:12:11: error: evaluate:", "give modes or cases, not both"},
    {"evaluate combine unknown", 11, M11 "\nevaluate: {modes: [cg, heel], combine: max}",
     "bad.yaml:12:40: error: evaluate.combine:", "allowed: mean, worst"},
    {"response metric misspelt, suggested", 11,
     M11 "\nresponse_constraints: {max_thta_deg: {max: 50}}",
     "bad.yaml:12:24: error: response_constraints.max_thta_deg:", "did you mean 'max_theta_deg'?"},
    {"response without a bound", 11, M11 "\nresponse_constraints: {max_theta_deg: {scale: 5}}",
     "bad.yaml:12:39: error: response_constraints.max_theta_deg:", "no bound"},
    {"response bound 0 without a scale", 11,
     M11 "\nresponse_constraints: {peak_contact_force_N: {max: 0}}",
     "bad.yaml:12:46: error: response_constraints.peak_contact_force_N:",
     "a bound of 0 needs a scale"},
    {"response on separation without if_not_reached", 11,
     M11 "\nresponse_constraints: {separation_distance_m: {max: 2}}",
     "bad.yaml:12:24: error: response_constraints.separation_distance_m:",
     "missing if_not_reached"},
    {"sample-polish with a global algorithm", 11,
     "method: {algorithm: GN_ISRES, strategy: sample-polish, maxeval: 10}",
     "bad.yaml:11:21: error: method.algorithm:", "GN_ISRES is a global algorithm"},
    {"starts under sample-polish", 11,
     "method: {algorithm: LN_COBYLA, strategy: sample-polish, starts: 3}",
     "bad.yaml:11:65: error: method.starts:", "starts belongs to strategy starts"},
    {"polish under strategy starts", 11, "method: {algorithm: LN_COBYLA, starts: 2, polish: 2}",
     "bad.yaml:11:51: error: method.polish:", "polish belongs to strategy sample-polish"},
    {"more polishes than sample points", 11,
     "method: {algorithm: LN_COBYLA, sample_points: 3, polish: 4}",
     "bad.yaml:11:58: error: method.polish:", "4 polishes from 3 sample points"},
    {"refine by a global algorithm", 11,
     "method: {algorithm: LN_COBYLA, refine_algorithm: GN_DIRECT}",
     "bad.yaml:11:50: error: method.refine_algorithm:", "a local algorithm refines"},
    {"unknown strategy", 11, "method: {algorithm: LN_COBYLA, strategy: multistart}",
     "bad.yaml:11:42: error: method.strategy:", "sample-polish"},
    {"response bounds inverted", 11,
     M11 "\nresponse_constraints: {max_theta_deg: {min: 50, max: 10}}",
     "bad.yaml:12:54: error: response_constraints.max_theta_deg:", "max 10 is not above min 50"},
};

static void each_bad_file_gives_its_located_message(void **state)
{
    (void)state;
    char text[4096], err[4096];
    int bad = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const bad_case *c = &cases[i];
        char repl[512];
        const char *t = c->text;
        if (!strcmp(c->what, "every weight zero")) {
            /* both weights to 0: edit line 8 as well */
            edited(text, sizeof text, 7, t);
            char *l8 = strstr(text, "separation_distance_m: {weight: 1");
            assert_non_null(l8);
            l8[strlen("separation_distance_m: {weight: ")] = '0';
        } else {
            if (t) snprintf(repl, sizeof repl, "%s", t);
            edited(text, sizeof text, c->line, t ? repl : NULL);
        }
        sb_objective *o = NULL;
        err[0] = '\0';
        int st = load(text, &o, err, sizeof err);
        if (st != SB_ERR_INPUT) fprintf(stderr, "case '%s' loaded\n", c->what);
        assert_int_equal(st, SB_ERR_INPUT);
        assert_null(o);
        assert_null(strchr(err, '\n')); /* one line */
        const char *where = c->where ? c->where : "bad.yaml:7:3: error: objective:";
        const char *says = c->says ? c->says : "every weight is 0";
        if (strncmp(err, where, strlen(where)) || !strstr(err, says)) {
            fprintf(stderr, "case '%s':\n  got:      %s\n  expected: %s ... %s\n", c->what, err,
                    where, says);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

/* An analytic runner that depends on the run mode (0 cg, 1 heel, 2 contact): contact time
 * (1 + mode) ms, max pitch 10 (1 + mode) deg, separation 0.5 m (not reached in heel). */
static int mode_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                       size_t n, double *values, int *reached, char *err, size_t errlen,
                       void *user_data)
{
    (void)opts;
    (void)err;
    (void)errlen;
    int *calls = user_data;
    (*calls)++;
    double k = 1 + (int)d->run.mode;
    for (size_t i = 0; i < n; i++) {
        values[i] = 0;
        reached[i] = 1;
        if (!strcmp(names[i], "contact_time_s")) values[i] = 1e-3 * k;
        if (!strcmp(names[i], "max_theta_deg")) values[i] = 10 * k;
        if (!strcmp(names[i], "separation_distance_m")) {
            values[i] = 0.5;
            reached[i] = d->run.mode != SB_MODE_HEEL;
        }
        if (!strcmp(names[i], "mass_kg")) values[i] = d->mass.petal_mass;
    }
    return SB_OK;
}

/* A response constraint on the launch-load strength_margin (docs/model.md s14) runs through the
 * kernel: its margin at a point is the launch check's strength margin of the design at that
 * point, computed here independently (sb_launch_check on the built petal), less the bound; the
 * lift-hole petal with its scoop at 12 mm violates it (grooves too short), at 4 mm it is met
 * less badly (longer grooves). */
static void response_constraint_on_the_strength_margin(void **state)
{
    (void)state;
    char text[4096], err[4096] = "";
    edited(text, sizeof text, 11,
           M11 "\nfixed: {run.until_downrange_m: 0.05}\n"
               "response_constraints: {strength_margin: {min: -0.5, scale: 0.05}}");
    sb_objective *o = NULL;
    int st = load(text, &o, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    size_t nc = sb_objective_ncons(o), nm = sb_objective_nmetrics(o), ic = 0;
    while (ic < nc && strcmp(sb_objective_con_name(o, ic), "strength_margin_min"))
        ic++;
    assert_true(ic < nc);
    assert_string_equal(sb_objective_con_kind(o, ic), "response");
    assert_true(sb_objective_con_scale(o, ic) == 0.05);
    double got[2];
    const double xs[2] = {12.0, 4.0};
    for (int k = 0; k < 2; k++) {
        double x[2] = {xs[k], 0.0136}, *metrics = calloc(nm, sizeof *metrics),
               *margins = calloc(nc, sizeof *margins);
        int *reached = calloc(nm, sizeof *reached);
        sb_eval ev = {.x = x, .metrics = metrics, .reached = reached, .margins = margins};
        assert_int_equal(sb_objective_evaluate(&ev, o), SB_OK);
        assert_int_equal(ev.status, SB_EVAL_OK);
        /* the same design, checked here */
        sb_design d = *sb_objective_base(o);
        assert_int_equal(
            sb_design_set_number(&d, "geometry.scoop.position_mm", xs[k], err, sizeof err), SB_OK);
        assert_int_equal(sb_design_set_number(&d, "mass.petal_mass_kg", 0.0136, err, sizeof err),
                         SB_OK);
        sb_petal *p = malloc(sizeof *p);
        sb_launch_out *lo = malloc(sizeof *lo);
        sb_launch_in in;
        assert_int_equal(sb_petal_build(&d, p, err, sizeof err), SB_OK);
        sb_launch_from_design(&d, p, &in);
        assert_int_equal(sb_launch_check(p, &in, lo, err, sizeof err), SB_OK);
        got[k] = margins[ic];
        if (!(fabs(margins[ic] - (lo->strength_margin + 0.5)) < 1e-12))
            fail_msg("x %g: margin %.17g, check %.17g", xs[k], margins[ic],
                     lo->strength_margin + 0.5);
        free(p);
        free(lo);
        free(metrics);
        free(margins);
        free(reached);
    }
    assert_true(got[0] < 0.0);    /* scoop at 12 mm: -0.558 + 0.5 */
    assert_true(got[1] > got[0]); /* scoop forward: longer grooves */
    sb_objective_free(o);
}

/* fixed takes any design key (enums, booleans); evaluate runs each point in several modes and
 * combines them (mean, worst); response_constraints give one margin per bound and case. */
static void fixed_evaluate_and_response_constraints(void **state)
{
    (void)state;
    char text[4096], err[4096] = "";
    edited(text, sizeof text, 11,
           M11 "\nfixed: {run.mode: contact, model.gap_venting: none, model.expansion: true}");
    sb_objective *o = NULL;
    int st = load(text, &o, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    const sb_design *b = sb_objective_base(o);
    assert_int_equal(b->run.mode, SB_MODE_CONTACT);
    assert_int_equal(b->model.venting, SB_VENT_NONE);
    assert_int_equal(b->model.expansion, 1);
    assert_int_equal(sb_objective_ncases(o), 1);
    assert_string_equal(sb_objective_metric_name(o, 0), "contact_time_s");
    sb_objective_free(o);

    for (int worst = 0; worst <= 1; worst++) {
        char add[512];
        snprintf(add, sizeof add,
                 M11 "\nevaluate: {modes: [cg, heel, contact], combine: %s}\n"
                     "response_constraints:\n"
                     "  max_theta_deg: {max: 25}\n"
                     "  separation_distance_m: {max: 1, if_not_reached: 3, scale: 0.5}",
                 worst ? "worst" : "mean");
        edited(text, sizeof text, 11, add);
        st = load(text, &o, err, sizeof err);
        if (st) fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SB_OK);
        size_t nb = 0;
        while (sb_metric_names()[nb])
            nb++;
        assert_int_equal(sb_objective_ncases(o), 3);
        assert_int_equal(sb_objective_nmetrics(o), 3 * nb);
        assert_string_equal(sb_objective_metric_name(o, nb), "contact_time_s@heel");
        int calls = 0;
        sb_objective_set_runner(o, mode_runner, &calls);
        size_t nc = sb_objective_ncons(o), nm = sb_objective_nmetrics(o);
        double x[2] = {10, 0.0136}, *metrics = calloc(nm, sizeof *metrics),
               *margins = calloc(nc, sizeof *margins);
        int *reached = calloc(nm, sizeof *reached);
        sb_eval ev = {.x = x, .metrics = metrics, .reached = reached, .margins = margins};
        assert_int_equal(sb_objective_evaluate(&ev, o), SB_OK);
        assert_int_equal(ev.status, SB_EVAL_OK);
        assert_int_equal(calls, 3);
        /* per case: contact/1e-3 + separation/1 = (1 + mode) + (0.5, 8 not reached, 0.5) */
        double f[3] = {1 + 0.5, 2 + 8, 3 + 0.5};
        double want = worst ? 10.0 : (f[0] + f[1] + f[2]) / 3;
        assert_true(fabs(ev.objective - want) < 1e-12);
        /* max pitch 10, 20, 30 deg against 25: margins 15, 5, -5; separation 0.5, 3 (not
         * reached: the stated value), 0.5 against 1 m: 0.5, -2, 0.5 */
        const char *names[] = {
            "max_theta_deg_max@cg",           "max_theta_deg_max@heel",
            "max_theta_deg_max@contact",      "separation_distance_m_max@cg",
            "separation_distance_m_max@heel", "separation_distance_m_max@contact"};
        const double want_m[] = {15, 5, -5, 0.5, -2, 0.5};
        const double want_s[] = {25, 25, 25, 0.5, 0.5, 0.5};
        for (int k = 0; k < 6; k++) {
            size_t i = 0;
            while (i < nc && strcmp(sb_objective_con_name(o, i), names[k]))
                i++;
            assert_true(i < nc);
            assert_string_equal(sb_objective_con_kind(o, i), "response");
            assert_true(fabs(margins[i] - want_m[k]) < 1e-12);
            assert_true(sb_objective_con_scale(o, i) == want_s[k]);
        }
        assert_string_equal(sb_objective_con_kind(o, 0), "mass");
        free(metrics);
        free(margins);
        free(reached);
        sb_objective_free(o);
    }
}

static void yaml_syntax_error_is_located(void **state)
{
    (void)state;
    char err[1024];
    sb_objective *o = NULL;
    assert_int_equal(load("name: t\nvariables: [unclosed\n", &o, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "bad.yaml:"));
    assert_non_null(strstr(err, "error"));
}

static void shipped_objective_files_load(void **state)
{
    (void)state;
    static const char *const files[] = {
        "min-contact",   "min-separation",      "balanced",           "conventional-balanced",
        "lift-balanced", "conventional-robust", "lift-hole-strength", NULL};
    for (size_t i = 0; files[i]; i++) {
        char path[1200], err[4096] = "";
        snprintf(path, sizeof path, "%s/%s.yaml", objdir, files[i]);
        sb_objective *o = NULL;
        int st = sb_objective_load(path, &o, err, sizeof err);
        if (st) fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SB_OK);
        assert_string_equal(sb_objective_name(o), files[i]);
        assert_true(sb_objective_method(o)->maxeval > 0);
        /* the shipped objectives use the default strategy for rugged landscapes */
        assert_int_equal(sb_objective_method(o)->strategy, SB_STRATEGY_SAMPLE_POLISH);
        sb_objective_free(o);
    }
    char path[1200], err[4096] = "";
    snprintf(path, sizeof path, "%s/default-campaign.yaml", objdir);
    sb_campaign *c = NULL;
    int st = sb_campaign_load(path, &c, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    assert_int_equal(sb_campaign_nstudies(c), 7);
    sb_campaign_free(c);
}

static void bad_campaign_files_give_located_messages(void **state)
{
    (void)state;
    static const struct {
        const char *text, *where, *says;
    } cases[] = {
        {"studies:\n  - name: a\n    kind: optimise\n    objective: balanced.yaml\n",
         "c.yaml:3:11: error: studies[0].kind:", "did you mean 'optimize'?"},
        {"studies:\n  - name: a\n    kind: optimize\n    objective: nope.yaml\n",
         "c.yaml:4:16: error: objective:", "cannot read 'nope.yaml'"},
        {"studies:\n  - name: a/b\n    kind: optimize\n    objective: balanced.yaml\n",
         "c.yaml:2:11: error: name:", "not a folder name"},
        {"studies:\n  - {name: a, kind: optimize, objective: balanced.yaml}\n"
         "  - {name: a, kind: optimize, objective: balanced.yaml}\n",
         "c.yaml:3:12: error: name:", "listed twice"},
        {"studies:\n  - {name: a, kind: parameter, objective: balanced.yaml, sampling: grid,\n"
         "     variables: {geometry.cavity.amplitude_mm: {lower: 1, upper: 4}}}\n",
         "c.yaml:3:48: error: variables.geometry.cavity.amplitude_mm.points:",
         "missing required field"},
        {"studies:\n  - {name: a, kind: optimize, objective: balanced.yaml, points: 3}\n",
         "c.yaml:2:57: error: studies[0].points:", "unknown key 'points'"},
        {"name: x\n", "c.yaml:1:1: error: studies:", "missing required field"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char path[1200], err[4096] = "";
        snprintf(path, sizeof path, "%s/c.yaml", objdir);
        /* campaign files are read from disk: write a temporary one beside the objectives */
        char tmpdir[] = "/tmp/sabot-test-campaign-XXXXXX";
        assert_non_null(mkdtemp(tmpdir));
        char cpath[1200], bal[1200], lnk[1200];
        snprintf(cpath, sizeof cpath, "%s/c.yaml", tmpdir);
        snprintf(bal, sizeof bal, "%s/balanced.yaml", objdir);
        snprintf(lnk, sizeof lnk, "%s/balanced.yaml", tmpdir);
        FILE *f = fopen(cpath, "w");
        assert_non_null(f);
        fputs(cases[i].text, f);
        fclose(f);
        /* the objective file beside it, its base design path resolved from objectives/ */
        FILE *in = fopen(bal, "r"), *out = fopen(lnk, "w");
        assert_non_null(in);
        assert_non_null(out);
        char line[512];
        while (fgets(line, sizeof line, in)) {
            if (!strncmp(line, "base_design:", 12))
                fprintf(out, "base_design: %s/designs/lift-hole.yaml\n", src_dir());
            else
                fputs(line, out);
        }
        fclose(in);
        fclose(out);
        sb_campaign *c = NULL;
        int st = sb_campaign_load(cpath, &c, err, sizeof err);
        remove(cpath);
        remove(lnk);
        rmdir(tmpdir);
        assert_int_equal(st, SB_ERR_INPUT);
        const char *msg = strstr(err, "c.yaml:");
        if (!msg || strncmp(msg, cases[i].where, strlen(cases[i].where)) ||
            !strstr(err, cases[i].says)) {
            fprintf(stderr, "campaign case %zu:\n  got:      %s\n  expected: %s ... %s\n", i, err,
                    cases[i].where, cases[i].says);
            fail();
        }
    }
}

/* The geometric margins are the relations of the section (docs/model.md) on the design's fields. */
static void geometric_margins_follow_the_design_fields(void **state)
{
    (void)state;
    char text[4096], err[4096] = "";
    edited(text, sizeof text, 0, NULL);
    sb_objective *o = NULL;
    assert_int_equal(load(text, &o, err, sizeof err), SB_OK);
    sb_design d = *sb_objective_base(o);
    double g[32], m = 0;
    assert_true(sb_objective_margins(o, &d, g, &m));
    double xi_a = 12.0 + (11.0 - 4.0) / tan(35 * M_PI / 180); /* mm */
    for (size_t i = 0; i < sb_objective_ncons(o); i++) {
        const char *n = sb_objective_con_name(o, i);
        double want = NAN;
        if (!strcmp(n, "cavity_wall_mm")) want = 12.5 - 4.0 - 3.0 - 0.5; /* default min wall */
        if (!strcmp(n, "cavity_front_mm")) want = 22.2 - xi_a;
        if (!strcmp(n, "cavity_rear_mm")) want = 45.0 - 22.2 - 8.0;
        if (!strcmp(n, "inner_face_mm")) want = 45.0 - xi_a;
        if (!strcmp(n, "scoop_position_mm")) want = 12.0;
        if (!strcmp(n, "chamfer_length_mm")) want = 12.0 - 1.5 / tan(25 * M_PI / 180);
        if (!strcmp(n, "petal_mass_max_kg")) want = 0.017 - m;
        if (isnan(want)) continue;
        if (fabs(g[i] - want) > 1e-9) {
            fprintf(stderr, "%s: %.12g, expected %.12g\n", n, g[i], want);
            fail();
        }
    }
    /* a cavity deeper than the wall allows gives a negative margin, continuously */
    d.geom.cav_h = 8.2e-3;
    assert_false(sb_objective_margins(o, &d, g, &m));
    sb_objective_free(o);
}

/* ---- the key-table parser (core/keytable.h) the fixed-shape sections are read with ---- */

typedef struct kt_target {
    double length;
    int count;
    long big;
    int flag, kind;
    char name[8];
    double depth;
} kt_target;

static const char *const kt_words[] = {"alpha", "beta", NULL};
static const sb_key kt_keys[] = {
    SB_KEY_REAL("length_mm", kt_target, length, 1e-3, 0, 100, SB_KEY_REQUIRED | SB_KEY_LO_OPEN,
                "a length, stored in m"),
    SB_KEY_INT("count", kt_target, count, 1, 10, 0, "an integer"),
    SB_KEY_LONG("big", kt_target, big, 0, INFINITY, 0, "a long"),
    SB_KEY_BOOL("flag", kt_target, flag, 0, "a boolean"),
    SB_KEY_ENUM("kind", kt_target, kind, kt_words, 0, "a word"),
    SB_KEY_STRING("name", kt_target, name, 0, "a short string"),
    SB_KEY_REAL("sub.depth_mm", kt_target, depth, 1.0, 0, 5, 0, "a key of a nested mapping"),
};
static const char *const kt_extra[] = {"rows", NULL};
static const sb_keytable kt_table = {kt_keys, SB_NKEYS(kt_keys), kt_extra};

static int kt_apply(const char *text, kt_target *t, unsigned char *present, char *err,
                    size_t errlen)
{
    sb_yaml_doc *doc = NULL;
    int st = sb_yaml_load_string(text, "k.yaml", &doc, err, errlen);
    if (st == SB_OK)
        st = sb_keytable_apply(sb_yaml_root(doc), &kt_table, "sec", t, present, err, errlen);
    sb_yaml_free(doc);
    return st;
}

static void keytable_reads_each_type_and_locates_each_mistake(void **state)
{
    (void)state;
    char err[1024] = "";
    kt_target t = {0};
    t.count = 7; /* a default: kept when the key is absent */
    unsigned char present[SB_NKEYS(kt_keys)];
    int st = kt_apply("length_mm: 12\nbig: 123456789012\nflag: yes\nkind: beta\nname: abc\n"
                      "sub: {depth_mm: 2.5}\nrows: [1, 2]\n",
                      &t, present, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    assert_true(t.length == 12 * 1e-3);
    assert_int_equal(t.count, 7);
    assert_true(t.big == 123456789012L);
    assert_int_equal(t.flag, 1);
    assert_int_equal(t.kind, 1);
    assert_string_equal(t.name, "abc");
    assert_true(t.depth == 2.5);
    const unsigned char want_present[] = {1, 0, 1, 1, 1, 1, 1};
    assert_memory_equal(present, want_present, sizeof want_present);
    char range[64];
    sb_key_range_text(&kt_keys[0], range, sizeof range);
    assert_string_equal(range, "(0, 100]");
    sb_key_range_text(&kt_keys[2], range, sizeof range);
    assert_string_equal(range, ">= 0");
    assert_ptr_equal(sb_keytable_find(&kt_table, "sub.depth_mm"), &kt_keys[6]);
    assert_null(sb_keytable_find(&kt_table, "depth_mm"));

    static const struct {
        const char *text, *where, *says;
    } bad[] = {
        {"lenght_mm: 12\n", "k.yaml:1:1: error: sec.lenght_mm: ",
         "unknown key 'lenght_mm': did you mean 'length_mm'? (allowed: length_mm, count, big, "
         "flag, kind, name, sub, rows)"},
        {"count: 2\n", "k.yaml:1:1: error: sec.length_mm: ", "missing required field"},
        {"length_mm: 0\n",
         "k.yaml:1:12: error: sec.length_mm: ", "0 is out of range (allowed: (0, 100])"},
        {"length_mm: 12mm\n", "k.yaml:1:12: error: sec.length_mm: ", "'12mm' is not a number"},
        {"length_mm: 1\ncount: 2.5\n",
         "k.yaml:2:8: error: sec.count: ", "'2.5' is not an integer (allowed: [1, 10])"},
        {"length_mm: 1\ncount: 11\n",
         "k.yaml:2:8: error: sec.count: ", "11 is out of range (allowed: [1, 10])"},
        {"length_mm: 1\nflag: maybe\n", "k.yaml:2:7: error: sec.flag: ", "is not a boolean"},
        {"length_mm: 1\nkind: betta\n", "k.yaml:2:7: error: sec.kind: ",
         "unknown value 'betta': did you mean 'beta'? (allowed: alpha, beta)"},
        {"length_mm: 1\nname: abcdefghij\n",
         "k.yaml:2:7: error: sec.name: ", "too long (allowed: at most 7 characters)"},
        {"length_mm: 1\nsub: 3\n",
         "k.yaml:2:6: error: sec.sub: ", "expected a section (a mapping of keys), found a scalar"},
        {"length_mm: 1\nsub: {dept_mm: 1}\n",
         "k.yaml:2:7: error: sec.sub.dept_mm: ", "did you mean 'depth_mm'?"},
        {"length_mm: 1\nsub: {depth_mm: 6}\n",
         "k.yaml:2:17: error: sec.sub.depth_mm: ", "6 is out of range (allowed: [0, 5])"},
        {"length_mm: 1\ncount: 3\ncount: 4\n",
         "k.yaml:3:1: error: sec.count: ", "duplicated key 'count'"},
        {"- a\n", "k.yaml:1:1: error: sec: ", "expected a section (a mapping of keys)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_int_equal(kt_apply(bad[i].text, &t, NULL, err, sizeof err), SB_ERR_INPUT);
        if (strncmp(err, bad[i].where, strlen(bad[i].where)) || !strstr(err, bad[i].says) ||
            strchr(err, '\n')) {
            fprintf(stderr, "keytable case %zu:\n  got:      %s\n  expected: %s ... %s\n", i, err,
                    bad[i].where, bad[i].says);
            fail();
        }
    }
}

/* ---- one test of what can be built: validation, the petal builder and the objective ---- */

/* lift.yaml with the edits (pairs of from, to; NULL-terminated) written into a temporary
 * folder; the path of the result in path. */
static char tmpdir[64];
static void write_lift_variant(const char *name, const char *const *edits, char *path, size_t len)
{
    char src[1200], text[16384] = "";
    snprintf(src, sizeof src, "%s/designs/lift.yaml", src_dir());
    FILE *f = fopen(src, "r");
    assert_non_null(f);
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    for (size_t i = 0; edits && edits[i]; i += 2) {
        char *at = strstr(text, edits[i]);
        assert_non_null(at);
        char rest[16384];
        snprintf(rest, sizeof rest, "%s", at + strlen(edits[i]));
        snprintf(at, sizeof text - (size_t)(at - text), "%s%s", edits[i + 1], rest);
    }
    if (!tmpdir[0]) {
        snprintf(tmpdir, sizeof tmpdir, "/tmp/sabot-test-feasible-XXXXXX");
        assert_non_null(mkdtemp(tmpdir));
    }
    snprintf(path, len, "%s/%s.yaml", tmpdir, name);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int stub_calls;
/* the run options the last call was given */
static const atomic_int *stub_stop;
static int stub_metrics_only;
static int stub_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                       size_t n, double *values, int *reached, char *err, size_t errlen,
                       void *user_data)
{
    (void)d, (void)names, (void)err, (void)errlen, (void)user_data;
    stub_calls++;
    stub_stop = opts ? opts->stop : NULL;
    stub_metrics_only = opts ? opts->metrics_only : -1;
    for (size_t i = 0; i < n; i++) {
        values[i] = 0.0;
        reached[i] = 1;
    }
    return SB_OK;
}

/* An objective over the design file base, with the scoop's position free in [1, 30] mm. */
static sb_objective *scoop_objective(const char *base)
{
    char text[2048], err[4096] = "";
    snprintf(text, sizeof text,
             "name: feasible\n"
             "base_design: %s\n"
             "variables:\n"
             "  geometry.scoop.position_mm: {lower: 1, upper: 30}\n"
             "objective:\n"
             "  contact_time_s: {weight: 1, scale: 1.0e-3}\n"
             "penalties: {infeasible: 100, kernel_failure: 50}\n"
             "constraints: {petal_mass_max_kg: 0.5, min_wall_mm: 0}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n",
             base);
    sb_objective *o = NULL;
    int st = sb_objective_load_string(text, "feasible.yaml", objdir, &o, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    sb_objective_set_runner(o, stub_runner, NULL);
    return o;
}

/* At scoop position xi_mm: sb_design_validate, sb_petal_build, sb_objective_margins and the
 * evaluation give the same answer, want_ok; a refusal names key (validate and build) and the
 * margin name (the objective's reason). */
static void assert_same_answer(const sb_objective *o, double xi_mm, int want_ok, const char *key,
                               const char *margin)
{
    sb_design d;
    char err[4096] = "", berr[1024] = "";
    assert_int_equal(sb_objective_design_at(o, &xi_mm, &d, err, sizeof err), SB_OK);
    int valid = sb_design_validate(&d, err, sizeof err) == SB_OK;
    sb_petal p;
    int built = sb_petal_build(&d, &p, berr, sizeof berr) == SB_OK;
    double g[32], m = NAN;
    int feasible = sb_objective_margins(o, &d, g, &m);
    double x[1] = {xi_mm};
    double metrics[64], margins[32];
    int reached[64];
    sb_eval ev = {.x = x, .metrics = metrics, .reached = reached, .margins = margins};
    int calls = stub_calls;
    assert_int_equal(sb_objective_evaluate(&ev, (void *)o), SB_OK);
    int ran = stub_calls > calls;
    if (valid != want_ok || built != want_ok || feasible != want_ok || ran != want_ok ||
        (ev.status == SB_EVAL_OK) != want_ok) {
        fprintf(stderr,
                "scoop at %g mm: want %d; validate %d (%s), build %d (%s), margins %d, "
                "evaluation %s (%s)\n",
                xi_mm, want_ok, valid, err, built, berr, feasible, sb_eval_status_name(ev.status),
                ev.reason);
        fail();
    }
    if (!want_ok) {
        assert_non_null(strstr(err, key));
        assert_non_null(strstr(berr, key));
        assert_non_null(strstr(ev.reason, margin));
        assert_true(ev.objective == 100.0);
        int ic = -1;
        for (size_t i = 0; i < sb_objective_ncons(o); i++)
            if (!strcmp(sb_objective_con_name(o, i), margin)) ic = (int)i;
        assert_true(ic >= 0 && ev.margins[ic] < 0 && g[ic] == ev.margins[ic]);
    } else {
        assert_true(isfinite(m) && m > 0);
        for (size_t i = 0; i < sb_objective_ncons(o); i++)
            assert_true(g[i] == ev.margins[i]); /* the mass from the same section */
    }
}

/* The located line FILE:LINE:COL of the value after `pattern` in the file at path. */
static void located_at(const char *path, const char *pattern, char *where, size_t len)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[1024];
    int ln = 0;
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *at = strstr(line, pattern);
        if (at) {
            snprintf(where, len, "%s:%d:%d: error: ", path, ln,
                     (int)(at - line + strlen(pattern)) + 1);
            fclose(f);
            return;
        }
    }
    fclose(f);
    fail_msg("%s not in %s", pattern, path);
}

/* The lift design (outer 25 deg chamfer over the 1.5 mm ring: 3.2 mm long): the scoop at 5 mm
 * is buildable everywhere; at 3 mm the chamfer would run past the scoop's top, and all of them
 * refuse it (sabot run used to run it while the objective called it infeasible). */
static void lift_scoop_positions_get_one_answer_everywhere(void **state)
{
    (void)state;
    char path[256], bad[256], err[4096] = "", where[512];
    write_lift_variant("lift", NULL, path, sizeof path);
    sb_objective *o = scoop_objective(path);
    assert_same_answer(o, 5.0, 1, NULL, NULL);
    assert_same_answer(o, 12.0, 1, NULL, NULL);
    assert_same_answer(o, 3.0, 0, "geometry.ring.chamfer_angle_deg", "chamfer_length_mm");
    assert_same_answer(o, 36.0, 0, "geometry.scoop.position_mm", "inner_face_mm");
    sb_objective_free(o);
    /* the design file with the scoop at 3 mm: refused at load, at the chamfer's angle */
    static const char *const at3[] = {"position_mm: 12 ", "position_mm: 3  ", NULL};
    write_lift_variant("lift-at-3", at3, bad, sizeof bad);
    sb_design d;
    assert_int_equal(sb_design_load(bad, &d, err, sizeof err), SB_ERR_INPUT);
    located_at(bad, "chamfer_angle_deg: ", where, sizeof where);
    assert_int_equal(strncmp(err, where, strlen(where)), 0);
    assert_non_null(strstr(err, "geometry.ring.chamfer_angle_deg: 25 deg makes the outer chamfer"));
    unlink(bad);
    unlink(path);
}

/* An inner chamfer longer than the ring: refused at load with its location (it used to load
 * and fail in the petal builder without one), by the builder and by the objective. */
static void inner_chamfer_longer_than_the_ring_gets_one_answer_everywhere(void **state)
{
    (void)state;
    char path[256], bad[256], err[4096] = "", where[512];
    /* 1.5 mm at 5 deg: 17.1 mm long; the base design puts the scoop at 20 mm */
    static const char *const inner[] = {"chamfer_side: outer",
                                        "chamfer_side: inner",
                                        "chamfer_angle_deg: 25",
                                        "chamfer_angle_deg: 5 ",
                                        "position_mm: 12 ",
                                        "position_mm: 20 ",
                                        NULL};
    write_lift_variant("inner", inner, path, sizeof path);
    sb_objective *o = scoop_objective(path);
    assert_same_answer(o, 20.0, 1, NULL, NULL);
    assert_same_answer(o, 12.0, 0, "geometry.ring.chamfer_angle_deg", "chamfer_length_mm");
    sb_objective_free(o);
    static const char *const inner12[] = {"chamfer_side: outer", "chamfer_side: inner",
                                          "chamfer_angle_deg: 25", "chamfer_angle_deg: 5 ", NULL};
    write_lift_variant("inner-12", inner12, bad, sizeof bad);
    sb_design d;
    assert_int_equal(sb_design_load(bad, &d, err, sizeof err), SB_ERR_INPUT);
    located_at(bad, "chamfer_angle_deg: ", where, sizeof where);
    if (strncmp(err, where, strlen(where)) || !strstr(err, "longer than the ring"))
        fail_msg("got '%s', want '%s...longer than the ring'", err, where);
    assert_non_null(strstr(err, "geometry.ring.chamfer_angle_deg: 5 deg makes the inner chamfer"));
    unlink(bad);
    unlink(path);
    rmdir(tmpdir);
    tmpdir[0] = '\0';
}

/* the project's generator (core/util.h: splitmix64) */
static double uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * sb_rng_uniform(s);
}

/* Random points of the lift-hole petal's geometry, set through design keys as an objective
 * does: sb_objective_margins calls a point feasible exactly when sb_design_validate and
 * sb_petal_build accept it (the file's min_wall_mm is 0: no requirement of its own). */
static void objective_margins_agree_with_validate_and_build_on_random_points(void **state)
{
    (void)state;
    char text[2048], err[4096] = "";
    snprintf(text, sizeof text,
             "base_design: ../designs/lift-hole.yaml\n"
             "variables: {geometry.scoop.position_mm: {lower: 0, upper: 40}}\n"
             "objective: {contact_time_s: {weight: 1, scale: 1.0e-3}}\n"
             "penalties: {infeasible: 100, kernel_failure: 100}\n"
             "constraints: {min_wall_mm: 0}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n");
    sb_objective *o = NULL;
    assert_int_equal(load(text, &o, err, sizeof err), SB_OK);
    static const struct {
        const char *key;
        double lo, hi;
    } keys[] = {
        {"geometry.projectile_radius_mm", 2, 8},    {"geometry.bore_radius_mm", 6, 15},
        {"geometry.petal_length_mm", 15, 60},       {"geometry.scoop.position_mm", 0, 30},
        {"geometry.scoop.radius_mm", 3, 15},        {"geometry.scoop.angle_deg", 10, 80},
        {"geometry.ring.chamfer_angle_deg", 5, 85}, {"geometry.ring.chamfer_height_mm", 0, 5},
        {"geometry.cavity.start_mm", 0, 45},        {"geometry.cavity.length_mm", 1, 30},
        {"geometry.cavity.amplitude_mm", 0, 10},
    };
    uint64_t seed = 12345;
    int feasible_points = 0;
    enum { NPOINTS = 5000 };
    for (int k = 0; k < NPOINTS; k++) {
        sb_design d = *sb_objective_base(o);
        for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
            assert_int_equal(sb_design_set_number(&d, keys[i].key,
                                                  uniform(&seed, keys[i].lo, keys[i].hi), err,
                                                  sizeof err),
                             SB_OK);
        d.geom.chamfer_side = sb_rng_next(&seed) & 1 ? SB_CHAMFER_INNER : SB_CHAMFER_OUTER;
        double g[32], m;
        int feasible = sb_objective_margins(o, &d, g, &m);
        int valid = sb_design_validate(&d, err, sizeof err) == SB_OK;
        sb_petal p;
        char berr[512];
        int built = sb_petal_build(&d, &p, berr, sizeof berr) == SB_OK;
        if (feasible != valid || feasible != built)
            fail_msg("point %d: objective %d, validate %d (%s), build %d (%s)", k, feasible, valid,
                     err, built, berr);
        feasible_points += feasible;
    }
    assert_true(feasible_points > NPOINTS / 50 && feasible_points < NPOINTS - NPOINTS / 50);
    sb_objective_free(o);
}

/* The stop flag and the run options reach any runner through its own argument (issue #22): a
 * plugged runner sees the objective's stop flag and metrics-only runs, as the kernel would. */
static void test_runner_gets_the_stop_flag_and_run_options(void **st)
{
    (void)st;
    sb_objective *o = scoop_objective("../designs/lift.yaml");
    static atomic_int flag;
    atomic_store(&flag, 0);
    sb_objective_set_stop(o, &flag);
    double x[1] = {12.0}, metrics[64], margins[32];
    int reached[64];
    sb_eval ev = {.x = x, .metrics = metrics, .reached = reached, .margins = margins};
    stub_stop = NULL;
    stub_metrics_only = -1;
    int calls = stub_calls;
    assert_int_equal(sb_objective_evaluate(&ev, (void *)o), SB_OK);
    assert_true(stub_calls > calls);
    assert_ptr_equal(stub_stop, &flag);
    assert_int_equal(stub_metrics_only, 1);
    sb_objective_set_stop(o, NULL);
    assert_int_equal(sb_objective_evaluate(&ev, (void *)o), SB_OK);
    assert_null(stub_stop);
    sb_objective_free(o);
}

/* Without a method section (docs/optimizer.md: optional) the documented defaults hold, the
 * same as an empty one: strategy sample-polish, 20 sample points per variable (at least 20),
 * 4 polishes by LN_NELDERMEAD, 80 evaluations each from a first step of 10 % of each range,
 * xtol_rel 1e-6, seed 1, sensitivity step 0.01, and (the objective has constraints, which
 * Nelder-Mead cannot take) a LN_COBYLA refining session of 40 evaluations. */
static void method_section_is_optional_with_the_documented_defaults(void **state)
{
    (void)state;
    char text[4096], err[4096] = "";
    const char *forms[] = {NULL, "method: {}"};
    for (int f = 0; f < 2; f++) {
        edited(text, sizeof text, 11, forms[f]);
        sb_objective *o = NULL;
        int st = load(text, &o, err, sizeof err);
        if (st) fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SB_OK);
        const sb_method *m = sb_objective_method(o);
        assert_int_equal(m->strategy, SB_STRATEGY_SAMPLE_POLISH);
        assert_string_equal(m->algorithm, "LN_NELDERMEAD");
        assert_int_equal(m->sample_points, 40); /* 2 variables x 20 */
        assert_int_equal(m->polish, 4);
        assert_int_equal(m->maxeval, 80);
        assert_true(m->xtol_rel == 1e-6 && m->initial_step == 0.1);
        assert_true(m->seed == 1 && m->sensitivity_step == 0.01);
        assert_string_equal(m->refine_algorithm, "LN_COBYLA");
        assert_int_equal(m->refine_maxeval, 40);
        assert_int_equal(m->pareto_points, 5);
        sb_objective_free(o);
    }
    /* present but not a section: located at its value */
    edited(text, sizeof text, 11, "method: 3");
    sb_objective *o = NULL;
    assert_int_equal(load(text, &o, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "bad.yaml:11:9: error: method: expected a section"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_runner_gets_the_stop_flag_and_run_options, setup),
        cmocka_unit_test_setup(base_file_is_valid, setup),
        cmocka_unit_test_setup(method_section_is_optional_with_the_documented_defaults, setup),
        cmocka_unit_test_setup(each_bad_file_gives_its_located_message, setup),
        cmocka_unit_test_setup(yaml_syntax_error_is_located, setup),
        cmocka_unit_test_setup(fixed_evaluate_and_response_constraints, setup),
        cmocka_unit_test_setup(response_constraint_on_the_strength_margin, setup),
        cmocka_unit_test_setup(shipped_objective_files_load, setup),
        cmocka_unit_test_setup(bad_campaign_files_give_located_messages, setup),
        cmocka_unit_test_setup(geometric_margins_follow_the_design_fields, setup),
        cmocka_unit_test_setup(keytable_reads_each_type_and_locates_each_mistake, setup),
        cmocka_unit_test_setup(lift_scoop_positions_get_one_answer_everywhere, setup),
        cmocka_unit_test_setup(inner_chamfer_longer_than_the_ring_gets_one_answer_everywhere,
                               setup),
        cmocka_unit_test_setup(objective_margins_agree_with_validate_and_build_on_random_points,
                               setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
