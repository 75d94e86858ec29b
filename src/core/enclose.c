/* enclose.c: rigorous outer enclosures of impact-map images; the argument,
 * its margins and what it assumes are in include/enclose.h. */
#include "enclose.h"

#include <math.h>

#include "flight.h"
#include "interval.h"
#include "map.h"

#define EXTREMUM_SLACK 1e-9
#define AFFINE_ROUND 0x1p-48 /* the rounding of a generator m r, relative (> 1 ulp) */
#define SC_NARROW 1e-9       /* sin, cos of narrower intervals: the mean-value form */
#define SC_ARG_MAX 1e5       /* sin, cos of intervals reaching beyond: [-1, 1] */
#define TWO_OVER_PI 0.63661977236758134308

/* sin and cos of an interval together (enclose.h, ROUNDING).  Method: for
 * x narrower than SC_NARROW, sin m -+ (r + e) with m the midpoint, r an
 * upper bound of the half-width (|sin'| <= 1) and e = 2^-50 |sin m| +
 * 2^-1000 the error of flight_sincos (below 1 ulp, flight.h); the same for
 * cos.  Wider: flight_sincos at both ends, each widened by iv_make (4 ulp),
 * their hull, and an extremum wherever a multiple k pi/2 lies within
 * EXTREMUM_SLACK of x (k mod 4 = 0: cos 1, 1: sin 1, 2: cos -1, 3: sin -1).
 * k is bracketed by ceil((x.lo - slack) 2/pi) and floor((x.hi + slack)
 * 2/pi); for |x| <= SC_ARG_MAX their rounding (below 1e-10 in k) is far
 * inside the slack (6e-10 in k), so no extremum is missed.  Beyond
 * SC_ARG_MAX, width >= 2 pi or NaN: [-1, 1].  Results are clipped to
 * [-1, 1]. */
static void sincos_iv(iv x, iv *s_out, iv *c_out)
{
    if (!(x.hi - x.lo < MODEL_TWO_PI) || !(x.lo >= -SC_ARG_MAX && x.hi <= SC_ARG_MAX)) {
        *s_out = *c_out = (iv){-1, 1};
        return;
    }
    iv s, c;
    if (x.hi - x.lo < SC_NARROW) {
        double m = 0.5 * (x.lo + x.hi), sm, cm;
        flight_sincos(m, &sm, &cm);
        double r = iv_up(iv_max2(m - x.lo, x.hi - m));
        double rs = iv_up(r + (fabs(sm) * IV_REL + IV_ABS));
        double rc = iv_up(r + (fabs(cm) * IV_REL + IV_ABS));
        s = (iv){iv_down(sm - rs), iv_up(sm + rs)};
        c = (iv){iv_down(cm - rc), iv_up(cm + rc)};
    } else {
        double sa, ca, sb, cb;
        flight_sincos(x.lo, &sa, &ca);
        flight_sincos(x.hi, &sb, &cb);
        s = iv_make(iv_min2(sa, sb), iv_max2(sa, sb));
        c = iv_make(iv_min2(ca, cb), iv_max2(ca, cb));
        double k0 = ceil((x.lo - EXTREMUM_SLACK) * TWO_OVER_PI);
        double k1 = floor((x.hi + EXTREMUM_SLACK) * TWO_OVER_PI);
        if (k1 - k0 >= 3) {
            s = c = (iv){-1, 1};
        } else {
            for (double k = k0; k <= k1; k++) {
                switch ((long)k & 3) {
                case 0: c.hi = 1; break;
                case 1: s.hi = 1; break;
                case 2: c.lo = -1; break;
                default: s.lo = -1; break;
                }
            }
        }
    }
    s.lo = s.lo < -1 ? -1 : s.lo;
    s.hi = s.hi > 1 ? 1 : s.hi;
    c.lo = c.lo < -1 ? -1 : c.lo;
    c.hi = c.hi > 1 ? 1 : c.hi;
    *s_out = s;
    *c_out = c;
}

