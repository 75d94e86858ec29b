/* bifurcation.c: the bifurcation diagram, tau mod 2 pi against alpha (the
 * paper's Fig. 2), computed by the bifurcation job (bifurcation.h) on
 * worker threads while the view draws what is done.
 *
 * The job is noiseless (sigma 0, as in Fig. 2) at the engine's beta,
 * gamma, r and the paper's initial condition, one column per braille
 * pixel column (at most BV_MAX_COLUMNS), filled coarse first.  It starts
 * when the view is first drawn, and again when beta, gamma or r change or
 * the pane grows a lot.  The current alpha is marked by a dashed line.
 * Periodic columns are coloured by attractor: a column whose period
 * (impacts q, forcing periods m, impacts on s = -1) matches one of the
 * current attractors takes its label colour (A, B, ...), other periodic
 * columns a colour per period; non-periodic columns are grey.
 *
 * Zoom: drag a box with the mouse, or `x` for a box moved with the arrows
 * and resized with + and -, Enter to zoom, Esc to cancel; the new alpha
 * range is recomputed at full resolution (the tau range only narrows the
 * picture, with more points per column as it narrows).  `u` goes back one
 * zoom, `H` to the full range.  A click sets alpha.
 *
 * BRANCHES (`b` on / off, on by default).  Over the diagram the continued
 * branches (contjob.h: pseudo-arclength continuation, cont.h) of the
 * periodic attractors of the engine's parameters, and of the orbits
 * continued from the cursor, across the view's alpha range: stable parts
 * solid, unstable parts dotted, events marked (a diamond on each impact of
 * the orbit there) and named (fold, PD, NS, graze, stick), with a legend.
 * With colour and braille they are braille lines (stable in the bright
 * foreground, unstable in magenta); without colour or in ASCII, cell
 * glyphs: filled for stable ('●', '@' in ASCII), open for unstable ('○',
 * 'o'), every other cell for unstable.  Only the orbit's branch and its
 * first period doubling are drawn (BV_SHOWN_SEGMENTS; the deeper doublings
 * crowd the cascade).  The continuation is one background job, started
 * when the view is shown and the attractors are known, restarted when
 * beta, gamma, r, the attractor set or the alpha range change (the
 * branches drawn stay until the new ones are done), cancelled when the
 * view leaves the screen (hide) and when it is destroyed.
 *
 * CURSOR.  A cursor (alpha, tau) follows the engine's alpha; while the view
 * has the focus the arrows move it by one braille pixel (instead of the
 * initial condition), a click puts it there (and sets alpha, as before).
 * Enter continues the orbit under the cursor: the periodic orbit of at most
 * CONTJOB_FIND_QMAX impacts at the cursor's alpha with an impact within
 * BV_FIND_DIST of its tau (seek.h: settled cycles and close returns of
 * trajectories from a lattice of initial conditions, then Newton; a stable
 * one first, then the least period) is continued both ways across the
 * range; the message says what was found (impacts, periods, stability,
 * multipliers, exponent) or why nothing was.
 *
 * bv_update starts and restarts the jobs, adds the columns done since the
 * last frame to the cached picture and takes the finished continuation;
 * bv_draw draws the picture, the branches, the alpha line, the cursor, the
 * box and the note, and changes nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bifurcation.h"
#include "contjob.h"
#include "jobs.h"
#include "tui_view.h"
#include "xalloc.h"

enum {
    BV_MAX_COLUMNS = 1000,      /* columns of a job at most ... */
    BV_MIN_COLUMNS = 20,        /* ... and at least (one per braille pixel column between) */
    BV_MAX_POINTS_MULT = 8,     /* a zoom in tau records up to 8 x BIF_POINTS per column */
    BV_RESTART_COLUMNS = 200,   /* columns of a zoom before any job ran */
    BV_MAX_USER = 8,            /* orbits continued from the cursor, kept */
    BV_LEGEND_MIN_W = 40,       /* the branch legend needs this plot area */
    BV_LEGEND_MIN_H = 10
};

#define BV_FIND_DIST 0.15       /* Enter: an impact within this of the cursor's tau
                                   (about 2 braille rows of a 30-row pane) */
#define BV_OWNER_USER 100       /* contjob owner tags: attractor index, or this + user k */
#define BV_OWNER_FIND (-1)
#define BV_SHOWN_SEGMENTS 2     /* branches drawn: the orbit's and its first doubling
                                   (the deeper doublings crowd the cascade) */
#define BV_DOT_PIXELS 3         /* unstable: a braille dot every 3 pixels */

