/* timeseries.c: tau_n mod 2 pi against n (the paper's Fig. 6), each point
 * coloured by its RESIDENCE: A, B, ... while the hop tracker
 * counts the orbit in a stay on that attractor, grey ("none") while it
 * counts it as transient.  The colour is engine_impact.residence, the
 * tracker's classification AT that impact: a stay is confirmed only K
 * impacts after it began (and its end is noticed K impacts late), so the
 * first K impacts of each residence are drawn in the previous colour;
 * nothing is recoloured afterwards.  Before the attractors (and so the
 * tracker) are known, the proximity label colours the point instead.
 *
 * Window: the newest `window` impacts (w / W halve / double it).  Until
 * w or W is pressed the window follows the engine's pace: TS_SECONDS of
 * impacts at a paced speed (20000 at the lecture's 2k/s: a few
 * residences at sigma 0.010, one or two hops at 0.008), the default 4000
 * flat out.  The
 * x axis is n of the current epoch; impacts of earlier epochs sit to the
 * left of the epoch's start (negative n), drawn dim, and every epoch start
 * inside the window is marked by a dashed vertical line, so two parameter
 * values are never mixed silently.  The window scrolls in steps of
 * 1/TS_JUMPS of its width, a few columns: smooth to the eye, while
 * between steps only the new points change on screen, which keeps the
 * bytes sent to the terminal low.
 *
 * RAMP.  While the current epoch is a sigma ramp's (engine.h "SIGMA
 * RAMP"), the view plots against sigma instead of n: on top tau_n mod 2pi
 * coloured by residence, below the cumulative hop count, both over the
 * ramp's range sigma0 .. ceiling, with the sigma now dashed.  A ramp
 * outlasts the ring, so the view keeps its own summary, fed with every
 * new impact of the ramp epoch: a TS_RB x TS_TB grid of (sigma bin, tau
 * bin) holding the last residence seen there, and the hop count at the
 * end of each sigma bin (fed in the view's update).  A hop is counted as
 * hop.h defines it: a stay (residence >= 0) on an attractor other than the
 * previous stay's.
 *
 * Without 256 colours (NO_COLOR, 8 colours, ASCII) the colours cannot
 * tell A from B, so the top row becomes a strip of letters aligned with
 * the plot's columns: each cell the most frequent classification of the
 * impacts in its column (A, B, ...; ~ transient; ? not known yet). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui_view.h"
#include "xalloc.h"

enum { TS_WINDOW_DEFAULT = 4000, TS_WINDOW_MIN = 50, TS_JUMPS = 40, TS_SECONDS = 10 };

enum { TS_RB = 400, TS_TB = 128 };

struct ts_state {
    int window;
    int chosen;   /* w or W pressed: the window no longer follows the pace */
    /* the ramp summary (RAMP above) */
    uint32_t ramp_epoch;       /* epoch summarised (0: none) */
    uint64_t ramp_n;           /* last impact number fed */
    double s0, s1;             /* its sigma range */
    int last_stay;             /* attractor of the last stay, -1 none */
    long hops;
    int8_t grid[TS_RB][TS_TB]; /* residence + 2 (0: nothing there) */
    long hop_at[TS_RB];        /* cumulative hops at the end of the bin, -1: no impact */
};

/* The window in use: the user's, or TS_SECONDS at the paced speed. */
static int ts_window(const struct ts_state *s, const struct engine_view *ev)
{
    if (s->chosen || !(ev->status.speed > 0))
        return s->window;
    int cap = ev->cap > 0 ? ev->cap : 1 << 16;
    double w = ev->status.speed * TS_SECONDS;
    return w < TS_WINDOW_MIN ? TS_WINDOW_MIN : w > cap ? cap : (int)w;
}

static void *ts_create(void)
{
    struct ts_state *s = xcalloc(1, sizeof *s);
    s->window = TS_WINDOW_DEFAULT;
    return s;
}

static void ts_destroy(void *p) { free(p); }

