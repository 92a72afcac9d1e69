/* cli_plot.c: `sabot plot`: figures of runs, designs, optimisations and Pareto fronts.
 * A thin layer over plot.h: parses the arguments, loads the design for `plot design`, and
 * maps the library's status to the exit status (0 written, 2 bad usage or input, including
 * an --out folder refused, 1 a failed write or no memory). The figures join the set of the
 * --out folder (an output set, output.h, SB_OUTPUT_ADD): locked, drawn into its staging folder,
 * committed whole. Depends on plot.h, design.h, output.h. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "sabot/design.h"
#include "sabot/output.h"
#include "sabot/plot.h"

/* The figures each subcommand writes (as NAME.svg and NAME.png): the names of its set. */
static const char *const traj_names[] = {"cg_displacement.svg",
                                         "cg_displacement.png",
                                         "pitch.svg",
                                         "pitch.png",
                                         "heel_clearance.svg",
                                         "heel_clearance.png",
                                         "axial_velocity.svg",
                                         "axial_velocity.png",
                                         "regime.svg",
                                         "regime.png",
                                         NULL};
/* plot design: DESIGN-design and DESIGN-launch (sb_plot_design_basename) */
static const char *const design_names[] = {"*-design.svg", "*-design.png", "*-launch.svg",
                                           "*-launch.png", NULL};
static const char *const opt_names[] = {"convergence.svg", "convergence.png", "variables.svg",
                                        "variables.png", NULL};
static const char *const pareto_names[] = {"pareto.svg", "pareto.png", NULL};

const char *const *sb_cli_plot_names(const char *sub)
{
    return !strcmp(sub, "trajectory") ? traj_names
           : !strcmp(sub, "design")   ? design_names
           : !strcmp(sub, "optimize") ? opt_names
                                      : pareto_names;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sabot plot trajectory RUN_DIR... --out DIR [--xlim A,B] [--ylim A,B]\n"
            "                             [--format svg|png|both] [--force]\n"
            "       sabot plot design DESIGN.yaml --out DIR [--format svg|png|both] [--force]\n"
            "       sabot plot optimize DIR [--out DIR] [--format svg|png|both] [--force]\n"
            "       sabot plot pareto DIR [--out DIR] [--view front|all] [--format svg|png|both]\n"
            "                         [--force]\n"
            "\n"
            "Figures (PLplot, cairo driver) as SVG and/or PNG; --format defaults to both.\n"
            "  trajectory  runs written by `sabot run DESIGN --out RUN_DIR` (trajectory.csv,\n"
            "              summary.json), one curve per run: cg_displacement, pitch,\n"
            "              heel_clearance (contact intervals shaded, a close-up in mm up to\n"
            "              separation), axial_velocity, regime; curves outside the model's\n"
            "              validity dashed. --xlim A,B: the downrange window (m) of every\n"
            "              figure; --ylim A,B: the vertical window of every figure but\n"
            "              regime and the close-up, in its unit (mm, deg, m/s)\n"
            "  design      the petal's section to scale on the projectile: DESIGN-design, and\n"
            "              DESIGN-launch for a design with a launch section (DESIGN: its name)\n"
            "  optimize    a `sabot optimize` folder (history.csv, summary.json): convergence,\n"
            "              variables (written into DIR unless --out is given)\n"
            "  pareto      a `sabot pareto` or campaign pareto folder (pareto.csv; optional\n"
            "              summary.json \"pareto\" naming 2 or 3 metrics, baselines.csv,\n"
            "              history.csv): pareto, the front numbered, its knee, the baselines\n"
            "              and the other evaluations in grey, in engineering units; --view\n"
            "              front (default) frames the front, all every evaluation\n"
            "\n"
            "Every figure of a command is written, or none: a missing folder, file or column or\n"
            "empty data stops the command with exit status 2 before anything is written, a\n"
            "failed write with exit status 1. The figures join the set of sabot's files in DIR\n"
            "(replacing earlier figures of the same names); a DIR holding files sabot did not\n"
            "write needs --force, which writes beside them and leaves them alone.\n");
}

static int exit_code(int st)
{
    if (st == SB_OK) return 0;
    return st == SB_ERR_NOMEM || st == SB_ERR_IO ? 1 : 2;
}

