/* Tests of the basin view's pure pieces (include/tui_basins.h) and of the
 * basin and uncertainty views drawn headless:
 *   - the section crossings of the flights of a real orbit (parity of the
 *     crossings between walls, s = s0 at each crossing; the finder itself
 *     is tested in test_core_section.c);
 *   - the overlay colour lookup on a synthetic basin map;
 *   - the views rendered by ui_render (half blocks, progress to 100%, zoom
 *     keys, Enter sends the initial condition, ASCII mode). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "canvas.h"
#include "engine.h"
#include "flight.h"
#include "map.h"
#include "testlib.h"
#include "tui.h"
#include "tui_basins.h"
#include "tui_feed.h"
#include "tui_view.h"

TEST(tui_cross_impacts_of_a_real_orbit)
{
    /* every flight of a noisy orbit goes wall to wall: it crosses mid-gap
     * an odd number of times when the walls differ, an even number when
     * they agree; at each crossing s = s0 */
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = 0.03;
    cfg.find_attractors = 0;
    struct engine_view ev;
    engine_view_init(&ev, 4096);
    const char *err = 0;
    CHECK_INT(ui_feed_run(&cfg, 4000, &ev, &err), 0);
    int bad_parity = 0, bad_s = 0, checked = 0, stuck = 0;
    for (int i = 0; i < ev.count; i++) {
        const struct engine_impact *im = ui_ring_at(&ev, i);
        if (im->n <= 1 || (im->launch_s != 0 && im->launch_s != -1))
            continue;
        struct ui_crossing c[16];
        int n = ui_cross_impact(&ev.status.p, im, -0.5, c, 16);
        int want_odd = (int)im->launch_s != im->wall;
        if ((n % 2 == 1) != want_odd && bad_parity++ < 5)
            test_fail(__FILE__, __LINE__, "impact %llu: %d crossings from wall %g to wall %d",
                      (unsigned long long)im->n, n, im->launch_s, im->wall);
        stuck += im->stuck != 0;
        for (int k = 0; k < n; k++) {
            CHECK(c[k].tau_mod >= 0 && c[k].tau_mod < MODEL_TWO_PI);
            /* the state there lies on the section: redo the flight */
            struct flight f;
            flight_init(&f, im->alpha_eff, ev.status.p.beta, ev.status.p.gamma, im->launch_phase, im->launch_s,
                        im->launch_v);
            double t = fmod(c[k].tau_mod - im->launch_phase + 4 * MODEL_TWO_PI, MODEL_TWO_PI);
            /* t is known mod 2 pi: try the first few periods */
            int ok = 0;
            for (int m = 0; m < 8 && !ok; m++) {
                struct flight_point p;
                flight_eval(&f, t + m * MODEL_TWO_PI, &p);
                ok = fabs(f.s0 + p.ds + 0.5) < 1e-9 && fabs(p.v - c[k].v) < 1e-9;
            }
            if (!ok && bad_s++ < 5)
                test_fail(__FILE__, __LINE__, "impact %llu: crossing %d not on s = -0.5",
                          (unsigned long long)im->n, k);
        }
        checked++;
    }
    CHECK(checked > 3000);
    CHECK_INT(bad_parity, 0);
    CHECK_INT(bad_s, 0);
    (void)stuck;
    engine_view_free(&ev);
}

/* ---- overlay colours on a synthetic map --------------------------------------------- */

static int quadrant_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    (void)ctx;
    *impacts = 1;
    if (v0 < 0)
        return tau0 < 3 ? 0 : 1;
    return tau0 < 3 ? ATTR_UNRESOLVED : 2;
}

