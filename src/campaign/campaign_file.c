/* campaign_file.c: the campaign-file parser (sb_campaign_load: a `studies:` list of
 * optimisations, parameter studies and Pareto fronts, each over an objective file) and the
 * one-study campaign of `sabot optimize` / `sabot pareto` (sb_campaign_single). Every error is
 * one located line "FILE:LINE:COL: error: FIELD: ..." (SB_ERR_INPUT). The fixed-shape mappings
 * (the top level, each study's fields by kind, each variable of a parameter study) are key
 * tables read by core/keytable.h, as in an objective file; the study list, its kind (which
 * picks the table) and the variables' design keys are read here. Depends on campaign_impl.h,
 * objective.h, design.h (the number keys a parameter study may sweep), keytable.h,
 * yamlutil.h, fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/keytable.h"
#include "core/yamlutil.h"
#include "sabot/design.h"

void sbi_study_init(study *s)
{
    s->starts = s->maxeval = s->sample_points = -1;
    s->seed = -1;
}

static int join_rel(char *buf, size_t len, const char *dir, const char *rel)
{
    int w = rel[0] == '/' ? snprintf(buf, len, "%s", rel) : snprintf(buf, len, "%s/%s", dir, rel);
    return w >= 0 && (size_t)w < len ? SB_OK : SB_ERR_INPUT;
}

/* ---- fixed-shape mappings: key tables (core/keytable.h) ---- */

/* One variable of a parameter study: variables.KEY = {lower, upper[, points]} (grid) or
 * {lower, upper} (lhs), in the key's units. */
typedef struct pvar_row {
    double lower, upper;
    int points;
} pvar_row;
static const sb_key pvar_grid_keys[] = {
    SB_KEY_REAL("lower", pvar_row, lower, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "lower bound, in the key's units"),
    SB_KEY_REAL("upper", pvar_row, upper, 1.0, -INFINITY, INFINITY, SB_KEY_REQUIRED,
                "upper bound, above lower"),
    SB_KEY_INT("points", pvar_row, points, 2, 1000, SB_KEY_REQUIRED,
               "grid points, both bounds included"),
};
static const sb_keytable pvar_grid_table = {pvar_grid_keys, SB_NKEYS(pvar_grid_keys), NULL};
/* lhs: the same rows but the last (points) */
static const sb_keytable pvar_lhs_table = {pvar_grid_keys, SB_NKEYS(pvar_grid_keys) - 1, NULL};

/* A study: the fields of its kind, a table per kind (a parameter study: per sampling). kind is
 * read first, by hand (it picks the table), and again by the table, which lists it among the
 * allowed words in its place. */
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
static const char *const study_kinds[] = {"optimize", "parameter", "pareto", "uncertainty", NULL};
static const char *const samplings[] = {"grid", "lhs", NULL};

#define ROW_NAME                                                                                   \
    SB_KEY_STRING("name", study_row, name, SB_KEY_REQUIRED, "study name, a folder name")
