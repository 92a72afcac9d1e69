/* run.c: the trajectory kernel's entry points: the setup of a run (petal, loads, contact
 * constants, the seated initial state) and the CVODE driver that integrates the 3-DoF petal
 * dynamics of docs/model.md section 1 in the three rotation modes of section 5 with
 * rootfinding on every event of section 6, and sb_run / sb_run_metrics, which pick it or the
 * fixed-step RK4 cross-check (rk4.c).
 * Every run checks its design first (sb_design_validate: the key table's ranges, the geometric
 * margins and the relations), once: the setup then builds the section without testing the
 * margins again (sbi_petal_build_checked), and a caller that checked the design itself (the
 * objective) says so with sb_run_opts.validated.
 * Depends on run_impl.h and the kernel's other files (dynamics.c, events.c, metrics.c, rk4.c),
 * nvec_fast.c (the vector operations), aero.h, geometry.h and physics/geometry_impl.h, design.h,
 * core/util.h (the clock); SUNDIALS 6 (cvode, nvecserial, dense).
 * Re-entrant: each run owns its SUNContext, solver memory and buffers; no globals. */
#include "kernel/run_impl.h"
#include "kernel/nvec_fast.h"
#include "physics/geometry_impl.h"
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

/* Default contact: a line contact of aluminium (E = 70 GPa, nu = 0.33) on the dart's
 * tungsten alloy (E = 411 GPa, nu = 0.28): E* = 66.8 GPa; linearised line-contact stiffness
 * k = (pi/4) E* b with b the heel's arc length r_p * sector; damping ratio 0.2. */
#define E_STAR_AL_W 66.8e9
/* CVODE's configuration, chosen by measurement (docs/performance.md; `sabot bench`): Adams
 * with a fixed-point (functional) iteration, no Jacobian, and a step of at most 20 output
 * intervals. Against BDF with a dense Newton solver and a step of at most one output interval
 * (an earlier default), on the 12 shipped design x mode runs, RHS evaluations fall from 11,959
 * to about 4,700 and every separation distance, contact time and max pitch stays within 1.5e-4
 * of a tight reference (BDF, rtol 1e-11, one output interval). Since the output samples are
 * interpolated on each step's Hermite cubic (step_interp), a step may span many of them: 20
 * output intervals against 5 take lift cg from 199 to about 160 steps (4.10 -> 3.69 M
 * instructions) and keep every metric of the 12 runs within 2.3e-4 of a rtol 1e-11 reference
 * (5: 3.3e-4); beyond 20 the error test limits the step anyway. The penalty contact is stiff
 * but the fixed-point iteration converges there with the steps the error test asks for. */
#define MAX_STEP_OUTPUTS 20.0
#define MAX_STEP_CONTACT_OUTPUTS 5.0
#define CONTACT_DAMPING_RATIO 0.2

/* ---- setup ---- */

