/* model.c: parameters and free acceleration; see include/model.h. */
#include "model.h"

#include <math.h>

struct model_params model_paper_params(void)
{
    struct model_params p = {.alpha = 1.985, .beta = 0.1, .gamma = 0.1, .r = 0.95};
    return p;
}

int model_params_why(const struct model_params *p, const char **why)
{
    const char *w = 0;
    if (!isfinite(p->alpha) || !isfinite(p->beta) || !isfinite(p->gamma) || !isfinite(p->r))
        w = "parameters must be finite";
    else if (p->alpha < 0)
        w = "alpha must be >= 0";
    else if (!(p->beta > 0))
        w = "beta must be > 0";
    else if (!(p->r > 0 && p->r < 1))
        w = "r must be in (0, 1)";
    if (why)
        *why = w;
    return w ? -1 : 0;
}

double model_free_accel(double alpha, double beta, double gamma, double tau)
{
    return -alpha * sin(tau) + alpha * beta * cos(tau) + gamma;
}
