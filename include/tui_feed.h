/* tui_feed: the engine's publications without the engine thread, for
 * headless snapshots (rattle snapshot) and benchmarks.
 *
 * ui_feed_run runs the engine's per-impact path (engine_step, engine.h) on
 * the caller's thread for a given number of impacts, as the engine would
 * with its attractors known from the first impact (attr_find with the
 * engine's settings, engine_attr_config) and no basin grid, and fills a
 * struct engine_view as engine_sync would after a barrier: one epoch
 * (number 0), paused, the newest impacts in the ring, the histogram, the
 * status with its hop statistics.  Deterministic: one config and count,
 * one view, on every machine.
 */
#ifndef RATTLE_TUI_FEED_H
#define RATTLE_TUI_FEED_H

#include <stdint.h>

#include "engine.h"

/* v must have been set up with engine_view_init (its ring, histogram and
 * status are replaced).  Returns 0, or -1 with a static message in *err
 * (a config engine_create would refuse). */
int ui_feed_run(const struct engine_config *cfg, uint64_t impacts, struct engine_view *v,
                const char **err);

#endif
