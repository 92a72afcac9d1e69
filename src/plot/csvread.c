/* csvread.c: reader for sabot's own CSV tables (see csvread.h). The file is read whole; the
 * fields are unquoted in place into one buffer and indexed by (row, column). */
#include "plot/csvread.h"

#include "core/fsutil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sb_csv {
    char *path;
    char *buf;       /* the file text, fields unquoted and NUL-terminated in place */
    size_t ncols;    /* fields per row (from the header) */
    size_t nrows;    /* data rows (header excluded) */
    char **fields;   /* (nrows + 1) * ncols pointers into buf; row 0 is the header */
    int *lines;      /* 1-based file line of each row (header included) */
    size_t nstored;  /* rows stored (header included) */
    size_t cap_rows; /* allocated rows in fields/lines */
};

static int read_all(const char *path, char **text, size_t *len, char *err, size_t errlen)
{
    *text = sb_read_file(path, SB_INPUT_MAX_BYTES, len, err, errlen);
    return *text ? SB_OK : SB_ERR_IO;
}

/* Appends one row of field pointers (nf fields in tmp) to the table. */
static int push_row(sb_csv *c, char **tmp, size_t nf, int line)
{
    size_t row = c->nstored;          /* the header is row 0 */
    if (nf == 0) return SB_ERR_INPUT; /* cannot happen: a row has at least one field */
    if (row >= c->cap_rows) {
        size_t nc = c->cap_rows ? c->cap_rows * 2 : 64;
        char **nfld = realloc(c->fields, nc * c->ncols * sizeof *nfld);
        if (!nfld) return SB_ERR_NOMEM;
        c->fields = nfld;
        int *nl = realloc(c->lines, nc * sizeof *nl);
        if (!nl) return SB_ERR_NOMEM;
        c->lines = nl;
        c->cap_rows = nc;
    }
    memcpy(c->fields + row * c->ncols, tmp, nf * sizeof *tmp);
    c->lines[row] = line;
    c->nstored++;
    return SB_OK;
}

/* Over 80 lines: one pass of the quoting state machine over the whole text, with the row
 * bookkeeping beside it; split, the state would have to travel between the parts. */
int sb_csv_read(const char *path, sb_csv **out, char *err, size_t errlen)
{
    *out = NULL;
    sb_csv *c = calloc(1, sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
    size_t len = 0;
    int st = read_all(path, &c->buf, &len, err, errlen);
    if (st != SB_OK) {
        free(c);
        return st;
    }
    c->path = strdup(path);
    size_t tmpcap = 16, nf = 0;
    char **tmp = malloc(tmpcap * sizeof *tmp);
    if (!c->path || !tmp) {
        free(tmp);
        sb_csv_free(c);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
    }
    char *p = c->buf, *end = c->buf + len;
    int line = 1;
    int have_header = 0;
    st = SB_OK;
    while (p < end && st == SB_OK) {
        /* skip blank lines */
        if (*p == '\n' || (*p == '\r' && p + 1 < end && p[1] == '\n')) {
            p += (*p == '\r') ? 2 : 1;
            line++;
            continue;
        }
        int row_line = line;
        nf = 0;
        for (;;) { /* one field per iteration; p at its first character */
            char *w = p, *start = p;
            if (*p == '"') { /* unquoted in place, from the opening quote's position */
                p++;
                for (;;) {
                    if (p >= end) {
                        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: unterminated quote", path,
                                     row_line);
                        break;
                    }
                    if (*p == '"') {
                        if (p + 1 < end && p[1] == '"') {
                            *w++ = '"';
                            p += 2;
                            continue;
                        }
                        p++;
                        break;
                    }
                    if (*p == '\n') line++;
                    *w++ = *p++;
                }
                if (st != SB_OK) break;
                if (p < end && *p != ',' && *p != '\n' && *p != '\r') {
                    st = sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: text after a closing quote",
                                 path, line);
                    break;
                }
            } else {
                while (p < end && *p != ',' && *p != '\n' && *p != '\r')
                    p++;
                w = p;
            }
            char sep = p < end ? *p : '\n';
            if (sep == '\r' && p + 1 < end && p[1] == '\n') p++; /* CRLF */
            *w = '\0';
            if (p < end) *p = '\0';
            if (nf == tmpcap) {
                char **nt = realloc(tmp, 2 * tmpcap * sizeof *tmp);
                if (!nt) {
                    st = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
                    break;
                }
                tmp = nt;
                tmpcap *= 2;
            }
            tmp[nf++] = start;
            if (p < end) p++;
            if (sep != ',') {
                line++;
                break;
            }
        }
        if (st != SB_OK) break;
        if (!have_header) {
            c->ncols = nf;
            have_header = 1;
            if (push_row(c, tmp, nf, row_line) != SB_OK)
                st = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
            continue;
        }
        if (nf != c->ncols) {
            st = sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: %zu fields where the header has %zu",
                         path, row_line, nf, c->ncols);
            break;
        }
        if (push_row(c, tmp, nf, row_line) != SB_OK) {
            st = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
            break;
        }
        c->nrows++;
    }
    free(tmp);
    if (st == SB_OK && !have_header)
        st = sb_fail(err, errlen, SB_ERR_INPUT, "%s: empty file (no header row)", path);
    if (st != SB_OK) {
        sb_csv_free(c);
        return st;
    }
    *out = c;
    return SB_OK;
}

