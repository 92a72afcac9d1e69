/* cli_opt.c: `sabot optimize`, `sabot pareto`, `sabot campaign` and `sabot compare`: thin
 * command-line layers over campaign.h and compare.h (and plot.h, output.h: the figures of a
 * campaign's studies, added to each study folder's set; units.h: the units of the summaries;
 * campaign.h's sb_campaign_run_mpi under mpirun, when the library was built with MPI:
 * SABOT_HAVE_MPI). SIGINT / SIGTERM set a flag that the optimizer polls (nlopt_force_stop);
 * what was done is still written, marked interrupted. Exit status: 0 done, 1 a failed
 * computation (a study failed, or no feasible design was found), 2 bad usage or input
 * (nothing written), 130 interrupted. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/campaign.h"
#include "cli.h"
#include "sabot/compare.h"
#include "sabot/output.h"
#include "sabot/plot.h"
#include "sabot/robust.h"
#include "sabot/units.h"

#define EXIT_INTERRUPTED 130

static int is_help(const char *a)
{
    return !strcmp(a, "--help") || !strcmp(a, "-h");
}

static int bad_usage(const char *cmd, const char *what, const char *usage)
{
    fprintf(stderr, "sabot %s: %s (usage: %s)\n", cmd, what, usage); /* one line */
    return 2;
}

/* "NAME  VALUE UNIT": a variable or metric in the unit a person reads (units.h: ms, mm, g, deg,
 * m/s, N s, MPa), named by its stem (the name without its unit suffix). */
static void print_quantity(const char *name, double v, const char *fmt, const char *tail)
{
    sb_quantity q;
    sb_quantity_of(name, NULL, &q);
    char num[48];
    snprintf(num, sizeof num, fmt, v * q.factor);
    printf("  %-30s %s%s%s%s\n", q.stem, num, q.unit[0] ? " " : "", q.unit, tail);
}

/* The best point's variables, each marked when at a bound, and its metrics. */
static void print_best_point(const sb_study_result *r)
{
    for (size_t i = 0; i < r->nvars; i++) {
        const char *side = "";
        for (size_t b = 0; b < r->nat_bounds; b++)
            if (!strcmp(r->at_bound_vars[b], r->var_names[i]))
                side = strcmp(r->at_bound_sides[b], "upper") ? "  (at its lower bound)"
                                                             : "  (at its upper bound)";
        print_quantity(r->var_names[i], r->best_x[i], "%.10g", side);
    }
    if (!r->has_best) return;
    printf("%-26s\n", "metrics of the best design");
    for (size_t i = 0; i < r->nmetrics; i++) {
        sb_quantity q;
        sb_quantity_of(r->metric_names[i], NULL, &q);
        if (r->metric_not_reached[i])
            printf("  %-30s not reached\n", q.stem);
        else if (isfinite(r->metrics[i]))
            print_quantity(r->metric_names[i], r->metrics[i], "%.6g", "");
        else
            printf("  %-30s not computed\n", q.stem);
    }
    if (isfinite(r->coeffs[0]))
        printf("%-26s C_D %.4f, C_L %.4f, C_M %.4f (seated)\n", "coefficients", r->coeffs[0],
               r->coeffs[1], r->coeffs[2]);
}

/* d objective / d variable per the variable's display unit ("-0.0185 per mm"), or why none. */
static void print_sensitivity(const char *var, double d)
{
    sb_quantity q;
    sb_quantity_of(var, NULL, &q);
    if (isfinite(d))
        printf("  %-30s %.4g%s%s\n", q.stem, d / q.factor, q.unit[0] ? " per " : "", q.unit);
    else
        printf("  %-30s none: no point at distance h is ok (history.csv, stage sensitivity)\n",
               q.stem);
}

/* What to know before trusting the answer: bounds, active constraints, flatness, failures,
 * NLopt's result in words, and what drives the objective (its sensitivities). */
