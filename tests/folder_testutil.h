/* folder_testutil.h: the helpers of the tests of output folders (include after cmocka.h): a
 * scratch folder `root` made before each test and removed after it (FOLDER_TEST_NAME names it:
 * /tmp/sabot-test-NAME.XXXXXX), a path in it, a text into a file, a file's inode. Static
 * functions: each test program gets its own copy. */
#ifndef SB_FOLDER_TESTUTIL_H
#define SB_FOLDER_TESTUTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#ifndef FOLDER_TEST_NAME
#error "define FOLDER_TEST_NAME before including folder_testutil.h"
#endif

static char root[256];

static int setup(void **state)
{
    (void)state;
    snprintf(root, sizeof root, "/tmp/sabot-test-%s.XXXXXX", FOLDER_TEST_NAME);
    return mkdtemp(root) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    return system(cmd) == 0 ? 0 : -1;
}

static void path_of(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", root, name);
}

/* text into dir/name (the test fails if it cannot be written). */
static void put(const char *dir, const char *name, const char *text)
{
    char p[600];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* The inode of dir/name, 0 when there is none. */
static ino_t inode(const char *dir, const char *name)
{
    char p[600];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &st) == 0 ? st.st_ino : 0;
}

#endif