void sb_csv_free(sb_csv *c)
{
    if (!c) return;
    free(c->fields);
    free(c->lines);
    free(c->buf);
    free(c->path);
    free(c);
}

const char *sb_csv_path(const sb_csv *c)
{
    return c->path;
}

size_t sb_csv_nrows(const sb_csv *c)
{
    return c->nrows;
}

size_t sb_csv_ncols(const sb_csv *c)
{
    return c->ncols;
}

const char *sb_csv_colname(const sb_csv *c, size_t col)
{
    return col < c->ncols ? c->fields[col] : "";
}

int sb_csv_find(const sb_csv *c, const char *name)
{
    for (size_t j = 0; j < c->ncols; j++)
        if (!strcmp(c->fields[j], name)) return (int)j;
    return -1;
}

int sb_csv_require(const sb_csv *c, const char *name, int *col, char *err, size_t errlen)
{
    *col = sb_csv_find(c, name);
    if (*col >= 0) return SB_OK;
    char list[512];
    size_t n = 0;
    list[0] = '\0';
    for (size_t j = 0; j < c->ncols && n + 4 < sizeof list; j++) {
        int k = snprintf(list + n, sizeof list - n, "%s%s", j ? ", " : "", c->fields[j]);
        if (k < 0) break;
        n += (size_t)k;
    }
    if (n >= sizeof list) snprintf(list + sizeof list - 4, 4, "...");
    return sb_fail(err, errlen, SB_ERR_INPUT, "%s: missing column '%s' (columns: %s)", c->path,
                   name, list);
}

const char *sb_csv_text(const sb_csv *c, size_t row, int col)
{
    if (row >= c->nrows || col < 0 || (size_t)col >= c->ncols) return "";
    return c->fields[(row + 1) * c->ncols + (size_t)col];
}

int sb_csv_line(const sb_csv *c, size_t row)
{
    return row < c->nrows ? c->lines[row + 1] : 0;
}

int sb_csv_number(const sb_csv *c, size_t row, int col, double *v)
{
    const char *s = sb_csv_text(c, row, col);
    while (*s == ' ')
        s++;
    if (!*s) return SB_ERR_INPUT;
    char *e = NULL;
    double x = strtod(s, &e);
    while (*e == ' ')
        e++;
    if (e == s || *e != '\0' || !isfinite(x)) return SB_ERR_INPUT;
    *v = x;
    return SB_OK;
}

int sb_csv_number_req(const sb_csv *c, size_t row, int col, double *v, char *err, size_t errlen)
{
    if (sb_csv_number(c, row, col, v) == SB_OK) return SB_OK;
    return sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: column '%s': '%s' is not a finite number",
                   c->path, sb_csv_line(c, row), sb_csv_colname(c, (size_t)col),
                   sb_csv_text(c, row, col));
}

json_t *sbi_load_json_file(const char *path, char *err, size_t errlen)
{
    size_t len = 0;
    char *text = sb_read_file(path, SB_INPUT_MAX_BYTES, &len, err, errlen);
    if (!text) return NULL;
    json_error_t je;
    json_t *root = json_loadb(text, len, 0, &je);
    free(text);
    if (!root)
        sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: invalid JSON: %s", path, je.line, je.text);
    return root;
}
