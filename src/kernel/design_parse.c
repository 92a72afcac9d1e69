/* design_parse.c: design files (designs/NAME.yaml) to sb_design (sb_design_load, see
 * design.h). The key-table engine reads the file against the design's table (design_keys.c,
 * sb_keytable_read: each section checked for unknown keys, then its keys in table order, then
 * its subsections; integers in their ranges, every other number's range left to the check);
 * flight.velocity_mps, in place of flight.mach, becomes the Mach number V / sqrt(gamma R T_inf);
 * the ring's default chamfer height follows from the file's radii; then the check of the
 * whole design (sbi_design_check, design.c) reports a bad value or relation at its key's
 * position, which the reader kept (a Mach number above its range that reads as a velocity asks
 * "did you mean flight.velocity_mps?"). Depends on design_impl.h, design.h, keytable.h,
 * yamlutil.h (libyaml). */
#include "sabot/design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/keytable.h"
#include "core/yamlutil.h"
#include "kernel/design_impl.h"
#include "core/numloc.h"

/* The number a required key of the file holds, as written (file units). */
static double file_number(const sb_ynode *at, const char *path)
{
    const sb_key *k = sbi_dk_find(path);
    double x = 0;
    char e[8];
    sb_ynode_number(at[k - sbi_design_table.keys], path, &x, e, sizeof e);
    return x;
}

/* ---- the flight condition by velocity ---- */

/* Row index of path in the design's table. */
static size_t row_of(const char *path)
{
    return (size_t)(sb_keytable_find(&sbi_design_table, path) - sbi_design_table.keys);
}

/* The free stream's speed of sound sqrt(gamma R T_inf) (m/s) when gamma, R and T_inf are in
 * their ranges (else 0: their own check reports them). */
static double sound_speed(const sb_design *d)
{
    char e[8];
    if (sb_design_check_range("flight.gamma", d->flight.gamma, e, sizeof e) ||
        sb_design_check_range("flight.R_J_kgK", d->flight.R_gas, e, sizeof e) ||
        sb_design_check_range("flight.T_inf_K", d->flight.T_inf, e, sizeof e))
        return 0.0;
    return sqrt(d->flight.gamma * d->flight.R_gas * d->flight.T_inf);
}

/* flight.mach, or flight.velocity_mps in its place (exactly one of them): the Mach number
 * V / a_inf of the velocity, refused at the velocity's position when it is outside the Mach
 * number's range; the Mach number's position is then the velocity's (at[]), for the check. */
static int flight_velocity(sb_ynode root, sb_design *d, sb_ynode *at, char *err, size_t errlen)
{
    size_t mi = row_of("flight.mach"), vi = row_of("flight.velocity_mps");
    const sb_key *km = &sbi_design_table.keys[mi];
    if (!sb_ynode_present(at[vi])) {
        if (sb_ynode_present(at[mi])) return SB_OK;
        return sb_yerr(sb_ymap_get(root, "flight"), "flight.mach", err, errlen,
                       "missing required field (allowed: flight.mach, or flight.velocity_mps)");
    }
    if (sb_ynode_present(at[mi]))
        return sb_yerr(at[vi], "flight.velocity_mps", err, errlen,
                       "given with flight.mach (line %d) (allowed: one of them; the Mach number "
                       "is the velocity over the free stream's speed of sound)",
                       sb_ynode_line(at[mi]));
    double v;
    int rc = sb_ynode_number(at[vi], "flight.velocity_mps", &v, err, errlen);
    if (rc) return rc;
    double a = sound_speed(d);
    at[mi] = at[vi];
    if (a <= 0.0) return SB_OK; /* gamma, R or T_inf out of range: the check says which */
    char e2[8];
    if (sb_key_check_value(km, v / a, e2, sizeof e2) == SB_OK) {
        d->flight.mach = v / a;
        return SB_OK;
    }
    return sb_yerr(at[vi], "flight.velocity_mps", err, errlen,
                   "%g m/s is Mach %.4g at T_inf = %g K (a_inf = %.2f m/s) (allowed: above %.1f "
                   "and at most %.1f m/s here, Mach (%g, %g])",
                   v, v / a, d->flight.T_inf, a, km->lo * a, km->hi * a, km->lo, km->hi);
}

