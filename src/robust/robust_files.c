/* robust_files.c: the output files of `sabot discard` and `sabot uncertainty` as one set
 * (robust_impl.h): temporary names, renamed into place only when every file is written, an
 * existing result refused without --force; and two JSON helpers. Depends on robust_impl.h,
 * core/fsutil.h, jansson. */
#include "robust/robust_impl.h"

#include <math.h>
#include <string.h>

int sbi_robust_files_begin(robust_files *fs, const char *dir, int force, const char *cmd, char *err,
                           size_t errlen)
{
    memset(fs, 0, sizeof *fs);
    snprintf(fs->dir, sizeof fs->dir, "%s", dir);
    char p[SB_PATH_MAX + 32];
    sb_path_join(p, sizeof p, dir, "summary.json");
    if (!force && sb_path_exists(p))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: %s: holds results already (use --force to overwrite)", cmd, dir);
    return sb_mkdir_p(dir, err, errlen);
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

int sbi_robust_files_commit(robust_files *fs, char *err, size_t errlen)
{
    for (size_t i = 0; i < fs->n; i++)
        if (ferror(fs->f[i].f)) {
            int rc = sb_fail(err, errlen, SB_ERR_IO, "%s: write failed", fs->f[i].path);
            sbi_robust_files_abort(fs);
            return rc;
        }
    for (size_t i = 0; i < fs->n; i++) {
        int rc = sb_atomic_close(&fs->f[i], err, errlen);
        if (rc != SB_OK) {
            for (size_t k = i + 1; k < fs->n; k++)
                sb_atomic_abort(&fs->f[k]);
            fs->n = 0;
            return rc;
        }
    }
    fs->n = 0;
    return SB_OK;
}

void sbi_robust_files_abort(robust_files *fs)
{
    for (size_t i = 0; i < fs->n; i++)
        sb_atomic_abort(&fs->f[i]);
    fs->n = 0;
}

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
