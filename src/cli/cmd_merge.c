/* cmd_merge.c: `rattle merge TILE...`, joining basin tiles (rattle basin
 * --tile K/N) into exactly the outputs of a single run. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "basin.h"
#include "basin_files.h"
#include "cli.h"
#include "xalloc.h"

static const char *const CMD = "merge";

struct merge_args {
    const char *out, *csv;
    int json, quiet;
    long long box;
};

#define A(f) offsetof(struct merge_args, f)
static const struct cli_opt opts[] = {
    {"out", CLI_OUTPUT, A(out), "FILE", 0,
     "image, .pgm grey per label / .ppm one colour per attractor", .flags = CLI_NO_STDOUT},
    {"csv", CLI_OUTPUT, A(csv), "FILE", 0, "per cell: v0,tau0,label,impacts (- for stdout)", .flags = 0},
    {"json", CLI_FLAG, A(json), 0, 0, "summary on stdout (the default when nothing else is asked)", .flags = 0},
    {"box", CLI_COUNT, A(box), "N", "5", "basin-entropy box side in cells", .lo = 1,
     .hi = BASIN_MAX_SIDE},
    {"quiet", CLI_FLAG, A(quiet), 0, 0, "accepted for symmetry with rattle basin", .flags = 0},
    {0},
};
#undef A

const struct cli_command cli_cmd_merge = {
    .name = "merge",
    .summary = "join basin tiles into one map",
    .synopsis = "TILE... [options]",
    .description =
        "Joins the tile files of one basin grid (rattle basin --tile K/N --out TILE)\n"
        "into the outputs a single run would have written, byte for byte (the JSON\n"
        "\"seconds\" is the sum over the tiles).  The tiles must agree on the grid,\n"
        "the parameters and the attractors, and cover the grid exactly once.  Every\n"
        "value of a tile is checked with the rules of the command line that wrote it.\n",
    .opts = opts,
    .size = sizeof(struct merge_args),
    .operands_max = -1,
    .operands = "TILE...",
    .examples = "  rattle merge tile-*.txt --out basin.ppm --csv basin.csv --json > basin.json\n",
    .main = cli_merge_main,
};

/* 0 when a and b are tiles of the same grid and run. */
static int same_run(const struct basin_map *a, const struct basin_map *b, const char **what)
{
    const struct basin_spec *s = &a->spec, *t = &b->spec;
    if (s->width != t->width || s->height != t->height || s->v0_lo != t->v0_lo ||
        s->v0_hi != t->v0_hi || s->tau0_lo != t->tau0_lo || s->tau0_hi != t->tau0_hi ||
        s->s0 != t->s0) {
        *what = "grid";
        return -1;
    }
    const struct basin_meta *m = &a->meta, *n = &b->meta;
    if (m->p.alpha != n->p.alpha || m->p.beta != n->p.beta || m->p.gamma != n->p.gamma ||
        m->p.r != n->p.r || s->max_impacts != t->max_impacts ||
        m->attr_samples != n->attr_samples || m->attr_seed != n->attr_seed) {
        *what = "parameters";
        return -1;
    }
    if (m->nattr != n->nattr) {
        *what = "attractors";
        return -1;
    }
    for (int k = 0; k < m->nattr; k++)
        if (strcmp(m->attr_label[k], n->attr_label[k]) || strcmp(m->attr_id[k], n->attr_id[k])) {
            *what = "attractors";
            return -1;
        }
    return 0;
}


/* Checks of the outputs against the tiles; 0 or 2 after the message. */
static int check_outputs(const struct merge_args *a, char *const *files, int nfiles, int *json)
{
    const char *out = a->out, *csv = a->csv;
    if (nfiles == 0)
        return cli_bad(CMD, "no tile files given (see rattle merge --help)");
    for (int f = 0; f < nfiles; f++)
        if (outfile_same(out, files[f]) || outfile_same(csv, files[f]))
            return cli_bad(CMD, "--%s '%s': is the tile '%s' (allowed: an output apart from "
                           "the tiles)", outfile_same(out, files[f]) ? "out" : "csv",
                           outfile_same(out, files[f]) ? out : csv, files[f]);
    if (out && basin_image_format(out) < 0)
        return cli_bad(CMD, "--out '%s': unknown image format (allowed: .pgm or .ppm)", out);
    *json = a->json;
    if (csv && *json && strcmp(csv, "-") == 0)
        return cli_bad(CMD, "--csv - and --json both want stdout (choose one)");
    if (!out && !csv)
        *json = 1;
    return 0;
}

