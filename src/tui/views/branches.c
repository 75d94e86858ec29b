/* branches.c: the continued branches of the periodic attractors (cont.h),
 * tau mod 2 pi of each impact against alpha over BR_HALF either side of the
 * engine's alpha: stable parts solid, unstable parts dotted, events marked
 * (F fold, PD period doubling, NS Neimark-Sacker, G grazing, S sticking),
 * the current alpha dashed.  Each periodic attractor of the engine's
 * parameters is continued down and up (doubled branches followed) on a
 * background thread when the view first draws, when beta, gamma or r
 * change, when alpha leaves the middle half of the window, or on `c`.
 * Continuation takes milliseconds, so a running job is joined, not
 * cancelled, before the next starts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "cont.h"
#include "jobs.h"
#include "tui_view.h"
#include "xalloc.h"

#define BR_HALF 0.05         /* the alpha window: engine alpha +- this */
#define BR_RUNS (2 * ATTR_MAX) /* down and up for each attractor */

struct br_state {
    struct job *job;           /* the continuation runs (one background job) */
    int started;               /* the job was started and not yet waited for */
    int ready;                 /* results are complete (set by update) */
    struct model_params p;     /* the job's parameters */
    struct attr_set attrs;     /* the attractors it continued */
    int nruns;
    int owner[BR_RUNS];        /* attractor index of each run */
    struct cont_result res[BR_RUNS];
    int force;
};

static void *br_create(void)
{
    struct br_state *s = xcalloc(1, sizeof *s);
    s->force = 1;
    return s;
}

static void free_results(struct br_state *s)
{
    for (int i = 0; i < s->nruns; i++)
        cont_result_free(&s->res[i]);
    s->nruns = 0;
}

static void join(struct br_state *s)
{
    if (s->started) {
        job_wait(s->job);
        s->started = 0;
    }
}

static void br_destroy(void *p)
{
    struct br_state *s = p;
    if (!s)
        return;
    join(s);
    job_free(s->job);
    free_results(s);
    free(s);
}

static int br_busy(void *p)
{
    struct br_state *s = p;
    return s->job && job_running(s->job);
}

static void start(struct view_ctx *ctx, struct br_state *s);

/* Starts the job when the parameters call for one (see the top). */
static void maybe_start(struct view_ctx *ctx, struct br_state *s)
{
    const struct engine_view *ev = ctx->ev;
    if (!ev->attr_ready || br_busy(s))
        return;
    int moved = ev->status.p.beta != s->p.beta || ev->status.p.gamma != s->p.gamma || ev->status.p.r != s->p.r ||
                fabs(ev->status.p.alpha - s->p.alpha) > 0.5 * BR_HALF;
    if (s->force || moved)
        start(ctx, s);
}

static void br_finish(struct view_ctx *ctx)
{
    struct br_state *s = ctx->state;
    maybe_start(ctx, s);
    join(s);
    s->ready = s->job != NULL;
}

static int br_work(struct job *job, void *arg, int threads)
{
    struct br_state *s = arg;
    int n = 0;
    for (int a = 0; a < s->attrs.n && n + 2 <= BR_RUNS; a++) {
        const struct attractor *at = &s->attrs.a[a];
        if (at->kind != ATTR_PERIODIC)
            continue;
        struct cont_orbit o;
        if (cont_orbit_solve(&s->p, &at->cyc.pts[0], at->cyc.q, &o) != 0)
            continue;
        for (int dir = -1; dir <= 1; dir += 2) {
            struct cont_config cfg = cont_default_config(CONT_ALPHA, s->p.alpha + dir * BR_HALF);
            cfg.step_max = 2e-3;
            if (cont_run(&o, &cfg, &s->res[n]) == 0)
                s->owner[n++] = a;
        }
    }
    s->nruns = n;
    return 0;
}

static void start(struct view_ctx *ctx, struct br_state *s)
{
    join(s);
    free_results(s);
    s->p = ctx->ev->status.p;
    s->attrs = ctx->ev->attrs;
    s->force = 0;
    s->ready = 0;
    if (!s->job)
        s->job = job_new(br_work, s, 1);
    if (job_start(s->job, 1, NULL) == 0)
        s->started = 1;
    else
        job_run(s->job, 1, NULL, NULL); /* no thread: here (milliseconds) */
}

/* Starts or restarts the continuation when needed and collects it once it
 * has finished; draw only reads what is here. */
static void br_update(struct view_ctx *ctx, struct canvas_rect r)
{
    struct br_state *s = ctx->state;
    maybe_start(ctx, s);
    if (!br_busy(s)) {
        join(s);
        s->ready = s->job != NULL;
    }
}

static const char *ev_mark(enum cont_event_type t)
{
    switch (t) {
    case CONT_EV_FOLD: return "F";
    case CONT_EV_PERIOD_DOUBLING: return "PD";
    case CONT_EV_NEIMARK_SACKER: return "NS";
    case CONT_EV_GRAZING: return "G";
    case CONT_EV_STICKING: return "S";
    }
    return "?";
}

