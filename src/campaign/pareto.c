/* pareto.c: the Pareto front of contact time against separation distance by the
 * epsilon-constraint method: phase 0 minimises contact time, phase 1 separation distance;
 * phases 2.. minimise contact time with separation distance <= eps, for `points` bounds
 * spread evenly between the two ends; the front is the non-dominated set of the phases' best
 * feasible points. With sample-polish every phase is polished from the study's one global
 * sample (each phase from the sample points best for its own problem; a bounded phase also
 * from the separation end); with starts, the ends start at the initial point and the bounded
 * phases at the separation end.
 * Depends on campaign_impl.h (study, sbi_study_optimizer, sbi_camp_log), objective.h, optimizer.h.
 */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>

int sbi_pareto_setup(study *s, char *err, size_t errlen)
{
    static const char *const need[] = {CONTACT_METRIC, SEPARATION_METRIC, NULL};
    if (sb_objective_ncases(s->obj) > 1)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: error: evaluate: a Pareto front traces one case's contact time and "
                       "separation distance, this objective has %zu cases (allowed: an objective "
                       "without evaluate, or fixed: {run.mode: ...})",
                       sb_objective_path(s->obj), sb_objective_ncases(s->obj));
    int st = sb_objective_require_terms(s->obj, need, "a Pareto front", err, errlen);
    if (st) return st;
    double nr;
    int has_nr;
    sb_objective_term_for(s->obj, SEPARATION_METRIC, &s->s_sd, &has_nr, &nr);
    if (s->points <= 0) s->points = sb_objective_method(s->obj)->pareto_points;
    return SB_OK;
}

/* The inner evaluation of a phase: the objective file's evaluation, then the phase's own
 * objective (one scaled metric) and, for a bounded phase, the bound's margin. */
static int pareto_eval(sb_eval *ev, void *user_data)
{
    pareto_phase *p = user_data;
    const sb_objective *obj = p->s->obj;
    int st = sb_objective_evaluate(ev, (void *)obj);
    if (st) return st;
    size_t nb = sb_objective_ncons(obj);
    if (p->phase >= 2) ev->margins[nb] = NAN;
    if (ev->status != SB_EVAL_OK) return SB_OK; /* the stated penalty stands */
    double ct, sd, s_ct, s_sd, nr;
    int has_nr;
    if (sb_objective_metric_value(obj, CONTACT_METRIC, ev->metrics, ev->reached, &ct) ||
        sb_objective_metric_value(obj, SEPARATION_METRIC, ev->metrics, ev->reached, &sd)) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = sb_objective_penalty_failure(obj);
        snprintf(ev->reason, sizeof ev->reason, "no value for %s or %s", CONTACT_METRIC,
                 SEPARATION_METRIC);
        return SB_OK;
    }
    sb_objective_term_for(obj, CONTACT_METRIC, &s_ct, &has_nr, &nr);
    sb_objective_term_for(obj, SEPARATION_METRIC, &s_sd, &has_nr, &nr);
    ev->objective = p->phase == 1 ? sd / s_sd : ct / s_ct;
    if (p->phase >= 2) ev->margins[nb] = p->eps - sd;
    return SB_OK;
}

