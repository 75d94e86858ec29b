/* saddlejob.c: chaotic transients of many initial conditions on the pool;
 * see include/saddlejob.h. */
#include "saddlejob.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"
#include "xalloc.h"

struct ctx {
    struct saddle_job *j;
    struct saddle_scratch *scratch; /* one per worker */
};

static void item(void *vctx, uint64_t i, int worker)
{
    struct ctx *c = vctx;
    struct saddle_job *j = c->j;
    struct rng g;
    rng_seed(&g, j->seed, i);
    double v0 = j->vmin + (j->vmax - j->vmin) * rng_uniform(&g);
    double tau0 = MODEL_TWO_PI * rng_uniform(&g);
    struct saddle_run *r = &j->runs[i];
    struct map_state *pts = j->pts_per_run > 0 ? j->pts + (size_t)i * (size_t)j->pts_per_run : 0;
    if (saddle_lifetime(&j->p, j->tg, j->ntg, j->s0, v0, tau0, &j->cfg, &c->scratch[worker], r,
                        pts, j->pts_per_run) != 0)
        r->failed = 1;
    j->T[i] = r->lifetime;
    j->censored[i] = (unsigned char)r->censored;
    j->target[i] = r->target;
}

int saddle_job_run(struct saddle_job *j, int threads, const struct job_sink *sink,
                   atomic_int *cancel)
{
    if (j->samples < 1 || j->cfg.max_impacts < 1 || j->pts_per_run < 0)
        return -1;
    if (threads <= 0)
        threads = jobs_default_threads();
    size_t n = (size_t)j->samples;
    j->T = xcalloc(n, sizeof *j->T);
    j->censored = xcalloc(n, sizeof *j->censored);
    j->target = xcalloc(n, sizeof *j->target);
    j->runs = xcalloc(n, sizeof *j->runs);
    j->pts = j->pts_per_run > 0 ? xcalloc(n * (size_t)j->pts_per_run, sizeof *j->pts) : 0;
    struct ctx c = {j, xcalloc((size_t)threads, sizeof(struct saddle_scratch))};
    for (int w = 0; w < threads; w++)
        saddle_scratch_init(&c.scratch[w], j->cfg.max_impacts);
    int rc = jobs_parallel_for(n, threads, item, &c, sink, cancel);
    for (int w = 0; w < threads; w++)
        saddle_scratch_free(&c.scratch[w]);
    free(c.scratch);
    j->failed = 0;
    for (size_t i = 0; i < n; i++)
        j->failed += j->runs[i].failed;
    return rc;
}

void saddle_job_free(struct saddle_job *j)
{
    free(j->T);
    free(j->censored);
    free(j->target);
    free(j->runs);
    free(j->pts);
    j->T = 0;
    j->censored = 0;
    j->target = 0;
    j->runs = 0;
    j->pts = 0;
}

void saddle_job_exponents(const struct saddle_job *j, double lambda[2], long long *impacts,
                          double *mean_delta)
{
    double s0 = 0, s1 = 0, sd = 0;
    long long w = 0;
    for (int i = 0; i < j->samples; i++) {
        const struct saddle_run *r = &j->runs[i];
        if (r->failed || r->window <= 0)
            continue;
        s0 += r->lsum[0];
        s1 += r->lsum[1];
        sd += r->dsum;
        w += r->window;
    }
    lambda[0] = w ? s0 / (double)w : ((double)NAN);
    lambda[1] = w ? s1 / (double)w : ((double)NAN);
    if (impacts)
        *impacts = w;
    if (mean_delta)
        *mean_delta = w ? sd / (double)w : ((double)NAN);
}

struct lctx {
    const struct model_params *p;
    const struct saddle_target *ghost;
    double radius;
    int min_len;
    uint64_t seed;
    double s0, vmin, vmax;
    long long transient, impacts;
    struct saddle_laminar *out;
};

static void litem(void *vctx, uint64_t i, int worker)
{
    struct lctx *c = vctx;
    struct rng g;
    rng_seed(&g, c->seed, i);
    double v0 = c->vmin + (c->vmax - c->vmin) * rng_uniform(&g);
    double tau0 = MODEL_TWO_PI * rng_uniform(&g);
    if (saddle_laminar_run(c->p, c->ghost, c->radius, c->min_len, c->s0, v0, tau0, c->transient,
                           c->impacts, &c->out[i]) != 0)
        c->out[i].failed = 1;
}

int saddle_job_laminar(const struct model_params *p, const struct saddle_target *ghost,
                       double radius, int min_len, int runs, uint64_t seed, double s0,
                       double vmin, double vmax, long long transient, long long impacts,
                       int threads, const struct job_sink *sink, atomic_int *cancel,
                       struct saddle_laminar *out)
{
    if (runs < 1)
        return -1;
    struct lctx c = {p, ghost, radius, min_len, seed, s0, vmin, vmax, transient, impacts, out};
    return jobs_parallel_for((uint64_t)runs, threads, litem, &c, sink, cancel);
}
