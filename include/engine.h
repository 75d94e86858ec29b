/* engine: the live trajectory of the explorer, on its own thread
 * (shared/DESIGN.md "The live engine and the screen").  Sources in
 * src/engine/: config.c (defaults and checks), loop.c (the thread, the
 * command queue, the barrier, pacing), publish.c (ring, histogram,
 * engine_sync), worker.c (the newest-request worker) and jobs.c (its two
 * jobs: the attractors, the basin grid), step.c (engine_step, the only
 * per-impact path, also used by the TUI's replay).
 *
 * OWNERSHIP.  engine_create starts one thread that owns a trajectory
 * (struct engine_traj below) and advances it in chunks of ENGINE_CHUNK
 * impacts.  Nobody else touches it.  The UI talks to it only through
 * commands (engine_send) and reads only its own copy (engine_sync).
 *
 * DETERMINISM.  The orbit is orbit_init(p, sigma, seed, stream 0, s0, v0,
 * tau0, lyapunov 1) (orbit.h): the impacts published for a (parameters,
 * seed, initial condition) are bit for bit those of orbit_advance on such
 * an orbit, whatever the speed, the pauses, the clears or how often the UI
 * syncs.  Commands take effect between chunks.  Labels, residences and
 * basin labels depend on when the attractors and the basin grid arrive
 * from the worker threads; the trajectory itself never does.
 *
 * COMMANDS.  struct engine_cmd through engine_send: a bounded queue
 * (ENGINE_QUEUE_CAP), never blocks, applied in order between chunks.  A
 * step is an ordering point: commands after it wait until its impacts ran.
 * engine_send_batch queues several commands as ONE CHANGE: all or none,
 * applied together between the same two chunks, and together they begin
 * at most one epoch (a preset's alpha, sigma and initial condition; the
 * commands of one key press).  Commands sent by separate engine_send
 * calls are separate changes, each with its own epoch, however close
 * together they arrive: the epochs depend on the calls, never on timing.
 *
 * EPOCHS.  A change of alpha, beta, gamma, r or sigma continues the
 * trajectory from its current state; seed, initial condition and reset
 * restart it from the initial condition.  All of them, and the start of a
 * sigma ramp, begin a new EPOCH (one per change: a batch begins at most
 * one): impact numbers (engine_impact.n) count from 1 again, the Lyapunov
 * estimates start from a fresh QR frame, the density histogram and the hop
 * tracker start empty.  The published ring
 * is NOT emptied (impacts carry their epoch, so views mark the change);
 * ENGINE_CLEAR empties ring and histogram without touching the trajectory.
 * Setting alpha, beta, gamma, r or sigma to the value it already has is
 * not a change: no epoch, the counts go on (a sigma while a ramp runs
 * still stops the ramp and begins one).
 *
 * LABELS.  When alpha, beta, gamma or r change, the attractors of the new
 * parameters are found on a worker thread (attr_find with seed 1,
 * engine_config.attr_samples samples of at most attr_max_impacts impacts,
 * attr.h defaults otherwise); only the newest request is computed and a
 * result for parameters that changed meanwhile is dropped.  Sigma, seed,
 * ic and reset keep the attractors (they are those of the noiseless map).
 * Until they are known every impact has label ENGINE_LABEL_UNKNOWN; then
 * the index of the periodic attractor with a cycle point on the same wall
 * within the label tolerance in max(|dv|, |dphase|) (attr_proximity), or
 * ENGINE_LABEL_NONE.  The tolerance is engine_config.label_tol (default
 * ENGINE_LABEL_TOL = 0.1 = HOP_DEFAULT_TOL, the rule of `rattle hop`;
 * measured at alpha 1.985, sigma 0.005 it labels ~100% of the impacts,
 * 1e-3 only 1.6%; at sigma 0.01 87% against 0.4%), lowered to
 * ENGINE_TOL_MARGIN times hop_max_tol of the set when the attractors are
 * closer than that, so a label never depends on their order.
 *
 * HOP STATISTICS AND RESIDENCE.  While the attractors are known every
 * label feeds a hop tracker (hop.h; tolerance as above, confirmation
 * engine_config.hop_confirm, default HOP_DEFAULT_CONFIRM = 10), restarted at
 * each epoch and when a new attractor set arrives.  engine_impact.residence
 * is the tracker's classification just after the impact was fed: the
 * attractor of the open stay, HOP_NONE (-1) for transient, or
 * ENGINE_LABEL_UNKNOWN before the attractors are known.  It is not revised
 * later: a stay is confirmed K impacts after it began and ends up to K
 * impacts before the tracker notices, so the first and last K impacts of a
 * residence show the previous classification.
 *
 * BASIN LABEL.  Once the attractors are known a second worker, at the
 * lowest scheduling priority, fills a hop_grid (hop.h) of the impact
 * section with basin_hop_grid_fill (basin.h: coarse first, with the basin
 * memo from 256 cells per side on): engine_config.basin_grid cells per side and wall (default
 * ENGINE_BASIN_GRID = 256: 2 x 256 x 256 cells over |v| <= ENGINE_BASIN_VMAX,
 * about 5 CPU-seconds at the paper's parameters) on
 * basin_threads threads (default 1).  A change of alpha, beta, gamma or r
 * cancels it; a paused engine holds it.  Until it is complete every impact
 * has basin ENGINE_BASIN_UNKNOWN, then hop_grid_lookup of its pre-impact
 * state: an attractor index or ENGINE_BASIN_UNCERTAIN.  basin_grid = -1: no
 * grid.  hop_off = 1: no hop tracking and no basin labels (residence
 * ENGINE_LABEL_UNKNOWN, basin ENGINE_BASIN_UNKNOWN), for the benchmark of
 * their cost.
 *
 * SIGMA RAMP.  ENGINE_SET_RAMP with x[0] = rate > 0 (sigma per impact, at
 * most ENGINE_RAMP_RATE_MAX) and x[1] = ceiling (0: ENGINE_RAMP_CEILING)
 * starts one epoch, and the flight ending at impact k of the ramp (k = 1,
 * 2, ...) has sigma = min(ceiling, sigma0 + rate k), sigma0 the sigma at
 * the start: deterministic per impact, not per second.  At the ceiling the
 * ramp ends and sigma stays there; x[0] = 0 stops it where it is (same
 * epoch); any command that starts an epoch stops it too.  A start with
 * sigma0 >= ceiling does nothing (but is counted in ramp_starts).
 *
 * SCRIPTED NOISE.  engine_script(e, start, alpha_eff, n) queues a
 * command that puts the trajectory at the pre-impact state *start (a map
 * state: phase in [0, 2 pi), s 0 or -1, as row 0 of a `rattle orbit` CSV)
 * in a new epoch (any ramp stops), and then flies flight k = 1 .. n of
 * that epoch with alpha_eff[k-1] exactly instead of alpha (1 + sigma p_k):
 * impact k is map_step(p, alpha_eff[k-1], impact k-1) bit for bit, the
 * impacts `rattle orbit --replay` prints for a witness whose rows 1..n
 * carry these alpha_eff.  After the n-th the engine goes on with the
 * normal noise at sigma (a scripted flight still draws its p_k and
 * ignores it, so the stream goes on as it would have).  Parameters, sigma, seed and attractors
 * are unchanged; a seed, ic or reset, or another script, drops what is left
 * of the list.  The start itself is not published (impact 1 of the epoch
 * is the end of the first scripted flight).
 *
 * TRANSIENT.  The first engine_config.transient impacts of every epoch
 * (default ENGINE_TRANSIENT = 1000; -1: none) are the TRANSIENT: the orbit
 * is still on its way to an attractor (from the default initial condition
 * at alpha 1.985, sigma 0, it wanders over the section for a few hundred
 * impacts before it settles on A).  They are published (marked
 * engine_impact.transient) but kept out of the statistics: they have bin
 * ENGINE_BIN_TRANSIENT and are counted in no histogram cell (nor in
 * hist_total or hist_outside), their lyap[] are NaN, and the Lyapunov
 * estimates and the identity start from a fresh QR frame after impact
 * `transient` of the epoch (status.lyap and status.identity NaN until the
 * first impact after it).  status.transient is the length in use and
 * status.transient_over says that the epoch is past it.  The hop tracker
 * is not affected (it has its own notion of transient, HOP_NONE).
 *
 * DENSITY HISTOGRAM.  Per epoch after its transient, the impact section on ENGINE_HIST_W x
 * ENGINE_HIST_H bins: column ix = floor(tau_mod / 2pi * W), row iy =
 * floor((v - vmin) / (vmax - vmin) * H) (row 0 the lowest v), counts in
 * hist[iy * W + ix].  The v range is engine_config.hist_vmin / hist_vmax
 * (default [-2.5, 2.5], which holds the section for alpha in [1.5, 2.5] at
 * the paper's beta, gamma, r); impacts outside it count in hist_outside.
 * engine_set_hist_range changes it (and empties the histogram).
 *
 * PUBLISHING.  The engine stages impacts privately and publishes at most
 * every ENGINE_PUBLISH_INTERVAL seconds (and before it sleeps, after
 * commands, after a step), under one short lock, bumping a generation.  A
 * publication that follows a drain writes one byte to a pipe
 * (engine_wake_fd; both ends O_NONBLOCK and close-on-exec), so the UI can
 * sleep in poll() until something changed.  engine_sync copies only what
 * changed: the status (one struct), the impacts published since the view's
 * last sync, the histogram and the attractors when their generation moved.
 *
 * SPEED.  ENGINE_SPEED_MAX means flat out; otherwise the engine paces
 * itself to that many impacts per second (at least ENGINE_SPEED_MIN).
 * Paused, it sleeps on a condition variable: ~0% CPU.
 *
 * THREADS AND SIGNALS.  The engine's threads block every signal; only the
 * caller's threads handle them.  engine_send, engine_sync and engine_barrier
 * may be called from any thread (each struct engine_view by one thread at a
 * time).
 */
