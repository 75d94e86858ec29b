/* canvas.c: the cell grid, text, diffing and the colour palette; see
 * include/canvas.h.  Cells are stored row-major; a 0-size grid has no
 * storage at all (xalloc treats zero-size allocations as fatal). */
#include "canvas.h"

#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

struct canvas {
    int w, h;
    enum canvas_mode mode;
    enum canvas_depth depth;
    struct canvas_cell *cells; /* w * h, NULL when empty */
};

static const struct canvas_cell blank_cell = {
    ' ', CANVAS_COLOR_DEFAULT, CANVAS_COLOR_DEFAULT, 0};

static int clamp_dim(int n)
{
    if (n < 0)
        return 0;
    return n > CANVAS_MAX_DIM ? CANVAS_MAX_DIM : n;
}

static int16_t sane_color(int color)
{
    return (int16_t)(color >= 0 && color <= 255 ? color : CANVAS_COLOR_DEFAULT);
}

static struct canvas_cell *alloc_cells(int w, int h)
{
    if (w == 0 || h == 0)
        return NULL;
    struct canvas_cell *cells = xmalloc((size_t)w * (size_t)h * sizeof *cells);
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
        cells[i] = blank_cell;
    return cells;
}

struct canvas *canvas_create(int w, int h, enum canvas_mode mode)
{
    struct canvas *c = xmalloc(sizeof *c);
    c->w = clamp_dim(w);
    c->h = clamp_dim(h);
    c->mode = mode == CANVAS_ASCII ? CANVAS_ASCII : CANVAS_BRAILLE;
    c->depth = CANVAS_DEPTH_256;
    c->cells = alloc_cells(c->w, c->h);
    return c;
}

void canvas_free(struct canvas *c)
{
    if (!c)
        return;
    free(c->cells);
    free(c);
}

int canvas_width(const struct canvas *c) { return c->w; }
int canvas_height(const struct canvas *c) { return c->h; }
enum canvas_mode canvas_mode(const struct canvas *c) { return c->mode; }
enum canvas_depth canvas_depth(const struct canvas *c) { return c->depth; }

void canvas_set_depth(struct canvas *c, enum canvas_depth depth)
{
    /* Anything unknown is treated as "no colour", the safe choice. */
    c->depth = depth == CANVAS_DEPTH_256 || depth == CANVAS_DEPTH_8
                   ? depth
                   : CANVAS_DEPTH_NONE;
}

void canvas_clear(struct canvas *c)
{
    for (size_t i = 0; i < (size_t)c->w * (size_t)c->h; i++)
        c->cells[i] = blank_cell;
}

void canvas_clear_rect(struct canvas *c, const struct canvas_rect *r)
{
    int x0 = r->x < 0 ? 0 : r->x, y0 = r->y < 0 ? 0 : r->y;
    /* long: r->x + r->w may overflow int for hostile rectangles */
    long x1 = (long)r->x + r->w, y1 = (long)r->y + r->h;
    if (x1 > c->w)
        x1 = c->w;
    if (y1 > c->h)
        y1 = c->h;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            c->cells[(size_t)y * (size_t)c->w + (size_t)x] = blank_cell;
}

void canvas_resize(struct canvas *c, int w, int h)
{
    w = clamp_dim(w);
    h = clamp_dim(h);
    if (w == c->w && h == c->h)
        return;
    struct canvas_cell *cells = alloc_cells(w, h);
    int cw = w < c->w ? w : c->w, ch = h < c->h ? h : c->h;
    for (int y = 0; cw > 0 && y < ch; y++) /* memcpy(NULL, ...) is UB */
        memcpy(&cells[(size_t)y * (size_t)w], &c->cells[(size_t)y * (size_t)c->w],
               (size_t)cw * sizeof *cells);
    free(c->cells);
    c->cells = cells;
    c->w = w;
    c->h = h;
}

struct canvas *canvas_copy(const struct canvas *c)
{
    struct canvas *d = canvas_create(c->w, c->h, c->mode);
    d->depth = c->depth;
    if (d->cells)
        memcpy(d->cells, c->cells, (size_t)c->w * (size_t)c->h * sizeof *d->cells);
    return d;
}

void canvas_copy_into(struct canvas *dst, const struct canvas *src)
{
    if (dst == src)
        return;
    if (dst->w != src->w || dst->h != src->h) {
        free(dst->cells);
        dst->w = src->w;
        dst->h = src->h;
        dst->cells = alloc_cells(dst->w, dst->h);
    }
    dst->mode = src->mode;
    dst->depth = src->depth;
    if (dst->cells)
        memcpy(dst->cells, src->cells,
               (size_t)src->w * (size_t)src->h * sizeof *dst->cells);
}

const struct canvas_cell *canvas_cell(const struct canvas *c, int x, int y)
{
    if (x < 0 || y < 0 || x >= c->w || y >= c->h)
        return NULL;
    return &c->cells[(size_t)y * (size_t)c->w + (size_t)x];
}

/* Non-ASCII glyph -> a printable ASCII stand-in.  Braille keeps its density
 * (canvas_braille_ascii) so an ASCII canvas given braille still shows the
 * data; box drawing keeps its shape as far as - | + can. */
