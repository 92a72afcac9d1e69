/* report_impl.h: what the files of the report (report.h) share: the page being written, its
 * HTML pieces (report_html.c), the quantities in engineering units (report_units.c), the
 * figures (report_figs.c) and the sections of each folder kind (report_study.c,
 * report_robust.c, report_run.c, report_campaign.c). Depends on report.h, plot.h, design.h,
 * core/fsutil.h and jansson. Internal to the report module. */
#ifndef SB_REPORT_IMPL_H
#define SB_REPORT_IMPL_H

#include <jansson.h>
#include <stdio.h>

#include "core/fsutil.h"
#include "sabot/design.h"
#include "sabot/report.h"

/* The page being written. */
typedef struct sbi_rep {
    FILE *f;                      /* the page (a memory stream) */
    const sb_report_options *opt; /* never NULL */
    char tmp[SB_PATH_MAX];        /* temporary folder of drawn figures, "" until made */
    int ndrawn;                   /* its subfolders */
    int nfig;                     /* figures placed */
    int in_campaign;              /* a campaign's study: its baseline is drawn once above */
    char err[2048];               /* the first failure */
} sbi_rep;

/* ---- report_html.c: HTML text ---- */

/* s with & < > " ' escaped. */
void sbi_h_text(FILE *f, const char *s);
/* A number as the tables show it: 4 significant digits, an exponent as "x 10^N" (superscript),
 * "—" for a value that is not finite. */
void sbi_h_num(FILE *f, double v);
/* Opens <table id="ID"> with a caption (escaped; NULL: none) and the head row: heads[i], the
 * columns from num_from on right-aligned (numbers). */
void sbi_h_table(FILE *f, const char *id, const char *caption, const char *const *heads, int nheads,
                 int num_from);
void sbi_h_table_end(FILE *f);
/* A cell: text (escaped), a number, or a quantity's display value of the SI value si. */
void sbi_h_td(FILE *f, const char *text);
void sbi_h_td_num(FILE *f, double v);
/* A heading <hN id="ID">TEXT</hN> (id NULL: none). */
void sbi_h_heading(FILE *f, int level, const char *id, const char *text);
/* <p class="note">TEXT</p> */
void sbi_h_note(FILE *f, const char *text);
/* Base64 of n bytes. */
void sbi_h_base64(FILE *f, const unsigned char *p, size_t n);
/* A name made safe for an id attribute: letters, digits, '-' and '_' kept, the rest '-'. */
void sbi_h_id(char *dst, size_t n, const char *prefix, const char *name);

/* ---- report_units.c: a quantity in the unit a design review reads it in ---- */

typedef struct sbi_qty {
    char label[192]; /* "contact time", "geometry.scoop.radius" */
    char unit[24];   /* "ms", "" dimensionless */
    double factor;   /* display value = SI (file) value * factor */
} sbi_qty;

/* A metric (contact_time_s, peak_contact_force_N@contact, dart_impulse_Ns.p95), a constraint
 * (petal_mass_min_kg) or a design key (geometry.scoop.radius_mm: file units) by its name. */
void sbi_qty_of(const char *name, sbi_qty *q);
/* "LABEL [UNIT]" (no brackets when dimensionless). */
void sbi_qty_head(const sbi_qty *q, char *buf, size_t n);

/* ---- report_figs.c: figures ---- */

/* A figure file (SVG or PNG) inline as a data: URI in a <figure id="ID"> with its caption (the
 * SVG's <title>, else the file name) and its alt text (title and <desc>). A file that cannot be
 * read is named on the page instead. */
void sbi_rep_figure(sbi_rep *r, const char *path, const char *id);
/* The figures of folder dir, in the order of a review (trajectory, optimisation, front,
 * uncertainty figures, then the rest by name), ids "PREFIX-fig-NAME": every NAME.svg, and
 * NAME.png when there is no NAME.svg (or the drawn set has one). drawn: a folder of figures
 * drawn for dir (NULL: none), whose SVGs are placed unless dir has one of the same name.
 * Returns the number placed. */
int sbi_rep_figures(sbi_rep *r, const char *dir, const char *drawn, const char *prefix);
/* The figures of a study or run folder under a heading "Figures" (id PREFIX-figures, figure ids
 * PREFIX-fig-NAME): those of the folder, and, when the folder lacks the figure probe (such as
 * "convergence.svg": the folder of a campaign's study holds figures only where `sabot plot`
 * drew them), the kind's figures drawn by draw (plot.h's signature) into a scratch folder. A
 * drawing that fails is named on the page with its reason. */
typedef int (*sbi_draw_fn)(const char *dir, const char *out_dir, int formats, char *err,
                           size_t errlen);
void sbi_rep_kind_figures(sbi_rep *r, const char *dir, const char *probe, sbi_draw_fn draw,
                          const char *prefix, int level);
/* A new empty subfolder of the temporary folder (made on first use) into sub; SB_OK or
 * SB_ERR_IO in r->err. */
int sbi_rep_scratch(sbi_rep *r, char *sub, size_t n);
/* Removes the temporary folder and everything in it. */
void sbi_rep_scratch_free(sbi_rep *r);
/* The design drawing(s) of design file path: drawn (sb_plot_design) into a scratch folder and
 * placed, ids "PREFIX-fig-...", with what the drawing is ("best design", "baseline") before
 * the caption. A file that cannot be loaded or drawn is named on the page with the reason. */
void sbi_rep_design(sbi_rep *r, const char *path, const char *what, const char *prefix);

/* ---- the sections ---- */

/* An optimize, parameter or pareto study's folder (summary sum). name: its heading; prefix:
 * its ids; level: its heading level. */
int sbi_rep_study(sbi_rep *r, const char *dir, json_t *sum, const char *prefix, int level);
/* An uncertainty study's folder. */
int sbi_rep_uncertainty(sbi_rep *r, const char *dir, json_t *sum, const char *prefix, int level);
/* A run's folder. */
int sbi_rep_run(sbi_rep *r, const char *dir, json_t *sum);
/* A campaign's folder: its table and every study. */
int sbi_rep_campaign(sbi_rep *r, const char *dir);
/* The model's settings of design file path (flight, model and run keys) as a table id ID. */
void sbi_rep_settings(sbi_rep *r, const char *path, const char *id);
/* A design file named by a summary (base_design, design_file): the path as written, or else
 * relative to dir's parent folders (a campaign run from another folder). Into buf; 0 when
 * found, -1 when not (buf then the path as written). */
int sbi_rep_find_file(const char *dir, const char *path, char *buf, size_t n);

/* A JSON number (NaN when absent, null or not a number). */
double sbi_jnum(const json_t *o, const char *key);
/* A JSON string ("" when absent or not a string). */
const char *sbi_jstr(const json_t *o, const char *key);

#endif
