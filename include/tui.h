/* tui: the explorer's front end, apart from curses (shared/DESIGN.md "faces").
 *
 * Everything in this header is pure: it knows the engine only through the
 * types of engine.h (struct engine_view, struct engine_cmd) and the screen
 * only through a struct canvas.  The one module that calls curses is
 * src/tui/blit.c + src/tui/app.c (ui_run); the snapshot command
 * (src/cli/cmd_snapshot.c) renders the very same screen with ui_render
 * onto a canvas and exports it, so tests and screenshots see exactly what
 * the terminal shows.
 *
 * Pieces:
 *   keys     UI_KEY_* codes (Unicode code points for characters, values
 *            above U+10FFFF for special keys), so key handling is testable
 *            without a terminal.
 *   state    struct ui_state: what the user asked for (parameters, speed,
 *            focus, maximised view, help, prompt, message).  Keys change it
 *            and queue engine commands (ui_state_key); views read it.
 *   layout   ui_layout_compute: panes for a terminal size (dashboard on a
 *            large terminal, one view on a small one, a message below
 *            UI_MIN_W x UI_MIN_H).
 *   status   ui_status_format: the status line fields, packed into rows.
 *   prompt   ui_prompt_parse: ":alpha 1.95" and friends.
 *   render   ui_render: the whole screen onto a canvas.
 *
 * Threads: none of this is thread-safe per object; it all runs on the UI
 * thread (or the snapshot command's only thread).
 */
#ifndef RATTLE_TUI_H
#define RATTLE_TUI_H

#include <stddef.h>
#include <stdint.h>

#include "canvas.h"
#include "engine.h"

/* ------------------------------------------------------------------ keys */

/* Characters are their code point; special keys are above Unicode. */
enum {
    UI_KEY_NONE = 0,
    UI_KEY_TAB = '\t',
    UI_KEY_ENTER = '\n',
    UI_KEY_ESC = 27,
    UI_KEY_BACKSPACE = 127,
    UI_KEY_UP = 0x110000,
    UI_KEY_DOWN,
    UI_KEY_LEFT,
    UI_KEY_RIGHT,
    UI_KEY_BTAB,  /* shift-Tab */
    UI_KEY_RESIZE,
    UI_KEY_F1,
    UI_KEY_PGUP,  /* page keys: scroll the help */
    UI_KEY_PGDN,
    UI_KEY_HOME,
    UI_KEY_END
};

/* What a key (or mouse event) handler asks the loop to do.  Larger values
 * include the smaller ones (a relayout redraws). */
enum ui_result {
    UI_PASS = 0,    /* not handled: let the next handler try */
    UI_HANDLED,     /* handled, nothing on screen changes */
    UI_REDRAW,      /* redraw the screen */
    UI_RELAYOUT,    /* recompute the layout, then redraw */
    UI_QUIT         /* leave the explorer */
};

/* ----------------------------------------------------------------- limits */

#define UI_MIN_W 40           /* below this size: "terminal too small" */
#define UI_MIN_H 12
#define UI_MAX_PANES 9
#define UI_MAX_VIEWS 16
#define UI_MAX_STATUS_ROWS 3  /* status fields wrap onto at most this many rows */
#define UI_CMDQ 64            /* engine commands queued by one key */
#define UI_PROMPT_MAX 120
#define UI_MESSAGE_MAX 200

#define UI_ALPHA_FINE 0.001
#define UI_ALPHA_COARSE 0.01
#define UI_SIGMA_STEP 0.001
#define UI_IC_V_STEP 0.05     /* arrow keys: v0 by this */
#define UI_IC_TAU_STEP 0.05   /* arrow keys: tau0 by this */

/* ------------------------------------------------------------------ theme */

#define UI_N_LABEL_COLORS 6
struct ui_theme {
    int light;            /* light background (projectors) */
    int fg, bg;           /* default text colour / background (-1 default) */
    int dim;              /* axes, older epochs, hints */
    int title;            /* pane titles */
    int focus;            /* title of the focused pane */
    int epoch;            /* epoch markers */
    int reference;        /* reference lines (identity, walls) */
    int message;          /* status messages */
    int error;            /* error messages */
    int label[UI_N_LABEL_COLORS]; /* attractor A, B, C, ... */
    int chaotic, none, unknown;   /* label colours for the other cases */
    int series[3];        /* lambda1, lambda2, their sum */
    int ramp[12];         /* density, sparse -> dense */
    int n_ramp;
};

/* The dark (default) or light theme. */
void ui_theme_init(struct ui_theme *t, int light);
/* Colour of an impact label (attractor index, ENGINE_LABEL_NONE/_UNKNOWN);
 * `chaotic` is the set's chaotic_index (or -1). */
int ui_label_color(const struct ui_theme *t, int label, int chaotic);

/* --------------------------------------------------------------- options */

