/* discard_run.c: one discard (robust.h sb_discard_run): every petal's trajectory, then the
 * radial force each petal puts on the dart at its samples and their vector sum on the common
 * time grid, the dart's lateral impulse, its peak force and the dispersion proxy.
 *
 * The radial force between petal i and the dart (docs/robust.md), positive when it pushes the
 * petal away from the dart, is R_i = N_i + f_i F_w,i cos(theta_i): N_i the contact force (mode
 * contact), F_w,i the gap pressure's radial load on the inner face (sb_loads.F_windward, body
 * z, evaluated again at the sample's pose with the mode flags classified along the samples),
 * projected on the dart's radial direction, f_i the part of the dart under the face that the
 * face's front end reaches behind its Mach line (sb_gap_reaction). The dart receives
 * -R_i e(phi_i).
 * Depends on robust.h, kernel.h, aero.h, geometry.h, units.h. */
#include "sabot/robust.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/aero.h"
#include "sabot/geometry.h"
#include "sabot/units.h"

/* Relative tolerance within which two petals' sample times are the same grid point. */
#define GRID_TOL 1e-12

/* The fraction of the gap's load the dart receives (robust.h sb_gap_reaction). */
static double gap_fraction(sb_gap_reaction rule, const sb_petal *p, const sb_loads *L)
{
    if (rule == SB_GAP_REACTION_NONE) return 0.0;
    if (rule == SB_GAP_REACTION_FULL || L->h_in <= 0.0) return 1.0;
    if (!(L->M_rel > 1.0)) return 0.0; /* no Mach line: never reached in practice */
    double Lw = p->xi_heel - p->xi_w0;
    double tan_mu = 1.0 / sqrt(L->M_rel * L->M_rel - 1.0);
    return fmax(0.0, 1.0 - L->h_in / (Lw * tan_mu));
}

/* The gap-pressure reaction of one petal at its samples, and its time integral. */
typedef struct petal_gap {
    double *Rgap;   /* N at each sample */
    double impulse; /* N s */
} petal_gap;

/* The integral of the gap reaction over the samples of a run, by the trapezoidal rule: the gap's
 * pressure fades in and out continuously with the viscous weight (docs/model.md s6), so the
 * reaction has no step. */
static double gap_integral(const sb_result *r, const double *Rg)
{
    double J = 0.0;
    for (size_t k = 1; k < r->nsamples; k++)
        J += 0.5 * (Rg[k - 1] + Rg[k]) * (r->samples[k].t - r->samples[k - 1].t);
    return J;
}

/* The gap reaction at every sample of one run and its integral. */
static int petal_gap_reaction(const sb_design *d, sb_gap_reaction rule, const sb_result *r,
                              petal_gap *out, char *err, size_t errlen)
{
    sb_petal p;
    sb_aero_ctx ctx;
    int rc = sb_petal_build(d, &p, err, errlen);
    if (rc == SB_OK) rc = sb_aero_ctx_init(&ctx, d, &p, err, errlen);
    if (rc != SB_OK) return rc;
    size_t n = r->nsamples;
    out->Rgap = calloc(n, sizeof *out->Rgap);
    if (!out->Rgap) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_aero_mode prev = {0}, cur;
    for (size_t k = 0; k < n; k++) {
        const sb_sample *s = &r->samples[k];
        double ct = cos(s->theta), st = sin(s->theta);
        sb_pose pose = {s->x, s->z, s->theta, s->vx, s->u * st + s->w * ct, s->q};
        sb_aero_classify(&ctx, &pose, k ? &prev : NULL, &cur);
        sb_loads L;
        if (sb_aero_loads(&ctx, &pose, &cur, &L) != SB_OK)
            return sb_fail(err, errlen, SB_ERR_SOLVER, "non-finite load at t = %.6g s", s->t);
        prev = cur;
        out->Rgap[k] = gap_fraction(rule, &p, &L) * L.F_windward * ct;
    }
    out->impulse = gap_integral(r, out->Rgap);
    return SB_OK;
}

/* Value of column y (on the times of run r) at time t, by linear interpolation; the index
 * hint *j advances monotonically. Returns 0 when t lies outside the run. */
static int interp(const sb_result *r, const double *y, double t, size_t *j, double *out)
{
    size_t n = r->nsamples;
    double t_end = r->samples[n - 1].t;
    if (t < r->samples[0].t - GRID_TOL * t_end || t > t_end * (1.0 + GRID_TOL)) return 0;
    while (*j + 1 < n && r->samples[*j + 1].t <= t)
        (*j)++;
    if (*j + 1 >= n || fabs(r->samples[*j].t - t) <= GRID_TOL * t_end) {
        *out = y[*j];
        return 1;
    }
    double t0 = r->samples[*j].t, t1 = r->samples[*j + 1].t;
    *out = y[*j] + (y[*j + 1] - y[*j]) * (t - t0) / (t1 - t0);
    return 1;
}

