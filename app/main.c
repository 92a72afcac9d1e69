/* main.c: the `sabot` command-line program: dispatches to the subcommands of cli.h and checks
 * that standard output was written (sb_cli_finish). Depends on cli.h and version.h (sb_version:
 * the version of the library it runs with). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_robust.h"
#include "sabot/version.h"

static void usage(FILE *f)
{
    fprintf(
        f,
        "sabot %s: sabot-petal trajectory kernel and design optimizer\n"
        "\n"
        "usage: sabot COMMAND [ARGS...]\n"
        "\n"
        "commands:\n"
        "  gas        compressible-flow calculator (isentropic, normal, oblique, thetamax, pm,\n"
        "             pm-inverse, area-mach)\n"
        "  run        integrate one petal trajectory from a design file\n"
        "  coeffs     seated zero-incidence aerodynamic coefficients (paper Table 3)\n"
        "  optimize   optimise a design against an objective file (NLopt)\n"
        "  pareto     trace the contact-time / separation-distance trade-off\n"
        "  campaign   run a campaign of studies (threads, journal, --resume)\n"
        "  compare    design comparison table (md, csv, json)\n"
        "  plot       figures of runs, designs, optimisations and Pareto fronts\n"
        "  bench      benchmarks: trajectories/s, ns per load, RK4 vs CVODE, optimisations\n"
        "  discard    discard every petal of one sabot: the dart's lateral impulse\n"
        "  uncertainty statistics and Sobol indices of the discard under uncertain inputs\n"
        "  report     one self-contained HTML page of an output folder, for a design review\n"
        "\n"
        "`sabot COMMAND --help` describes each command; `sabot --version` prints the version.\n",
        sb_version());
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        usage(stdout);
        return sb_cli_finish("--help", 0);
    }
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
        printf("sabot %s\n", sb_version());
        return sb_cli_finish("--version", 0);
    }
    static const struct {
        const char *name;
        int (*fn)(int, char **);
    } cmds[] = {
        {"gas", sb_cli_gas},
        {"run", sb_cli_run},
        {"coeffs", sb_cli_coeffs},
        {"optimize", sb_cli_optimize},
        {"pareto", sb_cli_pareto},
        {"campaign", sb_cli_campaign},
        {"compare", sb_cli_compare},
        {"plot", sb_cli_plot},
        {"bench", sb_cli_bench},
        {"discard", sb_cli_discard},
        {"uncertainty", sb_cli_uncertainty},
        {"report", sb_cli_report},
    };
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (!strcmp(cmd, cmds[i].name)) return sb_cli_finish(cmd, cmds[i].fn(argc - 1, argv + 1));
    fprintf(stderr,
            "sabot: unknown command '%s' (allowed: gas, run, coeffs, optimize, pareto, "
            "campaign, compare, plot, bench, discard, uncertainty, report; see sabot --help)\n",
            cmd);
    return 2;
}
