/* model: parameters of Pfeiffer's single-stage gear-rattling model and the
 * free acceleration (shared/MODEL.md).
 *
 * Between impacts the relative tooth displacement s (gap -1 <= s <= 0) obeys
 *     s'' + beta s' = -alpha sin tau + alpha beta cos tau + gamma,
 * tau = omega t scaled time.  Everything here is pure: no state, no I/O.
 */
#ifndef RATTLE_MODEL_H
#define RATTLE_MODEL_H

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
 * else -1 and *why (if non-NULL) points at a static description. */
int model_params_check(const struct model_params *p, const char **why);

/* Free acceleration a(tau) = -alpha sin tau + alpha beta cos tau + gamma:
 * the acceleration of a tooth at rest.  At s = 0 a sticking tooth stays while
 * a > 0; at s = -1 while a < 0. */
double model_free_accel(double alpha, double beta, double gamma, double tau);

/* Reduce tau to [0, 2 pi); *periods (if non-NULL) gets the whole periods
 * removed (tau = 2 pi * periods + result).  Exact for |tau| < 2^52. */
double model_reduce_phase(double tau, long long *periods);

#endif
