/* objective_sections.c: two sections of an objective file (see objective.h) beside the ones
 * objective_file.c reads:
 *   evaluate              the cases each point is evaluated in (run modes, flight conditions:
 *                         design keys of the run's conditions set on top of the design) and
 *                         how their objectives combine (mean or worst); then the recorded
 *                         metric names (METRIC@CASE with more than one case);
 *   response_constraints  bounds on metrics of the run (METRIC: {max, min, scale,
 *                         if_not_reached}), one margin per bound and case.
 * Also the application of a case's settings to a design (sbi_obj_apply_case).
 * Depends on objective_impl.h, keytable.h, yamlutil.h, design.h. */
#include "opt/objective_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "core/keytable.h"
#include "core/yamlutil.h"
#include "sabot/kernel.h"

static const char *const combine_words[] = {"mean", "worst", NULL};
static const char *const evaluate_keys[] = {"modes", "cases", "combine", NULL};
/* A case sets the conditions of the run, never the design: keys of these sections only. */
static const char *const condition_sections[] = {"flight.",  "model.", "contact.",
                                                 "initial.", "run.",   NULL};
#define CONDITIONS_ALLOWED "keys of flight, model, contact, initial and run"

static int is_condition_key(const char *key)
{
    for (size_t i = 0; condition_sections[i]; i++)
        if (sb_starts_with(key, condition_sections[i])) return 1;
    return 0;
}

