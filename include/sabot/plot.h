/* plot.h: figures of runs, designs, optimisations, Pareto fronts, discards and uncertainty
 * studies (PLplot, cairo driver).
 * Depends on design.h, geometry.h (the petal section), aero.h (regime names), csvread.h,
 * fsutil.h, jansson and PLplot. This is the top of the data flow: it reads the files the run,
 * optimize and pareto commands write and never calls the kernel.
 *
 * Every figure is written as DIR/NAME.svg and/or DIR/NAME.png (white background, black axes,
 * labelled axes with units, a legend). The SVG is PLplot's svgcairo output, whose text is drawn
 * as glyph outlines; a <title> and a <desc> listing the figure's title, axis labels and legend
 * entries are added after the opening <svg> tag so that the file is searchable and accessible.
 *
 * Files are never half-written: all inputs are read and checked first, every figure of the set
 * is rendered into memory (PLplot's cairo driver reports no failed write), checked whole (a PNG
 * ending in its IEND chunk, an SVG in </svg>), written to "PATH.tmp.PID" with write(2) and
 * fsync (SB_ERR_IO naming PATH and the reason), and only when all of them have succeeded are
 * they renamed into place; on any failure the temporaries are removed and no figure of the set
 * is left behind. The command line writes into an output folder's staging folder
 * (core/outset.h), so the figures of a command also reach their folder at once.
 *
 * Not thread-safe: PLplot keeps global state. Each figure uses its own stream (plmkstrm ...
 * plend1) and restores the caller's current stream, but these functions must be called from
 * one thread at a time (never from the optimizer's or campaign's worker threads). PLplot itself
 * calls exit() on an internal fatal error; the inputs are validated beforehand so that it does
 * not happen on bad user data.
 *
 * All functions return SB_OK, SB_ERR_INPUT (missing folder, file, column or data; the message
 * names the file and what is missing), SB_ERR_IO (cannot write) or SB_ERR_NOMEM.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_PLOT_H
#define SB_PLOT_H

#include <stddef.h>
#include "design.h"
#include "status.h"
#include "units.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Output formats, as a bit set. */
enum { SB_PLOT_SVG = 1, SB_PLOT_PNG = 2, SB_PLOT_BOTH = 3 };

/* Parses "svg", "png" or "both" into a bit set; -1 for anything else. */
SB_API int sb_plot_format_parse(const char *s);

/* Trajectory figures of one or more runs (paper Figs. 16, 18, 19). Each run_dirs[i] holds
 * trajectory.csv and summary.json written by `sabot run` (summary keys used: design, mode, and
 * separation_distance_m, separation_reached, separation_clearance_m for the separation markers).
 * Writes into out_dir (created if needed): cg_displacement (z - z0 against downrange, mm),
 * pitch (deg), heel_clearance (mm, zero line, contact intervals shaded: clearance < 0 or a
 * contact force), axial_velocity (vx, m/s) and regime (flow regime of the gap against
 * downrange). One curve per run; legend "DESIGN, about CG|about heel|contact". Titles name the
 * rotation mode (rotation about the heel for mode heel runs: the unilateral pivot, the paper's
 * Fig. 19). */
SB_API int sb_plot_trajectory(const char *const *run_dirs, size_t nruns, const char *out_dir,
                              int formats, char *err, size_t errlen);

/* Options of sb_plot_trajectory_opts; sb_plot_traj_opts_init sets formats SB_PLOT_BOTH and no
 * limits. */
typedef struct sb_plot_traj_opts {
    int formats;            /* SB_PLOT_* bit set */
    int has_xlim, has_ylim; /* 1: the window below replaces the data's */
    double xlim[2];         /* downrange, m: every figure (the close-up starts at xlim[0]) */
    double ylim[2];         /* the vertical axis of every figure but regime and the close-up,
                               in the figure's unit (mm, deg, m/s) */
} sb_plot_traj_opts;

