/* kernel.h: the trajectory kernel's public interface: run one petal trajectory, compute the
 * seated aerodynamic coefficients, read metrics by name (writing the outputs: output.h).
 * Depends on design.h, geometry.h, aero.h (below it); no third-party types.
 * Re-entrant: a run owns its SUNDIALS context and all its memory; the one state it shares is
 * the train table it is given (sb_run_opts.train_table) or the library's default one (aero.h).
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_KERNEL_H
#define SB_KERNEL_H

#include <stdatomic.h>
#include <stdio.h>
#include "design.h"
#include "geometry.h"
#include "aero.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One output sample of a trajectory (SI; theta in rad, q in rad/s). */
typedef struct sb_sample {
    double t, downrange;    /* s; m (= V t) */
    double x, z, theta;     /* CG position in F (m) and pitch (rad) */
    double u, w, q;         /* body-axis CG velocity (m/s), pitch rate (rad/s) */
    double vx;              /* axial velocity of the CG relative to the projectile, m/s */
    double heel_clearance;  /* m, radial clearance of the heel (negative: interference) */
    double front_clearance; /* m, clearance of the front contact point */
    double min_clearance;   /* m, lowest point of the section above the projectile */
    double heel_clearance_rate, front_clearance_rate; /* m/s, d/dt of the two clearances */
    double Fx, Fz, My;     /* aerodynamic loads in F (N) and moment about the CG (N m) */
    double contact_force;  /* N, total contact force: the penalty forces (modes contact and heel)
                              plus the pivot's reaction while pinned (mode heel) */
    double pivot_reaction; /* N, R of the heel's pin while pinned (mode heel; 0 otherwise) */
    int pinned;            /* mode heel: the heel is pinned to the surface at this sample */
    sb_regime regime;
    int reflections;
} sb_sample;

typedef struct sb_result {
    /* run description */
    sb_mode mode;
    sb_integrator integrator;
    double mach, velocity; /* -, m/s */
    sb_massprops mp;       /* mass properties actually used */
    /* metrics (docs/model.md section 9) */
    double contact_time;     /* s */
    double contact_distance; /* m */
    int contact_point;       /* SB_POINT_* that touched first (-1 none) */
    int in_contact_at_end;
    int separation_reached;
    double separation_distance; /* m; meaningful only when separation_reached */
    double separation_time;     /* s */
    double max_theta;           /* rad, max |theta| over the run */
    double max_theta_to_sep;    /* rad, max |theta| up to the separation point (the whole run
                                   when separation is not reached) */
    double gap_threshold;       /* m, viscous limit h_v of the gap used */
    double final_downrange;     /* m */
    double final_time;
    double axial_velocity_lost; /* m/s, -vx at the end (positive: the petal falls behind) */
    double contact_impulse;     /* N s: penalty impulse (modes contact, heel) plus the
                                   integral of the pivot's reaction R dt while pinned (heel) */
    double peak_contact_force;  /* N: the largest penalty force or pivot reaction */
    /* mode heel: the unilateral pivot (docs/model.md section 2) */
    int pivot_started;             /* the run started pinned (mode heel, seated) */
    int pivot_released;            /* the pin released (R fell to 0, or at t = 0) */
    double pivot_release_time;     /* s; meaningful only when pivot_released */
    double pivot_release_distance; /* m (= V t) */
    double pinned_time;            /* s, time spent pinned */
    /* separation that lasts (docs/model.md section 7): the closest re-approach of the lowest
     * point after separation (the local minima of its clearance after the last upward crossing of
     * the separation level, located by an event on its rate, and the clearance at the end) */
    double min_clearance_after_sep; /* m; meaningful only when separation_reached */
    double reapproach_time;         /* s, where that minimum is */
    double reapproach_distance;     /* m (= V t) */
    int approaching_at_end; /* separated, and at the end the lowest point's clearance is below
                               SB_APPROACH_MULTIPLE x the separation clearance and falling */
    double final_lowest_clearance, final_lowest_rate; /* m, m/s: the lowest point at the end */
    /* the energy book (sb_run_opts.work): the work of the loads on the petal (aerodynamic force
     * and moment, penalty contact forces; the pivot's reaction does none), the integral of
     * their power on each step's interpolant, and of its magnitude; NaN when not asked */
    double work, work_abs; /* J */
    /* continuous contact measures (docs/model.md section 9), on the contact points (heel and
     * front) whose clearance defines contact */
    double penetration_integral;  /* m s: the time integral of max(0, -clearance) over the
                                     run, on the cubic Hermite interpolant of the clearance and
                                     its rate between samples and events */
    double min_contact_clearance; /* m: the lowest clearance over the run (the same
                                     interpolant); <= 0 (the petal starts seated at 0), minus
                                     the depth of the deepest penetration */
    /* launch loads (docs/model.md section 14): sb_launch_check of the petal under the design's
     * launch section, at peak base pressure in the bore (no trajectory in it). computed is 0
     * when the design has no launch section: the fields are then NaN and the metrics by name
     * are "not computed" (reached 0; null in the summary JSON) */
    struct {
        int computed;
        double groove_shear_margin, wall_stress_margin, strength_margin; /* >= 0: holds */
        int governing;       /* sb_launch_governing of launch.h: 0 groove shear, 1 wall stress */
        double xi_governing; /* m, the governing check's station (rearward of the leading edge) */
        double tau;          /* Pa, groove shear stress */
        double sigma_max;    /* Pa, the wall check's largest |axial stress| */
        double setback, setback_g; /* m/s^2 and g, setback acceleration */
    } launch;
    /* solver statistics */
    long rhs_evals, steps, events;
    double wall_time; /* s */
    /* time history (allocated by the run, freed by sb_result_free) */
    sb_sample *samples;
    size_t nsamples;
} sb_result;

