/* plot_opt.c: figures of an optimisation (plot.h sb_plot_optimize: convergence and the design
 * variables against the evaluation; the Pareto front is plot_pareto.c's). Depends on
 * csvread.h (history.csv), jansson (summary.json) and design.h (the numeric design keys that
 * can be variables). */
#include "sabot/plot.h"

#include <jansson.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/csvread.h"
#include "core/fsutil.h"
#include "core/numloc.h"

#define FIG_W 960
#define FIG_H 620
#define PANEL_H 190 /* page height per variable panel */
#define MAX_VARS 16
#define CURVE_WIDTH 2.0

/* ---------------- optimize ---------------- */

typedef struct opt_data {
    size_t n;
    double *eval; /* evaluation number */
    double *obj;  /* objective, NAN when missing */
    int *ok;      /* status == "ok" */
    int nvars;
    char var[MAX_VARS][SB_LEGEND_TEXT];
    double *val[MAX_VARS]; /* NAN when missing */
    double best_val[MAX_VARS];
    int has_best_eval;
    double best_eval, best_obj;
    int has_best_obj;
} opt_data;

static void opt_free(opt_data *o)
{
    free(o->eval);
    free(o->obj);
    free(o->ok);
    for (int k = 0; k < o->nvars; k++)
        free(o->val[k]);
}

static int is_design_key(const char *key)
{
    for (const char *const *k = sb_design_number_keys(); k && *k; k++)
        if (!strcmp(*k, key)) return 1;
    return 0;
}

