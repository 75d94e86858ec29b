/* cmd_basin.c: `rattle basin`, the basin map on the section s = s0 (or one
 * tile of it); the job is src/jobs/basin.c, the files basin_files.c. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "basin_files.h"
#include "cli.h"
#include "cli_progress.h"
#include "jobs.h"
#include "xalloc.h"

static const char *const CMD = "basin";

struct basin_args {
    struct cli_common c;
    long long width, height, max_impacts, attr_samples, box, threads;
    double v0[2], tau0[2];
    const char *out, *csv;
    int json, quiet, tile[2];
    int exact, memo;
};

/* "K/N" with 1 <= K <= N. */
static int parse_tile(const char *cmd, const char *arg, void *dst)
{
    int *kn = dst;
    const char *slash = strchr(arg, '/');
    char left[24];
    long long a = 0, b = 0;
    size_t l = slash ? (size_t)(slash - arg) : 0;
    int ok = slash && l > 0 && l < sizeof left;
    if (ok) {
        memcpy(left, arg, l);
        left[l] = 0;
        ok = cli_num_count(left, 0, BASIN_MAX_SIDE, &a) == 0 &&
             cli_num_count(slash + 1, 0, BASIN_MAX_SIDE, &b) == 0;
        if (!ok && left[0] >= '0' && left[0] <= '9' && slash[1] >= '0' && slash[1] <= '9')
            return cli_bad(cmd, "--tile '%s': out of range (allowed: K/N with 1 <= K <= N <= "
                           "height)", arg);
    }
    if (!ok)
        return cli_bad(cmd, "--tile '%s': not K/N (allowed: K/N with 1 <= K <= N)", arg);
    if (b < 1 || a < 1 || a > b)
        return cli_bad(cmd, "--tile '%s': out of range (allowed: K/N with 1 <= K <= N <= height)",
                       arg);
    kn[0] = (int)a;
    kn[1] = (int)b;
    return 0;
}

#define A(f) offsetof(struct basin_args, f)
static const struct cli_opt opts[] = {
    {"width", CLI_COUNT, A(width), "W", "600", "cells along v0", .lo = 1, .hi = BASIN_MAX_SIDE},
    {"height", CLI_COUNT, A(height), "H", "600", "cells along tau0; W*H <= 4e7", .lo = 1,
     .hi = BASIN_MAX_SIDE},
    {"v0", CLI_RANGE, A(v0), "LO:HI", "-3:3", "v0 range", .hi = 1e6},
    {"tau0", CLI_RANGE, A(tau0), "LO:HI", "0:6.283185307179586", "tau0 range", .hi = 1e9},
    {"max-impacts", CLI_COUNT, A(max_impacts), "N", "20000", "budget per cell", .lo = 1,
     .hi = BASIN_MAX_IMPACTS},
    {"attr-samples", CLI_COUNT, A(attr_samples), "N", "400",
     "samples of the attractor search (--seed seeds it)", .lo = 1, .hi = BASIN_MAX_ATTR_SAMPLES},
    {"out", CLI_OUTPUT, A(out), "FILE", 0,
     "image (.pgm grey per label, .ppm one colour per attractor), or the tile file",
     .flags = CLI_NO_STDOUT},
    {"csv", CLI_OUTPUT, A(csv), "FILE", 0, "per cell: v0,tau0,label,impacts (- for stdout)", .flags = 0},
    {"json", CLI_FLAG, A(json), 0, 0, "summary on stdout (the default when nothing else is asked)", .flags = 0},
    {"box", CLI_COUNT, A(box), "N", "5", "basin-entropy box side in cells, natural log", .lo = 1,
     .hi = BASIN_MAX_SIDE},
    {"tile", CLI_CUSTOM, A(tile), "K/N", 0,
     "compute only rows band K of N and write it to --out as a tile file (rattle merge joins "
     "them)", .allowed = "1 <= K <= N <= height", .parse = parse_tile},
    {"exact", CLI_FLAG, A(exact), 0, 0, "every cell run to its attractor (the default)", .flags = 0},
    {"memo", CLI_FLAG, A(memo), 0, 0,
     "stop a cell where its orbit crosses a known uniform coarser block (not exact: README; "
     "tiles stay exact)", .flags = 0},
    CLI_OPT_THREADS(A(threads)),
    CLI_OPT_QUIET(A(quiet)),
    {0},
};
#undef A

