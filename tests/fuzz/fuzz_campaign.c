/* fuzz_campaign.c: libFuzzer harness for the campaign-file parser, sb_campaign_load(), which
 * takes a path: each input is written to DIR/objectives/fuzz-campaign.yaml, where DIR is a
 * temporary folder whose objectives/ holds links to the shipped objective files and whose
 * designs links to the shipped designs, so that a campaign naming "balanced.yaml" loads it. Any
 * text loads or fails with a one-line "error:" message. Never a crash or a leak. */
#include "fuzz_common.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sabot/campaign.h"

static char g_dir[256];
static char g_path[512];

static void cleanup(void)
{
    char p[768];
    DIR *dd = opendir(SABOT_SOURCE_DIR "/objectives");
    if (dd) {
        struct dirent *e;
        while ((e = readdir(dd))) {
            if (e->d_name[0] == '.') continue;
            snprintf(p, sizeof p, "%s/objectives/%s", g_dir, e->d_name);
            unlink(p);
        }
        closedir(dd);
    }
    unlink(g_path);
    snprintf(p, sizeof p, "%s/objectives", g_dir);
    rmdir(p);
    snprintf(p, sizeof p, "%s/designs", g_dir);
    unlink(p);
    rmdir(g_dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(g_dir, sizeof g_dir, "/tmp/sabot-fuzz-campaign.XXXXXX");
    if (!mkdtemp(g_dir)) abort();
    char p[768], q[768];
    snprintf(p, sizeof p, "%s/objectives", g_dir);
    if (mkdir(p, 0700)) abort();
    snprintf(p, sizeof p, "%s/designs", g_dir);
    if (symlink(SABOT_SOURCE_DIR "/designs", p)) abort();
    DIR *dd = opendir(SABOT_SOURCE_DIR "/objectives");
    if (!dd) abort();
    struct dirent *e;
    while ((e = readdir(dd))) {
        if (e->d_name[0] == '.') continue;
        snprintf(p, sizeof p, "%s/objectives/%s", SABOT_SOURCE_DIR, e->d_name);
        snprintf(q, sizeof q, "%s/objectives/%s", g_dir, e->d_name);
        if (symlink(p, q)) abort();
    }
    closedir(dd);
    snprintf(g_path, sizeof g_path, "%s/objectives/fuzz-campaign.yaml", g_dir);
    atexit(cleanup);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (!text) return 0;
    FILE *f = fopen(g_path, "wb");
    if (!f) abort();
    fwrite(text, 1, size, f);
    fclose(f);
    sb_campaign *c = NULL;
    char err[4096] = "";
    int rc = sb_campaign_load(g_path, &c, err, sizeof err);
    if (rc != SB_OK) {
        fuzz_check_message(err, "sb_campaign_load");
        if (c) sb_campaign_free(c);
    } else {
        size_t n = sb_campaign_nstudies(c);
        for (size_t i = 0; i < n; i++)
            if (!sb_campaign_study_name(c, i)) abort();
        sb_campaign_free(c);
    }
    free(text);
    return 0;
}
