/* cli_run.c: placeholder, replaced by `sabot run` and `sabot coeffs`. */
#include <stdio.h>
#include "cli.h"
int sb_cli_run(int argc, char **argv) { (void)argc; (void)argv; fprintf(stderr, "sabot run: not implemented yet\n"); return 2; }
int sb_cli_coeffs(int argc, char **argv) { (void)argc; (void)argv; fprintf(stderr, "sabot coeffs: not implemented yet\n"); return 2; }
