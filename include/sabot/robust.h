/* robust.h: robust design of the sabot's discard (docs/robust.md): the asymmetric discard of
 * the petals of one sabot and the lateral impulse they give the dart, uncertainty files,
 * low-discrepancy and Latin-hypercube sampling, statistics and variance-based (Sobol)
 * sensitivity indices. Depends on design.h and kernel.h (each petal is one sb_run); the
 * implementation (src/robust/, in the library `sabot`) uses libyaml, jansson, GSL and pthreads.
 * Re-entrant: no globals; every function works on the caller's structs.
 *
 * The dart's frame: x along its axis (the petals' frame F shares it), and a transverse plane in
 * which a direction is an azimuth phi, measured from the plane of symmetry of petal 1
 * (phi = 0) towards petal 2. Petal i (1-based) sits at phi_i, by default (i - 1) 360 deg / n.
 * Forces and impulses in that plane are given by their components along phi = 0 ("az0") and
 * phi = 90 deg ("az90"), or by magnitude and azimuth.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_ROBUST_H
#define SB_ROBUST_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "design.h"
#include "kernel.h"
#include "launch.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the dart (dispersion proxy) ---- */

/* Stated defaults for the reference 25 mm round (docs/robust.md): launch.h's
 * SB_DART_LD_DEFAULT and SB_DART_DENSITY_DEFAULT, a solid cylinder of the design's projectile
 * radius r_p, length L/D = 27 (the paper's dart) times 2 r_p, of tungsten heavy alloy
 * (17,600 kg/m^3, the material of the kernel's contact stiffness): 216 mm and 0.191 kg for
 * r_p = 4 mm. Fins and tip are not counted. The design's launch check (launch.dart_mass_kg:
 * auto) uses the same dart. */

typedef struct sb_dart {
    double mass;   /* kg (dart.mass_kg); 0: the default from the length and r_p */
    double length; /* m (dart.length_mm); 0: the default L/D 27 */
} sb_dart;

/* The values a dart of design d uses (defaults resolved), in kg and m. */
SB_API void sb_dart_resolve(const sb_dart *in, const sb_design *d, sb_dart *out);

/* ---- one discard: the petals of a sabot, each its own trajectory ---- */

#define SB_DISCARD_MAX_PETALS 8

/* How much of the gap's load on a petal's inner face the dart receives (dart.gap_reaction):
 * influence (default): the fraction of the dart under the face that the face's front end can
 * reach in the supersonic relative wind, behind its Mach line: f = 1 - h_in / (L_w tan mu),
 * mu = asin(1 / M_rel), clamped to [0, 1] (1 while the gap is closed at the front end, 0 once
 * the Mach line meets the dart behind the heel); full: all of it (f = 1, at any distance, so
 * it inherits docs/model.md limitation 2); none: contact forces alone. */
typedef enum {
    SB_GAP_REACTION_INFLUENCE = 0,
    SB_GAP_REACTION_FULL = 1,
    SB_GAP_REACTION_NONE = 2
} sb_gap_reaction;
SB_API const char *sb_gap_reaction_name(sb_gap_reaction g);
SB_API int sb_gap_reaction_parse(const char *s, sb_gap_reaction *g);

typedef struct sb_discard {
    int npetals;
    double azimuth[SB_DISCARD_MAX_PETALS];  /* rad, of each petal's plane of symmetry */
    sb_design petal[SB_DISCARD_MAX_PETALS]; /* each petal's own design (initial state, mass,
                                               geometry); flight and r_p must be the same */
    sb_dart dart;
    sb_gap_reaction gap_reaction;
    const atomic_int *stop; /* polled by every petal's run (kernel.h sb_run_opts): nonzero
                               stops the discard with SB_ERR_INTERRUPTED; NULL: none */
} sb_discard;

/* A symmetric discard of design d: npetals (0: 360 deg / sector angle, rounded) petals at
 * equal azimuths, each a copy of d, in mode (SB_MODE_CONTACT or SB_MODE_CG), the default
 * dart. SB_ERR_INPUT when the petal count is outside [2, SB_DISCARD_MAX_PETALS], when the
 * petals would overlap (npetals x sector angle > 360 deg) or for mode heel (a petal pivoting
 * on its heel puts no computed force on the dart). */
