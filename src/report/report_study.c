/* report_study.c: the section of an optimize, parameter or pareto study (report_impl.h
 * sbi_rep_study): what was run and how it ended, the baseline and best designs drawn, the
 * variables with their bounds and which are at a bound, the constraints and which are active,
 * the sensitivities and the metrics in engineering units, a front's points, the model's
 * settings, the study's figures, and the raw tables in SI. Reads the study's summary.json (the
 * caller's), sensitivity.csv, pareto.csv and best.yaml. Depends on report_impl.h, plot.h,
 * plot/csvread.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot/csvread.h"
#include "report/report_impl.h"
#include "sabot/plot.h"

/* The metrics the sensitivity table shows (with any @CASE), after the objective. */
static const char *const sens_metrics[] = {"contact_time_s",
                                           "separation_distance_m",
                                           "max_theta_to_separation_deg",
                                           "peak_contact_force_N",
                                           "mass_kg",
                                           "strength_margin"};
#define SENS_COLS 8

static void facts_row(FILE *f, const char *what, const char *value)
{
    if (!value || !value[0]) return;
    fputs("<tr><th scope=\"row\">", f);
    sbi_h_text(f, what);
    fputs("</th><td>", f);
    sbi_h_text(f, value);
    fputs("</td></tr>\n", f);
}

static void facts_num(FILE *f, const char *what, double v, const char *unit)
{
    if (!isfinite(v)) return;
    fputs("<tr><th scope=\"row\">", f);
    sbi_h_text(f, what);
    fputs("</th><td>", f);
    sbi_h_num(f, v);
    if (unit && unit[0]) fprintf(f, " %s", unit);
    fputs("</td></tr>\n", f);
}

/* What was run and how it ended. */
static void facts(sbi_rep *r, json_t *sum, const char *prefix)
{
    FILE *f = r->f;
    char id[256], buf[512];
    sbi_h_id(id, sizeof id, prefix, "facts");
    fprintf(f, "<div class=\"tablewrap\"><table class=\"facts\" id=\"%s\"><tbody>\n", id);
    facts_row(f, "kind", sbi_jstr(sum, "kind"));
    facts_row(f, "status", sbi_jstr(sum, "status"));
    const json_t *feas = json_object_get(sum, "feasible");
    facts_row(f, "best design feasible",
              json_is_boolean(feas) ? (json_is_true(feas) ? "yes" : "no") : "");
    facts_num(f, "objective, best", sbi_jnum(sum, "objective"), "");
    facts_num(f, "objective, baseline", sbi_jnum(sum, "baseline_objective"), "");
    facts_row(f, "objective file", sbi_jstr(sum, "objective_file"));
    facts_row(f, "base design", sbi_jstr(sum, "base_design"));
    facts_row(f, "algorithm", sbi_jstr(sum, "algorithm"));
    facts_row(f, "strategy", sbi_jstr(sum, "strategy"));
    facts_row(f, "sampling", sbi_jstr(sum, "sampling"));
    facts_num(f, "seed", sbi_jnum(sum, "seed"), "");
    facts_num(f, "evaluations", sbi_jnum(sum, "evaluations"), "");
    facts_num(f, "failed evaluations", sbi_jnum(sum, "failures"), "");
    facts_num(f, "infeasible points", sbi_jnum(sum, "infeasible_points"), "");
    facts_num(f, "front points", sbi_jnum(sum, "front_points"), "");
    const json_t *diag = json_object_get(sum, "diagnostics");
    facts_row(f, "best found by", sbi_jstr(diag, "best_from"));
    const char *why = sbi_jstr(diag, "nlopt_result_explained");
    facts_row(f, "NLopt result", why[0] ? why : sbi_jstr(sum, "nlopt_result"));
    if (json_is_true(json_object_get(diag, "flat")))
        facts_row(f, "warning", "the objective is flat over the evaluations (diagnostics.flat)");
    if (json_is_true(json_object_get(sum, "interrupted")))
        facts_row(f, "warning", "interrupted: the results are those of the evaluations done");
    double wall = sbi_jnum(sum, "elapsed_s");
    if (!isfinite(wall)) wall = sbi_jnum(sum, "wall_time_s");
    facts_num(f, "wall time", wall, "s");
    const json_t *co = json_object_get(sum, "coefficients");
    if (json_is_object(co)) {
        snprintf(buf, sizeof buf, "C_D %.4g, C_L %.4g, C_M %.4g (seated, zero incidence)",
                 sbi_jnum(co, "C_D"), sbi_jnum(co, "C_L"), sbi_jnum(co, "C_M"));
        facts_row(f, "coefficients of the best design", buf);
    }
    fputs("</tbody></table></div>\n", f);
}

