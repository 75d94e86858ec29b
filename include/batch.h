/* batch: several independent impact-map steps advanced in lockstep.
 *
 * Each lane holds one step of map_step (map.h), for its own state and
 * effective alpha.  map_batch_run marches every running lane one certified
 * step per round, all lanes together as vector operations over the lanes:
 * the flight evaluation (sin, cos and the flight formulas), the derivative
 * bounds, the certified step and the end game, every branch of the march
 * a select by a mask; the rare cases (a wall within the tolerance, the
 * certified bracket, the short form of the flight, ...) are taken lane by
 * lane by map_step's own code (src/core/march.h).  Every expression is
 * map_step's, operation for operation (IEEE arithmetic, no contraction),
 * so a lane's result is bit for bit the step map_step gives from the same
 * state, and the no-miss guarantee, the chatter and sticking rules and the
 * work bound are map_step's.  The round runs on 8 doubles where the
 * processor has AVX-512F (there 8 lanes take about 0.6 of map_step's time
 * per impact at alpha 1.95, 0.5 on A), on 4 where it has AVX2 (4 lanes:
 * about 0.7), else on 2 (SSE2: no faster than map_step).
 *
 * Use: map_batch_start a step in every lane, then repeatedly map_batch_run,
 * read each finished lane with map_batch_result and start its next step
 * (or leave it idle).  Lanes are independent: which lanes run together
 * never changes any lane's result.
 *
 * Thread safety: a batch belongs to one thread; batches share nothing. */
#ifndef RATTLE_BATCH_H
#define RATTLE_BATCH_H

#include "map.h"

#define MAP_BATCH_MAX 8 /* lanes per batch at most */

struct map_batch;

/* A batch of `lanes` lanes (1 .. MAP_BATCH_MAX) for parameters *p (copied;
 * alpha of p is ignored, each step has its own alpha_eff).  All lanes idle.
 * NULL for a bad lane count.  Free with map_batch_free. */
struct map_batch *map_batch_new(const struct model_params *p, int lanes);
void map_batch_free(struct map_batch *b);

/* Doubles per vector of the batch's round.  The default is the widest the
 * processor has (8 with AVX-512F, 4 with AVX2, else 2) that is not above
 * the lane count (2 at least).  map_batch_set_width chooses (2; 4 with
 * AVX2; 8 with AVX-512F: returns 0; -1 otherwise); results are the same
 * bits. */
int map_batch_set_width(struct map_batch *b, int width);
int map_batch_width(const struct map_batch *b);

/* The lanes a batch should have to be faster than map_step one orbit at a
 * time on this processor: 8 with AVX-512F, 4 with AVX2 (bench_batch), 0
 * without either (there the batch is no faster). */
int map_batch_preferred_lanes(void);

/* Starts the step of lane i (idle, 0 <= i < lanes) from *pre (copied)
 * with alpha_eff; the step begins in the next map_batch_run.  A step that
 * needs no march (bad input, stuck forever) is finished at once: that
 * map_batch_run reports it. */
void map_batch_start(struct map_batch *b, int lane, double alpha_eff,
                     const struct map_state *pre);

/* Marches the running lanes until at least one has finished its step.
 * Returns the bit mask of the lanes finished since the last call (now idle,
 * their results ready); 0 when no lane is running or finished. */
unsigned map_batch_run(struct map_batch *b);

/* The finished step of lane i, as map_step returns it: *next and *info
 * (info may be NULL) and the status. */
enum map_status map_batch_result(const struct map_batch *b, int lane, struct map_state *next,
                                 struct map_step_info *info);

#endif
