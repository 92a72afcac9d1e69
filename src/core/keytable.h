/* keytable.h: table-driven reading, checking, writing and editing of a fixed-shape YAML mapping
 * and the C struct it fills (internal): the one engine of every input file (design, objective,
 * campaign, discard and uncertainty files). Depends on yamlutil.h.
 *
 * A table lists every key the mapping may hold: its dotted path below the mapping, its type,
 * the offset and size of its field in the target struct, a unit scale (REAL: stored SI value =
 * file value * scale), an allowed range in file units (REAL, INT, LONG), a default (file
 * units), flags (required, open bounds, `auto`, 0 = unset), the allowed words (ENUM) and a doc
 * string. Optional SECTION rows describe the nested mappings themselves (required, a flag
 * field they switch on, their doc); a nested mapping without one is implied by its keys.
 *
 * Reading. sb_keytable_apply() checks the mapping and stores every key present; errors are the
 * project's one-line located messages "FILE:LINE:COL: error: FIELD: what is wrong (allowed:
 * ...)" (FIELD = ctx.path):
 *   - a key the table (or its extra words) does not name: "unknown key 'X': did you mean 'Y'?
 *     (allowed: ...)", a duplicated key: "duplicated key 'X' (first given at line N; ...)";
 *   - a required key absent: "missing required field", located at the mapping; a required
 *     SECTION absent: "missing required section";
 *   - a value of the wrong type ("expected a number, found a mapping", "'12mm' is not a
 *     number", "'nan' is not a finite number", "'1.5' is not an integer (allowed: [0, 10])",
 *     "'maybe' is not a boolean (allowed: true, false, yes, no)", "unknown value 'rign': did
 *     you mean 'ring'? (allowed: blunt, ring)", "too long (allowed: at most N characters)",
 *     "expected a number or the word auto (allowed: [0, 100] or auto)");
 *   - a number outside its range: "TEXT is out of range (allowed: RANGE)", TEXT as written
 *     in the file, RANGE as sb_key_range_text() gives it ("[0, 1]", "(0, 90)", "> 0",
 *     ">= 100", "any finite number", "[0, 100] or auto"); 0 in a ZERO_UNSET key: "0 is not
 *     allowed; leave the key out to leave it unset (allowed: RANGE)".
 * A path with dots ("ring.chamfer_angle_deg") reads a key of a nested mapping ("ring"), which
 * must be a mapping when present and is checked for unknown keys in turn; keys are read in
 * table order, a level's own keys before its nested mappings (the first error reported is the
 * first in table order). Absent optional keys leave their field as it is: set the defaults in
 * the struct before applying the table (sb_keytable_defaults sets the rows' own).
 *
 * Reading, then checking. A file whose keys have relations between them (a design: r_p < r_s
 * < R_b) is read with sb_keytable_read(), which is sb_keytable_apply() without the ranges of
 * the REAL keys (integers are still read within theirs), keeping each value's node; then
 * sb_keytable_check() checks the stored values in table order, each REAL key in its range (in
 * SI: the stored value against lo * scale, hi * scale) with a caller's hook after each row for
 * the relations that row completes, at the key's FILE:LINE:COL when it came from the file and
 * as "WHERE: error: FIELD: ..." when it did not. The same check serves a struct built or
 * changed in code (no nodes), so a file and a program meet one table of ranges.
 *
 * Writing and editing: defaults (sb_keytable_defaults), a row's value as a number or as the
 * text a file holds (get/set, with the exact shortest number text that reads back bit for
 * bit: sb_key_format_exact, sb_key_file_value) in keytable_value.c, and the whole struct as a
 * commented YAML mapping (sb_keytable_write) in keytable_write.c.
 * Re-entrant: no state outside the caller's arguments.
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
#include <stdio.h>

#include "core/yamlutil.h"

typedef enum {
    SB_KEY_TYPE_REAL,    /* double; stored = file value * scale */
    SB_KEY_TYPE_INT,     /* int; an integral number within [lo, hi] */
    SB_KEY_TYPE_LONG,    /* long (or unsigned long with lo >= 0); integral within [lo, hi] */
    SB_KEY_TYPE_BOOL,    /* int 0/1: true/false/yes/no */
    SB_KEY_TYPE_ENUM,    /* int (or an enum of int size): the index of one of words */
    SB_KEY_TYPE_STRING,  /* char[size]: any scalar but an empty plain one, shorter than size */
    SB_KEY_TYPE_SECTION, /* a nested mapping (no value); see SB_KEY_SECTION */
    SB_KEY_TYPE_COMMENT  /* a free comment ("description"): a string, checked, not stored */
} sb_key_type;

