/* lyapunov.c: the running Lyapunov exponents against impact number (the
 * paper's Figs. 3c/d, 7c/d, 8b), with the area identity
 *     lambda1 + lambda2 = 2 ln r - beta <Delta>
 * drawn as a dashed reference line and the sum lambda1 + lambda2 as a thin
 * third curve, so the check is visible.  Data: the current epoch's impacts
 * in the ring (each carries the running estimates after it), thinned to
 * about two samples per braille column.  The estimates start after the
 * epoch's transient (engine.h TRANSIENT: a fresh QR frame after its
 * status.transient impacts, whose estimates are NaN): the n axis starts
 * there and the header says from which n; during the transient it says
 * how far it is.  The y range ignores the first LY_SKIP of the samples,
 * where the estimates still swing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tui_view.h"
#include "xalloc.h"

#define LY_SKIP 0.1

struct ly_state {
    double yr[2];
    uint32_t epoch;
};

static void *ly_create(void)
{
    struct ly_state *s = xcalloc(1, sizeof *s);
    s->yr[0] = 1;
    s->yr[1] = -1;
    s->epoch = UINT32_MAX;
    return s;
}

static void ly_destroy(void *p) { free(p); }

/* The y range follows the settled part of the epoch's estimates (a new
 * epoch resets it). */
static void ly_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct ly_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int first = ui_epoch_first(ev);
    int n = ev->count - first;
    if (s->epoch != ev->status.epoch) {
        s->epoch = ev->status.epoch;
        s->yr[0] = 1;
        s->yr[1] = -1;
    }
    /* range from the settled part */
    double lo = (double)INFINITY, hi = -(double)INFINITY;
    int skip = (int)(n * LY_SKIP);
    for (int i = first + skip; i < ev->count; i++) {
        const struct engine_impact *im = ui_ring_at(ev, i);
        for (int k = 0; k < 2; k++)
            if (isfinite(im->lyap[k])) {
                lo = fmin(lo, im->lyap[k]);
                hi = fmax(hi, im->lyap[k]);
            }
        double sum = im->lyap[0] + im->lyap[1];
        if (isfinite(sum)) {
            lo = fmin(lo, sum);
            hi = fmax(hi, sum);
        }
    }
    if (isfinite(ev->status.identity)) {
        lo = fmin(lo, ev->status.identity);
        hi = fmax(hi, ev->status.identity);
    }
    if (isfinite(lo) && isfinite(hi))
        ui_range_track(s->yr, lo, hi);
}

static void ly_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct ly_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int first = ui_epoch_first(ev);
    int n = ev->count - first;
    double x0 = 0, x1 = 100;
    const struct engine_status *st = &ev->status;
    if (n > 0) {
        /* from the first estimate: the impact after the transient */
        x0 = (double)ui_ring_at(ev, first)->n;
        if (x0 <= (double)st->transient)
            x0 = (double)st->transient + 1;
        x1 = (double)ui_ring_at(ev, ev->count - 1)->n;
        if (x1 < x0 + 10)
            x1 = x0 + 10;
    }
    double y0 = s->yr[0], y1 = s->yr[1];
    if (y0 > y1) {
        y0 = -0.5;
        y1 = 0.5;
    }
    struct canvas_axes ax;
    ui_axes(ctx, c, r, x0, x1, y0, y1, "n", ui_txt(ctx, "λ", "lambda"), &ax);
    canvas_hline(c, &ax.map, 0.0, ctx->theme->dim, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    if (n > 1) {
        struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
        int pw, ph;
        canvas_plot_size(p, &pw, &ph);
        int stride = n / (2 * (pw > 0 ? pw : 1));
        if (stride < 1)
            stride = 1;
        /* the sum first (thin, grey), then lambda2, then lambda1 on top */
        for (int curve = 2; curve >= 0; curve--) {
            double px = (double)NAN, py = (double)NAN;
            for (int i = first; i < ev->count; i += stride) {
                if (i + stride >= ev->count)
                    i = ev->count - 1; /* always end on the newest */
                const struct engine_impact *im = ui_ring_at(ev, i);
                double y = curve == 2 ? im->lyap[0] + im->lyap[1] : im->lyap[curve];
                double x = (double)im->n;
                if (isfinite(y) && isfinite(py))
                    canvas_plot_line(p, px, py, x, y, ctx->theme->series[curve]);
                else if (isfinite(y))
                    canvas_plot_point(p, x, y, ctx->theme->series[curve]);
                px = x;
                py = y;
            }
        }
        canvas_plot_render(p, c);
        canvas_plot_free(p);
    }
    if (isfinite(ev->status.identity))
        canvas_hline(c, &ax.map, ev->status.identity, ctx->theme->reference,
                     CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    uint32_t mark = ctx->mode == CANVAS_BRAILLE ? 0x2500 : '-';
    struct canvas_legend_entry e[4] = {
        {ui_txt(ctx, "λ1", "l1"), ctx->theme->series[0], mark},
        {ui_txt(ctx, "λ2", "l2"), ctx->theme->series[1], mark},
        {ui_txt(ctx, "λ1+λ2", "l1+l2"), ctx->theme->series[2], mark},
        {ui_txt(ctx, "2ln r-β<Δ>", "2ln r-b<D>"), ctx->theme->reference, mark},
    };
    if (ax.map.area.h >= 8 && ax.map.area.w >= 30)
        canvas_legend(c, &ax.map.area, e, 4, ctx->theme->dim);
    double sum = st->lyap[0] + st->lyap[1];
    char from[64] = "";
    if (st->transient > 0 && !st->transient_over)
        snprintf(from, sizeof from, "transient %llu of %llu, %s from impact %llu, ",
                 (unsigned long long)st->n, (unsigned long long)st->transient,
                 ui_txt(ctx, "λ", "l"), (unsigned long long)st->transient + 1);
    else if (st->transient > 0)
        snprintf(from, sizeof from, "%s from impact %llu (transient %llu out), ", ui_txt(ctx, "λ", "l"),
                 (unsigned long long)st->transient + 1, (unsigned long long)st->transient);
    /* a narrow header keeps where the estimate starts over the identity */
    if (isfinite(sum) && isfinite(st->identity) && (r.w >= 100 || !from[0]))
        snprintf(ctx->note, sizeof ctx->note, "%s%s %.2e, epoch %u", from,
                 ui_txt(ctx, "λ1+λ2 − identity", "l1+l2 - identity"), sum - st->identity,
                 (unsigned)st->epoch);
    else
        snprintf(ctx->note, sizeof ctx->note, "%sepoch %u", from, (unsigned)st->epoch);
}

const struct ui_view_def ui_view_lyapunov = {
    .name = "lyapunov",
    .title = "Lyapunov exponents λ1 λ2",
    .title_ascii = "Lyapunov exponents l1 l2",
    .key = '4',
    .create = ly_create,
    .destroy = ly_destroy,
    .update = ly_update,
    .draw = ly_draw,
    .dashboard = 4,
};
