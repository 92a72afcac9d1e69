/* optimizer_records.c: the evaluation records of an optimizer (see optimizer.h): their
 * arrays, one evaluation through the callback, the violation and feasibility of a record, and
 * the results read back after a run (names, records per start, the best and final records,
 * counts). Depends on optimizer_impl.h, optimizer.h, objective.h (sb_eval). */
#include "sabot/optimizer.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "opt/optimizer_impl.h"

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
int sbi_opt_call_eval(const sb_optimizer *o, sb_eval *ev, char *err, size_t errlen)
{
    assert(o->fn && ev->mem && ev->metrics && ev->reached);
    assert(o->ncons == 0 || ev->margins);
    ev->objective = NAN;
    for (size_t i = 0; i < o->nmetrics; i++) {
        ev->metrics[i] = NAN;
        ev->reached[i] = 0;
    }
    for (size_t i = 0; i < o->ncons; i++)
        ev->margins[i] = NAN;
    ev->status = SB_EVAL_OK;
    ev->time_s = 0;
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
    return sbi_opt_call_eval(o, ev, err, errlen);
}

double sb_optimizer_violation(const sb_optimizer *o, const sb_eval *ev)
{
    double v = 0;
    for (size_t i = 0; i < o->ncons; i++) {
        double g = ev->margins[i];
        if (isnan(g)) continue;
        assert(o->con_scale[i] > 0); /* sb_optimizer_set_constraint checks it */
        double s = -g / o->con_scale[i];
        if (s > v) v = s;
    }
    return v;
}

int sb_optimizer_feasible(const sb_optimizer *o, const sb_eval *ev)
{
    return ev->status == SB_EVAL_OK && sb_optimizer_violation(o, ev) <= o->con_tol;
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
void sb_optimizer_var_bounds(const sb_optimizer *o, size_t i, double *lower, double *upper)
{
    if (i >= o->nvars) return;
    if (lower) *lower = o->lb[i];
    if (upper) *upper = o->ub[i];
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

int sb_optimizer_start_result(const sb_optimizer *o, int k)
{
    return k >= 0 && k < o->starts ? o->st[k].result : 0;
}
int sb_optimizer_start_main_result(const sb_optimizer *o, int k)
{
    return k >= 0 && k < o->starts ? o->st[k].result_main : 0;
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
    assert(o->best_start < o->starts && o->best_idx >= 0 &&
           (size_t)o->best_idx < o->st[o->best_start].n);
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
