/* coeffs.c: the seated, zero-incidence aerodynamic coefficients of a design (paper Table 3;
 * sb_compute_coeffs in kernel.h): the loads of the seated pose in mode cg, made dimensionless.
 * The design is checked first (sb_design_validate), as a run checks it.
 * Depends on run_impl.h (sbi_run_setup, the pose), design.h, aero.h (sb_aero_loads), units.h. */
#include "kernel/run_impl.h"
#include "sabot/units.h"

#include <stdlib.h>

int sb_compute_coeffs(const sb_design *d, sb_coeffs *c, char *err, size_t errlen)
{
    sb_result res;
    double y[NEQ];
    sb_design dd = *d;
    dd.run.mode = SB_MODE_CG;
    dd.init.u = dd.init.w = dd.init.q = dd.init.lift = dd.init.theta = 0.0;
    int rc = sb_design_validate(&dd, err, errlen); /* the setup's section needs it */
    if (rc != SB_OK) return rc;
    run_ctx *r = malloc(sizeof *r);
    if (!r) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    rc = sbi_run_setup(r, &dd, NULL, y, &res, err, errlen);
    if (rc == SB_OK) {
        sb_pose s;
        sbi_dyn_pose_of(r, y, &s, NULL, NULL);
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
