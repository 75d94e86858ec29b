/* Unit tests for canvas plot layers: braille dots, half blocks, lines,
 * density and ramps.  Expected glyphs are worked out by hand from the
 * braille definition (dot k is bit k-1 of U+2800 + bits; dots 1 2 3 7 run
 * down the left column, 4 5 6 8 down the right one). */
#include "canvas.h"
#include "testlib.h"

#include <math.h>
#include <string.h>

static void row_is(const struct canvas *c, int y, const char *want, int line)
{
    char buf[1024];
    canvas_row_utf8(c, y, buf, sizeof buf);
    if (strcmp(buf, want) != 0)
        test_fail(__FILE__, line, "row %d: got \"%s\" want \"%s\"", y, buf, want);
}
#define ROW_IS(c, y, want) row_is((c), (y), (want), __LINE__)

/* An 8 x 8 dot grid (4 x 2 cells) whose data unit is one dot: dot (px, py)
 * has its centre at data (px + 0.5, 7.5 - py). */
static struct canvas_map map_8x8(void)
{
    struct canvas_map m = {{0, 0, 4, 2}, 0.0, 8.0, 0.0, 8.0};
    return m;
}

static double dx_(int px) { return px + 0.5; }
static double dy_(int py) { return 7.5 - py; }

TEST(canvas_dot_single_top_left_is_u2801)
{
    struct canvas *c = canvas_create(1, 1, CANVAS_BRAILLE);
    struct canvas_map m = {{0, 0, 1, 1}, 0.0, 2.0, 0.0, 4.0};
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    int pw, ph;
    canvas_plot_size(p, &pw, &ph);
    CHECK_INT(pw, 2);
    CHECK_INT(ph, 4);
    canvas_plot_point(p, 0.1, 3.9, 5); /* top-left dot = dot 1 */
    canvas_plot_render(p, c);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x2801);
    CHECK_INT(canvas_cell(c, 0, 0)->fg, 5);
    /* Bottom-right dot = dot 8 = bit 0x80. */
    canvas_plot_clear(p);
    canvas_plot_point(p, 1.9, 0.1, 5);
    canvas_clear(c);
    canvas_plot_render(p, c);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x2880);
    /* Each dot position -> its own bit. */
    static const unsigned bit[4][2] = {
        {0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};
    for (int py = 0; py < 4; py++)
        for (int px = 0; px < 2; px++) {
            canvas_plot_clear(p);
            canvas_plot_pixel(p, px, py, 1);
            canvas_clear(c);
            canvas_plot_render(p, c);
            CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x2800 + bit[py][px]);
        }
    /* All eight: U+28FF. */
    for (int py = 0; py < 4; py++)
        for (int px = 0; px < 2; px++)
            canvas_plot_pixel(p, px, py, 1);
    canvas_plot_render(p, c);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x28FF);
    canvas_plot_free(p);
    canvas_free(c);
}

TEST(canvas_dot_scatter_diagonal_rows)
{
    struct canvas *c = canvas_create(4, 2, CANVAS_BRAILLE);
    struct canvas_map m = map_8x8();
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    for (int i = 0; i < 8; i++)
        canvas_plot_point(p, dx_(i), dy_(i), 2);
    canvas_plot_render(p, c);
    /* Cell (0,0) holds dots (0,0) = dot 1 and (1,1) = dot 5: 0x01|0x10. Cell
     * (1,0) holds (2,2) local (0,2) = dot 3 and (3,3) local (1,3) = dot 8:
     * 0x04|0x80.  Row 1 repeats the pattern two cells to the right. */
    ROW_IS(c, 0, "\u2811\u2884  ");
    ROW_IS(c, 1, "  \u2811\u2884");
    /* Cells without dots are untouched, so bg and glyph stay. */
    CHECK_INT(canvas_cell(c, 3, 0)->fg, -1);
    canvas_plot_free(p);
    canvas_free(c);
}

