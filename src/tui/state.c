/* state.c: what the user asked for, the global keys and the speed ladder
 * (include/tui.h).  Pure: no curses, no engine calls; keys only queue
 * engine commands on the state, which the loop sends. */
#include "tui.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void ui_options_default(struct ui_options *o)
{
    memset(o, 0, sizeof *o);
    o->fps = 20;
    o->depth = -1;
    o->mouse = 1;
    o->snapshot_dir = ".";
    o->max_rate_kb = UI_DEFAULT_RATE_KB;
}

/* Rounds a nudged value to 1e-9 so repeated steps do not accumulate binary
 * noise (1.985 + 0.001 shows as 1.986, not 1.9859999999999998). */
static double tidy(double x)
{
    double y = round(x * 1e9) / 1e9;
    return fabs(y - x) < 1e-10 ? y : x;
}

void ui_want_apply(struct ui_want *w, const struct engine_cmd *cmd)
{
    switch (cmd->kind) {
    case ENGINE_SET_ALPHA: w->p.alpha = cmd->x[0]; break;
    case ENGINE_SET_BETA: w->p.beta = cmd->x[0]; break;
    case ENGINE_SET_GAMMA: w->p.gamma = cmd->x[0]; break;
    case ENGINE_SET_R: w->p.r = cmd->x[0]; break;
    case ENGINE_SET_SIGMA: w->sigma = cmd->x[0]; break;
    case ENGINE_SET_SEED: w->seed = cmd->u; break;
    case ENGINE_SET_IC:
        w->s0 = cmd->x[0];
        w->v0 = cmd->x[1];
        w->tau0 = cmd->x[2];
        break;
    case ENGINE_PAUSE: w->paused = 1; break;
    case ENGINE_RESUME: w->paused = 0; break;
    case ENGINE_TOGGLE_PAUSE: w->paused = !w->paused; break;
    case ENGINE_STEP: w->paused = 1; break;
    case ENGINE_SET_SPEED: w->speed = cmd->x[0]; break;
    case ENGINE_RESET:
    case ENGINE_CLEAR:
    case ENGINE_QUIT:
    default: /* commands that change nothing the UI tracks */
        break;
    }
}

/* ------------------------------------------------------------ speed */

/* Impacts per second, slow crawl (watch each impact) to fast; past the
 * last rung is flat out. */
static const double speed_ladder[] = {1,    2,    5,    10,    20,    50,    100,
                                      200,  500,  1e3,  2e3,   5e3,   1e4,   2e4,
                                      5e4,  1e5,  2e5,  5e5,   1e6};
enum { N_SPEED = sizeof speed_ladder / sizeof speed_ladder[0] };

static int is_max(double s) { return !(s > 0); }

double ui_speed_slower(double speed)
{
    if (is_max(speed))
        return speed_ladder[N_SPEED - 1];
    for (int i = N_SPEED - 1; i >= 0; i--)
        if (speed_ladder[i] < speed * (1 - 1e-9))
            return speed_ladder[i];
    return speed_ladder[0];
}

double ui_speed_faster(double speed)
{
    if (is_max(speed))
        return ENGINE_SPEED_MAX;
    for (int i = 0; i < N_SPEED; i++)
        if (speed_ladder[i] > speed * (1 + 1e-9))
            return speed_ladder[i];
    return ENGINE_SPEED_MAX;
}

void ui_speed_format(double speed, char *buf, size_t cap)
{
    if (is_max(speed))
        snprintf(buf, cap, "max");
    else if (speed >= 1e6)
        snprintf(buf, cap, "%gM/s", speed / 1e6);
    else if (speed >= 1e3)
        snprintf(buf, cap, "%gk/s", speed / 1e3);
    else
        snprintf(buf, cap, "%g/s", speed);
}

/* ------------------------------------------------------------ state */

