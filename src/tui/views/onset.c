/* onset.c: the onset view: hop rate and mean residence against
 * sigma, log scales, over a range around the current sigma, from the
 * sigma x seeds sweep job (hopsweep.h) on worker threads while the view
 * draws what is done.
 *
 * Range: OV_NSIGMA log-spaced values from sigma/4 to 4 sigma, or
 * OV_LO..OV_HI when sigma = 0; OV_SEEDS seeds x OV_IMPACTS impacts per
 * value, started on A, the engine's attractors (the noiseless map at the
 * engine's alpha, beta, gamma, r) and rule (tol in use, K = default).  The
 * job restarts when those parameters change or sigma moves by more than
 * OV_RECENTRE (not while a sigma ramp runs: the range stays put and the
 * ramp's sigma slides along it); a running job is cancelled first.
 * Marks: the current sigma (dashed), the estimated onset = the smallest
 * sigma of the range whose runs saw a hop (solid), and under them the
 * safe-noise sentence of `rattle hop`: "no hop below sigma = ... in ...
 * impacts; rate < ... per impact, 95%" (3/N: the rule of three over the
 * N = seeds x impacts impacts of each sigma value).
 *
 * The sweep runs in the background on its own lifecycle (jobs.h).
 * ov_update (re)starts it and takes the pooled points done so far; ov_draw
 * draws them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hopsweep.h"
#include "jobs.h"
#include "tui_view.h"
#include "xalloc.h"

#define OV_NSIGMA 10
#define OV_SEEDS 4
#define OV_IMPACTS 50000
#define OV_LO 0.003
#define OV_HI 0.04
#define OV_RECENTRE 0.25 /* relative change of sigma that recentres the range */

struct ov_state {
    struct hopsweep *hs;
    struct model_params p;   /* the job's parameters */
    double centre;           /* the sigma the range was made for */
    double sigma[OV_NSIGMA];
    double started;
    int failed;              /* could not start (message shown once) */
    /* this frame, from the update */
    struct hopsweep_point pt[OV_NSIGMA];
    int npt;
    double onset;
    int runs_done, nruns, running;
};

static void *ov_create(void)
{
    return xcalloc(1, sizeof(struct ov_state));
}

static void drop_job(struct ov_state *s)
{
    hopsweep_destroy(s->hs); /* cancels and joins a background run */
    s->hs = NULL;
}

static void ov_destroy(void *p)
{
    struct ov_state *s = p;
    if (!s)
        return;
    drop_job(s);
    free(s);
}

static int ov_busy(void *p)
{
    struct ov_state *s = p;
    return s->hs && job_running(hopsweep_lifecycle(s->hs));
}

static void start_job(struct view_ctx *ctx, struct ov_state *s)
{
    const struct engine_view *ev = ctx->ev;
    drop_job(s);
    double c = ev->status.sigma, lo = c / 4, hi = 4 * c;
    if (!(c > 0)) {
        lo = OV_LO;
        hi = OV_HI;
    }
    if (hi > 0.5)
        hi = 0.5;
    for (int j = 0; j < OV_NSIGMA; j++)
        s->sigma[j] = lo * pow(hi / lo, (double)j / (OV_NSIGMA - 1));
    struct hopsweep_config cfg;
    hopsweep_default_config(&cfg);
    cfg.p = ev->status.p;
    cfg.sigma = s->sigma;
    cfg.nsigma = OV_NSIGMA;
    cfg.seeds = OV_SEEDS;
    cfg.impacts = OV_IMPACTS;
    cfg.lyapunov = 0;
    cfg.threads = ctx->threads;
    cfg.start = attr_by_label(&ev->attrs, "A") >= 0 ? "A" : NULL;
    if (ev->status.label_tol > 0)
        cfg.rule.tol = ev->status.label_tol;
    char err[200];
    s->p = ev->status.p;
    s->centre = c;
    s->hs = hopsweep_create(&cfg, &ev->attrs, err, sizeof err);
    if (!s->hs) {
        if (!s->failed)
            ui_state_message(ctx->st, 1, "onset: %s", err);
        s->failed = 1;
        return;
    }
    s->failed = 0;
    s->started = jobs_now();
    if (job_start(hopsweep_lifecycle(s->hs), ctx->threads, NULL) != 0)
        hopsweep_run(s->hs, NULL, NULL); /* no thread: here (blocks) */
}

static int params_differ(const struct model_params *a, const struct model_params *b)
{
    return a->alpha != b->alpha || a->beta != b->beta || a->gamma != b->gamma || a->r != b->r;
}

static int recentre(const struct ov_state *s, double sigma)
{
    if (!(s->centre > 0) || !(sigma > 0))
        return (s->centre > 0) != (sigma > 0);
    return fabs(sigma / s->centre - 1) > OV_RECENTRE;
}

