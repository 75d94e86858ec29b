/* safe_plot.c: the safe-operation chart on a canvas (safe_plot.h). */
#include "safe_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

#define MAX_PANELS 12
#define X_PAD 0.03      /* alpha range widened by 3% a side: end markers off the frame */
#define Y_PAD 0.15      /* decades added above and below the data */
#define BAND_GLYPH ':'
#define BAND_FG 244

static const char series_glyph[SAFE_PLOT_SERIES] = {'v', '^', '*', '#'};
static const int series_fg[SAFE_PLOT_SERIES] = {46, 196, 214, 45};
static const char *const series_name[SAFE_PLOT_SERIES] = {
    "sigma_safe", "sigma_hop", "sigma(rate 1e-6)", "sigma(rate 1e-9)"};
static const int draw_order[SAFE_PLOT_SERIES] = {3, 2, 0, 1};

static int usable(double s)
{
    return isfinite(s) && s > 0;
}

/* Distinct ordered pairs in order of first appearance; pair[i] = the panel
 * of rows[i] (-1 beyond MAX_PANELS or with no pair). */
static int find_pairs(const struct safe_plot_row *rows, int n, int *pair, int *first)
{
    int np = 0;
    for (int i = 0; i < n; i++) {
        pair[i] = -1;
        if (!rows[i].from[0])
            continue;
        for (int k = 0; k < np; k++)
            if (!strcmp(rows[first[k]].from, rows[i].from) &&
                !strcmp(rows[first[k]].to, rows[i].to))
                pair[i] = k;
        if (pair[i] < 0 && np < MAX_PANELS) {
            first[np] = i;
            pair[i] = np++;
        }
    }
    return np;
}

/* log10 range of all usable values, padded; a default when there are none. */
static void y_range(const struct safe_plot_row *rows, int n, double *ylo, double *yhi)
{
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < n; i++)
        for (int m = 0; m < SAFE_PLOT_SERIES; m++)
            if (usable(rows[i].s[m])) {
                double l = log10(rows[i].s[m]);
                lo = fmin(lo, l);
                hi = fmax(hi, l);
            }
    if (!(lo <= hi)) {
        lo = -3;
        hi = -1;
    }
    *ylo = lo - Y_PAD;
    *yhi = hi + Y_PAD;
}

/* The grid row of log10 sigma l in map m (clamped to the area). */
static int row_of(const struct canvas_map *m, double l)
{
    double f = (m->y1 - l) / (m->y1 - m->y0);
    int r = (int)floor(f * m->area.h);
    if (r < 0)
        r = 0;
    if (r >= m->area.h)
        r = m->area.h - 1;
    return m->area.y + r;
}

/* The band between sigma_safe and sigma_hop of pair k, column by column. */
static void draw_band(struct canvas *c, const struct canvas_map *m,
                      const struct safe_plot_row *rows, int n, const int *pair, int k)
{
    for (int cx = m->area.x; cx < m->area.x + m->area.w; cx++) {
        double x = m->x0 + (cx - m->area.x + 0.5) / m->area.w * (m->x1 - m->x0);
        int prev = -1;
        for (int i = 0; i < n; i++) {
            if (pair[i] != k || !usable(rows[i].s[0]) || !usable(rows[i].s[1]))
                continue;
            if (prev >= 0 && rows[prev].alpha <= x && x <= rows[i].alpha) {
                double t = (x - rows[prev].alpha) / (rows[i].alpha - rows[prev].alpha);
                double ls = (1 - t) * log10(rows[prev].s[0]) + t * log10(rows[i].s[0]);
                double lh = (1 - t) * log10(rows[prev].s[1]) + t * log10(rows[i].s[1]);
                for (int r = row_of(m, lh); r <= row_of(m, ls); r++)
                    canvas_set_cell(c, cx, r, BAND_GLYPH, BAND_FG, CANVAS_COLOR_DEFAULT, 0);
                break;
            }
            prev = i;
        }
    }
}