/* The branch overlay: its job, what is drawn, the cursor's orbits. */
struct bv_overlay {
    int on;
    struct contjob *job;        /* running, or finished and not yet taken */
    struct contjob *shown;      /* the finished one drawn */
    int started;                /* a job was started for the values below */
    struct model_params p;      /* beta, gamma, r of that job ... */
    uint64_t attr_gen;          /* ... the attractor set ... */
    double lo, hi;              /* ... and the alpha range */
    int incomplete;             /* the last job was cancelled: run again when shown */
    int hidden;                 /* the view is off screen (hide, until the next update) */
    struct cont_orbit user[BV_MAX_USER];
    int nuser;
    int find_pending;           /* Enter was pressed: find at (find_alpha, find_tau) */
    double find_alpha, find_tau;
    int find_in_job;            /* the running job carries the find */
};

struct bv_state {
    struct bif *job;
    struct ui_zoom zoom;        /* alpha (x) and tau mod 2 pi (y) */
    int restart;                /* the zoom changed: a new job at the next update */
    /* cached picture of the done columns */
    struct canvas_plot *plot;
    struct canvas_map plot_map;
    unsigned char *added;       /* per column: already in the plot */
    int ncols;
    uint64_t attr_gen;
    double started;
    struct canvas_axes ax;      /* this frame's axes (laid out by update) */
    struct bv_overlay ov;
    double ca, ct;              /* the cursor: alpha, tau */
    double seen_alpha;          /* the engine's alpha the cursor last followed */
    /* the job's progress as update sampled it (draw shows this frame's
     * sample, not the live job: two draws of one frame are the same) */
    int running;
    uint64_t done;
    int total;
    double left;                /* seconds, estimated */
};

static void *bv_create(void)
{
    struct bv_state *s = xcalloc(1, sizeof *s);
    ui_zoom_init(&s->zoom, (struct ui_box){BIF_ALPHA_LO, BIF_ALPHA_HI, 0, MODEL_TWO_PI});
    s->ov.on = 1;
    s->seen_alpha = (double)NAN;
    s->ct = 0.5 * MODEL_TWO_PI;
    return s;
}

static void drop_plot(struct bv_state *s)
{
    canvas_plot_free(s->plot);
    s->plot = NULL;
    free(s->added);
    s->added = NULL;
}

static void drop_job(struct bv_state *s)
{
    if (s->job) {
        bif_free(s->job); /* cancels and joins */
        s->job = NULL;
    }
    drop_plot(s);
}

static void bv_destroy(void *p)
{
    struct bv_state *s = p;
    if (!s)
        return;
    drop_job(s);
    contjob_free(s->ov.job); /* cancels and joins */
    contjob_free(s->ov.shown);
    free(s);
}

static int bv_busy(void *p)
{
    struct bv_state *s = p;
    /* a finished continuation is taken by the next update: busy until then,
     * unless the view is off screen (no update comes) */
    int ov = s->ov.job && (job_running(contjob_lifecycle(s->ov.job)) || !s->ov.hidden);
    return (s->job && job_running(bif_lifecycle(s->job))) || ov;
}

static void start_job(struct view_ctx *ctx, struct bv_state *s, int columns)
{
    drop_job(s);
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    struct bif_config c;
    bif_default_config(&c);
    c.p = ctx->ev->status.p;
    c.sigma = 0;
    c.alpha_lo = b->x0;
    c.alpha_hi = b->x1;
    c.columns = columns;
    double zoom = MODEL_TWO_PI / (b->y1 - b->y0);
    int mult = zoom > BV_MAX_POINTS_MULT ? BV_MAX_POINTS_MULT : (int)ceil(zoom);
    c.points = BIF_POINTS * (mult < 1 ? 1 : mult);
    const char *err = 0;
    s->job = bif_create(&c, &err);
    if (!s->job) {
        ui_state_message(ctx->st, 1, "bifurcation: %s", err ? err : "cannot start");
        return;
    }
    s->ncols = columns;
    s->started = jobs_now();
    if (job_start(bif_lifecycle(s->job), ctx->threads, NULL) != 0) {
        /* no thread: run here (blocks; only when threads are unavailable) */
        bif_run(s->job, 1, NULL, NULL);
    }
}

static int params_differ(const struct bif_config *c, const struct model_params *p)
{
    return c->p.beta != p->beta || c->p.gamma != p->gamma || c->p.r != p->r;
}

static int column_color(const struct view_ctx *ctx, const struct bif_column *col)
{
    const struct ui_theme *t = ctx->theme;
    if (col->q <= 0)
        return t->none;
    const struct engine_view *ev = ctx->ev;
    if (ev->attr_ready)
        for (int k = 0; k < ev->attrs.n; k++) {
            const struct attractor *a = &ev->attrs.a[k];
            if (a->kind == ATTR_PERIODIC && a->cyc.q == col->q && a->cyc.m == col->m &&
                attr_lower_wall_count(&a->cyc) == col->lower)
                return ui_label_color(t, k, ev->attrs.chaotic_index);
        }
    return t->label[2 + (col->q * 7 + col->lower) % (UI_N_LABEL_COLORS - 2)];
}

