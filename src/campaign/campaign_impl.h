/* campaign_impl.h: the private model of src/campaign/ (a study, a campaign, the state of one
 * run, its tasks) and the functions its files share. Not installed: nothing outside
 * src/campaign/ includes it. What a study kind does is a table of operations (study_kind.h),
 * one per kind in its own file; the files below call a kind only through s->ops.
 * Files, the lower first (a file calls only files listed before it, so no circle):
 *   camp_log.c (the run's log lines), study_kinds.c (the kinds' names), sampling.c (grid and
 *   Latin-hypercube points), journal_table.c, journal_pack.c, journal_read.c, journal.c (the
 *   resume journal: its records and hash table, their byte form for MPI, its lines read back
 *   and checked, the file; journal_rec.h),
 *   strategy.c (the global sample, the polishes' starts, the sensitivities), tables.c
 *   (history.csv, design files, a front's tables), diagnostics.c, results.c (the results as
 *   C structs), reports.c (campaign.csv, campaign.md, sensitivity.csv), summary.c
 *   (summary.json), study.c (a study's optimizers and evaluation callback, the run of one
 *   task), pool.c (the thread pool), phases.c (the tasks of each phase), study_file.c (the
 *   campaign-file rows every objective study shares), study_outputs.c (an objective study's
 *   files), pareto.c (the epsilon-constraint method);
 *   the kinds: study_optimize.c, study_parameter.c, study_pareto.c, uq_campaign.c;
 *   campaign.c (public entry points, the run of a campaign), campaign_file.c (the
 *   campaign-file parser and the table of kinds), mpi_campaign.c (MPI);
 *   and apart, calling none of them: compare.c (the comparison table, compare.h).
 * The clock, RNG and hash are core/util.h.
 * Depends on campaign.h, optimizer.h, objective.h, fsutil.h, pthreads. */
#ifndef SB_CAMPAIGN_IMPL_H
#define SB_CAMPAIGN_IMPL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "core/fsutil.h"
#include "core/outset.h"
#include "core/yamlutil.h"
#include "core/util.h"
#include "sabot/campaign.h"
#include "sabot/optimizer.h"

#define CAMP_JOURNAL_NAME "journal.jsonl" /* DIR/journal.jsonl, the resume journal */
#define MAX_PARAM_VARS 16
#define MAX_PARAM_POINTS 10000
#define SENS_MAX_VARS 64 /* the variables of an objective (objective_impl.h OBJ_MAX_VARS) */
#define KEY_MAX 96
#define MAX_FRONT                                                                                  \
    128                   /* Pareto phases (2 ends + at most 100 bounds, or 3 ends + a grid of at  \
                           most 10 x 10) and front points */
#define FRONT_GRID_MAX 10 /* points of a 3-metric front: points x points bounded runs */
#define LOG_EVERY 10      /* a progress line every this many evaluations */
/* The phases of a run (the task pool runs one after the other; MPI: one round each):
 *   1 baselines; the global sample (sample-polish) or the starts; parameter points; a front's
 *     sample or its two ends
 *   2 the polishes from the best sample points; a front's end polishes or its bounded runs
 *   3 the re-evaluation of each optimum; a front's bounded runs (sample-polish)
 *   4 the finite-difference sensitivities at each study's best point */
#define CAMP_NPHASES 4
/* Task numbers of a Pareto phase p's start j: p + PARETO_STRIDE j. */
#define PARETO_STRIDE 1000
#define CONTACT_METRIC "contact_time_s"
#define SEPARATION_METRIC "separation_distance_m"

/* FNV-1a offset basis: the start of the journal's and the fingerprint's hashes (core/util.h) */
#define CAMP_HASH_INIT 0xcbf29ce484222325ull

/* ---- the model ---- */

struct crun;
struct study;
typedef struct journal journal;

/* The evaluation callback of every optimizer of a study: journal replay, the evaluation
 * itself (inner), journal append, progress. */
