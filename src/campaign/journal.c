/* journal.c: the resume journal DIR/journal.jsonl (a header line, then one JSON line per
 * finished evaluation, each written with one write() and an fsync) over the table of its
 * records (journal_table.c), keyed by (study, task, evaluation index). Records are C structs
 * (jrec, journal_impl.h); JSON is only the file's format (journal_pack.c has the byte form in
 * which MPI ranks exchange records). Replay: an evaluation found under the same key with the same
 * variables (as %.17g text) and the same table shape is answered from its record.
 * Depends on campaign_impl.h, journal_impl.h (journal_table.c, journal_pack.c), optimizer.h
 * (sb_eval), fsutil.h, jansson, pthreads and POSIX I/O. */
#include "campaign/campaign_impl.h"

#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign/journal_impl.h"

#define JOURNAL_FORMAT "sabot-campaign-journal"
#define JOURNAL_VERSION 1
/* ---- records ---- */

/* Journal numbers round-trip exactly: finite ones as JSON reals (17 digits), the others as
 * the strings "nan", "inf", "-inf". */
static json_t *jr_num(double v)
{
    if (isfinite(v)) return json_real(v);
    return json_string(isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
}

static double jr_value(const json_t *v)
{
    if (json_is_number(v)) return json_number_value(v);
    const char *s = json_string_value(v);
    if (s && !strcmp(s, "inf")) return INFINITY;
    if (s && !strcmp(s, "-inf")) return -INFINITY;
    return NAN;
}

static size_t array_len(const json_t *a)
{
    return json_is_array(a) ? json_array_size(a) : NOT_ARRAY;
}

/* The record of a journal line (study, task and eval checked by the caller). */
static jrec *rec_from_json(const json_t *o)
{
    const char *study = json_string_value(json_object_get(o, "study"));
    const json_t *x = json_object_get(o, "x"), *m = json_object_get(o, "metrics"),
                 *rc = json_object_get(o, "reached"), *g = json_object_get(o, "margins"),
                 *f = json_object_get(o, "objective");
    const char *why = json_string_value(json_object_get(o, "reason"));
    if (!why) why = "";
    jrec *r = sbi_journal_rec_alloc(study, strlen(study), array_len(x), array_len(m), array_len(rc),
                                    array_len(g), why, strlen(why));
    if (!r) return NULL;
    r->task = (int)json_integer_value(json_object_get(o, "task"));
    r->index = (int)json_integer_value(json_object_get(o, "eval"));
    r->x_exact = 1;
    for (size_t i = 0; i < jrec_len(r->nx); i++) {
        const char *s = json_string_value(json_array_get(x, i));
        char buf[40];
        r->x[i] = s ? strtod(s, NULL) : NAN;
        snprintf(buf, sizeof buf, "%.17g", r->x[i]);
        if (!s || strcmp(s, buf)) r->x_exact = 0;
    }
    for (size_t i = 0; i < jrec_len(r->nm); i++)
        r->metrics[i] = jr_value(json_array_get(m, i));
    for (size_t i = 0; i < jrec_len(r->nrc); i++)
        r->reached[i] = (int)json_integer_value(json_array_get(rc, i));
    for (size_t i = 0; i < jrec_len(r->ng); i++)
        r->margins[i] = jr_value(json_array_get(g, i));
    r->has_objective = json_is_number(f);
    r->objective = json_number_value(f);
    r->time_s = json_number_value(json_object_get(o, "time_s"));
    const char *st = json_string_value(json_object_get(o, "status"));
    r->status = SB_EVAL_OK;
    if (st && !strcmp(st, "infeasible")) r->status = SB_EVAL_INFEASIBLE;
    if (st && !strcmp(st, "kernel-failure")) r->status = SB_EVAL_FAILURE;
    return r;
}

/* The journal line of a record (without its newline); NULL when out of memory. */
static char *rec_line(const jrec *r)
{
    json_t *x = json_array(), *m = json_array(), *rc = json_array(), *g = json_array();
    for (size_t i = 0; i < jrec_len(r->nx); i++) {
        char buf[40];
        snprintf(buf, sizeof buf, "%.17g", r->x[i]);
        json_array_append_new(x, json_string(buf));
    }
    for (size_t i = 0; i < jrec_len(r->nm); i++)
        json_array_append_new(m, jr_num(r->metrics[i]));
    for (size_t i = 0; i < jrec_len(r->nrc); i++)
        json_array_append_new(rc, json_integer(r->reached[i]));
    for (size_t i = 0; i < jrec_len(r->ng); i++)
        json_array_append_new(g, jr_num(r->margins[i]));
    json_t *o = json_pack("{s:s, s:i, s:i, s:o, s:s, s:f, s:o, s:o, s:o, s:s, s:f}", "study",
                          r->study, "task", r->task, "eval", r->index, "x", x, "status",
                          sb_eval_status_name((sb_eval_status)r->status), "objective", r->objective,
                          "metrics", m, "reached", rc, "margins", g, "reason", r->reason, "time_s",
                          isfinite(r->time_s) ? r->time_s : 0.0);
    char *line = o ? json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(o);
    return line;
}

/* A record viewing a finished evaluation (no copy). */
static jrec rec_view(const char *study, const sb_eval *ev, size_t nv, size_t nm, size_t nc)
{
    jrec r;
    memset(&r, 0, sizeof r);
    r.study = study;
    r.task = ev->task;
    r.index = ev->index;
    r.status = (int)ev->status;
    r.has_objective = 1;
    r.objective = ev->objective;
    r.time_s = ev->time_s;
    r.x_exact = 1;
    r.nx = nv;
    r.nm = r.nrc = nm;
    r.ng = nc;
    r.x = (double *)ev->x;
    r.metrics = ev->metrics;
    r.reached = ev->reached;
    r.margins = ev->margins;
    r.reason = ev->reason;
    return r;
}

journal *sbi_journal_new(void)
{
    journal *j = calloc(1, sizeof *j);
    if (!j) return NULL;
    j->fd = -1;
    pthread_mutex_init(&j->mu, NULL);
    atomic_init(&j->replayed, 0);
    j->tab = calloc(JOURNAL_NBUCKETS, sizeof *j->tab);
    if (!j->tab) {
        sbi_journal_close(j);
        return NULL;
    }
    return j;
}

void sbi_journal_close(journal *j)
{
    if (!j) return;
    if (j->fd >= 0 && j->unsynced) (void)fsync(j->fd); /* sbi_journal_sync reports its errors */
    if (j->fd >= 0) close(j->fd);
    for (size_t i = 0; i < j->n; i++)
        free(j->order[i]);
    free(j->order);
    free(j->tab);
    free(j->out);
    pthread_mutex_destroy(&j->mu);
    free(j);
}

size_t sbi_journal_entries(const journal *j)
{
    return j->n;
}

size_t sbi_journal_replayed(const journal *j)
{
    return atomic_load(&j->replayed);
}

size_t sbi_journal_torn(const journal *j)
{
    return j->torn;
}

/* 1 when the record's variables are x (n values) as %.17g text. */
static int same_x(const jrec *r, const double *x, size_t n)
{
    if (r->nx != n || !r->x_exact) return 0;
    for (size_t i = 0; i < n; i++) {
        char a[40], b[40];
        snprintf(a, sizeof a, "%.17g", x[i]);
        snprintf(b, sizeof b, "%.17g", r->x[i]);
        if (strcmp(a, b)) return 0;
    }
    return 1;
}

int sbi_journal_replay(journal *j, const char *study, size_t nvars, size_t nmetrics, size_t ncons,
                       sb_eval *ev)
{
    const jrec *r = sbi_journal_find(j, study, ev->task, ev->index);
    if (!r) return 0;
    if (!same_x(r, ev->x, nvars)) return SB_ERR_INPUT;
    if (r->nm != nmetrics || r->nrc != nmetrics || r->ng != ncons || !r->has_objective)
        return SB_ERR_INPUT;
    ev->objective = r->objective;
    for (size_t i = 0; i < nmetrics; i++) {
        ev->metrics[i] = r->metrics[i];
        ev->reached[i] = r->reached[i];
    }
    for (size_t i = 0; i < ncons; i++)
        ev->margins[i] = r->margins[i];
    ev->status = (sb_eval_status)r->status;
    ev->time_s = r->time_s;
    snprintf(ev->reason, sizeof ev->reason, "%s", r->reason);
    atomic_fetch_add(&j->replayed, 1);
    return 1;
}

/* ---- the file ---- */

/* A line reaches the file with write(2) at once, so a killed process loses nothing; the file
 * is fsynced (against a crash of the machine) at most every JOURNAL_SYNC_S, by the writer that
 * finds the interval over, outside the lock, and at sbi_journal_sync(). Syncing every line under
 * the lock cost ~0.3 ms a line and serialised the threads: a third of a two-thread campaign. */
#define JOURNAL_SYNC_S 0.1

/* Writes text (n bytes) with one write() loop: a kill at any moment leaves whole lines and at
 * most one torn last line. The caller holds j->mu (or is alone, attaching). */
static int write_all(journal *j, const char *text, size_t n, char *err, size_t errlen)
{
    size_t off = 0;
    int bad = 0;
    while (off < n) {
        ssize_t w = write(j->fd, text + off, n - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            bad = errno ? errno : EIO;
            break;
        }
        off += (size_t)w;
    }
    if (bad) return sb_fail(err, errlen, SB_ERR_IO, "journal: cannot write: %s", strerror(bad));
    return SB_OK;
}

static int sync_fd(int fd, char *err, size_t errlen)
{
    if (fsync(fd) != 0)
        return sb_fail(err, errlen, SB_ERR_IO, "journal: cannot write: %s", strerror(errno));
    return SB_OK;
}

/* Called with j->mu held: 1 when the caller is to fsync (after unlocking). */
static int claim_sync(journal *j)
{
    j->unsynced++;
    double t = sb_clock_now();
    if (t - j->last_sync < JOURNAL_SYNC_S) return 0;
    j->last_sync = t;
    j->unsynced = 0;
    return 1;
}

int sbi_journal_sync(journal *j, char *err, size_t errlen)
{
    if (!j || j->fd < 0) return SB_OK;
    pthread_mutex_lock(&j->mu);
    int need = j->unsynced > 0;
    j->unsynced = 0;
    j->last_sync = sb_clock_now();
    pthread_mutex_unlock(&j->mu);
    return need ? sync_fd(j->fd, err, errlen) : SB_OK;
}

static int append_line(char **buf, size_t *len, size_t *cap, char *line)
{
    if (!line) return SB_ERR_NOMEM;
    int st = sbi_journal_append_bytes(buf, len, cap, line, strlen(line));
    if (!st) st = sbi_journal_append_bytes(buf, len, cap, "\n", 1);
    free(line);
    return st;
}

static char *header_line(const char *campaign, uint64_t fp)
{
    char hex[32];
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)fp);
    json_t *h = json_pack("{s:s, s:i, s:s, s:s}", "journal", JOURNAL_FORMAT, "version",
                          JOURNAL_VERSION, "campaign", campaign, "fingerprint", hex);
    char *line = h ? json_dumps(h, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(h);
    return line;
}

