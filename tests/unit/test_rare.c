/* test_rare.c: the AMS escape-rate estimator (rare.h) against a closed form
 * (a biased random walk with a known mean first-passage time) and against
 * brute force on the gear model (a direct simulation written here, with
 * map_step, not through rare.c). */
#include <math.h>

#include "attr.h"
#include "map.h"
#include "rare.h"
#include "rng.h"
#include "testlib.h"

/* The toy: a walk on 0, 1, ..., L: up with probability q, else down (at 0 it
 * stays).  The mean time from 0 to L is m_0 = sum_{k<L} d_k, d_0 = 1/q,
 * d_k = 1/q + rho d_{k-1}, rho = (1 - q)/q (first-step analysis), so the
 * escape rate is 1/m_0 to first order in it. */
struct walk {
    int L;
    double q;
};
static int walk_step(const void *c, void *s, struct rng *g)
{
    const struct walk *w = c;
    int *x = s;
    if (rng_uniform(g) < w->q)
        (*x)++;
    else if (*x > 0)
        (*x)--;
    return 0;
}
static double walk_score(const void *c, const void *s)
{
    const struct walk *w = c;
    return (double)*(const int *)s / w->L;
}
static int walk_target(const void *c, const void *s)
{
    const struct walk *w = c;
    return *(const int *)s >= w->L;
}

static double walk_exact_rate(const struct walk *w)
{
    double rho = (1 - w->q) / w->q, d = 1 / w->q, m = d;
    for (int k = 1; k < w->L; k++) {
        d = 1 / w->q + rho * d;
        m += d;
    }
    return 1 / m;
}

/* Thirty independent estimates (seeds) per L: their mean agrees with the
 * closed form within 3 standard errors of the mean (AMS is unbiased; the
 * standard error from the thirty estimates' own spread), at least 24 of
 * the 30 95% intervals hold it (nominal coverage 95%; measured over 60
 * seeds: 90-93%, the Student interval from 10 replicas being slightly
 * optimistic), and the flux agrees with the stationary walk.  On one
 * thread: the estimate does not depend on the thread count
 * (rare_job_threads_give_the_same_estimate, the threaded run under TSan). */
TEST(rare_toy_walk_matches_the_closed_form_down_to_1e12)
{
    int Ls[2] = {10, 31}; /* rates 4.8e-5 and 8.9e-13 per step */
    for (int i = 0; i < 2; i++) {
        struct walk w = {Ls[i], 0.3};
        int start = 0;
        struct rare_system sys = {sizeof(int), walk_step, walk_score, walk_target, &w, &start};
        double exact = walk_exact_rate(&w), sum = 0, sum2 = 0;
        int cover = 0;
        const int seeds = TEST_SAMPLE(30);
        for (int seed = 1; seed <= seeds; seed++) {
            struct rare_config cfg = rare_default_config();
            cfg.za = 0.5 / w.L; /* A0 = {0} */
            cfg.z0 = 1.0 / w.L; /* the level: x >= 1 */
            cfg.phase1_steps = 50000;
            cfg.seed = (uint64_t)seed;
            cfg.threads = 1;
            struct rare_result r;
            CHECK(rare_estimate(&sys, &cfg, &r) == 0);
            sum += r.rate;
            sum2 += r.rate * r.rate;
            cover += r.rate_lo <= exact && exact <= r.rate_hi;
            CHECK(r.rate_hi / r.rate_lo < 10); /* informative */
            /* the flux alone: the stationary walk sits at 0 with
             * probability 1 - q/(1-q) and leaves it with probability q */
            double flux = (1 - w.q / (1 - w.q)) * w.q;
            CHECK_NEAR(r.flux, flux, 5 / sqrt((double)r.crossings) * flux);
        }
        double mean = sum / seeds;
        double sem = sqrt((sum2 / seeds - mean * mean) / (seeds - 1));
        CHECK_MSG(fabs(mean - exact) < 3 * sem, "L %d: mean %.4g +- %.2g, exact %.4g", w.L,
                  mean, sem, exact);
        if (!TEST_SANITIZED) { /* the coverage claims need the full 30 seeds */
            CHECK(sem < 0.1 * exact); /* and the test has teeth: a 30% bias would fail */
            CHECK_MSG(cover >= 24, "L %d: %d of %d intervals hold the exact rate", w.L, cover,
                      seeds);
        }
    }
}

