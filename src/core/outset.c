/* outset.c: output folders owned by one command at a time and replaced whole (see outset.h):
 * the folder's place (restored, made, not the current folder), the lock, the rules on what it
 * holds, the staging folder, the commit and the close. The manifests, the trees beside DIR and
 * the swap are outset_tree.c's. Depends on outset_impl.h, fsutil.h; POSIX flock, realpath. */
#include "core/outset_impl.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/fsutil.h"

#define LISTED_MAX 3 /* entries a refusal names */

struct sb_outset {
    char dir[SB_PATH_MAX];  /* as given, for messages */
    char real[SB_PATH_MAX]; /* its real path */
    char parent[SB_PATH_MAX];
    char base[256];
    char stage[SB_PATH_MAX];
    char command[32];
    sb_out_mode mode;
    int lock_fd;
    int lock_made; /* open made DIR's lock file */
    int created;   /* open made DIR */
    int has_old;   /* DIR held a set of sabot's */
    int committed;
    strlist keep; /* entries of DIR kept live for the new set */
};

/* ---- opening ---- */

static int in_use(const char *dir, const char *pid, char *err, size_t errlen)
{
    return sb_fail(err, errlen, SB_ERR_INPUT,
                   "%s is in use by another sabot process (pid %s) (allowed: wait for it to end, "
                   "or another --out)",
                   dir, pid[0] ? pid : "unknown");
}

/* The folder a missing DIR names: DIR itself, or what a dangling symbolic link DIR points at
 * (its target moved aside by a cut swap), into lex without a trailing '/'. */
static void missing_target(const char *dir, char *lex, size_t len)
{
    sb_path_copy(lex, len, dir);
    for (int hops = 0; hops < 8; hops++) {
        for (size_t n = strlen(lex); n > 1 && lex[n - 1] == '/'; n--)
            lex[n - 1] = '\0';
        struct stat st;
        char to[SB_PATH_MAX], up[SB_PATH_MAX], joined[SB_PATH_MAX];
        if (lstat(lex, &st) != 0 || !S_ISLNK(st.st_mode)) return;
        ssize_t k = readlink(lex, to, sizeof to - 1);
        if (k <= 0) return;
        to[k] = '\0';
        sb_dirname(lex, up, sizeof up);
        if (to[0] != '/' && sb_path_join(joined, sizeof joined, up, to) != SB_OK) return;
        sb_path_copy(lex, len, to[0] == '/' ? to : joined);
    }
}

/* What DIR lies inside: every folder above it (and, when DIR is missing, the deepest one that
 * exists) must hold no set of sabot's, since a set's folders are replaced whole with it. Adding
 * (figures into a study's folder) may go into a folder of a set that lists it, at every level
 * up to the set. */
static int check_above(const sb_outset *o, int adding_to, char *err, size_t errlen)
{
    char p[SB_PATH_MAX], cur[SB_PATH_MAX], up[SB_PATH_MAX], cmd[32];
    struct stat st;
    sb_path_copy(p, sizeof p, o->dir);
    int exists = 1;
    for (size_t n = strlen(p); n > 1 && p[n - 1] == '/'; n--)
        p[n - 1] = '\0';
    while (stat(p, &st) != 0) {
        char *slash = strrchr(p, '/');
        exists = 0;
        if (!slash)
            snprintf(p, sizeof p, ".");
        else if (slash == p)
            p[1] = '\0';
        else
            *slash = '\0';
    }
    if (!realpath(p, cur)) return SB_OK; /* locate says why */
    int chain = adding_to && exists;
    strlist listed = {0};
    int rc = SB_OK;
    for (int first = !exists; rc == SB_OK && strcmp(cur, "/"); first = 0) {
        const char *slash = strrchr(cur, '/');
        const char *name = slash ? slash + 1 : cur;
        snprintf(up, sizeof up, "%.*s", slash == cur ? 1 : (int)(slash - cur), cur);
        const char *at = first ? cur : up; /* the folder whose manifest is read */
        mf_kind k = sbi_ot_read_manifest(at, &listed);
        if (k == MF_SET && !(chain && !first && sbi_ot_list_has(&listed, name))) {
            if (sbi_ot_manifest_command(at, cmd, sizeof cmd)) snprintf(cmd, sizeof cmd, "?");
            rc = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s lies inside %s, the outputs of `sabot %s`, whose folders are "
                         "replaced with it (allowed: another --out, outside it)",
                         o->dir, at, cmd);
        }
        if (k != MF_SET) chain = 0;
        sbi_ot_list_free(&listed);
        if (!first) sb_path_copy(cur, sizeof cur, up);
    }
    return rc;
}

