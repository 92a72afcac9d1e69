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
#define REFINE_STEP 0.02        /* the refining session's first step, a fraction of each range */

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
    int st = sbi_opt_call_eval(o, ev, c->err, c->errlen);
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

/* An NLopt optimizer of algorithm a (wrapped: inside AUGLAG), with the local optimizer of
 * AUGLAG / MLSL when given. */
static nlopt_opt build_nlopt(const sb_optimizer *o, const sb_algo *a, int wrapped,
                             const sb_algo *local)
{
    unsigned n = (unsigned)o->nvars;
    nlopt_opt outer = NULL, inner = NULL, lo = NULL;
    if (local && !(lo = make_local(o, local))) goto fail;
    if (wrapped) {
        outer = nlopt_create(NLOPT_AUGLAG, n);
        inner = nlopt_create((nlopt_algorithm)a->alg, n);
        if (!outer || !inner) goto fail;
        if (o->xtol > 0) nlopt_set_xtol_rel(inner, o->xtol);
        if (o->ftol > 0) nlopt_set_ftol_rel(inner, o->ftol);
        if (o->xtol <= 0 && o->ftol <= 0 && !a->global)
            nlopt_set_xtol_rel(inner, DEFAULT_LOCAL_XTOL);
        if (o->step > 0) nlopt_set_initial_step1(inner, o->step);
        if (lo && nlopt_set_local_optimizer(inner, lo) < 0) goto fail;
        if (nlopt_set_local_optimizer(outer, inner) < 0) goto fail;
    } else {
        outer = nlopt_create((nlopt_algorithm)a->alg, n);
        if (!outer) goto fail;
        if (lo && nlopt_set_local_optimizer(outer, lo) < 0) goto fail;
    }
    nlopt_destroy(lo);
    nlopt_destroy(inner);
    return outer;
fail:
    nlopt_destroy(lo);
    nlopt_destroy(inner);
    nlopt_destroy(outer);
    return NULL;
}

/* The stopping criteria of one NLopt session. */
typedef struct leg {
    int maxeval;
    double maxtime, xtol, ftol, step;
} leg;

/* The problem (the unit box, the objective, the scaled constraints) and the stopping
 * criteria on opt; 0 when NLopt refuses it. */
static int set_problem(run_ctx *c, nlopt_opt opt, const leg *lg, const double *tol)
{
    const sb_optimizer *o = c->o;
    if (nlopt_set_lower_bounds1(opt, 0.0) < 0 || nlopt_set_upper_bounds1(opt, 1.0) < 0 ||
        nlopt_set_min_objective(opt, nl_objective, c) < 0 ||
        (o->ncons > 0 &&
         nlopt_add_inequality_mconstraint(opt, (unsigned)o->ncons, nl_constraints, c, tol) < 0))
        return 0;
    if (lg->maxeval > 0) nlopt_set_maxeval(opt, lg->maxeval);
    if (lg->maxtime > 0) nlopt_set_maxtime(opt, lg->maxtime);
    if (lg->xtol > 0) nlopt_set_xtol_rel(opt, lg->xtol);
    if (lg->ftol > 0) nlopt_set_ftol_rel(opt, lg->ftol);
    if (lg->step > 0) nlopt_set_initial_step1(opt, lg->step);
    return 1;
}

/* One NLopt session from u (updated) on opt; the start's result is its result. */
static int run_leg(run_ctx *c, nlopt_opt opt, const leg *lg, const double *tol, double *u)
{
    sb_start *s = c->s;
    if (!set_problem(c, opt, lg, tol))
        return sb_fail(c->err, c->errlen, SB_ERR_INPUT, "NLopt refused the problem: %s",
                       nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "invalid arguments");
    c->opt = opt;
    double fmin = HUGE_VAL;
    nlopt_result r = nlopt_optimize(opt, u, &fmin);
    s->result = (int)r;
    if (c->error) return c->error;
    if (c->stopped) {
        s->interrupted = 1;
        return sb_fail(c->err, c->errlen, SB_ERR_INTERRUPTED, "interrupted");
    }
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED && r != NLOPT_FORCED_STOP && s->n == 0) {
        const char *m = nlopt_get_errmsg(opt);
        return sb_fail(c->err, c->errlen, SB_ERR_SOLVER, "NLopt failed: %s%s%s",
                       nlopt_result_to_string(r), m ? ": " : "", m ? m : "");
    }
    return SB_OK; /* otherwise the evaluations stand and the result names a failure */
}

