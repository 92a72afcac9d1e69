/* run.c: the trajectory kernel: the 3-DoF petal dynamics of docs/model.md section 1 in the three
 * rotation modes of section 5, integrated by SUNDIALS CVODE with rootfinding on every event
 * of section 6 (or by a fixed-step RK4 cross-check with event location by step bisection),
 * and the metrics of section 7.
 * Depends on aero.h, geometry.h, design.h, kernel.h; SUNDIALS 6 (cvode, nvecserial, dense).
 * Re-entrant: each run owns its SUNContext, solver memory and buffers; no globals. */
#include "sabot/kernel.h"
#include "sabot/units.h"
#include "core/util.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "sabot/gasdyn.h"

#define NEQ 6
/* Events of the run: contact points (2), separation level, then the flow's. */
enum { EV_HEEL = 0, EV_FRONT = 1, EV_SEP = 2, EV_AERO = 3, NEV = EV_AERO + SB_AERO_NEVENTS };

/* Default contact: a line contact of aluminium (E = 70 GPa, nu = 0.33) on the dart's
 * tungsten alloy (E = 411 GPa, nu = 0.28): E* = 66.8 GPa; linearised line-contact stiffness
 * k = (pi/4) E* b with b the heel's arc length r_p * sector; damping ratio 0.2. */
#define E_STAR_AL_W 66.8e9
/* A run that handles more events than this is chattering: it stops with a message. */
#define MAX_EVENTS 100000
/* Relative slack on the end and output times, so a time equal to them up to round-off counts. */
#define TIME_SLACK 1e-12
/* RK4 fixed steps allowed per CVODE step of run.max_steps (its steps are far smaller). */
#define RK4_STEPS_PER_MAX_STEP 50
/* CVODE's configuration, chosen by measurement (docs/performance.md; `sabot bench`): Adams
 * with a fixed-point (functional) iteration, no Jacobian, and a step of at most 5 output
 * intervals. Against BDF with a dense Newton solver and a step of at most one output interval
 * (the previous default), on the 12 shipped design x mode runs, RHS evaluations fall from 11,959
 * to about 4,700 and every separation distance, contact time and max pitch stays within 1.5e-4
 * of a tight reference (BDF, rtol 1e-11, one output interval); larger steps gain nothing (the
 * kinks of the loads limit the step), smaller ones cost. The penalty contact is stiff but the
 * fixed-point iteration converges there with the steps the error test asks for anyway. */
#define MAX_STEP_OUTPUTS 5.0
/* The first step of a run, from the seated state, as a fraction of an output interval. */
#define SEATED_STEP_FRACTION 1e-3
#define CONTACT_DAMPING_RATIO 0.2

typedef struct run_ctx {
    const sb_design *d;
    sb_petal petal;
    sb_aero_ctx aero;
    sb_aero_mode amode;
    int contact_on[SB_NPOINTS]; /* contact mode: penalty force active */
    double k_c, c_c;            /* contact stiffness and damping */
    double lever_x, lever_z;    /* heel mode: CG relative to the heel, body axes */
    double I_heel;
    long rhs_evals;
    int failed;
    int debug_events; /* SABOT_DEBUG_EVENTS set: print every event on stderr */
    int sample_loads; /* samples carry the aerodynamic loads (sb_run); 0: sb_run_metrics */
} run_ctx;

/* Pose and CG velocity from the state vector of the mode. cg/contact: y = (u, w, q, x, z,
 * theta) as in docs/model.md; heel: y = (vHx, vHz, q, Hx, Hz, theta), the heel's velocity and
 * position in F. */
static void pose_of(const run_ctx *r, const double *y, sb_pose *s, double *u, double *w)
{
    double th = y[5], ct = cos(th), st = sin(th);
    if (r->d->run.mode == SB_MODE_HEEL) {
        double lx = r->lever_x, lz = r->lever_z;
        s->theta = th;
        s->x = y[3] + lx * ct - lz * st;
        s->z = y[4] + lx * st + lz * ct;
        s->vx = y[0] - y[2] * (lx * st + lz * ct);
        s->vz = y[1] + y[2] * (lx * ct - lz * st);
    } else {
        s->theta = th;
        s->x = y[3];
        s->z = y[4];
        s->vx = y[0] * ct - y[1] * st;
        s->vz = y[0] * st + y[1] * ct;
    }
    if (u) *u = s->vx * ct + s->vz * st;
    if (w) *w = -s->vx * st + s->vz * ct;
}

/* Radial velocity of a section point. */
static double point_zdot(const run_ctx *r, const sb_pose *s, double q, double xi, double rr)
{
    double xb = r->petal.mp.xi_cg - xi, zb = rr - r->petal.mp.r_cg;
    return s->vz + q * (xb * cos(s->theta) - zb * sin(s->theta));
}

