/* plot_traj.c: trajectory figures of one or more runs (plot.h sb_plot_trajectory): CG radial
 * displacement and pitch against downrange (paper Fig. 16; Fig. 19 for rotation about the
 * heel), heel clearance with the contact intervals shaded (Fig. 18a), axial velocity relative
 * to the projectile (Fig. 18b) and the flow regime in the gap along the run. Each run's
 * separation point (summary.json separation_distance_m; null: not reached) is marked on the
 * pitch, CG displacement and heel clearance figures.
 * Depends on csvread.h (trajectory.csv), jansson (summary.json), aero.h (regime names). */
#include "sabot/plot.h"

#include <jansson.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/aero.h"
#include "plot/csvread.h"
#include "core/fsutil.h"
#include "core/numloc.h"

#define M_TO_MM 1e3
#define FIG_W 1100
#define FIG_H 620
#define REGIME_FIG_H 660
#define HEEL_FIG_H 900 /* the whole run above, the close-up up to separation below */
#define CURVE_WIDTH 2.0
#define REGIME_OFFSET_STEP 0.1 /* vertical offset between runs on the regime figure */

typedef struct traj_run {
    char dir[SB_PATH_MAX];
    char design[SB_NAME_MAX];
    char mode[16];
    char label[SB_LEGEND_TEXT];
    size_t n;
    double *s;             /* downrange, m */
    double *dz;            /* z - z0, mm */
    double *theta;         /* deg */
    double *heel;          /* heel clearance, mm */
    double *vx;            /* m/s */
    double *reg;           /* regime index */
    double *force;         /* contact force (N; 0 without the column: mode cg) */
    unsigned char *beyond; /* per sample: VALID_*, outside the model's validity (0: within) */
    double sep_s;      /* separation distance, m; NAN: not reached, or not given in summary.json */
    double sep_clr_mm; /* clearance that counts as separated, mm; NAN: not given */
} traj_run;

/* Why a sample lies outside the model's validity (docs/model.md s13): the heel inside the
 * dart in mode cg, which does not enforce contact (item 7), or a tumbling petal, pitched past
 * TUMBLE_DEG, whose quasi-steady loads are the model's least credible (item 3; the gap model
 * is off beyond 85 deg, regime far-field). */
enum { VALID_INTERFERENCE = 1, VALID_TUMBLING = 2 };
#define TUMBLE_DEG 90.0

typedef struct traj_set {
    traj_run *runs;
    size_t nruns;
    char mode_title[96]; /* "rotation about the CG", ... */
    const sb_plot_traj_opts *opts;
    int beyond; /* VALID_* of any sample of any run */
} traj_set;

static const char *mode_phrase(const char *mode)
{
    if (!strcmp(mode, "cg")) return "about CG";
    if (!strcmp(mode, "heel")) return "about heel";
    return "contact";
}

static void run_free(traj_run *r)
{
    free(r->beyond);
    free(r->s); /* one block holds every column */
    memset(r, 0, sizeof *r);
}

/* A finite, non-negative number from key of obj, else NAN (key missing, null or malformed). */
static double optional_length(const json_t *obj, const char *key)
{
    const json_t *v = json_object_get(obj, key);
    if (!json_is_number(v)) return NAN;
    double x = json_number_value(v);
    return isfinite(x) && x >= 0.0 ? x : NAN;
}