void ui_state_init(struct ui_state *st, const struct engine_config *cfg, int ascii)
{
    memset(st, 0, sizeof *st);
    st->want.p = cfg->p;
    st->want.sigma = cfg->sigma;
    st->want.seed = cfg->seed;
    st->want.s0 = cfg->s0;
    st->want.v0 = cfg->v0;
    st->want.tau0 = cfg->tau0;
    st->want.speed = cfg->speed;
    st->want.paused = cfg->paused;
    st->ascii = ascii;
}

int ui_state_send(struct ui_state *st, const struct engine_cmd *cmd)
{
    if (st->ncmds >= UI_CMDQ)
        return -1;
    st->cmds[st->ncmds++] = *cmd;
    ui_want_apply(&st->want, cmd);
    return 0;
}

void ui_state_message(struct ui_state *st, int error, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->message, sizeof st->message, fmt, ap);
    va_end(ap);
    st->message_error = error;
}

void ui_drop_commands(struct ui *u)
{
    ui_get_state(u)->ncmds = 0;
    ui_get_state(u)->script = 0;
}

static void send_x(struct ui_state *st, enum engine_cmd_kind k, double x)
{
    struct engine_cmd c = {.kind = k};
    c.x[0] = x;
    ui_state_send(st, &c);
}

static void send_kind(struct ui_state *st, enum engine_cmd_kind k)
{
    struct engine_cmd c = {.kind = k};
    ui_state_send(st, &c);
}

static void send_ic(struct ui_state *st, double s0, double v0, double tau0)
{
    struct engine_cmd c = {.kind = ENGINE_SET_IC};
    c.x[0] = s0;
    c.x[1] = v0;
    c.x[2] = tau0;
    ui_state_send(st, &c);
}

/* Phase kept in [0, 2 pi) for the IC nudges. */
static double wrap_phase(double t)
{
    t = fmod(t, MODEL_TWO_PI);
    if (t < 0)
        t += MODEL_TWO_PI;
    return tidy(t);
}

static void nudge_alpha(struct ui_state *st, double d)
{
    double a = tidy(st->want.p.alpha + d);
    if (a < 0)
        a = 0;
    send_x(st, ENGINE_SET_ALPHA, a);
}

static void nudge_sigma(struct ui_state *st, double d)
{
    double s = tidy(st->want.sigma + d);
    if (s < 0)
        s = 0;
    if (s > 0.999)
        s = 0.999;
    send_x(st, ENGINE_SET_SIGMA, s);
}

/* A new seed: a splitmix-style scramble of the old one, so `n` twice from
 * the same start gives the same sequence (reproducible sessions). */
static uint64_t next_seed(uint64_t s)
{
    uint64_t z = s + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return z % 1000000u; /* short enough to read off the status line */
}

static enum ui_result prompt_key(struct ui_state *st, int key)
{
    if (key == UI_KEY_ESC) {
        st->prompt_active = 0;
        st->prompt_len = 0;
        st->prompt[0] = '\0';
        return UI_REDRAW;
    }
    if (key == UI_KEY_ENTER || key == '\r') {
        char err[UI_MESSAGE_MAX];
        char line[UI_PROMPT_MAX + 1];
        memcpy(line, st->prompt, sizeof line);
        st->prompt_active = 0;
        st->prompt_len = 0;
        st->prompt[0] = '\0';
        int rc = ui_prompt_parse(st, line, err, sizeof err);
        if (rc < 0) {
            ui_state_message(st, 1, "%s", err);
            return UI_REDRAW;
        }
        if (rc == 1)
            return UI_QUIT;
        if (line[0])
            ui_state_message(st, 0, ":%s", line);
        return UI_RELAYOUT;
    }
    if (key == UI_KEY_BACKSPACE || key == 8) {
        if (st->prompt_len > 0)
            st->prompt[--st->prompt_len] = '\0';
        else
            st->prompt_active = 0;
        return UI_REDRAW;
    }
    if (key >= 32 && key < 127 && st->prompt_len < UI_PROMPT_MAX) {
        st->prompt[st->prompt_len++] = (char)key;
        st->prompt[st->prompt_len] = '\0';
        return UI_REDRAW;
    }
    return UI_HANDLED; /* anything else is swallowed while typing */
}

