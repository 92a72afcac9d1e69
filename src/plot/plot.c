/* plot.c: the figure machinery of the plotting module (plot.h): PLplot streams on the cairo
 * driver (looked up first), each figure rendered into memory, checked whole and written with
 * write(2) and fsync, temporaries renamed into place only when a whole figure set has been
 * drawn, the SVG's searchable <title>/<desc>, axes and legends. Depends on PLplot; Linux
 * memfd_create (without it the figure is rendered into its temporary and checked there). */
#include "sabot/plot.h"
#include "core/fsutil.h"
#include "core/util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

/* Okabe-Ito colours, readable on white and by colour-blind readers (black replaced by a dark
 * grey and yellow by a darker ochre so that both show against the axes and the background). */
static const unsigned char run_rgb[SB_NRUN_COLOURS][3] = {
    {0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
    {230, 159, 0}, {86, 180, 233}, {90, 90, 90},  {170, 140, 0},
};
#define TINT_ALPHA 0.18
#define LEGEND_SAMPLE_MM 12.0 /* length of a legend's line sample */
#define FIG_CHAR_SCALE 0.8
#define LEGEND_SPACING 2.0                        /* pllegend text_spacing, in character heights */
#define LEGEND_TEXT_SCALE (0.95 * FIG_CHAR_SCALE) /* pllegend scales the default height */
#define CHAR_WIDTH_PER_HEIGHT 0.66 /* mean glyph width / character height (DejaVu Sans) */

int sb_plot_format_parse(const char *s)
{
    if (!strcmp(s, "svg")) return SB_PLOT_SVG;
    if (!strcmp(s, "png")) return SB_PLOT_PNG;
    if (!strcmp(s, "both")) return SB_PLOT_BOTH;
    return -1;
}

int sb_run_colour(size_t i)
{
    return SB_COL_RUN + (int)(i % SB_NRUN_COLOURS);
}

int sb_run_tint(size_t i)
{
    return SB_COL_TINT + (int)(i % SB_NRUN_COLOURS);
}

int sb_run_style(size_t i)
{
    return 1 + (int)((i / SB_NRUN_COLOURS) % 8);
}

static void set_colours(void)
{
    plscmap0n(SB_NCOLOURS);
    plscolbg(255, 255, 255);
    plscol0(SB_COL_BG, 255, 255, 255);
    plscol0(SB_COL_FG, 0, 0, 0);
    plscol0(SB_COL_GREY, 128, 128, 128);
    plscol0(SB_COL_LIGHT, 225, 225, 225);
    for (int i = 0; i < SB_NRUN_COLOURS; i++) {
        plscol0(SB_COL_RUN + i, run_rgb[i][0], run_rgb[i][1], run_rgb[i][2]);
        plscol0a(SB_COL_TINT + i, run_rgb[i][0], run_rgb[i][1], run_rgb[i][2], TINT_ALPHA);
    }
    for (int i = SB_COL_SCRATCH; i < SB_NCOLOURS; i++)
        plscol0(i, 0, 0, 0);
}

void sb_figset_init(sb_figset *s, const char *out_dir, int formats)
{
    memset(s, 0, sizeof *s);
    snprintf(s->out_dir, sizeof s->out_dir, "%s", out_dir);
    s->formats = formats;
}

void sb_figset_abort(sb_figset *s)
{
    for (size_t i = 0; i < s->n; i++)
        unlink(s->tmp[i]);
    s->n = 0;
}

int sb_figset_commit(sb_figset *s, char *err, size_t errlen)
{
    for (size_t i = 0; i < s->n; i++) {
        if (rename(s->tmp[i], s->final[i]) != 0) {
            int e = errno;
            for (size_t j = i; j < s->n; j++)
                unlink(s->tmp[j]);
            s->n = 0;
            return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write: %s", s->final[i],
                           strerror(e));
        }
    }
    s->n = 0;
    return SB_OK;
}

static void append(char *buf, size_t n, const char *text)
{
    size_t len = strlen(buf);
    if (len + 1 >= n) return;
    snprintf(buf + len, n - len, "%s%s", len ? "; " : "", text);
}

