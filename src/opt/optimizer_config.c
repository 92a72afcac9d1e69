/* optimizer_config.c: an optimizer's life and configuration (see optimizer.h): create and
 * free, the variables, metrics and constraints of the problem, the algorithm (wrapped in
 * AUGLAG when it cannot take the constraints itself), the stopping criteria, the starts, the
 * seed, the callback and the stop flag, and the check of the whole before a run. Depends on
 * optimizer_impl.h, optimizer.h (sb_algo_lookup, sb_algo_check). */
#include "sabot/optimizer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "opt/optimizer_impl.h"

#define DEFAULT_CON_TOL 1e-6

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
    o->task_stride = 1;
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

void sbi_opt_free_start(sb_start *s)
{
    for (size_t i = 0; i < s->n; i++)
        sb_eval_release(&s->recs[i]);
    free(s->recs);
    s->recs = NULL;
    s->n = s->cap = 0;
    s->result = s->result_main = 0;
    s->interrupted = 0;
}

/* The records and the start point of a start. */
static void free_start_all(sb_start *s)
{
    sbi_opt_free_start(s);
    free(s->x0);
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
        free_start_all(&o->st[k]);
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
    int has_local = a.uses_local || (local_name && *local_name);
    if (has_local) {
        const char *ln = (local_name && *local_name) ? local_name : SB_DEFAULT_LOCAL;
        st = sb_algo_local(name, &a, ln, &l, err, errlen);
        if (st) return st;
    }
    o->algo = a;
    o->local = l;
    o->has_local = has_local;
    o->alg_set = 1;
    o->wrapped = o->ncons > 0 && !a.constraints;
    const char *an = sbi_opt_algo_name(a.alg);
    const char *lnm = has_local ? sbi_opt_algo_name(l.alg) : NULL;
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

int sb_optimizer_set_refine(sb_optimizer *o, const char *name, int maxeval, char *err,
                            size_t errlen)
{
    o->has_refine = 0;
    if (!name || !*name) return SB_OK;
    sb_algo a;
    int st = sb_algo_lookup(name, &a, err, errlen);
    if (st) return st;
    if (a.global || a.uses_local)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "refine algorithm %s: a local algorithm refines (allowed: LN_COBYLA, "
                       "LN_BOBYQA, LN_SBPLX, ...)",
                       name);
    if (maxeval < 1)
        return sb_fail(err, errlen, SB_ERR_INPUT, "refine maxeval %d (allowed: >= 1)", maxeval);
    o->refine = a;
    o->refine_maxeval = maxeval;
    o->has_refine = 1;
    return SB_OK;
}

const char *sb_optimizer_refine_desc(const sb_optimizer *o)
{
    return o->has_refine ? sbi_opt_algo_name(o->refine.alg) : NULL;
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
        free_start_all(&o->st[k]);
    free(o->st);
    o->st = st;
    o->starts = starts;
    return SB_OK;
}

int sb_optimizer_set_start_point(sb_optimizer *o, int k, const double *x, char *err, size_t errlen)
{
    if (k < 0 || k >= o->starts)
        return sb_fail(err, errlen, SB_ERR_INPUT, "start %d out of range (0..%d)", k,
                       o->starts - 1);
    for (size_t i = 0; i < o->nvars; i++)
        if (!(x[i] >= o->lb[i] && x[i] <= o->ub[i]))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: start point %g lies outside the bounds (allowed: %g .. %g)",
                           o->var_names[i] ? o->var_names[i] : "?", x[i], o->lb[i], o->ub[i]);
    sb_start *s = &o->st[k];
    if (!s->x0 && !(s->x0 = malloc((o->nvars ? o->nvars : 1) * sizeof(double))))
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    memcpy(s->x0, x, o->nvars * sizeof(double));
    s->has_x0 = 1;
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

void sb_optimizer_set_task_base(sb_optimizer *o, int task_base, int stride)
{
    o->task_base = task_base;
    o->task_stride = stride > 0 ? stride : 1;
}

int sb_optimizer_check(const sb_optimizer *o, char *err, size_t errlen)
{
    if (!o->alg_set) return sb_fail(err, errlen, SB_ERR_INPUT, "no algorithm set");
    if (!o->fn) return sb_fail(err, errlen, SB_ERR_INPUT, "no evaluation callback set");
    const char *field = NULL;
    char local[64] = "";
    if (o->has_local) snprintf(local, sizeof local, "%s", sbi_opt_algo_name(o->local.alg));
    return sb_algo_check(sbi_opt_algo_name(o->algo.alg), local, o->maxeval, o->maxtime, o->xtol,
                         o->ftol, &field, err, errlen);
}
