/* tui_presets: classroom presets, the tour and the sigma ramp key.  Pure: no curses, no engine calls; keys queue engine commands
 * on the ui_state (ui_state_send) and pick views through the view table.
 *
 * PRESETS.  One per figure of the paper (shared/MODEL.md "The paper's
 * figures"), numbered by the figure, 2..8.  Each sets alpha, sigma and the
 * initial condition (which restarts the trajectory: a new epoch), clears
 * the plots, resumes, maximises the figure's view and puts a one-line
 * caption in the message row; the caption stays until the next key.
 * Each also sets a SPEED (impacts per second): a watchable pace where a
 * person watches the orbit hop (Fig. 6: 2k/s at sigma 0.005 and 0.010,
 * 5k/s at 0.008, 1k/s at 0.035, so that hops come a few seconds apart;
 * the caption then says how to go flat out), flat out where the picture
 * only sharpens with more impacts.  Only what differs from the wanted
 * state is sent (an unchanged alpha or sigma starts no epoch).
 * Captions are UTF-8 with Greek letters, spelt out (tau, sigma, l1) when
 * st->ascii.
 * Pressing the same figure again steps through its panels: Fig. 3 A then
 * B; Fig. 6 sigma = 0.005, 0.008, 0.010, 0.035; Fig. 7 sigma = 0.005 then
 * 0.035 (then around again).  Figs. 4 and 5 select the views "basins" and
 * "uncertainty" by name when the table has them.
 *
 * KEYS.  F2..F8 (UI_KEY_FN(k)), or `g` followed by the digit (terminals
 * without function keys); `t` steps the tour: every panel of Figs. 2..8 in
 * order, then the answer (the hop statistics view 8 and the onset view 9
 * at sigma 0.010), then around again; `S` starts a sigma ramp (engine.h
 * "SIGMA RAMP") from the current sigma up to st->ramp_ceiling (default
 * UI_RAMP_CEILING) paced in WALL-CLOCK time: over st->ramp_seconds
 * (default UI_RAMP_SECONDS), turned into the engine's rate per impact at
 * the pace in force (the paced speed, or the measured rate flat out), or
 * at st->ramp_rate per impact when one was given; a second `S` stops it.
 * `:ramp 60s [CEILING]` (a duration), `:ramp RATE [CEILING]` (per
 * impact), `:ramp off`.  The time series shows a ramp against sigma.
 * These keys are tried before the view keys (so `g 8` is Fig. 8, not view 8).
 */
#ifndef RATTLE_TUI_PRESETS_H
#define RATTLE_TUI_PRESETS_H

#include <stddef.h>

#include "engine.h"
#include "tui.h"

/* Function keys F2..F12 (F1 is UI_KEY_F1, the help). */
#define UI_KEY_FN_BASE 0x110100
#define UI_KEY_FN(k) (UI_KEY_FN_BASE + (k))

#define UI_PRESET_FIRST 2
#define UI_PRESET_LAST 8
#define UI_TOUR_KEY 't'
#define UI_RAMP_KEY 'S'
#define UI_FIG_PREFIX 'g'
#define UI_RAMP_SECONDS 60.0  /* default ramp duration, wall clock */
#define UI_RAMP_CEILING 0.02  /* default ramp ceiling: past the onset near 0.008 */

/* Number of panels (presses before it wraps) of figure fig, 0 if none. */
int ui_preset_panels(int fig);
/* The caption of panel `panel` of figure fig (static text), or NULL. */
const char *ui_preset_caption(int fig, int panel);
/* Applies panel `panel` (taken modulo the panel count) of figure fig to st:
 * queues the engine commands, selects and maximises the view, sets the
 * caption.  Returns 0, or -1 for an unknown figure (st untouched). */
int ui_preset_apply(struct ui_state *st, int fig, int panel);

/* Steps of the tour before it wraps (the figures' panels + the answer). */
int ui_tour_length(void);

/* The preset, tour and ramp keys (and the caption's clearing: any key
 * clears a caption first).  ev (may be NULL) is the UI's copy of the
 * engine, for the ramp's state.  Returns UI_PASS for other keys. */
enum ui_result ui_presets_key(struct ui_state *st, const struct engine_view *ev, int key);

/* `:ramp` of the prompt: args (nargs of them, after the verb) are "off",
 * or RATE [CEILING].  Returns 0, or -1 with a one-line message in err. */
int ui_presets_prompt_ramp(struct ui_state *st, char **args, int nargs, char *err, size_t cap);

#endif
