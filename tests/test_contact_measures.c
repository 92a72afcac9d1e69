/* test_contact_measures.c: the continuous contact measures of a run (kernel.h, docs/model.md
 * section 9): the penetration integral (the time integral of max(0, -clearance) of the contact
 * points, m s) and the minimum contact clearance (m).
 * Truth: the same runs by the fixed-step RK4 driver with a step 10x smaller than its default
 * and an output interval 50x finer (so its interpolation error is negligible) - a convergence
 * test of the CVODE run at its default output interval. The cases are a long contact (the
 * conventional petal in mode cg: the heel dips for 1.34 ms) and short touches of the front
 * point (the lift petal in mode heel, launched nose-down at 200, 1000 and 3000 deg/s: touches
 * of 6 us to 90 us, shorter than one to nine output intervals). Invariants: zero exactly when
 * there is no contact, bounded by depth x contact time, and the same under sb_run_metrics.
 * The contact impulse (mode contact: the time integral of the penalty force, N s), a quadrature
 * over the solver's steps: against the fine RK4 run (its own trapezoidal rule on every 2e-8 s
 * step, converged to 3e-6) for the long contact of the conventional petal and for contacts of
 * the lift petal of 4 to 10 us, shorter than one output interval (10 us), which the former
 * trapezoidal rule on the output samples reported as 0 or tens of % off; and against the
 * trapezoidal rule on the run's own samples at an output interval of 1 um (the same trajectory,
 * a quadrature of another kind). The peak contact force, taken at the quadrature's points as
 * well as the samples, against the fine RK4 run's. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "kernel_testutil.h"

static double metric(const sb_result *r, const char *name)
{
    double v = NAN;
    int reached = 0;
    assert_int_equal(sb_result_metric(r, name, &v, &reached), SB_OK);
    assert_true(reached);
    return v;
}

/* The CVODE run of d (its own output interval) and the fine RK4 run, to until_m. */
static void run_pair(sb_design *d, double until_m, sb_result *cv, sb_result *rk)
{
    d->run.until_downrange = until_m;
    run_ok(d, cv);
    sb_design f = *d;
    f.run.integrator = SB_INTEGRATOR_RK4;
    f.run.rk4_step = 2e-8;
    f.run.output_interval = 2e-4;
    f.run.max_steps = 1000000;
    run_ok(&f, rk);
}

static void check_case(const char *what, sb_design *d, double until_m, double tol_integral,
                       double tol_clear)
{
    sb_result cv, rk;
    run_pair(d, until_m, &cv, &rk);
    double pi_cv = metric(&cv, "penetration_integral_m_s");
    double pi_rk = metric(&rk, "penetration_integral_m_s");
    double mc_cv = metric(&cv, "min_contact_clearance_m");
    double mc_rk = metric(&rk, "min_contact_clearance_m");
    print_message("%-34s contact %.4g s: integral %.6e vs RK4 %.6e (%.1e), min clearance %.6e vs "
                  "%.6e (%.1e)\n",
                  what, cv.contact_time, pi_cv, pi_rk, fabs(pi_cv / pi_rk - 1), mc_cv, mc_rk,
                  fabs(mc_cv / mc_rk - 1));
    assert_true(cv.contact_time > 0 && pi_rk > 0 && mc_rk < 0);
    assert_true(fabs(pi_cv - pi_rk) <= tol_integral * pi_rk);
    assert_true(fabs(mc_cv - mc_rk) <= tol_clear * fabs(mc_rk));
    /* the integral lies below depth x contact time (and above 0) */
    assert_true(pi_cv <= -mc_cv * cv.contact_time * (1 + 1e-9));
    sb_result_free(&cv);
    sb_result_free(&rk);
}

static void long_heel_contact_matches_fine_rk4_to_1em3(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    check_case("conventional, cg (heel, 1.3 ms)", &d, 1.5, 1e-3, 1e-3); /* ends at 1.37 m */
}

static void short_front_touches_match_fine_rk4(void **st)
{
    (void)st;
    /* a touch shorter than an output interval (200 deg/s) to 1%, the others to 1e-3 */
    const double rates[] = {-200, -1000, -3000};
    const double tol[] = {1e-2, 1e-3, 1e-3};
    for (int k = 0; k < 3; k++) {
        sb_design d;
        load("lift", &d);
        /* mode cg, which does not enforce contact (mode heel, since the unilateral pivot, meets
         * a touch after the release with the penalty contact of mode contact) */
        d.run.mode = SB_MODE_CG;
        d.init.q = rates[k] * M_PI / 180;
        char what[64];
        snprintf(what, sizeof what, "lift, cg, q0 = %g deg/s (front)", rates[k]);
        check_case(what, &d, 0.3, tol[k], 1e-2); /* the touches end before 0.1 m */
    }
}

