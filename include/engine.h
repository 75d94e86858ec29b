/* engine: the live trajectory of the explorer, on its own thread
 * (shared/DESIGN.md "The live engine and the screen").
 *
 * OWNERSHIP.  engine_create starts one background thread that owns a
 * struct orbit (orbit.h) and advances it in fixed chunks of ENGINE_CHUNK
 * impacts, so a (parameters, seed, initial condition) gives the same
 * trajectory whatever the frame rate, terminal size or load.  Nobody else
 * touches that state.
 *
 * COMMANDS.  The UI sends struct engine_cmd through engine_send (a bounded
 * queue, never blocks; returns -1 when full).  Commands are applied by the
 * engine between chunks, in order.  A change of alpha, beta, gamma, r,
 * sigma, seed or initial condition, and reset, start a new EPOCH (the
 * trajectory restarts from the initial condition for reset/seed/ic, and
 * continues from the current state for parameter nudges); clear empties the
 * published ring and histograms without changing the trajectory.
 * Setting alpha, beta, gamma, r or sigma to the value it already has is
 * not a change: no epoch, the counts go on (a sigma during a ramp still
 * stops the ramp and starts one).
 *
 * PUBLISHING.  After each chunk (and after each command) the engine
 * publishes, under one short mutex, counters and the newest impacts into a
 * bounded ring, and bumps a generation number; it writes one byte to a pipe
 * (engine_wake_fd) so the UI can sleep in poll() until something changed.
 * engine_sync copies what changed since the caller's last sync into the
 * caller's struct engine_view (only the new impacts are copied).
 *
 * SPEED.  ENGINE_SPEED_MAX means flat out; otherwise the engine paces
 * itself to that many impacts per second (down to 1 per second).  While
 * paused it sleeps on a condition variable: ~0% CPU.
 *
 * LABELS.  When the parameters change, the attractors of the new
 * parameters are found on a separate worker (attr_find, attr.h); until then
 * impacts carry the label ENGINE_LABEL_UNKNOWN, then the index of the
 * attractor whose cycle the impact is near (attr_proximity), or
 * ENGINE_LABEL_NONE.
 *
 * ---- Additions by the engine implementation (compatible: nothing above
 * ---- was changed or removed) ----
 *
 * DETERMINISM.  The orbit is orbit_init(p, sigma, seed, stream 0, s0, v0,
 * tau0, lyapunov 1): the impacts published for a (parameters, seed, ic) are
 * bit for bit those of orbit_advance on such an orbit, whatever the speed,
 * the pauses, the clears or how often the UI syncs.  Commands that change
 * the trajectory take effect between chunks.
 *
 * EPOCHS.  Each epoch restarts the impact numbering (engine_impact.n counts
 * from 1 in the epoch), the running Lyapunov estimates (a fresh QR frame:
 * the orbit's lyap is re-initialised) and the density histogram.  The
 * published ring is NOT emptied by a new epoch (impacts carry their epoch,
 * so views can mark the change); ENGINE_CLEAR empties it.  Sigma changes
 * start an epoch but keep the attractors (they are those of the noiseless
 * map); seed, ic and reset restart the orbit from the initial condition.
 *
 * LABEL TOLERANCE.  An impact is labelled with attractor k when a point of
 * k's cycle on the same wall is within the tolerance in max(|dv|, |dphase|)
 * (attr_proximity).  The tolerance is engine_config.label_tol (default
 * ENGINE_LABEL_TOL = 0.1, hop.h's HOP_DEFAULT_TOL, so that noisy orbits
 * are labelled by the same rule as `rattle hop`; measured on the engine at
 * alpha 1.985, sigma 0.005: tolerance 0.1 labels ~100% of the impacts,
 * 1e-3 only 1.6%; at sigma 0.01: 87% against 0.4%), lowered to ENGINE_TOL_MARGIN times half the smallest
 * distance between two attractors' cycle points (hop_max_tol) when the
 * attractors are closer than that, so a label never depends on their
 * order; engine_view.label_tol is the value in use.  The
 * attractors are found with attr_find at the current alpha, beta, gamma,
 * r, seed 1, ENGINE_ATTR_SAMPLES samples of at most ENGINE_ATTR_MAX_IMPACTS
 * impacts each (attr.h defaults otherwise), on a second worker thread; a
 * result for parameters that have changed meanwhile is dropped, and only
 * the newest request is computed (requests coalesce).
 *
 * PUBLISHING RATE.  While running, the engine appends impacts to a private
 * staging buffer and publishes at most every ENGINE_PUBLISH_INTERVAL
 * seconds (and whenever it is about to sleep, after commands, after a
 * step), so per-impact bookkeeping takes no lock.  The wake pipe gets one
 * byte per publication that follows a drain (engine_sync drains it), so
 * the pipe never fills; both ends are O_NONBLOCK and close-on-exec.
 *
 * DENSITY HISTOGRAM.  Per epoch, the impact section is binned on an
 * ENGINE_HIST_W x ENGINE_HIST_H grid: column ix = floor(tau_mod / 2pi * W),
 * row iy = floor((v - vmin) / (vmax - vmin) * H) (row 0 is the lowest v),
 * counts in hist[iy * W + ix].  The v range is engine_config.hist_vmin /
 * hist_vmax (default [-2.5, 2.5], which holds the section for alpha in
 * [1.5, 2.5] at the paper's beta, gamma, r); impacts outside it are
 * counted in hist_outside.  engine_set_hist_range changes the range (and
 * empties the histogram).  engine_sync copies the histogram (W*H*4 bytes)
 * only when its generation changed.
 *
 * HOP STATISTICS.  While the attractors are known, every impact's label
 * feeds a hop tracker (hop.h: tolerance as above, confirmation
 * engine_config.hop_confirm, default HOP_DEFAULT_CONFIRM = 10 impacts),
 * restarted at each epoch and when a new attractor set arrives;
 * engine_view.hop is its hop_summary (with this epoch's Lyapunov estimate),
 * valid when hop_ready.  It counts the impacts since that restart.
 *
 * ---- Additions of issue 5 (basin labels, residence, sigma ramp;
 * ---- compatible: nothing above was changed) ----
 *
 * BASIN LABEL PER IMPACT.  Once the attractors of the current parameters
 * are known, a third thread (the grid worker, niced to the lowest priority
 * so the trajectory and the UI keep their cores) fills a hop_grid (hop.h)
 * of the impact section: engine_config.basin_grid cells per side and wall
 * (default ENGINE_BASIN_GRID = 256, so 2 x 256 x 256 cells over |v| <=
 * ENGINE_BASIN_VMAX, about 30 CPU-seconds at the paper's parameters, on
 * basin_threads workers, default 1), with hopsweep_grid_fill.  A parameter
 * change (alpha, beta, gamma, r) cancels it; sigma, seed, ic and reset do
 * not (the basins are those of the noiseless map).  Until the grid is
 * complete every impact carries basin = ENGINE_BASIN_UNKNOWN; then
 * hop_grid_lookup of its pre-impact state: an attractor index, or
 * ENGINE_BASIN_UNCERTAIN (= HOP_BASIN_UNCERTAIN: a boundary cell, outside
 * the v range, a centre that reached no attractor).  engine_view.basin_state
 * and basin_done / basin_total show the fill.  basin_grid = -1: no grid.
 *
 * RESIDENCE PER IMPACT.  engine_impact.residence is the hop tracker's
 * CURRENT classification just after the impact was fed: the attractor of
 * the open stay (hop.h), HOP_NONE (-1) for transient, ENGINE_LABEL_UNKNOWN
 * before the attractors are known.  It is not revised later: a stay is
 * confirmed K impacts after it began, and ends at its last labelled impact
 * up to K impacts before the tracker notices, so the first and last K
 * impacts of a residence show as the previous classification.
 *
 * SIGMA RAMP.  ENGINE_SET_RAMP with x[0] = rate > 0 (sigma per impact,
 * at most ENGINE_RAMP_RATE_MAX) and x[1] = ceiling (0: ENGINE_RAMP_CEILING)
 * starts ONE new epoch (the ramp epoch) and from then on the flight that
 * ends at impact k of the ramp (k = 1, 2, ...) has sigma = min(ceiling,
 * sigma0 + rate k), sigma0 the sigma in force at the start: no epoch per
 * increment, deterministic per impact (not per second).  At the ceiling
 * the ramp ends and sigma stays there.  x[0] = 0 stops it (sigma stays
 * where it is, same epoch); any command that starts an epoch (a manual
 * sigma, alpha ..., seed, ic, reset) stops it too.  Each impact carries
 * the sigma of its flight (engine_impact.sigma); engine_view.ramp_* show
 * the ramp.  A start with sigma0 >= ceiling does nothing.
 *
 * HOP TRACKING OFF.  engine_config.hop_off = 1 feeds no hop tracker and
 * looks up no basin (for the benchmark of their cost; residence is then
 * ENGINE_LABEL_UNKNOWN and basin ENGINE_BASIN_UNKNOWN).
 *
 * THREADS AND SIGNALS.  The engine thread and the attractor worker block
 * every signal; only the UI's thread handles them.  engine_send, engine_sync
 * and engine_barrier may be called from any thread (each view struct by one
 * thread at a time).
 */
