/* nvec_fast.h: the kernel's own vector operations for its serial CVODE vectors (nvec_fast.c).
 * Not installed. Depends on SUNDIALS 6 (sundials_nvector.h). */
#ifndef SB_KERNEL_NVEC_FAST_H
#define SB_KERNEL_NVEC_FAST_H

#include <sundials/sundials_nvector.h>

/* Replaces the operations of the serial vector v (and of its later clones) by the kernel's,
 * which compute the same values; any other vector is left as it is. */
void sbi_nvec_fast_ops(N_Vector v);

#endif
