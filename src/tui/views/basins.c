/* basins.c: the basin map of the section s = s0 over (v0, tau0) (the
 * paper's Fig. 4), at the engine's alpha, beta, gamma, r without noise,
 * with the live trajectory's section crossings drawn on it.
 *
 * THE MAP.  One basin job (basin.h) classifies every cell against the
 * engine's attractor set (engine_view.attrs, so A and B are the labels of
 * every other view), one cell per half-block pixel of the plot area (two
 * pixels per character cell), so the map is at full resolution at any
 * size and any zoom.  The job runs on worker threads, coarse first; each
 * frame draws what is done, a pending cell taking the colour of the nearest
 * computed coarse cell (basin_job_peek), so the shape shows at once.  The
 * job is restarted (the old one cancelled) when the plot area changes
 * size, the parameters or the attractor set change, or the zoom changes.
 * The section s0 is the engine's initial s0 when the view is first drawn
 * (-0.5 by default) and stays fixed.
 *
 * ZOOM.  Drag a box with the mouse, or `x` for a box (half the view,
 * centred on the cursor) moved with the arrows, resized with + and -,
 * Enter to zoom, Esc to cancel: the box is recomputed at full resolution
 * (the paper's Fig. 4(b)).  `u` goes back one zoom, `H` to the whole
 * section [-3, 3] x [0, 2 pi].
 *
 * CURSOR.  A cursor marks an initial condition (v0, tau0) on the section;
 * while the view has the focus the arrows move it by one pixel (instead of
 * nudging the engine's initial condition), Enter starts the live
 * trajectory there (ENGINE_SET_IC with the section's s0), a click moves it
 * and starts there at once.  It follows the engine's initial condition
 * when that changes elsewhere (the :ic prompt, a click in the section).
 *
 * OVERLAY (`o`, on by default).  Every crossing of s = s0 by the live
 * trajectory in the current epoch (tui_basins.h, ui_cross_impact, from the
 * flights of the engine's ring; at most BS_NEW_PER_FRAME new impacts per
 * frame, the newest) is drawn as one pixel at (v, tau mod 2 pi) in the
 * marker colour of the basin of its cell (yellow in A, white in B), the
 * last BS_CROSS_KEEP of them; a new epoch clears them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "basin.h"
#include "jobs.h"
#include "tui_basins.h"
#include "tui_view.h"
#include "xalloc.h"

enum {
    BS_STACK = 16,          /* zoom levels kept */
    BS_CROSS_KEEP = 4096,   /* overlay crossings kept (the newest) */
    BS_NEW_PER_FRAME = 2048, /* newest impacts scanned for crossings per frame (~3 ms) */
    BS_SIDE_W = 22,         /* legend column on the right ... */
    BS_SIDE_MIN_W = 64,     /* ... when the pane is at least this wide */
    BS_MAX_CODES = ATTR_MAX + 5
};

#define BS_S0_DEFAULT (-0.5)
#define BS_V_LO (-3.0)
#define BS_V_HI 3.0

struct bs_state {
    struct basin_job *job;
    struct model_params jp;     /* the job's parameters */
    uint64_t attr_gen;          /* ... and attractor set generation */
    int chaotic;                /* the set's chaotic index */
    int nattr;
    char label[ATTR_MAX][12];
    double started;
    double first_coarse;        /* seconds from start to the coarse picture (0: not yet) */
    int drawn_done;             /* a frame was drawn after the job finished */
    double last_draw;           /* jobs_now() of the last draw */
    /* the view */
    struct ui_box stack[BS_STACK];
    int depth;
    struct ui_box edit;
    int editing;
    double s_sec;
    int s_set;
    struct basin_spec vspec;    /* box + pixel size of the last draw (width 0: none) */
    /* cursor */
    double cv, ct;
    double seen_v0, seen_tau0;  /* engine initial condition last seen */
    double kv, kt;              /* the cursor point classified exactly ... */
    uint64_t kgen;              /* ... against this attractor set ... */
    int kcode, kvalid;          /* ... with this result */
    /* overlay */
    int overlay;
    struct ui_crossing cross[BS_CROSS_KEEP];
    int ncross, chead;          /* ring: newest at chead - 1 */
    uint64_t ctotal;            /* crossings this epoch */
    uint32_t cepoch;
    uint64_t clast_n;           /* impact number of the last impact scanned */
    int cvalid;
};

/* ---------------------------------------------------------------- helpers */