int sbi_obj_apply_case(const sb_objective *o, size_t c, sb_design *d, char *err, size_t errlen)
{
    const case_def *cs = &o->cases[c];
    for (size_t i = 0; i < cs->nset; i++) {
        int st = sb_design_set_text(d, cs->keys[i], cs->texts[i], err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

/* Adds KEY = the scalar vn to case cs (checked on a copy of the base design). */
static int set_case_key(const sb_objective *o, case_def *cs, sb_ynode kn, sb_ynode vn,
                        const char *key, const char *ctx, char *err, size_t errlen)
{
    if (!is_condition_key(key))
        return sb_yerr(kn, ctx, err, errlen,
                       "%s is not a condition of the run (allowed: %s; the design itself is "
                       "set by variables and fixed)",
                       key, CONDITIONS_ALLOWED);
    const char *text = sb_ynode_scalar(vn);
    if (!text || !*text)
        return sb_yerr(vn, ctx, err, errlen, "%s: expected a value, found %s", key,
                       sb_ynode_kind(vn));
    if (cs->nset >= OBJ_MAX_CASE_KEYS || strlen(text) >= TEXT_MAX)
        return sb_yerr(vn, ctx, err, errlen, "%s (allowed: at most %d keys of %d characters)",
                       cs->nset >= OBJ_MAX_CASE_KEYS ? "too many settings" : "value too long",
                       OBJ_MAX_CASE_KEYS, TEXT_MAX - 1);
    sb_design probe = o->base;
    char e2[512];
    if (sb_design_set_text(&probe, key, text, e2, sizeof e2))
        return sb_yerr(vn, ctx, err, errlen, "%s", e2);
    snprintf(cs->keys[cs->nset], KEY_MAX, "%s", key);
    snprintf(cs->texts[cs->nset], TEXT_MAX, "%s", text);
    cs->nset++;
    return SB_OK;
}

/* The base design with the settings of case c must be a valid design. */
static int check_case(const sb_objective *o, size_t c, sb_ynode at, const char *ctx, char *err,
                      size_t errlen)
{
    sb_design d = o->base;
    char e2[1024];
    if (sbi_obj_apply_case(o, c, &d, e2, sizeof e2) || sb_design_validate(&d, e2, sizeof e2))
        return sb_yerr(at, ctx, err, errlen, "the base design in case %s is invalid: %s",
                       o->cases[c].name, e2);
    return SB_OK;
}

static int case_name(sb_objective *o, size_t c, const char *name, sb_ynode at, const char *ctx,
                     char *err, size_t errlen)
{
    if (!sb_safe_name(name) || strlen(name) >= CASE_NAME_MAX || strchr(name, '@'))
        return sb_yerr(at, ctx, err, errlen, "case name '%s' (allowed: %s, under %d characters)",
                       name, SB_SAFE_NAME_ALLOWED, CASE_NAME_MAX);
    for (size_t j = 0; j < c; j++)
        if (!strcmp(o->cases[j].name, name))
            return sb_yerr(at, ctx, err, errlen, "case '%s' is listed twice (allowed: unique)",
                           name);
    snprintf(o->cases[c].name, CASE_NAME_MAX, "%s", name);
    return SB_OK;
}

/* evaluate.modes: [cg, contact]: one case per run.mode, named after it. */
static int parse_modes(sb_objective *o, sb_ynode seq, char *err, size_t errlen)
{
    for (size_t c = 0; c < sb_yseq_len(seq); c++) {
        sb_ynode m = sb_yseq_at(seq, c);
        const char *w = sb_ynode_scalar(m);
        int st = case_name(o, c, w ? w : "", m, "evaluate.modes", err, errlen);
        if (!st)
            st = set_case_key(o, &o->cases[c], m, m, "run.mode", "evaluate.modes", err, errlen);
        if (!st) st = check_case(o, c, m, "evaluate.modes", err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

/* evaluate.cases: [{name: N, KEY: VALUE, ...}, ...] */
static int parse_cases(sb_objective *o, sb_ynode seq, char *err, size_t errlen)
{
    for (size_t c = 0; c < sb_yseq_len(seq); c++) {
        sb_ynode item = sb_yseq_at(seq, c);
        char ctx[64];
        snprintf(ctx, sizeof ctx, "evaluate.cases[%zu]", c);
        if (!sb_ynode_is_map(item))
            return sb_yerr(item, ctx, err, errlen,
                           "expected {name: ..., KEY: VALUE, ...} (allowed: %s)",
                           CONDITIONS_ALLOWED);
        sb_ynode nn = sb_ymap_get(item, "name");
        const char *name = sb_ynode_scalar(nn);
        if (!name)
            return sb_yerr(item, ctx, err, errlen, "name: missing required field (a case name)");
        int st = case_name(o, c, name, nn, ctx, err, errlen);
        for (size_t i = 0; i < sb_ymap_len(item) && !st; i++) {
            sb_ynode kn, vn;
            const char *key = sb_ymap_key_at(item, i, &kn, &vn);
            if (strcmp(key, "name"))
                st = set_case_key(o, &o->cases[c], kn, vn, key, ctx, err, errlen);
        }
        if (!st) st = check_case(o, c, item, ctx, err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

/* The recorded metric names: the kernel's with one case, else METRIC@CASE case by case. */
static int make_names(sb_objective *o, char *err, size_t errlen)
{
    size_t n = o->nbase * o->ncases, each = KEY_MAX + CASE_NAME_MAX;
    o->mnames = calloc(n + 1, sizeof *o->mnames);
    o->mnames_buf = calloc(n ? n : 1, each);
    if (!o->mnames || !o->mnames_buf) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < o->ncases; c++)
        for (size_t m = 0; m < o->nbase; m++) {
            char *b = o->mnames_buf + (c * o->nbase + m) * each;
            if (o->ncases == 1)
                snprintf(b, each, "%s", o->base_names[m]);
            else
                snprintf(b, each, "%s@%s", o->base_names[m], o->cases[c].name);
            o->mnames[c * o->nbase + m] = b;
        }
    o->nmetrics = n;
    return SB_OK;
}

int sbi_obj_parse_evaluate(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode ev = sb_ymap_get(root, "evaluate");
    o->ncases = 1;
    o->combine = COMBINE_MEAN;
    memset(&o->cases[0], 0, sizeof o->cases[0]);
    snprintf(o->cases[0].name, CASE_NAME_MAX, "design");
    if (sb_ynode_present(ev)) {
        if (!sb_ynode_is_map(ev))
            return sb_yerr(ev, "evaluate", err, errlen,
                           "expected {modes: [...]} or {cases: [...]}, with combine: mean | worst");
        int st = sb_ymap_check_keys(ev, evaluate_keys, "evaluate", err, errlen);
        int combine = COMBINE_MEAN;
        if (!st)
            st = sb_yget_enum_opt(ev, "combine", "evaluate", combine_words, &combine, err, errlen);
        if (st) return st;
        o->combine = (combine_kind)combine;
        sb_ynode modes = sb_ymap_get(ev, "modes"), cases = sb_ymap_get(ev, "cases");
        if (sb_ynode_present(modes) == sb_ynode_present(cases))
            return sb_yerr(ev, "evaluate", err, errlen,
                           "give modes or cases, not %s (allowed: modes: [cg, heel, contact], or "
                           "cases: [{name: ..., KEY: VALUE}])",
                           sb_ynode_present(modes) ? "both" : "neither");
        sb_ynode seq = sb_ynode_present(modes) ? modes : cases;
        const char *field = sb_ynode_present(modes) ? "evaluate.modes" : "evaluate.cases";
        size_t n = sb_ynode_is_seq(seq) ? sb_yseq_len(seq) : 0;
        if (n == 0 || n > OBJ_MAX_CASES)
            return sb_yerr(seq, field, err, errlen, "expected a list of 1 .. %d cases",
                           OBJ_MAX_CASES);
        memset(o->cases, 0, sizeof o->cases);
        o->ncases = n;
        st = sb_ynode_present(modes) ? parse_modes(o, seq, err, errlen)
                                     : parse_cases(o, seq, err, errlen);
        if (st) return st;
    }
    int st = sbi_obj_scan_metrics(o, root, err, errlen);
    return st ? st : make_names(o, err, errlen);
}

/* ---- response_constraints: METRIC: {max, min, scale, if_not_reached} ---- */

typedef struct resp_row {
    double min, max, scale, nr;
} resp_row;
static const sb_key resp_keys[] = {
    SB_KEY_REAL("min", resp_row, min, 1.0, -INFINITY, INFINITY, 0,
                "lower bound, in the metric's units: value - min >= 0"),
    SB_KEY_REAL("max", resp_row, max, 1.0, -INFINITY, INFINITY, 0,
                "upper bound, in the metric's units: max - value >= 0"),
    SB_KEY_REAL("scale", resp_row, scale, 1.0, -INFINITY, INFINITY, 0,
                "the margin is divided by it for NLopt (default: |bound|)"),
    SB_KEY_REAL("if_not_reached", resp_row, nr, 1.0, -INFINITY, INFINITY, 0,
                "value counted when the kernel reports the metric not reached"),
};
static const sb_keytable resp_table = {resp_keys, SB_NKEYS(resp_keys), NULL};
enum { RESP_MIN, RESP_MAX, RESP_SCALE, RESP_NR };

/* The margins of one bound of metric m, one per case. */
static int add_response(sb_objective *o, int m, int upper, double bound, double scale, int has_nr,
                        double nr)
{
    for (size_t c = 0; c < o->ncases; c++) {
        char name[KEY_MAX + CASE_NAME_MAX + 8];
        snprintf(name, sizeof name, "%s_%s%s%s", o->base_names[m], upper ? "max" : "min",
                 o->ncases > 1 ? "@" : "", o->ncases > 1 ? o->cases[c].name : "");
        if (sbi_obj_add_con(o, CON_RESPONSE, name, bound, scale)) return SB_ERR_INPUT;
        con_def *cd = &o->cons[o->ncons - 1];
        cd->metric = m;
        cd->cas = (int)c;
        cd->upper = upper;
        cd->has_nr = has_nr;
        cd->nr = nr;
    }
    return SB_OK;
}

/* One metric's row: its bounds, scale and not-reached value, checked, into margins. */
static int parse_response(sb_objective *o, sb_ynode kn, sb_ynode vn, const char *metric, char *err,
                          size_t errlen)
{
    char ctx[160];
    snprintf(ctx, sizeof ctx, "response_constraints.%s", metric);
    if (!sb_ynode_is_map(vn))
        return sb_yerr(vn, ctx, err, errlen, "expected a map {max: ..., min: ..., scale: ...}");
    resp_row row = {0, 0, 0, 0};
    unsigned char present[SB_NKEYS(resp_keys)];
    int st = sb_keytable_apply(vn, &resp_table, ctx, &row, present, err, errlen);
    if (st) return st;
    if (!present[RESP_MIN] && !present[RESP_MAX])
        return sb_yerr(vn, ctx, err, errlen, "no bound (allowed: max, min or both)");
    if (present[RESP_MIN] && present[RESP_MAX] && !(row.max > row.min))
        return sb_yerr(sb_ymap_get(vn, "max"), ctx, err, errlen,
                       "max %g is not above min %g (allowed: min < max)", row.max, row.min);
    if (present[RESP_SCALE] && !(row.scale > 0))
        return sb_yerr(sb_ymap_get(vn, "scale"), ctx, err, errlen,
                       "scale %g (allowed: > 0, in the metric's units)", row.scale);
    if (!present[RESP_NR] && sbi_obj_metric_reachable(metric))
        return sb_yerr(kn, ctx, err, errlen,
                       "missing if_not_reached: the value this metric counts as when separation "
                       "is not reached within the run (allowed: a number in the metric's units)");
    int m = sbi_obj_base_index(o, metric);
    for (int upper = 0; upper <= 1; upper++) {
        if (!present[upper ? RESP_MAX : RESP_MIN]) continue;
        double bound = upper ? row.max : row.min;
        double scale = present[RESP_SCALE] ? row.scale : fabs(bound);
        if (!(scale > 0))
            return sb_yerr(vn, ctx, err, errlen,
                           "a bound of 0 needs a scale (allowed: scale > 0, the size of a margin "
                           "that matters, in the metric's units)");
        if (add_response(o, m, upper, bound, scale, present[RESP_NR], row.nr))
            return sb_yerr(kn, ctx, err, errlen, "too many constraints (allowed: %d in all)",
                           OBJ_MAX_CONS);
    }
    return SB_OK;
}

int sbi_obj_parse_responses(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode rc = sb_ymap_get(root, "response_constraints");
    if (!sb_ynode_present(rc)) return SB_OK;
    if (!sb_ynode_is_map(rc))
        return sb_yerr(rc, "response_constraints", err, errlen,
                       "expected a map METRIC: {max: ..., min: ...}");
    int st = sb_ymap_check_keys(rc, o->base_names, "response_constraints", err, errlen);
    for (size_t i = 0; i < sb_ymap_len(rc) && !st; i++) {
        sb_ynode kn, vn;
        const char *metric = sb_ymap_key_at(rc, i, &kn, &vn);
        st = parse_response(o, kn, vn, metric, err, errlen);
    }
    return st;
}
