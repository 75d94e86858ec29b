/* ab_step_side.c: one side of ab_step.sh, compiled once against each
 * revision's headers (the old side's symbols are renamed old_* after
 * compilation).  side_step_batch times n impacts of the engine's
 * per-impact path at its defaults (alpha 1.985, sigma 0.01) on one of
 * four trajectories kept from call to call: orbit_advance with the
 * Lyapunov estimate (mode 0), engine_step with hop tracking (1), without
 * (2), and with hop tracking and basin labels from a 2 x 256 x 256 grid
 * (3; its cells filled with blocks of two labels, not classified: the
 * lookup costs the same; settled as the engine settles its grid where the
 * revision has hop_grid_settle). */
#include <stdlib.h>
#include <time.h>

#include "engine.h"
#include "hop.h"
#include "internal.h"
#include "orbit.h"

double side_step_batch(int mode, int n);

static struct engine_traj trajs[4];
static int ready[4];
static struct attr_set set;
static struct hop_grid grid;
static int have_set;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double side_step_batch(int mode, int n)
{
    struct engine_traj *t = &trajs[mode];
    struct engine_impact x;
    struct orbit_impact im;
    uint32_t bin;
    if (!have_set) {
        struct engine_config c;
        engine_default_config(&c);
        struct attr_config ac = engine_attr_config(&c);
        if (attr_find(&c.p, &ac, &set) != 0 || hop_grid_init(&grid, 256, 256, 4.0, 100) != 0)
            abort();
        for (uint64_t i = 0; i < hop_grid_cells(&grid); i++)
            grid.cell[i] = (int8_t)((i / 4096) % 2);
#ifdef HAVE_SETTLE
        hop_grid_settle(&grid); /* as the engine does with a filled grid */
#endif
        have_set = 1;
    }
    if (!ready[mode]) {
        struct engine_config c;
        engine_default_config(&c);
        c.sigma = 0.01;
        c.hop_off = mode == 2;
        engine_config_check(&c, 0);
        engine_traj_init(t, &c);
        engine_traj_set_attrs(t, &set);
        if (mode == 3)
            engine_traj_set_grid(t, &grid);
        for (int i = 0; i < 20000; i++)
            engine_step(t, &x, &bin);
        ready[mode] = 1;
    }
    double t0 = now();
    for (int i = 0; i < n; i++)
        if (mode == 0)
            orbit_advance(&t->o, &im);
        else
            engine_step(t, &x, &bin);
    return (now() - t0) / n * 1e9;
}