static int read_summary(traj_run *r, char *err, size_t errlen)
{
    r->sep_s = NAN;
    r->sep_clr_mm = NAN;
    char path[SB_PATH_MAX + 32];
    sb_path_join(path, sizeof path, r->dir, "summary.json");
    if (!sb_path_exists(path)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", path);
    json_t *root = sbi_load_json_file(path, err, errlen);
    if (!root) return SB_ERR_INPUT;
    int st = SB_OK;
    json_t *design = json_object_get(root, "design");
    json_t *mode = json_object_get(root, "mode");
    if (!json_is_object(root)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a JSON object", path);
    } else if (!json_is_string(design)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: missing string 'design' (the design name)",
                     path);
    } else if (!json_is_string(mode)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: missing string 'mode' (cg, heel, contact)",
                     path);
    } else {
        const char *m = json_string_value(mode);
        if (strcmp(m, "cg") && strcmp(m, "heel") && strcmp(m, "contact"))
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s: mode '%s' unknown (allowed: cg, heel, contact)", path, m);
        else {
            snprintf(r->design, sizeof r->design, "%s", json_string_value(design));
            snprintf(r->mode, sizeof r->mode, "%s", m);
            /* Optional keys of the separation marker: a missing, null or malformed value (or
             * separation_reached: false) leaves the run unmarked, it is not an error. */
            if (!json_is_false(json_object_get(root, "separation_reached")))
                r->sep_s = optional_length(root, "separation_distance_m");
            r->sep_clr_mm = optional_length(root, "separation_clearance_m") * M_TO_MM;
        }
    }
    json_decref(root);
    return st;
}

static int regime_index(const char *word)
{
    for (int i = 0; i < SB_REGIME_COUNT; i++)
        if (!strcmp(word, sb_regime_name((sb_regime)i))) return i;
    return -1;
}

static int read_trajectory(traj_run *r, char *err, size_t errlen)
{
    char path[SB_PATH_MAX + 32];
    sb_path_join(path, sizeof path, r->dir, "trajectory.csv");
    if (!sb_path_exists(path)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", path);
    sb_csv *c = NULL;
    int st = sb_csv_read(path, &c, err, errlen);
    if (st != SB_OK) return st == SB_ERR_IO ? SB_ERR_INPUT : st;
    enum { C_S, C_Z, C_TH, C_HEEL, C_VX, C_REG, NC };
    static const char *const names[NC] = {"downrange_m",      "z_m",    "theta_deg",
                                          "heel_clearance_m", "vx_mps", "regime"};
    int col[NC];
    for (int k = 0; k < NC && st == SB_OK; k++)
        st = sb_csv_require(c, names[k], &col[k], err, errlen);
    size_t n = sb_csv_nrows(c);
    if (st == SB_OK && n == 0) st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: no data rows", path);
    if (st == SB_OK) {
        double *block = calloc(7 * n, sizeof *block);
        r->beyond = calloc(n, 1);
        if (!block || !r->beyond) {
            free(block); /* r->beyond is freed with the run */
            st = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
        } else {
            r->n = n;
            r->s = block;
            r->dz = block + n;
            r->theta = block + 2 * n;
            r->heel = block + 3 * n;
            r->vx = block + 4 * n;
            r->reg = block + 5 * n;
            r->force = block + 6 * n;
        }
    }
    /* the contact force, where the run has it (modes heel and contact): a pinned heel touches
     * the dart with its clearance 0, and counts as contact */
    int c_force = st == SB_OK ? sb_csv_find(c, "contact_force_N") : -1;
    double z0 = 0.0;
    for (size_t i = 0; i < n && st == SB_OK; i++) {
        double z;
        if ((st = sb_csv_number_req(c, i, col[C_S], &r->s[i], err, errlen)) ||
            (st = sb_csv_number_req(c, i, col[C_Z], &z, err, errlen)) ||
            (st = sb_csv_number_req(c, i, col[C_TH], &r->theta[i], err, errlen)) ||
            (st = sb_csv_number_req(c, i, col[C_HEEL], &r->heel[i], err, errlen)) ||
            (st = sb_csv_number_req(c, i, col[C_VX], &r->vx[i], err, errlen)))
            break;
        if (i == 0) z0 = z;
        if (c_force >= 0 && sb_csv_number(c, i, c_force, &r->force[i]) != SB_OK) r->force[i] = 0.0;
        r->dz[i] = (z - z0) * M_TO_MM;
        r->heel[i] *= M_TO_MM;
        r->beyond[i] =
            (unsigned char)((!strcmp(r->mode, "cg") && r->heel[i] < 0.0 ? VALID_INTERFERENCE : 0) |
                            (fabs(r->theta[i]) > TUMBLE_DEG ? VALID_TUMBLING : 0));
        const char *w = sb_csv_text(c, i, col[C_REG]);
        int ri = regime_index(w);
        if (ri < 0) {
            char allowed[256] = "";
            for (int k = 0; k < SB_REGIME_COUNT; k++) {
                size_t l = strlen(allowed);
                snprintf(allowed + l, sizeof allowed - l, "%s%s", k ? ", " : "",
                         sb_regime_name((sb_regime)k));
            }
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d: column 'regime': '%s' is not a regime (allowed: %s)", path,
                         sb_csv_line(c, i), w, allowed);
            break;
        }
        r->reg[i] = ri;
    }
    sb_csv_free(c);
    return st;
}

