/* Runner for the benchmarks registered with BENCH() (see benchlib.h). */
#include "benchlib.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { MAX_BENCH = 128 };
static struct { const char *name, *file; bench_fn fn; } benches[MAX_BENCH];
static int n_bench;

void bench_register(const char *name, bench_fn fn, const char *file)
{
    if (n_bench < MAX_BENCH) {
        benches[n_bench].name = name;
        benches[n_bench].file = file;
        benches[n_bench].fn = fn;
        n_bench++;
    }
}

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double bench_median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmp_d);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

void bench_report(const char *name, double value, const char *unit, const char *note)
{
    printf("  %-44s %12.3f %-10s %s\n", name, value, unit, note ? note : "");
    fflush(stdout);
}

static int cmp_b(const void *a, const void *b)
{
    const char *fa = *(const char *const *)((const char *)a + sizeof(const char *));
    const char *fb = *(const char *const *)((const char *)b + sizeof(const char *));
    return strcmp(fa, fb);
}

int main(int argc, char **argv)
{
    qsort(benches, (size_t)n_bench, sizeof benches[0], cmp_b);
    for (int i = 0; i < n_bench; i++) {
        int run = argc < 2;
        for (int a = 1; a < argc; a++)
            if (strstr(benches[i].name, argv[a]))
                run = 1;
        if (!run)
            continue;
        printf("%s\n", benches[i].name);
        fflush(stdout);
        benches[i].fn();
    }
    return 0;
}
