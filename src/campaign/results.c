/* results.c: the results of a study over an objective file as C structs, after the run: what
 * every kind has (counts of the sample, times, the best point's variables and metrics, the
 * best design's coefficients, the diagnostics, the status) in sb_study_result (campaign.h),
 * from which the tables, summary.json and the command line read them; its kind's part (the
 * best point, the algorithm, the search's counts) is ops->results. Also the best of a set of
 * records and a study's status.
 * Depends on campaign_impl.h, study_kind.h (diagnostics, strategy), optimizer.h, objective.h,
 * kernel.h (sb_compute_coeffs). */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "sabot/kernel.h" /* sb_compute_coeffs */

const char *sbi_study_status(const study *s)
{
    if (s->failed) return "failed";
    if (s->interrupted) return "interrupted";
    if (s->res.evaluations > 0 && s->res.failures == s->res.evaluations)
        return "all-failed"; /* ran, but no evaluation gave a result */
    if (!s->res.feasible) return "infeasible";
    if (s->dg.flat) return "flat";
    return "ok";
}

void sbi_study_results_clear(study *s)
{
    free(s->res_names);
    free(s->res_not_reached);
    free(s->summary_text);
    free(s->dg_names);
    free(s->sens_obj);
    s->dg_names = NULL;
    s->sens_obj = NULL;
    memset(&s->dg, 0, sizeof s->dg);
    memset(&s->res, 0, sizeof s->res);
    s->has_res = 0;
    s->res_names = NULL;
    s->res_not_reached = NULL;
    s->summary_text = NULL;
    s->shape = NULL;
    s->best_ev = s->best_rec = NULL;
    s->best_start = s->best_id = -1;
    s->nfront = 0;
    s->front_best = -1;
}

const sb_study_result *sb_campaign_study_result(const sb_campaign *c, size_t i)
{
    return i < c->n && c->studies[i].has_res ? &c->studies[i].res : NULL;
}

long sbi_records_best(const sb_optimizer *shape, const sb_eval *recs, size_t n, int *feasible,
                      double *viol)
{
    long b = -1;
    int bf = 0;
    double bv = 0;
    for (size_t i = 0; i < n; i++) {
        if (!recs[i].mem) continue;
        int f = sb_optimizer_feasible(shape, &recs[i]);
        double v = sb_optimizer_violation(shape, &recs[i]);
        int better =
            b < 0 || (f != bf ? f
                              : (f ? recs[i].objective < recs[b].objective
                                   : (v != bv ? v < bv : recs[i].objective < recs[b].objective)));
        if (better) {
            b = (long)i;
            bf = f;
            bv = v;
        }
    }
    *feasible = bf;
    *viol = bv;
    return b;
}

/* The global sample's records into the counts. */
static void count_sample(study *s)
{
    if (!sbi_study_uses_sample(s)) return;
    for (size_t i = 0; i < s->npts; i++) {
        if (!s->prec[i].mem) continue;
        s->res.evaluations++;
        s->res.failures += s->prec[i].status == SB_EVAL_FAILURE;
        s->res.infeasible_points += s->prec[i].status == SB_EVAL_INFEASIBLE;
    }
}

const sb_eval *sbi_study_best_point(study *s, const sb_optimizer **shape)
{
    *shape = NULL;
    return s->ops->best_point(s, shape);
}

/* Seconds the study's evaluations took (each record's time_s, replayed ones from the journal). */
static double compute_time(const study *s)
{
    double t = s->has_base ? s->base.time_s : 0;
    for (size_t i = 0; s->prec && i < s->npts; i++)
        if (s->prec[i].mem) t += s->prec[i].time_s;
    for (size_t i = 0; s->has_sens && i < s->sens.npts; i++)
        if (s->sens.recs[i].mem) t += s->sens.recs[i].time_s;
    const sb_optimizer *opts[MAX_FRONT + 1];
    int n = 0;
    if (s->opt) opts[n++] = s->opt;
    for (int p = 0; s->ph && p < s->nph_run && n <= MAX_FRONT; p++)
        opts[n++] = s->ph[p];
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < sb_optimizer_starts(opts[k]); j++)
            for (size_t i = 0; i < sb_optimizer_nrecords(opts[k], j); i++)
                t += sb_optimizer_record(opts[k], j, i)->time_s;
        if (sb_optimizer_final(opts[k])) t += sb_optimizer_final(opts[k])->time_s;
    }
    return t;
}

/* C_D, C_L, C_M of the best design (NAN when it cannot be built or computed). */
static void best_coeffs(study *s)
{
    for (int k = 0; k < 3; k++)
        s->res.coeffs[k] = NAN;
    const double *x = s->best_rec ? s->best_rec->x : (s->best_ev ? s->best_ev->x : NULL);
    sb_design d;
    sb_coeffs co;
    char e2[512];
    if (!x || sb_objective_design_at(s->obj, x, &d, e2, sizeof e2) ||
        sb_compute_coeffs(&d, &co, e2, sizeof e2))
        return;
    s->res.coeffs[0] = co.CD;
    s->res.coeffs[1] = co.CL;
    s->res.coeffs[2] = co.CM;
}

/* The best point's variables and metrics (names of the shape, values of the record). */
static int results_best_point(study *s)
{
    sb_study_result *res = &s->res;
    const sb_eval *ev = s->best_ev;
    size_t nv = sb_optimizer_nvars(s->shape), nm = sb_optimizer_nmetrics(s->shape);
    s->res_names = malloc((nv + nm + 1) * sizeof *s->res_names);
    s->res_not_reached = malloc((nm + 1) * sizeof *s->res_not_reached);
    if (!s->res_names || !s->res_not_reached) return SB_ERR_NOMEM;
    for (size_t i = 0; i < nv; i++)
        s->res_names[i] = sb_optimizer_var_name(s->shape, i);
    for (size_t i = 0; i < nm; i++) {
        s->res_names[nv + i] = sb_optimizer_metric_name(s->shape, i);
        s->res_not_reached[i] = !isnan(ev->metrics[i]) && !ev->reached[i];
    }
    res->has_best = 1;
    res->nvars = nv;
    res->var_names = s->res_names;
    res->best_x = ev->x;
    res->nmetrics = nm;
    res->metric_names = s->res_names + nv;
    res->metrics = ev->metrics;
    res->metric_not_reached = s->res_not_reached;
    return SB_OK;
}

int sbi_study_results(crun *r, study *s, char *err, size_t errlen)
{
    sbi_study_results_clear(s);
    sb_study_result *res = &s->res;
    res->study = s->name;
    res->kind = s->kind;
    res->objective_file = s->obj_path;
    res->base_design = sb_objective_base_path(s->obj);
    res->baseline_objective = s->has_base ? s->base.objective : NAN;
    res->objective = NAN;
    res->max_constraint_violation = NAN;
    res->front_points = -1;
    res->elapsed_s = s->t_end > r->t0 ? s->t_end - r->t0 : 0;
    res->interrupted = s->interrupted;
    res->failed = s->failed;
    res->error = s->failed ? s->message : "";
    res->strategy = sbi_study_uses_sample(s) ? "sample-polish" : "starts"; /* a kind's may differ */
    s->ops->results(s);
    count_sample(s);
    res->wall_time_s = compute_time(s);
    if (s->best_ev && results_best_point(s) != SB_OK)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    best_coeffs(s);
    sbi_study_diagnostics(s);
    if (sbi_study_publish_diagnostics(s) != SB_OK)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    res->status = sbi_study_status(s);
    return SB_OK;
}
