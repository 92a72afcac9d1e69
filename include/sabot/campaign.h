/* campaign.h: studies and campaigns. A study is an optimisation of an objective file (possibly
 * multi-started), a parameter study of a design (grid or Latin hypercube over named keys), or
 * a Pareto front of the 2 or 3 metrics its objective's pareto section names (default contact
 * time against separation distance; epsilon-constraint), with its verdict. A campaign
 * file (objectives/NAME.yaml with a `studies:` list) runs many studies side by side on N
 * threads, with an append-only journal that lets a killed campaign resume.
 * `sabot optimize` and `sabot pareto` are one-study campaigns written flat into their folder.
 * Depends on objective.h (types only: nothing of a third-party library is exposed); the
 * implementation (src/campaign/) on optimizer.h, design.h, fsutil, jansson and pthreads.
 *
 * Outputs (for each study, in DIR/<study>/, or DIR itself for a flat one-study run):
 *   history.csv   one row per evaluation, ordered by task then evaluation (never by the
 *                 order of completion): eval, start, start_eval, the variables (by key),
 *                 every metric, objective, margin_<constraint>..., feasible, status, reason.
 *                 start -1 is the base design as given, -2 the re-evaluation of the best
 *                 point; a Pareto front's "start" is its phase (0 .. n-1 min each of its n
 *                 metrics, n.. the bounded runs). No timing column.
 *   best.yaml     the best design (sb_design_write), which `sabot run` takes as it is
 *   summary.json  best, objective, baseline_objective, metrics, max_constraint_violation,
 *                 feasible, nlopt_result, algorithm, evaluations, failures, seed, wall_time_s,
 *                 interrupted, ...
 *   pareto.csv, front-NN.yaml, baselines.csv   (Pareto fronts; summary.json "pareto": the
 *                 metrics, the verdict, the hypervolume, spread and knee, docs/optimizer.md)
 * and for a campaign DIR/campaign.csv (one row per study, in file order) and
 * DIR/journal.jsonl (one JSON line per finished evaluation, written with one write() and an
 * fsync, keyed by study, task, evaluation index and the variables as %.17g text).
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_CAMPAIGN_H
#define SB_CAMPAIGN_H

#include <stdatomic.h>
#include <stdio.h>

#include "objective.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SB_STUDY_OPTIMIZE = 0,
    SB_STUDY_PARAMETER = 1,
    SB_STUDY_PARETO = 2,
    SB_STUDY_UNCERTAINTY = 3 /* an uncertainty file's study (docs/robust.md) */
} sb_study_kind;
SB_API const char *sb_study_kind_name(sb_study_kind k); /* "optimize", ..., "uncertainty" */

typedef struct sb_campaign sb_campaign;

/* Parses a campaign file and every objective file it names (paths relative to the campaign
 * file's folder). Errors: one line "FILE:LINE:COL: error: FIELD: ..." and SB_ERR_INPUT. */
SB_API int sb_campaign_load(const char *path, sb_campaign **c, char *err, size_t errlen);
/* A one-study campaign over an objective file: an optimisation, or a Pareto front of
 * pareto_points bounds (<= 0: the objective's pareto.points). */
SB_API int sb_campaign_single(const char *objective_path, sb_study_kind kind, int pareto_points,
                              sb_campaign **c, char *err, size_t errlen);
SB_API void sb_campaign_free(sb_campaign *c);
SB_API const char *sb_campaign_name(const sb_campaign *c);
/* Overrides the evaluation budget (maxeval per start, per Pareto phase) of every study; for a
 * quick look at an objective file. n >= 1 (others: nothing changes). The budget is part of the
 * journal's fingerprint: a resume under another budget, or none, is refused at load. */
SB_API void sb_campaign_set_maxeval(sb_campaign *c, int n);
/* Replaces the trajectory kernel of every study (tests). */
SB_API void sb_campaign_set_runner(sb_campaign *c, sb_metric_runner fn, void *user_data);

typedef struct sb_campaign_opts {
    int jobs;               /* threads, >= 1 */
    int resume;             /* replay DIR/journal.jsonl and run what it lacks */
    int force;              /* allow a folder that already holds results */
    int journal;            /* keep DIR/journal.jsonl */
    int flat;               /* the single study's files directly in DIR */
    const atomic_int *stop; /* set by a signal handler: stop, write what is done */
    FILE *log;              /* progress lines; NULL = quiet */
} sb_campaign_opts;
/* jobs 1, journal on, everything else off. */
SB_API void sb_campaign_opts_default(sb_campaign_opts *o);

/* Runs every study and writes the outputs into dir. Returns SB_OK when every study finished,
 * SB_ERR_INTERRUPTED when the stop flag ended the run (what was done is written, marked
 * interrupted), SB_ERR_INPUT for a folder with results (without force or resume) or, with
 * resume, a journal that is damaged or does not match this campaign ("DIR/journal.jsonl:LINE:
 * error: ..."; nothing is committed and the folder is left as it was), SB_ERR_IO, or
 * SB_ERR_SOLVER when a study failed (the other studies' results are written). */
SB_API int sb_campaign_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, char *err,
                           size_t errlen);

#ifdef SABOT_HAVE_MPI
/* ---- over the ranks of an MPI job (a library built with MPI: SABOT_HAVE_MPI, which the
 * CMake targets sabot::sabot* and the pkg-config file sabot.pc define for their users) ---- */

/* 1 when the process was started by an MPI launcher (mpirun, mpiexec, srun): the environment
 * names a rank (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK, MPI_LOCALNRANKS); 0 otherwise. */