/* The folder's real path, parent and name: restored first if a cut swap left it (or the
 * target of the symbolic link it is) missing, unless the command whose swap it is still runs
 * (the lock of the old set beside it is held); made (with its parents) if missing; not the
 * current folder or one that holds it (the swap would move the process's and its shell's
 * folder away). */
static int locate(sb_outset *o, char *err, size_t errlen)
{
    struct stat st;
    if (stat(o->dir, &st) != 0) {
        char lex[SB_PATH_MAX], up[SB_PATH_MAX], pid[32];
        missing_target(o->dir, lex, sizeof lex);
        sb_dirname(lex, up, sizeof up);
        const char *slash = strrchr(lex, '/');
        const char *base = slash ? slash + 1 : lex;
        if (sbi_ot_beside_held(up, base, pid, sizeof pid)) return in_use(o->dir, pid, err, errlen);
        sbi_ot_restore_beside(up, base, lex);
        o->created = stat(o->dir, &st) != 0;
    }
    int rc = check_above(o, o->mode == SB_OUT_ADD || o->mode == SB_OUT_ADD_FORCE, err, errlen);
    if (!rc) rc = sb_mkdir_p(o->dir, err, errlen);
    if (rc) return rc;
    if (!realpath(o->dir, o->real))
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot resolve: %s", o->dir, strerror(errno));
    const char *slash = strrchr(o->real, '/');
    if (!slash || !slash[1] || strlen(slash + 1) >= sizeof o->base - 32)
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: cannot hold outputs (allowed: a folder below /)", o->dir);
    snprintf(o->base, sizeof o->base, "%s", slash + 1);
    snprintf(o->parent, sizeof o->parent, "%.*s", slash == o->real ? 1 : (int)(slash - o->real),
             o->real);
    char cwd[SB_PATH_MAX];
    size_t n = strlen(o->real);
    if (getcwd(cwd, sizeof cwd) && !strncmp(cwd, o->real, n) && (cwd[n] == '\0' || cwd[n] == '/'))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s is the current folder or holds it: its outputs are replaced as a whole "
                       "folder (allowed: a folder below the current one, e.g. --out results)",
                       o->dir);
    return SB_OK;
}

static int take_lock(sb_outset *o, char *err, size_t errlen)
{
    char p[ENTRY_PATH];
    if (sb_path_join(p, sizeof p, o->real, SB_OUTSET_LOCK))
        return sb_path_too_long(err, errlen, o->real, SB_PATH_MAX - 16);
    int fd = open(p, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    o->lock_made = fd >= 0;
    if (fd < 0 && errno == EEXIST) fd = open(p, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot lock: %s", p, strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        char pid[32] = "";
        ssize_t r = pread(fd, pid, sizeof pid - 1, 0);
        pid[r > 0 ? r : 0] = '\0';
        pid[strcspn(pid, "\n")] = '\0';
        close(fd);
        if (e == EWOULDBLOCK) return in_use(o->dir, pid, err, errlen);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot lock: %s", p, strerror(e));
    }
    o->lock_fd = fd;
    return SB_OK;
}

/* The holder's pid into the lock, once DIR is the command's (a refused command changes
 * nothing); it is for the messages of others only. */
static void note_pid(const sb_outset *o)
{
    char pid[32];
    int w = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    int noted = ftruncate(o->lock_fd, 0) == 0 && pwrite(o->lock_fd, pid, (size_t)w, 0) == w;
    (void)noted;
}

/* "'a', 'b', 'c' and 2 more" */
static void list_names(char *buf, size_t len, const strlist *l)
{
    size_t k = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < l->n && i < LISTED_MAX; i++) {
        int w = snprintf(buf + k, len - k, "%s'%s'", i ? ", " : "", l->v[i]);
        if (w < 0 || (size_t)w >= len - k) return;
        k += (size_t)w;
    }
    if (l->n > LISTED_MAX) snprintf(buf + k, len - k, " and %zu more", l->n - LISTED_MAX);
}

