/* report_figs.c: the report's figures (report_impl.h): a figure file inline as a data: URI
 * with its caption, a folder's figures in the order of a review, the scratch folder the figures
 * a folder lacks are drawn into, and design drawings. Depends on report_impl.h, plot.h (the
 * drawings), design.h, core/fsutil.h (the capped reader). */
#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "report/report_impl.h"
#include "sabot/plot.h"

/* The largest figure file placed on the page. */
#define FIG_MAX_BYTES (32L * 1024 * 1024)
#define MAX_FIGS 256

/* The order of a review: the figures a command writes, in the order its docs list them. */
static const char *const order[] = {
    "design",
    "launch",
    "cg_displacement",
    "pitch",
    "heel_clearance",
    "axial_velocity",
    "regime",
    "convergence",
    "variables",
    "pareto",
    "impulse_histogram",
    "contact_time_histogram",
    "impulse_polar",
    "sobol_indices",
    "discard",
};

static int rank_of(const char *stem)
{
    int n = (int)(sizeof order / sizeof order[0]);
    for (int i = 0; i < n; i++)
        if (!strcmp(stem, order[i])) return i;
    return n;
}

/* The text of the first <tag>...</tag> of an SVG's head into buf, as the SVG holds it (XML
 * entities are HTML entities too) with '"' escaped for an attribute. "" when there is none. */
static void svg_text(const char *svg, size_t len, const char *tag, char *buf, size_t n)
{
    buf[0] = '\0';
    char open[32], close[32];
    snprintf(open, sizeof open, "<%s>", tag);
    snprintf(close, sizeof close, "</%s>", tag);
    size_t head = len < 8192 ? len : 8192;
    char *h = malloc(head + 1);
    if (!h) return;
    memcpy(h, svg, head);
    h[head] = '\0';
    const char *a = strstr(h, open), *b = a ? strstr(a, close) : NULL;
    size_t k = 0;
    if (a && b)
        for (const char *p = a + strlen(open); p < b && k + 7 < n; p++) {
            if (*p == '"') {
                memcpy(buf + k, "&quot;", 6);
                k += 6;
            } else if (*p != '<' && *p != '>') {
                buf[k++] = *p;
            }
        }
    buf[k] = '\0';
    free(h);
}

static int has_ext(const char *name, const char *ext)
{
    size_t n = strlen(name), k = strlen(ext);
    return n > k && !strcmp(name + n - k, ext);
}

/* A figure file placed as <figure>; what (NULL: none) goes before its caption. */
static void place(sbi_rep *r, const char *path, const char *id, const char *what)
{
    FILE *f = r->f;
    char err[1024] = "";
    size_t len = 0;
    char *data = sb_read_file(path, FIG_MAX_BYTES, &len, err, sizeof err);
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    if (!data) {
        fputs("<p class=\"missing\">Figure not shown: ", f);
        sbi_h_text(f, err);
        fputs("</p>\n", f);
        return;
    }
    int svg = has_ext(path, ".svg");
    char title[1024] = "", desc[4096] = "";
    if (svg) {
        svg_text(data, len, "title", title, sizeof title);
        svg_text(data, len, "desc", desc, sizeof desc);
    }
    fputs("<figure id=\"", f);
    sbi_h_text(f, id);
    fprintf(f, "\"><img src=\"data:image/%s;base64,", svg ? "svg+xml" : "png");
    sbi_h_base64(f, (const unsigned char *)data, len);
    fputs("\" alt=\"", f);
    if (title[0])
        fprintf(f, "%s%s%s", title, desc[0] ? ": " : "", desc);
    else
        sbi_h_text(f, base);
    fputs("\"><figcaption>", f);
    if (what) {
        fputs("<strong>", f);
        sbi_h_text(f, what);
        fputs(".</strong> ", f);
    }
    if (title[0])
        fputs(title, f);
    else
        sbi_h_text(f, base);
    fputs(" <span class=\"file\">", f);
    sbi_h_text(f, base);
    fputs("</span></figcaption></figure>\n", f);
    free(data);
    r->nfig++;
}

