/* outset_tree.c: the folder side of output sets (outset_impl.h): name lists, what a folder's
 * manifest says is sabot's, the removal of trees beside DIR (moving back what is not sabot's),
 * and the swap of two folders. Depends on outset_impl.h, fsutil.h; POSIX nftw, fnmatch; Linux
 * renameat2. */
#include "core/outset_impl.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/syscall.h>
#endif

#define EXCHANGE_FLAG (1 << 1)      /* RENAME_EXCHANGE of linux/fs.h */
#define MANIFEST_MAX (1024L * 1024) /* bytes of a manifest read */

/* ---- name lists ---- */

int sbi_ot_list_add(strlist *l, const char *s)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 16;
        char **v = realloc(l->v, cap * sizeof *v);
        if (!v) return -1;
        l->v = v;
        l->cap = cap;
    }
    size_t n = strlen(s) + 1;
    l->v[l->n] = malloc(n);
    if (!l->v[l->n]) return -1;
    memcpy(l->v[l->n++], s, n);
    return 0;
}

int sbi_ot_list_has(const strlist *l, const char *s)
{
    for (size_t i = 0; i < l->n; i++)
        if (!strcmp(l->v[i], s)) return 1;
    return 0;
}

void sbi_ot_list_free(strlist *l)
{
    for (size_t i = 0; i < l->n; i++)
        free(l->v[i]);
    free(l->v);
    memset(l, 0, sizeof *l);
}

/* ---- what is sabot's ---- */

/* The manifest, its temporary, the lock. */
int sbi_ot_is_control(const char *n)
{
    return !strncmp(n, SB_OUTSET_MANIFEST, strlen(SB_OUTSET_MANIFEST)) ||
           !strcmp(n, SB_OUTSET_LOCK);
}

int sbi_ot_entry_stat(const char *dir, const char *name, struct stat *st)
{
    char p[ENTRY_PATH];
    return sb_path_join(p, sizeof p, dir, name) == SB_OK && lstat(p, st) == 0 ? 0 : -1;
}

/* dir's manifest: "set COMMAND" then one entry a line ('#' comments); a staging folder's says
 * "staging COMMAND" (all of it is sabot's), and so does one without a "set" line (a staging
 * folder's manifest is written in place, so a kill can leave it short). */
mf_kind sbi_ot_read_manifest(const char *dir, strlist *names)
{
    char p[ENTRY_PATH], e2[256];
    if (sb_path_join(p, sizeof p, dir, SB_OUTSET_MANIFEST) != SB_OK || !sb_path_exists(p))
        return MF_NONE;
    char *text = sb_read_file(p, MANIFEST_MAX, NULL, e2, sizeof e2);
    if (!text) return MF_NONE;
    mf_kind kind = MF_STAGING;
    int first = 1;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (line[0] == '#' || line[0] == '\0') continue;
        if (first) {
            first = 0;
            kind = !strncmp(line, "set ", 4) ? MF_SET : MF_STAGING;
            continue;
        }
        if (!strchr(line, '/') && strcmp(line, ".") && strcmp(line, "..") &&
            sbi_ot_list_add(names, line))
            break;
    }
    free(text);
    return kind;
}

int sbi_ot_manifest_command(const char *dir, char *buf, size_t len)
{
    char p[ENTRY_PATH], e2[256];
    if (sb_path_join(p, sizeof p, dir, SB_OUTSET_MANIFEST) != SB_OK || !sb_path_exists(p))
        return -1;
    char *text = sb_read_file(p, MANIFEST_MAX, NULL, e2, sizeof e2);
    if (!text) return -1;
    int rc = -1;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (line[0] == '#' || line[0] == '\0') continue;
        if (!strncmp(line, "set ", 4) && line[4] && strlen(line + 4) < len) {
            memcpy(buf, line + 4, strlen(line + 4) + 1);
            rc = 0;
        }
        break;
    }
    free(text);
    return rc;
}

/* The entries of dir but the manifest and the lock: sabot's (its set) and the others. */
int sbi_ot_classify(const char *dir, strlist *ours, strlist *theirs)
{
    strlist listed = {0};
    mf_kind mf = sbi_ot_read_manifest(dir, &listed);
    DIR *d = opendir(dir);
    if (!d) {
        sbi_ot_list_free(&listed);
        return -1;
    }
    int rc = 0;
    struct dirent *e;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        const char *n = e->d_name;
        if (!strcmp(n, ".") || !strcmp(n, "..") || sbi_ot_is_control(n)) continue;
        int mine = mf == MF_STAGING || (mf == MF_SET && sbi_ot_list_has(&listed, n));
        rc = sbi_ot_list_add(mine ? ours : theirs, n);
    }
    closedir(d);
    sbi_ot_list_free(&listed);
    return rc;
}