void enc_sincos(struct enc_iv x, struct enc_iv *s, struct enc_iv *c) { sincos_iv(x, s, c); }

struct enc_iv enc_sin(struct enc_iv x)
{
    iv s, c;
    sincos_iv(x, &s, &c);
    return s;
}

struct enc_iv enc_cos(struct enc_iv x)
{
    iv s, c;
    sincos_iv(x, &s, &c);
    return c;
}

/* e^{-beta t} - 1 at one time t >= 0: one expm1, widened twice by iv_make
 * (8 ulp).  That covers libm's error (4 ulp, enclose.h) and the rounding of
 * x = beta t (relative 2^-53), whose effect e^{-x} x 2^-53 is at most
 * |e^{-x} - 1| 2^-53 (as x e^{-x} <= 1 - e^{-x}), 1 ulp of the result. */
static iv em_at(double beta, double t)
{
    double em = expm1(-(beta * t));
    iv r = iv_make(em, em);
    return iv_make(r.lo, r.hi);
}

/* A two-entry memo of a function of time (the march asks for the ends of
 * consecutive slabs: a slab's end is the next one's start, a refused
 * slab's start is its successor's); the least recently used entry is
 * replaced.  memo_find returns the entry of t, or -1 and the slot to fill. */
struct memo {
    double t[2];
    iv v[2];
    int last;
};

static const struct memo MEMO_EMPTY = {{(double)NAN, (double)NAN}, {{0, 0}, {0, 0}}, 0};

static int memo_find(struct memo *m, double t, int *slot)
{
    for (int i = 0; i < 2; i++)
        if (m->t[i] == t) {
            m->last = i;
            return i;
        }
    *slot = m->last ^ 1;
    return -1;
}

static iv memo_put(struct memo *m, int slot, double t, iv v)
{
    m->t[slot] = t;
    m->v[slot] = v;
    m->last = slot;
    return v;
}

static iv em_cached(struct memo *m, double beta, double t)
{
    int slot, i = memo_find(m, t, &slot);
    return i >= 0 ? m->v[i] : memo_put(m, slot, t, em_at(beta, t));
}

/* The flight and its first partial derivatives over a box: t in T and
 * parameters (v0, theta0, alpha) in (V0, TH, AL), s0 fixed.  Naive interval
 * evaluation of the formulas of flight.h and their derivatives:
 *   c = v0 - alpha cos th - g/b,  E = e^{-b t},  phi = (1 - E)/b,
 *   ds = alpha (sin(th+t) - sin th) + (g/b) t + c phi
 *   v  = alpha cos(th+t) + g/b + c E,      acc = -alpha sin(th+t) - b c E
 *   ds_v0 = phi,  ds_th = alpha (cos(th+t) - cos th) + alpha sin th phi,
 *   ds_al = sin(th+t) - sin th - cos th phi
 *   v_v0 = E,  v_th = -alpha sin(th+t) + alpha sin th E,
 *   v_al = cos(th+t) - cos th E.
 * E and phi are monotone in t >= 0: over T they are the hull of their
 * values at the ends. */
struct fbox {
    iv ds, v, acc;
    iv ds_i[3], v_i[3];
};

struct ctx {
    double beta;
    iv gob; /* gamma / beta */
    double s0;
};

/* One side of the evaluation: the box (intervals) or its centre (points),
 * with what does not depend on t. */
struct side {
    iv V0, TH, AL;
    iv st, ct;  /* sin, cos of TH */
    iv c;       /* V0 - AL ct - gamma/beta */
    iv ALst;    /* AL st */
};

static void side_init(const struct ctx *k, struct side *sd, iv V0, iv TH, iv AL)
{
    sd->V0 = V0;
    sd->TH = TH;
    sd->AL = AL;
    sincos_iv(TH, &sd->st, &sd->ct);
    sd->c = iv_sub(iv_sub(V0, iv_mul(AL, sd->ct)), k->gob);
    sd->ALst = iv_mul(AL, sd->st);
}

