/* test_yamlutil.c: the validated-YAML layer (yamlutil.h): loading, node positions, typed
 * scalars, key checks with suggestions, and the one-line "FILE:LINE:COL: error: FIELD: ..."
 * messages; and its public face (sabot/input.h): the number reader and where a file sets a
 * field. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "core/yamlutil.h"
#include "sabot/input.h"

static char err[1024];

static sb_yaml_doc *load_ok(const char *text)
{
    sb_yaml_doc *doc = NULL;
    err[0] = '\0';
    int rc = sb_yaml_load_string(text, "t.yaml", &doc, err, sizeof err);
    if (rc != SB_OK) fail_msg("unexpected load failure: %s", err);
    return doc;
}

/* The message starts with prefix, contains phrase and is one line. */
static void assert_msg(const char *prefix, const char *phrase)
{
    if (strncmp(err, prefix, strlen(prefix)) != 0)
        fail_msg("message '%s' does not start with '%s'", err, prefix);
    if (phrase && !strstr(err, phrase)) fail_msg("message '%s' lacks '%s'", err, phrase);
    assert_null(strchr(err, '\n'));
}

static void test_node_positions_are_one_based(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("a: 1\nsec:\n  b: two\n  list: [1, 2, 3]\n");
    sb_ynode root = sb_yaml_root(doc);
    assert_true(sb_ynode_is_map(root));
    assert_int_equal(sb_ymap_len(root), 2);
    sb_ynode a = sb_ymap_get(root, "a");
    assert_true(sb_ynode_is_scalar(a));
    assert_int_equal(sb_ynode_line(a), 1);
    assert_int_equal(sb_ynode_col(a), 4);
    sb_ynode sec = sb_ymap_get(root, "sec");
    assert_true(sb_ynode_is_map(sec));
    sb_ynode b = sb_ymap_get(sec, "b");
    assert_string_equal(sb_ynode_scalar(b), "two");
    assert_int_equal(sb_ynode_line(b), 3);
    assert_int_equal(sb_ynode_col(b), 6);
    sb_ynode list = sb_ymap_get(sec, "list");
    assert_true(sb_ynode_is_seq(list));
    assert_int_equal(sb_yseq_len(list), 3);
    assert_string_equal(sb_ynode_scalar(sb_yseq_at(list, 2)), "3");
    assert_false(sb_ynode_present(sb_yseq_at(list, 3)));
    assert_false(sb_ynode_present(sb_ymap_get(root, "missing")));
    sb_ynode kn, vn;
    assert_string_equal(sb_ymap_key_at(root, 1, &kn, &vn), "sec");
    assert_int_equal(sb_ynode_line(kn), 2);
    assert_int_equal(sb_ynode_col(kn), 1);
    assert_string_equal(sb_yaml_name(doc), "t.yaml");
    sb_yaml_free(doc);
}

static void test_syntax_error_reports_libyaml_line_and_column(void **state)
{
    (void)state;
    sb_yaml_doc *doc = NULL;
    /* The second ':' on line 2 (column 9) is not allowed in a plain scalar's context. */
    int rc = sb_yaml_load_string("a: 1\nb: 2.5: 3\n", "t.yaml", &doc, err, sizeof err);
    assert_int_equal(rc, SB_ERR_INPUT);
    assert_null(doc);
    assert_msg("t.yaml:2:7: error: yaml:", "mapping values are not allowed");
}

static void test_tab_indentation_is_an_error_with_a_hint(void **state)
{
    (void)state;
    sb_yaml_doc *doc = NULL;
    int rc = sb_yaml_load_string("a:\n\tb: 1\n", "t.yaml", &doc, err, sizeof err);
    assert_int_equal(rc, SB_ERR_INPUT);
    assert_msg("t.yaml:2:1: error: yaml:", "tabs cannot indent YAML");
}

