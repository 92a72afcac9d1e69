/* objective.h: objective tuning files (objectives/NAME.yaml) and the evaluation of a design
 * point against them: free variables, a weighted sum of scaled metrics with stated penalties,
 * and constraints as continuous signed margins (docs/model.md section 12).
 * Depends on design.h, geometry.h (the geometric margins, the mass), kernel.h (sb_run and
 * the metric names); objective_file.c reads the file with core/keytable.h and checks the
 * method's NLopt algorithm through optimizer.h (sb_algo_check), the layer above it;
 * objective.c evaluates.
 *
 * An evaluation (sb_eval) takes the free variables x in the file's units, builds the design
 * (base design + `fixed` settings + x), computes its geometric margins with sb_petal_margins
 * (geometry.h: the one test of what can be built, which sb_petal_build and sb_design_validate
 * apply too, so a point is infeasible here exactly when `sabot run` would refuse it, apart from
 * the file's own min_wall_mm) and the mass margins on top, and runs the kernel only when every
 * geometric margin is met. Its status:
 *   ok              the kernel ran; objective = sum_i w_i v_i / s_i (v_i = the metric, or the
 *                   term's stated if_not_reached value when the kernel reports it not reached)
 *   infeasible      a geometric margin not met, the cavity's wall thinner than min_wall_mm, or
 *                   the design of a case fails sb_design_validate: the kernel is not called
 *                   and objective = penalties.infeasible
 *   kernel-failure  the kernel failed (reason kept): objective = penalties.kernel_failure
 * Margins are >= 0 when satisfied. The petal is built once per evaluation: the mass margins of
 * a point the kernel ran take the kernel's mass (it builds the section); others build it here.
 * Each case's design is checked once, before any runs, and run with sb_run_opts.validated set
 * (the kernel does not check it again).
 * Nothing is global: evaluations of one sb_objective may run in many threads at once.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_OBJECTIVE_H
#define SB_OBJECTIVE_H

#include <stdatomic.h>
#include <stddef.h>
#include "design.h"
#include "kernel.h"
#include "status.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- one evaluation record (shared with the optimizer) ---- */

typedef enum { SB_EVAL_OK = 0, SB_EVAL_INFEASIBLE = 1, SB_EVAL_FAILURE = 2 } sb_eval_status;
/* "ok", "infeasible", "kernel-failure" */
SB_API const char *sb_eval_status_name(sb_eval_status s);

#define SB_REASON_MAX 512

/* Special task numbers of an evaluation (starts and Pareto phases are >= 0): the base design,
 * the re-evaluation of the best point, the global sample of sample-polish, the sensitivity
 * points. */
enum { SB_TASK_BASELINE = -1, SB_TASK_FINAL = -2, SB_TASK_SAMPLE = -3, SB_TASK_SENS = -4 };

typedef struct sb_eval {
    /* set by the caller before the evaluation */
    int task;        /* start index (>= 0), SB_TASK_BASELINE or SB_TASK_FINAL */
    int index;       /* evaluation index within the task, from 0 */
    const double *x; /* nvars values, the variables' file units */
    /* filled by the evaluation (arrays owned by the caller) */
    double objective; /* always finite (penalties stand in for infeasible and failed points) */
    double *metrics;  /* nmetrics values; NAN where not computed */
    int *reached;     /* nmetrics flags; 0 = not reached (or not computed) */
    double *margins;  /* ncons margins, >= 0 satisfied; NAN where not computable */
    sb_eval_status status;
    double time_s;              /* wall-clock time the evaluation took (kept in the journal) */
    char reason[SB_REASON_MAX]; /* why infeasible or failed ("" when ok) */
    void *mem;                  /* the block holding x and the arrays when a record owns them */
} sb_eval;

/* The evaluation callback of the optimizer (CVODE style: a function and its user data).
 * Returns SB_OK when ev is filled (whatever its status); a negative status aborts the run
 * (an I/O error of the journal, a replay mismatch, ...). */
typedef int (*sb_eval_fn)(sb_eval *ev, void *user_data);

/* ---- the objective file ---- */

typedef struct sb_objective sb_objective;

/* Parses and validates an objective file and loads its base design (path relative to the
 * file's folder). Every error is one line "FILE:LINE:COL: error: FIELD: what is wrong
 * (allowed: ...)" and returns SB_ERR_INPUT. The caller frees with sb_objective_free(). */
SB_API int sb_objective_load(const char *path, sb_objective **obj, char *err, size_t errlen);
/* Same from memory: name stands for the path in messages, dir is the folder that relative
 * paths start from. */
SB_API int sb_objective_load_string(const char *text, const char *name, const char *dir,
                                    sb_objective **obj, char *err, size_t errlen);
SB_API void sb_objective_free(sb_objective *obj);

/* Replaces the free variables (used by parameter studies, which sweep their own keys).
 * keys are design number keys; initial values are the base design's. */
SB_API int sb_objective_set_variables(sb_objective *obj, size_t n, const char *const *keys,
                                      const double *lower, const double *upper, char *err,
                                      size_t errlen);