const struct cli_command cli_cmd_basin = {
    .name = "basin",
    .summary = "basin map on the section s = s0",
    .synopsis = "[options]",
    .description =
        "Basin map of the noiseless map on the section s = s0: each cell of a grid\n"
        "over (v0, tau0) is labelled by the attractor its orbit ends on (A, B, ...\n"
        "from the attractor search at the same parameters, run first), or other /\n"
        "chaotic / unresolved / failed, with the impacts it took.  Files are written\n"
        "whole or not at all; devices, FIFOs and - are written through.\n",
    .opts = opts,
    .common = CLI_COMMON_MODEL | CLI_C_SIGMA | CLI_C_SEED | CLI_C_S0,
    .common_off = offsetof(struct basin_args, c),
    .size = sizeof(struct basin_args),
    .notes = "--sigma must be 0 (basins are noiseless); --s0 is the section.\n",
    .examples = "  rattle basin --width 300 --height 300 --out basin.ppm --json\n"
                "  rattle basin --tile 2/16 --out tile-2.txt --quiet\n",
    .main = cli_basin_main,
};

/* Checks of the combination; 0 or 2 after the message. */
static int check_args(const struct basin_args *a, int box_given, struct basin_spec *spec,
                      int *row0, int *rows, int *json)
{
    if (a->c.sigma != 0)
        return cli_bad(CMD, "--sigma: basins are computed without noise (allowed: 0)");
    if (a->exact && a->memo)
        return cli_bad(CMD, "--exact and --memo: give one of them (allowed: --exact or --memo)");
    *spec = basin_default_spec();
    spec->width = (int)a->width;
    spec->height = (int)a->height;
    spec->v0_lo = a->v0[0];
    spec->v0_hi = a->v0[1];
    spec->tau0_lo = a->tau0[0];
    spec->tau0_hi = a->tau0[1];
    spec->max_impacts = (int)a->max_impacts;
    spec->s0 = a->c.s0;
    if ((long long)spec->width * spec->height > BASIN_MAX_CELLS)
        return cli_bad(CMD, "--width %d --height %d: too many cells (allowed: W*H <= 4e7)",
                       spec->width, spec->height);
    const char *why;
    if (basin_spec_check(spec, &why) != 0)
        return cli_bad(CMD, "bad grid: %s", why);
    if (model_params_check(&a->c.p, &why) != 0)
        return cli_bad(CMD, "bad parameters: %s", why);
    int tile_k = a->tile[0], tile_n = a->tile[1];
    *row0 = 0;
    *rows = spec->height;
    *json = a->json;
    if (tile_n) {
        if (tile_n > spec->height)
            return cli_bad(CMD, "--tile %d/%d: more tiles than rows (allowed: N <= height %d)",
                           tile_k, tile_n, spec->height);
        basin_tile_rows(spec->height, tile_k, tile_n, row0, rows);
        if (!a->out)
            return cli_bad(CMD, "--tile needs --out FILE for the tile file");
        if (a->csv || a->json)
            return cli_bad(CMD, "--tile writes a tile file only: drop --csv/--json and use rattle merge");
        return 0;
    }
    if (a->out && basin_image_format(a->out) < 0)
        return cli_bad(CMD, "--out '%s': unknown image format (allowed: .pgm or .ppm)", a->out);
    /* the default box on a grid smaller than it: entropy null */
    if (box_given && (a->box > spec->width || a->box > spec->height)) {
        return cli_bad(CMD, "--box %lld: larger than the grid (allowed: 1 .. %d)", a->box,
                           spec->width < spec->height ? spec->width : spec->height);
    }
    if (a->csv && a->json && strcmp(a->csv, "-") == 0)
        return cli_bad(CMD, "--csv - and --json both want stdout (choose one)");
    if (!a->out && !a->csv)
        *json = 1;
    return 0;
}

static void cancel_job(void *ctx)
{
    basin_job_cancel(ctx);
}

