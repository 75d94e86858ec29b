/* test_engine.c: the live engine (include/engine.h).  Every case name
 * contains "engine", so the suite also runs them under ThreadSanitizer.
 * No timing assertions: waits are for conditions, with generous timeouts,
 * and "nothing changes" is only checked after a barrier has made it
 * deterministic (a paused engine). */
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../src/engine/test_hook.h"
#include "engine.h"
#include "enginetest.h"
#include "hop.h"
#include "orbit.h"
#include "testlib.h"
#include "tui_feed.h"

/* ------------------------------------------------------------------ */

/* Advances ref to impact x->n of its epoch-0 trajectory; 1 if x is that impact. */
static int matches(struct orbit *ref, const struct engine_impact *x)
{
    struct orbit_impact im = {0};
    while (ref->n < x->n && orbit_advance(ref, &im) <= MAP_STUCK)
        ;
    return ref->n == x->n && x->tau_mod == im.tau_mod && x->v == im.v &&
           x->alpha_eff == im.alpha_eff && x->wall == im.wall && x->delta == im.delta;
}

TEST_THREADS(engine_trajectory_matches_orbit_under_commands)
{
    /* checked against orbit_advance on a second orbit of the same
     * (parameters, seed, ic): every impact the view holds, by number */
    enum { N = 3000 };
    struct engine_config c;
    et_base_config(&c);
    c.sigma = 0.01;
    c.seed = 42;
    c.paused = 1;
    c.speed = 20000;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, ENGINE_RING_DEFAULT);
    struct orbit ref;
    REQUIRE(orbit_init(&ref, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0) == 0);

    /* phase 1: speed changes while running */
    CHECK_INT(et_send0(e, ENGINE_RESUME), 0);
    static const double speeds[] = {10000, 20000, 40000, 15000};
    uint64_t want = N;
    double t0 = et_now();
    for (int i = 0; !et_n_at_least(&v, &want) && et_now() - t0 < ET_WAIT_TIMEOUT; i++) {
        et_send(e, ENGINE_SET_SPEED, speeds[i % 4], 0, 0, 0);
        engine_sync(e, &v);
        et_sleep_ms(2);
    }
    CHECK_INT(et_send0(e, ENGINE_PAUSE), 0);
    et_apply(e, &v);
    CHECK(v.status.paused);
    CHECK_INT(v.status.epoch, 0);
    REQUIRE(v.status.n >= N);
    /* the view holds the newest impacts, up to its capacity */
    uint64_t held = v.status.n < (uint64_t)v.cap ? v.status.n : (uint64_t)v.cap;
    REQUIRE(v.count == (int)held);
    int bad = 0;
    for (int i = 0; i < v.count; i++)
        bad += !matches(&ref, et_at(&v, i));
    CHECK_INT(bad, 0);

    /* phase 2: flat out with clears and speed changes; whatever the view
     * holds at the end is a contiguous piece of the same trajectory, and
     * 100 steps after the pause make sure it holds something */
    CHECK_INT(et_send(e, ENGINE_SET_SPEED, ENGINE_SPEED_MAX, 0, 0, 0), 0);
    CHECK_INT(et_send0(e, ENGINE_RESUME), 0);
    for (int i = 0; i < 40; i++) {
        et_send0(e, i % 7 == 3 ? ENGINE_CLEAR : ENGINE_SET_SPEED);
        engine_sync(e, &v);
        et_sleep_ms(1);
    }
    CHECK_INT(et_send0(e, ENGINE_PAUSE), 0);
    et_steps(e, &v, 100);
    CHECK_INT(v.status.epoch, 0);
    REQUIRE(v.count >= 100);
    bad = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
        if (i > 0 && x->n != et_at(&v, i - 1)->n + 1)
            bad++;
        bad += !matches(&ref, x);
    }
    CHECK_INT(bad, 0);
    /* the newest impact is the status' impact count */
    CHECK_INT(et_at(&v, v.count - 1)->n, v.status.n);
    engine_view_free(&v);
    engine_destroy(e);
}

/* The very first sync after engine_create, before the engine thread has
 * done anything, already carries the configured parameters: views never see
 * unset (zero) ones (a view would start a job with beta = 0).  The config's
 * values are the reference. */