/* sb_key.flags */
enum {
    SB_KEY_REQUIRED = 1u << 0,   /* absent: "missing required field" (SECTION: "... section") */
    SB_KEY_LO_OPEN = 1u << 1,    /* the lower bound itself is not allowed: (lo, ... */
    SB_KEY_HI_OPEN = 1u << 2,    /* the upper bound itself is not allowed: ..., hi) */
    SB_KEY_AUTO = 1u << 3,       /* REAL: also takes the word `auto`, stored as SB_KEY_AUTO_VALUE
                                    (written back as auto; a number that would store it is out
                                    of range) */
    SB_KEY_ZERO_UNSET = 1u << 4, /* REAL: 0 in the struct means "not set": refused in a file,
                                    never written, not range-checked */
    SB_KEY_SWITCH = 1u << 5,     /* SECTION: its field (an int) is set to 1 when the mapping is
                                    present, and the rows below it are active only while it is
                                    nonzero (not checked, not written: "# PATH: none (DOC)") */
    SB_KEY_OWNER = 1u << 16      /* this bit and those above: the table owner's own marks, which
                                    the engine ignores */
};

/* The value an SB_KEY_AUTO key holds for the word `auto` (SI, never a value of its range). */
#define SB_KEY_AUTO_VALUE (-1.0)

