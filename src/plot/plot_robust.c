/* plot_robust.c: figures of a discard and of an uncertainty study (plot.h sb_plot_discard,
 * sb_plot_uncertainty): the petals' CG displacement and pitch with the radial force each puts
 * on the dart and the dart's lateral force; histograms of the dart's impulse and of the contact
 * time, the impulse vectors on a polar plot with the petals' azimuths, and the Sobol indices
 * as bars with their bootstrap intervals. Reads the files the commands write (csvread.h,
 * jansson) and never calls the kernel. Depends on plot.h, robust.h (the limits
 * SB_DISCARD_MAX_PETALS, SB_UQ_MAX_DIMS), csvread.h,
 * fsutil.h, PLplot. */
#include "sabot/plot.h"
#include "sabot/robust.h" /* SB_DISCARD_MAX_PETALS, SB_UQ_MAX_DIMS */

#include <jansson.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "plot/csvread.h"
#include "core/numloc.h"

#define PI 3.14159265358979323846
#define M_TO_MM 1e3
#define CURVE_WIDTH 2.0
#define MAX_PETALS SB_DISCARD_MAX_PETALS
#define MAX_BARS_OUTPUTS 6
#define MAX_INPUTS SB_UQ_MAX_DIMS
#define VP_LEFT 0.3  /* the bar chart's panels: room for the input names on the left */
#define VP_RIGHT 0.7 /* and for the legend on the right */

/* ---- reading ---- */

/* Numeric columns names[0..nc-1] of path into one block (column c at block + c n); rows where
 * keep (may be NULL) returns 0 are skipped. */
typedef int (*row_filter)(const sb_csv *c, size_t row);

static int read_columns(const char *path, const char *const *names, size_t nc, row_filter keep,
                        double **block, size_t *n, char *err, size_t errlen)
{
    *block = NULL;
    *n = 0;
    if (!sb_path_exists(path)) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", path);
    sb_csv *c = NULL;
    int st = sb_csv_read(path, &c, err, errlen);
    if (st != SB_OK) return st == SB_ERR_IO ? SB_ERR_INPUT : st;
    int col[32];
    for (size_t k = 0; k < nc && st == SB_OK; k++)
        st = sb_csv_require(c, names[k], &col[k], err, errlen);
    size_t rows = sb_csv_nrows(c), m = 0;
    double *b = st == SB_OK ? malloc((rows ? rows : 1) * nc * sizeof *b) : NULL;
    if (st == SB_OK && !b) st = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
    for (size_t r = 0; r < rows && st == SB_OK; r++) {
        if (keep && !keep(c, r)) continue;
        for (size_t k = 0; k < nc; k++)
            if (sb_csv_number(c, r, col[k], &b[k * rows + m]) != SB_OK) b[k * rows + m] = NAN;
        m++;
    }
    if (st == SB_OK && m == 0) st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: no data rows", path);
    /* compact the columns to m rows */
    for (size_t k = 1; k < nc && st == SB_OK; k++)
        memmove(b + k * m, b + k * rows, m * sizeof *b);
    sb_csv_free(c);
    if (st != SB_OK) {
        free(b);
        return st;
    }
    *block = b;
    *n = m;
    return SB_OK;
}

static json_t *read_summary(const char *dir, char *err, size_t errlen)
{
    char p[SB_PATH_MAX + 32];
    sb_path_join(p, sizeof p, dir, "summary.json");
    if (!sb_path_exists(p)) {
        sb_fail(err, errlen, SB_ERR_INPUT, "%s: no such file", p);
        return NULL;
    }
    json_t *root = sbi_load_json_file(p, err, errlen);
    if (root && !json_is_integer(json_object_get(root, "petals"))) {
        sb_fail(err, errlen, SB_ERR_INPUT, "%s: missing integer 'petals'", p);
        json_decref(root);
        return NULL;
    }
    return root;
}

static void minmax(const double *v, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i])) {
            if (v[i] < *lo) *lo = v[i];
            if (v[i] > *hi) *hi = v[i];
        }
}

/* ---- the discard figure ---- */

typedef struct discard_fig {
    int np;
    char design[SB_NAME_MAX];
    size_t n[MAX_PETALS];
    double *petal[MAX_PETALS]; /* downrange, dz (mm), theta (deg) */
    size_t nf;
    double *force; /* downrange, F_az0, F_az90, F, radial_petal1.. */
    double impulse, azimuth, s_force_end;
} discard_fig;