enum ui_result ui_state_key(struct ui_state *st, int key, int nviews)
{
    if (st->prompt_active)
        return prompt_key(st, key);
    if (st->help) {
        /* any key closes the help; q still quits */
        st->help = 0;
        if (key == 'q')
            return UI_QUIT;
        return UI_REDRAW;
    }
    switch (key) {
    case 'q':
        return UI_QUIT;
    case '[': nudge_alpha(st, -UI_ALPHA_FINE); return UI_REDRAW;
    case ']': nudge_alpha(st, UI_ALPHA_FINE); return UI_REDRAW;
    case '{': nudge_alpha(st, -UI_ALPHA_COARSE); return UI_REDRAW;
    case '}': nudge_alpha(st, UI_ALPHA_COARSE); return UI_REDRAW;
    case '-': nudge_sigma(st, -UI_SIGMA_STEP); return UI_REDRAW;
    case '+':
    case '=': nudge_sigma(st, UI_SIGMA_STEP); return UI_REDRAW;
    case ':':
        st->prompt_active = 1;
        st->prompt_len = 0;
        st->prompt[0] = '\0';
        return UI_REDRAW;
    case UI_KEY_UP:
        send_ic(st, st->want.s0, tidy(st->want.v0 + UI_IC_V_STEP), st->want.tau0);
        return UI_REDRAW;
    case UI_KEY_DOWN:
        send_ic(st, st->want.s0, tidy(st->want.v0 - UI_IC_V_STEP), st->want.tau0);
        return UI_REDRAW;
    case UI_KEY_RIGHT:
        send_ic(st, st->want.s0, st->want.v0, wrap_phase(st->want.tau0 + UI_IC_TAU_STEP));
        return UI_REDRAW;
    case UI_KEY_LEFT:
        send_ic(st, st->want.s0, st->want.v0, wrap_phase(st->want.tau0 - UI_IC_TAU_STEP));
        return UI_REDRAW;
    case ' ':
        send_kind(st, ENGINE_TOGGLE_PAUSE);
        return UI_REDRAW;
    case '.':
        send_kind(st, ENGINE_STEP);
        return UI_REDRAW;
    case 'r':
        send_kind(st, ENGINE_RESET);
        ui_state_message(st, 0, "reset to the initial condition");
        return UI_REDRAW;
    case 'c':
        send_kind(st, ENGINE_CLEAR);
        ui_state_message(st, 0, "plots cleared");
        return UI_REDRAW;
    case 'n': {
        struct engine_cmd c = {.kind = ENGINE_SET_SEED, .u = next_seed(st->want.seed)};
        ui_state_send(st, &c);
        ui_state_message(st, 0, "seed %llu", (unsigned long long)c.u);
        return UI_REDRAW;
    }
    case '<':
        send_x(st, ENGINE_SET_SPEED, ui_speed_slower(st->want.speed));
        return UI_REDRAW;
    case '>':
        send_x(st, ENGINE_SET_SPEED, ui_speed_faster(st->want.speed));
        return UI_REDRAW;
    case UI_KEY_TAB:
        if (nviews > 0)
            st->focus = (st->focus + 1) % nviews;
        return UI_RELAYOUT;
    case UI_KEY_BTAB:
        if (nviews > 0)
            st->focus = (st->focus + nviews - 1) % nviews;
        return UI_RELAYOUT;
    case 'z':
        st->maximised = !st->maximised;
        return UI_RELAYOUT;
    case 'p':
        st->snapshot_request = 1;
        return UI_REDRAW;
    case '?':
    case UI_KEY_F1:
        st->help = 1;
        return UI_REDRAW;
    case UI_KEY_ESC:
        if (st->message[0]) {
            st->message[0] = '\0';
            return UI_REDRAW;
        }
        return UI_HANDLED;
    case UI_KEY_RESIZE:
        return UI_RELAYOUT;
    default:
        return UI_PASS;
    }
}
