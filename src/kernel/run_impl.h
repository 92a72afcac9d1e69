/* run_impl.h: the private model of the trajectory kernel (the state of one run, the metrics'
 * tracker, the event numbering) and the functions its files share. Not installed: nothing
 * outside src/kernel/ includes it.
 * Files: run.c (setup, the CVODE driver, sb_run / sb_run_metrics), dynamics.c (pose, contact
 * forces, the right-hand side), events.c (event functions, the seated start, contact and
 * separation state, resync), rk4.c (the fixed-step RK4 driver), metrics.c (samples, the end of
 * a run, metrics by name, interpolation, sb_result_free), coeffs.c (sb_compute_coeffs),
 * nvec_fast.c (the CVODE vectors' operations, its own header nvec_fast.h).
 * Depends on kernel.h, aero.h, geometry.h, design.h. */
#ifndef SB_KERNEL_RUN_IMPL_H
#define SB_KERNEL_RUN_IMPL_H

#include <stddef.h>

#include "sabot/kernel.h"

#define NEQ 6
/* Events of the run: contact points (2), separation level, the pivot's reaction (mode heel,
 * while pinned), the lowest point's clearance rate (rising through 0: a local minimum of the
 * clearance, while separated), then the flow's. */
enum {
    EV_HEEL = 0,
    EV_FRONT = 1,
    EV_SEP = 2,
    EV_PIVOT = 3,
    EV_LOWRATE = 4,
    EV_AERO = 5,
    NEV = EV_AERO + SB_AERO_NEVENTS
};

/* A run that handles more events than this is chattering: it stops with a message. */
#define MAX_EVENTS 100000
/* Relative slack on the end and output times, so a time equal to them up to round-off counts. */
#define TIME_SLACK 1e-12

typedef struct run_ctx {
    const sb_design *d;
    sb_petal petal;
    sb_aero_ctx aero;
    sb_aero_mode amode;
    int contact_on[SB_NPOINTS]; /* modes contact and heel (released): penalty force active */
    double k_c, c_c;            /* contact stiffness and damping */
    double lever_x, lever_z;    /* heel mode: CG relative to the heel, body axes */
    /* mode heel: the heel pinned radially to the surface (docs/model.md section 2). While
     * pinned the state is y = (vHx, 0, q, Hx, 0, theta): the heel's axial velocity and position
     * in F, its radial position fixed at r_p (so no drift), and the state of the free body
     * after the release. */
    int pinned;
    double y0_free[NEQ]; /* the free body's initial state (a release at t = 0 starts from it) */
    int seated;          /* the run starts seated (initial.lift_mm = 0, initial.theta_deg = 0) */
    int separated;       /* mirrors tracker.sep_above: EV_LOWRATE is live only then */
    int track_work;      /* integrate the work of the loads (sb_run_opts.work) */
    /* the lowest-point candidates (the outline's vertices, then the contact points): their
     * offsets from the CG in body axes, xi_cg - xi and r - r_cg, as sb_point_clearance_sc forms
     * them, so the clearance z + xb sin + zb cos - r_p is the same bit for bit */
    double low_xb[SB_MAX_VERTS + SB_NPOINTS], low_zb[SB_MAX_VERTS + SB_NPOINTS];
    int nlow;
    /* the last sample the continuous contact measures took (sbi_metrics_track_sample): its time,
     * the heel's and the front point's clearances and their rates; tracked: 0 before the first */
    double track_t, track_c[2], track_d[2];
    int tracked;
    long rhs_evals;
    int failed;
    int sample_loads; /* samples carry the aerodynamic loads (sb_run); 0: sb_run_metrics */
    /* what stops the run from outside (sbi_run_poll_stop): the caller's flag and the wall-time
     * budget's end on sb_clock_now(); stopped: 0, STOP_FLAG or STOP_WALL once seen */
    const atomic_int *stop;
    double deadline;
    unsigned polls;
    int stopped;
} run_ctx;

enum { STOP_FLAG = 1, STOP_WALL = 2 };

