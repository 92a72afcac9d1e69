/* test_keytable.c: the one key-table engine (core/keytable.h) on a small table of its own, with
 * every kind of row the design file needs: a required section, a section that switches a flag
 * on, a comment, a number with a unit scale and a default, an `auto` key, a key where 0 means
 * unset, an integer, an enum. Checked: reading (located messages, the sections' flags), the
 * check of the stored values read from a file (at the key, the text as written) and set in
 * code ("WHERE: error: ..."), with a relation as its hook, defaults, values by row as numbers
 * and as text, the exact number text, and the writer's output, read back bit for bit. The
 * expected values and messages are written out by hand from the table below. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/keytable.h"

typedef struct toy {
    char name[16];
    double len;  /* m, from mm */
    double gap;  /* m, from mm; auto */
    double mass; /* kg; 0 = unset */
    int cells;
    int side;
    int has_extra;
    double extra_len; /* m, from mm */
} toy;

static const char *const side_words[] = {"outer", "inner", NULL};

static const sb_key toy_keys[] = {
    SB_KEY_COMMENT("description", "a free comment"),
    SB_KEY_STRING("name", toy, name, SB_KEY_REQUIRED, "name"),
    SB_KEY_SECTION("body", SB_KEY_REQUIRED, "the body"),
    SB_KEY_REAL_D("body.len_mm", toy, len, 1e-3, 45.0, 0, 1000, SB_KEY_REQUIRED | SB_KEY_LO_OPEN,
                  "length"),
    SB_KEY_REAL_D("body.gap_mm", toy, gap, 1e-3, SB_KEY_AUTO_VALUE, 0, 100, SB_KEY_AUTO, "gap"),
    SB_KEY_REAL_D("body.mass_kg", toy, mass, 1.0, 0.0, 0, 10, SB_KEY_ZERO_UNSET | SB_KEY_LO_OPEN,
                  "mass"),
    SB_KEY_INT_D("body.cells", toy, cells, 200, 1, 1000, 0, "cells"),
    SB_KEY_ENUM_D("body.side", toy, side, side_words, 1, 0, "side"),
    SB_KEY_SWITCH_SECTION("extra", toy, has_extra, 0, "an optional part"),
    SB_KEY_REAL_D("extra.len_mm", toy, extra_len, 1e-3, 5.0, 0, 20, SB_KEY_REQUIRED, "its length"),
};
static const sb_keytable toy_table = {toy_keys, SB_NKEYS(toy_keys), NULL};

static char err[1024];

/* The relation the check's hook makes after extra.len_mm: the extra part shorter than the
 * body. */
static int after(const sb_keytable *t, size_t i, const void *obj, const sb_keycheck *c, char *e,
                 size_t elen)
{
    const toy *y = obj;
    if (strcmp(t->keys[i].path, "extra.len_mm") != 0 || y->extra_len < y->len) return SB_OK;
    return sb_keytable_fail(t, c, "extra.len_mm", e, elen, "%g is not shorter than len_mm = %g",
                            y->extra_len * 1e3, y->len * 1e3);
}

/* Reads text as the design parser does: defaults, read, check. */
static int read_toy(const char *text, toy *y)
{
    sb_yaml_doc *doc = NULL;
    err[0] = '\0';
    int rc = sb_yaml_load_string(text, "t.yaml", &doc, err, sizeof err);
    if (rc != SB_OK) return rc;
    memset(y, 0, sizeof *y);
    sb_keytable_defaults(&toy_table, y);
    sb_ynode at[SB_NKEYS(toy_keys)];
    rc = sb_keytable_read(sb_yaml_root(doc), &toy_table, "", y, at, err, sizeof err);
    sb_keycheck c = {"t.yaml", "", at, after, NULL};
    if (rc == SB_OK) rc = sb_keytable_check(&toy_table, y, &c, err, sizeof err);
    sb_yaml_free(doc);
    return rc;
}

static void expect_error(const char *text, const char *msg)
{
    toy y;
    int rc = read_toy(text, &y);
    if (rc != SB_ERR_INPUT || strcmp(err, msg) != 0)
        fail_msg("'%s': rc %d, '%s' (want '%s')", text, rc, err, msg);
}

static void test_defaults_are_the_rows_own(void **state)
{
    (void)state;
    toy y;
    memset(&y, 0, sizeof y);
    sb_keytable_defaults(&toy_table, &y);
    assert_true(y.len == 45.0 * 1e-3);
    assert_true(y.gap == SB_KEY_AUTO_VALUE);
    assert_true(y.mass == 0.0);
    assert_int_equal(y.cells, 200);
    assert_int_equal(y.side, 1);
    assert_int_equal(y.has_extra, 0); /* a switch is the reader's, not a default */
    assert_true(y.extra_len == 5.0 * 1e-3);
}

