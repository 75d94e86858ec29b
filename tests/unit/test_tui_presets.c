/* test_tui_presets.c: figure presets, the tour and the ramp key
 * (include/tui_presets.h), without a terminal or an engine. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "testlib.h"
#include "tui_presets.h"
#include "tui_view.h"

static void fresh(struct ui_state *st)
{
    struct engine_config c;
    engine_default_config(&c);
    ui_state_init(st, &c, 0);
}

TEST(tui_presets_set_parameters_views_and_captions)
{
    static struct ui_state st;
    fresh(&st);
    CHECK(ui_presets_key(&st, NULL, UI_KEY_FN(8)) == UI_RELAYOUT);
    CHECK_NEAR(st.want.p.alpha, 1.95, 0);
    CHECK_NEAR(st.want.sigma, 0, 0);
    CHECK(st.caption && strstr(st.message, "Fig. 8") != NULL);
    CHECK_INT(st.focus, ui_view_find("section"));
    CHECK(st.maximised);
    /* the next key clears the caption */
    CHECK(ui_presets_key(&st, NULL, 'c') == UI_PASS);
    CHECK(!st.caption && st.message[0] == '\0');
    /* g 6, g 6, F6, F6: the four sigma of Fig. 6, then around */
    static const double sig[5] = {0.005, 0.008, 0.010, 0.035, 0.005};
    for (int k = 0; k < 5; k++) {
        if (k < 2) {
            ui_presets_key(&st, NULL, 'g');
            ui_presets_key(&st, NULL, '6');
        } else {
            ui_presets_key(&st, NULL, UI_KEY_FN(6));
        }
        CHECK_NEAR(st.want.sigma, sig[k], 0);
        CHECK_NEAR(st.want.p.alpha, 1.985, 0);
        CHECK_INT(st.focus, ui_view_find("timeseries"));
    }
    /* Fig. 3: A then B (a different initial condition) */
    ui_presets_key(&st, NULL, UI_KEY_FN(3));
    double v0a = st.want.v0;
    CHECK(strstr(st.message, "Fig. 3a") != NULL);
    ui_presets_key(&st, NULL, UI_KEY_FN(3));
    CHECK(strstr(st.message, "Fig. 3b") != NULL);
    CHECK(st.want.v0 != v0a);
    CHECK(ui_preset_apply(&st, 9, 0) == -1);
    CHECK_INT(ui_preset_panels(6), 4);
}

/* Count of the commands of one kind queued since the state was last emptied. */
static int queued(const struct ui_state *st, enum engine_cmd_kind k)
{
    int n = 0;
    for (int i = 0; i < st->ncmds; i++)
        n += st->cmds[i].kind == k;
    return n;
}

/* The pace: the Fig. 6 panels set a paced speed from which the hops at
 * the measured hop rates (rattle hop at alpha 1.985: 5.9e-5 per impact at
 * sigma 0.008, 4.3e-4 at 0.010, 2.6e-3 at 0.035) come 0.3 to 3 per
 * second; the figures without noise go flat out.  The caption says how to
 * go flat out.  An unchanged alpha or sigma is not sent again. */
