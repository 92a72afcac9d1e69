/* common.c: the one clock, random generator and hash of src/campaign/ (campaign_impl.h): the
 * run's times (progress lines, wall_time_s), the Latin hypercube's generator, the journal's
 * hash table and the campaign's fingerprint.
 * Depends on campaign_impl.h and POSIX clock_gettime. */
#include "campaign/campaign_impl.h"

#include <time.h>

double camp_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define FNV_PRIME 0x100000001b3ull

uint64_t camp_hash(uint64_t h, const char *s)
{
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= FNV_PRIME;
    }
    return h;
}

/* so that hashing "ab" then "c" differs from "a" then "bc" */
uint64_t camp_hash_sep(uint64_t h)
{
    h ^= 0xff;
    h *= FNV_PRIME;
    return h;
}

uint64_t camp_rng_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double camp_rng_uniform(uint64_t *state)
{
    return (double)(camp_rng_next(state) >> 11) * 0x1.0p-53;
}
