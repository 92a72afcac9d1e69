/* optimizer.c: the run of the NLopt driver (see optimizer.h): one start (the variables scaled
 * to [0, 1], the margins passed as scaled inequality constraints, AUGLAG wrapping, the
 * records answered again without a new evaluation, the seeded start points, the stop flag),
 * then the best record over all starts and its re-evaluation. The configuration is
 * optimizer_config.c's, the records optimizer_records.c's, the algorithm table
 * nlopt_algos.c's; with nlopt_algos.c, the one file that includes nlopt.h. Depends on
 * optimizer_impl.h, optimizer.h, util.h (splitmix64) and NLopt 2.7. */
#include "sabot/optimizer.h"

#include <math.h>
#include <nlopt.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/util.h"
#include "opt/optimizer_impl.h"

#define DEFAULT_LOCAL_XTOL 1e-4 /* local optimizer of AUGLAG/MLSL when no tolerance is given */

/* ---- one start ---- */

typedef struct run_ctx {
    sb_optimizer *o;
    sb_start *s;
    int k;
    nlopt_opt opt;
    double *xbuf;
    int error;
    int stopped;
    char *err;
    size_t errlen;
} run_ctx;

static void to_phys(const sb_optimizer *o, const double *u, double *x)
{
    for (size_t i = 0; i < o->nvars; i++) {
        double ui = u[i] < 0 ? 0 : (u[i] > 1 ? 1 : u[i]); /* NLopt keeps u in bounds */
        x[i] = o->lb[i] + ui * (o->ub[i] - o->lb[i]);
        if (ui == 1) x[i] = o->ub[i];
    }
}

/* The record for u in the current start (evaluating it if new); -1 when stopping. */
static long ensure(run_ctx *c, const double *u)
{
    sb_optimizer *o = c->o;
    sb_start *s = c->s;
    if (c->error || c->stopped) return -1;
    to_phys(o, u, c->xbuf);
    for (size_t j = s->n; j-- > 0;) {
        const double *xr = s->recs[j].x;
        size_t i = 0;
        while (i < o->nvars && xr[i] == c->xbuf[i])
            i++;
        if (i == o->nvars) return (long)j;
    }
    if (o->stop && atomic_load(o->stop)) {
        c->stopped = 1;
        nlopt_force_stop(c->opt);
        return -1;
    }
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 64;
        sb_eval *r = realloc(s->recs, cap * sizeof *r);
        if (!r) {
            c->error = sb_fail(c->err, c->errlen, SB_ERR_NOMEM, "out of memory");
            nlopt_force_stop(c->opt);
            return -1;
        }
        s->recs = r;
        s->cap = cap;
    }
    sb_eval *ev = &s->recs[s->n];
    if (sb_optimizer_eval_alloc(o, ev)) {
        c->error = sb_fail(c->err, c->errlen, SB_ERR_NOMEM, "out of memory");
        nlopt_force_stop(c->opt);
        return -1;
    }
    memcpy(ev->mem, c->xbuf, o->nvars * sizeof(double));
    ev->task = o->task_base + o->task_stride * c->k;
    ev->index = (int)s->n;
    int st = opt_call_eval(o, ev, c->err, c->errlen);
    if (st) {
        sb_eval_release(ev);
        c->error = st;
        nlopt_force_stop(c->opt);
        return -1;
    }
    return (long)s->n++;
}

static double nl_objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad; /* derivative-free algorithms only */
    run_ctx *c = data;
    long j = ensure(c, u);
    return j < 0 ? HUGE_VAL : c->s->recs[j].objective;
}

static void nl_constraints(unsigned m, double *result, unsigned n, const double *u, double *grad,
                           void *data)
{
    (void)n;
    (void)grad;
    run_ctx *c = data;
    long j = ensure(c, u);
    for (unsigned i = 0; i < m; i++) {
        double g = j < 0 ? NAN : c->s->recs[j].margins[i];
        /* a margin that cannot be computed counts as 0 (the point is infeasible through
         * its geometric margins anyway, see objective.h) */
        result[i] = isnan(g) ? 0.0 : -g / c->o->con_scale[i];
    }
}

/* the multi-start points come from the project's splitmix64 (core/util.h), independent of
 * NLopt's generator */

