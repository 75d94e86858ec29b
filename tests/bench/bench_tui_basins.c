/* bench_tui_basins.c: the basin view of the explorer (figures, not tests).
 *
 *   tui_basins_first_picture  from the view's first frame (what pressing 6
 *                         does: the job starts at the first draw) to the
 *                         first coarse picture (every pixel of the map
 *                         drawn, from the stride-16 lattice) and to the
 *                         full-resolution picture, maximised at 160x48 and
 *                         100x30, frames every 10 ms as in the live loop's
 *                         eager mode; attractors known (the engine finds them
 *                         at startup).  Target: first coarse picture <= 0.5 s.
 *   tui_basins_frame      ui_render of the finished basin view at 160x48 with
 *                         the overlay of a noisy orbit (sigma 0.02, 65536
 *                         impacts in the ring; the newest 2048 scanned per
 *                         frame), median.
 *   tui_basins_crossings  the section-crossing finder on the flights of that
 *                         orbit: time per flight and crossings per flight.
 *   tui_uncertainty_view  the uncertainty view at 100x30 to the exponent with
 *                         its bootstrap error.
 */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "benchlib.h"
#include "canvas.h"
#include "engine.h"
#include "tui.h"
#include "tui_basins.h"
#include "tui_feed.h"
#include "tui_view.h"

#define MAX_FRAMES 20000

static int block_cells(const struct canvas *c)
{
    int n = 0;
    for (int y = 0; y < canvas_height(c); y++)
        for (int x = 0; x < canvas_width(c); x++) {
            uint32_t g = canvas_cell(c, x, y)->glyph;
            n += g == 0x2580 || g == 0x2584 || g == 0x2588;
        }
    return n;
}

static int feed(struct engine_config *cfg, struct engine_view *ev, double sigma, uint64_t n)
{
    engine_default_config(cfg);
    cfg->sigma = sigma;
    engine_view_init(ev, 1 << 16);
    const char *err = 0;
    if (ui_feed_run(cfg, n, ev, &err)) {
        printf("  feed failed: %s\n", err ? err : "?");
        engine_view_free(ev);
        return -1;
    }
    return 0;
}

static void first_picture(int w, int h)
{
    struct engine_config cfg;
    struct engine_view ev;
    if (feed(&cfg, &ev, 0, 20000))
        return;
    struct ui_options uo;
    ui_options_default(&uo);
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    ui_select(u, "basins");
    struct canvas *c = canvas_create(w, h, CANVAS_BRAILLE);
    static double t[MAX_FRAMES];
    static int cnt[MAX_FRAMES];
    int n = 0;
    double t0 = bench_now();
    do {
        ui_render(u, c, w, h);
        t[n] = bench_now() - t0;
        cnt[n] = block_cells(c);
        n++;
        struct timespec ts = {0, 10 * 1000 * 1000};
        nanosleep(&ts, 0);
    } while (ui_busy(u) && n < MAX_FRAMES);
    double full = t[n - 1];
    int final = cnt[n - 1];
    double coarse = full;
    for (int i = 0; i < n; i++)
        if (cnt[i] >= final) {
            coarse = t[i];
            break;
        }
    char label[96], note[96];
    snprintf(label, sizeof label, "basins %dx%d: first coarse picture", w, h);
    bench_report(label, coarse, "s", "target <= 0.5 s");
    snprintf(label, sizeof label, "basins %dx%d: full picture", w, h);
    snprintf(note, sizeof note, "%d frames drawn meanwhile", n);
    bench_report(label, full, "s", note);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}

BENCH(tui_basins_first_picture)
{
    first_picture(160, 48);
    first_picture(100, 30);
}

BENCH(tui_basins_frame)
{
    struct engine_config cfg;
    struct engine_view ev;
    if (feed(&cfg, &ev, 0.02, 100000))
        return;
    struct ui_options uo;
    ui_options_default(&uo);
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    ui_select(u, "basins");
    struct canvas *c = canvas_create(160, 48, CANVAS_BRAILLE);
    ui_render(u, c, 160, 48);
    ui_finish_jobs(u);
    enum { FRAMES = 100 };
    double t[FRAMES];
    for (int i = 0; i < FRAMES; i++) {
        double a = bench_now();
        ui_render(u, c, 160, 48);
        t[i] = (bench_now() - a) * 1e3;
    }
    bench_report("basins 160x48 frame, overlay at sigma 0.02 (median)", bench_median(t, FRAMES),
                 "ms", "finished map, no new impacts");
    /* a frame that scans BS_NEW_PER_FRAME new impacts for crossings: shift
     * the impact numbers so that they all look new */
    for (int i = 0; i < FRAMES; i++) {
        for (int k = 0; k < ev.count; k++)
            ev.ring[k].n += (uint64_t)ev.count;
        double a = bench_now();
        ui_render(u, c, 160, 48);
        t[i] = (bench_now() - a) * 1e3;
    }
    bench_report("basins 160x48 frame with 2048 new impacts (median)", bench_median(t, FRAMES),
                 "ms", "crossings found in the frame");
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}

BENCH(tui_basins_crossings)
{
    struct engine_config cfg;
    struct engine_view ev;
    if (feed(&cfg, &ev, 0.02, 100000))
        return;
    struct ui_crossing out[16];
    long long crossings = 0;
    double a = bench_now();
    for (int k = 0; k < ev.count; k++)
        crossings += ui_cross_impact(&ev.status.p, ui_ring_at(&ev, k), -0.5, out, 16);
    double dt = bench_now() - a;
    char note[96];
    snprintf(note, sizeof note, "%.2f crossings per flight, %d flights", (double)crossings / ev.count,
             ev.count);
    bench_report("section crossings per flight (sigma 0.02)", dt / ev.count * 1e6, "us", note);
    engine_view_free(&ev);
}

BENCH(tui_uncertainty_view)
{
    struct engine_config cfg;
    struct engine_view ev;
    if (feed(&cfg, &ev, 0, 2000))
        return;
    struct ui_options uo;
    ui_options_default(&uo);
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    ui_select(u, "uncertainty");
    struct canvas *c = canvas_create(100, 30, CANVAS_BRAILLE);
    double a = bench_now();
    int n = 0;
    do {
        ui_render(u, c, 100, 30);
        n++;
        struct timespec ts = {0, 10 * 1000 * 1000};
        nanosleep(&ts, 0);
    } while (ui_busy(u));
    char note[64];
    snprintf(note, sizeof note, "600 samples x 25 classifications, %d frames", n);
    bench_report("uncertainty view 100x30: exponent shown", bench_now() - a, "s", note);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}
