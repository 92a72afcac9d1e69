/* fsutil.c: atomic result files and output folders (see fsutil.h). */
#include "core/fsutil.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int sb_atomic_open(sb_atomic_file *af, const char *path, char *err, size_t errlen)
{
    snprintf(af->path, sizeof af->path, "%s", path);
    snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld", path, (long)getpid());
    af->f = fopen(af->tmp, "w");
    if (!af->f)
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write: %s", af->tmp, strerror(errno));
    return SB_OK;
}

int sb_atomic_close(sb_atomic_file *af, char *err, size_t errlen)
{
    if (!af->f) return sb_fail(err, errlen, SB_ERR_IO, "%s: not open", af->path);
    int bad = fflush(af->f) != 0 || ferror(af->f);
    if (!bad) bad = fsync(fileno(af->f)) != 0;
    bad |= fclose(af->f) != 0;
    af->f = NULL;
    if (bad || rename(af->tmp, af->path) != 0) {
        int e = errno;
        unlink(af->tmp);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write: %s", af->path, strerror(e));
    }
    return SB_OK;
}

void sb_atomic_abort(sb_atomic_file *af)
{
    if (af->f) {
        fclose(af->f);
        af->f = NULL;
    }
    unlink(af->tmp);
}

int sb_mkdir_p(const char *dir, char *err, size_t errlen)
{
    char buf[1024];
    size_t n = strlen(dir);
    if (n == 0 || n >= sizeof buf) return sb_fail(err, errlen, SB_ERR_IO, "bad folder name");
    memcpy(buf, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot create folder: %s", buf,
                               strerror(errno));
            buf[i] = c;
        }
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return sb_fail(err, errlen, SB_ERR_IO, "%s: not a folder", dir);
    return SB_OK;
}

int sb_path_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

void sb_path_join(char *buf, size_t buflen, const char *dir, const char *name)
{
    size_t n = strlen(dir);
    if (n > 0 && dir[n - 1] == '/')
        snprintf(buf, buflen, "%s%s", dir, name);
    else
        snprintf(buf, buflen, "%s/%s", dir, name);
}

/* "NAME.tmp.DIGITS" */
static int is_tmp_name(const char *n)
{
    const char *t = strstr(n, ".tmp.");
    if (!t) return 0;
    t += 5;
    if (!*t) return 0;
    for (; *t; t++)
        if (!isdigit((unsigned char)*t)) return 0;
    return 1;
}

static int remove_tmp_in(const char *dir, int depth)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        char p[1100];
        sb_path_join(p, sizeof p, dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
            if (depth > 0) n += remove_tmp_in(p, depth - 1);
        } else if (S_ISREG(st.st_mode) && is_tmp_name(e->d_name) && unlink(p) == 0) {
            n++;
        }
    }
    closedir(d);
    return n;
}

int sb_remove_stale_tmp(const char *dir)
{
    return remove_tmp_in(dir, 1);
}

char *sb_read_file(const char *path, size_t max_bytes, size_t *len, char *err, size_t errlen)
{
    if (len) *len = 0;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        sb_fail(err, errlen, SB_ERR_IO, "%s: error: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        sb_fail(err, errlen, SB_ERR_INPUT,
                "%s: error: not a regular file (a FIFO, device, socket or folder is not read; "
                "allowed: a regular file)",
                path);
        close(fd);
        return NULL;
    }
    if ((unsigned long long)st.st_size > (unsigned long long)max_bytes) {
        sb_fail(err, errlen, SB_ERR_INPUT,
                "%s: error: file too large: %lld bytes (allowed: at most %zu bytes)", path,
                (long long)st.st_size, max_bytes);
        close(fd);
        return NULL;
    }
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        if (n == cap) { /* the file grew while we read it */
            if (n > max_bytes) break;
            char *b = realloc(buf, 2 * cap + 1);
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
        ssize_t r = read(fd, buf + n, cap - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            sb_fail(err, errlen, SB_ERR_IO, "%s: error: cannot read: %s", path, strerror(errno));
            free(buf);
            close(fd);
            return NULL;
        }
        if (r == 0) break;
        n += (size_t)r;
    }
    close(fd);
    if (!buf) {
        sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", path);
        return NULL;
    }
    if (n > max_bytes) {
        sb_fail(err, errlen, SB_ERR_INPUT, "%s: error: file too large (allowed: at most %zu bytes)",
                path, max_bytes);
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    if (len) *len = n;
    return buf;
}

char *sb_read_text(const char *path, char *err, size_t errlen)
{
    return sb_read_file(path, SB_INPUT_MAX_BYTES, NULL, err, errlen);
}

void sb_dirname(const char *path, char *dir, size_t len)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, len, ".");
    else if (slash == path)
        snprintf(dir, len, "/");
    else
        snprintf(dir, len, "%.*s", (int)(slash - path), path);
}

void sb_stem(const char *path, char *out, size_t len)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    const char *dot = strrchr(b, '.');
    size_t n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
    snprintf(out, len, "%.*s", (int)n, b);
}

int sb_safe_name(const char *s)
{
    static const char *const reserved[] = {"campaign.csv", "journal.jsonl",  "history.csv",
                                           "pareto.csv",   "baselines.csv",  "summary.json",
                                           "best.yaml",    "trajectory.csv", NULL};
    size_t n = strlen(s);
    if (n == 0 || n > 128 || s[0] == '.') return 0;
    for (const char *c = s; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '.' && *c != '_' && *c != '-') return 0;
    for (int i = 0; reserved[i]; i++)
        if (!strcmp(s, reserved[i])) return 0;
    return 1;
}
