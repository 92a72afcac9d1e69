/* summary.c: DIR/summary.json of a study over an objective file (campaign.h lists its
 * fields): its kind's part (ops->summary, built from the parts here: the fields every summary
 * has, the best point, the counts), then the diagnostics (diagnostics.c) and the
 * sensitivities (strategy.c); its text is kept for sb_study_result.
 * Depends on campaign_impl.h, study_kind.h (tables, results, strategy), optimizer.h,
 * objective.h, jansson. */
#include "campaign/campaign_impl.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"

json_t *sbi_json_num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

json_t *sbi_json_vars(const sb_optimizer *shape, const double *x)
{
    json_t *o = json_object();
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        json_object_set_new(o, sb_optimizer_var_name(shape, i), json_real(x[i]));
    return o;
}

json_t *sbi_json_metrics(const sb_optimizer *shape, const sb_eval *ev, json_t **not_reached)
{
    json_t *o = json_object();
    if (not_reached) *not_reached = json_array();
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++) {
        const char *m = sb_optimizer_metric_name(shape, i);
        int nr = !isnan(ev->metrics[i]) && !ev->reached[i];
        json_object_set_new(o, m, nr ? json_null() : sbi_json_num(ev->metrics[i]));
        if (nr && not_reached) json_array_append_new(*not_reached, json_string(m));
    }
    return o;
}

static json_t *margins_json(const sb_optimizer *shape, const sb_eval *ev)
{
    json_t *o = json_object();
    for (size_t i = 0; i < sb_optimizer_ncons(shape); i++)
        json_object_set_new(o, sb_optimizer_con_name(shape, i), sbi_json_num(ev->margins[i]));
    return o;
}

/* The diagnostics of diagnostics.c: bounds, active constraints, flatness, fractions, NLopt's
 * result in words. */
static json_t *diagnostics_json(const study *s)
{
    const diag *g = &s->dg;
    const sb_study_result *r = &s->res;
    const sb_eval *ev = s->best_rec ? s->best_rec : s->best_ev;
    json_t *b = json_array(), *a = json_array(), *fs = json_array();
    for (size_t i = 0; ev && i < g->nbound; i++) {
        size_t v = (size_t)g->bound_var[i];
        double lo, hi;
        sb_optimizer_var_bounds(s->shape, v, &lo, &hi);
        json_array_append_new(b, json_pack("{s:s, s:s, s:f, s:f}", "variable", r->at_bound_vars[i],
                                           "bound", r->at_bound_sides[i], "value", ev->x[v],
                                           "bound_value", g->bound_upper[i] ? hi : lo));
    }
    int mass = 0;
    for (size_t i = 0; ev && i < g->nactive; i++) {
        size_t c = (size_t)g->active_con[i];
        double scale = sbi_study_con_scale(s, c);
        mass |= !strcmp(r->active_kinds[i], "mass");
        json_array_append_new(a, json_pack("{s:s, s:s, s:f, s:f}", "constraint",
                                           r->active_constraints[i], "kind", r->active_kinds[i],
                                           "margin", ev->margins[c], "scaled_margin",
                                           ev->margins[c] / scale));
    }
    for (int k = 0; s->opt && k < sb_optimizer_starts(s->opt) && k < 1024; k++)
        if (g->flat_start[k]) json_array_append_new(fs, json_integer(k));
    json_t *j = json_object();
    json_object_set_new(j, "variables_at_bounds", b);
    json_object_set_new(j, "active_constraints", a);
    json_object_set_new(j, "mass_constraint_active", json_boolean(mass));
    json_object_set_new(j, "flat", json_boolean(g->flat));
    json_object_set_new(j, "flat_starts", fs);
    json_object_set_new(j, "successful_evaluations", json_integer((json_int_t)g->nok));
    json_object_set_new(j, "objective_range",
                        g->nok ? json_pack("[f, f]", g->fmin, g->fmax) : json_null());
    json_object_set_new(j, "failed_fraction", json_real(g->failed_fraction));
    json_object_set_new(j, "infeasible_fraction", json_real(g->infeasible_fraction));
    json_object_set_new(j, "best_from", json_string(g->best_from));
    json_object_set_new(j, "nlopt_result_explained", json_string(g->explanation));
    return j;
}

/* The sensitivities at the best point (sensitivity.csv has them as a table). */
static json_t *sensitivity_json(const study *s)
{
    const sens_plan *p = &s->sens;
    json_t *vars = json_array();
    for (size_t v = 0; v < p->nvars; v++) {
        json_t *d = json_object();
        for (size_t q = 0; q < sbi_strategy_nquantities(s); q++) {
            char name[256];
            json_object_set_new(d, sbi_strategy_quantity_name(s, q, name, sizeof name),
                                sbi_json_num(sbi_strategy_derivative(s, v, q)));
        }
        json_array_append_new(vars, json_pack("{s:s, s:f, s:f, s:s, s:o}", "variable",
                                              sb_optimizer_var_name(p->shape, v), "value",
                                              p->at->x[v], "step", p->step[v], "scheme",
                                              sbi_sens_scheme_name(sbi_strategy_scheme(s, v)),
                                              "derivatives", d));
    }
    return json_pack("{s:f, s:s, s:o}", "step_fraction",
                     sb_objective_method(s->obj)->sensitivity_step, "table", "sensitivity.csv",
                     "variables", vars);
}

