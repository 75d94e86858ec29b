/* batch.c: lockstep steps of the impact map; see include/batch.h.
 *
 * Each round evaluates the flight of every running lane at its next march
 * point, then lets each lane take its step (map_lane_point, march.h).  The
 * evaluations in the long form of flight_eval (t >= FLIGHT_SHORT_T, the
 * march's usual case) are computed BATCH_VW lanes at a time with GCC's
 * vector extensions: flight_sincos and the flight formulas written on
 * vectors, operation for operation as flight.h writes them, so every lane
 * gets the bits flight_eval gives it (IEEE add, subtract, multiply are the
 * same on vectors; -std=c17 forbids contraction into FMA).  expm1 is
 * libm's, called per lane; the short form, the launch point and arguments
 * beyond FLIGHT_SINCOS_MAX go through flight_eval_inline itself. */
#include "batch.h"

#include <stdint.h>
#include <stdlib.h>

#include "flight.h"
#include "march.h"
#include "xalloc.h"

/* Doubles per vector: 2 is one SSE2 register (the baseline x86-64 build);
 * wider vectors are split by the compiler into such operations. */
#ifndef BATCH_VW
#define BATCH_VW 2
#endif

typedef double vd __attribute__((vector_size(BATCH_VW * sizeof(double))));
typedef uint64_t vu __attribute__((vector_size(BATCH_VW * sizeof(double))));

struct map_batch {
    struct model_params p;
    int lanes;
    unsigned running, finished; /* bit masks of lanes */
    struct map_lane L[MAP_BATCH_MAX];
    struct flight_point pt[MAP_BATCH_MAX];
    struct map_state next[MAP_BATCH_MAX];
    struct map_step_info info[MAP_BATCH_MAX];
    int status[MAP_BATCH_MAX];
};

struct map_batch *map_batch_new(const struct model_params *p, int lanes)
{
    if (lanes < 1 || lanes > MAP_BATCH_MAX)
        return 0;
    struct map_batch *b = xcalloc(1, sizeof *b);
    b->p = *p;
    b->lanes = lanes;
    return b;
}

void map_batch_free(struct map_batch *b)
{
    free(b);
}

void map_batch_start(struct map_batch *b, int lane, double alpha_eff, const struct map_state *pre)
{
    unsigned bit = 1u << lane;
    int r = map_step_begin(&b->p, alpha_eff, pre, &b->next[lane], &b->info[lane], &b->L[lane]);
    if (r == MARCH_MORE) {
        b->running |= bit;
    } else {
        b->status[lane] = r;
        b->finished |= bit;
    }
}

enum map_status map_batch_result(const struct map_batch *b, int lane, struct map_state *next,
                                 struct map_step_info *info)
{
    *next = b->next[lane];
    if (info)
        *info = b->info[lane];
    return (enum map_status)b->status[lane];
}

/* flight_sincos (flight.h) on a vector, operation for operation; every
 * element of x must lie within +-FLIGHT_SINCOS_MAX.  The quadrant k mod 4
 * is read from the low bits of x 2/pi + 0x1.8p52, whose significand holds
 * 2^51 + k exactly (|k| < 2^51): the same k mod 4 as flight_sincos's
 * (int64_t) k. */
