/* engine.c: the live trajectory on its own thread; contract in
 * include/engine.h.
 *
 * Threads and locks (redis bio.c style, STYLE.md habit 11):
 *   qlock  the command queue, the barrier counters and the engine's wake-up
 *          flags; the engine thread sleeps on qcond (paused: no timeout;
 *          paced: until the next impact is due), barrier callers on bcond.
 *   plock  everything published: status, the shared ring, the histogram,
 *          the attractor set, the generation.  Held only to copy.
 *   alock  the attractor worker's request and result; it sleeps on acond.
 *   glock  the basin-grid worker's request and result; it sleeps on gcond
 *          (addition of issue 5; the fill progress is in atomics).
 * No thread ever holds two of these locks at once, so there is no lock
 * order to get wrong (the attractor worker drops alock before it takes
 * qlock to wake the engine).
 *
 * Hot path: orbit_advance, then the impact is written into the private
 * staging buffer (label by proximity, histogram bin index precomputed);
 * publish() moves the staging buffer into the shared ring under plock at
 * most every ENGINE_PUBLISH_INTERVAL, or sooner when the engine is about
 * to sleep, after commands and after a step.  Paused, the thread sleeps in
 * pthread_cond_wait; paced, in pthread_cond_timedwait (CLOCK_MONOTONIC)
 * until the next impact is due, so a command still wakes it at once.
 */
#include "engine.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hop.h"
#include "hopsweep.h"
#include "lyap.h"
#include "orbit.h"
#include "xalloc.h"

#define DEFAULT_RING (1 << 16)
/* Staging capacity: more than one publication interval flat out (about
 * 2e6 impacts/s * 2 ms = 4000); when full it is published early. */
#define STAGE_CAP 16384
/* The measured impacts/s is recomputed over windows at least this long. */
#define IPS_WINDOW 0.5
/* A paced engine that falls more than this far behind (seconds of impacts)
 * forgets the backlog instead of racing to catch up. */
#define PACE_MAX_LAG 0.25
/* A paced engine sleeps at least this long (s), so that at high paced
 * speeds it runs chunks rather than waking for every impact. */
#define PACE_MIN_SLEEP 0.001
/* Histogram bin of an impact outside the v range. */
#define BIN_OUTSIDE UINT32_MAX
#define HIST_CELLS (ENGINE_HIST_W * ENGINE_HIST_H)

/* A queued command: a public engine_cmd's kind, or one of the private
 * kinds below (kept out of enum engine_cmd_kind, see engine.h). */
struct qcmd {
    int kind;
    double x[3];
    uint64_t u;
};
#define CMD_HIST_RANGE 1000 /* x[0] = vmin, x[1] = vmax */

/* The status part of what is published (copied into engine_view). */
struct status {
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
    int paused;
    double speed;
    uint32_t epoch;
    uint64_t n, total, stick_count;
    double ips;
    double lyap[2];
    double identity;
    int status;
    int current_label;
    double label_tol;
    int hop_ready;
    struct hop_stats hop;
    int ramp_active;
    double ramp_rate, ramp_ceiling, ramp_sigma0;
    uint32_t ramp_epoch;
    uint64_t ramp_starts;
    int basin_state;
    uint64_t basin_done, basin_total;
    int basin_grid;
    uint64_t hop_hist[HOP_MAX_ATTR][HOP_HIST_BINS];
};

struct engine {
    struct engine_config cfg;       /* the current settings (engine thread) */
    pthread_t thread, attr_thread;
    int attr_started;
    int wake_rd, wake_wr;

    /* --- qlock --- */
    pthread_mutex_t qlock;
    pthread_cond_t qcond, bcond;
    struct qcmd q[ENGINE_QUEUE_CAP];
    int qhead, qcount;
    uint64_t barrier_req, barrier_done;
    int quit, held, exited;
    int attr_pending;               /* the worker has a result */

    /* --- alock --- */
    pthread_mutex_t alock;
    pthread_cond_t acond;
    struct model_params areq_p;
    uint64_t areq_id, adone_id;
    int aquit;
    struct attr_set *ares;          /* the newest result (heap: ~40 KB) */
    uint64_t ares_id;
    int ares_ok, ares_new;
    struct attr_set *awork;         /* the worker's scratch */

    /* --- glock: the basin-grid worker (addition of issue 5) --- */
    pthread_t grid_thread;
    int grid_started;
    pthread_mutex_t glock;
    pthread_cond_t gcond;
    struct attr_set *greq;          /* the attractors of the newest request */
    uint64_t greq_id, gdone_id;
    int gquit;
    struct hop_grid gres;           /* a finished grid, handed to the engine */
    uint64_t gres_id;
    int gres_new;
    atomic_int gcancel;             /* cancels the running fill */
    atomic_int gpause;              /* mirrors `paused`: the fill waits while set */
    atomic_ullong gprog_done, gprog_total;
    int grid_pending;               /* (qlock) the worker has a result */

    /* --- plock: published --- */
    pthread_mutex_t plock;
    uint64_t gen;
    struct status ps;
    struct engine_impact *pring;
    int pcap, pcount;               /* the newest pcount impacts end at pseq */
    uint64_t pseq;                  /* impacts ever published into pring */
    uint64_t pclears;
    uint32_t *phist;
    uint64_t phist_gen, phist_total, phist_outside;
    uint32_t phist_max;
    double phist_vmin, phist_vmax;
    struct attr_set *pattrs;
    int pattr_ready;
    uint64_t pattr_gen;
    int wake_pending;               /* a byte is in the pipe, not yet drained */

    /* --- engine thread only --- */
    struct orbit o;
    int alive;                      /* orbit still running (status OK / STUCK) */
    uint32_t epoch;
    uint64_t epoch_start;           /* o.n at the epoch's start */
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
    struct attr_set *attrs;         /* the attractors in use (valid if attr_ok) */
    int attr_ok;
    uint64_t attr_want;             /* id of the request for the current params */
    int last_label;
    double tol;                     /* label tolerance in use (see label_tol) */
    struct hop_tracker hop;         /* this epoch's, while attr_ok */
    /* basin grid and ramp (engine thread only; additions of issue 5) */
    struct hop_grid grid;           /* valid when grid_ok */
    int grid_ok;
    uint64_t grid_want;             /* id of the request for the current attractors */
    int ramp_on;
    double ramp_rate, ramp_ceiling, ramp_sigma0;
    uint64_t ramp_n0;               /* o.n at the ramp's start */
    uint32_t ramp_epoch;
    uint64_t ramp_starts;
    double hist_vmin, hist_vmax, hist_scale;
};

