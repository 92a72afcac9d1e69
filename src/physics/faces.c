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

void sbi_faces_relative_wind(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, wind *w)
{
    sbi_faces_wind_at(c, s, st, ct, 0.0, 0.0, w);
}

void sbi_faces_wind_at(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, double xb,
                       double zb, wind *w)
{
    /* the point's velocity in F: the CG's plus q x r, r = xb x_b + zb z_b, x_b = (ct, st),
     * z_b = (-st, ct) (docs/model.md s4, pitch damping) */
    double vx = s->vx, vz = s->vz;
    if (s->q != 0.0) {
        vx -= s->q * (xb * st + zb * ct);
        vz += s->q * (xb * ct - zb * st);
    }
    /* air velocity relative to the petal in F: (-V - vx, -vz); section axes xi = -x_b, r = z_b */
    double ax = c->V + vx, az = vz;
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
double sbi_faces_stagnation_pressure(double M, double gamma, double p)
{
    double pitot;
    if (M >= 1.0 && sb_gas_pitot_ratio(M, gamma, &pitot) == SB_OK) return p * pitot;
    sb_isentropic is;
    if (sb_gas_isentropic(M, gamma, &is) == SB_OK) return p / is.p_p0;
    return p;
}

double sbi_faces_chamber_pressure(const sb_aero_ctx *c, const wind *w)
{
    /* |angle of the wind to the axis| >= 90 deg: no chamber pressure; its cosine is w_xi */
    if (!(w->w_xi > 0.0)) return c->p_inf;
    double ct = w->w_xi;
    double p02 = sbi_faces_stagnation_pressure(w->M, c->gamma, c->p_inf);
    return c->p_inf + c->design->model.eta * (p02 - c->p_inf) * ct * ct;
}

/* Prandtl-Meyer expansion from (M, p) through a turn of dnu; vacuum beyond nu_max. */
double sbi_faces_expansion_pressure(double M, double p, double gamma, double dnu)
{
    double nu1, M2;
    if (M < 1.0 || sb_gas_prandtl_meyer(M, gamma, &nu1) != SB_OK) return p;
    if (sb_gas_prandtl_meyer_inverse(nu1 + dnu, gamma, &M2) != SB_OK) return 0.0;
    sb_isentropic i1, i2;
    sb_gas_isentropic(M, gamma, &i1);
    sb_gas_isentropic(M2, gamma, &i2);
    return p * i2.p_p0 / i1.p_p0;
}

/* Leeward faces (sin delta <= 0): p_inf, the Prandtl-Meyer expansion with model.expansion, and
 * with model.base_pressure empirical the base pressure p_inf (1 + (gamma/2) M^2 Cp_b), Cp_b =
 * -1/M^2 (floored by vacuum), reached over a band of BASE_BAND in -sin(delta) so that the law
 * stays continuous at delta = 0. */
#define BASE_BAND 0.2
static double leeward_pressure(const sb_aero_ctx *c, double M, double sd)
{
    double g = c->gamma, p = c->p_inf;
    double pl = c->design->model.expansion ? sbi_faces_expansion_pressure(M, p, g, -asin(sd)) : p;
    if (c->design->model.base_pressure != SB_BASE_EMPIRICAL) return pl;
    double pb = fmax(0.0, p * (1.0 - 0.5 * g)); /* Cp_b = -1/M^2: q_inf Cp_b = -gamma p / 2 */
    if (pb >= pl) return pl;
    return pl + (pb - pl) * sb_smoothstep(-sd / BASE_BAND);
}

/* d(p2/p1)/d(theta) of the weak oblique shock at M whose wave angle has tangent tb: from
 * p2/p1 = 1 + 2g/(g+1) (M^2 sin^2 beta - 1) and the theta-beta-M relation tan theta = f(beta) =
 * 2 cos(beta) N / (sin(beta) D), N = M^2 sin^2 beta - 1, D = M^2 (g + cos 2 beta) + 2. */
static double wedge_slope(double M, double g, double tb)
{
    double cb = 1.0 / sqrt(1.0 + tb * tb), sb = tb * cb, M2 = M * M;
    double N = M2 * sb * sb - 1.0, D = M2 * (g + cb * cb - sb * sb) + 2.0;
    double dN = 2.0 * M2 * sb * cb, dD = -4.0 * M2 * sb * cb;
    double num = cb * N, den = sb * D;
    double dnum = -sb * N + cb * dN, dden = cb * D + sb * dD;
    double f = 2.0 * num / den, df = 2.0 * (dnum * den - num * dden) / (den * den);
    double dtheta = df / (1.0 + f * f);
    double dp = 4.0 * g / (g + 1.0) * M2 * sb * cb;
    return dp / dtheta;
}

/* Exposed face at inclination delta to a wind of Mach M, given as sin(delta) (the wind's
 * component along the face's inward normal): docs/model.md s5. Below theta_max - JOIN_BAND the
 * weak oblique shock (tangent wedge) through a turn prepared from the sine; above theta_max the
 * Newtonian-type blend p_w + (p02 - p_w) (sin^2 delta - sin^2 tm) / (1 - sin^2 tm), p_w the wedge
 * pressure at theta_max; between them a cubic Hermite in delta that matches the value and slope
 * of each at its end (the weak shock's pressure has an infinite slope at theta_max, which a
 * face sweeping through it would see as a jump). The law is prepared once for a Mach number
 * (exposed_law_at: theta_max and the band's start), the join's end values only when a face
 * reaches the band (exposed_law_join). */
#define JOIN_BAND (2.0 * SB_PI / 180.0)
typedef struct exposed_law {
    double M;
    int supersonic;           /* M > 1 and theta_max known */
    double ttm, stm, ctm, tm; /* theta_max: its tangent, sine, cosine, angle */
    double band, da, sda;     /* the join's width, start and the sine of its start */
    int joined;               /* the join's end values below are set */
    double pw, p02, pa, dpa, dpb;
} exposed_law;

static void exposed_law_at(const sb_aero_ctx *c, double M, exposed_law *e)
{
    e->M = M;
    e->joined = 0;
    e->supersonic = M > 1.0 && sb_gas_tan_theta_max(M, c->gamma, &e->ttm, NULL) == SB_OK;
    if (!e->supersonic) return;
    e->ctm = 1.0 / sqrt(1.0 + e->ttm * e->ttm);
    e->stm = e->ttm * e->ctm;
    e->tm = atan(e->ttm);
    e->band = fmin(JOIN_BAND, 0.5 * e->tm);
    e->da = e->tm - e->band;
    e->sda = sin(e->da);
}

/* The wedge pressure at theta_max (the shock at beta_max), the stagnation pressure and the
 * wedge's value and slope at the join's start. 0 when a shock cannot be solved. */
static int exposed_law_join(const sb_aero_ctx *c, exposed_law *e)
{
    if (e->joined) return 1;
    double g = c->gamma, p = c->p_inf, M = e->M;
    sb_gas_turn tmax = {e->tm, e->stm, e->ctm, e->ttm}, ta;
    sb_oblique_weak ow, oa;
    sb_gas_turn_init(e->da, &ta);
    if (sb_gas_oblique_weak_turn(M, g, &tmax, &ow) != SB_OK ||
        sb_gas_oblique_weak_turn(M, g, &ta, &oa) != SB_OK)
        return 0;
    e->pw = p * ow.p2_p1;
    e->p02 = sbi_faces_stagnation_pressure(M, g, p);
    e->pa = p * oa.p2_p1;
    e->dpa = p * wedge_slope(M, g, oa.tan_beta);
    e->dpb = (e->p02 - e->pw) * 2.0 * e->stm * e->ctm / (1.0 - e->stm * e->stm);
    e->joined = 1;
    return 1;
}

static double exposed_law_pressure(const sb_aero_ctx *c, exposed_law *e, double sin_delta)
{
    double g = c->gamma, p = c->p_inf, sd = fmin(1.0, sin_delta), M = e->M;
    if (sd <= 0.0) return leeward_pressure(c, M, sd);
    if (M <= 1.0) {
        /* subsonic relative wind: Newtonian between p_inf and the stagnation pressure */
        return p + (sbi_faces_stagnation_pressure(M, g, p) - p) * sd * sd;
    }
    if (!e->supersonic) return p;
    double cd = sqrt(fmax(0.0, 1.0 - sd * sd));
    if (sd < e->sda) {
        sb_gas_turn turn = {atan2(sd, cd), sd, cd, sd / cd};
        sb_oblique_weak os;
        if (sb_gas_oblique_weak_turn(M, g, &turn, &os) != SB_OK) return p;
        return p * os.p2_p1;
    }
    if (!exposed_law_join(c, e)) return p;
    double s2m = e->stm * e->stm;
    if (sd >= e->stm) return e->pw + (e->p02 - e->pw) * (sd * sd - s2m) / (1.0 - s2m);
    /* the join: Hermite in delta on [da, tm] */
    double band = e->band, t = (asin(sd) - e->da) / band, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * e->pa + (t3 - 2 * t2 + t) * band * e->dpa +
           (-2 * t3 + 3 * t2) * e->pw + (t3 - t2) * band * e->dpb;
}

double sbi_faces_exposed_pressure(const sb_aero_ctx *c, double M, double sin_delta)
{
    exposed_law e;
    exposed_law_at(c, M, &e);
    return exposed_law_pressure(c, &e, sin_delta);
}

/* AZ_N-point Gauss-Legendre on [0, 1]. 4 points: over a turn at rest the loads stay within 1.6 %
 * (F_x), 2.3 % (F_z) and 2.1 % (M_y) of the largest of a fine panel integral at every pose; 3
 * points cost 4 % less per trajectory and double those errors (tests/test_closed_surface.c). */
#define AZ_N 4
static const double AZ_X[AZ_N] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                  0.9305681557970263};
static const double AZ_W[AZ_N] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                  0.1739274225687269};

