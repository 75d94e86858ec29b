/* app.c: the explorer on a terminal (ui_run, include/tui.h).  The only
 * file besides blit.c that calls curses, and only from this (the UI)
 * thread.
 *
 * FRAME LOOP.  poll() on the keyboard, the engine's wake pipe and a
 * self-pipe for signals.  A frame is drawn when something changed (engine
 * data, a key, a resize, a view's background job) and the frame interval
 * (1/--fps) has passed since the last one; for 0.2 s after a key frames
 * may come every UI_EAGER_INTERVAL so the answer to a key shows at once.
 * When nothing changed the timeout is infinite: a paused idle screen
 * sleeps (no CPU).  While waiting for the next frame the wake pipe is not
 * polled (the engine publishes far more often than we draw).
 *
 * BANDWIDTH.  Only changed cells are sent (blit.c).  When the picture
 * changes wholesale every frame (a noisy orbit flat out) that can still
 * exceed what an SSH link should carry, so the loop also keeps a token
 * bucket of bytes (--max-rate, default UI_DEFAULT_RATE_KB KB/s, burst
 * UI_RATE_BURST s): a frame that overspends delays the next one.
 *
 * SLOW LINKS.  The link is measured by how long writes to the terminal
 * block.  The terminal driver queues what we write (a Linux pty takes
 * about 18 KB) and a write returns at once while there is room; when the
 * reader (sshd, a terminal over a slow line) drains slower than we write,
 * the queue fills and a write blocks.  A write blocked when the thread
 * slept in it (a voluntary context switch, getrusage RUSAGE_THREAD; being
 * preempted on a busy machine is involuntary and does not count; where
 * that is not available: when it took LINK_BLOCKED s).  On Linux a
 * blocked writer is let go only when most of the queue has drained, so a
 * blocked refresh stalls this thread for the whole queue (0.5 s at 256
 * kbit/s) and a key typed meanwhile is read late: the budget is there so
 * that this never happens after the measurement.
 *
 * Measuring.  For the first LINK_FLOOD_TIME s, and again after a refresh
 * that blocked, the loop writes padding (NUL bytes, which terminals
 * ignore, as terminfo's padding) at LINK_FLOOD times the cap, in writes of
 * LINK_PAD bytes, besides the frames.  A link slower than that fills; the
 * first blocked padding write sets a mark, frames stop (for LINK_HOLD s at
 * most: a terminal that is only slow to read should not freeze), and at
 * the next blocked one
 * (LINK_PAIR_MIN .. LINK_PAIR_MAX s later) the link has carried exactly
 * the bytes written in between (both writes alike, both end with the same
 * bytes queued): their number over the time between is the link's rate,
 * in real bytes, whatever the queue's size.  Padding that never blocks
 * (for LINK_FLOOD_TIME s): the link carries the cap; no second block
 * (within LINK_PAIR_MAX s or LINK_PAD_GIVEUP bytes): the last estimate
 * stays.  The first measurement takes about a second at 256 kbit/s; a
 * link slower than about 15 kbit/s (whose queue takes longer than
 * LINK_PAIR_MAX to drain) is not measured and gets the cap.
 *
 * The budget then is LINK_SHARE of that rate, starting with a debt of
 * LINK_QUEUE_BYTES so nothing more is sent until the queue has drained,
 * and the bucket holds at most LINK_AHEAD s of the link: the link drains
 * faster than the budget refills, so no more than that of old output is
 * ever queued ahead of a key's answer (the eager frames after a key are
 * held to it too).  Frames count the blitter's estimates, which are
 * higher than what curses writes, so the real share is lower still.
 * While no write blocks the budget grows by LINK_PROBE per second up to
 * LINK_PROBE_CEIL of the measured rate, and after LINK_EST_GROW s there,
 * spending it, without a block, the estimate itself is raised by 10% (a
 * link that got faster is found again, step by step, up to the cap); a
 * refresh that blocks anyway starts a new measurement.  Detail: on a
 * measured slow link a refresh carries at most LINK_SLICE s of link time
 * (rows taken in turn, the status rows first), and the frame that answers
 * a key carries the status rows alone, so the answer -- the status line,
 * the prompt, a message -- never waits behind a frame of plot; the plots
 * still change completely, at fewer frames per second.
 *
 * TERMINAL RESTORE.  Normal quit and every signal whose default action
 * ends the process (TERM_SIGNALS: INT, TERM, HUP, QUIT, USR1, USR2, ALRM,
 * VTALRM, PROF, XCPU, XFSZ): the handler only sets a flag and pokes the
 * self-pipe; the loop ends, endwin() runs, the mouse-off and keypad-off
 * (rmkx) strings are written once more, the engine stops, then the
 * signal is re-raised with its default action, so the parent sees the
 * process killed by it and a shell reports 128 + its number.  A second
 * such signal during that cleanup restores the terminal at once (as for
 * a crash) and _exits with 128 + its number.  Crash signals (SIGSEGV,
 * SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGSYS, SIGTRAP): the handler writes
 * the terminfo strings that turn the mouse off, leave keypad-transmit
 * mode (rmkx), reset attributes, show the cursor and leave the alternate
 * screen, restores the saved termios with tcsetattr (both
 * async-signal-safe), then re-raises.  Out of memory: the xalloc fatal
 * hook calls endwin() before the message is printed.
 *
 * STOP AND CONTINUE.  SIGTSTP (Ctrl-Z) is ours, not ncurses' (installed
 * before initscr, which then keeps it): the loop gives the terminal back
 * (endwin, mouse and keypad off), stops itself with the default action,
 * and when continued (fg) takes the terminal again, switches keypad
 * transmit mode back on (smkx: without it the terminal sends ESC [ A for
 * Up, which would arrive as Esc, [ and A) and the mouse, and repaints
 * everything.  A SIGCONT after a stop by someone else (kill -STOP) does
 * the second half.
 */
