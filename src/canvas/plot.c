/* plot.c: pixel layers (braille dots, half blocks), density counts, colour
 * ramps and the ASCII fallbacks; see include/canvas.h.
 *
 * Data -> pixel: with f = (x - x0) / (x1 - x0) in [0, 1], the pixel column
 * is floor(f * pw), the right end (f == 1) folded into the last column; rows
 * run from the top (y1) down.  Because pw is 2 * (cells) or 1 * (cells) and
 * scaling by a power of two is exact in binary floating point, the cell of
 * a pixel (px / 2) is exactly the cell canvas_map_cell gives, so ticks,
 * reference lines and data always agree on where a value is. */
#include "canvas.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

struct canvas_plot {
    struct canvas_map map; /* range fixed, area size >= 0 */
    enum canvas_plot_kind kind;
    int pw, ph;            /* pixels */
    uint8_t *bits;         /* DOTS: dot bits per cell */
    int16_t *color;        /* DOTS: colour per cell; HALF: per pixel */
    uint32_t *counts;      /* per pixel, allocated on first count */
    uint32_t max;          /* largest count */
};

/* Braille dot bit of the dot at column dx (0..1), row dy (0..3) of a cell,
 * in the standard numbering: dots 1 2 3 7 down the left column, 4 5 6 8
 * down the right one; dot k is bit k-1. */
static const uint8_t dot_bit[4][2] = {
    {0x01, 0x08},
    {0x02, 0x10},
    {0x04, 0x20},
    {0x40, 0x80},
};

/* Ordered-dither rank (0..7) of each dot position, a 2x4 Bayer-like
 * pattern: the first dots to appear are spread over the cell. */
static const uint8_t dither_rank[4][2] = {
    {0, 4},
    {6, 2},
    {1, 5},
    {7, 3},
};

/* ------------------------------------------------------------ ranges */

void canvas_range_fix(double *lo, double *hi)
{
    int flo = isfinite(*lo), fhi = isfinite(*hi);
    if (!flo && !fhi) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    if (!flo)
        *lo = *hi - 1.0;
    else if (!fhi)
        *hi = *lo + 1.0;
    double span = *hi - *lo;
    double mag = fmax(fabs(*lo), fabs(*hi));
    /* Relative test: a span below 1e-12 of the magnitude leaves too few
     * distinct doubles for a readable axis. */
    if (!isfinite(span) || fabs(span) <= mag * 1e-12 || span == 0.0) {
        double mid = isfinite(span) ? *lo + span / 2 : 0.0;
        double d = fabs(mid) > 0.0 ? fabs(mid) * 0.1 : 1.0;
        if (!isfinite(span)) { /* e.g. -1e308 .. 1e308: fall back */
            mid = 0.0;
            d = 1.0;
        }
        int reversed = *lo > *hi;
        *lo = reversed ? mid + d : mid - d;
        *hi = reversed ? mid - d : mid + d;
    }
}

/* Fraction of the way from a to b; NaN or out of [0, 1] means outside. */
static double frac_of(double v, double a, double b) { return (v - a) / (b - a); }

static int frac_to_index(double f, int n)
{
    int i = (int)floor(f * n);
    if (i >= n)
        i = n - 1;
    if (i < 0)
        i = 0;
    return i;
}

static int inside01(double f) { return f >= 0.0 && f <= 1.0; }

int canvas_map_cell(const struct canvas_map *m, double x, double y, int *cx,
                    int *cy)
{
    double x0 = m->x0, x1 = m->x1, y0 = m->y0, y1 = m->y1;
    canvas_range_fix(&x0, &x1);
    canvas_range_fix(&y0, &y1);
    if (m->area.w <= 0 || m->area.h <= 0)
        return 0;
    double fx = frac_of(x, x0, x1), fy = frac_of(y, y1, y0);
    if (!inside01(fx) || !inside01(fy))
        return 0;
    /* long: an area placed near INT_MAX must not overflow */
    long gx = (long)m->area.x + frac_to_index(fx, m->area.w);
    long gy = (long)m->area.y + frac_to_index(fy, m->area.h);
    if (gx > INT_MAX || gy > INT_MAX)
        return 0;
    if (cx)
        *cx = (int)gx;
    if (cy)
        *cy = (int)gy;
    return 1;
}

/* ------------------------------------------------------------- layer */

