/* uq_campaign.c: a campaign study of kind uncertainty (docs/robust.md): an uncertainty file
 * (optionally on another design, with another sample size) evaluated as sabot uncertainty
 * evaluates it, its rows split into tasks for the campaign's pool (a row's result depends only
 * on its index, so the tables are the same whatever --jobs is), its outputs written by
 * sb_uq_write_files into the study's folder (inside the campaign's own output set, no set of
 * their own), and a result (the mean and 95th percentile of the dart's lateral impulse, the
 * probability of contact) for campaign.csv. Every finished row is journalled (journal.c, jrow)
 * and a resumed campaign, or the last round of an MPI run, answers it from there; a stop (the
 * spec's stop flag, polled by every petal's run) leaves the rows not done with status
 * interrupted, and the study's outputs say so. Its table of operations is sbi_uncertainty_ops
 * (study_kind.h): its campaign-file keys (uncertainty, design, samples, sensitivity after the
 * name), its fingerprint (the two files' texts), its preparation (the sample and an empty table,
 * s->npts tasks of rows in phase 1, nothing after), a task's rows (each a progress line's count,
 * its budget the table's rows), and its outputs (no objective file, so none of the objective
 * kinds' parts).
 * Depends on campaign_impl.h, study_kind.h (study_file, phases, results, journal, camp_log),
 * robust.h, yamlutil.h, fsutil.h. */
#include "campaign/campaign_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/study_kind.h"
#include "core/yamlutil.h"
#include "sabot/robust.h"

#define UQC_NMETRICS 3 /* the result's metrics, campaign.csv's columns */
#define UQ_CHUNK 4     /* rows per task */
#define UQ_IMPULSE "dart_impulse_Ns"
#define UQ_CONTACT "sabot_contact_time_s"

struct uqc {
    sb_uq_spec spec; /* the file's, its design replaced by the study's design: */
    long samples;    /* the study's sample size (0: the file's) */
    char *text;      /* the uncertainty file's and the design file's text (fingerprint) */
    sb_uq_study st;
    int begun;
    double metric[UQC_NMETRICS];
    int not_reached[UQC_NMETRICS];
};

static const char *const metric_names[UQC_NMETRICS] = {
    "dart_impulse_mean_Ns", "dart_impulse_p95_Ns", "contact_probability"};

static size_t uqc_columns(const study *s, int metrics, const char **out)
{
    (void)s;
    for (size_t k = 0; metrics && out && k < UQC_NMETRICS; k++)
        out[k] = metric_names[k];
    return metrics ? UQC_NMETRICS : 0;
}

static int join_rel(char *buf, size_t len, const char *dir, const char *rel)
{
    int w = rel[0] == '/' ? snprintf(buf, len, "%s", rel) : snprintf(buf, len, "%s/%s", dir, rel);
    return w >= 0 && (size_t)w < len ? SB_OK : SB_ERR_INPUT;
}

/* The texts of the files the study reads, one after the other (the fingerprint's input). */
static char *files_text(const char *a, const char *b, char *err, size_t errlen)
{
    char *ta = sb_read_text(a, err, errlen), *tb = ta ? sb_read_text(b, err, errlen) : NULL;
    size_t na = ta ? strlen(ta) : 0, nb = tb ? strlen(tb) : 0;
    char *t = ta && tb ? malloc(na + nb + 2) : NULL;
    if (t) snprintf(t, na + nb + 2, "%s\n%s", ta, tb);
    free(ta);
    free(tb);
    return t;
}

static const char *const keys[] = {"name",    "kind",        "uncertainty", "design",
                                   "samples", "sensitivity", NULL};

