/* objective_file.c: the objective-file parser (sb_objective_load, see objective.h): name,
 * base design, fixed (any design key, as text), variables, objective terms, penalties and
 * constraints; evaluate and response_constraints are objective_sections.c's, method and pareto
 * objective_method.c's. The fixed-shape sections (constraints, penalties, the rows of variables
 * and objective terms) are key tables read by core/keytable.h; the constraints registered are
 * the mass bounds and the geometric margins of geometry.h. Depends on objective_impl.h,
 * keytable.h, yamlutil.h, fsutil.h, design.h, geometry.h, kernel.h (the metric names),
 * units.h. */
#include "opt/objective_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "core/keytable.h"
#include "core/yamlutil.h"
#include "sabot/kernel.h"
#include "sabot/units.h"
#include "core/numloc.h"

#define DEFAULT_MIN_WALL_MM 0.5 /* wall left above the cavity when the file does not say */
#define DEFAULT_CON_TOL 1e-6
#define DEFAULT_PETALS 3

/* separation_* and the re-approach metrics, which exist only once the petal separated (a
 * discard's too: objective_metrics.c) */
static int is_separation_metric(const char *m)
{
    return sbi_obj_metric_reachable(m);
}

int sbi_obj_add_con(sb_objective *o, con_kind k, const char *name, double bound, double scale)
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
    int st = sbi_obj_add_con(o, CON_GEOMETRIC, names->m[id].name, 0, scale);
    if (st) return st;
    o->cons[o->ncons - 1].margin = id;
    o->cons[o->ncons - 1].geometric = 1;
    return SB_OK;
}

/* ---- fixed-shape sections: key tables (core/keytable.h) ---- */

/* One variable: variables.KEY: {lower, upper, initial} (file units of KEY): no range of their
 * own here, each is checked against KEY's row of the design table where the variables are
 * read. */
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

/* One term: objective.METRIC: {weight, scale, if_not_reached} (the metric's units, whose
 * magnitudes span 1e-17 N s to 1e3 m: any finite number; scale > 0 is checked where the term
 * is read). */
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
/* Physical ranges: the masses of the design file's petals (at most a tonne each, 64 of them),
 * a wall within the design's metre. */
static const sb_key con_keys[] = {
    SB_KEY_REAL("petal_mass_min_kg", con_fields, pmin, 1.0, 0, 1000, 0, "m - m_min >= 0"),
    SB_KEY_REAL("petal_mass_max_kg", con_fields, pmax, 1.0, 0, 1000, 0, "m_max - m >= 0"),
    SB_KEY_REAL("sabot_mass_min_kg", con_fields, smin, 1.0, 0, 64000, 0, "n m - M_min >= 0"),
    SB_KEY_REAL("sabot_mass_max_kg", con_fields, smax, 1.0, 0, 64000, 0, "M_max - n m >= 0"),
    SB_KEY_INT("petals_per_sabot", con_fields, petals, 1, 64, 0, "n, petals of one sabot"),
    SB_KEY_REAL("min_wall_mm", con_fields, min_wall, 1.0, 0, 1000, 0, "wall left above the cavity"),
    SB_KEY_REAL("tolerance", con_fields, tol, 1.0, 0, 1, 0, "feasibility tolerance, scaled"),
};
static const sb_keytable con_table = {con_keys, SB_NKEYS(con_keys), NULL};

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
static const char *const root_sections[] = {
    "fixed",  "variables", "objective", "penalties", "constraints", "response_constraints",
    "method", "pareto",    "evaluate",  "robust",    "discard",     NULL};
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
        if (sb_design_key_is_integer(key))
            return sb_yerr(kn, ctx, err, errlen,
                           "an integer parameter cannot be a continuous variable (allowed: a "
                           "real-valued key; set it under fixed:)");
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
    st = sb_ymap_check_keys(obj, o->base_names, "objective", err, errlen);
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
        t->metric = sbi_obj_base_index(o, m);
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
    if (!any_weight && !sb_ynode_present(sb_ymap_get(root, "robust")))
        return sb_yerr(obj, "objective", err, errlen,
                       "every weight is 0 (allowed: at least one non-zero weight, or a robust "
                       "term)");
    o->nterms = n;
    return SB_OK;
}

