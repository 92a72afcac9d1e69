/* test_robust_output.c: the output folders of a discard and of an uncertainty study through
 * the library alone (robust.h sb_discard_write_outputs, sb_uq_write_outputs and their steps):
 * the rules of every --out folder (core/outset.h, docs/reliability.md) without the command
 * line. A set written twice without force is refused and left as it was; with force it is
 * replaced whole (what the first set had and the second does not write is gone, the rest is
 * the second's to the byte, as the files alone write them). A folder of another command (a
 * run's, or a discard's for a study), of the user's files, a user's summary.json and a folder
 * in use are refused. A failed write (a file-size limit on the set's files, extra files that
 * fail) leaves the old set byte for byte and nothing beside the folder. The files alone
 * (sb_*_write_files) make no set. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sabot/output.h"
#include "sabot/robust.h"
#include "kernel_testutil.h"
#define FOLDER_TEST_NAME "robout"
#include "folder_testutil.h"

#define MANIFEST ".sabot-outputs" /* core/outset.h: the set's list */
#define LOCK ".sabot-lock"

/* The whole content of dir/name (malloc'd), or NULL when it cannot be read. */
static char *slurp(const char *dir, const char *name)
{
    char p[600];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *s = malloc(cap);
    for (size_t k; s && (k = fread(s + n, 1, cap - n - 1, f)) > 0;) {
        n += k;
        if (n + 1 == cap) s = realloc(s, cap *= 2);
    }
    fclose(f);
    if (s) s[n] = '\0';
    return s;
}

static int exists(const char *dir, const char *name)
{
    char p[600];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return lstat(p, &st) == 0;
}

/* Every file of dir but the lock, by name in order, with its bytes: "NAME\n<bytes>\n..."
 * (malloc'd); what a set is, byte for byte. */
static char *snapshot(const char *dir)
{
    struct dirent **e;
    int n = scandir(dir, &e, NULL, alphasort);
    assert_true(n >= 0);
    size_t len = 1;
    char *s = calloc(1, 1);
    for (int i = 0; i < n; i++) {
        const char *nm = e[i]->d_name;
        if (strcmp(nm, ".") && strcmp(nm, "..") && strcmp(nm, LOCK)) {
            char *b = slurp(dir, nm);
            assert_non_null(b);
            size_t k = strlen(nm) + strlen(b) + 2;
            s = realloc(s, len + k);
            snprintf(s + len - 1, k + 1, "%s\n%s", nm, b);
            len += k - 1;
            free(b);
        }
        free(e[i]);
    }
    free(e);
    return s;
}

/* Nothing that a command leaves beside a folder (staging folders, old sets) in root, and no
 * temporary file in dir. */
static void nothing_beside(const char *dir)
{
    DIR *d = opendir(root);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (strstr(e->d_name, ".sabot-new.") || strstr(e->d_name, ".sabot-old.")) {
            print_error("left beside: %s/%s\n", root, e->d_name);
            fail();
        }
    closedir(d);
    d = opendir(dir);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        assert_null(strstr(e->d_name, ".tmp."));
    closedir(d);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The names of dir's set, as its manifest lists them after its "set COMMAND" line (a failure
 * when it names another command), sorted, each followed by '\n' ("" without a manifest). */
