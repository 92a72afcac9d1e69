/* objective_access.c: an objective's accessors (see objective.h: names, variables, metrics,
 * cases, terms, penalties, constraints, method, texts, the runner) and the variables a
 * parameter study sets in place of the file's (sb_objective_set_variables).
 * Depends on objective_impl.h, design.h. */
#include "sabot/objective.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "opt/objective_impl.h"

const char *sb_eval_status_name(sb_eval_status s)
{
    switch (s) {
    case SB_EVAL_OK:
        return "ok";
    case SB_EVAL_INFEASIBLE:
        return "infeasible";
    case SB_EVAL_FAILURE:
        return "kernel-failure";
    }
    return "?";
}

/* ---- accessors ---- */

const char *sb_objective_name(const sb_objective *o)
{
    return o->name;
}
const char *sb_objective_path(const sb_objective *o)
{
    return o->path;
}
const char *sb_objective_base_path(const sb_objective *o)
{
    return o->base_path;
}
const sb_design *sb_objective_base(const sb_objective *o)
{
    return &o->base;
}
size_t sb_objective_nvars(const sb_objective *o)
{
    return o->nvars;
}
const char *sb_objective_var_key(const sb_objective *o, size_t i)
{
    return i < o->nvars ? o->keys[i] : "";
}
void sb_objective_var_bounds(const sb_objective *o, size_t i, double *lower, double *upper,
                             double *initial)
{
    assert(i < o->nvars);
    if (lower) *lower = o->lo[i];
    if (upper) *upper = o->hi[i];
    if (initial) *initial = o->init[i];
}
void sb_objective_base_x(const sb_objective *o, double *x)
{
    for (size_t i = 0; i < o->nvars; i++)
        if (sb_design_get_number(&o->base, o->keys[i], &x[i])) x[i] = NAN;
}
size_t sb_objective_nmetrics(const sb_objective *o)
{
    return o->nmetrics;
}
const char *sb_objective_metric_name(const sb_objective *o, size_t i)
{
    return i < o->nmetrics ? o->mnames[i] : "";
}
int sb_objective_metric_index(const sb_objective *o, const char *name)
{
    for (size_t i = 0; i < o->nmetrics; i++)
        if (!strcmp(o->mnames[i], name)) return (int)i;
    return -1;
}
int sbi_obj_base_index(const sb_objective *o, const char *name)
{
    for (size_t i = 0; i < o->nbase; i++)
        if (!strcmp(o->base_names[i], name)) return (int)i;
    return -1;
}
size_t sb_objective_ncases(const sb_objective *o)
{
    return o->ncases;
}
const char *sb_objective_case_name(const sb_objective *o, size_t c)
{
    return c < o->ncases ? o->cases[c].name : "";
}
size_t sb_objective_nterms(const sb_objective *o)
{
    return o->nterms;
}
void sb_objective_term(const sb_objective *o, size_t i, int *metric, double *weight, double *scale,
                       int *has_not_reached, double *not_reached)
{
    assert(i < o->nterms);
    const term_def *t = &o->terms[i];
    if (metric) *metric = t->metric;
    if (weight) *weight = t->weight;
    if (scale) *scale = t->scale;
    if (has_not_reached) *has_not_reached = t->has_nr;
    if (not_reached) *not_reached = t->nr;
}
int sb_objective_term_for(const sb_objective *o, const char *metric, double *scale,
                          int *has_not_reached, double *not_reached)
{
    int m = sbi_obj_base_index(o, metric);
    for (size_t i = 0; m >= 0 && i < o->nterms; i++)
        if (o->terms[i].metric == m) {
            sb_objective_term(o, i, NULL, NULL, scale, has_not_reached, not_reached);
            return 1;
        }
    return 0;
}
double sb_objective_penalty_infeasible(const sb_objective *o)
{
    return o->pen_infeasible;
}
double sb_objective_penalty_failure(const sb_objective *o)
{
    return o->pen_failure;
}
size_t sb_objective_ncons(const sb_objective *o)
{
    return o->ncons;
}
const char *sb_objective_con_name(const sb_objective *o, size_t i)
{
    return i < o->ncons ? o->cons[i].name : "";
}
double sb_objective_con_scale(const sb_objective *o, size_t i)
{
    return i < o->ncons ? o->cons[i].scale : 1;
}
const char *sb_objective_con_kind(const sb_objective *o, size_t i)
{
    if (i >= o->ncons) return "";
    switch (o->cons[i].kind) {
    case CON_GEOMETRIC:
        return "geometric";
    case CON_RESPONSE:
        return "response";
    default:
        return "mass";
    }
}
double sb_objective_con_tol(const sb_objective *o)
{
    return o->con_tol;
}
const sb_method *sb_objective_method(const sb_objective *o)
{
    return &o->method;
}
sb_method *sb_objective_method_mut(sb_objective *o)
{
    return &o->method;
}
const char *sb_objective_text(const sb_objective *o)
{
    return o->text;
}
const char *sb_objective_base_text(const sb_objective *o)
{
    return o->base_text ? o->base_text : "";
}
void sb_objective_set_runner(sb_objective *o, sb_metric_runner fn, void *user_data)
{
    o->runner = fn ? fn : sb_objective_default_runner;
    o->runner_is_kernel = o->runner == sb_objective_default_runner;
    o->runner_ud = user_data;
}
void sb_objective_set_stop(sb_objective *o, const atomic_int *stop)
{
    o->stop = stop;
    sbi_obj_robust_set_stop(o, stop);
}

int sb_objective_set_variables(sb_objective *obj, size_t n, const char *const *keys,
                               const double *lower, const double *upper, char *err, size_t errlen)
{
    if (n == 0 || n > OBJ_MAX_VARS)
        return sb_fail(err, errlen, SB_ERR_INPUT, "%zu variables (allowed: 1 .. %d)", n,
                       OBJ_MAX_VARS);
    for (size_t i = 0; i < n; i++) {
        double b;
        if (sb_design_get_number(&obj->base, keys[i], &b))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a numeric design parameter",
                           keys[i]);
        if (!(upper[i] > lower[i]))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: upper %g is not above lower %g (allowed: lower < upper)", keys[i],
                           upper[i], lower[i]);
        snprintf(obj->keys[i], KEY_MAX, "%s", keys[i]);
        obj->lo[i] = lower[i];
        obj->hi[i] = upper[i];
        obj->init[i] = b < lower[i] ? lower[i] : (b > upper[i] ? upper[i] : b);
    }
    obj->nvars = n;
    return SB_OK;
}
