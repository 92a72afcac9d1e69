/* aero_impl.h: the private model of the aerodynamic loads (the relative wind, the load
 * accumulator) and the functions the files of the loads share. Not installed: nothing outside
 * src/physics/ includes it.
 * Files: aero.c (the loads' context, sb_aero_loads, the inner face and the cavity, the mode
 * flags and events), faces.c (relative wind, face pressures, closed-form face loads), gap.c
 * (the gap flow: sb_gap_solve, sb_gap_pressure_at, the viscous limit, the start tests),
 * gap_moments.c (sb_gap_pressure_moments: the loads' integrals of the gap pressure),
 * train_table.c (the attached train tabulated over (M1, alpha)).
 * Depends on aero.h, geometry.h, design.h. */
#ifndef SB_PHYSICS_AERO_IMPL_H
#define SB_PHYSICS_AERO_IMPL_H

#include "sabot/aero.h"
#include "sabot/gasdyn.h"
#include "sabot/units.h"

typedef struct wind {
    double w_xi, w_r; /* unit vector of the air's motion relative to the petal, section axes;
                         the angle to the petal axis is atan2(w_r, w_xi) */
    double M;         /* relative Mach number */
} wind;

/* What the loads, the event functions and the classifier need of a pose, each computed once:
 * the sine and cosine of its pitch, the relative wind and the gap heights at the inner face's
 * front end and at the heel. */
typedef struct pose_view {
    double st, ct;
    wind w;
    double h_in, h_e;
} pose_view;

typedef struct acc {
    double F_xi, F_r, M; /* section axes (xi rearward, r outward), moment nose-up about CG */
} acc;

/* The smooth step S(x) = 3x^2 - 2x^3 clamped to [0, 1] (docs/model.md s5: every blend of the
 * loads between two models): 0 for x <= 0, 1 for x >= 1, with zero slope at both ends. */
static inline double sb_smoothstep(double x)
{
    if (!(x > 0.0)) return 0.0;
    if (x >= 1.0) return 1.0;
    return x * x * (3.0 - 2.0 * x);
}

/* ---- faces.c ---- */

/* The relative wind at the CG of pose s (st, ct: sine and cosine of its pitch). */
void sbi_faces_relative_wind(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, wind *w);
/* The relative wind at the point of body coordinates (xb, zb) from the CG (xb forward, zb
 * outward): the CG's wind less the point's rotation q x r (pitch damping). */
void sbi_faces_wind_at(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, double xb,
                       double zb, wind *w);
/* A revolved straight face whose local incidence across the sector is sin(delta(phi)) = a +
 * b cos(phi) (a = -n_xi w_xi, b = -n_r w_r): the exposed law's gauge pressure integrated over
 * phi in [-zeta, zeta], *A0 = int p_g dphi and *A1 = int p_g cos(phi) dphi (4-point
 * Gauss-Legendre on the windward and leeward parts, split at the zero of sin delta). */
void sbi_faces_exposed_azimuthal(const sb_aero_ctx *c, double M, double a, double b, double *A0,
                                 double *A1);
/* Pitot pressure behind a normal shock at M (isentropic stagnation when subsonic). */
double sbi_faces_stagnation_pressure(double M, double gamma, double p);
/* Pressure on the chamber faces in wind w. */
double sbi_faces_chamber_pressure(const sb_aero_ctx *c, const wind *w);
/* Prandtl-Meyer expansion from (M, p) through a turn of dnu; vacuum beyond nu_max. */
double sbi_faces_expansion_pressure(double M, double p, double gamma, double dnu);
/* Exposed face at inclination delta to a wind of Mach M, given as sin(delta). */
double sbi_faces_exposed_pressure(const sb_aero_ctx *c, double M, double sin_delta);
/* Straight segment (xi1,r1)-(xi2,r2), outward normal (n_xi, n_r), uniform gauge pressure pg,
 * revolved over the sector: added to a. */
void sbi_faces_seg_uniform(const sb_petal *pt, double xi1, double r1, double xi2, double r2,
                           double n_xi, double n_r, double pg, acc *a);
/* Surface element at (xi, r) with normal*ds = (nds_xi, nds_r), gauge pg: added to a. */
void sbi_faces_elem(const sb_petal *pt, double xi, double r, double nds_xi, double nds_r, double pg,
                    acc *a);