int sbi_run_setup(run_ctx *r, const sb_design *d, sb_train_table *table, double *y0, sb_result *res,
                  char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->d = d;
    /* d is checked (sb_design_validate, margins included): the section without its margins */
    int rc = sbi_petal_build_checked(d, &r->petal, err, errlen);
    if (rc != SB_OK) return rc;
    rc = sb_aero_ctx_init(&r->aero, d, &r->petal, err, errlen);
    if (rc != SB_OK) return rc;
    r->aero.train_table = table;
    const sb_massprops *mp = &r->petal.mp;
    double b = r->petal.r_p * 2.0 * r->petal.zeta;
    r->k_c = d->contact.stiffness > 0.0 ? d->contact.stiffness : 0.25 * SB_PI * E_STAR_AL_W * b;
    r->c_c = d->contact.damping >= 0.0 ? d->contact.damping
                                       : 2.0 * CONTACT_DAMPING_RATIO * sqrt(r->k_c * mp->mass);
    r->lever_x = r->petal.pt_xi[SB_POINT_HEEL] - mp->xi_cg;
    r->lever_z = mp->r_cg - r->petal.pt_r[SB_POINT_HEEL];
    const sb_petal *p = &r->petal;
    for (int i = 0; i < p->nverts + SB_NPOINTS; i++) {
        int v = i < p->nverts;
        r->low_xb[i] = mp->xi_cg - (v ? p->vxi[i] : p->pt_xi[i - p->nverts]);
        r->low_zb[i] = (v ? p->vr[i] : p->pt_r[i - p->nverts]) - mp->r_cg;
    }
    r->nlow = p->nverts + SB_NPOINTS;
    /* initial state: seated (z = r_cg, theta = 0) unless initial.lift_mm or initial.theta_deg
     * move it, velocities from the design */
    r->seated = d->init.lift == 0.0 && d->init.theta == 0.0;
    y0[0] = d->init.u;
    y0[1] = d->init.w;
    y0[2] = d->init.q;
    y0[3] = 0.0;
    y0[4] = mp->r_cg + d->init.lift;
    y0[5] = d->init.theta;
    memcpy(r->y0_free, y0, sizeof r->y0_free);
    if (d->run.mode == SB_MODE_HEEL && r->seated) {
        /* the heel on the surface: pinned, the state the heel's (sbi_dyn_kin_of); CG velocity =
         * heel velocity + q x lever, and the heel's radial velocity is 0 (the pin) */
        double ct = cos(y0[5]), st = sin(y0[5]);
        double vx = y0[0] * ct - y0[1] * st;
        double rz = r->lever_x * st + r->lever_z * ct;
        r->pinned = 1;
        y0[0] = vx + y0[2] * rz;
        y0[1] = 0.0;
        y0[3] = -(r->lever_x * ct - r->lever_z * st);
        y0[4] = 0.0;
    }
    sb_pose s;
    sbi_dyn_pose_of(r, y0, &s, NULL, NULL);
    sb_aero_classify(&r->aero, &s, NULL, &r->amode);
    memset(res, 0, sizeof *res);
    res->mode = d->run.mode;
    res->integrator = d->run.integrator;
    res->mach = d->flight.mach;
    res->velocity = r->aero.V;
    res->mp = *mp;
    res->contact_point = -1;
    res->gap_threshold = r->aero.h_v;
    res->work = res->work_abs = NAN;
    res->min_clearance_after_sep = res->reapproach_time = res->reapproach_distance = NAN;
    if (d->run.mode == SB_MODE_HEEL && !r->seated) res->pivot_released = 1; /* at t = 0 */
    sbi_events_pivot_start(r, y0, res);
    return SB_OK;
}

/* ---- CVODE callbacks ---- */

/* Right-hand sides between two reads of the clock: about 64 us of work, against 20 ns a read. */
#define POLL_EVERY 64

int sbi_run_poll_stop(run_ctx *r)
{
    if (r->stopped) return 1;
    if (r->stop && atomic_load_explicit(r->stop, memory_order_relaxed)) r->stopped = STOP_FLAG;
    if (!r->stopped && ++r->polls % POLL_EVERY == 0 && sb_clock_now() > r->deadline)
        r->stopped = STOP_WALL;
    return r->stopped != 0;
}

int sbi_run_stop_status(const run_ctx *r, double t, char *err, size_t errlen)
{
    if (r->stopped == STOP_FLAG)
        return sb_fail(err, errlen, SB_ERR_INTERRUPTED, "interrupted at t = %.6g s", t);
    return sb_fail(err, errlen, SB_ERR_SOLVER,
                   "wall-time budget (run.max_wall_s = %g s) spent at t = %.6g s",
                   r->d->run.max_wall, t);
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector dy, void *ud)
{
    (void)t;
    run_ctx *r = ud;
    if (sbi_run_poll_stop(r)) return -1; /* unrecoverable: CVode returns at once */
    if (sbi_dyn_eval_rhs(r, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), NULL) != 0) {
        r->failed = 1;
        return 1; /* recoverable: CVODE retries with a smaller step */
    }
    return 0;
}

static int cv_root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    (void)t;
    sbi_events_eval(ud, N_VGetArrayPointer(y), g);
    return 0;
}

/* Where CVODE's error handler keeps the last error's text (ud: a char[CV_MSG_LEN]). */
#define CV_MSG_LEN 256

/* CVODE's messages are never printed (the library does not print, docs/library.md): warnings
 * (t + h = t) are dropped, and the last error's text is kept for the run's message. Installed
 * as soon as CVODE's memory exists, so that setup calls report through it too. */
