/* test_tui_presets.c: figure presets, the tour and the ramp key
 * (include/tui_presets.h), without a terminal or an engine. */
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
