/* output.h: a run's outputs, as `sabot run` writes them: the summary (JSON text) and the time
 * history (CSV) of an sb_run result, and the output folder. Depends on kernel.h. */
#ifndef SB_OUTPUT_H
#define SB_OUTPUT_H

#include <stdio.h>

#include "kernel.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The run summary as JSON text (the keys of summary.json: design, mode, mass_kg, contact_time_s,
 * separation_distance_m (null when not reached), ...); compact, or indented with pretty != 0.
 * Returns a malloc'd string the caller frees, or NULL when out of memory. */
SB_API char *sb_result_summary_text(const sb_design *d, const sb_result *res, int pretty);

/* trajectory.csv: header row and one row per sample. SB_OK or SB_ERR_IO. */
SB_API int sb_result_write_csv(const sb_result *res, FILE *f);

/* Writes dir/trajectory.csv and dir/summary.json (dir created if needed) as one set that
 * replaces the folder's earlier outputs all at once (see docs/reliability.md: the folder is
 * locked while it is written, and a kill leaves the old set or the new one). Refused
 * (SB_ERR_INPUT): a dir with results of an earlier run unless force != 0, a dir with files
 * sabot did not write unless force != 0 (they are then left alone), and a dir in use by another
 * sabot process. SB_OK, or an error with the path in err. */
SB_API int sb_run_write_outputs(const sb_design *d, const sb_result *res, const char *dir,
                                int force, char *err, size_t errlen);
/* The same in two steps, for a caller that takes the folder before the run, so that a refusal
 * costs no run (what `sabot run --out` does): sb_run_output_open checks and locks dir as
 * sb_run_write_outputs does (the same refusals) and gives the output set in *out;
 * sb_run_output_commit writes the run's two files into it and swaps them in as one set (on
 * failure the folder keeps its earlier set, and err says where the new files are, if they
 * were kept); sb_run_output_close releases the lock and frees the set (NULL allowed); a set
 * closed without a commit writes nothing. */
typedef struct sb_run_output sb_run_output;
SB_API int sb_run_output_open(const char *dir, int force, sb_run_output **out, char *err,
                              size_t errlen);
SB_API int sb_run_output_commit(sb_run_output *o, const sb_design *d, const sb_result *res,
                                char *err, size_t errlen);
SB_API void sb_run_output_close(sb_run_output *o);
/* The names sb_run_write_outputs writes (NULL-terminated). */
extern const char *const sb_run_output_names[];
/* The two files into an existing folder dir as they are, without the checks and the lock of
 * sb_run_write_outputs (each written atomically on its own). */
SB_API int sb_run_write_files(const sb_design *d, const sb_result *res, const char *dir, char *err,
                              size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
