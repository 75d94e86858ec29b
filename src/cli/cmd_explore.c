/* cmd_explore.c: `rattle [options]`: the ncurses explorer (src/tui/).
 * Parses the options (and the RATTLE_* environment), then hands over to
 * ui_run.  --help prints the same key list as the ? overlay (ui_help_line). */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "engine.h"
#include "tui.h"

struct explore_args {
    struct cli_common c;
    int ascii, light, depth, no_mouse, paused;
    long long fps, frames, threads, transient;
    int basin_grid; /* 0: the default; -1: none */
    const char *speed, *snapshot_dir;
    double max_rate;
};

static int parse_speed(const char *cmd, const char *arg, void *dst)
{
    if (!strcmp(arg, "max")) {
        *(const char **)dst = arg;
        return 0;
    }
    double d;
    if (cli_parse_double(cmd, "speed", arg, 1, 1e9, 0, 0, "1 to 1e9 impacts per second, or max",
                         &d))
        return 2;
    *(const char **)dst = arg;
    return 0;
}

/* --basin-grid: 0 (no grid) or 2 .. 4096 cells per side and wall */
#define BASIN_GRID_ALLOWED "0 (no grid) or 2 to 4096"
static int parse_basin_grid(const char *cmd, const char *arg, void *dst)
{
    long long n;
    if (cli_parse_count_allowed(cmd, "basin-grid", arg, 0, 4096, BASIN_GRID_ALLOWED, &n))
        return 2;
    if (n == 1)
        return cli_bad(cmd, "--basin-grid '%s': out of range (allowed: " BASIN_GRID_ALLOWED ")",
                       arg);
    *(int *)dst = n == 0 ? -1 : (int)n;
    return 0;
}

#define A(f) offsetof(struct explore_args, f)
static const struct cli_opt opts[] = {
    {"ascii", CLI_FLAG, A(ascii), 0, 0,
     "ASCII only (also automatic when the locale is not UTF-8)", .env = "RATTLE_ASCII"},
    CLI_OPT_THEME(A(light), "RATTLE_THEME"),
    {"fps", CLI_COUNT, A(fps), "N", "20", "frame rate cap", .lo = 1, .hi = 120,
     .env = "RATTLE_FPS"},
    {"frames", CLI_COUNT, A(frames), "N", 0, "draw N frames, then exit 0 (tests, sanitizers)",
     .lo = 1, .hi = 1e9},
    {"depth", CLI_CHOICE, A(depth), "D", "auto", "colours; NO_COLOR is honoured",
     .choices = cli_depth_choices},
    {"speed", CLI_CUSTOM, A(speed), "X", 0, "impacts per second, or max (flat out)",
     .allowed = "1 .. 1e9, or max", .parse = parse_speed},
    {"paused", CLI_FLAG, A(paused), 0, 0, "start paused", .flags = 0},
    {"transient", CLI_COUNT, A(transient), "N", "1000",
     "impacts of each epoch kept out of the statistics (section, density, Lyapunov; 0: none)",
     .lo = 0, .hi = ENGINE_TRANSIENT_MAX},
    {"basin-grid", CLI_CUSTOM, A(basin_grid), "N", "256",
     "cells per side of the background basin grid that labels every impact "
     "(2 x N x N cells, lowest priority; 0: none)",
     .allowed = BASIN_GRID_ALLOWED, .parse = parse_basin_grid},
    CLI_OPT_THREADS(A(threads)),
    {"no-mouse", CLI_FLAG, A(no_mouse), 0, 0, "do not capture the mouse", .flags = 0},
    {"snapshot-dir", CLI_DIR, A(snapshot_dir), "D", ".",
     "where p writes rattle-snap-N.{txt,ans,svg}", .allowed = "an existing writable directory"},
    {"max-rate", CLI_REAL, A(max_rate), "KB", "64",
     "cap on terminal output, KB/s (0 = none): frames are delayed when the picture changes "
     "faster than that", .lo = 0, .hi = 1e6, .allowed = "0 (no cap) to 1e6 KB/s"},
    {0},
};
#undef A

static void list_keys(FILE *f)
{
    int n = ui_help_count();
    fputc('\n', f);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s\n", ui_help_line(i));
}

const struct cli_command cli_cmd_explore = {
    .name = "explore",
    .summary = "the ncurses explorer (the default)",
    .synopsis = "[options]",
    .description =
        "The live explorer: an engine thread iterates the impact map while the screen\n"
        "shows the time series, impact section, phase portrait, Lyapunov exponents,\n"
        "bifurcation diagram, basins, uncertainty exponent, hop statistics and hop\n"
        "onset (views 1-9).  Starts on the paper's parameters.\n",
    .more = list_keys,
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct explore_args, c),
    .size = sizeof(struct explore_args),
    .exit_status = "0 ok; 1 the terminal could not be set up; 2 bad input; 128+N signal N.",
    .main = cli_explore_main,
};

int cli_explore_main(int argc, char **argv)
{
    const char *cmd = "explore";
    struct explore_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_explore, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct ui_options uo;
    ui_options_default(&uo);
    uo.ascii = a.ascii;
    uo.light = a.light;
    uo.fps = (int)a.fps;
    uo.frames = a.frames;
    uo.depth = a.depth;
    uo.threads = (int)a.threads;
    uo.mouse = !a.no_mouse;
    uo.snapshot_dir = a.snapshot_dir;
    uo.max_rate_kb = a.max_rate;
    struct engine_config cfg;
    engine_default_config(&cfg);
    if (a.speed)
        cfg.speed = strcmp(a.speed, "max") ? strtod(a.speed, 0) : ENGINE_SPEED_MAX;
    cfg.paused = a.paused;
    if (a.basin_grid)
        cfg.basin_grid = a.basin_grid;
    cfg.transient = a.transient > 0 ? a.transient : -1; /* the engine's -1: none */
    cfg.p = a.c.p;
    cfg.sigma = a.c.sigma;
    cfg.seed = a.c.seed;
    cfg.s0 = a.c.s0;
    cfg.v0 = a.c.v0;
    cfg.tau0 = a.c.tau0;
    const char *why = 0;
    if (model_params_check(&cfg.p, &why))
        return cli_bad(cmd, "bad parameters: %s", why ? why : "?");
    return ui_run(&cfg, &uo);
}
