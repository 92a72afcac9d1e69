/* optimizer.c: the NLopt driver (see optimizer.h): scaling, AUGLAG wrapping, evaluation
 * records, multi-starts, best-point tracking and the stop flag; and the NLopt algorithm table
 * (names, capabilities, the constraint probe) behind sb_algo_*. The one file that includes
 * nlopt.h. Depends on objective.h (sb_eval), yamlutil.h (sb_suggest) and NLopt 2.7. */
#include "sabot/optimizer.h"
#include "core/util.h"

#include <math.h>
#include <nlopt.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/yamlutil.h" /* sb_suggest */

#define DEFAULT_CON_TOL 1e-6
#define DEFAULT_LOCAL_XTOL 1e-4 /* local optimizer of AUGLAG/MLSL when no tolerance is given */

/* ---- NLopt algorithms (optimizer.h: sb_algo_*) ---- */

static int starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

static void probe_constraint(unsigned m, double *result, unsigned n, const double *x, double *grad,
                             void *data)
{
    (void)n;
    (void)x;
    (void)grad;
    (void)data;
    for (unsigned i = 0; i < m; i++)
        result[i] = 0;
}

/* Derivative-free NLopt names, for suggestions and "allowed" lists. */
static void algo_names(const char **names, size_t cap, char *list, size_t listlen)
{
    size_t n = 0, used = 0;
    list[0] = '\0';
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS && n + 1 < cap; a++) {
        const char *s = nlopt_algorithm_to_string((nlopt_algorithm)a);
        if (!s || s[1] == 'D') continue; /* LD_*, GD_* */
        names[n++] = s;
        int w = snprintf(list + used, listlen - used, "%s%s", used ? ", " : "", s);
        if (w > 0 && (size_t)w < listlen - used) used += (size_t)w;
    }
    names[n] = NULL;
}

int sb_algo_lookup(const char *name, sb_algo *a, char *msg, size_t msglen)
{
    const char *names[NLOPT_NUM_ALGORITHMS + 1];
    char list[2048];
    algo_names(names, NLOPT_NUM_ALGORITHMS + 1, list, sizeof list);
    int alg = (int)nlopt_algorithm_from_string(name);
    if (alg < 0) {
        const char *s = sb_suggest(name, names);
        if (s)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "unknown NLopt algorithm '%s', did you mean '%s'? (allowed: %s)", name,
                           s, list);
        return sb_fail(msg, msglen, SB_ERR_INPUT, "unknown NLopt algorithm '%s' (allowed: %s)",
                       name, list);
    }
    memset(a, 0, sizeof *a);
    a->alg = alg;
    a->gradient = name[1] == 'D' && (name[0] == 'L' || name[0] == 'G');
    if (a->gradient)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "%s needs gradients, which the trajectory kernel does not provide "
                       "(allowed: derivative-free algorithms: %s)",
                       name, list);
    a->global = starts_with(name, "GN_") || starts_with(name, "G_");
    a->uses_local = strstr(name, "AUGLAG") != NULL || strstr(name, "MLSL") != NULL;
    /* NLopt refuses inequality constraints for algorithms that cannot take them: ask it */
    nlopt_opt probe = nlopt_create((nlopt_algorithm)alg, 2);
    if (probe) {
        double tol[1] = {0};
        a->constraints =
            nlopt_add_inequality_mconstraint(probe, 1, probe_constraint, NULL, tol) >= 0;
        nlopt_destroy(probe);
    }
    return SB_OK;
}

int sb_algo_check(const char *name, const char *local, int maxeval, double maxtime, double xtol_rel,
                  double ftol_rel, const char **field, char *msg, size_t msglen)
{
    sb_algo a, l;
    *field = "algorithm";
    int st = sb_algo_lookup(name, &a, msg, msglen);
    if (st) return st;
    if (local && *local) {
        *field = "local_algorithm";
        if (!a.uses_local)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "'%s': only AUGLAG and MLSL use a local optimizer, %s does not "
                           "(allowed: leave it out)",
                           local, name);
        st = sb_algo_lookup(local, &l, msg, msglen);
        if (st) return st;
        if (l.uses_local)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "'%s' itself needs a local optimizer (allowed: LN_* or GN_* other "
                           "than AUGLAG and MLSL)",
                           local);
        if (strstr(name, "MLSL") && l.global)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "MLSL runs local searches: '%s' is global (allowed: LN_*)", local);
    }
    *field = "maxeval";
    if (a.global && maxeval <= 0 && maxtime <= 0)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "%s is a global algorithm and needs a stopping budget (allowed: "
                       "maxeval >= 1 or maxtime_s > 0)",
                       name);
    if (maxeval <= 0 && maxtime <= 0 && xtol_rel <= 0 && ftol_rel <= 0)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "no stopping criterion (allowed: maxeval, maxtime_s, xtol_rel, ftol_rel)");
    return SB_OK;
}

