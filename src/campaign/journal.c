/* journal.c: the resume journal DIR/journal.jsonl (a header line, then one JSON line per
 * finished evaluation, each written with one write() and an fsync) over the table of its
 * records (journal_table.c), keyed by (study, task, evaluation index). Records are C structs
 * (jrec, journal_rec.h); JSON is only the file's format (journal_read.c checks each line read
 * back, journal_pack.c has the byte form in which MPI ranks exchange records).
 * Load: the whole lines are checked and nothing in the file changes; the torn last line (the
 * bytes after the last newline: a kill mid-write) is cut when the journal is attached, before
 * anything is appended. Replay: an evaluation found under the same key with the same
 * variables (as %.17g text) and the same table shape is answered from its record; one found
 * with others marks the journal as not matching the run, which the verdict after the phases
 * refuses, as it refuses a record the complete run never asked for, and the file is put back
 * as it was loaded.
 * Depends on campaign_impl.h, journal_rec.h (journal_table.c, journal_read.c,
 * journal_pack.c), optimizer.h (sb_eval), fsutil.h, jansson, pthreads and POSIX I/O. */
#include "campaign/campaign_impl.h"

#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign/journal_rec.h"

/* ---- records ---- */

/* Journal numbers round-trip exactly: finite ones as JSON reals (17 digits), the others as
 * the strings "nan", "inf", "-inf". */
