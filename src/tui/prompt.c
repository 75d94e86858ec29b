/* prompt.c: the `:` command line of the explorer (include/tui.h).
 *
 * Grammar: one word, then its numbers, separated by blanks:
 *   alpha A    0 <= A <= 1e6        beta B     0 < B <= 1000
 *   gamma G    |G| <= 1e6           r R        0 < R < 1
 *   sigma S    0 <= S < 1           seed N     0 .. 2^64-1
 *   ic S0 V0 TAU0   -1 <= S0 <= 0   speed X|max   X >= 1 impacts/s
 *   transient N   0 .. 1e9 impacts of each epoch kept out of the statistics
 *   view NAME  pause  resume  reset  clear  quit
 *   witness FILE   a `rattle orbit` CSV (e.g. D/witness-A-B.csv of `rattle
 *                  safe --witness-dir D`): row 0 the start, rows 1.. the
 *                  alpha_eff flown, sent as a scripted noise sequence
 *                  (engine_script); exact word, at most WIT_MAX_ROWS rows
 * The ranges are the command line's (src/cli/common.c).  Bad input is
 * reported in one line and nothing is applied.  Words may be shortened to
 * any unique prefix of at least 1 letter ("a 1.95", "sig 0.01"). */
#include "tui.h"
#include "tui_presets.h"
#include "tui_view.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_WORDS = 6 };
#define WIT_MAX_ROWS 100000 /* rows of a :witness file (a witness has a few hundred) */

/* The list of the last :witness, borrowed by st->script until the loop has
 * sent it (engine_script copies it); replaced by the next :witness. */
static double *wit_list;

/* :witness FILE: the start state and the alpha_eff of rows 1.. into
 * st->script_start / st->script.  0, or -1 with err. */
static int witness_file(struct ui_state *st, const char *path, char *err, size_t cap)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, cap, ":witness '%s': cannot open it (allowed: a readable orbit CSV)", path);
        return -1;
    }
    char line[512];
    if (!fgets(line, sizeof line, f) || strcmp(line, "n,tau,tau_mod,v,wall,alpha_eff,stuck\n")) {
        fclose(f);
        snprintf(err, cap, ":witness '%s': not a rattle orbit CSV (allowed: the header "
                 "n,tau,tau_mod,v,wall,alpha_eff,stuck)", path);
        return -1;
    }
    double *list = malloc(sizeof(double) * WIT_MAX_ROWS);
    struct map_state x0 = {0};
    long long row = 0;
    int bad = 0;
    while (!bad && fgets(line, sizeof line, f)) {
        long long n;
        double tau, ph, v, a;
        int wall, stuck;
        if (row > WIT_MAX_ROWS || sscanf(line, "%lld,%lf,%lf,%lf,%d,%lf,%d", &n, &tau, &ph, &v,
                                          &wall, &a, &stuck) != 7 || n != row || !isfinite(ph) ||
            !(ph >= 0 && ph < MODEL_TWO_PI) || !isfinite(v) || !isfinite(tau) || !(a > 0) ||
            !isfinite(a) || (wall != 0 && wall != -1)) {
            bad = 1;
            break;
        }
        if (row == 0)
            x0 = (struct map_state){.phase = ph, .periods = llround((tau - ph) / MODEL_TWO_PI),
                                    .s = wall, .v = v};
        else
            list[row - 1] = a;
        row++;
    }
    fclose(f);
    if (bad || row < 2) {
        free(list);
        snprintf(err, cap, ":witness '%s': %s (allowed: rows 0..N, N <= %d, of the orbit CSV)",
                 path, bad ? "bad row" : "no flights", WIT_MAX_ROWS);
        return -1;
    }
    free(wit_list);
    wit_list = list;
    st->script_start = x0;
    st->script = wit_list;
    st->script_n = (int)(row - 1);
    ui_state_message(st, 0, "witness %s: %d scripted impacts, then sigma as set", path,
                     st->script_n);
    return 0;
}

static const char *const verbs[] = {"alpha", "beta",  "gamma", "r",     "sigma",  "seed",
                                    "ic",    "speed", "view",  "pause", "resume", "reset",
                                    "clear", "quit",  "transient"};
enum { N_VERBS = sizeof verbs / sizeof verbs[0] };

/* Exact match first ("r" is not a prefix of "reset" here), then a unique
 * prefix.  Returns the index or -1 (-2 when ambiguous). */
static int find_verb(const char *w)
{
    size_t n = strlen(w);
    for (int i = 0; i < N_VERBS; i++)
        if (!strcmp(w, verbs[i]))
            return i;
    int found = -1;
    for (int i = 0; i < N_VERBS; i++)
        if (!strncmp(w, verbs[i], n)) {
            if (found >= 0)
                return -2;
            found = i;
        }
    return found;
}

