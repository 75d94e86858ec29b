/* relay: a slow terminal link for the benchmarks (tests/bench/bench_slowlink.sh).
 *
 *   relay BYTES_PER_S COMMAND [ARGS...]
 *
 * Runs COMMAND on a new pseudo-terminal and copies what it writes to our
 * stdout at most BYTES_PER_S bytes per second (a token bucket refilled
 * every TICK, at most one TICK's worth of burst), reading the pty only as
 * fast as that: what COMMAND writes beyond it waits in the pty's queue, so
 * its writes block as they would behind a slow SSH link.  Keys typed on
 * our stdin go to COMMAND at once (the upstream is not limited).  Window
 * size changes are passed on.  Exits with COMMAND's status (128 + N if a
 * signal ended it).  Total bytes carried are written to the file named by
 * $RELAY_LOG, if set, as "bytes seconds".
 *
 * Only for measuring: POSIX pty calls (posix_openpt), no error recovery
 * beyond giving up with a message. */
#define _XOPEN_SOURCE 700
#define _DEFAULT_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#define TICK 0.01 /* s: bucket granularity */

static volatile sig_atomic_t winch = 1;
static void on_winch(int s) { (void)s; winch = 1; }

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: relay BYTES_PER_S COMMAND [ARGS...]\n");
        return 2;
    }
    double rate = atof(argv[1]);
    if (!(rate > 0)) {
        fprintf(stderr, "relay: rate must be > 0\n");
        return 2;
    }
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    if (m < 0 || grantpt(m) || unlockpt(m)) {
        perror("relay: pty");
        return 1;
    }
    const char *sname = ptsname(m);
    struct winsize ws;
    int have_ws = ioctl(STDIN_FILENO, TIOCGWINSZ, &ws) == 0;
    pid_t pid = fork();
    if (pid < 0) {
        perror("relay: fork");
        return 1;
    }
    if (pid == 0) {
        setsid();
        int s = open(sname, O_RDWR);
        if (s < 0)
            _exit(127);
        ioctl(s, TIOCSCTTY, 0);
        if (have_ws)
            ioctl(s, TIOCSWINSZ, &ws);
        dup2(s, 0);
        dup2(s, 1);
        dup2(s, 2);
        if (s > 2)
            close(s);
        close(m);
        execvp(argv[2], argv + 2);
        _exit(127);
    }
    struct termios saved, raw;
    int tty = tcgetattr(STDIN_FILENO, &saved) == 0;
    if (tty) {
        raw = saved;
        cfmakeraw(&raw);
        tcsetattr(STDIN_FILENO, TCSANOW, &raw);
    }
    signal(SIGWINCH, on_winch);
    double bucket = 0, t = now(), t_start = t;
    long long carried = 0;
    int status = 0, done = 0;
    char buf[4096];
    while (!done) {
        if (winch) {
            winch = 0;
            if (ioctl(STDIN_FILENO, TIOCGWINSZ, &ws) == 0)
                ioctl(m, TIOCSWINSZ, &ws);
        }
        double n = now();
        bucket += (n - t) * rate;
        if (bucket > rate * TICK)
            bucket = rate * TICK;
        t = n;
        int can = bucket >= 1;
        struct pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {m, (short)(can ? POLLIN : 0), 0}};
        int wait_ms = can ? 100 : (int)(1000 * (1 - bucket) / rate) + 1;
        if (poll(fds, 2, wait_ms) < 0 && errno != EINTR)
            break;
        if (fds[0].revents & POLLIN) {
            ssize_t k = read(STDIN_FILENO, buf, sizeof buf);
            if (k > 0 && write(m, buf, (size_t)k) < 0)
                break;
        }
        if (can && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
            size_t want = bucket < sizeof buf ? (size_t)bucket : sizeof buf;
            ssize_t k = read(m, buf, want ? want : 1);
            if (k > 0) {
                bucket -= (double)k;
                carried += k;
                for (ssize_t off = 0; off < k;) {
                    ssize_t w = write(STDOUT_FILENO, buf + off, (size_t)(k - off));
                    if (w <= 0)
                        break;
                    off += w;
                }
            } else {
                done = 1; /* EIO: the slave side is closed */
            }
        }
        if (waitpid(pid, &status, WNOHANG) == pid) {
            /* carry what is left, at the same pace */
            for (;;) {
                ssize_t k = read(m, buf, (size_t)(rate * TICK) + 1);
                if (k <= 0)
                    break;
                carried += k;
                if (write(STDOUT_FILENO, buf, (size_t)k) < 0)
                    break;
                usleep((useconds_t)(1e6 * (double)k / rate));
            }
            pid = -1;
            done = 1;
        }
    }
    if (pid > 0)
        waitpid(pid, &status, 0);
    if (tty)
        tcsetattr(STDIN_FILENO, TCSANOW, &saved);
    const char *log = getenv("RELAY_LOG");
    if (log) {
        FILE *f = fopen(log, "w");
        if (f) {
            fprintf(f, "%lld %.3f\n", carried, now() - t_start);
            fclose(f);
        }
    }
    if (WIFSIGNALED(status))
        return 128 + WTERMSIG(status);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}