void sb_fig_note(sb_fig *f, const char *text)
{
    if (text && *text) append(f->meta, sizeof f->meta, text);
}

void sb_plot_escape(char *dst, size_t n, const char *src)
{
    size_t k = 0;
    if (n == 0) return;
    for (; *src && k + 1 < n; src++) {
        if (*src == '#') {
            if (k + 2 >= n) break;
            dst[k++] = '#';
        }
        dst[k++] = *src;
    }
    dst[k] = '\0';
}

void sb_fig_label(sb_fig *f, const char *xlabel, const char *ylabel, const char *title)
{
    char x[256], y[256], t[256];
    sb_plot_escape(x, sizeof x, xlabel ? xlabel : "");
    sb_plot_escape(y, sizeof y, ylabel ? ylabel : "");
    sb_plot_escape(t, sizeof t, title ? title : "");
    plcol0(SB_COL_FG);
    pllab(x, y, t);
    if (title && *title && !f->title[0]) snprintf(f->title, sizeof f->title, "%s", title);
    sb_fig_note(f, xlabel);
    sb_fig_note(f, ylabel);
    if (title && *title && strcmp(title, f->title)) sb_fig_note(f, title);
}

void sb_fig_char(double rel)
{
    plschr(0.0, FIG_CHAR_SCALE * rel);
}

/* ---- axes: ticks of 1, 2 or 5 x 10^k, labelled in plain decimals ---- */

#define TICKS_TARGET 5.0    /* about this many major ticks over a span */
#define TICK_ZERO_REL 1e-9  /* a tick this close to 0 (in steps) reads 0, never -0 */
#define TICK_DECIMALS_MAX 9 /* beyond this the unit is wrong, not the format */

