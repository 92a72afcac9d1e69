/* test_locale.c: the library's numbers do not depend on the caller's locale (docs/library.md,
 * docs/reliability.md). Under a decimal-comma LC_NUMERIC (de_DE, generated with localedef into
 * a temporary LOCPATH when the system has none), every number the library writes or reads has
 * a decimal point: a design written and loaded back, a design file loaded, a number parsed, a
 * value set from its text, a trajectory table, a run's summary.json, a range message. The test
 * first shows the locale in force (printf writes 12,5) so that it can fail; it is skipped, with
 * the reason, where no decimal-comma locale can be had. The caller's locale is left as it was. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sabot/input.h"
#include "sabot/output.h"
#include "kernel_testutil.h"

/* Under LeakSanitizer: glibc's newlocale, with LOCPATH set (the generated locale's folder),
 * leaks the search path it splits with __argz_add_sep (41 bytes a call, glibc 2.36), inside
 * glibc and only when LOCPATH is set. That allocation alone is suppressed: a leak of sabot's
 * own still fails the test. The hook is read by LeakSanitizer only. */
const char *__lsan_default_suppressions(void);
__attribute__((visibility("default"))) const char *__lsan_default_suppressions(void)
{
    return "leak:__argz_add_sep\n";
}

static char locdir[] = "/tmp/sabot-locale.XXXXXX";
static int have_comma;

/* A decimal-comma LC_NUMERIC, from the system or generated; 1 when in force. */
static int comma_locale(void)
{
    static const char *const names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", NULL};
    for (int i = 0; names[i]; i++)
        if (setlocale(LC_NUMERIC, names[i])) return 1;
    if (!mkdtemp(locdir)) return 0;
    char cmd[256];
    snprintf(cmd, sizeof cmd, "localedef -i de_DE -f UTF-8 %s/de_DE.UTF-8 >/dev/null 2>&1", locdir);
    if (system(cmd) != 0) return 0;
    setenv("LOCPATH", locdir, 1);
    return setlocale(LC_NUMERIC, "de_DE.UTF-8") != NULL;
}

static int group_setup(void **st)
{
    (void)st;
    have_comma = comma_locale();
    if (!have_comma)
        fprintf(stderr, "test_locale: no decimal-comma locale (no de_DE and no localedef with "
                        "its sources: Debian's package locales): the tests are skipped\n");
    return 0;
}

static int group_teardown(void **st)
{
    (void)st;
    setlocale(LC_NUMERIC, "C");
    char cmd[300];
    if (strcmp(locdir + strlen(locdir) - 6, "XXXXXX") != 0) {
        snprintf(cmd, sizeof cmd, "rm -rf %s", locdir);
        if (system(cmd) != 0) return 1;
    }
    return 0;
}

#define NEED_COMMA()                                                                               \
    do {                                                                                           \
        if (!have_comma) skip();                                                                   \
    } while (0)

static void test_the_locale_in_force_writes_a_decimal_comma(void **st)
{
    (void)st;
    NEED_COMMA();
    char buf[32];
    snprintf(buf, sizeof buf, "%g", 12.5);
    assert_string_equal(buf, "12,5"); /* else the other tests prove nothing */
}

/* The whole of a FILE written by fn into memory. */
static char *mem_text(int (*fn)(void *ud, FILE *f), void *ud)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    assert_int_equal(fn(ud, f), SB_OK);
    fclose(f);
    return buf;
}

static int write_design(void *ud, FILE *f)
{
    char err[512];
    return sb_design_write(ud, f, err, sizeof err);
}

static void test_a_design_is_written_and_loaded_with_a_decimal_point(void **st)
{
    (void)st;
    NEED_COMMA();
    sb_design d, back;
    sb_design_defaults(&d); /* bore radius 12.5 mm, T 288.15 K */
    char *text = mem_text(write_design, &d);
    assert_non_null(strstr(text, "bore_radius_mm: 12.5"));
    assert_non_null(strstr(text, "T_inf_K: 288.15"));
    assert_null(strstr(text, "12,5"));
    char err[1024];
    int rc = sb_design_load_string(text, "written.yaml", &back, err, sizeof err);
    if (rc != SB_OK) fail_msg("%s", err);
    assert_true(back.geom.R_b == d.geom.R_b && back.flight.T_inf == d.flight.T_inf);
    free(text);
}

static void test_a_shipped_design_loads_the_same_as_in_the_c_locale(void **st)
{
    (void)st;
    NEED_COMMA();
    sb_design a, b;
    load("conventional", &a); /* under the comma locale */
    setlocale(LC_NUMERIC, "C");
    load("conventional", &b);
    setlocale(LC_NUMERIC, "de_DE.UTF-8");
    assert_memory_equal(&a.geom, &b.geom, sizeof a.geom);
    assert_memory_equal(&a.flight, &b.flight, sizeof a.flight);
}

static void test_numbers_and_texts_are_read_with_a_decimal_point(void **st)
{
    (void)st;
    NEED_COMMA();
    double x = 0.0;
    assert_int_equal(sb_parse_number("12.5", &x), SB_NUM_OK);
    assert_true(x == 12.5);
    sb_design d;
    sb_design_defaults(&d);
    char err[512], buf[64];
    assert_int_equal(sb_design_set_text(&d, "geometry.bore_radius_mm", "13.25", err, sizeof err),
                     SB_OK);
    assert_true(d.geom.R_b == 13.25e-3);
    assert_int_equal(sb_design_get_text(&d, "geometry.bore_radius_mm", buf, sizeof buf), SB_OK);
    assert_string_equal(buf, "13.25");
    assert_int_equal(sb_design_check_range("flight.mach", 0.5, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "0.5 out of range"));
}

static int write_csv(void *ud, FILE *f)
{
    return sb_result_write_csv(ud, f);
}

static void test_a_run_writes_its_table_and_summary_with_a_decimal_point(void **st)
{
    (void)st;
    NEED_COMMA();
    sb_design d;
    load("conventional", &d);
    d.run.until_downrange = 0.05;
    sb_result r;
    run_ok(&d, &r);
    char *csv = mem_text(write_csv, &r);
    assert_non_null(strchr(csv, '.'));
    /* every comma separates columns: each line has as many as the header */
    size_t cols = 0;
    for (const char *p = csv; *p && *p != '\n'; p++)
        cols += *p == ',';
    for (const char *line = csv; *line; line = strchr(line, '\n') + 1) {
        size_t n = 0;
        const char *p = line;
        for (; *p && *p != '\n'; p++)
            n += *p == ',';
        assert_int_equal(n, cols);
        if (!*p) break;
    }
    free(csv);
    char *json = sb_result_summary_text(&d, &r, 0);
    assert_non_null(json);
    assert_null(strstr(json, "0,0")); /* a comma in a number: "0,05" */
    assert_non_null(strstr(json, "0.05"));
    free(json);
    sb_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_locale_in_force_writes_a_decimal_comma),
        cmocka_unit_test(test_a_design_is_written_and_loaded_with_a_decimal_point),
        cmocka_unit_test(test_a_shipped_design_loads_the_same_as_in_the_c_locale),
        cmocka_unit_test(test_numbers_and_texts_are_read_with_a_decimal_point),
        cmocka_unit_test(test_a_run_writes_its_table_and_summary_with_a_decimal_point),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