typedef struct eval_out {
    sb_loads L;
    double Fc[SB_NPOINTS]; /* contact forces */
    double Fx, Fz, My;     /* totals in F about the CG */
} eval_out;

/* The penalty contact forces (mode contact, points whose contact is on): Fc[i] per point, added
 * to the radial force *Fz and the moment about the CG *My. Frictionless: a radial force N at the
 * point, only while the point is below the surface and pushes. */
static void contact_forces(const run_ctx *r, const sb_pose *s, double q, double *Fc, double *Fz,
                           double *My)
{
    const sb_petal *p = &r->petal;
    double ct = cos(s->theta), st = sin(s->theta);
    for (int i = 0; i < SB_NPOINTS; i++) {
        Fc[i] = 0.0;
        if (r->d->run.mode != SB_MODE_CONTACT || !r->contact_on[i]) continue;
        double dl = sb_point_clearance(p, s, p->pt_xi[i], p->pt_r[i]);
        double dd = point_zdot(r, s, q, p->pt_xi[i], p->pt_r[i]);
        double N = -r->k_c * dl - r->c_c * dd;
        if (N <= 0.0 || dl >= 0.0) continue;
        Fc[i] = N;
        double xb = p->mp.xi_cg - p->pt_xi[i], zb = p->pt_r[i] - p->mp.r_cg;
        *Fz += N;
        *My += (xb * ct - zb * st) * N;
    }
}

static int eval_rhs(run_ctx *r, const double *y, double *dy, eval_out *eo)
{
    r->rhs_evals++;
    const sb_petal *p = &r->petal;
    sb_pose s;
    double u, w;
    pose_of(r, y, &s, &u, &w);
    eval_out local;
    if (!eo) eo = &local;
    if (sb_aero_loads(&r->aero, &s, &r->amode, &eo->L) != SB_OK) return -1;
    double Fx = eo->L.Fx, Fz = eo->L.Fz, My = eo->L.My;
    double ct = cos(s.theta), st = sin(s.theta);
    contact_forces(r, &s, y[2], eo->Fc, &Fz, &My);
    eo->Fx = Fx;
    eo->Fz = Fz;
    eo->My = My;
    double m = p->mp.mass;
    if (r->d->run.mode == SB_MODE_HEEL) {
        /* rotation about the heel (paper's second method): moment about the heel, inertia
         * about the heel; the heel translates under the net force */
        double lx = r->lever_x, lz = r->lever_z;
        double rx = lx * ct - lz * st, rz = lx * st + lz * ct; /* CG relative to heel, in F */
        double Mh = My + rx * Fz - rz * Fx;
        dy[0] = Fx / m;
        dy[1] = Fz / m;
        dy[2] = Mh / r->I_heel;
        dy[3] = y[0];
        dy[4] = y[1];
        dy[5] = y[2];
    } else {
        double Fxb = Fx * ct + Fz * st, Fzb = -Fx * st + Fz * ct;
        double q = y[2];
        dy[0] = Fxb / m + q * w;
        dy[1] = Fzb / m - q * u;
        dy[2] = My / p->mp.Iyy;
        dy[3] = u * ct - w * st;
        dy[4] = u * st + w * ct;
        dy[5] = q;
    }
    for (int i = 0; i < NEQ; i++)
        if (!isfinite(dy[i])) return -1;
    return 0;
}

/* Lowest point of the whole petal above the projectile: the outline's vertices and the contact
 * points (the web's foot of a lift petal lies below the ring's outline); the cavity lies above
 * the inner face. */
static double min_clearance(const run_ctx *r, const sb_pose *s)
{
    double mc = INFINITY;
    for (int i = 0; i < r->petal.nverts; i++) {
        double c = sb_point_clearance(&r->petal, s, r->petal.vxi[i], r->petal.vr[i]);
        if (c < mc) mc = c;
    }
    for (int i = 0; i < SB_NPOINTS; i++) {
        double c = sb_point_clearance(&r->petal, s, r->petal.pt_xi[i], r->petal.pt_r[i]);
        if (c < mc) mc = c;
    }
    return mc;
}

static void eval_events(run_ctx *r, const double *y, double *g)
{
    sb_pose s;
    pose_of(r, y, &s, NULL, NULL);
    const sb_petal *p = &r->petal;
    double L = p->xi_heel;
    g[EV_HEEL] = sb_point_clearance(p, &s, p->pt_xi[SB_POINT_HEEL], p->pt_r[SB_POINT_HEEL]) / L;
    g[EV_FRONT] = sb_point_clearance(p, &s, p->pt_xi[SB_POINT_FRONT], p->pt_r[SB_POINT_FRONT]) / L;
    g[EV_SEP] = (min_clearance(r, &s) - r->d->run.separation_clearance) / L;
    sb_aero_events(&r->aero, &s, &r->amode, g + EV_AERO);
}

