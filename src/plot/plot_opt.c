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
#include "sabot/design.h"
#include "core/fsutil.h"
#include "core/numloc.h"

#define FIG_W 960
#define FIG_H 620
#define PANEL_H 190 /* page height per variable panel */
#define MAX_VARS 16
#define CURVE_WIDTH 2.0
#define LEGEND_COLUMNS 2
#define XLABEL_SPACE 0.09 /* page fraction under the axis for the tick and axis labels */

/* ---------------- optimize ---------------- */

/* What an evaluation is, as the figures mark it. */
typedef enum row_kind {
    ROW_FEASIBLE,   /* status ok, constraints met (feasible 1, or no feasible column) */
    ROW_VIOLATES,   /* status ok, a constraint broken (feasible 0) */
    ROW_INFEASIBLE, /* status infeasible: the design cannot be built (penalised objective) */
    ROW_FAILED,     /* any other status (kernel-failure): penalised objective */
    NKINDS
} row_kind;

static const struct {
    const char *legend, *symbol;
    int colour;
    double scale;
} kind_style[NKINDS] = {
    [ROW_FEASIBLE] = {"feasible", "●", SB_COL_RUN + 0, 0.8},
    [ROW_VIOLATES] = {"constraint violated (status ok, feasible 0)", "○", SB_COL_RUN + 1, 0.9},
    [ROW_INFEASIBLE] = {"infeasible design (status infeasible)", "×", SB_COL_RUN + 3, 1.0},
    [ROW_FAILED] = {"failed (status kernel-failure)", "▲", SB_COL_RUN + 6, 0.8},
};

typedef struct opt_data {
    size_t n;
    double *eval; /* evaluation number */
    double *obj;  /* objective, NAN when missing */
    int *kind;    /* row_kind */
    size_t count[NKINDS];
    int nvars;
    char var[MAX_VARS][SB_LEGEND_TEXT];
    sb_plot_quantity q[MAX_VARS]; /* each variable's display unit (by its key's suffix) */
    double *val[MAX_VARS];        /* NAN when missing */
    double best_val[MAX_VARS];
    size_t unset[MAX_VARS]; /* rows whose value the key cannot take (0 = unset: the base design's
                               petal mass from its geometry), not drawn */
    int has_best_obj;       /* a feasible row exists: best_obj, best_eval are its best */
    double best_eval, best_obj;
} opt_data;

static void opt_free(opt_data *o)
{
    free(o->eval);
    free(o->obj);
    free(o->kind);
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
            sb_plot_quantity_of(key, NULL, &o->q[o->nvars]);
            o->best_val[o->nvars] = json_number_value(v) * o->q[o->nvars].factor;
            cvar[o->nvars++] = col;
        }
        if (st == SB_OK && o->nvars == 0)
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s: 'best' names no design variable (numeric design keys such as "
                         "geometry.scoop.position_mm)",
                         spath);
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
        o->kind = malloc(n * sizeof *o->kind);
        int bad = !o->eval || !o->obj || !o->kind;
        for (int k = 0; k < o->nvars; k++)
            bad |= !(o->val[k] = malloc(n * sizeof(double)));
        if (bad) {
            sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", hpath);
            st = SB_ERR_NOMEM;
        }
    }
    /* feasible: 1 when the row met every constraint (sb_optimizer_feasible); a history
     * written before the column was there counts every ok row as feasible */
    int cfeas = st == SB_OK ? sb_csv_find(c, "feasible") : -1;
    for (size_t i = 0; i < n && st == SB_OK; i++) {
        if ((st = sb_csv_number_req(c, i, ce, &o->eval[i], err, errlen)) != SB_OK) break;
        const char *status = sb_csv_text(c, i, cst);
        int ok = !strcmp(status, "ok");
        double feas = 1.0;
        if (ok && cfeas >= 0 && (st = sb_csv_number_req(c, i, cfeas, &feas, err, errlen)) != SB_OK)
            break;
        o->kind[i] = ok                              ? (feas != 0.0 ? ROW_FEASIBLE : ROW_VIOLATES)
                     : !strcmp(status, "infeasible") ? ROW_INFEASIBLE
                                                     : ROW_FAILED;
        o->count[o->kind[i]]++;
        if (sb_csv_number(c, i, cobj, &o->obj[i]) != SB_OK) {
            if (ok) {
                st = sb_csv_number_req(c, i, cobj, &o->obj[i], err, errlen);
                break;
            }
            o->obj[i] = NAN;
        }
        /* the best as the optimizer picks it (optimizer.c): feasible first, then the
         * smallest objective; the earliest of equal ones */
        if (o->kind[i] == ROW_FEASIBLE && (!o->has_best_obj || o->obj[i] < o->best_obj)) {
            o->best_obj = o->obj[i];
            o->best_eval = o->eval[i];
            o->has_best_obj = 1;
        }
        for (int k = 0; k < o->nvars; k++)
            if (sb_csv_number(c, i, cvar[k], &o->val[k][i]) != SB_OK)
                o->val[k][i] = NAN;
            else
                o->val[k][i] *= o->q[k].factor;
    }
    sb_csv_free(c);
    json_decref(root);
    return st;
}

