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
 * zoom, `H` to the full range.  A click sets alpha. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bifurcation.h"
#include "jobs.h"
#include "tui_view.h"
#include "xalloc.h"

enum { BV_MAX_COLUMNS = 1000, BV_MIN_COLUMNS = 20, BV_STACK = 16, BV_MAX_POINTS_MULT = 8 };

struct box {
    double a0, a1, t0, t1;
};

struct bv_state {
    struct bif *job;
    struct box stack[BV_STACK]; /* stack[depth] is the current view */
    int depth;
    struct box edit;            /* the box being edited with keys */
    int editing;
    /* cached picture of the done columns */
    struct canvas_plot *plot;
    struct canvas_map plot_map;
    unsigned char *added;       /* per column: already in the plot */
    int ncols;
    uint64_t attr_gen;
    double started;
};

static void *bv_create(void)
{
    struct bv_state *s = xcalloc(1, sizeof *s);
    s->stack[0] = (struct box){BIF_ALPHA_LO, BIF_ALPHA_HI, 0, MODEL_TWO_PI};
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
        bif_cancel(s->job);
        bif_free(s->job); /* joins */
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
    return s->job && bif_running(s->job);
}

static void start_job(struct view_ctx *ctx, struct bv_state *s, int columns)
{
    drop_job(s);
    const struct box *b = &s->stack[s->depth];
    struct bif_config c;
    bif_default_config(&c);
    c.p = ctx->ev->status.p;
    c.sigma = 0;
    c.alpha_lo = b->a0;
    c.alpha_hi = b->a1;
    c.columns = columns;
    double zoom = MODEL_TWO_PI / (b->t1 - b->t0);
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
    if (bif_start(s->job, ctx->threads) != 0) {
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

static void draw_box(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                     const struct box *b)
{
    int xa, ya, xb, yb;
    double a0 = fmax(b->a0, fmin(m->x0, m->x1)), a1 = fmin(b->a1, fmax(m->x0, m->x1));
    double t0 = fmax(b->t0, m->y0), t1 = fmin(b->t1, m->y1);
    if (!canvas_map_cell(m, a0, t1, &xa, &ya) || !canvas_map_cell(m, a1, t0, &xb, &yb))
        return;
    int bra = ctx->mode == CANVAS_BRAILLE;
    int col = ctx->theme->focus;
    for (int x = xa; x <= xb; x++) {
        canvas_set_cell(c, x, ya, bra ? 0x2500 : '-', col, CANVAS_COLOR_DEFAULT, 0);
        canvas_set_cell(c, x, yb, bra ? 0x2500 : '-', col, CANVAS_COLOR_DEFAULT, 0);
    }
    for (int y = ya; y <= yb; y++) {
        canvas_set_cell(c, xa, y, bra ? 0x2502 : '|', col, CANVAS_COLOR_DEFAULT, 0);
        canvas_set_cell(c, xb, y, bra ? 0x2502 : '|', col, CANVAS_COLOR_DEFAULT, 0);
    }
}

static void bv_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    struct bv_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    const struct box *b = &s->stack[s->depth];
    struct canvas_axes ax;
    ui_axes(ctx, c, r, b->a0, b->a1, b->t0, b->t1, ui_txt(ctx, "α", "alpha"),
            ui_txt(ctx, "τ mod 2π", "tau mod 2pi"), &ax);
    ctx->legend = UI_LEGEND_BIF; /* the header explains the colours */
    int want_cols = 2 * ax.map.area.w;
    if (want_cols > BV_MAX_COLUMNS)
        want_cols = BV_MAX_COLUMNS;
    if (want_cols < BV_MIN_COLUMNS)
        want_cols = BV_MIN_COLUMNS;
    if (ax.map.area.w <= 0 || ax.map.area.h <= 0)
        return;
    if (!s->job || params_differ(bif_config_of(s->job), &ev->status.p) ||
        (!bif_running(s->job) && want_cols > s->ncols * 3 / 2))
        start_job(ctx, s, want_cols);
    if (!s->job)
        return;
    /* the cached picture: rebuilt when the map or the labels change */
    if (!s->plot || !same_map(&s->plot_map, &ax.map) || s->attr_gen != ev->attr_generation) {
        drop_plot(s);
        s->plot = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
        s->plot_map = ax.map;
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
            if (tau[k] >= b->t0 && tau[k] <= b->t1)
                canvas_plot_point(s->plot, col->alpha, tau[k], color);
    }
    canvas_plot_render(s->plot, c);
    canvas_vline(c, &ax.map, ev->status.p.alpha, ctx->theme->epoch, CANVAS_LINE_DASHED);
    if (s->editing)
        draw_box(ctx, c, &ax.map, &s->edit);
    uint64_t done = bif_done_count(s->job);
    char range[64];
    snprintf(range, sizeof range, "%s %.4g-%.4g", ui_txt(ctx, "α", "alpha"), b->a0, b->a1);
    if (bif_running(s->job)) {
        double el = jobs_now() - s->started;
        double left = done > 0 ? el * (double)(n - (int)done) / (double)done : 0;
        snprintf(ctx->note, sizeof ctx->note, "%s  %llu/%d columns, %.1f s left", range,
                 (unsigned long long)done, n, left);
    } else if (s->editing) {
        snprintf(ctx->note, sizeof ctx->note, "box: arrows move, + - size, Enter zoom, Esc");
    } else {
        snprintf(ctx->note, sizeof ctx->note, "%s  zoom %d%s", range, s->depth,
                 s->depth ? " (u back)" : " (drag or x)");
    }
}

static void push_zoom(struct view_ctx *ctx, struct bv_state *s, struct box nb)
{
    if (nb.a1 - nb.a0 < 1e-9 || nb.t1 - nb.t0 < 1e-9)
        return;
    if (s->depth + 1 >= BV_STACK) {
        ui_state_message(ctx->st, 1, "bifurcation: zoom stack full (u to go back)");
        return;
    }
    s->stack[++s->depth] = nb;
    start_job(ctx, s, s->ncols > 0 ? s->ncols : 200);
    ui_state_message(ctx->st, 0, "bifurcation: zoom to alpha %.5g-%.5g", nb.a0, nb.a1);
}

static void clamp_box(struct box *e, const struct box *v)
{
    double w = e->a1 - e->a0, h = e->t1 - e->t0;
    if (w > v->a1 - v->a0)
        w = v->a1 - v->a0;
    if (h > v->t1 - v->t0)
        h = v->t1 - v->t0;
    if (e->a0 < v->a0)
        e->a0 = v->a0;
    if (e->a0 + w > v->a1)
        e->a0 = v->a1 - w;
    if (e->t0 < v->t0)
        e->t0 = v->t0;
    if (e->t0 + h > v->t1)
        e->t0 = v->t1 - h;
    e->a1 = e->a0 + w;
    e->t1 = e->t0 + h;
}

static enum ui_result bv_key(struct view_ctx *ctx, int key)
{
    struct bv_state *s = ctx->state;
    const struct box *v = &s->stack[s->depth];
    if (s->editing) {
        struct box *e = &s->edit;
        double da = (v->a1 - v->a0) / 20, dt = (v->t1 - v->t0) / 20;
        double cw = e->a1 - e->a0, ch = e->t1 - e->t0;
        switch (key) {
        case UI_KEY_LEFT: e->a0 -= da; e->a1 -= da; break;
        case UI_KEY_RIGHT: e->a0 += da; e->a1 += da; break;
        case UI_KEY_UP: e->t0 += dt; e->t1 += dt; break;
        case UI_KEY_DOWN: e->t0 -= dt; e->t1 -= dt; break;
        case '+':
        case '=':
            e->a0 -= cw * 0.1; e->a1 += cw * 0.1; e->t0 -= ch * 0.1; e->t1 += ch * 0.1;
            break;
        case '-':
            e->a0 += cw * 0.1; e->a1 -= cw * 0.1; e->t0 += ch * 0.1; e->t1 -= ch * 0.1;
            break;
        case UI_KEY_ENTER:
            s->editing = 0;
            push_zoom(ctx, s, *e);
            return UI_REDRAW;
        case UI_KEY_ESC:
            s->editing = 0;
            return UI_REDRAW;
        case 'q':
            return UI_PASS;
        default:
            return UI_HANDLED; /* modal: other keys do nothing while editing */
        }
        clamp_box(e, v);
        return UI_REDRAW;
    }
    switch (key) {
    case 'x': {
        /* a box of half the size, centred on the current alpha */
        double a = ctx->ev->status.p.alpha, w = (v->a1 - v->a0) / 4, h = (v->t1 - v->t0) / 4;
        if (!(a > v->a0 && a < v->a1))
            a = 0.5 * (v->a0 + v->a1);
        double t = 0.5 * (v->t0 + v->t1);
        s->edit = (struct box){a - w, a + w, t - h, t + h};
        clamp_box(&s->edit, v);
        s->editing = 1;
        return UI_REDRAW;
    }
    case 'u':
        if (s->depth > 0) {
            s->depth--;
            start_job(ctx, s, s->ncols > 0 ? s->ncols : 200);
        }
        return UI_REDRAW;
    case 'H':
        if (s->depth > 0) {
            s->depth = 0;
            start_job(ctx, s, s->ncols > 0 ? s->ncols : 200);
        }
        return UI_REDRAW;
    default:
        return UI_PASS;
    }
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
    struct box nb = {fmin(a0, a1), fmax(a0, a1), fmin(t0, t1), fmax(t0, t1)};
    /* a drag of one row or column still zooms the other direction only */
    if (me->y0 == me->y1) {
        nb.t0 = s->stack[s->depth].t0;
        nb.t1 = s->stack[s->depth].t1;
    }
    if (me->x0 == me->x1)
        return UI_HANDLED;
    s->editing = 0;
    push_zoom(ctx, s, nb);
    return UI_REDRAW;
}

static void bv_finish(struct view_ctx *ctx)
{
    struct bv_state *s = ctx->state;
    if (s->job)
        bif_wait(s->job);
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
    .draw = bv_draw,
    .handle_key = bv_key,
    .handle_mouse = bv_mouse,
    .busy = bv_busy,
    .finish = bv_finish,
    .dashboard = 5,
};
