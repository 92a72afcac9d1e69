/* dynamics.c: the equations of motion of the petal (docs/model.md section 1) in the three
 * rotation modes of section 5: the pose and CG velocity from the state vector, the penalty
 * contact forces of modes contact and heel, the unilateral pivot of mode heel and the
 * right-hand side dy/dt = f(y) with the aerodynamic loads.
 * Depends on run_impl.h (run_ctx), aero.h (sb_aero_loads, sb_point_clearance), geometry.h. */
#include "kernel/run_impl.h"

#include <math.h>

/* Pose and CG velocity from the state vector. The free body (modes cg and contact, mode heel
 * after the release): y = (u, w, q, x, z, theta) as in docs/model.md. Mode heel while pinned:
 * y = (vHx, 0, q, Hx, 0, theta), the heel's axial velocity and position in F; the heel's radial
 * position is r_p, so the CG is at (Hx + r_x, r_p + r_z) with r = (r_x, r_z) the CG relative to
 * the heel in F, and its velocity (vHx - q r_z, q r_x). */
void sbi_dyn_kin_of(const run_ctx *r, const double *y, kin *k)
{
    double th = y[5], ct = cos(th), st = sin(th);
    sb_pose *s = &k->s;
    s->theta = th;
    if (r->pinned) {
        double lx = r->lever_x, lz = r->lever_z;
        double rx = lx * ct - lz * st, rz = lx * st + lz * ct;
        s->x = y[3] + rx;
        s->z = r->petal.r_p + rz;
        s->vx = y[0] - y[2] * rz;
        s->vz = y[2] * rx;
    } else {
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

void sbi_dyn_unpin_state(const run_ctx *r, double *y)
{
    kin k;
    sbi_dyn_kin_of(r, y, &k);
    y[0] = k.u;
    y[1] = k.w;
    y[3] = k.s.x;
    y[4] = k.s.z;
}

int sbi_dyn_penalty_on_point(const run_ctx *r, int i)
{
    if (r->d->run.mode == SB_MODE_CONTACT) return 1;
    return r->d->run.mode == SB_MODE_HEEL && !(r->pinned && i == SB_POINT_HEEL);
}

void sbi_dyn_pose_of(const run_ctx *r, const double *y, sb_pose *s, double *u, double *w)
{
    kin k;
    sbi_dyn_kin_of(r, y, &k);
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
void sbi_dyn_contact_forces(const run_ctx *r, const kin *k, double q, double *Fc, double *Fz,
                            double *My)
{
    const sb_petal *p = &r->petal;
    int any = 0;
    for (int i = 0; i < SB_NPOINTS; i++) {
        Fc[i] = 0.0;
        any |= r->contact_on[i];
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

double sbi_dyn_contact_total(const run_ctx *r, const double *y, unsigned *active)
{
    double Fc[SB_NPOINTS], Fz = 0.0, My = 0.0, R = 0.0;
    unsigned act = 0;
    if (r->contact_on[SB_POINT_HEEL] || r->contact_on[SB_POINT_FRONT]) {
        kin k;
        sbi_dyn_kin_of(r, y, &k);
        sbi_dyn_contact_forces(r, &k, y[2], Fc, &Fz, &My);
        for (int i = 0; i < SB_NPOINTS; i++)
            act |= Fc[i] > 0.0 ? 1u << i : 0u;
    } else {
        Fc[0] = Fc[1] = 0.0;
    }
    if (r->pinned && sbi_dyn_pivot_reaction((run_ctx *)r, y, &R) == 0 && R > 0.0)
        act |= 1u << SB_POINT_HEEL;
    if (active) *active = act;
    return Fc[0] + Fc[1] + (R > 0.0 ? R : 0.0);
}

int sbi_dyn_pivot_reaction(run_ctx *r, const double *y, double *R)
{
    *R = 0.0;
    if (!r->pinned) return 0;
    double dy[NEQ];
    eval_out eo;
    long saved = r->rhs_evals; /* not solver work */
    int rc = sbi_dyn_eval_rhs(r, y, dy, &eo);
    r->rhs_evals = saved;
    if (rc != 0) return -1;
    *R = eo.R;
    return 0;
}

/* The right-hand side dy = f(y) of the mode: aerodynamic loads plus the contact forces; eo (may
 * be NULL) receives them. Counts the evaluation; -1 on a non-finite load or rate. */
int sbi_dyn_eval_rhs(run_ctx *r, const double *y, double *dy, eval_out *eo)
{
    r->rhs_evals++;
    const sb_petal *p = &r->petal;
    kin k;
    sbi_dyn_kin_of(r, y, &k);
    double u = k.u, w = k.w, ct = k.ct, st = k.st;
    eval_out local;
    if (!eo) eo = &local;
    if (sb_aero_loads_sc(&r->aero, &k.s, st, ct, &r->amode, &eo->L) != SB_OK) return -1;
    double Fx = eo->L.Fx, Fz = eo->L.Fz, My = eo->L.My;
    sbi_dyn_contact_forces(r, &k, y[2], eo->Fc, &Fz, &My);
    eo->Fx = Fx;
    eo->Fz = Fz;
    eo->My = My;
    double m = p->mp.mass, q = y[2];
    eo->power = Fx * k.s.vx + Fz * k.s.vz + My * q;
    eo->R = 0.0;
    if (r->pinned) {
        /* the unilateral pivot (docs/model.md section 2): m a_cg = F + (0, R), I_yy qdot = M_y
         * - r_x R, the heel's radial acceleration zero: a_cg,z = qdot r_x - q^2 r_z */
        double lx = r->lever_x, lz = r->lever_z;
        double rx = lx * ct - lz * st, rz = lx * st + lz * ct; /* CG relative to heel, in F */
        double qd = (My + rx * Fz + m * q * q * rx * rz) / (p->mp.Iyy + m * rx * rx);
        eo->R = m * (qd * rx - q * q * rz) - Fz;
        dy[0] = Fx / m + qd * rz + q * q * rx; /* the heel's axial acceleration */
        dy[1] = 0.0;
        dy[2] = qd;
        dy[3] = y[0];
        dy[4] = 0.0;
        dy[5] = q;
    } else {
        double Fxb = Fx * ct + Fz * st, Fzb = -Fx * st + Fz * ct;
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