typedef struct eval_out {
    sb_loads L;
    double Fc[SB_NPOINTS]; /* contact forces */
    double Fx, Fz, My;     /* totals in F about the CG (without the pivot's reaction) */
    double R;              /* the pivot's reaction while pinned (mode heel), else 0 */
    double power;          /* the loads' power: F . v_cg + M_y q (the pivot's does no work) */
} eval_out;

/* What the metrics follow between events. A point is in contact while it is below the
 * projectile surface (in mode contact its penalty force is then on: r->contact_on mirrors it). */
typedef struct tracker {
    int below[SB_NPOINTS];   /* contact point below the surface */
    double t_contact_on;     /* start of the current contact interval, or -1 */
    int sep_above;           /* lowest point above the separation level */
    double t_sep;            /* last upward crossing of it */
    double reap_min, t_reap; /* the lowest local minimum of the lowest point's clearance since
                                t_sep (INFINITY: none yet) and its time */
} tracker;

/* ---- run.c ---- */

/* Builds the petal and the loads' context (with the train table `table`, NULL: the default
 * one), the contact constants and the seated initial state y0 of the design's mode; clears res
 * and fills its run description. d must have passed sb_design_validate (the callers check it:
 * the section is built without testing its margins again). */
int sbi_run_setup(run_ctx *r, const sb_design *d, sb_train_table *table, double *y0, sb_result *res,
                  char *err, size_t errlen);

/* 1 when the run must stop (the stop flag, or the wall-time budget spent; r->stopped says
 * which); reads the clock once every few calls. Called once per right-hand side or RK4 step. */
int sbi_run_poll_stop(run_ctx *r);
/* The status and message of a run that sbi_run_poll_stop stopped at time t. */
int sbi_run_stop_status(const run_ctx *r, double t, char *err, size_t errlen);

/* A state's pose with what every function of it needs, computed once: the sine and cosine of
 * the pitch and the body-axis CG velocity. */
typedef struct kin {
    sb_pose s;
    double st, ct; /* sin and cos of the pitch */
    double u, w;   /* CG velocity, body axes */
} kin;

/* ---- dynamics.c ---- */

/* The pose of the state vector y of the mode, with its pitch's sine and cosine. */
void sbi_dyn_kin_of(const run_ctx *r, const double *y, kin *k);
/* Pose and CG velocity (body axes u, w; either may be NULL) from the state vector of the mode. */
void sbi_dyn_pose_of(const run_ctx *r, const double *y, sb_pose *s, double *u, double *w);
/* The penalty contact forces Fc[i], added to *Fz and *My (mode contact, points in contact). */
void sbi_dyn_contact_forces(const run_ctx *r, const kin *k, double q, double *Fc, double *Fz,
                            double *My);
/* The total penalty contact force at state y (0 outside mode contact or with no contact on);
 * *active (may be NULL) gets bit i set when point i pushes. */
double sbi_dyn_contact_total(const run_ctx *r, const double *y, unsigned *active);
/* dy = f(y); eo (may be NULL) receives the loads. Returns -1 on a non-finite load or rate. */
int sbi_dyn_eval_rhs(run_ctx *r, const double *y, double *dy, eval_out *eo);
/* Mode heel: the pivot's reaction R at y while pinned (0 when free); -1 on a non-finite load. */
int sbi_dyn_pivot_reaction(run_ctx *r, const double *y, double *R);
/* The free body's state y = (u, w, q, x, z, theta) of a pinned state (in place). */
void sbi_dyn_unpin_state(const run_ctx *r, double *y);
/* The penalty contact model acts on point i (mode contact; mode heel but for the pinned heel). */
int sbi_dyn_penalty_on_point(const run_ctx *r, int i);

/* ---- events.c ---- */

/* Clearances of a pose: heel and front contact points, and the lowest point of the whole petal
 * above the projectile surface. */
void sbi_events_clearances(const run_ctx *r, const kin *k, double *heel, double *front,
                           double *lowest);