/* ------------------------------------------------------------------ time */

static double now_mono(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static struct timespec abs_time(double t)
{
    struct timespec ts;
    double s = floor(t);
    ts.tv_sec = (time_t)s;
    ts.tv_nsec = (long)((t - s) * 1e9);
    if (ts.tv_nsec >= 1000000000L) {
        ts.tv_sec++;
        ts.tv_nsec -= 1000000000L;
    }
    return ts;
}

/* ---------------------------------------------------------------- config */

void engine_default_config(struct engine_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->p = model_paper_params();
    cfg->sigma = 0;
    cfg->seed = 1;
    cfg->s0 = -0.5;
    cfg->v0 = 0.5;
    cfg->tau0 = 1.0;
    cfg->speed = ENGINE_SPEED_MAX;
    cfg->paused = 0;
    cfg->ring_capacity = DEFAULT_RING;
    cfg->find_attractors = 1;
    cfg->label_tol = ENGINE_LABEL_TOL;
    cfg->hop_confirm = HOP_DEFAULT_CONFIRM;
    cfg->hist_vmin = ENGINE_HIST_VMIN;
    cfg->hist_vmax = ENGINE_HIST_VMAX;
    cfg->attr_samples = ENGINE_ATTR_SAMPLES;
    cfg->attr_max_impacts = ENGINE_ATTR_MAX_IMPACTS;
}

static int ic_ok(double s0, double v0, double tau0)
{
    return isfinite(s0) && isfinite(v0) && isfinite(tau0) && s0 >= -1 && s0 <= 0;
}

static int speed_ok(double x) { return isfinite(x) && x >= 0; }

static int range_ok(double lo, double hi) { return isfinite(lo) && isfinite(hi) && lo < hi; }

/* ------------------------------------------------------------ publishing */

static void wake_ui(struct engine *e)
{
    char b = 1;
    ssize_t w;
    do
        w = write(e->wake_wr, &b, 1);
    while (w < 0 && errno == EINTR);
    /* EAGAIN: the pipe is full, the UI is woken anyway */
}

static void fill_status(struct engine *e, struct status *s)
{
    s->p = e->o.p;
    s->sigma = e->o.sigma;
    s->seed = e->cfg.seed;
    s->s0 = e->cfg.s0;
    s->v0 = e->cfg.v0;
    s->tau0 = e->cfg.tau0;
    s->paused = e->paused;
    s->speed = e->speed;
    s->epoch = e->epoch;
    s->n = e->o.n - e->epoch_start;
    s->total = e->total;
    s->stick_count = e->o.stick_count;
    s->ips = e->paused || !e->alive ? 0 : e->ips;
    lyap_exponents(&e->o.lyap, s->lyap);
    double md = lyap_mean_delta(&e->o.lyap);
    s->identity = isfinite(md) ? 2 * log(e->o.p.r) - e->o.p.beta * md : (double)NAN;
    s->status = (int)e->o.status;
    s->current_label = e->last_label;
    s->label_tol = e->tol;
    s->hop_ready = e->attr_ok;
    if (e->attr_ok)
        hop_summary(&e->hop, &e->o.lyap, &s->hop);
    else
        memset(&s->hop, 0, sizeof s->hop);
    for (int k = 0; k < HOP_MAX_ATTR; k++)
        if (e->attr_ok && k < e->hop.nattr)
            memcpy(s->hop_hist[k], e->hop.a[k].hist, sizeof s->hop_hist[k]);
        else
            memset(s->hop_hist[k], 0, sizeof s->hop_hist[k]);
    s->ramp_active = e->ramp_on;
    s->ramp_rate = e->ramp_rate;
    s->ramp_ceiling = e->ramp_ceiling;
    s->ramp_sigma0 = e->ramp_sigma0;
    s->ramp_epoch = e->ramp_epoch;
    s->ramp_starts = e->ramp_starts;
    s->basin_grid = e->cfg.basin_grid > 0 ? e->cfg.basin_grid : 0;
    s->basin_done = atomic_load(&e->gprog_done);
    s->basin_total = atomic_load(&e->gprog_total);
    s->basin_state = e->grid_ok ? 2 : (e->cfg.basin_grid > 0 && e->attr_ok && !e->cfg.hop_off) ? 1 : 0;
    if (s->basin_state == 2)
        s->basin_done = s->basin_total = hop_grid_cells(&e->grid);
}

/* Moves the staging buffer into the shared ring and histogram and
 * publishes the status; wakes the UI. */
static void publish(struct engine *e)
{
    struct status s;
    fill_status(e, &s);
    int k = e->nstage;
    int first = k > e->pcap ? k - e->pcap : 0;
    pthread_mutex_lock(&e->plock);
    /* ring: only the newest pcap of the staged impacts can survive */
    int slot = (int)((e->pseq + (uint64_t)first) % (uint64_t)e->pcap);
    for (int i = first; i < k; i++) {
        e->pring[slot] = e->stage[i];
        if (++slot == e->pcap)
            slot = 0;
    }
    e->pseq += (uint64_t)k;
    e->pcount = e->pcount + k > e->pcap ? e->pcap : e->pcount + k;
    /* histogram: every staged impact counts */
    if (k) {
        uint32_t hmax = e->phist_max;
        uint64_t outside = 0;
        for (int i = 0; i < k; i++) {
            uint32_t b = e->stage_bin[i];
            if (b == BIN_OUTSIDE) {
                outside++;
            } else {
                uint32_t c = ++e->phist[b];
                if (c > hmax)
                    hmax = c;
            }
        }
        e->phist_outside += outside;
        e->phist_total += (uint64_t)k - outside;
        e->phist_max = hmax;
        e->phist_gen++;
    }
    e->ps = s;
    e->gen++;
    int need_wake = !e->wake_pending;
    e->wake_pending = 1;
    pthread_mutex_unlock(&e->plock);
    if (need_wake)
        wake_ui(e);
    e->nstage = 0;
    e->dirty = 0;
    e->last_pub = now_mono();
}

/* Empties the shared histogram (a new epoch, a clear, a new range).  The
 * staging buffer must have been published first. */
static void reset_hist(struct engine *e)
{
    pthread_mutex_lock(&e->plock);
    memset(e->phist, 0, sizeof e->phist[0] * HIST_CELLS);
    e->phist_total = e->phist_outside = 0;
    e->phist_max = 0;
    e->phist_vmin = e->hist_vmin;
    e->phist_vmax = e->hist_vmax;
    e->phist_gen++;
    pthread_mutex_unlock(&e->plock);
}

static void publish_attrs(struct engine *e)
{
    pthread_mutex_lock(&e->plock);
    e->pattr_ready = e->attr_ok;
    if (e->attr_ok)
        *e->pattrs = *e->attrs;
    e->pattr_gen++;
    pthread_mutex_unlock(&e->plock);
}

/* ------------------------------------------------------ attractor worker */

static void *attr_main(void *arg)
{
    struct engine *e = arg;
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, 0);
    struct attr_config ac = attr_default_config();
    ac.samples = e->cfg.attr_samples;
    ac.max_impacts = e->cfg.attr_max_impacts;
    pthread_mutex_lock(&e->alock);
    for (;;) {
        while (!e->aquit && e->areq_id == e->adone_id)
            pthread_cond_wait(&e->acond, &e->alock);
        if (e->aquit)
            break;
        uint64_t id = e->areq_id;
        struct model_params p = e->areq_p;
        pthread_mutex_unlock(&e->alock);
        int rc = attr_find(&p, &ac, e->awork);
        pthread_mutex_lock(&e->alock);
        e->adone_id = id;
        if (id != e->areq_id)
            continue; /* stale: the parameters changed meanwhile */
        struct attr_set *t = e->ares;
        e->ares = e->awork;
        e->awork = t;
        e->ares_id = id;
        e->ares_ok = rc == 0;
        e->ares_new = 1;
        pthread_mutex_unlock(&e->alock);
        pthread_mutex_lock(&e->qlock);
        e->attr_pending = 1;
        pthread_cond_signal(&e->qcond);
        pthread_mutex_unlock(&e->qlock);
        pthread_mutex_lock(&e->alock);
    }
    pthread_mutex_unlock(&e->alock);
    return 0;
}

