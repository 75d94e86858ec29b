/* flight: the exact free flight of the tooth between two impacts.
 *
 * Launched at phase theta0 (tau mod 2 pi) from (s0, v0), with c = v0 - alpha
 * cos theta0 - gamma/beta, the flight is (MODEL.md, t = tau - tau0 >= 0)
 *     v(t) = alpha cos(theta0+t) + gamma/beta + c e^{-beta t}
 *     s(t) = s0 + alpha (sin(theta0+t) - sin theta0) + (gamma/beta) t
 *              + c (1 - e^{-beta t}) / beta
 *     s''(t) = -alpha sin(theta0+t) - beta c e^{-beta t}.
 *
 * Accuracy: the displacement ds = s - s0 and v are evaluated in two forms.
 * For t >= FLIGHT_SHORT_T the formulas above (absolute error a few ulp of
 * alpha + gamma/beta*t + |c|).  For short flights they would cancel (ds is
 * ~v0 t while the terms are ~alpha t), so there they are rewritten as
 *     ds = v0 phi1 + alpha [cos th0 (beta t^2 g2(beta t) - (t - sin t))
 *                           - 2 sin th0 sin^2(t/2)] + gamma t^2 g2(beta t)
 *     v  = v0 E + alpha [cos th0 (-2 sin^2(t/2) - expm1(-beta t))
 *                        - sin th0 sin t] + gamma phi1
 * with E = e^{-beta t}, phi1 = -expm1(-beta t)/beta and g2(x) = (e^{-x} - 1
 * + x)/x^2, t - sin t and g2 from their Taylor series: every term is then of
 * the size of the result, so a flight of 1e-9 keeps full relative precision.
 */
#ifndef RATTLE_FLIGHT_H
#define RATTLE_FLIGHT_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* Below this flight time the cancellation-free form is used. */
#define FLIGHT_SHORT_T 0.0625

struct flight {
    double alpha, beta, gamma; /* alpha: the effective (noisy) alpha of this flight */
    double theta0, sin0, cos0; /* launch phase and its sine and cosine */
    double s0, v0;
    double c;      /* v0 - alpha cos theta0 - gamma/beta */
    double gob;    /* gamma / beta */
    double cob;    /* c / beta (so that the long form needs no division) */
};

/* One point of a flight, t after launch. */
struct flight_point {
    double ds;     /* s(t) - s0 */
    double v;      /* s'(t) */
    double acc;    /* s''(t) */
    double jerk;   /* s'''(t) */
    double E;      /* e^{-beta t} */
    double sn, cs; /* sin and cos of theta0 + t */
};

void flight_init(struct flight *f, double alpha, double beta, double gamma,
                 double theta0, double s0, double v0);

/* Evaluates the flight at t >= 0 (t < 0 is treated as 0). */
void flight_eval(const struct flight *f, double t, struct flight_point *out);

/* g2(x) = (e^{-x} - 1 + x)/x^2 for x >= 0, without cancellation. */
double flight_g2(double x);

/* The short form alone (0 < t < FLIGHT_SHORT_T): all fields of *out. */
void flight_eval_short(const struct flight *f, double t, struct flight_point *out);

/* sin x and cos x together, inline (the march is latency-bound and a
 * libm call is a barrier to overlapping work).  Method: Cody-Waite
 * reduction x = k pi/2 + y, |y| <= pi/4 (pi/2 in three parts: the first
 * two of 33 bits, so k P1 and k P2 are exact for |k| < 2^20, and y is
 * carried as y + yl), then the minimax kernels of fdlibm's __kernel_sin
 * and __kernel_cos on [-pi/4, pi/4] (their coefficients; Sun
 * Microsystems' fdlibm, "permission to use, copy, modify, and distribute
 * this software is freely granted, provided that this notice is
 * preserved"), and the quadrant k mod 4 chosen without branches.
 * Accuracy: below 1 ulp for |x| <= FLIGHT_SINCOS_MAX (the test compares
 * with long-double sinl/cosl); beyond it, and for NaN, libm's sin and cos. */