/* Line lineno of the journal file path: the header (the campaign's fingerprint) or a record. */
static int load_line(journal *j, const char *path, int lineno, const char *line, uint64_t fp,
                     char *err, size_t errlen)
{
    json_error_t je;
    json_t *o = json_loads(line, 0, &je);
    int st = SB_OK;
    if (!json_is_object(o)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s:%d: error: not a journal line (%s); the journal is damaged "
                     "(allowed: rerun without --resume, with --force)",
                     path, lineno, je.text);
    } else if (lineno == 1) {
        const char *fmt = json_string_value(json_object_get(o, "journal"));
        const char *f = json_string_value(json_object_get(o, "fingerprint"));
        char hex[32];
        snprintf(hex, sizeof hex, "%016llx", (unsigned long long)fp);
        if (!fmt || strcmp(fmt, JOURNAL_FORMAT) || !f || strcmp(f, hex))
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:1: error: the journal was written for other files "
                         "(fingerprint %s, this campaign %s: a campaign, objective or "
                         "design file changed) (allowed: rerun without --resume, with "
                         "--force)",
                         path, f ? f : "none", hex);
    } else if (!json_is_string(json_object_get(o, "study")) ||
               !json_is_integer(json_object_get(o, "task")) ||
               !json_is_integer(json_object_get(o, "eval"))) {
        st = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s:%d: error: a journal line without study, task and eval", path, lineno);
    } else {
        jrec *r = rec_from_json(o);
        if (!r || sbi_journal_insert(j, r) != SB_OK)
            st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    json_decref(o);
    return st;
}

