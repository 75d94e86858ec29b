/* signals.c: the stop signals of long commands (cli.h): held while
 * temporary files exist, turned into a job cancel while the job runs, so a
 * command stopped by HUP, INT, TERM or QUIT removes its temporaries and
 * exits 128 + the signal number. */
#include "cli.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "canvas.h"
#include "outfile.h"

static const int stop_signals[] = {SIGHUP, SIGINT, SIGTERM, SIGQUIT};
enum { N_STOP = sizeof stop_signals / sizeof stop_signals[0] };

static sigset_t held_before;
static int holding;
static struct sigaction old_actions[N_STOP];
static void (*volatile g_cancel)(void *);
static void *volatile g_ctx;
static volatile sig_atomic_t g_caught;

static void stop_set(sigset_t *s)
{
    sigemptyset(s);
    for (int i = 0; i < N_STOP; i++)
        sigaddset(s, stop_signals[i]);
}

static void on_stop(int sig)
{
    if (!g_caught)
        g_caught = sig;
    void (*cancel)(void *) = g_cancel;
    if (cancel)
        cancel(g_ctx);
}

void cli_sig_hold(void)
{
    sigset_t s;
    stop_set(&s);
    sigprocmask(SIG_BLOCK, &s, &held_before);
    holding = 1;
}

void cli_sig_catch(void (*cancel)(void *ctx), void *ctx)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    stop_set(&sa.sa_mask);
    g_caught = 0;
    g_ctx = ctx;
    g_cancel = cancel;
    for (int i = 0; i < N_STOP; i++) {
        sigaction(stop_signals[i], 0, &old_actions[i]);
        /* nohup's SIGHUP stays ignored; INT and QUIT are caught even when a
         * shell started us in the background with them ignored, as before */
        if (!(stop_signals[i] == SIGHUP && old_actions[i].sa_handler == SIG_IGN))
            sigaction(stop_signals[i], &sa, 0);
    }
    sigset_t s;
    stop_set(&s);
    sigprocmask(SIG_UNBLOCK, &s, 0); /* a signal held so far is caught now */
}

int cli_sig_uncatch(void)
{
    sigset_t s;
    stop_set(&s);
    sigprocmask(SIG_BLOCK, &s, 0);
    for (int i = 0; i < N_STOP; i++)
        sigaction(stop_signals[i], &old_actions[i], 0);
    g_cancel = 0;
    g_ctx = 0;
    return (int)g_caught;
}

void cli_sig_release(void)
{
    if (!holding)
        return;
    holding = 0;
    sigprocmask(SIG_SETMASK, &held_before, 0);
}

int cli_write_picture(const char *cmd, const char *opt, const struct canvas *c, const char *path,
                      int fmt)
{
    struct outfile o;
    int rc = 0;
    cli_sig_hold();
    if (outfile_open(&o, path) != 0) {
        fprintf(stderr, "rattle %s: %s '%s': cannot write: %s\n", cmd, opt, path, strerror(errno));
        rc = 1;
    } else if (canvas_export(c, o.f, (enum canvas_format)fmt) != 0 || outfile_commit(&o) != 0) {
        int e = errno ? errno : EIO;
        outfile_abort(&o);
        fprintf(stderr, "rattle %s: %s '%s': cannot write: %s\n", cmd, opt, path, strerror(e));
        rc = 1;
    }
    cli_sig_release();
    return rc;
}
