/* journal_read.c: a journal line read back as any input is: every field of a record checked
 * against what the writer (journal.c) writes, so that a damaged or edited line is refused at
 * its line instead of being believed. A record holds exactly the writer's fields: study (a
 * study of the campaign), task (a start or point >= 0, or one of the negative task numbers),
 * eval (>= 0), x (each the %.17g text of a finite number), status (ok, infeasible,
 * kernel-failure), objective (a number), metrics and margins (numbers, or "nan", "inf",
 * "-inf" as the writer flags them), reached (0 or 1, one per metric), reason (a string) and
 * time_s (a number >= 0; absent in journals written before it). An uncertainty row's record
 * (task JOURNAL_TASK_UQ_ROW) holds its sb_status as the objective: an integer from
 * SB_ERR_NOMEM to SB_OK, ok exactly when it is SB_OK, and no reached flags nor margins.
 * Depends on campaign_impl.h, journal_rec.h (journal_table.c), objective.h (the status
 * names), jansson. */
#include "campaign/campaign_impl.h"

#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "campaign/journal_rec.h"

/* The problem with a field, into why (n bytes); returns 1. */
static int field_bad(char *why, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int field_bad(char *why, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, n, fmt, ap);
    va_end(ap);
    return 1;
}

/* An integer field in [lo, hi] into *v; 1 with the problem in why when it is not. */
static int int_field(const json_t *o, const char *key, long long lo, long long hi, long long *v,
                     char *why, size_t n)
{
    const json_t *f = json_object_get(o, key);
    *v = 0;
    if (!f) return field_bad(why, n, "no field '%s'", key);
    if (!json_is_integer(f))
        return field_bad(why, n, "%s: not an integer (allowed: a whole number %lld to %lld)", key,
                         lo, hi);
    *v = json_integer_value(f);
    if (*v < lo || *v > hi)
        return field_bad(why, n, "%s: %lld out of range (allowed: %lld to %lld)", key, *v, lo, hi);
    return 0;
}

/* A number as the writer writes metrics and margins: a JSON number or "nan", "inf", "-inf". */
static int flagged_number(const json_t *v)
{
    const char *s = json_string_value(v);
    return json_is_number(v) ||
           (s && (!strcmp(s, "nan") || !strcmp(s, "inf") || !strcmp(s, "-inf")));
}

/* An array field whose elements ok accepts (allowed says what it accepts); 1 with the problem
 * in why when it is not. */
static int array_field(const json_t *o, const char *key, int (*ok)(const json_t *),
                       const char *allowed, char *why, size_t n)
{
    const json_t *a = json_object_get(o, key);
    if (!a) return field_bad(why, n, "no field '%s'", key);
    if (!json_is_array(a)) return field_bad(why, n, "%s: not a list", key);
    for (size_t i = 0; i < json_array_size(a); i++)
        if (!ok(json_array_get(a, i))) return field_bad(why, n, "%s[%zu]: not %s", key, i, allowed);
    return 0;
}

static int flag01(const json_t *v)
{
    return json_is_integer(v) && (json_integer_value(v) == 0 || json_integer_value(v) == 1);
}

/* x[i]: the %.17g text of a finite number (what the writer writes; the replay compares the
 * text). */
static int exact_text(const json_t *v)
{
    const char *s = json_string_value(v);
    if (!s || !*s) return 0;
    char *end = NULL, buf[40];
    double d = strtod(s, &end);
    if (*end || !isfinite(d)) return 0;
    snprintf(buf, sizeof buf, "%.17g", d);
    return !strcmp(s, buf);
}

static const char *const record_fields[] = {"study",   "task",      "eval",    "x",
                                            "status",  "objective", "metrics", "reached",
                                            "margins", "reason",    "time_s",  NULL};

