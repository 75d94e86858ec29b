/* contjob: continuation of periodic orbits across an alpha window on the
 * job lifecycle (jobs.h), for the explorer's bifurcation overlay and its
 * "continue the orbit under the cursor".
 *
 * A contjob takes seeds, each either an orbit (cont.h, from
 * cont_orbit_solve) or a request to find one: the orbit of period at most
 * CONTJOB_FIND_QMAX at the seed's parameters with an impact nearest the
 * phase tau (seek_orbits, then seek_nearest).  It runs in three passes of
 * job_for items, cancellable between items (one cont_run, at most a few
 * tenths of a second):
 *   1. each find request is resolved (contjob_found says what came out);
 *   2. each orbit is continued (cont_run, its first doubled branch followed) down
 *      to lo and up to hi: two runs, or one when it lies at or past an end;
 *   3. a run whose first segment folded and came back to the start value
 *      (stop "window") is continued on from that end point to the far end of
 *      the window, so the unstable half of a fold is followed across the
 *      window too, not only back to where the stable half started.
 * Results are stored by run slot, so they do not depend on the thread
 * count; read them (contjob_run) only once job_finished and not cancelled.
 */
#ifndef RATTLE_CONTJOB_H
#define RATTLE_CONTJOB_H

#include "cont.h"
#include "jobs.h"
#include "model.h"

#define CONTJOB_MAX_SEEDS 16
#define CONTJOB_FIND_QMAX 12     /* periods searched by a find request */
#define CONTJOB_FIND_CAP 96      /* orbits a find request looks among */
#define CONTJOB_STEP_MAX 2e-3    /* the continuation's largest step (the view's resolution) */
#define CONTJOB_SEGMENTS 2       /* the orbit's branch and its first doubling (the deeper
                                    doublings, 20 and 40 impacts, cost 4x as much and
                                    crowd the cascade) */

struct contjob_seed {
    int find;                    /* 0: orb is the start; 1: find it at (p, tau) */
    struct cont_orbit orb;
    struct model_params p;
    double tau;
    double max_dist;             /* find: an impact within this of tau (mod 2 pi) */
    int owner;                   /* the caller's tag, returned with each run */
};

struct contjob;

/* A new job (nothing runs yet) for seeds[0 .. n-1] (copied; n <= CONTJOB_MAX_SEEDS)
 * over the window [lo, hi] of alpha.  NULL for bad input (n out of range,
 * lo >= hi). */
struct contjob *contjob_new(const struct contjob_seed *seeds, int n, double lo, double hi);
/* Cancels and joins a background run, frees everything.  NULL is allowed. */
void contjob_free(struct contjob *j);
struct job *contjob_lifecycle(struct contjob *j);

int contjob_nseeds(const struct contjob *j);
double contjob_lo(const struct contjob *j);
double contjob_hi(const struct contjob *j);

/* After the run: find request k: 0 and *out the orbit found (*dist its
 * phase distance to tau, *candidates the orbits looked among); 1 when the
 * nearest orbit is farther than max_dist (*out, *dist that one; it is not
 * continued); -1 when no orbit was found at all (*candidates 0), and for a
 * seed that was an orbit.  Any pointer may be NULL. */
int contjob_found(const struct contjob *j, int k, struct cont_orbit *out, double *dist,
                  int *candidates);

/* Run slots: 4 per seed (down, up, and the follow-ons of each).  Slot i:
 * NULL if unused, else its result; *owner the seed's tag. */
int contjob_nruns(const struct contjob *j);
const struct cont_result *contjob_run(const struct contjob *j, int i, int *owner);

#endif
