/* faces.c: the pressure models of the petal's outer faces and the closed-form loads of a face
 * (docs/model.md sections 5 and 7): the relative wind at the CG, the chamber pressure (normal-
 * shock stagnation pressure scaled by cos^2 of the wind angle), the exposed-face pressure by
 * inclination (tangent wedge, Newtonian blend, Prandtl-Meyer expansion), and the loads of a
 * straight segment under uniform pressure and of a surface element, revolved over the sector.
 * All pressures are absolute; loads are of gauge pressures (relative to p_inf).
 * Depends on aero_impl.h (wind, acc), aero.h, geometry.h (the petal), gasdyn.h, units.h. */
#include "physics/aero_impl.h"
#include "sabot/units.h"

#include <math.h>

#include "sabot/gasdyn.h"

/* ---- relative wind ---- */

void faces_relative_wind(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, wind *w)
{
    /* air velocity relative to the petal in F: (-V - vx, -vz); section axes xi = -x_b, r = z_b */
    double ax = c->V + s->vx, az = s->vz;
    double wxi = ax * ct + az * st;
    double wr = ax * st - az * ct;
    /* |w| by sqrt, not hypot (a third of its cost; within an ulp, no overflow at the speeds of
     * a flight) */
    double speed = sqrt(wxi * wxi + wr * wr);
    w->M = speed / c->a_inf;
    w->w_xi = wxi / speed;
    w->w_r = wr / speed;
}

/* ---- face pressures ---- */

/* Pitot pressure behind a normal shock at M (isentropic stagnation when subsonic). */
double faces_stagnation_pressure(double M, double gamma, double p)
{
    double pitot;
    if (M >= 1.0 && sb_gas_pitot_ratio(M, gamma, &pitot) == SB_OK) return p * pitot;
    sb_isentropic is;
    if (sb_gas_isentropic(M, gamma, &is) == SB_OK) return p / is.p_p0;
    return p;
}

double faces_chamber_pressure(const sb_aero_ctx *c, const wind *w)
{
    /* |angle of the wind to the axis| >= 90 deg: no chamber pressure; its cosine is w_xi */
    if (!(w->w_xi > 0.0)) return c->p_inf;
    double ct = w->w_xi;
    double p02 = faces_stagnation_pressure(w->M, c->gamma, c->p_inf);
    return c->p_inf + c->design->model.eta * (p02 - c->p_inf) * ct * ct;
}

/* Prandtl-Meyer expansion from (M, p) through a turn of dnu; vacuum beyond nu_max. */
double faces_expansion_pressure(double M, double p, double gamma, double dnu)
{
    double nu1, M2;
    if (M < 1.0 || sb_gas_prandtl_meyer(M, gamma, &nu1) != SB_OK) return p;
    if (sb_gas_prandtl_meyer_inverse(nu1 + dnu, gamma, &M2) != SB_OK) return 0.0;
    sb_isentropic i1, i2;
    sb_gas_isentropic(M, gamma, &i1);
    sb_gas_isentropic(M2, gamma, &i2);
    return p * i2.p_p0 / i1.p_p0;
}

/* Exposed face at inclination delta to a wind of Mach M, given as sin(delta) (the wind's
 * component along the face's inward normal): docs/model.md s5. The oblique shock through a
 * turn prepared from the sine (sb_gas_oblique_weak_turn: no inverse sine, no sine or cosine,
 * theta <= theta_max by tangents); above theta_max that shock is the one at beta_max, the
 * blend's start. */
double faces_exposed_pressure(const sb_aero_ctx *c, double M, double sin_delta)
{
    double g = c->gamma, p = c->p_inf, sd = sin_delta;
    if (sd <= 0.0)
        return c->design->model.expansion ? faces_expansion_pressure(M, p, g, -asin(sd)) : p;
    if (M <= 1.0) {
        /* subsonic relative wind: Newtonian between p_inf and the stagnation pressure */
        return p + (faces_stagnation_pressure(M, g, p) - p) * sd * sd;
    }
    double cd = sqrt(fmax(0.0, 1.0 - sd * sd));
    sb_gas_turn turn = {atan2(sd, cd), sd, cd, sd / cd};
    sb_oblique_weak os;
    if (sb_gas_oblique_weak_turn(M, g, &turn, &os) != SB_OK) return p;
    if (turn.tan_t < os.tan_theta_max) return p * os.p2_p1;
    /* Newtonian-type blend, continuous at theta_max, p02 at 90 deg */
    double pw = p * os.p2_p1, p02 = faces_stagnation_pressure(M, g, p);
    double t2 = os.tan_theta_max * os.tan_theta_max, s2m = t2 / (1.0 + t2);
    return pw + (p02 - pw) * (sd * sd - s2m) / (1.0 - s2m);
}

/* ---- integrated loads of a face ---- */

/* Straight segment (xi1,r1)-(xi2,r2) with outward normal (n_xi, n_r) and uniform gauge
 * pressure pg, revolved over [-zeta, zeta] (docs/model.md section 7, closed forms). */
void faces_seg_uniform(const sb_petal *pt, double xi1, double r1, double xi2, double r2,
                       double n_xi, double n_r, double pg, acc *a)
{
    if (pg == 0.0) return;
    double len = hypot(xi2 - xi1, r2 - r1);
    if (len <= 0.0) return;
    double z = pt->zeta, sz = sin(z);
    double Ir = len * (r1 + r2) / 2.0;
    double Ixr = len * (2 * xi1 * r1 + xi1 * r2 + xi2 * r1 + 2 * xi2 * r2) / 6.0;
    double Irr = len * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
    double xc = pt->mp.xi_cg, rc = pt->mp.r_cg;
    a->F_xi += -pg * n_xi * 2.0 * z * Ir;
    a->F_r += -pg * n_r * 2.0 * sz * Ir;
    a->M +=
        -pg * n_r * 2.0 * sz * (xc * Ir - Ixr) - pg * n_xi * (2.0 * sz * Irr - 2.0 * z * rc * Ir);
}

/* Load density of a surface element at (xi, r) with normal*ds = (nds_xi, nds_r), gauge pg. */
void faces_elem(const sb_petal *pt, double xi, double r, double nds_xi, double nds_r, double pg,
                acc *a)
{
    double z = pt->zeta, sz = sin(z);
    a->F_xi += -pg * nds_xi * 2.0 * z * r;
    a->F_r += -pg * nds_r * 2.0 * sz * r;
    a->M += -pg * nds_r * 2.0 * sz * (pt->mp.xi_cg - xi) * r -
            pg * nds_xi * (2.0 * sz * r * r - 2.0 * z * pt->mp.r_cg * r);
}
