/* fsutil.c: atomic result files, output folders, paths and the capped reader (see fsutil.h). */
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
    af->f = NULL;
    af->buf = NULL;
    af->len = 0;
    af->tmp[0] = '\0';
    if (sb_path_copy(af->path, sizeof af->path, path) != SB_OK ||
        snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld", path, (long)getpid()) >=
            (int)sizeof af->tmp)
        return sb_path_too_long(err, errlen, path, sizeof af->path - 1);
    af->f = open_memstream(&af->buf, &af->len);
    if (!af->f) return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", path);
    return SB_OK;
}

int sb_write_all(int fd, const void *buf, size_t len)
{
    const char *p = buf;
    while (len > 0) {
        ssize_t w = write(fd, p, len);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) return -1;
        if (w == 0) {
            errno = EIO;
            return -1;
        }
        p += w;
        len -= (size_t)w;
    }
    return 0;
}

/* The text of af to its temporary file, synced and closed: 0, or -1 with errno. */
static int write_tmp(const sb_atomic_file *af)
{
    int fd = open(af->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return -1;
    int bad = sb_write_all(fd, af->buf, af->len) != 0 || fsync(fd) != 0;
    int e = errno;
    if (close(fd) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    errno = e;
    return bad ? -1 : 0;
}

int sb_atomic_close(sb_atomic_file *af, char *err, size_t errlen)
{
    if (!af->f) return sb_fail(err, errlen, SB_ERR_IO, "%s: not open", af->path);
    int bad = ferror(af->f) != 0;
    bad |= fclose(af->f) != 0; /* a memory stream fails only without memory */
    af->f = NULL;
    int rc = SB_OK;
    if (bad) {
        rc = sb_fail(err, errlen, SB_ERR_NOMEM, "%s: cannot write: out of memory", af->path);
    } else if (write_tmp(af) != 0 || rename(af->tmp, af->path) != 0) {
        rc = sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write: %s", af->path, strerror(errno));
        unlink(af->tmp);
    }
    free(af->buf);
    af->buf = NULL;
    return rc;
}

void sb_atomic_abort(sb_atomic_file *af)
{
    if (af->f) {
        fclose(af->f);
        af->f = NULL;
    }
    free(af->buf);
    af->buf = NULL;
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

int sb_path_copy(char *buf, size_t buflen, const char *path)
{
    size_t n = strlen(path);
    if (n >= buflen) {
        if (buflen) buf[0] = '\0';
        return SB_ERR_INPUT;
    }
    memcpy(buf, path, n + 1);
    return SB_OK;
}

int sb_path_join(char *buf, size_t buflen, const char *dir, const char *name)
{
    size_t n = strlen(dir);
    int w = n > 0 && dir[n - 1] == '/' ? snprintf(buf, buflen, "%s%s", dir, name)
                                       : snprintf(buf, buflen, "%s/%s", dir, name);
    if (w < 0 || (size_t)w >= buflen) {
        if (buflen) buf[0] = '\0';
        return SB_ERR_INPUT;
    }
    return SB_OK;
}

int sb_path_too_long(char *err, size_t errlen, const char *path, size_t max)
{
    size_t n = strlen(path);
    return sb_fail(err, errlen, SB_ERR_INPUT,
                   "%.60s%s: error: path too long: %zu characters (allowed: at most %zu)", path,
                   n > 60 ? "..." : "", n, max);
}

char *sb_read_file(const char *path, size_t max_bytes, size_t *len, char *err, size_t errlen)
{
    if (len) *len = 0;
    if (strlen(path) >= SB_PATH_MAX) {
        sb_path_too_long(err, errlen, path, SB_PATH_MAX - 1);
        return NULL;
    }
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        sb_fail(err, errlen, SB_ERR_IO, "%s: error: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    struct stat st;
    if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        sb_fail(err, errlen, SB_ERR_INPUT, "%s: error: is a folder, not a file (allowed: a file)",
                path);
        close(fd);
        return NULL;
    }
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

/* snprintf into buf, "" when it does not fit */
static void copy_part(char *buf, size_t len, const char *s, size_t n)
{
    if (n >= len) n = 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
}

void sb_dirname(const char *path, char *dir, size_t len)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        copy_part(dir, len, ".", 1);
    else if (slash == path)
        copy_part(dir, len, "/", 1);
    else
        copy_part(dir, len, path, (size_t)(slash - path));
}

void sb_stem(const char *path, char *out, size_t len)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    const char *dot = strrchr(b, '.');
    copy_part(out, len, b, dot && dot != b ? (size_t)(dot - b) : strlen(b));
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
