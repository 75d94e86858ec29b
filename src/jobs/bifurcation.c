/* bifurcation.c: the bifurcation-diagram job; contract and method in
 * include/bifurcation.h. */
#include "bifurcation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cycle.h"
#include "map.h"
#include "orbit.h"
#include "xalloc.h"

struct bif {
    struct bif_config cfg;
    int n;                     /* columns */
    int *order;                /* processing order (coarse first) */
    struct bif_column *col;
    double *tau, *v;           /* n * points */
    int8_t *wall;
    atomic_int *done;
    atomic_uint_fast64_t ndone;
    /* following: the last state of the previous column */
    struct map_state carry;
    int carry_ok;
    struct job *job;           /* the lifecycle: run, cancel, progress, timing */
};

static int bif_work(struct job *job, void *arg, int threads);

void bif_default_config(struct bif_config *c)
{
    memset(c, 0, sizeof *c);
    c->p = model_paper_params();
    c->sigma = 0;
    c->seed = 1;
    c->s0 = MODEL_DEFAULT_S0;
    c->v0 = MODEL_DEFAULT_V0;
    c->tau0 = MODEL_DEFAULT_TAU0;
    c->alpha_lo = BIF_ALPHA_LO;
    c->alpha_hi = BIF_ALPHA_HI;
    c->columns = BIF_COLUMNS;
    c->transient = BIF_TRANSIENT;
    c->points = BIF_POINTS;
    c->mode = BIF_INDEPENDENT;
    c->cycle_tol = BIF_CYCLE_TOL;
    c->qmax = BIF_QMAX;
}

const char *bif_config_check(const struct bif_config *c)
{
    struct model_params p = c->p;
    p.alpha = c->alpha_lo;
    const char *why = 0;
    if (!isfinite(c->alpha_lo) || !isfinite(c->alpha_hi) || c->alpha_lo < 0)
        return "alpha range: alpha_lo must be a finite number >= 0";
    if (c->alpha_hi < c->alpha_lo)
        return "alpha range: alpha_hi must be >= alpha_lo";
    if (model_params_check(&p, &why) != 0)
        return why;
    if (!(c->sigma >= 0 && c->sigma < 1))
        return "sigma must be in [0, 1)";
    if (!isfinite(c->s0) || !isfinite(c->v0) || !isfinite(c->tau0) || c->s0 < -1 || c->s0 > 0)
        return "the initial condition needs -1 <= s0 <= 0 and finite v0, tau0";
    if (c->columns < 1 || c->columns > BIF_MAX_COLUMNS)
        return "columns must be in 1 .. 100000";
    if (c->points < 1 || c->points > BIF_MAX_POINTS)
        return "points must be in 1 .. 1000000";
    if ((double)c->columns * (double)c->points > BIF_MAX_TOTAL)
        return "columns x points must be at most 2e7";
    if (c->transient < 0 || c->transient > BIF_MAX_TRANSIENT)
        return "transient must be in 0 .. 1e9";
    if (c->mode != BIF_INDEPENDENT && c->mode != BIF_FOLLOW_UP && c->mode != BIF_FOLLOW_DOWN)
        return "unknown mode";
    if (!(c->cycle_tol > 0) || !isfinite(c->cycle_tol))
        return "cycle_tol must be > 0";
    if (c->qmax < 1 || c->qmax > CYCLE_MAX_Q)
        return "qmax must be in 1 .. 64";
    return 0;
}

double bif_alpha(const struct bif_config *c, int i)
{
    if (c->columns <= 1)
        return c->alpha_lo;
    if (i == c->columns - 1)
        return c->alpha_hi;
    return c->alpha_lo + (c->alpha_hi - c->alpha_lo) * (double)i / (double)(c->columns - 1);
}

/* Bit-reversed order over the next power of two, keeping indices < n:
 * 0, N/2, N/4, 3N/4, N/8, ... (coarse first). */
static void coarse_first(int *order, int n)
{
    int bits = 0;
    while ((1 << bits) < n)
        bits++;
    int k = 0;
    for (unsigned i = 0; i < (1u << bits); i++) {
        unsigned r = 0;
        for (int b = 0; b < bits; b++)
            if (i & (1u << b))
                r |= 1u << (bits - 1 - b);
        if ((int)r < n)
            order[k++] = (int)r;
    }
}

struct bif *bif_create(const struct bif_config *c, const char **err)
{
    const char *why = bif_config_check(c);
    if (why) {
        if (err)
            *err = why;
        return 0;
    }
    struct bif *b = xcalloc(1, sizeof *b);
    b->cfg = *c;
    if (b->cfg.qmax > b->cfg.points / 2)
        b->cfg.qmax = b->cfg.points / 2 > 0 ? b->cfg.points / 2 : 1;
    b->n = c->columns;
    size_t np = (size_t)c->columns * (size_t)c->points;
    b->order = xcalloc((size_t)b->n, sizeof *b->order);
    b->col = xcalloc((size_t)b->n, sizeof *b->col);
    b->tau = xcalloc(np, sizeof *b->tau);
    b->v = xcalloc(np, sizeof *b->v);
    b->wall = xcalloc(np, sizeof *b->wall);
    b->done = xcalloc((size_t)b->n, sizeof *b->done);
    for (int i = 0; i < b->n; i++) {
        atomic_init(&b->done[i], 0);
        b->col[i].alpha = bif_alpha(c, i);
    }
    atomic_init(&b->ndone, 0);
    b->job = job_new(bif_work, b, (uint64_t)b->n);
    if (c->mode == BIF_INDEPENDENT)
        coarse_first(b->order, b->n);
    else
        for (int i = 0; i < b->n; i++)
            b->order[i] = c->mode == BIF_FOLLOW_UP ? i : b->n - 1 - i;
    return b;
}

