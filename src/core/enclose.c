/* enclose.c: rigorous outer enclosures of impact-map images; the argument,
 * its margins and what it assumes are in include/enclose.h. */
#include "enclose.h"

#include <math.h>

#include "flight.h"
#include "interval.h"
#include "map.h"

#define EXTREMUM_SLACK 1e-9
#define AFFINE_ROUND 0x1p-48 /* the rounding of a generator m r, relative (> 1 ulp) */

static iv sym(double r) { return (iv){-r, r}; } /* [-r, r], r >= 0 exact */

/* Is some x0 + 2 pi k within the slack of [a, b]? */
static int has_point(double a, double b, double x0)
{
    double k = ceil((a - EXTREMUM_SLACK - x0) / MODEL_TWO_PI);
    double x = x0 + k * MODEL_TWO_PI;
    return x <= b + EXTREMUM_SLACK;
}

struct enc_iv enc_sin(struct enc_iv x)
{
    if (!(x.hi - x.lo < MODEL_TWO_PI))
        return (iv){-1, 1};
    double a = sin(x.lo), b = x.hi == x.lo ? a : sin(x.hi);
    iv r = iv_make(iv_min2(a, b), iv_max2(a, b));
    if (has_point(x.lo, x.hi, 0.5 * M_PI))
        r.hi = 1;
    if (has_point(x.lo, x.hi, -0.5 * M_PI))
        r.lo = -1;
    r.lo = fmax(r.lo, -1);
    r.hi = fmin(r.hi, 1);
    return r;
}