TEST_THREADS(engine_first_sync_has_the_parameters)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    c.p.alpha = 1.97;
    c.p.beta = 0.125;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 64);
    CHECK(engine_sync(e, &v) == 1);
    CHECK(v.status.p.alpha == 1.97);
    CHECK(v.status.p.beta == 0.125);
    CHECK(v.status.p.r == c.p.r);
    CHECK(v.status.paused);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_pause_stops_the_counter)
{
    struct engine_config c;
    et_base_config(&c);
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 1024);
    uint64_t want = 1000;
    CHECK(et_wait_for(e, &v, et_total_at_least, &want));
    CHECK_INT(et_send0(e, ENGINE_PAUSE), 0);
    et_apply(e, &v);
    uint64_t n1 = v.status.total, g1 = v.generation;
    CHECK(v.status.paused);
    CHECK(v.status.ips == 0);
    et_sleep_ms(50);
    engine_sync(e, &v);
    CHECK_INT(v.status.total, n1);
    CHECK_INT(v.generation, g1);
    /* unrelated commands while paused do not advance it either */
    et_send(e, ENGINE_SET_SPEED, 100, 0, 0, 0);
    et_send0(e, ENGINE_CLEAR);
    et_apply(e, &v);
    CHECK_INT(v.status.total, n1);
    CHECK_INT(v.count, 0);
    /* toggle resumes */
    CHECK_INT(et_send(e, ENGINE_SET_SPEED, ENGINE_SPEED_MAX, 0, 0, 0), 0);
    CHECK_INT(et_send0(e, ENGINE_TOGGLE_PAUSE), 0);
    want = n1 + 100;
    CHECK(et_wait_for(e, &v, et_total_at_least, &want));
    CHECK(!v.status.paused);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_step_advances_exactly_one)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 64);
    et_apply(e, &v);
    CHECK_INT(v.status.total, 0);
    CHECK_INT(et_send0(e, ENGINE_STEP), 0);
    et_apply(e, &v);
    CHECK_INT(v.status.total, 1);
    CHECK_INT(v.status.n, 1);
    CHECK_INT(v.count, 1);
    for (int i = 0; i < 5; i++)
        CHECK_INT(et_send0(e, ENGINE_STEP), 0);
    et_apply(e, &v);
    CHECK_INT(v.status.total, 6);
    CHECK_INT(v.count, 6);
    CHECK(v.status.paused);
    /* a step from a running engine pauses it first, then steps once */
    CHECK_INT(et_send0(e, ENGINE_RESUME), 0);
    uint64_t want = 200;
    CHECK(et_wait_for(e, &v, et_total_at_least, &want));
    CHECK_INT(et_send0(e, ENGINE_STEP), 0);
    et_apply(e, &v);
    uint64_t n1 = v.status.total;
    CHECK(v.status.paused);
    CHECK_INT(et_send0(e, ENGINE_STEP), 0);
    et_apply(e, &v);
    CHECK_INT(v.status.total, n1 + 1);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_set_alpha_starts_an_epoch)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 64);
    for (int i = 0; i < 4; i++)
        et_send0(e, ENGINE_STEP);
    CHECK_INT(et_send(e, ENGINE_SET_ALPHA, 1.95, 0, 0, 0), 0);
    for (int i = 0; i < 3; i++)
        et_send0(e, ENGINE_STEP);
    et_apply(e, &v);
    CHECK_INT(v.count, 7);
    CHECK_INT(v.status.epoch, 1);
    CHECK(v.status.p.alpha == 1.95);
    CHECK_INT(v.status.n, 3);
    CHECK_INT(v.status.total, 7);
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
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
        CHECK(et_at(&v, i)->tau_mod == im.tau_mod);
    }
    /* the other nudges start epochs too, and sigma reaches the flights */
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 0.05, 0, 0, 0), 0);
    CHECK_INT(et_send(e, ENGINE_SET_BETA, 0.11, 0, 0, 0), 0);
    CHECK_INT(et_send(e, ENGINE_SET_GAMMA, 0.09, 0, 0, 0), 0);
    CHECK_INT(et_send(e, ENGINE_SET_R, 0.9, 0, 0, 0), 0);
    et_send0(e, ENGINE_STEP);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 5);
    CHECK(v.status.sigma == 0.05 && v.status.p.beta == 0.11 && v.status.p.gamma == 0.09 && v.status.p.r == 0.9);
    const struct engine_impact *last = et_at(&v, v.count - 1);
    CHECK_INT(last->epoch, 5);
    CHECK_INT(last->n, 1);
    CHECK(last->alpha_eff != 1.95);
    CHECK(fabs(last->alpha_eff / 1.95 - 1) < 0.05);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_reset_seed_and_ic_restart)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    c.sigma = 0.02;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 256);
    for (int i = 0; i < 30; i++)
        et_send0(e, ENGINE_STEP);
    CHECK_INT(et_send0(e, ENGINE_RESET), 0);
    for (int i = 0; i < 10; i++)
        et_send0(e, ENGINE_STEP);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 1);
    CHECK_INT(v.status.n, 10);
    CHECK_INT(v.count, 40);
    struct orbit ref;
    struct orbit_impact im;
    orbit_init(&ref, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0);
    for (int i = 0; i < 10; i++) {
        orbit_advance(&ref, &im);
        const struct engine_impact *x = et_at(&v, 30 + i);
        CHECK(x->tau_mod == im.tau_mod && x->v == im.v);
        CHECK(x->tau_mod == et_at(&v, i)->tau_mod); /* the same start again */
        CHECK_INT(x->n, i + 1);
    }
    /* a new seed: the orbit of that seed from the ic */
    CHECK_INT(et_send(e, ENGINE_SET_SEED, 0, 0, 0, 777), 0);
    for (int i = 0; i < 5; i++)
        et_send0(e, ENGINE_STEP);
    /* a new initial condition: from there, with the new seed */
    CHECK_INT(et_send(e, ENGINE_SET_IC, -0.25, 0.3, 2.0, 0), 0);
    for (int i = 0; i < 5; i++)
        et_send0(e, ENGINE_STEP);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 3);
    CHECK_INT(v.status.seed, 777);
    CHECK(v.status.s0 == -0.25 && v.status.v0 == 0.3 && v.status.tau0 == 2.0);
    orbit_init(&ref, &c.p, c.sigma, 777, 0, c.s0, c.v0, c.tau0, 0);
    for (int i = 0; i < 5; i++) {
        orbit_advance(&ref, &im);
        CHECK(et_at(&v, 40 + i)->tau_mod == im.tau_mod);
    }
    orbit_init(&ref, &c.p, c.sigma, 777, 0, -0.25, 0.3, 2.0, 0);
    for (int i = 0; i < 5; i++) {
        orbit_advance(&ref, &im);
        CHECK(et_at(&v, 45 + i)->tau_mod == im.tau_mod);
        CHECK_INT(et_at(&v, 45 + i)->epoch, 3);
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
            et_sleep_ms(1);
    }
    atomic_store(&a->finished, 1);
    return 0;
}