static int same_map(const struct canvas_map *a, const struct canvas_map *b)
{
    return a->area.x == b->area.x && a->area.y == b->area.y && a->area.w == b->area.w &&
           a->area.h == b->area.h && a->x0 == b->x0 && a->x1 == b->x1 && a->y0 == b->y0 &&
           a->y1 == b->y1;
}

/* The job: started on the first frame, restarted when beta, gamma or r
 * change, the zoom changed, or the pane grew a lot since it finished. */
static void sync_job(struct view_ctx *ctx, struct bv_state *s, int want_cols)
{
    const struct engine_view *ev = ctx->ev;
    if (s->restart) {
        s->restart = 0;
        start_job(ctx, s, s->ncols > 0 ? s->ncols : BV_RESTART_COLUMNS);
    }
    if (!s->job || params_differ(bif_config_of(s->job), &ev->status.p) ||
        (!job_running(bif_lifecycle(s->job)) && want_cols > s->ncols * 3 / 2))
        start_job(ctx, s, want_cols);
}

/* Adds the columns done since the last frame to the cached picture, which
 * is rebuilt when the map or the labels change. */
static void add_columns(struct view_ctx *ctx, struct bv_state *s, const struct canvas_map *m)
{
    const struct engine_view *ev = ctx->ev;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    if (!s->plot || !same_map(&s->plot_map, m) || s->attr_gen != ev->attr_generation) {
        drop_plot(s);
        s->plot = canvas_plot_create(m, CANVAS_PLOT_DOTS);
        s->plot_map = *m;
        s->added = xcalloc((size_t)s->ncols, 1);
        s->attr_gen = ev->attr_generation;
    }
    int n = bif_ncolumns(s->job);
    for (int i = 0; i < n && i < s->ncols; i++) {
        if (s->added[i] || !bif_column_done(s->job, i))
            continue;
        s->added[i] = 1;
        const struct bif_column *col = bif_column(s->job, i);
        const double *tau = bif_tau_mod(s->job, i);
        int color = column_color(ctx, col);
        for (int k = 0; k < col->npoints; k++)
            if (tau[k] >= b->y0 && tau[k] <= b->y1)
                canvas_plot_point(s->plot, col->alpha, tau[k], color);
    }
}

/* ------------------------------------------------------------ the branches */

static double orbit_exponent(const struct cont_orbit *o)
{
    /* per impact: ln |mu1| / q (a complex pair: both have that modulus) */
    return log(hypot(o->mu_re[0], o->mu_im[0])) / o->q;
}

/* "q=5 m=1 stable, mu=-0.5465+-0.1441i (|mu|=0.5652), lambda=-0.114125 per
 * impact" (UTF-8 symbols on a braille canvas): short enough for the message
 * row of a 120-column screen with the position before it. */
static void describe_orbit(const struct view_ctx *ctx, const struct cont_orbit *o, char *buf,
                           size_t cap)
{
    const char *kind = "stable";
    if (!o->stable) {
        int out = (hypot(o->mu_re[0], o->mu_im[0]) > 1) + (hypot(o->mu_re[1], o->mu_im[1]) > 1);
        kind = out == 2 ? "unstable (repeller)" : "unstable (saddle)";
    }
    const char *mu = ui_txt(ctx, "μ", "mu"), *pm = ui_txt(ctx, "±", "+-");
    char mus[96];
    if (o->complex_pair)
        snprintf(mus, sizeof mus, "%s=%.4f%s%.4fi (|%s|=%.4f)", mu, o->mu_re[0], pm,
                 fabs(o->mu_im[0]), mu, hypot(o->mu_re[0], o->mu_im[0]));
    else
        snprintf(mus, sizeof mus, "%s=%.4g, %.4g", mu, o->mu_re[0], o->mu_re[1]);
    snprintf(buf, cap, "q=%d m=%d %s, %s, %s=%.6f per impact", o->q, o->m, kind, mus,
             ui_txt(ctx, "λ", "lambda"), orbit_exponent(o));
}

/* The phase of the impact of o nearest tau. */
static double nearest_phase(const struct cont_orbit *o, double tau)
{
    double best = o->pts[0].phase, bd = HUGE_VAL;
    for (int i = 0; i < o->q; i++) {
        double d = fabs(o->pts[i].phase - tau);
        d = fmin(d, MODEL_TWO_PI - d);
        if (d < bd) {
            bd = d;
            best = o->pts[i].phase;
        }
    }
    return best;
}

