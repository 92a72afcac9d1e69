/* cli_util.c: helpers shared by the subcommands (strict number parsing). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "cli.h"

int sb_cli_parse_double(const char *s, double *v)
{
    if (!s || !*s) return -1;
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !isfinite(x)) return -1;
    *v = x;
    return 0;
}
