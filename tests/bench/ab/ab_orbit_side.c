/* ab_orbit_side.c: one side of ab_orbit.sh, compiled once against each
 * revision's headers (the old side's symbols are renamed old_* after
 * compilation).  side_batch times n impacts of orbit_advance, as
 * bench_core does, on one of four orbits kept from call to call. */
#include <time.h>

#include "orbit.h"

double side_batch(int which, int n);

static struct orbit orbits[4];
static int ready[4];

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* which: bit 0 the Jacobian, bit 1 alpha 1.985 (A) instead of 1.95 */
double side_batch(int which, int n)
{
    struct orbit *o = &orbits[which];
    if (!ready[which]) {
        struct model_params p = model_paper_params();
        p.alpha = which & 2 ? 1.985 : 1.95;
        int a = which & 2;
        orbit_init(o, &p, 0, 1, 0, -0.5, a ? 0.3 : 0.5, a ? 2.0 : 1.0, which & 1);
        for (int i = 0; i < 10000; i++)
            orbit_advance(o, 0);
        ready[which] = 1;
    }
    double t0 = now();
    for (int i = 0; i < n; i++)
        orbit_advance(o, 0);
    return (now() - t0) / n * 1e9;
}
