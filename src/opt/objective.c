/* objective.c: the objective-file parser, the NLopt algorithm table of the method section,
 * and the evaluation of one design point (see objective.h).
 * Depends on yamlutil.h, design.h, geometry.h (mass before the kernel), kernel.h, nlopt.h. */
#include "sabot/objective.h"
#include "core/fsutil.h"

#include <errno.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/geometry.h"
#include "sabot/kernel.h"
#include "core/yamlutil.h"

#define OBJ_MAX_VARS 64
#define OBJ_MAX_TERMS 32
#define OBJ_MAX_CONS 16
#define KEY_MAX 96
#define DEFAULT_MIN_WALL_MM 0.5 /* wall left above the cavity when the file does not say */
#define DEFAULT_CON_TOL 1e-6
#define DEFAULT_PETALS 3
#define DEFAULT_PARETO_POINTS 5
#define MM 1e3 /* m -> mm */
/* A geometric margin this close to 0 counts as met: limits such as a full-height chamfer
 * (chamfer_height = R_b - r_s) come out within rounding of 0 after the mm -> m conversion. */
#define GEO_TOL_MM 1e-9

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

/* ---- NLopt algorithms ---- */

static int starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

static void probe_constraint(unsigned m, double *result, unsigned n, const double *x, double *grad,
                             void *data)
{
    (void)n;
    (void)x;
    (void)grad;
    (void)data;
    for (unsigned i = 0; i < m; i++)
        result[i] = 0;
}

/* Derivative-free NLopt names, for suggestions and "allowed" lists. */
static void algo_names(const char **names, size_t cap, char *list, size_t listlen)
{
    size_t n = 0, used = 0;
    list[0] = '\0';
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS && n + 1 < cap; a++) {
        const char *s = nlopt_algorithm_to_string((nlopt_algorithm)a);
        if (!s || s[1] == 'D') continue; /* LD_*, GD_* */
        names[n++] = s;
        int w = snprintf(list + used, listlen - used, "%s%s", used ? ", " : "", s);
        if (w > 0 && (size_t)w < listlen - used) used += (size_t)w;
    }
    names[n] = NULL;
}

int sb_algo_lookup(const char *name, sb_algo *a, char *msg, size_t msglen)
{
    const char *names[NLOPT_NUM_ALGORITHMS + 1];
    char list[2048];
    algo_names(names, NLOPT_NUM_ALGORITHMS + 1, list, sizeof list);
    int alg = (int)nlopt_algorithm_from_string(name);
    if (alg < 0) {
        const char *s = sb_suggest(name, names);
        if (s)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "unknown NLopt algorithm '%s', did you mean '%s'? (allowed: %s)", name,
                           s, list);
        return sb_fail(msg, msglen, SB_ERR_INPUT, "unknown NLopt algorithm '%s' (allowed: %s)",
                       name, list);
    }
    memset(a, 0, sizeof *a);
    a->alg = alg;
    a->gradient = name[1] == 'D' && (name[0] == 'L' || name[0] == 'G');
    if (a->gradient)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "%s needs gradients, which the trajectory kernel does not provide "
                       "(allowed: derivative-free algorithms: %s)",
                       name, list);
    a->global = starts_with(name, "GN_") || starts_with(name, "G_");
    a->uses_local = strstr(name, "AUGLAG") != NULL || strstr(name, "MLSL") != NULL;
    /* NLopt refuses inequality constraints for algorithms that cannot take them: ask it */
    nlopt_opt probe = nlopt_create((nlopt_algorithm)alg, 2);
    if (probe) {
        double tol[1] = {0};
        a->constraints =
            nlopt_add_inequality_mconstraint(probe, 1, probe_constraint, NULL, tol) >= 0;
        nlopt_destroy(probe);
    }
    return SB_OK;
}

int sb_algo_check(const char *name, const char *local, int maxeval, double maxtime, double xtol_rel,
                  double ftol_rel, const char **field, char *msg, size_t msglen)
{
    sb_algo a, l;
    *field = "algorithm";
    int st = sb_algo_lookup(name, &a, msg, msglen);
    if (st) return st;
    if (local && *local) {
        *field = "local_algorithm";
        if (!a.uses_local)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "'%s': only AUGLAG and MLSL use a local optimizer, %s does not "
                           "(allowed: leave it out)",
                           local, name);
        st = sb_algo_lookup(local, &l, msg, msglen);
        if (st) return st;
        if (l.uses_local)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "'%s' itself needs a local optimizer (allowed: LN_* or GN_* other "
                           "than AUGLAG and MLSL)",
                           local);
        if (strstr(name, "MLSL") && l.global)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "MLSL runs local searches: '%s' is global (allowed: LN_*)", local);
    }
    *field = "maxeval";
    if (a.global && maxeval <= 0 && maxtime <= 0)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "%s is a global algorithm and needs a stopping budget (allowed: "
                       "maxeval >= 1 or maxtime_s > 0)",
                       name);
    if (maxeval <= 0 && maxtime <= 0 && xtol_rel <= 0 && ftol_rel <= 0)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "no stopping criterion (allowed: maxeval, maxtime_s, xtol_rel, ftol_rel)");
    return SB_OK;
}