/* Reads every tile into tiles[] (*nread of them) and checks that they are
 * of one run and cover its grid once; 0 or 2 after the message. */
static int read_tiles(char *const *files, int nfiles, struct basin_map *tiles, int *nread)
{
    char err[512];
    int *tk = xcalloc((size_t)nfiles, sizeof *tk);
    int n0 = 0, rc = 0;
    for (int f = 0; f < nfiles && !rc; f++) {
        FILE *fp = fopen(files[f], "r");
        if (!fp) {
            rc = cli_bad(CMD, "cannot read '%s': %s", files[f], strerror(errno));
            break;
        }
        int k, n;
        int bad = basin_tile_read(fp, &tiles[f], &k, &n, err, sizeof err);
        fclose(fp);
        if (bad) {
            rc = cli_bad(CMD, "'%s': not a valid tile: %s", files[f], err);
            break;
        }
        ++*nread;
        tk[f] = k;
        const char *what;
        if (f == 0)
            n0 = n;
        else if (n != n0)
            rc = cli_bad(CMD, "'%s' is a tile of %d, '%s' of %d", files[f], n, files[0], n0);
        else if (same_run(&tiles[0], &tiles[f], &what) != 0)
            rc = cli_bad(CMD, "'%s' and '%s' differ in their %s", files[0], files[f], what);
        for (int g = 0; g < f && !rc; g++)
            if (tk[g] == k)
                rc = cli_bad(CMD, "tile %d/%d given twice ('%s' and '%s')", k, n, files[g],
                             files[f]);
    }
    for (int k = 1; k <= n0 && !rc; k++) {
        int found = 0;
        for (int f = 0; f < nfiles; f++)
            found |= tk[f] == k;
        if (!found)
            rc = cli_bad(CMD, "tile %d/%d is missing", k, n0);
    }
    free(tk);
    return rc;
}

/* The tiles joined into one map, written to the outputs; 0, 1 or 2. */
static int write_merged(const struct merge_args *a, int json, const struct basin_map *tiles,
                        int nfiles)
{
    char err[512];
    const struct basin_spec *spec = &tiles[0].spec;
    /* the stop signals are held while the temporaries exist: they act
     * once the files are whole (or removed) */
    cli_sig_hold();
    struct basin_outputs outs = {.image = a->out, .csv = a->csv, .json = json};
    if (basin_outputs_open(&outs, err, sizeof err) != 0) {
        cli_sig_release();
        return cli_bad(CMD, "%s", err);
    }
    struct basin_map map;
    basin_map_alloc(&map, spec, 0, spec->height);
    map.meta = tiles[0].meta;
    map.seconds = 0;
    size_t W = (size_t)spec->width;
    for (int f = 0; f < nfiles; f++) {
        const struct basin_map *t = &tiles[f];
        memcpy(map.code + (size_t)t->row0 * W, t->code, (size_t)t->rows * W);
        memcpy(map.impacts + (size_t)t->row0 * W, t->impacts,
               (size_t)t->rows * W * sizeof *t->impacts);
        map.seconds += t->seconds;
    }
    int status = 0;
    if (basin_outputs_write(&outs, &map, (int)a->box, err, sizeof err) != 0) {
        fprintf(stderr, "rattle %s: %s\n", CMD, err);
        status = 1;
    }
    basin_map_free(&map);
    cli_sig_release();
    return status;
}

int cli_merge_main(int argc, char **argv)
{
    struct merge_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_merge, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    char *const *files = pr.operands;
    int nfiles = pr.noperands, json = 0, nread = 0;
    if (check_outputs(&a, files, nfiles, &json))
        return 2;
    struct basin_map *tiles = xcalloc((size_t)nfiles, sizeof *tiles);
    int status = read_tiles(files, nfiles, tiles, &nread);
    if (status == 0) {
        const struct basin_spec *spec = &tiles[0].spec;
        if (cli_given(&cli_cmd_merge, &pr, "box") && (a.box > spec->width || a.box > spec->height))
            status = cli_bad(CMD, "--box %lld: larger than the grid (allowed: 1 .. %d)", a.box,
                             spec->width < spec->height ? spec->width : spec->height);
        else
            status = write_merged(&a, json, tiles, nfiles);
    }
    for (int f = 0; f < nread; f++)
        basin_map_free(&tiles[f]);
    free(tiles);
    return cli_finish(CMD, status);
}
