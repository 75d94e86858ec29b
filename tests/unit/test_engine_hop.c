/* test_engine_hop.c: the engine's basin labels, residences and sigma ramp
 * (engine.h "BASIN LABEL", "HOP STATISTICS AND RESIDENCE", "SIGMA RAMP").
 * Every case name contains "engine" (they also run under ThreadSanitizer).
 * No timing assertions: waits are for conditions, and what is checked is
 * fixed per impact (the ramp is per impact, not per second). */
#include <math.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "attr.h"
#include "engine.h"
#include "enginetest.h"
#include "testlib.h"

static int grid_ready(const struct engine_view *v, void *arg)
{
    (void)arg;
    return v->status.basin_state == 2;
}

TEST_THREADS(engine_ramp_raises_sigma_per_impact_in_one_epoch)
{
    struct engine_config c;
    engine_default_config(&c);
    c.find_attractors = 0;
    c.paused = 1;
    c.sigma = 0.001;
    c.ring_capacity = 1 << 15;
    const double rate = 2e-6, ceil_ = 0.5;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 1 << 15);
    CHECK_INT(et_send(e, ENGINE_SET_RAMP, -1, 0, 0, 0), -2);   /* bad rate */
    CHECK_INT(et_send(e, ENGINE_SET_RAMP, 1e-6, 1.5, 0, 0), -2); /* bad ceiling */
    CHECK_INT(et_send(e, ENGINE_SET_RAMP, rate, ceil_, 0, 0), 0);
    et_apply(e, &v);
    CHECK(v.status.ramp_active);
    CHECK_INT(v.status.ramp_starts, 1);
    uint32_t ramp_epoch = v.status.epoch;
    CHECK_INT(v.status.ramp_epoch, ramp_epoch);
    CHECK(et_run_until(e, &v, 5000));
    CHECK(v.status.ramp_active);
    CHECK_INT(v.status.epoch, ramp_epoch); /* one epoch for the whole ramp */
    int first = -1, checked = 0, bad = 0;
    double prev = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *im = et_at(&v, i);
        if (im->epoch != ramp_epoch)
            continue;
        if (first < 0)
            first = i;
        double want = 0.001 + rate * (double)im->n;
        if (im->sigma != want || !(im->sigma > prev) ||
            !(fabs(im->alpha_eff / v.status.p.alpha - 1) <= im->sigma * (1 + 1e-12)))
            bad++;
        prev = im->sigma;
        checked++;
    }
    CHECK_MSG(checked >= 5000, "%d ramp impacts in the ring", checked);
    CHECK_INT(bad, 0);
    CHECK_NEAR(v.status.sigma, 0.001 + rate * (double)v.status.n, 1e-15);
    /* a manual sigma stops it and starts a new epoch */
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 0.002, 0, 0, 0), 0);
    et_apply(e, &v);
    CHECK(!v.status.ramp_active);
    CHECK_INT(v.status.epoch, ramp_epoch + 1);
    CHECK_NEAR(v.status.sigma, 0.002, 0);
    CHECK(et_run_until(e, &v, 200));
    CHECK_NEAR(et_at(&v, v.count - 1)->sigma, 0.002, 0);
    CHECK_NEAR(v.status.sigma, 0.002, 0);
    /* a ramp to a ceiling ends there and stays */
    CHECK_INT(et_send(e, ENGINE_SET_RAMP, 1e-4, 0.01, 0, 0), 0);
    CHECK(et_run_until(e, &v, 1000)); /* 80 impacts reach 0.01 */
    CHECK(!v.status.ramp_active);
    CHECK_NEAR(v.status.sigma, 0.01, 0);
    CHECK_NEAR(et_at(&v, v.count - 1)->sigma, 0.01, 0);
    CHECK_INT(v.status.ramp_starts, 2);
    /* a second press (rate 0) stops it where it is, same epoch */
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 0.001, 0, 0, 0), 0);
    CHECK_INT(et_send(e, ENGINE_SET_RAMP, 1e-6, 0, 0, 0), 0);
    CHECK(et_run_until(e, &v, 300));
    uint32_t ep = v.status.epoch;
    double s_stop = v.status.sigma;
    CHECK_INT(et_send(e, ENGINE_SET_RAMP, 0, 0, 0, 0), 0);
    et_apply(e, &v);
    CHECK(!v.status.ramp_active);
    CHECK_INT(v.status.epoch, ep);
    CHECK_NEAR(v.status.sigma, s_stop, 0);
    CHECK(s_stop > 0.001);
    CHECK(et_run_until(e, &v, 600));
    CHECK_NEAR(et_at(&v, v.count - 1)->sigma, s_stop, 0);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_basin_labels_agree_with_classification)
{
    struct engine_config c;
    engine_default_config(&c);
    c.paused = 0;        /* a paused engine also pauses the grid fill */
    c.speed = 50;
    c.sigma = 0.005;
    c.basin_grid = 48;   /* coarse, to keep the test short; confident cells only */
    c.basin_threads = 2;
    c.ring_capacity = 1 << 14;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 1 << 14);
    CHECK(et_wait_for(e, &v, grid_ready, 0));
    CHECK(v.attr_ready);
    CHECK_INT(v.status.basin_grid, 48);
    CHECK(v.status.basin_done == v.status.basin_total && v.status.basin_total == 2 * 48 * 48);
    /* a fresh epoch after the grid is in: every impact has a grid label */
    CHECK_INT(et_send(e, ENGINE_SET_SPEED, ENGINE_SPEED_MAX, 0, 0, 0), 0);
    CHECK_INT(et_send(e, ENGINE_SET_SIGMA, 0.01, 0, 0, 0), 0);
    /* and a restart from a fixed initial condition, so the impacts sampled
     * do not depend on how far the orbit ran while the grid was filled */
    struct engine_cmd ic = {.kind = ENGINE_SET_IC, .x = {-0.5, 0.3, 2.0}};
    CHECK_INT(engine_send(e, &ic), 0);
    CHECK(et_run_until(e, &v, 3000));
    int confident = 0, agree = 0, uncertain = 0, unknown = 0, checked = 0, res_bad = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *im = et_at(&v, i);
        if (im->epoch != v.status.epoch)
            continue;
        if (!(im->residence == -1 || (im->residence >= 0 && im->residence < v.attrs.n)))
            res_bad++;
        if (im->basin == ENGINE_BASIN_UNKNOWN) {
            unknown++;
            continue;
        }
        if (im->basin == ENGINE_BASIN_UNCERTAIN) {
            uncertain++;
            continue;
        }
        confident++;
        if (checked >= 150)
            continue; /* enough: classification is the slow part */
        struct map_state x = {.phase = im->tau_mod, .periods = 0, .s = (double)im->wall,
                              .v = im->v};
        int lab = attr_classify_state(&v.attrs, &x, ENGINE_BASIN_MAX_IMPACTS, 0, 0, 0);
        checked++;
        if (lab == im->basin)
            agree++;
    }
    CHECK_INT(unknown, 0);
    CHECK_INT(res_bad, 0);
    CHECK_MSG(checked >= 20, "only %d confident labels sampled (%d confident, %d uncertain)",
              checked, confident, uncertain);
    CHECK_MSG(agree >= checked * 0.95, "%d of %d confident basin labels agree", agree, checked);
    engine_view_free(&v);
    engine_destroy(e);
}

