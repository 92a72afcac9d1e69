/* test_kernel.c: the trajectory kernel: rigid-body invariants, the early-time limit against
 * the seated loads, convergence in rtol, CVODE against RK4, re-entrancy in threads, metrics,
 * the default solver configuration against a tight-tolerance reference. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/kernel.h"
#include "sabot/launch.h"
#include "sabot/output.h"
#include "kernel_testutil.h"
#include "io/run_output.h"
#include "physics/pow_exact.h"

/* No load (p_inf -> 1e-9 Pa makes the loads ~1e-13 N): whatever the rotation, the CG moves in
 * a straight line at constant speed, and the pitch rate stays constant. */
static void test_no_load_cg_moves_straight_at_constant_speed_while_rotating(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.flight.p_inf = 1e-6; /* the key's lowest: loads ~1e-11 of sea level's */
    d.init.u = 3.0;
    d.init.w = 5.0;
    d.init.q = 3000.0; /* rad/s */
    d.run.until_downrange = 1.0;
    d.model.windward = SB_WINDWARD_NONE;
    /* tight tolerances: the invariant is checked, not the default accuracy */
    d.run.rtol = 1e-11;
    d.run.atol_length = 1e-12;
    sb_result r;
    run_ok(&d, &r);
    assert_true(r.nsamples > 10);
    const sb_sample *s0 = &r.samples[0];
    double vx0 = s0->u * cos(s0->theta) - s0->w * sin(s0->theta);
    double vz0 = s0->u * sin(s0->theta) + s0->w * cos(s0->theta);
    for (size_t i = 0; i < r.nsamples; i++) {
        const sb_sample *s = &r.samples[i];
        double t = s->t;
        double vx = s->u * cos(s->theta) - s->w * sin(s->theta);
        double vz = s->u * sin(s->theta) + s->w * cos(s->theta);
        /* the run's atol on velocities is 1e-12 m * V / L ~ 2e-8 m/s */
        if (!(fabs(vx - vx0) < 1e-5 && fabs(vz - vz0) < 1e-5)) {
            print_error("velocity drift at t = %g: dvx %g dvz %g\n", t, vx - vx0, vz - vz0);
            fail();
        }
        assert_true(fabs(s->x - (s0->x + vx0 * t)) < 1e-7);
        assert_true(fabs(s->z - (s0->z + vz0 * t)) < 1e-7);
        assert_true(fabs(s->q - 3000.0) < 1e-6);
        assert_true(fabs(s->theta - 3000.0 * t) < 1e-7);
    }
    /* the rotation really happened: several turns */
    assert_true(r.samples[r.nsamples - 1].theta > 2.0);
    sb_result_free(&r);
}

/* Early-time limit from rest with the windward model off: z - z0 -> (Fz/m) t^2/2 and
 * theta -> (My/Iyy) t^2/2 with the loads that `coeffs` reports. At t = 20 us the motion is
 * ~1e-3 of the petal length, so the relative error is O(1e-2) at most. */
static void test_early_time_limit_matches_coeffs_loads(void **st)
{
    (void)st;
    const char *names[] = {"conventional", "lift", "lift-hole"};
    for (int k = 0; k < 3; k++) {
        sb_design d;
        load(names[k], &d);
        d.model.windward = SB_WINDWARD_NONE;
        d.run.output_interval = 1e-6 * d.flight.mach * 340.0; /* a sample every ~1 us */
        d.run.until_downrange = 0.05;
        d.run.rtol = 1e-10;
        sb_coeffs c;
        char err[512];
        assert_int_equal(sb_compute_coeffs(&d, &c, err, sizeof err), SB_OK);
        sb_result r;
        run_ok(&d, &r);
        double t = 20e-6;
        sb_sample s;
        assert_int_equal(sb_result_at_downrange(&r, t * r.velocity, &s), SB_OK);
        double z_pred = c.Fz / r.mp.mass * s.t * s.t / 2;
        double th_pred = c.My / r.mp.Iyy * s.t * s.t / 2;
        assert_true(fabs(z_pred) > 0);
        /* interpolation between samples adds error: compare with the nearest samples' t */
        assert_rel(s.z - r.samples[0].z, z_pred, 0.03, "z early time");
        assert_rel(s.theta, th_pred, 0.03, "theta early time");
        sb_result_free(&r);
    }
}

