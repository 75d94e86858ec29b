/* enginetest.h: scaffolding shared by the engine's unit tests
 * (tests/unit/test_engine*.c).  Waits are for conditions, with a timeout
 * that is only reached when something is broken; exact counts come from
 * ENGINE_STEP (deterministic), never from how long something ran. */
#ifndef RATTLE_ENGINETEST_H
#define RATTLE_ENGINETEST_H

#include <stdint.h>

#include "engine.h"

/* A deadline that only a hang reaches: a loaded machine under TSan took
 * over 120 s to fill a 48x48 basin grid. */
#define ET_WAIT_TIMEOUT 600.0 /* s */

double et_now(void);
void et_sleep_ms(int ms);

/* The default config without the attractor worker. */
void et_base_config(struct engine_config *c);
/* engine_create, with a failed CHECK (and NULL) if it refuses. */
struct engine *et_start(const struct engine_config *c);

int et_send(struct engine *e, enum engine_cmd_kind k, double x0, double x1, double x2,
            uint64_t u);
int et_send0(struct engine *e, enum engine_cmd_kind k);
/* Waits until the commands sent so far are applied and published
 * (engine_barrier), then syncs v. */
void et_apply(struct engine *e, struct engine_view *v);
/* Exactly n impacts (ENGINE_STEP), applied and published: engine_barrier
 * and engine_sync into v. */
void et_steps(struct engine *e, struct engine_view *v, uint64_t n);

/* Syncs (sleeping on the wake fd) until pred(v, arg); 0 on timeout. */
typedef int (*et_pred)(const struct engine_view *v, void *arg);
int et_wait_for(struct engine *e, struct engine_view *v, et_pred pred, void *arg);
int et_total_at_least(const struct engine_view *v, void *arg); /* arg: uint64_t */
int et_n_at_least(const struct engine_view *v, void *arg);     /* arg: uint64_t */
int et_attrs_ready(const struct engine_view *v, void *arg);

/* Runs the engine flat out until its epoch has n impacts, then pauses and
 * syncs (commands sent before are applied first).  0 on timeout. */
int et_run_until(struct engine *e, struct engine_view *v, uint64_t n);

/* Impact i of the view, 0 the oldest (0 <= i < v->count). */
const struct engine_impact *et_at(const struct engine_view *v, int i);

#endif
