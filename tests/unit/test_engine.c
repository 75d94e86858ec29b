/* test_engine.c: the live engine (include/engine.h).  Every case name
 * contains "engine", so the suite also runs them under ThreadSanitizer.
 * No timing assertions: waits are for conditions, with generous timeouts,
 * and "nothing changes" is only checked after a barrier has made it
 * deterministic (a paused engine). */
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engine.h"
#include "orbit.h"
#include "testlib.h"

#define WAIT_TIMEOUT 60.0 /* s: only ever reached when something is broken */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_ms(int ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, 0);
}

static struct engine *start(struct engine_config *c)
{
    const char *err = 0;
    struct engine *e = engine_create(c, &err);
    CHECK_MSG(e != 0, "engine_create failed: %s", err ? err : "?");
    return e;
}

static int send_cmd(struct engine *e, enum engine_cmd_kind k, double x0, double x1,
                    double x2, uint64_t u)
{
    struct engine_cmd c = {.kind = k, .x = {x0, x1, x2}, .u = u};
    return engine_send(e, &c);
}

static int send0(struct engine *e, enum engine_cmd_kind k) { return send_cmd(e, k, 0, 0, 0, 0); }

/* Syncs (sleeping on the wake fd) until pred(v) holds; 0 on timeout. */
static int wait_for(struct engine *e, struct engine_view *v,
                    int (*pred)(const struct engine_view *, void *), void *arg)
{
    double t0 = now_s();
    for (;;) {
        engine_sync(e, v);
        if (pred(v, arg))
            return 1;
        if (now_s() - t0 > WAIT_TIMEOUT)
            return 0;
        struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
        poll(&pf, 1, 20);
    }
}

static int total_at_least(const struct engine_view *v, void *arg)
{
    return v->total >= *(const uint64_t *)arg;
}

static int n_at_least(const struct engine_view *v, void *arg)
{
    return v->n >= *(const uint64_t *)arg;
}

static const struct engine_impact *ring_at(const struct engine_view *v, int i)
{
    return &v->ring[(v->head + i) % v->cap];
}

static void base_config(struct engine_config *c)
{
    engine_default_config(c);
    c->find_attractors = 0;
}

/* ------------------------------------------------------------------ */

