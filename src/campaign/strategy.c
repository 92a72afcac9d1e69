/* strategy.c: the sample-polish strategy of an optimisation (objective.h, sb_strategy) and the
 * finite-difference sensitivities at a study's best point.
 * - The global sample: the initial point, then a Latin hypercube of the other points, the best
 *   of SAMPLE_CANDIDATES hypercubes by the smallest distance between two points (the initial
 *   point included), from the study's seed. Its points are tasks of one phase.
 * - The polishes: the optimizer's starts begin at the best distinct sample points (feasible
 *   first, by objective; then the least violated), each at least MIN_START_DISTANCE from those
 *   chosen before (max norm of the variables scaled to [0, 1]); when too few are that far
 *   apart the next best are taken. They are tasks of the next phase.
 * - The sensitivities: for each variable a step h = sensitivity_step x its range and two
 *   evaluations: central (x + h, x - h) inside the bounds, else second-order one-sided
 *   (x + h, x + 2h or x - h, x - 2h) at a bound; d q / dx for the objective, every metric and
 *   every margin. A point of the plan that is not ok (x - h across an active geometric
 *   constraint is infeasible: the kernel does not run) leaves the first-order one-sided
 *   difference between x and the point at distance h on the other side, when that one is ok.
 * Depends on campaign_impl.h (study, sbi_lhs_unit), study_kind.h (ops->sample_polish),
 * optimizer.h, objective.h, core/util.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"

#define SAMPLE_CANDIDATES 16
#define MIN_START_DISTANCE 0.1

int sbi_study_uses_sample(const study *s)
{
    return s->ops->sample_polish && s->strategy == SB_STRATEGY_SAMPLE_POLISH;
}

/* The smallest squared distance between two of the n points of u (dim each). */
static double min_distance2(const double *u, size_t n, size_t dim)
{
    double best = INFINITY;
    for (size_t a = 0; a < n; a++)
        for (size_t b = a + 1; b < n; b++) {
            double d2 = 0;
            for (size_t j = 0; j < dim; j++) {
                double d = u[a * dim + j] - u[b * dim + j];
                d2 += d * d;
            }
            if (d2 < best) best = d2;
        }
    return best;
}

int sbi_strategy_sample(study *s)
{
    size_t nv = sb_objective_nvars(s->obj), n = (size_t)s->nsample;
    s->pts = calloc(n * nv, sizeof *s->pts);
    s->prec = calloc(n, sizeof *s->prec);
    double *cand = calloc(2 * n * nv, sizeof *cand);
    size_t *perm = calloc(n, sizeof *perm);
    int st = s->pts && s->prec && cand && perm ? SB_OK : SB_ERR_NOMEM;
    if (st == SB_OK) {
        s->npts = n;
        unsigned long seed =
            s->seed >= 0 ? (unsigned long)s->seed : sb_objective_method(s->obj)->seed;
        uint64_t state = (uint64_t)seed * 0x2545F4914F6CDD1Dull + 29;
        double *best = cand, *trial = cand + n * nv, best_d = -1;
        for (size_t i = 0; i < nv; i++) { /* point 0: the initial point, scaled */
            double lo, hi, x0;
            sb_objective_var_bounds(s->obj, i, &lo, &hi, &x0);
            trial[i] = (x0 - lo) / (hi - lo);
        }
        for (int c = 0; c < SAMPLE_CANDIDATES; c++) {
            if (n > 1) sbi_lhs_unit(&state, n - 1, nv, perm, trial + nv);
            double d = min_distance2(trial, n, nv);
            if (d > best_d) {
                best_d = d;
                memcpy(best, trial, n * nv * sizeof *best);
            }
        }
        for (size_t k = 0; k < n; k++)
            for (size_t i = 0; i < nv; i++) {
                double lo, hi, x0;
                sb_objective_var_bounds(s->obj, i, &lo, &hi, &x0);
                double u = best[k * nv + i];
                s->pts[k * nv + i] = k == 0 ? x0 : lo + u * (hi - lo);
            }
    }
    free(cand);
    free(perm);
    return st;
}

/* ---- the polishes' start points ---- */

typedef struct ranked {
    int cls;       /* 0 may be chosen (feasible), 1 ok but not, 2 infeasible or failed */
    double k1, k2; /* score (cls 0) or violation, then objective */
    size_t idx;
} ranked;

