/* ab_step.c: the engine's per-impact path of two revisions in one process
 * (see ab_step.sh): alternating batches per mode; medians of ns/impact
 * (thread CPU) per revision and of the paired ratios new/old, and each
 * revision's engine_step cost over its own orbit_advance. */
#include <stdio.h>
#include <stdlib.h>

double side_step_batch(int mode, int n);
double old_side_step_batch(int mode, int n);

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double med(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmp);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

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
        double mr = med(r, B);
        for (int b = 0; b < B; b++)
            r[b] = o[w * B + b] / o[b]; /* over the same batch's orbit_advance */
        double ro = med(r, B);
        for (int b = 0; b < B; b++)
            r[b] = n[w * B + b] / n[b];
        double rn = med(r, B);
        mo[w] = med(o + w * B, B);
        mn[w] = med(n + w * B, B);
        printf("%s old %6.1f  new %6.1f ns/impact  new/old %.4f   over orbit_advance: old %+5.1f%% "
               "new %+5.1f%%\n", names[w], mo[w], mn[w], mr, 100 * (ro - 1), 100 * (rn - 1));
    }
    printf("(%d interleaved batches of %d impacts per mode and revision, thread CPU time)\n", B, N);
    free(o);
    free(n);
    free(r);
    return 0;
}
