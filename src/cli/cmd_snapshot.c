/* cmd_snapshot.c: `rattle snapshot VIEW --size WxH --out FILE`: one view
 * (or the dashboard) rendered headless, exactly as the explorer would draw
 * it on a W x H terminal, after N impacts of the trajectory.
 *
 * No terminal and no engine thread: the trajectory is run on this thread
 * by ui_feed_run (tui_feed.h), the same orbit, labels and Lyapunov
 * estimates the engine publishes, so the output is a deterministic
 * function of the options (same seed, same file).  Background views
 * (the bifurcation diagram) are run to completion first.  The format
 * follows the extension: .txt, .ans/.ansi, .svg.  The file is written
 * whole or not at all. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"
#include "cli.h"
#include "engine.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

#define SNAP_DEFAULT_IMPACTS "20000"
#define SNAP_MAX_DIM 1000

struct snapshot_args {
    struct cli_common c;
    int size[2];
    const char *out, *keys;
    long long impacts, threads, transient;
    int ascii, light, depth, format;
};

static int parse_size(const char *cmd, const char *arg, void *dst);

static const struct cli_choice snap_depths[] = {{"256", 256}, {"8", 8}, {"none", 0}, {"0", 0}, {0, 0}};
static const struct cli_choice snap_formats[] = {
    {"auto", -1}, {"txt", CANVAS_FMT_TXT}, {"ans", CANVAS_FMT_ANSI}, {"svg", CANVAS_FMT_SVG}, {0, 0}};

static void list_views(FILE *f)
{
    fputs("VIEW is one of: dashboard", f);
    for (int i = 0; i < ui_view_count; i++)
        fprintf(f, " %s", ui_view_table[i]->name);
    fputs("\n", f);
}

#define A(f) offsetof(struct snapshot_args, f)
static const struct cli_opt opts[] = {
    {"out", CLI_OUTPUT, A(out), "FILE", 0,
     "output, - for stdout; format by extension: .txt, .ans (ANSI colours), .svg", .flags = 0},
    {"format", CLI_CHOICE, A(format), "F", "auto",
     "the format whatever the extension (auto: by extension, txt for -)",
     .choices = snap_formats},
    {"size", CLI_CUSTOM, A(size), "WxH", "120x40", "terminal size in cells",
     .allowed = "1x1 to 1000x1000", .parse = parse_size},
    {"impacts", CLI_COUNT, A(impacts), "N", SNAP_DEFAULT_IMPACTS, "impacts before the picture",
     .lo = 0, .hi = 1e8},
    {"transient", CLI_COUNT, A(transient), "N", "1000",
     "impacts of each epoch kept out of the statistics (section, density, Lyapunov; 0: none)",
     .lo = 0, .hi = ENGINE_TRANSIENT_MAX},
    {"ascii", CLI_FLAG, A(ascii), 0, 0, "ASCII only (no braille, no Unicode)", .flags = 0},
    CLI_OPT_THEME(A(light), 0),
    {"depth", CLI_CHOICE, A(depth), "D", "256", "colours", .choices = snap_depths},
    CLI_OPT_THREADS(A(threads)),
    {"keys", CLI_STRING, A(keys), "KEYS", 0,
     "keys pressed before the picture, as typed; <Up> <Down> <Left> <Right> <Enter> <Esc> "
     "<Tab> <lt> name special keys, e.g. 'x---<Enter>' (engine commands have no effect here)", .flags = 0},
    {0},
};
#undef A

const struct cli_command cli_cmd_snapshot = {
    .name = "snapshot",
    .summary = "render a view headless to .txt/.ans/.svg",
    .synopsis = "VIEW --out FILE [--size WxH] [--impacts N] [options]",
    .description =
        "Renders VIEW headless, as the explorer draws it on a W x H terminal, after N\n"
        "impacts; deterministic for a seed.  A file is written whole or not at all;\n"
        "--out - writes to stdout.\n",
    .more = list_views,
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct snapshot_args, c),
    .size = sizeof(struct snapshot_args),
    .operands_max = 1,
    .operands = "VIEW",
    .examples = "  rattle snapshot dashboard --size 160x48 --sigma 0.01 --out shot.svg\n"
                "  rattle snapshot section --out - --ascii\n",
    .main = cli_snapshot_main,
};

/* The next key of a --keys string: a character, or <Name> for a special key
 * (an unknown <...> is the character '<'). */
