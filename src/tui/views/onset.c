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
 * sigma of the range whose runs saw a hop (solid).  Brute-force points
 * carry 95% error bars (Poisson: hop_poisson_upper95(h) / N above, (h -
 * 1.96 sqrt h) / N below); a sigma value without a hop shows its upper
 * bound 3/N as a dim down stroke.
 *
 * THE SAFE LIMIT AND THE RARE-EVENT CURVE.  A second background job
 * computes, for the pair X -> Y out of the engine's current attractor (A
 * when it is on none), what `rattle safe --grid 8192` computes for it
 * (safe.h, with the attractors of attr_find's default config as the CLI
 * finds them; grid OV_SAFE_GRID, time limit OV_SAFE_TIME, far above the ~6
 * CPU-seconds the grid needs, so the bracket is the grid's, not the
 * clock's), then AMS escape rates (rare.h, rattle hop
 * --rare's settings: default config, seed 1, tol 0.1, confirm 10): first at
 * the current sigma, then at OV_NRARE sigma values from the top of the
 * brute-force range down to sigma_hop (>= sigma*).  The plot shows the
 * sigma_safe..sigma_hop band shaded, the rate curve with its 95% intervals
 * over the brute-force points, and under it the sentence "hopping
 * impossible below sigma = sigma_safe (certified); one hop per 10^k
 * impacts at sigma = <current>" (10^k = 1 / AMS rate at the current sigma).
 * The job waits between its steps while the explorer is paused.  The
 * bracket depends on alpha, beta, gamma, r and the pair only: when sigma
 * moves to a new range the new job takes the finished bracket over and
 * computes only its AMS points.
 *
 * THE WITNESS.  `w` sends the job's witness (the real noise sequence that
 * takes the orbit from X's cycle into Y's basin, |u| <= sigma_hop) to the
 * engine as a scripted noise sequence (engine_script): the trajectory
 * jumps to the witness's start and flies its alpha_eff values, one new
 * epoch, then goes on at the engine's sigma; the time series and the basin
 * map show the cheapest way out of X.
 *
 * Both jobs run in the background on their own lifecycle (jobs.h), on the
 * view's threads (safe.h and rare.h: the results do not depend on the
 * count), and only for a view on screen: ov_update starts them (a view
 * never drawn has none; ov_finish, for snapshots, only waits for what
 * update started), takes what is done so far, and ov_draw draws it;
 * ov_hide, when the view leaves the screen, cancels what still runs (the
 * sweep at once, the safe + rare job within its cancel checks: a layer of
 * the safe search, an AMS iteration), keeping the bracket and the AMS
 * points done, and the next update starts the sweep again and runs the
 * safe + rare job on from where it stopped.  Cost of the whole, at the paper's
 * parameters and sigma 0.01: the sweep 2e6 impacts (~0.3 CPU-s), the
 * bracket ~6 CPU-s, the AMS points ~8 CPU-s, nearly all in the two lowest
 * (sigma ~0.0033, where phase 2 grows to 1600 particles, and sigma_hop,
 * where every replica dies out). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stdatomic.h>
#include <time.h>

#include "hop.h"
#include "hopsweep.h"
#include "jobs.h"
#include "onset_test_hook.h"
#include "rare.h"
#include "safe.h"
#include "tui_view.h"
#include "xalloc.h"

#define OV_NSIGMA 10
#define OV_SEEDS 4
#define OV_IMPACTS 50000
#define OV_LO 0.003
#define OV_HI 0.04
#define OV_RECENTRE 0.25 /* relative change of sigma that recentres the range */
#define OV_SAFE_GRID 8192 /* finest grid of the safe job (rattle safe --grid 8192) */
#define OV_SAFE_TIME 120.0 /* its time limit (s): far above the grid's ~6 CPU-s */
#define OV_NRARE 6      /* AMS points from the top of the range down to sigma_hop */
#define OV_HOLD_NS 100000000L /* the paused job looks at its hold flag every 0.1 s */
#define OV_RARE_SEED 1  /* rattle hop's default --seed */

