/* jobs.c: the engine's two background jobs on the newest-request worker
 * (worker.c): the attractors of the current parameters (include/engine.h
 * "LABELS") and, once they are known, the basin grid ("BASIN LABEL").
 * Requests are made and results collected by the engine thread only. */
#include <string.h>
#include <time.h>

#include "basin.h"
#include "internal.h"

/* The grid is filled coarse first with the basin memo from this level on
 * (basin_hop_grid_fill): at 2 x 256 x 256 about 0.7 of the exact fill's
 * CPU, the labels of noisy orbits' states as the exact grid's for 96-99.6 %
 * of them (README, Performance).  Grids coarser than GRID_MEMO_MIN cells
 * per side are filled exactly: there the memo's lattice (16 cells) is far
 * coarser than the basins' structure (0.01-0.03 in v, hop.h), it errs
 * more, and the exact fill is cheap. */
#define GRID_MEMO_LEVEL 1
#define GRID_MEMO_MIN 256

/* A result waits: wake the engine thread (no worker lock is held here). */
static void results_ready(void *ctx)
{
    struct engine *e = ctx;
    pthread_mutex_lock(&e->qlock);
    e->results = 1;
    pthread_cond_signal(&e->qcond);
    pthread_mutex_unlock(&e->qlock);
}

/* request: struct model_params; result: struct attr_set */
static int attr_run(void *ctx, const void *req, void *res, atomic_int *cancel)
{
    struct engine *e = ctx;
    (void)cancel; /* attr_find is short enough to finish; a stale result is dropped */
    struct attr_config ac = engine_attr_config(&e->cfg);
    return attr_find(req, &ac, res);
}

/* The engine's pause also pauses the grid fill, so a paused explorer costs
 * no CPU (DESIGN.md): the pool calls this after each batch (at most every
 * 50 ms, serialised), and while paused it holds the fill there, checking
 * every 100 ms; cancel (a parameter change, destroy) still ends it. */
static void grid_report(void *ctx, uint64_t done, uint64_t total)
{
    struct engine *e = ctx;
    atomic_store(&e->grid_done, done);
    atomic_store(&e->grid_total, total);
    while (atomic_load(&e->grid_pause) && !atomic_load(&e->grid_worker.cancel)) {
        struct timespec ts = {0, 100 * 1000 * 1000};
        nanosleep(&ts, 0);
    }
}

/* request: struct attr_set; result: struct hop_grid */
static int grid_run(void *ctx, const void *req, void *res, atomic_int *cancel)
{
    struct engine *e = ctx;
    struct hop_grid *g = res;
    int n = e->cfg.basin_grid;
    atomic_store(&e->grid_done, 0);
    atomic_store(&e->grid_total, 2 * (uint64_t)n * (uint64_t)n);
    if (hop_grid_init(g, n, n, ENGINE_BASIN_VMAX, ENGINE_BASIN_MAX_IMPACTS) != 0)
        return -1;
    struct job_sink sink = {grid_report, e};
    int memo = n >= GRID_MEMO_MIN ? GRID_MEMO_LEVEL : 0;
    int rc = basin_hop_grid_fill(g, req, memo, e->cfg.basin_threads, &sink, cancel, 0);
    if (rc == 0)
        hop_grid_settle(g); /* the engine looks up every impact */
    return rc;
}

static void grid_clear(void *res) { hop_grid_free(res); }

int engine_jobs_start(struct engine *e)
{
    if (!e->cfg.find_attractors)
        return 0;
    struct engine_job aj = {.req_size = sizeof(struct model_params),
                            .res_size = sizeof(struct attr_set),
                            .run = attr_run, .ready = results_ready, .ctx = e};
    if (engine_worker_start(&e->attr_worker, &aj) != 0)
        return -1;
    e->attr_want = engine_worker_request(&e->attr_worker, &e->cfg.p);
    if (e->cfg.basin_grid > 0 && !e->cfg.hop_off) {
        struct engine_job gj = {.req_size = sizeof(struct attr_set),
                                .res_size = sizeof(struct hop_grid),
                                .run = grid_run, .clear = grid_clear, .ready = results_ready,
                                .ctx = e, .lowest_priority = 1};
        if (engine_worker_start(&e->grid_worker, &gj) != 0) {
            engine_worker_stop(&e->attr_worker);
            return -1;
        }
    }
    return 0;
}

void engine_jobs_stop(struct engine *e)
{
    engine_worker_stop(&e->grid_worker);
    engine_worker_stop(&e->attr_worker);
}

/* Forgets the grid and cancels any fill; want = 1 asks for a grid of the
 * current attractors. */
static void request_grid(struct engine *e, int want)
{
    if (e->grid_ok) {
        engine_traj_set_grid(&e->t, 0);
        hop_grid_free(&e->grid);
        e->grid_ok = 0;
    }
    if (!e->grid_worker.started)
        return;
    if (want) {
        atomic_store(&e->grid_done, 0);
        atomic_store(&e->grid_total, 0);
        e->grid_want = engine_worker_request(&e->grid_worker, e->attrs);
    } else {
        engine_worker_cancel(&e->grid_worker);
        e->grid_want = 0;
    }
}

void engine_request_attrs(struct engine *e)
{
    int had = e->attr_ok;
    e->attr_ok = 0;
    engine_traj_set_attrs(&e->t, 0);
    request_grid(e, 0);
    if (e->attr_worker.started)
        e->attr_want = engine_worker_request(&e->attr_worker, &e->t.o.p);
    if (had || e->attr_worker.started)
        engine_pub_attrs(&e->pub, 0);
}

void engine_collect(struct engine *e)
{
    if (e->attr_worker.started && engine_worker_take(&e->attr_worker, e->attr_want, e->attrs)) {
        e->attr_ok = 1;
        engine_traj_set_attrs(&e->t, e->attrs);
        engine_pub_attrs(&e->pub, e->attrs);
        if (e->cfg.basin_grid > 0 && !e->cfg.hop_off)
            request_grid(e, 1);
    }
    if (e->grid_worker.started && engine_worker_take(&e->grid_worker, e->grid_want, &e->grid)) {
        e->grid_ok = 1;
        engine_traj_set_grid(&e->t, &e->grid);
        e->dirty = 1;
    }
}
