/* rare.c: escape rates by adaptive multilevel splitting; the method, the
 * estimator and its error are in include/rare.h. */
#include "rare.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "map.h"
#include "xalloc.h"

#define POOL_MAX 20000        /* crossing states kept from phase 1 (reservoir) */
#define LEVEL_PRERUN 20000    /* steps of the run that sets automatic levels */
#define Q_CORE 0.5            /* automatic za: this quantile of xi near X */
#define Q_EXIT 0.95           /* automatic z0: this quantile */
#define SCORE_CAP 0.999999    /* xi of a state not in the target stays below 1 */

struct rare_config rare_default_config(void)
{
    return (struct rare_config){.particles = 100, .particles_max = 1600, .replicas = 10, .phase1_steps = 200000,
                                .za = -1, .z0 = -1, .max_path = 1000000, .max_iter = 200000,
                                .seed = 1, .threads = 0};
}

/* Student t quantile 0.975 for dof degrees of freedom */
static double t975(int dof)
{
    static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262,
                               2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101,
                               2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052,
                               2.048, 2.045, 2.042};
    if (dof < 1)
        return (double)NAN;
    if (dof <= 30)
        return t[dof - 1];
    return 1.96 + 2.4 / dof;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* ---- particles ---------------------------------------------------------- */

struct particle {
    unsigned char *st;   /* len states */
    double *score;
    size_t len, cap;
    double qmax;
    int hit;
};

static void part_reserve(struct particle *q, size_t sz, size_t n)
{
    if (n <= q->cap)
        return;
    size_t c = q->cap ? q->cap : 64;
    while (c < n)
        c *= 2;
    q->st = xrealloc(q->st, sz * c);
    q->score = xrealloc(q->score, sizeof(double) * c);
    q->cap = c;
}

static int cancelled(const struct rare_config *cfg)
{
    return cfg->cancel && atomic_load(cfg->cancel);
}

/* Runs a particle on from its last state until T, A0, a failure or the
 * path limit; returns the steps taken. */
static uint64_t part_run(const struct rare_system *s, const struct rare_config *cfg, double za,
                         struct particle *q, struct rng *g)
{
    size_t sz = s->state_size;
    uint64_t steps = 0;
    q->hit = 0;
    for (;;) {
        if (q->len >= cfg->max_path)
            break;
        part_reserve(q, sz, q->len + 1);
        unsigned char *cur = q->st + sz * q->len;
        memcpy(cur, cur - sz, sz);
        steps++;
        if (s->step(s->ctx, cur, g) != 0)
            break;
        q->len++;
        if (s->in_target(s->ctx, cur)) {
            q->score[q->len - 1] = 1.0;
            q->hit = 1;
            q->qmax = 1.0;
            break;
        }
        double z = s->score(s->ctx, cur);
        q->score[q->len - 1] = z;
        if (z > q->qmax)
            q->qmax = z;
        if (z < za)
            break;
    }
    return steps;
}

static void part_start(const struct rare_system *s, struct particle *q, const void *state)
{
    part_reserve(q, s->state_size, 1);
    memcpy(q->st, state, s->state_size);
    q->score[0] = s->in_target(s->ctx, state) ? 1.0 : s->score(s->ctx, state);
    q->len = 1;
    q->qmax = q->score[0];
    q->hit = q->score[0] >= 1.0;
}

/* dst becomes a copy of src up to and including its first state scored
 * above z, the branch point dst runs on from (src->qmax > z: there is one). */
static void part_branch(struct particle *dst, const struct particle *src, double z, size_t sz)
{
    size_t m = 0;
    while (m < src->len && !(src->score[m] > z))
        m++;
    part_reserve(dst, sz, m + 1);
    memcpy(dst->st, src->st, sz * (m + 1));
    memcpy(dst->score, src->score, sizeof(double) * (m + 1));
    dst->len = m + 1;
    dst->qmax = 0;
    for (size_t k = 0; k <= m; k++)
        dst->qmax = fmax(dst->qmax, dst->score[k]);
    dst->hit = dst->score[m] >= 1.0;
}