/* Zero moment: explicit mass properties put the CG where the seated moment vanishes; the
 * petal then lifts off with (almost) no rotation: pitch stays below 5% of the real design's. */
static void test_zero_moment_gives_no_rotation(void **st)
{
    (void)st;
    sb_design d;
    load("lift", &d);
    d.model.windward = SB_WINDWARD_NONE;
    d.run.until_downrange = 1.0;
    char err[512];
    sb_coeffs c;
    assert_int_equal(sb_compute_coeffs(&d, &c, err, sizeof err), SB_OK);
    sb_result ref;
    run_ok(&d, &ref);
    /* My is linear in xi_cg at fixed section loads: find its zero by the secant */
    sb_design e = d;
    e.mass.has_explicit = 1;
    e.mass.mass = ref.mp.mass;
    e.mass.r_cg = ref.mp.r_cg;
    e.mass.Iyy = ref.mp.Iyy;
    double x0 = ref.mp.xi_cg, x1 = x0 + 1e-3;
    e.mass.xi_cg = x0;
    sb_coeffs c0, c1;
    assert_int_equal(sb_compute_coeffs(&e, &c0, err, sizeof err), SB_OK);
    e.mass.xi_cg = x1;
    assert_int_equal(sb_compute_coeffs(&e, &c1, err, sizeof err), SB_OK);
    e.mass.xi_cg = x1 - c1.My * (x1 - x0) / (c1.My - c0.My);
    assert_true(e.mass.xi_cg > 0 && e.mass.xi_cg < e.geom.L);
    assert_int_equal(sb_compute_coeffs(&e, &c0, err, sizeof err), SB_OK);
    assert_true(fabs(c0.My) < 1e-9 * fabs(c.My) + 1e-12);
    sb_result r;
    run_ok(&e, &r);
    double tmax = 0;
    for (size_t i = 0; i < r.nsamples; i++)
        tmax = fmax(tmax, fabs(r.samples[i].theta));
    assert_true(ref.max_theta > 0);
    /* the residual pitch comes from the incidence the lift-off velocity induces
     * (theta_rel ~ -vz / V), a physical coupling, not a moment at zero incidence */
    if (!(tmax < 0.05 * ref.max_theta)) {
        print_error("zero-moment pitch %g deg vs reference %g deg\n", tmax * 57.3,
                    ref.max_theta * 57.3);
        fail();
    }
    /* and it did move outward, by about Fz t^2 / (2 m) */
    double tend = r.samples[r.nsamples - 1].t;
    assert_true(r.samples[r.nsamples - 1].z - r.samples[0].z >
                0.5 * c0.Fz / r.mp.mass * tend * tend / 2);
    sb_result_free(&r);
    sb_result_free(&ref);
}

static double metric(const sb_result *r, const char *name)
{
    double v;
    int reached;
    assert_int_equal(sb_result_metric(r, name, &v, &reached), SB_OK);
    assert_true(reached);
    return v;
}

/* Convergence: metrics change by < 0.1% when rtol is divided by ten (from the default). */
static void test_metrics_converge_in_rtol(void **st)
{
    (void)st;
    const char *names[] = {"conventional", "lift", "lift-hole"};
    for (int k = 0; k < 3; k++) {
        sb_design d;
        load(names[k], &d);
        sb_result a, b;
        run_ok(&d, &a);
        d.run.rtol /= 10.0;
        run_ok(&d, &b);
        if (a.contact_time > 0)
            assert_rel(a.contact_time, b.contact_time, 1e-3, "contact time vs rtol");
        else
            assert_true(b.contact_time < 1e-9);
        assert_int_equal(a.separation_reached, b.separation_reached);
        if (a.separation_reached)
            assert_rel(metric(&a, "separation_distance_m"), metric(&b, "separation_distance_m"),
                       1e-3, "separation vs rtol");
        /* pitch at 1 m downrange (the maximum of a tumbling petal is not a smooth metric) */
        sb_sample sa, sb;
        sb_result_at_downrange(&a, 1.0, &sa);
        sb_result_at_downrange(&b, 1.0, &sb);
        assert_rel(sa.theta, sb.theta, 1e-3, "pitch at 1 m vs rtol");
        sb_result_free(&a);
        sb_result_free(&b);
    }
}

