/* cli_bench.c: `sabot bench [--json] [--quick] [--repeats N] [--source DIR]`: a thin layer over
 * bench.h. Prints the benchmark figures as text tables, or one JSON object with --json.
 * Progress goes to stderr. Exit status: 0 done, 1 a benchmark failed, 2 bad usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "cli.h"

static void bench_usage(FILE *f)
{
    fprintf(f, "usage: sabot bench [--json] [--quick] [--repeats N] [--source DIR] [--quiet]\n"
               "Benchmarks the kernel on the shipped designs (designs/*.yaml, every mode), the\n"
               "shipped objectives' optimisations, a small campaign on 1 and 2 threads and the\n"
               "gas-dynamics primitives. Figures are medians of N runs (default 5, 3 with\n"
               "--quick, which also caps the optimisation budgets to keep it under ~20 s).\n"
               "DIR holds designs/ and objectives/ (default: $SABOT_SOURCE_DIR, else .).\n");
}

int sb_cli_bench(int argc, char **argv)
{
    sb_bench_opts o;
    memset(&o, 0, sizeof o);
    int json = 0, quiet = 0;
    o.source_dir = getenv("SABOT_SOURCE_DIR");
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "--source") || !strcmp(a, "--repeats")) && i + 1 >= argc)
            return sb_cli_missing_value("bench", a);
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            bench_usage(stdout);
            return 0;
        } else if (!strcmp(a, "--json")) {
            json = 1;
        } else if (!strcmp(a, "--quick")) {
            o.quick = 1;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "--source")) {
            o.source_dir = argv[++i];
        } else if (!strcmp(a, "--repeats")) {
            double v;
            if (sb_cli_number("bench", a, argv[++i], &v)) return 2;
            if (v < 1 || v > 32 || v != (int)v) {
                fprintf(stderr, "sabot bench: --repeats: '%s' is not an integer in 1..32\n",
                        argv[i]);
                return 2;
            }
            o.repeats = (int)v;
        } else {
            fprintf(stderr,
                    "sabot bench: unknown option '%s' (allowed: --json, --quick, --repeats N, "
                    "--source DIR, --quiet)\n",
                    a);
            return 2;
        }
    }
    o.log = quiet ? NULL : stderr;
    json_t *j = NULL;
    char err[1024] = "";
    if (sb_bench_run(&o, &j, err, sizeof err) != 0) {
        fprintf(stderr, "sabot bench: %s\n", err);
        return 1;
    }
    if (json) {
        json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(6));
        fputc('\n', stdout);
    } else {
        sb_bench_print(j, stdout);
    }
    json_decref(j);
    return 0;
}
