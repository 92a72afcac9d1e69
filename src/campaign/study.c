/* study.c: the study model at run time: its optimizers (one per start set, per Pareto phase,
 * and an evaluator for baselines and parameter points), the evaluation callback they share
 * (journal replay, the kernel, journal append, progress lines), and the run of one task of a
 * study (a baseline, a start, a point of its kind, a Pareto phase, a re-evaluation, a
 * sensitivity point). Also the parts the kinds over an objective file share (study_kind.h):
 * their preparation's common part, a sample or grid point, their fingerprint, stop flag and
 * campaign.csv columns. What is a kind's own is called through s->ops.
 * Depends on campaign_impl.h, study_kind.h (journal, strategy, results, camp_log), optimizer.h,
 * objective.h. */
#include "campaign/campaign_impl.h"

#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"

void sbi_study_clear(study *s)
{
    sb_optimizer_free(s->opt);
    sb_optimizer_free(s->ev_opt);
    for (int p = 0; s->ph && p < s->nph; p++)
        sb_optimizer_free(s->ph[p]);
    free(s->ph);
    free(s->pp);
    free(s->pctx);
    if (s->has_base) sb_eval_release(&s->base);
    for (size_t i = 0; s->prec && i < s->npts; i++)
        sb_eval_release(&s->prec[i]);
    free(s->prec);
    free(s->pts);
    sbi_strategy_clear(s);
    sbi_study_results_clear(s);
    s->opt = s->ev_opt = NULL;
    s->ph = NULL;
    s->pp = NULL;
    s->pctx = NULL;
    s->nph = s->nph_run = 0;
    s->has_base = 0;
    s->prec = NULL;
    s->pts = NULL;
    s->npts = 0;
    s->failed = s->interrupted = 0;
    s->message[0] = '\0';
    atomic_store(&s->nevals, 0);
    atomic_store(&s->nfresh, 0);
    atomic_store(&s->t_start, 0.0);
}

void sbi_study_progress(crun *r, study *s, int fresh, const char *what)
{
    size_t n = atomic_fetch_add(&s->nevals, 1) + 1;
    size_t nf = fresh ? atomic_fetch_add(&s->nfresh, 1) + 1 : atomic_load(&s->nfresh);
    if (n % LOG_EVERY != 0) return;
    double t0 = atomic_load(&s->t_start), el = t0 > 0 ? sb_clock_now() - t0 : 0.0;
    size_t budget = s->ops->budget ? s->ops->budget(s) : 0; /* 0: not known in advance */
    char left[64] = "";
    /* the rest at the rate of this run's own evaluations since the study began */
    if (budget > n && nf > 0 && el > 0)
        snprintf(left, sizeof left, ", ~%.0f s left", el * (double)(budget - n) / (double)nf);
    char count[48];
    if (budget >= n)
        snprintf(count, sizeof count, "%zu/%zu", n, budget);
    else
        snprintf(count, sizeof count, "%zu", n);
    sbi_camp_log(r, "%s: %s %s%s%s, %.1f s since the study began%s", s->name, count,
                 s->uq ? "discards" : "evaluations", what ? ", " : "", what ? what : "", el, left);
}

/* A progress line every LOG_EVERY evaluations: sbi_study_progress with the objective. */
static void progress(crun *r, study *s, const sb_eval *ev, int fresh)
{
    char what[96];
    snprintf(what, sizeof what, "objective %.6g (%s)", ev->objective,
             sb_eval_status_name(ev->status));
    sbi_study_progress(r, s, fresh, what);
}

/* The callback of every optimizer of a study (sb_eval_fn). */
static int study_eval(sb_eval *ev, void *user_data)
{
    eval_ctx *c = user_data;
    crun *r = c->run;
    int got =
        r->jr ? sbi_journal_replay(r->jr, c->s->name, c->nvars, c->nmetrics, c->ncons, ev) : 0;
    if (got < 0)
        return sb_fail(ev->reason, sizeof ev->reason, SB_ERR_INPUT,
                       "journal: study %s task %d evaluation %d does not match this run "
                       "(the variables or the table shape differ) (allowed: rerun without "
                       "--resume, with --force)",
                       c->s->name, ev->task, ev->index);
    if (!got && r->replay_only) /* as a kernel run stopped by a signal */
        return sb_fail(ev->reason, sizeof ev->reason, SB_ERR_INTERRUPTED, "interrupted");
    if (!got) {
        double t0 = sb_clock_now();
        int st = c->inner(ev, c->inner_ud);
        ev->time_s = sb_clock_now() - t0;
        if (st) return st;
        if (r->jr) {
            char e2[256];
            st = sbi_journal_add(r->jr, c->s->name, ev, c->nvars, c->nmetrics, c->ncons, e2,
                                 sizeof e2);
            if (st) return sb_fail(ev->reason, sizeof ev->reason, st, "%s", e2);
        }
    }
    progress(r, c->s, ev, !got);
    return SB_OK;
}

