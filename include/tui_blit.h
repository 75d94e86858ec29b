/* tui_blit: copies a canvas to the curses screen, sending only what
 * changed (canvas_row_diff against the canvas last shown), so a frame
 * where little moved costs little CPU and few bytes on an SSH link.
 * Only the UI thread may call it (it calls curses). */
#ifndef RATTLE_TUI_BLIT_H
#define RATTLE_TUI_BLIT_H

#include "canvas.h"

struct ui_blit;

/* depth: what the terminal can show (256, 8 or none: no colour calls). */
struct ui_blit *ui_blit_create(enum canvas_depth depth);
void ui_blit_free(struct ui_blit *b);
/* The next ui_blit_draw repaints every cell (after a resize, or when the
 * screen may have been disturbed). */
void ui_blit_invalidate(struct ui_blit *b);
/* Copies the changed cells of c to stdscr (no refresh).  Returns an
 * estimate of the bytes curses will write for them (for the bandwidth
 * cap of the frame loop). */
long ui_blit_draw(struct ui_blit *b, const struct canvas *c);
/* The same for rows [y0, y1) only (a slow link sends the status first):
 * the other rows keep what the terminal shows and are sent by a later
 * draw.  The first draw, and any after a size change or an invalidate,
 * sends every row. */
long ui_blit_draw_rows(struct ui_blit *b, const struct canvas *c, int y0, int y1);

#endif
