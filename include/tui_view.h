/* tui_view: the contract between the explorer and its views.
 *
 * A view is one file under src/tui/views/ defining one
 * `const struct ui_view_def ui_view_NAME` and one row in the table of
 * src/tui/viewtab.c (shared/DESIGN.md "Views").  A view:
 *   - draws itself from the UI's copy of the engine state (ctx->ev) onto a
 *     rectangle of a canvas: no curses, no engine calls, no blocking;
 *   - keeps its own state (create/destroy), e.g. a zoom stack or a job;
 *   - may handle keys and mouse events when it has the focus, returning
 *     UI_PASS for anything it does not use (the global keys then run);
 *   - sends engine commands only through ui_state_send(ctx->st, ...).
 *
 * Epochs: a view must never mix impacts of two parameter values silently.
 * Either plot only the current epoch (ui_epoch_first) and say so, or mark
 * where the epoch changes (as the time series does).
 */
#ifndef RATTLE_TUI_VIEW_H
#define RATTLE_TUI_VIEW_H

#include "canvas.h"
#include "engine.h"
#include "tui.h"

struct view_ctx {
    const struct engine_view *ev;  /* the UI's copy; read only */
    struct ui_state *st;           /* wanted parameters, message, command queue */
    const struct ui_theme *theme;
    enum canvas_mode mode;
    enum canvas_depth depth;
    int focused;
    int threads;                   /* for background jobs (0: one per core) */
    void *state;                   /* the view's own, from create */
    /* draw may fill this with a short note; the header shows it on the right */
    char note[96];
    int legend;                    /* draw may set UI_LEGEND_* bits: the header shows keys */
    /* the plot area of the last draw (views set it; used for mouse hits) */
    struct canvas_map last_map;
};

/* What the header's key explains (struct view_ctx.legend bits).  Where
 * colour cannot carry a meaning (no colour) a colour key is not shown;
 * views then show letters or patterns and say so with UI_LEGEND_LETTERS. */
#define UI_LEGEND_LABELS 1   /* colour = attractor label: A, B, ..., none */
#define UI_LEGEND_LETTERS 2  /* labels also drawn as letters (A, B; ~ transient) */
#define UI_LEGEND_DENSITY 4  /* density shading, sparse -> dense (the theme's ramp) */
#define UI_LEGEND_BIF 8      /* bifurcation colours: A, B, other periodic, chaotic */

/* A mouse gesture inside the view's pane (cell coordinates of the screen). */
struct ui_mouse {
    int x0, y0;   /* button pressed here */
    int x1, y1;   /* released here (== x0, y0 for a click) */
};

struct ui_view_def {
    const char *name;   /* for `rattle snapshot NAME` and `:view NAME` */
    const char *title;  /* header text, UTF-8 */
    const char *title_ascii; /* header text in ASCII mode */
    int key;            /* selects the view (focus, or maximise if not shown) */
    const char *const *help; /* NULL-terminated "KEY  text" lines, or NULL */
    void *(*create)(void);             /* may be NULL (no state) */
    void (*destroy)(void *state);      /* may be NULL */
    void (*draw)(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r);
    enum ui_result (*handle_key)(struct view_ctx *ctx, int key);          /* NULL: none */
    enum ui_result (*handle_mouse)(struct view_ctx *ctx, const struct ui_mouse *m);
    int (*busy)(void *state);          /* background work running; NULL: never */
    void (*finish)(struct view_ctx *ctx); /* run background work to the end (snapshots) */
    int dashboard;      /* 0: not on the dashboard; else its order (1 first) */
};

/* The table (src/tui/viewtab.c). */
extern const struct ui_view_def *const ui_view_table[];
extern const int ui_view_count;
/* Index of a view by name (or an alias: its key as a string), or -1. */
int ui_view_find(const char *name);

/* ---- helpers for views (src/tui/viewlib.c) ---- */

/* Impact i of the ring, 0 = oldest. */
const struct engine_impact *ui_ring_at(const struct engine_view *ev, int i);
/* Ring index of the first impact of the current epoch (== ev->count when
 * the ring has none). */
int ui_epoch_first(const struct engine_view *ev);
/* Draws axes for r, titles in UTF-8 or ASCII by mode, and returns the map. */
void ui_axes(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r,
             double x0, double x1, double y0, double y1, const char *x_title,
             const char *y_title, struct canvas_axes *ax);
/* The same with axis scales (canvas.h CANVAS_SCALE_*: log axes labelled
 * with values, whole-number ticks for counts). */
void ui_axes_scaled(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r,
                    double x0, double x1, double y0, double y1, const char *x_title,
                    const char *y_title, unsigned scale, struct canvas_axes *ax);
/* "tau mod 2pi" style texts: utf8 when the canvas is braille, else ascii. */
const char *ui_txt(const struct view_ctx *ctx, const char *utf8, const char *ascii);
/* A stable auto range: grows to include [lo, hi] (padded 5%), shrinks only
 * when the data use less than a third of it; r[0] > r[1] means unset. */
void ui_range_track(double r[2], double lo, double hi);
/* Density over map m (braille dots): the theme's ramp on a log scale, or
 * canvas density shading when there is no colour.  From n data points, or
 * from a grid of counts per braille pixel (pw x ph = 2 w x 4 h of the map
 * area, row 0 at the top). */
void ui_density_points(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                       const double *xs, const double *ys, int n);
void ui_density_grid(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                     const uint32_t *cnt, int pw, int ph);
/* Legend of the attractor labels (A, B, none) at the top right of area. */
void ui_label_legend(struct view_ctx *ctx, struct canvas *c, const struct canvas_rect *area);

#endif