/* A Mach number above its range that reads as a velocity (Mach in range at this free stream)
 * gets the question at the end of the check's message. */
static void mach_hint(const sb_design *d, const sb_ynode *at, char *err, size_t errlen)
{
    const sb_key *km = &sbi_design_table.keys[row_of("flight.mach")];
    double a = sound_speed(d), m = d->flight.mach;
    char e2[8];
    if (!sb_ynode_present(at[row_of("flight.mach")]) || m <= km->hi || a <= 0.0 ||
        sb_key_check_value(km, m / a, e2, sizeof e2) != SB_OK || !strstr(err, ": flight.mach: "))
        return;
    size_t n = strlen(err);
    if (n < errlen)
        snprintf(err + n, errlen - n,
                 "; did you mean flight.velocity_mps: %g (Mach %.3g at T_inf = %g K)?", m, m / a,
                 d->flight.T_inf);
}

static int parse_doc(sb_yaml_doc *doc, sb_design *d, char *err, size_t errlen)
{
    const sb_keytable *t = &sbi_design_table;
    sb_ynode *at = calloc(t->nkeys, sizeof *at);
    if (!at)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", sb_yaml_name(doc));
    sb_design_defaults(d);
    d->name[0] = '\0';
    snprintf(d->source, sizeof d->source, "%s", sb_yaml_name(doc));
    sb_ynode root = sb_yaml_root(doc);
    int rc;
    if (!sb_ynode_is_map(root))
        rc = sb_yerr(root, "document", err, errlen,
                     "expected a design (a mapping of sections), found %s", sb_ynode_kind(root));
    else
        rc = sb_keytable_read(root, t, "", d, at, err, errlen);
    if (rc == SB_OK) rc = flight_velocity(root, d, at, err, errlen);
    if (rc == SB_OK) {
        /* a key of the full ring height by default: R_b - r_s of the file's radii */
        for (size_t i = 0; i < t->nkeys; i++)
            if ((t->keys[i].flags & DK_RING_HEIGHT) && !sb_ynode_present(at[i]))
                *(double *)(void *)((char *)d + t->keys[i].off) =
                    sbi_dk_ring_height(file_number(at, "geometry.bore_radius_mm"),
                                       file_number(at, "geometry.scoop.radius_mm"));
        rc = sbi_design_check(d, sb_yaml_name(doc), at, err, errlen);
        if (rc == SB_ERR_INPUT) mach_hint(d, at, err, errlen);
    }
    free(at);
    return rc;
}

static int design_load_in_c(const char *path, sb_design *d, char *err, size_t errlen)
{
    sb_yaml_doc *doc;
    int rc = sb_yaml_load_file(path, &doc, err, errlen);
    if (rc != SB_OK) return rc;
    rc = parse_doc(doc, d, err, errlen);
    sb_yaml_free(doc);
    return rc;
}

int sb_design_load(const char *path, sb_design *d, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, design_load_in_c(path, d, err, errlen));
}

static int design_load_string_in_c(const char *text, const char *name, sb_design *d, char *err,
                                   size_t errlen)
{
    sb_yaml_doc *doc;
    int rc = sb_yaml_load_string(text, name, &doc, err, errlen);
    if (rc != SB_OK) return rc;
    rc = parse_doc(doc, d, err, errlen);
    sb_yaml_free(doc);
    return rc;
}

int sb_design_load_string(const char *text, const char *name, sb_design *d, char *err,
                          size_t errlen)
{
    SBI_IN_C_NUMBERS(int, design_load_string_in_c(text, name, d, err, errlen));
}
