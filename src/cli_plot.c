/* cli_plot.c: placeholder until plotting lands (issue #5). */
#include <stdio.h>
#include "cli.h"
int sb_cli_plot(int argc, char **argv) { (void)argc; (void)argv; fprintf(stderr, "sabot plot: not implemented yet\n"); return 2; }
