/* test_pivot.c: mode heel as a unilateral pivot (docs/model.md section 2, MODEL.md 10.7), the
 * re-approach metrics after separation (10.7b) and the initial lift and pitch:
 * - the pivot's equations against the constrained Newton-Euler equations they come from, at
 *   states of the kernel's own right-hand side (a harness on src/kernel/run_impl.h), and the
 *   pivot's reaction doing no work;
 * - the pinned heel on the surface within 1e-9 m and R >= 0 at every pinned sample;
 * - the lift petals (R < 0 at once) equal to mode cg; conventional and HVP_016 mode heel within
 *   0.1 % of mode contact; the release against a tight reference;
 * - a lifted start, in mode heel, starts released and equals mode contact;
 * - the re-approach metrics against the samples, and approaching_at_end. */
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

static double metric(const sb_result *r, const char *name, int *reached)
{
    double v = NAN;
    int ok = 0;
    assert_int_equal(sb_result_metric(r, name, &v, &ok), SB_OK);
    if (reached) *reached = ok;
    return v;
}

static double rel(double a, double b)
{
    return a == b ? 0.0 : fabs(a - b) / fmax(fabs(a), fabs(b));
}

/* ---- the equations ---- */

/* At states of a pinned conventional petal (pitch -40..40 deg, pitch rate -3000..3000 deg/s,
 * heel sliding at -20..20 m/s), the kernel's pinned right-hand side satisfies the constrained
 * rigid-body equations it was derived from: with a_H = (dy[0], 0) and qdot = dy[2],
 * a_cg = a_H + qdot (-r_z, r_x) - q^2 (r_x, r_z), m a_cg = F + (0, R), I_yy qdot = M_y - r_x R
 * (to 1e-12 of the loads' scale), and the reaction's power R v_Hz = R (v_cgz - q r_x) is 0. */
static void pivot_equations_are_the_constrained_newton_euler(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.run.mode = SB_MODE_HEEL;
    run_ctx *r = calloc(1, sizeof *r);
    assert_non_null(r);
    double y0[NEQ];
    sb_result res;
    char err[256];
    assert_int_equal(sbi_run_setup(r, &d, NULL, y0, &res, err, sizeof err), SB_OK);
    assert_true(r->pinned); /* the conventional petal's pin pushes at the seated start */
    const double m = r->petal.mp.mass, I = r->petal.mp.Iyy;
    double worst = 0.0, worst_power = 0.0;
    int n = 0;
    for (int a = -4; a <= 4; a++)
        for (int b = -3; b <= 3; b++)
            for (int c = -1; c <= 1; c++) {
                double th = a * 10.0 * M_PI / 180, q = b * 1000.0 * M_PI / 180;
                double y[NEQ] = {c * 20.0, 0.0, q, -r->lever_x, 0.0, th}, dy[NEQ];
                eval_out eo;
                sb_pose ps;
                sbi_dyn_pose_of(r, y, &ps, NULL, NULL);
                sb_aero_classify(&r->aero, &ps, NULL, &r->amode);
                assert_int_equal(sbi_dyn_eval_rhs(r, y, dy, &eo), 0);
                double ct = cos(th), st = sin(th);
                double rx = r->lever_x * ct - r->lever_z * st,
                       rz = r->lever_x * st + r->lever_z * ct;
                double qd = dy[2];
                double ax = dy[0] - qd * rz - q * q * rx, az = qd * rx - q * q * rz;
                double scale = fabs(eo.Fx) + fabs(eo.Fz) + fabs(eo.R) + fabs(eo.My) / r->lever_x;
                double e1 = fabs(m * ax - eo.Fx) / scale;
                double e2 = fabs(m * az - (eo.Fz + eo.R)) / scale;
                double e3 = fabs(I * qd - (eo.My - rx * eo.R)) / (scale * r->lever_x);
                worst = fmax(worst, fmax(e1, fmax(e2, e3)));
                /* the heel's radial velocity is 0: the pin does no work */
                kin k;
                sbi_dyn_kin_of(r, y, &k);
                double vhz = k.s.vz - q * rx;
                worst_power = fmax(worst_power, fabs(eo.R * vhz) / (scale * (1.0 + fabs(k.s.vz))));
                /* and the heel is on the surface */
                double heel, front, low;
                sbi_events_clearances(r, &k, &heel, &front, &low);
                assert_true(fabs(heel) <= 1e-15);
                n++;
            }
    print_message("pivot equations at %d states: worst residual %.3g of the loads, reaction's "
                  "power %.3g\n",
                  n, worst, worst_power);
    assert_true(worst <= 1e-12);
    assert_true(worst_power <= 1e-12);
    free(r);
}