#define FLIGHT_SINCOS_MAX 1.0e5
static inline void flight_sincos(double x, double *s_out, double *c_out)
{
    if (!(x <= FLIGHT_SINCOS_MAX && x >= -FLIGHT_SINCOS_MAX)) {
        *s_out = sin(x);
        *c_out = cos(x);
        return;
    }
    const double two_over_pi = 6.36619772367581382433e-01;
    const double pio2_1 = 1.57079632673412561417e+00;  /* first 33 bits of pi/2 */
    const double pio2_2 = 6.07710050630396597660e-11;  /* next 33 bits */
    const double pio2_2t = 2.02226624879595063154e-21; /* pi/2 - pio2_1 - pio2_2 */
    const double shift = 0x1.8p52; /* adding it rounds to an integer */
    double kd = (x * two_over_pi + shift) - shift;
    double r = x - kd * pio2_1; /* exact */
    double w = kd * pio2_2;     /* exact */
    double y = r - w;
    double yl = ((r - y) - w) - kd * pio2_2t;
    double z = y * y, z2 = z * z;
    /* __kernel_sin(y, yl) */
    double rs = (8.33333333332248946124e-03 + z * (-1.98412698298579493134e-04 +
                 z * 2.75573137070700676789e-06)) +
                z * z2 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
    double v = z * y;
    double sn = y - ((z * (0.5 * yl - v * rs) - yl) - v * -1.66666666666666324348e-01);
    /* __kernel_cos(y, yl) */
    double rc = z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 +
                     z * 2.48015872894767294178e-05)) +
                z2 * z2 * (-2.75573143513906633035e-07 + z * (2.08757232129817482790e-09 +
                           z * -1.13596475577881948265e-11));
    double hz = 0.5 * z, wc = 1.0 - hz;
    double cs = wc + (((1.0 - wc) - hz) + (z * rc - y * yl));
    /* quadrant: (sin, cos) x = (sn, cs), (cs, -sn), (-sn, -cs), (-cs, sn),
     * by masks on the bits (the quadrant is unpredictable: no branches) */
    uint64_t q = (uint64_t)(int64_t)kd, bs, bc;
    memcpy(&bs, &sn, sizeof bs);
    memcpy(&bc, &cs, sizeof bc);
    uint64_t swap = -(q & 1), so = (bs & ~swap) | (bc & swap), co = (bc & ~swap) | (bs & swap);
    so ^= (q & 2) << 62;
    co ^= ((q + 1) & 2) << 62;
    memcpy(s_out, &so, sizeof so);
    memcpy(c_out, &co, sizeof co);
}

/* flight_eval itself, inline for the impact finder's march (flight_eval
 * calls it: one definition of the formulas). */
static inline void flight_eval_inline(const struct flight *f, double t,
                                      struct flight_point *out)
{
    double sn, cs, E;
    if (!(t > 0)) {
        /* the launch point itself */
        out->ds = 0;
        out->v = f->v0;
        sn = f->sin0;
        cs = f->cos0;
        E = 1.0;
    } else if (t < FLIGHT_SHORT_T) {
        flight_eval_short(f, t, out);
        return;
    } else {
        /* no cancellation here: the plain formulas, one sincos, one expm1 */
        flight_sincos(f->theta0 + t, &sn, &cs);
        double em = expm1(-f->beta * t); /* e^{-beta t} - 1 */
        E = 1.0 + em;
        out->ds = f->alpha * (sn - f->sin0) + f->gob * t - f->cob * em;
        out->v = f->alpha * cs + f->gob + f->c * E;
    }
    double bcE = f->beta * f->c * E;
    out->acc = -f->alpha * sn - bcE;
    out->jerk = -f->alpha * cs + f->beta * bcE;
    out->E = E;
    out->sn = sn;
    out->cs = cs;
}

/* Upper bounds, valid for every time >= t, on |s''| and |s'''| and
 * |s''''|: |alpha| + beta^k |c| e^{-beta t}, k = 1, 2, 3.  In general the
 * k-th derivative (k >= 2) is s^(k)(t) = alpha trig_k(theta0 + t)
 * + (-beta)^(k-1) c e^{-beta t}, trig_k one of -sin, -cos, sin, cos in
 * turn, so |s^(k)| <= |alpha| + beta^(k-1) |c| e^{-beta t} later on. */
double flight_bound_acc(const struct flight *f, double E_at_t);
double flight_bound_jerk(const struct flight *f, double E_at_t);
double flight_bound_snap(const struct flight *f, double E_at_t);

#endif
