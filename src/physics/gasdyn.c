/* gasdyn.c: gas dynamics of a calorically perfect gas (see gasdyn.h): isentropic flow and the
 * area-Mach relation, normal and oblique shocks, maximum and sonic deflection, Prandtl-Meyer
 * expansion. Relations in the NACA Report 1135 forms.
 * Depends on sabot/status.h and libm only. No state: every function is re-entrant. */
#include "sabot/gasdyn.h"
#include "sabot/units.h"

#include <math.h>
#include <stddef.h>

/* Iterative solvers: safeguarded Newton, at most this many steps (bisection guarantees the
 * bracket shrinks, so the cap is never reached on a proper bracket). */
#define NEWTON_MAXIT 100
/* Area-Mach inverse: stop when |d ln M| < this. */
#define AREA_MACH_TOL 1e-14
/* Prandtl-Meyer inverse: stop when the relative step in sqrt(M^2 - 1) is below this. */
#define PM_INVERSE_RTOL 1e-14
/* Oblique-shock polishing: stop when |d beta| (rad) is below this. */
#define OBLIQUE_BETA_TOL 1e-14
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
    out->p_p0 = pow(D, -g / (g - 1.0));
    out->rho_rho0 = pow(D, -1.0 / (g - 1.0));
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

/* Rankine-Hugoniot ratios for a normal Mach number squared m2 >= 1. */
/* Rankine-Hugoniot ratios; the total-pressure ratios (two transcendental calls) only with
 * total != 0 (they are then NAN). */
static void normal_ratios_of(double m2, double g, int total, sb_normal_shock *o)
{
    if (m2 < 1.0) m2 = 1.0; /* rounding of M1 sin(beta) at a Mach wave */
    double p = 1.0 + 2.0 * g / (g + 1.0) * (m2 - 1.0);
    double r = (g + 1.0) * m2 / (2.0 + (g - 1.0) * m2);
    o->p2_p1 = p;
    o->rho2_rho1 = r;
    o->T2_T1 = p / r;
    o->M2 = sqrt((2.0 + (g - 1.0) * m2) / (2.0 * g * m2 - (g - 1.0)));
    if (!total) {
        o->p02_p01 = o->p02_p1 = NAN;
        return;
    }
    /* total-pressure ratio: (rho2/rho1)^(g/(g-1)) (p1/p2)^(1/(g-1)), as one exponential (the two
     * powers over- and underflow separately for gamma near 1) */
    o->p02_p01 = exp((g * log(r) - log(p)) / (g - 1.0));
    /* Rayleigh pitot formula: p02/p1 = [(g+1)^2 M^2 / (4 g M^2 - 2(g-1))]^(g/(g-1)) p2/p1 */
    o->p02_p1 =
        pow((g + 1.0) * (g + 1.0) * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0)), g / (g - 1.0)) * p;
}

static void normal_ratios(double m2, double g, sb_normal_shock *o)
{
    normal_ratios_of(m2, g, 1, o);
}

int sb_gas_normal_shock_msg(double M1, double gamma, sb_normal_shock *out, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    sb_normal_shock o;
    normal_ratios(M1 * M1, gamma, &o);
    if (!isfinite(o.p2_p1) || !isfinite(o.p02_p1))
        return sb_fail(
            err, errlen, SB_ERR_DOMAIN,
            "normal-shock ratios overflow at M1 = %g, gamma = %g (allowed: a representable M1)", M1,
            gamma);
    *out = o;
    return SB_OK;
}

