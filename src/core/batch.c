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
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
typedef int64_t vi __attribute__((vector_size(BATCH_VW * sizeof(double)))); /* masks */

/* Elementwise helpers, each the exact vector form of its scalar: a select
 * by a mask (all ones / zero per element), map.c's dmin and dmax (the same
 * comparisons), fabs (the sign bit cleared), sqrt (correctly rounded, as
 * sqrt), and "any element set". */
static inline vd sel(vi m, vd a, vd b)
{
    return (vd)(((vu)m & (vu)a) | (~(vu)m & (vu)b));
}
static inline vd vmin(vd a, vd b) { return sel(a < b, a, b); }
static inline vd vmax(vd a, vd b) { return sel(a > b, a, b); }
static inline vd vabs(vd x) { return (vd)((vu)x & 0x7fffffffffffffffu); }
static inline vd vsqrt(vd x)
{
    vd r;
#if defined(__SSE2__)
    /* the instruction itself: sqrt of a negative element is a NaN without
     * the library's errno path (such elements are never selected) */
    for (int j = 0; j < BATCH_VW; j += 2) {
        __m128d e = _mm_loadu_pd((const double *)&x + j);
        _mm_storeu_pd((double *)&r + j, _mm_sqrt_pd(e));
    }
#else
    for (int j = 0; j < BATCH_VW; j++)
        r[j] = __builtin_sqrt(x[j]);
#endif
    return r;
}
static inline int any(vi m)
{
    int64_t o = 0;
    for (int j = 0; j < BATCH_VW; j++)
        o |= m[j];
    return o != 0;
}
static inline vd splat(double x)
{
    vd r;
    for (int j = 0; j < BATCH_VW; j++)
        r[j] = x;
    return r;
}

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

/* ---- the march step on vectors -------------------------------------------
 * march_point_inline (map.c) for BATCH_VW lanes at once, in the cases that
 * make up nearly every step: no wall within MAP_WALL_TOL, the certified
 * step, and the end game after a shortened one.  Every expression is
 * map.c's, operation for operation, and every branch a select by a mask,
 * so each lane gets the bits map.c gives it.  A lane in any other case (a
 * wall within the tolerance, the certified bracket, a step below the
 * resolution of t, the work bound, g2 not by its series) is left untouched
 * and stepped by map_lane_point itself. */

enum { OUT_STEP, OUT_IMPACT, OUT_SCALAR };

/* The lane constants and the point, gathered from BATCH_VW lanes. */
struct vlanes {
    vd t, h, al, b3, b1a, b2a, b4a, far0, far1, alpha, beta, gamma, c;
    vd ds, v, acc, jerk, E, sn, cs;
};

/* map.c's first_root, clear_of, sup_q. */
static inline vd first_root_v(vd d, vd w, vd K)
{
    vd disc = w * w + 2.0 * K * d;
    vd sq = vsqrt(disc);
    vd ra = (sq - w) / K, rb = 2.0 * d / (w + sq);
    vi wle = w <= 0.0;
    vd pos = sel(wle, ra, rb), neg = sel(wle | (disc < 0.0), splat(HUGE_VAL), rb);
    return sel(K > 0.0, pos, neg);
}
static inline vi clear_of_v(vd d, vd w, vd K, vd h)
{
    vi ok = d - h * (w + 0.5 * K * h) > 0.0;
    vi vert = (K < 0.0) & (w > 0.0) & (w < -K * h);
    return ok & (~vert | (2.0 * d * -K > w * w));
}
static inline vd sup_q_v(vd b, vd c, vd h)
{
    vd m = vmax(h * (b + c * h), splat(0.0));
    vi vert = (c < 0.0) & (b > 0.0) & (b < -2.0 * c * h);
    return sel(vert, b * b / (-4.0 * c), m);
}