/* The best so far in a scan of records: feasible first, then the smaller violation, then the
 * objective; the first on a tie. */
typedef struct best_scan {
    const sb_eval *ev;
    int feasible;
    double viol;
} best_scan;

/* 1 when ev becomes the best of the scan. */
static int scan_record(const sb_optimizer *o, best_scan *b, const sb_eval *ev)
{
    int f = sb_optimizer_feasible(o, ev);
    double v = sb_optimizer_violation(o, ev);
    int better =
        !b->ev ||
        (f != b->feasible ? f
                          : (!f && v != b->viol ? v < b->viol : ev->objective < b->ev->objective));
    if (better) *b = (best_scan){ev, f, v};
    return better;
}

/* The index of the best record of start s, -1 when it has none. */
static long best_in_start(const sb_optimizer *o, const sb_start *s)
{
    best_scan b = {NULL, 0, 0};
    long idx = -1;
    for (size_t i = 0; i < s->n; i++)
        if (scan_record(o, &b, &s->recs[i])) idx = (long)i;
    return idx;
}

/* The refining session after the main one: the refine algorithm from the start's best
 * record, with a small first step. */
static int run_refine(run_ctx *c, const double *tol, double *u)
{
    const sb_optimizer *o = c->o;
    long b = best_in_start(o, c->s);
    if (b < 0) return SB_OK;
    for (size_t i = 0; i < o->nvars; i++)
        u[i] = (c->s->recs[b].x[i] - o->lb[i]) / (o->ub[i] - o->lb[i]);
    nlopt_opt ro = build_nlopt(o, &o->refine, o->ncons > 0 && !o->refine.constraints, NULL);
    if (!ro) return sb_fail(c->err, c->errlen, SB_ERR_NOMEM, "cannot create the NLopt optimizer");
    leg lg = {o->refine_maxeval, 0, o->xtol > 0 ? o->xtol : DEFAULT_LOCAL_XTOL, o->ftol,
              REFINE_STEP};
    int st = run_leg(c, ro, &lg, tol, u);
    nlopt_destroy(ro);
    return st;
}

int sb_optimizer_run_start(sb_optimizer *o, int k, char *err, size_t errlen)
{
    if (k < 0 || k >= o->starts)
        return sb_fail(err, errlen, SB_ERR_INPUT, "start %d out of range (0..%d)", k,
                       o->starts - 1);
    int st = sb_optimizer_check(o, err, errlen);
    if (st) return st;
    sb_start *s = &o->st[k];
    sbi_opt_free_start(s);
    if (o->stop && atomic_load(o->stop)) {
        s->interrupted = 1;
        s->result = NLOPT_FORCED_STOP;
        return sb_fail(err, errlen, SB_ERR_INTERRUPTED, "interrupted");
    }
    /* NLopt's generator is per thread: seed it here, in the thread that runs the start */
    nlopt_srand(o->seed + (unsigned long)k);
    double *u = calloc(2 * o->nvars + o->ncons + 1, sizeof(double));
    if (!u) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    double *xbuf = u + o->nvars, *tol = xbuf + o->nvars;
    for (size_t i = 0; i < o->ncons; i++)
        tol[i] = o->con_tol;
    nlopt_opt opt = build_nlopt(o, &o->algo, o->wrapped, o->has_local ? &o->local : NULL);
    if (!opt) {
        free(u);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "cannot create the NLopt optimizer");
    }
    run_ctx c = {o, s, k, opt, xbuf, 0, 0, err, errlen};
    if (err && errlen) err[0] = '\0';
    leg lg = {o->maxeval, o->maxtime, o->xtol, o->ftol, o->step};
    start_point(o, k, u);
    st = run_leg(&c, opt, &lg, tol, u);
    nlopt_destroy(opt);
    if (!st && o->has_refine) {
        s->result_main = s->result;
        st = run_refine(&c, tol, u);
    }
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
    best_scan b = {NULL, 0, 0};
    for (int k = 0; k < o->starts; k++)
        for (size_t i = 0; i < o->st[k].n; i++)
            if (scan_record(o, &b, &o->st[k].recs[i])) {
                o->best_start = k;
                o->best_idx = (long)i;
            }
    const sb_eval *best = b.ev;
    o->best_feasible = b.feasible;
    o->best_viol = b.viol;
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
