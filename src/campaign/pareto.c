/* pareto.c: the Pareto front of the metrics M1 .. Mn (n = 2 or 3) an objective's pareto section
 * names (default contact time and separation distance) by the epsilon-constraint method:
 * phases 0 .. n-1 minimise each metric alone (the ends); the bounded phases minimise M1 with
 * M2 <= eps (2 metrics: `points` bounds spread evenly between the ends' values of M2) or with
 * M2 <= eps2 and M3 <= eps3 (3 metrics: a grid of points x points, each spread between the
 * metric's least value over the ends and its greatest, the payoff table's ideal and nadir); the
 * front is the non-dominated set of the phases' best feasible points, and what it says (a
 * trade-off or none, its hypervolume, spread and knee, front.h) is its verdict. With
 * sample-polish every phase is polished from the study's one global sample (each phase from
 * the sample points best for its own problem; a bounded phase also from the ends after the
 * first); with starts, the ends start at the initial point and the bounded phases at the end
 * after the first nearest to meeting their bounds.
 * Depends on campaign_impl.h (study, sbi_study_optimizer, sbi_camp_log), units.h (sb_quantity_of),
 * front.h, objective.h, optimizer.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/units.h"

#include "campaign/front.h"

/* an end's range of a bounded metric, relative to its least value, that counts */
#define ENDS_TOL 1e-9
/* front points closer than this in every metric (a fraction of its scale, the size of a change
 * that matters) are one design: polishes that stop on a flat optimum a little apart are no
 * trade-off (the robust front of objectives/lift-robust-front.yaml: 0.2 % and 0.4 %) */
#define TRADEOFF_TOL 1e-2
/* the default reference point: the nadir + 10 % of each range */
#define REFERENCE_PAD 0.1

/* The front's metrics from the objective: named (checked at load) or the default pair, whose
 * terms a front requires (they give the scales). */
static int front_metrics_of(study *s, char *err, size_t errlen)
{
    static const char *const need[] = {CONTACT_METRIC, SEPARATION_METRIC, NULL};
    const sb_pareto_spec *ps = &sb_objective_method(s->obj)->pareto;
    front_metrics *fm = &s->fm;
    memset(fm, 0, sizeof *fm);
    if (!ps->named) {
        int st = sb_objective_require_terms(s->obj, need, "a Pareto front", err, errlen);
        if (st) return st;
        if (sb_objective_ncases(s->obj) > 1)
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: error: pareto: this objective has %zu cases, its metrics are "
                           "recorded per case (allowed: name the front's metrics, e.g. pareto: "
                           "{metrics: [%s@%s, %s@%s]})",
                           sb_objective_path(s->obj), sb_objective_ncases(s->obj), CONTACT_METRIC,
                           sb_objective_case_name(s->obj, 0), SEPARATION_METRIC,
                           sb_objective_case_name(s->obj, 0));
    }
    fm->n = ps->nmetrics;
    for (int k = 0; k < fm->n; k++) {
        fm->name[k] = ps->metrics[k];
        fm->idx[k] = sb_objective_metric_index(s->obj, fm->name[k]);
        char base[SB_PARETO_NAME_MAX];
        snprintf(base, sizeof base, "%.*s", (int)strcspn(fm->name[k], "@"), fm->name[k]);
        double ts = 0;
        sb_objective_term_for(s->obj, base, &ts, &fm->has_nr[k], &fm->nr[k]);
        fm->scale[k] = ps->named ? ps->scale[k] : ts;
        if (k == 0) continue;
        if (!strcmp(fm->name[k], SEPARATION_METRIC))
            snprintf(fm->bound_name[k - 1], sizeof fm->bound_name[k - 1], "separation_bound_m");
        else
            snprintf(fm->bound_name[k - 1], sizeof fm->bound_name[k - 1], "bound_%s", fm->name[k]);
    }
    return SB_OK;
}

int sbi_pareto_setup(study *s, char *err, size_t errlen)
{
    int st = front_metrics_of(s, err, errlen);
    if (st) return st;
    if (s->points <= 0) s->points = sb_objective_method(s->obj)->pareto_points;
    if (s->fm.n == 3 && s->points > FRONT_GRID_MAX)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: error: points: %d with 3 metrics are %d bounded runs (allowed: 1 .. "
                       "%d points with 3 metrics, a grid of points x points)",
                       sb_objective_path(s->obj), s->points, s->points * s->points, FRONT_GRID_MAX);
    return SB_OK;
}

/* The front's number of metrics, 2 or 3 (for the bounds of the arrays below). */
static int front_n(const study *s)
{
    return s->fm.n == 3 ? 3 : 2;
}

