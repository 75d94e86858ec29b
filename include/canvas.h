/* canvas: character plotting into an in-memory grid of cells (the leaf layer).
 *
 * The canvas knows nothing of curses and nothing of the model.  A view draws
 * into a struct canvas; the TUI blits the grid with ncurses (using
 * canvas_row_diff to send only what changed) and the snapshot writer exports
 * the very same grid as .txt, .ans or .svg, so tests and screenshots see
 * exactly what the terminal shows.
 *
 * Pieces:
 *   grid     cells of (glyph, fg, bg, attr); a mode chosen at creation
 *            (CANVAS_BRAILLE: any Unicode glyph; CANVAS_ASCII: every stored
 *            glyph is a byte 32..126, non-ASCII input is replaced on entry)
 *            and a colour depth (256, 8, none) honoured by layers and export.
 *   plot     struct canvas_plot: a pixel layer over a rectangle of the grid
 *            with data coordinates: braille dots (2x4 per cell) or half
 *            blocks (1x2 per cell), points, lines, density counts, colour
 *            ramps.  It accumulates, then renders onto the canvas.
 *   axes     struct canvas_axes: layout (outer rectangle -> plot rectangle),
 *            frame, "nice" ticks and labels, titles; legend, reference lines.
 *   export   txt / ANSI / SVG to a FILE* (files: outfile.h).
 *
 * Threads: no mutable global state; distinct canvases (and plots) may be used
 * from distinct threads at once.  One canvas must not be used by two threads
 * at the same time without the caller's locking.
 *
 * Ownership: every *_create / canvas_copy result is owned by the caller and
 * released with the matching *_free.  Strings passed in are borrowed only for
 * the duration of the call unless said otherwise.  Allocation failure is
 * fatal (xalloc.h), so nothing here returns NULL for lack of memory.
 *
 * Bad input never crashes and never writes outside the grid: coordinates
 * outside the grid or plot are ignored (clipped), negative sizes count as 0,
 * colours outside -1..255 count as CANVAS_COLOR_DEFAULT, non-finite data are
 * skipped, degenerate or non-finite data ranges are widened.
 *
 * Example (a scatter with axes, then a snapshot):
 *
 *     struct canvas *c = canvas_create(80, 24, CANVAS_BRAILLE);
 *     canvas_set_depth(c, CANVAS_DEPTH_256);
 *     struct canvas_axes ax = {
 *         .outer = {0, 0, 80, 24},
 *         .x_min = 0, .x_max = 6.283, .y_min = -3, .y_max = 3,
 *         .title = "impact section", .x_title = "phase", .y_title = "v",
 *         .fg = CANVAS_COLOR_DEFAULT,
 *     };
 *     canvas_axes_layout(&ax);            // fills ax.map, ticks, ax.shown
 *     canvas_axes_draw(c, &ax);
 *     canvas_hline(c, &ax.map, 0.0, 244, CANVAS_LINE_DASHED);
 *     struct canvas_plot *p = canvas_plot_create(&ax.map, CANVAS_PLOT_DOTS);
 *     for (int i = 0; i < n; i++)
 *         canvas_plot_point(p, x[i], y[i], 196);
 *     canvas_plot_render(p, c);
 *     canvas_plot_free(p);
 *     canvas_export(c, f, CANVAS_FMT_SVG);
 *     canvas_free(c);
 */
#ifndef RATTLE_CANVAS_H
#define RATTLE_CANVAS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* ------------------------------------------------------------------ grid */

enum canvas_mode {
    CANVAS_BRAILLE, /* UTF-8: braille dots, half blocks, box drawing allowed */
    CANVAS_ASCII    /* only bytes 32..126 are ever stored or produced */
};

/* Colour depth: what renderers and exporters may use.  Cells always store
 * the colour as given (0..255); the depth is applied when layers choose
 * glyphs/colours and when the grid is exported or blitted. */