TEST(engine_trajectory_matches_orbit_under_commands)
{
    enum { N = 3000 };
    struct engine_config c;
    base_config(&c);
    c.sigma = 0.01;
    c.seed = 42;
    c.paused = 1;
    c.speed = 20000; /* paced, so the first N stay in the ring under any load */
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 1 << 16);

    struct orbit ref;
    CHECK_INT(orbit_init(&ref, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0), 0);
    struct orbit_impact im;

    /* phase 1: speed changes while running; the first N impacts, contiguous */
    CHECK_INT(send0(e, ENGINE_RESUME), 0);
    static const double speeds[] = {10000, 20000, 40000, 15000};
    uint64_t want = N;
    double t0 = now_s();
    for (int i = 0; !n_at_least(&v, &want) && now_s() - t0 < WAIT_TIMEOUT; i++) {
        send_cmd(e, ENGINE_SET_SPEED, speeds[i % 4], 0, 0, 0);
        engine_sync(e, &v);
        sleep_ms(2);
    }
    CHECK_INT(send0(e, ENGINE_PAUSE), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(v.paused);
    CHECK(v.count >= N);
    CHECK_INT(v.epoch, 0);
    int bad = 0;
    for (int i = 0; i < v.count && i < N; i++) {
        const struct engine_impact *x = ring_at(&v, i);
        orbit_advance(&ref, &im);
        if (x->n != im.n || x->tau_mod != im.tau_mod || x->v != im.v ||
            x->alpha_eff != im.alpha_eff || x->wall != im.wall || x->delta != im.delta)
            bad++;
    }
    CHECK_INT(bad, 0);

    /* phase 2: flat out with clears and speed changes; whatever the view
     * holds at the end is a contiguous piece of the same trajectory */
    CHECK_INT(send_cmd(e, ENGINE_SET_SPEED, ENGINE_SPEED_MAX, 0, 0, 0), 0);
    CHECK_INT(send0(e, ENGINE_RESUME), 0);
    for (int i = 0; i < 40; i++) {
        send0(e, i % 7 == 3 ? ENGINE_CLEAR : ENGINE_SET_SPEED);
        engine_sync(e, &v);
        sleep_ms(1);
    }
    CHECK_INT(send0(e, ENGINE_PAUSE), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.epoch, 0);
    CHECK(v.count > 0);
    bad = 0;
    int checked = 0;
    uint64_t prev = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = ring_at(&v, i);
        if (i > 0 && x->n != prev + 1)
            bad++;
        prev = x->n;
        while (ref.n < x->n && orbit_advance(&ref, &im) <= MAP_STUCK)
            ;
        if (ref.n != x->n || x->tau_mod != im.tau_mod || x->v != im.v)
            bad++;
        checked++;
    }
    CHECK_INT(bad, 0);
    CHECK(checked > 0);
    /* the newest impact is the status' impact count */
    CHECK_INT(ring_at(&v, v.count - 1)->n, v.n);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_pause_stops_the_counter)
{
    struct engine_config c;
    base_config(&c);
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 1024);
    uint64_t want = 1000;
    CHECK(wait_for(e, &v, total_at_least, &want));
    CHECK_INT(send0(e, ENGINE_PAUSE), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    uint64_t n1 = v.total, g1 = v.generation;
    CHECK(v.paused);
    CHECK(v.ips == 0);
    sleep_ms(50);
    engine_sync(e, &v);
    CHECK_INT(v.total, n1);
    CHECK_INT(v.generation, g1);
    /* unrelated commands while paused do not advance it either */
    send_cmd(e, ENGINE_SET_SPEED, 100, 0, 0, 0);
    send0(e, ENGINE_CLEAR);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.total, n1);
    CHECK_INT(v.count, 0);
    /* toggle resumes */
    CHECK_INT(send_cmd(e, ENGINE_SET_SPEED, ENGINE_SPEED_MAX, 0, 0, 0), 0);
    CHECK_INT(send0(e, ENGINE_TOGGLE_PAUSE), 0);
    want = n1 + 100;
    CHECK(wait_for(e, &v, total_at_least, &want));
    CHECK(!v.paused);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_step_advances_exactly_one)
{
    struct engine_config c;
    base_config(&c);
    c.paused = 1;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 64);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.total, 0);
    CHECK_INT(send0(e, ENGINE_STEP), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.total, 1);
    CHECK_INT(v.n, 1);
    CHECK_INT(v.count, 1);
    for (int i = 0; i < 5; i++)
        CHECK_INT(send0(e, ENGINE_STEP), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.total, 6);
    CHECK_INT(v.count, 6);
    CHECK(v.paused);
    /* a step from a running engine pauses it first, then steps once */
    CHECK_INT(send0(e, ENGINE_RESUME), 0);
    uint64_t want = 200;
    CHECK(wait_for(e, &v, total_at_least, &want));
    CHECK_INT(send0(e, ENGINE_STEP), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    uint64_t n1 = v.total;
    CHECK(v.paused);
    CHECK_INT(send0(e, ENGINE_STEP), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.total, n1 + 1);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_set_alpha_starts_an_epoch)
{
    struct engine_config c;
    base_config(&c);
    c.paused = 1;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 64);
    for (int i = 0; i < 4; i++)
        send0(e, ENGINE_STEP);
    CHECK_INT(send_cmd(e, ENGINE_SET_ALPHA, 1.95, 0, 0, 0), 0);
    for (int i = 0; i < 3; i++)
        send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.count, 7);
    CHECK_INT(v.epoch, 1);
    CHECK(v.p.alpha == 1.95);
    CHECK_INT(v.n, 3);
    CHECK_INT(v.total, 7);
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = ring_at(&v, i);
        if (i < 4) {
            CHECK_INT(x->epoch, 0);
            CHECK_INT(x->n, i + 1);
            CHECK(x->alpha_eff == 1.985);
        } else {
            CHECK_INT(x->epoch, 1);
            CHECK_INT(x->n, i - 3);
            CHECK(x->alpha_eff == 1.95);
        }
    }
    /* the trajectory continued: the same as an orbit nudged after 4 impacts */
    struct orbit ref;
    struct orbit_impact im;
    orbit_init(&ref, &c.p, 0, c.seed, 0, c.s0, c.v0, c.tau0, 0);
    for (int i = 0; i < 7; i++) {
        if (i == 4)
            orbit_set_alpha(&ref, 1.95);
        orbit_advance(&ref, &im);
        CHECK(ring_at(&v, i)->tau_mod == im.tau_mod);
    }
    /* the other nudges start epochs too, and sigma reaches the flights */
    CHECK_INT(send_cmd(e, ENGINE_SET_SIGMA, 0.05, 0, 0, 0), 0);
    CHECK_INT(send_cmd(e, ENGINE_SET_BETA, 0.11, 0, 0, 0), 0);
    CHECK_INT(send_cmd(e, ENGINE_SET_GAMMA, 0.09, 0, 0, 0), 0);
    CHECK_INT(send_cmd(e, ENGINE_SET_R, 0.9, 0, 0, 0), 0);
    send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.epoch, 5);
    CHECK(v.sigma == 0.05 && v.p.beta == 0.11 && v.p.gamma == 0.09 && v.p.r == 0.9);
    const struct engine_impact *last = ring_at(&v, v.count - 1);
    CHECK_INT(last->epoch, 5);
    CHECK_INT(last->n, 1);
    CHECK(last->alpha_eff != 1.95);
    CHECK(fabs(last->alpha_eff / 1.95 - 1) < 0.05);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_reset_seed_and_ic_restart)
{
    struct engine_config c;
    base_config(&c);
    c.paused = 1;
    c.sigma = 0.02;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 256);
    for (int i = 0; i < 30; i++)
        send0(e, ENGINE_STEP);
    CHECK_INT(send0(e, ENGINE_RESET), 0);
    for (int i = 0; i < 10; i++)
        send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.epoch, 1);
    CHECK_INT(v.n, 10);
    CHECK_INT(v.count, 40);
    struct orbit ref;
    struct orbit_impact im;
    orbit_init(&ref, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0);
    for (int i = 0; i < 10; i++) {
        orbit_advance(&ref, &im);
        const struct engine_impact *x = ring_at(&v, 30 + i);
        CHECK(x->tau_mod == im.tau_mod && x->v == im.v);
        CHECK(x->tau_mod == ring_at(&v, i)->tau_mod); /* the same start again */
        CHECK_INT(x->n, i + 1);
    }
    /* a new seed: the orbit of that seed from the ic */
    CHECK_INT(send_cmd(e, ENGINE_SET_SEED, 0, 0, 0, 777), 0);
    for (int i = 0; i < 5; i++)
        send0(e, ENGINE_STEP);
    /* a new initial condition: from there, with the new seed */
    CHECK_INT(send_cmd(e, ENGINE_SET_IC, -0.25, 0.3, 2.0, 0), 0);
    for (int i = 0; i < 5; i++)
        send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.epoch, 3);
    CHECK_INT(v.seed, 777);
    CHECK(v.s0 == -0.25 && v.v0 == 0.3 && v.tau0 == 2.0);
    orbit_init(&ref, &c.p, c.sigma, 777, 0, c.s0, c.v0, c.tau0, 0);
    for (int i = 0; i < 5; i++) {
        orbit_advance(&ref, &im);
        CHECK(ring_at(&v, 40 + i)->tau_mod == im.tau_mod);
    }
    orbit_init(&ref, &c.p, c.sigma, 777, 0, -0.25, 0.3, 2.0, 0);
    for (int i = 0; i < 5; i++) {
        orbit_advance(&ref, &im);
        CHECK(ring_at(&v, 45 + i)->tau_mod == im.tau_mod);
        CHECK_INT(ring_at(&v, 45 + i)->epoch, 3);
    }
    engine_view_free(&v);
    engine_destroy(e);
}

