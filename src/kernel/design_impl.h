/* design_impl.h: what the files of src/kernel/ that read, write and check design files share:
 * the design's key table (rows of the one key-table engine, core/keytable.h) and the check of
 * a design against it. Not installed: nothing outside src/kernel/design*.c includes it.
 * Files: design_keys.c (the table: every key and section of a design file in file order, with
 * its field, unit scale, default, range and doc; the enum word lists), design_parse.c (the
 * parser: sb_keytable_read, then the check), design_write.c (the writer: sb_keytable_write),
 * design.c (defaults, the check with the design's relations, get/set by key path).
 * Depends on design.h, keytable.h. */
#ifndef SB_DESIGN_IMPL_H
#define SB_DESIGN_IMPL_H

#include <stddef.h>

#include "core/keytable.h"
#include "sabot/design.h"

/* The design's own mark on a row (an SB_KEY_OWNER bit): the key's default is the full ring
 * height R_b - r_s of the design it is in, not a number of its own (sbi_dk_ring_height). */
#define DK_RING_HEIGHT SB_KEY_OWNER

/* Every key and section of a design file, in file order (rows of sb_design). */
extern const sb_keytable sbi_design_table;

/* The row of a key (a value, not a section) of the table, or NULL. */
const sb_key *sbi_dk_find(const char *path);
/* Full ring height R_b - r_s, computed in mm so it is a value a file can hold exactly. */
double sbi_dk_ring_height(double R_b_mm, double r_s_mm);

/* The check of d (design.c): the name, then every key in its range and the relations between
 * keys (the geometric margins of geometry.h, the explicit CG on the petal, the number of
 * output samples), in table order; the first failure is reported. at: the value nodes of the
 * file d was just read from (sb_keytable_read, so a failure is located at its key), or NULL
 * for a design in memory, whose messages start with where. */
int sbi_design_check(const sb_design *d, const char *where, const sb_ynode *at, char *err,
                     size_t errlen);

#endif