SB_API int sb_mpi_launched(void);

/* sb_campaign_run spread over the ranks of MPI_COMM_WORLD (`mpirun -n N sabot campaign`):
 * initialises MPI if needed and then finalises it. Every rank runs with c parsed from the same
 * file and with o (o->jobs threads on each rank); the evaluations are dealt over the ranks, each
 * computed once, and rank 0 alone writes dir, exactly as sb_campaign_run does with o (its c
 * then holds the results sb_campaign_study_result gives). *rank receives this process's rank.
 * The returned status is the same on every rank: rank 0's result of the final round, or the
 * first error of any rank. Rank 0 writes each evaluation to dir's journal as soon as the rank
 * that computed it has sent it (within a few ms), so a process killed on any rank loses only the
 * evaluations in progress, and a later run with o->resume, under MPI or not, continues. When
 * o->stop is set on any rank, every rank stops and rank 0 writes what was done, marked
 * interrupted (SB_ERR_INTERRUPTED). MPI is initialised with MPI_THREAD_FUNNELED (a caller that
 * initialised it with less gets the records at the end of each round instead). */
SB_API int sb_campaign_run_mpi(sb_campaign *c, const char *dir, const sb_campaign_opts *o,
                               int *rank, char *err, size_t errlen);
#endif

SB_API size_t sb_campaign_nstudies(const sb_campaign *c);
SB_API const char *sb_campaign_study_name(const sb_campaign *c, size_t i);

/* The result of study i after sb_campaign_run: what its summary.json and its campaign.csv row
 * report. Strings and arrays are borrowed from the campaign (valid until the next run or
 * sb_campaign_free). Numbers that summary.json writes as null are NAN here. */
typedef struct sb_study_result {
    const char *study; /* the study's name */
    sb_study_kind kind;
    const char *objective_file; /* as given */
    const char *base_design;    /* the base design file */
    const char *algorithm;      /* "LN_COBYLA", "AUGLAG(LN_BOBYQA)", "grid", "latin-hypercube" */
    const char *algorithm_note; /* why it was wrapped in AUGLAG ("" when not) */
    const char *nlopt_result;   /* NLopt's result of the best start; NULL when none */
    double baseline_objective;  /* the base design's objective; NAN when not evaluated */
    int has_best;               /* 0: no best point (nothing evaluated) */
    double objective;           /* the best objective; NAN when none */
    int feasible;               /* the best point meets every constraint */
    double max_constraint_violation;
    /* the best point's variables (nvars = 0 when has_best is 0) */
    size_t nvars;
    const char *const *var_names;
    const double *best_x;
    /* the best point's metrics: value (NAN: not computed) and flag (1: the kernel reports the
     * metric not reached); nmetrics = 0 when has_best is 0 */
    size_t nmetrics;
    const char *const *metric_names;
    const double *metrics;
    const int *metric_not_reached;
    size_t evaluations, failures, infeasible_points;
    int front_points;   /* Pareto fronts: the non-dominated designs (pareto.csv); else -1 */
    int front_tradeoff; /* Pareto fronts: 1 when the metrics conflict (two points or more) */
    /* Pareto fronts: "trade-off: N non-dominated designs, ..." or "no trade-off: X and Y are
     * minimised together at ..."; else NULL */
    const char *front_verdict;
    double wall_time_s; /* the time its evaluations took to compute: the sum of each
                           evaluation's wall-clock time, kept in the journal, so a resumed
                           study reports its computation, not the replay */
    double elapsed_s;   /* this run: from its start to the study's last task */
    int interrupted;    /* the stop flag ended it before its work was done */
    int failed;         /* a task failed: error holds the first message ("" otherwise) */
    const char *error;
    const char *summary_json; /* the text of its summary.json (without the last newline) */
    /* diagnostics (summary.json "diagnostics"; docs/optimizer.md) */
    const char *status;           /* ok, flat, infeasible, interrupted, failed (campaign.csv) */
    const char *strategy;         /* sample-polish, starts, grid, latin-hypercube */
    const char *refine_algorithm; /* the refining session after each start (NULL: none) */
    double coeffs[3];             /* C_D, C_L, C_M of the best design (seated); NAN: none */
    size_t nat_bounds; /* variables of the best point at a bound (within 1 % of the range) */
    const char *const *at_bound_vars;
    const char *const *at_bound_sides; /* "lower" or "upper" */
    size_t nactive;                    /* constraints active at the best point: the mass ones
                                          first, then the others in the objective's order */
    const char *const *active_constraints;
    const char *const *active_kinds; /* "mass", "geometric", "response" */
    int flat;                        /* every evaluation of the search gave one objective */
    double failed_fraction, infeasible_fraction; /* of the search's evaluations */
    const char *nlopt_explained;                 /* the NLopt result in words ("" none) */
    const char *best_from;                       /* where the best point came from */
    /* d objective / d variable at the best point (nvars values, NAN where not computed), or
     * NULL without sensitivities (sensitivity.csv has every metric and margin) */
    const double *sensitivity_objective;
} sb_study_result;

/* NULL when study i has no result (i out of range, before a run, or when the run stopped
 * before writing the study's outputs). */
SB_API const sb_study_result *sb_campaign_study_result(const sb_campaign *c, size_t i);

/* 1 when dir holds results of a previous run (summary.json, history.csv, campaign.csv,
 * pareto.csv or journal.jsonl). */
SB_API int sb_dir_has_results(const char *dir);

#ifdef __cplusplus
}
#endif

#endif
