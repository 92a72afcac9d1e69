/* test_contact_measures.c: the continuous contact measures of a run (kernel.h, docs/model.md
 * section 9): the penetration integral (the time integral of max(0, -clearance) of the contact
 * points, m s) and the minimum contact clearance (m).
 * Truth: the same runs by the fixed-step RK4 driver with a step 10x smaller than its default
 * and an output interval 50x finer (so its interpolation error is negligible) - a convergence
 * test of the CVODE run at its default output interval. The cases are a long contact (the
 * conventional petal in mode cg: the heel dips for 1.34 ms) and short touches of the front
 * point (the lift petal in mode heel, launched nose-down at 200, 1000 and 3000 deg/s: touches
 * of 6 us to 90 us, shorter than one to nine output intervals). Invariants: zero exactly when
 * there is no contact, bounded by depth x contact time, and the same under sb_run_metrics. */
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
        d.run.mode = SB_MODE_HEEL;
        d.init.q = rates[k] * M_PI / 180;
        char what[64];
        snprintf(what, sizeof what, "lift, heel, q0 = %g deg/s (front)", rates[k]);
        check_case(what, &d, 0.3, tol[k], 1e-2); /* the touches end before 0.1 m */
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
