/* objective.c: the objective-file parser and the evaluation of one design point (see
 * objective.h). The fixed-shape sections (method, constraints, penalties, pareto, the rows of
 * variables and objective terms) are key tables read by core/keytable.h; the method's NLopt
 * algorithm is checked through optimizer.h (sb_algo_check). Depends on keytable.h, yamlutil.h,
 * design.h, geometry.h (the geometric margins and the mass), kernel.h, optimizer.h. */
#include "sabot/objective.h"
#include "core/fsutil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/geometry.h"
#include "sabot/kernel.h"
#include "sabot/optimizer.h"
#include "core/keytable.h"
#include "core/yamlutil.h"
#include "sabot/units.h"

#define OBJ_MAX_VARS 64
#define OBJ_MAX_TERMS 32
#define OBJ_MAX_CONS 16
#define KEY_MAX 96
#define DEFAULT_MIN_WALL_MM 0.5 /* wall left above the cavity when the file does not say */
#define DEFAULT_CON_TOL 1e-6
#define DEFAULT_PETALS 3
#define DEFAULT_PARETO_POINTS 5

const char *sb_eval_status_name(sb_eval_status s)
{
    switch (s) {
    case SB_EVAL_OK:
        return "ok";
    case SB_EVAL_INFEASIBLE:
        return "infeasible";
    case SB_EVAL_FAILURE:
        return "kernel-failure";
    }
    return "?";
}

static int starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

/* ---- the objective ---- */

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
    char *text, *base_text;
    int obj_line, obj_col; /* the objective section, for messages */
};

static int is_separation_metric(const char *m)
{
    return starts_with(m, "separation_");
}

static int add_con(sb_objective *o, con_kind k, const char *name, double bound, double scale)
{
    if (o->ncons >= OBJ_MAX_CONS) return SB_ERR_INPUT;
    con_def *c = &o->cons[o->ncons++];
    c->kind = k;
    c->margin = SB_NMARGINS;
    snprintf(c->name, sizeof c->name, "%s", name);
    c->bound = bound;
    c->scale = scale;
    c->geometric = 0;
    return SB_OK;
}

/* A geometric margin of sb_petal_margins, under its name there. */
static int add_geo(sb_objective *o, const sb_margins *names, sb_margin_id id, double scale)
{
    int st = add_con(o, CON_GEOMETRIC, names->m[id].name, 0, scale);
    if (st) return st;
    o->cons[o->ncons - 1].margin = id;
    o->cons[o->ncons - 1].geometric = 1;
    return SB_OK;
}

/* ---- fixed-shape sections: key tables (core/keytable.h) ---- */

/* One variable: variables.KEY: {lower, upper, initial} (file units of KEY). */
typedef struct var_row {
    double lower, upper, initial;
} var_row;
static const sb_key var_keys[] = {
    SB_KEY_REAL("lower", var_row, lower, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "lower bound, in the key's units"),
    SB_KEY_REAL("upper", var_row, upper, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "upper bound, above lower"),
    SB_KEY_REAL("initial", var_row, initial, 1.0, -INFINITY, INFINITY, 0,
                "where start 0 begins (default: the base design's value)"),
};
static const sb_keytable var_table = {var_keys, SB_NKEYS(var_keys), NULL};
enum { VAR_KEY_INITIAL = 2 };

/* One term: objective.METRIC: {weight, scale, if_not_reached} (the metric's units). */
typedef struct term_row {
    double weight, scale, nr;
} term_row;
static const sb_key term_keys[] = {
    SB_KEY_REAL("weight", term_row, weight, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "weight in the sum (0: recorded only)"),
    SB_KEY_REAL("scale", term_row, scale, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "the metric is divided by it, > 0"),
    SB_KEY_REAL("if_not_reached", term_row, nr, 1.0, -INFINITY, INFINITY, 0,
                "value counted when the kernel reports the metric not reached"),
};
static const sb_keytable term_table = {term_keys, SB_NKEYS(term_keys), NULL};
enum { TERM_KEY_NOT_REACHED = 2 };

/* penalties: {infeasible, kernel_failure} */
static const sb_key penalty_keys[] = {
    SB_KEY_REAL("infeasible", sb_objective, pen_infeasible, 1.0, -INFINITY, INFINITY,
                SB_KEY_REQUIRED, "objective of a point the kernel is not run on"),
    SB_KEY_REAL("kernel_failure", sb_objective, pen_failure, 1.0, -INFINITY, INFINITY,
                SB_KEY_REQUIRED, "objective of a point the kernel failed on"),
};
static const sb_keytable penalty_table = {penalty_keys, SB_NKEYS(penalty_keys), NULL};