double sb_plot_tick_step(double span)
{
    if (!isfinite(span) || !(span > 0.0)) return 1.0;
    double raw = span / TICKS_TARGET, p = pow(10.0, floor(log10(raw))), m = raw / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

int sb_plot_tick_decimals(double step)
{
    if (!isfinite(step) || !(step > 0.0)) return 0;
    int d = 0;
    double scaled = step;
    /* the fewest decimals that write the step exactly (0.25 needs 2, 0.5 one, 5 none) */
    while (d < TICK_DECIMALS_MAX && fabs(scaled - round(scaled)) > 1e-6 * scaled) {
        scaled *= 10.0;
        d++;
    }
    return d;
}

void sb_plot_tick_text(double value, double step, char *buf, size_t n)
{
    if (n == 0) return;
    if (isfinite(step) && step > 0.0 && fabs(value) < TICK_ZERO_REL * step) value = 0.0;
    snprintf(buf, n, "%.*f", sb_plot_tick_decimals(step), value);
}

void sb_plot_format(char *buf, size_t n, double v, int sig)
{
    if (n == 0) return;
    if (!isfinite(v)) {
        snprintf(buf, n, "%s", isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");
        return;
    }
    if (sig < 1) sig = 1;
    if (sig > TICK_DECIMALS_MAX) sig = TICK_DECIMALS_MAX;
    if (v == 0.0) {
        snprintf(buf, n, "0");
        return;
    }
    /* the exponent of v rounded to sig digits (9.96 at 2 digits is 1.0e+01: "10") */
    char e_form[48];
    snprintf(e_form, sizeof e_form, "%.*e", sig - 1, v);
    const char *ep = strchr(e_form, 'e');
    int e = ep ? atoi(ep + 1) : 0, d = sig - 1 - e;
    if (d < 0) d = 0;
    if (d > 2 * TICK_DECIMALS_MAX) d = 2 * TICK_DECIMALS_MAX;
    snprintf(buf, n, "%.*f", d, v);
}

/* What the labelling callback needs: the axes' steps and the labels drawn (for <desc>). */
typedef struct tick_ctx {
    double step[2];
    char text[2][1024];
} tick_ctx;

static void tick_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data)
{
    tick_ctx *c = data;
    int k = axis == PL_Y_AXIS ? 1 : 0;
    sb_plot_tick_text(value, c->step[k], label, (size_t)length);
    size_t l = strlen(c->text[k]);
    if (l + 2 < sizeof c->text[k])
        snprintf(c->text[k] + l, sizeof c->text[k] - l, "%s%s", l ? ", " : "", label);
}

/* opt without its grid ('g', drawn apart in light grey) and with 'o' (the labels of
 * tick_label) where it asks for numeric labels ('n' or 'm'), into buf (n > 1 bytes). */
static void custom_opt(const char *opt, char *buf, size_t n)
{
    size_t k = 0;
    int labels = 0;
    for (; *opt && k + 2 < n; opt++) {
        if (*opt == 'g' || *opt == 'o') continue;
        labels |= *opt == 'n' || *opt == 'm';
        buf[k++] = *opt;
    }
    if (labels) buf[k++] = 'o';
    buf[k] = '\0';
}

void sb_fig_box(sb_fig *f, const char *xopt, const char *yopt)
{
    PLFLT x0, x1, y0, y1;
    plgvpw(&x0, &x1, &y0, &y1);
    tick_ctx c;
    memset(&c, 0, sizeof c);
    c.step[0] = sb_plot_tick_step(fabs(x1 - x0));
    c.step[1] = sb_plot_tick_step(fabs(y1 - y0));
    double xt = c.step[0], yt = c.step[1];
    pllsty(1);
    if (strchr(xopt, 'g') || strchr(yopt, 'g')) {
        plcol0(SB_COL_LIGHT);
        plwidth(0.5);
        plbox(strchr(xopt, 'g') ? "g" : "", xt, 0, strchr(yopt, 'g') ? "g" : "", yt, 0);
    }
    plcol0(SB_COL_FG);
    plwidth(1.0);
    char xo[32], yo[32];
    custom_opt(xopt, xo, sizeof xo);
    custom_opt(yopt, yo, sizeof yo);
    plslabelfunc(tick_label, &c);
    plbox(xo, xt, 0, yo, yt, 0);
    plslabelfunc(NULL, NULL);
    char note[1100];
    for (int k = 0; k < 2; k++)
        if (c.text[k][0]) {
            snprintf(note, sizeof note, "%c ticks: %s", k ? 'y' : 'x', c.text[k]);
            sb_fig_note(f, note);
        }
}

void sb_fig_axes(sb_fig *f)
{
    sb_fig_box(f, "gbcnst", "gbcnstv");
}

void sb_plot_pad(double *lo, double *hi, double frac)
{
    if (!isfinite(*lo) || !isfinite(*hi)) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    double span = *hi - *lo;
    if (span <= 0.0) {
        double m = fabs(*hi) > 0.0 ? 0.1 * fabs(*hi) : 1.0;
        *lo -= m;
        *hi += m;
        return;
    }
    *lo -= frac * span;
    *hi += frac * span;
}

void sb_legend_init(sb_legend *lg)
{
    memset(lg, 0, sizeof *lg);
}

static int legend_add(sb_legend *lg, const char *text, int opt)
{
    if (lg->n >= SB_LEGEND_MAX) return -1;
    int i = lg->n++;
    lg->opt[i] = opt;
    snprintf(lg->text[i], sizeof lg->text[i], "%s", text);
    lg->line_colour[i] = SB_COL_FG;
    lg->line_style[i] = 1;
    lg->line_width[i] = 1.0;
    lg->sym_colour[i] = SB_COL_FG;
    lg->sym_number[i] = 3;
    lg->sym_scale[i] = 1.0;
    lg->symbol[i] = "";
    lg->box_colour[i] = SB_COL_BG;
    return i;
}

void sb_legend_line(sb_legend *lg, const char *text, int colour, int style, double width)
{
    int i = legend_add(lg, text, PL_LEGEND_LINE);
    if (i < 0) return;
    lg->line_colour[i] = colour;
    lg->line_style[i] = style;
    lg->line_width[i] = width;
}

void sb_legend_symbol(sb_legend *lg, const char *text, int colour, const char *symbol, double scale)
{
    int i = legend_add(lg, text, PL_LEGEND_SYMBOL);
    if (i < 0) return;
    lg->sym_colour[i] = colour;
    lg->symbol[i] = symbol;
    lg->sym_scale[i] = scale;
    lg->sym_number[i] = 1;
}

void sb_legend_box(sb_legend *lg, const char *text, int colour)
{
    int i = legend_add(lg, text, PL_LEGEND_COLOR_BOX);
    if (i < 0) return;
    lg->box_colour[i] = colour;
}

void sb_legend_line_symbol(sb_legend *lg, const char *text, int colour, int style, double width,
                           const char *symbol, double scale)
{
    int i = legend_add(lg, text, PL_LEGEND_LINE | PL_LEGEND_SYMBOL);
    if (i < 0) return;
    lg->line_colour[i] = colour;
    lg->line_style[i] = style;
    lg->line_width[i] = width;
    lg->sym_colour[i] = colour;
    lg->symbol[i] = symbol;
    lg->sym_scale[i] = scale;
    lg->sym_number[i] = 1;
}

void sb_legend_text(sb_legend *lg, const char *text)
{
    legend_add(lg, text, PL_LEGEND_NONE);
}

/* Legend width in mm at the current character height. */
static double legend_width_mm(const sb_legend *lg)
{
    PLFLT def, ht;
    plgchr(&def, &ht);
    size_t maxc = 0;
    for (int i = 0; i < lg->n; i++) {
        size_t c = 0;
        for (const unsigned char *p = (const unsigned char *)lg->text[i]; *p; p++)
            if ((*p & 0xC0) != 0x80) c++; /* count UTF-8 code points */
        if (c > maxc) maxc = c;
    }
    (void)ht;
    double chw = CHAR_WIDTH_PER_HEIGHT * def * LEGEND_TEXT_SCALE;
    return LEGEND_SAMPLE_MM + chw * (4.5 + (double)maxc);
}

double sb_legend_width_frac(const sb_legend *lg)
{
    if (!lg || lg->n == 0) return 0.0;
    PLFLT x0, x1, y0, y1;
    plgspa(&x0, &x1, &y0, &y1);
    double w = x1 - x0;
    return w > 0.0 ? legend_width_mm(lg) / w : 0.25;
}

void sb_fig_viewport(const sb_legend *lg, double left, double bottom, double top)
{
    double right = 0.97 - sb_legend_width_frac(lg) - (lg && lg->n ? 0.015 : 0.0);
    if (right < left + 0.3) right = left + 0.3;
    plvpor(left, right, bottom, top);
}

void sb_legend_draw_at(sb_fig *f, const sb_legend *lg, int position, double x, double y,
                       int ncolumn)
{
    if (lg->n == 0) return;
    const char *text[SB_LEGEND_MAX];
    char esc[SB_LEGEND_MAX][SB_LEGEND_TEXT + 16];
    PLINT text_colours[SB_LEGEND_MAX], box_patterns[SB_LEGEND_MAX];
    PLFLT box_scales[SB_LEGEND_MAX], box_widths[SB_LEGEND_MAX];
    PLINT opt[SB_LEGEND_MAX], lcol[SB_LEGEND_MAX], lsty[SB_LEGEND_MAX], scol[SB_LEGEND_MAX],
        snum[SB_LEGEND_MAX], bcol[SB_LEGEND_MAX];
    PLFLT lw[SB_LEGEND_MAX], ssc[SB_LEGEND_MAX];
    for (int i = 0; i < lg->n; i++) {
        sb_plot_escape(esc[i], sizeof esc[i], lg->text[i]);
        text[i] = esc[i];
        text_colours[i] = SB_COL_FG;
        box_patterns[i] = 0;
        box_scales[i] = 0.8;
        box_widths[i] = 1.0;
        opt[i] = lg->opt[i];
        lcol[i] = lg->line_colour[i];
        lsty[i] = lg->line_style[i];
        lw[i] = lg->line_width[i];
        scol[i] = lg->sym_colour[i];
        snum[i] = lg->sym_number[i];
        ssc[i] = lg->sym_scale[i];
        bcol[i] = lg->box_colour[i];
        sb_fig_note(f, lg->text[i]);
    }
    PLFLT vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    double vp_mm = (vx1 - vx0) * (sx1 - sx0);
    double sample = vp_mm > 0.0 ? LEGEND_SAMPLE_MM / vp_mm : 0.1;
    PLFLT w, h;
    pllsty(1);
    plwidth(1.0);
    int nrow = ncolumn > 1 ? (lg->n + ncolumn - 1) / ncolumn : 0;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, x, y, sample,
             SB_COL_BG, SB_COL_FG, 1, nrow, ncolumn > 1 ? ncolumn : 0, lg->n, opt, 1.0,
             LEGEND_TEXT_SCALE, LEGEND_SPACING, 0.0, text_colours, text, bcol, box_patterns,
             box_scales, box_widths, lcol, lsty, lw, scol, ssc, snum,
             (const char *const *)lg->symbol);
}

