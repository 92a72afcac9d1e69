/* design_write.c: sb_design to a design file (sb_design_write, see design.h). The writer walks
 * the key table (design_keys.c) in file order: section headers with their comments, each key
 * with its doc and allowed range, each number as the shortest text that reads back to the same
 * double in file units (sbi_dk_file_value, sbi_dk_format_exact). Depends on design_impl.h,
 * design.h. */
#include "sabot/design.h"

#include <stdio.h>
#include <string.h>

#include "kernel/design_impl.h"

#define SB_FIELD_MAX 256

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

/* Writes the headers of section sec that are not open yet (open: the section of the last key
 * written), and makes sec the open one. */
static void open_section(FILE *f, const char *sec, char *open, size_t openlen)
{
    if (strcmp(sec, open) == 0) return;
    int keep = common_depth(open, sec), comp = 0;
    char part[SB_FIELD_MAX];
    for (size_t j = 0;; j++) {
        if (sec[j] == '.' || sec[j] == '\0') {
            if (comp >= keep) {
                memcpy(part, sec, j);
                part[j] = '\0';
                const char *doc = "";
                for (size_t s = 0; s < sbi_dk_nsections; s++)
                    if (strcmp(sbi_dk_sections[s].path, part) == 0) doc = sbi_dk_sections[s].doc;
                if (comp == 0) fputc('\n', f);
                fprintf(f, "%*s%s:", 2 * comp, "", sbi_dk_leaf(part));
                if (*doc) fprintf(f, "  # %s", doc);
                fputc('\n', f);
            }
            comp++;
            if (sec[j] == '\0') break;
        }
    }
    snprintf(open, openlen, "%s", sec);
}

int sb_design_write(const sb_design *d, FILE *f, char *err, size_t errlen)
{
    char open[SB_FIELD_MAX] = "", sec[SB_FIELD_MAX], num[64], range[96];
    const char *skipped = "";
    fprintf(f,
            "# sabot design file, written by sabot %s. Units are in the key names; every "
            "number\n# is written so that it reads back to the same binary value.\n",
            SABOT_VERSION);
    if (d->source[0]) fprintf(f, "# from: %s\n", d->source);
    for (size_t i = 0; i < sbi_dk_nkeys; i++) {
        const design_key *k = &sbi_dk_keys[i];
        const char *dot = strrchr(k->path, '.');
        size_t slen = dot ? (size_t)(dot - k->path) : 0;
        memcpy(sec, k->path, slen);
        sec[slen] = '\0';
        if (!sbi_dk_active(d, k)) {
            if (strcmp(skipped, sbi_dk_section_of(k->path)->path) != 0) {
                skipped = sbi_dk_section_of(k->path)->path;
                fprintf(f, "# %s: none (%s)\n", skipped, sbi_dk_section_of(k->path)->doc);
            }
            continue;
        }
        if ((k->flags & KF_ZERO_UNSET) && k->type == K_REAL && real_value(d, k) == 0.0) {
            fprintf(f, "# %s: not set (%s)\n", k->path, k->doc);
            continue;
        }
        if (slen) open_section(f, sec, open, sizeof open);
        fprintf(f, "%*s%s: ", 2 * depth_of(k->path), "", sbi_dk_leaf(k->path));
        switch (k->type) {
        case K_REAL:
            if (holds_auto(k, real_value(d, k))) {
                fputs("auto", f);
                break;
            }
            sbi_dk_format_exact(num, sizeof num, sbi_dk_file_value(real_value(d, k), k->scale));
            fputs(num, f);
            break;
        case K_INT:
            fprintf(f, "%d", int_value(d, k));
            break;
        case K_LONG:
            fprintf(f, "%ld", long_value(d, k));
            break;
        case K_BOOL:
            fputs(int_value(d, k) ? "true" : "false", f);
            break;
        case K_ENUM: {
            int w = int_value(d, k), nw = 0;
            while (k->words[nw])
                nw++;
            fputs(w >= 0 && w < nw ? k->words[w] : "?", f);
            break;
        }
        case K_STRING:
            write_string(f, d->name);
            break;
        }
        if (is_numeric(k)) {
            sbi_dk_range_text(range, sizeof range, k);
            fprintf(f, "  # %s (allowed: %s)\n", k->doc, range);
        } else if (k->type == K_ENUM) {
            char list[128] = "";
            for (size_t w = 0; k->words[w]; w++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", w ? " | " : "",
                         k->words[w]);
            fprintf(f, "  # %s: %s\n", k->doc, list);
        } else {
            fprintf(f, "  # %s\n", k->doc);
        }
    }
    if (fflush(f) != 0 || ferror(f))
        return sb_fail(err, errlen, SB_ERR_IO, "cannot write design '%s'", d->name);
    return SB_OK;
}
