/* report_run.c: the section of a run's folder (report_impl.h sbi_rep_run): how the run was made,
 * its design drawn (the --design file: a run's folder does not hold its design), its metrics
 * in engineering units, the model's settings, the trajectory figures (drawn when the folder has
 * none) and the summary in SI. Reads the run's summary.json (the caller's) and, through the plot
 * library, trajectory.csv. Depends on report_impl.h, plot.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/report_impl.h"
#include "sabot/plot.h"

/* Keys of a run's summary that are settings or bookkeeping, not metrics. */
static const char *const not_metrics[] = {
    "mach",   "velocity_mps", "rhs_evals",       "steps",
    "events", "wall_time_s",  "gap_threshold_m", "separation_clearance_m"};

static int is_metric(const char *key)
{
    for (size_t i = 0; i < sizeof not_metrics / sizeof not_metrics[0]; i++)
        if (!strcmp(key, not_metrics[i])) return 0;
    return 1;
}

static int draw_trajectory(const char *dir, const char *out_dir, int formats, char *err,
                           size_t errlen)
{
    const char *dirs[1] = {dir};
    return sb_plot_trajectory(dirs, 1, out_dir, formats, err, errlen);
}

static void fact(FILE *f, const char *what, const json_t *v, const char *unit)
{
    if (!v) return;
    fputs("<tr><th scope=\"row\">", f);
    sbi_h_text(f, what);
    fputs("</th><td>", f);
    if (json_is_string(v))
        sbi_h_text(f, json_string_value(v));
    else if (json_is_boolean(v))
        fputs(json_is_true(v) ? "yes" : "no", f);
    else if (json_is_number(v))
        sbi_h_num(f, json_number_value(v));
    if (unit) fprintf(f, " %s", unit);
    fputs("</td></tr>\n", f);
}

int sbi_rep_run(sbi_rep *r, const char *dir, json_t *sum)
{
    FILE *f = r->f;
    if (r->opt->design_file) { /* the caller's file: bad input when it is not a design */
        sb_design *d = malloc(sizeof *d);
        int st = d ? sb_design_load(r->opt->design_file, d, r->err, sizeof r->err)
                   : sb_fail(r->err, sizeof r->err, SB_ERR_NOMEM, "out of memory");
        free(d);
        if (st != SB_OK) return st == SB_ERR_NOMEM ? st : SB_ERR_INPUT;
    }
    fputs("<div class=\"tablewrap\"><table class=\"facts\" id=\"run-facts\"><tbody>\n", f);
    fact(f, "design", json_object_get(sum, "design"), NULL);
    fact(f, "rotation mode", json_object_get(sum, "mode"), NULL);
    fact(f, "integrator", json_object_get(sum, "integrator"), NULL);
    fact(f, "flight Mach number", json_object_get(sum, "mach"), NULL);
    fact(f, "flight velocity", json_object_get(sum, "velocity_mps"), "m/s");
    fact(f, "separation reached", json_object_get(sum, "separation_reached"), NULL);
    fact(f, "contact point", json_object_get(sum, "contact_point"), NULL);
    fact(f, "in contact at the end", json_object_get(sum, "in_contact_at_end"), NULL);
    fact(f, "integrator steps", json_object_get(sum, "steps"), NULL);
    fact(f, "events", json_object_get(sum, "events"), NULL);
    fact(f, "wall time", json_object_get(sum, "wall_time_s"), "s");
    fputs("</tbody></table></div>\n", f);
    if (!strcmp(sbi_jstr(sum, "mode"), "cg"))
        sbi_h_note(f, "Mode cg does not hold the heel out of the dart: its contact time is the "
                      "time of interference (heel clearance below zero), not of a physical "
                      "contact; mode contact is the physical check (docs/model.md s13, item 7).");

    sbi_h_heading(f, 2, "run-designs", "Design");
    if (r->opt->design_file) {
        fputs("<div class=\"figrow\">\n", f);
        sbi_rep_design(r, r->opt->design_file, "Design", "run-design");
        fputs("</div>\n", f);
    } else {
        char p[SB_PATH_MAX];
        if (sb_path_join(p, sizeof p, dir, "design.svg") != SB_OK || !sb_path_exists(p))
            sbi_h_note(f, "A run's folder does not hold its design: `sabot report DIR --design "
                          "DESIGN.yaml` draws it here.");
    }

    sbi_h_heading(f, 2, "run-tables", "Metrics");
    static const char *const heads[] = {"metric", "unit", "value"};
    sbi_h_table(f, "run-metrics", "Metrics of the run (engineering units)", heads, 3, 2);
    const char *key;
    const json_t *v;
    json_object_foreach(sum, key, v)
    {
        if (!json_is_number(v) || !is_metric(key)) continue;
        sbi_qty q;
        sbi_qty_of(key, &q);
        fputs("<tr>", f);
        sbi_h_td(f, q.label);
        sbi_h_td(f, q.unit);
        sbi_h_td_num(f, json_number_value(v) * q.factor);
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    fputs("<details><summary>Raw summary (SI, as in summary.json)</summary>\n", f);
    static const char *const rheads[] = {"key", "value"};
    sbi_h_table(f, "run-raw", NULL, rheads, 2, 1);
    json_object_foreach(sum, key, v)
    {
        if (!json_is_number(v)) continue;
        fputs("<tr><td><code>", f);
        sbi_h_text(f, key);
        fputs("</code></td>", f);
        sbi_h_td_num(f, json_number_value(v));
        fputs("</tr>\n", f);
    }
    sbi_h_table_end(f);
    fputs("</details>\n", f);
    if (r->opt->design_file) sbi_rep_settings(r, r->opt->design_file, "run-settings");
    sbi_rep_kind_figures(r, dir, "heel_clearance.svg", draw_trajectory, "run", 2);
    return SB_OK;
}