#define LEGEND_DROP_CHARS 4.5 /* legend top below the axis, character heights */

void sb_legend_draw_below(sb_fig *f, const sb_legend *lg, int ncolumn)
{
    PLFLT def, ht, vx0, vx1, vy0, vy1, sx0, sx1, sy0, sy1;
    plgchr(&def, &ht);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    double vp_h = (vy1 - vy0) * (sy1 - sy0);
    sb_legend_draw_at(f, lg, PL_POSITION_BOTTOM | PL_POSITION_OUTSIDE, 0.0,
                      vp_h > 0.0 ? LEGEND_DROP_CHARS * ht / vp_h : 0.2, ncolumn);
}

void sb_legend_draw(sb_fig *f, const sb_legend *lg)
{
    sb_legend_draw_at(f, lg, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.015, 0.0, 1);
}

double sb_legend_height_frac(const sb_legend *lg, int ncolumn)
{
    if (!lg || lg->n == 0) return 0.0;
    PLFLT def, ht, x0, x1, y0, y1;
    plgchr(&def, &ht);
    plgspa(&x0, &x1, &y0, &y1);
    int nrow = ncolumn > 1 ? (lg->n + ncolumn - 1) / ncolumn : lg->n;
    double chh = def * LEGEND_TEXT_SCALE;
    return (y1 - y0) > 0.0 ? (LEGEND_SPACING * nrow + 1.0) * chh / (y1 - y0) : 0.3;
}

