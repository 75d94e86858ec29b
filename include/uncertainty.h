/* uncertainty: final-state sensitivity of the basins and the uncertainty
 * exponent, as a long job shared by `rattle uncertainty` and the explorer's
 * uncertainty plot.
 *
 * METHOD (Grebogi, McDonald, Ott & Yorke, "Final state sensitivity: an
 * obstruction to predictability", Phys. Lett. A 99, 415 (1983)).  N initial
 * conditions are drawn on the section: sample i from rng stream
 * UNC_STREAM_SAMPLES + i of the seed, v0 uniform in [v0_lo, v0_hi), then
 * tau0 uniform in [tau0_lo, tau0_hi).  For each of eps_count values
 * eps_k = eps_min (eps_max / eps_min)^(k / (eps_count - 1)) (log-spaced,
 * both ends included; eps_count 1 gives eps_min) the copies (v0 - eps_k,
 * tau0) and (v0 + eps_k, tau0) are classified too; the IC is uncertain at
 * eps_k when the three codes are not all equal (a code is what the
 * classifier returns: an attractor index, or other / chaotic / unresolved /
 * failed, each its own outcome).  The central IC is classified once, not
 * once per eps.  f(eps_k) = uncertain / N, with binomial error
 * sqrt(f (1 - f) / N).
 *
 * FIT.  Ordinary least squares of y = ln f against x = ln eps over the eps
 * with f > 0 (those with f = 0 are skipped and counted): slope = the
 * uncertainty exponent (f ~ eps^slope; 1 for a smooth boundary, < 1 for a
 * fractal one, near 0 for the paper's basins), its standard error
 * sqrt(RSS / (n - 2) / Sxx) (NaN with fewer than 3 points).
 * BOOTSTRAP.  The fit error ignores the correlation between the f(eps) of
 * one sample set, so the run-to-run spread is estimated too: B resamples of
 * the N ICs with replacement (resample b from rng stream
 * UNC_STREAM_BOOTSTRAP + b of the seed), each refitted the same way; the
 * bootstrap error is the standard deviation of the refitted slopes (over
 * the resamples where a fit exists; NaN if fewer than 2).
 *
 * The work is items (sample i, slot s): slot 0 the IC, slots 2k+1 and
 * 2k+2 the copies at -eps_k and +eps_k; items are handed out sample by
 * sample, so a live plot can use the samples already complete
 * (unc_job_snapshot).  Results do not depend on the thread count.
 */
#ifndef RATTLE_UNCERTAINTY_H
#define RATTLE_UNCERTAINTY_H

#include <stdint.h>

#include "basin.h"
#include "jobs.h"

#define UNC_MAX_EPS 64
#define UNC_MAX_SAMPLES 10000000
#define UNC_STREAM_SAMPLES (UINT64_C(1) << 32)
#define UNC_STREAM_BOOTSTRAP (UINT64_C(1) << 48)

struct unc_config {
    int samples;                      /* N (default 3000) */
    double v0_lo, v0_hi;              /* sampling box (default [-3, 3] x [0, 2 pi]) */
    double tau0_lo, tau0_hi;
    double eps_min, eps_max;          /* default 1e-10, 1e-2 */
    int eps_count;                    /* default 12, 1 .. UNC_MAX_EPS */
    uint64_t seed;                    /* default 1 */
    int bootstrap;                    /* resamples (default 200; 0 = none) */
};

struct unc_config unc_default_config(void);

/* 0 if usable: 1 <= samples <= UNC_MAX_SAMPLES, finite ranges lo < hi,
 * 0 < eps_min <= eps_max finite (eps_min < eps_max when eps_count > 1),
 * 1 <= eps_count <= UNC_MAX_EPS, 0 <= bootstrap <= 100000.  Else -1 and
 * *why a static description. */
int unc_config_check(const struct unc_config *c, const char **why);

/* The eps list of a config (eps_count values). */
void unc_eps_list(const struct unc_config *c, double *eps);

struct unc_fit {
    double slope, slope_err, intercept; /* ln f = intercept + slope ln eps */
    int points;                       /* eps values used (f > 0) */
    int skipped;                      /* eps values with f = 0, left out */
};

/* Fits ln f against ln eps over the n points with f > 0 (eps > 0 assumed).
 * Returns 0, or -1 with fewer than 2 usable points (slope etc. NaN). */
int unc_fit_loglog(const double *eps, const double *f, int n, struct unc_fit *out);

struct unc_result {
    int samples;                      /* samples counted (all, or the complete ones so far) */
    int eps_count;
    double eps[UNC_MAX_EPS];
    long long uncertain[UNC_MAX_EPS];
    double fraction[UNC_MAX_EPS];
    double fraction_err[UNC_MAX_EPS]; /* binomial sqrt(f (1 - f) / samples) */
    struct unc_fit fit;
    double bootstrap_err;             /* NaN unless computed (unc_job_result) */
    int bootstrap;                    /* resamples used */
    uint64_t impacts;                 /* impacts over all classifications done */
    double seconds;
};

struct unc_job; /* opaque */

/* A job classifying with classify(ctx, v0, tau0, &impacts) (thread-safe;
 * basin_attr_classify with a struct basin_attr_ctx for the real map; ctx
 * must outlive the job).  NULL for a bad config. */
struct unc_job *unc_job_new(const struct unc_config *cfg, basin_classify_fn classify,
                            const void *ctx);

/* Runs in the calling thread (threads 0 = one per core): 0 complete, -1
 * cancelled. */
int unc_job_run(struct unc_job *job, int threads, const struct job_sink *sink);
/* Async-signal-safe. */
void unc_job_cancel(struct unc_job *job);
/* The job's lifecycle (jobs.h): job_start / job_wait in the background,
 * job_finished, job_progress (classifications done and total = samples *
 * (1 + 2 eps_count)), job_seconds.  Valid until unc_job_free. */
struct job *unc_lifecycle(const struct unc_job *job);

/* While running (any thread): f(eps) and the fit over the samples complete
 * so far (no bootstrap: bootstrap_err NaN).  Returns the samples used. */
int unc_job_snapshot(const struct unc_job *job, struct unc_result *out);

/* After a complete run: everything, with the bootstrap.  0, or -1 if the
 * job did not complete. */
int unc_job_result(const struct unc_job *job, struct unc_result *out);

/* Frees (cancelling and joining a background run first). */
void unc_job_free(struct unc_job *job);

#endif
