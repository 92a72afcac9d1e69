/* run_design.c: the smallest use of the installed sabot kernel: load a design file, integrate
 * its petal trajectory and print the metrics, as `sabot run DESIGN.yaml` does.
 *
 *   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
 *   cmake --build build-examples && build-examples/run_design designs/conventional.yaml
 *
 * Links sabot::sabot_kernel only (no JSON, NLopt, MPI or plotting). Exit status 0 on success,
 * 1 when the run fails, 2 for a bad design file. */
#include <stdio.h>

#include <sabot/sabot.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: run_design DESIGN.yaml\n");
        return 2;
    }
    /* the library's own version (a shared library may be newer than these headers) */
    printf("library_version %s\n", sb_version());
    char err[1024];
    sb_design d;
    if (sb_design_load(argv[1], &d, err, sizeof err) != SB_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sb_result r;
    int rc = sb_run(&d, &r, err, sizeof err);
    if (rc != SB_OK) {
        fprintf(stderr, "run_design: %s: %s\n", argv[1], err);
        sb_result_free(&r);
        return 1;
    }
    printf("design %s, mode %s\n", d.name, sb_mode_name(d.run.mode));
    for (const char *const *name = sb_metric_names(); *name; name++) {
        double v;
        int reached;
        if (sb_result_metric(&r, *name, &v, &reached) != SB_OK) continue;
        if (reached)
            printf("%-32s %.9g\n", *name, v);
        else
            printf("%-32s not reached\n", *name);
    }
    sb_result_free(&r);
    return 0;
}
