/* test_bounds.c: what bounds a run from outside its physics (kernel.h, design.h): a stop flag
 * ends a run of either integrator within a fraction of a second and is reported as an
 * interruption, the wall-time budget run.max_wall_s fails a run that takes longer, and the
 * objective records nothing of a run the flag stopped; the one table of ranges that the
 * command line's overrides use (sb_design_check_range), the hard upper bounds of run.max_steps
 * and of the output samples, and the integer keys; and that table's check of a design built or
 * changed in code, which every run makes (once: a caller that made it says so). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "kernel_testutil.h"
#include "sabot/design.h"
#include "sabot/kernel.h"
#include "sabot/objective.h"

/* The conventional petal run 1000 m at rtol 1e-14 (CVODE, about 0.8 s in Release), or with RK4
 * steps of 1e-10 s over 6 m (about 200 s): both far longer than the bounds tested. */
static void long_run(sb_design *d, sb_integrator integ)
{
    load("conventional", d);
    char err[256];
    int ok = 1;
    if (integ == SB_INTEGRATOR_CVODE) {
        ok &= sb_design_set_number(d, "run.until_downrange_m", 1000, err, sizeof err) == SB_OK;
        ok &= sb_design_set_number(d, "run.rtol", 1e-14, err, sizeof err) == SB_OK;
        ok &= sb_design_set_number(d, "run.atol_m", 1e-15, err, sizeof err) == SB_OK;
    } else {
        ok &= sb_design_set_number(d, "run.rk4_step_s", 1e-10, err, sizeof err) == SB_OK;
    }
    ok &= sb_design_set_number(d, "run.max_steps", 1e8, err, sizeof err) == SB_OK;
    assert_true(ok);
    d->run.integrator = integ;
    assert_int_equal(sb_design_validate(d, err, sizeof err), SB_OK);
}

/* A flag already set stops both integrators before they do anything worth a result. */
static void test_a_set_stop_flag_interrupts_at_once(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        sb_design d;
        long_run(&d, k ? SB_INTEGRATOR_RK4 : SB_INTEGRATOR_CVODE);
        atomic_int stop = 1;
        sb_run_opts o = {.stop = &stop};
        sb_result r;
        char err[256];
        assert_int_equal(sb_run_with(&d, &o, &r, err, sizeof err), SB_ERR_INTERRUPTED);
        assert_non_null(strstr(err, "interrupted at t = "));
        assert_true(r.wall_time < 0.5);
        sb_result_free(&r);
    }
}

typedef struct stopper {
    atomic_int *flag;
    double delay_s;
} stopper;

static void *set_later(void *arg)
{
    const stopper *s = arg;
    struct timespec ts = {0, (long)(s->delay_s * 1e9)};
    nanosleep(&ts, NULL);
    atomic_store(s->flag, 1);
    return NULL;
}

/* A flag set from another thread 50 ms into the run (as a signal handler would) stops it well
 * within a second: the run polls the flag every 64 right-hand sides. */
static void test_a_stop_flag_set_during_the_run_stops_it_within_a_second(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        sb_design d;
        long_run(&d, k ? SB_INTEGRATOR_RK4 : SB_INTEGRATOR_CVODE);
        atomic_int stop = 0;
        stopper s = {&stop, 0.05};
        pthread_t th;
        assert_int_equal(pthread_create(&th, NULL, set_later, &s), 0);
        sb_run_opts o = {.stop = &stop, .metrics_only = 1};
        sb_result r;
        char err[256];
        int rc = sb_run_with(&d, &o, &r, err, sizeof err);
        pthread_join(th, NULL);
        assert_int_equal(rc, SB_ERR_INTERRUPTED);
        assert_true(r.wall_time < 1.0); /* within a second of the flag (its own clock starts after
                                           the setup, so no lower bound: the setup may be slow) */
        /* what was computed stands: the run got some way, not to its end */
        assert_true(r.final_downrange < d.run.until_downrange);
        sb_result_free(&r);
    }
}

/* A run past run.max_wall_s fails as a solver failure that names the budget (so an optimiser
 * records a failed point and goes on), for both integrators. */
static void test_the_wall_time_budget_fails_a_longer_run(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        sb_design d;
        long_run(&d, k ? SB_INTEGRATOR_RK4 : SB_INTEGRATOR_CVODE);
        char err[256];
        assert_int_equal(sb_design_set_number(&d, "run.max_wall_s", 0.02, err, sizeof err), SB_OK);
        sb_result r;
        assert_int_equal(sb_run(&d, &r, err, sizeof err), SB_ERR_SOLVER);
        assert_non_null(strstr(err, "wall-time budget (run.max_wall_s = 0.02 s) spent at t = "));
        /* the budget is checked every 64 right-hand sides: it ends the run within ms of it */
        assert_true(r.wall_time >= 0.02 && r.wall_time < 0.5);
        sb_result_free(&r);
    }
}