static int adding(const sb_outset *o)
{
    return o->mode == SB_OUT_ADD || o->mode == SB_OUT_ADD_FORCE;
}

/* DIR's entries, sabot's and the others (sbi_ot_classify); when adding to a DIR without a manifest
 * that its parent's set lists (a study's folder in a campaign's), all of them are sabot's. */
static int classify_dir(const sb_outset *o, strlist *ours, strlist *theirs)
{
    if (sbi_ot_classify(o->real, ours, theirs) != 0) return -1;
    strlist none = {0}, up = {0};
    int inherit = adding(o) && theirs->n && sbi_ot_read_manifest(o->real, &none) == MF_NONE &&
                  sbi_ot_read_manifest(o->parent, &up) == MF_SET && sbi_ot_list_has(&up, o->base);
    sbi_ot_list_free(&none);
    sbi_ot_list_free(&up);
    for (size_t i = 0; inherit && i < theirs->n; i++)
        if (sbi_ot_list_add(ours, theirs->v[i])) return -1;
    if (inherit) sbi_ot_list_free(theirs);
    return 0;
}

/* Moves the entries of theirs that match a pattern of adopt into ours. */
static int adopt_names(strlist *ours, strlist *theirs, const char *const *adopt)
{
    for (size_t i = 0; i < theirs->n;) {
        if (!sbi_ot_matches(theirs->v[i], adopt)) {
            i++;
            continue;
        }
        if (sbi_ot_list_add(ours, theirs->v[i])) return -1;
        free(theirs->v[i]);
        theirs->v[i] = theirs->v[--theirs->n];
    }
    return 0;
}

/* DIR's folder rel (of its set) and every folder of the set below it: the entries that the
 * manifest of their level does not list (a folder without one, written before they were, is
 * all sabot's), which replacing the set would delete, refused by name. */
static int check_below(const sb_outset *o, const char *rel, int depth, char *err, size_t errlen)
{
    char p[ENTRY_PATH], sub[ENTRY_PATH];
    if (sb_path_join(p, sizeof p, o->real, rel) != SB_OK) return SB_OK;
    strlist ours = {0}, theirs = {0};
    int none = sbi_ot_read_manifest(p, &ours) == MF_NONE;
    sbi_ot_list_free(&ours);
    int rc = sbi_ot_classify(p, &ours, none ? &ours : &theirs) != 0
                 ? sb_fail(err, errlen, SB_ERR_IO, "%s/%s: cannot read: %s", o->dir, rel,
                           strerror(errno))
                 : SB_OK;
    if (!rc && theirs.n)
        rc = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s/%s/%s: not sabot's (the folder's %s does not list it), and the new "
                     "outputs replace the folder that holds it (allowed: move it away, or "
                     "another --out)",
                     o->dir, rel, theirs.v[0], SB_OUTSET_MANIFEST);
    for (size_t i = 0; !rc && depth < 16 && i < ours.n; i++) {
        struct stat st;
        if (sbi_ot_entry_stat(p, ours.v[i], &st) == 0 && S_ISDIR(st.st_mode) &&
            sb_path_join(sub, sizeof sub, rel, ours.v[i]) == SB_OK)
            rc = check_below(o, sub, depth + 1, err, errlen);
    }
    sbi_ot_list_free(&ours);
    sbi_ot_list_free(&theirs);
    return rc;
}

/* --resume continues a set of the same command, or a journal put there by hand (adopted):
 * another command's set, or a folder of files that sabot did not write, is not one. */
