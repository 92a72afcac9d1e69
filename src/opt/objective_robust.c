/* objective_robust.c: the robust term of an objective (section `robust`, docs/robust.md): a
 * statistic (mean, mean + k sd, 95th percentile) of one discard output of the candidate design
 * over the points of an uncertainty file, added to the weighted sum as weight * value / scale.
 * The unit points are drawn once, when the objective is loaded (the file's sampling method and
 * seed), and every design point is evaluated at the same points: common random numbers, so the
 * term is a deterministic function of the design (the same point gives the same value to the
 * bit) and two designs are compared on the same scatter.
 * Depends on objective_impl.h, robust.h (sb_uq_spec_load, sb_unit_points, sb_uq_evaluate),
 * fsutil.h (the file's text, for the campaign's fingerprint), keytable.h. */
#include "opt/objective_impl.h"

#include <math.h>
#include <stdlib.h>

#include "core/fsutil.h"
#include "core/keytable.h"
#include "sabot/robust.h"

const char *const sbi_obj_stat_words[] = {"mean", "mean_plus_k_sigma", "p95", "sd", NULL};
static const char *const robust_keys[] = {"uncertainty", "samples", "metric", "statistic",
                                          "k",           "weight",  "scale",  NULL};

struct obj_robust {
    sb_uq_spec spec;
    double *u; /* samples x dims, drawn once */
    size_t samples;
    char metric[96];
    rstat_kind stat;
    double k, weight, scale;
    int npetals; /* of its discard of the base design */
    char *text;  /* the uncertainty file's text (the campaign's fingerprint covers it) */
};

void sbi_obj_robust_free(sb_objective *o)
{
    if (!o->robust) return;
    free(o->robust->u);
    free(o->robust->text);
    free(o->robust);
    o->robust = NULL;
}

