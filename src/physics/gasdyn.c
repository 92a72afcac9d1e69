/* gasdyn.c: gas dynamics of a calorically perfect gas (see gasdyn.h): isentropic flow and the
 * area-Mach relation, normal and oblique shocks, maximum and sonic deflection, Prandtl-Meyer
 * expansion. Relations in the NACA Report 1135 forms.
 * Depends on sabot/status.h and libm only. No state: every function is re-entrant. */
#include "sabot/gasdyn.h"
#include "sabot/units.h"
#include "physics/pow_exact.h"

#include <math.h>
#include <stddef.h>

/* Iterative solvers: safeguarded Newton, at most this many steps (bisection guarantees the
 * bracket shrinks, so the cap is never reached on a proper bracket). */
#define NEWTON_MAXIT 100
/* Area-Mach inverse: stop when |d ln M| < this. */
#define AREA_MACH_TOL 1e-14
/* Prandtl-Meyer inverse: stop when the relative step in sqrt(M^2 - 1) is below this. */
#define PM_INVERSE_RTOL 1e-14
/* Oblique-shock polishing on the cubic: stop when the relative step in u = sin^2 beta - 1/M^2
 * (weak) or w = cos^2 beta (strong) is below this; at most OBLIQUE_MAXIT steps (bisection where
 * Newton leaves the bracket). */
#define OBLIQUE_RTOL 1e-15
#define OBLIQUE_MAXIT 30
/* Below this sqrt(M^2 - 1), nu(M) is summed as its series (the closed form cancels). */
#define PM_SERIES_S 1e-2

/* ---- argument checks ---- */

static int check_gamma(double gamma, char *err, size_t errlen)
{
    if (!isfinite(gamma) || !(gamma > 1.0))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "ratio of specific heats gamma = %g is not allowed (allowed: finite gamma "
                       "> 1, 1.4 for air)",
                       gamma);
    return SB_OK;
}

/* Mach number of a flow that must be at least M_min (0 for isentropic flow, 1 for shocks and
 * simple waves); what names the request in the message. */
static int check_mach(double M, double M_min, const char *name, const char *what, char *err,
                      size_t errlen)
{
    if (!isfinite(M))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "Mach number %s = %g is not a finite number (allowed: %s >= %g)", name, M,
                       name, M_min);
    if (M < 0.0)
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "Mach number %s = %g is negative (allowed: %s >= %g)", name, M, name, M_min);
    if (M < M_min)
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "Mach number %s = %g is subsonic: no %s (allowed: %s >= %g)", name, M, what,
                       name, M_min);
    return SB_OK;
}

/* ---- safeguarded Newton ---- */

typedef void (*fdf_fn)(double x, const void *ctx, double *f, double *df);

/* Root of f on [lo, hi], where f(lo) <= 0 <= f(hi) (increasing != 0) or f(lo) >= 0 >= f(hi),
 * starting at x. Newton steps, replaced by bisection when they leave the bracket. Stops when
 * the step or the bracket is below rtol |x| + atol. */
static double newton_bracketed(fdf_fn fdf, const void *ctx, double lo, double hi, double x,
                               int increasing, double rtol, double atol, int maxit)
{
    if (!(x >= lo)) x = lo;
    if (!(x <= hi)) x = hi;
    for (int it = 0; it < maxit; it++) {
        double f, df;
        fdf(x, ctx, &f, &df);
        if (f == 0.0) return x;
        if ((f < 0.0) == (increasing != 0))
            lo = x;
        else
            hi = x;
        double dx = f / df;
        double xn = x - dx;
        if (xn >= lo && xn <= hi) { /* false for a NaN step (df = 0) */
            if (fabs(dx) <= rtol * fabs(xn) + atol) return xn;
        } else {
            xn = 0.5 * (lo + hi);
            if (hi - lo <= rtol * fabs(xn) + atol) return xn;
        }
        x = xn;
    }
    return x;
}

/* ---- isentropic flow ---- */

/* ln(A/A*) at Mach M > 0: -ln M + k ln(1 + (g-1)(M^2-1)/(g+1)), k = (g+1)/(2(g-1)). */
static double log_area_ratio(double M, double g)
{
    double k = (g + 1.0) / (2.0 * (g - 1.0));
    return -log(M) + k * log1p((g - 1.0) * (M - 1.0) * (M + 1.0) / (g + 1.0));
}

