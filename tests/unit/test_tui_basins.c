/* Tests of the basin view's pure pieces (include/tui_basins.h) and of the
 * basin and uncertainty views drawn headless:
 *   - the section-crossing finder against a dense brute-force sampler on
 *     random flights (every crossing found, none spurious), on built
 *     near-tangencies, and on the flights of a real orbit (parity of the
 *     crossings between walls, s = s0 at each crossing);
 *   - the zoom box arithmetic;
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
#include "testlib.h"
#include "tui.h"
#include "tui_basins.h"
#include "tui_feed.h"
#include "tui_view.h"

/* ---- a small deterministic generator ---------------------------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(double lo, double hi)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return lo + (hi - lo) * (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double g_of(const struct flight *f, double t, double s_sec)
{
    struct flight_point p;
    flight_eval(f, t, &p);
    return f->s0 + p.ds - s_sec;
}

/* Brute force: sign changes of g on a uniform grid of n steps over (0, T);
 * brackets of the changes into lo/hi (at most cap).  The sign at t = 0 is
 * taken just after 0, as the finder does. */
static int brute(const struct flight *f, double T, double s_sec, int n, double *lo, double *hi,
                 int cap)
{
    int k = 0;
    double t0 = 0, g0 = g_of(f, 0, s_sec);
    if (g0 == 0)
        g0 = f->v0 != 0 ? f->v0 : 1;
    for (int i = 1; i <= n; i++) {
        double t = T * i / n;
        double g = g_of(f, t, s_sec);
        if ((g > 0) != (g0 > 0)) {
            if (k < cap) {
                lo[k] = t0;
                hi[k] = t;
            }
            k++;
        }
        if (g != 0)
            g0 = g;
        t0 = t;
    }
    return k;
}

TEST(tui_cross_finder_against_brute_force)
{
    enum { FLIGHTS = 3000, CAP = 64 };
    int bad_count = 0, bad_place = 0, bad_value = 0, total = 0;
    for (int k = 0; k < FLIGHTS; k++) {
        struct flight f;
        double beta = k % 3 ? 0.1 : urand(0.02, 1.0);
        flight_init(&f, urand(1.5, 2.5), beta, urand(0, 0.3), urand(0, MODEL_TWO_PI),
                    urand(-1, 0), urand(-3, 3));
        double T = urand(0.001, 12);
        double s_sec = k % 5 ? -0.5 : urand(-0.95, -0.05);
        double t[CAP], lo[CAP], hi[CAP];
        int n = ui_cross_flight(&f, T, s_sec, t, CAP);
        int nb = brute(&f, T, s_sec, 40000, lo, hi, CAP);
        total += n;
        if (n != nb) {
            if (bad_count++ < 5)
                test_fail(__FILE__, __LINE__, "flight %d: %d crossings found, brute force %d", k, n,
                          nb);
            continue;
        }
        for (int i = 0; i < n && i < CAP; i++) {
            if (!(t[i] >= lo[i] && t[i] <= hi[i]) || !(t[i] > 0 && t[i] < T)) {
                if (bad_place++ < 5)
                    test_fail(__FILE__, __LINE__, "flight %d: crossing %d at %.17g not in [%g, %g]",
                              k, i, t[i], lo[i], hi[i]);
            }
            if (!(fabs(g_of(&f, t[i], s_sec)) < 1e-12) && bad_value++ < 5)
                test_fail(__FILE__, __LINE__, "flight %d: |s - s0| = %g at a crossing", k,
                          fabs(g_of(&f, t[i], s_sec)));
        }
    }
    CHECK(total > FLIGHTS / 2); /* the sample does cross the section */
    CHECK_INT(bad_count, 0);
    CHECK_INT(bad_place, 0);
    CHECK_INT(bad_value, 0);
}

/* A local maximum of s (v changes sign from + to -) inside (0, T): bisection
 * on v.  Returns -1 if none is found on the sampling grid. */
