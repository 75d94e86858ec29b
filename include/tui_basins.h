/* tui_basins: the pure pieces of the basin view (src/tui/views/basins.c)
 * and of its overlay, apart from the view so they can be unit-tested.
 *
 *   crossings   the crossings of the section s = s_sec by the flight that
 *               ended at a published impact (with the core's certified
 *               finder, section.h);
 *   colours     the fill colour of a basin code and the marker colour of an
 *               overlay point in that basin, and the lookup of a point in a
 *               running basin job.
 * The zoom box is the zoom views' (tui_view.h).
 *
 * Everything here is pure (no globals, no I/O, no curses).
 */
#ifndef RATTLE_TUI_BASINS_H
#define RATTLE_TUI_BASINS_H

#include "basin.h"
#include "engine.h"
#include "model.h"
#include "tui.h"

/* ---- section crossings --------------------------------------------------- */

/* A crossing of the section: the state there (v, tau mod 2 pi). */
struct ui_crossing {
    double v, tau_mod;
};

/* The crossings of the flight that ended at a published impact (engine.h:
 * launch phase / position / velocity, alpha_eff, delta).  For an impact
 * after a sticking phase (im->stuck) delta includes the time on the wall,
 * so the free flight's duration is found again with map_find_impact from
 * the launch; a flight that cannot be redone is skipped (returns 0).
 * Returns the number stored in out (at most cap). */
int ui_cross_impact(const struct model_params *p, const struct engine_impact *im,
                    double s_sec, struct ui_crossing *out, int cap);

/* ---- colours ---------------------------------------------------------------- */

/* Fill colour of a basin code: an attractor index takes its label colour
 * (ui_label_color, so A and B look the same in every view); ATTR_NEW_CYCLE
 * ("other") theme->label[3]; ATTR_CHAOS theme->chaotic; ATTR_UNRESOLVED
 * theme->unknown; ATTR_FAILED theme->error; BASIN_PENDING
 * CANVAS_COLOR_DEFAULT (not drawn). */
int ui_basin_fill_color(const struct ui_theme *t, int code, int chaotic);
/* Marker colour of an overlay point lying in a cell of that code, chosen to
 * stand out on that basin's fill: attractor k takes the k % 6-th of yellow
 * 226, white 231, magenta 201, green 46, cyan 51, black 16 (A yellow on
 * red, B white on blue, in both themes); every other code black 16, a
 * pending cell white 231.
 */
int ui_basin_marker_color(int code);

/* Looks up a point of the section in a basin job (running or finished):
 * the code of its cell (basin_spec_locate, then basin_job_peek, so a coarse
 * picture already answers), BASIN_PENDING if that cell and its coarse
 * neighbours are not computed yet.  Returns 0 and *code, or -1 when the
 * point is outside the job's grid. */
int ui_basin_lookup(const struct basin_job *job, double v, double tau, int *code);

#endif