#ifndef RATTLE_ENGINE_H
#define RATTLE_ENGINE_H

#include <stdint.h>

#include "attr.h"
#include "hop.h"
#include "model.h"

#define ENGINE_CHUNK 64              /* impacts per chunk when flat out */
#define ENGINE_SPEED_MAX 0.0         /* speed value meaning "flat out" */
#define ENGINE_LABEL_UNKNOWN (-10)   /* attractors not known yet */
#define ENGINE_LABEL_NONE (-1)       /* not near any known attractor */

/* Additions (see the comment above). */
#define ENGINE_QUEUE_CAP 256         /* commands waiting at most; then engine_send says -1 */
#define ENGINE_LABEL_TOL 0.1         /* default proximity tolerance for labels (hop.h) */
#define ENGINE_TOL_MARGIN 0.9        /* tolerance <= this x hop_max_tol of the set */
#define ENGINE_ATTR_SAMPLES 200      /* attr_find samples on a parameter change */
#define ENGINE_ATTR_MAX_IMPACTS 5000 /* attr_find budget per sample */
#define ENGINE_PUBLISH_INTERVAL 0.002 /* s: publish at most this often when flat out */
#define ENGINE_HIST_W 256            /* density histogram columns (tau_mod in [0, 2pi)) */
#define ENGINE_HIST_H 128            /* density histogram rows (v in [hist_vmin, hist_vmax)) */
#define ENGINE_HIST_VMIN (-2.5)
#define ENGINE_HIST_VMAX 2.5
#define ENGINE_SPEED_MIN 1.0         /* paced speeds below this are raised to it */

