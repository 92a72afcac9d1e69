/* reports.c: the tables an engineer puts in a report, from the results of results.c:
 * - DIR/campaign.csv: one row per study, in file order: its status and objective, one column
 *   per design variable of any study (empty where a study does not vary it), the seated
 *   coefficients of its best design, every metric (units in the names, empty when not
 *   reached, with a reached flag) - numbers or nothing in numeric columns;
 * - DIR/campaign.md: the same as a Markdown table (the main metrics, an uncertainty study's
 *   statistics), in the units a person reads (units.h: ms, mm, g, deg, m/s, N s, MPa), with a
 *   note per study on its variables at bounds, active constraints and flat objective;
 * - DIR/<study>/sensitivity.csv: d(quantity)/d(variable) at the best point, its step, scheme
 *   and units (the files' units, SI or the key's own), and the change over the variable's
 *   range.
 * A study's columns are those its kind names (ops->columns).
 * Depends on campaign_impl.h, study_kind.h (results, strategy, tables), objective.h, units.h,
 * fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "sabot/units.h"

/* ---- units from names (units.h, the figures' table) ---- */

/* The unit of quantity or design key `name` in the files ("1": none). A margin (margin_NAME)
 * is in its constraint's unit: a response constraint's (METRIC_min, METRIC_max, @CASE) is its
 * metric's. */
static void si_unit_of(const char *name, char *buf, size_t len)
{
    char m[256];
    if (!strncmp(name, "margin_", 7)) name += 7;
    snprintf(m, sizeof m, "%.*s", (int)strcspn(name, "@"), name);
    size_t n = strlen(m);
    sb_quantity q;
    sb_quantity_of(m, NULL, &q);
    if (!q.si_unit[0] && n > 4 && (!strcmp(m + n - 4, "_min") || !strcmp(m + n - 4, "_max"))) {
        m[n - 4] = '\0';
        sb_quantity_of(m, NULL, &q);
    }
    snprintf(buf, len, "%s", q.si_unit[0] ? q.si_unit : "1");
}

/* ---- the columns: every study's variables and metrics, in study order ---- */

typedef struct columns {
    const char **vars, **metrics;
    size_t nv, nm;
} columns;

static int add_unique(const char **list, size_t *n, const char *name)
{
    for (size_t i = 0; i < *n; i++)
        if (!strcmp(list[i], name)) return 0;
    list[(*n)++] = name;
    return 1;
}

/* The names of one kind of column (metrics 0: variables) of every study, the first of each
 * name only; scratch: room for any study's. */
static void add_columns(const sb_campaign *c, int metrics, const char **list, size_t *n,
                        const char **scratch)
{
    for (size_t i = 0; i < c->n; i++) {
        const study *s = &c->studies[i];
        size_t k = s->ops->columns(s, metrics, scratch);
        for (size_t j = 0; j < k; j++)
            add_unique(list, n, scratch[j]);
    }
}

static int columns_of(const sb_campaign *c, columns *cols)
{
    size_t cv = 0, cm = 0, most = 0;
    for (size_t i = 0; i < c->n; i++) {
        const study *s = &c->studies[i];
        size_t v = s->ops->columns(s, 0, NULL), m = s->ops->columns(s, 1, NULL);
        cv += v;
        cm += m;
        most = v > most ? v : most;
        most = m > most ? m : most;
    }
    cols->vars = calloc(cv + 1, sizeof *cols->vars);
    cols->metrics = calloc(cm + 1, sizeof *cols->metrics);
    const char **scratch = calloc(most + 1, sizeof *scratch);
    cols->nv = cols->nm = 0;
    int st = cols->vars && cols->metrics && scratch ? SB_OK : SB_ERR_NOMEM;
    if (!st) add_columns(c, 0, cols->vars, &cols->nv, scratch);
    if (!st) add_columns(c, 1, cols->metrics, &cols->nm, scratch);
    free(scratch);
    return st;
}

static void columns_free(columns *cols)
{
    free(cols->vars);
    free(cols->metrics);
}

/* The best point's value of variable `name` (NAN: not a variable of the study, or none). */
static double var_value(const sb_study_result *res, const char *name)
{
    for (size_t k = 0; k < res->nvars; k++)
        if (!strcmp(res->var_names[k], name)) return res->best_x[k];
    return NAN;
}

