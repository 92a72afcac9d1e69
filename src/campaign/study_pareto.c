/* study_pareto.c: the study kind `pareto` (docs/optimizer.md), the Pareto front of the metrics
 * an objective file's pareto section names (default contact time against separation distance)
 * by the epsilon-constraint method (pareto.c): its campaign-file fields, its tasks by phase (the
 * baseline and the sample or the ends; the ends' polishes or the bounded runs; the bounded runs
 * after a sample; the sensitivities), its best point (the front point with the lowest weighted
 * objective of the file), its verdict (a trade-off or none, in the log and summary.json), its
 * tables (pareto.csv, front-NN.yaml, baselines.csv), its history rows and its summary.json.
 * Its table of operations is sbi_pareto_ops (study_kind.h).
 * Depends on study_kind.h (study, phases, strategy, tables, summary, study_outputs), pareto.c,
 * optimizer.h, objective.h, jansson. */
#include "campaign/study_kind.h"

#include <jansson.h>
#include <math.h>

static const sb_key pareto_keys[] = {
    ROW_NAME,
    ROW_KIND,
    ROW_OBJECTIVE,
    SB_KEY_INT("points", study_row, points, 1, 100, 0,
               "bounds between the ends (3 metrics: per metric, at most 10)"),
    ROW_SEED,
    ROW_MAXEVAL,
    ROW_SAMPLE,
    SB_KEY_INT("starts", study_row, starts, 1, 1000, 0,
               "sample-polish: the polishes of each phase"),
};
static const sb_keytable pareto_table = {pareto_keys, SB_NKEYS(pareto_keys), NULL};

static int pareto_parse(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx,
                        const char *ctx, study *s, char *err, size_t errlen)
{
    study_row row;
    int st = sbi_study_read_row(c, dir, item, idx, ctx, &pareto_table, &row, s, err, errlen);
    if (st) return st;
    s->points = row.points > 0 ? row.points : 0;
    return sbi_pareto_setup(s, err, errlen);
}

static int pareto_prepare(crun *r, study *s, char *err, size_t errlen)
{
    int st = sbi_study_prepare_objective(r, s, err, errlen);
    if (!st) st = sbi_pareto_prepare(r, s, err, errlen);
    if (!st && sbi_study_uses_sample(s) && sbi_strategy_sample(s))
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    return st;
}

/* The bounded runs of a front, after its ends. */
static int add_bounded(crun *r, study *s, sbi_tasks *l, char *err, size_t errlen)
{
    for (int p = 0; p < s->fm.n; p++)
        sb_optimizer_finish(s->ph[p], 0, NULL, 0);
    int st = sbi_pareto_bounds(r, s, err, errlen);
    for (int p = s->fm.n; p < s->nph_run && !st; p++)
        st = sbi_tasks_phase(l, s, p);
    return st;
}

/* With sample-polish: 1 the baseline and the sample, 2 the ends' polishes, 3 the bounded runs;
 * with starts: 1 the baseline and the ends, 2 the bounded runs; 4 the sensitivities. */
static int pareto_tasks(crun *r, study *s, int phase, sbi_tasks *l, char *err, size_t errlen)
{
    int sample = sbi_study_uses_sample(s), st = SB_OK;
    switch (phase) {
    case 1:
        sbi_phase_log_start(r, s, sb_optimizer_algorithm_desc(s->ph[0]));
        st = sbi_tasks_add(l, (task){.s = s, .kind = T_BASELINE});
        if (st) return st;
        if (sample) return sbi_tasks_points(l, s);
        for (int p = 0; p < s->fm.n && !st; p++)
            st = sbi_tasks_phase(l, s, p);
        return st;
    case 2:
        if (!sample) return add_bounded(r, s, l, err, errlen);
        for (int p = 0; p < s->fm.n && !st; p++) {
            st = sbi_pareto_polish_starts(s, p, err, errlen);
            if (!st) st = sbi_tasks_phase(l, s, p);
        }
        return st;
    case 3:
        return sample ? add_bounded(r, s, l, err, errlen) : SB_OK;
    default:
        return sbi_phase_sensitivity(s, l, err, errlen);
    }
}