/* ---- a stream of random commands from one thread, syncs from another ---- */

struct stream_arg {
    struct engine *e;
    int sent, full, refused; /* read after the join */
    atomic_int finished;
};

static void *command_stream(void *arg)
{
    struct stream_arg *a = arg;
    struct rng g;
    rng_seed(&g, 5, 0);
    for (int i = 0; i < 1500; i++) {
        struct engine_cmd c = {0};
        double u = rng_uniform(&g);
        switch (rng_next(&g) % 15) {
        case 0: c.kind = ENGINE_SET_ALPHA; c.x[0] = 1.9 + 0.15 * u; break;
        case 1: c.kind = ENGINE_SET_BETA; c.x[0] = 0.09 + 0.02 * u; break;
        case 2: c.kind = ENGINE_SET_GAMMA; c.x[0] = 0.09 + 0.02 * u; break;
        case 3: c.kind = ENGINE_SET_R; c.x[0] = 0.93 + 0.04 * u; break;
        case 4: c.kind = ENGINE_SET_SIGMA; c.x[0] = 0.05 * u; break;
        case 5: c.kind = ENGINE_SET_SEED; c.u = rng_next(&g); break;
        case 6: c.kind = ENGINE_SET_IC; c.x[0] = -u; c.x[1] = 2 * u - 1; c.x[2] = 6 * u; break;
        case 7: c.kind = ENGINE_PAUSE; break;
        case 8: c.kind = ENGINE_RESUME; break;
        case 9: c.kind = ENGINE_TOGGLE_PAUSE; break;
        case 10: c.kind = ENGINE_STEP; break;
        case 11: c.kind = ENGINE_RESET; break;
        case 12: c.kind = ENGINE_CLEAR; break;
        case 13: c.kind = ENGINE_SET_SPEED; c.x[0] = u < 0.5 ? 0 : 1e5 * u; break;
        default: c.kind = ENGINE_SET_R; c.x[0] = 1.5; break; /* refused */
        }
        int rc = engine_send(a->e, &c);
        if (rc == 0)
            a->sent++;
        else if (rc == -1)
            a->full++;
        else
            a->refused++;
        if (i % 16 == 0)
            sleep_ms(1);
    }
    atomic_store(&a->finished, 1);
    return 0;
}

