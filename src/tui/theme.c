/* theme.c: the dark (default) and light (projector) colour schemes.
 *
 * Colours are xterm-256 indices; the canvas maps them to the 8 basic
 * colours or drops them at lower depths (canvas_color_at_depth), so one
 * table serves every terminal.  The light theme paints the whole screen
 * black on white (ui_render post-pass), so it reads the same on a
 * projector whatever the terminal's own background; its colours all keep
 * at least 3:1 contrast against that white. */
#include "tui.h"

#include <string.h>

void ui_theme_init(struct ui_theme *t, int light)
{
    memset(t, 0, sizeof *t);
    t->light = light;
    if (!light) {
        static const int ramp[] = {52, 88, 124, 160, 196, 202, 208, 214, 220, 226, 229, 231};
        static const int lab[UI_N_LABEL_COLORS] = {203, 75, 114, 177, 221, 80};
        t->fg = CANVAS_COLOR_DEFAULT;
        t->bg = CANVAS_COLOR_DEFAULT;
        t->dim = 244;
        t->title = 252;
        t->focus = 226;
        t->epoch = 213;
        t->reference = 46;
        t->message = 51;
        t->error = 196;
        memcpy(t->label, lab, sizeof lab);
        t->chaotic = 208;
        t->none = 250;
        t->unknown = 240;
        t->series[0] = 203;
        t->series[1] = 75;
        t->series[2] = 250;
        memcpy(t->ramp, ramp, sizeof ramp);
        t->n_ramp = (int)(sizeof ramp / sizeof ramp[0]);
    } else {
        /* sparse -> dense: blue, violet, magenta, rose, red, dark red, black.
         * Every step at least 3.5:1 against the white background (WCAG
         * contrast of its xterm RGB; the old light blues 153 and 117 were
         * 1.5:1, invisible on a projector), luminance falling step by step
         * so density still reads as darkness, hue turning so neighbouring
         * levels stay apart. */
        static const int ramp[] = {33, 99, 164, 162, 161, 125, 124, 88, 52, 16};
        static const int lab[UI_N_LABEL_COLORS] = {160, 25, 28, 91, 130, 30};
        t->fg = 16;
        t->bg = 231;
        t->dim = 244;
        t->title = 238;
        t->focus = 20;
        t->epoch = 127;
        t->reference = 28;
        t->message = 25;
        t->error = 160;
        memcpy(t->label, lab, sizeof lab);
        t->chaotic = 166;
        t->none = 245;
        t->unknown = 250;
        t->series[0] = 160;
        t->series[1] = 25;
        t->series[2] = 242;
        memcpy(t->ramp, ramp, sizeof ramp);
        t->n_ramp = (int)(sizeof ramp / sizeof ramp[0]);
    }
}

int ui_label_color(const struct ui_theme *t, int label, int chaotic)
{
    if (label == ENGINE_LABEL_UNKNOWN)
        return t->unknown;
    if (label < 0)
        return t->none;
    if (label == chaotic)
        return t->chaotic;
    return t->label[label % UI_N_LABEL_COLORS];
}