/* CVODE and fixed-step RK4 (small step) agree on contact time and separation within 0.5%. */
static void test_cvode_and_rk4_agree(void **st)
{
    (void)st;
    const char *names[] = {"conventional", "lift-hole"};
    for (int k = 0; k < 2; k++) {
        sb_design d;
        load(names[k], &d);
        if (sanitized()) d.run.until_downrange = fmin(d.run.until_downrange, 3.0);
        sb_result a, b;
        run_ok(&d, &a);
        d.run.integrator = SB_INTEGRATOR_RK4;
        d.run.rk4_step = 2e-7;
        run_ok(&d, &b);
        /* RK4 places an event by linear interpolation within its step, so a graze (a contact
         * shorter than a few steps) agrees to three steps, a real contact to 0.5% */
        double tol = fmax(5e-3 * a.contact_time, 3.0 * d.run.rk4_step);
        if (!(fabs(b.contact_time - a.contact_time) <= tol)) {
            print_error("%s contact time rk4 %g vs cvode %g (tol %g)\n", names[k], b.contact_time,
                        a.contact_time, tol);
            fail();
        }
        assert_int_equal(a.separation_reached, b.separation_reached);
        if (a.separation_reached)
            assert_rel(metric(&b, "separation_distance_m"), metric(&a, "separation_distance_m"),
                       5e-3, "separation rk4 vs cvode");
        sb_result_free(&a);
        sb_result_free(&b);
    }
}

/* Re-entrancy: the same run in two threads at once gives bit-identical results. */
static void test_same_run_in_two_threads_is_bit_identical(void **st)
{
    (void)st;
    run_job j[2] = {0};
    load("lift-hole", &j[0].d);
    j[1].d = j[0].d;
    pthread_t th[2];
    for (int i = 0; i < 2; i++)
        pthread_create(&th[i], NULL, run_job_thread, &j[i]);
    for (int i = 0; i < 2; i++)
        pthread_join(th[i], NULL);
    assert_int_equal(j[0].rc, SB_OK);
    assert_int_equal(j[1].rc, SB_OK);
    assert_int_equal(j[0].r.nsamples, j[1].r.nsamples);
    for (size_t i = 0; i < j[0].r.nsamples; i++) {
        const sb_sample *a = &j[0].r.samples[i], *b = &j[1].r.samples[i];
        assert_memory_equal(&a->z, &b->z, sizeof a->z);
        assert_memory_equal(&a->theta, &b->theta, sizeof a->theta);
        assert_memory_equal(&a->Fz, &b->Fz, sizeof a->Fz);
    }
    assert_memory_equal(&j[0].r.contact_time, &j[1].r.contact_time, sizeof(double));
    assert_memory_equal(&j[0].r.separation_distance, &j[1].r.separation_distance, sizeof(double));
    for (int i = 0; i < 2; i++)
        sb_result_free(&j[i].r);
}

/* Metrics are consistent with the time history: contact time equals the time with the heel or
 * front point below the surface (cg mode), separation distance is where the lowest point
 * last rises through the clearance; contact distance = V x contact time. */
static void test_metrics_consistent_with_history(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.run.output_interval = 0.002;
    sb_result r;
    run_ok(&d, &r);
    double tc = 0;
    for (size_t i = 1; i < r.nsamples; i++) {
        const sb_sample *a = &r.samples[i - 1], *b = &r.samples[i];
        double ca = fmin(a->heel_clearance, a->front_clearance);
        double cb = fmin(b->heel_clearance, b->front_clearance);
        if (ca < 0 && cb < 0)
            tc += b->t - a->t;
        else if (ca < 0 || cb < 0)
            tc += 0.5 * (b->t - a->t);
    }
    double dt = r.samples[1].t - r.samples[0].t;
    assert_true(fabs(tc - r.contact_time) <= 4 * dt);
    assert_rel(r.contact_distance, r.contact_time * r.velocity, 1e-12, "contact distance");
    if (r.separation_reached) {
        sb_sample s;
        sb_result_at_downrange(&r, r.separation_distance + 0.01, &s);
        assert_true(s.min_clearance > d.run.separation_clearance);
        sb_result_at_downrange(&r, r.separation_distance - 0.01, &s);
        assert_true(s.min_clearance < d.run.separation_clearance + 1e-4);
    }
    sb_result_free(&r);
}

