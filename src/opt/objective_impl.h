/* objective_impl.h: the private model of an objective (struct sb_objective: its variables,
 * terms, penalties, constraints, evaluation cases and metrics) shared by the files of src/opt/
 * that build and use it: objective_file.c (the objective-file parser), objective_sections.c
 * and objective_method.c (the parsers of its evaluate and response_constraints sections, and
 * of its method), objective_metrics.c (the discard outputs and robust statistics the file
 * names), objective_robust.c (the robust section), objective_access.c (the accessors) and
 * objective.c (the evaluation of one design point). Not installed: nothing outside those
 * files includes it.
 * Depends on objective.h, design.h, geometry.h (sb_margin_id), robust.h (sb_uq_table),
 * yamlutil.h (sb_ynode). */
#ifndef SB_OBJECTIVE_IMPL_H
#define SB_OBJECTIVE_IMPL_H

#include <string.h>

#include "core/util.h" /* sb_starts_with */
#include "core/yamlutil.h"
#include "sabot/design.h"
#include "sabot/geometry.h"
#include "sabot/objective.h"
#include "sabot/robust.h"

#define OBJ_MAX_VARS 64
#define OBJ_MAX_TERMS 32
#define OBJ_MAX_CONS 96
#define OBJ_MAX_CASES 8
#define OBJ_MAX_CASE_KEYS 16
#define OBJ_MAX_EXTRA 32 /* discard outputs and robust statistics one file names */
#define KEY_MAX 96
#define CASE_NAME_MAX 32
#define TEXT_MAX 64

typedef enum {
    CON_PETAL_MIN,
    CON_PETAL_MAX,
    CON_SABOT_MIN,
    CON_SABOT_MAX,
    CON_GEOMETRIC, /* a margin of sb_petal_margins (geometry.h) */
    CON_RESPONSE   /* a bound on a metric of the run (response_constraints) */
} con_kind;

typedef struct con_def {
    con_kind kind;
    sb_margin_id margin; /* CON_GEOMETRIC */
    char name[KEY_MAX + CASE_NAME_MAX + 8];
    double bound; /* mass bounds, kg; a response's bound, in its metric's units */
    double scale;
    int geometric;
    /* CON_RESPONSE: the metric (index in the kernel's list), the case, upper (1: v <= bound)
     * or lower (0: v >= bound), the value counted when the metric is not reached */
    int metric, cas, upper, has_nr;
    double nr;
} con_def;

/* One evaluation case: settings (design keys of the run's conditions, as text) applied on top
 * of the design at x. An objective has at least one (the design as it is). */
typedef struct case_def {
    char name[CASE_NAME_MAX];
    size_t nset;
    char keys[OBJ_MAX_CASE_KEYS][KEY_MAX];
    char texts[OBJ_MAX_CASE_KEYS][TEXT_MAX];
} case_def;

typedef enum { COMBINE_MEAN = 0, COMBINE_WORST = 1 } combine_kind;

/* A statistic over the robust section's draws (robust.statistic, and OUTPUT.STAT metrics):
 * words sbi_obj_stat_words, in this order. */
typedef enum { RSTAT_MEAN = 0, RSTAT_MEAN_K_SIGMA = 1, RSTAT_P95 = 2, RSTAT_SD = 3 } rstat_kind;
extern const char *const sbi_obj_stat_words[]; /* "mean", "mean_plus_k_sigma", "p95", "sd" */

/* A metric recorded beyond the kernel's (objective_metrics.c), only when the file names it in
 * objective, response_constraints or pareto.metrics: an output of the case's nominal discard
 * (EXTRA_DISCARD: `sabot discard` of the case's design), or a statistic of one over the robust
 * section's draws at the case's design (EXTRA_ROBUST, named OUTPUT.STAT). */
typedef enum { EXTRA_DISCARD = 0, EXTRA_ROBUST = 1 } extra_kind;
typedef struct extra_def {
    char name[KEY_MAX];   /* as the file names it: OUTPUT or OUTPUT.STAT */
    char output[KEY_MAX]; /* the discard output */
    extra_kind kind;
    rstat_kind stat; /* EXTRA_ROBUST */
    int line, col;   /* where the file first names it (for messages) */
    char field[64];  /* the section that names it there */
} extra_def;

typedef struct term_def {
    int metric;
    double weight, scale;
    int has_nr;
    double nr;
} term_def;

