/* design.c: the defaults of a design, its physical checks and its numeric parameters by key
 * path (see design.h); design files are read by design_parse.c and written by design_write.c.
 *
 * Every check walks the key table (design_keys.c): each key in its range, in file order. The
 * relations between fields that the section needs (r_p < r_s < R_b, the scoop and the cavity
 * lie on the petal...) are geometry.c's margins (sb_petal_margins), reported here at the file
 * position of their key; sbi_dk_validate() interleaves them with the ranges in file order.
 * Any key, numeric or not, is also set and read as the text a file holds (sb_design_set_text).
 * Depends on design_impl.h, design.h, geometry.h, units.h, yamlutil.h (sb_suggest). */
#include "sabot/design.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/yamlutil.h"
#include "kernel/design_impl.h"
#include "sabot/geometry.h"
#include "sabot/units.h"

/* ---- defaults ---- */

static void set_default(sb_design *d, const design_key *k)
{
    switch (k->type) {
    case K_REAL:
        *real_field(d, k) = holds_auto(k, k->def) ? SB_AUTO : k->def * k->scale;
        break;
    case K_INT:
    case K_BOOL:
    case K_ENUM:
        *int_field(d, k) = (int)k->def;
        break;
    case K_LONG:
        *long_field(d, k) = (long)k->def;
        break;
    case K_STRING:
        break;
    }
}

void sb_design_defaults(sb_design *d)
{
    memset(d, 0, sizeof *d);
    snprintf(d->name, sizeof d->name, "default");
    for (size_t i = 0; i < sbi_dk_nkeys; i++)
        set_default(d, &sbi_dk_keys[i]);
    d->geom.chamfer_height = sbi_dk_ring_height(sbi_dk_find("geometry.bore_radius_mm")->def,
                                                sbi_dk_find("geometry.scoop.radius_mm")->def);
}

/* ---- validation ---- */

