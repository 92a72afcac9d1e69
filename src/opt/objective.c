/* objective.c: the evaluation of one design point (see objective.h): the design at x, its
 * margins (the mass bounds and the geometric margins of geometry.h), the kernel run through
 * the metric runner in each case, the response constraints' margins, and the weighted sum of
 * the terms (combined over the cases) with the penalties. The design of each case is checked
 * once (sb_design_validate) before any runs, and its run told so (sb_run_opts.validated): one
 * check a run, not one here and another in the kernel. The objective file is read by
 * objective_file.c and objective_sections.c, the accessors are objective_access.c's. Depends
 * on objective_impl.h, design.h, geometry.h (the margins and the petal's mass), kernel.h
 * (sb_run_metrics). */
#include "sabot/objective.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "opt/objective_impl.h"
#include "sabot/geometry.h"
#include "sabot/kernel.h"

/* ---- evaluation ---- */

int sb_objective_design_at(const sb_objective *o, const double *x, sb_design *d, char *err,
                           size_t errlen)
{
    *d = o->base;
    for (size_t i = 0; i < o->nvars; i++) {
        char e2[512];
        if (sb_design_set_number(d, o->keys[i], x[i], e2, sizeof e2))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s = %.17g: %s", o->keys[i], x[i], e2);
    }
    return SB_OK;
}

/* The objective's margins of d from its geometric margins ms (sb_petal_margins) and the petal
 * mass m (NAN: not known). Returns 1 when the point is geometrically feasible: every margin of
 * ms met (the design can be built: the test sb_petal_build and sb_design_validate apply) and
 * the cavity's wall at least min_wall_mm thick (the objective's own requirement). */
static int fill_margins(const sb_objective *o, const sb_margins *ms, double m, double *margins)
{
    int geo_ok = ms->first_unmet < 0;
    for (size_t i = 0; i < o->ncons; i++) {
        const con_def *c = &o->cons[i];
        double v = NAN;
        switch (c->kind) {
        case CON_PETAL_MIN:
            v = m - c->bound;
            break;
        case CON_PETAL_MAX:
            v = c->bound - m;
            break;
        case CON_SABOT_MIN:
            v = o->petals * m - c->bound;
            break;
        case CON_SABOT_MAX:
            v = c->bound - o->petals * m;
            break;
        case CON_GEOMETRIC:
            v = ms->m[c->margin].value;
            if (c->margin == SB_MARGIN_CAVITY_WALL) {
                /* the wall left above the cavity: R_b - r_p - h - min_wall */
                v -= o->min_wall;
                if (!(v >= -ms->tol)) geo_ok = 0;
            }
            break;
        case CON_RESPONSE: /* from the run's metrics (fill_responses) */
            break;
        }
        margins[i] = v;
    }
    return geo_ok;
}

/* 1 when registered margin i is not met (geometric margins only). */
static int con_unmet(const sb_objective *o, const sb_margins *ms, const double *margins, size_t i)
{
    const con_def *c = &o->cons[i];
    if (!c->geometric) return 0;
    if (!ms->m[c->margin].met) return 1;
    return c->margin == SB_MARGIN_CAVITY_WALL && !(margins[i] >= -ms->tol);
}

/* The petal mass without running the kernel: the section's when it can be built (the one
 * petal build of the evaluation), else the stated mass (explicit, then petal_mass), else NAN. */
static double petal_mass_of(const sb_design *d, const sb_margins *ms)
{
    if (ms->first_unmet < 0) {
        sb_petal p;
        char e2[256];
        if (sb_petal_build(d, &p, e2, sizeof e2) == SB_OK) return p.mp.mass;
    }
    if (d->mass.has_explicit) return d->mass.mass;
    if (d->mass.petal_mass > 0) return d->mass.petal_mass;
    return NAN;
}

int sb_objective_margins(const sb_objective *o, const sb_design *d, double *margins,
                         double *petal_mass)
{
    sb_margins ms;
    sb_petal_margins(d, &ms);
    double m = petal_mass_of(d, &ms);
    if (petal_mass) *petal_mass = m;
    return fill_margins(o, &ms, m, margins);
}

