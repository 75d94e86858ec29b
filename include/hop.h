/* hop: residences and hops of a noisy trajectory between the attractors of
 * the noiseless map (shared/MODEL.md "Parametric noise", the paper's basin
 * hopping scenario).  Pure core: no I/O, no threads, no globals; a tracker
 * is a plain struct the engine, a sweep worker or a test owns.
 *
 * LABELS.  Each impact gets a PROXIMITY label: the index of the periodic
 * attractor of an attr_set (attr.h) with a cycle point within `tol` of the
 * pre-impact state (distance max(|dv|, |dphase| mod 2 pi), same wall:
 * attr_proximity), or HOP_NONE.  tol must stay below half the smallest
 * distance between points of different attractors (hop_max_tol; 0.45/2 at
 * the paper's alpha 1.985), or the label of a state would depend on the
 * order of the attractors.
 *
 * THE RULE (stated with every statistic: tol and K).
 *   - A STAY on attractor X is confirmed by K consecutive impacts labelled X;
 *     it begins at the first of them.
 *   - A stay on X ends when K consecutive impacts are not labelled X, or
 *     when a stay on another attractor is confirmed; it ends at its last
 *     impact labelled X.  Impacts inside a stay with other labels (noise
 *     excursions shorter than K) belong to the stay.
 *   - TRANSIENT time: impacts not inside any stay (before the first stay,
 *     between stays, and after the last X label at the end of the run).
 *   - A HOP is the confirmation of a stay on an attractor Y different from
 *     the attractor X of the previous stay.  A stay on X after a stay on X
 *     (an excursion that came back) is a RETURN, not a hop.
 *   - A RESIDENCE on X runs from the first impact of the first stay on X
 *     after a hop (or of the run's first stay) to the last impact of the
 *     last stay on X before the next hop; returns and their excursions are
 *     inside it.  Residence times are in impacts.  Only residences ended by
 *     a hop are COMPLETED and enter the mean, its standard error and the
 *     histogram; the residence open at the end of the run is censored and
 *     reported apart (open_label, open_length).
 * Default K = HOP_DEFAULT_CONFIRM = 10 (two periods of the 5-impact cycles
 * A and B, about one e-fold of their contraction, lambda = -0.114 per
 * impact), default tol = HOP_DEFAULT_TOL = 0.1 (at sigma = 0.005 about 5%
 * of the impacts of a noisy orbit on A lie farther than 0.1 from A's cycle,
 * rarely 10 in a row).  Why K = 10: at sigma = 0.01 the lengths of runs of
 * equal labels have a gap between chance passes (< 8 impacts) and
 * residences (> 60); any K in the gap gives the same hops.  Above about
 * sigma = 0.02 the gap closes (noise-sustained chaotic transient): hop
 * counts there depend on K and tol, time fractions much less.
 * Time fractions: impacts in stays on X / impacts, and transient / impacts;
 * they sum to 1.
 *
 * HISTOGRAM.  Completed residence times, per attractor, in log-spaced bins
 * with edges 2^(b/HOP_HIST_PER_OCTAVE) (bin b holds lengths L with
 * 2^(b/2) <= L < 2^((b+1)/2) for 2 bins per octave), HOP_HIST_BINS bins,
 * the last one open-ended.
 *
 * COST.  hop_feed is O(1) with no allocation; hop_feed_state adds one
 * attr_proximity (attractors x cycle points distance tests).  Measured
 * (tests/bench/bench_hop.c): 11-16% of an orbit impact without the
 * Lyapunov estimate, 0-12% with it (~40-60 ns against ~400 ns).
 *
 * BASIN GRID.  A lookup table of the basin label (where the noiseless map
 * takes a pre-impact state: attr_classify_state) on a grid over
 * (v, phase) per wall, filled cell by cell from cell centres (each cell
 * costs one classification, ~60 us of CPU at the paper's parameters; fill
 * it on a worker: basin_hop_grid_fill in basin.h, coarse first, with or
 * without the basin memo).  The basins are mixed
 * at scales of 0.01-0.03 even next to the cycle points, so the grid needs
 * 2 x 256 x 256 cells over |v| <= 2.5 (about 8 CPU-seconds exact) to be useful:
 * then 99% of the states of a noisy orbit at sigma 0.005 get a confident
 * label (81% at 0.01, 25% at 0.02) and 0% / 0% / 0.8% of those are wrong;
 * at 2 x 128 x 128 only 18-29% are confident.  A lookup returns the centre's label
 * when the 8 neighbours agree; a cell with a disagreeing neighbour is a
 * boundary cell and returns HOP_BASIN_UNCERTAIN, as does a state outside
 * the v range.  The error of a confident lookup comes from basin structure
 * finer than two cells; bench_hop measures its rate against exact
 * classification.
 */