static int parse_num(const char *s, double *out)
{
    char *end = 0;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

static int parse_u64(const char *s, uint64_t *out)
{
    if (!isdigit((unsigned char)s[0]))
        return -1;
    char *end = 0;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 10);
    if (*end != '\0' || errno)
        return -1;
    *out = (uint64_t)x;
    return 0;
}

static int split(char *line, char *words[MAX_WORDS])
{
    int n = 0;
    for (char *p = line; *p;) {
        while (*p && isspace((unsigned char)*p))
            p++;
        if (!*p)
            break;
        if (n == MAX_WORDS)
            return MAX_WORDS + 1;
        words[n++] = p;
        while (*p && !isspace((unsigned char)*p))
            p++;
        if (*p)
            *p++ = '\0';
    }
    return n;
}

/* One value with its range; the message names the word and the range. */
static int value(const char *verb, const char *arg, double lo, double hi, int lo_open,
                 int hi_open, const char *allowed, double *out, char *err, size_t cap)
{
    double x;
    if (parse_num(arg, &x)) {
        snprintf(err, cap, ":%s '%s': not a number (allowed: %s)", verb, arg, allowed);
        return -1;
    }
    if ((lo_open ? !(x > lo) : !(x >= lo)) || (hi_open ? !(x < hi) : !(x <= hi))) {
        snprintf(err, cap, ":%s '%s': out of range (allowed: %s)", verb, arg, allowed);
        return -1;
    }
    *out = x;
    return 0;
}

/* The verbs' indices in verbs[]. */
enum {
    V_ALPHA, V_BETA, V_GAMMA, V_R, V_SIGMA, V_SEED, V_IC, V_SPEED, V_VIEW,
    V_PAUSE, V_RESUME, V_RESET, V_CLEAR, V_QUIT, V_TRANSIENT
};
_Static_assert(V_TRANSIENT + 1 == N_VERBS, "the verb indices follow verbs[]");

/* The verb's index, or -1 with err naming the word (ambiguous or
 * unknown). */
static int lookup_verb(const char *word, char *err, size_t cap)
{
    int v = find_verb(word);
    if (v == -2) {
        snprintf(err, cap, ":%s: ambiguous (alpha beta gamma r sigma seed ic speed view ...)",
                 word);
        return -1;
    }
    if (v < 0) {
        snprintf(err, cap,
                 ":%s: unknown command (alpha beta gamma r sigma seed ic speed transient view "
                 "pause resume reset clear quit)",
                 word);
        return -1;
    }
    return v;
}

/* 0 if verb v has nvals values after it, else -1 with err saying what it
 * takes. */
static int check_arity(int v, int nvals, char *err, size_t cap)
{
    const char *verb = verbs[v];
    static const int nargs[N_VERBS] = {1, 1, 1, 1, 1, 1, 3, 1, 1, 0, 0, 0, 0, 0, 1};
    if (nvals == nargs[v])
        return 0;
    if (nargs[v] == 0)
        snprintf(err, cap, ":%s takes no value", verb);
    else if (nargs[v] == 3)
        snprintf(err, cap, ":ic needs three numbers: s0 v0 tau0 (e.g. :ic -0.5 0.3 1.0)");
    else
        snprintf(err, cap, ":%s needs one value (e.g. :%s %s)", verb, verb,
                 v == V_SEED ? "7" : v == V_SPEED ? "max" : v == V_VIEW ? "timeseries"
                                 : v == V_TRANSIENT ? "5000" : "1.985");
    return -1;
}

/* The parameters set by one number: its range (the command line's) and
 * the engine command, indexed by verb (V_ALPHA .. V_SIGMA). */
static const struct {
    double lo, hi;
    int lo_open, hi_open;
    const char *allowed;
    enum engine_cmd_kind kind;
} scalars[V_SIGMA + 1] = {
    [V_ALPHA] = {0, 1e6, 0, 0, "0 <= alpha <= 1e6", ENGINE_SET_ALPHA},
    [V_BETA] = {0, 1e3, 1, 0, "0 < beta <= 1000", ENGINE_SET_BETA},
    [V_GAMMA] = {-1e6, 1e6, 0, 0, "-1e6 <= gamma <= 1e6", ENGINE_SET_GAMMA},
    [V_R] = {0, 1, 1, 1, "0 < r < 1", ENGINE_SET_R},
    [V_SIGMA] = {0, 1, 0, 1, "0 <= sigma < 1", ENGINE_SET_SIGMA},
};

static int scalar_cmd(int v, const char *arg, struct engine_cmd *c, char *err, size_t cap)
{
    double x = 0;
    if (value(verbs[v], arg, scalars[v].lo, scalars[v].hi, scalars[v].lo_open,
              scalars[v].hi_open, scalars[v].allowed, &x, err, cap))
        return -1;
    c->kind = scalars[v].kind;
    c->x[0] = x;
    return 0;
}