/* constraints: the mass bounds (NAN: none), petals per sabot, the cavity's wall, tolerance */
typedef struct con_fields {
    double pmin, pmax, smin, smax;
    int petals;
    double min_wall, tol;
} con_fields;
static const sb_key con_keys[] = {
    SB_KEY_REAL("petal_mass_min_kg", con_fields, pmin, 1.0, 0, INFINITY, 0, "m - m_min >= 0"),
    SB_KEY_REAL("petal_mass_max_kg", con_fields, pmax, 1.0, 0, INFINITY, 0, "m_max - m >= 0"),
    SB_KEY_REAL("sabot_mass_min_kg", con_fields, smin, 1.0, 0, INFINITY, 0, "n m - M_min >= 0"),
    SB_KEY_REAL("sabot_mass_max_kg", con_fields, smax, 1.0, 0, INFINITY, 0, "M_max - n m >= 0"),
    SB_KEY_INT("petals_per_sabot", con_fields, petals, 1, 64, 0, "n, petals of one sabot"),
    SB_KEY_REAL("min_wall_mm", con_fields, min_wall, 1.0, 0, INFINITY, 0,
                "wall left above the cavity"),
    SB_KEY_REAL("tolerance", con_fields, tol, 1.0, 0, 1, 0, "feasibility tolerance, scaled"),
};
static const sb_keytable con_table = {con_keys, SB_NKEYS(con_keys), NULL};

/* method: the NLopt algorithm and its stopping criteria */
static const sb_key method_keys[] = {
    SB_KEY_STRING("algorithm", sb_method, algorithm, SB_KEY_REQUIRED, "NLopt algorithm name"),
    SB_KEY_STRING("local_algorithm", sb_method, local_algorithm, 0,
                  "local optimizer of AUGLAG and MLSL"),
    SB_KEY_INT("maxeval", sb_method, maxeval, 0, 1e8, 0, "evaluations per start, 0 = none"),
    SB_KEY_REAL("maxtime_s", sb_method, maxtime, 1.0, 0, INFINITY, 0, "time per start, 0 = none"),
    SB_KEY_REAL("xtol_rel", sb_method, xtol_rel, 1.0, 0, 1, 0, "relative x tolerance"),
    SB_KEY_REAL("ftol_rel", sb_method, ftol_rel, 1.0, 0, 1, 0, "relative f tolerance"),
    SB_KEY_REAL("initial_step", sb_method, initial_step, 1.0, 0, 1, 0,
                "first step, a fraction of each range"),
    SB_KEY_LONG("seed", sb_method, seed, 0, 2147483647.0, 0, "random seed"),
    SB_KEY_INT("starts", sb_method, starts, 1, 1000, 0, "starts (k >= 1 from seeded points)"),
};
static const sb_keytable method_table = {method_keys, SB_NKEYS(method_keys), NULL};

/* pareto: {points} */
static const sb_key pareto_keys[] = {
    SB_KEY_INT("points", sb_method, pareto_points, 1, 100, 0, "bounds of sabot pareto"),
};
static const sb_keytable pareto_table = {pareto_keys, SB_NKEYS(pareto_keys), NULL};

/* The top level: name and base design (the other sections are read by their own parsers). */
typedef struct root_fields {
    char name[SB_NAME_MAX];
    char base_design[SB_PATH_MAX];
} root_fields;
static const sb_key root_keys[] = {
    SB_KEY_STRING("name", root_fields, name, 0, "objective name (default: the file's stem)"),
    SB_KEY_STRING("base_design", root_fields, base_design, SB_KEY_REQUIRED,
                  "design file, relative to this file's folder"),
};
static const char *const root_sections[] = {"fixed",       "variables", "objective", "penalties",
                                            "constraints", "method",    "pareto",    NULL};
static const sb_keytable root_table = {root_keys, SB_NKEYS(root_keys), root_sections};