#define RUG_FRAC 0.04 /* rows without a comparable objective: a strip this far below the top */

/* The windows: x over every evaluation, y over the status-ok rows (feasible or not: the
 * penalised objectives of the other statuses may be far off), with room at the top for the
 * strip of the rows of other statuses. */
static void obj_ranges(const opt_data *o, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = INFINITY, *x1 = -INFINITY, *y0 = INFINITY, *y1 = -INFINITY;
    int any_ok = o->count[ROW_FEASIBLE] + o->count[ROW_VIOLATES] > 0;
    for (size_t i = 0; i < o->n; i++) {
        if (o->eval[i] < *x0) *x0 = o->eval[i];
        if (o->eval[i] > *x1) *x1 = o->eval[i];
        int ok = o->kind[i] == ROW_FEASIBLE || o->kind[i] == ROW_VIOLATES;
        if (!isfinite(o->obj[i]) || (any_ok && !ok)) continue;
        if (o->obj[i] < *y0) *y0 = o->obj[i];
        if (o->obj[i] > *y1) *y1 = o->obj[i];
    }
    sb_plot_pad(x0, x1, 0.02);
    sb_plot_pad(y0, y1, 0.06);
    if (o->count[ROW_INFEASIBLE] + o->count[ROW_FAILED] > 0) *y1 += 2.0 * RUG_FRAC * (*y1 - *y0);
}

/* The rows of kind k: at y (display values; NULL: on the strip at the top, y_strip). */
static void points(const opt_data *o, const double *y, int k, double y_strip)
{
    plcol0(kind_style[k].colour);
    sb_fig_char(kind_style[k].scale);
    for (size_t i = 0; i < o->n; i++) {
        if (o->kind[i] != k) continue;
        PLFLT px = o->eval[i], py = y ? y[i] : y_strip;
        if (isfinite(py)) plstring(1, &px, &py, kind_style[k].symbol);
    }
    sb_fig_char(1.0);
}

/* Every kind's points, the feasible last (on top); on the convergence figure (y == NULL) the
 * statuses without a comparable objective on the strip at the top. */
static void all_points(const opt_data *o, const double *y, double y_strip)
{
    static const int order[NKINDS] = {ROW_FAILED, ROW_INFEASIBLE, ROW_VIOLATES, ROW_FEASIBLE};
    for (int j = 0; j < NKINDS; j++) {
        int k = order[j];
        int strip = !y && (k == ROW_INFEASIBLE || k == ROW_FAILED);
        points(o, y ? y : strip ? NULL : o->obj, k, y_strip);
    }
}

/* One legend entry per kind present; strip: the convergence figure's wording. */
static void kind_legend(const opt_data *o, sb_legend *lg, int strip)
{
    char text[SB_LEGEND_TEXT];
    for (int k = 0; k < NKINDS; k++) {
        if (!o->count[k]) continue;
        snprintf(text, sizeof text, "%s: %zu%s", kind_style[k].legend, o->count[k],
                 strip && (k == ROW_INFEASIBLE || k == ROW_FAILED) ? ", along the top" : "");
        sb_legend_symbol(lg, text, kind_style[k].colour, kind_style[k].symbol, kind_style[k].scale);
    }
}

#define BEST_SYMBOL "★"
#define BEST_SCALE 1.6

