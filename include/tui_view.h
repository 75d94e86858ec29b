/* tui_view: the contract between the explorer and its views.
 *
 * A view is one file under src/tui/views/ defining one
 * `const struct ui_view_def ui_view_NAME` and one row in the table of
 * src/tui/viewtab.c (shared/DESIGN.md "Views").  A view, each frame it is
 * on screen (htop's meters: update apart from display):
 *   - update(ctx, r) follows the UI's copy of the engine state (ctx->ev):
 *     starts, restarts and cancels its jobs, reads what they have done so
 *     far and prepares in its state everything draw shows, for the
 *     rectangle r it is about to be drawn in;
 *   - draw(ctx, c, r) only draws: from ctx->ev and its state (read only:
 *     views take `const struct X_state *s = ctx->state`) onto the rectangle
 *     of the canvas, writing nothing but the canvas and the frame fields of
 *     ctx (note, legend, last_map).  No curses, no engine calls, no jobs,
 *     no blocking, in either.
 * Besides, a view:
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
    /* before each draw (see above); NULL: nothing to prepare */
    void (*update)(struct view_ctx *ctx, struct canvas_rect r);
    void (*draw)(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r);
    enum ui_result (*handle_key)(struct view_ctx *ctx, int key);          /* NULL: none */
    enum ui_result (*handle_mouse)(struct view_ctx *ctx, const struct ui_mouse *m);
    int (*busy)(void *state);          /* background work running; NULL: never */
    /* run the background work update started to the end (snapshots); it
     * starts none of its own: a view that was never drawn has none */
    void (*finish)(struct view_ctx *ctx);
    /* the view left the screen (drawn last frame, not in this one): may
     * cancel the work only it shows; NULL: nothing */
    void (*hide)(struct view_ctx *ctx);
    /* background jobs started so far (tests: which view paid for what);
     * NULL: none counted */
    int (*jobs_started)(const void *state);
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
/* Lays out axes for r (no drawing: for update, which needs the plot area's
 * size): titles as given, the theme's dim colour, and, when a nice tick on
 * the right end would drop every x label, the x range widened by 4% so the
 * last tick moves inside. */
void ui_axes_layout(const struct view_ctx *ctx, struct canvas_rect r, double x0, double x1,
                    double y0, double y1, const char *x_title, const char *y_title,
                    struct canvas_axes *ax);
/* Draws laid-out axes and makes their map the frame's ctx->last_map. */
void ui_axes_draw(struct view_ctx *ctx, struct canvas *c, const struct canvas_axes *ax);
/* Both: lays out and draws axes for r, and returns the map. */
void ui_axes(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r,
             double x0, double x1, double y0, double y1, const char *x_title,
             const char *y_title, struct canvas_axes *ax);
/* The same with axis scales (canvas.h CANVAS_SCALE_*: log axes labelled
 * with values, whole-number ticks for counts). */
void ui_axes_scaled(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r,
                    double x0, double x1, double y0, double y1, const char *x_title,
                    const char *y_title, unsigned scale, struct canvas_axes *ax);
/* The layout alone of ui_axes_scaled (for update; ui_axes_draw draws it). */
void ui_axes_layout_scaled(const struct view_ctx *ctx, struct canvas_rect r, double x0,
                           double x1, double y0, double y1, const char *x_title,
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

/* ---- the zoom box and zoom stack (src/tui/zoom.c) ----
 * For the zoom views (basins, bifurcation): a box edited with keys or
 * dragged with the mouse becomes the next view of a stack. */

/* A rectangle of the data plane: x in [x0, x1], y in [y0, y1]. */
struct ui_box {
    double x0, x1, y0, y1;
};

#define UI_BOX_START_FRACTION 4 /* `x` starts a box of 1/4 of the view each side of its
                                   centre: half the view's width and height */
#define UI_BOX_MOVE_FRACTION 20 /* arrows move the box by 1/20 of the view */
#define UI_BOX_RESIZE 0.1       /* + and - grow / shrink it by 10% per side */
#define UI_BOX_MIN_PIXELS 2     /* a box never shrinks below 2 x 2 pixels of the view */
#define UI_BOX_EDGE_INSET 1e-9  /* drawing: the far edges, moved in by this fraction of
                                   the map, fall in the last cell of the box */
#define UI_ZOOM_DEPTH 16        /* views kept on the stack (the whole view included) */
#define UI_ZOOM_MIN_SPAN 1e-12  /* a box narrower than this is not zoomed into */

/* The box e made to fit inside view (no larger than it, then moved in); an
 * empty e takes 1/UI_BOX_START_FRACTION of the view. */
void ui_box_clamp(struct ui_box *e, const struct ui_box *view);
/* The starting box of `x`: half the view's width and height, centred on
 * (x, y) (the view's centre when outside it), clamped into view. */
struct ui_box ui_box_start(const struct ui_box *view, double x, double y);
/* A key on the box being edited: arrows move it by 1/UI_BOX_MOVE_FRACTION
 * of the view (up = larger y), + (or =) grows and - shrinks it by
 * UI_BOX_RESIZE of its size on each side, never below UI_BOX_MIN_PIXELS
 * pixels of a view of pw x ph pixels; then clamped into view.  Returns 1
 * if the key was one of these, else 0 (box unchanged). */
int ui_box_key(struct ui_box *e, const struct ui_box *view, int pw, int ph, int key);
/* The box covering every pixel between two pixels of a view of pw x ph
 * pixels (px right, py down from the top, as on the screen), both
 * included; pixels are clipped into the view. */
struct ui_box ui_box_from_pixels(const struct ui_box *view, int pw, int ph, int pxa, int pya,
                                 int pxb, int pyb);

/* The zoom stack: stack[depth] is the view shown, stack[0] the whole one;
 * edit is the box being edited while editing. */
struct ui_zoom {
    struct ui_box stack[UI_ZOOM_DEPTH];
    int depth;
    struct ui_box edit;
    int editing;
};

/* What a zoom key or push did, for the view's message and its jobs. */
enum ui_zoom_event {
    UI_ZOOM_NONE,    /* the view box did not change */
    UI_ZOOM_PUSHED,  /* zoomed into a new box */
    UI_ZOOM_BACK,    /* back one zoom (u) or to the whole view (H) */
    UI_ZOOM_FULL     /* a zoom refused: the stack is full */
};

/* An empty stack on the whole view home. */
void ui_zoom_init(struct ui_zoom *z, struct ui_box home);
/* The view shown. */
const struct ui_box *ui_zoom_view(const struct ui_zoom *z);
/* Ends editing and zooms into b, unless it is narrower than
 * UI_ZOOM_MIN_SPAN (UI_ZOOM_NONE) or the stack is full (UI_ZOOM_FULL). */
enum ui_zoom_event ui_zoom_push(struct ui_zoom *z, struct ui_box b);
/* The zoom keys, for a view of pw x ph pixels: while editing, the box keys
 * (ui_box_key), Enter zooms, Esc cancels, q passes, every other key is
 * swallowed (modal); else `x` starts a box centred on (cx, cy), `u` goes
 * back one zoom, `H` to the whole view.  Returns what the key loop should
 * do (UI_PASS for a key not used) and *event what happened. */
enum ui_result ui_zoom_key(struct ui_zoom *z, int key, double cx, double cy, int pw, int ph,
                           enum ui_zoom_event *event);
/* Draws box b (clipped to map m) as a frame of line glyphs in the theme's
 * focus colour with attribute attr. */
void ui_zoom_draw_box(const struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                      const struct ui_box *b, int attr);

#endif
