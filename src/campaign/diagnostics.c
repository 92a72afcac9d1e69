/* diagnostics.c: what an engineer should know about a study's answer before trusting it
 * (summary.json "diagnostics", the command line, campaign.csv):
 * - the variables of the best point at a bound (within BOUND_TOL, 1 %, of the range);
 * - the constraints active there (scaled margin below ACTIVE_TOL, or violated), the mass
 *   constraints first;
 * - a flat objective: every status-ok evaluation of the search (or of one start) gave the same
 *   objective (within FLAT_RTOL): the search learnt nothing, so its answer is not an optimum
 *   (the study's status is then `flat`, never `ok`);
 * - the failed and infeasible fractions of the search's evaluations;
 * - NLopt's result in words, and where the best point came from.
 * The search is the sample, the starts or polishes, the parameter points or the front's phases;
 * not the baseline, the re-evaluation or the sensitivity points.
 * Where the best point came from is the kind's to say (ops->best_from).
 * Depends on campaign_impl.h, study_kind.h (strategy), optimizer.h, objective.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"

#define BOUND_TOL 1e-2
#define ACTIVE_TOL 1e-3
#define FLAT_RTOL 1e-12

const char *sbi_nlopt_result_words(const char *name)
{
    static const struct {
        const char *name, *words;
    } w[] = {
        {"SUCCESS", "NLopt reports success without naming a criterion"},
        {"STOPVAL_REACHED", "the objective reached the stop value"},
        {"FTOL_REACHED",
         "the objective changed by less than ftol_rel from one step to the next: converged, or "
         "stalled where the objective does not change (see flat)"},
        {"XTOL_REACHED",
         "the steps in the variables fell below xtol_rel: the search closed in on a point (a "
         "local optimum, or a plateau where the objective does not change: see flat)"},
        {"MAXEVAL_REACHED",
         "the evaluation budget (maxeval) ran out before a tolerance was met: more evaluations "
         "may still improve the answer"},
        {"MAXTIME_REACHED", "the time budget (maxtime_s) ran out before a tolerance was met"},
        {"FAILURE", "NLopt failed (a generic failure)"},
        {"INVALID_ARGS", "NLopt refused the problem (invalid arguments)"},
        {"OUT_OF_MEMORY", "NLopt ran out of memory"},
        {"ROUNDOFF_LIMITED",
         "round-off limited: no progress is possible at the precision of the objective (noise "
         "in the kernel's metrics), the point is as good as the search can tell"},
        {"FORCED_STOP", "stopped by Ctrl-C or SIGTERM before the search finished"},
    };
    for (size_t i = 0; name && i < sizeof w / sizeof w[0]; i++)
        if (!strcmp(w[i].name, name)) return w[i].words;
    return "";
}

typedef struct tally {
    size_t n, failed, infeasible, ok;
    double fmin, fmax;
} tally;

static void tally_add(tally *t, const sb_eval *ev)
{
    if (!ev->mem) return;
    t->n++;
    t->failed += ev->status == SB_EVAL_FAILURE;
    t->infeasible += ev->status == SB_EVAL_INFEASIBLE;
    if (ev->status != SB_EVAL_OK) return;
    if (!t->ok++) t->fmin = t->fmax = ev->objective;
    t->fmin = fmin(t->fmin, ev->objective);
    t->fmax = fmax(t->fmax, ev->objective);
}

static int tally_flat(const tally *t)
{
    return t->ok >= 2 && t->fmax - t->fmin <= FLAT_RTOL * fmax(1.0, fabs(t->fmax));
}

static void tally_optimizer(tally *t, const sb_optimizer *o, int k)
{
    for (size_t i = 0; i < sb_optimizer_nrecords(o, k); i++)
        tally_add(t, sb_optimizer_record(o, k, i));
}

/* The search's records into t and whether it is flat; per start of an optimisation (per end
 * of a front) into g->flat_start. */
