/* design_parse.c: design files (designs/NAME.yaml) to sb_design (sb_design_load, see
 * design.h). The parser walks the key table (design_keys.c): each section is checked for
 * unknown keys, then its keys are read in table order, then its subsections; each value's
 * position is kept so that the validation after the parse (sbi_dk_validate, design.c) reports a
 * bad value at its key. Depends on design_impl.h, design.h, yamlutil.h (libyaml). */
#include "sabot/design.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/yamlutil.h"
#include "kernel/design_impl.h"

typedef struct pctx {
    sb_design *d;
    key_pos pos[DK_MAX_KEYS];
    double fileval[DK_MAX_KEYS]; /* numbers as written in the file */
    int seen[DK_MAX_KEYS];
    char *err;
    size_t errlen;
} pctx;

/* Allowed words of section sec: its keys and its subsections. */
static void allowed_words(const char *sec, const char **words, size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; i < sbi_dk_nkeys && n + 1 < cap; i++)
        if (sbi_dk_is_child_of(sbi_dk_keys[i].path, sec))
            words[n++] = sbi_dk_leaf(sbi_dk_keys[i].path);
    for (size_t i = 0; i < sbi_dk_nsections && n + 1 < cap; i++)
        if (sbi_dk_is_child_of(sbi_dk_sections[i].path, sec))
            words[n++] = sbi_dk_leaf(sbi_dk_sections[i].path);
    if (sec[0] == '\0' && n + 1 < cap) words[n++] = "description";
    words[n] = NULL;
}

static int parse_key(pctx *c, size_t i, sb_ynode val)
{
    const design_key *k = &sbi_dk_keys[i];
    sb_design *d = c->d;
    double x;
    long l;
    int rc = SB_OK, b = 0, idx = 0;
    switch (k->type) {
    case K_REAL:
        if ((k->flags & KF_AUTO) && sb_ynode_scalar(val) &&
            strcmp(sb_ynode_scalar(val), "auto") == 0) {
            c->fileval[i] = SB_AUTO;
            *real_field(d, k) = SB_AUTO;
            break;
        }
        rc = sb_ynode_number(val, k->path, &x, c->err, c->errlen);
        if (rc != SB_OK && (k->flags & KF_AUTO) && sb_ynode_present(val)) {
            char range[96];
            sbi_dk_range_text(range, sizeof range, k);
            return sb_yerr(val, k->path, c->err, c->errlen,
                           "expected a number or the word auto (allowed: %s)", range);
        }
        if (rc != SB_OK) break;
        if (holds_auto(k, x * k->scale)) {
            /* a number that would read as the auto sentinel (-1000 mm) is out of range */
            char range[96];
            sbi_dk_range_text(range, sizeof range, k);
            return sb_yerr(val, k->path, c->err, c->errlen, "%g is out of range (allowed: %s)", x,
                           range);
        }
        if ((k->flags & KF_ZERO_UNSET) && x == 0.0) {
            char range[96];
            sbi_dk_range_text(range, sizeof range, k);
            return sb_yerr(val, k->path, c->err, c->errlen,
                           "0 is not allowed; leave the key out to leave it unset (allowed: %s)",
                           range);
        }
        c->fileval[i] = x;
        *real_field(d, k) = x * k->scale;
        break;
    case K_INT:
    case K_LONG: {
        long lo =
            isfinite(k->lo) ? (long)ceil(k->lo) : (k->type == K_INT ? (long)INT_MIN : LONG_MIN);
        long hi =
            isfinite(k->hi) ? (long)floor(k->hi) : (k->type == K_INT ? (long)INT_MAX : LONG_MAX);
        rc = sb_ynode_integer(val, k->path, lo, hi, &l, c->err, c->errlen);
        if (rc != SB_OK) break;
        if (k->type == K_INT)
            *int_field(d, k) = (int)l;
        else
            *long_field(d, k) = l;
        c->fileval[i] = (double)l;
        break;
    }
    case K_BOOL:
        rc = sb_ynode_bool(val, k->path, &b, c->err, c->errlen);
        if (rc == SB_OK) *int_field(d, k) = b;
        break;
    case K_ENUM:
        rc = sb_ynode_enum(val, k->path, k->words, &idx, c->err, c->errlen);
        if (rc == SB_OK) *int_field(d, k) = idx;
        break;
    case K_STRING:
        rc = sb_ynode_string(val, k->path, d->name, sizeof d->name, c->err, c->errlen);
        break;
    }
    if (rc != SB_OK) return rc;
    c->seen[i] = 1;
    c->pos[i].line = sb_ynode_line(val);
    c->pos[i].col = sb_ynode_col(val);
    return SB_OK;
}

