/* bifurcation.c: the bifurcation diagram, tau mod 2 pi against alpha (the
 * paper's Fig. 2), computed by the bifurcation job (bifurcation.h) on
 * worker threads while the view draws what is done.
 *
 * The job is noiseless (sigma 0, as in Fig. 2) at the engine's beta,
 * gamma, r and the paper's initial condition, one column per braille
 * pixel column (at most BV_MAX_COLUMNS), filled coarse first.  It starts
 * when the view is first drawn, and again when beta, gamma or r change or
 * the pane grows a lot.  The current alpha is marked by a dashed line.
 * Periodic columns are coloured by attractor: a column whose period
 * (impacts q, forcing periods m, impacts on s = -1) matches one of the
 * current attractors takes its label colour (A, B, ...), other periodic
 * columns a colour per period; non-periodic columns are grey.
 *
 * Zoom: drag a box with the mouse, or `x` for a box moved with the arrows
 * and resized with + and -, Enter to zoom, Esc to cancel; the new alpha
 * range is recomputed at full resolution (the tau range only narrows the
 * picture, with more points per column as it narrows).  `u` goes back one
 * zoom, `H` to the full range.  A click sets alpha.
 *
 * bv_update starts and restarts the job and adds the columns done since the
 * last frame to the cached picture; bv_draw draws the picture, the alpha
 * line, the box and the note, and changes nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bifurcation.h"
#include "jobs.h"
#include "tui_view.h"
#include "xalloc.h"

enum {
    BV_MAX_COLUMNS = 1000,      /* columns of a job at most ... */
    BV_MIN_COLUMNS = 20,        /* ... and at least (one per braille pixel column between) */
    BV_MAX_POINTS_MULT = 8,     /* a zoom in tau records up to 8 x BIF_POINTS per column */
    BV_RESTART_COLUMNS = 200    /* columns of a zoom before any job ran */
};

struct bv_state {
    struct bif *job;
    struct ui_zoom zoom;        /* alpha (x) and tau mod 2 pi (y) */
    int restart;                /* the zoom changed: a new job at the next update */
    /* cached picture of the done columns */
    struct canvas_plot *plot;
    struct canvas_map plot_map;
    unsigned char *added;       /* per column: already in the plot */
    int ncols;
    uint64_t attr_gen;
    double started;
    struct canvas_axes ax;      /* this frame's axes (laid out by update) */
};

static void *bv_create(void)
{
    struct bv_state *s = xcalloc(1, sizeof *s);
    ui_zoom_init(&s->zoom, (struct ui_box){BIF_ALPHA_LO, BIF_ALPHA_HI, 0, MODEL_TWO_PI});
    return s;
}

static void drop_plot(struct bv_state *s)
{
    canvas_plot_free(s->plot);
    s->plot = NULL;
    free(s->added);
    s->added = NULL;
}

static void drop_job(struct bv_state *s)
{
    if (s->job) {
        bif_free(s->job); /* cancels and joins */
        s->job = NULL;
    }
    drop_plot(s);
}

static void bv_destroy(void *p)
{
    struct bv_state *s = p;
    if (!s)
        return;
    drop_job(s);
    free(s);
}

static int bv_busy(void *p)
{
    struct bv_state *s = p;
    return s->job && job_running(bif_lifecycle(s->job));
}

static void start_job(struct view_ctx *ctx, struct bv_state *s, int columns)
{
    drop_job(s);
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    struct bif_config c;
    bif_default_config(&c);
    c.p = ctx->ev->status.p;
    c.sigma = 0;
    c.alpha_lo = b->x0;
    c.alpha_hi = b->x1;
    c.columns = columns;
    double zoom = MODEL_TWO_PI / (b->y1 - b->y0);
    int mult = zoom > BV_MAX_POINTS_MULT ? BV_MAX_POINTS_MULT : (int)ceil(zoom);
    c.points = BIF_POINTS * (mult < 1 ? 1 : mult);
    const char *err = 0;
    s->job = bif_create(&c, &err);
    if (!s->job) {
        ui_state_message(ctx->st, 1, "bifurcation: %s", err ? err : "cannot start");
        return;
    }
    s->ncols = columns;
    s->started = jobs_now();
    if (job_start(bif_lifecycle(s->job), ctx->threads, NULL) != 0) {
        /* no thread: run here (blocks; only when threads are unavailable) */
        bif_run(s->job, 1, NULL, NULL);
    }
}

static int params_differ(const struct bif_config *c, const struct model_params *p)
{
    return c->p.beta != p->beta || c->p.gamma != p->gamma || c->p.r != p->r;
}