/* The finished job becomes the one drawn; the message of its find. */
static void ov_take(struct view_ctx *ctx, struct bv_state *s)
{
    struct bv_overlay *ov = &s->ov;
    struct contjob *j = ov->job;
    ov->job = NULL;
    if (job_cancelled(contjob_lifecycle(j))) {
        ov->incomplete = 1;
        contjob_free(j);
        return;
    }
    contjob_free(ov->shown);
    ov->shown = j;
    if (!ov->find_in_job)
        return;
    ov->find_in_job = 0;
    ov->find_pending = 0;
    int k = contjob_nseeds(j) - 1; /* the find is the last seed */
    struct cont_orbit o;
    double dist = 0;
    int cand = 0;
    int rc = contjob_found(j, k, &o, &dist, &cand);
    char what[200];
    const char *a = ui_txt(ctx, "α", "alpha"), *t = ui_txt(ctx, "τ", "tau");
    if (rc < 0) {
        ui_state_message(ctx->st, 1,
                         "continue: no periodic orbit (up to %d impacts) at %s=%.6g: no "
                         "trajectory settled and no close return converged",
                         CONTJOB_FIND_QMAX, a, ov->find_alpha);
        return;
    }
    describe_orbit(ctx, &o, what, sizeof what);
    if (rc == 1) {
        ui_state_message(ctx->st, 1,
                         "continue: none of the %d orbits found at %s=%.6g has an impact within "
                         "%.2g of %s=%.3f (nearest: %.3f away, %s=%.3f, %s)",
                         cand, a, ov->find_alpha, BV_FIND_DIST, t, ov->find_tau, dist, t,
                         nearest_phase(&o, ov->find_tau), what);
        return;
    }
    if (ov->nuser < BV_MAX_USER)
        ov->user[ov->nuser++] = o;
    else {
        memmove(ov->user, ov->user + 1, (BV_MAX_USER - 1) * sizeof ov->user[0]);
        ov->user[BV_MAX_USER - 1] = o;
    }
    ui_state_message(ctx->st, 0, "continued %s=%.6g %s=%.3f: %s", a, ov->find_alpha, t,
                     nearest_phase(&o, ov->find_tau), what);
}

/* A new continuation job over [lo, hi]: the periodic attractors, the
 * cursor's orbits, and the find if one is pending. */
static void ov_start(struct view_ctx *ctx, struct bv_state *s, double lo, double hi)
{
    const struct engine_view *ev = ctx->ev;
    struct bv_overlay *ov = &s->ov;
    struct contjob_seed *seeds = xcalloc(CONTJOB_MAX_SEEDS, sizeof *seeds); /* large */
    int n = 0;
    for (int a = 0; a < ev->attrs.n && n < CONTJOB_MAX_SEEDS - 1 - ov->nuser; a++) {
        const struct attractor *at = &ev->attrs.a[a];
        if (at->kind != ATTR_PERIODIC)
            continue;
        memset(&seeds[n], 0, sizeof seeds[n]);
        if (cont_orbit_solve(&ev->attrs.p, &at->cyc.pts[0], at->cyc.q, &seeds[n].orb) != 0)
            continue;
        seeds[n++].owner = a;
    }
    for (int k = 0; k < ov->nuser; k++) {
        memset(&seeds[n], 0, sizeof seeds[n]);
        seeds[n].orb = ov->user[k];
        seeds[n++].owner = BV_OWNER_USER + k;
    }
    ov->find_in_job = 0;
    if (ov->find_pending) {
        memset(&seeds[n], 0, sizeof seeds[n]);
        seeds[n].find = 1;
        seeds[n].p = ev->status.p;
        seeds[n].p.alpha = ov->find_alpha;
        seeds[n].tau = ov->find_tau;
        seeds[n].max_dist = BV_FIND_DIST;
        seeds[n++].owner = BV_OWNER_FIND;
        ov->find_in_job = 1;
    }
    ov->started = 1;
    ov->p = ev->status.p;
    ov->attr_gen = ev->attr_generation;
    ov->lo = lo;
    ov->hi = hi;
    ov->incomplete = 0;
    if (n == 0) { /* nothing to continue: nothing drawn */
        contjob_free(ov->shown);
        ov->shown = NULL;
        free(seeds);
        return;
    }
    ov->job = contjob_new(seeds, n, lo, hi);
    free(seeds);
    if (!ov->job)
        return;
    if (job_start(contjob_lifecycle(ov->job), ctx->threads, NULL) != 0)
        job_run(contjob_lifecycle(ov->job), 1, NULL, NULL); /* no thread: here */
}

/* Starts, restarts (cancelling first) and takes the continuation job. */
static void ov_sync(struct view_ctx *ctx, struct bv_state *s)
{
    const struct engine_view *ev = ctx->ev;
    struct bv_overlay *ov = &s->ov;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    if (ov->job && !job_running(contjob_lifecycle(ov->job)))
        ov_take(ctx, s);
    if (!ov->on || !ev->attr_ready)
        return;
    int params = ov->p.beta != ev->status.p.beta || ov->p.gamma != ev->status.p.gamma ||
                 ov->p.r != ev->status.p.r;
    if (ov->started && params)
        ov->nuser = 0; /* the cursor's orbits were of other parameters */
    int want = !ov->started || params || ov->attr_gen != ev->attr_generation ||
               ov->lo != b->x0 || ov->hi != b->x1 || ov->incomplete ||
               (ov->find_pending && !ov->find_in_job);
    if (!want)
        return;
    if (ov->job)
        job_cancel(contjob_lifecycle(ov->job)); /* taken when it stops, then restarted */
    else
        ov_start(ctx, s, b->x0, b->x1);
}