TEST(canvas_line_bresenham_diagonal_and_horizontal)
{
    struct canvas *c = canvas_create(4, 2, CANVAS_BRAILLE);
    struct canvas_map m = map_8x8();
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    canvas_plot_line(p, dx_(0), dy_(0), dx_(7), dy_(7), 3);
    canvas_plot_render(p, c);
    ROW_IS(c, 0, "\u2811\u2884  ");
    ROW_IS(c, 1, "  \u2811\u2884");

    /* Horizontal at dot row 3 from the left edge to the right edge
     * (x = 8 is the range end, included): dots 7 and 8 in every cell. */
    canvas_plot_clear(p);
    canvas_clear(c);
    canvas_plot_line(p, 0.0, 4.1, 8.0, 4.1, 3);
    canvas_plot_render(p, c);
    ROW_IS(c, 0, "\u28c0\u28c0\u28c0\u28c0");
    ROW_IS(c, 1, "    ");

    /* Far outside both ends: clipped to the same segment. */
    canvas_plot_clear(p);
    canvas_clear(c);
    canvas_plot_line(p, -1e6, 4.1, 1e6, 4.1, 3);
    canvas_plot_render(p, c);
    ROW_IS(c, 0, "\u28c0\u28c0\u28c0\u28c0");

    /* Vertical in dot column 1: dots 4 5 6 8 in cells of column 0. */
    canvas_plot_clear(p);
    canvas_clear(c);
    canvas_plot_line(p, 1.5, -50.0, 1.5, 50.0, 3);
    canvas_plot_render(p, c);
    ROW_IS(c, 0, "\u28b8   ");
    ROW_IS(c, 1, "\u28b8   ");

    /* Entirely outside, or not finite: nothing. */
    canvas_plot_clear(p);
    canvas_clear(c);
    canvas_plot_line(p, -5, -5, -1, -1, 3);
    canvas_plot_line(p, (double)NAN, 1, 2, 2, 3);
    canvas_plot_line(p, 1, 1, (double)INFINITY, 2, 3);
    canvas_plot_render(p, c);
    ROW_IS(c, 0, "    ");
    ROW_IS(c, 1, "    ");
    canvas_plot_free(p);
    canvas_free(c);
}

TEST(canvas_dot_colour_last_write_and_bg_kept)
{
    struct canvas *c = canvas_create(4, 2, CANVAS_BRAILLE);
    canvas_set_cell(c, 0, 0, ' ', -1, 17, 0);
    struct canvas_map m = map_8x8();
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    canvas_plot_point(p, dx_(0), dy_(0), 196);
    canvas_plot_point(p, dx_(1), dy_(0), 46);
    canvas_plot_render(p, c);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x2809);
    CHECK_INT(canvas_cell(c, 0, 0)->fg, 46);
    CHECK_INT(canvas_cell(c, 0, 0)->bg, 17);
    canvas_plot_free(p);
    canvas_free(c);
}

TEST(canvas_dot_ascii_fallback_by_count)
{
    CHECK_INT(canvas_braille_ascii(0), ' ');
    CHECK_INT(canvas_braille_ascii(0x01), '.');
    CHECK_INT(canvas_braille_ascii(0x80), '.');
    CHECK_INT(canvas_braille_ascii(0x11), ':');
    CHECK_INT(canvas_braille_ascii(0x07), '*');
    CHECK_INT(canvas_braille_ascii(0x1F), '*');
    CHECK_INT(canvas_braille_ascii(0x3F), '#');
    CHECK_INT(canvas_braille_ascii(0xFF), '#');
    struct canvas *c = canvas_create(4, 2, CANVAS_ASCII);
    struct canvas_map m = map_8x8();
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    for (int i = 0; i < 8; i++)
        canvas_plot_point(p, dx_(i), dy_(i), 2);
    canvas_plot_pixel(p, 7, 0, 2);
    canvas_plot_render(p, c);
    ROW_IS(c, 0, ":: .");
    ROW_IS(c, 1, "  ::");
    canvas_plot_free(p);
    canvas_free(c);
}