typedef struct eval_ctx {
    struct crun *run;
    struct study *s;
    sb_eval_fn inner;
    void *inner_ud;
    size_t nvars, nmetrics, ncons;
} eval_ctx;

/* A phase of a front of n metrics M1 .. Mn (front_metrics): 0 .. n-1 the ends, min M(p+1);
 * >= n bounded: min M1 with M(k+2) <= eps[k] (NAN: no bound on that metric). */
typedef struct pareto_phase {
    struct study *s;
    int phase;
    double eps[SB_PARETO_MAX_METRICS - 1];
} pareto_phase;

/* The metrics of a front (pareto.c, from the objective's pareto section): their names, indices
 * among the recorded metrics, scales and values counted when not reached (their terms'), and
 * the names of the bounds' margins. */
typedef struct front_metrics {
    int n; /* 2 or 3 */
    const char *name[SB_PARETO_MAX_METRICS];
    int idx[SB_PARETO_MAX_METRICS];
    double scale[SB_PARETO_MAX_METRICS];
    int has_nr[SB_PARETO_MAX_METRICS];
    double nr[SB_PARETO_MAX_METRICS];
    char bound_name[SB_PARETO_MAX_METRICS - 1][SB_PARETO_NAME_MAX + 8];
} front_metrics;

/* What a front says (pareto.c): whether its metrics conflict, in one sentence, and its
 * measures (front.h): the hypervolume against the reference point (the file's or the nadir +
 * 10 % of each range), normalised to [ideal, reference], the spread and the knee. */
typedef struct front_verdict {
    int tradeoff;
    char text[1024];
    double ref[SB_PARETO_MAX_METRICS];
    const char *ref_source; /* "file" or "nadir+10%" */
    double hv, hv_norm, spread;
    int knee; /* index in the front, -1: none */
} front_verdict;

/* The sensitivities at a study's best point (strategy.c): for each variable its step, its
 * scheme and two evaluations (at +-h for central, +h and +2h forward, -h and -2h backward).
 * The first-order one-sided schemes are what a planned one becomes when a point of it is not
 * ok (infeasible, as the step across an active geometric constraint is, or failed): the
 * difference between x and the ok point at distance h. */
typedef enum {
    SENS_CENTRAL = 0,
    SENS_FORWARD = 1,
    SENS_BACKWARD = 2,
    SENS_FORWARD1 = 3, /* (f(x + h) - f(x)) / h */
    SENS_BACKWARD1 = 4 /* (f(x) - f(x - h)) / h */
} sens_scheme;
typedef struct sens_plan {
    const sb_eval *at; /* the best point's record (its metrics are f(x)) */
    const sb_optimizer *shape;
    size_t nvars;
    double step[SENS_MAX_VARS];
    sens_scheme scheme[SENS_MAX_VARS];
    double f0;     /* the file's objective at the best point */
    double *x;     /* 2 nvars points, nvars values each */
    sb_eval *recs; /* their records */
    size_t npts;
} sens_plan;

/* The diagnostics of a study (diagnostics.c), what summary.json and the tables report. */
typedef struct diag {
    size_t nbound;
    int bound_var[SENS_MAX_VARS];
    int bound_upper[SENS_MAX_VARS]; /* 1: at its upper bound, 0: lower */
    size_t nactive;
    int active_con[128];
    int flat;             /* every evaluation of the search gave the same objective */
    int flat_start[1024]; /* per start of the optimizer (optimize): the same */
    double fmin, fmax;    /* the range of the search's status-ok objectives */
    size_t nok;
    double failed_fraction, infeasible_fraction;
    char explanation[1024]; /* the NLopt result, in words */
    char best_from[128];    /* where the best point came from ("polish 2", "sample", ...) */
} diag;