static int column_color(const struct view_ctx *ctx, const struct bif_column *col)
{
    const struct ui_theme *t = ctx->theme;
    if (col->q <= 0)
        return t->none;
    const struct engine_view *ev = ctx->ev;
    if (ev->attr_ready)
        for (int k = 0; k < ev->attrs.n; k++) {
            const struct attractor *a = &ev->attrs.a[k];
            if (a->kind == ATTR_PERIODIC && a->cyc.q == col->q && a->cyc.m == col->m &&
                attr_lower_wall_count(&a->cyc) == col->lower)
                return ui_label_color(t, k, ev->attrs.chaotic_index);
        }
    return t->label[2 + (col->q * 7 + col->lower) % (UI_N_LABEL_COLORS - 2)];
}

static int same_map(const struct canvas_map *a, const struct canvas_map *b)
{
    return a->area.x == b->area.x && a->area.y == b->area.y && a->area.w == b->area.w &&
           a->area.h == b->area.h && a->x0 == b->x0 && a->x1 == b->x1 && a->y0 == b->y0 &&
           a->y1 == b->y1;
}

/* The job: started on the first frame, restarted when beta, gamma or r
 * change, the zoom changed, or the pane grew a lot since it finished. */
static void sync_job(struct view_ctx *ctx, struct bv_state *s, int want_cols)
{
    const struct engine_view *ev = ctx->ev;
    if (s->restart) {
        s->restart = 0;
        start_job(ctx, s, s->ncols > 0 ? s->ncols : BV_RESTART_COLUMNS);
    }
    if (!s->job || params_differ(bif_config_of(s->job), &ev->status.p) ||
        (!job_running(bif_lifecycle(s->job)) && want_cols > s->ncols * 3 / 2))
        start_job(ctx, s, want_cols);
}

/* Adds the columns done since the last frame to the cached picture, which
 * is rebuilt when the map or the labels change. */
static void add_columns(struct view_ctx *ctx, struct bv_state *s, const struct canvas_map *m)
{
    const struct engine_view *ev = ctx->ev;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    if (!s->plot || !same_map(&s->plot_map, m) || s->attr_gen != ev->attr_generation) {
        drop_plot(s);
        s->plot = canvas_plot_create(m, CANVAS_PLOT_DOTS);
        s->plot_map = *m;
        s->added = xcalloc((size_t)s->ncols, 1);
        s->attr_gen = ev->attr_generation;
    }
    int n = bif_ncolumns(s->job);
    for (int i = 0; i < n && i < s->ncols; i++) {
        if (s->added[i] || !bif_column_done(s->job, i))
            continue;
        s->added[i] = 1;
        const struct bif_column *col = bif_column(s->job, i);
        const double *tau = bif_tau_mod(s->job, i);
        int color = column_color(ctx, col);
        for (int k = 0; k < col->npoints; k++)
            if (tau[k] >= b->y0 && tau[k] <= b->y1)
                canvas_plot_point(s->plot, col->alpha, tau[k], color);
    }
}

static void bv_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct bv_state *s = ctx->state;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    ui_axes_layout(ctx, r, b->x0, b->x1, b->y0, b->y1, ui_txt(ctx, "α", "alpha"),
                   ui_txt(ctx, "τ mod 2π", "tau mod 2pi"), &s->ax);
    const struct canvas_rect *area = &s->ax.map.area;
    int want_cols = 2 * area->w;
    if (want_cols > BV_MAX_COLUMNS)
        want_cols = BV_MAX_COLUMNS;
    if (want_cols < BV_MIN_COLUMNS)
        want_cols = BV_MIN_COLUMNS;
    if (area->w <= 0 || area->h <= 0)
        return;
    sync_job(ctx, s, want_cols);
    if (s->job)
        add_columns(ctx, s, &s->ax.map);
}

static void bv_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct bv_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    const struct canvas_axes *ax = &s->ax;
    ui_axes_draw(ctx, c, ax);
    ctx->legend = UI_LEGEND_BIF; /* the header explains the colours */
    if (ax->map.area.w <= 0 || ax->map.area.h <= 0 || !s->job || !s->plot)
        return;
    canvas_plot_render(s->plot, c);
    canvas_vline(c, &ax->map, ev->status.p.alpha, ctx->theme->epoch, CANVAS_LINE_DASHED);
    if (s->zoom.editing)
        ui_zoom_draw_box(ctx, c, &ax->map, &s->zoom.edit, 0);
    const struct job *life = bif_lifecycle(s->job);
    uint64_t done = bif_done_count(s->job);
    int n = bif_ncolumns(s->job);
    char range[64];
    snprintf(range, sizeof range, "%s %.4g-%.4g", ui_txt(ctx, "α", "alpha"), b->x0, b->x1);
    if (job_running(life)) {
        double el = jobs_now() - s->started;
        double left = done > 0 ? el * (double)(n - (int)done) / (double)done : 0;
        snprintf(ctx->note, sizeof ctx->note, "%s  %llu/%d columns, %.1f s left", range,
                 (unsigned long long)done, n, left);
    } else if (s->zoom.editing) {
        snprintf(ctx->note, sizeof ctx->note, "box: arrows move, + - size, Enter zoom, Esc");
    } else {
        snprintf(ctx->note, sizeof ctx->note, "%s  zoom %d%s", range, s->zoom.depth,
                 s->zoom.depth ? " (u back)" : " (drag or x)");
    }
}