/* The impulse of the CVODE run against the fine RK4 run, to until_m. */
static void check_impulse(const char *what, sb_design *d, double until_m, double tol)
{
    sb_result cv, rk;
    d->run.mode = SB_MODE_CONTACT;
    run_pair(d, until_m, &cv, &rk);
    double j_cv = metric(&cv, "contact_impulse_Ns"), j_rk = metric(&rk, "contact_impulse_Ns");
    double f_cv = metric(&cv, "peak_contact_force_N"), f_rk = metric(&rk, "peak_contact_force_N");
    print_message("%-34s contact %.4g s (RK4 %.4g s): impulse %.6e vs RK4 %.6e (%.1e), peak %.5g "
                  "vs %.5g N (%.1e)\n",
                  what, cv.contact_time, rk.contact_time, j_cv, j_rk, fabs(j_cv / j_rk - 1), f_cv,
                  f_rk, fabs(f_cv / f_rk - 1));
    assert_true(cv.contact_time > 0 && j_rk > 0);
    assert_true(fabs(j_cv - j_rk) <= tol * j_rk);
    assert_true(fabs(f_cv - f_rk) <= 1e-2 * f_rk);
    sb_result_free(&cv);
    sb_result_free(&rk);
}

/* The peak force to 1e-2 (measured 1.8e-3 to 4.8e-3: sampled at the quadrature's points, RK4's at
 * its steps). The impulse of the long contact to 1e-3 (measured 1e-4); the short ones, which
 * start at the seated start, to 3e-3 (measured 1.2e-3 to 2.1e-3). Not the quadrature's error (the
 * next test checks it alone) but the seated start's: its first step, an RK4 step of 1e-3 output
 * interval (10 ns here), carries no contact force (the state at its end decides the contact), and
 * the trajectory keeps that 10 ns delay; at an output interval of 1 um the two runs agree to 2e-5.
 */
static void contact_impulse_matches_fine_rk4(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    check_impulse("conventional, contact (0.37 ms)", &d, 1.0, 1e-3);
    const double rates[] = {200, -1000, -3000};
    for (int k = 0; k < 3; k++) {
        load("lift", &d);
        d.init.q = rates[k] * M_PI / 180;
        char what[64];
        snprintf(what, sizeof what, "lift, contact, q0 = %g deg/s", rates[k]);
        check_impulse(what, &d, 0.1, 3e-3); /* the contacts end before 0.02 m */
    }
}

/* The quadrature alone: within one run, the trapezoidal rule on output samples 1 um (1 ns)
 * apart (from the onset on, located linearly between two samples: the damping term makes the
 * force jump there) agrees with the step quadrature to 2e-6 (measured 1.9e-7 and 3.5e-7). */
static void contact_impulse_matches_dense_samples(void **st)
{
    (void)st;
    const double rates[] = {200, -3000};
    for (int k = 0; k < 2; k++) {
        sb_design d;
        load("lift", &d);
        d.run.mode = SB_MODE_CONTACT;
        d.init.q = rates[k] * M_PI / 180;
        d.run.until_downrange = 0.02;
        d.run.output_interval = 1e-6;
        d.run.max_steps = 1000000;
        sb_result r;
        run_ok(&d, &r);
        double trap = 0.0;
        for (size_t i = 1; i < r.nsamples; i++) {
            const sb_sample *a = &r.samples[i - 1], *b = &r.samples[i];
            double ca = fmin(a->heel_clearance, a->front_clearance);
            double cb = fmin(b->heel_clearance, b->front_clearance);
            if (a->contact_force == 0.0 && b->contact_force > 0.0 && ca >= 0.0 && cb < 0.0) {
                /* the onset, where the damping term makes the force jump: from the crossing
                 * of zero (linear in the clearances) on */
                double t_on = a->t + ca / (ca - cb) * (b->t - a->t);
                trap += b->contact_force * (b->t - t_on);
            } else {
                trap += 0.5 * (a->contact_force + b->contact_force) * (b->t - a->t);
            }
        }
        double j = metric(&r, "contact_impulse_Ns");
        print_message("lift, contact, q0 = %g deg/s: impulse %.9e, dense samples %.9e (%.1e)\n",
                      rates[k], j, trap, fabs(j / trap - 1));
        assert_true(j > 0 && fabs(j - trap) <= 2e-6 * trap);
        sb_result_free(&r);
    }
}

/* No contact: both measures exactly 0; sb_run_metrics gives the same bits as sb_run. */
static void no_contact_gives_zero_and_metrics_run_agrees(void **st)
{
    (void)st;
    const char *names[] = {"lift", "lift-hole", "conventional"};
    for (int k = 0; k < 3; k++) {
        sb_design d;
        load(names[k], &d);
        d.run.until_downrange = 2.0;
        sb_result a, b;
        run_ok(&d, &a);
        char err[512];
        assert_int_equal(sb_run_metrics(&d, &b, err, sizeof err), SB_OK);
        double pa = metric(&a, "penetration_integral_m_s");
        assert_true(pa == metric(&b, "penetration_integral_m_s"));
        assert_true(metric(&a, "min_contact_clearance_m") == metric(&b, "min_contact_clearance_m"));
        if (a.contact_time == 0) {
            assert_true(pa == 0.0);
            assert_true(metric(&a, "min_contact_clearance_m") == 0.0);
        } else {
            assert_true(pa > 0.0);
        }
        sb_result_free(&a);
        sb_result_free(&b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(long_heel_contact_matches_fine_rk4_to_1em3),
        cmocka_unit_test(short_front_touches_match_fine_rk4),
        cmocka_unit_test(no_contact_gives_zero_and_metrics_run_agrees),
        cmocka_unit_test(contact_impulse_matches_fine_rk4),
        cmocka_unit_test(contact_impulse_matches_dense_samples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
