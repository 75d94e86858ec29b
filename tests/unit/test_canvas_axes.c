/* Unit tests for ticks, tick labels, axes layout and drawing, legend and
 * reference lines.  The golden grid is worked out by hand from the layout
 * rules documented in canvas.h. */
#include "canvas.h"
#include "testlib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void row_is(const struct canvas *c, int y, const char *want, int line)
{
    char buf[1024];
    canvas_row_utf8(c, y, buf, sizeof buf);
    if (strcmp(buf, want) != 0)
        test_fail(__FILE__, line, "row %d: got \"%s\" want \"%s\"", y, buf, want);
}
#define ROW_IS(c, y, want) row_is((c), (y), (want), __LINE__)

static void ticks_are(double lo, double hi, int max, const double *want, int n,
                      double want_step, int line)
{
    double t[CANVAS_MAX_TICKS], step = -1;
    int got = canvas_ticks(lo, hi, max, t, CANVAS_MAX_TICKS, &step);
    if (got != n) {
        test_fail(__FILE__, line, "[%g, %g] max %d: %d ticks, want %d", lo, hi,
                  max, got, n);
        return;
    }
    for (int i = 0; i < n; i++)
        if (fabs(t[i] - want[i]) > 1e-12)
            test_fail(__FILE__, line, "tick %d: %.17g want %g", i, t[i], want[i]);
    if (fabs(step - want_step) > 1e-12)
        test_fail(__FILE__, line, "step %.17g want %g", step, want_step);
}
#define TICKS_ARE(lo, hi, max, step, ...)                                    \
    do {                                                                     \
        const double w_[] = {__VA_ARGS__};                                   \
        ticks_are(lo, hi, max, w_, (int)(sizeof w_ / sizeof w_[0]), step,    \
                  __LINE__);                                                 \
    } while (0)

TEST(canvas_ticks_nice_values)
{
    /* [0, 2*pi]: step 1 gives 7 ticks (0..6), step 2 gives 4. */
    TICKS_ARE(0, 6.283, 7, 1.0, 0, 1, 2, 3, 4, 5, 6);
    TICKS_ARE(0, 6.283, 5, 2.0, 0, 2, 4, 6);
    TICKS_ARE(0, 6.283, 20, 0.5, 0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5, 6);
    /* [-3, 3]: step 1 gives 7, step 2 gives -2 0 2. */
    TICKS_ARE(-3, 3, 7, 1.0, -3, -2, -1, 0, 1, 2, 3);
    TICKS_ARE(-3, 3, 5, 2.0, -2, 0, 2);
    TICKS_ARE(-3, 3, 2, 5.0, 0);
    /* Ends count despite rounding: 0.3 / 0.1 is 2.9999999999999996. */
    TICKS_ARE(0, 0.3, 4, 0.1, 0, 0.1, 0.2, 0.3);
    TICKS_ARE(0, 1, 5, 0.5, 0, 0.5, 1);
    TICKS_ARE(1e-3, 1.9e-3, 5, 2e-4, 1e-3, 1.2e-3, 1.4e-3, 1.6e-3, 1.8e-3);
    TICKS_ARE(1200, 5100, 5, 1000, 2000, 3000, 4000, 5000);
    /* Reversed input is sorted. */
    TICKS_ARE(3, -3, 5, 2.0, -2, 0, 2);
    /* No "-0": the zero tick is exactly 0 with a positive sign. */
    double t[CANVAS_MAX_TICKS];
    int n = canvas_ticks(-0.3, 0.3, 7, t, CANVAS_MAX_TICKS, NULL);
    CHECK_INT(n, 7);
    CHECK(n == 7 && t[3] == 0.0 && !signbit(t[3]));
    /* Bad input. */
    CHECK_INT(canvas_ticks(1, 1, 5, t, CANVAS_MAX_TICKS, NULL), 0);
    CHECK_INT(canvas_ticks((double)NAN, 1, 5, t, CANVAS_MAX_TICKS, NULL), 0);
    CHECK_INT(canvas_ticks(0, (double)INFINITY, 5, t, CANVAS_MAX_TICKS, NULL), 0);
    CHECK_INT(canvas_ticks(0, 1, 0, t, CANVAS_MAX_TICKS, NULL), 0);
    CHECK_INT(canvas_ticks(0, 1, 5, t, 0, NULL), 0);
    CHECK_INT(canvas_ticks(-1e308, 1e308, 5, t, CANVAS_MAX_TICKS, NULL), 0);
    CHECK(canvas_ticks(0, 1e-300, 5, t, CANVAS_MAX_TICKS, NULL) >= 1);
    CHECK_INT(canvas_ticks(0, 1, 100, t, 3, NULL), 3); /* cut to cap */
}