int sb_gas_isentropic_msg(double M, double gamma, sb_isentropic *out, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M, 0.0, "M", "isentropic flow", err, errlen))) return rc;
    double g = gamma;
    double D = 1.0 + 0.5 * (g - 1.0) * M * M; /* T0/T */
    double A = M > 0.0 ? exp(log_area_ratio(M, g)) : INFINITY;
    if (M > 0.0 && !isfinite(A))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "A/A* overflows at M = %g, gamma = %g (allowed: a representable M)", M, g);
    out->T_T0 = 1.0 / D;
    out->p_p0 = pow_exact(D, -g / (g - 1.0));
    out->rho_rho0 = pow_exact(D, -1.0 / (g - 1.0));
    out->A_Astar = A;
    return SB_OK;
}

int sb_gas_isentropic(double M, double gamma, sb_isentropic *out)
{
    return sb_gas_isentropic_msg(M, gamma, out, NULL, 0);
}

int sb_gas_mass_flow_ratio_msg(double M, double gamma, double *Astar_A, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M, 0.0, "M", "isentropic flow", err, errlen))) return rc;
    *Astar_A = M > 0.0 ? exp(-log_area_ratio(M, gamma)) : 0.0;
    return SB_OK;
}

int sb_gas_mass_flow_ratio(double M, double gamma, double *Astar_A)
{
    return sb_gas_mass_flow_ratio_msg(M, gamma, Astar_A, NULL, 0);
}

typedef struct area_ctx {
    double g, log_ratio;
} area_ctx;

/* f(y) = ln(A/A*)(e^y) - ln(ratio), df/dy = (M^2 - 1) / (1 + (g-1)/2 M^2). */
static void area_fdf(double y, const void *vctx, double *f, double *df)
{
    const area_ctx *c = vctx;
    double M = exp(y);
    *f = log_area_ratio(M, c->g) - c->log_ratio;
    *df = (M - 1.0) * (M + 1.0) / (1.0 + 0.5 * (c->g - 1.0) * M * M);
}

int sb_gas_area_mach_inverse_msg(double ratio, double gamma, int supersonic, double *M, char *err,
                                 size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if (!isfinite(ratio) || !(ratio >= 1.0))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "area ratio A/A* = %g is not allowed (allowed: finite A/A* >= 1; A* is the "
                       "sonic throat, the smallest section)",
                       ratio);
    if (ratio == 1.0) {
        *M = 1.0;
        return SB_OK;
    }
    double g = gamma;
    double k = (g + 1.0) / (2.0 * (g - 1.0));
    area_ctx c = {g, log(ratio)};
    /* Brackets in y = ln M. Subsonic: c0/M < A/A* < 1/M with c0 = (2/(g+1))^k, so
     * c0/ratio < M < 1/ratio. Supersonic: A/A* > M^(2/(g-1)) ((g-1)/(g+1))^k, so
     * 1 < M < (ratio ((g+1)/(g-1))^k)^((g-1)/2). */
    double lo, hi;
    if (supersonic) {
        lo = 0.0;
        hi = 0.5 * (g - 1.0) * (c.log_ratio + k * log((g + 1.0) / (g - 1.0)));
    } else {
        lo = k * log(2.0 / (g + 1.0)) - c.log_ratio;
        hi = -c.log_ratio;
    }
    /* Start from ln(A/A*) ~ 2/(g+1) (M-1)^2 near the throat. */
    double dM = sqrt(0.5 * (g + 1.0) * c.log_ratio);
    double M0 = supersonic ? 1.0 + dM : 1.0 - dM;
    double y0 = M0 > 0.0 ? log(M0) : lo;
    double y =
        newton_bracketed(area_fdf, &c, lo, hi, y0, supersonic, 0.0, AREA_MACH_TOL, NEWTON_MAXIT);
    *M = exp(y);
    return SB_OK;
}

int sb_gas_area_mach_inverse(double ratio, double gamma, int supersonic, double *M)
{
    return sb_gas_area_mach_inverse_msg(ratio, gamma, supersonic, M, NULL, 0);
}

