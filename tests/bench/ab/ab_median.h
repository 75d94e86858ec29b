/* ab_median.h: the median of the A/B harnesses' batch times (sorts x). */
#ifndef RATTLE_AB_MEDIAN_H
#define RATTLE_AB_MEDIAN_H

#include <stdlib.h>

static int ab_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static inline double ab_median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, ab_cmp);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

#endif