static const char *ev_name(enum cont_event_type t)
{
    switch (t) {
    case CONT_EV_FOLD: return "fold";
    case CONT_EV_PERIOD_DOUBLING: return "PD";
    case CONT_EV_NEIMARK_SACKER: return "NS";
    case CONT_EV_GRAZING: return "graze";
    case CONT_EV_STICKING: return "stick";
    }
    return "?";
}

/* How the branches look at this canvas mode and depth. */
struct bv_style {
    int glyphs;                 /* cell glyphs (no colour or ASCII) instead of braille */
    uint32_t g_stable, g_unstable, g_event;
    int c_stable, c_unstable, c_event;
};

static struct bv_style branch_style(const struct view_ctx *ctx)
{
    struct bv_style st;
    int ascii = ctx->mode == CANVAS_ASCII;
    st.glyphs = ascii || ctx->depth == CANVAS_DEPTH_NONE;
    st.g_stable = ascii ? '@' : 0x25CF;   /* ● */
    st.g_unstable = ascii ? 'o' : 0x25CB; /* ○ */
    st.g_event = ascii ? '+' : 0x25C6;    /* ◆ */
    st.c_stable = ctx->theme->light ? 16 : 231;
    st.c_unstable = ctx->theme->light ? 127 : 201;
    st.c_event = ctx->theme->reference;
    return st;
}

/* Cell of a data point as a real position (cell units from the area's
 * corner, x right, y down), for walking a segment cell by cell. */
static void cell_pos(const struct canvas_map *m, double a, double t, double *x, double *y)
{
    *x = (a - m->x0) / (m->x1 - m->x0) * m->area.w;
    *y = (m->y1 - t) / (m->y1 - m->y0) * m->area.h;
}

/* One branch segment between two consecutive points: braille pixels into p
 * (solid, or every BV_DOT_PIXELS-th pixel column, or row where it is
 * steep), or cell glyphs (every cell, or every other cell column, or row).
 * The dots sit on fixed pixel (cell) parities, so branches that overlap
 * keep their gaps. */
static void draw_piece(struct canvas *c, struct canvas_plot *p, const struct canvas_map *m,
                       const struct bv_style *st, double a0, double t0, double a1, double t1,
                       int stable)
{
    double x0, y0, x1, y1;
    cell_pos(m, a0, t0, &x0, &y0);
    cell_pos(m, a1, t1, &x1, &y1);
    if (!st->glyphs) {
        if (stable) {
            canvas_plot_line(p, a0, t0, a1, t1, st->c_stable);
            return;
        }
        x0 *= 2, x1 *= 2, y0 *= 4, y1 *= 4; /* braille pixels */
    }
    int steep = fabs(y1 - y0) > fabs(x1 - x0);
    int steps = (int)ceil(fmax(fabs(x1 - x0), fabs(y1 - y0)));
    int period = st->glyphs ? 2 : BV_DOT_PIXELS;
    for (int k = 0; k <= steps; k++) {
        double u = steps > 0 ? (double)k / steps : 0;
        int cx = (int)floor(x0 + u * (x1 - x0)), cy = (int)floor(y0 + u * (y1 - y0));
        if (!stable && (steep ? cy : cx) % period != 0)
            continue;
        if (!st->glyphs) {
            canvas_plot_pixel(p, cx, cy, st->c_unstable);
            continue;
        }
        if (cx < 0 || cy < 0 || cx >= m->area.w || cy >= m->area.h)
            continue;
        canvas_set_cell(c, m->area.x + cx, m->area.y + cy, stable ? st->g_stable : st->g_unstable,
                        stable ? st->c_stable : st->c_unstable, CANVAS_COLOR_DEFAULT, 0);
    }
}