/* Metric k of the front at a record as the objective counts it (its term's if_not_reached
 * when not reached); 1 when it has no value. */
static int front_value(const study *s, const sb_eval *ev, int k, double *v)
{
    const front_metrics *fm = &s->fm;
    int m = fm->idx[k];
    if (m < 0 || isnan(ev->metrics[m])) return 1;
    if (ev->reached[m]) {
        *v = ev->metrics[m];
        return 0;
    }
    if (!fm->has_nr[k]) return 1;
    *v = fm->nr[k];
    return 0;
}

/* Every metric of the front at a record (0), or 1 when one has no value. */
static int front_values(const study *s, const sb_eval *ev, double *v)
{
    for (int k = 0; k < front_n(s); k++)
        if (front_value(s, ev, k, &v[k])) return 1;
    return 0;
}

/* The inner evaluation of a phase: the objective file's evaluation, then the phase's own
 * objective (one scaled metric) and, for a bounded phase, the bounds' margins (an absent bound:
 * its scale, met and constant). */
static int pareto_eval(sb_eval *ev, void *user_data)
{
    pareto_phase *p = user_data;
    const study *s = p->s;
    const front_metrics *fm = &s->fm;
    const sb_objective *obj = s->obj;
    int st = sb_objective_evaluate(ev, (void *)obj);
    if (st) return st;
    size_t nb = sb_objective_ncons(obj);
    int bounded = p->phase >= fm->n;
    for (int k = 0; bounded && k < front_n(s) - 1; k++)
        ev->margins[nb + (size_t)k] = NAN;
    if (ev->status != SB_EVAL_OK) return SB_OK; /* the stated penalty stands */
    double v[SB_PARETO_MAX_METRICS] = {0};
    if (front_values(s, ev, v)) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = sb_objective_penalty_failure(obj);
        if (fm->n == 2)
            snprintf(ev->reason, sizeof ev->reason, "no value for %s or %s", fm->name[0],
                     fm->name[1]);
        else
            snprintf(ev->reason, sizeof ev->reason, "no value for %s, %s or %s", fm->name[0],
                     fm->name[1], fm->name[2]);
        return SB_OK;
    }
    int k0 = bounded ? 0 : p->phase;
    ev->objective = v[k0] / fm->scale[k0];
    for (int k = 0; bounded && k < front_n(s) - 1; k++)
        ev->margins[nb + (size_t)k] = isnan(p->eps[k]) ? fm->scale[k + 1] : p->eps[k] - v[k + 1];
    return SB_OK;
}