TEST_THREADS(engine_hop_off_and_no_grid_leave_labels_unknown)
{
    struct engine_config c;
    engine_default_config(&c);
    c.paused = 1;
    c.hop_off = 1;
    c.sigma = 0.01;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 4096);
    CHECK(et_run_until(e, &v, 2000));
    int bad = 0;
    for (int i = 0; i < v.count; i++)
        if (et_at(&v, i)->basin != ENGINE_BASIN_UNKNOWN || et_at(&v, i)->residence != ENGINE_LABEL_UNKNOWN)
            bad++;
    CHECK_INT(bad, 0);
    CHECK_INT(v.status.basin_state, 0);
    engine_view_free(&v);
    engine_destroy(e);
    c.hop_off = 0;
    c.basin_grid = 1; /* out of range */
    const char *err = 0;
    CHECK(engine_create(&c, &err) == 0 && err != 0);
}

/* Progress was reported: with one fill thread that thread is now held in
 * the report of a paused engine (engine.h "BASIN LABEL"). */
static int grid_reported(const struct engine_view *v, void *arg)
{
    (void)arg;
    return v->status.basin_done > 0;
}

TEST_THREADS(engine_pause_also_holds_the_basin_grid_fill)
{
    /* a paused explorer must cost no CPU: the background grid waits too.
     * Paused from the start with one fill thread, the fill stops at its
     * first progress report for good, however long it took to get there. */
    struct engine_config c;
    engine_default_config(&c);
    c.paused = 1;
    c.basin_grid = 64;
    c.basin_threads = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 1024);
    REQUIRE(et_wait_for(e, &v, et_attrs_ready, 0));
    uint64_t before = 0;
    for (double t0 = et_now(); before == 0 && et_now() - t0 < ET_WAIT_TIMEOUT; et_sleep_ms(20)) {
        engine_barrier(e); /* a paused engine publishes the progress on a barrier */
        engine_sync(e, &v);
        before = v.status.basin_done;
    }
    REQUIRE(grid_reported(&v, 0));
    et_sleep_ms(300); /* time for a fill that does not hold to show it */
    et_apply(e, &v);
    CHECK_MSG(v.status.basin_done == before, "grid advanced while paused: %llu -> %llu",
              (unsigned long long)before, (unsigned long long)v.status.basin_done);
    CHECK(v.status.basin_done < v.status.basin_total);
    CHECK_INT(v.status.n, 0);
    engine_view_free(&v);
    engine_destroy(e);
}
