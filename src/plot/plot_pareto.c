/* plot_pareto.c: the figure of a Pareto front over any two or three metrics (plot.h
 * sb_plot_pareto_view): the front numbered as in pareto.csv, its knee, the baseline designs and
 * the other evaluations of the study in grey, on axes in the engineering units of the quantity
 * table (plot_quantity.c) framed on the front (or on everything read), with a sentence on the
 * front composed from its numbers, the hypervolume, reference point and spread of summary.json's
 * "pareto" object. Depends on csvread.h (pareto.csv, baselines.csv, history.csv), jansson
 * (summary.json), fsutil.h and plot.h's figure machinery. */
#include "sabot/plot.h"

#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <plplot.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "plot/csvread.h"
#include "core/fsutil.h"
#include "core/numloc.h"

#define FIG_W 1000
#define FIG_H 760
#define LEFT 0.09 /* the plot of two metrics, page fractions */
#define RIGHT 0.97
#define BOTTOM 0.03
#define XLABEL_SPACE 0.09 /* under the axis for the tick and axis labels */
#define LEGEND_COLUMNS 2
#define FIG3_W 1200
#define FIG3_H 1000
#define MAX_METRICS 3
#define UNIT_MAX 24
#define VERDICT_MAX 512
#define TITLE_LINES 2
#define SUB_LINES 5    /* under the title: verdict (2), measures (2), rows left out (1) */
#define HEADER_X0 0.03 /* the header spans the page from HEADER_X0 to HEADER_X1 */
#define HEADER_X1 0.97
#define HEADER_GAP 1.0        /* plot to the header's last line, in its character heights */
#define HEADER_TOP_MM 2.0     /* above the title */
#define FIG_CHAR_MM_SCALE 0.8 /* plot.c's FIG_CHAR_SCALE: sb_fig_char(1) in default heights */
#define GLYPH_W 0.72          /* mean glyph width / character height (DejaVu Sans, generous) */
#define CURVE_WIDTH 2.0
#define PAD_FRAC 0.07 /* view all: the margin round everything read */
#define REF_NEAR                                                                                   \
    1.0              /* view all: the reference point is drawn within this many spans of the data  \
                      */
#define VIEW_PAD 0.2 /* view front: the margin round the front, of its range */
#define VIEW_NEAR                                                                                  \
    0.5               /* view front: a baseline or the reference point within this many widths     \
                         of the front's padded frame (on every axis) joins the frame */
#define SUB_CHAR 0.85 /* character height of the lines under the title */
#define TITLE_CHAR 1.1
#define LINE_STEP 1.5 /* line pitch under the title, in their character heights */
#define COL_CLOUD SB_COL_SCRATCH
#define AXIS_DIGITS 6 /* tick labels of up to this many digits before an exponent is split off */

static const char *const default_metrics[] = {"contact_time_s", "separation_distance_m"};

/* The placed rows of one file (display units) and what was left out. */
typedef struct table {
    size_t n, left_out;
    PLFLT *v[MAX_METRICS];
    int *point;                /* pareto.csv: the point numbers */
    char (*name)[SB_NAME_MAX]; /* baselines.csv: the design names */
    int knee_seen;             /* pareto.csv: a row (placed or not) is the knee */
} table;

typedef struct front_fig {
    int nm;
    char metric[MAX_METRICS][SB_NAME_MAX];
    char unit[MAX_METRICS][UNIT_MAX]; /* SI unit from summary.json, "" when not given */
    sb_plot_quantity q[MAX_METRICS];
    char source[SB_PATH_MAX + 64]; /* where the metrics come from, for messages */
    table front, base, cloud;
    int missing[MAX_METRICS]; /* some row left out for this metric */
    int tradeoff;             /* 1, 0, or -1 when not said */
    int view;                 /* SB_PLOT_VIEW_FRONT or SB_PLOT_VIEW_ALL */
    size_t cloud_beyond;      /* grey evaluations outside the axes (view front), not drawn */
    int knee_point, knee;     /* the knee's point number (0: none) and its front row (-1: none) */
    int has_hv, has_hvn, has_spread, has_ref, ref_shown;
    double hv, hvn, spread;
    PLFLT ref[MAX_METRICS]; /* display units */
    char ref_source[64];
    PLFLT lo[MAX_METRICS], hi[MAX_METRICS]; /* axis ranges */
    size_t labels_skipped;                  /* point numbers left out where crowded */
} front_fig;

static void table_free(table *t)
{
    for (int k = 0; k < MAX_METRICS; k++)
        free(t->v[k]);
    free(t->point);
    free(t->name);
    memset(t, 0, sizeof *t);
}

/* ---------------- summary.json's "pareto" object ---------------- */

static int bad_key(const char *path, const char *key, const char *what, char *err, size_t errlen)
{
    return sb_fail(err, errlen, SB_ERR_INPUT, "%s: pareto.%s: %s", path, key, what);
}

static int read_metrics(const char *path, json_t *pj, front_fig *p, char *err, size_t errlen)
{
    json_t *m = json_object_get(pj, "metrics");
    if (!json_is_array(m) || json_array_size(m) < 2 || json_array_size(m) > MAX_METRICS)
        return bad_key(path, "metrics", "expected a list of 2 or 3 metric names", err, errlen);
    p->nm = (int)json_array_size(m);
    for (int k = 0; k < p->nm; k++) {
        const char *s = json_string_value(json_array_get(m, (size_t)k));
        if (!s || !*s || strlen(s) >= SB_NAME_MAX)
            return bad_key(path, "metrics", "expected a list of 2 or 3 metric names", err, errlen);
        for (int j = 0; j < k; j++)
            if (!strcmp(p->metric[j], s))
                return sb_fail(err, errlen, SB_ERR_INPUT, "%s: pareto.metrics: '%s' named twice",
                               path, s);
        snprintf(p->metric[k], sizeof p->metric[k], "%s", s);
    }
    json_t *u = json_object_get(pj, "units");
    if (u && (!json_is_array(u) || json_array_size(u) != (size_t)p->nm))
        return bad_key(path, "units", "expected one unit per metric", err, errlen);
    for (int k = 0; u && k < p->nm; k++) {
        const char *s = json_string_value(json_array_get(u, (size_t)k));
        if (!s) return bad_key(path, "units", "expected one unit per metric", err, errlen);
        snprintf(p->unit[k], sizeof p->unit[k], "%s", s);
    }
    return SB_OK;
}

/* An optional finite number at key: 1 read, 0 absent (or null), -1 not a finite number. */
static int opt_number(json_t *pj, const char *key, double *v)
{
    json_t *x = json_object_get(pj, key);
    if (!x || json_is_null(x)) return 0;
    if (!json_is_number(x) || !isfinite(json_number_value(x))) return -1;
    *v = json_number_value(x);
    return 1;
}

