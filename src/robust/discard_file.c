/* discard_file.c: discard set-ups (robust.h): their defaults, the perturbation file's sections
 * (discard, dart, shared, petal; also read by uncertainty files) and the discard a set-up makes
 * of a design. Depends on robust_impl.h, core/keytable.h, core/yamlutil.h, design.h, units.h. */
#include "robust/robust_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/keytable.h"
#include "sabot/units.h"
#include "core/numloc.h"

void sb_discard_setup_defaults(sb_discard_setup *s)
{
    memset(s, 0, sizeof *s);
    s->mode = SB_MODE_CONTACT;
    s->output_interval = SB_DISCARD_INTERVAL_DEFAULT;
    s->gap_reaction = SB_GAP_REACTION_INFLUENCE;
}

static const char *const mode_words[] = {"cg", "heel", "contact", NULL};
static const char *const gap_words[] = {"influence", "full", "none", NULL};

static const sb_key discard_keys[] = {
    SB_KEY_INT("petals", sb_discard_setup, npetals, 2, SB_DISCARD_MAX_PETALS, 0,
               "petals of the sabot (default: 360 deg / sector angle)"),
    SB_KEY_ENUM("mode", sb_discard_setup, mode, mode_words, 0,
                "rotation mode of every petal: contact (default) or cg"),
    SB_KEY_REAL("output_interval_mm", sb_discard_setup, output_interval, SB_M_PER_MM, 0, 100,
                SB_KEY_LO_OPEN, "downrange between samples (default 0.5)"),
    SB_KEY_ENUM("gap_reaction", sb_discard_setup, gap_reaction, gap_words, 0,
                "how much of the gap's load the dart receives: influence, full, none"),
};
static const sb_keytable discard_table = {discard_keys, SB_NKEYS(discard_keys), NULL};

/* Physical ranges: a dart of a gram to a tonne, a millimetre to 10 m long. */
static const sb_key dart_keys[] = {
    SB_KEY_REAL("mass_kg", sb_dart, mass, 1.0, 1e-3, 1000, 0,
                "dart mass (default: tungsten alloy cylinder)"),
    SB_KEY_REAL("length_mm", sb_dart, length, SB_M_PER_MM, 1, 10000, 0,
                "dart length (default L/D 27)"),
};
static const sb_keytable dart_table = {dart_keys, SB_NKEYS(dart_keys), NULL};

/* One KEY: VALUE map (shared, or one petal's) into s->value. */
static int parse_values(sb_ynode map, const char *ctx, int petal, sb_discard_setup *s, char *err,
                        size_t errlen)
{
    if (!sb_ynode_is_map(map))
        return sb_yerr(map, ctx, err, errlen, "expected a map of design keys to values, found %s",
                       sb_ynode_kind(map));
    int st = sb_ymap_check_keys(map, sb_design_number_keys(), ctx, err, errlen);
    if (st) return st;
    for (size_t i = 0; i < sb_ymap_len(map); i++) {
        sb_ynode kn, vn;
        const char *key = sb_ymap_key_at(map, i, &kn, &vn);
        char field[160];
        snprintf(field, sizeof field, "%s.%s", ctx, key);
        if (petal >= 0 && sb_discard_key_shared_only(key))
            return sb_yerr(kn, field, err, errlen,
                           "shared by every petal (one dart in one air, one run setting): give "
                           "it under shared");
        if (s->nvalues >= SB_SETUP_MAX_VALUES)
            return sb_yerr(kn, field, err, errlen, "too many values (allowed: at most %d)",
                           SB_SETUP_MAX_VALUES);
        sb_setup_value *v = &s->value[s->nvalues];
        st = sb_ynode_number(vn, field, &v->value, err, errlen);
        if (st) return st;
        snprintf(v->key, sizeof v->key, "%s", key);
        v->petal = petal;
        v->line = sb_ynode_line(vn);
        v->col = sb_ynode_col(vn);
        s->nvalues++;
    }
    return SB_OK;
}

int sbi_robust_setup_parse(sb_ynode root, sb_discard_setup *s, char *err, size_t errlen)
{
    sb_discard_setup_defaults(s);
    snprintf(s->source, sizeof s->source, "%s", sb_yaml_name(root.doc));
    sb_ynode dn = sb_ymap_get(root, "discard");
    int st = SB_OK;
    if (sb_ynode_present(dn)) {
        st = sb_keytable_apply(dn, &discard_table, "discard", s, NULL, err, errlen);
        if (st) return st;
        if (s->mode == SB_MODE_HEEL)
            return sb_yerr(sb_ymap_get(dn, "mode"), "discard.mode", err, errlen,
                           "'heel' puts no computed force on the dart (allowed: contact, cg)");
    }
    sb_ynode dart = sb_ymap_get(root, "dart");
    if (sb_ynode_present(dart)) {
        st = sb_keytable_apply(dart, &dart_table, "dart", &s->dart, NULL, err, errlen);
        if (st) return st;
    }
    sb_ynode sh = sb_ymap_get(root, "shared");
    if (sb_ynode_present(sh)) {
        st = parse_values(sh, "shared", -1, s, err, errlen);
        if (st) return st;
    }
    sb_ynode pl = sb_ymap_get(root, "petal");
    if (!sb_ynode_present(pl)) return SB_OK;
    if (!sb_ynode_is_seq(pl))
        return sb_yerr(pl, "petal", err, errlen,
                       "expected a list of maps, one a petal from petal 1, found %s",
                       sb_ynode_kind(pl));
    size_t n = sb_yseq_len(pl);
    if (n > SB_DISCARD_MAX_PETALS || (s->npetals > 0 && n > (size_t)s->npetals))
        return sb_yerr(pl, "petal", err, errlen, "%zu entries (allowed: at most %d, one a petal)",
                       n, s->npetals > 0 ? s->npetals : SB_DISCARD_MAX_PETALS);
    for (size_t i = 0; i < n && st == SB_OK; i++) {
        char ctx[32];
        snprintf(ctx, sizeof ctx, "petal[%zu]", i + 1);
        sb_ynode e = sb_yseq_at(pl, i);
        s->listed_line[i] = sb_ynode_line(e);
        s->listed_col[i] = sb_ynode_col(e);
        s->nlisted = (int)i + 1;
        st = parse_values(e, ctx, (int)i, s, err, errlen);
    }
    return st;
}

