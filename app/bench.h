/* bench.h: the benchmarks behind `sabot bench`: trajectory throughput of the shipped designs in
 * each mode, cost of one right-hand side and of one load evaluation, CVODE against RK4 at equal
 * accuracy, the shipped objectives' optimisations, campaign throughput on 1 and 2 threads, and
 * the gas-dynamics primitives. Every figure is the median of repeated runs; the result is one
 * JSON object (jansson), which sb_bench_print() also renders as text.
 * Depends on kernel.h, aero.h, gasdyn.h, campaign.h (it sits beside the CLI, above the
 * campaign layer). Timings use CLOCK_MONOTONIC; nothing is global. */
#ifndef SB_BENCH_H
#define SB_BENCH_H

#include <jansson.h>
#include <stdio.h>

typedef struct sb_bench_opts {
    const char *source_dir; /* folder holding designs/ and objectives/ ("." when NULL) */
    int quick;              /* fewer repeats and capped optimisation budgets (~20 s in all) */
    int repeats;            /* repeats per figure; 0 = 5 (3 with quick) */
    FILE *log;              /* progress lines; NULL = quiet */
} sb_bench_opts;

/* Runs every benchmark. On success *out is a new JSON object (caller owns the reference):
 *   machine        {hostname, cpu_model, cores}
 *   settings       {quick, repeats}
 *   trajectories   [{design, mode, trajectories_per_s, wall_time_s, rhs_evals, steps,
 *                    ns_per_rhs, ns_per_aero_loads, aero_poses,
 *                    cvode_vs_rk4: {cvode_wall_s, rk4_wall_s, rk4_step_s, rk4_rhs_evals,
 *                                   matched, contact_time_rel_err, separation_rel_err}}]
 *   optimisations  [{objective, wall_time_s, evaluations, s_per_evaluation, maxeval_override}]
 *   campaign       {evaluations, wall_time_1_s, wall_time_2_s, evals_per_s_1, evals_per_s_2,
 *                   parallel_efficiency}
 *   gasdyn         {normal_shock_ns, oblique_shock_ns, oblique_train_shock_ns (the reflection
 *                  train's sb_gas_oblique_weak_turn), theta_max_ns, prandtl_meyer_inverse_ns,
 *                   area_mach_inverse_ns}
 *   trains         [{M1, alpha_deg, h_in_mm, reflections, exact_ns, table_ns}]: one
 *                  sb_gap_solve of trains of 1 to ~150 reflections, shock by shock and from
 *                  the train table
 *   targets        {conventional_cg_traj_per_s, ..._met, fastest_3var_optimisation_s, ...}
 * Returns SB_OK, or SB_ERR_INPUT / SB_ERR_SOLVER / SB_ERR_IO with the reason in err. */
int sb_bench_run(const sb_bench_opts *o, json_t **out, char *err, size_t errlen);

/* The figures of sb_bench_run() as aligned text tables. */
void sb_bench_print(const json_t *j, FILE *f);

/* Median of n values (sorts v in place); NAN for n == 0. */
double sb_bench_median(double *v, size_t n);

#endif