static void draw_panel(struct canvas *c, const struct canvas_rect *outer,
                       const struct safe_plot_row *rows, int n, const int *pair, int k,
                       const char *title, double lo, double hi, double ylo, double yhi)
{
    double pad = (hi - lo) * X_PAD;
    struct canvas_axes ax = {
        .outer = *outer,
        .x_min = lo - pad, .x_max = hi + pad, .y_min = ylo, .y_max = yhi,
        .title = title, .x_title = "alpha", .y_title = "sigma",
        .fg = CANVAS_COLOR_DEFAULT, .scale = CANVAS_SCALE_LOG_Y,
    };
    canvas_axes_layout(&ax);
    canvas_axes_draw(c, &ax);
    if (k < 0) {
        canvas_text(c, ax.map.area.x + 1, ax.map.area.y + ax.map.area.h / 2,
                    "no pair of periodic attractors at these alphas", ax.map.area.w - 1,
                    CANVAS_COLOR_DEFAULT, CANVAS_COLOR_DEFAULT, 0);
        return;
    }
    draw_band(c, &ax.map, rows, n, pair, k);
    for (int j = 0; j < SAFE_PLOT_SERIES; j++) {
        int m = draw_order[j];
        for (int i = 0; i < n; i++) {
            int cx, cy;
            if (pair[i] == k && usable(rows[i].s[m]) &&
                canvas_map_cell(&ax.map, rows[i].alpha, log10(rows[i].s[m]), &cx, &cy))
                canvas_set_cell(c, cx, cy, (uint32_t)series_glyph[m], series_fg[m],
                                CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
        }
    }
}

static void draw_legend(struct canvas *c, int y, int w)
{
    int x = 1;
    for (int m = 0; m < SAFE_PLOT_SERIES; m++) {
        canvas_set_cell(c, x, y, (uint32_t)series_glyph[m], series_fg[m], CANVAS_COLOR_DEFAULT,
                        CANVAS_ATTR_BOLD);
        x += 2 + canvas_text(c, x + 2, y, series_name[m], w - x - 2, CANVAS_COLOR_DEFAULT,
                             CANVAS_COLOR_DEFAULT, 0) + 2;
    }
    canvas_set_cell(c, x, y, BAND_GLYPH, BAND_FG, CANVAS_COLOR_DEFAULT, 0);
    canvas_text(c, x + 2, y, "bracket", w - x - 2, CANVAS_COLOR_DEFAULT,
                CANVAS_COLOR_DEFAULT, 0);
}

struct canvas *safe_plot_render(const struct safe_plot_row *rows, int n, double lo,
                                double hi, int w, int h, enum canvas_mode mode)
{
    if (w < SAFE_PLOT_MIN_W)
        w = SAFE_PLOT_MIN_W;
    if (h < SAFE_PLOT_MIN_H)
        h = SAFE_PLOT_MIN_H;
    if (n < 0)
        n = 0;
    struct canvas *c = canvas_create(w, h, mode);
    int *pair = xcalloc((size_t)(n > 0 ? n : 1), sizeof *pair), first[MAX_PANELS];
    int np = find_pairs(rows, n, pair, first);
    double ylo, yhi;
    y_range(rows, n, &ylo, &yhi);
    const char *title = "safe-operation chart: sigma_safe, sigma_hop, rate 1e-6/1e-9 levels "
                        "vs alpha";
    int tl = canvas_utf8_len(title);
    canvas_text(c, tl < w ? (w - tl) / 2 : 0, 0, title, w, CANVAS_COLOR_DEFAULT,
                CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    draw_legend(c, h - 1, w);
    int cells = np > 0 ? np : 1, ncol = cells > 1 ? 2 : 1, nrow = (cells + ncol - 1) / ncol;
    int top = 1, ph = (h - 2) / nrow;
    for (int k = 0; k < cells; k++) {
        int col = k % ncol, row = k / ncol;
        int x0 = col * w / ncol, x1 = (col + 1) * w / ncol;
        struct canvas_rect r = {x0, top + row * ph, x1 - x0 - (col + 1 < ncol), ph};
        char t[40];
        if (np > 0)
            snprintf(t, sizeof t, "%s -> %s", rows[first[k]].from, rows[first[k]].to);
        else
            t[0] = 0;
        draw_panel(c, &r, rows, n, pair, np > 0 ? k : -1, t, lo, hi, ylo, yhi);
    }
    free(pair);
    return c;
}