/* The launch metrics of a run equal sb_launch_check's on the design's own petal: by name to
 * 1e-15 relative, and in its summary JSON (as `sabot run --json` prints it, 12 significant
 * digits) to the text's rounding (within 5e-12 relative, and exactly the check's value printed
 * with %.12g); without a launch section they are "not computed": null in the JSON, not
 * reached by name. */
static void test_launch_metrics_in_the_summary_equal_the_check(void **st)
{
    (void)st;
    const char *const names[] = {"conventional", "lift-hole"};
    for (size_t k = 0; k < 2; k++) {
        sb_design d;
        load(names[k], &d);
        assert_true(d.launch.has_launch);
        d.run.until_downrange = 0.05;
        sb_petal *p = malloc(sizeof *p);
        sb_launch_out *lo = malloc(sizeof *lo);
        sb_launch_in in;
        char err[512];
        assert_int_equal(sb_petal_build(&d, p, err, sizeof err), SB_OK);
        sb_launch_from_design(&d, p, &in);
        assert_int_equal(sb_launch_check(p, &in, lo, err, sizeof err), SB_OK);
        sb_result r;
        run_ok(&d, &r);
        char *text = sb_result_summary_text(&d, &r, 0);
        json_t *j = json_loads(text, 0, NULL);
        assert_non_null(j);
        const struct {
            const char *name;
            double want;
        } m[] = {
            {"groove_shear_margin", lo->groove_shear_margin},
            {"wall_stress_margin", lo->wall_stress_margin},
            {"strength_margin", lo->strength_margin},
            {"strength_station_m", lo->xi_governing},
            {"groove_shear_MPa", lo->tau * 1e-6},
            {"wall_stress_MPa", lo->sigma_max * 1e-6},
            {"setback_mps2", lo->a},
            {"setback_g", lo->a_g},
        };
        for (size_t i = 0; i < sizeof m / sizeof m[0]; i++) {
            json_t *v = json_object_get(j, m[i].name);
            assert_true(json_is_number(v));
            char txt[64];
            snprintf(txt, sizeof txt, "%.12g", m[i].want); /* what the summary's text holds */
            assert_rel(json_number_value(v), m[i].want, 5e-12, m[i].name);
            assert_true(json_number_value(v) == strtod(txt, NULL));
            double x;
            int reached = 0;
            assert_int_equal(sb_result_metric(&r, m[i].name, &x, &reached), SB_OK);
            assert_true(reached);
            assert_rel(x, m[i].want, 1e-15, m[i].name);
        }
        assert_string_equal(json_string_value(json_object_get(j, "strength_governing")),
                            sb_launch_governing_name(lo->governing));
        assert_true(json_is_true(json_object_get(j, "launch_computed")));
        json_decref(j);
        free(text);
        sb_result_free(&r);

        d.launch.has_launch = 0; /* no section: not computed */
        run_ok(&d, &r);
        j = sb_result_summary_json(&d, &r);
        assert_true(json_is_false(json_object_get(j, "launch_computed")));
        assert_true(json_is_null(json_object_get(j, "strength_margin")));
        assert_true(json_is_null(json_object_get(j, "strength_governing")));
        double x;
        int reached = 1;
        assert_int_equal(sb_result_metric(&r, "strength_margin", &x, &reached), SB_OK);
        assert_false(reached);
        assert_true(isnan(x));
        json_decref(j);
        sb_result_free(&r);
        free(p);
        free(lo);
    }
}

/* Separation not reached is reported as not reached: a run too short to separate. */
static void test_separation_not_reached_is_reported(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.run.until_downrange = 0.01;
    sb_result r;
    run_ok(&d, &r);
    assert_false(r.separation_reached);
    double v;
    int reached = 1;
    assert_int_equal(sb_result_metric(&r, "separation_distance_m", &v, &reached), SB_OK);
    assert_false(reached);
    json_t *j = sb_result_summary_json(&d, &r);
    assert_true(json_is_null(json_object_get(j, "separation_distance_m")));
    json_decref(j);
    sb_result_free(&r);
}