struct canvas_plot *canvas_plot_create(const struct canvas_map *m,
                                       enum canvas_plot_kind kind)
{
    struct canvas_plot *p = xcalloc(1, sizeof *p);
    p->map = *m;
    canvas_range_fix(&p->map.x0, &p->map.x1);
    canvas_range_fix(&p->map.y0, &p->map.y1);
    int w = m->area.w, h = m->area.h;
    if (w <= 0 || h <= 0 || w > CANVAS_MAX_DIM || h > CANVAS_MAX_DIM ||
        (long)m->area.x + w > INT_MAX || (long)m->area.y + h > INT_MAX)
        w = h = 0; /* nothing to draw on (or an absurd request) */
    p->map.area.w = w;
    p->map.area.h = h;
    p->kind = kind == CANVAS_PLOT_HALF ? CANVAS_PLOT_HALF : CANVAS_PLOT_DOTS;
    p->pw = p->kind == CANVAS_PLOT_DOTS ? 2 * w : w;
    p->ph = p->kind == CANVAS_PLOT_DOTS ? 4 * h : 2 * h;
    size_t cells = (size_t)w * (size_t)h;
    if (cells) {
        if (p->kind == CANVAS_PLOT_DOTS) {
            p->bits = xcalloc(cells, 1);
            p->color = xmalloc(cells * sizeof *p->color);
            for (size_t i = 0; i < cells; i++)
                p->color[i] = CANVAS_COLOR_DEFAULT;
        } else {
            size_t px = (size_t)p->pw * (size_t)p->ph;
            p->color = xmalloc(px * sizeof *p->color);
            for (size_t i = 0; i < px; i++)
                p->color[i] = CANVAS_COLOR_DEFAULT;
        }
    }
    return p;
}

void canvas_plot_free(struct canvas_plot *p)
{
    if (!p)
        return;
    free(p->bits);
    free(p->color);
    free(p->counts);
    free(p);
}

void canvas_plot_clear(struct canvas_plot *p)
{
    size_t cells = (size_t)p->map.area.w * (size_t)p->map.area.h;
    size_t px = (size_t)p->pw * (size_t)p->ph;
    if (p->bits)
        memset(p->bits, 0, cells);
    size_t ncol = p->kind == CANVAS_PLOT_DOTS ? cells : px;
    for (size_t i = 0; p->color && i < ncol; i++)
        p->color[i] = CANVAS_COLOR_DEFAULT;
    if (p->counts)
        memset(p->counts, 0, px * sizeof *p->counts);
    p->max = 0;
}

void canvas_plot_size(const struct canvas_plot *p, int *pw, int *ph)
{
    if (pw)
        *pw = p->pw;
    if (ph)
        *ph = p->ph;
}

int canvas_plot_pixel_of(const struct canvas_plot *p, double x, double y,
                         int *px, int *py)
{
    if (p->pw == 0)
        return 0;
    double fx = frac_of(x, p->map.x0, p->map.x1);
    double fy = frac_of(y, p->map.y1, p->map.y0);
    if (!inside01(fx) || !inside01(fy))
        return 0;
    *px = frac_to_index(fx, p->pw);
    *py = frac_to_index(fy, p->ph);
    return 1;
}

static int16_t sane_color(int color)
{
    return (int16_t)(color >= 0 && color <= 255 ? color : CANVAS_COLOR_DEFAULT);
}

void canvas_plot_pixel(struct canvas_plot *p, int px, int py, int color)
{
    if (px < 0 || py < 0 || px >= p->pw || py >= p->ph)
        return;
    if (p->kind == CANVAS_PLOT_DOTS) {
        size_t cell = (size_t)(py / 4) * (size_t)p->map.area.w + (size_t)(px / 2);
        p->bits[cell] |= dot_bit[py % 4][px % 2];
        p->color[cell] = sane_color(color);
    } else {
        p->color[(size_t)py * (size_t)p->pw + (size_t)px] = sane_color(color);
    }
}

void canvas_plot_point(struct canvas_plot *p, double x, double y, int color)
{
    int px, py;
    if (canvas_plot_pixel_of(p, x, y, &px, &py))
        canvas_plot_pixel(p, px, py, color);
}

/* Liang-Barsky clip of the segment (ax,ay)-(bx,by) to the unit square, in
 * place; returns 0 if nothing of it is inside. */
static int clip_unit(double *ax, double *ay, double *bx, double *by)
{
    double dx = *bx - *ax, dy = *by - *ay;
    double t0 = 0.0, t1 = 1.0;
    double pq[4][2] = {
        {-dx, *ax}, {dx, 1.0 - *ax}, {-dy, *ay}, {dy, 1.0 - *ay}};
    for (int i = 0; i < 4; i++) {
        double pp = pq[i][0], q = pq[i][1];
        if (pp == 0.0) {
            if (q < 0.0)
                return 0; /* parallel and outside */
            continue;
        }
        double r = q / pp;
        if (pp < 0.0) {
            if (r > t1)
                return 0;
            if (r > t0)
                t0 = r;
        } else {
            if (r < t0)
                return 0;
            if (r < t1)
                t1 = r;
        }
    }
    double nax = *ax + t0 * dx, nay = *ay + t0 * dy;
    double nbx = *ax + t1 * dx, nby = *ay + t1 * dy;
    *ax = nax, *ay = nay, *bx = nbx, *by = nby;
    return 1;
}

