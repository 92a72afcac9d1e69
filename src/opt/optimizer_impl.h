/* optimizer_impl.h: the private model of the NLopt driver (struct sb_optimizer and the records
 * of its starts) shared by the files of src/opt/ that make up the driver: optimizer_config.c
 * (create, free, the sb_optimizer_set_* configuration), optimizer_records.c (evaluation
 * records and the results read back), optimizer.c (the run of a start through NLopt, the best
 * point) and nlopt_algos.c (the NLopt algorithm table behind sb_algo_*, private: sb_algo holds
 * NLopt's enumeration value in an int). Not installed. No
 * NLopt type appears here: nlopt.h is included by optimizer.c and nlopt_algos.c alone.
 * Depends on optimizer.h, objective.h (sb_eval). */
#ifndef SB_OPTIMIZER_IMPL_H
#define SB_OPTIMIZER_IMPL_H

#include <stdatomic.h>
#include <stddef.h>

#include "sabot/optimizer.h"

/* nlopt_algos.c: an NLopt algorithm as the driver needs it (optimizer.h's sb_algo_properties
 * gives its properties to a caller by name). */
typedef struct sb_algo {
    int alg;         /* nlopt_algorithm */
    int uses_local;  /* AUGLAG and MLSL variants: they run a local optimizer */
    int global;      /* GN_*, GD_*, G_* (needs maxeval or maxtime) */
    int gradient;    /* LD_*, GD_*: refused, the kernel provides no derivatives */
    int constraints; /* takes nonlinear inequality constraints itself */
} sb_algo;
/* Looks name up; on failure returns SB_ERR_INPUT with "unknown NLopt algorithm 'X', did you
 * mean 'Y'? (allowed: ...)" or the reason it cannot be used (gradients), without location. */
int sb_algo_lookup(const char *name, sb_algo *a, char *msg, size_t msglen);
/* Looks up the local optimizer `local` of algorithm a (named name) into l and checks the pair:
 * only AUGLAG and MLSL take one, it must not need one itself, MLSL's must be local. */
int sb_algo_local(const char *name, const sb_algo *a, const char *local, sb_algo *l, char *msg,
                  size_t msglen);

typedef struct sb_start {
    sb_eval *recs;
    size_t n, cap;
    int result;      /* nlopt_result of the last session (the refining one), 0 = not run */
    int result_main; /* of the main session when a refining one followed (else 0) */
    int interrupted;
    int has_x0; /* begins at x0 (sb_optimizer_set_start_point), not by the seeded rule */
    double *x0; /* nvars values, the variables' units */
} sb_start;

struct sb_optimizer {
    size_t nvars, nmetrics, ncons;
    char **var_names;
    double *lb, *ub, *x0;
    char **metric_names;
    char **con_names;
    double *con_scale;
    double con_tol;
    int alg_set;
    sb_algo algo, local;
    int has_local, wrapped;
    int has_refine; /* a refining session after each start (sb_optimizer_set_refine) */
    sb_algo refine;
    int refine_maxeval;
    char desc[160], note[256];
    int maxeval;
    double maxtime, xtol, ftol, step;
    unsigned long seed;
    int starts;
    int task_base, task_stride;
    sb_eval_fn fn;
    void *ud;
    const atomic_int *stop;
    sb_start *st;
    /* after finish */
    int best_start;
    long best_idx;
    int best_feasible;
    double best_viol;
    sb_eval final;
    int has_final;
};

/* optimizer_config.c: releases the records of a start and empties it. */
void sbi_opt_free_start(sb_start *s);

/* optimizer_records.c: calls the callback on a record whose arrays are allocated, after
 * resetting its outputs; a non-finite objective is an error (SB_ERR_SOLVER). */
int sbi_opt_call_eval(const sb_optimizer *o, sb_eval *ev, char *err, size_t errlen);

/* nlopt_algos.c: NLopt's name of an algorithm (sb_algo.alg), "LN_COBYLA". */
const char *sbi_opt_algo_name(int alg);

#endif
