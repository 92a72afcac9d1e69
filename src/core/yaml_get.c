/* yaml_get.c: the typed reads of YAML scalars (yamlutil.h): numbers, integers, booleans,
 * strings and words of a fixed set, of a node (sb_ynode_*) and of a mapping's key with a range
 * or a default (sb_yget_*). Numbers are plain scalars read by sb_parse_number (core/util.h:
 * decimal, finite, no leading zero); booleans are true/false/yes/no. Every failure is one located
 * line (sb_yerr). Depends on yamlutil_impl.h (yamlutil.h: nodes, mappings, errors), core/util.h
 * (numbers); no libyaml. */
#include "core/util.h"
#include "core/yamlutil_impl.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int ascii_lower(int c)
{
    return (c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c;
}

static int equal_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (ascii_lower((unsigned char)*a) != ascii_lower((unsigned char)*b)) return 0;
    return *a == *b;
}

int sb_ynode_number(sb_ynode n, const char *field, double *v, char *err, size_t errlen)
{
    if (!sb_ynode_present(n)) return sb_yerr(n, field, err, errlen, "missing required field");
    const char *s = sb_ynode_scalar(n);
    if (!s || sb_ynode_is_quoted(n) || *s == '\0')
        return sb_yerr(n, field, err, errlen, "expected a number, found %s", sb_ynode_kind(n));
    sb_num_status st = sb_parse_number(s, v);
    if (st == SB_NUM_OK) return SB_OK;
    /* letters other than an exponent: most likely a unit */
    if (st == SB_NUM_NOT_NUMBER && strspn(s, "0123456789+-.eE") != strlen(s))
        return sb_yerr(n, field, err, errlen,
                       "'%s' is not a number (the unit is in the key name; write the bare "
                       "number)",
                       s);
    return sb_yerr(n, field, err, errlen, "'%s' %s", s, sb_number_problem(st));
}

int sb_ynode_integer(sb_ynode n, const char *field, long lo, long hi, long *v, char *err,
                     size_t errlen)
{
    assert(lo <= hi && v);
    double x = 0;
    int rc = sb_ynode_number(n, field, &x, err, errlen);
    if (rc != SB_OK) return rc;
    if (x != floor(x))
        return sb_yerr(n, field, err, errlen, "'%s' is not an integer (allowed: [%ld, %ld])",
                       sb_ynode_scalar(n), lo, hi);
    /* 2^63 is the first double beyond a long (LONG_MAX itself rounds up to it). */
    if (x < (double)lo || x > (double)hi || x >= 9223372036854775808.0 ||
        x < -9223372036854775808.0)
        return sb_yerr(n, field, err, errlen, "%s is out of range (allowed: [%ld, %ld])",
                       sb_ynode_scalar(n), lo, hi);
    *v = (long)x;
    return SB_OK;
}

int sb_ynode_bool(sb_ynode n, const char *field, int *v, char *err, size_t errlen)
{
    if (!sb_ynode_present(n)) return sb_yerr(n, field, err, errlen, "missing required field");
    const char *s = sb_ynode_scalar(n);
    if (s && !sb_ynode_is_quoted(n)) {
        if (equal_nocase(s, "true") || equal_nocase(s, "yes")) {
            *v = 1;
            return SB_OK;
        }
        if (equal_nocase(s, "false") || equal_nocase(s, "no")) {
            *v = 0;
            return SB_OK;
        }
        if (*s)
            return sb_yerr(n, field, err, errlen,
                           "'%s' is not a boolean (allowed: true, false, yes, no)", s);
    }
    return sb_yerr(n, field, err, errlen,
                   "expected a boolean, found %s (allowed: true, false, yes, no)",
                   sb_ynode_kind(n));
}

int sb_ynode_string(sb_ynode n, const char *field, char *buf, size_t buflen, char *err,
                    size_t errlen)
{
    assert(buf && buflen > 0); /* the message below names buflen - 1 */
    if (!sb_ynode_present(n)) return sb_yerr(n, field, err, errlen, "missing required field");
    const char *s = sb_ynode_scalar(n);
    if (!s || (!sb_ynode_is_quoted(n) && (*s == '\0' || strcmp(s, "~") == 0)))
        return sb_yerr(n, field, err, errlen, "expected a string, found %s", sb_ynode_kind(n));
    size_t len = strlen(s);
    if (len >= buflen)
        return sb_yerr(n, field, err, errlen, "too long (allowed: at most %zu characters)",
                       buflen - 1);
    memcpy(buf, s, len + 1);
    return SB_OK;
}

