/* status.c: error-message helper and status names (see sabot/status.h). Messages are
 * formatted in the C locale (core/numloc.h). */
#include "sabot/status.h"

#include <assert.h>
#include <stdarg.h>
#include <stdio.h>

#include "core/numloc.h"

int sb_fail(char *err, size_t errlen, int status, const char *fmt, ...)
{
    assert(status < 0 && "sb_fail reports a failure: a negative sb_status");
    if (err && errlen > 0) {
        va_list ap;
        va_start(ap, fmt);
        sbi_numloc l;
        sbi_numloc_enter(&l);
        vsnprintf(err, errlen, fmt, ap);
        sbi_numloc_leave(&l);
        va_end(ap);
        sb_one_line(err);
    }
    return status;
}

void sb_one_line(char *msg)
{
    for (char *p = msg; p && *p; p++)
        if (*p == '\n' || *p == '\r') *p = ' ';
}

const char *sb_status_name(int status)
{
    switch (status) {
    case SB_OK:
        return "ok";
    case SB_ERR_INPUT:
        return "input";
    case SB_ERR_DOMAIN:
        return "domain";
    case SB_ERR_SOLVER:
        return "solver";
    case SB_ERR_IO:
        return "io";
    case SB_ERR_NOMEM:
        return "nomem";
    case SB_ERR_INTERRUPTED:
        return "interrupted";
    default:
        return "unknown";
    }
}
