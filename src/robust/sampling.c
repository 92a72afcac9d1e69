/* sampling.c: points of the unit hypercube (robust.h sb_unit_points): the Sobol
 * low-discrepancy sequence (GSL's gsl_qrng_sobol: the Antonov-Saleev Gray-code construction
 * with the Bratley-Fox direction numbers, ACM TOMS 659, 1988, up to 40 dimensions), optionally
 * digitally shifted (an XOR of each coordinate's 30 bits with a mask from the seed keeps every
 * net property of the sequence), and Latin hypercubes. Deterministic for a seed.
 * Depends on robust.h, core/util.h (splitmix64), GSL (gsl_qrng). */
#include "sabot/robust.h"

#include <gsl/gsl_qrng.h>
#include <stdlib.h>

#include "core/util.h"

#define SOBOL_BITS 30 /* GSL's sobol generator works on 30-bit fractions */

static int sobol_points(uint64_t seed, size_t n, size_t dims, double *u)
{
    const double scale = (double)(1u << SOBOL_BITS);
    uint32_t mask[SB_SOBOL_MAX_DIMS] = {0};
    uint64_t state = seed * 0x9E3779B97F4A7C15ull + 0x5851F42D4C957F2Dull;
    if (seed != 0)
        for (size_t j = 0; j < dims; j++)
            mask[j] = (uint32_t)(sb_rng_next(&state) >> (64 - SOBOL_BITS));
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)dims);
    if (!q) return SB_ERR_NOMEM;
    double v[SB_SOBOL_MAX_DIMS];
    for (size_t i = 0; i < n; i++) {
        gsl_qrng_get(q, v);
        for (size_t j = 0; j < dims; j++) {
            if (seed == 0) {
                u[i * dims + j] = v[j];
            } else {
                uint32_t bits = (uint32_t)(v[j] * scale) ^ mask[j];
                u[i * dims + j] = ((double)bits + 0.5) / scale; /* centred in its cell */
            }
        }
    }
    gsl_qrng_free(q);
    return SB_OK;
}

static int latin_hypercube(uint64_t seed, size_t n, size_t dims, double *u)
{
    uint64_t state = seed * 0x2545F4914F6CDD1Dull + 17;
    size_t *perm = malloc((n ? n : 1) * sizeof *perm);
    if (!perm) return SB_ERR_NOMEM;
    for (size_t j = 0; j < dims; j++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        for (size_t i = n; i-- > 1;) { /* Fisher-Yates */
            size_t k = (size_t)(sb_rng_next(&state) % (uint64_t)(i + 1));
            size_t t = perm[i];
            perm[i] = perm[k];
            perm[k] = t;
        }
        for (size_t i = 0; i < n; i++) {
            double r = sb_rng_uniform(&state);
            if (r == 0.0) r = 0.5; /* keep the point inside its stratum's interior */
            u[i * dims + j] = ((double)perm[i] + r) / (double)n;
        }
    }
    free(perm);
    return SB_OK;
}

int sb_unit_points(sb_sampling m, uint64_t seed, size_t n, size_t dims, double *u, char *err,
                   size_t errlen)
{
    if (dims == 0) return SB_OK;
    int st;
    if (m == SB_SAMPLING_SOBOL) {
        if (dims > SB_SOBOL_MAX_DIMS)
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "sampling: sobol: %zu dimensions (allowed: at most %d; use lhs)", dims,
                           SB_SOBOL_MAX_DIMS);
        st = sobol_points(seed, n, dims, u);
    } else {
        st = latin_hypercube(seed, n, dims, u);
    }
    if (st != SB_OK) return sb_fail(err, errlen, st, "out of memory");
    return SB_OK;
}
