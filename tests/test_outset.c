/* test_outset.c: output folders (core/outset.h) below the command line: the folder swap with
 * and without RENAME_EXCHANGE (the fallback of file systems that lack it), the restore of a
 * folder that a kill between the fallback's two renames left missing, a second command refused
 * between those renames while the first runs, adding to a set, a set's every level owned (a
 * file its level's manifest does not list, an open inside a set, a resume of another
 * command's set), the manifest a kept
 * journal gets, the one-set-at-a-time rule, and messages that name the folder, not the staging
 * folder; and the public face of output sets (sabot/output.h: sb_output_*), its flags mapped to
 * those rules. cli_outputs.sh drives the same through the program, with kills injected. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/fsutil.h"
#include "core/outset.h"
#include "sabot/output.h"
#define FOLDER_TEST_NAME "outset"
#include "folder_testutil.h"

/* The first line of dir/name, or "" when it cannot be read. */
static const char *got(const char *dir, const char *name)
{
    static char line[256];
    char p[600];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    line[0] = '\0';
    FILE *f = fopen(p, "r");
    if (f) {
        if (!fgets(line, sizeof line, f)) line[0] = '\0';
        fclose(f);
    }
    line[strcspn(line, "\n")] = '\0';
    return line;
}

/* Both forms of the swap put b's content at a, and say where a's went. */
static void test_swap_with_and_without_exchange(void **state)
{
    (void)state;
    for (int exchange = 1; exchange >= 0; exchange--) {
        char a[300], b[300], old[400], err[512];
        path_of(a, sizeof a, exchange ? "a1" : "a0");
        path_of(b, sizeof b, exchange ? "b1" : "b0");
        assert_int_equal(mkdir(a, 0777), 0);
        assert_int_equal(mkdir(b, 0777), 0);
        put(a, "f", "old\n");
        put(b, "f", "new\n");
        assert_int_equal(sb_outset_swap(a, b, exchange, old, sizeof old, err, sizeof err), SB_OK);
        assert_string_equal(got(a, "f"), "new");
        assert_string_equal(got(old, "f"), "old");
        if (exchange)
            assert_string_equal(old, b);
        else
            assert_non_null(strstr(old, "/.a0.sabot-old."));
    }
}

/* A kill between the fallback's two renames leaves DIR missing and its set beside it: the
 * next open on DIR puts it back before anything else. */
static void test_open_restores_a_folder_a_cut_swap_left_missing(void **state)
{
    (void)state;
    char d[300], aside[400], err[512];
    path_of(d, sizeof d, "cut");
    snprintf(aside, sizeof aside, "%s/.cut.sabot-old.12345", root);
    assert_int_equal(mkdir(aside, 0777), 0);
    put(aside, SB_OUTSET_MANIFEST, "set run\ntrajectory.csv\n");
    put(aside, "trajectory.csv", "the old run\n");
    sb_outset *o = NULL;
    /* without force: the restored folder holds a set, so a new run is refused */
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_NEW, NULL, NULL, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_null(o);
    assert_non_null(strstr(err, "holds the results of an earlier run"));
    assert_string_equal(got(d, "trajectory.csv"), "the old run");
    struct stat st;
    assert_int_not_equal(stat(aside, &st), 0);
}

/* Without RENAME_EXCHANGE the swap is two renames, DIR missing between them: a second command
 * that comes then finds the lock of the old set beside DIR held and is refused with the
 * holder's pid, without restoring DIR or making a fresh one; once the holder is gone (killed
 * between the renames), the next command restores DIR. */
