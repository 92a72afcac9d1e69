/* optimizer.h: the NLopt driver. One opaque sb_optimizer per problem, configured by small
 * sb_optimizer_set_* calls, run, read, freed (the NLopt style). The problem is an evaluation
 * callback (sb_eval_fn of objective.h) and its user data, so the same driver minimises the
 * kernel objective of an objective file and the analytic problems of the tests.
 * Depends on objective.h (the evaluation record) and NLopt 2.7 (in optimizer.c and
 * nlopt_algos.c only). No globals: distinct starts of one optimizer may run at once in
 * different threads (sb_optimizer_run_start).
 *
 * What the driver does:
 * - variables are scaled to u in [0, 1] for NLopt (x = lower + u (upper - lower));
 * - constraint margins g_i (>= 0 satisfied) are passed to NLopt as -g_i / scale_i <= tol;
 * - an algorithm that cannot take nonlinear inequality constraints is wrapped in AUGLAG with
 *   it as the local optimizer (sb_optimizer_algorithm_desc says so); gradient-based
 *   algorithms (LD_*, GD_*) are refused: the kernel has no derivatives;
 * - every evaluation is recorded (NLopt asking again for a point already evaluated in the
 *   same start is answered from the record, which is not a new evaluation);
 * - the best feasible record is tracked by the driver (not NLopt's final point), and
 *   re-evaluated by sb_optimizer_finish();
 * - start 0 begins at the initial point, starts k >= 1 at points drawn uniformly in the
 *   bounds by a generator seeded with (seed, k), unless a start point is given
 *   (sb_optimizer_set_start_point); nlopt_srand(seed + k) is called at the
 *   beginning of each start in the thread that runs it, so a seed fixes the history;
 * - a stop flag (set by a signal handler) makes the callback call nlopt_force_stop.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_OPTIMIZER_H
#define SB_OPTIMIZER_H

#include <stdatomic.h>
#include <stddef.h>
#include "objective.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- NLopt algorithms by name ----
 * An algorithm is known by its NLopt name ("LN_COBYLA"); its table (NLopt's enumeration value,
 * which are derivative-free, global or take a local optimizer, and whether NLopt itself takes
 * nonlinear inequality constraints for one: NLopt is asked) is private to the driver
 * (src/opt/nlopt_algos.c; nlopt.h is included by it and the driver, optimizer.c, alone). */
/* The derivative-free algorithms' names, i = 0, 1, ...: NULL past the last. */
SB_API const char *sb_algo_name(size_t i);
/* What an algorithm is, as a bit set. */
enum {
    SB_ALGO_USES_LOCAL = 1,  /* AUGLAG and MLSL variants: they run a local optimizer */
    SB_ALGO_GLOBAL = 2,      /* GN_*, G_* (needs maxeval or maxtime) */
    SB_ALGO_CONSTRAINTS = 4, /* takes nonlinear inequality constraints itself (else the driver
                                wraps it in AUGLAG) */
};
/* The properties of algorithm name into *props; SB_ERR_INPUT with "unknown NLopt algorithm
 * 'X', did you mean 'Y'? (allowed: ...)", or the reason it cannot be used (gradients: LD_*,
 * GD_*, which the kernel cannot serve), without location. */
SB_API int sb_algo_properties(const char *name, unsigned *props, char *msg, size_t msglen);
/* Checks algorithm + local + stopping criteria together, as an objective file's method section
 * is checked (message without location; *field receives the field the message is about:
 * "algorithm", "local_algorithm", "maxeval"). Only AUGLAG and MLSL take a local optimizer; it
 * must not need one itself, and MLSL's must be local. */
SB_API int sb_algo_check(const char *name, const char *local, int maxeval, double maxtime,
                         double xtol_rel, double ftol_rel, const char **field, char *msg,
                         size_t msglen);
#define SB_DEFAULT_LOCAL "LN_SBPLX"

typedef struct sb_optimizer sb_optimizer;

/* A problem of nvars variables (>= 1), recording nmetrics metrics, with ncons constraint
 * margins. NULL when out of memory. */
