/* uncertainty.c: the uncertainty-exponent job, the log-log fit and the
 * bootstrap; method and references in include/uncertainty.h. */
#include "uncertainty.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"
#include "xalloc.h"

struct unc_config unc_default_config(void)
{
    struct unc_config c = {
        .samples = 3000, .v0_lo = -3, .v0_hi = 3, .tau0_lo = 0, .tau0_hi = MODEL_TWO_PI,
        .eps_min = 1e-10, .eps_max = 1e-2, .eps_count = 12, .seed = 1, .bootstrap = 200,
    };
    return c;
}

int unc_config_check(const struct unc_config *c, const char **why)
{
    const char *w = 0;
    if (c->samples < 1 || c->samples > UNC_MAX_SAMPLES)
        w = "samples must be 1 .. 1e7";
    else if (!isfinite(c->v0_lo) || !isfinite(c->v0_hi) || !(c->v0_lo < c->v0_hi))
        w = "the v0 range must be finite with lo < hi";
    else if (!isfinite(c->tau0_lo) || !isfinite(c->tau0_hi) || !(c->tau0_lo < c->tau0_hi))
        w = "the tau0 range must be finite with lo < hi";
    else if (c->eps_count < 1 || c->eps_count > UNC_MAX_EPS)
        w = "eps_count must be 1 .. 64";
    else if (!isfinite(c->eps_min) || !isfinite(c->eps_max) || !(c->eps_min > 0) ||
             !(c->eps_max >= c->eps_min) || (c->eps_count > 1 && !(c->eps_max > c->eps_min)))
        w = "eps needs 0 < eps_min < eps_max";
    else if (c->bootstrap < 0 || c->bootstrap > 100000)
        w = "bootstrap must be 0 .. 100000";
    if (why)
        *why = w;
    return w ? -1 : 0;
}

void unc_eps_list(const struct unc_config *c, double *eps)
{
    if (c->eps_count == 1) {
        eps[0] = c->eps_min;
        return;
    }
    double l0 = log(c->eps_min), l1 = log(c->eps_max);
    for (int k = 0; k < c->eps_count; k++)
        eps[k] = exp(l0 + (l1 - l0) * k / (c->eps_count - 1));
    eps[0] = c->eps_min; /* the ends exactly as given */
    eps[c->eps_count - 1] = c->eps_max;
}

/* Ordinary least squares y = a + b x with x = ln eps, y = ln f, over the
 * points with f > 0: b = Sxy / Sxx about the means (two-pass, so no
 * cancellation), se(b) = sqrt(RSS / (n - 2) / Sxx). */
int unc_fit_loglog(const double *eps, const double *f, int n, struct unc_fit *out)
{
    out->slope = out->slope_err = out->intercept = (double)NAN;
    out->points = out->skipped = 0;
    double sx = 0, sy = 0;
    int m = 0;
    for (int k = 0; k < n; k++) {
        if (f[k] > 0) {
            sx += log(eps[k]);
            sy += log(f[k]);
            m++;
        } else {
            out->skipped++;
        }
    }
    out->points = m;
    if (m < 2)
        return -1;
    double mx = sx / m, my = sy / m, sxx = 0, sxy = 0;
    for (int k = 0; k < n; k++)
        if (f[k] > 0) {
            double dx = log(eps[k]) - mx, dy = log(f[k]) - my;
            sxx += dx * dx;
            sxy += dx * dy;
        }
    if (!(sxx > 0))
        return -1;
    double b = sxy / sxx, a = my - b * mx;
    out->slope = b;
    out->intercept = a;
    if (m > 2) {
        double rss = 0;
        for (int k = 0; k < n; k++)
            if (f[k] > 0) {
                double r = log(f[k]) - (a + b * log(eps[k]));
                rss += r * r;
            }
        out->slope_err = sqrt(rss / (m - 2) / sxx);
    }
    return 0;
}

/* ---- the job ---------------------------------------------------------------- */

struct unc_job {
    struct unc_config cfg;
    basin_classify_fn classify;
    const void *ctx;
    int slots;                        /* 1 + 2 eps_count */
    double eps[UNC_MAX_EPS];
    double *v0, *tau0;                /* the samples */
    atomic_schar *code;               /* samples * slots */
    atomic_int *slots_done;           /* per sample */
    atomic_uint_fast64_t impacts;
    struct job *job;                  /* the lifecycle: run, cancel, progress, timing */
};

static int unc_work(struct job *job, void *arg, int threads);

