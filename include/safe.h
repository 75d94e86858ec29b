/* safe: the safe-noise limit of a pair of attractors X -> Y, as a bracket
 * sigma_safe <= sigma* <= sigma_hop, where sigma* is the smallest noise
 * level at which some noise sequence |u_n| <= sigma (alpha_n = alpha (1 +
 * u_n), MODEL.md) can carry an orbit from X's cycle into Y's basin.
 *
 * GRID.  Pre-impact states (v, phase) are binned per wall on a grid of n
 * cells over phase [0, 2 pi) (cell 2 pi / n) and n cells over v in
 * [-SAFE_VMAX, SAFE_VMAX] (cell 2 SAFE_VMAX / n); cell (w, i, j) is the
 * closed box |v| in [i hv, (i+1) hv] on wall w, phase in [j hph, (j+1) hph].
 *
 * SIGMA_HOP (upper bound, with a witness).  Breadth-first search over real
 * trajectories: from the points of X's cycle, every node is mapped with
 * each of controls + 1 noise values u = sigma (-1 + 2 k / controls), k = 0
 * .. controls (the extremes and, for even controls, 0) by map_step; a
 * child whose grid cell was already reached is dropped (one representative
 * per cell), a new one is classified by its noiseless continuation
 * (attr_classify_state).  The first node in Y's basin ends the search: the
 * path from the root is a real noise sequence with |u_n| <= sigma that
 * takes the true orbit from X's cycle into Y's basin.  The search fails
 * when the reached cells are exhausted or SAFE_MAX_NODES are used.
 * sigma_hop is the smallest sigma of a geometric bisection at which the
 * search succeeded; the witness is the path found there.  A node inside
 * the last closed certificate (below) is proven outside Y's basin and is
 * not labelled (the labels' noiseless runs are most of the search's cost).
 *
 * SIGMA_SAFE (lower bound, with a certificate).  A set R of grid cells is
 * grown from the cells holding X's cycle points: every cell of R is mapped
 * by enc_image_box (enclose.h: a rigorous outer enclosure of its image)
 * for each of `controls` subintervals of the control range [-sigma, sigma]
 * (their union is the whole range), and every grid cell meeting the image
 * enclosure joins R.  A cell "meets" it when it lies in the image box
 * (enclose.h (5)) and meets the affine form (6), a zonotope widened by a
 * box: the test is exact for a plane zonotope (the cell's centre against
 * the zonotope widened by the cell, along the normal of every generator)
 * and errs towards "meets" by a relative 1e-9 for rounding.  The image of
 * a small cell swept by the noise is a thin sheared sliver, and its box
 * would cover several times the cells that the sliver meets.  When no cell is added, R is mapped into itself for every
 * |u| <= sigma: an orbit that starts in R (on X's cycle) never leaves it.
 * R then contains no point of Y's basin: R is invariant under the
 * noiseless map too (u = 0 is allowed), so a point of R whose noiseless
 * orbit tended to Y's cycle would have Y's cycle in the closure of R, and
 * the growth checks that no cell of R contains (within 1e-9) a point of
 * Y's cycle.  The growth FAILS (no claim is made) when an enclosure is
 * refused (a cell whose image may graze a wall, may be slow enough to
 * chatter, or may cross early: all count as escaping), an image box meets
 * more than SAFE_MAX_IMAGE_CELLS cells, a cell reaches |v| > SAFE_VMAX or
 * holds a point of Y's cycle, R exceeds the cell limit, or time is up.
 * sigma_safe is the largest sigma of a bisection at which R closed.
 * PROVEN: given the rounding assumption of enclose.h, no noise sequence
 * with |u_n| <= sigma_safe takes an orbit from X's cycle into Y's basin.
 * ASSUMED: nothing else; the basin labels and the impact finder are not
 * used by the certificate (only the growth's early guesses).
 *
 * REFINEMENT.  Grids grid_start, 2 grid_start, ... up to grid; at each the
 * witness bisection runs between the certified sigma_safe and the best
 * sigma_hop so far (on grids up to witness_grid, within 40% of the time
 * limit).  Then the certificate: first an attempt at target_ratio *
 * sigma_hop (a hair above), the sigma that ends the run; then bisection
 * between sigma_safe (or sigma_hop / 32) and the lowest failure (two
 * attempts in all on a grid that is not the finest).  A failing attempt
 * grows until it meets Y, so it is the expensive one: an attempt whose
 * region passes 3 times the last closed region's cells (scaled by the
 * square of the grid ratio; never below 20000) is stopped and counted as
 * failed (no claim either way).  Both bounds are kept from every level
 * (each is a proof), so a finer grid never widens the bracket.  It stops
 * when sigma_safe / sigma_hop >= target_ratio, at the finest grid, or at
 * the time limit.
 *
 * Results do not depend on the thread count (every layer of a search is
 * computed into indexed storage, then merged in index order).
 */