TEST(tui_presets_watchable_pace)
{
    static struct ui_state st;
    fresh(&st);
    static const double rate[4] = {0, 5.9e-5, 4.3e-4, 2.6e-3};
    for (int k = 0; k < 4; k++) {
        st.ncmds = 0;
        ui_presets_key(&st, NULL, UI_KEY_FN(6));
        double speed = st.want.speed;
        CHECK_MSG(speed >= 500 && speed <= 20000, "Fig. 6 panel %d: speed %g", k, speed);
        if (rate[k] > 0) {
            double hops_per_s = rate[k] * speed;
            CHECK_MSG(hops_per_s >= 0.2 && hops_per_s <= 3.0, "panel %d: %g hops/s", k, hops_per_s);
        }
        CHECK(strstr(st.message, ":speed max") != NULL);
        CHECK(strstr(st.message, "σ") != NULL);
        CHECK_INT(queued(&st, ENGINE_SET_ALPHA), 0); /* alpha stays 1.985 */
        CHECK_INT(queued(&st, ENGINE_SET_SIGMA), 1);
        CHECK_INT(queued(&st, ENGINE_SET_IC), 1);
    }
    st.ncmds = 0;
    ui_presets_key(&st, NULL, UI_KEY_FN(2));
    CHECK(st.want.speed == ENGINE_SPEED_MAX);
    CHECK_INT(queued(&st, ENGINE_SET_SPEED), 1);
    /* the same preset again sends no sigma, alpha or speed */
    st.ncmds = 0;
    ui_presets_key(&st, NULL, UI_KEY_FN(2));
    CHECK_INT(queued(&st, ENGINE_SET_SIGMA) + queued(&st, ENGINE_SET_ALPHA) +
                  queued(&st, ENGINE_SET_SPEED), 0);
    /* ASCII: the Greek spelt out */
    st.ascii = 1;
    ui_presets_key(&st, NULL, UI_KEY_FN(6));
    for (const char *p = st.message; *p; p++)
        CHECK((unsigned char)*p < 128);
    CHECK(strstr(st.message, "tau_n") != NULL && strstr(st.message, "sigma 0.005") != NULL);
}

TEST(tui_presets_tour_and_ramp_key)
{
    static struct ui_state st;
    fresh(&st);
    int total = 0;
    for (int f = UI_PRESET_FIRST; f <= UI_PRESET_LAST; f++)
        total += ui_preset_panels(f);
    CHECK_INT(total, 12);
    /* the figures' panels, then the answer: views 8 and 9 */
    CHECK_INT(ui_tour_length(), 14);
    ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 1/14  Fig. 2") != NULL);
    for (int k = 1; k < 12; k++)
        ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 12/14  Fig. 8") != NULL);
    CHECK_NEAR(st.want.p.alpha, 1.95, 0);
    ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 13/14") != NULL);
    CHECK_INT(st.focus, ui_view_find("hop"));
    CHECK_NEAR(st.want.p.alpha, 1.985, 0);
    CHECK_NEAR(st.want.sigma, 0.010, 0);
    ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 14/14") != NULL);
    CHECK_INT(st.focus, ui_view_find("onset"));
    ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 1/14") != NULL);
    /* S starts a ramp command, S again stops it */
    st.ncmds = 0;
    ui_presets_key(&st, NULL, 'S');
    CHECK_INT(st.ncmds, 1);
    CHECK(st.cmds[0].kind == ENGINE_SET_RAMP && st.cmds[0].x[0] > 0);
    CHECK(st.ramp_on);
    ui_presets_key(&st, NULL, 'S');
    CHECK(st.cmds[1].kind == ENGINE_SET_RAMP && st.cmds[1].x[0] == 0);
    CHECK(!st.ramp_on);
    char err[200];
    CHECK_INT(ui_prompt_parse(&st, "ramp 2e-7 0.03", err, sizeof err), 0);
    CHECK_NEAR(st.cmds[st.ncmds - 1].x[0], 2e-7, 0);
    CHECK_NEAR(st.cmds[st.ncmds - 1].x[1], 0.03, 0);
    CHECK_INT(ui_prompt_parse(&st, "ramp -1", err, sizeof err), -1);
    CHECK_INT(ui_prompt_parse(&st, "ramp 1e-7 2", err, sizeof err), -1);
    CHECK_INT(ui_prompt_parse(&st, "ramp off", err, sizeof err), 0);
}

/* The help overlay read off the screen (ASCII mode, so the box is + - |)
 * page by page: the text of every row inside the box, blanks removed, in
 * acc; returns the number of pages, or -1 if no box was found. */
