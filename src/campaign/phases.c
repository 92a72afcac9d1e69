/* phases.c: the tasks of each phase of a campaign (campaign_impl.h lists the phases) for the
 * pool: every study's kind says what it runs in a phase (ops->tasks), from what the phases
 * before left; this file asks them, single-threaded and in study order, and keeps the task
 * lists and the steps the kinds share (their start line in the log, the sensitivity points
 * around the best point). A study that failed or was interrupted runs no later phase; a stop
 * before a phase leaves the studies it had work for interrupted.
 * Depends on campaign_impl.h, study_kind.h (results, strategy, camp_log), optimizer.h. */
#include "campaign/campaign_impl.h"

#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"

int sbi_tasks_add(sbi_tasks *l, task tk)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 64;
        task *t = realloc(l->t, cap * sizeof *t);
        if (!t) return SB_ERR_NOMEM;
        l->t = t;
        l->cap = cap;
    }
    l->t[l->n++] = tk;
    return SB_OK;
}

int sbi_tasks_starts(sbi_tasks *l, study *s)
{
    int st = SB_OK;
    for (int k = 0; k < sb_optimizer_starts(s->opt) && !st; k++)
        st = sbi_tasks_add(l, (task){.s = s, .kind = T_START, .k = k});
    return st;
}

int sbi_tasks_phase(sbi_tasks *l, study *s, int p)
{
    int st = SB_OK;
    for (int k = 0; k < sb_optimizer_starts(s->ph[p]) && !st; k++)
        st = sbi_tasks_add(l, (task){.s = s, .kind = T_PHASE, .k = p, .j = k});
    return st;
}

int sbi_tasks_points(sbi_tasks *l, study *s)
{
    int st = SB_OK;
    for (size_t k = 0; k < s->npts && !st; k++)
        st = sbi_tasks_add(l, (task){.s = s, .kind = T_POINT, .k = (int)k});
    return st;
}

void sbi_phase_log_start(crun *r, const study *s, const char *algo)
{
    const char *kind = sb_study_kind_name(s->kind);
    if (sbi_study_uses_sample(s))
        sbi_camp_log(r, "%s: %s of %s: a sample of %zu points, then %d polish%s by %s", s->name,
                     kind, s->obj_path, s->npts, s->polish, s->polish == 1 ? "" : "es", algo);
    else
        sbi_camp_log(r, "%s: %s of %s (%s)", s->name, kind, s->obj_path, algo);
    if (s->opt && sb_optimizer_wrapped(s->opt))
        sbi_camp_log(r, "%s: %s", s->name, sb_optimizer_algorithm_note(s->opt));
}

int sbi_phase_sensitivity(study *s, sbi_tasks *l, char *err, size_t errlen)
{
    const sb_optimizer *shape = NULL;
    const sb_eval *best = sbi_study_best_point(s, &shape);
    if (!best || !shape || !sb_optimizer_feasible(shape, best)) return SB_OK;
    int st = sbi_strategy_sens_plan(s, shape, best, err, errlen);
    for (size_t k = 0; k < s->sens.npts && !st; k++)
        st = sbi_tasks_add(l, (task){.s = s, .kind = T_SENS, .k = (int)k});
    return st;
}

int sbi_phase_tasks(crun *r, int phase, task **tasks, size_t *nt, char *err, size_t errlen)
{
    const sb_campaign *c = r->c;
    int stopped = r->o->stop && atomic_load(r->o->stop);
    sbi_tasks l = {*tasks, 0, 0};
    free(l.t);
    l.t = NULL;
    int st = SB_OK;
    for (size_t i = 0; i < c->n && !st; i++) {
        study *s = &c->studies[i];
        size_t before = l.n;
        if (phase == 1) {
            st = s->ops->tasks(r, s, phase, &l, err, errlen);
            continue;
        }
        if (s->failed || s->interrupted) continue;
        st = s->ops->tasks(r, s, phase, &l, err, errlen);
        if (stopped && l.n > before) { /* work left that a stop prevents */
            l.n = before;
            s->interrupted = 1;
        }
    }
    if (st == SB_ERR_NOMEM) st = sb_fail(err, errlen, st, "out of memory");
    *tasks = l.t;
    *nt = l.n;
    return st;
}