/* Over 60 lines: one check per optional key, each with its own message. */
static int read_measures(const char *path, json_t *pj, front_fig *p, char *err, size_t errlen)
{
    json_t *t = json_object_get(pj, "tradeoff");
    if (t && !json_is_boolean(t))
        return bad_key(path, "tradeoff", "expected true or false", err, errlen);
    p->tradeoff = t ? json_is_true(t) : -1;
    json_t *v = json_object_get(pj, "verdict"); /* checked; the figure composes its own */
    if (v && !json_is_string(v))
        return bad_key(path, "verdict", "expected a sentence", err, errlen);
    static const struct {
        const char *key;
        size_t off_v, off_has;
    } nums[] = {
        {"hypervolume", offsetof(front_fig, hv), offsetof(front_fig, has_hv)},
        {"hypervolume_normalised", offsetof(front_fig, hvn), offsetof(front_fig, has_hvn)},
        {"spread", offsetof(front_fig, spread), offsetof(front_fig, has_spread)},
    };
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
        double x = 0.0;
        int r = opt_number(pj, nums[i].key, &x);
        if (r < 0) return bad_key(path, nums[i].key, "expected a finite number", err, errlen);
        *(double *)((char *)p + nums[i].off_v) = x;
        *(int *)((char *)p + nums[i].off_has) = r;
    }
    json_t *r = json_object_get(pj, "reference");
    if (r && !json_is_null(r)) {
        if (!json_is_array(r) || json_array_size(r) != (size_t)p->nm)
            return bad_key(path, "reference", "expected one finite number per metric", err, errlen);
        for (int k = 0; k < p->nm; k++) {
            json_t *x = json_array_get(r, (size_t)k);
            if (!json_is_number(x) || !isfinite(json_number_value(x)))
                return bad_key(path, "reference", "expected one finite number per metric", err,
                               errlen);
            p->ref[k] = json_number_value(x); /* SI until the quantities are known */
        }
        p->has_ref = 1;
    }
    json_t *rs = json_object_get(pj, "reference_source");
    if (rs && !json_is_string(rs))
        return bad_key(path, "reference_source", "expected a string", err, errlen);
    if (rs) snprintf(p->ref_source, sizeof p->ref_source, "%s", json_string_value(rs));
    json_t *k = json_object_get(pj, "knee");
    if (k && !json_is_null(k)) {
        if (!json_is_integer(k) || json_integer_value(k) < 1 || json_integer_value(k) > INT_MAX)
            return bad_key(path, "knee", "expected a point number of pareto.csv or null", err,
                           errlen);
        p->knee_point = (int)json_integer_value(k);
    }
    return SB_OK;
}

/* The front's metrics and measures: summary.json's "pareto" object, or today's two metrics
 * for a folder without one. */
static int read_summary(const char *dir, front_fig *p, char *err, size_t errlen)
{
    char path[SB_PATH_MAX + 32];
    sb_path_join(path, sizeof path, dir, "summary.json");
    p->tradeoff = -1;
    p->knee = -1;
    json_t *root = sb_path_exists(path) ? sbi_load_json_file(path, err, errlen) : NULL;
    if (sb_path_exists(path) && !root) return SB_ERR_INPUT;
    json_t *pj = root ? json_object_get(root, "pareto") : NULL;
    int st = SB_OK;
    if (pj && !json_is_object(pj)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: 'pareto' is not an object", path);
    } else if (pj) {
        snprintf(p->source, sizeof p->source, "named by %s pareto.metrics", path);
        if ((st = read_metrics(path, pj, p, err, errlen)) == SB_OK)
            st = read_measures(path, pj, p, err, errlen);
    } else {
        snprintf(p->source, sizeof p->source,
                 "of a front without pareto.metrics in summary.json: contact_time_s and "
                 "separation_distance_m");
        p->nm = 2;
        for (int k = 0; k < 2; k++)
            snprintf(p->metric[k], sizeof p->metric[k], "%s", default_metrics[k]);
    }
    json_decref(root);
    for (int k = 0; k < p->nm && st == SB_OK; k++) {
        sb_plot_quantity_of(p->metric[k], p->unit[k], &p->q[k]);
        if (p->has_ref) p->ref[k] *= p->q[k].factor;
    }
    return st;
}

/* ---------------- the tables ---------------- */

enum { T_POINT = 1, T_NAME = 2, T_STATUS = 4, T_NONEMPTY = 8 };

/* A cell that says "not reached": empty, null or nan (csvread's other non-numbers are errors). */
static int not_reached_text(const char *s)
{
    return !*s || !strcasecmp(s, "null") || !strcasecmp(s, "nan") || !strcasecmp(s, "-nan");
}

typedef struct columns {
    int m[MAX_METRICS], reached[MAX_METRICS], point, name, status, feasible;
} columns;

static int find_columns(const front_fig *p, const sb_csv *c, int flags, columns *col, char *err,
                        size_t errlen)
{
    for (int k = 0; k < p->nm; k++) {
        if ((col->m[k] = sb_csv_find(c, p->metric[k])) < 0)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: missing column '%s' (a metric %s)",
                           sb_csv_path(c), p->metric[k], p->source);
        char rname[SB_NAME_MAX + 16];
        snprintf(rname, sizeof rname, "%s_reached", p->metric[k]);
        col->reached[k] = sb_csv_find(c, rname);
    }
    col->point = flags & T_POINT ? sb_csv_find(c, "point") : -1;
    col->feasible = flags & T_STATUS ? sb_csv_find(c, "feasible") : -1;
    int st = SB_OK;
    if (flags & T_NAME) st = sb_csv_require(c, "design", &col->name, err, errlen);
    if (st == SB_OK && (flags & T_STATUS))
        st = sb_csv_require(c, "status", &col->status, err, errlen);
    return st;
}

static int table_alloc(table *t, int nm, size_t rows, int flags)
{
    size_t n = rows ? rows : 1;
    int bad = 0;
    for (int k = 0; k < nm; k++)
        bad |= !(t->v[k] = malloc(n * sizeof *t->v[k]));
    if (flags & T_POINT) bad |= !(t->point = malloc(n * sizeof *t->point));
    if (flags & T_NAME) bad |= !(t->name = malloc(n * sizeof *t->name));
    return bad ? SB_ERR_NOMEM : SB_OK;
}

/* Row i into t (placed, or counted as left out). */
static int read_row(front_fig *p, const sb_csv *c, const columns *col, size_t i, int flags,
                    table *t, char *err, size_t errlen)
{
    int pt = (int)i + 1;
    if (col->point >= 0) {
        double x;
        int st = sb_csv_number_req(c, i, col->point, &x, err, errlen);
        if (st != SB_OK) return st;
        pt = (int)x;
    }
    if (pt == p->knee_point) t->knee_seen = 1;
    double v[MAX_METRICS];
    int placed = 1;
    for (int k = 0; k < p->nm; k++) {
        const char *r = col->reached[k] >= 0 ? sb_csv_text(c, i, col->reached[k]) : "";
        if (!strcmp(r, "0") || not_reached_text(sb_csv_text(c, i, col->m[k]))) {
            placed = 0;
            p->missing[k] = 1;
            continue;
        }
        int st = sb_csv_number_req(c, i, col->m[k], &v[k], err, errlen);
        if (st != SB_OK) return st;
    }
    if (!placed) {
        t->left_out++;
        return SB_OK;
    }
    for (int k = 0; k < p->nm; k++)
        t->v[k][t->n] = v[k] * p->q[k].factor;
    if (flags & T_POINT) t->point[t->n] = pt;
    if (flags & T_NAME) snprintf(t->name[t->n], SB_NAME_MAX, "%s", sb_csv_text(c, i, col->name));
    t->n++;
    return SB_OK;
}