static int by_rank(const void *a, const void *b)
{
    const ranked *p = a, *q = b;
    if (p->cls != q->cls) return p->cls - q->cls;
    if (p->k1 != q->k1) return p->k1 < q->k1 ? -1 : 1;
    if (p->k2 != q->k2) return p->k2 < q->k2 ? -1 : 1;
    return p->idx < q->idx ? -1 : (p->idx > q->idx);
}

/* Max-norm distance of two points in o's scaled variables. */
static double scaled_distance(const sb_optimizer *o, const double *a, const double *b)
{
    double d = 0;
    for (size_t i = 0; i < sb_optimizer_nvars(o); i++) {
        double lo, hi;
        sb_optimizer_var_bounds(o, i, &lo, &hi);
        d = fmax(d, fabs(a[i] - b[i]) / (hi - lo));
    }
    return d;
}

int sbi_strategy_starts(sb_optimizer *o, const sb_eval *recs, size_t n, score_fn score, void *ud,
                        char *err, size_t errlen)
{
    size_t k = (size_t)sb_optimizer_starts(o), nr = 0;
    ranked *r = calloc(n ? n : 1, sizeof *r);
    size_t *chosen = calloc(k, sizeof *chosen);
    if (!r || !chosen) {
        free(r);
        free(chosen);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        const sb_eval *ev = &recs[i];
        if (!ev->mem) continue; /* not evaluated (a stop) */
        int ok = sb_optimizer_feasible(o, ev);
        double sc = ev->objective;
        if (score) sc = score(ev, ud, &ok);
        r[nr++] = (ranked){ok ? 0 : (ev->status == SB_EVAL_OK ? 1 : 2),
                           ok ? sc : sb_optimizer_violation(o, ev), ev->objective, i};
    }
    qsort(r, nr, sizeof *r, by_rank);
    size_t nc = 0;
    for (int pass = 0; pass < 2 && nc < k; pass++)
        for (size_t i = 0; i < nr && nc < k; i++) {
            int take = 1;
            for (size_t c = 0; c < nc && take; c++) {
                if (chosen[c] == r[i].idx) take = 0;
                if (pass == 0 &&
                    scaled_distance(o, recs[chosen[c]].x, recs[r[i].idx].x) < MIN_START_DISTANCE)
                    take = 0;
            }
            if (take) chosen[nc++] = r[i].idx;
        }
    int st = SB_OK;
    for (size_t c = 0; c < nc && !st; c++)
        st = sb_optimizer_set_start_point(o, (int)c, recs[chosen[c]].x, err, errlen);
    free(r);
    free(chosen);
    return st;
}

/* ---- sensitivities ---- */

const char *sbi_sens_scheme_name(sens_scheme sc)
{
    static const char *const names[] = {"central", "forward", "backward", "forward-first-order",
                                        "backward-first-order"};
    return names[sc];
}

void sbi_strategy_clear(study *s)
{
    for (size_t i = 0; s->sens.recs && i < s->sens.npts; i++)
        sb_eval_release(&s->sens.recs[i]);
    free(s->sens.recs);
    free(s->sens.x);
    memset(&s->sens, 0, sizeof s->sens);
    s->has_sens = 0;
}

int sbi_strategy_sens_plan(study *s, const sb_optimizer *shape, const sb_eval *at, char *err,
                           size_t errlen)
{
    sbi_strategy_clear(s);
    sens_plan *p = &s->sens;
    size_t nv = sb_optimizer_nvars(shape);
    if (nv > SENS_MAX_VARS) return SB_OK;
    p->x = calloc(2 * nv * nv, sizeof *p->x);
    p->recs = calloc(2 * nv, sizeof *p->recs);
    if (!p->x || !p->recs) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    p->at = at;
    p->shape = s->ev_opt; /* the quantities: the file's objective, metrics and margins */
    p->nvars = nv;
    p->npts = 2 * nv;
    p->f0 = NAN;
    char why[128];
    if (at->status == SB_EVAL_OK &&
        sb_objective_value(s->obj, at->metrics, at->reached, &p->f0, why, sizeof why))
        p->f0 = NAN;
    double frac = sb_objective_method(s->obj)->sensitivity_step;
    for (size_t j = 0; j < nv; j++) {
        double lo, hi, xj = at->x[j];
        sb_optimizer_var_bounds(shape, j, &lo, &hi);
        double h = frac * (hi - lo);
        p->step[j] = h;
        p->scheme[j] = xj - h >= lo && xj + h <= hi ? SENS_CENTRAL
                       : xj + 2 * h <= hi           ? SENS_FORWARD
                                                    : SENS_BACKWARD;
        double d1 = p->scheme[j] == SENS_BACKWARD ? -h : h;
        double d2 = p->scheme[j] == SENS_CENTRAL ? -h : 2 * d1;
        for (int k = 0; k < 2; k++) {
            double *x = p->x + (2 * j + (size_t)k) * nv;
            memcpy(x, at->x, nv * sizeof *x);
            x[j] += k == 0 ? d1 : d2;
        }
    }
    s->has_sens = 1;
    return SB_OK;
}