static int help_read(struct ui *u, struct canvas *c, int w, int h, char *acc, size_t cap)
{
    size_t k = 0;
    int pages = 0, last = 0;
    acc[0] = '\0';
    for (int guard = 0; guard < 100; guard++) {
        ui_render(u, c, w, h);
        char row[4096];
        int y0 = -1, bx = -1;
        for (int y = 0; y < h && y0 < 0; y++) {
            canvas_row_utf8(c, y, row, sizeof row);
            char *t = strstr(row, " rattle keys ");
            if (t) {
                y0 = y;
                bx = (int)(t - row) - 2;
            }
        }
        if (y0 < 0)
            return -1;
        int bx1 = bx + 1;
        while (bx1 < w && canvas_cell(c, bx1, y0)->glyph != '+')
            bx1++;
        int y1 = y0 + 1;
        while (y1 < h && canvas_cell(c, bx, y1)->glyph != '+')
            y1++;
        /* footer: the row above the bottom border */
        canvas_row_utf8(c, y1 - 1, row, sizeof row);
        int a = 1, b = y1 - 1 - (y0 + 1), n = b;
        char *f = strstr(row, "lines ");
        if (f && sscanf(f, "lines %d-%d of %d", &a, &b, &n) != 3)
            return -1;
        for (int y = y0 + 1; y < y1 - 1; y++) {
            int line = a + (y - (y0 + 1));
            if (line <= last)
                continue;
            last = line;
            for (int x = bx + 1; x < bx1; x++) {
                uint32_t g = canvas_cell(c, x, y)->glyph;
                if (g != ' ' && k + 1 < cap)
                    acc[k++] = (char)g;
            }
        }
        acc[k] = '\0';
        pages++;
        if (b >= n)
            return pages;
        ui_key(u, UI_KEY_PGDN);
    }
    return -1;
}

/* Help fits and scrolls at 80x24 and 100x30: paging through it shows every
 * character of every help line (checked against ui_help_line, blanks
 * removed), nothing cut at the right edge; q closes the help without
 * quitting; the last line says where else the keys are listed. */
TEST(tui_help_fits_scrolls_and_q_closes)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    struct engine_view ev;
    engine_view_init(&ev, 16);
    ev.status.p = cfg.p;
    struct ui_options uo;
    ui_options_default(&uo);
    uo.threads = 1;
    static char want[1 << 14], got[1 << 14];
    size_t k = 0;
    for (int i = 0; i < ui_help_count(); i++)
        for (const char *p = ui_help_line(i); *p; p++)
            if (*p != ' ' && k + 1 < sizeof want)
                want[k++] = *p;
    want[k] = '\0';
    CHECK(strstr(ui_help_line(ui_help_count() - 1), "rattle explore --help") != NULL);
    static const int sizes[][2] = {{80, 24}, {100, 30}, {160, 48}};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        struct ui *u = ui_create(&cfg, &uo, CANVAS_ASCII, CANVAS_DEPTH_NONE, &ev);
        struct canvas *c = canvas_create(1, 1, CANVAS_ASCII);
        ui_key(u, '?');
        int pages = help_read(u, c, sizes[s][0], sizes[s][1], got, sizeof got);
        CHECK_MSG(pages >= 1, "%dx%d: no help box", sizes[s][0], sizes[s][1]);
        CHECK_MSG(!strcmp(got, want), "%dx%d: the help shown differs from the help text",
                  sizes[s][0], sizes[s][1]);
        if (sizes[s][1] <= 30)
            CHECK_MSG(pages > 1, "%dx%d: help should need paging", sizes[s][0], sizes[s][1]);
        /* q closes the help, the explorer goes on */
        CHECK(ui_key(u, 'q') != UI_QUIT);
        CHECK(!ui_get_state(u)->help);
        /* and q then quits */
        CHECK(ui_key(u, 'q') == UI_QUIT);
        /* a fresh help starts at the top again */
        ui_key(u, '?');
        ui_key(u, UI_KEY_END);
        ui_key(u, UI_KEY_ESC);
        ui_key(u, '?');
        ui_render(u, c, sizes[s][0], sizes[s][1]);
        char row[4096];
        int top = 0;
        for (int y = 0; y < sizes[s][1]; y++) {
            canvas_row_utf8(c, y, row, sizeof row);
            if (strstr(row, "Keys (everywhere):"))
                top = 1;
        }
        CHECK(top);
        ui_free(u);
        canvas_free(c);
    }
    engine_view_free(&ev);
}

