/* rare: escape rates far below the reach of brute force, by adaptive
 * multilevel splitting (AMS: Cerou & Guyader, "Adaptive multilevel
 * splitting for rare event analysis", Stoch. Anal. Appl. 25, 417 (2007);
 * the tie-handling, unbiased variant: Brehier, Gazeau, Goudenege, Lelievre
 * & Rousset, Ann. Appl. Probab. 26, 3559 (2016)).
 *
 * THE RATE.  For a Markov chain (one step = one impact) living near an
 * attractor X, with a reaction coordinate xi (0 on X, < 1 elsewhere) and a
 * target T (the event: here a hop confirmed on Y), the escape rate per
 * step spent near X is, to first order in the rate (the flux formula of
 * transition-path sampling / forward flux sampling),
 *     k = Phi * p,
 * Phi: crossings per step of the level z0 by the chain coming from the
 *      core set A0 = {xi < za} (za < z0), counted on a direct run started
 *      on X (phase 1; a run that reaches T is restarted on X, and the
 *      steps after the hit are not counted);
 * p:   the probability that the chain started at such a crossing (drawn
 *      from the crossings recorded in phase 1) reaches T before A0.
 * p is estimated by AMS with N particles: each runs until T (score 1) or
 * A0; at each iteration the particles whose maximum score is the smallest
 * (all of them on ties) are killed and each is replaced by a copy of a
 * random survivor, branched at the first point of its path above that
 * level and continued with fresh noise; p_hat = prod_j (1 - K_j / N) x
 * (fraction in T at the end).  This p_hat is unbiased for any xi.
 *
 * ERRORS.  R independent replicas (rng streams) give p_hat_1..R; p is their
 * mean with the standard error of the mean s_p (exact for unbiased
 * replicas, no asymptotic assumption on xi).  Phi has relative error
 * 1/sqrt(crossings) (counting).  The 95% interval of k is
 *     k exp(+-t_{R-1} sqrt((s_p/p)^2 + 1/crossings))
 * (delta method on log k; t the Student quantile).  With p_hat = 0 in every
 * replica (each died out: all its particles tied below T) the rate is
 * reported as 0 with the interval [0, INFINITY]: no bound follows.  The
 * variance of p_hat grows as the level crossings get harder (near sigma*
 * the escape needs one particular noise sequence and replicas die out,
 * and the typical p_hat falls below its mean): so while some replica died
 * out, phase 2 is run again with 4 x the particles, up to particles_max.
 *
 * Thread safety: rare_estimate runs the replicas on jobs_parallel_for;
 * results do not depend on the thread count.
 */
#ifndef RATTLE_RARE_H
#define RATTLE_RARE_H

#include <stddef.h>
#include <stdint.h>

#include "attr.h"
#include "jobs.h"
#include "rng.h"

/* A Markov chain seen by AMS.  state_size bytes of plain data per state. */
struct rare_system {
    size_t state_size;
    /* one step in place with noise from g; 0, or -1 if the step failed
     * (the particle then counts as returned to A0) */
    int (*step)(const void *ctx, void *state, struct rng *g);
    /* the reaction coordinate in [0, 1) */
    double (*score)(const void *ctx, const void *state);
    /* 1 if the state is in the target T */
    int (*in_target)(const void *ctx, const void *state);
    const void *ctx;
    const void *start;     /* a state on X (phase 1 starts and restarts here) */
};

struct rare_config {
    int particles;         /* N (default 100) */
    int particles_max;     /* while a replica dies out, N x 4 up to this (1600) */
    int replicas;          /* R (default 10) */
    uint64_t phase1_steps; /* length of the flux run (default 200000) */
    double za, z0;         /* levels; negative: from phase 1 (quantiles 0.5 and 0.95 of xi) */
    uint64_t max_path;     /* a particle longer than this counts as returned (1e6) */
    uint64_t max_iter;     /* AMS iterations per replica (default 200000) */
    uint64_t seed;
    int threads;
    atomic_int *cancel;    /* NULL, or set: the estimate stops soon (returns -1) */
};

struct rare_result {
    double rate, rate_lo, rate_hi;   /* per step spent near X; 95% */
    double flux, p, p_se;            /* Phi, mean p_hat, its standard error */
    double za, z0;                   /* the levels used */
    uint64_t crossings, phase1_steps, phase1_hits;
    int replicas, extinct;           /* replicas, of which with p_hat = 0 (last pass) */
    int particles;                   /* N of the last pass */
    uint64_t steps;                  /* all steps simulated (cost) */
};

struct rare_config rare_default_config(void);

/* Estimates the rate.  Returns 0, or -1 for a bad system/config, when
 * phase 1 saw no crossing, or when cfg->cancel was set (out->rate NaN). */
int rare_estimate(const struct rare_system *sys, const struct rare_config *cfg,
                  struct rare_result *out);

/* ---- the gear model's hop X -> Y ------------------------------------------
 * State: the pre-impact state and the count of consecutive impacts within
 * tol of Y's cycle; step: map_step with alpha (1 + sigma p), p uniform on
 * (-1, 1); target: `confirm` consecutive impacts within tol of Y's cycle
 * (the hop rule of hop.h); score xi = d_X / (d_X + d_Y), d the distance
 * to a cycle (cycle_distance), capped below 1. */
struct rare_gear {
    struct model_params p;
    double sigma;
    const struct cycle *X, *Y;
    double tol;
    int confirm;
};
struct rare_gear_state {
    struct map_state x;
    int streak;
    double dy;     /* cycle_distance(Y, x), kept by the step for the score */
};
/* Fills *sys for the hop g->X -> g->Y (start: X's first point, held in
 * *start, which must outlive sys). */
void rare_gear_system(const struct rare_gear *g, struct rare_gear_state *start,
                      struct rare_system *sys);

#endif
