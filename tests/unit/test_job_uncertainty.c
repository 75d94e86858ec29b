/* Tests of the uncertainty-exponent job (src/jobs/uncertainty.c): the
 * log-log fit on synthetic data with a known exponent, a smooth (straight)
 * boundary giving an exponent near 1, a boundary-everywhere map giving 0,
 * one classification of the central IC per sample, thread independence on
 * the real map, snapshots while running.  Names contain "job" (TSan). */
#include <math.h>
#include <stdatomic.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "testlib.h"
#include "uncertainty.h"

TEST(job_unc_fit_recovers_known_exponent)
{
    enum { N = 12 };
    double eps[N], f[N];
    /* exact power law: slope and intercept to rounding, zero error */
    for (int k = 0; k < N; k++) {
        eps[k] = 1e-10 * pow(1e8, k / (N - 1.0));
        f[k] = 0.7 * pow(eps[k], 0.3);
    }
    struct unc_fit fit;
    CHECK_INT(unc_fit_loglog(eps, f, N, &fit), 0);
    CHECK_NEAR(fit.slope, 0.3, 1e-12);
    CHECK_NEAR(fit.intercept, log(0.7), 1e-10);
    CHECK_NEAR(fit.slope_err, 0, 1e-10);
    CHECK_INT(fit.points, N);
    CHECK_INT(fit.skipped, 0);
    /* with multiplicative noise of a few percent: slope within its error */
    static const double noise[N] = {0.03, -0.05, 0.02, 0.04, -0.01, -0.04,
                                    0.05, -0.02, 0.01, -0.03, 0.02, -0.02};
    for (int k = 0; k < N; k++)
        f[k] = 0.7 * pow(eps[k], 0.3) * exp(noise[k]);
    CHECK_INT(unc_fit_loglog(eps, f, N, &fit), 0);
    CHECK(fit.slope_err > 0 && fit.slope_err < 0.01);
    CHECK_MSG(fabs(fit.slope - 0.3) < 3 * fit.slope_err, "slope %.5f +- %.5f", fit.slope,
              fit.slope_err);
    /* f = 0 points are skipped and counted; the rest give the same fit */
    double slope_all = fit.slope;
    f[0] = 0;
    f[5] = 0;
    struct unc_fit fit2;
    CHECK_INT(unc_fit_loglog(eps, f, N, &fit2), 0);
    CHECK_INT(fit2.skipped, 2);
    CHECK_INT(fit2.points, N - 2);
    CHECK(fabs(fit2.slope - 0.3) < 0.02);
    CHECK(fit2.slope != slope_all);
    /* too few points */
    double e1[2] = {1e-3, 1e-2}, f1[2] = {0, 0.5};
    CHECK_INT(unc_fit_loglog(e1, f1, 2, &fit), -1);
    CHECK(isnan(fit.slope));
    f1[0] = 0.1;
    CHECK_INT(unc_fit_loglog(e1, f1, 2, &fit), 0);
    CHECK_NEAR(fit.slope, log(5.0) / log(10.0), 1e-12);
    CHECK(isnan(fit.slope_err)); /* two points: no error estimate */
}

TEST(job_unc_config_and_eps)
{
    struct unc_config c = unc_default_config();
    CHECK_INT(c.samples, 3000);
    CHECK_INT(c.eps_count, 12);
    CHECK_INT(unc_config_check(&c, 0), 0);
    double eps[UNC_MAX_EPS];
    unc_eps_list(&c, eps);
    CHECK(eps[0] == 1e-10 && eps[11] == 1e-2);
    for (int k = 1; k < 12; k++)
        CHECK_NEAR(log10(eps[k] / eps[k - 1]), 8.0 / 11, 1e-12);
    struct unc_config b = c;
    b.eps_min = 1e-2, b.eps_max = 1e-10;
    CHECK_INT(unc_config_check(&b, 0), -1);
    b = c;
    b.samples = 0;
    CHECK_INT(unc_config_check(&b, 0), -1);
    b = c;
    b.eps_count = 65;
    CHECK_INT(unc_config_check(&b, 0), -1);
    b = c;
    b.v0_lo = b.v0_hi;
    CHECK_INT(unc_config_check(&b, 0), -1);
    CHECK(unc_job_new(&b, basin_attr_classify, 0) == 0);
}

