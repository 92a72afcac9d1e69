/* yamlutil.c: validated access to YAML config files over libyaml's document API (see
 * yamlutil.h): loading one document, nodes and their positions, mappings (with the check of
 * their keys) and sequences, the located error messages and the nearest-word suggestions. The
 * typed reads of scalars are in yaml_get.c. Every failure is one line,
 * "FILE:LINE:COL: error: FIELD: what is wrong (allowed: ...)", with 1-based line and column
 * taken from libyaml's marks. Also where a file sets a dotted field (sb_yaml_locate, public:
 * sabot/input.h).
 * Depends on yamlutil_impl.h (yamlutil.h), sabot/status.h, sabot/input.h and libyaml. */
#include "core/fsutil.h"
#include "core/numloc.h"
#include "core/yamlutil_impl.h"
#include "sabot/input.h"

#include <assert.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

/* Largest config file read into memory; design and objective files are a few kB. */
#define SB_YAML_MAX_BYTES (16L * 1024 * 1024)
/* Limits checked on the parser's events before the document is built (libyaml's loader takes
 * seconds and the memory of a hundred times the file on a deep or wide one): lists and mappings
 * nested at most this deep, and at most this many values (scalars, lists and mappings) in all;
 * the shipped files nest 4 deep and hold a few hundred values. */
#define SB_YAML_MAX_DEPTH 64
#define SB_YAML_MAX_NODES 100000
/* sb_suggest offers a candidate at most this many edits away. */
#define SB_SUGGEST_MAX_EDITS 3
/* Words longer than this are not compared by edit distance. */
#define SB_SUGGEST_MAX_LEN 64

struct sb_yaml_doc {
    yaml_document_t doc;
    char *name;
};

/* ---- loading ---- */

/* 1-based line and column of byte offset in text (for libyaml reader errors). */
static void offset_line_col(const char *text, size_t len, size_t offset, int *line, int *col)
{
    *line = 1;
    *col = 1;
    for (size_t i = 0; i < offset && i < len; i++) {
        if (text[i] == '\n') {
            ++*line;
            *col = 1;
        } else {
            ++*col;
        }
    }
}

/* The character at a 0-based (line, column) of text, or '\0'. */
static char char_at(const char *text, size_t len, size_t line, size_t col)
{
    size_t i = 0;
    for (size_t l = 0; l < line && i < len; i++)
        if (text[i] == '\n') l++;
    for (size_t c = 0; c < col && i < len && text[i] != '\n'; c++)
        i++;
    return i < len ? text[i] : '\0';
}

static int parser_error(const yaml_parser_t *p, const char *name, const char *text, size_t len,
                        char *err, size_t errlen)
{
    int line, col;
    const char *problem = p->problem ? p->problem : "cannot parse";
    if (p->error == YAML_READER_ERROR) {
        offset_line_col(text, len, p->problem_offset, &line, &col);
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d:%d: error: yaml: %s (allowed: UTF-8 text)",
                       name, line, col, problem);
    }
    if (p->error == YAML_MEMORY_ERROR)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: yaml: out of memory", name);
    line = (int)p->problem_mark.line + 1;
    col = (int)p->problem_mark.column + 1;
    const char *hint = "";
    if (char_at(text, len, p->problem_mark.line, p->problem_mark.column) == '\t' ||
        strstr(problem, "tab") != NULL)
        hint = "; tabs cannot indent YAML, use spaces";
    if (p->context)
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d:%d: error: yaml: %s (%s at line %d)%s",
                       name, line, col, problem, p->context, (int)p->context_mark.line + 1, hint);
    return sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d:%d: error: yaml: %s%s", name, line, col,
                   problem, hint);
}

/* The limits above, and no aliases (a "*name" shares its anchor's node: one can make a cycle
 * of a mapping that contains itself), checked on the parser's events: a syntax error is
 * reported here exactly as the loader would report it. */
static int check_events(const char *text, size_t len, const char *name, char *err, size_t errlen)
{
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p))
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", name);
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    int rc = SB_OK, depth = 0;
    long nodes = 0;
    for (int done = 0; !done && rc == SB_OK;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&p, &ev)) {
            rc = parser_error(&p, name, text, len, err, errlen);
            break;
        }
        int line = (int)ev.start_mark.line + 1, col = (int)ev.start_mark.column + 1;
        int opens = ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT;
        if (opens && ++depth > SB_YAML_MAX_DEPTH)
            rc = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d:%d: error: yaml: lists and mappings nested more than %d deep "
                         "(allowed: at most %d levels)",
                         name, line, col, SB_YAML_MAX_DEPTH, SB_YAML_MAX_DEPTH);
        else if ((opens || ev.type == YAML_SCALAR_EVENT) && ++nodes > SB_YAML_MAX_NODES)
            rc = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d:%d: error: yaml: more than %d values in the file (allowed: at "
                         "most %d)",
                         name, line, col, SB_YAML_MAX_NODES, SB_YAML_MAX_NODES);
        switch (ev.type) {
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            depth--;
            break;
        case YAML_ALIAS_EVENT:
            rc = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d:%d: error: yaml: alias '*%s' (allowed: the value written out; "
                         "aliases are not read)",
                         name, line, col, (const char *)ev.data.alias.anchor);
            break;
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        default:
            break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
    return rc;
}