void ui_box_clamp(struct ui_box *e, const struct ui_box *v)
{
    double w = e->v1 - e->v0, h = e->t1 - e->t0;
    if (!(w > 0))
        w = (v->v1 - v->v0) / 4;
    if (!(h > 0))
        h = (v->t1 - v->t0) / 4;
    if (w > v->v1 - v->v0)
        w = v->v1 - v->v0;
    if (h > v->t1 - v->t0)
        h = v->t1 - v->t0;
    if (!(e->v0 >= v->v0))
        e->v0 = v->v0;
    if (e->v0 + w > v->v1)
        e->v0 = v->v1 - w;
    if (!(e->t0 >= v->t0))
        e->t0 = v->t0;
    if (e->t0 + h > v->t1)
        e->t0 = v->t1 - h;
    e->v1 = e->v0 + w;
    e->t1 = e->t0 + h;
}

struct ui_box ui_box_start(const struct ui_box *view, double v, double t)
{
    double w = (view->v1 - view->v0) / 4, h = (view->t1 - view->t0) / 4;
    if (!(v >= view->v0 && v <= view->v1))
        v = 0.5 * (view->v0 + view->v1);
    if (!(t >= view->t0 && t <= view->t1))
        t = 0.5 * (view->t0 + view->t1);
    struct ui_box b = {v - w, v + w, t - h, t + h};
    ui_box_clamp(&b, view);
    return b;
}

int ui_box_key(struct ui_box *e, const struct ui_box *view, int pw, int ph, int key)
{
    double dv = (view->v1 - view->v0) / UI_BOX_MOVE_FRACTION;
    double dt = (view->t1 - view->t0) / UI_BOX_MOVE_FRACTION;
    double w = e->v1 - e->v0, h = e->t1 - e->t0;
    double minw = UI_BOX_MIN_PIXELS * (view->v1 - view->v0) / (pw > 0 ? pw : 1);
    double minh = UI_BOX_MIN_PIXELS * (view->t1 - view->t0) / (ph > 0 ? ph : 1);
    double cv = 0.5 * (e->v0 + e->v1), ct = 0.5 * (e->t0 + e->t1);
    switch (key) {
    case UI_KEY_LEFT: e->v0 -= dv; e->v1 -= dv; break;
    case UI_KEY_RIGHT: e->v0 += dv; e->v1 += dv; break;
    case UI_KEY_UP: e->t0 += dt; e->t1 += dt; break;
    case UI_KEY_DOWN: e->t0 -= dt; e->t1 -= dt; break;
    case '+':
    case '=':
        w *= 1 + 2 * UI_BOX_RESIZE;
        h *= 1 + 2 * UI_BOX_RESIZE;
        *e = (struct ui_box){cv - w / 2, cv + w / 2, ct - h / 2, ct + h / 2};
        break;
    case '-':
        w = fmax(w * (1 - 2 * UI_BOX_RESIZE), minw);
        h = fmax(h * (1 - 2 * UI_BOX_RESIZE), minh);
        *e = (struct ui_box){cv - w / 2, cv + w / 2, ct - h / 2, ct + h / 2};
        break;
    default:
        return 0;
    }
    ui_box_clamp(e, view);
    return 1;
}

struct ui_box ui_box_from_pixels(const struct ui_box *view, int pw, int ph, int pxa, int pya,
                                 int pxb, int pyb)
{
    if (pw < 1)
        pw = 1;
    if (ph < 1)
        ph = 1;
    int x0 = pxa < pxb ? pxa : pxb, x1 = pxa < pxb ? pxb : pxa;
    int y0 = pya < pyb ? pya : pyb, y1 = pya < pyb ? pyb : pya;
    x0 = x0 < 0 ? 0 : x0 >= pw ? pw - 1 : x0;
    x1 = x1 < 0 ? 0 : x1 >= pw ? pw - 1 : x1;
    y0 = y0 < 0 ? 0 : y0 >= ph ? ph - 1 : y0;
    y1 = y1 < 0 ? 0 : y1 >= ph ? ph - 1 : y1;
    double dv = (view->v1 - view->v0) / pw, dt = (view->t1 - view->t0) / ph;
    struct ui_box b;
    b.v0 = view->v0 + x0 * dv;
    b.v1 = x1 + 1 == pw ? view->v1 : view->v0 + (x1 + 1) * dv;
    /* pixel row 0 is the top: the highest tau0 */
    b.t1 = view->t1 - y0 * dt;
    b.t0 = y1 + 1 == ph ? view->t0 : view->t1 - (y1 + 1) * dt;
    return b;
}

int ui_basin_fill_color(const struct ui_theme *t, int code, int chaotic)
{
    if (code >= 0)
        return ui_label_color(t, code, chaotic);
    switch (code) {
    case ATTR_NEW_CYCLE: return t->label[3];
    case ATTR_CHAOS: return t->chaotic;
    case ATTR_UNRESOLVED: return t->unknown;
    case ATTR_FAILED: return t->error;
    default: return CANVAS_COLOR_DEFAULT;
    }
}