SB_API void sb_plot_traj_opts_init(sb_plot_traj_opts *o);
/* sb_plot_trajectory with options. Also on every figure: the parts of a curve outside the
 * model's validity dashed (mode cg with the heel inside the dart: interference; a tumbling
 * petal, |theta| > 90 deg: quasi-steady loads; docs/model.md s13) with a legend entry; on
 * heel_clearance each run's shaded intervals named in the legend ("interference" in mode cg,
 * "in contact" otherwise) and, below the whole run, a close-up up to separation in mm where
 * the heel's penetration shows. SB_ERR_INPUT for a window whose bounds are not finite or not
 * increasing ("xlim (downrange, m): 3 to 1 is not a window ..."). */
SB_API int sb_plot_trajectory_opts(const char *const *run_dirs, size_t nruns, const char *out_dir,
                                   const sb_plot_traj_opts *opts, char *err, size_t errlen);

/* The petal's meridian section of design d drawn to scale on the projectile:
 * out_dir/BASE-design, BASE = sb_plot_design_basename(d); with a launch section also
 * out_dir/BASE-launch (the axial stress at peak base pressure). Builds the section with
 * sb_petal_build(); faces coloured by kind, cavity drawn as r = r_p + d(xi), CG and heel
 * marked, projectile surface at r_p and bore at R_b. */
SB_API int sb_plot_design(const sb_design *d, const char *out_dir, int formats, char *err,
                          size_t errlen);
/* The figures' base name of design d: its name ("design" when empty), every character other
 * than letters, digits, '-', '_' and a '.' not leading written '_'. Into buf (n bytes). */
SB_API void sb_plot_design_basename(const sb_design *d, char *buf, size_t n);

/* Optimisation history of dir (history.csv, summary.json written by `sabot optimize`):
 * out_dir/convergence (objective per evaluation and best-so-far over status "ok" rows;
 * minimisation) and out_dir/variables (one panel per variable). The variables are the keys of
 * summary.json's "best" object (or of best.variables when that is an object) that are
 * numeric design keys (sb_design_number_keys) and columns of history.csv. */
SB_API int sb_plot_optimize(const char *dir, const char *out_dir, int formats, char *err,
                            size_t errlen);

/* What a Pareto figure frames (sb_plot_pareto_view). SB_PLOT_VIEW_FRONT: the axes span the
 * front's points (the knee among them) with a margin of 20 % of their range (a single value:
 * sb_plot_quantity_pad), widened to the reference point and to a baseline lying within half a
 * frame's width of that on every axis; grey evaluations beyond the axes are not drawn and are
 * counted in the legend ("N other evaluations beyond the axes"), and a baseline beyond them is
 * drawn at their edge, labelled "NAME: x UNIT, y UNIT" with an arrow towards it.
 * SB_PLOT_VIEW_ALL: the axes span everything read (front, baselines, grey cloud, the reference
 * point when near) with a 7 % margin. */
enum { SB_PLOT_VIEW_FRONT = 0, SB_PLOT_VIEW_ALL = 1 };

/* Parses "front" or "all" into SB_PLOT_VIEW_*; -1 for anything else. */
SB_API int sb_plot_pareto_view_parse(const char *s);

