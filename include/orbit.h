/* orbit: one trajectory of the noisy impact map, impact by impact.
 *
 * Noise (MODEL.md): each flight n uses alpha_n = alpha (1 + sigma p_n), p_n
 * uniform on (-1, 1) from the orbit's own rng stream; p_n is drawn for every
 * flight whatever sigma is, so runs with the same seed at different sigma
 * see the same p_n (common random numbers).  One (parameters, sigma, seed,
 * stream, initial condition) gives one trajectory, bit for bit.
 *
 * The orbit starts at an initial condition inside the gap (s0, v0, tau0);
 * its first advance flies to the first impact (n = 1).  With lyapunov on,
 * each step's analytic Jacobian feeds a running QR estimate.
 * Not thread-safe per object; distinct objects are independent.
 */
#ifndef RATTLE_ORBIT_H
#define RATTLE_ORBIT_H

#include <stdint.h>

#include "lyap.h"
#include "map.h"
#include "model.h"
#include "rng.h"

struct orbit {
    struct model_params p;   /* nominal parameters */
    double sigma;            /* noise level, 0 <= sigma < 1 */
    struct rng rng;
    struct map_state st;     /* state just before the current impact (n >= 1) */
    struct map_state ic;     /* the initial condition */
    uint64_t n;              /* impacts so far */
    uint64_t stick_count;    /* steps that went through a sticking phase */
    double alpha_eff;        /* alpha of the flight that ended at st */
    double last_delta;       /* its flight time */
    struct map_step_info info; /* of the last step */
    int lyapunov;            /* accumulate the spectrum? */
    struct lyap lyap;
    enum map_status status;  /* MAP_OK or MAP_STUCK while alive; else the orbit ended */
};

/* One impact as reported to callers. */
struct orbit_impact {
    uint64_t n;
    double tau;              /* absolute tau = 2 pi periods + phase */
    double tau_mod;          /* tau mod 2 pi */
    double v;                /* velocity just before the impact */
    int wall;                /* 0 or -1 */
    double alpha_eff;        /* alpha of the flight that ended here */
    int stuck;               /* the flight included a sticking phase */
    double delta;            /* flight time */
};

/* ic: s0 in [-1, 0], v0, tau0 (any real; reduced mod 2 pi).  Returns 0, or
 * -1 for bad parameters (see model_params_check) or a non-finite ic. */
int orbit_init(struct orbit *o, const struct model_params *p, double sigma,
               uint64_t seed, uint64_t stream, double s0, double v0, double tau0,
               int lyapunov);

/* Advances one impact.  Returns MAP_OK or MAP_STUCK (and fills *out if
 * non-NULL); any other status ends the orbit (later calls return it again). */
enum map_status orbit_advance(struct orbit *o, struct orbit_impact *out);

/* Changes alpha or sigma from the next flight on (the engine's nudges). */
void orbit_set_alpha(struct orbit *o, double alpha);
void orbit_set_sigma(struct orbit *o, double sigma);

#endif
