/* fsutil.h: output files that are never half-written, output folders, paths that are never
 * truncated, and the one reader of input files. Depends on sb_status.h.
 * A result file is written into memory (af->f is a memory stream), then by sb_atomic_close()
 * to "PATH.tmp.PID" with write(2), fsynced and renamed into place, so a failed write is seen
 * with its errno ("PATH: cannot write: No space left on device") and never leaves half a file;
 * sb_atomic_abort() drops it. */
#ifndef SB_FSUTIL_H
#define SB_FSUTIL_H

#include <stdio.h>
#include "sabot/status.h"

/* The longest path the program reads or writes, terminating NUL included (as design.h). */
#ifndef SB_PATH_MAX
#define SB_PATH_MAX 1024
#endif

typedef struct sb_atomic_file {
    FILE *f; /* a memory stream: write with stdio */
    char *buf;
    size_t len;
    char path[SB_PATH_MAX];
    char tmp[SB_PATH_MAX + 32];
} sb_atomic_file;

/* Fails (SB_ERR_INPUT) when path is too long for its buffers, SB_ERR_NOMEM without memory. */
int sb_atomic_open(sb_atomic_file *af, const char *path, char *err, size_t errlen);
/* Writes the text to PATH.tmp.PID, fsyncs, closes and renames into place; on any failure
 * removes the temporary and says "PATH: cannot write: REASON". Frees the stream either way. */
int sb_atomic_close(sb_atomic_file *af, char *err, size_t errlen);
void sb_atomic_abort(sb_atomic_file *af);
/* Writes len bytes to fd (retrying short writes and EINTR); -1 with errno on failure. */
int sb_write_all(int fd, const void *buf, size_t len);
/* Creates dir (and parents) if needed. Returns SB_OK or SB_ERR_IO. */
int sb_mkdir_p(const char *dir, char *err, size_t errlen);
/* The largest input file the program reads (design, objective, campaign, journal, CSV). */
#define SB_INPUT_MAX_BYTES (64L * 1024 * 1024)
/* Reads a whole regular file into a NUL-terminated buffer the caller frees (*len: its bytes,
 * may be NULL). Refuses without reading: a FIFO, a device, a socket or a directory (opened
 * non-blocking and checked with fstat, so a FIFO never blocks), and a file of more than
 * max_bytes (its size checked first, and the read stops there even if the file grows), and a
 * path of SB_PATH_MAX characters or more (every buffer that holds it fits). NULL with
 * "PATH: error: cannot open: ...", "... is a folder ...", "... not a regular file ...",
 * "... file too large ...", "... path too long ..." or "... cannot read: ..." in err. */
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
/* The folder part of path ("." when none) and the file name without its extension; a part
 * that does not fit is "" (callers check the path's length first: sb_read_file does). */
void sb_dirname(const char *path, char *dir, size_t len);
void sb_stem(const char *path, char *out, size_t len);
/* 1 when path exists. */
int sb_path_exists(const char *path);
/* Joins dir and name into buf ("dir/name"). Returns SB_OK, or SB_ERR_INPUT when the result does
 * not fit (buf then holds "", never a truncated path that could name another file). */
int sb_path_join(char *buf, size_t buflen, const char *dir, const char *name);
/* Copies path into buf; SB_ERR_INPUT (buf "") when it does not fit. */
int sb_path_copy(char *buf, size_t buflen, const char *path);
/* The message of a path that does not fit: "PATH...: error: path too long: N characters
 * (allowed: at most M)" (the path cut at 60 characters and marked "..."). */
int sb_path_too_long(char *err, size_t errlen, const char *path, size_t max);

#endif