#ifndef RATTLE_HOP_H
#define RATTLE_HOP_H

#include <stdint.h>

#include "attr.h"
#include "lyap.h"
#include "map.h"

#define HOP_MAX_ATTR ATTR_MAX
#define HOP_NONE (-1)               /* proximity label: near no attractor */
#define HOP_DEFAULT_TOL 0.1         /* in v and in phase (max norm) */
#define HOP_DEFAULT_CONFIRM 10      /* K: two periods of A and B */
#define HOP_HIST_PER_OCTAVE 2
#define HOP_HIST_BINS 64            /* up to 2^32 impacts */

struct hop_rule {
    double tol;                     /* proximity tolerance, > 0 */
    int confirm;                    /* K >= 1 */
};

/* Per-attractor counters (index = attractor index in the attr_set). */
struct hop_attr_stats {
    uint64_t stay_time;             /* impacts inside stays on this attractor */
    uint64_t stays;                 /* stays confirmed (first + returns + hop targets) */
    uint64_t residences;            /* completed residences */
    double res_sum, res_sumsq;      /* of completed residence lengths */
    uint64_t hist[HOP_HIST_BINS];   /* completed residence lengths */
};

/* The tracker.  Fields are readable (cheap counters for a live view), but
 * only hop_* functions may change them.  Sizes: ~9 KB, no heap. */
struct hop_tracker {
    struct hop_rule rule;
    int nattr;                      /* attractors in the set it was made for */
    uint64_t n;                     /* impacts fed */
    uint64_t hops;
    uint64_t returns;
    uint64_t hop_matrix[HOP_MAX_ATTR][HOP_MAX_ATTR]; /* [from][to] */
    struct hop_attr_stats a[HOP_MAX_ATTR];
    uint64_t label_count[HOP_MAX_ATTR + 1]; /* raw proximity labels; [nattr] = none */
    /* state of the rule (impact numbers are 1-based) */
    int stay;                       /* attractor of the open stay, or HOP_NONE */
    uint64_t stay_start, stay_last; /* its first impact, its last impact labelled X */
    uint64_t away;                  /* consecutive impacts not labelled stay */
    int cand;                       /* label of the current run of equal labels */
    uint64_t cand_len;
    int res;                        /* attractor of the current residence, or HOP_NONE */
    uint64_t res_start;             /* its first impact */
    uint64_t res_last;              /* last impact of its last ended stay */
    uint64_t closed_stay_time;      /* stay time of stays already ended (all attractors) */
    int last_label;                 /* label of the newest impact */
};

/* A summary, for output and for views. */
struct hop_stats {
    struct hop_rule rule;
    int nattr;
    uint64_t impacts, hops, returns;
    double hop_rate;                /* hops / impacts */
    double hop_rate_upper95;        /* one-sided 95% Poisson upper bound (3.0/N for 0 hops) */
    double residence_mean[HOP_MAX_ATTR]; /* completed residences; NaN if none */
    double residence_err[HOP_MAX_ATTR];  /* standard error; NaN if fewer than 2 */
    uint64_t residences[HOP_MAX_ATTR];
    double time_fraction[HOP_MAX_ATTR];
    double transient_fraction;
    int open_label;                 /* residence open at the end, or HOP_NONE */
    uint64_t open_length;           /* its length so far (censored) */
    int current;                    /* attractor of the open stay now, or HOP_NONE */
    double lyapunov_max;            /* from the lyap passed to hop_summary (NaN if none) */
};

/* Checks a rule: 0, or -1 with *why (static text) if tol is not in (0, 1]
 * or confirm not in [1, 1e6]. */
int hop_rule_check(const struct hop_rule *r, const char **why);

/* Half the smallest distance between cycle points of two different periodic
 * attractors of set (same wall): tol must be below it.  HUGE_VAL if fewer
 * than two periodic attractors. */
double hop_max_tol(const struct attr_set *set);

/* Starts a tracker for nattr attractors (1..HOP_MAX_ATTR; a set with no
 * periodic attractor: pass its n, or 1).  Returns 0, or -1 on a bad rule or
 * count (the tracker is then zeroed). */