/* ---- CVODE callbacks ---- */

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector dy, void *ud)
{
    (void)t;
    run_ctx *r = ud;
    if (eval_rhs(r, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), NULL) != 0) {
        r->failed = 1;
        return 1; /* recoverable: CVODE retries with a smaller step */
    }
    return 0;
}

static int cv_root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    (void)t;
    eval_events(ud, N_VGetArrayPointer(y), g);
    return 0;
}

/* CVODE's messages (warnings such as t + h = t) are not printed: a failure is reported
 * through the run's status and message instead. */
static void cv_errh(int code, const char *module, const char *function, char *msg, void *ud)
{
    (void)code;
    (void)module;
    (void)function;
    (void)msg;
    (void)ud;
}

/* ---- metrics bookkeeping ---- */

/* What the metrics follow between events. A point is in contact while it is below the
 * projectile surface (in mode contact its penalty force is then on: r->contact_on mirrors it). */
typedef struct tracker {
    int below[SB_NPOINTS]; /* contact point below the surface */
    double t_contact_on;   /* start of the current contact interval, or -1 */
    int sep_above;         /* lowest point above the separation level */
    double t_sep;          /* last upward crossing of it */
} tracker;

static int res_push(sb_result *res, const sb_sample *s)
{
    if (res->nsamples == res->cap) {
        size_t nc = res->cap ? 2 * res->cap : 1024;
        sb_sample *ns = realloc(res->samples, nc * sizeof *ns);
        if (!ns) return -1;
        res->samples = ns;
        res->cap = nc;
    }
    res->samples[res->nsamples++] = *s;
    return 0;
}

static void make_sample(run_ctx *r, double t, const double *y, sb_sample *smp)
{
    double dy[NEQ];
    eval_out eo;
    sb_pose s;
    double u, w;
    pose_of(r, y, &s, &u, &w);
    memset(smp, 0, sizeof *smp);
    if (r->sample_loads) {
        long saved = r->rhs_evals;
        if (eval_rhs(r, y, dy, &eo) != 0) memset(&eo, 0, sizeof eo);
        r->rhs_evals = saved; /* samples are not solver work */
    } else {
        /* metrics only (sb_run_metrics): no aerodynamic loads in the samples, only what the
         * metrics read (state, clearances, contact forces) */
        memset(&eo, 0, sizeof eo);
        eo.L.regime = SB_REGIME_OFF;
        double Fz = 0.0, My = 0.0;
        contact_forces(r, &s, y[2], eo.Fc, &Fz, &My);
    }
    const sb_petal *p = &r->petal;
    smp->t = t;
    smp->downrange = r->aero.V * t;
    smp->x = s.x;
    smp->z = s.z;
    smp->theta = s.theta;
    smp->u = u;
    smp->w = w;
    smp->q = y[2];
    smp->vx = s.vx;
    smp->heel_clearance =
        sb_point_clearance(p, &s, p->pt_xi[SB_POINT_HEEL], p->pt_r[SB_POINT_HEEL]);
    smp->front_clearance =
        sb_point_clearance(p, &s, p->pt_xi[SB_POINT_FRONT], p->pt_r[SB_POINT_FRONT]);
    smp->min_clearance = min_clearance(r, &s);
    smp->Fx = eo.Fx;
    smp->Fz = eo.Fz;
    smp->My = eo.My;
    smp->contact_force = eo.Fc[0] + eo.Fc[1];
    smp->regime = eo.L.regime;
    smp->reflections = eo.L.reflections;
}

static int event_of_point(int i)
{
    return i == SB_POINT_HEEL ? EV_HEEL : EV_FRONT;
}

/* New contact and separation state at time t: contact intervals open and close, the contact
 * flags of mode contact follow, the last upward crossing of the separation level is kept. */
static void set_state(run_ctx *r, tracker *tk, sb_result *res, double t, const int *below,
                      int sep_above)
{
    int was = tk->t_contact_on >= 0.0, now = 0;
    for (int i = 0; i < SB_NPOINTS; i++) {
        if (below[i] && !tk->below[i] && res->contact_point < 0) res->contact_point = i;
        tk->below[i] = below[i];
        r->contact_on[i] = r->d->run.mode == SB_MODE_CONTACT && below[i];
        now |= below[i];
    }
    if (!was && now) tk->t_contact_on = t;
    if (was && !now) {
        res->contact_time += t - tk->t_contact_on;
        tk->t_contact_on = -1.0;
    }
    if (sep_above && !tk->sep_above) tk->t_sep = t;
    tk->sep_above = sep_above;
}

