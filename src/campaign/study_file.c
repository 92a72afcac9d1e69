/* study_file.c: what the campaign-file mappings of the studies over an objective file share:
 * the rows every kind's key table has (study_kind.h: name, kind, objective, seed, ...), the
 * study's name (a folder name, unique) and objective file (found relative to the campaign
 * file, loaded), and the overrides of the objective's method. Each kind keeps its own key
 * table and what only it reads (study_optimize.c, study_parameter.c, study_pareto.c). Every
 * error is one located line "FILE:LINE:COL: error: FIELD: ..." (SB_ERR_INPUT).
 * Depends on campaign_impl.h, study_kind.h (study_row), keytable.h, yamlutil.h, objective.h,
 * fsutil.h. */
#include "campaign/campaign_impl.h"

#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "core/yamlutil.h"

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

int sbi_study_check_name(const sb_campaign *c, sb_ynode item, size_t idx, const study *s, char *err,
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

/* name (a folder name, unique) and objective (a file that exists, loaded) of study idx, as
 * the table read them into row. */
static int check_name_objective(const sb_campaign *c, const char *dir, sb_ynode item,
                                const study_row *row, size_t idx, study *s, char *err,
                                size_t errlen)
{
    snprintf(s->name, sizeof s->name, "%s", row->name);
    int st = sbi_study_check_name(c, item, idx, s, err, errlen);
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

int sbi_study_read_row(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx,
                       const char *ctx, const sb_keytable *t, study_row *row, study *s, char *err,
                       size_t errlen)
{
    *row = (study_row){
        .kind = (int)s->kind, .starts = -1, .maxeval = -1, .seed = -1, .sample_points = -1};
    int st = sb_keytable_apply(item, t, ctx, row, NULL, err, errlen);
    if (!st) st = check_name_objective(c, dir, item, row, idx, s, err, errlen);
    if (st) return st;
    sbi_study_init(s);
    if (row->starts > 0) s->starts = row->starts;
    if (row->maxeval > 0) s->maxeval = row->maxeval;
    if (row->sample_points > 0) s->sample_points = row->sample_points;
    if (row->seed >= 0) s->seed = row->seed;
    return SB_OK;
}