static void test_reading_sections_switches_and_comments(void **state)
{
    (void)state;
    toy y;
    assert_int_equal(read_toy("description: hi\nname: a\nbody: {len_mm: 30}\n", &y), SB_OK);
    assert_string_equal(y.name, "a");
    assert_true(y.len == 30 * 1e-3);
    assert_int_equal(y.has_extra, 0);
    assert_int_equal(
        read_toy("name: a\nbody: {len_mm: 30, gap_mm: auto}\nextra: {len_mm: 9}\n", &y), SB_OK);
    assert_int_equal(y.has_extra, 1);
    assert_true(y.extra_len == 9 * 1e-3);
    assert_true(y.gap == SB_KEY_AUTO_VALUE);
    expect_error("name: a\n", "t.yaml:1:1: error: body: missing required section");
    expect_error("name: a\nbody: {len_mm: 30}\nextra: {}\n",
                 "t.yaml:3:8: error: extra.len_mm: missing required field");
    expect_error("name: a\nbody: {len_mm: 30}\nextar: 1\n",
                 "t.yaml:3:1: error: extar: unknown key 'extar': did you mean 'extra'? (allowed: "
                 "name, body, extra, description)");
    expect_error("description: [1]\nname: a\nbody: {len_mm: 30}\n",
                 "t.yaml:1:14: error: description: expected a string, found a list");
}

static void test_numbers_are_checked_after_the_whole_file_is_read(void **state)
{
    (void)state;
    /* a range: at the key, as written */
    expect_error("name: a\nbody: {len_mm: 1.0e4}\n",
                 "t.yaml:2:16: error: body.len_mm: 1.0e4 is out of range (allowed: (0, 1000])");
    /* a type error later in the file comes first: types at the read, ranges at the check */
    expect_error("name: a\nbody: {len_mm: 1.0e4, cells: 1.5}\n",
                 "t.yaml:2:30: error: body.cells: '1.5' is not an integer (allowed: [1, 1000])");
    expect_error("name: a\nbody: {len_mm: 30, gap_mm: big}\n",
                 "t.yaml:2:28: error: body.gap_mm: expected a number or the word auto (allowed: "
                 "[0, 100] or auto)");
    expect_error("name: a\nbody: {len_mm: 30, gap_mm: -1000}\n",
                 "t.yaml:2:28: error: body.gap_mm: -1000 is out of range (allowed: [0, 100] or "
                 "auto)");
    expect_error("name: a\nbody: {len_mm: 30, mass_kg: 0}\n",
                 "t.yaml:2:29: error: body.mass_kg: 0 is not allowed; leave the key out to leave "
                 "it unset (allowed: (0, 10])");
    /* the relation, at its key */
    expect_error("name: a\nbody: {len_mm: 8}\nextra: {len_mm: 9}\n",
                 "t.yaml:3:17: error: extra.len_mm: 9 is not shorter than len_mm = 8");
}

