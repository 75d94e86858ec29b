/* cmd_basin.c: `rattle basin`, the basin map on the section s = s0 (or one
 * tile of it); the job is src/jobs/basin.c, the files src/jobs/basin_io.c. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "cli.h"
#include "jobs.h"
#include "xalloc.h"

static const char *const CMD = "basin";

static void usage(void)
{
    printf("usage: rattle basin [options]\n"
           "Basin map of the noiseless map on the section s = s0: each cell of a grid\n"
           "over (v0, tau0) is labelled by the attractor its orbit ends on (A, B, ...\n"
           "from the attractor search at the same parameters, run first), or other /\n"
           "chaotic / unresolved / failed, with the impacts it took.\n\n"
           "Grid:\n"
           "  --width W         cells along v0 (600), 1 .. 20000\n"
           "  --height H        cells along tau0 (600), 1 .. 20000; W*H <= 4e7\n"
           "  --v0 LO:HI        v0 range (-3:3)\n"
           "  --tau0 LO:HI      tau0 range (0:6.283185307179586)\n"
           "  --s0 S            the section (-0.5), -1 <= s0 <= 0\n"
           "  --max-impacts N   budget per cell (20000)\n"
           "  --attr-samples N  samples of the attractor search (400); --seed seeds it (1)\n"
           "Output (files are written whole or not at all):\n"
           "  --out F.pgm|F.ppm image, grey per label / one colour per attractor\n"
           "  --csv FILE|-      per cell: v0,tau0,label,impacts\n"
           "  --json            summary on stdout (the default when nothing else is asked)\n"
           "  --box N           basin-entropy box side in cells (5), natural log\n"
           "  --tile K/N        compute only rows band K of N and write it to --out as a\n"
           "                    tile file; join tiles with rattle merge\n"
           "Run:\n"
           "  --threads N       worker threads (0 = one per core)\n"
           "  --quiet           no progress on stderr\n"
           "Model (defaults: the paper's): --alpha (1.985) --beta (0.1) --gamma (0.1)\n"
           "  --r (0.95); --sigma must be 0 (basins are noiseless).\n");
}

/* "K/N" with 1 <= K <= N. */
static int parse_tile(const char *arg, int *k, int *n)
{
    long long a = 0, b = 0;
    char *end;
    int ok = arg && arg[0] >= '0' && arg[0] <= '9';
    if (ok) {
        errno = 0;
        a = strtoll(arg, &end, 10);
        ok = *end == '/' && errno == 0 && end[1] >= '0' && end[1] <= '9';
        if (ok) {
            const char *s = end + 1;
            b = strtoll(s, &end, 10);
            ok = *end == '\0' && errno == 0;
        }
    }
    if (!ok)
        return cli_bad(CMD, "--tile '%s': not K/N (allowed: K/N with 1 <= K <= N)", arg ? arg : "");
    if (b < 1 || a < 1 || a > b || b > BASIN_MAX_SIDE)
        return cli_bad(CMD, "--tile '%s': out of range (allowed: K/N with 1 <= K <= N <= height)",
                       arg);
    *k = (int)a;
    *n = (int)b;
    return 0;
}

static struct basin_job *volatile g_job;

static void on_signal(int sig)
{
    (void)sig;
    struct basin_job *j = g_job;
    if (j)
        basin_job_cancel(j);
}

enum {
    OPT_WIDTH = CLI_OPT_FIRST_FREE, OPT_HEIGHT, OPT_MAX_IMPACTS, OPT_ATTR_SAMPLES, OPT_OUT,
    OPT_CSV, OPT_JSON, OPT_BOX, OPT_TILE, OPT_THREADS, OPT_QUIET, OPT_HELP
};