int sb_gas_normal_shock(double M1, double gamma, sb_normal_shock *out)
{
    return sb_gas_normal_shock_msg(M1, gamma, out, NULL, 0);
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

/* Closed-form maximum deflection (NACA 1135). */
static void theta_max_of(double M, double g, double *theta_max, double *beta_max)
{
    /* sin^2 beta_max = [(g+1)M^2 - 4 + sqrt((g+1)((g+1)M^4 + 8(g-1)M^2 + 16))] / (4 g M^2),
     * divided through by M^2 */
    double im2 = 1.0 / (M * M);
    double s2 = ((g + 1.0) - 4.0 * im2 +
                 sqrt((g + 1.0) * ((g + 1.0) + 8.0 * (g - 1.0) * im2 + 16.0 * im2 * im2))) /
                (4.0 * g);
    if (s2 > 1.0) s2 = 1.0;
    double b = asin(sqrt(s2));
    *beta_max = b;
    *theta_max = deflection(M, b, g);
}

typedef struct obl_ctx {
    double im2, g, tan_theta; /* im2 = 1 / M^2 */
} obl_ctx;

/* f(beta) = [2 cot beta (M^2 sin^2 beta - 1) - tan theta (M^2 (g + cos 2 beta) + 2)] / M^2, zero
 * on the theta-beta-M relation; f' = 2 (cos 2 beta + csc^2 beta / M^2) + 2 tan theta sin 2 beta. */
static void obl_fdf(double beta, const void *vctx, double *f, double *df)
{
    const obl_ctx *c = vctx;
    double s = sin(beta), co = cos(beta);
    double c2b = (co - s) * (co + s), s2b = 2.0 * s * co;
    *f = 2.0 * co / s * (s * s - c->im2) - c->tan_theta * (c->g + c2b + 2.0 * c->im2);
    *df = 2.0 * (c2b + c->im2 / (s * s)) + 2.0 * c->tan_theta * s2b;
}

/* Weak and strong roots x = sin^2 beta of the theta-beta-M cubic
 * x^3 + b x^2 + c x + d = 0, with
 * b = -(M^2 + 2)/M^2 - g sin^2 theta, c = (2M^2 + 1)/M^4 + ((g+1)^2/4 + (g-1)/M^2) sin^2 theta,
 * d = -cos^2 theta / M^4; of its three real roots the smallest is the spurious one (entropy
 * decrease), the middle one the weak shock and the largest the strong shock. */
static void oblique_cubic(double M, double theta, double g, double *x_weak, double *x_strong)
{
    double im2 = 1.0 / (M * M);
    double st = sin(theta), ct = cos(theta);
    double s2 = st * st;
    double b = -(1.0 + 2.0 * im2) - g * s2;
    double c = (2.0 + im2) * im2 + (0.25 * (g + 1.0) * (g + 1.0) + (g - 1.0) * im2) * s2;
    double d = -ct * ct * im2 * im2;
    /* depressed cubic y^3 + p y + q = 0, x = y - b/3; three real roots when p < 0 */
    double p = c - b * b / 3.0;
    double q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
    if (!(p < 0.0)) { /* triple root (M1 -> 1) */
        *x_weak = *x_strong = -b / 3.0;
        return;
    }
    double r = 2.0 * sqrt(-p / 3.0);
    double arg = 1.5 * q / p * sqrt(-3.0 / p);
    if (arg > 1.0) arg = 1.0; /* rounding at the double root theta = theta_max */
    if (arg < -1.0) arg = -1.0;
    double phi = acos(arg) / 3.0;
    *x_strong = r * cos(phi) - b / 3.0;
    *x_weak = r * cos(phi - 2.0 * SB_PI / 3.0) - b / 3.0;
}

static double asin_sqrt(double x)
{
    if (x < 0.0) x = 0.0;
    if (x > 1.0) x = 1.0;
    return asin(sqrt(x));
}

static int oblique_shock(double M1, double theta, double gamma, int strong, int total,
                         sb_oblique_shock *out, char *err, size_t errlen)
{
    int rc = check_gamma(gamma, err, errlen);
    if (rc) return rc;
    if ((rc = check_mach(M1, 1.0, "M1", "shock wave", err, errlen))) return rc;
    double g = gamma;
    double theta_max, beta_max;
    theta_max_of(M1, g, &theta_max, &beta_max);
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
    double mu = asin(1.0 / M1);
    double beta;
    if (theta == 0.0) {
        beta = strong ? 0.5 * SB_PI : mu; /* normal shock, or the Mach wave */
    } else if (theta == theta_max) {
        beta = beta_max;
    } else {
        double x_weak, x_strong;
        oblique_cubic(M1, theta, g, &x_weak, &x_strong);
        beta = asin_sqrt(strong ? x_strong : x_weak);
        obl_ctx c = {1.0 / (M1 * M1), g, tan(theta)};
        double f_max, df_max;
        obl_fdf(beta_max, &c, &f_max, &df_max);
        if (!(f_max > 0.0)) /* theta within rounding of theta_max: the branches meet */
            beta = beta_max;
        else if (strong)
            beta = newton_bracketed(obl_fdf, &c, beta_max, 0.5 * SB_PI, beta, 0, 0.0,
                                    OBLIQUE_BETA_TOL, OBLIQUE_MAXIT);
        else
            beta = newton_bracketed(obl_fdf, &c, mu, beta_max, beta, 1, 0.0, OBLIQUE_BETA_TOL,
                                    OBLIQUE_MAXIT);
    }
    double Mn1 = M1 * sin(beta);
    sb_normal_shock ns;
    normal_ratios_of(Mn1 * Mn1, g, total, &ns);
    if (!isfinite(ns.p2_p1))
        return sb_fail(
            err, errlen, SB_ERR_DOMAIN,
            "oblique-shock ratios overflow at M1 = %g, gamma = %g (allowed: a representable M1)",
            M1, g);
    out->beta = beta;
    out->p2_p1 = ns.p2_p1;
    out->rho2_rho1 = ns.rho2_rho1;
    out->T2_T1 = ns.T2_T1;
    out->p02_p01 = ns.p02_p01;
    out->M2 = ns.M2 / sin(beta - theta);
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
    double t, b;
    theta_max_of(M1, gamma, &t, &b);
    *theta_max = t;
    *beta_at_max = b;
    return SB_OK;
}

int sb_gas_theta_max(double M1, double gamma, double *theta_max, double *beta_at_max)
{
    return sb_gas_theta_max_msg(M1, gamma, theta_max, beta_at_max, NULL, 0);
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