/* The x range over every run (or the --xlim window), and the y range of one column (selected
 * by offset into the block) over the samples inside that x range. */
static void ranges(const traj_set *t, int which, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = INFINITY;
    *x1 = -INFINITY;
    *y0 = INFINITY;
    *y1 = -INFINITY;
    const sb_plot_traj_opts *o = t->opts;
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        const double *y = r->s + (size_t)which * r->n;
        for (size_t i = 0; i < r->n; i++) {
            if (r->s[i] < *x0) *x0 = r->s[i];
            if (r->s[i] > *x1) *x1 = r->s[i];
            if (o->has_xlim && (r->s[i] < o->xlim[0] || r->s[i] > o->xlim[1])) continue;
            if (y[i] < *y0) *y0 = y[i];
            if (y[i] > *y1) *y1 = y[i];
        }
    }
    if (o->has_xlim) {
        *x0 = o->xlim[0];
        *x1 = o->xlim[1];
    }
    if (!(*x1 > *x0)) sb_plot_pad(x0, x1, 0.0);
}

/* The y window of a figure: the data's, padded, or the --ylim window. */
static void y_window(const traj_set *t, double *y0, double *y1, double frac)
{
    if (t->opts->has_ylim) {
        *y0 = t->opts->ylim[0];
        *y1 = t->opts->ylim[1];
    } else {
        sb_plot_pad(y0, y1, frac);
    }
}

static void run_legend(const traj_set *t, sb_legend *lg)
{
    for (size_t k = 0; k < t->nruns; k++)
        sb_legend_line(lg, t->runs[k].label, sb_run_colour(k), sb_run_style(k), CURVE_WIDTH);
}

#define BEYOND_STYLE 2 /* dashed: outside the model's validity */

/* The legend entries of the dashed parts: one per reason a sample of a run has. */
static void validity_legend(const traj_set *t, sb_legend *lg)
{
    if (t->beyond & VALID_INTERFERENCE)
        sb_legend_line(lg, "beyond validity: heel in the dart", SB_COL_GREY, BEYOND_STYLE,
                       CURVE_WIDTH);
    if (t->beyond & VALID_TUMBLING)
        sb_legend_line(lg, "beyond validity: tumbling, |θ| > 90°", SB_COL_GREY, BEYOND_STYLE,
                       CURVE_WIDTH);
}

/* Each run's curve of column which, in its style where the samples are within the model's
 * validity and dashed where a segment's end is not. */
static void draw_curves(const traj_set *t, int which)
{
    plwidth(CURVE_WIDTH);
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        const double *y = r->s + (size_t)which * r->n;
        plcol0(sb_run_colour(k));
        size_t i = 0;
        while (i + 1 < r->n) { /* pieces of segments [j, j + 1] of one kind */
            int bad = r->beyond[i] || r->beyond[i + 1];
            size_t j = i + 1;
            while (j + 1 < r->n && (r->beyond[j] || r->beyond[j + 1]) == bad)
                j++;
            pllsty(bad ? BEYOND_STYLE : sb_run_style(k));
            plline((PLINT)(j - i + 1), r->s + i, y + i);
            i = j;
        }
        if (r->n == 1) plline(1, r->s, y);
    }
    pllsty(1);
    plwidth(1.0);
}

/* Column offsets into a run's block. */
enum { W_S = 0, W_DZ = 1, W_THETA = 2, W_HEEL = 3, W_VX = 4, W_REG = 5 };

#define SEP_SYMBOL "●"
#define SEP_SYMBOL_SCALE 1.1

