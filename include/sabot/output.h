/* output.h: a run's outputs, as `sabot run` writes them: the summary (JSON text) and the time
 * history (CSV) of an sb_run result, and the output folder. Depends on kernel.h. */
#ifndef SB_OUTPUT_H
#define SB_OUTPUT_H

#include <stdio.h>

#include "kernel.h"

/* The run summary as JSON text (the keys of summary.json: design, mode, mass_kg, contact_time_s,
 * separation_distance_m (null when not reached), ...); compact, or indented with pretty != 0.
 * Returns a malloc'd string the caller frees, or NULL when out of memory. */
char *sb_result_summary_text(const sb_design *d, const sb_result *res, int pretty);

/* trajectory.csv: header row and one row per sample. SB_OK or SB_ERR_IO. */
int sb_result_write_csv(const sb_result *res, FILE *f);

/* Writes dir/trajectory.csv and dir/summary.json (dir created if needed), each under a
 * temporary name renamed into place. A dir that already holds them is refused (SB_ERR_INPUT)
 * unless force != 0. SB_OK, or an error with the path in err. */
int sb_run_write_outputs(const sb_design *d, const sb_result *res, const char *dir, int force,
                         char *err, size_t errlen);

#endif
