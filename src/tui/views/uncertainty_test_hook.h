/* uncertainty_test_hook.h: a hook for the unit tests that draw every view
 * (tests/unit/test_tui.c, test_tui_views.c), not for programs. */
#ifndef RATTLE_UNCERTAINTY_TEST_HOOK_H
#define RATTLE_UNCERTAINTY_TEST_HOOK_H

/* The samples the uncertainty views created from now on start with: n in
 * 1 .. 600 (the view's own count); anything else restores 600.  Called
 * from the thread that creates the views, while none is being created. */
void ui_uncertainty_test_samples(int n);

#endif