/* The default budget is 60 s, and it is a design key with a range. */
static void test_max_wall_s_is_a_design_key_with_a_range(void **state)
{
    (void)state;
    sb_design d;
    load("lift-hole", &d);
    double v = 0;
    assert_int_equal(sb_design_get_number(&d, "run.max_wall_s", &v), SB_OK);
    assert_true(v == 60.0);
    char err[256];
    assert_int_equal(sb_design_check_range("run.max_wall_s", 0, err, sizeof err), SB_ERR_INPUT);
    assert_int_equal(sb_design_check_range("run.max_wall_s", 86400, err, sizeof err), SB_OK);
    assert_int_equal(sb_design_check_range("run.max_wall_s", 86401, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(err, "86401 out of range (allowed: [0.001, 86400], as run.max_wall_s)");
}

/* The ranges the command line checks are the file's: one table (--mach stopped at 30 while
 * flight.mach: 1e6 ran); run.max_steps has a hard upper bound. */
static void test_file_and_command_line_ranges_are_one_table(void **state)
{
    (void)state;
    static const struct {
        const char *key;
        double ok, bad;
    } cases[] = {
        {"flight.mach", 30, 1e6},        {"flight.mach", 1.0001, 1},
        {"run.rtol", 1e-14, 1e-15},      {"run.until_downrange_m", 1000, 1000.5},
        {"run.max_steps", 1e8, 1e8 + 1}, {"geometry.bore_radius_mm", 1000, 1e6},
        {"flight.T_inf_K", 5000, 1e5},   {"initial.q_degps", -1e7, 1e9},
    };
    char err[256];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (sb_design_check_range(cases[i].key, cases[i].ok, err, sizeof err) != SB_OK)
            fail_msg("%s = %g refused: %s", cases[i].key, cases[i].ok, err);
        assert_int_equal(sb_design_check_range(cases[i].key, cases[i].bad, err, sizeof err),
                         SB_ERR_INPUT);
        assert_non_null(strstr(err, cases[i].key));
    }
    /* the design file says the same */
    sb_design d;
    assert_int_equal(sb_design_load_string("name: m\ngeometry: {projectile_radius_mm: 4, "
                                           "bore_radius_mm: 12.5, petal_length_mm: 45, "
                                           "density_kg_m3: 2800, leading_edge: blunt, scoop: "
                                           "{position_mm: 0, radius_mm: 9, angle_deg: 35}}\n"
                                           "flight: {mach: 1.0e6, p_inf_Pa: 101325, T_inf_K: "
                                           "288.15}\n",
                                           "m.yaml", &d, err, sizeof err),
                     SB_ERR_INPUT);
    /* the value as the file writes it, as every file read by the key-table engine says it */
    assert_non_null(strstr(err, "m.yaml:3:16: error: flight.mach: 1.0e6 is out of range "
                                "(allowed: (1, 30])"));
}

/* A run keeps at most 100,000 output samples: the interval is refused, not the memory spent. */
static void test_output_samples_are_bounded(void **state)
{
    (void)state;
    sb_design d;
    load("lift-hole", &d);
    char err[512];
    assert_int_equal(sb_design_set_number(&d, "run.until_downrange_m", 1000, err, sizeof err),
                     SB_OK);
    assert_int_equal(sb_design_set_number(&d, "run.output_interval_m", 0.01, err, sizeof err),
                     SB_OK);
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_OK); /* exactly 100,000 */
    assert_int_equal(sb_design_set_number(&d, "run.output_interval_m", 0.009, err, sizeof err),
                     SB_OK);
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "run.output_interval_m: 0.009 m gives 1.11e+05 output samples"));
}

static void test_integer_keys_are_known(void **state)
{
    (void)state;
    assert_true(sb_design_key_is_integer("run.max_steps"));
    assert_true(sb_design_key_is_integer("model.max_reflection_cells"));
    assert_false(sb_design_key_is_integer("run.max_wall_s"));
    assert_false(sb_design_key_is_integer("flight.mach"));
    assert_false(sb_design_key_is_integer("no.such.key"));
}