typedef struct sb_start {
    sb_eval *recs;
    size_t n, cap;
    int result; /* nlopt_result, 0 = not run */
    int interrupted;
} sb_start;

struct sb_optimizer {
    size_t nvars, nmetrics, ncons;
    char **var_names;
    double *lb, *ub, *x0;
    char **metric_names;
    char **con_names;
    double *con_scale;
    double con_tol;
    int alg_set;
    sb_algo algo, local;
    int has_local, wrapped;
    char desc[160], note[256];
    int maxeval;
    double maxtime, xtol, ftol, step;
    unsigned long seed;
    int starts;
    int task_base;
    sb_eval_fn fn;
    void *ud;
    const atomic_int *stop;
    sb_start *st;
    /* after finish */
    int best_start;
    long best_idx;
    int best_feasible;
    double best_viol;
    sb_eval final;
    int has_final;
};

static char *dupstr(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p) memcpy(p, s, n);
    return p;
}

sb_optimizer *sb_optimizer_create(size_t nvars, size_t nmetrics, size_t ncons)
{
    if (nvars == 0) return NULL;
    sb_optimizer *o = calloc(1, sizeof *o);
    if (!o) return NULL;
    o->nvars = nvars;
    o->nmetrics = nmetrics;
    o->ncons = ncons;
    o->var_names = calloc(nvars, sizeof(char *));
    o->lb = calloc(nvars, sizeof(double));
    o->ub = calloc(nvars, sizeof(double));
    o->x0 = calloc(nvars, sizeof(double));
    o->metric_names = calloc(nmetrics + 1, sizeof(char *));
    o->con_names = calloc(ncons + 1, sizeof(char *));
    o->con_scale = calloc(ncons + 1, sizeof(double));
    o->starts = 1;
    o->st = calloc(1, sizeof(sb_start));
    o->con_tol = DEFAULT_CON_TOL;
    o->best_start = -1;
    o->best_idx = -1;
    if (!o->var_names || !o->lb || !o->ub || !o->x0 || !o->metric_names || !o->con_names ||
        !o->con_scale || !o->st) {
        sb_optimizer_free(o);
        return NULL;
    }
    for (size_t i = 0; i < nvars; i++) {
        o->lb[i] = 0;
        o->ub[i] = 1;
        o->x0[i] = 0.5;
    }
    for (size_t i = 0; i < ncons; i++)
        o->con_scale[i] = 1;
    return o;
}

static void free_start(sb_start *s)
{
    for (size_t i = 0; i < s->n; i++)
        sb_eval_release(&s->recs[i]);
    free(s->recs);
    memset(s, 0, sizeof *s);
}

void sb_optimizer_free(sb_optimizer *o)
{
    if (!o) return;
    for (size_t i = 0; o->var_names && i < o->nvars; i++)
        free(o->var_names[i]);
    for (size_t i = 0; o->metric_names && i < o->nmetrics; i++)
        free(o->metric_names[i]);
    for (size_t i = 0; o->con_names && i < o->ncons; i++)
        free(o->con_names[i]);
    free(o->var_names);
    free(o->metric_names);
    free(o->con_names);
    free(o->con_scale);
    free(o->lb);
    free(o->ub);
    free(o->x0);
    for (int k = 0; o->st && k < o->starts; k++)
        free_start(&o->st[k]);
    free(o->st);
    if (o->has_final) sb_eval_release(&o->final);
    free(o);
}

/* ---- configuration ---- */

