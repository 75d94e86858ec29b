/* Unit tests for the canvas grid: cells, text, ASCII mode, diff, copy and
 * resize, and the colour palette.  Expectations come from the Unicode and
 * xterm definitions, not from the program's output. */
#include "canvas.h"
#include "testlib.h"

#include <string.h>

static void row_is(const struct canvas *c, int y, const char *want, int line)
{
    char buf[1024];
    canvas_row_utf8(c, y, buf, sizeof buf);
    if (strcmp(buf, want) != 0)
        test_fail(__FILE__, line, "row %d: got \"%s\" want \"%s\"", y, buf, want);
}
#define ROW_IS(c, y, want) row_is((c), (y), (want), __LINE__)

TEST(canvas_create_blank_and_accessors)
{
    struct canvas *c = canvas_create(5, 3, CANVAS_BRAILLE);
    CHECK_INT(canvas_width(c), 5);
    CHECK_INT(canvas_height(c), 3);
    CHECK_INT(canvas_mode(c), CANVAS_BRAILLE);
    CHECK_INT(canvas_depth(c), CANVAS_DEPTH_256);
    const struct canvas_cell *k = canvas_cell(c, 4, 2);
    CHECK(k != NULL);
    if (k) {
        CHECK_INT(k->glyph, ' ');
        CHECK_INT(k->fg, -1);
        CHECK_INT(k->bg, -1);
        CHECK_INT(k->attr, 0);
    }
    CHECK(canvas_cell(c, 5, 0) == NULL);
    CHECK(canvas_cell(c, 0, 3) == NULL);
    CHECK(canvas_cell(c, -1, 0) == NULL);
    ROW_IS(c, 0, "     ");
    canvas_set_depth(c, CANVAS_DEPTH_8);
    CHECK_INT(canvas_depth(c), CANVAS_DEPTH_8);
    canvas_set_depth(c, (enum canvas_depth)77);
    CHECK_INT(canvas_depth(c), CANVAS_DEPTH_NONE);
    canvas_free(c);
    canvas_free(NULL);
}

TEST(canvas_set_cell_and_clipping)
{
    struct canvas *c = canvas_create(4, 2, CANVAS_BRAILLE);
    canvas_set_cell(c, 1, 1, 0x2801, 196, 21, CANVAS_ATTR_BOLD);
    const struct canvas_cell *k = canvas_cell(c, 1, 1);
    CHECK_INT(k->glyph, 0x2801);
    CHECK_INT(k->fg, 196);
    CHECK_INT(k->bg, 21);
    CHECK_INT(k->attr, CANVAS_ATTR_BOLD);
    /* Outside: ignored, nothing else changes. */
    canvas_set_cell(c, 4, 0, 'X', 1, 1, 0);
    canvas_set_cell(c, -1, 0, 'X', 1, 1, 0);
    canvas_set_cell(c, 0, 2, 'X', 1, 1, 0);
    ROW_IS(c, 0, "    ");
    /* Bad colours become the default; control characters become '?'. */
    canvas_set_cell(c, 0, 0, 0x07, 999, -7, 0);
    k = canvas_cell(c, 0, 0);
    CHECK_INT(k->glyph, '?');
    CHECK_INT(k->fg, -1);
    CHECK_INT(k->bg, -1);
    canvas_set_cell(c, 1, 0, 0xD800, 0, 0, 0);
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, '?');
    canvas_set_cell(c, 2, 0, 0x110000, 0, 0, 0);
    CHECK_INT(canvas_cell(c, 2, 0)->glyph, '?');
    canvas_free(c);
}

