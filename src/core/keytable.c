/* keytable.c: table-driven parsing of fixed-shape YAML mappings (see keytable.h). Depends on
 * yamlutil.h: the typed reads, the unknown-key check with its suggestion and the located
 * messages are yamlutil's, so every parser built on a table says things the same way. */
#include "core/keytable.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Longest dotted field name built for a message, and longest section path. */
#define KT_FIELD_MAX 256
/* Most words (keys and nested mappings) one level of a table may allow, and their longest. */
#define KT_MAX_WORDS 96
#define KT_WORD_MAX 64

/* ---- paths ---- */

/* 1 when path lies below the section prefix ("" for the top level); *rest is the part after
 * it ("a.b" below "" is "a.b", below "a" is "b"). */
static int below(const char *path, const char *prefix, const char **rest)
{
    size_t n = strlen(prefix);
    if (n == 0) {
        *rest = path;
        return 1;
    }
    if (strncmp(path, prefix, n) != 0 || path[n] != '.') return 0;
    *rest = path + n + 1;
    return 1;
}

/* Length of the first component of a dotted path. */
static size_t head_len(const char *path)
{
    const char *dot = strchr(path, '.');
    return dot ? (size_t)(dot - path) : strlen(path);
}

/* ctx.path, ctx alone when path is "", path alone when ctx is "". */
static void join(char *buf, size_t len, const char *ctx, const char *path)
{
    if (ctx && *ctx && !*path)
        snprintf(buf, len, "%s", ctx);
    else if (ctx && *ctx)
        snprintf(buf, len, "%s.%s", ctx, path);
    else
        snprintf(buf, len, "%s", path);
}

sb_ynode sb_keytable_node(sb_ynode map, const char *path)
{
    char part[KT_FIELD_MAX];
    sb_ynode n = map;
    while (*path) {
        size_t k = head_len(path);
        if (k >= sizeof part || !sb_ynode_is_map(n)) return (sb_ynode){map.doc, 0};
        memcpy(part, path, k);
        part[k] = '\0';
        n = sb_ymap_get(n, part);
        path += k;
        if (*path == '.') path++;
    }
    return n;
}

const sb_key *sb_keytable_find(const sb_keytable *t, const char *path)
{
    for (size_t i = 0; i < t->nkeys; i++)
        if (strcmp(t->keys[i].path, path) == 0) return &t->keys[i];
    return NULL;
}

/* ---- ranges ---- */

void sb_key_range_text(const sb_key *k, char *buf, size_t len)
{
    int has_lo = isfinite(k->lo), has_hi = isfinite(k->hi);
    int lo_open = (k->flags & SB_KEY_LO_OPEN) != 0, hi_open = (k->flags & SB_KEY_HI_OPEN) != 0;
    if (has_lo && has_hi)
        snprintf(buf, len, "%c%g, %g%c", lo_open ? '(' : '[', k->lo, k->hi, hi_open ? ')' : ']');
    else if (has_lo)
        snprintf(buf, len, "%s %g", lo_open ? ">" : ">=", k->lo);
    else if (has_hi)
        snprintf(buf, len, "%s %g", hi_open ? "<" : "<=", k->hi);
    else
        snprintf(buf, len, "any finite number");
}

static int in_range(const sb_key *k, double x)
{
    if (k->flags & SB_KEY_LO_OPEN ? !(x > k->lo) : !(x >= k->lo)) return 0;
    if (k->flags & SB_KEY_HI_OPEN ? !(x < k->hi) : !(x <= k->hi)) return 0;
    return 1;
}

/* The integer bounds of an INT or LONG row (open bounds move to the next integer inside). */
static void integer_bounds(const sb_key *k, long *lo, long *hi)
{
    long tmin = k->type == SB_KEY_TYPE_INT ? (long)INT_MIN : LONG_MIN;
    long tmax = k->type == SB_KEY_TYPE_INT ? (long)INT_MAX : LONG_MAX;
    *lo = tmin;
    *hi = tmax;
    if (isfinite(k->lo) && k->lo > (double)tmin) {
        double l = (k->flags & SB_KEY_LO_OPEN) ? floor(k->lo) + 1.0 : ceil(k->lo);
        *lo = l >= (double)tmax ? tmax : (long)l;
    }
    if (isfinite(k->hi) && k->hi < (double)tmax) {
        double h = (k->flags & SB_KEY_HI_OPEN) ? ceil(k->hi) - 1.0 : floor(k->hi);
        *hi = h <= (double)tmin ? tmin : (long)h;
    }
}

