/* layout.c: panes for a terminal size (include/tui.h).
 *
 * Rules (the only place that knows them):
 *   - below UI_MIN_W x UI_MIN_H: "too small", nothing else;
 *   - the bottom status_rows + 1 rows are the status area;
 *   - maximised, or smaller than UI_DASH_MIN_W x UI_DASH_MIN_H: one pane,
 *     the focused view, over the whole area above the status;
 *   - else a dashboard grid: 3 columns from 180 columns up, else 2; 2 rows
 *     when each would get at least 12 rows, else 1.  With fewer views than
 *     cells, the first pane (the time series) spans the spare columns of
 *     the top row.  If the focused view is not on the dashboard it takes
 *     the last pane, so Tab visits every view.
 *   - one blank column separates neighbouring panes (the renderer draws a
 *     thin rule there); rows of panes touch (each pane has a header row).
 */
#include "tui.h"

#include <string.h>

enum { DASH_3COL_W = 180, PANE_MIN_ROWS = 12 };

static struct canvas_rect rect(int x, int y, int w, int h)
{
    struct canvas_rect r = {x, y, w, h};
    return r;
}

void ui_layout_compute(int w, int h, int status_rows, const int *dash, int ndash,
                       int focus, int maximised, struct ui_layout *out)
{
    memset(out, 0, sizeof *out);
    out->w = w;
    out->h = h;
    if (w < UI_MIN_W || h < UI_MIN_H) {
        out->too_small = 1;
        return;
    }
    if (status_rows < 1)
        status_rows = 1;
    if (status_rows > UI_MAX_STATUS_ROWS)
        status_rows = UI_MAX_STATUS_ROWS;
    int srows = status_rows + 1;
    out->status = rect(0, h - srows, w, srows);
    int area_h = h - srows;

    if (ndash > UI_MAX_PANES)
        ndash = UI_MAX_PANES;
    int big = w >= UI_DASH_MIN_W && h >= UI_DASH_MIN_H;
    if (maximised || !big || ndash <= 1) {
        out->npanes = 1;
        out->panes[0].view = focus;
        out->panes[0].r = rect(0, 0, w, area_h);
        return;
    }
    int cols = w >= DASH_3COL_W ? 3 : 2;
    int rows = area_h >= 2 * PANE_MIN_ROWS ? 2 : 1;
    while (cols * rows > ndash && cols > 1 && (cols - 1) * rows >= ndash)
        cols--;
    while (cols * rows > ndash && rows > 1 && cols * (rows - 1) >= ndash)
        rows--;
    int cells = cols * rows;
    int n = ndash < cells ? ndash : cells;
    int views[UI_MAX_PANES];
    int has_focus = 0;
    for (int i = 0; i < n; i++) {
        views[i] = dash[i];
        if (dash[i] == focus)
            has_focus = 1;
    }
    if (!has_focus && focus >= 0)
        views[n - 1] = focus;

    int spare = cells - n;                 /* cells the first pane absorbs */
    int top_cells = cols - spare;          /* panes on the top row */
    if (top_cells < 1)
        top_cells = 1;
    /* column boundaries: col c spans [cx[c], cx[c+1] - 1) (one blank gap) */
    int cx[4];
    for (int c = 0; c <= cols; c++)
        cx[c] = (int)((long)c * (w + 1) / cols);
    int ry[3];
    for (int r = 0; r <= rows; r++)
        ry[r] = (int)((long)r * area_h / rows);

    int k = 0;
    for (int r = 0; r < rows && k < n; r++) {
        int c = 0;
        while (c < cols && k < n) {
            int span = (r == 0 && k == 0) ? 1 + spare : 1;
            if (c + span > cols)
                span = cols - c;
            int x0 = cx[c], x1 = cx[c + span] - 1;
            if (c + span == cols)
                x1 = w;
            out->panes[k].view = views[k];
            out->panes[k].r = rect(x0, ry[r], x1 - x0, ry[r + 1] - ry[r]);
            k++;
            c += span;
        }
    }
    (void)top_cells;
    out->npanes = k;
    out->dashboard = k > 1;
}

int ui_layout_pane_at(const struct ui_layout *l, int x, int y)
{
    if (l->too_small)
        return -1;
    for (int i = 0; i < l->npanes; i++) {
        const struct canvas_rect *r = &l->panes[i].r;
        if (x >= r->x && x < r->x + r->w && y >= r->y && y < r->y + r->h)
            return i;
    }
    return -1;
}