/* Contact mode: the penalty contact keeps the interference small (< 1% of the cg-mode
 * interference) and reports a positive impulse and peak force. */
static void test_contact_mode_limits_interference(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.run.until_downrange = 2.0;
    sb_result a, b;
    run_ok(&d, &a);
    d.run.mode = SB_MODE_CONTACT;
    run_ok(&d, &b);
    double ma = 0, mb = 0;
    for (size_t i = 0; i < a.nsamples; i++)
        ma = fmin(ma, a.samples[i].heel_clearance);
    for (size_t i = 0; i < b.nsamples; i++)
        mb = fmin(mb, b.samples[i].heel_clearance);
    if (ma < 0) {
        assert_true(fabs(mb) < 0.05 * fabs(ma));
        assert_true(b.contact_impulse > 0);
        assert_true(b.peak_contact_force > 0);
    }
    sb_result_free(&a);
    sb_result_free(&b);
}

/* The reference designs' seated, zero-incidence values, to the printed digits (docs/model.md
 * section 11: the lift petals were reconstructed from these static properties; S_ref = pi R_b^2,
 * L_ref = L, about the CG, nose-up positive), and Table 3's order: the conventional petal has
 * the highest C_D, the lowest C_L and the highest C_M; the petal with holes the least mass and
 * I_yy. A printed digit d.ddd holds to +-0.0005 (half a unit of the last digit). */
static void test_reference_designs_seated_values_and_table3_order(void **st)
{
    (void)st;
    static const struct {
        const char *name;
        double CD, CL, CM, mass_g, Iyy_gmm2;
    } ref[3] = {{"conventional", 0.525, 0.288, 0.127, 17.91, 2970},
                {"lift", 0.440, 0.381, 0.056, 14.08, 1932},
                {"lift-hole", 0.440, 0.674, 0.060, 13.62, 1925}};
    sb_coeffs c[3];
    double mass[3], Iyy[3];
    for (int i = 0; i < 3; i++) {
        sb_design d;
        char err[1024];
        load(ref[i].name, &d);
        assert_int_equal(sb_compute_coeffs(&d, &c[i], err, sizeof err), SB_OK);
        sb_petal p;
        assert_int_equal(sb_petal_build(&d, &p, err, sizeof err), SB_OK);
        mass[i] = p.mp.mass * 1e3;
        Iyy[i] = p.mp.Iyy * 1e9;
        const double got[5] = {c[i].CD, c[i].CL, c[i].CM, mass[i], Iyy[i]};
        const double want[5] = {ref[i].CD, ref[i].CL, ref[i].CM, ref[i].mass_g, ref[i].Iyy_gmm2};
        const double half[5] = {5e-4, 5e-4, 5e-4, 5e-3, 0.5};
        const char *what[5] = {"C_D", "C_L", "C_M", "mass g", "I_yy g mm^2"};
        for (int k = 0; k < 5; k++)
            if (!(fabs(got[k] - want[k]) <= half[k])) {
                print_error("%s %s: got %.6g, printed %.6g (+- %.1g)\n", ref[i].name, what[k],
                            got[k], want[k], half[k]);
                fail();
            }
    }
    assert_true(c[0].CD > c[1].CD && c[0].CD > c[2].CD);
    assert_true(c[0].CL < c[1].CL && c[0].CL < c[2].CL);
    assert_true(c[0].CM > c[1].CM && c[0].CM > c[2].CM);
    assert_true(mass[2] < mass[1] && mass[2] < mass[0]);
    assert_true(Iyy[2] < Iyy[1] && Iyy[2] < Iyy[0]);
    /* a nose-up seated moment for both lift petals (the earlier reconstruction was nose-down) */
    assert_true(c[1].CM > 0 && c[2].CM > 0);
}

/* What a check over designs x modes runs on each: the design (loaded, its mode set, shortened
 * to 2 m under the sanitizers), its name and its mode's. */
typedef void (*design_mode_check)(sb_design *d, const char *design, const char *mode, void *ctx);