/* The best point's metric `name`: value (NAN: none or not reached) and reached flag (-1: no
 * such metric or not computed). */
static double metric_value(const sb_study_result *res, const char *name, int *reached)
{
    *reached = -1;
    for (size_t k = 0; k < res->nmetrics; k++) {
        if (strcmp(res->metric_names[k], name)) continue;
        if (isnan(res->metrics[k])) return NAN;
        *reached = !res->metric_not_reached[k];
        return *reached ? res->metrics[k] : NAN;
    }
    return NAN;
}

static int write_campaign_md(const sb_campaign *c, const columns *cols, const char *dir, char *err,
                             size_t errlen);

/* ---- campaign.csv ---- */

static void list_cell(FILE *f, const char *const *a, const char *const *b, size_t n)
{
    char buf[2048];
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < n; i++) {
        int w = snprintf(buf + used, sizeof buf - used, "%s%s%s%s", i ? " " : "", a[i],
                         b ? ":" : "", b ? b[i] : "");
        if (w < 0 || (size_t)w >= sizeof buf - used) break;
        used += (size_t)w;
    }
    fputc(',', f);
    sbi_csv_text(f, buf);
}

static void campaign_row(FILE *f, const study *s, const columns *cols)
{
    static const sb_study_result none = {
        .objective = NAN, .baseline_objective = NAN, .coeffs = {NAN, NAN, NAN}};
    const sb_study_result *res = s->has_res ? &s->res : &none;
    sbi_csv_text(f, s->name);
    fprintf(f, ",%s,%s,%s,%d,", sb_study_kind_name(s->kind), res->strategy ? res->strategy : "",
            sbi_study_status(s), res->feasible);
    sbi_csv_num(f, res->objective, "%.10g");
    fputc(',', f);
    sbi_csv_num(f, res->baseline_objective, "%.10g");
    fprintf(f, ",%lld,%lld,%lld", (long long)res->evaluations, (long long)res->failures,
            (long long)res->infeasible_points);
    list_cell(f, res->at_bound_vars, res->at_bound_sides, res->nat_bounds);
    list_cell(f, res->active_constraints, NULL, res->nactive);
    for (size_t i = 0; i < cols->nv; i++) {
        fputc(',', f);
        sbi_csv_num(f, var_value(res, cols->vars[i]), "%.10g");
    }
    for (int k = 0; k < 3; k++) {
        fputc(',', f);
        sbi_csv_num(f, res->coeffs[k], "%.6g");
    }
    for (size_t i = 0; i < cols->nm; i++) {
        int reached;
        fputc(',', f);
        sbi_csv_num(f, metric_value(res, cols->metrics[i], &reached), "%.10g");
    }
    for (size_t i = 0; i < cols->nm; i++) {
        if (!sbi_metric_reachable(cols->metrics[i])) continue;
        int reached;
        metric_value(res, cols->metrics[i], &reached);
        fputc(',', f);
        if (reached >= 0) fprintf(f, "%d", reached);
    }
    fputc('\n', f);
}

int sbi_write_campaign_csv(const sb_campaign *c, const char *dir, char *err, size_t errlen)
{
    columns cols;
    if (columns_of(c, &cols)) {
        columns_free(&cols);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "campaign.csv", err, errlen);
    if (!st) {
        fprintf(af.f, "study,kind,strategy,status,feasible,best_objective,baseline_objective,"
                      "evaluations,failures,infeasible_points,variables_at_bounds,"
                      "active_constraints");
        for (size_t i = 0; i < cols.nv; i++)
            fprintf(af.f, ",%s", cols.vars[i]);
        fprintf(af.f, ",C_D,C_L,C_M");
        for (size_t i = 0; i < cols.nm; i++)
            fprintf(af.f, ",%s", cols.metrics[i]);
        for (size_t i = 0; i < cols.nm; i++)
            if (sbi_metric_reachable(cols.metrics[i]))
                fprintf(af.f, ",%s_reached", cols.metrics[i]);
        fputc('\n', af.f);
        for (size_t i = 0; i < c->n; i++)
            campaign_row(af.f, &c->studies[i], &cols);
        st = sbi_camp_close_out(&af, err, errlen);
    }
    if (!st) st = write_campaign_md(c, &cols, dir, err, errlen);
    columns_free(&cols);
    return st;
}