/* Draws one panel's frame: viewport, window, axes, labels. */
static void panel(sb_fig *f, double x0, double x1, double y0, double y1, double vx0, double vx1,
                  double vy0, double vy1, const char *xl, const char *yl, const char *title)
{
    plvpor(vx0, vx1, vy0, vy1);
    sb_plot_pad(&y0, &y1, 0.05);
    plwind(x0, x1, y0, y1);
    sb_fig_axes(f);
    sb_fig_label(f, xl, yl, title);
}

static void petal_curves(const discard_fig *d, int which, double s_max)
{
    plwidth(CURVE_WIDTH);
    for (int i = 0; i < d->np; i++) {
        size_t n = d->n[i], m = 0;
        while (m < n && d->petal[i][m] <= s_max)
            m++;
        plcol0(sb_run_colour((size_t)i));
        pllsty(sb_run_style((size_t)i));
        plline((PLINT)m, d->petal[i], d->petal[i] + (size_t)which * n);
    }
    pllsty(1);
    plwidth(1.0);
}

static void draw_discard(sb_fig *f, void *vctx)
{
    const discard_fig *d = vctx;
    double s_end = d->petal[0][d->n[0] - 1], lo, hi, lo2, hi2;
    sb_fig_char(0.85);
    /* top row: the petals over the whole run */
    lo = INFINITY;
    hi = -INFINITY;
    for (int i = 0; i < d->np; i++) {
        minmax(d->petal[i] + d->n[i], d->n[i], &lo2, &hi2);
        lo = fmin(lo, lo2);
        hi = fmax(hi, hi2);
    }
    panel(f, 0, s_end, lo, hi, 0.07, 0.47, 0.58, 0.9, "downrange distance (m)",
          "CG radial displacement (mm)", "Petals: CG displacement from the seated position");
    petal_curves(d, 1, s_end);
    lo = INFINITY;
    hi = -INFINITY;
    for (int i = 0; i < d->np; i++) {
        minmax(d->petal[i] + 2 * d->n[i], d->n[i], &lo2, &hi2);
        lo = fmin(lo, lo2);
        hi = fmax(hi, hi2);
    }
    panel(f, 0, s_end, lo, hi, 0.57, 0.97, 0.58, 0.9, "downrange distance (m)", "pitch (deg)",
          "Petals: pitch (nose-up positive)");
    petal_curves(d, 2, s_end);
    /* bottom row: the forces, up to where they end */
    double s_max = fmin(s_end, fmax(d->s_force_end * 1.15, 0.05 * s_end));
    size_t m = 0;
    while (m < d->nf && d->force[m] <= s_max)
        m++;
    if (m < 2) m = d->nf;
    lo = INFINITY;
    hi = -INFINITY;
    for (int i = 0; i < d->np; i++) {
        minmax(d->force + (size_t)(4 + i) * d->nf, m, &lo2, &hi2);
        lo = fmin(lo, lo2);
        hi = fmax(hi, hi2);
    }
    panel(f, 0, s_max, fmin(lo, 0.0), hi, 0.07, 0.47, 0.1, 0.42, "downrange distance (m)",
          "radial force on the dart (N)", "Each petal's push on the dart (contact + gap)");
    plwidth(CURVE_WIDTH);
    for (int i = 0; i < d->np; i++) {
        plcol0(sb_run_colour((size_t)i));
        pllsty(sb_run_style((size_t)i));
        plline((PLINT)m, d->force, d->force + (size_t)(4 + i) * d->nf);
    }
    pllsty(1);
    minmax(d->force + d->nf, m, &lo, &hi);
    minmax(d->force + 2 * d->nf, m, &lo2, &hi2);
    lo = fmin(fmin(lo, lo2), 0.0);
    hi = fmax(fmax(hi, hi2), 0.0);
    minmax(d->force + 3 * d->nf, m, &lo2, &hi2);
    hi = fmax(hi, hi2);
    char title[160];
    snprintf(title, sizeof title, "Dart lateral force: impulse %.3g N s at %.0f deg", d->impulse,
             d->azimuth);
    hi += 0.45 * (hi - lo); /* room for the legend */
    panel(f, 0, s_max, lo, hi, 0.57, 0.97, 0.1, 0.42, "downrange distance (m)",
          "lateral force on the dart (N)", title);
    static const int style[3] = {1, 2, 3};
    static const int colour[3] = {SB_COL_FG, SB_COL_RUN + 3, SB_COL_RUN + 4};
    static const size_t column_of[3] = {3, 1, 2}; /* F, F_az0, F_az90 */
    for (int k = 0; k < 3; k++) {
        plcol0(colour[k]);
        pllsty(style[k]);
        plwidth(k == 0 ? CURVE_WIDTH : 1.5);
        plline((PLINT)m, d->force, d->force + column_of[k] * d->nf);
    }
    pllsty(1);
    plwidth(1.0);
    /* legends: the petals (top), the force components (bottom right) */
    sb_legend lg;
    sb_legend_init(&lg);
    char text[SB_LEGEND_TEXT];
    for (int i = 0; i < d->np; i++) {
        snprintf(text, sizeof text, "petal %d (azimuth %.0f deg)", i + 1, 360.0 * i / d->np);
        sb_legend_line(&lg, text, sb_run_colour((size_t)i), sb_run_style((size_t)i), CURVE_WIDTH);
    }
    plvpor(0.07, 0.97, 0.58, 0.9);
    sb_legend_draw_at(f, &lg, PL_POSITION_TOP | PL_POSITION_OUTSIDE, 0.0, 0.06, d->np);
    sb_legend lf;
    sb_legend_init(&lf);
    sb_legend_line(&lf, "magnitude", SB_COL_FG, 1, CURVE_WIDTH);
    sb_legend_line(&lf, "component along azimuth 0", SB_COL_RUN + 3, 2, 1.5);
    sb_legend_line(&lf, "component along azimuth 90 deg", SB_COL_RUN + 4, 3, 1.5);
    plvpor(0.57, 0.97, 0.1, 0.42);
    sb_legend_draw_at(f, &lf, PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0.01, 0.01,
                      1);
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0, 1, 0, 1);
    snprintf(text, sizeof text, "Discard of %d petals: %s", d->np, d->design);
    char esc[2 * SB_LEGEND_TEXT];
    sb_plot_escape(esc, sizeof esc, text);
    sb_fig_char(1.1);
    plcol0(SB_COL_FG);
    plmtex("t", -1.2, 0.5, 0.5, esc);
    sb_fig_note(f, text);
    sb_fig_char(1.0);
}