static json_t *jr_num(double v)
{
    if (isfinite(v)) return json_real(v);
    return json_string(isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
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
    free(j->torn_text);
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

size_t sbi_journal_torn(const journal *j, int *line)
{
    *line = j->torn_line;
    return j->torn;
}

/* The first variable where the record's x (r->nx values) and x (n) differ as %.17g text
 * (n when they agree, SIZE_MAX when their counts differ). */
static size_t first_other_x(const jrec *r, const double *x, size_t n, char *a, char *b)
{
    if (r->nx != n || !r->x_exact) return SIZE_MAX;
    for (size_t i = 0; i < n; i++) {
        snprintf(a, 40, "%.17g", r->x[i]);
        snprintf(b, 40, "%.17g", x[i]);
        if (strcmp(a, b)) return i;
    }
    return n;
}

/* Marks j as not matching the run, with what the record r (found for the run's key) says
 * otherwise (the first one found stands); SB_ERR_INPUT. From then on nothing is replayed or
 * written: each evaluation still asked for fails at once, and the campaign is refused. */
static int mismatch(journal *j, const jrec *r, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int mismatch(journal *j, const jrec *r, const char *fmt, ...)
{
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    pthread_mutex_lock(&j->mu);
    if (!atomic_load(&j->bad))
        snprintf(j->bad_msg, sizeof j->bad_msg,
                 "%s:%d: error: study %s task %d evaluation %d: %s; " JOURNAL_MISMATCH,
                 j->path[0] ? j->path : CAMP_JOURNAL_NAME, r->line, r->study, r->task, r->index,
                 what);
    atomic_store(&j->bad, 1);
    pthread_mutex_unlock(&j->mu);
    return SB_ERR_INPUT;
}

/* The record answering the key with variables x (n), checked against them and the table shape
 * of the run (nm metrics and reached flags, ng margins); NULL with *st 0 when the journal has
 * no such key, NULL with *st SB_ERR_INPUT when it does not match (or did not before). */
static jrec *answer(journal *j, const char *study, int task, int index, const double *x, size_t n,
                    size_t nm, size_t nrc, size_t ng, int *st)
{
    *st = atomic_load(&j->bad) ? SB_ERR_INPUT : SB_OK;
    if (*st) return NULL;
    jrec *r = sbi_journal_find(j, study, task, index);
    if (!r) return NULL;
    char a[40], b[40];
    size_t k = first_other_x(r, x, n, a, b);
    if (k == SIZE_MAX)
        *st = mismatch(j, r, "%zu variables where this run has %zu", jrec_len(r->nx), n);
    else if (k < n)
        *st =
            mismatch(j, r, "x[%zu] is %s where this run evaluates %s (an edited value?)", k, a, b);
    else if (r->nm != nm || r->nrc != nrc || r->ng != ng)
        *st = mismatch(j, r,
                       "%zu metrics, %zu reached flags and %zu margins where this run has %zu, "
                       "%zu and %zu",
                       jrec_len(r->nm), jrec_len(r->nrc), jrec_len(r->ng), nm, nrc, ng);
    else if (!r->has_objective)
        *st = mismatch(j, r, "no objective");
    if (*st) return NULL;
    atomic_store(&r->used, 1);
    atomic_fetch_add(&j->replayed, 1);
    return r;
}

int sbi_journal_replay(journal *j, const char *study, size_t nvars, size_t nmetrics, size_t ncons,
                       sb_eval *ev)
{
    int st;
    const jrec *r =
        answer(j, study, ev->task, ev->index, ev->x, nvars, nmetrics, nmetrics, ncons, &st);
    if (!r) return st;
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

/* Line lineno of the journal file path (n bytes, NUL-terminated in place): the header (the
 * campaign's fingerprint) or a record of campaign c, each key once. */
static int load_line(journal *j, const sb_campaign *c, const char *path, int lineno,
                     const char *line, size_t n, uint64_t fp, char *err, size_t errlen)
{
    const char *nul = memchr(line, '\0', n);
    if (nul)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s:%d: error: a NUL byte (byte %zu of the line); " JOURNAL_DAMAGED, path,
                       lineno, (size_t)(nul - line) + 1);
    json_error_t je;
    json_t *o = json_loadb(line, n, JSON_REJECT_DUPLICATES, &je);
    int st = SB_OK;
    if (!json_is_object(o)) {
        st = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s:%d: error: not a journal line (%s); " JOURNAL_DAMAGED, path, lineno,
                     o ? "not a JSON object" : je.text);
    } else if (lineno == 1) {
        st = sbi_journal_read_header(o, path, fp, err, errlen);
    } else {
        jrec *r = sbi_journal_read_record(o, c, path, lineno, &st, err, errlen);
        const jrec *first = r ? sbi_journal_find(j, r->study, r->task, r->index) : NULL;
        if (first)
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d: error: study %s task %d evaluation %d is journalled twice "
                         "(first at line %d; each evaluation has one line); " JOURNAL_DAMAGED,
                         path, lineno, r->study, r->task, r->index, first->line);
        if (first)
            free(r);
        else if (r && sbi_journal_insert(j, r) != SB_OK)
            st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    json_decref(o);
    return st;
}

int sbi_journal_load(journal *j, const char *path, const sb_campaign *c, uint64_t fp, int *fresh,
                     char *err, size_t errlen)
{
    *fresh = 1;
    size_t len = 0;
    char *text = sb_read_file(path, SB_INPUT_MAX_BYTES, &len, err, errlen);
    if (!text) return SB_ERR_INPUT; /* as every input file: too large, not a file, unreadable */
    size_t whole = len;             /* the whole lines; a torn last line (a kill) after them */
    while (whole > 0 && text[whole - 1] != '\n')
        whole--;
    int lineno = 0, st = SB_OK;
    for (size_t off = 0; off < whole && st == SB_OK;) {
        char *line = text + off, *nl = memchr(line, '\n', whole - off); /* found: text[whole-1] */
        size_t n = (size_t)(nl - line);
        *nl = '\0';
        st = load_line(j, c, path, ++lineno, line, n, fp, err, errlen);
        off += n + 1;
    }
    if (!st && len > whole) {
        j->torn_text = malloc(len - whole);
        if (!j->torn_text)
            st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        else
            memcpy(j->torn_text, text + whole, len - whole);
    }
    free(text);
    if (st) return st;
    (void)sb_path_copy(j->path, sizeof j->path, path); /* it fits: sb_read_file took it */
    j->from_file = 1;
    j->whole = whole;
    j->torn = len - whole;
    j->torn_line = lineno + 1;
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
    /* a torn last line is cut before anything is appended (the load read the file whole) */
    if (!fresh && j->torn && ftruncate(j->fd, (off_t)j->whole) != 0)
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot drop the torn last line: %s", path,
                       strerror(errno));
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

int sbi_journal_open(const char *dir, const sb_campaign *c, uint64_t fp, int resume, journal **out,
                     char *err, size_t errlen)
{
    *out = NULL;
    char path[SB_PATH_MAX];
    if (sb_path_join(path, sizeof path, dir, CAMP_JOURNAL_NAME))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - sizeof CAMP_JOURNAL_NAME - 1);
    journal *j = sbi_journal_new();
    if (!j) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int fresh = 1, st = SB_OK;
    if (resume && sb_path_exists(path)) st = sbi_journal_load(j, path, c, fp, &fresh, err, errlen);
    if (!st) st = sbi_journal_attach(j, path, c->name, fp, fresh, err, errlen);
    if (st) {
        sbi_journal_close(j);
        return st;
    }
    *out = j;
    return SB_OK;
}

/* A new record: its line in the file (when attached), its packed form in the outbox (when
 * collecting and pack). */
static int add_record(journal *j, const jrec *r, int pack, char *err, size_t errlen)
{
    if (atomic_load(&j->bad)) /* the campaign is refused: the file stays as it was loaded */
        return sb_fail(err, errlen, SB_ERR_INPUT, "journal: not written: " JOURNAL_MISMATCH);
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (j->fd >= 0 && append_line(&buf, &len, &cap, rec_line(r)) != SB_OK) {
        free(buf);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    }
    pthread_mutex_lock(&j->mu);
    int st = j->fd >= 0 ? write_all(j, buf, len, err, errlen) : SB_OK;
    int sync = !st && j->fd >= 0 && claim_sync(j);
    if (!st && pack && j->collect &&
        sbi_journal_pack_record(&j->out, &j->outlen, &j->outcap, r) != SB_OK)
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    pthread_mutex_unlock(&j->mu);
    free(buf);
    if (!st && sync) st = sync_fd(j->fd, err, errlen);
    return st;
}

int sbi_journal_put(journal *j, jrec *r, char *err, size_t errlen)
{
    if (sbi_journal_find(j, r->study, r->task, r->index)) {
        free(r); /* the first answer of a key stands */
        return SB_OK;
    }
    int st = add_record(j, r, 0, err, errlen);
    if (st) {
        free(r);
        return st;
    }
    return sbi_journal_insert(j, r) ? sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory") : SB_OK;
}

int sbi_journal_merge(journal *j, const char *buf, size_t len, char *err, size_t errlen)
{
    for (size_t off = 0; off < len;) {
        int bad = 0;
        jrec *r = sbi_journal_unpack_record(buf, len, &off, &bad);
        if (!r && bad)
            return sb_fail(err, errlen, SB_ERR_IO, "journal: a damaged record from another rank");
        if (!r) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        int st = sbi_journal_put(j, r, err, errlen); /* written too when j has a file */
        if (st) return st;
    }
    return SB_OK;
}

int sbi_journal_add(journal *j, const char *study, const sb_eval *ev, size_t nvars, size_t nmetrics,
                    size_t ncons, char *err, size_t errlen)
{
    jrec r = rec_view(study, ev, nvars, nmetrics, ncons);
    return add_record(j, &r, 1, err, errlen);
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
    return add_record(j, &r, 1, err, errlen);
}

int sbi_journal_replay_row(journal *j, const char *study, jrow *row)
{
    int st;
    const jrec *r =
        answer(j, study, JOURNAL_TASK_UQ_ROW, row->row, row->u, row->dims, row->nout, 0, 0, &st);
    if (!r) return st; /* the row's fields were checked at load (journal_read.c) */
    memcpy(row->values, r->metrics, row->nout * sizeof *row->values);
    row->status = (int)r->objective;
    row->message = r->reason;
    row->time_s = r->time_s;
    return 1;
}

/* ---- the verdict of a resumed run ---- */

/* Puts the file back as sbi_journal_load found it: the lines this run appended cut, a torn
 * last line restored. */
static int rollback(journal *j, char *err, size_t errlen)
{
    if (j->fd < 0 || !j->from_file) return SB_OK;
    int bad = ftruncate(j->fd, (off_t)j->whole) != 0 ? errno : 0;
    if (!bad && j->torn) bad = write_all(j, j->torn_text, j->torn, err, errlen) ? EIO : 0;
    if (!bad && fsync(j->fd) != 0) bad = errno;
    if (!bad) return SB_OK;
    size_t n = strlen(err);
    snprintf(err + n, errlen - n, "; %s could not be put back as it was: %s", j->path,
             strerror(bad));
    return SB_ERR_IO;
}

int sbi_journal_verdict(journal *j, int complete, char *err, size_t errlen)
{
    int st = SB_OK;
    if (atomic_load(&j->bad)) st = sb_fail(err, errlen, SB_ERR_INPUT, "%s", j->bad_msg);
    for (size_t i = 0; complete && !st && i < j->n; i++) {
        const jrec *r = j->order[i];
        if (r->line > 0 && !atomic_load(&r->used))
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d: error: study %s task %d evaluation %d is not an evaluation of "
                         "this campaign (an extra record: the run that resumed never asked for "
                         "it); " JOURNAL_MISMATCH,
                         j->path, r->line, r->study, r->task, r->index);
    }
    if (st) (void)rollback(j, err, errlen);
    return st;
}

int sbi_journal_mismatched(const journal *j)
{
    return j && atomic_load(&j->bad);
}

int sbi_journal_put_back(journal *j, char *err, size_t errlen)
{
    atomic_store(&j->bad, 1);
    return rollback(j, err, errlen);
}
