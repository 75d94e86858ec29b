/* cmd_explore.c: `rattle [options]`: the ncurses explorer (src/tui/).
 * Parses the options, then hands over to ui_run.  --help prints the same
 * key list as the ? overlay (ui_help_line). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "engine.h"
#include "tui.h"

enum {
    OPT_ASCII = CLI_OPT_FIRST_FREE,
    OPT_THEME,
    OPT_FPS,
    OPT_FRAMES,
    OPT_DEPTH,
    OPT_THREADS,
    OPT_NO_MOUSE,
    OPT_SPEED,
    OPT_PAUSED,
    OPT_SNAPDIR,
    OPT_MAX_RATE,
    OPT_HELP
};

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rattle [options]   (or: rattle explore [options])\n\n"
            "The live explorer: an engine thread iterates the impact map while the screen\n"
            "shows the time series, impact section, phase portrait, Lyapunov exponents,\n"
            "bifurcation diagram, basins, uncertainty exponent, hop statistics and hop\n"
            "onset (views 1-9).  Starts on the paper's parameters.\n\n"
            "Options:\n"
            "  --ascii         ASCII only (also automatic when the locale is not UTF-8)\n"
            "  --theme T       dark (default) or light (projectors)\n"
            "  --fps N         frame rate cap, 1..120 (default 20)\n"
            "  --frames N      draw N frames, then exit 0 (tests, sanitizers)\n"
            "  --depth D       colours: auto (default), 256, 8 or none; NO_COLOR is honoured\n"
            "  --speed X       impacts per second, or max (default)\n"
            "  --paused        start paused\n"
            "  --threads N     worker threads for background views (0 = one per core)\n"
            "  --no-mouse      do not capture the mouse\n"
            "  --snapshot-dir D  where p writes rattle-snap-N.{txt,ans,svg} (default .)\n"
            "  --max-rate KB   cap on terminal output, KB/s (default 64; 0 = none): frames\n"
            "                  are delayed when the picture changes faster than that\n"
            "  --help          this text\n" CLI_COMMON_HELP "\n");
    int n = ui_help_count();
    for (int i = 0; i < n; i++)
        fprintf(f, "%s\n", ui_help_line(i));
}

int cli_explore_main(int argc, char **argv)
{
    const char *cmd = "explore";
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"ascii", no_argument, 0, OPT_ASCII},
        {"theme", required_argument, 0, OPT_THEME},
        {"fps", required_argument, 0, OPT_FPS},
        {"frames", required_argument, 0, OPT_FRAMES},
        {"depth", required_argument, 0, OPT_DEPTH},
        {"threads", required_argument, 0, OPT_THREADS},
        {"no-mouse", no_argument, 0, OPT_NO_MOUSE},
        {"speed", required_argument, 0, OPT_SPEED},
        {"paused", no_argument, 0, OPT_PAUSED},
        {"snapshot-dir", required_argument, 0, OPT_SNAPDIR},
        {"max-rate", required_argument, 0, OPT_MAX_RATE},
        {"help", no_argument, 0, OPT_HELP},
        {0, 0, 0, 0},
    };
    struct cli_common cc;
    cli_common_defaults(&cc);
    struct ui_options uo;
    ui_options_default(&uo);
    struct engine_config cfg;
    engine_default_config(&cfg);
    int opt;
    opterr = 0;
    while ((opt = getopt_long(argc, argv, "", longopts, 0)) != -1) {
        int rc = cli_common_option(cmd, &cc, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1)
            continue;
        long long x;
        double d;
        switch (opt) {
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
        case OPT_FPS:
            if (cli_parse_count(cmd, "fps", optarg, 1, 120, &x))
                return 2;
            uo.fps = (int)x;
            break;
        case OPT_FRAMES:
            if (cli_parse_count(cmd, "frames", optarg, 1, 1000000000LL, &x))
                return 2;
            uo.frames = x;
            break;
        case OPT_DEPTH:
            if (!strcmp(optarg, "auto"))
                uo.depth = -1;
            else if (!strcmp(optarg, "256"))
                uo.depth = 256;
            else if (!strcmp(optarg, "8"))
                uo.depth = 8;
            else if (!strcmp(optarg, "none") || !strcmp(optarg, "0"))
                uo.depth = 0;
            else
                return cli_bad(cmd, "--depth '%s': unknown depth (allowed: auto, 256, 8, none)",
                               optarg);
            break;
        case OPT_THREADS:
            if (cli_parse_count(cmd, "threads", optarg, 0, 256, &x))
                return 2;
            uo.threads = (int)x;
            break;
        case OPT_NO_MOUSE:
            uo.mouse = 0;
            break;
        case OPT_SPEED:
            if (!strcmp(optarg, "max")) {
                cfg.speed = ENGINE_SPEED_MAX;
            } else {
                if (cli_parse_double(cmd, "speed", optarg, 1, 1e9, 0, 0,
                                     "1 to 1e9 impacts per second, or max", &d))
                    return 2;
                cfg.speed = d;
            }
            break;
        case OPT_PAUSED:
            cfg.paused = 1;
            break;
        case OPT_SNAPDIR:
            uo.snapshot_dir = optarg;
            break;
        case OPT_MAX_RATE:
            if (cli_parse_double(cmd, "max-rate", optarg, 0, 1e6, 0, 0,
                                 "0 (no cap) to 1e6 KB/s", &d))
                return 2;
            uo.max_rate_kb = d;
            break;
        case OPT_HELP:
            usage(stdout);
            return 0;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);
    cfg.p = cc.p;
    cfg.sigma = cc.sigma;
    cfg.seed = cc.seed;
    cfg.s0 = cc.s0;
    cfg.v0 = cc.v0;
    cfg.tau0 = cc.tau0;
    const char *why = 0;
    if (model_params_check(&cfg.p, &why))
        return cli_bad(cmd, "bad parameters: %s", why ? why : "?");
    return ui_run(&cfg, &uo);
}
