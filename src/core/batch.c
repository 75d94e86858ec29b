/* batch.c: lockstep steps of the impact map; see include/batch.h.  The
 * round over the lanes is batch_lanes.h's, on vectors of 2 doubles
 * (batch_v2.c), or where the processor has AVX2 4 (batch_v4.c), or where
 * it has AVX-512F 8 (batch_v8.c). */
#include "batch.h"

#include <math.h>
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

static int have_avx512(void)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    return __builtin_cpu_supports("avx512f");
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
    b->params_ok = model_params_check(p, 0) == 0;
    b->exp_series = p->beta * LOCAL_U <= LOCAL_X;
    int w = have_avx512() && lanes >= 8 ? 8 : have_avx2() && lanes >= 4 ? 4 : 2;
    map_batch_set_width(b, w);
    return b;
}

int map_batch_preferred_lanes(void)
{
    return have_avx512() ? 8 : have_avx2() ? 4 : 0;
}

int map_batch_set_width(struct map_batch *b, int width)
{
    if (width == 2)
        b->round = batch_round_v2;
    else if (width == 4 && have_avx2())
        b->round = batch_round_v4;
    else if (width == 8 && have_avx512())
        b->round = batch_round_v8;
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
    b->pre[lane] = *pre;
    b->aeff[lane] = alpha_eff;
    b->pending |= 1u << lane;
}

/* The step of pending lane i by map_step_begin itself. */
static void begin_lane(struct map_batch *b, int i)
{
    unsigned bit = 1u << i;
    struct map_lane *L = &b->L[i];
    int r = map_step_begin(&b->p, b->aeff[i], &b->pre[i], &b->next[i], &b->info[i], L);
    if (r != MARCH_MORE) {
        b->status[i] = r;
        b->finished |= bit;
        return;
    }
    b->running |= bit;
    if (L->exp_series)
        b->vector |= bit;
    else
        b->vector &= ~bit;
    b->t[i] = L->t;
    b->h[i] = L->h;
    b->k[i] = L->k;
    b->t_max[i] = L->t_max;
    b->al[i] = L->al;
    b->b1a[i] = L->b1a;
    b->b2a[i] = L->b2a;
    b->b3[i] = L->b3;
    b->b4a[i] = L->b4a;
    b->far0[i] = L->far0;
    b->far1[i] = L->far1;
    b->alpha[i] = L->f.alpha;
    b->beta[i] = L->f.beta;
    b->gamma[i] = L->f.gamma;
    b->c[i] = L->f.c;
    b->theta0[i] = L->f.theta0;
    b->sin0[i] = L->f.sin0;
    b->cos0[i] = L->f.cos0;
    b->gob[i] = L->f.gob;
    b->cob[i] = L->f.cob;
    b->v0[i] = L->f.v0;
}

/* map_step_begin's plain path for lane i (map.c: the reset v -> -r v,
 * flight_init, lane_init, and map_batch_start's copy into the lanes'
 * arrays), operation for operation, written straight into place. */
static void begin_plain(struct map_batch *b, int i)
{
    const struct map_state *pre = &b->pre[i];
    const double beta = b->p.beta, gamma = b->p.gamma, r = b->p.r, a = b->aeff[i];
    const double ph = pre->phase;
    struct map_lane *L = &b->L[i];
    struct flight *f = &L->f;
    double sn0, cs0;
    flight_sincos(ph, &sn0, &cs0);
    double s0 = (double)(pre->s > -0.5) - 1.0; /* the wall, 0 or -1, without a branch */
    double vout = -r * pre->v;
    double gob = gamma / beta;
    double c = vout - a * cs0 - gob;
    double cob = c / beta;
    double b3 = beta * beta * beta, b1a = beta * fabs(c), b2a = beta * b1a, b4a = b3 * b1a;
    f->alpha = b->alpha[i] = a;
    f->beta = b->beta[i] = beta;
    f->gamma = b->gamma[i] = gamma;
    f->theta0 = b->theta0[i] = ph;
    f->sin0 = b->sin0[i] = sn0;
    f->cos0 = b->cos0[i] = cs0;
    f->s0 = s0;
    f->v0 = b->v0[i] = vout;
    f->gob = b->gob[i] = gob;
    f->c = b->c[i] = c;
    f->cob = b->cob[i] = cob;
    L->t = b->t[i] = 0;
    L->h = b->h[i] = H_FIRST;
    L->t_max = b->t_max[i] = MAP_MAX_FLIGHT;
    L->k = 0;
    b->k[i] = 0;
    L->far0 = b->far0[i] = -s0;
    L->far1 = b->far1[i] = s0 + 1.0;
    L->al = b->al[i] = fabs(a);
    L->b3 = b->b3[i] = b3;
    L->b1a = b->b1a[i] = b1a;
    L->b2a = b->b2a[i] = b2a;
    L->b4a = b->b4a[i] = b4a;
    L->exp_series = b->exp_series;
    L->from_phase = ph;
    L->from_periods = pre->periods;
    L->launch_abs = ph;
    L->normal = 1;
    struct map_step_info *info = &b->info[i];
    info->delta = info->stick_time = 0;
    info->launch_phase = ph;
    info->launch_v = vout;
    info->launch_s = s0;
    info->steps = 0;
    info->status = MAP_OK;
    info->trig_valid = 0;
    info->sin_launch = info->cos_launch = info->sin_arrival = info->E_arrival = 0;
}

/* Begins the pending steps: those on map_step_begin's plain path (the
 * test below is its own, in its order) by begin_plain, the rest through
 * map_step_begin itself. */
static void begin_pending(struct map_batch *b)
{
    const double beta = b->p.beta, gamma = b->p.gamma, r = b->p.r;
    for (unsigned m = b->pending; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        const struct map_state *pre = &b->pre[i];
        double a = b->aeff[i], vin = fabs(pre->v);
        int ok = b->params_ok && isfinite(a) && isfinite(pre->phase) && isfinite(pre->v) &&
                 fabs(pre->phase) <= FLIGHT_SINCOS_MAX;
        /* map_step's chatter pre-test: not a candidate */
        ok = ok && !(pre->v == 0 || vin < MAP_CHATTER_V ||
                     r * r * vin * vin <
                         2.0 * MAP_CHATTER_HEIGHT * (fabs(a) * (1.0 + beta) + fabs(gamma)));
        if (!ok) {
            begin_lane(b, i);
            continue;
        }
        begin_plain(b, i);
        b->running |= 1u << i;
        if (b->exp_series)
            b->vector |= 1u << i;
        else
            b->vector &= ~(1u << i);
    }
    b->pending = 0;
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
    for (;;) {
        if (b->pending)
            begin_pending(b);
        if (b->finished || !b->running)
            break;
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