SB_API int sb_discard_init(sb_discard *c, const sb_design *d, int npetals, sb_mode mode, char *err,
                           size_t errlen);

/* Sets a numeric key on petal (0-based) or on every petal (petal < 0), in the key's file
 * units: any design key of sb_design_number_keys(), or dart.mass_kg, dart.length_mm (shared
 * only). Shared-only keys (flight.*, geometry.projectile_radius_mm, dart.*) are refused for
 * one petal: the petals fly with one dart in one air. SB_ERR_INPUT with the reason. */
SB_API int sb_discard_set(sb_discard *c, int petal, const char *key, double value, char *err,
                          size_t errlen);
/* 1 when key must be the same for every petal. */
SB_API int sb_discard_key_shared_only(const char *key);
/* The nominal value of key on petal (0-based; dart keys: the resolved dart). */
SB_API int sb_discard_get(const sb_discard *c, int petal, const char *key, double *value);

typedef struct sb_discard_result {
    int npetals;
    double azimuth[SB_DISCARD_MAX_PETALS];
    sb_result petal[SB_DISCARD_MAX_PETALS]; /* each petal's run */
    sb_dart dart;                           /* as used (defaults resolved) */
    double velocity;                        /* m/s, the flight velocity V */
    /* the dart's lateral force on the common time grid (the samples of petal 1) */
    size_t n;
    double *t;              /* s */
    double *radial;         /* n x npetals, [k * npetals + i]: R_i, the radial force between petal
                               i and the dart, N, positive when the petal pushes away from the dart
                               (contact force + gap-pressure reaction) */
    double *radial_gap;     /* n x npetals: the gap-pressure part of R_i */
    double *F_az0, *F_az90; /* N, the lateral force on the dart, sum over i of -R_i e(phi_i) */
    /* integrals over the grid (trapezoidal rule) */
    double J_az0, J_az90;    /* N s, the dart's lateral impulse */
    double J, J_azimuth;     /* N s and rad in [0, 2 pi) */
    double J_contact, J_gap; /* N s, magnitudes of the contact and gap parts of the impulse */
    double J_radial_sum;     /* N s, sum over petals of the integral of |R_i| (scale of the
                                cancellation: J / J_radial_sum is the asymmetry) */
    double F_peak, t_peak;   /* N, s: the largest lateral force magnitude on the grid */
    double kick;             /* m/s, J / dart mass */
    double kick_angle;       /* rad, atan(kick / V): the dart's velocity turns by it */
} sb_discard_result;

/* Runs every petal (sb_run when full != 0: samples with loads, as `sabot run` writes them;
 * else sb_run_metrics: the same states and metrics) and sums what the petals do to the dart.
 * At each sample of each petal the gap's load on the inner face is evaluated again
 * (sb_aero_loads at the sample's pose): its reaction on the dart is f F_windward cos(theta)
 * along the petal's radial direction, f by c->gap_reaction. res owns its arrays; free with
 * sb_discard_result_free() (also after a failure). SB_ERR_INPUT for an invalid petal design
 * ("petal 2: ..."), SB_ERR_SOLVER for a failed run, with the petal named. */
SB_API int sb_discard_run(const sb_discard *c, int full, sb_discard_result *res, char *err,
                          size_t errlen);
SB_API void sb_discard_result_free(sb_discard_result *res);

/* The scalar outputs of a discard, by name (NULL-terminated list for npetals petals; the
 * caller frees the array, whose strings are owned by it too; NULL when out of memory):
 *   dart_impulse_Ns, dart_impulse_az0_Ns, dart_impulse_az90_Ns, dart_impulse_azimuth_deg,
 *   dart_contact_impulse_Ns, dart_gap_impulse_Ns, dart_asymmetry, dart_peak_force_N,
 *   dart_peak_force_time_s, dart_kick_mps, dart_kick_angle_mrad, sabot_contact_time_s (the
 *   longest of the petals), sabot_separation_distance_m (the last petal to separate; NAN when
 *   one does not), sabot_strength_margin (the weakest petal's launch-load strength margin; NAN
 *   when the design has no launch section: the discard's dart and petal count load every
 *   petal, whatever launch.dart_mass_kg and launch.petals say), then petalK.METRIC for K
 * = 1..npetals and every METRIC of sb_metric_names() (NAN for a separation not reached). */
