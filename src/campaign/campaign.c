/* campaign.c: the public entry points of campaign.h and the run of a campaign: its phases
 * (phases.c: the global samples, the polishes or starts, the re-evaluations, the bounded runs
 * of each front, the sensitivities) one after the other on the thread pool, then the outputs
 * of each study in file order and campaign.csv.
 * Determinism: every task owns its records; tables are assembled after the pool has
 * finished, in study / task / evaluation order, so they do not depend on the number of
 * threads. Replay: a resumed campaign re-runs the (deterministic) optimisers, and each
 * evaluation found in the journal under the same key and the same variables is answered
 * from it instead of the kernel.
 * What a study does of its own kind (its preparation, tasks, outputs, fingerprint) is called
 * through its table of operations (s->ops, study_kind.h), so this file knows no kind.
 * Depends on campaign_impl.h, study_kind.h (phases, pool, study, journal, reports, camp_log),
 * optimizer.h, fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "core/numloc.h"

void sb_campaign_free(sb_campaign *c)
{
    if (!c) return;
    for (size_t i = 0; i < c->n; i++) {
        study *s = &c->studies[i];
        sbi_study_clear(s);
        if (s->ops && s->ops->free) s->ops->free(s); /* NULL: a study the parser did not reach */
        sb_objective_free(s->obj);
    }
    free(c->studies);
    free(c->text);
    free(c);
}

const char *sb_campaign_name(const sb_campaign *c)
{
    return c->name;
}

void sb_campaign_set_maxeval(sb_campaign *c, int n)
{
    if (n >= 1) c->maxeval = n;
    for (size_t i = 0; n >= 1 && i < c->n; i++)
        c->studies[i].maxeval = n;
}

void sb_campaign_set_runner(sb_campaign *c, sb_metric_runner fn, void *user_data)
{
    for (size_t i = 0; i < c->n; i++)
        if (c->studies[i].obj) sb_objective_set_runner(c->studies[i].obj, fn, user_data);
}

size_t sb_campaign_nstudies(const sb_campaign *c)
{
    return c->n;
}

const char *sb_campaign_study_name(const sb_campaign *c, size_t i)
{
    return i < c->n ? c->studies[i].name : "";
}

void sb_campaign_opts_default(sb_campaign_opts *o)
{
    memset(o, 0, sizeof *o);
    o->jobs = 1;
    o->journal = 1;
}

int sb_dir_has_results(const char *dir)
{
    return sb_outset_dir_has_set(dir);
}

int sbi_camp_outset_open(const sb_campaign *c, const char *dir, const sb_campaign_opts *o,
                         sb_outset **os, char *err, size_t errlen)
{
    static const char *const flat_names[] = {"history.csv", "best.yaml",     "summary.json",
                                             "pareto.csv",  "baselines.csv", "front-*.yaml",
                                             NULL};
    const char **names = calloc(c->n + 3, sizeof *names);
    if (!names) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    size_t n = 0;
    names[n++] = "campaign.csv";
    names[n++] = CAMP_JOURNAL_NAME;
    for (size_t i = 0; i < c->n; i++)
        names[n++] = c->studies[i].name;
    sb_out_mode mode = o->resume ? SB_OUT_RESUME : o->force ? SB_OUT_FORCE : SB_OUT_NEW;
    const char *cmd = o->flat ? sb_study_kind_name(c->studies[0].kind) : "campaign";
    /* a journal put into the folder by hand is the campaign's: its header says whose it is */
    static const char *const journal_name[] = {CAMP_JOURNAL_NAME, NULL};
    int st =
        sb_outset_open(dir, cmd, mode, o->flat ? flat_names : names, journal_name, os, err, errlen);
    free(names);
    return st;
}

uint64_t sbi_camp_fingerprint(const sb_campaign *c)
{
    uint64_t h = CAMP_HASH_INIT;
    h = sb_hash_sep(sb_hash(h, c->text));
    for (size_t i = 0; i < c->n; i++) {
        h = sb_hash_sep(sb_hash(h, c->studies[i].name));
        h = c->studies[i].ops->hash(&c->studies[i], h);
    }
    if (c->maxeval > 0) { /* a budget set in code: a resume under another one is refused at once */
        char b[32];
        snprintf(b, sizeof b, "maxeval=%d", c->maxeval);
        h = sb_hash_sep(sb_hash(h, b));
    }
    return h;
}