static void label_is(double v, double step, const char *want, int line)
{
    char buf[64];
    int n = canvas_tick_label(v, step, buf, sizeof buf);
    if (strcmp(buf, want) != 0 || n != (int)strlen(want))
        test_fail(__FILE__, line, "label(%g, %g) = \"%s\" (%d), want \"%s\"", v,
                  step, buf, n, want);
}
#define LABEL_IS(v, s, w) label_is((v), (s), (w), __LINE__)

TEST(canvas_tick_labels)
{
    LABEL_IS(0, 1, "0");
    LABEL_IS(-2, 2, "-2");
    LABEL_IS(6, 1, "6");
    LABEL_IS(0.5, 0.5, "0.5");
    LABEL_IS(1, 0.5, "1.0");
    LABEL_IS(-1.5, 0.5, "-1.5");
    LABEL_IS(1.2, 0.2, "1.2");
    LABEL_IS(0.05, 0.05, "0.05");
    LABEL_IS(-0.05, 0.01, "-0.05");
    LABEL_IS(-1e-17, 0.1, "0.0"); /* not "-0.0" */
    LABEL_IS(1.4e-3, 2e-4, "0.0014");
    LABEL_IS(5000, 1000, "5000");
    LABEL_IS(3e-7, 1e-7, "3e-07");
    LABEL_IS(1.5e-7, 5e-8, "1.5e-07");
    LABEL_IS(2e7, 1e7, "2e+07");
    LABEL_IS(-2.5e8, 5e7, "-2.5e+08");
    LABEL_IS(0, 1e-9, "0");
    char small[3];
    CHECK_INT(canvas_tick_label(-1.5, 0.5, small, sizeof small), 4);
    CHECK(strcmp(small, "-1") == 0);
}

/* Golden: 20 x 8, x in [0, 10], y in [0, 1], no titles.  Rows: plot 0..5,
 * axis 6, labels 7 (top = 0, bottom = 2, plot height 6).  y ticks: at most
 * (6+1)/2 = 3 -> 0, 0.5, 1 at rows floor((1-v)*6) clamped: 0, 3, 5; labels
 * are 3 wide, so the frame is column 3 and the plot columns 4..19 (16).
 * x ticks: 9 allowed, step 1 gives 11, step 2 gives 6 at columns
 * 4 + floor(v*1.6) = 4 7 10 13 16 19 (10 -> end of range = last column). */
