/* fsutil.h: output files that are never half-written, and output folders.
 * Depends on sb_status.h. A result file is written to "PATH.tmp.PID" and renamed into place
 * by sb_atomic_close(); sb_atomic_abort() removes the temporary. */
#ifndef SB_FSUTIL_H
#define SB_FSUTIL_H

#include <stdio.h>
#include "sabot/status.h"

typedef struct sb_atomic_file {
    FILE *f;
    char path[1024];
    char tmp[1100];
} sb_atomic_file;

int sb_atomic_open(sb_atomic_file *af, const char *path, char *err, size_t errlen);
/* Flushes, fsyncs, closes and renames into place. */
int sb_atomic_close(sb_atomic_file *af, char *err, size_t errlen);
void sb_atomic_abort(sb_atomic_file *af);
/* Creates dir (and parents) if needed. Returns SB_OK or SB_ERR_IO. */
int sb_mkdir_p(const char *dir, char *err, size_t errlen);
/* Removes the temporary files ("NAME.tmp.PID") that a killed writer left in dir and in its
 * direct subfolders: they are never results. Returns the number removed. */
int sb_remove_stale_tmp(const char *dir);
/* The largest input file the program reads (design, objective, campaign, journal, CSV). */
#define SB_INPUT_MAX_BYTES (64L * 1024 * 1024)
/* Reads a whole regular file into a NUL-terminated buffer the caller frees (*len: its bytes,
 * may be NULL). Refuses without reading: a FIFO, a device, a socket or a directory (opened
 * non-blocking and checked with fstat, so a FIFO never blocks), and a file of more than
 * max_bytes (its size checked first, and the read stops there even if the file grows). NULL
 * with "PATH: error: cannot open: ...", "... not a regular file ...", "... file too large ..."
 * or "... cannot read: ..." in err on failure. */
char *sb_read_file(const char *path, size_t max_bytes, size_t *len, char *err, size_t errlen);
/* sb_read_file with SB_INPUT_MAX_BYTES. */
char *sb_read_text(const char *path, char *err, size_t errlen);
/* 1 when s may become a file or folder name the program writes into (an objective's,
 * campaign's or study's name): 1 to 128 of letters, digits, '.', '_', '-', not starting with
 * '.', and none of the names of the files it writes itself (campaign.csv, journal.jsonl,
 * history.csv, pareto.csv, baselines.csv, summary.json, best.yaml, trajectory.csv). So no name
 * can climb out of its folder ("../x") or replace a result file. */
int sb_safe_name(const char *s);
/* The allowed values of sb_safe_name, for messages. */
#define SB_SAFE_NAME_ALLOWED                                                                       \
    "letters, digits, '.', '_', '-', at most 128, not starting with '.', not the name of an "      \
    "output file"
/* The folder part of path ("." when none) and the file name without its extension. */
void sb_dirname(const char *path, char *dir, size_t len);
void sb_stem(const char *path, char *out, size_t len);
/* 1 when path exists. */
int sb_path_exists(const char *path);
/* Joins dir and name into buf ("dir/name"). */
void sb_path_join(char *buf, size_t buflen, const char *dir, const char *name);

#endif
