/* uncertainty.c: final-state sensitivity, the paper's Fig. 5: log10 f(eps)
 * against log10 eps with binomial error bars, the least-squares line and
 * the uncertainty exponent with its fit and bootstrap errors.
 *
 * The unc job (uncertainty.h) runs on worker threads at the engine's
 * alpha, beta, gamma, r without noise, against the engine's attractor set,
 * on the section s0 of the engine's initial condition when the view is
 * first drawn (-0.5 by default).  It is smaller than the command line's
 * default so it finishes in seconds: UV_SAMPLES initial conditions, the
 * 12 eps of `rattle uncertainty` from 1e-10 to 1e-2, UV_BOOTSTRAP
 * resamples.  While it runs the plot shows f and the fit over the samples
 * complete so far (unc_job_snapshot); once complete, the bootstrap error
 * too.  `m` doubles the samples (up to UV_MAX_SAMPLES) and recomputes.  A
 * parameter change (or a new attractor set) restarts the job.
 *
 * uv_update follows the engine (restarting the job), takes the job's
 * result so far and tracks the y range; uv_draw draws them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jobs.h"
#include "tui_view.h"
#include "uncertainty.h"
#include "uncertainty_test_hook.h"
#include "xalloc.h"

#define UV_SAMPLES 600
#define UV_MAX_SAMPLES 76800 /* 600 doubled 7 times */
#define UV_BOOTSTRAP 200
#define UV_S0_DEFAULT (-0.5)
#define UV_MIN_YSPAN 0.1 /* decades: the flat f(eps) of the paper's basins still fills the plot */

struct uv_state {
    struct unc_job *job;
    struct attr_set set;          /* the job's classifier reads these two: */
    struct basin_attr_ctx actx;   /* they outlive the job */
    struct model_params jp;
    uint64_t attr_gen;
    int samples;
    double s0;
    int s_set;
    struct unc_result res;
    int have_final;               /* res is the complete result (with bootstrap) */
    int drawn_done;
    double last_draw;             /* jobs_now() of the last frame */
    double yr[2];                 /* stable y range */
    int attrs_ok;                 /* this frame: the engine's set is of its parameters */
    char prog[48];                /* this frame's progress text */
};

/* The samples a new view starts with: UV_SAMPLES, unless a unit test
 * asked for fewer (ui_uncertainty_test_samples). */
static int uv_start_samples = UV_SAMPLES;

void ui_uncertainty_test_samples(int n)
{
    uv_start_samples = n >= 1 && n <= UV_SAMPLES ? n : UV_SAMPLES;
}

static void *uv_create(void)
{
    struct uv_state *s = xcalloc(1, sizeof *s);
    s->samples = uv_start_samples;
    s->yr[0] = 1;
    s->yr[1] = 0; /* unset */
    return s;
}

static void drop_job(struct uv_state *s)
{
    unc_job_free(s->job); /* cancels and joins */
    s->job = NULL;
    s->have_final = 0;
    s->drawn_done = 0;
    memset(&s->res, 0, sizeof s->res);
}

static void uv_destroy(void *p)
{
    struct uv_state *s = p;
    if (!s)
        return;
    drop_job(s);
    free(s);
}

static int uv_busy(void *p)
{
    struct uv_state *s = p;
    /* running, or finished and not yet shown while the view is on screen
     * (one more frame, so "99%" is not left up; a hidden view is not drawn,
     * so it does not keep the loop awake) */
    if (!s->job || s->drawn_done)
        return 0;
    return !job_finished(unc_lifecycle(s->job)) || jobs_now() - s->last_draw < 1.0;
}

static int same_params(const struct model_params *a, const struct model_params *b)
{
    return a->alpha == b->alpha && a->beta == b->beta && a->gamma == b->gamma && a->r == b->r;
}

static void start_job(struct view_ctx *ctx, struct uv_state *s)
{
    const struct engine_view *ev = ctx->ev;
    drop_job(s);
    s->set = ev->attrs;
    s->actx.set = &s->set;
    s->actx.s0 = s->s0;
    s->actx.max_impacts = basin_default_spec().max_impacts;
    struct unc_config c = unc_default_config();
    c.samples = s->samples;
    c.bootstrap = UV_BOOTSTRAP;
    s->job = unc_job_new(&c, basin_attr_classify, &s->actx);
    if (!s->job) {
        ui_state_message(ctx->st, 1, "uncertainty: cannot start the job");
        return;
    }
    s->jp = ev->status.p;
    s->attr_gen = ev->attr_generation;
    s->yr[0] = 1;
    s->yr[1] = 0;
    if (job_start(unc_lifecycle(s->job), ctx->threads, NULL) != 0)
        unc_job_run(s->job, 1, NULL); /* no thread: here (blocks) */
}

