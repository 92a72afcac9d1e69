/* campaign_file.c: the campaign-file parser (sb_campaign_load: a `studies:` list of
 * optimisations, parameter studies, Pareto fronts, each over an objective file, and
 * uncertainty studies) and the one-study campaign of `sabot optimize` / `sabot pareto`
 * (sb_campaign_single). Every error is one located line "FILE:LINE:COL: error: FIELD: ..."
 * (SB_ERR_INPUT). The top level is a key table read by core/keytable.h, as in an objective
 * file; the study list and each study's kind are read here, and the kind's table of
 * operations (the table of kinds below, the only place that maps a kind to its operations)
 * reads the rest of the study (ops->parse).
 * Depends on campaign_impl.h, study_kind.h (the kinds), keytable.h, yamlutil.h, objective.h,
 * fsutil.h. */
#include "campaign/campaign_impl.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "core/keytable.h"
#include "core/yamlutil.h"
#include "core/numloc.h"

/* The kinds' operations, indexed by sb_study_kind (the words of study_kinds.c). */
static const sbi_study_ops *const kinds[SBI_NKINDS] = {
    [SB_STUDY_OPTIMIZE] = &sbi_optimize_ops,
    [SB_STUDY_PARAMETER] = &sbi_parameter_ops,
    [SB_STUDY_PARETO] = &sbi_pareto_ops,
    [SB_STUDY_UNCERTAINTY] = &sbi_uncertainty_ops,
};

/* The operations of kind k; NULL: no such kind. */
static const sbi_study_ops *kind_ops(sb_study_kind k)
{
    const sbi_study_ops *o = (unsigned)k < SBI_NKINDS ? kinds[k] : NULL;
    assert(!o || o->kind == k); /* each entry in its kind's place */
    return o;
}

/* The top level: name (default: the file's stem); description is a free comment, not read;
 * studies is read by parse_root. */
static const sb_key root_keys[] = {
    SB_KEY_STRING("name", sb_campaign, name, 0, "campaign name (default: the file's stem)"),
};
static const char *const root_extra[] = {"description", "studies", NULL};
static const sb_keytable root_table = {root_keys, SB_NKEYS(root_keys), root_extra};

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
    st = sb_yget_enum_opt(item, "kind", ctx, sbi_study_kind_words, &kind, err, errlen);
    if (st) return st;
    s->kind = (sb_study_kind)kind;
    s->ops = kind_ops(s->kind);
    return s->ops->parse(c, dir, item, idx, ctx, s, err, errlen);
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

static int campaign_load_in_c(const char *path, sb_campaign **out, char *err, size_t errlen)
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

int sb_campaign_load(const char *path, sb_campaign **out, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, campaign_load_in_c(path, out, err, errlen));
}

static int campaign_single_in_c(const char *objective_path, sb_study_kind kind, int pareto_points,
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
    s->ops = kind_ops(kind);
    sbi_study_init(s);
    s->points = pareto_points;
    snprintf(s->obj_path, sizeof s->obj_path, "%s", objective_path);
    if (!s->ops) {
        sb_campaign_free(c);
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "study kind %d (allowed: an sb_study_kind, 0 .. %d)", (int)kind,
                       SBI_NKINDS - 1);
    }
    int st = sb_objective_load(objective_path, &s->obj, err, errlen);
    if (!st) st = s->ops->single(s, err, errlen);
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

int sb_campaign_single(const char *objective_path, sb_study_kind kind, int pareto_points,
                       sb_campaign **out, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int,
                     campaign_single_in_c(objective_path, kind, pareto_points, out, err, errlen));
}
