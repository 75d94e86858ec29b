/* The safe-operation chart (src/cli/safe_plot.c) on synthetic data, checked
 * against the closed form of a log scale: marker rows in proportion to the
 * log10 of the values, the band filling exactly the rows between sigma_hop
 * and sigma_safe where both are constant, missing values not drawn. */
#include <math.h>
#include <string.h>

#include "canvas.h"
#include "../../src/cli/safe_plot.h" /* CLI-private */
#include "testlib.h"

/* Rows (top first) of glyph g in column x; returns how many. */
static int rows_of(const struct canvas *c, int x, char g, int *first, int *last)
{
    int n = 0;
    for (int y = 0; y < canvas_height(c); y++)
        if (canvas_cell(c, x, y)->glyph == (uint32_t)g) {
            if (!n++)
                *first = y;
            *last = y;
        }
    return n;
}

static int count_glyph(const struct canvas *c, char g)
{
    int n = 0;
    for (int y = 1; y < canvas_height(c) - 1; y++) /* not the title or legend */
        for (int x = 0; x < canvas_width(c); x++)
            n += canvas_cell(c, x, y)->glyph == (uint32_t)g;
    return n;
}

TEST(safe_plot_log_scale_band_and_markers)
{
    /* one pair, constant sigmas: safe 1e-3, hop 1e-2, rate 1e-6 at 3e-2,
     * rate 1e-9 missing at the first alpha */
    struct safe_plot_row r[2];
    memset(r, 0, sizeof r);
    for (int i = 0; i < 2; i++) {
        r[i].alpha = 1.0 + i;
        strcpy(r[i].from, "A");
        strcpy(r[i].to, "B");
        r[i].s[0] = 1e-3;
        r[i].s[1] = 1e-2;
        r[i].s[2] = 3e-2;
        r[i].s[3] = i ? 2e-2 : (double)NAN;
    }
    struct canvas *c = safe_plot_render(r, 2, 1.0, 2.0, 60, 24, CANVAS_ASCII);
    CHECK_INT(count_glyph(c, '^'), 2);
    CHECK_INT(count_glyph(c, 'v'), 2);
    CHECK_INT(count_glyph(c, '#'), 1); /* the missing value is skipped */
    int cols[2], nc = 0;
    for (int x = 0; x < canvas_width(c) && nc < 2; x++) {
        int f = -1, l = -1;
        if (rows_of(c, x, '^', &f, &l))
            cols[nc++] = x;
    }
    CHECK_INT(nc, 2);
    int hop = -1, safe = -1, rate = -1, f = -1, l = -1;
    CHECK_INT(rows_of(c, cols[0], '^', &hop, &l), 1);
    CHECK_INT(rows_of(c, cols[0], 'v', &safe, &l), 1);
    CHECK_INT(rows_of(c, cols[0], '*', &rate, &l), 1);
    CHECK(rate < hop && hop < safe);
    /* log scale: the rate marker sits log10(3) decades above sigma_hop, one
     * decade separates sigma_hop and sigma_safe (within a row of rounding) */
    double per_decade = safe - hop;
    CHECK(per_decade >= 5);
    CHECK(fabs((hop - rate) - log10(3.0) * per_decade) <= 1.0);
    /* the band: in a column between the two alphas, ':' fills exactly the
     * rows from sigma_hop's to sigma_safe's */
    int mid = (cols[0] + cols[1]) / 2;
    CHECK_INT(rows_of(c, mid, ':', &f, &l), safe - hop + 1);
    CHECK_INT(f, hop);
    CHECK_INT(l, safe);
    /* and nothing outside the alpha range */
    CHECK_INT(rows_of(c, cols[0] - 1, ':', &f, &l), 0);
    canvas_free(c);
}

TEST(safe_plot_no_pair)
{
    struct canvas *c = safe_plot_render(0, 0, 1.0, 2.0, 10, 5, CANVAS_ASCII);
    CHECK_INT(canvas_width(c), SAFE_PLOT_MIN_W); /* clamped */
    CHECK_INT(canvas_height(c), SAFE_PLOT_MIN_H);
    CHECK_INT(count_glyph(c, '^'), 0);
    int found = 0;
    char buf[4 * SAFE_PLOT_MIN_W + 1];
    for (int y = 0; y < canvas_height(c); y++) {
        canvas_row_utf8(c, y, buf, sizeof buf);
        found |= strstr(buf, "no pair") != 0;
    }
    CHECK(found);
    canvas_free(c);
}
