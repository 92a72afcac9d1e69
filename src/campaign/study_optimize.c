/* study_optimize.c: the study kind `optimize` (docs/optimizer.md), an optimisation of an
 * objective file: its campaign-file fields, its optimizer (its starts, or the polishes of the
 * sample-polish strategy after the global sample), its tasks by phase (the baseline and the
 * sample or the starts; the polishes from the best sample points; the re-evaluation of the
 * optimum; the sensitivities), its best point (the best record of its starts, reported through
 * its re-evaluation), its history rows and its summary.json. Its table of operations is
 * sbi_optimize_ops (study_kind.h).
 * Depends on study_kind.h (study, phases, strategy, tables, summary, study_outputs),
 * optimizer.h, objective.h, jansson. */
#include "campaign/study_kind.h"

#include <assert.h>
#include <jansson.h>
#include <math.h>

static const sb_key optimize_keys[] = {
    ROW_NAME,
    ROW_KIND,
    ROW_OBJECTIVE,
    SB_KEY_INT("starts", study_row, starts, 1, 1000, 0,
               "starts (k >= 1 from seeded points); sample-polish: the polishes"),
    ROW_SEED,
    ROW_MAXEVAL,
    ROW_SAMPLE,
};
static const sb_keytable optimize_table = {optimize_keys, SB_NKEYS(optimize_keys), NULL};

static int optimize_parse(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx,
                          const char *ctx, study *s, char *err, size_t errlen)
{
    study_row row;
    return sbi_study_read_row(c, dir, item, idx, ctx, &optimize_table, &row, s, err, errlen);
}

static int optimize_single(study *s, char *err, size_t errlen)
{
    (void)s;
    (void)err;
    (void)errlen;
    return SB_OK;
}

/* The optimizer's starts: the polishes of sample-polish, else the file's (or the override). */
static int starts_of(const study *s)
{
    const sb_method *m = sb_objective_method(s->obj);
    return sbi_study_uses_sample(s) ? s->polish : (s->starts > 0 ? s->starts : m->starts);
}

static size_t optimize_budget(const study *s)
{
    const sb_method *m = sb_objective_method(s->obj);
    int maxeval = s->maxeval > 0 ? s->maxeval : m->maxeval;
    int starts = starts_of(s);
    size_t sample = sbi_study_uses_sample(s) ? s->npts : 0;
    /* each start's refining session, then the re-evaluation and the 2 per variable of the
     * sensitivities (they may stop short: the line's count then passes it, without an ETA) */
    size_t refine = m->refine_algorithm[0] ? (size_t)m->refine_maxeval : 0;
    size_t after = 1 + 2 * sb_objective_nvars(s->obj);
    return maxeval > 0
               ? sample + ((size_t)maxeval + refine) * (size_t)(starts > 0 ? starts : 1) + after
               : 0;
}