/* A point of a Pareto front: the best feasible record of a phase. */
typedef struct front_pt {
    int phase;
    const sb_eval *ev;
    double v[SB_PARETO_MAX_METRICS]; /* the front's metrics, as counted (if_not_reached) */
    int reached[SB_PARETO_MAX_METRICS];
    double f; /* the objective file's weighted objective at the point (NAN: none) */
} front_pt;

struct uqc; /* an uncertainty study (uq_campaign.c) */

typedef struct sbi_study_ops sbi_study_ops; /* a kind's operations (study_kind.h) */

typedef struct study {
    char name[SB_NAME_MAX];
    sb_study_kind kind;
    const sbi_study_ops *ops; /* its kind's: set with the kind, before anything the kind makes */
    char obj_path[SB_PATH_MAX];
    sb_objective *obj;
    /* overrides from the campaign file (< 0: the objective's); starts: the polishes of a
     * sample-polish objective */
    int starts, maxeval, sample_points;
    long seed;
    int strategy; /* the objective's (sb_strategy) */
    int polish;   /* sample-polish: local searches (of each end of a front) */
    int nsample;  /* sample-polish: points of the global sample */
    /* parameter study */
    int lhs, npoints;
    size_t npv;
    char pkeys[MAX_PARAM_VARS][KEY_MAX];
    double plo[MAX_PARAM_VARS], phi[MAX_PARAM_VARS];
    int pgrid[MAX_PARAM_VARS];
    /* pareto */
    int points;
    front_metrics fm;
    /* runtime */
    sb_optimizer *ev_opt; /* evaluator: the objective's shape (baseline, parameter points) */
    eval_ctx ev_ctx;
    sb_optimizer *opt; /* optimize */
    eval_ctx opt_ctx;
    sb_eval base;
    int has_base;
    double *pts; /* parameter points, npts x npv; or the global sample, npts x nvars */
    sb_eval *prec;
    size_t npts;
    sens_plan sens; /* the sensitivities at the best point */
    int has_sens;
    sb_optimizer **ph; /* pareto phases */
    pareto_phase *pp;
    eval_ctx *pctx;
    int nph, nph_run;
    atomic_size_t nevals;   /* for progress lines: evaluations (rows) done, replayed or not */
    atomic_size_t nfresh;   /* those computed by this run (not replayed): the rate of the ETA */
    _Atomic double t_start; /* when its first task began (0: not yet): the ETA's origin */
    int failed, interrupted;
    char message[1024];
    double t_end;
    /* results (results.c), filled after the run from the records above */
    sb_study_result res;
    int has_res;               /* res is published (sb_campaign_study_result) */
    const sb_optimizer *shape; /* names of the variables and metrics of the best point */
    const sb_eval *best_ev;    /* the reported record of the best point (NULL: none) */
    const sb_eval *best_rec;   /* optimize: the best record (best_ev is its re-evaluation) */
    int best_start, best_id;   /* optimize: its start; its history.csv row (-1: none) */
    front_pt front[MAX_FRONT]; /* pareto: the non-dominated points, by their first metric */
    int nfront, front_best;    /* front_best: the point reported as best (-1: none) */
    front_verdict fv;
    const char **res_names; /* res.var_names then res.metric_names (one block) */
    int *res_not_reached;
    char *summary_text;
    diag dg;
    const char **dg_names; /* res.at_bound_vars, at_bound_sides, active_constraints,
                              active_kinds (one block) */
    double *sens_obj;      /* d objective / d variable at the best point (res) */
    struct uqc *uq;        /* kind uncertainty: its file, sample and rows (obj is NULL) */
} study;

/* The scale of margin i of a study's optimizers: the objective's, or a front's bound's (the
 * bounded metric's scale). */
static inline double sbi_study_con_scale(const study *s, size_t i)
{
    size_t nobj = sb_objective_ncons(s->obj);
    return i < nobj ? sb_objective_con_scale(s->obj, i) : s->fm.scale[1 + (i - nobj)];
}

