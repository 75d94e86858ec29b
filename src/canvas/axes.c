/* axes.c: nice ticks, tick labels, axes layout and drawing, legend and
 * reference lines; see include/canvas.h.
 *
 * Layout works outside in: the rows (title, plot, axis, labels, x title)
 * fix the plot height, the height fixes the y ticks, their labels fix the
 * left margin and so the plot width, and the width fixes the x ticks.  When
 * something does not fit, one decoration is dropped and the layout is
 * recomputed; the set of decorations only shrinks, so this terminates. */
#include "canvas.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Smallest plot area worth decorating: below this the frame and labels
 * would take more room than the data. */
enum { MIN_PLOT_W = 4, MIN_PLOT_H = 2 };

/* Longest tick label canvas_tick_label produces, with room to spare. */
enum { LABEL_MAX = 32 };

/* Relative slack when deciding whether a multiple of the step lies inside
 * the range: 6.283 / 1 must count 0..6, and 0.3 / 0.1 must count 3. */
#define TICK_EPS 1e-9

/* ------------------------------------------------------------- ticks */

static int count_multiples(double lo, double hi, double step, double *k0)
{
    double a = ceil(lo / step - TICK_EPS), b = floor(hi / step + TICK_EPS);
    *k0 = a;
    double n = b - a + 1.0;
    if (!(n > 0.0))
        return 0;
    return n > 1e9 ? 1000000000 : (int)n;
}

int canvas_ticks(double lo, double hi, int max_ticks, double *out, int cap,
                 double *step)
{
    if (max_ticks < 1 || cap < 1 || !isfinite(lo) || !isfinite(hi))
        return 0;
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    double span = hi - lo;
    if (!(span > 0.0) || !isfinite(span))
        return 0;
    /* Start one decade below the step that would give max_ticks ticks and
     * walk up 1, 2, 5, 10, ...: the first that fits is the smallest. */
    int k = (int)floor(log10(span / max_ticks)) - 1;
    static const double mult[3] = {1.0, 2.0, 5.0};
    for (int iter = 0; iter < 3 * 40; iter++) {
        double s = mult[iter % 3] * pow(10.0, k + iter / 3);
        if (!(s > 0.0) || !isfinite(s))
            break;
        double k0;
        int n = count_multiples(lo, hi, s, &k0);
        if (n <= max_ticks) {
            if (n > cap)
                n = cap;
            for (int i = 0; i < n; i++) {
                double v = (k0 + i) * s;
                /* Snap values that are zero up to rounding, so no "-0". */
                out[i] = fabs(v) < s * TICK_EPS ? 0.0 : v;
            }
            if (step)
                *step = s;
            return n;
        }
    }
    return 0;
}

/* Fixed point with d decimals, without printf's %f (whose decimal point
 * follows LC_NUMERIC: a TUI that calls setlocale would print "0,5"). */
static int fmt_fixed(double v, int d, char *buf, size_t cap)
{
    long long scale = 1;
    for (int i = 0; i < d; i++)
        scale *= 10;
    long long n = llround(v * (double)scale);
    const char *sign = n < 0 ? "-" : "";
    long long a = n < 0 ? -n : n;
    if (d == 0)
        return snprintf(buf, cap, "%s%lld", sign, a);
    return snprintf(buf, cap, "%s%lld.%0*lld", sign, a / scale, d, a % scale);
}

int canvas_tick_label(double v, double step, char *buf, size_t cap)
{
    if (!isfinite(v))
        return snprintf(buf, cap, "%s", v != v ? "nan" : v > 0 ? "inf" : "-inf");
    if (!(step > 0.0) || !isfinite(step))
        step = fabs(v) > 0.0 ? fabs(v) : 1.0;
    if (fabs(v) < step * TICK_EPS)
        v = 0.0;
    int d = step >= 1.0 ? 0 : (int)ceil(-log10(step) - TICK_EPS);
    if (step >= 1e-6 && fabs(v) < 1e7 && d <= 6)
        return fmt_fixed(v, d, buf, cap);
    if (v == 0.0)
        return snprintf(buf, cap, "0");
    int e = (int)floor(log10(fabs(v)));
    int dm = (int)ceil(e - log10(step) - TICK_EPS);
    if (dm < 0)
        dm = 0;
    if (dm > 6)
        dm = 6;
    double mant = v / pow(10.0, e);
    /* Rounding may carry the mantissa to 10: renormalise. */
    double r = pow(10.0, dm);
    if (fabs(round(mant * r) / r) >= 10.0) {
        e++;
        mant /= 10.0;
    }
    char m[LABEL_MAX];
    fmt_fixed(mant, dm, m, sizeof m);
    return snprintf(buf, cap, "%se%c%02d", m, e < 0 ? '-' : '+', e < 0 ? -e : e);
}