static uint32_t ascii_fallback(uint32_t g)
{
    if (g >= 32 && g <= 126)
        return g;
    if (g >= 0x2800 && g <= 0x28FF)
        return (uint32_t)canvas_braille_ascii(g - 0x2800);
    switch (g) {
    case 0x2500: case 0x2501: case 0x254C: case 0x254D: case 0x2504:
    case 0x2508: case 0x2574: case 0x2576:
        return '-';
    case 0x2502: case 0x2503: case 0x254E: case 0x254F: case 0x2506:
    case 0x250A: case 0x2575: case 0x2577:
        return '|';
    case 0x2580: /* upper half: looks like a high bar */
        return '"';
    case 0x2584:
        return '_';
    case 0x2588: case 0x2591: case 0x2592: case 0x2593: case 0x25A0:
        return '#';
    case 0x25CF: case 0x25CB: case 0x25E6: case 0x2022: /* bullets */
        return 'o';
    case 0x00B7: /* middle dot */
        return '.';
    case 0x25B2: case 0x25B4:
        return '^';
    case 0x25BC: case 0x25BE:
        return 'v';
    case 0x00D7:
        return 'x';
    default:
        break;
    }
    /* The rest of the box-drawing block: corners, tees and crosses. */
    if (g >= 0x250C && g <= 0x256C)
        return '+';
    return '?';
}

static uint32_t sane_glyph(uint32_t g, enum canvas_mode mode)
{
    /* C0, DEL and C1 controls would move the cursor or be eaten by the
     * terminal; surrogates and values past U+10FFFF are not characters. */
    if (g < 32 || (g >= 127 && g < 160) || (g >= 0xD800 && g <= 0xDFFF) ||
        g > 0x10FFFF)
        return '?';
    return mode == CANVAS_ASCII ? ascii_fallback(g) : g;
}

void canvas_set_cell(struct canvas *c, int x, int y, uint32_t glyph, int fg,
                     int bg, unsigned attr)
{
    if (x < 0 || y < 0 || x >= c->w || y >= c->h)
        return;
    struct canvas_cell *cell = &c->cells[(size_t)y * (size_t)c->w + (size_t)x];
    cell->glyph = sane_glyph(glyph, c->mode);
    cell->fg = sane_color(fg);
    cell->bg = sane_color(bg);
    cell->attr = (uint8_t)(attr & CANVAS_ATTR_BOLD);
}

/* Decodes one code point from s (at least one byte, not NUL); stores it in
 * *cp and returns the bytes used.  Malformed, overlong and surrogate
 * sequences give U+FFFD and consume one byte, so decoding always advances. */
static int utf8_decode(const unsigned char *s, uint32_t *cp)
{
    unsigned char b = s[0];
    int n;
    uint32_t v, min;
    if (b < 0x80) {
        *cp = b;
        return 1;
    } else if ((b & 0xE0) == 0xC0) {
        n = 2, v = b & 0x1Fu, min = 0x80;
    } else if ((b & 0xF0) == 0xE0) {
        n = 3, v = b & 0x0Fu, min = 0x800;
    } else if ((b & 0xF8) == 0xF0) {
        n = 4, v = b & 0x07u, min = 0x10000;
    } else {
        *cp = 0xFFFD;
        return 1;
    }
    for (int i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80) { /* also stops at the NUL */
            *cp = 0xFFFD;
            return 1;
        }
        v = (v << 6) | (s[i] & 0x3Fu);
    }
    if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) {
        *cp = 0xFFFD;
        return 1;
    }
    *cp = v;
    return n;
}

int canvas_text(struct canvas *c, int x, int y, const char *utf8,
                int max_cells, int fg, int bg, unsigned attr)
{
    if (!utf8)
        return 0;
    const unsigned char *s = (const unsigned char *)utf8;
    int n = 0;
    while (*s && (max_cells < 0 || n < max_cells)) {
        uint32_t cp;
        s += utf8_decode(s, &cp);
        /* long: x + n must not overflow for x near INT_MAX */
        long cx = (long)x + n;
        if (cx >= 0 && cx < c->w)
            canvas_set_cell(c, (int)cx, y, cp, fg, bg, attr);
        n++;
    }
    return n;
}

int canvas_utf8_len(const char *utf8)
{
    if (!utf8)
        return 0;
    const unsigned char *s = (const unsigned char *)utf8;
    int n = 0;
    while (*s) {
        uint32_t cp;
        s += utf8_decode(s, &cp);
        n++;
    }
    return n;
}