static void cv_errh(int code, const char *module, const char *function, char *msg, void *ud)
{
    if (code >= 0 || !ud) return; /* a warning */
    snprintf((char *)ud, CV_MSG_LEN, "%s: %s: %s", module ? module : "CVODE",
             function ? function : "?", msg ? msg : "?");
}

/* ---- CVODE driver ---- */

/* The solver objects of one run (NULL until created; freed by cvode_free). */
typedef struct cvode_solver {
    SUNContext sctx;
    N_Vector y, atol;
    N_Vector yo; /* an output time's state, interpolated */
    /* CVODE's Nordsieck vectors z0 (the state at the step's end) and z1 (the step times the
     * derivative there), read after each step (CVodeGetNonlinearSystemData); not owned */
    N_Vector zn0, zn1;
    SUNNonlinearSolver NLS;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *cv;
    char msg[CV_MSG_LEN]; /* CVODE's last error message ("" for none): cv_errh */
} cvode_solver;

/* The state vector, the tolerances, the solvers and CVODE's memory (s->sctx created). */
static int cvode_create(cvode_solver *s, char *err, size_t errlen)
{
    SUNContext sctx = s->sctx;
    s->y = N_VNew_Serial(NEQ, sctx);
    s->atol = N_VNew_Serial(NEQ, sctx);
    s->yo = N_VNew_Serial(NEQ, sctx);
    /* fused vector operations (one loop for a linear combination instead of one linear sum per
     * term; the operation is the output vector's): CVODE's vectors are clones of y, and
     * CVodeGetDky writes into yo */
    if (s->y) N_VEnableFusedOps_Serial(s->y, SUNTRUE);
    if (s->yo) N_VEnableFusedOps_Serial(s->yo, SUNTRUE);
    /* and the kernel's optimised operations in place of the packaged library's (nvec_fast.c) */
    sbi_nvec_fast_ops(s->y);
    sbi_nvec_fast_ops(s->yo);
    sbi_nvec_fast_ops(s->atol);
    s->NLS = SUNNonlinSol_FixedPoint(s->y, 0, sctx);
    /* a dense linear solver is attached although the fixed-point iteration never calls it:
     * with it CVODE's iteration takes fewer corrections (measured on the conventional petal,
     * mode cg: 372 RHS evaluations with it, 553 without, the same metrics within 1e-4) */
    s->A = SUNDenseMatrix(NEQ, NEQ, sctx);
    s->LS = SUNLinSol_Dense(s->y, s->A, sctx);
    s->cv = CVodeCreate(CV_ADAMS, sctx);
    if (s->cv) CVodeSetErrHandlerFn(s->cv, cv_errh, s->msg);
    if (!s->y || !s->atol || !s->yo || !s->NLS || !s->A || !s->LS || !s->cv)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "cannot allocate the CVODE solver");
    return SB_OK;
}

static void cvode_free(cvode_solver *s)
{
    if (s->cv) CVodeFree(&s->cv);
    if (s->NLS) SUNNonlinSolFree(s->NLS);
    if (s->LS) SUNLinSolFree(s->LS);
    if (s->A) SUNMatDestroy(s->A);
    if (s->y) N_VDestroy(s->y);
    if (s->atol) N_VDestroy(s->atol);
    if (s->yo) N_VDestroy(s->yo);
    SUNContext_Free(&s->sctx);
}

/* The largest step: MAX_STEP_OUTPUTS output intervals dt_out, MAX_STEP_CONTACT_OUTPUTS while a
 * penalty contact force is on (set at each re-initialisation, which every change of it makes). */
static double max_step(const run_ctx *r, double dt_out)
{
    int on = r->contact_on[SB_POINT_HEEL] || r->contact_on[SB_POINT_FRONT];
    return (on ? MAX_STEP_CONTACT_OUTPUTS : MAX_STEP_OUTPUTS) * dt_out;
}

/* The start of a run: the tolerances, the first sample, the seated start (sbi_events_start, which
 * advances y0) and CVODE's configuration from the state it reached at *t0. */
/* A setup call refused: its own message, captured by cv_errh. */
static int setup_failed(const cvode_solver *s, char *err, size_t errlen)
{
    return sb_fail(err, errlen, SB_ERR_SOLVER, "CVODE setup failed: %s",
                   s->msg[0] ? s->msg : "no message");
}