int cli_basin_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"width", required_argument, 0, OPT_WIDTH},
        {"height", required_argument, 0, OPT_HEIGHT},
        {"max-impacts", required_argument, 0, OPT_MAX_IMPACTS},
        {"attr-samples", required_argument, 0, OPT_ATTR_SAMPLES},
        {"out", required_argument, 0, OPT_OUT},
        {"csv", required_argument, 0, OPT_CSV},
        {"json", no_argument, 0, OPT_JSON},
        {"box", required_argument, 0, OPT_BOX},
        {"tile", required_argument, 0, OPT_TILE},
        {"threads", required_argument, 0, OPT_THREADS},
        {"quiet", no_argument, 0, OPT_QUIET},
        {"help", no_argument, 0, OPT_HELP},
        {0, 0, 0, 0},
    };
    struct cli_common com;
    cli_common_defaults(&com);
    struct basin_spec spec = basin_default_spec();
    struct attr_config acfg = attr_default_config();
    const char *out = 0, *csv = 0;
    int json = 0, quiet = 0, tile_k = 0, tile_n = 0, box_given = 0;
    long long box = BASIN_DEFAULT_BOX, threads = 0, x;
    int opt;
    while ((opt = getopt_long(argc, argv, ":", longopts, 0)) != -1) {
        int rc = 0;
        switch (opt) {
        case CLI_OPT_V0:
            rc = cli_parse_range(CMD, "v0", optarg, 1e6, &spec.v0_lo, &spec.v0_hi);
            break;
        case CLI_OPT_TAU0:
            rc = cli_parse_range(CMD, "tau0", optarg, 1e9, &spec.tau0_lo, &spec.tau0_hi);
            break;
        case OPT_WIDTH:
            rc = cli_parse_count(CMD, "width", optarg, 1, BASIN_MAX_SIDE, &x);
            spec.width = (int)x;
            break;
        case OPT_HEIGHT:
            rc = cli_parse_count(CMD, "height", optarg, 1, BASIN_MAX_SIDE, &x);
            spec.height = (int)x;
            break;
        case OPT_MAX_IMPACTS:
            rc = cli_parse_count(CMD, "max-impacts", optarg, 1, 100000000, &x);
            spec.max_impacts = (int)x;
            break;
        case OPT_ATTR_SAMPLES:
            rc = cli_parse_count(CMD, "attr-samples", optarg, 1, 1000000, &x);
            acfg.samples = (int)x;
            break;
        case OPT_OUT: out = optarg; break;
        case OPT_CSV: csv = optarg; break;
        case OPT_JSON: json = 1; break;
        case OPT_BOX:
            rc = cli_parse_count(CMD, "box", optarg, 1, BASIN_MAX_SIDE, &box);
            box_given = 1;
            break;
        case OPT_TILE: rc = parse_tile(optarg, &tile_k, &tile_n); break;
        case OPT_THREADS: rc = cli_parse_count(CMD, "threads", optarg, 0, 256, &threads); break;
        case OPT_QUIET: quiet = 1; break;
        case OPT_HELP: usage(); return 0;
        case '?':
        case ':': return cli_unknown_option(CMD, argc, argv);
        default: {
            int c = cli_common_option(CMD, &com, opt, optarg);
            if (c == 2)
                return 2;
            if (c == 0)
                return cli_unknown_option(CMD, argc, argv);
        }
        }
        if (rc)
            return 2;
    }
    if (optind < argc)
        return cli_stray_argument(CMD, argv[optind]);
    if (com.sigma != 0)
        return cli_bad(CMD, "--sigma: basins are computed without noise (allowed: 0)");
    spec.s0 = com.s0;
    if ((long long)spec.width * spec.height > BASIN_MAX_CELLS)
        return cli_bad(CMD, "--width %d --height %d: too many cells (allowed: W*H <= 4e7)",
                       spec.width, spec.height);
    const char *why;
    if (basin_spec_check(&spec, &why) != 0)
        return cli_bad(CMD, "bad grid: %s", why);
    if (model_params_check(&com.p, &why) != 0)
        return cli_bad(CMD, "bad parameters: %s", why);
    int row0 = 0, rows = spec.height;
    if (tile_n) {
        if (tile_n > spec.height)
            return cli_bad(CMD, "--tile %d/%d: more tiles than rows (allowed: N <= height %d)",
                           tile_k, tile_n, spec.height);
        basin_tile_rows(spec.height, tile_k, tile_n, &row0, &rows);
        if (!out)
            return cli_bad(CMD, "--tile needs --out FILE for the tile file");
        if (csv || json)
            return cli_bad(CMD, "--tile writes a tile file only: drop --csv/--json and use rattle merge");
        if (strcmp(out, "-") == 0)
            return cli_bad(CMD, "--out '-': a tile is written to a file");
    } else {
        if (out && basin_image_format(out) < 0)
            return cli_bad(CMD, "--out '%s': unknown image format (allowed: .pgm or .ppm)", out);
        if (out && strcmp(out, "-") == 0)
            return cli_bad(CMD, "--out '-': images are written to a file");
        /* the default box on a grid smaller than it: entropy null */
        if (box_given && (box > spec.width || box > spec.height))
            return cli_bad(CMD, "--box %lld: larger than the grid (allowed: 1 .. %d)", box,
                           spec.width < spec.height ? spec.width : spec.height);
        if (csv && json && strcmp(csv, "-") == 0)
            return cli_bad(CMD, "--csv - and --json both want stdout (choose one)");
        if (!out && !csv)
            json = 1;
    }

    /* Ctrl-C / SIGTERM: held while temporaries exist outside the job (so
     * no temporary is left by a signal), handled during the job (cancel,
     * clean up, status 130) */
    sigset_t stop, oldmask;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigprocmask(SIG_BLOCK, &stop, &oldmask);

    /* outputs first, so an unwritable path fails before any work */
    char err[512];
    int status = 0;
    struct basin_outputs outs = {.image = tile_n ? 0 : out, .csv = csv, .json = json};
    struct basin_out tile_o = {0};
    if (tile_n) {
        if (basin_out_open(&tile_o, out) != 0) {
            status = cli_bad(CMD, "cannot write '%s': %s", out, strerror(errno));
            goto unmask;
        }
    } else if (basin_outputs_open(&outs, err, sizeof err) != 0) {
        status = cli_bad(CMD, "%s", err);
        goto unmask;
    }

    double t0 = jobs_now();
    acfg.s0 = spec.s0;
    acfg.vmin = spec.v0_lo;
    acfg.vmax = spec.v0_hi;
    acfg.seed = com.seed;
    acfg.max_impacts = spec.max_impacts;
    struct attr_set *set = xcalloc(1, sizeof *set);
    struct basin_job *job = 0;
    struct basin_meta meta;
    if (attr_find(&com.p, &acfg, set) == 0) {
        job = basin_job_new(set, &spec, row0, rows, 0, 0);
        basin_meta_from_set(&meta, set);
    }
    free(set);
    if (!job) {
        basin_out_abort(&tile_o);
        basin_outputs_abort(&outs);
        status = cli_bad(CMD, "the attractor search failed for these parameters");
        goto unmask;
    }

    char label[64];
    if (tile_n)
        snprintf(label, sizeof label, "basin tile %d/%d", tile_k, tile_n);
    else
        snprintf(label, sizeof label, "basin");
    struct jobs_cli_progress prog;
    jobs_cli_progress_init(&prog, label, quiet);
    struct job_sink sink = {jobs_cli_progress_report, &prog};
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    g_job = job;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    sigprocmask(SIG_SETMASK, &oldmask, 0); /* a signal held so far cancels now */
    int rc = basin_job_run(job, (int)threads, &sink);
    sigprocmask(SIG_BLOCK, &stop, 0);
    sigaction(SIGINT, &old_int, 0);
    sigaction(SIGTERM, &old_term, 0);
    g_job = 0;
    jobs_cli_progress_done(&prog);
    if (rc != 0) {
        basin_job_free(job);
        basin_out_abort(&tile_o);
        basin_outputs_abort(&outs);
        fprintf(stderr, "rattle %s: interrupted; no output written\n", CMD);
        status = 130;
        goto unmask;
    }
    struct basin_map map;
    basin_job_map(job, &map);
    basin_job_free(job);
    map.meta = meta;
    map.seconds = jobs_now() - t0;

    if (tile_n) {
        if (basin_tile_write(tile_o.f, &map, tile_k, tile_n) != 0 || basin_out_commit(&tile_o) != 0) {
            fprintf(stderr, "rattle %s: cannot write '%s': %s\n", CMD, out, strerror(errno));
            basin_out_abort(&tile_o);
            status = 1;
        }
    } else if (basin_outputs_write(&outs, &map, (int)box, err, sizeof err) != 0) {
        fprintf(stderr, "rattle %s: %s\n", CMD, err);
        status = 1;
    }
    basin_map_free(&map);
unmask:
    /* a signal that came while writing acts now, on whole files */
    sigprocmask(SIG_SETMASK, &oldmask, 0);
    return status;
}
