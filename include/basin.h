/* basin: the basin map of the noiseless impact map on the section s = s0,
 * as a long job (progressive, cancellable, threaded) shared by the CLI
 * (`rattle basin`, `rattle merge`) and the explorer's basin view.
 *
 * THE GRID.  width x height cells over v0 in [v0_lo, v0_hi] (columns,
 * i = 0 .. width-1) and tau0 in [tau0_lo, tau0_hi] (rows, j = 0 ..
 * height-1, row 0 = lowest tau0).  A cell is sampled at its centre:
 *     v0_i   = v0_lo   + (i + 0.5) (v0_hi - v0_lo) / width
 *     tau0_j = tau0_lo + (j + 0.5) (tau0_hi - tau0_lo) / height
 * (basin_cell_v0 / basin_cell_tau0 are the only place this is computed, so
 * a tile, a merge and a single run see bit-identical initial conditions).
 *
 * A CELL holds a code and the impacts its classification took.  The code
 * is what attr_classify_ic (attr.h) returns for (s0, v0_i, tau0_j) against
 * an attractor set found first at the same parameters: an attractor index
 * >= 0 (0 = A, 1 = B, ...), or ATTR_NEW_CYCLE ("other": a stable cycle
 * not in the set), ATTR_CHAOS, ATTR_UNRESOLVED, ATTR_FAILED.  BASIN_PENDING
 * marks a cell not computed yet.  The classification is a pure function of
 * the cell, so results do not depend on thread count or order.
 *
 * COARSE FIRST.  Cells are computed in levels of successive refinement:
 * level 0 is every BASIN_COARSE_STRIDE-th column and row (counted from the
 * job's first row), level 1 adds the cells on the lattice of half that
 * stride, ..., the last level (stride 1) the rest; row-major within a
 * level.  A view shows the coarse picture at once with basin_job_peek
 * (nearest computed cell on the coarser lattices).
 *
 * READING WHILE RUNNING.  Each cell is written once: impacts first, then
 * the code with a release store; readers load the code with acquire, so a
 * code != BASIN_PENDING guarantees its impacts are readable.  All
 * basin_job_cell / _peek / _levels_done calls are safe from any
 * thread while the job runs, and so are the lifecycle's job_progress,
 * job_finished and job_seconds.
 *
 * TILES.  A job may cover only a band of rows [row0, row0 + rows) of the
 * grid (basin_tile_rows gives the band of tile K of N); its map is written
 * as a tile file (src/cli/basin_files.c) and `rattle merge` joins the tiles.
 *
 * BASIN ENTROPY (basin_entropy).  Daza, Wagemakers, Georgeot, Guery-Odelin
 * & Sanjuan, "Basin entropy: a new tool to analyze uncertainty in dynamical
 * systems", Sci. Rep. 6, 31416 (2016).  The grid is covered by
 * non-overlapping boxes of n x n cells (floor(width/n) x floor(height/n)
 * boxes; the leftover columns and rows at the high ends are not used).  In
 * box i, p_ij is the fraction of its cells with code j (every distinct code
 * counts as an outcome, "unresolved" included); its Gibbs entropy is
 *     S_i = sum_j p_ij ln(1 / p_ij)      (natural logarithm)
 * Sb = mean of S_i over all boxes; Sbb = mean over the boxes holding more
 * than one code (0 when there is no such box).  With two outcomes Sbb <=
 * ln 2; Daza et al.: Sbb > ln 2 implies a fractal boundary.
 */
#ifndef RATTLE_BASIN_H
#define RATTLE_BASIN_H

#include <stdint.h>
#include <stdio.h>

#include "attr.h"
#include "hop.h"
#include "jobs.h"
#include "model.h"

#define BASIN_PENDING (-128)          /* code of a cell not computed yet */
#define BASIN_COARSE_STRIDE 16        /* stride of level 0 (a power of two) */
#define BASIN_LEVELS 5                /* strides 16, 8, 4, 2, 1 */
#define BASIN_MAX_SIDE 20000          /* largest width or height */
#define BASIN_MAX_CELLS 40000000LL    /* largest width * height (~9 bytes per cell in a job) */
#define BASIN_DEFAULT_BOX 5           /* entropy box side, cells */

struct basin_spec {
    int width, height;                /* cells along v0 and along tau0 (default 600 x 600) */
    double v0_lo, v0_hi;              /* default [-3, 3] */
    double tau0_lo, tau0_hi;          /* default [0, 2 pi] */
    double s0;                        /* the section (default -0.5) */
    int max_impacts;                  /* classification budget per cell (default 20000) */
};

