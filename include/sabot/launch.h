/* launch.h: the launch-load check of a petal (docs/model.md section 14, the model contract's
 * section 11): a static, one-dimensional model of the petal in the bore at the instant of peak
 * base pressure, giving the setback acceleration, the shear in the grooves that carry the drive
 * into the dart, the axial force and stress along the petal, and their margins against yield.
 * Depends on geometry.h (a built sb_petal: its outline, cavity and mass properties).
 *
 * Symbols (SI): p_b peak base pressure, m_d dart mass, n petals, m_petal = p->mp.mass,
 * zeta = p->zeta, r_p = p->r_p, R_b the bore radius (the outline's largest radius).
 *   setback             a = p_b pi R_b^2 / (m_d + n m_petal)
 *   rear-face load      F_rear = p_b A_rear,  A_rear = zeta (R_b^2 - r_p^2)
 *   groove traction     t l_g = F_rear - m_petal a   (uniform per unit length over l_g)
 *   groove shear        tau = t / (2 zeta r_p f_e)
 *   axial force         N(xi) = F_rear - a m_behind(xi) - t l_g,behind(xi)  (> 0: compression)
 *   axial stress        sigma(xi) = N(xi) / A(xi)
 *   groove_shear_margin = sigma_y / (sqrt(3) SF |tau|) - 1
 *   wall_stress_margin  = sigma_y / (SF max |sigma|) - 1, max over xi <= L - l_intro
 *   strength_margin     = the smaller of the two (>= 0: the petal holds)
 * with xi rearward from the leading edge (rear face at L = p->xi_heel), m_behind(xi) and
 * l_g,behind(xi) the mass and the groove length aft of xi, A(xi) the petal's cross-section at
 * xi (the sector zeta (r_2^2 - r_1^2) of each radial extent [r_1, r_2] of the outline there,
 * less the cavity, plus the web under a ring at its fraction). The mass behind a station is the
 * same section integrated at p->mp.density, the density that gives p->mp.mass: a mass set
 * directly (mass.petal_mass_kg, mass.explicit.mass_kg) is a uniform density scale, so
 * m_behind(front) = m_petal. Not modelled: hoop and bending stress, dynamic amplification, the
 * obturator, balloting, confinement by the bore; the margins rank designs and set a consistent
 * floor, they do not certify one. No state outside the caller's structs: re-entrant.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_LAUNCH_H
#define SB_LAUNCH_H

#include <stddef.h>

#include "export.h"
#include "geometry.h"
#include "units.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Stations of the profile in sb_launch_out: uniform from the leading edge (0) to the rear face
 * (L), both included. */
#define SB_LAUNCH_NSTATIONS 201

/* Defaults of sb_launch_defaults (stated assumptions). */
#define SB_LAUNCH_ENGAGEMENT_DEFAULT 0.5 /* fraction of the arc 2 zeta r_p whose teeth shear */
#define SB_LAUNCH_SAFETY_DEFAULT 1.0     /* margins against yield itself */

/* What the check takes. The keys in brackets are the design-file keys (a `launch:` section,
 * design.h's sb_launch_design; sb_launch_from_design fills this from it); messages name them
 * and give values in their units. */
typedef struct sb_launch_in {
    double p_b;     /* Pa, peak base pressure [launch.base_pressure_MPa]; > 0, required */
    double m_d;     /* kg, the dart's mass [launch.dart_mass_kg]; > 0, required */
    int n;          /* petals [launch.petals]; >= 1 and n x sector <= 360 deg */
    double sigma_y; /* Pa, the petal material's yield strength [launch.yield_strength_MPa]; > 0,
                       required */
    double SF;      /* required safety factor [launch.safety_factor]; >= 1 */
    double xi_g0;   /* m, front end of the grooves [launch.groove_start_mm] */
    double xi_g1;   /* m, rear end of the grooves [launch.groove_end_mm]; the grooves lie on the
                       inner face: p->xi_w0 <= xi_g0 < xi_g1 <= p->xi_heel; the part of
                       [xi_g0, xi_g1] under the cavity has no groove contact and is not counted */
    double f_e;     /* groove engagement factor [launch.engagement_factor]; in (0, 1] */
    double l_intro; /* m, the rear face's load-introduction length [launch.load_introduction_mm]:
                       the wall check skips xi > L - l_intro; 0 <= l_intro < L */
} sb_launch_in;

/* The check that governs strength_margin. */
typedef enum {
    SB_LAUNCH_GROOVE_SHEAR = 0, /* groove_shear_margin */
    SB_LAUNCH_WALL_STRESS = 1   /* wall_stress_margin */
} sb_launch_governing;

/* What the check gives. SI; positions are xi in the section's frame (m, rearward from the
 * leading edge). Everything is a value: no memory to free. */