int sb_optimizer_set_variable(sb_optimizer *o, size_t i, const char *name, double lower,
                              double upper, double initial, char *err, size_t errlen)
{
    if (i >= o->nvars) return sb_fail(err, errlen, SB_ERR_INPUT, "variable %zu out of range", i);
    if (!isfinite(lower) || !isfinite(upper) || !(lower < upper))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: bounds [%g, %g] are not a range (allowed: finite lower < upper)", name,
                       lower, upper);
    if (!isfinite(initial) || initial < lower || initial > upper)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: initial %g lies outside the bounds (allowed: %g .. %g)", name, initial,
                       lower, upper);
    char *n = dupstr(name);
    if (!n) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    free(o->var_names[i]);
    o->var_names[i] = n;
    o->lb[i] = lower;
    o->ub[i] = upper;
    o->x0[i] = initial;
    return SB_OK;
}

void sb_optimizer_set_metric_name(sb_optimizer *o, size_t i, const char *name)
{
    if (i >= o->nmetrics) return;
    free(o->metric_names[i]);
    o->metric_names[i] = dupstr(name);
}

int sb_optimizer_set_constraint(sb_optimizer *o, size_t i, const char *name, double scale,
                                char *err, size_t errlen)
{
    if (i >= o->ncons) return sb_fail(err, errlen, SB_ERR_INPUT, "constraint %zu out of range", i);
    if (!(scale > 0) || !isfinite(scale))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: scale %g (allowed: > 0)", name, scale);
    char *n = dupstr(name);
    if (!n) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    free(o->con_names[i]);
    o->con_names[i] = n;
    o->con_scale[i] = scale;
    return SB_OK;
}

void sb_optimizer_set_constraint_tol(sb_optimizer *o, double tol)
{
    if (tol >= 0 && isfinite(tol)) o->con_tol = tol;
}

int sb_optimizer_set_algorithm(sb_optimizer *o, const char *name, const char *local_name, char *err,
                               size_t errlen)
{
    sb_algo a, l;
    memset(&l, 0, sizeof l);
    int st = sb_algo_lookup(name, &a, err, errlen);
    if (st) return st;
    int has_local = 0;
    if (a.uses_local) {
        const char *ln = (local_name && *local_name) ? local_name : SB_DEFAULT_LOCAL;
        st = sb_algo_lookup(ln, &l, err, errlen);
        if (st) return st;
        if (l.uses_local)
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "local algorithm %s itself needs a local optimizer (allowed: LN_*, "
                           "GN_* other than AUGLAG and MLSL)",
                           ln);
        has_local = 1;
    } else if (local_name && *local_name) {
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "a local algorithm is only used by AUGLAG and MLSL, not by %s", name);
    }
    o->algo = a;
    o->local = l;
    o->has_local = has_local;
    o->alg_set = 1;
    o->wrapped = o->ncons > 0 && !a.constraints;
    const char *an = nlopt_algorithm_to_string((nlopt_algorithm)a.alg);
    const char *lnm = has_local ? nlopt_algorithm_to_string((nlopt_algorithm)l.alg) : NULL;
    if (o->wrapped && has_local)
        snprintf(o->desc, sizeof o->desc, "AUGLAG(%s(%s))", an, lnm);
    else if (o->wrapped)
        snprintf(o->desc, sizeof o->desc, "AUGLAG(%s)", an);
    else if (has_local)
        snprintf(o->desc, sizeof o->desc, "%s(%s)", an, lnm);
    else
        snprintf(o->desc, sizeof o->desc, "%s", an);
    if (o->wrapped)
        snprintf(o->note, sizeof o->note,
                 "%s does not take nonlinear inequality constraints: it runs as the local "
                 "optimizer of AUGLAG (augmented Lagrangian), which handles the %zu constraints",
                 an, o->ncons);
    else
        o->note[0] = '\0';
    return SB_OK;
}

void sb_optimizer_set_stopping(sb_optimizer *o, int maxeval, double maxtime, double xtol_rel,
                               double ftol_rel)
{
    o->maxeval = maxeval > 0 ? maxeval : 0;
    o->maxtime = maxtime > 0 ? maxtime : 0;
    o->xtol = xtol_rel > 0 ? xtol_rel : 0;
    o->ftol = ftol_rel > 0 ? ftol_rel : 0;
}

void sb_optimizer_set_initial_step(sb_optimizer *o, double step)
{
    o->step = step > 0 ? step : 0;
}

void sb_optimizer_set_seed(sb_optimizer *o, unsigned long seed)
{
    o->seed = seed;
}