int sb_ynode_enum(sb_ynode n, const char *field, const char *const *words, int *index, char *err,
                  size_t errlen)
{
    char list[512];
    sbi_yutil_list_words(list, sizeof list, words);
    if (!sb_ynode_present(n)) return sb_yerr(n, field, err, errlen, "missing required field");
    const char *s = sb_ynode_scalar(n);
    if (!s || *s == '\0')
        return sb_yerr(n, field, err, errlen, "expected one of the words %s, found %s", list,
                       sb_ynode_kind(n));
    for (int i = 0; words[i]; i++) {
        if (strcmp(words[i], s) == 0) {
            *index = i;
            return SB_OK;
        }
    }
    const char *near = sb_suggest(s, words);
    if (near)
        return sb_yerr(n, field, err, errlen,
                       "unknown value '%s': did you mean '%s'? (allowed: %s)", s, near, list);
    return sb_yerr(n, field, err, errlen, "unknown value '%s' (allowed: %s)", s, list);
}

/* Range text "[lo, hi]", ">= lo", "<= hi" or "any finite number". */
static void range_text(char *buf, size_t len, double lo, double hi)
{
    if (isfinite(lo) && isfinite(hi))
        snprintf(buf, len, "[%g, %g]", lo, hi);
    else if (isfinite(lo))
        snprintf(buf, len, ">= %g", lo);
    else if (isfinite(hi))
        snprintf(buf, len, "<= %g", hi);
    else
        snprintf(buf, len, "any finite number");
}

static int get_number(sb_ynode parent, const char *key, const char *ctx, double lo, double hi,
                      double *v, int optional, char *err, size_t errlen)
{
    char field[SB_FIELD_MAX];
    sbi_yutil_join_field(field, sizeof field, ctx, key);
    sb_ynode n = sb_ymap_get(parent, key);
    if (!sb_ynode_present(n)) {
        if (optional) return SB_OK;
        return sb_yerr(parent, field, err, errlen, "missing required field");
    }
    double x = 0.0;
    int rc = sb_ynode_number(n, field, &x, err, errlen);
    if (rc != SB_OK) return rc;
    if (!(x >= lo && x <= hi)) {
        char range[96];
        range_text(range, sizeof range, lo, hi);
        return sb_yerr(n, field, err, errlen, "%s is out of range (allowed: %s)",
                       sb_ynode_scalar(n), range);
    }
    *v = x;
    return SB_OK;
}

int sb_yget_number(sb_ynode parent, const char *key, const char *ctx, double lo, double hi,
                   double *v, char *err, size_t errlen)
{
    return get_number(parent, key, ctx, lo, hi, v, 0, err, errlen);
}

int sb_yget_number_opt(sb_ynode parent, const char *key, const char *ctx, double lo, double hi,
                       double *v, char *err, size_t errlen)
{
    return get_number(parent, key, ctx, lo, hi, v, 1, err, errlen);
}

int sb_yget_bool_opt(sb_ynode parent, const char *key, const char *ctx, int *v, char *err,
                     size_t errlen)
{
    char field[SB_FIELD_MAX];
    sbi_yutil_join_field(field, sizeof field, ctx, key);
    sb_ynode n = sb_ymap_get(parent, key);
    if (!sb_ynode_present(n)) return SB_OK;
    return sb_ynode_bool(n, field, v, err, errlen);
}

static int get_string(sb_ynode parent, const char *key, const char *ctx, char *buf, size_t buflen,
                      int optional, char *err, size_t errlen)
{
    char field[SB_FIELD_MAX];
    sbi_yutil_join_field(field, sizeof field, ctx, key);
    sb_ynode n = sb_ymap_get(parent, key);
    if (!sb_ynode_present(n)) {
        if (optional) return SB_OK;
        return sb_yerr(parent, field, err, errlen, "missing required field");
    }
    return sb_ynode_string(n, field, buf, buflen, err, errlen);
}

int sb_yget_string(sb_ynode parent, const char *key, const char *ctx, char *buf, size_t buflen,
                   char *err, size_t errlen)
{
    return get_string(parent, key, ctx, buf, buflen, 0, err, errlen);
}

int sb_yget_string_opt(sb_ynode parent, const char *key, const char *ctx, char *buf, size_t buflen,
                       char *err, size_t errlen)
{
    return get_string(parent, key, ctx, buf, buflen, 1, err, errlen);
}

int sb_yget_enum_opt(sb_ynode parent, const char *key, const char *ctx, const char *const *words,
                     int *index, char *err, size_t errlen)
{
    char field[SB_FIELD_MAX];
    sbi_yutil_join_field(field, sizeof field, ctx, key);
    sb_ynode n = sb_ymap_get(parent, key);
    if (!sb_ynode_present(n)) return SB_OK;
    return sb_ynode_enum(n, field, words, index, err, errlen);
}
