/* loop.c: the engine thread (include/engine.h): the command queue and the
 * barrier, pacing, and the loop that runs engine_step in chunks into the
 * staging buffer and publishes it (publish.c).
 *
 * Paused, the thread sleeps in pthread_cond_wait; paced, in
 * pthread_cond_timedwait (CLOCK_MONOTONIC) until the next impact is due, so
 * a command still wakes it at once.  It publishes at most every
 * ENGINE_PUBLISH_INTERVAL while running, and before it sleeps, after
 * commands and after steps. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "internal.h"
#include "jobs.h"
#include "test_hook.h"
#include "xalloc.h"

/* The measured impacts/s is recomputed over windows at least this long. */
#define IPS_WINDOW 0.5
/* A paced engine that falls more than this far behind (seconds of impacts)
 * forgets the backlog instead of racing to catch up. */
#define PACE_MAX_LAG 0.25
/* A paced engine sleeps at least this long (s), so that at high paced
 * speeds it runs chunks rather than waking for every impact. */
#define PACE_MIN_SLEEP 0.001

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

/* ----------------------------------------------------------- publishing */

void engine_publish(struct engine *e)
{
    struct engine_status s = {0}; /* (hop and hop_hist are made at sync) */
    engine_status_base(&e->t, &s);
    s.total = e->total;
    s.paused = e->paused;
    s.speed = e->speed;
    s.ips = e->paused || !e->t.alive ? 0 : e->ips;
    s.basin_grid = e->cfg.basin_grid > 0 ? e->cfg.basin_grid : 0;
    s.basin_done = atomic_load(&e->grid_done);
    s.basin_total = atomic_load(&e->grid_total);
    s.basin_state = e->grid_ok ? 2 : (e->cfg.basin_grid > 0 && e->attr_ok && !e->cfg.hop_off) ? 1 : 0;
    if (s.basin_state == 2)
        s.basin_done = s.basin_total = hop_grid_cells(&e->grid);
    engine_pub_publish(&e->pub, &s, &e->t.hop, e->stage, e->stage_bin, e->nstage);
    e->nstage = 0;
    e->dirty = 0;
    e->last_pub = jobs_now();
}

/* ------------------------------------------------------------- commands */

/* Restarts pacing and the impacts-per-second window (resume, speed). */
static void pace_restart(struct engine *e, double t)
{
    e->pace_t0 = t;
    e->pace_done = 0;
    e->ips_t0 = t;
    e->ips_n0 = e->total;
}

static void set_paused(struct engine *e, int paused)
{
    e->paused = paused;
    atomic_store(&e->grid_pause, paused);
}

/* Empties the published histogram (a new epoch, a new range). */
static void empty_hist(struct engine *e)
{
    engine_pub_reset_hist(&e->pub, e->t.hist_vmin, e->t.hist_vmax);
    e->dirty = 1;
}

static void restart(struct engine *e)
{
    engine_traj_restart(&e->t);
    empty_hist(e);
    pace_restart(e, jobs_now());
}

static void set_param(struct engine *e, int kind, double x)
{
    struct model_params *p = &e->t.o.p;
    if (kind == ENGINE_SET_ALPHA)
        orbit_set_alpha(&e->t.o, x);
    else if (kind == ENGINE_SET_BETA)
        p->beta = x;
    else if (kind == ENGINE_SET_GAMMA)
        p->gamma = x;
    else
        p->r = x;
    engine_traj_epoch(&e->t);
    empty_hist(e);
    engine_request_attrs(e);
}

