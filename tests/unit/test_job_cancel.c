/* test_job_cancel.c: the cancel flags of the AMS estimator (rare_config.cancel)
 * and of the safe-noise search (safe_run's cancel), which the onset view sets
 * when it leaves the screen or the explorer quits.  Not timing: the flag is
 * raised by the system itself after a known number of steps (the estimator
 * must then stop within its stated check interval), or before the call (the
 * search must then do no work: no witness). */
#include <stdatomic.h>
#include <string.h>

#include "attr.h"
#include "rare.h"
#include "rng.h"
#include "safe.h"
#include "testlib.h"

/* A walk on 0..L, up with probability q, else down (staying at 0); every
 * step is counted and the flag raised at step `at` (0: never). */
struct cwalk {
    int L;
    double q;
    atomic_int *flag;
    atomic_long steps;
    long at;
};
static int cw_step(const void *c, void *s, struct rng *g)
{
    struct cwalk *w = (struct cwalk *)(uintptr_t)c;
    int *x = s;
    long n = atomic_fetch_add(&w->steps, 1) + 1;
    if (w->at > 0 && n == w->at)
        atomic_store(w->flag, 1);
    if (rng_uniform(g) < w->q)
        (*x)++;
    else if (*x > 0)
        (*x)--;
    return 0;
}
static double cw_score(const void *c, const void *s)
{
    return (double)*(const int *)s / ((const struct cwalk *)c)->L;
}
static int cw_target(const void *c, const void *s)
{
    return *(const int *)s >= ((const struct cwalk *)c)->L;
}

/* The steps the same estimate takes with the flag raised at step `at`
 * (0: never); *rc its return. */
static long walk_run(long at, int *rc, struct rare_result *r)
{
    atomic_int flag;
    atomic_init(&flag, 0);
    struct cwalk w = {12, 0.3, &flag, 0, at};
    atomic_init(&w.steps, 0);
    int start = 0;
    struct rare_system sys = {sizeof(int), cw_step, cw_score, cw_target, &w, &start};
    struct rare_config cfg = rare_default_config();
    cfg.za = 0.5 / w.L;
    cfg.z0 = 1.0 / w.L;
    cfg.phase1_steps = 50000;
    cfg.threads = 1;
    cfg.cancel = &flag;
    *rc = rare_estimate(&sys, &cfg, r);
    return atomic_load(&w.steps);
}

/* Uncancelled it finishes (rc 0, a rate); raised in phase 1 it stops within
 * 4096 steps (the estimator's check interval) and returns -1 with a NaN
 * rate; raised in phase 2 it stops well before the uncancelled run's end
 * (the replicas look at the flag every AMS iteration). */
TEST(job_cancel_rare_stops_soon)
{
    int rc;
    struct rare_result r;
    long full = walk_run(0, &rc, &r);
    CHECK_INT(rc, 0);
    CHECK(r.rate > 0);
    long n1 = walk_run(1000, &rc, &r);
    CHECK_INT(rc, -1);
    CHECK(isnan(r.rate));
    CHECK_MSG(n1 <= 1000 + 4096, "phase 1: %ld steps after the flag at 1000", n1);
    long at2 = 50000 + (full - 50000) / 10;
    long n2 = walk_run(at2, &rc, &r);
    CHECK_INT(rc, -1);
    CHECK(isnan(r.rate));
    CHECK_MSG(n2 < full - (full - 50000) / 2, "phase 2: %ld steps of %ld, flag at %ld", n2, full,
              at2);
}

/* A cancelled search does no work: no witness, no certificate, stop "time".
 * On grid 8192 the first witness search (at sigma 0.002) succeeds when it
 * runs (`rattle safe --grid 8192`: sigma_hop 0.00178 for A -> B), so a
 * search that looked at the flag only between its steps would return that
 * witness. */
TEST(job_cancel_safe_stops_before_work)
{
    struct model_params p = model_paper_params();
    struct attr_set set;
    struct attr_config ac = attr_default_config();
    REQUIRE(attr_find(&p, &ac, &set) == 0 && set.n >= 2);
    int a = attr_by_label(&set, "A"), b = attr_by_label(&set, "B");
    REQUIRE(a >= 0 && b >= 0);
    struct safe_config cfg = safe_default_config();
    cfg.grid_start = cfg.grid = 8192;
    cfg.threads = 1;
    atomic_int cancel;
    atomic_init(&cancel, 1);
    struct safe_result r;
    CHECK_INT(safe_run(&p, &set, a, b, &cfg, 0, &cancel, &r), 0);
    CHECK_INT(r.witness_n, 0);
    CHECK(r.sigma_safe == 0);
    CHECK_MSG(!strcmp(r.stop, "time"), "stop '%s'", r.stop);
    safe_result_free(&r);
}