TEST(canvas_half_blocks)
{
    struct canvas *c = canvas_create(4, 1, CANVAS_BRAILLE);
    canvas_set_cell(c, 2, 0, ' ', -1, 17, 0);
    struct canvas_map m = {{0, 0, 4, 1}, 0.0, 4.0, 0.0, 2.0};
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_HALF);
    int pw, ph;
    canvas_plot_size(p, &pw, &ph);
    CHECK_INT(pw, 4);
    CHECK_INT(ph, 2);
    canvas_plot_pixel(p, 0, 0, 196); /* different top and bottom */
    canvas_plot_pixel(p, 0, 1, 21);
    canvas_plot_point(p, 1.5, 1.5, 46); /* equal: data (1.5, 1.5) = top */
    canvas_plot_point(p, 1.5, 0.5, 46); /* bottom */
    canvas_plot_pixel(p, 2, 0, 226); /* top only */
    canvas_plot_pixel(p, 3, 1, 201); /* bottom only */
    canvas_plot_render(p, c);
    const struct canvas_cell *k = canvas_cell(c, 0, 0);
    CHECK_INT(k->glyph, 0x2580);
    CHECK_INT(k->fg, 196);
    CHECK_INT(k->bg, 21);
    k = canvas_cell(c, 1, 0);
    CHECK_INT(k->glyph, 0x2588);
    CHECK_INT(k->fg, 46);
    k = canvas_cell(c, 2, 0);
    CHECK_INT(k->glyph, 0x2580);
    CHECK_INT(k->fg, 226);
    CHECK_INT(k->bg, 17);
    k = canvas_cell(c, 3, 0);
    CHECK_INT(k->glyph, 0x2584);
    CHECK_INT(k->fg, 201);

    /* ASCII: glyph by the (top) colour's basic colour. */
    CHECK_INT(canvas_half_ascii(196), '#');
    CHECK_INT(canvas_half_ascii(1), '#');
    CHECK_INT(canvas_half_ascii(46), '+');
    CHECK_INT(canvas_half_ascii(21), '*');
    CHECK_INT(canvas_half_ascii(-1), ' ');
    struct canvas *a = canvas_create(4, 1, CANVAS_ASCII);
    canvas_plot_render(p, a);
    ROW_IS(a, 0, "#+ox");
    CHECK_INT(canvas_cell(a, 0, 0)->fg, 196);
    /* UTF-8 but no colour: the same glyphs, or the map would be blank. */
    struct canvas *n = canvas_create(4, 1, CANVAS_BRAILLE);
    canvas_set_depth(n, CANVAS_DEPTH_NONE);
    canvas_plot_render(p, n);
    ROW_IS(n, 0, "#+ox");
    /* Erasing a pixel with the default colour. */
    canvas_plot_pixel(p, 2, 0, CANVAS_COLOR_DEFAULT);
    canvas_clear(a);
    canvas_plot_render(p, a);
    ROW_IS(a, 0, "#+ x");
    canvas_plot_free(p);
    canvas_free(a);
    canvas_free(n);
    canvas_free(c);
}

/* Brightness of a palette colour, computed here from the xterm formula
 * (not via the library) so the ramp test is independent. */