int sb_optimizer_set_starts(sb_optimizer *o, int starts, char *err, size_t errlen)
{
    if (starts < 1) return sb_fail(err, errlen, SB_ERR_INPUT, "starts %d (allowed: >= 1)", starts);
    sb_start *st = calloc((size_t)starts, sizeof *st);
    if (!st) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (int k = 0; k < o->starts; k++)
        free_start(&o->st[k]);
    free(o->st);
    o->st = st;
    o->starts = starts;
    return SB_OK;
}

int sb_optimizer_set_initial(sb_optimizer *o, const double *x, char *err, size_t errlen)
{
    for (size_t i = 0; i < o->nvars; i++)
        if (!(x[i] >= o->lb[i] && x[i] <= o->ub[i]))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: initial %g lies outside the bounds (allowed: %g .. %g)",
                           o->var_names[i] ? o->var_names[i] : "?", x[i], o->lb[i], o->ub[i]);
    memcpy(o->x0, x, o->nvars * sizeof(double));
    return SB_OK;
}

void sb_optimizer_set_eval(sb_optimizer *o, sb_eval_fn fn, void *user_data)
{
    o->fn = fn;
    o->ud = user_data;
}

void sb_optimizer_set_stop_flag(sb_optimizer *o, const atomic_int *flag)
{
    o->stop = flag;
}

void sb_optimizer_set_task_base(sb_optimizer *o, int task_base)
{
    o->task_base = task_base;
}

int sb_optimizer_check(const sb_optimizer *o, char *err, size_t errlen)
{
    if (!o->alg_set) return sb_fail(err, errlen, SB_ERR_INPUT, "no algorithm set");
    if (!o->fn) return sb_fail(err, errlen, SB_ERR_INPUT, "no evaluation callback set");
    const char *field = NULL;
    char local[64] = "";
    if (o->has_local) snprintf(local, sizeof local, "%s", nlopt_algorithm_to_string(o->local.alg));
    return sb_algo_check(nlopt_algorithm_to_string(o->algo.alg), local, o->maxeval, o->maxtime,
                         o->xtol, o->ftol, &field, err, errlen);
}

/* ---- evaluation records ---- */

int sb_optimizer_eval_alloc(const sb_optimizer *o, sb_eval *ev)
{
    memset(ev, 0, sizeof *ev);
    size_t nd = o->nvars + o->nmetrics + o->ncons;
    size_t bytes = nd * sizeof(double) + (o->nmetrics + 1) * sizeof(int);
    char *mem = calloc(1, bytes);
    if (!mem) return SB_ERR_NOMEM;
    double *d = (double *)mem;
    ev->mem = mem;
    ev->x = d;
    ev->metrics = d + o->nvars;
    ev->margins = d + o->nvars + o->nmetrics;
    ev->reached = (int *)(void *)(d + nd);
    return SB_OK;
}

void sb_eval_release(sb_eval *ev)
{
    free(ev->mem);
    memset(ev, 0, sizeof *ev);
}

/* Calls the callback on a record whose arrays are allocated, after resetting its outputs. */
static int call_eval(const sb_optimizer *o, sb_eval *ev, char *err, size_t errlen)
{
    ev->objective = NAN;
    for (size_t i = 0; i < o->nmetrics; i++) {
        ev->metrics[i] = NAN;
        ev->reached[i] = 0;
    }
    for (size_t i = 0; i < o->ncons; i++)
        ev->margins[i] = NAN;
    ev->status = SB_EVAL_OK;
    ev->reason[0] = '\0';
    int st = o->fn(ev, o->ud);
    if (st < 0) {
        if (err && errlen && !err[0]) snprintf(err, errlen, "%s", ev->reason);
        return st;
    }
    if (!isfinite(ev->objective))
        return sb_fail(err, errlen, SB_ERR_SOLVER,
                       "evaluation %d of task %d returned a non-finite objective (the "
                       "evaluation must state a penalty)",
                       ev->index, ev->task);
    return SB_OK;
}

int sb_optimizer_eval_point(const sb_optimizer *o, int task, int index, const double *x,
                            sb_eval *ev, char *err, size_t errlen)
{
    if (!o->fn) return sb_fail(err, errlen, SB_ERR_INPUT, "no evaluation callback set");
    if (!ev->mem && sb_optimizer_eval_alloc(o, ev))
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    memcpy((double *)ev->mem, x, o->nvars * sizeof(double));
    ev->x = (const double *)ev->mem;
    ev->task = task;
    ev->index = index;
    return call_eval(o, ev, err, errlen);
}