/* "WHERE:LINE:COL: error: FIELD: message", the position being that of field's value. */
__attribute__((format(printf, 3, 4))) static int verr(const vctx *v, const char *field,
                                                      const char *fmt, ...)
{
    if (!v->err || v->errlen == 0) return SB_ERR_INPUT;
    const design_key *k = sbi_dk_find(field);
    const key_pos *p = (k && v->pos) ? &v->pos[k - sbi_dk_keys] : NULL;
    int n;
    if (p && p->line > 0)
        n = snprintf(v->err, v->errlen, "%s:%d:%d: error: %s: ", v->where, p->line, p->col, field);
    else
        n = snprintf(v->err, v->errlen, "%s: error: %s: ", v->where, field);
    if (n >= 0 && (size_t)n < v->errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(v->err + n, v->errlen - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return SB_ERR_INPUT;
}

/* Relations between fields. The geometric ones are geometry.c's margins (sb_petal_margins,
 * the same test sb_petal_build and the objective apply): each is reported at its key, right
 * after the range check of the last key it depends on (its `after`), once that key and every
 * key before it in the table are in range, so the first error reported is the first one in
 * file order. The explicit mass properties' relations are design.c's own (the section does not
 * depend on them). */

static int rel_cg_axial(const sb_design *d, const vctx *v)
{
    if (d->mass.xi_cg <= d->geom.L) return SB_OK;
    return verr(v, "mass.explicit.xi_cg_mm", "%g is not on the petal (allowed: [0, %g])",
                d->mass.xi_cg * SB_MM_PER_M, d->geom.L * SB_MM_PER_M);
}

static int rel_cg_radial(const sb_design *d, const vctx *v)
{
    const sb_geometry *g = &d->geom;
    if (d->mass.r_cg >= g->r_p && d->mass.r_cg <= g->R_b) return SB_OK;
    return verr(v, "mass.explicit.r_cg_mm",
                "%g is not between the projectile and the bore (allowed: [%g, %g])",
                d->mass.r_cg * SB_MM_PER_M, g->r_p * SB_MM_PER_M, g->R_b * SB_MM_PER_M);
}

/* The output samples a run keeps (run.until_downrange_m / run.output_interval_m): at most this
 * many, about 15 MB of samples and 20 MB of trajectory.csv (the shipped designs keep 600). */
#define MAX_SAMPLES 100000

static int rel_samples(const sb_design *d, const vctx *v)
{
    double n = d->run.until_downrange / d->run.output_interval;
    if (n <= MAX_SAMPLES) return SB_OK;
    return verr(v, "run.output_interval_m",
                "%g m gives %.3g output samples over run.until_downrange_m = %g m (allowed: at "
                "most %d samples, an interval >= %g m)",
                d->run.output_interval, n, d->run.until_downrange, MAX_SAMPLES,
                d->run.until_downrange / MAX_SAMPLES);
}

typedef int (*relation_fn)(const sb_design *d, const vctx *v);

static const struct {
    const char *after; /* key path the relation is checked after */
    relation_fn check;
} relations[] = {
    {"mass.explicit.xi_cg_mm", rel_cg_axial},
    {"mass.explicit.r_cg_mm", rel_cg_radial},
    {"run.output_interval_m", rel_samples},
};

/* The first geometric margin not met among those checked after key `after`. */
static int check_margins(const sb_design *d, const sb_margins *ms, const char *after, const vctx *v)
{
    for (int i = 0; i < SB_NMARGINS; i++) {
        const sb_margin *m = &ms->m[i];
        if (m->met || strcmp(m->after, after) != 0) continue;
        char msg[512];
        sb_margin_message(d, ms, (sb_margin_id)i, msg, sizeof msg);
        return verr(v, m->key, "%s", msg);
    }
    return SB_OK;
}

/* The table's ranges and the relations, in table order (see design_impl.h). */
int sbi_dk_validate(const sb_design *d, const vctx *v)
{
    char range[96];
    if (d->name[0] == '\0') return verr(v, "name", "empty (allowed: a non-empty string)");
    /* the name goes into tables: a line break or a '|' would break a row */
    for (const char *c = d->name; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f || *c == '|')
            return verr(v, "name",
                        "holds %s (allowed: one line of text without '|', which would break "
                        "the comparison table)",
                        *c == '|' ? "'|'" : "a line break or control character");
    sb_margins ms;
    sb_petal_margins(d, &ms);
    for (size_t i = 0; i < sbi_dk_nkeys; i++) {
        const design_key *k = &sbi_dk_keys[i];
        if (!is_numeric(k) || !sbi_dk_active(d, k)) continue;
        double x = k->type == K_REAL  ? real_value(d, k)
                   : k->type == K_INT ? (double)int_value(d, k)
                                      : (double)long_value(d, k);
        if ((k->flags & KF_ZERO_UNSET) && x == 0.0) continue;
        if (k->type == K_REAL && holds_auto(k, x)) continue;
        if (!sbi_dk_in_range(x, k)) {
            sbi_dk_range_text(range, sizeof range, k);
            if (!isfinite(x)) return verr(v, k->path, "not a finite number (allowed: %s)", range);
            return verr(v, k->path, "%g is out of range (allowed: %s)", x / k->scale, range);
        }
        int rc = check_margins(d, &ms, k->path, v);
        if (rc != SB_OK) return rc;
        for (size_t r = 0; r < sizeof relations / sizeof relations[0]; r++) {
            if (strcmp(relations[r].after, k->path) != 0) continue;
            rc = relations[r].check(d, v);
            if (rc != SB_OK) return rc;
        }
    }
    return SB_OK;
}

int sb_design_validate(const sb_design *d, char *err, size_t errlen)
{
    char where[SB_PATH_MAX + SB_NAME_MAX];
    if (d->source[0])
        snprintf(where, sizeof where, "%s", d->source);
    else
        snprintf(where, sizeof where, "design '%s'", d->name);
    vctx v = {where, NULL, err, errlen};
    return sbi_dk_validate(d, &v);
}

/* ---- numeric parameters by key path ---- */

int sb_design_check_range(const char *key, double value, char *err, size_t errlen)
{
    const design_key *k = key ? sbi_dk_find(key) : NULL;
    if (!k || !is_numeric(k))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a numeric design parameter",
                       key ? key : "(null)");
    if (sbi_dk_in_range(value * k->scale, k)) return SB_OK;
    char range[96];
    sbi_dk_range_text(range, sizeof range, k);
    return sb_fail(err, errlen, SB_ERR_INPUT, "%g out of range (allowed: %s, as %s)", value, range,
                   k->path);
}

int sb_design_key_is_integer(const char *key)
{
    const design_key *k = key ? sbi_dk_find(key) : NULL;
    return k && (k->type == K_INT || k->type == K_LONG);
}

int sb_design_get_number(const sb_design *d, const char *key, double *value)
{
    const design_key *k = key ? sbi_dk_find(key) : NULL;
    if (!k || !is_numeric(k)) return SB_ERR_INPUT;
    switch (k->type) {
    case K_REAL:
        *value = holds_auto(k, real_value(d, k)) ? SB_AUTO
                                                 : sbi_dk_file_value(real_value(d, k), k->scale);
        break;
    case K_INT:
        *value = int_value(d, k);
        break;
    default:
        *value = (double)long_value(d, k);
        break;
    }
    return SB_OK;
}

int sb_design_set_number(sb_design *d, const char *key, double value, char *err, size_t errlen)
{
    const design_key *k = key ? sbi_dk_find(key) : NULL;
    if (!k) {
        const char *near = key ? sb_suggest(key, sb_design_number_keys()) : NULL;
        if (near)
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: unknown design parameter: did you mean '%s'?", key, near);
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: unknown design parameter (allowed: the numeric keys of a design file, "
                       "e.g. geometry.scoop.position_mm)",
                       key ? key : "(null)");
    }
    if (!is_numeric(k))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: not a numeric parameter (allowed: numeric keys only)", key);
    if (!isfinite(value))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %g is not a finite number", key, value);
    if (k->type != K_REAL) {
        double lim = k->type == K_INT ? (double)INT_MAX : 9.2e18;
        if (value != floor(value) || fabs(value) > lim)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %.17g is not an integer", key, value);
    }
    switch (k->type) {
    case K_REAL:
        *real_field(d, k) = holds_auto(k, value) ? SB_AUTO : value * k->scale;
        break;
    case K_INT:
        *int_field(d, k) = (int)value;
        break;
    default:
        *long_field(d, k) = (long)value;
        break;
    }
    const design_section *s = sbi_dk_section_of(k->path);
    if (s && s->flagged) *(int *)(void *)((char *)d + s->flag_off) = 1;
    return SB_OK;
}

/* ---- any key by path, as text ---- */

static int same_word_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if ((*a | 0x20) != (*b | 0x20)) return 0;
    return *a == *b;
}