static const char *listed(const char *dir, char *buf, size_t len, const char *command)
{
    char *m = slurp(dir, MANIFEST);
    buf[0] = '\0';
    if (!m) return buf;
    char want[64];
    snprintf(want, sizeof want, "\nset %s\n", command);
    char *p = strstr(m, want);
    assert_non_null(p);
    char *name[64];
    size_t n = 0, k = 0;
    for (char *t = strtok(p + strlen(want), "\n"); t && n < 64; t = strtok(NULL, "\n"))
        name[n++] = t;
    qsort(name, n, sizeof name[0], by_name);
    for (size_t i = 0; i < n && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s\n", name[i]);
    free(m);
    return buf;
}

/* A discard of npetals conventional petals, 0.3 m at 2 mm: its set-up (malloc'd) and result. */
static sb_discard *discard_of(int npetals, sb_discard_result *r)
{
    sb_design d;
    load("conventional", &d);
    char err[1024];
    sb_discard *c = malloc(sizeof *c);
    assert_non_null(c);
    assert_int_equal(sb_discard_init(c, &d, npetals, SB_MODE_CONTACT, err, sizeof err), SB_OK);
    for (int i = 0; i < c->npetals; i++) {
        c->petal[i].run.until_downrange = 0.3;
        c->petal[i].run.output_interval = 2e-3;
    }
    int rc = sb_discard_run(c, 1, r, err, sizeof err);
    if (rc != SB_OK) print_error("%s\n", err);
    assert_int_equal(rc, SB_OK);
    return c;
}

/* Discards of 3 and of 2 petals. */
typedef struct two {
    sb_discard *c3, *c2;
    sb_discard_result r3, r2;
} two;

static void two_discards(two *t)
{
    t->c3 = discard_of(3, &t->r3);
    t->c2 = discard_of(2, &t->r2);
}

static void two_free(two *t)
{
    sb_discard_result_free(&t->r3);
    sb_discard_result_free(&t->r2);
    free(t->c3);
    free(t->c2);
}

/* dir's set is still before (a snapshot), and nothing is left beside it. */
static void unchanged(const char *dir, const char *before)
{
    char *now = snapshot(dir);
    assert_string_equal(now, before);
    free(now);
    nothing_beside(dir);
}

/* Written twice without force: the second refused (the folder named, --force offered) and the
 * set unchanged. With force, a discard of 2 petals replaces one of 3 whole: petal3.csv gone,
 * the manifest listing the new set alone, every file what sb_discard_write_files writes of the
 * new discard into a plain folder (which gets no manifest). */
static void discard_twice_refused_then_replaced_whole_with_force(void **state)
{
    (void)state;
    two t;
    two_discards(&t);
    char d[300], plain[300], err[1024], buf[512];
    path_of(d, sizeof d, "d");
    path_of(plain, sizeof plain, "plain");
    assert_int_equal(sb_discard_write_outputs(t.c3, &t.r3, d, 0, err, sizeof err), SB_OK);
    assert_string_equal(listed(d, buf, sizeof buf, "discard"),
                        "dart_force.csv\npetal1.csv\npetal2.csv\npetal3.csv\nsummary.json\n");
    nothing_beside(d);
    char *before = snapshot(d);

    assert_int_equal(sb_discard_write_outputs(t.c2, &t.r2, d, 0, err, sizeof err), SB_ERR_INPUT);
    char want[400];
    snprintf(want, sizeof want, "%s holds the results of an earlier run (allowed: --force", d);
    assert_non_null(strstr(err, want));
    unchanged(d, before);

    assert_int_equal(sb_discard_write_outputs(t.c2, &t.r2, d, 1, err, sizeof err), SB_OK);
    assert_string_equal(listed(d, buf, sizeof buf, "discard"),
                        "dart_force.csv\npetal1.csv\npetal2.csv\nsummary.json\n");
    assert_false(exists(d, "petal3.csv"));
    assert_int_equal(mkdir(plain, 0777), 0);
    assert_int_equal(sb_discard_write_files(t.c2, &t.r2, plain, err, sizeof err), SB_OK);
    assert_false(exists(plain, MANIFEST));
    assert_false(exists(plain, LOCK));
    static const char *const files[] = {"dart_force.csv", "petal1.csv", "petal2.csv",
                                        "summary.json"};
    for (size_t i = 0; i < 4; i++) {
        char *a = slurp(d, files[i]), *b = slurp(plain, files[i]);
        assert_non_null(a);
        assert_non_null(b);
        assert_string_equal(a, b);
        free(a);
        free(b);
    }
    char *sum = slurp(d, "summary.json");
    assert_non_null(strstr(sum, "\"petals\": 2,"));
    free(sum);
    nothing_beside(d);
    free(before);
    two_free(&t);
}

/* A run's folder: refused without force (the run's set unchanged), replaced whole with it (no
 * trajectory.csv, the set the discard's). A folder of the user's notes: refused without force,
 * written beside them with it (the same file, not listed). A user's summary.json: refused even
 * with force. A folder another open holds: refused with this process's pid; a commit of the
 * other kind refused; closed uncommitted, the folder it made is gone. */
static void folders_of_others_are_refused(void **state)
{
    (void)state;
    sb_discard_result r;
    sb_discard *c = discard_of(3, &r);
    char dir[300], err[1024], buf[512], want[400];

    /* a run's */
    sb_design dz;
    load("conventional", &dz);
    dz.run.until_downrange = 0.2;
    sb_result res;
    run_ok(&dz, &res);
    path_of(dir, sizeof dir, "run");
    assert_int_equal(sb_run_write_outputs(&dz, &res, dir, 0, err, sizeof err), SB_OK);
    sb_result_free(&res);
    char *before = snapshot(dir);
    assert_int_equal(sb_discard_write_outputs(c, &r, dir, 0, err, sizeof err), SB_ERR_INPUT);
    snprintf(want, sizeof want, "%s holds the results of an earlier run", dir);
    assert_non_null(strstr(err, want));
    unchanged(dir, before);
    free(before);
    assert_string_equal(listed(dir, buf, sizeof buf, "run"), "summary.json\ntrajectory.csv\n");
    assert_int_equal(sb_discard_write_outputs(c, &r, dir, 1, err, sizeof err), SB_OK);
    assert_false(exists(dir, "trajectory.csv"));
    assert_string_equal(listed(dir, buf, sizeof buf, "discard"),
                        "dart_force.csv\npetal1.csv\npetal2.csv\npetal3.csv\nsummary.json\n");
    nothing_beside(dir);

    /* the user's notes */
    path_of(dir, sizeof dir, "notes");
    assert_int_equal(mkdir(dir, 0777), 0);
    put(dir, "notes.txt", "mine\n");
    ino_t ino = inode(dir, "notes.txt");
    assert_int_equal(sb_discard_write_outputs(c, &r, dir, 0, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "holds files that sabot did not write: 'notes.txt'"));
    assert_false(exists(dir, "summary.json"));
    assert_int_equal(sb_discard_write_outputs(c, &r, dir, 1, err, sizeof err), SB_OK);
    assert_true(exists(dir, "petal3.csv"));
    assert_int_equal(inode(dir, "notes.txt"), ino);
    assert_null(strstr(listed(dir, buf, sizeof buf, "discard"), "notes"));

    /* the user's summary.json */
    path_of(dir, sizeof dir, "mine");
    assert_int_equal(mkdir(dir, 0777), 0);
    put(dir, "summary.json", "{}\n");
    assert_int_equal(sb_discard_write_outputs(c, &r, dir, 1, err, sizeof err), SB_ERR_INPUT);
    snprintf(want, sizeof want, "%s/summary.json: not sabot's", dir);
    assert_non_null(strstr(err, want));
    char *s = slurp(dir, "summary.json");
    assert_string_equal(s, "{}\n");
    free(s);
    assert_false(exists(dir, "petal1.csv"));

    /* in use */
    path_of(dir, sizeof dir, "held");
    sb_robust_output *o = NULL;
    assert_int_equal(sb_discard_output_open(dir, 0, &o, err, sizeof err), SB_OK);
    assert_non_null(o);
    assert_int_equal(sb_discard_write_outputs(c, &r, dir, 1, err, sizeof err), SB_ERR_INPUT);
    snprintf(want, sizeof want, "%s is in use by another sabot process (pid %ld)", dir,
             (long)getpid());
    assert_non_null(strstr(err, want));
    sb_robust_output *u = NULL;
    assert_int_equal(sb_uq_output_open(dir, 1, &u, err, sizeof err), SB_ERR_INPUT);
    assert_null(u);
    sb_uq_study none;
    memset(&none, 0, sizeof none);
    assert_int_equal(sb_uq_output_commit(o, &none, NULL, NULL, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "an output set of sabot discard cannot take the outputs of "
                                "sabot uncertainty"));
    assert_int_equal(sb_discard_output_commit(NULL, c, &r, NULL, NULL, err, sizeof err),
                     SB_ERR_INPUT);
    sb_robust_output_close(o);
    assert_false(exists(root, "held"));
    nothing_beside(root);
    sb_discard_result_free(&r);
    free(c);
}

/* Extra files that fail: what they half wrote goes with the staging folder. */
static int failing_extra(const char *dir, void *ud, char *err, size_t errlen)
{
    int *called = ud;
    (*called)++;
    put(dir, "extra.svg", "<svg");
    return sb_fail(err, errlen, SB_ERR_IO, "%s/extra.svg: cannot write: injected", dir);
}

/* Extra files added to the set: everything in the staging folder joins it. */
static int good_extra(const char *dir, void *ud, char *err, size_t errlen)
{
    (void)ud;
    (void)err;
    (void)errlen;
    put(dir, "discard.svg", "<svg/>\n");
    return SB_OK;
}

/* A failed write over a set leaves it byte for byte, nothing beside the folder and no
 * temporary file: the set's own files over a file-size limit of 2 KiB (SIGXFSZ ignored, so the
 * write fails with EFBIG as on a full disk; the message names DIR/petal1.csv, not the staging
 * folder), and extra files that fail after the set's files are written. Extra files that
 * succeed join the set. */
static void a_failed_write_leaves_the_old_set_byte_for_byte(void **state)
{
    (void)state;
    two t;
    two_discards(&t);
    char d[300], err[1024], want[400], buf[512];
    path_of(d, sizeof d, "d");
    sb_robust_output *o = NULL;
    assert_int_equal(sb_discard_output_open(d, 0, &o, err, sizeof err), SB_OK);
    assert_int_equal(sb_discard_output_commit(o, t.c3, &t.r3, good_extra, NULL, err, sizeof err),
                     SB_OK);
    sb_robust_output_close(o);
    assert_string_equal(
        listed(d, buf, sizeof buf, "discard"),
        "dart_force.csv\ndiscard.svg\npetal1.csv\npetal2.csv\npetal3.csv\nsummary.json\n");
    char *before = snapshot(d);

    /* a file-size limit */
    struct rlimit lim, small;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &lim), 0);
    small = lim;
    small.rlim_cur = 2048;
    void (*was)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &small), 0);
    int rc = sb_discard_write_outputs(t.c2, &t.r2, d, 1, err, sizeof err);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    signal(SIGXFSZ, was);
    assert_int_equal(rc, SB_ERR_IO);
    snprintf(want, sizeof want, "%s/petal1.csv: cannot write: File too large", d);
    assert_string_equal(err, want);
    unchanged(d, before);

    /* extra files that fail */
    int called = 0;
    assert_int_equal(sb_discard_output_open(d, 1, &o, err, sizeof err), SB_OK);
    assert_int_equal(
        sb_discard_output_commit(o, t.c2, &t.r2, failing_extra, &called, err, sizeof err),
        SB_ERR_IO);
    sb_robust_output_close(o);
    assert_int_equal(called, 1);
    snprintf(want, sizeof want, "%s/extra.svg: cannot write: injected", d);
    assert_string_equal(err, want);
    unchanged(d, before);
    free(before);
    two_free(&t);
}

