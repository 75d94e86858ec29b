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
 * trajectory in the current epoch (ui_cross_impact, from the flights of the
 * engine's ring, with the core's certified finder section.h; at most
 * BS_NEW_PER_FRAME new impacts per frame, the newest) is drawn as one pixel
 * at (v, tau mod 2 pi) in the marker colour of the basin of its cell
 * (yellow in A, white in B), the last BS_CROSS_KEEP of them; a new epoch
 * clears them.
 *
 * SADDLE ORBITS (`s`, off by default).  The unstable periodic orbits of
 * the chaotic saddle at the engine's parameters (saddleview.h: periods up
 * to SADDLEVIEW_ORBIT_QMAX, found by close returns of transients and
 * Newton, seek.h), drawn where their flights cross s = s0: a bold '×'
 * ('&' in ASCII) on the basin colour of its cell.  The saddle lies on the
 * boundary between the basins, so these points sit on it.  Computed by a
 * background job when switched on and when the parameters change.
 *
 * UPDATE AND DRAW.  bs_update does everything that changes the view's
 * state: the section and the cursor follow the engine, the layout gives
 * the grid, the job is (re)started, new crossings are found, and the cells
 * done so far are copied into the frame's picture (codes, counts, overlay
 * markers, the cursor's basin, the progress text).  bs_draw draws that
 * picture and its legend and changes nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "basin.h"
#include "jobs.h"
#include "map.h"
#include "saddleview.h"
#include "section.h"
#include "tui_basins.h"
#include "tui_view.h"
#include "xalloc.h"

enum {
    BS_CROSS_KEEP = 4096,   /* overlay crossings kept (the newest) */
    BS_NEW_PER_FRAME = 2048, /* newest impacts scanned for crossings per frame (~3 ms) */
    BS_SIDE_W = 22,         /* legend column on the right ... */
    BS_SIDE_MIN_W = 64,     /* ... when the pane is at least this wide */
    BS_MAX_CODES = ATTR_MAX + 5
};

#define BS_S0_DEFAULT (-0.5)
#define BS_V_LO (-3.0)
#define BS_V_HI 3.0

/* An overlay point of the frame: its half-block pixel and colour. */
struct bs_mark {
    int px, py, color;
};

/* A saddle orbit's crossing in the frame: its pixel. */
struct bs_smark {
    int px, py;
};

/* What bs_update prepares for bs_draw. */
struct bs_frame {
    struct canvas_rect plot, side;  /* the pane: plot and legend column (w 0: none) */
    struct canvas_axes ax;          /* laid out for the box shown */
    int pw, ph;                     /* half-block pixels of the plot area (0: none) */
    int attrs_ok;                   /* the engine's attractor set is of its parameters */
    signed char *shown;             /* pw * ph codes, row py = 0 at the top */
    size_t shown_cap;
    long long count[BS_MAX_CODES];  /* cells computed exactly, by code slot */
    long long exact;
    struct bs_mark marks[BS_CROSS_KEEP];
    int nmarks;
    struct bs_smark smarks[SADDLEVIEW_MAX_CROSS];
    int nsmarks;
    int cursor_in;                  /* the cursor is inside the box ... */
    int ci, cj;                     /* ... in this cell */
    int cursor_code;                /* the code shown at its cell */
    int cursor_exact;               /* the cursor point's own basin (cursor_basin) */
    char prog[48];                  /* "37% 1.2 s left", "" without a job */
};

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
    double last_draw;           /* jobs_now() of the last frame */
    /* the view */
    struct ui_zoom zoom;
    double s_sec;
    int s_set;
    struct basin_spec vspec;    /* box + pixel size of the last frame (width 0: none) */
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
    /* saddle orbits */
    int saddle_on;
    struct saddleview *so;
    int so_drawn;               /* a frame was drawn with the finished job */
    struct bs_frame fr;         /* the picture of this frame */
};

/* ---------------------------------------------------------------- helpers */