/* The Pareto front of dir, written by `sabot pareto` or a campaign's pareto study:
 * out_dir/pareto, framed as view says (SB_PLOT_VIEW_*; another value is SB_ERR_INPUT). The
 * front's metrics are summary.json's "pareto.metrics" (two or three names of the objective's
 * metric namespace); a folder without that object (no summary.json, or one written before
 * fronts named their metrics) is a contact_time_s / separation_distance_m front. Reads
 * dir/pareto.csv (required: one column per metric, `point` numbering the points when present,
 * `<M>_reached` flags when present), dir/baselines.csv (optional: `design` and the metrics) and
 * dir/history.csv (optional: the metrics and `status`, `feasible` when present). Drawn in the
 * units of sb_plot_quantity_of: the front's points in colour, numbered as in pareto.csv (two
 * metrics: joined in the order of M1), the knee (summary.json "pareto.knee") ringed and named
 * in the legend, the baselines marked and labelled, and every evaluation of history.csv with
 * status ok (and feasible 1) in grey behind them as "dominated / other evaluations". Three
 * metrics: three panels (M1-M2, M1-M3, M2-M3) on one page, framed alike, the legend in the
 * fourth place. The title says "No trade-off" when "pareto.tradeoff" is false; under it a
 * sentence composed from the front's rows in the axes' labels and units ("7 non-dominated
 * designs: separation distance 1.00-1.40 m, pitch reached at separation 2.48-5.40 deg; knee:
 * point 6"), then the hypervolume (display units and normalised), its reference point and
 * source and the spread. A row with a metric not reached (empty, null, nan, or `<M>_reached`
 * 0) cannot be placed: it is left out and counted under the title. SB_ERR_INPUT, naming the
 * file and the key or column, for a malformed "pareto" object, a metric column missing from a
 * file that is read, a knee that is no point of pareto.csv, a front without a placeable row. */
SB_API int sb_plot_pareto_view(const char *dir, const char *out_dir, int formats, int view,
                               char *err, size_t errlen);
/* sb_plot_pareto_view with SB_PLOT_VIEW_FRONT. */
SB_API int sb_plot_pareto(const char *dir, const char *out_dir, int formats, char *err,
                          size_t errlen);

/* The figures of a discard (DIR written by robust.h's sb_discard_write_outputs):
 * out_dir/discard (the petals' CG paths and pitch, the dart's lateral force). */
SB_API int sb_plot_discard(const char *dir, const char *out_dir, int formats, char *err,
                           size_t errlen);
/* The figures of an uncertainty study (DIR written by robust.h's sb_uq_write_outputs):
 * out_dir/impulse_histogram, contact_time_histogram, impulse_polar and (with
 * sobol_indices.csv) sobol_indices. */
SB_API int sb_plot_uncertainty(const char *dir, const char *out_dir, int formats, char *err,
                               size_t errlen);

/* ---- Figure machinery shared by plot*.c (internal to the plotting module) ----
 * A figure set collects the temporaries of every figure a command renders; a figure is drawn by
 * a callback, once per format, on a fresh PLplot stream with the project's colour map. */

/* Colour map 0 of every figure. Run i of a set uses SB_COL_RUN + i % SB_NRUN_COLOURS and its
 * tint (alpha 0.18) SB_COL_TINT + i % SB_NRUN_COLOURS. */
enum {
    SB_COL_BG = 0,    /* white background */
    SB_COL_FG = 1,    /* black: axes, labels */
    SB_COL_GREY = 2,  /* mid grey */
    SB_COL_LIGHT = 3, /* light grey: grid */
    SB_COL_RUN = 4,
    SB_NRUN_COLOURS = 8,
    SB_COL_TINT = SB_COL_RUN + SB_NRUN_COLOURS,
    SB_COL_SCRATCH = SB_COL_TINT + SB_NRUN_COLOURS, /* free for a figure's own fills */
    SB_NCOLOURS = SB_COL_SCRATCH + 8
};

#define SB_FIGSET_MAX 16
#define SB_LEGEND_MAX 40
#define SB_LEGEND_TEXT 160

typedef struct sb_figset {
    char out_dir[SB_PATH_MAX];
    int formats;
    size_t n; /* temporaries written so far */
    char tmp[SB_FIGSET_MAX][SB_PATH_MAX + 32];
    char final[SB_FIGSET_MAX][SB_PATH_MAX];
} sb_figset;

/* The figure being drawn: its page and the text it shows (for the SVG's <title>/<desc>). */
typedef struct sb_fig {
    int width, height; /* page, px (PNG) or pt (SVG) */
    char title[256];
    char meta[8192]; /* "; "-separated axis labels, tick labels and legend entries */
} sb_fig;

typedef void (*sb_fig_draw_fn)(sb_fig *fig, void *ctx);

