/* tables.c: the output tables and design files of a study, written atomically (never half a
 * file): its history.csv (from its records), best.yaml and front-NN.yaml (design files), a
 * front's pareto.csv and baselines.csv; the report tables (campaign.csv, campaign.md,
 * sensitivity.csv) are reports.c's. Numeric columns hold numbers or nothing: a metric not
 * reached is an empty cell beside its reached flag.
 * history.csv's rows of the search are the kind's (ops->history, from the rows here).
 * Depends on campaign_impl.h, study_kind.h (sbi_hist), optimizer.h, objective.h, design.h,
 * fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "sabot/design.h"
#include "sabot/kernel.h"

/* A CSV field, quoted when it holds a comma, a quote or a line break. */
void sbi_csv_text(FILE *f, const char *s)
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

void sbi_csv_num(FILE *f, double v, const char *fmt)
{
    if (isnan(v)) return; /* empty: not computed */
    fprintf(f, fmt, v);
}

int sbi_camp_open_out(sb_atomic_file *af, const char *dir, const char *name, char *err,
                      size_t errlen)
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
int sbi_camp_close_out(sb_atomic_file *af, char *err, size_t errlen)
{
    return sb_atomic_close(af, err, errlen);
}

/* ---- history.csv ---- */

int sbi_metric_reachable(const char *name)
{
    return sb_metric_reachable(name);
}

/* One history.csv row; shape: the optimizer the record belongs to; ncols_margin: the
 * table's margin columns (a record with fewer leaves the rest empty). A metric not computed or
 * not reached is an empty cell; the reached flags follow the metrics. */
static void history_line(FILE *f, int id, const char *stage, const sb_optimizer *shape,
                         const sb_eval *ev, size_t ncols_margin)
{
    size_t nv = sb_optimizer_nvars(shape), nm = sb_optimizer_nmetrics(shape),
           nc = sb_optimizer_ncons(shape);
    fprintf(f, "%d,%d,%d,%s", id, ev->task, ev->index, stage);
    for (size_t i = 0; i < nv; i++)
        fprintf(f, ",%.17g", ev->x[i]);
    for (size_t i = 0; i < nm; i++) {
        fputc(',', f);
        if (ev->reached[i]) sbi_csv_num(f, ev->metrics[i], "%.12g");
    }
    for (size_t i = 0; i < nm; i++) {
        if (!sbi_metric_reachable(sb_optimizer_metric_name(shape, i))) continue;
        fputc(',', f);
        if (!isnan(ev->metrics[i])) fprintf(f, "%d", ev->reached[i] != 0);
    }
    fprintf(f, ",%.12g", ev->objective);
    for (size_t i = 0; i < ncols_margin; i++) {
        fputc(',', f);
        if (i < nc) sbi_csv_num(f, ev->margins[i], "%.12g");
    }
    fprintf(f, ",%d,%s,", sb_optimizer_feasible(shape, ev), sb_eval_status_name(ev->status));
    sbi_csv_text(f, ev->reason);
    fputc('\n', f);
}

static void history_header(FILE *f, const sb_optimizer *shape, const sb_optimizer *wide)
{
    fprintf(f, "eval,start,start_eval,stage");
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        fprintf(f, ",%s", sb_optimizer_var_name(shape, i));
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++)
        fprintf(f, ",%s", sb_optimizer_metric_name(shape, i));
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++)
        if (sbi_metric_reachable(sb_optimizer_metric_name(shape, i)))
            fprintf(f, ",%s_reached", sb_optimizer_metric_name(shape, i));
    fprintf(f, ",objective");
    for (size_t i = 0; i < sb_optimizer_ncons(wide); i++)
        fprintf(f, ",margin_%s", sb_optimizer_con_name(wide, i));
    fprintf(f, ",feasible,status,reason\n");
}

void sbi_history_row(sbi_hist *h, int id, const char *stage, const sb_optimizer *shape,
                     const sb_eval *ev)
{
    history_line(h->f, id, stage, shape, ev, h->ncm);
}

void sbi_history_records(sbi_hist *h, const char *stage, const sb_optimizer *shape,
                         const sb_eval *recs, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (recs[i].mem) history_line(h->f, h->id++, stage, shape, &recs[i], h->ncm);
}

void sbi_history_starts(sbi_hist *h, const char *stage, const sb_optimizer *o)
{
    for (int k = 0; k < sb_optimizer_starts(o); k++)
        for (size_t i = 0; i < sb_optimizer_nrecords(o, k); i++)
            history_line(h->f, h->id++, stage, o, sb_optimizer_record(o, k, i), h->ncm);
}

/* The table with the most margin columns: the first of the study's optimizers with the most
 * constraints (a front's bounded phases have one more; the others have the evaluator's). */
static const sb_optimizer *widest(const study *s)
{
    const sb_optimizer *w = s->ev_opt;
    if (s->opt && sb_optimizer_ncons(s->opt) > sb_optimizer_ncons(w)) w = s->opt;
    for (int p = 0; s->ph && p < s->nph_run; p++)
        if (sb_optimizer_ncons(s->ph[p]) > sb_optimizer_ncons(w)) w = s->ph[p];
    return w;
}

/* Rows by task then evaluation: the baseline (row 0), then the search as its kind has it (the
 * global sample, the starts or polishes and the re-evaluation; the parameter points; or the
 * Pareto phases); last the sensitivity points. */