static void print_diagnostics(const sb_study_result *r)
{
    if (r->nactive) {
        printf("%-26s", "active constraints");
        for (size_t i = 0; i < r->nactive; i++)
            printf("%s %s (%s)", i ? "," : "", r->active_constraints[i], r->active_kinds[i]);
        putchar('\n');
    }
    if (r->flat) printf("%-26s every evaluation gave the same objective: not an optimum\n", "FLAT");
    if (r->failed_fraction > 0 || r->infeasible_fraction > 0)
        printf("%-26s %.0f %% kernel failures, %.0f %% infeasible\n", "failed / infeasible",
               100 * r->failed_fraction, 100 * r->infeasible_fraction);
    if (r->nlopt_result) printf("%-26s %s\n", "nlopt result", r->nlopt_result);
    if (r->nlopt_explained && *r->nlopt_explained) printf("%-26s %s\n", "", r->nlopt_explained);
    if (r->sensitivity_objective) {
        printf("%-26s (sensitivity.csv: every metric and margin)\n", "d objective / d variable");
        for (size_t i = 0; i < r->nvars; i++)
            print_sensitivity(r->var_names[i], r->sensitivity_objective[i]);
    }
}

static void print_summary(const sb_study_result *r, const char *dir, int written)
{
    printf("%-26s %s\n", "study", r->study);
    printf("%-26s %s\n", "status", r->status ? r->status : "");
    printf("%-26s %s\n", "objective file", r->objective_file);
    printf("%-26s %s\n", "base design", r->base_design);
    if (r->algorithm)
        printf("%-26s %s%s%s%s%s\n", "algorithm", r->algorithm, r->refine_algorithm ? " then " : "",
               r->refine_algorithm ? r->refine_algorithm : "", r->strategy ? ", strategy " : "",
               r->strategy ? r->strategy : "");
    if (r->algorithm_note && *r->algorithm_note) printf("%-26s %s\n", "", r->algorithm_note);
    printf("%-26s %lld (%lld kernel failures, %lld infeasible)\n", "evaluations",
           (long long)r->evaluations, (long long)r->failures, (long long)r->infeasible_points);
    if (isfinite(r->baseline_objective))
        printf("%-26s %.6g\n", "baseline objective", r->baseline_objective);
    if (isfinite(r->objective))
        printf("%-26s %.6g (%s, max constraint violation %.3g)\n", "best objective", r->objective,
               r->feasible ? "feasible" : "NOT feasible",
               isfinite(r->max_constraint_violation) ? r->max_constraint_violation : 0.0);
    else
        printf("%-26s none\n", "best objective");
    print_best_point(r);
    if (r->front_points >= 0)
        printf("%-26s %lld non-dominated designs (pareto.csv)\n", "front",
               (long long)r->front_points);
    if (r->front_verdict) printf("%-26s %s\n", "verdict", r->front_verdict);
    print_diagnostics(r);
    printf("%-26s %.2f s of evaluations, %.2f s elapsed%s\n", "wall time", r->wall_time_s,
           r->elapsed_s, r->interrupted ? " (interrupted)" : "");
    if (written) printf("%-26s %s\n", "written to", dir);
}

/* 1 when every evaluation of a study failed: it produced no valid result. */
static int all_failed(const sb_study_result *r)
{
    return r && r->evaluations > 0 && r->failures == r->evaluations;
}

static int exit_for(int st, const char *cmd, const char *err)
{
    if (st == SB_OK) return 0;
    fprintf(stderr, "sabot %s: %s\n", cmd, err);
    if (st == SB_ERR_INTERRUPTED) return EXIT_INTERRUPTED;
    if (st == SB_ERR_INPUT) return 2;
    return 1;
}

/* After a one-study run of status st: the summary (as text, or its JSON with --json), and
 * the exit status (1 as well when no feasible design was found). */
