/* export.c: the grid as UTF-8 text, ANSI (SGR) text and SVG, to a FILE*;
 * see include/canvas.h.  (Files are opened by the caller: outfile.h.)
 *
 * All numbers are printed with integer formats only: a program that calls
 * setlocale(LC_ALL, "") may have a decimal comma, which would break SVG. */
#include "canvas.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "xalloc.h"

size_t canvas_row_utf8(const struct canvas *c, int y, char *buf, size_t cap)
{
    if (cap > 0)
        buf[0] = '\0';
    if (y < 0 || y >= canvas_height(c))
        return 0;
    size_t need = 0, used = 0;
    int full = 0; /* once a code point did not fit, nothing more is written */
    for (int x = 0; x < canvas_width(c); x++) {
        char u[4];
        int n = canvas_utf8_encode(canvas_cell(c, x, y)->glyph, u);
        if (!full && cap > 0 && used + (size_t)n < cap) {
            memcpy(buf + used, u, (size_t)n);
            used += (size_t)n;
        } else {
            full = 1;
        }
        need += (size_t)n;
    }
    if (cap > 0)
        buf[used] = '\0';
    return need;
}

/* Columns up to the last one that shows anything: trailing spaces on the
 * default background are dropped (as terminals' "capture" does). */
static int trimmed_width(const struct canvas *c, int y, enum canvas_depth d)
{
    int w = canvas_width(c);
    while (w > 0) {
        const struct canvas_cell *k = canvas_cell(c, w - 1, y);
        if (k->glyph != ' ' || canvas_color_at_depth(k->bg, d) >= 0)
            break;
        w--;
    }
    return w;
}

static int put_glyph(uint32_t g, FILE *f)
{
    char u[4];
    int n = canvas_utf8_encode(g, u);
    return fwrite(u, 1, (size_t)n, f) == (size_t)n ? 0 : -1;
}

static int export_txt(const struct canvas *c, FILE *f)
{
    for (int y = 0; y < canvas_height(c); y++) {
        int w = trimmed_width(c, y, CANVAS_DEPTH_NONE);
        for (int x = 0; x < w; x++)
            put_glyph(canvas_cell(c, x, y)->glyph, f);
        fputc('\n', f);
    }
    return 0;
}

/* ---------------------------------------------------------------- ANSI */

struct sgr {
    int fg, bg, bold;
};

static void sgr_color(FILE *f, int col, int is_bg, enum canvas_depth d)
{
    if (col < 0)
        return;
    if (d == CANVAS_DEPTH_8)
        fprintf(f, ";%d", (is_bg ? 40 : 30) + col);
    else
        fprintf(f, ";%d;5;%d", is_bg ? 48 : 38, col);
}

static void sgr_emit(FILE *f, struct sgr s, enum canvas_depth d)
{
    /* Always reset first ("0"): simpler than tracking which attributes
     * must be turned off, and only emitted when the style changes. */
    fputs("\033[0", f);
    if (s.bold)
        fputs(";1", f);
    sgr_color(f, s.fg, 0, d);
    sgr_color(f, s.bg, 1, d);
    fputc('m', f);
}

static int export_ansi(const struct canvas *c, FILE *f)
{
    enum canvas_depth d = canvas_depth(c);
    for (int y = 0; y < canvas_height(c); y++) {
        struct sgr cur = {CANVAS_COLOR_DEFAULT, CANVAS_COLOR_DEFAULT, 0};
        int w = trimmed_width(c, y, d);
        for (int x = 0; x < w; x++) {
            const struct canvas_cell *k = canvas_cell(c, x, y);
            struct sgr s = {canvas_color_at_depth(k->fg, d),
                            canvas_color_at_depth(k->bg, d),
                            (k->attr & CANVAS_ATTR_BOLD) != 0};
            if (s.fg != cur.fg || s.bg != cur.bg || s.bold != cur.bold) {
                sgr_emit(f, s, d);
                cur = s;
            }
            put_glyph(k->glyph, f);
        }
        if (cur.fg >= 0 || cur.bg >= 0 || cur.bold)
            fputs("\033[0m", f);
        fputc('\n', f);
    }
    return 0;
}

/* ----------------------------------------------------------------- SVG */

/* Cell geometry in tenths of a pixel: a 14 px monospace font advances
 * about 0.6 em (8.4 px) and needs about 17 px of line height; the baseline
 * sits 13 px below the top of the cell. */
enum { FONT_PX = 14, CELL_W10 = 84, CELL_H10 = 170, BASE10 = 130 };

/* Default colours of the snapshot: xterm's default white on black. */
#define SVG_DEFAULT_FG "#e5e5e5"
#define SVG_DEFAULT_BG "#000000"

static void tenths(FILE *f, long v)
{
    fprintf(f, "%ld.%ld", v / 10, v % 10);
}