int sb_objective_default_runner(const sb_design *d, const sb_run_opts *opts,
                                const char *const *names, size_t n, double *values, int *reached,
                                char *err, size_t errlen, void *user_data)
{
    (void)user_data;
    sb_result res;
    memset(&res, 0, sizeof res);
    int st = sb_run_with(d, opts, &res, err, errlen);
    if (st == SB_OK) {
        for (size_t i = 0; i < n; i++) {
            double v = NAN;
            int r = 0;
            if (sb_result_metric(&res, names[i], &v, &r) != SB_OK) {
                v = NAN;
                r = 0;
            }
            values[i] = v;
            reached[i] = r;
        }
    }
    sb_result_free(&res);
    return st;
}

/* Records an infeasible point: the penalty and why (the kernel is not run). */
static void set_infeasible(const sb_objective *o, sb_eval *ev, const char *why)
{
    ev->status = SB_EVAL_INFEASIBLE;
    ev->objective = o->pen_infeasible;
    snprintf(ev->reason, sizeof ev->reason, "%s", why);
}

/* Records a point whose geometric margins are not met (fill_margins returned 0): the margins
 * with the petal's mass, the penalty, and why: the worst registered margin not met, or, for
 * one the file does not list, the validator's words. */
static void set_geometric_infeasible(const sb_objective *o, const sb_design *d,
                                     const sb_margins *ms, sb_eval *ev)
{
    char e2[SB_REASON_MAX];
    size_t worst = o->ncons;
    for (size_t i = 0; i < o->ncons; i++) {
        if (!con_unmet(o, ms, ev->margins, i)) continue;
        if (worst == o->ncons || isnan(ev->margins[i]) || ev->margins[i] < ev->margins[worst])
            worst = i;
        if (isnan(ev->margins[i])) break;
    }
    fill_margins(o, ms, petal_mass_of(d, ms), ev->margins);
    if (worst < o->ncons) {
        const con_def *c = &o->cons[worst];
        int zero = c->geometric && ms->m[c->margin].strict && ev->margins[worst] >= 0;
        snprintf(e2, sizeof e2, "geometric margin %s = %.6g %s (kernel not run)", c->name,
                 ev->margins[worst], zero ? "<= 0" : "< 0");
        set_infeasible(o, ev, e2);
        return;
    }
    char e3[SB_REASON_MAX - 64];
    if (sb_design_validate(d, e3, sizeof e3) == SB_OK) {
        sb_margin_message(d, ms, (sb_margin_id)ms->first_unmet, e3, sizeof e3);
        snprintf(e2, sizeof e2, "invalid design (kernel not run): %s: %.400s",
                 ms->m[ms->first_unmet].key, e3);
    } else {
        snprintf(e2, sizeof e2, "invalid design (kernel not run): %.440s", e3);
    }
    set_infeasible(o, ev, e2);
}

/* The design of case c at the point's design d: the case's settings on top of it. */
static int case_design(const sb_objective *o, size_t c, const sb_design *d, sb_design *dc,
                       char *err, size_t errlen)
{
    *dc = *d;
    return sbi_obj_apply_case(o, c, dc, err, errlen);
}

/* The evaluation's one check of what it runs (sb_design_validate: the key table's ranges, the
 * geometric margins, the relations): the design of every case, before any runs (with one case
 * that sets nothing, the point's design itself). A case whose settings do not apply is left
 * to run_cases, which reports it. SB_OK, or the first failure with its message. */
static int validate_cases(const sb_objective *o, const sb_design *d, char *err, size_t errlen)
{
    for (size_t c = 0; c < o->ncases; c++) {
        sb_design dc;
        char e2[SB_REASON_MAX];
        if (case_design(o, c, d, &dc, e2, sizeof e2) != SB_OK) continue;
        int st = sb_design_validate(&dc, err, errlen);
        if (st != SB_OK) return st;
    }
    return SB_OK;
}

/* The kernel's metrics of the design d in every case, case c into metrics + c nbase, each
 * case's design checked by validate_cases (so the kernel does not check it again), then the
 * discard outputs and robust statistics the file names (objective_metrics.c). A failure names
 * its case when there are several. keep: the robust sample of case 0 when its design is d
 * (sbi_obj_case_extras; the robust term takes it). */