enum canvas_depth {
    CANVAS_DEPTH_NONE = 0, /* no colour at all (NO_COLOR); bold is kept */
    CANVAS_DEPTH_8 = 8,    /* the 8 basic ANSI colours 0..7 */
    CANVAS_DEPTH_256 = 256 /* xterm-256 palette */
};

#define CANVAS_COLOR_DEFAULT (-1) /* the terminal's default fg or bg */
#define CANVAS_ATTR_BOLD 1u

/* Largest width or height accepted by canvas_create / canvas_resize; larger
 * requests are clamped (a grid is a screen or a screenshot, not an image). */
#define CANVAS_MAX_DIM 4096

struct canvas_cell {
    uint32_t glyph; /* Unicode code point, never a control character */
    int16_t fg;     /* 0..255 or CANVAS_COLOR_DEFAULT */
    int16_t bg;     /* 0..255 or CANVAS_COLOR_DEFAULT */
    uint8_t attr;   /* CANVAS_ATTR_* bits */
};

/* A rectangle of cells; w or h <= 0 means empty. */
struct canvas_rect {
    int x, y, w, h;
};

struct canvas; /* opaque */

/* New w x h grid of blank cells (' ', default colours), depth 256.
 * w, h < 0 count as 0 (a 0-size canvas is valid and draws nothing). */
struct canvas *canvas_create(int w, int h, enum canvas_mode mode);
void canvas_free(struct canvas *c); /* NULL is fine */

int canvas_width(const struct canvas *c);
int canvas_height(const struct canvas *c);
enum canvas_mode canvas_mode(const struct canvas *c);
void canvas_set_depth(struct canvas *c, enum canvas_depth depth);
enum canvas_depth canvas_depth(const struct canvas *c);

/* All cells blank. */
void canvas_clear(struct canvas *c);
/* Cells of r blank (clipped to the grid). */
void canvas_clear_rect(struct canvas *c, const struct canvas_rect *r);
/* New size; the overlapping top-left part is kept, new cells are blank. */
void canvas_resize(struct canvas *c, int w, int h);
/* A new canvas equal to c (size, mode, depth, cells). */
struct canvas *canvas_copy(const struct canvas *c);
/* dst becomes equal to src (resized as needed). */
void canvas_copy_into(struct canvas *dst, const struct canvas *src);

/* The cell at (x, y), or NULL outside the grid.  The pointer is valid until
 * the next resize/free of c. */
const struct canvas_cell *canvas_cell(const struct canvas *c, int x, int y);
/* Sets one cell; ignored outside the grid.  In ASCII mode a non-ASCII glyph
 * is replaced by its fallback (braille -> density character as in
 * canvas_braille_ascii, box drawing -> - | +, blocks -> #, others -> ?);
 * control characters, surrogates and values > U+10FFFF become '?'. */
void canvas_set_cell(struct canvas *c, int x, int y, uint32_t glyph, int fg,
                     int bg, unsigned attr);
/* Writes UTF-8 text from (x, y) rightwards, one code point per cell, at most
 * max_cells cells (max_cells < 0: no limit) and clipped to the grid row.
 * Invalid UTF-8 becomes U+FFFD ('?' in ASCII mode).  Wide (CJK) characters
 * are not supported: each code point takes one cell.  Returns the number of
 * code points consumed, including any clipped off (so callers can measure);
 * see canvas_utf8_len to measure without drawing. */
int canvas_text(struct canvas *c, int x, int y, const char *utf8,
                int max_cells, int fg, int bg, unsigned attr);
/* Number of code points (= cells) in a UTF-8 string; NULL counts as 0. */
int canvas_utf8_len(const char *utf8);

/* ----------------------------------------------------------------- diff */

/* 1 if the cells are equal in every field (two NULLs are equal). */
int canvas_cell_equal(const struct canvas_cell *a, const struct canvas_cell *b);
/* 1 if row y differs between a and b, 0 if equal.  On 1, [*x0, *x1) is the
 * smallest span of columns holding every difference (either pointer may be
 * NULL).  Canvases of different widths differ over the whole wider row; a
 * row missing from one canvas differs entirely. */