static int parse_files(sb_ynode item, const char *dir, struct uqc *u, char *err, size_t errlen)
{
    char rel[SB_PATH_MAX], path[SB_PATH_MAX], e2[1024];
    int st = sb_yget_string(item, "uncertainty", "uncertainty", rel, sizeof rel, err, errlen);
    if (st) return st;
    sb_ynode un = sb_ymap_get(item, "uncertainty");
    if (join_rel(path, sizeof path, dir, rel) || !sb_path_exists(path))
        return sb_yerr(un, "uncertainty", err, errlen,
                       "cannot read '%s' (allowed: an uncertainty file path relative to the "
                       "campaign file's folder)",
                       rel);
    if (sb_uq_spec_load(path, &u->spec, e2, sizeof e2))
        return sb_yerr(un, "uncertainty", err, errlen, "%s", e2);
    sb_ynode dn = sb_ymap_get(item, "design");
    if (sb_ynode_present(dn)) {
        st = sb_yget_string(item, "design", "design", rel, sizeof rel, err, errlen);
        if (st) return st;
        if (join_rel(u->spec.design_path, sizeof u->spec.design_path, dir, rel) ||
            !sb_path_exists(u->spec.design_path))
            return sb_yerr(dn, "design", err, errlen,
                           "cannot read '%s' (allowed: a design file path relative to the "
                           "campaign file's folder)",
                           rel);
        if (sb_design_load(u->spec.design_path, &u->spec.design, e2, sizeof e2))
            return sb_yerr(dn, "design", err, errlen, "%s", e2);
    }
    if (sb_uq_spec_check(&u->spec, e2, sizeof e2)) /* the draws about the study's design */
        return sb_yerr(un, "uncertainty", err, errlen, "%s", e2);
    u->text = files_text(path, u->spec.design_path, err, errlen);
    return u->text ? SB_OK : SB_ERR_INPUT;
}

/* After the name (a folder name, unique): the keys, the two files, samples and sensitivity. */
static int uqc_parse(const sb_campaign *c, const char *dir, sb_ynode item, size_t idx,
                     const char *ctx, study *s, char *err, size_t errlen)
{
    sbi_study_init(s);
    int st = sb_yget_string(item, "name", ctx, s->name, sizeof s->name, err, errlen);
    if (!st) st = sbi_study_check_name(c, item, idx, s, err, errlen);
    if (!st) st = sb_ymap_check_keys(item, keys, s->name, err, errlen);
    if (st) return st;
    struct uqc *u = calloc(1, sizeof *u);
    if (!u) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    s->uq = u;
    st = parse_files(item, dir, u, err, errlen);
    sb_ynode nn = sb_ymap_get(item, "samples");
    if (!st && sb_ynode_present(nn))
        st = sb_ynode_integer(nn, "samples", 2, 1000000, &u->samples, err, errlen);
    int sens = u->spec.sensitivity;
    if (!st) st = sb_yget_bool_opt(item, "sensitivity", "sensitivity", &sens, err, errlen);
    u->spec.sensitivity = sens;
    if (!st) snprintf(s->obj_path, sizeof s->obj_path, "%s", u->spec.source);
    return st;
}

static int uqc_single(study *s, char *err, size_t errlen)
{
    (void)s;
    return sb_fail(err, errlen, SB_ERR_INPUT, "an uncertainty study needs a campaign file");
}

static void uqc_free(study *s)
{
    if (!s->uq) return;
    sb_uq_study_free(&s->uq->st);
    free(s->uq->text);
    free(s->uq);
    s->uq = NULL;
}

static uint64_t uqc_hash(const study *s, uint64_t h)
{
    char n[32];
    snprintf(n, sizeof n, "%ld %d", s->uq->samples, s->uq->spec.sensitivity);
    return sb_hash_sep(sb_hash(sb_hash_sep(sb_hash(h, s->uq->text)), n));
}

static int uqc_prepare(crun *r, study *s, char *err, size_t errlen)
{
    struct uqc *u = s->uq;
    sb_uq_study_free(&u->st);
    u->begun = 0;
    int st = sb_uq_study_begin(&u->spec, u->samples, &u->st, err, errlen);
    if (st) return st;
    u->begun = 1;
    size_t rows = sb_uq_study_nrows(&u->st);
    s->npts = (rows + UQ_CHUNK - 1) / UQ_CHUNK;
    sbi_camp_log(r, "%s: uncertainty of %s on %s: %zu discards (%zu samples%s) in %zu tasks",
                 s->name, u->spec.source, u->spec.design_path, rows, u->st.n,
                 u->st.saltelli ? ", Saltelli design" : "", s->npts);
    return SB_OK;
}