static void start_point(const sb_optimizer *o, int k, double *u)
{
    const sb_start *s = &o->st[k];
    if (k == 0 || s->has_x0) {
        const double *x = s->has_x0 ? s->x0 : o->x0;
        for (size_t i = 0; i < o->nvars; i++)
            u[i] = (x[i] - o->lb[i]) / (o->ub[i] - o->lb[i]);
        return;
    }
    uint64_t state = (uint64_t)o->seed * 0x2545F4914F6CDD1Dull + (uint64_t)k;
    for (size_t i = 0; i < o->nvars; i++)
        u[i] = sb_rng_uniform(&state);
}

static nlopt_opt make_local(const sb_optimizer *o, const sb_algo *a)
{
    nlopt_opt l = nlopt_create((nlopt_algorithm)a->alg, (unsigned)o->nvars);
    if (!l) return NULL;
    int any = 0;
    if (o->xtol > 0) any = 1, nlopt_set_xtol_rel(l, o->xtol);
    if (o->ftol > 0) any = 1, nlopt_set_ftol_rel(l, o->ftol);
    if (!any) nlopt_set_xtol_rel(l, DEFAULT_LOCAL_XTOL);
    if (o->step > 0) nlopt_set_initial_step1(l, o->step);
    return l;
}

static nlopt_opt build_nlopt(const sb_optimizer *o)
{
    unsigned n = (unsigned)o->nvars;
    nlopt_opt outer = NULL, inner = NULL, local = NULL;
    if (o->has_local && !(local = make_local(o, &o->local))) goto fail;
    if (o->wrapped) {
        outer = nlopt_create(NLOPT_AUGLAG, n);
        inner = nlopt_create((nlopt_algorithm)o->algo.alg, n);
        if (!outer || !inner) goto fail;
        if (o->xtol > 0) nlopt_set_xtol_rel(inner, o->xtol);
        if (o->ftol > 0) nlopt_set_ftol_rel(inner, o->ftol);
        if (o->xtol <= 0 && o->ftol <= 0 && !o->algo.global)
            nlopt_set_xtol_rel(inner, DEFAULT_LOCAL_XTOL);
        if (o->step > 0) nlopt_set_initial_step1(inner, o->step);
        if (local && nlopt_set_local_optimizer(inner, local) < 0) goto fail;
        if (nlopt_set_local_optimizer(outer, inner) < 0) goto fail;
    } else {
        outer = nlopt_create((nlopt_algorithm)o->algo.alg, n);
        if (!outer) goto fail;
        if (local && nlopt_set_local_optimizer(outer, local) < 0) goto fail;
    }
    nlopt_destroy(local);
    nlopt_destroy(inner);
    return outer;
fail:
    nlopt_destroy(local);
    nlopt_destroy(inner);
    nlopt_destroy(outer);
    return NULL;
}

