/* viewlib.c: small helpers shared by the views (include/tui_view.h). */
#include "tui_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

const struct engine_impact *ui_ring_at(const struct engine_view *ev, int i)
{
    return &ev->ring[(ev->head + i) % ev->cap];
}

int ui_epoch_first(const struct engine_view *ev)
{
    /* epochs never decrease along the ring: binary search for the first
     * impact of the current epoch */
    int lo = 0, hi = ev->count;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (ui_ring_at(ev, mid)->epoch < ev->status.epoch)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

const char *ui_txt(const struct view_ctx *ctx, const char *utf8, const char *ascii)
{
    return ctx->mode == CANVAS_BRAILLE ? utf8 : ascii;
}

void ui_axes_layout(const struct view_ctx *ctx, struct canvas_rect r, double x0, double x1,
                    double y0, double y1, const char *x_title, const char *y_title,
                    struct canvas_axes *ax)
{
    ui_axes_layout_scaled(ctx, r, x0, x1, y0, y1, x_title, y_title, 0, ax);
}

void ui_axes_scaled(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r, double x0,
                    double x1, double y0, double y1, const char *x_title, const char *y_title,
                    unsigned scale, struct canvas_axes *ax)
{
    ui_axes_layout_scaled(ctx, r, x0, x1, y0, y1, x_title, y_title, scale, ax);
    ui_axes_draw(ctx, c, ax);
}

void ui_axes_layout_scaled(const struct view_ctx *ctx, struct canvas_rect r, double x0,
                           double x1, double y0, double y1, const char *x_title,
                           const char *y_title, unsigned scale, struct canvas_axes *ax)
{
    memset(ax, 0, sizeof *ax);
    ax->scale = scale;
    ax->outer = r;
    ax->x_min = x0;
    ax->x_max = x1;
    ax->y_min = y0;
    ax->y_max = y1;
    ax->x_title = x_title;
    ax->y_title = y_title;
    ax->fg = ctx->theme->dim;
    canvas_axes_layout(ax);
    /* canvas_axes_layout drops every x label when a nice tick falls on the
     * right end (its centred label would stick out): then widen the range
     * a little so the last nice tick moves inside */
    if (!(ax->shown & CANVAS_AXES_XLABELS) && ax->map.area.w >= 20 && r.h >= 6) {
        ax->outer = r;
        ax->x_min = x0;
        ax->x_max = x1 + (x1 - x0) * 0.04;
        canvas_axes_layout(ax);
    }
}

void ui_axes_draw(struct view_ctx *ctx, struct canvas *c, const struct canvas_axes *ax)
{
    canvas_axes_draw(c, ax);
    ctx->last_map = ax->map;
}

void ui_axes(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r, double x0,
             double x1, double y0, double y1, const char *x_title, const char *y_title,
             struct canvas_axes *ax)
{
    ui_axes_layout(ctx, r, x0, x1, y0, y1, x_title, y_title, ax);
    ui_axes_draw(ctx, c, ax);
}

void ui_range_track(double r[2], double lo, double hi)
{
    if (!isfinite(lo) || !isfinite(hi))
        return;
    if (hi < lo) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    double span = hi - lo;
    if (span < 1e-9)
        span = fabs(hi) > 1e-9 ? fabs(hi) * 0.1 : 0.1;
    double plo = lo - 0.05 * span, phi = hi + 0.05 * span;
    if (r[0] > r[1]) { /* unset */
        r[0] = plo;
        r[1] = phi;
        return;
    }
    if (plo < r[0])
        r[0] = plo;
    if (phi > r[1])
        r[1] = phi;
    /* data use under a third of the range: shrink to them */
    if ((phi - plo) * 3 < r[1] - r[0]) {
        r[0] = plo;
        r[1] = phi;
    }
}

void ui_density_grid(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                     const uint32_t *cnt, int pw, int ph)
{
    struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_DOTS);
    int qw, qh;
    canvas_plot_size(p, &qw, &qh);
    if (qw != pw || qh != ph || pw <= 0 || ph <= 0) {
        canvas_plot_free(p);
        return;
    }
    if (ctx->depth == CANVAS_DEPTH_NONE) {
        for (int py = 0; py < ph; py++)
            for (int px = 0; px < pw; px++)
                if (cnt[(size_t)py * (size_t)pw + (size_t)px])
                    canvas_plot_count_pixel(p, px, py, cnt[(size_t)py * (size_t)pw + (size_t)px]);
        canvas_plot_render_density(p, c, CANVAS_RAMP_GREY, CANVAS_DENSITY_LOG);
        canvas_plot_free(p);
        return;
    }
    uint32_t max = 0;
    for (size_t i = 0; i < (size_t)pw * (size_t)ph; i++)
        if (cnt[i] > max)
            max = cnt[i];
    if (max > 0) {
        /* log level of each pixel; every pixel is drawn, then each cell's
         * densest pixel once more, so the cell (whose dots share one colour)
         * takes the colour of its densest dot */
        const struct ui_theme *t = ctx->theme;
        double lmax = log1p((double)max);
        int top = t->n_ramp - 1;
        for (int cy = 0; cy < ph; cy += 4)
            for (int cx = 0; cx < pw; cx += 2) {
                int best = -1, bx = 0, by = 0;
                for (int py = cy; py < cy + 4 && py < ph; py++)
                    for (int px = cx; px < cx + 2 && px < pw; px++) {
                        uint32_t k = cnt[(size_t)py * (size_t)pw + (size_t)px];
                        if (!k)
                            continue;
                        int l = max == 1 ? top / 2 : (int)(log1p((double)k) / lmax * top + 0.5);
                        canvas_plot_pixel(p, px, py, t->ramp[l]);
                        if (l > best) {
                            best = l;
                            bx = px;
                            by = py;
                        }
                    }
                if (best >= 0)
                    canvas_plot_pixel(p, bx, by, t->ramp[best]);
            }
        canvas_plot_render(p, c);
    }
    canvas_plot_free(p);
}