TEST_THREADS(engine_random_commands_while_syncing)
{
    struct engine_config c;
    engine_default_config(&c);
    c.attr_samples = 12; /* the attractor worker runs, but briefly */
    c.attr_max_impacts = 1500;
    c.ring_capacity = 4096;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 1000);
    struct stream_arg a = {.e = e};
    pthread_t t;
    CHECK_INT(pthread_create(&t, 0, command_stream, &a), 0);
    int syncs = 0;
    double t0 = et_now();
    /* sync until the stream ends (its last command has been queued) */
    for (;;) {
        struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
        poll(&pf, 1, 5);
        syncs += engine_sync(e, &v);
        if (v.count > v.cap || v.count < 0)
            break;
        if (atomic_load(&a.finished) || et_now() - t0 > ET_WAIT_TIMEOUT)
            break;
    }
    pthread_join(t, 0);
    et_apply(e, &v);
    CHECK(syncs > 0);
    CHECK(v.count >= 0 && v.count <= v.cap);
    CHECK(a.refused > 0);
    CHECK(a.sent > 0);
    /* within the view, epochs never go back and an epoch's impact numbers
     * increase (a clear may leave a gap) */
    int bad = 0;
    for (int i = 1; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i), *y = et_at(&v, i - 1);
        if (x->epoch < y->epoch || (x->epoch == y->epoch && x->n <= y->n))
            bad++;
    }
    CHECK_INT(bad, 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_destroy_while_running_joins)
{
    for (int round = 0; round < 3; round++) {
        struct engine_config c;
        engine_default_config(&c); /* attractor worker on, at alpha 1.985 */
        c.attr_samples = 40;
        c.paused = round == 2;
        struct engine *e = et_start(&c);
        REQUIRE(e);
        struct engine_view v;
        engine_view_init(&v, 128);
        if (round == 0) {
            uint64_t want = 500;
            CHECK(et_wait_for(e, &v, et_total_at_least, &want));
        }
        if (round == 1)
            engine_test_hold(e, 1); /* even a held engine quits */
        engine_destroy(e);
        engine_view_free(&v);
    }
}