int canvas_row_diff(const struct canvas *a, const struct canvas *b, int y,
                    int *x0, int *x1);

/* --------------------------------------------------------------- colour */

/* Nearest of the 8 basic colours.  0..7 map to themselves; for 8..255 the
 * palette RGB is taken and a channel counts as "on" if it is at least half
 * the brightest channel, unless the brightest is below 64 (then black): so
 * hue is kept (dark red -> red, orange -> yellow) and greys from 64 up map to
 * white.  CANVAS_COLOR_DEFAULT (and any invalid value) maps to itself/-1. */
int canvas_color_to_8(int color);
/* The colour to emit at a depth: 256 -> color, 8 -> canvas_color_to_8,
 * none -> CANVAS_COLOR_DEFAULT.  For blitters and exporters. */
int canvas_color_at_depth(int color, enum canvas_depth depth);
/* xterm default RGB of a palette index into rgb[3]; returns 0, or -1 (and
 * leaves rgb alone) for CANVAS_COLOR_DEFAULT / invalid indices. */
int canvas_color_rgb(int color, uint8_t rgb[3]);
/* Nearest xterm-256 index (cube 16..231 or grey 232..255) to an RGB. */
int canvas_color_from_rgb(int r, int g, int b);

enum canvas_ramp {
    CANVAS_RAMP_HEAT, /* dark red -> red -> yellow -> white */
    CANVAS_RAMP_GREY, /* dark grey -> white */
    CANVAS_RAMP_BLUE  /* dark blue -> blue -> cyan -> white */
};
/* Number of distinct colours of a ramp at a depth (>= 8 at 256; 1..3 at 8;
 * 0 at none, where density is shown by glyphs instead). */
int canvas_ramp_steps(enum canvas_ramp ramp, enum canvas_depth depth);
/* Colour for t in [0, 1] (clamped; NaN counts as 0); brightness never
 * decreases with t.  CANVAS_COLOR_DEFAULT at depth none. */
int canvas_ramp_color(enum canvas_ramp ramp, double t, enum canvas_depth depth);

/* ----------------------------------------------------------------- plot */

/* Data coordinates over a rectangle of cells.  x0 maps to the left edge and
 * x1 to the right edge, y0 to the bottom and y1 to the top (x0 > x1 or
 * y0 > y1 gives a reversed axis).  Users fill it themselves or take the one
 * canvas_axes_layout computes. */
struct canvas_map {
    struct canvas_rect area;
    double x0, x1, y0, y1;
};

/* Widens a degenerate range in place: non-finite ends are replaced, equal
 * (or relatively equal, within 1e-12) ends move apart by 10% of |value| (or
 * by 1 around 0), so hi - lo is always finite and non-zero afterwards.
 * Keeps the orientation (lo > hi stays reversed). */
void canvas_range_fix(double *lo, double *hi);
/* Cell holding data point (x, y): returns 1 and sets *cx, *cy (grid
 * coordinates) if the point lies in the map's range, else 0.  Either pointer
 * may be NULL.  The map's range is fixed with canvas_range_fix first. */
int canvas_map_cell(const struct canvas_map *m, double x, double y, int *cx,
                    int *cy);

enum canvas_plot_kind {
    CANVAS_PLOT_DOTS, /* braille: 2 x 4 pixels per cell */
    CANVAS_PLOT_HALF  /* half blocks: 1 x 2 pixels per cell */
};

struct canvas_plot; /* opaque: marks + density counts over a map */

/* New empty layer over m (copied; its range is fixed by canvas_range_fix).
 * An empty area gives a layer with no pixels, on which everything is a
 * no-op. */
struct canvas_plot *canvas_plot_create(const struct canvas_map *m,
                                       enum canvas_plot_kind kind);
void canvas_plot_free(struct canvas_plot *p); /* NULL is fine */
/* Removes all marks and counts. */
void canvas_plot_clear(struct canvas_plot *p);
/* Pixel size: DOTS (2w, 4h), HALF (w, 2h).  Pixel (0, 0) is top-left. */
void canvas_plot_size(const struct canvas_plot *p, int *pw, int *ph);
/* Pixel of data point (x, y); 1 if inside the range (ends included), else 0
 * (then *px, *py are untouched).  Both pointers required. */