/* Every run of the shown job: the branches, then the events on top. */
static void draw_branches(struct view_ctx *ctx, const struct bv_state *s, struct canvas *c,
                          const struct canvas_map *m, int *nev)
{
    const struct contjob *j = s->ov.shown;
    struct bv_style st = branch_style(ctx);
    struct canvas_plot *p = st.glyphs ? NULL : canvas_plot_create(m, CANVAS_PLOT_DOTS);
    int nr = contjob_nruns(j);
    for (int pass = 0; pass < 2; pass++) /* unstable first, stable on top */
        for (int i = 0; i < nr; i++) {
            const struct cont_result *res = contjob_run(j, i, NULL);
            for (int k = 1; res && k < res->n; k++) {
                const struct cont_point *a = &res->pts[k - 1], *b = &res->pts[k];
                if (a->segment != b->segment || a->orb.q != b->orb.q ||
                    a->segment >= BV_SHOWN_SEGMENTS)
                    continue;
                int stable = a->orb.stable && b->orb.stable;
                if (stable != pass)
                    continue;
                for (int q = 0; q < a->orb.q; q++) {
                    double ta = a->orb.pts[q].phase, tb = b->orb.pts[q].phase;
                    if (fabs(ta - tb) > 0.5 * MODEL_TWO_PI)
                        continue; /* wraps round 2 pi */
                    draw_piece(c, p, m, &st, a->param, ta, b->param, tb, stable);
                }
            }
        }
    if (p) {
        canvas_plot_render(p, c);
        canvas_plot_free(p);
    }
    /* the events: a diamond on each impact, then each name once where it
     * fits (right of a diamond, clear of the other names and diamonds) */
    int w = m->area.w, h = m->area.h;
    unsigned char *taken = xcalloc((size_t)w * (size_t)h, 1);
    *nev = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < nr; i++) {
            const struct cont_result *res = contjob_run(j, i, NULL);
            for (int e = 0; res && e < res->nev; e++) {
                const struct cont_event *E = &res->ev[e];
                int named = 0, any = 0;
                if (E->segment >= BV_SHOWN_SEGMENTS)
                    continue;
                for (int q = 0; q < E->orb.q && !named; q++) {
                    int cx, cy;
                    if (!canvas_map_cell(m, E->param, E->orb.pts[q].phase, &cx, &cy))
                        continue;
                    any = 1;
                    int y = cy - m->area.y;
                    if (pass == 0) {
                        canvas_set_cell(c, cx, cy, st.g_event, st.c_event, CANVAS_COLOR_DEFAULT,
                                        CANVAS_ATTR_BOLD);
                        taken[(size_t)y * (size_t)w + (size_t)(cx - m->area.x)] = 1;
                        continue;
                    }
                    const char *name = ev_name(E->type);
                    int len = (int)strlen(name), x0 = cx + 1 - m->area.x;
                    if (x0 + len > w)
                        x0 = cx - len - m->area.x; /* on the left near the right edge */
                    if (x0 < 0)
                        continue;
                    int clear = 1;
                    for (int k = 0; k < len && clear; k++)
                        clear = !taken[(size_t)y * (size_t)w + (size_t)(x0 + k)];
                    if (!clear)
                        continue;
                    canvas_text(c, m->area.x + x0, cy, name, len, st.c_event, CANVAS_COLOR_DEFAULT,
                                CANVAS_ATTR_BOLD);
                    for (int k = 0; k < len; k++)
                        taken[(size_t)y * (size_t)w + (size_t)(x0 + k)] = 1;
                    named = 1;
                }
                if (pass == 0)
                    *nev += any;
            }
        }
    free(taken);
    if (w >= BV_LEGEND_MIN_W && h >= BV_LEGEND_MIN_H) {
        uint32_t ls = st.glyphs ? st.g_stable : 0x2500, lu = st.glyphs ? st.g_unstable : 0x2504;
        struct canvas_legend_entry le[3] = {
            {"stable", st.c_stable, ls},
            {"unstable", st.c_unstable, lu},
            {"event: fold PD graze", st.c_event, st.g_event},
        };
        canvas_legend(c, &m->area, le, 3, ctx->theme->dim);
    }
}

static void bv_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct bv_state *s = ctx->state;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    s->ov.hidden = 0;
    if (ctx->ev->status.p.alpha != s->seen_alpha) { /* the cursor follows alpha */
        s->seen_alpha = ctx->ev->status.p.alpha;
        s->ca = s->seen_alpha;
    }
    ui_axes_layout(ctx, r, b->x0, b->x1, b->y0, b->y1, ui_txt(ctx, "α", "alpha"),
                   ui_txt(ctx, "τ mod 2π", "tau mod 2pi"), &s->ax);
    const struct canvas_rect *area = &s->ax.map.area;
    int want_cols = 2 * area->w;
    if (want_cols > BV_MAX_COLUMNS)
        want_cols = BV_MAX_COLUMNS;
    if (want_cols < BV_MIN_COLUMNS)
        want_cols = BV_MIN_COLUMNS;
    if (area->w <= 0 || area->h <= 0)
        return;
    sync_job(ctx, s, want_cols);
    if (s->job) {
        add_columns(ctx, s, &s->ax.map);
        s->running = job_running(bif_lifecycle(s->job));
        s->done = bif_done_count(s->job);
        s->total = bif_ncolumns(s->job);
        double el = jobs_now() - s->started;
        s->left = s->done > 0 ? el * (double)(s->total - (int)s->done) / (double)s->done : 0;
    }
    ov_sync(ctx, s);
}

