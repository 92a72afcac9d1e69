/* campaign.c: studies (optimisation, parameter study, Pareto front), the campaign file, the
 * thread pool, the journal and its replay, and the output tables (see campaign.h).
 * Depends on optimizer.h, objective.h, design.h, fsutil.h, yamlutil.h, jansson, pthreads.
 *
 * Determinism: every task (a start, a parameter point, a Pareto phase, a baseline) owns its
 * records; tables are assembled after the pool has finished, in study / task / evaluation
 * order, so they do not depend on the number of threads. Replay: a resumed campaign re-runs
 * the (deterministic) optimisers, and each evaluation found in the journal under the same
 * key and the same variables is answered from it instead of the kernel. */
#include "campaign/campaign_json.h"
#include "sabot/campaign.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "sabot/design.h"
#include "core/fsutil.h"
#include "sabot/optimizer.h"
#include "core/yamlutil.h"

#define MAX_PARAM_VARS 16
#define MAX_PARAM_POINTS 10000
#define KEY_MAX 96
#define JOURNAL_NAME "journal.jsonl"
#define JOURNAL_FORMAT "sabot-campaign-journal"
#define JOURNAL_VERSION 1
#define LOG_EVERY 10 /* a progress line every this many evaluations */

static const char *const contact_metric = "contact_time_s";
static const char *const separation_metric = "separation_distance_m";

const char *sb_study_kind_name(sb_study_kind k)
{
    switch (k) {
    case SB_STUDY_OPTIMIZE:
        return "optimize";
    case SB_STUDY_PARAMETER:
        return "parameter";
    case SB_STUDY_PARETO:
        return "pareto";
    }
    return "?";
}

/* ---- small helpers ---- */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* FNV-1a, 64 bits: the journal's fingerprint of the files a campaign was built from. */
static uint64_t fnv1a(uint64_t h, const char *s)
{
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 0x100000001b3ull;
    }
    h ^= 0xff; /* separator, so "ab"+"c" differs from "a"+"bc" */
    h *= 0x100000001b3ull;
    return h;
}

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *state)
{
    return (double)(splitmix64(state) >> 11) * 0x1.0p-53;
}

static int join_rel(char *buf, size_t len, const char *dir, const char *rel)
{
    int w = rel[0] == '/' ? snprintf(buf, len, "%s", rel) : snprintf(buf, len, "%s/%s", dir, rel);
    return w >= 0 && (size_t)w < len ? SB_OK : SB_ERR_INPUT;
}

/* A study name becomes a folder name: letters, digits, '.', '_', '-'. */
static int safe_name(const char *s)
{
    if (!*s || s[0] == '.') return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '.' || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

/* A CSV field, quoted when it holds a comma, a quote or a line break. */
static void csv_text(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
    }
    fputc('"', f);
}

static void csv_num(FILE *f, double v, const char *fmt)
{
    if (isnan(v)) return; /* empty: not computed */
    fprintf(f, fmt, v);
}

static json_t *json_num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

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

/* ---- the journal ---- */

typedef struct jentry {
    char *key;
    json_t *obj;
    struct jentry *next;
} jentry;

typedef struct journal {
    int fd;
    pthread_mutex_t mu;
    jentry **tab;
    size_t nbuckets, n;
    size_t replayed; /* evaluations answered from it */
    size_t torn;     /* bytes of a torn last line dropped at load */
} journal;

static uint64_t hash_str(const char *s)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 0x100000001b3ull;
    }
    return h;
}

static void jkey(char *buf, size_t len, const char *study, int task, int index)
{
    snprintf(buf, len, "%s\x1f%d\x1f%d", study, task, index);
}

static jentry *journal_find(const journal *j, const char *key)
{
    if (!j || !j->nbuckets) return NULL;
    for (jentry *e = j->tab[hash_str(key) % j->nbuckets]; e; e = e->next)
        if (!strcmp(e->key, key)) return e;
    return NULL;
}

static int journal_insert(journal *j, const char *key, json_t *obj)
{
    if (journal_find(j, key)) { /* the first answer stands */
        json_decref(obj);
        return SB_OK;
    }
    jentry *e = calloc(1, sizeof *e);
    if (!e) return SB_ERR_NOMEM;
    e->key = malloc(strlen(key) + 1);
    if (!e->key) {
        free(e);
        return SB_ERR_NOMEM;
    }
    strcpy(e->key, key);
    e->obj = obj;
    size_t b = hash_str(key) % j->nbuckets;
    e->next = j->tab[b];
    j->tab[b] = e;
    j->n++;
    return SB_OK;
}

static void journal_close(journal *j)
{
    if (!j) return;
    if (j->fd >= 0) close(j->fd);
    for (size_t b = 0; b < j->nbuckets; b++)
        for (jentry *e = j->tab[b], *nx; e; e = nx) {
            nx = e->next;
            free(e->key);
            json_decref(e->obj);
            free(e);
        }
    free(j->tab);
    pthread_mutex_destroy(&j->mu);
    free(j);
}

/* One line, one write(), then fsync: a kill at any moment leaves whole lines and at most one
 * torn last line. */
static int journal_write_line(journal *j, json_t *obj, char *err, size_t errlen)
{
    char *line = json_dumps(obj, JSON_COMPACT | JSON_REAL_PRECISION(17));
    if (!line) return sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    size_t n = strlen(line);
    char *buf = realloc(line, n + 2);
    if (!buf) {
        free(line);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "journal: out of memory");
    }
    buf[n] = '\n';
    buf[n + 1] = '\0';
    pthread_mutex_lock(&j->mu);
    size_t off = 0;
    int bad = 0;
    while (off < n + 1) {
        ssize_t w = write(j->fd, buf + off, n + 1 - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            bad = errno ? errno : EIO;
            break;
        }
        off += (size_t)w;
    }
    if (!bad && fsync(j->fd) != 0) bad = errno;
    pthread_mutex_unlock(&j->mu);
    free(buf);
    if (bad) return sb_fail(err, errlen, SB_ERR_IO, "journal: cannot write: %s", strerror(bad));
    return SB_OK;
}

static json_t *journal_header(const char *campaign, uint64_t fp)
{
    char hex[32];
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)fp);
    return json_pack("{s:s, s:i, s:s, s:s}", "journal", JOURNAL_FORMAT, "version", JOURNAL_VERSION,
                     "campaign", campaign, "fingerprint", hex);
}

/* Opens dir/journal.jsonl: replays an existing one (resume) or starts a new one. */
static int journal_open(const char *dir, const char *campaign, uint64_t fp, int resume,
                        journal **out, char *err, size_t errlen)
{
    *out = NULL;
    char path[SB_PATH_MAX + 32];
    sb_path_join(path, sizeof path, dir, JOURNAL_NAME);
    journal *j = calloc(1, sizeof *j);
    if (!j) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    j->fd = -1;
    pthread_mutex_init(&j->mu, NULL);
    j->nbuckets = 4096;
    j->tab = calloc(j->nbuckets, sizeof *j->tab);
    if (!j->tab) {
        journal_close(j);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    int fresh = 1;
    if (resume && sb_path_exists(path)) {
        char *text = sb_read_text(path, err, errlen);
        if (!text) {
            journal_close(j);
            return SB_ERR_IO;
        }
        size_t len = strlen(text);
        char *last_nl = strrchr(text, '\n');
        size_t whole = last_nl ? (size_t)(last_nl - text) + 1 : 0;
        j->torn = len - whole; /* a torn last line (killed mid-write): ignored */
        if (j->torn && truncate(path, (off_t)whole) != 0) {
            free(text);
            journal_close(j);
            return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot drop the torn last line: %s", path,
                           strerror(errno));
        }
        text[whole] = '\0';
        int lineno = 0, st = SB_OK;
        for (char *line = text, *nl; *line && st == SB_OK; line = nl + 1) {
            nl = strchr(line, '\n');
            *nl = '\0';
            lineno++;
            json_error_t je;
            json_t *o = json_loads(line, 0, &je);
            if (!json_is_object(o)) {
                json_decref(o);
                st = sb_fail(err, errlen, SB_ERR_INPUT,
                             "%s:%d: error: not a journal line (%s); the journal is damaged "
                             "(allowed: rerun without --resume, with --force)",
                             path, lineno, je.text);
                break;
            }
            if (lineno == 1) {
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
                json_decref(o);
                continue;
            }
            const char *study = json_string_value(json_object_get(o, "study"));
            json_t *jt = json_object_get(o, "task"), *ji = json_object_get(o, "eval");
            if (!study || !json_is_integer(jt) || !json_is_integer(ji)) {
                json_decref(o);
                st = sb_fail(err, errlen, SB_ERR_INPUT,
                             "%s:%d: error: a journal line without study, task and eval", path,
                             lineno);
                break;
            }
            char key[SB_NAME_MAX + 48];
            jkey(key, sizeof key, study, (int)json_integer_value(jt), (int)json_integer_value(ji));
            if (journal_insert(j, key, o) != SB_OK)
                st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        }
        free(text);
        if (st) {
            journal_close(j);
            return st;
        }
        fresh = lineno == 0;
    }
    j->fd = open(path, O_WRONLY | O_CREAT | O_APPEND | (fresh ? O_TRUNC : 0), 0666);
    if (j->fd < 0) {
        int e = errno;
        journal_close(j);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot open: %s", path, strerror(e));
    }
    if (fresh) {
        json_t *h = journal_header(campaign, fp);
        int st = journal_write_line(j, h, err, errlen);
        json_decref(h);
        if (st) {
            journal_close(j);
            return st;
        }
    }
    *out = j;
    return SB_OK;
}

/* ---- studies ---- */

struct crun;
struct study;

/* The evaluation callback of every optimizer of a study: journal replay, the evaluation
 * itself (inner), journal append, progress. */