/* The manifest of a set at dir, written atomically. */
int sbi_ot_write_manifest(const char *dir, const char *command, const strlist *set, char *err,
                          size_t errlen)
{
    char p[ENTRY_PATH];
    if (sb_path_join(p, sizeof p, dir, SB_OUTSET_MANIFEST))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 16);
    sb_atomic_file af;
    int rc = sb_atomic_open(&af, p, err, errlen);
    if (rc) return rc;
    fprintf(af.f,
            "# The outputs of `sabot %s`, replaced as one set. Anything else in this folder is\n"
            "# not sabot's and is left alone.\nset %s\n",
            command, command);
    for (size_t i = 0; i < set->n; i++)
        fprintf(af.f, "%s\n", set->v[i]);
    return sb_atomic_close(&af, err, errlen);
}

int sb_outset_dir_has_set(const char *dir)
{
    strlist ours = {0}, theirs = {0};
    int has = sbi_ot_classify(dir, &ours, &theirs) == 0 && ours.n > 0;
    sbi_ot_list_free(&ours);
    sbi_ot_list_free(&theirs);
    return has;
}

/* ---- trees beside DIR ---- */

int sbi_ot_link_tree(const char *src, const char *dst)
{
    struct stat st;
    if (lstat(src, &st) != 0) return -1;
    if (!S_ISDIR(st.st_mode)) return link(src, dst);
    if (mkdir(dst, st.st_mode & 07777) != 0) return -1;
    DIR *d = opendir(src);
    if (!d) return -1;
    int rc = 0;
    struct dirent *e;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        char a[ENTRY_PATH], b[ENTRY_PATH];
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (sb_path_join(a, sizeof a, src, e->d_name) ||
            sb_path_join(b, sizeof b, dst, e->d_name)) {
            errno = ENAMETOOLONG;
            rc = -1;
        } else {
            rc = sbi_ot_link_tree(a, b);
        }
    }
    int e2 = errno;
    closedir(d);
    errno = e2;
    return rc;
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *f)
{
    (void)st;
    (void)flag;
    (void)f;
    return remove(path) != 0 && errno != ENOENT ? -1 : 0;
}

int sbi_ot_remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
    return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* A folder of ours beside DIR (a staging folder, or the old set after the swap): what in it is
 * not sabot's goes back into DIR when DIR lacks it (a file put into DIR during the swap); the
 * rest is removed. */
void sbi_ot_retire_tree(const char *tree, const char *dir)
{
    strlist ours = {0}, theirs = {0};
    if (sbi_ot_classify(tree, &ours, &theirs) == 0) {
        for (size_t i = 0; i < theirs.n; i++) {
            char src[ENTRY_PATH], dst[ENTRY_PATH];
            if (sb_path_join(src, sizeof src, tree, theirs.v[i]) == SB_OK &&
                sb_path_join(dst, sizeof dst, dir, theirs.v[i]) == SB_OK && !sb_path_exists(dst))
                rename(src, dst);
        }
    }
    sbi_ot_list_free(&ours);
    sbi_ot_list_free(&theirs);
    sbi_ot_remove_tree(tree);
}

/* 1 when entry name of the parent is ".BASE" + tag + digits. */
static int is_beside(const char *name, const char *base, const char *tag)
{
    size_t nb = strlen(base), nt = strlen(tag);
    if (name[0] != '.' || strncmp(name + 1, base, nb) || strncmp(name + 1 + nb, tag, nt)) return 0;
    const char *d = name + 1 + nb + nt;
    if (!*d) return 0;
    for (; *d; d++)
        if (*d < '0' || *d > '9') return 0;
    return 1;
}

/* Calls fn on each folder beside DIR that a command left (tag: STAGE_TAG or OLD_TAG); fn
 * returns non-zero to stop. */
static void each_beside(const char *parent, const char *base, const char *tag,
                        int (*fn)(const char *path, void *ctx), void *ctx)
{
    DIR *d = opendir(parent);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        char p[ENTRY_PATH];
        if (is_beside(e->d_name, base, tag) && sb_path_join(p, sizeof p, parent, e->d_name) == 0 &&
            fn(p, ctx))
            break;
    }
    closedir(d);
}