SB_API char **sb_discard_metric_names(int npetals);
SB_API void sb_discard_metric_names_free(char **names);
/* The value of one of those names; SB_ERR_INPUT for an unknown name. */
SB_API int sb_discard_metric(const sb_discard_result *res, const char *name, double *value);

/* ---- discard set-ups: what a perturbation file says, apart from the design ---- */

#define SB_SETUP_MAX_VALUES 128
#define SB_DISCARD_INTERVAL_DEFAULT                                                                \
    5e-4 /* m of downrange between samples (discard.output_interval_mm) */

typedef struct sb_setup_value {
    char key[96];
    int petal;     /* 0-based, -1: every petal */
    double value;  /* file units of key */
    int line, col; /* where the file gives it (0: not from a file) */
} sb_setup_value;

typedef struct sb_discard_setup {
    char source[SB_PATH_MAX]; /* the file it came from ("" if built in code) */
    int npetals;              /* 0: 360 deg / sector angle */
    sb_mode mode;             /* SB_MODE_CONTACT (default) or SB_MODE_CG */
    double output_interval;   /* m; the petals' run.output_interval_m (default 0.5 mm, the
                                 resolution the impulse needs: docs/robust.md) */
    sb_gap_reaction gap_reaction;
    sb_dart dart;
    size_t nvalues;
    sb_setup_value value[SB_SETUP_MAX_VALUES]; /* shared, then per petal, in file order */
    int nlisted;                               /* entries of the file's petal list */
    int listed_line[SB_DISCARD_MAX_PETALS], listed_col[SB_DISCARD_MAX_PETALS];
} sb_discard_setup;

SB_API void sb_discard_setup_defaults(sb_discard_setup *s);
/* Reads a perturbation file (`sabot discard --perturb FILE`, docs/robust.md):
 *   discard: {petals, mode, output_interval_mm, gap_reaction}   all optional
 *   dart: {mass_kg, length_mm}                                  optional
 *   shared: {KEY: VALUE, ...}                                   every petal
 *   petal: [{KEY: VALUE, ...}, ...]                             petal 1, 2, ... ({} for none)
 * KEY: a numeric design key in its file units (initial.q_degps, mass.petal_mass_kg, ...);
 * shared-only keys (flight.*, run.*, geometry.projectile_radius_mm) only under shared.
 * "FILE:LINE:COL: error: FIELD: ..." on bad input. */
SB_API int sb_discard_setup_load(const char *path, sb_discard_setup *s, char *err, size_t errlen);
/* The discard of design d under set-up s: sb_discard_init, then the output interval, the gap
 * rule, the dart and the values; each petal's design is validated (a message located at the
 * value that broke it when it came from a file). */
SB_API int sb_discard_build(const sb_discard_setup *s, const sb_design *d, sb_discard *c, char *err,
                            size_t errlen);

/* ---- uncertainty files: distributions of inputs ---- */

typedef enum { SB_DIST_NORMAL = 0, SB_DIST_UNIFORM = 1, SB_DIST_TRUNCNORMAL = 2 } sb_dist_kind;

typedef struct sb_dist {
    sb_dist_kind kind;
    double mean, sd;   /* normal, truncated normal (of the parent normal) */
    double lo, hi;     /* uniform, truncated normal bounds (-INFINITY / INFINITY: none) */
    int centred;       /* normal, truncated normal: the mean is the key's nominal value x0 */
    double half_width; /* uniform: > 0 for [x0 - half_width, x0 + half_width] */
} sb_dist;

/* The value of quantile u in (0, 1) of the distribution (inverse CDF; the truncated normal
 * through the upper tail when its bounds lie above the mean, for accuracy); x0 is the key's
 * nominal value (used when centred or given by half_width). */
SB_API double sb_dist_quantile(const sb_dist *d, double x0, double u);
SB_API const char *sb_dist_name(sb_dist_kind k);

/* One uncertain input: a key (a design key, a dart key, or initial.* per petal) with a
 * distribution, shared by every petal (petal = -1, one dimension), one petal's own (petal =
 * K-1, one dimension) or independent per petal (per_petal, npetals dimensions). */