static double find_max(const struct flight *f, double T)
{
    struct flight_point p;
    double a = 0;
    flight_eval(f, 0, &p);
    double va = p.v;
    for (int i = 1; i <= 2000; i++) {
        double b = T * i / 2000;
        flight_eval(f, b, &p);
        if (va > 0 && p.v <= 0) {
            for (int it = 0; it < 200; it++) {
                double c = 0.5 * (a + b);
                flight_eval(f, c, &p);
                if (p.v > 0)
                    a = c;
                else
                    b = c;
            }
            return 0.5 * (a + b);
        }
        a = b;
        va = p.v;
    }
    return -1;
}

TEST(tui_cross_finder_near_tangencies)
{
    int tried = 0, bad = 0;
    for (int k = 0; k < 400 && tried < 100; k++) {
        struct flight f;
        flight_init(&f, urand(1.5, 2.5), 0.1, 0.1, urand(0, MODEL_TWO_PI), urand(-1, 0),
                    urand(-3, 3));
        double T = urand(2, 10);
        double tm = find_max(&f, T);
        if (tm < 0.01 || tm > T - 0.01)
            continue;
        struct flight_point p;
        flight_eval(&f, tm, &p);
        double smax = f.s0 + p.ds, curv = fabs(p.acc);
        if (curv < 1e-3)
            continue;
        tried++;
        static const double deltas[] = {1e-4, 1e-7, 1e-9};
        for (size_t d = 0; d < sizeof deltas / sizeof deltas[0]; d++) {
            double t[64];
            /* just below the maximum: two crossings near tm; above: none */
            for (int side = -1; side <= 1; side += 2) {
                double s_sec = smax + side * deltas[d];
                int n = ui_cross_flight(&f, T, s_sec, t, 64);
                /* the two roots are ~sqrt(2 delta / |s''|) from the maximum */
                double win = 3 * sqrt(2 * deltas[d] / curv) + 1e-6;
                if (tm - win <= 0 || tm + win >= T)
                    continue; /* a root would fall outside the flight */
                int near = 0;
                for (int i = 0; i < n && i < 64; i++)
                    if (fabs(t[i] - tm) < win)
                        near++;
                int want = side < 0 ? 2 : 0;
                if (near != want && bad++ < 5)
                    test_fail(__FILE__, __LINE__,
                              "tangency %d, delta %c%g: %d crossings near the maximum %.6g "
                              "(T %.6g, s'' %.3g), want %d",
                              k, side < 0 ? '-' : '+', deltas[d], near, tm, T, curv, want);
            }
        }
    }
    CHECK(tried >= 50);
    CHECK_INT(bad, 0);
}

TEST(tui_cross_finder_start_on_the_section)
{
    /* a flight launched on the section itself: t = 0 is not a crossing */
    struct flight f;
    flight_init(&f, 1.985, 0.1, 0.1, 1.0, -0.5, 0.5);
    double t[8];
    int n = ui_cross_flight(&f, 0.3, -0.5, t, 8);
    CHECK_INT(n, 0);
    flight_init(&f, 1.985, 0.1, 0.1, 1.0, -0.5, -0.5);
    n = ui_cross_flight(&f, 0.3, -0.5, t, 8);
    CHECK_INT(n, 0);
    CHECK_INT(ui_cross_flight(&f, 0, -0.5, t, 8), 0);
    CHECK_INT(ui_cross_flight(&f, NAN, -0.5, t, 8), 0);
}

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

/* ---- zoom box ------------------------------------------------------------------- */