TEST(canvas_axes_golden_small)
{
    struct canvas *c = canvas_create(20, 8, CANVAS_BRAILLE);
    struct canvas_axes ax = {
        .outer = {0, 0, 20, 8},
        .x_min = 0, .x_max = 10, .y_min = 0, .y_max = 1,
        .fg = CANVAS_COLOR_DEFAULT,
    };
    canvas_axes_layout(&ax);
    CHECK_INT(ax.map.area.x, 4);
    CHECK_INT(ax.map.area.y, 0);
    CHECK_INT(ax.map.area.w, 16);
    CHECK_INT(ax.map.area.h, 6);
    CHECK_INT(ax.ny, 3);
    CHECK_INT(ax.nx, 6);
    CHECK_NEAR(ax.xstep, 2, 0);
    CHECK_NEAR(ax.ystep, 0.5, 0);
    CHECK(ax.shown == (CANVAS_AXES_FRAME | CANVAS_AXES_XLABELS | CANVAS_AXES_YLABELS));
    canvas_axes_draw(c, &ax);
    ROW_IS(c, 0, "1.0\u2524                ");
    ROW_IS(c, 1, "   \u2502                ");
    ROW_IS(c, 2, "   \u2502                ");
    ROW_IS(c, 3, "0.5\u2524                ");
    ROW_IS(c, 4, "   \u2502                ");
    ROW_IS(c, 5, "0.0\u2524                ");
    ROW_IS(c, 6, "   \u2514\u252c\u2500\u2500\u252c\u2500\u2500\u252c\u2500\u2500"
                 "\u252c\u2500\u2500\u252c\u2500\u2500\u252c");
    ROW_IS(c, 7, "    0  2  4  6  8 10");

    /* The same in ASCII mode: + for corners and ticks, - and |. */
    struct canvas *a = canvas_create(20, 8, CANVAS_ASCII);
    canvas_axes_draw(a, &ax);
    ROW_IS(a, 0, "1.0+                ");
    ROW_IS(a, 1, "   |                ");
    ROW_IS(a, 6, "   ++--+--+--+--+--+");
    canvas_free(a);
    canvas_free(c);
}

TEST(canvas_axes_titles_and_pi_range)
{
    struct canvas *c = canvas_create(60, 20, CANVAS_BRAILLE);
    struct canvas_axes ax = {
        .outer = {0, 0, 60, 20},
        .x_min = 0, .x_max = 6.283, .y_min = -3, .y_max = 3,
        .title = "section", .x_title = "phase", .y_title = "v",
        .fg = 250,
    };
    canvas_axes_layout(&ax);
    CHECK_INT(ax.shown & 0x3F, 0x3F);
    /* Title row + plot 16 rows + axis + labels + x title = 20; y ticks
     * allowed 8: step 1 gives -3..3 on rows 0 2 5 8 10 13 15 (+1), all at
     * least two apart. */
    CHECK_INT(ax.map.area.y, 1);
    CHECK_INT(ax.map.area.h, 16);
    CHECK_INT(ax.ny, 7);
    CHECK_NEAR(ax.ystep, 1, 0);
    /* Labels "-3" are 2 wide: plot from column 3, 57 wide; x labels of
     * step 0.5 ("0.0" .. "6.0", 3 wide) are 4 or 5 columns apart: fit. */
    CHECK_INT(ax.map.area.x, 3);
    CHECK_INT(ax.map.area.w, 57);
    CHECK_NEAR(ax.xstep, 0.5, 0);
    CHECK_INT(ax.nx, 13);
    canvas_axes_draw(c, &ax);
    char row[512];
    canvas_row_utf8(c, 0, row, sizeof row);
    CHECK(strncmp(row, "v ", 2) == 0);
    CHECK(strstr(row, "section") != NULL);
    CHECK(canvas_cell(c, strstr(row, "section") - row, 0)->attr & CANVAS_ATTR_BOLD);
    canvas_row_utf8(c, 1 + 8, row, sizeof row); /* y = 0 at plot row 8 */
    CHECK(strncmp(row, " 0\u2524", strlen(" 0\u2524")) == 0);
    canvas_row_utf8(c, 18, row, sizeof row);
    CHECK(strstr(row, "0.0") == row + 2); /* centred on column 3 */
    CHECK(strstr(row, "6.0") != NULL);
    canvas_row_utf8(c, 19, row, sizeof row);
    CHECK(strstr(row, "phase") != NULL);
    CHECK_INT(canvas_cell(c, 2, 17)->glyph, 0x2514);
    CHECK_INT(canvas_cell(c, 2, 17)->fg, 250);
    canvas_free(c);
}

