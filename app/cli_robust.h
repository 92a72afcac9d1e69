/* cli_robust.h: the robust-design subcommands of the `sabot` program (cli_robust.c), with the
 * conventions of cli.h: the arguments after the command's name, the process exit status. */
#ifndef SB_CLI_ROBUST_H
#define SB_CLI_ROBUST_H

int sb_cli_discard(int argc, char **argv);     /* sabot discard DESIGN.yaml ... */
int sb_cli_uncertainty(int argc, char **argv); /* sabot uncertainty FILE.yaml ... */

#endif