/* which parts of a struct fbox to compute (the others are left unset) */
#define FB_DS 1
#define FB_V 2
#define FB_ACC 4
#define FB_DSI 8
#define FB_VI 16
#define FB_ALL 31

/* The flight of side sd over T (T.lo >= 0), e^{-beta t} - 1 from the memo. */
static void fbox_eval(const struct ctx *k, const struct side *sd, iv T, struct memo *em,
                      int what, struct fbox *o)
{
    iv S, C;
    sincos_iv(iv_add(sd->TH, T), &S, &C);
    iv em_lo = em_cached(em, k->beta, T.lo);
    iv em_hi = T.hi == T.lo ? em_lo : em_cached(em, k->beta, T.hi);
    iv EM = {em_hi.lo, em_lo.hi}; /* decreasing in t */
    iv E = iv_add(iv_point(1.0), EM);
    iv PHI = iv_div_pos(iv_neg(EM), k->beta);
    iv Sst = iv_sub(S, sd->st);
    if (what & FB_DS)
        o->ds = iv_add(iv_add(iv_mul_nn(Sst, sd->AL), iv_mul_nn(k->gob, T)),
                       iv_mul_nn(sd->c, PHI));
    if (what & (FB_V | FB_ACC)) {
        iv cE = iv_mul_nn(sd->c, E);
        if (what & FB_V)
            o->v = iv_add(iv_add(iv_mul_nn(C, sd->AL), k->gob), cE);
        if (what & FB_ACC)
            o->acc = iv_sub(iv_neg(iv_mul_nn(S, sd->AL)), iv_scale_pos(cE, k->beta));
    }
    if (what & FB_DSI) {
        o->ds_i[0] = PHI;
        o->ds_i[1] = iv_add(iv_mul_nn(iv_sub(C, sd->ct), sd->AL), iv_mul_nn(sd->ALst, PHI));
        o->ds_i[2] = iv_sub(Sst, iv_mul_nn(sd->ct, PHI));
    }
    if (what & FB_VI) {
        o->v_i[0] = E;
        o->v_i[1] = iv_add(iv_neg(iv_mul_nn(S, sd->AL)), iv_mul_nn(sd->ALst, E));
        o->v_i[2] = iv_sub(C, iv_mul_nn(sd->ct, E));
    }
}

struct box {
    iv P[3];      /* V0, TH, AL */
    double c[3];  /* centre */
    double rad[3]; /* P - centre in [-rad, rad] (widened) */
    struct side sP, sc; /* the box and its centre */
    struct memo em;     /* e^{-beta t} - 1 at recent times */
    struct memo ds;     /* the centre's ds at recent times */
};

/* the flight over T x P, and over T for the centre */
static void fbox_P(const struct ctx *k, struct box *b, iv T, int what, struct fbox *o)
{
    fbox_eval(k, &b->sP, T, &b->em, what, o);
}
static void fbox_c(const struct ctx *k, struct box *b, iv T, int what, struct fbox *o)
{
    fbox_eval(k, &b->sc, T, &b->em, what, o);
}

/* sum_i d_i dP_i added to s */
static iv add_spread(const struct box *b, iv s, const iv d[3])
{
    for (int i = 0; i < 3; i++)
        s = iv_add(s, iv_mul_sym(d[i], b->rad[i]));
    return s;
}

/* the centre's ds at time t */
static iv centre_ds(const struct ctx *k, struct box *b, double t)
{
    int slot, i = memo_find(&b->ds, t, &slot);
    if (i >= 0)
        return b->ds.v[i];
    struct fbox fc;
    fbox_c(k, b, iv_point(t), FB_DS, &fc);
    return memo_put(&b->ds, slot, t, fc.ds);
}