/* The separation point of run r on column which: (separation distance, the column's value
 * there, linearly interpolated between samples). 0 when the run is unmarked or the distance
 * lies outside its samples. */
static int separation_point(const traj_run *r, int which, PLFLT *x, PLFLT *y)
{
    const double *v = r->s + (size_t)which * r->n;
    double s = r->sep_s;
    if (!isfinite(s) || r->n == 0 || s < r->s[0] || s > r->s[r->n - 1]) return 0;
    *x = s;
    if (s == r->s[0]) {
        *y = v[0];
        return 1;
    }
    size_t i = 1; /* first sample at or beyond s: s[i - 1] < s <= s[i] */
    while (r->s[i] < s)
        i++;
    *y = v[i - 1] + (s - r->s[i - 1]) / (r->s[i] - r->s[i - 1]) * (v[i] - v[i - 1]);
    return isfinite(*y);
}

/* Legend of the separation markers on column which: one entry when every marked run counts
 * separation at the same clearance (the symbol in the run's colour when only one run is
 * marked), else one entry per marked run in its colour. */
static void separation_legend(const traj_set *t, int which, sb_legend *lg)
{
    size_t nmarked = 0, first = 0;
    int same = 1;
    PLFLT x, y;
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        if (!separation_point(r, which, &x, &y)) continue;
        if (nmarked == 0)
            first = k;
        else if (!(r->sep_clr_mm == t->runs[first].sep_clr_mm) &&
                 !(isnan(r->sep_clr_mm) && isnan(t->runs[first].sep_clr_mm)))
            same = 0;
        nmarked++;
    }
    if (nmarked == 0) return;
    char text[SB_LEGEND_TEXT];
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        if (!separation_point(r, which, &x, &y) || (same && k != first)) continue;
        int n = same ? snprintf(text, sizeof text, "separation")
                     : snprintf(text, sizeof text, "separation, %s", r->label);
        if (n > 0 && (size_t)n < sizeof text && isfinite(r->sep_clr_mm))
            snprintf(text + n, sizeof text - (size_t)n, " (min clearance %g mm)", r->sep_clr_mm);
        int colour = same && nmarked > 1 ? SB_COL_FG : sb_run_colour(k);
        sb_legend_symbol(lg, text, colour, SEP_SYMBOL, SEP_SYMBOL_SCALE);
    }
}

/* Marks each run's separation point on column which, in the run's colour. */
static void draw_separation(const traj_set *t, int which)
{
    sb_fig_char(SEP_SYMBOL_SCALE);
    for (size_t k = 0; k < t->nruns; k++) {
        PLFLT x, y;
        if (!separation_point(&t->runs[k], which, &x, &y)) continue;
        plcol0(sb_run_colour(k));
        plstring(1, &x, &y, SEP_SYMBOL);
    }
    sb_fig_char(1.0);
}

typedef struct simple_fig {
    const traj_set *t;
    int which;
    const char *ylabel, *what;
    int mark_separation; /* mark each run's separation point */
} simple_fig;

static void draw_simple(sb_fig *f, void *vctx)
{
    const simple_fig *c = vctx;
    double x0, x1, y0, y1;
    ranges(c->t, c->which, &x0, &x1, &y0, &y1);
    y_window(c->t, &y0, &y1, 0.05);
    sb_legend lg;
    sb_legend_init(&lg);
    run_legend(c->t, &lg);
    if (c->mark_separation) separation_legend(c->t, c->which, &lg);
    validity_legend(c->t, &lg);
    sb_fig_viewport(&lg, 0.1, 0.11, 0.9);
    plwind(x0, x1, y0, y1);
    sb_fig_axes(f);
    draw_curves(c->t, c->which);
    if (c->mark_separation) draw_separation(c->t, c->which);
    char title[256];
    snprintf(title, sizeof title, "%s, %s", c->what, c->t->mode_title);
    sb_fig_label(f, "downrange distance (m)", c->ylabel, title);
    sb_legend_draw(f, &lg);
}

/* Whether sample k is in contact: the heel below the surface, or a contact force acting (a
 * pinned heel, a penalty contact). */
