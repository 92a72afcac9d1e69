/* cli_robust.c: `sabot discard` (the petals of one sabot discarded together, the dart's lateral
 * impulse) and `sabot uncertainty` (statistics and Sobol indices of the discard under an
 * uncertainty file), thin layers over robust.h: options, outputs, figures, exit status (0 done,
 * 1 a failed computation or write, 2 bad usage or input). An --out folder is a set of sabot's
 * (robust.h's output sets), as for run and optimize: taken (locked, checked) before the
 * computation, written with the figures, committed whole. Depends on robust.h, plot.h, cli.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_robust.h"
#include "sabot/campaign.h"
#include "sabot/plot.h"
#include "sabot/robust.h"
#include "sabot/units.h"

#define ERRLEN 2048
#define MAX_JOBS 256
#define SOBOL_MIN_SALTELLI 64 /* measured: docs/robust.md, the indices of a known function */

#define EXIT_INTERRUPTED 130

static int exit_of(int st)
{
    return st == SB_OK                ? 0
           : st == SB_ERR_INPUT       ? 2
           : st == SB_ERR_INTERRUPTED ? EXIT_INTERRUPTED
                                      : 1;
}

/* A positive integer option value in [lo, hi]; -1 (message printed) when it is not. */
static long parse_count(const char *cmd, const char *opt, const char *v, long lo, long hi)
{
    double x;
    if (sb_cli_parse_double(v, &x) || x != (double)(long)x || x < (double)lo || x > (double)hi) {
        fprintf(stderr, "sabot %s: %s '%s' (allowed: an integer %ld to %ld)\n", cmd, opt, v, lo,
                hi);
        return -1;
    }
    return (long)x;
}

/* Takes the --out folder out of `sabot cmd` with open_set (sb_discard_output_open or
 * sb_uq_output_open; none without one: *os NULL); 0, or 2 with the message printed (refused, or
 * the folder cannot be set up, as for run). */
typedef int (*open_fn)(const char *dir, int force, sb_robust_output **out, char *err,
                       size_t errlen);
static int open_out(const char *cmd, const char *out, int force, open_fn open_set,
                    sb_robust_output **os)
{
    *os = NULL;
    if (!out) return 0;
    if (sb_cli_check_out(cmd, out)) return 2;
    char err[ERRLEN];
    if (open_set(out, force, os, err, sizeof err) == SB_OK) return 0;
    fprintf(stderr, "sabot %s: %s\n", cmd, err);
    return 2;
}

/* The set closed after its commit; a failure (st, err, about --out) told. */
static int commit_out(const char *cmd, sb_robust_output *os, int st, const char *err,
                      const char *dir, int had)
{
    if (st != SB_OK) fprintf(stderr, "sabot %s: %s\n", cmd, err);
    sb_robust_output_close(os);
    if (st == SB_ERR_IO) sb_cli_report_kept(cmd, dir, had); /* the last line: what was kept */
    return st;
}

/* ---- sabot discard ---- */

static void discard_usage(FILE *f)
{
    fprintf(f,
            "usage: sabot discard DESIGN.yaml [--perturb FILE] [--out DIR] [--force]\n"
            "                     [--format svg|png|both] [--no-plot] [--json]\n"
            "Discards the petals of one sabot (3 at 0, 120, 240 deg for 120 deg petals), each\n"
            "its own trajectory (mode contact unless the perturbation file says cg), and sums\n"
            "what they do to the dart: the lateral force, its impulse, its peak, the transverse\n"
            "velocity kick and the angle it turns the flight velocity by. FILE gives each\n"
            "petal's own values (docs/robust.md). With --out DIR: petalK.csv, dart_force.csv,\n"
            "summary.json and the figure discard (an existing DIR with results needs --force).\n"
            "--json prints summary.json's content (one line) instead of the table.\n"
            "Ctrl-C, SIGTERM or SIGHUP stop it (exit 130) and write nothing.\n");
}