/* s(T, P) - s0 for T = [t1, t2], with fb the flight over T x P (v and
 * ds_i): the mean-value form from the centre at t1 intersected with the
 * one from the centre at t2,
 *     s(t1, p_c) + v(T x P) [0, h] + sum_i s_i(T x P) dP_i
 *     s(t2, p_c) - v(T x P) [0, h] + sum_i s_i(T x P) dP_i,
 * both of which hold for every (t, p) in T x P.  While v keeps one sign
 * the pair is nearly the hull of s(t1, P) and s(t2, P): a slab may end
 * close to a wall that the flight approaches. */
static iv s_slab_from(const struct ctx *k, struct box *b, iv T, const struct fbox *fb)
{
    double h = T.hi - T.lo;
    iv sp = add_spread(b, iv_point(0.0), fb->ds_i);
    iv s1 = iv_add(iv_add(centre_ds(k, b, T.lo), iv_mul(fb->v, iv_make(0, h))), sp);
    iv s2 = iv_add(iv_add(centre_ds(k, b, T.hi), iv_mul(fb->v, iv_make(-h, 0))), sp);
    return (iv){iv_max2(s1.lo, s2.lo), iv_min2(s1.hi, s2.hi)};
}

static iv s_slab(const struct ctx *k, struct box *b, iv T)
{
    struct fbox fb;
    fbox_P(k, b, T, FB_V | FB_DSI, &fb);
    return s_slab_from(k, b, T, &fb);
}

/* s(t, P) - s0 at one time t */
static iv s_at(const struct ctx *k, struct box *b, double t)
{
    struct fbox fb;
    fbox_P(k, b, iv_point(t), FB_DSI, &fb);
    return add_spread(b, centre_ds(k, b, t), fb.ds_i);
}

/* strictly inside (-1, 0) with the margin, as absolute s = s0 + ds */
static int clear_of_walls(double s0, iv ds)
{
    iv s = iv_add(iv_point(s0), ds);
    return s.lo > -1 + ENC_MARGIN && s.hi < -ENC_MARGIN;
}

/* The input check: ENC_BAD for a malformed box or parameters, ENC_SLOW
 * when |v| may fall below ENC_VMIN; else ENC_OK and the least |v| in V. */
static enum enc_status check_input(const struct model_params *p, iv V, iv PH, iv AL,
                                   double *vmin_out)
{
    if (!(V.lo <= V.hi && PH.lo <= PH.hi && AL.lo <= AL.hi) || !isfinite(V.lo) ||
        !isfinite(V.hi) || !isfinite(PH.lo) || !isfinite(PH.hi) || !isfinite(AL.lo) ||
        !isfinite(AL.hi) || (V.lo < 0 && V.hi > 0) || model_params_check(p, 0) != 0)
        return ENC_BAD;
    double vmin_abs = fmin(fabs(V.lo), fabs(V.hi));
    if (V.lo <= 0 && V.hi >= 0)
        vmin_abs = 0;
    if (!(vmin_abs >= ENC_VMIN))
        return ENC_SLOW;
    *vmin_out = vmin_abs;
    return ENC_OK;
}

/* The launch box (-r V, PH, AL) as centre +- radius, its two sides and
 * empty memos. */
static void box_init(const struct ctx *k, struct box *b, double r, iv V, iv PH, iv AL)
{
    b->P[0] = iv_mul(iv_point(-r), V);
    b->P[1] = PH;
    b->P[2] = AL;
    for (int i = 0; i < 3; i++) {
        b->c[i] = 0.5 * (b->P[i].lo + b->P[i].hi);
        double rad = fmax(iv_up(b->c[i] - b->P[i].lo), iv_up(b->P[i].hi - b->c[i]));
        b->rad[i] = rad;
        /* the box actually used: centre +- rad (contains P) */
        b->P[i] = iv_make(b->c[i] - rad, b->c[i] + rad);
    }
    side_init(k, &b->sP, b->P[0], b->P[1], b->P[2]);
    side_init(k, &b->sc, iv_point(b->c[0]), iv_point(b->c[1]), iv_point(b->c[2]));
    b->em = MEMO_EMPTY;
    b->ds = MEMO_EMPTY;
}