int canvas_plot_pixel_of(const struct canvas_plot *p, double x, double y,
                         int *px, int *py);

/* Marks.  DOTS: sets the dot and makes color the colour of its cell (last
 * write wins).  HALF: sets the pixel to color (CANVAS_COLOR_DEFAULT erases).
 * Out-of-range points are ignored. */
void canvas_plot_point(struct canvas_plot *p, double x, double y, int color);
void canvas_plot_pixel(struct canvas_plot *p, int px, int py, int color);
/* Segment from (xa, ya) to (xb, yb): clipped to the range, then Bresenham on
 * the pixel grid (both end pixels included). */
void canvas_plot_line(struct canvas_plot *p, double xa, double ya, double xb,
                      double yb, int color);

/* Density: adds 1 to the count of the pixel holding (x, y) / adds n to pixel
 * (px, py).  Counts saturate at UINT32_MAX. */
void canvas_plot_count(struct canvas_plot *p, double x, double y);
void canvas_plot_count_pixel(struct canvas_plot *p, int px, int py,
                             uint32_t n);
/* Largest count so far (0 when empty). */
uint32_t canvas_plot_max_count(const struct canvas_plot *p);

/* Draws the marks onto c, in the map's area, touching only cells with at
 * least one mark (so layers and decorations compose).
 *   DOTS, braille mode: U+2800 + dot bits (dots 1,2,3,7 = left column top to
 *     bottom, bits 0x01 0x02 0x04 0x40; dots 4,5,6,8 = right column, bits
 *     0x08 0x10 0x20 0x80), fg = the cell's colour, bg kept.
 *   DOTS, ASCII mode: canvas_braille_ascii of the bits.
 *   HALF, braille mode with colour: top and bottom set and different:
 *     U+2580 fg = top, bg = bottom; equal: U+2588 fg = bg = colour; only
 *     top: U+2580 fg = top, bg kept; only bottom: U+2584 fg = bottom.
 *   HALF, ASCII mode or depth none: canvas_half_ascii of the top pixel's
 *     colour (the bottom one's if the top is unset), fg = that colour. */
void canvas_plot_render(const struct canvas_plot *p, struct canvas *c);

#define CANVAS_DENSITY_LOG 1u /* level = log(1+n) / log(1+max) */
/* Draws the density counts onto c (cells with no count are untouched).  A
 * pixel's level t = n / max (or logarithmic) in (0, 1].
 *   with colour: DOTS sets every dot with n > 0, cell fg = ramp(max t of the
 *     cell); HALF colours each pixel with ramp(t) as in canvas_plot_render.
 *     In ASCII mode DOTS cells use the dot-count character, HALF cells use
 *     the density character of the cell's max t.
 *   depth none: DOTS in braille mode shows a dot if its t exceeds an ordered
 *     dither threshold (Bayer 2x4: dots light up in the order
 *     (0,0) (0,2) (1,1) (1,3) (1,0) (1,2) (0,1) (0,3) as t passes k/8), so
 *     sparse areas are thin and dense ones solid (a cell with any count
 *     keeps at least its densest dot); otherwise (ASCII, or HALF)
 *     each cell gets canvas_density_ascii(max t of the cell). */
void canvas_plot_render_density(const struct canvas_plot *p, struct canvas *c,
                                enum canvas_ramp ramp, unsigned flags);

/* The key to density shading on row y from x: "sparse ", steps swatches
 * (2..16) for the levels t = 1/steps .. 1, " dense" -- in all
 * 7 + steps + 6 cells, or nothing (returns 0) if max_cells is fewer.
 * With colour (depth not none, ncolors > 0): full cells (U+28FF, '#' in
 * ASCII) in colors[] spread over the swatches (the colours a caller's
 * density uses, sparse first).  Depth none: the glyph
 * canvas_plot_render_density gives a cell of uniform level t (the
 * dither pattern in braille, canvas_density_ascii in ASCII).  Text in fg.
 * Returns the cells drawn. */
