/* help.c: the key list, shared by `rattle explore --help` and the ?
 * overlay, so the two never disagree.  Global keys first, then each
 * view's own keys from the view table, then where else they are listed.
 * Lines are at most UI_HELP_WIDTH cells (the overlay wraps longer view
 * lines); ASCII only, since --help goes to any terminal. */
#include "tui.h"
#include "tui_view.h"

#include <stdio.h>
#include <string.h>

static const char *const global_help[] = {
    "Keys (everywhere):",
    "  [ ]         alpha down / up by 0.001",
    "  { }         alpha down / up by 0.01",
    "  - + (=)     sigma down / up by 0.001",
    "  :           prompt: :alpha 1.985  :beta B  :gamma G  :r R  :sigma 0.008",
    "              :seed 7  :ic -0.5 0.3 1.0 (s0 v0 tau0)  :speed 200|max",
    "              :view NAME  :transient N  :pause :resume :reset :clear :quit",
    "  arrows      initial condition: up/down v0 +-0.05, left/right tau0 -+0.05",
    "  space       pause / resume",
    "  .           one impact (pauses)",
    "  r           reset the trajectory to the initial condition",
    "  c           clear the plots",
    "  n           new noise seed",
    "  < >         slower / faster (1 impact/s ... flat out; :speed max)",
    "  Tab S-Tab   next / previous view",
    "  1-9         select a view (see below)",
    "  z           maximise the focused view / back to the dashboard",
    "  p           snapshot of the screen: rattle-snap-N.txt, .ans and .svg",
    "  ? F1        this help; up/down, PgUp/PgDn, Home/End scroll; q Esc ? close",
    "  F2-F8       the paper's Figs. 2-8 at a watchable pace, with a caption;",
    "              again: the next panel (Fig. 3: A / B; Fig. 6: sigma 0.005",
    "              0.008 0.010 0.035; Fig. 7: 0.005 / 0.035)",
    "  g 2-8       the same, for terminals without function keys",
    "  t           tour: every panel of Figs. 2-8, then views 8 and 9",
    "  S           sigma ramp: slow rise to a ceiling (one epoch) / stop",
    "              :ramp RATE [CEIL] (default 1e-8 per impact up to 0.04)",
    "              :ramp off",
    "  Esc         cancel the prompt, dismiss a message",
    "  q           quit",
    "Mouse:",
    "  click in the impact section: start the trajectory there (v0, tau0)",
    "  drag a box in the bifurcation diagram: zoom into it",
    "  click in the basin map: start there; drag a box: zoom into it",
    "  (the basin map 6 takes the arrows for its cursor, Enter starts there;",
    "  the bifurcation diagram 5 too, Enter continues the orbit under it)",
};
enum { N_GLOBAL = sizeof global_help / sizeof global_help[0] };

static const char *const tail_help[] = {
    "Also listed by: rattle explore --help, man rattle, README.md 'The explorer'",
};
enum { N_TAIL = sizeof tail_help / sizeof tail_help[0] };

static char view_lines[UI_MAX_VIEWS * 6][128];
static int n_view_lines = -1;

/* Built once from the (constant) view table. */
static void build(void)
{
    if (n_view_lines >= 0)
        return;
    int n = 0;
    snprintf(view_lines[n++], sizeof view_lines[0], "Views (key, name, own keys when focused):");
    for (int i = 0; i < ui_view_count && n < UI_MAX_VIEWS * 6; i++) {
        const struct ui_view_def *v = ui_view_table[i];
        snprintf(view_lines[n++], sizeof view_lines[0], "  %c           %-12s %s", v->key,
                 v->name, v->title_ascii);
        for (const char *const *h = v->help; h && *h && n < UI_MAX_VIEWS * 6; h++)
            snprintf(view_lines[n++], sizeof view_lines[0], "                %s", *h);
    }
    n_view_lines = n;
}

int ui_help_count(void)
{
    build();
    return N_GLOBAL + n_view_lines + N_TAIL;
}

const char *ui_help_line(int i)
{
    build();
    if (i < 0)
        return "";
    if (i < N_GLOBAL)
        return global_help[i];
    i -= N_GLOBAL;
    if (i < n_view_lines)
        return view_lines[i];
    i -= n_view_lines;
    return i < N_TAIL ? tail_help[i] : "";
}
