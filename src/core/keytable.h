/* keytable.h: table-driven parsing of a fixed-shape YAML mapping into a C struct (internal).
 * Depends on yamlutil.h. A table lists every key the mapping may hold: its dotted path below
 * the mapping, its type, the offset and size of its field in the target struct, a unit scale
 * (REAL), an allowed range in file units (REAL, INT, LONG), flags (required, open bounds), the
 * allowed words (ENUM) and a doc string. sb_keytable_apply() checks the mapping and stores
 * every key present; errors are the project's one-line located messages
 * "FILE:LINE:COL: error: FIELD: what is wrong (allowed: ...)" (FIELD = ctx.path):
 *   - a key the table (or its extra words) does not name: "unknown key 'X': did you mean 'Y'?
 *     (allowed: ...)", a duplicated key: "duplicated key 'X' (first given at line N; ...)";
 *   - a required key absent: "missing required field", located at the mapping;
 *   - a value of the wrong type ("expected a number, found a mapping", "'12mm' is not a
 *     number", "'nan' is not a finite number", "'1.5' is not an integer (allowed: [0, 10])",
 *     "'maybe' is not a boolean (allowed: true, false, yes, no)", "unknown value 'rign': did
 *     you mean 'ring'? (allowed: blunt, ring)", "too long (allowed: at most N characters)");
 *   - a number outside its range: "TEXT is out of range (allowed: RANGE)", TEXT as written
 *     in the file, RANGE as sb_key_range_text() gives it ("[0, 1]", "(0, 90)", "> 0",
 *     ">= 100", "any finite number").
 * A path with dots ("ring.chamfer_angle_deg") reads a key of a nested mapping ("ring"), which
 * must be a mapping when present and is checked for unknown keys in turn; keys are read in
 * table order, a level's own keys before its nested mappings (the first error reported is the
 * first in table order). Absent optional keys leave their field as it is: set the defaults in
 * the struct before applying the table. Re-entrant: no state outside the caller's arguments.
 *
 * Rows are best written with the SB_KEY_* macros below, which take the offset and size from
 * the struct type and member:
 *   static const sb_key method_keys[] = {
 *       SB_KEY_STRING("algorithm", sb_method, algorithm, SB_KEY_REQUIRED, "NLopt algorithm"),
 *       SB_KEY_INT("maxeval", sb_method, maxeval, 0, 1e8, 0, "evaluations per start"),
 *       SB_KEY_REAL("xtol_rel", sb_method, xtol_rel, 1.0, 0, 1, 0, "relative x tolerance"),
 *   };
 *   static const sb_keytable method_table = {method_keys, SB_NKEYS(method_keys), NULL};
 *   rc = sb_keytable_apply(node, &method_table, "method", &method, NULL, err, errlen); */
#ifndef SB_KEYTABLE_H
#define SB_KEYTABLE_H

#include <math.h>
#include <stddef.h>

#include "core/yamlutil.h"

typedef enum {
    SB_KEY_TYPE_REAL,   /* double; stored = file value * scale */
    SB_KEY_TYPE_INT,    /* int; an integral number within [lo, hi] */
    SB_KEY_TYPE_LONG,   /* long (or unsigned long with lo >= 0); integral within [lo, hi] */
    SB_KEY_TYPE_BOOL,   /* int 0/1: true/false/yes/no */
    SB_KEY_TYPE_ENUM,   /* int (or an enum of int size): the index of one of words */
    SB_KEY_TYPE_STRING, /* char[size]: any scalar but an empty plain one, shorter than size */
} sb_key_type;

/* sb_key.flags */
enum {
    SB_KEY_REQUIRED = 1u << 0, /* absent: "missing required field" */
    SB_KEY_LO_OPEN = 1u << 1,  /* the lower bound itself is not allowed: (lo, ... */
    SB_KEY_HI_OPEN = 1u << 2   /* the upper bound itself is not allowed: ..., hi) */
};

typedef struct sb_key {
    const char *path;         /* dotted path below the mapping: "maxeval", "scoop.radius_mm" */
    sb_key_type type;         /* SB_KEY_TYPE_* */
    size_t off;               /* offset of the field in the target struct */
    size_t size;              /* size of the field (STRING: the buffer, terminator included) */
    double scale;             /* REAL: SI (stored) value = file value * scale; 0 is taken as 1 */
    double lo, hi;            /* allowed range in file units; -INFINITY / INFINITY: no bound */
    unsigned flags;           /* SB_KEY_REQUIRED | SB_KEY_LO_OPEN | SB_KEY_HI_OPEN */
    const char *const *words; /* ENUM: the allowed words, NULL-terminated */
    const char *doc;          /* one-line description (for documentation and writers) */
} sb_key;

