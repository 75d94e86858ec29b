/* batch.c: lockstep steps of the impact map; see include/batch.h.  The
 * round over the lanes is batch_lanes.h's, on vectors of 2 doubles
 * (batch_v2.c) or, where the processor has AVX2, 4 (batch_v4.c). */
#include "batch.h"

#include <stdlib.h>

#include "batch_impl.h"
#include "flight.h"
#include "march.h"
#include "xalloc.h"

static int have_avx2(void)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    return __builtin_cpu_supports("avx2");
#else
    return 0;
#endif
}

struct map_batch *map_batch_new(const struct model_params *p, int lanes)
{
    if (lanes < 1 || lanes > MAP_BATCH_MAX)
        return 0;
    struct map_batch *b = xcalloc(1, sizeof *b);
    b->p = *p;
    b->lanes = lanes;
    map_batch_set_width(b, have_avx2() ? 4 : 2);
    return b;
}

int map_batch_set_width(struct map_batch *b, int width)
{
    if (width == 2)
        b->round = batch_round_v2;
    else if (width == 4 && have_avx2())
        b->round = batch_round_v4;
    else
        return -1;
    b->width = width;
    return 0;
}

int map_batch_width(const struct map_batch *b)
{
    return b->width;
}

void map_batch_free(struct map_batch *b)
{
    free(b);
}

void map_batch_start(struct map_batch *b, int lane, double alpha_eff, const struct map_state *pre)
{
    unsigned bit = 1u << lane;
    struct map_lane *L = &b->L[lane];
    int r = map_step_begin(&b->p, alpha_eff, pre, &b->next[lane], &b->info[lane], L);
    if (r != MARCH_MORE) {
        b->status[lane] = r;
        b->finished |= bit;
        return;
    }
    b->running |= bit;
    if (L->exp_series)
        b->vector |= bit;
    else
        b->vector &= ~bit;
    b->t[lane] = L->t;
    b->h[lane] = L->h;
    b->k[lane] = L->k;
    b->t_max[lane] = L->t_max;
    b->al[lane] = L->al;
    b->b1a[lane] = L->b1a;
    b->b2a[lane] = L->b2a;
    b->b3[lane] = L->b3;
    b->b4a[lane] = L->b4a;
    b->far0[lane] = L->far0;
    b->far1[lane] = L->far1;
    b->alpha[lane] = L->f.alpha;
    b->beta[lane] = L->f.beta;
    b->gamma[lane] = L->f.gamma;
    b->c[lane] = L->f.c;
    b->theta0[lane] = L->f.theta0;
    b->sin0[lane] = L->f.sin0;
    b->cos0[lane] = L->f.cos0;
    b->gob[lane] = L->f.gob;
    b->cob[lane] = L->f.cob;
    b->v0[lane] = L->f.v0;
}

enum map_status map_batch_result(const struct map_batch *b, int lane, struct map_state *next,
                                 struct map_step_info *info)
{
    *next = b->next[lane];
    if (info)
        *info = b->info[lane];
    return (enum map_status)b->status[lane];
}

/* Lane i's march ended with status r. */
static void lane_done(struct map_batch *b, int i, int r)
{
    b->status[i] = map_step_end(&b->L[i], r, &b->next[i], &b->info[i]);
    b->running &= ~(1u << i);
    b->finished |= 1u << i;
}

void batch_lane_point(struct map_batch *b, int i, const struct flight_point *pt)
{
    struct map_lane *L = &b->L[i];
    L->t = b->t[i];
    L->h = b->h[i];
    L->k = (int)b->k[i];
    int r = map_lane_point(L, pt);
    if (r != MARCH_MORE) {
        lane_done(b, i, r);
        return;
    }
    b->t[i] = L->t;
    b->h[i] = L->h;
    b->k[i] = L->k;
}

void batch_lane_impact(struct map_batch *b, int i, double t_imp, int wall, int steps, double v,
                       double sn, double E)
{
    struct map_lane *L = &b->L[i];
    /* the march's epilogue: an arrival never points away from its wall */
    if (wall == 0 ? v < 0 : v > 0)
        v = 0;
    L->t_imp = t_imp;
    L->wall = wall;
    L->steps = steps;
    L->v_imp = v;
    L->end_sn = sn;
    L->end_E = E;
    lane_done(b, i, MAP_OK);
}

unsigned map_batch_run(struct map_batch *b)
{
    while (!b->finished && b->running) {
        if (b->running & b->vector)
            b->round(b);
        unsigned own = b->running & ~b->vector;
        for (int i = 0; own; i++, own >>= 1)
            if (own & 1) {
                struct flight_point pt;
                flight_eval_inline(&b->L[i].f, b->t[i], &pt);
                batch_lane_point(b, i, &pt);
            }
    }
    unsigned done = b->finished;
    b->finished = 0;
    return done;
}