static int parse_variables(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode vars;
    int st = sb_ymap_require_map(root, "variables", "", &vars, err, errlen);
    if (st) return st;
    st = sb_ymap_check_keys(vars, sb_design_number_keys(), "variables", err, errlen);
    if (st) return st;
    size_t n = sb_ymap_len(vars);
    if (n == 0)
        return sb_yerr(vars, "variables", err, errlen,
                       "no free variable (allowed: design number keys such as "
                       "geometry.scoop.position_mm)");
    if (n > OBJ_MAX_VARS)
        return sb_yerr(vars, "variables", err, errlen, "%zu variables (allowed: at most %d)", n,
                       OBJ_MAX_VARS);
    for (size_t i = 0; i < n; i++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(vars, i, &kn, &vn);
        char ctx[160];
        snprintf(ctx, sizeof ctx, "variables.%s", key);
        if (!sb_ynode_is_map(vn))
            return sb_yerr(vn, ctx, err, errlen,
                           "expected a map {lower: ..., upper: ..., initial: ...}");
        double base = 0;
        if (sb_design_get_number(&o->base, key, &base))
            return sb_yerr(kn, ctx, err, errlen, "not a numeric design parameter");
        var_row row = {0, 0, base};
        unsigned char present[SB_NKEYS(var_keys)];
        st = sb_keytable_apply(vn, &var_table, ctx, &row, present, err, errlen);
        if (st) return st;
        double lo = row.lower, hi = row.upper, init = row.initial;
        if (!(hi > lo))
            return sb_yerr(sb_ymap_get(vn, "upper"), ctx, err, errlen,
                           "upper %g is not above lower %g (allowed: lower < upper)", hi, lo);
        if (init < lo || init > hi) {
            if (present[VAR_KEY_INITIAL])
                return sb_yerr(sb_ymap_get(vn, "initial"), ctx, err, errlen,
                               "initial %g lies outside the bounds (allowed: %g .. %g)", init, lo,
                               hi);
            return sb_yerr(kn, ctx, err, errlen,
                           "no initial value and the base design's %g lies outside the bounds "
                           "(allowed: give initial in %g .. %g)",
                           init, lo, hi);
        }
        /* the key must take values in the bounds */
        sb_design probe = o->base;
        char e2[512];
        if (sb_design_set_number(&probe, key, init, e2, sizeof e2))
            return sb_yerr(kn, ctx, err, errlen, "%s", e2);
        snprintf(o->keys[i], KEY_MAX, "%s", key);
        o->lo[i] = lo;
        o->hi[i] = hi;
        o->init[i] = init;
    }
    o->nvars = n;
    return SB_OK;
}

static int parse_objective_terms(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode obj;
    int st = sb_ymap_require_map(root, "objective", "", &obj, err, errlen);
    if (st) return st;
    o->obj_line = sb_ynode_line(obj);
    o->obj_col = sb_ynode_col(obj);
    st = sb_ymap_check_keys(obj, o->mnames, "objective", err, errlen);
    if (st) return st;
    size_t n = sb_ymap_len(obj);
    if (n == 0 || n > OBJ_MAX_TERMS)
        return sb_yerr(obj, "objective", err, errlen,
                       "%zu terms (allowed: 1 .. %d metrics, e.g. contact_time_s, "
                       "separation_distance_m)",
                       n, OBJ_MAX_TERMS);
    int any_weight = 0;
    for (size_t i = 0; i < n; i++) {
        sb_ynode kn, vn;
        const char *m = sb_ymap_key_at(obj, i, &kn, &vn);
        char ctx[160];
        snprintf(ctx, sizeof ctx, "objective.%s", m);
        if (!sb_ynode_is_map(vn))
            return sb_yerr(vn, ctx, err, errlen, "expected a map {weight: ..., scale: ...%s}",
                           is_separation_metric(m) ? ", if_not_reached: ..." : "");
        term_row row = {0, 0, 0};
        unsigned char present[SB_NKEYS(term_keys)];
        st = sb_keytable_apply(vn, &term_table, ctx, &row, present, err, errlen);
        if (st) return st;
        term_def *t = &o->terms[i];
        t->metric = sb_objective_metric_index(o, m);
        t->weight = row.weight;
        t->scale = row.scale;
        if (!(t->scale > 0))
            return sb_yerr(sb_ymap_get(vn, "scale"), ctx, err, errlen,
                           "scale %g (allowed: > 0, in the metric's units)", t->scale);
        t->has_nr = present[TERM_KEY_NOT_REACHED];
        t->nr = t->has_nr ? row.nr : 0;
        if (!t->has_nr && is_separation_metric(m))
            return sb_yerr(kn, ctx, err, errlen,
                           "missing if_not_reached: the value this metric counts as when "
                           "separation is not reached within the run (allowed: a number in the "
                           "metric's units, e.g. a distance beyond run.until_downrange_m)");
        if (t->weight != 0) any_weight = 1;
    }
    if (!any_weight)
        return sb_yerr(obj, "objective", err, errlen,
                       "every weight is 0 (allowed: at least one non-zero weight)");
    o->nterms = n;
    return SB_OK;
}