/* ---- normal shock ---- */

/* Which total-pressure ratios normal_ratios_of computes (the others are NAN). */
enum { NS_P0 = 1, NS_PITOT = 2, NS_TOTALS = NS_P0 | NS_PITOT };

/* Rankine-Hugoniot ratios for a normal Mach number squared m2 = 1 + m2m1 (m2m1 >= 0 given
 * directly, so that a weak shock keeps its precision); of the total-pressure ratios p02/p01
 * (an exp and two logs) only with NS_P0 in total, the pitot ratio p02/p1 (a pow) only with
 * NS_PITOT (they are NAN otherwise). */
static void normal_ratios_of(double m2m1, double g, int total, sb_normal_shock *o)
{
    if (m2m1 < 0.0) m2m1 = 0.0; /* rounding at a Mach wave */
    double m2 = 1.0 + m2m1;
    double p = 1.0 + 2.0 * g / (g + 1.0) * m2m1;
    double r = (g + 1.0) * m2 / (2.0 + (g - 1.0) * m2);
    o->p2_p1 = p;
    o->rho2_rho1 = r;
    o->T2_T1 = p / r;
    o->M2 = sqrt((2.0 + (g - 1.0) * m2) / (2.0 * g * m2 - (g - 1.0)));
    /* total-pressure ratio: (rho2/rho1)^(g/(g-1)) (p1/p2)^(1/(g-1)), as one exponential (the two
     * powers over- and underflow separately for gamma near 1) */
    o->p02_p01 = total & NS_P0 ? exp((g * log(r) - log(p)) / (g - 1.0)) : NAN;
    /* Rayleigh pitot formula: p02/p1 = [(g+1)^2 M^2 / (4 g M^2 - 2(g-1))]^(g/(g-1)) p2/p1 */
    o->p02_p1 = total & NS_PITOT
                    ? pow_exact((g + 1.0) * (g + 1.0) * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0)),
                                g / (g - 1.0)) *
                          p
                    : NAN;
}

/* The normal shock at M1 with the ratios of total (NS_*). */
static int normal_shock(double M1, double gamma, int total, sb_normal_shock *out, char *err,
                        size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    sb_normal_shock o;
    normal_ratios_of(M1 * M1 - 1.0, gamma, total, &o);
    if (!isfinite(o.p2_p1) || ((total & NS_PITOT) && !isfinite(o.p02_p1)))
        return sb_fail(
            err, errlen, SB_ERR_DOMAIN,
            "normal-shock ratios overflow at M1 = %g, gamma = %g (allowed: a representable M1)", M1,
            gamma);
    *out = o;
    return SB_OK;
}

int sb_gas_normal_shock_msg(double M1, double gamma, sb_normal_shock *out, char *err, size_t errlen)
{
    return normal_shock(M1, gamma, NS_TOTALS, out, err, errlen);
}

int sb_gas_normal_shock(double M1, double gamma, sb_normal_shock *out)
{
    return normal_shock(M1, gamma, NS_TOTALS, out, NULL, 0);
}

int sb_gas_normal_shock_static(double M1, double gamma, sb_normal_shock *out)
{
    return normal_shock(M1, gamma, 0, out, NULL, 0);
}

int sb_gas_pitot_ratio(double M1, double gamma, double *p02_p1)
{
    sb_normal_shock o = {0};
    int rc = normal_shock(M1, gamma, NS_PITOT, &o, NULL, 0);
    if (rc == SB_OK) *p02_p1 = o.p02_p1;
    return rc;
}

/* ---- oblique shock ---- */

/* theta-beta-M relation:
 * tan theta = 2 cot beta (M^2 sin^2 beta - 1) / (M^2 (g + cos 2 beta) + 2),
 * evaluated divided through by M^2 (no overflow at large M). */
static double deflection(double M, double beta, double g)
{
    double s = sin(beta), c = cos(beta), im2 = 1.0 / (M * M);
    return atan2(2.0 * c * (s * s - im2), s * (g + cos(2.0 * beta) + 2.0 * im2));
}

