/* bench_engine_hop.c: the cost of live hop tracking and basin labels in
 * the engine (target: at most 5% of the engine's throughput).
 *
 *   engine_hop_cost   impacts per CPU-second of the engine thread's process
 *                     flat out at alpha 1.985, sigma 0.01 (the alternation
 *                     regime), synced at 60 Hz into a view as the UI does,
 *                     in three set-ups: hop_off (proximity labels
 *                     only), hop tracking on without a basin grid,
 *                     and hop tracking + basin labels from a ready grid
 *                     (2 x 96 x 96 cells here, to keep the fill short: the
 *                     lookup costs the same at 256).  Interleaved rounds,
 *                     medians; per CPU-second, so a busy shared machine
 *                     skews it less.  The grid fill itself is excluded (it
 *                     is done before the measurement starts).
 */
#include <poll.h>
#include <stdio.h>
#include <time.h>

#include "benchlib.h"
#include "engine.h"

#define ROUNDS 3
#define RUN_SECONDS 1.0
#define GRID 96

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Impacts per process CPU-second, flat out, for one set-up. */
static double run(int hop_off, int grid, double *wall_rate)
{
    struct engine_config c;
    engine_default_config(&c);
    c.sigma = 0.01;
    c.hop_off = hop_off;
    c.basin_grid = grid > 0 ? grid : -1;
    c.basin_threads = 2;
    c.paused = 0;     /* a paused engine holds the grid fill: crawl instead */
    c.speed = 1;
    struct engine *e = engine_create(&c, 0);
    struct engine_view v;
    engine_view_init(&v, ENGINE_RING_DEFAULT);
    struct timespec frame = {0, 16666667L};
    /* the attractors, and the grid if asked for, before measuring */
    double t0 = bench_now();
    while (bench_now() - t0 < 120) {
        engine_sync(e, &v);
        if (v.attr_ready && (grid <= 0 || v.status.basin_state == 2))
            break;
        nanosleep(&frame, 0);
    }
    struct engine_cmd go = {.kind = ENGINE_SET_SPEED, .x = {ENGINE_SPEED_MAX, 0, 0}};
    engine_send(e, &go);
    engine_barrier(e);
    engine_sync(e, &v);
    uint64_t n0 = v.status.total;
    double c0 = cpu_now(), s0 = bench_now();
    while (bench_now() - s0 < RUN_SECONDS) {
        nanosleep(&frame, 0);
        engine_sync(e, &v);
    }
    double cpu = cpu_now() - c0;
    uint64_t n = v.status.total - n0;
    *wall_rate = (double)n / (bench_now() - s0);
    engine_view_free(&v);
    engine_destroy(e);
    return (double)n / cpu;
}

BENCH(engine_hop_cost)
{
    double off[ROUNDS], hop[ROUNDS], both[ROUNDS], woff[ROUNDS], whop[ROUNDS], wboth[ROUNDS];
    for (int k = 0; k < ROUNDS; k++) {
        off[k] = run(1, 0, &woff[k]);
        hop[k] = run(0, 0, &whop[k]);
        both[k] = run(0, GRID, &wboth[k]);
    }
    double a = bench_median(off, ROUNDS), b = bench_median(hop, ROUNDS),
           c = bench_median(both, ROUNDS);
    char note[160];
    bench_report("engine, no hop tracking (impacts per CPU-s)", a, "/s", "");
    snprintf(note, sizeof note, "cost %.1f%% (target <= 5%%)", 100 * (1 - b / a));
    bench_report("engine, hop tracking (impacts per CPU-s)", b, "/s", note);
    snprintf(note, sizeof note, "cost %.1f%% (target <= 5%%)", 100 * (1 - c / a));
    bench_report("engine, hop tracking + basin labels (per CPU-s)", c, "/s", note);
    double wa = bench_median(woff, ROUNDS), wb = bench_median(whop, ROUNDS),
           wc = bench_median(wboth, ROUNDS);
    bench_report("engine, no hop tracking (impacts per wall s)", wa, "/s", "");
    snprintf(note, sizeof note, "cost %.1f%%", 100 * (1 - wb / wa));
    bench_report("engine, hop tracking (impacts per wall s)", wb, "/s", note);
    snprintf(note, sizeof note, "cost %.1f%%", 100 * (1 - wc / wa));
    bench_report("engine, hop + basin labels (impacts per wall s)", wc, "/s", note);
}