static void bv_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct bv_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    const struct ui_box *b = ui_zoom_view(&s->zoom);
    const struct canvas_axes *ax = &s->ax;
    ui_axes_draw(ctx, c, ax);
    ctx->legend = UI_LEGEND_BIF; /* the header explains the colours */
    if (ax->map.area.w <= 0 || ax->map.area.h <= 0 || !s->job || !s->plot)
        return;
    canvas_plot_render(s->plot, c);
    canvas_vline(c, &ax->map, ev->status.p.alpha, ctx->theme->epoch, CANVAS_LINE_DASHED);
    int nev = 0;
    int branches = s->ov.on && s->ov.shown;
    if (branches)
        draw_branches(ctx, s, c, &ax->map, &nev);
    int cx, cy;
    if (canvas_map_cell(&ax->map, s->ca, s->ct, &cx, &cy))
        canvas_set_cell(c, cx, cy, ctx->mode == CANVAS_BRAILLE ? 0x253C : 'X', ctx->theme->focus,
                        CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    if (s->zoom.editing)
        ui_zoom_draw_box(ctx, c, &ax->map, &s->zoom.edit, 0);
    char range[64];
    snprintf(range, sizeof range, "%s %.4g-%.4g", ui_txt(ctx, "α", "alpha"), b->x0, b->x1);
    if (s->running) {
        snprintf(ctx->note, sizeof ctx->note, "%s  %llu/%d columns, %.1f s left", range,
                 (unsigned long long)s->done, s->total, s->left);
    } else if (s->zoom.editing) {
        snprintf(ctx->note, sizeof ctx->note, "box: arrows move, + - size, Enter zoom, Esc");
    } else {
        char br[24] = "";
        if (!s->ov.on)
            snprintf(br, sizeof br, "  branches off (b)");
        else if (s->ov.job)
            snprintf(br, sizeof br, "  continuing ...");
        else if (branches)
            snprintf(br, sizeof br, "  %d events", nev);
        snprintf(ctx->note, sizeof ctx->note, "%.44s  zoom %d%s%.20s", range, s->zoom.depth,
                 s->zoom.depth ? " (u back)" : " (drag or x)", br);
    }
}

/* After a zoom key or drag: the message, and a new job when the view box
 * changed. */
static void zoom_done(struct view_ctx *ctx, struct bv_state *s, enum ui_zoom_event e)
{
    const struct ui_box *nb = ui_zoom_view(&s->zoom);
    if (e == UI_ZOOM_FULL)
        ui_state_message(ctx->st, 1, "bifurcation: zoom stack full (u to go back)");
    if (e == UI_ZOOM_PUSHED)
        ui_state_message(ctx->st, 0, "bifurcation: zoom to alpha %.5g-%.5g", nb->x0, nb->x1);
    if (e == UI_ZOOM_PUSHED || e == UI_ZOOM_BACK)
        s->restart = 1;
}

/* Moves the cursor by (dx, dy) braille pixels of the view (dy up), inside it. */
static void move_cursor(struct bv_state *s, int dx, int dy)
{
    const struct ui_box *v = ui_zoom_view(&s->zoom);
    const struct canvas_rect *area = &s->ax.map.area;
    int pw = 2 * (area->w > 0 ? area->w : 1), ph = 4 * (area->h > 0 ? area->h : 1);
    s->ca = fmin(v->x1, fmax(v->x0, s->ca + dx * (v->x1 - v->x0) / pw));
    s->ct = fmin(v->y1, fmax(v->y0, s->ct + dy * (v->y1 - v->y0) / ph));
}

/* Enter: find the orbit under the cursor and continue it (the next update
 * starts the job; its end says what came out). */
static void continue_at_cursor(struct view_ctx *ctx, struct bv_state *s)
{
    s->ov.on = 1;
    s->ov.find_pending = 1;
    s->ov.find_alpha = s->ca;
    s->ov.find_tau = s->ct;
    s->ov.find_in_job = 0;
    ui_state_message(ctx->st, 0, "continue: looking for a periodic orbit at %s %.6g near %s %.3f ...",
                     ui_txt(ctx, "α", "alpha"), s->ca, ui_txt(ctx, "τ", "tau"), s->ct);
}