static void progress_text(const struct uv_state *s, char *buf, size_t cap)
{
    uint64_t done, total;
    job_progress(unc_lifecycle(s->job), &done, &total);
    double el = s->res.seconds;
    if (s->have_final) {
        snprintf(buf, cap, "100%%"); /* no time: snapshots stay deterministic */
    } else if (job_finished(unc_lifecycle(s->job))) {
        snprintf(buf, cap, "stopped");
    } else {
        double pct = total ? 100.0 * (double)done / (double)total : 0;
        double left = done > 0 ? el * (double)(total - done) / (double)done : 0;
        snprintf(buf, cap, "%.0f%% %.1f s left", pct > 99 ? 99 : pct, left);
    }
}

/* The y range of the frame: over the error bars, at least UV_MIN_YSPAN,
 * tracked so it stays put while the estimate moves. */
static void track_range(struct uv_state *s)
{
    const struct unc_result *res = &s->res;
    int have = s->job && res->samples > 0;
    double ylo = (double)INFINITY, yhi = -(double)INFINITY;
    for (int k = 0; have && k < res->eps_count; k++) {
        double f = res->fraction[k], e = res->fraction_err[k];
        if (!(f > 0))
            continue;
        ylo = fmin(ylo, log10(f - e > f * 0.1 ? f - e : f * 0.1));
        yhi = fmax(yhi, log10(fmin(1.0, f + e)));
    }
    if (!(ylo <= yhi)) {
        ylo = -2;
        yhi = 0;
    }
    if (yhi - ylo < UV_MIN_YSPAN) {
        double m = 0.5 * (ylo + yhi);
        ylo = m - 0.5 * UV_MIN_YSPAN;
        yhi = m + 0.5 * UV_MIN_YSPAN;
    }
    ui_range_track(s->yr, ylo, yhi);
}

static void uv_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct uv_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    s->last_draw = jobs_now();
    if (!s->s_set) {
        s->s0 = ev->status.s0 > -1 && ev->status.s0 < 0 ? ev->status.s0 : UV_S0_DEFAULT;
        s->s_set = 1;
    }
    int attrs_ok = ev->attr_ready && same_params(&ev->attrs.p, &ev->status.p);
    s->attrs_ok = attrs_ok;
    if (s->job && (!same_params(&s->jp, &ev->status.p) || (attrs_ok && s->attr_gen != ev->attr_generation)))
        drop_job(s);
    if (attrs_ok && !s->job)
        start_job(ctx, s);
    if (s->job) {
        int fin = job_finished(unc_lifecycle(s->job));
        if (fin && !s->have_final) {
            if (unc_job_result(s->job, &s->res) == 0) {
                s->have_final = 1;
                s->yr[0] = 1; /* a tight range for the final picture */
                s->yr[1] = 0;
            }
            else
                unc_job_snapshot(s->job, &s->res);
        } else if (!fin) {
            unc_job_snapshot(s->job, &s->res);
        }
        if (fin)
            s->drawn_done = 1;
    }
    track_range(s);
    s->prog[0] = '\0';
    if (s->job)
        progress_text(s, s->prog, sizeof s->prog);
}

/* The exponent and the run, top left inside the plot. */
static void draw_texts(struct view_ctx *ctx, const struct uv_state *s, struct canvas *c,
                       const struct canvas_map *m, int fit_ok, int zeros)
{
    const struct ui_theme *th = ctx->theme;
    const struct unc_result *res = &s->res;
    const struct unc_fit *fit = &res->fit;
    char line[160];
    const char *w = ui_txt(ctx, "ϖ", "exponent");
    const char *pm = ui_txt(ctx, "±", "+-");
    if (fit_ok && isfinite(fit->slope_err) && s->have_final && isfinite(res->bootstrap_err))
        snprintf(line, sizeof line, " %s = %.4f %s %.4f (fit) %s %.4f (bootstrap) ", w, fit->slope,
                 pm, fit->slope_err, pm, res->bootstrap_err);
    else if (fit_ok && isfinite(fit->slope_err))
        snprintf(line, sizeof line, " %s = %.4f %s %.4f (fit, so far) ", w, fit->slope, pm,
                 fit->slope_err);
    else if (fit_ok)
        snprintf(line, sizeof line, " %s = %.4f (so far) ", w, fit->slope);
    else
        snprintf(line, sizeof line, " %s: not enough points yet ", w);
    canvas_text(c, m->area.x + 1, m->area.y, line, m->area.w - 1, th->focus, CANVAS_COLOR_DEFAULT,
                CANVAS_ATTR_BOLD);
    snprintf(line, sizeof line, " %s %.4g, N = %d of %d, %d %s%s; m: more ",
             ui_txt(ctx, "α =", "alpha"), s->jp.alpha, res->samples, s->samples, res->eps_count,
             ui_txt(ctx, "ε", "eps"), zeros ? ", some f = 0 (left out)" : "");
    if (m->area.h >= 3)
        canvas_text(c, m->area.x + 1, m->area.y + 1, line, m->area.w - 1, th->dim,
                    CANVAS_COLOR_DEFAULT, 0);
}

