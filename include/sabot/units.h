/* units.h: the named unit constants of the project, and the one table (src/kernel/quantity.c)
 * from a quantity's name to the unit a person reads it in, which the tables (campaign.md,
 * `sabot compare`, the command line's summaries) and the figures share. Depends on export.h.
 * Designs are stored in SI (design.h); files and messages use the units in the key names (mm,
 * deg, g...). Each name says which way it converts: SB_M_PER_MM is metres per millimetre (a
 * length in mm times it is in m), SB_MM_PER_M its inverse: a conversion is always a product
 * with the constant named for it, so a file value scaled to SI is the same double wherever it
 * is computed.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_UNITS_H
#define SB_UNITS_H

#include <stddef.h>
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_PI 3.14159265358979323846

#define SB_M_PER_MM 1e-3 /* m per mm: mm -> m */
#define SB_MM_PER_M 1e3  /* mm per m: m -> mm */

#define SB_RAD_PER_DEG (SB_PI / 180.0) /* rad per degree (and rad/s per deg/s) */
#define SB_DEG_PER_RAD (180.0 / SB_PI) /* degrees per rad */

#define SB_KG_PER_G 1e-3 /* kg per g: g -> kg */
#define SB_G_PER_KG 1e3  /* g per kg: kg -> g */

#define SB_PA_PER_MPA 1e6  /* Pa per MPa: MPa -> Pa */
#define SB_MPA_PER_PA 1e-6 /* MPa per Pa: Pa -> MPa */

#define SB_STANDARD_GRAVITY 9.80665 /* m/s^2 per g (standard gravity): an acceleration in g */

/* How a person reads a quantity: its label and the engineering unit of every output a person
 * reads, and the unit its value has in the files (CSV and JSON stay in the unit of the name's
 * suffix: SI, or the design key's own unit: mm, deg, MPa).
 * name: a metric of the objective's namespace (kernel.h sb_metric_names, robust.h
 * sb_discard_metric_names), with its decorations: petalK.METRIC ("petal K ..."), OUTPUT.mean /
 * .sd / .p95 / .mean_plus_k_sigma ("mean ...", "s.d. of ...", ...) and METRIC@CASE (", case
 * CASE"); or a design key, a constraint's margin, any name ending in a unit suffix (_s in ms,
 * _m in mm, _kg in g, _Ns in N s, _mm, _deg, _MPa ...). A name the table does not know is shown
 * as written, in si_unit (NULL: dimensionless), factor 1. Display units: times in ms, small
 * lengths in mm but the distances flown (separation, contact, downrange) in m, masses in g,
 * angles in deg, impulses in N s, forces in N, velocities in m/s, stresses in MPa, margins and
 * probabilities dimensionless (unit ""). */
typedef struct sb_quantity {
    char label[192];  /* "contact time", "mean dart lateral impulse, case heel" */
    char unit[24];    /* display unit, "" dimensionless */
    double factor;    /* display value = file value * factor */
    char si_unit[24]; /* the unit of the value in the files ("s", "kg m^2", "mm"; "" none) */
    char stem[160];   /* the name without its unit suffix, decorations kept ("contact_time@cg") */
    double min_span;  /* smallest axis span worth drawing, display units (> 0) */
    int nonnegative;  /* the quantity is never negative */
} sb_quantity;

SB_API void sb_quantity_of(const char *name, const char *si_unit, sb_quantity *q);

/* The header of a table column: "STEM [UNIT]" ("contact_time@cg [ms]"), "STEM" when
 * dimensionless, into buf (n bytes); a design key loses its "geometry." section. */
SB_API void sb_quantity_header(const sb_quantity *q, char *buf, size_t n);

#ifdef __cplusplus
}
#endif

#endif