/* The figures of subcommand sub drawn into the staging folder stage. */
static int draw(const char *sub, const char **pos, size_t npos, const char *stage,
                const sb_plot_traj_opts *o, int view, char *err, size_t errlen)
{
    int formats = o->formats;
    if (!strcmp(sub, "trajectory"))
        return sb_plot_trajectory_opts(pos, npos, stage, o, err, errlen);
    if (!strcmp(sub, "optimize")) return sb_plot_optimize(pos[0], stage, formats, err, errlen);
    if (!strcmp(sub, "pareto"))
        return sb_plot_pareto_view(pos[0], stage, formats, view, err, errlen);
    sb_design *d = malloc(sizeof *d);
    if (!d) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int st = sb_design_load(pos[0], d, err, errlen);
    if (st == SB_OK)
        st = sb_plot_design(d, stage, formats, err, errlen);
    else if (st == SB_ERR_IO)
        st = SB_ERR_INPUT; /* a design file that cannot be read is bad input */
    free(d);
    return st;
}

/* The set being written: PLplot calls exit() on its fatal errors, and the staging folder is
 * then removed at exit, not left for the next command. */
static sb_output *open_set;

static void drop_open_set(void)
{
    sb_output_close(open_set);
    open_set = NULL;
}

/* The figures into out as one set (output.h): locked, checked, staged, committed. */
static int plot_into(const char *sub, const char **pos, size_t npos, const char *out,
                     const sb_plot_traj_opts *o, int view, int force)
{
    const char *const *names = sb_cli_plot_names(sub);
    char err[2048] = "";
    sb_output *os = NULL;
    int st = sb_output_open(out, "plot", SB_OUTPUT_ADD | (force ? SB_OUTPUT_FORCE : 0), names, &os,
                            err, sizeof err);
    if (st != SB_OK) {
        fprintf(stderr, "sabot plot %s: %s\n", sub, err);
        return 2; /* a folder refused or that cannot be set up, as for run */
    }
    open_set = os;
    atexit(drop_open_set);
    st = draw(sub, pos, npos, sb_output_dir(os), o, view, err, sizeof err);
    if (st == SB_OK) st = sb_output_commit(os, err, sizeof err);
    if (st != SB_OK) {
        sb_output_tell(os, err, sizeof err);
        fprintf(stderr, "sabot plot %s: %s\n", sub, err);
    }
    drop_open_set();
    return exit_code(st);
}

/* --xlim / --ylim A,B into lim: two finite numbers, the first below the second; 2 with a
 * message naming the option and the value otherwise. */
static int parse_window(const char *sub, const char *opt, const char *v, double lim[2])
{
    char *end = NULL;
    errno = 0;
    lim[0] = strtod(v, &end);
    int ok = end != v && *end == ',' && errno == 0;
    if (ok) {
        const char *b = end + 1;
        lim[1] = strtod(b, &end);
        ok = end != b && *end == '\0' && errno == 0;
    }
    const char *unit =
        !strcmp(opt, "--xlim") ? "downrange in m" : "in the figure's unit: mm, deg, m/s";
    if (!ok || !isfinite(lim[0]) || !isfinite(lim[1])) {
        fprintf(stderr,
                "sabot plot %s: %s '%s': not two numbers A,B (allowed: A,B with A < B, %s)\n", sub,
                opt, v, unit);
        return 2;
    }
    if (!(lim[0] < lim[1])) {
        fprintf(stderr, "sabot plot %s: %s '%s': A must be below B (allowed: A,B with A < B, %s)\n",
                sub, opt, v, unit);
        return 2;
    }
    return 0;
}