/* "cg, heel, contact" */
static void word_list(const char *const *words, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; words[i]; i++) {
        int w = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", words[i]);
        if (w < 0 || (size_t)w >= len - used) break;
        used += (size_t)w;
    }
}

int sb_design_set_text(sb_design *d, const char *key, const char *text, char *err, size_t errlen)
{
    const design_key *k = key ? sbi_dk_find(key) : NULL;
    if (!k) {
        const char *near = key ? sb_suggest(key, sb_design_keys()) : NULL;
        if (near)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: unknown design key: did you mean '%s'?",
                           key, near);
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: unknown design key (allowed: the keys of a design file, e.g. "
                       "run.mode)",
                       key ? key : "(null)");
    }
    if (is_numeric(k)) {
        if (!strcmp(text, "auto") && (k->flags & KF_AUTO))
            return sb_design_set_number(d, key, SB_AUTO, err, errlen);
        char *end = NULL;
        double v = strtod(text, &end);
        if (end == text || *end)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: '%s' is not a number%s", key, text,
                           (k->flags & KF_AUTO) ? " or auto" : "");
        return sb_design_set_number(d, key, v, err, errlen);
    }
    char words[256];
    switch (k->type) {
    case K_BOOL: {
        int b = same_word_nocase(text, "true") || same_word_nocase(text, "yes");
        if (!b && !same_word_nocase(text, "false") && !same_word_nocase(text, "no"))
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: '%s' is not a boolean (allowed: true, false, yes, no)", key, text);
        *int_field(d, k) = b;
        break;
    }
    case K_ENUM: {
        int idx = -1;
        for (int i = 0; k->words[i]; i++)
            if (!strcmp(text, k->words[i])) idx = i;
        if (idx < 0) {
            word_list(k->words, words, sizeof words);
            const char *near = sb_suggest(text, k->words);
            if (near)
                return sb_fail(err, errlen, SB_ERR_INPUT,
                               "%s: unknown value '%s', did you mean '%s'? (allowed: %s)", key,
                               text, near, words);
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: unknown value '%s' (allowed: %s)", key,
                           text, words);
        }
        *int_field(d, k) = idx;
        break;
    }
    default: /* K_STRING: the name */
        if (!text[0] || strlen(text) >= sizeof d->name)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s (allowed: 1 .. %d characters)", key,
                           text[0] ? "too long" : "empty", SB_NAME_MAX - 1);
        snprintf(d->name, sizeof d->name, "%s", text);
        break;
    }
    const design_section *s = sbi_dk_section_of(k->path);
    if (s && s->flagged) *(int *)(void *)((char *)d + s->flag_off) = 1;
    return SB_OK;
}

int sb_design_get_text(const sb_design *d, const char *key, char *buf, size_t len)
{
    const design_key *k = key ? sbi_dk_find(key) : NULL;
    if (!k) return SB_ERR_INPUT;
    double v = 0.0;
    switch (k->type) {
    case K_BOOL:
        snprintf(buf, len, "%s", int_value(d, k) ? "true" : "false");
        break;
    case K_ENUM:
        snprintf(buf, len, "%s", k->words[int_value(d, k)]);
        break;
    case K_STRING:
        snprintf(buf, len, "%s", d->name);
        break;
    default:
        sb_design_get_number(d, key, &v);
        if (holds_auto(k, v))
            snprintf(buf, len, "auto");
        else
            sbi_dk_format_exact(buf, len, v);
        break;
    }
    return SB_OK;
}
