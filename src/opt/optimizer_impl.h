/* optimizer_impl.h: the private model of the NLopt driver (struct sb_optimizer and the records
 * of its starts) shared by the files of src/opt/ that make up the driver: optimizer_config.c
 * (create, free, the sb_optimizer_set_* configuration), optimizer_records.c (evaluation
 * records and the results read back), optimizer.c (the run of a start through NLopt, the best
 * point) and nlopt_algos.c (the NLopt algorithm table behind sb_algo_*). Not installed. No
 * NLopt type appears here: nlopt.h is included by optimizer.c and nlopt_algos.c alone.
 * Depends on optimizer.h, objective.h (sb_eval). */
#ifndef SB_OPTIMIZER_IMPL_H
#define SB_OPTIMIZER_IMPL_H

#include <stdatomic.h>
#include <stddef.h>

#include "sabot/optimizer.h"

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
void opt_free_start(sb_start *s);

/* optimizer_records.c: calls the callback on a record whose arrays are allocated, after
 * resetting its outputs; a non-finite objective is an error (SB_ERR_SOLVER). */
int opt_call_eval(const sb_optimizer *o, sb_eval *ev, char *err, size_t errlen);

/* nlopt_algos.c: NLopt's name of an algorithm (sb_algo.alg), "LN_COBYLA". */
const char *opt_algo_name(int alg);

#endif