typedef struct eval_ctx {
    struct crun *run;
    struct study *s;
    sb_eval_fn inner;
    void *inner_ud;
    size_t nvars, nmetrics, ncons;
} eval_ctx;

typedef struct pareto_phase {
    struct study *s;
    int phase;  /* 0: min contact time, 1: min separation distance, >= 2: bounded */
    double eps; /* phases >= 2: separation distance <= eps (m) */
} pareto_phase;

typedef struct study {
    char name[SB_NAME_MAX];
    sb_study_kind kind;
    char obj_path[SB_PATH_MAX];
    sb_objective *obj;
    /* overrides from the campaign file (< 0: the objective's) */
    int starts, maxeval;
    long seed;
    /* parameter study */
    int lhs, npoints;
    size_t npv;
    char pkeys[MAX_PARAM_VARS][KEY_MAX];
    double plo[MAX_PARAM_VARS], phi[MAX_PARAM_VARS];
    int pgrid[MAX_PARAM_VARS];
    /* pareto */
    int points;
    double s_sd; /* the separation term's scale */
    /* runtime */
    sb_optimizer *ev_opt; /* evaluator: the objective's shape (baseline, parameter points) */
    eval_ctx ev_ctx;
    sb_optimizer *opt; /* optimize */
    eval_ctx opt_ctx;
    sb_eval base;
    int has_base;
    double *pts; /* parameter points, npts x npv */
    sb_eval *prec;
    size_t npts;
    sb_optimizer **ph; /* pareto phases */
    pareto_phase *pp;
    eval_ctx *pctx;
    int nph, nph_run;
    int front[128];
    int nfront;
    atomic_size_t nevals; /* for progress lines */
    int failed, interrupted;
    char message[1024];
    double t_end;
    json_t *summary;
} study;

struct sb_campaign {
    char name[SB_NAME_MAX];
    char path[SB_PATH_MAX];
    char *text;
    study *studies;
    size_t n;
    int single;
    /* task filter (MPI ranks, mpi_campaign.h): run task `index` of `phase` only when it
     * returns non-zero; NULL runs every task */
    int (*keep)(int phase, size_t index, void *ud);
    void *keep_ud;
};

/* Declared in mpi_campaign.h: which tasks this process runs (phase 1: baselines, starts,
 * parameter points, the ends of fronts; phase 2: re-evaluations and bounded Pareto runs, in
 * the order sb_campaign_run lists them). Skipped tasks leave their records empty. */
void sb_campaign_set_task_filter(sb_campaign *c, int (*keep)(int phase, size_t index, void *ud),
                                 void *ud);
void sb_campaign_set_task_filter(sb_campaign *c, int (*keep)(int phase, size_t index, void *ud),
                                 void *ud)
{
    c->keep = keep;
    c->keep_ud = ud;
}

typedef struct crun {
    sb_campaign *c;
    const sb_campaign_opts *o;
    journal *jr;
    double t0;
    pthread_mutex_t log_mu;
} crun;

/* The evaluation budget of a study for progress lines (0 = not known in advance). */
static size_t study_budget(const study *s)
{
    if (s->kind == SB_STUDY_PARAMETER) return s->npts;
    if (s->kind != SB_STUDY_OPTIMIZE || !s->obj) return 0;
    const sb_method *m = sb_objective_method(s->obj);
    int maxeval = s->maxeval > 0 ? s->maxeval : m->maxeval;
    int starts = s->starts > 0 ? s->starts : m->starts;
    return maxeval > 0 ? (size_t)maxeval * (size_t)(starts > 0 ? starts : 1) : 0;
}

