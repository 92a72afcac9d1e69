/* kernel_testutil.h: helpers shared by the kernel's cmocka tests (include after cmocka.h):
 * whether the suite runs under the sanitizers, loading a shipped design by name, running a
 * trajectory that must succeed, comparing two runs' metrics bit for bit, and a trajectory for
 * a thread. Static functions: each test program
 * gets its own copy. */
#ifndef SB_KERNEL_TESTUTIL_H
#define SB_KERNEL_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/kernel.h"

/* got within a relative tolerance tol of want (want = 0: within 1e-300); fails the test with
 * both values and the error. */
static inline void assert_rel(double got, double want, double tol, const char *what)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= tol)) {
        print_error("%s: got %.17g, want %.17g (relative error %.3g > %.3g)\n", what, got, want,
                    err, tol);
        fail();
    }
}

/* got within an absolute tolerance tol of want. */
static inline void assert_abs(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s: got %.17g, want %.17g (|error| %.3g > %.3g)\n", what, got, want,
                    fabs(got - want), tol);
        fail();
    }
}

/* SABOT_SANITIZED is set when the suite runs under ASan + UBSan (everything ~5x slower). */
static inline int sanitized(void)
{
    return getenv("SABOT_SANITIZED") != NULL;
}

/* designs/NAME.yaml under SABOT_SOURCE_DIR (or the working folder); fails the test if it does
 * not load. */
static inline void load(const char *name, sb_design *d)
{
    char path[512], err[1024];
    const char *src = getenv("SABOT_SOURCE_DIR");
    snprintf(path, sizeof path, "%s/designs/%s.yaml", src ? src : ".", name);
    if (sb_design_load(path, d, err, sizeof err) != SB_OK) {
        print_error("%s\n", err);
        fail();
    }
}

/* sb_run that must succeed: on failure the design, mode, integrator and reason are printed. */
static inline void run_ok(const sb_design *d, sb_result *r)
{
    char err[1024];
    int rc = sb_run(d, r, err, sizeof err);
    if (rc != SB_OK) {
        print_error("sb_run(%s, mode %s, %s): %s\n", d->name, sb_mode_name(d->run.mode),
                    sb_integrator_name(d->run.integrator), err);
        sb_result_free(r);
        fail();
    }
}

/* Every metric of a and b the same, bit for bit, and as reached; what names the runs in a
 * failure's message. */
static inline void assert_same_metrics(const sb_result *a, const sb_result *b, const char *what)
{
    for (const char *const *m = sb_metric_names(); *m; m++) {
        double va, vb;
        int ra, rb;
        assert_int_equal(sb_result_metric(a, *m, &va, &ra), SB_OK);
        assert_int_equal(sb_result_metric(b, *m, &vb, &rb), SB_OK);
        assert_int_equal(ra, rb);
        if (memcmp(&va, &vb, sizeof va) != 0) {
            print_error("%s %s: %.17g vs %.17g\n", what, *m, va, vb);
            fail();
        }
    }
}

/* A trajectory for a thread of its own: the design in, the result and the status out
 * (metrics_only: sb_run_metrics, as an optimiser runs the kernel; 0: sb_run), on the train
 * table `table` (NULL: the default one). */
typedef struct run_job {
    sb_design d;
    sb_result r;
    int rc, metrics_only;
    sb_train_table *table;
} run_job;

static inline void *run_job_thread(void *arg)
{
    run_job *j = arg;
    char err[1024];
    if (j->table) {
        const sb_run_opts o = {.metrics_only = j->metrics_only, .train_table = j->table};
        j->rc = sb_run_with(&j->d, &o, &j->r, err, sizeof err);
    } else
        j->rc = j->metrics_only ? sb_run_metrics(&j->d, &j->r, err, sizeof err)
                                : sb_run(&j->d, &j->r, err, sizeof err);
    return NULL;
}

#endif