static double lum(int idx)
{
    static const int lv[6] = {0, 95, 135, 175, 215, 255};
    double r, g, b;
    if (idx >= 232) {
        r = g = b = 8 + 10 * (idx - 232);
    } else if (idx >= 16) {
        int i = idx - 16;
        r = lv[i / 36], g = lv[(i / 6) % 6], b = lv[i % 6];
    } else {
        /* basic colours: 0 black ... 7 white by rising brightness order of
         * their channels, enough for the 8-colour ramps */
        r = (idx & 1) ? 205 : 0, g = (idx & 2) ? 205 : 0, b = (idx & 4) ? 238 : 0;
        if (idx == 7)
            r = g = b = 229;
    }
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

TEST(canvas_ramps_monotone)
{
    enum canvas_ramp ramps[3] = {CANVAS_RAMP_HEAT, CANVAS_RAMP_GREY, CANVAS_RAMP_BLUE};
    for (int r = 0; r < 3; r++) {
        CHECK(canvas_ramp_steps(ramps[r], CANVAS_DEPTH_256) >= 8);
        CHECK(canvas_ramp_steps(ramps[r], CANVAS_DEPTH_8) >= 1);
        CHECK_INT(canvas_ramp_steps(ramps[r], CANVAS_DEPTH_NONE), 0);
        int depths[2] = {CANVAS_DEPTH_256, CANVAS_DEPTH_8};
        for (int d = 0; d < 2; d++) {
            double prev = -1.0;
            int distinct = 0, last = -2;
            for (int i = 0; i <= 1000; i++) {
                int col = canvas_ramp_color(ramps[r], i / 1000.0,
                                            (enum canvas_depth)depths[d]);
                CHECK(col >= 0 && col <= (d == 0 ? 255 : 7));
                double l = lum(col);
                CHECK_MSG(l >= prev, "ramp %d depth %d t=%g: %g < %g", r,
                          depths[d], i / 1000.0, l, prev);
                prev = l;
                if (col != last)
                    distinct++;
                last = col;
            }
            CHECK_INT(distinct, canvas_ramp_steps(ramps[r], (enum canvas_depth)depths[d]));
        }
        CHECK_INT(canvas_ramp_color(ramps[r], 0.5, CANVAS_DEPTH_NONE), -1);
        /* Clamped and NaN-safe. */
        CHECK_INT(canvas_ramp_color(ramps[r], -3, CANVAS_DEPTH_256),
                  canvas_ramp_color(ramps[r], 0, CANVAS_DEPTH_256));
        CHECK_INT(canvas_ramp_color(ramps[r], 7, CANVAS_DEPTH_256),
                  canvas_ramp_color(ramps[r], 1, CANVAS_DEPTH_256));
        CHECK_INT(canvas_ramp_color(ramps[r], (double)NAN, CANVAS_DEPTH_256),
                  canvas_ramp_color(ramps[r], 0, CANVAS_DEPTH_256));
    }
    /* The top of heat is white, its bottom a red. */
    CHECK_INT(canvas_ramp_color(CANVAS_RAMP_HEAT, 1.0, CANVAS_DEPTH_256), 231);
    CHECK_INT(canvas_color_to_8(canvas_ramp_color(CANVAS_RAMP_HEAT, 0.0,
                                                  CANVAS_DEPTH_256)), 1);
}

TEST(canvas_density_ascii_chars_monotone)
{
    static const char order[] = " .:-=+*#%@";
    CHECK_INT(canvas_density_ascii(0.0), ' ');
    CHECK_INT(canvas_density_ascii((double)NAN), ' ');
    CHECK_INT(canvas_density_ascii(1.0), '@');
    CHECK_INT(canvas_density_ascii(5.0), '@');
    CHECK(canvas_density_ascii(1e-9) != ' ');
    int prev = 0;
    for (int i = 1; i <= 100; i++) {
        const char *pos = strchr(order, canvas_density_ascii(i / 100.0));
        CHECK(pos != NULL);
        int rank = pos ? (int)(pos - order) : -1;
        CHECK(rank >= prev);
        prev = rank;
    }
}

TEST(canvas_density_render_colour_and_glyphs)
{
    struct canvas_map m = map_8x8();
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    /* Cell (0,0): all 8 dots with 100 counts; cell (3,1): one dot, 1 count. */
    for (int py = 0; py < 4; py++)
        for (int px = 0; px < 2; px++)
            canvas_plot_count_pixel(p, px, py, 100);
    canvas_plot_count(p, dx_(7), dy_(7));
    CHECK_INT(canvas_plot_max_count(p), 100);

    struct canvas *c = canvas_create(4, 2, CANVAS_BRAILLE);
    canvas_plot_render_density(p, c, CANVAS_RAMP_HEAT, 0);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x28FF);
    CHECK_INT(canvas_cell(c, 3, 1)->glyph, 0x2880);
    CHECK(lum(canvas_cell(c, 0, 0)->fg) > lum(canvas_cell(c, 3, 1)->fg));
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, ' ');

    /* No colour, braille: dense cell solid, sparse cell keeps one dot. */
    canvas_set_depth(c, CANVAS_DEPTH_NONE);
    canvas_clear(c);
    canvas_plot_render_density(p, c, CANVAS_RAMP_HEAT, 0);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x28FF);
    CHECK_INT(canvas_cell(c, 0, 0)->fg, -1);
    CHECK_INT(canvas_cell(c, 3, 1)->glyph, 0x2880);

    /* Ordered dither: at t = 0.3 (30 of 100) exactly the dots of rank 0,
     * 1, 2 (t > k/8 for k = 0, 1, 2) light up: (0,0) dot 1, (0,2) dot 3,
     * (1,1) dot 5 -> 0x01|0x04|0x10. */
    struct canvas_plot *q = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    canvas_plot_count_pixel(q, 7, 7, 100);
    for (int py = 0; py < 4; py++)
        for (int px = 0; px < 2; px++)
            canvas_plot_count_pixel(q, px, py, 30);
    canvas_clear(c);
    canvas_plot_render_density(q, c, CANVAS_RAMP_GREY, 0);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0x2815);

    /* ASCII, no colour: density characters, denser is further along. */
    struct canvas *a = canvas_create(4, 2, CANVAS_ASCII);
    canvas_set_depth(a, CANVAS_DEPTH_NONE);
    canvas_plot_render_density(p, a, CANVAS_RAMP_HEAT, 0);
    CHECK_INT(canvas_cell(a, 0, 0)->glyph, '@');
    CHECK_INT(canvas_cell(a, 3, 1)->glyph, '.');
    /* ASCII with colour: dot-count glyph, ramp colour. */
    canvas_set_depth(a, CANVAS_DEPTH_8);
    canvas_clear(a);
    canvas_plot_render_density(p, a, CANVAS_RAMP_HEAT, CANVAS_DENSITY_LOG);
    CHECK_INT(canvas_cell(a, 0, 0)->glyph, '#');
    CHECK_INT(canvas_cell(a, 3, 1)->glyph, '.');
    CHECK(canvas_cell(a, 0, 0)->fg >= 0 && canvas_cell(a, 0, 0)->fg <= 7);
    canvas_plot_free(p);
    canvas_plot_free(q);
    canvas_free(a);
    canvas_free(c);
}