/* The status word's code (-1: not one). */
static int status_code(const char *s)
{
    static const sb_eval_status all[] = {SB_EVAL_OK, SB_EVAL_INFEASIBLE, SB_EVAL_FAILURE};
    for (size_t i = 0; s && i < sizeof all / sizeof *all; i++)
        if (!strcmp(s, sb_eval_status_name(all[i]))) return (int)all[i];
    return -1;
}

static int is_study(const sb_campaign *c, const char *name)
{
    for (size_t i = 0; i < c->n; i++)
        if (!strcmp(c->studies[i].name, name)) return 1;
    return 0;
}

/* 1 with the problem of record o in why when it is not one the writer writes for campaign c. */
static int record_bad(const json_t *o, const sb_campaign *c, char *why, size_t n)
{
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)o, key, v)
    {
        size_t k = 0;
        while (record_fields[k] && strcmp(record_fields[k], key))
            k++;
        if (!record_fields[k]) return field_bad(why, n, "unknown field '%.64s'", key);
    }
    const char *study = json_string_value(json_object_get(o, "study"));
    if (!json_object_get(o, "study")) return field_bad(why, n, "no field 'study'");
    if (!study) return field_bad(why, n, "study: not a string");
    if (!is_study(c, study))
        return field_bad(why, n, "study: '%.64s' is not a study of this campaign", study);
    long long task = 0, index = 0;
    if (int_field(o, "task", JOURNAL_TASK_UQ_ROW, INT_MAX, &task, why, n)) return 1;
    if (task < SB_TASK_SENS && task != JOURNAL_TASK_UQ_ROW)
        return field_bad(why, n,
                         "task: %lld is not a task (allowed: a start or point 0 or more, %d to "
                         "%d, or %d for an uncertainty row)",
                         task, SB_TASK_SENS, SB_TASK_BASELINE, JOURNAL_TASK_UQ_ROW);
    if (int_field(o, "eval", 0, INT_MAX, &index, why, n)) return 1;
    if (array_field(o, "x", exact_text, "the %.17g text of a finite number", why, n) ||
        array_field(o, "metrics", flagged_number, "a number, \"nan\", \"inf\" or \"-inf\"", why,
                    n) ||
        array_field(o, "reached", flag01, "0 or 1", why, n) ||
        array_field(o, "margins", flagged_number, "a number, \"nan\", \"inf\" or \"-inf\"", why, n))
        return 1;
    const json_t *st = json_object_get(o, "status"), *f = json_object_get(o, "objective"),
                 *why_f = json_object_get(o, "reason"), *t = json_object_get(o, "time_s");
    if (!st) return field_bad(why, n, "no field 'status'");
    int code = status_code(json_string_value(st));
    if (code < 0)
        return field_bad(why, n,
                         "status: not a status word (allowed: ok, infeasible, "
                         "kernel-failure)");
    if (!f) return field_bad(why, n, "no field 'objective'");
    if (!json_is_number(f)) return field_bad(why, n, "objective: not a number");
    if (!why_f) return field_bad(why, n, "no field 'reason'");
    if (!json_is_string(why_f)) return field_bad(why, n, "reason: not a string");
    if (t && (!json_is_number(t) || json_number_value(t) < 0))
        return field_bad(why, n, "time_s: not a number of seconds >= 0");
    size_t nm = json_array_size(json_object_get(o, "metrics")),
           nrc = json_array_size(json_object_get(o, "reached")),
           ng = json_array_size(json_object_get(o, "margins"));
    if (task != JOURNAL_TASK_UQ_ROW) {
        if (nrc != nm)
            return field_bad(why, n, "reached: %zu flags for %zu metrics (allowed: one each)", nrc,
                             nm);
        return 0;
    }
    double s = json_number_value(f); /* an uncertainty row: its sb_status */
    if (s != floor(s) || s < SB_ERR_NOMEM || s > SB_OK)
        return field_bad(why, n,
                         "objective: %.17g is not a row's status (allowed: a whole number %d to "
                         "%d)",
                         s, SB_ERR_NOMEM, SB_OK);
    if ((s == SB_OK) != (code == SB_EVAL_OK) || code == SB_EVAL_INFEASIBLE)
        return field_bad(why, n,
                         "status: %s for a row of status %d (allowed: ok for 0, "
                         "kernel-failure otherwise)",
                         json_string_value(st), (int)s);
    if (nrc || ng) return field_bad(why, n, "reached, margins: a row has none (allowed: [])");
    return 0;
}

