/* cli_report.c: `sabot report DIR [--out FILE] [--force] [--design FILE]`: one self-contained
 * HTML page for a design review of an output folder. A thin layer over report.h: parses the
 * arguments, maps the library's status to the exit status (0 written, 2 bad usage or input: a
 * folder that is no sabot output, an output file refused; 1 a failed write or no memory) and
 * prints the page's path. Depends on cli.h, report.h, version.h. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "sabot/report.h"
#include "sabot/version.h"

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: sabot report DIR [--out FILE] [--force] [--design DESIGN.yaml]\n"
        "\n"
        "One self-contained HTML page (no network: figures inline as SVG, no external\n"
        "style, script or font) for a design review of DIR, the --out folder of `sabot run`,\n"
        "`optimize`, `pareto`, `campaign` (every study) or `uncertainty`, or a campaign's\n"
        "study folder: the design drawings, the variables with their bounds, the active\n"
        "constraints, the sensitivities, the metrics in engineering units (ms, mm, g, deg,\n"
        "m/s, N s, MPa), a campaign's table of studies, every figure of the folder (those it\n"
        "lacks drawn), the model's settings, the version and commit, and what the model\n"
        "leaves out.\n"
        "  --out FILE     the page (default DIR/report.html; a name ending in .html)\n"
        "  --force        replace an existing page\n"
        "  --design FILE  a run folder's design file, drawn on the page (a run's folder\n"
        "                 does not hold its design)\n"
        "\n"
        "An existing page is refused without --force (exit 2). The page is written whole or\n"
        "not at all; in a folder of sabot's outputs it joins the folder's set (the folder is\n"
        "locked while it is written). Exit status: 0 written, 1 a failed write, 2 bad usage\n"
        "or input (a folder that is no sabot output, a malformed file of it: the file named).\n");
}

int sb_cli_report(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL, *design = NULL;
    int force = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (!strcmp(a, "--force")) {
            force = 1;
        } else if (!strcmp(a, "--out") || !strcmp(a, "--design")) {
            if (i + 1 >= argc || !argv[i + 1][0]) return sb_cli_missing_value("report", a);
            *(!strcmp(a, "--out") ? &out : &design) = argv[++i];
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr,
                    "sabot report: unknown option '%s' (allowed: --out, --force, --design, "
                    "--help)\n",
                    a);
            return 2;
        } else if (dir) {
            fprintf(stderr, "sabot report: one folder expected, got '%s' and '%s'\n", dir, a);
            return 2;
        } else {
            dir = a;
        }
    }
    if (!dir) {
        fprintf(stderr, "sabot report: missing DIR (see sabot report --help)\n");
        return 2;
    }
    char program[64], err[4096] = "";
    sb_report_kind kind = 0;
    if (design && sb_report_kind_of(dir, &kind, err, sizeof err) == SB_OK &&
        kind != SB_REPORT_RUN) {
        fprintf(stderr,
                "sabot report: --design: %s is a %s folder, whose designs the report finds "
                "itself (allowed: a run folder)\n",
                dir, sb_report_kind_name(kind));
        return 2;
    }
    snprintf(program, sizeof program, "sabot %s", sb_version());
    sb_report_options opt = {design, program};
    int st = sb_report_write(dir, out, force, &opt, err, sizeof err);
    if (st != SB_OK) {
        fprintf(stderr, "sabot report: %s\n", err);
        return st == SB_ERR_IO || st == SB_ERR_NOMEM ? 1 : 2;
    }
    if (out)
        printf("report: %s\n", out);
    else
        printf("report: %s/report.html\n", dir);
    return 0;
}