void bif_free(struct bif *b)
{
    if (!b)
        return;
    job_free(b->job); /* cancels and joins a background run */
    free(b->order);
    free(b->col);
    free(b->tau);
    free(b->v);
    free(b->wall);
    free(b->done);
    free(b);
}

/* One column: transient, record, classify. */
static void run_column(struct bif *b, int i)
{
    const struct bif_config *c = &b->cfg;
    struct bif_column *col = &b->col[i];
    size_t base = (size_t)i * (size_t)c->points;
    double *tau = b->tau + base, *vv = b->v + base;
    int8_t *wall = b->wall + base;
    struct model_params p = c->p;
    p.alpha = col->alpha;
    struct orbit o;
    double s0 = c->s0, v0 = c->v0, tau0 = c->tau0;
    if (c->mode != BIF_INDEPENDENT && b->carry_ok) {
        /* a pre-impact state on a wall, arriving: an impact at once */
        s0 = b->carry.s;
        v0 = b->carry.v;
        tau0 = b->carry.phase;
    }
    col->q = col->m = col->lower = col->npoints = 0;
    col->status = MAP_OK;
    if (orbit_init(&o, &p, c->sigma, c->seed, (uint64_t)i, s0, v0, tau0, 0) != 0) {
        col->status = MAP_BAD_INPUT;
        if (c->mode != BIF_INDEPENDENT)
            b->carry_ok = 0;
        return;
    }
    struct orbit_impact im;
    for (int k = 0; k < c->transient; k++) {
        enum map_status st = orbit_advance(&o, &im);
        if (st != MAP_OK && st != MAP_STUCK) {
            col->status = st;
            if (c->mode != BIF_INDEPENDENT)
                b->carry_ok = 0;
            return;
        }
    }
    struct map_state *hist = xmalloc(sizeof *hist * (size_t)c->points);
    double *delta = xmalloc(sizeof *delta * (size_t)c->points);
    int n = 0;
    for (; n < c->points; n++) {
        enum map_status st = orbit_advance(&o, &im);
        if (st != MAP_OK && st != MAP_STUCK) {
            col->status = st;
            break;
        }
        tau[n] = im.tau_mod;
        vv[n] = im.v;
        wall[n] = (int8_t)im.wall;
        hist[n] = (struct map_state){.phase = im.tau_mod, .periods = 0,
                                     .s = (double)im.wall, .v = im.v};
        delta[n] = im.delta;
    }
    col->npoints = n;
    int qmax = c->qmax < n / 2 ? c->qmax : n / 2;
    int q = qmax >= 1 ? cycle_detect(hist, n, qmax, c->cycle_tol) : 0;
    if (q > 0) {
        double T = 0;
        int lower = 0;
        for (int k = n - q; k < n; k++) {
            T += delta[k];
            lower += hist[k].s < -0.5;
        }
        col->q = q;
        col->m = (int)lround(T / MODEL_TWO_PI);
        col->lower = lower;
    }
    if (c->mode != BIF_INDEPENDENT) { /* (only then is the job sequential) */
        b->carry_ok = col->status == MAP_OK && n > 0;
        if (b->carry_ok)
            b->carry = o.st;
    }
    free(hist);
    free(delta);
}

static void item(void *ctx, uint64_t k, int worker)
{
    (void)worker;
    struct bif *b = ctx;
    int i = b->order[k];
    run_column(b, i);
    atomic_store_explicit(&b->done[i], 1, memory_order_release);
    atomic_fetch_add_explicit(&b->ndone, 1, memory_order_relaxed);
}

static int bif_work(struct job *job, void *arg, int threads)
{
    struct bif *b = arg;
    for (int i = 0; i < b->n; i++)
        atomic_store(&b->done[i], 0);
    atomic_store(&b->ndone, 0);
    b->carry_ok = 0;
    if (b->cfg.mode != BIF_INDEPENDENT)
        threads = 1; /* each column needs the one before it */
    return job_for(job, (uint64_t)b->n, threads, item, b);
}

int bif_run(struct bif *b, int threads, const struct job_sink *sink, atomic_int *cancel)
{
    return job_run(b->job, threads, sink, cancel);
}

struct job *bif_lifecycle(const struct bif *b) { return b->job; }

const struct bif_config *bif_config_of(const struct bif *b) { return &b->cfg; }
int bif_ncolumns(const struct bif *b) { return b->n; }

uint64_t bif_done_count(const struct bif *b)
{
    return atomic_load_explicit(&b->ndone, memory_order_relaxed);
}

int bif_column_done(const struct bif *b, int i)
{
    if (i < 0 || i >= b->n)
        return 0;
    return atomic_load_explicit(&b->done[i], memory_order_acquire);
}

const struct bif_column *bif_column(const struct bif *b, int i) { return &b->col[i]; }

const double *bif_tau_mod(const struct bif *b, int i)
{
    return b->tau + (size_t)i * (size_t)b->cfg.points;
}

const double *bif_v(const struct bif *b, int i)
{
    return b->v + (size_t)i * (size_t)b->cfg.points;
}

const int8_t *bif_wall(const struct bif *b, int i)
{
    return b->wall + (size_t)i * (size_t)b->cfg.points;
}

int bif_order(const struct bif *b, int k) { return b->order[k]; }