/* Row of data y / column of data x in a map, whatever the other
 * coordinate's range (fixed the same way canvas_map_cell fixes it). */
static int map_row(const struct canvas_map *m, double y, int *row)
{
    double a = m->x0, b = m->x1;
    canvas_range_fix(&a, &b);
    return canvas_map_cell(m, a, y, NULL, row);
}

static int map_col(const struct canvas_map *m, double x, int *col)
{
    double a = m->y0, b = m->y1;
    canvas_range_fix(&a, &b);
    return canvas_map_cell(m, x, a, col, NULL);
}

/* ------------------------------------------------------- axis scales */

/* Log ticks over [lo, hi] in log10 units: the values m 10^k inside the
 * range for the richest mantissa set that gives at most max_ticks ticks
 * (all of 1..9, then 1 2 5, then 1 3, then 1), then every 2nd, 5th, 10th
 * ... decade.  A range too narrow for two of them gets linear nice ticks
 * of the values themselves (canvas_ticks on 10^lo .. 10^hi), returned as
 * their log10.  Returns the count written to out (at most cap). */
static int log_ticks(double lo, double hi, int max_ticks, double *out, int cap)
{
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    if (max_ticks < 1 || !isfinite(lo) || !isfinite(hi) || hi - lo > 600)
        return 0;
    static const int sets[4][10] = {{1, 2, 3, 4, 5, 6, 7, 8, 9, 0}, {1, 2, 5, 0}, {1, 3, 0}, {1, 0}};
    int k0 = (int)floor(lo) - 1, k1 = (int)ceil(hi) + 1;
    int stride = 1;
    for (int set = 0; stride <= 1000;) {
        double t[CANVAS_MAX_TICKS];
        int n = 0, over = 0;
        for (int k = k0; k <= k1 && !over; k++) {
            if (((k % stride) + stride) % stride)
                continue;
            for (int j = 0; sets[set][j]; j++) {
                double v = k + log10((double)sets[set][j]);
                if (v < lo - TICK_EPS || v > hi + TICK_EPS)
                    continue;
                if (n >= max_ticks || n >= CANVAS_MAX_TICKS) {
                    over = 1;
                    break;
                }
                t[n++] = v;
            }
        }
        if (!over) {
            if (n < 2 && set == 0) {
                /* narrower than one mantissa step: linear ticks of the values */
                double lin[CANVAS_MAX_TICKS], st = 0;
                int m = canvas_ticks(pow(10, lo), pow(10, hi), max_ticks, lin, CANVAS_MAX_TICKS, &st);
                if (m > n) {
                    int w = 0;
                    for (int i = 0; i < m && w < cap; i++)
                        if (lin[i] > 0)
                            out[w++] = log10(lin[i]);
                    return w;
                }
            }
            if (n > cap)
                n = cap;
            memcpy(out, t, (size_t)n * sizeof t[0]);
            return n;
        }
        if (set < 3)
            set++;
        else
            stride = stride == 1 ? 2 : stride == 2 ? 5 : stride * 2;
    }
    return 0;
}

/* Ticks of one axis (y: 1 for the y axis) for at most n ticks, by its
 * scale; *s is the step for the labels (0 on a log axis: each label is
 * formatted for its own value). */
static int axis_ticks(const struct canvas_axes *ax, int y, int n, double *t, double *s)
{
    double lo = y ? ax->y_min : ax->x_min, hi = y ? ax->y_max : ax->x_max;
    unsigned log = y ? CANVAS_SCALE_LOG_Y : CANVAS_SCALE_LOG_X;
    unsigned integer = y ? CANVAS_SCALE_INT_Y : CANVAS_SCALE_INT_X;
    if (ax->scale & log) {
        *s = 0;
        return log_ticks(lo, hi, n, t, CANVAS_MAX_TICKS);
    }
    int got = canvas_ticks(lo, hi, n, t, CANVAS_MAX_TICKS, s);
    if ((ax->scale & integer) && got > 0 && *s < 1) {
        int w = 0; /* keep the whole numbers only */
        for (int i = 0; i < got; i++)
            if (fabs(t[i] - round(t[i])) < TICK_EPS)
                t[w++] = round(t[i]);
        got = w;
        *s = 1;
    }
    return got;
}

