/* pool.c: a small parallel-for over pthreads and the job lifecycle;
 * contract in include/jobs.h. */
#include "jobs.h"

#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "xalloc.h"

/* Indices handed out per grab: small enough to balance load and keep the
 * coarse-first order, large enough that the atomic is not contended. */
#define BATCH 4
#define REPORT_EVERY 0.05

double jobs_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int jobs_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)(n > 256 ? 256 : n);
}

/* One parallel-for: the items, where progress is counted (done) and
 * reported, and up to two cancel flags (a job's own and a run's extra). */
struct pool {
    uint64_t count;
    job_item_fn item;
    job_range_fn range;          /* instead of item: `chunk` items per call */
    uint64_t chunk;              /* items claimed at a time (BATCH for item) */
    void *ctx;
    const struct job_sink *sink;
    atomic_int *cancel[2];
    atomic_uint_fast64_t next;
    atomic_uint_fast64_t *done;  /* items done (the pool's own or a job's) */
    uint64_t report_total;
    pthread_mutex_t report_lock;
    double last_report;
};

struct worker_arg {
    struct pool *pool;
    int id;
};

static int pool_cancelled(const struct pool *P)
{
    return (P->cancel[0] && atomic_load(P->cancel[0])) ||
           (P->cancel[1] && atomic_load(P->cancel[1]));
}

static void maybe_report(struct pool *P, int final)
{
    if (!P->sink || !P->sink->report)
        return;
    pthread_mutex_lock(&P->report_lock);
    double t = jobs_now();
    if (final || t - P->last_report >= REPORT_EVERY) {
        P->last_report = t;
        P->sink->report(P->sink->ctx, (uint64_t)atomic_load(P->done), P->report_total);
    }
    pthread_mutex_unlock(&P->report_lock);
}

static void *worker_main(void *arg)
{
    struct worker_arg *w = arg;
    struct pool *P = w->pool;
    for (;;) {
        if (pool_cancelled(P))
            break;
        uint64_t step = P->range ? P->chunk : BATCH;
        uint64_t i0 = atomic_fetch_add(&P->next, step);
        if (i0 >= P->count)
            break;
        uint64_t i1 = i0 + step < P->count ? i0 + step : P->count;
        if (P->range)
            P->range(P->ctx, i0, i1, w->id);
        else
            for (uint64_t i = i0; i < i1; i++)
                P->item(P->ctx, i, w->id);
        atomic_fetch_add(P->done, i1 - i0);
        maybe_report(P, 0);
    }
    return 0;
}

/* Runs the pool P (count, item, ctx, sink, cancel, done set by the
 * caller) on `threads` workers; returns the items done. */
static uint64_t pool_run(struct pool *P, int threads)
{
    uint64_t count = P->count;
    if (threads <= 0)
        threads = jobs_default_threads();
    if ((uint64_t)threads > count)
        threads = count ? (int)count : 1;
    uint64_t done0 = (uint64_t)atomic_load(P->done);
    atomic_init(&P->next, 0);
    pthread_mutex_init(&P->report_lock, 0);
    P->last_report = jobs_now();
    pthread_t *tid = xcalloc((size_t)threads, sizeof *tid);
    struct worker_arg *args = xcalloc((size_t)threads, sizeof *args);
    /* workers inherit a full signal mask: only the caller's thread handles
     * signals (the explorer's terminal restore, Ctrl-C in the CLI) */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    int started = 0;
    for (int t = 1; t < threads; t++) {
        args[t].pool = P;
        args[t].id = t;
        if (pthread_create(&tid[t], 0, worker_main, &args[t]) != 0)
            break;
        started = t;
    }
    pthread_sigmask(SIG_SETMASK, &old, 0);
    /* the calling thread is worker 0 */
    args[0].pool = P;
    args[0].id = 0;
    worker_main(&args[0]);
    for (int t = 1; t <= started; t++)
        pthread_join(tid[t], 0);
    maybe_report(P, 1);
    pthread_mutex_destroy(&P->report_lock);
    free(tid);
    free(args);
    return (uint64_t)atomic_load(P->done) - done0;
}

int jobs_parallel_for(uint64_t count, int threads, job_item_fn item, void *ctx,
                      const struct job_sink *sink, atomic_int *cancel)
{
    atomic_uint_fast64_t done;
    atomic_init(&done, 0);
    struct pool P = {.count = count, .item = item, .ctx = ctx, .sink = sink,
                     .cancel = {cancel, 0}, .done = &done, .report_total = count};
    return pool_run(&P, threads) == count ? 0 : -1;
}

int jobs_spawn_quiet(pthread_t *thread, void *(*fn)(void *), void *arg)
{
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    int rc = pthread_create(thread, 0, fn, arg);
    pthread_sigmask(SIG_SETMASK, &old, 0);
    return rc;
}

/* ---- the job lifecycle ------------------------------------------------- */

enum { JOB_NEW, JOB_RUNNING, JOB_FINISHED };

struct job {
    job_work_fn work;
    void *arg;
    uint64_t total;
    atomic_int state;               /* JOB_NEW / _RUNNING / _FINISHED */
    atomic_int cancel;              /* sticky: job_cancel */
    _Atomic(atomic_int *) extra;    /* this run's extra flag (job_run), or NULL */
    atomic_uint_fast64_t done;
    _Atomic double t_start, t_end;  /* 0 until started / finished */
    const struct job_sink *sink;    /* of the current run */
    int threads;
    int result;                     /* of the last run; -1 before any */
    pthread_t thread;
    int has_thread;                 /* a background run to join */
};

