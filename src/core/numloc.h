/* numloc.h: numbers written and read in the C locale whatever the caller's (internal). The
 * library's files (design, objective, campaign and uncertainty files, tables, JSON, messages)
 * always hold a decimal point: a public entry point that formats or parses numbers switches
 * its thread's LC_NUMERIC to "C" for the call (POSIX uselocale, per thread: the caller's other
 * threads and its global locale are untouched) and restores the caller's before it returns.
 * Depends on POSIX 2008 locales (<locale.h>: newlocale, duplocale, uselocale). */
#ifndef SB_NUMLOC_H
#define SB_NUMLOC_H

#include <locale.h>

typedef struct sbi_numloc {
    locale_t prev; /* the thread's locale before, restored by sbi_numloc_leave (0: unchanged) */
    locale_t own;  /* the C-numeric locale in use (0: none made) */
} sbi_numloc;

/* Switches the calling thread to a locale whose LC_NUMERIC is "C" (its other categories: the
 * thread's current ones), unless its decimal point already is "." and it has no thousands
 * grouping. Never fails: without memory for the locale object numbers are left to the current
 * locale. Calls nest (each leave restores its own enter's). */
void sbi_numloc_enter(sbi_numloc *l);
/* Restores the locale sbi_numloc_enter found and frees its own. */
void sbi_numloc_leave(sbi_numloc *l);

/* The body of a public entry point: `return CALL;` in the C locale (T: CALL's type). */
#define SBI_IN_C_NUMBERS(T, CALL)                                                                  \
    sbi_numloc numloc_;                                                                            \
    sbi_numloc_enter(&numloc_);                                                                    \
    T numloc_rc_ = (CALL);                                                                         \
    sbi_numloc_leave(&numloc_);                                                                    \
    return numloc_rc_
/* The same for a CALL of no value. */
#define SBI_IN_C_NUMBERS_VOID(CALL)                                                                \
    sbi_numloc numloc_;                                                                            \
    sbi_numloc_enter(&numloc_);                                                                    \
    CALL;                                                                                          \
    sbi_numloc_leave(&numloc_)

#endif
