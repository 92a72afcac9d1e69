/* util.h: the project's one clock, random generator, hash and reader of number text. No
 * dependencies but libc and POSIX clock_gettime; re-entrant (the generator's state is the
 * caller's). */
#ifndef SB_CORE_UTIL_H
#define SB_CORE_UTIL_H

#include <stdint.h>
#include <string.h>

/* Whether s begins with p. */
static inline int sb_starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

double sb_clock_now(void);                   /* CLOCK_MONOTONIC, s */
uint64_t sb_hash(uint64_t h, const char *s); /* FNV-1a (64 bits) of s, continuing from h */
uint64_t sb_hash_sep(uint64_t h);            /* mixes a 0xff separator into h */
uint64_t sb_rng_next(uint64_t *state);       /* splitmix64 */
double sb_rng_uniform(uint64_t *state);      /* uniform in [0, 1), 53 bits */

/* The one reading of number text, for files (yaml_get.c) and the command line alike: the whole
 * of s is [+-]? (D+ [. D*] | . D+) [(e|E) [+-]? D+] with D a decimal digit, the integer part
 * without a leading zero ("010": YAML 1.1 reads it as the octal 8, others as 10; "0", "0.5"
 * and "0e3" are fine), and the value finite. */
typedef enum {
    SB_NUM_OK = 0,
    SB_NUM_NOT_NUMBER,   /* empty, letters (a unit, hex), misplaced signs or points */
    SB_NUM_NONFINITE,    /* inf, .inf, nan, Infinity, ... */
    SB_NUM_OVERFLOW,     /* beyond a double: 1e999 */
    SB_NUM_LEADING_ZERO, /* 010, -07.5 */
} sb_num_status;
sb_num_status sb_parse_number(const char *s, double *v);
/* What is wrong, for messages: "is not a number", "is not a finite number (allowed: finite)",
 * ...; "" for SB_NUM_OK. */
const char *sb_number_problem(sb_num_status st);

#endif