static void svg_color(FILE *f, int col, const char *dflt)
{
    uint8_t rgb[3];
    if (canvas_color_rgb(col, rgb) == 0)
        fprintf(f, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
    else
        fputs(dflt, f);
}

static void svg_glyph(FILE *f, uint32_t g)
{
    switch (g) {
    case '&': fputs("&amp;", f); break;
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '"': fputs("&quot;", f); break;
    case '\'': fputs("&apos;", f); break;
    default: put_glyph(g, f); break;
    }
}

static int export_svg(const struct canvas *c, FILE *f)
{
    enum canvas_depth d = canvas_depth(c);
    int w = canvas_width(c), h = canvas_height(c);
    long W = (long)w * CELL_W10, H = (long)h * CELL_H10;
    fputs("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"", f);
    tenths(f, W);
    fputs("\" height=\"", f);
    tenths(f, H);
    fputs("\" viewBox=\"0 0 ", f);
    tenths(f, W);
    fputc(' ', f);
    tenths(f, H);
    fprintf(f, "\" font-family=\"DejaVu Sans Mono, Menlo, Consolas, monospace\""
               " font-size=\"%d\">\n", FONT_PX);
    fputs("<rect width=\"100%\" height=\"100%\" fill=\"" SVG_DEFAULT_BG "\"/>\n", f);
    for (int y = 0; y < h; y++) {
        /* Background runs. */
        for (int x = 0; x < w;) {
            int bg = canvas_color_at_depth(canvas_cell(c, x, y)->bg, d);
            int e = x + 1;
            while (e < w && canvas_color_at_depth(canvas_cell(c, e, y)->bg, d) == bg)
                e++;
            if (bg >= 0) {
                fputs("<rect x=\"", f);
                tenths(f, (long)x * CELL_W10);
                fputs("\" y=\"", f);
                tenths(f, (long)y * CELL_H10);
                fputs("\" width=\"", f);
                tenths(f, (long)(e - x) * CELL_W10);
                fputs("\" height=\"", f);
                tenths(f, CELL_H10);
                fputs("\" fill=\"", f);
                svg_color(f, bg, SVG_DEFAULT_BG);
                fputs("\"/>\n", f);
            }
            x = e;
        }
        /* Text runs of one style; every glyph gets its own x so the grid
         * stays aligned even when braille comes from a fallback font. */
        for (int x = 0; x < w;) {
            const struct canvas_cell *k = canvas_cell(c, x, y);
            if (k->glyph == ' ') {
                x++;
                continue;
            }
            int fg = canvas_color_at_depth(k->fg, d);
            int bold = (k->attr & CANVAS_ATTR_BOLD) != 0;
            int e = x + 1;
            while (e < w) {
                const struct canvas_cell *n = canvas_cell(c, e, y);
                if (n->glyph == ' ' || canvas_color_at_depth(n->fg, d) != fg ||
                    ((n->attr & CANVAS_ATTR_BOLD) != 0) != bold)
                    break;
                e++;
            }
            fputs("<text x=\"", f);
            for (int i = x; i < e; i++) {
                if (i > x)
                    fputc(' ', f);
                tenths(f, (long)i * CELL_W10);
            }
            fputs("\" y=\"", f);
            tenths(f, (long)y * CELL_H10 + BASE10);
            fputs("\" fill=\"", f);
            svg_color(f, fg, SVG_DEFAULT_FG);
            fputs(bold ? "\" font-weight=\"bold\">" : "\">", f);
            for (int i = x; i < e; i++)
                svg_glyph(f, canvas_cell(c, i, y)->glyph);
            fputs("</text>\n", f);
            x = e;
        }
    }
    fputs("</svg>\n", f);
    return 0;
}

int canvas_export(const struct canvas *c, FILE *f, enum canvas_format fmt)
{
    switch (fmt) {
    case CANVAS_FMT_TXT:
        export_txt(c, f);
        break;
    case CANVAS_FMT_ANSI:
        export_ansi(c, f);
        break;
    case CANVAS_FMT_SVG:
        export_svg(c, f);
        break;
    default:
        errno = EINVAL;
        return -1;
    }
    /* stdio errors are sticky: one check at the end sees any failed write. */
    if (fflush(f) != 0 || ferror(f))
        return -1;
    return 0;
}

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    if (a < b)
        return 0;
    for (size_t i = 0; i < b; i++) {
        char x = s[a - b + i];
        if (x >= 'A' && x <= 'Z')
            x = (char)(x - 'A' + 'a');
        if (x != suf[i])
            return 0;
    }
    return 1;
}

int canvas_format_from_path(const char *path)
{
    if (!path)
        return -1;
    if (ends_with(path, ".txt"))
        return CANVAS_FMT_TXT;
    if (ends_with(path, ".ans") || ends_with(path, ".ansi"))
        return CANVAS_FMT_ANSI;
    if (ends_with(path, ".svg"))
        return CANVAS_FMT_SVG;
    return -1;
}