/* The defaults listed above. */
struct basin_spec basin_default_spec(void);

/* 0 if the spec is usable: 1 <= width, height <= BASIN_MAX_SIDE, cells <=
 * BASIN_MAX_CELLS, finite ranges with lo < hi, -1 <= s0 <= 0, max_impacts
 * >= 1.  Else -1 and *why (if non-NULL) a static description. */
int basin_spec_check(const struct basin_spec *s, const char **why);

/* Cell centres (see THE GRID). */
double basin_cell_v0(const struct basin_spec *s, int i);
double basin_cell_tau0(const struct basin_spec *s, int j);

/* The cell holding (v0, tau0): 0 and *i, *j set if it lies in the grid's
 * ranges (the high ends belong to the last cell), else -1.  tau0 is taken
 * as given (no reduction mod 2 pi: reduce first for a phase).  For the
 * cursor and the overlay of a live trajectory. */
int basin_spec_locate(const struct basin_spec *s, double v0, double tau0, int *i, int *j);

/* Rows of tile k of n (1 <= k <= n <= height): [*row0, *row0 + *rows) with
 * row0 = floor((k-1) height / n).  Returns 0, or -1 if k, n are invalid. */
int basin_tile_rows(int height, int k, int n, int *row0, int *rows);

/* The classification of one initial condition on the section: returns a
 * code (as above) and stores the impacts used.  Must be thread-safe (pure).
 * basin_attr_classify is the real one, ctx a struct basin_attr_ctx; tests
 * pass synthetic ones. */
typedef int (*basin_classify_fn)(const void *ctx, double v0, double tau0, int *impacts);
struct basin_attr_ctx {
    const struct attr_set *set;
    double s0;
    int max_impacts;
};
int basin_attr_classify(const void *ctx, double v0, double tau0, int *impacts);

/* ---- the job ---------------------------------------------------------- */

struct basin_job; /* opaque */

/* A job over rows [row0, row0 + rows) of the grid of spec (rows = 0: all
 * rows from row0), classifying against *set (copied: the caller may free
 * it).  With classify non-NULL, cells use classify(ctx, ...) instead of the
 * attractor set (ctx must outlive the job; set may then be NULL).  Returns
 * NULL for a bad spec or band (basin_spec_check).  Nothing runs yet. */
struct basin_job *basin_job_new(const struct attr_set *set, const struct basin_spec *spec,
                                int row0, int rows, basin_classify_fn classify,
                                const void *ctx);

/* THE MEMO (off unless asked for: `rattle basin --memo`).  The levels run
 * one after another; a cell of level L >= 1 follows its orbit (without
 * noise) for up to 100 impacts, and as soon as a flight from wall to wall
 * crosses the section s = s0 inside a cell of the lattice of the levels
 * before L (stride 32 >> L, complete) that carries an attractor's label,
 * as do its 8 neighbours on that lattice, the cell gets that label (its
 * impacts: those followed).  Otherwise the exact classification continues
 * from where the orbit is.  The lattice consulted is complete before the
 * level starts, so the result does not depend on the threads or their
 * order; the cells of level 0 are exact.  Not exact elsewhere: structure
 * finer than the lattice fools it (README, Performance).  Only for a job
 * classifying against an attractor set (classify NULL); a no-op
 * otherwise.  Call before running the job. */
void basin_job_set_memo(struct basin_job *job, int on);

/* The memo's counts so far: crossings looked up, and cells that ended on a
 * hit.  Safe from any thread. */
struct basin_memo_stats {
    uint64_t lookups, hits;
};
void basin_job_memo_stats(const struct basin_job *job, struct basin_memo_stats *st);

/* Runs the job on `threads` workers (0 = one per core) in the calling
 * thread, reporting to sink (may be NULL).  Returns 0 when every cell is
 * done, -1 if cancelled (the cells done so far stay readable). */
int basin_job_run(struct basin_job *job, int threads, const struct job_sink *sink);

/* Asks the job to stop (no new cell starts).  Async-signal-safe (one atomic
 * store), callable from any thread or a signal handler. */
void basin_job_cancel(struct basin_job *job);

/* The job's lifecycle (jobs.h): job_start / job_wait for a background run
 * (the explorer), job_finished, job_progress (cells done and total of the
 * band), job_seconds.  Owned by the job, valid until basin_job_free. */
struct job *basin_lifecycle(const struct basin_job *job);

/* Number of refinement levels completely done (0 .. BASIN_LEVELS); the
 * picture is exact at stride BASIN_COARSE_STRIDE >> (levels_done - 1). */
int basin_job_levels_done(const struct basin_job *job);