static int load_buffer(const char *text, size_t len, const char *name, sb_yaml_doc **out, char *err,
                       size_t errlen)
{
    *out = NULL;
    int rc0 = check_events(text, len, name, err, errlen);
    if (rc0 != SB_OK) return rc0;
    sb_yaml_doc *d = calloc(1, sizeof *d);
    if (!d) return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", name);
    size_t nlen = strlen(name) + 1;
    d->name = malloc(nlen);
    if (!d->name) {
        free(d);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", name);
    }
    memcpy(d->name, name, nlen);

    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) {
        free(d->name);
        free(d);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", name);
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    if (!yaml_parser_load(&p, &d->doc)) {
        int rc = parser_error(&p, name, text, len, err, errlen);
        yaml_parser_delete(&p);
        free(d->name);
        free(d);
        return rc;
    }
    int rc = SB_OK;
    if (!yaml_document_get_root_node(&d->doc)) {
        rc = sb_fail(err, errlen, SB_ERR_INPUT, "%s:1:1: error: yaml: the file is empty", name);
    } else {
        /* One document only: a second one would be silently ignored. */
        yaml_document_t next;
        if (!yaml_parser_load(&p, &next)) {
            rc = parser_error(&p, name, text, len, err, errlen);
        } else {
            if (yaml_document_get_root_node(&next))
                rc = sb_fail(err, errlen, SB_ERR_INPUT,
                             "%s:%d:%d: error: yaml: a second document (allowed: one document "
                             "per file)",
                             name, (int)next.start_mark.line + 1, (int)next.start_mark.column + 1);
            yaml_document_delete(&next);
        }
    }
    yaml_parser_delete(&p);
    if (rc != SB_OK) {
        sb_yaml_free(d);
        return rc;
    }
    *out = d;
    return SB_OK;
}

int sb_yaml_load_string(const char *text, const char *name, sb_yaml_doc **doc, char *err,
                        size_t errlen)
{
    return load_buffer(text, strlen(text), name ? name : "<string>", doc, err, errlen);
}

int sb_yaml_load_file(const char *path, sb_yaml_doc **doc, char *err, size_t errlen)
{
    *doc = NULL;
    size_t len = 0;
    char *buf = sb_read_file(path, (size_t)SB_YAML_MAX_BYTES, &len, err, errlen);
    if (!buf) return SB_ERR_INPUT;
    int rc = load_buffer(buf, len, path, doc, err, errlen);
    free(buf);
    return rc;
}

void sb_yaml_free(sb_yaml_doc *doc)
{
    if (!doc) return;
    yaml_document_delete(&doc->doc);
    free(doc->name);
    free(doc);
}

const char *sb_yaml_name(const sb_yaml_doc *doc)
{
    return doc ? doc->name : "";
}

/* ---- nodes ---- */

static yaml_node_t *node_of(sb_ynode n)
{
    if (!n.doc || n.id <= 0) return NULL;
    return yaml_document_get_node(&n.doc->doc, n.id);
}

sb_ynode sb_yaml_root(sb_yaml_doc *doc)
{
    sb_ynode n = {doc, 0};
    if (doc && yaml_document_get_root_node(&doc->doc)) n.id = 1; /* libyaml: root is node 1 */
    return n;
}

int sb_ynode_present(sb_ynode n)
{
    return node_of(n) != NULL;
}

int sb_ynode_is_map(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    return y && y->type == YAML_MAPPING_NODE;
}

int sb_ynode_is_seq(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    return y && y->type == YAML_SEQUENCE_NODE;
}

int sb_ynode_is_scalar(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    return y && y->type == YAML_SCALAR_NODE;
}

int sb_ynode_line(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    return y ? (int)y->start_mark.line + 1 : 0;
}

int sb_ynode_col(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    return y ? (int)y->start_mark.column + 1 : 0;
}

const char *sb_ynode_scalar(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    if (!y || y->type != YAML_SCALAR_NODE) return NULL;
    return (const char *)y->data.scalar.value;
}

