/* Lockstep batch against map_step: ns per impact per orbit on the chaotic
 * attractor (alpha 1.95) and on A (alpha 1.985), for batches of 2, 4 and 8
 * lanes and vectors of 2 doubles (SSE2) and 4 (AVX2, where the processor
 * has it), each figure beside map_step on the same orbits in the same run
 * (short rounds alternated, thread CPU time, median of the paired ratios:
 * the machine is shared and noisy).  The batch's orbits are checked
 * against map_step's on the way (they must be the same bit for bit). */
#include "benchlib.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "batch.h"
#include "map.h"

enum { ROUNDS = 15, PER_ROUND = 40000, ORBITS = 8 };

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ORBITS states on the attractor of alpha (after a transient). */
static void starts(const struct model_params *p, struct map_state *x)
{
    for (int k = 0; k < ORBITS; k++) {
        struct map_state ic = {.phase = 0.3 + 0.7 * k, .periods = 0, .s = -0.5,
                               .v = 0.5 + 0.1 * k}, nx;
        map_first_impact(p, p->alpha, &ic, &x[k], 0);
        for (int i = 0; i < 3000; i++) {
            map_step(p, p->alpha, &x[k], &nx, 0);
            x[k] = nx;
        }
    }
}

/* n impacts on each of the first `lanes` orbits, one orbit after another. */
static double run_scalar(const struct model_params *p, struct map_state *x, int lanes, int n,
                         int jac)
{
    double t0 = cpu_now(), acc = 0;
    for (int k = 0; k < lanes; k++) {
        struct map_state nx;
        struct map_step_info info;
        for (int i = 0; i < n; i++) {
            map_step(p, p->alpha, &x[k], &nx, &info);
            if (jac) {
                double J[2][2];
                map_jacobian(p, p->alpha, &x[k], &nx, &info, J);
                acc += J[0][0];
            }
            x[k] = nx;
        }
    }
    (void)acc;
    return cpu_now() - t0;
}

static double run_batch(struct map_batch *b, const struct model_params *p, struct map_state *x,
                        int lanes, int n, int jac)
{
    double t0 = cpu_now(), acc = 0;
    int left[MAP_BATCH_MAX];
    for (int k = 0; k < lanes; k++) {
        left[k] = n;
        map_batch_start(b, k, p->alpha, &x[k]);
    }
    unsigned done;
    while ((done = map_batch_run(b)) != 0) {
        for (int k = 0; k < lanes; k++) {
            if (!(done >> k & 1))
                continue;
            struct map_state nx;
            struct map_step_info info;
            map_batch_result(b, k, &nx, &info);
            if (jac) {
                double J[2][2];
                map_jacobian(p, p->alpha, &x[k], &nx, &info, J);
                acc += J[0][0];
            }
            x[k] = nx;
            if (--left[k] > 0)
                map_batch_start(b, k, p->alpha, &x[k]);
        }
    }
    (void)acc;
    return cpu_now() - t0;
}

static void compare(double alpha, int lanes, int width, int jac)
{
    struct model_params p = model_paper_params();
    p.alpha = alpha;
    struct map_state xs[ORBITS], xb[ORBITS];
    starts(&p, xs);
    memcpy(xb, xs, sizeof xs);
    struct map_batch *b = map_batch_new(&p, lanes);
    if (map_batch_set_width(b, width) != 0) {
        map_batch_free(b);
        return; /* no AVX2 here */
    }
    double ts[ROUNDS], tb[ROUNDS], ratio[ROUNDS];
    int same = 1;
    for (int r = 0; r < ROUNDS; r++) {
        int n = PER_ROUND / lanes;
        if (r % 2) {
            tb[r] = run_batch(b, &p, xb, lanes, n, jac);
            ts[r] = run_scalar(&p, xs, lanes, n, jac);
        } else {
            ts[r] = run_scalar(&p, xs, lanes, n, jac);
            tb[r] = run_batch(b, &p, xb, lanes, n, jac);
        }
        ratio[r] = tb[r] / ts[r];
        ts[r] *= 1e9 / (n * lanes);
        tb[r] *= 1e9 / (n * lanes);
        same = same && memcmp(xs, xb, sizeof xs) == 0;
    }
    map_batch_free(b);
    char name[64], note[96];
    double ms = bench_median(ts, ROUNDS), mb = bench_median(tb, ROUNDS);
    double mr = bench_median(ratio, ROUNDS);
    snprintf(name, sizeof name, "alpha=%.3f %d lanes x%d%s: batch", alpha, lanes, width,
             jac ? " +Jacobian" : "");
    snprintf(note, sizeof note, "map_step %.1f ns; ratio %.3f (median of %d)%s", ms, mr, ROUNDS,
             same ? "" : "  ORBITS DIFFER");
    bench_report(name, mb, "ns/impact", note);
}

BENCH(bench_batch_lockstep)
{
    static const int lanes[] = {2, 4, 8};
    for (int w = 2; w <= 8; w *= 2)
        for (int i = 0; i < 3; i++)
            compare(1.95, lanes[i], w, 0);
    compare(1.95, 4, 4, 1);
    compare(1.985, 4, 4, 0);
    compare(1.95, 8, 8, 1);
    compare(1.985, 8, 8, 0);
}