SB_API const char *sb_objective_name(const sb_objective *obj);
SB_API const char *sb_objective_path(const sb_objective *obj);
SB_API const char *sb_objective_base_path(const sb_objective *obj); /* the base design file */
SB_API const sb_design *sb_objective_base(const sb_objective *obj); /* base + fixed settings */

SB_API size_t sb_objective_nvars(const sb_objective *obj);
SB_API const char *sb_objective_var_key(const sb_objective *obj, size_t i);
SB_API void sb_objective_var_bounds(const sb_objective *obj, size_t i, double *lower, double *upper,
                                    double *initial);
/* The base design's values of the variables (the baseline point). */
SB_API void sb_objective_base_x(const sb_objective *obj, double *x);

/* The cases each point is evaluated in (the file's evaluate section: run modes, flight
 * conditions; one, named "design", when the file has none) and their names. */
SB_API size_t sb_objective_ncases(const sb_objective *obj);
SB_API const char *sb_objective_case_name(const sb_objective *obj, size_t c);

/* Metrics recorded for every evaluation: all of sb_metric_names(), under their names with one
 * case, else as METRIC@CASE for each case in turn. */
SB_API size_t sb_objective_nmetrics(const sb_objective *obj);
SB_API const char *sb_objective_metric_name(const sb_objective *obj, size_t i);
/* Index of a metric in the list above, -1 if absent. */
SB_API int sb_objective_metric_index(const sb_objective *obj, const char *name);

/* The objective's terms (a subset of the metrics). */
SB_API size_t sb_objective_nterms(const sb_objective *obj);
/* metric index, weight, scale, whether a not-reached value is stated and the value */
SB_API void sb_objective_term(const sb_objective *obj, size_t i, int *metric, double *weight,
                              double *scale, int *has_not_reached, double *not_reached);
/* Term by metric name: 0 when the objective does not list the metric. */
SB_API int sb_objective_term_for(const sb_objective *obj, const char *metric, double *scale,
                                 int *has_not_reached, double *not_reached);
SB_API double sb_objective_penalty_infeasible(const sb_objective *obj);
SB_API double sb_objective_penalty_failure(const sb_objective *obj);

/* Constraint margins: names carry their units ("petal_mass_max_kg", "cavity_wall_mm"), the
 * scale is what the optimizer divides them by (mass: the bound; geometry: the base design's
 * wall thickness R_b - r_p in mm). The geometric ones are margins of sb_petal_margins under
 * their names there: cavity_wall_mm, cavity_front_mm, cavity_rear_mm (with a cavity),
 * inner_face_mm, scoop_position_mm, scoop_radius_mm, front_face_mm, chamfer_length_mm (ring);
 * cavity_wall_mm less the file's min_wall_mm. */
SB_API size_t sb_objective_ncons(const sb_objective *obj);
SB_API const char *sb_objective_con_name(const sb_objective *obj, size_t i);
SB_API double sb_objective_con_scale(const sb_objective *obj, size_t i);
/* "mass", "geometric" or "response" (a bound of response_constraints). */
SB_API const char *sb_objective_con_kind(const sb_objective *obj, size_t i);
SB_API double sb_objective_con_tol(const sb_objective *obj); /* feasibility tolerance (scaled) */

/* The strategy of an optimisation (method.strategy):
 *   sample-polish  a global stage, sample_points points in the bounds (the initial point and a
 *                  Latin hypercube, the best of several by its smallest distance), then local
 *                  polishes by the algorithm from the best `polish` distinct sample points;
 *   starts         the algorithm from the initial point, then from starts - 1 seeded random
 *                  points (the only strategy of a global algorithm). */
typedef enum { SB_STRATEGY_SAMPLE_POLISH = 0, SB_STRATEGY_STARTS = 1 } sb_strategy;

/* The pareto section's front (docs/optimizer.md): the metrics it traces, 2 or 3 recorded
 * names (sb_objective_metric_name; default contact_time_s, separation_distance_m), each one's
 * scale (pareto.scales, else its objective term's; 0 until known: the default pair's scales
 * are its terms', which a Pareto study requires), and the reference point of its hypervolume
 * (pareto.reference, SI; has_reference 0: the front's nadir + 10 % of each range). */
#define SB_PARETO_MAX_METRICS 3
#define SB_PARETO_NAME_MAX 128
typedef struct sb_pareto_spec {
    int nmetrics;
    int named; /* 1: pareto.metrics given (checked at load) */
    char metrics[SB_PARETO_MAX_METRICS][SB_PARETO_NAME_MAX];
    double scale[SB_PARETO_MAX_METRICS];
    int has_reference;
    double reference[SB_PARETO_MAX_METRICS];
} sb_pareto_spec;