static int check_resume(const sb_outset *o, const strlist *ours, const strlist *theirs, char *err,
                        size_t errlen)
{
    char cmd[32], list[512];
    strlist listed = {0};
    mf_kind k = sbi_ot_read_manifest(o->real, &listed);
    sbi_ot_list_free(&listed);
    if (k != MF_NONE &&
        (sbi_ot_manifest_command(o->real, cmd, sizeof cmd) || strcmp(cmd, o->command)))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s holds the outputs of `sabot %s`: no %s to resume here (allowed: "
                       "another --out, or --force to replace them)",
                       o->dir, k == MF_SET ? cmd : "?", o->command);
    if (ours->n || !theirs->n) return SB_OK;
    list_names(list, sizeof list, theirs);
    return sb_fail(err, errlen, SB_ERR_INPUT,
                   "%s: no %s to resume here: it holds files that sabot did not write: %s "
                   "(allowed: another --out)",
                   o->dir, o->command, list);
}

/* The rules of outset.h on what DIR holds. */
static int check_entries(sb_outset *o, const char *const *names, const char *const *adopt,
                         char *err, size_t errlen)
{
    strlist ours = {0}, theirs = {0};
    if (classify_dir(o, &ours, &theirs) != 0 ||
        (o->mode == SB_OUT_RESUME && adopt_names(&ours, &theirs, adopt) != 0)) {
        sbi_ot_list_free(&ours);
        sbi_ot_list_free(&theirs);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot read: %s", o->dir, strerror(errno));
    }
    o->has_old = ours.n > 0;
    /* a set added to stays the command's that made it (a study's folder: the campaign's) */
    if (adding(o) && ours.n && sbi_ot_manifest_command(o->real, o->command, sizeof o->command))
        sbi_ot_manifest_command(o->parent, o->command, sizeof o->command);
    int rc = SB_OK;
    char list[512];
    if (o->mode == SB_OUT_NEW && ours.n) {
        rc = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s holds the results of an earlier run (allowed: --force to replace "
                     "them%s, or another --out)",
                     o->dir, !strcmp(o->command, "campaign") ? ", --resume to continue it" : "");
    } else if (o->mode == SB_OUT_RESUME) {
        rc = check_resume(o, &ours, &theirs, err, errlen);
    }
    if (rc == SB_OK && (o->mode == SB_OUT_NEW || o->mode == SB_OUT_ADD) && theirs.n) {
        list_names(list, sizeof list, &theirs);
        rc = sb_fail(err, errlen, SB_ERR_INPUT,
                     "%s holds files that sabot did not write: %s (allowed: --force to write "
                     "beside them, leaving them alone, or another --out)",
                     o->dir, list);
    }
    for (size_t i = 0; rc == SB_OK && i < theirs.n; i++) {
        struct stat st;
        if (sbi_ot_entry_stat(o->real, theirs.v[i], &st) == 0 && S_ISDIR(st.st_mode))
            rc = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s/%s: a folder that sabot did not write: the new outputs cannot carry "
                         "it over (allowed: move it away, or another --out)",
                         o->dir, theirs.v[i]);
        else if (sbi_ot_matches(theirs.v[i], names))
            rc = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s/%s: not sabot's (the folder's %s does not list it), and --force "
                         "replaces sabot's own files only (allowed: move it away, or another "
                         "--out)",
                         o->dir, theirs.v[i], SB_OUTSET_MANIFEST);
    }
    /* what replacing the set would delete, at every level of it */
    for (size_t i = 0; rc == SB_OK && !adding(o) && i < ours.n; i++) {
        struct stat st;
        if (sbi_ot_entry_stat(o->real, ours.v[i], &st) == 0 && S_ISDIR(st.st_mode))
            rc = check_below(o, ours.v[i], 0, err, errlen);
    }
    sbi_ot_list_free(&ours);
    sbi_ot_list_free(&theirs);
    return rc;
}

/* What a command killed while it added to one of the set's folders left in DIR (the staging
 * folder ".NAME.sabot-new.PID" beside a campaign's study folder NAME, where `sabot campaign`
 * and `sabot plot` draw its figures; its old set after the swap, or the folder itself moved
 * aside by a cut swap): restored and retired as what is left beside DIR is, unless the
 * command still runs (its lock held). */
