/* uq_study.c: a study of an uncertainty file (robust.h sb_uq_study_run): the sample (n points,
 * or Saltelli's design of n base rows when the sensitivity is wanted), its discards, and the
 * Sobol indices of each output the file names; the fingerprint of its inputs and the run of the
 * rows not done yet (all of them, or those a resume left, uq_resume.c). Depends on robust.h,
 * core/util.h (the clock, the hash), core/fsutil.h (the files' texts). */
#include "robust/robust_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/util.h"

size_t sb_uq_study_row(const sb_uq_study *st, size_t r)
{
    return st->saltelli ? r * (st->dims + 2) : r;
}

void sb_uq_study_free(sb_uq_study *st)
{
    free(st->u);
    sb_uq_table_free(&st->table);
    free(st->idx);
    free(st->nused);
    free(st->variance);
    memset(st, 0, sizeof *st);
}

/* The unit points of the study: plain, or the Saltelli rows of a 2 dims-dimensional sample. */
static int study_points(const sb_uq_spec *s, sb_uq_study *st, char *err, size_t errlen)
{
    size_t n = st->n, d = st->dims;
    if (!st->saltelli) {
        st->u = malloc(n * (d ? d : 1) * sizeof *st->u);
        if (!st->u) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        return sb_unit_points(s->sampling, s->seed, n, d, st->u, err, errlen);
    }
    if (s->sampling == SB_SAMPLING_SOBOL && 2 * d > SB_SOBOL_MAX_DIMS)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: sensitivity with sobol sampling: %zu inputs need %zu dimensions "
                       "(allowed: at most %d inputs; use sampling.method: lhs)",
                       s->source, d, 2 * d, SB_SOBOL_MAX_DIMS / 2);
    double *u2 = malloc(n * 2 * d * sizeof *u2);
    st->u = malloc(n * (d + 2) * d * sizeof *st->u);
    int rc = u2 && st->u ? sb_unit_points(s->sampling, s->seed, n, 2 * d, u2, err, errlen)
                         : sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    if (rc == SB_OK) sb_saltelli_points(u2, n, d, st->u);
    free(u2);
    return rc;
}

static int sensitivity(const sb_uq_spec *s, sb_uq_study *st, char *err, size_t errlen)
{
    size_t no = s->noutputs, d = st->dims, nr = st->table.nrows;
    st->idx = calloc(no * d, sizeof *st->idx);
    st->nused = calloc(no, sizeof *st->nused);
    st->variance = calloc(no, sizeof *st->variance);
    double *y = malloc(nr * sizeof *y);
    int rc = st->idx && st->nused && st->variance && y ? SB_OK : SB_ERR_NOMEM;
    for (size_t o = 0; o < no && rc == SB_OK; o++) {
        int col = sb_uq_table_column(&st->table, s->output[o]);
        for (size_t r = 0; r < nr; r++)
            y[r] = col >= 0 ? st->table.values[r * st->table.nout + (size_t)col] : NAN;
        rc = sb_sobol_indices(y, st->n, d, s->bootstrap, s->confidence, s->seed + o,
                              st->idx + o * d, &st->nused[o], &st->variance[o]);
    }
    free(y);
    return rc == SB_OK ? SB_OK : sb_fail(err, errlen, rc, "out of memory");
}

/* The table of nrows rows before any evaluation: every value NAN, every row failed
 * ("not evaluated") until sb_uq_study_eval_rows fills it. */
static int table_alloc(sb_uq_table *t, int npetals, size_t nrows)
{
    t->names = sb_discard_metric_names(npetals);
    size_t k = 0;
    while (t->names && t->names[k])
        k++;
    t->nout = k;
    t->nrows = nrows;
    t->values = malloc((nrows ? nrows : 1) * (k ? k : 1) * sizeof *t->values);
    t->status = calloc(nrows ? nrows : 1, sizeof *t->status);
    t->message = calloc(nrows ? nrows : 1, sizeof *t->message);
    if (!t->names || !t->values || !t->status || !t->message) return SB_ERR_NOMEM;
    for (size_t i = 0; i < nrows * k; i++)
        t->values[i] = NAN;
    for (size_t r = 0; r < nrows; r++)
        t->status[r] = SB_ERR_INTERRUPTED;
    return SB_OK;
}