#ifndef RATTLE_ENGINE_H
#define RATTLE_ENGINE_H

#include <stdint.h>

#include "attr.h"
#include "hop.h"
#include "model.h"
#include "orbit.h"

/* ---------------------------------------------------------------- limits */

#define ENGINE_CHUNK 64              /* impacts per chunk when flat out */
#define ENGINE_QUEUE_CAP 256         /* commands waiting at most; then engine_send says -1 */
#define ENGINE_RING_DEFAULT (1 << 16) /* impacts kept for the views */
#define ENGINE_PUBLISH_INTERVAL 0.002 /* s: publish at most this often when flat out */
#define ENGINE_SPEED_MAX 0.0         /* speed value meaning "flat out" */
#define ENGINE_SPEED_MIN 1.0         /* paced speeds below this are raised to it */

/* labels */
#define ENGINE_LABEL_UNKNOWN (-10)   /* attractors not known yet */
#define ENGINE_LABEL_NONE (-1)       /* not near any known attractor */
#define ENGINE_LABEL_TOL 0.1         /* default proximity tolerance (hop.h) */
#define ENGINE_TOL_MARGIN 0.9        /* tolerance <= this x hop_max_tol of the set */
#define ENGINE_ATTR_SAMPLES 200      /* attr_find samples on a parameter change */
#define ENGINE_ATTR_MAX_IMPACTS 5000 /* attr_find budget per sample */