int sbi_journal_load(journal *j, const char *path, uint64_t fp, int *fresh, char *err,
                     size_t errlen)
{
    *fresh = 1;
    char *text = sb_read_text(path, err, errlen);
    if (!text) return SB_ERR_INPUT; /* as every input file: too large, not a file, unreadable */
    size_t len = strlen(text);
    char *last_nl = strrchr(text, '\n');
    size_t whole = last_nl ? (size_t)(last_nl - text) + 1 : 0;
    j->torn = len - whole; /* a torn last line (killed mid-write): ignored */
    if (j->torn && truncate(path, (off_t)whole) != 0) {
        free(text);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot drop the torn last line: %s", path,
                       strerror(errno));
    }
    text[whole] = '\0';
    int lineno = 0, st = SB_OK;
    for (char *line = text, *nl; *line && st == SB_OK; line = nl + 1) {
        nl = strchr(line, '\n');
        *nl = '\0';
        lineno++;
        st = load_line(j, path, lineno, line, fp, err, errlen);
    }
    free(text);
    if (st) return st;
    *fresh = lineno == 0;
    j->nloaded = j->n;
    return SB_OK;
}

int sbi_journal_attach(journal *j, const char *path, const char *campaign, uint64_t fp, int fresh,
                       char *err, size_t errlen)
{
    j->fd = open(path, O_WRONLY | O_CREAT | O_APPEND | (fresh ? O_TRUNC : 0), 0666);
    if (j->fd < 0)
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    char *buf = NULL;
    size_t len = 0, cap = 0;
    int st = fresh ? append_line(&buf, &len, &cap, header_line(campaign, fp)) : SB_OK;
    for (size_t i = j->nloaded; i < j->n && !st; i++)
        st = append_line(&buf, &len, &cap, rec_line(j->order[i]));
    if (st) st = sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    if (!st && len) {
        st = write_all(j, buf, len, err, errlen);
        if (!st) st = sync_fd(j->fd, err, errlen);
    }
    j->last_sync = sb_clock_now();
    free(buf);
    j->nloaded = j->n;
    return st;
}