/* The rows of path into t. T_STATUS: only the rows of status ok (and feasible 1 when the file
 * has the column); T_NONEMPTY: a file without a placed row is an error. */
static int read_table(front_fig *p, const char *path, int flags, table *t, char *err, size_t errlen)
{
    sb_csv *c = NULL;
    int st = sb_csv_read(path, &c, err, errlen);
    if (st != SB_OK) return st == SB_ERR_IO ? SB_ERR_INPUT : st;
    columns col;
    st = find_columns(p, c, flags, &col, err, errlen);
    size_t rows = sb_csv_nrows(c);
    if (st == SB_OK && rows == 0 && !(flags & T_STATUS))
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: no data rows", path);
    if (st == SB_OK && table_alloc(t, p->nm, rows, flags) != SB_OK)
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
    for (size_t i = 0; i < rows && st == SB_OK; i++) {
        if ((flags & T_STATUS) &&
            (strcmp(sb_csv_text(c, i, col.status), "ok") ||
             (col.feasible >= 0 && strcmp(sb_csv_text(c, i, col.feasible), "1"))))
            continue;
        st = read_row(p, c, &col, i, flags, t, err, errlen);
    }
    if (st == SB_OK && (flags & T_NONEMPTY) && t->n == 0)
        st = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s: no row with every metric of the front (all %zu have one not reached)",
                     path, rows);
    sb_csv_free(c);
    return st;
}

/* The front's rows in the order of M1 (pareto.csv is written so; older files need not be). */
static int sort_front(front_fig *p, char *err, size_t errlen)
{
    table *t = &p->front;
    size_t n = t->n;
    PLFLT *v = malloc(n * sizeof *v);
    int *pt = malloc(n * sizeof *pt);
    size_t *idx = malloc(n * sizeof *idx);
    if (!v || !pt || !idx) {
        free(v);
        free(pt);
        free(idx);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    /* insertion sort of the row indices (fronts are short; stable) */
    for (size_t i = 0; i < n; i++) {
        size_t j = i;
        for (; j > 0 && t->v[0][idx[j - 1]] > t->v[0][i]; j--)
            idx[j] = idx[j - 1];
        idx[j] = i;
    }
    for (int k = 0; k < p->nm; k++) {
        for (size_t i = 0; i < n; i++)
            v[i] = t->v[k][idx[i]];
        memcpy(t->v[k], v, n * sizeof *v);
    }
    for (size_t i = 0; i < n; i++)
        pt[i] = t->point[idx[i]];
    memcpy(t->point, pt, n * sizeof *pt);
    free(idx);
    free(v);
    free(pt);
    for (size_t i = 0; i < n; i++)
        if (p->knee_point && t->point[i] == p->knee_point) p->knee = (int)i;
    return SB_OK;
}

/* View all: the axis ranges of everything read with a margin, the reference point when it is
 * near them. */
static void frame_all(front_fig *p)
{
    const table *ts[] = {&p->front, &p->base, &p->cloud};
    for (int k = 0; k < p->nm; k++) {
        p->lo[k] = INFINITY;
        p->hi[k] = -INFINITY;
        for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++)
            for (size_t i = 0; i < ts[j]->n; i++) {
                p->lo[k] = fmin(p->lo[k], ts[j]->v[k][i]);
                p->hi[k] = fmax(p->hi[k], ts[j]->v[k][i]);
            }
    }
    p->ref_shown = p->has_ref;
    for (int k = 0; k < p->nm && p->ref_shown; k++) {
        double span = fmax(p->hi[k] - p->lo[k], p->q[k].min_span);
        p->ref_shown =
            p->ref[k] >= p->lo[k] - REF_NEAR * span && p->ref[k] <= p->hi[k] + REF_NEAR * span;
    }
    for (int k = 0; k < p->nm; k++) {
        double lo = p->lo[k], hi = p->hi[k];
        if (p->ref_shown) {
            lo = fmin(lo, p->ref[k]);
            hi = fmax(hi, p->ref[k]);
        }
        sb_plot_quantity_pad(&p->q[k], &lo, &hi, PAD_FRAC);
        p->lo[k] = lo;
        p->hi[k] = hi;
    }
}

/* x (one value per metric) lies within VIEW_NEAR widths of the frame lo..hi on every axis. */
static int near_frame(const front_fig *p, const double *lo, const double *hi, const PLFLT *x)
{
    for (int k = 0; k < p->nm; k++) {
        double w = VIEW_NEAR * (hi[k] - lo[k]);
        if (!(x[k] >= lo[k] - w && x[k] <= hi[k] + w)) return 0;
    }
    return 1;
}

/* View front: the ranges of the front's points (the knee among them) padded by VIEW_PAD of
 * their range (a single value as sb_plot_quantity_pad makes it), widened to the reference point
 * and the baselines near that frame. */
static void frame_front(front_fig *p)
{
    double lo[MAX_METRICS], hi[MAX_METRICS], flo[MAX_METRICS], fhi[MAX_METRICS];
    const table *fr = &p->front;
    for (int k = 0; k < p->nm; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
        for (size_t i = 0; i < fr->n; i++) {
            lo[k] = fmin(lo[k], fr->v[k][i]);
            hi[k] = fmax(hi[k], fr->v[k][i]);
        }
        flo[k] = lo[k];
        fhi[k] = hi[k];
        sb_plot_quantity_pad(&p->q[k], &flo[k], &fhi[k], VIEW_PAD);
    }
    PLFLT x[MAX_METRICS];
    p->ref_shown = p->has_ref && near_frame(p, flo, fhi, p->ref);
    for (int k = 0; k < p->nm && p->ref_shown; k++) {
        lo[k] = fmin(lo[k], p->ref[k]);
        hi[k] = fmax(hi[k], p->ref[k]);
    }
    for (size_t i = 0; i < p->base.n; i++) {
        for (int k = 0; k < p->nm; k++)
            x[k] = p->base.v[k][i];
        if (!near_frame(p, flo, fhi, x)) continue;
        for (int k = 0; k < p->nm; k++) {
            lo[k] = fmin(lo[k], x[k]);
            hi[k] = fmax(hi[k], x[k]);
        }
    }
    for (int k = 0; k < p->nm; k++) {
        sb_plot_quantity_pad(&p->q[k], &lo[k], &hi[k], VIEW_PAD);
        p->lo[k] = lo[k];
        p->hi[k] = hi[k];
    }
}

