/* tui_feed: the engine's publications without the engine thread, for
 * headless snapshots (rattle snapshot) and benchmarks.
 *
 * ui_feed_run runs the same orbit as the engine (orbit_init with stream 0
 * and Lyapunov on, engine.h "DETERMINISM") for a given number of impacts
 * on the caller's thread, labels the impacts the way the engine does
 * (attr_find with the engine's sample count, budget and seed 1; proximity
 * tolerance cfg->label_tol), bins the density histogram, and fills a
 * struct engine_view as engine_sync would after a barrier: one epoch
 * (number 0), the newest impacts in the ring.  Deterministic: one config
 * and count, one view, on every machine.
 */
#ifndef RATTLE_TUI_FEED_H
#define RATTLE_TUI_FEED_H

#include <stdint.h>

#include "engine.h"

/* v must have been set up with engine_view_init.  Returns 0, or -1 with a
 * static message in *err (bad parameters or initial condition). */
int ui_feed_run(const struct engine_config *cfg, uint64_t impacts, struct engine_view *v,
                const char **err);

#endif
