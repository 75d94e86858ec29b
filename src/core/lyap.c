/* lyap.c: QR (Gram-Schmidt) Lyapunov spectrum; see include/lyap.h. */
#include "lyap.h"

#include <math.h>

/* 2^LYAP_RANGE and its square's bounds: |u| in [2^-R, 2^R] is checked as
 * |u|^2 in [2^-2R, 2^2R]. */
static const double RANGE_LO2 = 0x1p-400, RANGE_HI2 = 0x1p400;
static const double RANGE_LO = 0x1p-200, RANGE_HI = 0x1p200;

void lyap_init(struct lyap *l)
{
    *l = (struct lyap){{1, 0}, 1, 0, 0, 0, 0, 0, 0, 0, 0};
}

/* The larger magnitude of a pair (0 for a zero pair, NaN if one is). */
static double max_abs(double a, double b)
{
    double x = fabs(a), y = fabs(b);
    return x > y ? x : y;
}

/* u / 2^k, k the exponent of its larger component (ilogb): |u| in [1, 2 sqrt 2)
 * afterwards; exact (a power of two), up to components 2^-1000 below the
 * other, which carry no direction anyway. */
static void rescale(double u[2], int64_t *exp2)
{
    int k = ilogb(max_abs(u[0], u[1]));
    u[0] = ldexp(u[0], -k);
    u[1] = ldexp(u[1], -k);
    *exp2 += k;
}

/* The slow path of a step whose J u or determinant product left the range
 * (or was zero or non-finite): rescales, and retries J u from a rescaled u
 * (|u| ~ 1, so only a J with non-finite or zero action fails).  Returns 0
 * with the new state in a[], *d, or -1: the step is left out. */
static int slow_step(struct lyap *l, const double J[2][2], double det, double a[2],
                     double *d)
{
    double n2 = a[0] * a[0] + a[1] * a[1];
    if (!(n2 >= RANGE_LO2 && n2 <= RANGE_HI2)) {
        if (!(n2 > 0) || !isfinite(n2)) {
            /* from the vector rescaled to |u| ~ 1 */
            double u[2] = {l->u[0], l->u[1]};
            int64_t e = l->u_exp;
            rescale(u, &e);
            a[0] = J[0][0] * u[0] + J[0][1] * u[1];
            a[1] = J[1][0] * u[0] + J[1][1] * u[1];
            double m = max_abs(a[0], a[1]);
            if (!(m > 0) || !isfinite(m))
                return -1;
            l->u[0] = u[0];
            l->u[1] = u[1];
            l->u_exp = e;
        }
        double m = max_abs(a[0], a[1]);
        if (!(m >= RANGE_LO && m <= RANGE_HI))
            rescale(a, &l->u_exp);
    }
    double ad = fabs(det);
    if (!(ad > 0) || !isfinite(ad))
        return -1;
    double p = l->det * ad;
    if (!(p >= RANGE_LO && p <= RANGE_HI)) {
        /* the product of the two mantissas, its exponent counted apart */
        int e1, e2;
        double m1 = frexp(l->det, &e1), m2 = frexp(ad, &e2);
        p = m1 * m2;
        l->det_exp += (int64_t)e1 + e2;
    }
    *d = p;
    return 0;
}

/* Adds the step; 1 if it was counted, 0 if left out.  The state changes
 * only for a counted step. */
static inline int add(struct lyap *l, const double J[2][2], int ok, double delta)
{
    if (ok != 0) {
        l->singular++;
        return 0;
    }
    double a[2] = {J[0][0] * l->u[0] + J[0][1] * l->u[1], J[1][0] * l->u[0] + J[1][1] * l->u[1]};
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    double n2 = a[0] * a[0] + a[1] * a[1];
    double d = l->det * fabs(det);
    /* one test for the common case: both in range (NaN fails it) */
    if (!(n2 >= RANGE_LO2 && n2 <= RANGE_HI2 && d >= RANGE_LO && d <= RANGE_HI) &&
        slow_step(l, J, det, a, &d) != 0) {
        l->singular++;
        return 0;
    }
    l->u[0] = a[0];
    l->u[1] = a[1];
    l->det = d;
    l->sum_delta += delta;
    l->steps++;
    return 1;
}

void lyap_add(struct lyap *l, const double J[2][2], int ok, double delta)
{
    if (add(l, J, ok, delta)) {
        l->v_break = 0; /* speeds unknown: no term for the next stretch */
        l->gap = 0;
    } else {
        l->gap = 1;
    }
}

void lyap_add_step(struct lyap *l, const double J[2][2], int ok, double delta, double v_in,
                   double v_out)
{
    if (!add(l, J, ok, delta)) {
        l->gap = 1;
        return;
    }
    if (l->gap && l->v_break > 0 && fabs(v_in) > 0)
        l->stick_sum += log(fabs(v_in) / l->v_break);
    l->gap = 0;
    l->v_break = fabs(v_out);
}

double lyap_sticking_term(const struct lyap *l)
{
    return l->steps ? l->stick_sum / (double)l->steps : ((double)NAN);
}

double lyap_identity(const struct lyap *l, double r, double beta)
{
    if (!l->steps)
        return (double)NAN;
    return 2.0 * log(r) - beta * lyap_mean_delta(l) + lyap_sticking_term(l);
}

double lyap_mean_delta(const struct lyap *l)
{
    return l->steps ? l->sum_delta / (double)l->steps : ((double)NAN);
}