/* ---- the runs ---- */

static void run_mode(const char *name, sb_mode mode, sb_result *res)
{
    sb_design d;
    load(name, &d);
    d.run.mode = mode;
    run_ok(&d, res);
}

/* On every shipped design in mode heel: at every pinned sample the heel is on the surface
 * within 1e-9 m and the pivot's reaction pushes (R >= 0); the pinned samples come first and
 * end where the pivot released; conventional and HVP_016 start pinned and release within the
 * run, the lift petals release at t = 0. */
static void pinned_heel_stays_on_the_surface_and_pushes(void **st)
{
    (void)st;
    for (int k = 0; k < 4; k++) {
        sb_result r;
        run_mode(designs[k], SB_MODE_HEEL, &r);
        double worst_c = 0.0, min_R = INFINITY;
        size_t npinned = 0;
        int after = 0;
        for (size_t i = 0; i < r.nsamples; i++) {
            const sb_sample *s = &r.samples[i];
            if (!s->pinned) {
                after = 1;
                assert_true(s->pivot_reaction == 0.0);
                continue;
            }
            assert_false(after); /* pinned, then released for good */
            npinned++;
            worst_c = fmax(worst_c, fabs(s->heel_clearance));
            min_R = fmin(min_R, s->pivot_reaction);
            assert_true(fabs(s->heel_clearance) <= 1e-9);
            assert_true(s->pivot_reaction >= 0.0);
            assert_true(s->contact_force >= s->pivot_reaction);
        }
        print_message("%-12s heel: %zu pinned samples, |heel clearance| <= %.3g m, R >= %.4g N, "
                      "released at %.4f m, pinned %.6f ms, contact %.6f ms\n",
                      designs[k], npinned, worst_c, npinned ? min_R : 0.0, r.pivot_release_distance,
                      r.pinned_time * 1e3, r.contact_time * 1e3);
        assert_true(r.pivot_released);
        int lift = k == 1 || k == 2;
        if (lift) {
            assert_false(r.pivot_started);
            assert_true(r.pivot_release_distance == 0.0 && npinned == 0);
        } else {
            assert_true(r.pivot_started);
            assert_true(r.pivot_release_distance > 0.05 && r.pivot_release_distance < 1.0);
            assert_true(npinned >= 5);
            /* contact time = pinned time + penalty-contact time */
            assert_true(r.contact_time >= r.pinned_time * (1 - 1e-12));
            assert_true(r.contact_impulse > 0.0 && r.peak_contact_force > 0.0);
            /* the last pinned sample's downrange is below the release point */
            assert_true(r.samples[npinned - 1].downrange <= r.pivot_release_distance);
        }
        sb_result_free(&r);
    }
}

/* The lift petals' reaction is negative at once: the pivot releases at t = 0 and mode heel is
 * mode cg to 1e-9 relative on contact time, separation distance, max pitch to separation and
 * over the run (measured: bit for bit, as long as no later re-contact, which mode heel meets
 * with the penalty contact and mode cg not at all). */
static void lift_petals_heel_equals_cg(void **st)
{
    (void)st;
    static const char *const names[] = {"contact_time_s", "separation_distance_m",
                                        "max_theta_to_separation_deg", "max_theta_deg",
                                        "min_clearance_after_separation_m"};
    for (int k = 1; k <= 2; k++) {
        sb_result h, c;
        run_mode(designs[k], SB_MODE_HEEL, &h);
        run_mode(designs[k], SB_MODE_CG, &c);
        for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
            double vh = metric(&h, names[i], NULL), vc = metric(&c, names[i], NULL);
            print_message("%-10s %-34s heel %.12g cg %.12g (%.2g)\n", designs[k], names[i], vh, vc,
                          rel(vh, vc));
            assert_true(rel(vh, vc) <= 1e-9);
        }
        assert_true(h.separation_reached && c.separation_reached);
        sb_result_free(&h);
        sb_result_free(&c);
    }
}

