/* presets.c: the paper's figures as presets, the tour and the sigma ramp
 * key (include/tui_presets.h).  Pure: commands are queued on the state. */
#include "tui_presets.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui_view.h"

/* The paper's scenario (shared/MODEL.md): A and B coexist at alpha 1.985;
 * the chaotic attractor exists at 1.95, before the crisis near 1.96. */
#define FIG_ALPHA 1.985
#define FIG_ALPHA_CHAOS 1.95
/* Initial conditions on the section s0 = -0.5: the default one settles on
 * A, this one on B (as tests/screenshots.sh uses). */
static const double IC_A[3] = {-0.5, 0.5, 1.0};
static const double IC_B[3] = {-0.5, -0.3, 0.5};

/* Watchable paces, impacts per second (the engine paces itself to them).
 * Measured with `rattle hop --seeds 4 --impacts 200000` at alpha 1.985
 * from A: the hop rate is 5.9e-5 per impact at sigma 0.008, 4.3e-4 at
 * 0.010 and 2.6e-3 at 0.035.  A hop every 2-4 s is what a class can
 * follow, and the time series (a window of 4000 impacts) then holds one
 * or two residences:
 *   PACE_SLOW  1000/s: sigma 0.035, about 2.6 hops per second
 *   PACE_CALM  2000/s: sigma 0.005 (no hop) and 0.010, 0.9 hops per second
 *   PACE_RARE  5000/s: sigma 0.008, a hop every 3.4 s on average
 * ENGINE_SPEED_MAX where nothing moves (sigma 0: the pictures only sharpen
 * with more impacts) and for the noisy sections (clouds fill in). */
#define PACE_SLOW 1000.0
#define PACE_CALM 2000.0
#define PACE_RARE 5000.0
#define PACE_FAST 10000.0 /* the hop view: statistics accumulate, the strip still reads */
#define PACE_MAX ENGINE_SPEED_MAX

struct panel {
    double alpha, sigma;
    const double *ic;
    const char *view;       /* view name in the table */
    double speed;           /* impacts per second, PACE_MAX: flat out */
    const char *caption;
};

struct figure {
    int fig;
    int npanels;
    struct panel p[4];
};

/* Captions are UTF-8 with Greek letters; in ASCII mode they are spelt out
 * (ascii_caption).  Each ends with what pressing again does; the paced
 * ones say how to go flat out. */
#define FLAT "; > faster, :speed max flat out"
static const struct figure figures[] = {
    {2, 1, {{FIG_ALPHA, 0, IC_A, "bifurcation", PACE_MAX,
             "Fig. 2: τ mod 2π vs α, σ 0: chaotic bands, periodic windows; the crisis "
             "near α 1.96 ends the chaotic band (dashed: α now)"}}},
    {3, 2, {{FIG_ALPHA, 0, IC_A, "phase", PACE_MAX,
             "Fig. 3a: phase portrait (s, v) of A at α 1.985, 5 impacts per period; "
             "λ1 = λ2 < 0 in the status line (again: B)"},
            {FIG_ALPHA, 0, IC_B, "phase", PACE_MAX,
             "Fig. 3b: phase portrait (s, v) of B, the other period-1 motion; "
             "λ1 = λ2 < 0 in the status line (again: A)"}}},
    {4, 1, {{FIG_ALPHA, 0, IC_A, "basins", PACE_MAX,
             "Fig. 4: basins of A and B on s0 = -0.5, intertwined at every scale; "
             "zoom into a box for the magnified view"}}},
    {5, 1, {{FIG_ALPHA, 0, IC_A, "uncertainty", PACE_MAX,
             "Fig. 5: uncertain fraction f(ε) vs ε, log-log: the slope, the uncertainty "
             "exponent, is near 0 (fractal boundary)"}}},
    {6, 4, {{FIG_ALPHA, 0.005, IC_A, "timeseries", PACE_CALM,
             "Fig. 6a: τ_n from A at σ 0.005, 2k impacts/s: the orbit stays on A "
             "(colour: residence; again: 0.008)" FLAT},
            {FIG_ALPHA, 0.008, IC_A, "timeseries", PACE_RARE,
             "Fig. 6b: σ 0.008, 5k impacts/s: first hops between A and B, a few seconds "
             "apart (again: 0.010)" FLAT},
            {FIG_ALPHA, 0.010, IC_A, "timeseries", PACE_CALM,
             "Fig. 6c: σ 0.010, 2k impacts/s: clear alternation of A and B, shorter "
             "residences (again: 0.035)" FLAT},
            {FIG_ALPHA, 0.035, IC_A, "timeseries", PACE_SLOW,
             "Fig. 6d: σ 0.035, 1k impacts/s: looks chaotic, a noise-sustained chaotic "
             "transient (again: 0.005)" FLAT}}},
    {7, 2, {{FIG_ALPHA, 0.005, IC_A, "section", PACE_MAX,
             "Fig. 7a: impact section (τ, v) of A at σ 0.005: five small clouds; "
             "λ1 < 0 in the status line (again: 0.035)"},
            {FIG_ALPHA, 0.035, IC_A, "section", PACE_MAX,
             "Fig. 7b: σ 0.035: the clouds merge into a chaotic-looking set; λ1 > 0 "
             "(again: 0.005)"}}},
    {8, 1, {{FIG_ALPHA_CHAOS, 0, IC_A, "section", PACE_MAX,
             "Fig. 8: the chaotic attractor at α 1.95, σ 0, before the crisis; "
             "λ1 > 0 in the status line"}}},
};
enum { N_FIGURES = sizeof figures / sizeof figures[0] };

