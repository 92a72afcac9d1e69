/* test_whole_flight.c: the properties of revision 4 of the model (docs/model.md, "revision 4")
 * that are measured on whole trajectories of the shipped designs:
 * - near-field neutrality: the far-field blends (the gap model's proximity weight, the chambers'
 *   exposure, the side faces, the ring underside and the webs; model.far_field) move contact
 *   time and separation distance by less than 1 % in every mode;
 * - the sealed gap (model.gap_venting none) of the conventional petal and HVP_016 runs to the
 *   end in every mode in fewer than 2,000 steps (revision 3 chattered to the step limit);
 * - convergence: every metric of the 12 shipped runs at rtol 1e-6 and 1e-8 within 0.1 % of rtol
 *   1e-10 (the default, 1e-5, against 1e-11: tests/test_kernel.c), and fixed-step RK4 (1e-7 s)
 *   against CVODE at rtol 1e-10 within 0.1 % in mode cg.
 * Floors of the relative differences: contact time 1 us, distances 1 mm, angles 0.01 deg,
 * velocity 1 mm/s; mode heel's contact time 0.1 % or 1 us (the grazing re-contact after the
 * pivot's release, tests/test_kernel.c). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "kernel_testutil.h"

static const char *const designs[4] = {"conventional", "lift", "lift-hole", "hvp016"};

/* The metrics compared, with their floors. */
enum { M_CONTACT, M_SEP, M_TH_SEP, M_TH, M_VLOST, NMET };
static const char *const met_name[NMET] = {"contact time", "separation distance",
                                           "max pitch to separation", "max pitch",
                                           "axial velocity lost"};
static const double met_floor[NMET] = {1e-6, 1e-3, 1e-2, 1e-2, 1e-3};

static void metrics_of(const sb_result *r, double *v)
{
    v[M_CONTACT] = r->contact_time;
    v[M_SEP] = r->separation_reached ? r->separation_distance : NAN;
    v[M_TH_SEP] = r->max_theta_to_sep * 180.0 / M_PI;
    v[M_TH] = r->max_theta * 180.0 / M_PI;
    v[M_VLOST] = r->axial_velocity_lost;
}

static void run_metrics(const sb_design *d, double *v, long *steps)
{
    sb_result r;
    char err[1024];
    if (sb_run_metrics(d, &r, err, sizeof err) != SB_OK) {
        print_error("%s mode %s: %s\n", d->name, sb_mode_name(d->run.mode), err);
        fail();
    }
    metrics_of(&r, v);
    if (steps) *steps = r.steps;
    sb_result_free(&r);
}

/* |a - b| / max(|b|, floor) for metric q; both unreached separations compare equal. */
static double rel(int q, double a, double b)
{
    if (isnan(a) || isnan(b)) return isnan(a) && isnan(b) ? 0.0 : INFINITY;
    return fabs(a - b) / fmax(fabs(b), met_floor[q]);
}

/* a against the reference b within tol on the metrics selected by mask, worst into *worst;
 * mode heel's contact time within tol or 1 us. */
static void check_close(const char *what, const char *design, sb_mode mode, const double *a,
                        const double *b, double tol, unsigned mask, double *worst)
{
    for (int q = 0; q < NMET; q++) {
        if (!(mask & (1u << q))) continue;
        double e = rel(q, a[q], b[q]);
        if (mode == SB_MODE_HEEL && q == M_CONTACT && fabs(a[q] - b[q]) <= 1e-6) e = 0.0;
        if (e > *worst) *worst = e;
        if (!(e <= tol)) {
            print_error("%s: %s %s %s: %.10g vs %.10g (relative %.3g > %g)\n", what, design,
                        sb_mode_name(mode), met_name[q], a[q], b[q], e, tol);
            fail();
        }
    }
}

/* The far-field blends switched off and on (10.8): contact time and separation within 1 %. */
static void test_far_field_blends_leave_the_near_field_within_1_percent(void **st)
{
    (void)st;
    double worst = 0.0;
    for (int k = 0; k < 4; k++)
        for (int m = 0; m < 3; m++) {
            if (sanitized() && m != 0) continue;
            sb_design d;
            load(designs[k], &d);
            d.run.mode = (sb_mode)m;
            double on[NMET], off[NMET];
            run_metrics(&d, on, NULL);
            d.model.far_field = 0;
            run_metrics(&d, off, NULL);
            print_message("%-12s %-7s far field on / off: contact %.6g / %.6g ms, separation "
                          "%.6g / %.6g m\n",
                          designs[k], sb_mode_name((sb_mode)m), on[M_CONTACT] * 1e3,
                          off[M_CONTACT] * 1e3, on[M_SEP], off[M_SEP]);
            check_close("far field on vs off", designs[k], (sb_mode)m, on, off, 1e-2,
                        (1u << M_CONTACT) | (1u << M_SEP), &worst);
        }
    print_message("near-field neutrality: worst relative change %.3g (allowed 1e-2)\n", worst);
}