static size_t uqc_budget(const study *s)
{
    return s->uq->begun ? sb_uq_study_nrows(&s->uq->st) : 0;
}

static void uqc_set_stop(study *s, const atomic_int *stop)
{
    s->uq->spec.stop = stop; /* polled by every discard */
}

/* Phase 1: the tasks of rows; nothing after (no best point, no sensitivities). */
static int uqc_tasks(crun *r, study *s, int phase, sbi_tasks *l, char *err, size_t errlen)
{
    (void)r;
    (void)err;
    (void)errlen;
    return phase == 1 ? sbi_tasks_points(l, s) : SB_OK;
}

/* The journal's view of a row of the study's table: its index, point and outputs. */
static jrow row_view(sb_uq_study *q, size_t row)
{
    sb_uq_table *t = &q->table;
    jrow jr = {.row = (int)row,
               .u = q->u + row * q->dims,
               .dims = q->dims,
               .values = t->values + row * t->nout,
               .nout = t->nout,
               .status = t->status[row],
               .message = t->message[row]};
    return jr;
}

/* A row from the journal: 1 when it was there (the table's row filled), 0 when not. */
static int replay_row(crun *r, study *s, size_t row, char *err, size_t errlen)
{
    sb_uq_table *t = &s->uq->st.table;
    jrow jr = row_view(&s->uq->st, row);
    int got = r->jr ? sbi_journal_replay_row(r->jr, s->name, &jr) : 0;
    if (got < 0)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "journal: study %s row %zu does not match this run (its point or its "
                       "outputs differ) (allowed: rerun without --resume, with --force)",
                       s->name, row);
    if (got) {
        t->status[row] = jr.status;
        free(t->message[row]);
        t->message[row] = jr.status != SB_OK && jr.message ? strdup(jr.message) : NULL;
    }
    return got;
}

/* A row evaluated on this thread, then journalled (a row a stop cut short is not; a run that
 * answers from the journal only stops at it). */
static int eval_row(crun *r, study *s, size_t row, char *err, size_t errlen)
{
    sb_uq_study *q = &s->uq->st;
    double t0 = sb_clock_now();
    int st = r->replay_only ? SB_OK : sb_uq_study_eval_rows(q, row, row + 1, err, errlen);
    if (st) return st;
    if (r->replay_only || q->table.status[row] == SB_ERR_INTERRUPTED)
        return sb_fail(err, errlen, SB_ERR_INTERRUPTED, "%s: interrupted at row %zu", s->name, row);
    jrow jr = row_view(q, row);
    jr.time_s = sb_clock_now() - t0;
    return r->jr ? sbi_journal_add_row(r->jr, s->name, &jr, err, errlen) : SB_OK;
}

/* Task k: its rows, each answered from the journal or evaluated and journalled. */
static int uqc_task(crun *r, study *s, int k, char *err, size_t errlen)
{
    size_t rows = sb_uq_study_nrows(&s->uq->st), r0 = (size_t)k * UQ_CHUNK;
    size_t r1 = r0 + UQ_CHUNK < rows ? r0 + UQ_CHUNK : rows;
    int st = SB_OK;
    for (size_t row = r0; row < r1 && !st; row++) {
        st = replay_row(r, s, row, err, errlen);
        int fresh = st == 0;
        if (fresh) st = eval_row(r, s, row, err, errlen);
        if (st == 1) st = SB_OK;
        if (!st) sbi_study_progress(r, s, fresh, NULL); /* a progress line every LOG_EVERY */
    }
    return st;
}