static int tally_search(study *s, tally *t)
{
    diag *g = &s->dg;
    for (size_t i = 0; s->prec && i < s->npts; i++)
        tally_add(t, &s->prec[i]);
    if (s->opt)
        for (int k = 0; k < sb_optimizer_starts(s->opt); k++) {
            tally one = {0};
            tally_optimizer(&one, s->opt, k);
            tally_optimizer(t, s->opt, k);
            if (k < (int)(sizeof g->flat_start / sizeof g->flat_start[0]))
                g->flat_start[k] = tally_flat(&one);
        }
    /* a front's phases minimise different objectives: its sample decides, or all its ends
     * (one end flat, e.g. a contact time of 0 everywhere, leaves a front of one point) */
    if (s->ph && !sbi_study_uses_sample(s)) {
        tally ends[SB_PARETO_MAX_METRICS] = {{0}, {0}, {0}};
        int all = 1, n = s->fm.n == 3 ? 3 : 2;
        for (int p = 0; p < n && p < s->nph_run; p++)
            for (int k = 0; k < sb_optimizer_starts(s->ph[p]); k++)
                tally_optimizer(&ends[p], s->ph[p], k);
        for (int p = 0; p < n; p++)
            all &= g->flat_start[p] = tally_flat(&ends[p]);
        *t = ends[1];
        return all;
    }
    return tally_flat(t);
}

/* Calls fn on every record of the search (a front's phases included). */
static void each_search_record(const study *s, void (*fn)(const sb_eval *ev, void *ud), void *ud)
{
    for (size_t i = 0; s->prec && i < s->npts; i++)
        if (s->prec[i].mem) fn(&s->prec[i], ud);
    const sb_optimizer *o[MAX_FRONT + 1];
    int n = 0;
    if (s->opt) o[n++] = s->opt;
    for (int p = 0; s->ph && p < s->nph_run && n <= MAX_FRONT; p++)
        o[n++] = s->ph[p];
    for (int i = 0; i < n; i++)
        for (int k = 0; k < sb_optimizer_starts(o[i]); k++)
            for (size_t r = 0; r < sb_optimizer_nrecords(o[i], k); r++)
                fn(sb_optimizer_record(o[i], k, r), ud);
}

static void count_one(const sb_eval *ev, void *ud)
{
    tally_add(ud, ev);
}

/* Whether margin i takes more than one value over the search (one that never changes is a
 * property of the fixed design, not a constraint the search meets). */
typedef struct spread {
    size_t i;
    int any;
    double lo, hi;
} spread;

static void spread_one(const sb_eval *ev, void *ud)
{
    spread *sp = ud;
    double g = ev->margins[sp->i];
    if (isnan(g)) return;
    if (!sp->any++) sp->lo = sp->hi = g;
    sp->lo = fmin(sp->lo, g);
    sp->hi = fmax(sp->hi, g);
}

static int margin_varies(const study *s, size_t i)
{
    spread sp = {i, 0, 0, 0};
    each_search_record(s, spread_one, &sp);
    return sp.any && sp.hi > sp.lo;
}

/* The variables at a bound and the active constraints of the best point ev. */
static void bounds_and_constraints(study *s, const sb_eval *ev)
{
    diag *g = &s->dg;
    const sb_optimizer *sh = s->shape;
    for (size_t i = 0; i < sb_optimizer_nvars(sh) && g->nbound < SENS_MAX_VARS; i++) {
        double lo, hi;
        sb_optimizer_var_bounds(sh, i, &lo, &hi);
        double tol = BOUND_TOL * (hi - lo);
        if (ev->x[i] <= lo + tol || ev->x[i] >= hi - tol) {
            g->bound_var[g->nbound] = (int)i;
            g->bound_upper[g->nbound++] = ev->x[i] >= hi - tol;
        }
    }
    size_t nc = sb_optimizer_ncons(sh), nobj = sb_objective_ncons(s->obj);
    size_t cap = sizeof g->active_con / sizeof g->active_con[0];
    for (int mass_pass = 1; mass_pass >= 0; mass_pass--)
        for (size_t i = 0; i < nc && g->nactive < cap; i++) {
            int is_mass = i < nobj && !strcmp(sb_objective_con_kind(s->obj, i), "mass");
            if (is_mass != mass_pass || isnan(ev->margins[i]) || !margin_varies(s, i)) continue;
            double scale = sbi_study_con_scale(s, i); /* a front's bounds too */
            if (ev->margins[i] / scale <= ACTIVE_TOL) g->active_con[g->nactive++] = (int)i;
        }
}

