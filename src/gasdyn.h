/* gasdyn.h: one-dimensional gas dynamics of a calorically perfect gas (NACA Report 1135 forms).
 * Depends on sb_status.h only. All angles in radians; gamma > 1 is a parameter (1.4 for air).
 * Every function returns SB_OK or SB_ERR_DOMAIN (never a NaN) and writes its outputs only on
 * success. Accuracy: closed forms to machine precision unless a function says otherwise. */
#ifndef SB_GASDYN_H
#define SB_GASDYN_H

#include "sb_status.h"

#define SB_GAMMA_AIR 1.4

typedef struct sb_isentropic {
    double p_p0, T_T0, rho_rho0, A_Astar;
} sb_isentropic;

typedef struct sb_normal_shock {
    double M2, p2_p1, rho2_rho1, T2_T1, p02_p01, p02_p1; /* p02_p1: Rayleigh pitot ratio */
} sb_normal_shock;

typedef struct sb_oblique_shock {
    double beta;     /* wave angle, rad */
    double p2_p1, rho2_rho1, T2_T1, p02_p01, M2;
    double theta_max; /* maximum deflection at this M1, rad */
} sb_oblique_shock;

/* Isentropic ratios at Mach M >= 0. */
int sb_gas_isentropic(double M, double gamma, sb_isentropic *out);
/* Inverse of the area-Mach relation A/A* = ratio >= 1 on the subsonic (supersonic = 0) or
 * supersonic (supersonic = 1) branch. Iterative (Newton on a bracketed interval), |dM| < 1e-13. */
int sb_gas_area_mach_inverse(double ratio, double gamma, int supersonic, double *M);
/* Mass-flow function A* / A at Mach M (0 <= M), i.e. 1 / (A/A*). */
int sb_gas_mass_flow_ratio(double M, double gamma, double *Astar_A);
/* Normal shock at upstream Mach M1 >= 1. */
int sb_gas_normal_shock(double M1, double gamma, sb_normal_shock *out);
/* Oblique shock at M1 > 1 and deflection 0 <= theta <= theta_max(M1); weak (strong = 0) or
 * strong (strong = 1) branch. Solved as the cubic of the theta-beta-M relation in sin^2(beta). */
int sb_gas_oblique_shock(double M1, double theta, double gamma, int strong, sb_oblique_shock *out);
/* Maximum deflection theta_max(M1) for M1 > 1 and the wave angle at which it occurs (closed form). */
int sb_gas_theta_max(double M1, double gamma, double *theta_max, double *beta_at_max);
/* Sonic deflection: the deflection at which M2 = 1 on the weak branch, and its wave angle. */
int sb_gas_theta_sonic(double M1, double gamma, double *theta_sonic, double *beta_sonic);
/* Prandtl-Meyer function nu(M), M >= 1, and its inverse for 0 <= nu < nu_max. */
int sb_gas_prandtl_meyer(double M, double gamma, double *nu);
int sb_gas_prandtl_meyer_inverse(double nu, double gamma, double *M);
/* Mach angle asin(1/M), M >= 1. */
int sb_gas_mach_angle(double M, double *mu);

#endif