/* Variables, metric names, constraints, algorithm and stopping of the study's objective. */
static int configure(sb_optimizer *o, const study *s, int extra, char *err, size_t errlen)
{
    const sb_objective *obj = s->obj;
    size_t nv = sb_objective_nvars(obj), nm = sb_objective_nmetrics(obj);
    int st = SB_OK;
    for (size_t i = 0; i < nv && !st; i++) {
        double lo, hi, x0;
        sb_objective_var_bounds(obj, i, &lo, &hi, &x0);
        st = sb_optimizer_set_variable(o, i, sb_objective_var_key(obj, i), lo, hi, x0, err, errlen);
    }
    for (size_t i = 0; i < nm; i++)
        sb_optimizer_set_metric_name(o, i, sb_objective_metric_name(obj, i));
    for (size_t i = 0; i < sb_objective_ncons(obj) && !st; i++)
        st = sb_optimizer_set_constraint(o, i, sb_objective_con_name(obj, i),
                                         sb_objective_con_scale(obj, i), err, errlen);
    for (int k = 0; k < extra && !st; k++) /* a front's bounds */
        st = sb_optimizer_set_constraint(o, sb_objective_ncons(obj) + (size_t)k,
                                         s->fm.bound_name[k], s->fm.scale[k + 1], err, errlen);
    sb_optimizer_set_constraint_tol(o, sb_objective_con_tol(obj));
    const sb_method *m = sb_objective_method(obj);
    if (!st) st = sb_optimizer_set_algorithm(o, m->algorithm, m->local_algorithm, err, errlen);
    if (!st) st = sb_optimizer_set_refine(o, m->refine_algorithm, m->refine_maxeval, err, errlen);
    int maxeval = s->maxeval > 0 ? s->maxeval : m->maxeval;
    sb_optimizer_set_stopping(o, maxeval, m->maxtime, m->xtol_rel, m->ftol_rel);
    sb_optimizer_set_initial_step(o, m->initial_step);
    sb_optimizer_set_seed(o, s->seed >= 0 ? (unsigned long)s->seed : m->seed);
    return st;
}

sb_optimizer *sbi_study_optimizer(crun *r, study *s, int extra, eval_ctx *ctx, sb_eval_fn inner,
                                  void *inner_ud, char *err, size_t errlen)
{
    const sb_objective *obj = s->obj;
    size_t nv = sb_objective_nvars(obj), nm = sb_objective_nmetrics(obj),
           nc = sb_objective_ncons(obj) + (size_t)extra;
    sb_optimizer *o = sb_optimizer_create(nv, nm, nc);
    if (!o) {
        sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        return NULL;
    }
    int st = configure(o, s, extra, err, errlen);
    ctx->run = r;
    ctx->s = s;
    ctx->inner = inner;
    ctx->inner_ud = inner_ud;
    ctx->nvars = nv;
    ctx->nmetrics = nm;
    ctx->ncons = nc;
    sb_optimizer_set_eval(o, study_eval, ctx);
    sb_optimizer_set_stop_flag(o, r->o->stop);
    if (st) {
        sb_optimizer_free(o);
        return NULL;
    }
    return o;
}

int sbi_study_prepare(crun *r, study *s, char *err, size_t errlen)
{
    sbi_study_clear(s);
    return s->ops->prepare(r, s, err, errlen);
}

int sbi_study_prepare_objective(crun *r, study *s, char *err, size_t errlen)
{
    const sb_method *m = sb_objective_method(s->obj);
    s->strategy = m->strategy;
    s->polish = s->starts > 0 ? s->starts : m->polish;
    s->nsample = s->sample_points > 0 ? s->sample_points : m->sample_points;
    if (sbi_study_uses_sample(s) && s->nsample < s->polish) s->nsample = s->polish;
    char e2[1024];
    s->ev_opt =
        sbi_study_optimizer(r, s, 0, &s->ev_ctx, sb_objective_evaluate, s->obj, e2, sizeof e2);
    if (!s->ev_opt) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    return SB_OK;
}

