/* fuzz_kernel.c: libFuzzer harness for the trajectory kernel, sb_run(), fed with random valid
 * designs: the input's bytes are decoded into bounded design parameters around
 * designs/lift-hole.yaml (scoop, ring, cavity, mass, flight, model, initial pitch rate, mode and
 * integrator), with a short run (until_downrange 0.5 m, max_steps 5000). A design that
 * sb_design_validate() refuses must say why; a valid one must run to SB_OK with finite metrics,
 * or fail cleanly with a message. Never a crash, NaN metric or undefined behaviour.
 * FUZZ_KERNEL_PRINT=1 writes each decoded design to stderr (to reproduce a finding). */
#include "fuzz_common.h"

#include <math.h>

#include "sabot/design.h"
#include "sabot/kernel.h"

static sb_design g_base;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    char err[4096];
    if (sb_design_load(SABOT_SOURCE_DIR "/designs/lift-hole.yaml", &g_base, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        abort();
    }
    return 0;
}

/* bounded parameters, in file units */
static const struct {
    const char *key;
    double lo, hi;
} params[] = {
    {"geometry.scoop.position_mm", 4, 30},
    {"geometry.scoop.radius_mm", 5, 12},
    {"geometry.scoop.angle_deg", 10, 80},
    {"geometry.ring.chamfer_angle_deg", 10, 60},
    {"geometry.ring.chamfer_height_mm", 0.2, 3.5},
    {"geometry.ring.web_fraction", 0, 1},
    {"geometry.cavity.start_mm", 10, 40},
    {"geometry.cavity.length_mm", 1, 25},
    {"geometry.cavity.amplitude_mm", 0, 8},
    {"mass.petal_mass_kg", 0.004, 0.04},
    {"flight.mach", 1.1, 6},
    {"model.pressure_recovery", 0.3, 1},
    {"initial.q_degps", -2000, 2000},
    {"initial.w_mps", -5, 5},
};
#define NPARAMS (sizeof params / sizeof params[0])

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2 * NPARAMS + 2) return 0;
    sb_design d = g_base;
    char err[4096] = "";
    for (size_t i = 0; i < NPARAMS; i++) {
        double u = (double)(data[2 * i] | data[2 * i + 1] << 8) / 65535.0;
        double v = params[i].lo + u * (params[i].hi - params[i].lo);
        if (sb_design_set_number(&d, params[i].key, v, err, sizeof err) != SB_OK) {
            fprintf(stderr, "set %s = %g: %s\n", params[i].key, v, err);
            abort();
        }
    }
    uint8_t sel = data[2 * NPARAMS], sel2 = data[2 * NPARAMS + 1];
    d.run.mode = (sb_mode)(sel % 3);
    d.run.integrator = (sel / 3) % 4 == 0 ? SB_INTEGRATOR_RK4 : SB_INTEGRATOR_CVODE;
    d.geom.chamfer_side = (sel2 & 1) ? SB_CHAMFER_INNER : SB_CHAMFER_OUTER;
    d.geom.cav_pressurised = (sel2 >> 1) & 1;
    d.model.windward = (sel2 >> 2) & 1 ? SB_WINDWARD_NONE : SB_WINDWARD_SHOCK_TRAIN;
    d.model.venting = (sel2 >> 3) & 1 ? SB_VENT_NONE : SB_VENT_LATERAL;
    d.model.expansion = (sel2 >> 4) & 1;
    if ((sel2 >> 5) & 1) d.mass.petal_mass = 0; /* the geometry's own mass */
    d.run.until_downrange = 0.5;
    d.run.max_steps = 5000;
    if (sb_design_validate(&d, err, sizeof err) != SB_OK) {
        if (!err[0]) abort(); /* a refusal says why */
        return 0;
    }
    if (getenv("FUZZ_KERNEL_PRINT")) /* reproduce a finding: the decoded design */
        sb_design_write(&d, stderr, err, sizeof err);
    sb_result res;
    err[0] = '\0';
    int rc = sb_run(&d, &res, err, sizeof err);
    if (rc != SB_OK) {
        if (!err[0]) {
            fprintf(stderr, "sb_run failed (%d) without a message\n", rc);
            abort();
        }
    } else {
        const char *const *names = sb_metric_names();
        for (size_t i = 0; names[i]; i++) {
            double v;
            int reached;
            if (sb_result_metric(&res, names[i], &v, &reached) != SB_OK) abort();
            if (reached && !isfinite(v)) {
                fprintf(stderr, "metric %s = %g\n", names[i], v);
                abort();
            }
        }
    }
    sb_result_free(&res);
    return 0;
}