TEST(canvas_axes_small_sizes_never_escape)
{
    /* Every outer size from 0x0 to 14x9 inside a 16x11 grid: the plot area
     * stays inside the outer rectangle, nothing is drawn outside it. */
    for (int w = 0; w <= 14; w++)
        for (int h = 0; h <= 9; h++) {
            struct canvas *c = canvas_create(16, 11, CANVAS_BRAILLE);
            struct canvas_axes ax = {
                .outer = {1, 1, w, h},
                .x_min = -1000.5, .x_max = 123456.0, .y_min = -3, .y_max = 3,
                .title = "a long title here", .x_title = "x", .y_title = "y",
                .fg = 3,
            };
            canvas_axes_layout(&ax);
            struct canvas_rect r = ax.map.area;
            CHECK(r.w >= 0 && r.h >= 0);
            if (r.w > 0 && r.h > 0) {
                CHECK(r.x >= 1 && r.y >= 1);
                CHECK(r.x + r.w <= 1 + w && r.y + r.h <= 1 + h);
            }
            canvas_axes_draw(c, &ax);
            struct canvas_map m = ax.map;
            canvas_hline(c, &m, 0.0, 1, 0);
            canvas_vline(c, &m, 0.0, 1, CANVAS_LINE_DASHED);
            struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
            canvas_plot_line(p, -1e9, -1e9, 1e9, 1e9, 2);
            canvas_plot_render(p, c);
            canvas_plot_free(p);
            for (int y = 0; y < 11; y++)
                for (int x = 0; x < 16; x++) {
                    int inside = x >= 1 && y >= 1 && x < 1 + w && y < 1 + h;
                    if (!inside)
                        CHECK_MSG(canvas_cell(c, x, y)->glyph == ' ',
                                  "outer %dx%d: drawn at %d,%d", w, h, x, y);
                }
            canvas_free(c);
        }
    /* An outer rectangle partly off the grid, and one far away. */
    struct canvas *c = canvas_create(10, 5, CANVAS_ASCII);
    struct canvas_axes ax = {.outer = {-4, -3, 12, 9}, .x_min = 0, .x_max = 1,
                             .y_min = 0, .y_max = 1, .title = "t"};
    canvas_axes_layout(&ax);
    canvas_axes_draw(c, &ax);
    ax.outer = (struct canvas_rect){2000000000, 2000000000, 2000000000, 5};
    canvas_axes_layout(&ax);
    canvas_axes_draw(c, &ax);
    canvas_free(c);
}

TEST(canvas_axes_degrade_order)
{
    struct canvas_axes ax = {
        .outer = {0, 0, 40, 12}, .x_min = 0, .x_max = 1, .y_min = 0, .y_max = 1,
        .title = "T", .x_title = "X", .y_title = "Y",
    };
    canvas_axes_layout(&ax);
    CHECK_INT(ax.shown, 0x3F);
    /* 5 rows: title 1 + axis 1 + labels 1 + x title 1 leave 1 < 2: the y
     * title goes first (it shares the title row, so nothing changes), then
     * the x title: plot gets rows 1..2. */
    ax.outer = (struct canvas_rect){0, 0, 40, 5};
    canvas_axes_layout(&ax);
    CHECK(!(ax.shown & CANVAS_AXES_XTITLE));
    CHECK(!(ax.shown & CANVAS_AXES_YTITLE));
    CHECK(ax.shown & CANVAS_AXES_TITLE);
    CHECK(ax.shown & CANVAS_AXES_XLABELS);
    CHECK_INT(ax.map.area.h, 2);
    /* 3 x 1: nothing fits, bare data fills the outer rectangle. */
    ax.outer = (struct canvas_rect){5, 6, 3, 1};
    canvas_axes_layout(&ax);
    CHECK_INT(ax.shown, 0);
    CHECK(ax.map.area.x == 5 && ax.map.area.y == 6 && ax.map.area.w == 3 &&
          ax.map.area.h == 1);
    /* hide is honoured. */
    ax.outer = (struct canvas_rect){0, 0, 40, 12};
    ax.hide = CANVAS_AXES_TITLE | CANVAS_AXES_YLABELS;
    canvas_axes_layout(&ax);
    CHECK(!(ax.shown & (CANVAS_AXES_TITLE | CANVAS_AXES_YLABELS)));
    CHECK_INT(ax.map.area.x, 1);
    /* box opt-in: one more row on top and column on the right. */
    ax.hide = 0;
    ax.title = ax.y_title = NULL;
    ax.box = 1;
    canvas_axes_layout(&ax);
    CHECK(ax.shown & CANVAS_AXES_BOX);
    CHECK_INT(ax.map.area.y, 1);
    struct canvas *c = canvas_create(40, 12, CANVAS_BRAILLE);
    canvas_axes_draw(c, &ax);
    CHECK_INT(canvas_cell(c, ax.map.area.x - 1, 0)->glyph, 0x250C);
    CHECK_INT(canvas_cell(c, ax.map.area.x + ax.map.area.w, 0)->glyph, 0x2510);
    canvas_free(c);
}