/* The files, then the verdict on the log. */
static int pareto_outputs(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    for (int p = 0; p < s->nph_run; p++)
        sb_optimizer_finish(s->ph[p], 0, NULL, 0);
    int st = sbi_study_outputs(r, s, dir, err, errlen);
    if (!st && s->has_res) sbi_camp_log(r, "%s: %s", s->name, s->fv.text);
    return st;
}

/* The front, each point's weighted objective (of the objective file), and its best point:
 * the lowest of those. */
static void pareto_results(study *s)
{
    sb_study_result *res = &s->res;
    s->shape = s->ph[0];
    sbi_pareto_best(s);
    if (s->front_best >= 0) {
        const front_pt *p = &s->front[s->front_best];
        s->best_ev = p->ev;
        res->objective = p->f;
        res->feasible = 1;
        res->max_constraint_violation = sb_optimizer_violation(s->ph[p->phase], p->ev);
    }
    res->algorithm = sb_optimizer_algorithm_desc(s->ph[0]);
    res->algorithm_note = sb_optimizer_algorithm_note(s->ph[0]);
    res->refine_algorithm = sb_optimizer_refine_desc(s->ph[0]);
    res->front_points = s->nfront;
    res->front_verdict = s->fv.text;
    res->front_tradeoff = s->fv.tradeoff;
    for (int p = 0; p < s->nph_run; p++) {
        size_t np, fp, ip;
        sb_optimizer_counts(s->ph[p], &np, &fp, &ip);
        res->evaluations += np;
        res->failures += fp;
        res->infeasible_points += ip;
    }
}

static const sb_eval *pareto_best_point(study *s, const sb_optimizer **shape)
{
    if (sbi_pareto_best(s) < 0) return NULL;
    *shape = s->ph[s->front[s->front_best].phase];
    return s->front[s->front_best].ev;
}

static void pareto_best_from(const study *s, char *buf, size_t len)
{
    if (s->front_best >= 0) snprintf(buf, len, "phase %d", s->front[s->front_best].phase);
}

/* The sample (sample-polish), then every phase's runs. */
static void pareto_history(sbi_hist *h, const study *s)
{
    sbi_history_records(h, "sample", s->ev_opt, s->prec, s->prec ? s->npts : 0);
    for (int p = 0; p < s->nph_run; p++)
        sbi_history_starts(h, "phase", s->ph[p]);
}

/* One line of a front's phases: its problem, bounds (by metric; null for an end), result,
 * evaluations, best. */
static json_t *phase_json(const study *s, int p)
{
    const front_metrics *fm = &s->fm;
    size_t np, fp, ip;
    sb_optimizer_counts(s->ph[p], &np, &fp, &ip);
    int feas = 0;
    const sb_eval *b = sb_optimizer_best(s->ph[p], NULL, &feas, NULL);
    char what[512];
    json_t *bounds = p < fm->n ? json_null() : json_object();
    size_t w = (size_t)snprintf(what, sizeof what, "min %s", fm->name[p < fm->n ? p : 0]);
    for (int k = 0; p >= fm->n && k < fm->n - 1; k++) {
        double e = s->pp[p].eps[k];
        if (isnan(e)) continue;
        json_object_set_new(bounds, fm->name[k + 1], json_real(e));
        if (w < sizeof what)
            w += (size_t)snprintf(what + w, sizeof what - w, ", %s <= %.6g", fm->name[k + 1], e);
    }
    return json_pack(
        "{s:i, s:s, s:o, s:o, s:i, s:o, s:b}", "phase", p, "problem", what, "bounds", bounds,
        "nlopt_result", sbi_json_nlopt_name(sb_optimizer_start_result(s->ph[p], 0)), "evaluations",
        (int)np, "best_objective", b ? json_real(b->objective) : json_null(), "feasible", feas);
}