/* The one table applies to a design built or changed in code, not only to files: every run
 * (sb_run, sb_run_metrics, sb_run_with with either integrator) and sb_compute_coeffs refuse an
 * invalid design at once, before any work (no step, no right-hand side, no sample), with
 * SB_ERR_INPUT and the check's message naming the key. The expected messages are written out
 * from the design file's table (flight.mach in (1, 30], run.max_steps in [100, 1e8], at most
 * 100,000 output samples), not taken from the validator. */
static void mach_1e6(sb_design *d)
{
    d->flight.mach = 1e6;
}
static void max_steps_negative(sb_design *d)
{
    d->run.max_steps = -5;
}
static void a_billion_samples(sb_design *d)
{
    d->run.until_downrange = 1000.0; /* both in range: their ratio is not */
    d->run.output_interval = 1e-6;
}
static void length_nan(sb_design *d)
{
    d->geom.L = NAN;
}

static void test_a_run_refuses_an_invalid_design_built_in_code(void **state)
{
    (void)state;
    static const struct {
        void (*mutate)(sb_design *d);
        const char *msg;
    } cases[] = {
        {mach_1e6,
         "design 'default': error: flight.mach: 1e+06 is out of range (allowed: (1, 30])"},
        {max_steps_negative,
         "design 'default': error: run.max_steps: -5 is out of range (allowed: [100, 1e+08])"},
        {a_billion_samples,
         "design 'default': error: run.output_interval_m: 1e-06 m gives 1e+09 output samples over "
         "run.until_downrange_m = 1000 m (allowed: at most 100000 samples, an interval >= 0.01 "
         "m)"},
        {length_nan, "design 'default': error: geometry.petal_length_mm: not a finite number "
                     "(allowed: [0.01, 1000])"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        for (int entry = 0; entry < 4; entry++) {
            sb_design d;
            sb_design_defaults(&d); /* valid: name "default", no source file */
            cases[i].mutate(&d);
            if (entry == 3) d.run.integrator = SB_INTEGRATOR_RK4;
            sb_result r;
            char err[512] = "";
            sb_run_opts o = {.metrics_only = entry == 2};
            int rc = entry == 0   ? sb_run(&d, &r, err, sizeof err)
                     : entry == 1 ? sb_run_metrics(&d, &r, err, sizeof err)
                                  : sb_run_with(&d, &o, &r, err, sizeof err);
            if (rc != SB_ERR_INPUT || strcmp(err, cases[i].msg) != 0)
                fail_msg("case %zu, entry %d: rc %d, '%s' (want '%s')", i, entry, rc, err,
                         cases[i].msg);
            assert_int_equal(r.rhs_evals, 0);
            assert_int_equal(r.steps, 0);
            assert_int_equal(r.nsamples, 0);
            sb_result_free(&r);
        }
        sb_design d;
        sb_design_defaults(&d);
        cases[i].mutate(&d);
        sb_coeffs c;
        char err[512] = "";
        assert_int_equal(sb_compute_coeffs(&d, &c, err, sizeof err), SB_ERR_INPUT);
        assert_string_equal(err, cases[i].msg);
    }
    /* a design from a file, changed in code: the message starts with the file it came from */
    sb_design d;
    load("lift-hole", &d);
    d.flight.mach = 1e6;
    sb_result r;
    char err[1024] = "";
    assert_int_equal(sb_run(&d, &r, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "lift-hole.yaml: error: flight.mach: 1e+06 is out of range"));
    sb_result_free(&r);
}

/* A caller that has checked the design itself says so (sb_run_opts.validated, what the
 * objective does): the run then skips its own check and gives the same result bit for bit. */
static void test_a_validated_run_is_the_same_run(void **state)
{
    (void)state;
    static const char *const names[] = {"conventional", "lift-hole"};
    for (size_t i = 0; i < 2; i++) {
        sb_design d;
        load(names[i], &d);
        d.run.mode = i ? SB_MODE_CONTACT : SB_MODE_HEEL;
        char err[1024];
        assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_OK);
        sb_result a, b;
        sb_run_opts checked = {.metrics_only = 1}, trusted = {.metrics_only = 1, .validated = 1};
        assert_int_equal(sb_run_with(&d, &checked, &a, err, sizeof err), SB_OK);
        assert_int_equal(sb_run_with(&d, &trusted, &b, err, sizeof err), SB_OK);
        assert_int_equal(a.nsamples, b.nsamples);
        assert_int_equal(a.rhs_evals, b.rhs_evals);
        assert_memory_equal(&a.mp, &b.mp, sizeof a.mp);
        for (size_t k = 0; k < a.nsamples; k++) { /* the doubles, then the ints (no padding) */
            assert_memory_equal(&a.samples[k], &b.samples[k], offsetof(sb_sample, pinned));
            assert_int_equal(a.samples[k].pinned, b.samples[k].pinned);
            assert_int_equal(a.samples[k].regime, b.samples[k].regime);
            assert_int_equal(a.samples[k].reflections, b.samples[k].reflections);
        }
        assert_same_metrics(&a, &b, names[i]);
        sb_result_free(&a);
        sb_result_free(&b);
    }
}