/* View front: the grey evaluations inside the axes on every metric kept, the others counted in
 * cloud_beyond (a baseline outside is drawn at the edge instead, see draw_baselines). */
static void clip_cloud(front_fig *p)
{
    table *c = &p->cloud;
    size_t n = 0;
    for (size_t i = 0; i < c->n; i++) {
        int in = 1;
        for (int k = 0; k < p->nm && in; k++)
            in = c->v[k][i] >= p->lo[k] && c->v[k][i] <= p->hi[k];
        if (!in) continue;
        for (int k = 0; k < p->nm; k++)
            c->v[k][n] = c->v[k][i];
        n++;
    }
    p->cloud_beyond = c->n - n;
    c->n = n;
}

/* The axis ranges of the view. */
static void ranges(front_fig *p)
{
    if (p->view == SB_PLOT_VIEW_ALL) {
        frame_all(p);
        return;
    }
    frame_front(p);
    clip_cloud(p);
}

/* ---------------- drawing ---------------- */

static void metric_list(const front_fig *p, const char *last_sep, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int k = 0; k < p->nm; k++) {
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s",
                 k == 0           ? ""
                 : k == p->nm - 1 ? last_sep
                                  : ", ",
                 p->q[k].label);
    }
}

static void title_text(const front_fig *p, char *buf, size_t n)
{
    char list[3 * sizeof p->q[0].label + 16];
    if (p->tradeoff == 0) {
        metric_list(p, " and ", list, sizeof list);
        snprintf(buf, n, "No trade-off: %s", list);
    } else {
        metric_list(p, p->nm == 2 ? " against " : " and ", list, sizeof list);
        snprintf(buf, n, "Pareto front: %s", list);
    }
}

/* The rows left out, by the metrics that were not reached: "" when none. */
static void left_out_note(const front_fig *p, char *buf, size_t n)
{
    buf[0] = '\0';
    if (!p->front.left_out && !p->base.left_out) return;
    char which[3 * sizeof p->q[0].label + 16] = "";
    for (int k = 0; k < p->nm; k++) {
        if (!p->missing[k]) continue;
        size_t l = strlen(which);
        snprintf(which + l, sizeof which - l, "%s%s", l ? " or " : "", p->q[k].label);
    }
    snprintf(buf, n, "not shown, %s not reached: %zu front row%s", which, p->front.left_out,
             p->front.left_out == 1 ? "" : "s");
    if (p->base.left_out == 1) {
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, ", 1 baseline");
    } else if (p->base.left_out > 1) {
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, ", baselines (%zu)", p->base.left_out);
    }
}

/* Splits text into lines of at most width characters (UTF-8 code points), at spaces. */
static int wrap(const char *text, size_t width, char lines[][VERDICT_MAX], int max)
{
    int n = 0;
    const char *s = text;
    while (*s && n < max) {
        while (*s == ' ')
            s++;
        size_t len = strlen(s), cut = len, cps = 0, last_space = 0;
        for (size_t i = 0; i < len; i++) {
            if (((unsigned char)s[i] & 0xC0) != 0x80) cps++;
            if (s[i] == ' ') last_space = i;
            if (cps > width) {
                cut = last_space ? last_space : i;
                break;
            }
        }
        if (n == max - 1) cut = len; /* the last line takes the rest */
        snprintf(lines[n], VERDICT_MAX, "%.*s", (int)cut, s);
        n++;
        s += cut;
    }
    return n;
}

/* Characters of height rel that fit across the header (HEADER_X0..HEADER_X1 of the page). */
static size_t chars_across(double rel)
{
    PLFLT def, ht, sx0, sx1, sy0, sy1;
    sb_fig_char(rel);
    plgchr(&def, &ht);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    double w = (HEADER_X1 - HEADER_X0) * (sx1 - sx0), cw = GLYPH_W * ht;
    sb_fig_char(1.0);
    return cw > 0.0 && w > 0.0 ? (size_t)(w / cw) : 80;
}

static void number_text(char *buf, size_t n, double v)
{
    snprintf(buf, n, "%.3g", v);
}

#define RANGE_DIGITS 3    /* significant digits of the larger end of a range */
#define RANGE_MORE 3      /* decimals added at most to tell the two ends apart */
#define RANGE_FIXED_MAX 6 /* from 10^6 up (or under 10^RANGE_FIXED_MIN) in %.3g */
#define RANGE_FIXED_MIN (-4)

/* "lo-hi" with as many decimals for both as RANGE_DIGITS significant digits of the larger
 * (more when the ends would read the same), one value when they do anyway, "lo to hi" when an
 * end is negative. */
static void range_text(char *buf, size_t n, double lo, double hi)
{
    double mag = fmax(fabs(lo), fabs(hi));
    int e = mag > 0.0 ? (int)floor(log10(mag)) : 0;
    char a[48], b[48];
    if (e >= RANGE_FIXED_MAX || e < RANGE_FIXED_MIN) {
        number_text(a, sizeof a, lo);
        number_text(b, sizeof b, hi);
    } else {
        int dec = e >= RANGE_DIGITS - 1 ? 0 : RANGE_DIGITS - 1 - e;
        for (int more = 0; more <= (lo == hi ? 0 : RANGE_MORE); more++) {
            snprintf(a, sizeof a, "%.*f", dec + more, lo);
            snprintf(b, sizeof b, "%.*f", dec + more, hi);
            if (strcmp(a, b)) break;
        }
        if (lo == 0.0) snprintf(a, sizeof a, "0");
    }
    if (lo == hi || !strcmp(a, b))
        snprintf(buf, n, "%s", a);
    else
        snprintf(buf, n, "%s%s%s", a, lo < 0.0 || hi < 0.0 ? " to " : "-", b);
}

/* The sentence under the title, from the front's numbers in the axes' labels and units:
 * "7 non-dominated designs: separation distance 1.00-1.40 m, pitch reached at separation
 * 2.48-5.40 deg; knee: point 6", or without a trade-off "1 design minimises both: contact time
 * 0 ms, separation distance 0.405 m (point 1)". The ranges are the placed rows'. */
static void front_sentence(const front_fig *p, char *buf, size_t n)
{
    const table *fr = &p->front;
    size_t rows = fr->n + fr->left_out;
    const char *all = p->nm == 2 ? "both" : "all three";
    if (p->tradeoff == 0)
        snprintf(buf, n, "%zu design%s minimise%s %s: ", rows, rows == 1 ? "" : "s",
                 rows == 1 ? "s" : "", all);
    else
        snprintf(buf, n, "%zu non-dominated design%s: ", rows, rows == 1 ? "" : "s");
    for (int k = 0; k < p->nm; k++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < fr->n; i++) {
            lo = fmin(lo, fr->v[k][i]);
            hi = fmax(hi, fr->v[k][i]);
        }
        char r[112];
        range_text(r, sizeof r, lo, hi);
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s %s%s%s", k ? ", " : "", p->q[k].label, r,
                 p->q[k].unit[0] ? " " : "", p->q[k].unit);
    }
    size_t l = strlen(buf);
    if (p->tradeoff == 0 && fr->n == 1)
        snprintf(buf + l, n - l, " (point %d)", fr->point[0]);
    else if (p->knee_point)
        snprintf(buf + l, n - l, "; knee: point %d", p->knee_point);
}

