/* hop.c: the hop view: live basin-hopping statistics of the
 * engine's noisy trajectory, from its hop tracker (hop.h, engine.h "HOP
 * STATISTICS"; the rule, tol and K, is printed with every number).
 *
 *   counters   impacts of the epoch, hops (and returns), the hop rate per
 *              impact -- with zero hops its one-sided 95% upper bound 3/N
 *              instead --, the mean residence per attractor with its
 *              standard error and the number of completed residences, the
 *              fractions of time on each attractor and in transient, the
 *              largest Lyapunov exponent of the noisy trajectory (this
 *              epoch's running estimate), the basin-grid state;
 *   strip      which attractor the orbit is on over the ring's impacts of
 *              this epoch, oldest left, newest right: each cell the most
 *              frequent residence classification of its impacts
 *              (engine_impact.residence: the tracker's classification at
 *              that impact, so a stay shows from its confirmation on);
 *   histogram  completed residence times in the tracker's log bins (2 per
 *              octave: engine_view.hop_hist), per attractor, bars side by
 *              side (x = log2 of the residence time in impacts).
 * Only the current epoch counts (the tracker restarts with every epoch). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hop.h"
#include "tui_view.h"

enum { HV_MAX_STRIP = 512, HV_TEXT_ROWS = 6 };

static int res_color(const struct view_ctx *ctx, int res)
{
    const struct engine_view *ev = ctx->ev;
    if (res == ENGINE_LABEL_UNKNOWN)
        return ctx->theme->unknown;
    if (res < 0)
        return ctx->theme->none;
    return ui_label_color(ctx->theme, res, ev->attr_ready ? ev->attrs.chaotic_index : -1);
}

static const char *att_name(const struct engine_view *ev, int k)
{
    return ev->attr_ready && k < ev->attrs.n ? ev->attrs.a[k].label : "?";
}

static void line(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r, int row,
                 const char *text, int color)
{
    if (row >= r.h)
        return;
    canvas_text(c, r.x + 1, r.y + row, text, r.w - 1, color, CANVAS_COLOR_DEFAULT, 0);
}

/* The attractor strip on one row from x0, w cells wide. */
static void strip(struct view_ctx *ctx, struct canvas *c, int x0, int y, int w)
{
    const struct engine_view *ev = ctx->ev;
    int first = ui_epoch_first(ev), n = ev->count - first;
    if (w > HV_MAX_STRIP)
        w = HV_MAX_STRIP;
    if (n <= 0 || w <= 0)
        return;
    int bra = ctx->mode == CANVAS_BRAILLE;
    for (int k = 0; k < w; k++) {
        int a = first + (int)((long long)n * k / w), b = first + (int)((long long)n * (k + 1) / w);
        if (b <= a)
            continue;
        int cnt[HOP_MAX_ATTR + 2] = {0}; /* [0..] attractors, [MAX] transient, [MAX+1] unknown */
        for (int i = a; i < b; i++) {
            int r = ui_ring_at(ev, i)->residence;
            cnt[r >= 0 && r < HOP_MAX_ATTR ? r : r == HOP_NONE ? HOP_MAX_ATTR : HOP_MAX_ATTR + 1]++;
        }
        int best = 0;
        for (int j = 1; j < HOP_MAX_ATTR + 2; j++)
            if (cnt[j] > cnt[best])
                best = j;
        int res = best < HOP_MAX_ATTR ? best : best == HOP_MAX_ATTR ? HOP_NONE : ENGINE_LABEL_UNKNOWN;
        uint32_t g;
        if (!bra || ctx->depth != CANVAS_DEPTH_256) /* letters when colour cannot carry it */
            g = res >= 0 ? (uint32_t)att_name(ev, res)[0] : res == HOP_NONE ? '~' : '?';
        else
            g = res >= 0 ? 0x2588 : res == HOP_NONE ? 0x2592 : 0x2591;
        canvas_set_cell(c, x0 + k, y, g, res_color(ctx, res), CANVAS_COLOR_DEFAULT, 0);
    }
}

static void histogram(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct engine_view *ev = ctx->ev;
    int na = ev->attr_ready ? ev->attrs.n : 0;
    if (na > HOP_MAX_ATTR)
        na = HOP_MAX_ATTR;
    if (na > ev->status.hop.nattr)
        na = ev->status.hop.nattr;
    int bmax = 1;
    uint64_t cmax = 0;
    for (int a = 0; a < na; a++)
        for (int b = 0; b < HOP_HIST_BINS; b++)
            if (ev->status.hop_hist[a][b]) {
                if (b + 1 > bmax)
                    bmax = b + 1;
                if (ev->status.hop_hist[a][b] > cmax)
                    cmax = ev->status.hop_hist[a][b];
            }
    /* x: log2 of the residence time; bin b spans [b, b + 1) / per octave */
    double xhi = (double)(bmax + 1) / HOP_HIST_PER_OCTAVE;
    if (xhi < 8)
        xhi = 8;
    struct canvas_axes ax;
    ui_axes_scaled(ctx, c, r, 0, xhi, 0, cmax > 0 ? (double)cmax * 1.1 : 1,
                   ui_txt(ctx, "log₂ residence time (impacts)", "log2 residence time (impacts)"),
                   "residences", CANVAS_SCALE_INT_Y, &ax);
    if (cmax == 0) {
        canvas_text(c, ax.map.area.x + 1, ax.map.area.y, "no completed residence yet",
                    ax.map.area.w - 1, ctx->theme->dim, CANVAS_COLOR_DEFAULT, 0);
        return;
    }
    struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    double bw = 1.0 / HOP_HIST_PER_OCTAVE;
    for (int a = 0; a < na; a++)
        for (int b = 0; b < HOP_HIST_BINS; b++) {
            if (!ev->status.hop_hist[a][b])
                continue;
            double x = b * bw + bw * (0.2 + 0.6 * a / (na > 1 ? na - 1 : 1));
            canvas_plot_line(p, x, 0, x, (double)ev->status.hop_hist[a][b], res_color(ctx, a));
        }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
}

