/* aero.h: aerodynamic loads on a petal in a given pose and velocity (docs/model.md sections 5-7).
 * Depends on geometry.h, gasdyn.h, design.h. Loads are functions of the state and of the mode
 * flags (sb_aero_mode), which the integrator changes only at events; there is no hidden state,
 * so a solver may evaluate them at any point.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_AERO_H
#define SB_AERO_H

#include "design.h"
#include "geometry.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- The train table (docs/model.md section 6, "The train table") ----
 * The attached reflection train tabulated over (M1, alpha): nodes built on first use, each once
 * per table, up to 404 MB when every node is built (1,268 nodes, 0.5 MB, for one run of a
 * shipped design). A table is an object a caller creates, shares between threads (a node is
 * published by an atomic compare-and-exchange; no lock) and frees once no run uses it. Every
 * table gives the same results bit for bit: a node depends on its (M1, alpha) alone.
 * A run given none (sb_gap_in.table, sb_aero_ctx.train_table, sb_run_opts.train_table NULL)
 * uses the library's default table: one process-wide object, created on first use and kept
 * until sb_train_table_free_default() or the process's end. */
typedef struct sb_train_table sb_train_table;
/* A new empty table; NULL when out of memory. */
SB_API sb_train_table *sb_train_table_create(void);
/* Frees t and its nodes (NULL: nothing); no run may be using it. */
SB_API void sb_train_table_free(sb_train_table *t);
/* The default table, created on first use (thread-safe; NULL when out of memory). */
SB_API sb_train_table *sb_train_table_default(void);
/* Frees the default table (the next run that needs it creates a new one). No run may be using
 * it: call it when no other thread runs, e.g. at the end of a program or a library unload. */
SB_API void sb_train_table_free_default(void);
/* The nodes built in t so far and the bytes they hold (t NULL: the default table's, 0 before
 * it exists); either pointer may be NULL. */
SB_API void sb_train_table_stats(const sb_train_table *t, size_t *nodes, size_t *bytes);

/* Flow pattern in the gap under the petal (the windward face). */
typedef enum {
    SB_REGIME_OFF = 0,         /* windward model 'none': p_inf */
    SB_REGIME_NO_GAP,          /* seated: no gap at the front end */
    SB_REGIME_DIVERGING,       /* nose-down or parallel gap: p_inf (or expansion) */
    SB_REGIME_ATTACHED,        /* regular oblique-shock train to the heel or the closure point */
    SB_REGIME_MACH_REFLECTION, /* regular train ending in a Mach reflection on the face */
    SB_REGIME_QUASI1D,         /* cell count above the cap: quasi-1-D (isentropic) limit */
    SB_REGIME_DETACHED,        /* normal shock ahead of the gap: laterally vented, the normal-shock
                                  pressure to the heel; sealed, subsonic area-Mach flow */
    SB_REGIME_UNSTARTED,       /* sealed gap that cannot pass the captured mass flow */
    SB_REGIME_CLOSED,          /* closed gap: dead-end cavity (sealed) or normal-shock pressure */
    SB_REGIME_FAR_FIELD,       /* the gap model's weight is 0 (far from the projectile, or pitched
                                  beyond 85 deg): the inner face is an exposed face */
    SB_REGIME_BLOCKED,         /* converging gap thinner than half the viscous limit h_v: no
                                  supersonic core, the gap's pressure faded out to p_inf */
    SB_REGIME_COUNT
} sb_regime;

SB_API const char *sb_regime_name(sb_regime r);

/* Mode flags, frozen between events. (Neither the number of regular reflections nor detachment
 * is one: the Mach stem moves continuously with the pose, and a detached laterally vented gap is
 * the stem's limit at the front end, so neither is a discontinuity.) */
typedef struct sb_aero_mode {
    int started; /* sealed gap (gap_venting none): inlet started; 1 with lateral venting */
} sb_aero_mode;

/* The kinematic state the loads need, in the projectile frame F. */
typedef struct sb_pose {
    double x, z, theta; /* CG position (m) and pitch (rad) */
    double vx, vz;      /* CG velocity in F (m/s) */
    double q;           /* pitch rate (rad/s, nose-up): each face's wind is the one at its own
                           centroid (pitch damping); 0 gives the wind at the CG everywhere */
} sb_pose;

typedef struct sb_loads {
    double Fx, Fz;    /* N, in F (x forward, z outward), relative to p_inf */
    double My;        /* N m about the CG, positive nose-up */
    double M_rel;     /* relative Mach number */
    double theta_rel; /* rad, angle of the relative wind to the petal axis */
    double alpha;     /* rad, gap convergence angle */
    double h_in, h_e; /* m, gap heights at the inner face's front end and at the heel */
    sb_regime regime;
    int reflections;   /* regular reflections on the face */
    double x_mr;       /* m along the face from its front end to the Mach reflection (-1: none) */
    double F_windward; /* N, radial force of the windward face alone (in body z) */
    double gap_weight; /* chi: the gap model's weight on the inner face (1 near the dart) */
    double viscous_weight; /* beta(h_in): the gap pressure's viscous fade (0 below 0.5 h_v) */
    double chamber_weight; /* chi_c: the chamber rule's weight (1 while the scoop is closed) */
    double side_weight;    /* sigma: the side faces' exposure (0 while the petals are close) */
} sb_loads;

