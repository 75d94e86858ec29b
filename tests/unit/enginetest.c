/* enginetest.c: see enginetest.h. */
#include "enginetest.h"

#include <poll.h>
#include <time.h>

#include "testlib.h"

double et_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void et_sleep_ms(int ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, 0);
}

void et_base_config(struct engine_config *c)
{
    engine_default_config(c);
    c->find_attractors = 0;
}

struct engine *et_start(const struct engine_config *c)
{
    const char *err = 0;
    struct engine *e = engine_create(c, &err);
    CHECK_MSG(e != 0, "engine_create failed: %s", err ? err : "?");
    return e;
}

int et_send(struct engine *e, enum engine_cmd_kind k, double x0, double x1, double x2,
            uint64_t u)
{
    struct engine_cmd c = {.kind = k, .x = {x0, x1, x2}, .u = u};
    return engine_send(e, &c);
}

int et_send0(struct engine *e, enum engine_cmd_kind k) { return et_send(e, k, 0, 0, 0, 0); }

void et_apply(struct engine *e, struct engine_view *v)
{
    engine_barrier(e);
    engine_sync(e, v);
}

void et_steps(struct engine *e, struct engine_view *v, uint64_t n)
{
    CHECK_INT(et_send(e, ENGINE_STEP, 0, 0, 0, n), 0);
    et_apply(e, v);
}

int et_wait_for(struct engine *e, struct engine_view *v, et_pred pred, void *arg)
{
    double t0 = et_now();
    for (;;) {
        engine_sync(e, v);
        if (pred(v, arg))
            return 1;
        if (et_now() - t0 > ET_WAIT_TIMEOUT)
            return 0;
        struct pollfd pf = {.fd = engine_wake_fd(e), .events = POLLIN};
        poll(&pf, 1, 20);
    }
}

int et_total_at_least(const struct engine_view *v, void *arg)
{
    return v->status.total >= *(const uint64_t *)arg;
}

int et_n_at_least(const struct engine_view *v, void *arg)
{
    return v->status.n >= *(const uint64_t *)arg;
}

int et_attrs_ready(const struct engine_view *v, void *arg)
{
    (void)arg;
    return v->attr_ready;
}

int et_run_until(struct engine *e, struct engine_view *v, uint64_t n)
{
    et_apply(e, v);
    et_send0(e, ENGINE_RESUME);
    int ok = et_wait_for(e, v, et_n_at_least, &n);
    et_send0(e, ENGINE_PAUSE);
    et_apply(e, v);
    return ok;
}

const struct engine_impact *et_at(const struct engine_view *v, int i)
{
    return &v->ring[(v->head + i) % v->cap];
}