typedef struct sb_key {
    const char *path;         /* dotted path below the mapping: "maxeval", "scoop.radius_mm" */
    sb_key_type type;         /* SB_KEY_TYPE_* */
    size_t off;               /* offset of the field in the target struct (SWITCH: its flag) */
    size_t size;              /* size of the field (STRING: the buffer, terminator included) */
    double scale;             /* REAL: SI (stored) value = file value * scale; 0 is taken as 1 */
    double lo, hi;            /* allowed range in file units; -INFINITY / INFINITY: no bound */
    unsigned flags;           /* SB_KEY_* flags above */
    const char *const *words; /* ENUM: the allowed words, NULL-terminated */
    const char *doc;          /* one-line description (for documentation and writers) */
    double def;               /* default in file units (ENUM: a word index; BOOL: 0 or 1; an
                                 AUTO key: SB_KEY_AUTO_VALUE for auto): sb_keytable_defaults */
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

/* Row builders: T is the target struct type, M its field; the _D forms take a default DF. */
#define SB_KEY_ROW(P, TY, T, M, SC, LO, HI, FL, W, DOC, DF)                                        \
    {                                                                                              \
        .path = (P), .type = (TY), .off = offsetof(T, M), .size = SB_KEY_FIELD_SIZE(T, M),         \
        .scale = (SC), .lo = (LO), .hi = (HI), .flags = (FL), .words = (W), .doc = (DOC),          \
        .def = (DF)                                                                                \
    }
#define SB_KEY_REAL(P, T, M, SC, LO, HI, FL, DOC)                                                  \
    SB_KEY_ROW(P, SB_KEY_TYPE_REAL, T, M, SC, LO, HI, FL, NULL, DOC, 0)
#define SB_KEY_INT(P, T, M, LO, HI, FL, DOC)                                                       \
    SB_KEY_ROW(P, SB_KEY_TYPE_INT, T, M, 1.0, LO, HI, FL, NULL, DOC, 0)
#define SB_KEY_LONG(P, T, M, LO, HI, FL, DOC)                                                      \
    SB_KEY_ROW(P, SB_KEY_TYPE_LONG, T, M, 1.0, LO, HI, FL, NULL, DOC, 0)
#define SB_KEY_BOOL(P, T, M, FL, DOC)                                                              \
    SB_KEY_ROW(P, SB_KEY_TYPE_BOOL, T, M, 1.0, -INFINITY, INFINITY, FL, NULL, DOC, 0)
#define SB_KEY_ENUM(P, T, M, W, FL, DOC)                                                           \
    SB_KEY_ROW(P, SB_KEY_TYPE_ENUM, T, M, 1.0, -INFINITY, INFINITY, FL, W, DOC, 0)
#define SB_KEY_STRING(P, T, M, FL, DOC)                                                            \
    SB_KEY_ROW(P, SB_KEY_TYPE_STRING, T, M, 1.0, -INFINITY, INFINITY, FL, NULL, DOC, 0)
#define SB_KEY_REAL_D(P, T, M, SC, DF, LO, HI, FL, DOC)                                            \
    SB_KEY_ROW(P, SB_KEY_TYPE_REAL, T, M, SC, LO, HI, FL, NULL, DOC, DF)
#define SB_KEY_INT_D(P, T, M, DF, LO, HI, FL, DOC)                                                 \
    SB_KEY_ROW(P, SB_KEY_TYPE_INT, T, M, 1.0, LO, HI, FL, NULL, DOC, DF)
#define SB_KEY_LONG_D(P, T, M, DF, LO, HI, FL, DOC)                                                \
    SB_KEY_ROW(P, SB_KEY_TYPE_LONG, T, M, 1.0, LO, HI, FL, NULL, DOC, DF)
#define SB_KEY_BOOL_D(P, T, M, DF, FL, DOC)                                                        \
    SB_KEY_ROW(P, SB_KEY_TYPE_BOOL, T, M, 1.0, -INFINITY, INFINITY, FL, NULL, DOC, DF)
#define SB_KEY_ENUM_D(P, T, M, W, DF, FL, DOC)                                                     \
    SB_KEY_ROW(P, SB_KEY_TYPE_ENUM, T, M, 1.0, -INFINITY, INFINITY, FL, W, DOC, DF)
/* A nested mapping (FL: 0 or SB_KEY_REQUIRED), and one that switches the int field M on when
 * present (SB_KEY_SWITCH). The rows below a section follow it in the table. */
#define SB_KEY_SECTION(P, FL, DOC)                                                                 \
    {                                                                                              \
        .path = (P), .type = SB_KEY_TYPE_SECTION, .scale = 1.0, .lo = -INFINITY, .hi = INFINITY,   \
        .flags = (FL), .doc = (DOC)                                                                \
    }
/* A free comment of the file: any string of at most SB_KEY_COMMENT_MAX - 1 characters,
 * checked and not stored (nor written). */
#define SB_KEY_COMMENT(P, DOC)                                                                     \
    {                                                                                              \
        .path = (P), .type = SB_KEY_TYPE_COMMENT, .scale = 1.0, .lo = -INFINITY, .hi = INFINITY,   \
        .doc = (DOC)                                                                               \
    }
#define SB_KEY_COMMENT_MAX 4096
#define SB_KEY_SWITCH_SECTION(P, T, M, FL, DOC)                                                    \
    SB_KEY_ROW(P, SB_KEY_TYPE_SECTION, T, M, 1.0, -INFINITY, INFINITY, (FL) | SB_KEY_SWITCH, NULL, \
               DOC, 0)

/* ---- reading (keytable.c) ---- */

/* Checks map against the table and stores every key present into obj. ctx prefixes the field
 * names in messages ("method" gives "method.maxeval"; "" or NULL for the top level). present,
 * when not NULL, has t->nkeys entries: 1 for each key found in the file, 0 otherwise (also on
 * failure, for the keys read so far). map must be a mapping ("expected a section (a mapping of
 * keys), found ..." otherwise). A row whose field size does not fit its type is a programming
 * error, reported as "FIELD: internal error: ...". Returns SB_OK or SB_ERR_INPUT. */
int sb_keytable_apply(sb_ynode map, const sb_keytable *t, const char *ctx, void *obj,
                      unsigned char *present, char *err, size_t errlen);

/* sb_keytable_apply() without the range checks of the REAL keys, for sb_keytable_check() to
 * make once the whole mapping is read. at (t->nkeys entries) receives each row's value node
 * (an absent node for a key not in the file); a SWITCH section present sets its flag. */
int sb_keytable_read(sb_ynode map, const sb_keytable *t, const char *ctx, void *obj, sb_ynode *at,
                     char *err, size_t errlen);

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
 * ">= lo", "< hi", "<= hi" or "any finite number" (%g, file units), then " or auto" for an
 * AUTO key. */
void sb_key_range_text(const sb_key *k, char *buf, size_t len);

/* 1 for a REAL, INT or LONG row. */
int sb_key_is_number(const sb_key *k);

/* ---- checking a struct (keytable.c) ---- */

struct sb_keycheck;
/* Called by sb_keytable_check after row i (of t) is checked and active: the relations that
 * row completes (c->user: the caller's). Returns SB_OK or fails with sb_keytable_fail(). */
typedef int (*sb_key_after_fn)(const sb_keytable *t, size_t i, const void *obj,
                               const struct sb_keycheck *c, char *err, size_t errlen);

typedef struct sb_keycheck {
    const char *where;     /* the messages' prefix for values not from a file ("design 'x'") */
    const char *ctx;       /* field prefix, as sb_keytable_apply's ctx ("" or NULL: none) */
    const sb_ynode *at;    /* per row, the value node sb_keytable_read kept, or NULL: no file */
    sb_key_after_fn after; /* NULL: no relations */
    void *user;
} sb_keycheck;

/* Checks obj against t in table order: every active numeric row within its range (an AUTO
 * key holding auto and a ZERO_UNSET key holding 0 pass; rows below a SWITCH section whose
 * flag is 0 are not active), then c->after for it; the first failure is reported. A value
 * from the file: "FILE:LINE:COL: error: FIELD: TEXT is out of range (allowed: RANGE)" (TEXT
 * as written); one set in code: "WHERE: error: FIELD: V is out of range (allowed: RANGE)" (V
 * in file units, %g) or "... FIELD: not a finite number (allowed: RANGE)". SB_OK or
 * SB_ERR_INPUT. */
int sb_keytable_check(const sb_keytable *t, const void *obj, const sb_keycheck *c, char *err,
                      size_t errlen);

/* A failure of the check (in a relation of c->after, or the caller's own) at the row of path:
 * "FILE:LINE:COL: error: FIELD: MESSAGE" at its value's node when it came from the file,
 * "WHERE: error: FIELD: MESSAGE" otherwise (FIELD = ctx.path). Returns SB_ERR_INPUT. */
int sb_keytable_fail(const sb_keytable *t, const sb_keycheck *c, const char *path, char *err,
                     size_t errlen, const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* 1 when row i is active in obj: no SWITCH section above it, or every one of them on. */
int sb_keytable_active(const sb_keytable *t, const void *obj, size_t i);

/* ---- values (keytable_value.c) ---- */

/* Sets every REAL, INT, LONG, BOOL and ENUM field of obj to its row's default (REAL: def *
 * scale; an AUTO key's SB_KEY_AUTO_VALUE as it is). STRING fields and SWITCH flags are left
 * as they are. */
void sb_keytable_defaults(const sb_keytable *t, void *obj);

/* A numeric row's value in file units (an AUTO key holding auto: SB_KEY_AUTO_VALUE): REAL
 * values as the file value that reads back to the stored double (sb_key_file_value). SB_OK,
 * or SB_ERR_INPUT for a row that is not a number. */
int sb_key_get_number(const sb_key *k, const void *obj, double *value);
/* Stores value (file units) into a numeric row: finite, an integer for INT and LONG rows,
 * SB_KEY_AUTO_VALUE for an AUTO key's auto; no range check (sb_keytable_check). Turns on the
 * SWITCH sections above the row. SB_OK, or SB_ERR_INPUT with "PATH: what is wrong". */
int sb_keytable_set_number(const sb_keytable *t, const sb_key *k, void *obj, double value,
                           char *err, size_t errlen);
/* Any row from the text a file holds for it: a number (or auto), true / false / yes / no (any
 * case), an enum word (the nearest one suggested), a string (shorter than its buffer). Turns
 * on the SWITCH sections above the row. SB_OK, or SB_ERR_INPUT with "PATH: what is wrong
 * (allowed: ...)". */
int sb_keytable_set_text(const sb_keytable *t, const sb_key *k, void *obj, const char *text,
                         char *err, size_t errlen);
/* The text of a row's value as sb_keytable_set_text takes it (numbers exact and shortest). */
int sb_key_get_text(const sb_key *k, const void *obj, char *buf, size_t len);
/* SB_OK when value (file units) lies in a numeric row's range, else SB_ERR_INPUT with
 * "VALUE out of range (allowed: RANGE, as PATH)". */
int sb_key_check_value(const sb_key *k, double value, char *err, size_t errlen);

/* The shortest %.Ng text (N = 1..17) that strtod reads back as exactly x ("120", not
 * "1.2e+02"); returns its length. */
size_t sb_key_format_exact(char *buf, size_t len, double x);
/* The file value x with x * scale == si bit for bit (so a file holding x loads to si), the
 * shortest such text of those within a few ulps of si / scale; si / scale when there is none
 * (an SI value set in code, which then round trips to within an ulp). */
double sb_key_file_value(double si, double scale);

/* ---- writing (keytable_write.c) ---- */

/* Writes obj as the YAML mapping the table reads, in table order, each line with its doc:
 * section headers "NAME:  # DOC" (top-level ones after a blank line, opened at their first
 * written key), "KEY: VALUE  # DOC (allowed: RANGE)" for numbers (exact shortest text in file
 * units, `auto`), "  # DOC: w1 | w2" for enums; a SWITCH section that is off as "# PATH: none
 * (DOC)", a ZERO_UNSET key holding 0 as "# PATH: not set (DOC)"; strings quoted, with '"',
 * '\\' and control characters escaped. Returns SB_OK or SB_ERR_IO (a write error). */
int sb_keytable_write(const sb_keytable *t, const void *obj, FILE *f);

#endif