void sbi_rep_figure(sbi_rep *r, const char *path, const char *id)
{
    place(r, path, id, NULL);
}

typedef struct fig_entry {
    char stem[256];
    char path[SB_PATH_MAX];
    int svg;
} fig_entry;

static int cmp_fig(const void *a, const void *b)
{
    const fig_entry *x = a, *y = b;
    int rx = rank_of(x->stem), ry = rank_of(y->stem);
    return rx != ry ? rx - ry : strcmp(x->stem, y->stem);
}

/* Adds dir's figures to list: SVGs, and PNGs when png != 0; an SVG replaces a PNG of the same
 * stem, a figure already listed from an earlier folder stays. */
static void collect(const char *dir, int png, fig_entry *list, int *n)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        const char *name = e->d_name;
        int svg = has_ext(name, ".svg");
        if (name[0] == '.' || (!svg && !(png && has_ext(name, ".png")))) continue;
        char stem[256];
        snprintf(stem, sizeof stem, "%.*s", (int)(strlen(name) - 4), name);
        int at = -1;
        for (int i = 0; i < *n; i++)
            if (!strcmp(list[i].stem, stem)) at = i;
        if (at >= 0 && (list[at].svg || !svg)) continue;
        char path[SB_PATH_MAX];
        if (sb_path_join(path, sizeof path, dir, name) != SB_OK) continue;
        if (at < 0) {
            if (*n >= MAX_FIGS) continue;
            at = (*n)++;
        }
        fig_entry *fe = &list[at];
        snprintf(fe->stem, sizeof fe->stem, "%s", stem);
        memcpy(fe->path, path, sizeof fe->path);
        fe->svg = svg;
    }
    closedir(d);
}

int sbi_rep_figures(sbi_rep *r, const char *dir, const char *drawn, const char *prefix)
{
    fig_entry *list = calloc(MAX_FIGS, sizeof *list);
    if (!list) return 0;
    int n = 0;
    collect(dir, 0, list, &n);
    if (drawn) collect(drawn, 0, list, &n);
    collect(dir, 1, list, &n);
    qsort(list, (size_t)n, sizeof *list, cmp_fig);
    for (int i = 0; i < n; i++) {
        char id[320];
        sbi_h_id(id, sizeof id, prefix, list[i].stem);
        place(r, list[i].path, id, NULL);
    }
    free(list);
    return n;
}

void sbi_rep_kind_figures(sbi_rep *r, const char *dir, const char *probe, sbi_draw_fn draw,
                          const char *prefix, int level)
{
    char path[SB_PATH_MAX], sub[SB_PATH_MAX] = "", err[2048] = "";
    const char *drawn = NULL;
    if (sb_path_join(path, sizeof path, dir, probe) == SB_OK && !sb_path_exists(path)) {
        if (sbi_rep_scratch(r, sub, sizeof sub) != SB_OK)
            snprintf(err, sizeof err, "%s", r->err);
        else if (draw(dir, sub, SB_PLOT_SVG, err, sizeof err) == SB_OK)
            drawn = sub;
    }
    char id[256];
    sbi_h_id(id, sizeof id, prefix, "figures");
    sbi_h_heading(r->f, level, id, "Figures");
    if (err[0]) {
        fputs("<p class=\"missing\">Figures not drawn: ", r->f);
        sbi_h_text(r->f, err);
        fputs("</p>\n", r->f);
    }
    sbi_h_id(id, sizeof id, prefix, "fig");
    fputs("<div class=\"figrow\">\n", r->f);
    sbi_rep_figures(r, dir, drawn, id);
    fputs("</div>\n", r->f);
}