/* A straight face's constant data for its loads: under a unit uniform gauge pressure (unit:
 * F_xi, F_r, M), per unit of the azimuthal moments of its pressure A0 = int p_g dphi and A1 =
 * int p_g cos(phi) dphi (k0, k1: the exposed law at the local incidence across the sector),
 * its outward normal and its area centroid relative to the CG in body axes (xb forward, zb
 * outward; its wind with pitch damping). weight: a web face's fraction, else 1. */
typedef struct sb_aero_face {
    double unit[3], k0[3], k1[3];
    double n_xi, n_r, xb, zb, weight;
} sb_aero_face;

/* Chords of the cavity's sinusoid for its exposed load (far from the dart). */
#define SB_CAVITY_CHORDS 8

/* Everything the loads depend on that is constant during a run. */
typedef struct sb_aero_ctx {
    const sb_petal *petal;
    const sb_design *design;
    double gamma, p_inf, a_inf, V, rho_inf;
    double h_v; /* m, viscous limit of the gap (sb_gap_threshold) */
    /* The loads (F_xi, F_r, M) of each straight face and of the cavity under a unit uniform
     * gauge pressure, integrated once by sb_aero_ctx_init: a face under uniform pressure loads
     * p_g times these (face_unit[i] = face[i].unit). */
    double face_unit[SB_MAX_FACES][3];
    double cavity_unit[3];
    sb_aero_face face[SB_MAX_FACES];
    sb_aero_face cav_chord[SB_CAVITY_CHORDS]; /* the cavity as chords (has_cavity) */
    double cav_xb, cav_zb;                    /* the cavity's centroid (its wind) */
    sb_aero_face web[2]; /* a lift petal's web under the ring: front and foot (nweb) */
    int nweb;
    /* the two radial side faces (planes at phi = +-zeta): the section's area and its first
     * moment in xi (less the cavity), their centroid relative to the CG (body axes) */
    double side_A, side_Sxi, side_xb, side_zb;
    double inner_xb, inner_zb;   /* the inner face's midpoint: the gap's inlet wind */
    double L_w;                  /* m, inner face length */
    double h_m;                  /* m, the scoop mouth's height r_s - r_p (chamber exposure) */
    double thickness;            /* m, R_b - r_p: the side faces' shielding scale */
    sb_train_table *train_table; /* the train table of the loads (model.train_table); NULL (as
                                    sb_aero_ctx_init leaves it): the default table */
} sb_aero_ctx;

/* Viscous limit of the gap h_v (m): model.gap_threshold_mm when it is a number; for `auto` the
 * turbulent flat-plate boundary-layer thickness at the heel, h_v = 0.37 L Re_L^(-1/5) with
 * Re_L = rho_inf V L / mu_inf, L the petal length and mu_inf from Sutherland's law at T_inf
 * (mu = 1.716e-5 (T/273.15)^1.5 (273.15 + 110.4)/(T + 110.4) Pa s). 0.835 mm for the reference
 * petal (L = 45 mm) at Mach 3, sea level. */
SB_API double sb_gap_threshold(const sb_design *d);

SB_API int sb_aero_ctx_init(sb_aero_ctx *c, const sb_design *d, const sb_petal *p, char *err,
                            size_t errlen);

/* Loads at a pose with the given mode flags. Returns SB_OK or SB_ERR_SOLVER (non-finite). */
SB_API int sb_aero_loads(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m,
                         sb_loads *out);
/* The _sc forms of sb_aero_loads, sb_aero_classify and sb_aero_events take the sine and cosine
 * of the pose's pitch (st = sin theta, ct = cos theta) from a caller that has them already
 * (the trajectory kernel evaluates several functions of one pose): the same results bit for
 * bit, without the trigonometric calls. */
SB_API int sb_aero_loads_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                            const sb_aero_mode *m, sb_loads *out);

/* Gap heights of the pose: the inner face's front end and the heel, and a contact point's
 * radial clearance above the projectile surface. */
SB_API double sb_point_clearance(const sb_petal *p, const sb_pose *s, double xi, double r);
/* The same clearance with the pitch's sine and cosine given (st = sin theta, ct = cos theta), for
 * a caller that needs many points of one pose: the same value bit for bit. */
SB_API double sb_point_clearance_sc(const sb_petal *p, const sb_pose *s, double st, double ct,
                                    double xi, double r);

/* The windward pressure distribution along the inner face, exposed for tests and reports.
 * s is the distance from the face's front end (0 <= s <= Lw). */