static void br_draw(struct view_ctx *ctx, struct canvas *c, struct canvas_rect r)
{
    const struct br_state *s = ctx->state;
    const struct engine_view *ev = ctx->ev;
    int ready = s->ready;
    double centre = s->p.alpha > 0 ? s->p.alpha : ev->status.p.alpha;
    struct canvas_axes ax;
    ui_axes(ctx, c, r, centre - BR_HALF, centre + BR_HALF, 0, MODEL_TWO_PI,
            ui_txt(ctx, "α", "alpha"), ui_txt(ctx, "τ mod 2π", "tau mod 2pi"), &ax);
    if (ready) {
        struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
        int pw, ph;
        canvas_plot_size(p, &pw, &ph);
        double pxa = pw / (2 * BR_HALF), pxt = ph / MODEL_TWO_PI; /* pixels per unit */
        for (int k = 0; k < s->nruns; k++) {
            const struct cont_result *res = &s->res[k];
            int col = ui_label_color(ctx->theme, s->owner[k], -1);
            for (int i = 1; i < res->n; i++) {
                const struct cont_point *a = &res->pts[i - 1], *b = &res->pts[i];
                if (a->segment != b->segment || a->orb.q != b->orb.q)
                    continue;
                int stable = a->orb.stable && b->orb.stable;
                for (int j = 0; j < a->orb.q; j++) {
                    double ta = a->orb.pts[j].phase, tb = b->orb.pts[j].phase;
                    if (fabs(ta - tb) > 0.5 * MODEL_TWO_PI)
                        continue; /* wraps round 2 pi */
                    if (stable) {
                        canvas_plot_line(p, a->param, ta, b->param, tb, col);
                    } else {
                        /* dotted: a dot every other pixel along the segment */
                        double d = fmax(fabs(b->param - a->param) * pxa, fabs(tb - ta) * pxt);
                        int m = (int)ceil(d / 2);
                        for (int k2 = 0; k2 < (m > 0 ? m : 1); k2++) {
                            double u = m > 0 ? (double)k2 / m : 0;
                            canvas_plot_point(p, a->param + u * (b->param - a->param),
                                              ta + u * (tb - ta), col);
                        }
                    }
                }
            }
        }
        canvas_plot_render(p, c);
        canvas_plot_free(p);
        for (int k = 0; k < s->nruns; k++) {
            const struct cont_result *res = &s->res[k];
            for (int e = 0; e < res->nev; e++) {
                int cx, cy;
                const struct cont_event *E = &res->ev[e];
                if (canvas_map_cell(&ax.map, E->param, E->orb.pts[0].phase, &cx, &cy))
                    canvas_text(c, cx, cy, ev_mark(E->type), -1, ctx->theme->reference, -1, 0);
            }
        }
    }
    canvas_vline(c, &ax.map, ev->status.p.alpha, ctx->theme->dim, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    if (ready && ax.map.area.h >= 8 && ax.map.area.w >= 30) {
        struct canvas_legend_entry le[ATTR_MAX];
        int nl = 0;
        uint32_t mark = ctx->mode == CANVAS_BRAILLE ? 0x2500 : '-';
        for (int a = 0; a < s->attrs.n && nl < ATTR_MAX; a++)
            if (s->attrs.a[a].kind == ATTR_PERIODIC)
                le[nl++] = (struct canvas_legend_entry){s->attrs.a[a].label,
                                                        ui_label_color(ctx->theme, a, -1), mark};
        if (nl)
            canvas_legend(c, &ax.map.area, le, nl, ctx->theme->dim);
    }
    int nev = 0;
    for (int k = 0; ready && k < s->nruns; k++)
        nev += s->res[k].nev;
    if (!ev->attr_ready)
        snprintf(ctx->note, sizeof ctx->note, "waiting for the attractors");
    else if (!ready)
        snprintf(ctx->note, sizeof ctx->note, "continuing ...");
    else
        snprintf(ctx->note, sizeof ctx->note, "%d branches, %d events; solid stable, dotted unstable; c: again",
                 s->nruns, nev);
}

static enum ui_result br_key(struct view_ctx *ctx, int key)
{
    struct br_state *s = ctx->state;
    if (key == 'c') {
        s->force = 1;
        return UI_REDRAW;
    }
    return UI_PASS;
}

static const char *const br_help[] = {
    "c  continue the attractors again at the current parameters",
    NULL,
};

const struct ui_view_def ui_view_branches = {
    .name = "branches",
    .title = "continued branches τ mod 2π vs α (F fold, PD doubling, G grazing)",
    .title_ascii = "continued branches tau mod 2pi vs alpha (F fold, PD doubling, G grazing)",
    .key = '0',
    .help = br_help,
    .create = br_create,
    .destroy = br_destroy,
    .update = br_update,
    .draw = br_draw,
    .handle_key = br_key,
    .busy = br_busy,
    .finish = br_finish,
    .dashboard = 0,
};