/* (1) the Taylor start: a time h0 before which no flight from the box
 * can reach a wall (speed at least r vmin_abs, acceleration at most M). */
static double taylor_start(const struct model_params *p, const struct box *b, iv AL,
                           double vmin_abs)
{
    const double r = p->r, beta = p->beta;
    double v0max = fmax(fabs(b->P[0].lo), fabs(b->P[0].hi));
    double v0min = r * vmin_abs * (1 - 1e-12);
    double amax = fmax(fabs(AL.lo), fabs(AL.hi)) * (1 + 1e-12);
    double cmax = (v0max + amax + fabs(p->gamma) / beta) * (1 + 1e-12);
    double M = (amax + beta * cmax) * (1 + 1e-12);
    double h0 = ENC_START_FRAC * v0min / M;
    if (h0 * (v0max + M) > 0.5)
        h0 = 0.5 / (v0max + M);
    return h0;
}

/* The centre's crossing time tc (a guess, verified later), its impact
 * speed vc and wall wc, refined by three Newton steps on the closed-form
 * flight.  Returns ENC_LONG when it is not found after h0 and within
 * ENC_T_MAX. */
static enum enc_status centre_crossing(const struct model_params *p, const struct box *b, int w,
                                       double h0, double *tc_out, double *vc, int *wc)
{
    double tc;
    int steps;
    if (map_find_impact(p, b->c[2], b->c[1], (double)w, b->c[0], &tc, vc, wc, &steps) !=
            MAP_OK ||
        !(tc > h0) || tc > ENC_T_MAX)
        return ENC_LONG;
    struct flight f;
    flight_init(&f, b->c[2], p->beta, p->gamma, b->c[1], (double)w, b->c[0]);
    for (int it = 0; it < 3; it++) {
        struct flight_point fp;
        flight_eval(&f, tc, &fp);
        double next = fabs(fp.v) > 0 ? tc - ((double)w + fp.ds - (double)*wc) / fp.v : tc;
        if (next == tc)
            break; /* a fixed point: the remaining steps would repeat this one */
        tc = next;
    }
    *tc_out = tc;
    return ENC_OK;
}

/* The spread estimate of the crossing time over the box: the zone's
 * first half-width. */
static double crossing_spread(const struct ctx *k, struct box *b, double tc, double vc)
{
    struct fbox fc;
    fbox_c(k, b, iv_point(tc), FB_DSI, &fc);
    double spread = 0;
    for (int i = 0; i < 3; i++)
        spread += fmax(fabs(fc.ds_i[i].lo), fabs(fc.ds_i[i].hi)) * b->rad[i];
    double vabs = fmax(fabs(vc), ENC_VMIN);
    return 2 * spread / vabs + 1e-9;
}

/* (2) marches *t up to tz_lo in slabs clear of both walls, the step *h
 * doubling after a clear slab and halving after one that is not.
 * Returns ENC_GRAZE when the step falls below ENC_H_MIN or the slabs
 * exceed 100000, else ENC_OK. */
static enum enc_status march_clear(const struct ctx *k, struct box *b, double tz_lo,
                                   double *t, double *h, int *slabs)
{
    while (*t < tz_lo) {
        double hh = fmin(*h, tz_lo - *t);
        iv ds = s_slab(k, b, (iv){*t, *t + hh});
        (*slabs)++;
        if (clear_of_walls(k->s0, ds)) {
            *t += hh;
            *h = fmin(2 * hh, ENC_H_MAX);
        } else {
            *h = 0.5 * hh;
            if (*h < ENC_H_MIN)
                return ENC_GRAZE;
        }
        if (*slabs > 100000)
            return ENC_GRAZE;
    }
    return ENC_OK;
}

/* (3) does every flight from the box cross the wall (sign sg) exactly
 * once in the zone Tz: speed towards it above ENC_VMIN throughout, past
 * it at the zone's end, clear of the other wall?  Fills fz, the flight
 * over Tz x P. */