/* Additions of issue 5 (see BASIN LABEL PER IMPACT, SIGMA RAMP). */
#define ENGINE_BASIN_GRID 256        /* basin grid cells per side and wall */
#define ENGINE_BASIN_VMAX 2.5        /* grid covers |v| <= this */
#define ENGINE_BASIN_MAX_IMPACTS 3000 /* classification budget per grid cell */
#define ENGINE_BASIN_UNKNOWN (-10)   /* no grid (yet): basin label unknown */
#define ENGINE_BASIN_UNCERTAIN HOP_BASIN_UNCERTAIN /* the grid cannot tell */
#define ENGINE_RAMP_RATE 1e-8        /* default ramp rate, sigma per impact */
#define ENGINE_RAMP_RATE_MAX 1e-3    /* largest accepted ramp rate */
#define ENGINE_RAMP_CEILING 0.04     /* default ramp ceiling */

struct engine_config {
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
    double speed;        /* impacts per second, ENGINE_SPEED_MAX = flat out */
    int paused;          /* start paused */
    int ring_capacity;   /* impacts kept for the views (default 1 << 16) */
    int find_attractors; /* run attr_find on parameter changes (default 1) */
    /* additions; engine_default_config sets them, and a zero means the default */
    double label_tol;    /* ENGINE_LABEL_TOL */
    double hist_vmin, hist_vmax; /* ENGINE_HIST_VMIN, ENGINE_HIST_VMAX (both 0: default) */
    int attr_samples;    /* ENGINE_ATTR_SAMPLES */
    int attr_max_impacts; /* ENGINE_ATTR_MAX_IMPACTS */
    int hop_confirm;     /* HOP_DEFAULT_CONFIRM: impacts confirming a stay (hop.h) */
    /* additions of issue 5 (zero means the default) */
    int basin_grid;      /* ENGINE_BASIN_GRID cells per side and wall; -1: no grid */
    int basin_threads;   /* workers filling the grid (default 1) */
    int hop_off;         /* 1: no hop tracking, no basin labels (benchmarks) */
};

