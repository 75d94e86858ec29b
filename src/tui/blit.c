/* blit.c: canvas -> curses (include/tui_blit.h).
 *
 * Per row, canvas_row_diff gives the span of columns that differ from what
 * was shown; that span is sent with one mvadd_wchnstr.  Colour pairs are
 * allocated on first use with alloc_pair (ncurses >= 6.1) and cached in a
 * (fg, bg) table; if the terminal runs out of pairs the cache is dropped
 * and alloc_pair recycles the least recently used ones. */
#include "tui_blit.h"

#include <curses.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "xalloc.h"

enum { NCOL = 257 }; /* -1 .. 255 */

/* Byte estimate of what curses will write: a cursor move per span and an
 * SGR sequence (e.g. ESC [ 0 ; 1 ; 38 ; 5 ; 203 m) per change of colour or
 * attribute, plus the UTF-8 bytes of the glyphs.  curses may do better (it
 * skips cells the terminal already shows), never much worse. */
#define BLIT_MOVE_BYTES 8
#define BLIT_SGR_BYTES 14

struct ui_blit {
    enum canvas_depth depth;
    struct canvas *shown; /* NULL: repaint all */
    int *pairs;           /* NCOL x NCOL, 0 = not allocated yet */
    int npairs;
    cchar_t *row;
    int rowcap;
};

struct ui_blit *ui_blit_create(enum canvas_depth depth)
{
    struct ui_blit *b = xcalloc(1, sizeof *b);
    b->depth = depth;
    b->pairs = xcalloc((size_t)NCOL * NCOL, sizeof *b->pairs);
    return b;
}

void ui_blit_free(struct ui_blit *b)
{
    if (!b)
        return;
    canvas_free(b->shown);
    free(b->pairs);
    free(b->row);
    free(b);
}

void ui_blit_invalidate(struct ui_blit *b)
{
    canvas_free(b->shown);
    b->shown = NULL;
}

static int pair_of(struct ui_blit *b, int fg, int bg)
{
    if (b->depth == CANVAS_DEPTH_NONE)
        return 0;
    fg = canvas_color_at_depth(fg, b->depth);
    bg = canvas_color_at_depth(bg, b->depth);
    if (fg < 0 && bg < 0)
        return 0;
    int *slot = &b->pairs[(fg + 1) * NCOL + (bg + 1)];
    if (*slot > 0)
        return *slot;
    if (b->npairs >= COLOR_PAIRS - 2) {
        memset(b->pairs, 0, (size_t)NCOL * NCOL * sizeof *b->pairs);
        b->npairs = 0;
    }
    int p = alloc_pair(fg, bg);
    if (p < 0)
        return 0;
    *slot = p;
    b->npairs++;
    return p;
}

long ui_blit_draw(struct ui_blit *b, const struct canvas *c)
{
    return ui_blit_draw_rows(b, c, 0, canvas_height(c));
}

long ui_blit_draw_rows(struct ui_blit *b, const struct canvas *c, int y0, int y1)
{
    int w = canvas_width(c), h = canvas_height(c);
    /* nothing shown yet, or another size: every row, whatever was asked */
    int partial = b->shown && canvas_width(b->shown) == w && canvas_height(b->shown) == h &&
                  (y0 > 0 || y1 < h);
    if (!partial) {
        y0 = 0;
        y1 = h;
    }
    if (y0 < 0)
        y0 = 0;
    if (y1 > h)
        y1 = h;
    if (w > b->rowcap) {
        b->rowcap = w;
        b->row = xrealloc(b->row, (size_t)w * sizeof *b->row);
    }
    long bytes = 0;
    for (int y = y0; y < y1; y++) {
        int x0 = 0, x1 = w;
        if (b->shown && !canvas_row_diff(b->shown, c, y, &x0, &x1))
            continue;
        if (x1 > w)
            x1 = w;
        int last_pair = -1;
        attr_t last_a = A_NORMAL;
        bytes += BLIT_MOVE_BYTES;
        for (int x = x0; x < x1; x++) {
            const struct canvas_cell *k = canvas_cell(c, x, y);
            wchar_t wc[2] = {(wchar_t)k->glyph, 0};
            attr_t a = (k->attr & CANVAS_ATTR_BOLD) ? A_BOLD : A_NORMAL;
            int pair = pair_of(b, k->fg, k->bg);
            setcchar(&b->row[x - x0], wc, a, 0, &pair);
            bytes += k->glyph < 0x80 ? 1 : k->glyph < 0x800 ? 2 : 3;
            if (pair != last_pair || a != last_a)
                bytes += BLIT_SGR_BYTES;
            last_pair = pair;
            last_a = a;
        }
        if (x1 > x0)
            mvadd_wchnstr(y, x0, b->row, x1 - x0);
    }
    if (!b->shown) {
        b->shown = canvas_copy(c);
    } else if (!partial) {
        canvas_copy_into(b->shown, c);
    } else { /* remember only the rows sent: the others still differ */
        for (int y = y0; y < y1; y++)
            for (int x = 0; x < w; x++) {
                const struct canvas_cell *k = canvas_cell(c, x, y);
                canvas_set_cell(b->shown, x, y, k->glyph, k->fg, k->bg, k->attr);
            }
    }
    return bytes;
}