int ui_basin_marker_color(int code)
{
    static const int marker[6] = {226, 231, 201, 46, 51, 16};
    if (code >= 0)
        return marker[code % 6];
    return code == BASIN_PENDING ? 231 : 16;
}

int ui_basin_lookup(const struct basin_job *job, double v, double tau, int *code)
{
    int i, j;
    if (!job || basin_spec_locate(basin_job_spec(job), v, tau, &i, &j) != 0)
        return -1;
    *code = basin_job_peek(job, i, j);
    return 0;
}

/* ------------------------------------------------------------------ state */

static void *bs_create(void)
{
    struct bs_state *s = xcalloc(1, sizeof *s);
    s->stack[0] = (struct ui_box){BS_V_LO, BS_V_HI, 0, MODEL_TWO_PI};
    s->overlay = 1;
    s->seen_v0 = s->seen_tau0 = NAN;
    s->cv = 0;
    s->ct = MODEL_TWO_PI / 2;
    return s;
}

static void drop_job(struct bs_state *s)
{
    basin_job_free(s->job); /* cancels and joins a running job */
    s->job = NULL;
}

static void bs_destroy(void *p)
{
    struct bs_state *s = p;
    if (!s)
        return;
    drop_job(s);
    free(s);
}

static int bs_busy(void *p)
{
    struct bs_state *s = p;
    /* until one frame shows the finished job (else "99%" could stay up) */
    /* running, or finished and not yet shown while the view is on screen
     * (one more frame, so "99%" is not left up; a hidden view is not drawn,
     * so it does not keep the loop awake) */
    if (!s->job || s->drawn_done)
        return 0;
    return !basin_job_finished(s->job) || jobs_now() - s->last_draw < 1.0;
}

static int same_params(const struct model_params *a, const struct model_params *b)
{
    return a->alpha == b->alpha && a->beta == b->beta && a->gamma == b->gamma && a->r == b->r;
}

static int same_spec(const struct basin_spec *a, const struct basin_spec *b)
{
    return a->width == b->width && a->height == b->height && a->v0_lo == b->v0_lo &&
           a->v0_hi == b->v0_hi && a->tau0_lo == b->tau0_lo && a->tau0_hi == b->tau0_hi &&
           a->s0 == b->s0;
}

static void start_job(struct view_ctx *ctx, struct bs_state *s, const struct basin_spec *spec)
{
    const struct engine_view *ev = ctx->ev;
    drop_job(s);
    s->job = basin_job_new(&ev->attrs, spec, 0, 0, NULL, NULL);
    if (!s->job) {
        ui_state_message(ctx->st, 1, "basins: cannot start a %dx%d grid", spec->width,
                         spec->height);
        return;
    }
    s->jp = ev->status.p;
    s->attr_gen = ev->attr_generation;
    s->chaotic = ev->attrs.chaotic_index;
    s->nattr = ev->attrs.n < ATTR_MAX ? ev->attrs.n : ATTR_MAX;
    for (int k = 0; k < s->nattr; k++)
        snprintf(s->label[k], sizeof s->label[k], "%s", ev->attrs.a[k].label);
    s->started = jobs_now();
    s->first_coarse = 0;
    s->drawn_done = 0;
    if (basin_job_start(s->job, ctx->threads, NULL) != 0)
        basin_job_run(s->job, 1, NULL); /* no thread: here (blocks) */
}

/* ------------------------------------------------------------------ overlay */

static void cross_clear(struct bs_state *s)
{
    s->ncross = s->chead = 0;
    s->ctotal = 0;
}

static void cross_push(struct bs_state *s, const struct ui_crossing *c)
{
    s->cross[s->chead] = *c;
    s->chead = (s->chead + 1) % BS_CROSS_KEEP;
    if (s->ncross < BS_CROSS_KEEP)
        s->ncross++;
    s->ctotal++;
}

/* New impacts of the current epoch -> crossings of the section. */
static void cross_update(struct view_ctx *ctx, struct bs_state *s)
{
    const struct engine_view *ev = ctx->ev;
    if (!s->cvalid || ev->status.epoch != s->cepoch) {
        cross_clear(s);
        s->cepoch = ev->status.epoch;
        s->clast_n = 0;
        s->cvalid = 1;
    }
    int first = ui_epoch_first(ev);
    int k = ev->count;
    int budget = BS_NEW_PER_FRAME;
    while (k > first && budget > 0 && ui_ring_at(ev, k - 1)->n > s->clast_n) {
        k--;
        budget--;
    }
    for (; k < ev->count; k++) {
        const struct engine_impact *im = ui_ring_at(ev, k);
        if (im->n <= s->clast_n)
            continue;
        struct ui_crossing c[8];
        int n = ui_cross_impact(&ev->status.p, im, s->s_sec, c, 8);
        for (int i = 0; i < n; i++)
            cross_push(s, &c[i]);
        s->clast_n = im->n;
    }
}

