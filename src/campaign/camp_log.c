/* camp_log.c: the log of a campaign run: a line "sabot: ..." on o->log (none when it is NULL),
 * one line at a time whatever the thread (the run's log mutex), flushed. A leaf: it calls
 * nothing of src/campaign/.
 * Depends on campaign_impl.h (crun), stdio, pthreads. */
#include "campaign/campaign_impl.h"

#include <stdarg.h>

void sbi_camp_log(crun *r, const char *fmt, ...)
{
    if (!r->o->log) return;
    va_list ap;
    va_start(ap, fmt);
    pthread_mutex_lock(&r->log_mu);
    fprintf(r->o->log, "sabot: ");
    vfprintf(r->o->log, fmt, ap);
    fputc('\n', r->o->log);
    fflush(r->o->log);
    pthread_mutex_unlock(&r->log_mu);
    va_end(ap);
}
