/* design_parse.c: design files (designs/NAME.yaml) to sb_design (sb_design_load, see
 * design.h). The key-table engine reads the file against the design's table (design_keys.c,
 * sb_keytable_read: each section checked for unknown keys, then its keys in table order, then
 * its subsections; integers in their ranges, every other number's range left to the check);
 * the ring's default chamfer height follows from the file's radii; then the check of the
 * whole design (sbi_design_check, design.c) reports a bad value or relation at its key's
 * position, which the reader kept. Depends on design_impl.h, design.h, keytable.h,
 * yamlutil.h (libyaml). */
#include "sabot/design.h"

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
    if (rc == SB_OK) {
        /* a key of the full ring height by default: R_b - r_s of the file's radii */
        for (size_t i = 0; i < t->nkeys; i++)
            if ((t->keys[i].flags & DK_RING_HEIGHT) && !sb_ynode_present(at[i]))
                *(double *)(void *)((char *)d + t->keys[i].off) =
                    sbi_dk_ring_height(file_number(at, "geometry.bore_radius_mm"),
                                       file_number(at, "geometry.scoop.radius_mm"));
        rc = sbi_design_check(d, sb_yaml_name(doc), at, err, errlen);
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