#define SB_TRAIN_MAX 1024
typedef struct sb_gap_flow {
    sb_regime regime;
    int ncells;                  /* piecewise-constant cells (attached / Mach reflection) */
    double xb[SB_TRAIN_MAX + 2]; /* cell k spans [xb[k], xb[k+1]] */
    double pc[SB_TRAIN_MAX + 1]; /* absolute pressure of cell k, Pa */
    int continuous;              /* 1: pressure given by sb_gap_pressure_at (detached, quasi-1-D) */
    double M1, p1, alpha, h_in, h_e, Lw, x_end; /* x_end: face end or closure point */
    double p0;                                  /* total pressure of a subsonic distribution */
    double s_mr; /* quasi-1-D: start of the terminal normal-shock region */
    double p_mr; /* pressure after it */
    double x_mr; /* Mach reflection position (-1 none) */
    int reflections;
    double p0_exit; /* total pressure left at the end of the train */
    double x_cap;   /* how far the train reaches within the cell cap */
    double s_stem;  /* Mach stem's fraction s between its two reflection points (-1: none) */
} sb_gap_flow;

/* Inputs of the gap flow: the inlet flow, the channel's geometry and the frozen mode flags. */
typedef struct sb_gap_in {
    double M1, p1, gamma; /* inlet (relative-wind) Mach number and static pressure */
    double h_in, h_e, Lw; /* m: gap heights at the face's front end and heel, and the channel's
                             axial length (the face's length times cos theta); every station s of
                             the flow is axial, from the front end */
    sb_gap_venting venting;
    int started;     /* sealed gap: inlet started */
    int max_cells;   /* cell cap of the discrete train before the quasi-1-D limit */
    int skip_totals; /* 1: leave p0_exit unset (NAN), which only a sealed gap's mass flow needs;
                        0 (a zero-initialised input): computed */
    int train_table; /* 1: the attached train's points from the train table where it serves
                        (model.train_table); 0 (a zero-initialised input): every shock solved */
    sb_train_table *table; /* the table train_table uses; NULL: the default table */
} sb_gap_in;

/* Solves the gap flow. Converging attached train (docs/model.md, the gap under the petal): the
 * reflection points k = 1, 2, ... alternate face / projectile from the face's front end (k = 1);
 * with margins m_k = theta_max(M_k) - alpha of the flow arriving at each, the Mach stem of the
 * first irregular one (m_{n+1} < 0) stands at x_n + s (x_{n+1} - x_n), s = m_n / (m_n - m_{n+1}),
 * with the blended normal-shock pressure (1 - s) pN_n + s pN_{n+1} behind it: continuous through
 * a change of reflection count. Returns SB_OK. */
SB_API int sb_gap_solve(const sb_gap_in *in, sb_gap_flow *g);
SB_API double sb_gap_pressure_at(const sb_gap_flow *g, double gamma, double s);
/* The moments of the pressure relative to p_ref over the piece s1 <= s <= s2 of the face:
 * *G0 = int (p - p_ref) ds, *G1 = int (p - p_ref) s ds (p_ref = p_inf: the gauge moments the
 * loads need). Cells in closed form; the continuous distributions (detached, unstarted,
 * quasi-1-D) in Mach-number space: int p ds exactly (impulse function), int p s ds by
 * Gauss-Legendre in 1/M, to < 1e-7 relative (detached) for area ratios h_in/h_e from 1.01 to
 * 100 (tests/test_aero.c); an area-Mach inversion only at an end that is neither the inlet of
 * the quasi-1-D flow nor a sonic exit. */
SB_API void sb_gap_pressure_moments(const sb_gap_flow *g, double gamma, double p_ref, double s1,
                                    double s2, double *G0, double *G1);
/* Regular reflections possible in a train at inlet Mach M1 and deflection alpha (capped). */
SB_API int sb_train_regular_count(double M1, double alpha, double gamma, int cap);

/* The mode flags that hold at a pose (used at the start and after each event). prev may be
 * NULL; it carries the hysteresis of the sealed gap's started flag. */
SB_API void sb_aero_classify(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *prev,
                             sb_aero_mode *out);
SB_API void sb_aero_classify_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                                const sb_aero_mode *prev, sb_aero_mode *out);

/* Event functions of the flow (continuous in the state for fixed mode flags), scaled by the
 * petal length where they are lengths. Unused ones are held at 1. Only the switches that are
 * discontinuities of the loads are events: the sealed gap's (its opening and convergence, its
 * inlet's start and unstart) and the quasi-1-D cell cap; with h_v = 0 (the inviscid gap) the
 * opening of the gap too. */
enum {
    SB_AEV_GAP_OPEN = 0, /* h_in: the gap opens at the inner face's front end */
    SB_AEV_CONVERGENCE,  /* h_in - h_e: converging / diverging */
    SB_AEV_SEALED,       /* sealed gap: started -> min(mass-flow margin, detachment margin);
                            unstarted -> min(h_e - K h_in, detachment margin) (mode.started) */
    SB_AEV_CELL_CAP,     /* distance the capped train reaches minus the face end (quasi-1-D
                            below 0) */
    SB_AERO_NEVENTS
};
SB_API void sb_aero_events(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m,
                           double *g);
SB_API void sb_aero_events_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                              const sb_aero_mode *m, double *g);

#ifdef __cplusplus
}
#endif

#endif