/* Label of tick v of one axis (its value 10^v on a log axis). */
static int axis_label(const struct canvas_axes *ax, int y, double v, double s, char *buf,
                      size_t cap)
{
    if (ax->scale & (y ? CANVAS_SCALE_LOG_Y : CANVAS_SCALE_LOG_X)) {
        double x = pow(10, v);
        double e = floor(log10(x) + TICK_EPS);
        /* the step of the value's own last digit: 0.003 -> 0.001, 20 -> 10,
         * 0.0025 (a linear tick) -> 0.0001 */
        double step = pow(10, e);
        for (int i = 0; i < 6 && fabs(x / step - round(x / step)) > 1e-6 * (x / step); i++)
            step /= 10;
        return canvas_tick_label(x, step, buf, cap);
    }
    return canvas_tick_label(v, s, buf, cap);
}

/* ------------------------------------------------------------ layout */

static int has_text(const char *s) { return s && *s; }

/* Picks the y ticks for a plot of height h: the most ticks whose rows are
 * at least two apart (a blank row between labels). */
static void choose_yticks(struct canvas_axes *ax)
{
    struct canvas_map *m = &ax->map;
    ax->ny = 0;
    ax->ystep = 0.0;
    int hi = (m->area.h + 1) / 2;
    if (hi > CANVAS_MAX_TICKS)
        hi = CANVAS_MAX_TICKS;
    for (int n = hi; n >= 1; n--) {
        double t[CANVAS_MAX_TICKS], s = 0.0;
        int got = axis_ticks(ax, 1, n, t, &s);
        int ok = got > 0, prev = 0, first = 1;
        for (int i = 0; i < got && ok; i++) {
            int row;
            if (!map_row(m, t[i], &row)) {
                ok = 0;
                break;
            }
            if (!first && (row - prev < 2 && prev - row < 2))
                ok = 0;
            prev = row;
            first = 0;
        }
        if (ok) {
            ax->ny = got;
            memcpy(ax->yticks, t, (size_t)got * sizeof t[0]);
            ax->ystep = s;
            return;
        }
    }
}

/* Picks the x ticks: the most whose centred labels fit inside the outer
 * rectangle with a blank between neighbours.  Returns 0 if none fit. */
static int choose_xticks(struct canvas_axes *ax)
{
    struct canvas_map *m = &ax->map;
    ax->nx = 0;
    ax->xstep = 0.0;
    int hi = m->area.w / 2 + 1;
    if (hi > CANVAS_MAX_TICKS)
        hi = CANVAS_MAX_TICKS;
    long left = ax->outer.x, right = (long)ax->outer.x + ax->outer.w;
    for (int n = hi; n >= 1; n--) {
        double t[CANVAS_MAX_TICKS], s = 0.0;
        int got = axis_ticks(ax, 0, n, t, &s);
        int ok = got > 0;
        long prev_end = left - 1;
        int kept = 0;
        for (int i = 0; i < got && ok; i++) {
            char lab[LABEL_MAX];
            int col, len = axis_label(ax, 0, t[i], s, lab, sizeof lab);
            if (!map_col(m, t[i], &col)) {
                ok = 0;
                break;
            }
            long start = col - len / 2;
            /* a label that would stick out past either end is dropped if it
             * belongs to the first or last tick (a nice tick at the very end
             * of the range); elsewhere it means too many ticks */
            if ((start < left || start + len > right) && (i == 0 || i == got - 1))
                continue;
            if (start < left || start + len > right || start <= prev_end)
                ok = 0;
            prev_end = start + len;
            t[kept++] = t[i];
        }
        got = kept;
        ok = ok && got > 0;
        if (ok) {
            ax->nx = got;
            memcpy(ax->xticks, t, (size_t)got * sizeof t[0]);
            ax->xstep = s;
            return 1;
        }
    }
    return 0;
}

enum fit { FIT_OK, FIT_TOO_SMALL, FIT_XLABELS };