static void test_a_struct_set_in_code_meets_the_same_check(void **state)
{
    (void)state;
    toy y;
    assert_int_equal(read_toy("name: a\nbody: {len_mm: 30}\n", &y), SB_OK);
    sb_keycheck c = {"toy 'a'", "", NULL, after, NULL};
    assert_int_equal(sb_keytable_check(&toy_table, &y, &c, err, sizeof err), SB_OK);
    y.len = 2.0; /* 2000 mm */
    assert_int_equal(sb_keytable_check(&toy_table, &y, &c, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(err,
                        "toy 'a': error: body.len_mm: 2000 is out of range (allowed: (0, 1000])");
    y.len = NAN;
    assert_int_equal(sb_keytable_check(&toy_table, &y, &c, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(err,
                        "toy 'a': error: body.len_mm: not a finite number (allowed: (0, 1000])");
    /* a switched-off section is not checked; switched on, it is */
    y.len = 0.030;
    y.extra_len = 1.0;
    assert_int_equal(sb_keytable_check(&toy_table, &y, &c, err, sizeof err), SB_OK);
    y.has_extra = 1;
    assert_int_equal(sb_keytable_check(&toy_table, &y, &c, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(err,
                        "toy 'a': error: extra.len_mm: 1000 is out of range (allowed: [0, 20])");
    assert_false(sb_keytable_active(&toy_table, &(toy){0}, SB_NKEYS(toy_keys) - 1));
}

static void test_values_by_row_as_numbers_and_text(void **state)
{
    (void)state;
    toy y;
    memset(&y, 0, sizeof y);
    sb_keytable_defaults(&toy_table, &y);
    const sb_key *len = sb_keytable_find(&toy_table, "body.len_mm");
    const sb_key *gap = sb_keytable_find(&toy_table, "body.gap_mm");
    const sb_key *cells = sb_keytable_find(&toy_table, "body.cells");
    const sb_key *side = sb_keytable_find(&toy_table, "body.side");
    const sb_key *extra = sb_keytable_find(&toy_table, "extra.len_mm");
    double v = 0;
    assert_int_equal(sb_keytable_set_number(&toy_table, len, &y, 12.3, err, sizeof err), SB_OK);
    assert_true(y.len == 12.3 * 1e-3);
    assert_int_equal(sb_key_get_number(len, &y, &v), SB_OK);
    assert_true(v == 12.3); /* the file value that gives the stored double */
    assert_int_equal(sb_keytable_set_number(&toy_table, cells, &y, 2.5, err, sizeof err),
                     SB_ERR_INPUT);
    assert_string_equal(err, "body.cells: 2.5 is not an integer");
    assert_int_equal(sb_keytable_set_text(&toy_table, side, &y, "inenr", err, sizeof err),
                     SB_ERR_INPUT);
    assert_string_equal(err, "body.side: unknown value 'inenr', did you mean 'inner'? (allowed: "
                             "outer, inner)");
    assert_int_equal(sb_keytable_set_text(&toy_table, gap, &y, "0.25", err, sizeof err), SB_OK);
    char buf[64];
    assert_int_equal(sb_key_get_text(gap, &y, buf, sizeof buf), SB_OK);
    assert_string_equal(buf, "0.25");
    assert_int_equal(sb_keytable_set_text(&toy_table, gap, &y, "auto", err, sizeof err), SB_OK);
    assert_int_equal(sb_key_get_text(gap, &y, buf, sizeof buf), SB_OK);
    assert_string_equal(buf, "auto");
    /* a key of a switch section turns it on */
    assert_int_equal(sb_keytable_set_text(&toy_table, extra, &y, "3", err, sizeof err), SB_OK);
    assert_int_equal(y.has_extra, 1);
    assert_int_equal(sb_key_check_value(len, 1000.5, err, sizeof err), SB_ERR_INPUT);
    assert_string_equal(err, "1000.5 out of range (allowed: (0, 1000], as body.len_mm)");
    /* the exact shortest text */
    assert_int_equal((int)sb_key_format_exact(buf, sizeof buf, 120.0), 3);
    assert_string_equal(buf, "120");
    assert_true(sb_key_file_value(0.1 * 1e-3, 1e-3) == 0.1);
}

static void test_the_writer_writes_what_the_reader_reads_back(void **state)
{
    (void)state;
    toy y, z;
    assert_int_equal(read_toy("name: \"a\\\"b\"\nbody: {len_mm: 0.1, gap_mm: 7}\n", &y), SB_OK);
    y.cells = 50000; /* out of range, but written in full (its shortest text is 5e+04) */
    char text[2048];
    FILE *f = fmemopen(text, sizeof text, "w");
    assert_non_null(f);
    assert_int_equal(sb_keytable_write(&toy_table, &y, f), SB_OK);
    fclose(f);
    assert_string_equal(text, "name: \"a\\\"b\"  # name\n"
                              "\nbody:  # the body\n"
                              "  len_mm: 0.1  # length (allowed: (0, 1000])\n"
                              "  gap_mm: 7  # gap (allowed: [0, 100] or auto)\n"
                              "# body.mass_kg: not set (mass)\n"
                              "  cells: 50000  # cells (allowed: [1, 1000])\n"
                              "  side: inner  # side: outer | inner\n"
                              "# extra: none (an optional part)\n");
    y.cells = 500; /* in range again, to be read back */
    f = fmemopen(text, sizeof text, "w");
    assert_int_equal(sb_keytable_write(&toy_table, &y, f), SB_OK);
    fclose(f);
    assert_int_equal(read_toy(text, &z), SB_OK);
    assert_string_equal(y.name, z.name);
    assert_memory_equal(&y.len, &z.len, sizeof y.len); /* bit for bit */
    assert_memory_equal(&y.gap, &z.gap, sizeof y.gap);
    assert_true(z.mass == 0.0 && z.cells == 500 && z.side == 1 && z.has_extra == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_the_rows_own),
        cmocka_unit_test(test_reading_sections_switches_and_comments),
        cmocka_unit_test(test_numbers_are_checked_after_the_whole_file_is_read),
        cmocka_unit_test(test_a_struct_set_in_code_meets_the_same_check),
        cmocka_unit_test(test_values_by_row_as_numbers_and_text),
        cmocka_unit_test(test_the_writer_writes_what_the_reader_reads_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
