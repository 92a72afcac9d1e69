/* uq_resume.c: the resume of an interrupted uncertainty study (robust.h sb_uq_study_resume):
 * the folder's summary.json must carry this study's fingerprint, and its samples.csv the header
 * this study writes and, row by row, its row number, block and points (each input compared as
 * the "%.17g" text this study would write); the outputs of every row with status ok are read
 * back (17 digits: the same doubles) into the study's table, the other rows stay pending.
 * Depends on robust_impl.h (samples.csv's parts), fsutil.h (sb_read_text), jansson. */
#include "robust/robust_impl.h"
#include "core/numloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Refused: "DIR/FILE: what (allowed: ...)". */
static int refuse(char *err, size_t errlen, const char *path, const char *what)
{
    return sb_fail(err, errlen, SB_ERR_INPUT,
                   "%s: %s: not the folder of an interrupted run of this study (allowed: the "
                   "same uncertainty and design files, sampling, seed, --samples and "
                   "sensitivity; or a run without --resume)",
                   path, what);
}

static int check_fingerprint(const sb_uq_study *st, const char *dir, char *err, size_t errlen)
{
    char path[SB_PATH_MAX + 16];
    if (sb_path_join(path, sizeof path, dir, "summary.json"))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 16);
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    if (!j) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot read it: %s", path, je.text);
    const char *fp = json_string_value(json_object_get(j, "fingerprint"));
    char want[32];
    snprintf(want, sizeof want, "%016llx", (unsigned long long)st->fingerprint);
    int same = fp && !strcmp(fp, want);
    char what[128];
    snprintf(what, sizeof what, "fingerprint %s, this study's %s", fp ? fp : "none", want);
    json_decref(j);
    return same ? SB_OK : refuse(err, errlen, path, what);
}

/* The next line of *p (its newline replaced by NUL), or NULL at the end. */
static char *next_line(char **p)
{
    if (!*p || !**p) return NULL;
    char *l = *p, *nl = strchr(l, '\n');
    if (nl) {
        *nl = '\0';
        *p = nl + 1;
    } else {
        *p = l + strlen(l);
    }
    return l;
}

/* The next comma-separated field of *p (its comma replaced by NUL), or NULL after the last. */
static const char *next_field(char **p)
{
    if (!*p) return NULL;
    char *f = *p, *c = strchr(f, ',');
    if (c) *c = '\0';
    *p = c ? c + 1 : NULL;
    return f;
}

/* Row r of samples.csv (line l, split in place) against the study: its number, block and
 * points; 1 with its outputs taken when its status is ok, 0 when it stays pending, -1 (what
 * filled) when it is another study's (its outputs may then be half taken: the caller drops
 * them). */
static int take_row(sb_uq_study *st, const double *x, size_t r, char *l, char *what, size_t wlen)
{
    sb_uq_table *t = &st->table;
    char *p = l, want[64], b[32];
    const char *num = next_field(&p), *block = next_field(&p), *status = next_field(&p);
    snprintf(want, sizeof want, "%zu", r);
    if (!status || strcmp(num, want) || strcmp(block, sbi_uq_block_name(st, r, b, sizeof b))) {
        snprintf(what, wlen, "row %zu: %s", r, status ? "another row" : "too few columns");
        return -1;
    }
    for (size_t j = 0; j < st->dims; j++) {
        const char *f = next_field(&p);
        snprintf(want, sizeof want, "%.17g", x[r * st->dims + j]);
        if (!f || strcmp(f, want)) {
            snprintf(what, wlen, "row %zu: input %zu is %s, this study's %s", r, j + 1,
                     f ? f : "missing", want);
            return -1;
        }
    }
    int ok = !strcmp(status, sb_status_name(SB_OK)); /* failed or not evaluated: run again */
    for (size_t o = 0; o < t->nout; o++) {
        const char *f = next_field(&p);
        char *end = NULL;
        double v = f ? strtod(f, &end) : NAN;
        if (!f || end == f || *end) {
            snprintf(what, wlen, "row %zu: output %s is %s", r, t->names[o],
                     f ? "not a number" : "missing");
            return -1;
        }
        if (ok) t->values[r * t->nout + o] = v;
    }
    if (p) {
        snprintf(what, wlen, "row %zu: more columns than the study's", r);
        return -1;
    }
    if (ok) t->status[r] = SB_OK;
    return ok;
}

static int resume_in_c(sb_uq_study *st, const char *dir, size_t *kept, char *err, size_t errlen)
{
    *kept = 0;
    int rc = check_fingerprint(st, dir, err, errlen);
    if (rc) return rc;
    char path[SB_PATH_MAX + 16], what[256] = "";
    if (sb_path_join(path, sizeof path, dir, "samples.csv"))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 16);
    char *text = sb_read_text(path, err, errlen);
    if (!text) return SB_ERR_IO;
    char *head = NULL;
    size_t hlen = 0;
    FILE *hf = open_memstream(&head, &hlen); /* the header this study writes */
    if (hf) {
        sbi_uq_samples_header(st, hf);
        fclose(hf);
    }
    double *x = head ? sbi_uq_input_values(st, err, errlen) : NULL;
    if (!x) {
        free(head);
        free(text);
        return head ? SB_ERR_NOMEM : sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    head[hlen ? hlen - 1 : 0] = '\0'; /* without its newline */
    char *p = text, *l = next_line(&p);
    if (!l || strcmp(l, head)) snprintf(what, sizeof what, "another header (other columns)");
    size_t r = 0;
    for (; !what[0] && (l = next_line(&p)) != NULL; r++) {
        int took = r < st->table.nrows ? take_row(st, x, r, l, what, sizeof what) : -1;
        if (took < 0 && !what[0])
            snprintf(what, sizeof what, "more rows than the study's %zu", st->table.nrows);
        if (took > 0) (*kept)++;
    }
    if (!what[0] && r != st->table.nrows)
        snprintf(what, sizeof what, "%zu rows, the study's %zu", r, st->table.nrows);
    free(x);
    free(head);
    free(text);
    if (!what[0]) return SB_OK;
    for (size_t i = 0; i < st->table.nrows; i++) { /* nothing taken from another study */
        st->table.status[i] = SB_ERR_INTERRUPTED;
        for (size_t o = 0; o < st->table.nout; o++)
            st->table.values[i * st->table.nout + o] = NAN;
    }
    *kept = 0;
    return refuse(err, errlen, path, what);
}

int sb_uq_study_resume(sb_uq_study *st, const char *dir, size_t *kept, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, resume_in_c(st, dir, kept, err, errlen));
}