int sbi_journal_open(const char *dir, const char *campaign, uint64_t fp, int resume, journal **out,
                     char *err, size_t errlen)
{
    *out = NULL;
    char path[SB_PATH_MAX];
    if (sb_path_join(path, sizeof path, dir, CAMP_JOURNAL_NAME))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - sizeof CAMP_JOURNAL_NAME - 1);
    journal *j = sbi_journal_new();
    if (!j) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int fresh = 1, st = SB_OK;
    if (resume && sb_path_exists(path)) st = sbi_journal_load(j, path, fp, &fresh, err, errlen);
    if (!st) st = sbi_journal_attach(j, path, campaign, fp, fresh, err, errlen);
    if (st) {
        sbi_journal_close(j);
        return st;
    }
    *out = j;
    return SB_OK;
}

/* A new record: its line in the file (when attached), its packed form in the outbox (when
 * collecting). */
static int add_record(journal *j, const jrec *r, char *err, size_t errlen)
{
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (j->fd >= 0 && append_line(&buf, &len, &cap, rec_line(r)) != SB_OK) {
        free(buf);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    }
    pthread_mutex_lock(&j->mu);
    int st = j->fd >= 0 ? write_all(j, buf, len, err, errlen) : SB_OK;
    int sync = !st && j->fd >= 0 && claim_sync(j);
    if (!st && j->collect && sbi_journal_pack_record(&j->out, &j->outlen, &j->outcap, r) != SB_OK)
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    pthread_mutex_unlock(&j->mu);
    free(buf);
    if (!st && sync) st = sync_fd(j->fd, err, errlen);
    return st;
}

int sbi_journal_add(journal *j, const char *study, const sb_eval *ev, size_t nvars, size_t nmetrics,
                    size_t ncons, char *err, size_t errlen)
{
    jrec r = rec_view(study, ev, nvars, nmetrics, ncons);
    return add_record(j, &r, err, errlen);
}

/* ---- the rows of an uncertainty study ---- */

int sbi_journal_add_row(journal *j, const char *study, const jrow *row, char *err, size_t errlen)
{
    jrec r;
    memset(&r, 0, sizeof r);
    r.study = study;
    r.task = JOURNAL_TASK_UQ_ROW;
    r.index = row->row;
    r.status = row->status == SB_OK ? SB_EVAL_OK : SB_EVAL_FAILURE;
    r.has_objective = 1;
    r.objective = row->status; /* the row's sb_status */
    r.time_s = row->time_s;
    r.x_exact = 1;
    r.nx = row->dims;
    r.x = (double *)row->u;
    r.nm = row->nout;
    r.metrics = row->values;
    r.reason = row->message ? row->message : "";
    return add_record(j, &r, err, errlen);
}

int sbi_journal_replay_row(journal *j, const char *study, jrow *row)
{
    const jrec *r = sbi_journal_find(j, study, JOURNAL_TASK_UQ_ROW, row->row);
    if (!r) return 0;
    if (!same_x(r, row->u, row->dims) || r->nm != row->nout || jrec_len(r->nrc) != 0 ||
        jrec_len(r->ng) != 0 || !r->has_objective || r->objective != (int)r->objective ||
        r->objective > SB_OK || r->objective < SB_ERR_NOMEM) /* a stopped row is never kept */
        return SB_ERR_INPUT;
    memcpy(row->values, r->metrics, row->nout * sizeof *row->values);
    row->status = (int)r->objective;
    row->message = r->reason;
    row->time_s = r->time_s;
    atomic_fetch_add(&j->replayed, 1);
    return 1;
}