int ui_cross_impact(const struct model_params *p, const struct engine_impact *im,
                    double s_sec, struct ui_crossing *out, int cap)
{
    double T = im->delta;
    if (im->stuck) {
        double ti, vi;
        int wall, steps;
        if (map_find_impact(p, im->alpha_eff, im->launch_phase, im->launch_s, im->launch_v, &ti,
                            &vi, &wall, &steps) != MAP_OK)
            return 0;
        T = ti;
    }
    struct flight f;
    flight_init(&f, im->alpha_eff, p->beta, p->gamma, im->launch_phase, im->launch_s,
                im->launch_v);
    enum { LOCAL = 16 };
    double t[LOCAL];
    int n = section_crossings(&f, T, s_sec, t, LOCAL);
    if (n > LOCAL)
        n = LOCAL;
    int k = 0;
    for (int i = 0; i < n && k < cap; i++) {
        struct flight_point q;
        flight_eval(&f, t[i], &q);
        double ph = fmod(im->launch_phase + t[i], MODEL_TWO_PI);
        if (ph < 0)
            ph += MODEL_TWO_PI;
        out[k].v = q.v;
        out[k].tau_mod = ph;
        k++;
    }
    return k;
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
    ui_zoom_init(&s->zoom, (struct ui_box){BS_V_LO, BS_V_HI, 0, MODEL_TWO_PI});
    s->overlay = 1;
    s->seen_v0 = s->seen_tau0 = (double)NAN;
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
    saddleview_free(s->so);
    free(s->fr.shown);
    free(s);
}