/* straight boundary at v0 = x0: two labels; counts every call */
struct line_ctx {
    double x0;
    atomic_long calls;
};

static int line_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    (void)tau0;
    struct line_ctx *c = (struct line_ctx *)(uintptr_t)ctx;
    atomic_fetch_add(&c->calls, 1);
    *impacts = 1;
    return v0 > c->x0 ? 1 : 0;
}

/* Smooth boundary: f(eps) = P(|v0 - x0| < eps) = 2 eps / (v0 range) exactly
 * in expectation, so the exponent is 1.  Under TSan (which checks the
 * job's threads, not its statistics) 5000 samples and only the counts:
 * the estimates are checked at 50000 in the plain and ASan trees. */
TEST_THREADS(job_unc_smooth_boundary_exponent_one)
{
    static struct line_ctx lc;
    lc.x0 = 0.3137;
    atomic_init(&lc.calls, 0);
    const int N = TEST_TSAN ? 5000 : 50000;
    struct unc_config c = unc_default_config();
    c.samples = N;
    c.v0_lo = 0, c.v0_hi = 1;
    c.eps_min = 2e-3, c.eps_max = 1e-1; /* >= 200 uncertain at the smallest eps */
    c.eps_count = 7;
    c.bootstrap = 50;
    c.seed = 5;
    struct unc_job *j = unc_job_new(&c, line_classify, &lc);
    CHECK(j != 0);
    CHECK_INT(unc_job_run(j, 2, 0), 0);
    struct unc_result r;
    CHECK_INT(unc_job_result(j, &r), 0);
    /* the central IC is classified once per sample, not per eps */
    CHECK_INT(atomic_load(&lc.calls), (long)N * (1 + 2 * 7));
    CHECK_INT(r.samples, N);
    CHECK_INT(r.fit.points, 7);
    CHECK_INT(r.bootstrap, 50);
    if (!TEST_TSAN) {
        /* (seed 5 gives 1.027 +- 0.016 bootstrap) */
        CHECK_MSG(fabs(r.fit.slope - 1) < 0.06, "exponent %.4f +- %.4f (bootstrap %.4f)",
                  r.fit.slope, r.fit.slope_err, r.bootstrap_err);
        CHECK(isfinite(r.bootstrap_err) && r.bootstrap_err > 0 && r.bootstrap_err < 0.05);
        /* f at the largest eps is near 2 eps = 0.2 (binomial error ~0.002) */
        CHECK_NEAR(r.fraction[6], 0.2, 0.01);
    }
    for (int k = 0; k < 7; k++)
        CHECK_NEAR(r.fraction_err[k], sqrt(r.fraction[k] * (1 - r.fraction[k]) / N), 1e-15);
    unc_job_free(j);
}

/* a "boundary everywhere" map (the code flips with the 1e-12 digit of v0):
 * every perturbed copy may land elsewhere, f is flat, the exponent 0 */
static int riddled_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    (void)ctx;
    (void)tau0;
    *impacts = 1;
    double x = v0 * 1e13;
    return (long long)floor(x) % 2 != 0;
}

TEST(job_unc_riddled_exponent_zero)
{
    struct unc_config c = unc_default_config();
    c.samples = 2000;
    c.bootstrap = 20;
    struct unc_job *j = unc_job_new(&c, riddled_classify, 0);
    CHECK_INT(unc_job_run(j, 1, 0), 0);
    struct unc_result r;
    CHECK_INT(unc_job_result(j, &r), 0);
    CHECK_MSG(fabs(r.fit.slope) < 0.05, "exponent %.4f", r.fit.slope);
    unc_job_free(j);
}

