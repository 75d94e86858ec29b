/* Tests of the zoom box and zoom stack of the zoom views (src/tui/zoom.c,
 * include/tui_view.h), against the arithmetic done by hand: a view of
 * [-3, 3] x [0, 6], boxes of a quarter of it each side, steps of 1/20,
 * resizes of 10% per side, pixels of 0.1 x 0.15. */
#include <math.h>

#include "testlib.h"
#include "tui.h"
#include "tui_view.h"

/* ---- zoom box ------------------------------------------------------------------- */

TEST(tui_zoom_box_arithmetic)
{
    const struct ui_box view = {-3, 3, 0, 6};
    struct ui_box b = ui_box_start(&view, 0.5, 3);
    CHECK_NEAR(b.x0, -1, 1e-12);
    CHECK_NEAR(b.x1, 2, 1e-12);
    CHECK_NEAR(b.y0, 1.5, 1e-12);
    CHECK_NEAR(b.y1, 4.5, 1e-12);
    /* centred on a point near the corner: moved inside, size kept */
    b = ui_box_start(&view, 2.9, 5.9);
    CHECK_NEAR(b.x1, 3, 1e-12);
    CHECK_NEAR(b.x1 - b.x0, 3, 1e-12);
    CHECK_NEAR(b.y1, 6, 1e-12);
    CHECK_NEAR(b.y1 - b.y0, 3, 1e-12);
    /* outside the view: its centre */
    b = ui_box_start(&view, 10, -1);
    CHECK_NEAR(0.5 * (b.x0 + b.x1), 0, 1e-12);
    CHECK_NEAR(0.5 * (b.y0 + b.y1), 3, 1e-12);
    /* arrows: 1/20 of the view; up = larger tau0 */
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_RIGHT), 1);
    CHECK_NEAR(b.x0, -1.5 + 0.3, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_UP), 1);
    CHECK_NEAR(b.y0, 1.5 + 0.3, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_DOWN), 1);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_LEFT), 1);
    CHECK_NEAR(b.x0, -1.5, 1e-12);
    CHECK_NEAR(b.y0, 1.5, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, 'q'), 0);
    /* - shrinks by 10% per side about the centre, + grows back */
    CHECK_INT(ui_box_key(&b, &view, 100, 80, '-'), 1);
    CHECK_NEAR(b.x1 - b.x0, 3 * 0.8, 1e-12);
    CHECK_NEAR(0.5 * (b.x0 + b.x1), 0, 1e-12);
    CHECK_NEAR(0.5 * (b.y0 + b.y1), 3, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, '+'), 1);
    CHECK_NEAR(b.x1 - b.x0, 3 * 0.8 * 1.2, 1e-12);
    /* never below 2 pixels, never larger than the view, always inside */
    for (int i = 0; i < 200; i++)
        ui_box_key(&b, &view, 100, 80, '-');
    CHECK_NEAR(b.x1 - b.x0, 2 * 6.0 / 100, 1e-12);
    CHECK_NEAR(b.y1 - b.y0, 2 * 6.0 / 80, 1e-12);
    for (int i = 0; i < 200; i++) {
        ui_box_key(&b, &view, 100, 80, '+');
        ui_box_key(&b, &view, 100, 80, i % 2 ? UI_KEY_RIGHT : UI_KEY_UP);
        CHECK(b.x0 >= view.x0 - 1e-12 && b.x1 <= view.x1 + 1e-12);
        CHECK(b.y0 >= view.y0 - 1e-12 && b.y1 <= view.y1 + 1e-12);
    }
    CHECK_NEAR(b.x1 - b.x0, 6, 1e-12);
    CHECK_NEAR(b.y1 - b.y0, 6, 1e-12);
    /* pixels -> box: pixel row 0 is the top (the highest tau0) */
    struct ui_box p = ui_box_from_pixels(&view, 60, 40, 0, 0, 59, 39);
    CHECK(p.x0 == view.x0 && p.x1 == view.x1 && p.y0 == view.y0 && p.y1 == view.y1);
    p = ui_box_from_pixels(&view, 60, 40, 0, 0, 0, 0);
    CHECK_NEAR(p.x0, -3, 1e-12);
    CHECK_NEAR(p.x1, -2.9, 1e-12);
    CHECK_NEAR(p.y1, 6, 1e-12);
    CHECK_NEAR(p.y0, 6 - 0.15, 1e-12);
    p = ui_box_from_pixels(&view, 60, 40, 40, 30, 10, 20); /* any corner order */
    CHECK_NEAR(p.x0, -3 + 10 * 0.1, 1e-12);
    CHECK_NEAR(p.x1, -3 + 41 * 0.1, 1e-12);
    CHECK_NEAR(p.y1, 6 - 20 * 0.15, 1e-12);
    CHECK_NEAR(p.y0, 6 - 31 * 0.15, 1e-12);
    p = ui_box_from_pixels(&view, 60, 40, -5, -5, 500, 500); /* clipped */
    CHECK(p.x0 == view.x0 && p.x1 == view.x1 && p.y0 == view.y0 && p.y1 == view.y1);
}

