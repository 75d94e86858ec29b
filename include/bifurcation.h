/* bifurcation: the bifurcation diagram tau_n mod 2pi against alpha (the
 * paper's Fig. 2), as a job on the worker pool (jobs.h), shared by
 * `rattle bifurcation` and the explorer's bifurcation view.
 *
 * COLUMNS.  Column i has alpha_i = alpha_lo + (alpha_hi - alpha_lo) i /
 * (columns - 1) (alpha_lo alone when columns = 1), so both ends are
 * computed.  A column runs one orbit (orbit.h: beta, gamma, r, sigma of the
 * config, rng stream i of the seed), discards `transient` impacts, then
 * records `points` impacts: tau mod 2pi, the pre-impact velocity v and the
 * wall (0 or -1).  It starts from the initial condition (s0, v0, tau0)
 * (BIF_INDEPENDENT, the default), or, when following the attractor, from
 * the previous column's last pre-impact state (BIF_FOLLOW_UP sweeps alpha
 * upwards, BIF_FOLLOW_DOWN downwards; the first column of the sweep starts
 * from the initial condition, and so does any column after one whose orbit
 * ended).  Following makes the columns sequential (one thread); independent
 * columns run in parallel, and the results never depend on the thread count
 * (each column is a pure function of the config and its index).
 *
 * CLASSIFICATION.  A column is periodic when cycle_detect (cycle.h) finds
 * a cycle among its recorded points to within cycle_tol (default
 * BIF_CYCLE_TOL, in v and in phase) with q <= qmax impacts per period
 * (at most points / 2); its period in forcing time is m = round(sum of the
 * last q flight times / 2pi).  With noise (sigma > 0) columns are
 * periodic only if the noise is below the tolerance's reach.  `lower`
 * counts the period's impacts on the wall s = -1: at the paper's
 * parameters it tells the two period-5 attractors apart (A has 3, B 2; see
 * attr.h).
 *
 * PROGRESSIVE FILL.  Independent columns are processed coarse first: in
 * bit-reversed index order (0, N/2, N/4, 3N/4, ...), so the whole alpha range
 * fills in at once and then gets denser.  Each column's results are
 * written before its done flag is set (atomic, release): a reader on
 * another thread may use a column as soon as bif_column_done says so
 * (acquire), while the job runs.  A zoom is a new job on a sub-range.
 *
 * OWNERSHIP.  bif_create allocates everything (about columns * points * 17
 * bytes); bif_free releases it (after cancelling and joining a background
 * run).  Pointers returned by the accessors live until bif_free.
 */
#ifndef RATTLE_BIFURCATION_H
#define RATTLE_BIFURCATION_H

#include <stdatomic.h>
#include <stdint.h>

#include "jobs.h"
#include "model.h"

#define BIF_ALPHA_LO 1.5
#define BIF_ALPHA_HI 2.5
#define BIF_COLUMNS 400
#define BIF_TRANSIENT 2000
#define BIF_POINTS 300
#define BIF_CYCLE_TOL 1e-6     /* cycle detection tolerance (v and phase) */
#define BIF_QMAX 64            /* longest period looked for (CYCLE_MAX_Q) */
#define BIF_MAX_COLUMNS 100000
#define BIF_MAX_POINTS 1000000 /* per column */
#define BIF_MAX_TOTAL 20000000 /* columns * points (memory: ~17 bytes each) */
#define BIF_MAX_TRANSIENT 1000000000

enum bif_mode {
    BIF_INDEPENDENT = 0,       /* every column from the initial condition */
    BIF_FOLLOW_UP = 1,         /* from the previous column, alpha increasing */
    BIF_FOLLOW_DOWN = -1       /* from the previous column, alpha decreasing */
};

struct bif_config {
    struct model_params p;     /* beta, gamma, r; p.alpha is not used */
    double sigma;              /* noise level, 0 <= sigma < 1 */
    uint64_t seed;
    double s0, v0, tau0;       /* initial condition */
    double alpha_lo, alpha_hi; /* 0 <= alpha_lo <= alpha_hi */
    int columns, transient, points;
    int mode;                  /* enum bif_mode */
    double cycle_tol;
    int qmax;
};

struct bif_column {
    double alpha;
    int q, m;                  /* impacts / forcing periods per period; 0, 0: not periodic */
    int lower;                 /* impacts per period on s = -1 (periodic columns) */
    int npoints;               /* points recorded: `points` unless the orbit ended */
    int status;                /* enum map_status: MAP_OK, or what ended the orbit */
};

struct bif;

/* The defaults above, with the paper's parameters and initial condition
 * (s0 -0.5, v0 0.5, tau0 1), sigma 0, seed 1. */
void bif_default_config(struct bif_config *c);

/* NULL if c is usable, else a static one-line description of the problem. */
const char *bif_config_check(const struct bif_config *c);

/* alpha of column i. */
double bif_alpha(const struct bif_config *c, int i);

/* Allocates a job for c; NULL (and *err, if non-NULL) if bif_config_check
 * refuses c. */
struct bif *bif_create(const struct bif_config *c, const char **err);
void bif_free(struct bif *b);

/* Runs every column on `threads` workers (0: one per core; following uses
 * one), in the calling thread and the pool's; progress to sink (may be
 * NULL); cancel (may be NULL) an extra flag that stops this run (jobs.h).
 * Clears earlier results first.  Returns 0 when every column ran, -1 when
 * cancelled (the columns done so far stay valid). */
int bif_run(struct bif *b, int threads, const struct job_sink *sink, atomic_int *cancel);

/* The job's lifecycle (jobs.h): job_start / job_wait for a background run
 * (the explorer's view), job_cancel, job_running, job_progress (columns),
 * job_seconds.  Valid until bif_free. */
struct job *bif_lifecycle(const struct bif *b);

const struct bif_config *bif_config_of(const struct bif *b);
int bif_ncolumns(const struct bif *b);
/* Columns finished so far (any order). */
uint64_t bif_done_count(const struct bif *b);
/* 1 when column i's results are complete (acquire). */
int bif_column_done(const struct bif *b, int i);
/* Column i's summary, and its npoints recorded points; valid once done. */
const struct bif_column *bif_column(const struct bif *b, int i);
const double *bif_tau_mod(const struct bif *b, int i);
const double *bif_v(const struct bif *b, int i);
const int8_t *bif_wall(const struct bif *b, int i);
/* The column processed k-th (the coarse-first order). */
int bif_order(const struct bif *b, int k);

#endif