TEST(tui_basins_overlay_colour_lookup)
{
    struct basin_spec s = basin_default_spec();
    s.width = 40;
    s.height = 30;
    s.v0_lo = -2;
    s.v0_hi = 2;
    s.tau0_lo = 0;
    s.tau0_hi = 6;
    struct basin_job *j = basin_job_new(0, &s, 0, 0, quadrant_classify, 0);
    CHECK(j != 0);
    if (!j)
        return;
    int code = 99;
    CHECK_INT(ui_basin_lookup(j, -1, 1, &code), 0);
    CHECK_INT(code, BASIN_PENDING); /* nothing computed yet */
    CHECK_INT(ui_basin_marker_color(code), 231);
    CHECK_INT(basin_job_run(j, 1, 0), 0);
    static const struct { double v, t; int code; } pts[] = {
        {-1, 1, 0}, {-1, 5, 1}, {1, 1, ATTR_UNRESOLVED}, {1, 5, 2}, {-2, 0, 0}, {2, 6, 2}};
    for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        CHECK_INT(ui_basin_lookup(j, pts[k].v, pts[k].t, &code), 0);
        CHECK_INT(code, pts[k].code);
    }
    CHECK_INT(ui_basin_lookup(j, 2.01, 1, &code), -1); /* outside the grid */
    CHECK_INT(ui_basin_lookup(j, 0, -0.1, &code), -1);
    CHECK_INT(ui_basin_lookup(0, 0, 1, &code), -1);
    /* markers: distinct per attractor, and never the basin's own fill */
    CHECK_INT(ui_basin_marker_color(0), 226);
    CHECK_INT(ui_basin_marker_color(1), 231);
    for (int light = 0; light <= 1; light++) {
        struct ui_theme th;
        ui_theme_init(&th, light);
        for (int a = 0; a < 6; a++) {
            CHECK(ui_basin_marker_color(a) != ui_basin_fill_color(&th, a, -1));
            for (int b = 0; b < a; b++)
                CHECK(ui_basin_marker_color(a) != ui_basin_marker_color(b));
        }
        CHECK_INT(ui_basin_fill_color(&th, 0, -1), th.label[0]);
        CHECK_INT(ui_basin_fill_color(&th, 1, -1), th.label[1]);
        CHECK_INT(ui_basin_fill_color(&th, ATTR_UNRESOLVED, -1), th.unknown);
        CHECK_INT(ui_basin_fill_color(&th, ATTR_CHAOS, -1), th.chaotic);
        CHECK_INT(ui_basin_fill_color(&th, BASIN_PENDING, -1), CANVAS_COLOR_DEFAULT);
        CHECK(ui_basin_marker_color(ATTR_UNRESOLVED) != th.unknown);
    }
    basin_job_free(j);
}

/* ---- the views, headless ---------------------------------------------------------- */

static int screen_has(const struct canvas *c, const char *needle)
{
    char row[4 * 512 + 1];
    for (int y = 0; y < canvas_height(c); y++) {
        canvas_row_utf8(c, y, row, sizeof row);
        if (strstr(row, needle))
            return 1;
    }
    return 0;
}

static int count_glyph(const struct canvas *c, uint32_t g)
{
    int n = 0;
    for (int y = 0; y < canvas_height(c); y++)
        for (int x = 0; x < canvas_width(c); x++)
            n += canvas_cell(c, x, y)->glyph == g;
    return n;
}

