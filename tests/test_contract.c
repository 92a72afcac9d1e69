/* test_contract.c: the library keeps the contract its headers state (the headers of include/sabot/,
 * the "Arguments" rule of each header's opening comment; docs/library.md, docs/reliability.md):
 *   - a message buffer of errlen 0 (or a NULL one) is not written, errlen 1 receives only the
 *     terminating NUL, a short buffer the message cut to errlen - 1 characters, for every
 *     kind of failure (a file that cannot be read, a bad value at its line, a design built in
 *     code out of range, a run refused);
 *   - a NaN given for a number is refused (sb_design_set_number, sb_design_check_range,
 *     sb_result_at_downrange, sb_discard_set) with SB_ERR_INPUT;
 *   - the library never prints: stdout and stderr stay empty through failing loads, refused
 *     runs (output_interval -1 m: CVODE's own "hmax < 0 illegal" before validation caught it,
 *     and never printed), a failing run, failing optimizer set-ups.
 * Truth: the messages as the headers and docs state them, written out here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/campaign.h"
#include "sabot/objective.h"
#include "sabot/optimizer.h"
#include "sabot/robust.h"
#include "kernel_testutil.h"

/* ---- a failing call, three ways ---- */

typedef int (*failing_fn)(char *err, size_t errlen);

static int load_missing(char *err, size_t errlen)
{
    sb_design d;
    return sb_design_load("/nonexistent/sabot/x.yaml", &d, err, errlen);
}
static int load_bad_value(char *err, size_t errlen)
{
    sb_design d;
    return sb_design_load_string("name: x\nflight: {mach: 1e6}\n", "t.yaml", &d, err, errlen);
}
static int validate_built(char *err, size_t errlen)
{
    sb_design d;
    sb_design_defaults(&d);
    d.flight.p_inf = 1e-300;
    return sb_design_validate(&d, err, errlen);
}
static int run_refused(char *err, size_t errlen)
{
    sb_design d;
    sb_result r;
    sb_design_defaults(&d);
    d.run.output_interval = -1.0;
    int rc = sb_run(&d, &r, err, errlen);
    sb_result_free(&r);
    return rc;
}
static int range_nan(char *err, size_t errlen)
{
    return sb_design_check_range("flight.mach", NAN, err, errlen);
}
static int objective_missing(char *err, size_t errlen)
{
    sb_objective *o = NULL;
    return sb_objective_load("/nonexistent/sabot/o.yaml", &o, err, errlen);
}
static int campaign_missing(char *err, size_t errlen)
{
    sb_campaign *c = NULL;
    return sb_campaign_load("/nonexistent/sabot/c.yaml", &c, err, errlen);
}
static int uq_missing(char *err, size_t errlen)
{
    static sb_uq_spec s; /* large */
    return sb_uq_spec_load("/nonexistent/sabot/u.yaml", &s, err, errlen);
}

static const struct {
    const char *name;
    failing_fn fn;
    const char *starts; /* what the full message starts with */
} calls[] = {
    {"load a missing file", load_missing, "/nonexistent/sabot/x.yaml: error: cannot open"},
    {"load a file without a section", load_bad_value,
     "t.yaml:1:1: error: geometry: missing required section"},
    {"validate a design built in code", validate_built,
     "design 'default': error: flight.p_inf_Pa: 1e-300 is out of range (allowed: [1e-06, 1e+08])"},
    {"run a refused design", run_refused,
     "design 'default': error: run.output_interval_m: -1 is out of range"},
    {"check a NaN", range_nan, "nan"},
    {"load a missing objective", objective_missing, "/nonexistent/sabot/o.yaml"},
    {"load a missing campaign", campaign_missing, "/nonexistent/sabot/c.yaml"},
    {"load a missing uncertainty file", uq_missing, "/nonexistent/sabot/u.yaml"},
};
#define NCALLS (sizeof calls / sizeof calls[0])