/* "hypervolume H UNIT (normalised h) against the reference point (r1 u1, r2 u2), SOURCE;
 * spread s": the parts summary.json gives; "" when it gives none. */
static void measures_text(const front_fig *p, char *buf, size_t n)
{
    char v[32];
    buf[0] = '\0';
    if (p->has_hv) {
        char unit[3 * UNIT_MAX + 8] = "";
        double factor = 1.0;
        for (int k = 0; k < p->nm; k++) {
            factor *= p->q[k].factor;
            if (!p->q[k].unit[0]) continue;
            size_t l = strlen(unit);
            snprintf(unit + l, sizeof unit - l, "%s%s", l ? "·" : "", p->q[k].unit);
        }
        number_text(v, sizeof v, p->hv * factor);
        snprintf(buf, n, "hypervolume %s%s%s", v, unit[0] ? " " : "", unit);
    }
    size_t l = strlen(buf);
    if (p->has_hvn) {
        number_text(v, sizeof v, p->hvn);
        snprintf(buf + l, n - l, "%s%s%s", l ? " (normalised " : "normalised hypervolume ", v,
                 l ? ")" : "");
    }
    if (p->has_ref) {
        l = strlen(buf);
        snprintf(buf + l, n - l, "%sreference point (", l ? " against the " : "");
        for (int k = 0; k < p->nm; k++) {
            number_text(v, sizeof v, p->ref[k]);
            l = strlen(buf);
            snprintf(buf + l, n - l, "%s%s%s%s", k ? ", " : "", v, p->q[k].unit[0] ? " " : "",
                     p->q[k].unit);
        }
        const char *src = p->ref_source;
        if (!strcmp(src, "nadir+10%")) src = "the nadir + 10 % of each range";
        if (!strcmp(src, "file")) src = "from the objective file";
        l = strlen(buf);
        snprintf(buf + l, n - l, ")%s%s%s", *src ? ", " : "", src,
                 p->ref_shown ? "" : " (outside the axes)");
    }
    if (p->has_spread) {
        number_text(v, sizeof v, p->spread);
        l = strlen(buf);
        snprintf(buf + l, n - l, "%sspread %s", l ? "; " : "", v);
    }
}

typedef struct header {
    char title[TITLE_LINES][VERDICT_MAX];
    char lines[SUB_LINES][VERDICT_MAX];
    int ntitle, nlines;
    char full_title[256];
    char said[3][VERDICT_MAX]; /* the lines' texts unwrapped, for the SVG's <desc> */
} header;

/* The title (wrapped) and the lines under it: the front's sentence, the measures, the rows
 * left out. */
static void make_header(const front_fig *p, header *h)
{
    memset(h, 0, sizeof *h);
    title_text(p, h->full_title, sizeof h->full_title);
    h->ntitle = wrap(h->full_title, chars_across(TITLE_CHAR), h->title, TITLE_LINES);
    size_t width = chars_across(SUB_CHAR);
    front_sentence(p, h->said[0], sizeof h->said[0]);
    measures_text(p, h->said[1], sizeof h->said[1]);
    left_out_note(p, h->said[2], sizeof h->said[2]);
    static const int max_lines[3] = {2, 2, 1};
    for (int k = 0; k < 3; k++)
        if (h->said[k][0]) h->nlines += wrap(h->said[k], width, h->lines + h->nlines, max_lines[k]);
}

/* Height of the header in mm (def: the default character height, mm). */
static double header_mm(const header *h, double def)
{
    double base = def * FIG_CHAR_MM_SCALE;
    return base * (HEADER_GAP * SUB_CHAR +
                   LINE_STEP * (TITLE_CHAR * h->ntitle + SUB_CHAR * h->nlines)) +
           HEADER_TOP_MM;
}

/* The page height fraction the header needs above the plot. */
static double header_frac(const header *h)
{
    PLFLT def, ht, sx0, sx1, sy0, sy1;
    plgchr(&def, &ht);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    return sy1 > sy0 ? header_mm(h, def) / (sy1 - sy0) : 0.15;
}

/* Draws the header across the page above y = top (page fraction) and records its text; the
 * caller's viewport is restored. */
static void draw_header(sb_fig *f, const header *h, double top)
{
    PLFLT vx0, vx1, vy0, vy1, def, ht;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plvpor(HEADER_X0, HEADER_X1, top - 0.1, top);
    plgchr(&def, &ht);
    double base = def * FIG_CHAR_MM_SCALE, y = HEADER_GAP * SUB_CHAR * base; /* mm above */
    char esc[VERDICT_MAX * 2];
    plcol0(SB_COL_FG);
    for (int i = h->nlines - 1; i >= 0; i--) {
        sb_fig_char(SUB_CHAR);
        sb_plot_escape(esc, sizeof esc, h->lines[i]);
        plmtex("t", y / (base * SUB_CHAR), 0.5, 0.5, esc);
        y += base * SUB_CHAR * LINE_STEP;
    }
    y += 0.3 * base;
    for (int i = h->ntitle - 1; i >= 0; i--) {
        sb_fig_char(TITLE_CHAR);
        sb_plot_escape(esc, sizeof esc, h->title[i]);
        plmtex("t", y / (base * TITLE_CHAR), 0.5, 0.5, esc);
        y += base * TITLE_CHAR * LINE_STEP;
    }
    sb_fig_char(1.0);
    snprintf(f->title, sizeof f->title, "%s", h->full_title);
    for (int k = 0; k < 3; k++)
        sb_fig_note(f, h->said[k]);
    plvpor(vx0, vx1, vy0, vy1);
}

#define NUMBERS_TEXT "point numbers of pareto.csv"
#define NUMBERS_CROWDED_TEXT "point numbers of pareto.csv (some hidden)"

/* The legend: the front, knee, baselines, cloud and reference point, and a line on the point
 * numbers (its index returned, -1 without one) that says afterwards whether some were left
 * out: the legend's layout does not depend on it. */