/* The NEV event functions g at state y. */
void sbi_events_eval(run_ctx *r, const double *y, double *g);
/* The state the event functions g show (a point below: g < 0; separated: g > 0). */
void sbi_events_state_of(const double *g, int *below, int *sep_above);
/* Apply the events that fired (dir[i] = +1 rising, -1 falling, 0 none) at time t; 1 when the
 * right-hand side changed (the solver must be re-initialised), 0 when only the metrics' state. */
int sbi_events_handle(run_ctx *r, const int *dir, double t, tracker *tk, sb_result *res);
/* Mode heel: the pin releases at time t; y (pinned layout) becomes the free body's state and
 * the metrics close the pinned interval. */
void sbi_events_release(run_ctx *r, double *y, double t, tracker *tk, sb_result *res);
/* Mode heel, seated: the pin holds at t = 0 if its reaction R >= 0 and the heel's own initial
 * velocity does not take it off the surface; else it releases at t = 0 and y0 becomes the free
 * body's state (mode cg's). Called by sbi_run_setup, before the first sample. */
void sbi_events_pivot_start(run_ctx *r, double *y, sb_result *res);
/* A local minimum of the lowest point's clearance (EV_LOWRATE rising) at time t, with the
 * clearance there: kept when separated and lower than the ones before. */
void sbi_events_reapproach(tracker *tk, double t, double lowest);
/* The lowest point's clearance and its rate (the rate of the point that is lowest). */
void sbi_events_lowest(const run_ctx *r, const kin *k, double q, double *lowest, double *rate);
/* The seated start: one short RK4 step, then the state decides; returns the time reached. A
 * lifted start (initial.lift_mm > 0 or a pitch) starts at t = 0 without it. In mode heel the
 * pivot releases at t = 0 when its reaction is negative at once. */
double sbi_events_start(run_ctx *r, double *y, tracker *tk, sb_result *res, double *g);
/* What sbi_events_resync changed: the metrics' state or a flag (counted as an event), the
 * right-hand side (the solver must be re-initialised). */
enum { RESYNC_STATE = 1, RESYNC_RHS = 2, RESYNC_RELEASE = 4 };
/* Safety net at an output time (smp: the sample of a state); 0 when nothing
 * changed, else the RESYNC_* bits (RESYNC_RELEASE: a pinned heel whose reaction is negative
 * there, a release the event missed: the caller releases it, sbi_events_release). */
int sbi_events_resync(run_ctx *r, double t, const sb_sample *smp, tracker *tk, sb_result *res);

/* ---- rk4.c ---- */

/* One classical RK4 step of size h from y into out; -1 on a non-finite load. */
int sbi_rk4_step(run_ctx *r, const double *y, double h, double *out);
/* The fixed-step RK4 run from y (advanced in place) to the end of the design's run. */
int sbi_rk4_run(run_ctx *r, double *y, sb_result *res, char *err, size_t errlen);

/* ---- metrics.c ---- */

/* Appends a sample to res (grows the array: 1024 samples, doubled whenever nsamples reaches a
 * power of two beyond); -1 when out of memory. */
int sbi_metrics_push_sample(sb_result *res, const sb_sample *s);
/* The output sample of state y at time t (loads only when r->sample_loads); the pose it used in
 * *k (may be NULL). */
void sbi_metrics_make_sample(run_ctx *r, double t, const double *y, sb_sample *smp, kin *k);
/* Running maxima of |theta| and the contact force, and the continuous contact measures from
 * the last sample r tracked to smp. */
void sbi_metrics_track_sample(run_ctx *r, sb_result *res, const sb_sample *smp);
/* The end of a run at (t, y): closes the contact interval and fills the metrics of res. */
void sbi_metrics_finish(run_ctx *r, double t, const double *y, tracker *tk, sb_result *res);
/* The launch-load metrics of res (res->launch) from d's launch section on its built petal p:
 * all NaN and computed 0 without one. SB_OK, or sb_launch_check's error. */
int sbi_metrics_launch(const sb_design *d, const sb_petal *p, sb_result *res, char *err,
                       size_t errlen);

#endif