/* sin^2 beta_max at 1/M^2 = im2 (NACA 1135): [(g+1)M^2 - 4 + sqrt((g+1)((g+1)M^4 + 8(g-1)M^2 +
 * 16))] / (4 g M^2), divided through by M^2. */
static double sin2_beta_max(double im2, double g)
{
    double s2 = ((g + 1.0) - 4.0 * im2 +
                 sqrt((g + 1.0) * ((g + 1.0) + 8.0 * (g - 1.0) * im2 + 16.0 * im2 * im2))) /
                (4.0 * g);
    return s2 > 1.0 ? 1.0 : s2;
}

/* The maximum deflection at 1/M^2 = im2 and x = sin^2 beta_max as tan theta_max = num / den
 * (den > 0): the theta-beta-M relation with sin and cos of beta_max as square roots; sb and cb
 * receive them. */
static void tan_theta_max_parts(double im2, double x, double g, double *num, double *den,
                                double *sb, double *cb)
{
    *sb = sqrt(x);
    *cb = sqrt(1.0 - x);
    *num = 2.0 * *cb * (x - im2);
    *den = *sb * (g + 1.0 - 2.0 * x + 2.0 * im2);
}

/* Closed-form maximum deflection (one atan2, no other transcendental call); beta_max itself only
 * when asked for (beta_max != NULL). */
static double theta_max_of(double M, double g, double *beta_max)
{
    double im2 = 1.0 / (M * M), num, den, sb, cb;
    tan_theta_max_parts(im2, sin2_beta_max(im2, g), g, &num, &den, &sb, &cb);
    if (beta_max) *beta_max = atan2(sb, cb);
    return atan2(num, den);
}

void sb_gas_turn_init(double theta, sb_gas_turn *turn)
{
    turn->theta = theta;
    turn->sin_t = sin(theta);
    turn->cos_t = cos(theta);
    turn->tan_t = turn->sin_t / turn->cos_t;
}

/* The theta-beta-M cubic in x = sin^2 beta (NACA 1135) at 1/M^2 = im2, s2 = sin^2 theta:
 * x^3 + b x^2 + c x + d = 0 with b = -(1 + 2 im2) - g s2, c = (2 + im2) im2 + ((g+1)^2/4 +
 * (g-1) im2) s2, d = -(1 - s2) im2^2. With u = x - im2 and w = 1 - x (u + w = D = 1 - im2) it
 * factors as P = s2 R(x) - w u^2, R(x) = -g x^2 + ((g+1)^2/4 + (g-1) im2) x + im2^2: the Mach
 * wave (u = 0) and the normal shock (w = 0) at theta = 0, evaluated without cancellation near
 * either. P > 0 below the weak root and above the strong one, P < 0 between them. */
typedef struct obl_cubic {
    double im2, D, s2, g, k1;
} obl_cubic;

/* P and dP/dx at x = im2 + u = 1 - w. */
static void obl_poly(const obl_cubic *c, double u, double w, double *P, double *dP)
{
    double x = c->im2 + u;
    double R = (-c->g * x + c->k1) * x + c->im2 * c->im2, dR = -2.0 * c->g * x + c->k1;
    *P = c->s2 * R - w * u * u;
    *dP = u * u - 2.0 * u * w + c->s2 * dR;
}

/* The trigonometric closed form of the cubic's weak (middle) or strong (largest) root x. Of its
 * three real roots the smallest is the spurious one (entropy decrease). */
static double obl_closed_form(const obl_cubic *c, int strong)
{
    double im2 = c->im2, s2 = c->s2, g = c->g;
    double b = -(1.0 + 2.0 * im2) - g * s2;
    double cc = (2.0 + im2) * im2 + c->k1 * s2;
    double d = -(1.0 - s2) * im2 * im2;
    /* depressed cubic y^3 + p y + q = 0, x = y - b/3; three real roots when p < 0 */
    double p = cc - b * b / 3.0;
    double q = 2.0 * b * b * b / 27.0 - b * cc / 3.0 + d;
    if (!(p < 0.0)) return -b / 3.0; /* triple root (M1 -> 1) */
    double r = 2.0 * sqrt(-p / 3.0);
    double arg = 1.5 * q / p * sqrt(-3.0 / p);
    if (arg > 1.0) arg = 1.0; /* rounding at the double root theta = theta_max */
    if (arg < -1.0) arg = -1.0;
    double phi = acos(arg) / 3.0;
    return (strong ? r * cos(phi) : r * cos(phi - 2.0 * SB_PI / 3.0)) - b / 3.0;
}

