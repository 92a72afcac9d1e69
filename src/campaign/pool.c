/* pool.c: the thread pool of a campaign run: o->jobs threads (the calling one among them)
 * take the tasks of a phase in index order from an atomic counter, skipping those the task
 * filter gives to another MPI rank; after the join, the tasks' status is folded into their
 * studies in task order (so the first error reported does not depend on the threads).
 * Depends on campaign_impl.h (task, sbi_study_run_task) and pthreads. */
#include "campaign/campaign_impl.h"
#include "core/numloc.h"

#include <assert.h>
#include <stdio.h>

#define POOL_MAX_THREADS 256

typedef struct pool {
    crun *r;
    task *tasks;
    size_t n;
    int phase;
    atomic_size_t next;
} pool;

static void *worker_in_c(void *arg)
{
    pool *p = arg;
    for (;;) {
        size_t i = atomic_fetch_add(&p->next, 1);
        if (i >= p->n) break;
        const crun *r = p->r;
        if (r->keep && !r->keep(p->phase, i, r->keep_ud)) continue; /* another rank's */
        sbi_study_run_task(p->r, &p->tasks[i]);
    }
    return NULL;
}

/* A thread of the pool: its numbers in the C locale, as its caller's (core/numloc.h). */
static void *worker(void *arg)
{
    SBI_IN_C_NUMBERS(void *, worker_in_c(arg));
}

void sbi_pool_run(crun *r, task *tasks, size_t n, int phase)
{
    if (n == 0) return;
    assert(r && r->o && tasks);
    pool p;
    p.r = r;
    p.phase = phase;
    p.tasks = tasks;
    p.n = n;
    atomic_init(&p.next, 0);
    size_t nt = (size_t)(r->o->jobs > 0 ? r->o->jobs : 1);
    if (nt > n) nt = n;
    if (nt > POOL_MAX_THREADS) nt = POOL_MAX_THREADS;
    pthread_t th[POOL_MAX_THREADS];
    size_t started = 0;
    for (size_t i = 1; i < nt; i++)
        if (pthread_create(&th[started], NULL, worker, &p) == 0) started++;
    worker(&p); /* the calling thread works too */
    for (size_t i = 0; i < started; i++)
        pthread_join(th[i], NULL);
    for (size_t i = 0; i < n; i++) {
        task *t = &tasks[i];
        study *s = t->s;
        assert(s); /* every task belongs to a study */
        if (t->t_end > s->t_end) s->t_end = t->t_end;
        if (t->status == SB_ERR_INTERRUPTED) {
            s->interrupted = 1;
        } else if (t->status != SB_OK && !s->failed) {
            s->failed = 1;
            snprintf(s->message, sizeof s->message, "%s", t->err);
        }
    }
}