/* map.c's sin_small, one_minus_cos_small, g2_small. */
static inline vd sin_small_v(vd u, vd *u_minus_sin)
{
    vd z = u * u, z2 = z * z, z4 = z2 * z2;
    vd p = ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040 + z * (1.0 / 362880))) +
           z4 * ((-1.0 / 39916800 + z * (1.0 / 6227020800.0)) +
                 z2 * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)) +
                 z4 * (-1.0 / 121645100408832000.0));
    vd r = (u * z) * p;
    *u_minus_sin = -r;
    return u + r;
}
static inline vd one_minus_cos_small_v(vd u)
{
    vd z = u * u, z2 = z * z, z4 = z2 * z2;
    vd p = ((0.5 + z * (-1.0 / 24)) + z2 * (1.0 / 720 + z * (-1.0 / 40320))) +
           z4 * ((1.0 / 3628800 + z * (-1.0 / 479001600)) +
                 z2 * (1.0 / 87178291200.0 + z * (-1.0 / 20922789888000.0)) +
                 z4 * (1.0 / 6402373705728000.0 + z * (-1.0 / 2432902008176640000.0)));
    return z * p;
}
static inline vd g2_small_v(vd x)
{
    vd x2 = x * x, x4 = x2 * x2;
    return ((0.5 - x * (1.0 / 6)) + x2 * (1.0 / 24 - x * (1.0 / 120))) +
           x4 * ((1.0 / 720 - x * (1.0 / 5040)) + x2 * (1.0 / 40320 - x * (1.0 / 362880)) +
                 x4 * ((1.0 / 3628800 - x * (1.0 / 39916800)) + x2 * (1.0 / 479001600)));
}

/* map.c's near_eval with g2 by its series. */
struct vnear {
    vd incr, v, sn, cs, E;
};
static inline void near_eval_v(const struct vlanes *P, vd u, struct vnear *o)
{
    vd tms, su = sin_small_v(u, &tms), cm = one_minus_cos_small_v(u);
    vd x = P->beta * u;
    vd q = u * u * g2_small_v(x);
    vd phi1 = u - P->beta * q;
    vd em = -P->beta * phi1;
    o->incr = P->v * phi1 + P->alpha * (P->cs * (P->beta * q - tms) - P->sn * cm) +
              P->gamma * q;
    o->v = P->v * (1.0 + em) + P->alpha * (P->cs * (-cm - em) - P->sn * su) +
           P->gamma * phi1;
    o->sn = P->sn + (P->cs * su - P->sn * cm);
    o->cs = P->cs - (P->sn * su + P->cs * cm);
    o->E = P->E + P->E * em;
}

/* map.c's polish from u with lo = 0 for the lanes of `act`: returns the
 * lanes that converged to a zero in [0, hi], with *u_io and *np there. */
static vi polish_v(const struct vlanes *P, vi act, vd sg, vd d, vd C, vd K2, vd C5, vd hi,
                   vd *u_io, struct vnear *np)
{
    vd u = *u_io;
    vi fin = {0}, ok = {0};
    for (int i = 0; i < 4; i++) {
        vi live = act & ~fin;
        if (!any(live))
            break;
        struct vnear n;
        near_eval_v(P, u, &n);
        vd bcE = P->beta * P->c * n.E;
        vd acc = -P->alpha * n.sn - bcE;
        vd V = sg * n.v, a = sg * acc, iV = 1.0 / V;
        vd D = d - sg * n.incr;
        vd dl = D * iV;
        vd x = dl * (1.0 - 0.5 * a * dl * iV);
        vd tol = POLISH_TOL * (P->t + vabs(u));
        vi done = C * vabs(dl * dl * dl) <= tol;
        vd jerk = -P->alpha * n.cs + P->beta * bcE;
        vd snap = P->alpha * n.sn - P->beta * P->beta * bcE;
        vi quart = live & ~done & (vabs(dl) <= POLY_DL) &
                   (C5 * vabs(32.0 * dl * dl * dl * dl * dl) <= tol);
        if (any(quart)) {
            vd j = sg * jerk, c4 = sg * snap;
            for (int k = 0; k < 3 && any(quart); k++) {
                vd r = D - x * (V + x * (0.5 * a + x * (j * (1.0 / 6) + x * c4 * (1.0 / 24))));
                vd e = x * (a + x * (0.5 * j + x * c4 * (1.0 / 6)));
                vd dx = r * iV * (1.0 - e * iV);
                x = sel(quart, x + dx, x);
                vi dn = K2 * dx * dx <= tol;
                done |= quart & dn;
                quart &= ~dn;
            }
        }
        vi fd = live & done;
        u = sel(live, u + x, u);
        vi good = fd & (u >= 0.0) & (u <= hi) & (vabs(u) <= LOCAL_U);
        vd bx = P->beta * x;
        np->v = sel(good, n.v + x * (acc + x * (0.5 * jerk + x * snap * (1.0 / 6))), np->v);
        np->sn = sel(good, n.sn + x * (n.cs - x * (0.5 * n.sn + x * n.cs * (1.0 / 6))), np->sn);
        np->cs = sel(good, n.cs - x * (n.sn + x * (0.5 * n.cs - x * n.sn * (1.0 / 6))), np->cs);
        np->E = sel(good, n.E * (1.0 - bx * (1.0 - 0.5 * bx * (1.0 - bx * (1.0 / 3)))), np->E);
        *u_io = sel(good, u, *u_io);
        ok |= good;
        fin |= fd;
    }
    return ok;
}

