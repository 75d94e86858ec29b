/* The saddle overlays of the impact section (the saddle's natural measure)
 * and of the basin view (the saddle's periodic orbits on the section),
 * checked against independent facts: each crossing of the saddle's
 * periodic orbits, iterated as an initial condition, comes back to itself
 * (direct iteration of the map, no Newton); the escape rate agrees with
 * the README's 20000-sample `rattle saddle` figure; and the views draw the
 * points where canvas_map_cell puts them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "map.h"
#include "canvas.h"
#include "engine.h"
#include "saddleview.h"
#include "testlib.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

static const struct model_params PAPER = {1.985, 0.1, 0.1, 0.95};

/* 1 when the trajectory from the initial condition (s = -0.5, v, tau)
 * returns to its first impact within tol after q <= qmax more impacts:
 * the point lies on a periodic orbit of at most qmax impacts. */
static int periodic_from(double v, double tau, int qmax, double tol)
{
    struct map_state ic = {tau, 0, -0.5, v}, x[16];
    struct map_step_info info;
    if (map_first_impact(&PAPER, PAPER.alpha, &ic, &x[0], &info) > MAP_STUCK)
        return 0;
    for (int q = 1; q <= qmax; q++) {
        if (map_step(&PAPER, PAPER.alpha, &x[q - 1], &x[q], &info) > MAP_STUCK)
            return 0;
        double dp = fabs(x[q].phase - x[0].phase);
        if (fabs(x[q].v - x[0].v) < tol && fmin(dp, MODEL_TWO_PI - dp) < tol)
            return 1;
    }
    return 0;
}

TEST(saddleview_orbit_crossings_are_on_periodic_orbits)
{
    struct saddleview *sv = saddleview_orbits_new(&PAPER, -0.5);
    REQUIRE(sv != NULL);
    int nx = 0;
    CHECK(saddleview_crossings(sv, &nx) == NULL); /* not run yet */
    CHECK_INT(job_run(saddleview_lifecycle(sv), 1, NULL, NULL), 0);
    const double *x = saddleview_crossings(sv, &nx);
    REQUIRE(x != NULL);
    CHECK(saddleview_orbit_count(sv) >= 5);
    CHECK(nx >= 20);
    /* each crossing, as an initial condition on the section, is on a
     * periodic orbit of at most SADDLEVIEW_ORBIT_QMAX impacts (direct
     * iteration); lattice points of the same box, as a control, are not */
    int on = 0, control = 0;
    for (int k = 0; k < nx; k++) {
        CHECK(x[2 * k + 1] >= 0 && x[2 * k + 1] < MODEL_TWO_PI);
        on += periodic_from(x[2 * k], x[2 * k + 1], SADDLEVIEW_ORBIT_QMAX, 1e-7);
    }
    for (int k = 0; k < 24; k++)
        control += periodic_from(-2.9 + 5.8 * (k % 6) / 5.0, 0.2 + 5.8 * (k / 6) / 3.0,
                                 SADDLEVIEW_ORBIT_QMAX, 1e-7);
    CHECK_MSG(on == nx, "%d of %d crossings on a periodic orbit", on, nx);
    CHECK_INT(control, 0);
    saddleview_free(sv);
}

static int screen_count(const struct canvas *c, uint32_t g)
{
    int k = 0;
    for (int y = 0; y < canvas_height(c); y++)
        for (int x = 0; x < canvas_width(c); x++)
            k += canvas_cell(c, x, y)->glyph == g;
    return k;
}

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