/* The bound a variable is at ("lower", "upper"), or "". */
static const char *at_bound(const json_t *sum, const char *var)
{
    const json_t *list =
        json_object_get(json_object_get(sum, "diagnostics"), "variables_at_bounds");
    size_t i;
    const json_t *e;
    json_array_foreach(list, i, e)
    {
        if (!strcmp(sbi_jstr(e, "variable"), var)) return sbi_jstr(e, "bound");
    }
    return "";
}

/* A variable's bounds from sensitivity.csv (NaN when not there). */
static void bounds_of(const sb_csv *sens, const char *var, double *lo, double *hi)
{
    *lo = *hi = NAN;
    if (!sens) return;
    int cv = sb_csv_find(sens, "variable"), cl = sb_csv_find(sens, "lower"),
        cu = sb_csv_find(sens, "upper");
    if (cv < 0 || cl < 0 || cu < 0) return;
    for (size_t i = 0; i < sb_csv_nrows(sens); i++)
        if (!strcmp(sb_csv_text(sens, i, cv), var)) {
            if (sb_csv_number(sens, i, cl, lo) != SB_OK) *lo = NAN;
            if (sb_csv_number(sens, i, cu, hi) != SB_OK) *hi = NAN;
            return;
        }
}

static void variables(sbi_rep *r, json_t *sum, const sb_csv *sens, const char *prefix)
{
    const json_t *best = json_object_get(sum, "best");
    if (!json_is_object(best) || !json_object_size(best)) return;
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "variables");
    static const char *const heads[] = {"variable",    "unit",        "best",
                                        "lower bound", "upper bound", "at a bound"};
    sbi_h_table(f, id, "Design variables of the best design, with their bounds", heads, 6, 2);
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)best, key, v)
    {
        sbi_qty q;
        sbi_qty_of(key, &q);
        double lo, hi;
        bounds_of(sens, key, &lo, &hi);
        const char *b = at_bound(sum, key);
        fprintf(f, "<tr%s>", b[0] ? " class=\"flag\"" : "");
        sbi_h_td(f, key);
        sbi_h_td(f, q.unit);
        sbi_h_td_num(f, json_is_number(v) ? json_number_value(v) * q.factor : NAN);
        sbi_h_td_num(f, lo * q.factor);
        sbi_h_td_num(f, hi * q.factor);
        fputs("<td class=\"num\">", f);
        sbi_h_text(f, b[0] ? b : "no");
        fputs("</td></tr>\n", f);
    }
    sbi_h_table_end(f);
}

/* The kind of an active constraint ("mass", "geometric", "response"), or "". */
static const char *active_kind(const json_t *sum, const char *name)
{
    const json_t *list = json_object_get(json_object_get(sum, "diagnostics"), "active_constraints");
    size_t i;
    const json_t *e;
    json_array_foreach(list, i, e)
    {
        if (!strcmp(sbi_jstr(e, "constraint"), name)) return sbi_jstr(e, "kind");
    }
    return "";
}

static void constraints(sbi_rep *r, json_t *sum, const char *prefix)
{
    const json_t *cons = json_object_get(sum, "constraints");
    if (!json_is_object(cons) || !json_object_size(cons)) return;
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "constraints");
    static const char *const heads[] = {"constraint", "unit", "margin of the best design",
                                        "active"};
    sbi_h_table(f, id, "Constraints: margin to each limit (negative: violated)", heads, 4, 2);
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)cons, key, v)
    {
        sbi_qty q;
        sbi_qty_of(key, &q);
        const char *kind = active_kind(sum, key);
        fprintf(f, "<tr%s>", kind[0] ? " class=\"flag\"" : "");
        sbi_h_td(f, key);
        sbi_h_td(f, q.unit);
        sbi_h_td_num(f, json_is_number(v) ? json_number_value(v) * q.factor : NAN);
        fputs("<td class=\"num\">", f);
        if (kind[0])
            fprintf(f, "yes (%s)", kind);
        else
            fputs("no", f);
        fputs("</td></tr>\n", f);
    }
    sbi_h_table_end(f);
}