static int parse_constraints(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode c = sb_ymap_get(root, "constraints");
    con_fields cf = {NAN, NAN, NAN, NAN, DEFAULT_PETALS, DEFAULT_MIN_WALL_MM, DEFAULT_CON_TOL};
    if (sb_ynode_present(c)) {
        if (!sb_ynode_is_map(c)) return sb_yerr(c, "constraints", err, errlen, "expected a map");
        int st = sb_keytable_apply(c, &con_table, "constraints", &cf, NULL, err, errlen);
        if (st) return st;
        if (cf.pmin > 0 && cf.pmax > 0 && !(cf.pmax > cf.pmin))
            return sb_yerr(sb_ymap_get(c, "petal_mass_max_kg"), "constraints.petal_mass_max_kg",
                           err, errlen, "%g is not above petal_mass_min_kg %g (allowed: min < max)",
                           cf.pmax, cf.pmin);
        if (cf.smin > 0 && cf.smax > 0 && !(cf.smax > cf.smin))
            return sb_yerr(sb_ymap_get(c, "sabot_mass_max_kg"), "constraints.sabot_mass_max_kg",
                           err, errlen, "%g is not above sabot_mass_min_kg %g (allowed: min < max)",
                           cf.smax, cf.smin);
    }
    double pmin = cf.pmin, pmax = cf.pmax, smin = cf.smin, smax = cf.smax;
    o->petals = cf.petals;
    o->min_wall = cf.min_wall;
    o->con_tol = cf.tol;
    /* mass margins, scaled by their bounds (relative margins) */
    if (pmin > 0) add_con(o, CON_PETAL_MIN, "petal_mass_min_kg", pmin, pmin);
    if (pmax > 0) add_con(o, CON_PETAL_MAX, "petal_mass_max_kg", pmax, pmax);
    if (smin > 0) add_con(o, CON_SABOT_MIN, "sabot_mass_min_kg", smin, smin);
    if (smax > 0) add_con(o, CON_SABOT_MAX, "sabot_mass_max_kg", smax, smax);
    /* geometric margins (mm, geometry.h), scaled by the base design's wall thickness */
    const sb_geometry *g = &o->base.geom;
    double wall = (g->R_b - g->r_p) * SB_MM_PER_M;
    if (!(wall > 0)) wall = 1;
    sb_margins names;
    sb_petal_margins(&o->base, &names);
    int cavity = g->has_cavity;
    for (size_t i = 0; i < o->nvars; i++)
        if (starts_with(o->keys[i], "geometry.cavity.")) cavity = 1; /* set_number adds it */
    if (cavity) {
        add_geo(o, &names, SB_MARGIN_CAVITY_WALL, wall);
        add_geo(o, &names, SB_MARGIN_CAVITY_FRONT, wall);
        add_geo(o, &names, SB_MARGIN_CAVITY_REAR, wall);
    }
    add_geo(o, &names, SB_MARGIN_INNER_FACE, wall);
    add_geo(o, &names, SB_MARGIN_SCOOP_POSITION, wall);
    add_geo(o, &names, SB_MARGIN_SCOOP_RADIUS, wall);
    add_geo(o, &names, SB_MARGIN_FRONT_FACE, wall);
    if (g->leading_edge == SB_LE_RING) add_geo(o, &names, SB_MARGIN_CHAMFER_LENGTH, wall);
    return SB_OK;
}