int canvas_density_key(struct canvas *c, int x, int y, int max_cells,
                       const int *colors, int ncolors, int steps, int fg);

/* ASCII fallbacks, documented here because tests and users rely on them.
 * Braille bits -> by number of dots set: 0 ' ', 1 '.', 2 ':', 3-5 '*',
 * 6-8 '#'. */
char canvas_braille_ascii(unsigned bits);
/* Half-block colour -> glyph chosen by the basic colour (canvas_color_to_8)
 * so that distinct basins stay distinct without colour:
 * black '.', red '#', green '+', yellow 'o', blue '*', magenta 'x',
 * cyan '=', white '@'; CANVAS_COLOR_DEFAULT ' '. */
char canvas_half_ascii(int color);
/* Density level t in [0, 1] -> " .:-=+*#%@": t <= 0 (or NaN) ' ', otherwise
 * one of the 9 non-blank characters, increasing with t. */
char canvas_density_ascii(double t);

/* ----------------------------------------------------------------- axes */

#define CANVAS_MAX_TICKS 32

/* Nice ticks: the smallest step s = m * 10^k (m in 1, 2, 5) such that the
 * multiples of s inside [lo, hi] (ends included, with a 1e-9 relative
 * tolerance) are at most max_ticks; writes them ascending to out (at most
 * cap), stores s in *step (may be NULL) and returns how many.  Returns 0 for
 * max_ticks < 1, cap < 1 or a non-finite / empty range (lo > hi is swapped). */
int canvas_ticks(double lo, double hi, int max_ticks, double *out, int cap,
                 double *step);
/* Formats a tick value for a given step: fixed point with just enough
 * decimals for the step ("0.5", "-2", "1.25"), exponent form ("1.5e-07")
 * when the step is below 1e-6 or |v| >= 1e7.  Locale-independent; -0 is
 * printed as 0.  Returns the length (snprintf style: the text is cut to
 * cap - 1 bytes and NUL-terminated when cap > 0). */
int canvas_tick_label(double v, double step, char *buf, size_t cap);

/* Decorations canvas_axes_layout may keep; ax.shown says which survived. */
#define CANVAS_AXES_FRAME   0x01u /* left and bottom axis lines with ticks */
#define CANVAS_AXES_XLABELS 0x02u
#define CANVAS_AXES_YLABELS 0x04u
#define CANVAS_AXES_TITLE   0x08u
#define CANVAS_AXES_XTITLE  0x10u
#define CANVAS_AXES_YTITLE  0x20u
#define CANVAS_AXES_BOX     0x40u /* top and right lines (only if .box) */

/* Axis scales (struct canvas_axes.scale).  LOG: the data coordinates of
 * that axis are log10 of the values (the caller plots log10(v)); ticks sit
 * at m 10^k (m from 1..9, 1 2 5, 1 3 or 1, whichever is the richest that
 * fits; every few decades on a wide range; linear nice values on a range
 * narrower than one step) and are labelled with the VALUE ("0.003", "0.01",
 * "1e-05"), not its log.  INT: only whole-number ticks (counts). */
#define CANVAS_SCALE_LOG_X 0x01u
#define CANVAS_SCALE_LOG_Y 0x02u
#define CANVAS_SCALE_INT_X 0x04u
#define CANVAS_SCALE_INT_Y 0x08u

/* Axes: fill the inputs, call canvas_axes_layout, then canvas_axes_draw;
 * plot into .map.  Layout: optional title row (plot title centred, y title
 * at the left of the same row), the plot area, the x axis line, x tick
 * labels, x title row; on the left the y tick labels (right-aligned) and the
 * y axis line.  When the outer rectangle is too small, decorations are
 * dropped in this order: y title, x title, title, y labels, x labels, frame
 * (then the plot area is the whole outer rectangle, possibly empty); tick
 * labels that would overlap are thinned first by choosing fewer ticks. */