static void discard_fig_free(discard_fig *d)
{
    for (int i = 0; i < MAX_PETALS; i++)
        free(d->petal[i]);
    free(d->force);
}

static int load_discard(const char *dir, discard_fig *d, char *err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    json_t *sum = read_summary(dir, err, errlen);
    if (!sum) return SB_ERR_INPUT;
    d->np = (int)json_integer_value(json_object_get(sum, "petals"));
    snprintf(d->design, sizeof d->design, "%s",
             json_is_string(json_object_get(sum, "design"))
                 ? json_string_value(json_object_get(sum, "design"))
                 : "?");
    json_t *out = json_object_get(sum, "outputs");
    d->impulse = json_number_value(json_object_get(out, "dart_impulse_Ns"));
    d->azimuth = json_number_value(json_object_get(out, "dart_impulse_azimuth_deg"));
    json_decref(sum);
    if (d->np < 2 || d->np > MAX_PETALS)
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s/summary.json: petals %d (allowed: 2 to %d)",
                       dir, d->np, MAX_PETALS);
    char p[SB_PATH_MAX + 32];
    int st = SB_OK;
    for (int i = 0; i < d->np && st == SB_OK; i++) {
        static const char *const cols[] = {"downrange_m", "z_m", "theta_deg"};
        char name[32];
        snprintf(name, sizeof name, "petal%d.csv", i + 1);
        sb_path_join(p, sizeof p, dir, name);
        st = read_columns(p, cols, 3, NULL, &d->petal[i], &d->n[i], err, errlen);
        double z0 = st == SB_OK ? d->petal[i][d->n[i]] : 0.0;
        for (size_t k = 0; st == SB_OK && k < d->n[i]; k++)
            d->petal[i][d->n[i] + k] = (d->petal[i][d->n[i] + k] - z0) * M_TO_MM;
    }
    const char *cols[4 + MAX_PETALS] = {"downrange_m", "F_az0_N", "F_az90_N", "F_N"};
    char names[MAX_PETALS][32];
    for (int i = 0; i < d->np; i++) {
        snprintf(names[i], sizeof names[i], "radial_petal%d_N", i + 1);
        cols[4 + i] = names[i];
    }
    sb_path_join(p, sizeof p, dir, "dart_force.csv");
    if (st == SB_OK)
        st = read_columns(p, cols, 4 + (size_t)d->np, NULL, &d->force, &d->nf, err, errlen);
    for (size_t k = 0; st == SB_OK && k < d->nf; k++)
        for (int i = 0; i < d->np; i++)
            if (d->force[(size_t)(4 + i) * d->nf + k] != 0.0) d->s_force_end = d->force[k];
    return st;
}