/* ---- one replica ---------------------------------------------------------- */

struct rep_ctx {
    const struct rare_system *sys;
    const struct rare_config *cfg;
    double za, z0;
    const unsigned char *pool;
    size_t npool;
    double *p_hat;
    uint64_t *steps;
};

static void replica_fn(void *vctx, uint64_t r, int worker)
{
    struct rep_ctx *c = vctx;
    const struct rare_system *s = c->sys;
    size_t sz = s->state_size;
    int N = c->cfg->particles;
    struct rng g;
    rng_seed(&g, c->cfg->seed, 1 + r);
    struct particle *P = xcalloc((size_t)N, sizeof *P);
    uint64_t steps = 0;
    for (int i = 0; i < N; i++) {
        size_t k = (size_t)(rng_uniform(&g) * (double)c->npool);
        if (k >= c->npool)
            k = c->npool - 1;
        part_start(s, &P[i], c->pool + sz * k);
        if (!P[i].hit)
            steps += part_run(s, c->cfg, c->za, &P[i], &g);
    }
    double logp = 0;
    int *surv = xmalloc(sizeof(int) * (size_t)N);
    int *dead = xmalloc(sizeof(int) * (size_t)N);
    int extinct = 0;
    for (uint64_t it = 0; it < c->cfg->max_iter && !cancelled(c->cfg); it++) {
        double z = 2;
        for (int i = 0; i < N; i++)
            if (P[i].qmax < z) /* fmin without the call (no NaN here) */
                z = P[i].qmax;
        if (z >= 1.0)
            break;
        int ns = 0, nd = 0;
        for (int i = 0; i < N; i++) {
            if (P[i].qmax <= z)
                dead[nd++] = i;
            else
                surv[ns++] = i;
        }
        if (ns == 0) {
            extinct = 1;
            break;
        }
        logp += log1p(-(double)nd / N);
        for (int d = 0; d < nd; d++) {
            int j = surv[(int)(rng_uniform(&g) * ns) % ns];
            struct particle *dst = &P[dead[d]];
            part_branch(dst, &P[j], z, sz);
            if (!dst->hit)
                steps += part_run(s, c->cfg, c->za, dst, &g);
        }
    }
    int hits = 0;
    for (int i = 0; i < N; i++)
        hits += P[i].hit;
    c->p_hat[r] = extinct ? 0.0 : exp(logp) * hits / N;
    c->steps[r] = steps;
    for (int i = 0; i < N; i++) {
        free(P[i].st);
        free(P[i].score);
    }
    free(P);
    free(surv);
    free(dead);
}

/* ---- the estimate ---------------------------------------------------------- */

/* Steps of phase 1 between looks at the cancel flag. */
#define CANCEL_EVERY 4096

/* Automatic levels from a separate run of LEVEL_PRERUN steps near X
 * (restarted at the start on a failure or a hit): za the Q_CORE and z0 the
 * Q_EXIT quantile of the scores seen, z0 kept above za.  0, or -1 if fewer
 * than 100 scores were seen. */
static int auto_levels(const struct rare_system *sys, const struct rare_config *cfg, double *za,
                       double *z0)
{
    size_t sz = sys->state_size;
    unsigned char *x = xmalloc(sz);
    struct rng g;
    rng_seed(&g, cfg->seed, 0x5eedULL << 32);
    double *sc = xmalloc(sizeof(double) * LEVEL_PRERUN);
    int n = 0;
    memcpy(x, sys->start, sz);
    for (int k = 0; k < LEVEL_PRERUN; k++) {
        if (sys->step(sys->ctx, x, &g) != 0 || sys->in_target(sys->ctx, x)) {
            memcpy(x, sys->start, sz);
            continue;
        }
        sc[n++] = sys->score(sys->ctx, x);
    }
    free(x);
    if (n < 100) {
        free(sc);
        return -1;
    }
    qsort(sc, (size_t)n, sizeof *sc, cmp_d);
    *za = sc[(int)(Q_CORE * n)];
    *z0 = sc[(int)(Q_EXIT * n)];
    if (!(*z0 > *za))
        *z0 = *za + 1e-9;
    free(sc);
    return 0;
}