/* ------------------------------------------------------------------ drawing */

static void axes(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r,
                 const struct ui_box *b, struct canvas_axes *ax)
{
    memset(ax, 0, sizeof *ax);
    ax->outer = r;
    ax->x_min = b->v0;
    ax->x_max = b->v1;
    ax->y_min = b->t0;
    ax->y_max = b->t1;
    ax->x_title = ui_txt(ctx, "v₀", "v0");
    ax->y_title = ui_txt(ctx, "τ₀", "tau0");
    ax->fg = ctx->theme->dim;
    canvas_axes_layout(ax);
    /* the x labels are dropped when a nice tick sits on the right end (its
     * label would stick out): give it room on the right instead of
     * changing the range, which is the grid's */
    if (!(ax->shown & CANVAS_AXES_XLABELS) && r.w >= 24 && r.h >= 6) {
        ax->outer.w = r.w - 3;
        ax->x_min = b->v0;
        ax->x_max = b->v1;
        ax->y_min = b->t0;
        ax->y_max = b->t1;
        canvas_axes_layout(ax);
    }
    canvas_axes_draw(c, ax);
    ctx->last_map = ax->map;
}

/* The basin of the cursor point itself (not of its cell's centre): one
 * classification on this thread when the cursor or the set changes (a few
 * hundred impacts typically, at most the grid's budget). */
static int cursor_basin(struct view_ctx *ctx, struct bs_state *s)
{
    const struct engine_view *ev = ctx->ev;
    if (!s->job || !ev->attr_ready || ev->attr_generation != s->attr_gen)
        return BASIN_PENDING; /* the set of the job is not at hand */
    if (!s->kvalid || s->kv != s->cv || s->kt != s->ct || s->kgen != s->attr_gen) {
        const struct basin_spec *sp = basin_job_spec(s->job);
        s->kcode = attr_classify_ic(&ev->attrs, sp->s0, s->cv, s->ct, sp->max_impacts, NULL,
                                    NULL, NULL);
        s->kv = s->cv;
        s->kt = s->ct;
        s->kgen = s->attr_gen;
        s->kvalid = 1;
    }
    return s->kcode;
}

static uint32_t swatch_glyph(const struct view_ctx *ctx, int color)
{
    if (ctx->mode == CANVAS_ASCII || ctx->depth == CANVAS_DEPTH_NONE)
        return (uint32_t)(unsigned char)canvas_half_ascii(color);
    return 0x2588;
}