static const struct figure *figure_of(int fig)
{
    for (int i = 0; i < N_FIGURES; i++)
        if (figures[i].fig == fig)
            return &figures[i];
    return NULL;
}

int ui_preset_panels(int fig)
{
    const struct figure *f = figure_of(fig);
    return f ? f->npanels : 0;
}

const char *ui_preset_caption(int fig, int panel)
{
    const struct figure *f = figure_of(fig);
    if (!f || panel < 0)
        return NULL;
    return f->p[panel % f->npanels].caption;
}

static void send_x(struct ui_state *st, enum engine_cmd_kind k, double x0, double x1, double x2)
{
    struct engine_cmd c = {.kind = k, .x = {x0, x1, x2}};
    ui_state_send(st, &c);
}


/* The end of the tour: the answer to "at which noise level does the
 * hopping start?", after the figures.  Only the tour reaches these. */
static const struct panel answers[] = {
    {FIG_ALPHA, 0.010, IC_A, "hop", PACE_FAST,
     "The answer, 1/2: hop statistics at σ 0.010, 10k impacts/s: hops, residence times "
     "and their histogram, the strip of A and B" FLAT},
    {FIG_ALPHA, 0.010, IC_A, "onset", PACE_CALM,
     "The answer, 2/2: hop rate and mean residence against σ; the onset is the smallest σ "
     "with a hop (t: the tour again)"},
};
enum { N_ANSWERS = sizeof answers / sizeof answers[0] };

/* Spells out the Greek of a caption for ASCII terminals: τ tau, σ sigma,
 * λ l, π pi, α alpha, ε eps; any other non-ASCII character becomes '?'. */
static void ascii_caption(const char *in, char *out, size_t cap)
{
    static const struct {
        const char *utf8, *ascii;
    } greek[] = {{"τ", "tau"}, {"σ", "sigma"}, {"λ", "l"}, {"π", "pi"},
                 {"α", "alpha"}, {"ε", "eps"}};
    size_t k = 0;
    while (*in && k + 1 < cap) {
        const char *rep = NULL;
        size_t skip = 1;
        if ((unsigned char)*in >= 0x80) {
            rep = "?";
            for (size_t g = 0; g < sizeof greek / sizeof greek[0]; g++)
                if (!strncmp(in, greek[g].utf8, strlen(greek[g].utf8))) {
                    rep = greek[g].ascii;
                    skip = strlen(greek[g].utf8);
                    break;
                }
            if (rep[0] == '?') /* skip the rest of an unknown sequence */
                while ((unsigned char)in[skip] >= 0x80 && (unsigned char)in[skip] < 0xC0)
                    skip++;
        }
        if (rep) {
            size_t n = strlen(rep);
            if (k + n >= cap)
                break;
            memcpy(out + k, rep, n);
            k += n;
        } else {
            out[k++] = *in;
        }
        in += skip;
    }
    out[k] = '\0';
}

static void caption(struct ui_state *st, const char *text)
{
    if (st->ascii) {
        char t[UI_MESSAGE_MAX];
        ascii_caption(text, t, sizeof t);
        ui_state_message(st, 0, "%s", t);
    } else {
        ui_state_message(st, 0, "%s", text);
    }
    st->caption = 1;
}

/* Sends only what differs from what the engine was last asked for, so a
 * preset starts as few epochs as it can; the initial condition is always
 * sent, since it restarts the trajectory there. */
