/* phase.c: the continuous-time phase portrait, position s against
 * velocity v along the exact flights between impacts (the paper's
 * Fig. 3a/b), walls s = -1 and s = 0 drawn.
 *
 * Each impact of the ring carries the flight that ended there (launch
 * phase, s, v, the noisy alpha of that flight and its duration); the view
 * re-evaluates the last `flights` of them of the current epoch with
 * flight_eval (flight.h) at PH_SAMPLES points each and joins the points.
 * A flight that included sticking (impact.stuck) is drawn from the
 * release on: its free part lasts delta minus the contact time, which is
 * the t <= delta congruent to (tau_n - launch phase) mod 2 pi. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "flight.h"
#include "tui_view.h"
#include "xalloc.h"

enum { PH_FLIGHTS_DEFAULT = 200, PH_FLIGHTS_MAX = 4000, PH_SAMPLES = 48 };

struct ph_state {
    int flights;
    double vr[2];
    uint32_t epoch;
};

static void *ph_create(void)
{
    struct ph_state *s = xcalloc(1, sizeof *s);
    s->flights = PH_FLIGHTS_DEFAULT;
    s->vr[0] = 1;
    s->vr[1] = -1;
    s->epoch = UINT32_MAX;
    return s;
}

static void ph_destroy(void *p) { free(p); }

/* Duration of the free part of the flight that ended at impact im. */
static double free_time(const struct engine_impact *im)
{
    if (!im->stuck)
        return im->delta;
    double d = fmod(im->delta - (im->tau_mod - im->launch_phase), MODEL_TWO_PI);
    if (d < 0)
        d += MODEL_TWO_PI;
    if (d > MODEL_TWO_PI - 1e-9)
        d = 0;
    double t = im->delta - d;
    return t > 0 ? t : 0;
}

static void ph_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    struct ph_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int first = ui_epoch_first(ev);
    int n = ev->count - first;
    if (n > s->flights)
        first = ev->count - s->flights, n = s->flights;
    if (s->epoch != ev->status.epoch) {
        s->epoch = ev->status.epoch;
        s->vr[0] = 1;
        s->vr[1] = -1;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        const struct engine_impact *im = ui_ring_at(ev, first + i);
        double a = im->launch_v, b = im->v;
        lo = fmin(lo, fmin(a, b));
        hi = fmax(hi, fmax(a, b));
    }
    /* the speed can peak inside a flight: widen by a sample pass below */
    double vr0 = lo, vr1 = hi;
    struct flight_point pt;
    for (int i = 0; i < n; i++) {
        const struct engine_impact *im = ui_ring_at(ev, first + i);
        struct flight f;
        flight_init(&f, im->alpha_eff, ev->status.p.beta, ev->status.p.gamma, im->launch_phase, im->launch_s,
                    im->launch_v);
        double T = free_time(im);
        for (int k = 1; k < PH_SAMPLES; k += 4) {
            flight_eval(&f, T * k / PH_SAMPLES, &pt);
            vr0 = fmin(vr0, pt.v);
            vr1 = fmax(vr1, pt.v);
        }
    }
    if (n > 0)
        ui_range_track(s->vr, vr0, vr1);
    double v0 = s->vr[0], v1 = s->vr[1];
    if (v0 > v1) {
        v0 = -2;
        v1 = 2;
    }
    struct canvas_axes ax;
    ui_axes(ctx, c, r, -1.08, 0.08, v0, v1, "s", "v", &ax);
    canvas_hline(c, &ax.map, 0.0, ctx->theme->dim, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    int chaotic = ev->attr_ready ? ev->attrs.chaotic_index : -1;
    for (int i = 0; i < n; i++) {
        const struct engine_impact *im = ui_ring_at(ev, first + i);
        int col = ui_label_color(ctx->theme, im->label, chaotic);
        struct flight f;
        flight_init(&f, im->alpha_eff, ev->status.p.beta, ev->status.p.gamma, im->launch_phase, im->launch_s,
                    im->launch_v);
        double T = free_time(im);
        double ps = im->launch_s, pv = im->launch_v;
        for (int k = 1; k <= PH_SAMPLES; k++) {
            double ss, vv;
            if (k == PH_SAMPLES) { /* end exactly on the wall */
                ss = im->wall;
                vv = im->v;
            } else {
                flight_eval(&f, T * k / PH_SAMPLES, &pt);
                ss = im->launch_s + pt.ds;
                vv = pt.v;
            }
            canvas_plot_line(p, ps, pv, ss, vv, col);
            ps = ss;
            pv = vv;
        }
    }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    /* walls, under the data */
    canvas_vline(c, &ax.map, 0.0, ctx->theme->reference, CANVAS_LINE_UNDER);
    canvas_vline(c, &ax.map, -1.0, ctx->theme->reference, CANVAS_LINE_UNDER);
    ctx->legend = 1;
    snprintf(ctx->note, sizeof ctx->note, "last %d flights, epoch %u", n, (unsigned)ev->status.epoch);
}

static enum ui_result ph_key(struct view_ctx *ctx, int key)
{
    struct ph_state *s = ctx->state;
    if (key == 'w' || key == 'W') {
        s->flights = key == 'w' ? s->flights / 2 : s->flights * 2;
        if (s->flights < 5)
            s->flights = 5;
        if (s->flights > PH_FLIGHTS_MAX)
            s->flights = PH_FLIGHTS_MAX;
        ui_state_message(ctx->st, 0, "phase portrait: last %d flights", s->flights);
        return UI_REDRAW;
    }
    return UI_PASS;
}

const struct ui_view_def ui_view_phase = {
    .name = "phase",
    .title = "phase portrait (s, v)",
    .title_ascii = "phase portrait (s, v)",
    .key = '3',
    .help = (const char *const[]){"w / W     draw half / twice as many flights", NULL},
    .create = ph_create,
    .destroy = ph_destroy,
    .draw = ph_draw,
    .handle_key = ph_key,
    .dashboard = 3,
};