static int report_single(const sb_campaign *c, int st, const char *err, const char *cmd,
                         const char *dir, int json, int had)
{
    const sb_study_result *res = sb_campaign_study_result(c, 0);
    if (res) {
        if (json) {
            fputs(res->summary_json, stdout); /* the text of DIR/summary.json */
            putchar('\n');
        } else {
            print_summary(res, dir, st != SB_ERR_IO);
        }
    }
    int rc = exit_for(st, cmd, err);
    if (st == SB_ERR_IO) sb_cli_report_kept(cmd, dir, had); /* the last line: what was kept */
    if (rc == 0 && res && res->flat)
        fprintf(stderr,
                "sabot %s: the objective is flat: every evaluation gave %.6g, the answer is not "
                "an optimum (status flat; see %s/summary.json diagnostics)\n",
                cmd, res->objective, dir);
    if (rc == 0 && all_failed(res)) {
        fprintf(stderr,
                "sabot %s: every one of the %lld evaluations failed in the kernel, no valid "
                "result (see %s/history.csv)\n",
                cmd, (long long)res->evaluations, dir);
        rc = 1;
    } else if (rc == 0 && res && !res->feasible) {
        fprintf(stderr, "sabot %s: no feasible design was found (see %s/history.csv)\n", cmd, dir);
        rc = 1;
    }
    return rc;
}

/* optimize and pareto: one-study runs written flat into their folder. About 80 lines: one
 * branch per command-line option, kept together as the usage line lists them. */
static int single_study(int argc, char **argv, sb_study_kind kind)
{
    const char *cmd = kind == SB_STUDY_PARETO ? "pareto" : "optimize";
    const char *usage =
        kind == SB_STUDY_PARETO
            ? "sabot pareto OBJECTIVE.yaml [--points N] [--maxeval N] [--out DIR] [--json] "
              "[--force] [--quiet]"
            : "sabot optimize OBJECTIVE.yaml [--maxeval N] [--out DIR] [--json] [--force] "
              "[--quiet]";
    const char *path = NULL, *out = NULL;
    int json = 0, force = 0, quiet = 0, points = 0, maxeval = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int valued = !strcmp(a, "--out") || !strcmp(a, "--maxeval") ||
                     (kind == SB_STUDY_PARETO && !strcmp(a, "--points"));
        if (valued && i + 1 >= argc) return sb_cli_missing_value(cmd, a);
        if (is_help(a)) {
            printf("usage: %s\n", usage);
            if (kind == SB_STUDY_PARETO)
                printf("Traces the trade-off between the metrics of OBJECTIVE.yaml's pareto "
                       "section (pareto: {metrics: [M1, M2(, M3)]}; default contact_time_s and "
                       "separation_distance_m) by epsilon-constraint: min M1 with M2 <= eps over "
                       "N bounds spanning the range of the single-objective ends (3 metrics: a "
                       "grid of N x N bounds on M2 and M3), and says whether they conflict (a "
                       "trade-off, or one design minimising all of them), with the front's "
                       "hypervolume, spread and knee.\n"
                       "Writes DIR/pareto.csv, DIR/front-NN.yaml, DIR/history.csv, "
                       "DIR/summary.json, DIR/best.yaml. Default DIR: results/pareto/NAME.\n");
            else
                printf("Optimises the base design of OBJECTIVE.yaml (by default a space-filling "
                       "sample, then NLopt polishes from its best points). Writes "
                       "DIR/history.csv, DIR/best.yaml, DIR/summary.json (with diagnostics: "
                       "variables at bounds, active constraints, a flat objective), "
                       "DIR/sensitivity.csv. Default DIR: results/optimize/NAME. --maxeval "
                       "overrides the file's budget per polish. Ctrl-C stops and writes what "
                       "is done.\n");
            return 0;
        } else if (!strcmp(a, "--out")) {
            out = argv[++i];
            if (sb_cli_check_out(cmd, out)) return 2;
        } else if (!strcmp(a, "--points") && kind == SB_STUDY_PARETO) {
            double v;
            if (sb_cli_number(cmd, a, argv[++i], &v)) return 2;
            if (v < 1 || v > 100 || v != (int)v)
                return bad_usage(cmd, "--points: not a whole number in 1 .. 100", usage);
            points = (int)v;
        } else if (!strcmp(a, "--maxeval")) {
            double v;
            if (sb_cli_number(cmd, a, argv[++i], &v)) return 2;
            if (v < 1 || v > 1e8 || v != (int)v)
                return bad_usage(cmd, "--maxeval: not a whole number in 1 .. 1e8", usage);
            maxeval = (int)v;
        } else if (!strcmp(a, "--json")) {
            json = 1;
        } else if (!strcmp(a, "--force")) {
            force = 1;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (a[0] == '-') {
            char m[256];
            snprintf(m, sizeof m,
                     "unknown option '%s' (allowed: %s--maxeval, --out, --json, --force, --quiet)",
                     a, kind == SB_STUDY_PARETO ? "--points, " : "");
            return bad_usage(cmd, m, usage);
        } else if (!path) {
            path = a;
        } else {
            return bad_usage(cmd, "one objective file only", usage);
        }
    }
    if (!path) return bad_usage(cmd, "missing OBJECTIVE.yaml", usage);
    sb_cli_install_stop_handlers(); /* before the files load: a signal is never lost */
    char err[4096] = "";
    sb_campaign *c = NULL;
    int st = sb_campaign_single(path, kind, points, &c, err, sizeof err);
    if (st) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (maxeval > 0) sb_campaign_set_maxeval(c, maxeval);
    char dir[SB_PATH_MAX];
    if (out)
        snprintf(dir, sizeof dir, "%s", out); /* sb_cli_check_out: it fits */
    else
        snprintf(dir, sizeof dir, "results/%s/%s", cmd, sb_campaign_name(c)); /* a safe name */
    sb_campaign_opts o;
    sb_campaign_opts_default(&o);
    o.journal = 0;
    o.flat = 1;
    o.force = force;
    o.stop = sb_cli_stop_flag();
    o.log = (quiet || !isatty(fileno(stderr))) ? NULL : stderr; /* progress on a terminal only */
    int had = sb_dir_has_results(dir);
    st = sb_campaign_run(c, dir, &o, err, sizeof err);
    int rc = report_single(c, st, err, cmd, dir, json, had);
    sb_campaign_free(c);
    return rc;
}