/* The columns of the sensitivity table: "objective" and the derivatives of sens_metrics (any
 * case). Returns how many. */
static int sens_columns(const json_t *deriv, const char **cols)
{
    int n = 0;
    cols[n++] = "objective";
    for (size_t m = 0; m < sizeof sens_metrics / sizeof sens_metrics[0]; m++) {
        const char *key;
        const json_t *v;
        size_t k = strlen(sens_metrics[m]);
        json_object_foreach((json_t *)deriv, key, v)
        {
            (void)v;
            if (n < SENS_COLS && !strncmp(key, sens_metrics[m], k) &&
                (key[k] == '\0' || key[k] == '@'))
                cols[n++] = key;
        }
    }
    return n;
}

static void sensitivities(sbi_rep *r, json_t *sum, const char *prefix)
{
    const json_t *vars = json_object_get(json_object_get(sum, "sensitivity"), "variables");
    if (!json_is_array(vars) || !json_array_size(vars)) return;
    FILE *f = r->f;
    const char *cols[SENS_COLS];
    int nc = sens_columns(json_object_get(json_array_get(vars, 0), "derivatives"), cols);
    char id[256], heads_buf[SENS_COLS + 3][256];
    const char *heads[SENS_COLS + 3];
    snprintf(heads_buf[0], sizeof heads_buf[0], "variable");
    snprintf(heads_buf[1], sizeof heads_buf[1], "difference");
    snprintf(heads_buf[2], sizeof heads_buf[2], "step");
    for (int c = 0; c < nc; c++) {
        sbi_qty q;
        sbi_qty_of(cols[c], &q);
        sbi_qty_head(&q, heads_buf[c + 3], sizeof heads_buf[c + 3]);
    }
    for (int c = 0; c < nc + 3; c++)
        heads[c] = heads_buf[c];
    sbi_h_id(id, sizeof id, prefix, "sensitivity");
    sbi_h_table(f, id,
                "Sensitivities at the best design: the change of each quantity per unit of "
                "the variable (its unit in the step column)",
                heads, nc + 3, 2);
    size_t i;
    const json_t *e;
    int missing = 0;
    json_array_foreach(vars, i, e)
    {
        const char *var = sbi_jstr(e, "variable");
        sbi_qty qv;
        sbi_qty_of(var, &qv);
        const json_t *d = json_object_get(e, "derivatives");
        fputs("<tr>", f);
        sbi_h_td(f, var);
        sbi_h_td(f, sbi_jstr(e, "scheme"));
        fputs("<td class=\"num\">", f);
        sbi_h_num(f, sbi_jnum(e, "step") * qv.factor);
        fprintf(f, " %s</td>", qv.unit);
        for (int c = 0; c < nc; c++) {
            sbi_qty q;
            sbi_qty_of(cols[c], &q);
            double v = sbi_jnum(d, cols[c]);
            if (!isfinite(v)) missing = 1;
            sbi_h_td_num(f, v * q.factor / qv.factor);
        }
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    if (missing)
        sbi_h_note(f, "—: the derivative could not be formed (a step off the best design was "
                      "infeasible or failed on both sides).");
}

/* The metrics a review reads first (any @CASE); the others are collapsed. */
static const char *const review_metrics[] = {
    "contact_time_s",
    "separation_distance_m",
    "separation_time_s",
    "max_theta_to_separation_deg",
    "axial_velocity_lost_mps",
    "contact_impulse_Ns",
    "peak_contact_force_N",
    "min_contact_clearance_m",
    "min_clearance_after_separation_m",
    "mass_kg",
    "strength_margin",
    "groove_shear_MPa",
    "wall_stress_MPa",
};

static int is_review_metric(const char *key)
{
    for (size_t i = 0; i < sizeof review_metrics / sizeof review_metrics[0]; i++) {
        size_t k = strlen(review_metrics[i]);
        if (!strncmp(key, review_metrics[i], k) && (key[k] == '\0' || key[k] == '@')) return 1;
    }
    return 0;
}

/* Metrics of the best design against the baseline, in engineering units. */
static void metrics(sbi_rep *r, json_t *sum, const char *prefix)
{
    const json_t *m = json_object_get(sum, "metrics");
    if (!json_is_object(m) || !json_object_size(m)) return;
    const json_t *b = json_object_get(sum, "baseline_metrics");
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "metrics");
    static const char *const heads[] = {"metric", "unit", "best", "baseline", "best − baseline"};
    sbi_h_table(f, id, "Metrics of the best design and of the baseline (engineering units)", heads,
                5, 2);
    for (int other = 0; other < 2; other++) {
        if (other) {
            sbi_h_id(id, sizeof id, prefix, "metrics-other");
            fputs("<details><summary>Other metrics of the best design and the baseline</summary>\n",
                  f);
            sbi_h_table(f, id, NULL, heads, 5, 2);
        }
        const char *key;
        const json_t *v;
        json_object_foreach((json_t *)m, key, v)
        {
            if (is_review_metric(key) == other) continue;
            sbi_qty q;
            sbi_qty_of(key, &q);
            double x = json_is_number(v) ? json_number_value(v) * q.factor : NAN;
            double y = sbi_jnum(b, key) * q.factor;
            fputs("<tr>", f);
            sbi_h_td(f, q.label);
            sbi_h_td(f, q.unit);
            sbi_h_td_num(f, x);
            sbi_h_td_num(f, y);
            sbi_h_td_num(f, x - y);
            fputs("</tr>\n", f);
        }
        sbi_h_table_end(f);
        if (other) fputs("</details>\n", f);
    }
    const json_t *nr = json_object_get(sum, "metrics_not_reached");
    if (json_is_array(nr) && json_array_size(nr)) {
        fputs("<p class=\"note\">Not reached by the best design (—): ", f);
        size_t i;
        const json_t *e;
        json_array_foreach(nr, i, e)
        {
            fputs(i ? ", " : "", f);
            sbi_h_text(f, json_string_value(e));
        }
        fputs(".</p>\n", f);
    }
}