static int parse_section(pctx *c, sb_ynode map, const char *sec)
{
    const char *words[64];
    allowed_words(sec, words, sizeof words / sizeof words[0]);
    int rc = sb_ymap_check_keys(map, words, sec, c->err, c->errlen);
    if (rc != SB_OK) return rc;
    /* "description" is a free comment of the file, checked for type and not stored. */
    if (sec[0] == '\0') {
        char desc[4096];
        rc = sb_yget_string_opt(map, "description", "", desc, sizeof desc, c->err, c->errlen);
        if (rc != SB_OK) return rc;
    }
    for (size_t i = 0; i < sbi_dk_nkeys; i++) {
        if (!sbi_dk_is_child_of(sbi_dk_keys[i].path, sec)) continue;
        sb_ynode val = sb_ymap_get(map, sbi_dk_leaf(sbi_dk_keys[i].path));
        if (!sb_ynode_present(val)) {
            if (sbi_dk_keys[i].flags & KF_REQUIRED)
                return sb_yerr(map, sbi_dk_keys[i].path, c->err, c->errlen,
                               "missing required field");
            continue;
        }
        rc = parse_key(c, i, val);
        if (rc != SB_OK) return rc;
    }
    for (size_t i = 0; i < sbi_dk_nsections; i++) {
        const design_section *s = &sbi_dk_sections[i];
        if (!sbi_dk_is_child_of(s->path, sec)) continue;
        sb_ynode sub = sb_ymap_get(map, sbi_dk_leaf(s->path));
        if (!sb_ynode_present(sub)) {
            if (s->required)
                return sb_yerr(map, s->path, c->err, c->errlen, "missing required section");
            continue;
        }
        if (!sb_ynode_is_map(sub))
            return sb_yerr(sub, s->path, c->err, c->errlen,
                           "expected a section (a mapping of keys), found %s", sb_ynode_kind(sub));
        if (s->flagged) *(int *)(void *)((char *)c->d + s->flag_off) = 1;
        rc = parse_section(c, sub, s->path);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}

static int parse_doc(sb_yaml_doc *doc, sb_design *d, char *err, size_t errlen)
{
    pctx *c = calloc(1, sizeof *c);
    if (!c)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", sb_yaml_name(doc));
    c->d = d;
    c->err = err;
    c->errlen = errlen;
    sb_design_defaults(d);
    d->name[0] = '\0';
    snprintf(d->source, sizeof d->source, "%s", sb_yaml_name(doc));
    sb_ynode root = sb_yaml_root(doc);
    int rc;
    if (!sb_ynode_is_map(root))
        rc = sb_yerr(root, "document", err, errlen,
                     "expected a design (a mapping of sections), found %s", sb_ynode_kind(root));
    else
        rc = parse_section(c, root, "");
    if (rc == SB_OK) {
        for (size_t i = 0; i < sbi_dk_nkeys; i++) {
            if ((sbi_dk_keys[i].flags & KF_RING_HEIGHT) && !c->seen[i]) {
                const design_key *rb = sbi_dk_find("geometry.bore_radius_mm");
                const design_key *rs = sbi_dk_find("geometry.scoop.radius_mm");
                *real_field(d, &sbi_dk_keys[i]) =
                    sbi_dk_ring_height(c->fileval[rb - sbi_dk_keys], c->fileval[rs - sbi_dk_keys]);
            }
        }
        vctx v = {sb_yaml_name(doc), c->pos, err, errlen};
        rc = sbi_dk_validate(d, &v);
    }
    free(c);
    return rc;
}

int sb_design_load(const char *path, sb_design *d, char *err, size_t errlen)
{
    sb_yaml_doc *doc;
    int rc = sb_yaml_load_file(path, &doc, err, errlen);
    if (rc != SB_OK) return rc;
    rc = parse_doc(doc, d, err, errlen);
    sb_yaml_free(doc);
    return rc;
}

int sb_design_load_string(const char *text, const char *name, sb_design *d, char *err,
                          size_t errlen)
{
    sb_yaml_doc *doc;
    int rc = sb_yaml_load_string(text, name, &doc, err, errlen);
    if (rc != SB_OK) return rc;
    rc = parse_doc(doc, d, err, errlen);
    sb_yaml_free(doc);
    return rc;
}
