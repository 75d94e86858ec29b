/* Unit tests of the explorer's pure parts (no terminal): layout, keys ->
 * engine commands, the prompt, the status line, rendering onto a canvas. */
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "testlib.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

#include "../../src/tui/views/uncertainty_test_hook.h"

static struct engine_config paper_cfg(void)
{
    struct engine_config c;
    engine_default_config(&c);
    return c;
}

static int overlap(const struct canvas_rect *a, const struct canvas_rect *b)
{
    return a->x < b->x + b->w && b->x < a->x + a->w && a->y < b->y + b->h && b->y < a->y + a->h;
}

static int inside(const struct canvas_rect *a, int w, int h)
{
    return a->x >= 0 && a->y >= 0 && a->w > 0 && a->h > 0 && a->x + a->w <= w && a->y + a->h <= h;
}

TEST(tui_layout_sizes)
{
    static const int sizes[][2] = {{40, 12}, {80, 24}, {100, 30}, {120, 40}, {160, 48},
                                   {200, 60}, {250, 80}, {99, 29}, {100, 29}, {300, 20}};
    int dash[5] = {0, 1, 2, 3, 4};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int w = sizes[k][0], h = sizes[k][1];
        for (int rows = 1; rows <= 3; rows++)
            for (int maxi = 0; maxi <= 1; maxi++) {
                struct ui_layout l;
                ui_layout_compute(w, h, rows, dash, 5, 2, maxi, &l);
                CHECK(!l.too_small);
                CHECK(l.npanes >= 1);
                CHECK(inside(&l.status, w, h));
                CHECK_INT(l.status.h, rows + 1);
                CHECK_INT(l.status.y + l.status.h, h);
                int has_focus = 0;
                for (int i = 0; i < l.npanes; i++) {
                    CHECK_MSG(inside(&l.panes[i].r, w, h), "%dx%d pane %d outside", w, h, i);
                    CHECK(!overlap(&l.panes[i].r, &l.status));
                    CHECK(l.panes[i].r.h >= 3);
                    for (int j = 0; j < i; j++)
                        CHECK_MSG(!overlap(&l.panes[i].r, &l.panes[j].r), "%dx%d panes %d %d overlap",
                                  w, h, i, j);
                    if (l.panes[i].view == 2)
                        has_focus = 1;
                }
                CHECK(has_focus);
                if (maxi)
                    CHECK_INT(l.npanes, 1);
            }
    }
    struct ui_layout l;
    ui_layout_compute(200, 60, 1, dash, 5, 0, 0, &l);
    CHECK_INT(l.npanes, 5); /* 3 x 2, the first pane twice as wide */
    CHECK(l.dashboard);
    CHECK(l.panes[0].r.w > l.panes[1].r.w);
    ui_layout_compute(160, 48, 1, dash, 5, 0, 0, &l);
    CHECK_INT(l.npanes, 4); /* 2 x 2 */
    ui_layout_compute(160, 48, 1, dash, 5, 4, 0, &l);
    CHECK_INT(l.panes[3].view, 4); /* the focused view takes the last pane */
    ui_layout_compute(80, 24, 1, dash, 5, 3, 0, &l);
    CHECK_INT(l.npanes, 1);
    CHECK_INT(l.panes[0].view, 3);
    ui_layout_compute(39, 12, 1, dash, 5, 0, 0, &l);
    CHECK(l.too_small);
    ui_layout_compute(40, 11, 1, dash, 5, 0, 0, &l);
    CHECK(l.too_small);
    CHECK_INT(ui_layout_pane_at(&l, 0, 0), -1);
    ui_layout_compute(200, 60, 1, dash, 5, 0, 0, &l);
    CHECK_INT(ui_layout_pane_at(&l, l.panes[1].r.x, l.panes[1].r.y), 1);
    CHECK_INT(ui_layout_pane_at(&l, 0, 59), -1); /* status row */
}

static struct ui_state fresh(void)
{
    struct engine_config c = paper_cfg();
    struct ui_state st;
    ui_state_init(&st, &c, 0);
    return st;
}