/* The safe-noise sentence (as `rattle hop` prints it). */
static void sentence(const struct view_ctx *ctx, const struct ov_state *s,
                     const struct hopsweep_point *pt, int npt, double onset, char *out,
                     size_t cap)
{
    const char *sg = ui_txt(ctx, "σ", "sigma");
    uint64_t total = (uint64_t)OV_SEEDS * OV_IMPACTS;
    double upper0 = hop_poisson_upper95(0) / (double)total;
    int nbelow = 0, done = 0;
    for (int j = 0; j < npt; j++) {
        if (pt[j].seeds_done == OV_SEEDS)
            done++;
        if (isfinite(onset) && s->sigma[j] < onset)
            nbelow++;
    }
    if (!isfinite(onset)) {
        if (done < npt)
            snprintf(out, cap, "no hop yet (%d of %d %s values complete)", done, npt, sg);
        else
            snprintf(out, cap, "no hop below %s = %.3g in %llu impacts; rate < %.2g per impact, 95%%",
                     sg, s->sigma[npt - 1], (unsigned long long)total, upper0);
    } else if (nbelow == 0) {
        snprintf(out, cap, "hops already at %s = %.3g, the smallest tried: the onset is lower", sg,
                 s->sigma[0]);
    } else {
        snprintf(out, cap, "no hop below %s = %.3g in %llu impacts; rate < %.2g per impact, 95%%", sg,
                 onset, (unsigned long long)total, upper0);
    }
}

static void marks(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                  double onset, int labels)
{
    const struct engine_view *ev = ctx->ev;
    int cx, cy;
    if (ev->status.sigma > 0) {
        canvas_vline(c, m, log10(ev->status.sigma), ctx->theme->epoch, CANVAS_LINE_DASHED);
        if (labels && canvas_map_cell(m, log10(ev->status.sigma), m->y1, &cx, &cy) &&
            cx + 4 < m->area.x + m->area.w)
            canvas_text(c, cx + 1, m->area.y, ui_txt(ctx, "σ now", "sigma now"), -1,
                        ctx->theme->epoch, CANVAS_COLOR_DEFAULT, 0);
    }
    if (isfinite(onset)) {
        canvas_vline(c, m, log10(onset), ctx->theme->reference, 0);
        if (labels && canvas_map_cell(m, log10(onset), m->y1, &cx, &cy) && cx - 6 >= m->area.x)
            canvas_text(c, cx - 6, m->area.y + 1, "onset", -1, ctx->theme->reference,
                        CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    }
}

/* The sweep restarts when the parameters change or sigma moved far
 * (not during a ramp); then the pooled points done so far. */
static void ov_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct ov_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    if (!ev->attr_ready)
        return;
    if (!s->hs ? !s->failed || params_differ(&s->p, &ev->status.p)
               : params_differ(&s->p, &ev->status.p) || (!ev->status.ramp_active && recentre(s, ev->status.sigma)))
        start_job(ctx, s);
    if (!s->hs)
        return;
    s->npt = hopsweep_nsigma(s->hs);
    if (s->npt > OV_NSIGMA)
        s->npt = OV_NSIGMA;
    for (int j = 0; j < s->npt; j++)
        hopsweep_point(s->hs, j, &s->pt[j]);
    s->onset = hopsweep_onset(s->hs);
    s->runs_done = hopsweep_runs_done(s->hs);
    s->nruns = hopsweep_nruns(s->hs);
    s->running = job_running(hopsweep_lifecycle(s->hs));
}

/* Log ranges of the rates and of the residences over the points done. */
static void data_ranges(const struct ov_state *s, double *rmin, double *rmax, double *tmin,
                        double *tmax)
{
    const struct hopsweep_point *pt = s->pt;
    *rmin = *tmin = (double)INFINITY;
    *rmax = *tmax = -(double)INFINITY;
    for (int j = 0; j < s->npt; j++) {
        if (pt[j].seeds_done == 0)
            continue;
        double rate = pt[j].st.hops > 0 ? pt[j].st.hop_rate : pt[j].st.hop_rate_upper95;
        if (rate > 0) {
            *rmin = fmin(*rmin, log10(rate));
            *rmax = fmax(*rmax, log10(rate));
        }
        for (int a = 0; a < pt[j].st.nattr && a < 2; a++)
            if (pt[j].st.residence_mean[a] > 0) {
                *tmin = fmin(*tmin, log10(pt[j].st.residence_mean[a]));
                *tmax = fmax(*tmax, log10(pt[j].st.residence_mean[a]));
            }
    }
}