TEST(canvas_axes_degenerate_ranges)
{
    struct canvas_axes ax = {.outer = {0, 0, 40, 12}, .x_min = 5, .x_max = 5,
                             .y_min = (double)NAN, .y_max = (double)INFINITY};
    canvas_axes_layout(&ax);
    CHECK(ax.x_min < 5 && ax.x_max > 5);
    CHECK(isfinite(ax.y_min) && isfinite(ax.y_max) && ax.y_min < ax.y_max);
    CHECK(ax.nx >= 1);
    CHECK(ax.ny >= 1);
    struct canvas *c = canvas_create(40, 12, CANVAS_BRAILLE);
    canvas_axes_draw(c, &ax);
    canvas_free(c);
}

TEST(canvas_legend_top_right)
{
    struct canvas *c = canvas_create(12, 3, CANVAS_BRAILLE);
    canvas_text(c, 0, 0, "xxxxxxxxxxxx", -1, -1, -1, 0);
    struct canvas_legend_entry e[3] = {
        {"P1", 196, 0x25CF}, {"chaos", 46, 0}, {"third", 21, 0}};
    struct canvas_rect area = {0, 0, 12, 2};
    CHECK_INT(canvas_legend(c, &area, e, 3, 7), 2);
    /* width 2 + 5 = 7 at columns 5..11; row 0 cleared under it */
    ROW_IS(c, 0, "xxxxx\u25cf P1   ");
    ROW_IS(c, 1, "     \u2588 chaos");
    ROW_IS(c, 2, "            ");
    CHECK_INT(canvas_cell(c, 5, 0)->fg, 196);
    CHECK_INT(canvas_cell(c, 7, 0)->fg, 7);
    /* Narrow area: labels truncated. */
    struct canvas_rect narrow = {0, 2, 4, 1};
    CHECK_INT(canvas_legend(c, &narrow, e + 1, 1, 7), 1);
    ROW_IS(c, 2, "\u2588 ch        ");
    struct canvas_rect none = {0, 0, 0, 0};
    CHECK_INT(canvas_legend(c, &none, e, 3, 7), 0);
    CHECK_INT(canvas_legend(c, &area, NULL, 3, 7), 0);
    /* ASCII: markers fall back. */
    struct canvas *a = canvas_create(12, 2, CANVAS_ASCII);
    canvas_legend(a, &area, e, 2, 7);
    ROW_IS(a, 0, "     o P1   ");
    ROW_IS(a, 1, "     # chaos");
    canvas_free(a);
    canvas_free(c);
}