static int plot_discard_in_c(const char *dir, const char *out_dir, int formats, char *err,
                             size_t errlen)
{
    discard_fig d;
    int st = load_discard(dir, &d, err, errlen);
    sb_figset fs;
    sb_figset_init(&fs, out_dir, formats);
    if (st == SB_OK) st = sb_mkdir_p(out_dir, err, errlen);
    if (st == SB_OK)
        st = sb_figset_render(&fs, "discard", 1300, 900, draw_discard, &d, err, errlen);
    if (st == SB_OK)
        st = sb_figset_commit(&fs, err, errlen);
    else
        sb_figset_abort(&fs);
    discard_fig_free(&d);
    return st;
}

int sb_plot_discard(const char *dir, const char *out_dir, int formats, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, plot_discard_in_c(dir, out_dir, formats, err, errlen));
}

/* ---- the uncertainty figures ---- */

typedef struct uq_fig {
    int np;
    char name[SB_NAME_MAX];
    size_t n;
    double *col; /* impulse, az0, az90, contact time (statistics rows) */
    /* Sobol indices */
    size_t nout, nin[MAX_BARS_OUTPUTS];
    char out_name[MAX_BARS_OUTPUTS][96];
    char in_name[MAX_BARS_OUTPUTS][MAX_INPUTS][96];
    double idx[MAX_BARS_OUTPUTS][MAX_INPUTS][6]; /* S1, lo, hi, ST, lo, hi */
    /* histogram being drawn: its values (SI) and how they are shown */
    const double *hv;
    const char *htitle;
    sb_plot_quantity hq;
} uq_fig;

/* The statistics rows of samples.csv: blocks "sample" or "A", status ok. */
static int stats_row(const sb_csv *c, size_t r)
{
    int cb = sb_csv_find(c, "block"), cs = sb_csv_find(c, "status");
    const char *b = cb >= 0 ? sb_csv_text(c, r, cb) : "sample";
    const char *s = cs >= 0 ? sb_csv_text(c, r, cs) : "ok";
    return (!strcmp(b, "sample") || !strcmp(b, "A")) && !strcmp(s, "ok");
}

static void draw_histogram(sb_fig *f, void *vctx)
{
    const uq_fig *u = vctx;
    size_t n = u->n;
    double lo, hi;
    minmax(u->hv, n, &lo, &hi);
    lo *= u->hq.factor;
    hi *= u->hq.factor;
    if (lo > 0.0) lo = 0.0; /* non-negative quantities from 0 */
    int nbin = (int)ceil(sqrt((double)n));
    if (nbin < 5) nbin = 5;
    if (nbin > 40) nbin = 40;
    if (!(hi > lo)) sb_plot_pad(&lo, &hi, 0.0);
    double w = (hi - lo) / nbin, mean = 0.0;
    size_t count[40] = {0}, cmax = 1, m = 0;
    for (size_t i = 0; i < n; i++) {
        double x = u->hv[i] * u->hq.factor;
        if (!isfinite(x)) continue;
        int b = (int)floor((x - lo) / w);
        if (b >= nbin) b = nbin - 1;
        if (b < 0) b = 0;
        count[b]++;
        mean += x;
        m++;
    }
    mean /= m ? (double)m : 1.0;
    for (int b = 0; b < nbin; b++)
        if (count[b] > cmax) cmax = count[b];
    sb_legend lg;
    sb_legend_init(&lg);
    char text[SB_LEGEND_TEXT];
    snprintf(text, sizeof text, "%zu samples", m);
    sb_legend_box(&lg, text, sb_run_tint(0));
    char num[48];
    sb_plot_quantity_text(&u->hq, mean / u->hq.factor, 4, num, sizeof num);
    snprintf(text, sizeof text, "mean %s", num);
    sb_legend_line(&lg, text, SB_COL_FG, 2, 1.5);
    sb_fig_viewport(&lg, 0.1, 0.11, 0.9);
    plwind(lo, hi, 0.0, (double)cmax * 1.08);
    for (int b = 0; b < nbin; b++) {
        PLFLT bx[4] = {lo + b * w, lo + (b + 1) * w, lo + (b + 1) * w, lo + b * w};
        PLFLT by[4] = {0, 0, (double)count[b], (double)count[b]};
        plcol0(sb_run_tint(0));
        plfill(4, bx, by);
        plcol0(sb_run_colour(0));
        plline(4, bx, by);
    }
    sb_fig_axes(f);
    PLFLT mx[2] = {mean, mean}, my[2] = {0, (double)cmax * 1.08};
    plcol0(SB_COL_FG);
    pllsty(2);
    plwidth(1.5);
    plline(2, mx, my);
    pllsty(1);
    plwidth(1.0);
    char xl[sizeof u->hq.label + 32];
    sb_plot_quantity_axis(&u->hq, xl, sizeof xl);
    sb_fig_label(f, xl, "samples per bin", u->htitle);
    sb_legend_draw(f, &lg);
}