/* One march step of the BATCH_VW lanes idx[0..] (valid[j]: a real lane,
 * not padding): out[j] is OUT_STEP (the lane's t, h, k moved on),
 * OUT_IMPACT (its impact located, as the march locates it) or OUT_SCALAR
 * (untouched: map_lane_point must take this step). */
static void step_v(struct map_batch *b, const int *idx, const int *valid, int *out)
{
    struct vlanes P;
    vd kk;
    for (int j = 0; j < BATCH_VW; j++) {
        const struct map_lane *L = &b->L[idx[j]];
        const struct flight_point *pt = &b->pt[idx[j]];
        P.t[j] = L->t;
        P.h[j] = L->h;
        P.al[j] = L->al;
        P.b3[j] = L->b3;
        P.b1a[j] = L->b1a;
        P.b2a[j] = L->b2a;
        P.b4a[j] = L->b4a;
        P.far0[j] = L->far0;
        P.far1[j] = L->far1;
        P.alpha[j] = L->f.alpha;
        P.beta[j] = L->f.beta;
        P.gamma[j] = L->f.gamma;
        P.c[j] = L->f.c;
        P.ds[j] = pt->ds;
        P.v[j] = pt->v;
        P.acc[j] = pt->acc;
        P.jerk[j] = pt->jerk;
        P.E[j] = pt->E;
        P.sn[j] = pt->sn;
        P.cs[j] = pt->cs;
        kk[j] = L->k;
    }
    vd v = P.v, h = P.h;
    vd d_up = P.far0 - P.ds, d_lo = P.far1 + P.ds;
    vi hit = ((d_up <= MAP_WALL_TOL) & (v >= 0.0)) | ((d_lo <= MAP_WALL_TOL) & (v <= 0.0));
    /* the certified step (struct local, k_bounds, cert_step) */
    vd dd_up = vmax(d_up - MARCH_MARGIN, splat(0.0)), dd_lo = vmax(d_lo - MARCH_MARGIN, splat(0.0));
    vd A = P.acc, qb = P.jerk * (1.0 / 3);
    vd qc = (P.alpha * P.sn - P.b3 * P.c * P.E) * (1.0 / 12);
    vd S60 = (P.al + P.b4a * P.E) * (1.0 / 60);
    vd M = P.al + P.b1a * P.E;
    vd rr = S60 * h * h * h;
    vd Kup = vmin(A + sup_q_v(qb, qc, h) + rr, M);
    vd Klo = vmax(A - sup_q_v(-qb, -qc, h) - rr, -M);
    vi cu = clear_of_v(dd_up, v, Kup, h), cl = clear_of_v(dd_lo, -v, -Klo, h);
    vi whole = cu & cl;
    vd r_up = sel(cu, splat(HUGE_VAL), first_root_v(dd_up, v, Kup));
    vd r_lo = sel(cl, splat(HUGE_VAL), first_root_v(dd_lo, -v, -Klo));
    vd step = sel(whole, h, vmin(h, vmin(r_up, r_lo)));
    vi w0 = r_up <= r_lo; /* the wall approached is 0 */
    /* the end game (map.c's endgame) */
    vi eg = ~hit & ~whole & (step <= ENDGAME_STEP);
    vi found = {0};
    vd u = {0};
    struct vnear np = {{0}, {0}, {0}, {0}, {0}};
    if (any(eg)) {
        vd sg = sel(w0, splat(1.0), splat(-1.0));
        vd J = P.al + P.b2a * P.E;
        vd d = sel(w0, d_up, d_lo);
        vd V = sg * v, a = sg * A;
        vd he = step * (4.0 / 3) + 1e-300;
        vd vmn = V + vmin(splat(0.0), he * (a - 0.5 * J * he));
        vd d_far = sel(w0, dd_lo, dd_up);
        eg &= (vmn > 0.0) & (d_far + vmin(splat(0.0), he * (V - 0.5 * M * he)) > 0.0);
        if (any(eg)) {
            vd ivm = 1.0 / vmn, rv = M * ivm, C = J * ivm * (1.0 / 6) + 0.5 * rv * rv;
            vd bq = sg * qb, cq = sg * qc;
            vd g0 = d - step * (V + step * (0.5 * a + step * (bq * 0.5 + step * cq * 0.5)));
            vd g1 = V + step * (a + step * (1.5 * bq + step * 2.0 * cq));
            vd g2 = a + step * (3.0 * bq + step * 6.0 * cq);
            vd ig1 = 1.0 / g1, x = g0 * ig1;
            u = step + x * (1.0 - 0.5 * g2 * x * ig1);
            u = sel((u >= 0.0) & (u <= he), u, step);
            found = polish_v(&P, eg, sg, d, C, 0.5 * rv, S60 * 0.5 * ivm, he, &u, &np);
        }
    }
    for (int j = 0; j < BATCH_VW; j++) {
        if (!valid[j])
            continue;
        struct map_lane *L = &b->L[idx[j]];
        if (hit[j]) {
            out[j] = OUT_SCALAR;
        } else if (found[j]) {
            /* located (march's epilogue) */
            double vi_ = np.v[j];
            int wall = w0[j] ? 0 : -1;
            if (wall == 0 ? vi_ < 0 : vi_ > 0)
                vi_ = 0;
            L->t_imp = P.t[j] + u[j];
            L->wall = wall;
            L->steps = (int)kk[j] + 1;
            L->v_imp = vi_;
            L->end_sn = np.sn[j];
            L->end_E = np.E[j];
            out[j] = OUT_IMPACT;
        } else if (!whole[j] && step[j] < BRACKET_STEP) {
            out[j] = OUT_SCALAR;
        } else {
            double t = P.t[j], s = step[j], t1 = t + s;
            if (!(t1 > t) || t1 > L->t_max || !isfinite(t1) || L->k + 1 >= MAP_MAX_STEPS) {
                out[j] = OUT_SCALAR;
                continue;
            }
            L->t = t1;
            L->h = whole[j] ? (2.0 * h[j] < H_MAX ? 2.0 * h[j] : H_MAX)
                            : (2.0 * s > 1e-300 ? 2.0 * s : 1e-300);
            L->k++;
            out[j] = OUT_STEP;
        }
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

/* A lane's march ended with status r. */
static void lane_done(struct map_batch *b, int i, int r)
{
    b->status[i] = map_step_end(&b->L[i], r, &b->next[i], &b->info[i]);
    b->running &= ~(1u << i);
    b->finished |= 1u << i;
}

unsigned map_batch_run(struct map_batch *b)
{
    while (!b->finished && b->running) {
        eval_round(b);
        int idx[MAP_BATCH_MAX + BATCH_VW], valid[MAP_BATCH_MAX + BATCH_VW], m = 0;
        for (int i = 0; i < b->lanes; i++)
            if (b->running >> i & 1) {
                if (b->L[i].exp_series) {
                    idx[m] = i;
                    valid[m++] = 1;
                } else {
                    int r = map_lane_point(&b->L[i], &b->pt[i]);
                    if (r != MARCH_MORE)
                        lane_done(b, i, r);
                }
            }
        int n = m;
        while (m % BATCH_VW) {
            idx[m] = idx[0];
            valid[m++] = 0;
        }
        for (int k = 0; k < m; k += BATCH_VW) {
            int out[BATCH_VW];
            step_v(b, idx + k, valid + k, out);
            for (int j = 0; j < BATCH_VW && k + j < n; j++) {
                int i = idx[k + j];
                if (out[j] == OUT_IMPACT) {
                    lane_done(b, i, MAP_OK);
                } else if (out[j] == OUT_SCALAR) {
                    int r = map_lane_point(&b->L[i], &b->pt[i]);
                    if (r != MARCH_MORE)
                        lane_done(b, i, r);
                }
            }
        }
    }
    unsigned done = b->finished;
    b->finished = 0;
    return done;
}
