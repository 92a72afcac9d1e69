/* aero.h: aerodynamic loads on a petal in a given pose and velocity (MODEL.md sections 3-4).
 * Depends on geometry.h, gasdyn.h, design.h. Loads are functions of the state and of the mode
 * flags (sb_aero_mode), which the integrator changes only at events; there is no hidden state,
 * so a solver may evaluate them at any point. */
#ifndef SB_AERO_H
#define SB_AERO_H

#include "design.h"
#include "geometry.h"

/* Flow pattern in the gap under the petal (the windward face). */
typedef enum {
    SB_REGIME_OFF = 0,         /* windward model 'none': p_inf */
    SB_REGIME_NO_GAP,          /* seated: no gap at the front end */
    SB_REGIME_DIVERGING,       /* nose-down or parallel gap: p_inf (or expansion) */
    SB_REGIME_ATTACHED,        /* regular oblique-shock train to the heel or the closure point */
    SB_REGIME_MACH_REFLECTION, /* regular train ending in a Mach reflection on the face */
    SB_REGIME_QUASI1D,         /* cell count above the cap: quasi-1-D (isentropic) limit */
    SB_REGIME_DETACHED,        /* normal shock ahead of the gap, subsonic area-Mach flow */
    SB_REGIME_UNSTARTED,       /* sealed gap that cannot pass the captured mass flow */
    SB_REGIME_CLOSED,          /* closed gap: dead-end cavity (sealed) or normal-shock pressure */
    SB_REGIME_FACE_AWAY,       /* |theta| >= 90 deg: the inner face no longer faces the projectile;
                                  it is an exposed face */
    SB_REGIME_COUNT
} sb_regime;

const char *sb_regime_name(sb_regime r);

/* Mode flags, frozen between events. */
typedef struct sb_aero_mode {
    int started;   /* sealed gap (gap_venting none): inlet started */
    int n_regular; /* regular reflections allowed before a Mach reflection (-1: unset) */
    int detached;  /* alpha above theta_max(M_rel) */
} sb_aero_mode;

/* The kinematic state the loads need, in the projectile frame F. */
typedef struct sb_pose {
    double x, z, theta; /* CG position (m) and pitch (rad) */
    double vx, vz;      /* CG velocity in F (m/s) */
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
} sb_loads;

/* Everything the loads depend on that is constant during a run. */
typedef struct sb_aero_ctx {
    const sb_petal *petal;
    const sb_design *design;
    double gamma, p_inf, a_inf, V, rho_inf;
} sb_aero_ctx;

int sb_aero_ctx_init(sb_aero_ctx *c, const sb_design *d, const sb_petal *p, char *err,
                     size_t errlen);

/* Loads at a pose with the given mode flags. Returns SB_OK or SB_ERR_SOLVER (non-finite). */
int sb_aero_loads(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, sb_loads *out);

/* Gap heights of the pose: the inner face's front end and the heel, and a contact point's
 * radial clearance above the projectile surface. */
double sb_point_clearance(const sb_petal *p, const sb_pose *s, double xi, double r);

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
    double p0_exit;    /* total pressure left at the end of the train */
    double x_cap;      /* how far the train reaches within the cell cap */
    double M_last;     /* Mach ahead of the last regular shock (Mach reflection) */
    double M_term;     /* Mach ahead of the terminal (Mach) reflection */
    double margin_min; /* min over the regular shocks of theta_max(M ahead) - alpha */
} sb_gap_flow;

int sb_gap_solve(double M1, double p1, double gamma, double h_in, double h_e, double Lw,
                 sb_gap_venting venting, int started, int n_regular, int max_cells, int detached,
                 sb_gap_flow *g);
double sb_gap_pressure_at(const sb_gap_flow *g, double gamma, double s);
/* Regular reflections possible in a train at inlet Mach M1 and deflection alpha (capped). */
int sb_train_regular_count(double M1, double alpha, double gamma, int cap);

/* The mode flags that hold at a pose (used at the start and after each event). prev may be
 * NULL; it carries the hysteresis of the sealed gap's started flag. */
void sb_aero_classify(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *prev,
                      sb_aero_mode *out);

/* Event functions of the flow (continuous in the state for fixed mode flags); fills
 * SB_AERO_NEVENTS values:
 *   g[0] h_in                          the gap opens at the inner face's front end
 *   g[1] h_in - h_e                    converging / diverging
 *   g[2] theta_max(M_rel) - alpha      attached / detached (sets mode.detached)
 *   g[3] min_k theta_max(M_k) - alpha  a shock counted regular can no longer be (count drops)
 *   g[4] theta_max(M_n) - alpha        one more reflection can be regular (n_regular + 1)
 *   g[5] sealed gap: started -> mass-flow margin; unstarted -> h_e/h_in - Kantrowitz ratio
 *   g[6] cell cap: distance the capped train reaches minus the face end (quasi-1-D below 0)
 *   g[7] cos(theta): the inner face turns away from the projectile (gap model off)
 * Unused ones are held at 1. */
#define SB_AERO_NEVENTS 8
void sb_aero_events(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, double *g);

#endif