struct enc_iv enc_cos(struct enc_iv x)
{
    if (!(x.hi - x.lo < MODEL_TWO_PI))
        return (iv){-1, 1};
    double a = cos(x.lo), b = x.hi == x.lo ? a : cos(x.hi);
    iv r = iv_make(iv_min2(a, b), iv_max2(a, b));
    if (has_point(x.lo, x.hi, 0))
        r.hi = 1;
    if (has_point(x.lo, x.hi, M_PI))
        r.lo = -1;
    r.lo = fmax(r.lo, -1);
    r.hi = fmin(r.hi, 1);
    return r;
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
 *   v_al = cos(th+t) - cos th E. */
struct fbox {
    iv ds, v, acc;
    iv ds_i[3], v_i[3];
};

struct ctx {
    double beta;
    iv gob; /* gamma / beta */
    double s0;
};

/* the box (P) and its centre (pc), with sin and cos of their phases */
struct trig {
    iv s, c;
};

/* which parts of a struct fbox to compute (the others are left unset) */
#define FB_DS 1
#define FB_V 2
#define FB_ACC 4
#define FB_DSI 8
#define FB_VI 16
#define FB_ALL 31

/* st, ct: enc_sin and enc_cos of TH (the caller computes them once) */
static void fbox_eval(const struct ctx *k, iv T, iv V0, iv TH, iv st, iv ct, iv AL, int what,
                      struct fbox *o)
{
    iv ang = iv_add(TH, T);
    iv S = enc_sin(ang), C = enc_cos(ang);
    /* E and phi are monotone in t (t >= 0) */
    double bl = iv_down(k->beta * T.lo), bh = iv_up(k->beta * T.hi);
    double eml = expm1(-bh), emh = expm1(-bl); /* e^{-bt} - 1, increasing in -t */
    iv EM = iv_make(eml, emh);
    iv E = iv_add(iv_point(1.0), EM);
    iv PHI = iv_div(iv_neg(EM), iv_point(k->beta));
    iv c = iv_sub(iv_sub(V0, iv_mul(AL, ct)), k->gob);
    if (what & FB_DS)
        o->ds = iv_add(iv_add(iv_mul(AL, iv_sub(S, st)), iv_mul(k->gob, T)), iv_mul(c, PHI));
    iv cE = iv_mul(c, E);
    if (what & FB_V)
        o->v = iv_add(iv_add(iv_mul(AL, C), k->gob), cE);
    if (what & FB_ACC)
        o->acc = iv_sub(iv_neg(iv_mul(AL, S)), iv_mul(iv_point(k->beta), cE));
    if (what & FB_DSI) {
        o->ds_i[0] = PHI;
        o->ds_i[1] = iv_add(iv_mul(AL, iv_sub(C, ct)), iv_mul(iv_mul(AL, st), PHI));
        o->ds_i[2] = iv_sub(iv_sub(S, st), iv_mul(ct, PHI));
    }
    if (what & FB_VI) {
        o->v_i[0] = E;
        o->v_i[1] = iv_add(iv_neg(iv_mul(AL, S)), iv_mul(iv_mul(AL, st), E));
        o->v_i[2] = iv_sub(C, iv_mul(ct, E));
    }
}

struct box {
    iv P[3];      /* V0, TH, AL */
    double c[3];  /* centre */
    iv dP[3];     /* P - centre (symmetric, widened) */
    struct trig tP, tc; /* sin, cos of P[1] and of c[1] */
};

/* the flight over T x P, and at T for the centre */
static void fbox_P(const struct ctx *k, const struct box *b, iv T, int what, struct fbox *o)
{
    fbox_eval(k, T, b->P[0], b->P[1], b->tP.s, b->tP.c, b->P[2], what, o);
}
static void fbox_c(const struct ctx *k, const struct box *b, iv T, int what, struct fbox *o)
{
    fbox_eval(k, T, iv_point(b->c[0]), iv_point(b->c[1]), b->tc.s, b->tc.c, iv_point(b->c[2]), what, o);
}

/* s(T, P) - s0 by the mean-value form from the centre at t1 = T.lo */
static iv s_slab(const struct ctx *k, const struct box *b, iv T)
{
    struct fbox fc, fb;
    fbox_c(k, b, iv_point(T.lo), FB_DS, &fc);
    fbox_P(k, b, T, FB_V | FB_DSI, &fb);
    iv s = iv_add(fc.ds, iv_mul(fb.v, iv_make(0, T.hi - T.lo)));
    for (int i = 0; i < 3; i++)
        s = iv_add(s, iv_mul(fb.ds_i[i], b->dP[i]));
    return s;
}

/* s(t, P) - s0 at one time t */
static iv s_at(const struct ctx *k, const struct box *b, double t)
{
    struct fbox fc, fb;
    fbox_c(k, b, iv_point(t), FB_DS, &fc);
    fbox_P(k, b, iv_point(t), FB_DSI, &fb);
    iv s = fc.ds;
    for (int i = 0; i < 3; i++)
        s = iv_add(s, iv_mul(fb.ds_i[i], b->dP[i]));
    return s;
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

/* The launch box (-r V, PH, AL) as centre +- radius, with the sines and
 * cosines of its phases. */
static void box_init(struct box *b, double r, iv V, iv PH, iv AL)
{
    b->P[0] = iv_mul(iv_point(-r), V);
    b->P[1] = PH;
    b->P[2] = AL;
    for (int i = 0; i < 3; i++) {
        b->c[i] = 0.5 * (b->P[i].lo + b->P[i].hi);
        double rad = fmax(iv_up(b->c[i] - b->P[i].lo), iv_up(b->P[i].hi - b->c[i]));
        b->dP[i] = sym(rad);
        /* the box actually used: centre +- rad (contains P) */
        b->P[i] = iv_make(b->c[i] - rad, b->c[i] + rad);
    }
    b->tP = (struct trig){enc_sin(b->P[1]), enc_cos(b->P[1])};
    b->tc = (struct trig){enc_sin(iv_point(b->c[1])), enc_cos(iv_point(b->c[1]))};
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
        if (fabs(fp.v) > 0)
            tc -= ((double)w + fp.ds - (double)*wc) / fp.v;
    }
    *tc_out = tc;
    return ENC_OK;
}

/* The spread estimate of the crossing time over the box: the zone's
 * first half-width. */
static double crossing_spread(const struct ctx *k, const struct box *b, double tc, double vc)
{
    struct fbox fc;
    fbox_c(k, b, iv_point(tc), FB_DSI, &fc);
    double spread = 0;
    for (int i = 0; i < 3; i++)
        spread += fmax(fabs(fc.ds_i[i].lo), fabs(fc.ds_i[i].hi)) * b->dP[i].hi;
    double vabs = fmax(fabs(vc), ENC_VMIN);
    return 2 * spread / vabs + 1e-9;
}

/* (2) marches *t up to tz_lo in slabs clear of both walls, the step *h
 * doubling after a clear slab and halving after one that is not.
 * Returns ENC_GRAZE when the step falls below ENC_H_MIN or the slabs
 * exceed 100000, else ENC_OK. */
static enum enc_status march_clear(const struct ctx *k, const struct box *b, double tz_lo,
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
static int zone_crosses(const struct ctx *k, const struct box *b, iv Tz, int sg,
                        struct fbox *fz)
{
    double ta = Tz.lo, tb = Tz.hi;
    struct fbox fca;
    fbox_P(k, b, Tz, FB_ALL, fz);
    fbox_c(k, b, iv_point(ta), FB_V, &fca);
    iv vz = iv_add(fca.v, iv_mul(fz->acc, iv_make(0, tb - ta)));
    for (int i = 0; i < 3; i++)
        vz = iv_add(vz, iv_mul(fz->v_i[i], b->dP[i]));
    iv svz = sg > 0 ? vz : iv_neg(vz);
    if (!(svz.lo > ENC_VMIN))
        return 0;
    iv send = iv_add(iv_point(k->s0), s_at(k, b, tb));
    iv past = sg > 0 ? iv_sub(send, iv_point(0.0)) : iv_sub(iv_point(-1.0), send);
    if (!(past.lo > ENC_MARGIN))
        return 0;
    iv szone = iv_add(iv_point(k->s0), s_slab(k, b, Tz));
    if (sg > 0 ? !(szone.lo > -1 + ENC_MARGIN) : !(szone.hi < -ENC_MARGIN))
        return 0;
    return 1;
}

/* (4) the centre's crossing time enclosed: tc +- eps, verified by the
 * sign change of the centre's distance to wall wc, inside the zone Tz.
 * Returns 0 if not verified. */
static int centre_crossing_enclosed(const struct ctx *k, const struct box *b, double tc,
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
            double ri = b->dP[i].hi;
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
static enum enc_status zone_image(const struct ctx *k, const struct box *b,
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
        vimg = iv_add(vimg, iv_mul(J[0][i], b->dP[i]));
        ph = iv_add(ph, iv_mul(J[1][i], b->dP[i]));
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
    box_init(&b, p->r, V, PH, AL);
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
