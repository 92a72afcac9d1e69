/* fuzz_objective.c: libFuzzer harness for the objective-file parser, sb_objective_load_string()
 * (relative paths from the source's objectives/ folder, so base_design: ../designs/X.yaml loads
 * a shipped design): any text loads or fails with a one-line "error:" message; a loaded
 * objective's bounds are ordered and hold its initial point. Never a crash or a leak. */
#include "fuzz_common.h"

#include "sabot/objective.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (!text) return 0;
    sb_objective *obj = NULL;
    char err[4096] = "";
    int rc = sb_objective_load_string(text, "fuzz.yaml", SABOT_SOURCE_DIR "/objectives", &obj, err,
                                      sizeof err);
    if (rc != SB_OK) {
        fuzz_check_message(err, "sb_objective_load_string");
        if (obj) sb_objective_free(obj);
    } else {
        size_t n = sb_objective_nvars(obj);
        for (size_t i = 0; i < n; i++) {
            double lo, hi, x0;
            sb_objective_var_bounds(obj, i, &lo, &hi, &x0);
            if (!(lo < hi && x0 >= lo && x0 <= hi)) {
                fprintf(stderr, "variable %zu: bounds [%g, %g] initial %g\n", i, lo, hi, x0);
                abort();
            }
        }
        sb_objective_free(obj);
    }
    free(text);
    return 0;
}