static int cvode_start(run_ctx *r, cvode_solver *s, double *y0, sb_result *res, tracker *tk,
                       double *t0, char *err, size_t errlen)
{
    const sb_design *d = r->d;
    void *cv = s->cv;
    memcpy(N_VGetArrayPointer(s->y), y0, NEQ * sizeof(double));
    double Lp = r->petal.xi_heel, V = r->aero.V;
    double al = d->run.atol_length;
    double *at = N_VGetArrayPointer(s->atol);
    at[0] = at[1] = al * V / Lp;
    at[2] = al / Lp * V / Lp;
    at[3] = at[4] = al;
    at[5] = al / Lp;
    double t_end = d->run.until_downrange / V;
    double dt_out = d->run.output_interval / V;
    sb_sample smp;
    sbi_metrics_make_sample(r, 0.0, y0, &smp, NULL);
    sbi_metrics_track_sample(r, res, &smp);
    if (sbi_metrics_push_sample(res, &smp) != 0)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    {
        double g[NEV];
        *t0 = sbi_events_start(r, y0, tk, res, g);
    }
    memcpy(N_VGetArrayPointer(s->y), y0, NEQ * sizeof(double));
    if (CVodeInit(cv, cv_rhs, *t0, s->y) != 0 || CVodeSVtolerances(cv, d->run.rtol, s->atol) != 0 ||
        CVodeSetUserData(cv, r) != 0 || CVodeSetLinearSolver(cv, s->LS, s->A) != 0 ||
        CVodeSetNonlinearSolver(cv, s->NLS) != 0 || CVodeRootInit(cv, NEV, cv_root) != 0 ||
        CVodeSetStopTime(cv, t_end) != 0 || CVodeSetMaxNumSteps(cv, d->run.max_steps) != 0 ||
        CVodeSetMaxStep(cv, max_step(r, dt_out)) != 0)
        return setup_failed(s, err, errlen);
    {
        /* the pivot releases as its reaction falls through 0; a local minimum of the lowest
         * point's clearance is its rate rising through 0; every other event both ways */
        int dirs[NEV] = {0};
        dirs[EV_PIVOT] = -1;
        dirs[EV_LOWRATE] = 1;
        if (CVodeSetRootDirection(cv, dirs) != 0) return setup_failed(s, err, errlen);
    }
    CVodeSetNoInactiveRootWarn(cv);
    {
        /* the vectors live as long as CVODE's memory (CVodeReInit keeps them) */
        double tc, gam, rl1;
        N_Vector yn, fn;
        void *ud;
        if (CVodeGetNonlinearSystemData(cv, &tc, &s->zn0, &yn, &fn, &gam, &rl1, &s->zn1, &ud) != 0)
            return setup_failed(s, err, errlen);
    }
    return SB_OK;
}

/* The message of a run stopped by run.max_steps at time t. */
static int step_limit(const sb_design *d, double t, char *err, size_t errlen)
{
    return sb_fail(err, errlen, SB_ERR_SOLVER,
                   "step limit (run.max_steps = %ld) reached at t = %.6g s", d->run.max_steps, t);
}

/* The message of a CVODE failure (flag < 0) at time t. */
static int cvode_failure(const run_ctx *r, int flag, double t, char *err, size_t errlen)
{
    char *fname = CVodeGetReturnFlagName(flag);
    int rc = sb_fail(err, errlen, SB_ERR_SOLVER, "CVODE failed at t = %.6g s: %s%s", t,
                     fname ? fname : "?", r->failed ? " (non-finite load)" : "");
    free(fname);
    return rc;
}

/* The cubic Hermite interpolant of the last step [ta, tb] from the states and derivatives at
 * its two ends (CVODE's Nordsieck z0 and z1 / h at each step's end): the output samples inside
 * the step at a few multiplications each instead of a CVodeGetDky. valid is 0 in the first
 * step of a solver life, whose start has no such end (CVodeGetDky is used there). */
typedef struct step_interp {
    int valid, has_end;
    long nst; /* CVODE's step count at tb */
    double ta, tb;
    double ya[NEQ], da[NEQ], yb[NEQ], db[NEQ];
} step_interp;