static void print_discard(const sb_discard *c, const sb_discard_result *r)
{
    int mode = c->petal[0].run.mode;
    printf("design                 %s, %d petals, gap reaction %s\n", c->petal[0].name, r->npetals,
           sb_gap_reaction_name(c->gap_reaction));
    printf("rotation mode          %s: %s\n", sb_mode_name(mode), sb_cli_mode_note(mode));
    printf("dart                   %.4f kg, %.1f mm; V = %.2f m/s\n", r->dart.mass,
           r->dart.length * SB_MM_PER_M, r->velocity);
    for (int i = 0; i < r->npetals; i++) {
        const sb_result *p = &r->petal[i];
        printf("petal %d (%5.1f deg)    %s %.4f ms, separation %s%.4f m, max pitch to "
               "separation %.3f deg\n",
               i + 1, r->azimuth[i] * SB_DEG_PER_RAD, sb_cli_contact_word(mode),
               p->contact_time * 1e3, p->separation_reached ? "" : "not reached by ",
               p->separation_reached ? p->separation_distance : p->final_downrange,
               p->max_theta_to_sep * SB_DEG_PER_RAD);
    }
    printf("dart lateral impulse   %.6e N s at azimuth %.2f deg (contact %.4e, gap %.4e)%s\n", r->J,
           r->J_azimuth * SB_DEG_PER_RAD, r->J_contact, r->J_gap,
           mode == SB_MODE_CG ? "; mode cg: no contact force reaches the dart" : "");
    printf("asymmetry              %.4e (impulse / sum of the petals' radial impulses %.4e N s)\n",
           r->J_radial_sum > 0 ? r->J / r->J_radial_sum : 0.0, r->J_radial_sum);
    printf("peak lateral force     %.3f N at t = %.4g ms\n", r->F_peak, r->t_peak * 1e3);
    printf("dispersion proxy       kick %.4e m/s, angle %.4e mrad (no yaw response, no jump)\n",
           r->kick, r->kick_angle * 1e3);
}

typedef struct discard_args {
    const char *design, *perturb, *out;
    int force, plot, json, formats;
} discard_args;

/* The figure of a discard, drawn into its set (robust.h sb_robust_extra_fn). */
static int discard_figures(const char *dir, void *ud, char *err, size_t errlen)
{
    return sb_plot_discard(dir, dir, ((const discard_args *)ud)->formats, err, errlen);
}

static int discard_options(int argc, char **argv, discard_args *a)
{
    memset(a, 0, sizeof *a);
    a->plot = 1;
    a->formats = SB_PLOT_BOTH;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
            discard_usage(stdout);
            return 0;
        } else if (!strcmp(s, "--force")) {
            a->force = 1;
        } else if (!strcmp(s, "--no-plot")) {
            a->plot = 0;
        } else if (!strcmp(s, "--json")) {
            a->json = 1;
        } else if (!strcmp(s, "--perturb") && more) {
            a->perturb = argv[++i];
        } else if (!strcmp(s, "--out") && more) {
            a->out = argv[++i];
        } else if (!strcmp(s, "--format") && more) {
            if ((a->formats = sb_plot_format_parse(argv[++i])) < 0) {
                fprintf(stderr, "sabot discard: --format '%s' unknown (allowed: svg, png, both)\n",
                        argv[i]);
                return 2;
            }
        } else if (s[0] == '-') {
            fprintf(stderr,
                    "sabot discard: unknown option or missing value '%s' (see sabot discard "
                    "--help)\n",
                    s);
            return 2;
        } else if (!a->design) {
            a->design = s;
        } else {
            fprintf(stderr, "sabot discard: one design file expected, got '%s' too\n", s);
            return 2;
        }
    }
    if (!a->design) {
        discard_usage(stderr);
        return 2;
    }
    return -1; /* go on */
}

