/* outfile: the one way rattle writes an output file (src/util/outfile.c),
 * used by the command line (basin, merge, uncertainty, snapshot) and by the
 * explorer's snapshot key.
 *
 * WHAT IS WRITTEN WHERE.  A regular file (or a path that does not exist
 * yet) is written whole or not at all: into a temporary ".NAME.tmp.XXXXXX"
 * in the target's directory, flushed, fsync'ed and renamed over the target
 * on commit, removed on abort or failure.  A symbolic link is followed to
 * its final target, and the temporary goes into that target's directory,
 * so the link stays a link and its target gets the data.  Anything else
 * that exists (a character or block device, a FIFO, a socket, /dev/stdout)
 * is opened and written through: it cannot be replaced by rename, and must
 * not be.  "-" is stdout (written through).  A new file gets mode 0666 &
 * ~umask; a replaced regular file keeps its mode.
 *
 * ERRORS.  Every function returning int returns 0, or -1 with errno set;
 * on failure no temporary file is left behind.  A write error on a device
 * (ENOSPC on /dev/full) shows at commit, which flushes.
 *
 * SIGNALS.  Nothing here handles signals: the caller blocks the signals
 * that end the process while a temporary exists outside cancellable work
 * (cli_sig_hold in cli.h), so none is left behind.
 */
#ifndef RATTLE_OUTFILE_H
#define RATTLE_OUTFILE_H

#include <stdio.h>

struct outfile {
    FILE *f;        /* write here between open and commit */
    char *path;     /* the target (a symlink resolved) */
    char *tmp;      /* the temporary, NULL when written through */
    int is_stdout;  /* "-": f is stdout, never closed */
};

/* Opens path for writing as described above.  0, or -1 with errno (EISDIR
 * for a directory, ENOENT for an empty path or a missing directory). */
int outfile_open(struct outfile *o, const char *path);
/* Flushes, checks every write, closes (not stdout) and renames the
 * temporary onto the target.  0, or -1 with errno; the temporary is gone. */
int outfile_commit(struct outfile *o);
/* Closes and removes the temporary (written-through data stays). */
void outfile_abort(struct outfile *o);

/* Checks, before any work, that path could be opened: 0, or -1 and *why a
 * static phrase ("is a directory", "empty file name", "no such
 * directory", "directory not writable").  "-" is fine. */
int outfile_check(const char *path, const char **why);

/* 1 if a and b name the same file (the same existing inode, or the same
 * resolved path for files not there yet; "-" only equals "-"), else 0. */
int outfile_same(const char *a, const char *b);

#endif