int sb_cli_optimize(int argc, char **argv)
{
    return single_study(argc, argv, SB_STUDY_OPTIMIZE);
}

int sb_cli_pareto(int argc, char **argv)
{
    return single_study(argc, argv, SB_STUDY_PARETO);
}

/* The campaign's table on stdout: one line per study with a result, every value under its
 * header. */
static void print_campaign_table(const sb_campaign *c, const char *dir, int written)
{
    int any = 0;
    const char *fmt = "%-26s %-10s %-12s %-12s %-12s %11s %8s %9s %6s\n";
    for (size_t i = 0; i < sb_campaign_nstudies(c); i++) {
        const sb_study_result *r = sb_campaign_study_result(c, i);
        if (!r) continue;
        if (!any)
            printf(fmt, "study", "kind", "status", "objective", "baseline", "evaluations",
                   "failures", "at bounds", "active");
        any = 1;
        char fs[32] = "none", bs[32] = "none", ev[32], fl[32], nb[32], na[32];
        if (isfinite(r->objective)) snprintf(fs, sizeof fs, "%.6g", r->objective);
        if (isfinite(r->baseline_objective)) snprintf(bs, sizeof bs, "%.6g", r->baseline_objective);
        snprintf(ev, sizeof ev, "%lld", (long long)r->evaluations);
        snprintf(fl, sizeof fl, "%lld", (long long)r->failures);
        snprintf(nb, sizeof nb, "%zu", r->nat_bounds);
        snprintf(na, sizeof na, "%zu", r->nactive);
        printf(fmt, sb_campaign_study_name(c, i), sb_study_kind_name(r->kind),
               r->status ? r->status : "", fs, bs, ev, fl, nb, na);
    }
    if (any && written)
        printf("written to %s (campaign.csv, campaign.md, one folder per study)\n", dir);
}

/* The figures of a study, by kind, as `sabot plot` and `sabot uncertainty` draw them: an
 * optimisation's and a parameter study's convergence and variables, a front's pareto, an
 * uncertainty study's histograms, polar plot and Sobol indices. */
typedef int (*draw_fn)(const char *dir, const char *out_dir, int formats, char *err, size_t errlen);
static const char *const uq_figures[] = {
    "impulse_histogram.svg",      "impulse_histogram.png", "contact_time_histogram.svg",
    "contact_time_histogram.png", "impulse_polar.svg",     "impulse_polar.png",
    "sobol_indices.svg",          "sobol_indices.png",     NULL};