/* ---- train_table.c ---- */

/* Points a node of the train table holds (k = 1 the inlet .. TT_POINTS), the values of each
 * point, and the guard: a point is interpolated only if every shock before it, at every node of
 * its stencil, has a margin theta_max(M) - alpha of at least TT_GUARD (rad). */
#define TT_POINTS 400
enum { TT_XI, TT_PR, TT_M, TT_MG, TT_VALUES }; /* x tan(alpha) / h_in, p / p_1, M, margin (rad) */
#define TT_GUARD (4.0 * SB_PI / 180.0)
/* A train's interpolation: the 16 nodes about (M1, alpha) with their bicubic weights, and the
 * last point k = n_ok that may be interpolated (n_ok < 3: the table does not serve). Every
 * point before n_ok has a margin of at least TT_GUARD at all 16 nodes, so it is regular; point
 * n_ok may not be. */
typedef struct train_interp {
    const double *node[16];
    double w[16];
    int n_ok;
} train_interp;
/* Prepares ti for the train at (M1, alpha, gamma) from table t (NULL: the default table,
 * sb_train_table_default), building the nodes it needs; returns n_ok (0 outside the table: M1
 * in [1.525, 9.95), alpha in [0.202, 43.4] deg; and 0 when out of memory). */
int sbi_train_table_lookup(sb_train_table *t, double M1, double alpha, double gamma,
                           train_interp *ti);
/* Point k's position and pressure (2 <= k <= ti->n_ok): *xi (TT_XI) and *pr (TT_PR), the 16
 * nodes' values weighed. */
static inline void train_table_xp(const train_interp *ti, int k, double *xi, double *pr)
{
    size_t at = (size_t)(k - 2) * TT_VALUES;
    double a[2] = {0.0, 0.0};
    for (int q = 0; q < 16; q++) {
        const double *nv = ti->node[q] + at, w = ti->w[q];
        for (int j = 0; j < 2; j++)
            a[j] += w * nv[j];
    }
    *xi = a[0];
    *pr = a[1];
}
/* Value what (TT_XI .. TT_MG) of point k. */
static inline double train_table_value(const train_interp *ti, int k, int what)
{
    size_t at = (size_t)(k - 2) * TT_VALUES + (size_t)what;
    double a = 0.0;
    for (int q = 0; q < 16; q++)
        a += ti->w[q] * ti->node[q][at];
    return a;
}

/* ---- gap.c ---- */

/* The regimes decided before any shock of the train is solved: fills g and returns 1;
 * otherwise fills the common fields of g and returns 0 (the attached train follows). */
int sbi_gap_regime_before_train(const sb_gap_in *in, sb_gap_flow *g);
/* The attached train's start: the turn alpha and its first two shocks (at M1 from the face's
 * front end, then from the projectile), each with whether it is regular (alpha <= theta_max by
 * tangents); the loads' train reuses them. */
typedef struct gap_train_start {
    sb_gas_turn turn;
    sb_oblique_weak o1, o2; /* solved only when the table does not serve (ti.n_ok < 3) */
    int ok1, ok2;
    train_interp ti; /* the train table's interpolation (in->train_table) */
} gap_train_start;
/* Cell-count test of the attached train: sets g->x_cap and st; 1 when beyond the cap
 * (quasi-1-D). */
int sbi_gap_train_beyond_cap(const sb_gap_in *in, sb_gap_flow *g, gap_train_start *st);
/* The cell-cap test's shortcut for the event function, which needs only its sign away from its
 * root: 1 when a lower bound of x_cap (the cap times the first shock's footprint at beta_max,
 * an atan2 and a tan instead of two oblique shocks) already reaches the face end, and then
 * g->x_cap is that bound; 0 otherwise (sbi_gap_train_beyond_cap decides, as for the loads). Where
 * it answers 1 the loads' test answers "within the cap" too. */
int sbi_gap_train_surely_within_cap(const sb_gap_in *in, sb_gap_flow *g);
/* Self-starting contraction h_e/h_in of a sealed gap at inlet Mach M1. */
double sbi_gap_kantrowitz_ratio(double M1, double gamma);
/* Sealed gap: mass-flow margin of a started inlet (negative: it unstarts). */
double sbi_gap_massflow_margin(const sb_gap_flow *g, double gamma);

#endif