struct sb_objective {
    char name[SB_NAME_MAX];
    char path[SB_PATH_MAX];
    char dir[SB_PATH_MAX];
    char base_path[SB_PATH_MAX];
    sb_design base;
    size_t nvars;
    char keys[OBJ_MAX_VARS][KEY_MAX];
    double lo[OBJ_MAX_VARS], hi[OBJ_MAX_VARS], init[OBJ_MAX_VARS];
    /* the metrics of one case (nbase): the kernel's (nkernel, sb_metric_names()), then the
     * nextra the file names (extra[]); and the recorded ones: the same names with one case,
     * else METRIC@CASE for every case in turn (nmetrics = nbase * ncases) */
    const char *const *base_names;
    size_t nbase, nkernel;
    size_t nextra;
    extra_def extra[OBJ_MAX_EXTRA];
    const char **names_own;   /* base_names when the file names extras (owned) */
    sb_discard_setup discard; /* the nominal discard's set-up (section discard: {perturb}) */
    char *discard_text;       /* its perturbation file's text (NULL: the default set-up) */
    const char **mnames;
    char *mnames_buf;
    size_t nmetrics;
    size_t ncases;
    case_def cases[OBJ_MAX_CASES];
    combine_kind combine;
    size_t nterms;
    term_def terms[OBJ_MAX_TERMS];
    double pen_infeasible, pen_failure;
    size_t ncons;
    con_def cons[OBJ_MAX_CONS];
    int petals;
    double min_wall; /* mm */
    double con_tol;
    sb_method method;
    sb_metric_runner runner;
    int runner_is_kernel; /* the default runner: its mass_kg is the kernel's (the mass margins) */
    void *runner_ud;
    const atomic_int *stop; /* polled by the kernel (sb_objective_set_stop) */
    char *text, *base_text;
    int obj_line, obj_col;     /* the objective section, for messages */
    struct obj_robust *robust; /* the robust term (objective_robust.c); NULL: none */
};

/* objective_file.c: registers a constraint (SB_ERR_INPUT when the table is full). */
int sbi_obj_add_con(sb_objective *o, con_kind k, const char *name, double bound, double scale);
/* The index of a kernel metric in base_names, -1 if absent. */
int sbi_obj_base_index(const sb_objective *o, const char *name);

/* objective_metrics.c: the discard outputs and robust statistics the file names (before the
 * recorded names are made: called by sbi_obj_parse_evaluate): a located error for a name
 * that is no metric; the one check after the robust section is read (the statistics' outputs
 * are outputs of its discard); 1 for a metric that may be not reached (the kernel's, a
 * discard's separation); and the extra metrics of one case at its design dc into the case's
 * block (metrics + c nbase: values, reached): SB_ERR_SOLVER with why when the discard or the
 * sample fails, SB_ERR_INTERRUPTED when stopped. keep (may be NULL) receives the robust sample
 * of dc when one is drawn (the caller frees it with sb_uq_table_free). */
int sbi_obj_scan_metrics(sb_objective *o, sb_ynode root, char *err, size_t errlen);
int sbi_obj_check_robust_metrics(const sb_objective *o, char *err, size_t errlen);
int sbi_obj_metric_reachable(const char *name);
/* The located line for a name that is no metric: "FILE:LINE:COL: error: FIELD: unknown metric
 * 'X': did you mean 'Y'? (allowed: ...)" at node n (for the pareto section's own check). */
int sbi_obj_unknown_metric(const sb_objective *o, sb_ynode n, const char *field, const char *name,
                           char *err, size_t errlen);
int sbi_obj_case_extras(const sb_objective *o, const sb_design *dc, double *metrics, int *reached,
                        sb_uq_table *keep, char *why, size_t whylen);

/* objective_sections.c: the evaluate section (the cases and how they combine; one case, the
 * design as it is, when absent), then the recorded metric names; and the response_constraints
 * section (after the cases). Located errors as every parser. */
int sbi_obj_parse_evaluate(sb_objective *o, sb_ynode root, char *err, size_t errlen);
int sbi_obj_parse_responses(sb_objective *o, sb_ynode root, char *err, size_t errlen);
/* objective_method.c: the method section (after the constraints: the default
 * refining session depends on them). */
int sbi_obj_parse_method(sb_objective *o, sb_ynode root, char *err, size_t errlen);
/* The pareto section into o->method.pareto (last: it names recorded metrics). */
int sbi_obj_parse_pareto(sb_objective *o, sb_ynode root, char *err, size_t errlen);
/* Sets case c's settings on d (the design at a point). */
int sbi_obj_apply_case(const sb_objective *o, size_t c, sb_design *d, char *err, size_t errlen);

/* objective_robust.c: the robust section (after the terms; NULL o->robust when absent), its
 * term at design d (weight * statistic / scale; *stat: the statistic, in the metric's unit; a
 * failed or incomplete sample fails the evaluation with the reason), and its release. */
int sbi_obj_parse_robust(sb_objective *o, sb_ynode root, char *err, size_t errlen);
int sbi_obj_robust_value(const sb_objective *o, const sb_design *d, double *term, double *stat,
                         char *why, size_t whylen);
/* The pieces of it: the discards of the draws at d into t (SB_ERR_INTERRUPTED when stopped;
 * the caller frees t, also after a failure), the statistic of one output over t (every row
 * ok and with the output, else SB_ERR_SOLVER with why), and the term from t. */
int sbi_obj_robust_sample(const sb_objective *o, const sb_design *d, sb_uq_table *t, char *why,
                          size_t whylen);
int sbi_obj_robust_stat(const sb_objective *o, const sb_uq_table *t, const char *output,
                        rstat_kind stat, double *v, char *why, size_t whylen);
int sbi_obj_robust_term(const sb_objective *o, const sb_uq_table *t, double *term, double *stat,
                        char *why, size_t whylen);
/* 1 when the robust section's discard has the output name. */
int sbi_obj_robust_has_output(const sb_objective *o, const char *name);
void sbi_obj_robust_free(sb_objective *o);
/* Hands the stop flag to the discards of the robust term (none: nothing). */
void sbi_obj_robust_set_stop(sb_objective *o, const atomic_int *stop);

#endif