TEST(canvas_density_half_blocks)
{
    struct canvas_map m = {{0, 0, 2, 1}, 0.0, 2.0, 0.0, 2.0};
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_HALF);
    canvas_plot_count_pixel(p, 0, 0, 10); /* top: max */
    canvas_plot_count_pixel(p, 0, 1, 1);  /* bottom: sparse */
    canvas_plot_count_pixel(p, 1, 1, 1);
    struct canvas *c = canvas_create(2, 1, CANVAS_BRAILLE);
    canvas_plot_render_density(p, c, CANVAS_RAMP_BLUE, 0);
    const struct canvas_cell *k = canvas_cell(c, 0, 0);
    CHECK_INT(k->glyph, 0x2580);
    CHECK(lum(k->fg) > lum(k->bg));
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, 0x2584);
    canvas_set_depth(c, CANVAS_DEPTH_NONE);
    canvas_plot_render_density(p, c, CANVAS_RAMP_BLUE, 0);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, '@');
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, canvas_density_ascii(0.1));
    canvas_plot_free(p);
    canvas_free(c);
}

TEST(canvas_count_saturates)
{
    struct canvas_map m = {{0, 0, 1, 1}, 0.0, 1.0, 0.0, 1.0};
    struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_HALF);
    canvas_plot_count_pixel(p, 0, 0, UINT32_MAX - 1);
    canvas_plot_count_pixel(p, 0, 0, 5);
    CHECK(canvas_plot_max_count(p) == UINT32_MAX);
    canvas_plot_clear(p);
    CHECK_INT(canvas_plot_max_count(p), 0);
    canvas_plot_free(p);
}