static int retire_inside(const sb_outset *o, char *err, size_t errlen)
{
    strlist listed = {0};
    int rc = SB_OK;
    if (sbi_ot_read_manifest(o->real, &listed) == MF_SET)
        for (size_t i = 0; rc == SB_OK && i < listed.n; i++) {
            char p[ENTRY_PATH], pid[32];
            struct stat st;
            if (sb_path_join(p, sizeof p, o->real, listed.v[i]) != SB_OK) continue;
            if (sbi_ot_beside_held(o->real, listed.v[i], pid, sizeof pid)) {
                rc = in_use(p, pid, err, errlen);
                break;
            }
            if (lstat(p, &st) != 0) sbi_ot_restore_beside(o->real, listed.v[i], p);
            if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
                sbi_ot_retire_beside(o->real, listed.v[i], p);
        }
    sbi_ot_list_free(&listed);
    return rc;
}

static int make_stage(sb_outset *o, char *err, size_t errlen)
{
    if (sbi_ot_beside_path(o->stage, sizeof o->stage, o->real, STAGE_TAG) != SB_OK)
        return sb_path_too_long(err, errlen, o->real, SB_PATH_MAX - 64);
    sbi_ot_remove_tree(o->stage);
    struct stat st;
    if (mkdir(o->stage, 0777) != 0) {
        int e = errno;
        o->stage[0] = '\0';
        return sb_fail(err, errlen, SB_ERR_IO,
                       "%s: cannot make the staging folder beside it: %s (allowed: a folder whose "
                       "parent is writable)",
                       o->dir, strerror(e));
    }
    if (stat(o->real, &st) == 0) chmod(o->stage, st.st_mode & 07777); /* DIR's mode stays */
    /* in place, first of all: whatever a kill leaves of it marks the folder as all sabot's */
    char p[ENTRY_PATH], text[128];
    int fd = -1, w = snprintf(text, sizeof text, "# staging folder of sabot %s\nstaging %s\n",
                              o->command, o->command);
    if (sb_path_join(p, sizeof p, o->stage, SB_OUTSET_MANIFEST) == SB_OK)
        fd = open(p, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    int bad = fd < 0 || sb_write_all(fd, text, (size_t)w) != 0;
    if (fd >= 0 && close(fd) != 0) bad = 1;
    if (bad)
        return sb_fail(err, errlen, SB_ERR_IO,
                       "%s: cannot write the manifest of its staging folder beside it: %s", o->dir,
                       strerror(errno));
    return SB_OK;
}

int sb_outset_open(const char *dir, const char *command, sb_out_mode mode, const char *const *names,
                   const char *const *adopt, sb_outset **out, char *err, size_t errlen)
{
    *out = NULL;
    sb_outset *o = calloc(1, sizeof *o);
    if (!o) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    o->lock_fd = -1;
    o->mode = mode;
    snprintf(o->command, sizeof o->command, "%s", command);
    int rc = sb_path_copy(o->dir, sizeof o->dir, dir) != SB_OK
                 ? sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 1)
                 : locate(o, err, errlen);
    if (!rc) rc = take_lock(o, err, errlen);
    if (!rc) sbi_ot_remove_manifest_tmp(o->real);
    if (!rc) sbi_ot_retire_beside(o->parent, o->base, o->real);
    if (!rc) rc = retire_inside(o, err, errlen);
    if (!rc) rc = check_entries(o, names, adopt, err, errlen);
    if (!rc) rc = make_stage(o, err, errlen);
    if (!rc) note_pid(o);
    if (rc) {
        sb_outset_close(o);
        return rc;
    }
    *out = o;
    return SB_OK;
}

const char *sb_outset_stage(const sb_outset *o)
{
    return o->stage;
}

const char *sb_outset_live(const sb_outset *o)
{
    return o->mode == SB_OUT_FORCE && o->has_old ? o->stage : o->real;
}