static int alloc_grid(sb_discard_result *res, size_t n, int np)
{
    res->n = n;
    res->t = malloc(n * sizeof *res->t);
    res->radial = calloc(n * (size_t)np, sizeof *res->radial);
    res->radial_gap = calloc(n * (size_t)np, sizeof *res->radial_gap);
    res->F_az0 = calloc(n, sizeof *res->F_az0);
    res->F_az90 = calloc(n, sizeof *res->F_az90);
    return res->t && res->radial && res->radial_gap && res->F_az0 && res->F_az90 ? SB_OK
                                                                                 : SB_ERR_NOMEM;
}

/* Petal i's gap reaction (computed on its samples) and contact force on the grid. */
static int petal_on_grid(sb_discard_result *res, int i, const petal_gap *g, char *err,
                         size_t errlen)
{
    int np = res->npetals;
    const sb_result *ri = &res->petal[i];
    size_t m = ri->nsamples, j = 0, jg = 0;
    double *Fc = calloc(m ? m : 1, sizeof *Fc);
    if (!Fc) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < m; k++)
        Fc[k] = ri->samples[k].contact_force;
    int rc = SB_OK;
    for (size_t k = 0; k < res->n; k++) {
        double fc, fg;
        if (!interp(ri, Fc, res->t[k], &j, &fc) || !interp(ri, g->Rgap, res->t[k], &jg, &fg)) {
            rc = sb_fail(err, errlen, SB_ERR_SOLVER,
                         "petal %d: its run ends at t = %.6g s, before petal 1's (%.6g s)", i + 1,
                         ri->samples[m - 1].t, res->t[res->n - 1]);
            break;
        }
        res->radial[k * (size_t)np + (size_t)i] = fc + fg;
        res->radial_gap[k * (size_t)np + (size_t)i] = fg;
    }
    free(Fc);
    return rc;
}

/* The lateral force on the dart at each grid time and its peak. */
static void lateral_force(const sb_discard *c, sb_discard_result *res)
{
    int np = c->npetals;
    res->F_peak = 0.0;
    res->t_peak = 0.0;
    for (size_t k = 0; k < res->n; k++) {
        double f0 = 0.0, f90 = 0.0;
        for (int i = 0; i < np; i++) {
            double R = res->radial[k * (size_t)np + (size_t)i];
            f0 -= R * cos(c->azimuth[i]);
            f90 -= R * sin(c->azimuth[i]);
        }
        res->F_az0[k] = f0;
        res->F_az90[k] = f90;
        double F = hypot(f0, f90);
        if (F > res->F_peak) {
            res->F_peak = F;
            res->t_peak = res->t[k];
        }
    }
}

/* The integral of a petal's contact force over its samples. The force jumps when a contact
 * starts (to the damping force c |d clr/dt| of the penalty contact, docs/model.md section 2),
 * from the seated start on too, where the seated sample carries no force: in an interval
 * where the force goes from 0 to positive, the onset t* is placed where the lower of the two
 * contact points' clearances crosses 0 (linear interpolation; t* = 0 for a contact from the
 * seated start), the force at t* is extrapolated from the two samples after it, and only
 * [t*, t_k] is integrated (trapezoid). Elsewhere the trapezoidal rule: the force falls to 0
 * continuously when a contact ends. Second order in the sample interval. */
static double contact_integral(const sb_result *r)
{
    double J = 0.0;
    size_t n = r->nsamples;
    for (size_t k = 1; k < n; k++) {
        const sb_sample *a = &r->samples[k - 1], *b = &r->samples[k];
        double h = b->t - a->t;
        if (!(a->contact_force == 0.0 && b->contact_force > 0.0)) {
            J += 0.5 * (a->contact_force + b->contact_force) * h;
            continue;
        }
        double ca = fmin(a->heel_clearance, a->front_clearance);
        double cb = fmin(b->heel_clearance, b->front_clearance);
        double ts = a->t;
        if (ca > 0.0 && cb < 0.0) ts = a->t + h * ca / (ca - cb);
        double Ns = b->contact_force;
        if (k + 1 < n && r->samples[k + 1].contact_force > 0.0) {
            const sb_sample *c = &r->samples[k + 1];
            Ns += (b->contact_force - c->contact_force) * (b->t - ts) / (c->t - b->t);
            Ns = fmax(0.0, Ns);
        }
        J += 0.5 * (Ns + b->contact_force) * (b->t - ts);
    }
    return J;
}

/* The impulse: each petal's radial contact and gap impulses, summed as vectors. */
static void impulse(const sb_discard *c, const double *Jgap, sb_discard_result *res)
{
    double Jc0 = 0, Jc90 = 0, Jg0 = 0, Jg90 = 0, Jabs = 0;
    for (int i = 0; i < c->npetals; i++) {
        double e0 = cos(c->azimuth[i]), e90 = sin(c->azimuth[i]);
        double Jc = contact_integral(&res->petal[i]);
        Jc0 -= Jc * e0;
        Jc90 -= Jc * e90;
        Jg0 -= Jgap[i] * e0;
        Jg90 -= Jgap[i] * e90;
        Jabs += fabs(Jc + Jgap[i]);
    }
    res->J_az0 = Jc0 + Jg0;
    res->J_az90 = Jc90 + Jg90;
    res->J = hypot(res->J_az0, res->J_az90);
    double az = atan2(res->J_az90, res->J_az0);
    if (az < 0.0) az += 2.0 * SB_PI;
    res->J_azimuth = az >= 2.0 * SB_PI ? 0.0 : az;
    res->J_contact = hypot(Jc0, Jc90);
    res->J_gap = hypot(Jg0, Jg90);
    res->J_radial_sum = Jabs;
    res->kick = res->J / res->dart.mass;
    res->kick_angle = atan2(res->kick, res->velocity);
}