/* The state the event functions g show (a point below: g < 0; separated: g > 0). */
static void state_of(const double *g, int *below, int *sep_above)
{
    for (int i = 0; i < SB_NPOINTS; i++)
        below[i] = g[event_of_point(i)] < 0.0;
    *sep_above = g[EV_SEP] > 0.0;
}

/* Apply the flag changes of the events that fired (dir[i] = +1 rising, -1 falling, 0 none)
 * and update the metrics at event time t. At a root the function is ~0, so the side is the
 * event's direction, not the sign of g. */
static void handle_events(run_ctx *r, const int *dir, double t, tracker *tk, sb_result *res)
{
    int below[SB_NPOINTS], sep_above = tk->sep_above;
    for (int i = 0; i < SB_NPOINTS; i++) {
        int ev = event_of_point(i);
        below[i] = dir[ev] ? dir[ev] < 0 : tk->below[i];
    }
    if (dir[EV_SEP]) sep_above = dir[EV_SEP] > 0;
    set_state(r, tk, res, t, below, sep_above);
    /* flow mode flags */
    const int *da = dir + EV_AERO;
    if (da[SB_AEV_DETACH]) r->amode.detached = da[SB_AEV_DETACH] < 0;
    if (da[SB_AEV_SEALED]) r->amode.started = da[SB_AEV_SEALED] > 0;
    res->events++;
    if (r->debug_events) {
        fprintf(stderr, "event t=%.9e:", t);
        for (int i = 0; i < NEV; i++)
            if (dir[i]) fprintf(stderr, " %d%c", i, dir[i] > 0 ? '+' : '-');
        fprintf(stderr, " detached=%d started=%d\n", r->amode.detached, r->amode.started);
    }
}

/* ---- setup ---- */

static int setup(run_ctx *r, const sb_design *d, double *y0, sb_result *res, char *err,
                 size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->d = d;
    r->debug_events = getenv("SABOT_DEBUG_EVENTS") != NULL;
    int rc = sb_petal_build(d, &r->petal, err, errlen);
    if (rc != SB_OK) return rc;
    rc = sb_aero_ctx_init(&r->aero, d, &r->petal, err, errlen);
    if (rc != SB_OK) return rc;
    const sb_massprops *mp = &r->petal.mp;
    double b = r->petal.r_p * 2.0 * r->petal.zeta;
    r->k_c = d->contact.stiffness > 0.0 ? d->contact.stiffness : 0.25 * SB_PI * E_STAR_AL_W * b;
    r->c_c = d->contact.damping >= 0.0 ? d->contact.damping
                                       : 2.0 * CONTACT_DAMPING_RATIO * sqrt(r->k_c * mp->mass);
    r->lever_x = r->petal.pt_xi[SB_POINT_HEEL] - mp->xi_cg;
    r->lever_z = mp->r_cg - r->petal.pt_r[SB_POINT_HEEL];
    r->I_heel = mp->Iyy + mp->mass * (r->lever_x * r->lever_x + r->lever_z * r->lever_z);
    /* initial state: seated (z = r_cg, theta = 0), velocities from the design */
    double u0 = d->init.u, w0 = d->init.w, q0 = d->init.q;
    if (d->run.mode == SB_MODE_HEEL) {
        /* heel velocity = CG velocity - q x lever */
        y0[0] = u0 + q0 * r->lever_z;
        y0[1] = w0 - q0 * r->lever_x;
        y0[2] = q0;
        y0[3] = -r->lever_x;
        y0[4] = mp->r_cg - r->lever_z;
        y0[5] = 0.0;
    } else {
        y0[0] = u0;
        y0[1] = w0;
        y0[2] = q0;
        y0[3] = 0.0;
        y0[4] = mp->r_cg;
        y0[5] = 0.0;
    }
    sb_pose s;
    pose_of(r, y0, &s, NULL, NULL);
    sb_aero_classify(&r->aero, &s, NULL, &r->amode);
    memset(res, 0, sizeof *res);
    res->mode = d->run.mode;
    res->integrator = d->run.integrator;
    res->mach = d->flight.mach;
    res->velocity = r->aero.V;
    res->mp = *mp;
    res->contact_point = -1;
    res->gap_threshold = r->aero.h_v;
    return SB_OK;
}

