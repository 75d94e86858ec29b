/* ab_orbit.c: the per-impact path of two revisions in one process (see
 * ab_orbit.sh): alternating batches of orbit_advance, with and without the
 * Jacobian, on the chaotic attractor (alpha 1.95) and on A (1.985); medians
 * of ns/impact per revision and of the paired ratios new/old. */
#include <stdio.h>
#include <stdlib.h>

#include "ab_median.h"

double side_batch(int which, int n);
double old_side_batch(int which, int n);

int main(int argc, char **argv)
{
    int B = argc > 1 ? atoi(argv[1]) : 101, N = argc > 2 ? atoi(argv[2]) : 20000;
    const char *names[4] = {"alpha 1.950 map only    ", "alpha 1.950 with Jacobian",
                            "alpha 1.985 map only    ", "alpha 1.985 with Jacobian"};
    for (int w = 0; w < 4; w++) {
        double *o = malloc((size_t)B * sizeof *o), *n = malloc((size_t)B * sizeof *n),
               *r = malloc((size_t)B * sizeof *r);
        for (int b = 0; b < B; b++) {
            if (b % 2) {
                o[b] = old_side_batch(w, N);
                n[b] = side_batch(w, N);
            } else {
                n[b] = side_batch(w, N);
                o[b] = old_side_batch(w, N);
            }
            r[b] = n[b] / o[b];
        }
        double mo = ab_median(o, B), mn = ab_median(n, B), mr = ab_median(r, B);
        printf("%s old %7.1f ns/impact  new %7.1f ns/impact  median ratio new/old %.4f  "
               "(%d paired batches of %d impacts)\n", names[w], mo, mn, mr, B, N);
        free(o);
        free(n);
        free(r);
    }
    return 0;
}