/* ------------------------------------------------------ basin-grid worker */

/* The engine's pause also pauses the basin-grid fill, so a paused explorer
 * costs no CPU (DESIGN.md): the pool calls this after each batch (at most
 * every 50 ms, serialised), and while paused it holds the fill there,
 * checking every 100 ms; cancel (a parameter change, destroy) still ends it. */
static void grid_report(void *ctx, uint64_t done, uint64_t total)
{
    struct engine *e = ctx;
    atomic_store(&e->gprog_done, done);
    atomic_store(&e->gprog_total, total);
    while (atomic_load(&e->gpause) && !atomic_load(&e->gcancel)) {
        struct timespec ts = {0, 100 * 1000 * 1000};
        nanosleep(&ts, 0);
    }
}

static void set_paused(struct engine *e, int paused)
{
    e->paused = paused;
    atomic_store(&e->gpause, paused);
}

/* Fills the basin grid of the newest request's attractors (hop.h, "BASIN
 * GRID"), at the lowest scheduling priority: a background nicety that
 * must not slow the trajectory (the nice value is per thread on Linux and
 * inherited by the fill's workers). */
static void *grid_main(void *arg)
{
    struct engine *e = arg;
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, 0);
    setpriority(PRIO_PROCESS, (id_t)syscall(SYS_gettid), 19);
    struct attr_set *set = xcalloc(1, sizeof *set);
    int n = e->cfg.basin_grid;
    pthread_mutex_lock(&e->glock);
    for (;;) {
        while (!e->gquit && e->greq_id == e->gdone_id)
            pthread_cond_wait(&e->gcond, &e->glock);
        if (e->gquit)
            break;
        uint64_t id = e->greq_id;
        *set = *e->greq;
        atomic_store(&e->gcancel, 0);
        pthread_mutex_unlock(&e->glock);
        struct hop_grid g;
        int rc = -1;
        atomic_store(&e->gprog_done, 0);
        atomic_store(&e->gprog_total, 2 * (uint64_t)n * (uint64_t)n);
        if (hop_grid_init(&g, n, n, ENGINE_BASIN_VMAX, ENGINE_BASIN_MAX_IMPACTS) == 0) {
            struct job_sink sink = {grid_report, e};
            rc = hopsweep_grid_fill(&g, set, e->cfg.basin_threads, &sink, &e->gcancel);
        }
        pthread_mutex_lock(&e->glock);
        e->gdone_id = id;
        if (rc != 0 || id != e->greq_id) {
            if (rc == 0 || g.cell)
                hop_grid_free(&g);
            continue; /* cancelled or stale */
        }
        if (e->gres_new)
            hop_grid_free(&e->gres);
        e->gres = g;
        e->gres_id = id;
        e->gres_new = 1;
        pthread_mutex_unlock(&e->glock);
        pthread_mutex_lock(&e->qlock);
        e->grid_pending = 1;
        pthread_cond_signal(&e->qcond);
        pthread_mutex_unlock(&e->qlock);
        pthread_mutex_lock(&e->glock);
    }
    pthread_mutex_unlock(&e->glock);
    free(set);
    return 0;
}

/* Forgets the grid and cancels any fill (parameters changed); with
 * want = 1 asks for a grid of the current attractors. */
static void request_grid(struct engine *e, int want)
{
    if (e->grid_ok) {
        hop_grid_free(&e->grid);
        e->grid_ok = 0;
    }
    if (!e->grid_started)
        return;
    pthread_mutex_lock(&e->glock);
    atomic_store(&e->gcancel, 1);
    if (want) {
        *e->greq = *e->attrs;
        e->grid_want = ++e->greq_id;
        atomic_store(&e->gprog_done, 0);
        atomic_store(&e->gprog_total, 0);
        pthread_cond_signal(&e->gcond);
    } else {
        e->grid_want = 0;
    }
    pthread_mutex_unlock(&e->glock);
}

/* Takes the worker's grid if it is for the current attractors. */
static void collect_grid(struct engine *e)
{
    struct hop_grid g = {0};
    int got = 0;
    pthread_mutex_lock(&e->glock);
    if (e->gres_new) {
        e->gres_new = 0;
        g = e->gres;
        memset(&e->gres, 0, sizeof e->gres);
        got = e->gres_id == e->grid_want && e->grid_want != 0;
    }
    pthread_mutex_unlock(&e->glock);
    if (!got) {
        if (g.cell)
            hop_grid_free(&g);
        return;
    }
    if (e->grid_ok)
        hop_grid_free(&e->grid);
    e->grid = g;
    e->grid_ok = 1;
    e->dirty = 1;
}

/* A fresh hop tracker for the current attractors (an epoch, a new set). */
static void hop_start(struct engine *e)
{
    struct hop_rule rule = {.tol = e->tol, .confirm = e->cfg.hop_confirm};
    int n = e->attrs->n > 0 ? e->attrs->n : 1;
    hop_init(&e->hop, &rule, n);
}