static enum fit try_layout(struct canvas_axes *ax, unsigned sh)
{
    int top = ((sh & (CANVAS_AXES_TITLE | CANVAS_AXES_YTITLE)) ? 1 : 0) +
              ((sh & CANVAS_AXES_BOX) ? 1 : 0);
    int bottom = ((sh & CANVAS_AXES_FRAME) ? 1 : 0) +
                 ((sh & CANVAS_AXES_XLABELS) ? 1 : 0) +
                 ((sh & CANVAS_AXES_XTITLE) ? 1 : 0);
    int right = (sh & CANVAS_AXES_BOX) ? 1 : 0;
    struct canvas_map *m = &ax->map;
    m->x0 = ax->x_min, m->x1 = ax->x_max, m->y0 = ax->y_min, m->y1 = ax->y_max;
    m->area.h = ax->outer.h - top - bottom;
    ax->nx = ax->ny = 0;
    if (m->area.h < MIN_PLOT_H)
        return FIT_TOO_SMALL;
    m->area.y = ax->outer.y + top;
    m->area.x = ax->outer.x; /* provisional, for the y tick rows */
    m->area.w = 1;
    choose_yticks(ax);
    int lw = 0;
    if (sh & CANVAS_AXES_YLABELS)
        for (int i = 0; i < ax->ny; i++) {
            char lab[LABEL_MAX];
            int len = axis_label(ax, 1, ax->yticks[i], ax->ystep, lab, sizeof lab);
            if (len > lw)
                lw = len;
        }
    int left = lw + ((sh & CANVAS_AXES_FRAME) ? 1 : 0);
    m->area.w = ax->outer.w - left - right;
    if (m->area.w < MIN_PLOT_W)
        return FIT_TOO_SMALL;
    m->area.x = ax->outer.x + left;
    if (!choose_xticks(ax) && (sh & CANVAS_AXES_XLABELS))
        return FIT_XLABELS;
    return FIT_OK;
}

void canvas_axes_layout(struct canvas_axes *ax)
{
    /* Absurd rectangles are cut so that x + w and y + h stay ints: all
     * later arithmetic can then stay in int without overflow. */
    struct canvas_rect *o = &ax->outer;
    if (o->w < 0)
        o->w = 0;
    if (o->h < 0)
        o->h = 0;
    if ((long)o->x + o->w > INT_MAX)
        o->w = INT_MAX - o->x;
    if ((long)o->y + o->h > INT_MAX)
        o->h = INT_MAX - o->y;
    canvas_range_fix(&ax->x_min, &ax->x_max);
    canvas_range_fix(&ax->y_min, &ax->y_max);
    unsigned sh = CANVAS_AXES_FRAME | CANVAS_AXES_XLABELS | CANVAS_AXES_YLABELS;
    if (has_text(ax->title))
        sh |= CANVAS_AXES_TITLE;
    if (has_text(ax->x_title))
        sh |= CANVAS_AXES_XTITLE;
    if (has_text(ax->y_title))
        sh |= CANVAS_AXES_YTITLE;
    if (ax->box)
        sh |= CANVAS_AXES_BOX;
    sh &= ~ax->hide;
    static const unsigned drop_order[] = {
        CANVAS_AXES_BOX,    CANVAS_AXES_YTITLE,  CANVAS_AXES_XTITLE,
        CANVAS_AXES_TITLE,  CANVAS_AXES_YLABELS, CANVAS_AXES_XLABELS,
        CANVAS_AXES_FRAME};
    size_t next = 0;
    for (;;) {
        enum fit f = try_layout(ax, sh);
        if (f == FIT_OK)
            break;
        if (f == FIT_XLABELS) {
            sh &= ~CANVAS_AXES_XLABELS;
            continue;
        }
        while (next < sizeof drop_order / sizeof drop_order[0] &&
               !(sh & drop_order[next]))
            next++;
        if (next == sizeof drop_order / sizeof drop_order[0]) {
            /* Bare data: the whole outer rectangle (maybe empty). */
            sh = 0;
            ax->map.area = ax->outer;
            if (ax->map.area.w < 0)
                ax->map.area.w = 0;
            if (ax->map.area.h < 0)
                ax->map.area.h = 0;
            ax->nx = ax->ny = 0;
            break;
        }
        sh &= ~drop_order[next];
    }
    if (!(sh & CANVAS_AXES_FRAME)) {
        /* Ticks are drawn on the frame; without it they are meaningless. */
        if (!(sh & CANVAS_AXES_XLABELS))
            ax->nx = 0;
        if (!(sh & CANVAS_AXES_YLABELS))
            ax->ny = 0;
    }
    ax->shown = sh;
}