/* Phase 1: one long run from the start (restarted there after a failure
 * or a hit of the target) counts the crossings of z0 from below za, and
 * keeps a uniform sample of up to POOL_MAX crossing states in pool
 * (reservoir sampling; *npool of them).  The counts go to out. */
static void phase1_flux(const struct rare_system *sys, const struct rare_config *cfg, double za,
                        double z0, unsigned char *pool, size_t *npool, struct rare_result *out)
{
    size_t sz = sys->state_size;
    unsigned char *x = xmalloc(sz);
    struct rng g;
    rng_seed(&g, cfg->seed, 0);
    uint64_t crossings = 0, hits = 0, counted = 0;
    int armed = 1;
    *npool = 0;
    memcpy(x, sys->start, sz);
    for (uint64_t k = 0; k < cfg->phase1_steps; k++) {
        if (k % CANCEL_EVERY == 0 && cancelled(cfg))
            break;
        if (sys->step(sys->ctx, x, &g) != 0) {
            memcpy(x, sys->start, sz);
            armed = 1;
            continue;
        }
        counted++;
        if (sys->in_target(sys->ctx, x)) {
            hits++;
            memcpy(x, sys->start, sz);
            armed = 1;
            continue;
        }
        double z = sys->score(sys->ctx, x);
        if (z < za) {
            armed = 1;
        } else if (armed && z >= z0) {
            armed = 0;
            crossings++;
            if (*npool < POOL_MAX) {
                memcpy(pool + sz * (*npool)++, x, sz);
            } else {
                uint64_t j = rng_next(&g) % crossings;
                if (j < POOL_MAX)
                    memcpy(pool + sz * j, x, sz);
            }
        }
    }
    free(x);
    out->crossings = crossings;
    out->phase1_steps = counted;
    out->phase1_hits = hits;
}

/* Phase 2: the replicas' probabilities ph[0 .. replicas-1], run again with
 * 4 x the particles while some replica died out (up to particles_max);
 * their steps, the extinct replicas and the particles used go to out. */
static void phase2_replicas(const struct rare_system *sys, const struct rare_config *cfg,
                            double za, double z0, const unsigned char *pool, size_t npool,
                            double *ph, struct rare_result *out)
{
    int R = cfg->replicas;
    uint64_t *st = xcalloc((size_t)R, sizeof *st);
    struct rare_config c2 = *cfg;
    for (;;) {
        struct rep_ctx c = {sys, &c2, za, z0, pool, npool, ph, st};
        jobs_parallel_for((uint64_t)R, cfg->threads, replica_fn, &c, 0, cfg->cancel);
        if (cancelled(cfg))
            break;
        out->extinct = 0;
        for (int r = 0; r < R; r++) {
            out->extinct += ph[r] == 0;
            out->steps += st[r];
        }
        if (out->extinct == 0 || 4 * c2.particles > cfg->particles_max)
            break;
        c2.particles *= 4;
    }
    out->particles = c2.particles;
    free(st);
}

/* The rate flux * p from the R replicas' probabilities ph, with the
 * standard error of p and the 95% interval on log scale (Student t with
 * R - 1 degrees of freedom on the replicas' spread, combined with the
 * counting error 1/crossings of the flux). */