/* Runs the attractor search and the job; the map in *map.  0, 1 after a
 * message, or 128 + the signal that stopped it. */
static int compute(const struct basin_args *a, const struct basin_spec *spec, int row0,
                   int rows, struct basin_map *map)
{
    double t0 = jobs_now();
    struct attr_config acfg = attr_default_config();
    acfg.samples = (int)a->attr_samples;
    acfg.s0 = spec->s0;
    acfg.vmin = spec->v0_lo;
    acfg.vmax = spec->v0_hi;
    acfg.seed = a->c.seed;
    acfg.max_impacts = spec->max_impacts;
    struct attr_set *set = xcalloc(1, sizeof *set);
    struct basin_job *job = 0;
    struct basin_meta meta;
    if (attr_find(&a->c.p, &acfg, set) == 0) {
        job = basin_job_new(set, spec, row0, rows, 0, 0);
        if (job)
            basin_job_set_memo(job, a->memo && !a->tile[1]); /* a tile's lattice is its band's */
        basin_meta_from_set(&meta, set);
    }
    free(set);
    if (!job) {
        cli_bad(CMD, "the attractor search failed for these parameters");
        return 1;
    }
    char label[64];
    if (a->tile[1])
        snprintf(label, sizeof label, "basin tile %d/%d", a->tile[0], a->tile[1]);
    else
        snprintf(label, sizeof label, "basin");
    struct cli_progress prog;
    cli_progress_init(&prog, label, a->quiet);
    struct job_sink sink = {cli_progress_report, &prog};
    cli_sig_catch(cancel_job, job);
    int rc = basin_job_run(job, (int)a->threads, &sink);
    int sig = cli_sig_uncatch();
    cli_progress_done(&prog);
    if (rc != 0 || sig) {
        basin_job_free(job);
        fprintf(stderr, "rattle %s: interrupted; no output written\n", CMD);
        return 128 + (sig ? sig : 2);
    }
    basin_job_map(job, map);
    basin_job_free(job);
    map->meta = meta;
    map->seconds = jobs_now() - t0;
    return 0;
}

int cli_basin_main(int argc, char **argv)
{
    struct basin_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_basin, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct basin_spec spec;
    int row0 = 0, rows = 0, json = 0;
    if (check_args(&a, cli_given(&cli_cmd_basin, &pr, "box"), &spec, &row0, &rows, &json))
        return 2;

    /* the stop signals are held while temporaries exist outside the job (so
     * none is left behind) and cancel the job while it runs */
    cli_sig_hold();
    /* outputs first, so an unwritable path fails before any work */
    char err[512];
    int status = 0;
    int tile_n = a.tile[1];
    struct basin_outputs outs = {.image = tile_n ? 0 : a.out, .csv = a.csv, .json = json};
    struct outfile tile_o = {0};
    if (tile_n) {
        if (outfile_open(&tile_o, a.out) != 0) {
            status = cli_bad(CMD, "--out '%s': cannot write: %s", a.out, strerror(errno));
            goto release;
        }
    } else if (basin_outputs_open(&outs, err, sizeof err) != 0) {
        status = cli_bad(CMD, "%s", err);
        goto release;
    }
    struct basin_map map;
    status = compute(&a, &spec, row0, rows, &map);
    if (status != 0) {
        outfile_abort(&tile_o);
        basin_outputs_abort(&outs);
        goto release;
    }
    if (tile_n) {
        if (basin_tile_write(tile_o.f, &map, a.tile[0], tile_n) != 0 ||
            outfile_commit(&tile_o) != 0) {
            fprintf(stderr, "rattle %s: cannot write '%s': %s\n", CMD, a.out, strerror(errno));
            outfile_abort(&tile_o);
            status = 1;
        }
    } else if (basin_outputs_write(&outs, &map, (int)a.box, err, sizeof err) != 0) {
        fprintf(stderr, "rattle %s: %s\n", CMD, err);
        status = 1;
    }
    basin_map_free(&map);
release:
    /* a signal that came while writing acts now, on whole files */
    cli_sig_release();
    return cli_finish(CMD, status);
}
