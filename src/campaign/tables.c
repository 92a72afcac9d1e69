/* tables.c: the output tables and design files of a campaign, written atomically (never half
 * a file): a study's history.csv (from its records), best.yaml and front-NN.yaml (design
 * files), a front's pareto.csv and baselines.csv, and the campaign's campaign.csv (one row per
 * study, from the results of results.c).
 * Depends on campaign_impl.h (study, results), optimizer.h, objective.h, design.h, fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <string.h>

#include "sabot/design.h"

/* A CSV field, quoted when it holds a comma, a quote or a line break. */
static void csv_text(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
    }
    fputc('"', f);
}

static void csv_num(FILE *f, double v, const char *fmt)
{
    if (isnan(v)) return; /* empty: not computed */
    fprintf(f, fmt, v);
}

int camp_open_out(sb_atomic_file *af, const char *dir, const char *name, char *err, size_t errlen)
{
    char p[SB_PATH_MAX];
    if (sb_path_join(p, sizeof p, dir, name) != SB_OK) {
        af->f = NULL;
        af->buf = NULL;
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%.60s...: path too long for %s (allowed: at most %d characters)", dir, name,
                       SB_PATH_MAX - 1);
    }
    return sb_atomic_open(af, p, err, errlen);
}

/* The memory stream's errors (no memory) and the file's (its errno) are sb_atomic_close's. */
int camp_close_out(sb_atomic_file *af, char *err, size_t errlen)
{
    return sb_atomic_close(af, err, errlen);
}

/* ---- history.csv ---- */

/* One history.csv row; shape: the optimizer the record belongs to; ncols_margin: the
 * table's margin columns (a record with fewer leaves the rest empty). */
static void history_row(FILE *f, int id, const sb_optimizer *shape, const sb_eval *ev,
                        size_t ncols_margin)
{
    size_t nv = sb_optimizer_nvars(shape), nm = sb_optimizer_nmetrics(shape),
           nc = sb_optimizer_ncons(shape);
    fprintf(f, "%d,%d,%d", id, ev->task, ev->index);
    for (size_t i = 0; i < nv; i++)
        fprintf(f, ",%.17g", ev->x[i]);
    for (size_t i = 0; i < nm; i++) {
        fputc(',', f);
        if (!isnan(ev->metrics[i]) && !ev->reached[i])
            fputs("not_reached", f);
        else
            csv_num(f, ev->metrics[i], "%.12g");
    }
    fprintf(f, ",%.12g", ev->objective);
    for (size_t i = 0; i < ncols_margin; i++) {
        fputc(',', f);
        if (i < nc) csv_num(f, ev->margins[i], "%.12g");
    }
    fprintf(f, ",%d,%s,", sb_optimizer_feasible(shape, ev), sb_eval_status_name(ev->status));
    csv_text(f, ev->reason);
    fputc('\n', f);
}

static void history_header(FILE *f, const sb_optimizer *shape, const sb_optimizer *wide)
{
    fprintf(f, "eval,start,start_eval");
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        fprintf(f, ",%s", sb_optimizer_var_name(shape, i));
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++)
        fprintf(f, ",%s", sb_optimizer_metric_name(shape, i));
    fprintf(f, ",objective");
    for (size_t i = 0; i < sb_optimizer_ncons(wide); i++)
        fprintf(f, ",margin_%s", sb_optimizer_con_name(wide, i));
    fprintf(f, ",feasible,status,reason\n");
}

/* Rows by task then evaluation: the baseline (row 0), then the starts and the
 * re-evaluation, the parameter points, or the Pareto phases. */