static int bs_busy(void *p)
{
    struct bs_state *s = p;
    /* running, or finished and not yet shown while the view is on screen
     * (one more frame, so "99%" is not left up; a hidden view is not drawn,
     * so it does not keep the loop awake) */
    if (s->so && !s->so_drawn &&
        (job_running(saddleview_lifecycle(s->so)) || jobs_now() - s->last_draw < 1.0))
        return 1;
    if (!s->job || s->drawn_done)
        return 0;
    return !job_finished(basin_lifecycle(s->job)) || jobs_now() - s->last_draw < 1.0;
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
    if (job_start(basin_lifecycle(s->job), ctx->threads, NULL) != 0)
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

/* The saddle orbits' job: at the engine's parameters and the section. */
static void saddle_sync(struct view_ctx *ctx, struct bs_state *s)
{
    const struct model_params *p = &ctx->ev->status.p;
    if (!s->saddle_on) {
        saddleview_free(s->so);
        s->so = NULL;
        return;
    }
    if (s->so && same_params(saddleview_params(s->so), p))
        return;
    saddleview_free(s->so);
    s->so_drawn = 0;
    s->so = saddleview_orbits_new(p, s->s_sec);
    if (s->so && job_start(saddleview_lifecycle(s->so), 1, NULL) != 0)
        job_run(saddleview_lifecycle(s->so), 1, NULL, NULL); /* no thread: here */
}

/* ------------------------------------------------------------------ update */

/* Axes for the box b in r (laid out only).  The x labels are dropped when a
 * nice tick sits on the right end (its label would stick out): give it room
 * on the right instead of changing the range, which is the grid's. */
static void axes_layout(const struct view_ctx *ctx, struct canvas_rect r, const struct ui_box *b,
                        struct canvas_axes *ax)
{
    memset(ax, 0, sizeof *ax);
    ax->outer = r;
    ax->x_min = b->x0;
    ax->x_max = b->x1;
    ax->y_min = b->y0;
    ax->y_max = b->y1;
    ax->x_title = ui_txt(ctx, "v₀", "v0");
    ax->y_title = ui_txt(ctx, "τ₀", "tau0");
    ax->fg = ctx->theme->dim;
    canvas_axes_layout(ax);
    if (!(ax->shown & CANVAS_AXES_XLABELS) && r.w >= 24 && r.h >= 6) {
        ax->outer.w = r.w - 3;
        ax->x_min = b->x0;
        ax->x_max = b->x1;
        ax->y_min = b->y0;
        ax->y_max = b->y1;
        canvas_axes_layout(ax);
    }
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

/* Progress "37% 1.2 s left" or "100%" into buf (no time once done, so a
 * snapshot is a function of its options). */
static void progress_text(const struct bs_state *s, char *buf, size_t cap)
{
    const struct job *life = basin_lifecycle(s->job);
    uint64_t done, total;
    job_progress(life, &done, &total);
    double pct = total ? 100.0 * (double)done / (double)total : 100;
    double el = job_seconds(life);
    if (job_finished(life) && done == total)
        snprintf(buf, cap, "100%%");
    else if (job_finished(life))
        snprintf(buf, cap, "%.0f%% stopped", pct);
    else {
        double left = done > 0 ? el * (double)(total - done) / (double)done : 0;
        snprintf(buf, cap, "%.0f%% %.1f s left", pct > 99 ? 99 : pct, left);
    }
}

/* The section (once) and the cursor follow the engine's initial condition. */
static void follow_engine(const struct engine_view *ev, struct bs_state *s)
{
    if (!s->s_set) {
        s->s_sec = ev->status.s0 > -1 && ev->status.s0 < 0 ? ev->status.s0 : BS_S0_DEFAULT;
        s->s_set = 1;
    }
    if (ev->status.v0 != s->seen_v0 || ev->status.tau0 != s->seen_tau0) {
        s->seen_v0 = ev->status.v0;
        s->seen_tau0 = ev->status.tau0;
        s->cv = ev->status.v0;
        s->ct = fmod(ev->status.tau0, MODEL_TWO_PI);
        if (s->ct < 0)
            s->ct += MODEL_TWO_PI;
    }
}

/* The job: at the engine's parameters, its attractor set, this grid. */
static void sync_job(struct view_ctx *ctx, struct bs_state *s, const struct basin_spec *spec)
{
    const struct engine_view *ev = ctx->ev;
    int attrs_ok = s->fr.attrs_ok;
    if (s->job && (!same_params(&s->jp, &ev->status.p) || (attrs_ok && s->attr_gen != ev->attr_generation)))
        drop_job(s);
    if (attrs_ok && (!s->job || !same_spec(basin_job_spec(s->job), spec)))
        start_job(ctx, s, spec);
}

/* Code slot of a code in the counts: attractors 0 .. ATTR_MAX-1, then the
 * four negative codes -1 .. -4 at ATTR_MAX .. ATTR_MAX + 3. */
static int code_slot(int code)
{
    return code >= 0 ? (code < ATTR_MAX ? code : ATTR_MAX - 1) : ATTR_MAX - 1 - code;
}

/* The cells of the job as this frame shows them (a pending cell takes the
 * nearest coarse one), the exact counts, and the overlay markers. */
static void copy_picture(struct bs_state *s, const struct basin_spec *spec)
{
    struct bs_frame *f = &s->fr;
    int pw = f->pw, ph = f->ph;
    size_t need = (size_t)pw * (size_t)ph;
    if (need > f->shown_cap) {
        f->shown = xrealloc(f->shown, need);
        f->shown_cap = need;
    }
    int fin = job_finished(basin_lifecycle(s->job)); /* before reading the cells */
    for (int py = 0; py < ph; py++) {
        int j = ph - 1 - py;
        for (int px = 0; px < pw; px++) {
            int code = basin_job_cell(s->job, px, j, NULL);
            if (code != BASIN_PENDING) {
                f->exact++;
                int slot = code_slot(code);
                if (slot >= 0 && slot < BS_MAX_CODES)
                    f->count[slot]++;
            } else {
                code = basin_job_peek(s->job, px, j);
            }
            f->shown[(size_t)py * (size_t)pw + (size_t)px] = (signed char)code;
        }
    }
    if (s->first_coarse == 0 && basin_job_levels_done(s->job) >= 1)
        s->first_coarse = jobs_now() - s->started;
    for (int k = 0; s->overlay && k < s->ncross; k++) {
        const struct ui_crossing *q = &s->cross[k];
        int i, j, code;
        if (basin_spec_locate(spec, q->v, q->tau_mod, &i, &j) != 0)
            continue;
        ui_basin_lookup(s->job, q->v, q->tau_mod, &code);
        f->marks[f->nmarks++] = (struct bs_mark){i, ph - 1 - j, ui_basin_marker_color(code)};
    }
    if (fin)
        s->drawn_done = 1;
}

/* The saddle orbits' crossings in this frame's grid. */
static void saddle_marks(struct bs_state *s, const struct basin_spec *spec)
{
    struct bs_frame *f = &s->fr;
    f->nsmarks = 0;
    int nx = 0;
    const double *x = s->so ? saddleview_crossings(s->so, &nx) : NULL;
    for (int k = 0; x && k < nx && f->nsmarks < SADDLEVIEW_MAX_CROSS; k++) {
        int i, j;
        if (basin_spec_locate(spec, x[2 * k], x[2 * k + 1], &i, &j) == 0)
            f->smarks[f->nsmarks++] = (struct bs_smark){i, f->ph - 1 - j};
    }
}

static void bs_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct bs_state *s = ctx->state;
    struct bs_frame *f = &s->fr;
    const struct engine_view *ev = ctx->ev;
    s->last_draw = jobs_now();
    follow_engine(ev, s);
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    f->plot = r;
    f->side = (struct canvas_rect){0, 0, 0, 0};
    if (r.w >= BS_SIDE_MIN_W) {
        f->plot.w = r.w - BS_SIDE_W;
        f->side = (struct canvas_rect){r.x + f->plot.w, r.y, BS_SIDE_W, r.h};
    }
    axes_layout(ctx, f->plot, b, &f->ax);
    const struct canvas_map *m = &f->ax.map;
    f->pw = f->ph = 0;
    s->vspec.width = 0;
    if (m->area.w <= 0 || m->area.h <= 0)
        return;
    f->pw = m->area.w;
    f->ph = 2 * m->area.h;
    struct basin_spec spec = basin_default_spec();
    spec.width = f->pw;
    spec.height = f->ph;
    spec.v0_lo = b->x0;
    spec.v0_hi = b->x1;
    spec.tau0_lo = b->y0;
    spec.tau0_hi = b->y1;
    spec.s0 = s->s_sec;
    s->vspec = spec;
    f->attrs_ok = ev->attr_ready && same_params(&ev->attrs.p, &ev->status.p);
    sync_job(ctx, s, &spec);
    cross_update(ctx, s);
    memset(f->count, 0, sizeof f->count);
    f->exact = 0;
    f->nmarks = 0;
    f->prog[0] = '\0';
    if (s->job) {
        copy_picture(s, &spec);
        progress_text(s, f->prog, sizeof f->prog);
    }
    saddle_sync(ctx, s);
    saddle_marks(s, &spec);
    if (s->so && saddleview_ready(s->so))
        s->so_drawn = 1; /* this frame draws them */
    f->cursor_code = BASIN_PENDING;
    f->cursor_in = basin_spec_locate(&spec, s->cv, s->ct, &f->ci, &f->cj) == 0;
    if (f->cursor_in && s->job)
        f->cursor_code = basin_job_peek(s->job, f->ci, f->cj);
    /* the cursor point's own basin, for the legend column only (a
     * classification when the cursor moves) */
    f->cursor_exact = f->cursor_in && f->side.w > 0 ? cursor_basin(ctx, s) : BASIN_PENDING;
}

/* ------------------------------------------------------------------ drawing */

static uint32_t swatch_glyph(const struct view_ctx *ctx, int color)
{
    if (ctx->mode == CANVAS_ASCII || ctx->depth == CANVAS_DEPTH_NONE)
        return (uint32_t)(unsigned char)canvas_half_ascii(color);
    return 0x2588;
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

/* The map (from the frame's picture), the overlay markers and the cursor. */
static void draw_map(struct view_ctx *ctx, const struct bs_state *s, struct canvas *c)
{
    const struct bs_frame *f = &s->fr;
    const struct canvas_map *m = &f->ax.map;
    if (s->job) {
        struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_HALF);
        for (int py = 0; py < f->ph; py++)
            for (int px = 0; px < f->pw; px++) {
                int code = f->shown[(size_t)py * (size_t)f->pw + (size_t)px];
                if (code != BASIN_PENDING)
                    canvas_plot_pixel(p, px, py, ui_basin_fill_color(ctx->theme, code, s->chaotic));
            }
        for (int k = 0; k < f->nmarks; k++)
            canvas_plot_pixel(p, f->marks[k].px, f->marks[k].py, f->marks[k].color);
        canvas_plot_render(p, c);
        canvas_plot_free(p);
    }
    /* the saddle orbits: a cross on the basin colour of the point's pixel */
    for (int k = 0; k < f->nsmarks; k++) {
        const struct bs_smark *q = &f->smarks[k];
        int code = s->job ? f->shown[(size_t)q->py * (size_t)f->pw + (size_t)q->px] : BASIN_PENDING;
        int bg = code != BASIN_PENDING ? ui_basin_fill_color(ctx->theme, code, s->chaotic)
                                       : CANVAS_COLOR_DEFAULT;
        if (ctx->depth == CANVAS_DEPTH_NONE || ctx->mode == CANVAS_ASCII)
            bg = CANVAS_COLOR_DEFAULT;
        canvas_set_cell(c, m->area.x + q->px, m->area.y + q->py / 2,
                        ctx->mode == CANVAS_BRAILLE ? 0x00D7 : '&', ctx->theme->light ? 16 : 231, bg,
                        CANVAS_ATTR_BOLD);
    }
    if (f->cursor_in) {
        int x = m->area.x + f->ci, y = m->area.y + (f->ph - 1 - f->cj) / 2;
        const struct canvas_cell *cell = canvas_cell(c, x, y);
        int bg = cell ? cell->bg : CANVAS_COLOR_DEFAULT;
        if (cell && cell->glyph == 0x2588)
            bg = cell->fg;
        canvas_set_cell(c, x, y, ctx->mode == CANVAS_BRAILLE ? 0x253C : 'X', 231, bg,
                        CANVAS_ATTR_BOLD);
    }
    if (s->zoom.editing)
        ui_zoom_draw_box(ctx, c, m, &s->zoom.edit, CANVAS_ATTR_BOLD);
}

/* The header note: what is happening, or progress and fractions when there
 * is no legend column. */
static void draw_note(struct view_ctx *ctx, const struct bs_state *s)
{
    const struct bs_frame *f = &s->fr;
    char frac[160] = "";
    size_t fl = 0;
    for (int slot = 0; slot < BS_MAX_CODES && f->exact > 0; slot++) {
        if (!f->count[slot])
            continue;
        int code = slot < ATTR_MAX ? slot : ATTR_MAX - 1 - slot;
        int n = snprintf(frac + fl, sizeof frac - fl, "%s%s %.1f%%", fl ? " " : "",
                         code_name(s, code), 100.0 * (double)f->count[slot] / (double)f->exact);
        if (n < 0 || (size_t)n >= sizeof frac - fl)
            break;
        fl += (size_t)n;
    }
    if (!f->attrs_ok && !s->job)
        snprintf(ctx->note, sizeof ctx->note, "finding the attractors at %s=%g ...",
                 ui_txt(ctx, "α", "alpha"), ctx->ev->status.p.alpha);
    else if (s->zoom.editing)
        snprintf(ctx->note, sizeof ctx->note, "box: arrows move, + - size, Enter zoom, Esc");
    else if (f->side.w > 0)
        snprintf(ctx->note, sizeof ctx->note, "%s", f->prog);
    else
        snprintf(ctx->note, sizeof ctx->note, "%.30s  %.60s", f->prog, frac);
    ctx->legend = f->side.w == 0;
}

/* Legend column rows: parameters, fractions, progress, zoom. */
static int draw_side_map(struct view_ctx *ctx, const struct bs_state *s, struct canvas *c, int row)
{
    const struct bs_frame *f = &s->fr;
    const struct ui_theme *th = ctx->theme;
    const struct canvas_rect *side = &f->side;
    char line[96];
    snprintf(line, sizeof line, "s0=%g %s%.5g", s->s_sec, ui_txt(ctx, "α=", "alpha="),
             s->job ? s->jp.alpha : ctx->ev->status.p.alpha);
    row = side_line(ctx, c, side, row, line, th->title);
    for (int slot = 0; slot < BS_MAX_CODES; slot++) {
        if (!f->count[slot] && !(slot < s->nattr && s->job))
            continue;
        int code = slot < ATTR_MAX ? slot : ATTR_MAX - 1 - slot;
        int col = ui_basin_fill_color(th, code, s->chaotic);
        snprintf(line, sizeof line, "%-10s %5.1f%%", code_name(s, code),
                 f->exact ? 100.0 * (double)f->count[slot] / (double)f->exact : 0.0);
        row = side_swatch(ctx, c, side, row, col, swatch_glyph(ctx, col), line);
    }
    if (s->job) {
        snprintf(line, sizeof line, "%dx%d %s", f->pw, f->ph, f->prog);
        row = side_line(ctx, c, side, row, line, th->fg);
    } else {
        row = side_line(ctx, c, side, row, "finding attractors", th->dim);
    }
    const struct ui_box *shown = s->zoom.editing ? &s->zoom.edit : ui_zoom_view(&s->zoom);
    if (s->zoom.editing)
        row = side_line(ctx, c, side, row, "box (Enter zooms)", th->focus);
    else {
        snprintf(line, sizeof line, "zoom %d %s", s->zoom.depth,
                 s->zoom.depth ? "(u back, H)" : "(x, drag)");
        row = side_line(ctx, c, side, row, line, th->dim);
    }
    int fg = s->zoom.editing ? th->focus : th->dim;
    snprintf(line, sizeof line, "%s %.4g..%.4g", ui_txt(ctx, "v₀", "v0"), shown->x0, shown->x1);
    row = side_line(ctx, c, side, row, line, fg);
    snprintf(line, sizeof line, "%s %.4g..%.4g", ui_txt(ctx, "τ₀", "tau0"), shown->y0, shown->y1);
    return side_line(ctx, c, side, row, line, fg);
}

/* Legend column rows: the cursor and the overlay. */
static void draw_side_cursor(struct view_ctx *ctx, const struct bs_state *s, struct canvas *c,
                             int row)
{
    const struct bs_frame *f = &s->fr;
    const struct ui_theme *th = ctx->theme;
    const struct canvas_rect *side = &f->side;
    char line[96];
    row = side_line(ctx, c, side, row, "cursor (Enter: start)", th->title);
    if (f->cursor_in) {
        snprintf(line, sizeof line, "%s%.4g %s%.4g", ui_txt(ctx, "v₀=", "v0="), s->cv,
                 ui_txt(ctx, "τ₀=", "tau0="), s->ct);
        row = side_line(ctx, c, side, row, line, th->fg);
        int exact_code = f->cursor_exact, cursor_code = f->cursor_code;
        if (exact_code == BASIN_PENDING)
            exact_code = cursor_code;
        if (exact_code == cursor_code || cursor_code == BASIN_PENDING)
            snprintf(line, sizeof line, "basin %s", code_name(s, exact_code));
        else /* the cell's centre is elsewhere: the basins are finer than a pixel */
            snprintf(line, sizeof line, "basin %s (cell %s)", code_name(s, exact_code),
                     code_name(s, cursor_code));
        row = side_line(ctx, c, side, row, line, th->fg);
    } else {
        row = side_line(ctx, c, side, row, "outside the box", th->dim);
    }
    row++;
    snprintf(line, sizeof line, "overlay (o) %s", s->overlay ? "on" : "off");
    row = side_line(ctx, c, side, row, line, th->title);
    if (s->overlay && row < side->h) {
        /* "X in A  X in B": the marker colours */
        int x = side->x + 1;
        for (int k = 0; k < s->nattr && k < 2; k++) {
            int col = ui_basin_marker_color(k);
            canvas_set_cell(c, x, side->y + row, swatch_glyph(ctx, col), col, CANVAS_COLOR_DEFAULT, 0);
            snprintf(line, sizeof line, "in %s", s->label[k]);
            x += 2 + canvas_text(c, x + 2, side->y + row, line, side->x + side->w - x - 2, th->fg,
                                 CANVAS_COLOR_DEFAULT, 0) + 1;
        }
        row++;
        snprintf(line, sizeof line, "epoch %u: %llu", (unsigned)ctx->ev->status.epoch,
                 (unsigned long long)s->ctotal);
        row = side_line(ctx, c, side, row, line, th->epoch);
    }
    if (!s->saddle_on)
        return;
    row = side_line(ctx, c, side, row + 1, "saddle orbits (s) on", th->title);
    if (s->so && saddleview_ready(s->so))
        snprintf(line, sizeof line, "%s %d orbits, %d pts", ui_txt(ctx, "×", "&"),
                 saddleview_orbit_count(s->so), s->fr.nsmarks);
    else
        snprintf(line, sizeof line, "finding them ...");
    side_line(ctx, c, side, row, line, th->fg);
}

static void bs_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct bs_state *s = ctx->state;
    const struct bs_frame *f = &s->fr;
    ui_axes_draw(ctx, c, &f->ax);
    if (f->pw <= 0)
        return;
    draw_map(ctx, s, c);
    draw_note(ctx, s);
    if (f->side.w <= 0)
        return;
    /* the legend column, most important first (it is cut at the bottom) */
    int row = draw_side_map(ctx, s, c, 0);
    draw_side_cursor(ctx, s, c, row + 1);
}