TEST_THREADS(engine_full_queue_returns_minus_one)
{
    struct engine_config c;
    et_base_config(&c);
    struct engine *e = et_start(&c);
    REQUIRE(e);
    engine_test_hold(e, 1);
    int ok = 0;
    for (int i = 0; i < ENGINE_QUEUE_CAP; i++)
        ok += et_send(e, ENGINE_SET_SPEED, 1000 + i, 0, 0, 0) == 0;
    CHECK_INT(ok, ENGINE_QUEUE_CAP);
    CHECK_INT(et_send(e, ENGINE_SET_SPEED, 5, 0, 0, 0), -1);
    CHECK_INT(et_send0(e, ENGINE_PAUSE), -1);
    engine_test_hold(e, 0);
    engine_barrier(e);
    struct engine_view v;
    engine_view_init(&v, 16);
    engine_sync(e, &v);
    CHECK(v.status.speed == 1000 + ENGINE_QUEUE_CAP - 1); /* all applied, in order */
    CHECK_INT(et_send0(e, ENGINE_PAUSE), 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_refuses_bad_values_and_config)
{
    struct engine_config c;
    et_base_config(&c);
    const char *err = 0;
    c.p.r = 1.0;
    CHECK(engine_create(&c, &err) == 0);
    CHECK(err != 0);
    et_base_config(&c);
    c.s0 = 0.5;
    CHECK(engine_create(&c, 0) == 0);
    et_base_config(&c);
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    CHECK_INT(et_send(e, ENGINE_SET_ALPHA, -1, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_BETA, 0, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_R, 1, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 1, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_GAMMA, (double)NAN, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_IC, 0.1, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_SPEED, -3, 0, 0, 0), -2);
    CHECK_INT(engine_set_hist_range(e, 1, 1), -2);
    CHECK_INT(engine_set_hist_range(e, 0, (double)INFINITY), -2);
    CHECK_INT(et_send(e, (enum engine_cmd_kind)999, 0, 0, 0, 0), -2);
    CHECK_INT(et_send(e, ENGINE_SET_SPEED, 0.2, 0, 0, 0), 0);
    engine_barrier(e);
    struct engine_view v;
    engine_view_init(&v, 4);
    engine_sync(e, &v);
    CHECK(v.status.p.alpha == 1.985 && v.status.p.r == 0.95);
    CHECK(v.status.speed == ENGINE_SPEED_MIN); /* below 1 per second is raised */
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_wake_fd_and_generation)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 8);
    engine_barrier(e);
    CHECK_INT(engine_sync(e, &v), 1);
    CHECK_INT(engine_sync(e, &v), 0); /* nothing new */
    struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
    CHECK_INT(poll(&pf, 1, 0), 0);   /* drained, and a paused engine is quiet */
    et_send0(e, ENGINE_STEP);
    engine_barrier(e);
    CHECK_INT(poll(&pf, 1, 0), 1);
    uint64_t g = v.generation;
    CHECK_INT(engine_sync(e, &v), 1);
    CHECK(v.generation != g);
    CHECK_INT(poll(&pf, 1, 0), 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_small_view_keeps_the_newest)
{
    struct engine_config c;
    et_base_config(&c);
    c.ring_capacity = 500;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 10);
    uint64_t want = 5000;
    CHECK(et_wait_for(e, &v, et_total_at_least, &want));
    et_send0(e, ENGINE_PAUSE);
    et_apply(e, &v);
    /* 100 impacts between two syncs: the view keeps 10, misses 90 */
    uint64_t missed = v.missed;
    et_steps(e, &v, 100);
    CHECK_INT(v.count, 10);
    CHECK_INT(v.missed - missed, 90);
    for (int i = 1; i < v.count; i++)
        CHECK_INT(et_at(&v, i)->n, et_at(&v, i - 1)->n + 1);
    CHECK_INT(et_at(&v, 9)->n, v.status.n);
    /* a view bigger than the engine's ring gets at most the ring */
    struct engine_view big;
    engine_view_init(&big, 2000);
    engine_sync(e, &big);
    CHECK_INT(big.count, 500);
    CHECK_INT(et_at(&big, 499)->n, v.status.n);
    engine_view_free(&big);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_histogram_lyapunov_and_identity)
{
    struct engine_config c;
    et_base_config(&c);
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 16);
    uint64_t want = 20000;
    CHECK(et_wait_for(e, &v, et_total_at_least, &want));
    et_send0(e, ENGINE_PAUSE);
    et_apply(e, &v);
    uint64_t sum = 0;
    uint32_t mx = 0;
    for (int i = 0; i < ENGINE_HIST_W * ENGINE_HIST_H; i++) {
        sum += v.hist[i];
        mx = v.hist[i] > mx ? v.hist[i] : mx;
    }
    CHECK_INT(sum, v.hist_total);
    /* every impact after the epoch's transient, none of it */
    CHECK_INT(v.status.transient, ENGINE_TRANSIENT);
    CHECK(v.status.transient_over);
    CHECK_INT(v.hist_total + v.hist_outside, v.status.n - ENGINE_TRANSIENT);
    CHECK_INT(mx, v.hist_max);
    CHECK_INT(v.hist_outside, 0);
    CHECK(v.hist_vmin == ENGINE_HIST_VMIN && v.hist_vmax == ENGINE_HIST_VMAX);
    /* the area identity: lambda1 + lambda2 = 2 ln r - beta <Delta> up to a
     * telescoping term O(1/n) */
    CHECK(isfinite(v.status.lyap[0]) && isfinite(v.status.identity));
    CHECK_NEAR(v.status.lyap[0] + v.status.lyap[1], v.status.identity, 1e-2);
    CHECK(v.status.lyap[0] < 0); /* on a stable cycle at alpha 1.985 */
    /* a narrower range counts impacts outside it; clear empties all */
    CHECK_INT(engine_set_hist_range(e, -0.1, 0.1), 0);
    et_send0(e, ENGINE_STEP);
    et_apply(e, &v);
    CHECK(v.hist_vmin == -0.1 && v.hist_vmax == 0.1);
    CHECK_INT(v.hist_total + v.hist_outside, 1);
    CHECK_INT(et_send0(e, ENGINE_CLEAR), 0);
    et_apply(e, &v);
    CHECK_INT(v.count, 0);
    CHECK_INT(v.hist_total + v.hist_outside, 0);
    /* a new epoch empties the histogram and restarts the estimates, which
     * wait for the end of its transient */
    et_send(e, ENGINE_SET_ALPHA, 1.95, 0, 0, 0);
    et_apply(e, &v);
    CHECK(isnan(v.status.lyap[0])); /* no Jacobian step counted yet */
    CHECK_INT(v.status.n, 0);
    CHECK(!v.status.transient_over);
    et_steps(e, &v, ENGINE_TRANSIENT);
    CHECK_INT(v.hist_total + v.hist_outside, 0);
    CHECK(isnan(v.status.lyap[0]) && isnan(v.status.identity));
    CHECK(v.status.transient_over); /* n = transient: the next impact counts */
    CHECK(et_at(&v, v.count - 1)->transient && isnan(et_at(&v, v.count - 1)->lyap[0]));
    et_steps(e, &v, 1);
    CHECK_INT(v.hist_total + v.hist_outside, 1);
    CHECK(isfinite(v.status.lyap[0]) && isfinite(v.status.identity));
    CHECK(!et_at(&v, v.count - 1)->transient);
    engine_view_free(&v);
    engine_destroy(e);
}