int write_history(const study *s, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = camp_open_out(&af, dir, "history.csv", err, errlen);
    if (st) return st;
    FILE *f = af.f;
    const sb_optimizer *wide = s->ev_opt; /* the table with the most margin columns */
    if (s->kind == SB_STUDY_OPTIMIZE) wide = s->opt;
    if (s->kind == SB_STUDY_PARETO) wide = s->nph_run > 2 ? s->ph[2] : s->ph[0];
    history_header(f, s->ev_opt, wide);
    size_t ncm = sb_optimizer_ncons(wide);
    if (s->has_base) history_row(f, 0, s->ev_opt, &s->base, ncm);
    int id = HISTORY_FIRST_ID;
    if (s->kind == SB_STUDY_OPTIMIZE) {
        for (int k = 0; k < sb_optimizer_starts(s->opt); k++)
            for (size_t i = 0; i < sb_optimizer_nrecords(s->opt, k); i++)
                history_row(f, id++, s->opt, sb_optimizer_record(s->opt, k, i), ncm);
        const sb_eval *fin = sb_optimizer_final(s->opt);
        if (fin) history_row(f, id++, s->opt, fin, ncm);
    } else if (s->kind == SB_STUDY_PARAMETER) {
        for (size_t i = 0; i < s->npts; i++)
            if (s->prec[i].mem) history_row(f, id++, s->ev_opt, &s->prec[i], ncm);
    } else {
        for (int p = 0; p < s->nph_run; p++)
            for (size_t i = 0; i < sb_optimizer_nrecords(s->ph[p], 0); i++)
                history_row(f, id++, s->ph[p], sb_optimizer_record(s->ph[p], 0, i), ncm);
    }
    return camp_close_out(&af, err, errlen);
}

/* ---- design files ---- */