/* Conventional and HVP_016: the pivot and the penalty contact of mode contact describe the same
 * physics (a stiff contact is a pin that pushes), so mode heel agrees with mode contact within
 * 0.1 % on separation distance and max pitch to separation (measured: conventional 7e-5 and
 * 9e-4, HVP_016 1.5e-4 and 1.1e-4), and on contact time within 2 % (the penalty contact lasts
 * a little longer: its spring unloads). */
static void conventional_heel_agrees_with_contact(void **st)
{
    (void)st;
    const int which[] = {0, 3};
    for (int j = 0; j < 2; j++) {
        int k = which[j];
        sb_result h, c;
        run_mode(designs[k], SB_MODE_HEEL, &h);
        run_mode(designs[k], SB_MODE_CONTACT, &c);
        double sh = metric(&h, "separation_distance_m", NULL);
        double sc = metric(&c, "separation_distance_m", NULL);
        double ph = metric(&h, "max_theta_to_separation_deg", NULL);
        double pc = metric(&c, "max_theta_to_separation_deg", NULL);
        print_message("%-12s heel vs contact: separation %.6f vs %.6f m (%.2g), pitch to "
                      "separation %.4f vs %.4f deg (%.2g), contact %.6f vs %.6f ms, pivot "
                      "released at %.4f m\n",
                      designs[k], sh, sc, rel(sh, sc), ph, pc, rel(ph, pc), h.contact_time * 1e3,
                      c.contact_time * 1e3, h.pivot_release_distance);
        assert_true(rel(sh, sc) <= 1e-3);
        assert_true(rel(ph, pc) <= 1e-3);
        assert_true(rel(h.contact_time, c.contact_time) <= 2e-2);
        sb_result_free(&h);
        sb_result_free(&c);
    }
}

/* The release and what follows converge: conventional mode heel at the default rtol 1e-5
 * against rtol 1e-10 and against RK4 (0.2 us steps): release distance within 1e-5 (measured
 * 2.7e-6), separation distance within 3e-4 (measured 1.0e-4: the integrator's error after the
 * release, the size docs/performance.md states for every mode) and pitch to separation within
 * 1e-3 (5.5e-4); RK4 against rtol 1e-10 within 1e-4 on the release (measured 0), 3e-4 on the
 * separation (8.7e-5). */
static void release_against_tight_reference(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.run.mode = SB_MODE_HEEL;
    d.run.until_downrange = 1.0;
    sb_result a, b, c;
    run_ok(&d, &a);
    sb_design t = d;
    t.run.rtol = 1e-10;
    t.run.atol_length = 1e-12;
    t.run.max_steps = 1000000;
    run_ok(&t, &b);
    sb_design k = d;
    k.run.integrator = SB_INTEGRATOR_RK4;
    k.run.rk4_step = sanitized() ? 1e-6 : 2e-7;
    k.run.max_steps = 1000000;
    run_ok(&k, &c);
    print_message("release %.7f m (rtol 1e-10: %.7f, RK4 %.7f); separation %.7f (%.7f, %.7f); "
                  "pitch to separation %.5f (%.5f, %.5f) deg\n",
                  a.pivot_release_distance, b.pivot_release_distance, c.pivot_release_distance,
                  a.separation_distance, b.separation_distance, c.separation_distance,
                  a.max_theta_to_sep * 180 / M_PI, b.max_theta_to_sep * 180 / M_PI,
                  c.max_theta_to_sep * 180 / M_PI);
    assert_true(a.pivot_released && b.pivot_released && c.pivot_released);
    assert_true(rel(a.pivot_release_distance, b.pivot_release_distance) <= 1e-5);
    assert_true(rel(a.separation_distance, b.separation_distance) <= 3e-4);
    assert_true(rel(a.max_theta_to_sep, b.max_theta_to_sep) <= 1e-3);
    /* sanitized: RK4 steps of 1 us, five times coarser */
    assert_true(rel(c.pivot_release_distance, b.pivot_release_distance) <=
                (sanitized() ? 1e-3 : 1e-4));
    assert_true(rel(c.separation_distance, b.separation_distance) <= (sanitized() ? 3e-3 : 3e-4));
    sb_result_free(&a);
    sb_result_free(&b);
    sb_result_free(&c);
}