/* ---- the run ---- */

/* Prepares every study and runs the phases on the pool, one after the other. */
static int run_phases(crun *r, char *err, size_t errlen)
{
    sb_campaign *c = r->c;
    int st = SB_OK;
    for (size_t i = 0; i < c->n && !st; i++)
        st = sbi_study_prepare(r, &c->studies[i], err, errlen);
    task *tasks = NULL;
    for (int phase = 1; phase <= CAMP_NPHASES && !st; phase++) {
        size_t nt = 0;
        st = sbi_phase_tasks(r, phase, &tasks, &nt, err, errlen);
        if (!st) sbi_pool_run(r, tasks, nt, phase);
    }
    free(tasks);
    return st;
}

/* The line of a study whose outputs are written: its status, objective and baseline (or none)
 * and its folder under shown, where the set will be (never the staging folder). */
static void log_outputs(crun *r, const study *s, const sb_study_result *res, const char *shown)
{
    char obj[48] = "none", base[48] = "none", where[SB_PATH_MAX];
    if (res && isfinite(res->objective)) snprintf(obj, sizeof obj, "%.6g", res->objective);
    if (s->has_base && isfinite(s->base.objective))
        snprintf(base, sizeof base, "%.6g", s->base.objective);
    if (r->o->flat ? sb_path_copy(where, sizeof where, shown)
                   : sb_path_join(where, sizeof where, shown, s->name))
        snprintf(where, sizeof where, "%s", shown);
    sbi_camp_log(r, "%s: %s, objective %s (baseline %s), %s", s->name, sbi_study_status(s), obj,
                 base, where);
}

/* The outputs in study order into dir, then campaign.csv; *failed / *interrupted: of any
 * study. shown: the folder the lines name (the set's, dir being its staging folder). */
static int run_outputs(crun *r, const char *dir, const char *shown, int outputs, int *failed,
                       int *interrupted, char *err, size_t errlen)
{
    sb_campaign *c = r->c;
    int st = SB_OK;
    for (size_t i = 0; i < c->n && !st; i++) {
        study *s = &c->studies[i];
        char sdir[SB_PATH_MAX];
        if (r->o->flat ? sb_path_copy(sdir, sizeof sdir, dir)
                       : sb_path_join(sdir, sizeof sdir, dir, s->name))
            return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - SB_NAME_MAX - 2);
        if (outputs) st = s->ops->outputs(r, s, sdir, err, errlen);
        *failed |= s->failed;
        *interrupted |= s->interrupted;
        if (!outputs) continue;
        log_outputs(r, s, sb_campaign_study_result(c, i), shown);
        if (s->failed) sbi_camp_log(r, "%s: failed: %s", s->name, s->message);
    }
    if (!st && outputs && !r->o->flat) st = sbi_write_campaign_csv(c, dir, err, errlen);
    return st;
}

/* The status of a run whose outputs are written: interrupted, a failed study, or SB_OK. */
static int run_status(const sb_campaign *c, const sb_campaign_opts *o, int failed, int interrupted,
                      char *err, size_t errlen)
{
    if (interrupted || (o->stop && atomic_load(o->stop)))
        return sb_fail(err, errlen, SB_ERR_INTERRUPTED, "interrupted: what was done is written%s",
                       o->journal ? "; --resume continues" : "");
    for (size_t i = 0; failed && i < c->n; i++)
        if (c->studies[i].failed)
            return sb_fail(err, errlen, SB_ERR_SOLVER, "study %s failed: %s", c->studies[i].name,
                           c->studies[i].message);
    return SB_OK;
}