static void apply_panel(struct ui_state *st, const struct panel *p, const char *what)
{
    int ramped = st->ramp_on || st->ramp_sent > 0; /* a ramp moved sigma */
    if (st->ramp_on) {
        send_x(st, ENGINE_SET_RAMP, 0, 0, 0);
        st->ramp_on = 0;
    }
    if (st->want.p.alpha != p->alpha)
        send_x(st, ENGINE_SET_ALPHA, p->alpha, 0, 0);
    if (ramped || st->want.sigma != p->sigma)
        send_x(st, ENGINE_SET_SIGMA, p->sigma, 0, 0);
    send_x(st, ENGINE_SET_IC, p->ic[0], p->ic[1], p->ic[2]); /* restarts there */
    send_x(st, ENGINE_CLEAR, 0, 0, 0);
    if (st->want.speed != p->speed)
        send_x(st, ENGINE_SET_SPEED, p->speed, 0, 0);
    if (st->want.paused)
        send_x(st, ENGINE_RESUME, 0, 0, 0);
    int v = ui_view_find(p->view);
    if (v >= 0) {
        st->focus = v;
        st->maximised = 1;
        caption(st, p->caption);
    } else {
        char t[UI_MESSAGE_MAX];
        snprintf(t, sizeof t, "%s: this build has no '%s' view (parameters set)", what, p->view);
        caption(st, t);
    }
}

int ui_preset_apply(struct ui_state *st, int fig, int panel)
{
    const struct figure *f = figure_of(fig);
    if (!f)
        return -1;
    panel %= f->npanels;
    if (panel < 0)
        panel += f->npanels;
    char what[16];
    snprintf(what, sizeof what, "Fig. %d", fig);
    apply_panel(st, &f->p[panel], what);
    st->preset_fig = fig;
    st->preset_panel = panel;
    return 0;
}

int ui_tour_length(void)
{
    int total = N_ANSWERS;
    for (int i = 0; i < N_FIGURES; i++)
        total += figures[i].npanels;
    return total;
}

/* The tour: every panel of every figure, in order, then the answers. */
static void tour_step(struct ui_state *st)
{
    int total = ui_tour_length();
    int k = st->tour % total, i = 0;
    while (i < N_FIGURES && k >= figures[i].npanels) {
        k -= figures[i].npanels;
        i++;
    }
    if (i < N_FIGURES) {
        ui_preset_apply(st, figures[i].fig, k);
    } else {
        apply_panel(st, &answers[k], "tour");
        st->preset_fig = 0;
    }
    char t[UI_MESSAGE_MAX + 40]; /* "tour N/M  " (two ints) + the caption */
    snprintf(t, sizeof t, "tour %d/%d  %s", st->tour % total + 1, total, st->message);
    ui_state_message(st, 0, "%.*s", UI_MESSAGE_MAX - 1, t);
    st->caption = 1;
    st->tour++;
}

static void figure_key(struct ui_state *st, int fig)
{
    int panel = st->preset_fig == fig ? st->preset_panel + 1 : 0;
    ui_preset_apply(st, fig, panel);
}

/* The engine ramps per impact (deterministic); a ramp given in seconds
 * becomes a rate per impact at the pace in force: the paced speed, or
 * the measured impacts per second when flat out. */
static double ramp_rate_for(const struct ui_state *st, const struct engine_view *ev,
                            double from, double ceil_, double seconds)
{
    double pace = st->want.speed > 0 ? st->want.speed : ev && ev->status.ips > 0 ? ev->status.ips : 1e6;
    double rate = (ceil_ - from) / (seconds * pace);
    if (!(rate > 0))
        rate = ENGINE_RAMP_RATE;
    return rate > ENGINE_RAMP_RATE_MAX ? ENGINE_RAMP_RATE_MAX : rate;
}

static void ramp_start(struct ui_state *st, const struct engine_view *ev)
{
    double ceil_ = st->ramp_ceiling > 0 ? st->ramp_ceiling : UI_RAMP_CEILING;
    double from = ev ? ev->status.sigma : st->want.sigma;
    double seconds = st->ramp_seconds > 0 ? st->ramp_seconds : UI_RAMP_SECONDS;
    double rate = st->ramp_rate > 0 ? st->ramp_rate : ramp_rate_for(st, ev, from, ceil_, seconds);
    send_x(st, ENGINE_SET_RAMP, rate, ceil_, 0);
    st->ramp_on = 1;
    st->ramp_sent++;
    const char *sg = st->ascii ? "sigma" : "σ";
    if (from >= ceil_)
        ui_state_message(st, 1, "%s ramp: %s %.4g is already at the ceiling %.4g (:ramp 60s CEIL)",
                         sg, sg, from, ceil_);
    else if (st->ramp_rate > 0)
        ui_state_message(st, 0, "%s ramp: +%.3g per impact from %.4g up to %.4g (S again: stop)",
                         sg, rate, from, ceil_);
    else
        ui_state_message(st, 0, "%s ramp: %.4g to %.4g in %.0f s (+%.3g per impact; S again: stop)",
                         sg, from, ceil_, seconds, rate);
}

