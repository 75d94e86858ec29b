/* viewtab.c: the table of views.  To add a view: write
 * src/tui/views/NAME.c defining `const struct ui_view_def ui_view_NAME`,
 * declare it below and add one row.  The order is the Tab order; the
 * `dashboard` field of each view orders the dashboard. */
#include <stdlib.h>
#include <string.h>

#include "tui_view.h"

extern const struct ui_view_def ui_view_timeseries;
extern const struct ui_view_def ui_view_section;
extern const struct ui_view_def ui_view_phase;
extern const struct ui_view_def ui_view_lyapunov;
extern const struct ui_view_def ui_view_bifurcation;
extern const struct ui_view_def ui_view_basins;      /* 6 (issue 4) */
extern const struct ui_view_def ui_view_uncertainty; /* 7 (issue 4) */
extern const struct ui_view_def ui_view_hop;   /* 8 (issue 5) */
extern const struct ui_view_def ui_view_onset; /* 9 (issue 5) */
extern const struct ui_view_def ui_view_branches; /* 0: continued branches */

const struct ui_view_def *const ui_view_table[] = {
    &ui_view_timeseries,
    &ui_view_section,
    &ui_view_phase,
    &ui_view_lyapunov,
    &ui_view_bifurcation,
    &ui_view_basins,
    &ui_view_uncertainty,
    &ui_view_hop,
    &ui_view_onset,
    &ui_view_branches,
};
const int ui_view_count = (int)(sizeof ui_view_table / sizeof ui_view_table[0]);

int ui_view_find(const char *name)
{
    for (int i = 0; i < ui_view_count; i++) {
        const struct ui_view_def *v = ui_view_table[i];
        if (!strcmp(name, v->name) || (name[0] == v->key && name[1] == '\0'))
            return i;
    }
    /* a unique prefix */
    int found = -1;
    size_t n = strlen(name);
    for (int i = 0; i < ui_view_count && n > 0; i++)
        if (!strncmp(name, ui_view_table[i]->name, n)) {
            if (found >= 0)
                return -1;
            found = i;
        }
    return found;
}