/* Newton polish of the root in v (u on the weak branch, w on the strong one) from v, on the
 * bracket [0, v_max] (v_max: the double root beta_max), where P changes sign: the cubic
 * itself, no transcendental call; stops when |dv| <= 1e-15 v, or after OBLIQUE_MAXIT. A start
 * outside the bracket (the closed form loses its precision where the root is within sqrt(eps)
 * of u = 0 or w = 0, at theta -> 0) is replaced by the leading term of P there: P ~ s2 R - D u^2
 * (weak), P ~ s2 R - D^2 w (strong). */
static double obl_polish(const obl_cubic *c, int strong, double v, double v_max)
{
    double lo = 0.0, hi = v_max;
    if (!(v > lo && v < hi)) {
        double P0, dP0;
        obl_poly(c, strong ? c->D : 0.0, strong ? 0.0 : c->D, &P0, &dP0); /* P at v = 0 */
        v = strong ? P0 / (c->D * c->D) : sqrt(P0 / c->D);
        if (!(v > lo && v < hi)) v = 0.5 * (lo + hi);
    }
    for (int it = 0; it < OBLIQUE_MAXIT; it++) {
        double u = strong ? c->D - v : v, w = strong ? v : c->D - v, P, dP;
        obl_poly(c, u, w, &P, &dP);
        if (P == 0.0) return v;
        /* P > 0 at v = 0 on both branches: the root lies beyond a v with P > 0 */
        if (P > 0.0)
            lo = v;
        else
            hi = v;
        double dv = strong ? P / dP : -P / dP; /* dw = -dx */
        if (fabs(dv) <= OBLIQUE_RTOL * v) return v + dv;
        double vn = v + dv;
        if (!(vn > lo && vn < hi)) vn = 0.5 * (lo + hi); /* also for a NaN step */
        v = vn;
    }
    return v;
}

/* The wave angle of the weak (strong = 0) or strong oblique shock at M1 >= 1 through the turn t,
 * as x = sin^2 beta with u = x - 1/M^2 and w = 1 - x each to full precision: the closed form,
 * polished on the cubic; the double root beta_max when theta is at (or, by rounding, above)
 * theta_max, the Mach wave or the normal shock at theta = 0. */
static void obl_root(double M1, double g, const sb_gas_turn *t, int strong, double x_max, double *u,
                     double *w)
{
    double im2 = 1.0 / (M1 * M1);
    obl_cubic c = {im2, (M1 - 1.0) * (M1 + 1.0) * im2, t->sin_t * t->sin_t, g,
                   0.25 * (g + 1.0) * (g + 1.0) + (g - 1.0) * im2};
    double u_max = x_max - im2, w_max = 1.0 - x_max;
    if (t->theta == 0.0) {
        *u = strong ? c.D : 0.0;
        *w = strong ? 0.0 : c.D;
        return;
    }
    double P, dP;
    obl_poly(&c, u_max, w_max, &P, &dP);
    if (!(P < 0.0)) { /* theta within rounding of theta_max: the branches meet */
        *u = u_max;
        *w = w_max;
        return;
    }
    double x0 = obl_closed_form(&c, strong);
    if (strong) {
        *w = obl_polish(&c, 1, 1.0 - x0, w_max);
        *u = c.D - *w;
    } else {
        *u = obl_polish(&c, 0, x0 - im2, u_max);
        *w = c.D - *u;
    }
}

/* The oblique shock of wave angle sin^2 beta = 1/M^2 + u = 1 - w at M1 through the turn t: the
 * normal-shock ratios of M1 sin beta and the sines and cosines of beta and beta - theta, all
 * algebraic (square roots); the total-pressure ratio only with total != 0. */
typedef struct obl_state {
    sb_normal_shock ns;
    double sb, cb, s_rel, c_rel; /* sin and cos of beta and of beta - theta */
    double M2;
} obl_state;