/* Runs the trajectory the design describes (its run section: mode, integrator, tolerances,
 * end). The design is checked first by the one table of design.h (sb_design_validate: every
 * key in its range, the geometric margins, the relations between keys), whether it came from
 * a file or was built or changed in code: an invalid one (flight.mach = 1e6, run.max_steps =
 * -5, an output interval that gives millions of samples) is refused at once with SB_ERR_INPUT
 * and sb_design_validate's message, which names the key ("design 'x': error: flight.mach:
 * 1e+06 is out of range (allowed: (1, 30])"). res is filled and owns the samples; free with
 * sb_result_free(). On failure (SB_ERR_SOLVER with the reason, SB_ERR_INPUT for an invalid
 * design) res holds what was computed up to the failure and must still be freed. */
SB_API int sb_run(const sb_design *d, sb_result *res, char *err, size_t errlen);
/* The same run for its metrics alone, as an optimiser needs them: the samples keep the state,
 * the clearances and the contact forces but not the aerodynamic loads (Fx, Fz, My are 0 and the
 * regime is "off"), which saves one load evaluation per output sample. Every metric of
 * sb_result_metric() is bit-identical to sb_run()'s. */
SB_API int sb_run_metrics(const sb_design *d, sb_result *res, char *err, size_t errlen);
SB_API void sb_result_free(sb_result *res);

/* What may stop a run from outside its design (the design bounds it by run.max_steps and the
 * wall-time budget run.max_wall_s). Both runs poll it every few right-hand sides. */
typedef struct sb_run_opts {
    const atomic_int *stop;      /* nonzero (set by a signal handler): the run stops within a
                                    millisecond with SB_ERR_INTERRUPTED; NULL: none */
    int metrics_only;            /* the samples of sb_run_metrics */
    int work;                    /* integrate the work of the loads (sb_result.work; two more load
                                    evaluations a step) */
    sb_train_table *train_table; /* the train table of the run's loads (aero.h), shared with
                                    other runs and threads; NULL: the default table */
    int validated; /* 1: the caller has just checked d with sb_design_validate (SB_OK) and not
                      changed it since, so the run does not check it again (the objective's
                      evaluations: one check a run). A design that would fail the check then
                      runs unchecked, with results of no meaning. 0 (the default): the run
                      checks d first */
} sb_run_opts;
/* sb_run (or sb_run_metrics) with the options; o may be NULL. A run past run.max_wall_s fails
 * with SB_ERR_SOLVER ("wall-time budget (run.max_wall_s = 60 s) spent at t = ..."); one the
 * stop flag ends with SB_ERR_INTERRUPTED. Either way res holds what was computed up to then. */
SB_API int sb_run_with(const sb_design *d, const sb_run_opts *o, sb_result *res, char *err,
                       size_t errlen);

/* Metric by name, in SI (angles in deg where the name says deg):
 * contact_time_s, contact_distance_m, separation_distance_m, separation_time_s,
 * max_theta_deg, max_theta_to_separation_deg, final_downrange_m, axial_velocity_lost_mps,
 * contact_impulse_Ns, peak_contact_force_N, penetration_integral_m_s, min_contact_clearance_m,
 * min_clearance_after_separation_m, reapproach_distance_m, approaching_at_end (0 or 1), mass_kg,
 * Iyy_kg_m2, x_cg_m (xi_cg), r_cg_m, and the launch loads' groove_shear_margin,
 * wall_stress_margin, strength_margin, strength_governing (0 groove shear, 1 wall stress),
 * strength_station_m, groove_shear_MPa, wall_stress_MPa, setback_mps2, setback_g.
 * *reached is 0 for separation_* when separation was not reached (value then unspecified), for
 * the re-approach metrics when no separation, and for the launch metrics when the design has
 * no launch section ("not computed", value NaN). Returns SB_ERR_INPUT for an unknown name. */
SB_API int sb_result_metric(const sb_result *res, const char *name, double *value, int *reached);
SB_API const char *const *sb_metric_names(void);
/* 1 for a metric that may be "not reached" (separation_*, min_clearance_after_separation_m,
 * reapproach_distance_m: they exist only once the petal separated), 0 otherwise; name may
 * carry a case suffix (METRIC@CASE). */
SB_API int sb_metric_reachable(const char *name);
/* approaching_at_end: the lowest point below this multiple of the separation clearance */
#define SB_APPROACH_MULTIPLE 3.0
/* The kinetic energy of a sample in F (translational + rotational), with the mass and I_yy. */
SB_API double sb_sample_kinetic_energy(const sb_result *res, const sb_sample *s);

/* Interpolated state at a downrange distance (clamped to the run): z, theta, vx. SB_OK, or
 * SB_ERR_INPUT (*out unchanged) for a result without samples or a NaN downrange. */
SB_API int sb_result_at_downrange(const sb_result *res, double downrange, sb_sample *out);

/* Writing the summary and the time history: output.h. */

/* Seated, zero-incidence aerodynamic coefficients (paper Table 3). Reference area
 * S_ref = pi R_b^2 (the bore cross-section), reference length L_ref = L (petal length),
 * moment about the CG, positive nose-up; C_D = -Fx/(q S), C_L = Fz/(q S), C_M = My/(q S L). */
typedef struct sb_coeffs {
    double CD, CL, CM;
    double S_ref, L_ref, q_inf;
    double Fx, Fz, My;
    double xi_ref, r_ref; /* reference point (the CG), section coordinates, m */
    double h_v;           /* m, viscous limit of the gap the design uses (stated) */
} sb_coeffs;
/* d is checked first as sb_run checks it (SB_ERR_INPUT with sb_design_validate's message). */
SB_API int sb_compute_coeffs(const sb_design *d, sb_coeffs *c, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