TEST(tui_keys_alpha_sigma)
{
    struct ui_state st = fresh();
    CHECK_INT(ui_state_key(&st, ']', 5), UI_REDRAW);
    CHECK_INT(st.ncmds, 1);
    CHECK_INT(st.cmds[0].kind, ENGINE_SET_ALPHA);
    CHECK_NEAR(st.cmds[0].x[0], 1.986, 1e-12);
    ui_state_key(&st, ']', 5); /* two quick presses are two steps */
    CHECK_NEAR(st.cmds[1].x[0], 1.987, 1e-12);
    CHECK_NEAR(st.want.p.alpha, 1.987, 1e-12);
    st.ncmds = 0;
    ui_state_key(&st, '[', 5);
    ui_state_key(&st, '{', 5);
    CHECK_NEAR(st.cmds[1].x[0], 1.976, 1e-12);
    ui_state_key(&st, '}', 5);
    CHECK_NEAR(st.want.p.alpha, 1.986, 1e-12);
    st.ncmds = 0;
    ui_state_key(&st, '+', 5);
    CHECK_INT(st.cmds[0].kind, ENGINE_SET_SIGMA);
    CHECK_NEAR(st.cmds[0].x[0], 0.001, 1e-15);
    ui_state_key(&st, '=', 5);
    CHECK_NEAR(st.want.sigma, 0.002, 1e-15);
    ui_state_key(&st, '-', 5);
    ui_state_key(&st, '-', 5);
    ui_state_key(&st, '-', 5); /* never below 0 */
    CHECK(st.want.sigma == 0);
}

TEST(tui_keys_commands)
{
    struct ui_state st = fresh();
    struct {
        int key;
        enum engine_cmd_kind kind;
    } map[] = {{' ', ENGINE_TOGGLE_PAUSE}, {'.', ENGINE_STEP},       {'r', ENGINE_RESET},
               {'c', ENGINE_CLEAR},        {'n', ENGINE_SET_SEED},   {'<', ENGINE_SET_SPEED},
               {'>', ENGINE_SET_SPEED},    {UI_KEY_UP, ENGINE_SET_IC}, {UI_KEY_LEFT, ENGINE_SET_IC}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++) {
        st.ncmds = 0;
        CHECK(ui_state_key(&st, map[i].key, 5) >= UI_REDRAW);
        CHECK_INT(st.ncmds, 1);
        CHECK_INT(st.cmds[0].kind, map[i].kind);
    }
    st = fresh();
    ui_state_key(&st, UI_KEY_UP, 5);
    CHECK_NEAR(st.cmds[0].x[0], -0.5, 0);
    CHECK_NEAR(st.cmds[0].x[1], 0.5 + UI_IC_V_STEP, 1e-12);
    CHECK_NEAR(st.cmds[0].x[2], 1.0, 0);
    ui_state_key(&st, UI_KEY_RIGHT, 5);
    CHECK_NEAR(st.want.tau0, 1.0 + UI_IC_TAU_STEP, 1e-12);
    /* n twice from the same seed: reproducible */
    struct ui_state a = fresh(), b = fresh();
    ui_state_key(&a, 'n', 5);
    ui_state_key(&b, 'n', 5);
    CHECK(a.cmds[0].u == b.cmds[0].u);
    CHECK(a.cmds[0].u != 1);
    /* speed ladder: max -> slower -> faster back to max */
    st = fresh();
    CHECK(!(st.want.speed > 0));
    ui_state_key(&st, '<', 5);
    CHECK(st.want.speed == 1e6);
    ui_state_key(&st, '<', 5);
    CHECK(st.want.speed == 5e5);
    ui_state_key(&st, '>', 5);
    ui_state_key(&st, '>', 5);
    CHECK(st.want.speed == ENGINE_SPEED_MAX);
    for (int i = 0; i < 40; i++)
        ui_state_key(&st, '<', 5);
    CHECK(st.want.speed == 1);
    /* no engine command for layout keys */
    st = fresh();
    CHECK_INT(ui_state_key(&st, UI_KEY_TAB, 5), UI_RELAYOUT);
    CHECK_INT(st.focus, 1);
    ui_state_key(&st, UI_KEY_BTAB, 5);
    ui_state_key(&st, UI_KEY_BTAB, 5);
    CHECK_INT(st.focus, 4);
    CHECK_INT(ui_state_key(&st, 'z', 5), UI_RELAYOUT);
    CHECK(st.maximised);
    ui_state_key(&st, 'p', 5);
    CHECK(st.snapshot_request);
    ui_state_key(&st, '?', 5);
    CHECK(st.help);
    CHECK_INT(ui_state_key(&st, 'x', 5), UI_REDRAW); /* any key closes help */
    CHECK(!st.help);
    CHECK_INT(st.ncmds, 0);
    CHECK_INT(ui_state_key(&st, 'q', 5), UI_QUIT);
    CHECK_INT(ui_state_key(&st, '~', 5), UI_PASS);
}