static void apply(struct engine *e, const struct qcmd *c)
{
    double t = jobs_now();
    if (c->kind == CMD_HIST_RANGE) {
        engine_traj_hist_range(&e->t, c->x[0], c->x[1]);
        empty_hist(e);
        return;
    }
    if (c->kind == CMD_SCRIPT) {
        struct map_state x0 = {.phase = c->x[0], .periods = (long long)c->u, .s = c->x[1],
                               .v = c->x[2]};
        engine_traj_script(&e->t, &x0, c->list, c->nlist); /* takes the list */
        empty_hist(e);
        return;
    }
    /* a parameter set to the value it has changes nothing: no epoch (a
     * sigma while a ramp runs does change something: it stops the ramp) */
    const struct model_params *p = &e->t.o.p;
    if ((c->kind == ENGINE_SET_ALPHA && c->x[0] == p->alpha) ||
        (c->kind == ENGINE_SET_BETA && c->x[0] == p->beta) ||
        (c->kind == ENGINE_SET_GAMMA && c->x[0] == p->gamma) ||
        (c->kind == ENGINE_SET_R && c->x[0] == p->r) ||
        (c->kind == ENGINE_SET_SIGMA && c->x[0] == e->t.o.sigma && !e->t.ramp_on)) {
        e->dirty = 1;
        return;
    }
    switch ((enum engine_cmd_kind)c->kind) {
    case ENGINE_SET_ALPHA:
    case ENGINE_SET_BETA:
    case ENGINE_SET_GAMMA:
    case ENGINE_SET_R:
        set_param(e, c->kind, c->x[0]);
        break;
    case ENGINE_SET_SIGMA:
        orbit_set_sigma(&e->t.o, c->x[0]);
        engine_traj_epoch(&e->t);
        empty_hist(e);
        break;
    case ENGINE_SET_SEED:
        e->t.seed = c->u;
        restart(e);
        break;
    case ENGINE_SET_IC:
        e->t.s0 = c->x[0];
        e->t.v0 = c->x[1];
        e->t.tau0 = c->x[2];
        restart(e);
        break;
    case ENGINE_RESET:
        restart(e);
        break;
    case ENGINE_SET_RAMP:
        if (engine_traj_ramp(&e->t, c->x[0], c->x[1]))
            empty_hist(e);
        e->dirty = 1;
        break;
    case ENGINE_PAUSE:
        set_paused(e, 1);
        e->dirty = 1;
        break;
    case ENGINE_RESUME:
    case ENGINE_TOGGLE_PAUSE:
        set_paused(e, c->kind == ENGINE_RESUME ? 0 : !e->paused);
        e->steps_pending = 0;
        pace_restart(e, t);
        e->dirty = 1;
        break;
    case ENGINE_STEP:
        set_paused(e, 1);
        e->steps_pending += c->u ? c->u : 1;
        e->dirty = 1;
        break;
    case ENGINE_SET_SPEED:
        e->speed = c->x[0] > 0 && c->x[0] < ENGINE_SPEED_MIN ? ENGINE_SPEED_MIN : c->x[0];
        pace_restart(e, t);
        e->dirty = 1;
        break;
    case ENGINE_SET_TRANSIENT:
        if (c->u != e->t.transient) { /* the statistics start again after the new one */
            e->t.transient = c->u;
            engine_traj_epoch(&e->t);
            empty_hist(e);
        }
        e->dirty = 1;
        break;
    case ENGINE_CLEAR:
        engine_pub_clear_ring(&e->pub);
        engine_pub_reset_hist(&e->pub, e->t.hist_vmin, e->t.hist_vmax);
        e->dirty = 1;
        break;
    case ENGINE_QUIT:
        break; /* handled when dequeued */
    }
}

/* ------------------------------------------------------------ the orbit */

/* Runs up to k impacts into the staging buffer; returns how many ran. */
static int run_impacts(struct engine *e, int k)
{
    if (k > STAGE_CAP - e->nstage)
        k = STAGE_CAP - e->nstage;
    int ramp = e->t.ramp_on, i;
    for (i = 0; i < k; i++)
        if (!engine_step(&e->t, &e->stage[e->nstage], &e->stage_bin[e->nstage]))
            break;
        else
            e->nstage++;
    if (!e->t.alive || e->t.ramp_on != ramp)
        e->dirty = 1; /* the orbit ended, or the ramp reached its ceiling */
    e->total += (uint64_t)i;
    return i;
}

/* How many impacts to run now (0: sleep); *wake gets the time the next
 * impact is due when pacing (0 if none is). */