/* The parameters changed: forget the attractors, ask for new ones. */
static void request_attrs(struct engine *e)
{
    int had = e->attr_ok;
    e->attr_ok = 0;
    request_grid(e, 0);
    e->last_label = ENGINE_LABEL_UNKNOWN;
    if (e->attr_started) {
        pthread_mutex_lock(&e->alock);
        e->areq_p = e->o.p;
        e->attr_want = ++e->areq_id;
        pthread_cond_signal(&e->acond);
        pthread_mutex_unlock(&e->alock);
    }
    if (had || e->attr_started)
        publish_attrs(e);
}

/* Takes the worker's result if it is for the current parameters. */
static void collect_attrs(struct engine *e)
{
    int got = 0;
    pthread_mutex_lock(&e->alock);
    if (e->ares_new) {
        e->ares_new = 0;
        if (e->ares_id == e->attr_want && e->ares_ok) {
            struct attr_set *t = e->attrs;
            e->attrs = e->ares;
            e->ares = t;
            got = 1;
        }
    }
    pthread_mutex_unlock(&e->alock);
    if (got) {
        e->attr_ok = 1;
        /* below half the distance between attractors (hop.h) */
        double lim = ENGINE_TOL_MARGIN * hop_max_tol(e->attrs);
        e->tol = e->cfg.label_tol < lim ? e->cfg.label_tol : lim;
        hop_start(e);
        publish_attrs(e);
        if (e->cfg.basin_grid > 0 && !e->cfg.hop_off)
            request_grid(e, 1);
    }
}

/* ------------------------------------------------------------- the orbit */

/* Restarts pacing and the impacts-per-second window (resume, speed). */
static void pace_restart(struct engine *e, double t)
{
    e->pace_t0 = t;
    e->pace_done = 0;
    e->ips_t0 = t;
    e->ips_n0 = e->total;
}

static void begin_epoch(struct engine *e)
{
    e->ramp_on = 0; /* a new epoch ends any ramp (the ramp's own start re-arms it) */
    e->epoch++;
    e->epoch_start = e->o.n;
    lyap_init(&e->o.lyap);
    if (e->attr_ok)
        hop_start(e);
    reset_hist(e);
    e->dirty = 1;
}

/* Restarts the orbit from the configured initial condition and seed. */
static void restart(struct engine *e)
{
    struct model_params p = e->o.p;
    double sigma = e->o.sigma;
    orbit_init(&e->o, &p, sigma, e->cfg.seed, 0, e->cfg.s0, e->cfg.v0, e->cfg.tau0, 1);
    e->alive = 1;
    e->last_label = e->attr_ok ? ENGINE_LABEL_NONE : ENGINE_LABEL_UNKNOWN;
    begin_epoch(e);
    pace_restart(e, now_mono());
}

static void apply(struct engine *e, const struct qcmd *c)
{
    double t = now_mono();
    if (c->kind == CMD_HIST_RANGE) {
        e->hist_vmin = c->x[0];
        e->hist_vmax = c->x[1];
        e->hist_scale = ENGINE_HIST_H / (e->hist_vmax - e->hist_vmin);
        reset_hist(e);
        e->dirty = 1;
        return;
    }
    /* a parameter set to the value it has changes nothing: no epoch (a
     * sigma while a ramp runs does change something: it stops the ramp) */
    if ((c->kind == ENGINE_SET_ALPHA && c->x[0] == e->o.p.alpha) ||
        (c->kind == ENGINE_SET_BETA && c->x[0] == e->o.p.beta) ||
        (c->kind == ENGINE_SET_GAMMA && c->x[0] == e->o.p.gamma) ||
        (c->kind == ENGINE_SET_R && c->x[0] == e->o.p.r) ||
        (c->kind == ENGINE_SET_SIGMA && c->x[0] == e->o.sigma && !e->ramp_on)) {
        e->dirty = 1;
        return;
    }
    switch ((enum engine_cmd_kind)c->kind) {
    case ENGINE_SET_ALPHA:
        orbit_set_alpha(&e->o, c->x[0]);
        begin_epoch(e);
        request_attrs(e);
        break;
    case ENGINE_SET_BETA:
        e->o.p.beta = c->x[0];
        begin_epoch(e);
        request_attrs(e);
        break;
    case ENGINE_SET_GAMMA:
        e->o.p.gamma = c->x[0];
        begin_epoch(e);
        request_attrs(e);
        break;
    case ENGINE_SET_R:
        e->o.p.r = c->x[0];
        begin_epoch(e);
        request_attrs(e);
        break;
    case ENGINE_SET_SIGMA:
        orbit_set_sigma(&e->o, c->x[0]);
        begin_epoch(e);
        break;
    case ENGINE_SET_SEED:
        e->cfg.seed = c->u;
        restart(e);
        break;
    case ENGINE_SET_IC:
        e->cfg.s0 = c->x[0];
        e->cfg.v0 = c->x[1];
        e->cfg.tau0 = c->x[2];
        restart(e);
        break;
    case ENGINE_PAUSE:
        set_paused(e, 1);
        e->dirty = 1;
        break;
    case ENGINE_RESUME:
        set_paused(e, 0);
        e->steps_pending = 0;
        pace_restart(e, t);
        e->dirty = 1;
        break;
    case ENGINE_TOGGLE_PAUSE:
        set_paused(e, !e->paused);
        e->steps_pending = 0;
        pace_restart(e, t);
        e->dirty = 1;
        break;
    case ENGINE_STEP:
        set_paused(e, 1);
        e->steps_pending++;
        e->dirty = 1;
        break;
    case ENGINE_RESET:
        restart(e);
        break;
    case ENGINE_CLEAR:
        pthread_mutex_lock(&e->plock);
        e->pcount = 0;
        e->pclears++;
        pthread_mutex_unlock(&e->plock);
        reset_hist(e);
        e->dirty = 1;
        break;
    case ENGINE_SET_SPEED:
        e->speed = c->x[0] > 0 && c->x[0] < ENGINE_SPEED_MIN ? ENGINE_SPEED_MIN : c->x[0];
        pace_restart(e, t);
        e->dirty = 1;
        break;
    case ENGINE_QUIT:
        break; /* handled when dequeued */
    case ENGINE_SET_RAMP:
        if (!(c->x[0] > 0)) {
            e->ramp_on = 0; /* stop: sigma stays, same epoch */
            e->dirty = 1;
            break;
        }
        {
            double ceil_ = c->x[1] > 0 ? c->x[1] : ENGINE_RAMP_CEILING;
            e->ramp_starts++; /* counted even when it does nothing (the UI matches them) */
            e->dirty = 1;
            if (!(e->o.sigma < ceil_))
                break;
            begin_epoch(e);
            e->ramp_on = 1;
            e->ramp_rate = c->x[0];
            e->ramp_ceiling = ceil_;
            e->ramp_sigma0 = e->o.sigma;
            e->ramp_n0 = e->o.n;
            e->ramp_epoch = e->epoch;
        }
        break;
    }
}