int sb_optimizer_run_start(sb_optimizer *o, int k, char *err, size_t errlen)
{
    if (k < 0 || k >= o->starts)
        return sb_fail(err, errlen, SB_ERR_INPUT, "start %d out of range (0..%d)", k,
                       o->starts - 1);
    int st = sb_optimizer_check(o, err, errlen);
    if (st) return st;
    sb_start *s = &o->st[k];
    opt_free_start(s);
    if (o->stop && atomic_load(o->stop)) {
        s->interrupted = 1;
        s->result = NLOPT_FORCED_STOP;
        return sb_fail(err, errlen, SB_ERR_INTERRUPTED, "interrupted");
    }
    /* NLopt's generator is per thread: seed it here, in the thread that runs the start */
    nlopt_srand(o->seed + (unsigned long)k);

    unsigned n = (unsigned)o->nvars;
    double *u = calloc(2 * o->nvars + o->ncons + 1, sizeof(double));
    if (!u) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    double *xbuf = u + o->nvars;
    double *tol = xbuf + o->nvars;
    nlopt_opt opt = build_nlopt(o);
    if (!opt) {
        free(u);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "cannot create the NLopt optimizer");
    }
    run_ctx c = {o, s, k, opt, xbuf, 0, 0, err, errlen};
    if (err && errlen) err[0] = '\0';
    double zeros[64], ones[64];
    double *lo = n <= 64 ? zeros : calloc(n, sizeof(double));
    double *hi = n <= 64 ? ones : calloc(n, sizeof(double));
    nlopt_result r = NLOPT_INVALID_ARGS;
    if (!lo || !hi) {
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (unsigned i = 0; i < n; i++) {
        lo[i] = 0;
        hi[i] = 1;
    }
    for (size_t i = 0; i < o->ncons; i++)
        tol[i] = o->con_tol;
    if (nlopt_set_lower_bounds(opt, lo) < 0 || nlopt_set_upper_bounds(opt, hi) < 0 ||
        nlopt_set_min_objective(opt, nl_objective, &c) < 0 ||
        (o->ncons > 0 &&
         nlopt_add_inequality_mconstraint(opt, (unsigned)o->ncons, nl_constraints, &c, tol) < 0)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT, "NLopt refused the problem: %s",
                     nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "invalid arguments");
        goto done;
    }
    if (o->maxeval > 0) nlopt_set_maxeval(opt, o->maxeval);
    if (o->maxtime > 0) nlopt_set_maxtime(opt, o->maxtime);
    if (o->xtol > 0) nlopt_set_xtol_rel(opt, o->xtol);
    if (o->ftol > 0) nlopt_set_ftol_rel(opt, o->ftol);
    if (o->step > 0) nlopt_set_initial_step1(opt, o->step);
    start_point(o, k, u);
    double fmin = HUGE_VAL;
    r = nlopt_optimize(opt, u, &fmin);
    s->result = (int)r;
    if (c.error) {
        st = c.error;
    } else if (c.stopped) {
        s->interrupted = 1;
        st = sb_fail(err, errlen, SB_ERR_INTERRUPTED, "interrupted");
    } else if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED && r != NLOPT_FORCED_STOP) {
        const char *m = nlopt_get_errmsg(opt);
        if (s->n == 0)
            st = sb_fail(err, errlen, SB_ERR_SOLVER, "NLopt failed: %s%s%s",
                         nlopt_result_to_string(r), m ? ": " : "", m ? m : "");
        /* otherwise the evaluations stand and the result names the failure */
    }
done:
    if (lo != zeros) free(lo);
    if (hi != ones) free(hi);
    nlopt_destroy(opt);
    free(u);
    return st;
}

int sb_optimizer_finish(sb_optimizer *o, int reevaluate, char *err, size_t errlen)
{
    o->best_start = -1;
    o->best_idx = -1;
    o->best_feasible = 0;
    o->best_viol = 0;
    if (o->has_final) {
        sb_eval_release(&o->final);
        o->has_final = 0;
    }
    const sb_eval *best = NULL;
    int bf = 0;
    double bv = 0;
    for (int k = 0; k < o->starts; k++) {
        for (size_t i = 0; i < o->st[k].n; i++) {
            const sb_eval *ev = &o->st[k].recs[i];
            int f = sb_optimizer_feasible(o, ev);
            double v = sb_optimizer_violation(o, ev);
            int better;
            if (!best)
                better = 1;
            else if (f != bf)
                better = f;
            else if (!f && v != bv)
                better = v < bv; /* both infeasible: the smaller violation */
            else
                better = ev->objective < best->objective;
            if (better) {
                best = ev;
                bf = f;
                bv = v;
                o->best_start = k;
                o->best_idx = (long)i;
            }
        }
    }
    o->best_feasible = bf;
    o->best_viol = bv;
    if (!best || !reevaluate) return SB_OK;
    if (o->stop && atomic_load(o->stop)) return SB_OK;
    memset(&o->final, 0, sizeof o->final);
    int st = sb_optimizer_eval_point(o, SB_TASK_FINAL, 0, best->x, &o->final, err, errlen);
    if (st) {
        sb_eval_release(&o->final);
        return st;
    }
    o->has_final = 1;
    return SB_OK;
}

int sb_optimizer_run(sb_optimizer *o, char *err, size_t errlen)
{
    int st = SB_OK;
    for (int k = 0; k < o->starts && st == SB_OK; k++)
        st = sb_optimizer_run_start(o, k, err, errlen);
    if (st && st != SB_ERR_INTERRUPTED) return st;
    char e2[512] = "";
    int st2 = sb_optimizer_finish(o, st == SB_OK, e2, sizeof e2);
    if (st2) return sb_fail(err, errlen, st2, "%s", e2);
    return st;
}
