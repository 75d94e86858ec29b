/* batch_lanes.h: the vector round of the lockstep batch, written once for
 * a vector of BATCH_VW doubles and compiled by batch_v2.c (SSE2, the
 * baseline), batch_v4.c (AVX2) and batch_v8.c (AVX-512F); private to
 * src/core, included by those three files only, which define BATCH_VW and
 * BATCH_ROUND.
 *
 * The round is march_point_inline (map.c) for BATCH_VW lanes at once,
 * with the flight evaluation before it (flight_eval_inline), in the cases
 * that make up nearly every step: the launch point or the long form of the
 * flight, no wall within MAP_WALL_TOL, the certified step, and the end
 * game after a shortened one.  Every expression is flight.h's or map.c's,
 * operation for operation (IEEE add, subtract, multiply, divide and
 * square root give the same bits on vectors; nothing is contracted into
 * FMA: gcc does not under -std=c17, and clang is told so below), and
 * every branch is a select by a mask (a blend selects bits: the same
 * values), so each lane gets the bits map_step gives it.  The short form
 * of the flight is flight_eval_inline's, per lane; expm1 is libm's, per
 * lane.  A lane in any other case (a wall within the tolerance, the
 * certified bracket, a step below the resolution of t, the work bound) is
 * left as it was and stepped by map_lane_point (batch_lane_point). */

/* No contraction into FMA: AVX-512F has FMA instructions, and clang
 * contracts a * b + c by default whatever the -std (gcc does not under
 * -std=c17); a fused result would differ from map_step's bits. */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#include <emmintrin.h>
#if BATCH_VW >= 4
#include <immintrin.h>
#endif
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "batch_impl.h"
#include "flight.h"

typedef double vd __attribute__((vector_size(BATCH_VW * sizeof(double))));
typedef uint64_t vu __attribute__((vector_size(BATCH_VW * sizeof(double))));
typedef int64_t vi __attribute__((vector_size(BATCH_VW * sizeof(double)))); /* masks */

/* Elementwise helpers, each the exact vector form of its scalar: a select
 * by a mask (all ones / zero per element), map.c's dmin and dmax (the same
 * comparisons), fabs (the sign bit cleared), sqrt (correctly rounded, as
 * sqrt), the bits of the set elements, and "any element set". */
static inline vd sel(vi m, vd a, vd b)
{
#if BATCH_VW == 4
    return (vd)_mm256_blendv_pd((__m256d)b, (__m256d)a, (__m256d)m);
#else
    return (vd)(((vu)m & (vu)a) | (~(vu)m & (vu)b));
#endif
}
static inline vd vmin(vd a, vd b) { return sel(a < b, a, b); }
static inline vd vmax(vd a, vd b) { return sel(a > b, a, b); }
static inline vd vabs(vd x) { return (vd)((vu)x & 0x7fffffffffffffffu); }
static inline vd vsqrt(vd x)
{
    vd r;
    /* the instruction itself: sqrt of a negative element is a NaN without
     * the library's errno path (such elements are never selected) */
    for (int j = 0; j < BATCH_VW; j += 2) {
        __m128d e = _mm_loadu_pd((const double *)&x + j);
        _mm_storeu_pd((double *)&r + j, _mm_sqrt_pd(e));
    }
    return r;
}
static inline unsigned movemask(vi m)
{
#if BATCH_VW == 8
    return (unsigned)_mm512_cmplt_epi64_mask((__m512i)m, _mm512_setzero_si512());
#elif BATCH_VW == 4
    return (unsigned)_mm256_movemask_pd((__m256d)m);
#else
    return (unsigned)_mm_movemask_pd((__m128d)m);
#endif
}
static inline int any(vi m) { return movemask(m) != 0; }
/* The mask of the lanes whose bits are set in cm. */
static inline vi mask_of(unsigned cm)
{
    vi bits, c;
    for (int j = 0; j < BATCH_VW; j++) {
        bits[j] = (int64_t)1 << j;
        c[j] = cm;
    }
    return (c & bits) != 0;
}
static inline vd splat(double x)
{
    vd r;
    for (int j = 0; j < BATCH_VW; j++)
        r[j] = x;
    return r;
}