/* Is a point of cycle c on x's wall within tol of x in max(|dv|, |dphase|)?
 * The same test as cycle_distance(c, x) <= tol (cycle.h), written so that
 * the velocity rejects most points before any phase arithmetic: this runs
 * for every impact. */
static int near_cycle(const struct cycle *c, const struct map_state *x, double tol)
{
    int upper = x->s > -0.5;
    for (int k = 0; k < c->q; k++) {
        const struct map_state *y = &c->pts[k];
        if ((y->s > -0.5) != upper || !(fabs(y->v - x->v) <= tol))
            continue;
        double d = y->phase - x->phase; /* both in [0, 2pi): one fold */
        if (d > MODEL_TWO_PI / 2)
            d -= MODEL_TWO_PI;
        else if (d < -MODEL_TWO_PI / 2)
            d += MODEL_TWO_PI;
        if (fabs(d) <= tol)
            return 1;
    }
    return 0;
}

/* The label of a pre-impact state: attr_proximity(attrs, x, tol). */
static int label_of(struct engine *e, const struct map_state *x)
{
    if (!e->attr_ok)
        return ENGINE_LABEL_UNKNOWN;
    const struct attr_set *s = e->attrs;
    for (int k = 0; k < s->n; k++)
        if (s->a[k].kind == ATTR_PERIODIC && near_cycle(&s->a[k].cyc, x, e->tol))
            return k;
    return ENGINE_LABEL_NONE;
}

/* Runs up to k impacts into the staging buffer; returns how many ran. */
static int run_impacts(struct engine *e, int k)
{
    if (k > STAGE_CAP - e->nstage)
        k = STAGE_CAP - e->nstage;
    struct orbit *o = &e->o;
    int i;
    for (i = 0; i < k; i++) {
        struct orbit_impact im;
        if (e->ramp_on) {
            /* impact k of the ramp: sigma0 + rate k, computed afresh (no
             * accumulated rounding), capped at the ceiling */
            double sg = e->ramp_sigma0 + e->ramp_rate * (double)(o->n + 1 - e->ramp_n0);
            if (sg >= e->ramp_ceiling) {
                sg = e->ramp_ceiling;
                e->ramp_on = 0;
                e->dirty = 1;
            }
            orbit_set_sigma(o, sg);
        }
        double sigma_now = o->sigma;
        enum map_status st = orbit_advance(o, &im);
        if (st != MAP_OK && st != MAP_STUCK) {
            e->alive = 0;
            e->dirty = 1;
            break;
        }
        struct engine_impact *x = &e->stage[e->nstage];
        struct map_state ms = {.phase = im.tau_mod, .periods = 0,
                               .s = (double)im.wall, .v = im.v};
        int lab = label_of(e, &ms);
        e->last_label = lab;
        int res = ENGINE_LABEL_UNKNOWN, basin = ENGINE_BASIN_UNKNOWN;
        if (e->attr_ok && !e->cfg.hop_off) {
            hop_feed(&e->hop, lab);
            res = e->hop.stay;
            if (e->grid_ok)
                basin = hop_grid_lookup(&e->grid, &ms);
        }
        x->n = o->n - e->epoch_start;
        x->epoch = e->epoch;
        x->wall = (int8_t)im.wall;
        x->stuck = (int8_t)im.stuck;
        x->label = (int16_t)lab;
        x->tau_mod = im.tau_mod;
        x->v = im.v;
        x->alpha_eff = im.alpha_eff;
        x->launch_phase = o->info.launch_phase;
        x->launch_s = o->info.launch_s;
        x->launch_v = o->info.launch_v;
        x->delta = im.delta;
        x->basin = (int16_t)basin;
        x->residence = (int8_t)res;
        x->sigma = sigma_now;
        if (o->lyap.steps) {
            double inv = 1.0 / (double)o->lyap.steps;
            x->lyap[0] = o->lyap.sum[0] * inv;
            x->lyap[1] = o->lyap.sum[1] * inv;
        } else {
            x->lyap[0] = x->lyap[1] = (double)NAN;
        }
        double fy = (im.v - e->hist_vmin) * e->hist_scale;
        uint32_t bin = BIN_OUTSIDE;
        if (fy >= 0 && fy < ENGINE_HIST_H) {
            int ix = (int)(im.tau_mod * (ENGINE_HIST_W / MODEL_TWO_PI));
            if (ix >= ENGINE_HIST_W)
                ix = ENGINE_HIST_W - 1;
            bin = (uint32_t)((int)fy * ENGINE_HIST_W + ix);
        }
        e->stage_bin[e->nstage] = bin;
        e->nstage++;
    }
    e->total += (uint64_t)i;
    return i;
}

/* How many impacts to run now (0: sleep); *wake gets the time the next
 * impact is due when pacing (0 if none is). */
static int budget(struct engine *e, double t, double *wake)
{
    *wake = 0;
    if (!e->alive)
        return 0;
    if (e->steps_pending)
        return 1;
    if (e->paused)
        return 0;
    if (e->speed <= ENGINE_SPEED_MAX)
        return ENGINE_CHUNK;
    double due = (t - e->pace_t0) * e->speed - (double)e->pace_done;
    if (due > PACE_MAX_LAG * e->speed + ENGINE_CHUNK) {
        pace_restart(e, t);
        due = 1;
    }
    if (due >= 1)
        return due > ENGINE_CHUNK ? ENGINE_CHUNK : (int)due;
    *wake = e->pace_t0 + (double)(e->pace_done + 1) / e->speed;
    if (*wake < t + PACE_MIN_SLEEP)
        *wake = t + PACE_MIN_SLEEP; /* let fast paced runs work in chunks */
    return 0;
}

static void update_ips(struct engine *e, double t)
{
    if (t - e->ips_t0 >= IPS_WINDOW) {
        e->ips = (double)(e->total - e->ips_n0) / (t - e->ips_t0);
        e->ips_t0 = t;
        e->ips_n0 = e->total;
    }
}