struct sb_campaign {
    char name[SB_NAME_MAX];
    char path[SB_PATH_MAX];
    char *text;
    study *studies;
    size_t n;
    int single;
    int maxeval; /* the budget sb_campaign_set_maxeval set on every study (0: the files') */
};

/* The options of a run beyond sb_campaign_opts (the MPI rounds, mpi_campaign.c). */
typedef struct camp_hooks {
    /* task filter: task `index` of `phase` (1 .. CAMP_NPHASES, in the order of the run) runs
     * only when keep returns non-zero; skipped tasks leave their records empty. NULL: every
     * task */
    int (*keep)(int phase, size_t index, void *ud);
    void *keep_ud;
    /* the journal to answer from and add to (borrowed), instead of DIR/journal.jsonl; the
     * caller has made DIR and checked it for results */
    journal *jr;
    int no_outputs; /* compute only: no folder, no file, no result */
    /* answer from jr only: an evaluation it does not hold ends interrupted, as in a run that was
     * stopped (the last MPI round after a signal to any rank) */
    int replay_only;
    /* the output folder, opened by the caller (sbi_camp_outset_open; borrowed): the outputs go to
     * its staging folder and are committed; NULL: sbi_camp_run opens and closes its own */
    sb_outset *os;
} camp_hooks;

/* The state of one sb_campaign_run. */
typedef struct crun {
    sb_campaign *c;
    const sb_campaign_opts *o;
    journal *jr;
    double t0;
    pthread_mutex_t log_mu;
    int (*keep)(int phase, size_t index, void *ud);
    void *keep_ud;
    int replay_only; /* camp_hooks' */
} crun;

/* camp_log.c: a line "sabot: ..." on the run's log (o->log; none when NULL), one at a time. */
void sbi_camp_log(crun *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* study_kinds.c: the kinds' words ("optimize", ...; NULL-terminated), indexed by sb_study_kind:
 * the campaign file's kind field, summary.json's and campaign.csv's kind. */
#define SBI_NKINDS 4
extern const char *const sbi_study_kind_words[SBI_NKINDS + 1];

/* campaign.c */
int sbi_camp_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, const camp_hooks *h,
                 char *err, size_t errlen);
/* The campaign's output folder (core/outset.h): locked, checked for the run's mode (o->resume,
 * o->force) and the names it writes (campaign.csv, the journal and the studies' folders; a flat
 * study's files), with its staging folder. */
int sbi_camp_outset_open(const sb_campaign *c, const char *dir, const sb_campaign_opts *o,
                         sb_outset **os, char *err, size_t errlen);
uint64_t sbi_camp_fingerprint(const sb_campaign *c); /* of the files the campaign was built from */

/* study.c */
void sbi_study_clear(study *s); /* drops what a run made (optimizers, records, results) */
/* One evaluation (an objective's, or a row of an uncertainty table) of s done; fresh: computed
 * by this run, not replayed from the journal. Every LOG_EVERY of them a progress line: the
 * count, of the kind's budget where it has one, what (NULL: nothing), the time since the
 * study's first task began and the time left at the study's own rate. */
void sbi_study_progress(crun *r, study *s, int fresh, const char *what);
int sbi_study_prepare(crun *r, study *s, char *err, size_t errlen); /* clears, then its kind's */
/* An optimizer over the study's objective; extra: more constraints (a front's bounds). */
sb_optimizer *sbi_study_optimizer(crun *r, study *s, int extra, eval_ctx *ctx, sb_eval_fn inner,
                                  void *inner_ud, char *err, size_t errlen);

typedef enum { T_BASELINE, T_START, T_POINT, T_PHASE, T_FINAL, T_SENS } task_kind;
typedef struct task {
    study *s;
    task_kind kind;
    int k; /* start, point (of the parameter grid or of the sample), phase, sensitivity point */
    int j; /* T_PHASE: the phase's start */
    int status;
    char err[1024];
    double t_end;
} task;
void sbi_study_run_task(crun *r, task *t);
/* strategy.c: 1 when the study runs the sample-polish strategy: its kind searches
 * (ops->sample_polish) and its objective's method asks for it (s->strategy, set by prepare). */