static int in_contact(const traj_run *r, size_t k)
{
    return r->heel[k] < 0.0 || r->force[k] > 0.0;
}

/* Where contact starts or ends between samples k-1 and k: the zero crossing of the clearance
 * by linear interpolation where it crosses, else the sample at k. */
static double contact_edge(const traj_run *r, size_t k)
{
    double h0 = r->heel[k - 1], h1 = r->heel[k];
    if ((h0 < 0.0) != (h1 < 0.0) && h0 != h1)
        return r->s[k - 1] + (r->s[k] - r->s[k - 1]) * h0 / (h0 - h1);
    return r->s[k];
}

/* Start and end of the next contact interval from index *i; 0 when there is none. */
static int next_contact(const traj_run *r, size_t *i, double *a, double *b)
{
    size_t k = *i;
    while (k < r->n && !in_contact(r, k))
        k++;
    if (k >= r->n) return 0;
    *a = k == 0 ? r->s[0] : contact_edge(r, k);
    while (k < r->n && in_contact(r, k))
        k++;
    *b = k >= r->n ? r->s[r->n - 1] : contact_edge(r, k);
    *i = k;
    return 1;
}

/* What a run's shaded intervals are: in mode cg the heel passes into the dart (nothing holds
 * it out: interference), in modes heel and contact a contact force acts. */
static const char *contact_phrase(const traj_run *r)
{
    if (!strcmp(r->mode, "cg")) return "interference";
    if (!strcmp(r->mode, "heel")) return "pinned or in contact";
    return "in contact";
}

/* One legend entry per run with shaded intervals, in the run's tint. */
static void contact_legend(const traj_set *t, sb_legend *lg)
{
    char text[2 * SB_LEGEND_TEXT]; /* cut to SB_LEGEND_TEXT by the legend */
    for (size_t k = 0; k < t->nruns; k++) {
        size_t i = 0;
        double a, b;
        if (!next_contact(&t->runs[k], &i, &a, &b)) continue;
        snprintf(text, sizeof text, "%s: %s", t->runs[k].label, contact_phrase(&t->runs[k]));
        sb_legend_box(lg, text, sb_run_tint(k));
    }
}

/* The heel clearance in the current viewport over window x0..x1, y0..y1: the shaded
 * intervals, axes, zero line, curves and separation markers. */
static void heel_panel(sb_fig *f, const traj_set *t, double x0, double x1, double y0, double y1)
{
    plwind(x0, x1, y0, y1);
    /* contact intervals first, so that curves and axes lie on top */
    for (size_t k = 0; k < t->nruns; k++) {
        size_t i = 0;
        double a, b;
        plcol0(sb_run_tint(k));
        while (next_contact(&t->runs[k], &i, &a, &b)) {
            a = fmax(a, x0);
            b = fmin(b, x1);
            if (!(b > a)) continue;
            PLFLT bx[4] = {a, b, b, a}, by[4] = {y0, y0, y1, y1};
            plfill(4, bx, by);
        }
    }
    sb_fig_axes(f);
    PLFLT zx[2] = {x0, x1}, zy[2] = {0.0, 0.0};
    plcol0(SB_COL_FG);
    pllsty(2);
    plwidth(1.0);
    plline(2, zx, zy);
    pllsty(1);
    draw_curves(t, W_HEEL);
    draw_separation(t, W_HEEL);
}

#define ZOOM_PAST_SEPARATION 1.25 /* the close-up runs this far past the last separation */
#define ZOOM_SEP_LEVELS 3.0       /* and up to this many separation clearances */
#define ZOOM_DEPTHS 1.5           /* or this many of the deepest penetration */
#define ZOOM_MIN_MM 0.5           /* at least this high, mm */

/* The close-up's window: from the start of the x window to past the last separation (or the
 * last contact's end), up to a few separation clearances and down to the deepest
 * penetration there. 0 when it would show nothing the main panel does not. */