struct canvas_axes {
    /* inputs */
    struct canvas_rect outer;
    double x_min, x_max, y_min, y_max; /* fixed in place by layout */
    const char *title, *x_title, *y_title; /* NULL or "" = none; borrowed
                                              until canvas_axes_draw returns */
    int fg;          /* colour of frame, ticks and labels */
    unsigned hide;   /* CANVAS_AXES_* bits the caller does not want */
    int box;         /* non-zero: also draw the top and right lines */
    unsigned scale;  /* CANVAS_SCALE_* bits (0: linear axes) */
    /* outputs of canvas_axes_layout */
    struct canvas_map map; /* plot area and data range */
    unsigned shown;        /* CANVAS_AXES_* bits that will be drawn */
    int nx, ny;            /* number of ticks */
    double xticks[CANVAS_MAX_TICKS], yticks[CANVAS_MAX_TICKS]; /* data coordinates */
    double xstep, ystep;   /* label steps (0 on a log axis) */
};

/* Computes map, shown and ticks from outer, ranges, titles and hide.  Never
 * fails; the plot area may be empty for a tiny outer rectangle.  A negative
 * outer size becomes 0, and one reaching past INT_MAX is cut. */
void canvas_axes_layout(struct canvas_axes *ax);
/* Draws what ax->shown says, clipped to ax->outer and to the grid.  Does not
 * clear the area first. */
void canvas_axes_draw(struct canvas *c, const struct canvas_axes *ax);

struct canvas_legend_entry {
    const char *label; /* UTF-8 */
    int color;         /* marker colour */
    uint32_t marker;   /* glyph, e.g. 0x25CF; 0 = U+2588 full block ('#') */
};
/* A legend box in the top-right corner of area: one entry per row, marker,
 * space, label; the rows are cleared first so the legend is readable over
 * data.  Labels (in colour fg) are truncated to the area; entries beyond
 * its height are dropped.  Returns the number of entries drawn. */
int canvas_legend(struct canvas *c, const struct canvas_rect *area,
                  const struct canvas_legend_entry *entries, int n, int fg);

#define CANVAS_LINE_DASHED 1u /* every other cell */
#define CANVAS_LINE_UNDER  2u /* only on blank cells: data stay on top */
/* Reference lines across the map's area at data y (hline) or data x (vline);
 * nothing if the value is outside the range.  Glyphs '─' '│' ('-' '|' in
 * ASCII mode); dashed: only every other cell, starting at the area's first.
 * The cells' background is kept. */
void canvas_hline(struct canvas *c, const struct canvas_map *m, double y,
                  int fg, unsigned flags);
void canvas_vline(struct canvas *c, const struct canvas_map *m, double x,
                  int fg, unsigned flags);

/* --------------------------------------------------------------- export */

enum canvas_format {
    CANVAS_FMT_TXT,  /* UTF-8 (or ASCII) text, trailing blanks trimmed */
    CANVAS_FMT_ANSI, /* text with SGR escapes at the canvas depth */
    CANVAS_FMT_SVG   /* monospace text cells, <rect> per background run */
};

/* UTF-8 bytes of row y, every cell (no trimming, no colour), NUL-terminated
 * in buf if cap > 0, never splitting a code point.  Returns the number of
 * bytes the whole row needs, without the NUL (4 * width + 1 always
 * suffices); 0 for a row outside the grid. */
size_t canvas_row_utf8(const struct canvas *c, int y, char *buf, size_t cap);

/* Writes the grid to f in a format.  Returns 0, or -1 on a write error
 * (errno as left by stdio; EINVAL for an unknown format). */
int canvas_export(const struct canvas *c, FILE *f, enum canvas_format fmt);
/* Format from a file name's extension: .txt, .ans/.ansi, .svg; -1 if none. */
int canvas_format_from_path(const char *path);

/* Encodes a code point as UTF-8 into out (4 bytes room); returns the length.
 * Invalid code points are encoded as U+FFFD. */
int canvas_utf8_encode(uint32_t cp, char out[4]);

#endif
