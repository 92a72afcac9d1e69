/* uq_eval.c: the discards of a design at the points of a sample (robust.h sb_uq_discard_at,
 * sb_uq_evaluate): each point of the unit hypercube becomes one discard (each input set to its
 * quantile), run on a pool of threads that take rows in turn; every row's outputs go to its
 * own place in the table, so the table is the same whatever the number of threads.
 * Depends on robust.h, design.h, kernel.h (re-entrant runs), pthreads. */
#include "robust/robust_impl.h"
#include "core/numloc.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ROW_ERRLEN 1024

int sb_uq_discard_at(const sb_uq_spec *s, const sb_discard *nominal, const double *u, sb_discard *c,
                     char *err, size_t errlen)
{
    *c = *nominal;
    c->stop = s->stop;
    size_t dims = sb_uq_dims(s, nominal->npetals);
    char e[768];
    for (size_t d = 0; d < dims; d++) {
        size_t i;
        int petal;
        sb_uq_dim_info(s, nominal->npetals, d, &i, &petal, NULL, 0);
        const sb_uq_input *in = &s->input[i];
        double x0 = 0.0;
        sb_discard_get(nominal, petal, in->key, &x0);
        double v = sb_dist_quantile(&in->dist, x0, u[d]);
        if (sb_discard_set(c, petal, in->key, v, e, sizeof e) != SB_OK)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s = %.17g: %s", in->key, v, e);
    }
    for (int p = 0; p < c->npetals; p++)
        if (sb_design_validate(&c->petal[p], e, sizeof e) != SB_OK)
            return sb_fail(err, errlen, SB_ERR_INPUT, "petal %d: its design is not valid: %s",
                           p + 1, e);
    return SB_OK;
}

void sb_uq_table_free(sb_uq_table *t)
{
    sb_discard_metric_names_free(t->names);
    free(t->values);
    free(t->status);
    if (t->message)
        for (size_t r = 0; r < t->nrows; r++)
            free(t->message[r]);
    free(t->message);
    memset(t, 0, sizeof *t);
}

int sb_uq_table_column(const sb_uq_table *t, const char *name)
{
    for (size_t k = 0; k < t->nout; k++)
        if (!strcmp(t->names[k], name)) return (int)k;
    return -1;
}

typedef struct pool {
    const sb_uq_spec *spec;
    const sb_discard *nominal;
    const double *u;
    size_t dims;
    sb_uq_table *t;
    pthread_mutex_t lock;
    size_t next, done;
    int nomem;
    void (*progress)(size_t, size_t, void *);
    void *ud;
} pool;

/* One row: the discard at its point, its outputs (all NAN when it fails). */
static void eval_row(pool *p, size_t r, sb_discard *c, char *e)
{
    sb_uq_table *t = p->t;
    double *row = t->values + r * t->nout;
    for (size_t k = 0; k < t->nout; k++)
        row[k] = NAN;
    int st = sb_uq_discard_at(p->spec, p->nominal, p->u + r * p->dims, c, e, ROW_ERRLEN);
    sb_discard_result res;
    memset(&res, 0, sizeof res);
    if (st == SB_OK) st = sb_discard_run(c, 0, &res, e, ROW_ERRLEN);
    if (st == SB_OK)
        for (size_t k = 0; k < t->nout; k++)
            sb_discard_metric(&res, t->names[k], &row[k]);
    sb_discard_result_free(&res);
    t->status[r] = st;
    if (st != SB_OK) t->message[r] = strdup(e);
}

static void *worker_in_c(void *arg)
{
    pool *p = arg;
    sb_discard *c = malloc(sizeof *c);
    char *e = malloc(ROW_ERRLEN);
    if (!c || !e) {
        pthread_mutex_lock(&p->lock);
        p->nomem = 1;
        pthread_mutex_unlock(&p->lock);
    }
    for (;;) {
        pthread_mutex_lock(&p->lock);
        size_t r = p->next;
        int stop = p->nomem || r >= p->t->nrows;
        if (!stop) p->next++;
        pthread_mutex_unlock(&p->lock);
        if (stop) break;
        eval_row(p, r, c, e);
        if (p->t->status[r] == SB_ERR_INTERRUPTED) continue; /* stopped: not done */
        pthread_mutex_lock(&p->lock);
        p->done++;
        if (p->progress) p->progress(p->done, p->t->nrows, p->ud);
        pthread_mutex_unlock(&p->lock);
    }
    free(c);
    free(e);
    return NULL;
}

/* A thread of the pool: its numbers in the C locale, as its caller's (core/numloc.h). */
static void *worker(void *arg)
{
    SBI_IN_C_NUMBERS(void *, worker_in_c(arg));
}

static int table_alloc(sb_uq_table *t, size_t nrows, int npetals)
{
    memset(t, 0, sizeof *t);
    t->names = sb_discard_metric_names(npetals);
    if (!t->names) return SB_ERR_NOMEM;
    while (t->names[t->nout])
        t->nout++;
    t->nrows = nrows;
    t->values = malloc((nrows ? nrows : 1) * t->nout * sizeof *t->values);
    t->status = calloc(nrows ? nrows : 1, sizeof *t->status);
    t->message = calloc(nrows ? nrows : 1, sizeof *t->message);
    return t->values && t->status && t->message ? SB_OK : SB_ERR_NOMEM;
}

static int run_pool(pool *p, int jobs)
{
    if (jobs < 1) jobs = 1;
    if ((size_t)jobs > p->t->nrows) jobs = p->t->nrows ? (int)p->t->nrows : 1;
    pthread_t *th = malloc((size_t)jobs * sizeof *th);
    if (!th) return SB_ERR_NOMEM;
    int started = 0;
    for (int j = 0; j < jobs; j++)
        if (pthread_create(&th[j], NULL, worker, p) == 0) started++;
    if (started == 0) worker(p); /* no thread could start: run the rows here */
    for (int j = 0; j < started; j++)
        pthread_join(th[j], NULL);
    free(th);
    return p->nomem ? SB_ERR_NOMEM : SB_OK;
}

int sb_uq_evaluate(const sb_uq_spec *s, const sb_design *design, const double *u, size_t nrows,
                   int jobs, void (*progress)(size_t done, size_t total, void *ud), void *ud,
                   sb_uq_table *t, char *err, size_t errlen)
{
    sb_discard *nominal = malloc(sizeof *nominal);
    if (!nominal) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int st = sb_discard_build(&s->setup, design ? design : &s->design, nominal, err, errlen);
    if (st == SB_OK && table_alloc(t, nrows, nominal->npetals) != SB_OK)
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    if (st == SB_OK) {
        pool p = {
            s, nominal,  u, sb_uq_dims(s, nominal->npetals), t, PTHREAD_MUTEX_INITIALIZER, 0, 0,
            0, progress, ud};
        if (run_pool(&p, jobs) != SB_OK) st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        pthread_mutex_destroy(&p.lock);
    }
    free(nominal);
    return st;
}