/* Where the integration stands: the time reached, the next output time, the contact impulse
 * and the time up to which it is integrated (impulse_to), the steps of the solver's earlier
 * lives and the interpolant of the last step. */
typedef struct loop_state {
    double t, tout, t_end, dt_out;
    double impulse, t_imp;
    double work, work_abs; /* the loads' work and the integral of |power| (r->track_work) */
    double peak;           /* the largest contact force at the quadrature's points */
    unsigned act_imp; /* which points push at t_imp (act_known: computed with the flags there) */
    int act_known;
    long nsteps_total;
    step_interp ip;
} loop_state;

/* After a return of CVode: a new step's end becomes the interpolant's, the last one its start
 * (a return at a root and the next, at the step's end, share one step). */
static void interp_update(cvode_solver *s, step_interp *ip)
{
    long ns = 0;
    CVodeGetNumSteps(s->cv, &ns);
    if (ip->has_end && ns == ip->nst) return;
    double hu = 0.0, tn = 0.0;
    CVodeGetLastStep(s->cv, &hu);
    CVodeGetCurrentTime(s->cv, &tn);
    ip->valid = ip->has_end && ns == ip->nst + 1 && hu > 0.0;
    ip->ta = ip->tb;
    memcpy(ip->ya, ip->yb, sizeof ip->ya);
    memcpy(ip->da, ip->db, sizeof ip->da);
    const double *z0 = N_VGetArrayPointer(s->zn0), *z1 = N_VGetArrayPointer(s->zn1);
    ip->tb = tn;
    for (int i = 0; i < NEQ; i++) {
        ip->yb[i] = z0[i];
        ip->db[i] = hu > 0.0 ? z1[i] / hu : 0.0;
    }
    ip->nst = ns;
    ip->has_end = ns > 0;
}

/* The state at time t of the last step: the Hermite interpolant, or CVODE's own in the first
 * step of a life. */
static void interp_state(cvode_solver *s, const step_interp *ip, double t, double *y)
{
    if (!ip->valid) {
        CVodeGetDky(s->cv, t, 0, s->yo);
        memcpy(y, N_VGetArrayPointer(s->yo), NEQ * sizeof(double));
        return;
    }
    double h = ip->tb - ip->ta, u = (t - ip->ta) / h, u2 = u * u, u3 = u2 * u;
    double ha = 2 * u3 - 3 * u2 + 1, hb = 1.0 - ha, ga = (u3 - 2 * u2 + u) * h, gb = (u3 - u2) * h;
    for (int i = 0; i < NEQ; i++)
        y[i] = ha * ip->ya[i] + hb * ip->yb[i] + ga * ip->da[i] + gb * ip->db[i];
}

/* The sample of state y at time t: made and added to the running maxima. */
static void take_sample(run_ctx *r, double t, const double *y, sb_sample *smp, kin *k,
                        sb_result *res)
{
    sbi_metrics_make_sample(r, t, y, smp, k);
    sbi_metrics_track_sample(r, res, smp);
}

/* ---- the contact impulse: a quadrature of the contact force over the steps ---- */

/* Bisections that locate a point's start or end of pushing within an interval (to 2^-16 of
 * it), and how many such changes one interval may hold. */
#define IMPULSE_BISECTIONS 16
#define IMPULSE_MAX_CHANGES 4

/* The total contact force at time t of the last step, and which points push there. */
static double force_at(run_ctx *r, cvode_solver *s, const step_interp *ip, double t,
                       unsigned *active)
{
    double y[NEQ];
    interp_state(s, ip, t, y);
    return sbi_dyn_contact_total(r, y, active);
}

/* int_a^b of the contact force on the step's interpolant, where the same points push at both
 * ends (act_a, act_b) and so it is smooth: two-point Gauss-Legendre (fourth order; within 4e-7
 * of a trapezoidal rule on 1 ns samples, tests/test_contact_measures.c). Where the ends differ (the
 * damping term lets a point's force fall to 0 while it is still below the surface: a kink, with no
 * event), the change is located by bisection and each side integrated on its own. */
