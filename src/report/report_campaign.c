/* report_campaign.c: the sections of a campaign's folder (report_impl.h sbi_rep_campaign): the
 * table of its studies in engineering units (from campaign.csv), the baseline designs drawn once,
 * and every study's section (report_study.c, report_robust.c) in the order of campaign.csv.
 * Depends on report_impl.h, plot/csvread.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/csvread.h"
#include "report/report_impl.h"

/* The columns of the campaign table, those campaign.csv has with a value in some row. */
static const char *const table_cols[] = {
    "study",
    "kind",
    "status",
    "best_objective",
    "baseline_objective",
    "evaluations",
    "contact_time_s",
    "separation_distance_m",
    "max_theta_to_separation_deg",
    "mass_kg",
    "strength_margin",
    "dart_impulse_mean_Ns",
    "dart_impulse_p95_Ns",
    "contact_probability",
};
#define NCOLS ((int)(sizeof table_cols / sizeof table_cols[0]))
#define MAX_STUDIES 256

/* A study table column's head: the words of a campaign.csv column, with its unit. */
static void head_of(const char *col, char *buf, size_t n)
{
    if (!strcmp(col, "dart_impulse_mean_Ns") || !strcmp(col, "dart_impulse_p95_Ns")) {
        snprintf(buf, n, "dart impulse %s [N s]", strstr(col, "mean") ? "mean" : "95 %");
        return;
    }
    sbi_qty q;
    sbi_qty_of(col, &q);
    if (!strcmp(col, "evaluations") || !strcmp(col, "contact_probability") ||
        !strcmp(col, "best_objective") || !strcmp(col, "baseline_objective")) {
        snprintf(buf, n, "%s", col);
        for (char *c = buf; *c; c++)
            if (*c == '_') *c = ' ';
        return;
    }
    sbi_qty_head(&q, buf, n);
}

static int has_value(const sb_csv *csv, int col)
{
    for (size_t i = 0; i < sb_csv_nrows(csv); i++)
        if (sb_csv_text(csv, i, col)[0]) return 1;
    return 0;
}

/* A space-separated list of campaign.csv ("a:upper b:lower") as "a (upper), b (lower)";
 * "none" when empty. */
static void list_text(FILE *f, const char *s)
{
    if (!s[0]) {
        fputs("none", f);
        return;
    }
    char item[512];
    for (int first = 1; *s; first = 0) {
        size_t n = strcspn(s, " ");
        snprintf(item, sizeof item, "%.*s", (int)n, s);
        char *colon = strrchr(item, ':');
        fputs(first ? "" : ", ", f);
        if (colon) *colon = '\0';
        sbi_h_text(f, item);
        if (colon) {
            fputs(" (", f);
            sbi_h_text(f, colon + 1);
            fputs(")", f);
        }
        s += n;
        s += strspn(s, " ");
    }
}

