/* keytable.c: table-driven reading of fixed-shape YAML mappings and the check of a struct
 * against its table (see keytable.h; the values are keytable_value.c's, the writer
 * keytable_write.c's). Depends on yamlutil.h: the typed reads, the unknown-key check with its
 * suggestion and the located messages are yamlutil's, so every parser built on a table says
 * things the same way. */
#include "core/keytable.h"
#include "core/numloc.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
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

/* ctx.path, ctx alone when path is "", path alone when ctx is "" (cut to len). */
static void join(char *buf, size_t len, const char *ctx, const char *path)
{
    int has_ctx = ctx && *ctx;
    int n = snprintf(buf, len, "%s%s%s", has_ctx ? ctx : "", has_ctx && *path ? "." : "", path);
    if (n < 0 && len) buf[0] = '\0';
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

int sb_key_is_number(const sb_key *k)
{
    return k->type == SB_KEY_TYPE_REAL || k->type == SB_KEY_TYPE_INT || k->type == SB_KEY_TYPE_LONG;
}

static void key_range_text_in_c(const sb_key *k, char *buf, size_t len)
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
    size_t n = strlen(buf);
    if ((k->flags & SB_KEY_AUTO) && n < len) snprintf(buf + n, len - n, " or auto");
}

void sb_key_range_text(const sb_key *k, char *buf, size_t len)
{
    SBI_IN_C_NUMBERS_VOID(key_range_text_in_c(k, buf, len));
}

/* x (file units, as read) within the row's range. */
static int in_range(const sb_key *k, double x)
{
    if (k->flags & SB_KEY_LO_OPEN ? !(x > k->lo) : !(x >= k->lo)) return 0;
    if (k->flags & SB_KEY_HI_OPEN ? !(x < k->hi) : !(x <= k->hi)) return 0;
    return 1;
}

static double scale_of(const sb_key *k)
{
    return k->scale != 0.0 ? k->scale : 1.0;
}

/* The stored (SI) value x within the row's range in SI: finite, against lo * scale and
 * hi * scale (the products a file's bounds give, so a value read from a file and one set in
 * code meet the same test). */
static int in_range_si(const sb_key *k, double x)
{
    if (!isfinite(x)) return 0;
    double sc = scale_of(k), lo = k->lo * sc, hi = k->hi * sc;
    if (k->flags & SB_KEY_LO_OPEN ? !(x > lo) : !(x >= lo)) return 0;
    if (k->flags & SB_KEY_HI_OPEN ? !(x < hi) : !(x <= hi)) return 0;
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
    case SB_KEY_TYPE_SECTION:
        return sizeof(int);
    case SB_KEY_TYPE_LONG:
        return sizeof(long);
    case SB_KEY_TYPE_STRING:
        return 0; /* any buffer of at least one byte */
    case SB_KEY_TYPE_COMMENT:
        break;
    }
    return (size_t)-1;
}

/* A REAL value: a number (or auto), stored in SI; ranges: check it in its range here. */
static int read_real(sb_ynode val, const sb_key *k, const char *field, void *at, int ranges,
                     char *err, size_t errlen)
{
    char range[96];
    double x = 0;
    const char *text = sb_ynode_scalar(val);
    if ((k->flags & SB_KEY_AUTO) && text && strcmp(text, "auto") == 0) {
        x = SB_KEY_AUTO_VALUE;
        memcpy(at, &x, sizeof x);
        return SB_OK;
    }
    int rc = sb_ynode_number(val, field, &x, err, errlen);
    if (rc != SB_OK && (k->flags & SB_KEY_AUTO) && sb_ynode_present(val)) {
        sb_key_range_text(k, range, sizeof range);
        return sb_yerr(val, field, err, errlen, "expected a number or the word auto (allowed: %s)",
                       range);
    }
    if (rc != SB_OK) return rc;
    double si = x * scale_of(k);
    /* a number that would read back as auto (-1000 mm for -1 m) is no number of the range */
    int bad = (k->flags & SB_KEY_AUTO) && si == SB_KEY_AUTO_VALUE;
    if (!bad && (k->flags & SB_KEY_ZERO_UNSET) && x == 0.0) {
        sb_key_range_text(k, range, sizeof range);
        return sb_yerr(val, field, err, errlen,
                       "0 is not allowed; leave the key out to leave it unset (allowed: %s)",
                       range);
    }
    if (bad || (ranges && !in_range(k, x))) {
        sb_key_range_text(k, range, sizeof range);
        return sb_yerr(val, field, err, errlen, "%s is out of range (allowed: %s)", text, range);
    }
    memcpy(at, &si, sizeof si);
    return SB_OK;
}