/* What a resumed run starts from: the journal's entries, and the torn last line it dropped. */
static void log_resume(crun *r, const char *jdir)
{
    int line = 0;
    size_t torn = sbi_journal_torn(r->jr, &line);
    sbi_camp_log(r, "%s: resuming from %zu journal entries", r->c->name,
                 sbi_journal_entries(r->jr));
    if (torn)
        sbi_camp_log(r,
                     "%s/%s:%d: note: a torn last line (%zu bytes without a newline: a write cut "
                     "short) was dropped; what it held runs again",
                     jdir, CAMP_JOURNAL_NAME, line, torn);
}

/* 1 when the run asked for everything it needs: every task ran (no filter), and no study failed
 * or was interrupted (so every record of its journal answered an evaluation). */
static int run_complete(const crun *r)
{
    if (r->keep || (r->o->stop && atomic_load(r->o->stop))) return 0;
    for (size_t i = 0; i < r->c->n; i++)
        if (r->c->studies[i].failed || r->c->studies[i].interrupted) return 0;
    return 1;
}

/* The folder, the journal, the two phases, the outputs and the commit; the MPI run's hooks
 * may bring their own journal and folder. */
int sbi_camp_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, const camp_hooks *h,
                 char *err, size_t errlen)
{
    int outputs = !(h && h->no_outputs);
    sb_outset *os = h ? h->os : NULL, *own = NULL;
    int st = outputs && !os ? sbi_camp_outset_open(c, dir, o, &own, err, errlen) : SB_OK;
    if (st) return st;
    if (own) os = own;
    /* outputs into the staging folder; the journal where it outlives a kill (outset.h) */
    const char *wdir = os ? sb_outset_stage(os) : dir, *jdir = os ? sb_outset_live(os) : dir;
    crun r;
    memset(&r, 0, sizeof r);
    r.c = c;
    r.o = o;
    r.t0 = sb_clock_now();
    if (h) {
        r.keep = h->keep;
        r.keep_ud = h->keep_ud;
        r.jr = h->jr;
        r.replay_only = h->replay_only;
    }
    /* every study polls the stop flag (an objective's runs, an uncertainty study's discards): the
     * kernel stops within a millisecond of a signal */
    for (size_t i = 0; i < c->n; i++)
        c->studies[i].ops->set_stop(&c->studies[i], o->stop);
    pthread_mutex_init(&r.log_mu, NULL);
    if (!r.jr && o->journal) {
        st = sbi_journal_open(jdir, c, sbi_camp_fingerprint(c), o->resume, &r.jr, err, errlen);
        if (!st && os) st = sb_outset_keep(os, CAMP_JOURNAL_NAME, err, errlen);
    }
    if (!st && r.jr && o->resume) log_resume(&r, jdir);
    int failed = 0, interrupted = 0;
    if (!st) st = run_phases(&r, err, errlen);
    /* a journal that does not match the run refuses it before any output (put back as it was) */
    if (!st && r.jr) st = sbi_journal_verdict(r.jr, run_complete(&r), err, errlen);
    if (!st) st = sbi_journal_sync(r.jr, err, errlen);
    if (!st) st = run_outputs(&r, wdir, dir, outputs, &failed, &interrupted, err, errlen);
    if (!st && outputs) st = sb_outset_commit(os, err, errlen); /* the new set, all at once */
    if (st && os) sb_outset_tell(os, err, errlen);
    if (r.jr) {
        if (o->resume)
            sbi_camp_log(&r, "%s: %zu evaluations replayed from the journal", c->name,
                         sbi_journal_replayed(r.jr));
        if (!(h && h->jr)) sbi_journal_close(r.jr);
    }
    pthread_mutex_destroy(&r.log_mu);
    sb_outset_close(own);
    if (st) return st;
    return run_status(c, o, failed, interrupted, err, errlen);
}

static int campaign_run_in_c(sb_campaign *c, const char *dir, const sb_campaign_opts *o, char *err,
                             size_t errlen)
{
    return sbi_camp_run(c, dir, o, NULL, err, errlen);
}

int sb_campaign_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, char *err,
                    size_t errlen)
{
    SBI_IN_C_NUMBERS(int, campaign_run_in_c(c, dir, o, err, errlen));
}