static void *engine_main(void *arg)
{
    struct engine *e = arg;
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, 0);
    struct qcmd local[ENGINE_QUEUE_CAP];
    e->ips_t0 = now_mono();
    publish(e);
    pthread_mutex_lock(&e->qlock);
    for (;;) {
        if (e->quit)
            break;
        if (e->held) {
            pthread_cond_wait(&e->qcond, &e->qlock);
            continue;
        }
        /* commands, in order; a step is an ordering point: the commands
         * after it wait until its impact has run */
        if ((e->qcount || e->attr_pending || e->grid_pending) &&
            (e->steps_pending == 0 || !e->alive)) {
            int n = 0, quit = 0;
            while (n < e->qcount) {
                local[n] = e->q[(e->qhead + n) % ENGINE_QUEUE_CAP];
                if (local[n++].kind == ENGINE_STEP)
                    break;
            }
            e->qhead = (e->qhead + n) % ENGINE_QUEUE_CAP;
            e->qcount -= n;
            int attr = e->attr_pending;
            e->attr_pending = 0;
            int grid = e->grid_pending;
            e->grid_pending = 0;
            pthread_mutex_unlock(&e->qlock);
            if (e->nstage)
                publish(e); /* the old epoch's impacts first */
            for (int i = 0; i < n && !quit; i++) {
                if (local[i].kind == ENGINE_QUIT)
                    quit = 1;
                else
                    apply(e, &local[i]);
            }
            if (attr)
                collect_attrs(e);
            if (grid)
                collect_grid(e);
            publish(e);
            pthread_mutex_lock(&e->qlock);
            if (quit)
                e->quit = 1;
            continue;
        }
        if (e->barrier_req != e->barrier_done && (e->steps_pending == 0 || !e->alive)) {
            /* (pending steps are part of the commands a barrier waits for) */
            uint64_t req = e->barrier_req;
            pthread_mutex_unlock(&e->qlock);
            publish(e);
            pthread_mutex_lock(&e->qlock);
            e->barrier_done = req;
            pthread_cond_broadcast(&e->bcond);
            continue;
        }
        double t = now_mono(), wake;
        int k = budget(e, t, &wake);
        if (k == 0) {
            /* publish before sleeping, unless a paced engine will be up
             * again within the publication interval */
            int soon = wake > 0 && wake - t < ENGINE_PUBLISH_INTERVAL &&
                       t - e->last_pub < ENGINE_PUBLISH_INTERVAL;
            if (e->dirty || (e->nstage && !soon)) {
                pthread_mutex_unlock(&e->qlock);
                if (!e->alive || e->paused)
                    e->ips = 0;
                publish(e);
                pthread_mutex_lock(&e->qlock);
                continue; /* re-check: something may have arrived */
            }
            if (wake > 0) {
                struct timespec ts = abs_time(wake);
                pthread_cond_timedwait(&e->qcond, &e->qlock, &ts);
            } else {
                pthread_cond_wait(&e->qcond, &e->qlock);
            }
            continue;
        }
        pthread_mutex_unlock(&e->qlock);
        int ran = run_impacts(e, k);
        t = now_mono();
        if (e->speed > ENGINE_SPEED_MAX && !e->steps_pending)
            e->pace_done += (uint64_t)ran;
        update_ips(e, t);
        if (e->steps_pending) {
            e->steps_pending--;
            publish(e);
        } else if (t - e->last_pub >= ENGINE_PUBLISH_INTERVAL ||
                   e->nstage > STAGE_CAP - ENGINE_CHUNK || !e->alive) {
            publish(e);
        }
        pthread_mutex_lock(&e->qlock);
    }
    pthread_mutex_unlock(&e->qlock);
    publish(e);
    pthread_mutex_lock(&e->qlock);
    e->exited = 1;
    pthread_cond_broadcast(&e->bcond);
    pthread_mutex_unlock(&e->qlock);
    return 0;
}

/* ---------------------------------------------------------------- public */

static int set_nonblock(int fd)
{
    int fl = fcntl(fd, F_GETFL);
    int fd_fl = fcntl(fd, F_GETFD);
    if (fl < 0 || fd_fl < 0)
        return -1;
    if (fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0 || fcntl(fd, F_SETFD, fd_fl | FD_CLOEXEC) < 0)
        return -1;
    return 0;
}

static void init_sync(struct engine *e)
{
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_mutex_init(&e->qlock, 0);
    pthread_cond_init(&e->qcond, &ca);
    pthread_cond_init(&e->bcond, 0);
    pthread_mutex_init(&e->alock, 0);
    pthread_cond_init(&e->acond, 0);
    pthread_mutex_init(&e->plock, 0);
    pthread_mutex_init(&e->glock, 0);
    pthread_cond_init(&e->gcond, 0);
    pthread_condattr_destroy(&ca);
}

static void free_engine(struct engine *e)
{
    pthread_mutex_destroy(&e->qlock);
    pthread_cond_destroy(&e->qcond);
    pthread_cond_destroy(&e->bcond);
    pthread_mutex_destroy(&e->alock);
    pthread_cond_destroy(&e->acond);
    pthread_mutex_destroy(&e->plock);
    pthread_mutex_destroy(&e->glock);
    pthread_cond_destroy(&e->gcond);
    if (e->grid_ok)
        hop_grid_free(&e->grid);
    if (e->gres.cell)
        hop_grid_free(&e->gres);
    free(e->greq);
    if (e->wake_rd >= 0)
        close(e->wake_rd);
    if (e->wake_wr >= 0)
        close(e->wake_wr);
    free(e->pring);
    free(e->phist);
    free(e->pattrs);
    free(e->ares);
    free(e->awork);
    free(e->attrs);
    free(e->stage);
    free(e->stage_bin);
    free(e);
}

