/* Tests of the view contract (include/tui_view.h) on every view of the
 * table, driven directly through its update and draw:
 *   - a view that runs background work (busy / finish) has an update, where
 *     the work starts (draw only draws);
 *   - draw is a pure function of the state update left: drawing twice gives
 *     the same cells, and once the jobs are finished, another update
 *     changes nothing either (the picture is settled);
 *   - update alone starts the work: after update and finish (no draw), the
 *     next picture is the finished one, the same as ui_render's. */
#include <stdlib.h>
#include <string.h>

#include "canvas.h"
#include "engine.h"
#include "testlib.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

#include "../../src/tui/views/uncertainty_test_hook.h"

enum { W = 100, H = 30 };

/* 1 when every cell of a and b (same size) agrees. */
static int same_cells(const struct canvas *a, const struct canvas *b)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const struct canvas_cell *p = canvas_cell(a, x, y), *q = canvas_cell(b, x, y);
            if (p->glyph != q->glyph || p->fg != q->fg || p->bg != q->bg || p->attr != q->attr)
                return 0;
        }
    return 1;
}

static void draw_into(const struct ui_view_def *v, struct view_ctx *x, struct canvas *c)
{
    canvas_clear(c);
    x->note[0] = '\0';
    v->draw(x, c, (struct canvas_rect){0, 0, W, H});
}

TEST_THREADS(tui_views_update_apart_from_draw)
{
    /* the uncertainty view with 60 samples instead of 600 (the contract
     * checked here does not depend on the count) */
    ui_uncertainty_test_samples(60);
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = 0.02;
    struct engine_view ev;
    engine_view_init(&ev, 1 << 14);
    const char *err = 0;
    CHECK_INT(ui_feed_run(&cfg, 3000, &ev, &err), 0);
    struct ui_state st;
    ui_state_init(&st, &cfg, 0);
    struct ui_theme th;
    ui_theme_init(&th, 0);
    struct canvas *a = canvas_create(W, H, CANVAS_BRAILLE), *b = canvas_create(W, H, CANVAS_BRAILLE);
    const struct canvas_rect r = {0, 0, W, H};
    for (int i = 0; i < ui_view_count; i++) {
        const struct ui_view_def *v = ui_view_table[i];
        if (v->busy || v->finish)
            CHECK_MSG(v->update != NULL, "view %s runs jobs but has no update", v->name);
        struct view_ctx x;
        memset(&x, 0, sizeof x);
        x.ev = &ev;
        x.st = &st;
        x.theme = &th;
        x.mode = CANVAS_BRAILLE;
        x.depth = CANVAS_DEPTH_256;
        x.threads = 2;
        x.focused = 1;
        x.state = v->create ? v->create() : NULL;
        if (v->update)
            v->update(&x, r);
        /* under a sanitizer the views' jobs are not run to the end (their
         * numerics are the job tests'): the draws are checked while they run;
         * nor are the onset view's (about 12 CPU-s): test_tui_onset.c runs
         * them to the end and checks that view settled */
        int finish = v->finish && !TEST_SANITIZED && strcmp(v->name, "onset") != 0;
        if (finish) {
            v->finish(&x);
            if (v->update)
                v->update(&x, r);
        }
        draw_into(v, &x, a);
        char note[sizeof x.note];
        memcpy(note, x.note, sizeof note);
        draw_into(v, &x, b);
        CHECK_MSG(same_cells(a, b), "view %s: a second draw differs", v->name);
        CHECK_MSG(!strcmp(note, x.note), "view %s: note '%s' then '%s'", v->name, note, x.note);
        if (finish || !v->finish) {
            if (v->update)
                v->update(&x, r);
            draw_into(v, &x, b);
            CHECK_MSG(same_cells(a, b), "view %s: not settled after its jobs finished", v->name);
            if (v->busy)
                CHECK_MSG(!v->busy(x.state), "view %s still busy after finish and a frame",
                          v->name);
        }
        if (v->destroy)
            v->destroy(x.state);
    }
    canvas_free(a);
    canvas_free(b);
    engine_view_free(&ev);
    ui_uncertainty_test_samples(0);
}