int sb_outset_keep(sb_outset *o, const char *name, char *err, size_t errlen)
{
    if (sb_outset_live(o) == o->stage || sbi_ot_list_has(&o->keep, name)) return SB_OK;
    strlist listed = {0};
    int rc = sbi_ot_list_add(&o->keep, name) ? sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory")
                                             : SB_OK;
    /* DIR's own manifest lists it, so that after a kill the next command knows it for sabot's
     * (DIR holds no other set: live is DIR only then, or when resuming one that lists it) */
    if (!rc && sbi_ot_read_manifest(o->real, &listed) != MF_SET) sbi_ot_list_free(&listed);
    if (!rc && !sbi_ot_list_has(&listed, name)) {
        rc = sbi_ot_list_add(&listed, name) ? sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory")
                                            : SB_OK;
        if (!rc) rc = sbi_ot_write_manifest(o->real, o->command, &listed, err, errlen);
    }
    sbi_ot_list_free(&listed);
    return rc;
}

void sb_outset_tell(const sb_outset *o, char *msg, size_t len)
{
    if (!o || !o->stage[0]) return;
    size_t ns = strlen(o->stage), nd = strlen(o->dir);
    char out[4096];
    size_t k = 0;
    for (const char *p = msg; *p && k + 1 < sizeof out;) {
        if (!strncmp(p, o->stage, ns) && k + nd < sizeof out) {
            memcpy(out + k, o->dir, nd);
            k += nd;
            p += ns;
        } else {
            out[k++] = *p++;
        }
    }
    out[k] = '\0';
    snprintf(msg, len, "%s", out);
}

/* ---- the commit ---- */

/* Hard-links DIR's entry name into the staging folder (gone meanwhile: nothing to keep). */
static int link_in(const sb_outset *o, const char *name, char *err, size_t errlen)
{
    char src[ENTRY_PATH], dst[ENTRY_PATH];
    if (sb_path_join(src, sizeof src, o->real, name) ||
        sb_path_join(dst, sizeof dst, o->stage, name))
        return sb_path_too_long(err, errlen, o->real, SB_PATH_MAX - 1);
    if (link(src, dst) == 0 || errno == ENOENT) return SB_OK;
    return sb_fail(err, errlen, SB_ERR_IO,
                   "%s/%s: cannot keep it beside the new outputs: %s (the old outputs stay)",
                   o->dir, name, strerror(errno));
}

/* Entry name of DIR's set, not written again, into the new set (a copy of hard links). */
static int carry(const sb_outset *o, const char *name, strlist *set, char *err, size_t errlen)
{
    char src[ENTRY_PATH], dst[ENTRY_PATH];
    if (sb_path_join(src, sizeof src, o->real, name) ||
        sb_path_join(dst, sizeof dst, o->stage, name))
        return sb_path_too_long(err, errlen, o->real, SB_PATH_MAX - 1);
    if (sbi_ot_link_tree(src, dst) != 0)
        return sb_fail(err, errlen, SB_ERR_IO,
                       "%s/%s: cannot carry it into the new outputs: %s (the old outputs stay)",
                       o->dir, name, strerror(errno));
    return sbi_ot_list_add(set, name) ? sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory") : SB_OK;
}

/* The set: what was staged and what is kept live. */
static int staged_set(const sb_outset *o, strlist *set)
{
    strlist theirs = {0};
    int rc = sbi_ot_classify(o->stage, set, &theirs);
    sbi_ot_list_free(&theirs);
    for (size_t i = 0; rc == 0 && i < o->keep.n; i++)
        if (!sbi_ot_list_has(set, o->keep.v[i])) rc = sbi_ot_list_add(set, o->keep.v[i]);
    return rc;
}

/* The manifest of every folder of the staged set below its top (its entries: all sabot's), so
 * that what is put there later is known for not sabot's; a folder carried over keeps its own. */
