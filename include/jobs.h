/* jobs: long batch work (basin grids, bifurcation sweeps, uncertainty
 * exponents, sigma sweeps) on worker threads, shared by the CLI and TUI:
 * a parallel-for over a pool of threads, and one job lifecycle (struct
 * job) that every long job uses, in the calling thread or in the
 * background.
 *
 * THE POOL.  jobs_parallel_for runs item(ctx, i, worker) for every i in
 * [0, count) on `threads` worker threads (0 = one per online core), handing
 * out indices in increasing order in small batches, so the caller can order
 * its items coarse-first.  Results must be written by the item into caller
 * storage indexed by i: then they do not depend on the thread count.
 * worker is the worker's number in [0, threads) (for per-worker scratch).
 * The calling thread is worker 0.  Workers block all signals (the caller's
 * thread handles them).
 *
 * THE SINK (STYLE.md habit 4: the producer reports through an interface,
 * the CLI and the TUI each give their own).  report(ctx, done, total) is
 * called from a worker thread after a batch (serialised: never two at
 * once), at most every ~50 ms and once at the end.  A job's result is what
 * its run returns (job_run, job_wait) and what its module's accessors read.
 *
 * CANCEL.  When a cancel flag becomes nonzero, no new item starts and the
 * run returns -1 once running items finish.
 */
#ifndef RATTLE_JOBS_H
#define RATTLE_JOBS_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

struct job_sink {
    void (*report)(void *ctx, uint64_t done, uint64_t total); /* may be NULL */
    void *ctx;
};

typedef void (*job_item_fn)(void *ctx, uint64_t index, int worker);

/* Number of online cores (>= 1). */
int jobs_default_threads(void);

/* The pool (see above): progress to sink (may be NULL), *cancel (may be
 * NULL) stops it.  Returns 0 when all items ran, -1 if cancelled. */
int jobs_parallel_for(uint64_t count, int threads, job_item_fn item, void *ctx,
                      const struct job_sink *sink, atomic_int *cancel);

/* Starts a background thread (pthread_create) with every signal blocked in
 * it, as the workers are: only the caller's thread handles signals.
 * Returns pthread_create's result (0 on success). */
int jobs_spawn_quiet(pthread_t *thread, void *(*fn)(void *), void *arg);

/* Monotonic clock in seconds, for progress estimates and timings. */
double jobs_now(void);

/* ---- the job lifecycle ----------------------------------------------------
 *
 * A job is a piece of work with `total` units of progress, run once at a
 * time: in the calling thread (job_run, which the CLI uses), or on a
 * background thread with every signal blocked (job_start, then job_wait;
 * the explorer).  The work function does its items with job_for, which is
 * jobs_parallel_for with the job's sink and cancel flags, counting the
 * job's progress; it returns 0 when complete, -1 when cancelled.
 *
 * States: new (not run yet) -> running -> finished; job_run / job_start on
 * a finished job runs it again (progress restarts from 0; the work decides
 * what a second run does).  Cancel is sticky: once job_cancel is called,
 * every later run of the job stops at once.  An extra flag given to
 * job_run (e.g. set from a CLI signal handler) stops that run only.
 *
 * Threads: job_cancel, job_cancelled, job_finished, job_running,
 * job_progress and job_seconds are safe from any thread at any time
 * (atomics only; job_cancel is async-signal-safe).  job_run, job_start,
 * job_wait and job_free belong to the one thread that owns the job.
 *
 * The job is opaque: the modules that use it (basin.h, uncertainty.h,
 * bifurcation.h, hopsweep.h) each own one and hand it out with their
 * X_lifecycle accessor for the calls above. */
struct job;

/* work(job, arg, threads): does the job's work with job_for on `threads`
 * workers (as given to job_run / job_start); returns 0 or -1. */
typedef int (*job_work_fn)(struct job *job, void *arg, int threads);

/* A new job (nothing runs yet).  arg is the work's, not owned.  total >= 0
 * is what job_progress reports as the total. */
struct job *job_new(job_work_fn work, void *arg, uint64_t total);

/* Frees the job; a background run is cancelled and joined first.  NULL is
 * allowed. */
void job_free(struct job *job);

/* Runs the work in the calling thread (threads 0 = one per core), progress
 * to sink (may be NULL); cancel (may be NULL) is an extra flag that stops
 * this run.  Returns the work's result (0 complete, -1 cancelled), or -1
 * at once if a background run is in progress. */
int job_run(struct job *job, int threads, const struct job_sink *sink, atomic_int *cancel);

/* The same on a background thread (the sink, if any, must outlive the run
 * and is called from worker threads).  Returns 0 when started, -1 if the
 * thread could not start or the job is running already. */
int job_start(struct job *job, int threads, const struct job_sink *sink);

/* Joins a background run and returns its result; for a job run in the
 * calling thread, the last result; -1 if never run. */
int job_wait(struct job *job);

/* Asks every run of the job to stop (sticky, see above). */
void job_cancel(struct job *job);
/* 1 once job_cancel was called, or while this run's extra flag is set. */
int job_cancelled(const struct job *job);

/* 1 once a run has returned (complete or cancelled) and no other started. */
int job_finished(const struct job *job);
/* 1 from job_run / job_start until the run returns. */
int job_running(const struct job *job);

/* Units done in the current (or last) run, and the total. */
void job_progress(const struct job *job, uint64_t *done, uint64_t *total);

/* Wall seconds of the current run so far, or of the last run once it
 * finished (> 0); 0 before any run. */
double job_seconds(const struct job *job);

/* For work functions: jobs_parallel_for over [0, count) on `threads`
 * workers with the job's sink, stopped by its cancel flags; the items done
 * count into the job's progress (after each batch of a few items).
 * Returns 0 when all ran, -1 if cancelled. */
int job_for(struct job *job, uint64_t count, int threads, job_item_fn item, void *ctx);

/* The same with the items claimed `chunk` (>= 1) at a time: range(ctx, i0,
 * i1, worker) does items [i0, i1), i0 a multiple of chunk and i1 - i0 =
 * chunk but at the end (for work done many items together, such as a
 * lockstep batch); progress counts items. */
typedef void (*job_range_fn)(void *ctx, uint64_t i0, uint64_t i1, int worker);
int job_for_ranges(struct job *job, uint64_t count, uint64_t chunk, int threads,
                   job_range_fn range, void *ctx);
#endif