int sbi_study_uses_sample(const study *s);

/* phases.c: the tasks of phase 1 .. CAMP_NPHASES of every study, after what the phases before
 * left (the polishes' start points, a front's bounds, the sensitivity points are set here, in
 * study order, single-threaded). */
int sbi_phase_tasks(crun *r, int phase, task **tasks, size_t *nt, char *err, size_t errlen);

/* strategy.c: the sample-polish strategy and the sensitivities.
 * The global sample of a study: the initial point, then a maximin Latin hypercube (the best
 * of SAMPLE_CANDIDATES by its smallest pairwise distance) into s->pts / s->prec. */
int sbi_strategy_sample(study *s);
/* The start points of o's starts: the best distinct records of recs (n) under score (NULL:
 * the record's objective and the optimizer's feasibility; else *ok says whether a record may
 * be chosen and the return value ranks it, lower first). */
typedef double (*score_fn)(const sb_eval *ev, void *ud, int *ok);
int sbi_strategy_starts(sb_optimizer *o, const sb_eval *recs, size_t n, score_fn score, void *ud,
                        char *err, size_t errlen);
/* The sensitivity points around the record at (of the optimizer shape), into s->sens. */
int sbi_strategy_sens_plan(study *s, const sb_optimizer *shape, const sb_eval *at, char *err,
                           size_t errlen);
/* The scheme variable j's derivatives use: the planned one, or the first-order one-sided
 * difference towards the ok point at distance h when the other point of the plan is not ok. */
sens_scheme sbi_strategy_scheme(const study *s, size_t j);
/* d q / d x_j of quantity q (0: objective, 1..nmetrics: metrics, then the margins) for
 * variable j, by sbi_strategy_scheme; NAN when no point at distance h is ok or a metric is not
 * reached at a point the scheme uses. */
double sbi_strategy_derivative(const study *s, size_t j, size_t q);
size_t sbi_strategy_nquantities(const study *s);
const char *sbi_strategy_quantity_name(const study *s, size_t q, char *buf, size_t len);
double sbi_strategy_quantity_value(const study *s, size_t q);
const char *sbi_sens_scheme_name(sens_scheme sc);
void sbi_strategy_clear(study *s);

/* pool.c: runs tasks on o->jobs threads (the calling one too), then folds their status into
 * their studies (failed, interrupted, message, t_end). */
void sbi_pool_run(crun *r, task *tasks, size_t n, int phase);

/* pareto.c */
int sbi_pareto_setup(study *s, char *err, size_t errlen); /* at load: metrics, scales, points */
int sbi_pareto_prepare(crun *r, study *s, char *err, size_t errlen); /* the two ends */
int sbi_pareto_bounds(crun *r, study *s, char *err, size_t errlen);  /* the bounded phases */
int sbi_pareto_front(const study *s, front_pt *out, int cap);
/* The SI unit of a front's metric from its name into u ("" dimensionless; units.h). */
void sbi_front_unit(const char *name, char *u, size_t len);
/* sample-polish: the start points of phase p's polishes from the study's sample. */
int sbi_pareto_polish_starts(study *s, int p, char *err, size_t errlen);
/* The front point with the lowest weighted objective of the file (-1: none); fills front and
 * its verdict s->fv. */
int sbi_pareto_best(study *s);

/* sampling.c: the points of a parameter study (grid or Latin hypercube) into s->pts. */
int sbi_sampling_points(study *s);
/* n points of a Latin hypercube in the unit cube of dim dimensions into u (n x dim), from the
 * generator state; perm: n entries of scratch. */
void sbi_lhs_unit(uint64_t *state, size_t n, size_t dim, size_t *perm, double *u);