/* ---- checked figure files ----
 * PLplot's cairo driver does not report a failed write (and writes the PNG after the stream
 * ends), so it never writes onto the disk: it renders into a memory file (memfd, reached
 * through /proc/self/fd), whose bytes are then checked whole (a PNG ending in its IEND chunk,
 * an SVG ending in </svg>) and written with write(2) and fsync, every failure named. Without
 * a memory file it renders into the temporary, checked the same way. */

#define MFD_CLOEXEC_FLAG 1u /* MFD_CLOEXEC of linux/memfd.h */
#define FIGURE_MAX (256L * 1024 * 1024)

/* A memory file for PLplot to render into, its /proc path in path; -1 without one. */
static int memory_target(char *path, size_t len)
{
#ifdef SYS_memfd_create
    int fd = (int)syscall(SYS_memfd_create, "sabot-figure", MFD_CLOEXEC_FLAG);
    if (fd < 0) return -1;
    snprintf(path, len, "/proc/self/fd/%d", fd);
    if (access(path, W_OK) != 0) {
        close(fd);
        return -1;
    }
    return fd;
#else
    (void)path;
    (void)len;
    return -1;
#endif
}

/* The bytes of a rendered figure: the memory file mapped (no copy), or the temporary read. */
typedef struct figure_bytes {
    char *b;
    size_t n;
    int mapped;
} figure_bytes;