static void hv_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct engine_view *ev = ctx->ev;
    const struct hop_stats *st = &ev->status.hop;
    char t[256];
    int dim = ctx->theme->dim, fg = ctx->theme->fg;
    canvas_clear_rect(c, &r);
    ctx->legend = UI_LEGEND_LABELS |
                  (ctx->depth != CANVAS_DEPTH_256 || ctx->mode == CANVAS_ASCII ? UI_LEGEND_LETTERS : 0);
    if (!ev->status.hop_ready) {
        line(ctx, c, r, 0, ev->attr_ready ? "hop tracking off" :
                               "finding the attractors of these parameters ...", dim);
        snprintf(ctx->note, sizeof ctx->note, "epoch %u", (unsigned)ev->status.epoch);
        return;
    }
    int na = st->nattr < ev->attrs.n ? st->nattr : ev->attrs.n;
    const char *sg = ui_txt(ctx, "σ", "sigma");
    snprintf(t, sizeof t, "%s=%.4g  rule: tol %.3g, K %d   impacts %llu (this epoch)%s", sg, ev->status.sigma,
             st->rule.tol, st->rule.confirm, (unsigned long long)st->impacts,
             ev->status.ramp_active ? "  [ramp]" : "");
    line(ctx, c, r, 0, t, fg);
    if (st->hops > 0)
        snprintf(t, sizeof t, "hops %llu  hop rate %.3g per impact  returns %llu (left, came back)",
                 (unsigned long long)st->hops, st->hop_rate, (unsigned long long)st->returns);
    else
        snprintf(t, sizeof t, "hops 0  hop rate < %.3g per impact (95%%, %llu impacts)  returns %llu (left, came back)",
                 st->hop_rate_upper95, (unsigned long long)st->impacts,
                 (unsigned long long)st->returns);
    line(ctx, c, r, 1, t, fg);
    size_t k = (size_t)snprintf(t, sizeof t, "mean residence");
    for (int a = 0; a < na && k + 60 < sizeof t; a++) {
        if (ev->attrs.a[a].kind != ATTR_PERIODIC)
            continue;
        if (isfinite(st->residence_mean[a]))
            k += (size_t)snprintf(t + k, sizeof t - k, "  %s %.0f %s %.0f (n=%llu)", att_name(ev, a),
                                  st->residence_mean[a], ui_txt(ctx, "±", "+-"),
                                  isfinite(st->residence_err[a]) ? st->residence_err[a] : 0.0,
                                  (unsigned long long)st->residences[a]);
        else
            k += (size_t)snprintf(t + k, sizeof t - k, "  %s -", att_name(ev, a));
    }
    line(ctx, c, r, 2, t, fg);
    k = (size_t)snprintf(t, sizeof t, "time");
    for (int a = 0; a < na && k + 40 < sizeof t; a++)
        k += (size_t)snprintf(t + k, sizeof t - k, "  %s %.1f%%", att_name(ev, a),
                              100 * st->time_fraction[a]);
    snprintf(t + k, sizeof t - k, "  transient %.1f%%", 100 * st->transient_fraction);
    line(ctx, c, r, 3, t, fg);
    const char *basin = ev->status.basin_state == 2 ? "ready" : ev->status.basin_state == 1 ? "filling" : "off";
    char bp[48] = "";
    if (ev->status.basin_state == 1 && ev->status.basin_total > 0)
        snprintf(bp, sizeof bp, " %.0f%%", 100.0 * (double)ev->status.basin_done / (double)ev->status.basin_total);
    char lm[24] = "- (transient)"; /* no estimate during the epoch's transient */
    if (isfinite(st->lyapunov_max))
        snprintf(lm, sizeof lm, "%+.4f", st->lyapunov_max);
    snprintf(t, sizeof t, "%s(noisy) %s   on now: %s   basin grid %s%s",
             ui_txt(ctx, "λmax", "lmax"), lm,
             st->current >= 0 ? att_name(ev, st->current) : "transient", basin, bp);
    line(ctx, c, r, 4, t, fg);
    /* the strip */
    int y = r.y + HV_TEXT_ROWS - 1;
    if (r.h > HV_TEXT_ROWS + 1) {
        const char *lab = "on:";
        canvas_text(c, r.x + 1, y, lab, 4, dim, CANVAS_COLOR_DEFAULT, 0);
        strip(ctx, c, r.x + 5, y, r.w - 6);
    }
    if (r.h > HV_TEXT_ROWS + 4) {
        struct canvas_rect h = {r.x, r.y + HV_TEXT_ROWS, r.w, r.h - HV_TEXT_ROWS};
        histogram(ctx, c, h);
    }
    snprintf(ctx->note, sizeof ctx->note, "epoch %u, strip: last %d", (unsigned)ev->status.epoch,
             ev->count - ui_epoch_first(ev));
}

const struct ui_view_def ui_view_hop = {
    .name = "hop",
    .title = "basin hopping: residences and hops",
    .title_ascii = "basin hopping: residences and hops",
    .key = '8',
    .draw = hv_draw,
    .dashboard = 0,
};
