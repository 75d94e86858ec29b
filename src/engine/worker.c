/* worker.c: the engine's "newest request wins" worker (internal.h): one
 * thread, one request slot, one result slot.  The engine finds its
 * attractors and fills its basin grid with it (jobs.c). */
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "internal.h"
#include "jobs.h"
#include "xalloc.h"

static void swap_bytes(unsigned char **a, unsigned char **b)
{
    unsigned char *t = *a;
    *a = *b;
    *b = t;
}

static void clear(const struct engine_worker *w, void *res)
{
    if (w->job.clear)
        w->job.clear(res);
}

static void *worker_main(void *arg)
{
    struct engine_worker *w = arg;
    if (w->job.lowest_priority) /* per thread on Linux, inherited by its pool */
        setpriority(PRIO_PROCESS, (id_t)syscall(SYS_gettid), 19);
    pthread_mutex_lock(&w->lock);
    for (;;) {
        while (!w->quit && w->req_id == w->done_id)
            pthread_cond_wait(&w->cond, &w->lock);
        if (w->quit)
            break;
        uint64_t id = w->req_id;
        memcpy(w->work_req, w->req, w->job.req_size);
        atomic_store(&w->cancel, 0);
        w->done_id = id;
        pthread_mutex_unlock(&w->lock);
        int rc = w->job.run(w->job.ctx, w->work_req, w->work, &w->cancel);
        pthread_mutex_lock(&w->lock);
        if (rc != 0 || id != w->req_id) {
            clear(w, w->work); /* failed, cancelled or stale */
            continue;
        }
        if (w->res_new)
            clear(w, w->res); /* never taken */
        swap_bytes(&w->res, &w->work);
        w->res_id = id;
        w->res_new = 1;
        pthread_mutex_unlock(&w->lock);
        w->job.ready(w->job.ctx);
        pthread_mutex_lock(&w->lock);
    }
    pthread_mutex_unlock(&w->lock);
    return 0;
}

int engine_worker_start(struct engine_worker *w, const struct engine_job *job)
{
    memset(w, 0, sizeof *w);
    w->job = *job;
    pthread_mutex_init(&w->lock, 0);
    pthread_cond_init(&w->cond, 0);
    atomic_init(&w->cancel, 0);
    w->req = xcalloc(1, job->req_size);
    w->work_req = xcalloc(1, job->req_size);
    w->res = xcalloc(1, job->res_size);
    w->work = xcalloc(1, job->res_size);
    w->started = jobs_spawn_quiet(&w->thread, worker_main, w) == 0;
    if (!w->started) {
        engine_worker_stop(w);
        return -1;
    }
    return 0;
}

uint64_t engine_worker_request(struct engine_worker *w, const void *req)
{
    pthread_mutex_lock(&w->lock);
    memcpy(w->req, req, w->job.req_size);
    uint64_t id = ++w->req_id;
    atomic_store(&w->cancel, 1);
    pthread_cond_signal(&w->cond);
    pthread_mutex_unlock(&w->lock);
    return id;
}

void engine_worker_cancel(struct engine_worker *w)
{
    pthread_mutex_lock(&w->lock);
    atomic_store(&w->cancel, 1);
    pthread_mutex_unlock(&w->lock);
}

int engine_worker_take(struct engine_worker *w, uint64_t id, void *out)
{
    int got = 0;
    pthread_mutex_lock(&w->lock);
    if (w->res_new) {
        w->res_new = 0;
        if (w->res_id == id) {
            unsigned char tmp[256];
            size_t n = w->job.res_size;
            unsigned char *o = out;
            for (size_t i = 0; i < n; i += sizeof tmp) { /* swap in pieces */
                size_t k = n - i < sizeof tmp ? n - i : sizeof tmp;
                memcpy(tmp, o + i, k);
                memcpy(o + i, w->res + i, k);
                memcpy(w->res + i, tmp, k);
            }
            got = 1;
        }
        clear(w, w->res); /* the engine's old result, or a stale one */
    }
    pthread_mutex_unlock(&w->lock);
    return got;
}

void engine_worker_stop(struct engine_worker *w)
{
    if (!w->req)
        return; /* never started */
    if (w->started) {
        pthread_mutex_lock(&w->lock);
        w->quit = 1;
        atomic_store(&w->cancel, 1);
        pthread_cond_signal(&w->cond);
        pthread_mutex_unlock(&w->lock);
        pthread_join(w->thread, 0);
        w->started = 0;
    }
    clear(w, w->res);
    clear(w, w->work);
    free(w->req);
    free(w->work_req);
    free(w->res);
    free(w->work);
    pthread_mutex_destroy(&w->lock);
    pthread_cond_destroy(&w->cond);
    memset(w, 0, sizeof *w);
}