/* ---- one key ---- */

static size_t type_size(const sb_key *k)
{
    switch (k->type) {
    case SB_KEY_TYPE_REAL:
        return sizeof(double);
    case SB_KEY_TYPE_INT:
    case SB_KEY_TYPE_BOOL:
    case SB_KEY_TYPE_ENUM:
        return sizeof(int);
    case SB_KEY_TYPE_LONG:
        return sizeof(long);
    case SB_KEY_TYPE_STRING:
        return 0; /* any buffer of at least one byte */
    }
    return (size_t)-1;
}

static int read_key(sb_ynode val, const sb_key *k, const char *field, void *obj, char *err,
                    size_t errlen)
{
    size_t want = type_size(k);
    if (want == (size_t)-1 || (want && k->size != want) || k->size == 0 ||
        (k->type == SB_KEY_TYPE_ENUM && !k->words))
        return sb_yerr(val, field, err, errlen,
                       "internal error: table row of type %d with a field of %zu bytes",
                       (int)k->type, k->size);
    void *at = (char *)obj + k->off;
    int rc, b = 0, idx = 0;
    double x = 0;
    long l = 0, lo, hi;
    switch (k->type) {
    case SB_KEY_TYPE_REAL:
        rc = sb_ynode_number(val, field, &x, err, errlen);
        if (rc != SB_OK) return rc;
        if (!in_range(k, x)) {
            char range[96];
            sb_key_range_text(k, range, sizeof range);
            return sb_yerr(val, field, err, errlen, "%s is out of range (allowed: %s)",
                           sb_ynode_scalar(val), range);
        }
        x *= k->scale != 0.0 ? k->scale : 1.0;
        memcpy(at, &x, sizeof x);
        return SB_OK;
    case SB_KEY_TYPE_INT:
    case SB_KEY_TYPE_LONG:
        integer_bounds(k, &lo, &hi);
        rc = sb_ynode_integer(val, field, lo, hi, &l, err, errlen);
        if (rc != SB_OK) return rc;
        if (k->type == SB_KEY_TYPE_INT) {
            int i = (int)l;
            memcpy(at, &i, sizeof i);
        } else {
            memcpy(at, &l, sizeof l);
        }
        return SB_OK;
    case SB_KEY_TYPE_BOOL:
        rc = sb_ynode_bool(val, field, &b, err, errlen);
        if (rc == SB_OK) memcpy(at, &b, sizeof b);
        return rc;
    case SB_KEY_TYPE_ENUM:
        rc = sb_ynode_enum(val, field, k->words, &idx, err, errlen);
        if (rc == SB_OK) memcpy(at, &idx, sizeof idx);
        return rc;
    case SB_KEY_TYPE_STRING:
        return sb_ynode_string(val, field, (char *)at, k->size, err, errlen);
    }
    return sb_yerr(val, field, err, errlen, "internal error: unknown key type %d", (int)k->type);
}

/* ---- one level ---- */

/* Adds the first component of rest to words (once). */
static void add_word(const char **words, char store[][KT_WORD_MAX], size_t *n, const char *rest)
{
    size_t k = head_len(rest);
    if (*n + 1 >= KT_MAX_WORDS || k >= KT_WORD_MAX) return;
    for (size_t i = 0; i < *n; i++)
        if (strlen(words[i]) == k && strncmp(words[i], rest, k) == 0) return;
    memcpy(store[*n], rest, k);
    store[*n][k] = '\0';
    words[*n] = store[*n];
    (*n)++;
}