static int labelled(const struct engine_view *v, void *arg)
{
    (void)arg;
    return v->attr_ready && v->count > 0 && et_at(v, v->count - 1)->label >= 0;
}

static int attrs_for(const struct engine_view *v, void *arg)
{
    return v->attr_ready && v->attrs.p.alpha == *(const double *)arg;
}

TEST_THREADS(engine_labels_from_the_attractor_worker)
{
    struct engine_config c;
    engine_default_config(&c);
    c.speed = 50000; /* paced: the worker gets the other core */
    c.attr_samples = 30;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 4096);
    CHECK(et_wait_for(e, &v, labelled, 0));
    CHECK_INT(v.attrs.n, 2); /* A and B at alpha 1.985 */
    CHECK(v.status.label_tol == ENGINE_LABEL_TOL);
    /* every labelled impact is within the tolerance of its attractor */
    int bad = 0, lab = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
        if (x->label < 0)
            continue;
        lab++;
        struct map_state ms = {.phase = x->tau_mod, .s = x->wall, .v = x->v};
        if (attr_proximity(&v.attrs, &ms, v.status.label_tol) != x->label)
            bad++;
    }
    CHECK(lab > 0);
    CHECK_INT(bad, 0);
    CHECK(v.status.current_label == 0 || v.status.current_label == 1);
    /* the hop tracker runs on the same labels */
    CHECK(v.status.hop_ready);
    CHECK_INT(v.status.hop.nattr, 2);
    CHECK(v.status.hop.impacts > 0 && v.status.hop.impacts <= v.status.n);
    CHECK(v.status.hop.rule.tol == v.status.label_tol);
    double fsum = v.status.hop.transient_fraction + v.status.hop.time_fraction[0] + v.status.hop.time_fraction[1];
    CHECK_NEAR(fsum, 1.0, 1e-9);
    /* a quick change of alpha and back: the stale set is dropped, the
     * labels end up those of alpha 1.985 again */
    et_send(e, ENGINE_SET_ALPHA, 1.95, 0, 0, 0);
    et_apply(e, &v);
    CHECK(!v.attr_ready || v.attrs.p.alpha == 1.95);
    et_send(e, ENGINE_SET_ALPHA, 1.985, 0, 0, 0);
    double want = 1.985;
    CHECK(et_wait_for(e, &v, attrs_for, &want));
    CHECK_INT(v.attrs.n, 2);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_paced_speed_runs)
{
    struct engine_config c;
    et_base_config(&c);
    c.speed = 300;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 64);
    uint64_t want = 30;
    CHECK(et_wait_for(e, &v, et_total_at_least, &want));
    CHECK(v.status.speed == 300);
    /* a slow crawl still applies commands at once */
    et_send(e, ENGINE_SET_SPEED, 2, 0, 0, 0);
    et_send0(e, ENGINE_PAUSE);
    et_apply(e, &v);
    CHECK(v.status.paused && v.status.speed == 2);
    engine_view_free(&v);
    engine_destroy(e);
}

/* A hop tracker fed by an independent orbit, labelled with attr_proximity
 * against the engine's attractors and tolerance: the engine's statistics
 * must be these exactly. */
static void reference_hops(struct orbit *o, const struct engine_view *v, uint64_t n,
                           struct hop_stats *out)
{
    struct hop_tracker t;
    struct hop_rule rule = {.tol = v->status.label_tol, .confirm = HOP_DEFAULT_CONFIRM};
    hop_init(&t, &rule, v->attrs.n);
    struct orbit_impact im;
    for (uint64_t i = 0; i < n && orbit_advance(o, &im) <= MAP_STUCK; i++) {
        struct map_state x = {.phase = im.tau_mod, .s = im.wall, .v = im.v};
        hop_feed_state(&t, &v->attrs, &x);
    }
    hop_summary(&t, 0, out);
}