#ifndef RATTLE_SAFE_H
#define RATTLE_SAFE_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "attr.h"
#include "map.h"

#define SAFE_VMAX 4.0
#define SAFE_MAX_IMAGE_CELLS 4096
#define SAFE_MAX_NODES 2000000
#define SAFE_SIGMA_MAX 0.2     /* the witness search looks no higher */
#define SAFE_BISECT_REL 0.01   /* bisections stop at hi / lo < 1 + this */

struct safe_config {
    int grid_start, grid;      /* coarsest and finest n (powers of two apart) */
    int controls;              /* >= 1 (default 4) */
    int threads;               /* 0 = one per core */
    double time_limit;         /* seconds for the pair (default 30) */
    double target_ratio;       /* default 0.7 */
    long max_cells;            /* certificate region limit (default 1500000) */
    int classify_budget;       /* impacts for a witness node's label (default 3000) */
    int witness_grid;          /* the witness is refined on grids up to this (8192) */
};

struct safe_config safe_default_config(void);

/* Progress: one line of text per step (e.g. "grid 1024: sigma_hop <= ..."),
 * called from the caller's thread. */
struct safe_sink {
    void (*note)(void *ctx, const char *line);
    void *ctx;
};

struct safe_result {
    double sigma_safe;         /* 0 if no certificate closed */
    double sigma_hop;          /* INFINITY if no witness up to SAFE_SIGMA_MAX */
    int grid;                  /* finest grid used */
    double seconds;
    long cert_cells;           /* cells of the certificate at sigma_safe */
    int cert_grid;             /* its grid */
    char cert_fail[96];        /* why the certificate failed just above sigma_safe on its
                                  grid, or "none tried on grid N" */
    char stop[32];             /* "ratio", "grid" or "time" */
    /* the witness: states[0] a point of X's cycle, states[k] the impact
     * ending flight k, flown with alpha_flown[k-1]; owned by the result
     * (safe_result_free) */
    int witness_n;             /* flights */
    struct map_state *states;  /* witness_n + 1 */
    double *alpha_flown;       /* witness_n */
    int witness_grid;
};

/* Computes the bracket for X = set->a[from] -> Y = set->a[to] (periodic
 * attractors of set, found at p) with cfg.  Returns 0, or -1 for bad
 * arguments.  cancel (may be NULL) stops it early (as the time limit). */
int safe_run(const struct model_params *p, const struct attr_set *set, int from, int to,
             const struct safe_config *cfg, const struct safe_sink *sink,
             atomic_int *cancel, struct safe_result *out);

void safe_result_free(struct safe_result *r);

/* One certificate attempt (exported for the tests and the re-check):
 * grows R at sigma on grid n.  Returns 1 if R closed (then *cells (malloc'd,
 * caller frees) gets its keys and *ncells their count), 0 if it failed
 * (*why a reason; *ncells the cells grown), -1 on a time-out. */
int safe_certify(const struct model_params *p, const struct attr_set *set, int from, int to,
                 double sigma, int n, int controls, int threads, long max_cells,
                 double deadline, uint64_t **cells, long *ncells, char *why, size_t whylen);

/* Cell keys: the cell of a state on grid n, and the box of a key. */
uint64_t safe_cell_key(int n, const struct map_state *x);
void safe_cell_box(int n, uint64_t key, int *wall, double *vlo, double *vhi, double *plo,
                   double *phi);

#endif