SB_API void sb_figset_init(sb_figset *s, const char *out_dir, int formats);
/* Renders out_dir/name.{svg,png} (the set's formats) to temporaries by calling draw once per
 * format. Fails with SB_ERR_IO when a temporary cannot be written. */
SB_API int sb_figset_render(sb_figset *s, const char *name, int width, int height,
                            sb_fig_draw_fn draw, void *ctx, char *err, size_t errlen);
/* Renames every temporary into place. On failure the remaining temporaries are removed. */
SB_API int sb_figset_commit(sb_figset *s, char *err, size_t errlen);
/* Removes every temporary. */
SB_API void sb_figset_abort(sb_figset *s);

/* PLplot text: copies src to dst doubling PLplot's escape character '#'. */
SB_API void sb_plot_escape(char *dst, size_t n, const char *src);
/* pllab() with plain (unescaped) text, recorded in the figure's metadata. */
SB_API void sb_fig_label(sb_fig *f, const char *xlabel, const char *ylabel, const char *title);
/* Records text shown in the figure (legend entry, annotation) in its metadata. */
SB_API void sb_fig_note(sb_fig *f, const char *text);
/* Character height relative to the figures' base size (plschr). */
SB_API void sb_fig_char(double rel);
/* Axes of the current window: light grey grid, black box with ticks and numeric labels (y
 * labels horizontal), as sb_fig_box(f, "gbcnst", "gbcnstv"). */
SB_API void sb_fig_axes(sb_fig *f);
/* Box of the current window with PLplot's plbox options xopt / yopt ("" draws no axis; 'g'
 * the grid, in light grey under the box): major ticks every sb_plot_tick_step of the span, numeric
 * labels ('n' or 'm') written by sb_plot_tick_text, never with PLplot's separate "(x10^k)"
 * exponent; the labels drawn are recorded in the figure's metadata as "x ticks: 0, 2, 4" and "y
 * ticks: ...". */
SB_API void sb_fig_box(sb_fig *f, const char *xopt, const char *yopt);
/* The major tick step over span (> 0): 1, 2 or 5 x 10^k, about five ticks; 1 for a span that
 * is not a positive number. */
SB_API double sb_plot_tick_step(double span);
/* The decimals that write step exactly (0.25: 2, 0.5: 1, 5: 0), at most 9. */
SB_API int sb_plot_tick_decimals(double step);
/* A tick label: value with the decimals of step, plain (no exponent), "0" for a value within
 * 1e-9 steps of zero (never "-0"). Into buf (n bytes). */
SB_API void sb_plot_tick_text(double value, double step, char *buf, size_t n);
/* A number for a title or a legend: sig significant digits (1 to 9) in plain decimals, never
 * an exponent (1100 at 3 digits reads "1100", 0.0118 "0.0118", 9.96 at 2 digits "10");
 * "nan", "inf", "-inf" for the non-finite. Into buf (n bytes). */
SB_API void sb_plot_format(char *buf, size_t n, double v, int sig);
/* Lower and upper bounds of a window padded by frac of the span (or a sensible span when the
 * data are constant). lo/hi in, padded values out. */
SB_API void sb_plot_pad(double *lo, double *hi, double frac);

typedef struct sb_legend {
    int n;
    int opt[SB_LEGEND_MAX];
    char text[SB_LEGEND_MAX][SB_LEGEND_TEXT];
    int line_colour[SB_LEGEND_MAX], line_style[SB_LEGEND_MAX];
    double line_width[SB_LEGEND_MAX];
    int sym_colour[SB_LEGEND_MAX], sym_number[SB_LEGEND_MAX];
    double sym_scale[SB_LEGEND_MAX];
    const char *symbol[SB_LEGEND_MAX];
    int box_colour[SB_LEGEND_MAX];
} sb_legend;