/* The gauge pressure's two moments in azimuth over [phi1, phi2] (AZ_N-point Gauss-Legendre). */
static void azimuth_piece(const sb_aero_ctx *c, exposed_law *e, double a, double b, double phi1,
                          double phi2, double *A0, double *A1)
{
    double h = phi2 - phi1;
    if (!(h > 0.0)) return;
    for (int k = 0; k < AZ_N; k++) {
        double phi = phi1 + h * AZ_X[k], cp = cos(phi);
        double pg = exposed_law_pressure(c, e, fmax(-1.0, fmin(1.0, a + b * cp))) - c->p_inf;
        *A0 += h * AZ_W[k] * pg;
        *A1 += h * AZ_W[k] * pg * cp;
    }
}

void sbi_faces_exposed_azimuthal(const sb_aero_ctx *c, double M, double a, double b, double *A0,
                                 double *A1)
{
    double z = c->petal->zeta, cz = cos(z);
    *A0 = *A1 = 0.0;
    exposed_law e;
    exposed_law_at(c, M, &e);
    /* uniform across the sector (b = 0: a face normal to the axis, or the wind in the face's
     * meridian plane at zero incidence): one pressure */
    if (fabs(b) <= 1e-12 * fmax(1.0, fabs(a))) {
        double pg = exposed_law_pressure(c, &e, fmax(-1.0, fmin(1.0, a + b))) - c->p_inf;
        *A0 = 2.0 * z * pg;
        *A1 = 2.0 * sin(z) * pg;
        return;
    }
    /* sin(delta) = a + b cos(phi) is monotonic in phi on [0, zeta]; its zero splits the face
     * into a windward and a leeward part, each smooth, integrated apart */
    double lo = fmin(a + b, a + b * cz), hi = fmax(a + b, a + b * cz);
    int lee_zero = !c->design->model.expansion && c->design->model.base_pressure == SB_BASE_NONE;
    if (hi <= 0.0 && lee_zero) return; /* leeward across the sector: p_inf */
    double a0 = 0.0, a1 = 0.0;
    if (lo < 0.0 && hi > 0.0) {
        double phi0 = acos(fmax(-1.0, fmin(1.0, -a / b)));
        int wind_inner = a + b > 0.0; /* windward at phi = 0 */
        if (!lee_zero || wind_inner) azimuth_piece(c, &e, a, b, 0.0, phi0, &a0, &a1);
        if (!lee_zero || !wind_inner) azimuth_piece(c, &e, a, b, phi0, z, &a0, &a1);
    } else {
        azimuth_piece(c, &e, a, b, 0.0, z, &a0, &a1);
    }
    *A0 = 2.0 * a0; /* the sector is symmetric about phi = 0 */
    *A1 = 2.0 * a1;
}

/* ---- integrated loads of a face ---- */

/* Straight segment (xi1,r1)-(xi2,r2) with outward normal (n_xi, n_r) and uniform gauge
 * pressure pg, revolved over [-zeta, zeta] (docs/model.md section 7, closed forms). */
void sbi_faces_seg_uniform(const sb_petal *pt, double xi1, double r1, double xi2, double r2,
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
void sbi_faces_elem(const sb_petal *pt, double xi, double r, double nds_xi, double nds_r, double pg,
                    acc *a)
{
    double z = pt->zeta, sz = sin(z);
    a->F_xi += -pg * nds_xi * 2.0 * z * r;
    a->F_r += -pg * nds_r * 2.0 * sz * r;
    a->M += -pg * nds_r * 2.0 * sz * (pt->mp.xi_cg - xi) * r -
            pg * nds_xi * (2.0 * sz * r * r - 2.0 * z * pt->mp.r_cg * r);
}