struct engine *engine_create(const struct engine_config *cfg, const char **err)
{
    const char *why = 0;
    struct engine_config c = *cfg;
    if (c.ring_capacity == 0)
        c.ring_capacity = DEFAULT_RING;
    if (c.label_tol == 0)
        c.label_tol = ENGINE_LABEL_TOL;
    if (c.hop_confirm == 0)
        c.hop_confirm = HOP_DEFAULT_CONFIRM;
    if (c.hist_vmin == 0 && c.hist_vmax == 0) {
        c.hist_vmin = ENGINE_HIST_VMIN;
        c.hist_vmax = ENGINE_HIST_VMAX;
    }
    if (c.attr_samples == 0)
        c.attr_samples = ENGINE_ATTR_SAMPLES;
    if (c.attr_max_impacts == 0)
        c.attr_max_impacts = ENGINE_ATTR_MAX_IMPACTS;
    if (c.basin_grid == 0)
        c.basin_grid = ENGINE_BASIN_GRID;
    if (c.basin_threads == 0)
        c.basin_threads = 1;
    if (model_params_check(&c.p, &why) != 0)
        ;
    else if (!(c.sigma >= 0 && c.sigma < 1))
        why = "sigma must be in [0, 1)";
    else if (!ic_ok(c.s0, c.v0, c.tau0))
        why = "the initial condition needs -1 <= s0 <= 0 and finite v0, tau0";
    else if (!speed_ok(c.speed))
        why = "speed must be >= 0 (0: flat out)";
    else if (c.ring_capacity < 1 || c.ring_capacity > (1 << 26))
        why = "ring_capacity must be in 1 .. 2^26";
    else if (!(c.label_tol > 0 && c.label_tol <= 1))
        why = "label_tol must be in (0, 1]";
    else if (c.hop_confirm < 1 || c.hop_confirm > 1000000)
        why = "hop_confirm must be in 1 .. 1e6";
    else if (!range_ok(c.hist_vmin, c.hist_vmax))
        why = "the histogram range needs hist_vmin < hist_vmax";
    else if (c.attr_samples < 1 || c.attr_max_impacts < 1)
        why = "attr_samples and attr_max_impacts must be >= 1";
    else if (c.basin_grid != -1 && (c.basin_grid < 2 || c.basin_grid > 4096))
        why = "basin_grid must be in 2 .. 4096 (or -1: no grid)";
    else if (c.basin_threads < 0 || c.basin_threads > 1024)
        why = "basin_threads must be in 0 .. 1024";
    if (why) {
        if (err)
            *err = why;
        return 0;
    }
    struct engine *e = xcalloc(1, sizeof *e);
    e->cfg = c;
    e->wake_rd = e->wake_wr = -1;
    init_sync(e);
    int fds[2];
    if (pipe(fds) != 0 || (e->wake_rd = fds[0], e->wake_wr = fds[1], 0) ||
        set_nonblock(fds[0]) != 0 || set_nonblock(fds[1]) != 0) {
        if (err)
            *err = "cannot create the wake pipe";
        free_engine(e);
        return 0;
    }
    e->pcap = c.ring_capacity;
    e->pring = xcalloc((size_t)e->pcap, sizeof *e->pring);
    e->phist = xcalloc(HIST_CELLS, sizeof *e->phist);
    e->pattrs = xcalloc(1, sizeof *e->pattrs);
    e->ares = xcalloc(1, sizeof *e->ares);
    e->awork = xcalloc(1, sizeof *e->awork);
    e->attrs = xcalloc(1, sizeof *e->attrs);
    e->stage = xcalloc(STAGE_CAP, sizeof *e->stage);
    e->stage_bin = xcalloc(STAGE_CAP, sizeof *e->stage_bin);
    e->greq = xcalloc(1, sizeof *e->greq);
    orbit_init(&e->o, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 1);
    e->alive = 1;
    e->paused = c.paused;
    atomic_init(&e->gpause, c.paused);
    e->speed = c.speed > 0 && c.speed < ENGINE_SPEED_MIN ? ENGINE_SPEED_MIN : c.speed;
    e->epoch = 0;
    e->last_label = ENGINE_LABEL_UNKNOWN;
    e->tol = c.label_tol;
    e->hist_vmin = e->phist_vmin = c.hist_vmin;
    e->hist_vmax = e->phist_vmax = c.hist_vmax;
    e->hist_scale = ENGINE_HIST_H / (c.hist_vmax - c.hist_vmin);
    pace_restart(e, now_mono());

    /* threads start with every signal blocked (the caller's mask is restored) */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    if (c.find_attractors) {
        e->areq_p = c.p;
        e->attr_want = e->areq_id = 1;
        e->attr_started = pthread_create(&e->attr_thread, 0, attr_main, e) == 0;
    }
    if (c.find_attractors && c.basin_grid > 0 && !c.hop_off)
        e->grid_started = pthread_create(&e->grid_thread, 0, grid_main, e) == 0;
    int rc = pthread_create(&e->thread, 0, engine_main, e);
    pthread_sigmask(SIG_SETMASK, &old, 0);
    if (rc != 0) {
        if (e->grid_started) {
            pthread_mutex_lock(&e->glock);
            e->gquit = 1;
            atomic_store(&e->gcancel, 1);
            pthread_cond_signal(&e->gcond);
            pthread_mutex_unlock(&e->glock);
            pthread_join(e->grid_thread, 0);
        }
        if (e->attr_started) {
            pthread_mutex_lock(&e->alock);
            e->aquit = 1;
            pthread_cond_signal(&e->acond);
            pthread_mutex_unlock(&e->alock);
            pthread_join(e->attr_thread, 0);
        }
        if (err)
            *err = "cannot start the engine thread";
        free_engine(e);
        return 0;
    }
    return e;
}

void engine_destroy(struct engine *e)
{
    if (!e)
        return;
    pthread_mutex_lock(&e->qlock);
    e->quit = 1;
    e->held = 0;
    pthread_cond_signal(&e->qcond);
    pthread_mutex_unlock(&e->qlock);
    pthread_join(e->thread, 0);
    if (e->grid_started) {
        pthread_mutex_lock(&e->glock);
        e->gquit = 1;
        atomic_store(&e->gcancel, 1);
        pthread_cond_signal(&e->gcond);
        pthread_mutex_unlock(&e->glock);
        pthread_join(e->grid_thread, 0);
    }
    if (e->attr_started) {
        pthread_mutex_lock(&e->alock);
        e->aquit = 1;
        pthread_cond_signal(&e->acond);
        pthread_mutex_unlock(&e->alock);
        pthread_join(e->attr_thread, 0);
    }
    free_engine(e);
}

static int cmd_valid(const struct engine_cmd *c)
{
    double x = c->x[0];
    switch (c->kind) {
    case ENGINE_SET_ALPHA: return isfinite(x) && x >= 0;
    case ENGINE_SET_BETA: return isfinite(x) && x > 0;
    case ENGINE_SET_GAMMA: return isfinite(x);
    case ENGINE_SET_R: return isfinite(x) && x > 0 && x < 1;
    case ENGINE_SET_SIGMA: return isfinite(x) && x >= 0 && x < 1;
    case ENGINE_SET_IC: return ic_ok(c->x[0], c->x[1], c->x[2]);
    case ENGINE_SET_SPEED: return speed_ok(x);
    case ENGINE_SET_RAMP:
        return isfinite(x) && x >= 0 && x <= ENGINE_RAMP_RATE_MAX && isfinite(c->x[1]) &&
               c->x[1] >= 0 && c->x[1] < 1;
    case ENGINE_SET_SEED:
    case ENGINE_PAUSE:
    case ENGINE_RESUME:
    case ENGINE_TOGGLE_PAUSE:
    case ENGINE_STEP:
    case ENGINE_RESET:
    case ENGINE_CLEAR:
    case ENGINE_QUIT:
        return 1;
    }
    return 0;
}