static inline void sincos_v(vd x, vd *s_out, vd *c_out)
{
    const double two_over_pi = 6.36619772367581382433e-01;
    const double pio2_1 = 1.57079632673412561417e+00;
    const double pio2_2 = 6.07710050630396597660e-11;
    const double pio2_2t = 2.02226624879595063154e-21;
    const double shift = 0x1.8p52;
    vd ks = x * two_over_pi + shift;
    vd kd = ks - shift;
    vd r = x - kd * pio2_1;
    vd w = kd * pio2_2;
    vd y = r - w;
    vd yl = ((r - y) - w) - kd * pio2_2t;
    vd z = y * y, z2 = z * z;
    vd rs = (8.33333333332248946124e-03 + z * (-1.98412698298579493134e-04 +
             z * 2.75573137070700676789e-06)) +
            z * z2 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
    vd v = z * y;
    vd sn = y - ((z * (0.5 * yl - v * rs) - yl) - v * -1.66666666666666324348e-01);
    vd rc = z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 +
                 z * 2.48015872894767294178e-05)) +
            z2 * z2 * (-2.75573143513906633035e-07 + z * (2.08757232129817482790e-09 +
                       z * -1.13596475577881948265e-11));
    vd hz = 0.5 * z, wc = 1.0 - hz;
    vd cs = wc + (((1.0 - wc) - hz) + (z * rc - y * yl));
    vu q = (vu)ks, bs = (vu)sn, bc = (vu)cs;
    vu swap = -(q & 1), so = (bs & ~swap) | (bc & swap), co = (bc & ~swap) | (bs & swap);
    so ^= (q & 2) << 62;
    co ^= ((q + 1) & 2) << 62;
    *s_out = (vd)so;
    *c_out = (vd)co;
}

/* The long form of flight_eval_inline for the BATCH_VW lanes idx[0..]. */
static void eval_long_v(struct map_batch *b, const int *idx)
{
    vd t, th, al, be, s0, gob, cob, c;
    for (int j = 0; j < BATCH_VW; j++) {
        const struct flight *f = &b->L[idx[j]].f;
        t[j] = b->L[idx[j]].t;
        th[j] = f->theta0;
        al[j] = f->alpha;
        be[j] = f->beta;
        s0[j] = f->sin0;
        gob[j] = f->gob;
        cob[j] = f->cob;
        c[j] = f->c;
    }
    vd sn, cs, em;
    sincos_v(th + t, &sn, &cs);
    vd mbt = -be * t;
    for (int j = 0; j < BATCH_VW; j++)
        em[j] = expm1(mbt[j]);
    vd E = 1.0 + em;
    vd ds = al * (sn - s0) + gob * t - cob * em;
    vd v = al * cs + gob + c * E;
    vd bcE = be * c * E;
    vd acc = -al * sn - bcE;
    vd jerk = -al * cs + be * bcE;
    for (int j = 0; j < BATCH_VW; j++) {
        struct flight_point *o = &b->pt[idx[j]];
        o->ds = ds[j];
        o->v = v[j];
        o->acc = acc[j];
        o->jerk = jerk[j];
        o->E = E[j];
        o->sn = sn[j];
        o->cs = cs[j];
    }
}

/* The flight of every running lane at its next point. */
static void eval_round(struct map_batch *b)
{
    int idx[MAP_BATCH_MAX + BATCH_VW], m = 0;
    for (int i = 0; i < b->lanes; i++) {
        if (!(b->running >> i & 1))
            continue;
        const struct map_lane *L = &b->L[i];
        double t = L->t, x = L->f.theta0 + t;
        if (t >= FLIGHT_SHORT_T && x <= FLIGHT_SINCOS_MAX && x >= -FLIGHT_SINCOS_MAX)
            idx[m++] = i;
        else
            flight_eval_inline(&L->f, t, &b->pt[i]);
    }
    if (m == 0)
        return;
    /* pad the last vector with copies of a lane (their results are the
     * same values written again) */
    while (m % BATCH_VW)
        idx[m++] = idx[0];
    for (int k = 0; k < m; k += BATCH_VW)
        eval_long_v(b, idx + k);
}

unsigned map_batch_run(struct map_batch *b)
{
    while (!b->finished && b->running) {
        eval_round(b);
        for (int i = 0; i < b->lanes; i++) {
            if (!(b->running >> i & 1))
                continue;
            int r = map_lane_point(&b->L[i], &b->pt[i]);
            if (r != MARCH_MORE) {
                b->status[i] = map_step_end(&b->L[i], r, &b->next[i], &b->info[i]);
                b->running &= ~(1u << i);
                b->finished |= 1u << i;
            }
        }
    }
    unsigned done = b->finished;
    b->finished = 0;
    return done;
}