static inline vd vld(const double *p)
{
    vd r;
    memcpy(&r, p, sizeof r);
    return r;
}
static inline void vst(double *p, vd x)
{
    memcpy(p, &x, sizeof x);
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

/* The lanes' constants, march state and point. */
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

void BATCH_ROUND(struct map_batch *b)
{
    unsigned act = b->running & b->vector;
    for (int c0 = 0; c0 < b->lanes; c0 += BATCH_VW) {
        unsigned cm = act >> c0 & ((1u << BATCH_VW) - 1);
        if (!cm)
            continue;
        vi valid = mask_of(cm);
        struct vlanes P;
        vd t = P.t = vld(b->t + c0), h = P.h = vld(b->h + c0);
        vd kk = vld(b->k + c0);
        P.al = vld(b->al + c0);
        P.b1a = vld(b->b1a + c0);
        P.b2a = vld(b->b2a + c0);
        P.b3 = vld(b->b3 + c0);
        P.b4a = vld(b->b4a + c0);
        P.far0 = vld(b->far0 + c0);
        P.far1 = vld(b->far1 + c0);
        P.alpha = vld(b->alpha + c0);
        P.beta = vld(b->beta + c0);
        P.gamma = vld(b->gamma + c0);
        P.c = vld(b->c + c0);
        /* the flight at t (flight_eval_inline): the long form, the launch
         * point where t = 0, the short form per lane */
        vd th = vld(b->theta0 + c0) + t, sn, cs, em;
        sincos_v(th, &sn, &cs);
        vd mbt = -P.beta * t;
        for (int j = 0; j < BATCH_VW; j++)
            em[j] = expm1(mbt[j]);
        vd E = 1.0 + em;
        vd ds = P.alpha * (sn - vld(b->sin0 + c0)) + vld(b->gob + c0) * t - vld(b->cob + c0) * em;
        vd v = P.alpha * cs + vld(b->gob + c0) + P.c * E;
        vi at0 = ~(t > 0.0);
        ds = sel(at0, splat(0.0), ds);
        v = sel(at0, vld(b->v0 + c0), v);
        sn = sel(at0, vld(b->sin0 + c0), sn);
        cs = sel(at0, vld(b->cos0 + c0), cs);
        E = sel(at0, splat(1.0), E);
        vd bcE = P.beta * P.c * E;
        vd acc = -P.alpha * sn - bcE;
        vd jerk = -P.alpha * cs + P.beta * bcE;
        vi own = valid & ~at0 & ((t < FLIGHT_SHORT_T) | ~(vabs(th) <= FLIGHT_SINCOS_MAX));
        if (any(own))
            for (int j = 0; j < BATCH_VW; j++)
                if (own[j]) {
                    struct flight_point q;
                    flight_eval_inline(&b->L[c0 + j].f, t[j], &q);
                    ds[j] = q.ds;
                    v[j] = q.v;
                    acc[j] = q.acc;
                    jerk[j] = q.jerk;
                    E[j] = q.E;
                    sn[j] = q.sn;
                    cs[j] = q.cs;
                }
        P.ds = ds;
        P.v = v;
        P.acc = acc;
        P.jerk = jerk;
        P.E = E;
        P.sn = sn;
        P.cs = cs;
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
        /* the lanes' outcomes: the step taken, the impact, or map_lane_point */
        vd t1 = t + step;
        vd hn = sel(whole, vmin(2.0 * h, splat(H_MAX)), vmax(2.0 * step, splat(1e-300)));
        vi bad = ~(t1 > t) | (t1 > vld(b->t_max + c0)) | ~(vabs(t1) <= DBL_MAX) |
                 (kk + 1.0 >= MAP_MAX_STEPS);
        vi scal = valid & (hit | (~found & ((~whole & (step < BRACKET_STEP)) | bad)));
        vi imp = valid & found;
        vi stp = valid & ~scal & ~imp;
        vst(b->t + c0, sel(stp, t1, t));
        vst(b->h + c0, sel(stp, hn, h));
        vst(b->k + c0, sel(stp, kk + 1.0, kk));
        /* the march's epilogue: an arrival never points away from its wall */
        vi away = (w0 & (np.v < 0.0)) | (~w0 & (np.v > 0.0));
        vd vimp = sel(away, splat(0.0), np.v);
        vd timp = t + u;
        for (unsigned m = movemask(imp); m; m &= m - 1) {
            int j = __builtin_ctz(m);
            batch_lane_impact(b, c0 + j, timp[j], (int)(-1 - w0[j]), (int)kk[j] + 1, vimp[j],
                              np.sn[j], np.E[j]);
        }
        for (unsigned m = movemask(scal); m; m &= m - 1) {
            int j = __builtin_ctz(m);
            struct flight_point q = {ds[j], v[j], acc[j], jerk[j], E[j], sn[j], cs[j]};
            batch_lane_point(b, c0 + j, &q);
        }
    }
}