SB_API sb_optimizer *sb_optimizer_create(size_t nvars, size_t nmetrics, size_t ncons);
SB_API void sb_optimizer_free(sb_optimizer *o);

/* Variable i: its name (copied), bounds lower < upper and initial value within them. */
SB_API int sb_optimizer_set_variable(sb_optimizer *o, size_t i, const char *name, double lower,
                                     double upper, double initial, char *err, size_t errlen);
SB_API void sb_optimizer_set_metric_name(sb_optimizer *o, size_t i, const char *name);
/* Constraint i: its name and scale (> 0). */
SB_API int sb_optimizer_set_constraint(sb_optimizer *o, size_t i, const char *name, double scale,
                                       char *err, size_t errlen);
/* Feasibility tolerance on the scaled margins (default 1e-6). */
SB_API void sb_optimizer_set_constraint_tol(sb_optimizer *o, double tol);
/* NLopt algorithm by name, and the local one for AUGLAG / MLSL (NULL or "" = LN_SBPLX).
 * SB_ERR_INPUT with the nearest name for an unknown one. */
SB_API int sb_optimizer_set_algorithm(sb_optimizer *o, const char *name, const char *local_name,
                                      char *err, size_t errlen);
/* A refining session after each start's main one: the local algorithm name (NULL or "": none)
 * from the start's best record, with a first step of 2 % of each range and maxeval
 * evaluations (its records join the start's; the start's result becomes the refining
 * session's). The answer of a bound-only algorithm that ran inside AUGLAG lies near, not on,
 * its active constraints: LN_COBYLA, which takes them itself, puts it on them. */
SB_API int sb_optimizer_set_refine(sb_optimizer *o, const char *name, int maxeval, char *err,
                                   size_t errlen);
SB_API const char *sb_optimizer_refine_desc(const sb_optimizer *o); /* NULL: no refining session */
/* Stopping criteria per start (0 = unset). Global algorithms need maxeval or maxtime. */
SB_API void sb_optimizer_set_stopping(sb_optimizer *o, int maxeval, double maxtime, double xtol_rel,
                                      double ftol_rel);
SB_API void sb_optimizer_set_initial_step(sb_optimizer *o, double step); /* scaled; 0 = NLopt's */
SB_API void sb_optimizer_set_seed(sb_optimizer *o, unsigned long seed);
SB_API int sb_optimizer_set_starts(sb_optimizer *o, int starts, char *err, size_t errlen);
/* Replaces the initial point of start 0 (values in the variables' units, within bounds). */
SB_API int sb_optimizer_set_initial(sb_optimizer *o, const double *x, char *err, size_t errlen);
/* Start k begins at x (within bounds) instead of its rule (start 0: the initial point, k >= 1:
 * a seeded random point): the local polishes of a global sample. After set_starts. */
SB_API int sb_optimizer_set_start_point(sb_optimizer *o, int k, const double *x, char *err,
                                        size_t errlen);
SB_API void sb_optimizer_set_eval(sb_optimizer *o, sb_eval_fn fn, void *user_data);
/* When *flag becomes non-zero the run stops at the next evaluation request. */
SB_API void sb_optimizer_set_stop_flag(sb_optimizer *o, const atomic_int *flag);
/* Task number given to the evaluations of start k: task_base + stride k (default 0 and 1).
 * Pareto phases use it to keep their evaluations apart in one journal. */
SB_API void sb_optimizer_set_task_base(sb_optimizer *o, int task_base, int stride);

/* Checks the configuration (algorithm set, stopping criteria, callback). */
SB_API int sb_optimizer_check(const sb_optimizer *o, char *err, size_t errlen);

/* Runs start k (0 <= k < starts). Distinct starts may run at once in different threads.
 * Returns SB_OK (whatever NLopt's result, which sb_optimizer_start_result gives),
 * SB_ERR_INTERRUPTED when the stop flag ended it, or the callback's error. */
SB_API int sb_optimizer_run_start(sb_optimizer *o, int k, char *err, size_t errlen);
/* Picks the best record over all starts run so far and, when reevaluate is set and there is
 * one, evaluates it again as task SB_TASK_FINAL (index 0). */