int sbi_study_point(crun *r, study *s, int k, char *err, size_t errlen)
{
    (void)r;
    size_t nx = sbi_study_uses_sample(s) ? sb_objective_nvars(s->obj) : s->npv;
    int st = sb_optimizer_eval_point(s->ev_opt, sbi_study_uses_sample(s) ? SB_TASK_SAMPLE : 0, k,
                                     s->pts + (size_t)k * nx, &s->prec[k], err, errlen);
    if (st) sb_eval_release(&s->prec[k]);
    return st;
}

uint64_t sbi_study_hash_objective(const study *s, uint64_t h)
{
    h = sb_hash_sep(sb_hash(h, sb_objective_text(s->obj)));
    h = sb_hash_sep(sb_hash(h, sb_objective_base_text(s->obj)));
    const char *ut = sb_objective_robust_text(s->obj); /* a robust term's file */
    if (ut) h = sb_hash_sep(sb_hash(h, ut));
    const char *dt = sb_objective_discard_text(s->obj); /* the nominal discard's file */
    if (dt) h = sb_hash_sep(sb_hash(h, dt));
    return h;
}

void sbi_study_set_stop_objective(study *s, const atomic_int *stop)
{
    sb_objective_set_stop(s->obj, stop);
}

size_t sbi_study_columns_objective(const study *s, int metrics, const char **out)
{
    size_t n = metrics ? sb_objective_nmetrics(s->obj) : sb_objective_nvars(s->obj);
    for (size_t k = 0; out && k < n; k++)
        out[k] = metrics ? sb_objective_metric_name(s->obj, k) : sb_objective_var_key(s->obj, k);
    return n;
}

/* The base design's point, evaluated into s->base. */
static int run_baseline(study *s, char *err, size_t errlen)
{
    size_t nv = sb_objective_nvars(s->obj);
    double *x = malloc((nv ? nv : 1) * sizeof *x); /* by the objective's variable count */
    if (!x) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_objective_base_x(s->obj, x);
    memset(&s->base, 0, sizeof s->base);
    int st = sb_optimizer_eval_point(s->ev_opt, SB_TASK_BASELINE, 0, x, &s->base, err, errlen);
    free(x);
    if (st == SB_OK)
        s->has_base = 1;
    else
        sb_eval_release(&s->base);
    return st;
}

void sbi_study_run_task(crun *r, task *t)
{
    study *s = t->s;
    t->err[0] = '\0';
    double unset = 0.0; /* the study's start: when its first task begins */
    atomic_compare_exchange_strong(&s->t_start, &unset, sb_clock_now());
    int st = SB_OK;
    switch (t->kind) {
    case T_BASELINE:
        st = run_baseline(s, t->err, sizeof t->err);
        break;
    case T_START:
        st = sb_optimizer_run_start(s->opt, t->k, t->err, sizeof t->err);
        break;
    case T_POINT: /* a point of the kind's: of its sample or grid, rows of an uncertainty table */
        if (r->o->stop && atomic_load(r->o->stop)) {
            st = SB_ERR_INTERRUPTED;
            break;
        }
        st = s->ops->point(r, s, t->k, t->err, sizeof t->err);
        break;
    case T_PHASE:
        st = sb_optimizer_run_start(s->ph[t->k], t->j, t->err, sizeof t->err);
        break;
    case T_FINAL:
        st = sb_optimizer_finish(s->opt, 1, t->err, sizeof t->err);
        break;
    case T_SENS:
        if (r->o->stop && atomic_load(r->o->stop)) {
            st = SB_ERR_INTERRUPTED;
            break;
        }
        st = sb_optimizer_eval_point(s->ev_opt, SB_TASK_SENS, t->k,
                                     s->sens.x + (size_t)t->k * s->sens.nvars, &s->sens.recs[t->k],
                                     t->err, sizeof t->err);
        if (st) sb_eval_release(&s->sens.recs[t->k]);
        break;
    }
    t->status = st;
    t->t_end = sb_clock_now();
}
