/* test_engine_transient_cmd.c: ENGINE_SET_TRANSIENT, the `:transient N`
 * command (engine.h TRANSIENT and the command list).  Every case name
 * contains "engine" (they also run under ThreadSanitizer).  What is
 * checked is fixed per impact: the engine is paused and stepped. */
#include <math.h>
#include <stdlib.h>

#include "engine.h"
#include "enginetest.h"
#include "testlib.h"

TEST_THREADS(engine_set_transient_starts_an_epoch_with_the_new_length)
{
    struct engine_config c;
    et_base_config(&c);
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 256);
    et_steps(e, &v, 10);
    CHECK_INT(v.status.epoch, 0);
    CHECK_INT(v.status.transient, ENGINE_TRANSIENT);
    CHECK(!v.status.transient_over);
    /* 3: a new epoch whose first three impacts are the transient (engine.h:
     * marked, no Lyapunov estimate), the fourth on counted */
    CHECK_INT(et_send(e, ENGINE_SET_TRANSIENT, 0, 0, 0, 3), 0);
    et_steps(e, &v, 5);
    CHECK_INT(v.status.epoch, 1);
    CHECK_INT(v.status.transient, 3);
    CHECK_INT(v.status.n, 5);
    CHECK(v.status.transient_over);
    int ok = 1, seen = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
        if (x->epoch != 1)
            continue;
        seen++;
        ok &= x->transient == (x->n <= 3);
        ok &= (x->n <= 3) == !isfinite(x->lyap[0]);
    }
    CHECK_INT(seen, 5);
    CHECK(ok);
    /* the same length again changes nothing: no epoch */
    CHECK_INT(et_send(e, ENGINE_SET_TRANSIENT, 0, 0, 0, 3), 0);
    et_steps(e, &v, 1);
    CHECK_INT(v.status.epoch, 1);
    CHECK_INT(v.status.n, 6);
    /* 0: none, the first impact of the next epoch already counts */
    CHECK_INT(et_send(e, ENGINE_SET_TRANSIENT, 0, 0, 0, 0), 0);
    et_steps(e, &v, 1);
    CHECK_INT(v.status.epoch, 2);
    CHECK_INT(v.status.transient, 0);
    const struct engine_impact *last = et_at(&v, v.count - 1);
    CHECK_INT(last->epoch, 2);
    CHECK_INT(last->transient, 0);
    CHECK(isfinite(last->lyap[0]));
    /* beyond the largest accepted: refused, nothing changes */
    CHECK_INT(et_send(e, ENGINE_SET_TRANSIENT, 0, 0, 0, (uint64_t)ENGINE_TRANSIENT_MAX + 1), -2);
    et_steps(e, &v, 1);
    CHECK_INT(v.status.epoch, 2);
    CHECK_INT(v.status.transient, 0);
    engine_view_free(&v);
    engine_destroy(e);
}