void engine_default_config(struct engine_config *cfg);

enum engine_cmd_kind {
    ENGINE_SET_ALPHA, ENGINE_SET_BETA, ENGINE_SET_GAMMA, ENGINE_SET_R,
    ENGINE_SET_SIGMA,    /* x[0] */
    ENGINE_SET_SEED,     /* u */
    ENGINE_SET_IC,       /* x[0] = s0, x[1] = v0, x[2] = tau0; restarts there */
    ENGINE_PAUSE, ENGINE_RESUME, ENGINE_TOGGLE_PAUSE,
    ENGINE_STEP,         /* one impact (pauses first) */
    ENGINE_RESET,        /* restart from the initial condition, same seed */
    ENGINE_CLEAR,        /* empty the published ring and histograms */
    ENGINE_SET_SPEED,    /* x[0] impacts per second, ENGINE_SPEED_MAX flat out */
    ENGINE_QUIT,         /* used by engine_destroy */
    ENGINE_SET_RAMP      /* (addition) x[0] rate per impact (0: stop), x[1] ceiling (0: default) */
};

struct engine_cmd {
    enum engine_cmd_kind kind;
    double x[3];
    uint64_t u;
};

/* One published impact. */
struct engine_impact {
    uint64_t n;          /* impact number since the epoch's start */
    uint32_t epoch;
    int8_t wall;         /* 0 or -1 */
    int8_t stuck;
    int16_t label;       /* attractor index, ENGINE_LABEL_NONE or _UNKNOWN */
    double tau_mod, v;   /* pre-impact state */
    double alpha_eff;    /* alpha of the flight that ended here */
    double launch_phase, launch_s, launch_v; /* the flight that ended here */
    double delta;        /* its duration */
    double lyap[2];      /* running Lyapunov estimates after this impact */
    /* additions of issue 5 */
    int16_t basin;       /* basin label: attractor index, ENGINE_BASIN_UNCERTAIN or _UNKNOWN */
    int8_t residence;    /* tracker's classification now: attractor, HOP_NONE, _LABEL_UNKNOWN */
    double sigma;        /* sigma of the flight that ended here (the ramp's, if any) */
};