static int manifest_below(const sb_outset *o, const char *dir, const strlist *set, int depth,
                          char *err, size_t errlen)
{
    int rc = SB_OK;
    for (size_t i = 0; !rc && depth < 16 && i < set->n; i++) {
        char p[ENTRY_PATH];
        struct stat st;
        strlist ours = {0}, other = {0};
        if (sb_path_join(p, sizeof p, dir, set->v[i]) != SB_OK || lstat(p, &st) != 0 ||
            !S_ISDIR(st.st_mode))
            continue;
        int has = sbi_ot_read_manifest(p, &other) != MF_NONE;
        sbi_ot_list_free(&other);
        /* below a folder with a manifest, only what it lists (the rest is not sabot's) */
        rc = sbi_ot_classify(p, &ours, has ? &other : &ours) != 0
                 ? sb_fail(err, errlen, SB_ERR_IO, "%s: cannot read: %s", p, strerror(errno))
                 : SB_OK;
        if (!rc && !has) rc = sbi_ot_write_manifest(p, o->command, &ours, err, errlen);
        if (!rc) rc = manifest_below(o, p, &ours, depth + 1, err, errlen);
        sbi_ot_list_free(&ours);
        sbi_ot_list_free(&other);
    }
    return rc;
}

int sb_outset_commit(sb_outset *o, char *err, size_t errlen)
{
    if (o->committed || !o->stage[0])
        return sb_fail(err, errlen, SB_ERR_IO, "%s: no outputs to commit", o->dir);
    strlist set = {0}, ours = {0}, theirs = {0};
    int rc = staged_set(o, &set) || classify_dir(o, &ours, &theirs)
                 ? sb_fail(err, errlen, SB_ERR_IO, "%s: cannot read: %s", o->dir, strerror(errno))
                 : SB_OK;
    for (size_t i = 0; !rc && adding(o) && i < ours.n; i++)
        if (!sbi_ot_list_has(&set, ours.v[i])) rc = carry(o, ours.v[i], &set, err, errlen);
    if (!rc) rc = manifest_below(o, o->stage, &set, 0, err, errlen);
    if (!rc) rc = sbi_ot_write_manifest(o->stage, o->command, &set, err, errlen);
    for (size_t i = 0; !rc && i < theirs.n; i++)
        rc = link_in(o, theirs.v[i], err, errlen);
    for (size_t i = 0; !rc && i < o->keep.n; i++)
        rc = link_in(o, o->keep.v[i], err, errlen);
    if (!rc) rc = link_in(o, SB_OUTSET_LOCK, err, errlen);
    char old[SB_PATH_MAX + 64];
    if (!rc) {
        sbi_ot_fsync_dir(o->stage);
        rc = sb_outset_swap(o->real, o->stage, 1, old, sizeof old, err, errlen);
    }
    if (!rc) {
        o->committed = 1;
        sbi_ot_retire_tree(old, o->real);
        sbi_ot_fsync_dir(o->parent);
    }
    sbi_ot_list_free(&set);
    sbi_ot_list_free(&ours);
    sbi_ot_list_free(&theirs);
    return rc;
}

int sb_outset_finish(sb_outset *o, int rc,
                     int (*extra)(const char *dir, void *ud, char *err, size_t errlen), void *ud,
                     char *err, size_t errlen)
{
    if (rc == SB_OK && extra) rc = extra(o->stage, ud, err, errlen);
    if (rc == SB_OK) rc = sb_outset_commit(o, err, errlen);
    if (rc != SB_OK) sb_outset_tell(o, err, errlen);
    return rc;
}

/* DIR holds nothing but the lock. */
static int only_lock(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int other = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, SB_OUTSET_LOCK))
            other = 1;
    closedir(d);
    return !other;
}

void sb_outset_close(sb_outset *o)
{
    if (!o) return;
    if (!o->committed && o->stage[0]) sbi_ot_remove_tree(o->stage);
    if (o->created && !o->committed && o->real[0] && only_lock(o->real)) {
        char p[ENTRY_PATH];
        if (sb_path_join(p, sizeof p, o->real, SB_OUTSET_LOCK) == SB_OK) unlink(p);
        rmdir(o->real);
    } else if (o->lock_made && !o->committed && o->real[0]) {
        /* a refused or abandoned command leaves DIR as it found it */
        char p[ENTRY_PATH];
        if (sb_path_join(p, sizeof p, o->real, SB_OUTSET_LOCK) == SB_OK) unlink(p);
    }
    if (o->lock_fd >= 0) close(o->lock_fd);
    sbi_ot_list_free(&o->keep);
    free(o);
}
