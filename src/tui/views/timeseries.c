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
 * Window: the newest `window` impacts (w / W halve / double it).  The
 * x axis is n of the current epoch; impacts of earlier epochs sit to the
 * left of the epoch's start (negative n), drawn dim, and every epoch start
 * inside the window is marked by a dashed vertical line, so two parameter
 * values are never mixed silently.  The window scrolls in jumps of 1/8 of
 * its width (oscilloscope style): between jumps only the new points change
 * on screen, which keeps the bytes sent to the terminal low. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tui_view.h"
#include "xalloc.h"

enum { TS_WINDOW_DEFAULT = 4000, TS_WINDOW_MIN = 50, TS_JUMPS = 8 };

struct ts_state {
    int window;
};

static void *ts_create(void)
{
    struct ts_state *s = xcalloc(1, sizeof *s);
    s->window = TS_WINDOW_DEFAULT;
    return s;
}

static void ts_destroy(void *p) { free(p); }

static void ts_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct ts_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int count = ev->count;
    double W = s->window;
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
    ctx->legend = 1;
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
    snprintf(ctx->note, sizeof ctx->note, "last %d, epoch %u, colour: residence", s->window,
             (unsigned)ev->status.epoch);
}

static enum ui_result ts_key(struct view_ctx *ctx, int key)
{
    struct ts_state *s = ctx->state;
    int cap = ctx->ev->cap > 0 ? ctx->ev->cap : 1 << 16;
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
    .draw = ts_draw,
    .handle_key = ts_key,
    .dashboard = 1,
};