static int zoom_window(const traj_set *t, double x0, double x1, double *zx1, double *zy0,
                       double *zy1)
{
    double end = -INFINITY, level = NAN, lo = 0.0;
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        if (isfinite(r->sep_s)) end = fmax(end, r->sep_s);
        size_t i = 0;
        double a, b;
        while (next_contact(r, &i, &a, &b))
            end = fmax(end, b);
        if (isfinite(r->sep_clr_mm))
            level = isfinite(level) ? fmax(level, r->sep_clr_mm) : r->sep_clr_mm;
    }
    if (!isfinite(end) || !(end > x0)) return 0;
    *zx1 = fmin(x1, x0 + ZOOM_PAST_SEPARATION * (end - x0));
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        for (size_t i = 0; i < r->n; i++)
            if (r->s[i] >= x0 && r->s[i] <= *zx1) lo = fmin(lo, r->heel[i]);
    }
    double hi = ZOOM_SEP_LEVELS * (isfinite(level) && level > 0.0 ? level : 1.0);
    hi = fmax(fmax(hi, ZOOM_DEPTHS * -lo), ZOOM_MIN_MM);
    *zy0 = lo - 0.08 * (hi - lo);
    *zy1 = hi;
    return 1;
}

#define HEEL_LEGEND_COLUMNS 2
#define XLABEL_SPACE 0.07 /* page fraction under an axis for its tick and axis labels */
#define PANEL_GAP 0.1     /* between the whole run and the close-up: labels and sub-title */

static void draw_heel(sb_fig *f, void *vctx)
{
    const traj_set *t = vctx;
    double x0, x1, y0, y1, zx1 = 0.0, zy0 = 0.0, zy1 = 0.0;
    ranges(t, W_HEEL, &x0, &x1, &y0, &y1);
    if (y0 > 0.0) y0 = 0.0;
    if (y1 < 0.0) y1 = 0.0;
    y_window(t, &y0, &y1, 0.05);
    int zoom = zoom_window(t, x0, x1, &zx1, &zy0, &zy1);
    sb_legend lg;
    sb_legend_init(&lg);
    run_legend(t, &lg);
    sb_legend_line(&lg, "projectile surface (clearance 0)", SB_COL_FG, 2, 1.0);
    contact_legend(t, &lg);
    separation_legend(t, W_HEEL, &lg);
    validity_legend(t, &lg);
    /* the panels over the page's width, the legend in two columns below them */
    double bottom = 0.03 + sb_legend_height_frac(&lg, HEEL_LEGEND_COLUMNS) + XLABEL_SPACE;
    double top = 0.93, h = zoom ? (top - bottom - PANEL_GAP) * 0.5 : top - bottom;
    plvpor(0.09, 0.97, top - h, top);
    heel_panel(f, t, x0, x1, y0, y1);
    char title[256];
    snprintf(title, sizeof title, "Heel clearance, %s", t->mode_title);
    sb_fig_label(f, "downrange distance (m)", "heel radial clearance (mm)", title);
    if (zoom) {
        plvpor(0.09, 0.97, bottom, bottom + h);
        heel_panel(f, t, x0, zx1, zy0, zy1);
        sb_fig_label(f, "downrange distance (m)", "heel radial clearance (mm)", "");
        const char *sub = "Close-up up to separation: the heel's penetration into the dart (mm)";
        plmtex("t", 1.0, 0.5, 0.5, sub);
        sb_fig_note(f, sub);
    }
    sb_legend_draw_below(f, &lg, HEEL_LEGEND_COLUMNS);
}

static void regime_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data)
{
    (void)data;
    long i = lround(value);
    if (axis == PL_Y_AXIS && fabs(value - (double)i) < 1e-6 && i >= 0 && i < SB_REGIME_COUNT)
        snprintf(label, (size_t)length, "%s", sb_regime_name((sb_regime)i));
    else if (axis == PL_Y_AXIS)
        snprintf(label, (size_t)length, " ");
    else
        snprintf(label, (size_t)length, "%g", value);
}