/* 0, or -1 (errno; EFBIG above FIGURE_MAX). */
static int figure_load(figure_bytes *f, int fd, int map)
{
    struct stat st;
    memset(f, 0, sizeof *f);
    if (fstat(fd, &st) != 0) return -1;
    if (st.st_size < 0 || st.st_size > FIGURE_MAX) {
        errno = EFBIG;
        return -1;
    }
    f->n = (size_t)st.st_size;
    if (f->n == 0) return 0;
    if (map) {
        void *m = mmap(NULL, f->n, PROT_READ, MAP_PRIVATE, fd, 0);
        if (m == MAP_FAILED) return -1;
        f->b = m;
        f->mapped = 1;
        return 0;
    }
    f->b = malloc(f->n);
    size_t k = 0;
    while (f->b && k < f->n) {
        ssize_t r = pread(fd, f->b + k, f->n - k, (off_t)k);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        k += (size_t)r;
    }
    if (f->b && k == f->n) return 0;
    free(f->b);
    f->b = NULL;
    if (!errno) errno = EIO;
    return -1;
}

static void figure_free(figure_bytes *f)
{
    if (f->mapped)
        munmap(f->b, f->n);
    else
        free(f->b);
    memset(f, 0, sizeof *f);
}

/* The first occurrence of the text s in the n bytes at b (which need not end in NUL). */
static const char *find(const char *b, size_t n, const char *s)
{
    size_t k = strlen(s);
    for (size_t i = 0; i + k <= n; i++)
        if (b[i] == s[0] && !memcmp(b + i, s, k)) return b + i;
    return NULL;
}

/* NULL when the figure's bytes are a whole file of its format, else what is wrong. */
static const char *incomplete(const char *b, size_t n, int png)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    if (n == 0) return "the figure is empty";
    if (png) {
        if (n < sizeof sig + sizeof iend || memcmp(b, sig, sizeof sig))
            return "not a whole PNG (no signature)";
        if (memcmp(b + n - sizeof iend, iend, sizeof iend))
            return "not a whole PNG (it does not end in the IEND chunk)";
        return NULL;
    }
    if (!find(b, n < 4096 ? n : 4096, "<svg")) return "not an SVG (no <svg> element)";
    while (n > 0 && (b[n - 1] == '\n' || b[n - 1] == ' ' || b[n - 1] == '\r'))
        n--;
    if (n < 6 || memcmp(b + n - 6, "</svg>", 6))
        return "not a whole SVG (it does not end in </svg>)";
    return NULL;
}

/* The <title> and <desc> of the figure (NULL without memory). */
static char *svg_metadata(const sb_fig *fig, size_t *len)
{
    char *out = NULL;
    FILE *f = open_memstream(&out, len);
    if (!f) return NULL;
    fputs("\n<title>", f);
    sb_xml_text(f, fig->title);
    fputs("</title>\n<desc>", f);
    sb_xml_text(f, fig->meta);
    fputs("</desc>", f);
    int bad = ferror(f) != 0;
    if (fclose(f) != 0 || bad) {
        free(out);
        return NULL;
    }
    return out;
}

/* The figure just rendered (into the memory file mfd, or the temporary tmp when mfd < 0)
 * checked and written to tmp with write(2) and fsync (an SVG with its <title> and <desc> after
 * the opening <svg ...> tag); messages name the final file fin. */
static int finish_figure(int mfd, const char *tmp, const char *fin, int png, const sb_fig *fig,
                         char *err, size_t errlen)
{
    errno = 0;
    int rfd = mfd >= 0 ? mfd : open(tmp, O_RDONLY | O_CLOEXEC);
    figure_bytes f;
    int rc = rfd >= 0 ? figure_load(&f, rfd, mfd >= 0) : -1;
    int e = errno;
    if (rfd >= 0 && rfd != mfd) close(rfd);
    if (rc != 0)
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot read back the figure: %s", fin,
                       strerror(e ? e : EIO));
    const char *bad = incomplete(f.b, f.n, png);
    if (bad) {
        size_t n = f.n;
        figure_free(&f);
        return sb_fail(err, errlen, SB_ERR_IO,
                       "%s: cannot write: %s, %zu bytes (PLplot's cairo driver reports no write "
                       "error)",
                       fin, bad, n);
    }
    size_t head = f.n, mlen = 0;
    char *meta = NULL;
    if (!png) {
        const char *tag = find(f.b, f.n, "<svg"); /* there: incomplete() looked */
        const char *close_tag = tag ? memchr(tag, '>', f.n - (size_t)(tag - f.b)) : NULL;
        head = close_tag ? (size_t)(close_tag + 1 - f.b) : 0;
        if (!(meta = svg_metadata(fig, &mlen))) {
            figure_free(&f);
            return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", fin);
        }
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    e = fd < 0 ? errno : 0;
    if (fd >= 0 && (sb_write_all(fd, f.b, head) != 0 || sb_write_all(fd, meta, mlen) != 0 ||
                    sb_write_all(fd, f.b + head, f.n - head) != 0 || fsync(fd) != 0))
        e = errno ? errno : EIO;
    if (fd >= 0 && close(fd) != 0 && !e) e = errno;
    figure_free(&f);
    free(meta);
    if (e) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write: %s", fin, strerror(e));
    return SB_OK;
}

