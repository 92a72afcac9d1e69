/* study_parameter.c: the study kind `parameter` (docs/optimizer.md), a parameter study of an
 * objective file: its campaign-file fields (a grid with its points per variable, or a Latin
 * hypercube with its number of points, over design number keys), its points (sampling.c) as
 * tasks of phase 1 beside the baseline, then the sensitivities at its best point; its best
 * point (the best of its points), its history rows and its summary.json. Its table of
 * operations is sbi_parameter_ops (study_kind.h).
 * Depends on study_kind.h (study, phases, sampling, results, tables, summary, study_outputs),
 * objective.h, design.h (the number keys it may sweep), keytable.h, yamlutil.h, jansson. */
#include "campaign/study_kind.h"

#include <jansson.h>
#include <math.h>
#include <string.h>

#include "core/yamlutil.h"
#include "sabot/design.h"

/* One variable of a parameter study: variables.KEY = {lower, upper[, points]} (grid) or
 * {lower, upper} (lhs), in the key's units. */
typedef struct pvar_row {
    double lower, upper;
    int points;
} pvar_row;
static const sb_key pvar_grid_keys[] = {
    SB_KEY_REAL("lower", pvar_row, lower, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "lower bound, in the key's units"),
    SB_KEY_REAL("upper", pvar_row, upper, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "upper bound, above lower"),
    SB_KEY_INT("points", pvar_row, points, 2, 1000, SB_KEY_REQUIRED,
               "grid points, both bounds included"),
};
static const sb_keytable pvar_grid_table = {pvar_grid_keys, SB_NKEYS(pvar_grid_keys), NULL};
/* lhs: the same rows but the last (points) */
static const sb_keytable pvar_lhs_table = {pvar_grid_keys, SB_NKEYS(pvar_grid_keys) - 1, NULL};

/* The study's table depends on its sampling: a grid takes its points per variable, a Latin
 * hypercube its total number of points. */
static const char *const samplings[] = {"grid", "lhs", NULL};
#define ROW_SAMPLING                                                                               \
    SB_KEY_ENUM("sampling", study_row, sampling, samplings, 0, "grid (default) or lhs")
static const sb_key grid_keys[] = {ROW_NAME, ROW_KIND, ROW_OBJECTIVE, ROW_SAMPLING, ROW_SEED};
static const char *const grid_extra[] = {"points", "variables", NULL}; /* points: refused */
static const sb_key lhs_keys[] = {
    ROW_NAME,
    ROW_KIND,
    ROW_OBJECTIVE,
    ROW_SAMPLING,
    ROW_SEED,
    SB_KEY_INT("points", study_row, points, 2, MAX_PARAM_POINTS, SB_KEY_REQUIRED,
               "Latin-hypercube points"),
};
static const char *const lhs_extra[] = {"variables", NULL};
static const sb_keytable grid_table = {grid_keys, SB_NKEYS(grid_keys), grid_extra};
static const sb_keytable lhs_table = {lhs_keys, SB_NKEYS(lhs_keys), lhs_extra};

/* One variable of a parameter study: variables.KEY = {lower, upper[, points]}. *total: the
 * grid's points so far. */
static int parse_param_var(sb_ynode vn, const char *key, size_t j, study *s, size_t *total,
                           char *err, size_t errlen)
{
    char f[160];
    snprintf(f, sizeof f, "variables.%s", key);
    if (sb_design_key_is_integer(key))
        return sb_yerr(vn, f, err, errlen,
                       "an integer parameter cannot be a sampled variable (allowed: a "
                       "real-valued key; set it in the objective's fixed:)");
    if (!sb_ynode_is_map(vn))
        return sb_yerr(vn, f, err, errlen, "expected {lower: ..., upper: ...%s}",
                       s->lhs ? "" : ", points: ...");
    pvar_row row = {0, 0, 0};
    int st = sb_keytable_apply(vn, s->lhs ? &pvar_lhs_table : &pvar_grid_table, f, &row, NULL, err,
                               errlen);
    if (st) return st;
    if (!(row.upper > row.lower))
        return sb_yerr(sb_ymap_get(vn, "upper"), f, err, errlen,
                       "upper %g is not above lower %g (allowed: lower < upper)", row.upper,
                       row.lower);
    snprintf(s->pkeys[j], KEY_MAX, "%s", key);
    s->plo[j] = row.lower;
    s->phi[j] = row.upper;
    s->pgrid[j] = row.points;
    if (!s->lhs) *total *= (size_t)row.points;
    if (*total > MAX_PARAM_POINTS)
        return sb_yerr(vn, f, err, errlen,
                       "the grid has more than %d points (allowed: fewer, or sampling: lhs)",
                       MAX_PARAM_POINTS);
    return SB_OK;
}

/* The variables of a parameter study (s->lhs and s->npoints are set). */
static int parse_variables(sb_ynode item, const char *ctx, study *s, char *err, size_t errlen)
{
    sb_ynode vars;
    int st = sb_ymap_require_map(item, "variables", ctx, &vars, err, errlen);
    if (st) return st;
    st = sb_ymap_check_keys(vars, sb_design_number_keys(), "variables", err, errlen);
    if (st) return st;
    size_t n = sb_ymap_len(vars);
    if (n == 0 || n > MAX_PARAM_VARS)
        return sb_yerr(vars, "variables", err, errlen, "%zu keys (allowed: 1 .. %d)", n,
                       MAX_PARAM_VARS);
    size_t total = 1;
    for (size_t j = 0; j < n; j++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(vars, j, &kn, &vn);
        st = parse_param_var(vn, key, j, s, &total, err, errlen);
        if (st) return st;
    }
    s->npv = n;
    const char *keys[MAX_PARAM_VARS];
    for (size_t j = 0; j < n; j++)
        keys[j] = s->pkeys[j];
    char e2[512];
    if (sb_objective_set_variables(s->obj, n, keys, s->plo, s->phi, e2, sizeof e2))
        return sb_yerr(vars, "variables", err, errlen, "%s", e2);
    return SB_OK;
}