static void ov_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct ov_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    canvas_clear_rect(c, &r);
    if (!ev->attr_ready) {
        canvas_text(c, r.x + 1, r.y, "finding the attractors of these parameters ...", r.w - 1,
                    ctx->theme->dim, CANVAS_COLOR_DEFAULT, 0);
        return;
    }
    if (!s->hs)
        return;
    const struct hopsweep_point *pt = s->pt;
    int npt = s->npt;
    double rmin, rmax, tmin, tmax;
    data_ranges(s, &rmin, &rmax, &tmin, &tmax);
    double onset = s->onset;
    double x0 = log10(s->sigma[0]), x1 = log10(s->sigma[npt - 1]);
    double pad = 0.04 * (x1 - x0);
    x0 -= pad;
    x1 += pad;
    /* text rows: progress, sentence */
    int done = s->runs_done, nruns = s->nruns;
    char t[256];
    if (s->running) {
        double el = jobs_now() - s->started;
        double left = done > 0 ? el * (nruns - done) / done : 0;
        snprintf(ctx->note, sizeof ctx->note, "runs %d/%d, %.1f s left", done, nruns, left);
    } else {
        snprintf(ctx->note, sizeof ctx->note, "%d runs: %d seeds x %d impacts", nruns, OV_SEEDS,
                 OV_IMPACTS);
    }
    sentence(ctx, s, pt, npt, onset, t, sizeof t);
    int yb = r.y + r.h - 1;
    if (r.h >= 3)
        canvas_text(c, r.x + 1, yb, t, r.w - 1, ctx->theme->fg, CANVAS_COLOR_DEFAULT,
                    CANVAS_ATTR_BOLD);
    int ph = r.h - 1;
    if (ph < 4)
        return;
    struct canvas_rect top = {r.x, r.y, r.w, ph / 2};
    struct canvas_rect bot = {r.x, r.y + ph / 2, r.w, ph - ph / 2};
    if (!isfinite(rmin)) {
        rmin = -6;
        rmax = -3;
    }
    if (rmax - rmin < 1) {
        rmin -= 0.5;
        rmax += 0.5;
    }
    /* log axes labelled with the values of sigma, rate, residence */
    const char *xt = ui_txt(ctx, "σ (log scale)", "sigma (log scale)");
    const unsigned loglog = CANVAS_SCALE_LOG_X | CANVAS_SCALE_LOG_Y;
    struct canvas_axes ax;
    ui_axes_scaled(ctx, c, top, x0, x1, rmin - 0.1, rmax + 0.1, xt, "hop rate per impact",
                   loglog, &ax);
    struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    double px = (double)NAN, py = (double)NAN;
    for (int j = 0; j < npt; j++) {
        if (pt[j].seeds_done == 0)
            continue;
        double x = log10(s->sigma[j]);
        if (pt[j].st.hops > 0) {
            double y = log10(pt[j].st.hop_rate);
            if (isfinite(py))
                canvas_plot_line(p, px, py, x, y, ctx->theme->reference);
            canvas_plot_point(p, x, y, ctx->theme->reference);
            px = x;
            py = y;
        } else {
            /* no hop: the 95% upper bound, dim, as a short down stroke */
            double y = log10(pt[j].st.hop_rate_upper95);
            canvas_plot_line(p, x, y, x, y - 0.15 * (rmax - rmin + 0.2), ctx->theme->dim);
        }
    }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    marks(ctx, c, &ax.map, onset, 1);
    /* lower: mean residence of A and B */
    if (!isfinite(tmin)) {
        tmin = 1;
        tmax = 4;
    }
    if (tmax - tmin < 1) {
        tmin -= 0.5;
        tmax += 0.5;
    }
    ui_axes_scaled(ctx, c, bot, x0, x1, tmin - 0.1, tmax + 0.1, xt,
                   "mean residence (impacts)", loglog, &ax);
    p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    const struct attr_set *set = hopsweep_attrs(s->hs);
    for (int a = 0; a < set->n && a < 2; a++) {
        int col = ui_label_color(ctx->theme, a, set->chaotic_index);
        px = py = (double)NAN;
        for (int j = 0; j < npt; j++) {
            if (pt[j].seeds_done == 0 || !(pt[j].st.residence_mean[a] > 0))
                continue;
            double x = log10(s->sigma[j]), y = log10(pt[j].st.residence_mean[a]);
            if (isfinite(py))
                canvas_plot_line(p, px, py, x, y, col);
            canvas_plot_point(p, x, y, col);
            px = x;
            py = y;
        }
    }
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    marks(ctx, c, &ax.map, onset, 0);
    ctx->legend = 1;
}

static void ov_finish(struct view_ctx *ctx)
{
    struct ov_state *s = ctx->state;
    if (!s->hs && ctx->ev->attr_ready)
        start_job(ctx, s);
    if (s->hs)
        job_wait(hopsweep_lifecycle(s->hs));
}

static const char *const ov_help[] = {
    "          sweep: sigma/4 .. 4 sigma (0.003 .. 0.04 at sigma 0), 4 seeds x 50000 impacts",
    NULL,
};

const struct ui_view_def ui_view_onset = {
    .name = "onset",
    .title = "hop onset: hop rate and residence vs σ",
    .title_ascii = "hop onset: hop rate and residence vs sigma",
    .key = '9',
    .help = ov_help,
    .create = ov_create,
    .destroy = ov_destroy,
    .update = ov_update,
    .draw = ov_draw,
    .busy = ov_busy,
    .finish = ov_finish,
    .dashboard = 0,
};