static void logf_run(crun *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void logf_run(crun *r, const char *fmt, ...)
{
    if (!r->o->log) return;
    va_list ap;
    va_start(ap, fmt);
    pthread_mutex_lock(&r->log_mu);
    fprintf(r->o->log, "sabot: ");
    vfprintf(r->o->log, fmt, ap);
    fputc('\n', r->o->log);
    fflush(r->o->log);
    pthread_mutex_unlock(&r->log_mu);
    va_end(ap);
}

static int entry_to_eval(const eval_ctx *c, json_t *o, sb_eval *ev)
{
    json_t *x = json_object_get(o, "x");
    if (!json_is_array(x) || json_array_size(x) != c->nvars) return SB_ERR_INPUT;
    for (size_t i = 0; i < c->nvars; i++) {
        char buf[40];
        snprintf(buf, sizeof buf, "%.17g", ev->x[i]);
        const char *s = json_string_value(json_array_get(x, i));
        if (!s || strcmp(s, buf)) return SB_ERR_INPUT;
    }
    json_t *m = json_object_get(o, "metrics"), *rc = json_object_get(o, "reached"),
           *g = json_object_get(o, "margins");
    if (!json_is_array(m) || json_array_size(m) != c->nmetrics || !json_is_array(rc) ||
        json_array_size(rc) != c->nmetrics || !json_is_array(g) || json_array_size(g) != c->ncons ||
        !json_is_number(json_object_get(o, "objective")))
        return SB_ERR_INPUT;
    ev->objective = json_number_value(json_object_get(o, "objective"));
    for (size_t i = 0; i < c->nmetrics; i++) {
        ev->metrics[i] = jr_value(json_array_get(m, i));
        ev->reached[i] = (int)json_integer_value(json_array_get(rc, i));
    }
    for (size_t i = 0; i < c->ncons; i++) {
        ev->margins[i] = jr_value(json_array_get(g, i));
    }
    const char *st = json_string_value(json_object_get(o, "status"));
    ev->status = SB_EVAL_OK;
    if (st && !strcmp(st, "infeasible")) ev->status = SB_EVAL_INFEASIBLE;
    if (st && !strcmp(st, "kernel-failure")) ev->status = SB_EVAL_FAILURE;
    const char *why = json_string_value(json_object_get(o, "reason"));
    snprintf(ev->reason, sizeof ev->reason, "%s", why ? why : "");
    return SB_OK;
}

static json_t *eval_to_entry(const eval_ctx *c, const sb_eval *ev)
{
    json_t *x = json_array(), *m = json_array(), *rc = json_array(), *g = json_array();
    for (size_t i = 0; i < c->nvars; i++) {
        char buf[40];
        snprintf(buf, sizeof buf, "%.17g", ev->x[i]);
        json_array_append_new(x, json_string(buf));
    }
    for (size_t i = 0; i < c->nmetrics; i++) {
        json_array_append_new(m, jr_num(ev->metrics[i]));
        json_array_append_new(rc, json_integer(ev->reached[i]));
    }
    for (size_t i = 0; i < c->ncons; i++)
        json_array_append_new(g, jr_num(ev->margins[i]));
    return json_pack("{s:s, s:i, s:i, s:o, s:s, s:f, s:o, s:o, s:o, s:s}", "study", c->s->name,
                     "task", ev->task, "eval", ev->index, "x", x, "status",
                     sb_eval_status_name(ev->status), "objective", ev->objective, "metrics", m,
                     "reached", rc, "margins", g, "reason", ev->reason);
}

static int journal_eval(sb_eval *ev, void *user_data)
{
    eval_ctx *c = user_data;
    crun *r = c->run;
    char key[SB_NAME_MAX + 48];
    jkey(key, sizeof key, c->s->name, ev->task, ev->index);
    jentry *e = r->jr ? journal_find(r->jr, key) : NULL;
    if (e) {
        if (entry_to_eval(c, e->obj, ev) != SB_OK)
            return sb_fail(ev->reason, sizeof ev->reason, SB_ERR_INPUT,
                           "journal: study %s task %d evaluation %d does not match this run "
                           "(the variables or the table shape differ) (allowed: rerun without "
                           "--resume, with --force)",
                           c->s->name, ev->task, ev->index);
        pthread_mutex_lock(&r->jr->mu);
        r->jr->replayed++;
        pthread_mutex_unlock(&r->jr->mu);
    } else {
        int st = c->inner(ev, c->inner_ud);
        if (st) return st;
        if (r->jr) {
            json_t *o = eval_to_entry(c, ev);
            char e2[256];
            st = o ? journal_write_line(r->jr, o, e2, sizeof e2) : SB_ERR_NOMEM;
            json_decref(o);
            if (st) return sb_fail(ev->reason, sizeof ev->reason, st, "%s", e2);
        }
    }
    size_t n = atomic_fetch_add(&c->s->nevals, 1) + 1;
    if (n % LOG_EVERY == 0) {
        /* progress: evaluations, elapsed and, from the study's evaluation budget where it has
         * one, the remaining time at the rate so far */
        double el = now_s() - r->t0;
        size_t budget = study_budget(c->s);
        if (budget > n)
            logf_run(r,
                     "%s: %zu/%zu evaluations, objective %.6g (%s), %.1f s elapsed, ~%.1f s left",
                     c->s->name, n, budget, ev->objective, sb_eval_status_name(ev->status), el,
                     el * (double)(budget - n) / (double)n);
        else
            logf_run(r, "%s: %zu evaluations, objective %.6g (%s), %.1f s elapsed", c->s->name, n,
                     ev->objective, sb_eval_status_name(ev->status), el);
    }
    return SB_OK;
}

static int pareto_eval(sb_eval *ev, void *user_data)
{
    pareto_phase *p = user_data;
    const sb_objective *obj = p->s->obj;
    int st = sb_objective_evaluate(ev, (void *)obj);
    if (st) return st;
    size_t nb = sb_objective_ncons(obj);
    if (p->phase >= 2) ev->margins[nb] = NAN;
    if (ev->status != SB_EVAL_OK) return SB_OK; /* the stated penalty stands */
    double ct, sd, s_ct, s_sd, nr;
    int has_nr;
    if (sb_objective_metric_value(obj, contact_metric, ev->metrics, ev->reached, &ct) ||
        sb_objective_metric_value(obj, separation_metric, ev->metrics, ev->reached, &sd)) {
        ev->status = SB_EVAL_FAILURE;
        ev->objective = sb_objective_penalty_failure(obj);
        snprintf(ev->reason, sizeof ev->reason, "no value for %s or %s", contact_metric,
                 separation_metric);
        return SB_OK;
    }
    sb_objective_term_for(obj, contact_metric, &s_ct, &has_nr, &nr);
    sb_objective_term_for(obj, separation_metric, &s_sd, &has_nr, &nr);
    ev->objective = p->phase == 1 ? sd / s_sd : ct / s_ct;
    if (p->phase >= 2) ev->margins[nb] = p->eps - sd;
    return SB_OK;
}

/* An optimizer over the study's objective; extra: one more constraint (a Pareto bound). */
static sb_optimizer *make_optimizer(crun *r, study *s, int extra, eval_ctx *ctx, sb_eval_fn inner,
                                    void *inner_ud, char *err, size_t errlen)
{
    const sb_objective *obj = s->obj;
    size_t nv = sb_objective_nvars(obj), nm = sb_objective_nmetrics(obj),
           nc = sb_objective_ncons(obj) + (size_t)extra;
    sb_optimizer *o = sb_optimizer_create(nv, nm, nc);
    if (!o) {
        sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        return NULL;
    }
    int st = SB_OK;
    for (size_t i = 0; i < nv && !st; i++) {
        double lo, hi, x0;
        sb_objective_var_bounds(obj, i, &lo, &hi, &x0);
        st = sb_optimizer_set_variable(o, i, sb_objective_var_key(obj, i), lo, hi, x0, err, errlen);
    }
    for (size_t i = 0; i < nm; i++)
        sb_optimizer_set_metric_name(o, i, sb_objective_metric_name(obj, i));
    for (size_t i = 0; i < sb_objective_ncons(obj) && !st; i++)
        st = sb_optimizer_set_constraint(o, i, sb_objective_con_name(obj, i),
                                         sb_objective_con_scale(obj, i), err, errlen);
    if (!st && extra)
        st = sb_optimizer_set_constraint(o, nc - 1, "separation_bound_m", s->s_sd, err, errlen);
    sb_optimizer_set_constraint_tol(o, sb_objective_con_tol(obj));
    const sb_method *m = sb_objective_method(obj);
    if (!st) st = sb_optimizer_set_algorithm(o, m->algorithm, m->local_algorithm, err, errlen);
    int maxeval = s->maxeval > 0 ? s->maxeval : m->maxeval;
    sb_optimizer_set_stopping(o, maxeval, m->maxtime, m->xtol_rel, m->ftol_rel);
    sb_optimizer_set_initial_step(o, m->initial_step);
    sb_optimizer_set_seed(o, s->seed >= 0 ? (unsigned long)s->seed : m->seed);
    if (!st && s->kind == SB_STUDY_OPTIMIZE)
        st = sb_optimizer_set_starts(o, s->starts > 0 ? s->starts : m->starts, err, errlen);
    ctx->run = r;
    ctx->s = s;
    ctx->inner = inner;
    ctx->inner_ud = inner_ud;
    ctx->nvars = nv;
    ctx->nmetrics = nm;
    ctx->ncons = nc;
    sb_optimizer_set_eval(o, journal_eval, ctx);
    sb_optimizer_set_stop_flag(o, r->o->stop);
    if (st) {
        sb_optimizer_free(o);
        return NULL;
    }
    return o;
}

/* ---- parameter points ---- */

static int make_points(study *s)
{
    size_t n = 1;
    if (s->lhs) {
        n = (size_t)s->npoints;
    } else {
        for (size_t j = 0; j < s->npv; j++)
            n *= (size_t)s->pgrid[j];
    }
    s->pts = calloc(n * s->npv, sizeof(double));
    s->prec = calloc(n, sizeof(sb_eval));
    if (!s->pts || !s->prec) return SB_ERR_NOMEM;
    s->npts = n;
    if (s->lhs) {
        /* Latin hypercube: in each dimension a random permutation of the n strata, a
         * uniform point inside each stratum (splitmix64 seeded by the study's seed) */
        uint64_t state =
            (uint64_t)(s->seed >= 0 ? (unsigned long)s->seed : sb_objective_method(s->obj)->seed) *
                0x2545F4914F6CDD1Dull +
            17;
        size_t *perm = malloc(n * sizeof *perm);
        if (!perm) return SB_ERR_NOMEM;
        for (size_t j = 0; j < s->npv; j++) {
            for (size_t i = 0; i < n; i++)
                perm[i] = i;
            for (size_t i = n; i-- > 1;) {
                size_t k = (size_t)(splitmix64(&state) % (uint64_t)(i + 1));
                size_t t = perm[i];
                perm[i] = perm[k];
                perm[k] = t;
            }
            for (size_t i = 0; i < n; i++) {
                double u = ((double)perm[i] + uniform01(&state)) / (double)n;
                s->pts[i * s->npv + j] = s->plo[j] + u * (s->phi[j] - s->plo[j]);
            }
        }
        free(perm);
    } else {
        /* full grid, the last key varying fastest, both bounds included */
        for (size_t i = 0; i < n; i++) {
            size_t rem = i;
            for (size_t j = s->npv; j-- > 0;) {
                size_t q = rem % (size_t)s->pgrid[j];
                rem /= (size_t)s->pgrid[j];
                double u = (double)q / (double)(s->pgrid[j] - 1);
                s->pts[i * s->npv + j] = q + 1 == (size_t)s->pgrid[j]
                                             ? s->phi[j]
                                             : s->plo[j] + u * (s->phi[j] - s->plo[j]);
            }
        }
    }
    return SB_OK;
}

/* ---- parsing ---- */

static void study_clear(study *s)
{
    sb_optimizer_free(s->opt);
    sb_optimizer_free(s->ev_opt);
    for (int p = 0; s->ph && p < s->nph; p++)
        sb_optimizer_free(s->ph[p]);
    free(s->ph);
    free(s->pp);
    free(s->pctx);
    if (s->has_base) sb_eval_release(&s->base);
    for (size_t i = 0; s->prec && i < s->npts; i++)
        sb_eval_release(&s->prec[i]);
    free(s->prec);
    free(s->pts);
    json_decref(s->summary);
    s->opt = s->ev_opt = NULL;
    s->ph = NULL;
    s->pp = NULL;
    s->pctx = NULL;
    s->nph = s->nph_run = 0;
    s->has_base = 0;
    s->prec = NULL;
    s->pts = NULL;
    s->npts = 0;
    s->summary = NULL;
    s->nfront = 0;
    s->failed = s->interrupted = 0;
    s->message[0] = '\0';
    atomic_store(&s->nevals, 0);
}

void sb_campaign_free(sb_campaign *c)
{
    if (!c) return;
    for (size_t i = 0; i < c->n; i++) {
        study_clear(&c->studies[i]);
        sb_objective_free(c->studies[i].obj);
    }
    free(c->studies);
    free(c->text);
    free(c);
}

static int pareto_setup(study *s, char *err, size_t errlen)
{
    static const char *const need[] = {"contact_time_s", "separation_distance_m", NULL};
    int st = sb_objective_require_terms(s->obj, need, "a Pareto front", err, errlen);
    if (st) return st;
    double nr;
    int has_nr;
    sb_objective_term_for(s->obj, separation_metric, &s->s_sd, &has_nr, &nr);
    if (s->points <= 0) s->points = sb_objective_method(s->obj)->pareto_points;
    return SB_OK;
}

static int parse_study(sb_campaign *c, const char *dir, sb_ynode item, size_t idx, study *s,
                       char *err, size_t errlen)
{
    char ctx[64];
    snprintf(ctx, sizeof ctx, "studies[%zu]", idx);
    if (!sb_ynode_is_map(item))
        return sb_yerr(item, ctx, err, errlen,
                       "expected a study (a mapping with name, kind, "
                       "objective)");
    static const char *const kinds[] = {"optimize", "parameter", "pareto", NULL};
    int kind = -1;
    if (!sb_ynode_present(sb_ymap_get(item, "kind")))
        return sb_yerr(item, ctx, err, errlen,
                       "kind: missing required field (allowed: optimize, parameter, pareto)");
    int st = sb_yget_enum_opt(item, "kind", ctx, kinds, &kind, err, errlen);
    if (st) return st;
    s->kind = (sb_study_kind)kind;
    static const char *const k_opt[] = {"name", "kind",    "objective", "starts",
                                        "seed", "maxeval", NULL};
    static const char *const k_par[] = {"name",   "kind", "objective", "sampling",
                                        "points", "seed", "variables", NULL};
    static const char *const k_pto[] = {"name", "kind",    "objective", "points",
                                        "seed", "maxeval", NULL};
    st = sb_ymap_check_keys(item, kind == 0 ? k_opt : kind == 1 ? k_par : k_pto, ctx, err, errlen);
    if (st) return st;
    st = sb_yget_string(item, "name", ctx, s->name, sizeof s->name, err, errlen);
    if (st) return st;
    sb_ynode nn = sb_ymap_get(item, "name");
    if (!safe_name(s->name))
        return sb_yerr(nn, "name", err, errlen,
                       "'%s' is not a folder name (allowed: letters, digits, '.', '_', '-', not "
                       "starting with '.')",
                       s->name);
    for (size_t j = 0; j < idx; j++)
        if (!strcmp(c->studies[j].name, s->name))
            return sb_yerr(nn, "name", err, errlen,
                           "study '%s' is listed twice (allowed: unique names)", s->name);
    char rel[SB_PATH_MAX];
    st = sb_yget_string(item, "objective", ctx, rel, sizeof rel, err, errlen);
    if (st) return st;
    sb_ynode on = sb_ymap_get(item, "objective");
    if (join_rel(s->obj_path, sizeof s->obj_path, dir, rel))
        return sb_yerr(on, "objective", err, errlen, "path too long");
    if (!sb_path_exists(s->obj_path))
        return sb_yerr(on, "objective", err, errlen,
                       "cannot read '%s' (resolved to %s) (allowed: an objective file path "
                       "relative to the campaign file's folder)",
                       rel, s->obj_path);
    st = sb_objective_load(s->obj_path, &s->obj, err, errlen);
    if (st) return st;
    double d = -1;
    s->starts = s->maxeval = -1;
    s->seed = -1;
    st = sb_yget_number_opt(item, "starts", ctx, 1, 1000, &d, err, errlen);
    if (st) return st;
    if (d > 0) s->starts = (int)d;
    d = -1;
    st = sb_yget_number_opt(item, "maxeval", ctx, 1, 1e8, &d, err, errlen);
    if (st) return st;
    if (d > 0) s->maxeval = (int)d;
    d = -1;
    st = sb_yget_number_opt(item, "seed", ctx, 0, 2147483647.0, &d, err, errlen);
    if (st) return st;
    if (d >= 0) s->seed = (long)d;
    if (kind == SB_STUDY_PARETO) {
        d = -1;
        st = sb_yget_number_opt(item, "points", ctx, 1, 100, &d, err, errlen);
        if (st) return st;
        s->points = d > 0 ? (int)d : 0;
        return pareto_setup(s, err, errlen);
    }
    if (kind == SB_STUDY_PARAMETER) {
        static const char *const samp[] = {"grid", "lhs", NULL};
        int si = 0;
        st = sb_yget_enum_opt(item, "sampling", ctx, samp, &si, err, errlen);
        if (st) return st;
        s->lhs = si == 1;
        sb_ynode pn = sb_ymap_get(item, "points");
        if (s->lhs) {
            d = 0;
            st = sb_yget_number(item, "points", ctx, 2, MAX_PARAM_POINTS, &d, err, errlen);
            if (st) return st;
            s->npoints = (int)d;
        } else if (sb_ynode_present(pn)) {
            return sb_yerr(pn, "points", err, errlen,
                           "a grid takes its points per variable (allowed: variables.KEY.points, "
                           "or sampling: lhs)");
        }
        sb_ynode vars;
        char vctx[96];
        snprintf(vctx, sizeof vctx, "%s", ctx);
        st = sb_ymap_require_map(item, "variables", vctx, &vars, err, errlen);
        if (st) return st;
        st = sb_ymap_check_keys(vars, sb_design_number_keys(), "variables", err, errlen);
        if (st) return st;
        size_t n = sb_ymap_len(vars);
        if (n == 0 || n > MAX_PARAM_VARS)
            return sb_yerr(vars, "variables", err, errlen, "%zu keys (allowed: 1 .. %d)", n,
                           MAX_PARAM_VARS);
        static const char *const vk_grid[] = {"lower", "upper", "points", NULL};
        static const char *const vk_lhs[] = {"lower", "upper", NULL};
        size_t total = 1;
        for (size_t j = 0; j < n; j++) {
            sb_ynode kn, vn;
            const char *key = sb_ymap_key_at(vars, j, &kn, &vn);
            char f[160];
            snprintf(f, sizeof f, "variables.%s", key);
            if (!sb_ynode_is_map(vn))
                return sb_yerr(vn, f, err, errlen, "expected {lower: ..., upper: ...%s}",
                               s->lhs ? "" : ", points: ...");
            st = sb_ymap_check_keys(vn, s->lhs ? vk_lhs : vk_grid, f, err, errlen);
            if (st) return st;
            double lo = 0, hi = 0, np = 0;
            st = sb_yget_number(vn, "lower", f, -INFINITY, INFINITY, &lo, err, errlen);
            if (!st) st = sb_yget_number(vn, "upper", f, -INFINITY, INFINITY, &hi, err, errlen);
            if (!st && !s->lhs) st = sb_yget_number(vn, "points", f, 2, 1000, &np, err, errlen);
            if (st) return st;
            if (!(hi > lo))
                return sb_yerr(sb_ymap_get(vn, "upper"), f, err, errlen,
                               "upper %g is not above lower %g (allowed: lower < upper)", hi, lo);
            if (np != floor(np))
                return sb_yerr(sb_ymap_get(vn, "points"), f, err, errlen,
                               "%g is not a whole number (allowed: 2 .. 1000)", np);
            snprintf(s->pkeys[j], KEY_MAX, "%s", key);
            s->plo[j] = lo;
            s->phi[j] = hi;
            s->pgrid[j] = (int)np;
            if (!s->lhs) total *= (size_t)np;
            if (total > MAX_PARAM_POINTS)
                return sb_yerr(vn, f, err, errlen,
                               "the grid has more than %d points (allowed: "
                               "fewer, or sampling: lhs)",
                               MAX_PARAM_POINTS);
        }
        s->npv = n;
        const char *keys[MAX_PARAM_VARS];
        for (size_t j = 0; j < n; j++)
            keys[j] = s->pkeys[j];
        char e2[512];
        if (sb_objective_set_variables(s->obj, n, keys, s->plo, s->phi, e2, sizeof e2))
            return sb_yerr(vars, "variables", err, errlen, "%s", e2);
    }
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
    sb_ynode root = {0};
    if (!st) {
        root = sb_yaml_root(doc);
        if (!sb_ynode_is_map(root))
            st = sb_yerr(root, "campaign file", err, errlen,
                         "expected a mapping with name and studies");
    }
    static const char *const keys[] = {"name", "description", "studies", NULL};
    if (!st) st = sb_ymap_check_keys(root, keys, "", err, errlen);
    if (!st) st = sb_yget_string_opt(root, "name", "", c->name, sizeof c->name, err, errlen);
    sb_ynode studies = {0};
    if (!st) {
        studies = sb_ymap_get(root, "studies");
        if (!sb_ynode_is_seq(studies) || sb_yseq_len(studies) == 0)
            st = sb_yerr(sb_ynode_present(studies) ? studies : root, "studies", err, errlen,
                         "%s (allowed: a list of studies, each with name, kind and objective)",
                         sb_ynode_present(studies) ? "expected a non-empty list"
                                                   : "missing required field");
    }
    if (!st) {
        c->n = sb_yseq_len(studies);
        c->studies = calloc(c->n, sizeof(study));
        if (!c->studies) st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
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
    s->starts = s->maxeval = -1;
    s->seed = -1;
    s->points = pareto_points;
    snprintf(s->obj_path, sizeof s->obj_path, "%s", objective_path);
    int st = sb_objective_load(objective_path, &s->obj, err, errlen);
    if (!st && kind == SB_STUDY_PARETO) st = pareto_setup(s, err, errlen);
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

const char *sb_campaign_name(const sb_campaign *c)
{
    return c->name;
}

void sb_campaign_set_maxeval(sb_campaign *c, int n)
{
    for (size_t i = 0; n >= 1 && i < c->n; i++)
        c->studies[i].maxeval = n;
}

void sb_campaign_set_runner(sb_campaign *c, sb_metric_runner fn, void *user_data)
{
    for (size_t i = 0; i < c->n; i++)
        sb_objective_set_runner(c->studies[i].obj, fn, user_data);
}

size_t sb_campaign_nstudies(const sb_campaign *c)
{
    return c->n;
}

const char *sb_campaign_study_name(const sb_campaign *c, size_t i)
{
    return i < c->n ? c->studies[i].name : "";
}

json_t *sb_campaign_study_summary(const sb_campaign *c, size_t i)
{
    return i < c->n ? c->studies[i].summary : NULL;
}

void sb_campaign_opts_default(sb_campaign_opts *o)
{
    memset(o, 0, sizeof *o);
    o->jobs = 1;
    o->journal = 1;
}

int sb_dir_has_results(const char *dir)
{
    static const char *const names[] = {"summary.json", "history.csv", "campaign.csv",
                                        "pareto.csv",   JOURNAL_NAME,  NULL};
    for (size_t i = 0; names[i]; i++) {
        char p[SB_PATH_MAX + 32];
        sb_path_join(p, sizeof p, dir, names[i]);
        if (sb_path_exists(p)) return 1;
    }
    return 0;
}

static uint64_t campaign_fingerprint(const sb_campaign *c)
{
    uint64_t h = 0xcbf29ce484222325ull;
    h = fnv1a(h, c->text);
    for (size_t i = 0; i < c->n; i++) {
        h = fnv1a(h, c->studies[i].name);
        h = fnv1a(h, sb_objective_text(c->studies[i].obj));
        h = fnv1a(h, sb_objective_base_text(c->studies[i].obj));
    }
    return h;
}

/* ---- tasks and the pool ---- */

typedef enum { T_BASELINE, T_START, T_POINT, T_PHASE, T_FINAL } task_kind;

typedef struct task {
    study *s;
    task_kind kind;
    int k;
    int status;
    char err[1024];
    double t_end;
} task;

typedef struct pool {
    crun *r;
    task *tasks;
    size_t n;
    int phase;
    atomic_size_t next;
} pool;

static void run_task(crun *r, task *t)
{
    (void)r;
    study *s = t->s;
    t->err[0] = '\0';
    int st = SB_OK;
    switch (t->kind) {
    case T_BASELINE: {
        double x[64];
        sb_objective_base_x(s->obj, x);
        memset(&s->base, 0, sizeof s->base);
        st = sb_optimizer_eval_point(s->ev_opt, SB_TASK_BASELINE, 0, x, &s->base, t->err,
                                     sizeof t->err);
        if (st == SB_OK)
            s->has_base = 1;
        else
            sb_eval_release(&s->base);
        break;
    }
    case T_START:
        st = sb_optimizer_run_start(s->opt, t->k, t->err, sizeof t->err);
        break;
    case T_POINT:
        if (r->o->stop && atomic_load(r->o->stop)) {
            st = SB_ERR_INTERRUPTED;
            break;
        }
        st = sb_optimizer_eval_point(s->ev_opt, 0, t->k, s->pts + (size_t)t->k * s->npv,
                                     &s->prec[t->k], t->err, sizeof t->err);
        if (st) sb_eval_release(&s->prec[t->k]);
        break;
    case T_PHASE:
        st = sb_optimizer_run_start(s->ph[t->k], 0, t->err, sizeof t->err);
        break;
    case T_FINAL:
        st = sb_optimizer_finish(s->opt, 1, t->err, sizeof t->err);
        break;
    }
    t->status = st;
    t->t_end = now_s();
}

static void *worker(void *arg)
{
    pool *p = arg;
    for (;;) {
        size_t i = atomic_fetch_add(&p->next, 1);
        if (i >= p->n) break;
        const sb_campaign *c = p->r->c;
        if (c->keep && !c->keep(p->phase, i, c->keep_ud)) continue; /* another rank's */
        run_task(p->r, &p->tasks[i]);
    }
    return NULL;
}

static void run_pool(crun *r, task *tasks, size_t n, int phase)
{
    if (n == 0) return;
    pool p;
    p.r = r;
    p.phase = phase;
    p.tasks = tasks;
    p.n = n;
    atomic_init(&p.next, 0);
    size_t nt = (size_t)(r->o->jobs > 0 ? r->o->jobs : 1);
    if (nt > n) nt = n;
    pthread_t th[256];
    if (nt > 256) nt = 256;
    size_t started = 0;
    for (size_t i = 1; i < nt; i++)
        if (pthread_create(&th[started], NULL, worker, &p) == 0) started++;
    worker(&p); /* the calling thread works too */
    for (size_t i = 0; i < started; i++)
        pthread_join(th[i], NULL);
    for (size_t i = 0; i < n; i++) {
        task *t = &tasks[i];
        study *s = t->s;
        if (t->t_end > s->t_end) s->t_end = t->t_end;
        if (t->status == SB_ERR_INTERRUPTED) {
            s->interrupted = 1;
        } else if (t->status != SB_OK && !s->failed) {
            s->failed = 1;
            snprintf(s->message, sizeof s->message, "%s", t->err);
        }
    }
}

/* ---- outputs ---- */

/* history.csv ids: the baseline is row 0, the evaluations count from 1. */
static int row_id_base(const study *s)
{
    (void)s;
    return 1;
}

/* One history.csv row; shape: the optimizer the record belongs to; ncols_margin: the
 * table's margin columns (a record with fewer leaves the rest empty). */
static void history_row(FILE *f, int id, const sb_optimizer *shape, const sb_eval *ev,
                        size_t ncols_margin)
{
    size_t nv = sb_optimizer_nvars(shape), nm = sb_optimizer_nmetrics(shape),
           nc = sb_optimizer_ncons(shape);
    fprintf(f, "%d,%d,%d", id, ev->task, ev->index);
    for (size_t i = 0; i < nv; i++)
        fprintf(f, ",%.17g", ev->x[i]);
    for (size_t i = 0; i < nm; i++) {
        fputc(',', f);
        if (!isnan(ev->metrics[i]) && !ev->reached[i])
            fputs("not_reached", f);
        else
            csv_num(f, ev->metrics[i], "%.12g");
    }
    fprintf(f, ",%.12g", ev->objective);
    for (size_t i = 0; i < ncols_margin; i++) {
        fputc(',', f);
        if (i < nc) csv_num(f, ev->margins[i], "%.12g");
    }
    fprintf(f, ",%d,%s,", sb_optimizer_feasible(shape, ev), sb_eval_status_name(ev->status));
    csv_text(f, ev->reason);
    fputc('\n', f);
}

static void history_header(FILE *f, const sb_optimizer *shape, const sb_optimizer *wide)
{
    fprintf(f, "eval,start,start_eval");
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        fprintf(f, ",%s", sb_optimizer_var_name(shape, i));
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++)
        fprintf(f, ",%s", sb_optimizer_metric_name(shape, i));
    fprintf(f, ",objective");
    for (size_t i = 0; i < sb_optimizer_ncons(wide); i++)
        fprintf(f, ",margin_%s", sb_optimizer_con_name(wide, i));
    fprintf(f, ",feasible,status,reason\n");
}

typedef struct best_ref {
    const sb_optimizer *shape;
    const sb_eval *ev;
    int id;
} best_ref;

static int open_out(sb_atomic_file *af, const char *dir, const char *name, char *err, size_t errlen)
{
    char p[SB_PATH_MAX + 64];
    sb_path_join(p, sizeof p, dir, name);
    return sb_atomic_open(af, p, err, errlen);
}

static int close_out(sb_atomic_file *af, char *err, size_t errlen)
{
    if (ferror(af->f)) {
        sb_atomic_abort(af);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write", af->path);
    }
    return sb_atomic_close(af, err, errlen);
}

/* Writes history.csv; *ids receives the id of each record for the summary (via lookup). */
static int write_history(const study *s, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = open_out(&af, dir, "history.csv", err, errlen);
    if (st) return st;
    FILE *f = af.f;
    const sb_optimizer *wide = s->ev_opt;
    if (s->kind == SB_STUDY_OPTIMIZE) wide = s->opt;
    if (s->kind == SB_STUDY_PARETO) wide = s->nph_run > 2 ? s->ph[2] : s->ph[0];
    history_header(f, s->ev_opt, wide);
    size_t ncm = sb_optimizer_ncons(wide);
    int id = 0;
    if (s->has_base) history_row(f, id, s->ev_opt, &s->base, ncm);
    id = row_id_base(s);
    if (s->kind == SB_STUDY_OPTIMIZE) {
        for (int k = 0; k < sb_optimizer_starts(s->opt); k++)
            for (size_t i = 0; i < sb_optimizer_nrecords(s->opt, k); i++)
                history_row(f, id++, s->opt, sb_optimizer_record(s->opt, k, i), ncm);
        const sb_eval *fin = sb_optimizer_final(s->opt);
        if (fin) history_row(f, id++, s->opt, fin, ncm);
    } else if (s->kind == SB_STUDY_PARAMETER) {
        for (size_t i = 0; i < s->npts; i++)
            if (s->prec[i].mem) history_row(f, id++, s->ev_opt, &s->prec[i], ncm);
    } else {
        for (int p = 0; p < s->nph_run; p++)
            for (size_t i = 0; i < sb_optimizer_nrecords(s->ph[p], 0); i++)
                history_row(f, id++, s->ph[p], sb_optimizer_record(s->ph[p], 0, i), ncm);
    }
    return close_out(&af, err, errlen);
}

/* The history.csv id of record (k, i) of an optimize study. */
static int optimize_row_id(const study *s, int k, size_t i)
{
    int id = row_id_base(s);
    for (int j = 0; j < k; j++)
        id += (int)sb_optimizer_nrecords(s->opt, j);
    return id + (int)i;
}

static int write_design(const study *s, const double *x, const char *dir, const char *file,
                        const char *suffix, char *err, size_t errlen)
{
    sb_design d;
    char e2[512];
    if (sb_objective_design_at(s->obj, x, &d, e2, sizeof e2))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", file, e2);
    char name[SB_NAME_MAX];
    snprintf(name, sizeof name, "%.60s-%.60s", sb_objective_base(s->obj)->name, suffix);
    snprintf(d.name, sizeof d.name, "%s", name);
    d.source[0] = '\0';
    sb_atomic_file af;
    int st = open_out(&af, dir, file, err, errlen);
    if (st) return st;
    st = sb_design_write(&d, af.f, err, errlen);
    if (st) {
        sb_atomic_abort(&af);
        return st;
    }
    return close_out(&af, err, errlen);
}

static json_t *vars_json(const sb_optimizer *shape, const double *x)
{
    json_t *o = json_object();
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        json_object_set_new(o, sb_optimizer_var_name(shape, i), json_real(x[i]));
    return o;
}

static json_t *metrics_json(const sb_optimizer *shape, const sb_eval *ev, json_t **not_reached)
{
    json_t *o = json_object();
    if (not_reached) *not_reached = json_array();
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++) {
        const char *m = sb_optimizer_metric_name(shape, i);
        int nr = !isnan(ev->metrics[i]) && !ev->reached[i];
        json_object_set_new(o, m, nr ? json_null() : json_num(ev->metrics[i]));
        if (nr && not_reached) json_array_append_new(*not_reached, json_string(m));
    }
    return o;
}

static json_t *margins_json(const sb_optimizer *shape, const sb_eval *ev)
{
    json_t *o = json_object();
    for (size_t i = 0; i < sb_optimizer_ncons(shape); i++)
        json_object_set_new(o, sb_optimizer_con_name(shape, i), json_num(ev->margins[i]));
    return o;
}

static int same_record(const sb_optimizer *shape, const sb_eval *a, const sb_eval *b)
{
    if (a->objective != b->objective || a->status != b->status) return 0;
    for (size_t i = 0; i < sb_optimizer_nmetrics(shape); i++)
        if (!(a->metrics[i] == b->metrics[i] || (isnan(a->metrics[i]) && isnan(b->metrics[i]))))
            return 0;
    return 1;
}

/* Fields every summary has. */
static json_t *summary_common(const crun *r, const study *s, const sb_optimizer *algo_of)
{
    const sb_objective *obj = s->obj;
    const sb_method *m = sb_objective_method(obj);
    json_t *j = json_object();
    json_object_set_new(j, "study", json_string(s->name));
    json_object_set_new(j, "kind", json_string(sb_study_kind_name(s->kind)));
    json_object_set_new(j, "objective_file", json_string(s->obj_path));
    json_object_set_new(j, "base_design", json_string(sb_objective_base_path(obj)));
    if (algo_of) {
        json_object_set_new(j, "algorithm", json_string(sb_optimizer_algorithm_desc(algo_of)));
        json_object_set_new(j, "algorithm_note", json_string(sb_optimizer_algorithm_note(algo_of)));
        json_object_set_new(j, "wrapped_in_auglag", json_boolean(sb_optimizer_wrapped(algo_of)));
    }
    json_object_set_new(j, "seed", json_integer(s->seed >= 0 ? s->seed : (long)m->seed));
    json_object_set_new(j, "wall_time_s", json_real(s->t_end > r->t0 ? s->t_end - r->t0 : 0));
    json_object_set_new(j, "interrupted", json_boolean(s->interrupted));
    if (s->failed) json_object_set_new(j, "error", json_string(s->message));
    if (s->has_base) {
        json_object_set_new(j, "baseline_objective", json_real(s->base.objective));
        json_object_set_new(j, "baseline_status", json_string(sb_eval_status_name(s->base.status)));
        json_object_set_new(j, "baseline_metrics", metrics_json(s->ev_opt, &s->base, NULL));
    } else {
        json_object_set_new(j, "baseline_objective", json_null());
    }
    return j;
}

static void summary_best(json_t *j, const sb_optimizer *shape, const sb_eval *best, int id,
                         int feasible, double viol, const char *design_file)
{
    if (!best) {
        json_object_set_new(j, "best", json_object());
        json_object_set_new(j, "objective", json_null());
        json_object_set_new(j, "feasible", json_false());
        return;
    }
    json_t *nr = NULL;
    json_object_set_new(j, "best", vars_json(shape, best->x));
    json_object_set_new(j, "best_eval", json_integer(id));
    json_object_set_new(j, "objective", json_real(best->objective));
    json_object_set_new(j, "status", json_string(sb_eval_status_name(best->status)));
    json_object_set_new(j, "metrics", metrics_json(shape, best, &nr));
    json_object_set_new(j, "metrics_not_reached", nr);
    json_object_set_new(j, "constraints", margins_json(shape, best));
    json_object_set_new(j, "max_constraint_violation", json_real(viol));
    json_object_set_new(j, "feasible", json_boolean(feasible));
    if (design_file) json_object_set_new(j, "best_design", json_string(design_file));
}

static int write_summary(study *s, const char *dir, json_t *j, char *err, size_t errlen)
{
    s->summary = j;
    sb_atomic_file af;
    int st = open_out(&af, dir, "summary.json", err, errlen);
    if (st) return st;
    if (json_dumpf(j, af.f, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) != 0) {
        sb_atomic_abort(&af);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write", af.path);
    }
    fputc('\n', af.f);
    return close_out(&af, err, errlen);
}

static int outputs_optimize(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    int st = write_history(s, dir, err, errlen);
    if (st) return st;
    int bstart = -1, feas = 0;
    double viol = 0;
    const sb_eval *best = sb_optimizer_best(s->opt, &bstart, &feas, &viol);
    const sb_eval *fin = sb_optimizer_final(s->opt);
    int id = -1;
    if (best) {
        for (size_t i = 0; i < sb_optimizer_nrecords(s->opt, bstart); i++)
            if (sb_optimizer_record(s->opt, bstart, i) == best) id = optimize_row_id(s, bstart, i);
        st = write_design(s, best->x, dir, "best.yaml", s->name, err, errlen);
        if (st) return st;
    }
    json_t *j = summary_common(r, s, s->opt);
    /* the reported metrics are those of the re-evaluation when there is one */
    summary_best(j, s->opt, fin ? fin : best, id, feas, viol, best ? "best.yaml" : NULL);
    json_object_set_new(j, "reevaluated", json_boolean(fin != NULL));
    if (fin)
        json_object_set_new(j, "reevaluation_matches",
                            json_boolean(same_record(s->opt, fin, best)));
    int res = best ? sb_optimizer_start_result(s->opt, bstart) : 0;
    json_object_set_new(j, "nlopt_result",
                        res ? json_string(sb_optimizer_result_name(res)) : json_null());
    json_t *starts = json_array();
    for (int k = 0; k < sb_optimizer_starts(s->opt); k++) {
        double bk = NAN;
        for (size_t i = 0; i < sb_optimizer_nrecords(s->opt, k); i++) {
            const sb_eval *ev = sb_optimizer_record(s->opt, k, i);
            if (sb_optimizer_feasible(s->opt, ev) && !(ev->objective >= bk)) bk = ev->objective;
        }
        int rk = sb_optimizer_start_result(s->opt, k);
        json_array_append_new(
            starts,
            json_pack("{s:i, s:o, s:i, s:o}", "start", k, "nlopt_result",
                      rk ? json_string(sb_optimizer_result_name(rk)) : json_null(),
                      "evaluations", (int)sb_optimizer_nrecords(s->opt, k),
                      "best_feasible_objective", json_num(bk)));
    }
    json_object_set_new(j, "starts", starts);
    size_t n, fails, inf;
    sb_optimizer_counts(s->opt, &n, &fails, &inf);
    json_object_set_new(j, "evaluations", json_integer((json_int_t)n));
    json_object_set_new(j, "failures", json_integer((json_int_t)fails));
    json_object_set_new(j, "infeasible_points", json_integer((json_int_t)inf));
    return write_summary(s, dir, j, err, errlen);
}

/* The best of a set of records (feasible first, then objective; first wins ties). */
static long best_of(const sb_optimizer *shape, const sb_eval *recs, size_t n, int *feasible,
                    double *viol)
{
    long b = -1;
    int bf = 0;
    double bv = 0;
    for (size_t i = 0; i < n; i++) {
        if (!recs[i].mem) continue;
        int f = sb_optimizer_feasible(shape, &recs[i]);
        double v = sb_optimizer_violation(shape, &recs[i]);
        int better =
            b < 0 || (f != bf ? f
                              : (f ? recs[i].objective < recs[b].objective
                                   : (v != bv ? v < bv : recs[i].objective < recs[b].objective)));
        if (better) {
            b = (long)i;
            bf = f;
            bv = v;
        }
    }
    *feasible = bf;
    *viol = bv;
    return b;
}

static int outputs_parameter(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    int st = write_history(s, dir, err, errlen);
    if (st) return st;
    int feas = 0;
    double viol = 0;
    long b = best_of(s->ev_opt, s->prec, s->npts, &feas, &viol);
    int id = -1;
    if (b >= 0) {
        id = row_id_base(s);
        for (long i = 0; i < b; i++)
            id += s->prec[i].mem != NULL;
        st = write_design(s, s->prec[b].x, dir, "best.yaml", s->name, err, errlen);
        if (st) return st;
    }
    json_t *j = summary_common(r, s, NULL);
    summary_best(j, s->ev_opt, b >= 0 ? &s->prec[b] : NULL, id, feas, viol,
                 b >= 0 ? "best.yaml" : NULL);
    json_object_set_new(j, "sampling", json_string(s->lhs ? "lhs" : "grid"));
    json_object_set_new(j, "algorithm", json_string(s->lhs ? "latin-hypercube" : "grid"));
    json_object_set_new(j, "nlopt_result", json_null());
    size_t n = 0, fails = 0, inf = 0;
    for (size_t i = 0; i < s->npts; i++) {
        if (!s->prec[i].mem) continue;
        n++;
        fails += s->prec[i].status == SB_EVAL_FAILURE;
        inf += s->prec[i].status == SB_EVAL_INFEASIBLE;
    }
    json_object_set_new(j, "points", json_integer((json_int_t)s->npts));
    json_object_set_new(j, "evaluations", json_integer((json_int_t)n));
    json_object_set_new(j, "failures", json_integer((json_int_t)fails));
    json_object_set_new(j, "infeasible_points", json_integer((json_int_t)inf));
    return write_summary(s, dir, j, err, errlen);
}

typedef struct front_pt {
    int phase;
    const sb_eval *ev;
    double ct, sd;
    int sd_reached;
} front_pt;

static int by_contact(const void *a, const void *b)
{
    const front_pt *p = a, *q = b;
    if (p->ct != q->ct) return p->ct < q->ct ? -1 : 1;
    return p->phase - q->phase;
}

/* The non-dominated set of the phases' best feasible points, sorted by contact time. */
static int pareto_front(const study *s, front_pt *out, int cap)
{
    front_pt cand[128];
    int nc = 0;
    int isd = sb_objective_metric_index(s->obj, separation_metric);
    for (int p = 0; p < s->nph_run && nc < 128; p++) {
        int feas = 0;
        const sb_eval *b = sb_optimizer_best(s->ph[p], NULL, &feas, NULL);
        if (!b || !feas) continue;
        front_pt c = {p, b, 0, 0, isd >= 0 && b->reached[isd]};
        if (sb_objective_metric_value(s->obj, contact_metric, b->metrics, b->reached, &c.ct) ||
            sb_objective_metric_value(s->obj, separation_metric, b->metrics, b->reached, &c.sd))
            continue;
        cand[nc++] = c;
    }
    int n = 0;
    for (int i = 0; i < nc; i++) {
        int dominated = 0;
        for (int j = 0; j < nc && !dominated; j++) {
            if (j == i) continue;
            int le = cand[j].ct <= cand[i].ct && cand[j].sd <= cand[i].sd;
            int lt = cand[j].ct < cand[i].ct || cand[j].sd < cand[i].sd;
            if (le && lt) dominated = 1;
            if (!lt && le && j < i) dominated = 1; /* the same point: keep the first */
        }
        if (!dominated && n < cap) out[n++] = cand[i];
    }
    qsort(out, (size_t)n, sizeof *out, by_contact);
    return n;
}

static void pareto_metric_cell(FILE *f, double v, int reached)
{
    fputc(',', f);
    if (!reached)
        fputs("not_reached", f);
    else
        fprintf(f, "%.12g", v);
}

static int outputs_pareto(crun *r, study *s, const char *dir, char *err, size_t errlen)
{
    int st = write_history(s, dir, err, errlen);
    if (st) return st;
    front_pt fr[128];
    int n = pareto_front(s, fr, 128);
    int isd = sb_objective_metric_index(s->obj, separation_metric);
    int ict = sb_objective_metric_index(s->obj, contact_metric);
    const sb_optimizer *shape = s->ph[0];
    /* pareto.csv and one design file per point */
    sb_atomic_file af;
    st = open_out(&af, dir, "pareto.csv", err, errlen);
    if (st) return st;
    fprintf(af.f, "point,phase");
    for (size_t i = 0; i < sb_optimizer_nvars(shape); i++)
        fprintf(af.f, ",%s", sb_optimizer_var_name(shape, i));
    fprintf(af.f, ",%s,%s,objective,design\n", contact_metric, separation_metric);
    json_t *front = json_array();
    double bestf = INFINITY;
    int bi = -1;
    for (int i = 0; i < n && !st; i++) {
        char file[64], suffix[SB_NAME_MAX];
        snprintf(file, sizeof file, "front-%02d.yaml", i + 1);
        snprintf(suffix, sizeof suffix, "%.60s-front-%02d", s->name, i + 1);
        double f = NAN;
        char why[128];
        if (sb_objective_value(s->obj, fr[i].ev->metrics, fr[i].ev->reached, &f, why, sizeof why))
            f = NAN;
        if (f < bestf) {
            bestf = f;
            bi = i;
        }
        fprintf(af.f, "%d,%d", i + 1, fr[i].phase);
        for (size_t k = 0; k < sb_optimizer_nvars(shape); k++)
            fprintf(af.f, ",%.17g", fr[i].ev->x[k]);
        pareto_metric_cell(af.f, fr[i].ev->metrics[ict], 1);
        pareto_metric_cell(af.f, fr[i].ev->metrics[isd], fr[i].sd_reached);
        fputc(',', af.f);
        csv_num(af.f, f, "%.12g");
        fprintf(af.f, ",%s\n", file);
        st = write_design(s, fr[i].ev->x, dir, file, suffix, err, errlen);
        json_t *nr = NULL;
        json_t *mj = metrics_json(shape, fr[i].ev, &nr); /* sets nr: before the pack */
        json_array_append_new(front,
                              json_pack("{s:i, s:i, s:s, s:o, s:o, s:o, s:o}", "point", i + 1,
                                        "phase", fr[i].phase, "design", file, "variables",
                                        vars_json(shape, fr[i].ev->x), "metrics", mj,
                                        "metrics_not_reached", nr, "objective", json_num(f)));
    }
    if (st) {
        sb_atomic_abort(&af);
        json_decref(front);
        return st;
    }
    st = close_out(&af, err, errlen);
    /* baselines.csv: the base design, for the plot */
    if (!st && s->has_base) {
        st = open_out(&af, dir, "baselines.csv", err, errlen);
        if (!st) {
            fprintf(af.f, "design,%s,%s\n", contact_metric, separation_metric);
            csv_text(af.f, sb_objective_base(s->obj)->name);
            pareto_metric_cell(af.f, s->base.metrics[ict],
                               s->base.status == SB_EVAL_OK && !isnan(s->base.metrics[ict]));
            pareto_metric_cell(af.f, s->base.metrics[isd],
                               s->base.status == SB_EVAL_OK && s->base.reached[isd]);
            fputc('\n', af.f);
            st = close_out(&af, err, errlen);
        }
    }
    if (!st && bi >= 0) st = write_design(s, fr[bi].ev->x, dir, "best.yaml", s->name, err, errlen);
    if (st) {
        json_decref(front);
        return st;
    }
    json_t *j = summary_common(r, s, s->ph[0]);
    if (bi >= 0) {
        /* best: the front point with the lowest weighted objective of the file */
        json_t *nr = NULL;
        json_object_set_new(j, "best", vars_json(shape, fr[bi].ev->x));
        json_object_set_new(j, "objective", json_real(bestf));
        json_object_set_new(j, "metrics", metrics_json(shape, fr[bi].ev, &nr));
        json_object_set_new(j, "metrics_not_reached", nr);
        json_object_set_new(j, "max_constraint_violation",
                            json_real(sb_optimizer_violation(s->ph[fr[bi].phase], fr[bi].ev)));
        json_object_set_new(j, "feasible", json_true());
        json_object_set_new(j, "best_design", json_string("best.yaml"));
    } else {
        json_object_set_new(j, "best", json_object());
        json_object_set_new(j, "objective", json_null());
        json_object_set_new(j, "feasible", json_false());
    }
    json_t *phases = json_array();
    size_t tot = 0, fails = 0, inf = 0;
    for (int p = 0; p < s->nph_run; p++) {
        size_t np, fp, ip;
        sb_optimizer_counts(s->ph[p], &np, &fp, &ip);
        tot += np;
        fails += fp;
        inf += ip;
        int feas = 0;
        const sb_eval *b = sb_optimizer_best(s->ph[p], NULL, &feas, NULL);
        int rk = sb_optimizer_start_result(s->ph[p], 0);
        char what[160];
        if (p == 0)
            snprintf(what, sizeof what, "min %s", contact_metric);
        else if (p == 1)
            snprintf(what, sizeof what, "min %s", separation_metric);
        else
            snprintf(what, sizeof what, "min %s, %s <= %.6g", contact_metric, separation_metric,
                     s->pp[p].eps);
        json_array_append_new(
            phases,
            json_pack("{s:i, s:s, s:o, s:o, s:i, s:o, s:b}", "phase", p, "problem", what,
                      "separation_bound_m", p >= 2 ? json_real(s->pp[p].eps) : json_null(),
                      "nlopt_result",
                      rk ? json_string(sb_optimizer_result_name(rk)) : json_null(),
                      "evaluations", (int)np, "best_objective",
                      b ? json_real(b->objective) : json_null(), "feasible", feas));
    }
    json_object_set_new(j, "phases", phases);
    json_object_set_new(j, "front", front);
    json_object_set_new(j, "front_points", json_integer(n));
    json_object_set_new(j, "bounds", json_integer(s->points));
    json_object_set_new(j, "nlopt_result", json_null());
    json_object_set_new(j, "evaluations", json_integer((json_int_t)tot));
    json_object_set_new(j, "failures", json_integer((json_int_t)fails));
    json_object_set_new(j, "infeasible_points", json_integer((json_int_t)inf));
    return write_summary(s, dir, j, err, errlen);
}

static const char *study_status(const study *s)
{
    if (s->failed) return "failed";
    if (s->interrupted) return "interrupted";
    json_t *f = s->summary ? json_object_get(s->summary, "feasible") : NULL;
    if (!json_is_true(f)) return "infeasible";
    return "ok";
}

static int write_campaign_csv(const sb_campaign *c, const char *dir, char *err, size_t errlen)
{
    sb_atomic_file af;
    int st = open_out(&af, dir, "campaign.csv", err, errlen);
    if (st) return st;
    FILE *f = af.f;
    /* the metric columns: every metric the objectives record (the kernel's list) */
    const sb_objective *o0 = c->studies[0].obj;
    const char *mn[64];
    size_t nmn = sb_objective_nmetrics(o0) < 63 ? sb_objective_nmetrics(o0) : 63;
    for (size_t i = 0; i < nmn; i++)
        mn[i] = sb_objective_metric_name(o0, i);
    mn[nmn] = NULL;
    fprintf(f, "study,kind,status,best_objective,baseline_objective,feasible,evaluations,"
               "failures,infeasible_points,best_variables");
    for (size_t i = 0; mn[i]; i++)
        fprintf(f, ",%s", mn[i]);
    fputc('\n', f);
    for (size_t i = 0; i < c->n; i++) {
        const study *s = &c->studies[i];
        json_t *j = s->summary;
        csv_text(f, s->name);
        fprintf(f, ",%s,%s,", sb_study_kind_name(s->kind), study_status(s));
        json_t *v = j ? json_object_get(j, "objective") : NULL;
        if (json_is_number(v)) fprintf(f, "%.10g", json_number_value(v));
        fputc(',', f);
        v = j ? json_object_get(j, "baseline_objective") : NULL;
        if (json_is_number(v)) fprintf(f, "%.10g", json_number_value(v));
        fprintf(f, ",%d,", j ? json_is_true(json_object_get(j, "feasible")) : 0);
        v = j ? json_object_get(j, "evaluations") : NULL;
        fprintf(f, "%lld,", json_is_integer(v) ? (long long)json_integer_value(v) : 0LL);
        v = j ? json_object_get(j, "failures") : NULL;
        fprintf(f, "%lld,", json_is_integer(v) ? (long long)json_integer_value(v) : 0LL);
        v = j ? json_object_get(j, "infeasible_points") : NULL;
        fprintf(f, "%lld,", json_is_integer(v) ? (long long)json_integer_value(v) : 0LL);
        char vars[2048] = "";
        json_t *best = j ? json_object_get(j, "best") : NULL;
        const char *key;
        json_t *val;
        size_t used = 0;
        json_object_foreach(best, key, val)
        {
            int w = snprintf(vars + used, sizeof vars - used, "%s%s=%.10g", used ? ";" : "", key,
                             json_number_value(val));
            if (w > 0 && (size_t)w < sizeof vars - used) used += (size_t)w;
        }
        csv_text(f, vars);
        json_t *m = j ? json_object_get(j, "metrics") : NULL;
        json_t *nr = j ? json_object_get(j, "metrics_not_reached") : NULL;
        for (size_t k = 0; mn[k]; k++) {
            fputc(',', f);
            json_t *x = m ? json_object_get(m, mn[k]) : NULL;
            int not_reached = 0;
            for (size_t q = 0; q < json_array_size(nr); q++)
                if (!strcmp(json_string_value(json_array_get(nr, q)), mn[k])) not_reached = 1;
            if (not_reached)
                fputs("not_reached", f);
            else if (json_is_number(x))
                fprintf(f, "%.10g", json_number_value(x));
        }
        fputc('\n', f);
    }
    return close_out(&af, err, errlen);
}

/* ---- the run ---- */

static int prepare_study(crun *r, study *s, char *err, size_t errlen)
{
    study_clear(s);
    char e2[1024];
    s->ev_opt = make_optimizer(r, s, 0, &s->ev_ctx, sb_objective_evaluate, s->obj, e2, sizeof e2);
    if (!s->ev_opt) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    if (s->kind == SB_STUDY_OPTIMIZE) {
        s->opt = make_optimizer(r, s, 0, &s->opt_ctx, sb_objective_evaluate, s->obj, e2, sizeof e2);
        if (!s->opt) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
    } else if (s->kind == SB_STUDY_PARAMETER) {
        if (make_points(s)) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    } else {
        s->nph = 2 + s->points;
        s->ph = calloc((size_t)s->nph, sizeof *s->ph);
        s->pp = calloc((size_t)s->nph, sizeof *s->pp);
        s->pctx = calloc((size_t)s->nph, sizeof *s->pctx);
        if (!s->ph || !s->pp || !s->pctx)
            return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        for (int p = 0; p < 2; p++) {
            s->pp[p].s = s;
            s->pp[p].phase = p;
            s->ph[p] = make_optimizer(r, s, 0, &s->pctx[p], pareto_eval, &s->pp[p], e2, sizeof e2);
            if (!s->ph[p]) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
            sb_optimizer_set_task_base(s->ph[p], p);
        }
        s->nph_run = 2;
    }
    return SB_OK;
}

/* After the two single-objective ends: the bounded phases, or none without a trade-off. */
static int pareto_bounds(crun *r, study *s, char *err, size_t errlen)
{
    int f0 = 0, f1 = 0;
    const sb_eval *b0 = sb_optimizer_best(s->ph[0], NULL, &f0, NULL);
    const sb_eval *b1 = sb_optimizer_best(s->ph[1], NULL, &f1, NULL);
    if (!b0 || !b1 || !f0 || !f1) {
        logf_run(r, "%s: no feasible end of the front, no bounded runs", s->name);
        return SB_OK;
    }
    double sd_max, sd_min;
    if (sb_objective_metric_value(s->obj, separation_metric, b0->metrics, b0->reached, &sd_max) ||
        sb_objective_metric_value(s->obj, separation_metric, b1->metrics, b1->reached, &sd_min))
        return SB_OK;
    if (!(sd_max > sd_min * (1 + 1e-9))) {
        logf_run(r, "%s: the two ends coincide (no trade-off), no bounded runs", s->name);
        return SB_OK;
    }
    char e2[1024];
    for (int k = 1; k <= s->points; k++) {
        int p = 1 + k;
        s->pp[p].s = s;
        s->pp[p].phase = p;
        s->pp[p].eps = sd_min + (double)k / (double)(s->points + 1) * (sd_max - sd_min);
        s->ph[p] = make_optimizer(r, s, 1, &s->pctx[p], pareto_eval, &s->pp[p], e2, sizeof e2);
        if (!s->ph[p]) return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
        sb_optimizer_set_task_base(s->ph[p], p);
        /* warm start at the separation end, which meets every bound */
        if (sb_optimizer_set_initial(s->ph[p], b1->x, e2, sizeof e2))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", s->name, e2);
        s->nph_run = p + 1;
    }
    return SB_OK;
}

int sb_campaign_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, char *err,
                    size_t errlen)
{
    if (sb_dir_has_results(dir) && !o->force && !o->resume)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s holds results of an earlier run (allowed: --force to overwrite them%s, "
                       "or another --out)",
                       dir, o->journal ? ", --resume to continue it" : "");
    int st = sb_mkdir_p(dir, err, errlen);
    if (st) return st;
    crun r;
    memset(&r, 0, sizeof r);
    r.c = c;
    r.o = o;
    r.t0 = now_s();
    pthread_mutex_init(&r.log_mu, NULL);
    if (o->journal) {
        st = journal_open(dir, c->name, campaign_fingerprint(c), o->resume, &r.jr, err, errlen);
        if (st) {
            pthread_mutex_destroy(&r.log_mu);
            return st;
        }
        if (o->resume)
            logf_run(&r, "%s: resuming from %zu journal entries%s", c->name, r.jr->n,
                     r.jr->torn ? " (a torn last line was dropped)" : "");
    }
    for (size_t i = 0; i < c->n && !st; i++)
        st = prepare_study(&r, &c->studies[i], err, errlen);
    /* phase 1: baselines, starts, parameter points, the two ends of each front */
    size_t cap = 16;
    for (size_t i = 0; i < c->n; i++) {
        const study *s = &c->studies[i];
        cap += 1 + (s->opt ? (size_t)sb_optimizer_starts(s->opt) : 0) + s->npts + (size_t)s->nph;
    }
    task *tasks = st ? NULL : calloc(cap, sizeof *tasks);
    if (!st && !tasks) st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    size_t nt = 0;
    for (size_t i = 0; i < c->n && !st; i++) {
        study *s = &c->studies[i];
        tasks[nt++] = (task){.s = s, .kind = T_BASELINE};
        if (s->kind == SB_STUDY_OPTIMIZE)
            for (int k = 0; k < sb_optimizer_starts(s->opt); k++)
                tasks[nt++] = (task){.s = s, .kind = T_START, .k = k};
        else if (s->kind == SB_STUDY_PARAMETER)
            for (size_t k = 0; k < s->npts; k++)
                tasks[nt++] = (task){.s = s, .kind = T_POINT, .k = (int)k};
        else
            for (int p = 0; p < 2; p++)
                tasks[nt++] = (task){.s = s, .kind = T_PHASE, .k = p};
        logf_run(&r, "%s: %s of %s (%s)", s->name, sb_study_kind_name(s->kind), s->obj_path,
                 s->opt ? sb_optimizer_algorithm_desc(s->opt)
                        : (s->ph ? sb_optimizer_algorithm_desc(s->ph[0])
                                 : (s->lhs ? "latin hypercube" : "grid")));
        if (s->opt && sb_optimizer_wrapped(s->opt))
            logf_run(&r, "%s: %s", s->name, sb_optimizer_algorithm_note(s->opt));
    }
    if (!st) run_pool(&r, tasks, nt, 1);
    /* phase 2: re-evaluations of the best points, the bounded runs of each front */
    int stopped = o->stop && atomic_load(o->stop);
    nt = 0;
    for (size_t i = 0; i < c->n && !st; i++) {
        study *s = &c->studies[i];
        if (s->failed || s->interrupted) continue;
        if (stopped) { /* its first phase finished, the rest is not done */
            s->interrupted = 1;
            continue;
        }
        if (s->kind == SB_STUDY_OPTIMIZE) {
            tasks[nt++] = (task){.s = s, .kind = T_FINAL};
        } else if (s->kind == SB_STUDY_PARETO) {
            for (int p = 0; p < 2; p++)
                sb_optimizer_finish(s->ph[p], 0, NULL, 0);
            st = pareto_bounds(&r, s, err, errlen);
            for (int p = 2; p < s->nph_run; p++)
                tasks[nt++] = (task){.s = s, .kind = T_PHASE, .k = p};
        }
    }
    if (!st) run_pool(&r, tasks, nt, 2);
    free(tasks);
    /* outputs, in study order */
    int any_failed = 0, any_interrupted = 0;
    for (size_t i = 0; i < c->n && !st; i++) {
        study *s = &c->studies[i];
        if (s->kind == SB_STUDY_OPTIMIZE && !sb_optimizer_final(s->opt))
            sb_optimizer_finish(s->opt, 0, NULL, 0); /* the best so far, no re-evaluation */
        if (s->kind == SB_STUDY_PARETO)
            for (int p = 0; p < s->nph_run; p++)
                sb_optimizer_finish(s->ph[p], 0, NULL, 0);
        char sdir[SB_PATH_MAX + SB_NAME_MAX + 2];
        if (o->flat)
            snprintf(sdir, sizeof sdir, "%s", dir);
        else
            sb_path_join(sdir, sizeof sdir, dir, s->name);
        st = sb_mkdir_p(sdir, err, errlen);
        if (!st) {
            if (s->kind == SB_STUDY_OPTIMIZE)
                st = outputs_optimize(&r, s, sdir, err, errlen);
            else if (s->kind == SB_STUDY_PARAMETER)
                st = outputs_parameter(&r, s, sdir, err, errlen);
            else
                st = outputs_pareto(&r, s, sdir, err, errlen);
        }
        any_failed |= s->failed;
        any_interrupted |= s->interrupted;
        json_t *j = s->summary;
        json_t *obj = j ? json_object_get(j, "objective") : NULL;
        logf_run(&r, "%s: %s, objective %s%.6g (baseline %.6g), %s", s->name, study_status(s),
                 json_is_number(obj) ? "" : "none ",
                 json_is_number(obj) ? json_number_value(obj) : 0.0,
                 s->has_base ? s->base.objective : NAN, sdir);
        if (s->failed) logf_run(&r, "%s: failed: %s", s->name, s->message);
    }
    if (!st && !o->flat) st = write_campaign_csv(c, dir, err, errlen);
    if (r.jr) {
        if (o->resume)
            logf_run(&r, "%s: %zu evaluations replayed from the journal", c->name, r.jr->replayed);
        journal_close(r.jr);
    }
    pthread_mutex_destroy(&r.log_mu);
    if (st) return st;
    if (any_interrupted || (o->stop && atomic_load(o->stop)))
        return sb_fail(err, errlen, SB_ERR_INTERRUPTED, "interrupted: what was done is written%s",
                       o->journal ? "; --resume continues" : "");
    if (any_failed) {
        for (size_t i = 0; i < c->n; i++)
            if (c->studies[i].failed)
                return sb_fail(err, errlen, SB_ERR_SOLVER, "study %s failed: %s",
                               c->studies[i].name, c->studies[i].message);
    }
    return SB_OK;
}