static double impulse_piece(run_ctx *r, cvode_solver *s, const step_interp *ip, double a, double b,
                            unsigned act_a, unsigned act_b, int changes, double *peak)
{
    if (act_a != act_b && changes > 0) {
        double lo = a, hi = b;
        unsigned act_hi = act_b;
        for (int i = 0; i < IMPULSE_BISECTIONS; i++) {
            double m = 0.5 * (lo + hi);
            unsigned am;
            (void)force_at(r, s, ip, m, &am);
            if (am == act_a) {
                lo = m;
            } else {
                hi = m;
                act_hi = am;
            }
        }
        return impulse_piece(r, s, ip, a, lo, act_a, act_a, 0, peak) +
               impulse_piece(r, s, ip, hi, b, act_hi, act_b, changes - 1, peak);
    }
    double mid = 0.5 * (a + b), half = 0.5 * (b - a), off = half / sqrt(3.0);
    unsigned dummy;
    double f1 = force_at(r, s, ip, mid - off, &dummy), f2 = force_at(r, s, ip, mid + off, &dummy);
    *peak = fmax(*peak, fmax(f1, f2));
    return half * (f1 + f2);
}

/* The power of the loads at time t of the last step (and its magnitude in *absp). */
static double power_at(run_ctx *r, cvode_solver *s, const step_interp *ip, double t, double *absp)
{
    double y[NEQ], dy[NEQ];
    eval_out eo;
    interp_state(s, ip, t, y);
    long saved = r->rhs_evals; /* not solver work */
    int rc = sbi_dyn_eval_rhs(r, y, dy, &eo);
    r->rhs_evals = saved;
    double p = rc == 0 ? eo.power : NAN;
    *absp = fabs(p);
    return p;
}

/* The work of the loads from a to b on the step's interpolant (where the loads are smooth: a
 * step never straddles a change of regime or of the contact flags, which re-initialise CVODE):
 * three-point Gauss-Legendre (sixth order). */
static void work_piece(run_ctx *r, cvode_solver *s, loop_state *ls, double a, double b)
{
    static const double node = 0.77459666924148337704, w0 = 8.0 / 9.0, w1 = 5.0 / 9.0;
    double mid = 0.5 * (a + b), half = 0.5 * (b - a), q0, q1, q2;
    double p0 = power_at(r, s, &ls->ip, mid, &q0);
    double p1 = power_at(r, s, &ls->ip, mid - node * half, &q1);
    double p2 = power_at(r, s, &ls->ip, mid + node * half, &q2);
    ls->work += half * (w0 * p0 + w1 * (p1 + p2));
    ls->work_abs += half * (w0 * q0 + w1 * (q1 + q2));
}

/* The impulse from ls->t_imp to t (within the last step, before any re-initialisation there):
 * nothing to do while no penalty contact is on and no pin holds. The pushing points at t are
 * kept for the next interval, which starts there (until the flags change: ls->act_known = 0).
 * The work of the loads (r->track_work) over the same interval. */
static void impulse_to(run_ctx *r, cvode_solver *s, loop_state *ls, double t)
{
    double a = ls->t_imp;
    ls->t_imp = t;
    if (r->track_work && t > a) work_piece(r, s, ls, a, t);
    if (!(t > a) || !(r->contact_on[SB_POINT_HEEL] || r->contact_on[SB_POINT_FRONT] || r->pinned)) {
        ls->act_known = 0;
        return;
    }
    unsigned act_a = ls->act_imp, act_b;
    if (!ls->act_known) ls->peak = fmax(ls->peak, force_at(r, s, &ls->ip, a, &act_a));
    ls->peak = fmax(ls->peak, force_at(r, s, &ls->ip, t, &act_b));
    ls->impulse += impulse_piece(r, s, &ls->ip, a, t, act_a, act_b, IMPULSE_MAX_CHANGES, &ls->peak);
    ls->act_imp = act_b;
    ls->act_known = 1;
}

/* Re-initialises CVODE at (t, y): no step straddles a discontinuity of the loads; the steps of
 * the life that ends are counted. */
static void restart(run_ctx *r, cvode_solver *s, loop_state *ls, double t, const double *y)
{
    long ns = 0;
    CVodeGetNumSteps(s->cv, &ns);
    ls->nsteps_total += ns;
    double *ys = N_VGetArrayPointer(s->y);
    if (ys != y) memcpy(ys, y, NEQ * sizeof(double));
    CVodeReInit(s->cv, t, s->y);
    CVodeSetMaxStep(s->cv, max_step(r, ls->dt_out));
    ls->t = t;
    ls->act_known = 0;
    ls->ip.valid = ls->ip.has_end = 0;
}