/* summary.json's "pareto": the front's metrics and units, its verdict and measures. */
static json_t *verdict_json(const study *s)
{
    const front_verdict *fv = &s->fv;
    json_t *names = json_array(), *units = json_array(), *ref = json_array();
    for (int k = 0; k < s->fm.n; k++) {
        json_array_append_new(names, json_string(s->fm.name[k]));
        char u[32];
        sbi_front_unit(s->fm.name[k], u, sizeof u);
        json_array_append_new(units, json_string(u));
        json_array_append_new(ref, sbi_json_num(fv->ref[k]));
    }
    return json_pack("{s:o, s:o, s:b, s:s, s:o, s:s, s:o, s:o, s:o, s:o, s:i}", "metrics", names,
                     "units", units, "tradeoff", fv->tradeoff, "verdict", fv->text, "reference",
                     ref, "reference_source", fv->ref_source, "hypervolume", sbi_json_num(fv->hv),
                     "hypervolume_normalised", sbi_json_num(fv->hv_norm), "spread",
                     sbi_json_num(fv->spread), "knee",
                     fv->knee >= 0 ? json_integer(fv->knee + 1) : json_null(), "points", s->nfront);
}

static json_t *front_json(const study *s)
{
    json_t *front = json_array();
    for (int i = 0; i < s->nfront; i++) {
        const front_pt *p = &s->front[i];
        char file[64];
        snprintf(file, sizeof file, "front-%02d.yaml", i + 1);
        json_t *nr = NULL;
        json_t *mj = sbi_json_metrics(s->shape, p->ev, &nr); /* sets nr: before the pack */
        json_array_append_new(front, json_pack("{s:i, s:i, s:s, s:o, s:o, s:o, s:o}", "point",
                                               i + 1, "phase", p->phase, "design", file,
                                               "variables", sbi_json_vars(s->shape, p->ev->x),
                                               "metrics", mj, "metrics_not_reached", nr,
                                               "objective", sbi_json_num(p->f)));
    }
    return front;
}

static json_t *pareto_summary(const study *s)
{
    json_t *j = sbi_summary_common(s, s->ph[0]);
    if (s->best_ev) {
        /* best: the front point with the lowest weighted objective of the file */
        json_t *nr = NULL;
        json_object_set_new(j, "best", sbi_json_vars(s->shape, s->best_ev->x));
        json_object_set_new(j, "objective", json_real(s->res.objective));
        json_object_set_new(j, "metrics", sbi_json_metrics(s->shape, s->best_ev, &nr));
        json_object_set_new(j, "metrics_not_reached", nr);
        json_object_set_new(j, "max_constraint_violation",
                            json_real(s->res.max_constraint_violation));
        json_object_set_new(j, "feasible", json_true());
        json_object_set_new(j, "best_design", json_string("best.yaml"));
    } else {
        json_object_set_new(j, "best", json_object());
        json_object_set_new(j, "objective", json_null());
        json_object_set_new(j, "feasible", json_false());
    }
    json_t *phases = json_array();
    for (int p = 0; p < s->nph_run; p++)
        json_array_append_new(phases, phase_json(s, p));
    json_object_set_new(j, "phases", phases);
    json_object_set_new(j, "front", front_json(s));
    json_object_set_new(j, "front_points", json_integer(s->nfront));
    json_object_set_new(j, "pareto", verdict_json(s));
    json_object_set_new(j, "bounds", json_integer(s->points));
    json_object_set_new(j, "nlopt_result", json_null());
    sbi_summary_counts(j, &s->res);
    return j;
}

const sbi_study_ops sbi_pareto_ops = {
    .kind = SB_STUDY_PARETO,
    .sample_polish = 1,
    .parse = pareto_parse,
    .single = sbi_pareto_setup,
    .hash = sbi_study_hash_objective,
    .set_stop = sbi_study_set_stop_objective,
    .prepare = pareto_prepare,
    .tasks = pareto_tasks,
    .point = sbi_study_point,
    .budget = NULL, /* the bounded phases depend on the ends */
    .outputs = pareto_outputs,
    .columns = sbi_study_columns_objective,
    .results = pareto_results,
    .best_point = pareto_best_point,
    .best_from = pareto_best_from,
    .history = pareto_history,
    .tables = sbi_write_pareto_tables,
    .summary = pareto_summary,
};