static int read_key(sb_ynode val, const sb_key *k, const char *field, void *obj, int ranges,
                    char *err, size_t errlen)
{
    if (k->type == SB_KEY_TYPE_COMMENT) {
        char text[SB_KEY_COMMENT_MAX];
        return sb_ynode_string(val, field, text, sizeof text, err, errlen);
    }
    size_t want = type_size(k);
    if (want == (size_t)-1 || (want && k->size != want) || k->size == 0 ||
        (k->type == SB_KEY_TYPE_ENUM && !k->words))
        return sb_yerr(val, field, err, errlen,
                       "internal error: table row of type %d with a field of %zu bytes",
                       (int)k->type, k->size);
    void *at = (char *)obj + k->off;
    int rc, b = 0, idx = 0;
    long l = 0, lo, hi;
    switch (k->type) {
    case SB_KEY_TYPE_REAL:
        return read_real(val, k, field, at, ranges, err, errlen);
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
    case SB_KEY_TYPE_SECTION:
    case SB_KEY_TYPE_COMMENT:
        break; /* a mapping, read as a level; a comment, read above */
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

/* What one reading of a table keeps (sb_keytable_apply, sb_keytable_read). */
typedef struct reader {
    const sb_keytable *t;
    const char *ctx;
    void *obj;
    unsigned char *present; /* or NULL */
    sb_ynode *at;           /* or NULL */
    int ranges;             /* check the REAL keys' ranges as they are read */
    char *err;
    size_t errlen;
} reader;

static void mark(const reader *r, size_t i, sb_ynode val)
{
    if (r->present) r->present[i] = 1;
    if (r->at) r->at[i] = val;
}

/* The length of the nested mapping row k names below a level (rest: its path below it), 0
 * when the row is a key of the level itself. */
static size_t child_len(const sb_key *k, const char *rest)
{
    const char *dot = strchr(rest, '.');
    if (dot) return (size_t)(dot - rest);
    return k->type == SB_KEY_TYPE_SECTION ? strlen(rest) : 0;
}

/* The SECTION row of path sub, or the row count when it has none. */
static size_t section_row(const sb_keytable *t, const char *sub)
{
    for (size_t i = 0; i < t->nkeys; i++)
        if (t->keys[i].type == SB_KEY_TYPE_SECTION && strcmp(t->keys[i].path, sub) == 0) return i;
    return t->nkeys;
}

static int read_level(const reader *r, sb_ynode map, const char *prefix);

/* The nested mapping sub (a path below the table's top) of map, its name there leaf. */
static int read_nested(const reader *r, sb_ynode map, const char *sub, const char *leaf,
                       size_t first)
{
    const sb_keytable *t = r->t;
    char field[KT_FIELD_MAX];
    size_t s = section_row(t, sub);
    sb_ynode subnode = sb_ymap_get(map, leaf);
    if (!sb_ynode_present(subnode)) {
        join(field, sizeof field, r->ctx, sub);
        if (s < t->nkeys) /* a section of its own row: required or not */
            return (t->keys[s].flags & SB_KEY_REQUIRED)
                       ? sb_yerr(map, field, r->err, r->errlen, "missing required section")
                       : SB_OK;
        /* a mapping implied by its keys: its required keys are missing */
        for (size_t j = first; j < t->nkeys; j++) {
            const char *r3;
            if ((t->keys[j].flags & SB_KEY_REQUIRED) && below(t->keys[j].path, sub, &r3)) {
                join(field, sizeof field, r->ctx, t->keys[j].path);
                return sb_yerr(map, field, r->err, r->errlen, "missing required field");
            }
        }
        return SB_OK;
    }
    if (s < t->nkeys) {
        const sb_key *k = &t->keys[s];
        if ((k->flags & SB_KEY_SWITCH) && k->size == sizeof(int)) {
            int on = 1;
            memcpy((char *)r->obj + k->off, &on, sizeof on);
        }
        mark(r, s, subnode);
    }
    return read_level(r, subnode, sub);
}

/* Reads the rows below section prefix from map (the mapping at that section). */
static int read_level(const reader *r, sb_ynode map, const char *prefix)
{
    const sb_keytable *t = r->t;
    char field[KT_FIELD_MAX];
    join(field, sizeof field, r->ctx, prefix);
    int st = sb_keytable_expect_map(map, *field ? field : "document", NULL, r->err, r->errlen);
    if (st) return st;

    /* the words this level allows: its keys and nested mappings, then its comments and the
     * caller's extras (the free words, last in the messages' lists) */
    static const char *const none[] = {NULL};
    const char *words[KT_MAX_WORDS];
    char store[KT_MAX_WORDS][KT_WORD_MAX];
    size_t n = 0;
    for (int comments = 0; comments < 2; comments++) {
        for (size_t i = 0; i < t->nkeys; i++) {
            const char *rest;
            if ((t->keys[i].type == SB_KEY_TYPE_COMMENT) == comments &&
                below(t->keys[i].path, prefix, &rest))
                add_word(words, store, &n, rest);
        }
    }
    if (prefix[0] == '\0')
        for (const char *const *e = t->extra ? t->extra : none; *e; e++)
            add_word(words, store, &n, *e);
    words[n] = NULL;
    int rc = sb_ymap_check_keys(map, words, field, r->err, r->errlen);
    if (rc != SB_OK) return rc;

    /* this level's own keys, in table order */
    for (size_t i = 0; i < t->nkeys; i++) {
        const sb_key *k = &t->keys[i];
        const char *rest;
        if (!below(k->path, prefix, &rest) || child_len(k, rest)) continue;
        join(field, sizeof field, r->ctx, k->path);
        sb_ynode val = sb_ymap_get(map, rest);
        if (!sb_ynode_present(val)) {
            if (k->flags & SB_KEY_REQUIRED)
                return sb_yerr(map, field, r->err, r->errlen, "missing required field");
            continue;
        }
        rc = read_key(val, k, field, r->obj, r->ranges, r->err, r->errlen);
        if (rc != SB_OK) return rc;
        mark(r, i, val);
    }

    /* then its nested mappings, in the order the table first names them */
    for (size_t i = 0; i < t->nkeys; i++) {
        const char *rest;
        if (!below(t->keys[i].path, prefix, &rest)) continue;
        size_t k = child_len(&t->keys[i], rest), plen = strlen(prefix);
        if (k == 0) continue;
        int seen = 0;
        for (size_t j = 0; j < i && !seen; j++) {
            const char *r2;
            seen = below(t->keys[j].path, prefix, &r2) && child_len(&t->keys[j], r2) == k &&
                   strncmp(r2, rest, k) == 0;
        }
        if (seen) continue;
        char sub[KT_FIELD_MAX], leaf[KT_FIELD_MAX];
        if (plen + 1 + k >= sizeof sub) continue;
        snprintf(sub, sizeof sub, "%s%s%.*s", prefix, plen ? "." : "", (int)k, rest);
        snprintf(leaf, sizeof leaf, "%.*s", (int)k, rest);
        rc = read_nested(r, map, sub, leaf, i);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}

int sb_keytable_apply(sb_ynode map, const sb_keytable *t, const char *ctx, void *obj,
                      unsigned char *present, char *err, size_t errlen)
{
    if (present) memset(present, 0, t->nkeys);
    reader r = {t, ctx ? ctx : "", obj, present, NULL, 1, err, errlen};
    return read_level(&r, map, "");
}

int sb_keytable_read(sb_ynode map, const sb_keytable *t, const char *ctx, void *obj, sb_ynode *at,
                     char *err, size_t errlen)
{
    for (size_t i = 0; i < t->nkeys; i++)
        at[i] = (sb_ynode){map.doc, 0};
    reader r = {t, ctx ? ctx : "", obj, NULL, at, 0, err, errlen};
    return read_level(&r, map, "");
}

/* ---- checking a struct ---- */

static int switch_on(const sb_key *k, const void *obj)
{
    int v;
    memcpy(&v, (const char *)obj + k->off, sizeof v);
    return v != 0;
}

int sb_keytable_active(const sb_keytable *t, const void *obj, size_t i)
{
    for (size_t j = 0; j < t->nkeys; j++) {
        const sb_key *s = &t->keys[j];
        const char *rest;
        if (s->type == SB_KEY_TYPE_SECTION && (s->flags & SB_KEY_SWITCH) &&
            below(t->keys[i].path, s->path, &rest) && !switch_on(s, obj))
            return 0;
    }
    return 1;
}

/* A numeric row's stored value as a double (SI for REAL). */
static double stored_number(const sb_key *k, const void *obj)
{
    const char *at = (const char *)obj + k->off;
    if (k->type == SB_KEY_TYPE_REAL) {
        double x;
        memcpy(&x, at, sizeof x);
        return x;
    }
    if (k->type == SB_KEY_TYPE_INT) {
        int i;
        memcpy(&i, at, sizeof i);
        return (double)i;
    }
    long l;
    memcpy(&l, at, sizeof l);
    return (double)l;
}

static int vfail(const sb_keycheck *c, const sb_ynode *node, const char *path, char *err,
                 size_t errlen, const char *fmt, va_list ap)
{
    char field[KT_FIELD_MAX], msg[1024];
    join(field, sizeof field, c->ctx, path);
    sbi_numloc l;
    sbi_numloc_enter(&l);
    vsnprintf(msg, sizeof msg, fmt, ap);
    sbi_numloc_leave(&l);
    if (node && sb_ynode_present(*node)) return sb_yerr(*node, field, err, errlen, "%s", msg);
    if (err && errlen)
        snprintf(err, errlen, "%s: error: %s: %s", c->where ? c->where : "", field, msg);
    return SB_ERR_INPUT;
}

int sb_keytable_fail(const sb_keytable *t, const sb_keycheck *c, const char *path, char *err,
                     size_t errlen, const char *fmt, ...)
{
    const sb_key *k = c->at ? sb_keytable_find(t, path) : NULL;
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(c, k ? &c->at[k - t->keys] : NULL, path, err, errlen, fmt, ap);
    va_end(ap);
    return rc;
}

static int fail_at(const sb_keycheck *c, const sb_ynode *node, const char *path, char *err,
                   size_t errlen, const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static int fail_at(const sb_keycheck *c, const sb_ynode *node, const char *path, char *err,
                   size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(c, node, path, err, errlen, fmt, ap);
    va_end(ap);
    return rc;
}

/* Row k (index i) in its range. */
static int check_range(const sb_key *k, size_t i, const void *obj, const sb_keycheck *c, char *err,
                       size_t errlen)
{
    double x = stored_number(k, obj);
    if ((k->flags & SB_KEY_ZERO_UNSET) && x == 0.0) return SB_OK;
    if ((k->flags & SB_KEY_AUTO) && k->type == SB_KEY_TYPE_REAL && x == SB_KEY_AUTO_VALUE)
        return SB_OK;
    if (in_range_si(k, x)) return SB_OK;
    char range[96];
    sb_key_range_text(k, range, sizeof range);
    const sb_ynode *node = c->at ? &c->at[i] : NULL;
    if (node && sb_ynode_present(*node) && sb_ynode_scalar(*node))
        return fail_at(c, node, k->path, err, errlen, "%s is out of range (allowed: %s)",
                       sb_ynode_scalar(*node), range);
    if (!isfinite(x))
        return fail_at(c, NULL, k->path, err, errlen, "not a finite number (allowed: %s)", range);
    return fail_at(c, NULL, k->path, err, errlen, "%g is out of range (allowed: %s)",
                   x / scale_of(k), range);
}

int sb_keytable_check(const sb_keytable *t, const void *obj, const sb_keycheck *c, char *err,
                      size_t errlen)
{
    /* rows below a SWITCH section follow it: one that is off hides the rows up to the next
     * row outside it */
    const char *off = NULL;
    for (size_t i = 0; i < t->nkeys; i++) {
        const sb_key *k = &t->keys[i];
        const char *rest;
        if (off && below(k->path, off, &rest)) continue;
        off = NULL;
        if (k->type == SB_KEY_TYPE_SECTION) {
            if ((k->flags & SB_KEY_SWITCH) && !switch_on(k, obj)) off = k->path;
            continue;
        }
        int rc = sb_key_is_number(k) ? check_range(k, i, obj, c, err, errlen) : SB_OK;
        if (rc == SB_OK && c->after) rc = c->after(t, i, obj, c, err, errlen);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}
