/* test_objective.c: the objective-file parser (objective.h): the shipped objective files load,
 * and every kind of mistake gives its one-line "FILE:LINE:COL: error: FIELD: ..." message with
 * the right position and wording; and the geometric margins are the relations of the
 * sb_design fields they name. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/campaign.h"
#include "sabot/objective.h"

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
     "unknown key 'contact_tme_s': did you mean 'contact_time_s'?"},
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
    static const char *const files[] = {"min-contact",           "min-separation", "balanced",
                                        "conventional-balanced", "lift-balanced",  NULL};
    for (size_t i = 0; files[i]; i++) {
        char path[1200], err[4096] = "";
        snprintf(path, sizeof path, "%s/%s.yaml", objdir, files[i]);
        sb_objective *o = NULL;
        int st = sb_objective_load(path, &o, err, sizeof err);
        if (st) fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SB_OK);
        assert_string_equal(sb_objective_name(o), files[i]);
        assert_true(sb_objective_method(o)->maxeval > 0);
        sb_objective_free(o);
    }
    char path[1200], err[4096] = "";
    snprintf(path, sizeof path, "%s/default-campaign.yaml", objdir);
    sb_campaign *c = NULL;
    int st = sb_campaign_load(path, &c, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SB_OK);
    assert_int_equal(sb_campaign_nstudies(c), 5);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(base_file_is_valid, setup),
        cmocka_unit_test_setup(each_bad_file_gives_its_located_message, setup),
        cmocka_unit_test_setup(yaml_syntax_error_is_located, setup),
        cmocka_unit_test_setup(shipped_objective_files_load, setup),
        cmocka_unit_test_setup(bad_campaign_files_give_located_messages, setup),
        cmocka_unit_test_setup(geometric_margins_follow_the_design_fields, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