static void test_the_window_between_the_two_renames_is_locked(void **state)
{
    (void)state;
    char d[300], aside[400], err[512], want[96];
    path_of(d, sizeof d, "win");
    snprintf(aside, sizeof aside, "%s/.win.sabot-old.%ld", root, (long)getpid());
    sb_outset *a = NULL, *b = NULL;
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_NEW, NULL, NULL, &a, err, sizeof err), SB_OK);
    put(d, "notes.txt", "mine\n");
    assert_int_equal(rename(d, aside), 0); /* the first of the two renames */
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_FORCE, NULL, NULL, &b, err, sizeof err),
                     SB_ERR_INPUT);
    assert_null(b);
    snprintf(want, sizeof want, "in use by another sabot process (pid %ld)", (long)getpid());
    assert_non_null(strstr(err, want));
    struct stat st;
    assert_int_not_equal(stat(d, &st), 0); /* neither made nor restored */
    assert_string_equal(got(aside, "notes.txt"), "mine");
    /* the same through a symbolic link to DIR, dangling in the window */
    char link[300];
    path_of(link, sizeof link, "winlink");
    assert_int_equal(symlink("win", link), 0);
    assert_int_equal(sb_outset_open(link, "run", SB_OUT_FORCE, NULL, NULL, &b, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, want));
    sb_outset_close(a); /* the holder gone, DIR still missing */
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_FORCE, NULL, NULL, &b, err, sizeof err),
                     SB_OK);
    assert_string_equal(got(d, "notes.txt"), "mine"); /* restored */
    assert_int_not_equal(stat(aside, &st), 0);
    sb_outset_close(b);
    /* killed in the window, reached through the link: restored through it */
    assert_int_equal(rename(d, aside), 0);
    assert_int_equal(sb_outset_open(link, "run", SB_OUT_FORCE, NULL, NULL, &b, err, sizeof err),
                     SB_OK);
    assert_string_equal(got(d, "notes.txt"), "mine");
    sb_outset_close(b);
}

/* Adding to a set (figures into a run's folder): the set's other entries, a folder of them
 * included, are carried into the new set as the same files, and the set stays the run's; a
 * file not sabot's is refused without force and left alone with it; a folder without a
 * manifest that its parent's set lists (a study's folder) is sabot's. */
static void test_adding_to_a_set_carries_the_rest(void **state)
{
    (void)state;
    char d[300], sub[400], err[512];
    path_of(d, sizeof d, "add");
    snprintf(sub, sizeof sub, "%s/deep", d);
    assert_int_equal(mkdir(d, 0777), 0);
    assert_int_equal(mkdir(sub, 0777), 0);
    put(d, SB_OUTSET_MANIFEST, "set run\ntrajectory.csv\ndeep\n");
    put(d, "trajectory.csv", "the run\n");
    put(sub, "x.csv", "deep\n");
    ino_t t0 = inode(d, "trajectory.csv"), x0 = inode(sub, "x.csv");
    const char *const names[] = {"pitch.svg", NULL};
    sb_outset *o = NULL;
    assert_int_equal(sb_outset_open(d, "plot", SB_OUT_ADD, names, NULL, &o, err, sizeof err),
                     SB_OK);
    put(sb_outset_stage(o), "pitch.svg", "<svg/>\n");
    assert_int_equal(sb_outset_commit(o, err, sizeof err), SB_OK);
    sb_outset_close(o);
    assert_string_equal(got(d, "pitch.svg"), "<svg/>");
    assert_true(inode(d, "trajectory.csv") == t0 && inode(sub, "x.csv") == x0);
    char man[600], e2[256];
    snprintf(man, sizeof man, "%s/%s", d, SB_OUTSET_MANIFEST);
    char *text = sb_read_file(man, 1 << 16, NULL, e2, sizeof e2);
    assert_non_null(text);
    assert_non_null(strstr(text, "\nset run\n"));
    assert_non_null(strstr(text, "\ntrajectory.csv\n"));
    assert_non_null(strstr(text, "\ndeep\n"));
    assert_non_null(strstr(text, "\npitch.svg\n"));
    free(text);
    /* a file not sabot's: refused, then written beside with force */
    put(d, "notes.txt", "mine\n");
    assert_int_equal(sb_outset_open(d, "plot", SB_OUT_ADD, names, NULL, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "'notes.txt'"));
    ino_t n0 = inode(d, "notes.txt");
    assert_int_equal(sb_outset_open(d, "plot", SB_OUT_ADD_FORCE, names, NULL, &o, err, sizeof err),
                     SB_OK);
    put(sb_outset_stage(o), "pitch.svg", "<svg>2</svg>\n");
    assert_int_equal(sb_outset_commit(o, err, sizeof err), SB_OK);
    sb_outset_close(o);
    assert_string_equal(got(d, "pitch.svg"), "<svg>2</svg>");
    assert_true(inode(d, "notes.txt") == n0 && inode(d, "trajectory.csv") == t0);
    /* the study's folder of a set: sabot's without a manifest of its own */
    char study[400];
    snprintf(study, sizeof study, "%s/s1", root);
    put(root, SB_OUTSET_MANIFEST, "set campaign\ns1\n");
    assert_int_equal(mkdir(study, 0777), 0);
    put(study, "history.csv", "eval\n");
    assert_int_equal(sb_outset_open(study, "plot", SB_OUT_ADD, names, NULL, &o, err, sizeof err),
                     SB_OK);
    assert_int_equal(sb_outset_commit(o, err, sizeof err), SB_OK);
    sb_outset_close(o);
    assert_string_equal(got(study, "history.csv"), "eval");
    assert_int_equal(sb_outset_dir_has_set(study), 1);
}