static int parse_method(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode m;
    int st = sb_ymap_require_map(root, "method", "", &m, err, errlen);
    if (st) return st;
    sb_method *me = &o->method;
    memset(me, 0, sizeof *me);
    me->seed = 1;
    me->starts = 1;
    me->pareto_points = DEFAULT_PARETO_POINTS;
    st = sb_keytable_apply(m, &method_table, "method", me, NULL, err, errlen);
    if (st) return st;
    const char *field = NULL;
    char msg[2600];
    st = sb_algo_check(me->algorithm, me->local_algorithm, me->maxeval, me->maxtime, me->xtol_rel,
                       me->ftol_rel, &field, msg, sizeof msg);
    if (st) {
        sb_ynode at = sb_ymap_get(m, field);
        if (!sb_ynode_present(at)) at = m;
        char f[64];
        snprintf(f, sizeof f, "method.%s", field);
        if (!strcmp(field, "maxeval") && !sb_ynode_present(sb_ymap_get(m, "maxeval")))
            snprintf(f, sizeof f, "method");
        return sb_yerr(at, f, err, errlen, "%s", msg);
    }
    sb_ynode p = sb_ymap_get(root, "pareto");
    if (sb_ynode_present(p)) {
        if (!sb_ynode_is_map(p)) return sb_yerr(p, "pareto", err, errlen, "expected a map");
        st = sb_keytable_apply(p, &pareto_table, "pareto", me, NULL, err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

static int parse_fixed(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode f = sb_ymap_get(root, "fixed");
    if (!sb_ynode_present(f)) return SB_OK;
    if (!sb_ynode_is_map(f))
        return sb_yerr(f, "fixed", err, errlen, "expected a map of design keys to values");
    int st = sb_ymap_check_keys(f, sb_design_number_keys(), "fixed", err, errlen);
    if (st) return st;
    for (size_t i = 0; i < sb_ymap_len(f); i++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(f, i, &kn, &vn);
        double v = 0;
        st = sb_yget_number(f, key, "fixed", -INFINITY, INFINITY, &v, err, errlen);
        if (st) return st;
        char e2[512];
        if (sb_design_set_number(&o->base, key, v, e2, sizeof e2))
            return sb_yerr(vn, "fixed", err, errlen, "%s: %s", key, e2);
    }
    char e2[1024];
    if (sb_design_validate(&o->base, e2, sizeof e2))
        return sb_yerr(f, "fixed", err, errlen,
                       "the base design with these settings is invalid: %s", e2);
    return SB_OK;
}

static int parse(sb_objective *o, sb_yaml_doc *doc, char *err, size_t errlen)
{
    sb_ynode root = sb_yaml_root(doc);
    if (!sb_ynode_is_map(root))
        return sb_yerr(root, "objective file", err, errlen,
                       "expected a map with base_design, variables, objective, penalties, "
                       "constraints, method");
    root_fields rf;
    snprintf(rf.name, sizeof rf.name, "%s", o->name);
    rf.base_design[0] = '\0';
    int st = sb_keytable_apply(root, &root_table, "", &rf, NULL, err, errlen);
    if (st) return st;
    snprintf(o->name, sizeof o->name, "%s", rf.name);
    const char *rel = rf.base_design;
    sb_ynode bn = sb_ymap_get(root, "base_design");
    int w = rel[0] == '/' ? snprintf(o->base_path, sizeof o->base_path, "%s", rel)
                          : snprintf(o->base_path, sizeof o->base_path, "%s/%s", o->dir, rel);
    if (w < 0 || (size_t)w >= sizeof o->base_path)
        return sb_yerr(bn, "base_design", err, errlen, "path too long (allowed: < %d bytes)",
                       SB_PATH_MAX);
    char e2[1024];
    o->base_text = sb_read_text(o->base_path, e2, sizeof e2);
    if (!o->base_text)
        return sb_yerr(bn, "base_design", err, errlen,
                       "cannot read '%s' (resolved to %s) (allowed: a design file path relative "
                       "to the objective file's folder)",
                       rel, o->base_path);
    if (sb_design_load(o->base_path, &o->base, e2, sizeof e2))
        return sb_yerr(bn, "base_design", err, errlen, "invalid design: %s", e2);
    st = parse_fixed(o, root, err, errlen);
    if (!st) st = parse_variables(o, root, err, errlen);
    if (st) return st;
    for (size_t i = 0; i < o->nvars; i++) {
        sb_ynode fx = sb_ymap_get(sb_ymap_get(root, "fixed"), o->keys[i]);
        if (sb_ynode_present(fx))
            return sb_yerr(fx, "fixed", err, errlen,
                           "%s is also a free variable (allowed: one or the other)", o->keys[i]);
    }
    st = parse_objective_terms(o, root, err, errlen);
    if (st) return st;
    sb_ynode pen;
    st = sb_ymap_require_map(root, "penalties", "", &pen, err, errlen);
    if (st) return st;
    st = sb_keytable_apply(pen, &penalty_table, "penalties", o, NULL, err, errlen);
    if (!st) st = parse_constraints(o, root, err, errlen);
    if (!st) st = parse_method(o, root, err, errlen);
    return st;
}

static int load_common(const char *text, const char *name, const char *dir, sb_objective **out,
                       char *err, size_t errlen)
{
    *out = NULL;
    sb_objective *o = calloc(1, sizeof *o);
    if (!o) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    snprintf(o->path, sizeof o->path, "%s", name);
    snprintf(o->dir, sizeof o->dir, "%s", dir);
    sb_stem(name, o->name, sizeof o->name);
    o->mnames = sb_metric_names();
    while (o->mnames[o->nmetrics])
        o->nmetrics++;
    o->runner = sb_objective_default_runner;
    o->text = malloc(strlen(text) + 1);
    if (!o->text) {
        free(o);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    strcpy(o->text, text);
    sb_yaml_doc *doc = NULL;
    int st = sb_yaml_load_string(text, name, &doc, err, errlen);
    if (!st) st = parse(o, doc, err, errlen);
    sb_yaml_free(doc);
    if (st) {
        sb_objective_free(o);
        return st;
    }
    *out = o;
    return SB_OK;
}

int sb_objective_load(const char *path, sb_objective **obj, char *err, size_t errlen)
{
    *obj = NULL;
    char *text = sb_read_text(path, err, errlen);
    if (!text) return SB_ERR_INPUT;
    char dir[SB_PATH_MAX];
    sb_dirname(path, dir, sizeof dir);
    int st = load_common(text, path, dir, obj, err, errlen);
    free(text);
    return st;
}

int sb_objective_load_string(const char *text, const char *name, const char *dir,
                             sb_objective **obj, char *err, size_t errlen)
{
    return load_common(text, name, dir, obj, err, errlen);
}

void sb_objective_free(sb_objective *obj)
{
    if (!obj) return;
    free(obj->text);
    free(obj->base_text);
    free(obj);
}

int sb_objective_set_variables(sb_objective *obj, size_t n, const char *const *keys,
                               const double *lower, const double *upper, char *err, size_t errlen)
{
    if (n == 0 || n > OBJ_MAX_VARS)
        return sb_fail(err, errlen, SB_ERR_INPUT, "%zu variables (allowed: 1 .. %d)", n,
                       OBJ_MAX_VARS);
    for (size_t i = 0; i < n; i++) {
        double b;
        if (sb_design_get_number(&obj->base, keys[i], &b))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a numeric design parameter",
                           keys[i]);
        if (!(upper[i] > lower[i]))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: upper %g is not above lower %g (allowed: lower < upper)", keys[i],
                           upper[i], lower[i]);
        snprintf(obj->keys[i], KEY_MAX, "%s", keys[i]);
        obj->lo[i] = lower[i];
        obj->hi[i] = upper[i];
        obj->init[i] = b < lower[i] ? lower[i] : (b > upper[i] ? upper[i] : b);
    }
    obj->nvars = n;
    return SB_OK;
}

/* ---- accessors ---- */

const char *sb_objective_name(const sb_objective *o)
{
    return o->name;
}
const char *sb_objective_path(const sb_objective *o)
{
    return o->path;
}
const char *sb_objective_base_path(const sb_objective *o)
{
    return o->base_path;
}
const sb_design *sb_objective_base(const sb_objective *o)
{
    return &o->base;
}
size_t sb_objective_nvars(const sb_objective *o)
{
    return o->nvars;
}
const char *sb_objective_var_key(const sb_objective *o, size_t i)
{
    return i < o->nvars ? o->keys[i] : "";
}
void sb_objective_var_bounds(const sb_objective *o, size_t i, double *lower, double *upper,
                             double *initial)
{
    if (lower) *lower = o->lo[i];
    if (upper) *upper = o->hi[i];
    if (initial) *initial = o->init[i];
}
void sb_objective_base_x(const sb_objective *o, double *x)
{
    for (size_t i = 0; i < o->nvars; i++)
        if (sb_design_get_number(&o->base, o->keys[i], &x[i])) x[i] = NAN;
}
size_t sb_objective_nmetrics(const sb_objective *o)
{
    return o->nmetrics;
}
const char *sb_objective_metric_name(const sb_objective *o, size_t i)
{
    return i < o->nmetrics ? o->mnames[i] : "";
}
int sb_objective_metric_index(const sb_objective *o, const char *name)
{
    for (size_t i = 0; i < o->nmetrics; i++)
        if (!strcmp(o->mnames[i], name)) return (int)i;
    return -1;
}
size_t sb_objective_nterms(const sb_objective *o)
{
    return o->nterms;
}
void sb_objective_term(const sb_objective *o, size_t i, int *metric, double *weight, double *scale,
                       int *has_not_reached, double *not_reached)
{
    const term_def *t = &o->terms[i];
    if (metric) *metric = t->metric;
    if (weight) *weight = t->weight;
    if (scale) *scale = t->scale;
    if (has_not_reached) *has_not_reached = t->has_nr;
    if (not_reached) *not_reached = t->nr;
}
int sb_objective_term_for(const sb_objective *o, const char *metric, double *scale,
                          int *has_not_reached, double *not_reached)
{
    int m = sb_objective_metric_index(o, metric);
    for (size_t i = 0; m >= 0 && i < o->nterms; i++)
        if (o->terms[i].metric == m) {
            sb_objective_term(o, i, NULL, NULL, scale, has_not_reached, not_reached);
            return 1;
        }
    return 0;
}
double sb_objective_penalty_infeasible(const sb_objective *o)
{
    return o->pen_infeasible;
}
double sb_objective_penalty_failure(const sb_objective *o)
{
    return o->pen_failure;
}
size_t sb_objective_ncons(const sb_objective *o)
{
    return o->ncons;
}
const char *sb_objective_con_name(const sb_objective *o, size_t i)
{
    return i < o->ncons ? o->cons[i].name : "";
}
double sb_objective_con_scale(const sb_objective *o, size_t i)
{
    return i < o->ncons ? o->cons[i].scale : 1;
}
double sb_objective_con_tol(const sb_objective *o)
{
    return o->con_tol;
}
const sb_method *sb_objective_method(const sb_objective *o)
{
    return &o->method;
}
sb_method *sb_objective_method_mut(sb_objective *o)
{
    return &o->method;
}
const char *sb_objective_text(const sb_objective *o)
{
    return o->text;
}
const char *sb_objective_base_text(const sb_objective *o)
{
    return o->base_text ? o->base_text : "";
}
void sb_objective_set_runner(sb_objective *o, sb_metric_runner fn, void *user_data)
{
    o->runner = fn ? fn : sb_objective_default_runner;
    o->runner_ud = user_data;
}

/* ---- evaluation ---- */

int sb_objective_design_at(const sb_objective *o, const double *x, sb_design *d, char *err,
                           size_t errlen)
{
    *d = o->base;
    for (size_t i = 0; i < o->nvars; i++) {
        char e2[512];
        if (sb_design_set_number(d, o->keys[i], x[i], e2, sizeof e2))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s = %.17g: %s", o->keys[i], x[i], e2);
    }
    return SB_OK;
}

/* The objective's margins of d from its geometric margins ms (sb_petal_margins) and the petal
 * mass m (NAN: not known). Returns 1 when the point is geometrically feasible: every margin of
 * ms met (the design can be built: the test sb_petal_build and sb_design_validate apply) and
 * the cavity's wall at least min_wall_mm thick (the objective's own requirement). */
static int fill_margins(const sb_objective *o, const sb_margins *ms, double m, double *margins)
{
    int geo_ok = ms->first_unmet < 0;
    for (size_t i = 0; i < o->ncons; i++) {
        const con_def *c = &o->cons[i];
        double v = NAN;
        switch (c->kind) {
        case CON_PETAL_MIN:
            v = m - c->bound;
            break;
        case CON_PETAL_MAX:
            v = c->bound - m;
            break;
        case CON_SABOT_MIN:
            v = o->petals * m - c->bound;
            break;
        case CON_SABOT_MAX:
            v = c->bound - o->petals * m;
            break;
        case CON_GEOMETRIC:
            v = ms->m[c->margin].value;
            if (c->margin == SB_MARGIN_CAVITY_WALL) {
                /* the wall left above the cavity: R_b - r_p - h - min_wall */
                v -= o->min_wall;
                if (!(v >= -ms->tol)) geo_ok = 0;
            }
            break;
        }
        margins[i] = v;
    }
    return geo_ok;
}

/* 1 when registered margin i is not met (geometric margins only). */
static int con_unmet(const sb_objective *o, const sb_margins *ms, const double *margins, size_t i)
{
    const con_def *c = &o->cons[i];
    if (!c->geometric) return 0;
    if (!ms->m[c->margin].met) return 1;
    return c->margin == SB_MARGIN_CAVITY_WALL && !(margins[i] >= -ms->tol);
}

/* The petal mass without running the kernel: the section's when it can be built (the one
 * petal build of the evaluation), else the stated mass (explicit, then petal_mass), else NAN. */
static double petal_mass_of(const sb_design *d, const sb_margins *ms)
{
    if (ms->first_unmet < 0) {
        sb_petal p;
        char e2[256];
        if (sb_petal_build(d, &p, e2, sizeof e2) == SB_OK) return p.mp.mass;
    }
    if (d->mass.has_explicit) return d->mass.mass;
    if (d->mass.petal_mass > 0) return d->mass.petal_mass;
    return NAN;
}

int sb_objective_margins(const sb_objective *o, const sb_design *d, double *margins,
                         double *petal_mass)
{
    sb_margins ms;
    sb_petal_margins(d, &ms);
    double m = petal_mass_of(d, &ms);
    if (petal_mass) *petal_mass = m;
    return fill_margins(o, &ms, m, margins);
}

int sb_objective_default_runner(const sb_design *d, const char *const *names, size_t n,
                                double *values, int *reached, char *err, size_t errlen,
                                void *user_data)
{
    (void)user_data;
    sb_result res;
    memset(&res, 0, sizeof res);
    int st = sb_run_metrics(d, &res, err, errlen);
    if (st == SB_OK) {
        for (size_t i = 0; i < n; i++) {
            double v = NAN;
            int r = 0;
            if (sb_result_metric(&res, names[i], &v, &r) != SB_OK) {
                v = NAN;
                r = 0;
            }
            values[i] = v;
            reached[i] = r;
        }
    }
    sb_result_free(&res);
    return st;
}

/* Records an infeasible point: the penalty and why (the kernel is not run). */
static void set_infeasible(const sb_objective *o, sb_eval *ev, const char *why)
{
    ev->status = SB_EVAL_INFEASIBLE;
    ev->objective = o->pen_infeasible;
    snprintf(ev->reason, sizeof ev->reason, "%s", why);
}

int sb_objective_evaluate(sb_eval *ev, void *user_data)
{
    const sb_objective *o = user_data;
    sb_design d;
    char e2[SB_REASON_MAX];
    ev->reason[0] = '\0';
    for (size_t i = 0; i < o->nmetrics; i++) {
        ev->metrics[i] = NAN;
        ev->reached[i] = 0;
    }
    if (sb_objective_design_at(o, ev->x, &d, e2, sizeof e2)) {
        for (size_t i = 0; i < o->ncons; i++)
            ev->margins[i] = NAN;
        set_infeasible(o, ev, e2);
        return SB_OK;
    }
    sb_margins ms;
    sb_petal_margins(&d, &ms);
    if (!fill_margins(o, &ms, NAN, ev->margins)) {
        /* the worst registered margin not met; one the file does not list: validate's words */
        size_t worst = o->ncons;
        for (size_t i = 0; i < o->ncons; i++) {
            if (!con_unmet(o, &ms, ev->margins, i)) continue;
            if (worst == o->ncons || isnan(ev->margins[i]) || ev->margins[i] < ev->margins[worst])
                worst = i;
            if (isnan(ev->margins[i])) break;
        }
        fill_margins(o, &ms, petal_mass_of(&d, &ms), ev->margins);
        if (worst < o->ncons) {
            const con_def *c = &o->cons[worst];
            int zero = c->geometric && ms.m[c->margin].strict && ev->margins[worst] >= 0;
            snprintf(e2, sizeof e2, "geometric margin %s = %.6g %s (kernel not run)", c->name,
                     ev->margins[worst], zero ? "<= 0" : "< 0");
            set_infeasible(o, ev, e2);
            return SB_OK;
        }
        char e3[SB_REASON_MAX - 64];
        if (sb_design_validate(&d, e3, sizeof e3) == SB_OK) {
            sb_margin_message(&d, &ms, (sb_margin_id)ms.first_unmet, e3, sizeof e3);
            snprintf(e2, sizeof e2, "invalid design (kernel not run): %s: %.400s",
                     ms.m[ms.first_unmet].key, e3);
        } else {
            snprintf(e2, sizeof e2, "invalid design (kernel not run): %.440s", e3);
        }
        set_infeasible(o, ev, e2);
        return SB_OK;
    }
    if (sb_design_validate(&d, e2, sizeof e2)) {
        fill_margins(o, &ms, petal_mass_of(&d, &ms), ev->margins);
        char why[SB_REASON_MAX];
        snprintf(why, sizeof why, "invalid design (kernel not run): %.440s", e2);
        set_infeasible(o, ev, why);
        return SB_OK;
    }
    e2[0] = '\0';
    int st = o->runner(&d, o->mnames, o->nmetrics, ev->metrics, ev->reached, e2, sizeof e2,
                       o->runner_ud);
    /* the mass margins: the kernel's own mass when it ran (it built the section), so the
     * evaluation builds the petal once; another runner's, or a failed run: built here */
    double m = NAN;
    int im = sb_objective_metric_index(o, "mass_kg");
    if (st == SB_OK && o->runner == sb_objective_default_runner && im >= 0 && ev->reached[im])
        m = ev->metrics[im];
    if (!isfinite(m)) m = petal_mass_of(&d, &ms);
    fill_margins(o, &ms, m, ev->margins);
    if (st) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = o->pen_failure;
        snprintf(ev->reason, sizeof ev->reason, "%s: %.480s", sb_status_name(st),
                 e2[0] ? e2 : "no reason given");
        return SB_OK;
    }
    double f = 0;
    if (sb_objective_value(o, ev->metrics, ev->reached, &f, ev->reason, sizeof ev->reason)) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = o->pen_failure;
        return SB_OK;
    }
    ev->status = SB_EVAL_OK;
    ev->objective = f;
    return SB_OK;
}

