/* fuzz_design.c: libFuzzer harness for the design-file parser, sb_design_load_string(): any text
 * either loads to a design that validates and writes back to the same design, or fails with a
 * one-line "error:" message. Never a crash, a leak or undefined behaviour (ASan/UBSan). */
#include "fuzz_common.h"

#include "sabot/design.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (!text) return 0;
    sb_design d;
    char err[4096] = "";
    int rc = sb_design_load_string(text, "fuzz.yaml", &d, err, sizeof err);
    if (rc != SB_OK) {
        fuzz_check_message(err, "sb_design_load_string");
    } else {
        if (sb_design_validate(&d, err, sizeof err) != SB_OK) {
            fprintf(stderr, "loaded design does not validate: %s\n", err);
            abort();
        }
        /* round trip: what sb_design_write writes loads back to the same numbers */
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        if (!f) abort();
        rc = sb_design_write(&d, f, err, sizeof err);
        fclose(f);
        if (rc != SB_OK) abort();
        sb_design d2;
        if (sb_design_load_string(buf, "fuzz-written.yaml", &d2, err, sizeof err) != SB_OK) {
            fprintf(stderr, "written design does not load back: %s\n--\n%s\n", err, buf);
            abort();
        }
        const char *const *keys = sb_design_number_keys();
        for (size_t i = 0; keys[i]; i++) {
            double a, b;
            if (sb_design_get_number(&d, keys[i], &a) != SB_OK ||
                sb_design_get_number(&d2, keys[i], &b) != SB_OK)
                continue;
            if (!(a == b || (a != a && b != b))) {
                fprintf(stderr, "round trip changes %s: %.17g -> %.17g\n", keys[i], a, b);
                abort();
            }
        }
        free(buf);
    }
    free(text);
    return 0;
}
