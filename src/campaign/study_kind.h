/* study_kind.h: a study kind as a table of operations. Each kind has one const sbi_study_ops in
 * its own file (study_optimize.c, study_parameter.c, study_pareto.c, uq_campaign.c), and
 * campaign_file.c looks it up by kind when it loads a study; from then on the generic code
 * (campaign.c, phases.c, study.c, results.c, diagnostics.c, tables.c, reports.c, summary.c)
 * calls the kind only through s->ops, never by comparing kinds, and no file below the kinds
 * depends on one. Also the pieces the three kinds over an objective file are built from: their
 * campaign-file rows (study_file.c), the task lists (phases.c), the shared parts of their
 * preparation and tasks (study.c), history.csv's rows (tables.c), summary.json's parts
 * (summary.c) and their outputs (study_outputs.c).
 * Depends on campaign_impl.h, core/keytable.h. */
#ifndef SB_STUDY_KIND_H
#define SB_STUDY_KIND_H

#include "campaign/campaign_impl.h"
#include "core/keytable.h"

struct json_t; /* jansson's (summary.c, the kinds' summaries) */

/* A growing list of tasks (phases.c). */
typedef struct sbi_tasks {
    task *t;
    size_t n, cap;
} sbi_tasks;

/* history.csv being written (tables.c): its file, the next row id and the margin columns. */
typedef struct sbi_hist {
    FILE *f;
    int id;
    size_t ncm;
} sbi_hist;

struct sbi_study_ops {
    sb_study_kind kind;
    int sample_polish; /* 1: the kind searches, by its objective's strategy (sample-polish or
                          starts); 0: it evaluates points it is given */
    /* The study's mapping studies[idx] of the campaign file (ctx "studies[IDX]"; dir: the
     * file's folder); its kind is read and s->kind, s->ops set. */
    int (*parse)(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx, const char *ctx,
                 study *s, char *err, size_t errlen);
    /* sb_campaign_single: the kind's checks and defaults of a study over the objective s->obj
     * alone (or its refusal, for a kind that needs a campaign file). */
    int (*single)(study *s, char *err, size_t errlen);
    uint64_t (*hash)(const study *s, uint64_t h);                /* the fingerprint of its files */
    void (*set_stop)(study *s, const atomic_int *stop);          /* what the study's runs poll */
    int (*prepare)(crun *r, study *s, char *err, size_t errlen); /* after sbi_study_clear */
    /* The study's tasks of phase 1 .. CAMP_NPHASES into l, from what the phases before left
     * (single-threaded, in study order; a study that failed or was interrupted is not asked
     * after phase 1). */
    int (*tasks)(crun *r, study *s, int phase, sbi_tasks *l, char *err, size_t errlen);
    int (*point)(crun *r, study *s, int k, char *err, size_t errlen); /* task T_POINT k */
    size_t (*budget)(const study *s); /* evaluations, for progress lines (NULL: not known) */
    /* The results and files of the study in dir (its folder, made here), after the phases. */
    int (*outputs)(crun *r, study *s, const char *dir, char *err, size_t errlen);
    /* The names of campaign.csv's columns the study may fill: its variables (metrics 0) or its
     * metrics (1), into out (when not NULL); returns their number. */
    size_t (*columns)(const study *s, int metrics, const char **out);
    void (*free)(study *s); /* what parse made beyond the objective (NULL: nothing) */

    /* The parts of the kinds over an objective file (NULL for the others): */
    void (*results)(study *s); /* the best point, algorithm and counts into s->res, s->best_* */
    const sb_eval *(*best_point)(study *s, const sb_optimizer **shape); /* after the search */
    void (*best_from)(const study *s, char *buf, size_t len); /* "polish 2", "point 3", ... */
    void (*history)(sbi_hist *h, const study *s);             /* history.csv's rows of the search */
    int (*tables)(const study *s, const char *dir, char *err, size_t errlen); /* NULL: none */
    struct json_t *(*summary)(const study *s); /* summary.json before its diagnostics */
};

/* The kinds (their files). */
extern const sbi_study_ops sbi_optimize_ops;    /* study_optimize.c */
extern const sbi_study_ops sbi_parameter_ops;   /* study_parameter.c */
extern const sbi_study_ops sbi_pareto_ops;      /* study_pareto.c */
extern const sbi_study_ops sbi_uncertainty_ops; /* uq_campaign.c */

/* ---- study_file.c: the campaign-file rows of a study over an objective file ---- */

/* A study's fields, as its kind's key table reads them. kind is read first, by hand (it picks
 * the table), and again by the table, which lists it among the allowed words in its place. */
