/* objective_metrics.c: the metrics an objective records beyond the kernel's (see objective.h):
 * the outputs of a discard (robust.h sb_discard_metric_names: dart_impulse_Ns, ...,
 * petalK.METRIC) and their statistics over the robust section's draws (OUTPUT.mean, .sd,
 * .p95, .mean_plus_k_sigma), each recorded only when the file names it in objective,
 * response_constraints or pareto.metrics. Reads those names from the file before the recorded
 * list is made (a located error for a name that is no metric), with the section discard:
 * {perturb: FILE} (the nominal discard's perturbation file), and evaluates them for one case:
 * one nominal discard of the case's design (`sabot discard DESIGN [--perturb FILE]`, run in
 * the calling thread) and one sample of the robust section's draws at it.
 * Depends on objective_impl.h, robust.h (the discard, its outputs, the sample), kernel.h (the
 * run's metric names), yamlutil.h, fsutil.h (the perturbation file's text). */
#include "opt/objective_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "core/yamlutil.h"
#include "sabot/kernel.h"
#include "sabot/robust.h"

#define STAT_WORDS "mean, sd, p95, mean_plus_k_sigma"
#define ALLOWED_METRICS                                                                            \
    "a metric of the run (contact_time_s, separation_distance_m, ...: docs/model.md section 9), "  \
    "an output of the discard (dart_impulse_Ns, dart_peak_force_N, sabot_contact_time_s, ..., "    \
    "petalK.METRIC: docs/robust.md) or, with a robust section, OUTPUT.STAT of one "                \
    "(STAT: " STAT_WORDS ")"

static int in_list(const char *const *list, const char *name)
{
    for (size_t i = 0; list && list[i]; i++)
        if (!strcmp(list[i], name)) return 1;
    return 0;
}

/* The statistic name ends with (".p95", ...): its kind and the output before it; 0 when none. */
static int split_stat(const char *name, char *output, size_t len, rstat_kind *stat)
{
    const char *dot = strrchr(name, '.');
    if (!dot) return 0;
    for (size_t s = 0; sbi_obj_stat_words[s]; s++)
        if (!strcmp(dot + 1, sbi_obj_stat_words[s])) {
            snprintf(output, len, "%.*s", (int)(dot - name), name);
            *stat = (rstat_kind)s;
            return 1;
        }
    return 0;
}

int sbi_obj_metric_reachable(const char *name)
{
    char output[KEY_MAX];
    rstat_kind stat;
    if (split_stat(name, output, sizeof output, &stat)) return 0; /* computed, or a failure */
    if (sb_metric_reachable(name)) return 1;
    if (sb_starts_with(name, "sabot_separation_distance_m")) return 1; /* a petal may not */
    const char *dot = strchr(name, '.');
    return sb_starts_with(name, "petal") && dot && sb_metric_reachable(dot + 1);
}

/* The outputs of the nominal discard of the objective's base design (NULL-terminated, freed by
 * the caller with sb_discard_metric_names_free); NULL with why when it makes no discard. */
static char **discard_names(const sb_objective *o, char *why, size_t whylen)
{
    sb_discard *c = malloc(sizeof *c);
    if (!c) return NULL;
    int st = sb_discard_build(&o->discard, &o->base, c, why, whylen);
    int n = c->npetals;
    free(c);
    return st ? NULL : sb_discard_metric_names(n);
}

static const char *const discard_keys[] = {"perturb", NULL};

/* discard: {perturb: FILE}: the perturbation file of the nominal discard (relative to the
 * objective's folder; `sabot discard --perturb`), read and checked on the base design. */
