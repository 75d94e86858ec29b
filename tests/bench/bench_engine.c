/* bench_engine.c: the live engine and the bifurcation job (figures, not
 * tests).
 *
 *   engine_throughput   impacts/s of the engine flat out while this thread
 *                       syncs at 60 Hz into a view (as the UI does when
 *                       drawing), against headless orbit_advance measured in
 *                       the same run (without Lyapunov, as `rattle orbit`,
 *                       and with it, as the engine runs); medians of
 *                       interleaved rounds, so machine load hits both alike.
 *                       Target: ratio >= 0.70.  Also per CPU second (the
 *                       engine process's CPU time, the headless thread's),
 *                       which a busy shared machine does not skew.
 *   engine_cpu_paused   process CPU time over wall time while the engine is
 *                       paused and the UI thread sleeps in poll() on the
 *                       wake fd.  Target <= 1%.  Also at a crawl (5/s).
 *   engine_step_cost    the per-impact path alone, on this thread: engine_step
 *                       (labels, hop tracker, histogram bin, Lyapunov fill) at
 *                       alpha 1.985, sigma 0.01, with and without hop tracking,
 *                       against orbit_advance with the Lyapunov estimate;
 *                       thread CPU time, interleaved rounds, medians.
 *   bifurcation_job     400 columns (the defaults) with 1 and 2 threads.
 */
#include <poll.h>
#include <stdio.h>
#include <time.h>

#include "benchlib.h"
#include "bifurcation.h"
#include "engine.h"
#include "orbit.h"

