/* The bifurcation view's continued branches and its cursor-continue, and
 * the orbit search (seek.h) they rely on, checked against independent
 * computations: direct iteration of the map to the stable orbit, the
 * determinant identity det M = r^(2q) e^(-2 pi m beta) (map.h), and the
 * closed-form exponent of the paper's A, (2 ln r - 2 pi beta / 5) / 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"
#include "contjob.h"
#include "cycle.h"
#include "engine.h"
#include "jobs.h"
#include "map.h"
#include "seek.h"
#include "testlib.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

static const struct model_params PAPER = {1.985, 0.1, 0.1, 0.95};

/* The stable orbit at alpha reached by iterating the map from x (no
 * continuation, no Newton from a branch): settled, detected, refined. */
static int iterate_to_cycle(double alpha, struct map_state x, struct cycle *out)
{
    struct model_params p = PAPER;
    p.alpha = alpha;
    enum { N = 4000, H = 64 };
    struct map_state hist[H];
    struct map_step_info info;
    for (int k = 0; k < N; k++) {
        struct map_state nx;
        if (map_step(&p, p.alpha, &x, &nx, &info) != MAP_OK)
            return -1;
        x = nx;
        x.periods = 0;
        hist[k % H] = x;
    }
    struct map_state ordered[H];
    for (int k = 0; k < H; k++)
        ordered[k] = hist[(N + k) % H];
    int q = cycle_detect(ordered, H, 16, 1e-9);
    if (q <= 0)
        return -1;
    return cycle_refine(&p, &ordered[H - 1], q, out);
}

TEST(seek_finds_a_and_b_and_true_orbits)
{
    static struct cont_orbit o[64];
    int n = seek_orbits(&PAPER, 8, o, 64);
    CHECK(n >= 3);
    int stable = 0;
    double det_closed = pow(PAPER.r, 10) * exp(-MODEL_TWO_PI * PAPER.beta);
    for (int k = 0; k < n; k++) {
        /* every orbit returns to itself under q steps of the map */
        struct map_state x = o[k].pts[0], y = x;
        struct map_step_info info;
        for (int i = 0; i < o[k].q; i++) {
            struct map_state nx;
            map_step(&o[k].p, o[k].p.alpha, &y, &nx, &info);
            y = nx;
        }
        CHECK_NEAR(y.v, x.v, 1e-9);
        CHECK_NEAR(map_tau(&y) - x.phase, MODEL_TWO_PI * o[k].m, 1e-9);
        /* det M = mu1 mu2 = r^(2q) e^(-2 pi m beta) */
        double det = o[k].complex_pair
                         ? o[k].mu_re[0] * o[k].mu_re[0] + o[k].mu_im[0] * o[k].mu_im[0]
                         : o[k].mu_re[0] * o[k].mu_re[1];
        double closed = pow(PAPER.r, 2 * o[k].q) * exp(-MODEL_TWO_PI * o[k].m * PAPER.beta);
        CHECK_NEAR(det / closed, 1, 1e-6); /* rounding of mu1 mu2 when |mu1| ~ 1e3 */
        for (int j = 0; j < k; j++)
            CHECK(!seek_same_orbit(&o[j], &o[k]));
        if (o[k].stable) {
            stable++;
            CHECK_INT(o[k].q, 5);
            CHECK(o[k].complex_pair);
            CHECK_NEAR(o[k].mu_re[0] * o[k].mu_re[0] + o[k].mu_im[0] * o[k].mu_im[0], det_closed,
                       1e-9);
        }
    }
    CHECK_INT(stable, 2); /* A and B, both 5 impacts per forcing period */
    CHECK(!o[n - 1].stable);
}

/* A bifurcation view driven directly (update, finish, draw) at alpha =
 * 1.985 without colour, so the branches are cell glyphs. */
struct bench {
    struct engine_config cfg;
    struct engine_view ev;
    struct ui_state st;
    struct ui_theme th;
    struct view_ctx x;
    const struct ui_view_def *v;
    struct canvas *c;
    struct canvas_rect r;
};