int write_design(const study *s, const double *x, const char *dir, const char *file,
                 const char *suffix, char *err, size_t errlen)
{
    sb_design d;
    char e2[512];
    if (sb_objective_design_at(s->obj, x, &d, e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", file, e2);
    char name[SB_NAME_MAX];
    snprintf(name, sizeof name, "%.60s-%.60s", sb_objective_base(s->obj)->name, suffix);
    snprintf(d.name, sizeof d.name, "%s", name);
    d.source[0] = '\0';
    sb_atomic_file af;
    int st = camp_open_out(&af, dir, file, err, errlen);
    if (st) return st;
    st = sb_design_write(&d, af.f, err, errlen);
    if (st) {
        sb_atomic_abort(&af);
        return st;
    }
    return camp_close_out(&af, err, errlen);
}

/* ---- a Pareto front: pareto.csv, front-NN.yaml, baselines.csv ---- */

static void pareto_metric_cell(FILE *f, double v, int reached)
{
    fputc(',', f);
    if (!reached)
        fputs("not_reached", f);
    else
        fprintf(f, "%.12g", v);
}

/* baselines.csv: the base design, for the plot. */
static int write_baselines(const study *s, const char *dir, int ict, int isd, char *err,
                           size_t errlen)
{
    sb_atomic_file af;
    int st = camp_open_out(&af, dir, "baselines.csv", err, errlen);
    if (st) return st;
    fprintf(af.f, "design,%s,%s\n", CONTACT_METRIC, SEPARATION_METRIC);
    csv_text(af.f, sb_objective_base(s->obj)->name);
    pareto_metric_cell(af.f, s->base.metrics[ict],
                       s->base.status == SB_EVAL_OK && !isnan(s->base.metrics[ict]));
    pareto_metric_cell(af.f, s->base.metrics[isd],
                       s->base.status == SB_EVAL_OK && s->base.reached[isd]);
    fputc('\n', af.f);
    return camp_close_out(&af, err, errlen);
}

/* pareto.csv and one design file per point (front-NN.yaml), then baselines.csv. */
int write_pareto_tables(const study *s, const char *dir, char *err, size_t errlen)
{
    int isd = sb_objective_metric_index(s->obj, SEPARATION_METRIC);
    int ict = sb_objective_metric_index(s->obj, CONTACT_METRIC);
    const sb_optimizer *shape = s->ph[0];
    sb_atomic_file af;
    int st = camp_open_out(&af, dir, "pareto.csv", err, errlen);
    if (st) return st;
    fprintf(af.f, "point,phase");
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        fprintf(af.f, ",%s", sb_optimizer_var_name(shape, i));
    fprintf(af.f, ",%s,%s,objective,design\n", CONTACT_METRIC, SEPARATION_METRIC);
    for (int i = 0; i < s->nfront && !st; i++) {
        const front_pt *p = &s->front[i];
        char file[64], suffix[SB_NAME_MAX];
        snprintf(file, sizeof file, "front-%02d.yaml", i + 1);
        snprintf(suffix, sizeof suffix, "%.60s-front-%02d", s->name, i + 1);
        fprintf(af.f, "%d,%d", i + 1, p->phase);
        for (size_t k = 0; k < sb_optimizer_nvars(shape); k++)
            fprintf(af.f, ",%.17g", p->ev->x[k]);
        pareto_metric_cell(af.f, p->ev->metrics[ict], 1);
        pareto_metric_cell(af.f, p->ev->metrics[isd], p->sd_reached);
        fputc(',', af.f);
        csv_num(af.f, p->f, "%.12g");
        fprintf(af.f, ",%s\n", file);
        st = write_design(s, p->ev->x, dir, file, suffix, err, errlen);
    }
    if (st) {
        sb_atomic_abort(&af);
        return st;
    }
    st = camp_close_out(&af, err, errlen);
    if (!st && s->has_base) st = write_baselines(s, dir, ict, isd, err, errlen);
    return st;
}

/* ---- campaign.csv ---- */

const char *study_status(const study *s)
{
    if (s->failed) return "failed";
    if (s->interrupted) return "interrupted";
    if (!s->has_res || !s->res.feasible) return "infeasible";
    return "ok";
}

/* The best_variables cell: KEY=VALUE;KEY=VALUE... (at most 2047 characters). */
static void best_variables_cell(FILE *f, const sb_study_result *res)
{
    char vars[2048] = "";
    size_t used = 0;
    for (size_t i = 0; i < res->nvars; i++) {
        int w = snprintf(vars + used, sizeof vars - used, "%s%s=%.10g", used ? ";" : "",
                         res->var_names[i], res->best_x[i]);
        if (w > 0 && (size_t)w < sizeof vars - used) used += (size_t)w;
    }
    csv_text(f, vars);
}

/* The cell of metric `name` of the best point: its value, not_reached, or empty. */
static void metric_cell(FILE *f, const sb_study_result *res, const char *name)
{
    fputc(',', f);
    for (size_t k = 0; k < res->nmetrics; k++) {
        if (strcmp(res->metric_names[k], name)) continue;
        if (res->metric_not_reached[k])
            fputs("not_reached", f);
        else if (isfinite(res->metrics[k]))
            fprintf(f, "%.10g", res->metrics[k]);
        return;
    }
}

static void campaign_row(FILE *f, const study *s, const sb_objective *o0)
{
    static const sb_study_result none = {.objective = NAN, .baseline_objective = NAN};
    const sb_study_result *res = s->has_res ? &s->res : &none;
    csv_text(f, s->name);
    fprintf(f, ",%s,%s,", sb_study_kind_name(s->kind), study_status(s));
    if (isfinite(res->objective)) fprintf(f, "%.10g", res->objective);
    fputc(',', f);
    if (isfinite(res->baseline_objective)) fprintf(f, "%.10g", res->baseline_objective);
    fprintf(f, ",%d,%lld,%lld,%lld,", res->feasible, (long long)res->evaluations,
            (long long)res->failures, (long long)res->infeasible_points);
    best_variables_cell(f, res);
    for (size_t k = 0; k < sb_objective_nmetrics(o0); k++)
        metric_cell(f, res, sb_objective_metric_name(o0, k));
    fputc('\n', f);
}

int write_campaign_csv(const sb_campaign *c, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = camp_open_out(&af, dir, "campaign.csv", err, errlen);
    if (st) return st;
    /* the metric columns: every metric the objectives record (the kernel's list) */
    const sb_objective *o0 = c->studies[0].obj;
    fprintf(af.f, "study,kind,status,best_objective,baseline_objective,feasible,evaluations,"
                  "failures,infeasible_points,best_variables");
    for (size_t i = 0; i < sb_objective_nmetrics(o0); i++)
        fprintf(af.f, ",%s", sb_objective_metric_name(o0, i));
    fputc('\n', af.f);
    for (size_t i = 0; i < c->n; i++)
        campaign_row(af.f, &c->studies[i], o0);
    return camp_close_out(&af, err, errlen);
}
