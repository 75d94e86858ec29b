/* saddleview: the chaotic saddle for the explorer's overlays, as
 * background jobs on the job lifecycle (jobs.h):
 *   - its natural measure on the impact section (the impact section view):
 *     the window points of many chaotic transients (saddlejob.h, the
 *     sprinkler of saddle.h), with the escape rate and the exponents;
 *   - its periodic orbits on the basin section (the basin view): the
 *     unstable periodic orbits of period <= qmax found by seek.h (close
 *     returns of transients, Newton), each flight's crossings of s = s0.
 * Read the results only once job_finished and not cancelled (the accessors
 * return nothing otherwise).
 */
#ifndef RATTLE_SADDLEVIEW_H
#define RATTLE_SADDLEVIEW_H

#include <stdint.h>

#include "jobs.h"
#include "map.h"
#include "model.h"
#include "saddle.h"

#define SADDLEVIEW_SAMPLES 1000      /* transients of the measure */
#define SADDLEVIEW_MAX_IMPACTS 5000  /* budget per transient (censored beyond) */
#define SADDLEVIEW_PTS_PER_RUN 200   /* window points kept per transient */
#define SADDLEVIEW_T0 60             /* escape-rate cutoff (rattle saddle's --t0) */
#define SADDLEVIEW_ORBIT_QMAX 8      /* saddle orbits: periods up to this */
#define SADDLEVIEW_MAX_ORBITS 64
#define SADDLEVIEW_MAX_CROSS 4096    /* section crossings kept */

struct saddleview;

/* The measure at p (noiseless) with the periodic attractors tg[0 .. ntg-1]
 * as targets (copied), initial conditions on s = s0 as rattle saddle draws
 * them (v0 in [-3, 3], stream i of seed).  NULL for bad input. */
struct saddleview *saddleview_measure_new(const struct model_params *p,
                                          const struct saddle_target *tg, int ntg, double s0,
                                          uint64_t seed);
/* The saddle orbits at p and their crossings of s = s0. */
struct saddleview *saddleview_orbits_new(const struct model_params *p, double s0);
/* Cancels and joins a background run, frees.  NULL is allowed. */
void saddleview_free(struct saddleview *sv);
struct job *saddleview_lifecycle(struct saddleview *sv);
const struct model_params *saddleview_params(const struct saddleview *sv);
/* 1 once the run is over and complete. */
int saddleview_ready(const struct saddleview *sv);

/* Measure: the window points (pre-impact states, periods 0), *n of them;
 * NULL (n 0) until ready. */
const struct map_state *saddleview_points(const struct saddleview *sv, int *n);
/* Measure: escape rate (NaN if no fit), exponents, runs. */
void saddleview_stats(const struct saddleview *sv, double *kappa, double lambda[2], int *runs);

/* Orbits: the unstable orbits found (*n), and the crossings of s = s0 of
 * their flights as (v, tau mod 2 pi) pairs, xs[2 k], xs[2 k + 1] (*nx). */
int saddleview_orbit_count(const struct saddleview *sv);
const double *saddleview_crossings(const struct saddleview *sv, int *nx);

#endif