#define DEVICES_MAX 128

/* PLplot has the device: without it plinit() asks for another on standard input and exits. */
static int have_device(const char *device)
{
    static PLCHAR_VECTOR menu[DEVICES_MAX], names[DEVICES_MAX];
    PLCHAR_VECTOR *m = menu, *d = names;
    int n = DEVICES_MAX;
    plgDevs(&m, &d, &n);
    for (int i = 0; i < n && i < DEVICES_MAX; i++)
        if (d[i] && !strcmp(d[i], device)) return 1;
    return 0;
}

int sb_figset_render(sb_figset *s, const char *name, int width, int height, sb_fig_draw_fn draw,
                     void *ctx, char *err, size_t errlen)
{
    static const struct {
        int flag;
        const char *ext, *device;
    } fmts[] = {{SB_PLOT_SVG, "svg", "svgcairo"}, {SB_PLOT_PNG, "png", "pngcairo"}};
    for (size_t k = 0; k < sizeof fmts / sizeof fmts[0]; k++) {
        if (!(s->formats & fmts[k].flag)) continue;
        if (s->n >= SB_FIGSET_MAX)
            return sb_fail(err, errlen, SB_ERR_IO, "too many figures in one set");
        if (!have_device(fmts[k].device))
            return sb_fail(err, errlen, SB_ERR_IO,
                           "PLplot has no %s driver (allowed: PLplot's cairo drivers, package "
                           "plplot-driver-cairo; PLPLOT_DRV_DIR, when set, must name their folder)",
                           fmts[k].device);
        char base[SB_PATH_MAX], fin[SB_PATH_MAX + 8], tmp[SB_PATH_MAX + 32];
        snprintf(base, sizeof base, "%s.%s", name, fmts[k].ext);
        sb_path_join(fin, sizeof fin, s->out_dir, base);
        if (strlen(fin) + 1 >= SB_PATH_MAX)
            return sb_fail(err, errlen, SB_ERR_IO, "%s/%s: path too long", s->out_dir, base);
        snprintf(tmp, sizeof tmp, "%s.tmp.%ld", fin, (long)getpid());
        memcpy(s->final[s->n], fin, strlen(fin) + 1);
        memcpy(s->tmp[s->n], tmp, strlen(tmp) + 1);
        /* PLplot exits the process when it cannot open its output: check first. */
        FILE *probe = fopen(tmp, "wb");
        if (!probe)
            return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write: %s", fin, strerror(errno));
        fclose(probe);
        s->n++;

        sb_fig fig;
        memset(&fig, 0, sizeof fig);
        fig.width = width;
        fig.height = height;
        PLINT prev, strm;
        plgstrm(&prev);
        plmkstrm(&strm);
        plsdev(fmts[k].device);
        char target[64];
        int mfd = memory_target(target, sizeof target);
        plsfnam(mfd >= 0 ? target : tmp);
        plspage(0.0, 0.0, width, height, 0, 0);
        set_colours();
        plinit();
        set_colours();
        sb_fig_char(1.0);
        pladv(0);
        draw(&fig, ctx);
        plend1();
        plsstrm(prev);
        int st = finish_figure(mfd, tmp, fin, fmts[k].flag == SB_PLOT_PNG, &fig, err, errlen);
        if (mfd >= 0) close(mfd);
        if (st != SB_OK) return st;
    }
    return SB_OK;
}
