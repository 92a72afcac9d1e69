/* gasdyn.h: one-dimensional gas dynamics of a calorically perfect gas (NACA Report 1135 forms).
 * Depends on status.h only. All angles in radians; gamma > 1 is a parameter (1.4 for air).
 * Every function returns SB_OK or SB_ERR_DOMAIN (never a NaN) and writes its outputs only on
 * success. Accuracy: closed forms to machine precision unless a function says otherwise.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_GASDYN_H
#define SB_GASDYN_H

#include "status.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_GAMMA_AIR 1.4

typedef struct sb_isentropic {
    double p_p0, T_T0, rho_rho0, A_Astar;
} sb_isentropic;

typedef struct sb_normal_shock {
    double M2, p2_p1, rho2_rho1, T2_T1, p02_p01, p02_p1; /* p02_p1: Rayleigh pitot ratio */
} sb_normal_shock;

typedef struct sb_oblique_shock {
    double beta; /* wave angle, rad */
    double p2_p1, rho2_rho1, T2_T1, p02_p01, M2;
    double theta_max; /* maximum deflection at this M1, rad */
} sb_oblique_shock;

/* Isentropic ratios at Mach M >= 0 (A_Astar is +INFINITY at M = 0). */
SB_API int sb_gas_isentropic(double M, double gamma, sb_isentropic *out);
/* Inverse of the area-Mach relation A/A* = ratio >= 1 on the subsonic (supersonic = 0) or
 * supersonic (supersonic != 0) branch. Iterative (Newton in ln M on a bracketed interval): stops
 * when the step |d ln M| < 1e-14, so |dM| < 1e-13 for M < 10 (relative 1e-14 above). Near
 * ratio = 1 the problem is ill-conditioned (M - 1 ~ sqrt(ratio - 1)): error ~ 1e-8 at worst. */
SB_API int sb_gas_area_mach_inverse(double ratio, double gamma, int supersonic, double *M);
/* Mass-flow function A* / A at Mach M (0 <= M), i.e. 1 / (A/A*). */
SB_API int sb_gas_mass_flow_ratio(double M, double gamma, double *Astar_A);
/* Normal shock at upstream Mach M1 >= 1. */
SB_API int sb_gas_normal_shock(double M1, double gamma, sb_normal_shock *out);
/* The normal shock without its total-pressure ratios (p02_p01 and p02_p1 are NAN): the other
 * ratios bit for bit, no transcendental call but a sqrt. */
SB_API int sb_gas_normal_shock_static(double M1, double gamma, sb_normal_shock *out);
/* The pitot ratio p02/p1 alone (sb_gas_normal_shock's value bit for bit, one pow). */
SB_API int sb_gas_pitot_ratio(double M1, double gamma, double *p02_p1);
/* Oblique shock at M1 >= 1 and deflection 0 <= theta <= theta_max(M1); weak (strong = 0) or
 * strong (strong != 0) branch. Solved as the cubic of the theta-beta-M relation in x =
 * sin^2(beta) (NACA 1135 form; trigonometric closed form), then polished by bracketed Newton
 * steps on the cubic itself, written in u = x - 1/M1^2 (weak) or w = 1 - x (strong) so that it
 * keeps full precision where the cubic has a near-double root (theta -> 0, M1 -> 1): relative
 * step below 1e-15; every ratio follows from u and w algebraically (square roots, no other
 * transcendental call but one atan2 for beta). theta = 0 gives the Mach wave (weak, beta =
 * asin(1/M1)) or the normal shock (strong); at theta_max both give beta_max. */
SB_API int sb_gas_oblique_shock(double M1, double theta, double gamma, int strong,
                                sb_oblique_shock *out);
/* The weak-branch oblique shock without its total-pressure ratios (p02_p01 is NAN): the same
 * beta, p2_p1, rho2_rho1, T2_T1, M2 and theta_max bit for bit, two transcendental calls fewer.
 * For the reflection train, which needs static pressures only. */
SB_API int sb_gas_oblique_shock_static(double M1, double theta, double gamma,
                                       sb_oblique_shock *out);
/* Maximum deflection theta_max(M1) for M1 >= 1 and the wave angle at which it occurs (closed form:
 * sin^2 beta_max = [(g+1)M^2 - 4 + sqrt((g+1)((g+1)M^4 + 8(g-1)M^2 + 16))] / (4 g M^2)); one
 * atan2 for theta_max and one for beta_at_max, which may be NULL (then not computed). */
SB_API int sb_gas_theta_max(double M1, double gamma, double *theta_max, double *beta_at_max);
/* tan theta_max(M1), M1 >= 1, from the same closed form with no transcendental call (square
 * roots): for tests theta <= theta_max by tangents; and tan beta_max (may be NULL). No
 * message. */
SB_API int sb_gas_tan_theta_max(double M1, double gamma, double *tan_theta_max,
                                double *tan_beta_max);