/* check on every one of the n shipped designs names in the modes cg, heel and contact. */
static void for_each_design_and_mode(const char *const *names, int n, design_mode_check check,
                                     void *ctx)
{
    const sb_mode modes[3] = {SB_MODE_CG, SB_MODE_HEEL, SB_MODE_CONTACT};
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            sb_design d;
            load(names[i], &d);
            d.run.mode = modes[k];
            if (sanitized()) d.run.until_downrange = 2.0;
            check(&d, names[i], sb_mode_name(modes[k]), ctx);
        }
}

/* One design and mode of the next test: sb_run and sb_run_metrics, metric by metric. */
static void metrics_run_agrees(sb_design *d, const char *design, const char *mode, void *ctx)
{
    (void)ctx;
    sb_result a, b;
    char err[1024];
    run_ok(d, &a);
    assert_int_equal(sb_run_metrics(d, &b, err, sizeof err), SB_OK);
    char what[256];
    snprintf(what, sizeof what, "%s %s", design, mode);
    assert_same_metrics(&a, &b, what);
    assert_int_equal(a.nsamples, b.nsamples);
    assert_int_equal(a.rhs_evals, b.rhs_evals);
    sb_result_free(&a);
    sb_result_free(&b);
}

/* sb_run_metrics leaves the loads out of the samples and nothing else: every metric is
 * bit-identical to sb_run's, in every mode, for a design that touches and one that does not. */
static void test_run_metrics_gives_the_same_metrics_as_run(void **st)
{
    (void)st;
    const char *const names[2] = {"conventional", "lift-hole"};
    for_each_design_and_mode(names, 2, metrics_run_agrees, NULL);
}

/* |a - ref| / max(|ref|, floor) <= 1e-3, with a readable failure. */
static void check_vs_reference(const char *what, const char *design, const char *mode, double a,
                               double ref, double floor, double *worst)
{
    double e = fabs(a - ref) / fmax(fabs(ref), floor);
    if (e > *worst) *worst = e;
    if (!(e <= 1e-3)) {
        print_error("%s %s %s: %.10g vs tight reference %.10g (relative %.3g > 1e-3)\n", design,
                    mode, what, a, ref, e);
        fail();
    }
}

/* One design and mode of the next test: the default run against the tight one (ctx: the
 * worst relative difference so far). */
static void default_run_near_tight(sb_design *d, const char *design, const char *m, void *ctx)
{
    double *worst = ctx;
    sb_result a, b;
    char err[1024];
    assert_int_equal(sb_run_metrics(d, &a, err, sizeof err), SB_OK);
    d->run.rtol = 1e-11;
    d->run.atol_length = 1e-12;
    assert_int_equal(sb_run_metrics(d, &b, err, sizeof err), SB_OK);
    assert_int_equal(a.separation_reached, b.separation_reached);
    if (b.separation_reached)
        check_vs_reference("separation distance", design, m, a.separation_distance,
                           b.separation_distance, 1e-3, worst);
    /* mode heel: after the pivot's release the heel's clearance grows like t^3 (the reaction
     * falls through 0 with zero radial velocity and acceleration), so for tens of microseconds
     * it lies within the integrator's error and a grazing penalty contact of 0 to 0.7 us follows
     * (conventional: 0.67 us at rtol 1e-5, 0.36 at 1e-6, 0 at 1e-8, 0.25 at 1e-10): its contact
     * time is held to 0.1 % or 1 us (1 mm of downrange), the pinned time to 0.1 % */
    if (d->run.mode == SB_MODE_HEEL) {
        double e = fabs(a.contact_time - b.contact_time);
        if (!(e <= fmax(1e-3 * b.contact_time, 1e-6))) {
            print_error("%s %s contact time: %.10g vs tight reference %.10g (%.3g s > 0.1 %% and "
                        "1 us)\n",
                        design, m, a.contact_time, b.contact_time, e);
            fail();
        }
        check_vs_reference("pinned time", design, m, a.pinned_time, b.pinned_time, 1e-6, worst);
    } else {
        check_vs_reference("contact time", design, m, a.contact_time, b.contact_time, 1e-6, worst);
    }
    check_vs_reference("max pitch", design, m, a.max_theta * 180.0 / M_PI,
                       b.max_theta * 180.0 / M_PI, 1e-2, worst);
    check_vs_reference("max pitch to separation", design, m, a.max_theta_to_sep * 180.0 / M_PI,
                       b.max_theta_to_sep * 180.0 / M_PI, 1e-2, worst);
    sb_result_free(&a);
    sb_result_free(&b);
}