/* ---- the initial lift and pitch ---- */

/* initial.lift_mm and initial.theta_deg: keys of the table (mm and deg), the CG raised and the
 * petal pitched at the first sample; a lifted start is not a seated one (no contact counted at
 * t = 0), and in mode heel it starts released and equals mode contact. */
static void lifted_start(void **st)
{
    (void)st;
    char err[512];
    sb_design d;
    load("conventional", &d);
    assert_int_equal(sb_design_set_number(&d, "initial.lift_mm", 2.0, err, sizeof err), SB_OK);
    assert_int_equal(sb_design_set_number(&d, "initial.theta_deg", -1.0, err, sizeof err), SB_OK);
    assert_true(d.init.lift == 2e-3);
    assert_true(fabs(d.init.theta + M_PI / 180) <= 1e-16);
    assert_int_equal(sb_design_validate(&d, err, sizeof err), SB_OK);
    sb_design e = d;
    assert_int_equal(sb_design_set_number(&e, "initial.lift_mm", -1.0, err, sizeof err), SB_OK);
    assert_int_not_equal(sb_design_validate(&e, err, sizeof err), SB_OK);
    e = d;
    assert_int_equal(sb_design_set_number(&e, "initial.theta_deg", 400, err, sizeof err), SB_OK);
    assert_int_not_equal(sb_design_validate(&e, err, sizeof err), SB_OK);
    d.run.until_downrange = 1.0;
    sb_result h, c;
    d.run.mode = SB_MODE_HEEL;
    run_ok(&d, &h);
    d.run.mode = SB_MODE_CONTACT;
    run_ok(&d, &c);
    assert_true(fabs(h.samples[0].z - (h.mp.r_cg + 2e-3)) <= 1e-15);
    assert_true(fabs(h.samples[0].theta + M_PI / 180) <= 1e-16);
    assert_false(h.pivot_started);
    assert_true(h.pivot_released && h.pivot_release_distance == 0.0);
    assert_false(h.samples[0].pinned);
    assert_true(h.contact_time == 0.0 && c.contact_time == 0.0);
    assert_true(h.contact_point < 0);
    for (const char *const *m = sb_metric_names(); *m; m++) {
        int ra, rb;
        double va = metric(&h, *m, &ra), vb = metric(&c, *m, &rb);
        assert_int_equal(ra, rb);
        if (ra) assert_true(rel(va, vb) <= 1e-12);
    }
    print_message("conventional lifted 2 mm, pitched -1 deg: separation %.4f m, contact %g s\n",
                  h.separation_distance, h.contact_time);
    sb_result_free(&h);
    sb_result_free(&c);
}

/* ---- the re-approach metrics ---- */

/* The lowest local minimum of the samples' lowest-point clearance after separation (and the
 * last sample), for comparison with the metric, which the event locates between samples. */
static double sampled_reapproach(const sb_result *r, double *at)
{
    double m = INFINITY;
    *at = NAN;
    size_t n = r->nsamples;
    for (size_t i = 1; i < n; i++) {
        const sb_sample *s = &r->samples[i];
        if (s->t <= r->separation_time) continue;
        int local = i + 1 < n && s->min_clearance <= r->samples[i - 1].min_clearance &&
                    s->min_clearance <= r->samples[i + 1].min_clearance;
        if ((local || i + 1 == n) && s->min_clearance < m) {
            m = s->min_clearance;
            *at = s->downrange;
        }
    }
    return m;
}