/* Fields every summary has. */
json_t *sbi_summary_common(const study *s, const sb_optimizer *algo_of)
{
    const sb_study_result *res = &s->res;
    const sb_method *m = sb_objective_method(s->obj);
    json_t *j = json_object();
    json_object_set_new(j, "study", json_string(s->name));
    json_object_set_new(j, "kind", json_string(sb_study_kind_name(s->kind)));
    json_object_set_new(j, "objective_file", json_string(s->obj_path));
    json_object_set_new(j, "base_design", json_string(res->base_design));
    if (algo_of) {
        json_object_set_new(j, "algorithm", json_string(res->algorithm));
        json_object_set_new(j, "algorithm_note", json_string(res->algorithm_note));
        json_object_set_new(j, "wrapped_in_auglag", json_boolean(sb_optimizer_wrapped(algo_of)));
        const char *ra = sb_optimizer_refine_desc(algo_of);
        json_object_set_new(j, "refine_algorithm", ra ? json_string(ra) : json_null());
    }
    json_object_set_new(j, "strategy", json_string(res->strategy ? res->strategy : ""));
    if (sbi_study_uses_sample(s))
        json_object_set_new(j, "sample_points", json_integer((json_int_t)s->npts));
    if (sbi_study_uses_sample(s)) json_object_set_new(j, "polish", json_integer(s->polish));
    json_object_set_new(j, "seed", json_integer(s->seed >= 0 ? s->seed : (long)m->seed));
    json_object_set_new(j, "status", json_string(sbi_study_status(s)));
    json_object_set_new(j, "wall_time_s", json_real(res->wall_time_s));
    json_object_set_new(j, "elapsed_s", json_real(res->elapsed_s));
    json_object_set_new(j, "interrupted", json_boolean(s->interrupted));
    json_object_set_new(j, "coefficients",
                        json_pack("{s:o, s:o, s:o}", "C_D", sbi_json_num(res->coeffs[0]), "C_L",
                                  sbi_json_num(res->coeffs[1]), "C_M",
                                  sbi_json_num(res->coeffs[2])));

    if (s->failed) json_object_set_new(j, "error", json_string(s->message));
    if (s->has_base) {
        json_object_set_new(j, "baseline_objective", json_real(s->base.objective));
        json_object_set_new(j, "baseline_status", json_string(sb_eval_status_name(s->base.status)));
        json_object_set_new(j, "baseline_metrics", sbi_json_metrics(s->ev_opt, &s->base, NULL));
    } else {
        json_object_set_new(j, "baseline_objective", json_null());
    }
    return j;
}

/* The best point of an optimisation or a parameter study. */
void sbi_summary_best(json_t *j, const study *s)
{
    const sb_eval *best = s->best_ev;
    if (!best) {
        json_object_set_new(j, "best", json_object());
        json_object_set_new(j, "objective", json_null());
        json_object_set_new(j, "feasible", json_false());
        return;
    }
    json_t *nr = NULL;
    json_object_set_new(j, "best", sbi_json_vars(s->shape, best->x));
    json_object_set_new(j, "best_eval", json_integer(s->best_id));
    json_object_set_new(j, "objective", json_real(best->objective));
    json_object_set_new(j, "best_status", json_string(sb_eval_status_name(best->status)));
    json_object_set_new(j, "metrics", sbi_json_metrics(s->shape, best, &nr));
    json_object_set_new(j, "metrics_not_reached", nr);
    json_object_set_new(j, "constraints", margins_json(s->shape, best));
    json_object_set_new(j, "max_constraint_violation", json_real(s->res.max_constraint_violation));
    json_object_set_new(j, "feasible", json_boolean(s->res.feasible));
    json_object_set_new(j, "best_design", json_string("best.yaml"));
}

json_t *sbi_json_nlopt_name(int result)
{
    return result ? json_string(sb_optimizer_result_name(result)) : json_null();
}

void sbi_summary_counts(json_t *j, const sb_study_result *res)
{
    json_object_set_new(j, "evaluations", json_integer((json_int_t)res->evaluations));
    json_object_set_new(j, "failures", json_integer((json_int_t)res->failures));
    json_object_set_new(j, "infeasible_points", json_integer((json_int_t)res->infeasible_points));
}

int sbi_write_summary(study *s, const char *dir, char *err, size_t errlen)
{
    json_t *j = s->ops->summary(s);
    /* last, after the best point and the counts (a reader of the first "objective" gets it) */
    json_object_set_new(j, "diagnostics", diagnostics_json(s));
    json_object_set_new(j, "sensitivity", s->has_sens ? sensitivity_json(s) : json_null());
    char *text = j ? json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(j);
    if (!text) return sb_fail(err, errlen, SB_ERR_NOMEM, "summary.json: out of memory");
    s->summary_text = text;
    s->res.summary_json = text;
    s->has_res = 1;
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "summary.json", err, errlen);
    if (st) return st;
    fputs(text, af.f);
    fputc('\n', af.f);
    return sbi_camp_close_out(&af, err, errlen);
}