/* The safe + rare job: inputs set before it starts, results published by
 * the atomics (safe_done, then rare_done points). */
struct ov_wit {
    struct model_params p;
    struct attr_set set;      /* attr_find, default config (as the CLI) */
    int set_ok;
    char from[8];             /* the engine's current attractor's label */
    int x, y;                 /* indices in set (valid once safe_done) */
    double sigma_now, hi;     /* first AMS point (0: none), top of the range */
    int grid, nrange;         /* safe grid, AMS points over the range (ov_state's) */
    atomic_int cancel, hold;
    struct job *job;
    /* results */
    struct safe_result safe;
    int safe_ok;
    atomic_int safe_done;
    int nr;                   /* AMS points planned (valid once safe_done) */
    double rs[OV_NRARE + 1], rate[OV_NRARE + 1], lo[OV_NRARE + 1], up[OV_NRARE + 1];
    atomic_int rare_done;
    atomic_int complete;      /* every step done */
};

struct ov_state {
    struct ov_wit *w, *old;  /* the safe + rare job; a cancelled one finishing */
    struct hopsweep *hs;
    int made;                /* a range was made (p, centre, sigma[] valid) */
    int started_jobs;        /* sweeps and safe + rare jobs started (tests) */
    int safe_grid, nrange;   /* OV_SAFE_GRID, OV_NRARE (smaller: ui_onset_test_sizes) */
    int impacts;             /* per sweep run: OV_IMPACTS (fewer: ui_onset_test_sizes) */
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
    /* this frame, from the safe + rare job */
    int safe_done, nrare;
    double sigma_safe, sigma_hop, rate_now;
    char pair[24];
};

static void *ov_create(void)
{
    struct ov_state *s = xcalloc(1, sizeof *s);
    s->safe_grid = OV_SAFE_GRID;
    s->nrange = OV_NRARE;
    s->impacts = OV_IMPACTS;
    return s;
}

void ui_onset_test_sizes(void *state, int grid, int nrare, int impacts)
{
    struct ov_state *s = state;
    if (grid >= 64 && grid <= OV_SAFE_GRID)
        s->safe_grid = grid;
    if (nrare >= 0 && nrare <= OV_NRARE)
        s->nrange = nrare;
    if (impacts >= 1000 && impacts <= OV_IMPACTS)
        s->impacts = impacts;
}

static void drop_job(struct ov_state *s)
{
    hopsweep_destroy(s->hs); /* cancels and joins a background run */
    s->hs = NULL;
}

/* ---- the safe + rare job ---- */

/* Waits while the explorer is paused (hold), unless cancelled. */
static void wit_wait_hold(struct ov_wit *w)
{
    struct timespec ts = {0, OV_HOLD_NS};
    while (atomic_load(&w->hold) && !atomic_load(&w->cancel))
        nanosleep(&ts, 0);
}

/* The AMS sigma values: the current sigma, then nrange (OV_NRARE) from
 * the top of the range down to sigma_hop (one: sigma_hop). */
static void plan_rare(struct ov_wit *w)
{
    int n = 0;
    if (w->safe_ok) {
        if (w->sigma_now > 0)
            w->rs[n++] = w->sigma_now;
        double lo = isfinite(w->safe.sigma_hop) ? w->safe.sigma_hop : OV_LO;
        double hi = w->hi > 1.5 * lo ? w->hi : 4 * lo;
        for (int k = 0; k < w->nrange; k++) /* cheap ones first */
            w->rs[n++] = hi * pow(lo / hi, w->nrange > 1 ? (double)k / (w->nrange - 1) : 1);
    }
    w->nr = n;
}

/* The safe phase: the attractors, the pair, the bracket, the AMS sigma
 * values.  0 when done (safe_done set), -1 when cancelled (nothing kept:
 * a later run does it again). */