/* The sealed gap completes in every mode, in fewer than 2,000 steps. */
static void test_sealed_gap_runs_to_the_end_in_every_mode(void **st)
{
    (void)st;
    const char *const sealed[2] = {"conventional", "hvp016"};
    for (int k = 0; k < 2; k++)
        for (int m = 0; m < 3; m++) {
            sb_design d;
            load(sealed[k], &d);
            d.model.venting = SB_VENT_NONE;
            d.run.mode = (sb_mode)m;
            sb_result r;
            run_ok(&d, &r);
            print_message("%-12s %-7s sealed: %ld steps, %ld events, contact %.4g ms, separation "
                          "%.4g m, end %.3g m\n",
                          sealed[k], sb_mode_name((sb_mode)m), r.steps, r.events,
                          r.contact_time * 1e3, r.separation_distance, r.final_downrange);
            assert_true(fabs(r.final_downrange - d.run.until_downrange) <=
                        1e-9 * d.run.until_downrange);
            assert_true(r.steps < 2000);
            sb_result_free(&r);
        }
}

/* Every metric at rtol 1e-6 and 1e-8 within 0.1 % of rtol 1e-10 (atol 1e-12 m for the
 * reference), the 12 shipped runs. */
static void test_metrics_converge_from_rtol_1e_6_to_1e_10(void **st)
{
    (void)st;
    double worst = 0.0;
    const double rtols[2] = {1e-6, 1e-8};
    for (int k = 0; k < 4; k++)
        for (int m = 0; m < 3; m++) {
            if (sanitized() && m != 0) continue;
            sb_design d;
            load(designs[k], &d);
            d.run.mode = (sb_mode)m;
            double ref[NMET], v[NMET];
            d.run.rtol = 1e-10;
            d.run.atol_length = 1e-12;
            run_metrics(&d, ref, NULL);
            load(designs[k], &d);
            d.run.mode = (sb_mode)m;
            for (int i = 0; i < 2; i++) {
                d.run.rtol = rtols[i];
                run_metrics(&d, v, NULL);
                check_close(i ? "rtol 1e-8 vs 1e-10" : "rtol 1e-6 vs 1e-10", designs[k], (sb_mode)m,
                            v, ref, 1e-3, (1u << NMET) - 1, &worst);
            }
        }
    print_message("rtol 1e-6 and 1e-8 against 1e-10: worst relative difference %.3g\n", worst);
}

/* Fixed-step RK4 at 1e-7 s against CVODE at rtol 1e-10, mode cg, the four designs (measured
 * at 5e-8 s: within 5.5e-5 on every metric of the 12 runs). */
static void test_rk4_agrees_with_cvode_within_0p1_percent(void **st)
{
    (void)st;
    double worst = 0.0;
    for (int k = 0; k < 4; k++) {
        if (sanitized() && k != 1) continue;
        sb_design d;
        load(designs[k], &d);
        double ref[NMET], v[NMET];
        d.run.rtol = 1e-10;
        d.run.atol_length = 1e-12;
        run_metrics(&d, ref, NULL);
        load(designs[k], &d);
        d.run.integrator = SB_INTEGRATOR_RK4;
        d.run.rk4_step = 1e-7;
        run_metrics(&d, v, NULL);
        check_close("RK4 1e-7 s vs CVODE rtol 1e-10", designs[k], SB_MODE_CG, v, ref, 1e-3,
                    (1u << NMET) - 1, &worst);
    }
    print_message("RK4 against CVODE: worst relative difference %.3g\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_far_field_blends_leave_the_near_field_within_1_percent),
        cmocka_unit_test(test_sealed_gap_runs_to_the_end_in_every_mode),
        cmocka_unit_test(test_metrics_converge_from_rtol_1e_6_to_1e_10),
        cmocka_unit_test(test_rk4_agrees_with_cvode_within_0p1_percent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
