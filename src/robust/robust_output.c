/* robust_output.c: the output folders of `sabot discard` and `sabot uncertainty`
 * (robust.h sb_robust_output, robust_impl.h): an output set of core/outset.h, the rules of every
 * --out folder (the lock, the manifest, the refusals, one swap of the whole set); the files
 * written into it (robust_files); and two JSON helpers. Depends on robust_impl.h,
 * core/fsutil.h, core/outset.h, jansson. */
#include "robust/robust_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/outset.h"

/* ---- the files ---- */

void sbi_robust_files_init(robust_files *fs, const char *dir, char *err, size_t errlen)
{
    memset(fs, 0, sizeof *fs);
    snprintf(fs->dir, sizeof fs->dir, "%s", dir);
    if (err && errlen) err[0] = '\0';
}

FILE *sbi_robust_files_open(robust_files *fs, const char *name, char *err, size_t errlen)
{
    if (fs->n >= ROBUST_MAX_FILES) {
        sb_fail(err, errlen, SB_ERR_IO, "%s: too many output files", fs->dir);
        return NULL;
    }
    char p[SB_PATH_MAX + 64];
    sb_path_join(p, sizeof p, fs->dir, name);
    if (sb_atomic_open(&fs->f[fs->n], p, err, errlen) != SB_OK) return NULL;
    return fs->f[fs->n++].f;
}

static void files_abort(robust_files *fs, size_t from)
{
    for (size_t i = from; i < fs->n; i++)
        sb_atomic_abort(&fs->f[i]);
    fs->n = 0;
}

int sbi_robust_files_end(robust_files *fs, int rc, char *err, size_t errlen)
{
    if (rc != SB_OK) {
        files_abort(fs, 0);
        if (err && errlen > 0 && !err[0]) sb_fail(err, errlen, rc, "%s: write failed", fs->dir);
        return rc;
    }
    for (size_t i = 0; i < fs->n; i++)
        if (ferror(fs->f[i].f)) {
            rc = sb_fail(err, errlen, SB_ERR_IO, "%s: write failed", fs->f[i].path);
            files_abort(fs, 0);
            return rc;
        }
    for (size_t i = 0; i < fs->n; i++)
        if ((rc = sb_atomic_close(&fs->f[i], err, errlen)) != SB_OK) {
            files_abort(fs, i + 1);
            return rc;
        }
    fs->n = 0;
    return SB_OK;
}

/* ---- the output set ---- */

struct sb_robust_output {
    sb_outset *os;
    char command[32]; /* discard, uncertainty */
};

int sbi_robust_output_open(const char *dir, const char *command, const char *const *names,
                           int force, sb_robust_output **out, char *err, size_t errlen)
{
    *out = NULL;
    sb_robust_output *o = calloc(1, sizeof *o);
    if (!o) return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", dir);
    snprintf(o->command, sizeof o->command, "%s", command);
    int rc = sb_outset_open(dir, command, force ? SB_OUT_FORCE : SB_OUT_NEW, names, NULL, &o->os,
                            err, errlen);
    if (rc) {
        free(o);
        return rc;
    }
    *out = o;
    return SB_OK;
}

const char *sbi_robust_output_stage(const sb_robust_output *o, const char *command, char *err,
                                    size_t errlen)
{
    if (!o) {
        sb_fail(err, errlen, SB_ERR_INPUT, "no output set (its open failed?)");
        return NULL;
    }
    if (strcmp(o->command, command) != 0) {
        sb_fail(err, errlen, SB_ERR_INPUT,
                "an output set of sabot %s cannot take the outputs of sabot %s (allowed: the "
                "commit of the kind it was opened for)",
                o->command, command);
        return NULL;
    }
    return sb_outset_stage(o->os);
}

int sbi_robust_output_finish(sb_robust_output *o, int rc, sb_robust_extra_fn extra, void *ud,
                             char *err, size_t errlen)
{
    return sb_outset_finish(o->os, rc, extra, ud, err, errlen);
}

void sb_robust_output_close(sb_robust_output *o)
{
    if (!o) return;
    sb_outset_close(o->os);
    free(o);
}

/* ---- JSON ---- */

int sbi_robust_json_write(json_t *v, FILE *f)
{
    if (!v || json_dumpf(v, f, JSON_INDENT(2) | JSON_REAL_PRECISION(12)) != 0) return SB_ERR_IO;
    fputc('\n', f);
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

json_t *sbi_robust_json_number(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}
