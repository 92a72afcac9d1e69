/* report_robust.c: the section of an uncertainty study (report_impl.h sbi_rep_uncertainty):
 * what was sampled, the design drawn, the uncertain inputs, the probabilities, the statistics
 * of the discard's outputs in engineering units (the per-petal ones collapsed), the Sobol
 * indices, the model's settings and the figures. Reads the study's summary.json (the caller's),
 * statistics.csv and sobol_indices.csv. Depends on report_impl.h, plot.h, plot/csvread.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot/csvread.h"
#include "report/report_impl.h"
#include "sabot/plot.h"

static void fact(FILE *f, const char *what, const char *text, double v)
{
    if ((!text || !text[0]) && !isfinite(v)) return;
    fputs("<tr><th scope=\"row\">", f);
    sbi_h_text(f, what);
    fputs("</th><td>", f);
    if (text && text[0])
        sbi_h_text(f, text);
    else
        sbi_h_num(f, v);
    fputs("</td></tr>\n", f);
}

static void facts(sbi_rep *r, json_t *sum, const char *prefix)
{
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "facts");
    fprintf(f, "<div class=\"tablewrap\"><table class=\"facts\" id=\"%s\"><tbody>\n", id);
    fact(f, "kind", "uncertainty", NAN);
    fact(f, "design", sbi_jstr(sum, "design"), NAN);
    fact(f, "design file", sbi_jstr(sum, "design_file"), NAN);
    fact(f, "uncertainty file", sbi_jstr(sum, "uncertainty_file"), NAN);
    fact(f, "sampling", sbi_jstr(sum, "sampling"), NAN);
    fact(f, "seed", NULL, sbi_jnum(sum, "seed"));
    fact(f, "samples", NULL, sbi_jnum(sum, "samples"));
    fact(f, "discards run", NULL, sbi_jnum(sum, "discards"));
    fact(f, "petals", NULL, sbi_jnum(sum, "petals"));
    fact(f, "failed discards", NULL, sbi_jnum(sum, "failed"));
    fact(f, "rows not evaluated", NULL, sbi_jnum(sum, "not_evaluated"));
    if (json_is_true(json_object_get(sum, "interrupted")))
        fact(f, "warning", "interrupted: the statistics are those of the rows evaluated", NAN);
    fact(f, "wall time [s]", NULL, sbi_jnum(sum, "wall_time_s"));
    fputs("</tbody></table></div>\n", f);
}

static void inputs(sbi_rep *r, json_t *sum, const char *prefix)
{
    const json_t *in = json_object_get(sum, "inputs");
    if (!json_is_array(in) || !json_array_size(in)) return;
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "inputs");
    static const char *const heads[] = {"input", "petals", "distribution", "unit",
                                        "mean",  "s.d.",   "min",          "max"};
    sbi_h_table(f, id, "Uncertain inputs", heads, 8, 4);
    size_t i;
    const json_t *e;
    json_array_foreach(in, i, e)
    {
        sbi_qty q;
        sbi_qty_of(sbi_jstr(e, "key"), &q);
        char petals[64];
        const json_t *p = json_object_get(e, "petals");
        if (json_is_integer(p))
            snprintf(petals, sizeof petals, "%lld", (long long)json_integer_value(p));
        else
            snprintf(petals, sizeof petals, "%s", json_is_string(p) ? json_string_value(p) : "");
        fputs("<tr>", f);
        sbi_h_td(f, sbi_jstr(e, "key"));
        sbi_h_td(f, petals);
        sbi_h_td(f, sbi_jstr(e, "distribution"));
        sbi_h_td(f, q.unit);
        static const char *const cols[] = {"mean", "sd", "min", "max"};
        for (int c = 0; c < 4; c++)
            sbi_h_td_num(f, sbi_jnum(e, cols[c]) * q.factor);
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
}

static void probabilities(sbi_rep *r, json_t *sum, const char *prefix)
{
    const json_t *p = json_object_get(sum, "probability");
    if (!json_is_object(p) || !json_object_size(p)) return;
    FILE *f = r->f;
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "probabilities");
    static const char *const heads[] = {"event", "probability"};
    sbi_h_table(f, id, "Probabilities over the samples", heads, 2, 1);
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)p, key, v)
    {
        char label[128];
        snprintf(label, sizeof label, "%s", key);
        for (char *c = label; *c; c++)
            if (*c == '_') *c = ' ';
        fputs("<tr>", f);
        sbi_h_td(f, label);
        sbi_h_td_num(f, json_is_number(v) ? json_number_value(v) : NAN);
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
}

/* statistics.csv in engineering units: the dart's and the sabot's outputs, then (collapsed)
 * each petal's. */