/* The job's grid and band. */
const struct basin_spec *basin_job_spec(const struct basin_job *job);
void basin_job_band(const struct basin_job *job, int *row0, int *rows);

/* Code of cell (i, j) (j a grid row inside the band), BASIN_PENDING if not
 * computed yet or outside the band; *impacts (if non-NULL) gets its impacts
 * (0 while pending). */
int basin_job_cell(const struct basin_job *job, int i, int j, int *impacts);

/* Code of cell (i, j) if computed, else of the nearest computed cell on the
 * coarser lattices (the lattice point at or below (i, j) at stride 2, 4,
 * ..., BASIN_COARSE_STRIDE), else BASIN_PENDING.  For progressive drawing. */
int basin_job_peek(const struct basin_job *job, int i, int j);

/* Frees the job; a running background job is cancelled and joined first. */
void basin_job_free(struct basin_job *job);

/* ---- results ------------------------------------------------------------ */

/* What a map file needs to say about the run (written into tiles, checked
 * by merge, printed in --json). */
struct basin_meta {
    struct model_params p;
    int attr_samples;                 /* attr_find samples and seed */
    uint64_t attr_seed;
    int nattr;                        /* periodic attractors: codes 0 .. nattr-1 */
    char attr_label[ATTR_MAX][12];    /* "A", "B", ... */
    char attr_id[ATTR_MAX][128];      /* q, m, first cycle point at %.17g: identity check */
};

/* Fills *m from a set found by attr_find. */
void basin_meta_from_set(struct basin_meta *m, const struct attr_set *set);

/* A finished map (or band of one).  Plain data: the caller owns it. */
struct basin_map {
    struct basin_spec spec;
    struct basin_meta meta;
    int row0, rows;                   /* band held; a full map: 0, height */
    int8_t *code;                     /* rows * width, row-major from row0 */
    int32_t *impacts;
    double seconds;                   /* compute time (merge: sum over tiles) */
};

/* Allocates an empty (all BASIN_PENDING) map of the band. */
void basin_map_alloc(struct basin_map *m, const struct basin_spec *spec, int row0, int rows);
void basin_map_free(struct basin_map *m);

/* Copies a finished job's cells into a new map (meta left zero: fill with
 * basin_meta_from_set).  Returns 0, or -1 if the job did not complete. */
int basin_job_map(const struct basin_job *job, struct basin_map *out);

/* Counts over a map: per attractor index, the other codes, total impacts. */
struct basin_counts {
    long long attr[ATTR_MAX];
    long long other, chaotic, unresolved, failed, pending;
    long long cells;
    uint64_t impacts;
};
void basin_map_count(const struct basin_map *m, struct basin_counts *c);

/* Basin entropy Sb and boundary basin entropy Sbb of a width x height code
 * grid (row-major) with boxes of box x box cells (see above).  Returns 0,
 * or -1 (outputs NaN) if box < 1 or no whole box fits. */
int basin_entropy(const int8_t *code, int width, int height, int box, double *sb,
                  double *sbb);

/* Name of a code: the attractor label from meta for an index, "other",
 * "chaotic", "unresolved", "failed", "pending". */
const char *basin_code_name(const struct basin_meta *meta, int code);

/* The files of a map (images, CSV, JSON, tile files) are written by the
 * command line: src/cli/basin_files.h. */

/* ---- the explorer's basin grid of the walls (hop.h) -------------------- */

/* Fills the hop grid g (hop_grid_init'ed) against set on `threads` workers
 * (0: one per core), in levels as the basin grid (per wall, strides 16, 8,
 * 4, 2, 1 over (iv, iphase), each level after the coarser ones are
 * complete), so that it fills coarse first.  memo = 0: every cell is
 * hop_grid_fill_cell's.  memo = M in
 * 1 .. 4: as the basin memo, a cell of level L >= M whose orbit (one of its first
 * 100 pre-impact states) lands inside a cell of the lattice of the levels
 * before L whose 8 lattice neighbours share its attractor label (the phase
 * wraps around) takes that label; the rule decides otherwise, stopping as
 * early as ever.  Independent of threads and order.  sink (may be NULL)
 * gets the whole fill's progress; *cancel (may be NULL) stops it (returns
 * -1, unfilled cells read as uncertain); *stats (may be NULL) gets the
 * memo's counts (states looked up, cells ended by a hit).  Returns 0 when complete. */
int basin_hop_grid_fill(struct hop_grid *g, const struct attr_set *set, int memo, int threads,
                        const struct job_sink *sink, atomic_int *cancel,
                        struct basin_memo_stats *stats);

#endif