struct unc_job *unc_job_new(const struct unc_config *cfg, basin_classify_fn classify,
                            const void *ctx)
{
    if (unc_config_check(cfg, 0) != 0 || !classify)
        return 0;
    struct unc_job *J = xcalloc(1, sizeof *J);
    J->cfg = *cfg;
    J->classify = classify;
    J->ctx = ctx;
    J->slots = 1 + 2 * cfg->eps_count;
    unc_eps_list(cfg, J->eps);
    size_t N = (size_t)cfg->samples;
    J->v0 = xmalloc(N * sizeof *J->v0);
    J->tau0 = xmalloc(N * sizeof *J->tau0);
    J->code = xmalloc(N * (size_t)J->slots * sizeof *J->code);
    J->slots_done = xmalloc(N * sizeof *J->slots_done);
    for (size_t i = 0; i < N; i++) {
        struct rng g;
        rng_seed(&g, cfg->seed, UNC_STREAM_SAMPLES + i);
        J->v0[i] = cfg->v0_lo + (cfg->v0_hi - cfg->v0_lo) * rng_uniform(&g);
        J->tau0[i] = cfg->tau0_lo + (cfg->tau0_hi - cfg->tau0_lo) * rng_uniform(&g);
        atomic_init(&J->slots_done[i], 0);
    }
    for (size_t k = 0; k < N * (size_t)J->slots; k++)
        atomic_init(&J->code[k], (signed char)BASIN_PENDING);
    atomic_init(&J->impacts, 0);
    J->job = job_new(unc_work, J, (uint64_t)cfg->samples * (uint64_t)J->slots);
    return J;
}

/* The initial condition of slot s of sample i: the sample itself (s = 0),
 * or v0 -+ eps_k (s = 2k + 1, 2k + 2). */
static double slot_v0(const struct unc_job *J, uint64_t i, int s)
{
    double v0 = J->v0[i];
    if (s > 0) {
        double e = J->eps[(s - 1) / 2];
        v0 = s % 2 ? v0 - e : v0 + e;
    }
    return v0;
}

static void store_code(struct unc_job *J, uint64_t index, int code)
{
    if (code < -127 || code > 127)
        code = ATTR_FAILED;
    atomic_store_explicit(&J->code[index], (signed char)code, memory_order_relaxed);
}

static void unc_item(void *ctx, uint64_t index, int worker)
{
    (void)worker;
    struct unc_job *J = ctx;
    uint64_t i = index / (uint64_t)J->slots;
    int s = (int)(index % (uint64_t)J->slots);
    int used = 0;
    store_code(J, index, J->classify(J->ctx, slot_v0(J, i, s), J->tau0[i], &used));
    atomic_fetch_add_explicit(&J->slots_done[i], 1, memory_order_release);
    atomic_fetch_add_explicit(&J->impacts, (uint64_t)(used > 0 ? used : 0), memory_order_relaxed);
}

/* With the real map (classify is basin_attr_classify) the initial
 * conditions go through attr_classify_ic_batch (its lanes step as map_step
 * does, bit for bit, so the codes are attr_classify_ic's) in groups of
 * whole samples, at most UNC_GROUP_ICS initial conditions (job_for_ranges
 * hands them out; the job's items stay one per initial condition). */
#define UNC_GROUP_ICS 256

static int group_samples(const struct unc_job *J)
{
    int g = UNC_GROUP_ICS / J->slots;
    return g > 0 ? g : 1;
}

static void unc_group(void *ctx, uint64_t k0, uint64_t k1, int worker)
{
    (void)worker;
    struct unc_job *J = ctx;
    uint64_t i0 = k0 / (uint64_t)J->slots, i1 = k1 / (uint64_t)J->slots;
    int n = (int)(k1 - k0);
    double *v0 = xmalloc(2 * (size_t)n * sizeof *v0), *tau0 = v0 + n;
    int *code = xmalloc(2 * (size_t)n * sizeof *code), *used = code + n;
    for (int k = 0; k < n; k++) {
        uint64_t i = i0 + (uint64_t)(k / J->slots);
        v0[k] = slot_v0(J, i, k % J->slots);
        tau0[k] = J->tau0[i];
    }
    const struct basin_attr_ctx *a = J->ctx;
    attr_classify_ic_batch(a->set, a->s0, v0, tau0, n, a->max_impacts, code, used);
    uint64_t total = 0;
    for (int k = 0; k < n; k++) {
        store_code(J, k0 + (uint64_t)k, code[k]);
        total += (uint64_t)(used[k] > 0 ? used[k] : 0);
    }
    for (uint64_t i = i0; i < i1; i++)
        atomic_fetch_add_explicit(&J->slots_done[i], J->slots, memory_order_release);
    atomic_fetch_add_explicit(&J->impacts, total, memory_order_relaxed);
    free(v0);
    free(code);
}

static int unc_work(struct job *job, void *arg, int threads)
{
    struct unc_job *J = arg;
    uint64_t total = (uint64_t)J->cfg.samples * (uint64_t)J->slots;
    if (J->classify == basin_attr_classify && J->ctx)
        return job_for_ranges(job, total, (uint64_t)group_samples(J) * (uint64_t)J->slots,
                              threads, unc_group, J);
    return job_for(job, total, threads, unc_item, J);
}