static enum ui_result bv_key(struct view_ctx *ctx, int key)
{
    struct bv_state *s = ctx->state;
    const struct ui_box *v = ui_zoom_view(&s->zoom);
    const struct canvas_rect *area = &s->ax.map.area;
    enum ui_zoom_event e;
    /* `x`: a box centred on the current alpha, half the view's size */
    enum ui_result r = ui_zoom_key(&s->zoom, key, ctx->ev->status.p.alpha, 0.5 * (v->y0 + v->y1),
                                   2 * area->w, 4 * area->h, &e);
    zoom_done(ctx, s, e);
    if (r != UI_PASS || s->zoom.editing)
        return r;
    switch (key) {
    case 'b':
        s->ov.on = !s->ov.on;
        ui_state_message(ctx->st, 0, "bifurcation: continued branches %s", s->ov.on ? "on" : "off");
        return UI_REDRAW;
    case UI_KEY_LEFT: move_cursor(s, -1, 0); return UI_REDRAW;
    case UI_KEY_RIGHT: move_cursor(s, 1, 0); return UI_REDRAW;
    case UI_KEY_UP: move_cursor(s, 0, 1); return UI_REDRAW;
    case UI_KEY_DOWN: move_cursor(s, 0, -1); return UI_REDRAW;
    case UI_KEY_ENTER:
    case '\r':
        continue_at_cursor(ctx, s);
        return UI_REDRAW;
    default:
        return UI_PASS;
    }
}

/* Cell -> data through the last map (cell centres). */
static void cell_data(const struct canvas_map *m, int x, int y, double *a, double *t)
{
    const struct canvas_rect *r = &m->area;
    *a = m->x0 + (x - r->x + 0.5) / r->w * (m->x1 - m->x0);
    *t = m->y1 - (y - r->y + 0.5) / r->h * (m->y1 - m->y0);
}

static enum ui_result bv_mouse(struct view_ctx *ctx, const struct ui_mouse *me)
{
    struct bv_state *s = ctx->state;
    const struct canvas_map *m = &ctx->last_map;
    const struct canvas_rect *r = &m->area;
    if (r->w <= 0 || r->h <= 0)
        return UI_PASS;
    int inside = me->x0 >= r->x && me->x0 < r->x + r->w && me->y0 >= r->y && me->y0 < r->y + r->h;
    if (!inside)
        return UI_PASS;
    double a0, t0, a1, t1;
    cell_data(m, me->x0, me->y0, &a0, &t0);
    cell_data(m, me->x1, me->y1, &a1, &t1);
    if (me->x0 == me->x1 && me->y0 == me->y1) {
        /* a click: alpha there */
        struct engine_cmd cmd = {.kind = ENGINE_SET_ALPHA};
        cmd.x[0] = round(a0 * 1e4) / 1e4;
        if (cmd.x[0] < 0)
            cmd.x[0] = 0;
        ui_state_send(ctx->st, &cmd);
        s->ca = cmd.x[0]; /* the cursor there */
        s->ct = t0;
        ui_state_message(ctx->st, 0, "alpha %g (from the bifurcation diagram)", cmd.x[0]);
        return UI_REDRAW;
    }
    struct ui_box nb = {fmin(a0, a1), fmax(a0, a1), fmin(t0, t1), fmax(t0, t1)};
    /* a drag of one row or column still zooms the other direction only */
    if (me->y0 == me->y1) {
        nb.y0 = ui_zoom_view(&s->zoom)->y0;
        nb.y1 = ui_zoom_view(&s->zoom)->y1;
    }
    if (me->x0 == me->x1)
        return UI_HANDLED;
    zoom_done(ctx, s, ui_zoom_push(&s->zoom, nb));
    return UI_REDRAW;
}

static void bv_finish(struct view_ctx *ctx)
{
    struct bv_state *s = ctx->state;
    if (!s->job)
        return; /* never shown: nothing runs (the snapshot of another view) */
    job_wait(bif_lifecycle(s->job));
    /* the continuation: started (after a cancelled one stops) and waited for */
    for (int k = 0; k < 3; k++) {
        ov_sync(ctx, s);
        if (!s->ov.job)
            break;
        job_wait(contjob_lifecycle(s->ov.job));
    }
    ov_sync(ctx, s);
}

/* Off screen: the continuation stops (it runs again when shown). */
static void bv_hide(struct view_ctx *ctx)
{
    struct bv_state *s = ctx->state;
    s->ov.hidden = 1;
    if (s->ov.job)
        job_cancel(contjob_lifecycle(s->ov.job));
}

static const char *const bv_help[] = {
    "arrows    move the cursor by one pixel (instead of the initial condition)",
    "Enter     continue the periodic orbit under the cursor across the range",
    "b         continued branches on / off (solid stable, dotted unstable)",
    "drag      zoom into the box (mouse); click: alpha and the cursor there",
    "x         zoom box: arrows move, + - size, Enter zoom, Esc cancel",
    "u / H     back one zoom / full range",
    NULL,
};

const struct ui_view_def ui_view_bifurcation = {
    .name = "bifurcation",
    .title = "bifurcation diagram τ mod 2π vs α",
    .title_ascii = "bifurcation diagram tau mod 2pi vs alpha",
    .key = '5',
    .help = bv_help,
    .create = bv_create,
    .destroy = bv_destroy,
    .update = bv_update,
    .draw = bv_draw,
    .handle_key = bv_key,
    .handle_mouse = bv_mouse,
    .busy = bv_busy,
    .finish = bv_finish,
    .hide = bv_hide,
    .dashboard = 5,
};