/* basin labels */
#define ENGINE_BASIN_GRID 256        /* basin grid cells per side and wall */
#define ENGINE_BASIN_VMAX 2.5        /* the grid covers |v| <= this */
#define ENGINE_BASIN_MAX_IMPACTS 3000 /* classification budget per grid cell */
#define ENGINE_BASIN_UNKNOWN (-10)   /* no grid (yet) */
#define ENGINE_BASIN_UNCERTAIN HOP_BASIN_UNCERTAIN /* the grid cannot tell */

/* sigma ramp */
#define ENGINE_RAMP_RATE 1e-8        /* default ramp rate, sigma per impact */
#define ENGINE_RAMP_RATE_MAX 1e-3    /* largest accepted ramp rate */
#define ENGINE_RAMP_CEILING 0.04     /* default ramp ceiling */

/* scripted noise */
#define ENGINE_SCRIPT_MAX 1000000    /* longest alpha_eff list of engine_script */

/* density histogram */
#define ENGINE_HIST_W 256            /* columns: tau_mod in [0, 2pi) */
#define ENGINE_HIST_H 128            /* rows: v in [hist_vmin, hist_vmax) */
#define ENGINE_HIST_VMIN (-2.5)
#define ENGINE_HIST_VMAX 2.5
#define ENGINE_BIN_OUTSIDE UINT32_MAX /* engine_step's bin of an impact outside the v range */
#define ENGINE_BIN_TRANSIENT (UINT32_MAX - 1) /* engine_step's bin of a transient impact */