static void finish(run_ctx *r, double t, const double *y, tracker *tk, sb_result *res)
{
    double g[NEV];
    eval_events(r, y, g);
    if (tk->t_contact_on >= 0.0) res->contact_time += t - tk->t_contact_on;
    /* at the end: in contact only if a point is below the surface now (in mode contact its
     * force then pushes); separated only if the lowest point is above the level now, and then
     * since the last upward crossing */
    int below[SB_NPOINTS], sep_above;
    state_of(g, below, &sep_above);
    res->in_contact_at_end = below[SB_POINT_HEEL] || below[SB_POINT_FRONT];
    res->separation_reached = sep_above && tk->sep_above;
    res->contact_distance = res->contact_time * r->aero.V;
    res->separation_time = res->separation_reached ? tk->t_sep : 0.0;
    res->separation_distance = res->separation_reached ? tk->t_sep * r->aero.V : 0.0;
    res->final_time = t;
    res->final_downrange = t * r->aero.V;
    sb_pose s;
    pose_of(r, y, &s, NULL, NULL);
    res->axial_velocity_lost = -s.vx;
    res->rhs_evals = r->rhs_evals;
    /* pitch up to the separation point: what the petal does while it can still touch the dart */
    res->max_theta_to_sep = 0.0;
    for (size_t i = 0; i < res->nsamples; i++) {
        const sb_sample *smp = &res->samples[i];
        if (res->separation_reached && smp->t > res->separation_time) break;
        res->max_theta_to_sep = fmax(res->max_theta_to_sep, fabs(smp->theta));
    }
}

static void track_sample(sb_result *res, const sb_sample *smp)
{
    if (fabs(smp->theta) > res->max_theta) res->max_theta = fabs(smp->theta);
    if (smp->contact_force > res->peak_contact_force) res->peak_contact_force = smp->contact_force;
}

/* The seated start: the petal sits on the projectile, so the contact and no-gap event
 * functions start exactly at zero, where neither a root finder nor the metrics can tell on which
 * side the petal goes. The first step is one short RK4 step (1e-3 of an output interval); from
 * its end on no event function is zero, and the state there decides: a point that went below
 * the surface is in contact from t = 0, a petal that lifts off at once has no contact at all.
 * y is advanced in place; returns the time reached (0 on failure of the step). */
static int rk4_step(run_ctx *r, const double *y, double h, double *out);
static double start_events(run_ctx *r, double *y, tracker *tk, sb_result *res, double *g)
{
    *tk = (tracker){{0, 0}, -1.0, 0, 0.0};
    double h = SEATED_STEP_FRACTION * r->d->run.output_interval / r->aero.V, y1[NEQ];
    double t = 0.0;
    if (rk4_step(r, y, h, y1) == 0) {
        memcpy(y, y1, sizeof y1);
        t = h;
    }
    eval_events(r, y, g);
    int below[SB_NPOINTS], sep_above;
    state_of(g, below, &sep_above);
    set_state(r, tk, res, 0.0, below, sep_above);
    return t;
}

/* Safety net at every output time: a frozen flag or a metric state that no longer matches the
 * state (an event function that crossed zero twice within a step, so no root was seen) is
 * brought in line at this time, so a stale flag lives at most one output interval. Returns 1
 * when something changed (the solver is then re-initialised; counted as an event). */
static int resync(run_ctx *r, double t, const double *y, tracker *tk, sb_result *res)
{
    int changed = 0;
    sb_pose ps;
    pose_of(r, y, &ps, NULL, NULL);
    sb_aero_mode fresh;
    sb_aero_classify(&r->aero, &ps, &r->amode, &fresh);
    if (fresh.detached != r->amode.detached) {
        r->amode.detached = fresh.detached;
        changed = 1;
    }
    double g[NEV];
    eval_events(r, y, g);
    int below[SB_NPOINTS], sep_above;
    state_of(g, below, &sep_above);
    if (below[0] != tk->below[0] || below[1] != tk->below[1] || sep_above != tk->sep_above) {
        set_state(r, tk, res, t, below, sep_above);
        changed = 1;
    }
    if (changed) {
        res->events++;
        if (r->debug_events) fprintf(stderr, "resync t=%.9e\n", t);
    }
    return changed;
}

/* ---- CVODE driver ---- */