static int zone_crosses(const struct ctx *k, struct box *b, iv Tz, int sg,
                        struct fbox *fz)
{
    double ta = Tz.lo, tb = Tz.hi;
    struct fbox fca;
    fbox_P(k, b, Tz, FB_ALL, fz);
    fbox_c(k, b, iv_point(ta), FB_V, &fca);
    iv vz = add_spread(b, iv_add(fca.v, iv_mul(fz->acc, iv_make(0, tb - ta))), fz->v_i);
    iv svz = sg > 0 ? vz : iv_neg(vz);
    if (!(svz.lo > ENC_VMIN))
        return 0;
    iv send = iv_add(iv_point(k->s0), s_at(k, b, tb));
    iv past = sg > 0 ? iv_sub(send, iv_point(0.0)) : iv_sub(iv_point(-1.0), send);
    if (!(past.lo > ENC_MARGIN))
        return 0;
    iv szone = iv_add(iv_point(k->s0), s_slab_from(k, b, Tz, fz));
    if (sg > 0 ? !(szone.lo > -1 + ENC_MARGIN) : !(szone.hi < -ENC_MARGIN))
        return 0;
    return 1;
}

/* (4) the centre's crossing time enclosed: tc +- eps, verified by the
 * sign change of the centre's distance to wall wc, inside the zone Tz.
 * Returns 0 if not verified. */
static int centre_crossing_enclosed(const struct ctx *k, struct box *b, double tc,
                                    double vc, int wc, int sg, iv Tz, iv *Tc)
{
    double eps = 1e-11 / fmax(fabs(vc), ENC_VMIN) + 1e-13;
    struct fbox f1, f2;
    fbox_c(k, b, iv_point(tc - eps), FB_DS, &f1);
    fbox_c(k, b, iv_point(tc + eps), FB_DS, &f2);
    iv s1 = iv_sub(iv_add(iv_point(k->s0), f1.ds), iv_point((double)wc));
    iv s2 = iv_sub(iv_add(iv_point(k->s0), f2.ds), iv_point((double)wc));
    if (sg < 0) {
        s1 = iv_neg(s1);
        s2 = iv_neg(s2);
    }
    if (!(s1.hi < -ENC_MARGIN && s2.lo > ENC_MARGIN) || !(tc - eps > Tz.lo && tc + eps < Tz.hi))
        return 0;
    *Tc = (iv){tc - eps, tc + eps};
    return 1;
}

/* (6) the affine form: centre, generators m_i r_i (m the midpoint of J,
 * r_i the radius of P_i), remainder sum_i rad(J_i) r_i plus the centre's
 * width, the generators' rounding and the margin.  cen: the centre's
 * image (v', phase'). */
static void affine_form(const struct box *b, const iv cen[2], const iv J[2][3],
                        struct enc_image *out)
{
    for (int row = 0; row < 2; row++) {
        double c = 0.5 * (cen[row].lo + cen[row].hi);
        double rem = fmax(iv_up(c - cen[row].lo), iv_up(cen[row].hi - c));
        for (int i = 0; i < 3; i++) {
            double ri = b->rad[i];
            double m = 0.5 * (J[row][i].lo + J[row][i].hi);
            double rad = fmax(iv_up(m - J[row][i].lo), iv_up(J[row][i].hi - m));
            double g = m * ri;
            out->gen[row][i] = g;
            rem = iv_up(rem + iv_up(rad * ri) + iv_up(fabs(g) * AFFINE_ROUND));
        }
        out->centre[row] = c;
        out->rem[row] = iv_up(rem + ENC_MARGIN);
    }
}

static int image_finite(const struct enc_image *out)
{
    int finite = isfinite(out->v.lo) && isfinite(out->v.hi) && isfinite(out->phase.lo) &&
                 isfinite(out->phase.hi);
    for (int row = 0; row < 2; row++) {
        finite = finite && isfinite(out->centre[row]) && isfinite(out->rem[row]);
        for (int i = 0; i < 3; i++)
            finite = finite && isfinite(out->gen[row][i]);
    }
    return finite;
}