static void check_reapproach(const char *what, const sb_result *r, double tol)
{
    double at, ms = sampled_reapproach(r, &at);
    int reached;
    double mv = metric(r, "min_clearance_after_separation_m", &reached);
    double dv = metric(r, "reapproach_distance_m", NULL);
    print_message("%-44s separation %.4f m; re-approach %.6f mm at %.4f m (samples: %.6f mm at "
                  "%.4f m); approaching at end %d\n",
                  what, r->separation_distance, mv * 1e3, dv, ms * 1e3, at, r->approaching_at_end);
    assert_true(reached);
    /* the event's minimum is at most the sampled one, and within tol of it */
    assert_true(mv <= ms + 1e-12);
    assert_true(ms - mv <= tol);
    assert_true(isfinite(mv) && isfinite(dv));
    assert_true(dv >= r->separation_distance && dv <= r->final_downrange * (1 + 1e-12));
}

/* Shipped runs (the minimum is a local one after separation or the clearance at the end), and a
 * lift petal started 5 mm up and moving towards the dart at 3 m/s: separated from t = 0, it comes
 * back to a local minimum of the clearance (measured 2.31 mm at 1.21 m) above the separation level,
 * which the event locates; cut short before that minimum it is still approaching at the end.
 * With no separation the metrics are not reached. */
static void reapproach_metrics(void **st)
{
    (void)st;
    for (int k = 0; k < 4; k++)
        for (int m = 0; m < 3; m++) {
            if (sanitized() && m != 1) continue;
            sb_result r;
            run_mode(designs[k], (sb_mode)m, &r);
            char what[64];
            snprintf(what, sizeof what, "%s %s", designs[k], sb_mode_name((sb_mode)m));
            /* 10 um: a minimum between samples lies below the sampled one by the clearance's
             * curvature times the sample interval squared (lift cg: 0.9 um at 3.92 m) */
            check_reapproach(what, &r, 1e-5);
            assert_true(r.min_clearance_after_sep >= 3e-3);
            assert_false(r.approaching_at_end);
            sb_result_free(&r);
        }
    sb_design d;
    load("lift", &d);
    d.init.lift = 5e-3;
    d.init.w = -3.0;
    d.run.until_downrange = 3.0;
    d.run.mode = SB_MODE_CG;
    sb_result r;
    run_ok(&d, &r);
    check_reapproach("lift, 5 mm up, -3 m/s", &r, 1e-6);
    assert_true(r.separation_time == 0.0); /* separated from the start */
    assert_true(r.min_clearance_after_sep > 1e-3 && r.min_clearance_after_sep < 3e-3);
    assert_true(r.reapproach_distance > 0.5 && r.reapproach_distance < 2.5);
    assert_false(r.approaching_at_end);
    double at_min = r.reapproach_distance;
    sb_result_free(&r);
    /* cut short before the minimum: still approaching (below 3 separation clearances and
     * falling), the minimum the end's */
    d.run.until_downrange = 0.8 * at_min;
    run_ok(&d, &r);
    print_message("cut at %.4f m: lowest %.6f mm, rate %.4f m/s, approaching %d\n",
                  r.final_downrange, r.final_lowest_clearance * 1e3, r.final_lowest_rate,
                  r.approaching_at_end);
    assert_true(r.final_lowest_rate < 0.0);
    assert_true(r.min_clearance_after_sep == r.final_lowest_clearance);
    assert_true(r.final_lowest_clearance < 3.0 * 1e-3);
    assert_true(r.approaching_at_end);
    sb_result_free(&r);
    /* no separation within the run: not reached */
    load("conventional", &d);
    d.run.until_downrange = 0.2;
    run_ok(&d, &r);
    int reached = 1;
    (void)metric(&r, "min_clearance_after_separation_m", &reached);
    assert_false(reached);
    (void)metric(&r, "reapproach_distance_m", &reached);
    assert_false(reached);
    assert_true(metric(&r, "approaching_at_end", &reached) == 0.0 && reached);
    assert_true(sb_metric_reachable("min_clearance_after_separation_m@heel"));
    assert_false(sb_metric_reachable("approaching_at_end"));
    sb_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pivot_equations_are_the_constrained_newton_euler),
        cmocka_unit_test(pinned_heel_stays_on_the_surface_and_pushes),
        cmocka_unit_test(lift_petals_heel_equals_cg),
        cmocka_unit_test(conventional_heel_agrees_with_contact),
        cmocka_unit_test(release_against_tight_reference),
        cmocka_unit_test(lifted_start),
        cmocka_unit_test(reapproach_metrics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