int sb_objective_metric_value(const sb_objective *o, const char *metric, const double *metrics,
                              const int *reached, double *v)
{
    int m = sb_objective_metric_index(o, metric);
    if (m < 0 || isnan(metrics[m])) return SB_ERR_INPUT;
    if (reached[m]) {
        *v = metrics[m];
        return SB_OK;
    }
    double scale, nr;
    int has_nr = 0;
    if (!sb_objective_term_for(o, metric, &scale, &has_nr, &nr) || !has_nr) return SB_ERR_INPUT;
    *v = nr;
    return SB_OK;
}

int sb_objective_value(const sb_objective *o, const double *metrics, const int *reached, double *f,
                       char *why, size_t whylen)
{
    double sum = 0;
    for (size_t i = 0; i < o->nterms; i++) {
        const term_def *t = &o->terms[i];
        double v = metrics[t->metric];
        if (!reached[t->metric]) {
            if (!t->has_nr)
                return sb_fail(why, whylen, SB_ERR_SOLVER,
                               "metric %s not reached and the objective states no "
                               "if_not_reached",
                               o->mnames[t->metric]);
            v = t->nr;
        }
        if (!isfinite(v))
            return sb_fail(why, whylen, SB_ERR_SOLVER, "metric %s is not finite",
                           o->mnames[t->metric]);
        sum += t->weight * v / t->scale;
    }
    *f = sum;
    return SB_OK;
}

int sb_objective_require_terms(const sb_objective *o, const char *const *metrics, const char *why,
                               char *err, size_t errlen)
{
    for (size_t i = 0; metrics[i]; i++) {
        double scale, nr;
        int has_nr;
        if (!sb_objective_term_for(o, metrics[i], &scale, &has_nr, &nr))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s:%d:%d: error: objective: %s needs the term %s (its scale%s; "
                           "weight 0 keeps it out of the weighted sum) (allowed: add "
                           "'%s: {weight: 0, scale: ...%s}')",
                           o->path, o->obj_line, o->obj_col, why, metrics[i],
                           starts_with(metrics[i], "separation_") ? " and if_not_reached" : "",
                           metrics[i],
                           starts_with(metrics[i], "separation_") ? ", if_not_reached: ..." : "");
    }
    return SB_OK;
}
