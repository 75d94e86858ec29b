/* saddlejob: many chaotic transients on the worker pool (jobs.h): the
 * lifetimes, saddle windows and saddle points of initial conditions drawn
 * on the section s = s0, v0 uniform in [vmin, vmax], tau0 uniform in
 * [0, 2 pi), sample i from rng stream i of the seed (as attr.h draws them),
 * each run by saddle_lifetime (saddle.h).  Results are stored by sample
 * index, so they do not depend on the thread count.
 */
#ifndef RATTLE_SADDLEJOB_H
#define RATTLE_SADDLEJOB_H

#include <stdatomic.h>
#include <stdint.h>

#include "jobs.h"
#include "saddle.h"

struct saddle_job {
    /* input */
    struct model_params p;
    const struct saddle_target *tg;
    int ntg;
    struct saddle_config cfg;
    int samples;
    uint64_t seed;
    double s0, vmin, vmax;
    int pts_per_run;          /* saddle points kept per run (0: none) */
    /* output, allocated by saddle_job_run, freed by saddle_job_free */
    int *T;                   /* lifetimes */
    unsigned char *censored;
    int *target;              /* captured by (-1 censored or failed) */
    struct saddle_run *runs;
    struct map_state *pts;    /* pts_per_run per sample, runs[i].npts of them used */
    int failed;               /* runs that failed */
};

/* Runs the samples on `threads` workers (0: one per core).  Returns 0, -1
 * if cancelled or the input is bad. */
int saddle_job_run(struct saddle_job *j, int threads, const struct job_sink *sink,
                   atomic_int *cancel);
void saddle_job_free(struct saddle_job *j);

/* Saddle exponents over all windows: lambda[0], lambda[1] (total window
 * impacts in *impacts, mean flight time in *mean_delta); NaN if none. */
void saddle_job_exponents(const struct saddle_job *j, double lambda[2], long long *impacts,
                          double *mean_delta);

/* Laminar phases of `runs` trajectories from initial conditions drawn as
 * above (stream i of seed), each saddle_laminar_run(transient, impacts);
 * results by run index in out[0 .. runs-1].  Returns 0, -1 if cancelled. */
int saddle_job_laminar(const struct model_params *p, const struct saddle_target *ghost,
                       double radius, int min_len, int runs, uint64_t seed, double s0,
                       double vmin, double vmax, long long transient, long long impacts,
                       int threads, const struct job_sink *sink, atomic_int *cancel,
                       struct saddle_laminar *out);

#endif