#define _GNU_SOURCE /* RUSAGE_THREAD: did a write sleep? */
#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "engine.h"
#include "tui.h"
#include "tui_presets.h"
#include "tui_blit.h"
#include "xalloc.h"

#define UI_EAGER_TIME 0.2      /* s after a key with faster frames */
#define UI_EAGER_INTERVAL 0.01 /* s between frames then */
#define UI_RATE_BURST 0.5      /* s of the byte budget that may be spent at once */
#define LINK_BLOCKED 0.01      /* s: a refresh this slow waited for the link */
#define LINK_PAIR_MIN 0.25     /* s between two blocked writes to measure the rate... */
#define LINK_PAIR_MAX 10.0     /* ...and at most this (a blocked write lasts as long as
                                * the full queue takes to drain: 0.6 s at 256 kbit/s) */
#define LINK_SHARE 0.6         /* of the measured rate we use: the queue stays short */
#define LINK_QUEUE_BYTES 16384.0 /* what the terminal driver holds when full (Linux pty ~18 KB) */
#define LINK_AHEAD 0.06        /* s of link time the budget may send at once: at most this
                                * much old output is queued ahead of a key's answer */
#define LINK_PROBE 0.05        /* budget growth per second while nothing blocks... */
#define LINK_PROBE_CEIL 0.85   /* ...up to this share of the measured rate */
#define LINK_EST_GROW 10.0     /* s at that ceiling, spending it, without a block: trust 10% more */
#define LINK_SPENT 0.9         /* "spending it": this share of the ceiling was written */
#define LINK_FLOOD 1.0         /* measuring, padding is written at this many times the cap... */
#define LINK_FLOOD_TIME 1.0    /* ...for at most this long unless the padding blocks */
#define LINK_PAD 4096          /* bytes per padding write: all the same size, so that two
                                * blocked ones end with the same bytes queued */
#define LINK_PAD_EVERY 0.01    /* s between checks whether padding is due */
#define LINK_HOLD 0.7          /* s after the mark without frames (a pair at 256 kbit/s
                                * takes 0.6 s); after that they count as estimates */
#define LINK_PAD_GIVEUP (4 * LINK_QUEUE_BYTES) /* padding after a mark without another
                                * block: a link slower than the padding would have filled
                                * (the first block was something else); frames resume */
#define LINK_SLICE 0.02        /* s of link time one refresh may take on a slow link */
#define LINK_SLICE_MIN 256     /* bytes: a slice never smaller (a status row) */

/* The output budget: a token bucket of bytes whose rate adapts to the
 * link (SLOW LINKS above).  rate 0: no limit.  Frames count the blitter's
 * estimates, padding its exact bytes. */
struct link {
    double cap;       /* bytes/s, from --max-rate (0: none) */
    double rate;      /* bytes/s allowed now */
    double est;       /* measured link rate, bytes/s; 0: not measured (fast) */
    double bucket, t; /* bytes that may be sent now, as of time t */
    double grown_t;   /* last budget growth */
    double written;   /* all bytes written */
    double mark_t, mark_w; /* end of the last blocked write (mark_t < 0: none) */
    double block_t;   /* time of the last blocked write, or of the last estimate raise... */
    double block_w;   /* ...and the bytes written by then */
    double flood_t;   /* when the measurement began */
    int flood;        /* measuring: padding is written (app_pad) until the pair of blocks */
};

