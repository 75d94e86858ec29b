/* test_outfile.c: the one output-file writer (outfile.h).  Each case checks
 * the file system afterwards with plain stat/readdir/read, independently of
 * outfile's own view: what is there, what kind of file, what it holds. */
#include "outfile.h"
#include "testlib.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n;
}

static int slurp(const char *path, char *buf, size_t cap)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return -1;
    ssize_t n = read(fd, buf, cap - 1);
    close(fd);
    if (n < 0)
        return -1;
    buf[n] = 0;
    return (int)n;
}

static int write_text(const char *path, const char *text)
{
    struct outfile o;
    if (outfile_open(&o, path) != 0)
        return -1;
    fputs(text, o.f);
    return outfile_commit(&o);
}

TEST(outfile_regular_whole_or_nothing)
{
    char dir[] = "/tmp/rattle-outfile-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256], buf[64];
    snprintf(path, sizeof path, "%s/a.txt", dir);
    CHECK_INT(write_text(path, "one\n"), 0);
    CHECK_INT(slurp(path, buf, sizeof buf), 4);
    CHECK(strcmp(buf, "one\n") == 0);
    CHECK_INT(count_entries(dir), 1); /* no temporary left */

    /* replacing keeps the file's mode */
    CHECK_INT(chmod(path, 0640), 0);
    CHECK_INT(write_text(path, "two\n"), 0);
    struct stat st;
    CHECK_INT(stat(path, &st), 0);
    CHECK_INT((int)(st.st_mode & 0777), 0640);
    CHECK_INT(slurp(path, buf, sizeof buf), 4);
    CHECK(strcmp(buf, "two\n") == 0);

    /* abort: the old content stays, the temporary goes */
    struct outfile o;
    CHECK_INT(outfile_open(&o, path), 0);
    fputs("partial", o.f);
    fflush(o.f);
    CHECK_INT(count_entries(dir), 2);
    outfile_abort(&o);
    CHECK_INT(count_entries(dir), 1);
    CHECK_INT(slurp(path, buf, sizeof buf), 4);

    /* a missing directory and an empty name fail with ENOENT */
    snprintf(path, sizeof path, "%s/no/such/x.txt", dir);
    errno = 0;
    CHECK_INT(outfile_open(&o, path), -1);
    CHECK_INT(errno, ENOENT);
    CHECK_INT(outfile_open(&o, ""), -1);
    /* a directory: EISDIR */
    CHECK_INT(outfile_open(&o, dir), -1);
    CHECK_INT(errno, EISDIR);

    /* the rename fails (a non-empty directory appears at the target after
     * open): the temporary is removed */
    char sub[300], inner[320];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    CHECK_INT(outfile_open(&o, sub), 0);
    CHECK_INT(mkdir(sub, 0700), 0);
    snprintf(inner, sizeof inner, "%s/keep", sub);
    CHECK_INT(write_text(inner, "k"), 0);
    fputs("x", o.f);
    CHECK_INT(outfile_commit(&o), -1);
    CHECK(errno != 0);
    CHECK_INT(count_entries(dir), 2); /* a.txt and sub only */
    unlink(inner);
    rmdir(sub);
    snprintf(path, sizeof path, "%s/a.txt", dir);
    unlink(path);
    CHECK_INT(rmdir(dir), 0);
}

TEST(outfile_symlink_followed)
{
    char dir[] = "/tmp/rattle-outfile-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char target[256], link[256], sub[256], buf[64];
    snprintf(sub, sizeof sub, "%s/real", dir);
    CHECK_INT(mkdir(sub, 0700), 0);
    snprintf(target, sizeof target, "%s/real/t.txt", dir);
    snprintf(link, sizeof link, "%s/l.txt", dir);
    CHECK_INT(symlink("real/t.txt", link), 0); /* dangling, relative */
    CHECK_INT(write_text(link, "via link\n"), 0);
    struct stat st;
    CHECK_INT(lstat(link, &st), 0);
    CHECK(S_ISLNK(st.st_mode)); /* the link stays a link */
    CHECK_INT(slurp(target, buf, sizeof buf), 9);
    CHECK(strcmp(buf, "via link\n") == 0);
    CHECK_INT(write_text(link, "again\n"), 0);
    CHECK_INT(lstat(link, &st), 0);
    CHECK(S_ISLNK(st.st_mode));
    CHECK_INT(slurp(target, buf, sizeof buf), 6);
    CHECK_INT(count_entries(sub), 1);
    CHECK_INT(count_entries(dir), 2);
    CHECK_INT(outfile_same(link, target), 1);
    unlink(link);
    unlink(target);
    rmdir(sub);
    CHECK_INT(rmdir(dir), 0);
}