/* NLopt's result of the best start in words, with where the best point came from. */
static void explain(study *s)
{
    diag *g = &s->dg;
    const char *words = sbi_nlopt_result_words(s->res.nlopt_result);
    s->ops->best_from(s, g->best_from, sizeof g->best_from); /* "" when there is none */
    if (*words)
        snprintf(g->explanation, sizeof g->explanation, "%s (%s): %s", s->res.nlopt_result,
                 g->best_from, words);
    if (g->flat) {
        size_t n = strlen(g->explanation);
        snprintf(g->explanation + n, sizeof g->explanation - n,
                 "%sthe objective is flat: its %zu successful evaluations all gave %.9g, so the "
                 "search found no direction and its answer is not an optimum",
                 n ? "; " : "", g->nok, g->fmin);
    }
}

void sbi_study_diagnostics(study *s)
{
    diag *g = &s->dg;
    memset(g, 0, sizeof *g);
    tally t = {0}, all = {0}; /* the search as flatness sees it; every evaluation */
    g->flat = tally_search(s, &t);
    each_search_record(s, count_one, &all);
    g->fmin = t.fmin;
    g->fmax = t.fmax;
    g->nok = t.ok;
    g->failed_fraction = all.n ? (double)all.failed / (double)all.n : 0;
    g->infeasible_fraction = all.n ? (double)all.infeasible / (double)all.n : 0;
    const sb_eval *ev = s->best_rec ? s->best_rec : s->best_ev;
    if (ev && s->shape) bounds_and_constraints(s, ev);
    explain(s);
}

int sbi_study_publish_diagnostics(study *s)
{
    diag *g = &s->dg;
    sb_study_result *res = &s->res;
    size_t n = 2 * g->nbound + 2 * g->nactive;
    s->dg_names = calloc(n ? n : 1, sizeof *s->dg_names);
    if (!s->dg_names) return SB_ERR_NOMEM;
    const char **v = s->dg_names, **side = v + g->nbound, **act = side + g->nbound,
               **kind = act + g->nactive;
    for (size_t i = 0; i < g->nbound; i++) {
        v[i] = sb_optimizer_var_name(s->shape, (size_t)g->bound_var[i]);
        side[i] = g->bound_upper[i] ? "upper" : "lower";
    }
    size_t nobj = sb_objective_ncons(s->obj);
    for (size_t i = 0; i < g->nactive; i++) {
        size_t c = (size_t)g->active_con[i];
        act[i] = sb_optimizer_con_name(s->shape, c);
        kind[i] = c < nobj ? sb_objective_con_kind(s->obj, c) : "pareto-bound";
    }
    res->nat_bounds = g->nbound;
    res->at_bound_vars = v;
    res->at_bound_sides = side;
    res->nactive = g->nactive;
    res->active_constraints = act;
    res->active_kinds = kind;
    res->flat = g->flat;
    res->failed_fraction = g->failed_fraction;
    res->infeasible_fraction = g->infeasible_fraction;
    res->nlopt_explained = g->explanation;
    res->best_from = g->best_from;
    res->sensitivity_objective = NULL;
    if (s->has_sens) {
        s->sens_obj = calloc(s->sens.nvars ? s->sens.nvars : 1, sizeof *s->sens_obj);
        if (!s->sens_obj) return SB_ERR_NOMEM;
        for (size_t j = 0; j < s->sens.nvars; j++)
            s->sens_obj[j] = sbi_strategy_derivative(s, j, 0);
        res->sensitivity_objective = s->sens_obj;
    }
    return SB_OK;
}