static int budget(struct engine *e, double t, double *wake)
{
    *wake = 0;
    if (!e->t.alive)
        return 0;
    if (e->steps_pending)
        return e->steps_pending < ENGINE_CHUNK ? (int)e->steps_pending : ENGINE_CHUNK;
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

/* Applies the queued commands up to and including the first step, and
 * takes the workers' results.  Each command is a change of its own, but
 * for those queued by one engine_send_batch (join set), which make one
 * change with at most one epoch; a batch is queued whole, so one drain
 * takes all of it up to a step in it, and what follows the step (taken
 * once its impacts ran) begins a change anew.  Called and returns with qlock
 * held. */
static void run_commands(struct engine *e, struct qcmd *local)
{
    int n = 0, quit = 0;
    while (n < e->qcount) {
        local[n] = e->q[(e->qhead + n) % ENGINE_QUEUE_CAP];
        if (local[n++].kind == ENGINE_STEP)
            break;
    }
    e->qhead = (e->qhead + n) % ENGINE_QUEUE_CAP;
    e->qcount -= n;
    int results = e->results;
    e->results = 0;
    pthread_mutex_unlock(&e->qlock);
    if (e->nstage)
        engine_publish(e); /* the old epoch's impacts first */
    for (int i = 0; i < n && !quit; i++) {
        if (i == 0 || !local[i].join)
            engine_traj_change(&e->t, 1); /* a change begins (after a step: anew) */
        if (local[i].kind == ENGINE_QUIT)
            quit = 1;
        else
            apply(e, &local[i]);
    }
    engine_traj_change(&e->t, 0);
    if (results)
        engine_collect(e);
    engine_publish(e);
    pthread_mutex_lock(&e->qlock);
    if (quit)
        e->quit = 1;
}

/* Nothing to run now: publish, or sleep until a command or the next paced
 * impact.  Called and returns with qlock held. */
static void idle(struct engine *e, double t, double wake)
{
    /* publish before sleeping, unless a paced engine will be up again
     * within the publication interval */
    int soon = wake > 0 && wake - t < ENGINE_PUBLISH_INTERVAL &&
               t - e->last_pub < ENGINE_PUBLISH_INTERVAL;
    if (e->dirty || (e->nstage && !soon)) {
        pthread_mutex_unlock(&e->qlock);
        if (!e->t.alive || e->paused)
            e->ips = 0;
        engine_publish(e);
        pthread_mutex_lock(&e->qlock);
        return; /* re-check: something may have arrived */
    }
    if (wake > 0) {
        struct timespec ts = abs_time(wake);
        pthread_cond_timedwait(&e->qcond, &e->qlock, &ts);
    } else {
        pthread_cond_wait(&e->qcond, &e->qlock);
    }
}

/* Runs one chunk (qlock not held). */
static void run_chunk(struct engine *e, int k)
{
    int ran = run_impacts(e, k);
    double t = jobs_now();
    if (e->speed > ENGINE_SPEED_MAX && !e->steps_pending)
        e->pace_done += (uint64_t)ran;
    update_ips(e, t);
    if (e->steps_pending) {
        e->steps_pending = e->t.alive ? e->steps_pending - (uint64_t)ran : 0;
        if (e->steps_pending == 0 || t - e->last_pub >= ENGINE_PUBLISH_INTERVAL ||
            e->nstage > STAGE_CAP - ENGINE_CHUNK)
            engine_publish(e);
    } else if (t - e->last_pub >= ENGINE_PUBLISH_INTERVAL ||
               e->nstage > STAGE_CAP - ENGINE_CHUNK || !e->t.alive) {
        engine_publish(e);
    }
}

static void *engine_main(void *arg)
{
    struct engine *e = arg;
    struct qcmd local[ENGINE_QUEUE_CAP];
    e->ips_t0 = jobs_now();
    engine_publish(e);
    pthread_mutex_lock(&e->qlock);
    while (!e->quit) {
        if (e->held) {
            pthread_cond_wait(&e->qcond, &e->qlock);
            continue;
        }
        /* pending steps belong to the commands before them: commands and
         * barriers wait until they ran */
        int steps_done = e->steps_pending == 0 || !e->t.alive;
        if ((e->qcount || e->results) && steps_done) {
            run_commands(e, local);
            continue;
        }
        if (e->barrier_req != e->barrier_done && steps_done) {
            uint64_t req = e->barrier_req;
            pthread_mutex_unlock(&e->qlock);
            engine_publish(e);
            pthread_mutex_lock(&e->qlock);
            e->barrier_done = req;
            pthread_cond_broadcast(&e->bcond);
            continue;
        }
        double t = jobs_now(), wake;
        int k = budget(e, t, &wake);
        if (k == 0) {
            idle(e, t, wake);
            continue;
        }
        pthread_mutex_unlock(&e->qlock);
        run_chunk(e, k);
        pthread_mutex_lock(&e->qlock);
    }
    pthread_mutex_unlock(&e->qlock);
    engine_publish(e);
    pthread_mutex_lock(&e->qlock);
    e->exited = 1;
    pthread_cond_broadcast(&e->bcond);
    pthread_mutex_unlock(&e->qlock);
    return 0;
}

/* ------------------------------------------------------ create, destroy */

static void free_engine(struct engine *e)
{
    engine_jobs_stop(e);
    for (int i = 0; i < e->qcount; i++)
        free(e->q[(e->qhead + i) % ENGINE_QUEUE_CAP].list); /* scripts never applied */
    engine_traj_free_script(&e->t);
    pthread_mutex_destroy(&e->qlock);
    pthread_cond_destroy(&e->qcond);
    pthread_cond_destroy(&e->bcond);
    if (e->grid_ok)
        hop_grid_free(&e->grid);
    engine_pub_free(&e->pub);
    free(e->attrs);
    free(e->stage);
    free(e->stage_bin);
    free(e);
}

struct engine *engine_create(const struct engine_config *cfg, const char **err)
{
    struct engine_config c = *cfg;
    if (engine_config_check(&c, err) != 0)
        return 0;
    struct engine *e = xcalloc(1, sizeof *e);
    e->cfg = c;
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_mutex_init(&e->qlock, 0);
    pthread_cond_init(&e->qcond, &ca);
    pthread_cond_init(&e->bcond, 0);
    pthread_condattr_destroy(&ca);
    atomic_init(&e->grid_pause, c.paused);
    atomic_init(&e->grid_done, 0);
    atomic_init(&e->grid_total, 0);
    e->attrs = xcalloc(1, sizeof *e->attrs);
    e->stage = xcalloc(STAGE_CAP, sizeof *e->stage);
    e->stage_bin = xcalloc(STAGE_CAP, sizeof *e->stage_bin);
    const char *why = 0;
    if (engine_pub_init(&e->pub, c.ring_capacity, c.hist_vmin, c.hist_vmax) != 0)
        why = "cannot create the wake pipe";
    else if (engine_traj_init(&e->t, &c) != 0)
        why = "cannot start the orbit";
    if (!why) {
        e->paused = c.paused;
        e->speed = c.speed > 0 && c.speed < ENGINE_SPEED_MIN ? ENGINE_SPEED_MIN : c.speed;
        pace_restart(e, jobs_now());
        /* the status before any impact, so that a view's first sync never
         * sees unset (zero) parameters */
        engine_publish(e);
        if (engine_jobs_start(e) != 0 || jobs_spawn_quiet(&e->thread, engine_main, e) != 0)
            why = "cannot start the engine threads";
    }
    if (why) {
        if (err)
            *err = why;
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
    free_engine(e);
}

/* ------------------------------------------------------------ the queue */

/* Queues n commands under one lock: all of them, or none (-1). */
static int enqueue(struct engine *e, const struct qcmd *c, int n)
{
    pthread_mutex_lock(&e->qlock);
    if (e->qcount > ENGINE_QUEUE_CAP - n) {
        pthread_mutex_unlock(&e->qlock);
        return -1;
    }
    for (int i = 0; i < n; i++)
        e->q[(e->qhead + e->qcount + i) % ENGINE_QUEUE_CAP] = c[i];
    e->qcount += n;
    pthread_cond_signal(&e->qcond);
    pthread_mutex_unlock(&e->qlock);
    return 0;
}

static struct qcmd qcmd_of(const struct engine_cmd *cmd, int join)
{
    struct qcmd c = {.kind = (int)cmd->kind, .x = {cmd->x[0], cmd->x[1], cmd->x[2]},
                     .u = cmd->u, .join = join};
    return c;
}

int engine_send(struct engine *e, const struct engine_cmd *cmd)
{
    if (!engine_cmd_ok(cmd))
        return -2;
    struct qcmd c = qcmd_of(cmd, 0);
    return enqueue(e, &c, 1);
}

int engine_send_batch(struct engine *e, const struct engine_cmd *cmds, int n)
{
    if (n <= 0)
        return 0;
    if (n > ENGINE_QUEUE_CAP)
        return -1;
    struct qcmd c[ENGINE_QUEUE_CAP];
    for (int i = 0; i < n; i++) {
        if (!engine_cmd_ok(&cmds[i]))
            return -2;
        c[i] = qcmd_of(&cmds[i], i > 0);
    }
    return enqueue(e, c, n);
}

int engine_set_hist_range(struct engine *e, double vmin, double vmax)
{
    if (!engine_range_ok(vmin, vmax))
        return -2;
    struct qcmd c = {.kind = CMD_HIST_RANGE, .x = {vmin, vmax, 0}};
    return enqueue(e, &c, 1);
}

int engine_script(struct engine *e, const struct map_state *start, const double *alpha_eff,
                  int n)
{
    if (!start || !isfinite(start->phase) || !isfinite(start->v) || !(start->phase >= 0) ||
        !(start->phase < MODEL_TWO_PI) || (start->s != 0 && start->s != -1) || n < 0 ||
        n > ENGINE_SCRIPT_MAX || (n > 0 && !alpha_eff))
        return -2;
    for (int k = 0; k < n; k++)
        if (!isfinite(alpha_eff[k]) || !(alpha_eff[k] > 0))
            return -2;
    struct qcmd c = {.kind = CMD_SCRIPT, .x = {start->phase, start->s, start->v},
                     .u = (uint64_t)start->periods, .nlist = n};
    if (n > 0) {
        c.list = xmalloc(sizeof(double) * (size_t)n);
        memcpy(c.list, alpha_eff, sizeof(double) * (size_t)n);
    }
    if (enqueue(e, &c, 1) != 0) {
        free(c.list);
        return -1;
    }
    return 0;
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