static void type(struct ui_state *st, const char *s)
{
    for (; *s; s++)
        ui_state_key(st, (unsigned char)*s, 5);
}

TEST(tui_prompt)
{
    struct ui_state st = fresh();
    type(&st, ":alpha 1.95");
    CHECK(st.prompt_active);
    CHECK(!strcmp(st.prompt, "alpha 1.95"));
    CHECK_INT(st.ncmds, 0); /* nothing until Enter */
    CHECK_INT(ui_state_key(&st, UI_KEY_ENTER, 5), UI_RELAYOUT);
    CHECK(!st.prompt_active);
    CHECK_INT(st.ncmds, 1);
    CHECK_INT(st.cmds[0].kind, ENGINE_SET_ALPHA);
    CHECK_NEAR(st.cmds[0].x[0], 1.95, 0);

    char err[200];
    st = fresh();
    CHECK_INT(ui_prompt_parse(&st, "sigma 0.008", err, sizeof err), 0);
    CHECK_INT(st.cmds[0].kind, ENGINE_SET_SIGMA);
    CHECK_NEAR(st.cmds[0].x[0], 0.008, 0);
    CHECK_INT(ui_prompt_parse(&st, "seed 7", err, sizeof err), 0);
    CHECK(st.cmds[1].u == 7);
    CHECK_INT(ui_prompt_parse(&st, "  ic  -0.5 0.3 1.0 ", err, sizeof err), 0);
    CHECK_INT(st.cmds[2].kind, ENGINE_SET_IC);
    CHECK_NEAR(st.cmds[2].x[1], 0.3, 0);
    CHECK_NEAR(st.cmds[2].x[2], 1.0, 0);
    CHECK_INT(ui_prompt_parse(&st, "beta 0.2", err, sizeof err), 0);
    CHECK_INT(ui_prompt_parse(&st, "gamma 0.05", err, sizeof err), 0);
    CHECK_INT(ui_prompt_parse(&st, "r 0.9", err, sizeof err), 0);
    CHECK_INT(st.cmds[5].kind, ENGINE_SET_R);
    CHECK_INT(ui_prompt_parse(&st, "speed 200", err, sizeof err), 0);
    CHECK(st.want.speed == 200);
    CHECK_INT(ui_prompt_parse(&st, "speed max", err, sizeof err), 0);
    CHECK(st.want.speed == ENGINE_SPEED_MAX);
    CHECK_INT(ui_prompt_parse(&st, "a 1.99", err, sizeof err), 0); /* unique prefix */
    CHECK_NEAR(st.want.p.alpha, 1.99, 0);
    CHECK_INT(ui_prompt_parse(&st, "transient 5000", err, sizeof err), 0);
    CHECK_INT(st.cmds[st.ncmds - 1].kind, ENGINE_SET_TRANSIENT);
    CHECK(st.cmds[st.ncmds - 1].u == 5000);
    CHECK_INT(ui_prompt_parse(&st, "t 0", err, sizeof err), 0); /* unique prefix; 0: none */
    CHECK(st.cmds[st.ncmds - 1].kind == ENGINE_SET_TRANSIENT && st.cmds[st.ncmds - 1].u == 0);
    CHECK_INT(ui_prompt_parse(&st, "quit", err, sizeof err), 1);
    CHECK_INT(ui_prompt_parse(&st, "", err, sizeof err), 0);

    /* bad input: an error message, nothing applied */
    static const char *const bad[] = {"alpha", "alpha x", "alpha 1.9.5", "alpha -1",
                                      "alpha nan", "sigma 1", "sigma -0.1", "r 1", "r 0",
                                      "beta 0", "seed -3", "seed 1.5", "ic 0.5 0 0",
                                      "ic -0.5 0.3", "bogus 1", "s 0.1", "speed 0.5",
                                      "alpha 1 2", "view nosuch", "pause now",
                                      "transient", "transient -1", "transient 1.5",
                                      "transient 1000000001", "transient 5k"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        st = fresh();
        err[0] = '\0';
        CHECK_MSG(ui_prompt_parse(&st, bad[i], err, sizeof err) == -1, "'%s' accepted", bad[i]);
        CHECK_MSG(st.ncmds == 0, "'%s' queued a command", bad[i]);
        CHECK_MSG(err[0] == ':' || strlen(err) > 5, "'%s': no message", bad[i]);
        CHECK(strchr(err, '\n') == NULL);
        CHECK_NEAR(st.want.p.alpha, 1.985, 0);
    }
    /* through the keys: the error goes to the message line */
    st = fresh();
    type(&st, ":alpha oops");
    ui_state_key(&st, UI_KEY_ENTER, 5);
    CHECK(st.message_error);
    CHECK(strstr(st.message, "alpha") != NULL);
    CHECK_INT(st.ncmds, 0);
    /* Esc cancels, backspace edits */
    st = fresh();
    type(&st, ":alpha 1.9");
    ui_state_key(&st, UI_KEY_BACKSPACE, 5);
    CHECK(!strcmp(st.prompt, "alpha 1."));
    ui_state_key(&st, UI_KEY_ESC, 5);
    CHECK(!st.prompt_active);
    CHECK_INT(st.ncmds, 0);
    /* the view command */
    st = fresh();
    CHECK_INT(ui_prompt_parse(&st, "view section", err, sizeof err), 0);
    CHECK_INT(st.focus, ui_view_find("section"));
    CHECK(st.maximised);
}

