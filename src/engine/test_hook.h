/* test_hook.h: a hook for the engine's unit tests (tests/unit/test_engine*.c),
 * not for programs. */
#ifndef RATTLE_ENGINE_TEST_HOOK_H
#define RATTLE_ENGINE_TEST_HOOK_H

struct engine;

/* hold = 1: after its current chunk the engine stops advancing and stops
 * taking commands (so the queue can fill); hold = 0 releases it.
 * engine_barrier must not be called while held; engine_destroy may. */
void engine_test_hold(struct engine *e, int hold);

#endif