static int statistics(sbi_rep *r, const char *dir, const char *prefix)
{
    char path[SB_PATH_MAX], err[1024];
    if (sb_path_join(path, sizeof path, dir, "statistics.csv") || !sb_path_exists(path))
        return SB_OK;
    sb_csv *csv = NULL;
    if (sb_csv_read(path, &csv, err, sizeof err) != SB_OK)
        return sb_fail(r->err, sizeof r->err, SB_ERR_INPUT, "%s", err);
    static const char *const cols[] = {"n", "mean", "sd", "p5", "p50", "p95", "min", "max"};
    int ci[8], co = sb_csv_find(csv, "output");
    for (int c = 0; c < 8; c++)
        ci[c] = sb_csv_find(csv, cols[c]);
    static const char *const heads[] = {"output", "unit",   "n",    "mean", "s.d.",
                                        "5 %",    "median", "95 %", "min",  "max"};
    FILE *f = r->f;
    for (int petals = 0; petals < 2; petals++) {
        char id[256];
        sbi_h_id(id, sizeof id, prefix, petals ? "statistics-petals" : "statistics");
        if (petals) fputs("<details><summary>Statistics of each petal's metrics</summary>\n", f);
        sbi_h_table(f, id, petals ? NULL : "Statistics of the discard's outputs over the samples",
                    heads, 10, 2);
        for (size_t i = 0; co >= 0 && i < sb_csv_nrows(csv); i++) {
            const char *name = sb_csv_text(csv, i, co);
            if ((strncmp(name, "petal", 5) == 0) != petals) continue;
            sbi_qty q;
            sbi_qty_of(name, &q);
            fputs("<tr>", f);
            sbi_h_td(f, q.label);
            sbi_h_td(f, q.unit);
            for (int c = 0; c < 8; c++) {
                double v = NAN;
                if (ci[c] >= 0 && sb_csv_number(csv, i, ci[c], &v) != SB_OK) v = NAN;
                sbi_h_td_num(f, c == 0 ? v : v * q.factor);
            }
            fputs("</tr>\n", f);
        }
        sbi_h_table_end(f);
        if (petals) fputs("</details>\n", f);
    }
    sb_csv_free(csv);
    return SB_OK;
}

static int sobol(sbi_rep *r, const char *dir, const char *prefix)
{
    char path[SB_PATH_MAX], err[1024];
    if (sb_path_join(path, sizeof path, dir, "sobol_indices.csv") || !sb_path_exists(path))
        return SB_OK;
    sb_csv *csv = NULL;
    if (sb_csv_read(path, &csv, err, sizeof err) != SB_OK)
        return sb_fail(r->err, sizeof r->err, SB_ERR_INPUT, "%s", err);
    static const char *const cols[] = {"output", "input", "S1",    "S1_lo",    "S1_hi",
                                       "ST",     "ST_lo", "ST_hi", "rows_used"};
    int ci[9];
    for (int c = 0; c < 9; c++)
        ci[c] = sb_csv_find(csv, cols[c]);
    static const char *const heads[] = {
        "output", "input", "S1", "S1 95 % interval", "ST", "ST 95 % interval", "rows used"};
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "sobol");
    FILE *f = r->f;
    sbi_h_table(f, id, "Sobol indices: first order S1 and total ST, bootstrap intervals", heads, 7,
                2);
    for (size_t i = 0; i < sb_csv_nrows(csv); i++) {
        double v[9];
        for (int c = 2; c < 9; c++)
            if (ci[c] < 0 || sb_csv_number(csv, i, ci[c], &v[c]) != SB_OK) v[c] = NAN;
        fputs("<tr>", f);
        sbi_h_td(f, ci[0] >= 0 ? sb_csv_text(csv, i, ci[0]) : "");
        sbi_h_td(f, ci[1] >= 0 ? sb_csv_text(csv, i, ci[1]) : "");
        for (int k = 0; k < 2; k++) {
            sbi_h_td_num(f, v[2 + 3 * k]);
            fputs("<td class=\"num\">[", f);
            sbi_h_num(f, v[3 + 3 * k]);
            fputs(", ", f);
            sbi_h_num(f, v[4 + 3 * k]);
            fputs("]</td>", f);
        }
        sbi_h_td_num(f, v[8]);
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    sb_csv_free(csv);
    return SB_OK;
}

int sbi_rep_uncertainty(sbi_rep *r, const char *dir, json_t *sum, const char *prefix, int level)
{
    FILE *f = r->f;
    char id[256], design[SB_PATH_MAX];
    facts(r, sum, prefix);
    int have_design =
        sbi_rep_find_file(dir, sbi_jstr(sum, "design_file"), design, sizeof design) == 0;
    sbi_h_id(id, sizeof id, prefix, "designs");
    sbi_h_heading(f, level, id, "Design");
    if (have_design) {
        sbi_h_id(id, sizeof id, prefix, "design");
        fputs("<div class=\"figrow\">\n", f);
        sbi_rep_design(r, design, "Design", id);
        fputs("</div>\n", f);
    } else {
        fputs("<p class=\"missing\">Design not drawn: ", f);
        sbi_h_text(f, design);
        fputs(" not found.</p>\n", f);
    }
    sbi_h_id(id, sizeof id, prefix, "tables");
    sbi_h_heading(f, level, id, "Inputs and results");
    inputs(r, sum, prefix);
    probabilities(r, sum, prefix);
    if (statistics(r, dir, prefix) != SB_OK || sobol(r, dir, prefix) != SB_OK) return SB_ERR_INPUT;
    if (have_design) {
        sbi_h_id(id, sizeof id, prefix, "settings");
        sbi_rep_settings(r, design, id);
    }

    sbi_rep_kind_figures(r, dir, "impulse_histogram.svg", sb_plot_uncertainty, prefix, level);
    return SB_OK;
}