size_t sbi_strategy_nquantities(const study *s)
{
    const sb_optimizer *sh = s->sens.shape;
    return sh ? 1 + sb_optimizer_nmetrics(sh) + sb_optimizer_ncons(sh) : 0;
}

const char *sbi_strategy_quantity_name(const study *s, size_t q, char *buf, size_t len)
{
    const sb_optimizer *sh = s->sens.shape;
    size_t nm = sb_optimizer_nmetrics(sh);
    if (q == 0)
        snprintf(buf, len, "objective");
    else if (q <= nm)
        snprintf(buf, len, "%s", sb_optimizer_metric_name(sh, q - 1));
    else
        snprintf(buf, len, "margin_%s", sb_optimizer_con_name(sh, q - 1 - nm));
    return buf;
}

/* Quantity q of a record (f0: the objective of the best point, which a Pareto phase records
 * as its own objective); NAN when it has none. */
static double quantity(const study *s, const sb_eval *ev, size_t q, double f0)
{
    if (!ev || !ev->mem || ev->status != SB_EVAL_OK) return NAN;
    size_t nm = sb_optimizer_nmetrics(s->sens.shape);
    if (q == 0) return ev == s->sens.at ? f0 : ev->objective;
    if (q <= nm) return ev->reached[q - 1] ? ev->metrics[q - 1] : NAN;
    return ev->margins[q - 1 - nm];
}

double sbi_strategy_quantity_value(const study *s, size_t q)
{
    return quantity(s, s->sens.at, q, s->sens.f0);
}

static int usable(const sb_eval *ev)
{
    return ev->mem && ev->status == SB_EVAL_OK;
}

sens_scheme sbi_strategy_scheme(const study *s, size_t j)
{
    const sens_plan *p = &s->sens;
    int a = usable(&p->recs[2 * j]), b = usable(&p->recs[2 * j + 1]); /* a: at distance h */
    switch (p->scheme[j]) {
    case SENS_CENTRAL: /* a: x + h, b: x - h */
        return a && !b ? SENS_FORWARD1 : b && !a ? SENS_BACKWARD1 : SENS_CENTRAL;
    case SENS_FORWARD: /* x + h, x + 2h */
        return a && !b ? SENS_FORWARD1 : SENS_FORWARD;
    default: /* x - h, x - 2h */
        return a && !b ? SENS_BACKWARD1 : SENS_BACKWARD;
    }
}

double sbi_strategy_derivative(const study *s, size_t j, size_t q)
{
    const sens_plan *p = &s->sens;
    double f0 = quantity(s, p->at, q, p->f0);
    double f1 = quantity(s, &p->recs[2 * j], q, p->f0);
    double f2 = quantity(s, &p->recs[2 * j + 1], q, p->f0);
    double h = p->step[j];
    switch (sbi_strategy_scheme(s, j)) { /* NAN propagates */
    case SENS_CENTRAL:
        return (f1 - f2) / (2 * h);
    case SENS_FORWARD:
        return (-3 * f0 + 4 * f1 - f2) / (2 * h);
    case SENS_BACKWARD:
        return (3 * f0 - 4 * f1 + f2) / (2 * h);
    case SENS_FORWARD1: /* x + h is the first point of a central or forward plan */
        return (f1 - f0) / h;
    default: /* x - h: the second point of a central plan, the first of a backward one */
        return (f0 - (p->scheme[j] == SENS_CENTRAL ? f2 : f1)) / h;
    }
}
