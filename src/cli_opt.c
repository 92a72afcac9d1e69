/* cli_opt.c: placeholder until the optimizer lands (issue #4). */
#include <stdio.h>
#include "cli.h"
static int not_yet(const char *c) { fprintf(stderr, "sabot %s: not implemented yet\n", c); return 2; }
int sb_cli_optimize(int argc, char **argv) { (void)argc; (void)argv; return not_yet("optimize"); }
int sb_cli_pareto(int argc, char **argv) { (void)argc; (void)argv; return not_yet("pareto"); }
int sb_cli_campaign(int argc, char **argv) { (void)argc; (void)argv; return not_yet("campaign"); }
int sb_cli_compare(int argc, char **argv) { (void)argc; (void)argv; return not_yet("compare"); }