/* The forces of every petal on the grid of petal 1, and the impulse. */
static int dart_loads(const sb_discard *c, sb_discard_result *res, char *err, size_t errlen)
{
    int np = c->npetals;
    const sb_result *r0 = &res->petal[0];
    if (alloc_grid(res, r0->nsamples, np) != SB_OK)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < res->n; k++)
        res->t[k] = r0->samples[k].t;
    double Jgap[SB_DISCARD_MAX_PETALS] = {0};
    int rc = SB_OK;
    for (int i = 0; i < np && rc == SB_OK; i++) {
        petal_gap g = {NULL, 0.0};
        char e[768] = "";
        rc = petal_gap_reaction(&c->petal[i], c->gap_reaction, &res->petal[i], &g, e, sizeof e);
        if (rc == SB_OK) rc = petal_on_grid(res, i, &g, e, sizeof e);
        if (rc != SB_OK && !strncmp(e, "petal ", 6))
            sb_fail(err, errlen, rc, "%s", e);
        else if (rc != SB_OK)
            sb_fail(err, errlen, rc, "petal %d: %s", i + 1, e);
        Jgap[i] = g.impulse;
        free(g.Rgap);
    }
    if (rc != SB_OK) return rc;
    lateral_force(c, res);
    impulse(c, Jgap, res);
    return SB_OK;
}

static int same_flight(const sb_flight *a, const sb_flight *b)
{
    return a->mach == b->mach && a->p_inf == b->p_inf && a->T_inf == b->T_inf &&
           a->gamma == b->gamma && a->R_gas == b->R_gas;
}

static int same_run(const sb_runcfg *a, const sb_runcfg *b)
{
    return a->mode == b->mode && a->integrator == b->integrator &&
           a->until_downrange == b->until_downrange &&
           a->separation_clearance == b->separation_clearance && a->rtol == b->rtol &&
           a->atol_length == b->atol_length && a->rk4_step == b->rk4_step &&
           a->output_interval == b->output_interval && a->max_steps == b->max_steps;
}

/* The petals fly in one air with one dart and one output grid. */
static int check_shared(const sb_discard *c, char *err, size_t errlen)
{
    const sb_design *d0 = &c->petal[0];
    for (int i = 1; i < c->npetals; i++) {
        const sb_design *d = &c->petal[i];
        if (!same_flight(&d->flight, &d0->flight) || d->geom.r_p != d0->geom.r_p ||
            !same_run(&d->run, &d0->run))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "petal %d: its flight, projectile radius or run settings differ from "
                           "petal 1's (they are shared by every petal)",
                           i + 1);
    }
    return SB_OK;
}

int sb_discard_run(const sb_discard *c, int full, sb_discard_result *res, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    int np = c->npetals;
    if (np < 2 || np > SB_DISCARD_MAX_PETALS)
        return sb_fail(err, errlen, SB_ERR_INPUT, "petals: %d (allowed: 2 to %d)", np,
                       SB_DISCARD_MAX_PETALS);
    int rc = check_shared(c, err, errlen);
    if (rc != SB_OK) return rc;
    res->npetals = np;
    memcpy(res->azimuth, c->azimuth, sizeof res->azimuth);
    sb_dart_resolve(&c->dart, &c->petal[0], &res->dart);
    for (int i = 0; i < np && rc == SB_OK; i++) {
        char e[768] = "";
        const sb_run_opts ro = {.stop = c->stop, .metrics_only = !full};
        /* the launch package is this discard's: its dart and its petals load each petal */
        sb_design pd = c->petal[i];
        if (pd.launch.has_launch) {
            pd.launch.m_d = res->dart.mass;
            pd.launch.n = np;
        }
        rc = sb_run_with(&pd, &ro, &res->petal[i], e, sizeof e);
        if (rc != SB_OK)
            sb_fail(err, errlen, rc, "petal %d: %s", i + 1, e);
        else if (res->petal[i].nsamples < 2)
            rc = sb_fail(err, errlen, SB_ERR_SOLVER, "petal %d: fewer than two samples", i + 1);
    }
    if (rc != SB_OK) return rc;
    res->velocity = res->petal[0].velocity;
    return dart_loads(c, res, err, errlen);
}

void sb_discard_result_free(sb_discard_result *res)
{
    for (int i = 0; i < res->npetals && i < SB_DISCARD_MAX_PETALS; i++)
        sb_result_free(&res->petal[i]);
    free(res->t);
    free(res->radial);
    free(res->radial_gap);
    free(res->F_az0);
    free(res->F_az90);
    memset(res, 0, sizeof *res);
}