int sb_ynode_is_quoted(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    return y && y->type == YAML_SCALAR_NODE && y->data.scalar.style != YAML_PLAIN_SCALAR_STYLE;
}

const char *sb_ynode_kind(sb_ynode n)
{
    yaml_node_t *y = node_of(n);
    if (!y) return "nothing";
    switch (y->type) {
    case YAML_MAPPING_NODE:
        return "a mapping";
    case YAML_SEQUENCE_NODE:
        return "a list";
    case YAML_SCALAR_NODE:
        if (y->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return "a quoted string";
        if (y->data.scalar.length == 0) return "an empty value";
        return "a scalar";
    default:
        return "nothing";
    }
}

/* ---- errors ---- */

static int vyerr(sb_ynode n, const char *field, char *err, size_t errlen, const char *fmt,
                 va_list ap)
{
    if (!err || errlen == 0) return SB_ERR_INPUT;
    const char *name = n.doc ? n.doc->name : "<input>";
    int k;
    if (sb_ynode_present(n))
        k = snprintf(err, errlen, "%s:%d:%d: error: ", name, sb_ynode_line(n), sb_ynode_col(n));
    else
        k = snprintf(err, errlen, "%s: error: ", name);
    if (k >= 0 && (size_t)k < errlen && field && *field) {
        int j = snprintf(err + k, errlen - (size_t)k, "%s: ", field);
        k = j >= 0 ? k + j : k;
    }
    if (k >= 0 && (size_t)k < errlen) {
        sbi_numloc l;
        sbi_numloc_enter(&l);
        vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
        sbi_numloc_leave(&l);
    }
    if (errlen > 0) sb_one_line(err);
    return SB_ERR_INPUT;
}

int sb_yerr(sb_ynode n, const char *field, char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vyerr(n, field, err, errlen, fmt, ap);
    va_end(ap);
    return rc;
}

/* ctx.key, or key alone when ctx is empty. */
void sbi_yutil_join_field(char *buf, size_t len, const char *ctx, const char *key)
{
    if (ctx && *ctx)
        snprintf(buf, len, "%s.%s", ctx, key);
    else
        snprintf(buf, len, "%s", key);
}

/* ---- mappings and sequences ---- */

static yaml_node_t *map_node(sb_ynode map)
{
    yaml_node_t *y = node_of(map);
    return y && y->type == YAML_MAPPING_NODE ? y : NULL;
}

size_t sb_ymap_len(sb_ynode map)
{
    yaml_node_t *y = map_node(map);
    return y ? (size_t)(y->data.mapping.pairs.top - y->data.mapping.pairs.start) : 0;
}

const char *sb_ymap_key_at(sb_ynode map, size_t i, sb_ynode *key_node, sb_ynode *value)
{
    sb_ynode none = {map.doc, 0};
    if (key_node) *key_node = none;
    if (value) *value = none;
    yaml_node_t *y = map_node(map);
    if (!y || i >= sb_ymap_len(map)) return NULL;
    yaml_node_pair_t *pair = y->data.mapping.pairs.start + i;
    sb_ynode k = {map.doc, pair->key}, v = {map.doc, pair->value};
    if (key_node) *key_node = k;
    if (value) *value = v;
    return sb_ynode_scalar(k);
}

sb_ynode sb_ymap_get(sb_ynode map, const char *key)
{
    assert(key);
    sb_ynode none = {map.doc, 0};
    size_t n = sb_ymap_len(map);
    for (size_t i = 0; i < n; i++) {
        sb_ynode v;
        const char *k = sb_ymap_key_at(map, i, NULL, &v);
        if (k && strcmp(k, key) == 0) return v;
    }
    return none;
}

sb_ynode sb_ymap_get_path(sb_ynode root, const char *dotted, int *depth)
{
    sb_ynode n = root;
    int found = 0;
    char part[SB_FIELD_MAX];
    for (const char *p = dotted; *p;) {
        size_t len = strcspn(p, ".");
        if (len >= sizeof part) break;
        memcpy(part, p, len);
        part[len] = '\0';
        sb_ynode next = sb_ymap_get(n, part);
        if (!sb_ynode_present(next)) break;
        n = next;
        found++;
        p += len;
        if (*p == '.') p++;
    }
    if (depth) *depth = found;
    return n;
}

int sb_yaml_locate(const char *path, const char *field, int *line, int *col, char *err,
                   size_t errlen)
{
    *line = *col = 0;
    char own[256];
    if (!err) {
        err = own;
        errlen = sizeof own;
    }
    sb_yaml_doc *doc = NULL;
    int rc = sb_yaml_load_file(path, &doc, err, errlen);
    if (rc == SB_OK) {
        sb_ynode n = sb_ymap_get_path(sb_yaml_root(doc), field, NULL);
        *line = sb_ynode_line(n);
        *col = sb_ynode_col(n);
    }
    sb_yaml_free(doc);
    return rc;
}

/* "a, b, c" into buf. */
void sbi_yutil_list_words(char *buf, size_t len, const char *const *words)
{
    size_t k = 0;
    buf[0] = '\0';
    for (size_t i = 0; words[i]; i++) {
        int j = snprintf(buf + k, len - k, "%s%s", i ? ", " : "", words[i]);
        if (j < 0 || (size_t)j >= len - k) break;
        k += (size_t)j;
    }
}

int sb_ymap_check_keys(sb_ynode map, const char *const *allowed, const char *ctx, char *err,
                       size_t errlen)
{
    char field[SB_FIELD_MAX], list[1024];
    size_t n = sb_ymap_len(map);
    for (size_t i = 0; i < n; i++) {
        sb_ynode kn;
        const char *key = sb_ymap_key_at(map, i, &kn, NULL);
        if (!key) {
            return sb_yerr(kn, ctx && *ctx ? ctx : "document", err, errlen,
                           "a key must be a word, found %s", sb_ynode_kind(kn));
        }
        sbi_yutil_join_field(field, sizeof field, ctx, key);
        for (size_t j = 0; j < i; j++) {
            sb_ynode kj;
            const char *other = sb_ymap_key_at(map, j, &kj, NULL);
            if (other && strcmp(other, key) == 0)
                return sb_yerr(kn, field, err, errlen,
                               "duplicated key '%s' (first given at line %d; allowed: once)", key,
                               sb_ynode_line(kj));
        }
        int known = 0;
        for (size_t j = 0; allowed[j]; j++)
            if (strcmp(allowed[j], key) == 0) known = 1;
        if (!known) {
            sbi_yutil_list_words(list, sizeof list, allowed);
            const char *near = sb_suggest(key, allowed);
            if (near)
                return sb_yerr(kn, field, err, errlen,
                               "unknown key '%s': did you mean '%s'? (allowed: %s)", key, near,
                               list);
            return sb_yerr(kn, field, err, errlen, "unknown key '%s' (allowed: %s)", key, list);
        }
    }
    return SB_OK;
}

int sb_ymap_require_map(sb_ynode parent, const char *key, const char *ctx, sb_ynode *out, char *err,
                        size_t errlen)
{
    char field[SB_FIELD_MAX];
    sbi_yutil_join_field(field, sizeof field, ctx, key);
    sb_ynode v = sb_ymap_get(parent, key);
    *out = v;
    if (!sb_ynode_present(v))
        return sb_yerr(parent, field, err, errlen, "missing required section");
    if (!sb_ynode_is_map(v))
        return sb_yerr(v, field, err, errlen, "expected a section (a mapping), found %s",
                       sb_ynode_kind(v));
    return SB_OK;
}

size_t sb_yseq_len(sb_ynode seq)
{
    yaml_node_t *y = node_of(seq);
    if (!y || y->type != YAML_SEQUENCE_NODE) return 0;
    return (size_t)(y->data.sequence.items.top - y->data.sequence.items.start);
}

sb_ynode sb_yseq_at(sb_ynode seq, size_t i)
{
    sb_ynode n = {seq.doc, 0};
    if (i < sb_yseq_len(seq)) n.id = node_of(seq)->data.sequence.items.start[i];
    return n;
}

/* ---- suggestions ---- */

/* Optimal-string-alignment edit distance (insertions, deletions, substitutions and adjacent
 * transpositions, each one edit). */
static int edit_distance(const char *a, const char *b)
{
    size_t n = strlen(a), m = strlen(b);
    if (n > SB_SUGGEST_MAX_LEN || m > SB_SUGGEST_MAX_LEN) return INT_MAX;
    int d[SB_SUGGEST_MAX_LEN + 1][SB_SUGGEST_MAX_LEN + 1];
    for (size_t i = 0; i <= n; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= m; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= n; i++) {
        for (size_t j = 1; j <= m; j++) {
            int cost = a[i - 1] != b[j - 1];
            int best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < best) best = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    }
    return d[n][m];
}

const char *sb_suggest(const char *word, const char *const *candidates)
{
    const char *best = NULL;
    int best_d = SB_SUGGEST_MAX_EDITS + 1;
    for (size_t i = 0; candidates[i]; i++) {
        int dist = edit_distance(word, candidates[i]);
        if (dist < best_d) {
            best_d = dist;
            best = candidates[i];
        }
    }
    return best;
}