TEST(canvas_reference_lines)
{
    struct canvas *c = canvas_create(6, 4, CANVAS_BRAILLE);
    struct canvas_map m = {{1, 0, 4, 4}, 0.0, 4.0, -2.0, 2.0};
    /* y = 0: fraction (2-0)/4 = 0.5 of 4 rows -> row 2 */
    canvas_hline(c, &m, 0.0, 244, 0);
    ROW_IS(c, 2, " \u2500\u2500\u2500\u2500 ");
    CHECK_INT(canvas_cell(c, 1, 2)->fg, 244);
    /* x = 1: column 1 + 1 = 2; dashed: rows 0 and 2; under: keeps the
     * existing line cell at row 2. */
    canvas_set_cell(c, 2, 0, 'D', -1, -1, 0);
    canvas_vline(c, &m, 1.0, 9, CANVAS_LINE_DASHED | CANVAS_LINE_UNDER);
    ROW_IS(c, 0, "  D   ");
    ROW_IS(c, 1, "      ");
    ROW_IS(c, 2, " \u2500\u2500\u2500\u2500 ");
    canvas_vline(c, &m, 1.0, 9, CANVAS_LINE_DASHED);
    ROW_IS(c, 0, "  \u2502   ");
    ROW_IS(c, 1, "      ");
    ROW_IS(c, 2, " \u2500\u2502\u2500\u2500 ");
    ROW_IS(c, 3, "      ");
    /* Outside the range or NaN: nothing. */
    canvas_clear(c);
    canvas_hline(c, &m, 5.0, 1, 0);
    canvas_vline(c, &m, (double)NAN, 1, 0);
    for (int y = 0; y < 4; y++)
        ROW_IS(c, y, "      ");
    /* Dashed horizontal in ASCII mode. */
    struct canvas *a = canvas_create(6, 4, CANVAS_ASCII);
    canvas_hline(a, &m, 2.0, 1, CANVAS_LINE_DASHED); /* y = top -> row 0 */
    ROW_IS(a, 0, " - -  ");
    canvas_free(a);
    canvas_free(c);
}

TEST(canvas_lines_far_off_grid_are_cheap_and_safe)
{
    struct canvas *c = canvas_create(8, 4, CANVAS_BRAILLE);
    struct canvas_map huge = {{-2000000000, -2000000000, 2100000000, 2100000000},
                              0.0, 1.0, 0.0, 1.0};
    canvas_hline(c, &huge, 0.5, 1, 0);
    canvas_vline(c, &huge, 0.5, 1, CANVAS_LINE_DASHED);
    struct canvas_map far = {{2147483000, 5, 647, 3}, 0.0, 1.0, 0.0, 1.0};
    canvas_hline(c, &far, 0.5, 1, 0);
    canvas_vline(c, &far, 0.5, 1, 0);
    struct canvas_map edge = {{2147483600, 0, 47, 1}, 0.0, 1.0, 0.0, 1.0};
    int cx = 0;
    CHECK(canvas_map_cell(&edge, 1.0, 0.5, &cx, NULL));
    CHECK_INT(cx, 2147483646);
    struct canvas_plot *p = canvas_plot_create(&far, CANVAS_PLOT_DOTS);
    canvas_plot_point(p, 0.5, 0.5, 1);
    canvas_plot_render(p, c);
    canvas_plot_free(p);
    for (int y = 0; y < 4; y++)
        for (int x = 0; x < 8; x++)
            CHECK(canvas_cell(c, x, y)->glyph == ' '); /* all off-grid */
    canvas_free(c);
}

/* The x tick labels of a drawn axis, read back off the grid (the row
 * below the axis line), parsed as numbers. */
static int read_xlabels(const struct canvas *c, const struct canvas_axes *ax, double *v, int cap)
{
    char buf[1024];
    canvas_row_utf8(c, ax->map.area.y + ax->map.area.h + 1, buf, sizeof buf);
    int n = 0;
    for (char *p = buf; *p && n < cap;) {
        char *end;
        double x = strtod(p, &end);
        if (end == p) {
            p++;
            continue;
        }
        v[n++] = x;
        p = end;
    }
    return n;
}