static int run_cvode(run_ctx *r, double *y0, sb_result *res, char *err, size_t errlen)
{
    const sb_design *d = r->d;
    SUNContext sctx = NULL;
    if (SUNContext_Create(NULL, &sctx) != 0)
        return sb_fail(err, errlen, SB_ERR_SOLVER, "cannot create SUNDIALS context");
    N_Vector y = N_VNew_Serial(NEQ, sctx), atol = N_VNew_Serial(NEQ, sctx);
    SUNNonlinearSolver NLS = SUNNonlinSol_FixedPoint(y, 0, sctx);
    /* a dense linear solver is attached although the fixed-point iteration never calls it:
     * with it CVODE's iteration takes fewer corrections (measured on the conventional petal,
     * mode cg: 372 RHS evaluations with it, 553 without, the same metrics within 1e-4) */
    SUNMatrix A = SUNDenseMatrix(NEQ, NEQ, sctx);
    SUNLinearSolver LS = SUNLinSol_Dense(y, A, sctx);
    void *cv = CVodeCreate(CV_ADAMS, sctx);
    int status = SB_OK;
    if (!y || !atol || !NLS || !A || !LS || !cv) {
        status = sb_fail(err, errlen, SB_ERR_NOMEM, "cannot allocate the CVODE solver");
        goto done;
    }
    memcpy(N_VGetArrayPointer(y), y0, NEQ * sizeof(double));
    double Lp = r->petal.xi_heel, V = r->aero.V;
    double al = d->run.atol_length;
    double *at = N_VGetArrayPointer(atol);
    at[0] = at[1] = al * V / Lp;
    at[2] = al / Lp * V / Lp;
    at[3] = at[4] = al;
    at[5] = al / Lp;
    double t_end = d->run.until_downrange / V;
    double dt_out = d->run.output_interval / V;
    sb_sample smp;
    make_sample(r, 0.0, y0, &smp);
    track_sample(res, &smp);
    if (res_push(res, &smp) != 0) {
        status = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        goto done;
    }
    tracker tk;
    double t0;
    {
        double g[NEV];
        t0 = start_events(r, y0, &tk, res, g);
    }
    memcpy(N_VGetArrayPointer(y), y0, NEQ * sizeof(double));
    if (CVodeInit(cv, cv_rhs, t0, y) != 0 || CVodeSVtolerances(cv, d->run.rtol, atol) != 0 ||
        CVodeSetUserData(cv, r) != 0 || CVodeSetLinearSolver(cv, LS, A) != 0 ||
        CVodeSetNonlinearSolver(cv, NLS) != 0 || CVodeRootInit(cv, NEV, cv_root) != 0 ||
        CVodeSetStopTime(cv, t_end) != 0 || CVodeSetMaxNumSteps(cv, d->run.max_steps) != 0 ||
        CVodeSetMaxStep(cv, MAX_STEP_OUTPUTS * dt_out) != 0) {
        status = sb_fail(err, errlen, SB_ERR_SOLVER, "CVODE setup failed");
        goto done;
    }
    CVodeSetNoInactiveRootWarn(cv);
    CVodeSetErrHandlerFn(cv, cv_errh, r);
    double t = t0, tout = dt_out;
    int rootsfound[NEV];
    long nsteps_total = 1; /* the seated step */
    double impulse = 0.0, t_last = 0.0, fc_last = 0.0;
    while (t < t_end * (1.0 - TIME_SLACK)) {
        if (tout > t_end) tout = t_end;
        int flag = CVode(cv, tout, y, &t, CV_NORMAL);
        long ns = 0;
        CVodeGetNumSteps(cv, &ns);
        if (flag < 0) {
            char *fname = CVodeGetReturnFlagName(flag);
            status = sb_fail(err, errlen, SB_ERR_SOLVER, "CVODE failed at t = %.6g s: %s%s", t,
                             fname ? fname : "?", r->failed ? " (non-finite load)" : "");
            free(fname);
            break;
        }
        double *yy = N_VGetArrayPointer(y);
        make_sample(r, t, yy, &smp);
        /* contact impulse by the trapezoidal rule over samples and events */
        impulse += 0.5 * (fc_last + smp.contact_force) * (t - t_last);
        t_last = t;
        fc_last = smp.contact_force;
        track_sample(res, &smp);
        if (flag == CV_ROOT_RETURN) {
            CVodeGetRootInfo(cv, rootsfound);
            handle_events(r, rootsfound, t, &tk, res);
            nsteps_total += ns;
            if (nsteps_total > d->run.max_steps) {
                status = sb_fail(err, errlen, SB_ERR_SOLVER,
                                 "step limit (run.max_steps = %ld) reached at t = %.6g s",
                                 d->run.max_steps, t);
                break;
            }
            if (res->events > MAX_EVENTS) {
                status =
                    sb_fail(err, errlen, SB_ERR_SOLVER,
                            "event limit (%d) reached at t = %.6g s (chattering)", MAX_EVENTS, t);
                break;
            }
            /* re-initialise: no step straddles the discontinuity of the loads */
            CVodeReInit(cv, t, y);
            make_sample(r, t, yy, &smp);
            fc_last = smp.contact_force;
            continue;
        }
        if (res_push(res, &smp) != 0) {
            status = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
            break;
        }
        if (resync(r, t, yy, &tk, res)) {
            nsteps_total += ns;
            CVodeReInit(cv, t, y);
            ns = 0;
        }
        if (nsteps_total + ns > d->run.max_steps) {
            status = sb_fail(err, errlen, SB_ERR_SOLVER,
                             "step limit (run.max_steps = %ld) reached at t = %.6g s",
                             d->run.max_steps, t);
            break;
        }
        tout += dt_out;
    }
    long ns = 0;
    CVodeGetNumSteps(cv, &ns);
    res->steps = nsteps_total + ns;
    res->contact_impulse = impulse;
    finish(r, t, N_VGetArrayPointer(y), &tk, res);
done:
    if (cv) CVodeFree(&cv);
    if (NLS) SUNNonlinSolFree(NLS);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (atol) N_VDestroy(atol);
    SUNContext_Free(&sctx);
    return status;
}