/* The UI's copy (owned and allocated by the caller via engine_view_init). */
struct engine_view {
    uint64_t generation;
    /* status */
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
    int paused;
    double speed;
    uint32_t epoch;
    uint64_t n;              /* impacts in this epoch */
    uint64_t total;          /* impacts since the engine started */
    uint64_t stick_count;
    double ips;              /* measured impacts per second */
    double lyap[2];          /* running estimates (this epoch) */
    double identity;         /* 2 ln r - beta <Delta> of this epoch */
    int status;              /* enum map_status of the orbit */
    int attr_ready;          /* attractors of the current parameters known */
    struct attr_set attrs;   /* valid when attr_ready */
    int current_label;       /* label of the newest impact */
    /* the ring: the newest `count` impacts, oldest first at ring[(head + i) % cap] */
    struct engine_impact *ring;
    int cap, count, head;
    /* additions */
    double label_tol;        /* the proximity tolerance of the labels in use */
    int hop_ready;           /* hop is valid (the attractors are known) */
    struct hop_stats hop;    /* hop statistics of this epoch (see HOP STATISTICS) */
    uint64_t attr_generation; /* changes whenever attrs / attr_ready change */
    uint64_t missed;         /* impacts this view never saw (more than cap per sync) */
    /* density histogram of this epoch (allocated by engine_view_init):
     * hist[iy * ENGINE_HIST_W + ix], see the comment at the top */
    uint32_t *hist;
    uint64_t hist_generation; /* changes whenever hist changes */
    double hist_vmin, hist_vmax;
    uint64_t hist_total;     /* impacts counted in bins */
    uint64_t hist_outside;   /* impacts of the epoch outside the v range */
    uint32_t hist_max;       /* largest bin count */
    /* engine bookkeeping, not for views: impacts published before the
     * newest one copied (all time), and the clear count seen */
    uint64_t sync_seq, sync_clears;
    /* additions of issue 5 */
    int ramp_active;         /* a sigma ramp is running */
    double ramp_rate, ramp_ceiling, ramp_sigma0; /* of the last ramp started */
    uint32_t ramp_epoch;     /* epoch of the last ramp (0: none yet) */
    uint64_t ramp_starts;    /* ramp start commands applied so far (also those that did nothing) */
    int basin_state;         /* 0 no grid, 1 filling, 2 ready (labels valid) */
    uint64_t basin_done, basin_total; /* grid cells filled / all */
    int basin_grid;          /* cells per side and wall of the grid in use */
    /* the tracker's completed-residence histograms (hop.h "HISTOGRAM"),
     * [attractor][log bin], valid when hop_ready */
    uint64_t hop_hist[HOP_MAX_ATTR][HOP_HIST_BINS];
};

struct engine;

/* Starts the engine thread.  NULL (with a message in *err if non-NULL) on
 * bad config.  The engine is freed by engine_destroy. */
struct engine *engine_create(const struct engine_config *cfg, const char **err);
void engine_destroy(struct engine *e);

/* Returns 0 when queued, -1 when the queue is full (ENGINE_QUEUE_CAP), and
 * (addition) -2 for a value the engine would refuse, which is not queued:
 * alpha < 0, beta <= 0, 0 < r < 1 violated, sigma outside [0, 1), an ic
 * with s0 outside [-1, 0], a negative speed, an empty histogram range, any
 * non-finite number, an unknown kind.  (ENGINE_QUIT sent here stops the
 * thread; engine_destroy is still needed to free the engine.) */
int engine_send(struct engine *e, const struct engine_cmd *cmd);

/* (Addition.)  Queues a change of the histogram's v range to [vmin, vmax)
 * (a command like the others, in order; empties the histogram).  Returns
 * as engine_send: 0, -1 queue full, -2 unless vmin < vmax, both finite.
 * (A function rather than a new enum value, so that switches over
 * enum engine_cmd_kind stay exhaustive.) */
int engine_set_hist_range(struct engine *e, double vmin, double vmax);

/* Readable (one byte per publication, drained by engine_sync) when new data
 * was published. */
int engine_wake_fd(const struct engine *e);

/* Allocates v's ring with capacity cap (>= 1) and zeroes the rest
 * (addition: also allocates the histogram, zeroed).  engine_view_free frees both. */
void engine_view_init(struct engine_view *v, int cap);
void engine_view_free(struct engine_view *v);

/* Copies what changed since v's generation.  Returns 1 if anything changed,
 * 0 if not. */
int engine_sync(struct engine *e, struct engine_view *v);

/* Blocks until the engine has applied every command sent so far and
 * published (for tests and for --frames runs). */
void engine_barrier(struct engine *e);

/* (Addition, for tests.)  hold = 1: after its current chunk the engine
 * stops advancing and stops taking commands (so the queue can fill);
 * hold = 0 releases it.  engine_barrier must not be called while held. */
void engine_test_hold(struct engine *e, int hold);

#endif
