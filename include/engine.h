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
 */
#ifndef RATTLE_ENGINE_H
#define RATTLE_ENGINE_H

#include <stdint.h>

#include "attr.h"
#include "model.h"

#define ENGINE_CHUNK 64              /* impacts per chunk when flat out */
#define ENGINE_SPEED_MAX 0.0         /* speed value meaning "flat out" */
#define ENGINE_LABEL_UNKNOWN (-10)   /* attractors not known yet */
#define ENGINE_LABEL_NONE (-1)       /* not near any known attractor */

struct engine_config {
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
    double speed;        /* impacts per second, ENGINE_SPEED_MAX = flat out */
    int paused;          /* start paused */
    int ring_capacity;   /* impacts kept for the views (default 1 << 16) */
    int find_attractors; /* run attr_find on parameter changes (default 1) */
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
    ENGINE_QUIT          /* used by engine_destroy */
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
};

struct engine;

/* Starts the engine thread.  NULL (with a message in *err if non-NULL) on
 * bad config.  The engine is freed by engine_destroy. */
struct engine *engine_create(const struct engine_config *cfg, const char **err);
void engine_destroy(struct engine *e);

int engine_send(struct engine *e, const struct engine_cmd *cmd);

/* Readable (one byte per publication, drained by engine_sync) when new data
 * was published. */
int engine_wake_fd(const struct engine *e);

/* Allocates v's ring with capacity cap (>= 1) and zeroes the rest. */
void engine_view_init(struct engine_view *v, int cap);
void engine_view_free(struct engine_view *v);

/* Copies what changed since v's generation.  Returns 1 if anything changed,
 * 0 if not. */
int engine_sync(struct engine *e, struct engine_view *v);

/* Blocks until the engine has applied every command sent so far and
 * published (for tests and for --frames runs). */
void engine_barrier(struct engine *e);

#endif