static void study_table(sbi_rep *r, const sb_csv *csv)
{
    FILE *f = r->f;
    int ci[NCOLS], n = 0;
    const char *heads[NCOLS];
    char hb[NCOLS][128];
    for (int c = 0; c < NCOLS; c++) {
        int k = sb_csv_find(csv, table_cols[c]);
        if (k < 0 || (c > 0 && !has_value(csv, k))) continue;
        head_of(table_cols[c], hb[n], sizeof hb[n]);
        heads[n] = hb[n];
        ci[n++] = k;
    }
    fputs("<div class=\"tablewrap\"><table id=\"campaign-table\" class=\"wide\">\n"
          "<caption>The campaign's studies: the best design of each (engineering units; "
          "campaign.csv keeps SI)</caption>\n<thead><tr>",
          f);
    for (int c = 0; c < n; c++) {
        const char *col = sb_csv_colname(csv, ci[c]);
        int text = !strcmp(col, "study") || !strcmp(col, "kind") || !strcmp(col, "status");
        fputs(text ? "<th>" : "<th class=\"num\">", f);
        sbi_h_text(f, heads[c]);
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
    for (size_t i = 0; i < sb_csv_nrows(csv); i++) {
        fputs("<tr>", f);
        for (int c = 0; c < n; c++) {
            const char *col = sb_csv_colname(csv, ci[c]);
            const char *t = sb_csv_text(csv, i, ci[c]);
            double v;
            if (!strcmp(col, "study")) {
                char id[256];
                sbi_h_id(id, sizeof id, "study", t);
                fprintf(f, "<td><a href=\"#%s\">", id);
                sbi_h_text(f, t);
                fputs("</a></td>", f);
            } else if (sb_csv_number(csv, i, ci[c], &v) == SB_OK) {
                sbi_qty q;
                sbi_qty_of(col, &q);
                int si = strcmp(col, "evaluations") && strcmp(col, "contact_probability") &&
                         strcmp(col, "best_objective") && strcmp(col, "baseline_objective");
                sbi_h_td_num(f, si ? v * q.factor : v);
            } else {
                sbi_h_td(f, t);
            }
        }
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    /* where each best design lies: its variables at a bound, its active constraints */
    int cb = sb_csv_find(csv, "variables_at_bounds"), ca = sb_csv_find(csv, "active_constraints"),
        cs = sb_csv_find(csv, "study");
    if (cs < 0 || (cb < 0 && ca < 0)) return;
    static const char *const bheads[] = {"study", "variables at a bound", "active constraints"};
    sbi_h_table(f, "campaign-bounds", "Where each best design lies", bheads, 3, 3);
    for (size_t i = 0; i < sb_csv_nrows(csv); i++) {
        const char *b = cb >= 0 ? sb_csv_text(csv, i, cb) : "";
        const char *a = ca >= 0 ? sb_csv_text(csv, i, ca) : "";
        fputs("<tr>", f);
        sbi_h_td(f, sb_csv_text(csv, i, cs));
        fputs("<td class=\"list\">", f);
        list_text(f, b);
        fputs("</td><td class=\"list\">", f);
        list_text(f, a);
        fputs("</td></tr>\n", f);
    }
    sbi_h_table_end(f);
}

/* The distinct base designs of the studies, drawn once. */
static void baselines(sbi_rep *r, const char *dir, const sb_csv *csv, int cs)
{
    char(*seen)[SB_PATH_MAX] = calloc(MAX_STUDIES, sizeof *seen);
    if (!seen) return;
    int n = 0;
    sbi_h_heading(r->f, 2, "baselines", "Baseline designs");
    fputs("<div class=\"figrow\">\n", r->f);
    for (size_t i = 0; i < sb_csv_nrows(csv) && n < MAX_STUDIES; i++) {
        char sdir[SB_PATH_MAX], sp[SB_PATH_MAX], err[1024], base[SB_PATH_MAX];
        if (sb_path_join(sdir, sizeof sdir, dir, sb_csv_text(csv, i, cs)) ||
            sb_path_join(sp, sizeof sp, sdir, "summary.json") || !sb_path_exists(sp))
            continue;
        json_t *sum = sbi_load_json_file(sp, err, sizeof err);
        const char *b = sbi_jstr(sum, "base_design");
        if (!b[0]) b = sbi_jstr(sum, "design_file");
        int found = b[0] && sbi_rep_find_file(sdir, b, base, sizeof base) == 0;
        int dup = 0;
        for (int k = 0; found && k < n; k++)
            if (!strcmp(seen[k], base)) dup = 1;
        if (found && !dup) {
            snprintf(seen[n], sizeof seen[n], "%s", base);
            char id[64], what[SB_PATH_MAX + 32];
            snprintf(id, sizeof id, "base-%d", n + 1);
            snprintf(what, sizeof what, "Baseline %s", b);
            sbi_rep_design(r, base, what, id);
            n++;
        }
        json_decref(sum);
    }
    fputs("</div>\n", r->f);
    if (!n) sbi_h_note(r->f, "No baseline design file of the studies was found.");
    free(seen);
}

int sbi_rep_campaign(sbi_rep *r, const char *dir)
{
    char path[SB_PATH_MAX], err[1024];
    sb_csv *csv = NULL;
    int cs = -1;
    if (sb_path_join(path, sizeof path, dir, "campaign.csv") ||
        sb_csv_read(path, &csv, err, sizeof err) != SB_OK ||
        sb_csv_require(csv, "study", &cs, err, sizeof err) != SB_OK) {
        sb_csv_free(csv);
        return sb_fail(r->err, sizeof r->err, SB_ERR_INPUT, "%s", err);
    }
    FILE *f = r->f;
    sbi_h_heading(f, 2, "campaign", "Studies");
    study_table(r, csv);
    baselines(r, dir, csv, cs);
    r->in_campaign = 1;
    int rc = SB_OK;
    for (size_t i = 0; rc == SB_OK && i < sb_csv_nrows(csv); i++) {
        const char *name = sb_csv_text(csv, i, cs);
        char sdir[SB_PATH_MAX], id[256], title[512];
        sbi_h_id(id, sizeof id, "study", name);
        fprintf(f, "<section class=\"study\" id=\"%s\">\n", id);
        sb_report_kind kind = 0;
        int known = sb_path_join(sdir, sizeof sdir, dir, name) == SB_OK &&
                    sb_report_kind_of(sdir, &kind, err, sizeof err) == SB_OK;
        snprintf(title, sizeof title, "Study %s (%s)", name,
                 known ? sb_report_kind_name(kind) : "no results");
        sbi_h_heading(f, 2, NULL, title);
        if (!known) {
            fputs("<p class=\"missing\">", f);
            sbi_h_text(f, err);
            fputs("</p>\n</section>\n", f);
            continue;
        }
        json_t *sum = NULL;
        if (sb_path_join(path, sizeof path, sdir, "summary.json") == SB_OK)
            sum = sbi_load_json_file(path, err, sizeof err);
        if (!sum) {
            rc = sb_fail(r->err, sizeof r->err, SB_ERR_INPUT, "%s", err);
            break;
        }
        if (kind == SB_REPORT_UNCERTAINTY)
            rc = sbi_rep_uncertainty(r, sdir, sum, id, 3);
        else if (kind == SB_REPORT_OPTIMIZE || kind == SB_REPORT_PARAMETER ||
                 kind == SB_REPORT_PARETO)
            rc = sbi_rep_study(r, sdir, sum, id, 3);
        json_decref(sum);
        fputs("</section>\n", f);
    }
    r->in_campaign = 0;
    sb_csv_free(csv);
    return rc;
}
