/* campaign_testutil.h: the helpers of the campaign tests (include after cmocka.h): a whole
 * text file into memory, a text into a file, a campaign file run with a metric runner in place
 * of the kernel. Static functions: each test program gets its own copy. */
#ifndef SB_CAMPAIGN_TESTUTIL_H
#define SB_CAMPAIGN_TESTUTIL_H

#include <stdio.h>
#include <stdlib.h>

#include "sabot/campaign.h"

#define SLURP_MAX (1 << 23) /* the largest table a test reads back, bytes */

/* The whole file (caller frees), NULL when it cannot be opened. */
static inline char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *b = calloc(1, SLURP_MAX);
    size_t n = b ? fread(b, 1, SLURP_MAX - 1, f) : 0;
    if (b) b[n] = '\0';
    fclose(f);
    return b;
}

/* text into path (the test fails when it cannot be written). */
static inline void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* Runs the campaign file path into out with runner fn (jobs threads; resume: --resume, else
 * --force). *keep receives the campaign (the caller frees it) when keep is not NULL. */
static inline int run_campaign_file(const char *path, const char *out, int jobs, int resume,
                                    sb_metric_runner fn, sb_campaign **keep, char *err,
                                    size_t errlen)
{
    sb_campaign *c = NULL;
    int st = sb_campaign_load(path, &c, err, errlen);
    if (st) return st;
    sb_campaign_set_runner(c, fn, NULL);
    sb_campaign_opts o;
    sb_campaign_opts_default(&o);
    o.jobs = jobs;
    o.resume = resume;
    o.force = !resume;
    st = sb_campaign_run(c, out, &o, err, errlen);
    if (keep)
        *keep = c;
    else
        sb_campaign_free(c);
    return st;
}

#endif
