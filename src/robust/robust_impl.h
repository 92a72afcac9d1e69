/* robust_impl.h: what the files of src/robust share (internal): the parser of the discard
 * sections that perturbation and uncertainty files have in common, and the output sets and
 * files of a discard and of a study, and the up-front check of an uncertainty study's draws.
 * Depends on robust.h, core/yamlutil.h, core/fsutil.h. */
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
/* Refuses an uncertainty study whose draws reach outside their key's range about the nominal
 * discard (uq_spec.c; docs/robust.md): a uniform's ends, a truncated normal's bounds or
 * mean +- 6 sd, a normal's mean +- 6 sd, each set on a copy of nominal by sb_discard_set and
 * checked against the key's range (sb_design_check_range).
 * SB_ERR_INPUT with "FILE:LINE: error: inputs[N].PARAM: the DIST draws reach KEY = V ...". */
int sbi_uq_check_reach(const sb_uq_spec *s, const sb_discard *nominal, char *err, size_t errlen);
/* (sb_uq_spec_check, robust.h, is this about the spec's own design.) */

/* samples.csv's parts (uq_output.c), which a resume (uq_resume.c) reads back: the input values
 * of every row in the keys' units (nrows x dims, malloc'd; NULL with err filled), the header
 * line (with its newline), and row's block ("sample", or "A", "B", "AB1", ... of a Saltelli
 * design; in buf when numbered). Each value is written "%.17g". */
double *sbi_uq_input_values(const sb_uq_study *st, char *err, size_t errlen);
void sbi_uq_samples_header(const sb_uq_study *st, FILE *f);
const char *sbi_uq_block_name(const sb_uq_study *st, size_t row, char *buf, size_t len);
int sbi_robust_resolve_path(char *out, size_t len, const char *file, const char *rel);

/* The output files of a discard or a study, opened in dir one by one: each is written into
 * memory and, when all are, written to a temporary name and renamed into place, in the order
 * opened (summary.json last). Into an output set's staging folder, or a folder of the caller's
 * (a campaign's study folder). */
#define ROBUST_MAX_FILES 16
typedef struct robust_files {
    char dir[SB_PATH_MAX];
    size_t n;
    sb_atomic_file f[ROBUST_MAX_FILES];
} robust_files;

/* An empty list of files for the existing folder dir (err emptied). */
void sbi_robust_files_init(robust_files *fs, const char *dir, char *err, size_t errlen);
/* Opens dir/name in the list; NULL with the message in err. */
FILE *sbi_robust_files_open(robust_files *fs, const char *name, char *err, size_t errlen);
/* The end of the writing, rc its status: on SB_OK every stream is checked and every file
 * renamed into place, else every file dropped (err says "DIR: write failed" when the writer
 * left it empty). On failure, the files not yet renamed are removed. */
int sbi_robust_files_end(robust_files *fs, int rc, char *err, size_t errlen);

/* The output set of `sabot command` in dir (robust.h sb_robust_output): core/outset.h with
 * the set's names (fnmatch patterns), refused as sb_outset_open refuses (force: SB_OUT_FORCE,
 * else SB_OUT_NEW). */
int sbi_robust_output_open(const char *dir, const char *command, const char *const *names,
                           int force, sb_robust_output **out, char *err, size_t errlen);
/* The staging folder of o, opened for `sabot command`; NULL with err filled (SB_ERR_INPUT) when o
 * is NULL or another command's set. */
const char *sbi_robust_output_stage(const sb_robust_output *o, const char *command, char *err,
                                    size_t errlen);
/* The commit of o's set, whose files were written into its staging folder with status rc:
 * then extra (may be NULL), then the swap; a failure's message (err) names DIR, not the
 * staging folder. */
int sbi_robust_output_finish(sb_robust_output *o, int rc, sb_robust_extra_fn extra, void *ud,
                             char *err, size_t errlen);
/* Writes a JSON value indented (reals to 12 digits) and a newline: SB_OK or SB_ERR_IO. */
int sbi_robust_json_write(json_t *v, FILE *f);
/* A JSON real, or null for a non-finite value. */
json_t *sbi_robust_json_number(double v);

#endif