#define POLAR_RINGS_MAX 12

static void draw_polar(sb_fig *f, void *vctx)
{
    const uq_fig *u = vctx;
    const double *x = u->col + u->n, *y = u->col + 2 * u->n;
    sb_plot_quantity q; /* the impulse, in the unit of every figure */
    sb_plot_quantity_of("dart_impulse_Ns", NULL, &q);
    double rmax = 0.0;
    for (size_t i = 0; i < u->n; i++)
        if (isfinite(x[i]) && isfinite(y[i])) rmax = fmax(rmax, hypot(x[i], y[i]) * q.factor);
    if (!(rmax > 0.0)) rmax = q.min_span;
    double ring = sb_plot_tick_step(rmax); /* rings at round values */
    while (rmax / ring > POLAR_RINGS_MAX)
        ring *= 2.0;
    double rdata = rmax;
    rmax = fmax(ceil(rdata / ring - 1e-9), 1.0) * ring * 1.05;
    plvpas(0.1, 0.9, 0.1, 0.88, 1.0);
    plwind(-rmax, rmax, -rmax, rmax);
    /* rings and the petals' spokes */
    PLFLT cx[181], cy[181];
    plcol0(SB_COL_LIGHT);
    for (int j = 1; j * ring <= rmax; j++) {
        double r = j * ring;
        for (int k = 0; k <= 180; k++) {
            cx[k] = r * cos(2.0 * PI * k / 180.0);
            cy[k] = r * sin(2.0 * PI * k / 180.0);
        }
        plline(181, cx, cy);
    }
    sb_fig_char(0.8);
    for (int i = 0; i < u->np; i++) {
        double a = 2.0 * PI * i / u->np;
        PLFLT sx[2] = {0, rmax * cos(a)}, sy[2] = {0, rmax * sin(a)};
        plcol0(SB_COL_GREY);
        pllsty(2);
        plline(2, sx, sy);
        pllsty(1);
        char lab[32];
        snprintf(lab, sizeof lab, "petal %d", i + 1);
        plptex(0.8 * rmax * cos(a), 0.8 * rmax * sin(a) + 0.04 * rmax, 0, 0, 0.5, lab);
        sb_fig_note(f, lab);
    }
    sb_fig_char(1.0);
    sb_fig_box(f, "bcnst", "bcnstv");
    plcol0(sb_run_colour(1));
    for (size_t i = 0; i < u->n; i++) {
        PLFLT px = x[i] * q.factor, py = y[i] * q.factor;
        if (isfinite(px) && isfinite(py)) plstring(1, &px, &py, "●");
    }
    char title[200], every[48], xl[96], yl[96];
    sb_plot_tick_text(ring, ring, every, sizeof every);
    snprintf(title, sizeof title, "Dart lateral impulse vectors, %zu samples (rings every %s %s)",
             u->n, every, q.unit);
    snprintf(xl, sizeof xl, "impulse along azimuth 0° (%s)", q.unit);
    snprintf(yl, sizeof yl, "impulse along azimuth 90° (%s)", q.unit);
    sb_fig_label(f, xl, yl, title);
}

