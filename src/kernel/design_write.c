/* design_write.c: sb_design to a design file (sb_design_write, see design.h): a header, then
 * the key-table engine's writer over the design's table (design_keys.c, sb_keytable_write):
 * section headers with their comments, each key with its doc and allowed range, each number
 * as the shortest text that reads back to the same double in file units. Depends on
 * design_impl.h, design.h, keytable.h. */
#include "sabot/design.h"

#include <stdio.h>

#include "core/keytable.h"
#include "kernel/design_impl.h"
#include "core/numloc.h"

static int design_write_in_c(const sb_design *d, FILE *f, char *err, size_t errlen)
{
    fprintf(f,
            "# sabot design file, written by sabot %s. Units are in the key names; every "
            "number\n# is written so that it reads back to the same binary value.\n",
            SABOT_VERSION);
    if (d->source[0]) fprintf(f, "# from: %s\n", d->source);
    if (sb_keytable_write(&sbi_design_table, d, f) != SB_OK)
        return sb_fail(err, errlen, SB_ERR_IO, "cannot write design '%s'", d->name);
    return SB_OK;
}

int sb_design_write(const sb_design *d, FILE *f, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, design_write_in_c(d, f, err, errlen));
}