static int ic_cmd(char *const w[], struct engine_cmd *c, char *err, size_t cap)
{
    double s0, v0, t0;
    if (value("ic s0", w[1], -1, 0, 0, 0, "-1 <= s0 <= 0", &s0, err, cap) ||
        value("ic v0", w[2], -1e6, 1e6, 0, 0, "-1e6 <= v0 <= 1e6", &v0, err, cap) ||
        value("ic tau0", w[3], -1e9, 1e9, 0, 0, "-1e9 <= tau0 <= 1e9", &t0, err, cap))
        return -1;
    c->kind = ENGINE_SET_IC;
    c->x[0] = s0;
    c->x[1] = v0;
    c->x[2] = t0;
    return 0;
}

/* :speed X, with "max" and "0" for the engine's top speed. */
static int speed_cmd(const char *arg, struct engine_cmd *c, char *err, size_t cap)
{
    c->kind = ENGINE_SET_SPEED;
    if (!strcmp(arg, "max") || !strcmp(arg, "0")) {
        c->x[0] = ENGINE_SPEED_MAX;
        return 0;
    }
    double x = 0;
    if (value(verbs[V_SPEED], arg, 1, 1e9, 0, 0, "1 to 1e9 impacts per second, or max", &x, err,
              cap))
        return -1;
    c->x[0] = x;
    return 0;
}

static int transient_cmd(const char *arg, struct engine_cmd *c, char *err, size_t cap)
{
    if (parse_u64(arg, &c->u) || c->u > ENGINE_TRANSIENT_MAX) {
        snprintf(err, cap, ":transient '%s': %s (allowed: 0 to 1000000000)", arg,
                 parse_u64(arg, &c->u) ? "not a whole number" : "out of range");
        return -1;
    }
    c->kind = ENGINE_SET_TRANSIENT;
    return 0;
}

/* :view NAME: focuses and maximises that view; 0, or -1 with err listing
 * the views. */
static int view_cmd(struct ui_state *st, const char *name, char *err, size_t cap)
{
    int idx = ui_view_find(name);
    if (idx < 0) {
        char names[160] = "";
        for (int i = 0; i < ui_view_count; i++) {
            size_t len = strlen(names);
            snprintf(names + len, sizeof names - len, "%s%s", i ? " " : "",
                     ui_view_table[i]->name);
        }
        snprintf(err, cap, ":view '%s': no such view (%s)", name, names);
        return -1;
    }
    st->focus = idx;
    st->maximised = 1;
    return 0;
}

/* The engine command of verb v (not :view or :quit) with its values w[1..];
 * 0, or -1 with err. */
static int engine_cmd_of(int v, char *const w[], struct engine_cmd *c, char *err, size_t cap)
{
    switch (v) {
    case V_SEED:
        if (parse_u64(w[1], &c->u)) {
            snprintf(err, cap, ":seed '%s': not a whole number (allowed: 0 to 2^64-1)", w[1]);
            return -1;
        }
        c->kind = ENGINE_SET_SEED;
        return 0;
    case V_IC: return ic_cmd(w, c, err, cap);
    case V_SPEED: return speed_cmd(w[1], c, err, cap);
    case V_PAUSE: c->kind = ENGINE_PAUSE; return 0;
    case V_RESUME: c->kind = ENGINE_RESUME; return 0;
    case V_RESET: c->kind = ENGINE_RESET; return 0;
    case V_CLEAR: c->kind = ENGINE_CLEAR; return 0;
    case V_TRANSIENT: return transient_cmd(w[1], c, err, cap);
    default: return scalar_cmd(v, w[1], c, err, cap);
    }
}

int ui_prompt_parse(struct ui_state *st, const char *line, char *err, size_t cap)
{
    char buf[UI_PROMPT_MAX + 1];
    char *w[MAX_WORDS];
    snprintf(buf, sizeof buf, "%s", line ? line : "");
    int n = split(buf, w);
    if (n == 0)
        return 0; /* empty line: nothing to do */
    if (n > MAX_WORDS) {
        snprintf(err, cap, ":%s: too many words", w[0]);
        return -1;
    }
    if (!strcmp(w[0], "ramp")) /* sigma ramp (tui_presets.h) */
        return ui_presets_prompt_ramp(st, w + 1, n - 1, err, cap);
    if (!strcmp(w[0], "witness")) {
        if (n != 2) {
            snprintf(err, cap, ":witness: needs one FILE (a rattle orbit CSV)");
            return -1;
        }
        return witness_file(st, w[1], err, cap);
    }
    int v = lookup_verb(w[0], err, cap);
    if (v < 0 || check_arity(v, n - 1, err, cap))
        return -1;
    if (v == V_VIEW)
        return view_cmd(st, w[1], err, cap);
    if (v == V_QUIT)
        return 1;
    struct engine_cmd c = {0};
    if (engine_cmd_of(v, w, &c, err, cap))
        return -1;
    if (ui_state_send(st, &c)) {
        snprintf(err, cap, "too many commands queued; try again");
        return -1;
    }
    return 0;
}