/* The temporary of DIR's manifest that a command killed while it wrote it left. */
void sbi_ot_remove_manifest_tmp(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    size_t n = strlen(SB_OUTSET_MANIFEST ".tmp.");
    while ((e = readdir(d)) != NULL) {
        char p[ENTRY_PATH];
        if (!strncmp(e->d_name, SB_OUTSET_MANIFEST ".tmp.", n) && e->d_name[n] &&
            strspn(e->d_name + n, "0123456789") == strlen(e->d_name + n) &&
            sb_path_join(p, sizeof p, dir, e->d_name) == SB_OK)
            unlink(p);
    }
    closedir(d);
}

static int retire_cb(const char *path, void *dir)
{
    sbi_ot_retire_tree(path, dir);
    return 0;
}

void sbi_ot_retire_beside(const char *parent, const char *base, const char *dir)
{
    each_beside(parent, base, STAGE_TAG, retire_cb, (void *)dir);
    each_beside(parent, base, OLD_TAG, retire_cb, (void *)dir);
}

static int restore_cb(const char *path, void *dir)
{
    return rename(path, (const char *)dir) == 0;
}

void sbi_ot_restore_beside(const char *parent, const char *base, const char *dir)
{
    each_beside(parent, base, OLD_TAG, restore_cb, (void *)dir);
}

typedef struct held_ctx {
    char *pid;
    size_t len;
    int held;
} held_ctx;

/* The lock of a folder beside DIR held: its holder's pid into the context. */
static int held_cb(const char *path, void *ctx)
{
    held_ctx *h = ctx;
    char p[ENTRY_PATH];
    if (sb_path_join(p, sizeof p, path, SB_OUTSET_LOCK)) return 0;
    int fd = open(p, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return 0;
    if (flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
        ssize_t r = pread(fd, h->pid, h->len - 1, 0);
        h->pid[r > 0 ? r : 0] = '\0';
        h->pid[strcspn(h->pid, "\n")] = '\0';
        h->held = 1;
    }
    close(fd); /* a lock taken here goes with it */
    return h->held;
}

int sbi_ot_beside_held(const char *parent, const char *base, char *pid, size_t len)
{
    held_ctx h = {pid, len, 0};
    pid[0] = '\0';
    each_beside(parent, base, OLD_TAG, held_cb, &h);
    return h.held;
}

/* ---- the swap ---- */

/* .BASE.TAG.PID beside path (path has no trailing '/'). */
int sbi_ot_beside_path(char *buf, size_t len, const char *path, const char *tag)
{
    const char *slash = strrchr(path, '/');
    int w = slash ? snprintf(buf, len, "%.*s/.%s%s%ld", (int)(slash - path), path, slash + 1, tag,
                             (long)getpid())
                  : snprintf(buf, len, ".%s%s%ld", path, tag, (long)getpid());
    return w >= 0 && (size_t)w < len ? SB_OK : SB_ERR_INPUT;
}

int sb_outset_swap(const char *a, const char *b, int exchange, char *old, size_t oldlen, char *err,
                   size_t errlen)
{
#ifdef SYS_renameat2
    if (exchange) {
        if (syscall(SYS_renameat2, AT_FDCWD, b, AT_FDCWD, a, EXCHANGE_FLAG) == 0)
            return sb_path_copy(old, oldlen, b);
        if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
            return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot put the new outputs in place: %s", a,
                           strerror(errno));
    }
#else
    (void)exchange;
#endif
    if (sbi_ot_beside_path(old, oldlen, a, OLD_TAG) != SB_OK)
        return sb_path_too_long(err, errlen, a, oldlen - 32);
    if (rename(a, old) != 0)
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot move the old outputs aside: %s", a,
                       strerror(errno));
    if (rename(b, a) != 0) {
        int e = errno;
        rename(old, a);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot put the new outputs in place: %s", a,
                       strerror(e));
    }
    return SB_OK;
}

/* ---- small helpers ---- */

void sbi_ot_fsync_dir(const char *path)
{
    int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    fsync(fd);
    close(fd);
}

int sbi_ot_matches(const char *name, const char *const *names)
{
    for (size_t i = 0; names && names[i]; i++)
        if (fnmatch(names[i], name, 0) == 0) return 1;
    return 0;
}