static void draw_indices(sb_fig *f, void *vctx)
{
    const uq_fig *u = vctx;
    double top = 0.92, gap = 0.07;
    size_t rows = 0;
    for (size_t o = 0; o < u->nout; o++)
        rows += u->nin[o] + 1;
    double unit = (top - 0.06 - gap * (double)u->nout) / (double)(rows ? rows : 1);
    sb_legend lg;
    sb_legend_init(&lg);
    sb_legend_box(&lg, "first order S1", sb_run_colour(0));
    sb_legend_box(&lg, "total ST", sb_run_colour(1));
    sb_legend_line(&lg, "bootstrap interval", SB_COL_FG, 1, 1.0);
    sb_fig_char(0.8);
    double xlo = -0.05, xhi = 1.05;
    for (size_t o = 0; o < u->nout; o++)
        for (size_t j = 0; j < u->nin[o]; j++)
            for (int k = 0; k < 6; k++)
                if (isfinite(u->idx[o][j][k])) {
                    xlo = fmin(xlo, u->idx[o][j][k]);
                    xhi = fmax(xhi, u->idx[o][j][k]);
                }
    xlo = fmax(xlo - 0.02, -1.0); /* estimates beyond [-1, 2] are noise: clipped */
    xhi = fmin(xhi + 0.02, 2.0);
    double y1 = top, y0 = top;
    for (size_t o = 0; o < u->nout; o++) {
        size_t ni = u->nin[o];
        y0 = y1 - unit * (double)(ni + 1);
        plvpor(VP_LEFT, VP_RIGHT, y0, y1);
        plwind(xlo, xhi, -0.5, (double)ni - 0.5);
        sb_fig_box(f, "g", ""); /* the grid under the bars */
        for (size_t j = 0; j < ni; j++) {
            const double *x = u->idx[o][j];
            double yc = (double)(ni - 1 - j);
            for (size_t k = 0; k < 2; k++) {
                double v = x[3 * k], yb = yc + (k ? -0.38 : 0.02);
                v = fmax(xlo, fmin(xhi, v));
                PLFLT bx[4] = {0, v, v, 0}, by[4] = {yb, yb, yb + 0.36, yb + 0.36};
                plcol0(sb_run_colour(k));
                if (isfinite(v)) plfill(4, bx, by);
                PLFLT wx[2] = {fmax(xlo, x[3 * k + 1]), fmin(xhi, x[3 * k + 2])};
                PLFLT wy[2] = {yb + 0.18, yb + 0.18};
                plcol0(SB_COL_FG);
                if (isfinite(wx[0]) && isfinite(wx[1])) plline(2, wx, wy);
            }
            char esc[200];
            sb_plot_escape(esc, sizeof esc, u->in_name[o][j]);
            plcol0(SB_COL_FG);
            plmtex("lv", 0.8, ((double)(ni - 1 - j) + 0.5) / (double)ni, 1.0, esc);
            sb_fig_note(f, u->in_name[o][j]);
        }
        sb_fig_box(f, "bcnst", "bc");
        char esc[200];
        sb_plot_escape(esc, sizeof esc, u->out_name[o]);
        plmtex("t", 0.9, 0.5, 0.5, esc);
        sb_fig_note(f, u->out_name[o]);
        if (o == 0) {
            sb_legend_draw_at(f, &lg, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_TOP,
                              0.02, 0.0, 1);
            sb_fig_char(0.8);
        }
        y1 = y0 - gap;
    }
    plvpor(VP_LEFT, VP_RIGHT, y0, top);
    sb_fig_char(1.0);
    plcol0(SB_COL_FG);
    char title[200];
    snprintf(title, sizeof title, "Sobol indices: %s", u->name);
    char esc[400];
    sb_plot_escape(esc, sizeof esc, title);
    plmtex("t", 2.6, 0.25, 0.5, esc); /* left of centre: the legend stands at the right */
    snprintf(f->title, sizeof f->title, "%s", title);
    plmtex("b", 2.6, 0.5, 0.5, "index (fraction of the output's variance)");
    sb_fig_note(f, "index (fraction of the output's variance)");
}

