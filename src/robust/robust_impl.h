/* robust_impl.h: what the files of src/robust share (internal): the parser of the discard
 * sections that perturbation and uncertainty files have in common. Depends on robust.h,
 * core/yamlutil.h. */
#ifndef SB_ROBUST_IMPL_H
#define SB_ROBUST_IMPL_H

#include <jansson.h>
#include <stdio.h>

#include "sabot/robust.h"
#include "core/fsutil.h"
#include "core/yamlutil.h"

/* The top-level keys of a perturbation file (the discard sections). */
#define ROBUST_SETUP_KEYS "discard", "dart", "shared", "petal"

/* Reads the discard sections of root (discard, dart, shared, petal) into s (defaults first).
 * Other keys of root are the caller's to check. */
int sbi_robust_setup_parse(sb_ynode root, sb_discard_setup *s, char *err, size_t errlen);

/* Path of rel relative to the folder of file (rel itself when absolute). 0, or -1 when it does
 * not fit. */
int sbi_robust_resolve_path(char *out, size_t len, const char *file, const char *rel);

/* A set of output files written together: every file goes to a temporary name, and only when
 * all are written are they renamed into place, in the order opened (summary.json last). */
#define ROBUST_MAX_FILES 16
typedef struct robust_files {
    char dir[SB_PATH_MAX];
    size_t n;
    sb_atomic_file f[ROBUST_MAX_FILES];
} robust_files;

/* Refuses a dir holding a summary.json unless force, creates dir, starts an empty set. */
int sbi_robust_files_begin(robust_files *fs, const char *dir, int force, const char *cmd, char *err,
                           size_t errlen);
/* Opens dir/name in the set; NULL with the message in err. */
FILE *sbi_robust_files_open(robust_files *fs, const char *name, char *err, size_t errlen);
/* Checks every stream, then renames every file into place; on failure removes the rest. */
int sbi_robust_files_commit(robust_files *fs, char *err, size_t errlen);
void sbi_robust_files_abort(robust_files *fs);
/* Writes a JSON value indented (reals to 12 digits) and a newline: SB_OK or SB_ERR_IO. */
int sbi_robust_json_write(json_t *v, FILE *f);
/* A JSON real, or null for a non-finite value. */
json_t *sbi_robust_json_number(double v);

#endif