/* campaign.csv's result: the three statistics as the study's metrics. */
static void fill_result(crun *r, study *s)
{
    struct uqc *u = s->uq;
    sb_stats im;
    sb_uq_study_stats(&u->st, UQ_IMPULSE, &im);
    u->metric[0] = im.n ? im.mean : NAN;
    u->metric[1] = im.n ? im.p95 : NAN;
    u->metric[2] = sb_uq_study_probability(&u->st, UQ_CONTACT, NULL);
    sb_study_result *res = &s->res;
    memset(res, 0, sizeof *res);
    res->study = s->name;
    res->kind = s->kind;
    res->objective_file = s->obj_path;
    res->base_design = u->spec.design_path;
    res->algorithm = u->spec.sampling == SB_SAMPLING_SOBOL ? "sobol" : "latin-hypercube";
    res->strategy = res->algorithm;
    res->baseline_objective = NAN;
    res->objective = u->metric[0];
    res->has_best = 1;
    res->feasible = 1;
    res->max_constraint_violation = NAN;
    res->nmetrics = UQC_NMETRICS;
    res->metric_names = metric_names;
    res->metrics = u->metric;
    res->metric_not_reached = u->not_reached;
    for (size_t i = 0; i < u->st.table.nrows; i++) { /* rows a stop left are neither */
        int rs = u->st.table.status[i];
        res->evaluations += rs != SB_ERR_INTERRUPTED;
        res->failures += rs != SB_OK && rs != SB_ERR_INTERRUPTED;
    }
    res->front_points = -1;
    res->wall_time_s = u->st.wall_time;
    res->elapsed_s = s->t_end > r->t0 ? s->t_end - r->t0 : 0;
    res->interrupted = s->interrupted;
    res->failed = s->failed;
    res->error = s->failed ? s->message : "";
    res->coeffs[0] = res->coeffs[1] = res->coeffs[2] = NAN;
    res->status = sbi_study_status(s);
    res->nlopt_explained = res->best_from = "";
}

/* sb_uq_write_files into dir and the result (UQC_NMETRICS metrics). */
static int uqc_outputs(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    struct uqc *u = s->uq;
    if (!u->begun || s->failed) return SB_OK; /* interrupted: the rows done, marked so */
    int st = sb_uq_study_end(&u->st, err, errlen);
    if (!st) st = sb_mkdir_p(dir, err, errlen);
    if (!st) st = sb_uq_write_files(&u->st, dir, err, errlen); /* the campaign's set */
    if (st) return st;
    fill_result(r, s);
    char path[SB_PATH_MAX + 16];
    sb_path_join(path, sizeof path, dir, "summary.json");
    free(s->summary_text);
    s->summary_text = sb_read_text(path, err, errlen);
    if (!s->summary_text) return SB_ERR_IO;
    size_t n = strlen(s->summary_text);
    if (n && s->summary_text[n - 1] == '\n') s->summary_text[n - 1] = '\0';
    s->res.summary_json = s->summary_text;
    s->has_res = 1;
    size_t nok = 0;
    sb_uq_study_probability(&u->st, UQ_CONTACT, &nok);
    if (nok == 0)
        sbi_camp_log(r, "%s: statistics not started: no discard of the sample done%s", s->name,
                     s->interrupted ? " (interrupted)" : "");
    else
        sbi_camp_log(r,
                     "%s: lateral impulse mean %.4g N s, p95 %.4g N s; probability of contact "
                     "%.3f (over %zu of %zu samples)",
                     s->name, u->metric[0], u->metric[1], u->metric[2], nok, u->st.n);
    return SB_OK;
}

const sbi_study_ops sbi_uncertainty_ops = {
    .kind = SB_STUDY_UNCERTAINTY,
    .sample_polish = 0,
    .parse = uqc_parse,
    .single = uqc_single,
    .hash = uqc_hash,
    .set_stop = uqc_set_stop,
    .prepare = uqc_prepare,
    .tasks = uqc_tasks,
    .point = uqc_task,
    .budget = uqc_budget,
    .outputs = uqc_outputs,
    .columns = uqc_columns,
    .free = uqc_free,
};
