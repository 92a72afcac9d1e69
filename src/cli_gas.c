/* cli_gas.c: placeholder, replaced by the gas-dynamics calculator. */
#include <stdio.h>
#include "cli.h"
int sb_cli_gas(int argc, char **argv) { (void)argc; (void)argv; fprintf(stderr, "sabot gas: not implemented yet\n"); return 2; }