TEST(tui_zoom_stack_keys)
{
    struct ui_zoom z;
    const struct ui_box home = {-3, 3, 0, 6};
    ui_zoom_init(&z, home);
    enum ui_zoom_event e;
    CHECK_INT(ui_zoom_key(&z, 'u', 0, 3, 100, 80, &e), UI_REDRAW);
    CHECK_INT(e, UI_ZOOM_NONE);                  /* nothing to go back to */
    CHECK_INT(ui_zoom_key(&z, 'k', 0, 3, 100, 80, &e), UI_PASS);
    CHECK_INT(ui_zoom_key(&z, 'x', 0.5, 3, 100, 80, &e), UI_REDRAW);
    CHECK(z.editing);
    CHECK_NEAR(z.edit.x0, -1, 1e-12);            /* centred on (0.5, 3), half the view */
    CHECK_NEAR(z.edit.y1, 4.5, 1e-12);
    /* modal while editing: other keys swallowed, q passes, arrows move */
    CHECK_INT(ui_zoom_key(&z, 'o', 0, 0, 100, 80, &e), UI_HANDLED);
    CHECK_INT(ui_zoom_key(&z, 'q', 0, 0, 100, 80, &e), UI_PASS);
    CHECK_INT(ui_zoom_key(&z, UI_KEY_RIGHT, 0, 0, 100, 80, &e), UI_REDRAW);
    CHECK_NEAR(z.edit.x0, -0.7, 1e-12);
    CHECK_INT(ui_zoom_key(&z, UI_KEY_ENTER, 0, 0, 100, 80, &e), UI_REDRAW);
    CHECK_INT(e, UI_ZOOM_PUSHED);
    CHECK(!z.editing);
    CHECK_INT(z.depth, 1);
    CHECK_NEAR(ui_zoom_view(&z)->x0, -0.7, 1e-12);
    CHECK_NEAR(ui_zoom_view(&z)->x1, 2.3, 1e-12);
    /* Esc leaves the view as it was */
    ui_zoom_key(&z, 'x', 0, 3, 100, 80, &e);
    CHECK_INT(ui_zoom_key(&z, UI_KEY_ESC, 0, 0, 100, 80, &e), UI_REDRAW);
    CHECK_INT(e, UI_ZOOM_NONE);
    CHECK_INT(z.depth, 1);
    /* a box thinner than UI_ZOOM_MIN_SPAN is refused */
    CHECK_INT(ui_zoom_push(&z, (struct ui_box){0, 1e-13, 0, 1}), UI_ZOOM_NONE);
    CHECK_INT(z.depth, 1);
    /* the stack holds UI_ZOOM_DEPTH views (depth 0 .. UI_ZOOM_DEPTH - 1), then
     * refuses: from depth 1, UI_ZOOM_DEPTH - 2 pushes fit, the other 5 not */
    int full = 0;
    for (int k = 0; k < UI_ZOOM_DEPTH + 3; k++)
        full += ui_zoom_push(&z, (struct ui_box){0, 1, 0, 1}) == UI_ZOOM_FULL;
    CHECK_INT(z.depth, UI_ZOOM_DEPTH - 1);
    CHECK_INT(full, 5);
    CHECK_INT(ui_zoom_key(&z, 'u', 0, 0, 100, 80, &e), UI_REDRAW);
    CHECK_INT(e, UI_ZOOM_BACK);
    CHECK_INT(z.depth, UI_ZOOM_DEPTH - 2);
    CHECK_INT(ui_zoom_key(&z, 'H', 0, 0, 100, 80, &e), UI_REDRAW);
    CHECK_INT(e, UI_ZOOM_BACK);
    CHECK_INT(z.depth, 0);
    CHECK(ui_zoom_view(&z)->x0 == home.x0 && ui_zoom_view(&z)->y1 == home.y1);
}