static void bench_open(struct bench *b, enum canvas_mode mode, enum canvas_depth depth)
{
    memset(b, 0, sizeof *b);
    engine_default_config(&b->cfg);
    engine_view_init(&b->ev, 1 << 12);
    const char *err = 0;
    ui_feed_run(&b->cfg, 2000, &b->ev, &err);
    ui_state_init(&b->st, &b->cfg, mode == CANVAS_ASCII);
    ui_theme_init(&b->th, 0);
    b->v = ui_view_table[ui_view_find("bifurcation")];
    b->x.ev = &b->ev;
    b->x.st = &b->st;
    b->x.theme = &b->th;
    b->x.mode = mode;
    b->x.depth = depth;
    b->x.threads = 2;
    b->x.focused = 1;
    b->x.state = b->v->create();
    b->r = (struct canvas_rect){0, 0, 140, 44};
    b->c = canvas_create(140, 44, mode);
    canvas_set_depth(b->c, depth);
}

static void bench_frame(struct bench *b)
{
    b->v->update(&b->x, b->r);
    canvas_clear(b->c);
    b->v->draw(&b->x, b->c, b->r);
}

static void bench_settle(struct bench *b)
{
    bench_frame(b);
    b->v->finish(&b->x);
    bench_frame(b);
}

static void bench_close(struct bench *b)
{
    b->v->destroy(b->x.state);
    canvas_free(b->c);
    engine_view_free(&b->ev);
}

static uint32_t glyph_at(const struct canvas *c, int x, int y)
{
    const struct canvas_cell *k = canvas_cell(c, x, y);
    return k ? k->glyph : 0;
}

static int count_glyph(const struct canvas *c, uint32_t g)
{
    int n = 0;
    for (int y = 0; y < canvas_height(c); y++)
        for (int x = 0; x < canvas_width(c); x++)
            n += glyph_at(c, x, y) == g;
    return n;
}

/* Draws the settled view of b again in mode and depth (the view's jobs
 * and state do not depend on either: they set only how it is drawn) into
 * a new canvas of that mode (the caller frees it); b's context keeps mode
 * and depth. */
static struct canvas *bench_redraw(struct bench *b, enum canvas_mode mode, enum canvas_depth depth)
{
    b->x.mode = mode;
    b->x.depth = depth;
    b->st.ascii = mode == CANVAS_ASCII;
    struct canvas *c = canvas_create(b->r.w, b->r.h, mode);
    if (c) {
        canvas_set_depth(c, depth);
        b->v->update(&b->x, b->r);
        b->v->draw(&b->x, c, b->r);
    }
    return c;
}

/* One view settled once (its jobs, about half a CPU-second plain, are
 * the case's cost), then: in braille without colour, the branches at the
 * orbits' cells; in ASCII with colour, the ASCII glyphs; in braille with
 * colour, the cursor's continuation of A; last, `b` hides the branches. */