/* Feeds the ramp summary with the ring's new impacts of the ramp epoch. */
static void ramp_feed(struct ts_state *s, const struct engine_view *ev)
{
    if (s->ramp_epoch != ev->status.ramp_epoch) {
        s->ramp_epoch = ev->status.ramp_epoch;
        s->ramp_n = 0;
        s->s0 = ev->status.ramp_sigma0;
        s->s1 = ev->status.ramp_ceiling;
        s->last_stay = -1;
        s->hops = 0;
        memset(s->grid, 0, sizeof s->grid);
        for (int b = 0; b < TS_RB; b++)
            s->hop_at[b] = -1;
    }
    if (!(s->s1 > s->s0))
        return;
    for (int i = ui_epoch_first(ev); i < ev->count; i++) {
        const struct engine_impact *im = ui_ring_at(ev, i);
        if (im->epoch != s->ramp_epoch || im->n <= s->ramp_n)
            continue;
        s->ramp_n = im->n;
        int r = im->residence;
        if (r >= 0) {
            if (s->last_stay >= 0 && r != s->last_stay)
                s->hops++;
            s->last_stay = r;
        }
        int b = (int)((im->sigma - s->s0) / (s->s1 - s->s0) * TS_RB);
        int t = (int)(im->tau_mod / MODEL_TWO_PI * TS_TB);
        if (b < 0 || b >= TS_RB || t < 0 || t >= TS_TB)
            continue;
        int lab = r != ENGINE_LABEL_UNKNOWN ? r : im->label;
        s->grid[b][t] = (int8_t)(lab < -1 ? 1 : lab + 2); /* unknown 1, none 1, A 2 ... */
        s->hop_at[b] = s->hops;
    }
}

/* The ramp plot is on while the current epoch is a ramp's. */
static int ramp_shown(const struct engine_view *ev)
{
    return ev->status.ramp_starts > 0 && ev->status.ramp_epoch == ev->status.epoch &&
           ev->status.ramp_ceiling > ev->status.ramp_sigma0;
}

/* Before each draw: the ramp summary takes the ring's new impacts. */
static void ts_update(struct view_ctx *ctx, struct canvas_rect r)
{
    if (ramp_shown(ctx->ev))
        ramp_feed(ctx->state, ctx->ev);
}