static void obl_state_of(double M1, double g, const sb_gas_turn *t, double u, double w, int total,
                         obl_state *o)
{
    normal_ratios_of(u * M1 * M1, g, total ? NS_TOTALS : 0, &o->ns);
    /* sin^2 beta from the smaller of u and w (weak: 1/M1^2 + u, both positive) */
    o->sb = sqrt(u <= w ? 1.0 / (M1 * M1) + u : 1.0 - w);
    o->cb = sqrt(w);
    o->s_rel = o->sb * t->cos_t - o->cb * t->sin_t;
    o->c_rel = o->cb * t->cos_t + o->sb * t->sin_t;
    o->M2 = o->ns.M2 / o->s_rel;
}

int sb_gas_oblique_weak_turn(double M1, double gamma, const sb_gas_turn *turn, sb_oblique_weak *out)
{
    if (!(M1 >= 1.0) || !isfinite(M1) || !(gamma > 1.0) || !(turn->theta >= 0.0))
        return SB_ERR_DOMAIN;
    double im2 = 1.0 / (M1 * M1), x_max = sin2_beta_max(im2, gamma), num, den, sb, cb;
    double u, w;
    obl_root(M1, gamma, turn, 0, x_max, &u, &w);
    obl_state o;
    obl_state_of(M1, gamma, turn, u, w, 0, &o);
    if (!isfinite(o.ns.p2_p1) || !isfinite(o.M2)) return SB_ERR_DOMAIN;
    tan_theta_max_parts(im2, x_max, gamma, &num, &den, &sb, &cb);
    out->tan_theta_max = num / den;
    out->p2_p1 = o.ns.p2_p1;
    out->M2 = o.M2;
    out->tan_beta = o.sb / o.cb;
    out->tan_beta_rel = o.s_rel / o.c_rel;
    return SB_OK;
}

static int oblique_shock(double M1, double theta, double gamma, int strong, int total,
                         sb_oblique_shock *out, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    double g = gamma;
    double theta_max = theta_max_of(M1, g, NULL);
    if (!isfinite(theta))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "deflection theta = %g is not a finite number (allowed: 0 <= theta <= "
                       "theta_max = %.6g deg at M1 = %g)",
                       theta, theta_max * SB_DEG_PER_RAD, M1);
    if (theta < 0.0)
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "deflection %g deg is negative: the flow turns away, an expansion, not a "
                       "shock (allowed: 0 <= theta <= theta_max = %.6g deg at M1 = %g)",
                       theta * SB_DEG_PER_RAD, theta_max * SB_DEG_PER_RAD, M1);
    if (theta > theta_max)
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "deflection %g deg exceeds theta_max = %.6g deg at M1 = %g (detached shock; "
                       "allowed: 0 <= theta <= theta_max)",
                       theta * SB_DEG_PER_RAD, theta_max * SB_DEG_PER_RAD, M1);
    sb_gas_turn t;
    sb_gas_turn_init(theta, &t);
    double u, w;
    obl_root(M1, g, &t, strong, sin2_beta_max(1.0 / (M1 * M1), g), &u, &w);
    obl_state o;
    obl_state_of(M1, g, &t, u, w, total, &o);
    if (!isfinite(o.ns.p2_p1))
        return sb_fail(
            err, errlen, SB_ERR_DOMAIN,
            "oblique-shock ratios overflow at M1 = %g, gamma = %g (allowed: a representable M1)",
            M1, g);
    /* theta = 0: exactly the Mach angle, or the normal shock */
    out->beta = theta == 0.0 ? (strong ? 0.5 * SB_PI : asin(1.0 / M1)) : atan2(o.sb, o.cb);
    out->p2_p1 = o.ns.p2_p1;
    out->rho2_rho1 = o.ns.rho2_rho1;
    out->T2_T1 = o.ns.T2_T1;
    out->p02_p01 = o.ns.p02_p01;
    out->M2 = o.M2;
    out->theta_max = theta_max;
    return SB_OK;
}

int sb_gas_oblique_shock_msg(double M1, double theta, double gamma, int strong,
                             sb_oblique_shock *out, char *err, size_t errlen)
{
    return oblique_shock(M1, theta, gamma, strong, 1, out, err, errlen);
}