TEST_THREADS(tui_bifurcation_branches_and_cursor)
{
    struct bench b;
    bench_open(&b, CANVAS_BRAILLE, CANVAS_DEPTH_NONE);
    REQUIRE(b.ev.attr_ready);
    bench_settle(&b);
    const struct canvas_map *m = &b.x.last_map;
    REQUIRE(m->area.w > 60 && m->area.h > 20);
    CHECK(count_glyph(b.c, 0x25CF) > 50);  /* ● stable */
    CHECK(count_glyph(b.c, 0x25CB) > 50);  /* ○ unstable */
    CHECK(count_glyph(b.c, 0x25C6) >= 10); /* ◆ events: A's and B's folds, PDs */
    /* A's stable branch between its fold (1.9531) and its first period
     * doubling (1.9933), B's between its fold (1.9753) and 2.2873: the
     * orbits there by direct iteration, each impact's cell holds the
     * stable glyph (or, where two branches or an event share the cell, a
     * branch glyph) */
    const struct attr_set *as = &b.ev.attrs;
    struct { int attr; double alpha; } probe[] = {{0, 1.96}, {0, 1.97}, {0, 1.99}, {1, 2.05},
                                                 {1, 2.15}, {1, 2.25}};
    int checked = 0, stable_cells = 0;
    for (size_t k = 0; k < sizeof probe / sizeof probe[0]; k++) {
        struct cycle cyc;
        REQUIRE(iterate_to_cycle(probe[k].alpha, as->a[probe[k].attr].cyc.pts[0], &cyc) == 0);
        CHECK_INT(cyc.q, 5);
        CHECK(cyc.stable);
        for (int j = 0; j < cyc.q; j++) {
            int cx, cy;
            if (!canvas_map_cell(m, probe[k].alpha, cyc.pts[j].phase, &cx, &cy))
                continue;
            if (cy < m->area.y + 3 && cx > m->area.x + m->area.w - 26)
                continue; /* under the legend */
            uint32_t g = glyph_at(b.c, cx, cy);
            if (g >= 'a' && g <= 'z')
                continue; /* an event's name written over the cell */
            checked++;
            stable_cells += g == 0x25CF;
            CHECK_MSG(g == 0x25CF || g == 0x25CB || g == 0x25C6,
                      "alpha %g impact %d tau %g: cell (%d, %d) holds U+%04X", probe[k].alpha, j,
                      cyc.pts[j].phase, cx, cy, (unsigned)g);
        }
    }
    CHECK(checked >= 25);
    CHECK(stable_cells >= checked - 2);
    /* the legend names both styles and the events */
    char row[4 * 256 + 1];
    int legend = 0;
    for (int y = 0; y < canvas_height(b.c); y++) {
        canvas_row_utf8(b.c, y, row, sizeof row);
        legend += strstr(row, "● stable") != NULL || strstr(row, "○ unstable") != NULL;
    }
    CHECK_INT(legend, 2);

    /* ASCII (with colour: the branches are cell glyphs in ASCII whatever
     * the depth): '@' stable, 'o' unstable, no glyph above 127 */
    struct canvas *ca = bench_redraw(&b, CANVAS_ASCII, CANVAS_DEPTH_256);
    REQUIRE(ca != NULL);
    CHECK(count_glyph(ca, '@') > 50);
    CHECK(count_glyph(ca, 'o') > 50);
    int high = 0;
    for (int y = 0; y < canvas_height(ca); y++)
        for (int x = 0; x < canvas_width(ca); x++)
            high += glyph_at(ca, x, y) > 127;
    CHECK_INT(high, 0);
    canvas_free(ca);

    /* braille with colour for the cursor's continuation */
    b.x.mode = CANVAS_BRAILLE;
    b.x.depth = CANVAS_DEPTH_256;
    b.st.ascii = 0;
    canvas_set_depth(b.c, CANVAS_DEPTH_256);
    bench_frame(&b);
    /* the cursor starts at (1.985, pi); A has an impact at tau 2.925: the
     * arrows move the cursor one braille row each, down to it */
    double pixel_row = (m->y1 - m->y0) / (4.0 * m->area.h);
    int downs = (int)lround((0.5 * MODEL_TWO_PI - 2.925069) / pixel_row);
    b.st.ncmds = 0;
    for (int k = 0; k < downs; k++)
        CHECK_INT(b.v->handle_key(&b.x, UI_KEY_DOWN), UI_REDRAW);
    CHECK_INT(b.st.ncmds, 0); /* the arrows did not nudge the initial condition */
    CHECK_INT(b.v->handle_key(&b.x, UI_KEY_ENTER), UI_REDRAW);
    CHECK(strstr(b.st.message, "looking for") != NULL);
    /* Under TSan one frame while the search and the new continuation run
     * (ending them is bench_close's cancel and join): the job is the one
     * the first settle ran, with the cursor's seed added, whose threaded
     * search contjob_window_and_cancel runs to the end under TSan; the
     * message below is numerics, checked in the plain and ASan trees. */
    if (TEST_TSAN) {
        bench_frame(&b);
    } else {
        bench_settle(&b);
        const char *msg = b.st.message;
        CHECK_MSG(strstr(msg, "continued α=1.985 τ=2.925: q=5 m=1 stable") != NULL,
                  "message: %s", msg);
        /* A's multipliers from the attractor search (cycle_refine), and the
         * closed form of the exponent of a complex pair */
        const struct cycle *A = &b.ev.attrs.a[0].cyc;
        char mu[64];
        snprintf(mu, sizeof mu, "μ=%.4f±%.4fi", A->mu_re[0], fabs(A->mu_im[0]));
        CHECK_MSG(strstr(msg, mu) != NULL, "message '%s' lacks %s", msg, mu);
        const char *e = strstr(msg, "λ=");
        REQUIRE(e != NULL);
        double lam = strtod(e + strlen("λ="), NULL);
        double closed = (2 * log(PAPER.r) - MODEL_TWO_PI * PAPER.beta / 5) / 2;
        CHECK_NEAR(closed, -0.114125, 1e-6);
        CHECK_NEAR(lam, closed, 1e-6);
    }

    /* b hides the branches (without colour, where they are cell glyphs) */
    b.x.depth = CANVAS_DEPTH_NONE;
    canvas_set_depth(b.c, CANVAS_DEPTH_NONE);
    bench_frame(&b);
    CHECK(count_glyph(b.c, 0x25CF) > 50);
    CHECK_INT(b.v->handle_key(&b.x, 'b'), UI_REDRAW);
    bench_frame(&b);
    CHECK_INT(count_glyph(b.c, 0x25CF), 0);
    bench_close(&b);
}