static int make_legend(const front_fig *p, sb_legend *lg)
{
    sb_legend_init(lg);
    char text[SB_LEGEND_TEXT];
    size_t n = p->front.n;
    if (p->tradeoff == 0 && n == 1)
        snprintf(text, sizeof text, "design minimising %s (point %d)",
                 p->nm == 2 ? "both" : "all three", p->front.point[0]);
    else if (p->tradeoff == 0)
        snprintf(text, sizeof text, "designs minimising %s (%zu)",
                 p->nm == 2 ? "both" : "all three", n);
    else
        snprintf(text, sizeof text, "Pareto front (%zu design%s)", n, n == 1 ? "" : "s");
    if (p->nm == 2 && n > 1)
        sb_legend_line_symbol(lg, text, sb_run_colour(0), 1, CURVE_WIDTH, "●", 0.8);
    else
        sb_legend_symbol(lg, text, sb_run_colour(0), "●", 0.8);
    if (p->knee >= 0) {
        snprintf(text, sizeof text, "knee (point %d)", p->knee_point);
        sb_legend_symbol(lg, text, sb_run_colour(2), "○", 1.3);
    } else if (p->knee_point) {
        snprintf(text, sizeof text, "knee (point %d) not shown: not reached", p->knee_point);
        sb_legend_text(lg, text);
    }
    if (p->base.n) sb_legend_symbol(lg, "baseline design", sb_run_colour(1), "■", 1.0);
    if (p->cloud.n) {
        snprintf(text, sizeof text, "dominated / other evaluations (%zu)", p->cloud.n);
        sb_legend_symbol(lg, text, COL_CLOUD, "●", 0.5);
    }
    if (p->cloud_beyond) {
        snprintf(text, sizeof text, "%zu other evaluation%s beyond the axes", p->cloud_beyond,
                 p->cloud_beyond == 1 ? "" : "s");
        sb_legend_text(lg, text);
    }
    if (p->ref_shown) sb_legend_symbol(lg, "reference point", SB_COL_GREY, "+", 1.2);
    if (n < 2) return -1;
    sb_legend_text(lg, NUMBERS_TEXT);
    return lg->n - 1;
}

static void numbers_said(const front_fig *p, sb_legend *lg, int at)
{
    if (at >= 0 && p->labels_skipped)
        snprintf(lg->text[at], sizeof lg->text[at], "%s", NUMBERS_CROWDED_TEXT);
}

/* ---- labels that do not overlap: each placed beside its point (right, left, above, below,
 * the first place that is free of the labels and markers already placed and inside the
 * axes), or left out when none is. Positions in mm from the viewport's lower left corner. */

typedef struct box {
    double x0, x1, y0, y1;
} box;

typedef struct placer {
    box *b;
    size_t n, cap;
    double w, h;              /* viewport, mm */
    PLFLT xlo, xhi, ylo, yhi; /* window */
    size_t skipped;
} placer;

#define MARKER_MM 1.3    /* half the size of a point's marker */
#define BASE_MM 1.8      /* half the size of a baseline's square */
#define KNEE_MM 4.0      /* the radius of the knee's ring */
#define EDGE_MM 3.0      /* a baseline beyond the axes: its square this far inside the edge */
#define LABEL_GAP_MM 0.6 /* between a marker and its label */

static int placer_init(placer *pl, const front_fig *p, int i, int j, size_t cap)
{
    PLFLT vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    memset(pl, 0, sizeof *pl);
    pl->w = (vx1 - vx0) * (sx1 - sx0);
    pl->h = (vy1 - vy0) * (sy1 - sy0);
    pl->xlo = p->lo[i], pl->xhi = p->hi[i], pl->ylo = p->lo[j], pl->yhi = p->hi[j];
    pl->cap = cap;
    pl->b = malloc(cap * sizeof *pl->b);
    return pl->b != NULL;
}

static void to_mm(const placer *pl, PLFLT x, PLFLT y, double *mx, double *my)
{
    *mx = (x - pl->xlo) / (pl->xhi - pl->xlo) * pl->w;
    *my = (y - pl->ylo) / (pl->yhi - pl->ylo) * pl->h;
}

