/* keytable_write.c: a struct written as the YAML mapping its key table reads
 * (sb_keytable_write, see keytable.h): the rows in table order, section headers with their
 * docs, each key with its doc and allowed range, each number as the shortest text that reads
 * back to the same double in file units (keytable_value.c). Depends on keytable.h. */
#include "core/keytable.h"

#include <stdio.h>
#include <string.h>

/* Longest section path, and the longest enum word list of a comment. */
#define PATH_MAX_LEN 256
#define LIST_MAX 128

static void write_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(f, "\\x%02x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

/* Depth of a dotted path: "a" 0, "a.b" 1. */
static int depth_of(const char *path)
{
    int n = 0;
    for (; *path; path++)
        n += *path == '.';
    return n;
}

static const char *leaf_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* Number of leading path components that a and b share ("geometry.scoop", "geometry.ring": 1). */
static int common_depth(const char *a, const char *b)
{
    int n = 0;
    size_t i = 0;
    if (!*a || !*b) return 0;
    for (;; i++) {
        int end_a = a[i] == '.' || a[i] == '\0', end_b = b[i] == '.' || b[i] == '\0';
        if (end_a || end_b) {
            if (!(end_a && end_b)) return n;
            n++;
            if (a[i] == '\0' || b[i] == '\0') return n;
        } else if (a[i] != b[i]) {
            return n;
        }
    }
}

/* 1 when path lies below section sec ("a.b.c" below "a.b"). */
static int is_below(const char *path, const char *sec)
{
    size_t n = strlen(sec);
    return strncmp(path, sec, n) == 0 && path[n] == '.';
}

/* Writes the headers of section sec that are not open yet (open: the section of the last key
 * written), and makes sec the open one. */
static void open_section(const sb_keytable *t, FILE *f, const char *sec, char *open, size_t openlen)
{
    if (strcmp(sec, open) == 0) return;
    int keep = common_depth(open, sec), comp = 0;
    char part[PATH_MAX_LEN];
    for (size_t j = 0;; j++) {
        if (sec[j] == '.' || sec[j] == '\0') {
            if (comp >= keep) {
                memcpy(part, sec, j);
                part[j] = '\0';
                const sb_key *s = sb_keytable_find(t, part);
                const char *doc = s && s->type == SB_KEY_TYPE_SECTION && s->doc ? s->doc : "";
                if (comp == 0) fputc('\n', f);
                fprintf(f, "%*s%s:", 2 * comp, "", leaf_of(part));
                if (*doc) fprintf(f, "  # %s", doc);
                fputc('\n', f);
            }
            comp++;
            if (sec[j] == '\0') break;
        }
    }
    snprintf(open, openlen, "%s", sec);
}

/* The value of row k and its comment, after "KEY: ". */
static void write_value(const sb_key *k, const void *obj, FILE *f)
{
    char text[64], range[96];
    const char *at = (const char *)obj + k->off;
    int i;
    long l;
    switch (k->type) {
    case SB_KEY_TYPE_STRING:
        write_string(f, at);
        break;
    case SB_KEY_TYPE_INT: /* integers in full: the shortest text of 50000 is 5e+04 */
        memcpy(&i, at, sizeof i);
        fprintf(f, "%d", i);
        break;
    case SB_KEY_TYPE_LONG:
        memcpy(&l, at, sizeof l);
        fprintf(f, "%ld", l);
        break;
    default:
        if (sb_key_get_text(k, obj, text, sizeof text) == SB_OK) fputs(text, f);
        break;
    }
    if (sb_key_is_number(k)) {
        sb_key_range_text(k, range, sizeof range);
        fprintf(f, "  # %s (allowed: %s)\n", k->doc, range);
    } else if (k->type == SB_KEY_TYPE_ENUM) {
        char list[LIST_MAX] = "";
        for (size_t w = 0; k->words[w]; w++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", w ? " | " : "",
                     k->words[w]);
        fprintf(f, "  # %s: %s\n", k->doc, list);
    } else {
        fprintf(f, "  # %s\n", k->doc);
    }
}

int sb_keytable_write(const sb_keytable *t, const void *obj, FILE *f)
{
    char open[PATH_MAX_LEN] = "", sec[PATH_MAX_LEN];
    const char *off = NULL; /* a SWITCH section that is off: its rows are not written */
    for (size_t i = 0; i < t->nkeys; i++) {
        const sb_key *k = &t->keys[i];
        if (off && is_below(k->path, off)) continue;
        off = NULL;
        if (k->type == SB_KEY_TYPE_COMMENT) continue; /* not stored: nothing to write */
        if (k->type == SB_KEY_TYPE_SECTION) {
            int on = 1;
            if (k->flags & SB_KEY_SWITCH) memcpy(&on, (const char *)obj + k->off, sizeof on);
            if (!on) {
                off = k->path;
                fprintf(f, "# %s: none (%s)\n", k->path, k->doc);
            }
            continue;
        }
        if ((k->flags & SB_KEY_ZERO_UNSET) && k->type == SB_KEY_TYPE_REAL) {
            double x;
            memcpy(&x, (const char *)obj + k->off, sizeof x);
            if (x == 0.0) {
                fprintf(f, "# %s: not set (%s)\n", k->path, k->doc);
                continue;
            }
        }
        const char *dot = strrchr(k->path, '.');
        size_t slen = dot ? (size_t)(dot - k->path) : 0;
        if (slen >= sizeof sec) continue;
        memcpy(sec, k->path, slen);
        sec[slen] = '\0';
        if (slen) open_section(t, f, sec, open, sizeof open);
        fprintf(f, "%*s%s: ", 2 * depth_of(k->path), "", leaf_of(k->path));
        write_value(k, obj, f);
    }
    if (fflush(f) != 0 || ferror(f)) return SB_ERR_IO;
    return SB_OK;
}