static const struct {
    sb_study_kind kind;
    const char *plot; /* the `sabot plot` subcommand whose figures these are (NULL: none) */
    draw_fn draw;
} study_figures[] = {
    {SB_STUDY_OPTIMIZE, "optimize", sb_plot_optimize},
    {SB_STUDY_PARAMETER, "optimize", sb_plot_optimize},
    {SB_STUDY_PARETO, "pareto", sb_plot_pareto},
    {SB_STUDY_UNCERTAINTY, NULL, sb_plot_uncertainty},
};

/* The figures of study r into its folder sdir, added to the campaign's set there (output.h,
 * SB_OUTPUT_ADD: the folder's manifest lists them, so that the campaign's next --force or
 * --resume knows them for its own). */
static int plot_study_into(const sb_study_result *r, const char *sdir, int formats, char *err,
                           size_t errlen)
{
    size_t k = 0, n = sizeof study_figures / sizeof study_figures[0];
    while (k < n && study_figures[k].kind != r->kind)
        k++;
    if (k == n) return SB_OK; /* a kind without figures */
    const char *const *names =
        study_figures[k].plot ? sb_cli_plot_names(study_figures[k].plot) : uq_figures;
    sb_output *os = NULL;
    int st = sb_output_open(sdir, "plot", SB_OUTPUT_ADD, names, &os, err, errlen);
    if (st == SB_OK) st = study_figures[k].draw(sdir, sb_output_dir(os), formats, err, errlen);
    if (st == SB_OK) st = sb_output_commit(os, err, errlen);
    if (st != SB_OK) sb_output_tell(os, err, errlen);
    sb_output_close(os);
    return st;
}

/* The studies whose every evaluation failed, one line each on stderr; 1 when there is one. */
static int report_all_failed(const sb_campaign *c, const char *dir)
{
    int rc = 0;
    for (size_t i = 0; i < sb_campaign_nstudies(c); i++) {
        const sb_study_result *r = sb_campaign_study_result(c, i);
        if (!all_failed(r)) continue;
        fprintf(stderr,
                "sabot campaign: study %s: every one of its %lld evaluations failed, no valid "
                "result (see %s/%s)\n",
                r->study, (long long)r->evaluations, dir, r->study);
        rc = 1;
    }
    return rc;
}

/* The figures of every study whose outputs were written (into its folder, beside its tables),
 * as `sabot plot` and `sabot uncertainty` draw them; after the commit. 1 when one could not be
 * written; a study whose data no figure can show (SB_ERR_INPUT: a front whose every point has
 * a metric not reached) gets a note on stderr instead, its tables say what happened. */
static int plot_studies(const sb_campaign *c, const char *dir, int formats)
{
    int rc = 0;
    for (size_t i = 0; i < sb_campaign_nstudies(c); i++) {
        const sb_study_result *r = sb_campaign_study_result(c, i);
        if (!r || r->failed || all_failed(r) || r->evaluations == 0)
            continue; /* nothing to draw: every row failed, or none was done (not started) */
        char sdir[SB_PATH_MAX], err[2048] = "";
        size_t n = strlen(dir);
        int w =
            snprintf(sdir, sizeof sdir, "%s%s%s", dir, n && dir[n - 1] == '/' ? "" : "/", r->study);
        int st = w < 0 || (size_t)w >= sizeof sdir
                     ? SB_ERR_IO
                     : plot_study_into(r, sdir, formats, err, sizeof err);
        if (st == SB_ERR_INPUT) /* data a figure cannot show (a front of no placeable point) */
            fprintf(stderr, "sabot campaign: study %s: no figures: %s\n", r->study, err);
        else if (st != SB_OK)
            fprintf(stderr, "sabot campaign: study %s: figures: %s\n", r->study,
                    err[0] ? err : "path too long");
        rc |= st != SB_OK && st != SB_ERR_INPUT;
    }
    return rc;
}

