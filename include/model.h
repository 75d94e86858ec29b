/* model: parameters of Pfeiffer's single-stage gear-rattling model and the
 * free acceleration (shared/MODEL.md).
 *
 * Between impacts the relative tooth displacement s (gap -1 <= s <= 0) obeys
 *     s'' + beta s' = -alpha sin tau + alpha beta cos tau + gamma,
 * tau = omega t scaled time.  Everything here is pure: no state, no I/O.
 */
#ifndef RATTLE_MODEL_H
#define RATTLE_MODEL_H

#include <math.h>

#define MODEL_TWO_PI 6.283185307179586476925286766559

struct model_params {
    double alpha; /* driving amplitude (paper: control parameter in [1.5, 2.5]) */
    double beta;  /* oil-drag damping, > 0 (paper 0.1) */
    double gamma; /* scaled oil-splash torque (paper 0.1) */
    double r;     /* restitution coefficient, 0 < r < 1 (paper 0.95) */
};

/* The paper's parameters: alpha 1.985, beta 0.1, gamma 0.1, r 0.95. */
struct model_params model_paper_params(void);

/* The default initial condition (s0, v0, tau0) of a trajectory: mid-gap on
 * the section s0 = -0.5, moving towards the wall s = 0; at the paper's
 * parameters it settles on attractor A. */
#define MODEL_DEFAULT_S0 (-0.5)
#define MODEL_DEFAULT_V0 0.5
#define MODEL_DEFAULT_TAU0 1.0

/* 0 if p is usable by the core (all finite, alpha >= 0, beta > 0, 0 < r < 1),
 * else -1 and *why (if non-NULL) points at a static description (NULL for
 * usable parameters).  Inline, its common case: the map checks its
 * parameters at every step; model_params_why is the full form. */
int model_params_why(const struct model_params *p, const char **why);
static inline int model_params_check(const struct model_params *p, const char **why)
{
    if (isfinite(p->alpha) && isfinite(p->beta) && isfinite(p->gamma) && p->alpha >= 0 &&
        p->beta > 0 && p->r > 0 && p->r < 1) {
        if (why)
            *why = 0;
        return 0;
    }
    return model_params_why(p, why);
}

/* Free acceleration a(tau) = -alpha sin tau + alpha beta cos tau + gamma:
 * the acceleration of a tooth at rest.  At s = 0 a sticking tooth stays while
 * a > 0; at s = -1 while a < 0. */
double model_free_accel(double alpha, double beta, double gamma, double tau);

/* Reduce tau to [0, 2 pi); *periods (if non-NULL) gets the whole periods
 * removed (tau = 2 pi * periods + result).  Exact for |tau| < 2^52.
 * Method: k = floor(tau / 2pi), the remainder tau - k 2pi rounded once
 * (2pi meaning MODEL_TWO_PI), then one correction step, since the division
 * may round so that the remainder lands just outside [0, 2pi).
 *   The common case of every flight, 0 <= tau < 2^30, without the library
 * call of fma (the baseline x86-64 has no fma instruction): the remainder
 * is (tau - k HI) - k LO with 2pi = HI + LO split into 25 and 24
 * significant bits; k < 2^28, so both products are exact, and so is the
 * first difference (both terms are multiples of ulp(tau) <= 2^-22, and it
 * is below 16), so the one rounding is that of fma(-k, 2pi, tau), to the
 * bit.  For tau < 2^22 also without the division's latency: q = tau *
 * (1/2pi) and tau / 2pi are both within 2^-32 of the exact quotient
 * (q < 2^20), so their floors agree unless q lies within 2^-30 of a whole
 * number, and there the quotient itself is taken.  Elsewhere the division
 * and fma themselves.  Inline: every impact reduces its phase, with no
 * library call in the common case. */
#define MODEL_TWO_PI_HI 0x1.921fb5p+2  /* 2pi's leading 25 bits */
#define MODEL_TWO_PI_LO 0x1.110b46p-24 /* MODEL_TWO_PI - MODEL_TWO_PI_HI, exact */
#define MODEL_INV_TWO_PI 0.15915494309189533576888376337251 /* 1 / 2pi, rounded */
static inline double model_reduce_phase(double tau, long long *periods)
{
    double k, ph;
    if (tau >= 0 && tau < 0x1p30) {
        /* floor of a non-negative quotient below 2^28 by truncation: a
         * conversion instruction, where floor is a library call */
        double q = tau * MODEL_INV_TWO_PI;
        k = (double)(long long)q;
        if (!(tau < 0x1p22 && q - k > 0x1p-30 && q - k < 1 - 0x1p-30))
            k = (double)(long long)(tau / MODEL_TWO_PI);
        ph = (tau - k * MODEL_TWO_PI_HI) - k * MODEL_TWO_PI_LO;
    } else {
        k = floor(tau / MODEL_TWO_PI);
        ph = fma(-k, MODEL_TWO_PI, tau);
    }
    if (ph < 0) {
        ph += MODEL_TWO_PI;
        k -= 1;
    } else if (ph >= MODEL_TWO_PI) {
        ph -= MODEL_TWO_PI;
        k += 1;
    }
    if (ph < 0 || ph >= MODEL_TWO_PI)
        ph = 0;
    if (periods)
        *periods = (long long)k;
    return ph;
}

#endif
