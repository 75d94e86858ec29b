/* section.c: the impact section, v_n against tau_n mod 2 pi, density
 * shaded (the paper's Figs. 7a/b and 8a).
 *
 * Data: the CURRENT epoch only, so two parameter values are never mixed:
 * its impacts in the ring while they are all there, then the engine's
 * density histogram of the whole epoch (ENGINE_HIST_W x ENGINE_HIST_H
 * bins), which converges instead of flickering at full speed; the header
 * says which.  The epoch's transient (engine.h TRANSIENT: its first
 * status.transient impacts, on their way to an attractor) is not part of
 * the section.  While the epoch is in it, its impacts are drawn dim and
 * the header says "transient k of T" (without colour, where dim cannot
 * tell them apart, they are left out); once it is over they are left out
 * and the header says so ("+ transient T left out").  The histogram never
 * holds them.  The v range follows the data after the transient (ui_range_track:
 * grows at once, shrinks only when the data use under a third of it).
 * Mouse: a click in the plot starts the trajectory there (v0, tau0 from
 * the click, s0 unchanged): ENGINE_SET_IC.
 * SADDLE (`m` on / off, off by default).  Under the orbit, the natural
 * measure of the chaotic saddle of the noiseless map at the engine's
 * parameters (saddleview.h: the window points of SADDLEVIEW_SAMPLES chaotic
 * transients, the sprinkler method of saddle.h, with the periodic
 * attractors as the targets that end them): the paper's Fig. 7b against
 * the saddle the noisy orbit wanders on.  Computed by a background job when
 * switched on and again when the parameters change; drawn as braille dots
 * in a steel blue the density ramp does not use, or, without colour and in
 * ASCII, as '·' (',') in the cells the orbit leaves empty; the legend gives
 * the saddle's escape rate and largest exponent.
 * sec_update gathers the epoch's points (or bins the histogram onto the
 * plot's pixels), tracks the range and runs the saddle job; sec_draw draws
 * them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "saddleview.h"
#include "tui_view.h"
#include "xalloc.h"

struct sec_state {
    double vr[2];      /* tracked v range */
    uint32_t epoch;
    double *xs, *ys;   /* scratch: the points after the transient */
    double *txs, *tys; /* and those of the transient */
    int scap;
    uint32_t *grid;    /* pixel counts from the histogram */
    size_t gcap;
    /* this frame */
    int n;             /* points of the epoch in xs, ys */
    int nt;            /* transient points in txs, tys */
    int from_hist;     /* draw the binned histogram (grid) instead */
    struct canvas_axes ax;
    /* the saddle's measure */
    int saddle_on;
    struct saddleview *sv;
    int sv_drawn;      /* a frame was drawn with the finished job */
    double last_update; /* jobs_now() of the last frame */
};

static void *sec_create(void)
{
    struct sec_state *s = xcalloc(1, sizeof *s);
    s->vr[0] = 1;
    s->vr[1] = -1; /* unset */
    s->epoch = UINT32_MAX;
    return s;
}

static void sec_destroy(void *p)
{
    struct sec_state *s = p;
    if (!s)
        return;
    free(s->xs);
    free(s->ys);
    free(s->txs);
    free(s->tys);
    free(s->grid);
    saddleview_free(s->sv);
    free(s);
}

static int sec_busy(void *p)
{
    struct sec_state *s = p;
    /* running, or finished and not yet drawn while the view is on screen (a
     * hidden view is not drawn: it does not keep the loop awake) */
    if (!s->sv || s->sv_drawn)
        return 0;
    return job_running(saddleview_lifecycle(s->sv)) || jobs_now() - s->last_update < 1.0;
}

static int same_params(const struct model_params *a, const struct model_params *b)
{
    return a->alpha == b->alpha && a->beta == b->beta && a->gamma == b->gamma && a->r == b->r;
}

/* The saddle job: at the engine's parameters once its attractors are known
 * (their periodic ones end the transients). */
