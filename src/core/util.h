/* util.h: the project's one clock, random generator, hash, reader of number text (the
 * reader public: sabot/input.h) and XML/HTML text escaping. No dependencies but libc and POSIX
 * clock_gettime; re-entrant (the generator's state is the caller's). */
#ifndef SB_CORE_UTIL_H
#define SB_CORE_UTIL_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* the one reading of number text, for files (yaml_get.c) and the command line alike */
#include "sabot/input.h"

/* Whether s begins with p. */
static inline int sb_starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

/* s written to f as XML and HTML text or double-quoted attribute value: & < > " escaped
 * (NULL: nothing). The SVG figures' metadata and the report's page. */
void sb_xml_text(FILE *f, const char *s);
double sb_clock_now(void);                   /* CLOCK_MONOTONIC, s */
uint64_t sb_hash(uint64_t h, const char *s); /* FNV-1a (64 bits) of s, continuing from h */
uint64_t sb_hash_sep(uint64_t h);            /* mixes a 0xff separator into h */
uint64_t sb_rng_next(uint64_t *state);       /* splitmix64 */
double sb_rng_uniform(uint64_t *state);      /* uniform in [0, 1), 53 bits */

#endif