/* WCAG 2 relative luminance of an xterm-256 colour, from its RGB
 * (canvas_color_rgb): the sRGB transfer curve, then 0.2126 R + 0.7152 G +
 * 0.0722 B.  Independent of the theme's own reasoning. */
static double luminance(int color)
{
    uint8_t rgb[3];
    if (canvas_color_rgb(color, rgb) != 0)
        return -1;
    double l[3];
    for (int i = 0; i < 3; i++) {
        double c = rgb[i] / 255.0;
        l[i] = c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
    }
    return 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
}

static double contrast(int a, int b)
{
    double la = luminance(a), lb = luminance(b);
    double hi = la > lb ? la : lb, lo = la > lb ? lb : la;
    return (hi + 0.05) / (lo + 0.05);
}

/* The light (projector) theme: the density ramp and the attractor colours
 * stand out from the white background by at least 3:1 (WCAG's minimum for
 * graphics), and the ramp darkens monotonically from sparse to dense. */
TEST(tui_theme_light_readable_on_a_projector)
{
    struct ui_theme t;
    ui_theme_init(&t, 1);
    CHECK(t.n_ramp >= 8);
    for (int i = 0; i < t.n_ramp; i++) {
        CHECK_MSG(contrast(t.ramp[i], t.bg) >= 3.0, "ramp %d (colour %d): contrast %.2f", i,
                  t.ramp[i], contrast(t.ramp[i], t.bg));
        if (i)
            CHECK_MSG(luminance(t.ramp[i]) <= luminance(t.ramp[i - 1]), "ramp %d brighter", i);
    }
    for (int i = 0; i < 2; i++)
        CHECK_MSG(contrast(t.label[i], t.bg) >= 3.0, "label %d: %.2f", i, contrast(t.label[i], t.bg));
}

/* The ramp in wall-clock time: S at the lecture's 2k impacts/s asks the
 * engine for a rate per impact that takes sigma from 0 to 0.02 in 60 s
 * (rate x 60 s x 2000/s = 0.02), and :ramp 30s 0.01 for 0.01 in 30 s;
 * flat out the measured impacts per second stand in for the pace. */
TEST(tui_presets_ramp_in_wall_clock_time)
{
    static struct ui_state st;
    fresh(&st);
    struct engine_cmd sp = {.kind = ENGINE_SET_SPEED, .x = {2000, 0, 0}};
    ui_state_send(&st, &sp);
    st.ncmds = 0;
    ui_presets_key(&st, NULL, 'S');
    CHECK_INT(st.ncmds, 1);
    CHECK(st.cmds[0].kind == ENGINE_SET_RAMP);
    CHECK_NEAR(st.cmds[0].x[0] * 60 * 2000, 0.02, 1e-12);
    CHECK_NEAR(st.cmds[0].x[1], 0.02, 0);
    CHECK(strstr(st.message, "in 60 s") != NULL);
    ui_presets_key(&st, NULL, 'S'); /* stop */
    char err[200];
    st.ncmds = 0;
    CHECK_INT(ui_prompt_parse(&st, "ramp 30s 0.01", err, sizeof err), 0);
    CHECK_NEAR(st.cmds[st.ncmds - 1].x[0] * 30 * 2000, 0.01, 1e-12);
    CHECK_INT(ui_prompt_parse(&st, "ramp 0s", err, sizeof err), -1);
    CHECK_INT(ui_prompt_parse(&st, "ramp xs", err, sizeof err), -1);
    /* flat out: the measured rate */
    fresh(&st);
    struct engine_view ev;
    engine_view_init(&ev, 4);
    ev.status.ips = 1.5e6;
    ev.status.sigma = 0.005;
    ui_presets_key(&st, &ev, 'S');
    CHECK_NEAR(st.cmds[st.ncmds - 1].x[0] * 60 * 1.5e6, 0.015, 1e-12);
    engine_view_free(&ev);
}