static void test_empty_and_multi_document_files_are_rejected(void **state)
{
    (void)state;
    sb_yaml_doc *doc = NULL;
    assert_int_equal(sb_yaml_load_string("# only a comment\n", "t.yaml", &doc, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:1:1: error: yaml:", "empty");
    assert_int_equal(sb_yaml_load_string("a: 1\n---\nb: 2\n", "t.yaml", &doc, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:2:1: error: yaml:", "second document");
    assert_null(doc);
}

static void test_missing_file_reports_strerror(void **state)
{
    (void)state;
    sb_yaml_doc *doc = NULL;
    int rc = sb_yaml_load_file("/nonexistent-dir/x.yaml", &doc, err, sizeof err);
    assert_int_equal(rc, SB_ERR_INPUT);
    assert_string_equal(err,
                        "/nonexistent-dir/x.yaml: error: cannot open: No such file or directory");
}

/* A new temporary file holding text; its name into path (a mkstemp template). */
static void temp_file(char *path, const char *text)
{
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* path rewritten to hold text. */
static void rewrite(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void test_load_file_reads_and_names_the_file(void **state)
{
    (void)state;
    char path[] = "/tmp/sabot-yamlutil-XXXXXX";
    temp_file(path, "x: 2.5\ny:\n  z: [\n");
    sb_yaml_doc *doc = NULL;
    int rc = sb_yaml_load_file(path, &doc, err, sizeof err);
    assert_int_equal(rc, SB_ERR_INPUT);
    char prefix[64];
    snprintf(prefix, sizeof prefix, "%s:4:1: error: yaml:", path);
    assert_msg(prefix, NULL);
    rewrite(path, "x: 2.5\n");
    assert_int_equal(sb_yaml_load_file(path, &doc, err, sizeof err), SB_OK);
    assert_string_equal(sb_yaml_name(doc), path);
    double x = 0;
    assert_int_equal(sb_yget_number(sb_yaml_root(doc), "x", "", 0, 10, &x, err, sizeof err), SB_OK);
    assert_true(x == 2.5);
    sb_yaml_free(doc);
    unlink(path);
}

static void test_suggest_finds_nearest_within_three_edits(void **state)
{
    (void)state;
    const char *const words[] = {"start_mm", "length_mm", "amplitude_mm", "pressurised", NULL};
    assert_string_equal(sb_suggest("amplitud_mm", words), "amplitude_mm"); /* 1 deletion */
    assert_string_equal(sb_suggest("lenght_mm", words), "length_mm");      /* 1 transposition */
    assert_string_equal(sb_suggest("pressurized", words), "pressurised");  /* 1 substitution */
    assert_string_equal(sb_suggest("strt_m", words), "start_mm");          /* 2 edits */
    assert_string_equal(sb_suggest("sXaXt_mX", words), "start_mm");        /* exactly 3 */
    assert_null(sb_suggest("sXaXt_XX", words));                            /* 4: too far */
    assert_null(sb_suggest("velocity", words));
    const char *const cavity[] = {"scoop", "ring", "cavity", NULL};
    assert_string_equal(sb_suggest("cavty", cavity), "cavity");
}

static void test_check_keys_unknown_key_names_the_suggestion(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("cavity:\n  start_mm: 1\n  amplitud_mm: 3\n");
    sb_ynode cav = sb_ymap_get(sb_yaml_root(doc), "cavity");
    const char *const allowed[] = {"start_mm", "length_mm", "amplitude_mm", NULL};
    int rc = sb_ymap_check_keys(cav, allowed, "geometry.cavity", err, sizeof err);
    assert_int_equal(rc, SB_ERR_INPUT);
    assert_msg("t.yaml:3:3: error: geometry.cavity.amplitud_mm: unknown key 'amplitud_mm': did "
               "you mean 'amplitude_mm'?",
               "(allowed: start_mm, length_mm, amplitude_mm)");
    const char *const other[] = {"start_mm", "amplitud_mm", NULL};
    assert_int_equal(sb_ymap_check_keys(cav, other, "geometry.cavity", err, sizeof err), SB_OK);
    const char *const none_near[] = {"zzz", NULL};
    assert_int_equal(sb_ymap_check_keys(cav, none_near, "", err, sizeof err), SB_ERR_INPUT);
    assert_msg("t.yaml:2:3: error: start_mm: unknown key 'start_mm' (allowed: zzz)", NULL);
    sb_yaml_free(doc);
}

static void test_check_keys_rejects_a_duplicated_key(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("flight:\n  mach: 3\n  p_inf_Pa: 1\n  mach: 4\n");
    sb_ynode fl = sb_ymap_get(sb_yaml_root(doc), "flight");
    const char *const allowed[] = {"mach", "p_inf_Pa", NULL};
    assert_int_equal(sb_ymap_check_keys(fl, allowed, "flight", err, sizeof err), SB_ERR_INPUT);
    assert_msg("t.yaml:4:3: error: flight.mach: duplicated key 'mach'", "first given at line 2");
    sb_yaml_free(doc);
}

static void test_require_map_missing_and_wrong_type(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("a: 1\nb:\n  c: 2\n");
    sb_ynode root = sb_yaml_root(doc), out;
    assert_int_equal(sb_ymap_require_map(root, "b", "", &out, err, sizeof err), SB_OK);
    assert_true(sb_ynode_is_map(out));
    assert_int_equal(sb_ymap_require_map(root, "a", "", &out, err, sizeof err), SB_ERR_INPUT);
    assert_msg("t.yaml:1:4: error: a: expected a section", "found a scalar");
    sb_ynode b = sb_ymap_get(root, "b");
    assert_int_equal(sb_ymap_require_map(b, "d", "b", &out, err, sizeof err), SB_ERR_INPUT);
    assert_msg("t.yaml:3:3: error: b.d: missing required section", NULL);
    sb_yaml_free(doc);
}

static void test_numbers_must_be_finite_bare_decimals(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("ok: -1.25e-3\nunit: 12mm\nnan: nan\ninf: .inf\nbig: 1e999\n"
                               "quoted: \"3\"\nmap: {a: 1}\nempty:\nhex: 0x10\nword: true\n");
    sb_ynode root = sb_yaml_root(doc);
    double v = 7;
    assert_int_equal(sb_yget_number(root, "ok", "s", -INFINITY, INFINITY, &v, err, sizeof err),
                     SB_OK);
    assert_true(v == -1.25e-3);
    static const struct {
        const char *key, *prefix, *phrase;
    } bad[] = {
        {"unit", "t.yaml:2:7: error: s.unit:", "'12mm' is not a number"},
        {"nan", "t.yaml:3:6: error: s.nan:", "'nan' is not a finite number"},
        {"inf", "t.yaml:4:6: error: s.inf:", "'.inf' is not a finite number"},
        {"big", "t.yaml:5:6: error: s.big:", "'1e999' is not a finite number"},
        {"quoted", "t.yaml:6:9: error: s.quoted:", "expected a number, found a quoted string"},
        {"map", "t.yaml:7:6: error: s.map:", "expected a number, found a mapping"},
        {"empty", "t.yaml:8:", "found an empty value"},
        {"hex", "t.yaml:9:6: error: s.hex:", "'0x10' is not a number"},
        {"word", "t.yaml:10:7: error: s.word:", "'true' is not a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 7;
        int rc = sb_yget_number(root, bad[i].key, "s", -INFINITY, INFINITY, &v, err, sizeof err);
        assert_int_equal(rc, SB_ERR_INPUT);
        assert_msg(bad[i].prefix, bad[i].phrase);
        assert_true(v == 7);
    }
    sb_yaml_free(doc);
}

static void test_number_range_and_optional_forms(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("mach: 0.8\n");
    sb_ynode root = sb_yaml_root(doc);
    double v = 3;
    assert_int_equal(sb_yget_number(root, "mach", "flight", 1, 50, &v, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:1:7: error: flight.mach: 0.8 is out of range (allowed: [1, 50])", NULL);
    assert_int_equal(sb_yget_number_opt(root, "gamma", "flight", 1, 2, &v, err, sizeof err), SB_OK);
    assert_true(v == 3); /* absent: left as it is */
    assert_int_equal(sb_yget_number(root, "gamma", "flight", 1, 2, &v, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:1:1: error: flight.gamma: missing required field", NULL);
    sb_yaml_free(doc);
}

static void test_integers_booleans_strings_and_enums(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("n: 1.5\nm: 2e3\nb1: yes\nb2: False\nb3: maybe\ns: hello\n"
                               "w: shocktrain\nw2: none\n");
    sb_ynode root = sb_yaml_root(doc);
    long l = 0;
    assert_int_equal(sb_ynode_integer(sb_ymap_get(root, "n"), "run.n", 1, 100, &l, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:1:4: error: run.n: '1.5' is not an integer", NULL);
    assert_int_equal(sb_ynode_integer(sb_ymap_get(root, "m"), "m", 1, 100000, &l, err, sizeof err),
                     SB_OK);
    assert_int_equal(l, 2000);
    assert_int_equal(sb_ynode_integer(sb_ymap_get(root, "m"), "m", 1, 100, &l, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:2:4: error: m: 2e3 is out of range (allowed: [1, 100])", NULL);

    int b = -1;
    assert_int_equal(sb_yget_bool_opt(root, "b1", "", &b, err, sizeof err), SB_OK);
    assert_int_equal(b, 1);
    assert_int_equal(sb_yget_bool_opt(root, "b2", "", &b, err, sizeof err), SB_OK);
    assert_int_equal(b, 0);
    assert_int_equal(sb_yget_bool_opt(root, "b3", "x", &b, err, sizeof err), SB_ERR_INPUT);
    assert_msg("t.yaml:5:5: error: x.b3: 'maybe' is not a boolean",
               "(allowed: true, false, yes, no)");

    char buf[6];
    assert_int_equal(sb_yget_string(root, "s", "", buf, sizeof buf, err, sizeof err), SB_OK);
    assert_string_equal(buf, "hello");
    char small[4];
    assert_int_equal(sb_yget_string(root, "s", "", small, sizeof small, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:6:4: error: s: too long (allowed: at most 3 characters)", NULL);
    assert_int_equal(sb_yget_string_opt(root, "absent", "", small, sizeof small, err, sizeof err),
                     SB_OK);

    const char *const words[] = {"shock-train", "none", NULL};
    int idx = -1;
    assert_int_equal(sb_yget_enum_opt(root, "w2", "model", words, &idx, err, sizeof err), SB_OK);
    assert_int_equal(idx, 1);
    assert_int_equal(sb_yget_enum_opt(root, "w", "model", words, &idx, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:7:4: error: model.w: unknown value 'shocktrain': did you mean "
               "'shock-train'? (allowed: shock-train, none)",
               NULL);
    sb_yaml_free(doc);
}

static void test_yerr_formats_file_line_col_field(void **state)
{
    (void)state;
    sb_yaml_doc *doc = load_ok("a:\n  b: 1\n");
    sb_ynode b = sb_ymap_get(sb_ymap_get(sb_yaml_root(doc), "a"), "b");
    assert_int_equal(sb_yerr(b, "a.b", err, sizeof err, "bad %d (allowed: %s)", 1, "none"),
                     SB_ERR_INPUT);
    assert_string_equal(err, "t.yaml:2:6: error: a.b: bad 1 (allowed: none)");
    sb_ynode absent = sb_ymap_get(sb_yaml_root(doc), "zz");
    sb_yerr(absent, "zz", err, sizeof err, "gone");
    assert_string_equal(err, "t.yaml: error: zz: gone");
    char tiny[8];
    sb_yerr(b, "a.b", tiny, sizeof tiny, "long message");
    assert_int_equal(strlen(tiny), 7);
    sb_yaml_free(doc);
}

/* A text of n nested flow lists under the key "a" ("a: [[...]]"), malloc'd. */
static char *nested_lists(size_t n)
{
    char *t = malloc(2 * n + 8);
    assert_non_null(t);
    memcpy(t, "a: ", 3);
    memset(t + 3, '[', n);
    memset(t + 3 + n, ']', n);
    memcpy(t + 3 + 2 * n, "\n", 2);
    return t;
}

/* Lists and mappings nest at most 64 deep (the root mapping is the first level), refused at
 * the first bracket too deep, in the time of a parse: 80,000 levels took libyaml's loader 19 s. */
static void test_nesting_deeper_than_64_is_refused_where_it_starts(void **state)
{
    (void)state;
    sb_yaml_doc *doc = NULL;
    char *ok = nested_lists(63); /* 1 + 63 = 64 levels */
    assert_int_equal(sb_yaml_load_string(ok, "t.yaml", &doc, err, sizeof err), SB_OK);
    sb_yaml_free(doc);
    free(ok);
    char *deep = nested_lists(64);
    assert_int_equal(sb_yaml_load_string(deep, "t.yaml", &doc, err, sizeof err), SB_ERR_INPUT);
    assert_null(doc);
    /* the 64th bracket (column 3 + 64) opens the 65th level */
    assert_msg("t.yaml:1:67: error: yaml:", "nested more than 64 deep");
    free(deep);
    char *huge = nested_lists(80000);
    assert_int_equal(sb_yaml_load_string(huge, "t.yaml", &doc, err, sizeof err), SB_ERR_INPUT);
    assert_msg("t.yaml:1:67: error: yaml:", "(allowed: at most 64 levels)");
    free(huge);
}

/* At most 100,000 values in a file; the 100,001st is named. */
static void test_more_than_100000_values_are_refused(void **state)
{
    (void)state;
    size_t n = 100000; /* the root mapping, the key "a", the list and n - 3 items: n values */
    char *t = malloc(2 * n + 16);
    assert_non_null(t);
    size_t k = (size_t)sprintf(t, "a: [");
    for (size_t i = 0; i < n - 3; i++)
        k += (size_t)sprintf(t + k, "%s1", i ? "," : "");
    sprintf(t + k, "]\n");
    sb_yaml_doc *doc = NULL;
    assert_int_equal(sb_yaml_load_string(t, "t.yaml", &doc, err, sizeof err), SB_OK);
    assert_int_equal(sb_yseq_len(sb_ymap_get(sb_yaml_root(doc), "a")), n - 3);
    sb_yaml_free(doc);
    sprintf(t + k, ",1]\n"); /* one more: the 100,001st value at column 4 + 2 (n - 3) */
    assert_int_equal(sb_yaml_load_string(t, "t.yaml", &doc, err, sizeof err), SB_ERR_INPUT);
    char prefix[64];
    snprintf(prefix, sizeof prefix, "t.yaml:1:%zu: error: yaml:", 5 + 2 * (n - 3));
    assert_msg(prefix, "more than 100000 values");
    free(t);
}

/* Aliases are refused at the alias (an anchor alone is harmless). */
static void test_aliases_are_refused(void **state)
{
    (void)state;
    sb_yaml_doc *doc = NULL;
    assert_int_equal(sb_yaml_load_string("a: &x {b: 1}\nc: *x\n", "t.yaml", &doc, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:2:4: error: yaml: alias '*x'", "aliases are not read");
    /* a mapping that would contain itself */
    assert_int_equal(sb_yaml_load_string("a: &x {b: *x}\n", "t.yaml", &doc, err, sizeof err),
                     SB_ERR_INPUT);
    assert_msg("t.yaml:1:11: error: yaml: alias '*x'", NULL);
    doc = load_ok("a: &x {b: 1}\n");
    sb_yaml_free(doc);
}

/* One number grammar (core/util.h, the command line's too): no leading zero in the integer part
 * (YAML 1.1 reads 010 as the octal 8), signs and exponents in their places only. */
static void test_numbers_have_no_leading_zero_and_one_grammar(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        double value;
    } good[] = {{"0", 0},  {"0.5", 0.5}, {"-0.5", -0.5}, {"0e3", 0},     {".5", 0.5},
                {"5.", 5}, {"+2", 2},    {"10", 10},     {"1E-2", 0.01}, {"-0", 0}};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        char text[64];
        snprintf(text, sizeof text, "x: %s\n", good[i].text);
        sb_yaml_doc *doc = load_ok(text);
        double v = 7;
        if (sb_yget_number(sb_yaml_root(doc), "x", "", -INFINITY, INFINITY, &v, err, sizeof err))
            fail_msg("'%s' refused: %s", good[i].text, err);
        assert_true(v == good[i].value);
        sb_yaml_free(doc);
    }
    static const struct {
        const char *text, *phrase;
    } bad[] = {{"010", "'010' has a leading zero"},
               {"-07.5", "'-07.5' has a leading zero"},
               {"00", "has a leading zero"},
               {"1e5.3", "'1e5.3' is not a number"},
               {"1..2", "is not a number"},
               {"1e", "is not a number"},
               {"+-1", "is not a number"},
               {".", "is not a number"},
               {"1_000", "the unit is in the key name"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[64];
        snprintf(text, sizeof text, "x: %s\n", bad[i].text);
        sb_yaml_doc *doc = load_ok(text);
        double v = 7;
        assert_int_equal(
            sb_yget_number(sb_yaml_root(doc), "x", "", -INFINITY, INFINITY, &v, err, sizeof err),
            SB_ERR_INPUT);
        assert_msg("t.yaml:1:4: error: x:", bad[i].phrase);
        assert_true(v == 7);
        sb_yaml_free(doc);
    }
}

/* The public number reader (input.h) is the files' one: the same grammar, the same words. */
static void test_the_public_number_reader_takes_the_files_grammar(void **state)
{
    (void)state;
    double v = 7;
    assert_int_equal(sb_parse_number("-0.5e1", &v), SB_NUM_OK);
    assert_true(v == -5.0);
    assert_int_equal(sb_parse_number("0e3", &v), SB_NUM_OK);
    assert_true(v == 0.0);
    static const struct {
        const char *text;
        sb_num_status st;
        const char *problem;
    } bad[] = {{"", SB_NUM_NOT_NUMBER, "is not a number"},
               {"12mm", SB_NUM_NOT_NUMBER, "is not a number"},
               {"nan", SB_NUM_NONFINITE, "is not a finite number (allowed: finite)"},
               {"-Infinity", SB_NUM_NONFINITE, "is not a finite number (allowed: finite)"},
               {"1e999", SB_NUM_OVERFLOW, "it overflows a double"},
               {"010", SB_NUM_LEADING_ZERO, "has a leading zero"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 7;
        if (sb_parse_number(bad[i].text, &v) != bad[i].st) fail_msg("'%s'", bad[i].text);
        assert_true(v == 7); /* untouched */
        assert_non_null(strstr(sb_number_problem(bad[i].st), bad[i].problem));
    }
    assert_int_equal(sb_parse_number(NULL, &v), SB_NUM_NOT_NUMBER);
    assert_string_equal(sb_number_problem(SB_NUM_OK), "");
}

/* sb_yaml_locate: the line and column of a dotted field's value; of its deepest section the
 * file has when the key is missing; of the document when no part is there; 0 and the load's
 * message when the file cannot be read or parsed. */
static void test_locate_names_the_line_of_a_field_or_its_section(void **state)
{
    (void)state;
    char path[] = "/tmp/sabot-yamlutil-XXXXXX";
    temp_file(path,
              "# a design\nname: x\nrun:\n  rtol: 1e-8\n  max_steps:   500\nmodel:\n  a: 1\n");
    int line = -1, col = -1;
    assert_int_equal(sb_yaml_locate(path, "run.max_steps", &line, &col, err, sizeof err), SB_OK);
    assert_int_equal(line, 5);
    assert_int_equal(col, 16);
    assert_int_equal(sb_yaml_locate(path, "model.gap_venting", &line, &col, NULL, 0), SB_OK);
    assert_int_equal(line, 7); /* the section model: its mapping starts at "a: 1" */
    assert_int_equal(col, 3);
    assert_int_equal(sb_yaml_locate(path, "flight.mach", &line, &col, NULL, 0), SB_OK);
    assert_int_equal(line, 2); /* the document's mapping */
    assert_int_equal(col, 1);
    rewrite(path, "run: [\n");
    err[0] = '\0';
    assert_int_equal(sb_yaml_locate(path, "run.rtol", &line, &col, err, sizeof err), SB_ERR_INPUT);
    assert_int_equal(line, 0);
    assert_int_equal(col, 0);
    assert_non_null(strstr(err, path));
    unlink(path);
    line = col = -1;
    assert_int_equal(sb_yaml_locate(path, "run.rtol", &line, &col, NULL, 0), SB_ERR_INPUT);
    assert_true(line == 0 && col == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_node_positions_are_one_based),
        cmocka_unit_test(test_syntax_error_reports_libyaml_line_and_column),
        cmocka_unit_test(test_tab_indentation_is_an_error_with_a_hint),
        cmocka_unit_test(test_empty_and_multi_document_files_are_rejected),
        cmocka_unit_test(test_missing_file_reports_strerror),
        cmocka_unit_test(test_load_file_reads_and_names_the_file),
        cmocka_unit_test(test_suggest_finds_nearest_within_three_edits),
        cmocka_unit_test(test_check_keys_unknown_key_names_the_suggestion),
        cmocka_unit_test(test_check_keys_rejects_a_duplicated_key),
        cmocka_unit_test(test_require_map_missing_and_wrong_type),
        cmocka_unit_test(test_numbers_must_be_finite_bare_decimals),
        cmocka_unit_test(test_number_range_and_optional_forms),
        cmocka_unit_test(test_integers_booleans_strings_and_enums),
        cmocka_unit_test(test_yerr_formats_file_line_col_field),
        cmocka_unit_test(test_nesting_deeper_than_64_is_refused_where_it_starts),
        cmocka_unit_test(test_more_than_100000_values_are_refused),
        cmocka_unit_test(test_aliases_are_refused),
        cmocka_unit_test(test_numbers_have_no_leading_zero_and_one_grammar),
        cmocka_unit_test(test_the_public_number_reader_takes_the_files_grammar),
        cmocka_unit_test(test_locate_names_the_line_of_a_field_or_its_section),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
