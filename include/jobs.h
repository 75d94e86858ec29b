/* jobs: the worker pool behind long batch work (basin grids, bifurcation
 * sweeps, uncertainty exponents, sigma sweeps), shared by the CLI and TUI.
 *
 * jobs_parallel_for runs item(ctx, i, worker) for every i in [0, count) on
 * `threads` worker threads (0 = one per online core), handing out indices in
 * increasing order in small batches, so the caller can order its items
 * coarse-first.  Results must be written by the item into caller storage
 * indexed by i: then they do not depend on the thread count.  worker is the
 * worker's number in [0, threads) (for per-worker scratch).
 *
 * Progress: after each batch, the sink's report(ctx, done, total) is called
 * from a worker thread (serialised by the pool: never two at once), at most
 * every ~50 ms and once at the end.  Cancel: when *cancel (if non-NULL)
 * becomes nonzero, no new item starts and the call returns -1 once running
 * items finish.  Workers block all signals (the UI thread handles them).
 * Returns 0 when all items ran.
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

int jobs_parallel_for(uint64_t count, int threads, job_item_fn item, void *ctx,
                      const struct job_sink *sink, atomic_int *cancel);

/* Starts a background thread (pthread_create) with every signal blocked in
 * it, as the workers are: only the caller's thread handles signals.
 * Returns pthread_create's result (0 on success). */
int jobs_spawn_quiet(pthread_t *thread, void *(*fn)(void *), void *arg);

/* Monotonic clock in seconds, for progress estimates and timings. */
double jobs_now(void);

#endif