int hop_init(struct hop_tracker *t, const struct hop_rule *rule, int nattr);

/* Feeds the proximity label of the next impact: an attractor index in
 * [0, nattr) or HOP_NONE (anything else counts as HOP_NONE). */
void hop_feed(struct hop_tracker *t, int label);

/* Labels x with attr_proximity(set, x, rule.tol), feeds it, and returns the
 * label. */
int hop_feed_state(struct hop_tracker *t, const struct attr_set *set,
                   const struct map_state *x);

/* Summary of everything fed so far (a snapshot: the tracker goes on).
 * The open stay counts up to its last labelled impact; later impacts count
 * as transient.  lyap (may be NULL) gives lyapunov_max. */
void hop_summary(const struct hop_tracker *t, const struct lyap *lyap,
                 struct hop_stats *out);

/* Pools run b into the accumulator acc (a tracker made by hop_init with
 * the same nattr and only merged into, never fed): impacts, hops, returns,
 * stay times (b's open stay up to its last labelled impact included),
 * completed residences and histograms add; b's open residence is dropped
 * (censored).  For aggregating seeds.  Returns 0, or -1 if nattr differ. */
int hop_merge(struct hop_tracker *acc, const struct hop_tracker *b);

/* Bin of a residence length (>= 1) and the lower edge of bin b. */
int hop_hist_bin(uint64_t length);
double hop_hist_edge(int b);

/* One-sided 95% upper bound of a Poisson mean given k observed events
 * (2.9957 for k = 0: the "rule of three"). */
double hop_poisson_upper95(uint64_t k);

/* ---- basin grid ---------------------------------------------------------- */
#define HOP_BASIN_UNCERTAIN (-5)    /* boundary cell, outside the grid, not filled */

struct hop_grid {
    int nv, nphase;                 /* cells per wall: nv x nphase */
    double vmax;                    /* wall 0: v in (0, vmax]; wall -1: v in [-vmax, 0) */
    int max_impacts;                /* classification budget per cell */
    int8_t *cell;                   /* [wall 0 / wall -1][iv][iphase]: attractor index,
                                       HOP_BASIN_UNCERTAIN (centre reached none),
                                       or -6 (not filled yet) */
    int8_t *sure;                   /* after hop_grid_settle, each cell's lookup
                                       result (same layout); else NULL */
    double v_scale, p_scale;        /* with sure: nv / vmax and nphase / 2 pi */
};

/* Allocates a grid (all cells unfilled).  nv, nphase in [2, 4096], vmax > 0.
 * Returns 0 or -1.  Free with hop_grid_free. */
int hop_grid_init(struct hop_grid *g, int nv, int nphase, double vmax, int max_impacts);
void hop_grid_free(struct hop_grid *g);
/* Number of cells (both walls) and the classification of cell i (from its
 * centre, against set): writes g->cell[i].  Distinct i may be filled from
 * distinct threads at once. */
uint64_t hop_grid_cells(const struct hop_grid *g);
void hop_grid_fill_cell(struct hop_grid *g, const struct attr_set *set, uint64_t i);
/* The same with a hook on the classification (attr.h: attr_classify_state_hook;
 * hook may be NULL): the basin memo's fill (basin.h). */
void hop_grid_fill_cell_hook(struct hop_grid *g, const struct attr_set *set, uint64_t i,
                             const struct attr_hook *hook);
/* The pre-impact state at the centre of cell i (i < hop_grid_cells(g)):
 * the one hop_grid_fill_cell classifies. */
struct map_state hop_grid_cell_state(const struct hop_grid *g, uint64_t i);
/* Basin label of a pre-impact state: the attractor index of its cell if
 * the cell and its (up to eight) neighbours share it (the phase wrapping
 * round, v clipped at the grid's ends), else HOP_BASIN_UNCERTAIN (boundary
 * cell, outside the v range, or a centre that did not reach a known
 * attractor). */
int hop_grid_lookup(const struct hop_grid *g, const struct map_state *x);
/* Once every cell is filled: precomputes each cell's lookup result
 * (g->sure), so that hop_grid_lookup reads one byte instead of nine (the
 * engine looks up every impact).  The cells must not change afterwards;
 * hop_grid_free frees it.  Same results as without. */
void hop_grid_settle(struct hop_grid *g);

#endif