typedef struct sb_uq_input {
    char key[96];
    sb_dist dist;
    int petal;     /* -1: shared (or per_petal) */
    int per_petal; /* one independent draw per petal */
    int line;      /* in the file, for messages */
    int col;       /* the input's column there */
} sb_uq_input;

typedef enum { SB_SAMPLING_SOBOL = 0, SB_SAMPLING_LHS = 1 } sb_sampling;

#define SB_UQ_MAX_INPUTS 64
#define SB_UQ_MAX_DIMS 64
#define SB_UQ_MAX_OUTPUTS 32

typedef struct sb_uq_spec {
    char name[SB_NAME_MAX];
    char source[SB_PATH_MAX];
    char design_path[SB_PATH_MAX]; /* resolved against the file's folder */
    sb_design design;              /* the nominal design */
    sb_discard_setup setup;        /* the discard's set-up and fixed values */
    size_t ninputs;
    sb_uq_input input[SB_UQ_MAX_INPUTS];
    sb_sampling sampling;
    long samples;    /* N (base sample size) */
    uint64_t seed;   /* LHS permutations; Sobol digital shift (0: the plain sequence) */
    int sensitivity; /* Saltelli sensitivity indices wanted */
    long bootstrap;  /* bootstrap resamples of the indices' confidence intervals */
    double confidence;
    size_t noutputs; /* outputs of the sensitivity analysis */
    char output[SB_UQ_MAX_OUTPUTS][96];
    /* not from the file: the stop flag every discard of the spec polls (NULL: none; load sets
     * NULL). A row it stops is left with status SB_ERR_INTERRUPTED and NAN values. */
    const atomic_int *stop;
} sb_uq_spec;

/* Parses and validates an uncertainty file (and the design it names): "FILE:LINE:COL: error:
 * FIELD: ..." on bad input (SB_ERR_INPUT). */
SB_API int sb_uq_spec_load(const char *path, sb_uq_spec *s, char *err, size_t errlen);
/* Refuses a study whose draws reach outside their keys' ranges about s->design (the file's,
 * or the one that replaced it): a uniform's ends (exact), a truncated normal's bounds or mean
 * +- 6 sd, a normal's mean +- 6 sd, for every petal an input applies to. SB_OK, or
 * SB_ERR_INPUT with "FILE:LINE:COL: error: inputs[N].PARAM: the DIST draws reach KEY = V: V out
 * of range (allowed: RANGE, as KEY...)". sb_uq_study_begin makes the same check; a robust
 * objective, whose design changes with each candidate, does not (a draw outside the range is
 * a failed sample there). */
SB_API int sb_uq_spec_check(const sb_uq_spec *s, char *err, size_t errlen);
/* The dimensions of the input space for a discard of npetals petals (a per-petal input counts
 * npetals) and, for dimension dim, its input index, its petal (-1: shared) and a label
 * ("initial.q_degps[petal2]"). */
SB_API size_t sb_uq_dims(const sb_uq_spec *s, int npetals);
SB_API int sb_uq_dim_info(const sb_uq_spec *s, int npetals, size_t dim, size_t *input, int *petal,
                          char *label, size_t len);

/* The discard at unit point u (sb_uq_dims values in (0, 1)): the nominal discard (sb_discard_build
 * of the spec's set-up on its design) with each input set to its quantile; each input whose
 * mean is not given is centred on the nominal value (nominal's); c polls the spec's stop flag.
 * Petal designs are validated: SB_ERR_INPUT names the petal and the inputs' values when one is not
 * physical. */
SB_API int sb_uq_discard_at(const sb_uq_spec *s, const sb_discard *nominal, const double *u,
                            sb_discard *c, char *err, size_t errlen);

/* ---- sampling of the unit hypercube ---- */

/* Fills u (n rows x dims) with points in (0, 1): the Sobol sequence (GSL's Antonov-Saleev
 * Gray-code generator, dims <= 40), its first point (1/2, ..., 1/2) first, digitally shifted
 * by a 30-bit mask per dimension drawn from seed when seed != 0 (then each point is centred in
 * its cell of 2^-30); or a Latin hypercube from seed (one point in each of the n strata of
 * every dimension, strata permuted independently, uniform inside). SB_ERR_INPUT for dims
 * beyond the generator. */
