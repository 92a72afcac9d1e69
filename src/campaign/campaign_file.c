/* campaign_file.c: the campaign-file parser (sb_campaign_load: a `studies:` list of
 * optimisations, parameter studies and Pareto fronts, each over an objective file) and the
 * one-study campaign of `sabot optimize` / `sabot pareto` (sb_campaign_single). Every error is
 * one located line "FILE:LINE:COL: error: FIELD: ..." (SB_ERR_INPUT).
 * Depends on campaign_impl.h, objective.h, design.h (the number keys a parameter study may
 * sweep), yamlutil.h, fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/yamlutil.h"
#include "sabot/design.h"

void study_init(study *s)
{
    s->starts = s->maxeval = -1;
    s->seed = -1;
}

static int join_rel(char *buf, size_t len, const char *dir, const char *rel)
{
    int w = rel[0] == '/' ? snprintf(buf, len, "%s", rel) : snprintf(buf, len, "%s/%s", dir, rel);
    return w >= 0 && (size_t)w < len ? SB_OK : SB_ERR_INPUT;
}

/* A study name becomes a folder name: letters, digits, '.', '_', '-'. */
static int safe_name(const char *s)
{
    if (!*s || s[0] == '.') return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '.' || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

/* A whole number parent[key] in [lo, hi]; *v is left as it is when the key is absent and
 * not required. "1.7" is refused, located, as in an objective file (sb_ynode_integer). */
static int get_whole(sb_ynode parent, const char *key, const char *ctx, long lo, long hi,
                     int required, long *v, char *err, size_t errlen)
{
    double d = 0;
    int st = required
                 ? sb_yget_number(parent, key, ctx, (double)lo, (double)hi, &d, err, errlen)
                 : sb_yget_number_opt(parent, key, ctx, (double)lo, (double)hi, &d, err, errlen);
    sb_ynode n = sb_ymap_get(parent, key);
    if (st || !sb_ynode_present(n)) return st;
    char field[160];
    snprintf(field, sizeof field, "%s.%s", ctx, key);
    return sb_ynode_integer(n, field, lo, hi, v, err, errlen);
}

/* One variable of a parameter study: variables.KEY = {lower, upper[, points]}. *total: the
 * grid's points so far. */
static int parse_param_var(sb_ynode vn, const char *key, size_t j, study *s, size_t *total,
                           char *err, size_t errlen)
{
    static const char *const vk_grid[] = {"lower", "upper", "points", NULL};
    static const char *const vk_lhs[] = {"lower", "upper", NULL};
    char f[160];
    snprintf(f, sizeof f, "variables.%s", key);
    if (!sb_ynode_is_map(vn))
        return sb_yerr(vn, f, err, errlen, "expected {lower: ..., upper: ...%s}",
                       s->lhs ? "" : ", points: ...");
    int st = sb_ymap_check_keys(vn, s->lhs ? vk_lhs : vk_grid, f, err, errlen);
    if (st) return st;
    double lo = 0, hi = 0, np = 0;
    st = sb_yget_number(vn, "lower", f, -INFINITY, INFINITY, &lo, err, errlen);
    if (!st) st = sb_yget_number(vn, "upper", f, -INFINITY, INFINITY, &hi, err, errlen);
    if (!st && !s->lhs) st = sb_yget_number(vn, "points", f, 2, 1000, &np, err, errlen);
    if (st) return st;
    if (!(hi > lo))
        return sb_yerr(sb_ymap_get(vn, "upper"), f, err, errlen,
                       "upper %g is not above lower %g (allowed: lower < upper)", hi, lo);
    if (np != floor(np))
        return sb_yerr(sb_ymap_get(vn, "points"), f, err, errlen,
                       "%g is not a whole number (allowed: 2 .. 1000)", np);
    snprintf(s->pkeys[j], KEY_MAX, "%s", key);
    s->plo[j] = lo;
    s->phi[j] = hi;
    s->pgrid[j] = (int)np;
    if (!s->lhs) *total *= (size_t)np;
    if (*total > MAX_PARAM_POINTS)
        return sb_yerr(vn, f, err, errlen,
                       "the grid has more than %d points (allowed: fewer, or sampling: lhs)",
                       MAX_PARAM_POINTS);
    return SB_OK;
}

/* The parameter-study fields of a study: sampling, points (lhs), variables. */
static int parse_parameter(sb_ynode item, const char *ctx, study *s, char *err, size_t errlen)
{
    static const char *const samp[] = {"grid", "lhs", NULL};
    int si = 0;
    int st = sb_yget_enum_opt(item, "sampling", ctx, samp, &si, err, errlen);
    if (st) return st;
    s->lhs = si == 1;
    sb_ynode pn = sb_ymap_get(item, "points");
    if (s->lhs) {
        long np = 0;
        st = get_whole(item, "points", ctx, 2, MAX_PARAM_POINTS, 1, &np, err, errlen);
        if (st) return st;
        s->npoints = (int)np;
    } else if (sb_ynode_present(pn)) {
        return sb_yerr(pn, "points", err, errlen,
                       "a grid takes its points per variable (allowed: variables.KEY.points, "
                       "or sampling: lhs)");
    }
    sb_ynode vars;
    st = sb_ymap_require_map(item, "variables", ctx, &vars, err, errlen);
    if (st) return st;
    st = sb_ymap_check_keys(vars, sb_design_number_keys(), "variables", err, errlen);
    if (st) return st;
    size_t n = sb_ymap_len(vars);
    if (n == 0 || n > MAX_PARAM_VARS)
        return sb_yerr(vars, "variables", err, errlen, "%zu keys (allowed: 1 .. %d)", n,
                       MAX_PARAM_VARS);
    size_t total = 1;
    for (size_t j = 0; j < n; j++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(vars, j, &kn, &vn);
        st = parse_param_var(vn, key, j, s, &total, err, errlen);
        if (st) return st;
    }
    s->npv = n;
    const char *keys[MAX_PARAM_VARS];
    for (size_t j = 0; j < n; j++)
        keys[j] = s->pkeys[j];
    char e2[512];
    if (sb_objective_set_variables(s->obj, n, keys, s->plo, s->phi, e2, sizeof e2))
        return sb_yerr(vars, "variables", err, errlen, "%s", e2);
    return SB_OK;
}

/* name (a folder name, unique) and objective (a file that exists, loaded) of study idx. */
static int parse_name_objective(const sb_campaign *c, const char *dir, sb_ynode item,
                                const char *ctx, size_t idx, study *s, char *err, size_t errlen)
{
    int st = sb_yget_string(item, "name", ctx, s->name, sizeof s->name, err, errlen);
    if (st) return st;
    sb_ynode nn = sb_ymap_get(item, "name");
    if (!safe_name(s->name))
        return sb_yerr(nn, "name", err, errlen,
                       "'%s' is not a folder name (allowed: letters, digits, '.', '_', '-', not "
                       "starting with '.')",
                       s->name);
    for (size_t j = 0; j < idx; j++)
        if (!strcmp(c->studies[j].name, s->name))
            return sb_yerr(nn, "name", err, errlen,
                           "study '%s' is listed twice (allowed: unique names)", s->name);
    char rel[SB_PATH_MAX];
    st = sb_yget_string(item, "objective", ctx, rel, sizeof rel, err, errlen);
    if (st) return st;
    sb_ynode on = sb_ymap_get(item, "objective");
    if (join_rel(s->obj_path, sizeof s->obj_path, dir, rel))
        return sb_yerr(on, "objective", err, errlen, "path too long");
    if (!sb_path_exists(s->obj_path))
        return sb_yerr(on, "objective", err, errlen,
                       "cannot read '%s' (resolved to %s) (allowed: an objective file path "
                       "relative to the campaign file's folder)",
                       rel, s->obj_path);
    return sb_objective_load(s->obj_path, &s->obj, err, errlen);
}

static int parse_study(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx, study *s,
                       char *err, size_t errlen)
{
    char ctx[64];
    snprintf(ctx, sizeof ctx, "studies[%zu]", idx);
    if (!sb_ynode_is_map(item))
        return sb_yerr(item, ctx, err, errlen,
                       "expected a study (a mapping with name, kind, objective)");
    static const char *const kinds[] = {"optimize", "parameter", "pareto", NULL};
    int kind = -1;
    if (!sb_ynode_present(sb_ymap_get(item, "kind")))
        return sb_yerr(item, ctx, err, errlen,
                       "kind: missing required field (allowed: optimize, parameter, pareto)");
    int st = sb_yget_enum_opt(item, "kind", ctx, kinds, &kind, err, errlen);
    if (st) return st;
    s->kind = (sb_study_kind)kind;
    static const char *const k_opt[] = {"name", "kind",    "objective", "starts",
                                        "seed", "maxeval", NULL};
    static const char *const k_par[] = {"name",   "kind", "objective", "sampling",
                                        "points", "seed", "variables", NULL};
    static const char *const k_pto[] = {"name", "kind",    "objective", "points",
                                        "seed", "maxeval", NULL};
    st = sb_ymap_check_keys(item, kind == 0 ? k_opt : kind == 1 ? k_par : k_pto, ctx, err, errlen);
    if (!st) st = parse_name_objective(c, dir, item, ctx, idx, s, err, errlen);
    if (st) return st;
    study_init(s);
    long v = -1;
    st = get_whole(item, "starts", ctx, 1, 1000, 0, &v, err, errlen);
    if (st) return st;
    if (v > 0) s->starts = (int)v;
    v = -1;
    st = get_whole(item, "maxeval", ctx, 1, 100000000, 0, &v, err, errlen);
    if (st) return st;
    if (v > 0) s->maxeval = (int)v;
    v = -1;
    st = get_whole(item, "seed", ctx, 0, 2147483647, 0, &v, err, errlen);
    if (st) return st;
    if (v >= 0) s->seed = v;
    if (kind == SB_STUDY_PARETO) {
        v = -1;
        st = get_whole(item, "points", ctx, 1, 100, 0, &v, err, errlen);
        if (st) return st;
        s->points = v > 0 ? (int)v : 0;
        return pareto_setup(s, err, errlen);
    }
    if (kind == SB_STUDY_PARAMETER) return parse_parameter(item, ctx, s, err, errlen);
    return SB_OK;
}

/* The root mapping: name, description, studies (a non-empty list); *studies receives it. */
static int parse_root(sb_campaign *c, sb_ynode root, sb_ynode *studies, char *err, size_t errlen)
{
    if (!sb_ynode_is_map(root))
        return sb_yerr(root, "campaign file", err, errlen,
                       "expected a mapping with name and studies");
    static const char *const keys[] = {"name", "description", "studies", NULL};
    int st = sb_ymap_check_keys(root, keys, "", err, errlen);
    if (!st) st = sb_yget_string_opt(root, "name", "", c->name, sizeof c->name, err, errlen);
    if (st) return st;
    *studies = sb_ymap_get(root, "studies");
    if (!sb_ynode_is_seq(*studies) || sb_yseq_len(*studies) == 0)
        return sb_yerr(sb_ynode_present(*studies) ? *studies : root, "studies", err, errlen,
                       "%s (allowed: a list of studies, each with name, kind and objective)",
                       sb_ynode_present(*studies) ? "expected a non-empty list"
                                                  : "missing required field");
    c->n = sb_yseq_len(*studies);
    c->studies = calloc(c->n, sizeof(study));
    if (!c->studies) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    return SB_OK;
}

int sb_campaign_load(const char *path, sb_campaign **out, char *err, size_t errlen)
{
    *out = NULL;
    sb_campaign *c = calloc(1, sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    snprintf(c->path, sizeof c->path, "%s", path);
    sb_stem(path, c->name, sizeof c->name);
    c->text = sb_read_text(path, err, errlen);
    if (!c->text) {
        sb_campaign_free(c);
        return SB_ERR_INPUT;
    }
    sb_yaml_doc *doc = NULL;
    int st = sb_yaml_load_string(c->text, path, &doc, err, errlen);
    sb_ynode studies = {0};
    if (!st) st = parse_root(c, sb_yaml_root(doc), &studies, err, errlen);
    char dir[SB_PATH_MAX];
    sb_dirname(path, dir, sizeof dir);
    for (size_t i = 0; !st && i < c->n; i++)
        st = parse_study(c, dir, sb_yseq_at(studies, i), i, &c->studies[i], err, errlen);
    sb_yaml_free(doc);
    if (st) {
        sb_campaign_free(c);
        return st;
    }
    *out = c;
    return SB_OK;
}

int sb_campaign_single(const char *objective_path, sb_study_kind kind, int pareto_points,
                       sb_campaign **out, char *err, size_t errlen)
{
    *out = NULL;
    sb_campaign *c = calloc(1, sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    c->single = 1;
    c->n = 1;
    c->studies = calloc(1, sizeof(study));
    c->text = calloc(1, 1);
    if (!c->studies || !c->text) {
        sb_campaign_free(c);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    study *s = &c->studies[0];
    s->kind = kind;
    study_init(s);
    s->points = pareto_points;
    snprintf(s->obj_path, sizeof s->obj_path, "%s", objective_path);
    int st = sb_objective_load(objective_path, &s->obj, err, errlen);
    if (!st && kind == SB_STUDY_PARETO) st = pareto_setup(s, err, errlen);
    if (!st && kind == SB_STUDY_PARAMETER)
        st = sb_fail(err, errlen, SB_ERR_INPUT, "a parameter study needs a campaign file");
    if (st) {
        sb_campaign_free(c);
        return st;
    }
    snprintf(s->name, sizeof s->name, "%s", sb_objective_name(s->obj));
    snprintf(c->name, sizeof c->name, "%s", s->name);
    snprintf(c->path, sizeof c->path, "%s", objective_path);
    *out = c;
    return SB_OK;
}