static const char *const setup_root_keys[] = {ROBUST_SETUP_KEYS, "description", NULL};

static int discard_setup_load_in_c(const char *path, sb_discard_setup *s, char *err, size_t errlen)
{
    sb_yaml_doc *doc = NULL;
    int st = sb_yaml_load_file(path, &doc, err, errlen);
    if (st != SB_OK) return st == SB_ERR_IO ? SB_ERR_INPUT : st;
    sb_ynode root = sb_yaml_root(doc);
    if (!sb_ynode_is_map(root))
        st = sb_yerr(root, "perturbation file", err, errlen,
                     "expected a map with discard, dart, shared, petal (all optional)");
    if (st == SB_OK) st = sb_ymap_check_keys(root, setup_root_keys, "", err, errlen);
    if (st == SB_OK) st = sbi_robust_setup_parse(root, s, err, errlen);
    sb_yaml_free(doc);
    return st;
}

int sb_discard_setup_load(const char *path, sb_discard_setup *s, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, discard_setup_load_in_c(path, s, err, errlen));
}

/* "SOURCE:LINE:COL: error: " of a value, or "discard: error: ". */
static void where(const sb_discard_setup *s, const sb_setup_value *v, char *buf, size_t len)
{
    if (s->source[0] && v && v->line > 0)
        snprintf(buf, len, "%s:%d:%d: error: ", s->source, v->line, v->col);
    else
        snprintf(buf, len, "%s: error: ", s->source[0] ? s->source : "discard");
}

/* The last value of s that sets something on petal i (its own or shared), or NULL. */
static const sb_setup_value *last_value_for(const sb_discard_setup *s, int i)
{
    for (size_t k = s->nvalues; k-- > 0;)
        if (s->value[k].petal < 0 || s->value[k].petal == i) return &s->value[k];
    return NULL;
}

int sb_discard_build(const sb_discard_setup *s, const sb_design *d, sb_discard *c, char *err,
                     size_t errlen)
{
    char loc[SB_PATH_MAX + 64], e[1024];
    int st = sb_discard_init(c, d, s->npetals, s->mode, e, sizeof e);
    if (st != SB_OK) {
        where(s, NULL, loc, sizeof loc);
        return sb_fail(err, errlen, st, "%s%s", loc, e);
    }
    if (s->nlisted > c->npetals) {
        int k = c->npetals; /* the first entry without its petal */
        sb_setup_value at = {"", k, 0.0, s->listed_line[k], s->listed_col[k]};
        where(s, &at, loc, sizeof loc);
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%spetal[%d]: the sabot has %d petals (allowed: at most %d entries)", loc,
                       k + 1, c->npetals, c->npetals);
    }
    c->gap_reaction = s->gap_reaction;
    c->dart = s->dart;
    for (int i = 0; i < c->npetals; i++)
        c->petal[i].run.output_interval = s->output_interval;
    for (size_t k = 0; k < s->nvalues; k++) {
        const sb_setup_value *v = &s->value[k];
        if (v->petal >= c->npetals) {
            where(s, v, loc, sizeof loc);
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%spetal[%d]: the sabot has %d petals (allowed: petal[1] to "
                           "petal[%d])",
                           loc, v->petal + 1, c->npetals, c->npetals);
        }
        st = sb_discard_set(c, v->petal, v->key, v->value, e, sizeof e);
        if (st != SB_OK) {
            where(s, v, loc, sizeof loc);
            return sb_fail(err, errlen, st, "%s%s: %s", loc, v->key, e);
        }
    }
    for (int i = 0; i < c->npetals; i++) {
        if (sb_design_validate(&c->petal[i], e, sizeof e) == SB_OK) continue;
        where(s, last_value_for(s, i), loc, sizeof loc);
        return sb_fail(err, errlen, SB_ERR_INPUT, "%spetal %d: its design is not valid: %s", loc,
                       i + 1, e);
    }
    return SB_OK;
}

int sbi_robust_resolve_path(char *out, size_t len, const char *file, const char *rel)
{
    int w;
    if (rel[0] == '/') {
        w = snprintf(out, len, "%s", rel);
    } else {
        char dir[SB_PATH_MAX];
        snprintf(dir, sizeof dir, "%s", file);
        char *slash = strrchr(dir, '/');
        if (slash)
            *slash = '\0';
        else
            snprintf(dir, sizeof dir, ".");
        w = snprintf(out, len, "%s/%s", dir, rel);
    }
    return w < 0 || (size_t)w >= len ? -1 : 0;
}
