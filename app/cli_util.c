/* cli_util.c: what the subcommands share: strict numbers (the library's one reading of number
 * text, input.h), an option given without its value, the check of an --out folder's name, the
 * stop flag the signal handlers set, the last check of standard output (every byte
 * written, or a message and a failed exit), and the words a summary says a rotation mode in.
 * Depends on cli.h, sabot/input.h, sabot/design.h (SB_PATH_MAX). */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "sabot/design.h"
#include "sabot/input.h"

int sb_cli_parse_double(const char *s, double *v)
{
    return sb_parse_number(s, v) == SB_NUM_OK ? 0 : -1;
}

int sb_cli_number(const char *cmd, const char *opt, const char *s, double *v)
{
    sb_num_status st = sb_parse_number(s, v);
    if (st == SB_NUM_OK) return 0;
    fprintf(stderr, "sabot %s: %s: '%s' %s\n", cmd, opt, s, sb_number_problem(st));
    return 2;
}

int sb_cli_missing_value(const char *cmd, const char *opt)
{
    fprintf(stderr, "sabot %s: %s needs a value (see sabot %s --help)\n", cmd, opt, cmd);
    return 2;
}

/* The longest name the program puts under an --out folder: a study's folder (SB_NAME_MAX), a
 * file name and the temporary suffix. */
#define OUT_RESERVE 200

int sb_cli_check_out(const char *cmd, const char *out)
{
    if (!*out) {
        fprintf(stderr, "sabot %s: --out: empty folder name (allowed: a folder path)\n", cmd);
        return 2;
    }
    if (out[0] == '-') {
        fprintf(stderr,
                "sabot %s: --out: '%s' looks like an option (allowed: a folder path; write "
                "./%s for a folder of that name)\n",
                cmd, out, out);
        return 2;
    }
    size_t n = strlen(out);
    if (n + OUT_RESERVE >= SB_PATH_MAX) {
        fprintf(stderr,
                "sabot %s: --out: path too long: %zu characters (allowed: at most %d, room for "
                "the names inside it)\n",
                cmd, n, SB_PATH_MAX - OUT_RESERVE - 1);
        return 2;
    }
    struct stat st;
    if (stat(out, &st) == 0 && !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "sabot %s: --out: %s is a file, not a folder (allowed: a folder)\n", cmd,
                out);
        return 2;
    }
    return 0;
}

/* ---- the stop flag ---- */

/* The one flag of the process that signal handlers may touch (a handler sees no context). A
 * second signal does not end the process: `timeout` sends its signal to the process and to its
 * group, so one timeout is two signals; the work stops within a second anyway. */
static atomic_int g_stop;

static void on_signal(int sig)
{
    (void)sig;
    atomic_store(&g_stop, 1);
}

const atomic_int *sb_cli_stop_flag(void)
{
    return &g_stop;
}

void sb_cli_install_stop_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        sigaction(sigs[i], &sa, NULL);
}

/* ---- standard output ---- */

void sb_cli_report_kept(const char *cmd, const char *dir, int had)
{
    if (!dir) return;
    struct stat sd, sj;
    char journal[4096];
    snprintf(journal, sizeof journal, "%s/journal.jsonl", dir);
    int has_journal = stat(journal, &sj) == 0 && S_ISREG(sj.st_mode);
    if (stat(dir, &sd) != 0)
        fprintf(stderr, "sabot %s: nothing of this run was written: %s was not created\n", cmd,
                dir);
    else if (had)
        fprintf(stderr,
                "sabot %s: nothing of this run was written: %s keeps its earlier result "
                "set%s\n",
                cmd, dir, has_journal ? " and journal.jsonl" : "");
    else if (has_journal)
        fprintf(stderr,
                "sabot %s: no result set was written: %s keeps journal.jsonl only (--resume "
                "continues from it)\n",
                cmd, dir);
    else
        fprintf(stderr, "sabot %s: nothing of this run was written: %s holds none of its results\n",
                cmd, dir);
}

int sb_cli_finish(const char *cmd, int status)
{
    int bad = ferror(stdout) != 0, e = 0;
    if (fflush(stdout) != 0) {
        bad = 1;
        e = errno;
    }
    if (fclose(stdout) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (!bad) return status;
    /* an error seen before the last flush (a full buffer written early) leaves no errno */
    fprintf(stderr, "sabot %s: error: cannot write to standard output: %s\n", cmd,
            e ? strerror(e) : "a write failed");
    return status ? status : 1;
}

const char *sb_cli_mode_note(int mode)
{
    switch (mode) {
    case SB_MODE_CG:
        return "a free body about its CG; contact is not enforced: the heel is not held out "
               "of the dart, so a contact time is interference (mode contact gives the contact)";
    case SB_MODE_HEEL:
        return "a unilateral pivot at the heel, then penalty contact";
    case SB_MODE_CONTACT:
        return "a free body with penalty contact at the heel and the front point";
    default:
        return "?";
    }
}

const char *sb_cli_contact_word(int mode)
{
    return mode == SB_MODE_CG ? "interference" : "contact";
}