static int parse_discard(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_discard_setup_defaults(&o->discard);
    sb_ynode sec = sb_ymap_get(root, "discard");
    if (!sb_ynode_present(sec)) return SB_OK;
    if (!sb_ynode_is_map(sec))
        return sb_yerr(sec, "discard", err, errlen,
                       "expected a map {perturb: FILE} (a perturbation file of sabot discard)");
    char rel[SB_PATH_MAX], path[2 * SB_PATH_MAX], e2[1024];
    int st = sb_ymap_check_keys(sec, discard_keys, "discard", err, errlen);
    if (!st) st = sb_yget_string(sec, "perturb", "discard", rel, sizeof rel, err, errlen);
    if (st) return st;
    snprintf(path, sizeof path, rel[0] == '/' ? "%s%s" : "%s/%s", rel[0] == '/' ? "" : o->dir, rel);
    sb_ynode at = sb_ymap_get(sec, "perturb");
    if (sb_discard_setup_load(path, &o->discard, e2, sizeof e2))
        return sb_yerr(at, "discard.perturb", err, errlen, "%s", e2);
    o->discard_text = sb_read_text(path, e2, sizeof e2);
    if (!o->discard_text) return sb_yerr(at, "discard.perturb", err, errlen, "%s", e2);
    sb_discard *c = malloc(sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    st = sb_discard_build(&o->discard, &o->base, c, e2, sizeof e2);
    free(c);
    if (st) return sb_yerr(at, "discard.perturb", err, errlen, "the base design's discard: %s", e2);
    return SB_OK;
}

const char *sb_objective_discard_text(const sb_objective *o)
{
    return o->discard_text;
}

/* The candidates of a did-you-mean: the run's metrics, the discard outputs and their
 * statistics (the strings are the caller's to free, with the array). */
static char **candidates(char **outputs)
{
    const char *const *run = sb_metric_names();
    size_t nr = 0, nd = 0, ns = 0;
    while (run[nr])
        nr++;
    while (outputs && outputs[nd])
        nd++;
    while (sbi_obj_stat_words[ns])
        ns++;
    size_t n = nr + nd * (1 + ns), k = 0;
    char **c = calloc(n + 1, sizeof *c);
    for (size_t i = 0; c && i < nr; i++)
        c[k++] = strdup(run[i]);
    for (size_t i = 0; c && i < nd; i++) {
        c[k++] = strdup(outputs[i]);
        for (size_t s = 0; s < ns; s++) {
            size_t len = strlen(outputs[i]) + strlen(sbi_obj_stat_words[s]) + 2;
            c[k] = malloc(len);
            if (c[k]) snprintf(c[k], len, "%s.%s", outputs[i], sbi_obj_stat_words[s]);
            k++;
        }
    }
    return c;
}

static void free_list(char **l)
{
    for (size_t i = 0; l && l[i]; i++)
        free(l[i]);
    free(l);
}

/* "unknown metric 'X': did you mean 'Y'? (allowed: ...)" at node n. */
static int unknown_metric(sb_ynode n, const char *field, const char *name, char **outputs,
                          char *err, size_t errlen)
{
    char **c = candidates(outputs);
    const char *near = c ? sb_suggest(name, (const char *const *)c) : NULL;
    int st = near ? sb_yerr(n, field, err, errlen,
                            "unknown metric '%s': did you mean '%s'? (allowed: %s)", name, near,
                            ALLOWED_METRICS)
                  : sb_yerr(n, field, err, errlen, "unknown metric '%s' (allowed: %s)", name,
                            ALLOWED_METRICS);
    free_list(c);
    return st;
}

int sbi_obj_unknown_metric(const sb_objective *o, sb_ynode n, const char *field, const char *name,
                           char *err, size_t errlen)
{
    char why[512];
    char **outputs = discard_names(o, why, sizeof why);
    int st = unknown_metric(n, field, name, outputs, err, errlen);
    sb_discard_metric_names_free(outputs);
    return st;
}

/* Registers name (met at node n of field) when it is a discard output or a statistic of one.
 * strict: a name that is neither is a located error (else left to the section's own check). */
static int register_metric(sb_objective *o, sb_ynode root, sb_ynode n, const char *field,
                           const char *name, int strict, char ***outputs, char *err, size_t errlen)
{
    for (size_t i = 0; i < o->nextra; i++)
        if (!strcmp(o->extra[i].name, name)) return SB_OK;
    if (in_list(sb_metric_names(), name)) return SB_OK;
    char why[512] = "";
    if (!*outputs) *outputs = discard_names(o, why, sizeof why);
    extra_def e;
    memset(&e, 0, sizeof e);
    e.kind = EXTRA_DISCARD;
    snprintf(e.output, sizeof e.output, "%s", name);
    if (split_stat(name, e.output, sizeof e.output, &e.stat)) e.kind = EXTRA_ROBUST;
    if (!*outputs && why[0] && strict)
        return sb_yerr(n, field, err, errlen,
                       "'%s' needs the nominal discard of the base design, which it cannot make: "
                       "%s",
                       name, why);
    if (!in_list((const char *const *)*outputs, e.output))
        return strict ? unknown_metric(n, field, name, *outputs, err, errlen) : SB_OK;
    if (e.kind == EXTRA_ROBUST && !sb_ynode_present(sb_ymap_get(root, "robust")))
        return sb_yerr(n, field, err, errlen,
                       "'%s' is a statistic over the draws of a robust section, and the file has "
                       "none (allowed: add robust: {uncertainty: FILE, scale: ...}, or the "
                       "nominal discard's %s)",
                       name, e.output);
    if (o->nextra >= OBJ_MAX_EXTRA || strlen(name) >= sizeof e.name)
        return sb_yerr(n, field, err, errlen,
                       "%s (allowed: at most %d discard outputs and statistics of %zu characters)",
                       o->nextra >= OBJ_MAX_EXTRA ? "too many" : "name too long", OBJ_MAX_EXTRA,
                       sizeof e.name - 1);
    snprintf(e.name, sizeof e.name, "%s", name);
    e.line = sb_ynode_line(n);
    e.col = sb_ynode_col(n);
    snprintf(e.field, sizeof e.field, "%s", field);
    o->extra[o->nextra++] = e;
    return SB_OK;
}

/* The keys of map section sec (objective, response_constraints), strict. */
static int scan_map(sb_objective *o, sb_ynode root, const char *sec, char ***outputs, char *err,
                    size_t errlen)
{
    sb_ynode m = sb_ymap_get(root, sec);
    if (!sb_ynode_is_map(m)) return SB_OK; /* the section's parser says what is wrong */
    for (size_t i = 0; i < sb_ymap_len(m); i++) {
        sb_ynode kn;
        const char *name = sb_ymap_key_at(m, i, &kn, NULL);
        if (!name) continue;
        char field[160];
        snprintf(field, sizeof field, "%s.%s", sec, name);
        int st = register_metric(o, root, kn, field, name, 1, outputs, err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

/* pareto.metrics: [NAME or NAME@CASE, ...]: the names that are discard outputs or statistics
 * (the pareto section's parser checks the rest). */
static int scan_pareto(sb_objective *o, sb_ynode root, char ***outputs, char *err, size_t errlen)
{
    sb_ynode p = sb_ymap_get(root, "pareto");
    sb_ynode seq = sb_ynode_is_map(p) ? sb_ymap_get(p, "metrics") : p;
    if (!sb_ynode_is_map(p) || !sb_ynode_is_seq(seq)) return SB_OK;
    for (size_t i = 0; i < sb_yseq_len(seq); i++) {
        sb_ynode item = sb_yseq_at(seq, i);
        const char *w = sb_ynode_scalar(item);
        if (!w) continue;
        char name[KEY_MAX + CASE_NAME_MAX], field[64];
        snprintf(name, sizeof name, "%.*s", (int)strcspn(w, "@"), w);
        snprintf(field, sizeof field, "pareto.metrics[%zu]", i);
        int st = register_metric(o, root, item, field, name, 0, outputs, err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

int sbi_obj_scan_metrics(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    char **outputs = NULL;
    int st = parse_discard(o, root, err, errlen);
    if (!st) st = scan_map(o, root, "objective", &outputs, err, errlen);
    if (!st) st = scan_map(o, root, "response_constraints", &outputs, err, errlen);
    if (!st) st = scan_pareto(o, root, &outputs, err, errlen);
    sb_discard_metric_names_free(outputs);
    if (st || o->nextra == 0) return st;
    /* the metrics of one case: the kernel's, then these */
    o->names_own = calloc(o->nkernel + o->nextra + 1, sizeof *o->names_own);
    if (!o->names_own) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < o->nkernel; i++)
        o->names_own[i] = o->base_names[i];
    for (size_t i = 0; i < o->nextra; i++)
        o->names_own[o->nkernel + i] = o->extra[i].name;
    o->base_names = o->names_own;
    o->nbase = o->nkernel + o->nextra;
    return SB_OK;
}

int sbi_obj_check_robust_metrics(const sb_objective *o, char *err, size_t errlen)
{
    for (size_t i = 0; i < o->nextra; i++) {
        const extra_def *e = &o->extra[i];
        if (e->kind == EXTRA_ROBUST && !sbi_obj_robust_has_output(o, e->output))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s:%d:%d: error: %s: '%s' is not an output of the robust section's "
                           "discard (allowed: dart_impulse_Ns, ..., petalK.METRIC for its "
                           "petals, then .STAT: docs/robust.md)",
                           o->path, e->line, e->col, e->field, e->output);
    }
    return SB_OK;
}

/* The discard outputs of case design dc: its nominal discard, run here (no thread of its own),
 * polling the objective's stop flag. */
static int discard_outputs(const sb_objective *o, const sb_design *dc, double *values, int *reached,
                           char *why, size_t whylen)
{
    sb_discard *c = malloc(sizeof *c);
    if (!c) return sb_fail(why, whylen, SB_ERR_NOMEM, "out of memory");
    char e2[SB_REASON_MAX - 32];
    sb_discard_result res;
    memset(&res, 0, sizeof res);
    int st = sb_discard_build(&o->discard, dc, c, e2, sizeof e2);
    if (st == SB_OK) {
        c->stop = o->stop;
        st = sb_discard_run(c, 0, &res, e2, sizeof e2);
    }
    for (size_t i = 0; st == SB_OK && i < o->nextra; i++) {
        const extra_def *e = &o->extra[i];
        if (e->kind != EXTRA_DISCARD) continue;
        double v = NAN;
        if (sb_discard_metric(&res, e->output, &v) != SB_OK) v = NAN;
        values[i] = v;
        reached[i] = isfinite(v);
    }
    sb_discard_result_free(&res);
    free(c);
    if (st == SB_ERR_INTERRUPTED) return sb_fail(why, whylen, st, "discard: interrupted");
    if (st) return sb_fail(why, whylen, SB_ERR_SOLVER, "discard: %s", e2);
    return SB_OK;
}

/* The robust statistics of case design dc over the robust section's draws (one sample). */
static int robust_stats(const sb_objective *o, const sb_design *dc, double *values, int *reached,
                        sb_uq_table *keep, char *why, size_t whylen)
{
    sb_uq_table t;
    int st = sbi_obj_robust_sample(o, dc, &t, why, whylen);
    for (size_t i = 0; st == SB_OK && i < o->nextra; i++) {
        const extra_def *e = &o->extra[i];
        if (e->kind != EXTRA_ROBUST) continue;
        st = sbi_obj_robust_stat(o, &t, e->output, e->stat, &values[i], why, whylen);
        reached[i] = st == SB_OK;
    }
    if (keep && st == SB_OK)
        *keep = t;
    else
        sb_uq_table_free(&t);
    return st;
}

int sbi_obj_case_extras(const sb_objective *o, const sb_design *dc, double *metrics, int *reached,
                        sb_uq_table *keep, char *why, size_t whylen)
{
    int discard = 0, robust = 0;
    for (size_t i = 0; i < o->nextra; i++) {
        discard |= o->extra[i].kind == EXTRA_DISCARD;
        robust |= o->extra[i].kind == EXTRA_ROBUST;
    }
    double *v = metrics + o->nkernel;
    int *r = reached + o->nkernel;
    int st = discard ? discard_outputs(o, dc, v, r, why, whylen) : SB_OK;
    if (!st && robust) st = robust_stats(o, dc, v, r, keep, why, whylen);
    return st;
}