/* Over 80 lines: one branch per subcommand and option of `sabot plot`. */
int sb_cli_plot(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *sub = argv[1];
    if (!strcmp(sub, "--help") || !strcmp(sub, "-h") || !strcmp(sub, "help")) {
        usage(stdout);
        return 0;
    }
    if (strcmp(sub, "trajectory") && strcmp(sub, "design") && strcmp(sub, "optimize") &&
        strcmp(sub, "pareto")) {
        fprintf(stderr,
                "sabot plot: unknown subcommand '%s' (allowed: trajectory, design, optimize, "
                "pareto; see sabot plot --help)\n",
                sub);
        return 2;
    }
    const char *out = NULL;
    int force = 0, view = SB_PLOT_VIEW_FRONT;
    sb_plot_traj_opts topts;
    sb_plot_traj_opts_init(&topts);
    const char **pos = calloc((size_t)argc, sizeof *pos);
    if (!pos) {
        fprintf(stderr, "sabot plot: out of memory\n");
        return 1;
    }
    size_t npos = 0;
    int rc = 0;
    for (int i = 2; i < argc && rc == 0; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            free(pos);
            return 0;
        }
        if (!strcmp(a, "--force")) {
            force = 1;
        } else if (!strcmp(a, "--out") || !strcmp(a, "--format") || !strcmp(a, "--xlim") ||
                   !strcmp(a, "--ylim") || (!strcmp(a, "--view") && !strcmp(sub, "pareto"))) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                fprintf(stderr, "sabot plot %s: %s needs a value\n", sub, a);
                rc = 2;
                break;
            }
            const char *v = argv[++i];
            int xl = !strcmp(a, "--xlim");
            if (!strcmp(a, "--out")) {
                out = v;
                if (sb_cli_check_out("plot", out)) rc = 2;
            } else if (xl || !strcmp(a, "--ylim")) {
                if (strcmp(sub, "trajectory")) {
                    fprintf(stderr,
                            "sabot plot %s: %s applies to plot trajectory only (allowed here: "
                            "--out, --format, --force)\n",
                            sub, a);
                    rc = 2;
                } else {
                    rc = parse_window(sub, a, v, xl ? topts.xlim : topts.ylim);
                    *(xl ? &topts.has_xlim : &topts.has_ylim) = 1;
                }
            } else if (!strcmp(a, "--view")) {
                if ((view = sb_plot_pareto_view_parse(v)) < 0) {
                    fprintf(stderr,
                            "sabot plot pareto: --view '%s' unknown (allowed: front, all)\n", v);
                    rc = 2;
                }
            } else if ((topts.formats = sb_plot_format_parse(v)) < 0) {
                fprintf(stderr, "sabot plot %s: --format '%s' unknown (allowed: svg, png, both)\n",
                        sub, v);
                rc = 2;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr,
                    "sabot plot %s: unknown option '%s' (allowed: --out, --format, --force%s)\n",
                    sub, a,
                    !strcmp(sub, "trajectory") ? ", --xlim, --ylim"
                    : !strcmp(sub, "pareto")   ? ", --view"
                                               : "");
            rc = 2;
        } else {
            pos[npos++] = a;
        }
    }
    if (rc == 0 && npos == 0) {
        fprintf(stderr, "sabot plot %s: missing %s (see sabot plot --help)\n", sub,
                !strcmp(sub, "trajectory") ? "RUN_DIR"
                : !strcmp(sub, "design")   ? "DESIGN.yaml"
                                           : "DIR");
        rc = 2;
    }
    if (rc == 0 && strcmp(sub, "trajectory") && npos > 1) {
        fprintf(stderr, "sabot plot %s: one %s expected, got %zu ('%s' ...)\n", sub,
                !strcmp(sub, "design") ? "design file" : "folder", npos, pos[1]);
        rc = 2;
    }
    if (rc == 0 && !out && (!strcmp(sub, "trajectory") || !strcmp(sub, "design"))) {
        fprintf(stderr, "sabot plot %s: missing --out DIR\n", sub);
        rc = 2;
    }
    if (rc != 0) {
        free(pos);
        return rc;
    }

    struct stat st;
    if ((!strcmp(sub, "optimize") || !strcmp(sub, "pareto")) &&
        (stat(pos[0], &st) != 0 || !S_ISDIR(st.st_mode))) {
        /* before the folder is taken as the output folder, which would make it */
        fprintf(stderr, "sabot plot %s: %s: no such folder\n", sub, pos[0]);
        free(pos);
        return 2;
    }
    rc = plot_into(sub, pos, npos, out ? out : pos[0], &topts, view, force);
    free(pos);
    return rc;
}
