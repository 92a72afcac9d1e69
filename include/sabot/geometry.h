/* geometry.h: the petal's meridian section, its faces and its mass properties.
 * Depends on design.h. Section coordinates: xi rearward from the leading edge, r radial.
 * The section is one parametric family (docs/model.md section 3):
 *   A (0, r_s) -> B (0, R_b - h_ch) -> C (l_ch, R_b) -> D (L, R_b) -> E (L, r_p) heel
 *   -> F (xi_a, r_p) inner-face front end, xi_a = xi_ls + (r_s - r_p)/tan(delta_s)
 *   -> G (xi_ls, r_s) scoop top -> A along the vented ring underside.
 * With xi_ls = 0 the ring has no length and A-B is the conventional blunt leading-edge face
 * (a chamber face); with xi_ls > 0 A-B is the ring's front (an exposed face) and a web of
 * density fraction web_fraction fills (0..xi_ls) x (r_p..r_s). The vertex order is clockwise in
 * the (xi, r) plane, so a face from P1 to P2 has the outward normal (-(r2-r1), xi2-xi1)/length. */
#ifndef SB_GEOMETRY_H
#define SB_GEOMETRY_H

#include "design.h"

typedef enum {
    SB_FACE_CHAMBER = 0,  /* carries the chamber (stagnation) pressure while it faces the wind */
    SB_FACE_EXPOSED = 1,  /* pressure by its inclination to the relative wind */
    SB_FACE_WINDWARD = 2, /* the inner face over the gap: the shock-train model */
    SB_FACE_VENTED = 3,   /* p_inf (ring underside) */
    SB_FACE_CAVITY = 4 /* sinusoidal cavity: chamber pressure if pressurised, else gap pressure */
} sb_face_kind;

typedef struct sb_face {
    double xi1, r1, xi2, r2; /* end points (for the cavity: its two ends on the inner face) */
    double n_xi, n_r;        /* outward unit normal (straight faces) */
    sb_face_kind kind;
    const char *label; /* "front", "chamfer", "outer", "base", "inner", "scoop", ... */
} sb_face;

#define SB_MAX_FACES 16
#define SB_MAX_VERTS 16

/* Named points of the inner side that can touch the projectile. */
enum { SB_POINT_HEEL = 0, SB_POINT_FRONT = 1, SB_NPOINTS = 2 };

typedef struct sb_massprops {
    double mass;    /* kg */
    double xi_cg;   /* m, rearward of the leading edge */
    double r_cg;    /* m, radius of the CG (in the plane of symmetry) */
    double Iyy;     /* kg m^2 about the CG, pitch axis */
    double volume;  /* m^3 of solid (web counted at its fraction) */
    double density; /* kg/m^3 actually used (scaled when petal_mass is set) */
} sb_massprops;

typedef struct sb_petal {
    double zeta; /* half sector angle, rad */
    double r_p;  /* projectile radius */
    sb_face faces[SB_MAX_FACES];
    int nfaces;
    double vxi[SB_MAX_VERTS], vr[SB_MAX_VERTS]; /* section outline (clockwise), less the cavity */
    int nverts;
    /* inner face (windward): from xi_w0 (front end) to xi_heel at r_p */
    double xi_w0, xi_heel;
    /* contact points (section coordinates): heel E and the front of the inner side */
    double pt_xi[SB_NPOINTS], pt_r[SB_NPOINTS];
    /* cavity */
    int has_cavity, cav_pressurised;
    double xi_c, cav_l, cav_h;
    sb_massprops mp;
} sb_petal;

/* Builds the section from the design, checks it is a valid polygon and computes the mass
 * properties (exact polygon integration over the sector; the cavity integrated by composite
 * 8-point Gauss-Legendre on 32 panels, relative error < 1e-12), then applies petal_mass
 * scaling and explicit overrides. SB_ERR_INPUT with a message for a non-physical design.
 * Precedence: explicit mass properties (mass.has_explicit) win over petal_mass, which wins
 * over the density; mp.density is then the density that gives mp.mass with this volume.
 * Zero-length edges are dropped (xi_ls = 0: no ring underside; a full-height outer chamfer:
 * no front face). p needs no freeing; the face labels are string literals. */
int sb_petal_build(const sb_design *d, sb_petal *p, char *err, size_t errlen);

/* Mass properties of the section alone at a given density (for tests and reports): the
 * outline p->vxi/vr (clockwise, p->nverts), plus the web rectangle [web_xi1, web_xi2] x
 * [web_r1, web_r2] at density * web_fraction (when web_fraction > 0 and the rectangle is not
 * empty), less the cavity when p->has_cavity; sector half-angle p->zeta. No petal_mass or
 * explicit override. SB_OK, or SB_ERR_INPUT for density <= 0 or a volume <= 0 (for instance a
 * counter-clockwise outline). */
int sb_section_massprops(const sb_petal *p, double density, double web_fraction, double web_xi1,
                         double web_xi2, double web_r1, double web_r2, sb_massprops *mp);

/* Cavity depth d(xi) (0 outside the cavity). */
double sb_cavity_depth(const sb_petal *p, double xi);

#endif