TEST_THREADS(engine_hop_statistics_with_noise)
{
    /* at sigma 0.02 the orbit hops between A and B within some 1e4 impacts;
     * paused until the attractors are known, then exact step counts */
    enum { N = 30000 };
    struct engine_config c;
    engine_default_config(&c);
    c.sigma = 0.02;
    c.attr_samples = 30;
    c.ring_capacity = 256;
    c.basin_grid = -1;
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 256);
    REQUIRE(et_wait_for(e, &v, et_attrs_ready, 0));
    REQUIRE(v.status.hop_ready && v.attrs.n == 2);
    CHECK_INT(v.status.n, 0);
    et_steps(e, &v, N);
    struct orbit ref;
    REQUIRE(orbit_init(&ref, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0) == 0);
    struct hop_stats want;
    reference_hops(&ref, &v, N, &want);
    CHECK_INT(v.status.hop.impacts, N);
    CHECK_INT(v.status.hop.hops, want.hops);
    CHECK_INT(v.status.hop.returns, want.returns);
    CHECK_INT(v.status.hop.residences[0], want.residences[0]);
    CHECK_INT(v.status.hop.residences[1], want.residences[1]);
    CHECK(v.status.hop.time_fraction[0] == want.time_fraction[0]);
    CHECK(v.status.hop.hops >= 2);
    CHECK(v.status.hop.residences[0] + v.status.hop.residences[1] >= 1);
    CHECK(v.status.hop.lyapunov_max == v.status.lyap[0]);
    /* a new epoch restarts the tracker: 50 impacts at the new sigma */
    et_send(e, ENGINE_SET_SIGMA, 0.021, 0, 0, 0);
    et_steps(e, &v, 50);
    CHECK(v.status.hop_ready);
    CHECK_INT(v.status.n, 50);
    CHECK_INT(v.status.hop.impacts, 50);
    orbit_set_sigma(&ref, 0.021);
    reference_hops(&ref, &v, 50, &want);
    CHECK_INT(v.status.hop.hops, want.hops);
    CHECK_INT(v.status.hop.current, want.current);
    engine_view_free(&v);
    engine_destroy(e);
}

static int same_impact(const struct engine_impact *a, const struct engine_impact *b)
{
    return a->n == b->n && a->epoch == b->epoch && a->wall == b->wall && a->stuck == b->stuck &&
           a->label == b->label && a->basin == b->basin && a->residence == b->residence &&
           a->tau_mod == b->tau_mod && a->v == b->v && a->alpha_eff == b->alpha_eff &&
           a->sigma == b->sigma && a->launch_phase == b->launch_phase &&
           a->launch_s == b->launch_s && a->launch_v == b->launch_v && a->delta == b->delta &&
           !memcmp(a->lyap, b->lyap, sizeof a->lyap);
}

/* Field by field (the structs have padding). */
static int same_hops(const struct hop_stats *a, const struct hop_stats *b)
{
#define SAME(f) (!memcmp(&a->f, &b->f, sizeof a->f))
    return SAME(rule.tol) && SAME(rule.confirm) && SAME(nattr) && SAME(impacts) && SAME(hops) &&
           SAME(returns) && SAME(hop_rate) && SAME(hop_rate_upper95) && SAME(residence_mean) &&
           SAME(residence_err) && SAME(residences) && SAME(time_fraction) &&
           SAME(transient_fraction) && SAME(open_label) && SAME(open_length) && SAME(current) &&
           SAME(lyapunov_max);
#undef SAME
}

TEST_THREADS(engine_and_replay_fill_views_alike)
{
    /* the engine thread (paused until its attractors are known, then N
     * steps) and the TUI's replay (tui_feed.h) on the caller's thread must
     * hand the views the same impacts, labels, histogram and statistics */
    enum { N = 5000 };
    struct engine_config c;
    engine_default_config(&c);
    c.sigma = 0.02;
    c.seed = 9;
    c.attr_samples = 30;
    c.basin_grid = -1; /* the replay has no basin grid */
    c.paused = 1;
    c.ring_capacity = 4096;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v, r;
    engine_view_init(&v, 4096);
    engine_view_init(&r, 4096);
    REQUIRE(et_wait_for(e, &v, et_attrs_ready, 0));
    et_steps(e, &v, N);
    const char *err = 0;
    REQUIRE(ui_feed_run(&c, N, &r, &err) == 0);
    REQUIRE(r.attr_ready && v.count == r.count && v.count == 4096);
    CHECK_INT(v.attrs.n, r.attrs.n);
    int bad = 0;
    for (int i = 0; i < v.count; i++)
        bad += !same_impact(et_at(&v, i), et_at(&r, i));
    CHECK_INT(bad, 0);
    CHECK(!memcmp(v.hist, r.hist, sizeof v.hist[0] * ENGINE_HIST_W * ENGINE_HIST_H));
    CHECK_INT(v.hist_total, r.hist_total);
    CHECK_INT(v.hist_outside, r.hist_outside);
    CHECK_INT(v.hist_max, r.hist_max);
    const struct engine_status *a = &v.status, *b = &r.status;
    CHECK_INT(a->n, N);
    CHECK_INT(b->n, N);
    CHECK_INT(a->stick_count, b->stick_count);
    CHECK(!memcmp(a->lyap, b->lyap, sizeof a->lyap));
    CHECK(a->identity == b->identity);
    CHECK(a->label_tol == b->label_tol);
    CHECK_INT(a->current_label, b->current_label);
    CHECK(a->hop_ready && b->hop_ready);
    CHECK(same_hops(&a->hop, &b->hop));
    CHECK(!memcmp(a->hop_hist, b->hop_hist, sizeof a->hop_hist));
    CHECK(a->hop.hops > 0); /* the comparison covers hops */
    engine_view_free(&r);
    engine_view_free(&v);
    engine_destroy(e);
}