static double jr_value(const json_t *v)
{
    if (json_is_number(v)) return json_number_value(v);
    const char *s = json_string_value(v);
    if (!strcmp(s, "inf")) return INFINITY;
    if (!strcmp(s, "-inf")) return -INFINITY;
    return NAN;
}

jrec *sbi_journal_read_record(const json_t *o, const sb_campaign *c, const char *path, int lineno,
                              int *st, char *err, size_t errlen)
{
    char why[512];
    if (record_bad(o, c, why, sizeof why)) {
        *st = sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: error: %s; " JOURNAL_DAMAGED, path, lineno,
                      why);
        return NULL;
    }
    const char *study = json_string_value(json_object_get(o, "study"));
    const json_t *x = json_object_get(o, "x"), *m = json_object_get(o, "metrics"),
                 *rc = json_object_get(o, "reached"), *g = json_object_get(o, "margins");
    const char *reason = json_string_value(json_object_get(o, "reason"));
    jrec *r =
        sbi_journal_rec_alloc(study, strlen(study), json_array_size(x), json_array_size(m),
                              json_array_size(rc), json_array_size(g), reason, strlen(reason));
    if (!r) {
        *st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
        return NULL;
    }
    r->task = (int)json_integer_value(json_object_get(o, "task"));
    r->index = (int)json_integer_value(json_object_get(o, "eval"));
    r->x_exact = 1; /* checked above */
    for (size_t i = 0; i < r->nx; i++)
        r->x[i] = strtod(json_string_value(json_array_get(x, i)), NULL);
    for (size_t i = 0; i < r->nm; i++)
        r->metrics[i] = jr_value(json_array_get(m, i));
    for (size_t i = 0; i < r->nrc; i++)
        r->reached[i] = (int)json_integer_value(json_array_get(rc, i));
    for (size_t i = 0; i < r->ng; i++)
        r->margins[i] = jr_value(json_array_get(g, i));
    r->has_objective = 1;
    r->objective = json_number_value(json_object_get(o, "objective"));
    r->time_s = json_number_value(json_object_get(o, "time_s")); /* 0 when absent */
    r->status = status_code(json_string_value(json_object_get(o, "status")));
    r->line = lineno;
    *st = SB_OK;
    return r;
}

int sbi_journal_read_header(const json_t *o, const char *path, uint64_t fp, char *err,
                            size_t errlen)
{
    const char *fmt = json_string_value(json_object_get(o, "journal"));
    const json_t *v = json_object_get(o, "version");
    if (!fmt || strcmp(fmt, JOURNAL_FORMAT) || !json_is_integer(v) ||
        json_integer_value(v) != JOURNAL_VERSION ||
        !json_is_string(json_object_get(o, "campaign")) || json_object_size(o) != 4)
        return sb_fail(
            err, errlen, SB_ERR_INPUT,
            "%s:1: error: not the header of a sabot campaign journal (allowed: "
            "{\"journal\":\"%s\",\"version\":%d,\"campaign\":NAME,\"fingerprint\":HEX}); "
            "%s",
            path, JOURNAL_FORMAT, JOURNAL_VERSION, JOURNAL_DAMAGED);
    const char *f = json_string_value(json_object_get(o, "fingerprint"));
    char hex[32];
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)fp);
    if (!f || strcmp(f, hex))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s:1: error: the journal was written for other files "
                       "(fingerprint %.32s, this campaign %s: a campaign, objective or "
                       "design file changed, or the budget set in code by "
                       "sb_campaign_set_maxeval) " JOURNAL_REFUSED,
                       path, f ? f : "none", hex);
    return SB_OK;
}