/* transient */
#define ENGINE_TRANSIENT 1000        /* impacts left out of the statistics per epoch */
#define ENGINE_TRANSIENT_MAX 1000000000 /* largest accepted transient */

/* ---------------------------------------------------------------- config */

/* engine_default_config fills every field; in the others a zero means the
 * default (both hist bounds zero: the default range). */
struct engine_config {
    /* the trajectory */
    struct model_params p;
    double sigma;                /* 0 <= sigma < 1 */
    uint64_t seed;
    double s0, v0, tau0;         /* initial condition, -1 <= s0 <= 0 */
    /* running */
    double speed;                /* impacts per second, ENGINE_SPEED_MAX = flat out */
    int paused;                  /* start paused */
    int ring_capacity;           /* impacts kept for the views (ENGINE_RING_DEFAULT) */
    /* labels and hop tracking */
    int find_attractors;         /* run attr_find on parameter changes (default 1) */
    int attr_samples;            /* ENGINE_ATTR_SAMPLES */
    int attr_max_impacts;        /* ENGINE_ATTR_MAX_IMPACTS */
    double label_tol;            /* ENGINE_LABEL_TOL, in (0, 1] */
    int hop_confirm;             /* HOP_DEFAULT_CONFIRM: impacts confirming a stay */
    int hop_off;                 /* 1: no hop tracking, no basin labels (benchmarks) */
    int basin_grid;              /* ENGINE_BASIN_GRID cells per side and wall; -1: no grid */
    int basin_threads;           /* workers filling the grid (default 1) */
    /* density histogram */
    double hist_vmin, hist_vmax; /* ENGINE_HIST_VMIN, ENGINE_HIST_VMAX */
    /* statistics */
    int64_t transient;           /* ENGINE_TRANSIENT impacts per epoch; -1: none */
};

/* Every field at its default: the paper's parameters, sigma 0, seed 1, the
 * initial condition MODEL_DEFAULT_S0/V0/TAU0 (model.h), flat out. */
void engine_default_config(struct engine_config *cfg);

/* Replaces the zeros of *cfg by the defaults and checks it.  Returns 0, or
 * -1 with a static message in *why (if non-NULL). */
int engine_config_check(struct engine_config *cfg, const char **why);

/* The ring capacity an engine made from cfg has (cfg->ring_capacity, or
 * the default for 0): a view of this size sees everything the engine keeps. */
int engine_ring_capacity(const struct engine_config *cfg);

/* The attr_find settings the engine uses for cfg's attractors. */
struct attr_config engine_attr_config(const struct engine_config *cfg);

/* -------------------------------------------------------------- commands */

