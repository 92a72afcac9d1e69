/* report.h: one self-contained HTML page for a design review of a sabot output folder: the
 * --out folder of `sabot run`, `optimize`, `pareto`, `campaign` (every study, a parameter study
 * too) or `uncertainty`.
 * Depends on status.h and plot.h (the figures are the plot library's, as SVG); jansson and
 * PLplot inside. This is the top of the data flow: it reads what the commands wrote and never
 * calls the kernel.
 *
 * The page holds: a title with the design, study or campaign name and the dates of the results
 * and of the report; the program's version (sb_version) and the commit it was built from
 * (sb_report_commit); the design drawing(s) (sb_plot_design of the folder's best.yaml, its base
 * design, an uncertainty study's design, a run's --design file); the tables a review needs
 * (variables with their bounds and which are at a bound, constraints and which are active,
 * sensitivities, metrics in engineering units: ms, mm, g, deg, m/s, N s, MPa; a campaign's table
 * of studies; an uncertainty study's inputs, statistics, probabilities and Sobol indices); every
 * figure of the folder, and those the folder lacks drawn into a temporary folder, inline as
 * data: URIs (SVG, or PNG for a figure that exists only as PNG); the model's settings; and a fixed
 * section on what the model leaves out (docs/model.md s13). Raw tables (collapsed <details>)
 * keep the SI values of the files. No network: no external style sheet, script, font or image.
 *
 * Not thread-safe (PLplot keeps global state: plot.h). All functions return SB_OK,
 * SB_ERR_INPUT (a folder that is no sabot output, a file of it missing or malformed: the
 * message names the file and what is wrong; an output file refused), SB_ERR_IO (cannot write)
 * or SB_ERR_NOMEM.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_REPORT_H
#define SB_REPORT_H

#include <stddef.h>

#include "status.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a folder holds, told by its files (sb_report_kind_of). */
typedef enum {
    SB_REPORT_RUN = 1,         /* summary.json and trajectory.csv of `sabot run --out` */
    SB_REPORT_OPTIMIZE = 2,    /* summary.json "kind": "optimize" */
    SB_REPORT_PARAMETER = 3,   /* "kind": "parameter" (a campaign's parameter study) */
    SB_REPORT_PARETO = 4,      /* "kind": "pareto" */
    SB_REPORT_UNCERTAINTY = 5, /* summary.json with "uncertainty_file" and "statistics" */
    SB_REPORT_CAMPAIGN = 6     /* campaign.csv and journal.jsonl */
} sb_report_kind;

/* The kind of dir into *kind. SB_ERR_INPUT when dir is missing, not a folder, or holds none of
 * the above ("DIR: not a sabot output folder (...; allowed: ...)"), or its summary.json cannot
 * be parsed. */
SB_API int sb_report_kind_of(const char *dir, sb_report_kind *kind, char *err, size_t errlen);
/* "run", "optimize", "parameter", "pareto", "uncertainty", "campaign"; "?" otherwise. */
SB_API const char *sb_report_kind_name(sb_report_kind kind);

/* The commit the library was built from ("git describe --always --dirty" at build time), or
 * "unknown" (a build outside a git checkout). A string literal: not to be freed. */
SB_API const char *sb_report_commit(void);

typedef struct sb_report_options {
    /* A run folder's design file, drawn as its design (NULL: none; a run folder does not hold
     * its design, so its report then says how to add the drawing). Ignored for other kinds. */
    const char *design_file;
    /* What the page names as the program that made it ("sabot 0.1.0"); NULL: "sabot" and
     * sb_version(). */
    const char *program;
} sb_report_options;

/* The page for dir as a NUL-terminated malloc'd string in *html (the caller frees it), its
 * length in *len (may be NULL). opt may be NULL (the defaults above). Figures the folder lacks
 * are drawn into a temporary folder under $TMPDIR (or /tmp), removed before the return. A
 * figure that cannot be drawn is named on the page with the reason instead of failing the page;
 * a missing or malformed file the page needs fails it (SB_ERR_INPUT, the file named). */
SB_API int sb_report_html(const char *dir, const sb_report_options *opt, char **html, size_t *len,
                          char *err, size_t errlen);

/* Writes the page for dir to out_file (NULL: DIR/report.html). Refused (SB_ERR_INPUT, nothing
 * written): an out_file that exists unless force != 0, an out_file that is a folder, whose
 * folder does not exist, or whose name is not a plain file name ending in .html. The file is
 * never half-written: the page is written to a temporary beside it and renamed into place.
 * When the file's folder holds a sabot output set (DIR itself by default) the page joins that
 * set (output.h, SB_OUTPUT_ADD: the folder is locked while it is written, a folder another
 * sabot command holds is refused with its pid, files sabot did not write there need force), so
 * that the next command on the folder knows it for sabot's; --force of the command that wrote
 * the set then replaces it with the set. */
SB_API int sb_report_write(const char *dir, const char *out_file, int force,
                           const sb_report_options *opt, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