/* ------------------------------------------------------------- draw */

static int in_rect(const struct canvas_rect *r, long x, long y)
{
    return x >= r->x && y >= r->y && x < (long)r->x + r->w &&
           y < (long)r->y + r->h;
}

static void put(struct canvas *c, const struct canvas_rect *clip, long x,
                long y, uint32_t g, int fg, unsigned attr)
{
    if (!in_rect(clip, x, y) || x < 0 || y < 0 || x >= canvas_width(c) ||
        y >= canvas_height(c))
        return;
    const struct canvas_cell *old = canvas_cell(c, (int)x, (int)y);
    if (old)
        canvas_set_cell(c, (int)x, (int)y, g, fg, old->bg, attr);
}

/* Text from x on row y, clipped to [x, limit) and to clip; returns the
 * column after the last cell drawn. */
static long text_clip(struct canvas *c, const struct canvas_rect *clip, long x,
                      long y, const char *s, long limit, int fg, unsigned attr)
{
    if (x < clip->x)
        x = clip->x;
    long right = (long)clip->x + clip->w;
    if (limit > right)
        limit = right;
    if (y < clip->y || y >= (long)clip->y + clip->h || x >= limit ||
        x >= canvas_width(c))
        return x;
    long n = limit - x;
    int drawn = canvas_text(c, (int)x, (int)y, s, (int)(n > 4096 ? 4096 : n), fg,
                            CANVAS_COLOR_DEFAULT, attr);
    return x + drawn;
}

void canvas_axes_draw(struct canvas *c, const struct canvas_axes *ax)
{
    const struct canvas_rect *o = &ax->outer;
    const struct canvas_map *m = &ax->map;
    unsigned sh = ax->shown;
    int fg = ax->fg;
    long px = m->area.x, py = m->area.y, pw = m->area.w, ph = m->area.h;
    long axis_row = py + ph;
    int box = (sh & CANVAS_AXES_BOX) != 0;

    /* Loops run over the part of the plot area that is on the grid only:
     * an area far off the grid costs nothing. */
    long gx0 = px < 0 ? 0 : px, gy0 = py < 0 ? 0 : py;
    long gx1 = px + pw < canvas_width(c) ? px + pw : canvas_width(c);
    long gy1 = py + ph < canvas_height(c) ? py + ph : canvas_height(c);
    if (sh & CANVAS_AXES_FRAME) {
        for (long y = gy0; y < gy1; y++)
            put(c, o, px - 1, y, 0x2502, fg, 0);           /* │ */
        for (long x = gx0; x < gx1; x++)
            put(c, o, x, axis_row, 0x2500, fg, 0);         /* ─ */
        put(c, o, px - 1, axis_row, 0x2514, fg, 0);        /* └ */
        if (box) {
            for (long x = gx0; x < gx1; x++)
                put(c, o, x, py - 1, 0x2500, fg, 0);
            for (long y = gy0; y < gy1; y++)
                put(c, o, px + pw, y, 0x2502, fg, 0);
            put(c, o, px - 1, py - 1, 0x250C, fg, 0);      /* ┌ */
            put(c, o, px + pw, py - 1, 0x2510, fg, 0);     /* ┐ */
            put(c, o, px + pw, axis_row, 0x2518, fg, 0);   /* ┘ */
        }
        for (int i = 0; i < ax->nx; i++) {
            int col;
            if (map_col(m, ax->xticks[i], &col))
                put(c, o, col, axis_row, 0x252C, fg, 0);   /* ┬ */
        }
        for (int i = 0; i < ax->ny; i++) {
            int row;
            if (map_row(m, ax->yticks[i], &row))
                put(c, o, px - 1, row, 0x2524, fg, 0);     /* ┤ */
        }
    }
    long below = axis_row + ((sh & CANVAS_AXES_FRAME) ? 1 : 0);
    if (sh & CANVAS_AXES_XLABELS) {
        for (int i = 0; i < ax->nx; i++) {
            char lab[LABEL_MAX];
            int col, len = axis_label(ax, 0, ax->xticks[i], ax->xstep, lab, sizeof lab);
            if (map_col(m, ax->xticks[i], &col))
                text_clip(c, o, col - len / 2, below, lab, (long)o->x + o->w, fg, 0);
        }
        below++;
    }
    if (sh & CANVAS_AXES_YLABELS) {
        long right = px - ((sh & CANVAS_AXES_FRAME) ? 1 : 0);
        for (int i = 0; i < ax->ny; i++) {
            char lab[LABEL_MAX];
            int row, len = axis_label(ax, 1, ax->yticks[i], ax->ystep, lab, sizeof lab);
            if (map_row(m, ax->yticks[i], &row))
                text_clip(c, o, right - len, row, lab, right, fg, 0);
        }
    }
    if (sh & CANVAS_AXES_XTITLE) {
        long len = canvas_utf8_len(ax->x_title);
        long x = px + (pw - len) / 2;
        text_clip(c, o, x, below, ax->x_title, (long)o->x + o->w, fg, 0);
    }
    long title_from = o->x;
    if (sh & CANVAS_AXES_YTITLE)
        title_from = text_clip(c, o, o->x, o->y, ax->y_title,
                               (long)o->x + o->w, fg, 0) + 1;
    if (sh & CANVAS_AXES_TITLE) {
        long len = canvas_utf8_len(ax->title);
        long x = px + (pw - len) / 2;
        if (x + len > (long)o->x + o->w)
            x = (long)o->x + o->w - len;
        if (x < title_from)
            x = title_from;
        text_clip(c, o, x, o->y, ax->title, (long)o->x + o->w, fg, CANVAS_ATTR_BOLD);
    }
}