/* A column head of a table read from CSV: a key (geometry.scoop.position_mm) as written, with
 * a break allowed after each '.', else the quantity's label; its unit in brackets. */
static void csv_head(FILE *f, const char *col)
{
    sbi_qty q;
    sbi_qty_of(col, &q);
    int key = strchr(col, '.') != NULL;
    char text[256];
    snprintf(text, sizeof text, "%s", key ? col : q.label);
    for (char *p = text, *dot; p && *p; p = dot ? dot + 1 : NULL) {
        dot = strchr(p, '.');
        if (dot) *dot = '\0';
        sbi_h_text(f, p);
        if (dot) fputs(".<wbr>", f);
    }
    if (q.unit[0]) {
        fputs(" [", f);
        sbi_h_text(f, q.unit);
        fputs("]", f);
    }
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && !strcmp(s + n - k, suffix);
}

/* A CSV table in engineering units: every column named as a metric or key is converted
 * (sbi_qty_of), text columns as they are; a metric whose column M_reached is 0 reads "not
 * reached" (the M_reached columns are not shown). */
static int csv_table(sbi_rep *r, const char *path, const char *id, const char *caption)
{
    sb_csv *csv = NULL;
    char err[1024];
    if (sb_csv_read(path, &csv, err, sizeof err) != SB_OK)
        return sb_fail(r->err, sizeof r->err, SB_ERR_INPUT, "%s", err);
    FILE *f = r->f;
    int nc = (int)sb_csv_ncols(csv);
    fputs("<div class=\"tablewrap\"><table id=\"", f);
    sbi_h_text(f, id);
    fputs("\"><caption>", f);
    sbi_h_text(f, caption);
    fputs("</caption>\n<thead><tr>", f);
    for (int c = 0; c < nc; c++) {
        const char *col = sb_csv_colname(csv, (size_t)c);
        if (ends_with(col, "_reached")) continue;
        fputs(sb_csv_nrows(csv) && sb_csv_number(csv, 0, c, &(double){0}) == SB_OK
                  ? "<th class=\"num\">"
                  : "<th>",
              f);
        csv_head(f, col);
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
    for (size_t i = 0; i < sb_csv_nrows(csv); i++) {
        fputs("<tr>", f);
        for (int c = 0; c < nc; c++) {
            const char *col = sb_csv_colname(csv, (size_t)c);
            if (ends_with(col, "_reached")) continue;
            char rn[256];
            snprintf(rn, sizeof rn, "%s_reached", col);
            int rc = sb_csv_find(csv, rn);
            double v;
            sbi_qty q;
            sbi_qty_of(col, &q);
            if (rc >= 0 && !strcmp(sb_csv_text(csv, i, rc), "0"))
                sbi_h_td(f, "not reached");
            else if (sb_csv_number(csv, i, c, &v) == SB_OK)
                sbi_h_td_num(f, v * q.factor);
            else
                sbi_h_td(f, sb_csv_text(csv, i, c));
        }
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    sb_csv_free(csv);
    return SB_OK;
}

/* The raw tables: every metric of the best design and the baseline in SI, as summary.json. */
static void raw(sbi_rep *r, json_t *sum, const char *prefix)
{
    const json_t *m = json_object_get(sum, "metrics");
    if (!json_is_object(m)) return;
    const json_t *b = json_object_get(sum, "baseline_metrics");
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "raw");
    fputs("<details><summary>Raw metrics (SI, as in summary.json)</summary>\n", f);
    static const char *const heads[] = {"key", "best", "baseline"};
    sbi_h_table(f, id, NULL, heads, 3, 1);
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)m, key, v)
    {
        fputs("<tr><td><code>", f);
        sbi_h_text(f, key);
        fputs("</code></td>", f);
        sbi_h_td_num(f, json_is_number(v) ? json_number_value(v) : NAN);
        sbi_h_td_num(f, sbi_jnum(b, key));
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    fputs("</details>\n", f);
}

