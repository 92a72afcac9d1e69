/* cli_plot.c: `sabot plot`: figures of runs, designs, optimisations and Pareto fronts.
 * A thin layer over plot.h: parses the arguments, loads the design for `plot design`, and
 * maps the library's status to the exit status (0 written, 2 bad usage or input, including
 * an --out folder that cannot be written, 1 out of memory). Depends on plot.h and design.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sabot/design.h"
#include "sabot/plot.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sabot plot trajectory RUN_DIR... --out DIR [--format svg|png|both]\n"
            "       sabot plot design DESIGN.yaml --out DIR [--format svg|png|both]\n"
            "       sabot plot optimize DIR [--out DIR] [--format svg|png|both]\n"
            "       sabot plot pareto DIR [--out DIR] [--format svg|png|both]\n"
            "\n"
            "Figures (PLplot, cairo driver) as SVG and/or PNG; --format defaults to both.\n"
            "  trajectory  runs written by `sabot run DESIGN --out RUN_DIR` (trajectory.csv,\n"
            "              summary.json), one curve per run: cg_displacement, pitch,\n"
            "              heel_clearance (contact intervals shaded), axial_velocity, regime\n"
            "  design      the petal's section to scale on the projectile: design\n"
            "  optimize    a `sabot optimize` folder (history.csv, summary.json): convergence,\n"
            "              variables (written into DIR unless --out is given)\n"
            "  pareto      a `sabot pareto` folder (pareto.csv, optional baselines.csv): pareto\n"
            "\n"
            "Every figure of a command is written, or none: a missing folder, file or column or\n"
            "empty data stops the command with exit status 2 before anything is written.\n");
}

static int exit_code(int st)
{
    if (st == SB_OK) return 0;
    return st == SB_ERR_NOMEM ? 1 : 2; /* an unwritable --out is bad input too */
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
    int formats = SB_PLOT_BOTH;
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
        if (!strcmp(a, "--out") || !strcmp(a, "--format")) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                fprintf(stderr, "sabot plot %s: %s needs a value\n", sub, a);
                rc = 2;
                break;
            }
            const char *v = argv[++i];
            if (!strcmp(a, "--out")) {
                out = v;
                if (sb_cli_check_out("plot", out)) rc = 2;
            } else if ((formats = sb_plot_format_parse(v)) < 0) {
                fprintf(stderr, "sabot plot %s: --format '%s' unknown (allowed: svg, png, both)\n",
                        sub, v);
                rc = 2;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "sabot plot %s: unknown option '%s' (allowed: --out, --format)\n", sub,
                    a);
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

    char err[1024] = "";
    int st = SB_OK;
    if (!strcmp(sub, "trajectory")) {
        st = sb_plot_trajectory(pos, npos, out, formats, err, sizeof err);
    } else if (!strcmp(sub, "design")) {
        sb_design *d = malloc(sizeof *d);
        if (!d) {
            st = SB_ERR_NOMEM;
            snprintf(err, sizeof err, "out of memory");
        } else if ((st = sb_design_load(pos[0], d, err, sizeof err)) == SB_OK) {
            st = sb_plot_design(d, out, formats, err, sizeof err);
        } else if (st == SB_ERR_IO) {
            st = SB_ERR_INPUT; /* a design file that cannot be read is bad input */
        }
        free(d);
    } else if (!strcmp(sub, "optimize")) {
        st = sb_plot_optimize(pos[0], out ? out : pos[0], formats, err, sizeof err);
    } else {
        st = sb_plot_pareto(pos[0], out ? out : pos[0], formats, err, sizeof err);
    }
    free(pos);
    if (st != SB_OK) fprintf(stderr, "sabot plot %s: %s\n", sub, err);
    return exit_code(st);
}