TEST(outfile_fifo_and_devices_written_through)
{
    char dir[] = "/tmp/rattle-outfile-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char fifo[256], buf[64];
    snprintf(fifo, sizeof fifo, "%s/pipe", dir);
    CHECK_INT(mkfifo(fifo, 0600), 0);
    int rd = open(fifo, O_RDONLY | O_NONBLOCK); /* a reader, so the writer's open returns */
    CHECK(rd >= 0);
    CHECK_INT(write_text(fifo, "through\n"), 0);
    ssize_t n = read(rd, buf, sizeof buf - 1);
    CHECK_INT((int)n, 8);
    close(rd);
    struct stat st;
    CHECK_INT(lstat(fifo, &st), 0);
    CHECK(S_ISFIFO(st.st_mode)); /* not replaced by a regular file */
    CHECK_INT(count_entries(dir), 1);

    /* device nodes in a private directory (not the real /dev): a copy of
     * /dev/null (1,3) stays a device; a copy of /dev/full (1,7) reports
     * ENOSPC at commit.  Needs root (mknod); skipped otherwise. */
    char dnull[256], dfull[256];
    snprintf(dnull, sizeof dnull, "%s/null", dir);
    snprintf(dfull, sizeof dfull, "%s/full", dir);
    if (mknod(dnull, S_IFCHR | 0666, makedev(1, 3)) == 0 &&
        mknod(dfull, S_IFCHR | 0666, makedev(1, 7)) == 0) {
        CHECK_INT(write_text(dnull, "gone\n"), 0);
        CHECK_INT(lstat(dnull, &st), 0);
        CHECK(S_ISCHR(st.st_mode));
        errno = 0;
        struct outfile o;
        CHECK_INT(outfile_open(&o, dfull), 0);
        for (int i = 0; i < 10000; i++)
            fputs("no space here\n", o.f);
        CHECK_INT(outfile_commit(&o), -1);
        CHECK_INT(errno, ENOSPC);
        CHECK_INT(lstat(dfull, &st), 0);
        CHECK(S_ISCHR(st.st_mode));
        CHECK_INT(count_entries(dir), 3);
        unlink(dnull);
        unlink(dfull);
    } else {
        printf("note: mknod not permitted: device-node cases skipped\n");
    }
    unlink(fifo);
    CHECK_INT(rmdir(dir), 0);
}

TEST(outfile_check_and_same)
{
    const char *why = 0;
    CHECK_INT(outfile_check("-", &why), 0);
    CHECK_INT(outfile_check("", &why), -1);
    CHECK(why && strstr(why, "empty"));
    CHECK_INT(outfile_check("/tmp", &why), -1);
    CHECK(why && strstr(why, "directory"));
    CHECK_INT(outfile_check("/nonexistent-rattle/x.txt", &why), -1);
    CHECK(why && strstr(why, "no such directory"));
    CHECK_INT(outfile_check("/tmp/rattle-new-file.txt", &why), 0);
    CHECK_INT(outfile_same("-", "-"), 1);
    CHECK_INT(outfile_same("-", "x"), 0);
    CHECK_INT(outfile_same("/tmp/rattle-a.txt", "/tmp/../tmp/rattle-a.txt"), 1);
    CHECK_INT(outfile_same("/tmp/rattle-a.txt", "/tmp/rattle-b.txt"), 0);
    CHECK_INT(outfile_same("/dev/null", "/dev/null"), 1);
}
