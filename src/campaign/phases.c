/* phases.c: what each study runs in each phase of a campaign (campaign_impl.h lists the
 * phases), as tasks for the pool. Between two phases, single-threaded and in study order, it
 * sets up what the next phase needs from the one before: the polishes' start points (the best
 * distinct sample points), the bounds of a front, the sensitivity points around the best
 * point. A study that failed or was interrupted runs no later phase; a stop before a phase
 * leaves the studies it had work for interrupted.
 * Depends on campaign_impl.h (study, strategy, pareto), optimizer.h. */
#include "campaign/campaign_impl.h"

#include <stdlib.h>
#include <string.h>

typedef struct tlist {
    task *t;
    size_t n, cap;
} tlist;

static int add(tlist *l, task tk)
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

/* Tasks of every start of optimizer o (T_START of an optimisation, T_PHASE p of a front). */
static int add_starts(tlist *l, study *s, const sb_optimizer *o, task_kind kind, int p)
{
    int st = SB_OK;
    for (int k = 0; k < sb_optimizer_starts(o) && !st; k++)
        st = kind == T_START ? add(l, (task){.s = s, .kind = T_START, .k = k})
                             : add(l, (task){.s = s, .kind = T_PHASE, .k = p, .j = k});
    return st;
}

static int add_points(tlist *l, study *s)
{
    int st = SB_OK;
    for (size_t k = 0; k < s->npts && !st; k++)
        st = add(l, (task){.s = s, .kind = T_POINT, .k = (int)k});
    return st;
}

static void log_start(crun *r, const study *s)
{
    const char *algo = s->opt   ? sb_optimizer_algorithm_desc(s->opt)
                       : s->ph  ? sb_optimizer_algorithm_desc(s->ph[0])
                       : s->lhs ? "latin hypercube"
                                : "grid";
    if (sbi_study_uses_sample(s))
        sbi_camp_log(r, "%s: %s of %s: a sample of %zu points, then %d polish%s by %s", s->name,
                     sb_study_kind_name(s->kind), s->obj_path, s->npts, s->polish,
                     s->polish == 1 ? "" : "es", algo);
    else
        sbi_camp_log(r, "%s: %s of %s (%s)", s->name, sb_study_kind_name(s->kind), s->obj_path,
                     algo);
    if (s->opt && sb_optimizer_wrapped(s->opt))
        sbi_camp_log(r, "%s: %s", s->name, sb_optimizer_algorithm_note(s->opt));
}

static int phase1(crun *r, study *s, tlist *l)
{
    if (s->kind == SB_STUDY_UNCERTAINTY) return add_points(l, s);
    log_start(r, s);
    int st = add(l, (task){.s = s, .kind = T_BASELINE});
    if (st) return st;
    if (s->kind == SB_STUDY_PARAMETER || sbi_study_uses_sample(s)) return add_points(l, s);
    if (s->kind == SB_STUDY_OPTIMIZE) return add_starts(l, s, s->opt, T_START, 0);
    for (int p = 0; p < 2 && !st; p++)
        st = add_starts(l, s, s->ph[p], T_PHASE, p);
    return st;
}

/* The bounded runs of a front, after its two ends. */
static int add_bounded(crun *r, study *s, tlist *l, char *err, size_t errlen)
{
    for (int p = 0; p < 2; p++)
        sb_optimizer_finish(s->ph[p], 0, NULL, 0);
    int st = sbi_pareto_bounds(r, s, err, errlen);
    for (int p = 2; p < s->nph_run && !st; p++)
        st = add_starts(l, s, s->ph[p], T_PHASE, p);
    return st;
}

static int phase2(crun *r, study *s, tlist *l, char *err, size_t errlen)
{
    if (!sbi_study_uses_sample(s))
        return s->kind == SB_STUDY_PARETO ? add_bounded(r, s, l, err, errlen) : SB_OK;
    int st = SB_OK;
    if (s->kind == SB_STUDY_OPTIMIZE) {
        st = sbi_strategy_starts(s->opt, s->prec, s->npts, NULL, NULL, err, errlen);
        return st ? st : add_starts(l, s, s->opt, T_START, 0);
    }
    for (int p = 0; p < 2 && !st; p++) {
        st = sbi_pareto_polish_starts(s, p, err, errlen);
        if (!st) st = add_starts(l, s, s->ph[p], T_PHASE, p);
    }
    return st;
}

static int phase3(crun *r, study *s, tlist *l, char *err, size_t errlen)
{
    if (s->kind == SB_STUDY_OPTIMIZE) return add(l, (task){.s = s, .kind = T_FINAL});
    if (s->kind == SB_STUDY_PARETO && sbi_study_uses_sample(s))
        return add_bounded(r, s, l, err, errlen);
    return SB_OK;
}

/* The sensitivity points around the best feasible point of the search. */
static int phase4(study *s, tlist *l, char *err, size_t errlen)
{
    const sb_optimizer *shape = NULL;
    const sb_eval *best = sbi_study_best_point(s, &shape);
    if (!best || !shape || !sb_optimizer_feasible(shape, best)) return SB_OK;
    int st = sbi_strategy_sens_plan(s, shape, best, err, errlen);
    for (size_t k = 0; k < s->sens.npts && !st; k++)
        st = add(l, (task){.s = s, .kind = T_SENS, .k = (int)k});
    return st;
}

int sbi_phase_tasks(crun *r, int phase, task **tasks, size_t *nt, char *err, size_t errlen)
{
    const sb_campaign *c = r->c;
    int stopped = r->o->stop && atomic_load(r->o->stop);
    tlist l = {*tasks, 0, 0};
    free(l.t);
    l.t = NULL;
    int st = SB_OK;
    for (size_t i = 0; i < c->n && !st; i++) {
        study *s = &c->studies[i];
        size_t before = l.n;
        if (phase == 1) {
            st = phase1(r, s, &l);
            continue;
        }
        if (s->failed || s->interrupted || s->kind == SB_STUDY_UNCERTAINTY) continue;
        if (phase == 2) st = phase2(r, s, &l, err, errlen);
        if (phase == 3) st = phase3(r, s, &l, err, errlen);
        if (phase == 4) st = phase4(s, &l, err, errlen);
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
