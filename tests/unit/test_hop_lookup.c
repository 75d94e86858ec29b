/* hop_grid_lookup against its definition written out directly (hop.h): the
 * label of the cell holding the state if it and its (up to) eight
 * neighbours (the phase wrapping round, v clipped at the grid's ends)
 * share it, else HOP_BASIN_UNCERTAIN; on random grids of a few labels and
 * random states, phases exactly on cell edges and at the ends of [0, 2 pi)
 * included; with and without the precomputed results of hop_grid_settle. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hop.h"
#include "rng.h"
#include "testlib.h"
#include "xalloc.h"

static int ref_lookup(const struct hop_grid *g, const struct map_state *x)
{
    if (!g->cell || !isfinite(x->v) || !isfinite(x->phase))
        return HOP_BASIN_UNCERTAIN;
    int w = x->s > -0.5 ? 0 : 1;
    double av = w == 0 ? x->v : -x->v;
    if (!(av > 0) || av > g->vmax)
        return HOP_BASIN_UNCERTAIN;
    int iv = (int)(av / g->vmax * g->nv);
    if (iv >= g->nv)
        iv = g->nv - 1;
    double ph = x->phase - MODEL_TWO_PI * floor(x->phase / MODEL_TWO_PI);
    int ip = (int)(ph / MODEL_TWO_PI * g->nphase);
    if (ip >= g->nphase)
        ip = g->nphase - 1;
    const int8_t *c = g->cell + (size_t)w * (size_t)g->nv * (size_t)g->nphase;
    int lab = c[(size_t)iv * (size_t)g->nphase + (size_t)ip];
    if (lab < 0)
        return HOP_BASIN_UNCERTAIN;
    for (int jv = iv - 1; jv <= iv + 1; jv++)
        for (int jp = ip - 1; jp <= ip + 1; jp++) {
            if (jv < 0 || jv >= g->nv)
                continue;
            int kp = ((jp % g->nphase) + g->nphase) % g->nphase;
            if (c[(size_t)jv * (size_t)g->nphase + (size_t)kp] != lab)
                return HOP_BASIN_UNCERTAIN;
        }
    return lab;
}

TEST(hop_grid_lookup_matches_definition)
{
    struct rng r;
    rng_seed(&r, 99, 1);
    const int sizes[4][2] = {{16, 24}, {7, 5}, {64, 64}, {9, 11}};
    int differ = 0, labelled = 0, n = 0;
    for (int s = 0; s < 4; s++) {
        struct hop_grid g, settled = {0};
        REQUIRE(hop_grid_init(&g, sizes[s][0], sizes[s][1], 3.0, 10) == 0);
        /* blocks of 4 x 4 cells of labels 0 and 1, a few uncertain cells */
        for (uint64_t i = 0; i < hop_grid_cells(&g); i++) {
            uint64_t iv = i / (uint64_t)g.nphase % (uint64_t)g.nv, ip = i % (uint64_t)g.nphase;
            double u = rng_symmetric(&r);
            g.cell[i] = (int8_t)(u < -0.98 ? HOP_BASIN_UNCERTAIN : (int)((iv / 4 + ip / 4) % 2));
            if (s == 3) /* the last grid: independent cells, mostly 0 */
                g.cell[i] = (int8_t)(u < 0.85 ? 0 : u < 0.97 ? 1 : HOP_BASIN_UNCERTAIN);
        }
        for (int k = 0; k < TEST_SAMPLE(200000); k++) {
            double a = rng_symmetric(&r), b = rng_symmetric(&r);
            struct map_state x = {.phase = (a + 1) * (0.5 * MODEL_TWO_PI), .s = (k & 1) ? 0.0 : -1.0};
            double v = (b + 1) * 1.6; /* past vmax too */
            x.v = (k & 1) ? v : -v;
            switch (k % 7) {
            case 0: /* on a phase edge, or an ulp off it */
                x.phase = (double)(k % g.nphase) / g.nphase * MODEL_TWO_PI;
                if (k & 2)
                    x.phase = nextafter(x.phase, (k & 4) ? 0 : HUGE_VAL);
                break;
            case 1: x.phase = nextafter(MODEL_TWO_PI, 0); break;
            case 2: x.phase = 0; break;
            case 3: x.phase += (k & 2) ? MODEL_TWO_PI : -MODEL_TWO_PI; break; /* unreduced */
            case 4: /* v on a cell edge, or an ulp off it */
                v = (double)(k % g.nv) / g.nv * g.vmax;
                if (k & 2)
                    v = nextafter(v, (k & 4) ? 0 : HUGE_VAL);
                x.v = (k & 1) ? v : -v;
                break;
            default: break;
            }
            int l = hop_grid_lookup(&g, &x), e = ref_lookup(&g, &x);
            n++;
            labelled += e >= 0;
            if (l != e && differ++ < 5)
                CHECK_MSG(0, "grid %d: v %.17g phase %.17g: %d, definition %d", s, x.v, x.phase,
                          l, e);
            /* the settled grid (one precomputed byte per cell) answers the same */
            if (!settled.sure) {
                settled = g;
                settled.cell = xmalloc((size_t)hop_grid_cells(&g));
                memcpy(settled.cell, g.cell, (size_t)hop_grid_cells(&g));
                hop_grid_settle(&settled);
            }
            int ls = hop_grid_lookup(&settled, &x);
            if (ls != e && differ++ < 5)
                CHECK_MSG(0, "settled grid %d: v %.17g phase %.17g: %d, definition %d", s, x.v,
                          x.phase, ls, e);
        }
        hop_grid_free(&settled);
        hop_grid_free(&g);
    }
    CHECK_INT(differ, 0);
    CHECK(labelled > n / 10 && labelled < n); /* both outcomes occur */
}
