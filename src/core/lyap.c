/* lyap.c: QR (Gram-Schmidt) Lyapunov spectrum; see include/lyap.h. */
#include "lyap.h"

#include <math.h>

void lyap_init(struct lyap *l)
{
    *l = (struct lyap){{{1, 0}, {0, 1}}, {0, 0}, 0, 0, 0, 0, 0, 0};
}

/* Adds the step; 1 if it was counted, 0 if left out. */
static int add(struct lyap *l, const double J[2][2], int ok, double delta)
{
    if (ok != 0) {
        l->singular++;
        return 0;
    }
    /* columns a = J q0, b = J q1 */
    double a0 = J[0][0] * l->q[0][0] + J[0][1] * l->q[1][0];
    double a1 = J[1][0] * l->q[0][0] + J[1][1] * l->q[1][0];
    double b0 = J[0][0] * l->q[0][1] + J[0][1] * l->q[1][1];
    double b1 = J[1][0] * l->q[0][1] + J[1][1] * l->q[1][1];
    double r00 = hypot(a0, a1);
    if (!(r00 > 0) || !isfinite(r00)) {
        l->singular++;
        return 0;
    }
    double e0 = a0 / r00, e1 = a1 / r00;
    double r01 = e0 * b0 + e1 * b1;
    double c0 = b0 - r01 * e0, c1 = b1 - r01 * e1;
    /* |R11| from the determinant, which is exact where Gram-Schmidt on a
     * nearly parallel pair would cancel: det J = R00 R11 (|det Q| = 1) */
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    double r11 = fabs(det) / r00;
    if (!(r11 > 0) || !isfinite(r11)) {
        l->singular++;
        return 0;
    }
    /* second frame vector: orthogonal to e, oriented like c */
    double f0 = -e1, f1 = e0;
    if (f0 * c0 + f1 * c1 < 0) {
        f0 = -f0;
        f1 = -f1;
    }
    l->q[0][0] = e0;
    l->q[1][0] = e1;
    l->q[0][1] = f0;
    l->q[1][1] = f1;
    l->sum[0] += log(r00);
    l->sum[1] += log(r11);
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

void lyap_exponents(const struct lyap *l, double out[2])
{
    if (l->steps == 0) {
        out[0] = out[1] = ((double)NAN);
        return;
    }
    out[0] = l->sum[0] / (double)l->steps;
    out[1] = l->sum[1] / (double)l->steps;
}

double lyap_mean_delta(const struct lyap *l)
{
    return l->steps ? l->sum_delta / (double)l->steps : ((double)NAN);
}