SB_API int sb_unit_points(sb_sampling m, uint64_t seed, size_t n, size_t dims, double *u, char *err,
                          size_t errlen);
#define SB_SOBOL_MAX_DIMS 40

/* ---- statistics ---- */

typedef struct sb_stats {
    size_t n;                      /* finite values used */
    size_t nmissing;               /* NAN values (separation not reached, failed samples) */
    double mean, sd;               /* sd with n - 1 */
    double p5, p50, p95, min, max; /* percentiles by linear interpolation (Hyndman-Fan type 7) */
} sb_stats;

/* Statistics of the finite values of x[0], x[stride], ... (n values). */
SB_API void sb_stats_compute(const double *x, size_t n, size_t stride, sb_stats *st);

/* ---- variance-based sensitivity: Saltelli's scheme ---- */

/* The Saltelli matrices from a 2 dims-dimensional unit sample (n rows): A = its first dims
 * columns, B = the last dims, and the k-th evaluation block of row j is
 *   block 0: A_j,  block 1: B_j,  block 2 + i: A_j with column i from B_j.
 * Fills x (n (dims + 2) rows x dims, row j (dims + 2) + block). */
SB_API void sb_saltelli_points(const double *u2, size_t n, size_t dims, double *x);

typedef struct sb_sobol_index {
    double S1, ST;       /* first-order (Saltelli 2010), total (Jansen 1999) */
    double S1_lo, S1_hi; /* bootstrap percentile interval */
    double ST_lo, ST_hi;
} sb_sobol_index;

/* First-order and total indices of each of the dims inputs from the evaluations y of the
 * Saltelli points (y[j (dims + 2) + block]); rows with a NAN in any block are left out
 * (*nused rows are used). V is the variance of f over the A and B rows. With V = 0 every index
 * is NAN. nboot resamples of the rows (seeded) give the intervals at the confidence level
 * (0 resamples: intervals NAN). SB_ERR_NOMEM or SB_OK. */
SB_API int sb_sobol_indices(const double *y, size_t n, size_t dims, long nboot, double confidence,
                            uint64_t seed, sb_sobol_index *idx, size_t *nused, double *variance);

/* ---- a study: the spec evaluated over a sample (phase 2's robust objectives use this) ---- */

typedef struct sb_uq_table {
    size_t nrows, nout;
    char **names;   /* nout output names (sb_discard_metric_names) */
    double *values; /* nrows x nout; NAN for a missing value, a failed row all NAN */
    int *status;    /* nrows: SB_OK or the failure status */
    char **message; /* nrows: NULL or the failure message */
} sb_uq_table;

/* Evaluates the discards of design (NULL: the spec's design) under spec at the nrows unit
 * points u (nrows x dims, dims = sb_uq_dims), on jobs threads; results in row order, the same
 * to the digit whatever jobs is. Passing the same u for several designs gives common random
 * numbers. A row whose discard fails is recorded (status, message) and is not an error of the
 * study. progress (may be NULL) is called from the workers under a lock with the rows done
 * (a row a stop left, status SB_ERR_INTERRUPTED, is not done and not counted).
 * SB_OK, SB_ERR_NOMEM, or SB_ERR_INPUT when the design cannot make a discard. */
SB_API int sb_uq_evaluate(const sb_uq_spec *s, const sb_design *design, const double *u,
                          size_t nrows, int jobs,
                          void (*progress)(size_t done, size_t total, void *ud), void *ud,
                          sb_uq_table *t, char *err, size_t errlen);
SB_API void sb_uq_table_free(sb_uq_table *t);
/* The column of name, or -1. */
SB_API int sb_uq_table_column(const sb_uq_table *t, const char *name);

/* ---- the study's outputs (`sabot uncertainty`) ---- */

typedef struct sb_uq_study {
    const sb_uq_spec *spec;
    int npetals;
    size_t dims, n; /* base sample size */
    double *u;      /* the unit points: n x dims (statistics) or n (dims + 2) x dims (Saltelli) */
    sb_uq_table table;
    int saltelli;
    /* sensitivity, per spec output (NULL when not computed) */
    sb_sobol_index *idx; /* noutputs x dims */
    size_t *nused;
    double *variance;
    double wall_time;
    int jobs;
    /* of the study's inputs (sb_uq_study_begin): the texts of the uncertainty and design files
     * (s->source, s->design_path; empty when unreadable), the sampling, seed, sample size and
     * sensitivity. summary.json's "fingerprint"; a resume needs the same. */
    uint64_t fingerprint;
} sb_uq_study;