size_t sb_uq_study_nrows(const sb_uq_study *st)
{
    return st->saltelli ? st->n * (st->dims + 2) : st->n;
}

/* The fingerprint of the study's inputs (robust.h sb_uq_study.fingerprint). */
static uint64_t fingerprint(const sb_uq_study *st)
{
    const sb_uq_spec *s = st->spec;
    uint64_t h = 0xcbf29ce484222325ull; /* FNV-1a's offset basis */
    const char *paths[2] = {s->source, s->design_path};
    for (int i = 0; i < 2; i++) {
        char e[8], *text = paths[i][0] ? sb_read_text(paths[i], e, sizeof e) : NULL;
        h = sb_hash_sep(sb_hash(h, text ? text : ""));
        free(text);
    }
    char nums[96];
    snprintf(nums, sizeof nums, "%d %llu %zu %d", (int)s->sampling, (unsigned long long)s->seed,
             st->n, st->saltelli);
    return sb_hash_sep(sb_hash(h, nums));
}

int sb_uq_study_begin(const sb_uq_spec *s, long n, sb_uq_study *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    st->wall_time = sb_clock_now(); /* the start, until sb_uq_study_end */
    st->spec = s;
    st->jobs = 1;
    st->n = (size_t)(n > 0 ? n : s->samples);
    st->saltelli = s->sensitivity;
    sb_discard *nominal = malloc(sizeof *nominal);
    if (!nominal) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int rc = sb_discard_build(&s->setup, &s->design, nominal, err, errlen);
    if (rc == SB_OK) rc = sbi_uq_check_reach(s, nominal, err, errlen); /* a replaced design */
    st->npetals = nominal->npetals;
    free(nominal);
    if (rc != SB_OK) return rc;
    st->dims = sb_uq_dims(s, st->npetals);
    st->fingerprint = fingerprint(st);
    rc = study_points(s, st, err, errlen);
    if (rc == SB_OK && table_alloc(&st->table, st->npetals, sb_uq_study_nrows(st)) != SB_OK)
        rc = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    return rc;
}

int sb_uq_study_eval_rows(sb_uq_study *st, size_t r0, size_t r1, char *err, size_t errlen)
{
    sb_uq_table sub;
    memset(&sub, 0, sizeof sub);
    int rc = sb_uq_evaluate(st->spec, NULL, st->u + r0 * st->dims, r1 - r0, 1, NULL, NULL, &sub,
                            err, errlen);
    sb_uq_table *t = &st->table;
    if (rc == SB_OK && sub.nout != t->nout)
        rc = sb_fail(err, errlen, SB_ERR_INPUT, "the table's columns changed");
    for (size_t r = 0; rc == SB_OK && r < r1 - r0; r++) {
        memcpy(t->values + (r0 + r) * t->nout, sub.values + r * t->nout,
               t->nout * sizeof *t->values);
        t->status[r0 + r] = sub.status[r];
        t->message[r0 + r] = sub.message[r];
        sub.message[r] = NULL;
    }
    sb_uq_table_free(&sub);
    return rc;
}

int sb_uq_study_end(sb_uq_study *st, char *err, size_t errlen)
{
    int rc = st->saltelli ? sensitivity(st->spec, st, err, errlen) : SB_OK;
    st->wall_time = sb_clock_now() - st->wall_time;
    return rc;
}

