/* geometry_impl.h: the section's build for a design already checked, which the kernel's run
 * setup calls (internal to the kernel library, sabot_kernel; nothing above it includes this).
 * Depends on geometry.h. */
#ifndef SB_GEOMETRY_IMPL_H
#define SB_GEOMETRY_IMPL_H

#include <stddef.h>

#include "sabot/geometry.h"

/* sb_petal_build without its test of the geometric margins, for a design that passed
 * sb_design_validate (which tests every margin, at its key): the same section and mass
 * properties bit for bit, and the same failure when the section has no positive volume. A
 * design whose margins are not met gives a section of no use (never a crash). */
int sbi_petal_build_checked(const sb_design *d, sb_petal *p, char *err, size_t errlen);

#endif