TEST(canvas_range_fix_widens)
{
    double a = 5, b = 5;
    canvas_range_fix(&a, &b);
    CHECK_NEAR(a, 4.5, 1e-12);
    CHECK_NEAR(b, 5.5, 1e-12);
    a = 0, b = 0;
    canvas_range_fix(&a, &b);
    CHECK_NEAR(a, -1, 0);
    CHECK_NEAR(b, 1, 0);
    a = (double)NAN, b = (double)NAN;
    canvas_range_fix(&a, &b);
    CHECK(a == 0 && b == 1);
    a = -(double)INFINITY, b = 3;
    canvas_range_fix(&a, &b);
    CHECK(a == 2 && b == 3);
    a = 1e10, b = 1e10 + 1e-4; /* relatively degenerate */
    canvas_range_fix(&a, &b);
    CHECK(b - a > 1.0);
    a = 3, b = 1; /* reversed stays reversed and untouched */
    canvas_range_fix(&a, &b);
    CHECK(a == 3 && b == 1);
    a = -1e308, b = 1e308;
    canvas_range_fix(&a, &b);
    CHECK(isfinite(b - a) && b > a);
}

TEST(canvas_plot_degenerate_inputs)
{
    struct canvas *c = canvas_create(3, 3, CANVAS_BRAILLE);
    struct canvas_map maps[] = {
        {{0, 0, 1, 1}, 2.0, 2.0, -1.0, -1.0},        /* degenerate ranges */
        {{0, 0, 3, 3}, (double)NAN, (double)NAN, (double)INFINITY, -(double)INFINITY},
        {{0, 0, 0, 0}, 0.0, 1.0, 0.0, 1.0},          /* empty area */
        {{1, 1, -4, 2}, 0.0, 1.0, 0.0, 1.0},
        {{-5, -5, 100, 100}, 0.0, 1.0, 0.0, 1.0},    /* beyond the grid */
        {{2, 2, 1000000, 1000000}, 0.0, 1.0, 0.0, 1.0},
    };
    for (size_t i = 0; i < sizeof maps / sizeof maps[0]; i++)
        for (int kind = 0; kind < 2; kind++) {
            struct canvas_plot *p = canvas_plot_create(&maps[i], (enum canvas_plot_kind)kind);
            canvas_plot_point(p, 2.0, -1.0, 1);
            canvas_plot_point(p, 0.5, 0.5, 1);
            canvas_plot_point(p, (double)NAN, 0.5, 1);
            canvas_plot_line(p, -1, -1, 3, 3, 2);
            canvas_plot_count(p, 0.5, 0.5);
            canvas_plot_count(p, 2.0, -1.0);
            canvas_plot_pixel(p, -1, 0, 1);
            canvas_plot_pixel(p, 1 << 30, 0, 1);
            canvas_plot_render(p, c);
            canvas_plot_render_density(p, c, CANVAS_RAMP_HEAT, CANVAS_DENSITY_LOG);
            canvas_plot_free(p);
        }
    /* Degenerate x range [2,2] is widened to [1.8, 2.2]: 2.0 is inside. */
    struct canvas_plot *p = canvas_plot_create(&maps[0], CANVAS_PLOT_DOTS);
    int px = -1, py = -1;
    /* f = (2.01 - 1.8) / 0.4 = 0.525 -> dot column 1 of 2; row fraction
     * (-0.9 - -1.01) / 0.2 = 0.55 -> dot row 2 of 4. */
    CHECK(canvas_plot_pixel_of(p, 2.01, -1.01, &px, &py));
    CHECK_INT(px, 1);
    CHECK_INT(py, 2);
    canvas_plot_free(p);
    canvas_plot_free(NULL);
    canvas_free(c);
}