static int enqueue(struct engine *e, const struct qcmd *c)
{
    pthread_mutex_lock(&e->qlock);
    if (e->qcount == ENGINE_QUEUE_CAP) {
        pthread_mutex_unlock(&e->qlock);
        return -1;
    }
    e->q[(e->qhead + e->qcount) % ENGINE_QUEUE_CAP] = *c;
    e->qcount++;
    pthread_cond_signal(&e->qcond);
    pthread_mutex_unlock(&e->qlock);
    return 0;
}

int engine_send(struct engine *e, const struct engine_cmd *cmd)
{
    if (!cmd_valid(cmd))
        return -2;
    struct qcmd c = {.kind = (int)cmd->kind, .x = {cmd->x[0], cmd->x[1], cmd->x[2]},
                     .u = cmd->u};
    return enqueue(e, &c);
}

int engine_set_hist_range(struct engine *e, double vmin, double vmax)
{
    if (!range_ok(vmin, vmax))
        return -2;
    struct qcmd c = {.kind = CMD_HIST_RANGE, .x = {vmin, vmax, 0}};
    return enqueue(e, &c);
}

int engine_wake_fd(const struct engine *e) { return e->wake_rd; }

void engine_view_init(struct engine_view *v, int cap)
{
    memset(v, 0, sizeof *v);
    if (cap < 1)
        cap = 1;
    v->ring = xcalloc((size_t)cap, sizeof *v->ring);
    v->cap = cap;
    v->hist = xcalloc(HIST_CELLS, sizeof *v->hist);
    v->current_label = ENGINE_LABEL_UNKNOWN;
}

void engine_view_free(struct engine_view *v)
{
    free(v->ring);
    free(v->hist);
    v->ring = 0;
    v->hist = 0;
    v->cap = v->count = v->head = 0;
}

int engine_sync(struct engine *e, struct engine_view *v)
{
    /* drain first: a publication after our copy below finds wake_pending
     * clear and writes a fresh byte, so no wake-up is lost */
    char buf[64];
    while (read(e->wake_rd, buf, sizeof buf) > 0)
        ;
    pthread_mutex_lock(&e->plock);
    e->wake_pending = 0;
    if (v->generation == e->gen) {
        pthread_mutex_unlock(&e->plock);
        return 0;
    }
    const struct status *s = &e->ps;
    v->generation = e->gen;
    v->p = s->p;
    v->sigma = s->sigma;
    v->seed = s->seed;
    v->s0 = s->s0;
    v->v0 = s->v0;
    v->tau0 = s->tau0;
    v->paused = s->paused;
    v->speed = s->speed;
    v->epoch = s->epoch;
    v->n = s->n;
    v->total = s->total;
    v->stick_count = s->stick_count;
    v->ips = s->ips;
    v->lyap[0] = s->lyap[0];
    v->lyap[1] = s->lyap[1];
    v->identity = s->identity;
    v->status = s->status;
    v->current_label = s->current_label;
    v->label_tol = s->label_tol;
    v->hop_ready = s->hop_ready;
    v->hop = s->hop;
    v->ramp_active = s->ramp_active;
    v->ramp_rate = s->ramp_rate;
    v->ramp_ceiling = s->ramp_ceiling;
    v->ramp_sigma0 = s->ramp_sigma0;
    v->ramp_epoch = s->ramp_epoch;
    v->ramp_starts = s->ramp_starts;
    v->basin_state = s->basin_state;
    v->basin_done = s->basin_done;
    v->basin_total = s->basin_total;
    v->basin_grid = s->basin_grid;
    memcpy(v->hop_hist, s->hop_hist, sizeof v->hop_hist);
    if (v->attr_generation != e->pattr_gen) {
        v->attr_generation = e->pattr_gen;
        v->attr_ready = e->pattr_ready;
        if (e->pattr_ready)
            v->attrs = *e->pattrs;
    }
    /* the ring: a clear empties it, then the newest impacts are appended */
    if (v->sync_clears != e->pclears) {
        v->sync_clears = e->pclears;
        v->count = v->head = 0;
    }
    uint64_t fresh = e->pseq - v->sync_seq;
    uint64_t k = fresh;
    if (k > (uint64_t)e->pcount)
        k = (uint64_t)e->pcount;
    if (k > (uint64_t)v->cap)
        k = (uint64_t)v->cap;
    if (v->generation != 0)
        v->missed += fresh - k; /* (not what came before the first sync) */
    if (k) {
        int src = (int)((e->pseq - k) % (uint64_t)e->pcap);
        int dst = (v->head + v->count) % v->cap;
        for (uint64_t i = 0; i < k; i++) {
            v->ring[dst] = e->pring[src];
            if (++src == e->pcap)
                src = 0;
            if (++dst == v->cap)
                dst = 0;
        }
        int over = v->count + (int)k - v->cap;
        if (over > 0) {
            v->head = (v->head + over) % v->cap;
            v->count = v->cap;
        } else {
            v->count += (int)k;
        }
    }
    v->sync_seq = e->pseq;
    if (v->hist_generation != e->phist_gen) {
        v->hist_generation = e->phist_gen;
        memcpy(v->hist, e->phist, sizeof v->hist[0] * HIST_CELLS);
        v->hist_vmin = e->phist_vmin;
        v->hist_vmax = e->phist_vmax;
        v->hist_total = e->phist_total;
        v->hist_outside = e->phist_outside;
        v->hist_max = e->phist_max;
    }
    pthread_mutex_unlock(&e->plock);
    return 1;
}

void engine_barrier(struct engine *e)
{
    pthread_mutex_lock(&e->qlock);
    uint64_t target = ++e->barrier_req;
    pthread_cond_signal(&e->qcond);
    while (e->barrier_done < target && !e->exited)
        pthread_cond_wait(&e->bcond, &e->qlock);
    pthread_mutex_unlock(&e->qlock);
}

void engine_test_hold(struct engine *e, int hold)
{
    pthread_mutex_lock(&e->qlock);
    e->held = hold != 0;
    pthread_cond_signal(&e->qcond);
    pthread_mutex_unlock(&e->qlock);
}
