/* keytable_value.c: the values of a key table's rows in a struct (see keytable.h): defaults,
 * a row's value as a number or as the text a file holds for it, set and read back, and the
 * exact number text that makes a written file read back bit for bit. The file reader and the
 * check are keytable.c's, the writer keytable_write.c's. Depends on keytable.h, yamlutil.h
 * (sb_suggest; yamlutil_impl.h: the word lists of messages), sb_status.h (sb_fail). */
#include "core/keytable.h"
#include "core/yamlutil_impl.h"
#include "core/numloc.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Longest word list of an enum in a message. */
#define WORDS_TEXT_MAX 256
/* A LONG row's integers: below 2^63, where a double stops being a long. */
#define LONG_LIMIT 9.2e18

static double scale_of(const sb_key *k)
{
    return k->scale != 0.0 ? k->scale : 1.0;
}

static void *field_of(const sb_key *k, void *obj)
{
    return (char *)obj + k->off;
}

static const void *cfield_of(const sb_key *k, const void *obj)
{
    return (const char *)obj + k->off;
}

static void put_int(const sb_key *k, void *obj, int v)
{
    memcpy(field_of(k, obj), &v, sizeof v);
}

static int get_int(const sb_key *k, const void *obj)
{
    int v;
    memcpy(&v, cfield_of(k, obj), sizeof v);
    return v;
}

static double get_real(const sb_key *k, const void *obj)
{
    double v;
    memcpy(&v, cfield_of(k, obj), sizeof v);
    return v;
}

/* An AUTO key holding auto (SI value si). */
static int holds_auto(const sb_key *k, double si)
{
    return (k->flags & SB_KEY_AUTO) && si == SB_KEY_AUTO_VALUE;
}

/* ---- defaults ---- */

void sb_keytable_defaults(const sb_keytable *t, void *obj)
{
    for (size_t i = 0; i < t->nkeys; i++) {
        const sb_key *k = &t->keys[i];
        double x;
        long l;
        switch (k->type) {
        case SB_KEY_TYPE_REAL:
            x = holds_auto(k, k->def) ? SB_KEY_AUTO_VALUE : k->def * scale_of(k);
            memcpy(field_of(k, obj), &x, sizeof x);
            break;
        case SB_KEY_TYPE_INT:
        case SB_KEY_TYPE_BOOL:
        case SB_KEY_TYPE_ENUM:
            put_int(k, obj, (int)k->def);
            break;
        case SB_KEY_TYPE_LONG:
            l = (long)k->def;
            memcpy(field_of(k, obj), &l, sizeof l);
            break;
        case SB_KEY_TYPE_STRING:
        case SB_KEY_TYPE_SECTION:
        case SB_KEY_TYPE_COMMENT:
            break;
        }
    }
}

/* ---- exact number text ---- */

static size_t key_format_exact_in_c(char *buf, size_t len, double x)
{
    char cand[40];
    size_t best = SIZE_MAX;
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(cand, sizeof cand, "%.*g", prec, x);
        size_t n = strlen(cand);
        if (n < best && strtod(cand, NULL) == x) {
            best = n;
            snprintf(buf, len, "%s", cand);
        }
    }
    return best;
}

size_t sb_key_format_exact(char *buf, size_t len, double x)
{
    SBI_IN_C_NUMBERS(size_t, key_format_exact_in_c(buf, len, x));
}

/* Length of the shortest exact text of x. */
static size_t exact_length(double x)
{
    char buf[40];
    return sb_key_format_exact(buf, sizeof buf, x);
}

static int same_bits(double a, double b)
{
    /* bit identity is the point here (a file value that reads back to the same double) */
    return memcmp(&a, &b, sizeof a) == 0; // NOLINT(bugprone-suspicious-memory-comparison)
}

/* Of the candidates within a few ulps of si / scale whose product with scale is si bit for
 * bit, the one with the shortest decimal text, the nearest on a tie. Every value that came
 * from a file or from sb_keytable_set_number has one. */