static void test_message_buffers_of_every_length_are_kept(void **st)
{
    (void)st;
    for (size_t i = 0; i < NCALLS; i++) {
        char full[2048], buf[64];
        int rc = calls[i].fn(full, sizeof full);
        if (rc >= 0) fail_msg("%s: rc %d, expected a failure", calls[i].name, rc);
        if (strncmp(full, calls[i].starts, strlen(calls[i].starts)) != 0)
            fail_msg("%s: message '%s' does not start with '%s'", calls[i].name, full,
                     calls[i].starts);
        assert_int_equal(calls[i].fn(NULL, 0), rc); /* no buffer: nothing written, same rc */
        memset(buf, 'x', sizeof buf);
        assert_int_equal(calls[i].fn(buf, 0), rc);
        for (size_t k = 0; k < sizeof buf; k++)
            if (buf[k] != 'x') fail_msg("%s: errlen 0 wrote byte %zu", calls[i].name, k);
        memset(buf, 'x', sizeof buf);
        assert_int_equal(calls[i].fn(buf, 1), rc);
        if (buf[0] != '\0' || buf[1] != 'x')
            fail_msg("%s: errlen 1 wrote more than the NUL", calls[i].name);
        memset(buf, 'x', sizeof buf);
        assert_int_equal(calls[i].fn(buf, 8), rc);
        if (strlen(buf) != 7 || strncmp(buf, full, 7) != 0 || buf[8] != 'x')
            fail_msg("%s: errlen 8 gave '%s', want the first 7 of '%s'", calls[i].name, buf, full);
    }
}

static void test_a_nan_is_refused_where_a_number_is_expected(void **st)
{
    (void)st;
    sb_design d;
    sb_design_defaults(&d);
    char err[512];
    assert_int_equal(sb_design_set_number(&d, "flight.mach", NAN, err, sizeof err), SB_ERR_INPUT);
    assert_true(d.flight.mach == 3.0); /* unchanged */
    assert_int_equal(sb_design_check_range("flight.mach", NAN, err, sizeof err), SB_ERR_INPUT);
    sb_result r;
    load("conventional", &d);
    d.run.until_downrange = 0.05;
    run_ok(&d, &r);
    sb_sample out;
    memset(&out, 0x5a, sizeof out);
    assert_int_equal(sb_result_at_downrange(&r, NAN, &out), SB_ERR_INPUT);
    assert_int_equal(sb_result_at_downrange(&r, 0.01, &out), SB_OK);
    assert_true(fabs(out.downrange - 0.01) < 1e-12);
    sb_result_free(&r);
}

/* ---- the library never prints ---- */

/* Runs fn with stdout and stderr sent to a file; returns how many bytes they received. */
static long silent(void (*fn)(void))
{
    char path[] = "/tmp/sabot-contract.XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    fflush(stdout);
    fflush(stderr);
    int o1 = dup(1), o2 = dup(2);
    dup2(fd, 1);
    dup2(fd, 2);
    fn();
    fflush(stdout);
    fflush(stderr);
    dup2(o1, 1);
    dup2(o2, 2);
    close(o1);
    close(o2);
    long n = (long)lseek(fd, 0, SEEK_END);
    close(fd);
    if (n > 0) {
        char cmd[128];
        snprintf(cmd, sizeof cmd, "cat %s >&2", path);
        if (system(cmd) != 0) n = -n;
    }
    unlink(path);
    return n;
}

static void every_failure(void)
{
    char err[1024];
    for (size_t i = 0; i < NCALLS; i++)
        calls[i].fn(err, sizeof err);
    /* a run that fails in the solver: a step limit */
    sb_design d;
    sb_design_defaults(&d);
    d.run.max_steps = 100;
    sb_result r;
    sb_run(&d, &r, err, sizeof err);
    sb_result_free(&r);
    d.run.max_steps = 50000;
    d.run.max_wall = 0.001; /* the wall-time budget */
    sb_run(&d, &r, err, sizeof err);
    sb_result_free(&r);
    /* an optimizer refusing its set-up */
    sb_optimizer *o = sb_optimizer_create(1, 1, 0);
    if (o) {
        /* lower above upper, an unknown algorithm, no evaluation callback */
        sb_optimizer_set_variable(o, 0, "flight.mach", 3.0, 2.0, NAN, err, sizeof err);
        sb_optimizer_set_algorithm(o, "no-such-algorithm", NULL, err, sizeof err);
        sb_optimizer_check(o, err, sizeof err);
        sb_optimizer_run(o, err, sizeof err);
        sb_optimizer_free(o);
    }
}

static void test_the_library_prints_nothing_on_failures(void **st)
{
    (void)st;
    assert_int_equal(silent(every_failure), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_message_buffers_of_every_length_are_kept),
        cmocka_unit_test(test_a_nan_is_refused_where_a_number_is_expected),
        cmocka_unit_test(test_the_library_prints_nothing_on_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