typedef struct sb_keytable {
    const sb_key *keys;
    size_t nkeys;
    /* Other keys the mapping itself may hold, which the caller reads (sub-sections of its own
     * shape, lists...): NULL-terminated, or NULL for none. They are allowed, not read. */
    const char *const *extra;
} sb_keytable;

#define SB_NKEYS(rows) (sizeof(rows) / sizeof((rows)[0]))
#define SB_KEY_FIELD_SIZE(T, member) sizeof(((T *)0)->member)

/* Row builders: T is the target struct type, member its field. */
#define SB_KEY_REAL(path, T, member, scale, lo, hi, flags, doc)                                    \
    {                                                                                              \
        (path), SB_KEY_TYPE_REAL, offsetof(T, member), SB_KEY_FIELD_SIZE(T, member), (scale),      \
            (lo), (hi), (flags), NULL, (doc)                                                       \
    }
#define SB_KEY_INT(path, T, member, lo, hi, flags, doc)                                            \
    {                                                                                              \
        (path), SB_KEY_TYPE_INT, offsetof(T, member), SB_KEY_FIELD_SIZE(T, member), 1.0, (lo),     \
            (hi), (flags), NULL, (doc)                                                             \
    }
#define SB_KEY_LONG(path, T, member, lo, hi, flags, doc)                                           \
    {                                                                                              \
        (path), SB_KEY_TYPE_LONG, offsetof(T, member), SB_KEY_FIELD_SIZE(T, member), 1.0, (lo),    \
            (hi), (flags), NULL, (doc)                                                             \
    }
#define SB_KEY_BOOL(path, T, member, flags, doc)                                                   \
    {                                                                                              \
        (path), SB_KEY_TYPE_BOOL, offsetof(T, member), SB_KEY_FIELD_SIZE(T, member), 1.0,          \
            -INFINITY, INFINITY, (flags), NULL, (doc)                                              \
    }
#define SB_KEY_ENUM(path, T, member, words, flags, doc)                                            \
    {                                                                                              \
        (path), SB_KEY_TYPE_ENUM, offsetof(T, member), SB_KEY_FIELD_SIZE(T, member), 1.0,          \
            -INFINITY, INFINITY, (flags), (words), (doc)                                           \
    }
#define SB_KEY_STRING(path, T, member, flags, doc)                                                 \
    {                                                                                              \
        (path), SB_KEY_TYPE_STRING, offsetof(T, member), SB_KEY_FIELD_SIZE(T, member), 1.0,        \
            -INFINITY, INFINITY, (flags), NULL, (doc)                                              \
    }

/* Checks map against the table and stores every key present into obj. ctx prefixes the field
 * names in messages ("method" gives "method.maxeval"; "" or NULL for the top level). present,
 * when not NULL, has t->nkeys entries: 1 for each key found in the file, 0 otherwise (also on
 * failure, for the keys read so far). map must be a mapping ("expected a section (a mapping of
 * keys), found ..." otherwise). A row whose field size does not fit its type is a programming
 * error, reported as "FIELD: internal error: ...". Returns SB_OK or SB_ERR_INPUT. */
int sb_keytable_apply(sb_ynode map, const sb_keytable *t, const char *ctx, void *obj,
                      unsigned char *present, char *err, size_t errlen);

/* The check every section of a file (its root, an optional section when present) makes
 * before its keys are read: SB_OK when node is a mapping, else SB_ERR_INPUT with "FIELD:
 * expected a section (a mapping of keys[: WHAT]), found KIND" located at node (what: the
 * keys it takes, or NULL). */
int sb_keytable_expect_map(sb_ynode node, const char *field, const char *what, char *err,
                           size_t errlen);

/* The value node of a dotted path below map (an absent node when any step is missing). */
sb_ynode sb_keytable_node(sb_ynode map, const char *path);

/* The row of a path, or NULL. */
const sb_key *sb_keytable_find(const sb_keytable *t, const char *path);

/* The allowed range of a numeric key as messages state it: "[lo, hi]", "(lo, hi]", "> lo",
 * ">= lo", "< hi", "<= hi" or "any finite number" (%g, file units). */
void sb_key_range_text(const sb_key *k, char *buf, size_t len);

#endif
