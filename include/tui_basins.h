/* tui_basins: the pure pieces of the basin view (src/tui/views/basins.c)
 * and of its overlay, apart from the view so they can be unit-tested.
 *
 *   crossings   every crossing of a section s = s_sec by an exact flight
 *               (flight.h) in the open interval (0, T), certified
 *               (src/tui/views/section_cross.c);
 *   box         the zoom box arithmetic of the basin map;
 *   colours     the fill colour of a basin code and the marker colour of an
 *               overlay point in that basin, and the lookup of a point in a
 *               running basin job.
 *
 * Everything here is pure (no globals, no I/O, no curses).
 */
#ifndef RATTLE_TUI_BASINS_H
#define RATTLE_TUI_BASINS_H

#include "basin.h"
#include "engine.h"
#include "flight.h"
#include "model.h"
#include "tui.h"

/* ---- section crossings --------------------------------------------------- */

/* Times t in (0, T) at which the flight f has s(t) = s_sec, ascending, into
 * t_out (at most cap; returns how many were found, which may exceed cap:
 * only the first cap are stored).  f->s0 is the launch position.
 *
 * METHOD.  g(t) = s(t) - s_sec is smooth with |g''| <= M = alpha + beta|c|
 * (flight_bound_acc at t = 0, valid for all t >= 0).  [0, T] is subdivided:
 * on [c - h, c + h], Taylor with remainder gives |g(t) - g(c) - g'(c)(t-c)|
 * <= M h^2 / 2, so the interval is dropped when |g(c)| > |g'(c)| h + M h^2/2
 * (no root there); when |g'(c)| > M h, g is strictly monotone on it, so it
 * holds a root exactly when g changes sign between its ends, and the root
 * is refined by bracketed Newton (bisection fallback) to ~1e-15 relative.
 * Otherwise the interval is halved.  So every transversal crossing is found
 * and none is spurious (up to rounding in g, ~1e-15).  A tangency (a double
 * root, g and g' both ~0) is not a crossing: it is reported only if g
 * changes sign across an interval shorter than UI_CROSS_TINY, once.
 * Ends: a start exactly on the section (g(0) = 0, the initial condition of
 * an epoch) is not a crossing: the sign at t = 0 is that of g just after
 * (the sign of v, or of s'' if v = 0).  s_sec must be inside the gap
 * (-1 < s_sec < 0), so the impact at T is never on it. */
#define UI_CROSS_TINY 1e-12
int ui_cross_flight(const struct flight *f, double T, double s_sec, double *t_out, int cap);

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

/* ---- the zoom box ----------------------------------------------------------- */

/* A rectangle of the section: v0 in [v0, v1], tau0 in [t0, t1]. */
struct ui_box {
    double v0, v1, t0, t1;
};

#define UI_BOX_MOVE_FRACTION 20 /* arrows move the box by 1/20 of the view */
#define UI_BOX_RESIZE 0.1       /* + and - grow / shrink it by 10% per side */
#define UI_BOX_MIN_PIXELS 2     /* a box never shrinks below 2 x 2 pixels of the view */

/* The box e made to fit inside view (no larger than it, then moved in). */
void ui_box_clamp(struct ui_box *e, const struct ui_box *view);
/* The starting box of `x`: half the view's width and height, centred on
 * (v, t), clamped into view. */
struct ui_box ui_box_start(const struct ui_box *view, double v, double t);
/* A key on the box being edited: arrows move it by 1/UI_BOX_MOVE_FRACTION
 * of the view (up = larger tau0), + (or =) grows and - shrinks it by
 * UI_BOX_RESIZE of its size on each side, never below UI_BOX_MIN_PIXELS
 * pixels of a view of pw x ph pixels; then clamped into view.  Returns 1
 * if the key was one of these, else 0 (box unchanged). */
int ui_box_key(struct ui_box *e, const struct ui_box *view, int pw, int ph, int key);
/* The box covering every pixel between two pixels of a view of pw x ph
 * pixels (px right, py down from the top, as on the screen), both
 * included; pixels are clipped into the view. */
struct ui_box ui_box_from_pixels(const struct ui_box *view, int pw, int ph, int pxa, int pya,
                                 int pxb, int pyb);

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
