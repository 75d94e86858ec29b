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

TEST(tui_presets_tour_and_ramp_key)
{
    static struct ui_state st;
    fresh(&st);
    int total = 0;
    for (int f = UI_PRESET_FIRST; f <= UI_PRESET_LAST; f++)
        total += ui_preset_panels(f);
    CHECK_INT(total, 12);
    ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 1/12  Fig. 2") != NULL);
    for (int k = 1; k < total; k++)
        ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 12/12  Fig. 8") != NULL);
    CHECK_NEAR(st.want.p.alpha, 1.95, 0);
    ui_presets_key(&st, NULL, 't');
    CHECK(strstr(st.message, "tour 1/12") != NULL);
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
