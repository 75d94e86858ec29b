/* fuzz_tile.c: the basin tile parser (src/cli/basin_files.c) on any bytes.
 * A tile that parses must satisfy what the parser promises: every code an
 * attractor index or one of the four other outcomes, every impact count in
 * 0 .. 2^31-1, labels A, B, ... and the rows of tile K of N. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../src/cli/basin_files.h"
#include "fuzz.h"

const char *const fuzz_seeds[] = {
    "rattle-basin-tile 1\nalpha 1.9850000000000001\nbeta 0.10000000000000001\n"
    "gamma 0.10000000000000001\nr 0.94999999999999996\nwidth 3\nheight 2\nv0 -3 3\n"
    "tau0 0 6.2831853071795862\ns0 -0.5\nmax_impacts 20000\nattr_samples 400\n"
    "attr_seed 1\nattractors 2\nattractor A q=5 m=1 v=-1.4165 phase=2.1036 s=-1\n"
    "attractor B q=5 m=1 v=0.7 phase=1.5 s=0\ntile 1 1\nrows 0 2\nseconds 0.5\ncells\n"
    "0:10 1:20 -3:20000\n-4:0 -1:5 -2:7\nend\n",
    0,
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *copy = malloc(size + 1);
    if (!copy)
        return 0;
    memcpy(copy, data, size);
    copy[size] = 0;
    FILE *f = size ? fmemopen(copy, size, "r") : 0;
    if (f) {
        struct basin_map m;
        int k = 0, n = 0;
        char err[256];
        if (basin_tile_read(f, &m, &k, &n, err, sizeof err) == 0) {
            int row0, rows;
            if (basin_tile_rows(m.spec.height, k, n, &row0, &rows) != 0 || row0 != m.row0 ||
                rows != m.rows)
                abort();
            for (size_t c = 0; c < (size_t)m.rows * (size_t)m.spec.width; c++)
                if (m.code[c] < ATTR_FAILED || m.code[c] >= m.meta.nattr || m.impacts[c] < 0)
                    abort();
            for (int q = 0; q < m.meta.nattr; q++)
                if (m.meta.attr_label[q][0] != 'A' + q || m.meta.attr_label[q][1])
                    abort();
            basin_map_free(&m);
        } else if (!memchr(err, 0, sizeof err) || !err[0]) {
            abort(); /* a refusal always says why */
        }
        fclose(f);
    }
    free(copy);
    return 0;
}