/* After a zoom key or drag: the message, and a new job when the view box
 * changed. */
static void zoom_done(struct view_ctx *ctx, struct bv_state *s, enum ui_zoom_event e)
{
    const struct ui_box *nb = ui_zoom_view(&s->zoom);
    if (e == UI_ZOOM_FULL)
        ui_state_message(ctx->st, 1, "bifurcation: zoom stack full (u to go back)");
    if (e == UI_ZOOM_PUSHED)
        ui_state_message(ctx->st, 0, "bifurcation: zoom to alpha %.5g-%.5g", nb->x0, nb->x1);
    if (e == UI_ZOOM_PUSHED || e == UI_ZOOM_BACK)
        s->restart = 1;
}

static enum ui_result bv_key(struct view_ctx *ctx, int key)
{
    struct bv_state *s = ctx->state;
    const struct ui_box *v = ui_zoom_view(&s->zoom);
    const struct canvas_rect *area = &s->ax.map.area;
    enum ui_zoom_event e;
    /* `x`: a box centred on the current alpha, half the view's size */
    enum ui_result r = ui_zoom_key(&s->zoom, key, ctx->ev->status.p.alpha, 0.5 * (v->y0 + v->y1),
                                   2 * area->w, 4 * area->h, &e);
    zoom_done(ctx, s, e);
    return r;
}

/* Cell -> data through the last map (cell centres). */
static void cell_data(const struct canvas_map *m, int x, int y, double *a, double *t)
{
    const struct canvas_rect *r = &m->area;
    *a = m->x0 + (x - r->x + 0.5) / r->w * (m->x1 - m->x0);
    *t = m->y1 - (y - r->y + 0.5) / r->h * (m->y1 - m->y0);
}

static enum ui_result bv_mouse(struct view_ctx *ctx, const struct ui_mouse *me)
{
    struct bv_state *s = ctx->state;
    const struct canvas_map *m = &ctx->last_map;
    const struct canvas_rect *r = &m->area;
    if (r->w <= 0 || r->h <= 0)
        return UI_PASS;
    int inside = me->x0 >= r->x && me->x0 < r->x + r->w && me->y0 >= r->y && me->y0 < r->y + r->h;
    if (!inside)
        return UI_PASS;
    double a0, t0, a1, t1;
    cell_data(m, me->x0, me->y0, &a0, &t0);
    cell_data(m, me->x1, me->y1, &a1, &t1);
    if (me->x0 == me->x1 && me->y0 == me->y1) {
        /* a click: alpha there */
        struct engine_cmd cmd = {.kind = ENGINE_SET_ALPHA};
        cmd.x[0] = round(a0 * 1e4) / 1e4;
        if (cmd.x[0] < 0)
            cmd.x[0] = 0;
        ui_state_send(ctx->st, &cmd);
        ui_state_message(ctx->st, 0, "alpha %g (from the bifurcation diagram)", cmd.x[0]);
        return UI_REDRAW;
    }
    struct ui_box nb = {fmin(a0, a1), fmax(a0, a1), fmin(t0, t1), fmax(t0, t1)};
    /* a drag of one row or column still zooms the other direction only */
    if (me->y0 == me->y1) {
        nb.y0 = ui_zoom_view(&s->zoom)->y0;
        nb.y1 = ui_zoom_view(&s->zoom)->y1;
    }
    if (me->x0 == me->x1)
        return UI_HANDLED;
    zoom_done(ctx, s, ui_zoom_push(&s->zoom, nb));
    return UI_REDRAW;
}

static void bv_finish(struct view_ctx *ctx)
{
    struct bv_state *s = ctx->state;
    if (s->job)
        job_wait(bif_lifecycle(s->job));
}

static const char *const bv_help[] = {
    "drag      zoom into the box (mouse); click: alpha there",
    "x         zoom box: arrows move, + - size, Enter zoom, Esc cancel",
    "u / H     back one zoom / full range",
    NULL,
};

const struct ui_view_def ui_view_bifurcation = {
    .name = "bifurcation",
    .title = "bifurcation diagram τ mod 2π vs α",
    .title_ascii = "bifurcation diagram tau mod 2pi vs alpha",
    .key = '5',
    .help = bv_help,
    .create = bv_create,
    .destroy = bv_destroy,
    .update = bv_update,
    .draw = bv_draw,
    .handle_key = bv_key,
    .handle_mouse = bv_mouse,
    .busy = bv_busy,
    .finish = bv_finish,
    .dashboard = 5,
};