enum engine_cmd_kind {
    ENGINE_SET_ALPHA, ENGINE_SET_BETA, ENGINE_SET_GAMMA, ENGINE_SET_R, /* x[0] */
    ENGINE_SET_SIGMA,    /* x[0] */
    ENGINE_SET_SEED,     /* u; restarts from the initial condition */
    ENGINE_SET_IC,       /* x[0] = s0, x[1] = v0, x[2] = tau0; restarts there */
    ENGINE_RESET,        /* restart from the initial condition, same seed */
    ENGINE_SET_RAMP,     /* x[0] rate per impact (0: stop), x[1] ceiling (0: default) */
    ENGINE_PAUSE, ENGINE_RESUME, ENGINE_TOGGLE_PAUSE,
    ENGINE_STEP,         /* pauses, then runs u impacts (u = 0: one) */
    ENGINE_SET_SPEED,    /* x[0] impacts per second, ENGINE_SPEED_MAX flat out */
    ENGINE_CLEAR,        /* empty the published ring and histogram */
    ENGINE_SET_TRANSIENT, /* u impacts of each epoch kept out of the statistics (0: none,
                           * <= ENGINE_TRANSIENT_MAX); a new epoch unless unchanged */
    ENGINE_QUIT          /* stops the thread (engine_destroy still frees the engine) */
};

struct engine_cmd {
    enum engine_cmd_kind kind;
    double x[3];
    uint64_t u;
};

/* ------------------------------------------------------- what is published */

/* One impact. */
struct engine_impact {
    uint64_t n;          /* impact number in its epoch, from 1 */
    uint32_t epoch;
    int8_t wall;         /* 0 or -1 */
    int8_t stuck;        /* the flight included a sticking phase */
    int16_t label;       /* attractor index, ENGINE_LABEL_NONE or _UNKNOWN */
    int16_t basin;       /* attractor index, ENGINE_BASIN_UNCERTAIN or _UNKNOWN */
    int8_t residence;    /* tracker's classification: attractor, HOP_NONE, _LABEL_UNKNOWN */
    int8_t transient;    /* 1: among the first `transient` impacts of its epoch */
    double tau_mod, v;   /* pre-impact state */
    double alpha_eff;    /* alpha of the flight that ended here */
    double sigma;        /* sigma of that flight (the ramp's, if any) */
    double launch_phase, launch_s, launch_v; /* where that flight started */
    double delta;        /* its duration */
    double lyap[2];      /* running Lyapunov estimates after this impact (NaN: transient) */
};

/* The engine's state as of one publication: a view copies it whole. */
struct engine_status {
    /* the trajectory */
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;         /* the initial condition */
    uint32_t epoch;
    uint64_t n;                  /* impacts in this epoch */
    uint64_t total;              /* impacts since the engine started */
    uint64_t stick_count;
    int map_status;              /* enum map_status of the orbit */
    double lyap[2];              /* running estimates (this epoch, after its transient) */
    double identity;             /* 2 ln r - beta <Delta> of the same impacts */
    uint64_t transient;          /* impacts of each epoch left out (0: none) */
    int transient_over;          /* n >= transient: the statistics are running */
    /* running */
    int paused;
    double speed;
    double ips;                  /* measured impacts per second (0 when paused) */
    /* labels and hops */
    double label_tol;            /* the proximity tolerance in use */
    int current_label;           /* label of the newest impact */
    int hop_ready;               /* hop and hop_hist are valid (attractors known) */
    struct hop_stats hop;        /* hop statistics of this epoch */
    uint64_t hop_hist[HOP_MAX_ATTR][HOP_HIST_BINS]; /* completed residences (hop.h) */
    int basin_state;             /* 0 no grid, 1 filling, 2 ready (basin labels valid) */
    uint64_t basin_done, basin_total; /* grid cells filled / all */
    int basin_grid;              /* cells per side and wall of the grid in use */
    /* sigma ramp */
    int ramp_active;
    double ramp_rate, ramp_ceiling, ramp_sigma0; /* of the last ramp started */
    uint32_t ramp_epoch;         /* epoch of the last ramp (0: none yet) */
    uint64_t ramp_starts;        /* ramp starts applied (also those that did nothing) */
};

