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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"
#include "cli.h"
#include "engine.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

enum {
    OPT_SIZE = CLI_OPT_FIRST_FREE,
    OPT_OUT,
    OPT_IMPACTS,
    OPT_ASCII,
    OPT_THEME,
    OPT_DEPTH,
    OPT_THREADS,
    OPT_KEYS,
    OPT_HELP
};

#define SNAP_DEFAULT_IMPACTS 20000
#define SNAP_MAX_DIM 1000

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rattle snapshot VIEW --out FILE [--size WxH] [--impacts N] [options]\n\n"
            "Renders VIEW headless, as the explorer draws it on a W x H terminal, after N\n"
            "impacts; deterministic for a seed.  VIEW is one of: dashboard");
    for (int i = 0; i < ui_view_count; i++)
        fprintf(f, " %s", ui_view_table[i]->name);
    fprintf(f,
            "\n\nOptions:\n"
            "  --out FILE      output; format by extension: .txt, .ans (ANSI colours), .svg\n"
            "  --size WxH      terminal size in cells (default 120x40, up to %dx%d)\n"
            "  --impacts N     impacts before the picture (default %d)\n"
            "  --ascii         ASCII only (no braille, no Unicode)\n"
            "  --theme T       dark (default) or light\n"
            "  --depth D       colours: 256 (default), 8 or none\n"
            "  --threads N     worker threads for background views (0 = one per core)\n"
            "  --keys KEYS     keys pressed before the picture, as typed; <Up> <Down>\n"
            "                  <Left> <Right> <Enter> <Esc> <Tab> <lt> name special keys,\n"
            "                  e.g. 'x---<Enter>' (engine commands have no effect here)\n"
            "  --help          this text\n" CLI_COMMON_HELP,
            SNAP_MAX_DIM, SNAP_MAX_DIM, SNAP_DEFAULT_IMPACTS);
}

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

static int parse_size(const char *cmd, const char *arg, int *w, int *h)
{
    char *end = 0;
    long a = strtol(arg, &end, 10);
    if (end == arg || (*end != 'x' && *end != 'X'))
        return cli_bad(cmd, "--size '%s': expected WxH, e.g. 120x40", arg);
    const char *s = end + 1;
    long b = strtol(s, &end, 10);
    if (end == s || *end != '\0')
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
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"size", required_argument, 0, OPT_SIZE},
        {"out", required_argument, 0, OPT_OUT},
        {"impacts", required_argument, 0, OPT_IMPACTS},
        {"ascii", no_argument, 0, OPT_ASCII},
        {"theme", required_argument, 0, OPT_THEME},
        {"depth", required_argument, 0, OPT_DEPTH},
        {"threads", required_argument, 0, OPT_THREADS},
        {"keys", required_argument, 0, OPT_KEYS},
        {"help", no_argument, 0, OPT_HELP},
        {0, 0, 0, 0},
    };
    struct cli_common cc;
    cli_common_defaults(&cc);
    struct ui_options uo;
    ui_options_default(&uo);
    int w = 120, h = 40;
    const char *out = 0, *view = 0, *keys = 0;
    long long impacts = SNAP_DEFAULT_IMPACTS;
    int depth = 256;
    int opt;
    opterr = 0;
    while ((opt = getopt_long(argc, argv, "+", longopts, 0)) != -1 || optind < argc) {
        if (opt == -1) { /* a positional word: the view */
            if (view)
                return cli_stray_argument(cmd, argv[optind]);
            view = argv[optind++];
            continue;
        }
        int rc = cli_common_option(cmd, &cc, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1)
            continue;
        long long x;
        switch (opt) {
        case OPT_SIZE:
            if (parse_size(cmd, optarg, &w, &h))
                return 2;
            break;
        case OPT_OUT:
            out = optarg;
            break;
        case OPT_IMPACTS:
            if (cli_parse_count(cmd, "impacts", optarg, 0, 100000000LL, &impacts))
                return 2;
            break;
        case OPT_ASCII:
            uo.ascii = 1;
            break;
        case OPT_THEME:
            if (!strcmp(optarg, "light"))
                uo.light = 1;
            else if (!strcmp(optarg, "dark"))
                uo.light = 0;
            else
                return cli_bad(cmd, "--theme '%s': unknown theme (allowed: dark, light)", optarg);
            break;
        case OPT_DEPTH:
            if (!strcmp(optarg, "256"))
                depth = 256;
            else if (!strcmp(optarg, "8"))
                depth = 8;
            else if (!strcmp(optarg, "none") || !strcmp(optarg, "0"))
                depth = 0;
            else
                return cli_bad(cmd, "--depth '%s': unknown depth (allowed: 256, 8, none)", optarg);
            break;
        case OPT_THREADS:
            if (cli_parse_count(cmd, "threads", optarg, 0, 256, &x))
                return 2;
            uo.threads = (int)x;
            break;
        case OPT_KEYS:
            keys = optarg;
            break;
        case OPT_HELP:
            usage(stdout);
            return 0;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (!view)
        return cli_bad(cmd, "missing VIEW (dashboard or a view name; see rattle snapshot --help)");
    if (strcmp(view, "dashboard") && ui_view_find(view) < 0)
        return cli_bad(cmd, "unknown view '%s' (see rattle snapshot --help)", view);
    if (!out)
        return cli_bad(cmd, "missing --out FILE (.txt, .ans or .svg)");
    int fmt = canvas_format_from_path(out);
    if (fmt < 0)
        return cli_bad(cmd, "--out '%s': unknown format (allowed: .txt, .ans, .svg)", out);

    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.p = cc.p;
    cfg.sigma = cc.sigma;
    cfg.seed = cc.seed;
    cfg.s0 = cc.s0;
    cfg.v0 = cc.v0;
    cfg.tau0 = cc.tau0;
    cfg.paused = 1;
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
    int rc = canvas_export_path(c, out, (enum canvas_format)fmt);
    if (rc)
        perror("rattle snapshot: writing the output");
    canvas_free(c);
    ui_free(u);
    engine_view_free(&ev);
    return rc ? 1 : 0;
}