/* ---- the objective ---- */

typedef enum {
    CON_PETAL_MIN,
    CON_PETAL_MAX,
    CON_SABOT_MIN,
    CON_SABOT_MAX,
    CON_CAVITY_WALL,
    CON_CAVITY_FRONT,
    CON_CAVITY_REAR,
    CON_INNER_FACE,
    CON_SCOOP_POSITION,
    CON_SCOOP_RADIUS,
    CON_FRONT_FACE,
    CON_CHAMFER_LENGTH
} con_kind;

typedef struct con_def {
    con_kind kind;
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

/* Integer field (a number with no fraction), optional. */
static int get_int_opt(sb_ynode parent, const char *key, const char *ctx, double lo, double hi,
                       int *v, char *err, size_t errlen)
{
    sb_ynode n = sb_ymap_get(parent, key);
    if (!sb_ynode_present(n)) return SB_OK;
    char field[160];
    if (ctx && *ctx)
        snprintf(field, sizeof field, "%s.%s", ctx, key);
    else
        snprintf(field, sizeof field, "%s", key);
    long x = 0;
    int st = sb_ynode_integer(n, field, (long)lo, (long)hi, &x, err, errlen);
    if (st) return st;
    *v = (int)x;
    return SB_OK;
}

static int add_con(sb_objective *o, con_kind k, const char *name, double bound, double scale,
                   int geometric)
{
    if (o->ncons >= OBJ_MAX_CONS) return SB_ERR_INPUT;
    con_def *c = &o->cons[o->ncons++];
    c->kind = k;
    snprintf(c->name, sizeof c->name, "%s", name);
    c->bound = bound;
    c->scale = scale;
    c->geometric = geometric;
    return SB_OK;
}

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
    static const char *const vkeys[] = {"lower", "upper", "initial", NULL};
    for (size_t i = 0; i < n; i++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(vars, i, &kn, &vn);
        char ctx[160];
        snprintf(ctx, sizeof ctx, "variables.%s", key);
        if (!sb_ynode_is_map(vn))
            return sb_yerr(vn, ctx, err, errlen,
                           "expected a map {lower: ..., upper: ..., initial: ...}");
        st = sb_ymap_check_keys(vn, vkeys, ctx, err, errlen);
        if (st) return st;
        double lo = 0, hi = 0, base = 0;
        st = sb_yget_number(vn, "lower", ctx, -INFINITY, INFINITY, &lo, err, errlen);
        if (!st) st = sb_yget_number(vn, "upper", ctx, -INFINITY, INFINITY, &hi, err, errlen);
        if (st) return st;
        if (!(hi > lo))
            return sb_yerr(sb_ymap_get(vn, "upper"), ctx, err, errlen,
                           "upper %g is not above lower %g (allowed: lower < upper)", hi, lo);
        if (sb_design_get_number(&o->base, key, &base))
            return sb_yerr(kn, ctx, err, errlen, "not a numeric design parameter");
        double init = base;
        sb_ynode in = sb_ymap_get(vn, "initial");
        st = sb_yget_number_opt(vn, "initial", ctx, -INFINITY, INFINITY, &init, err, errlen);
        if (st) return st;
        if (init < lo || init > hi) {
            if (sb_ynode_present(in))
                return sb_yerr(in, ctx, err, errlen,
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
    static const char *const tkeys[] = {"weight", "scale", "if_not_reached", NULL};
    int any_weight = 0;
    for (size_t i = 0; i < n; i++) {
        sb_ynode kn, vn;
        const char *m = sb_ymap_key_at(obj, i, &kn, &vn);
        char ctx[160];
        snprintf(ctx, sizeof ctx, "objective.%s", m);
        if (!sb_ynode_is_map(vn))
            return sb_yerr(vn, ctx, err, errlen, "expected a map {weight: ..., scale: ...%s}",
                           is_separation_metric(m) ? ", if_not_reached: ..." : "");
        st = sb_ymap_check_keys(vn, tkeys, ctx, err, errlen);
        if (st) return st;
        term_def *t = &o->terms[i];
        t->metric = sb_objective_metric_index(o, m);
        st = sb_yget_number(vn, "weight", ctx, -INFINITY, INFINITY, &t->weight, err, errlen);
        if (!st) st = sb_yget_number(vn, "scale", ctx, -INFINITY, INFINITY, &t->scale, err, errlen);
        if (st) return st;
        if (!(t->scale > 0))
            return sb_yerr(sb_ymap_get(vn, "scale"), ctx, err, errlen,
                           "scale %g (allowed: > 0, in the metric's units)", t->scale);
        sb_ynode nr = sb_ymap_get(vn, "if_not_reached");
        t->has_nr = sb_ynode_present(nr);
        if (t->has_nr) {
            st =
                sb_yget_number(vn, "if_not_reached", ctx, -INFINITY, INFINITY, &t->nr, err, errlen);
            if (st) return st;
        } else if (is_separation_metric(m)) {
            return sb_yerr(kn, ctx, err, errlen,
                           "missing if_not_reached: the value this metric counts as when "
                           "separation is not reached within the run (allowed: a number in the "
                           "metric's units, e.g. a distance beyond run.until_downrange_m)");
        }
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
    double pmin = NAN, pmax = NAN, smin = NAN, smax = NAN;
    o->petals = DEFAULT_PETALS;
    o->min_wall = DEFAULT_MIN_WALL_MM;
    o->con_tol = DEFAULT_CON_TOL;
    if (sb_ynode_present(c)) {
        if (!sb_ynode_is_map(c)) return sb_yerr(c, "constraints", err, errlen, "expected a map");
        static const char *const ckeys[] = {
            "petal_mass_min_kg", "petal_mass_max_kg", "sabot_mass_min_kg", "sabot_mass_max_kg",
            "petals_per_sabot",  "min_wall_mm",       "tolerance",         NULL};
        int st = sb_ymap_check_keys(c, ckeys, "constraints", err, errlen);
        if (!st)
            st = sb_yget_number_opt(c, "petal_mass_min_kg", "constraints", 0, INFINITY, &pmin, err,
                                    errlen);
        if (!st)
            st = sb_yget_number_opt(c, "petal_mass_max_kg", "constraints", 0, INFINITY, &pmax, err,
                                    errlen);
        if (!st)
            st = sb_yget_number_opt(c, "sabot_mass_min_kg", "constraints", 0, INFINITY, &smin, err,
                                    errlen);
        if (!st)
            st = sb_yget_number_opt(c, "sabot_mass_max_kg", "constraints", 0, INFINITY, &smax, err,
                                    errlen);
        if (!st)
            st = get_int_opt(c, "petals_per_sabot", "constraints", 1, 64, &o->petals, err, errlen);
        if (!st)
            st = sb_yget_number_opt(c, "min_wall_mm", "constraints", 0, INFINITY, &o->min_wall, err,
                                    errlen);
        if (!st)
            st = sb_yget_number_opt(c, "tolerance", "constraints", 0, 1, &o->con_tol, err, errlen);
        if (st) return st;
        if (pmin > 0 && pmax > 0 && !(pmax > pmin))
            return sb_yerr(sb_ymap_get(c, "petal_mass_max_kg"), "constraints.petal_mass_max_kg",
                           err, errlen, "%g is not above petal_mass_min_kg %g (allowed: min < max)",
                           pmax, pmin);
        if (smin > 0 && smax > 0 && !(smax > smin))
            return sb_yerr(sb_ymap_get(c, "sabot_mass_max_kg"), "constraints.sabot_mass_max_kg",
                           err, errlen, "%g is not above sabot_mass_min_kg %g (allowed: min < max)",
                           smax, smin);
    }
    /* mass margins, scaled by their bounds (relative margins) */
    if (pmin > 0) add_con(o, CON_PETAL_MIN, "petal_mass_min_kg", pmin, pmin, 0);
    if (pmax > 0) add_con(o, CON_PETAL_MAX, "petal_mass_max_kg", pmax, pmax, 0);
    if (smin > 0) add_con(o, CON_SABOT_MIN, "sabot_mass_min_kg", smin, smin, 0);
    if (smax > 0) add_con(o, CON_SABOT_MAX, "sabot_mass_max_kg", smax, smax, 0);
    /* geometric margins (mm), scaled by the base design's wall thickness */
    const sb_geometry *g = &o->base.geom;
    double wall = (g->R_b - g->r_p) * MM;
    if (!(wall > 0)) wall = 1;
    int cavity = g->has_cavity;
    for (size_t i = 0; i < o->nvars; i++)
        if (starts_with(o->keys[i], "geometry.cavity.")) cavity = 1; /* set_number adds it */
    if (cavity) {
        add_con(o, CON_CAVITY_WALL, "cavity_wall_mm", 0, wall, 1);
        add_con(o, CON_CAVITY_FRONT, "cavity_front_mm", 0, wall, 1);
        add_con(o, CON_CAVITY_REAR, "cavity_rear_mm", 0, wall, 1);
    }
    add_con(o, CON_INNER_FACE, "inner_face_mm", 0, wall, 1);
    add_con(o, CON_SCOOP_POSITION, "scoop_position_mm", 0, wall, 1);
    add_con(o, CON_SCOOP_RADIUS, "scoop_radius_mm", 0, wall, 1);
    add_con(o, CON_FRONT_FACE, "front_face_mm", 0, wall, 1);
    if (g->leading_edge == SB_LE_RING)
        add_con(o, CON_CHAMFER_LENGTH, "chamfer_length_mm", 0, wall, 1);
    return SB_OK;
}

static int parse_method(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode m;
    int st = sb_ymap_require_map(root, "method", "", &m, err, errlen);
    if (st) return st;
    static const char *const mkeys[] = {
        "algorithm", "local_algorithm", "maxeval", "maxtime_s", "xtol_rel",
        "ftol_rel",  "initial_step",    "seed",    "starts",    NULL};
    st = sb_ymap_check_keys(m, mkeys, "method", err, errlen);
    if (st) return st;
    sb_method *me = &o->method;
    memset(me, 0, sizeof *me);
    me->seed = 1;
    me->starts = 1;
    me->pareto_points = DEFAULT_PARETO_POINTS;
    st = sb_yget_string(m, "algorithm", "method", me->algorithm, sizeof me->algorithm, err, errlen);
    if (!st)
        st = sb_yget_string_opt(m, "local_algorithm", "method", me->local_algorithm,
                                sizeof me->local_algorithm, err, errlen);
    if (!st) st = get_int_opt(m, "maxeval", "method", 0, 1e8, &me->maxeval, err, errlen);
    if (!st)
        st = sb_yget_number_opt(m, "maxtime_s", "method", 0, INFINITY, &me->maxtime, err, errlen);
    if (!st) st = sb_yget_number_opt(m, "xtol_rel", "method", 0, 1, &me->xtol_rel, err, errlen);
    if (!st) st = sb_yget_number_opt(m, "ftol_rel", "method", 0, 1, &me->ftol_rel, err, errlen);
    if (!st)
        st = sb_yget_number_opt(m, "initial_step", "method", 0, 1, &me->initial_step, err, errlen);
    int seed = 1;
    if (!st) st = get_int_opt(m, "seed", "method", 0, 2147483647.0, &seed, err, errlen);
    if (!st) st = get_int_opt(m, "starts", "method", 1, 1000, &me->starts, err, errlen);
    if (st) return st;
    me->seed = (unsigned long)seed;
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
        static const char *const pkeys[] = {"points", NULL};
        st = sb_ymap_check_keys(p, pkeys, "pareto", err, errlen);
        if (!st) st = get_int_opt(p, "points", "pareto", 1, 100, &me->pareto_points, err, errlen);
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
    static const char *const keys[] = {"name",      "base_design", "fixed",       "variables",
                                       "objective", "penalties",   "constraints", "method",
                                       "pareto",    NULL};
    int st = sb_ymap_check_keys(root, keys, "", err, errlen);
    if (st) return st;
    st = sb_yget_string_opt(root, "name", "", o->name, sizeof o->name, err, errlen);
    if (st) return st;
    char rel[SB_PATH_MAX];
    st = sb_yget_string(root, "base_design", "", rel, sizeof rel, err, errlen);
    if (st) return st;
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
    static const char *const pkeys[] = {"infeasible", "kernel_failure", NULL};
    st = sb_ymap_check_keys(pen, pkeys, "penalties", err, errlen);
    if (!st)
        st = sb_yget_number(pen, "infeasible", "penalties", -INFINITY, INFINITY, &o->pen_infeasible,
                            err, errlen);
    if (!st)
        st = sb_yget_number(pen, "kernel_failure", "penalties", -INFINITY, INFINITY,
                            &o->pen_failure, err, errlen);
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

int sb_objective_margins(const sb_objective *o, const sb_design *d, double *margins,
                         double *petal_mass)
{
    const sb_geometry *g = &d->geom;
    /* the scoop's foot on the projectile: xi_a = xi_ls + (r_s - r_p) / tan(delta_s) */
    double xi_a = g->xi_ls + (g->r_s - g->r_p) / tan(g->delta_s);
    int ring = g->leading_edge == SB_LE_RING;
    double l_ch = ring && g->chamfer_height > 0 && g->chamfer_angle > 0
                      ? g->chamfer_height / tan(g->chamfer_angle)
                      : 0;
    double m = NAN;
    sb_petal p;
    char e2[256];
    if (sb_petal_build(d, &p, e2, sizeof e2) == SB_OK)
        m = p.mp.mass;
    else if (d->mass.has_explicit)
        m = d->mass.mass;
    else if (d->mass.petal_mass > 0)
        m = d->mass.petal_mass;
    if (petal_mass) *petal_mass = m;
    int geo_ok = 1;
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
        /* the cavity fits in the wall: R_b - r_p - h - min_wall >= 0 */
        case CON_CAVITY_WALL:
            v = (g->R_b - g->r_p - g->cav_h) * MM - o->min_wall;
            break;
        /* the cavity lies on the inner face, between its front end xi_a and the heel L */
        case CON_CAVITY_FRONT:
            v = (g->xi_c - xi_a) * MM;
            break;
        case CON_CAVITY_REAR:
            v = (g->L - g->xi_c - g->cav_l) * MM;
            break;
        /* the lifting surface lies on the petal: L - xi_a >= 0 and xi_ls >= 0 */
        case CON_INNER_FACE:
            v = (g->L - xi_a) * MM;
            break;
        case CON_SCOOP_POSITION:
            v = g->xi_ls * MM;
            break;
        /* the scoop's top lies above the projectile */
        case CON_SCOOP_RADIUS:
            v = (g->r_s - g->r_p) * MM;
            break;
        /* ... and below the bore; a ring's chamfer fits in the ring's height R_b - r_s */
        case CON_FRONT_FACE:
            v = (g->R_b - g->r_s - (ring ? g->chamfer_height : 0)) * MM;
            break;
        /* the ring's chamfer fits ahead of the scoop: xi_ls - l_ch >= 0 */
        case CON_CHAMFER_LENGTH:
            v = (g->xi_ls - l_ch) * MM;
            break;
        }
        margins[i] = v;
        if (c->geometric && !(v >= -GEO_TOL_MM)) geo_ok = 0;
    }
    return geo_ok;
}

int sb_objective_default_runner(const sb_design *d, const char *const *names, size_t n,
                                double *values, int *reached, char *err, size_t errlen,
                                void *user_data)
{
    (void)user_data;
    sb_result res;
    memset(&res, 0, sizeof res);
    int st = sb_run(d, &res, err, errlen);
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
        ev->status = SB_EVAL_INFEASIBLE;
        ev->objective = o->pen_infeasible;
        snprintf(ev->reason, sizeof ev->reason, "%s", e2);
        return SB_OK;
    }
    double m;
    if (!sb_objective_margins(o, &d, ev->margins, &m)) {
        size_t worst = o->ncons;
        for (size_t i = 0; i < o->ncons; i++) {
            if (!o->cons[i].geometric) continue;
            if (worst == o->ncons || isnan(ev->margins[i]) || ev->margins[i] < ev->margins[worst])
                worst = i;
            if (isnan(ev->margins[i])) break;
        }
        ev->status = SB_EVAL_INFEASIBLE;
        ev->objective = o->pen_infeasible;
        snprintf(ev->reason, sizeof ev->reason, "geometric margin %s = %.6g < 0 (kernel not run)",
                 o->cons[worst].name, ev->margins[worst]);
        return SB_OK;
    }
    if (sb_design_validate(&d, e2, sizeof e2)) {
        ev->status = SB_EVAL_INFEASIBLE;
        ev->objective = o->pen_infeasible;
        snprintf(ev->reason, sizeof ev->reason, "invalid design (kernel not run): %.440s", e2);
        return SB_OK;
    }
    e2[0] = '\0';
    int st = o->runner(&d, o->mnames, o->nmetrics, ev->metrics, ev->reached, e2, sizeof e2,
                       o->runner_ud);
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