/* A journal kept live in DIR is listed in DIR's manifest at once (a kill then leaves it as
 * sabot's), and it belongs to the committed set. */
static void test_a_kept_file_is_listed_at_once_and_committed(void **state)
{
    (void)state;
    char d[300], err[512];
    path_of(d, sizeof d, "keep");
    sb_outset *o = NULL;
    const char *const names[] = {"campaign.csv", "journal.jsonl", NULL};
    assert_int_equal(sb_outset_open(d, "campaign", SB_OUT_NEW, names, NULL, &o, err, sizeof err),
                     SB_OK);
    /* no earlier set: the journal lives in DIR itself, not in the staging folder */
    assert_true(sb_outset_live(o) != sb_outset_stage(o));
    put(d, "journal.jsonl", "{\"journal\": 1}\n");
    assert_int_equal(sb_outset_keep(o, "journal.jsonl", err, sizeof err), SB_OK);
    assert_int_equal(sb_outset_dir_has_set(d), 1); /* the journal is sabot's from now on */
    put(sb_outset_stage(o), "campaign.csv", "study\n");
    assert_int_equal(sb_outset_commit(o, err, sizeof err), SB_OK);
    sb_outset_close(o);
    assert_string_equal(got(d, "campaign.csv"), "study");
    assert_string_equal(got(d, "journal.jsonl"), "{\"journal\": 1}");
    char man[600];
    snprintf(man, sizeof man, "%s/%s", d, SB_OUTSET_MANIFEST);
    char e2[256];
    char *text = sb_read_file(man, 1 << 16, NULL, e2, sizeof e2);
    assert_non_null(text);
    assert_non_null(strstr(text, "\nset campaign\n"));
    assert_non_null(strstr(text, "\ncampaign.csv\n"));
    assert_non_null(strstr(text, "\njournal.jsonl\n"));
    free(text);
}

/* One open at a time per folder; closing frees it; a folder open created and left empty goes
 * away at close. */
static void test_one_open_at_a_time_and_close_tidies(void **state)
{
    (void)state;
    char d[300], err[512];
    path_of(d, sizeof d, "busy");
    sb_outset *a = NULL, *b = NULL;
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_NEW, NULL, NULL, &a, err, sizeof err), SB_OK);
    /* flock locks are per open file: a second open in the same process is refused too */
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_FORCE, NULL, NULL, &b, err, sizeof err),
                     SB_ERR_INPUT);
    char want[64];
    snprintf(want, sizeof want, "in use by another sabot process (pid %ld)", (long)getpid());
    assert_non_null(strstr(err, want));
    sb_outset_close(a);
    struct stat st;
    assert_int_not_equal(stat(d, &st), 0); /* made by open, nothing committed: removed */
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_NEW, NULL, NULL, &b, err, sizeof err), SB_OK);
    sb_outset_close(b);
}

/* A message about a staged file names the file in DIR. */
static void test_messages_name_the_folder_not_the_staging_folder(void **state)
{
    (void)state;
    char d[300], err[512], msg[1024];
    path_of(d, sizeof d, "tell");
    sb_outset *o = NULL;
    assert_int_equal(sb_outset_open(d, "run", SB_OUT_NEW, NULL, NULL, &o, err, sizeof err), SB_OK);
    snprintf(msg, sizeof msg, "%s/trajectory.csv: cannot write: File too large",
             sb_outset_stage(o));
    sb_outset_tell(o, msg, sizeof msg);
    char want[600];
    snprintf(want, sizeof want, "%s/trajectory.csv: cannot write: File too large", d);
    assert_string_equal(msg, want);
    sb_outset_close(o);
}

/* sb_output_*: flags 0 make a new set and refuse one over an earlier set; SB_OUTPUT_FORCE
 * replaces it (and a set closed without a commit changes nothing); SB_OUTPUT_ADD carries the
 * set's other entries and refuses a file not sabot's, which SB_OUTPUT_ADD | SB_OUTPUT_FORCE
 * leaves alone; unknown flags are refused; the messages name DIR, not the staging folder. */