int sb_uq_study_eval_pending(sb_uq_study *st, int jobs,
                             void (*progress)(size_t done, size_t total, void *ud), void *ud,
                             char *err, size_t errlen)
{
    sb_uq_table *t = &st->table;
    size_t np = 0, d = st->dims;
    st->jobs = jobs;
    for (size_t r = 0; r < t->nrows; r++)
        np += t->status[r] == SB_ERR_INTERRUPTED;
    if (np == 0) return SB_OK;
    /* the pending rows' points, one after the other: a row's result depends on its point only */
    size_t *row = malloc(np * sizeof *row);
    double *u = malloc(np * (d ? d : 1) * sizeof *u);
    if (!row || !u) {
        free(row);
        free(u);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    int rc = SB_OK;
    for (size_t r = 0, k = 0; r < t->nrows && k < np; r++)
        if (t->status[r] == SB_ERR_INTERRUPTED) {
            row[k] = r;
            memcpy(u + k * d, st->u + r * d, d * sizeof *u);
            k++;
        }
    sb_uq_table sub;
    memset(&sub, 0, sizeof sub);
    if (rc == SB_OK)
        rc = sb_uq_evaluate(st->spec, NULL, u, np, jobs, progress, ud, &sub, err, errlen);
    if (rc == SB_OK && sub.nout != t->nout)
        rc = sb_fail(err, errlen, SB_ERR_INPUT, "the table's columns changed");
    for (size_t k = 0; rc == SB_OK && k < np; k++) {
        memcpy(t->values + row[k] * t->nout, sub.values + k * t->nout, t->nout * sizeof *t->values);
        t->status[row[k]] = sub.status[k];
        free(t->message[row[k]]);
        t->message[row[k]] = sub.message[k];
        sub.message[k] = NULL;
    }
    sb_uq_table_free(&sub);
    free(row);
    free(u);
    return rc;
}

int sb_uq_study_run(const sb_uq_spec *s, long n, int jobs,
                    void (*progress)(size_t done, size_t total, void *ud), void *ud,
                    sb_uq_study *st, char *err, size_t errlen)
{
    int rc = sb_uq_study_begin(s, n, st, err, errlen);
    st->jobs = jobs;
    if (rc == SB_OK) rc = sb_uq_study_eval_pending(st, jobs, progress, ud, err, errlen);
    if (rc == SB_OK) rc = sb_uq_study_end(st, err, errlen);
    return rc;
}

double sb_uq_study_probability(const sb_uq_study *st, const char *name, size_t *nok)
{
    int col = sb_uq_table_column(&st->table, name);
    size_t ok = 0, pos = 0;
    for (size_t r = 0; r < st->n && col >= 0; r++) {
        size_t row = sb_uq_study_row(st, r);
        if (st->table.status[row] != SB_OK) continue;
        ok++;
        double v = st->table.values[row * st->table.nout + (size_t)col];
        if (v > 0.0) pos++;
    }
    if (nok) *nok = ok;
    return ok ? (double)pos / (double)ok : NAN;
}

double sb_uq_study_failure(const sb_uq_study *st, const char *name, size_t *nok)
{
    int col = sb_uq_table_column(&st->table, name);
    size_t ok = 0, neg = 0;
    for (size_t r = 0; r < st->n && col >= 0; r++) {
        size_t row = sb_uq_study_row(st, r);
        if (st->table.status[row] != SB_OK) continue;
        double v = st->table.values[row * st->table.nout + (size_t)col];
        if (isnan(v)) continue;
        ok++;
        if (v < 0.0) neg++;
    }
    if (nok) *nok = ok;
    return ok ? (double)neg / (double)ok : NAN;
}

int sb_uq_study_stats(const sb_uq_study *st, const char *name, sb_stats *out)
{
    memset(out, 0, sizeof *out);
    int col = sb_uq_table_column(&st->table, name);
    if (col < 0) return SB_ERR_INPUT;
    double *v = malloc((st->n ? st->n : 1) * sizeof *v);
    if (!v) return SB_ERR_NOMEM;
    for (size_t r = 0; r < st->n; r++)
        v[r] = st->table.values[sb_uq_study_row(st, r) * st->table.nout + (size_t)col];
    sb_stats_compute(v, st->n, 1, out);
    free(v);
    return SB_OK;
}