/* The method section. */
typedef struct sb_method {
    int strategy;              /* sb_strategy */
    int sample_points;         /* sample-polish: the global sample's points */
    int polish;                /* sample-polish: local searches */
    double sensitivity_step;   /* fraction of each range (default 0.01) */
    char refine_algorithm[64]; /* a refining session after each start ("" none; default
                                  LN_COBYLA when the algorithm runs inside AUGLAG) */
    int refine_maxeval;        /* its budget (default maxeval / 2, at least 10) */
    char algorithm[64];        /* NLopt name, e.g. "LN_COBYLA" */
    char local_algorithm[64];  /* for AUGLAG and MLSL ("" = default LN_SBPLX) */
    int maxeval;               /* per start; 0 = none */
    double maxtime;            /* s per start; 0 = none */
    double xtol_rel, ftol_rel; /* 0 = none */
    double initial_step;       /* in scaled variables (fraction of each range); 0 = NLopt's */
    unsigned long seed;
    int starts;        /* >= 1 */
    int pareto_points; /* epsilon-constraint bounds for `sabot pareto` (default 5; with 3
                          metrics a grid of points x points) */
    sb_pareto_spec pareto;
} sb_method;
SB_API const sb_method *sb_objective_method(const sb_objective *obj);
SB_API sb_method *sb_objective_method_mut(sb_objective *obj);

/* The design at x (base + fixed settings + x). */
SB_API int sb_objective_design_at(const sb_objective *obj, const double *x, sb_design *d, char *err,
                                  size_t errlen);

/* Geometric and mass margins of a design (ncons values, NAN where not computable) and the
 * per-petal mass (the built section's; the stated one, or NAN, when it cannot be built).
 * Returns 1 when the design's geometry is feasible: every margin of sb_petal_margins met (the
 * design can be built) and the cavity's wall at least min_wall_mm thick. */
SB_API int sb_objective_margins(const sb_objective *obj, const sb_design *d, double *margins,
                                double *petal_mass);

/* Evaluates ev->x (sb_eval_fn signature; user_data is the const sb_objective *). */
SB_API int sb_objective_evaluate(sb_eval *ev, void *user_data);

/* The file's weighted objective from a record's metrics (not-reached metrics count as their
 * term's if_not_reached value). SB_ERR_SOLVER with the reason when a term's metric is not
 * reached and no value is stated, or not finite. */
SB_API int sb_objective_value(const sb_objective *obj, const double *metrics, const int *reached,
                              double *f, char *why, size_t whylen);
/* One metric's value as the objective counts it (the stated if_not_reached value when not
 * reached). SB_ERR_INPUT when it has no value. */
SB_API int sb_objective_metric_value(const sb_objective *obj, const char *metric,
                                     const double *metrics, const int *reached, double *v);
/* Fails with a located message when the objective lacks a term for one of metrics
 * (NULL-terminated); why says what needs it ("a Pareto front"). */
SB_API int sb_objective_require_terms(const sb_objective *obj, const char *const *metrics,
                                      const char *why, char *err, size_t errlen);

/* What runs the trajectory: fills values[i] / reached[i] for the n metric names, or returns a
 * negative status with the reason in err (recorded as a kernel failure). opts are the kernel's
 * run options the evaluation asks for (the stop flag of sb_objective_set_stop, metrics only,
 * validated: the evaluation has checked d with sb_design_validate): a runner that runs the
 * kernel passes them on to sb_run_with, so a stop reaches it whatever runner it is. The default
 * runner calls sb_run_with() and sb_result_metric(); tests plug analytic problems in here, so they
 * go through the same evaluation code as the kernel. */
typedef int (*sb_metric_runner)(const sb_design *d, const sb_run_opts *opts,
                                const char *const *names, size_t n, double *values, int *reached,
                                char *err, size_t errlen, void *user_data);
/* The runner of obj's evaluations (fn NULL: the default runner). With the default runner an
 * evaluation takes the mass margins from the kernel's mass_kg (the kernel built the petal's
 * section); with another runner it builds the section itself. */
SB_API void sb_objective_set_runner(sb_objective *obj, sb_metric_runner fn, void *user_data);
/* The stop flag the runner's kernel polls (NULL: none), passed in its run options. A run it
 * stops is no result: sb_objective_evaluate then returns SB_ERR_INTERRUPTED and fills nothing
 * of the record. */
SB_API void sb_objective_set_stop(sb_objective *obj, const atomic_int *stop);
/* The default runner: sb_run_with(d, opts) and the metrics by name (user_data unused). */
SB_API int sb_objective_default_runner(const sb_design *d, const sb_run_opts *opts,
                                       const char *const *names, size_t n, double *values,
                                       int *reached, char *err, size_t errlen, void *user_data);

/* The text of every file the objective was built from (for campaign fingerprints). */
SB_API const char *sb_objective_text(const sb_objective *obj);
SB_API const char *sb_objective_base_text(const sb_objective *obj);
/* The text of the uncertainty file of the objective's robust term (NULL: no robust term). */
SB_API const char *sb_objective_robust_text(const sb_objective *obj);
/* The text of the perturbation file of the nominal discard (section discard: {perturb}; NULL:
 * none, the default set-up). */
SB_API const char *sb_objective_discard_text(const sb_objective *obj);

#ifdef __cplusplus
}
#endif

#endif