/* Gives the engine T + N impacts of one epoch (ENGINE_STEP: exact counts). */
static void steps_from_start(struct engine_config *c, struct engine_view *v, uint64_t n)
{
    struct engine *e = et_start(c);
    if (!e)
        return;
    et_steps(e, v, n);
    engine_destroy(e);
}

TEST_THREADS(engine_transient_left_out_of_lyapunov_and_histogram)
{
    /* At alpha 1.985, sigma 0, the default initial condition wanders over
     * the section for a few hundred impacts and settles on A, a period-1
     * orbit of 5 impacts whose Floquet multipliers are a complex pair
     * (`rattle attractors`): then lambda1 = lambda2 = half their sum, and
     * the sum is 2 ln r - beta <Delta> with <Delta> = 2 pi / 5 (five
     * impacts per forcing period), so the closed form
     *     lambda1 = lambda2 = (2 ln r - 2 pi beta / 5) / 2 = -0.11413.
     * Over N = 20000 impacts after the transient the QR estimates of a
     * rotating pair differ from it by O(1/N) (the bounded oscillation of
     * ln |M^N q|); 2e-3 is generous.  With the transient counted (the
     * previous behaviour) they are -0.1018 / -0.1269. */
    enum { T = ENGINE_TRANSIENT, N = 20000 };
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    c.ring_capacity = 32768;
    REQUIRE(c.p.alpha == 1.985 && c.sigma == 0);
    double closed = (2 * log(c.p.r) - MODEL_TWO_PI * c.p.beta / 5) / 2;
    CHECK_NEAR(closed, -0.11413, 1e-5);
    struct engine_view v;
    engine_view_init(&v, 32768);
    steps_from_start(&c, &v, T + N);
    REQUIRE(v.count == T + N);
    CHECK_INT(v.status.n, T + N);
    CHECK_INT(v.status.transient, T);
    CHECK(v.status.transient_over);
    CHECK_NEAR(v.status.lyap[0], closed, 2e-3);
    CHECK_NEAR(v.status.lyap[1], closed, 2e-3);
    CHECK_NEAR(v.status.identity, 2 * closed, 1e-4);
    /* the histogram: exactly the bins of the impacts after the transient,
     * recomputed from the ring by the rule in engine.h */
    uint32_t *want = calloc(ENGINE_HIST_W * ENGINE_HIST_H, sizeof *want);
    REQUIRE(want);
    uint64_t inside = 0, outside = 0;
    int marked_ok = 1;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
        marked_ok &= x->transient == (x->n <= T);
        marked_ok &= (x->n <= T) == !isfinite(x->lyap[0]);
        if (x->n <= T)
            continue;
        double fy = (x->v - ENGINE_HIST_VMIN) / (ENGINE_HIST_VMAX - ENGINE_HIST_VMIN) * ENGINE_HIST_H;
        if (!(fy >= 0 && fy < ENGINE_HIST_H)) {
            outside++;
            continue;
        }
        int ix = (int)(x->tau_mod / MODEL_TWO_PI * ENGINE_HIST_W);
        want[(int)fy * ENGINE_HIST_W + (ix < ENGINE_HIST_W ? ix : ENGINE_HIST_W - 1)]++;
        inside++;
    }
    CHECK(marked_ok);
    CHECK_INT(v.hist_total, inside);
    CHECK_INT(v.hist_outside, outside);
    CHECK_INT(inside + outside, N);
    CHECK(!memcmp(want, v.hist, sizeof *want * ENGINE_HIST_W * ENGINE_HIST_H));
    /* settled on A: at most 5 occupied cells (one per impact point) */
    int cells = 0;
    for (int i = 0; i < ENGINE_HIST_W * ENGINE_HIST_H; i++)
        cells += v.hist[i] != 0;
    CHECK(cells >= 5 && cells <= 10);
    free(want);
    /* without a transient the estimates miss the closed form (the test
     * fails on an engine that does not leave it out) */
    c.transient = -1;
    engine_view_free(&v); /* a view follows one engine */
    engine_view_init(&v, 32768);
    steps_from_start(&c, &v, N);
    CHECK_INT(v.status.transient, 0);
    CHECK(fabs(v.status.lyap[0] - closed) > 5e-3 && fabs(v.status.lyap[1] - closed) > 5e-3);
    int cells0 = 0;
    for (int i = 0; i < ENGINE_HIST_W * ENGINE_HIST_H; i++)
        cells0 += v.hist[i] != 0;
    CHECK(cells0 > 100); /* the transient's cloud */
    engine_view_free(&v);
}