static struct engine_view sample_view(void)
{
    struct engine_view ev;
    engine_view_init(&ev, 16);
    ev.status.p = model_paper_params();
    ev.status.sigma = 0.008;
    ev.status.seed = 7;
    ev.status.n = 123456;
    ev.status.ips = 1.5e6;
    ev.status.lyap[0] = -0.114;
    ev.status.lyap[1] = -0.1145;
    ev.status.epoch = 3;
    ev.status.stick_count = 2;
    ev.status.paused = 1;
    return ev;
}

TEST(tui_status_format)
{
    struct engine_view ev = sample_view();
    struct ui_state st = fresh();
    char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX];
    int n = ui_status_format(&ev, &st, 200, rows);
    CHECK_INT(n, 1);
    CHECK(strstr(rows[0], "α=1.985") != NULL);
    CHECK(strstr(rows[0], "σ=0.008") != NULL);
    CHECK(strstr(rows[0], "n=123456") != NULL);
    CHECK(strstr(rows[0], "seed=7") != NULL);
    CHECK(strstr(rows[0], "λ1=-0.1140") != NULL);
    CHECK(strstr(rows[0], "epoch=3") != NULL);
    CHECK(strstr(rows[0], "stick=2") != NULL);
    CHECK(strstr(rows[0], "PAUSED") != NULL);
    CHECK(strstr(rows[0], "1.50M/s") != NULL);
    for (int w = 40; w <= 120; w += 7) {
        n = ui_status_format(&ev, &st, w, rows);
        CHECK(n >= 1 && n <= UI_MAX_STATUS_ROWS);
        int has_n = 0, has_a = 0;
        for (int i = 0; i < n; i++) {
            CHECK_MSG(canvas_utf8_len(rows[i]) <= w, "width %d row %d too long", w, i);
            has_n |= strstr(rows[i], "n=123456") != NULL;
            has_a |= strstr(rows[i], "α=1.985") != NULL;
        }
        CHECK(has_n && has_a);
    }
    /* ASCII: no byte above 127 */
    st.ascii = 1;
    n = ui_status_format(&ev, &st, 80, rows);
    for (int i = 0; i < n; i++)
        for (const char *p = rows[i]; *p; p++)
            CHECK((unsigned char)*p < 128);
    CHECK(strstr(rows[0], "alpha=1.985") != NULL);
    engine_view_free(&ev);
}

enum { RENDER_UNC_SAMPLES = 60 };