TEST(tui_basins_box_arithmetic)
{
    const struct ui_box view = {-3, 3, 0, 6};
    struct ui_box b = ui_box_start(&view, 0.5, 3);
    CHECK_NEAR(b.v0, -1, 1e-12);
    CHECK_NEAR(b.v1, 2, 1e-12);
    CHECK_NEAR(b.t0, 1.5, 1e-12);
    CHECK_NEAR(b.t1, 4.5, 1e-12);
    /* centred on a point near the corner: moved inside, size kept */
    b = ui_box_start(&view, 2.9, 5.9);
    CHECK_NEAR(b.v1, 3, 1e-12);
    CHECK_NEAR(b.v1 - b.v0, 3, 1e-12);
    CHECK_NEAR(b.t1, 6, 1e-12);
    CHECK_NEAR(b.t1 - b.t0, 3, 1e-12);
    /* outside the view: its centre */
    b = ui_box_start(&view, 10, -1);
    CHECK_NEAR(0.5 * (b.v0 + b.v1), 0, 1e-12);
    CHECK_NEAR(0.5 * (b.t0 + b.t1), 3, 1e-12);
    /* arrows: 1/20 of the view; up = larger tau0 */
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_RIGHT), 1);
    CHECK_NEAR(b.v0, -1.5 + 0.3, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_UP), 1);
    CHECK_NEAR(b.t0, 1.5 + 0.3, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_DOWN), 1);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, UI_KEY_LEFT), 1);
    CHECK_NEAR(b.v0, -1.5, 1e-12);
    CHECK_NEAR(b.t0, 1.5, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, 'q'), 0);
    /* - shrinks by 10% per side about the centre, + grows back */
    CHECK_INT(ui_box_key(&b, &view, 100, 80, '-'), 1);
    CHECK_NEAR(b.v1 - b.v0, 3 * 0.8, 1e-12);
    CHECK_NEAR(0.5 * (b.v0 + b.v1), 0, 1e-12);
    CHECK_NEAR(0.5 * (b.t0 + b.t1), 3, 1e-12);
    CHECK_INT(ui_box_key(&b, &view, 100, 80, '+'), 1);
    CHECK_NEAR(b.v1 - b.v0, 3 * 0.8 * 1.2, 1e-12);
    /* never below 2 pixels, never larger than the view, always inside */
    for (int i = 0; i < 200; i++)
        ui_box_key(&b, &view, 100, 80, '-');
    CHECK_NEAR(b.v1 - b.v0, 2 * 6.0 / 100, 1e-12);
    CHECK_NEAR(b.t1 - b.t0, 2 * 6.0 / 80, 1e-12);
    for (int i = 0; i < 200; i++) {
        ui_box_key(&b, &view, 100, 80, '+');
        ui_box_key(&b, &view, 100, 80, i % 2 ? UI_KEY_RIGHT : UI_KEY_UP);
        CHECK(b.v0 >= view.v0 - 1e-12 && b.v1 <= view.v1 + 1e-12);
        CHECK(b.t0 >= view.t0 - 1e-12 && b.t1 <= view.t1 + 1e-12);
    }
    CHECK_NEAR(b.v1 - b.v0, 6, 1e-12);
    CHECK_NEAR(b.t1 - b.t0, 6, 1e-12);
    /* pixels -> box: pixel row 0 is the top (the highest tau0) */
    struct ui_box p = ui_box_from_pixels(&view, 60, 40, 0, 0, 59, 39);
    CHECK(p.v0 == view.v0 && p.v1 == view.v1 && p.t0 == view.t0 && p.t1 == view.t1);
    p = ui_box_from_pixels(&view, 60, 40, 0, 0, 0, 0);
    CHECK_NEAR(p.v0, -3, 1e-12);
    CHECK_NEAR(p.v1, -2.9, 1e-12);
    CHECK_NEAR(p.t1, 6, 1e-12);
    CHECK_NEAR(p.t0, 6 - 0.15, 1e-12);
    p = ui_box_from_pixels(&view, 60, 40, 40, 30, 10, 20); /* any corner order */
    CHECK_NEAR(p.v0, -3 + 10 * 0.1, 1e-12);
    CHECK_NEAR(p.v1, -3 + 41 * 0.1, 1e-12);
    CHECK_NEAR(p.t1, 6 - 20 * 0.15, 1e-12);
    CHECK_NEAR(p.t0, 6 - 31 * 0.15, 1e-12);
    p = ui_box_from_pixels(&view, 60, 40, -5, -5, 500, 500); /* clipped */
    CHECK(p.v0 == view.v0 && p.v1 == view.v1 && p.t0 == view.t0 && p.t1 == view.t1);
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

TEST(tui_basins_view_draws)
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
TEST(tui_basins_view_job_draws_while_running)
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