TEST(canvas_map_cell_matches_pixels)
{
    /* The cell canvas_map_cell gives must hold the pixel of the layer. */
    struct canvas_map m = {{3, 2, 37, 11}, -3.0, 6.283, -1.7, 2.9};
    struct canvas_plot *d = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
    struct canvas_plot *h = canvas_plot_create(&m, CANVAS_PLOT_HALF);
    for (int i = 1; i < 2000; i++) { /* strictly inside: no rounding doubt */
        double x = -3.0 + 9.283 * i / 2000.0;
        double y = 2.9 - 4.6 * (1 + (i * 7) % 1999) / 2000.0;
        int cx, cy, px, py, hx, hy;
        CHECK(canvas_map_cell(&m, x, y, &cx, &cy));
        CHECK(canvas_plot_pixel_of(d, x, y, &px, &py));
        CHECK(canvas_plot_pixel_of(h, x, y, &hx, &hy));
        CHECK_INT(cx, 3 + px / 2);
        CHECK_INT(cy, 2 + py / 4);
        CHECK_INT(cx, 3 + hx);
        CHECK_INT(cy, 2 + hy / 2);
    }
    CHECK(!canvas_map_cell(&m, 7.0, 0.0, NULL, NULL));
    CHECK(!canvas_map_cell(&m, 0.0, (double)NAN, NULL, NULL));
    /* Reversed axis: x0 > x1 puts x0 on the left still. */
    struct canvas_map r = {{0, 0, 10, 1}, 10.0, 0.0, 0.0, 1.0};
    int cx;
    CHECK(canvas_map_cell(&r, 9.95, 0.5, &cx, NULL));
    CHECK_INT(cx, 0);
    canvas_plot_free(d);
    canvas_plot_free(h);
}

/* The density key shows, for each level, the very glyph the density
 * renderer gives a cell of that uniform level: checked by rendering a
 * two-cell plot whose first cell has all 8 dots at count i + 1 and whose
 * second cell holds the maximum, STEPS (linear levels, so the first cell
 * is at level (i + 1) / STEPS), at depth none in braille and in ASCII.
 * With colour the swatches take the given colours, sparse first. */
TEST(canvas_density_key_matches_the_renderer)
{
    enum { STEPS = 8 };
    for (int ascii = 0; ascii < 2; ascii++) {
        enum canvas_mode mode = ascii ? CANVAS_ASCII : CANVAS_BRAILLE;
        struct canvas *key = canvas_create(40, 1, mode);
        canvas_set_depth(key, CANVAS_DEPTH_NONE);
        int n = canvas_density_key(key, 0, 0, 40, NULL, 0, STEPS, CANVAS_COLOR_DEFAULT);
        CHECK_INT(n, 7 + STEPS + 6);
        char row[256];
        canvas_row_utf8(key, 0, row, sizeof row);
        CHECK(!strncmp(row, "sparse ", 7));
        CHECK(strstr(row, " dense") != NULL);
        for (int i = 0; i < STEPS; i++) {
            struct canvas *c = canvas_create(2, 1, mode);
            canvas_set_depth(c, CANVAS_DEPTH_NONE);
            struct canvas_map m = {{0, 0, 2, 1}, 0, 1, 0, 1};
            struct canvas_plot *p = canvas_plot_create(&m, CANVAS_PLOT_DOTS);
            for (int py = 0; py < 4; py++)
                for (int px = 0; px < 2; px++)
                    canvas_plot_count_pixel(p, px, py, (uint32_t)(i + 1));
            canvas_plot_count_pixel(p, 3, 0, STEPS);
            canvas_plot_render_density(p, c, CANVAS_RAMP_GREY, 0);
            CHECK_MSG(canvas_cell(key, 7 + i, 0)->glyph == canvas_cell(c, 0, 0)->glyph,
                      "%s level %d/%d: key U+%04X, renderer U+%04X", ascii ? "ascii" : "braille",
                      i + 1, STEPS, (unsigned)canvas_cell(key, 7 + i, 0)->glyph,
                      (unsigned)canvas_cell(c, 0, 0)->glyph);
            canvas_plot_free(p);
            canvas_free(c);
        }
        canvas_free(key);
    }
    /* colour: the given colours, spread, sparse first; too narrow: nothing */
    struct canvas *k = canvas_create(40, 1, CANVAS_BRAILLE);
    static const int cols[3] = {33, 124, 16};
    CHECK_INT(canvas_density_key(k, 0, 0, 40, cols, 3, 5, CANVAS_COLOR_DEFAULT), 18);
    CHECK_INT(canvas_cell(k, 7, 0)->fg, 33);
    CHECK_INT(canvas_cell(k, 11, 0)->fg, 16);
    CHECK_INT(canvas_density_key(k, 0, 0, 10, cols, 3, 5, CANVAS_COLOR_DEFAULT), 0);
    canvas_free(k);
}