typedef struct sb_launch_out {
    /* the launch package */
    double a;       /* m/s^2, setback acceleration */
    double a_g;     /* the same in g (SB_STANDARD_GRAVITY) */
    double m_petal; /* kg, p->mp.mass */
    double R_b;     /* m, the bore radius: the outline's largest radius */
    double A_rear;  /* m^2, rear-face area zeta (R_b^2 - r_p^2) */
    double F_rear;  /* N, p_b A_rear */
    /* grooves */
    double l_g;                 /* m, groove length (the extent less the cavity) */
    double t;                   /* N/m, groove traction per unit length (> 0: drives the dart) */
    double tau;                 /* Pa, groove shear t / (2 zeta r_p f_e), signed as t */
    double groove_shear_margin; /* sigma_y / (sqrt(3) SF |tau|) - 1 (+inf when tau = 0) */
    /* wall */
    double l_intro;            /* m, the load-introduction length used */
    double xi_check_end;       /* m, L - l_intro: the wall check covers [front, xi_check_end] */
    double sigma_max;          /* Pa, the largest |sigma| there */
    double xi_wall;            /* m, where it is */
    double wall_stress_margin; /* sigma_y / (SF sigma_max) - 1 (+inf when sigma_max = 0) */
    /* the two together */
    double strength_margin;        /* min(groove_shear_margin, wall_stress_margin) */
    sb_launch_governing governing; /* which one (groove shear on a tie) */
    double xi_governing;           /* m: xi_wall, or for groove shear (uniform over the
                                      grooves) their front end xi_g0 */
    /* checks of the integration */
    double web_fraction;     /* the web's fraction the section counted (0: no web) */
    double m_behind_front;   /* kg, the integrated mass aft of the leading edge (= m_petal) */
    double residual_petal;   /* N(front) / F_rear: the petal's equilibrium, ~1e-16 */
    double residual_package; /* (n t l_g + p_b pi r_p^2 - m_d a) / (p_b pi R_b^2): the launch
                                package's, 0 to rounding when the n petals fill the bore */
    /* the profile at SB_LAUNCH_NSTATIONS uniform stations, leading edge first */
    double xi[SB_LAUNCH_NSTATIONS];        /* m */
    double area[SB_LAUNCH_NSTATIONS];      /* m^2, A(xi) (the smaller side at a step) */
    double m_behind[SB_LAUNCH_NSTATIONS];  /* kg */
    double lg_behind[SB_LAUNCH_NSTATIONS]; /* m, groove length aft of xi */
    double N[SB_LAUNCH_NSTATIONS];         /* N, axial force, > 0 compressive */
    double sigma[SB_LAUNCH_NSTATIONS];     /* Pa, N / A: the larger at a step of A */
} sb_launch_out;

/* Fills in with the defaults p gives: n = round(2 pi / sector) (pi / p->zeta), the grooves over
 * the whole inner face from the scoop's foot to the heel (xi_g0 = p->xi_w0, xi_g1 = p->xi_heel;
 * the check leaves out the cavity), f_e = SB_LAUNCH_ENGAGEMENT_DEFAULT, SF =
 * SB_LAUNCH_SAFETY_DEFAULT, l_intro = one local wall thickness at the rear face (the section's
 * radial extent just ahead of it, less the cavity's depth there: R_b - r_p for the shipped
 * designs). p_b, m_d and sigma_y have no default: they are set to 0 (not set), which
 * sb_launch_check refuses. p must have been built by sb_petal_build. */
SB_API void sb_launch_defaults(const sb_petal *p, sb_launch_in *in);

/* The launch-load check of petal p (built by sb_petal_build) under in; fills out. SB_OK, or
 * SB_ERR_INPUT with one located line, the first field in the order of sb_launch_in:
 *   "launch.base_pressure_MPa = -1: out of range (allowed: > 0)"
 *   "launch.dart_mass_kg: not set (allowed: > 0)"
 *   "launch.groove_end_mm = 50: off the inner face (allowed: 22 to 45)"
 * (values in the keys' units), or "petal: ..." for a petal that was not built. The wall check's
 * maximum is searched over the profile's stations, the section's breakpoints (vertices, the
 * web's end, the cavity and the grooves' ends, xi_check_end) and refined by golden-section
 * search between the neighbours of the largest one. The integrals are exact up to rounding:
 * the polygon's sections are quadratic between vertices (3-point Gauss-Legendre), the cavity's
 * and the web's volumes are in closed form. out may be written on failure. */
SB_API int sb_launch_check(const sb_petal *p, const sb_launch_in *in, sb_launch_out *out, char *err,
                           size_t errlen);

/* The dart's default (shared with the discard's dart, robust.h's sb_dart_resolve): a solid
 * cylinder of the projectile radius r_p, length SB_DART_LD_DEFAULT x 2 r_p, of tungsten heavy
 * alloy (SB_DART_DENSITY_DEFAULT): 216 mm and 0.191 kg for r_p = 4 mm. Fins and tip are not
 * counted. */
#define SB_DART_LD_DEFAULT 27.0
#define SB_DART_DENSITY_DEFAULT 17600.0 /* kg/m^3 */

/* The mass of the default dart of projectile radius r_p (m), kg: the same double as
 * sb_dart_resolve's for a dart with neither mass nor length given. */
SB_API double sb_dart_default_mass(double r_p);

/* The check's inputs of design d (its launch section, design.h) on its built petal p:
 * sb_launch_defaults(p), then every field the section sets; `auto` (SB_AUTO) and petals 0
 * keep the default, launch.dart_mass_kg auto is sb_dart_default_mass(r_p). d->launch.has_launch
 * is not looked at: the caller asks only for a design that has the section. */
SB_API void sb_launch_from_design(const sb_design *d, const sb_petal *p, sb_launch_in *in);

/* The input checks of sb_launch_check alone (the petal and every field of in), with its
 * messages: what a design's check (sb_design_validate) reports at the launch keys. SB_OK or
 * SB_ERR_INPUT. */
SB_API int sb_launch_validate(const sb_petal *p, const sb_launch_in *in, char *err, size_t errlen);

/* "groove_shear" or "wall_stress" (the names of the metrics' tables), "unknown" else. */
SB_API const char *sb_launch_governing_name(sb_launch_governing g);

#ifdef __cplusplus
}
#endif

#endif
