/* zoom.c: the zoom box and zoom stack of the zoom views (basins,
 * bifurcation); contract in include/tui_view.h. */
#include <math.h>

#include "tui_view.h"

void ui_box_clamp(struct ui_box *e, const struct ui_box *v)
{
    double w = e->x1 - e->x0, h = e->y1 - e->y0;
    if (!(w > 0))
        w = (v->x1 - v->x0) / UI_BOX_START_FRACTION;
    if (!(h > 0))
        h = (v->y1 - v->y0) / UI_BOX_START_FRACTION;
    if (w > v->x1 - v->x0)
        w = v->x1 - v->x0;
    if (h > v->y1 - v->y0)
        h = v->y1 - v->y0;
    if (!(e->x0 >= v->x0))
        e->x0 = v->x0;
    if (e->x0 + w > v->x1)
        e->x0 = v->x1 - w;
    if (!(e->y0 >= v->y0))
        e->y0 = v->y0;
    if (e->y0 + h > v->y1)
        e->y0 = v->y1 - h;
    e->x1 = e->x0 + w;
    e->y1 = e->y0 + h;
}

struct ui_box ui_box_start(const struct ui_box *view, double x, double y)
{
    double w = (view->x1 - view->x0) / UI_BOX_START_FRACTION;
    double h = (view->y1 - view->y0) / UI_BOX_START_FRACTION;
    if (!(x >= view->x0 && x <= view->x1))
        x = 0.5 * (view->x0 + view->x1);
    if (!(y >= view->y0 && y <= view->y1))
        y = 0.5 * (view->y0 + view->y1);
    struct ui_box b = {x - w, x + w, y - h, y + h};
    ui_box_clamp(&b, view);
    return b;
}

int ui_box_key(struct ui_box *e, const struct ui_box *view, int pw, int ph, int key)
{
    double dx = (view->x1 - view->x0) / UI_BOX_MOVE_FRACTION;
    double dy = (view->y1 - view->y0) / UI_BOX_MOVE_FRACTION;
    double w = e->x1 - e->x0, h = e->y1 - e->y0;
    double minw = UI_BOX_MIN_PIXELS * (view->x1 - view->x0) / (pw > 0 ? pw : 1);
    double minh = UI_BOX_MIN_PIXELS * (view->y1 - view->y0) / (ph > 0 ? ph : 1);
    double cx = 0.5 * (e->x0 + e->x1), cy = 0.5 * (e->y0 + e->y1);
    switch (key) {
    case UI_KEY_LEFT: e->x0 -= dx; e->x1 -= dx; break;
    case UI_KEY_RIGHT: e->x0 += dx; e->x1 += dx; break;
    case UI_KEY_UP: e->y0 += dy; e->y1 += dy; break;
    case UI_KEY_DOWN: e->y0 -= dy; e->y1 -= dy; break;
    case '+':
    case '=':
        w *= 1 + 2 * UI_BOX_RESIZE;
        h *= 1 + 2 * UI_BOX_RESIZE;
        *e = (struct ui_box){cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2};
        break;
    case '-':
        w = fmax(w * (1 - 2 * UI_BOX_RESIZE), minw);
        h = fmax(h * (1 - 2 * UI_BOX_RESIZE), minh);
        *e = (struct ui_box){cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2};
        break;
    default:
        return 0;
    }
    ui_box_clamp(e, view);
    return 1;
}

struct ui_box ui_box_from_pixels(const struct ui_box *view, int pw, int ph, int pxa, int pya,
                                 int pxb, int pyb)
{
    if (pw < 1)
        pw = 1;
    if (ph < 1)
        ph = 1;
    int x0 = pxa < pxb ? pxa : pxb, x1 = pxa < pxb ? pxb : pxa;
    int y0 = pya < pyb ? pya : pyb, y1 = pya < pyb ? pyb : pya;
    x0 = x0 < 0 ? 0 : x0 >= pw ? pw - 1 : x0;
    x1 = x1 < 0 ? 0 : x1 >= pw ? pw - 1 : x1;
    y0 = y0 < 0 ? 0 : y0 >= ph ? ph - 1 : y0;
    y1 = y1 < 0 ? 0 : y1 >= ph ? ph - 1 : y1;
    double dx = (view->x1 - view->x0) / pw, dy = (view->y1 - view->y0) / ph;
    struct ui_box b;
    b.x0 = view->x0 + x0 * dx;
    b.x1 = x1 + 1 == pw ? view->x1 : view->x0 + (x1 + 1) * dx;
    /* pixel row 0 is the top: the highest y */
    b.y1 = view->y1 - y0 * dy;
    b.y0 = y1 + 1 == ph ? view->y0 : view->y1 - (y1 + 1) * dy;
    return b;
}