/* Phase p's optimizer (bounded: the bounds' constraints), its evaluations numbered as task p. */
static int make_phase(crun *r, study *s, int p, int bounded, char *err, size_t errlen)
{
    char e2[1024];
    s->pp[p].s = s;
    s->pp[p].phase = p;
    s->ph[p] = sbi_study_optimizer(r, s, bounded ? s->fm.n - 1 : 0, &s->pctx[p], pareto_eval,
                                   &s->pp[p], e2, sizeof e2);
    if (!s->ph[p]) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    sb_optimizer_set_task_base(s->ph[p], p, PARETO_STRIDE);
    if (sbi_study_uses_sample(s) && sb_optimizer_set_starts(s->ph[p], s->polish, e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    return SB_OK;
}

/* What a phase's polishes start from: the sample's (and the later ends') records that meet its
 * problem, ranked by its objective. */
typedef struct phase_score {
    const study *s;
    const pareto_phase *pp;
} phase_score;

static double score_phase(const sb_eval *ev, void *ud, int *ok)
{
    const phase_score *ps = ud;
    const study *s = ps->s;
    double v[SB_PARETO_MAX_METRICS] = {NAN, NAN, NAN};
    *ok = sb_optimizer_feasible(s->ev_opt, ev) && !front_values(s, ev, v);
    int bounded = ps->pp->phase >= s->fm.n;
    for (int k = 0; bounded && *ok && k < front_n(s) - 1; k++)
        if (!isnan(ps->pp->eps[k])) *ok = v[k + 1] <= ps->pp->eps[k];
    return v[bounded ? 0 : ps->pp->phase];
}

int sbi_pareto_polish_starts(study *s, int p, char *err, size_t errlen)
{
    phase_score ps = {s, &s->pp[p]};
    return sbi_strategy_starts(s->ph[p], s->prec, s->npts, score_phase, &ps, err, errlen);
}

/* A bounded phase's polishes: from the ends after the first and the sample points that meet its
 * bounds, by M1. */
static int bounded_starts(study *s, int p, const sb_eval *const *ends, int n, char *err,
                          size_t errlen)
{
    size_t ne = n == 3 ? 2 : 1;
    sb_eval *cand = calloc(s->npts + ne, sizeof *cand);
    if (!cand) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (size_t e = 0; e < ne; e++)
        cand[e] = *ends[e + 1]; /* views: nothing is released here */
    for (size_t i = 0; i < s->npts; i++)
        cand[i + ne] = s->prec[i];
    phase_score ps = {s, &s->pp[p]};
    int st = sbi_strategy_starts(s->ph[p], cand, s->npts + ne, score_phase, &ps, err, errlen);
    free(cand);
    return st;
}

int sbi_pareto_prepare(crun *r, study *s, char *err, size_t errlen)
{
    s->nph = s->fm.n + (s->fm.n == 2 ? s->points : s->points * s->points);
    s->ph = calloc((size_t)s->nph, sizeof *s->ph);
    s->pp = calloc((size_t)s->nph, sizeof *s->pp);
    s->pctx = calloc((size_t)s->nph, sizeof *s->pctx);
    if (!s->ph || !s->pp || !s->pctx) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (int p = 0; p < s->fm.n; p++) {
        int st = make_phase(r, s, p, 0, err, errlen);
        if (st) return st;
    }
    s->nph_run = s->fm.n;
    return SB_OK;
}

/* starts: the end after the first that comes nearest to meeting phase p's bounds (scaled; the
 * first of equals), where its run starts. */
static const sb_eval *nearest_end(const study *s, int p, const sb_eval *const *ends, int n)
{
    const sb_eval *best = ends[1];
    double bv = INFINITY;
    for (int e = 1; e < n; e++) {
        double v[SB_PARETO_MAX_METRICS], viol = 0;
        if (front_values(s, ends[e], v)) continue;
        for (int k = 0; k < n - 1; k++)
            if (!isnan(s->pp[p].eps[k]))
                viol = fmax(viol, (v[k + 1] - s->pp[p].eps[k]) / s->fm.scale[k + 1]);
        if (viol < bv) {
            bv = viol;
            best = ends[e];
        }
    }
    return best;
}

/* One bounded phase p with bounds eps (n - 1 values; ends: the n ends): its optimizer and its
 * starts. */
static int add_bounded_phase(crun *r, study *s, int p, const double *eps,
                             const sb_eval *const *ends, int n, char *err, size_t errlen)
{
    for (int k = 0; k < n - 1; k++)
        s->pp[p].eps[k] = eps[k];
    int st = make_phase(r, s, p, 1, err, errlen);
    if (st) return st;
    s->nph_run = p + 1;
    if (sbi_study_uses_sample(s)) return bounded_starts(s, p, ends, n, err, errlen);
    char e2[1024];
    if (sb_optimizer_set_initial(s->ph[p], nearest_end(s, p, ends, n)->x, e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    return SB_OK;
}

/* After the single-objective ends: the bounded phases over the ends' ranges of the bounded
 * metrics (the payoff table), or none without a trade-off. */
int sbi_pareto_bounds(crun *r, study *s, char *err, size_t errlen)
{
    int n = front_n(s);
    const sb_eval *ends[SB_PARETO_MAX_METRICS] = {NULL};
    double pay[SB_PARETO_MAX_METRICS][SB_PARETO_MAX_METRICS] = {{0}};
    for (int p = 0; p < n; p++) {
        int f = 0;
        ends[p] = sb_optimizer_best(s->ph[p], NULL, &f, NULL);
        if (!ends[p] || !f) {
            sbi_camp_log(r, "%s: no feasible end of the front, no bounded runs", s->name);
            return SB_OK;
        }
    }
    for (int p = 0; p < n; p++)
        if (front_values(s, ends[p], pay[p])) return SB_OK;
    /* bounded metric k + 1 between its own end's value (ideal) and the worst end's (nadir) */
    double lo[SB_PARETO_MAX_METRICS - 1], hi[SB_PARETO_MAX_METRICS - 1];
    int nk[SB_PARETO_MAX_METRICS - 1], any = 0;
    for (int k = 0; k < n - 1; k++) {
        lo[k] = pay[k + 1][k + 1];
        hi[k] = lo[k];
        for (int p = 0; p < n; p++)
            hi[k] = fmax(hi[k], pay[p][k + 1]);
        nk[k] = hi[k] > lo[k] + ENDS_TOL * fabs(lo[k]) ? s->points : 0;
        any |= nk[k] > 0;
    }
    if (!any) {
        sbi_camp_log(r, "%s: the %s ends coincide (no trade-off), no bounded runs", s->name,
                     n == 2 ? "two" : "three");
        return SB_OK;
    }
    int p = n;
    int n2 = nk[0] ? nk[0] : 1, n3 = n == 3 ? (nk[1] ? nk[1] : 1) : 1;
    for (int i = 1; i <= n2; i++)
        for (int j = 1; j <= n3; j++) {
            double eps[SB_PARETO_MAX_METRICS - 1] = {NAN, NAN};
            if (nk[0]) eps[0] = lo[0] + (double)i / (double)(nk[0] + 1) * (hi[0] - lo[0]);
            if (n == 3 && nk[1]) eps[1] = lo[1] + (double)j / (double)(nk[1] + 1) * (hi[1] - lo[1]);
            int st = add_bounded_phase(r, s, p++, eps, ends, n, err, errlen);
            if (st) return st;
        }
    return SB_OK;
}

static int by_first(const void *a, const void *b)
{
    const front_pt *p = a, *q = b;
    if (p->v[0] != q->v[0]) return p->v[0] < q->v[0] ? -1 : 1;
    return p->phase - q->phase;
}

/* 1 when the points differ by more than TRADEOFF_TOL of its scale in some metric. */
static int spans(const study *s, const front_pt *pts, int n)
{
    for (int k = 0; k < front_n(s); k++)
        for (int i = 1; i < n; i++)
            if (fabs(pts[i].v[k] - pts[0].v[k]) > TRADEOFF_TOL * s->fm.scale[k]) return 1;
    return 0;
}

/* The non-dominated set of the phases' best feasible points, sorted by M1; points that differ
 * by no more than TRADEOFF_TOL of each metric's scale are one design (the first stays). */
int sbi_pareto_front(const study *s, front_pt *out, int cap)
{
    front_pt cand[MAX_FRONT];
    double v[MAX_FRONT * SB_PARETO_MAX_METRICS] = {0};
    int keep[MAX_FRONT], nc = 0, d = front_n(s);
    for (int p = 0; p < s->nph_run && nc < MAX_FRONT; p++) {
        int feas = 0;
        const sb_eval *b = sb_optimizer_best(s->ph[p], NULL, &feas, NULL);
        if (!b || !feas) continue;
        front_pt c = {.phase = p, .ev = b, .f = NAN};
        if (front_values(s, b, c.v)) continue;
        for (int k = 0; k < d; k++) {
            c.reached[k] = s->fm.idx[k] >= 0 && b->reached[s->fm.idx[k]];
            v[nc * d + k] = c.v[k];
        }
        cand[nc++] = c;
    }
    sbi_front_filter(v, (size_t)nc, (size_t)d, keep);
    int n = 0;
    for (int i = 0; i < nc; i++)
        if (keep[i] && n < cap) out[n++] = cand[i];
    qsort(out, (size_t)n, sizeof *out, by_first);
    return n > 1 && !spans(s, out, n) ? 1 : n;
}

/* ---- the verdict ---- */

/* The SI unit of a front metric ("" dimensionless), as the files hold it (units.h; a
 * statistic's .mean, .p95, ... and @CASE keep their base's unit). */
void sbi_front_unit(const char *name, char *u, size_t len)
{
    sb_quantity q;
    sb_quantity_of(name, NULL, &q);
    snprintf(u, len, "%s", q.si_unit);
}

/* A front metric's value as a person reads it: "contact time 0.12 ms" (units.h). */
static int shown(char *buf, size_t len, const char *sep, const char *name, double v)
{
    sb_quantity q;
    sb_quantity_of(name, NULL, &q);
    return snprintf(buf, len, "%s%s %.4g%s%s", sep, q.label, v * q.factor, q.unit[0] ? " " : "",
                    q.unit);
}

/* "X = 0.0012 s, Y = 0.40 m" of front point i into buf. */
static void point_text(const study *s, const front_pt *p, char *buf, size_t len)
{
    size_t w = 0;
    buf[0] = '\0';
    for (int k = 0; k < front_n(s) && w < len; k++) {
        int c = shown(buf + w, len - w, k ? ", " : "", s->fm.name[k], p->v[k]);
        w += c > 0 ? (size_t)c : 0;
    }
}

/* "X and Y" or "X, Y and Z" */
static void names_text(const study *s, char *buf, size_t len)
{
    if (s->fm.n == 2)
        snprintf(buf, len, "%s and %s", s->fm.name[0], s->fm.name[1]);
    else
        snprintf(buf, len, "%s, %s and %s", s->fm.name[0], s->fm.name[1], s->fm.name[2]);
}

/* The reference point (the file's, or the nadir + 10 % of each range; of the metric's scale when
 * it has no range), the hypervolume and its normalised value, the spread and the knee. */
static void measure(study *s, const double *pts, int n)
{
    front_verdict *fv = &s->fv;
    const sb_pareto_spec *ps = &sb_objective_method(s->obj)->pareto;
    size_t d = (size_t)s->fm.n;
    double lo[SBI_FRONT_DIM], hi[SBI_FRONT_DIM], u[MAX_FRONT * SBI_FRONT_DIM], one[] = {1, 1, 1};
    sbi_front_bounds(pts, (size_t)n, d, lo, hi);
    fv->ref_source = ps->has_reference ? "file" : "nadir+10%";
    int norm = 1;
    for (size_t k = 0; k < d; k++) {
        double range = hi[k] > lo[k] ? hi[k] - lo[k] : s->fm.scale[k];
        fv->ref[k] = ps->has_reference ? ps->reference[k] : hi[k] + REFERENCE_PAD * range;
        norm &= fv->ref[k] > lo[k];
    }
    fv->hv = sbi_front_hypervolume(pts, (size_t)n, d, fv->ref);
    for (int i = 0; norm && i < n; i++)
        for (size_t k = 0; k < d; k++)
            u[(size_t)i * d + k] = (pts[(size_t)i * d + k] - lo[k]) / (fv->ref[k] - lo[k]);
    fv->hv_norm = norm ? sbi_front_hypervolume(u, (size_t)n, d, one) : 0;
    fv->spread = sbi_front_spread(pts, (size_t)n, d);
    fv->knee = (int)sbi_front_knee(pts, (size_t)n, d);
}

/* The verdict of the front s->front: a trade-off (two points or more) or none, in words, with
 * its measures. */
static void judge(study *s)
{
    front_verdict *fv = &s->fv;
    memset(fv, 0, sizeof *fv);
    fv->knee = -1;
    fv->hv = fv->hv_norm = fv->spread = NAN;
    for (int k = 0; k < SB_PARETO_MAX_METRICS; k++)
        fv->ref[k] = NAN;
    fv->ref_source = "nadir+10%";
    char names[3 * SB_PARETO_NAME_MAX + 16], at[1024];
    names_text(s, names, sizeof names);
    if (s->nfront == 0) {
        snprintf(fv->text, sizeof fv->text,
                 "no front: no phase found a feasible design with a "
                 "value of %s",
                 names);
        return;
    }
    double pts[MAX_FRONT * SB_PARETO_MAX_METRICS];
    size_t d = (size_t)s->fm.n;
    for (int i = 0; i < s->nfront; i++)
        for (size_t k = 0; k < d; k++)
            pts[(size_t)i * d + k] = s->front[i].v[k];
    measure(s, pts, s->nfront);
    fv->tradeoff = s->nfront > 1;
    if (!fv->tradeoff) {
        point_text(s, &s->front[0], at, sizeof at);
        if (snprintf(fv->text, sizeof fv->text,
                     "no trade-off: %s are minimised together at point 1 (%s)", names,
                     at) >= (int)sizeof fv->text)
            fv->text[sizeof fv->text - 1] = '\0'; /* cut: the numbers are in the files */
        return;
    }
    double lo[SBI_FRONT_DIM], hi[SBI_FRONT_DIM];
    sbi_front_bounds(pts, (size_t)s->nfront, d, lo, hi);
    size_t w = (size_t)snprintf(fv->text, sizeof fv->text, "trade-off: %d non-dominated designs",
                                s->nfront);
    for (size_t k = 0; k < d && w < sizeof fv->text; k++) {
        sb_quantity q;
        sb_quantity_of(s->fm.name[k], NULL, &q);
        int c = snprintf(fv->text + w, sizeof fv->text - w, ", %s from %.4g to %.4g%s%s", q.label,
                         lo[k] * q.factor, hi[k] * q.factor, q.unit[0] ? " " : "", q.unit);
        w += c > 0 ? (size_t)c : 0;
    }
    if (w < sizeof fv->text) {
        if (fv->knee >= 0)
            snprintf(fv->text + w, sizeof fv->text - w, "; knee at point %d", fv->knee + 1);
        else
            snprintf(fv->text + w, sizeof fv->text - w, "; no knee");
    }
}

int sbi_pareto_best(study *s)
{
    for (int p = 0; p < s->nph_run; p++)
        sb_optimizer_finish(s->ph[p], 0, NULL, 0);
    s->nfront = sbi_pareto_front(s, s->front, MAX_FRONT);
    judge(s);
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
