/* safe_plot: the safe-operation chart of `rattle safe --alpha LO:HI:N
 * --plot FILE` drawn on a canvas (CLI-private; the numbers are safe.h's and
 * cmd_safe.c's).
 *
 * One panel per ordered pair of attractors (the first 12; side by side, two to a row),
 * alpha on the x axis, log10 sigma on the y axis (labelled with sigma, one
 * scale for all panels), the band sigma_safe .. sigma_hop shaded with ':'
 * (interpolated linearly in log sigma between neighbouring alphas where
 * both ends exist), and one glyph per series at each alpha, drawn in this
 * order so the bracket stays on top: '#' sigma at rate 1e-9, '*' sigma at
 * rate 1e-6, 'v' sigma_safe, '^' sigma_hop.  Missing, zero or non-finite
 * values are skipped.  Title on the first row, legend on the last.  The
 * glyphs are ASCII whatever the mode, so the chart reads without colour.
 */
#ifndef RATTLE_SAFE_PLOT_H
#define RATTLE_SAFE_PLOT_H

#include "canvas.h"

#define SAFE_PLOT_SERIES 4 /* sigma_safe, sigma_hop, rate 1e-6, rate 1e-9 */
#define SAFE_PLOT_MIN_W 40
#define SAFE_PLOT_MIN_H 12

struct safe_plot_row {
    double alpha;
    char from[12], to[12];
    double s[SAFE_PLOT_SERIES];
};

/* A new w x h canvas (clamped to at least SAFE_PLOT_MIN_W x
 * SAFE_PLOT_MIN_H; mode as given) with the chart of rows[0..n) over alpha
 * lo .. hi; rows of one pair in increasing alpha.  n = 0 gives the frame
 * and a line saying there was no pair.  The caller frees the canvas. */
struct canvas *safe_plot_render(const struct safe_plot_row *rows, int n, double lo,
                                double hi, int w, int h, enum canvas_mode mode);

#endif