static void saddle_sync(struct view_ctx *ctx, struct sec_state *s)
{
    const struct engine_view *ev = ctx->ev;
    if (!s->saddle_on) {
        saddleview_free(s->sv);
        s->sv = NULL;
        return;
    }
    if (s->sv && same_params(saddleview_params(s->sv), &ev->status.p))
        return;
    if (!ev->attr_ready || !same_params(&ev->attrs.p, &ev->status.p))
        return; /* wait for the attractors of these parameters */
    saddleview_free(s->sv);
    s->sv_drawn = 0;
    struct saddle_target tg[8];
    int ntg = 0;
    for (int k = 0; k < ev->attrs.n && ntg < 8; k++) {
        const struct attractor *a = &ev->attrs.a[k];
        if (a->kind != ATTR_PERIODIC)
            continue;
        tg[ntg].q = a->cyc.q;
        memcpy(tg[ntg].pts, a->cyc.pts, (size_t)a->cyc.q * sizeof a->cyc.pts[0]);
        ntg++;
    }
    double s0 = ev->status.s0 > -1 && ev->status.s0 < 0 ? ev->status.s0 : -0.5;
    s->sv = saddleview_measure_new(&ev->status.p, tg, ntg, s0, 1);
    if (s->sv && job_start(saddleview_lifecycle(s->sv), ctx->threads, NULL) != 0)
        job_run(saddleview_lifecycle(s->sv), 1, NULL, NULL); /* no thread: here */
}

static void sec_finish(struct view_ctx *ctx)
{
    struct sec_state *s = ctx->state;
    saddle_sync(ctx, s);
    if (s->sv)
        job_wait(saddleview_lifecycle(s->sv));
}

/* Bins of the engine's epoch histogram -> braille pixels of the map: each
 * pixel sums the bins whose centres fall inside it (when pixels are coarser
 * than bins) or takes the bin holding its centre (when finer). */
static void bin_span(double lo, double hi, double b0, double bw, int nb, int *i0, int *i1)
{
    /* bins with centre b0 + (i + 0.5) bw in [lo, hi) */
    int a = (int)ceil((lo - b0) / bw - 0.5), b = (int)ceil((hi - b0) / bw - 0.5);
    if (a >= b) {
        a = (int)floor((0.5 * (lo + hi) - b0) / bw);
        b = a + 1;
    }
    if (a < 0)
        a = 0;
    if (b > nb)
        b = nb;
    *i0 = a;
    *i1 = b;
}

static void hist_bin(const struct view_ctx *ctx, struct sec_state *s, const struct canvas_map *m)
{
    const struct engine_view *ev = ctx->ev;
    int pw = 2 * m->area.w, ph = 4 * m->area.h;
    if (pw <= 0 || ph <= 0)
        return;
    size_t need = (size_t)pw * (size_t)ph;
    if (need > s->gcap) {
        s->gcap = need;
        s->grid = xrealloc(s->grid, need * sizeof *s->grid);
    }
    double bw = MODEL_TWO_PI / ENGINE_HIST_W;
    double bh = (ev->hist_vmax - ev->hist_vmin) / ENGINE_HIST_H;
    double dx = (m->x1 - m->x0) / pw, dy = (m->y1 - m->y0) / ph;
    for (int py = 0; py < ph; py++) {
        double vhi = m->y1 - py * dy, vlo = vhi - dy;
        int r0, r1;
        bin_span(vlo, vhi, ev->hist_vmin, bh, ENGINE_HIST_H, &r0, &r1);
        for (int px = 0; px < pw; px++) {
            double tlo = m->x0 + px * dx;
            int c0, c1;
            bin_span(tlo, tlo + dx, 0, bw, ENGINE_HIST_W, &c0, &c1);
            uint32_t sum = 0;
            for (int r = r0; r < r1; r++)
                for (int q = c0; q < c1; q++)
                    sum += ev->hist[r * ENGINE_HIST_W + q];
            s->grid[(size_t)py * (size_t)pw + (size_t)px] = sum;
        }
    }
}