SB_API int sb_optimizer_finish(sb_optimizer *o, int reevaluate, char *err, size_t errlen);
/* Every start in turn, then sb_optimizer_finish(o, 1): the whole optimisation. */
SB_API int sb_optimizer_run(sb_optimizer *o, char *err, size_t errlen);

/* Evaluates one point through the callback into the caller's ev (arrays sized by the
 * optimizer: use sb_optimizer_eval_alloc). */
SB_API int sb_optimizer_eval_point(const sb_optimizer *o, int task, int index, const double *x,
                                   sb_eval *ev, char *err, size_t errlen);
/* Allocates ev's arrays (one block, released by sb_eval_release) for this problem. */
SB_API int sb_optimizer_eval_alloc(const sb_optimizer *o, sb_eval *ev);
SB_API void sb_eval_release(sb_eval *ev);

/* ---- results ---- */
SB_API size_t sb_optimizer_nvars(const sb_optimizer *o);
SB_API size_t sb_optimizer_nmetrics(const sb_optimizer *o);
SB_API size_t sb_optimizer_ncons(const sb_optimizer *o);
SB_API const char *sb_optimizer_var_name(const sb_optimizer *o, size_t i);
SB_API void sb_optimizer_var_bounds(const sb_optimizer *o, size_t i, double *lower, double *upper);
SB_API const char *sb_optimizer_metric_name(const sb_optimizer *o, size_t i);
SB_API const char *sb_optimizer_con_name(const sb_optimizer *o, size_t i);
SB_API int sb_optimizer_starts(const sb_optimizer *o);
SB_API unsigned long sb_optimizer_seed(const sb_optimizer *o);
/* "LN_COBYLA", or "AUGLAG(LN_BOBYQA)" with the reason it was wrapped in note (may be ""). */
SB_API const char *sb_optimizer_algorithm_desc(const sb_optimizer *o);
SB_API const char *sb_optimizer_algorithm_note(const sb_optimizer *o);
SB_API int sb_optimizer_wrapped(const sb_optimizer *o); /* 1 when wrapped in AUGLAG automatically */

/* Records of start k, in evaluation order (index = position). */
SB_API size_t sb_optimizer_nrecords(const sb_optimizer *o, int k);
SB_API const sb_eval *sb_optimizer_record(const sb_optimizer *o, int k, size_t i);
/* NLopt's result of start k (nlopt_result value; 0 when the start has not run): of its last
 * session; sb_optimizer_start_main_result: of the main one when a refining one followed
 * (else 0). */
SB_API int sb_optimizer_start_result(const sb_optimizer *o, int k);
SB_API int sb_optimizer_start_main_result(const sb_optimizer *o, int k);
/* NLopt's name of a start result ("XTOL_REACHED", ...), NULL for 0 (not run). */
SB_API const char *sb_optimizer_result_name(int result);
SB_API int sb_optimizer_interrupted(const sb_optimizer *o);

/* After sb_optimizer_finish: the best record (NULL when nothing was evaluated), the start it
 * came from, whether it is feasible, and its largest scaled constraint violation. */
SB_API const sb_eval *sb_optimizer_best(const sb_optimizer *o, int *start, int *feasible,
                                        double *max_violation);
/* The re-evaluation of the best point (NULL when not done). */
SB_API const sb_eval *sb_optimizer_final(const sb_optimizer *o);
/* Totals over every start: evaluations, kernel failures, infeasible points. */
SB_API void sb_optimizer_counts(const sb_optimizer *o, size_t *evaluations, size_t *failures,
                                size_t *infeasible);

/* Largest scaled violation of a record's margins (0 when all satisfied; NAN margins are
 * skipped) and whether it is feasible (status ok and violation <= tol). */
SB_API double sb_optimizer_violation(const sb_optimizer *o, const sb_eval *ev);
SB_API int sb_optimizer_feasible(const sb_optimizer *o, const sb_eval *ev);

#ifdef __cplusplus
}
#endif

#endif
