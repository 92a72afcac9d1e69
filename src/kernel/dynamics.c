/* dynamics.c: the equations of motion of the petal (docs/model.md section 1) in the three
 * rotation modes of section 5: the pose and CG velocity from the state vector, the penalty
 * contact forces of mode contact and the right-hand side dy/dt = f(y) with the aerodynamic loads.
 * Depends on run_impl.h (run_ctx), aero.h (sb_aero_loads, sb_point_clearance), geometry.h. */
#include "kernel/run_impl.h"

#include <math.h>

/* Pose and CG velocity from the state vector of the mode. cg/contact: y = (u, w, q, x, z,
 * theta) as in docs/model.md; heel: y = (vHx, vHz, q, Hx, Hz, theta), the heel's velocity and
 * position in F. */
void dyn_kin_of(const run_ctx *r, const double *y, kin *k)
{
    double th = y[5], ct = cos(th), st = sin(th);
    sb_pose *s = &k->s;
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
    s->q = y[2];
    k->st = st;
    k->ct = ct;
    k->u = s->vx * ct + s->vz * st;
    k->w = -s->vx * st + s->vz * ct;
}

void dyn_pose_of(const run_ctx *r, const double *y, sb_pose *s, double *u, double *w)
{
    kin k;
    dyn_kin_of(r, y, &k);
    *s = k.s;
    if (u) *u = k.u;
    if (w) *w = k.w;
}

/* Radial velocity of a section point. */
static double point_zdot(const run_ctx *r, const kin *k, double q, double xi, double rr)
{
    double xb = r->petal.mp.xi_cg - xi, zb = rr - r->petal.mp.r_cg;
    return k->s.vz + q * (xb * k->ct - zb * k->st);
}

/* The penalty contact forces (mode contact, points whose contact is on): Fc[i] per point, added
 * to the radial force *Fz and the moment about the CG *My. Frictionless: a radial force N at the
 * point, only while the point is below the surface and pushes. */
void dyn_contact_forces(const run_ctx *r, const kin *k, double q, double *Fc, double *Fz,
                        double *My)
{
    const sb_petal *p = &r->petal;
    int any = 0;
    for (int i = 0; i < SB_NPOINTS; i++) {
        Fc[i] = 0.0;
        any |= r->d->run.mode == SB_MODE_CONTACT && r->contact_on[i];
    }
    if (!any) return;
    double ct = k->ct, st = k->st;
    for (int i = 0; i < SB_NPOINTS; i++) {
        if (!r->contact_on[i]) continue;
        double dl = sb_point_clearance_sc(p, &k->s, st, ct, p->pt_xi[i], p->pt_r[i]);
        double dd = point_zdot(r, k, q, p->pt_xi[i], p->pt_r[i]);
        double N = -r->k_c * dl - r->c_c * dd;
        if (N <= 0.0 || dl >= 0.0) continue;
        Fc[i] = N;
        double xb = p->mp.xi_cg - p->pt_xi[i], zb = p->pt_r[i] - p->mp.r_cg;
        *Fz += N;
        *My += (xb * ct - zb * st) * N;
    }
}

double dyn_contact_total(const run_ctx *r, const double *y, unsigned *active)
{
    double Fc[SB_NPOINTS], Fz = 0.0, My = 0.0;
    unsigned act = 0;
    if (r->contact_on[SB_POINT_HEEL] || r->contact_on[SB_POINT_FRONT]) {
        kin k;
        dyn_kin_of(r, y, &k);
        dyn_contact_forces(r, &k, y[2], Fc, &Fz, &My);
        for (int i = 0; i < SB_NPOINTS; i++)
            act |= Fc[i] > 0.0 ? 1u << i : 0u;
    } else {
        Fc[0] = Fc[1] = 0.0;
    }
    if (active) *active = act;
    return Fc[0] + Fc[1];
}

/* The right-hand side dy = f(y) of the mode: aerodynamic loads plus the contact forces; eo (may
 * be NULL) receives them. Counts the evaluation; -1 on a non-finite load or rate. */
int dyn_eval_rhs(run_ctx *r, const double *y, double *dy, eval_out *eo)
{
    r->rhs_evals++;
    const sb_petal *p = &r->petal;
    kin k;
    dyn_kin_of(r, y, &k);
    double u = k.u, w = k.w, ct = k.ct, st = k.st;
    eval_out local;
    if (!eo) eo = &local;
    if (sb_aero_loads_sc(&r->aero, &k.s, st, ct, &r->amode, &eo->L) != SB_OK) return -1;
    double Fx = eo->L.Fx, Fz = eo->L.Fz, My = eo->L.My;
    dyn_contact_forces(r, &k, y[2], eo->Fc, &Fz, &My);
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