static void draw_convergence(sb_fig *f, void *vctx)
{
    const opt_data *o = vctx;
    double x0, x1, y0, y1;
    obj_ranges(o, &x0, &x1, &y0, &y1);
    sb_legend lg;
    sb_legend_init(&lg);
    kind_legend(o, &lg, 1);
    char text[SB_LEGEND_TEXT], num[48];
    if (o->has_best_obj) {
        sb_legend_line(&lg, "best so far over the feasible evaluations", SB_COL_FG, 1, CURVE_WIDTH);
        snprintf(text, sizeof text, "best design (evaluation %.0f)", o->best_eval);
        sb_legend_symbol(&lg, text, SB_COL_FG, BEST_SYMBOL, BEST_SCALE);
    }
    plvpor(0.1, 0.96, 0.04 + sb_legend_height_frac(&lg, LEGEND_COLUMNS) + XLABEL_SPACE, 0.9);
    plwind(x0, x1, y0, y1);
    sb_fig_axes(f);
    all_points(o, NULL, y1 - RUG_FRAC * (y1 - y0));
    /* best so far over the feasible rows, as a step line */
    if (o->has_best_obj && o->n > 0) {
        PLFLT *xs = malloc(2 * o->n * sizeof *xs), *ys = malloc(2 * o->n * sizeof *ys);
        if (xs && ys) {
            size_t m = 0;
            double best = INFINITY;
            for (size_t i = 0; i < o->n; i++) {
                if (o->kind[i] != ROW_FEASIBLE || !isfinite(o->obj[i])) continue;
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
        PLFLT bx = o->best_eval, by = o->best_obj;
        plcol0(SB_COL_FG);
        sb_fig_char(BEST_SCALE);
        plstring(1, &bx, &by, BEST_SYMBOL);
        sb_fig_char(1.0);
    }
    char title[160];
    if (o->has_best_obj) {
        sb_plot_format(num, sizeof num, o->best_obj, 6);
        snprintf(title, sizeof title, "Convergence (minimisation): best feasible objective %s",
                 num);
    } else {
        snprintf(title, sizeof title, "Convergence (minimisation): no feasible evaluation");
    }
    sb_fig_label(f, "evaluation", "objective (-)", title);
    sb_legend_draw_below(f, &lg, LEGEND_COLUMNS);
}

static void draw_variables(sb_fig *f, void *vctx)
{
    const opt_data *o = vctx;
    double x0, x1, y0, y1;
    obj_ranges(o, &x0, &x1, &y0, &y1);
    sb_legend lg;
    sb_legend_init(&lg);
    kind_legend(o, &lg, 0);
    sb_legend_line(&lg, "best design", SB_COL_FG, 2, 1.0);
    double top = 0.9, gap = 0.06;
    /* a few entries: one column (two of the long "constraint violated ..." entry overflow the
     * page's width on a tall figure) */
    int lcols = lg.n <= 3 ? 1 : LEGEND_COLUMNS;
    double bottom = 0.03 + sb_legend_height_frac(&lg, lcols) + 0.5 * XLABEL_SPACE;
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
        sb_plot_quantity_pad(&o->q[k], &v0, &v1, 0.08);
        plvpor(0.1, 0.96, pb, pt);
        plwind(x0, x1, v0, v1);
        sb_fig_box(f, k == o->nvars - 1 ? "gbcnst" : "gbcst", "gbcnstv");
        all_points(o, o->val[k], 0.0);
        PLFLT bx[2] = {x0, x1}, by[2] = {o->best_val[k], o->best_val[k]};
        plcol0(SB_COL_FG);
        pllsty(2);
        plline(2, bx, by);
        pllsty(1);
        char name[SB_LEGEND_TEXT + 32], esc[2 * SB_LEGEND_TEXT + 64];
        /* a key names its SI unit; shown in another (mass in g), the panel says so */
        int w = snprintf(name, sizeof name, o->q[k].factor != 1.0 ? "%s (shown in %s)" : "%s (%s)",
                         o->var[k], o->q[k].unit[0] ? o->q[k].unit : "-");
        if (o->unset[k] && w > 0 && (size_t)w < sizeof name) /* e.g. the baseline's own mass */
            snprintf(name + w, sizeof name - (size_t)w, "; %zu row%s unset, not drawn", o->unset[k],
                     o->unset[k] == 1 ? "" : "s");
        sb_plot_escape(esc, sizeof esc, name);
        plmtex("t", 0.8, 0.0, 0.0, esc); /* the key names the panel, in its display unit */
        sb_fig_note(f, name);
        if (k == 0) {
            char title[160];
            snprintf(title, sizeof title, "Design variables against the evaluation (%zu rows)",
                     o->n);
            sb_plot_escape(esc, sizeof esc, title);
            sb_fig_char(1.1);
            plmtex("t", 2.2, 0.5, 0.5, esc);
            sb_fig_char(1.0);
            snprintf(f->title, sizeof f->title, "%s", title);
        }
        if (k == o->nvars - 1) {
            plmtex("b", 3.0, 0.5, 0.5, "evaluation");
            sb_fig_note(f, "evaluation");
            sb_legend_draw_below(f, &lg, lcols);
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
    for (int k = 0; st == SB_OK && k < o.nvars; k++) /* "unset" is no value to draw */
        for (size_t i = 0; i < o.n; i++)
            if (isfinite(o.val[k][i]) && sb_design_check_range(o.var[k], o.val[k][i], NULL, 0)) {
                o.val[k][i] = NAN;
                o.unset[k]++;
            }
    if (st == SB_OK) st = sb_mkdir_p(out_dir, err, errlen);
    if (st == SB_OK) {
        sb_figset fs;
        sb_figset_init(&fs, out_dir, formats);
        int vh = 200 + PANEL_H * o.nvars; /* the legend below the panels */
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