static void rate_interval(const double *ph, int R, struct rare_result *out)
{
    double sum = 0, sum2 = 0;
    for (int r = 0; r < R; r++)
        sum += ph[r];
    double mean = sum / R;
    for (int r = 0; r < R; r++)
        sum2 += (ph[r] - mean) * (ph[r] - mean);
    out->p = mean;
    out->p_se = sqrt(sum2 / (R - 1) / R);
    out->replicas = R;
    out->rate = out->flux * mean;
    if (mean > 0) {
        double rel =
            sqrt((out->p_se / mean) * (out->p_se / mean) + 1.0 / (double)out->crossings);
        double t = t975(R - 1);
        out->rate_lo = out->rate * exp(-t * rel);
        out->rate_hi = out->rate * exp(t * rel);
    } else {
        /* every replica died out: no upper bound follows (an extinct
         * replica is not R N failed tries of plain Monte Carlo) */
        out->rate_lo = 0;
        out->rate_hi = (double)INFINITY;
    }
}

int rare_estimate(const struct rare_system *sys, const struct rare_config *cfg,
                  struct rare_result *out)
{
    memset(out, 0, sizeof *out);
    out->rate = out->rate_lo = out->rate_hi = (double)NAN;
    if (!sys || !sys->step || !sys->score || !sys->in_target || !sys->start ||
        sys->state_size == 0 || cfg->particles < 2 || cfg->replicas < 2 ||
        cfg->phase1_steps < 1)
        return -1;
    double za = cfg->za, z0 = cfg->z0;
    if ((za < 0 || z0 < 0) && auto_levels(sys, cfg, &za, &z0) != 0)
        return -1;
    out->za = za;
    out->z0 = z0;
    unsigned char *pool = xmalloc(sys->state_size * POOL_MAX);
    size_t npool;
    phase1_flux(sys, cfg, za, z0, pool, &npool, out);
    out->steps = cfg->phase1_steps;
    if (out->crossings == 0 || out->phase1_steps == 0 || cancelled(cfg)) {
        free(pool);
        return -1;
    }
    out->flux = (double)out->crossings / (double)out->phase1_steps;
    double *ph = xcalloc((size_t)cfg->replicas, sizeof *ph);
    phase2_replicas(sys, cfg, za, z0, pool, npool, ph, out);
    if (cancelled(cfg)) {
        free(ph);
        free(pool);
        out->rate = (double)NAN;
        return -1;
    }
    rate_interval(ph, cfg->replicas, out);
    free(ph);
    free(pool);
    return 0;
}

/* ---- the gear model ----------------------------------------------------------- */

static int gear_step(const void *ctx, void *state, struct rng *g)
{
    const struct rare_gear *m = ctx;
    struct rare_gear_state *s = state;
    double a = m->p.alpha * (1.0 + m->sigma * rng_symmetric(g));
    struct map_state y;
    struct map_step_info info;
    enum map_status st = map_step(&m->p, a, &s->x, &y, &info);
    if (st != MAP_OK && st != MAP_STUCK)
        return -1;
    y.periods = 0;
    s->x = y;
    s->dy = cycle_distance(m->Y, &y);
    s->streak = s->dy < m->tol ? s->streak + 1 : 0;
    return 0;
}

static double gear_score(const void *ctx, const void *state)
{
    const struct rare_gear *m = ctx;
    const struct rare_gear_state *s = state;
    double dx = cycle_distance(m->X, &s->x), dy = s->dy;
    if (!isfinite(dx))
        dx = 10;
    if (!isfinite(dy))
        dy = 10;
    double z = dx + dy > 0 ? dx / (dx + dy) : 0;
    return z < SCORE_CAP ? z : SCORE_CAP;
}

static int gear_target(const void *ctx, const void *state)
{
    const struct rare_gear *m = ctx;
    const struct rare_gear_state *s = state;
    return s->streak >= m->confirm;
}

void rare_gear_system(const struct rare_gear *g, struct rare_gear_state *start,
                      struct rare_system *sys)
{
    start->x = g->X->pts[0];
    start->x.periods = 0;
    start->streak = 0;
    start->dy = cycle_distance(g->Y, &start->x);
    *sys = (struct rare_system){.state_size = sizeof *start, .step = gear_step,
                                .score = gear_score, .in_target = gear_target, .ctx = g,
                                .start = start};
}