double sb_optimizer_violation(const sb_optimizer *o, const sb_eval *ev)
{
    double v = 0;
    for (size_t i = 0; i < o->ncons; i++) {
        double g = ev->margins[i];
        if (isnan(g)) continue;
        double s = -g / o->con_scale[i];
        if (s > v) v = s;
    }
    return v;
}

int sb_optimizer_feasible(const sb_optimizer *o, const sb_eval *ev)
{
    return ev->status == SB_EVAL_OK && sb_optimizer_violation(o, ev) <= o->con_tol;
}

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
    ev->task = o->task_base + c->k;
    ev->index = (int)s->n;
    int st = call_eval(o, ev, c->err, c->errlen);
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
    if (k == 0) {
        for (size_t i = 0; i < o->nvars; i++)
            u[i] = (o->x0[i] - o->lb[i]) / (o->ub[i] - o->lb[i]);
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
    free_start(s);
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

/* ---- results ---- */

size_t sb_optimizer_nvars(const sb_optimizer *o)
{
    return o->nvars;
}
size_t sb_optimizer_nmetrics(const sb_optimizer *o)
{
    return o->nmetrics;
}
size_t sb_optimizer_ncons(const sb_optimizer *o)
{
    return o->ncons;
}
const char *sb_optimizer_var_name(const sb_optimizer *o, size_t i)
{
    return i < o->nvars && o->var_names[i] ? o->var_names[i] : "";
}
const char *sb_optimizer_metric_name(const sb_optimizer *o, size_t i)
{
    return i < o->nmetrics && o->metric_names[i] ? o->metric_names[i] : "";
}
const char *sb_optimizer_con_name(const sb_optimizer *o, size_t i)
{
    return i < o->ncons && o->con_names[i] ? o->con_names[i] : "";
}
int sb_optimizer_starts(const sb_optimizer *o)
{
    return o->starts;
}
unsigned long sb_optimizer_seed(const sb_optimizer *o)
{
    return o->seed;
}
const char *sb_optimizer_algorithm_desc(const sb_optimizer *o)
{
    return o->desc;
}
const char *sb_optimizer_algorithm_note(const sb_optimizer *o)
{
    return o->note;
}
int sb_optimizer_wrapped(const sb_optimizer *o)
{
    return o->wrapped;
}
size_t sb_optimizer_nrecords(const sb_optimizer *o, int k)
{
    return k >= 0 && k < o->starts ? o->st[k].n : 0;
}
const sb_eval *sb_optimizer_record(const sb_optimizer *o, int k, size_t i)
{
    return k >= 0 && k < o->starts && i < o->st[k].n ? &o->st[k].recs[i] : NULL;
}
const char *sb_optimizer_result_name(int result)
{
    return result ? nlopt_result_to_string((nlopt_result)result) : NULL;
}

int sb_optimizer_start_result(const sb_optimizer *o, int k)
{
    return k >= 0 && k < o->starts ? o->st[k].result : 0;
}
int sb_optimizer_interrupted(const sb_optimizer *o)
{
    for (int k = 0; k < o->starts; k++)
        if (o->st[k].interrupted) return 1;
    return 0;
}
const sb_eval *sb_optimizer_best(const sb_optimizer *o, int *start, int *feasible,
                                 double *max_violation)
{
    if (o->best_start < 0) return NULL;
    if (start) *start = o->best_start;
    if (feasible) *feasible = o->best_feasible;
    if (max_violation) *max_violation = o->best_viol;
    return &o->st[o->best_start].recs[o->best_idx];
}
const sb_eval *sb_optimizer_final(const sb_optimizer *o)
{
    return o->has_final ? &o->final : NULL;
}
void sb_optimizer_counts(const sb_optimizer *o, size_t *evaluations, size_t *failures,
                         size_t *infeasible)
{
    size_t n = 0, f = 0, in = 0;
    for (int k = 0; k < o->starts; k++)
        for (size_t i = 0; i < o->st[k].n; i++) {
            n++;
            if (o->st[k].recs[i].status == SB_EVAL_FAILURE) f++;
            if (o->st[k].recs[i].status == SB_EVAL_INFEASIBLE) in++;
        }
    if (evaluations) *evaluations = n;
    if (failures) *failures = f;
    if (infeasible) *infeasible = in;
}
