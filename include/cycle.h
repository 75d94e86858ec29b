/* cycle: periodic orbits of the noiseless impact map.
 *
 * Detection: a trajectory has settled on a cycle of q impacts when the last
 * 2q states repeat with period q to within a tolerance (in v and in phase,
 * phase compared modulo 2 pi) and on the same walls.  Its period in forcing
 * time is m = round((tau_{n} - tau_{n-q}) / 2 pi).
 *
 * Refinement: Newton's method on the q-impact return map,
 *     F(v, tau) = (v_q - v, tau_q - tau - 2 pi m) = 0,
 * with the analytic Jacobian (product of the q step Jacobians minus I).
 * It stops on the residual, not on the step: at the rounding floor of the
 * return map (|F| <= CYCLE_FLOOR_ULPS ulps of max(|v|, 2 pi (m + 1))), or
 * once |F| < CYCLE_NEWTON_TOL and an iteration no longer halves it, or
 * after CYCLE_NEWTON_MAX iterations; the best iterate is kept and accepted
 * if |F| < CYCLE_NEWTON_TOL.  The sequence of walls and of sticking steps
 * must stay the same.  Accuracy: the points repeat under the map to its
 * rounding level (~1e-15 at the paper's parameters); their distance to the
 * exact cycle is that divided by the distance of the multipliers from 1.
 * Floquet multipliers: eigenvalues of the product Jacobian (complex pairs
 * reported as such); the cycle is stable when both have modulus < 1.  The
 * Lyapunov exponents of the cycle are ln|mu_i| / q per impact (for a
 * complex pair both equal ln|det|/(2q)).
 *
 * Sticking cycles: a step with a sticking phase ends at the release, which
 * depends on the arrival state only through which contact it is, so its
 * Jacobian is 0 (map.h) and so is the product: a cycle through a sticking
 * phase is an ordinary periodic orbit with both Floquet multipliers 0
 * (superstable: Lyapunov exponents -inf, reported as -HUGE_VAL).  Newton
 * then converges in one step (x -> its q-th image).  `sticking` counts
 * those steps per period.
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

#define CYCLE_MAX_Q 256         /* longest cycle held (sticking cycles count every chatter impact) */
#define CYCLE_NEWTON_TOL 1e-11  /* a residual below this is accepted */
#define CYCLE_NEWTON_MAX 40     /* Newton iterations at most */
#define CYCLE_FLOOR_ULPS 4.0    /* the residual's rounding floor, in ulps (see above) */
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
    int sticking;               /* steps with a sticking phase per period (0: none);
                                   then mu = 0, 0 and lyap = -HUGE_VAL */
};

/* Looks for a cycle among the last states of a trajectory: hist[0..n-1] in
 * time order (the most recent last).  Returns q (1..qmax, with 2q <= n) for
 * the smallest q that repeats to within tol, reduced to a divisor d of q
 * that repeats to within CYCLE_DIVISOR_SLACK tol (a focus converging with
 * multipliers near -|mu| matches two turns before one), or 0. */
int cycle_detect(const struct map_state *hist, int n, int qmax, double tol);

/* Refines the cycle of period q through the pre-impact state x0 (noiseless,
 * alpha of p) and fills *out.  Returns 0, or -1 when Newton fails (no
 * convergence, a change of the sequence of walls or of sticking steps). */
int cycle_refine(const struct model_params *p, const struct map_state *x0, int q,
                 struct cycle *out);

/* Distance of a state to the nearest point of the cycle on the same wall:
 * max(|dv|, |dphase| mod 2pi); INFINITY if no point is on that wall. */
/* The eigenvalues of a 2x2 matrix M, the roots of mu^2 - tr mu + det:
 * real ones into re[] in decreasing order (the larger in magnitude from the
 * quadratic formula, the other by the stable form det / m1, so neither
 * loses digits to cancellation) with im[] zero, returning 0; a complex pair
 * as re[0] = re[1] = tr / 2, im[] = +-sqrt(-disc), returning 1.  *det gets
 * det M.  Shared by the cycle and continuation code, which must agree. */
int cycle_eigen2(const double M[2][2], double re[2], double im[2], double *det);

double cycle_distance(const struct cycle *c, const struct map_state *x);

/* Distance of two states: max(|dv|, |dphase| mod 2pi), INFINITY on
 * different walls. */
double cycle_state_distance(const struct map_state *a, const struct map_state *b);

/* Index of that nearest point (or -1). */
int cycle_nearest(const struct cycle *c, const struct map_state *x);

/* cycle_distance(c, x) < tol, with the velocity tested first (no phase
 * folded for points that it already rules out): for per-impact tests. */
int cycle_within(const struct cycle *c, const struct map_state *x, double tol);

#endif