struct ui_options {
    int ascii;            /* force ASCII (also when the locale is not UTF-8) */
    int light;            /* --theme light */
    int fps;              /* frames per second cap, 1..120 (default 20) */
    long long frames;     /* > 0: run this many frames, then exit 0 */
    int depth;            /* -1 auto; else 0, 8 or 256 */
    int threads;          /* for background jobs (0 = one per core) */
    int mouse;            /* enable the mouse (default 1) */
    const char *snapshot_dir; /* where `p` writes (default ".") */
    double max_rate_kb;   /* terminal output cap, KB/s (0: none; default UI_DEFAULT_RATE_KB) */
};

/* 64 KB/s (512 kbit/s): a dashboard of noisy plots flat out wants about
 * 100 KB/s, which filled links up to 1 Mbit/s; slower links are measured
 * and get less (src/tui/app.c "SLOW LINKS"). */
#define UI_DEFAULT_RATE_KB 64.0

void ui_options_default(struct ui_options *o);

/* ------------------------------------------------------------------ state */

/* The parameters the user asked for.  Keys edit this and send absolute
 * commands, so two quick `]` never collapse into one step even if the
 * engine has not published in between. */
struct ui_want {
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
    double speed;         /* ENGINE_SPEED_MAX = flat out */
    int paused;
};

/* Applies one engine command to the wanted state (what the engine will
 * have after it): every command the UI sends goes through this. */
void ui_want_apply(struct ui_want *w, const struct engine_cmd *cmd);

/* Speed ladder for < and >: the next slower / faster speed. */
double ui_speed_slower(double speed);
double ui_speed_faster(double speed);
/* "max", "20/s", "5k/s" ... into buf. */
void ui_speed_format(double speed, char *buf, size_t cap);

struct ui_state {
    struct ui_want want;
    /* views */
    int focus;            /* index into the view table */
    int maximised;        /* show only the focused view */
    int help;             /* help overlay shown */
    int ascii;            /* labels in ASCII (no Greek) */
    /* prompt */
    int prompt_active;
    char prompt[UI_PROMPT_MAX + 1];
    int prompt_len;
    /* last message (status area) and whether it is an error */
    char message[UI_MESSAGE_MAX];
    int message_error;
    /* requests for the loop */
    int snapshot_request; /* `p` pressed */
    /* engine commands produced by the last key (sent by the loop) */
    struct engine_cmd cmds[UI_CMDQ];
    int ncmds;
    /* a scripted noise sequence for the loop to send after cmds
     * (engine_script): borrowed from the view that set it, cleared once sent */
    const double *script;
    int script_n;
    struct map_state script_start;
    /* presets, tour and sigma ramp (tui_presets.h) */
    int caption;          /* the message is a preset caption: the next key clears it */
    int preset_fig, preset_panel; /* last preset applied (0: none) */
    int tour;             /* tour steps taken */
    int fig_prefix;       /* `g` pressed: a digit picks a figure */
    int ramp_on;          /* a ramp was started and not yet seen to end */
    uint64_t ramp_sent;   /* ramp starts sent to the engine */
    double ramp_rate, ramp_ceiling; /* for the next ramp (0: the engine's defaults) */
    double ramp_seconds;  /* the next ramp's wall-clock duration (0: the default) */
};

/* A state from the engine configuration (ascii: labels without Greek). */
void ui_state_init(struct ui_state *st, const struct engine_config *cfg, int ascii);
/* Queues an engine command and applies it to st->want.  Returns 0, -1 when
 * the queue is full (the command is dropped). */