static void uv_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct uv_state *s = ctx->state;
    const struct ui_theme *th = ctx->theme;
    struct unc_config cfg = unc_default_config();
    const struct unc_result *res = &s->res;
    int have = s->job && res->samples > 0;
    /* x over the eps list, y as tracked by the update */
    double xlo = log10(cfg.eps_min) - 0.5, xhi = log10(cfg.eps_max) + 0.5;
    struct canvas_axes ax;
    ui_axes(ctx, c, r, xlo, xhi, s->yr[0], s->yr[1], ui_txt(ctx, "log₁₀ ε", "log10 eps"),
            ui_txt(ctx, "log₁₀ f(ε)", "log10 f(eps)"), &ax);
    const struct canvas_map *m = &ax.map;
    if (!s->job) {
        snprintf(ctx->note, sizeof ctx->note, s->attrs_ok ? "cannot start" : "finding the attractors ...");
        return;
    }
    snprintf(ctx->note, sizeof ctx->note, "N=%d  %s", res->samples, s->prog);
    if (m->area.w <= 0 || m->area.h <= 0 || !have)
        return;

    /* fitted line and error bars on a braille layer, points as glyphs */
    struct canvas_plot *p = canvas_plot_create(m, CANVAS_PLOT_DOTS);
    const struct unc_fit *fit = &res->fit;
    int fit_ok = fit->points >= 2 && isfinite(fit->slope) && isfinite(fit->intercept);
    if (fit_ok) {
        double a = fit->intercept / log(10.0);
        canvas_plot_line(p, xlo, a + fit->slope * xlo, xhi, a + fit->slope * xhi, th->series[1]);
    }
    for (int k = 0; k < res->eps_count; k++) {
        double f = res->fraction[k], e = res->fraction_err[k];
        if (!(f > 0))
            continue;
        double x = log10(res->eps[k]);
        double lo = f - e > 0 ? log10(f - e) : m->y0, hi = log10(f + e);
        canvas_plot_line(p, x, lo, x, hi, th->fg >= 0 ? th->fg : th->title);
    }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    int zeros = 0;
    for (int k = 0; k < res->eps_count; k++) {
        double f = res->fraction[k];
        double x = log10(res->eps[k]);
        int cx, cy;
        if (f > 0) {
            if (canvas_map_cell(m, x, log10(f), &cx, &cy))
                canvas_set_cell(c, cx, cy, ctx->mode == CANVAS_BRAILLE ? 0x25CF : 'o',
                                th->series[0], CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
        } else {
            zeros++; /* f = 0: left out of the fit, marked at the bottom */
            if (canvas_map_cell(m, x, m->y0, &cx, &cy))
                canvas_set_cell(c, cx, cy, ctx->mode == CANVAS_BRAILLE ? 0x25BD : 'v',
                                th->dim, CANVAS_COLOR_DEFAULT, 0);
        }
    }
    draw_texts(ctx, s, c, m, fit_ok, zeros);
}

static enum ui_result uv_key(struct view_ctx *ctx, int key)
{
    struct uv_state *s = ctx->state;
    if (key != 'm')
        return UI_PASS;
    if (s->samples * 2 > UV_MAX_SAMPLES) {
        ui_state_message(ctx->st, 1, "uncertainty: at most %d samples here; use rattle uncertainty",
                         UV_MAX_SAMPLES);
        return UI_REDRAW;
    }
    s->samples *= 2;
    drop_job(s); /* restarted at the next draw */
    ui_state_message(ctx->st, 0, "uncertainty: %d samples", s->samples);
    return UI_REDRAW;
}

static void uv_finish(struct view_ctx *ctx)
{
    struct uv_state *s = ctx->state;
    if (s->job)
        job_wait(unc_lifecycle(s->job));
}

static const char *const uv_help[] = {
    "m         more samples (twice as many) and recompute",
    NULL,
};

const struct ui_view_def ui_view_uncertainty = {
    .name = "uncertainty",
    .title = "uncertainty exponent: log f(ε) vs log ε",
    .title_ascii = "uncertainty exponent: log f(eps) vs log eps",
    .key = '7',
    .help = uv_help,
    .create = uv_create,
    .destroy = uv_destroy,
    .update = uv_update,
    .draw = uv_draw,
    .handle_key = uv_key,
    .handle_mouse = NULL,
    .busy = uv_busy,
    .finish = uv_finish,
    .dashboard = 0,
};