static void ramp_stop(struct ui_state *st, const struct engine_view *ev)
{
    send_x(st, ENGINE_SET_RAMP, 0, 0, 0);
    st->ramp_on = 0;
    if (ev)
        ui_state_message(st, 0, "sigma ramp stopped at sigma %.4g", ev->status.sigma);
    else
        ui_state_message(st, 0, "sigma ramp stopped");
}

enum ui_result ui_presets_key(struct ui_state *st, const struct engine_view *ev, int key)
{
    if (st->prompt_active || st->help)
        return UI_PASS;
    /* the engine has seen every ramp start and none runs: the ramp ended
     * (ceiling, a manual sigma, a new epoch) */
    if (st->ramp_on && ev && ev->status.ramp_starts >= st->ramp_sent && !ev->status.ramp_active)
        st->ramp_on = 0;
    /* sigma nudges during or after a ramp start from the ramp's sigma */
    if ((key == '+' || key == '=' || key == '-') && ev && ev->status.ramp_starts > 0 &&
        ev->status.ramp_epoch == ev->status.epoch)
        st->want.sigma = ev->status.sigma;
    if (st->caption) {
        st->caption = 0;
        st->message[0] = '\0';
    }
    if (st->fig_prefix) {
        st->fig_prefix = 0;
        if (key >= '0' + UI_PRESET_FIRST && key <= '0' + UI_PRESET_LAST) {
            figure_key(st, key - '0');
            return UI_RELAYOUT;
        }
        if (key == UI_KEY_ESC)
            return UI_REDRAW;
        ui_state_message(st, 1, "g: a figure number %d..%d", UI_PRESET_FIRST, UI_PRESET_LAST);
        return UI_REDRAW;
    }
    if (key >= UI_KEY_FN(UI_PRESET_FIRST) && key <= UI_KEY_FN(UI_PRESET_LAST)) {
        figure_key(st, key - UI_KEY_FN_BASE);
        return UI_RELAYOUT;
    }
    switch (key) {
    case UI_FIG_PREFIX:
        st->fig_prefix = 1;
        ui_state_message(st, 0, "figure: 2..8 (Esc: cancel)");
        return UI_REDRAW;
    case UI_TOUR_KEY:
        tour_step(st);
        return UI_RELAYOUT;
    case UI_RAMP_KEY:
        if (st->ramp_on || (ev && ev->status.ramp_active))
            ramp_stop(st, ev);
        else
            ramp_start(st, ev);
        return UI_REDRAW;
    default:
        return UI_PASS;
    }
}

static int num(const char *s, double *out)
{
    char *end;
    double x = strtod(s, &end);
    if (end == s || *end || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

int ui_presets_prompt_ramp(struct ui_state *st, char **args, int nargs, char *err, size_t cap)
{
    if (nargs == 1 && !strcmp(args[0], "off")) {
        struct engine_cmd c = {.kind = ENGINE_SET_RAMP};
        ui_state_send(st, &c);
        st->ramp_on = 0;
        return 0;
    }
    if (nargs > 2) {
        snprintf(err, cap, ":ramp takes SECONDSs [CEILING], RATE [CEILING] or off");
        return -1;
    }
    double ceil_ = st->ramp_ceiling > 0 ? st->ramp_ceiling : UI_RAMP_CEILING;
    if (nargs == 2 && (num(args[1], &ceil_) || !(ceil_ > 0 && ceil_ < 1))) {
        snprintf(err, cap, ":ramp '%s': ceiling in (0, 1)", args[1]);
        return -1;
    }
    double rate = 0, seconds = 0;
    size_t len = nargs >= 1 ? strlen(args[0]) : 0;
    if (len > 1 && args[0][len - 1] == 's') { /* a duration: 60s */
        char t[64];
        snprintf(t, sizeof t, "%.*s", (int)(len - 1), args[0]);
        if (num(t, &seconds) || !(seconds >= 1 && seconds <= 86400)) {
            snprintf(err, cap, ":ramp '%s': a duration from 1s to 86400s", args[0]);
            return -1;
        }
    } else if (nargs >= 1 && (num(args[0], &rate) || !(rate > 0 && rate <= ENGINE_RAMP_RATE_MAX))) {
        snprintf(err, cap, ":ramp '%s': a duration like 60s, or a rate per impact in (0, %g]",
                 args[0], ENGINE_RAMP_RATE_MAX);
        return -1;
    }
    st->ramp_rate = rate;        /* 0: by duration */
    st->ramp_seconds = seconds;  /* 0: the default duration */
    st->ramp_ceiling = ceil_;
    st->ramp_on = 0;
    ramp_start(st, NULL);
    return 0;
}