void ui_density_points(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                       const double *xs, const double *ys, int n)
{
    struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_DOTS);
    int pw, ph;
    canvas_plot_size(p, &pw, &ph);
    if (pw <= 0 || ph <= 0) {
        canvas_plot_free(p);
        return;
    }
    uint32_t *cnt = xcalloc((size_t)pw * (size_t)ph, sizeof *cnt);
    for (int i = 0; i < n; i++) {
        int px, py;
        if (canvas_plot_pixel_of(p, xs[i], ys[i], &px, &py))
            cnt[(size_t)py * (size_t)pw + (size_t)px]++;
    }
    canvas_plot_free(p);
    ui_density_grid(ctx, c, m, cnt, pw, ph);
    free(cnt);
}

void ui_label_legend(struct view_ctx *ctx, struct canvas *c, const struct canvas_rect *area)
{
    const struct engine_view *ev = ctx->ev;
    struct canvas_legend_entry e[ATTR_MAX + 2];
    int n = 0;
    uint32_t mark = ctx->mode == CANVAS_BRAILLE ? 0x25CF : 'o';
    if (!ev->attr_ready) {
        e[n++] = (struct canvas_legend_entry){"?", ctx->theme->unknown, mark};
    } else {
        for (int i = 0; i < ev->attrs.n && n < ATTR_MAX; i++)
            e[n++] = (struct canvas_legend_entry){
                ev->attrs.a[i].label, ui_label_color(ctx->theme, i, ev->attrs.chaotic_index), mark};
        e[n++] = (struct canvas_legend_entry){"none", ctx->theme->none, mark};
    }
    if (area->h >= n + 2 && area->w >= 16)
        canvas_legend(c, area, e, n, ctx->theme->dim);
}
