/* seek: periodic orbits of the noiseless impact map found from
 * trajectories, stable and unstable alike, for the explorer's "continue the
 * orbit under the cursor" and its overlay of the saddle orbits.
 *
 * METHOD.  SEEK_ICS initial conditions on a lattice of the section
 * s = SEEK_S0 (v0 over [SEEK_V_LO, SEEK_V_HI], tau0 over [0, 2 pi), offset
 * rows so no two share a tau0) are each iterated SEEK_SKIP impacts, then
 * SEEK_RECORD impacts are recorded.  Two kinds of starting points for
 * Newton's method (cont_orbit_solve, analytic Jacobian) come out of them:
 *   - a settled cycle: the last 2q recorded states repeat with period q
 *     (cycle_detect): a stable orbit (an attractor);
 *   - close returns (Auerbach, Cvitanovic, Eckmann, Gunaratne & Procaccia,
 *     PRL 58, 2387, 1987): x_n and x_{n+q} on the same wall within
 *     SEEK_RETURN_TOL (max(|dv|, |dphase|) mod 2 pi): a chaotic transient
 *     passes close to the unstable periodic orbits of the chaotic saddle it
 *     lives on, and Newton from x_n converges to one of them.  At most
 *     SEEK_TRIES returns are tried per q, closest first.
 * A converged orbit is reduced to its least period (a divisor d of q whose
 * points repeat within CYCLE_SAME_TOL is solved again with d) and kept once
 * (two orbits are the same when they have the same q and every point of
 * one lies within SEEK_SAME_TOL of a point of the other).
 *
 * What it cannot promise: an orbit that no trajectory from the lattice
 * approaches (an unstable orbit far from every transient, or a stable one
 * whose basin misses every lattice point) is not found; the answer is a
 * set of orbits that exist (each a converged Newton solution with
 * residual < CONT_NEWTON_TOL scale), not the set of all orbits.
 *
 * Cost: SEEK_ICS * (SEEK_SKIP + SEEK_RECORD) map steps plus at most
 * qmax * SEEK_TRIES Newton solves of q steps: about 0.1 s for qmax = 12.
 * Pure: no globals, no I/O, no threads. */
#ifndef RATTLE_SEEK_H
#define RATTLE_SEEK_H

#include "cont.h"
#include "model.h"

#define SEEK_ICS 256          /* initial conditions (a 32 x 8 lattice) */
#define SEEK_S0 (-0.5)        /* their section: mid-gap, as the basins' */
#define SEEK_V_LO (-3.0)
#define SEEK_V_HI 3.0
#define SEEK_SKIP 100         /* impacts skipped (off the lattice, onto the saddle) */
#define SEEK_RECORD 1500      /* impacts recorded per initial condition */
#define SEEK_RETURN_TOL 0.05  /* a close return */
#define SEEK_TRIES 64         /* Newton starts per period q, closest returns first */
#define SEEK_SAME_TOL 1e-6    /* two solutions this close are one orbit */
#define SEEK_MAX_Q 24         /* longest period sought */

/* The distinct periodic orbits of period 1 .. qmax (<= SEEK_MAX_Q) found at
 * p (noiseless), at most cap of them, into out[]; stable orbits first, then
 * by q.  Returns how many (0 .. cap), or -1 for bad input. */
int seek_orbits(const struct model_params *p, int qmax, struct cont_orbit *out, int cap);

/* Of orbits[0 .. n-1], the one "under" the phase tau: among those with an
 * impact within tol of tau (distance mod 2 pi), a stable one first, then
 * the least period, then the nearest (what a bifurcation diagram shows at
 * tau is the attractor, and of the many unstable orbits of a chaotic
 * saddle the simplest); if none is within tol, the nearest of all.  Its
 * index, *dist (may be NULL) its phase distance; -1 if n < 1. */
int seek_nearest(const struct cont_orbit *orbits, int n, double tau, double tol, double *dist);

/* 1 when a and b are the same orbit (see above). */
int seek_same_orbit(const struct cont_orbit *a, const struct cont_orbit *b);

#endif