SB_API void sb_legend_init(sb_legend *lg);
/* Entries: a line, a symbol (UTF-8 glyph), a line with a symbol, a filled colour box. Text is
 * plain (escaped when drawn). Entries beyond SB_LEGEND_MAX are dropped. */
SB_API void sb_legend_line(sb_legend *lg, const char *text, int colour, int style, double width);
SB_API void sb_legend_symbol(sb_legend *lg, const char *text, int colour, const char *symbol,
                             double scale);
SB_API void sb_legend_box(sb_legend *lg, const char *text, int colour);
SB_API void sb_legend_line_symbol(sb_legend *lg, const char *text, int colour, int style,
                                  double width, const char *symbol, double scale);
/* An entry of text alone (a note such as "3 rows not shown: ..."). */
SB_API void sb_legend_text(sb_legend *lg, const char *text);
/* Fraction of the page width the legend needs at the right of the plot (estimate). */
SB_API double sb_legend_width_frac(const sb_legend *lg);
/* Draws the legend outside the current viewport, at its right, and records its entries. */
SB_API void sb_legend_draw(sb_fig *f, const sb_legend *lg);
/* Same at a pllegend position (PL_POSITION_*, offsets x, y in viewport units) in ncolumn
 * columns. */
SB_API void sb_legend_draw_at(sb_fig *f, const sb_legend *lg, int position, double x, double y,
                              int ncolumn);
/* Same below the axes of the current viewport, its top 4.5 character heights under the axis
 * (clear of the tick and axis labels), in ncolumn columns. */
SB_API void sb_legend_draw_below(sb_fig *f, const sb_legend *lg, int ncolumn);
/* Fraction of the page height a legend of ncolumn columns needs (estimate). */
SB_API double sb_legend_height_frac(const sb_legend *lg, int ncolumn);
/* The viewport of a single-panel figure: from x = left (fraction of the page) to the legend's
 * edge, y from bottom to top. */
SB_API void sb_fig_viewport(const sb_legend *lg, double left, double bottom, double top);

/* How a figure shows a metric: units.h's one table (sb_quantity_of, src/kernel/quantity.c),
 * which the tables (campaign.md, `sabot compare`) read too, so that a figure and a table show
 * a quantity in the same unit. metric: a name of the objective's metric namespace, with its
 * decorations (petalK.METRIC, OUTPUT.mean / .sd / .p95 / .mean_plus_k_sigma, METRIC@CASE); a
 * name the table does not list is shown by its unit suffix, or else as written in si_unit
 * (NULL: dimensionless) with factor 1 (units.h gives the units). */
typedef sb_quantity sb_plot_quantity;

SB_API void sb_plot_quantity_of(const char *metric, const char *si_unit, sb_plot_quantity *q);
/* The axis label "LABEL (UNIT)", "LABEL (-)" when dimensionless, into buf (n bytes). */
SB_API void sb_plot_quantity_axis(const sb_plot_quantity *q, char *buf, size_t n);
/* A value of the quantity for a title or legend: the SI value si in the display unit, sig
 * significant digits (sb_plot_format) and the unit: "1100 g", "1.63 kg mm²", "0.343 ms", "2.05"
 * when dimensionless. Into buf (n bytes). */
SB_API void sb_plot_quantity_text(const sb_plot_quantity *q, double si, int sig, char *buf,
                                  size_t n);
/* An axis range for display values lo..hi: padded by frac of the span; a degenerate range (a
 * single value) becomes +- 10 % of the value or +- half the quantity's min_span, whichever
 * is wider, and for a non-negative quantity reaches at most 5 % of the span below zero (never
 * the -1..1 of a value 0). Non-finite or reversed bounds give 0..min_span. */
SB_API void sb_plot_quantity_pad(const sb_plot_quantity *q, double *lo, double *hi, double frac);

/* Style of run i of a set: colour, tint, line style. */
SB_API int sb_run_colour(size_t i);
SB_API int sb_run_tint(size_t i);
SB_API int sb_run_style(size_t i);

#ifdef __cplusplus
}
#endif

#endif