int canvas_utf8_encode(uint32_t cp, char out[4])
{
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        cp = 0xFFFD;
    if (cp < 0x80) {
        out[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        out[0] = (char)(0xC0 | (cp >> 6));
        out[1] = (char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | (cp >> 12));
        out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | (cp >> 18));
    out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
    out[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
    out[3] = (char)(0x80 | (cp & 0x3F));
    return 4;
}

/* ---------------------------------------------------------------- diff */

int canvas_cell_equal(const struct canvas_cell *a, const struct canvas_cell *b)
{
    if (!a || !b)
        return a == b;
    /* Field by field: the struct has padding, so memcmp would be wrong. */
    return a->glyph == b->glyph && a->fg == b->fg && a->bg == b->bg &&
           a->attr == b->attr;
}

int canvas_row_diff(const struct canvas *a, const struct canvas *b, int y,
                    int *x0, int *x1)
{
    int ina = y >= 0 && y < a->h, inb = y >= 0 && y < b->h;
    int wa = ina ? a->w : 0, wb = inb ? b->w : 0;
    int lo = -1, hi = -1;
    if (wa != wb) {
        lo = 0;
        hi = wa > wb ? wa : wb;
    } else {
        for (int x = 0; x < wa; x++)
            if (!canvas_cell_equal(canvas_cell(a, x, y), canvas_cell(b, x, y))) {
                if (lo < 0)
                    lo = x;
                hi = x + 1;
            }
    }
    if (lo < 0 || hi <= lo)
        return 0;
    if (x0)
        *x0 = lo;
    if (x1)
        *x1 = hi;
    return 1;
}

/* -------------------------------------------------------------- colour */

/* xterm's default RGB for the 16 system colours. */
static const uint8_t system_rgb[16][3] = {
    {0, 0, 0},       {205, 0, 0},     {0, 205, 0},   {205, 205, 0},
    {0, 0, 238},     {205, 0, 205},   {0, 205, 205}, {229, 229, 229},
    {127, 127, 127}, {255, 0, 0},     {0, 255, 0},   {255, 255, 0},
    {92, 92, 255},   {255, 0, 255},   {0, 255, 255}, {255, 255, 255},
};

/* The 6 levels of each channel of the 6x6x6 cube (indices 16..231). */
static const uint8_t cube_level[6] = {0, 95, 135, 175, 215, 255};

int canvas_color_rgb(int color, uint8_t rgb[3])
{
    if (color < 0 || color > 255)
        return -1;
    if (color < 16) {
        memcpy(rgb, system_rgb[color], 3);
    } else if (color < 232) {
        int i = color - 16;
        rgb[0] = cube_level[i / 36];
        rgb[1] = cube_level[(i / 6) % 6];
        rgb[2] = cube_level[i % 6];
    } else {
        uint8_t v = (uint8_t)(8 + 10 * (color - 232)); /* 8 .. 238 */
        rgb[0] = rgb[1] = rgb[2] = v;
    }
    return 0;
}

/* Darkest "brightest channel" that still counts as a colour rather than
 * black when reducing to 8 colours: 64 sits between the cube's 0 and 95 and
 * near the bottom of the grey ramp, so only near-black becomes black. */
enum { DARK_LIMIT = 64 };

int canvas_color_to_8(int color)
{
    if (color < 0 || color > 255)
        return CANVAS_COLOR_DEFAULT;
    if (color < 8)
        return color;
    uint8_t rgb[3];
    canvas_color_rgb(color, rgb);
    int max = rgb[0];
    if (rgb[1] > max)
        max = rgb[1];
    if (rgb[2] > max)
        max = rgb[2];
    if (max < DARK_LIMIT)
        return 0;
    /* ANSI order: bit 0 red, bit 1 green, bit 2 blue (1 red ... 7 white). */
    int out = 0;
    for (int ch = 0; ch < 3; ch++)
        if (2 * rgb[ch] >= max)
            out |= 1 << ch;
    return out;
}

int canvas_color_at_depth(int color, enum canvas_depth depth)
{
    if (color < 0 || color > 255)
        return CANVAS_COLOR_DEFAULT;
    switch (depth) {
    case CANVAS_DEPTH_256:
        return color;
    case CANVAS_DEPTH_8:
        return canvas_color_to_8(color);
    default:
        return CANVAS_COLOR_DEFAULT;
    }
}

static int clamp255(int v) { return v < 0 ? 0 : v > 255 ? 255 : v; }

static int sq(int v) { return v * v; }

int canvas_color_from_rgb(int r, int g, int b)
{
    r = clamp255(r);
    g = clamp255(g);
    b = clamp255(b);
    /* Nearest cube level per channel (levels are monotone, so per-channel
     * nearest gives the nearest cube colour). */
    int q[3], v[3] = {r, g, b};
    for (int ch = 0; ch < 3; ch++) {
        int best = 0;
        for (int k = 1; k < 6; k++)
            if (abs(v[ch] - cube_level[k]) < abs(v[ch] - cube_level[best]))
                best = k;
        q[ch] = best;
    }
    int cube = 16 + 36 * q[0] + 6 * q[1] + q[2];
    int dc = sq(r - cube_level[q[0]]) + sq(g - cube_level[q[1]]) +
             sq(b - cube_level[q[2]]);
    /* Nearest grey of the 24-step ramp 8, 18, ..., 238. */
    int mean = (r + g + b) / 3;
    int gi = (mean - 3) / 10;
    if (gi < 0)
        gi = 0;
    if (gi > 23)
        gi = 23;
    int gv = 8 + 10 * gi;
    int dg = sq(r - gv) + sq(g - gv) + sq(b - gv);
    return dg < dc ? 232 + gi : cube;
}