struct job *job_new(job_work_fn work, void *arg, uint64_t total)
{
    struct job *J = xcalloc(1, sizeof *J);
    J->work = work;
    J->arg = arg;
    J->total = total;
    J->result = -1;
    atomic_init(&J->state, JOB_NEW);
    atomic_init(&J->cancel, 0);
    atomic_init(&J->done, 0);
    atomic_init(&J->t_start, 0.0);
    atomic_init(&J->t_end, 0.0);
    atomic_init(&J->extra, (atomic_int *)0);
    return J;
}

/* The start of a run: progress from 0, the clock, the state. */
static void run_begin(struct job *J, int threads, const struct job_sink *sink, atomic_int *extra)
{
    J->threads = threads;
    J->sink = sink;
    atomic_store(&J->extra, extra);
    atomic_store(&J->done, 0);
    atomic_store(&J->t_end, 0.0);
    atomic_store(&J->t_start, jobs_now());
    atomic_store(&J->state, JOB_RUNNING);
}

/* The run itself, in whichever thread runs it. */
static int run_body(struct job *J)
{
    int rc = J->work(J, J->arg, J->threads);
    double t = jobs_now() - atomic_load(&J->t_start);
    atomic_store(&J->t_end, t > 0 ? t : 1e-300);
    J->result = rc;
    atomic_store(&J->extra, (atomic_int *)0);
    atomic_store(&J->state, JOB_FINISHED);
    return rc;
}

int job_run(struct job *J, int threads, const struct job_sink *sink, atomic_int *cancel)
{
    if (atomic_load(&J->state) == JOB_RUNNING)
        return -1;
    run_begin(J, threads, sink, cancel);
    return run_body(J);
}

static void *job_thread(void *arg)
{
    run_body(arg);
    return 0;
}

int job_start(struct job *J, int threads, const struct job_sink *sink)
{
    if (atomic_load(&J->state) == JOB_RUNNING)
        return -1;
    if (J->has_thread) { /* a finished background run not joined yet */
        pthread_join(J->thread, 0);
        J->has_thread = 0;
    }
    run_begin(J, threads, sink, 0);
    /* the launcher thread (worker 0 of the pool) takes no signals */
    if (jobs_spawn_quiet(&J->thread, job_thread, J) != 0) {
        atomic_store(&J->state, JOB_NEW);
        atomic_store(&J->t_start, 0.0);
        return -1;
    }
    J->has_thread = 1;
    return 0;
}

int job_wait(struct job *J)
{
    if (J->has_thread) {
        pthread_join(J->thread, 0);
        J->has_thread = 0;
    }
    return J->result;
}

void job_cancel(struct job *J) { atomic_store(&J->cancel, 1); }

int job_cancelled(const struct job *J)
{
    struct job *m = (struct job *)(uintptr_t)J; /* atomics need non-const */
    atomic_int *extra = atomic_load(&m->extra);
    return atomic_load(&m->cancel) || (extra && atomic_load(extra));
}

int job_finished(const struct job *J)
{
    struct job *m = (struct job *)(uintptr_t)J;
    return atomic_load(&m->state) == JOB_FINISHED;
}

int job_running(const struct job *J)
{
    struct job *m = (struct job *)(uintptr_t)J;
    return atomic_load(&m->state) == JOB_RUNNING;
}

void job_progress(const struct job *J, uint64_t *done, uint64_t *total)
{
    struct job *m = (struct job *)(uintptr_t)J;
    if (done)
        *done = (uint64_t)atomic_load(&m->done);
    if (total)
        *total = J->total;
}

double job_seconds(const struct job *J)
{
    struct job *m = (struct job *)(uintptr_t)J;
    double t = atomic_load(&m->t_end);
    if (t > 0)
        return t;
    double t0 = atomic_load(&m->t_start);
    return t0 > 0 ? jobs_now() - t0 : 0;
}

int job_for(struct job *J, uint64_t count, int threads, job_item_fn item, void *ctx)
{
    struct pool P = {.count = count, .item = item, .ctx = ctx, .sink = J->sink,
                     .cancel = {&J->cancel, atomic_load(&J->extra)}, .done = &J->done,
                     .report_total = J->total};
    return pool_run(&P, threads) == count ? 0 : -1;
}

int job_for_ranges(struct job *J, uint64_t count, uint64_t chunk, int threads,
                   job_range_fn range, void *ctx)
{
    if (chunk < 1)
        chunk = 1;
    uint64_t pieces = (count + chunk - 1) / chunk;
    if (threads <= 0)
        threads = jobs_default_threads();
    if ((uint64_t)threads > pieces) /* no worker without a range */
        threads = pieces ? (int)pieces : 1;
    struct pool P = {.count = count, .range = range, .chunk = chunk, .ctx = ctx,
                     .sink = J->sink, .cancel = {&J->cancel, atomic_load(&J->extra)},
                     .done = &J->done, .report_total = J->total};
    return pool_run(&P, threads) == count ? 0 : -1;
}

void job_free(struct job *J)
{
    if (!J)
        return;
    if (J->has_thread) {
        job_cancel(J);
        job_wait(J);
    }
    free(J);
}