int ui_state_send(struct ui_state *st, const struct engine_cmd *cmd);
/* Sets the status message (printf style). */
void ui_state_message(struct ui_state *st, int error, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The global keys (listed by ui_help_lines):
 * handles key, queues the engine commands it implies, returns what must
 * happen.  Keys of the focused view are tried first by the caller
 * (struct ui_view_def.handle_key).  nviews: the size of the view table
 * (Tab cycles through it).  Pure: no engine, no curses. */
enum ui_result ui_state_key(struct ui_state *st, int key, int nviews);

/* ----------------------------------------------------------------- prompt */

/* Parses a prompt line (without the ':'):
 *   alpha A | beta B | gamma G | r R | sigma S | seed N | speed X|max
 *   ic S0 V0 TAU0 | view NAME | pause | resume | reset | clear | quit
 * On success queues the commands on st (and returns 0, or 1 for quit);
 * on bad input returns -1, applies nothing and writes a one-line message
 * to err (cap bytes). */
int ui_prompt_parse(struct ui_state *st, const char *line, char *err, size_t cap);

/* ----------------------------------------------------------------- layout */

struct ui_pane {
    int view;                  /* index into the view table */
    struct canvas_rect r;      /* the pane, header row included */
};

struct ui_layout {
    int w, h;
    int too_small;             /* below UI_MIN_W x UI_MIN_H: nothing else valid */
    int dashboard;             /* several panes */
    int npanes;
    struct ui_pane panes[UI_MAX_PANES];
    struct canvas_rect status; /* status rows + the message/hint row */
};

/* Panes for a w x h terminal with status_rows rows of status fields (plus
 * one message row below them).  dash[0..ndash-1]: the views of the
 * dashboard in order; focus: the focused view; maximised: one pane only.
 * The dashboard is used when w >= UI_DASH_MIN_W and h >= UI_DASH_MIN_H: a
 * grid of 2 or 3 columns and 1 or 2 rows (the first pane spans the spare
 * cells when there are fewer views than cells).  Panes never overlap and
 * stay inside the terminal; one blank column separates neighbours. */
#define UI_DASH_MIN_W 100
#define UI_DASH_MIN_H 30
void ui_layout_compute(int w, int h, int status_rows, const int *dash, int ndash,
                       int focus, int maximised, struct ui_layout *out);
/* Index of the pane holding cell (x, y), or -1. */
int ui_layout_pane_at(const struct ui_layout *l, int x, int y);

/* ----------------------------------------------------------------- status */

/* The status fields for width w, packed into at most UI_MAX_STATUS_ROWS
 * rows (low-priority fields are dropped when they do not fit): alpha beta
 * gamma r sigma seed, impacts/s, n=<count>, label, lambda1 lambda2,
 * sticking count, epoch, paused/speed.  rows[i] is NUL-terminated UTF-8
 * (ASCII when st->ascii); returns the number of rows (>= 1). */
#define UI_STATUS_ROW_MAX 512
int ui_status_format(const struct engine_view *ev, const struct ui_state *st, int w,
                     char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX]);

/* A label's name for the status line ("A", "chaotic", "none", "?"). */
const char *ui_label_name(const struct engine_view *ev, int label);

/* ------------------------------------------------------------------- help */

/* The help text: lines "  KEY   what it does", every global key and the
 * view keys of the table, the last line saying where else the keys are
 * listed.  Same text for `rattle explore --help` and the ? overlay (which
 * wraps lines wider than the screen and scrolls: up/down, PgUp/PgDn,
 * space, Home/End; q, Esc, ? or F1 close it, q does not quit there).
 * Returns the number of lines; line i via ui_help_line. */
int ui_help_count(void);
const char *ui_help_line(int i);

/* ----------------------------------------------------------------- render */

struct ui; /* opaque: state + views + theme + layout, owned by the caller */

/* A UI over a view copy.  mode/depth: the canvas's.  The view copy is
 * borrowed (the caller syncs it). */
struct ui *ui_create(const struct engine_config *cfg, const struct ui_options *opt,
                     enum canvas_mode mode, enum canvas_depth depth,
                     const struct engine_view *ev);
void ui_free(struct ui *u);
struct ui_state *ui_get_state(struct ui *u);
const struct ui_layout *ui_get_layout(const struct ui *u);

/* Shows the dashboard (view < 0) or only the named view maximised.  Returns
 * 0, or -1 for an unknown view name. */
int ui_select(struct ui *u, const char *view_name);

/* Draws the whole screen (panes, headers, status, prompt/message row, help
 * overlay, "too small") onto c, which is resized to w x h first. */
void ui_render(struct ui *u, struct canvas *c, int w, int h);

/* A key: the focused view first, then the global keys.  Engine commands
 * end up in ui_get_state(u)->cmds (the caller sends and clears them). */
enum ui_result ui_key(struct ui *u, int key);
/* Drops the engine commands the keys queued, for a caller with no engine
 * to send them to (rattle snapshot renders a replay). */
void ui_drop_commands(struct ui *u);

/* A mouse event at cell (x, y); press_x/press_y: where button 1 went down
 * (equal to x, y for a click). */
enum ui_result ui_mouse(struct ui *u, int press_x, int press_y, int x, int y);

/* 1 while some view has background work in progress (redraw periodically). */
int ui_busy(const struct ui *u);
/* Runs the background work the views drawn so far started to completion
 * (snapshots): blocks.  A view never drawn starts none here, and a view
 * that left the screen may have cancelled its own (ui_view_def.hide). */
void ui_finish_jobs(struct ui *u);
/* Background jobs the views have started so far (tests). */
int ui_jobs_started(const struct ui *u);

/* Writes the screen c as base.txt, base.ans and base.svg; the base name
 * (with the extensions) is written to name.  Returns 0 or -1. */
int ui_snapshot_files(const struct canvas *c, const char *dir, char *name, size_t cap);

/* --------------------------------------------------------------- the app */

/* The explorer on the terminal (src/tui/app.c): returns the exit status. */
int ui_run(const struct engine_config *cfg, const struct ui_options *opt);

#endif