int sbi_write_history(const study *s, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "history.csv", err, errlen);
    if (st) return st;
    const sb_optimizer *wide = widest(s);
    history_header(af.f, s->ev_opt, wide);
    sbi_hist h = {af.f, HISTORY_FIRST_ID, sb_optimizer_ncons(wide)};
    if (s->has_base) sbi_history_row(&h, 0, "baseline", s->ev_opt, &s->base);
    s->ops->history(&h, s);
    if (s->has_sens) sbi_history_records(&h, "sensitivity", s->ev_opt, s->sens.recs, s->sens.npts);
    return sbi_camp_close_out(&af, err, errlen);
}

/* ---- design files ---- */

/* A design file of the study's objective at x; header: a comment line above it (NULL: none). */
static int write_design_file(const study *s, const double *x, const char *dir, const char *file,
                             const char *suffix, const char *header, char *err, size_t errlen)
{
    sb_design d;
    char e2[512];
    if (sb_objective_design_at(s->obj, x, &d, e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", file, e2);
    snprintf(d.name, sizeof d.name, "%s", suffix); /* "<study>-best", "<study>-front-NN" */
    d.source[0] = '\0';
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, file, err, errlen);
    if (st) return st;
    if (header) fprintf(af.f, "# %s\n", header);
    st = sb_design_write(&d, af.f, err, errlen);
    if (st) {
        sb_atomic_abort(&af);
        return st;
    }
    return sbi_camp_close_out(&af, err, errlen);
}

int sbi_write_design(const study *s, const double *x, const char *dir, const char *file,
                     const char *suffix, char *err, size_t errlen)
{
    return write_design_file(s, x, dir, file, suffix, NULL, err, errlen);
}

/* ---- a Pareto front: pareto.csv, front-NN.yaml, baselines.csv ---- */

/* A metric cell: the value, or empty when not reached (the reached flag says which). */
static void pareto_metric_cell(FILE *f, double v, int reached)
{
    fputc(',', f);
    if (reached && isfinite(v)) fprintf(f, "%.12g", v);
}

/* The front's metric columns, then a reached flag column for each that may be not reached. */
static void pareto_metric_header(FILE *f, const front_metrics *fm)
{
    for (int k = 0; k < fm->n; k++)
        fprintf(f, ",%s", fm->name[k]);
    for (int k = 0; k < fm->n; k++)
        if (sbi_metric_reachable(fm->name[k])) fprintf(f, ",%s_reached", fm->name[k]);
}

/* A record's cells under pareto_metric_header (ok: the record has values). */
static void pareto_metric_row(FILE *f, const front_metrics *fm, const sb_eval *ev, int ok)
{
    for (int k = 0; k < fm->n; k++) {
        double v = ev->metrics[fm->idx[k]];
        int reached = sbi_metric_reachable(fm->name[k]) ? ev->reached[fm->idx[k]] : !isnan(v);
        pareto_metric_cell(f, v, ok && reached);
    }
    for (int k = 0; k < fm->n; k++)
        if (sbi_metric_reachable(fm->name[k])) fprintf(f, ",%d", ok && ev->reached[fm->idx[k]]);
}

/* baselines.csv: the base design, for the plot. */
static int write_baselines(const study *s, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "baselines.csv", err, errlen);
    if (st) return st;
    fputs("design", af.f);
    pareto_metric_header(af.f, &s->fm);
    fputc('\n', af.f);
    sbi_csv_text(af.f, sb_objective_base(s->obj)->name);
    pareto_metric_row(af.f, &s->fm, &s->base, s->base.status == SB_EVAL_OK);
    fputc('\n', af.f);
    return sbi_camp_close_out(&af, err, errlen);
}

/* pareto.csv and one design file per point (front-NN.yaml, its first line the point and the
 * front's verdict), then baselines.csv. */
int sbi_write_pareto_tables(const study *s, const char *dir, char *err, size_t errlen)
{
    const sb_optimizer *shape = s->ph[0];
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "pareto.csv", err, errlen);
    if (st) return st;
    fprintf(af.f, "point,phase");
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        fprintf(af.f, ",%s", sb_optimizer_var_name(shape, i));
    pareto_metric_header(af.f, &s->fm);
    fputs(",objective,design\n", af.f);
    for (int i = 0; i < s->nfront && !st; i++) {
        const front_pt *p = &s->front[i];
        char file[64], suffix[SB_NAME_MAX], header[1200];
        snprintf(file, sizeof file, "front-%02d.yaml", i + 1);
        snprintf(suffix, sizeof suffix, "%.100s-front-%02d", s->name, i + 1);
        snprintf(header, sizeof header, "point %d of %d of the front of study %.100s: %s", i + 1,
                 s->nfront, s->name, s->fv.text);
        fprintf(af.f, "%d,%d", i + 1, p->phase);
        for (size_t k = 0; k < sb_optimizer_nvars(shape); k++)
            fprintf(af.f, ",%.17g", p->ev->x[k]);
        pareto_metric_row(af.f, &s->fm, p->ev, 1);
        fputc(',', af.f);
        sbi_csv_num(af.f, p->f, "%.12g");
        fprintf(af.f, ",%s\n", file);
        st = write_design_file(s, p->ev->x, dir, file, suffix, header, err, errlen);
    }
    if (st) {
        sb_atomic_abort(&af);
        return st;
    }
    st = sbi_camp_close_out(&af, err, errlen);
    if (!st && s->has_base) st = write_baselines(s, dir, err, errlen);
    return st;
}