/* Runs the study of spec: n samples (statistics) or the Saltelli design of n base rows. */
SB_API int sb_uq_study_run(const sb_uq_spec *s, long n, int jobs,
                           void (*progress)(size_t done, size_t total, void *ud), void *ud,
                           sb_uq_study *st, char *err, size_t errlen);
SB_API void sb_uq_study_free(sb_uq_study *st);
/* The rows of the statistics sample (the A rows of a Saltelli design): row r of the sample is
 * table row sb_uq_study_row(st, r). */
SB_API size_t sb_uq_study_row(const sb_uq_study *st, size_t r);
/* The same study in steps, for a caller that runs the rows itself (a campaign's tasks):
 * begin makes the points and an empty table (every row status SB_ERR_INTERRUPTED, values
 * NAN); eval_rows runs rows [r0, r1) on the calling thread (disjoint ranges may run on
 * different threads at once; a row's result depends only on its index); end computes the
 * indices and the wall time. sb_uq_study_run is begin, every row on jobs threads, end. */
SB_API int sb_uq_study_begin(const sb_uq_spec *s, long n, sb_uq_study *st, char *err,
                             size_t errlen);
SB_API size_t sb_uq_study_nrows(const sb_uq_study *st);
SB_API int sb_uq_study_eval_rows(sb_uq_study *st, size_t r0, size_t r1, char *err, size_t errlen);
SB_API int sb_uq_study_end(sb_uq_study *st, char *err, size_t errlen);
/* After begin (and a resume): the rows not done yet (status SB_ERR_INTERRUPTED) on jobs
 * threads, progress (may be NULL) counting them as sb_uq_evaluate does. sb_uq_study_run is
 * begin, this, end. */
SB_API int sb_uq_study_eval_pending(sb_uq_study *st, int jobs,
                                    void (*progress)(size_t done, size_t total, void *ud), void *ud,
                                    char *err, size_t errlen);
/* The resume of an interrupted study (`sabot uncertainty --resume`): after begin, the rows that
 * an earlier run of the same study wrote into dir with status ok (dir/samples.csv, as
 * sb_uq_write_files writes it: its values at 17 digits, read back to the same doubles) are
 * taken into st's table; the others stay to be evaluated (sb_uq_study_eval_pending), so the
 * resumed study's tables are those of an uninterrupted run. *kept: the rows taken. Refused with
 * SB_ERR_INPUT, the file and what differs named, when dir's study is not this one: its
 * summary.json's fingerprint differs (another uncertainty or design file, sampling, seed,
 * sample size or sensitivity), or samples.csv's columns, rows or points differ; SB_ERR_IO
 * when a file cannot be read. */
SB_API int sb_uq_study_resume(sb_uq_study *st, const char *dir, size_t *kept, char *err,
                              size_t errlen);
/* Over the statistics rows: the fraction of the successful rows where output name is > 0
 * (NAN when none succeeded; *nok: those rows, may be NULL), and the statistics of output name
 * (SB_ERR_INPUT for an unknown name, SB_ERR_NOMEM). */
SB_API double sb_uq_study_probability(const sb_uq_study *st, const char *name, size_t *nok);
/* The probability of failure of a margin: the fraction of the successful rows where output
 * name is < 0, over the rows where it is not NaN (a margin not computed: a design without a
 * launch section); NAN when there are none (*nok: those rows, may be NULL). With
 * sabot_strength_margin: P(the weakest petal yields at launch). */
SB_API double sb_uq_study_failure(const sb_uq_study *st, const char *name, size_t *nok);
SB_API int sb_uq_study_stats(const sb_uq_study *st, const char *name, sb_stats *out);
/* The statistics as text (one line per output) to f: what the command prints. */
SB_API void sb_uq_print_summary(const sb_uq_study *st, FILE *f);