static void link_init(struct link *l, double cap, double now)
{
    memset(l, 0, sizeof *l);
    l->cap = cap;
    l->flood = cap > 0;
    l->rate = cap;
    l->bucket = l->rate * UI_RATE_BURST;
    l->t = l->grown_t = l->flood_t = now;
    l->mark_t = -1;
}

/* The most the bucket holds: on a measured link LINK_AHEAD s of it (the
 * link drains faster than the budget fills, so no more than that is ever
 * queued), else UI_RATE_BURST s of the budget. */
static double link_burst(const struct link *l)
{
    return l->est > 0 && !l->flood ? LINK_AHEAD * l->est : l->rate * UI_RATE_BURST;
}

/* The budget after a measurement (or a measurement given up). */
static void link_settle(struct link *l, double now)
{
    l->flood = 0;
    l->mark_t = -1;
    l->rate = l->est > 0 && (l->cap <= 0 || LINK_SHARE * l->est < l->cap) ? LINK_SHARE * l->est
                                                                          : l->cap;
    l->grown_t = l->block_t = now;
    l->block_w = l->written;
}

/* Refills the bucket up to now, and grows a reduced budget back. */
static void link_refill(struct link *l, double now)
{
    if (l->flood && l->mark_t < 0 && now - l->flood_t >= LINK_FLOOD_TIME)
        link_settle(l, now); /* the padding never blocked: the link carries the cap */
    else if (l->flood && l->mark_t >= 0 &&
             (now - l->mark_t > LINK_PAIR_MAX || l->written - l->mark_w > LINK_PAD_GIVEUP))
        link_settle(l, now); /* no second block: keep what we had */
    if (l->est > 0 && !l->flood && now - l->grown_t >= 1.0) {
        double cap = l->cap > 0 ? l->cap : 1e12;
        double lim = fmin(cap, LINK_PROBE_CEIL * l->est);
        double span = now - l->block_t;
        if (l->rate >= lim && span >= LINK_EST_GROW &&
            l->written - l->block_w >= LINK_SPENT * lim * span) {
            l->est *= 1.1;
            l->block_t = now;
            l->block_w = l->written;
            lim = fmin(cap, LINK_PROBE_CEIL * l->est);
        }
        l->rate = fmin(lim, l->rate * (1 + LINK_PROBE * (now - l->grown_t)));
        l->grown_t = now;
    }
    if (l->rate > 0) {
        l->bucket += (now - l->t) * l->rate;
        if (l->bucket > link_burst(l))
            l->bucket = link_burst(l);
    }
    l->t = now;
}

/* Voluntary context switches of this thread so far (-1: unknown). */
static long sleeps(void)
{
#ifdef RUSAGE_THREAD
    struct rusage ru;
    if (getrusage(RUSAGE_THREAD, &ru) == 0)
        return ru.ru_nvcsw;
#endif
    return -1;
}

/* A write of `bytes` ending at now: blocked (slept, or took too long);
 * spend: a frame (from the budget), not padding. */
static void link_wrote(struct link *l, long bytes, int blocked, int spend, double now)
{
    link_refill(l, now);
    if (spend && l->rate > 0)
        l->bucket -= (double)bytes;
    l->written += (double)bytes;
    if (!blocked)
        return;
    if (spend) { /* a frame: only padding measures (its writes are all alike) */
        if (!l->flood) {
            l->flood = 1;
            l->flood_t = now;
        }
        return;
    }
    /* the link is full: a blocked write ends where the driver lets the
     * writer go on, the same level every time, so between two of them the
     * link carried exactly what was written */
    double gap = now - l->mark_t;
    if (l->mark_t >= 0 && gap >= LINK_PAIR_MIN && gap <= LINK_PAIR_MAX) {
        l->est = (l->written - l->mark_w) / gap;
        link_settle(l, now);
        l->bucket = -LINK_QUEUE_BYTES; /* what may still be queued */
    } else if (l->mark_t < 0 || gap > LINK_PAIR_MAX) {
        /* measure: pad faster than any link that blocks, until the next
         * blocked write (LINK_PAIR_MAX at most) */
        l->mark_t = now;
        l->mark_w = l->written;
        l->flood = 1;
        l->block_t = now;
    }
}

/* Seconds until the budget allows a frame again (0: now). */
static double link_wait(const struct link *l)
{
    return l->rate > 0 && l->bucket < 0 ? -l->bucket / l->rate : 0;
}