static void ramp_draw(struct view_ctx *ctx, const struct ts_state *s, struct canvas *c,
                      struct canvas_rect r)
{
    const struct engine_view *ev = ctx->ev;
    int chaotic = ev->attr_ready ? ev->attrs.chaotic_index : -1;
    const char *sg = ui_txt(ctx, "σ", "sigma");
    int th = r.h * 3 / 5;
    struct canvas_rect top = {r.x, r.y, r.w, th}, bot = {r.x, r.y + th, r.w, r.h - th};
    double bw = (s->s1 - s->s0) / TS_RB;
    struct canvas_axes ax;
    ui_axes(ctx, c, top, s->s0, s->s1, 0, MODEL_TWO_PI, sg, ui_txt(ctx, "τ_n mod 2π", "tau_n mod 2pi"),
            &ax);
    struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    for (int b = 0; b < TS_RB; b++)
        for (int t = 0; t < TS_TB; t++)
            if (s->grid[b][t]) {
                int g = s->grid[b][t];
                int lab = g == 1 ? ENGINE_LABEL_NONE : g - 2;
                canvas_plot_point(p, s->s0 + (b + 0.5) * bw, (t + 0.5) * MODEL_TWO_PI / TS_TB,
                                  ui_label_color(ctx->theme, lab, chaotic));
            }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    canvas_vline(c, &ax.map, ev->status.sigma, ctx->theme->epoch, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    double hmax = s->hops > 0 ? (double)s->hops * 1.1 : 1;
    ui_axes_scaled(ctx, c, bot, s->s0, s->s1, 0, hmax, sg, "hops (cumulative)",
                   CANVAS_SCALE_INT_Y, &ax);
    p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    double px = (double)NAN, py = (double)NAN;
    for (int b = 0; b < TS_RB; b++) {
        if (s->hop_at[b] < 0)
            continue;
        double x = s->s0 + (b + 1) * bw, y = (double)s->hop_at[b];
        if (isfinite(px))
            canvas_plot_line(p, px, py, x, y, ctx->theme->reference);
        px = x;
        py = y;
    }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    canvas_vline(c, &ax.map, ev->status.sigma, ctx->theme->epoch, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    ctx->legend = UI_LEGEND_LABELS;
    snprintf(ctx->note, sizeof ctx->note, "%s ramp %.4g to %.4g%s: %s %.4g, %ld hops", sg, s->s0,
             s->s1, ev->status.ramp_active ? "" : " (ended)", sg, ev->status.sigma, s->hops);
}

/* Letter of a residence (or label) classification. */
static uint32_t ts_letter(const struct engine_view *ev, int lab)
{
    if (lab >= 0 && ev->attr_ready && lab < ev->attrs.n)
        return (uint32_t)(unsigned char)ev->attrs.a[lab].label[0];
    return lab == ENGINE_LABEL_UNKNOWN ? '?' : '~';
}

/* The strip of letters on row y over the plot columns of map m: column k
 * holds the impacts whose x lies in its span; xn is the x of the newest. */
static void ts_strip(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m, int y,
                     double xn)
{
    const struct engine_view *ev = ctx->ev;
    int count = ev->count, w = m->area.w;
    if (w <= 0 || count <= 0)
        return;
    double dx = (m->x1 - m->x0) / w;
    enum { SLOTS = ATTR_MAX + 2 }; /* attractors, transient, unknown */
    for (int k = 0; k < w; k++) {
        double xa = m->x0 + k * dx, xb = xa + dx;
        long ia = (long)ceil(xa - xn + (count - 1)), ib = (long)ceil(xb - xn + (count - 1));
        if (ia < 0)
            ia = 0;
        if (ib > count)
            ib = count;
        if (ib <= ia)
            continue;
        int cnt[SLOTS] = {0}, cur = 0;
        for (long i = ia; i < ib; i++) {
            const struct engine_impact *im = ui_ring_at(ev, (int)i);
            int lab = im->residence != ENGINE_LABEL_UNKNOWN ? im->residence : im->label;
            int slot = lab >= 0 && lab < ATTR_MAX ? lab : lab == ENGINE_LABEL_UNKNOWN ? SLOTS - 1
                                                                                      : SLOTS - 2;
            cnt[slot]++;
            cur |= im->epoch == ev->status.epoch;
        }
        int best = 0;
        for (int j = 1; j < SLOTS; j++)
            if (cnt[j] > cnt[best])
                best = j;
        int lab = best < ATTR_MAX ? best : best == SLOTS - 1 ? ENGINE_LABEL_UNKNOWN : ENGINE_LABEL_NONE;
        canvas_set_cell(c, m->area.x + k, y, ts_letter(ev, lab),
                        cur ? ctx->theme->fg : ctx->theme->dim, CANVAS_COLOR_DEFAULT,
                        cur ? CANVAS_ATTR_BOLD : 0);
    }
}

static void ts_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    if (ramp_shown(ctx->ev)) {
        ramp_draw(ctx, ctx->state, c, r);
        return;
    }
    int letters = ctx->depth != CANVAS_DEPTH_256 || ctx->mode == CANVAS_ASCII;
    struct canvas_rect whole = r;
    if (letters && r.h > 8) { /* the top row holds the strip */
        r.y++;
        r.h--;
    } else {
        letters = 0;
    }
    const struct ts_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int count = ev->count;
    double W = ts_window(s, ev);
    double step = W / TS_JUMPS;
    /* x of the newest impact: its n if it is of the current epoch */
    double xn = 0;
    if (count > 0) {
        const struct engine_impact *nw = ui_ring_at(ev, count - 1);
        xn = nw->epoch == ev->status.epoch ? (double)nw->n : 0;
    }
    double x_old = xn - (count - 1);
    double x_hi = ceil((xn + 1) / step) * step;
    if (x_hi - W < x_old && count > 0)
        x_hi = x_old + W;
    if (count == 0)
        x_hi = W;
    double x_lo = x_hi - W;

    struct canvas_axes ax;
    ui_axes(ctx, c, r, x_lo, x_hi, 0, MODEL_TWO_PI, "n", ui_txt(ctx, "τ mod 2π", "tau mod 2pi"),
            &ax);
    ctx->legend = UI_LEGEND_LABELS | (letters ? UI_LEGEND_LETTERS : 0);
    if (letters) {
        canvas_text(c, whole.x, whole.y, "on", ax.map.area.x - whole.x, ctx->theme->dim,
                    CANVAS_COLOR_DEFAULT, 0);
        ts_strip(ctx, c, &ax.map, whole.y, xn);
    }
    if (count == 0) {
        snprintf(ctx->note, sizeof ctx->note, "epoch %u: waiting for impacts", (unsigned)ev->status.epoch);
        return;
    }
    int i0 = (int)((double)(count - 1) - (xn - x_lo));
    if (i0 < 0)
        i0 = 0;
    struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    int chaotic = ev->attr_ready ? ev->attrs.chaotic_index : -1;
    uint32_t prev_epoch = ui_ring_at(ev, i0)->epoch;
    double marks[8];
    uint32_t mark_epoch[8];
    int nmarks = 0;
    for (int i = i0; i < count; i++) {
        const struct engine_impact *im = ui_ring_at(ev, i);
        double x = xn - (count - 1 - i);
        if (im->epoch != prev_epoch) {
            if (nmarks < 8) {
                marks[nmarks] = x - 0.5;
                mark_epoch[nmarks++] = im->epoch;
            }
            prev_epoch = im->epoch;
        }
        int lab = im->residence != ENGINE_LABEL_UNKNOWN ? im->residence : im->label;
        int col = im->epoch == ev->status.epoch ? ui_label_color(ctx->theme, lab, chaotic)
                                          : ctx->theme->dim;
        canvas_plot_point(p, x, im->tau_mod, col);
    }
    if (prev_epoch != ev->status.epoch && nmarks < 8) { /* new epoch, no impact yet */
        marks[nmarks] = xn + 0.5;
        mark_epoch[nmarks++] = ev->status.epoch;
    }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    for (int k = 0; k < nmarks; k++) {
        canvas_vline(c, &ax.map, marks[k], ctx->theme->epoch, CANVAS_LINE_DASHED);
        int cx, cy;
        if (canvas_map_cell(&ax.map, marks[k], ax.map.y1, &cx, &cy) &&
            cx + 6 < ax.map.area.x + ax.map.area.w) {
            char t[24];
            snprintf(t, sizeof t, "ep %u", (unsigned)mark_epoch[k]);
            canvas_text(c, cx + 1, ax.map.area.y, t, -1, ctx->theme->epoch,
                        CANVAS_COLOR_DEFAULT, 0);
        }
    }
    snprintf(ctx->note, sizeof ctx->note, "last %d, epoch %u, %s: residence", (int)W,
             (unsigned)ev->status.epoch, letters ? "strip" : "colour");
}

static enum ui_result ts_key(struct view_ctx *ctx, int key)
{
    struct ts_state *s = ctx->state;
    int cap = ctx->ev->cap > 0 ? ctx->ev->cap : 1 << 16;
    if (key == 'w' || key == 'W') {
        if (!s->chosen)
            s->window = ts_window(s, ctx->ev);
        s->chosen = 1;
    }
    if (key == 'w') {
        s->window = s->window / 2 < TS_WINDOW_MIN ? TS_WINDOW_MIN : s->window / 2;
        ui_state_message(ctx->st, 0, "time series: last %d impacts", s->window);
        return UI_REDRAW;
    }
    if (key == 'W') {
        s->window = s->window * 2 > cap ? cap : s->window * 2;
        ui_state_message(ctx->st, 0, "time series: last %d impacts", s->window);
        return UI_REDRAW;
    }
    return UI_PASS;
}

static const char *const ts_help[] = {"w / W     show half / twice as many impacts", NULL};

const struct ui_view_def ui_view_timeseries = {
    .name = "timeseries",
    .title = "time series τ_n mod 2π",
    .title_ascii = "time series tau_n mod 2pi",
    .key = '1',
    .help = ts_help,
    .create = ts_create,
    .destroy = ts_destroy,
    .update = ts_update,
    .draw = ts_draw,
    .handle_key = ts_key,
    .dashboard = 1,
};