static void draw_regime(sb_fig *f, void *vctx)
{
    const traj_set *t = vctx;
    double x0, x1, y0, y1;
    ranges(t, W_REG, &x0, &x1, &y0, &y1);
    sb_legend lg;
    sb_legend_init(&lg);
    run_legend(t, &lg);
    sb_fig_viewport(&lg, 0.19, 0.11, 0.9);
    plwind(x0, x1, -0.5, SB_REGIME_COUNT - 0.5);
    plcol0(SB_COL_LIGHT);
    plwidth(0.5);
    plbox("", 0.0, 0, "g", 1.0, 0);
    sb_fig_box(f, "gbcnst", "");
    plbox("", 0.0, 0, "bc", 1.0, 0);
    plslabelfunc(regime_label, NULL);
    plbox("", 0.0, 0, "tnvo", 1.0, 0);
    plslabelfunc(NULL, NULL);
    for (int i = 0; i < SB_REGIME_COUNT; i++)
        sb_fig_note(f, sb_regime_name((sb_regime)i));
    /* step lines, each run offset slightly so that coincident regimes stay visible */
    plwidth(CURVE_WIDTH);
    for (size_t k = 0; k < t->nruns; k++) {
        const traj_run *r = &t->runs[k];
        double off = REGIME_OFFSET_STEP * ((double)k - 0.5 * (double)(t->nruns - 1));
        if (t->nruns > 4) off *= 4.0 / (double)t->nruns;
        PLFLT *xs = malloc(2 * r->n * sizeof *xs), *ys = malloc(2 * r->n * sizeof *ys);
        if (!xs || !ys) {
            free(xs);
            free(ys);
            continue;
        }
        size_t m = 0;
        for (size_t i = 0; i < r->n; i++) {
            if (i > 0) {
                xs[m] = r->s[i];
                ys[m++] = r->reg[i - 1] + off;
            }
            xs[m] = r->s[i];
            ys[m++] = r->reg[i] + off;
        }
        plcol0(sb_run_colour(k));
        pllsty(sb_run_style(k));
        plline((PLINT)m, xs, ys);
        free(xs);
        free(ys);
    }
    pllsty(1);
    plwidth(1.0);
    char title[256];
    snprintf(title, sizeof title, "Flow regime in the gap under the petal, %s", t->mode_title);
    sb_fig_label(f, "downrange distance (m)", "", title);
    plmtex("l", 12.0, 0.5, 0.5, "flow regime");
    sb_fig_note(f, "flow regime");
    sb_legend_draw(f, &lg);
}

static void set_titles(traj_set *t)
{
    int cg = 0, heel = 0, contact = 0;
    for (size_t k = 0; k < t->nruns; k++) {
        const char *m = t->runs[k].mode;
        cg += !strcmp(m, "cg");
        heel += !strcmp(m, "heel");
        contact += !strcmp(m, "contact");
    }
    size_t n = t->nruns;
    const char *s = "mixed rotation modes";
    if ((size_t)cg == n)
        s = "rotation about the CG";
    else if ((size_t)heel == n)
        s = "rotation about the heel (unilateral pivot)";
    else if ((size_t)contact == n)
        s = "free body with heel contact";
    snprintf(t->mode_title, sizeof t->mode_title, "%s", s);
    /* legend labels; the run folder is added where two runs would read the same */
    for (size_t k = 0; k < n; k++)
        snprintf(t->runs[k].label, sizeof t->runs[k].label, "%s, %s", t->runs[k].design,
                 mode_phrase(t->runs[k].mode));
    for (size_t k = 0; k < n; k++) {
        int dup = 0;
        for (size_t j = 0; j < n; j++)
            if (j != k && !strcmp(t->runs[j].design, t->runs[k].design) &&
                !strcmp(t->runs[j].mode, t->runs[k].mode))
                dup = 1;
        if (dup) {
            const char *base = strrchr(t->runs[k].dir, '/');
            base = base && base[1] ? base + 1 : t->runs[k].dir;
            size_t l = strlen(t->runs[k].label);
            snprintf(t->runs[k].label + l, sizeof t->runs[k].label - l, " [%s]", base);
        }
    }
}

/* A window of opts: finite bounds, the lower below the upper. */
static int check_limits(const char *what, const double lim[2], char *err, size_t errlen)
{
    if (!isfinite(lim[0]) || !isfinite(lim[1]) || !(lim[0] < lim[1]))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: %g to %g is not a window (allowed: finite numbers, the first below "
                       "the second)",
                       what, lim[0], lim[1]);
    return SB_OK;
}