TEST_THREADS(tui_basins_view_draws)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = 0.01;
    struct engine_view ev;
    engine_view_init(&ev, 1 << 14);
    const char *err = 0;
    CHECK_INT(ui_feed_run(&cfg, 3000, &ev, &err), 0);
    CHECK(ev.attr_ready);
    struct ui_options uo;
    ui_options_default(&uo);
    uo.threads = 2;
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    CHECK_INT(ui_select(u, "basins"), 0);
    CHECK_INT(ui_select(u, "6"), 0);
    struct canvas *c = canvas_create(70, 22, CANVAS_BRAILLE);
    ui_render(u, c, 70, 22);
    CHECK(ui_busy(u));
    ui_finish_jobs(u);
    ui_render(u, c, 70, 22);
    CHECK(!ui_busy(u));
    CHECK(screen_has(c, "basins of attraction"));
    CHECK(screen_has(c, "100%"));
    CHECK(count_glyph(c, 0x2580) + count_glyph(c, 0x2584) > 50);
    CHECK(screen_has(c, "A "));
    CHECK(screen_has(c, "B "));
    CHECK(screen_has(c, "-3..3"));
    CHECK(screen_has(c, "overlay (o) on"));
    /* the overlay found crossings of this epoch */
    CHECK(!screen_has(c, "epoch 0: 0"));
    /* zoom by keys: the ranges shown change, and u brings them back */
    CHECK_INT(ui_key(u, 'x'), UI_REDRAW);
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "box (Enter zooms)"));
    ui_key(u, '-');
    ui_key(u, UI_KEY_RIGHT);
    CHECK_INT(ui_key(u, UI_KEY_ENTER), UI_REDRAW);
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "zoom 1"));
    CHECK(!screen_has(c, "-3..3"));
    ui_finish_jobs(u);
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "100%"));
    ui_key(u, 'u');
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "-3..3"));
    /* the arrows move the cursor (no engine command), Enter sends the ic */
    struct ui_state *st = ui_get_state(u);
    st->ncmds = 0;
    ui_key(u, UI_KEY_UP);
    ui_key(u, UI_KEY_RIGHT);
    CHECK_INT(st->ncmds, 0);
    ui_key(u, UI_KEY_ENTER);
    CHECK_INT(st->ncmds, 1);
    if (st->ncmds == 1) {
        CHECK_INT(st->cmds[0].kind, ENGINE_SET_IC);
        CHECK_NEAR(st->cmds[0].x[0], -0.5, 0);
        CHECK(st->cmds[0].x[1] > cfg.v0 && st->cmds[0].x[2] > cfg.tau0);
        CHECK(st->cmds[0].x[1] - cfg.v0 < 0.2 && st->cmds[0].x[2] - cfg.tau0 < 0.3);
    }
    st->ncmds = 0;
    /* the mouse: a drag zooms into the box, a click starts there */
    ui_mouse(u, 10, 6, 22, 12);
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "zoom 1"));
    CHECK(!screen_has(c, "-3..3"));
    ui_key(u, 'H');
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "zoom 0"));
    st->ncmds = 0;
    ui_mouse(u, 12, 8, 12, 8);
    CHECK_INT(st->ncmds, 1);
    if (st->ncmds == 1)
        CHECK_INT(st->cmds[0].kind, ENGINE_SET_IC);
    st->ncmds = 0;
    /* o toggles the overlay */
    ui_key(u, 'o');
    ui_render(u, c, 70, 22);
    CHECK(screen_has(c, "overlay (o) off"));
    canvas_free(c);
    ui_free(u);

    /* ASCII: no byte above 127, the map drawn with the fallback glyphs */
    u = ui_create(&cfg, &uo, CANVAS_ASCII, CANVAS_DEPTH_256, &ev);
    ui_select(u, "basins");
    c = canvas_create(70, 22, CANVAS_ASCII);
    ui_render(u, c, 70, 22);
    ui_finish_jobs(u);
    ui_render(u, c, 70, 22);
    int high = 0;
    for (int y = 0; y < 22; y++)
        for (int x = 0; x < 70; x++)
            high += canvas_cell(c, x, y)->glyph > 127;
    CHECK_INT(high, 0);
    CHECK(count_glyph(c, '#') > 20 && count_glyph(c, '=') > 20);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}

/* Drawing while the job's workers write (for ThreadSanitizer: the name
 * contains "job").  A hand-made view copy with a small attractor search, a
 * small pane, frames drawn while the job runs, then a zoom (the running job
 * cancelled and joined) and the end. */
TEST_THREADS(tui_basins_view_job_draws_while_running)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    struct engine_view ev;
    engine_view_init(&ev, 16);
    ev.status.p = cfg.p;
    ev.status.s0 = -0.5;
    ev.status.v0 = 0.5;
    ev.status.tau0 = 1;
    struct attr_config ac = attr_default_config();
    ac.samples = 40;
    ac.max_impacts = 3000;
    CHECK_INT(attr_find(&ev.status.p, &ac, &ev.attrs), 0);
    ev.attr_ready = 1;
    ev.attr_generation = 1;
    struct ui_options uo;
    ui_options_default(&uo);
    uo.threads = 2;
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    ui_select(u, "basins");
    struct canvas *c = canvas_create(70, 16, CANVAS_BRAILLE);
    int frames = 0;
    ui_render(u, c, 70, 16);
    ui_key(u, 'x');
    ui_key(u, UI_KEY_ENTER); /* zoom while the first job runs */
    do {
        ui_render(u, c, 70, 16);
        frames++;
    } while (ui_busy(u) && frames < 1000000);
    CHECK(screen_has(c, "100%"));
    CHECK(screen_has(c, "zoom 1"));
    if (test_case_failures())
        canvas_export(c, stdout, CANVAS_FMT_TXT);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}
