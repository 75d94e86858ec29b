/* flight.c: exact flight formulas; method and accuracy in include/flight.h. */
#include "flight.h"

#include <math.h>

void flight_init(struct flight *f, double alpha, double beta, double gamma,
                 double theta0, double s0, double v0)
{
    f->alpha = alpha;
    f->beta = beta;
    f->gamma = gamma;
    f->theta0 = theta0;
    flight_sincos(theta0, &f->sin0, &f->cos0);
    f->s0 = s0;
    f->v0 = v0;
    f->gob = gamma / beta;
    f->c = v0 - alpha * f->cos0 - f->gob;
    f->cob = f->c / beta;
}

/* t - sin t for |t| <= 1/16 by its Taylor series t^3/3! - t^5/5! + ...;
 * seven terms leave a remainder below 1e-30 relative. */
static double t_minus_sin(double t)
{
    double t2 = t * t;
    return t * t2 * (1.0 / 6 - t2 * (1.0 / 120 - t2 * (1.0 / 5040 - t2 * (1.0 / 362880 -
           t2 * (1.0 / 39916800 - t2 * (1.0 / 6227020800.0 - t2 / 1307674368000.0))))));
}

/* g2(x) = (e^{-x} - 1 + x)/x^2 = sum_k (-x)^k/(k+2)!, for 0 <= x small
 * (x = beta t with t < 1/16; for beta up to ~10 still x < 1, where 20 terms
 * reach double precision).  Falls back to the closed form for larger x,
 * where it does not cancel. */
double flight_g2(double x)
{
    if (x > 1.0)
        return (expm1(-x) + x) / (x * x);
    double term = 0.5, sum = 0.5;
    for (int k = 1; k < 22; k++) {
        term *= -x / (k + 2);
        sum += term;
        if (fabs(term) < 1e-18 * sum)
            break;
    }
    return sum;
}

void flight_eval_short(const struct flight *f, double t, struct flight_point *out)
{
    double em = expm1(-f->beta * t); /* e^{-beta t} - 1, in (-1, 0] */
    double phi1 = -em / f->beta;     /* (1 - e^{-beta t}) / beta */
    double E = 1.0 + em;
    double st = sin(t);
    double sh = sin(0.5 * t);
    double sh2 = 2.0 * sh * sh;  /* 1 - cos t */
    double q = t * t * flight_g2(f->beta * t);
    out->ds = f->v0 * phi1
            + f->alpha * (f->cos0 * (f->beta * q - t_minus_sin(t)) - f->sin0 * sh2)
            + f->gamma * q;
    out->v = f->v0 * E + f->alpha * (f->cos0 * (-sh2 - em) - f->sin0 * st)
           + f->gamma * phi1;
    /* sin and cos of theta0 + t by the addition formulas */
    double sn = f->sin0 * (1.0 - sh2) + f->cos0 * st;
    double cs = f->cos0 * (1.0 - sh2) - f->sin0 * st;
    double bcE = f->beta * f->c * E;
    out->acc = -f->alpha * sn - bcE;
    out->jerk = -f->alpha * cs + f->beta * bcE;
    out->E = E;
    out->sn = sn;
    out->cs = cs;
}

void flight_eval(const struct flight *f, double t, struct flight_point *out)
{
    flight_eval_inline(f, t, out);
}

double flight_bound_acc(const struct flight *f, double E_at_t)
{
    return fabs(f->alpha) + f->beta * fabs(f->c) * E_at_t;
}

double flight_bound_jerk(const struct flight *f, double E_at_t)
{
    return fabs(f->alpha) + f->beta * f->beta * fabs(f->c) * E_at_t;
}

double flight_bound_snap(const struct flight *f, double E_at_t)
{
    return fabs(f->alpha) + f->beta * f->beta * f->beta * fabs(f->c) * E_at_t;
}
