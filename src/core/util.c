/* util.c: the project's one clock, random generator, hash, number reader and XML text escaping
 * (core/util.h): run
 * and campaign wall times, the multi-start points and the Latin hypercube, the journal's hash
 * table and the campaign's fingerprint, the numbers of files and of the command line.
 * Depends on POSIX clock_gettime only. */
#include "core/util.h"
#include "core/numloc.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void sb_xml_text(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&':
            fputs("&amp;", f);
            break;
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        default:
            fputc(*s, f);
        }
    }
}

double sb_clock_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define FNV_PRIME 0x100000001b3ull

uint64_t sb_hash(uint64_t h, const char *s)
{
    assert(s);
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
    assert(state);
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double sb_rng_uniform(uint64_t *state)
{
    return (double)(sb_rng_next(state) >> 11) * 0x1.0p-53;
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int lower_equal(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if ((*a >= 'A' && *a <= 'Z' ? *a - 'A' + 'a' : *a) != *b) return 0;
    return *a == *b;
}

/* A YAML or C spelling of infinity or NaN (".inf", "-.Inf", "nan", "Infinity"...). */
static int is_nonfinite_word(const char *s)
{
    if (*s == '+' || *s == '-') s++;
    if (*s == '.') s++;
    return lower_equal(s, "inf") || lower_equal(s, "infinity") || lower_equal(s, "nan");
}

/* The grammar of sb_parse_number; 1 when s matches it. *lead0: the integer part has a leading
 * zero. */
static int number_syntax(const char *s, int *lead0)
{
    const char *c = s;
    if (*c == '+' || *c == '-') c++;
    const char *int0 = c;
    while (is_digit(*c))
        c++;
    size_t nint = (size_t)(c - int0), nfrac = 0;
    *lead0 = nint > 1 && *int0 == '0';
    if (*c == '.') {
        c++;
        while (is_digit(*c)) {
            c++;
            nfrac++;
        }
    }
    if (nint == 0 && nfrac == 0) return 0;
    if (*c == 'e' || *c == 'E') {
        c++;
        if (*c == '+' || *c == '-') c++;
        if (!is_digit(*c)) return 0;
        while (is_digit(*c))
            c++;
    }
    return *c == '\0';
}

static sb_num_status parse_number_in_c(const char *s, double *v)
{
    if (!s || !*s) return SB_NUM_NOT_NUMBER;
    if (is_nonfinite_word(s)) return SB_NUM_NONFINITE;
    int lead0 = 0;
    if (!number_syntax(s, &lead0)) return SB_NUM_NOT_NUMBER;
    if (lead0) return SB_NUM_LEADING_ZERO;
    errno = 0;
    char *end = NULL;
    double x = strtod(s, &end);
    if (end == s || *end != '\0') return SB_NUM_NOT_NUMBER;
    if (!isfinite(x) || (errno == ERANGE && fabs(x) > 1.0)) return SB_NUM_OVERFLOW;
    *v = x;
    return SB_NUM_OK;
}

sb_num_status sb_parse_number(const char *s, double *v)
{
    SBI_IN_C_NUMBERS(sb_num_status, parse_number_in_c(s, v));
}

const char *sb_number_problem(sb_num_status st)
{
    switch (st) {
    case SB_NUM_OK:
        return "";
    case SB_NUM_NOT_NUMBER:
        return "is not a number";
    case SB_NUM_NONFINITE:
        return "is not a finite number (allowed: finite)";
    case SB_NUM_OVERFLOW:
        return "is not a finite number: it overflows a double (allowed: finite)";
    case SB_NUM_LEADING_ZERO:
        return "has a leading zero (allowed: none: YAML 1.1 reads 010 as the octal 8, others as "
               "10)";
    }
    return "is not a number";
}