struct engine_view_sync;         /* engine_sync's bookkeeping (private) */

/* The caller's copy: made by engine_view_init, filled by engine_sync. */
struct engine_view {
    uint64_t generation;         /* changes whenever anything below changes */
    struct engine_status status;
    /* the newest `count` impacts, oldest first at ring[(head + i) % cap] */
    struct engine_impact *ring;
    int cap, count, head;
    uint64_t missed;             /* impacts this view never saw (more than cap per sync) */
    /* the attractors of the current parameters */
    int attr_ready;
    struct attr_set attrs;       /* valid when attr_ready */
    uint64_t attr_generation;    /* changes whenever attrs / attr_ready change */
    /* this epoch's density histogram: hist[iy * ENGINE_HIST_W + ix] */
    uint32_t *hist;
    uint64_t hist_generation;    /* changes whenever hist changes */
    double hist_vmin, hist_vmax;
    uint64_t hist_total;         /* impacts counted in bins */
    uint64_t hist_outside;       /* impacts of the epoch outside the v range */
    uint32_t hist_max;           /* largest bin count */
    struct engine_view_sync *sync;
};

/* ---------------------------------------------------------------- engine */

struct engine;

/* Starts the engine (engine_config_check first).  NULL, with a static
 * message in *err if non-NULL, on bad config or when a thread or the wake
 * pipe cannot be made.  Freed by engine_destroy (NULL is ignored). */
struct engine *engine_create(const struct engine_config *cfg, const char **err);
void engine_destroy(struct engine *e);

/* Queues a command: 0, -1 when the queue is full, -2 for a value the engine
 * would refuse (not queued): alpha < 0, beta <= 0, r outside (0, 1), sigma
 * outside [0, 1), an ic with s0 outside [-1, 0], a negative speed, a ramp
 * rate outside [0, ENGINE_RAMP_RATE_MAX] or ceiling outside [0, 1), a step
 * count above 2^40, any non-finite number, an unknown kind. */
int engine_send(struct engine *e, const struct engine_cmd *cmd);

/* Queues n commands as one change (see COMMANDS): 0; -1, nothing queued,
 * when the queue has no room for all of them; -2, nothing queued, when
 * engine_send would refuse one of them.  A step in the batch ends the
 * change: the commands after it wait for its impacts, as always, and
 * make a new one.  n <= 0: nothing queued, 0. */
int engine_send_batch(struct engine *e, const struct engine_cmd *cmds, int n);

/* Queues a change of the histogram's v range to [vmin, vmax), in order with
 * the commands; it empties the histogram.  Returns as engine_send (-2
 * unless vmin < vmax, both finite). */
int engine_set_hist_range(struct engine *e, double vmin, double vmax);

/* Queues a scripted noise sequence (see SCRIPTED NOISE): the list is
 * copied (the caller keeps its own).  Returns as engine_send: 0, -1 when
 * the queue is full, -2 for a start that is not a map state (non-finite,
 * phase outside [0, 2 pi), s not 0 or -1), n outside [0, ENGINE_SCRIPT_MAX],
 * or an alpha_eff that is not finite and > 0. */
int engine_script(struct engine *e, const struct map_state *start, const double *alpha_eff,
                  int n);

/* Readable when something was published since the last engine_sync. */
int engine_wake_fd(const struct engine *e);

/* Blocks until the engine has applied every command sent so far (steps
 * included) and published. */
void engine_barrier(struct engine *e);

/* -------------------------------------------------------------- the view */

/* Allocates v's ring (cap >= 1; smaller is raised to 1), its histogram and
 * its bookkeeping, zeroes the rest.  engine_view_free frees them. */