/* The job on its own: cancelled at once it stops, and the seeds' runs
 * cover the window. */
TEST_THREADS(contjob_window_and_cancel)
{
    struct contjob_seed sd;
    memset(&sd, 0, sizeof sd);
    sd.find = 1;
    sd.p = PAPER;
    sd.tau = 0.818151; /* A's first impact */
    sd.max_dist = 0.01;
    struct contjob *j = contjob_new(&sd, 1, 1.9, 2.05);
    REQUIRE(j != NULL);
    CHECK_INT(job_run(contjob_lifecycle(j), 2, NULL, NULL), 0);
    struct cont_orbit o;
    double dist;
    int cand;
    CHECK_INT(contjob_found(j, 0, &o, &dist, &cand), 0);
    CHECK(dist < 1e-5);
    CHECK(o.stable && o.q == 5);
    double lo = 9, hi = 0;
    for (int i = 0; i < contjob_nruns(j); i++) {
        const struct cont_result *r = contjob_run(j, i, NULL);
        for (int k = 0; r && k < r->n; k++) {
            lo = fmin(lo, r->pts[k].param);
            hi = fmax(hi, r->pts[k].param);
        }
    }
    CHECK_NEAR(lo, 1.953136836176, 1e-6); /* down to A's fold (rattle continue) */
    CHECK_NEAR(hi, 2.05, 1e-12);
    contjob_free(j);
    j = contjob_new(&sd, 1, 1.9, 2.05);
    job_cancel(contjob_lifecycle(j));
    CHECK_INT(job_run(contjob_lifecycle(j), 2, NULL, NULL), -1);
    CHECK(contjob_run(j, 0, NULL) == NULL);
    contjob_free(j);
    /* a cursor between orbits: the nearest is reported, not continued */
    sd.tau = 0.3;
    sd.max_dist = 1e-9;
    j = contjob_new(&sd, 1, 1.9, 2.05);
    CHECK_INT(job_run(contjob_lifecycle(j), 2, NULL, NULL), 0);
    CHECK_INT(contjob_found(j, 0, &o, &dist, &cand), 1);
    CHECK(dist > 1e-9 && cand > 2);
    for (int i = 0; i < contjob_nruns(j); i++)
        CHECK(contjob_run(j, i, NULL) == NULL);
    contjob_free(j);
    CHECK(contjob_new(&sd, 0, 1.9, 2.0) == NULL);
    CHECK(contjob_new(&sd, 1, 2.0, 1.9) == NULL);
}

/* The continuation runs only while the view is on screen: a render without
 * it hides it (the hide hook cancels the job), the hidden view stops
 * keeping the loop awake, and shown again it continues anew and draws. */
TEST_THREADS(tui_bifurcation_job_cancelled_off_screen)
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
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_NONE, &ev);
    struct canvas *c = canvas_create(100, 30, CANVAS_BRAILLE);
    canvas_set_depth(c, CANVAS_DEPTH_NONE);
    ui_select(u, "bifurcation");
    ui_render(u, c, 100, 30);
    CHECK(ui_busy(u));
    ui_select(u, "timeseries");
    ui_render(u, c, 100, 30); /* the bifurcation view is hidden */
    double end = jobs_now() + 120;
    while (ui_busy(u) && jobs_now() < end)
        ui_render(u, c, 100, 30);
    CHECK(!ui_busy(u)); /* its cancelled continuation does not keep the loop awake */
    ui_select(u, "bifurcation");
    ui_render(u, c, 100, 30);
    CHECK(ui_busy(u)); /* continued anew */
    /* and drawn once done; under TSan the new continuation is left to
     * ui_free to cancel and join (the races are in starting, hiding and
     * restarting it, run above; a finished view is drawn under TSan by
     * tui_bifurcation_branches_and_cursor) */
    if (!TEST_TSAN) {
        ui_finish_jobs(u);
        ui_render(u, c, 100, 30);
        CHECK(!ui_busy(u));
        CHECK(count_glyph(c, 0x25CF) > 20);
    }
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
}