static int next_key(const char **p)
{
    static const struct { const char *name; int key; } names[] = {
        {"<Up>", UI_KEY_UP},     {"<Down>", UI_KEY_DOWN}, {"<Left>", UI_KEY_LEFT},
        {"<Right>", UI_KEY_RIGHT}, {"<Enter>", UI_KEY_ENTER}, {"<Esc>", UI_KEY_ESC},
        {"<Tab>", UI_KEY_TAB},   {"<lt>", '<'},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        size_t n = strlen(names[i].name);
        if (!strncmp(*p, names[i].name, n)) {
            *p += n;
            return names[i].key;
        }
    }
    return (unsigned char)*(*p)++;
}

static int parse_size(const char *cmd, const char *arg, void *dst)
{
    int *w = (int *)dst, *h = w + 1;
    char *end = 0;
    if (!(*arg >= '0' && *arg <= '9'))
        return cli_bad(cmd, "--size '%s': expected WxH, e.g. 120x40", arg);
    long a = strtol(arg, &end, 10);
    if (end == arg || (*end != 'x' && *end != 'X'))
        return cli_bad(cmd, "--size '%s': expected WxH, e.g. 120x40", arg);
    const char *s = end + 1;
    long b = strtol(s, &end, 10);
    if (end == s || !(*s >= '0' && *s <= '9') || *end != '\0')
        return cli_bad(cmd, "--size '%s': expected WxH, e.g. 120x40", arg);
    if (a < 1 || b < 1 || a > SNAP_MAX_DIM || b > SNAP_MAX_DIM)
        return cli_bad(cmd, "--size '%s': out of range (allowed: 1x1 to %dx%d)", arg,
                       SNAP_MAX_DIM, SNAP_MAX_DIM);
    *w = (int)a;
    *h = (int)b;
    return 0;
}

int cli_snapshot_main(int argc, char **argv)
{
    const char *cmd = "snapshot";
    struct snapshot_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_snapshot, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct cli_common cc = a.c;
    struct ui_options uo;
    ui_options_default(&uo);
    uo.ascii = a.ascii;
    uo.light = a.light;
    uo.threads = (int)a.threads;
    int w = a.size[0], h = a.size[1], depth = a.depth;
    const char *out = a.out, *view = pr.noperands ? pr.operands[0] : 0, *keys = a.keys;
    long long impacts = a.impacts;
    if (!view)
        return cli_bad(cmd, "missing VIEW (dashboard or a view name; see rattle snapshot --help)");
    if (strcmp(view, "dashboard") && ui_view_find(view) < 0)
        return cli_bad(cmd, "unknown view '%s' (see rattle snapshot --help)", view);
    if (!out)
        return cli_bad(cmd, "missing --out FILE (.txt, .ans or .svg, or - for stdout)");
    int fmt = a.format;
    if (fmt < 0)
        fmt = strcmp(out, "-") ? canvas_format_from_path(out) : CANVAS_FMT_TXT;
    if (fmt < 0)
        return cli_bad(cmd, "--out '%s': unknown format (allowed: .txt, .ans, .svg, or --format)",
                       out);

    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.p = cc.p;
    cfg.sigma = cc.sigma;
    cfg.seed = cc.seed;
    cfg.s0 = cc.s0;
    cfg.v0 = cc.v0;
    cfg.tau0 = cc.tau0;
    cfg.paused = 1;
    cfg.transient = a.transient > 0 ? a.transient : -1; /* the engine's -1: none */
    const char *why = 0;
    if (model_params_check(&cfg.p, &why))
        return cli_bad(cmd, "bad parameters: %s", why ? why : "?");

    struct engine_view ev;
    engine_view_init(&ev, engine_ring_capacity(&cfg));
    const char *err = 0;
    if (ui_feed_run(&cfg, (uint64_t)impacts, &ev, &err)) {
        engine_view_free(&ev);
        return cli_bad(cmd, "%s", err ? err : "cannot run the orbit");
    }
    enum canvas_mode mode = uo.ascii ? CANVAS_ASCII : CANVAS_BRAILLE;
    struct ui *u = ui_create(&cfg, &uo, mode, (enum canvas_depth)depth, &ev);
    ui_select(u, view);
    struct canvas *c = canvas_create(w, h, mode);
    ui_render(u, c, w, h); /* starts background views at their drawn size */
    for (const char *k = keys; k && *k;) { /* --keys: each one as the explorer gets it */
        int key = next_key(&k);
        ui_key(u, key);
        ui_drop_commands(u); /* no engine to send them to */
        ui_render(u, c, w, h);
    }
    ui_finish_jobs(u);
    ui_render(u, c, w, h);
    int rc = cli_write_picture(cmd, "--out", c, out, fmt);
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
    return cli_finish(cmd, rc ? 1 : 0);
}