/* Phase p's optimizer (extra: the bound's constraint), its evaluations numbered as task p. */
static int make_phase(crun *r, study *s, int p, int extra, char *err, size_t errlen)
{
    char e2[1024];
    s->pp[p].s = s;
    s->pp[p].phase = p;
    s->ph[p] = sbi_study_optimizer(r, s, extra, &s->pctx[p], pareto_eval, &s->pp[p], e2, sizeof e2);
    if (!s->ph[p]) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    sb_optimizer_set_task_base(s->ph[p], p, PARETO_STRIDE);
    if (sbi_study_uses_sample(s) && sb_optimizer_set_starts(s->ph[p], s->polish, e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    return SB_OK;
}

/* What a phase's polishes start from: the sample's (and the separation end's) records that
 * meet its problem, ranked by its objective. */
typedef struct phase_score {
    const study *s;
    int phase;
    double eps;
} phase_score;

static double score_phase(const sb_eval *ev, void *ud, int *ok)
{
    const phase_score *ps = ud;
    const sb_objective *obj = ps->s->obj;
    double ct = NAN, sd = NAN;
    *ok = sb_optimizer_feasible(ps->s->ev_opt, ev) &&
          !sb_objective_metric_value(obj, CONTACT_METRIC, ev->metrics, ev->reached, &ct) &&
          !sb_objective_metric_value(obj, SEPARATION_METRIC, ev->metrics, ev->reached, &sd);
    if (*ok && ps->phase >= 2) *ok = sd <= ps->eps;
    return ps->phase == 1 ? sd : ct;
}

int sbi_pareto_polish_starts(study *s, int p, char *err, size_t errlen)
{
    phase_score ps = {s, p, 0};
    return sbi_strategy_starts(s->ph[p], s->prec, s->npts, score_phase, &ps, err, errlen);
}

/* A bounded phase's polishes: from the sample points and the separation end b1 (which meets
 * every bound) that meet its bound, by contact time. */
static int bounded_starts(study *s, int p, const sb_eval *b1, char *err, size_t errlen)
{
    sb_eval *cand = calloc(s->npts + 1, sizeof *cand);
    if (!cand) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    cand[0] = *b1; /* views: nothing is released here */
    for (size_t i = 0; i < s->npts; i++)
        cand[i + 1] = s->prec[i];
    phase_score ps = {s, p, s->pp[p].eps};
    int st = sbi_strategy_starts(s->ph[p], cand, s->npts + 1, score_phase, &ps, err, errlen);
    free(cand);
    return st;
}

int sbi_pareto_prepare(crun *r, study *s, char *err, size_t errlen)
{
    s->nph = 2 + s->points;
    s->ph = calloc((size_t)s->nph, sizeof *s->ph);
    s->pp = calloc((size_t)s->nph, sizeof *s->pp);
    s->pctx = calloc((size_t)s->nph, sizeof *s->pctx);
    if (!s->ph || !s->pp || !s->pctx) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (int p = 0; p < 2; p++) {
        int st = make_phase(r, s, p, 0, err, errlen);
        if (st) return st;
    }
    s->nph_run = 2;
    return SB_OK;
}

/* After the two single-objective ends: the bounded phases, or none without a trade-off. */
int sbi_pareto_bounds(crun *r, study *s, char *err, size_t errlen)
{
    int f0 = 0, f1 = 0;
    const sb_eval *b0 = sb_optimizer_best(s->ph[0], NULL, &f0, NULL);
    const sb_eval *b1 = sb_optimizer_best(s->ph[1], NULL, &f1, NULL);
    if (!b0 || !b1 || !f0 || !f1) {
        sbi_camp_log(r, "%s: no feasible end of the front, no bounded runs", s->name);
        return SB_OK;
    }
    double sd_max, sd_min;
    if (sb_objective_metric_value(s->obj, SEPARATION_METRIC, b0->metrics, b0->reached, &sd_max) ||
        sb_objective_metric_value(s->obj, SEPARATION_METRIC, b1->metrics, b1->reached, &sd_min))
        return SB_OK;
    if (!(sd_max > sd_min * (1 + 1e-9))) {
        sbi_camp_log(r, "%s: the two ends coincide (no trade-off), no bounded runs", s->name);
        return SB_OK;
    }
    char e2[1024];
    for (int k = 1; k <= s->points; k++) {
        int p = 1 + k;
        s->pp[p].eps = sd_min + (double)k / (double)(s->points + 1) * (sd_max - sd_min);
        int st = make_phase(r, s, p, 1, err, errlen);
        if (st) return st;
        s->nph_run = p + 1;
        if (sbi_study_uses_sample(s)) {
            st = bounded_starts(s, p, b1, err, errlen);
            if (st) return st;
            continue;
        }
        /* warm start at the separation end, which meets every bound */
        if (sb_optimizer_set_initial(s->ph[p], b1->x, e2, sizeof e2))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    }
    return SB_OK;
}

static int by_contact(const void *a, const void *b)
{
    const front_pt *p = a, *q = b;
    if (p->ct != q->ct) return p->ct < q->ct ? -1 : 1;
    return p->phase - q->phase;
}

/* The non-dominated set of the phases' best feasible points, sorted by contact time. */
int sbi_pareto_front(const study *s, front_pt *out, int cap)
{
    front_pt cand[MAX_FRONT];
    int nc = 0;
    int isd = sb_objective_metric_index(s->obj, SEPARATION_METRIC);
    for (int p = 0; p < s->nph_run && nc < MAX_FRONT; p++) {
        int feas = 0;
        const sb_eval *b = sb_optimizer_best(s->ph[p], NULL, &feas, NULL);
        if (!b || !feas) continue;
        front_pt c = {p, b, 0, 0, isd >= 0 && b->reached[isd], NAN};
        if (sb_objective_metric_value(s->obj, CONTACT_METRIC, b->metrics, b->reached, &c.ct) ||
            sb_objective_metric_value(s->obj, SEPARATION_METRIC, b->metrics, b->reached, &c.sd))
            continue;
        cand[nc++] = c;
    }
    int n = 0;
    for (int i = 0; i < nc; i++) {
        int dominated = 0;
        for (int j = 0; j < nc && !dominated; j++) {
            if (j == i) continue;
            int le = cand[j].ct <= cand[i].ct && cand[j].sd <= cand[i].sd;
            int lt = cand[j].ct < cand[i].ct || cand[j].sd < cand[i].sd;
            if (le && lt) dominated = 1;
            if (!lt && le && j < i) dominated = 1; /* the same point: keep the first */
        }
        if (!dominated && n < cap) out[n++] = cand[i];
    }
    qsort(out, (size_t)n, sizeof *out, by_contact);
    return n;
}

int sbi_pareto_best(study *s)
{
    for (int p = 0; p < s->nph_run; p++)
        sb_optimizer_finish(s->ph[p], 0, NULL, 0);
    s->nfront = sbi_pareto_front(s, s->front, MAX_FRONT);
    s->front_best = -1;
    double bestf = INFINITY;
    for (int i = 0; i < s->nfront; i++) {
        front_pt *p = &s->front[i];
        char why[128];
        if (sb_objective_value(s->obj, p->ev->metrics, p->ev->reached, &p->f, why, sizeof why))
            p->f = NAN;
        if (p->f < bestf) {
            bestf = p->f;
            s->front_best = i;
        }
    }
    return s->front_best;
}