/* About 90 lines: one branch per command-line option, then the run (threads or MPI). */
int sb_cli_campaign(int argc, char **argv)
{
    const char *usage = "sabot campaign CAMPAIGN.yaml [--jobs N] [--resume] [--out DIR] [--force] "
                        "[--format svg|png|both] [--no-plot] [--quiet]";
    const char *path = NULL, *out = NULL;
    int jobs = 1, resume = 0, force = 0, quiet = 0, plot = 1, formats = SB_PLOT_BOTH;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "--jobs") || !strcmp(a, "--out") || !strcmp(a, "--format")) &&
            i + 1 >= argc)
            return sb_cli_missing_value("campaign", a);
        if (is_help(a)) {
            printf("usage: %s\n"
                   "Runs the studies of CAMPAIGN.yaml (optimisations, parameter studies, Pareto "
                   "fronts, uncertainty studies) on N threads. Writes DIR/campaign.csv and "
                   "DIR/campaign.md (a row per study), DIR/STUDY/... and the journal "
                   "DIR/journal.jsonl; --resume continues a campaign that was stopped or "
                   "killed. Each study's folder gets its figures too, as sabot plot and sabot "
                   "uncertainty draw them (optimize and parameter: convergence, variables; "
                   "pareto: pareto; uncertainty: its histograms, polar plot, Sobol indices; "
                   "--format, default both; --no-plot: none). Default DIR: "
                   "results/campaign/NAME.\n",
                   usage);
            return 0;
        } else if (!strcmp(a, "--format")) {
            if ((formats = sb_plot_format_parse(argv[++i])) < 0)
                return bad_usage("campaign", "--format: unknown format (allowed: svg, png, both)",
                                 usage);
        } else if (!strcmp(a, "--no-plot")) {
            plot = 0;
        } else if (!strcmp(a, "--jobs")) {
            double v;
            if (sb_cli_number("campaign", a, argv[++i], &v)) return 2;
            if (v < 1 || v > 256 || v != (int)v)
                return bad_usage("campaign", "--jobs: not a whole number in 1 .. 256", usage);
            jobs = (int)v;
        } else if (!strcmp(a, "--out")) {
            out = argv[++i];
            if (sb_cli_check_out("campaign", out)) return 2;
        } else if (!strcmp(a, "--resume")) {
            resume = 1;
        } else if (!strcmp(a, "--force")) {
            force = 1;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (a[0] == '-') {
            char m[256];
            snprintf(m, sizeof m,
                     "unknown option '%s' (allowed: --jobs, --resume, --out, --force, --format, "
                     "--no-plot, --quiet)",
                     a);
            return bad_usage("campaign", m, usage);
        } else if (!path) {
            path = a;
        } else {
            return bad_usage("campaign", "one campaign file only", usage);
        }
    }
    if (!path) return bad_usage("campaign", "missing CAMPAIGN.yaml", usage);
    if (resume && force)
        return bad_usage("campaign", "--resume and --force exclude each other (allowed: one)",
                         usage);
    sb_cli_install_stop_handlers(); /* before the files load: a signal is never lost */
    char err[4096] = "";
    sb_campaign *c = NULL;
    if (sb_campaign_load(path, &c, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    char dir[SB_PATH_MAX];
    if (out)
        snprintf(dir, sizeof dir, "%s", out); /* sb_cli_check_out: it fits */
    else
        snprintf(dir, sizeof dir, "results/campaign/%s", sb_campaign_name(c)); /* a safe name */
    sb_campaign_opts o;
    sb_campaign_opts_default(&o);
    o.jobs = jobs;
    o.resume = resume;
    o.force = force;
    o.stop = sb_cli_stop_flag();
    o.log = (quiet || !isatty(fileno(stderr))) ? NULL : stderr; /* progress on a terminal only */
    int had = sb_dir_has_results(dir);
#ifdef SABOT_HAVE_MPI
    /* under mpirun / srun: the tasks spread over the ranks, rank 0 writes (campaign.h) */
    int mpi_rank = 0;
    int st = sb_mpi_launched() ? sb_campaign_run_mpi(c, dir, &o, &mpi_rank, err, sizeof err)
                               : sb_campaign_run(c, dir, &o, err, sizeof err);
    if (mpi_rank != 0) {
        /* rank 0 reports the job's status (every rank has the same st): a non-zero exit here
         * would make mpirun end the job at once, killing rank 0 while it still draws the
         * figures and prints the last lines; its exit is the job's (mpirun, srun: the
         * highest) */
        (void)st;
        sb_campaign_free(c);
        return 0;
    }
#else
    int st = sb_campaign_run(c, dir, &o, err, sizeof err);
#endif
    print_campaign_table(c, dir, st != SB_ERR_IO);
    /* the outputs are committed unless the run failed before them */
    int drawn = !plot || (st != SB_OK && st != SB_ERR_INTERRUPTED && st != SB_ERR_SOLVER)
                    ? 0
                    : plot_studies(c, dir, formats);
    int failed = st == SB_OK || st == SB_ERR_INTERRUPTED ? report_all_failed(c, dir) : 0;
    sb_campaign_free(c);
    int rc = exit_for(st, "campaign", err);
    if (st == SB_ERR_IO) sb_cli_report_kept("campaign", dir, had); /* the last line */
    return rc ? rc : drawn ? drawn : failed;
}

int sb_cli_compare(int argc, char **argv)
{
    const char *usage =
        "sabot compare DESIGN.yaml... [--format md|csv|json] [--compact] [--at-downrange X_M]";
    sb_compare_format fmt = SB_COMPARE_MD;
    double at = 1.0; /* m: default downrange of the displacement and pitch columns */
    int n = 0, compact = 0;
    const char **paths = calloc((size_t)argc + 1, sizeof *paths);
    if (!paths) return 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "--format") || !strcmp(a, "--at-downrange")) && i + 1 >= argc) {
            free(paths);
            return sb_cli_missing_value("compare", a);
        }
        if (is_help(a)) {
            printf("usage: %s\n"
                   "Runs each design and prints the comparison table: the variables of the "
                   "studies whose summary.json lies beside a file (best.yaml), mass, I_yy, CG, "
                   "C_D, C_L, C_M, contact time and distance, separation distance, max pitch, "
                   "CG radial displacement and pitch at X_M metres downrange (default 1), "
                   "axial velocity lost, strength margin. --compact: Markdown with a few key "
                   "columns (mass, contact time, separation distance, max pitch, axial velocity "
                   "lost, strength margin), at most 100 characters wide, for a slide.\n",
                   usage);
            free(paths);
            return 0;
        } else if (!strcmp(a, "--format")) {
            const char *v = argv[++i];
            if (!strcmp(v, "md"))
                fmt = SB_COMPARE_MD;
            else if (!strcmp(v, "csv"))
                fmt = SB_COMPARE_CSV;
            else if (!strcmp(v, "json"))
                fmt = SB_COMPARE_JSON;
            else {
                free(paths);
                return bad_usage("compare", "--format: unknown format (allowed: md, csv, json)",
                                 usage);
            }
        } else if (!strcmp(a, "--compact")) {
            compact = 1;
        } else if (!strcmp(a, "--at-downrange")) {
            if (sb_cli_number("compare", a, argv[++i], &at)) {
                free(paths);
                return 2;
            }
            if (!(at >= 0 && at <= 1000)) {
                free(paths);
                return bad_usage("compare", "--at-downrange: out of range (allowed: 0 .. 1000 m)",
                                 usage);
            }
        } else if (a[0] == '-') {
            char m[256];
            snprintf(m, sizeof m,
                     "unknown option '%s' (allowed: --format, --compact, --at-downrange)", a);
            free(paths);
            return bad_usage("compare", m, usage);
        } else {
            paths[n++] = a;
        }
    }
    if (n == 0) {
        free(paths);
        return bad_usage("compare", "missing DESIGN.yaml", usage);
    }
    if (compact && fmt != SB_COMPARE_MD) {
        free(paths);
        return bad_usage("compare", "--compact: a Markdown form (allowed: --format md)", usage);
    }
    if (compact) fmt = SB_COMPARE_MD_COMPACT;
    sb_compare_row *rows = calloc((size_t)n, sizeof *rows);
    if (!rows) {
        free(paths);
        return 1;
    }
    char err[2048];
    int rc = 0;
    for (int i = 0; i < n && rc == 0; i++) {
        if (sb_compare_design(paths[i], at, &rows[i], err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            rc = 2;
        }
    }
    if (rc == 0) {
        sb_compare_write(rows, (size_t)n, fmt, stdout);
        for (int i = 0; i < n; i++)
            if (!rows[i].ok) rc = 1;
    }
    free(rows);
    free(paths);
    return rc;
}
