/* cli.h: the subcommands of the `sabot` program. Each takes the arguments after its name
 * (argv[0] is the subcommand) and returns the process exit status: 0 success, 1 a failed
 * computation, 2 bad usage or bad input (one line on stderr saying what and what is allowed). */
#ifndef SB_CLI_H
#define SB_CLI_H

int sb_cli_gas(int argc, char **argv);      /* cli_gas.c */
int sb_cli_run(int argc, char **argv);      /* cli_run.c */
int sb_cli_coeffs(int argc, char **argv);   /* cli_run.c */
int sb_cli_optimize(int argc, char **argv); /* cli_opt.c */
int sb_cli_pareto(int argc, char **argv);   /* cli_opt.c */
int sb_cli_campaign(int argc, char **argv); /* cli_opt.c */
int sb_cli_compare(int argc, char **argv);  /* cli_opt.c */
int sb_cli_plot(int argc, char **argv);     /* cli_plot.c */
int sb_cli_bench(int argc, char **argv);    /* cli_bench.c */

/* Strict number parsing for command-line values: the whole string must be a finite number. */
int sb_cli_parse_double(const char *s, double *v);

#endif