static int wit_safe(struct ov_wit *w, int threads)
{
    wit_wait_hold(w);
    struct attr_config ac = attr_default_config();
    w->set_ok = attr_find(&w->p, &ac, &w->set) == 0;
    w->x = w->set_ok ? attr_by_label(&w->set, w->from) : -1;
    if (w->x < 0 && w->set_ok)
        w->x = attr_by_label(&w->set, "A");
    w->y = -1;
    for (int k = 1; w->x >= 0 && k < w->set.n && w->y < 0; k++) {
        int y = (w->x + k) % w->set.n;
        if (w->set.a[y].kind == ATTR_PERIODIC)
            w->y = y;
    }
    w->safe_ok = 0;
    if (w->y >= 0 && w->set.a[w->x].kind == ATTR_PERIODIC && !atomic_load(&w->cancel)) {
        wit_wait_hold(w);
        struct safe_config cfg = safe_default_config();
        cfg.grid = w->grid;
        if (cfg.grid_start > cfg.grid)
            cfg.grid_start = cfg.grid;
        cfg.threads = threads;
        cfg.time_limit = OV_SAFE_TIME;
        w->safe_ok = safe_run(&w->p, &w->set, w->x, w->y, &cfg, 0, &w->cancel, &w->safe) == 0;
    }
    if (atomic_load(&w->cancel)) { /* a cut bracket is not the grid's: again later */
        safe_result_free(&w->safe);
        memset(&w->safe, 0, sizeof w->safe);
        return -1;
    }
    plan_rare(w);
    atomic_store(&w->safe_done, 1);
    return 0;
}

/* The job: the safe phase unless done, then the AMS points not done yet,
 * so a run cancelled by a hide goes on where it stopped when run again (a
 * cancelled AMS point is done again whole). */
static int wit_work(struct job *job, void *arg, int threads)
{
    (void)job;
    struct ov_wit *w = arg;
    if (!atomic_load(&w->safe_done) && wit_safe(w, threads) != 0)
        return -1;
    for (int j = atomic_load(&w->rare_done); j < w->nr; j++) {
        wit_wait_hold(w);
        if (atomic_load(&w->cancel))
            return -1;
        struct rare_gear g = {w->p, w->rs[j], &w->set.a[w->x].cyc, &w->set.a[w->y].cyc,
                              HOP_DEFAULT_TOL, HOP_DEFAULT_CONFIRM};
        struct rare_gear_state st;
        struct rare_system sys;
        rare_gear_system(&g, &st, &sys);
        struct rare_config cfg = rare_default_config();
        cfg.seed = OV_RARE_SEED;
        cfg.threads = threads;
        cfg.cancel = &w->cancel;
        struct rare_result r;
        int rc = rare_estimate(&sys, &cfg, &r);
        if (atomic_load(&w->cancel))
            return -1;
        if (rc == 0) {
            w->rate[j] = r.rate;
            w->lo[j] = r.rate_lo;
            w->up[j] = r.rate_hi;
        } else {
            w->rate[j] = w->lo[j] = w->up[j] = (double)NAN;
        }
        atomic_store(&w->rare_done, j + 1);
    }
    atomic_store(&w->complete, 1);
    return 0;
}

static void wit_free(struct ov_wit *w)
{
    if (!w)
        return;
    atomic_store(&w->cancel, 1);
    job_free(w->job); /* joins */
    safe_result_free(&w->safe);
    free(w);
}

/* Cancels the running job without waiting for it: it is freed once it has
 * returned (an AMS point cannot be interrupted), so the UI never blocks. */
static void wit_drop(struct ov_state *s)
{
    if (!s->w)
        return;
    atomic_store(&s->w->cancel, 1);
    if (s->old)
        wit_free(s->old); /* a second drop while the first still runs: join it */
    s->old = s->w;
    s->w = 0;
}

static int params_differ(const struct model_params *a, const struct model_params *b)
{
    return a->alpha != b->alpha || a->beta != b->beta || a->gamma != b->gamma || a->r != b->r;
}