/* The epoch changes only when something changed: the engine takes a
 * parameter set to its own value as no change (a preset pressed twice, a
 * typed :alpha 1.985 at 1.985), and n goes on counting. */
TEST_THREADS(tui_engine_same_value_starts_no_epoch)
{
    struct engine_config c;
    engine_default_config(&c);
    c.paused = 1;
    c.find_attractors = 0;
    c.basin_grid = -1;
    const char *err = 0;
    struct engine *e = engine_create(&c, &err);
    CHECK(e != NULL);
    if (!e)
        return;
    struct engine_view v;
    engine_view_init(&v, 64);
    struct engine_cmd step = {.kind = ENGINE_STEP};
    for (int i = 0; i < 3; i++)
        engine_send(e, &step);
    struct engine_cmd same[] = {{.kind = ENGINE_SET_ALPHA, .x = {c.p.alpha}},
                                {.kind = ENGINE_SET_BETA, .x = {c.p.beta}},
                                {.kind = ENGINE_SET_GAMMA, .x = {c.p.gamma}},
                                {.kind = ENGINE_SET_R, .x = {c.p.r}},
                                {.kind = ENGINE_SET_SIGMA, .x = {c.sigma}}};
    for (size_t i = 0; i < sizeof same / sizeof same[0]; i++)
        CHECK_INT(engine_send(e, &same[i]), 0);
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.status.epoch, 0);
    CHECK_INT(v.status.n, 3);
    struct engine_cmd sig = {.kind = ENGINE_SET_SIGMA, .x = {0.01}};
    engine_send(e, &sig);
    engine_send(e, &sig); /* the second is no change */
    engine_barrier(e);
    engine_sync(e, &v);
    CHECK_INT(v.status.epoch, 1);
    engine_view_free(&v);
    engine_destroy(e);
}

/* One preset is one change: F6 (sigma, initial condition, clear, speed,
 * resume, sent as the explorer sends a key's commands: one batch) moves
 * the engine's epoch by exactly one, whatever it changes; a key that
 * changes nothing moves it by none.  Checked against the epoch count the
 * engine publishes. */
TEST_THREADS(tui_engine_preset_is_one_epoch)
{
    struct engine_config c;
    engine_default_config(&c);
    c.paused = 1;
    c.find_attractors = 0;
    c.basin_grid = -1;
    const char *err = 0;
    struct engine *e = engine_create(&c, &err);
    CHECK(e != NULL);
    if (!e)
        return;
    static struct ui_state st;
    ui_state_init(&st, &c, 0);
    struct engine_view v;
    engine_view_init(&v, 64);
    uint32_t epoch = 0;
    static const int keys[] = {UI_KEY_FN(6), UI_KEY_FN(6), UI_KEY_FN(7), UI_KEY_FN(8), 't'};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        st.ncmds = 0;
        ui_presets_key(&st, &v, keys[k]);
        CHECK(st.ncmds >= 2); /* several commands ... */
        CHECK_INT(engine_send_batch(e, st.cmds, st.ncmds), 0);
        struct engine_cmd pause = {.kind = ENGINE_PAUSE};
        engine_send(e, &pause);
        engine_barrier(e);
        engine_sync(e, &v);
        CHECK_INT(v.status.epoch, epoch + 1); /* ... one epoch */
        epoch = v.status.epoch;
    }
    CHECK(v.status.p.alpha == st.want.p.alpha && v.status.sigma == st.want.sigma);
    engine_view_free(&v);
    engine_destroy(e);
}