int sbi_rep_scratch(sbi_rep *r, char *sub, size_t n)
{
    if (!r->tmp[0]) {
        const char *t = getenv("TMPDIR");
        if (!t || !t[0]) t = "/tmp";
        if (snprintf(r->tmp, sizeof r->tmp, "%s/sabot-report.XXXXXX", t) >= (int)sizeof r->tmp ||
            !mkdtemp(r->tmp)) {
            int e = errno;
            r->tmp[0] = '\0';
            return sb_fail(r->err, sizeof r->err, SB_ERR_IO,
                           "%s: cannot make a temporary folder for the figures: %s", t,
                           strerror(e));
        }
    }
    if (snprintf(sub, n, "%s/d%d", r->tmp, r->ndrawn++) >= (int)n || mkdir(sub, 0700) != 0)
        return sb_fail(r->err, sizeof r->err, SB_ERR_IO, "%s: cannot make it: %s", sub,
                       strerror(errno));
    return SB_OK;
}

/* Removes the files of folder dir and dir (the scratch folders hold files only). */
static void remove_flat(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            char p[SB_PATH_MAX];
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
                sb_path_join(p, sizeof p, dir, e->d_name) == SB_OK)
                unlink(p);
        }
        closedir(d);
    }
    rmdir(dir);
}

void sbi_rep_scratch_free(sbi_rep *r)
{
    if (!r->tmp[0]) return;
    for (int i = 0; i < r->ndrawn; i++) {
        char sub[SB_PATH_MAX + 16];
        snprintf(sub, sizeof sub, "%s/d%d", r->tmp, i);
        remove_flat(sub);
    }
    rmdir(r->tmp);
    r->tmp[0] = '\0';
    r->ndrawn = 0;
}

void sbi_rep_design(sbi_rep *r, const char *path, const char *what, const char *prefix)
{
    char err[2048] = "", sub[SB_PATH_MAX];
    sb_design *d = malloc(sizeof *d);
    int st = d ? sb_design_load(path, d, err, sizeof err)
               : sb_fail(err, sizeof err, SB_ERR_NOMEM, "out of memory");
    if (st == SB_OK && (st = sbi_rep_scratch(r, sub, sizeof sub)) != SB_OK)
        snprintf(err, sizeof err, "%s", r->err);
    if (st == SB_OK) st = sb_plot_design(d, sub, SB_PLOT_SVG, err, sizeof err);
    free(d);
    if (st != SB_OK) {
        fputs("<p class=\"missing\">", r->f);
        sbi_h_text(r->f, what);
        fputs(": not drawn: ", r->f);
        sbi_h_text(r->f, err);
        fputs("</p>\n", r->f);
        return;
    }
    fig_entry *list = calloc(MAX_FIGS, sizeof *list);
    if (!list) return;
    int n = 0;
    collect(sub, 0, list, &n);
    qsort(list, (size_t)n, sizeof *list, cmp_fig);
    for (int i = 0; i < n; i++) {
        char id[320];
        sbi_h_id(id, sizeof id, prefix, list[i].stem);
        place(r, list[i].path, id, what);
    }
    free(list);
}

int sbi_rep_find_file(const char *dir, const char *path, char *buf, size_t n)
{
    snprintf(buf, n, "%s", path);
    struct stat st;
    if (!path[0]) return -1;
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) return 0;
    if (path[0] == '/') return -1;
    /* a relative path of a command run in a folder above dir (a campaign run from the
     * repository's root names objectives/../designs/x.yaml) */
    char up[SB_PATH_MAX], cand[SB_PATH_MAX];
    snprintf(up, sizeof up, "%s", dir);
    for (int depth = 0; depth < 8; depth++) {
        if (snprintf(cand, sizeof cand, "%s/%s", up, path) < (int)sizeof cand &&
            stat(cand, &st) == 0 && S_ISREG(st.st_mode)) {
            snprintf(buf, n, "%s", cand);
            return 0;
        }
        if (strlen(up) + 4 >= sizeof up) break;
        strcat(up, "/..");
    }
    return -1;
}