/* Bytes one refresh may carry (0: no limit). */
static long link_slice(const struct link *l)
{
    if (!(l->est > 0))
        return 0;
    double s = l->est * LINK_SLICE;
    return s < LINK_SLICE_MIN ? LINK_SLICE_MIN : (long)s;
}

/* Sends the changed cells of c: everything, or on a slow link one slice:
 * the status rows (from row sy), then rows from *next on, in turn, while
 * the slice lasts.  Returns the bytes; *more: rows were left out. */
static long blit_slice(struct ui_blit *b, const struct canvas *c, long slice, int sy,
                       int *next, int *more)
{
    *more = 0;
    if (slice <= 0)
        return ui_blit_draw(b, c);
    int h = canvas_height(c);
    if (sy < 0 || sy > h)
        sy = h;
    long bytes = ui_blit_draw_rows(b, c, sy, h);
    if (*next >= sy)
        *next = 0;
    int start = *next, y = start;
    do {
        if (bytes >= slice) {
            *more = 1;
            break;
        }
        bytes += ui_blit_draw_rows(b, c, y, y + 1);
        y = y + 1 >= sy ? 0 : y + 1;
    } while (y != start);
    *next = y;
    return bytes;
}

static volatile sig_atomic_t got_signal;
static volatile sig_atomic_t got_winch;
static volatile sig_atomic_t got_tstp, got_cont;
static volatile sig_atomic_t curses_on;
static int sig_pipe[2] = {-1, -1};
static struct termios saved_tio;
static int have_tio;
static char restore_seq[256];
static size_t restore_len;

