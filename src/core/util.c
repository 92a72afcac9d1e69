/* util.c: the project's one clock, random generator and hash (core/util.h): run and campaign
 * wall times, the multi-start points and the Latin hypercube, the journal's hash table and the
 * campaign's fingerprint. Depends on POSIX clock_gettime only. */
#include "core/util.h"

#include <time.h>

double sb_clock_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define FNV_PRIME 0x100000001b3ull

uint64_t sb_hash(uint64_t h, const char *s)
{
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= FNV_PRIME;
    }
    return h;
}

/* so that hashing "ab" then "c" differs from "a" then "bc" */
uint64_t sb_hash_sep(uint64_t h)
{
    h ^= 0xff;
    h *= FNV_PRIME;
    return h;
}

uint64_t sb_rng_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double sb_rng_uniform(uint64_t *state)
{
    return (double)(sb_rng_next(state) >> 11) * 0x1.0p-53;
}