TEST_THREADS(tui_render_screens)
{
    /* a real trajectory through the headless feed, every view and the
     * dashboard at several sizes, both modes: nothing outside, no crash.
     * Each view is drawn while its jobs run and after they finished; the
     * finished state is drawn at every size in braille and at 100x30 in
     * ASCII (the jobs' results do not depend on the glyph mode, and each
     * finish costs a full job).  Under ASan the jobs are finished once, at
     * the first size in braille; under TSan only that size and mode is
     * drawn, while the jobs run (the same jobs and frames: the races are
     * theirs; ui_free cancels and joins them; a finished job is joined,
     * and the views' finish runs under TSan in the bifurcation, basins
     * and onset tests).  The
     * onset view's jobs (a safe bracket and the AMS curve, about 12 CPU-s)
     * are never finished here: test_tui_onset.c runs them to the end and
     * checks the finished view.  The uncertainty view's job (which runs on
     * when the view is hidden) takes 60 samples instead of 600: the same
     * fit, bootstrap, points and bars are drawn (its numerics are
     * test_uncertainty.c's). */
    ui_uncertainty_test_samples(RENDER_UNC_SAMPLES);
    struct engine_config cfg = paper_cfg();
    struct engine_view ev;
    engine_view_init(&ev, 4096);
    const char *err = 0;
    CHECK_INT(ui_feed_run(&cfg, 3000, &ev, &err), 0);
    CHECK(ev.count == 3000);
    CHECK(ev.attr_ready);
    struct ui_options uo;
    ui_options_default(&uo);
    uo.threads = 1;
    static const int sizes[][2] = {{40, 12}, {100, 30}, {160, 48}, {30, 8}};
    const size_t nsizes = TEST_TSAN ? 1 : sizeof sizes / sizeof sizes[0];
    for (int mode = 0; mode < (TEST_TSAN ? 1 : 2); mode++) {
        struct ui *u = ui_create(&cfg, &uo, mode ? CANVAS_ASCII : CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
        struct canvas *c = canvas_create(1, 1, mode ? CANVAS_ASCII : CANVAS_BRAILLE);
        for (size_t k = 0; k < nsizes; k++) {
            for (int v = -1; v < ui_view_count; v++) {
                ui_select(u, v < 0 ? "dashboard" : ui_view_table[v]->name);
                int finish = TEST_TSAN        ? 0
                             : TEST_SANITIZED ? mode == 0 && k == 0
                                              : mode == 0 || k == 1;
                if (v >= 0 && !strcmp(ui_view_table[v]->name, "onset"))
                    finish = 0;
                ui_render(u, c, sizes[k][0], sizes[k][1]);
                if (finish) {
                    ui_finish_jobs(u);
                    ui_render(u, c, sizes[k][0], sizes[k][1]);
                }
                CHECK_INT(canvas_width(c), sizes[k][0]);
                CHECK_INT(canvas_height(c), sizes[k][1]);
                if (mode)
                    for (int y = 0; y < sizes[k][1]; y++)
                        for (int x = 0; x < sizes[k][0]; x++)
                            CHECK(canvas_cell(c, x, y)->glyph < 128);
            }
        }
        /* the help overlay lists the keys */
        ui_select(u, "dashboard");
        ui_key(u, '?');
        ui_render(u, c, 160, 48);
        char row[4096];
        int found = 0;
        for (int y = 0; y < 48; y++) {
            canvas_row_utf8(c, y, row, sizeof row);
            if (strstr(row, "rattle keys"))
                found = 1;
        }
        CHECK(found);
        ui_free(u);
        canvas_free(c);
    }
    engine_view_free(&ev);
    ui_uncertainty_test_samples(0);
}

TEST(tui_help_lists_contract_keys)
{
    static const char *const keys[] = {"[ ]", "{ }", "- +", ":alpha", ":sigma", ":seed",
                                       ":ic", "arrows", "space", "r ", "c ", "n ", "< >",
                                       "Tab", "z ", "p ", "?", "q ", "click", "drag"};
    int n = ui_help_count();
    CHECK(n > 20);
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        int found = 0;
        for (int i = 0; i < n; i++)
            if (strstr(ui_help_line(i), keys[k]))
                found = 1;
        CHECK_MSG(found, "help misses '%s'", keys[k]);
    }
}

TEST(tui_view_table)
{
    CHECK(ui_view_count >= 5);
    for (int i = 0; i < ui_view_count; i++) {
        const struct ui_view_def *v = ui_view_table[i];
        CHECK(v->name && v->title && v->title_ascii && v->draw);
        CHECK_INT(ui_view_find(v->name), i);
        for (int j = 0; j < i; j++)
            CHECK(ui_view_table[j]->key != v->key);
        for (const char *p = v->title_ascii; *p; p++)
            CHECK((unsigned char)*p < 128);
    }
    CHECK(ui_view_find("timeseries") >= 0);
    CHECK(ui_view_find("section") >= 0);
    CHECK(ui_view_find("phase") >= 0);
    CHECK(ui_view_find("lyapunov") >= 0);
    CHECK(ui_view_find("bifurcation") >= 0);
    CHECK_INT(ui_view_find("nosuch"), -1);
}