/* ---- the zoom stack ------------------------------------------------------- */

void ui_zoom_init(struct ui_zoom *z, struct ui_box home)
{
    z->stack[0] = home;
    z->depth = 0;
    z->editing = 0;
    z->edit = home;
}

const struct ui_box *ui_zoom_view(const struct ui_zoom *z) { return &z->stack[z->depth]; }

enum ui_zoom_event ui_zoom_push(struct ui_zoom *z, struct ui_box b)
{
    z->editing = 0;
    if (!(b.x1 - b.x0 > UI_ZOOM_MIN_SPAN) || !(b.y1 - b.y0 > UI_ZOOM_MIN_SPAN))
        return UI_ZOOM_NONE;
    if (z->depth + 1 >= UI_ZOOM_DEPTH)
        return UI_ZOOM_FULL;
    z->stack[++z->depth] = b;
    return UI_ZOOM_PUSHED;
}

enum ui_result ui_zoom_key(struct ui_zoom *z, int key, double cx, double cy, int pw, int ph,
                           enum ui_zoom_event *event)
{
    const struct ui_box *v = ui_zoom_view(z);
    *event = UI_ZOOM_NONE;
    if (z->editing) {
        if (ui_box_key(&z->edit, v, pw, ph, key))
            return UI_REDRAW;
        switch (key) {
        case UI_KEY_ENTER:
        case '\r':
            *event = ui_zoom_push(z, z->edit);
            return UI_REDRAW;
        case UI_KEY_ESC:
            z->editing = 0;
            return UI_REDRAW;
        case 'q':
            return UI_PASS;
        default:
            return UI_HANDLED; /* modal while editing */
        }
    }
    switch (key) {
    case 'x':
        z->edit = ui_box_start(v, cx, cy);
        z->editing = 1;
        return UI_REDRAW;
    case 'u':
        if (z->depth > 0) {
            z->depth--;
            *event = UI_ZOOM_BACK;
        }
        return UI_REDRAW;
    case 'H':
        if (z->depth > 0) {
            z->depth = 0;
            *event = UI_ZOOM_BACK;
        }
        return UI_REDRAW;
    default:
        return UI_PASS;
    }
}

void ui_zoom_draw_box(const struct view_ctx *ctx, struct canvas *c, const struct canvas_map *m,
                      const struct ui_box *b, int attr)
{
    int xa, ya, xb, yb;
    double x0 = fmax(b->x0, fmin(m->x0, m->x1)), x1 = fmin(b->x1, fmax(m->x0, m->x1));
    double y0 = fmax(b->y0, m->y0), y1 = fmin(b->y1, m->y1);
    /* the cells holding the box's corners (just inside its far edges, so a
     * box reaching the map's edge still has one) */
    double ex = (m->x1 - m->x0) * UI_BOX_EDGE_INSET, ey = (m->y1 - m->y0) * UI_BOX_EDGE_INSET;
    if (!canvas_map_cell(m, x0, y1 - ey, &xa, &ya) || !canvas_map_cell(m, x1 - ex, y0, &xb, &yb))
        return;
    int bra = ctx->mode == CANVAS_BRAILLE;
    int col = ctx->theme->focus;
    for (int x = xa; x <= xb; x++) {
        canvas_set_cell(c, x, ya, bra ? 0x2500 : '-', col, CANVAS_COLOR_DEFAULT, attr);
        canvas_set_cell(c, x, yb, bra ? 0x2500 : '-', col, CANVAS_COLOR_DEFAULT, attr);
    }
    for (int y = ya; y <= yb; y++) {
        canvas_set_cell(c, xa, y, bra ? 0x2502 : '|', col, CANVAS_COLOR_DEFAULT, attr);
        canvas_set_cell(c, xb, y, bra ? 0x2502 : '|', col, CANVAS_COLOR_DEFAULT, attr);
    }
}