static int optimize_prepare(crun *r, study *s, char *err, size_t errlen)
{
    int st = sbi_study_prepare_objective(r, s, err, errlen);
    if (st) return st;
    char e2[1024];
    s->opt =
        sbi_study_optimizer(r, s, 0, &s->opt_ctx, sb_objective_evaluate, s->obj, e2, sizeof e2);
    if (!s->opt || sb_optimizer_set_starts(s->opt, starts_of(s), e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    if (sbi_study_uses_sample(s) && sbi_strategy_sample(s))
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    return SB_OK;
}

/* 1: the baseline, the sample or the starts; 2: the polishes from the best sample points;
 * 3: the re-evaluation of the optimum; 4: the sensitivities. */
static int optimize_tasks(crun *r, study *s, int phase, sbi_tasks *l, char *err, size_t errlen)
{
    int st = SB_OK;
    switch (phase) {
    case 1:
        sbi_phase_log_start(r, s, sb_optimizer_algorithm_desc(s->opt));
        st = sbi_tasks_add(l, (task){.s = s, .kind = T_BASELINE});
        if (st) return st;
        return sbi_study_uses_sample(s) ? sbi_tasks_points(l, s) : sbi_tasks_starts(l, s);
    case 2:
        if (!sbi_study_uses_sample(s)) return SB_OK;
        st = sbi_strategy_starts(s->opt, s->prec, s->npts, NULL, NULL, err, errlen);
        return st ? st : sbi_tasks_starts(l, s);
    case 3:
        return sbi_tasks_add(l, (task){.s = s, .kind = T_FINAL});
    default:
        return sbi_phase_sensitivity(s, l, err, errlen);
    }
}

static int optimize_outputs(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    if (!sb_optimizer_final(s->opt))
        sb_optimizer_finish(s->opt, 0, NULL, 0); /* the best so far, no re-evaluation */
    return sbi_study_outputs(r, s, dir, err, errlen);
}

static void optimize_results(study *s)
{
    sb_study_result *res = &s->res;
    int bstart = -1, feas = 0;
    double viol = 0;
    const sb_eval *best = sb_optimizer_best(s->opt, &bstart, &feas, &viol);
    const sb_eval *fin = sb_optimizer_final(s->opt);
    s->shape = s->opt;
    s->best_rec = best;
    s->best_start = bstart;
    if (best) {
        int id = HISTORY_FIRST_ID; /* history.csv: the baseline, the sample, then the starts */
        for (size_t i = 0; s->prec && i < s->npts; i++)
            id += s->prec[i].mem != NULL;
        for (int j = 0; j < bstart; j++)
            id += (int)sb_optimizer_nrecords(s->opt, j);
        for (size_t i = 0; i < sb_optimizer_nrecords(s->opt, bstart); i++)
            if (sb_optimizer_record(s->opt, bstart, i) == best) s->best_id = id + (int)i;
        assert(s->best_id >= HISTORY_FIRST_ID); /* the best is one of its start's records */
        /* the reported metrics are those of the re-evaluation when there is one */
        s->best_ev = fin ? fin : best;
        res->objective = s->best_ev->objective;
        res->feasible = feas;
        res->max_constraint_violation = viol;
        res->nlopt_result = sb_optimizer_result_name(sb_optimizer_start_result(s->opt, bstart));
    }
    res->algorithm = sb_optimizer_algorithm_desc(s->opt);
    res->algorithm_note = sb_optimizer_algorithm_note(s->opt);
    res->refine_algorithm = sb_optimizer_refine_desc(s->opt);
    sb_optimizer_counts(s->opt, &res->evaluations, &res->failures, &res->infeasible_points);
}

static const sb_eval *optimize_best_point(study *s, const sb_optimizer **shape)
{
    int feas = 0;
    double viol = 0;
    *shape = s->opt;
    return sb_optimizer_best(s->opt, NULL, &feas, &viol);
}

static void optimize_best_from(const study *s, char *buf, size_t len)
{
    if (s->best_start >= 0)
        snprintf(buf, len, "%s %d", sbi_study_uses_sample(s) ? "polish" : "start", s->best_start);
}

/* The sample (sample-polish), the starts or polishes, the re-evaluation. */
static void optimize_history(sbi_hist *h, const study *s)
{
    sbi_history_records(h, "sample", s->ev_opt, s->prec, s->prec ? s->npts : 0);
    sbi_history_starts(h, sbi_study_uses_sample(s) ? "polish" : "start", s->opt);
    const sb_eval *fin = sb_optimizer_final(s->opt);
    if (fin) sbi_history_row(h, h->id++, "final", s->opt, fin);
}

static int same_record(const sb_optimizer *shape, const sb_eval *a, const sb_eval *b)
{
    if (a->objective != b->objective || a->status != b->status) return 0;
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++)
        if (!(a->metrics[i] == b->metrics[i] || (isnan(a->metrics[i]) && isnan(b->metrics[i]))))
            return 0;
    return 1;
}

static json_t *optimize_summary(const study *s)
{
    json_t *j = sbi_summary_common(s, s->opt);
    const sb_eval *fin = sb_optimizer_final(s->opt);
    sbi_summary_best(j, s);
    json_object_set_new(j, "reevaluated", json_boolean(fin != NULL));
    if (fin)
        json_object_set_new(j, "reevaluation_matches",
                            json_boolean(same_record(s->opt, fin, s->best_rec)));
    json_object_set_new(j, "nlopt_result",
                        s->res.nlopt_result ? json_string(s->res.nlopt_result) : json_null());
    json_t *starts = json_array();
    for (int k = 0; k < sb_optimizer_starts(s->opt); k++) {
        double bk = NAN;
        for (size_t i = 0; i < sb_optimizer_nrecords(s->opt, k); i++) {
            const sb_eval *ev = sb_optimizer_record(s->opt, k, i);
            if (sb_optimizer_feasible(s->opt, ev) && !(ev->objective >= bk)) bk = ev->objective;
        }
        json_array_append_new(starts,
                              json_pack("{s:i, s:o, s:i, s:o}", "start", k, "nlopt_result",
                                        sbi_json_nlopt_name(sb_optimizer_start_result(s->opt, k)),
                                        "evaluations", (int)sb_optimizer_nrecords(s->opt, k),
                                        "best_feasible_objective", sbi_json_num(bk)));
    }
    json_object_set_new(j, "starts", starts);
    sbi_summary_counts(j, &s->res);
    return j;
}

const sbi_study_ops sbi_optimize_ops = {
    .kind = SB_STUDY_OPTIMIZE,
    .sample_polish = 1,
    .parse = optimize_parse,
    .single = optimize_single,
    .hash = sbi_study_hash_objective,
    .set_stop = sbi_study_set_stop_objective,
    .prepare = optimize_prepare,
    .tasks = optimize_tasks,
    .point = sbi_study_point,
    .budget = optimize_budget,
    .outputs = optimize_outputs,
    .columns = sbi_study_columns_objective,
    .results = optimize_results,
    .best_point = optimize_best_point,
    .best_from = optimize_best_from,
    .history = optimize_history,
    .summary = optimize_summary,
};