double sb_key_file_value(double si, double scale)
{
    if (scale == 1.0 || !isfinite(si) || si == 0.0) return si / scale;
    enum { SEARCH_ULPS = 8 };
    double v0 = si / scale, best = v0, up = v0, down = v0;
    size_t best_len = same_bits(v0 * scale, si) ? exact_length(v0) : SIZE_MAX;
    for (int i = 0; i < SEARCH_ULPS; i++) {
        up = nextafter(up, INFINITY);
        down = nextafter(down, -INFINITY);
        double cand[2] = {up, down};
        for (int j = 0; j < 2; j++) {
            if (!same_bits(cand[j] * scale, si)) continue;
            size_t n = exact_length(cand[j]);
            if (n < best_len) {
                best_len = n;
                best = cand[j];
            }
        }
    }
    return best;
}

/* ---- numbers ---- */

int sb_key_get_number(const sb_key *k, const void *obj, double *value)
{
    switch (k->type) {
    case SB_KEY_TYPE_REAL: {
        double si = get_real(k, obj);
        *value = holds_auto(k, si) ? SB_KEY_AUTO_VALUE : sb_key_file_value(si, scale_of(k));
        return SB_OK;
    }
    case SB_KEY_TYPE_INT:
        *value = get_int(k, obj);
        return SB_OK;
    case SB_KEY_TYPE_LONG: {
        long l;
        memcpy(&l, cfield_of(k, obj), sizeof l);
        *value = (double)l;
        return SB_OK;
    }
    default:
        return SB_ERR_INPUT;
    }
}

/* Sets the flag of every SWITCH section above row k: a key given turns its section on. */
static void switch_sections_on(const sb_keytable *t, const sb_key *k, void *obj)
{
    for (size_t j = 0; j < t->nkeys; j++) {
        const sb_key *s = &t->keys[j];
        if (s->type != SB_KEY_TYPE_SECTION || !(s->flags & SB_KEY_SWITCH)) continue;
        size_t m = strlen(s->path);
        if (strncmp(k->path, s->path, m) == 0 && k->path[m] == '.') put_int(s, obj, 1);
    }
}

int sb_keytable_set_number(const sb_keytable *t, const sb_key *k, void *obj, double value,
                           char *err, size_t errlen)
{
    if (!sb_key_is_number(k))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: not a numeric parameter (allowed: numeric keys only)", k->path);
    if (!isfinite(value))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %g is not a finite number", k->path, value);
    if (k->type != SB_KEY_TYPE_REAL) {
        double lim = k->type == SB_KEY_TYPE_INT ? (double)INT_MAX : LONG_LIMIT;
        if (value != floor(value) || fabs(value) > lim)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %.17g is not an integer", k->path,
                           value);
    }
    if (k->type == SB_KEY_TYPE_REAL) {
        double si = holds_auto(k, value) ? SB_KEY_AUTO_VALUE : value * scale_of(k);
        memcpy(field_of(k, obj), &si, sizeof si);
    } else if (k->type == SB_KEY_TYPE_INT) {
        put_int(k, obj, (int)value);
    } else {
        long l = (long)value;
        memcpy(field_of(k, obj), &l, sizeof l);
    }
    switch_sections_on(t, k, obj);
    return SB_OK;
}

int sb_key_check_value(const sb_key *k, double value, char *err, size_t errlen)
{
    if (!sb_key_is_number(k))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a numeric parameter", k->path);
    double x = value * scale_of(k), sc = scale_of(k);
    double lo = k->lo * sc, hi = k->hi * sc; /* the products sb_keytable_check compares with */
    int ok = isfinite(x) && ((k->flags & SB_KEY_LO_OPEN) ? x > lo : x >= lo) &&
             ((k->flags & SB_KEY_HI_OPEN) ? x < hi : x <= hi);
    if (ok) return SB_OK;
    char range[96];
    sb_key_range_text(k, range, sizeof range);
    return sb_fail(err, errlen, SB_ERR_INPUT, "%g out of range (allowed: %s, as %s)", value, range,
                   k->path);
}