TEST(engine_transient_config_checked)
{
    struct engine_config c;
    engine_default_config(&c);
    CHECK_INT(c.transient, ENGINE_TRANSIENT);
    const char *why = 0;
    c.transient = 0; /* the default */
    CHECK_INT(engine_config_check(&c, &why), 0);
    CHECK_INT(c.transient, ENGINE_TRANSIENT);
    c.transient = -2;
    CHECK_INT(engine_config_check(&c, &why), -1);
    c.transient = (int64_t)ENGINE_TRANSIENT_MAX + 1;
    CHECK_INT(engine_config_check(&c, &why), -1);
    c.transient = -1;
    CHECK_INT(engine_config_check(&c, &why), 0);
}

TEST_THREADS(engine_batch_is_one_change)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    c.transient = -1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 256);
    et_steps(e, &v, 5);
    /* a preset: sigma, the initial condition and a reset, one epoch */
    struct engine_cmd preset[] = {{.kind = ENGINE_SET_SIGMA, .x = {0.01}},
                                  {.kind = ENGINE_SET_IC, .x = {-0.5, -0.3, 0.5}},
                                  {.kind = ENGINE_RESET},
                                  {.kind = ENGINE_CLEAR}};
    CHECK_INT(engine_send_batch(e, preset, 4), 0);
    et_steps(e, &v, 7);
    CHECK_INT(v.status.epoch, 1);
    CHECK_INT(v.status.n, 7);
    CHECK(v.status.sigma == 0.01 && v.status.v0 == -0.3);
    /* and the trajectory is that orbit from that start, numbered from 1 */
    struct orbit ref;
    struct orbit_impact im;
    orbit_init(&ref, &c.p, 0.01, c.seed, 0, -0.5, -0.3, 0.5, 0);
    REQUIRE(v.count == 7);
    for (int i = 0; i < 7; i++) {
        orbit_advance(&ref, &im);
        CHECK(et_at(&v, i)->tau_mod == im.tau_mod && et_at(&v, i)->v == im.v);
        CHECK_INT(et_at(&v, i)->epoch, 1);
        CHECK_INT(et_at(&v, i)->n, i + 1);
    }
    /* a batch that changes nothing begins no epoch */
    struct engine_cmd same[] = {{.kind = ENGINE_SET_ALPHA, .x = {c.p.alpha}},
                                {.kind = ENGINE_SET_SIGMA, .x = {0.01}}};
    CHECK_INT(engine_send_batch(e, same, 2), 0);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 1);
    CHECK_INT(v.status.n, 7);
    /* a refused value: nothing of the batch is applied */
    struct engine_cmd bad[] = {{.kind = ENGINE_SET_ALPHA, .x = {1.9}},
                               {.kind = ENGINE_SET_R, .x = {2.0}}};
    CHECK_INT(engine_send_batch(e, bad, 2), -2);
    et_apply(e, &v);
    CHECK(v.status.p.alpha == c.p.alpha);
    CHECK_INT(v.status.epoch, 1);
    /* a step in a batch ends its change: what follows is a new one */
    struct engine_cmd split[] = {{.kind = ENGINE_SET_ALPHA, .x = {1.95}},
                                 {.kind = ENGINE_SET_BETA, .x = {0.11}},
                                 {.kind = ENGINE_STEP, .u = 3},
                                 {.kind = ENGINE_SET_GAMMA, .x = {0.09}},
                                 {.kind = ENGINE_SET_R, .x = {0.9}}};
    CHECK_INT(engine_send_batch(e, split, 5), 0);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 3);
    CHECK_INT(v.status.n, 0);
    CHECK_INT(et_at(&v, v.count - 1)->epoch, 2);
    CHECK_INT(et_at(&v, v.count - 1)->n, 3);
    /* separate sends are separate changes, even when one drain takes them
     * all (the engine held while they queue): the epochs follow the calls,
     * not the timing */
    engine_test_hold(e, 1);
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 0.02, 0, 0, 0), 0);
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 0.03, 0, 0, 0), 0);
    CHECK_INT(et_send0(e, ENGINE_RESET), 0);
    engine_test_hold(e, 0);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 6);
    /* the same three as one batch while held: one epoch */
    engine_test_hold(e, 1);
    struct engine_cmd three[] = {{.kind = ENGINE_SET_SIGMA, .x = {0.04}},
                                 {.kind = ENGINE_SET_SIGMA, .x = {0.05}},
                                 {.kind = ENGINE_RESET}};
    CHECK_INT(engine_send_batch(e, three, 3), 0);
    engine_test_hold(e, 0);
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, 7);
    CHECK(v.status.sigma == 0.05);
    /* all or nothing when the queue is short of room */
    CHECK_INT(engine_send_batch(e, three, ENGINE_QUEUE_CAP + 1), -1);
    engine_view_free(&v);
    engine_destroy(e);
}