static void draw_box(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                     const struct ui_box *b)
{
    int xa, ya, xb, yb;
    double v0 = fmax(b->v0, m->x0), v1 = fmin(b->v1, m->x1);
    double t0 = fmax(b->t0, m->y0), t1 = fmin(b->t1, m->y1);
    /* the cells holding the box's corners (just inside its far edges) */
    double ev = (m->x1 - m->x0) * 1e-9, et = (m->y1 - m->y0) * 1e-9;
    if (!canvas_map_cell(m, v0, t1 - et, &xa, &ya) || !canvas_map_cell(m, v1 - ev, t0, &xb, &yb))
        return;
    int bra = ctx->mode == CANVAS_BRAILLE;
    int col = ctx->theme->focus;
    for (int x = xa; x <= xb; x++) {
        canvas_set_cell(c, x, ya, bra ? 0x2500 : '-', col, CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
        canvas_set_cell(c, x, yb, bra ? 0x2500 : '-', col, CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    }
    for (int y = ya; y <= yb; y++) {
        canvas_set_cell(c, xa, y, bra ? 0x2502 : '|', col, CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
        canvas_set_cell(c, xb, y, bra ? 0x2502 : '|', col, CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    }
}

static const char *code_name(const struct bs_state *s, int code)
{
    if (code >= 0)
        return code < s->nattr ? s->label[code] : "?";
    switch (code) {
    case ATTR_NEW_CYCLE: return "other";
    case ATTR_CHAOS: return "chaotic";
    case ATTR_UNRESOLVED: return "unresolved";
    case ATTR_FAILED: return "failed";
    default: return "pending";
    }
}

/* Progress "37% 1.2 s left" or "100%" into buf (no time once done, so a
 * snapshot is a function of its options). */
static void progress_text(const struct bs_state *s, char *buf, size_t cap)
{
    uint64_t done, total;
    basin_job_progress(s->job, &done, &total);
    double pct = total ? 100.0 * (double)done / (double)total : 100;
    double el = basin_job_seconds(s->job);
    if (basin_job_finished(s->job) && done == total)
        snprintf(buf, cap, "100%%");
    else if (basin_job_finished(s->job))
        snprintf(buf, cap, "%.0f%% stopped", pct);
    else {
        double left = done > 0 ? el * (double)(total - done) / (double)done : 0;
        snprintf(buf, cap, "%.0f%% %.1f s left", pct > 99 ? 99 : pct, left);
    }
}

static int side_line(struct view_ctx *ctx, struct canvas *c, const struct canvas_rect *side,
                     int row, const char *text, int fg)
{
    if (row >= side->h)
        return row;
    canvas_text(c, side->x + 1, side->y + row, text, side->w - 1, fg, CANVAS_COLOR_DEFAULT, 0);
    return row + 1;
}

static int side_swatch(struct view_ctx *ctx, struct canvas *c, const struct canvas_rect *side,
                       int row, int color, uint32_t glyph, const char *text)
{
    if (row >= side->h)
        return row;
    canvas_set_cell(c, side->x + 1, side->y + row, glyph, color, CANVAS_COLOR_DEFAULT, 0);
    canvas_set_cell(c, side->x + 2, side->y + row, glyph, color, CANVAS_COLOR_DEFAULT, 0);
    canvas_text(c, side->x + 4, side->y + row, text, side->w - 4, ctx->theme->fg,
                CANVAS_COLOR_DEFAULT, 0);
    return row + 1;
}

static void bs_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    struct bs_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    const struct ui_theme *th = ctx->theme;
    s->last_draw = jobs_now();
    if (!s->s_set) {
        s->s_sec = ev->status.s0 > -1 && ev->status.s0 < 0 ? ev->status.s0 : BS_S0_DEFAULT;
        s->s_set = 1;
    }
    const struct ui_box *b = &s->stack[s->depth];
    /* the cursor follows the engine's initial condition when it changes */
    if (ev->status.v0 != s->seen_v0 || ev->status.tau0 != s->seen_tau0) {
        s->seen_v0 = ev->status.v0;
        s->seen_tau0 = ev->status.tau0;
        s->cv = ev->status.v0;
        s->ct = fmod(ev->status.tau0, MODEL_TWO_PI);
        if (s->ct < 0)
            s->ct += MODEL_TWO_PI;
    }
    struct canvas_rect plot = r, side = {0, 0, 0, 0};
    if (r.w >= BS_SIDE_MIN_W) {
        plot.w = r.w - BS_SIDE_W;
        side = (struct canvas_rect){r.x + plot.w, r.y, BS_SIDE_W, r.h};
    }
    struct canvas_axes ax;
    axes(ctx, c, plot, b, &ax);
    const struct canvas_map *m = &ax.map;
    int pw = m->area.w, ph = 2 * m->area.h;
    s->vspec.width = 0;
    if (pw <= 0 || m->area.h <= 0)
        return;
    struct basin_spec spec = basin_default_spec();
    spec.width = pw;
    spec.height = ph;
    spec.v0_lo = b->v0;
    spec.v0_hi = b->v1;
    spec.tau0_lo = b->t0;
    spec.tau0_hi = b->t1;
    spec.s0 = s->s_sec;
    s->vspec = spec;

    /* the job: at these parameters, this attractor set, this grid */
    int attrs_ok = ev->attr_ready && same_params(&ev->attrs.p, &ev->status.p);
    if (s->job && (!same_params(&s->jp, &ev->status.p) || (attrs_ok && s->attr_gen != ev->attr_generation)))
        drop_job(s);
    if (attrs_ok && (!s->job || !same_spec(basin_job_spec(s->job), &spec)))
        start_job(ctx, s, &spec);
    cross_update(ctx, s);

    long long count[BS_MAX_CODES] = {0};
    long long exact = 0;
    if (s->job) {
        int fin = basin_job_finished(s->job); /* before reading the cells */
        struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_HALF);
        for (int py = 0; py < ph; py++) {
            int j = ph - 1 - py;
            for (int px = 0; px < pw; px++) {
                int code = basin_job_cell(s->job, px, j, NULL);
                if (code != BASIN_PENDING) {
                    exact++;
                    int slot = code >= 0 ? (code < ATTR_MAX ? code : ATTR_MAX - 1)
                                         : ATTR_MAX - 1 - code; /* -1..-4 -> MAX..MAX+3 */
                    if (slot >= 0 && slot < BS_MAX_CODES)
                        count[slot]++;
                } else {
                    code = basin_job_peek(s->job, px, j);
                }
                if (code != BASIN_PENDING)
                    canvas_plot_pixel(p, px, py, ui_basin_fill_color(th, code, s->chaotic));
            }
        }
        if (s->first_coarse == 0 && basin_job_levels_done(s->job) >= 1)
            s->first_coarse = jobs_now() - s->started;
        if (s->overlay)
            for (int k = 0; k < s->ncross; k++) {
                const struct ui_crossing *q = &s->cross[k];
                int i, j, code;
                if (basin_spec_locate(&spec, q->v, q->tau_mod, &i, &j) != 0)
                    continue;
                ui_basin_lookup(s->job, q->v, q->tau_mod, &code);
                canvas_plot_pixel(p, i, ph - 1 - j, ui_basin_marker_color(code));
            }
        canvas_plot_render(p, c);
        canvas_plot_free(p);
        if (fin)
            s->drawn_done = 1;
    }
    /* the cursor */
    int ci, cj, cursor_code = BASIN_PENDING, cursor_in = 0;
    if (basin_spec_locate(&spec, s->cv, s->ct, &ci, &cj) == 0) {
        cursor_in = 1;
        int x = m->area.x + ci, y = m->area.y + (ph - 1 - cj) / 2;
        if (s->job)
            cursor_code = basin_job_peek(s->job, ci, cj);
        const struct canvas_cell *cell = canvas_cell(c, x, y);
        int bg = cell ? cell->bg : CANVAS_COLOR_DEFAULT;
        if (cell && cell->glyph == 0x2588)
            bg = cell->fg;
        canvas_set_cell(c, x, y, ctx->mode == CANVAS_BRAILLE ? 0x253C : 'X', 231, bg,
                        CANVAS_ATTR_BOLD);
    }
    if (s->editing)
        draw_box(ctx, c, m, &s->edit);

    /* texts: progress and fractions */
    char prog[48] = "";
    if (s->job)
        progress_text(s, prog, sizeof prog);
    char frac[160] = "";
    size_t fl = 0;
    for (int slot = 0; slot < BS_MAX_CODES && exact > 0; slot++) {
        if (!count[slot])
            continue;
        int code = slot < ATTR_MAX ? slot : ATTR_MAX - 1 - slot;
        int n = snprintf(frac + fl, sizeof frac - fl, "%s%s %.1f%%", fl ? " " : "",
                         code_name(s, code), 100.0 * (double)count[slot] / (double)exact);
        if (n < 0 || (size_t)n >= sizeof frac - fl)
            break;
        fl += (size_t)n;
    }
    if (!attrs_ok && !s->job)
        snprintf(ctx->note, sizeof ctx->note, "finding the attractors at %s=%g ...",
                 ui_txt(ctx, "α", "alpha"), ev->status.p.alpha);
    else if (s->editing)
        snprintf(ctx->note, sizeof ctx->note, "box: arrows move, + - size, Enter zoom, Esc");
    else if (side.w > 0)
        snprintf(ctx->note, sizeof ctx->note, "%s", prog);
    else
        snprintf(ctx->note, sizeof ctx->note, "%.30s  %.60s", prog, frac);
    ctx->legend = side.w == 0;

    if (side.w <= 0)
        return;
    /* the legend column, most important first (it is cut at the bottom) */
    char line[96];
    int row = 0;
    snprintf(line, sizeof line, "s0=%g %s%.5g", s->s_sec, ui_txt(ctx, "α=", "alpha="),
             s->job ? s->jp.alpha : ev->status.p.alpha);
    row = side_line(ctx, c, &side, row, line, th->title);
    for (int slot = 0; slot < BS_MAX_CODES; slot++) {
        if (!count[slot] && !(slot < s->nattr && s->job))
            continue;
        int code = slot < ATTR_MAX ? slot : ATTR_MAX - 1 - slot;
        int col = ui_basin_fill_color(th, code, s->chaotic);
        snprintf(line, sizeof line, "%-10s %5.1f%%", code_name(s, code),
                 exact ? 100.0 * (double)count[slot] / (double)exact : 0.0);
        row = side_swatch(ctx, c, &side, row, col, swatch_glyph(ctx, col), line);
    }
    if (s->job) {
        snprintf(line, sizeof line, "%dx%d %s", pw, ph, prog);
        row = side_line(ctx, c, &side, row, line, th->fg);
    } else {
        row = side_line(ctx, c, &side, row, "finding attractors", th->dim);
    }
    const struct ui_box *shown = s->editing ? &s->edit : b;
    if (s->editing)
        row = side_line(ctx, c, &side, row, "box (Enter zooms)", th->focus);
    else {
        snprintf(line, sizeof line, "zoom %d %s", s->depth, s->depth ? "(u back, H)" : "(x, drag)");
        row = side_line(ctx, c, &side, row, line, th->dim);
    }
    snprintf(line, sizeof line, "%s %.4g..%.4g", ui_txt(ctx, "v₀", "v0"), shown->v0, shown->v1);
    row = side_line(ctx, c, &side, row, line, s->editing ? th->focus : th->dim);
    snprintf(line, sizeof line, "%s %.4g..%.4g", ui_txt(ctx, "τ₀", "tau0"), shown->t0, shown->t1);
    row = side_line(ctx, c, &side, row, line, s->editing ? th->focus : th->dim);
    row++;
    row = side_line(ctx, c, &side, row, "cursor (Enter: start)", th->title);
    if (cursor_in) {
        snprintf(line, sizeof line, "%s%.4g %s%.4g", ui_txt(ctx, "v₀=", "v0="), s->cv,
                 ui_txt(ctx, "τ₀=", "tau0="), s->ct);
        row = side_line(ctx, c, &side, row, line, th->fg);
        int exact_code = cursor_basin(ctx, s);
        if (exact_code == BASIN_PENDING)
            exact_code = cursor_code;
        if (exact_code == cursor_code || cursor_code == BASIN_PENDING)
            snprintf(line, sizeof line, "basin %s", code_name(s, exact_code));
        else /* the cell's centre is elsewhere: the basins are finer than a pixel */
            snprintf(line, sizeof line, "basin %s (cell %s)", code_name(s, exact_code),
                     code_name(s, cursor_code));
        row = side_line(ctx, c, &side, row, line, th->fg);
    } else {
        row = side_line(ctx, c, &side, row, "outside the box", th->dim);
    }
    row++;
    snprintf(line, sizeof line, "overlay (o) %s", s->overlay ? "on" : "off");
    row = side_line(ctx, c, &side, row, line, th->title);
    if (s->overlay && row < side.h) {
        /* "X in A  X in B": the marker colours */
        int x = side.x + 1;
        for (int k = 0; k < s->nattr && k < 2; k++) {
            int col = ui_basin_marker_color(k);
            canvas_set_cell(c, x, side.y + row, swatch_glyph(ctx, col), col, CANVAS_COLOR_DEFAULT, 0);
            snprintf(line, sizeof line, "in %s", s->label[k]);
            x += 2 + canvas_text(c, x + 2, side.y + row, line, side.x + side.w - x - 2, th->fg,
                                 CANVAS_COLOR_DEFAULT, 0) + 1;
        }
        row++;
        snprintf(line, sizeof line, "epoch %u: %llu", (unsigned)ev->status.epoch,
                 (unsigned long long)s->ctotal);
        row = side_line(ctx, c, &side, row, line, th->epoch);
    }
}

/* ------------------------------------------------------------------ input */

static void push_zoom(struct view_ctx *ctx, struct bs_state *s, struct ui_box nb)
{
    if (!(nb.v1 - nb.v0 > 1e-12) || !(nb.t1 - nb.t0 > 1e-12))
        return;
    if (s->depth + 1 >= BS_STACK) {
        ui_state_message(ctx->st, 1, "basins: zoom stack full (u to go back)");
        return;
    }
    s->stack[++s->depth] = nb;
    ui_state_message(ctx->st, 0, "basins: zoom to v0 %.6g..%.6g, tau0 %.6g..%.6g", nb.v0, nb.v1,
                     nb.t0, nb.t1);
}

static void start_here(struct view_ctx *ctx, struct bs_state *s)
{
    struct engine_cmd cmd = {.kind = ENGINE_SET_IC};
    cmd.x[0] = s->s_sec;
    cmd.x[1] = s->cv;
    cmd.x[2] = s->ct;
    ui_state_send(ctx->st, &cmd);
    s->seen_v0 = s->cv; /* the cursor stays where it is */
    s->seen_tau0 = s->ct;
    int code = cursor_basin(ctx, s);
    ui_state_message(ctx->st, 0, "start at s0=%g v0=%.6g tau0=%.6g (basin %s)", s->s_sec, s->cv,
                     s->ct, code_name(s, code));
}

/* Moves the cursor by (di, dj) pixels of the last drawn grid. */
static int move_cursor(struct bs_state *s, int di, int dj)
{
    const struct basin_spec *sp = &s->vspec;
    if (sp->width <= 0)
        return 0;
    int i, j;
    if (basin_spec_locate(sp, s->cv, s->ct, &i, &j) != 0) {
        i = sp->width / 2; /* outside the box: start from its centre */
        j = sp->height / 2;
        di = dj = 0;
    }
    i += di;
    j += dj;
    i = i < 0 ? 0 : i >= sp->width ? sp->width - 1 : i;
    j = j < 0 ? 0 : j >= sp->height ? sp->height - 1 : j;
    s->cv = basin_cell_v0(sp, i);
    s->ct = basin_cell_tau0(sp, j);
    return 1;
}

static enum ui_result bs_key(struct view_ctx *ctx, int key)
{
    struct bs_state *s = ctx->state;
    const struct ui_box *v = &s->stack[s->depth];
    if (s->editing) {
        if (ui_box_key(&s->edit, v, s->vspec.width, s->vspec.height, key))
            return UI_REDRAW;
        switch (key) {
        case UI_KEY_ENTER:
        case '\r':
            s->editing = 0;
            push_zoom(ctx, s, s->edit);
            return UI_REDRAW;
        case UI_KEY_ESC:
            s->editing = 0;
            return UI_REDRAW;
        case 'q':
            return UI_PASS;
        default:
            return UI_HANDLED; /* modal while editing */
        }
    }
    switch (key) {
    case 'x':
        s->edit = ui_box_start(v, s->cv, s->ct);
        s->editing = 1;
        return UI_REDRAW;
    case 'u':
        if (s->depth > 0)
            s->depth--;
        return UI_REDRAW;
    case 'H':
        s->depth = 0;
        return UI_REDRAW;
    case 'o':
        s->overlay = !s->overlay;
        ui_state_message(ctx->st, 0, "basins: overlay %s", s->overlay ? "on" : "off");
        return UI_REDRAW;
    case UI_KEY_LEFT: return move_cursor(s, -1, 0) ? UI_REDRAW : UI_PASS;
    case UI_KEY_RIGHT: return move_cursor(s, 1, 0) ? UI_REDRAW : UI_PASS;
    case UI_KEY_UP: return move_cursor(s, 0, 1) ? UI_REDRAW : UI_PASS;
    case UI_KEY_DOWN: return move_cursor(s, 0, -1) ? UI_REDRAW : UI_PASS;
    case UI_KEY_ENTER:
    case '\r':
        start_here(ctx, s);
        return UI_REDRAW;
    default:
        return UI_PASS;
    }
}

static enum ui_result bs_mouse(struct view_ctx *ctx, const struct ui_mouse *me)
{
    struct bs_state *s = ctx->state;
    const struct canvas_rect *a = &ctx->last_map.area;
    if (a->w <= 0 || a->h <= 0 || s->vspec.width <= 0)
        return UI_PASS;
    if (me->x0 < a->x || me->x0 >= a->x + a->w || me->y0 < a->y || me->y0 >= a->y + a->h)
        return UI_PASS;
    int pw = s->vspec.width, ph = s->vspec.height;
    if (me->x0 == me->x1 && me->y0 == me->y1) {
        /* a click: the cursor there (the cell's lower pixel), and start */
        int i = me->x0 - a->x, j = ph - 1 - (2 * (me->y0 - a->y) + 1);
        s->cv = basin_cell_v0(&s->vspec, i);
        s->ct = basin_cell_tau0(&s->vspec, j < 0 ? 0 : j);
        start_here(ctx, s);
        return UI_REDRAW;
    }
    int ya = me->y0 < me->y1 ? me->y0 : me->y1, yb = me->y0 < me->y1 ? me->y1 : me->y0;
    struct ui_box nb = ui_box_from_pixels(&s->stack[s->depth], pw, ph, me->x0 - a->x,
                                          2 * (ya - a->y), me->x1 - a->x, 2 * (yb - a->y) + 1);
    s->editing = 0;
    push_zoom(ctx, s, nb);
    return UI_REDRAW;
}

static void bs_finish(struct view_ctx *ctx)
{
    struct bs_state *s = ctx->state;
    if (s->job)
        basin_job_wait(s->job);
}

static const char *const bs_help[] = {
    "arrows    move the cursor by one pixel (instead of the initial condition)",
    "Enter     start the live trajectory at the cursor (v0, tau0 on s0)",
    "click     cursor there and start; drag: zoom into the box",
    "x         zoom box: arrows move, + - size, Enter zoom, Esc cancel",
    "u / H     back one zoom / the whole section",
    "o         overlay of the trajectory's section crossings on / off",
    NULL,
};

const struct ui_view_def ui_view_basins = {
    .name = "basins",
    .title = "basins of attraction on s = s₀ (v₀, τ₀)",
    .title_ascii = "basins of attraction on s = s0 (v0, tau0)",
    .key = '6',
    .help = bs_help,
    .create = bs_create,
    .destroy = bs_destroy,
    .draw = bs_draw,
    .handle_key = bs_key,
    .handle_mouse = bs_mouse,
    .busy = bs_busy,
    .finish = bs_finish,
    .dashboard = 0,
};