/* ---- RK4 driver (the paper's method, kept as a cross-check) ---- */

static int rk4_step(run_ctx *r, const double *y, double h, double *out)
{
    double k1[NEQ], k2[NEQ], k3[NEQ], k4[NEQ], yt[NEQ];
    if (eval_rhs(r, y, k1, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        yt[i] = y[i] + 0.5 * h * k1[i];
    if (eval_rhs(r, yt, k2, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        yt[i] = y[i] + 0.5 * h * k2[i];
    if (eval_rhs(r, yt, k3, NULL)) return -1;
    for (int i = 0; i < NEQ; i++)
        yt[i] = y[i] + h * k3[i];
    if (eval_rhs(r, yt, k4, NULL)) return -1;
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
        any |= dir[i] != 0;
    }
    return any;
}

static int run_rk4(run_ctx *r, double *y, sb_result *res, char *err, size_t errlen)
{
    const sb_design *d = r->d;
    double V = r->aero.V;
    double t_end = d->run.until_downrange / V, dt_out = d->run.output_interval / V;
    double h = d->run.rk4_step;
    tracker tk;
    double g0[NEV], g1[NEV];
    sb_sample smp;
    make_sample(r, 0.0, y, &smp);
    track_sample(res, &smp);
    if (res_push(res, &smp)) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    double t = start_events(r, y, &tk, res, g0);
    double tnext_out = dt_out, impulse = 0.0, fc_last = smp.contact_force;
    long steps = 1; /* the seated step */
    int dir[NEV];
    while (t < t_end * (1.0 - TIME_SLACK)) {
        double hs = fmin(h, t_end - t);
        if (t + hs > tnext_out) hs = tnext_out - t;
        double y1[NEQ];
        {
            /* flow flags from the state at the start of each step (hysteresis kept) */
            sb_pose ps;
            pose_of(r, y, &ps, NULL, NULL);
            sb_aero_mode fresh;
            sb_aero_classify(&r->aero, &ps, &r->amode, &fresh);
            r->amode = fresh;
        }
        if (rk4_step(r, y, hs, y1))
            return sb_fail(err, errlen, SB_ERR_SOLVER, "non-finite load at t = %.6g s", t);
        eval_events(r, y1, g1);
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
            handle_events(r, dir, te, &tk, res);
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
            make_sample(r, t, y, &smp);
            impulse += 0.5 * (fc_last + smp.contact_force) * (t - (tnext_out - dt_out));
            fc_last = smp.contact_force;
            track_sample(res, &smp);
            if (res_push(res, &smp)) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
            tnext_out += dt_out;
        }
    }
    res->steps = steps;
    res->contact_impulse = impulse;
    finish(r, t, y, &tk, res);
    return SB_OK;
}

static int run_with(const sb_design *d, int sample_loads, sb_result *res, char *err, size_t errlen)
{
    double t0 = sb_clock_now();
    memset(res, 0, sizeof *res);
    run_ctx *r = malloc(sizeof *r);
    if (!r) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    double y[NEQ];
    int rc = setup(r, d, y, res, err, errlen);
    r->sample_loads = sample_loads;
    if (rc == SB_OK) {
        if (d->run.integrator == SB_INTEGRATOR_RK4)
            rc = run_rk4(r, y, res, err, errlen);
        else
            rc = run_cvode(r, y, res, err, errlen);
    }
    res->rhs_evals = r->rhs_evals;
    free(r);
    res->wall_time = sb_clock_now() - t0;
    return rc;
}

int sb_run(const sb_design *d, sb_result *res, char *err, size_t errlen)
{
    return run_with(d, 1, res, err, errlen);
}

int sb_run_metrics(const sb_design *d, sb_result *res, char *err, size_t errlen)
{
    return run_with(d, 0, res, err, errlen);
}

void sb_result_free(sb_result *res)
{
    if (!res) return;
    free(res->samples);
    res->samples = NULL;
    res->nsamples = res->cap = 0;
}

/* ---- metrics by name ---- */

static const char *const metric_names[] = {"contact_time_s",
                                           "contact_distance_m",
                                           "separation_distance_m",
                                           "separation_time_s",
                                           "max_theta_deg",
                                           "max_theta_to_separation_deg",
                                           "final_downrange_m",
                                           "axial_velocity_lost_mps",
                                           "contact_impulse_Ns",
                                           "peak_contact_force_N",
                                           "mass_kg",
                                           "Iyy_kg_m2",
                                           "x_cg_m",
                                           "r_cg_m",
                                           NULL};

const char *const *sb_metric_names(void)
{
    return metric_names;
}

int sb_result_metric(const sb_result *res, const char *name, double *value, int *reached)
{
    int ok = 1;
    double v = 0.0;
    if (!strcmp(name, "contact_time_s"))
        v = res->contact_time;
    else if (!strcmp(name, "contact_distance_m"))
        v = res->contact_distance;
    else if (!strcmp(name, "separation_distance_m")) {
        v = res->separation_distance;
        ok = res->separation_reached;
    } else if (!strcmp(name, "separation_time_s")) {
        v = res->separation_time;
        ok = res->separation_reached;
    } else if (!strcmp(name, "max_theta_deg"))
        v = res->max_theta * SB_DEG_PER_RAD;
    else if (!strcmp(name, "max_theta_to_separation_deg"))
        v = res->max_theta_to_sep * SB_DEG_PER_RAD;
    else if (!strcmp(name, "final_downrange_m"))
        v = res->final_downrange;
    else if (!strcmp(name, "axial_velocity_lost_mps"))
        v = res->axial_velocity_lost;
    else if (!strcmp(name, "contact_impulse_Ns"))
        v = res->contact_impulse;
    else if (!strcmp(name, "peak_contact_force_N"))
        v = res->peak_contact_force;
    else if (!strcmp(name, "mass_kg"))
        v = res->mp.mass;
    else if (!strcmp(name, "Iyy_kg_m2"))
        v = res->mp.Iyy;
    else if (!strcmp(name, "x_cg_m"))
        v = res->mp.xi_cg;
    else if (!strcmp(name, "r_cg_m"))
        v = res->mp.r_cg;
    else
        return SB_ERR_INPUT;
    *value = v;
    if (reached) *reached = ok;
    return SB_OK;
}

int sb_result_at_downrange(const sb_result *res, double downrange, sb_sample *out)
{
    if (!res->nsamples) return SB_ERR_INPUT;
    const sb_sample *s = res->samples;
    size_t n = res->nsamples;
    if (downrange <= s[0].downrange) {
        *out = s[0];
        return SB_OK;
    }
    if (downrange >= s[n - 1].downrange) {
        *out = s[n - 1];
        return SB_OK;
    }
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (s[mid].downrange <= downrange)
            lo = mid;
        else
            hi = mid;
    }
    double f = (downrange - s[lo].downrange) / (s[hi].downrange - s[lo].downrange);
    *out = s[lo];
#define LERP(fld) (out->fld = s[lo].fld + f * (s[hi].fld - s[lo].fld))
    LERP(t);
    LERP(downrange);
    LERP(x);
    LERP(z);
    LERP(theta);
    LERP(u);
    LERP(w);
    LERP(q);
    LERP(vx);
    LERP(heel_clearance);
    LERP(front_clearance);
    LERP(min_clearance);
    LERP(Fx);
    LERP(Fz);
    LERP(My);
    LERP(contact_force);
#undef LERP
    return SB_OK;
}

/* ---- coefficients (paper Table 3) ---- */

int sb_compute_coeffs(const sb_design *d, sb_coeffs *c, char *err, size_t errlen)
{
    run_ctx *r = malloc(sizeof *r);
    if (!r) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_result res;
    double y[NEQ];
    sb_design dd = *d;
    dd.run.mode = SB_MODE_CG;
    dd.init.u = dd.init.w = dd.init.q = 0.0;
    int rc = setup(r, &dd, y, &res, err, errlen);
    if (rc == SB_OK) {
        sb_pose s;
        pose_of(r, y, &s, NULL, NULL);
        sb_loads L;
        rc = sb_aero_loads(&r->aero, &s, &r->amode, &L);
        if (rc != SB_OK) {
            rc = sb_fail(err, errlen, SB_ERR_SOLVER, "non-finite seated loads");
        } else {
            double g = d->flight.gamma, M = d->flight.mach;
            c->q_inf = 0.5 * g * d->flight.p_inf * M * M;
            c->S_ref = SB_PI * d->geom.R_b * d->geom.R_b;
            c->L_ref = d->geom.L;
            c->Fx = L.Fx;
            c->Fz = L.Fz;
            c->My = L.My;
            c->CD = -L.Fx / (c->q_inf * c->S_ref);
            c->CL = L.Fz / (c->q_inf * c->S_ref);
            c->CM = L.My / (c->q_inf * c->S_ref * c->L_ref);
            c->xi_ref = r->petal.mp.xi_cg;
            c->r_ref = r->petal.mp.r_cg;
            c->h_v = r->aero.h_v;
        }
    }
    free(r);
    return rc;
}