static int load_indices(const char *dir, uq_fig *u, char *err, size_t errlen)
{
    char p[SB_PATH_MAX + 32];
    sb_path_join(p, sizeof p, dir, "sobol_indices.csv");
    if (!sb_path_exists(p)) return SB_OK; /* no sensitivity: no bar chart */
    sb_csv *c = NULL;
    int st = sb_csv_read(p, &c, err, errlen);
    if (st != SB_OK) return st == SB_ERR_IO ? SB_ERR_INPUT : st;
    static const char *const names[] = {"output", "input", "S1",    "S1_lo",
                                        "S1_hi",  "ST",    "ST_lo", "ST_hi"};
    int col[8];
    for (int k = 0; k < 8 && st == SB_OK; k++)
        st = sb_csv_require(c, names[k], &col[k], err, errlen);
    for (size_t r = 0; r < sb_csv_nrows(c) && st == SB_OK; r++) {
        const char *on = sb_csv_text(c, r, col[0]);
        size_t o = 0;
        while (o < u->nout && strcmp(u->out_name[o], on))
            o++;
        if (o == u->nout) {
            if (u->nout == MAX_BARS_OUTPUTS) continue; /* the first outputs only */
            snprintf(u->out_name[u->nout++], sizeof u->out_name[0], "%s", on);
        }
        if (u->nin[o] >= MAX_INPUTS) continue;
        size_t j = u->nin[o]++;
        snprintf(u->in_name[o][j], sizeof u->in_name[o][j], "%s", sb_csv_text(c, r, col[1]));
        for (int k = 0; k < 6; k++)
            if (sb_csv_number(c, r, col[2 + k], &u->idx[o][j][k]) != SB_OK) u->idx[o][j][k] = NAN;
    }
    sb_csv_free(c);
    return st;
}

static int load_uq(const char *dir, uq_fig *u, char *err, size_t errlen)
{
    memset(u, 0, sizeof *u);
    json_t *sum = read_summary(dir, err, errlen);
    if (!sum) return SB_ERR_INPUT;
    u->np = (int)json_integer_value(json_object_get(sum, "petals"));
    json_t *nm = json_object_get(sum, "name");
    snprintf(u->name, sizeof u->name, "%s", json_is_string(nm) ? json_string_value(nm) : "?");
    json_decref(sum);
    if (u->np < 2 || u->np > MAX_PETALS)
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s/summary.json: petals %d (allowed: 2 to %d)",
                       dir, u->np, MAX_PETALS);
    static const char *const cols[] = {"dart_impulse_Ns", "dart_impulse_az0_Ns",
                                       "dart_impulse_az90_Ns", "sabot_contact_time_s"};
    char p[SB_PATH_MAX + 32];
    sb_path_join(p, sizeof p, dir, "samples.csv");
    int st = read_columns(p, cols, 4, stats_row, &u->col, &u->n, err, errlen);
    if (st == SB_OK) st = load_indices(dir, u, err, errlen);
    return st;
}

static int plot_uncertainty_in_c(const char *dir, const char *out_dir, int formats, char *err,
                                 size_t errlen)
{
    uq_fig *u = malloc(sizeof *u);
    if (!u) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int st = load_uq(dir, u, err, errlen);
    sb_figset fs;
    sb_figset_init(&fs, out_dir, formats);
    if (st == SB_OK) st = sb_mkdir_p(out_dir, err, errlen);
    if (st == SB_OK) {
        u->hv = u->col;
        sb_plot_quantity_of("dart_impulse_Ns", NULL, &u->hq);
        u->htitle = "Dart lateral impulse over the sample";
        st = sb_figset_render(&fs, "impulse_histogram", 1000, 620, draw_histogram, u, err, errlen);
    }
    if (st == SB_OK) {
        u->hv = u->col + 3 * u->n;
        sb_plot_quantity_of("sabot_contact_time_s", NULL, &u->hq);
        u->htitle = "Contact time of the sabot over the sample";
        st = sb_figset_render(&fs, "contact_time_histogram", 1000, 620, draw_histogram, u, err,
                              errlen);
    }
    if (st == SB_OK)
        st = sb_figset_render(&fs, "impulse_polar", 820, 820, draw_polar, u, err, errlen);
    if (st == SB_OK && u->nout > 0) {
        size_t rows = 0;
        for (size_t o = 0; o < u->nout; o++)
            rows += u->nin[o] + 1;
        int h = 200 + (int)(rows * 30 + u->nout * 50);
        st = sb_figset_render(&fs, "sobol_indices", 1100, h, draw_indices, u, err, errlen);
    }
    if (st == SB_OK)
        st = sb_figset_commit(&fs, err, errlen);
    else
        sb_figset_abort(&fs);
    free(u->col);
    free(u);
    return st;
}

int sb_plot_uncertainty(const char *dir, const char *out_dir, int formats, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, plot_uncertainty_in_c(dir, out_dir, formats, err, errlen));
}
