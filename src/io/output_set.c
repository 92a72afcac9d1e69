/* output_set.c: output sets, the public face (output.h: sb_output_*) of core/outset.h: the
 * flags of sb_output_open mapped to the modes of sb_outset_open, and the staging folder, the
 * messages, the commit and the close passed through. The modes that only the library's own
 * writers use (a campaign's resume, its live journal) stay internal. Depends on output.h,
 * core/outset.h. */
#include "sabot/output.h"

#include <stdlib.h>

#include "core/outset.h"

struct sb_output {
    sb_outset *set;
};

int sb_output_open(const char *dir, const char *command, int flags, const char *const *names,
                   sb_output **out, char *err, size_t errlen)
{
    *out = NULL;
    if (flags & ~(SB_OUTPUT_FORCE | SB_OUTPUT_ADD))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: output set flags %d unknown (allowed: SB_OUTPUT_FORCE, SB_OUTPUT_ADD)",
                       dir, flags);
    int force = (flags & SB_OUTPUT_FORCE) != 0;
    sb_out_mode mode = flags & SB_OUTPUT_ADD ? (force ? SB_OUT_ADD_FORCE : SB_OUT_ADD)
                                             : (force ? SB_OUT_FORCE : SB_OUT_NEW);
    sb_output *o = calloc(1, sizeof *o);
    if (!o) return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", dir);
    int rc = sb_outset_open(dir, command, mode, names, NULL, &o->set, err, errlen);
    if (rc) {
        free(o);
        return rc;
    }
    *out = o;
    return SB_OK;
}

const char *sb_output_dir(const sb_output *o)
{
    return sb_outset_stage(o->set);
}

void sb_output_tell(const sb_output *o, char *msg, size_t len)
{
    if (o) sb_outset_tell(o->set, msg, len);
}

int sb_output_commit(sb_output *o, char *err, size_t errlen)
{
    return sb_outset_finish(o->set, SB_OK, NULL, NULL, err, errlen); /* tells its message */
}

void sb_output_close(sb_output *o)
{
    if (o) sb_outset_close(o->set);
    free(o);
}