/* The library never prints: SUNDIALS' own error message goes into the caller's err. A design
 * that skips the check (validated set, a contract the header says the caller keeps) with a
 * negative output interval makes CVODE refuse its maximum step; its message, which CVODE's
 * default handler prints to stderr, must be in err and stderr must stay empty. */
static void test_a_cvode_error_reaches_err_not_stderr(void **state)
{
    (void)state;
    sb_design d;
    load("conventional", &d);
    d.run.output_interval = -1;
    char err[1024] = "";
    sb_result r;
    sb_run_opts trusted = {.metrics_only = 1, .validated = 1};
    fflush(stderr);
    FILE *cap = tmpfile();
    assert_non_null(cap);
    int saved = dup(fileno(stderr));
    assert_true(saved >= 0);
    assert_true(dup2(fileno(cap), fileno(stderr)) >= 0);
    int st = sb_run_with(&d, &trusted, &r, err, sizeof err);
    fflush(stderr);
    assert_true(dup2(saved, fileno(stderr)) >= 0);
    close(saved);
    long printed = ftell(cap) >= 0 ? (fseek(cap, 0, SEEK_END), ftell(cap)) : -1;
    fclose(cap);
    sb_result_free(&r); /* a failed run holds what it computed (kernel.h): freed too */
    print_message("status %d, err: %s; %ld bytes on stderr\n", st, err, printed);
    assert_int_not_equal(st, SB_OK);
    assert_non_null(strstr(err, "CVodeSetMaxStep"));
    assert_non_null(strstr(err, "hmax < 0 illegal"));
    assert_int_equal(printed, 0);
}

/* An objective evaluation the stop flag ends records nothing: it returns SB_ERR_INTERRUPTED
 * (the optimiser and the journal then stop instead of storing a failed point). */
static void test_an_interrupted_evaluation_is_not_a_result(void **state)
{
    (void)state;
    const char *src = getenv("SABOT_SOURCE_DIR");
    char text[1024], err[1024];
    snprintf(text, sizeof text,
             "name: t\nbase_design: %s/designs/lift-hole.yaml\nvariables:\n"
             "  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0136}\n"
             "objective:\n  contact_time_s: {weight: 1, scale: 1.0e-3}\n"
             "penalties: {infeasible: 100, kernel_failure: 100}\n"
             "method: {algorithm: LN_COBYLA, maxeval: 10}\n",
             src ? src : ".");
    sb_objective *o = NULL;
    assert_int_equal(sb_objective_load_string(text, "t.yaml", ".", &o, err, sizeof err), SB_OK);
    atomic_int stop = 1;
    sb_objective_set_stop(o, &stop);
    double x = 0.0136, metrics[64], margins[64];
    int reached[64];
    sb_eval ev = {.task = 0, .index = 0, .x = &x};
    ev.metrics = metrics;
    ev.reached = reached;
    ev.margins = margins;
    assert_int_equal(sb_objective_evaluate(&ev, o), SB_ERR_INTERRUPTED);
    assert_non_null(strstr(ev.reason, "interrupted"));
    atomic_store(&stop, 0); /* the same point runs once the flag is down */
    assert_int_equal(sb_objective_evaluate(&ev, o), SB_OK);
    assert_int_equal(ev.status, SB_EVAL_OK);
    sb_objective_free(o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_set_stop_flag_interrupts_at_once),
        cmocka_unit_test(test_a_stop_flag_set_during_the_run_stops_it_within_a_second),
        cmocka_unit_test(test_the_wall_time_budget_fails_a_longer_run),
        cmocka_unit_test(test_max_wall_s_is_a_design_key_with_a_range),
        cmocka_unit_test(test_a_run_refuses_an_invalid_design_built_in_code),
        cmocka_unit_test(test_a_validated_run_is_the_same_run),
        cmocka_unit_test(test_a_cvode_error_reaches_err_not_stderr),
        cmocka_unit_test(test_file_and_command_line_ranges_are_one_table),
        cmocka_unit_test(test_output_samples_are_bounded),
        cmocka_unit_test(test_integer_keys_are_known),
        cmocka_unit_test(test_an_interrupted_evaluation_is_not_a_result),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