/* The bracket depends on alpha, beta, gamma, r and the pair, not on sigma:
 * a new job for another sigma range takes the finished bracket of the job
 * it replaces (its attractors, pair and safe result move over; that job's
 * AMS phase, which may still be running, reads none of them), and only its
 * AMS points are new. */
static int take_bracket(struct ov_wit *w, struct ov_wit *prev)
{
    if (!prev || !atomic_load(&prev->safe_done) || !prev->safe_ok ||
        params_differ(&prev->p, &w->p) || strcmp(prev->from, w->from) != 0)
        return 0;
    w->set = prev->set;
    w->set_ok = prev->set_ok;
    w->x = prev->x;
    w->y = prev->y;
    w->safe = prev->safe;
    w->safe_ok = 1;
    memset(&prev->safe, 0, sizeof prev->safe);
    prev->safe_ok = 0;
    plan_rare(w);
    return 1;
}

static void wit_start(struct view_ctx *ctx, struct ov_state *s)
{
    const struct engine_view *ev = ctx->ev;
    struct ov_wit *w = xcalloc(1, sizeof *w);
    w->p = ev->status.p;
    int cur = ev->status.current_label;
    snprintf(w->from, sizeof w->from, "%s",
             cur >= 0 && cur < ev->attrs.n && ev->attrs.a[cur].kind == ATTR_PERIODIC
                 ? ev->attrs.a[cur].label : "A");
    w->sigma_now = ev->status.sigma;
    w->hi = s->sigma[OV_NSIGMA - 1];
    w->grid = s->safe_grid;
    w->nrange = s->nrange;
    int reused = take_bracket(w, s->w ? s->w : s->old);
    wit_drop(s);
    atomic_init(&w->cancel, 0);
    atomic_init(&w->hold, ev->status.paused);
    atomic_init(&w->safe_done, reused);
    atomic_init(&w->rare_done, 0);
    atomic_init(&w->complete, 0);
    w->job = job_new(wit_work, w, 1);
    s->w = w;
    s->started_jobs++;
    if (job_start(w->job, ctx->threads, NULL) != 0)
        job_run(w->job, ctx->threads, NULL, NULL); /* no thread: here (blocks) */
}

/* Runs again the job a hide cancelled (once that run has returned): it
 * goes on where it stopped. */
static void wit_resume(struct view_ctx *ctx, struct ov_state *s)
{
    struct ov_wit *w = s->w;
    if (!atomic_load(&w->cancel) || atomic_load(&w->complete) || !job_finished(w->job))
        return;
    atomic_store(&w->cancel, 0);
    atomic_store(&w->hold, ctx->ev->status.paused);
    s->started_jobs++;
    if (job_start(w->job, ctx->threads, NULL) != 0)
        job_run(w->job, ctx->threads, NULL, NULL); /* no thread: here (blocks) */
}

static void ov_destroy(void *p)
{
    struct ov_state *s = p;
    if (!s)
        return;
    drop_job(s);
    wit_free(s->w);
    wit_free(s->old);
    free(s);
}

static int ov_busy(void *p)
{
    struct ov_state *s = p;
    return (s->hs && job_running(hopsweep_lifecycle(s->hs))) ||
           (s->w && job_running(s->w->job) && !atomic_load(&s->w->hold));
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
    cfg.impacts = s->impacts;
    cfg.lyapunov = 0;
    cfg.threads = ctx->threads;
    cfg.start = attr_by_label(&ev->attrs, "A") >= 0 ? "A" : NULL;
    if (ev->status.label_tol > 0)
        cfg.rule.tol = ev->status.label_tol;
    char err[200];
    s->p = ev->status.p;
    s->centre = c;
    s->made = 1;
    s->hs = hopsweep_create(&cfg, &ev->attrs, err, sizeof err);
    if (!s->hs) {
        if (!s->failed)
            ui_state_message(ctx->st, 1, "onset: %s", err);
        s->failed = 1;
        return;
    }
    s->failed = 0;
    s->started_jobs++;
    s->started = jobs_now();
    if (job_start(hopsweep_lifecycle(s->hs), ctx->threads, NULL) != 0)
        hopsweep_run(s->hs, NULL, NULL); /* no thread: here (blocks) */
}

