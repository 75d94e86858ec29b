/* internal.h: what the files of src/engine/ share (the public contract is
 * include/engine.h).
 *
 * Threads and locks (redis bio.c style, STYLE.md habit 11):
 *   qlock      (loop.c) the command queue, the barrier counters, the
 *              engine's wake-up flags; the engine thread sleeps on qcond
 *              (paused: no timeout; paced: until the next impact is due),
 *              barrier callers on bcond.
 *   pub.lock   (publish.c) everything published; held only to copy.
 *   w->lock    (worker.c) one per worker: its request and its result.
 * No thread ever holds two of these at once, so there is no lock order to
 * get wrong (a worker drops its lock before it wakes the engine).
 */
#ifndef RATTLE_ENGINE_INTERNAL_H
#define RATTLE_ENGINE_INTERNAL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>

#include "engine.h"

/* Staging capacity: more than one publication interval flat out (about
 * 2e6 impacts/s * 2 ms = 4000); when nearly full it is published early. */
#define STAGE_CAP 16384
#define HIST_CELLS (ENGINE_HIST_W * ENGINE_HIST_H)
/* Largest ENGINE_STEP count (more steps would be a run that ignores pause). */
#define STEP_MAX (UINT64_C(1) << 40)

/* ---------------------------------------------------------- config.c */

/* 1 if the engine would apply cmd (engine_send's -2 test). */
int engine_cmd_ok(const struct engine_cmd *cmd);
/* 1 if [lo, hi) is a usable histogram range. */
int engine_range_ok(double lo, double hi);

/* ----------------------------------------------------------- worker.c */

/* One "newest request wins" worker: a thread computing job.run on the
 * newest request; a request arriving while it runs sets the cancel flag
 * passed to run, and a result whose request is no longer the newest is
 * dropped.  Requests and results are job.req_size / job.res_size bytes,
 * copied in and swapped out. */
struct engine_job {
    size_t req_size, res_size;
    /* Computes res from req; 0 when done, anything else drops the result.
     * res holds what the previous call left (or zeros): run reuses it. */
    int (*run)(void *ctx, const void *req, void *res, atomic_int *cancel);
    void (*clear)(void *res);   /* frees what run left in res (NULL: nothing to free) */
    void (*ready)(void *ctx);   /* a result waits (called without the worker's lock) */
    void *ctx;
    int lowest_priority;        /* run at nice 19 (background work) */
};

struct engine_worker {
    struct engine_job job;
    pthread_t thread;
    int started;
    pthread_mutex_t lock;
    pthread_cond_t cond;
    uint64_t req_id, done_id;   /* newest request, newest one started */
    int quit;
    atomic_int cancel;
    unsigned char *req, *work_req; /* the newest request, the one running */
    unsigned char *res, *work;  /* the result waiting, the running one's */
    uint64_t res_id;
    int res_new;
};

/* Starts the thread (every signal blocked).  Returns 0, or -1 (nothing to
 * stop then). */
int engine_worker_start(struct engine_worker *w, const struct engine_job *job);
/* Makes req the newest request (cancelling a running one); returns its id
 * (>= 1). */
uint64_t engine_worker_request(struct engine_worker *w, const void *req);
/* Cancels the running request without making a new one. */
void engine_worker_cancel(struct engine_worker *w);
/* If a result of request id waits, swaps its bytes with *out (so *out's
 * old content is cleared by the worker) and returns 1; else 0.  A waiting
 * result of another request is dropped. */
int engine_worker_take(struct engine_worker *w, uint64_t id, void *out);
/* Stops and joins the thread, frees the buffers (a never-started worker: no-op). */
void engine_worker_stop(struct engine_worker *w);

/* ---------------------------------------------------------- publish.c */

struct engine_pub {
    pthread_mutex_t lock;
    uint64_t gen;
    struct engine_status status;    /* hop and hop_hist are filled at sync */
    struct hop_tracker hop;         /* the tracker they are computed from */
    struct engine_impact *ring;
    int cap, count;                 /* the newest `count` impacts end at seq */
    uint64_t seq;                   /* impacts ever published into the ring */
    uint64_t clears;
    uint32_t *hist;
    uint64_t hist_gen, hist_total, hist_outside;
    uint32_t hist_max;
    double hist_vmin, hist_vmax;
    struct attr_set *attrs;
    int attr_ready;
    uint64_t attr_gen;
    int wake_rd, wake_wr;
    int wake_pending;               /* a byte is in the pipe, not yet drained */
};

/* engine_sync's bookkeeping in each view. */
struct engine_view_sync {
    uint64_t seq;                   /* the publication's seq at the last sync */
    uint64_t clears;                /* the clears seen */
    struct hop_tracker hop;         /* the published tracker, summarised after unlocking */
};