/* A study of 8 discards (no sensitivity) over a discard's set: refused without force, then
 * replaced whole (no petal1.csv, the study's set, samples.csv what sb_uq_write_files writes);
 * written again without force, refused. */
static void a_study_replaces_a_discard_whole_with_force(void **state)
{
    (void)state;
    char spec[300], d[300], plain[300], err[1024], buf[512], text[1024];
    const char *src = getenv("SABOT_SOURCE_DIR");
    path_of(spec, sizeof spec, "uq.yaml");
    snprintf(text, sizeof text,
             "design: %s/designs/conventional.yaml\n"
             "discard: {output_interval_mm: 2}\n"
             "shared: {run.until_downrange_m: 0.3}\n"
             "inputs:\n"
             "  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 100}\n"
             "sampling: {method: sobol, samples: 8, seed: 2}\n"
             "sensitivity: {enabled: false}\n",
             src ? src : ".");
    put(root, "uq.yaml", text);
    sb_uq_spec *s = malloc(sizeof *s);
    assert_non_null(s);
    int rc = sb_uq_spec_load(spec, s, err, sizeof err);
    if (rc != SB_OK) print_error("%s\n", err);
    assert_int_equal(rc, SB_OK);
    sb_uq_study st;
    assert_int_equal(sb_uq_study_run(s, 0, 1, NULL, NULL, &st, err, sizeof err), SB_OK);

    sb_discard_result r;
    sb_discard *c = discard_of(3, &r);
    path_of(d, sizeof d, "d");
    assert_int_equal(sb_discard_write_outputs(c, &r, d, 0, err, sizeof err), SB_OK);
    char *before = snapshot(d);
    assert_int_equal(sb_uq_write_outputs(&st, d, 0, err, sizeof err), SB_ERR_INPUT);
    assert_non_null(strstr(err, "holds the results of an earlier run"));
    unchanged(d, before);
    free(before);

    assert_int_equal(sb_uq_write_outputs(&st, d, 1, err, sizeof err), SB_OK);
    assert_false(exists(d, "petal1.csv"));
    assert_string_equal(listed(d, buf, sizeof buf, "uncertainty"),
                        "convergence.csv\nsamples.csv\nstatistics.csv\nsummary.json\n");
    path_of(plain, sizeof plain, "plain");
    assert_int_equal(mkdir(plain, 0777), 0);
    assert_int_equal(sb_uq_write_files(&st, plain, err, sizeof err), SB_OK);
    assert_false(exists(plain, MANIFEST));
    char *a = slurp(d, "samples.csv"), *b = slurp(plain, "samples.csv");
    assert_non_null(a);
    assert_non_null(b);
    assert_string_equal(a, b);
    free(a);
    free(b);
    assert_int_equal(sb_uq_write_outputs(&st, d, 0, err, sizeof err), SB_ERR_INPUT);
    nothing_beside(d);
    sb_uq_study_free(&st);
    sb_discard_result_free(&r);
    free(c);
    free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(discard_twice_refused_then_replaced_whole_with_force, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(folders_of_others_are_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(a_failed_write_leaves_the_old_set_byte_for_byte, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(a_study_replaces_a_discard_whole_with_force, setup,
                                        teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