static int recentre(const struct ov_state *s, double sigma)
{
    if (!(s->centre > 0) || !(sigma > 0))
        return (s->centre > 0) != (sigma > 0);
    return fabs(sigma / s->centre - 1) > OV_RECENTRE;
}

/* The brute-force sentence (as `rattle hop` prints it), shown until the
 * safe job has its bracket and first rate. */
static void sentence_brute(const struct view_ctx *ctx, const struct ov_state *s,
                           const struct hopsweep_point *pt, int npt, double onset, char *out,
                           size_t cap)
{
    const char *sg = ui_txt(ctx, "σ", "sigma");
    uint64_t total = (uint64_t)OV_SEEDS * (uint64_t)s->impacts;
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

/* The safe-limit sentence: "hopping impossible below sigma = S
 * (certified); one hop per 10^k impacts at sigma = s" (10^k = 1 / the AMS
 * rate at s, the first AMS point). */
static void sentence(const struct view_ctx *ctx, const struct ov_state *s,
                     const struct hopsweep_point *pt, int npt, double onset, char *out,
                     size_t cap)
{
    const char *sg = ui_txt(ctx, "σ", "sigma");
    if (!s->safe_done) {
        sentence_brute(ctx, s, pt, npt, onset, out, cap);
        return;
    }
    const struct ov_wit *w = s->w;
    char a[100], b[100];
    if (s->sigma_safe > 0)
        snprintf(a, sizeof a, "%s: hopping impossible below %s = %.3g (certified)", s->pair, sg,
                 s->sigma_safe);
    else
        snprintf(a, sizeof a, "%s: no certificate closed (hopping possible above %s = %.3g)",
                 s->pair, sg, s->sigma_hop);
    if (s->nrare == 0 && w->nr > 0)
        snprintf(b, sizeof b, "rate at %s = %.3g: computing", sg, w->rs[0]);
    else if (w->nr == 0)
        snprintf(b, sizeof b, "no rate");
    else if (s->rate_now > 0)
        snprintf(b, sizeof b, "one hop per 10^%.1f impacts at %s = %.3g", -log10(s->rate_now), sg,
                 w->rs[0]);
    else
        snprintf(b, sizeof b, "no hop seen by the rare-event estimator at %s = %.3g", sg,
                 w->rs[0]);
    snprintf(out, cap, "%s; %s", a, b);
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
    int moved = !s->made || params_differ(&s->p, &ev->status.p) ||
                (!ev->status.ramp_active && recentre(s, ev->status.sigma));
    if (moved) { /* a new range: both jobs anew */
        start_job(ctx, s);
        wit_drop(s);
        if (s->hs)
            wit_start(ctx, s);
    } else { /* the same range: what a hide cancelled, again */
        if (!s->hs && !s->failed)
            start_job(ctx, s);
        if (s->hs && !s->w)
            wit_start(ctx, s);
        else if (s->w)
            wit_resume(ctx, s);
    }
    if (s->old && job_finished(s->old->job)) {
        wit_free(s->old);
        s->old = 0;
    }
    s->safe_done = 0;
    s->nrare = 0;
    if (s->w) {
        struct ov_wit *w = s->w;
        atomic_store(&w->hold, ev->status.paused);
        if (s->old)
            atomic_store(&s->old->hold, 0); /* let a cancelled one end */
        s->safe_done = atomic_load(&w->safe_done) && w->safe_ok;
        if (s->safe_done) {
            s->nrare = atomic_load(&w->rare_done);
            s->sigma_safe = w->safe.sigma_safe;
            s->sigma_hop = w->safe.sigma_hop;
            s->rate_now = s->nrare > 0 ? w->rate[0] : (double)NAN;
            snprintf(s->pair, sizeof s->pair, "%s -> %s", w->set.a[w->x].label,
                     w->set.a[w->y].label);
        }
    }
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
    for (int j = 0; s->safe_done && j < s->nrare; j++)
        if (s->w->rate[j] > 0) {
            *rmin = fmin(*rmin, log10(s->w->rate[j]));
            *rmax = fmax(*rmax, log10(s->w->rate[j]));
        }
}

/* The sigma_safe..sigma_hop band over the plot area of m: shaded cells
 * (drawn before the curves, which draw over it). */
static void band(struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                 double lo, double hi)
{
    int xa, xb, cy;
    double l = log10(lo > 0 ? lo : pow(10, m->x0)), h = log10(hi);
    if (l < m->x0)
        l = m->x0;
    if (h > m->x1)
        h = m->x1;
    if (!(l <= h) || !canvas_map_cell(m, l, m->y0, &xa, &cy) || !canvas_map_cell(m, h, m->y0, &xb, &cy))
        return;
    uint32_t g = ctx->mode == CANVAS_ASCII ? ':' : 0x2591; /* light shade */
    for (int y = m->area.y; y < m->area.y + m->area.h; y++)
        for (int x = xa; x <= xb; x++)
            canvas_set_cell(c, x, y, g, ctx->theme->dim, CANVAS_COLOR_DEFAULT, 0);
}

/* The rare-event curve (log rate against log sigma) with its 95%
 * intervals as vertical bars, in the epoch colour. */
static void rare_curve(const struct view_ctx *ctx, struct canvas_plot *p, const struct ov_state *s,
                       double ybot)
{
    const struct ov_wit *w = s->w;
    int col = ctx->theme->series[0];
    double px = (double)NAN, py = (double)NAN;
    /* rs[1..] run from high sigma down; rs[0] may be the current sigma */
    int order[OV_NRARE + 1], n = 0;
    for (int j = 0; j < s->nrare; j++)
        order[n++] = j;
    for (int a = 1; a < n; a++) /* by sigma, insertion sort */
        for (int b = a; b > 0 && w->rs[order[b]] < w->rs[order[b - 1]]; b--) {
            int t = order[b];
            order[b] = order[b - 1];
            order[b - 1] = t;
        }
    for (int k = 0; k < n; k++) {
        int j = order[k];
        if (!(w->rate[j] > 0))
            continue;
        double x = log10(w->rs[j]), y = log10(w->rate[j]);
        double ylo = w->lo[j] > 0 ? log10(w->lo[j]) : ybot, yhi = log10(w->up[j]);
        if (isfinite(yhi))
            canvas_plot_line(p, x, ylo, x, yhi, col);
        if (isfinite(py))
            canvas_plot_line(p, px, py, x, y, col);
        canvas_plot_point(p, x, y, col);
        px = x;
        py = y;
    }
}

/* The sigma axis (log10): the sweep's range, from below sigma_safe (or
 * sigma_hop) once the safe job is done, padded by 4% each side. */
static void sigma_axis(const struct ov_state *s, double *x0_out, double *x1_out)
{
    double x0 = log10(s->sigma[0]), x1 = log10(s->sigma[s->npt - 1]);
    if (s->safe_done) { /* the whole range: from below sigma_safe (or sigma_hop) */
        double l = s->sigma_safe > 0 ? s->sigma_safe : s->sigma_hop;
        if (isfinite(l) && l > 0 && log10(l / 1.5) < x0)
            x0 = log10(l / 1.5);
    }
    double pad = 0.04 * (x1 - x0);
    x0 -= pad;
    x1 += pad;
    *x0_out = x0;
    *x1_out = x1;
}

/* The note: the sweep's progress and time left while it runs, its size
 * once done. */
static void progress_note(struct view_ctx *ctx, const struct ov_state *s)
{
    int done = s->runs_done, nruns = s->nruns;
    if (s->running) {
        double el = jobs_now() - s->started;
        double left = done > 0 ? el * (nruns - done) / done : 0;
        snprintf(ctx->note, sizeof ctx->note, "runs %d/%d, %.1f s left", done, nruns, left);
    } else {
        snprintf(ctx->note, sizeof ctx->note, "%d runs: %d seeds x %d impacts", nruns, OV_SEEDS,
                 s->impacts);
    }
}

/* A log range for an axis: [dlo, dhi] when no data gave one, widened to
 * at least one decade. */
static void log_range(double *lo, double *hi, double dlo, double dhi)
{
    if (!isfinite(*lo)) {
        *lo = dlo;
        *hi = dhi;
    }
    if (*hi - *lo < 1) {
        *lo -= 0.5;
        *hi += 0.5;
    }
}

/* The sweep's hop rates: points joined by lines with 95% Poisson bars; a
 * point without a hop as its 95% upper bound, a short dim down stroke. */
static void sweep_rates(const struct view_ctx *ctx, struct canvas_plot *p,
                        const struct ov_state *s, double rmin, double rmax)
{
    const struct hopsweep_point *pt = s->pt;
    double px = (double)NAN, py = (double)NAN;
    for (int j = 0; j < s->npt; j++) {
        if (pt[j].seeds_done == 0)
            continue;
        double x = log10(s->sigma[j]);
        if (pt[j].st.hops > 0) {
            double y = log10(pt[j].st.hop_rate);
            /* 95% Poisson bar */
            double h = (double)pt[j].st.hops, N = (double)pt[j].st.impacts;
            double lo = h - 1.96 * sqrt(h), up = hop_poisson_upper95(pt[j].st.hops);
            if (N > 0)
                canvas_plot_line(p, x, lo > 0 ? log10(lo / N) : rmin - 0.1, x, log10(up / N),
                                 ctx->theme->reference);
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
}

/* The mean residences of the first two attractors, one curve each in the
 * attractor's colour. */
static void residence_curves(const struct view_ctx *ctx, struct canvas_plot *p,
                             const struct ov_state *s)
{
    const struct hopsweep_point *pt = s->pt;
    const struct attr_set *set = hopsweep_attrs(s->hs);
    for (int a = 0; a < set->n && a < 2; a++) {
        int col = ui_label_color(ctx->theme, a, set->chaotic_index);
        double px = (double)NAN, py = (double)NAN;
        for (int j = 0; j < s->npt; j++) {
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
    double rmin, rmax, tmin, tmax;
    data_ranges(s, &rmin, &rmax, &tmin, &tmax);
    double onset = s->onset;
    double x0, x1;
    sigma_axis(s, &x0, &x1);
    /* text rows: progress, sentence */
    char t[256];
    progress_note(ctx, s);
    sentence(ctx, s, s->pt, s->npt, onset, t, sizeof t);
    int yb = r.y + r.h - 1;
    if (r.h >= 3)
        canvas_text(c, r.x + 1, yb, t, r.w - 1, ctx->theme->fg, CANVAS_COLOR_DEFAULT,
                    CANVAS_ATTR_BOLD);
    int ph = r.h - 1;
    if (ph < 4)
        return;
    struct canvas_rect top = {r.x, r.y, r.w, ph / 2};
    struct canvas_rect bot = {r.x, r.y + ph / 2, r.w, ph - ph / 2};
    log_range(&rmin, &rmax, -6, -3);
    /* log axes labelled with the values of sigma, rate, residence */
    const char *xt = ui_txt(ctx, "σ (log scale)", "sigma (log scale)");
    const unsigned loglog = CANVAS_SCALE_LOG_X | CANVAS_SCALE_LOG_Y;
    /* upper: hop rates, the sweep's and the rare-event curve, over the band */
    struct canvas_axes ax;
    ui_axes_scaled(ctx, c, top, x0, x1, rmin - 0.1, rmax + 0.1, xt, "hop rate per impact",
                   loglog, &ax);
    if (s->safe_done && isfinite(s->sigma_hop))
        band(ctx, c, &ax.map, s->sigma_safe, s->sigma_hop);
    struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    if (s->safe_done)
        rare_curve(ctx, p, s, rmin - 0.1);
    sweep_rates(ctx, p, s, rmin, rmax);
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    marks(ctx, c, &ax.map, onset, 1);
    /* lower: mean residence of A and B */
    log_range(&tmin, &tmax, 1, 4);
    ui_axes_scaled(ctx, c, bot, x0, x1, tmin - 0.1, tmax + 0.1, xt,
                   "mean residence (impacts)", loglog, &ax);
    p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
    residence_curves(ctx, p, s);
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    marks(ctx, c, &ax.map, onset, 0);
    ctx->legend = 1;
}

/* The jobs update started, to their end (a view never drawn has none:
 * a snapshot of another view pays nothing for this one). */
static void ov_finish(struct view_ctx *ctx)
{
    struct ov_state *s = ctx->state;
    if (s->hs)
        job_wait(hopsweep_lifecycle(s->hs));
    if (s->w) {
        atomic_store(&s->w->hold, 0); /* to the end, paused or not */
        job_wait(s->w->job);
    }
}

/* Off the screen: running jobs are cancelled, the sweep dropped (joined:
 * it stops at once), the safe + rare job only told to stop (the UI never
 * waits for it) and kept with what it has done; update starts the sweep
 * again once the view is back, and runs the other on from where it
 * stopped (the bracket, once done, is never computed twice). */
static void ov_hide(struct view_ctx *ctx)
{
    struct ov_state *s = ctx->state;
    if (s->hs && !job_finished(hopsweep_lifecycle(s->hs)))
        drop_job(s);
    if (s->w && !job_finished(s->w->job))
        atomic_store(&s->w->cancel, 1);
}

static int ov_jobs_started(const void *p)
{
    return ((const struct ov_state *)p)->started_jobs;
}

/* `w`: the witness of the safe job, as a scripted noise sequence. */
static enum ui_result ov_key(struct view_ctx *ctx, int key)
{
    if (key != 'w')
        return UI_PASS;
    struct ov_state *s = ctx->state;
    const struct ov_wit *w = s->w;
    if (!w || !atomic_load(&w->safe_done)) {
        ui_state_message(ctx->st, 0, "witness: the safe job is still running");
        return UI_REDRAW;
    }
    if (!w->safe_ok || w->safe.witness_n < 1 || params_differ(&w->p, &ctx->ev->status.p)) {
        ui_state_message(ctx->st, 1, "witness: none for these parameters");
        return UI_REDRAW;
    }
    ctx->st->script_start = w->safe.states[0];
    ctx->st->script = w->safe.alpha_flown;
    ctx->st->script_n = w->safe.witness_n;
    ui_state_message(ctx->st, 0, "witness %s: %d scripted impacts from %s's cycle, |u| <= %.3g; "
                     "then sigma %.3g", s->pair, w->safe.witness_n, w->set.a[w->x].label,
                     w->safe.sigma_hop, ctx->ev->status.sigma);
    return UI_REDRAW;
}

static const char *const ov_help[] = {
    "          sweep: sigma/4 .. 4 sigma (0.003 .. 0.04 at sigma 0), 4 seeds x 50000 impacts",
    "          band: sigma_safe..sigma_hop (rattle safe --grid 8192); curve: AMS rates",
    "w         replay the witness (the cheapest way out of the current attractor) in",
    "          the engine: its start, its alpha_eff values, then the current sigma",
    "          (:witness FILE: a rattle orbit CSV, e.g. D/witness-A-B.csv)",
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
    .handle_key = ov_key,
    .busy = ov_busy,
    .finish = ov_finish,
    .hide = ov_hide,
    .jobs_started = ov_jobs_started,
    .dashboard = 0,
};