int unc_job_run(struct unc_job *J, int threads, const struct job_sink *sink)
{
    return job_run(J->job, threads, sink, 0);
}

void unc_job_cancel(struct unc_job *J) { job_cancel(J->job); }

struct job *unc_lifecycle(const struct unc_job *J) { return J->job; }

/* Uncertain flags of sample i (complete): flags[k] = 1 when the codes at
 * v0 - eps_k, v0, v0 + eps_k are not all equal. */
static void sample_flags(const struct unc_job *J, size_t i, unsigned char *flags)
{
    const atomic_schar *c = J->code + i * (size_t)J->slots;
    int mid = atomic_load_explicit(&c[0], memory_order_relaxed);
    for (int k = 0; k < J->cfg.eps_count; k++) {
        int lo = atomic_load_explicit(&c[2 * k + 1], memory_order_relaxed);
        int hi = atomic_load_explicit(&c[2 * k + 2], memory_order_relaxed);
        flags[k] = lo != mid || hi != mid;
    }
}

static void finish_result(struct unc_result *out, int samples)
{
    out->samples = samples;
    for (int k = 0; k < out->eps_count; k++) {
        double f = samples ? (double)out->uncertain[k] / samples : (double)NAN;
        out->fraction[k] = f;
        out->fraction_err[k] = samples ? sqrt(f * (1 - f) / samples) : (double)NAN;
    }
    unc_fit_loglog(out->eps, out->fraction, out->eps_count, &out->fit);
}

static int collect(const struct unc_job *J, struct unc_result *out, int need_all)
{
    memset(out, 0, sizeof *out);
    out->eps_count = J->cfg.eps_count;
    memcpy(out->eps, J->eps, sizeof out->eps);
    out->bootstrap_err = (double)NAN;
    out->impacts = (uint64_t)atomic_load(&J->impacts);
    out->seconds = job_seconds(J->job);
    unsigned char flags[UNC_MAX_EPS];
    int n = 0;
    for (size_t i = 0; i < (size_t)J->cfg.samples; i++) {
        if (atomic_load_explicit(&J->slots_done[i], memory_order_acquire) != J->slots) {
            if (need_all)
                return -1;
            continue;
        }
        sample_flags(J, i, flags);
        for (int k = 0; k < J->cfg.eps_count; k++)
            out->uncertain[k] += flags[k];
        n++;
    }
    finish_result(out, n);
    return n;
}

int unc_job_snapshot(const struct unc_job *J, struct unc_result *out)
{
    return collect(J, out, 0);
}

/* The bootstrap over the ICs (see uncertainty.h): flags of all samples in
 * one array, then B resamples with replacement, each refitted. */
static double bootstrap_err(const struct unc_job *J, int *used)
{
    int N = J->cfg.samples, E = J->cfg.eps_count, B = J->cfg.bootstrap;
    *used = 0;
    if (B < 2)
        return (double)NAN;
    unsigned char *flags = xmalloc((size_t)N * (size_t)E);
    for (int i = 0; i < N; i++)
        sample_flags(J, (size_t)i, flags + (size_t)i * (size_t)E);
    double *slope = xmalloc((size_t)B * sizeof *slope);
    int m = 0;
    for (int b = 0; b < B; b++) {
        struct rng g;
        rng_seed(&g, J->cfg.seed, UNC_STREAM_BOOTSTRAP + (uint64_t)b);
        long long cnt[UNC_MAX_EPS] = {0};
        for (int s = 0; s < N; s++) {
            int i = (int)(rng_uniform(&g) * N);
            if (i >= N)
                i = N - 1;
            const unsigned char *fl = flags + (size_t)i * (size_t)E;
            for (int k = 0; k < E; k++)
                cnt[k] += fl[k];
        }
        double f[UNC_MAX_EPS];
        for (int k = 0; k < E; k++)
            f[k] = (double)cnt[k] / N;
        struct unc_fit fit;
        if (unc_fit_loglog(J->eps, f, E, &fit) == 0)
            slope[m++] = fit.slope;
    }
    free(flags);
    *used = m;
    double sd = (double)NAN;
    if (m >= 2) { /* two-pass standard deviation */
        double mean = 0, var = 0;
        for (int b = 0; b < m; b++)
            mean += slope[b];
        mean /= m;
        for (int b = 0; b < m; b++)
            var += (slope[b] - mean) * (slope[b] - mean);
        sd = sqrt(var / (m - 1));
    }
    free(slope);
    return sd;
}

int unc_job_result(const struct unc_job *J, struct unc_result *out)
{
    if (collect(J, out, 1) < 0)
        return -1;
    out->bootstrap_err = bootstrap_err(J, &out->bootstrap);
    return 0;
}

void unc_job_free(struct unc_job *J)
{
    if (!J)
        return;
    job_free(J->job); /* cancels and joins a background run */
    free(J->v0);
    free(J->tau0);
    free(J->code);
    free(J->slots_done);
    free(J);
}