/* 0, or -1 when the wake pipe cannot be made (then engine_pub_free). */
int engine_pub_init(struct engine_pub *p, int cap, double hist_vmin, double hist_vmax);
void engine_pub_free(struct engine_pub *p);
/* Publishes s (hop summary left to engine_sync, from *hop when
 * s->hop_ready) and k staged impacts with their bins; wakes the UI. */
void engine_pub_publish(struct engine_pub *p, const struct engine_status *s,
                 const struct hop_tracker *hop, const struct engine_impact *stage,
                 const uint32_t *bins, int k);
/* Empties the histogram, with a new range. */
void engine_pub_reset_hist(struct engine_pub *p, double vmin, double vmax);
/* Empties the ring (ENGINE_CLEAR). */
void engine_pub_clear_ring(struct engine_pub *p);
/* The attractors (NULL: not known). */
void engine_pub_attrs(struct engine_pub *p, const struct attr_set *set);

/* ------------------------------------------------------------- step.c */

/* A new epoch (see EPOCHS; ends any ramp); inside a change that began
 * one already, that epoch restarted instead (no impact ran since). */
void engine_traj_epoch(struct engine_traj *t);
/* begin = 1: the commands applied from now on are one change (at most one
 * epoch); begin = 0: the change is over. */
void engine_traj_change(struct engine_traj *t, int begin);
/* Restarts the orbit from t's seed and initial condition, in a new epoch. */
void engine_traj_restart(struct engine_traj *t);
/* The basin grid of the current attractors (borrowed), or NULL. */
void engine_traj_set_grid(struct engine_traj *t, const struct hop_grid *g);
/* Starts or stops a ramp (see SIGMA RAMP; arguments as ENGINE_SET_RAMP).
 * Returns 1 when it started an epoch. */
int engine_traj_ramp(struct engine_traj *t, double rate, double ceiling);
/* A new histogram range (vmin < vmax, both finite). */
void engine_traj_hist_range(struct engine_traj *t, double vmin, double vmax);
/* engine_traj_status without the hop summary and histograms (hop_ready set). */
void engine_status_base(const struct engine_traj *t, struct engine_status *s);
/* Fills s->hop and s->hop_hist from tracker h when s->hop_ready, zeroes
 * them otherwise; s->lyap[0] gives hop.lyapunov_max. */
void engine_status_hops(struct engine_status *s, const struct hop_tracker *h);

/* ------------------------------------------------------------- the engine */

/* A queued command: a public engine_cmd kind, or CMD_HIST_RANGE (kept out
 * of enum engine_cmd_kind so that switches over it stay exhaustive). */
struct qcmd {
    int kind;
    double x[3];
    uint64_t u;
    double *list;                   /* CMD_SCRIPT's alpha_eff (owned by the queue), else NULL */
    int nlist;
    int join;       /* 1: part of the same change as the command before it */
};
#define CMD_HIST_RANGE 1000 /* x[0] = vmin, x[1] = vmax */
#define CMD_SCRIPT 1001     /* start: x = {phase, s, v}, u = periods; list, nlist */

struct engine {
    struct engine_config cfg;       /* checked; fixed after engine_create */
    pthread_t thread;

    /* --- qlock --- */
    pthread_mutex_t qlock;
    pthread_cond_t qcond, bcond;
    struct qcmd q[ENGINE_QUEUE_CAP];
    int qhead, qcount;
    uint64_t barrier_req, barrier_done;
    int quit, held, exited;
    int results;                    /* a worker has a result waiting */

    /* --- the workers (jobs.c) --- */
    struct engine_worker attr_worker, grid_worker;
    atomic_int grid_pause;          /* mirrors `paused`: the fill waits while set */
    atomic_ullong grid_done, grid_total;

    /* --- published (publish.c) --- */
    struct engine_pub pub;

    /* --- engine thread only --- */
    struct engine_traj t;
    struct attr_set *attrs;         /* the attractors in use (valid if attr_ok) */
    int attr_ok;
    uint64_t attr_want;             /* id of the request for the current parameters */
    struct hop_grid grid;           /* valid if grid_ok */
    int grid_ok;
    uint64_t grid_want;             /* id of the request for the current attractors */
    uint64_t total;
    int paused;
    uint64_t steps_pending;
    double speed;
    double pace_t0;                 /* pacing: impacts counted from this time */
    uint64_t pace_done;
    double ips, ips_t0;
    uint64_t ips_n0;
    double last_pub;
    struct engine_impact *stage;
    uint32_t *stage_bin;
    int nstage;
    int dirty;                      /* something to publish besides the staging */
};

/* jobs.c: the two background jobs of the engine. */
int engine_jobs_start(struct engine *e);   /* 0 or -1 */
void engine_jobs_stop(struct engine *e);
void engine_request_attrs(struct engine *e);  /* the parameters changed */
void engine_collect(struct engine *e); /* takes what the workers finished */

/* loop.c */
void engine_publish(struct engine *e);

#endif