/* ----------------------------------------------------- legend, lines */

int canvas_legend(struct canvas *c, const struct canvas_rect *area,
                  const struct canvas_legend_entry *entries, int n, int fg)
{
    if (!entries || n <= 0 || area->w <= 0 || area->h <= 0)
        return 0;
    int lw = 0;
    for (int i = 0; i < n; i++) {
        int len = canvas_utf8_len(entries[i].label);
        if (len > lw)
            lw = len;
    }
    long width = 2 + (long)lw;
    if (width > area->w)
        width = area->w;
    int rows = n < area->h ? n : area->h;
    long x = (long)area->x + area->w - width;
    for (int i = 0; i < rows; i++) {
        long y = (long)area->y + i;
        for (long k = x; k < x + width; k++)
            put(c, area, k, y, ' ', CANVAS_COLOR_DEFAULT, 0);
        uint32_t mk = entries[i].marker ? entries[i].marker : 0x2588;
        put(c, area, x, y, mk, entries[i].color, 0);
        if (width > 2)
            text_clip(c, area, x + 2, y, entries[i].label, x + width, fg, 0);
    }
    return rows;
}

static void ref_cell(struct canvas *c, const struct canvas_map *m, long x,
                     long y, uint32_t g, int fg, unsigned flags)
{
    if (x < 0 || y < 0 || x >= canvas_width(c) || y >= canvas_height(c) ||
        !in_rect(&m->area, x, y))
        return;
    const struct canvas_cell *old = canvas_cell(c, (int)x, (int)y);
    if ((flags & CANVAS_LINE_UNDER) && old->glyph != ' ')
        return;
    canvas_set_cell(c, (int)x, (int)y, g, fg, old->bg, 0);
}

void canvas_hline(struct canvas *c, const struct canvas_map *m, double y,
                  int fg, unsigned flags)
{
    int row;
    if (!map_row(m, y, &row))
        return;
    /* Only the on-grid part of the area is walked (long: no overflow). */
    long w = (long)canvas_width(c) - m->area.x;
    if (w > m->area.w)
        w = m->area.w;
    for (long i = m->area.x < 0 ? -(long)m->area.x : 0; i < w; i++)
        if (!(flags & CANVAS_LINE_DASHED) || i % 2 == 0)
            ref_cell(c, m, (long)m->area.x + i, row, 0x2500, fg, flags);
}

void canvas_vline(struct canvas *c, const struct canvas_map *m, double x,
                  int fg, unsigned flags)
{
    int col;
    if (!map_col(m, x, &col))
        return;
    long h = (long)canvas_height(c) - m->area.y;
    if (h > m->area.h)
        h = m->area.h;
    for (long i = m->area.y < 0 ? -(long)m->area.y : 0; i < h; i++)
        if (!(flags & CANVAS_LINE_DASHED) || i % 2 == 0)
            ref_cell(c, m, col, (long)m->area.y + i, 0x2502, fg, flags);
}