static int plot_trajectory_in_c(const char *const *run_dirs, size_t nruns, const char *out_dir,
                                const sb_plot_traj_opts *opts, char *err, size_t errlen)
{
    if (nruns == 0) return sb_fail(err, errlen, SB_ERR_INPUT, "no run folder given");
    int st = SB_OK;
    if (opts->has_xlim) st = check_limits("xlim (downrange, m)", opts->xlim, err, errlen);
    if (st == SB_OK && opts->has_ylim) st = check_limits("ylim", opts->ylim, err, errlen);
    if (st != SB_OK) return st;
    traj_set t;
    memset(&t, 0, sizeof t);
    t.opts = opts;
    t.runs = calloc(nruns, sizeof *t.runs);
    if (!t.runs) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < nruns && st == SB_OK; k++) {
        traj_run *r = &t.runs[k];
        t.nruns = k + 1;
        snprintf(r->dir, sizeof r->dir, "%s", run_dirs[k]);
        size_t l = strlen(r->dir);
        while (l > 1 && r->dir[l - 1] == '/')
            r->dir[--l] = '\0';
        if (!sb_path_exists(r->dir))
            st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such run folder", r->dir);
        else if ((st = read_summary(r, err, errlen)) == SB_OK)
            st = read_trajectory(r, err, errlen);
        for (size_t i = 0; st == SB_OK && i < r->n; i++)
            t.beyond |= r->beyond[i];
    }
    if (st == SB_OK) {
        set_titles(&t);
        st = sb_mkdir_p(out_dir, err, errlen);
    }
    sb_figset fs;
    sb_figset_init(&fs, out_dir, opts->formats);
    if (st == SB_OK) {
        simple_fig cgz = {&t, W_DZ, "CG radial displacement z - z0 (mm)", "CG radial displacement",
                          1};
        simple_fig pitch = {&t, W_THETA, "pitch angle θ (deg)", "Pitch angle", 1};
        simple_fig vx = {&t, W_VX, "axial velocity relative to the projectile vx (m/s)",
                         "Axial velocity relative to the projectile", 0};
        if ((st = sb_figset_render(&fs, "cg_displacement", FIG_W, FIG_H, draw_simple, &cgz, err,
                                   errlen)) == SB_OK &&
            (st = sb_figset_render(&fs, "pitch", FIG_W, FIG_H, draw_simple, &pitch, err, errlen)) ==
                SB_OK &&
            (st = sb_figset_render(&fs, "heel_clearance", FIG_W, HEEL_FIG_H, draw_heel, &t, err,
                                   errlen)) == SB_OK &&
            (st = sb_figset_render(&fs, "axial_velocity", FIG_W, FIG_H, draw_simple, &vx, err,
                                   errlen)) == SB_OK &&
            (st = sb_figset_render(&fs, "regime", FIG_W, REGIME_FIG_H, draw_regime, &t, err,
                                   errlen)) == SB_OK)
            st = sb_figset_commit(&fs, err, errlen);
        if (st != SB_OK) sb_figset_abort(&fs);
    }
    for (size_t k = 0; k < t.nruns; k++)
        run_free(&t.runs[k]);
    free(t.runs);
    return st;
}

void sb_plot_traj_opts_init(sb_plot_traj_opts *o)
{
    memset(o, 0, sizeof *o);
    o->formats = SB_PLOT_BOTH;
}

int sb_plot_trajectory_opts(const char *const *run_dirs, size_t nruns, const char *out_dir,
                            const sb_plot_traj_opts *opts, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, plot_trajectory_in_c(run_dirs, nruns, out_dir, opts, err, errlen));
}

int sb_plot_trajectory(const char *const *run_dirs, size_t nruns, const char *out_dir, int formats,
                       char *err, size_t errlen)
{
    sb_plot_traj_opts o;
    sb_plot_traj_opts_init(&o);
    o.formats = formats;
    return sb_plot_trajectory_opts(run_dirs, nruns, out_dir, &o, err, errlen);
}
