/* bench_tui.c: the explorer's drawing cost, headless (figures, not tests).
 *
 *   tui_frame_dashboard   ui_render of the full dashboard (every view of the
 *                         dashboard, status line) onto a canvas at 200x60
 *                         and 160x48, from a view copy of 65536 impacts
 *                         (the engine's default ring) at sigma 0.03 (a
 *                         noisy, chaotic-looking section: the dense case),
 *                         the bifurcation job finished; median over many
 *                         frames.  Target <= 5 ms at 200x60.  Also the
 *                         canvas diff + the bytes a blit would send (cells
 *                         changed per frame) when the ring advances by one
 *                         frame's worth of impacts is measured in
 *                         tests/bench/bench_tui.sh on a real terminal.
 */
#include <stdio.h>

#include "benchlib.h"
#include "engine.h"
#include "tui.h"
#include "tui_feed.h"

#define FRAMES 200

static void frame_bench(int w, int h, double sigma, const char *label, const char *note)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = sigma;
    struct engine_view ev;
    engine_view_init(&ev, 1 << 16);
    const char *err = 0;
    if (ui_feed_run(&cfg, 100000, &ev, &err)) {
        printf("  feed failed: %s\n", err);
        return;
    }
    struct ui_options uo;
    ui_options_default(&uo);
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    ui_select(u, "dashboard");
    struct canvas *c = canvas_create(w, h, CANVAS_BRAILLE);
    ui_render(u, c, w, h);
    ui_finish_jobs(u);
    ui_render(u, c, w, h);
    double t[FRAMES];
    for (int i = 0; i < FRAMES; i++) {
        ev.generation++;
        double t0 = bench_now();
        ui_render(u, c, w, h);
        t[i] = (bench_now() - t0) * 1e3;
    }
    bench_report(label, bench_median(t, FRAMES), "ms", note);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}

BENCH(tui_frame_dashboard)
{
    frame_bench(200, 60, 0.03, "dashboard 200x60 frame, sigma 0.03 (median)", "target <= 5 ms");
    frame_bench(200, 60, 0.0, "dashboard 200x60 frame, sigma 0 (median)", "target <= 5 ms");
    frame_bench(160, 48, 0.03, "dashboard 160x48 frame, sigma 0.03 (median)", 0);
}
