/* output.h: output folders and a run's outputs. An output set (sb_output_*): a folder that one
 * command owns at a time and that changes all at once, the rule every folder the library and
 * `sabot` write into follows (docs/reliability.md). A run's outputs, as `sabot run` writes them:
 * the summary (JSON text) and the time history (CSV) of an sb_run result, and its folder, an
 * output set of two files. Depends on kernel.h.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_OUTPUT_H
#define SB_OUTPUT_H

#include <stdio.h>

#include "kernel.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- output sets ----
 * A command's outputs in DIR are its set: the files and folders it wrote, listed in the
 * manifest DIR/.sabot-outputs. Anything else in DIR is not sabot's and is left alone, even under
 * a name sabot writes. sb_output_open locks DIR (flock on DIR/.sabot-lock, held until
 * sb_output_close or the end of the process, so a second command on DIR is refused with the
 * holder's pid), checks what DIR holds and makes a staging folder beside it
 * (PARENT/.NAME.sabot-new.PID); the command writes its new set there (sb_output_dir);
 * sb_output_commit swaps the staged set in with one rename, keeping what is not sabot's, so a
 * kill at any moment leaves DIR with the old set or the new one, never a mix (what a kill
 * leaves beside DIR, the next sb_output_open on DIR removes). Each folder of a set has a
 * manifest of its own, and a set is never made inside another. */
typedef struct sb_output sb_output;

/* sb_output_open's flags, or'd; 0 (SB_OUTPUT_NEW): a new set, refused over an earlier set and
 * over entries sabot did not write. */
typedef enum {
    SB_OUTPUT_NEW = 0,
    /* replace an earlier set; write beside the entries sabot did not write (left alone) */
    SB_OUTPUT_FORCE = 1,
    /* add to DIR's set (figures into a run's folder) instead of replacing it: the entries of the
     * set that the command does not write again are carried into the new one; DIR's entries are
     * sabot's also when DIR has no manifest but the set of its parent lists it (a study's folder
     * in a campaign's) */
    SB_OUTPUT_ADD = 2,
} sb_output_flag;

/* Opens dir (created with its parents if missing) for `sabot command` ("run", "plot",
 * "discard", ...: the name its manifest records and its messages use), which writes the
 * entries names (NULL-terminated fnmatch patterns, such as "petal*.csv"). Refused
 * (SB_ERR_INPUT, one line naming the entries and what is allowed): a dir another sabot
 * command holds (its pid named); a set of an earlier command unless SB_OUTPUT_FORCE or
 * SB_OUTPUT_ADD; entries that are not sabot's unless SB_OUTPUT_FORCE; and even then a folder
 * that is not sabot's (it cannot be carried over) or a file that is not sabot's under one of
 * names; with SB_OUTPUT_FORCE alone, an entry of a folder of the set that the manifest of its
 * level does not list (replacing the set would delete it); a dir inside another set (a
 * folder above it holds a set's manifest; SB_OUTPUT_ADD may go into a folder its set lists,
 * such as a campaign's study folder); a path too long; flags other than the above. A
 * refusal leaves what dir holds as it was. SB_ERR_IO when dir or its staging folder
 * cannot be made, SB_ERR_NOMEM. SB_OK with the set in *out, which the caller closes with
 * sb_output_close; *out NULL on failure. */
SB_API int sb_output_open(const char *dir, const char *command, int flags, const char *const *names,
                          sb_output **out, char *err, size_t errlen);
/* The folder to write the new set into: the staging folder beside dir, not dir itself (owned
 * by o, valid until sb_output_close). */
SB_API const char *sb_output_dir(const sb_output *o);
/* Makes a message about a file of sb_output_dir name it where it was going: every occurrence
 * of the staging folder's path in msg (len bytes) becomes dir as sb_output_open was given it. */
SB_API void sb_output_tell(const sb_output *o, char *msg, size_t len);
/* Makes the staged set dir's, all at once (the entries that are not sabot's stay in dir).
 * SB_OK; on failure SB_ERR_IO with the reason in err, told as sb_output_tell does, and dir
 * holds its earlier set. */
SB_API int sb_output_commit(sb_output *o, char *err, size_t errlen);
/* Releases the lock and frees o; a set closed without a commit writes nothing (its staging
 * folder is removed, and a dir that sb_output_open made and that holds nothing is removed).
 * NULL is fine. */
SB_API void sb_output_close(sb_output *o);

/* ---- a run's outputs ---- */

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