static void sec_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct sec_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int first = ui_epoch_first(ev);
    int n = ev->count - first;
    if (s->epoch != ev->status.epoch) {
        s->epoch = ev->status.epoch;
        s->vr[0] = 1;
        s->vr[1] = -1;
    }
    if (n > s->scap) {
        s->scap = n;
        s->xs = xrealloc(s->xs, (size_t)n * sizeof *s->xs);
        s->ys = xrealloc(s->ys, (size_t)n * sizeof *s->ys);
        s->txs = xrealloc(s->txs, (size_t)n * sizeof *s->txs);
        s->tys = xrealloc(s->tys, (size_t)n * sizeof *s->tys);
    }
    /* the range from the points after the transient, from the transient's
     * only while there are none */
    double lo[2] = {(double)INFINITY, (double)INFINITY};
    double hi[2] = {-(double)INFINITY, -(double)INFINITY};
    int k = 0, kt = 0;
    for (int i = 0; i < n; i++) {
        const struct engine_impact *im = ui_ring_at(ev, first + i);
        int tr = im->transient != 0;
        if (tr) {
            s->txs[kt] = im->tau_mod;
            s->tys[kt++] = im->v;
        } else {
            s->xs[k] = im->tau_mod;
            s->ys[k++] = im->v;
        }
        lo[tr] = fmin(lo[tr], im->v);
        hi[tr] = fmax(hi[tr], im->v);
    }
    if (k > 0)
        ui_range_track(s->vr, lo[0], hi[0]);
    else if (kt > 0)
        ui_range_track(s->vr, lo[1], hi[1]);
    n = k;
    s->nt = kt;
    double v0 = s->vr[0], v1 = s->vr[1];
    if (v0 > v1) {
        v0 = -2;
        v1 = 2;
    }
    s->n = n;
    ui_axes_layout(ctx, r, 0, MODEL_TWO_PI, v0, v1, ui_txt(ctx, "τ mod 2π", "tau mod 2pi"),
                   ui_txt(ctx, "v", "v"), &s->ax);
    s->from_hist = ev->hist && ev->hist_total > (uint64_t)n;
    if (s->from_hist)
        hist_bin(ctx, s, &s->ax.map);
    saddle_sync(ctx, s);
    s->last_update = jobs_now();
    if (s->sv && saddleview_ready(s->sv))
        s->sv_drawn = 1; /* this frame draws it */
}

/* The saddle's points under the orbit (see the top), and its legend. */
static void draw_saddle(struct view_ctx *ctx, const struct sec_state *s, struct canvas *c)
{
    const struct canvas_map *m = &s->ax.map;
    int n = 0;
    const struct map_state *pts = s->sv ? saddleview_points(s->sv, &n) : NULL;
    int glyphs = ctx->mode == CANVAS_ASCII || ctx->depth == CANVAS_DEPTH_NONE;
    int col = ctx->theme->light ? 110 : 67;
    if (pts && !glyphs) {
        struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_DOTS);
        for (int i = 0; i < n; i++)
            canvas_plot_point(p, pts[i].phase, pts[i].v, col);
        canvas_plot_render(p, c);
        canvas_plot_free(p);
    } else if (pts) {
        uint32_t g = ctx->mode == CANVAS_ASCII ? ',' : 0x00B7;
        for (int i = 0; i < n; i++) {
            int cx, cy;
            if (canvas_map_cell(m, pts[i].phase, pts[i].v, &cx, &cy))
                canvas_set_cell(c, cx, cy, g, col, CANVAS_COLOR_DEFAULT, 0);
        }
    }
    char text[64];
    if (pts) {
        double kappa, lam[2];
        saddleview_stats(s->sv, &kappa, lam, NULL);
        snprintf(text, sizeof text, "saddle: %s=%.4f %s=%.3f", ui_txt(ctx, "κ", "kappa"), kappa,
                 ui_txt(ctx, "λ1", "l1"), lam[0]);
    } else {
        snprintf(text, sizeof text, "saddle: %s", s->sv ? "computing ..." : "waiting for the attractors");
    }
    uint32_t mark = glyphs ? (ctx->mode == CANVAS_ASCII ? ',' : 0x00B7) : 0x28FF;
    struct canvas_legend_entry le = {text, col, mark};
    if (m->area.w >= 40 && m->area.h >= 6)
        canvas_legend(c, &m->area, &le, 1, ctx->theme->dim);
}