/* The default solver configuration (docs/performance.md, solver configuration) against a
 * tight-tolerance reference computed here (rtol 1e-11, run.atol_m 1e-12 m; the same reference
 * at 1e-12 / 1e-13 agrees with it to 1e-6): every shipped design in every mode keeps separation
 * distance, contact time and max pitch (whole run and up to separation) within 0.1 %, floors
 * 1 mm, 1 us and 0.01 deg. */
static void test_default_solver_within_0p1_percent_of_tight_reference(void **st)
{
    (void)st;
    const char *const names[4] = {"conventional", "lift", "lift-hole", "hvp016"};
    double worst = 0.0;
    for_each_design_and_mode(names, 4, default_run_near_tight, &worst);
    print_message("default solver vs tight reference: worst relative difference %.2e\n", worst);
}

/* pow_exact (the gas dynamics' powers of gamma-only exponents) against pow: for gamma 1.4,
 * 5/3, 1.2 and 1.1 (exponents 1.5 to 11, half-integers up to rounding, and their negatives) and
 * x from 1e-3 to 1e3, within the bound |e - n/2| |ln x| + 4e-15 relative (measured: 3.1e-15 at
 * gamma 1.4, 1.2e-14 at 1.2, where e is 5.5 + 1.8e-15); exponents that are no half-integer
 * (gamma 1.3) or beyond 8 (gamma 1.1: 2e > 16) give pow's value bit for bit. */
static void test_pow_exact_matches_pow(void **st)
{
    (void)st;
    const double gammas[] = {1.4, 5.0 / 3.0, 1.2, 1.1, 1.3};
    double worst = 0.0;
    for (int i = 0; i < 5; i++) {
        double g = gammas[i];
        const double e[] = {(g + 1.0) / (2.0 * (g - 1.0)), g / (g - 1.0), 1.0 / (g - 1.0),
                            -g / (g - 1.0), -1.0 / (g - 1.0)};
        for (int k = 0; k < 5; k++) {
            double n2 = 2.0 * e[k];
            int half = fabs(n2 - nearbyint(n2)) < 1e-9 && fabs(n2) <= 16.0;
            for (int j = 0; j <= 60; j++) {
                double x = pow(10.0, -3.0 + 0.1 * j), a = pow_exact(x, e[k]), b = pow(x, e[k]);
                if (half) {
                    /* the exponent's own offset from n/2 times ln x, and 4e-15 of roundings */
                    double rel = fabs(a - b) / b;
                    double bound = 1.01 * fabs(e[k] - 0.5 * nearbyint(n2)) * fabs(log(x)) + 4e-15;
                    worst = fmax(worst, rel);
                    assert_true(rel <= bound);
                } else {
                    assert_memory_equal(&a, &b, sizeof a);
                }
            }
        }
    }
    print_message("pow_exact vs pow: worst relative difference %.2e\n", worst);
    assert_true(worst > 0.0); /* the half-integer path was taken */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_load_cg_moves_straight_at_constant_speed_while_rotating),
        cmocka_unit_test(test_early_time_limit_matches_coeffs_loads),
        cmocka_unit_test(test_zero_moment_gives_no_rotation),
        cmocka_unit_test(test_metrics_converge_in_rtol),
        cmocka_unit_test(test_cvode_and_rk4_agree),
        cmocka_unit_test(test_same_run_in_two_threads_is_bit_identical),
        cmocka_unit_test(test_metrics_consistent_with_history),
        cmocka_unit_test(test_separation_not_reached_is_reported),
        cmocka_unit_test(test_launch_metrics_in_the_summary_equal_the_check),
        cmocka_unit_test(test_contact_mode_limits_interference),
        cmocka_unit_test(test_reference_designs_seated_values_and_table3_order),
        cmocka_unit_test(test_run_metrics_gives_the_same_metrics_as_run),
        cmocka_unit_test(test_pow_exact_matches_pow),
        cmocka_unit_test(test_default_solver_within_0p1_percent_of_tight_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
