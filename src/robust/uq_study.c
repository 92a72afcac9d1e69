/* uq_study.c: a study of an uncertainty file (robust.h sb_uq_study_run): the sample (n points,
 * or Saltelli's design of n base rows when the sensitivity is wanted), its discards, and the
 * Sobol indices of each output the file names. Depends on robust.h, core/util.h (the clock). */
#include "sabot/robust.h"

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

int sb_uq_study_run(const sb_uq_spec *s, long n, int jobs,
                    void (*progress)(size_t done, size_t total, void *ud), void *ud,
                    sb_uq_study *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    double t0 = sb_clock_now();
    st->spec = s;
    st->jobs = jobs;
    st->n = (size_t)(n > 0 ? n : s->samples);
    st->saltelli = s->sensitivity;
    sb_discard *nominal = malloc(sizeof *nominal);
    if (!nominal) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int rc = sb_discard_build(&s->setup, &s->design, nominal, err, errlen);
    st->npetals = nominal->npetals;
    free(nominal);
    if (rc != SB_OK) return rc;
    st->dims = sb_uq_dims(s, st->npetals);
    rc = study_points(s, st, err, errlen);
    size_t nrows = st->saltelli ? st->n * (st->dims + 2) : st->n;
    if (rc == SB_OK)
        rc = sb_uq_evaluate(s, NULL, st->u, nrows, jobs, progress, ud, &st->table, err, errlen);
    if (rc == SB_OK && st->saltelli) rc = sensitivity(s, st, err, errlen);
    st->wall_time = sb_clock_now() - t0;
    return rc;
}