/* (5) the image: the centre's image (vc0, pc0) at its crossing Tc and the
 * Jacobian enclosures J[0][i] (v') and J[1][i] (phase') over the zone
 * (fz: the flight over Tz x P), then the affine form.  Returns ENC_SLOW
 * when the image speed may fall below ENC_VMIN, ENC_GRAZE when a bound is
 * not finite, else ENC_OK. */
static enum enc_status zone_image(const struct ctx *k, struct box *b,
                                  const struct fbox *fz, iv Tc, int sg, int wc, int slabs,
                                  struct enc_image *out)
{
    iv vc0, pc0 = iv_add(iv_point(b->c[1]), Tc), J[2][3];
    {
        struct fbox fcc;
        fbox_c(k, b, Tc, FB_V, &fcc);
        vc0 = fcc.v;
    }
    iv vimg = vc0, ph = pc0;
    for (int i = 0; i < 3; i++) {
        iv ti = iv_neg(iv_div(fz->ds_i[i], fz->v));
        J[0][i] = iv_add(fz->v_i[i], iv_mul(fz->acc, ti));
        J[1][i] = i == 1 ? iv_add(iv_point(1.0), ti) : ti;
        vimg = iv_add(vimg, iv_mul_sym(J[0][i], b->rad[i]));
        ph = iv_add(ph, iv_mul_sym(J[1][i], b->rad[i]));
    }
    iv svi = sg > 0 ? vimg : iv_neg(vimg);
    if (!(svi.lo > ENC_VMIN))
        return ENC_SLOW;
    out->wall = wc;
    out->v = (iv){vimg.lo - ENC_MARGIN, vimg.hi + ENC_MARGIN};
    out->phase = (iv){ph.lo - ENC_MARGIN, ph.hi + ENC_MARGIN};
    out->slabs = slabs;
    const iv cen[2] = {vc0, pc0};
    affine_form(b, cen, (const iv(*)[3])J, out);
    return image_finite(out) ? ENC_OK : ENC_GRAZE;
}

enum enc_status enc_image_box(const struct model_params *p, struct enc_iv V,
                              struct enc_iv PH, struct enc_iv AL, struct enc_image *out)
{
    double vmin_abs;
    enum enc_status st = check_input(p, V, PH, AL, &vmin_abs);
    if (st != ENC_OK)
        return st;
    int w = V.hi > 0 ? 0 : -1;
    const double beta = p->beta;
    struct ctx k = {.beta = beta, .gob = iv_div(iv_point(p->gamma), iv_point(beta)), .s0 = (double)w};
    struct box b;
    box_init(&k, &b, p->r, V, PH, AL);
    double h0 = taylor_start(p, &b, AL, vmin_abs);
    double tc, vc;
    int wc;
    st = centre_crossing(p, &b, w, h0, &tc, &vc, &wc);
    if (st != ENC_OK)
        return st;
    int sg = wc == 0 ? 1 : -1;
    double d = crossing_spread(&k, &b, tc, vc);
    int slabs = 0;
    double t = h0, h = ENC_H_START;
    for (int tries = 0; tries < ENC_ZONE_TRIES; tries++, d *= 2) {
        double tz_lo = tc - d;
        if (tz_lo < h0)
            return ENC_GRAZE;
        /* t only grows across tries */
        if (march_clear(&k, &b, tz_lo, &t, &h, &slabs) != ENC_OK)
            return ENC_GRAZE;
        iv Tz = {t, tc + d};
        struct fbox fz;
        iv Tc;
        if (!zone_crosses(&k, &b, Tz, sg, &fz) ||
            !centre_crossing_enclosed(&k, &b, tc, vc, wc, sg, Tz, &Tc))
            continue;
        return zone_image(&k, &b, &fz, Tc, sg, wc, slabs, out);
    }
    return ENC_GRAZE;
}