static void sec_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct sec_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    const struct canvas_map *m = &s->ax.map;
    int n = s->n;
    ui_axes_draw(ctx, c, &s->ax);
    ctx->legend = UI_LEGEND_DENSITY; /* the header explains the shading */
    canvas_hline(c, m, 0.0, ctx->theme->dim, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    if (s->saddle_on)
        draw_saddle(ctx, s, c);
    /* the transient, dim, while it is all there is (without colour dim
     * cannot tell it apart: left out) */
    int show_tr = s->nt > 0 && n == 0 && ctx->depth != CANVAS_DEPTH_NONE;
    if (show_tr) {
        struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_DOTS);
        for (int i = 0; i < s->nt; i++)
            canvas_plot_point(p, s->txs[i], s->tys[i], ctx->theme->dim);
        canvas_plot_render(p, c);
        canvas_plot_free(p);
    }
    if (s->from_hist && m->area.w > 0 && m->area.h > 0)
        ui_density_grid(ctx, c, m, s->grid, 2 * m->area.w, 4 * m->area.h);
    else if (!s->from_hist)
        ui_density_points(ctx, c, m, s->xs, s->ys, n);
    /* what the picture holds, then the transient */
    const struct engine_status *st = &ev->status;
    uint64_t after = st->n > st->transient ? st->n - st->transient : 0;
    char tr[48] = "";
    if (st->transient > 0 && !st->transient_over)
        snprintf(tr, sizeof tr, "transient %llu of %llu%s", (unsigned long long)st->n,
                 (unsigned long long)st->transient, show_tr ? " (dim)" : " (not shown)");
    else if (st->transient > 0)
        snprintf(tr, sizeof tr, "+ transient %llu left out", (unsigned long long)st->transient);
    if (s->from_hist)
        snprintf(ctx->note, sizeof ctx->note, "epoch %u, %llu impacts (binned) %s",
                 (unsigned)st->epoch, (unsigned long long)(ev->hist_total + ev->hist_outside), tr);
    else if (n == 0 && s->nt == 0)
        snprintf(ctx->note, sizeof ctx->note, "epoch %u: no impacts yet", (unsigned)st->epoch);
    else if (n == 0)
        snprintf(ctx->note, sizeof ctx->note, "epoch %u, %s", (unsigned)st->epoch, tr);
    else if ((uint64_t)n < after)
        snprintf(ctx->note, sizeof ctx->note, "epoch %u, newest %d of %llu %s", (unsigned)st->epoch, n,
                 (unsigned long long)after, tr);
    else
        snprintf(ctx->note, sizeof ctx->note, "epoch %u, %d impacts %s", (unsigned)st->epoch, n, tr);
}

static enum ui_result sec_mouse(struct view_ctx *ctx, const struct ui_mouse *m)
{
    const struct canvas_map *mp = &ctx->last_map;
    const struct canvas_rect *a = &mp->area;
    if (m->x1 != m->x0 || m->y1 != m->y0)
        return UI_PASS; /* a drag is not a click */
    if (a->w <= 0 || a->h <= 0 || m->x0 < a->x || m->x0 >= a->x + a->w || m->y0 < a->y ||
        m->y0 >= a->y + a->h)
        return UI_PASS;
    double fx = (m->x0 - a->x + 0.5) / a->w;
    double fy = (m->y0 - a->y + 0.5) / a->h;
    double tau = mp->x0 + fx * (mp->x1 - mp->x0);
    double v = mp->y1 - fy * (mp->y1 - mp->y0);
    tau = round(tau * 1e4) / 1e4;
    v = round(v * 1e4) / 1e4;
    struct engine_cmd cmd = {.kind = ENGINE_SET_IC};
    cmd.x[0] = ctx->st->want.s0;
    cmd.x[1] = v;
    cmd.x[2] = tau;
    ui_state_send(ctx->st, &cmd);
    ui_state_message(ctx->st, 0, "start at s0=%g v0=%g tau0=%g", cmd.x[0], v, tau);
    return UI_REDRAW;
}

static enum ui_result sec_key(struct view_ctx *ctx, int key)
{
    struct sec_state *s = ctx->state;
    if (key != 'm')
        return UI_PASS;
    s->saddle_on = !s->saddle_on;
    ui_state_message(ctx->st, 0, "section: the chaotic saddle's measure %s",
                     s->saddle_on ? "on (computed in the background)" : "off");
    return UI_REDRAW;
}

const struct ui_view_def ui_view_section = {
    .name = "section",
    .title = "impact section v_n vs τ_n mod 2π",
    .title_ascii = "impact section v_n vs tau_n mod 2pi",
    .key = '2',
    .help = (const char *const[]){"click     start the trajectory at (v0, tau0)",
                                  "m         the chaotic saddle's natural measure under the orbit",
                                  NULL},
    .create = sec_create,
    .destroy = sec_destroy,
    .update = sec_update,
    .draw = sec_draw,
    .handle_key = sec_key,
    .handle_mouse = sec_mouse,
    .busy = sec_busy,
    .finish = sec_finish,
    .dashboard = 2,
};
