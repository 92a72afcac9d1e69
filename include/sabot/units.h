/* units.h: the named unit constants of the project (no dependencies). Designs are stored in SI
 * (design.h); files and messages use the units in the key names (mm, deg, g...). Each name
 * says which way it converts: SB_M_PER_MM is metres per millimetre (a length in mm times it is
 * in m), SB_MM_PER_M its inverse: a conversion is always a product with the constant named
 * for it, so a file value scaled to SI is the same double wherever it is computed.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_UNITS_H
#define SB_UNITS_H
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

#ifdef __cplusplus
}
#endif

#endif