/* The spec and the fixed points. */
static int load_points(sb_objective *o, sb_ynode sec, struct obj_robust *r, char *err,
                       size_t errlen)
{
    char rel[SB_PATH_MAX], path[SB_PATH_MAX + SB_PATH_MAX], e2[1024];
    int st = sb_yget_string(sec, "uncertainty", "robust", rel, sizeof rel, err, errlen);
    if (st) return st;
    snprintf(path, sizeof path, rel[0] == '/' ? "%s%s" : "%s/%s", rel[0] == '/' ? "" : o->dir, rel);
    if (sb_uq_spec_load(path, &r->spec, e2, sizeof e2))
        return sb_yerr(sb_ymap_get(sec, "uncertainty"), "robust.uncertainty", err, errlen, "%s",
                       e2);
    r->text = sb_read_text(path, e2, sizeof e2);
    if (!r->text)
        return sb_yerr(sb_ymap_get(sec, "uncertainty"), "robust.uncertainty", err, errlen, "%s",
                       e2);
    /* the points of the candidate's discard: its petal count is the file's set-up on the
     * base design */
    sb_discard *c = malloc(sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    st = sb_discard_build(&r->spec.setup, &o->base, c, e2, sizeof e2);
    size_t dims = st ? 0 : sb_uq_dims(&r->spec, c->npetals);
    r->npetals = st ? 0 : c->npetals;
    free(c);
    if (st) return sb_yerr(sec, "robust.uncertainty", err, errlen, "%s", e2);
    r->u = malloc(r->samples * (dims ? dims : 1) * sizeof *r->u);
    if (!r->u) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    if (sb_unit_points(r->spec.sampling, r->spec.seed, r->samples, dims, r->u, e2, sizeof e2))
        return sb_yerr(sec, "robust", err, errlen, "%s", e2);
    return SB_OK;
}

int sbi_obj_parse_robust(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode sec = sb_ymap_get(root, "robust");
    if (!sb_ynode_present(sec)) return SB_OK;
    int st = sb_keytable_expect_map(
        sec, "robust", "uncertainty, samples, metric, statistic, k, weight, scale", err, errlen);
    if (!st) st = sb_ymap_check_keys(sec, robust_keys, "robust", err, errlen);
    if (st) return st;
    struct obj_robust *r = calloc(1, sizeof *r);
    if (!r) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    o->robust = r;
    long n = 16;
    int stat = RSTAT_MEAN_K_SIGMA;
    r->k = 2.0;
    r->weight = 1.0;
    snprintf(r->metric, sizeof r->metric, "dart_impulse_Ns");
    sb_ynode nn = sb_ymap_get(sec, "samples");
    if (sb_ynode_present(nn))
        st = sb_ynode_integer(nn, "robust.samples", 2, 100000, &n, err, errlen);
    if (!st)
        st = sb_yget_string_opt(sec, "metric", "robust", r->metric, sizeof r->metric, err, errlen);
    if (!st)
        st = sb_yget_enum_opt(sec, "statistic", "robust", sbi_obj_stat_words, &stat, err, errlen);
    if (!st) st = sb_yget_number_opt(sec, "k", "robust", 0.0, 10.0, &r->k, err, errlen);
    if (!st) st = sb_yget_number_opt(sec, "weight", "robust", 0.0, 1e12, &r->weight, err, errlen);
    if (!st) st = sb_yget_number(sec, "scale", "robust", 1e-300, 1e300, &r->scale, err, errlen);
    if (!st && stat != RSTAT_MEAN_K_SIGMA && sb_ynode_present(sb_ymap_get(sec, "k")))
        st = sb_yerr(sb_ymap_get(sec, "k"), "robust.k", err, errlen,
                     "k is the factor of mean_plus_k_sigma, not of statistic %s (allowed: drop k, "
                     "or statistic: mean_plus_k_sigma)",
                     sbi_obj_stat_words[stat]);
    if (st) return st;
    r->samples = (size_t)n;
    r->stat = (rstat_kind)stat;
    st = load_points(o, sec, r, err, errlen);
    if (st) return st;
    /* the metric must be a discard output */
    if (!sbi_obj_robust_has_output(o, r->metric))
        return sb_yerr(sb_ymap_get(sec, "metric"), "robust.metric", err, errlen,
                       "'%s' is not an output of a discard (allowed: dart_impulse_Ns, "
                       "dart_peak_force_N, sabot_contact_time_s, petalK.METRIC, ...: "
                       "docs/robust.md)",
                       r->metric);
    return SB_OK;
}

const char *sb_objective_robust_text(const sb_objective *o)
{
    return o->robust ? o->robust->text : NULL;
}

void sbi_obj_robust_set_stop(sb_objective *o, const atomic_int *stop)
{
    if (o->robust) o->robust->spec.stop = stop; /* every discard of the statistic polls it */
}

int sbi_obj_robust_sample(const sb_objective *o, const sb_design *d, sb_uq_table *t, char *why,
                          size_t whylen)
{
    const struct obj_robust *r = o->robust;
    memset(t, 0, sizeof *t);
    char e2[768];
    int st = sb_uq_evaluate(&r->spec, d, r->u, r->samples, 1, NULL, NULL, t, e2, sizeof e2);
    if (st) return sb_fail(why, whylen, st, "robust: %.700s", e2);
    for (size_t i = 0; i < t->nrows; i++)
        if (t->status[i] == SB_ERR_INTERRUPTED) /* a stop is no result: nothing recorded */
            return sb_fail(why, whylen, SB_ERR_INTERRUPTED, "robust: interrupted");
    return SB_OK;
}

int sbi_obj_robust_stat(const sb_objective *o, const sb_uq_table *t, const char *output,
                        rstat_kind stat, double *v, char *why, size_t whylen)
{
    int col = sb_uq_table_column(t, output);
    size_t failed = 0, first = 0;
    for (size_t i = t->nrows; i-- > 0;)
        if (t->status[i] != SB_OK) {
            failed++;
            first = i;
        }
    sb_stats s;
    if (col >= 0) sb_stats_compute(t->values + col, t->nrows, t->nout, &s);
    if (failed || col < 0 || s.nmissing || s.n < 2)
        return sb_fail(
            why, whylen, SB_ERR_SOLVER, "robust: %zu of %zu samples failed, %zu without %s%s%.400s",
            failed, t->nrows, col >= 0 ? s.nmissing : t->nrows, output,
            failed ? "; the first: " : "", failed && t->message[first] ? t->message[first] : "");
    double k = o->robust->k;
    *v = stat == RSTAT_MEAN  ? s.mean
         : stat == RSTAT_P95 ? s.p95
         : stat == RSTAT_SD  ? s.sd
                             : s.mean + k * s.sd;
    return SB_OK;
}

int sbi_obj_robust_term(const sb_objective *o, const sb_uq_table *t, double *term, double *stat,
                        char *why, size_t whylen)
{
    const struct obj_robust *r = o->robust;
    int st = sbi_obj_robust_stat(o, t, r->metric, r->stat, stat, why, whylen);
    if (st) return st;
    *term = r->weight * *stat / r->scale;
    return SB_OK;
}

int sbi_obj_robust_value(const sb_objective *o, const sb_design *d, double *term, double *stat,
                         char *why, size_t whylen)
{
    sb_uq_table t;
    int st = sbi_obj_robust_sample(o, d, &t, why, whylen);
    if (!st) st = sbi_obj_robust_term(o, &t, term, stat, why, whylen);
    sb_uq_table_free(&t);
    return st;
}

int sbi_obj_robust_has_output(const sb_objective *o, const char *name)
{
    const struct obj_robust *r = o->robust;
    char **names = sb_discard_metric_names(r->npetals);
    int found = 0;
    for (size_t i = 0; names && names[i]; i++)
        found |= !strcmp(names[i], name);
    sb_discard_metric_names_free(names);
    return found;
}