/* The output times the last step passed (up to t_reach), each interpolated within the step
 * (interp_state), sampled, stored and resynced. A resync that changes something re-initialises
 * CVODE at that output time, and the rest of the step is dropped: returns 1. -1 when out of
 * memory. */
static int outputs_in_step(run_ctx *r, cvode_solver *s, loop_state *ls, double t_reach, tracker *tk,
                           sb_result *res)
{
    double yo[NEQ];
    int rc = 0;
    while (rc == 0 && ls->tout <= t_reach) {
        double to = ls->tout;
        interp_state(s, &ls->ip, to, yo);
        sb_sample smp;
        take_sample(r, to, yo, &smp, NULL, res);
        if (sbi_metrics_push_sample(res, &smp) != 0) {
            rc = -1;
            break;
        }
        /* the next output time, the end at the latest; none after the end */
        ls->tout = to >= ls->t_end * (1.0 - TIME_SLACK) ? INFINITY
                                                        : fmin(ls->tout + ls->dt_out, ls->t_end);
        int on[SB_NPOINTS];
        memcpy(on, r->contact_on, sizeof on);
        int rs = sbi_events_resync(r, to, &smp, tk, res);
        if (rs & RESYNC_RHS) {
            /* the impulse up to here, with the flags before the resync changed them */
            int now[SB_NPOINTS];
            memcpy(now, r->contact_on, sizeof now);
            memcpy(r->contact_on, on, sizeof on);
            impulse_to(r, s, ls, to);
            memcpy(r->contact_on, now, sizeof now);
            if (rs & RESYNC_RELEASE) sbi_events_release(r, yo, to, tk, res);
            restart(r, s, ls, to, yo);
            rc = 1;
        }
    }
    return rc;
}

/* The integration from t0 to the end, one CVODE step at a time (CV_ONE_STEP): the output times
 * within each step are interpolated; at a root the events are handled and CVODE re-initialised;
 * at an output time the resync. A failure stops the loop, and the metrics are then those of the
 * time reached. */
