/* compare.h: the design comparison table an engineer pastes into a report (`sabot compare`):
 * for each design the design variables of the studies among the files (one column per
 * variable: each design's own value), its mass properties, seated coefficients, contact and
 * separation metrics, and the state at a chosen downrange distance, as Markdown, CSV or JSON.
 * A design file beside a study's summary.json (a best.yaml, a front-NN.yaml) brings that
 * study's variables (its "best" keys).
 * Depends on kernel.h (sb_run, sb_compute_coeffs, sb_result_at_downrange) and design.h.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_COMPARE_H
#define SB_COMPARE_H

#include <stdio.h>
#include "design.h"
#include "kernel.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* SB_COMPARE_MD_COMPACT: Markdown with a few key columns (mass, contact time, separation
 * distance, max pitch, axial velocity lost, strength margin), short headers, names cut at 24
 * characters: at most 100 characters wide, for a slide. */
typedef enum {
    SB_COMPARE_MD = 0,
    SB_COMPARE_CSV = 1,
    SB_COMPARE_JSON = 2,
    SB_COMPARE_MD_COMPACT = 3
} sb_compare_format;

/* One design's row, SI units. */
#define SB_COMPARE_MAX_VARS 16

typedef struct sb_compare_row {
    char name[SB_NAME_MAX];
    char path[SB_PATH_MAX];
    sb_design design; /* as loaded: the values of every variable column */
    size_t nvars;     /* the variables of the study whose summary.json lies beside the file */
    char vars[SB_COMPARE_MAX_VARS][96];
    int ok; /* the run succeeded (else err says why; the row shows it) */
    char err[512];
    sb_massprops mp;
    int coeffs_ok;
    sb_coeffs co;
    double contact_time, contact_distance;
    int in_contact_at_end;
    int separation_reached;
    double separation_distance;
    double max_theta;    /* rad */
    double at_downrange; /* m, the requested distance */
    double at_clamped;   /* the distance actually used: min(requested, the run's end) */
    double z_disp_at;    /* m, CG radial displacement from the seated position at it */
    double theta_at;     /* rad */
    double vlost;        /* m/s, axial velocity lost at the end */
    double final_downrange;
    /* launch loads (kernel.h's sb_result.launch): launch_computed 0 when the design has no
     * launch section (the cells say "not computed") */
    int launch_computed;
    double strength_margin; /* >= 0: the petal holds */
    int strength_governing; /* 0 groove shear, 1 wall stress */
    double setback_g;       /* setback acceleration in g */
} sb_compare_row;

/* Loads and runs one design (its own run settings) and fills row. Returns SB_OK, or
 * SB_ERR_INPUT for a design file that does not load (err says why); a kernel failure is
 * recorded in the row (row->ok = 0) and returns SB_OK. */
SB_API int sb_compare_design(const char *path, double at_downrange, sb_compare_row *row, char *err,
                             size_t errlen);

/* Writes the table of n rows: a column per variable of any row (empty where the design has no
 * such section: no cavity, no ring, no petal mass set). Markdown: units in the header (those
 * units.h's sb_quantity_of gives: g, mm, ms, deg, m/s), columns aligned, notes on the
 * coefficient references and on values marked by a footnote sign. CSV: numbers or empty cells
 * in numeric columns, the units in the names, a separation_reached flag. JSON: SI keys. */
SB_API int sb_compare_write(const sb_compare_row *rows, size_t n, sb_compare_format fmt, FILE *f);

#ifdef __cplusplus
}
#endif

#endif