TEST_THREADS(tui_section_saddle_measure_under_the_orbit)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = 0.035;
    struct engine_view ev;
    engine_view_init(&ev, 1 << 14);
    const char *err = 0;
    CHECK_INT(ui_feed_run(&cfg, 5000, &ev, &err), 0);
    struct ui_state st;
    ui_state_init(&st, &cfg, 0);
    struct ui_theme th;
    ui_theme_init(&th, 0);
    const struct ui_view_def *v = ui_view_table[ui_view_find("section")];
    struct view_ctx x;
    memset(&x, 0, sizeof x);
    x.ev = &ev;
    x.st = &st;
    x.theme = &th;
    x.mode = CANVAS_BRAILLE;
    x.depth = CANVAS_DEPTH_NONE;
    x.threads = 2;
    x.state = v->create();
    struct canvas *c = canvas_create(100, 30, CANVAS_BRAILLE);
    struct canvas_rect r = {0, 0, 100, 30};
    v->update(&x, r);
    v->draw(&x, c, r);
    CHECK_INT(screen_count(c, 0x00B7), 0); /* off by default */
    CHECK(!v->busy(x.state));
    CHECK_INT(v->handle_key(&x, 'm'), UI_REDRAW);
    v->update(&x, r);
    v->finish(&x);
    v->update(&x, r);
    canvas_clear(c);
    v->draw(&x, c, r);
    CHECK(!v->busy(x.state));
    /* without colour the saddle's cells are dots beside the orbit's braille */
    CHECK(screen_count(c, 0x00B7) > 100);
    CHECK(screen_has(c, "saddle: κ="));
    /* the escape rate against rattle saddle's 20000 samples (README:
     * 0.006575 +- 0.000054); 1000 samples: about +-3% */
    char row[4 * 512 + 1];
    double kappa = (double)NAN;
    for (int y = 0; y < 30; y++) {
        canvas_row_utf8(c, y, row, sizeof row);
        const char *k = strstr(row, "κ=");
        if (k)
            kappa = strtod(k + strlen("κ="), NULL);
    }
    CHECK_NEAR(kappa, 0.006575, 0.0012);
    CHECK_INT(v->handle_key(&x, 'm'), UI_REDRAW);
    v->update(&x, r);
    canvas_clear(c);
    v->draw(&x, c, r);
    CHECK_INT(screen_count(c, 0x00B7), 0);
    v->destroy(x.state);
    canvas_free(c);
    engine_view_free(&ev);
}

TEST_THREADS(tui_basins_saddle_orbits_drawn)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    struct engine_view ev;
    engine_view_init(&ev, 1 << 12);
    const char *err = 0;
    CHECK_INT(ui_feed_run(&cfg, 2000, &ev, &err), 0);
    struct ui_options uo;
    ui_options_default(&uo);
    uo.threads = 2;
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    ui_select(u, "basins");
    struct canvas *c = canvas_create(100, 30, CANVAS_BRAILLE);
    ui_render(u, c, 100, 30);
    ui_finish_jobs(u);
    ui_render(u, c, 100, 30);
    CHECK_INT(screen_count(c, 0x00D7), 0); /* off by default */
    CHECK_INT(ui_key(u, 's'), UI_REDRAW);
    ui_render(u, c, 100, 30);
    ui_finish_jobs(u);
    ui_render(u, c, 100, 30);
    CHECK(!ui_busy(u));
    CHECK(screen_has(c, "saddle orbits (s) on"));
    CHECK(screen_count(c, 0x00D7) > 20);
    /* the same crossings computed on their own land on those cells */
    struct saddleview *sv = saddleview_orbits_new(&cfg.p, -0.5);
    job_run(saddleview_lifecycle(sv), 1, NULL, NULL);
    int nx = 0, hit = 0, inside = 0;
    const double *xs = saddleview_crossings(sv, &nx);
    /* the plot area: the basin view's axes put v0 in [-3, 3] across and
     * tau0 in [0, 2 pi] up; find it from the frame's corner glyphs */
    int ax = -1, ay = -1, aw = 0, ah = 0;
    for (int y = 0; y < 30 && ax < 0; y++)
        for (int xx = 0; xx < 100; xx++)
            if (canvas_cell(c, xx, y)->glyph == 0x2514) { /* └ */
                ax = xx + 1;
                ah = y - 1;
                break;
            }
    REQUIRE(ax > 0);
    for (int xx = ax; xx < 100 && canvas_cell(c, xx, ah + 1)->glyph != ' '; xx++)
        aw = xx - ax + 1;
    ay = 1; /* below the header row */
    ah = ah - ay + 1;
    struct canvas_map mm = {{ax, ay, aw, ah}, -3, 3, 0, MODEL_TWO_PI};
    for (int k = 0; xs && k < nx; k++) {
        int cx, cy;
        if (!canvas_map_cell(&mm, xs[2 * k], xs[2 * k + 1], &cx, &cy))
            continue;
        inside++;
        /* a cell next to it at most (the frame rounds to half-block pixels) */
        int near = 0;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                const struct canvas_cell *k2 = canvas_cell(c, cx + dx, cy + dy);
                near |= k2 && k2->glyph == 0x00D7;
            }
        hit += near;
    }
    CHECK(inside > 20);
    CHECK_MSG(hit == inside, "%d of %d crossings drawn", hit, inside);
    saddleview_free(sv);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}