int sb_cli_discard(int argc, char **argv)
{
    discard_args a;
    int rc = discard_options(argc, argv, &a);
    if (rc >= 0) return rc;
    sb_cli_install_stop_handlers(); /* before the files load: a signal is never lost */
    char err[ERRLEN];
    sb_design d;
    if (sb_design_load(a.design, &d, err, sizeof err) != SB_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sb_discard_setup setup;
    sb_discard_setup_defaults(&setup);
    if (a.perturb && sb_discard_setup_load(a.perturb, &setup, err, sizeof err) != SB_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sb_discard *c = malloc(sizeof *c);
    if (!c) {
        fprintf(stderr, "sabot discard: out of memory\n");
        return 1;
    }
    int st = sb_discard_build(&setup, &d, c, err, sizeof err);
    if (st != SB_OK) {
        fprintf(stderr, "%s\n", err);
        free(c);
        return exit_of(st);
    }
    sb_robust_output *os = NULL;
    int had = a.out && sb_dir_has_results(a.out);
    if (open_out("discard", a.out, a.force, sb_discard_output_open, &os)) {
        free(c);
        return 2;
    }
    sb_discard_result r;
    c->stop = sb_cli_stop_flag(); /* a stopped discard writes nothing: the old set stays */
    st = sb_discard_run(c, 1, &r, err, sizeof err);
    if (st == SB_ERR_INTERRUPTED)
        fprintf(stderr, "sabot discard: %s: interrupted (nothing written)\n", a.design);
    else if (st != SB_OK)
        fprintf(stderr, "sabot discard: %s: %s\n", a.design, err);
    if (st == SB_OK && os) {
        st = sb_discard_output_commit(os, c, &r, a.plot ? discard_figures : NULL, &a, err,
                                      sizeof err);
        st = commit_out("discard", os, st, err, a.out, had);
    } else {
        sb_robust_output_close(os);
    }
    if (st == SB_OK && a.json) {
        char *text = sb_discard_summary_text(c, &r, 0); /* summary.json's keys, compact */
        if (text)
            printf("%s\n", text);
        else
            st = SB_ERR_NOMEM;
        free(text);
    } else if (st == SB_OK) {
        print_discard(c, &r);
    }
    sb_discard_result_free(&r);
    free(c);
    return exit_of(st);
}

/* ---- sabot uncertainty ---- */

static void uq_usage(FILE *f)
{
    fprintf(f,
            "usage: sabot uncertainty FILE.yaml [--samples N] [--jobs N] [--seed S]\n"
            "                         [--sampling sobol|lhs] [--sensitivity|--no-sensitivity]\n"
            "                         [--out DIR] [--force] [--format svg|png|both] [--no-plot]\n"
            "                         [--resume] [--quiet]\n"
            "Runs N discards of the file's design with its uncertain inputs drawn by a Sobol\n"
            "sequence or a Latin hypercube (seeded; the same results on any --jobs), and prints\n"
            "the mean, standard deviation and 5/50/95 percentiles of every output and the\n"
            "probability of contact. With the sensitivity (the file's sensitivity.enabled or\n"
            "--sensitivity) N is the base sample of Saltelli's scheme, N (k + 2) discards for k\n"
            "input dimensions, and the first-order and total Sobol indices of the file's outputs\n"
            "are added. With --out DIR: samples.csv, statistics.csv, convergence.csv,\n"
            "summary.json, sobol_indices.csv/.md and the figures (docs/robust.md).\n"
            "Ctrl-C, SIGTERM or SIGHUP stop it within a trajectory (exit 130): the rows done\n"
            "are written, the others marked interrupted; --resume with the same file, options\n"
            "and --out DIR takes the rows done from DIR and runs the others.\n"
            "On a terminal, progress goes to stderr with the time left (not with --quiet).\n");
}

typedef struct uq_args {
    const char *file, *out;
    long samples, jobs, seed;
    int sampling, sensitivity, force, resume, plot, quiet, formats;
} uq_args;

/* The figures of a study, drawn into its set (robust.h sb_robust_extra_fn). */
static int uq_figures(const char *dir, void *ud, char *err, size_t errlen)
{
    return sb_plot_uncertainty(dir, dir, ((const uq_args *)ud)->formats, err, errlen);
}

/* The value options of sabot uncertainty; 0 handled, -1 not one of them, 2 bad value. */
static int uq_value_option(const char *s, const char *v, uq_args *a)
{
    if (!strcmp(s, "--out")) {
        a->out = v;
    } else if (!strcmp(s, "--samples")) {
        if ((a->samples = parse_count("uncertainty", s, v, 8, 10000000)) < 0) return 2;
    } else if (!strcmp(s, "--jobs")) {
        if ((a->jobs = parse_count("uncertainty", s, v, 1, MAX_JOBS)) < 0) return 2;
    } else if (!strcmp(s, "--seed")) {
        if ((a->seed = parse_count("uncertainty", s, v, 0, 4294967295L)) < 0) return 2;
    } else if (!strcmp(s, "--sampling")) {
        if (!strcmp(v, "sobol"))
            a->sampling = SB_SAMPLING_SOBOL;
        else if (!strcmp(v, "lhs"))
            a->sampling = SB_SAMPLING_LHS;
        else {
            fprintf(stderr, "sabot uncertainty: --sampling '%s' unknown (allowed: sobol, lhs)\n",
                    v);
            return 2;
        }
    } else if (!strcmp(s, "--format")) {
        if ((a->formats = sb_plot_format_parse(v)) < 0) {
            fprintf(stderr, "sabot uncertainty: --format '%s' unknown (allowed: svg, png, both)\n",
                    v);
            return 2;
        }
    } else {
        return -1;
    }
    return 0;
}

static int uq_options(int argc, char **argv, uq_args *a)
{
    memset(a, 0, sizeof *a);
    a->samples = a->seed = a->sampling = a->sensitivity = -1;
    a->jobs = sysconf(_SC_NPROCESSORS_ONLN) > 0 ? sysconf(_SC_NPROCESSORS_ONLN) : 1;
    if (a->jobs > MAX_JOBS) a->jobs = MAX_JOBS;
    a->plot = 1;
    a->formats = SB_PLOT_BOTH;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
            uq_usage(stdout);
            return 0;
        } else if (!strcmp(s, "--force")) {
            a->force = 1;
        } else if (!strcmp(s, "--no-plot")) {
            a->plot = 0;
        } else if (!strcmp(s, "--quiet")) {
            a->quiet = 1;
        } else if (!strcmp(s, "--resume")) {
            a->resume = 1;
        } else if (!strcmp(s, "--sensitivity") || !strcmp(s, "--no-sensitivity")) {
            a->sensitivity = !strcmp(s, "--sensitivity");
        } else if (s[0] == '-' && i + 1 < argc) {
            int rc = uq_value_option(s, argv[i + 1], a);
            if (rc == 2) return 2;
            if (rc < 0) {
                fprintf(stderr,
                        "sabot uncertainty: unknown option '%s' (see sabot uncertainty --help)\n",
                        s);
                return 2;
            }
            i++;
        } else if (s[0] == '-') {
            fprintf(stderr,
                    "sabot uncertainty: unknown option or missing value '%s' (see sabot "
                    "uncertainty --help)\n",
                    s);
            return 2;
        } else if (!a->file) {
            a->file = s;
        } else {
            fprintf(stderr, "sabot uncertainty: one uncertainty file expected, got '%s' too\n", s);
            return 2;
        }
    }
    if (!a->file) {
        uq_usage(stderr);
        return 2;
    }
    if (a->resume && (a->force || !a->out)) {
        fprintf(stderr,
                "sabot uncertainty: --resume %s (allowed: --resume --out DIR, the folder "
                "of the interrupted run)\n",
                a->force ? "and --force exclude each other" : "needs --out DIR");
        return 2;
    }
    return -1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The progress of a study on a terminal: its start (now_s) and whether a line is left open. */
typedef struct uq_progress {
    double t0;
    int open;
} uq_progress;

/* The progress line of a study on a terminal: rows done of those to run, the time since the
 * study began (ud: its uq_progress) and the time left at that rate. */
static void progress(size_t done, size_t total, void *ud)
{
    if (done != total && done % 16 != 0) return;
    uq_progress *p = ud;
    p->open = done < total;
    double el = now_s() - p->t0;
    fprintf(stderr, "\rsabot uncertainty: %zu / %zu discards, %.1f s", done, total, el);
    if (done < total && done > 0)
        fprintf(stderr, ", ~%.0f s left  ", el * (double)(total - done) / (double)done);
    else
        fputs("              ", stderr);
    if (done == total) fputc('\n', stderr);
}

/* --resume: the rows done that DIR holds taken into the study begun (a note says how many). */
static int resume_rows(const uq_args *a, sb_uq_study *study, char *err, size_t errlen)
{
    size_t kept = 0;
    int st = sb_uq_study_resume(study, a->out, &kept, err, errlen);
    if (st == SB_OK && !a->quiet)
        fprintf(stderr, "sabot uncertainty: resuming: %zu of %zu discards taken from %s\n", kept,
                study->table.nrows, a->out);
    return st;
}

/* The rows a stop left unevaluated. */
static size_t unevaluated(const sb_uq_study *st)
{
    size_t k = 0;
    for (size_t r = 0; r < st->table.nrows; r++)
        k += st->table.status[r] == SB_ERR_INTERRUPTED;
    return k;
}

/* The rows that failed (not interrupted); *first: the first one's message (or NULL). */
static size_t failed_rows(const sb_uq_study *st, const char **first)
{
    size_t k = 0;
    *first = NULL;
    for (size_t r = 0; r < st->table.nrows; r++) {
        int s = st->table.status[r];
        if (s == SB_OK || s == SB_ERR_INTERRUPTED) continue;
        if (!k && st->table.message) *first = st->table.message[r];
        k++;
    }
    return k;
}

int sb_cli_uncertainty(int argc, char **argv)
{
    uq_args a;
    int rc = uq_options(argc, argv, &a);
    if (rc >= 0) return rc;
    sb_cli_install_stop_handlers(); /* before the files load: a signal is never lost */
    char err[ERRLEN];
    sb_uq_spec *s = malloc(sizeof *s);
    if (!s) {
        fprintf(stderr, "sabot uncertainty: out of memory\n");
        return 1;
    }
    int st = sb_uq_spec_load(a.file, s, err, sizeof err);
    if (st == SB_OK) st = sb_uq_spec_check(s, err, sizeof err); /* draws within the ranges */
    if (st == SB_OK) {
        if (a.seed >= 0) s->seed = (uint64_t)a.seed;
        if (a.sampling >= 0) s->sampling = (sb_sampling)a.sampling;
        if (a.sensitivity >= 0) s->sensitivity = a.sensitivity;
        if (a.samples > 0) s->samples = a.samples;
    }
    if (st != SB_OK) {
        fprintf(stderr, "%s\n", err);
        free(s);
        return exit_of(st);
    }
    sb_robust_output *os = NULL;
    int had = a.out && sb_dir_has_results(a.out);
    if (a.resume && !had) {
        fprintf(stderr,
                "sabot uncertainty: --resume: %s holds no results of an earlier run (allowed: "
                "the --out DIR of an interrupted run)\n",
                a.out);
        free(s);
        return 2;
    }
    /* a resume replaces the folder's set, whose rows it reads before the commit */
    if (open_out("uncertainty", a.out, a.force || a.resume, sb_uq_output_open, &os)) {
        free(s);
        return 2;
    }
    if (s->sensitivity && s->sampling == SB_SAMPLING_SOBOL && s->samples < SOBOL_MIN_SALTELLI)
        fprintf(stderr,
                "sabot uncertainty: warning: N = %ld: below %d rows the Sobol sequence's "
                "dimensions are correlated and the indices unreliable (docs/robust.md)\n",
                s->samples, SOBOL_MIN_SALTELLI);
    sb_uq_study study;
    s->stop = sb_cli_stop_flag(); /* a stop leaves its rows interrupted; what is done is written */
    int show = !a.quiet && isatty(STDERR_FILENO);
    uq_progress pr = {now_s(), 0};
    st = sb_uq_study_begin(s, s->samples, &study, err, sizeof err);
    if (st == SB_OK && a.resume) st = resume_rows(&a, &study, err, sizeof err);
    if (st == SB_OK)
        st = sb_uq_study_eval_pending(&study, (int)a.jobs, show ? progress : NULL, &pr, err,
                                      sizeof err);
    if (pr.open) fputc('\n', stderr); /* a stop cut the line short */
    if (st == SB_OK) st = sb_uq_study_end(&study, err, sizeof err);
    if (st != SB_OK) fprintf(stderr, "sabot uncertainty: %s\n", err);
    const char *first = NULL;
    /* every discard failed: the tables record it, there is nothing to draw or to sum up */
    int none =
        st == SB_OK && study.table.nrows > 0 && failed_rows(&study, &first) == study.table.nrows;
    /* a stop before the first discard finished: the tables say so, there is nothing to draw */
    int begun = st == SB_OK && unevaluated(&study) < study.table.nrows;
    if (st == SB_OK && os) {
        st = sb_uq_output_commit(os, &study, a.plot && !none && begun ? uq_figures : NULL, &a, err,
                                 sizeof err);
        st = commit_out("uncertainty", os, st, err, a.out, had);
    } else {
        sb_robust_output_close(os);
    }
    if (st == SB_OK && none) {
        fprintf(stderr,
                "sabot uncertainty: every one of the %zu discards failed, no statistics (the "
                "first: %s)%s\n",
                study.table.nrows, first ? first : "no message",
                a.out ? "; samples.csv records each failure" : "");
        st = SB_ERR_SOLVER;
    }
    if (st == SB_OK) sb_uq_print_summary(&study, stdout);
    if (st == SB_OK && unevaluated(&study)) {
        if (a.out)
            fprintf(stderr,
                    "sabot uncertainty: interrupted: %zu of %zu discards not evaluated, marked "
                    "so in %s/samples.csv; the same command with --resume runs them\n",
                    unevaluated(&study), study.table.nrows, a.out);
        else
            fprintf(stderr,
                    "sabot uncertainty: interrupted: %zu of %zu discards not evaluated (nothing "
                    "written without --out)\n",
                    unevaluated(&study), study.table.nrows);
        st = SB_ERR_INTERRUPTED;
    }
    sb_uq_study_free(&study);
    free(s);
    return exit_of(st);
}