#define ROUNDS 3
#define RUN_SECONDS 1.0

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_now(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

/* Headless impacts per second on the paper's attractor, over ~RUN_SECONDS;
 * *per_cpu gets impacts per second of this thread's CPU time. */
static double headless_ips(int lyapunov, double *per_cpu)
{
    struct model_params p = model_paper_params();
    struct orbit o;
    orbit_init(&o, &p, 0, 1, 0, MODEL_DEFAULT_S0, MODEL_DEFAULT_V0, MODEL_DEFAULT_TAU0, lyapunov);
    struct orbit_impact im;
    for (int i = 0; i < 20000; i++) /* onto the attractor */
        orbit_advance(&o, &im);
    uint64_t n = 0;
    double t0 = bench_now(), c0 = clock_s(CLOCK_THREAD_CPUTIME_ID), t;
    do {
        for (int i = 0; i < 10000; i++)
            orbit_advance(&o, &im);
        n += 10000;
        t = bench_now();
    } while (t - t0 < RUN_SECONDS);
    *per_cpu = (double)n / (clock_s(CLOCK_THREAD_CPUTIME_ID) - c0);
    return (double)n / (t - t0);
}

/* The engine flat out, synced at 60 Hz into a 64k view; impacts/s, the
 * largest sync time (ms) seen, and impacts per second of the whole
 * process's CPU time (engine, syncing thread, idle attractor worker). */
static double engine_ips(double *max_sync_ms, double *per_cpu)
{
    struct engine_config c;
    engine_default_config(&c);
    struct engine *e = engine_create(&c, 0);
    struct engine_view v;
    engine_view_init(&v, ENGINE_RING_DEFAULT);
    struct timespec frame = {0, 16666667L};
    /* warm up onto the attractor (and let attr_find finish) */
    double t0 = bench_now();
    while (bench_now() - t0 < 0.2) {
        nanosleep(&frame, 0);
        engine_sync(e, &v);
    }
    uint64_t n0 = v.status.total;
    double s0 = bench_now(), worst = 0, c0 = cpu_now();
    double s1 = s0;
    while (s1 - s0 < RUN_SECONDS) {
        nanosleep(&frame, 0);
        double a = bench_now();
        engine_sync(e, &v);
        double b = bench_now();
        if (b - a > worst)
            worst = b - a;
        s1 = b;
    }
    uint64_t n1 = v.status.total;
    *per_cpu = (double)(n1 - n0) / (cpu_now() - c0);
    engine_view_free(&v);
    engine_destroy(e);
    *max_sync_ms = 1e3 * worst;
    return (double)(n1 - n0) / (s1 - s0);
}

BENCH(engine_throughput)
{
    double h[ROUNDS], hl[ROUNDS], en[ROUNDS], sync[ROUNDS], ratio[ROUNDS];
    double hc[ROUNDS], hlc[ROUNDS], ec[ROUNDS], cratio[ROUNDS];
    for (int r = 0; r < ROUNDS; r++) {
        h[r] = headless_ips(0, &hc[r]);
        en[r] = engine_ips(&sync[r], &ec[r]);
        hl[r] = headless_ips(1, &hlc[r]);
        ratio[r] = en[r] / h[r];
        cratio[r] = ec[r] / hc[r];
    }
    double mhl = bench_median(hl, ROUNDS), me = bench_median(en, ROUNDS);
    bench_report("headless orbit_advance (no Lyapunov)", bench_median(h, ROUNDS) / 1e6,
                 "Mimpacts/s", "as rattle orbit");
    bench_report("headless orbit_advance (with Lyapunov)", mhl / 1e6, "Mimpacts/s",
                 "the engine's work");
    bench_report("engine flat out, synced at 60 Hz", me / 1e6, "Mimpacts/s", "view of 65536");
    bench_report("engine / headless (wall clock)", bench_median(ratio, ROUNDS), "ratio",
                 "target >= 0.70");
    bench_report("engine / headless (per CPU second)", bench_median(cratio, ROUNDS), "ratio",
                 "load-independent");
    bench_report("engine / headless with Lyapunov (per CPU s)",
                 bench_median(ec, ROUNDS) / bench_median(hlc, ROUNDS), "ratio",
                 "bookkeeping + sync cost");
    bench_report("slowest engine_sync (64k view)", bench_median(sync, ROUNDS), "ms",
                 "median of rounds");
}

/* CPU share of the whole process over one second of an idle UI. */
static double idle_cpu(const struct engine_config *c)
{
    struct engine *e = engine_create(c, 0);
    struct engine_view v;
    engine_view_init(&v, ENGINE_RING_DEFAULT);
    engine_barrier(e);
    engine_sync(e, &v);
    struct timespec settle = {0, 200000000L};
    nanosleep(&settle, 0); /* attr_find done */
    engine_sync(e, &v);
    double w0 = bench_now(), c0 = cpu_now();
    while (bench_now() - w0 < RUN_SECONDS) {
        struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
        poll(&pf, 1, 100);
        engine_sync(e, &v);
    }
    double pct = 100 * (cpu_now() - c0) / (bench_now() - w0);
    engine_view_free(&v);
    engine_destroy(e);
    return pct;
}

BENCH(engine_cpu_paused)
{
    struct engine_config c;
    engine_default_config(&c);
    c.paused = 1;
    bench_report("CPU while paused (engine + UI poll)", idle_cpu(&c), "%", "target <= 1%");
    c.paused = 0;
    c.speed = 5;
    bench_report("CPU at a crawl (5 impacts/s)", idle_cpu(&c), "%", "");
}

static double thread_cpu(void) { return clock_s(CLOCK_THREAD_CPUTIME_ID); }

#define STEP_IMPACTS 200000

/* ns of thread CPU per impact: orbit_advance (mode 0) or engine_step with
 * hop tracking (1) or without (2), after 20000 impacts onto the attractor. */
static double step_ns(int mode, const struct attr_set *set)
{
    struct engine_config c;
    engine_default_config(&c);
    c.sigma = 0.01;
    c.hop_off = mode == 2;
    engine_config_check(&c, 0);
    struct engine_traj t;
    engine_traj_init(&t, &c);
    engine_traj_set_attrs(&t, set);
    struct engine_impact x;
    struct orbit_impact im;
    uint32_t bin;
    for (int i = 0; i < 20000; i++)
        engine_step(&t, &x, &bin);
    double c0 = thread_cpu();
    for (int i = 0; i < STEP_IMPACTS; i++)
        if (mode == 0)
            orbit_advance(&t.o, &im);
        else
            engine_step(&t, &x, &bin);
    return 1e9 * (thread_cpu() - c0) / STEP_IMPACTS;
}

BENCH(engine_step_cost)
{
    struct engine_config c;
    engine_default_config(&c);
    struct attr_config ac = engine_attr_config(&c);
    static struct attr_set set;
    if (attr_find(&c.p, &ac, &set) != 0)
        return;
    enum { R = 5 };
    double o[R], hop[R], off[R];
    for (int r = 0; r < R; r++) {
        o[r] = step_ns(0, &set);
        hop[r] = step_ns(1, &set);
        off[r] = step_ns(2, &set);
    }
    double mo = bench_median(o, R), mh = bench_median(hop, R), mf = bench_median(off, R);
    char note[96];
    bench_report("orbit_advance with Lyapunov (thread CPU)", mo, "ns/impact", "baseline");
    snprintf(note, sizeof note, "%.1f%% over orbit_advance", 100 * (mf / mo - 1));
    bench_report("engine_step, no hop tracking", mf, "ns/impact", note);
    snprintf(note, sizeof note, "%.1f%% over no hop tracking", 100 * (mh / mf - 1));
    bench_report("engine_step, hop tracking", mh, "ns/impact", note);
}

static double bif_time(int threads)
{
    struct bif_config c;
    bif_default_config(&c);
    struct bif *b = bif_create(&c, 0);
    double t0 = bench_now();
    bif_run(b, threads, 0, 0);
    double t = bench_now() - t0;
    bif_free(b);
    return t;
}

BENCH(bifurcation_job)
{
    double t1[ROUNDS], t2[ROUNDS];
    for (int r = 0; r < ROUNDS; r++) {
        t1[r] = bif_time(1);
        t2[r] = bif_time(2);
    }
    double m1 = bench_median(t1, ROUNDS), m2 = bench_median(t2, ROUNDS);
    bench_report("bifurcation 400 columns, 1 thread", 1e3 * m1, "ms", "2000 + 300 impacts each");
    bench_report("bifurcation 400 columns, 2 threads", 1e3 * m2, "ms", "");
    bench_report("speed-up 2 threads", m1 / m2, "x", "");
}