/* A deflection prepared for many oblique shocks through it (a reflection train turns the flow
 * by the same angle at every shock): the angle, its sine, cosine and tangent. */
typedef struct sb_gas_turn {
    double theta, sin_t, cos_t, tan_t;
} sb_gas_turn;
SB_API void sb_gas_turn_init(double theta, sb_gas_turn *turn);

/* What a reflection train needs of a weak oblique shock: p2/p1, M2, tan(beta), tan(beta - theta),
 * and tan theta_max(M1) for its regularity test. */
typedef struct sb_oblique_weak {
    double p2_p1, M2, tan_beta, tan_beta_rel;
    double tan_theta_max; /* tan theta_max(M1): theta <= theta_max iff tan_t <= this */
} sb_oblique_weak;
/* The weak oblique shock at M1 >= 1 through the prepared turn: the solver of
 * sb_gas_oblique_shock_static, so p2_p1 and M2 are its values bit for bit, with the tangents
 * in place of beta, and without its theta_max check (no atan2 at all): the caller tests
 * theta <= theta_max(M1) itself, by tan_theta_max or sb_gas_theta_max; above it the shock at
 * beta_max (the limit of the weak branch) is returned. SB_ERR_DOMAIN for M1 < 1, gamma <= 1, a
 * negative angle or an overflow; no message. */
SB_API int sb_gas_oblique_weak_turn(double M1, double gamma, const sb_gas_turn *turn,
                                    sb_oblique_weak *out);
/* Sonic deflection: the deflection at which M2 = 1 on the weak branch, and its wave angle, M1 >= 1
 * (closed form: sin^2 beta_s = [(g+1)M^2 - (3-g) + sqrt((g+1)((g+1)M^4 - 2(3-g)M^2 + g + 9))]
 * / (4 g M^2)). */
SB_API int sb_gas_theta_sonic(double M1, double gamma, double *theta_sonic, double *beta_sonic);
/* Prandtl-Meyer function nu(M), M >= 1, and its inverse for 0 <= nu < nu_max (see
 * sb_gas_nu_max). The inverse is iterative (Newton on sqrt(M^2 - 1), bracketed): stops when the
 * relative step is below 1e-14; M is then accurate to ~1e-14 relative except as nu -> nu_max,
 * where dM/dnu grows like M^2. */
SB_API int sb_gas_prandtl_meyer(double M, double gamma, double *nu);
SB_API int sb_gas_prandtl_meyer_inverse(double nu, double gamma, double *M);
/* Mach angle asin(1/M), M >= 1. */
SB_API int sb_gas_mach_angle(double M, double *mu);

/* Limit of the Prandtl-Meyer function, nu_max = (pi/2)(sqrt((g+1)/(g-1)) - 1), rad. */
SB_API int sb_gas_nu_max(double gamma, double *nu_max);
/* Deflection theta of an oblique shock of wave angle asin(1/M1) <= beta <= pi/2 at M1 >= 1
 * (the explicit theta-beta-M relation). */
SB_API int sb_gas_oblique_deflection(double M1, double beta, double gamma, double *theta);

/* The same functions with a message: on failure, err (if not NULL, errlen > 0) receives one line
 * saying what is wrong and what is allowed, with angles in degrees. The plain forms above are
 * these with err = NULL, and format nothing. */
SB_API int sb_gas_isentropic_msg(double M, double gamma, sb_isentropic *out, char *err,
                                 size_t errlen);
SB_API int sb_gas_area_mach_inverse_msg(double ratio, double gamma, int supersonic, double *M,
                                        char *err, size_t errlen);
SB_API int sb_gas_mass_flow_ratio_msg(double M, double gamma, double *Astar_A, char *err,
                                      size_t errlen);
SB_API int sb_gas_normal_shock_msg(double M1, double gamma, sb_normal_shock *out, char *err,
                                   size_t errlen);
SB_API int sb_gas_oblique_shock_msg(double M1, double theta, double gamma, int strong,
                                    sb_oblique_shock *out, char *err, size_t errlen);
SB_API int sb_gas_theta_max_msg(double M1, double gamma, double *theta_max, double *beta_at_max,
                                char *err, size_t errlen);
SB_API int sb_gas_theta_sonic_msg(double M1, double gamma, double *theta_sonic, double *beta_sonic,
                                  char *err, size_t errlen);
SB_API int sb_gas_prandtl_meyer_msg(double M, double gamma, double *nu, char *err, size_t errlen);
SB_API int sb_gas_prandtl_meyer_inverse_msg(double nu, double gamma, double *M, char *err,
                                            size_t errlen);
SB_API int sb_gas_mach_angle_msg(double M, double *mu, char *err, size_t errlen);
SB_API int sb_gas_nu_max_msg(double gamma, double *nu_max, char *err, size_t errlen);
SB_API int sb_gas_oblique_deflection_msg(double M1, double beta, double gamma, double *theta,
                                         char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