typedef struct study_row {
    char name[SB_NAME_MAX];
    int kind;
    char objective[SB_PATH_MAX];
    int starts, maxeval; /* -1: the objective's */
    int sample_points;   /* -1: the objective's */
    long seed;           /* -1: the objective's */
    int points;          /* pareto: bounds; lhs: points (0: not given) */
    int sampling;        /* parameter: 0 grid, 1 lhs */
} study_row;

#define ROW_NAME                                                                                   \
    SB_KEY_STRING("name", study_row, name, SB_KEY_REQUIRED, "study name, a folder name")
#define ROW_KIND                                                                                   \
    SB_KEY_ENUM("kind", study_row, kind, sbi_study_kind_words, SB_KEY_REQUIRED,                    \
                "optimize, parameter or pareto")
#define ROW_OBJECTIVE                                                                              \
    SB_KEY_STRING("objective", study_row, objective, SB_KEY_REQUIRED,                              \
                  "objective file, relative to the campaign file's folder")
#define ROW_SEED SB_KEY_LONG("seed", study_row, seed, 0, 2147483647.0, 0, "random seed")
#define ROW_MAXEVAL                                                                                \
    SB_KEY_INT("maxeval", study_row, maxeval, 1, 1e8, 0, "evaluations per start or phase")
#define ROW_SAMPLE                                                                                 \
    SB_KEY_INT("sample_points", study_row, sample_points, 2, 100000, 0,                            \
               "sample-polish: points of the global sample")

void sbi_study_init(study *s); /* no overrides (starts, maxeval, seed < 0) */
/* s->name (a folder name, unique among studies 0 .. idx-1 of c), located at item's name. */
int sbi_study_check_name(const sb_campaign *c, sb_ynode item, size_t idx, const study *s, char *err,
                         size_t errlen);
/* The rows of table t from item into row, then the study: its name, its objective file
 * (relative to dir, loaded) and the overrides. */
int sbi_study_read_row(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx,
                       const char *ctx, const sb_keytable *t, study_row *row, study *s, char *err,
                       size_t errlen);

/* ---- study.c: the parts the kinds over an objective file share ---- */

/* The objective's strategy, polishes and sample size, and the evaluator s->ev_opt. */
int sbi_study_prepare_objective(crun *r, study *s, char *err, size_t errlen);
int sbi_study_point(crun *r, study *s, int k, char *err, size_t errlen); /* sample / grid point k */
uint64_t sbi_study_hash_objective(const study *s, uint64_t h);
void sbi_study_set_stop_objective(study *s, const atomic_int *stop);
size_t sbi_study_columns_objective(const study *s, int metrics, const char **out);

/* ---- phases.c: task lists ---- */

int sbi_tasks_add(sbi_tasks *l, task tk);           /* SB_ERR_NOMEM when out of memory */
int sbi_tasks_points(sbi_tasks *l, study *s);       /* T_POINT 0 .. npts-1 */
int sbi_tasks_starts(sbi_tasks *l, study *s);       /* T_START of s->opt */
int sbi_tasks_phase(sbi_tasks *l, study *s, int p); /* T_PHASE of s->ph[p] */
void sbi_phase_log_start(crun *r, const study *s, const char *algo); /* what the study runs */
/* Phase 4: the sensitivity points around the best feasible point of the search. */
int sbi_phase_sensitivity(study *s, sbi_tasks *l, char *err, size_t errlen);

/* ---- tables.c: history.csv's rows ---- */

void sbi_history_row(sbi_hist *h, int id, const char *stage, const sb_optimizer *shape,
                     const sb_eval *ev);
void sbi_history_records(sbi_hist *h, const char *stage, const sb_optimizer *shape,
                         const sb_eval *recs, size_t n); /* those evaluated, in order */
void sbi_history_starts(sbi_hist *h, const char *stage, const sb_optimizer *o); /* by start */

/* ---- summary.c: summary.json's parts ---- */

struct json_t *sbi_json_num(double v); /* a real, or null when not finite */
struct json_t *sbi_json_vars(const sb_optimizer *shape, const double *x);
/* The metrics of ev by name (null when not reached); *not_reached: their names (when asked). */
struct json_t *sbi_json_metrics(const sb_optimizer *shape, const sb_eval *ev,
                                struct json_t **not_reached);
struct json_t *sbi_json_nlopt_name(int result); /* null for 0 */
/* The fields every summary has; algo_of: the optimizer whose algorithm it reports (NULL:
 * none). */
struct json_t *sbi_summary_common(const study *s, const sb_optimizer *algo_of);
void sbi_summary_best(struct json_t *j, const study *s); /* the best point, or none */
void sbi_summary_counts(struct json_t *j, const sb_study_result *res);

/* ---- study_outputs.c ---- */

/* The files of a study over an objective file in dir: its results, history.csv, the kind's own
 * tables, best.yaml, sensitivity.csv and summary.json. */
int sbi_study_outputs(crun *r, study *s, const char *dir, char *err, size_t errlen);

#endif