TEST(canvas_text_utf8_and_clip)
{
    struct canvas *c = canvas_create(6, 1, CANVAS_BRAILLE);
    /* "a", U+00E9, U+2192: one cell each. */
    int n = canvas_text(c, 1, 0, "a\xc3\xa9\xe2\x86\x92", -1, 2, -1, 0);
    CHECK_INT(n, 3);
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, 'a');
    CHECK_INT(canvas_cell(c, 2, 0)->glyph, 0xE9);
    CHECK_INT(canvas_cell(c, 3, 0)->glyph, 0x2192);
    CHECK_INT(canvas_cell(c, 1, 0)->fg, 2);
    /* Clipped at the right edge and on the left. */
    canvas_clear(c);
    canvas_text(c, 4, 0, "xyz", -1, -1, -1, 0);
    ROW_IS(c, 0, "    xy");
    canvas_clear(c);
    canvas_text(c, -2, 0, "abcd", -1, -1, -1, 0);
    ROW_IS(c, 0, "cd    ");
    canvas_clear(c);
    CHECK_INT(canvas_text(c, 0, 0, "abcdef", 2, -1, -1, 0), 2);
    ROW_IS(c, 0, "ab    ");
    /* Invalid UTF-8 -> U+FFFD, and decoding always moves on. */
    canvas_clear(c);
    canvas_text(c, 0, 0, "\xff" "a\xe2\x86", -1, -1, -1, 0);
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, 0xFFFD);
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, 'a');
    CHECK_INT(canvas_cell(c, 2, 0)->glyph, 0xFFFD);
    /* Rows outside: nothing, no crash. */
    canvas_text(c, 0, 5, "zz", -1, -1, -1, 0);
    canvas_text(c, 0, 0, NULL, -1, -1, -1, 0);
    CHECK_INT(canvas_utf8_len("a\xc3\xa9\xe2\x86\x92"), 3);
    CHECK_INT(canvas_utf8_len(NULL), 0);
    canvas_free(c);
}

TEST(canvas_ascii_mode_never_above_127)
{
    struct canvas *c = canvas_create(12, 2, CANVAS_ASCII);
    canvas_text(c, 0, 0, "\xe2\x94\x80\xe2\x94\x82\xe2\x94\x94\xc3\xa9\xe2\xa3\xbf\xe2\xa0\x81\xff", -1, 1, -1, 0);
    /* '─' '│' '└' then é, U+28FF (8 dots), U+2801 (1 dot), invalid */
    CHECK_INT(canvas_cell(c, 0, 0)->glyph, '-');
    CHECK_INT(canvas_cell(c, 1, 0)->glyph, '|');
    CHECK_INT(canvas_cell(c, 2, 0)->glyph, '+');
    CHECK_INT(canvas_cell(c, 3, 0)->glyph, '?');
    CHECK_INT(canvas_cell(c, 4, 0)->glyph, '#');
    CHECK_INT(canvas_cell(c, 5, 0)->glyph, '.');
    CHECK_INT(canvas_cell(c, 6, 0)->glyph, '?');
    for (uint32_t g = 0; g < 0x30000; g += 7)
        canvas_set_cell(c, (int)(g % 12), 1, g, 1, 2, 0);
    for (uint32_t g = 0x2500; g < 0x2900; g++)
        canvas_set_cell(c, (int)(g % 12), 1, g, 1, 2, 0);
    for (int y = 0; y < 2; y++)
        for (int x = 0; x < 12; x++) {
            uint32_t g = canvas_cell(c, x, y)->glyph;
            CHECK_MSG(g >= 32 && g <= 126, "cell %d,%d glyph %u", x, y, (unsigned)g);
        }
    canvas_free(c);
}

TEST(canvas_zero_and_negative_sizes)
{
    struct canvas *c = canvas_create(0, 0, CANVAS_BRAILLE);
    CHECK_INT(canvas_width(c), 0);
    canvas_clear(c);
    canvas_set_cell(c, 0, 0, 'x', 1, 1, 0);
    canvas_text(c, 0, 0, "hello", -1, 1, 1, 0);
    CHECK(canvas_cell(c, 0, 0) == NULL);
    char buf[8] = "zzz";
    CHECK_INT(canvas_row_utf8(c, 0, buf, sizeof buf), 0);
    CHECK_INT(buf[0], 0);
    canvas_resize(c, 3, 2);
    CHECK_INT(canvas_width(c), 3);
    ROW_IS(c, 1, "   ");
    canvas_resize(c, -4, 2);
    CHECK_INT(canvas_width(c), 0);
    CHECK_INT(canvas_height(c), 2);
    struct canvas *d = canvas_copy(c);
    CHECK_INT(canvas_width(d), 0);
    canvas_free(d);
    canvas_free(c);
    c = canvas_create(-3, 5, CANVAS_ASCII);
    CHECK_INT(canvas_width(c), 0);
    CHECK_INT(canvas_height(c), 5);
    struct canvas_rect r = {-10, -10, 100, 100};
    canvas_clear_rect(c, &r);
    canvas_free(c);
    c = canvas_create(100000, 2, CANVAS_ASCII);
    CHECK_INT(canvas_width(c), CANVAS_MAX_DIM);
    canvas_free(c);
}

