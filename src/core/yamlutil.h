/* yamlutil.h: a thin layer over libyaml's document API for validated config files.
 * Depends on sb_status.h and libyaml. Every accessor that fails writes
 * "FILE:LINE:COL: error: FIELD: what is wrong (allowed: ...)" into err (lines and columns are
 * 1-based) and returns SB_ERR_INPUT. Used by the design, objective and campaign parsers. */
#ifndef SB_YAMLUTIL_H
#define SB_YAMLUTIL_H

#include <stddef.h>
#include "sabot/status.h"

typedef struct sb_yaml_doc sb_yaml_doc;

/* A node handle: the document and the libyaml node id (id 0 = absent). */
typedef struct sb_ynode {
    sb_yaml_doc *doc;
    int id;
} sb_ynode;

/* Loads a whole YAML file (one document). A syntax error is reported with its line/column.
 * The caller frees with sb_yaml_free(). */
int sb_yaml_load_file(const char *path, sb_yaml_doc **doc, char *err, size_t errlen);
int sb_yaml_load_string(const char *text, const char *name, sb_yaml_doc **doc, char *err,
                        size_t errlen);
void sb_yaml_free(sb_yaml_doc *doc);
const char *sb_yaml_name(const sb_yaml_doc *doc); /* the path or name given at load */

sb_ynode sb_yaml_root(sb_yaml_doc *doc);
int sb_ynode_present(sb_ynode n);
int sb_ynode_is_map(sb_ynode n);
int sb_ynode_is_seq(sb_ynode n);
int sb_ynode_is_scalar(sb_ynode n);
int sb_ynode_line(sb_ynode n);           /* 1-based */
int sb_ynode_col(sb_ynode n);            /* 1-based */
const char *sb_ynode_scalar(sb_ynode n); /* NULL when not a scalar */
int sb_ynode_is_quoted(sb_ynode n);      /* a scalar written in quotes (a string, never a number) */
/* What the node is, for messages: "a mapping", "a list", "a scalar", "a quoted string",
 * "an empty value", "nothing". */
const char *sb_ynode_kind(sb_ynode n);

/* Mapping access. sb_ymap_get returns an absent node (id 0) when the key is missing. */
sb_ynode sb_ymap_get(sb_ynode map, const char *key);
size_t sb_ymap_len(sb_ynode map);
const char *sb_ymap_key_at(sb_ynode map, size_t i, sb_ynode *key_node, sb_ynode *value);
/* Fails on the first key of map not in allowed (NULL-terminated), naming the nearest allowed
 * key: "unknown key 'cavty': did you mean 'cavity'? (allowed: ...)". ctx prefixes the
 * field name in the message ("geometry.cavity"). Also fails on a duplicated key. */
int sb_ymap_check_keys(sb_ynode map, const char *const *allowed, const char *ctx, char *err,
                       size_t errlen);
/* Required-map helper: fails with "missing required section" when absent or not a map. */
int sb_ymap_require_map(sb_ynode parent, const char *key, const char *ctx, sb_ynode *out, char *err,
                        size_t errlen);

/* The node at a dotted path of mappings ("run.max_steps"); *depth (may be NULL) receives how
 * many of its parts were found, so the deepest present section can be pointed at when the
 * key itself is absent (the returned node is then that section, or the root). */
sb_ynode sb_ymap_get_path(sb_ynode root, const char *dotted, int *depth);

/* Sequence access. */
size_t sb_yseq_len(sb_ynode seq);
sb_ynode sb_yseq_at(sb_ynode seq, size_t i);

/* Typed scalar reads of parent[key]. When the key is absent: the *_opt forms leave *v as it
 * is and return SB_OK; the plain forms fail with "missing required field". Numbers must be
 * finite and lie in [lo, hi] (use -INFINITY/INFINITY for none); the message names the range. */
int sb_yget_number(sb_ynode parent, const char *key, const char *ctx, double lo, double hi,
                   double *v, char *err, size_t errlen);
int sb_yget_number_opt(sb_ynode parent, const char *key, const char *ctx, double lo, double hi,
                       double *v, char *err, size_t errlen);
int sb_yget_bool_opt(sb_ynode parent, const char *key, const char *ctx, int *v, char *err,
                     size_t errlen);
int sb_yget_string(sb_ynode parent, const char *key, const char *ctx, char *buf, size_t buflen,
                   char *err, size_t errlen);
int sb_yget_string_opt(sb_ynode parent, const char *key, const char *ctx, char *buf, size_t buflen,
                       char *err, size_t errlen);
/* One of a fixed set of words (NULL-terminated); *index receives its position. */
int sb_yget_enum_opt(sb_ynode parent, const char *key, const char *ctx, const char *const *words,
                     int *index, char *err, size_t errlen);

/* Typed reads of one node; field is the full dotted name used in messages. An absent node
 * fails with "missing required field". Numbers: plain (unquoted) decimal scalars that strtod
 * reads completely, finite ("12mm", "nan", ".inf", "1e999" fail); no range check. Integers:
 * numbers with no fractional part ("1.5" fails) within [lo, hi]. Booleans: true/false/yes/no
 * (any case, unquoted). Strings: any scalar but an empty plain one, shorter than buflen.
 * Enums: exactly one of words, with the nearest word suggested when it is not. */
int sb_ynode_number(sb_ynode n, const char *field, double *v, char *err, size_t errlen);
int sb_ynode_integer(sb_ynode n, const char *field, long lo, long hi, long *v, char *err,
                     size_t errlen);
int sb_ynode_bool(sb_ynode n, const char *field, int *v, char *err, size_t errlen);
int sb_ynode_string(sb_ynode n, const char *field, char *buf, size_t buflen, char *err,
                    size_t errlen);
int sb_ynode_enum(sb_ynode n, const char *field, const char *const *words, int *index, char *err,
                  size_t errlen);

/* Formats an error located at node n: "FILE:LINE:COL: error: FIELD: <message>". */
int sb_yerr(sb_ynode n, const char *field, char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* The candidate nearest to word by edit distance, or NULL when none is within 3 edits. */
const char *sb_suggest(const char *word, const char *const *candidates);

#endif
