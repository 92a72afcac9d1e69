/* geometry.h: the petal's meridian section, its faces and its mass properties.
 * Depends on design.h. Section coordinates: xi rearward from the leading edge, r radial.
 * The section is one parametric family (docs/model.md section 3):
 *   A (0, r_s) -> B (0, R_b - h_ch) -> C (l_ch, R_b) -> D (L, R_b) -> E (L, r_p) heel
 *   -> F (xi_a, r_p) inner-face front end, xi_a = xi_ls + (r_s - r_p)/tan(delta_s)
 *   -> G (xi_ls, r_s) scoop top -> A along the vented ring underside.
 * With xi_ls = 0 the ring has no length and A-B is the conventional blunt leading-edge face
 * (a chamber face); with xi_ls > 0 A-B is the ring's front (an exposed face) and a web of
 * density fraction web_fraction fills (0..xi_ls) x (r_p..r_s). The vertex order is clockwise in
 * the (xi, r) plane, so a face from P1 to P2 has the outward normal (-(r2-r1), xi2-xi1)/length.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_GEOMETRY_H
#define SB_GEOMETRY_H

#include "design.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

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

/* ---- geometric margins: the one test of what can be built ----
 * Every relation between the fields that the section needs, as a continuous signed margin in
 * mm, each with the design key it belongs to: the one test of the design the physics layer
 * makes itself. sb_petal_build() refuses a design when one is
 * not met, sb_design_validate() reports the first one not met at its key's FILE:LINE:COL, and
 * the objective (objective.h) records them as constraint margins and calls a point infeasible
 * on the same test, so the three always agree. In check order (the design file's order of
 * the keys they depend on):
 *   name               value (mm)                    key (reported at)             met when
 *   bore_mm            R_b - r_p                     geometry.bore_radius_mm       > 0
 *   scoop_position_mm  xi_ls                         geometry.scoop.position_mm    >= 0
 *   scoop_radius_mm    r_s - r_p                     geometry.scoop.radius_mm      > 0
 *   scoop_top_mm       R_b - r_s                     geometry.scoop.radius_mm      > 0
 *   inner_face_mm      L - xi_a                      geometry.scoop.position_mm    > 0
 *   front_face_mm      R_b - r_s - h_ch (ring)       ring.chamfer_height_mm (ring) >= 0
 *                                                    (blunt: scoop.radius_mm)
 *   chamfer_length_mm  xi_ls - h_ch/tan(angle)       ring.chamfer_angle_deg        >= 0 (ring)
 *   cavity_front_mm    xi_c - xi_a                   cavity.start_mm               >= 0 (cavity)
 *   cavity_rear_mm     L - xi_c - l                  cavity.length_mm              >= 0 (cavity)
 *   cavity_wall_mm     R_b - r_p - h                 cavity.amplitude_mm           > 0 (cavity)
 * with xi_a = xi_ls + (r_s - r_p)/tan(delta_s), the scoop's foot. front_face_mm is the height
 * of the front face (a chamfer fits in the ring's height R_b - r_s); chamfer_length_mm says
 * the ring's chamfer, inner or outer, lies on the ring, ahead of the scoop. The chamfer
 * margins apply to leading_edge ring, the cavity margins when has_cavity is set (whatever the
 * amplitude). Comparisons allow tol = 1e-12 of the petal's size: ">= 0" is value >= -tol (a
 * full-height chamfer, R_b - r_s - h_ch = 0 within rounding, is met), "> 0" (a wall, a face,
 * a radius that must not vanish) is value > tol. A NaN margin is not met. */
typedef enum {
    SB_MARGIN_BORE = 0,
    SB_MARGIN_SCOOP_POSITION,
    SB_MARGIN_SCOOP_RADIUS,
    SB_MARGIN_SCOOP_TOP,
    SB_MARGIN_INNER_FACE,
    SB_MARGIN_FRONT_FACE,
    SB_MARGIN_CHAMFER_LENGTH,
    SB_MARGIN_CAVITY_FRONT,
    SB_MARGIN_CAVITY_REAR,
    SB_MARGIN_CAVITY_WALL,
    SB_NMARGINS
} sb_margin_id;

typedef struct sb_margin {
    const char *name;  /* "inner_face_mm" (the objective's constraint name) */
    const char *key;   /* the design key it is reported at */
    const char *after; /* the last design key, in file order, of those it depends on */
    double value;      /* mm, signed */
    int strict;        /* met only when value > tol (else value >= -tol) */
    int active;        /* applies to this design */
    int met;           /* 1 when met or not active */
} sb_margin;

typedef struct sb_margins {
    sb_margin m[SB_NMARGINS]; /* indexed by sb_margin_id */
    double tol;               /* mm, the slack of the comparisons */
    int first_unmet;          /* the first margin not met in check order, -1 when all are */
} sb_margins;

/* Computes every geometric margin of d. Arithmetic only (no section is built), defined for
 * any field values (a NaN field gives NaN margins, not met). Returns the number of margins
 * not met. */
SB_API int sb_petal_margins(const sb_design *d, sb_margins *ms);
/* What is wrong with margin id of d, for a message after "FIELD: " (the field is ms->m[id].key):
 * "the cavity is deeper than the wall: 9 mm >= bore_radius_mm - projectile_radius_mm = 8.5
 * (allowed: [0, 8.5))". Values in the file's units. */
SB_API void sb_margin_message(const sb_design *d, const sb_margins *ms, sb_margin_id id, char *buf,
                              size_t len);

/* Builds the section from the design, checks it is a valid polygon and computes the mass
 * properties (exact polygon integration over the sector; the cavity integrated by composite
 * 8-point Gauss-Legendre on 32 panels, relative error < 1e-12), then applies petal_mass
 * scaling and explicit overrides. SB_ERR_INPUT with "FIELD: message" (sb_margin_message) for
 * the first geometric margin not met (sb_petal_margins), or "geometry: the section has no
 * positive volume ..." (a zero sector, a density <= 0, a NaN). The fields' own ranges (a
 * length > 0, an angle in (0, 90), web_fraction in [0, 1], a known word...) are not tested
 * here: they are the design's key table's, which lives above this layer (design.h
 * sb_design_validate, which sb_run applies to every design); a design built in code should
 * pass it first. A field out of its range gives a section of no use, never a crash.
 * Precedence: explicit mass properties (mass.has_explicit) win over petal_mass, which wins
 * over the density; mp.density is then the density that gives mp.mass with this volume.
 * Zero-length edges are dropped (xi_ls = 0: no ring underside; a full-height outer chamfer:
 * no front face). p needs no freeing; the face labels are string literals. */
SB_API int sb_petal_build(const sb_design *d, sb_petal *p, char *err, size_t errlen);

/* Mass properties of the section alone at a given density (for tests and reports): the
 * outline p->vxi/vr (clockwise, p->nverts), plus the web rectangle [web_xi1, web_xi2] x
 * [web_r1, web_r2] at density * web_fraction (when web_fraction > 0 and the rectangle is not
 * empty), less the cavity when p->has_cavity; sector half-angle p->zeta. No petal_mass or
 * explicit override. SB_OK, or SB_ERR_INPUT for density <= 0 or a volume <= 0 (for instance a
 * counter-clockwise outline). */
SB_API int sb_section_massprops(const sb_petal *p, double density, double web_fraction,
                                double web_xi1, double web_xi2, double web_r1, double web_r2,
                                sb_massprops *mp);

/* Cavity depth d(xi) (0 outside the cavity). */
SB_API double sb_cavity_depth(const sb_petal *p, double xi);

#ifdef __cplusplus
}
#endif

#endif