static int parse_constraints(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode c = sb_ymap_get(root, "constraints");
    con_fields cf = {NAN, NAN, NAN, NAN, DEFAULT_PETALS, DEFAULT_MIN_WALL_MM, DEFAULT_CON_TOL};
    if (sb_ynode_present(c)) {
        int st = sb_keytable_expect_map(c, "constraints", NULL, err, errlen);
        if (!st) st = sb_keytable_apply(c, &con_table, "constraints", &cf, NULL, err, errlen);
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
    if (pmin > 0) sbi_obj_add_con(o, CON_PETAL_MIN, "petal_mass_min_kg", pmin, pmin);
    if (pmax > 0) sbi_obj_add_con(o, CON_PETAL_MAX, "petal_mass_max_kg", pmax, pmax);
    if (smin > 0) sbi_obj_add_con(o, CON_SABOT_MIN, "sabot_mass_min_kg", smin, smin);
    if (smax > 0) sbi_obj_add_con(o, CON_SABOT_MAX, "sabot_mass_max_kg", smax, smax);
    /* geometric margins (mm, geometry.h), scaled by the base design's wall thickness */
    const sb_geometry *g = &o->base.geom;
    double wall = (g->R_b - g->r_p) * SB_MM_PER_M;
    if (!(wall > 0)) wall = 1;
    sb_margins names;
    sb_petal_margins(&o->base, &names);
    int cavity = g->has_cavity;
    for (size_t i = 0; i < o->nvars; i++)
        if (sb_starts_with(o->keys[i], "geometry.cavity.")) cavity = 1; /* set_number adds it */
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

/* fixed: any key of a design file (numbers, booleans, enums such as run.mode), set on the base
 * design as a design file would set it. */
static int parse_fixed(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode f = sb_ymap_get(root, "fixed");
    if (!sb_ynode_present(f)) return SB_OK;
    int st = sb_keytable_expect_map(f, "fixed", "design keys to values", err, errlen);
    if (!st) st = sb_ymap_check_keys(f, sb_design_keys(), "fixed", err, errlen);
    if (st) return st;
    for (size_t i = 0; i < sb_ymap_len(f); i++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(f, i, &kn, &vn);
        const char *text = sb_ynode_scalar(vn);
        if (!text || !*text)
            return sb_yerr(vn, "fixed", err, errlen, "%s: expected a value, found %s", key,
                           sb_ynode_kind(vn));
        char e2[512];
        if (sb_design_set_text(&o->base, key, text, e2, sizeof e2))
            return sb_yerr(vn, "fixed", err, errlen, "%s", e2);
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
    int st = sb_keytable_expect_map(root, "objective file",
                                    "base_design, variables, objective, penalties, constraints, "
                                    "method",
                                    err, errlen);
    if (st) return st;
    root_fields rf;
    snprintf(rf.name, sizeof rf.name, "%s", o->name);
    rf.base_design[0] = '\0';
    st = sb_keytable_apply(root, &root_table, "", &rf, NULL, err, errlen);
    if (st) return st;
    if (!sb_safe_name(rf.name)) {
        sb_ynode nn = sb_ymap_get(root, "name");
        return sb_yerr(sb_ynode_present(nn) ? nn : root, "name", err, errlen,
                       "'%s' cannot name the output folder (allowed: %s; it defaults to the "
                       "file's stem)",
                       rf.name, SB_SAFE_NAME_ALLOWED);
    }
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
    st = sbi_obj_parse_evaluate(o, root, err, errlen);
    if (!st) st = parse_objective_terms(o, root, err, errlen);
    if (st) return st;
    sb_ynode pen;
    st = sb_ymap_require_map(root, "penalties", "", &pen, err, errlen);
    if (st) return st;
    st = sb_keytable_apply(pen, &penalty_table, "penalties", o, NULL, err, errlen);
    if (!st) st = parse_constraints(o, root, err, errlen);
    if (!st) st = sbi_obj_parse_responses(o, root, err, errlen);
    if (!st) st = sbi_obj_parse_method(o, root, err, errlen);
    if (!st) st = sbi_obj_parse_robust(o, root, err, errlen);
    if (!st) st = sbi_obj_check_robust_metrics(o, err, errlen);
    if (!st) st = sbi_obj_parse_pareto(o, root, err, errlen);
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
    o->base_names = sb_metric_names();
    while (o->base_names[o->nbase])
        o->nbase++;
    o->nkernel = o->nbase;
    o->runner = sb_objective_default_runner;
    o->runner_is_kernel = 1;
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

static int objective_load_in_c(const char *path, sb_objective **obj, char *err, size_t errlen)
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

int sb_objective_load(const char *path, sb_objective **obj, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, objective_load_in_c(path, obj, err, errlen));
}

static int objective_load_string_in_c(const char *text, const char *name, const char *dir,
                                      sb_objective **obj, char *err, size_t errlen)
{
    return load_common(text, name, dir, obj, err, errlen);
}

int sb_objective_load_string(const char *text, const char *name, const char *dir,
                             sb_objective **obj, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, objective_load_string_in_c(text, name, dir, obj, err, errlen));
}

void sb_objective_free(sb_objective *obj)
{
    if (!obj) return;
    free(obj->text);
    free(obj->base_text);
    free(obj->mnames);
    free(obj->mnames_buf);
    free(obj->names_own);
    free(obj->discard_text);
    sbi_obj_robust_free(obj);
    free(obj);
}
