/* study_outputs.c: the files of a study over an objective file, in its folder, after the run:
 * its results (results.c), history.csv, its kind's own tables (ops->tables: a front's
 * pareto.csv, front-NN.yaml, baselines.csv), best.yaml (the best point's design), the
 * sensitivities at the best point (sensitivity.csv) and summary.json, each written atomically.
 * A kind finishes its optimizers first (ops->outputs) and then calls this.
 * Depends on campaign_impl.h, study_kind.h (results, tables, reports, summary), fsutil.h. */
#include "campaign/campaign_impl.h"

#include "campaign/study_kind.h"

int sbi_study_outputs(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    int st = sb_mkdir_p(dir, err, errlen);
    if (!st) st = sbi_study_results(r, s, err, errlen);
    if (!st) st = sbi_write_history(s, dir, err, errlen);
    if (!st && s->ops->tables) st = s->ops->tables(s, dir, err, errlen);
    if (!st && s->best_ev) {
        /* an optimisation's design is its best record (best_ev: its re-evaluation) */
        const double *x = s->best_rec ? s->best_rec->x : s->best_ev->x;
        char name[SB_NAME_MAX];
        snprintf(name, sizeof name, "%.100s-best", s->name);
        st = sbi_write_design(s, x, dir, "best.yaml", name, err, errlen);
    }
    if (!st && s->has_sens) st = sbi_write_sensitivity(s, dir, err, errlen);
    if (!st) st = sbi_write_summary(s, dir, err, errlen);
    return st;
}