/* Brute force on the gear: from X's first cycle point, noisy steps until
 * `confirm` consecutive impacts lie within tol of Y's cycle (a hop), then
 * restart; rate = hops / impacts and its Poisson standard error. */
static void brute_rate(const struct model_params *p, double sigma, const struct cycle *X,
                       const struct cycle *Y, long long n, uint64_t seed, double *rate,
                       double *se)
{
    struct rng g;
    rng_seed(&g, seed, 77);
    struct map_state x = X->pts[0];
    x.periods = 0;
    int streak = 0;
    long long hops = 0;
    for (long long k = 0; k < n; k++) {
        struct map_state y;
        struct map_step_info info;
        double a = p->alpha * (1 + sigma * rng_symmetric(&g));
        enum map_status st = map_step(p, a, &x, &y, &info);
        if (st != MAP_OK && st != MAP_STUCK) {
            x = X->pts[0];
            streak = 0;
            continue;
        }
        y.periods = 0;
        x = y;
        streak = cycle_distance(Y, &x) < 0.1 ? streak + 1 : 0;
        if (streak >= 10) {
            hops++;
            x = X->pts[0];
            x.periods = 0;
            streak = 0;
        }
    }
    *rate = (double)hops / (double)n;
    *se = sqrt((double)hops) / (double)n;
}

/* AMS against brute force at the paper's parameters, A -> B, at sigma =
 * 0.008, 0.010, 0.035: they agree within 2.58 combined standard errors
 * (99%; the AMS error from its 95% interval on log k).  On one thread, as
 * above.  The sanitizer trees, whose brute force is a tenth as long, skip
 * 0.008 (the same code as at 0.010, at half the case's cost there). */
TEST(rare_gear_agrees_with_brute_force)
{
    struct model_params p = model_paper_params();
    struct attr_set set;
    struct attr_config ac = attr_default_config();
    CHECK(attr_find(&p, &ac, &set) == 0 && set.n >= 2);
    double sig[3] = {0.008, 0.010, 0.035};
    long long n[3] = {TEST_SAMPLE(3000000), TEST_SAMPLE(1500000), TEST_SAMPLE(300000)};
    for (int i = TEST_SANITIZED ? 1 : 0; i < 3; i++) {
        struct rare_gear gm = {p, sig[i], &set.a[0].cyc, &set.a[1].cyc, 0.1, 10};
        struct rare_gear_state st;
        struct rare_system sys;
        rare_gear_system(&gm, &st, &sys);
        struct rare_config cfg = rare_default_config();
        cfg.seed = 3;
        cfg.threads = 1;
        struct rare_result r;
        CHECK(rare_estimate(&sys, &cfg, &r) == 0);
        double bf, bse;
        brute_rate(&p, sig[i], &set.a[0].cyc, &set.a[1].cyc, n[i], 5, &bf, &bse);
        double ase = r.rate * log(r.rate_hi / r.rate_lo) / (2 * 1.96);
        double comb = sqrt(ase * ase + bse * bse);
        CHECK_MSG(fabs(r.rate - bf) <= 2.58 * comb,
                  "sigma %g: AMS %.4g [%.4g, %.4g], brute force %.4g +- %.2g", sig[i], r.rate,
                  r.rate_lo, r.rate_hi, bf, bse);
        CHECK(bf > 0 && r.rate > 0);
    }
}

/* The replicas run on the job pool: 1 and 2 threads give the same estimate
 * bit for bit (and, under TSan, without a data race). */
TEST_THREADS(rare_job_threads_give_the_same_estimate)
{
    struct walk w = {12, 0.3};
    int start = 0;
    struct rare_system sys = {sizeof(int), walk_step, walk_score, walk_target, &w, &start};
    struct rare_config cfg = rare_default_config();
    cfg.za = 0.5 / w.L;
    cfg.z0 = 1.0 / w.L;
    cfg.phase1_steps = 20000;
    struct rare_result a, b;
    cfg.threads = 1;
    CHECK(rare_estimate(&sys, &cfg, &a) == 0);
    cfg.threads = 2;
    CHECK(rare_estimate(&sys, &cfg, &b) == 0);
    CHECK(a.rate == b.rate && a.p_se == b.p_se && a.steps == b.steps);
}