static void results_equal(const struct unc_result *a, const struct unc_result *b)
{
    CHECK_INT(a->samples, b->samples);
    CHECK(memcmp(a->uncertain, b->uncertain, sizeof a->uncertain) == 0);
    CHECK(a->impacts == b->impacts);
    CHECK(a->fit.slope == b->fit.slope || (isnan(a->fit.slope) && isnan(b->fit.slope)));
    CHECK(a->bootstrap_err == b->bootstrap_err ||
          (isnan(a->bootstrap_err) && isnan(b->bootstrap_err)));
}

TEST_THREADS(job_unc_real_map_threads_identical)
{
    static struct attr_set set;
    struct model_params p = model_paper_params();
    struct attr_config ac = attr_default_config();
    ac.samples = 200;
    CHECK_INT(attr_find(&p, &ac, &set), 0);
    struct basin_attr_ctx ctx = {.set = &set, .s0 = -0.5, .max_impacts = ac.max_impacts};
    struct unc_config c = unc_default_config();
    c.samples = 80; /* 3 lockstep groups of samples (uncertainty.c): both threads work */
    c.eps_count = 3;
    c.eps_min = 1e-8;
    c.eps_max = 1e-2;
    c.bootstrap = 20;
    struct unc_result r1, r2;
    struct unc_job *j = unc_job_new(&c, basin_attr_classify, &ctx);
    CHECK_INT(unc_job_run(j, 1, 0), 0);
    CHECK_INT(unc_job_result(j, &r1), 0);
    unc_job_free(j);
    j = unc_job_new(&c, basin_attr_classify, &ctx);
    CHECK_INT(unc_job_run(j, 2, 0), 0);
    CHECK_INT(unc_job_result(j, &r2), 0);
    unc_job_free(j);
    results_equal(&r1, &r2);
    CHECK(r1.impacts > 30ULL * 7 * 10);
    /* the paper's basins: a large uncertain fraction even at eps = 1e-8 */
    CHECK(r1.fraction[0] > 0.1);
}

/* line_classify, slow enough that the snapshots below overlap the run
 * (hundreds of rounds under TSan, thousands in the plain tree) */
static int slow_line(const void *ctx, double v0, double tau0, int *impacts)
{
    volatile double acc = 0;
    for (int k = 0; k < 500; k++)
        acc += sin(k * 1e-3);
    (void)acc;
    return line_classify(ctx, v0, tau0, impacts);
}

TEST_THREADS(job_unc_snapshot_while_running)
{
    static struct line_ctx lc;
    lc.x0 = 0.5;
    atomic_init(&lc.calls, 0);
    struct unc_config c = unc_default_config();
    c.samples = 600;
    c.v0_lo = 0, c.v0_hi = 1;
    c.eps_min = 1e-2, c.eps_max = 1e-1;
    c.eps_count = 4;
    struct unc_job *j = unc_job_new(&c, slow_line, &lc);
    CHECK_INT(job_start(unc_lifecycle(j), 2, 0), 0);
    int last = 0;
    while (!job_finished(unc_lifecycle(j))) {
        struct unc_result r;
        int n = unc_job_snapshot(j, &r);
        CHECK(n >= 0 && n <= 600);
        CHECK_INT(r.samples, n);
        for (int k = 0; k < 4; k++)
            CHECK(r.uncertain[k] <= n);
        last = n;
        uint64_t done, total;
        job_progress(unc_lifecycle(j), &done, &total);
        CHECK(done <= total);
    }
    (void)last;
    CHECK_INT(job_wait(unc_lifecycle(j)), 0);
    struct unc_result r;
    CHECK_INT(unc_job_snapshot(j, &r), 600);
    CHECK(isnan(r.bootstrap_err));
    CHECK_INT(unc_job_result(j, &r), 0);
    CHECK(isfinite(r.bootstrap_err));
    unc_job_free(j);
    /* freeing a running job cancels it */
    j = unc_job_new(&c, slow_line, &lc);
    CHECK_INT(job_start(unc_lifecycle(j), 2, 0), 0);
    unc_job_free(j);
}
