/* hopsweep: the sigma x seeds sweep of hop statistics (hop.h), a long job
 * shared by `rattle hop` and the explorer's onset view.
 *
 * RUNS.  One run per (sigma value, seed index k in [0, seeds)): an
 * independent noisy orbit (orbit.h) with the sweep's seed and rng stream k,
 * started on an attractor's cycle point or on the initial condition, fed
 * impact by impact to a hop tracker for `impacts` impacts.  The same stream
 * k at every sigma gives common random numbers across sigma.  Runs are
 * ordered seed-major (all sigma values for seed 0 first), so a view sees
 * the whole sigma range early and its detail as the seeds come in.
 * Results are stored by run index: they do not depend on the thread count.
 *
 * ATTRACTORS.  Those of the noiseless map at the sweep's alpha: attr_find
 * with attr_default_config (or a set the caller already has).  Labels are
 * the set's (A, B, ...); hops are between whatever periodic attractors
 * exist; with none, every impact is transient.
 *
 * THREADS.  hopsweep_run blocks until every run is done (or cancelled);
 * the explorer runs the same work in the background through the sweep's
 * lifecycle (hopsweep_lifecycle, jobs.h).  While it runs, any other thread
 * may call hopsweep_get_run, hopsweep_point, hopsweep_onset,
 * hopsweep_runs_done and hopsweep_impacts_done: completed runs are published with release/acquire
 * order and the per-sigma pools under a mutex, so those reads are safe and
 * cheap (no run is ever half visible).  hopsweep_destroy cancels and joins
 * a background run; call it only after a hopsweep_run in another thread
 * returned.
 */
#ifndef RATTLE_HOPSWEEP_H
#define RATTLE_HOPSWEEP_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "attr.h"
#include "hop.h"
#include "jobs.h"
#include "model.h"

#define HOPSWEEP_MAX_SIGMA 1000
#define HOPSWEEP_MAX_SEEDS 10000
#define HOPSWEEP_MAX_RUNS 200000
#define HOPSWEEP_MAX_WORK 1.0e11    /* impacts over all runs (about a day of CPU) */

struct hopsweep_config {
    struct model_params p;       /* alpha is the sweep's (noiseless) alpha */
    const double *sigma;         /* nsigma values in [0, 1) (copied by create) */
    int nsigma;                  /* 1 .. HOPSWEEP_MAX_SIGMA */
    int seeds;                   /* 1 .. HOPSWEEP_MAX_SEEDS */
    uint64_t seed;               /* run k uses rng stream k of this seed */
    uint64_t impacts;            /* per run, >= 1 */
    const char *start;           /* an attractor label ("A", "B", ...): start on
                                    its first cycle point; NULL: on (s0, v0, tau0) */
    double s0, v0, tau0;
    struct hop_rule rule;
    int lyapunov;                /* 1: estimate lambda_max of each run */
    int threads;                 /* 0 = one per core */
};

/* Defaults: the paper's parameters, sigma not set (caller's), 5 seeds,
 * seed 1, 50000 impacts, start "A", ic (-0.5, 0.5, 1), HOP_DEFAULT_TOL,
 * HOP_DEFAULT_CONFIRM, lyapunov on, all cores. */
void hopsweep_default_config(struct hopsweep_config *cfg);

/* One finished run. */
struct hopsweep_run {
    double sigma;
    int sigma_index, seed_index;
    int status;                  /* 0, or the enum map_status that ended the orbit early */
    struct hop_stats st;         /* its statistics (st.impacts = impacts done) */
};

/* The pooled statistics of one sigma over the seeds finished so far. */
struct hopsweep_point {
    double sigma;
    int seeds, seeds_done;
    struct hop_stats st;         /* pooled: impacts = total over those seeds */
    struct hop_tracker pool;     /* pooled counters and histograms */
    double lyapunov_mean;        /* mean of the runs' lambda_max (NaN if none) */
    double lyapunov_err;         /* its standard error (NaN if < 2 runs) */
    int failed;                  /* runs whose orbit ended early */
};

struct hopsweep;

/* Checks cfg, finds the attractors (or copies *set if non-NULL), checks the
 * start label.  NULL on bad input, with a one-line reason in err (size
 * errlen), e.g. "no attractor A at alpha 2.2 (found: B)". */
struct hopsweep *hopsweep_create(const struct hopsweep_config *cfg,
                                 const struct attr_set *set, char *err, size_t errlen);
void hopsweep_destroy(struct hopsweep *hs);

/* The attractors used (valid until destroy). */
const struct attr_set *hopsweep_attrs(const struct hopsweep *hs);
int hopsweep_nsigma(const struct hopsweep *hs);
int hopsweep_nruns(const struct hopsweep *hs);
/* The (possibly clipped) start state used, if any: 1 and *x, or 0 for the ic. */
int hopsweep_start_state(const struct hopsweep *hs, struct map_state *x);

/* Runs every run not done yet, on cfg.threads workers.  sink: progress in
 * runs (done, total), may be NULL.  cancel: an extra flag that stops this
 * call (jobs.h, may be NULL); the cancel flags are also checked every 4096
 * impacts inside a run, and a cancelled run is not recorded.  Returns 0
 * when all runs are done, -1 if cancelled (calling it again resumes, unless
 * the lifecycle itself was cancelled with job_cancel). */
int hopsweep_run(struct hopsweep *hs, const struct job_sink *sink, atomic_int *cancel);

/* The sweep's lifecycle (jobs.h): job_start (threads: as cfg.threads) /
 * job_wait in the background, job_cancel, job_running, job_progress (runs),
 * job_seconds.  Valid until hopsweep_destroy. */
struct job *hopsweep_lifecycle(const struct hopsweep *hs);

/* Run i (in [0, nruns)): 1 and *out if it is done, else 0. */
int hopsweep_get_run(const struct hopsweep *hs, int i, struct hopsweep_run *out);
/* Pooled point of sigma index j; returns seeds_done. */
int hopsweep_point(const struct hopsweep *hs, int j, struct hopsweep_point *out);
/* Smallest sigma whose finished runs saw a hop, NaN if none yet. */
double hopsweep_onset(const struct hopsweep *hs);
int hopsweep_runs_done(const struct hopsweep *hs);
/* Impacts done over all runs so far (updated every 4096 impacts). */
uint64_t hopsweep_impacts_done(const struct hopsweep *hs);

#endif
