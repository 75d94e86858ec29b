/* cycle: periodic orbits of the noiseless impact map.
 *
 * Detection: a trajectory has settled on a cycle of q impacts when the last
 * 2q states repeat with period q to within a tolerance (in v and in phase,
 * phase compared modulo 2 pi) and on the same walls.  Its period in forcing
 * time is m = round((tau_{n} - tau_{n-q}) / 2 pi).
 *
 * Refinement: Newton's method on the q-impact return map,
 *     F(v, tau) = (v_q - v, tau_q - tau - 2 pi m) = 0,
 * with the analytic Jacobian (product of the q step Jacobians minus I),
 * stopping at |F| < CYCLE_NEWTON_TOL; the wall sequence must stay the same.
 * Floquet multipliers: eigenvalues of the product Jacobian (complex pairs
 * reported as such); the cycle is stable when both have modulus < 1.  The
 * Lyapunov exponents of the cycle are ln|mu_i| / q per impact (for a
 * complex pair both equal ln|det|/(2q)).
 *
 * Minimal period: a refined cycle whose points repeat with a divisor d of q
 * is refined again with q = d, so a cycle is always reported with its
 * least period (detection alone may match after two turns first).
 *
 * Canonical form: the points are listed in orbit order starting from the
 * impact with the smallest phase, so a cycle has one representation.
 */
#ifndef RATTLE_CYCLE_H
#define RATTLE_CYCLE_H

#include "map.h"
#include "model.h"

#define CYCLE_MAX_Q 64
#define CYCLE_NEWTON_TOL 1e-11
#define CYCLE_SAME_TOL 1e-8   /* refined points this close are the same point */
#define CYCLE_DIVISOR_SLACK 10.0 /* see cycle_detect: a divisor of q within 10 tol */

struct cycle {
    int q;                      /* impacts per period */
    int m;                      /* forcing periods per period */
    struct map_state pts[CYCLE_MAX_Q]; /* pre-impact states, periods = 0 */
    double mu_re[2], mu_im[2];  /* Floquet multipliers (mu_re[0] >= mu_re[1] if real) */
    int complex_pair;           /* 1 if mu are a complex-conjugate pair */
    double lyap[2];             /* exponents per impact, lyap[0] >= lyap[1] */
    double mean_delta;          /* mean flight time per impact = 2 pi m / q */
    int stable;                 /* |mu_i| < 1 for both */
    int newton_iters;
    double residual;            /* |F| at the refined point */
};

/* Looks for a cycle among the last states of a trajectory: hist[0..n-1] in
 * time order (the most recent last).  Returns q (1..qmax, with 2q <= n) for
 * the smallest q that repeats to within tol, reduced to a divisor d of q
 * that repeats to within CYCLE_DIVISOR_SLACK tol (a focus converging with
 * multipliers near -|mu| matches two turns before one), or 0. */
int cycle_detect(const struct map_state *hist, int n, int qmax, double tol);

/* Refines the cycle of period q through the pre-impact state x0 (noiseless,
 * alpha of p) and fills *out.  Returns 0, or -1 when Newton fails (no
 * convergence in 30 iterations, a sticking step, a change of wall sequence). */
int cycle_refine(const struct model_params *p, const struct map_state *x0, int q,
                 struct cycle *out);

/* Distance of a state to the nearest point of the cycle on the same wall:
 * max(|dv|, |dphase| mod 2pi); INFINITY if no point is on that wall. */
double cycle_distance(const struct cycle *c, const struct map_state *x);

/* Index of that nearest point (or -1). */
int cycle_nearest(const struct cycle *c, const struct map_state *x);

#endif