/* ------------------------------------------------------------------ input */

/* A zoom event's message. */
static void zoom_message(struct view_ctx *ctx, const struct bs_state *s, enum ui_zoom_event e)
{
    const struct ui_box *nb = ui_zoom_view(&s->zoom);
    if (e == UI_ZOOM_FULL)
        ui_state_message(ctx->st, 1, "basins: zoom stack full (u to go back)");
    else if (e == UI_ZOOM_PUSHED)
        ui_state_message(ctx->st, 0, "basins: zoom to v0 %.6g..%.6g, tau0 %.6g..%.6g", nb->x0,
                         nb->x1, nb->y0, nb->y1);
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
    enum ui_zoom_event e;
    enum ui_result zr = ui_zoom_key(&s->zoom, key, s->cv, s->ct, s->vspec.width,
                                    s->vspec.height, &e);
    zoom_message(ctx, s, e);
    if (zr != UI_PASS || s->zoom.editing)
        return zr;
    switch (key) {
    case 'o':
        s->overlay = !s->overlay;
        ui_state_message(ctx->st, 0, "basins: overlay %s", s->overlay ? "on" : "off");
        return UI_REDRAW;
    case 's':
        s->saddle_on = !s->saddle_on;
        ui_state_message(ctx->st, 0, "basins: the saddle's periodic orbits %s",
                         s->saddle_on ? "on" : "off");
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
    struct ui_box nb = ui_box_from_pixels(ui_zoom_view(&s->zoom), pw, ph, me->x0 - a->x,
                                          2 * (ya - a->y), me->x1 - a->x, 2 * (yb - a->y) + 1);
    zoom_message(ctx, s, ui_zoom_push(&s->zoom, nb));
    return UI_REDRAW;
}

static void bs_finish(struct view_ctx *ctx)
{
    struct bs_state *s = ctx->state;
    if (s->job)
        job_wait(basin_lifecycle(s->job));
    saddle_sync(ctx, s);
    if (s->so)
        job_wait(saddleview_lifecycle(s->so));
}

static const char *const bs_help[] = {
    "arrows    move the cursor by one pixel (instead of the initial condition)",
    "Enter     start the live trajectory at the cursor (v0, tau0 on s0)",
    "click     cursor there and start; drag: zoom into the box",
    "x         zoom box: arrows move, + - size, Enter zoom, Esc cancel",
    "u / H     back one zoom / the whole section",
    "o         overlay of the trajectory's section crossings on / off",
    "s         the chaotic saddle's periodic orbits on the boundary on / off",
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
    .update = bs_update,
    .draw = bs_draw,
    .handle_key = bs_key,
    .handle_mouse = bs_mouse,
    .busy = bs_busy,
    .finish = bs_finish,
    .dashboard = 0,
};
