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
    SB_REGIME_OFF = 0,        /* windward model 'none': p_inf */
    SB_REGIME_NO_GAP,         /* seated: no gap at the front end */
    SB_REGIME_DIVERGING,      /* nose-down or parallel gap: p_inf (or expansion) */
    SB_REGIME_ATTACHED,       /* regular oblique-shock train to the heel or the closure point */
    SB_REGIME_MACH_REFLECTION,/* regular train ending in a Mach reflection on the face */
    SB_REGIME_QUASI1D,        /* cell count above the cap: quasi-1-D (isentropic) limit */
    SB_REGIME_DETACHED,       /* normal shock ahead of the gap, subsonic area-Mach flow */
    SB_REGIME_UNSTARTED,      /* sealed gap that cannot pass the captured mass flow */
    SB_REGIME_CLOSED,         /* closed gap: dead-end cavity (sealed) or normal-shock pressure */
    SB_REGIME_COUNT
} sb_regime;

const char *sb_regime_name(sb_regime r);

/* Mode flags, frozen between events. */
typedef struct sb_aero_mode {
    int started;     /* sealed gap (gap_venting none): inlet started */
    int n_regular;   /* regular reflections allowed before a Mach reflection (-1: unset) */
    int detached;    /* alpha above theta_max(M_rel) */
} sb_aero_mode;

/* The kinematic state the loads need, in the projectile frame F. */
typedef struct sb_pose {
    double x, z, theta;  /* CG position (m) and pitch (rad) */
    double vx, vz;       /* CG velocity in F (m/s) */
} sb_pose;

typedef struct sb_loads {
    double Fx, Fz;       /* N, in F (x forward, z outward), relative to p_inf */
    double My;           /* N m about the CG, positive nose-up */
    double M_rel;        /* relative Mach number */
    double theta_rel;    /* rad, angle of the relative wind to the petal axis */
    double alpha;        /* rad, gap convergence angle */
    double h_in, h_e;    /* m, gap heights at the inner face's front end and at the heel */
    sb_regime regime;
    int reflections;     /* regular reflections on the face */
    double x_mr;         /* m along the face from its front end to the Mach reflection (-1: none) */
    double F_windward;   /* N, radial force of the windward face alone (in body z) */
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

/* The mode flags that hold at a pose (used at the start and after each event). prev may be
 * NULL; it carries the hysteresis of the sealed gap's started flag. */
void sb_aero_classify(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *prev,
                      sb_aero_mode *out);

/* Event functions of the flow (continuous in the state for fixed mode flags); fills up to
 * SB_AERO_NEVENTS values. */
#define SB_AERO_NEVENTS 5
void sb_aero_events(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, double *g);

#endif
