/* test_energy.c: the energy book and free flight (MODEL.md 10.9):
 * - on every shipped design in every mode, the change of the petal's kinetic energy in F
 *   (translational + rotational) equals the work of the loads (aerodynamic force and moment,
 *   the penalty contact forces; the pivot's reaction does none: the pinned heel slides
 *   axially, frictionless, with zero radial velocity) to 1e-3 of the work's scale (the
 *   integral of |power|), the work integrated by the kernel (sb_run_opts.work: three-point
 *   Gauss-Legendre on each step's interpolant);
 * - a petal released at rest 10 L from the dart and flown 6 m does not gain rotational energy
 *   without bound: its largest rotational energy stays below the work of one turn at rest
 *   (the integral of |M_y| over a turn of pitch at the release pose). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "kernel_testutil.h"
#include "kernel/run_impl.h"

static const char *const designs[] = {"conventional", "lift", "lift-hole", "hvp016"};

static void run_work(const sb_design *d, sb_result *r)
{
    char err[1024];
    sb_run_opts o = {.work = 1};
    int rc = sb_run_with(d, &o, r, err, sizeof err);
    if (rc != SB_OK) {
        print_error("%s %s: %s\n", d->name, sb_mode_name(d->run.mode), err);
        fail();
    }
}

/* Measured (this branch): the worst |dKE - W| / int |P| dt over the 12 runs is printed; the
 * bound 1e-3 is MODEL.md's. A failure points at a load left out of the work (or a reaction
 * that works) or at a state jump (the release's change of state layout). */
static void kinetic_energy_change_equals_work(void **st)
{
    (void)st;
    double worst = 0.0;
    for (int k = 0; k < 4; k++)
        for (int m = 0; m < 3; m++) {
            sb_design d;
            load(designs[k], &d);
            d.run.mode = (sb_mode)m;
            sb_result r;
            run_work(&d, &r);
            const sb_sample *a = &r.samples[0], *b = &r.samples[r.nsamples - 1];
            double dke = sb_sample_kinetic_energy(&r, b) - sb_sample_kinetic_energy(&r, a);
            double err = fabs(dke - r.work) / r.work_abs;
            print_message("%-12s %-7s dKE %+.6e J, work %+.6e J, int|P| %.6e J: %.2e%s\n",
                          designs[k], sb_mode_name((sb_mode)m), dke, r.work, r.work_abs, err,
                          m == SB_MODE_HEEL && r.pivot_started ? " (pinned, then released)" : "");
            assert_true(isfinite(r.work) && r.work_abs > 0.0);
            assert_true(err <= 1e-3);
            worst = fmax(worst, err);
            sb_result_free(&r);
        }
    print_message("energy book: worst %.2e of int |P| dt over the 12 runs\n", worst);
}

/* The integral over a turn of pitch of M_y (net) and |M_y| at the pose of d's start (the petal
 * at rest, its CG lifted by d.init.lift), on 720 pitch angles (the trapezoidal rule on a
 * periodic function). */
static void one_turn_work(const sb_design *d, double *net, double *mag)
{
    run_ctx *r = calloc(1, sizeof *r);
    assert_non_null(r);
    double y0[NEQ];
    sb_result res;
    char err[256];
    assert_int_equal(sbi_run_setup(r, d, NULL, y0, &res, err, sizeof err), SB_OK);
    const int n = 720;
    *net = *mag = 0.0;
    for (int i = 0; i < n; i++) {
        double y[NEQ], dy[NEQ];
        memcpy(y, y0, sizeof y);
        y[5] = 2 * M_PI * i / n;
        sb_pose ps;
        sbi_dyn_pose_of(r, y, &ps, NULL, NULL);
        sb_aero_classify(&r->aero, &ps, NULL, &r->amode);
        eval_out eo;
        assert_int_equal(sbi_dyn_eval_rhs(r, y, dy, &eo), 0);
        *net += eo.My * 2 * M_PI / n;
        *mag += fabs(eo.My) * 2 * M_PI / n;
    }
    free(r);
}

/* A petal released at rest 10 L from the dart (initial.lift_mm = 10 x the petal length), flown
 * 6 m in mode cg: its pitch and pitch-rate history (printed: max |q|, final q, final pitch,
 * largest rotational energy against the work of one turn at rest), and the property: the
 * largest rotational energy over the flight stays below the one-turn |work| (a quasi-steady
 * load with pitch damping can give a petal at most the work of the moment over the angle it
 * turns through before the moment reverses; a rotational energy above a whole turn's |work|
 * is energy gained turn after turn: autorotation). The aerodynamic model is revised in parallel
 * (src/physics); this test asserts the property, whatever the model gives. */
static void free_flight_does_not_gain_rotational_energy(void **st)
{
    (void)st;
    int bad = 0;
    for (int k = 0; k < 4; k++) {
        sb_design d;
        load(designs[k], &d);
        d.run.mode = SB_MODE_CG;
        d.init.lift = 10.0 * d.geom.L;
        d.init.u = d.init.w = d.init.q = 0.0;
        d.run.until_downrange = 6.0;
        double wnet, wmag;
        one_turn_work(&d, &wnet, &wmag);
        sb_result r;
        run_ok(&d, &r);
        double qmax = 0.0, kmax = 0.0, Iyy = r.mp.Iyy;
        for (size_t i = 0; i < r.nsamples; i++) {
            const sb_sample *s = &r.samples[i];
            qmax = fmax(qmax, fabs(s->q));
            kmax = fmax(kmax, 0.5 * Iyy * s->q * s->q);
        }
        const sb_sample *e = &r.samples[r.nsamples - 1];
        double kend = 0.5 * Iyy * e->q * e->q;
        print_message("%-12s free flight 10 L: max |q| %.4g deg/s, final q %.4g deg/s, max "
                      "|pitch| %.1f deg, final pitch %.2f deg; max rotational KE %.4e J, final "
                      "%.4e J; one turn at rest: "
                      "int|M| %.4e J, net %.4e J (%.2g %%); KE_max / int|M| = %.3g\n",
                      designs[k], qmax * 180 / M_PI, e->q * 180 / M_PI, r.max_theta * 180 / M_PI,
                      e->theta * 180 / M_PI, kmax, kend, wmag, wnet, 100 * wnet / wmag,
                      kmax / wmag);
        if (!(kmax <= wmag)) bad++;
        sb_result_free(&r);
    }
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(kinetic_energy_change_equals_work),
        cmocka_unit_test(free_flight_does_not_gain_rotational_energy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