/* ---- any row as text ---- */

static int same_word_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if ((*a | 0x20) != (*b | 0x20)) return 0;
    return *a == *b;
}

static int set_enum(const sb_key *k, void *obj, const char *text, char *err, size_t errlen)
{
    for (int i = 0; k->words[i]; i++) {
        if (!strcmp(text, k->words[i])) {
            put_int(k, obj, i);
            return SB_OK;
        }
    }
    char words[WORDS_TEXT_MAX];
    sbi_yutil_list_words(words, sizeof words, k->words); /* "cg, heel, contact" */
    const char *near = sb_suggest(text, k->words);
    if (near)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: unknown value '%s', did you mean '%s'? (allowed: %s)", k->path, text,
                       near, words);
    return sb_fail(err, errlen, SB_ERR_INPUT, "%s: unknown value '%s' (allowed: %s)", k->path, text,
                   words);
}

int sb_keytable_set_text(const sb_keytable *t, const sb_key *k, void *obj, const char *text,
                         char *err, size_t errlen)
{
    if (sb_key_is_number(k)) {
        if (!strcmp(text, "auto") && (k->flags & SB_KEY_AUTO))
            return sb_keytable_set_number(t, k, obj, SB_KEY_AUTO_VALUE, err, errlen);
        char *end = NULL;
        double v = strtod(text, &end);
        if (end == text || *end)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: '%s' is not a number%s", k->path, text,
                           (k->flags & SB_KEY_AUTO) ? " or auto" : "");
        return sb_keytable_set_number(t, k, obj, v, err, errlen);
    }
    int rc = SB_OK;
    switch (k->type) {
    case SB_KEY_TYPE_BOOL: {
        int b = same_word_nocase(text, "true") || same_word_nocase(text, "yes");
        if (!b && !same_word_nocase(text, "false") && !same_word_nocase(text, "no"))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: '%s' is not a boolean (allowed: true, false, yes, no)", k->path,
                           text);
        put_int(k, obj, b);
        break;
    }
    case SB_KEY_TYPE_ENUM:
        rc = set_enum(k, obj, text, err, errlen);
        break;
    case SB_KEY_TYPE_STRING:
        if (!text[0] || strlen(text) >= k->size)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s (allowed: 1 .. %zu characters)",
                           k->path, text[0] ? "too long" : "empty", k->size - 1);
        snprintf((char *)field_of(k, obj), k->size, "%s", text);
        break;
    default:
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a value (a section or a comment)",
                       k->path);
    }
    if (rc == SB_OK) switch_sections_on(t, k, obj);
    return rc;
}

int sb_key_get_text(const sb_key *k, const void *obj, char *buf, size_t len)
{
    double v = 0.0;
    switch (k->type) {
    case SB_KEY_TYPE_BOOL:
        snprintf(buf, len, "%s", get_int(k, obj) ? "true" : "false");
        return SB_OK;
    case SB_KEY_TYPE_ENUM: {
        int w = get_int(k, obj), nw = 0;
        while (k->words[nw])
            nw++;
        snprintf(buf, len, "%s", w >= 0 && w < nw ? k->words[w] : "?");
        return SB_OK;
    }
    case SB_KEY_TYPE_STRING:
        snprintf(buf, len, "%s", (const char *)cfield_of(k, obj));
        return SB_OK;
    case SB_KEY_TYPE_SECTION:
    case SB_KEY_TYPE_COMMENT:
        return SB_ERR_INPUT;
    default:
        if (k->type == SB_KEY_TYPE_REAL && holds_auto(k, get_real(k, obj))) {
            snprintf(buf, len, "auto");
            return SB_OK;
        }
        sb_key_get_number(k, obj, &v);
        sb_key_format_exact(buf, len, v);
        return SB_OK;
    }
}