static int cvode_loop(run_ctx *r, cvode_solver *s, tracker *tk, double t0, sb_result *res,
                      char *err, size_t errlen)
{
    const sb_design *d = r->d;
    double V = r->aero.V;
    loop_state ls;
    memset(&ls, 0, sizeof ls);
    ls.t = t0;
    ls.t_end = d->run.until_downrange / V;
    ls.dt_out = d->run.output_interval / V;
    ls.nsteps_total = 1; /* the seated step */
    ls.t_imp = t0;
    ls.tout = fmin(ls.dt_out, ls.t_end);
    int status = SB_OK;
    int rootsfound[NEV];
    int went_on = 0;    /* the last root was passed without a re-initialisation */
    double y_root[NEQ]; /* the state there */
    while (ls.t < ls.t_end * (1.0 - TIME_SLACK)) {
        /* in one-step mode tout only sets the first step after an (re)initialisation: the next
         * output time, as in normal mode */
        double t_reach;
        int flag = CVode(s->cv, fmin(ls.tout, ls.t_end), s->y, &t_reach, CV_ONE_STEP);
        if (flag == CV_ILL_INPUT && went_on) {
            /* CVODE will not go on from a root where an event function stays zero beside it
             * ("root found at and very near t"): re-initialised there after all */
            went_on = 0;
            restart(r, s, &ls, ls.t, y_root);
            continue;
        }
        went_on = 0;
        if (flag < 0) {
            status = r->stopped ? sbi_run_stop_status(r, t_reach, err, errlen)
                                : cvode_failure(r, flag, t_reach, err, errlen);
            break;
        }
        interp_update(s, &ls.ip);
        int out = outputs_in_step(r, s, &ls, t_reach, tk, res);
        if (out < 0) {
            status = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
            break;
        }
        long ns = 0;
        CVodeGetNumSteps(s->cv, &ns);
        if (ls.nsteps_total + ns > d->run.max_steps) {
            status = step_limit(d, out ? ls.t : t_reach, err, errlen);
            break;
        }
        if (out) continue; /* re-initialised at an output time before t_reach */
        impulse_to(r, s, &ls, t_reach);
        ls.t = t_reach;
        if (flag != CV_ROOT_RETURN) continue;
        double *yy = N_VGetArrayPointer(s->y);
        sb_sample smp;
        take_sample(r, ls.t, yy, &smp, NULL, res);
        CVodeGetRootInfo(s->cv, rootsfound);
        int rhs_changed = sbi_events_handle(r, rootsfound, ls.t, tk, res);
        if (rootsfound[EV_LOWRATE] > 0) sbi_events_reapproach(tk, ls.t, smp.min_clearance);
        if (rootsfound[EV_PIVOT] < 0 && r->pinned) {
            sbi_events_release(r, yy, ls.t, tk, res);
            rhs_changed = 1;
        }
        if (res->events > MAX_EVENTS) {
            status =
                sb_fail(err, errlen, SB_ERR_SOLVER,
                        "event limit (%d) reached at t = %.6g s (chattering)", MAX_EVENTS, ls.t);
            break;
        }
        /* a re-initialisation only where the loads or the contact forces change: at an event of
         * the metrics alone CVODE goes on from the root with its history (the rest of the step,
         * beyond the root, comes with the next call) */
        if (!rhs_changed) {
            went_on = 1;
            memcpy(y_root, yy, sizeof y_root);
            continue;
        }
        restart(r, s, &ls, ls.t, yy);
    }
    long ns = 0;
    CVodeGetNumSteps(s->cv, &ns);
    res->steps = ls.nsteps_total + ns;
    res->contact_impulse = ls.impulse;
    res->peak_contact_force = fmax(res->peak_contact_force, ls.peak);
    res->work = r->track_work ? ls.work : NAN;
    res->work_abs = r->track_work ? ls.work_abs : NAN;
    sbi_metrics_finish(r, ls.t, N_VGetArrayPointer(s->y), tk, res);
    return status;
}

static int run_cvode(run_ctx *r, double *y0, sb_result *res, char *err, size_t errlen)
{
    cvode_solver s = {0};
    if (SUNContext_Create(NULL, &s.sctx) != 0)
        return sb_fail(err, errlen, SB_ERR_SOLVER, "cannot create SUNDIALS context");
    tracker tk;
    double t0 = 0.0;
    int status = cvode_create(&s, err, errlen);
    if (status == SB_OK) status = cvode_start(r, &s, y0, res, &tk, &t0, err, errlen);
    if (status == SB_OK) status = cvode_loop(r, &s, &tk, t0, res, err, errlen);
    cvode_free(&s);
    return status;
}

static int run_with(const sb_design *d, int sample_loads, const sb_run_opts *o, sb_result *res,
                    char *err, size_t errlen)
{
    double t0 = sb_clock_now();
    memset(res, 0, sizeof *res);
    /* the one check of the design (its key table and margins), unless the caller made it */
    if (!(o && o->validated)) {
        int rc = sb_design_validate(d, err, errlen);
        if (rc != SB_OK) return rc;
    }
    run_ctx *r = malloc(sizeof *r);
    if (!r) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    double y[NEQ];
    int rc = sbi_run_setup(r, d, o ? o->train_table : NULL, y, res, err, errlen);
    r->sample_loads = sample_loads;
    r->track_work = o ? o->work : 0;
    r->stop = o ? o->stop : NULL;
    r->deadline = t0 + d->run.max_wall;
    if (rc == SB_OK) rc = sbi_metrics_launch(d, &r->petal, res, err, errlen);
    if (rc == SB_OK) {
        if (d->run.integrator == SB_INTEGRATOR_RK4)
            rc = sbi_rk4_run(r, y, res, err, errlen);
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
    return run_with(d, 1, NULL, res, err, errlen);
}

int sb_run_metrics(const sb_design *d, sb_result *res, char *err, size_t errlen)
{
    return run_with(d, 0, NULL, res, err, errlen);
}

int sb_run_with(const sb_design *d, const sb_run_opts *o, sb_result *res, char *err, size_t errlen)
{
    return run_with(d, !(o && o->metrics_only), o, res, err, errlen);
}