TEST(engine_random_commands_while_syncing)
{
    struct engine_config c;
    engine_default_config(&c);
    c.attr_samples = 12; /* the attractor worker runs, but briefly */
    c.attr_max_impacts = 1500;
    c.ring_capacity = 4096;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 1000);
    struct stream_arg a = {.e = e};
    pthread_t t;
    CHECK_INT(pthread_create(&t, 0, command_stream, &a), 0);
    int syncs = 0;
    double t0 = now_s();
    /* sync until the stream ends (its last command has been queued) */
    for (;;) {
        struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
        poll(&pf, 1, 5);
        syncs += engine_sync(e, &v);
        if (v.count > v.cap || v.count < 0)
            break;
        if (atomic_load(&a.finished) || now_s() - t0 > WAIT_TIMEOUT)
            break;
    }
    pthread_join(t, 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(syncs > 0);
    CHECK(v.count >= 0 && v.count <= v.cap);
    CHECK(a.refused > 0);
    CHECK(a.sent > 0);
    /* within the view, epochs never go back and an epoch's impact numbers
     * increase (a clear may leave a gap) */
    int bad = 0;
    for (int i = 1; i < v.count; i++) {
        const struct engine_impact *x = ring_at(&v, i), *y = ring_at(&v, i - 1);
        if (x->epoch < y->epoch || (x->epoch == y->epoch && x->n <= y->n))
            bad++;
    }
    CHECK_INT(bad, 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_destroy_while_running_joins)
{
    for (int round = 0; round < 3; round++) {
        struct engine_config c;
        engine_default_config(&c); /* attractor worker on, at alpha 1.985 */
        c.attr_samples = 40;
        c.paused = round == 2;
        struct engine *e = start(&c);
        if (!e)
            return;
        struct engine_view v;
        engine_view_init(&v, 128);
        if (round == 0) {
            uint64_t want = 500;
            CHECK(wait_for(e, &v, total_at_least, &want));
        }
        if (round == 1)
            engine_test_hold(e, 1); /* even a held engine quits */
        engine_destroy(e);
        engine_view_free(&v);
    }
}

TEST(engine_full_queue_returns_minus_one)
{
    struct engine_config c;
    base_config(&c);
    struct engine *e = start(&c);
    if (!e)
        return;
    engine_test_hold(e, 1);
    int ok = 0;
    for (int i = 0; i < ENGINE_QUEUE_CAP; i++)
        ok += send_cmd(e, ENGINE_SET_SPEED, 1000 + i, 0, 0, 0) == 0;
    CHECK_INT(ok, ENGINE_QUEUE_CAP);
    CHECK_INT(send_cmd(e, ENGINE_SET_SPEED, 5, 0, 0, 0), -1);
    CHECK_INT(send0(e, ENGINE_PAUSE), -1);
    engine_test_hold(e, 0);
    engine_barrier(e);
    struct engine_view v;
    engine_view_init(&v, 16);
    engine_sync(e, &v);
    CHECK(v.speed == 1000 + ENGINE_QUEUE_CAP - 1); /* all applied, in order */
    CHECK_INT(send0(e, ENGINE_PAUSE), 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_refuses_bad_values_and_config)
{
    struct engine_config c;
    base_config(&c);
    const char *err = 0;
    c.p.r = 1.0;
    CHECK(engine_create(&c, &err) == 0);
    CHECK(err != 0);
    base_config(&c);
    c.s0 = 0.5;
    CHECK(engine_create(&c, 0) == 0);
    base_config(&c);
    c.paused = 1;
    struct engine *e = start(&c);
    if (!e)
        return;
    CHECK_INT(send_cmd(e, ENGINE_SET_ALPHA, -1, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_BETA, 0, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_R, 1, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_SIGMA, 1, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_GAMMA, (double)NAN, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_IC, 0.1, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_SPEED, -3, 0, 0, 0), -2);
    CHECK_INT(engine_set_hist_range(e, 1, 1), -2);
    CHECK_INT(engine_set_hist_range(e, 0, (double)INFINITY), -2);
    CHECK_INT(send_cmd(e, (enum engine_cmd_kind)999, 0, 0, 0, 0), -2);
    CHECK_INT(send_cmd(e, ENGINE_SET_SPEED, 0.2, 0, 0, 0), 0);
    engine_barrier(e);
    struct engine_view v;
    engine_view_init(&v, 4);
    engine_sync(e, &v);
    CHECK(v.p.alpha == 1.985 && v.p.r == 0.95);
    CHECK(v.speed == ENGINE_SPEED_MIN); /* below 1 per second is raised */
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_wake_fd_and_generation)
{
    struct engine_config c;
    base_config(&c);
    c.paused = 1;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 8);
    engine_barrier(e);
    CHECK_INT(engine_sync(e, &v), 1);
    CHECK_INT(engine_sync(e, &v), 0); /* nothing new */
    struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
    CHECK_INT(poll(&pf, 1, 0), 0);   /* drained, and a paused engine is quiet */
    send0(e, ENGINE_STEP);
    engine_barrier(e);
    CHECK_INT(poll(&pf, 1, 0), 1);
    uint64_t g = v.generation;
    CHECK_INT(engine_sync(e, &v), 1);
    CHECK(v.generation != g);
    CHECK_INT(poll(&pf, 1, 0), 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_small_view_keeps_the_newest)
{
    struct engine_config c;
    base_config(&c);
    c.ring_capacity = 500;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 10);
    uint64_t want = 5000;
    CHECK(wait_for(e, &v, total_at_least, &want));
    send0(e, ENGINE_PAUSE);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.count, 10);
    CHECK(v.missed > 0);
    for (int i = 1; i < v.count; i++)
        CHECK_INT(ring_at(&v, i)->n, ring_at(&v, i - 1)->n + 1);
    CHECK_INT(ring_at(&v, 9)->n, v.n);
    /* a view bigger than the engine's ring gets at most the ring */
    struct engine_view big;
    engine_view_init(&big, 2000);
    engine_sync(e, &big);
    CHECK_INT(big.count, 500);
    CHECK_INT(ring_at(&big, 499)->n, v.n);
    engine_view_free(&big);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_histogram_lyapunov_and_identity)
{
    struct engine_config c;
    base_config(&c);
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 16);
    uint64_t want = 20000;
    CHECK(wait_for(e, &v, total_at_least, &want));
    send0(e, ENGINE_PAUSE);
    engine_barrier(e);
    engine_sync(e, &v);
    uint64_t sum = 0;
    uint32_t mx = 0;
    for (int i = 0; i < ENGINE_HIST_W * ENGINE_HIST_H; i++) {
        sum += v.hist[i];
        mx = v.hist[i] > mx ? v.hist[i] : mx;
    }
    CHECK_INT(sum, v.hist_total);
    CHECK_INT(v.hist_total + v.hist_outside, v.n);
    CHECK_INT(mx, v.hist_max);
    CHECK_INT(v.hist_outside, 0);
    CHECK(v.hist_vmin == ENGINE_HIST_VMIN && v.hist_vmax == ENGINE_HIST_VMAX);
    /* the area identity: lambda1 + lambda2 = 2 ln r - beta <Delta> up to a
     * telescoping term O(1/n) */
    CHECK(isfinite(v.lyap[0]) && isfinite(v.identity));
    CHECK_NEAR(v.lyap[0] + v.lyap[1], v.identity, 1e-2);
    CHECK(v.lyap[0] < 0); /* on a stable cycle at alpha 1.985 */
    /* a narrower range counts impacts outside it; clear empties all */
    CHECK_INT(engine_set_hist_range(e, -0.1, 0.1), 0);
    send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(v.hist_vmin == -0.1 && v.hist_vmax == 0.1);
    CHECK_INT(v.hist_total + v.hist_outside, 1);
    CHECK_INT(send0(e, ENGINE_CLEAR), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.count, 0);
    CHECK_INT(v.hist_total + v.hist_outside, 0);
    /* a new epoch empties the histogram and restarts the estimates */
    send_cmd(e, ENGINE_SET_ALPHA, 1.95, 0, 0, 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(isnan(v.lyap[0])); /* no Jacobian step counted yet */
    CHECK_INT(v.n, 0);
    send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.hist_total + v.hist_outside, 1);
    CHECK(isfinite(v.lyap[0]));
    engine_view_free(&v);
    engine_destroy(e);
}