/* ---- output folders: what `sabot discard --out DIR` and `sabot uncertainty --out DIR` write ----
 *
 * A discard's files: DIR/petalK.csv (the trajectory.csv columns of each petal),
 * DIR/dart_force.csv and DIR/summary.json. A study's: DIR/samples.csv, statistics.csv,
 * convergence.csv, summary.json, and with the sensitivity sobol_indices.csv and
 * sobol_indices.md. DIR is an output set as for sb_run_write_outputs (output.h,
 * docs/reliability.md): created with its parents if missing, locked while it is written, its
 * set listed in DIR/.sabot-outputs, and the new set swapped in whole, so that a failure or a kill
 * leaves the old set or the new one, never a mix. Refused (SB_ERR_INPUT, DIR named): a DIR with
 * the results of an earlier run (of any command) unless force != 0, then replaced whole; a DIR
 * with files sabot did not write unless force != 0, then left alone (the same files); even with
 * force, a folder that is not sabot's inside DIR or a file that is not sabot's under a name the
 * set writes (its files and the figures of plot.h's sb_plot_discard, discard.svg and
 * discard.png, or of sb_plot_uncertainty); and a DIR in use by another sabot process (its pid
 * named). */

/* Writes the set in one call: open, commit (no extra files), close. SB_OK, or an error with
 * the path in err. */
SB_API int sb_discard_write_outputs(const sb_discard *c, const sb_discard_result *res,
                                    const char *dir, int force, char *err, size_t errlen);
SB_API int sb_uq_write_outputs(const sb_uq_study *st, const char *dir, int force, char *err,
                               size_t errlen);

/* The same in steps, for a caller that takes the folder before the computation, so that a
 * refusal costs none, and that adds its own files to the set (what the commands do with their
 * figures): open checks and locks dir (the refusals above) and gives the set in *out (NULL on
 * failure); commit writes the discard's (or the study's) files into the set's staging folder,
 * calls extra (NULL: none) to add more there, and swaps the set in (on failure DIR keeps its
 * earlier set, and err names the file under DIR, not the staging folder); close releases the
 * lock and frees the set (NULL allowed); a set closed without a commit writes nothing. A set is
 * committed by the commit of its own kind (the other: SB_ERR_INPUT). */
typedef struct sb_robust_output sb_robust_output;
/* Files a caller adds to a set: written into dir (the staging folder, which holds the set's
 * files already; everything in it becomes the set's), ud as given to the commit. SB_OK, or a
 * status with err filled: the set is then not committed. */
typedef int (*sb_robust_extra_fn)(const char *dir, void *ud, char *err, size_t errlen);
SB_API int sb_discard_output_open(const char *dir, int force, sb_robust_output **out, char *err,
                                  size_t errlen);
SB_API int sb_discard_output_commit(sb_robust_output *o, const sb_discard *c,
                                    const sb_discard_result *res, sb_robust_extra_fn extra,
                                    void *ud, char *err, size_t errlen);
SB_API int sb_uq_output_open(const char *dir, int force, sb_robust_output **out, char *err,
                             size_t errlen);
SB_API int sb_uq_output_commit(sb_robust_output *o, const sb_uq_study *st, sb_robust_extra_fn extra,
                               void *ud, char *err, size_t errlen);
SB_API void sb_robust_output_close(sb_robust_output *o);

/* The files alone into an existing folder dir as they are, without the checks, the lock and
 * the manifest of a set (each written atomically on its own): for a folder inside a set the
 * caller owns (a campaign's study folder). */
SB_API int sb_discard_write_files(const sb_discard *c, const sb_discard_result *res,
                                  const char *dir, char *err, size_t errlen);
SB_API int sb_uq_write_files(const sb_uq_study *st, const char *dir, char *err, size_t errlen);
/* A discard's summary.json as JSON text (its set-up, dart, outputs and each petal's run summary),
 * compact, or indented with pretty != 0: what `sabot discard --json` prints. Returns a malloc'd
 * string the caller frees, or NULL when out of memory. */
SB_API char *sb_discard_summary_text(const sb_discard *c, const sb_discard_result *res, int pretty);

/* The figures of a discard and of an uncertainty study are plot.h's (sb_plot_discard,
 * sb_plot_uncertainty; library sabot_plot). */

#ifdef __cplusplus
}
#endif

#endif