void canvas_plot_line(struct canvas_plot *p, double xa, double ya, double xb,
                      double yb, int color)
{
    if (p->pw == 0)
        return;
    double ax = frac_of(xa, p->map.x0, p->map.x1);
    double ay = frac_of(ya, p->map.y1, p->map.y0);
    double bx = frac_of(xb, p->map.x0, p->map.x1);
    double by = frac_of(yb, p->map.y1, p->map.y0);
    if (!isfinite(ax) || !isfinite(ay) || !isfinite(bx) || !isfinite(by))
        return;
    if (!clip_unit(&ax, &ay, &bx, &by))
        return;
    int x0 = frac_to_index(ax, p->pw), y0 = frac_to_index(ay, p->ph);
    int x1 = frac_to_index(bx, p->pw), y1 = frac_to_index(by, p->ph);
    /* Bresenham, all octants; the clip bounds the loop by pw + ph steps. */
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        canvas_plot_pixel(p, x0, y0, color);
        if (x0 == x1 && y0 == y1)
            break;
        int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

void canvas_plot_count_pixel(struct canvas_plot *p, int px, int py, uint32_t n)
{
    if (px < 0 || py < 0 || px >= p->pw || py >= p->ph)
        return;
    size_t npx = (size_t)p->pw * (size_t)p->ph;
    if (!p->counts)
        p->counts = xcalloc(npx, sizeof *p->counts);
    uint32_t *v = &p->counts[(size_t)py * (size_t)p->pw + (size_t)px];
    *v = *v > UINT32_MAX - n ? UINT32_MAX : *v + n;
    if (*v > p->max)
        p->max = *v;
}

void canvas_plot_count(struct canvas_plot *p, double x, double y)
{
    int px, py;
    if (canvas_plot_pixel_of(p, x, y, &px, &py))
        canvas_plot_count_pixel(p, px, py, 1);
}

uint32_t canvas_plot_max_count(const struct canvas_plot *p) { return p->max; }

/* ----------------------------------------------------------- fallbacks */

char canvas_braille_ascii(unsigned bits)
{
    int n = 0;
    for (unsigned b = bits & 0xFFu; b; b &= b - 1)
        n++;
    static const char by_count[9] = {' ', '.', ':', '*', '*', '*', '#', '#', '#'};
    return by_count[n];
}

char canvas_half_ascii(int color)
{
    static const char by_basic[8] = {'.', '#', '+', 'o', '*', 'x', '=', '@'};
    int c8 = canvas_color_to_8(color);
    return c8 < 0 ? ' ' : by_basic[c8];
}

char canvas_density_ascii(double t)
{
    static const char ramp[] = " .:-=+*#%@";
    if (!(t > 0.0))
        return ' ';
    if (t > 1.0)
        t = 1.0;
    /* 9 non-blank levels; t == 1 lands on the last one. */
    int i = 1 + (int)(t * 8.999);
    return ramp[i > 9 ? 9 : i];
}

/* --------------------------------------------------------------- ramps */

/* Ramps, darkest first.  At 256 colours they walk the xterm cube/grey ramp
 * with every channel non-decreasing, so brightness is monotone; the darkest
 * step is still visible on a black background (a zero count is not drawn at
 * all, so no step needs to mean "nothing"). */
static const int16_t heat256[] = {52,  88,  124, 160, 196, 202, 208,
                                  214, 220, 226, 228, 230, 231};
static const int16_t grey256[] = {238, 239, 240, 241, 242, 243, 244,
                                  245, 246, 247, 248, 249, 250, 251,
                                  252, 253, 254, 255, 231};
static const int16_t blue256[] = {17, 18, 19,  20,  21,  27,  33, 39,
                                  45, 51, 87, 123, 159, 195, 231};
/* 8 colours: the basic colours in order of brightness along the ramp's
 * hue.  Grey has only white (8-colour terminals have no grey). */
static const int16_t heat8[] = {1, 3, 7};
static const int16_t grey8[] = {7};
static const int16_t blue8[] = {4, 6, 7};

struct ramp_table {
    const int16_t *c;
    int n;
};

#define RAMP(a) {a, (int)(sizeof a / sizeof a[0])}

static struct ramp_table ramp_table(enum canvas_ramp ramp, enum canvas_depth d)
{
    static const struct ramp_table t256[3] = {RAMP(heat256), RAMP(grey256),
                                              RAMP(blue256)};
    static const struct ramp_table t8[3] = {RAMP(heat8), RAMP(grey8),
                                            RAMP(blue8)};
    int r = ramp == CANVAS_RAMP_GREY ? 1 : ramp == CANVAS_RAMP_BLUE ? 2 : 0;
    if (d == CANVAS_DEPTH_256)
        return t256[r];
    if (d == CANVAS_DEPTH_8)
        return t8[r];
    return (struct ramp_table){NULL, 0};
}

int canvas_ramp_steps(enum canvas_ramp ramp, enum canvas_depth depth)
{
    return ramp_table(ramp, depth).n;
}

int canvas_ramp_color(enum canvas_ramp ramp, double t, enum canvas_depth depth)
{
    struct ramp_table rt = ramp_table(ramp, depth);
    if (rt.n == 0)
        return CANVAS_COLOR_DEFAULT;
    if (!(t > 0.0))
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    return rt.c[frac_to_index(t, rt.n)];
}

/* -------------------------------------------------------------- render */

void canvas_plot_render(const struct canvas_plot *p, struct canvas *c)
{
    int w = p->map.area.w, h = p->map.area.h;
    int ascii = canvas_mode(c) == CANVAS_ASCII;
    int glyphs = ascii || canvas_depth(c) == CANVAS_DEPTH_NONE;
    for (int cy = 0; cy < h; cy++)
        for (int cx = 0; cx < w; cx++) {
            int gx = p->map.area.x + cx, gy = p->map.area.y + cy;
            const struct canvas_cell *old = canvas_cell(c, gx, gy);
            if (!old)
                continue;
            if (p->kind == CANVAS_PLOT_DOTS) {
                size_t i = (size_t)cy * (size_t)w + (size_t)cx;
                unsigned bits = p->bits[i];
                if (!bits)
                    continue;
                uint32_t g = ascii ? (uint32_t)canvas_braille_ascii(bits)
                                   : 0x2800u + bits;
                canvas_set_cell(c, gx, gy, g, p->color[i], old->bg, 0);
                continue;
            }
            int top = p->color[(size_t)(2 * cy) * (size_t)p->pw + (size_t)cx];
            int bot = p->color[(size_t)(2 * cy + 1) * (size_t)p->pw + (size_t)cx];
            if (top < 0 && bot < 0)
                continue;
            if (glyphs) {
                int col = top >= 0 ? top : bot;
                canvas_set_cell(c, gx, gy, (uint32_t)canvas_half_ascii(col), col,
                                old->bg, 0);
            } else if (top >= 0 && bot >= 0 && top != bot) {
                canvas_set_cell(c, gx, gy, 0x2580, top, bot, 0);
            } else if (top == bot) {
                canvas_set_cell(c, gx, gy, 0x2588, top, top, 0);
            } else if (top >= 0) {
                canvas_set_cell(c, gx, gy, 0x2580, top, old->bg, 0);
            } else {
                canvas_set_cell(c, gx, gy, 0x2584, bot, old->bg, 0);
            }
        }
}

static double level(uint32_t n, uint32_t max, unsigned flags)
{
    if (n == 0 || max == 0)
        return 0.0;
    if (flags & CANVAS_DENSITY_LOG)
        return log1p((double)n) / log1p((double)max);
    return (double)n / (double)max;
}

void canvas_plot_render_density(const struct canvas_plot *p, struct canvas *c,
                                enum canvas_ramp ramp, unsigned flags)
{
    if (!p->counts || p->max == 0)
        return;
    int w = p->map.area.w, h = p->map.area.h;
    int ascii = canvas_mode(c) == CANVAS_ASCII;
    enum canvas_depth depth = canvas_depth(c);
    int colour = depth != CANVAS_DEPTH_NONE;
    int sx = p->kind == CANVAS_PLOT_DOTS ? 2 : 1;
    int sy = p->kind == CANVAS_PLOT_DOTS ? 4 : 2;
    for (int cy = 0; cy < h; cy++)
        for (int cx = 0; cx < w; cx++) {
            int gx = p->map.area.x + cx, gy = p->map.area.y + cy;
            const struct canvas_cell *old = canvas_cell(c, gx, gy);
            if (!old)
                continue;
            /* Gather the cell's pixels: levels, lit dots, dithered dots. */
            double t[4][2] = {{0}};
            double tmax = 0.0;
            unsigned lit = 0, dith = 0, best_bit = 0;
            for (int dy = 0; dy < sy; dy++)
                for (int dx = 0; dx < sx; dx++) {
                    int px = cx * sx + dx, py = cy * sy + dy;
                    uint32_t n = p->counts[(size_t)py * (size_t)p->pw + (size_t)px];
                    double v = level(n, p->max, flags);
                    t[dy][dx] = v;
                    if (n == 0)
                        continue;
                    lit |= dot_bit[dy][dx];
                    if (v > dither_rank[dy][dx] / 8.0)
                        dith |= dot_bit[dy][dx];
                    if (v > tmax) {
                        tmax = v;
                        best_bit = dot_bit[dy][dx];
                    }
                }
            if (!lit)
                continue;
            if (p->kind == CANVAS_PLOT_DOTS) {
                if (colour) {
                    int col = canvas_ramp_color(ramp, tmax, depth);
                    uint32_t g = ascii ? (uint32_t)canvas_braille_ascii(lit)
                                       : 0x2800u + lit;
                    canvas_set_cell(c, gx, gy, g, col, old->bg, 0);
                } else if (!ascii) {
                    /* Every cell with data keeps at least its densest dot. */
                    canvas_set_cell(c, gx, gy, 0x2800u + (dith ? dith : best_bit),
                                    CANVAS_COLOR_DEFAULT, old->bg, 0);
                } else {
                    canvas_set_cell(c, gx, gy, (uint32_t)canvas_density_ascii(tmax),
                                    CANVAS_COLOR_DEFAULT, old->bg, 0);
                }
                continue;
            }
            /* HALF */
            if (!colour || ascii) {
                int col = canvas_ramp_color(ramp, tmax, depth);
                canvas_set_cell(c, gx, gy, (uint32_t)canvas_density_ascii(tmax),
                                col, old->bg, 0);
                continue;
            }
            int top = t[0][0] > 0.0 ? canvas_ramp_color(ramp, t[0][0], depth) : -1;
            int bot = t[1][0] > 0.0 ? canvas_ramp_color(ramp, t[1][0], depth) : -1;
            if (top >= 0 && bot >= 0 && top != bot)
                canvas_set_cell(c, gx, gy, 0x2580, top, bot, 0);
            else if (top == bot)
                canvas_set_cell(c, gx, gy, 0x2588, top, top, 0);
            else if (top >= 0)
                canvas_set_cell(c, gx, gy, 0x2580, top, old->bg, 0);
            else
                canvas_set_cell(c, gx, gy, 0x2584, bot, old->bg, 0);
        }
}

/* ------------------------------------------------------------ the key */

int canvas_density_key(struct canvas *c, int x, int y, int max_cells, const int *colors,
                       int ncolors, int steps, int fg)
{
    if (!c || max_cells <= 0)
        return 0;
    if (steps < 2)
        steps = 2;
    if (steps > 16)
        steps = 16;
    int need = 7 + steps + 6; /* "sparse " swatches " dense" */
    if (need > max_cells)
        return 0;
    int ascii = canvas_mode(c) == CANVAS_ASCII;
    int colour = canvas_depth(c) != CANVAS_DEPTH_NONE && ncolors > 0 && colors;
    int k = canvas_text(c, x, y, "sparse ", -1, fg, CANVAS_COLOR_DEFAULT, 0);
    for (int i = 0; i < steps; i++) {
        double t = (double)(i + 1) / steps;
        const struct canvas_cell *old = canvas_cell(c, x + k, y);
        int bg = old ? old->bg : CANVAS_COLOR_DEFAULT;
        if (colour) {
            int col = colors[(int)((long)i * (ncolors - 1) / (steps - 1))];
            canvas_set_cell(c, x + k, y, ascii ? '#' : 0x28FFu, col, bg, 0);
        } else if (!ascii) {
            /* the pattern canvas_plot_render_density gives a cell of level t */
            unsigned bits = 0;
            for (int dy = 0; dy < 4; dy++)
                for (int dx = 0; dx < 2; dx++)
                    if (t > dither_rank[dy][dx] / 8.0)
                        bits |= dot_bit[dy][dx];
            canvas_set_cell(c, x + k, y, 0x2800u + bits, CANVAS_COLOR_DEFAULT, bg, 0);
        } else {
            canvas_set_cell(c, x + k, y, (uint32_t)canvas_density_ascii(t), CANVAS_COLOR_DEFAULT,
                            bg, 0);
        }
        k++;
    }
    k += canvas_text(c, x + k, y, " dense", -1, fg, CANVAS_COLOR_DEFAULT, 0);
    return k;
}