int sb_gas_oblique_shock(double M1, double theta, double gamma, int strong, sb_oblique_shock *out)
{
    return oblique_shock(M1, theta, gamma, strong, 1, out, NULL, 0);
}

int sb_gas_oblique_shock_static(double M1, double theta, double gamma, sb_oblique_shock *out)
{
    return oblique_shock(M1, theta, gamma, 0, 0, out, NULL, 0);
}

int sb_gas_oblique_deflection_msg(double M1, double beta, double gamma, double *theta, char *err,
                                  size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    double mu = asin(1.0 / M1);
    if (!isfinite(beta) || !(beta >= mu && beta <= 0.5 * SB_PI))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "wave angle %g deg is not allowed at M1 = %g (allowed: the Mach angle %.6g "
                       "deg <= beta <= 90 deg)",
                       beta * SB_DEG_PER_RAD, M1, mu * SB_DEG_PER_RAD);
    *theta = deflection(M1, beta, gamma);
    return SB_OK;
}

int sb_gas_oblique_deflection(double M1, double beta, double gamma, double *theta)
{
    return sb_gas_oblique_deflection_msg(M1, beta, gamma, theta, NULL, 0);
}

int sb_gas_theta_max_msg(double M1, double gamma, double *theta_max, double *beta_at_max, char *err,
                         size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    double b = 0.0, t = theta_max_of(M1, gamma, beta_at_max ? &b : NULL);
    *theta_max = t;
    if (beta_at_max) *beta_at_max = b;
    return SB_OK;
}

int sb_gas_tan_theta_max(double M1, double gamma, double *tan_theta_max, double *tan_beta_max)
{
    if (!(M1 >= 1.0) || !isfinite(M1) || !(gamma > 1.0) || !isfinite(gamma)) return SB_ERR_DOMAIN;
    double im2 = 1.0 / (M1 * M1), num, den, sb, cb;
    tan_theta_max_parts(im2, sin2_beta_max(im2, gamma), gamma, &num, &den, &sb, &cb);
    *tan_theta_max = num / den;
    if (tan_beta_max) *tan_beta_max = sb / cb;
    return SB_OK;
}

int sb_gas_theta_max(double M1, double gamma, double *theta_max, double *beta_at_max)
{
    return sb_gas_theta_max_msg(M1, gamma, theta_max, beta_at_max, NULL, 0);
}

static double asin_sqrt(double x)
{
    if (x < 0.0) x = 0.0;
    if (x > 1.0) x = 1.0;
    return asin(sqrt(x));
}

int sb_gas_theta_sonic_msg(double M1, double gamma, double *theta_sonic, double *beta_sonic,
                           char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    /* M2 = 1 behind the shock */
    /* sin^2 beta_s = [(g+1)M^2 - (3-g) + sqrt((g+1)((g+1)M^4 - 2(3-g)M^2 + g + 9))] / (4 g M^2),
     * divided through by M^2 */
    double g = gamma, im2 = 1.0 / (M1 * M1);
    double s2 = ((g + 1.0) - (3.0 - g) * im2 +
                 sqrt((g + 1.0) * ((g + 1.0) - 2.0 * (3.0 - g) * im2 + (g + 9.0) * im2 * im2))) /
                (4.0 * g);
    double b = asin_sqrt(s2);
    *theta_sonic = deflection(M1, b, g);
    *beta_sonic = b;
    return SB_OK;
}

int sb_gas_theta_sonic(double M1, double gamma, double *theta_sonic, double *beta_sonic)
{
    return sb_gas_theta_sonic_msg(M1, gamma, theta_sonic, beta_sonic, NULL, 0);
}

/* ---- Prandtl-Meyer expansion ---- */

/* nu = k atan(s/k) - atan(s), k = sqrt((g+1)/(g-1)), s = sqrt(M^2 - 1); for
 * small s its series sum_{n>=1} (-1)^(n+1) (1 - k^-2n) s^(2n+1) / (2n+1), which does not cancel. */
