/* interval.h: the interval arithmetic of the core's rigorous enclosures
 * (enclose.c, trap.c); private to src/core.
 *
 * An interval is struct enc_iv (enclose.h) with lo <= hi.  Every operation
 * rounds to nearest and then widens its result outward by IV_REL relative
 * plus IV_ABS absolute: at least 4 ulp, which covers the rounding of the
 * operation itself, libm's exp and expm1 (within 4 ulp on glibc) and
 * flight_sincos (within 1 ulp); the assumptions are stated in enclose.h.
 * min and max propagate a NaN (fmin and fmax would drop it): a NaN
 * anywhere ends as a NaN bound, which the callers refuse, never as a
 * narrow interval.  Division requires a divisor that does not contain 0
 * (the callers check). */
#ifndef RATTLE_INTERVAL_H
#define RATTLE_INTERVAL_H

#include <math.h>

#include "enclose.h"

typedef struct enc_iv iv;

#define IV_REL 0x1p-50   /* outward widening, relative (>= 4 ulp) */
#define IV_ABS 0x1p-1000 /* ... and absolute (results near zero) */

static inline double iv_min2(double a, double b) { return (a < b || a != a) ? a : b; }
static inline double iv_max2(double a, double b) { return (a > b || a != a) ? a : b; }
static inline double iv_down(double x) { return x - (fabs(x) * IV_REL + IV_ABS); }
static inline double iv_up(double x) { return x + (fabs(x) * IV_REL + IV_ABS); }
static inline iv iv_make(double lo, double hi) { return (iv){iv_down(lo), iv_up(hi)}; }
static inline iv iv_point(double x) { return (iv){x, x}; }
static inline iv iv_add(iv a, iv b) { return iv_make(a.lo + b.lo, a.hi + b.hi); }
static inline iv iv_sub(iv a, iv b) { return iv_make(a.lo - b.hi, a.hi - b.lo); }
static inline iv iv_neg(iv a) { return (iv){-a.hi, -a.lo}; }
static inline iv iv_mul(iv a, iv b)
{
    double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
    return iv_make(iv_min2(iv_min2(p1, p2), iv_min2(p3, p4)),
                   iv_max2(iv_max2(p1, p2), iv_max2(p3, p4)));
}
/* The same products, fewer of them, when the sign of a factor is known:
 * the results are those of iv_mul, bit for bit (rounding to nearest is
 * monotone, so for b >= 0 a.lo b <= a.hi b after rounding too, and the
 * extremes are among a.lo b.lo, a.lo b.hi and a.hi b.lo, a.hi b.hi).
 * iv_mul_nn takes any b and falls back to iv_mul unless b.lo >= 0. */
static inline iv iv_mul_nn(iv a, iv b)
{
    if (!(b.lo >= 0))
        return iv_mul(a, b);
    return iv_make(iv_min2(a.lo * b.lo, a.lo * b.hi), iv_max2(a.hi * b.lo, a.hi * b.hi));
}
/* a times the point s > 0, and a divided by it (iv_mul, iv_div with
 * iv_point(s)) */
static inline iv iv_scale_pos(iv a, double s) { return iv_make(a.lo * s, a.hi * s); }
static inline iv iv_div_pos(iv a, double s) { return iv_make(a.lo / s, a.hi / s); }
/* a times [-r, r], r >= 0 (iv_mul with (iv){-r, r}: the extremes are
 * -+ max(|a.lo|, |a.hi|) r, and a NaN bound stays a NaN) */
static inline iv iv_mul_sym(iv a, double r)
{
    double m = iv_up(iv_max2(fabs(a.lo), fabs(a.hi)) * r);
    return (iv){-m, m};
}
static inline iv iv_div(iv a, iv b)
{
    double p1 = a.lo / b.lo, p2 = a.lo / b.hi, p3 = a.hi / b.lo, p4 = a.hi / b.hi;
    return iv_make(iv_min2(iv_min2(p1, p2), iv_min2(p3, p4)),
                   iv_max2(iv_max2(p1, p2), iv_max2(p3, p4)));
}

#endif