/* ---- campaign.md ---- */

/* The metrics of the Markdown table (each case of a multi-case objective): the report's, and
 * the three statistics of an uncertainty study (uq_campaign.c). */
static const char *const md_metrics[] = {"contact_time_s",
                                         "separation_distance_m",
                                         "max_theta_deg",
                                         "axial_velocity_lost_mps",
                                         "penetration_integral_m_s",
                                         "min_contact_clearance_m",
                                         "min_clearance_after_separation_m",
                                         "contact_impulse_Ns",
                                         "peak_contact_force_N",
                                         "mass_kg",
                                         "strength_margin",
                                         "dart_impulse_mean_Ns",
                                         "dart_impulse_p95_Ns",
                                         "contact_probability",
                                         NULL};

static int md_metric(const char *name)
{
    for (size_t i = 0; md_metrics[i]; i++) {
        size_t n = strlen(md_metrics[i]);
        if (!strncmp(name, md_metrics[i], n) && (name[n] == '\0' || name[n] == '@')) return 1;
    }
    return 0;
}

static void md_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, " %.4g |", v);
    else
        fputs(" |", f);
}

/* Column `name` of the Markdown table: its header in the unit a person reads (units.h) and the
 * factor to it from the files' value. */
static double md_column_head(const char *name, char *h, size_t len)
{
    sb_quantity q;
    sb_quantity_of(name, NULL, &q);
    sb_quantity_header(&q, h, len);
    return q.factor;
}

/* One study's note: status, variables at bounds, active constraints, flatness, a front's
 * verdict. */
static void md_note(FILE *f, const study *s)
{
    const sb_study_result *r = &s->res;
    fprintf(f, "- **%s** (%s, %s):", s->name, sb_study_kind_name(s->kind), sbi_study_status(s));
    if (r->nat_bounds) {
        fputs(" at a bound:", f);
        for (size_t i = 0; i < r->nat_bounds; i++)
            fprintf(f, "%s %s (%s)", i ? "," : "", r->at_bound_vars[i], r->at_bound_sides[i]);
        fputc(';', f);
    }
    if (r->nactive) {
        fputs(" active:", f);
        for (size_t i = 0; i < r->nactive; i++)
            fprintf(f, "%s %s (%s)", i ? "," : "", r->active_constraints[i], r->active_kinds[i]);
        fputc(';', f);
    }
    if (!r->nat_bounds && !r->nactive) fputs(" no variable at a bound, no active constraint;", f);
    if (r->flat) fputs(" the objective is flat: not an optimum;", f);
    fprintf(f, " %zu evaluations.", r->evaluations);
    if (r->front_verdict) fprintf(f, " Front: %s.", r->front_verdict);
    fputc('\n', f);
}

/* Metric column i in the Markdown table: the report's metrics, those of one case (METRIC@CASE)
 * in the table of the multi-case studies (per_case), the others in the main one. */
static int md_column(const columns *cols, size_t i, int per_case)
{
    const char *m = cols->metrics[i];
    return md_metric(m) && (strchr(m, '@') != NULL) == per_case;
}

/* 1 when the study records metrics per case (its objective has several). */
static int has_cases(const study *s)
{
    return s->obj && sb_objective_ncases(s->obj) > 1;
}

/* One Markdown table: every study with the variables, coefficients and the main metrics, or
 * (per_case) the multi-case studies with their metrics per case. */