static double mono(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void poke(void)
{
    if (sig_pipe[1] >= 0) {
        char b = 1;
        ssize_t r = write(sig_pipe[1], &b, 1);
        (void)r;
    }
}

static void restore_raw(void);

static void on_term(int sig)
{
    if (got_signal) { /* a second one: the cleanup is stuck, leave now */
        restore_raw();
        _exit(128 + sig);
    }
    got_signal = sig;
    poke();
}

static void on_tstp(int sig)
{
    (void)sig;
    got_tstp = 1;
    poke();
}

static void on_cont(int sig)
{
    (void)sig;
    got_cont = 1;
    poke();
}

static void on_winch(int sig)
{
    (void)sig;
    got_winch = 1;
    poke();
}

/* Async-signal-safe restore: write(2) and tcsetattr(3) only. */
static void restore_raw(void)
{
    if (!curses_on)
        return;
    curses_on = 0;
    if (restore_len) {
        ssize_t r = write(STDOUT_FILENO, restore_seq, restore_len);
        (void)r;
    }
    if (have_tio)
        tcsetattr(STDIN_FILENO, TCSANOW, &saved_tio);
}

static void on_crash(int sig)
{
    restore_raw();
    signal(sig, SIG_DFL);
    raise(sig);
}

static void fatal_hook(void)
{
    if (curses_on) {
        endwin();
        curses_on = 0;
    }
}

static void add_cap(const char *name)
{
    char *s = tigetstr((char *)(uintptr_t)name);
    if (!s || s == (char *)-1)
        return;
    size_t n = strlen(s);
    if (restore_len + n < sizeof restore_seq) {
        memcpy(restore_seq + restore_len, s, n);
        restore_len += n;
    }
}

/* Mouse reporting off: SGR extended, button-event, normal tracking. */
static const char mouse_off[] = "\033[?1006l\033[?1002l\033[?1000l";

/* What endwin() may leave on: the mouse and keypad transmit mode (and the
 * cursor, should a view have hidden it again).  After endwin only. */
static void restore_extras(void)
{
    fputs(mouse_off, stdout);
    const char *caps[] = {"rmkx", "cnorm"};
    for (size_t i = 0; i < sizeof caps / sizeof caps[0]; i++) {
        char *s = tigetstr((char *)(uintptr_t)caps[i]);
        if (s && s != (char *)-1)
            fputs(s, stdout);
    }
    fflush(stdout);
}

static void prepare_restore(void)
{
    restore_len = 0;
    memcpy(restore_seq, mouse_off, sizeof mouse_off - 1);
    restore_len = sizeof mouse_off - 1;
    add_cap("rmkx");
    add_cap("sgr0");
    add_cap("cnorm");
    add_cap("rmcup");
    if (restore_len + 2 < sizeof restore_seq) {
        restore_seq[restore_len++] = '\r';
        restore_seq[restore_len++] = '\n';
    }
}

/* Signals whose default action ends the process (terminate or core),
 * besides the crash signals: they end the loop. */
static const int term_signals[] = {SIGINT,  SIGTERM,   SIGHUP,  SIGQUIT, SIGUSR1, SIGUSR2,
                                   SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ};

static void set_handler(int sig, void (*fn)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = fn;
    sigaction(sig, &sa, NULL);
}

static void install_signals(void)
{
    struct sigaction sa;
    for (size_t i = 0; i < sizeof term_signals / sizeof term_signals[0]; i++)
        set_handler(term_signals[i], on_term);
    /* before initscr: ncurses keeps handlers it finds installed */
    set_handler(SIGWINCH, on_winch);
    set_handler(SIGTSTP, on_tstp);
    set_handler(SIGCONT, on_cont);
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_crash;
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    static const int crash[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGSYS, SIGTRAP};
    for (size_t i = 0; i < sizeof crash / sizeof crash[0]; i++)
        sigaction(crash[i], &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
}

/* One key's commands are one change: one batch, at most one epoch. */
static void send_all(struct engine *e, struct ui_state *st)
{
    int r = engine_send_batch(e, st->cmds, st->ncmds);
    if (r == -1)
        ui_state_message(st, 1, "engine busy: a command was dropped; try again");
    else if (r == -2)
        ui_state_message(st, 1, "the engine refused a value");
    st->ncmds = 0;
    if (st->script && engine_script(e, &st->script_start, st->script, st->script_n) != 0)
        ui_state_message(st, 1, "the engine refused the scripted noise sequence");
    st->script = 0;
}

static int translate(int r, wint_t wc)
{
    if (r == OK) {
        if (wc == '\r' || wc == '\n')
            return UI_KEY_ENTER;
        if (wc == 8 || wc == 127)
            return UI_KEY_BACKSPACE;
        return (int)wc;
    }
    switch (wc) {
    case KEY_UP: return UI_KEY_UP;
    case KEY_DOWN: return UI_KEY_DOWN;
    case KEY_LEFT: return UI_KEY_LEFT;
    case KEY_RIGHT: return UI_KEY_RIGHT;
    case KEY_BTAB: return UI_KEY_BTAB;
    case KEY_ENTER: return UI_KEY_ENTER;
    case KEY_BACKSPACE: return UI_KEY_BACKSPACE;
    case KEY_DC: return UI_KEY_BACKSPACE;
    case KEY_RESIZE: return UI_KEY_RESIZE;
    case KEY_F(1): return UI_KEY_F1;
    case KEY_PPAGE: return UI_KEY_PGUP;
    case KEY_NPAGE: return UI_KEY_PGDN;
    case KEY_HOME: return UI_KEY_HOME;
    case KEY_END: return UI_KEY_END;
    default: /* F2..F12: the figure presets (tui_presets.h) */
        return wc >= KEY_F(2) && wc <= KEY_F(12) ? UI_KEY_FN((int)(wc - KEY_F0)) : UI_KEY_NONE;
    }
}

/* The modes the explorer needs from the terminal, at start and after a
 * stop: keypad transmit (sent explicitly: keypad() only sends smkx when
 * ncurses thinks it is off, which it does not after endwin on every
 * version), the cursor hidden, the mouse. */
static void take_terminal(const struct ui_options *opt)
{
    /* the cursor and editing keys as terminals send them outside keypad
     * transmit mode too (tmux's End is ESC [ F whatever terminfo says), so
     * that no key ever arrives as Esc, '[' and a letter: '[' lowers alpha */
    static const struct {
        const char *seq;
        int key;
    } extra[] = {{"\033[A", KEY_UP},    {"\033[B", KEY_DOWN},   {"\033[C", KEY_RIGHT},
                 {"\033[D", KEY_LEFT},  {"\033[H", KEY_HOME},   {"\033[F", KEY_END},
                 {"\033OH", KEY_HOME},  {"\033OF", KEY_END},    {"\033[1~", KEY_HOME},
                 {"\033[4~", KEY_END},  {"\033[7~", KEY_HOME},  {"\033[8~", KEY_END},
                 {"\033[5~", KEY_PPAGE}, {"\033[6~", KEY_NPAGE}};
    for (size_t i = 0; i < sizeof extra / sizeof extra[0]; i++)
        if (key_defined(extra[i].seq) == 0)
            define_key(extra[i].seq, extra[i].key);
    keypad(stdscr, TRUE);
    char *smkx = tigetstr((char *)(uintptr_t)"smkx");
    if (smkx && smkx != (char *)-1)
        putp(smkx);
    curs_set(0);
    if (opt->mouse) {
        mousemask(BUTTON1_PRESSED | BUTTON1_RELEASED, NULL);
        mouseinterval(0);
    }
    fflush(stdout);
}

static enum canvas_depth pick_depth(const struct ui_options *opt)
{
    if (opt->depth >= 0)
        return opt->depth >= 256 ? CANVAS_DEPTH_256 : opt->depth >= 8 ? CANVAS_DEPTH_8
                                                                       : CANVAS_DEPTH_NONE;
    if (getenv("NO_COLOR"))
        return CANVAS_DEPTH_NONE;
    if (!has_colors())
        return CANVAS_DEPTH_NONE;
    return COLORS >= 256 ? CANVAS_DEPTH_256 : COLORS >= 8 ? CANVAS_DEPTH_8 : CANVAS_DEPTH_NONE;
}

/* The explorer's main loop state: what ui_run's steps share. */
struct app {
    const struct ui_options *opt;
    struct engine *e;
    struct engine_view ev;
    struct ui *u;
    struct ui_state *st;
    struct ui_blit *blit;
    struct canvas *cur;
    struct link link;          /* bandwidth: a token bucket of bytes (estimated by the blitter) */
    double interval, next_frame, eager_until;
    int dirty, data, quit;
    int press_x, press_y;      /* where the mouse button went down (-1: not down) */
    int slice_row;             /* where the next slice of the screen continues */
    double pad_t;              /* the last padding write */
    int answer;                /* the next frame answers a key */
    long long frames;
};

/* Terminal, signals and curses on; the views' state.  0, or the exit status. */
static int app_open(struct app *a, const struct engine_config *cfg)
{
    const struct ui_options *opt = a->opt;
    setlocale(LC_ALL, "");
    int utf8 = !strcmp(nl_langinfo(CODESET), "UTF-8");
    enum canvas_mode mode = (opt->ascii || !utf8) ? CANVAS_ASCII : CANVAS_BRAILLE;

    const char *err = 0;
    a->e = engine_create(cfg, &err);
    if (!a->e) {
        fprintf(stderr, "rattle: %s\n", err ? err : "cannot start the engine");
        return 2;
    }
    engine_view_init(&a->ev, engine_ring_capacity(cfg));

    if (pipe(sig_pipe) == 0) {
        for (int i = 0; i < 2; i++) {
            fcntl(sig_pipe[i], F_SETFL, O_NONBLOCK);
            fcntl(sig_pipe[i], F_SETFD, FD_CLOEXEC);
        }
    }
    have_tio = tcgetattr(STDIN_FILENO, &saved_tio) == 0;
    install_signals();
    xalloc_set_fatal_hook(fatal_hook);

    if (!initscr()) {
        fprintf(stderr, "rattle: cannot initialise the terminal\n");
        engine_destroy(a->e);
        engine_view_free(&a->ev);
        return 1;
    }
    prepare_restore();
    curses_on = 1;
    cbreak();
    noecho();
    nonl();
    nodelay(stdscr, TRUE);
    set_escdelay(25);
    leaveok(stdscr, TRUE);
    take_terminal(opt);
    if (!getenv("NO_COLOR") && has_colors()) {
        start_color();
        use_default_colors();
    }
    enum canvas_depth depth = pick_depth(opt);

    a->u = ui_create(cfg, opt, mode, depth, &a->ev);
    a->st = ui_get_state(a->u);
    a->blit = ui_blit_create(depth);
    a->cur = canvas_create(COLS, LINES, mode);
    int fps = opt->fps > 0 ? opt->fps : 20;
    a->interval = 1.0 / fps;
    a->dirty = a->data = 1;
    a->press_x = a->press_y = -1;
    link_init(&a->link, opt->max_rate_kb > 0 ? opt->max_rate_kb * 1024.0 : 0, mono());
    return 0;
}

/* After a wake-up: Ctrl-Z (give the terminal back, stop, take it again),
 * a continue and a resize. */
static void app_terminal_events(struct app *a)
{
    if (got_tstp) {
        got_tstp = 0;
        endwin();
        curses_on = 0;
        restore_extras();
        set_handler(SIGTSTP, SIG_DFL);
        raise(SIGTSTP); /* stops here until SIGCONT */
        set_handler(SIGTSTP, on_tstp);
        got_cont = 1;
    }
    if (got_cont) { /* continued: the terminal may be in any state */
        got_cont = 0;
        reset_prog_mode();
        curses_on = 1;
        take_terminal(a->opt);
        clearok(curscr, TRUE);
        ui_blit_invalidate(a->blit);
        a->dirty = 1;
        a->next_frame = 0;
        got_winch = 1; /* the size may have changed meanwhile */
    }
    if (got_winch) {
        got_winch = 0;
        struct winsize ws;
        if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0)
            resize_term(ws.ws_row, ws.ws_col);
        clearok(curscr, TRUE);
        ui_blit_invalidate(a->blit);
        a->dirty = 1;
        a->next_frame = 0;
    }
}

/* One key or mouse event: what the UI says must happen. */
static enum ui_result app_event(struct app *a, int r, wint_t wc)
{
    enum ui_result res = UI_PASS;
    if (r == KEY_CODE_YES && wc == KEY_MOUSE) {
        MEVENT me;
        if (getmouse(&me) == OK) {
            if (me.bstate & BUTTON1_PRESSED) {
                a->press_x = me.x;
                a->press_y = me.y;
            } else if (me.bstate & (BUTTON1_RELEASED | BUTTON1_CLICKED)) {
                if (a->press_x < 0 || (me.bstate & BUTTON1_CLICKED)) {
                    a->press_x = me.x;
                    a->press_y = me.y;
                }
                res = ui_mouse(a->u, a->press_x, a->press_y, me.x, me.y);
                a->press_x = a->press_y = -1;
            }
        }
    } else {
        int key = translate(r, wc);
        if (key == UI_KEY_RESIZE) {
            ui_blit_invalidate(a->blit);
            clearok(curscr, TRUE);
            res = UI_RELAYOUT;
        } else if (key != UI_KEY_NONE) {
            res = ui_key(a->u, key);
        }
    }
    return res;
}

/* Every pending key (the terminal's revents given); sets quit, dirty and
 * the eager frame window after input. */
static void app_read_input(struct app *a, short revents)
{
    wint_t wc;
    int r, got = 0;
    while ((r = get_wch(&wc)) != ERR) {
        got = 1;
        enum ui_result res = app_event(a, r, wc);
        send_all(a->e, a->st);
        if (res == UI_QUIT) {
            a->quit = 1;
            break;
        }
        if (res >= UI_REDRAW)
            a->dirty = 1;
    }
    if (!got && (revents & (POLLHUP | POLLERR)))
        a->quit = 1; /* the terminal went away */
    if (got) {
        double now = mono();
        a->eager_until = now + UI_EAGER_TIME;
        a->next_frame = now;
        a->answer = 1;
    }
}

/* A frame when one is due: sync, render, send a slice within the link's
 * budget, a pending snapshot.  Returns 1 when the --frames count is done. */
static int app_frame(struct app *a)
{
    const struct ui_options *opt = a->opt;
    double now = mono();
    int busy = ui_busy(a->u);
    if (!(now >= a->next_frame && (a->dirty || a->data || busy || opt->frames > 0)))
        return 0;
    if (a->link.flood && a->link.mark_t >= 0 && now - a->link.mark_t < LINK_HOLD)
        return 0; /* measuring the link: padding only, so the count is exact */
    int changed = engine_sync(a->e, &a->ev);
    a->data = 0;
    if (changed || a->dirty || busy || opt->frames > 0) {
        ui_render(a->u, a->cur, COLS, LINES);
        link_refill(&a->link, now);
        const struct ui_layout *lay = ui_get_layout(a->u);
        int more = 0;
        long slice = link_slice(&a->link);
        if (slice > 0 && a->answer)
            slice = 1; /* the answer to a key: the status rows alone, at once */
        a->answer = 0;
        long bytes = blit_slice(a->blit, a->cur, slice,
                                lay->too_small ? LINES : lay->status.y, &a->slice_row, &more);
        double t0 = mono();
        long s0 = sleeps();
        refresh();
        long s1 = sleeps();
        double t1 = mono();
        link_wrote(&a->link, bytes, s0 >= 0 ? s1 > s0 : t1 - t0 >= LINK_BLOCKED, 1, t1);
        a->frames++;
        if (a->st->snapshot_request) {
            a->st->snapshot_request = 0;
            char name[512];
            if (ui_snapshot_files(a->cur, opt->snapshot_dir, name, sizeof name) == 0)
                ui_state_message(a->st, 0, "snapshot saved: %s", name);
            else
                ui_state_message(a->st, 1, "snapshot failed: %s", strerror(errno));
            a->dirty = 1;
        } else {
            a->dirty = more; /* the rest of the screen is still to be sent */
        }
    }
    now = mono();
    a->next_frame = now + (now < a->eager_until ? UI_EAGER_INTERVAL : a->interval);
    if (now >= a->eager_until || a->link.est > 0) /* over the byte budget: wait */
        a->next_frame = fmax(a->next_frame, now + link_wait(&a->link));
    return opt->frames > 0 && a->frames >= opt->frames;
}

/* While the link is measured: padding, NUL bytes (which terminals
 * ignore, as terminfo padding), at LINK_FLOOD times the cap, so that a
 * slow link fills and blocks at once whatever the frames hold; its bytes
 * are exact, not estimates. */
static void app_pad(struct app *a)
{
    static const char zeros[LINK_PAD];
    double now = mono();
    if (!a->link.flood) {
        a->pad_t = now;
        return;
    }
    double rate = LINK_FLOOD * (a->link.cap > 0 ? a->link.cap : UI_DEFAULT_RATE_KB * 1024.0);
    if ((now - a->pad_t) * rate < LINK_PAD)
        return;
    size_t len = LINK_PAD;
    a->pad_t = now;
    fflush(stdout);
    long s0 = sleeps();
    double t0 = mono();
    size_t off = 0;
    while (off < len) {
        ssize_t w = write(STDOUT_FILENO, zeros + off, len - off);
        if (w > 0)
            off += (size_t)w;
        else if (w < 0 && errno == EINTR)
            continue;
        else
            break;
    }
    double t1 = mono();
    long s1 = sleeps();
    link_wrote(&a->link, (long)off, s0 >= 0 ? s1 > s0 : t1 - t0 >= LINK_BLOCKED, 0, t1);
    if (off < len)
        a->link.flood = 0; /* the terminal is gone or refuses: measure no more */
}

/* Sleeps until input, a signal, the engine's wake-up or the next frame,
 * then handles what came.  Returns 1 to leave the loop. */
static int app_wait(struct app *a)
{
    double now = mono();
    int want = a->dirty || a->data || ui_busy(a->u) || a->opt->frames > 0;
    int timeout = -1;
    if (want) {
        double dt = a->next_frame - now;
        timeout = dt <= 0 ? 0 : (int)ceil(dt * 1000);
    }
    if (a->link.flood && (timeout < 0 || timeout > LINK_PAD_EVERY * 1000))
        timeout = (int)(LINK_PAD_EVERY * 1000);
    struct pollfd fds[3] = {
        {STDIN_FILENO, POLLIN, 0},
        {sig_pipe[0], POLLIN, 0},
        {engine_wake_fd(a->e), (short)(a->data ? 0 : POLLIN), 0},
    };
    int pr = poll(fds, 3, timeout);
    if (pr < 0 && errno != EINTR)
        return 1;
    if (pr > 0 && (fds[1].revents & POLLIN)) {
        char buf[64];
        while (read(sig_pipe[0], buf, sizeof buf) > 0) {
        }
    }
    if (got_signal)
        return 1;
    app_terminal_events(a);
    if (pr > 0 && (fds[2].revents & POLLIN))
        a->data = 1;
    if (pr > 0 && (fds[0].revents & (POLLIN | POLLHUP | POLLERR)))
        app_read_input(a, fds[0].revents);
    return a->quit;
}

/* Curses off, everything freed; a signal that ended the loop is re-raised
 * with its default action.  Returns the exit status. */
static int app_close(struct app *a)
{
    endwin();
    curses_on = 0;
    restore_extras();
    canvas_free(a->cur);
    ui_blit_free(a->blit);
    ui_free(a->u);
    engine_destroy(a->e);
    engine_view_free(&a->ev);
    if (got_signal) {
        int sig = got_signal;
        fflush(NULL);
        signal(sig, SIG_DFL);
        sigset_t one;
        sigemptyset(&one);
        sigaddset(&one, sig);
        pthread_sigmask(SIG_UNBLOCK, &one, NULL);
        raise(sig);
        return 128 + sig; /* a signal whose default was changed before we ran */
    }
    return 0;
}

int ui_run(const struct engine_config *cfg, const struct ui_options *opt)
{
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fprintf(stderr, "rattle: the explorer needs a terminal (for pictures without one: "
                        "rattle snapshot)\n");
        return 1;
    }
    struct app a = {.opt = opt};
    int rc = app_open(&a, cfg);
    if (rc != 0)
        return rc;
    while (!a.quit && !got_signal) {
        if (app_wait(&a))
            break;
        if (app_frame(&a))
            break;
        app_pad(&a);
    }
    return app_close(&a);
}