TEST(canvas_resize_copy_clear)
{
    struct canvas *c = canvas_create(4, 3, CANVAS_BRAILLE);
    canvas_text(c, 0, 0, "abcd", -1, 1, -1, 0);
    canvas_text(c, 0, 2, "wxyz", -1, 1, -1, 0);
    canvas_resize(c, 2, 4);
    ROW_IS(c, 0, "ab");
    ROW_IS(c, 2, "wx");
    ROW_IS(c, 3, "  ");
    canvas_resize(c, 5, 1);
    ROW_IS(c, 0, "ab   ");
    CHECK_INT(canvas_cell(c, 0, 0)->fg, 1);

    struct canvas *d = canvas_copy(c);
    ROW_IS(d, 0, "ab   ");
    struct canvas *e = canvas_create(1, 1, CANVAS_ASCII);
    canvas_set_depth(c, CANVAS_DEPTH_8);
    canvas_copy_into(e, c);
    CHECK_INT(canvas_width(e), 5);
    CHECK_INT(canvas_mode(e), CANVAS_BRAILLE);
    CHECK_INT(canvas_depth(e), CANVAS_DEPTH_8);
    ROW_IS(e, 0, "ab   ");
    canvas_copy_into(e, e);

    struct canvas_rect r = {1, 0, 10, 1};
    canvas_clear_rect(d, &r);
    ROW_IS(d, 0, "a    ");
    canvas_clear(c);
    ROW_IS(c, 0, "     ");
    canvas_free(c);
    canvas_free(d);
    canvas_free(e);
}

TEST(canvas_diff_rows_and_cells)
{
    struct canvas *a = canvas_create(8, 3, CANVAS_BRAILLE);
    struct canvas *b = canvas_copy(a);
    int x0 = -1, x1 = -1;
    for (int y = 0; y < 3; y++)
        CHECK_INT(canvas_row_diff(a, b, y, &x0, &x1), 0);
    canvas_set_cell(b, 3, 1, 'q', -1, -1, 0);
    canvas_set_cell(b, 5, 1, ' ', 4, -1, 0); /* same glyph, new colour */
    CHECK_INT(canvas_row_diff(a, b, 0, NULL, NULL), 0);
    CHECK_INT(canvas_row_diff(a, b, 1, &x0, &x1), 1);
    CHECK_INT(x0, 3);
    CHECK_INT(x1, 6);
    CHECK_INT(canvas_row_diff(a, b, 2, NULL, NULL), 0);
    CHECK(!canvas_cell_equal(canvas_cell(a, 5, 1), canvas_cell(b, 5, 1)));
    CHECK(canvas_cell_equal(canvas_cell(a, 4, 1), canvas_cell(b, 4, 1)));
    CHECK(canvas_cell_equal(NULL, NULL));
    CHECK(!canvas_cell_equal(canvas_cell(a, 0, 0), NULL));
    /* Bold alone is a change. */
    canvas_copy_into(b, a);
    canvas_set_cell(b, 7, 2, ' ', -1, -1, CANVAS_ATTR_BOLD);
    CHECK_INT(canvas_row_diff(a, b, 2, &x0, &x1), 1);
    CHECK_INT(x0, 7);
    CHECK_INT(x1, 8);
    /* Different sizes: whole rows differ; missing rows differ. */
    canvas_resize(b, 6, 4);
    CHECK_INT(canvas_row_diff(a, b, 0, &x0, &x1), 1);
    CHECK_INT(x0, 0);
    CHECK_INT(x1, 8);
    canvas_resize(b, 8, 4);
    canvas_copy_into(b, a);
    canvas_resize(b, 8, 4);
    CHECK_INT(canvas_row_diff(a, b, 3, &x0, &x1), 1);
    CHECK_INT(canvas_row_diff(a, b, 9, NULL, NULL), 0);
    canvas_free(a);
    canvas_free(b);
}