static void md_table(FILE *f, const sb_campaign *c, const columns *cols, int per_case)
{
    char h[256];
    size_t ncol = per_case ? 0 : cols->nv + 3;
    fprintf(f, "| study | status | objective | baseline |");
    for (size_t i = 0; !per_case && i < cols->nv; i++) {
        md_column_head(cols->vars[i], h, sizeof h);
        fprintf(f, " %s |", h);
    }
    if (!per_case) fprintf(f, " C_D | C_L | C_M |");
    for (size_t i = 0; i < cols->nm; i++)
        if (md_column(cols, i, per_case)) {
            md_column_head(cols->metrics[i], h, sizeof h);
            fprintf(f, " %s |", h);
            ncol++;
        }
    fputs("\n|:--|:--|--:|--:|", f);
    for (size_t i = 0; i < ncol; i++)
        fputs("--:|", f);
    fputc('\n', f);
    for (size_t k = 0; k < c->n; k++) {
        const study *s = &c->studies[k];
        const sb_study_result *r = &s->res;
        if (per_case && !has_cases(s)) continue;
        fprintf(f, "| %s | %s |", s->name, sbi_study_status(s));
        md_num(f, r->objective);
        md_num(f, r->baseline_objective);
        for (size_t i = 0; !per_case && i < cols->nv; i++)
            md_num(f, var_value(r, cols->vars[i]) * md_column_head(cols->vars[i], h, sizeof h));
        for (int j = 0; !per_case && j < 3; j++)
            md_num(f, r->coeffs[j]);
        for (size_t i = 0; i < cols->nm; i++) {
            if (!md_column(cols, i, per_case)) continue;
            int reached;
            double v = metric_value(r, cols->metrics[i], &reached);
            if (reached == 0)
                fputs(" not reached |", f);
            else
                md_num(f, v * md_column_head(cols->metrics[i], h, sizeof h));
        }
        fputc('\n', f);
    }
}

static int write_campaign_md(const sb_campaign *c, const columns *cols, const char *dir, char *err,
                             size_t errlen)
{
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "campaign.md", err, errlen);
    if (st) return st;
    FILE *f = af.f;
    md_table(f, c, cols, 0);
    fputs("\nC_D, C_L, C_M: seated, zero incidence, of each best design (S_ref = pi R_b^2, "
          "L_ref = L, moment about the CG, positive nose-up). Empty: not a variable of the "
          "study, or not computed (a study evaluated in several cases has its metrics per case "
          "below).\n\n",
          f);
    int any = 0;
    for (size_t k = 0; k < c->n; k++)
        any |= has_cases(&c->studies[k]);
    if (any) {
        md_table(f, c, cols, 1);
        fputc('\n', f);
    }
    for (size_t k = 0; k < c->n; k++)
        md_note(f, &c->studies[k]);
    return sbi_camp_close_out(&af, err, errlen);
}

/* ---- sensitivity.csv ---- */

int sbi_write_sensitivity(const study *s, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = sbi_camp_open_out(&af, dir, "sensitivity.csv", err, errlen);
    if (st) return st;
    FILE *f = af.f;
    const sens_plan *p = &s->sens;
    fprintf(f, "variable,value,lower,upper,step,scheme,quantity,quantity_value,derivative,unit,"
               "change_over_range\n");
    for (size_t j = 0; j < p->nvars; j++) {
        double lo, hi;
        sb_optimizer_var_bounds(p->shape, j, &lo, &hi);
        const char *var = sb_optimizer_var_name(p->shape, j);
        for (size_t q = 0; q < sbi_strategy_nquantities(s); q++) {
            char qn[256], qu[32], vu[32], unit[80];
            sbi_strategy_quantity_name(s, q, qn, sizeof qn);
            if (q == 0)
                snprintf(qu, sizeof qu, "1");
            else
                si_unit_of(qn, qu, sizeof qu);
            si_unit_of(var, vu, sizeof vu);
            snprintf(unit, sizeof unit, "%s/%s", qu, vu);
            double d = sbi_strategy_derivative(s, j, q);
            sbi_csv_text(f, var);
            fprintf(f, ",%.10g,%.10g,%.10g,%.6g,%s,", p->at->x[j], lo, hi, p->step[j],
                    sbi_sens_scheme_name(sbi_strategy_scheme(s, j)));
            sbi_csv_text(f, qn);
            fputc(',', f);
            sbi_csv_num(f, sbi_strategy_quantity_value(s, q), "%.10g");
            fputc(',', f);
            sbi_csv_num(f, d, "%.6g");
            fprintf(f, ",%s,", unit);
            sbi_csv_num(f, d * (hi - lo), "%.6g");
            fputc('\n', f);
        }
    }
    return sbi_camp_close_out(&af, err, errlen);
}
