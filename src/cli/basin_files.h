/* basin_files: basin maps to files and back (CLI-private; the map itself is
 * include/basin.h).  Used by `rattle basin` and `rattle merge`.
 *
 * Writers return 0, or -1 on an I/O error (errno set).  Images are binary
 * Netpbm, one pixel per cell, v0 to the right and tau0 upwards (the top
 * image row is the highest tau0): .pgm (P5) one grey level per code,
 * .ppm (P6) one colour per attractor (basin_code_grey / basin_code_rgb).
 * CSV: header "v0,tau0,label,impacts", one line per cell in storage order
 * (row 0 first), v0 and tau0 with 17 significant digits, label the code
 * name.
 */
#ifndef RATTLE_BASIN_FILES_H
#define RATTLE_BASIN_FILES_H

#include <stdio.h>

#include "basin.h"
#include "outfile.h"

/* Limits of the options that make a map (rattle basin), also applied to
 * the tiles read back. */
#define BASIN_MAX_IMPACTS 100000000   /* --max-impacts */
#define BASIN_MAX_ATTR_SAMPLES 1000000 /* --attr-samples */

int basin_code_grey(int code);
void basin_code_rgb(int code, unsigned char rgb[3]);
int basin_write_pgm(FILE *f, const struct basin_map *m);
int basin_write_ppm(FILE *f, const struct basin_map *m);
int basin_write_csv(FILE *f, const struct basin_map *m);

/* TILE FILE (text, version 1):
 *     rattle-basin-tile 1
 *     alpha A / beta B / gamma G / r R           one "key value" per line,
 *     width W / height H                          doubles with %.17g
 *     v0 LO HI / tau0 LO HI / s0 S
 *     max_impacts M / attr_samples N / attr_seed SEED
 *     attractors N, then N lines "attractor LABEL ID..." (ID = attr_id)
 *     tile K N / rows ROW0 ROWS / seconds T
 *     cells
 *     ROWS lines of WIDTH tokens "CODE:IMPACTS" separated by one space
 *     end
 * Tiles of one grid agree on every line before "tile".
 *
 * A tile is data from outside: basin_tile_read checks every value with the
 * rules of the command line that wrote it (the ranges of --alpha, --width,
 * --max-impacts ..., whole numbers where the option takes one, no blanks,
 * no junk), labels as the program writes them (A, B, ... in order, one or
 * two capital letters, no repeats), ids of the characters the program
 * writes, cell codes of the known attractors or the four other outcomes,
 * impacts in 0 .. 2^31-1.  It never converts an out-of-range number. */
int basin_tile_write(FILE *f, const struct basin_map *m, int k, int n);
/* Reads a tile into *m (allocated) and *k, *n.  Returns 0, or -1 with a
 * one-line reason in err (no trailing newline) and nothing allocated. */
int basin_tile_read(FILE *f, struct basin_map *m, int *k, int *n, char *err, size_t errlen);

/* Image format of an output path by its extension: 1 ".pgm", 2 ".ppm"
 * (case-insensitive), -1 anything else. */
int basin_image_format(const char *path);

/* The --json summary of a full map, one line:
 *   {"params":{"alpha":..,"beta":..,"gamma":..,"r":..,"max_impacts":M,
 *    "attr_samples":N,"attr_seed":S},
 *    "grid":{"width":W,"height":H,"v0":[lo,hi],"tau0":[lo,hi],"s0":..},
 *    "fractions":{"A":..,"B":..,...,"unresolved":..},
 *    "entropy":{"basin":Sb,"boundary":Sbb},"impacts":N,"seconds":T}
 * fractions: one key per attractor label (in label order), then "other",
 * "chaotic", "failed" only when some cell has that code, "unresolved"
 * always.  Entropy with boxes of box x box cells (null if none fits).
 * Numbers as cli_json_double writes them (shortest round trip). */
int basin_write_json(FILE *f, const struct basin_map *m, int box);

/* The outputs of a full map, shared by `rattle basin` and `rattle merge`:
 * image (path or NULL), csv (path, "-" or NULL), json (to stdout).  open
 * opens them (outfile.h: temporaries for regular files, so an unwritable
 * path fails before any work): 0, or -1 with a one-line reason in err.
 * write writes and commits all (0, or -1 with err; no temporary is left
 * behind on failure); abort removes the temporaries. */
struct basin_outputs {
    const char *image, *csv;
    int json;
    struct outfile img_o, csv_o;
};
int basin_outputs_open(struct basin_outputs *o, char *err, size_t errlen);
int basin_outputs_write(struct basin_outputs *o, const struct basin_map *m, int box,
                        char *err, size_t errlen);
void basin_outputs_abort(struct basin_outputs *o);

#endif