static void test_the_public_output_set_follows_its_flags(void **state)
{
    (void)state;
    char d[300], err[512], msg[1024], want[700];
    path_of(d, sizeof d, "pub");
    const char *const names[] = {"summary.json", "petal*.csv", NULL};
    sb_output *o = NULL;
    assert_int_equal(sb_output_open(d, "discard", SB_OUTPUT_NEW, names, &o, err, sizeof err),
                     SB_OK);
    assert_string_not_equal(sb_output_dir(o), d); /* the staging folder beside d */
    put(sb_output_dir(o), "summary.json", "1\n");
    put(sb_output_dir(o), "petal1.csv", "p\n");
    snprintf(msg, sizeof msg, "%s/summary.json: cannot write", sb_output_dir(o));
    sb_output_tell(o, msg, sizeof msg);
    snprintf(want, sizeof want, "%s/summary.json: cannot write", d);
    assert_string_equal(msg, want);
    assert_int_equal(sb_output_commit(o, err, sizeof err), SB_OK);
    sb_output_close(o);
    assert_string_equal(got(d, "summary.json"), "1");
    assert_int_equal(sb_outset_dir_has_set(d), 1);
    /* a new set over it: refused (and *out cleared: o held the closed set's address) */
    assert_int_equal(sb_output_open(d, "discard", SB_OUTPUT_NEW, names, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_null(o);
    assert_non_null(strstr(err, "holds the results of an earlier run"));
    /* forced, closed without a commit: nothing changes; committed: replaced */
    assert_int_equal(sb_output_open(d, "discard", SB_OUTPUT_FORCE, names, &o, err, sizeof err),
                     SB_OK);
    put(sb_output_dir(o), "summary.json", "2\n");
    sb_output_close(o);
    assert_string_equal(got(d, "summary.json"), "1");
    assert_int_equal(sb_output_open(d, "discard", SB_OUTPUT_FORCE, names, &o, err, sizeof err),
                     SB_OK);
    put(sb_output_dir(o), "summary.json", "3\n");
    assert_int_equal(sb_output_commit(o, err, sizeof err), SB_OK);
    sb_output_close(o);
    assert_string_equal(got(d, "summary.json"), "3");
    assert_string_equal(got(d, "petal1.csv"), ""); /* not written again: not in the new set */
    /* added to: the set's summary stays beside the figure */
    const char *const fig[] = {"discard.svg", NULL};
    assert_int_equal(sb_output_open(d, "plot", SB_OUTPUT_ADD, fig, &o, err, sizeof err), SB_OK);
    put(sb_output_dir(o), "discard.svg", "<svg/>\n");
    assert_int_equal(sb_output_commit(o, err, sizeof err), SB_OK);
    sb_output_close(o);
    assert_string_equal(got(d, "summary.json"), "3");
    assert_string_equal(got(d, "discard.svg"), "<svg/>");
    put(d, "notes.txt", "mine\n");
    assert_int_equal(sb_output_open(d, "plot", SB_OUTPUT_ADD, fig, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "'notes.txt'"));
    assert_int_equal(
        sb_output_open(d, "plot", SB_OUTPUT_ADD | SB_OUTPUT_FORCE, fig, &o, err, sizeof err),
        SB_OK);
    put(sb_output_dir(o), "discard.svg", "<svg>2</svg>\n");
    assert_int_equal(sb_output_commit(o, err, sizeof err), SB_OK);
    sb_output_close(o);
    assert_string_equal(got(d, "discard.svg"), "<svg>2</svg>");
    assert_string_equal(got(d, "summary.json"), "3");
    assert_string_equal(got(d, "notes.txt"), "mine");
    /* flags it does not know */
    assert_int_equal(sb_output_open(d, "plot", 4, fig, &o, err, sizeof err), SB_ERR_INPUT);
    assert_null(o);
    assert_non_null(strstr(err, "flags 4 unknown"));
    sb_output_close(NULL);
}

/* dir/name holds the line line (the whole line). */
static int has_line(const char *dir, const char *name, const char *line)
{
    char p[600], buf[256];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "r");
    int found = 0;
    while (f && !found && fgets(buf, sizeof buf, f)) {
        buf[strcspn(buf, "\n")] = '\0';
        found = !strcmp(buf, line);
    }
    if (f) fclose(f);
    return found;
}

/* Every folder of a committed set gets its own manifest; --force and --resume refuse a file
 * that its level's manifest does not list (left alone); an open inside another set is refused
 * (nothing made), except adding to a folder its set lists; --resume refuses another command's
 * set. */
static void test_a_set_owns_every_level(void **state)
{
    (void)state;
    char d[300], s1[400], in[500], err[512];
    path_of(d, sizeof d, "own");
    snprintf(s1, sizeof s1, "%s/s1", d);
    snprintf(in, sizeof in, "%s/s1/inner", d);
    const char *const names[] = {"campaign.csv", "s1", NULL};
    sb_outset *o = NULL;
    assert_int_equal(sb_outset_open(d, "campaign", SB_OUT_NEW, names, NULL, &o, err, sizeof err),
                     SB_OK);
    char st1[400];
    snprintf(st1, sizeof st1, "%s/s1", sb_outset_stage(o));
    assert_int_equal(mkdir(st1, 0777), 0);
    put(st1, "best.yaml", "x: 1\n");
    put(sb_outset_stage(o), "campaign.csv", "study\n");
    assert_int_equal(sb_outset_commit(o, err, sizeof err), SB_OK);
    sb_outset_close(o);
    assert_true(has_line(s1, SB_OUTSET_MANIFEST, "set campaign"));
    assert_true(has_line(s1, SB_OUTSET_MANIFEST, "best.yaml"));
    put(s1, "notes.txt", "mine\n");
    for (int mode = SB_OUT_FORCE; mode <= SB_OUT_RESUME; mode++) {
        assert_int_equal(
            sb_outset_open(d, "campaign", (sb_out_mode)mode, names, NULL, &o, err, sizeof err),
            SB_ERR_INPUT);
        assert_null(o);
        assert_non_null(strstr(err, "own/s1/notes.txt: not sabot's"));
        assert_string_equal(got(s1, "notes.txt"), "mine");
    }
    assert_int_equal(sb_outset_open(in, "run", SB_OUT_FORCE, names, NULL, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "s1/inner lies inside"));
    assert_int_equal(inode(s1, "inner"), 0);
    assert_int_equal(sb_outset_open(s1, "run", SB_OUT_FORCE, names, NULL, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "the outputs of `sabot campaign`"));
    sb_output *po = NULL;
    const char *const fig[] = {"pitch.svg", NULL};
    assert_int_equal(sb_output_open(in, "plot", SB_OUTPUT_ADD, fig, &po, err, sizeof err),
                     SB_ERR_INPUT);
    char notes[500];
    snprintf(notes, sizeof notes, "%s/notes.txt", s1);
    assert_int_equal(unlink(notes), 0);
    /* figures into the study's folder: its manifest lists them and stays the campaign's */
    assert_int_equal(sb_output_open(s1, "plot", SB_OUTPUT_ADD, fig, &po, err, sizeof err), SB_OK);
    put(sb_output_dir(po), "pitch.svg", "<svg/>\n");
    assert_int_equal(sb_output_commit(po, err, sizeof err), SB_OK);
    sb_output_close(po);
    assert_true(has_line(s1, SB_OUTSET_MANIFEST, "set campaign"));
    assert_true(has_line(s1, SB_OUTSET_MANIFEST, "pitch.svg"));
    assert_int_equal(sb_outset_open(d, "optimize", SB_OUT_RESUME, names, NULL, &o, err, sizeof err),
                     SB_ERR_INPUT);
    assert_non_null(strstr(err, "holds the outputs of `sabot campaign`: no optimize to resume"));
    assert_int_equal(sb_outset_open(d, "campaign", SB_OUT_RESUME, names, NULL, &o, err, sizeof err),
                     SB_OK);
    sb_outset_close(o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_swap_with_and_without_exchange, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_restores_a_folder_a_cut_swap_left_missing, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_the_window_between_the_two_renames_is_locked, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_adding_to_a_set_carries_the_rest, setup, teardown),
        cmocka_unit_test_setup_teardown(test_a_set_owns_every_level, setup, teardown),
        cmocka_unit_test_setup_teardown(test_a_kept_file_is_listed_at_once_and_committed, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_one_open_at_a_time_and_close_tidies, setup, teardown),
        cmocka_unit_test_setup_teardown(test_the_public_output_set_follows_its_flags, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_messages_name_the_folder_not_the_staging_folder, setup,
                                        teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
