/* discard.c: the set-up of one discard (robust.h): the petals of a sabot at their azimuths,
 * each a copy of the design with its own values, and the dart. Keys are design keys
 * (sb_design_set_number) or the dart's; flight, the dart's radius and the dart are shared.
 * Depends on robust.h, design.h, units.h. */
#include "sabot/robust.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/yamlutil.h"
#include "sabot/units.h"

/* Slack of the overlap test n x sector <= 360 deg. */
#define OVERLAP_SLACK 1e-9

void sb_dart_resolve(const sb_dart *in, const sb_design *d, sb_dart *out)
{
    double r_p = d->geom.r_p;
    out->length = in->length > 0.0 ? in->length : SB_DART_LD_DEFAULT * 2.0 * r_p;
    out->mass =
        in->mass > 0.0 ? in->mass : SB_DART_DENSITY_DEFAULT * SB_PI * r_p * r_p * out->length;
}

int sb_discard_init(sb_discard *c, const sb_design *d, int npetals, sb_mode mode, char *err,
                    size_t errlen)
{
    memset(c, 0, sizeof *c);
    double sector = d->geom.sector;
    int n = npetals;
    if (n == 0) n = (int)floor(2.0 * SB_PI / sector + 0.5);
    if (n < 2 || n > SB_DISCARD_MAX_PETALS)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "petals: %d petals (from the sector angle %g deg when not given) "
                       "(allowed: 2 to %d)",
                       n, sector * SB_DEG_PER_RAD, SB_DISCARD_MAX_PETALS);
    if (n * sector > 2.0 * SB_PI * (1.0 + OVERLAP_SLACK))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "petals: %d petals of %g deg overlap (allowed: petals x "
                       "geometry.sector_angle_deg <= 360)",
                       n, sector * SB_DEG_PER_RAD);
    if (mode == SB_MODE_HEEL)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "mode: 'heel' puts no computed force on the dart (allowed: contact, cg)");
    c->npetals = n;
    for (int i = 0; i < n; i++) {
        c->azimuth[i] = 2.0 * SB_PI * (double)i / (double)n;
        c->petal[i] = *d;
        c->petal[i].run.mode = mode;
    }
    return SB_OK;
}

static const char *const gap_reaction_words[] = {"influence", "full", "none", NULL};

const char *sb_gap_reaction_name(sb_gap_reaction g)
{
    return (unsigned)g < 3u ? gap_reaction_words[g] : "?";
}

int sb_gap_reaction_parse(const char *s, sb_gap_reaction *g)
{
    for (int i = 0; gap_reaction_words[i]; i++)
        if (!strcmp(s, gap_reaction_words[i])) {
            *g = (sb_gap_reaction)i;
            return SB_OK;
        }
    return SB_ERR_INPUT;
}

static int is_dart_key(const char *key)
{
    return !strcmp(key, "dart.mass_kg") || !strcmp(key, "dart.length_mm");
}

int sb_discard_key_shared_only(const char *key)
{
    return !strncmp(key, "flight.", 7) || !strcmp(key, "geometry.projectile_radius_mm") ||
           !strncmp(key, "dart.", 5) || !strncmp(key, "run.", 4);
}

int sb_discard_set(sb_discard *c, int petal, const char *key, double value, char *err,
                   size_t errlen)
{
    if (petal >= c->npetals)
        return sb_fail(err, errlen, SB_ERR_INPUT, "petal %d: the discard has %d petals", petal + 1,
                       c->npetals);
    if (petal >= 0 && sb_discard_key_shared_only(key))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: shared by every petal (one dart in one air, one run setting), not "
                       "one petal's own",
                       key);
    if (is_dart_key(key)) {
        if (!(value > 0.0) || !isfinite(value))
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s = %g (allowed: > 0)", key, value);
        if (!strcmp(key, "dart.mass_kg"))
            c->dart.mass = value;
        else
            c->dart.length = value * SB_M_PER_MM;
        return SB_OK;
    }
    if (!strncmp(key, "dart.", 5))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "unknown key '%s' (allowed: dart.mass_kg, dart.length_mm)", key);
    double probe;
    if (sb_design_get_number(&c->petal[0], key, &probe) != SB_OK) {
        const char *s = sb_suggest(key, sb_design_number_keys());
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "unknown key '%s'%s%s%s (allowed: a numeric design key, dart.mass_kg, "
                       "dart.length_mm)",
                       key, s ? ": did you mean '" : "", s ? s : "", s ? "'?" : "");
    }
    int lo = petal < 0 ? 0 : petal, hi = petal < 0 ? c->npetals : petal + 1;
    for (int i = lo; i < hi; i++) {
        int rc = sb_design_set_number(&c->petal[i], key, value, err, errlen);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}

int sb_discard_get(const sb_discard *c, int petal, const char *key, double *value)
{
    if (petal < 0) petal = 0;
    if (petal >= c->npetals) return SB_ERR_INPUT;
    if (is_dart_key(key)) {
        sb_dart d;
        sb_dart_resolve(&c->dart, &c->petal[0], &d);
        *value = !strcmp(key, "dart.mass_kg") ? d.mass : d.length * SB_MM_PER_M;
        return SB_OK;
    }
    return sb_design_get_number(&c->petal[petal], key, value);
}