/* journal.c: DIR/journal.jsonl, one JSON line per finished evaluation, keyed by (study, task,
 * evaluation index); a kill at any moment leaves whole lines and at most one torn last line.
 * Read back, it is an input like any other (journal_read.c): a torn last line (the bytes after
 * the last newline) is dropped; anything else that is not what the writer writes (a NUL byte,
 * a line that is not one record, a field out of its range, a key twice) refuses the resume
 * with SB_ERR_INPUT and one line "PATH:LINE: error: ...", and the file is left as it is. */
/* Opens dir's journal: replays an existing one (resume) or starts a new one. */
int sbi_journal_open(const char *dir, const sb_campaign *c, uint64_t fp, int resume, journal **out,
                     char *err, size_t errlen);
journal *sbi_journal_new(void); /* empty, attached to no file; NULL when out of memory */
void sbi_journal_close(journal *j);
/* fsyncs the lines written since the last fsync (sbi_journal_add syncs at most every 0.1 s). */
int sbi_journal_sync(journal *j, char *err, size_t errlen);
/* Reads the journal file path of campaign c (fingerprint fp) into j, every line checked (the
 * file is not changed: a torn last line is cut by sbi_journal_attach); *fresh = 1 when path
 * holds no whole line. */
int sbi_journal_load(journal *j, const char *path, const sb_campaign *c, uint64_t fp, int *fresh,
                     char *err, size_t errlen);
/* Appends from now on to path (fresh: emptied, then the header line), first writing the
 * records merged into j since its load. */
int sbi_journal_attach(journal *j, const char *path, const char *campaign, uint64_t fp, int fresh,
                       char *err, size_t errlen);
/* 1 when the journal answers ev (study, ev->task, ev->index, the same variables): ev filled;
 * 0 when it holds no such key; SB_ERR_INPUT when it holds it with other variables or another
 * table shape: the journal does not match the run, and from then on every replay and add
 * fails (sbi_journal_verdict says where). */
int sbi_journal_replay(journal *j, const char *study, size_t nvars, size_t nmetrics, size_t ncons,
                       sb_eval *ev);
/* A new evaluation: a line in the file (when attached), a record in the outbox (when
 * collecting). Thread-safe. */
int sbi_journal_add(journal *j, const char *study, const sb_eval *ev, size_t nvars, size_t nmetrics,
                    size_t ncons, char *err, size_t errlen);
/* A row of an uncertainty study as the journal keeps it, under the key (study,
 * JOURNAL_TASK_UQ_ROW, row): its unit point as the variables (checked on replay as an
 * evaluation's are), its outputs as the metrics (no reached flags, no margins), its sb_status
 * as the objective (0, or the negative code of its failure; the line's status is ok or
 * kernel-failure) and its failure message as the reason. */
#define JOURNAL_TASK_UQ_ROW (-10)
typedef struct jrow {
    int row;
    const double *u; /* dims values */
    size_t dims;
    double *values; /* nout outputs: read by add, filled by replay */
    size_t nout;
    int status;          /* SB_OK or the row's failure */
    const char *message; /* NULL or the failure; replay: the journal's copy (its lifetime) */
    double time_s;
} jrow;
int sbi_journal_add_row(journal *j, const char *study, const jrow *row, char *err, size_t errlen);
/* 1: row filled from the journal; 0: no such key; SB_ERR_INPUT: the key with another point
 * or table shape. */
int sbi_journal_replay_row(journal *j, const char *study, jrow *row);
size_t sbi_journal_entries(const journal *j);
size_t sbi_journal_replayed(const journal *j);
/* The bytes of the torn last line the load dropped (0: none) and its line number. */
size_t sbi_journal_torn(const journal *j, int *line);
/* After the phases of a run over j: SB_ERR_INPUT with the located reason when a replay found
 * the journal does not match the run, or, when the run is complete (every study asked for all
 * it needs: none failed, none interrupted, no task left out), when a record read from the file
 * answered nothing (an extra record). On a refusal the file is put back as the load found it
 * (what this run appended cut, a torn last line restored). SB_OK otherwise. */