static int read_best(const char *dir, json_t **root, json_t **best, char *err, size_t errlen)
{
    char path[SB_PATH_MAX + 32];
    sb_path_join(path, sizeof path, dir, "summary.json");
    if (!sb_path_exists(path)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", path);
    *root = sbi_load_json_file(path, err, errlen);
    if (!*root) return SB_ERR_INPUT;
    *best = json_object_get(*root, "best");
    if (!json_is_object(*best)) {
        json_decref(*root);
        *root = NULL;
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: missing object 'best' (the best design's variables)", path);
    }
    return SB_OK;
}

/* Over 80 lines: one check per history.csv column, each with its own located message. */
static int read_history(const char *dir, opt_data *o, char *err, size_t errlen)
{
    char hpath[SB_PATH_MAX + 32], spath[SB_PATH_MAX + 32];
    sb_path_join(hpath, sizeof hpath, dir, "history.csv");
    sb_path_join(spath, sizeof spath, dir, "summary.json");
    if (!sb_path_exists(hpath))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", hpath);
    json_t *root = NULL, *best = NULL;
    int st = read_best(dir, &root, &best, err, errlen);
    if (st != SB_OK) return st;
    sb_csv *c = NULL;
    st = sb_csv_read(hpath, &c, err, errlen);
    if (st == SB_ERR_IO) st = SB_ERR_INPUT;
    int ce = -1, cobj = -1, cst = -1, cvar[MAX_VARS];
    if (st == SB_OK && (st = sb_csv_require(c, "eval", &ce, err, errlen)) == SB_OK &&
        (st = sb_csv_require(c, "objective", &cobj, err, errlen)) == SB_OK)
        st = sb_csv_require(c, "status", &cst, err, errlen);
    /* the variables: design keys of best (or best.variables) that history.csv has */
    if (st == SB_OK) {
        json_t *vars = json_object_get(best, "variables");
        if (!json_is_object(vars)) vars = best;
        const char *key;
        json_t *v;
        json_object_foreach(vars, key, v)
        {
            if (!json_is_number(v) || !is_design_key(key)) continue;
            int col = sb_csv_find(c, key);
            if (col < 0) {
                st =
                    sb_fail(err, errlen, SB_ERR_INPUT,
                            "%s: missing column '%s' (a variable of %s's best)", hpath, key, spath);
                break;
            }
            if (o->nvars >= MAX_VARS) break;
            snprintf(o->var[o->nvars], sizeof o->var[o->nvars], "%s", key);
            o->best_val[o->nvars] = json_number_value(v);
            cvar[o->nvars++] = col;
        }
        if (st == SB_OK && o->nvars == 0)
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s: 'best' names no design variable (numeric design keys such as "
                         "geometry.scoop.position_mm)",
                         spath);
        json_t *be = json_object_get(best, "eval");
        if (json_is_number(be)) {
            o->has_best_eval = 1;
            o->best_eval = json_number_value(be);
        }
    }
    size_t n = st == SB_OK ? sb_csv_nrows(c) : 0;
    if (st == SB_OK && n == 0) {
        sb_fail(err, errlen, SB_ERR_INPUT, "%s: no data rows", hpath);
        st = SB_ERR_INPUT;
    }
    if (st == SB_OK && n > 0) {
        o->n = n;
        o->eval = malloc(n * sizeof *o->eval);
        o->obj = malloc(n * sizeof *o->obj);
        o->ok = malloc(n * sizeof *o->ok);
        int bad = !o->eval || !o->obj || !o->ok;
        for (int k = 0; k < o->nvars; k++)
            bad |= !(o->val[k] = malloc(n * sizeof(double)));
        if (bad) {
            sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", hpath);
            st = SB_ERR_NOMEM;
        }
    }
    size_t nok = 0;
    for (size_t i = 0; i < n && st == SB_OK; i++) {
        if ((st = sb_csv_number_req(c, i, ce, &o->eval[i], err, errlen)) != SB_OK) break;
        o->ok[i] = !strcmp(sb_csv_text(c, i, cst), "ok");
        if (sb_csv_number(c, i, cobj, &o->obj[i]) != SB_OK) {
            if (o->ok[i]) {
                st = sb_csv_number_req(c, i, cobj, &o->obj[i], err, errlen);
                break;
            }
            o->obj[i] = NAN;
        }
        if (o->ok[i]) {
            if (!o->has_best_obj || o->obj[i] < o->best_obj) o->best_obj = o->obj[i];
            o->has_best_obj = 1;
            nok++;
        }
        for (int k = 0; k < o->nvars; k++)
            if (sb_csv_number(c, i, cvar[k], &o->val[k][i]) != SB_OK) o->val[k][i] = NAN;
    }
    sb_csv_free(c);
    json_decref(root);
    return st;
}

static void obj_ranges(const opt_data *o, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = INFINITY, *x1 = -INFINITY, *y0 = INFINITY, *y1 = -INFINITY;
    int any_ok = o->has_best_obj;
    for (size_t i = 0; i < o->n; i++) {
        if (o->eval[i] < *x0) *x0 = o->eval[i];
        if (o->eval[i] > *x1) *x1 = o->eval[i];
        /* the y range follows the status-ok rows (penalised failures may be far off) */
        if (!isfinite(o->obj[i]) || (any_ok && !o->ok[i])) continue;
        if (o->obj[i] < *y0) *y0 = o->obj[i];
        if (o->obj[i] > *y1) *y1 = o->obj[i];
    }
    sb_plot_pad(x0, x1, 0.02);
    sb_plot_pad(y0, y1, 0.06);
}

/* Points of rows (ok == want_ok) with a finite y. */
static void points(const opt_data *o, const double *y, int want_ok, const char *sym, int colour)
{
    plcol0(colour);
    for (size_t i = 0; i < o->n; i++) {
        if (!isfinite(y[i]) || o->ok[i] != want_ok) continue;
        PLFLT px = o->eval[i], py = y[i];
        plstring(1, &px, &py, sym);
    }
}

static void draw_convergence(sb_fig *f, void *vctx)
{
    const opt_data *o = vctx;
    double x0, x1, y0, y1;
    obj_ranges(o, &x0, &x1, &y0, &y1);
    int nfail = 0; /* rows of another status that still have an objective to show */
    for (size_t i = 0; i < o->n; i++)
        nfail += !o->ok[i] && isfinite(o->obj[i]);
    sb_legend lg;
    sb_legend_init(&lg);
    sb_legend_symbol(&lg, "objective (status ok)", sb_run_colour(0), "●", 0.8);
    if (nfail) sb_legend_symbol(&lg, "objective (other status)", sb_run_colour(1), "×", 1.0);
    if (o->has_best_obj) sb_legend_line(&lg, "best so far (status ok)", SB_COL_FG, 1, CURVE_WIDTH);
    sb_fig_viewport(&lg, 0.1, 0.11, 0.9);
    plwind(x0, x1, y0, y1);
    sb_fig_axes();
    sb_fig_char(0.8);
    points(o, o->obj, 0, "×", sb_run_colour(1));
    points(o, o->obj, 1, "●", sb_run_colour(0));
    sb_fig_char(1.0);
    /* best so far over the ok rows, as a step line */
    if (o->has_best_obj && o->n > 0) {
        PLFLT *xs = malloc(2 * o->n * sizeof *xs), *ys = malloc(2 * o->n * sizeof *ys);
        if (xs && ys) {
            size_t m = 0;
            double best = INFINITY;
            for (size_t i = 0; i < o->n; i++) {
                if (!o->ok[i] || !isfinite(o->obj[i])) continue;
                if (m > 0) {
                    xs[m] = o->eval[i];
                    ys[m] = best;
                    m++;
                }
                if (o->obj[i] < best) best = o->obj[i];
                xs[m] = o->eval[i];
                ys[m] = best;
                m++;
            }
            if (m > 0) { /* carry the last best to the final evaluation */
                xs[m] = x1;
                ys[m] = best;
                m++;
            }
            plcol0(SB_COL_FG);
            plwidth(CURVE_WIDTH);
            plline((PLINT)m, xs, ys);
            plwidth(1.0);
        }
        free(xs);
        free(ys);
    }
    char title[160];
    if (o->has_best_obj)
        snprintf(title, sizeof title, "Convergence (minimisation): best objective %.6g",
                 o->best_obj);
    else
        snprintf(title, sizeof title, "Convergence (minimisation): no evaluation with status ok");
    sb_fig_label(f, "evaluation", "objective (-)", title);
    sb_legend_draw(f, &lg);
}

static void draw_variables(sb_fig *f, void *vctx)
{
    const opt_data *o = vctx;
    double x0, x1, y0, y1;
    obj_ranges(o, &x0, &x1, &y0, &y1);
    int nfail = 0;
    for (size_t i = 0; i < o->n; i++)
        nfail += !o->ok[i];
    sb_legend lg;
    sb_legend_init(&lg);
    sb_legend_symbol(&lg, "evaluation (status ok)", sb_run_colour(0), "●", 0.8);
    if (nfail) sb_legend_symbol(&lg, "evaluation (other status)", sb_run_colour(1), "×", 1.0);
    sb_legend_line(&lg, "best design", SB_COL_FG, 2, 1.0);
    double top = 0.9, bottom = 0.08, gap = 0.06;
    double h = (top - bottom - gap * (o->nvars - 1)) / o->nvars;
    for (int k = 0; k < o->nvars; k++) {
        double pt = top - k * (h + gap), pb = pt - h;
        double v0 = INFINITY, v1 = -INFINITY;
        for (size_t i = 0; i < o->n; i++) {
            if (!isfinite(o->val[k][i])) continue;
            if (o->val[k][i] < v0) v0 = o->val[k][i];
            if (o->val[k][i] > v1) v1 = o->val[k][i];
        }
        if (o->best_val[k] < v0) v0 = o->best_val[k];
        if (o->best_val[k] > v1) v1 = o->best_val[k];
        sb_plot_pad(&v0, &v1, 0.08);
        sb_fig_viewport(&lg, 0.1, pb, pt);
        plwind(x0, x1, v0, v1);
        plcol0(SB_COL_LIGHT);
        plwidth(0.5);
        plbox("g", 0.0, 0, "g", 0.0, 0);
        plcol0(SB_COL_FG);
        plwidth(1.0);
        plbox(k == o->nvars - 1 ? "bcnst" : "bcst", 0.0, 0, "bcfnstv", 0.0, 0);
        sb_fig_char(0.8);
        points(o, o->val[k], 0, "×", sb_run_colour(1));
        points(o, o->val[k], 1, "●", sb_run_colour(0));
        PLFLT bx[2] = {x0, x1}, by[2] = {o->best_val[k], o->best_val[k]};
        plcol0(SB_COL_FG);
        pllsty(2);
        plline(2, bx, by);
        pllsty(1);
        char esc[SB_LEGEND_TEXT + 16];
        sb_plot_escape(esc, sizeof esc, o->var[k]);
        plmtex("t", 0.8, 0.0, 0.0, esc); /* the key names the panel (its unit is in the key) */
        sb_fig_note(f, o->var[k]);
        if (k == 0) {
            char title[160];
            snprintf(title, sizeof title, "Design variables against the evaluation (%zu rows)",
                     o->n);
            sb_plot_escape(esc, sizeof esc, title);
            sb_fig_char(1.1);
            plmtex("t", 2.2, 0.5, 0.5, esc);
            sb_fig_char(1.0);
            snprintf(f->title, sizeof f->title, "%s", title);
            sb_legend_draw(f, &lg);
        }
        if (k == o->nvars - 1) {
            plmtex("b", 3.0, 0.5, 0.5, "evaluation");
            sb_fig_note(f, "evaluation");
        }
    }
}

static int plot_optimize_in_c(const char *dir, const char *out_dir, int formats, char *err,
                              size_t errlen)
{
    if (!sb_path_exists(dir)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such folder", dir);
    opt_data o;
    memset(&o, 0, sizeof o);
    int st = read_history(dir, &o, err, errlen);
    if (st == SB_OK) st = sb_mkdir_p(out_dir, err, errlen);
    if (st == SB_OK) {
        sb_figset fs;
        sb_figset_init(&fs, out_dir, formats);
        int vh = 120 + PANEL_H * o.nvars;
        if (vh < FIG_H) vh = FIG_H;
        if ((st = sb_figset_render(&fs, "convergence", FIG_W, FIG_H, draw_convergence, &o, err,
                                   errlen)) == SB_OK &&
            (st = sb_figset_render(&fs, "variables", FIG_W, vh, draw_variables, &o, err, errlen)) ==
                SB_OK)
            st = sb_figset_commit(&fs, err, errlen);
        if (st != SB_OK) sb_figset_abort(&fs);
    }
    opt_free(&o);
    return st;
}

int sb_plot_optimize(const char *dir, const char *out_dir, int formats, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, plot_optimize_in_c(dir, out_dir, formats, err, errlen));
}
