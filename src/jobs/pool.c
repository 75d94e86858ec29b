/* pool.c: a small parallel-for over pthreads; contract in include/jobs.h. */
#include "jobs.h"

#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <stdio.h>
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

struct pool {
    uint64_t count;
    job_item_fn item;
    void *ctx;
    const struct job_sink *sink;
    atomic_int *cancel;
    atomic_uint_fast64_t next;
    atomic_uint_fast64_t done;
    pthread_mutex_t report_lock;
    double last_report;
};

struct worker_arg {
    struct pool *pool;
    int id;
};

static void maybe_report(struct pool *P, int final)
{
    if (!P->sink || !P->sink->report)
        return;
    pthread_mutex_lock(&P->report_lock);
    double t = jobs_now();
    if (final || t - P->last_report >= REPORT_EVERY) {
        P->last_report = t;
        P->sink->report(P->sink->ctx, (uint64_t)atomic_load(&P->done), P->count);
    }
    pthread_mutex_unlock(&P->report_lock);
}

static void *worker_main(void *arg)
{
    struct worker_arg *w = arg;
    struct pool *P = w->pool;
    for (;;) {
        if (P->cancel && atomic_load(P->cancel))
            break;
        uint64_t i0 = atomic_fetch_add(&P->next, BATCH);
        if (i0 >= P->count)
            break;
        uint64_t i1 = i0 + BATCH < P->count ? i0 + BATCH : P->count;
        for (uint64_t i = i0; i < i1; i++)
            P->item(P->ctx, i, w->id);
        atomic_fetch_add(&P->done, i1 - i0);
        maybe_report(P, 0);
    }
    return 0;
}

int jobs_parallel_for(uint64_t count, int threads, job_item_fn item, void *ctx,
                      const struct job_sink *sink, atomic_int *cancel)
{
    if (threads <= 0)
        threads = jobs_default_threads();
    if ((uint64_t)threads > count)
        threads = count ? (int)count : 1;
    struct pool P = {.count = count, .item = item, .ctx = ctx, .sink = sink, .cancel = cancel};
    atomic_init(&P.next, 0);
    atomic_init(&P.done, 0);
    pthread_mutex_init(&P.report_lock, 0);
    P.last_report = jobs_now();
    pthread_t *tid = xcalloc((size_t)threads, sizeof *tid);
    struct worker_arg *args = xcalloc((size_t)threads, sizeof *args);
    /* workers inherit a full signal mask: only the caller's thread handles
     * signals (the explorer's terminal restore, Ctrl-C in the CLI) */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    int started = 0;
    for (int t = 1; t < threads; t++) {
        args[t].pool = &P;
        args[t].id = t;
        if (pthread_create(&tid[t], 0, worker_main, &args[t]) != 0)
            break;
        started = t;
    }
    pthread_sigmask(SIG_SETMASK, &old, 0);
    /* the calling thread is worker 0 */
    args[0].pool = &P;
    args[0].id = 0;
    worker_main(&args[0]);
    for (int t = 1; t <= started; t++)
        pthread_join(tid[t], 0);
    maybe_report(&P, 1);
    pthread_mutex_destroy(&P.report_lock);
    free(tid);
    free(args);
    int all_done = atomic_load(&P.done) == count;
    return all_done ? 0 : -1;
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