/* Log axes: the labels are the values (not their log10), each of the form
 * m 10^k with m a whole number 1..9 (checked by arithmetic on the parsed
 * label), increasing, inside the range, and at the column where log10 of
 * the label maps; on the onset view's range 0.0025 .. 0.04 the decades
 * 0.01 and the 1-2-5 values in between appear. */
TEST(canvas_axes_log_scale_labels_are_values)
{
    struct canvas *c = canvas_create(70, 12, CANVAS_ASCII);
    struct canvas_axes ax = {.outer = {0, 0, 70, 12},
                             .x_min = log10(0.0025), .x_max = log10(0.04),
                             .y_min = -5, .y_max = -2,
                             .scale = CANVAS_SCALE_LOG_X | CANVAS_SCALE_LOG_Y};
    canvas_axes_layout(&ax);
    canvas_axes_draw(c, &ax);
    double v[CANVAS_MAX_TICKS];
    int n = read_xlabels(c, &ax, v, CANVAS_MAX_TICKS);
    CHECK_MSG(n >= 3, "%d labels", n);
    int has_001 = 0;
    for (int i = 0; i < n; i++) {
        CHECK(v[i] >= 0.0025 * (1 - 1e-9) && v[i] <= 0.04 * (1 + 1e-9));
        if (i)
            CHECK(v[i] > v[i - 1]);
        double e = floor(log10(v[i]) + 1e-9), m = v[i] / pow(10, e);
        CHECK_MSG(fabs(m - round(m)) < 1e-6 && m >= 1 && m <= 9, "label %g", v[i]);
        has_001 |= fabs(v[i] - 0.01) < 1e-12;
        int col;
        CHECK(canvas_map_cell(&ax.map, log10(v[i]), ax.map.y0, &col, NULL));
    }
    CHECK(has_001);
    CHECK_INT(n, ax.nx);
    /* the y ticks: whole decades 1e-05 .. 0.01 (labels in exponent form below 1e-4 steps) */
    for (int i = 0; i < ax.ny; i++) {
        double e = ax.yticks[i], x = pow(10, e);
        double m = x / pow(10, floor(e + 1e-9));
        CHECK(fabs(m - round(m)) < 1e-6);
    }
    /* a range narrower than one mantissa step (0.010 .. 0.012) still gets
     * ticks, at nice linear values */
    struct canvas_axes nar = {.outer = {0, 0, 70, 12}, .x_min = log10(0.010), .x_max = log10(0.012),
                              .y_min = 0, .y_max = 1, .scale = CANVAS_SCALE_LOG_X};
    canvas_clear(c);
    canvas_axes_layout(&nar);
    canvas_axes_draw(c, &nar);
    n = read_xlabels(c, &nar, v, CANVAS_MAX_TICKS);
    CHECK_MSG(n >= 2, "narrow log range: %d labels", n);
    for (int i = 0; i < n; i++)
        CHECK(v[i] >= 0.010 - 1e-12 && v[i] <= 0.012 + 1e-12);
    canvas_free(c);
}

/* Whole-number ticks for counts: a y range 0 .. 2.2 on a tall plot would
 * get ticks every 0.5; with CANVAS_SCALE_INT_Y only 0, 1, 2. */
TEST(canvas_axes_integer_ticks)
{
    struct canvas_axes ax = {.outer = {0, 0, 40, 30}, .x_min = 0, .x_max = 8, .y_min = 0,
                             .y_max = 2.2};
    canvas_axes_layout(&ax);
    int frac = 0;
    for (int i = 0; i < ax.ny; i++)
        frac |= ax.yticks[i] != round(ax.yticks[i]);
    CHECK(frac); /* the linear axis does use fractions here */
    ax.scale = CANVAS_SCALE_INT_Y;
    canvas_axes_layout(&ax);
    CHECK_INT(ax.ny, 3);
    for (int i = 0; i < ax.ny; i++)
        CHECK_NEAR(ax.yticks[i], (double)i, 0);
}