static int parameter_parse(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx,
                           const char *ctx, study *s, char *err, size_t errlen)
{
    const char *sampling = sb_ynode_scalar(sb_ymap_get(item, "sampling")); /* NULL: absent */
    const sb_keytable *t = sampling && !strcmp(sampling, "lhs") ? &lhs_table : &grid_table;
    study_row row;
    int st = sbi_study_read_row(c, dir, item, idx, ctx, t, &row, s, err, errlen);
    if (st) return st;
    s->lhs = row.sampling == 1;
    s->npoints = row.points;
    sb_ynode pn = sb_ymap_get(item, "points");
    if (!s->lhs && sb_ynode_present(pn))
        return sb_yerr(pn, "points", err, errlen,
                       "a grid takes its points per variable (allowed: variables.KEY.points, "
                       "or sampling: lhs)");
    return parse_variables(item, ctx, s, err, errlen);
}

static int parameter_single(study *s, char *err, size_t errlen)
{
    (void)s;
    return sb_fail(err, errlen, SB_ERR_INPUT, "a parameter study needs a campaign file");
}

static size_t parameter_budget(const study *s)
{
    return s->npts;
}

static int parameter_prepare(crun *r, study *s, char *err, size_t errlen)
{
    int st = sbi_study_prepare_objective(r, s, err, errlen);
    if (!st && sbi_sampling_points(s)) st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    return st;
}

/* 1: the baseline and the points; 4: the sensitivities. */
static int parameter_tasks(crun *r, study *s, int phase, sbi_tasks *l, char *err, size_t errlen)
{
    if (phase == 1) {
        sbi_phase_log_start(r, s, s->lhs ? "latin hypercube" : "grid");
        int st = sbi_tasks_add(l, (task){.s = s, .kind = T_BASELINE});
        return st ? st : sbi_tasks_points(l, s);
    }
    return phase == CAMP_NPHASES ? sbi_phase_sensitivity(s, l, err, errlen) : SB_OK;
}

static void parameter_results(study *s)
{
    sb_study_result *res = &s->res;
    int feas = 0;
    double viol = 0;
    long b = sbi_records_best(s->ev_opt, s->prec, s->npts, &feas, &viol);
    s->shape = s->ev_opt;
    if (b >= 0) {
        s->best_id = HISTORY_FIRST_ID;
        for (long i = 0; i < b; i++)
            s->best_id += s->prec[i].mem != NULL;
        s->best_ev = &s->prec[b];
        res->objective = s->best_ev->objective;
        res->feasible = feas;
        res->max_constraint_violation = viol;
    }
    res->algorithm = s->lhs ? "latin-hypercube" : "grid";
    res->algorithm_note = "";
    res->strategy = res->algorithm;
    for (size_t i = 0; i < s->npts; i++) {
        if (!s->prec[i].mem) continue;
        res->evaluations++;
        res->failures += s->prec[i].status == SB_EVAL_FAILURE;
        res->infeasible_points += s->prec[i].status == SB_EVAL_INFEASIBLE;
    }
}

static const sb_eval *parameter_best_point(study *s, const sb_optimizer **shape)
{
    int feas = 0;
    double viol = 0;
    long b = sbi_records_best(s->ev_opt, s->prec, s->npts, &feas, &viol);
    *shape = s->ev_opt;
    return b >= 0 ? &s->prec[b] : NULL;
}

static void parameter_best_from(const study *s, char *buf, size_t len)
{
    if (s->best_id >= 0) snprintf(buf, len, "point %d", s->best_id - HISTORY_FIRST_ID);
}

static void parameter_history(sbi_hist *h, const study *s)
{
    sbi_history_records(h, "point", s->ev_opt, s->prec, s->prec ? s->npts : 0);
}

static json_t *parameter_summary(const study *s)
{
    json_t *j = sbi_summary_common(s, NULL);
    sbi_summary_best(j, s);
    json_object_set_new(j, "sampling", json_string(s->lhs ? "lhs" : "grid"));
    json_object_set_new(j, "algorithm", json_string(s->res.algorithm));
    json_object_set_new(j, "nlopt_result", json_null());
    json_object_set_new(j, "points", json_integer((json_int_t)s->npts));
    sbi_summary_counts(j, &s->res);
    return j;
}

const sbi_study_ops sbi_parameter_ops = {
    .kind = SB_STUDY_PARAMETER,
    .sample_polish = 0,
    .parse = parameter_parse,
    .single = parameter_single,
    .hash = sbi_study_hash_objective,
    .set_stop = sbi_study_set_stop_objective,
    .prepare = parameter_prepare,
    .tasks = parameter_tasks,
    .point = sbi_study_point,
    .budget = parameter_budget,
    .outputs = sbi_study_outputs,
    .columns = sbi_study_columns_objective,
    .results = parameter_results,
    .best_point = parameter_best_point,
    .best_from = parameter_best_from,
    .history = parameter_history,
    .summary = parameter_summary,
};