int sbi_journal_verdict(journal *j, int complete, char *err, size_t errlen);
/* MPI: 1 when a replay found j (a rank's copy of the journal) does not match the run. */
int sbi_journal_mismatched(const journal *j);
/* MPI: the run was refused on another rank (its copy did not match): from now on nothing is
 * written to j, and j's file is put back as sbi_journal_load found it, as the verdict's refusal
 * puts it back (SB_ERR_IO, appended to err, when it cannot be). */
int sbi_journal_put_back(journal *j, char *err, size_t errlen);
/* MPI: from now on sbi_journal_add also packs each new record into the outbox, which
 * sbi_journal_take_outbox hands over (malloc'd, *len bytes; the outbox restarts empty;
 * thread-safe against sbi_journal_add) and sbi_journal_merge inserts into the table of another
 * rank's journal (the first answer of a key stands), writing each new one to that journal's file
 * when it is attached to one. The format is private to journal.c (native byte order: one build
 * on every rank). */
void sbi_journal_collect(journal *j);
char *sbi_journal_take_outbox(journal *j, size_t *len);
/* Every record of j packed as sbi_journal_take_outbox packs them. */
char *sbi_journal_pack_all(const journal *j, size_t *len);
int sbi_journal_merge(journal *j, const char *buf, size_t len, char *err, size_t errlen);

/* results.c */
int sbi_study_results(crun *r, study *s, char *err, size_t errlen); /* fills s->res */
void sbi_study_results_clear(study *s);
/* The best of a set of records (feasible first, then objective; first wins ties); -1: none. */
long sbi_records_best(const sb_optimizer *shape, const sb_eval *recs, size_t n, int *feasible,
                      double *viol);
/* The study's best point after the search (NULL: none): its record and shape. */
const sb_eval *sbi_study_best_point(study *s, const sb_optimizer **shape);
/* ok, flat, infeasible, interrupted, failed */
const char *sbi_study_status(const study *s);

/* diagnostics.c: fills s->dg from the records and the best point (sbi_study_results calls it), and
 * publishes it (with the sensitivities of the objective) in s->res. */
void sbi_study_diagnostics(study *s);
int sbi_study_publish_diagnostics(study *s);
/* NLopt's result in words (what it means for the point found). */
const char *sbi_nlopt_result_words(const char *name);

/* tables.c */
int sbi_camp_open_out(sb_atomic_file *af, const char *dir, const char *name, char *err,
                      size_t errlen);
int sbi_camp_close_out(sb_atomic_file *af, char *err, size_t errlen);
int sbi_write_history(const study *s, const char *dir, char *err, size_t errlen);
int sbi_write_design(const study *s, const double *x, const char *dir, const char *file,
                     const char *suffix, char *err, size_t errlen);
int sbi_write_pareto_tables(const study *s, const char *dir, char *err, size_t errlen);
/* A CSV field (quoted when needed) and a number (empty when NAN). */
void sbi_csv_text(FILE *f, const char *s);
void sbi_csv_num(FILE *f, double v, const char *fmt);
/* 1 for a metric the kernel may report not reached (separation_*): its history.csv and
 * campaign.csv cells are empty then, beside a METRIC_reached flag column. */
int sbi_metric_reachable(const char *name);

/* reports.c: campaign.csv and campaign.md; a study's sensitivity.csv. */
int sbi_write_campaign_csv(const sb_campaign *c, const char *dir, char *err, size_t errlen);
int sbi_write_sensitivity(const study *s, const char *dir, char *err, size_t errlen);
/* history.csv ids: the baseline is row 0, the evaluations count from 1. */
#define HISTORY_FIRST_ID 1

/* summary.c: builds summary.json from the results and the records, publishes s->res (with
 * its text) and writes DIR/summary.json. */
int sbi_write_summary(study *s, const char *dir, char *err, size_t errlen);

#endif
