/* Tests of the job lifecycle (struct job, include/jobs.h) on synthetic
 * work, checked against values computed directly:
 *   - a run's results (a hash of each index, written by index) equal the
 *     serial computation on 1, 2, 3 and 7 threads; progress ends at the
 *     total, the sink's last report says so, the run is timed;
 *   - cancel is sticky (job_cancel), an extra flag stops one run only;
 *   - a background run: a second start is refused while it runs (the work
 *     waits on a gate the test opens, so this does not depend on timing),
 *     job_wait returns its result, job_free cancels and joins a running
 *     one. */
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#include "jobs.h"
#include "testlib.h"

enum { N_ITEMS = 1000 };

static uint64_t hash(uint64_t x)
{
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    return x;
}

struct work {
    struct job *job;
    uint64_t out[N_ITEMS];
    atomic_int gate;          /* 0: items wait (background tests) */
    int gated;
};

static void item(void *ctx, uint64_t i, int worker)
{
    (void)worker;
    struct work *w = ctx;
    while (w->gated && !atomic_load(&w->gate) && !job_cancelled(w->job))
        nanosleep(&(struct timespec){0, 200000}, 0);
    w->out[i] = hash(i);
}

static int work_fn(struct job *job, void *arg, int threads)
{
    return job_for(job, N_ITEMS, threads, item, arg);
}

struct report_log {
    uint64_t last_done, total;
    int calls;
};

static void log_report(void *ctx, uint64_t done, uint64_t total)
{
    struct report_log *l = ctx; /* the pool serialises reports */
    l->last_done = done;
    l->total = total;
    l->calls++;
}

static struct work *work_new(int gated)
{
    struct work *w = calloc(1, sizeof *w);
    atomic_init(&w->gate, 0);
    w->gated = gated;
    w->job = job_new(work_fn, w, N_ITEMS);
    return w;
}

static void work_free(struct work *w)
{
    job_free(w->job);
    free(w);
}

TEST_THREADS(job_lifecycle_run_results_and_progress)
{
    static const int threads[] = {1, 2, 3, 7};
    for (size_t t = 0; t < sizeof threads / sizeof threads[0]; t++) {
        struct work *w = work_new(0);
        CHECK(!job_finished(w->job) && !job_running(w->job));
        CHECK_INT(job_wait(w->job), -1); /* never run */
        CHECK(job_seconds(w->job) == 0);
        struct report_log log = {0};
        struct job_sink sink = {log_report, &log};
        CHECK_INT(job_run(w->job, threads[t], &sink, 0), 0);
        int bad = 0;
        for (uint64_t i = 0; i < N_ITEMS; i++)
            bad += w->out[i] != hash(i);
        CHECK_INT(bad, 0);
        uint64_t done, total;
        job_progress(w->job, &done, &total);
        CHECK_INT(done, N_ITEMS);
        CHECK_INT(total, N_ITEMS);
        CHECK(log.calls >= 1);
        CHECK_INT(log.last_done, N_ITEMS);
        CHECK_INT(log.total, N_ITEMS);
        CHECK(job_finished(w->job) && !job_running(w->job));
        CHECK(job_seconds(w->job) > 0);
        CHECK_INT(job_wait(w->job), 0);
        /* a second run starts progress from 0 again and ends complete */
        CHECK_INT(job_run(w->job, threads[t], 0, 0), 0);
        job_progress(w->job, &done, &total);
        CHECK_INT(done, N_ITEMS);
        work_free(w);
    }
}

TEST_THREADS(job_lifecycle_cancel_sticky_and_extra_flag)
{
    struct work *w = work_new(0);
    atomic_int extra;
    atomic_init(&extra, 1);
    CHECK_INT(job_run(w->job, 2, 0, &extra), -1);  /* the extra flag stops this run */
    uint64_t done;
    job_progress(w->job, &done, 0);
    CHECK_INT(done, 0);
    CHECK(job_finished(w->job));
    CHECK(!job_cancelled(w->job));                /* only while that run lasted */
    atomic_store(&extra, 0);
    CHECK_INT(job_run(w->job, 2, 0, &extra), 0);  /* cleared: the next run completes */
    job_cancel(w->job);
    CHECK(job_cancelled(w->job));
    CHECK_INT(job_run(w->job, 2, 0, 0), -1);      /* sticky */
    CHECK_INT(job_run(w->job, 1, 0, 0), -1);
    job_progress(w->job, &done, 0);
    CHECK_INT(done, 0);
    work_free(w);
}

TEST_THREADS(job_lifecycle_background)
{
    struct work *w = work_new(1);
    CHECK_INT(job_start(w->job, 2, 0), 0);
    CHECK(job_running(w->job));
    CHECK_INT(job_start(w->job, 2, 0), -1);       /* one run at a time: the gate is shut */
    CHECK_INT(job_run(w->job, 2, 0, 0), -1);
    CHECK(!job_finished(w->job));
    atomic_store(&w->gate, 1);
    CHECK_INT(job_wait(w->job), 0);
    CHECK(job_finished(w->job) && !job_running(w->job));
    int bad = 0;
    for (uint64_t i = 0; i < N_ITEMS; i++)
        bad += w->out[i] != hash(i);
    CHECK_INT(bad, 0);
    /* started again after a finished background run (joined on the way) */
    CHECK_INT(job_start(w->job, 3, 0), 0);
    CHECK_INT(job_wait(w->job), 0);
    work_free(w);
    /* freeing a running job cancels it and joins it (the gate stays shut:
     * only the cancel lets the items end) */
    w = work_new(1);
    CHECK_INT(job_start(w->job, 2, 0), 0);
    work_free(w);
    /* cancel in flight: the run returns -1 with some items not done */
    w = work_new(1);
    CHECK_INT(job_start(w->job, 2, 0), 0);
    job_cancel(w->job);
    CHECK_INT(job_wait(w->job), -1);
    uint64_t done;
    job_progress(w->job, &done, 0);
    CHECK(done < N_ITEMS);
    work_free(w);
}
