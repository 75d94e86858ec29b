/* outfile.c: whole-or-nothing output files with write-through for devices,
 * FIFOs and stdout; the rules are in include/outfile.h. */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "xalloc.h"

#define LINK_MAX_DEPTH 40 /* the kernel's own limit (ELOOP beyond) */

/* The final target of path: symlinks followed, also a dangling one (whose
 * target is a new file).  Allocated; NULL with errno on a loop. */
static char *resolve(const char *path)
{
    char *cur = xstrdup(path);
    for (int depth = 0; depth < LINK_MAX_DEPTH; depth++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
            return cur;
        char buf[PATH_MAX];
        ssize_t n = readlink(cur, buf, sizeof buf - 1);
        if (n < 0) {
            free(cur);
            return 0;
        }
        buf[n] = 0;
        char *next;
        const char *slash = strrchr(cur, '/');
        if (buf[0] == '/' || !slash) {
            next = xstrdup(buf);
        } else {
            size_t dl = (size_t)(slash - cur) + 1, bl = (size_t)n;
            next = xmalloc(dl + bl + 1);
            memcpy(next, cur, dl);
            memcpy(next + dl, buf, bl + 1);
        }
        free(cur);
        cur = next;
    }
    free(cur);
    errno = ELOOP;
    return 0;
}

/* The directory part of path ("." if none), allocated. */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return xstrdup(".");
    if (slash == path)
        return xstrdup("/");
    size_t n = (size_t)(slash - path);
    char *d = xmalloc(n + 1);
    memcpy(d, path, n);
    d[n] = 0;
    return d;
}

int outfile_check(const char *path, const char **why)
{
    static const char *const r_empty = "empty file name", *const r_dir = "is a directory",
                             *const r_nodir = "no such directory",
                             *const r_nowrite = "directory not writable",
                             *const r_loop = "too many symbolic links",
                             *const r_perm = "not writable";
    if (!path || !*path) {
        *why = r_empty;
        return -1;
    }
    if (!strcmp(path, "-"))
        return 0;
    struct stat st;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            *why = r_dir;
            return -1;
        }
        if (!S_ISREG(st.st_mode)) /* written through: must be writable itself */
            return access(path, W_OK) == 0 ? 0 : (*why = r_perm, -1);
    }
    char *target = resolve(path);
    if (!target) {
        *why = r_loop;
        return -1;
    }
    size_t tl = strlen(target);
    if (tl && target[tl - 1] == '/') {
        free(target);
        *why = r_dir;
        return -1;
    }
    char *dir = dir_of(target);
    free(target);
    int rc = 0;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        rc = -1, *why = r_nodir;
    else if (access(dir, W_OK | X_OK) != 0)
        rc = -1, *why = r_nowrite;
    free(dir);
    return rc;
}

int outfile_same(const char *a, const char *b)
{
    if (!a || !b)
        return 0;
    int da = !strcmp(a, "-"), db = !strcmp(b, "-");
    if (da || db)
        return da && db;
    struct stat sa, sb;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    /* not both there yet: the same resolved name in the same directory */
    char *ra = resolve(a), *rb = resolve(b);
    int same = 0;
    if (ra && rb) {
        const char *ba = strrchr(ra, '/'), *bb = strrchr(rb, '/');
        ba = ba ? ba + 1 : ra;
        bb = bb ? bb + 1 : rb;
        if (!strcmp(ba, bb)) {
            char *xa = dir_of(ra), *xb = dir_of(rb);
            same = stat(xa, &sa) == 0 && stat(xb, &sb) == 0 && sa.st_dev == sb.st_dev &&
                   sa.st_ino == sb.st_ino;
            free(xa);
            free(xb);
        }
    }
    free(ra);
    free(rb);
    return same;
}

int outfile_open(struct outfile *o, const char *path)
{
    memset(o, 0, sizeof *o);
    if (!path || !*path) {
        errno = ENOENT;
        return -1;
    }
    if (!strcmp(path, "-")) {
        o->f = stdout;
        o->is_stdout = 1;
        o->path = xstrdup(path);
        return 0;
    }
    struct stat st;
    int exists = stat(path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        errno = EISDIR;
        return -1;
    }
    if (exists && !S_ISREG(st.st_mode)) { /* device, FIFO, socket: write through */
        int fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
        if (fd < 0)
            return -1;
        FILE *f = fdopen(fd, "w");
        if (!f) {
            int e = errno;
            close(fd);
            errno = e;
            return -1;
        }
        o->f = f;
        o->path = xstrdup(path);
        return 0;
    }
    char *target = resolve(path);
    if (!target)
        return -1;
    size_t tl = strlen(target);
    const char *slash = strrchr(target, '/');
    const char *base = slash ? slash + 1 : target;
    if (!tl || !*base) {
        free(target);
        errno = EISDIR;
        return -1;
    }
    size_t dirlen = slash ? (size_t)(slash - target) + 1 : 0;
    size_t n = dirlen + strlen(base) + 16;
    char *tmp = xmalloc(n);
    snprintf(tmp, n, "%.*s.%s.tmp.XXXXXX", (int)dirlen, target, base);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        free(tmp);
        free(target);
        errno = e;
        return -1;
    }
    /* mkstemp makes 0600: a new file gets the usual 0666 & ~umask, a
     * replaced one keeps its mode */
    mode_t mode;
    if (exists) {
        mode = st.st_mode & 07777;
    } else {
        mode_t um = umask(0);
        umask(um);
        mode = 0666 & ~um;
    }
    (void)fchmod(fd, mode); /* not fatal: the file stays private */
    FILE *f = fdopen(fd, "w");
    if (!f) {
        int e = errno;
        close(fd);
        unlink(tmp);
        free(tmp);
        free(target);
        errno = e;
        return -1;
    }
    o->f = f;
    o->path = target;
    o->tmp = tmp;
    return 0;
}

int outfile_commit(struct outfile *o)
{
    if (!o->f) {
        errno = EBADF;
        return -1;
    }
    int bad = 0, e = 0;
    errno = 0;
    if (fflush(o->f) != 0 || ferror(o->f))
        bad = 1, e = errno ? errno : EIO;
    if (o->is_stdout) {
        if (bad)
            clearerr(o->f);
    } else {
        if (!bad && o->tmp && fsync(fileno(o->f)) != 0 && errno != EINVAL)
            bad = 1, e = errno;
        if (fclose(o->f) != 0 && !bad)
            bad = 1, e = errno ? errno : EIO;
        if (!bad && o->tmp && rename(o->tmp, o->path) != 0)
            bad = 1, e = errno;
        if (bad && o->tmp)
            unlink(o->tmp);
    }
    free(o->tmp);
    free(o->path);
    memset(o, 0, sizeof *o);
    errno = e;
    return bad ? -1 : 0;
}

void outfile_abort(struct outfile *o)
{
    if (o->f && !o->is_stdout) {
        fclose(o->f);
        if (o->tmp)
            unlink(o->tmp);
    }
    free(o->tmp);
    free(o->path);
    memset(o, 0, sizeof *o);
}
