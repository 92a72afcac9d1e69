/* fuzz_common.h: helpers shared by the libFuzzer harnesses (tests/fuzz/fuzz_*.c): the source
 * folder (compiled in as SABOT_SOURCE_DIR by tests/fuzz/run.sh), a NUL-terminated copy of the
 * input, and the check that a failure message is one non-empty line saying "error:". */
#ifndef SB_FUZZ_COMMON_H
#define SB_FUZZ_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef SABOT_SOURCE_DIR
#define SABOT_SOURCE_DIR "."
#endif

/* The input as a C string (the caller frees); NULL for an input with a NUL byte, which no text
 * file a user writes holds and the string entry points cannot see. */
static inline char *fuzz_text(const uint8_t *data, size_t size)
{
    if (memchr(data, 0, size)) return NULL;
    char *s = malloc(size + 1);
    if (!s) abort();
    memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

/* A parser's failure must say what is wrong, on one line, with "error:". */
static inline void fuzz_check_message(const char *err, const char *what)
{
    if (err[0] == '\0' || strchr(err, '\n') || !strstr(err, "error:")) {
        fprintf(stderr, "%s: bad failure message: '%s'\n", what, err);
        abort();
    }
}

#endif