#define ROW_KIND                                                                                   \
    SB_KEY_ENUM("kind", study_row, kind, study_kinds, SB_KEY_REQUIRED,                             \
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

static const sb_key optimize_keys[] = {
    ROW_NAME,
    ROW_KIND,
    ROW_OBJECTIVE,
    SB_KEY_INT("starts", study_row, starts, 1, 1000, 0,
               "starts (k >= 1 from seeded points); sample-polish: the polishes"),
    ROW_SEED,
    ROW_MAXEVAL,
    ROW_SAMPLE,
};
/* A parameter study's table depends on its sampling: a grid takes its points per variable,
 * a Latin hypercube its total number of points. */
#define ROW_SAMPLING                                                                               \
    SB_KEY_ENUM("sampling", study_row, sampling, samplings, 0, "grid (default) or lhs")
static const sb_key grid_keys[] = {ROW_NAME, ROW_KIND, ROW_OBJECTIVE, ROW_SAMPLING, ROW_SEED};
static const char *const grid_extra[] = {"points", "variables", NULL}; /* points: refused */
static const sb_key lhs_keys[] = {
    ROW_NAME,
    ROW_KIND,
    ROW_OBJECTIVE,
    ROW_SAMPLING,
    ROW_SEED,
    SB_KEY_INT("points", study_row, points, 2, MAX_PARAM_POINTS, SB_KEY_REQUIRED,
               "Latin-hypercube points"),
};
static const char *const lhs_extra[] = {"variables", NULL};
static const sb_key pareto_keys[] = {
    ROW_NAME,
    ROW_KIND,
    ROW_OBJECTIVE,
    SB_KEY_INT("points", study_row, points, 1, 100, 0, "bounds between the two ends"),
    ROW_SEED,
    ROW_MAXEVAL,
    ROW_SAMPLE,
    SB_KEY_INT("starts", study_row, starts, 1, 1000, 0,
               "sample-polish: the polishes of each phase"),
};
static const sb_keytable optimize_table = {optimize_keys, SB_NKEYS(optimize_keys), NULL};
static const sb_keytable grid_table = {grid_keys, SB_NKEYS(grid_keys), grid_extra};
static const sb_keytable lhs_table = {lhs_keys, SB_NKEYS(lhs_keys), lhs_extra};
static const sb_keytable pareto_table = {pareto_keys, SB_NKEYS(pareto_keys), NULL};

/* The top level: name (default: the file's stem); description is a free comment, not read;
 * studies is read by parse_root. */
static const sb_key root_keys[] = {
    SB_KEY_STRING("name", sb_campaign, name, 0, "campaign name (default: the file's stem)"),
};
static const char *const root_extra[] = {"description", "studies", NULL};
static const sb_keytable root_table = {root_keys, SB_NKEYS(root_keys), root_extra};

/* ---- studies ---- */

/* One variable of a parameter study: variables.KEY = {lower, upper[, points]}. *total: the
 * grid's points so far. */
static int parse_param_var(sb_ynode vn, const char *key, size_t j, study *s, size_t *total,
                           char *err, size_t errlen)
{
    char f[160];
    snprintf(f, sizeof f, "variables.%s", key);
    if (sb_design_key_is_integer(key))
        return sb_yerr(vn, f, err, errlen,
                       "an integer parameter cannot be a sampled variable (allowed: a "
                       "real-valued key; set it in the objective's fixed:)");
    if (!sb_ynode_is_map(vn))
        return sb_yerr(vn, f, err, errlen, "expected {lower: ..., upper: ...%s}",
                       s->lhs ? "" : ", points: ...");
    pvar_row row = {0, 0, 0};
    int st = sb_keytable_apply(vn, s->lhs ? &pvar_lhs_table : &pvar_grid_table, f, &row, NULL, err,
                               errlen);
    if (st) return st;
    if (!(row.upper > row.lower))
        return sb_yerr(sb_ymap_get(vn, "upper"), f, err, errlen,
                       "upper %g is not above lower %g (allowed: lower < upper)", row.upper,
                       row.lower);
    snprintf(s->pkeys[j], KEY_MAX, "%s", key);
    s->plo[j] = row.lower;
    s->phi[j] = row.upper;
    s->pgrid[j] = row.points;
    if (!s->lhs) *total *= (size_t)row.points;
    if (*total > MAX_PARAM_POINTS)
        return sb_yerr(vn, f, err, errlen,
                       "the grid has more than %d points (allowed: fewer, or sampling: lhs)",
                       MAX_PARAM_POINTS);
    return SB_OK;
}

/* The variables of a parameter study (s->lhs and s->npoints are set). */
static int parse_parameter(sb_ynode item, const char *ctx, study *s, char *err, size_t errlen)
{
    sb_ynode vars;
    int st = sb_ymap_require_map(item, "variables", ctx, &vars, err, errlen);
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

/* name (a folder name, unique) and objective (a file that exists, loaded) of study idx, as
 * the table read them into row. */
static int check_name(const sb_campaign *c, sb_ynode item, size_t idx, study *s, char *err,
                      size_t errlen)
{
    sb_ynode nn = sb_ymap_get(item, "name");
    if (!sb_safe_name(s->name))
        return sb_yerr(nn, "name", err, errlen, "'%s' is not a folder name (allowed: %s)", s->name,
                       SB_SAFE_NAME_ALLOWED);
    for (size_t j = 0; j < idx; j++)
        if (!strcmp(c->studies[j].name, s->name))
            return sb_yerr(nn, "name", err, errlen,
                           "study '%s' is listed twice (allowed: unique names)", s->name);
    return SB_OK;
}

static int check_name_objective(const sb_campaign *c, const char *dir, sb_ynode item,
                                const study_row *row, size_t idx, study *s, char *err,
                                size_t errlen)
{
    snprintf(s->name, sizeof s->name, "%s", row->name);
    int st = check_name(c, item, idx, s, err, errlen);
    if (st) return st;
    sb_ynode on = sb_ymap_get(item, "objective");
    if (join_rel(s->obj_path, sizeof s->obj_path, dir, row->objective))
        return sb_yerr(on, "objective", err, errlen, "path too long");
    if (!sb_path_exists(s->obj_path))
        return sb_yerr(on, "objective", err, errlen,
                       "cannot read '%s' (resolved to %s) (allowed: an objective file path "
                       "relative to the campaign file's folder)",
                       row->objective, s->obj_path);
    return sb_objective_load(s->obj_path, &s->obj, err, errlen);
}

static int parse_study(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx, study *s,
                       char *err, size_t errlen)
{
    char ctx[64];
    snprintf(ctx, sizeof ctx, "studies[%zu]", idx);
    int st = sb_keytable_expect_map(item, ctx, "a study: name, kind, objective or uncertainty", err,
                                    errlen);
    if (st) return st;
    int kind = -1;
    if (!sb_ynode_present(sb_ymap_get(item, "kind")))
        return sb_yerr(
            item, ctx, err, errlen,
            "kind: missing required field (allowed: optimize, parameter, pareto, uncertainty)");
    st = sb_yget_enum_opt(item, "kind", ctx, study_kinds, &kind, err, errlen);
    if (st) return st;
    s->kind = (sb_study_kind)kind;
    if (kind == SB_STUDY_UNCERTAINTY) {
        sbi_study_init(s);
        st = sb_yget_string(item, "name", ctx, s->name, sizeof s->name, err, errlen);
        if (!st) st = check_name(c, item, idx, s, err, errlen);
        return st ? st : sbi_uqc_parse(item, dir, s, err, errlen);
    }
    const sb_keytable *t = &optimize_table;
    if (kind == SB_STUDY_PARETO) t = &pareto_table;
    if (kind == SB_STUDY_PARAMETER) {
        const char *sampling = sb_ynode_scalar(sb_ymap_get(item, "sampling")); /* NULL: absent */
        t = sampling && !strcmp(sampling, "lhs") ? &lhs_table : &grid_table;
    }
    study_row row = {.kind = kind, .starts = -1, .maxeval = -1, .seed = -1, .sample_points = -1};
    st = sb_keytable_apply(item, t, ctx, &row, NULL, err, errlen);
    if (!st) st = check_name_objective(c, dir, item, &row, idx, s, err, errlen);
    if (st) return st;
    sbi_study_init(s);
    if (row.starts > 0) s->starts = row.starts;
    if (row.maxeval > 0) s->maxeval = row.maxeval;
    if (row.sample_points > 0) s->sample_points = row.sample_points;
    if (row.seed >= 0) s->seed = row.seed;
    if (kind == SB_STUDY_PARETO) {
        s->points = row.points > 0 ? row.points : 0;
        return sbi_pareto_setup(s, err, errlen);
    }
    if (kind != SB_STUDY_PARAMETER) return SB_OK;
    s->lhs = row.sampling == 1;
    s->npoints = row.points;
    sb_ynode pn = sb_ymap_get(item, "points");
    if (!s->lhs && sb_ynode_present(pn))
        return sb_yerr(pn, "points", err, errlen,
                       "a grid takes its points per variable (allowed: variables.KEY.points, "
                       "or sampling: lhs)");
    return parse_parameter(item, ctx, s, err, errlen);
}

/* The root mapping: name, description, studies (a non-empty list); *studies receives it. */
static int parse_root(sb_campaign *c, sb_ynode root, sb_ynode *studies, char *err, size_t errlen)
{
    int st =
        sb_keytable_expect_map(root, "campaign file", "name, description, studies", err, errlen);
    if (!st) st = sb_keytable_apply(root, &root_table, "", c, NULL, err, errlen);
    if (!st && !sb_safe_name(c->name))
        st = sb_yerr(sb_ynode_present(sb_ymap_get(root, "name")) ? sb_ymap_get(root, "name") : root,
                     "name", err, errlen,
                     "'%s' cannot name the campaign's folder (allowed: %s; it defaults to the "
                     "file's stem)",
                     c->name, SB_SAFE_NAME_ALLOWED);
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
    sbi_study_init(s);
    s->points = pareto_points;
    snprintf(s->obj_path, sizeof s->obj_path, "%s", objective_path);
    int st = sb_objective_load(objective_path, &s->obj, err, errlen);
    if (!st && kind == SB_STUDY_PARETO) st = sbi_pareto_setup(s, err, errlen);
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