static int overlaps(const box *a, const box *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

static int box_free(const placer *pl, const box *c)
{
    if (c->x0 < 0.0 || c->x1 > pl->w || c->y0 < 0.0 || c->y1 > pl->h) return 0;
    for (size_t k = 0; k < pl->n; k++)
        if (overlaps(c, &pl->b[k])) return 0;
    return 1;
}

static void add_box(placer *pl, box b)
{
    if (pl->n < pl->cap) pl->b[pl->n++] = b;
}

/* The marker of (x, y), r mm across its middle, as an obstacle. */
static void add_marker(placer *pl, PLFLT x, PLFLT y, double r)
{
    double mx, my;
    to_mm(pl, x, y, &mx, &my);
    add_box(pl, (box){mx - r, mx + r, my - r, my + r});
}

/* A label's look: its colour, height (of the default) and whether it is drawn on white (over
 * the grey cloud). */
typedef struct label_style {
    int colour;
    double rel;
    int backed;
} label_style;

#define BACK_MM 0.5 /* the white round a backed label */

/* The window coordinates of mm (mx, my) of the viewport. */
static void from_mm(const placer *pl, double mx, double my, PLFLT *x, PLFLT *y)
{
    *x = pl->xlo + mx / pl->w * (pl->xhi - pl->xlo);
    *y = pl->ylo + my / pl->h * (pl->yhi - pl->ylo);
}

static void back_box(const placer *pl, const box *b)
{
    PLFLT x[4], y[4];
    from_mm(pl, b->x0 - BACK_MM, b->y0 - BACK_MM, &x[0], &y[0]);
    from_mm(pl, b->x1 + BACK_MM, b->y1 + BACK_MM, &x[2], &y[2]);
    x[1] = x[2], y[1] = y[0], x[3] = x[0], y[3] = y[2];
    plcol0(SB_COL_BG);
    plfill(4, x, y);
}

/* Text (plain) beside (x, y), clear of its marker (r mm across its middle), where it is free
 * (1); left out (counted) otherwise (0). */
static int place_label(placer *pl, PLFLT x, PLFLT y, double r, const char *text, label_style ls)
{
    double rel = ls.rel;
    PLFLT def, ht;
    sb_fig_char(rel);
    plgchr(&def, &ht);
    size_t cps = 0;
    for (const unsigned char *c = (const unsigned char *)text; *c; c++)
        cps += (*c & 0xC0) != 0x80;
    double w = GLYPH_W * ht * (double)cps, h = ht, d = r + LABEL_GAP_MM, mx, my;
    to_mm(pl, x, y, &mx, &my);
    const box cand[4] = {
        {mx + d, mx + d + w, my - h / 2, my + h / 2}, /* right */
        {mx - d - w, mx - d, my - h / 2, my + h / 2}, /* left */
        {mx - w / 2, mx + w / 2, my + d, my + d + h}, /* above */
        {mx - w / 2, mx + w / 2, my - d - h, my - d}, /* below */
    };
    for (int k = 0; k < 4; k++) {
        if (!box_free(pl, &cand[k])) continue;
        add_box(pl, cand[k]);
        if (ls.backed) back_box(pl, &cand[k]);
        char esc[2 * SB_NAME_MAX + 128];
        sb_plot_escape(esc, sizeof esc, text);
        PLFLT tx, ty;
        from_mm(pl, 0.5 * (cand[k].x0 + cand[k].x1), 0.5 * (cand[k].y0 + cand[k].y1), &tx, &ty);
        plcol0(ls.colour);
        plptex(tx, ty, 1.0, 0.0, 0.5, esc);
        sb_fig_char(1.0);
        return 1;
    }
    pl->skipped++;
    sb_fig_char(1.0);
    return 0;
}

/* The window's units per mm of the current viewport across (ux) and up (uy); 0 when the
 * viewport has no size. */
static int units_per_mm(const front_fig *p, int i, int j, double *ux, double *uy)
{
    PLFLT vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    double w = (vx1 - vx0) * (sx1 - sx0), h = (vy1 - vy0) * (sy1 - sy0);
    if (!(w > 0.0) || !(h > 0.0)) return 0;
    *ux = (p->hi[i] - p->lo[i]) / w;
    *uy = (p->hi[j] - p->lo[j]) / h;
    return 1;
}

/* Where a baseline is drawn in a panel: at its place, or EDGE_MM inside the edge of the axes
 * it lies beyond; sx, sy: the side it lies beyond across and up (-1, 0 inside, +1). */
typedef struct spot {
    PLFLT x, y;
    int sx, sy;
} spot;

static void clamp_to(PLFLT *v, int *side, double lo, double hi, double inset)
{
    *side = *v < lo ? -1 : *v > hi ? 1 : 0;
    if (*side) *v = *side < 0 ? lo + inset : hi - inset;
}

static spot baseline_spot(const front_fig *p, int i, int j, size_t k)
{
    spot s = {p->base.v[i][k], p->base.v[j][k], 0, 0};
    double ux, uy;
    if (!units_per_mm(p, i, j, &ux, &uy)) return s;
    clamp_to(&s.x, &s.sx, p->lo[i], p->hi[i], EDGE_MM * ux);
    clamp_to(&s.y, &s.sy, p->lo[j], p->hi[j], EDGE_MM * uy);
    return s;
}

/* The label of baseline k at spot s: its name, or beyond the axes "NAME: x UNIT, y UNIT" and an
 * arrow towards where it lies. */
static void baseline_text(const front_fig *p, int i, int j, size_t k, spot s, char *buf, size_t n)
{
    if (!s.sx && !s.sy) {
        snprintf(buf, n, "%s", p->base.name[k]);
        return;
    }
    static const char *const arrow[3][3] = {
        {"↙", "↓", "↘"}, /* below */
        {"←", "", "→"},
        {"↖", "↑", "↗"}, /* above */
    };
    char a[32], b[32];
    number_text(a, sizeof a, p->base.v[i][k]);
    number_text(b, sizeof b, p->base.v[j][k]);
    snprintf(buf, n, "%s: %s%s%s, %s%s%s %s", p->base.name[k], a, p->q[i].unit[0] ? " " : "",
             p->q[i].unit, b, p->q[j].unit[0] ? " " : "", p->q[j].unit, arrow[s.sy + 1][s.sx + 1]);
}

/* The labels of a panel: the knee's number first, the baselines' names, the ends' numbers,
 * then the other points' in order, each where it does not overlap the ones before. */
static void label_points(sb_fig *f, front_fig *p, int i, int j)
{
    const table *fr = &p->front, *b = &p->base;
    placer pl;
    if (!placer_init(&pl, p, i, j, 2 * (fr->n + b->n) + 2)) return;
    if (p->ref_shown) add_marker(&pl, p->ref[i], p->ref[j], MARKER_MM);
    for (size_t k = 0; k < fr->n; k++)
        add_marker(&pl, fr->v[i][k], fr->v[j][k], (int)k == p->knee ? KNEE_MM : MARKER_MM);
    for (size_t k = 0; k < b->n; k++) {
        spot s = baseline_spot(p, i, j, k);
        add_marker(&pl, s.x, s.y, BASE_MM);
    }
    char num[16];
    const label_style number = {sb_run_colour(0), 0.75, 0};
    if (p->knee >= 0) {
        snprintf(num, sizeof num, "%d", fr->point[p->knee]);
        place_label(&pl, fr->v[i][p->knee], fr->v[j][p->knee], KNEE_MM, num, number);
    }
    for (size_t k = 0; k < b->n; k++) {
        spot s = baseline_spot(p, i, j, k);
        char text[SB_NAME_MAX + 96];
        baseline_text(p, i, j, k, s, text, sizeof text);
        const label_style name = {SB_COL_FG, 0.9, s.sx || s.sy};
        if (place_label(&pl, s.x, s.y, BASE_MM, text, name) && name.backed) sb_fig_note(f, text);
        if (i == 0 && j == 1) sb_fig_note(f, b->name[k]);
    }
    for (size_t r = 0; r < fr->n; r++) {
        size_t k = r == 0 ? 0 : r == 1 ? fr->n - 1 : r - 1; /* the ends first */
        if ((int)k == p->knee || (r >= 2 && k == fr->n - 1)) continue;
        snprintf(num, sizeof num, "%d", fr->point[k]);
        place_label(&pl, fr->v[i][k], fr->v[j][k], MARKER_MM, num, number);
    }
    p->labels_skipped += pl.skipped;
    free(pl.b);
}

/* The knee's ring: a circle KNEE_MM in radius round (x, y), whatever the axes' scales. */
static void ring(const front_fig *p, int i, int j, PLFLT x, PLFLT y)
{
    double ux, uy;
    if (!units_per_mm(p, i, j, &ux, &uy)) return;
    plcol0(sb_run_colour(2));
    plwidth(2.0);
    plarc(x, y, KNEE_MM * ux, KNEE_MM * uy, 0.0, 360.0, 0.0, 0);
    plwidth(1.0);
}

/* One panel: metric i across, metric j up, in the current viewport. */
static void draw_panel(sb_fig *f, front_fig *p, int i, int j)
{
    plwind(p->lo[i], p->hi[i], p->lo[j], p->hi[j]);
    plsxax(AXIS_DIGITS, 0); /* 0.025 rather than 2.5 and a separate (x10^-2) */
    plsyax(AXIS_DIGITS, 0);
    sb_fig_axes(f);
    /* grey first: everything else is drawn over it */
    plcol0(COL_CLOUD);
    sb_fig_char(0.45);
    if (p->cloud.n) plstring((PLINT)p->cloud.n, p->cloud.v[i], p->cloud.v[j], "●");
    sb_fig_char(1.0);
    if (p->ref_shown) {
        plcol0(SB_COL_GREY);
        sb_fig_char(1.2);
        plstring(1, &p->ref[i], &p->ref[j], "+");
        sb_fig_char(1.0);
    }
    const table *fr = &p->front;
    if (p->nm == 2 && fr->n > 1) { /* the front of two metrics, joined in the order of M1 */
        plcol0(sb_run_colour(0));
        plwidth(CURVE_WIDTH);
        plline((PLINT)fr->n, fr->v[i], fr->v[j]);
        plwidth(1.0);
    }
    plcol0(sb_run_colour(0));
    sb_fig_char(0.8);
    plstring((PLINT)fr->n, fr->v[i], fr->v[j], "●");
    sb_fig_char(1.0);
    if (p->knee >= 0) ring(p, i, j, fr->v[i][p->knee], fr->v[j][p->knee]);
    label_points(f, p, i, j);
    for (size_t k = 0; k < p->base.n; k++) { /* over the labels' white; beyond the axes: at
                                                their edge */
        spot s = baseline_spot(p, i, j, k);
        plcol0(sb_run_colour(1));
        plstring(1, &s.x, &s.y, "■");
    }
    char xl[sizeof p->q[0].label + 32], yl[sizeof p->q[0].label + 32];
    sb_plot_quantity_axis(&p->q[i], xl, sizeof xl);
    sb_plot_quantity_axis(&p->q[j], yl, sizeof yl);
    sb_fig_label(f, xl, yl, "");
}

/* The axes' ranges in the SVG's <desc> (its tick labels are glyph outlines): "separation
 * distance axis from 0.92 to 1.48 m". */
static void axes_said(sb_fig *f, const front_fig *p)
{
    for (int k = 0; k < p->nm; k++) {
        char a[32], b[32], text[sizeof p->q[0].label + sizeof p->q[0].unit + 2 * sizeof a + 16];
        snprintf(a, sizeof a, "%.4g", p->lo[k]);
        snprintf(b, sizeof b, "%.4g", p->hi[k]);
        snprintf(text, sizeof text, "%s axis from %s to %s%s%s", p->q[k].label, a, b,
                 p->q[k].unit[0] ? " " : "", p->q[k].unit);
        sb_fig_note(f, text);
    }
}

static void draw_front2(sb_fig *f, void *vctx)
{
    front_fig *p = vctx;
    plscol0(COL_CLOUD, 185, 185, 185);
    p->labels_skipped = 0;
    sb_legend lg;
    int numbers = make_legend(p, &lg);
    header h;
    make_header(p, &h);
    double top = 1.0 - header_frac(&h);
    plvpor(LEFT, RIGHT, BOTTOM + sb_legend_height_frac(&lg, LEGEND_COLUMNS) + XLABEL_SPACE, top);
    draw_panel(f, p, 0, 1);
    axes_said(f, p);
    draw_header(f, &h, top);
    numbers_said(p, &lg, numbers);
    sb_legend_draw_below(f, &lg, LEGEND_COLUMNS);
}

/* Three metrics: panels M1-M2 (top left), M1-M3 (top right), M2-M3 (bottom left), the
 * legend in the fourth place. */
static void draw_front3(sb_fig *f, void *vctx)
{
    front_fig *p = vctx;
    plscol0(COL_CLOUD, 185, 185, 185);
    p->labels_skipped = 0;
    /* PLplot's default character height follows the page's size: this page's text is set to
     * the size of the two-metric figure's */
    PLFLT def, ht;
    plgchr(&def, &ht);
    plschr(def * (FIG_W + FIG_H) / (FIG3_W + FIG3_H), ht / def);
    sb_legend lg;
    int numbers = make_legend(p, &lg);
    header h;
    make_header(p, &h);
    const double left = 0.08, right = 0.98, gap_x = 0.09, bottom = 0.07, gap_y = 0.1;
    double top = 1.0 - header_frac(&h);
    double w = (right - left - gap_x) / 2.0, hgt = (top - bottom - gap_y) / 2.0;
    static const int pair[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 3; k++) {
        int c = k % 2, r = k / 2;
        double x0 = left + c * (w + gap_x), y1 = top - r * (hgt + gap_y);
        plvpor(x0, x0 + w, y1 - hgt, y1);
        draw_panel(f, p, pair[k][0], pair[k][1]);
    }
    axes_said(f, p);
    draw_header(f, &h, top);
    plvpor(left + w + gap_x, right, bottom, bottom + hgt);
    numbers_said(p, &lg, numbers);
    sb_legend_draw_at(f, &lg, PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.02, 0.02,
                      1);
}

static int plot_pareto_in_c(const char *dir, const char *out_dir, int formats, int view, char *err,
                            size_t errlen)
{
    if (view != SB_PLOT_VIEW_FRONT && view != SB_PLOT_VIEW_ALL)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "view %d unknown (allowed: SB_PLOT_VIEW_FRONT, SB_PLOT_VIEW_ALL)", view);
    if (!sb_path_exists(dir)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such folder", dir);
    char path[SB_PATH_MAX + 32], bpath[SB_PATH_MAX + 32], hpath[SB_PATH_MAX + 32];
    sb_path_join(path, sizeof path, dir, "pareto.csv");
    sb_path_join(bpath, sizeof bpath, dir, "baselines.csv");
    sb_path_join(hpath, sizeof hpath, dir, "history.csv");
    if (!sb_path_exists(path)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", path);
    front_fig *p = calloc(1, sizeof *p);
    if (!p) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    p->view = view;
    int st = read_summary(dir, p, err, errlen);
    if (st == SB_OK) st = read_table(p, path, T_POINT | T_NONEMPTY, &p->front, err, errlen);
    if (st == SB_OK && sb_path_exists(bpath))
        st = read_table(p, bpath, T_NAME, &p->base, err, errlen);
    if (st == SB_OK && sb_path_exists(hpath))
        st = read_table(p, hpath, T_STATUS, &p->cloud, err, errlen);
    if (st == SB_OK && p->knee_point && !p->front.knee_seen) {
        char spath[SB_PATH_MAX + 32];
        sb_path_join(spath, sizeof spath, dir, "summary.json");
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: pareto.knee: %d is not a point of %s", spath,
                     p->knee_point, path);
    }
    if (st == SB_OK) st = sort_front(p, err, errlen);
    if (st == SB_OK) {
        ranges(p);
        st = sb_mkdir_p(out_dir, err, errlen);
    }
    if (st == SB_OK) {
        sb_figset fs;
        sb_figset_init(&fs, out_dir, formats);
        st = p->nm == 2
                 ? sb_figset_render(&fs, "pareto", FIG_W, FIG_H, draw_front2, p, err, errlen)
                 : sb_figset_render(&fs, "pareto", FIG3_W, FIG3_H, draw_front3, p, err, errlen);
        if (st == SB_OK) st = sb_figset_commit(&fs, err, errlen);
        if (st != SB_OK) sb_figset_abort(&fs);
    }
    table_free(&p->front);
    table_free(&p->base);
    table_free(&p->cloud);
    free(p);
    return st;
}

int sb_plot_pareto_view(const char *dir, const char *out_dir, int formats, int view, char *err,
                        size_t errlen)
{
    SBI_IN_C_NUMBERS(int, plot_pareto_in_c(dir, out_dir, formats, view, err, errlen));
}

int sb_plot_pareto(const char *dir, const char *out_dir, int formats, char *err, size_t errlen)
{
    return sb_plot_pareto_view(dir, out_dir, formats, SB_PLOT_VIEW_FRONT, err, errlen);
}

int sb_plot_pareto_view_parse(const char *s)
{
    return !strcmp(s, "front") ? SB_PLOT_VIEW_FRONT : !strcmp(s, "all") ? SB_PLOT_VIEW_ALL : -1;
}