int sbi_rep_study(sbi_rep *r, const char *dir, json_t *sum, const char *prefix, int level)
{
    FILE *f = r->f;
    const char *kind = sbi_jstr(sum, "kind");
    int pareto = !strcmp(kind, "pareto");
    char path[SB_PATH_MAX], id[256], base[SB_PATH_MAX];
    facts(r, sum, prefix);

    sbi_h_id(id, sizeof id, prefix, "designs");
    sbi_h_heading(f, level, id, "Designs");
    fputs("<div class=\"figrow\">\n", f);
    if (r->in_campaign) {
        /* drawn once under "Baseline designs" */
    } else if (sbi_rep_find_file(dir, sbi_jstr(sum, "base_design"), base, sizeof base) == 0) {
        sbi_h_id(id, sizeof id, prefix, "baseline");
        sbi_rep_design(r, base, "Baseline", id);
    } else if (sbi_jstr(sum, "base_design")[0]) {
        fputs("<p class=\"missing\">Baseline not drawn: ", f);
        sbi_h_text(f, base);
        fputs(" not found.</p>\n", f);
    }
    if (sb_path_join(path, sizeof path, dir, "best.yaml") == SB_OK && sb_path_exists(path)) {
        sbi_h_id(id, sizeof id, prefix, "best");
        sbi_rep_design(r, path, "Best design", id);
    }
    fputs("</div>\n", f);

    sbi_h_id(id, sizeof id, prefix, "tables");
    sbi_h_heading(f, level, id, "Variables, constraints, sensitivities");
    sb_csv *sens = NULL;
    char err[1024];
    if (sb_path_join(path, sizeof path, dir, "sensitivity.csv") == SB_OK && sb_path_exists(path) &&
        sb_csv_read(path, &sens, err, sizeof err) != SB_OK)
        return sb_fail(r->err, sizeof r->err, SB_ERR_INPUT, "%s", err);
    variables(r, sum, sens, prefix);
    sb_csv_free(sens);
    constraints(r, sum, prefix);
    sensitivities(r, sum, prefix);

    sbi_h_id(id, sizeof id, prefix, "results");
    sbi_h_heading(f, level, id, "Metrics");
    metrics(r, sum, prefix);
    if (pareto && sb_path_join(path, sizeof path, dir, "pareto.csv") == SB_OK &&
        sb_path_exists(path)) {
        sbi_h_id(id, sizeof id, prefix, "front");
        if (csv_table(r, path, id, "The front's points (pareto.csv, engineering units)") != SB_OK)
            return SB_ERR_INPUT;
    }
    raw(r, sum, prefix);

    if (sb_path_join(path, sizeof path, dir, "best.yaml") == SB_OK && sb_path_exists(path)) {
        sbi_h_id(id, sizeof id, prefix, "settings");
        sbi_rep_settings(r, path, id);
    }
    if (pareto)
        sbi_rep_kind_figures(r, dir, "pareto.svg", sb_plot_pareto, prefix, level);
    else
        sbi_rep_kind_figures(r, dir, "convergence.svg", sb_plot_optimize, prefix, level);
    return SB_OK;
}
