/* design.c: the defaults of a design, its check and its keys by path (see design.h); design
 * files are read by design_parse.c and written by design_write.c.
 *
 * Everything walks the one key table (design_keys.c) through the key-table engine
 * (core/keytable.h): the defaults are its rows' (sb_keytable_defaults), the check is
 * sb_keytable_check (each key in its range, in file order) with the relations between keys as
 * its hook, and get/set by key path are the engine's row values. The check applies to a
 * design read from a file (located at its keys) and to one built or changed in code alike,
 * and the kernel makes it before every run (sb_run), so the physics below (geometry.c) keeps
 * only the geometric margins: the relations the section needs (r_p < r_s < R_b, the scoop and
 * the cavity lie on the petal...) are geometry.c's sb_petal_margins, reported here at the file
 * position of their key, interleaved with the ranges in file order.
 * The launch section's relations to the petal are launch.c's input check on the built petal
 * (rel_launch). Depends on design_impl.h, design.h, geometry.h, launch.h, keytable.h, units.h,
 * yamlutil.h (sb_suggest). */
#include "sabot/design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/yamlutil.h"
#include "kernel/design_impl.h"
#include "sabot/geometry.h"
#include "sabot/launch.h"
#include "sabot/units.h"
#include "core/numloc.h"

/* ---- defaults ---- */

void sb_design_defaults(sb_design *d)
{
    memset(d, 0, sizeof *d);
    snprintf(d->name, sizeof d->name, "default");
    sb_keytable_defaults(&sbi_design_table, d);
    d->geom.chamfer_height = sbi_dk_ring_height(sbi_dk_find("geometry.bore_radius_mm")->def,
                                                sbi_dk_find("geometry.scoop.radius_mm")->def);
}

/* ---- validation ---- */

/* What the check's hook needs beside the design: its geometric margins, computed once, and
 * those not met (usually none). */
typedef struct relctx {
    const sb_design *d;
    const sb_margins *ms;
    int unmet[SB_NMARGINS], nunmet;
} relctx;

/* Relations between fields. The geometric ones are geometry.c's margins (sb_petal_margins,
 * the same test sb_petal_build and the objective apply): each is reported at its key, right
 * after the range check of the last key it depends on (its `after`), once that key and every
 * key before it in the table are in range, so the first error reported is the first one in
 * file order. The explicit mass properties' relations are design.c's own (the section does not
 * depend on them). */

#define REL_FAIL(key, ...) sb_keytable_fail(&sbi_design_table, c, key, err, errlen, __VA_ARGS__)

static int rel_cg_axial(const sb_design *d, const sb_keycheck *c, char *err, size_t errlen)
{
    if (d->mass.xi_cg <= d->geom.L) return SB_OK;
    return REL_FAIL("mass.explicit.xi_cg_mm", "%g is not on the petal (allowed: [0, %g])",
                    d->mass.xi_cg * SB_MM_PER_M, d->geom.L * SB_MM_PER_M);
}

static int rel_cg_radial(const sb_design *d, const sb_keycheck *c, char *err, size_t errlen)
{
    const sb_geometry *g = &d->geom;
    if (d->mass.r_cg >= g->r_p && d->mass.r_cg <= g->R_b) return SB_OK;
    return REL_FAIL("mass.explicit.r_cg_mm",
                    "%g is not between the projectile and the bore (allowed: [%g, %g])",
                    d->mass.r_cg * SB_MM_PER_M, g->r_p * SB_MM_PER_M, g->R_b * SB_MM_PER_M);
}

/* The output samples a run keeps (run.until_downrange_m / run.output_interval_m): at most this
 * many, about 15 MB of samples and 20 MB of trajectory.csv (the shipped designs keep 600). */
#define MAX_SAMPLES 100000

static int rel_samples(const sb_design *d, const sb_keycheck *c, char *err, size_t errlen)
{
    double n = d->run.until_downrange / d->run.output_interval;
    if (n <= MAX_SAMPLES) return SB_OK;
    return REL_FAIL("run.output_interval_m",
                    "%g m gives %.3g output samples over run.until_downrange_m = %g m (allowed: "
                    "at most %d samples, an interval >= %g m)",
                    d->run.output_interval, n, d->run.until_downrange, MAX_SAMPLES,
                    d->run.until_downrange / MAX_SAMPLES);
}

/* The launch section against the petal it loads (the grooves on its inner face, the petals
 * not overlapping, the load-introduction length within it): launch.c's own input check
 * (sb_launch_validate) on the built petal, its message "launch.KEY = VALUE: what" reported at
 * KEY. Checked after the section's last key, when the geometric margins are met (else the
 * petal cannot be built, and the margin's error comes first). */
static int rel_launch(const sb_design *d, const sb_keycheck *c, char *err, size_t errlen)
{
    const relctx *v = c->user;
    if (!d->launch.has_launch || v->nunmet > 0) return SB_OK;
    sb_petal *p = malloc(sizeof *p);
    if (!p) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    char msg[512];
    sb_launch_in in;
    int rc = sb_petal_build(d, p, msg, sizeof msg);
    if (rc == SB_OK) {
        sb_launch_from_design(d, p, &in);
        rc = sb_launch_validate(p, &in, msg, sizeof msg);
    }
    free(p);
    if (rc == SB_OK) return SB_OK;
    if (rc != SB_ERR_INPUT) return sb_fail(err, errlen, rc, "%s", msg);
    /* "launch.KEY = VALUE: what" or "launch.KEY: what": located at KEY, as "VALUE: what" */
    char key[96];
    size_t n = strcspn(msg, " :");
    if (n >= sizeof key) n = 0;
    memcpy(key, msg, n);
    key[n] = '\0';
    if (!sbi_dk_find(key)) return REL_FAIL("launch.base_pressure_MPa", "%s", msg);
    const char *what = msg + n;
    if (!strncmp(what, " = ", 3))
        what += 3;
    else if (!strncmp(what, ": ", 2))
        what += 2;
    return REL_FAIL(key, "%s", what);
}

