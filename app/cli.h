/* cli.h: the subcommands of the `sabot` program. Each takes the arguments after its name
 * (argv[0] is the subcommand) and returns the process exit status: 0 success, 1 a failed
 * computation, 2 bad usage or bad input (one line on stderr saying what and what is allowed). */
#ifndef SB_CLI_H
#define SB_CLI_H

#include <stdatomic.h>

int sb_cli_gas(int argc, char **argv);      /* cli_gas.c */
int sb_cli_run(int argc, char **argv);      /* cli_run.c */
int sb_cli_coeffs(int argc, char **argv);   /* cli_run.c */
int sb_cli_optimize(int argc, char **argv); /* cli_opt.c */
int sb_cli_pareto(int argc, char **argv);   /* cli_opt.c */
int sb_cli_campaign(int argc, char **argv); /* cli_opt.c */
int sb_cli_compare(int argc, char **argv);  /* cli_opt.c */
int sb_cli_plot(int argc, char **argv);     /* cli_plot.c */
int sb_cli_bench(int argc, char **argv);    /* cli_bench.c */
int sb_cli_report(int argc, char **argv);   /* cli_report.c */

/* The figures `sabot plot SUB` writes (NAME.svg, NAME.png ..., NULL-terminated): the names of
 * its set (output.h), for "trajectory", "design", "optimize" and "pareto". cli_plot.c */
const char *const *sb_cli_plot_names(const char *sub);

/* ---- cli_util.c ---- */

/* Strict number parsing for command-line values, the one reading of file numbers too
 * (sb_parse_number, sabot/input.h): the whole string a finite decimal without a leading zero.
 * sb_cli_parse_double returns 0 or -1; sb_cli_number prints "sabot CMD: OPT: 'S' is not a
 * number" (or what else is wrong) and returns 2 on failure. */
int sb_cli_parse_double(const char *s, double *v);
int sb_cli_number(const char *cmd, const char *opt, const char *s, double *v);
/* "sabot CMD: OPT needs a value"; returns 2. */
int sb_cli_missing_value(const char *cmd, const char *opt);
/* An --out folder's name: not empty, not an option, short enough for every path inside it, not
 * an existing file. 0, or 2 with one line on stderr. */
int sb_cli_check_out(const char *cmd, const char *out);
/* SIGINT, SIGTERM and SIGHUP set the stop flag; long work (the kernel, the optimiser, a
 * campaign) polls it, stops within a second and writes what is done. */
void sb_cli_install_stop_handlers(void);
const atomic_int *sb_cli_stop_flag(void);
/* The last word on standard output: flushed and closed; a failed write (a full disk, a closed
 * pipe's EPIPE, /dev/full) prints "sabot CMD: error: cannot write to standard output: REASON"
 * and turns a 0 status into 1. Returns the status to exit with. */
int sb_cli_finish(const char *cmd, int status);
/* After an --out set could not be written (a full disk, a file-size limit: SB_ERR_IO), the
 * last line names what the folder kept, as it is on disk: "sabot CMD: nothing of this run was
 * written: DIR keeps its earlier result set" (had: sb_dir_has_results(DIR) before the run; a
 * failed commit leaves the old set as it was), "... DIR keeps journal.jsonl (--resume
 * continues from it)", "... DIR was not created" or "... DIR holds none of its results". */
void sb_cli_report_kept(const char *cmd, const char *dir, int had);
/* What rotation mode m is (design.h sb_mode), said where a run's or a discard's summary names
 * it: mode cg does not hold the heel out of the dart, so its contact time is interference. */
const char *sb_cli_mode_note(int mode);
/* The label of a contact time in mode m: "interference" in mode cg, else "contact". */
const char *sb_cli_contact_word(int mode);

#endif