TEST(canvas_color_256_to_8)
{
    /* Pure colours of the cube and the system colours. */
    CHECK_INT(canvas_color_to_8(196), 1); /* #ff0000 red */
    CHECK_INT(canvas_color_to_8(46), 2);  /* #00ff00 green */
    CHECK_INT(canvas_color_to_8(21), 4);  /* #0000ff blue */
    CHECK_INT(canvas_color_to_8(231), 7); /* #ffffff white */
    CHECK_INT(canvas_color_to_8(16), 0);  /* #000000 black */
    CHECK_INT(canvas_color_to_8(226), 3); /* yellow */
    CHECK_INT(canvas_color_to_8(201), 5); /* magenta */
    CHECK_INT(canvas_color_to_8(51), 6);  /* cyan */
    CHECK_INT(canvas_color_to_8(15), 7);
    CHECK_INT(canvas_color_to_8(9), 1);
    CHECK_INT(canvas_color_to_8(12), 4);  /* #5c5cff: still blue */
    CHECK_INT(canvas_color_to_8(0), 0);
    CHECK_INT(canvas_color_to_8(5), 5);
    CHECK_INT(canvas_color_to_8(52), 1);  /* dark red keeps its hue */
    CHECK_INT(canvas_color_to_8(208), 3); /* orange -> yellow */
    CHECK_INT(canvas_color_to_8(232), 0); /* near-black grey */
    CHECK_INT(canvas_color_to_8(250), 7); /* light grey */
    CHECK_INT(canvas_color_to_8(-1), -1);
    CHECK_INT(canvas_color_to_8(256), -1);
    for (int i = 0; i < 256; i++) {
        int v = canvas_color_to_8(i);
        CHECK_MSG(v >= 0 && v <= 7, "colour %d -> %d", i, v);
    }
    CHECK_INT(canvas_color_at_depth(196, CANVAS_DEPTH_256), 196);
    CHECK_INT(canvas_color_at_depth(196, CANVAS_DEPTH_8), 1);
    CHECK_INT(canvas_color_at_depth(196, CANVAS_DEPTH_NONE), -1);
    CHECK_INT(canvas_color_at_depth(-1, CANVAS_DEPTH_8), -1);
}

TEST(canvas_color_rgb_table)
{
    uint8_t rgb[3] = {1, 2, 3};
    CHECK_INT(canvas_color_rgb(-1, rgb), -1);
    CHECK_INT(rgb[0], 1);
    CHECK_INT(canvas_color_rgb(196, rgb), 0);
    CHECK(rgb[0] == 255 && rgb[1] == 0 && rgb[2] == 0);
    /* 16 + 36*1 + 6*2 + 3 = 67: levels 95, 135, 175 */
    canvas_color_rgb(67, rgb);
    CHECK(rgb[0] == 95 && rgb[1] == 135 && rgb[2] == 175);
    canvas_color_rgb(232, rgb);
    CHECK(rgb[0] == 8 && rgb[1] == 8 && rgb[2] == 8);
    canvas_color_rgb(255, rgb);
    CHECK(rgb[0] == 238);
    canvas_color_rgb(4, rgb);
    CHECK(rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 238);
    CHECK_INT(canvas_color_from_rgb(255, 0, 0), 196);
    CHECK_INT(canvas_color_from_rgb(0, 0, 0), 16);
    CHECK_INT(canvas_color_from_rgb(255, 255, 255), 231);
    CHECK_INT(canvas_color_from_rgb(128, 128, 128), 244);
    CHECK_INT(canvas_color_from_rgb(95, 135, 175), 67);
    CHECK_INT(canvas_color_from_rgb(999, -5, 0), 196);
}

TEST(canvas_utf8_encode_table)
{
    char u[4];
    CHECK_INT(canvas_utf8_encode('A', u), 1);
    CHECK_INT((unsigned char)u[0], 'A');
    CHECK_INT(canvas_utf8_encode(0xE9, u), 2);
    CHECK(memcmp(u, "\xc3\xa9", 2) == 0);
    CHECK_INT(canvas_utf8_encode(0x2801, u), 3);
    CHECK(memcmp(u, "\xe2\xa0\x81", 3) == 0);
    CHECK_INT(canvas_utf8_encode(0x1F600, u), 4);
    CHECK(memcmp(u, "\xf0\x9f\x98\x80", 4) == 0);
    CHECK_INT(canvas_utf8_encode(0xD800, u), 3);
    CHECK(memcmp(u, "\xef\xbf\xbd", 3) == 0);
}