typedef int (*relation_fn)(const sb_design *d, const sb_keycheck *c, char *err, size_t errlen);

static const struct {
    const char *after; /* key path the relation is checked after */
    relation_fn check;
} relations[] = {
    {"mass.explicit.xi_cg_mm", rel_cg_axial},
    {"mass.explicit.r_cg_mm", rel_cg_radial},
    {"launch.petals", rel_launch},
    {"run.output_interval_m", rel_samples},
};

/* The check's hook after row i: the first geometric margin not met among those checked after
 * it, then the relations checked after it. */
static int after_key(const sb_keytable *t, size_t i, const void *obj, const sb_keycheck *c,
                     char *err, size_t errlen)
{
    const relctx *v = c->user;
    const char *path = t->keys[i].path;
    (void)obj;
    for (int u = 0; u < v->nunmet; u++) {
        const sb_margin *g = &v->ms->m[v->unmet[u]];
        if (strcmp(g->after, path) != 0) continue;
        char msg[512];
        sb_margin_message(v->d, v->ms, (sb_margin_id)v->unmet[u], msg, sizeof msg);
        return REL_FAIL(g->key, "%s", msg);
    }
    for (size_t r = 0; r < sizeof relations / sizeof relations[0]; r++) {
        /* the first letter first: this runs for every row of every check, before every run */
        if (relations[r].after[0] != path[0] || strcmp(relations[r].after, path) != 0) continue;
        int rc = relations[r].check(v->d, c, err, errlen);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}

int sbi_design_check(const sb_design *d, const char *where, const sb_ynode *at, char *err,
                     size_t errlen)
{
    sb_margins ms;
    relctx v = {.d = d, .ms = &ms};
    sb_keycheck c = {where, "", at, after_key, &v};
    if (d->name[0] == '\0')
        return sb_keytable_fail(&sbi_design_table, &c, "name", err, errlen,
                                "empty (allowed: a non-empty string)");
    /* the name goes into tables: a line break or a '|' would break a row */
    for (const char *p = d->name; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f || *p == '|')
            return sb_keytable_fail(&sbi_design_table, &c, "name", err, errlen,
                                    "holds %s (allowed: one line of text without '|', which "
                                    "would break the comparison table)",
                                    *p == '|' ? "'|'" : "a line break or control character");
    sb_petal_margins(d, &ms);
    for (int m = 0; m < SB_NMARGINS; m++)
        if (!ms.m[m].met) v.unmet[v.nunmet++] = m;
    return sb_keytable_check(&sbi_design_table, d, &c, err, errlen);
}

int sb_design_validate(const sb_design *d, char *err, size_t errlen)
{
    char named[SB_NAME_MAX + 16];
    if (d->source[0]) return sbi_design_check(d, d->source, NULL, err, errlen);
    snprintf(named, sizeof named, "design '%s'", d->name);
    return sbi_design_check(d, named, NULL, err, errlen);
}

/* ---- keys by path ---- */

static int design_check_range_in_c(const char *key, double value, char *err, size_t errlen)
{
    const sb_key *k = sbi_dk_find(key);
    if (!k || !sb_key_is_number(k))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: not a numeric design parameter",
                       key ? key : "(null)");
    return sb_key_check_value(k, value, err, errlen);
}

int sb_design_check_range(const char *key, double value, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, design_check_range_in_c(key, value, err, errlen));
}

int sb_design_key_is_integer(const char *key)
{
    const sb_key *k = sbi_dk_find(key);
    return k && (k->type == SB_KEY_TYPE_INT || k->type == SB_KEY_TYPE_LONG);
}

int sb_design_get_number(const sb_design *d, const char *key, double *value)
{
    const sb_key *k = sbi_dk_find(key);
    if (!k) return SB_ERR_INPUT;
    return sb_key_get_number(k, d, value);
}

int sb_design_set_number(sb_design *d, const char *key, double value, char *err, size_t errlen)
{
    const sb_key *k = sbi_dk_find(key);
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
    return sb_keytable_set_number(&sbi_design_table, k, d, value, err, errlen);
}

static int design_set_text_in_c(sb_design *d, const char *key, const char *text, char *err,
                                size_t errlen)
{
    const sb_key *k = sbi_dk_find(key);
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
    return sb_keytable_set_text(&sbi_design_table, k, d, text, err, errlen);
}

int sb_design_set_text(sb_design *d, const char *key, const char *text, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, design_set_text_in_c(d, key, text, err, errlen));
}

static int design_get_text_in_c(const sb_design *d, const char *key, char *buf, size_t len)
{
    const sb_key *k = sbi_dk_find(key);
    if (!k) return SB_ERR_INPUT;
    return sb_key_get_text(k, d, buf, len);
}

int sb_design_get_text(const sb_design *d, const char *key, char *buf, size_t len)
{
    SBI_IN_C_NUMBERS(int, design_get_text_in_c(d, key, buf, len));
}