void engine_view_init(struct engine_view *v, int cap);
void engine_view_free(struct engine_view *v);

/* Copies what changed since v's last sync.  Returns 1 if anything changed,
 * 0 if not. */
int engine_sync(struct engine *e, struct engine_view *v);

/* ------------------------------------------------- the per-impact path */

/* One trajectory with everything the engine computes per impact: labels,
 * hop tracking, basin labels, the sigma ramp, histogram bins, running
 * Lyapunov estimates.  The engine thread owns one; the TUI's replay
 * (tui_feed.h) runs one on its own thread.  Fields are readable; only the
 * engine_traj_* functions and engine_step change them. */
struct engine_traj {
    struct orbit o;
    uint64_t seed;
    double s0, v0, tau0;
    int alive;                   /* the orbit still runs (MAP_OK / MAP_STUCK) */
    uint32_t epoch;
    uint64_t epoch_start;        /* o.n at the epoch's start */
    uint64_t transient;          /* impacts of each epoch left out of the statistics */
    int in_change;               /* a change is being applied (engine_traj_change) */
    int change_epoch;            /* and it has begun its epoch */
    /* labels: attrs (borrowed) is NULL until the attractors are known */
    const struct attr_set *attrs;
    double label_tol;            /* configured */
    double tol;                  /* in use (label_tol, lowered for close attractors) */
    int last_label;
    int hop_on;                  /* track hops and basins (!hop_off) */
    int hop_confirm;
    struct hop_tracker hop;      /* this epoch's, while attrs */
    const struct hop_grid *grid; /* basin labels (borrowed), or NULL */
    /* sigma ramp */
    int ramp_on;
    double ramp_rate, ramp_ceiling, ramp_sigma0;
    uint64_t ramp_n0;            /* o.n at the ramp's start */
    uint32_t ramp_epoch;
    uint64_t ramp_starts;
    /* scripted noise: flights script_i .. script_n - 1 of the list still to
     * fly (script owned: engine_traj_script, engine_traj_free_script) */
    double *script;
    int script_n, script_i;
    /* histogram bins */
    double hist_vmin, hist_vmax, hist_scale;
};

/* Starts the trajectory of a config that passed engine_config_check, in
 * epoch 0, attractors unknown.  Returns 0, or -1 if orbit_init refuses. */
int engine_traj_init(struct engine_traj *t, const struct engine_config *cfg);

/* The attractors of the current parameters (borrowed until the next call),
 * or NULL when they are not known: sets the tolerance, restarts the hop
 * tracker, forgets the basin grid. */
void engine_traj_set_attrs(struct engine_traj *t, const struct attr_set *set);

/* Runs one impact: fills *x and *bin (histogram cell, ENGINE_BIN_OUTSIDE or
 * ENGINE_BIN_TRANSIENT) and returns 1; returns 0 (nothing filled, t->alive = 0) once the orbit
 * has ended. */
int engine_step(struct engine_traj *t, struct engine_impact *x, uint32_t *bin);

/* Scripted noise on a trajectory (engine_script's effect, for the
 * engine thread and for tests): takes ownership of alpha_eff (malloc'd,
 * n >= 0 values, NULL when n = 0), frees any list left, puts the orbit at
 * *start in a new epoch.  Checks as engine_script are the caller's. */
void engine_traj_script(struct engine_traj *t, const struct map_state *start, double *alpha_eff,
                        int n);
/* Frees what is left of a list (the trajectory's owner calls it at the end). */
void engine_traj_free_script(struct engine_traj *t);

/* Fills the fields of s that the trajectory knows: all but total, paused,
 * speed, ips and the basin grid's. */
void engine_traj_status(const struct engine_traj *t, struct engine_status *s);

/* Appends one impact (and its bin) to v's ring and histogram, as engine_sync
 * would deliver it. */
void engine_view_add(struct engine_view *v, const struct engine_impact *x, uint32_t bin);

#endif
