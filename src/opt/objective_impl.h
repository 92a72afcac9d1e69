/* objective_impl.h: the private model of an objective (struct sb_objective: its variables,
 * terms, penalties and constraints) shared by the two files of src/opt/ that build and use it:
 * objective_file.c (the objective-file parser) and objective.c (the accessors and the
 * evaluation of one design point). Not installed: nothing outside those files includes it.
 * Depends on objective.h, design.h, geometry.h (sb_margin_id). */
#ifndef SB_OBJECTIVE_IMPL_H
#define SB_OBJECTIVE_IMPL_H

#include <string.h>

#include "sabot/design.h"
#include "sabot/geometry.h"
#include "sabot/objective.h"

#define OBJ_MAX_VARS 64
#define OBJ_MAX_TERMS 32
#define OBJ_MAX_CONS 16
#define KEY_MAX 96

static inline int starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

typedef enum {
    CON_PETAL_MIN,
    CON_PETAL_MAX,
    CON_SABOT_MIN,
    CON_SABOT_MAX,
    CON_GEOMETRIC /* a margin of sb_petal_margins (geometry.h) */
} con_kind;

typedef struct con_def {
    con_kind kind;
    sb_margin_id margin; /* CON_GEOMETRIC */
    char name[48];
    double bound; /* mass bounds, kg */
    double scale;
    int geometric;
} con_def;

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
    const char *const *mnames;
    size_t nmetrics;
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
    void *runner_ud;
    const atomic_int *stop; /* polled by the kernel (sb_objective_set_stop) */
    char *text, *base_text;
    int obj_line, obj_col; /* the objective section, for messages */
};

#endif
