/* onset_test_hook.h: a hook for the onset view's unit test
 * (tests/unit/test_tui_onset.c), not for programs. */
#ifndef RATTLE_ONSET_TEST_HOOK_H
#define RATTLE_ONSET_TEST_HOOK_H

/* Smaller jobs for state (from ui_view_onset.create), before its first
 * update: the safe job's finest grid (64 .. 8192; its coarsest becomes
 * the same when smaller than safe_default_config's), nrare AMS points
 * over the range after the one at the current sigma (0 .. 6; 0: that one
 * only, 1: sigma_hop) and the sweep's impacts per run (1000 .. 50000).  A
 * value out of range leaves its setting alone. */
void ui_onset_test_sizes(void *state, int grid, int nrare, int impacts);

#endif
