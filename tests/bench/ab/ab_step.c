/* ab_step.c: the engine's per-impact path of two revisions in one process
 * (see ab_step.sh): alternating batches per mode; medians of ns/impact
 * (thread CPU) per revision and of the paired ratios new/old, and each
 * revision's engine_step cost over its own orbit_advance. */
#include <stdio.h>
#include <stdlib.h>

#include "ab_median.h"

double side_step_batch(int mode, int n);
double old_side_step_batch(int mode, int n);

int main(int argc, char **argv)
{
    int B = argc > 1 ? atoi(argv[1]) : 101, N = argc > 2 ? atoi(argv[2]) : 5000;
    const char *names[4] = {"orbit_advance + Lyapunov     ", "engine_step, hop tracking    ",
                            "engine_step, no hop tracking ", "engine_step, hop + basin grid"};
    double *o = malloc((size_t)(4 * B) * sizeof *o), *n = malloc((size_t)(4 * B) * sizeof *n),
           *r = malloc((size_t)B * sizeof *r), mo[4], mn[4];
    /* the modes interleaved batch by batch, so the load hits all alike */
    for (int b = 0; b < B; b++)
        for (int w = 0; w < 4; w++) {
            if ((b + w) % 2) {
                o[w * B + b] = old_side_step_batch(w, N);
                n[w * B + b] = side_step_batch(w, N);
            } else {
                n[w * B + b] = side_step_batch(w, N);
                o[w * B + b] = old_side_step_batch(w, N);
            }
        }
    for (int w = 0; w < 4; w++) {
        for (int b = 0; b < B; b++)
            r[b] = n[w * B + b] / o[w * B + b];
        double mr = ab_median(r, B);
        for (int b = 0; b < B; b++)
            r[b] = o[w * B + b] / o[b]; /* over the same batch's orbit_advance */
        double ro = ab_median(r, B);
        for (int b = 0; b < B; b++)
            r[b] = n[w * B + b] / n[b];
        double rn = ab_median(r, B);
        mo[w] = ab_median(o + w * B, B);
        mn[w] = ab_median(n + w * B, B);
        printf("%s old %6.1f  new %6.1f ns/impact  new/old %.4f   over orbit_advance: old %+5.1f%% "
               "new %+5.1f%%\n", names[w], mo[w], mn[w], mr, 100 * (ro - 1), 100 * (rn - 1));
    }
    printf("(%d interleaved batches of %d impacts per mode and revision, thread CPU time)\n", B, N);
    free(o);
    free(n);
    free(r);
    return 0;
}