static int run_cases(const sb_objective *o, const sb_design *d, double *metrics, int *reached,
                     sb_uq_table *keep, char *err, size_t errlen)
{
    for (size_t c = 0; c < o->ncases; c++) {
        sb_design dc;
        char e2[SB_REASON_MAX - 64] = "";
        int st = case_design(o, c, d, &dc, e2, sizeof e2);
        /* the kernel's run options reach it through the runner's own argument */
        sb_run_opts ro = {.stop = o->stop, .metrics_only = 1, .validated = 1};
        if (!st)
            st = o->runner(&dc, &ro, o->base_names, o->nkernel, metrics + c * o->nbase,
                           reached + c * o->nbase, e2, sizeof e2, o->runner_ud);
        if (!st && o->nextra)
            st = sbi_obj_case_extras(o, &dc, metrics + c * o->nbase, reached + c * o->nbase,
                                     o->ncases == 1 && o->cases[0].nset == 0 ? keep : NULL, e2,
                                     sizeof e2);
        if (st) {
            if (o->ncases > 1)
                snprintf(err, errlen, "case %s: %s", o->cases[c].name, e2);
            else
                snprintf(err, errlen, "%s", e2);
            return st;
        }
    }
    return SB_OK;
}

/* A metric of case c as a constraint or term counts it: its value, or the stated value when
 * the kernel reports it not reached (NAN when neither). */
static double counted(const sb_objective *o, size_t c, int m, const double *metrics,
                      const int *reached, int has_nr, double nr)
{
    size_t k = c * o->nbase + (size_t)m;
    if (reached[k]) return metrics[k];
    return has_nr ? nr : NAN;
}

/* The margins of the response constraints from the run's metrics. */
static void fill_responses(const sb_objective *o, const double *metrics, const int *reached,
                           double *margins)
{
    for (size_t i = 0; i < o->ncons; i++) {
        const con_def *c = &o->cons[i];
        if (c->kind != CON_RESPONSE) continue;
        double v = counted(o, (size_t)c->cas, c->metric, metrics, reached, c->has_nr, c->nr);
        margins[i] = c->upper ? c->bound - v : v - c->bound;
    }
}

/* The rest of an evaluation once the cases ran (st, why e2): the margins, the objective and
 * the robust term (from sample when it holds rows, else drawn at d). */
static int finish(const sb_objective *o, const sb_design *d, const sb_margins *ms, int st,
                  const char *e2, const sb_uq_table *sample, sb_eval *ev)
{
    /* a run the stop flag ended is no result: nothing is recorded, the caller stops */
    if (st == SB_ERR_INTERRUPTED)
        return sb_fail(ev->reason, sizeof ev->reason, SB_ERR_INTERRUPTED, "%s", e2);
    /* the mass margins: the kernel's own mass when it ran (it built the section), so the
     * evaluation builds the petal once; another runner's, or a failed run: built here */
    double m = NAN;
    int im = sbi_obj_base_index(o, "mass_kg");
    if (st == SB_OK && o->runner_is_kernel && im >= 0 && ev->reached[im]) m = ev->metrics[im];
    if (!isfinite(m)) m = petal_mass_of(d, ms);
    fill_margins(o, ms, m, ev->margins);
    if (st) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = o->pen_failure;
        snprintf(ev->reason, sizeof ev->reason, "%s: %.480s", sb_status_name(st),
                 e2[0] ? e2 : "no reason given");
        return SB_OK;
    }
    fill_responses(o, ev->metrics, ev->reached, ev->margins);
    double f = 0;
    if (sb_objective_value(o, ev->metrics, ev->reached, &f, ev->reason, sizeof ev->reason)) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = o->pen_failure;
        return SB_OK;
    }
    double term = 0, stat = 0;
    if (o->robust && sample->nrows)
        st = sbi_obj_robust_term(o, sample, &term, &stat, ev->reason, sizeof ev->reason);
    else if (o->robust)
        st = sbi_obj_robust_value(o, d, &term, &stat, ev->reason, sizeof ev->reason);
    if (st == SB_ERR_INTERRUPTED) return st; /* as a stopped kernel run above */
    if (st) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = o->pen_failure;
        return SB_OK;
    }
    ev->status = SB_EVAL_OK;
    ev->objective = f + term;
    return SB_OK;
}