int sb_keytable_expect_map(sb_ynode node, const char *field, const char *what, char *err,
                           size_t errlen)
{
    if (sb_ynode_is_map(node)) return SB_OK;
    return sb_yerr(node, field, err, errlen, "expected a section (a mapping of keys%s%s), found %s",
                   what ? ": " : "", what ? what : "", sb_ynode_kind(node));
}

/* Applies the rows below section prefix to map (the mapping at that section). */
static int apply_level(sb_ynode map, const sb_keytable *t, const char *ctx, const char *prefix,
                       void *obj, unsigned char *present, char *err, size_t errlen)
{
    char field[KT_FIELD_MAX];
    join(field, sizeof field, ctx, prefix);
    int st = sb_keytable_expect_map(map, *field ? field : "document", NULL, err, errlen);
    if (st) return st;

    /* the words this level allows: its keys and nested mappings, then the caller's extras */
    static const char *const none[] = {NULL};
    const char *words[KT_MAX_WORDS];
    char store[KT_MAX_WORDS][KT_WORD_MAX];
    size_t n = 0;
    for (size_t i = 0; i < t->nkeys; i++) {
        const char *rest;
        if (below(t->keys[i].path, prefix, &rest)) add_word(words, store, &n, rest);
    }
    if (prefix[0] == '\0')
        for (const char *const *e = t->extra ? t->extra : none; *e; e++)
            add_word(words, store, &n, *e);
    words[n] = NULL;
    int rc = sb_ymap_check_keys(map, words, field, err, errlen);
    if (rc != SB_OK) return rc;

    /* this level's own keys, in table order */
    for (size_t i = 0; i < t->nkeys; i++) {
        const sb_key *k = &t->keys[i];
        const char *rest;
        if (!below(k->path, prefix, &rest) || strchr(rest, '.')) continue;
        join(field, sizeof field, ctx, k->path);
        sb_ynode val = sb_ymap_get(map, rest);
        if (!sb_ynode_present(val)) {
            if (k->flags & SB_KEY_REQUIRED)
                return sb_yerr(map, field, err, errlen, "missing required field");
            continue;
        }
        rc = read_key(val, k, field, obj, err, errlen);
        if (rc != SB_OK) return rc;
        if (present) present[i] = 1;
    }

    /* then its nested mappings, in the order the table first names them */
    for (size_t i = 0; i < t->nkeys; i++) {
        const char *rest;
        if (!below(t->keys[i].path, prefix, &rest) || !strchr(rest, '.')) continue;
        size_t k = head_len(rest), plen = strlen(prefix);
        int seen = 0;
        for (size_t j = 0; j < i && !seen; j++) {
            const char *r2;
            seen = below(t->keys[j].path, prefix, &r2) && strchr(r2, '.') && head_len(r2) == k &&
                   strncmp(r2, rest, k) == 0;
        }
        if (seen) continue;
        char sub[KT_FIELD_MAX];
        if (plen + 1 + k >= sizeof sub) continue;
        snprintf(sub, sizeof sub, "%s%s%.*s", prefix, plen ? "." : "", (int)k, rest);
        char leaf[KT_FIELD_MAX];
        snprintf(leaf, sizeof leaf, "%.*s", (int)k, rest);
        sb_ynode subnode = sb_ymap_get(map, leaf);
        if (!sb_ynode_present(subnode)) {
            /* an absent nested mapping: its required keys are missing */
            for (size_t j = i; j < t->nkeys; j++) {
                const char *r3;
                if ((t->keys[j].flags & SB_KEY_REQUIRED) && below(t->keys[j].path, sub, &r3)) {
                    join(field, sizeof field, ctx, t->keys[j].path);
                    return sb_yerr(map, field, err, errlen, "missing required field");
                }
            }
            continue;
        }
        rc = apply_level(subnode, t, ctx, sub, obj, present, err, errlen);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}

int sb_keytable_apply(sb_ynode map, const sb_keytable *t, const char *ctx, void *obj,
                      unsigned char *present, char *err, size_t errlen)
{
    if (present) memset(present, 0, t->nkeys);
    return apply_level(map, t, ctx ? ctx : "", "", obj, present, err, errlen);
}
