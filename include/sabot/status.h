/* status.h: status codes and error-message helpers shared by every sabot module.
 * Depends on nothing. Functions return SB_OK (0) on success and a negative sb_status on
 * failure, and fill a caller-owned message buffer (char *err, size_t errlen) with context:
 * file, line, field, value and the allowed range where they are known.
 *
 * The arguments' rule of every header of include/sabot/: a pointer must not be NULL unless its
 * function says NULL is allowed (a NULL one is undefined behaviour, as in the C library); a
 * message buffer err of errlen bytes may be NULL or have errlen 0, and is then not written,
 * errlen 1 receives the terminating NUL only, and a longer message is cut to errlen - 1
 * characters; a NaN given where a number is expected is refused (SB_ERR_INPUT, or
 * SB_ERR_DOMAIN in gasdyn.h) by a function that returns a status, unless the function gives
 * NaN a meaning ("unset"); numbers are written and read with a decimal point whatever the
 * caller's locale (the calling thread's locale is switched for the call and restored); and
 * the library never prints: messages go to err, logs to a FILE the caller gives. */
#ifndef SB_STATUS_H
#define SB_STATUS_H

#include <stddef.h>
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sb_status {
    SB_OK = 0,
    SB_ERR_INPUT = -1,      /* bad user input: malformed file, missing field, out of range */
    SB_ERR_DOMAIN = -2,     /* a request outside the physics (subsonic shock, detached wedge...) */
    SB_ERR_SOLVER = -3,     /* integrator failure, step limit, non-finite load */
    SB_ERR_IO = -4,         /* file system */
    SB_ERR_NOMEM = -5,      /* allocation failure */
    SB_ERR_INTERRUPTED = -6 /* stopped by a signal / user request */
} sb_status;

/* Formats a message into err (if err != NULL and errlen > 0); returns status unchanged, so
 * `return sb_fail(err, errlen, SB_ERR_INPUT, "...", ...);` reads naturally. */
SB_API int sb_fail(char *err, size_t errlen, int status, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Makes msg one line: newlines (from a quoted value, e.g. a multi-line YAML scalar) become
 * spaces. sb_fail() and the located YAML errors apply it. */
SB_API void sb_one_line(char *msg);

/* A short name for a status ("ok", "input", "domain", "solver", "io", "nomem", "interrupted"). */
SB_API const char *sb_status_name(int status);

#ifdef __cplusplus
}
#endif

#endif