static int labelled(const struct engine_view *v, void *arg)
{
    (void)arg;
    return v->attr_ready && v->count > 0 && ring_at(v, v->count - 1)->label >= 0;
}

static int attrs_for(const struct engine_view *v, void *arg)
{
    return v->attr_ready && v->attrs.p.alpha == *(const double *)arg;
}

TEST(engine_labels_from_the_attractor_worker)
{
    struct engine_config c;
    engine_default_config(&c);
    c.speed = 50000; /* paced: the worker gets the other core */
    c.attr_samples = 30;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 4096);
    CHECK(wait_for(e, &v, labelled, 0));
    CHECK_INT(v.attrs.n, 2); /* A and B at alpha 1.985 */
    CHECK(v.label_tol == ENGINE_LABEL_TOL);
    /* every labelled impact is within the tolerance of its attractor */
    int bad = 0, lab = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = ring_at(&v, i);
        if (x->label < 0)
            continue;
        lab++;
        struct map_state ms = {.phase = x->tau_mod, .s = x->wall, .v = x->v};
        if (attr_proximity(&v.attrs, &ms, v.label_tol) != x->label)
            bad++;
    }
    CHECK(lab > 0);
    CHECK_INT(bad, 0);
    CHECK(v.current_label == 0 || v.current_label == 1);
    /* the hop tracker runs on the same labels */
    CHECK(v.hop_ready);
    CHECK_INT(v.hop.nattr, 2);
    CHECK(v.hop.impacts > 0 && v.hop.impacts <= v.n);
    CHECK(v.hop.rule.tol == v.label_tol);
    double fsum = v.hop.transient_fraction + v.hop.time_fraction[0] + v.hop.time_fraction[1];
    CHECK_NEAR(fsum, 1.0, 1e-9);
    /* a quick change of alpha and back: the stale set is dropped, the
     * labels end up those of alpha 1.985 again */
    send_cmd(e, ENGINE_SET_ALPHA, 1.95, 0, 0, 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(!v.attr_ready || v.attrs.p.alpha == 1.95);
    send_cmd(e, ENGINE_SET_ALPHA, 1.985, 0, 0, 0);
    double want = 1.985;
    CHECK(wait_for(e, &v, attrs_for, &want));
    CHECK_INT(v.attrs.n, 2);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST(engine_paced_speed_runs)
{
    struct engine_config c;
    base_config(&c);
    c.speed = 300;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 64);
    uint64_t want = 30;
    CHECK(wait_for(e, &v, total_at_least, &want));
    CHECK(v.speed == 300);
    /* a slow crawl still applies commands at once */
    send_cmd(e, ENGINE_SET_SPEED, 2, 0, 0, 0);
    send0(e, ENGINE_PAUSE);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(v.paused && v.speed == 2);
    engine_view_free(&v);
    engine_destroy(e);
}

static int hopped(const struct engine_view *v, void *arg)
{
    (void)arg;
    return v->hop_ready && v->hop.hops >= 2;
}

TEST(engine_hop_statistics_with_noise)
{
    /* at sigma 0.02 the orbit hops between A and B within some 1e4 impacts */
    struct engine_config c;
    engine_default_config(&c);
    c.sigma = 0.02;
    c.attr_samples = 30;
    c.ring_capacity = 256;
    struct engine *e = start(&c);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 256);
    CHECK(wait_for(e, &v, hopped, 0));
    CHECK(v.hop.residences[0] + v.hop.residences[1] >= 1);
    /* a new epoch restarts the tracker */
    send_cmd(e, ENGINE_SET_SIGMA, 0.021, 0, 0, 0);
    for (int i = 0; i < 50; i++)
        send0(e, ENGINE_STEP);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK(v.hop_ready);
    CHECK_INT(v.hop.hops, 0);
    CHECK_INT(v.n, 50);
    CHECK_INT(v.hop.impacts, 50);
    engine_view_free(&v);
    engine_destroy(e);
}
