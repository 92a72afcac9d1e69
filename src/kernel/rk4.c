/* rk4.c: the fixed-step RK4 driver (the paper's method, kept as a cross-check of the CVODE
 * driver of run.c): classical RK4 steps of run.rk4_step_s, events placed by linear interpolation
 * of their functions within the step, samples at the output times. Also gives the seated start
 * its one short step.
 * Depends on run_impl.h (run_ctx, tracker), dynamics.c (right-hand side, pose), events.c,
 * metrics.c, aero.h (sb_aero_classify). */
#include "kernel/run_impl.h"

#include <math.h>
#include <string.h>

/* RK4 fixed steps allowed per CVODE step of run.max_steps (its steps are far smaller). */
#define RK4_STEPS_PER_MAX_STEP 50

int sbi_rk4_step(run_ctx *r, const double *y, double h, double *out)
{
    double k1[NEQ], k2[NEQ], k3[NEQ], k4[NEQ], yt[NEQ];
    if (sbi_dyn_eval_rhs(r, y, k1, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        yt[i] = y[i] + 0.5 * h * k1[i];
    if (sbi_dyn_eval_rhs(r, yt, k2, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        yt[i] = y[i] + 0.5 * h * k2[i];
    if (sbi_dyn_eval_rhs(r, yt, k3, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        yt[i] = y[i] + h * k3[i];
    if (sbi_dyn_eval_rhs(r, yt, k4, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        out[i] = y[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return 0;
}

static int sign_change(const double *g0, const double *g1, int *dir)
{
    int any = 0;
    for (int i = 0; i < NEV; i++) {
        dir[i] = 0;
        if (g0[i] < 0.0 && g1[i] >= 0.0) dir[i] = 1;
        if (g0[i] > 0.0 && g1[i] <= 0.0) dir[i] = -1;
        if (g0[i] == 0.0 && g1[i] != 0.0) dir[i] = 0; /* just handled at the last event */
        if ((i == EV_PIVOT && dir[i] > 0) || (i == EV_LOWRATE && dir[i] < 0)) dir[i] = 0;
        any |= dir[i] != 0;
    }
    return any;
}

int sbi_rk4_run(run_ctx *r, double *y, sb_result *res, char *err, size_t errlen)
{
    const sb_design *d = r->d;
    double V = r->aero.V;
    double t_end = d->run.until_downrange / V, dt_out = d->run.output_interval / V;
    double h = d->run.rk4_step;
    tracker tk;
    double g0[NEV], g1[NEV];
    sb_sample smp;
    sbi_metrics_make_sample(r, 0.0, y, &smp, NULL);
    sbi_metrics_track_sample(r, res, &smp);
    if (sbi_metrics_push_sample(res, &smp))
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    double t = sbi_events_start(r, y, &tk, res, g0);
    double tnext_out = dt_out, impulse = 0.0;
    long steps = 1; /* the seated step */
    int dir[NEV];
    while (t < t_end * (1.0 - TIME_SLACK)) {
        double hs = fmin(h, t_end - t);
        if (t + hs > tnext_out) hs = tnext_out - t;
        double y1[NEQ];
        {
            /* flow flags from the state at the start of each step (hysteresis kept) */
            sb_pose ps;
            sbi_dyn_pose_of(r, y, &ps, NULL, NULL);
            sb_aero_mode fresh;
            sb_aero_classify(&r->aero, &ps, &r->amode, &fresh);
            r->amode = fresh;
        }
        if (sbi_run_poll_stop(r)) return sbi_run_stop_status(r, t, err, errlen);
        if (sbi_rk4_step(r, y, hs, y1))
            return sb_fail(err, errlen, SB_ERR_SOLVER, "non-finite load at t = %.6g s", t);
        /* the contact impulse by the trapezoidal rule on every step (the flags of the step), the
         * peak force at every step's end */
        double f1 = sbi_dyn_contact_total(r, y1, NULL);
        impulse += 0.5 * hs * (sbi_dyn_contact_total(r, y, NULL) + f1);
        res->peak_contact_force = fmax(res->peak_contact_force, f1);
        sbi_events_eval(r, y1, g1);
        if (sign_change(g0, g1, dir)) {
            /* fixed steps (the paper's method): an event is placed at the linear
             * interpolation of its function within the step, for the metrics; the mode flags
             * change from the next step on. The step is never bisected, so it always advances. */
            double te = t + hs;
            for (int i = 0; i < NEV; i++)
                if (dir[i] && g1[i] != g0[i]) {
                    double f = g0[i] / (g0[i] - g1[i]);
                    if (f >= 0.0 && f <= 1.0) te = fmin(te, t + f * hs);
                }
            sbi_events_handle(r, dir, te, &tk, res);
            if (dir[EV_LOWRATE] > 0) {
                /* the lower end of the step stands for the minimum within it */
                double sc = r->d->run.separation_clearance, L = r->petal.xi_heel;
                sbi_events_reapproach(&tk, te, fmin(g0[EV_SEP], g1[EV_SEP]) * L + sc);
            }
            if (dir[EV_PIVOT] < 0 && r->pinned) {
                /* the pin releases at the step's end (the flags change from the next step on) */
                sbi_events_release(r, y1, te, &tk, res);
                sbi_events_eval(r, y1, g1);
            }
            if (res->events > MAX_EVENTS)
                return sb_fail(err, errlen, SB_ERR_SOLVER,
                               "event limit (%d) reached at t = %.6g s (chattering)", MAX_EVENTS,
                               t);
        }
        t += hs;
        steps++;
        memcpy(y, y1, sizeof y1);
        memcpy(g0, g1, sizeof g1);
        if (steps > d->run.max_steps * RK4_STEPS_PER_MAX_STEP)
            return sb_fail(err, errlen, SB_ERR_SOLVER,
                           "RK4 step limit (%d x run.max_steps) reached at t = %.6g s",
                           RK4_STEPS_PER_MAX_STEP, t);
        if (t >= tnext_out * (1.0 - TIME_SLACK) || t >= t_end * (1.0 - TIME_SLACK)) {
            sbi_metrics_make_sample(r, t, y, &smp, NULL);
            sbi_metrics_track_sample(r, res, &smp);
            if (sbi_metrics_push_sample(res, &smp))
                return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
            tnext_out += dt_out;
        }
    }
    res->steps = steps;
    res->contact_impulse = impulse;
    sbi_metrics_finish(r, t, y, &tk, res);
    return SB_OK;
}