static double pm_of_s(double s, double k)
{
    if (s < PM_SERIES_S) {
        double s2 = s * s, ik2 = 1.0 / (k * k);
        double sum = 0.0, sn = s, ikn = 1.0, sign = 1.0;
        for (int n = 1; n <= 4; n++) {
            sn *= s2;
            ikn *= ik2;
            sum += sign * (1.0 - ikn) * sn / (2.0 * n + 1.0);
            sign = -sign;
        }
        return sum;
    }
    return k * atan(s / k) - atan(s);
}

static int nu_max_of(double gamma, double *nu_max, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    *nu_max = 0.5 * SB_PI * (sqrt((gamma + 1.0) / (gamma - 1.0)) - 1.0);
    return SB_OK;
}

int sb_gas_nu_max_msg(double gamma, double *nu_max, char *err, size_t errlen)
{
    return nu_max_of(gamma, nu_max, err, errlen);
}

int sb_gas_nu_max(double gamma, double *nu_max)
{
    return nu_max_of(gamma, nu_max, NULL, 0);
}

int sb_gas_prandtl_meyer_msg(double M, double gamma, double *nu, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M, 1.0, "M", "Prandtl-Meyer expansion", err, errlen))) return rc;
    double k = sqrt((gamma + 1.0) / (gamma - 1.0));
    *nu = pm_of_s(sqrt((M - 1.0) * (M + 1.0)), k);
    return SB_OK;
}

int sb_gas_prandtl_meyer(double M, double gamma, double *nu)
{
    return sb_gas_prandtl_meyer_msg(M, gamma, nu, NULL, 0);
}

typedef struct pm_ctx {
    double k, nu;
} pm_ctx;

/* f(s) = nu(s) - nu*, df/ds = (k^2 - 1) s^2 / ((k^2 + s^2)(1 + s^2)). */
static void pm_fdf(double s, const void *vctx, double *f, double *df)
{
    const pm_ctx *c = vctx;
    double k2 = c->k * c->k, s2 = s * s;
    *f = pm_of_s(s, c->k) - c->nu;
    *df = (k2 - 1.0) * s2 / ((k2 + s2) * (1.0 + s2));
}

int sb_gas_prandtl_meyer_inverse_msg(double nu, double gamma, double *M, char *err, size_t errlen)
{
    double nu_max;
    int rc = nu_max_of(gamma, &nu_max, err, errlen);
    if (rc) return rc;
    if (!isfinite(nu) || !(nu >= 0.0 && nu < nu_max))
        return sb_fail(err, errlen, SB_ERR_DOMAIN,
                       "Prandtl-Meyer angle nu = %g deg is not allowed (allowed: 0 <= nu < nu_max "
                       "= %.6g deg for gamma = %g)",
                       nu * SB_DEG_PER_RAD, nu_max * SB_DEG_PER_RAD, gamma);
    if (nu == 0.0) {
        *M = 1.0;
        return SB_OK;
    }
    double k = sqrt((gamma + 1.0) / (gamma - 1.0)), k2 = k * k;
    pm_ctx c = {k, nu};
    /* Brackets: nu(s) <= (1 - 1/k^2) s^3 / 3 and nu_max - nu(s) < (k^2 - 1)/s for all s > 0. */
    double lo = cbrt(3.0 * nu / (1.0 - 1.0 / k2));
    double hi = (k2 - 1.0) / (nu_max - nu);
    if (lo > hi) lo = 0.0; /* cannot happen for exact arithmetic; keep a proper bracket */
    double s0 = nu < 0.5 * nu_max ? lo : hi;
    double s = newton_bracketed(pm_fdf, &c, lo, hi, s0, 1, PM_INVERSE_RTOL, 0.0, NEWTON_MAXIT);
    *M = sqrt(1.0 + s * s);
    return SB_OK;
}

int sb_gas_prandtl_meyer_inverse(double nu, double gamma, double *M)
{
    return sb_gas_prandtl_meyer_inverse_msg(nu, gamma, M, NULL, 0);
}

int sb_gas_mach_angle_msg(double M, double *mu, char *err, size_t errlen)
{
    int rc = check_mach(M, 1.0, "M", "Mach wave", err, errlen);
    if (rc) return rc;
    *mu = asin(1.0 / M);
    return SB_OK;
}

int sb_gas_mach_angle(double M, double *mu)
{
    return sb_gas_mach_angle_msg(M, mu, NULL, 0);
}