int sb_objective_evaluate(sb_eval *ev, void *user_data)
{
    const sb_objective *o = user_data;
    sb_design d;
    char e2[SB_REASON_MAX];
    ev->reason[0] = '\0';
    for (size_t i = 0; i < o->nmetrics; i++) {
        ev->metrics[i] = NAN;
        ev->reached[i] = 0;
    }
    if (sb_objective_design_at(o, ev->x, &d, e2, sizeof e2)) {
        for (size_t i = 0; i < o->ncons; i++)
            ev->margins[i] = NAN;
        set_infeasible(o, ev, e2);
        return SB_OK;
    }
    sb_margins ms;
    sb_petal_margins(&d, &ms);
    if (!fill_margins(o, &ms, NAN, ev->margins)) {
        set_geometric_infeasible(o, &d, &ms, ev);
        return SB_OK;
    }
    if (validate_cases(o, &d, e2, sizeof e2)) {
        fill_margins(o, &ms, petal_mass_of(&d, &ms), ev->margins);
        char why[SB_REASON_MAX];
        snprintf(why, sizeof why, "invalid design (kernel not run): %.440s", e2);
        set_infeasible(o, ev, why);
        return SB_OK;
    }
    e2[0] = '\0';
    sb_uq_table sample; /* the robust sample of the point's design, when the metrics drew it */
    memset(&sample, 0, sizeof sample);
    int st = run_cases(o, &d, ev->metrics, ev->reached, &sample, e2, sizeof e2);
    st = finish(o, &d, &ms, st, e2, &sample, ev);
    sb_uq_table_free(&sample);
    return st;
}

int sb_objective_metric_value(const sb_objective *o, const char *metric, const double *metrics,
                              const int *reached, double *v)
{
    int m = sb_objective_metric_index(o, metric);
    if (m < 0 || isnan(metrics[m])) return SB_ERR_INPUT;
    if (reached[m]) {
        *v = metrics[m];
        return SB_OK;
    }
    double scale, nr;
    int has_nr = 0;
    if (!sb_objective_term_for(o, metric, &scale, &has_nr, &nr) || !has_nr) return SB_ERR_INPUT;
    *v = nr;
    return SB_OK;
}

/* The weighted sum of the terms in case c. */
static int case_value(const sb_objective *o, size_t c, const double *metrics, const int *reached,
                      double *f, char *why, size_t whylen)
{
    double sum = 0;
    for (size_t i = 0; i < o->nterms; i++) {
        const term_def *t = &o->terms[i];
        size_t k = c * o->nbase + (size_t)t->metric;
        if (!reached[k] && !t->has_nr)
            return sb_fail(why, whylen, SB_ERR_SOLVER,
                           "metric %s not reached and the objective states no if_not_reached",
                           o->mnames[k]);
        double v = counted(o, c, t->metric, metrics, reached, t->has_nr, t->nr);
        if (!isfinite(v))
            return sb_fail(why, whylen, SB_ERR_SOLVER, "metric %s is not finite", o->mnames[k]);
        sum += t->weight * v / t->scale;
    }
    *f = sum;
    return SB_OK;
}

int sb_objective_value(const sb_objective *o, const double *metrics, const int *reached, double *f,
                       char *why, size_t whylen)
{
    double total = 0, worst = -INFINITY;
    for (size_t c = 0; c < o->ncases; c++) {
        double fc = 0;
        int st = case_value(o, c, metrics, reached, &fc, why, whylen);
        if (st) return st;
        total += fc;
        worst = fmax(worst, fc);
    }
    *f = o->combine == COMBINE_WORST ? worst : total / (double)o->ncases;
    return SB_OK;
}

int sb_objective_require_terms(const sb_objective *o, const char *const *metrics, const char *why,
                               char *err, size_t errlen)
{
    for (size_t i = 0; metrics[i]; i++) {
        double scale, nr;
        int has_nr;
        if (!sb_objective_term_for(o, metrics[i], &scale, &has_nr, &nr))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s:%d:%d: error: objective: %s needs the term %s (its scale%s; "
                           "weight 0 keeps it out of the weighted sum) (allowed: add "
                           "'%s: {weight: 0, scale: ...%s}')",
                           o->path, o->obj_line, o->obj_col, why, metrics[i],
                           sbi_obj_metric_reachable(metrics[i]) ? " and if_not_reached" : "",
                           metrics[i],
                           sbi_obj_metric_reachable(metrics[i]) ? ", if_not_reached: ..." : "");
    }
    return SB_OK;
}
