/* hopsweep.c: the sigma x seeds hop-statistics job; contract in
 * include/hopsweep.h.
 *
 * Each run writes its record into runs[i] and then sets done[i] with
 * release order; readers test done[i] with acquire order before copying.
 * The per-sigma pools hold only integer counts (and integer-valued double
 * sums, exact below 2^53), so merging them in completion order gives the
 * same numbers on any thread count; the Lyapunov mean over seeds is summed
 * in seed order from the run records at read time, for the same reason.
 */
#include "hopsweep.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "orbit.h"
#include "xalloc.h"

/* impacts between cancel checks and progress updates inside a run */
#define RUN_CHUNK 4096

struct hopsweep {
    struct hopsweep_config cfg;
    double *sigma;
    struct attr_set set;
    int has_start;
    struct map_state start;      /* the cycle point started on */
    int nruns;
    struct hopsweep_run *runs;
    atomic_int *done;
    atomic_int ndone;
    atomic_uint_fast64_t impacts_done;
    pthread_mutex_t lock;        /* guards pool[] */
    struct hop_tracker *pool;    /* per sigma */
    int *failed;                 /* per sigma, under lock */
    struct job *job;             /* the lifecycle: run, cancel, progress, timing */
};

static int hopsweep_work(struct job *job, void *arg, int threads);

void hopsweep_default_config(struct hopsweep_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->p = model_paper_params();
    cfg->seeds = 5;
    cfg->seed = 1;
    cfg->impacts = 50000;
    cfg->start = "A";
    cfg->s0 = MODEL_DEFAULT_S0;
    cfg->v0 = MODEL_DEFAULT_V0;
    cfg->tau0 = MODEL_DEFAULT_TAU0;
    cfg->rule.tol = HOP_DEFAULT_TOL;
    cfg->rule.confirm = HOP_DEFAULT_CONFIRM;
    cfg->lyapunov = 1;
    cfg->threads = 0;
}

static void found_list(const struct attr_set *set, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = 0;
    for (int i = 0; i < set->n && k + 16 < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s", i ? ", " : "", set->a[i].label);
    if (set->n == 0)
        snprintf(buf, len, "none");
}

struct hopsweep *hopsweep_create(const struct hopsweep_config *cfg,
                                 const struct attr_set *set, char *err, size_t errlen)
{
    const char *why = 0;
    if (model_params_check(&cfg->p, &why) != 0) {
        snprintf(err, errlen, "bad parameters: %s", why);
        return 0;
    }
    if (hop_rule_check(&cfg->rule, &why) != 0) {
        snprintf(err, errlen, "%s", why);
        return 0;
    }
    if (cfg->nsigma < 1 || cfg->nsigma > HOPSWEEP_MAX_SIGMA || !cfg->sigma) {
        snprintf(err, errlen, "between 1 and %d sigma values are allowed", HOPSWEEP_MAX_SIGMA);
        return 0;
    }
    for (int j = 0; j < cfg->nsigma; j++)
        if (!(cfg->sigma[j] >= 0 && cfg->sigma[j] < 1)) {
            snprintf(err, errlen, "sigma %g is outside [0, 1)", cfg->sigma[j]);
            return 0;
        }
    if (cfg->seeds < 1 || cfg->seeds > HOPSWEEP_MAX_SEEDS) {
        snprintf(err, errlen, "seeds must be in [1, %d]", HOPSWEEP_MAX_SEEDS);
        return 0;
    }
    if (cfg->impacts < 1) {
        snprintf(err, errlen, "impacts must be >= 1");
        return 0;
    }
    long long nruns = (long long)cfg->nsigma * cfg->seeds;
    if (nruns > HOPSWEEP_MAX_RUNS) {
        snprintf(err, errlen, "%lld runs (sigma values x seeds) is more than %d", nruns,
                 HOPSWEEP_MAX_RUNS);
        return 0;
    }
    if ((double)nruns * (double)cfg->impacts > HOPSWEEP_MAX_WORK) {
        snprintf(err, errlen, "%.3g impacts in all is more than %.0e", (double)nruns * (double)cfg->impacts,
                 HOPSWEEP_MAX_WORK);
        return 0;
    }
    if (!cfg->start && (!isfinite(cfg->s0) || cfg->s0 < -1 || cfg->s0 > 0 ||
                        !isfinite(cfg->v0) || !isfinite(cfg->tau0))) {
        snprintf(err, errlen, "bad initial condition");
        return 0;
    }
    struct hopsweep *hs = xcalloc(1, sizeof *hs);
    if (set) {
        hs->set = *set;
    } else {
        struct attr_config ac = attr_default_config();
        if (attr_find(&cfg->p, &ac, &hs->set) != 0) {
            snprintf(err, errlen, "could not find the attractors at alpha %g", cfg->p.alpha);
            free(hs);
            return 0;
        }
    }
    if (cfg->start) {
        int k = attr_by_label(&hs->set, cfg->start);
        if (k < 0 || hs->set.a[k].kind != ATTR_PERIODIC) {
            char list[128];
            found_list(&hs->set, list, sizeof list);
            snprintf(err, errlen, "no periodic attractor %s at alpha %g (found: %s)", cfg->start,
                     cfg->p.alpha, list);
            free(hs);
            return 0;
        }
        hs->has_start = 1;
        hs->start = hs->set.a[k].cyc.pts[0];
    }
    hs->cfg = *cfg;
    hs->cfg.start = 0;          /* not kept: the caller owns the string */
    hs->sigma = xmalloc(sizeof(double) * (size_t)cfg->nsigma);
    memcpy(hs->sigma, cfg->sigma, sizeof(double) * (size_t)cfg->nsigma);
    hs->cfg.sigma = hs->sigma;
    hs->nruns = (int)nruns;
    hs->runs = xcalloc((size_t)nruns, sizeof *hs->runs);
    hs->done = xcalloc((size_t)nruns, sizeof *hs->done);
    for (int i = 0; i < hs->nruns; i++)
        atomic_init(&hs->done[i], 0);
    atomic_init(&hs->ndone, 0);
    atomic_init(&hs->impacts_done, 0);
    pthread_mutex_init(&hs->lock, 0);
    hs->pool = xcalloc((size_t)cfg->nsigma, sizeof *hs->pool);
    hs->failed = xcalloc((size_t)cfg->nsigma, sizeof *hs->failed);
    int nattr = hs->set.n > 0 ? hs->set.n : 1;
    for (int j = 0; j < cfg->nsigma; j++)
        hop_init(&hs->pool[j], &cfg->rule, nattr);
    hs->job = job_new(hopsweep_work, hs, (uint64_t)hs->nruns);
    return hs;
}

void hopsweep_destroy(struct hopsweep *hs)
{
    if (!hs)
        return;
    job_free(hs->job); /* cancels and joins a background run */
    pthread_mutex_destroy(&hs->lock);
    free(hs->sigma);
    free(hs->runs);
    free(hs->done);
    free(hs->pool);
    free(hs->failed);
    free(hs);
}

const struct attr_set *hopsweep_attrs(const struct hopsweep *hs) { return &hs->set; }
int hopsweep_nsigma(const struct hopsweep *hs) { return hs->cfg.nsigma; }
int hopsweep_nruns(const struct hopsweep *hs) { return hs->nruns; }

int hopsweep_start_state(const struct hopsweep *hs, struct map_state *x)
{
    if (hs->has_start && x)
        *x = hs->start;
    return hs->has_start;
}

static void run_item(void *ctx, uint64_t index, int worker)
{
    struct hopsweep *hs = ctx;
    int i = (int)index;
    if (atomic_load_explicit(&hs->done[i], memory_order_acquire))
        return;                                  /* done by an earlier call */
    const struct hopsweep_config *c = &hs->cfg;
    int j = i % c->nsigma, k = i / c->nsigma;
    double s0 = c->s0, v0 = c->v0, tau0 = c->tau0;
    if (hs->has_start) {                         /* on the wall, moving into it: */
        s0 = hs->start.s;                        /* the first impact is at once, */
        v0 = hs->start.v;                        /* exactly on the cycle point */
        tau0 = hs->start.phase;
    }
    struct orbit o;
    struct hop_tracker tr;
    int nattr = hs->set.n > 0 ? hs->set.n : 1;
    hop_init(&tr, &c->rule, nattr);
    struct hopsweep_run rec = {.sigma = hs->sigma[j], .sigma_index = j, .seed_index = k};
    if (orbit_init(&o, &c->p, hs->sigma[j], c->seed, (uint64_t)k, s0, v0, tau0, c->lyapunov) != 0) {
        rec.status = MAP_BAD_INPUT;
    } else {
        uint64_t n = 0, counted = 0;
        while (n < c->impacts) {
            uint64_t end = n + RUN_CHUNK < c->impacts ? n + RUN_CHUNK : c->impacts;
            for (; n < end; n++) {
                enum map_status st = orbit_advance(&o, 0);
                if (st != MAP_OK && st != MAP_STUCK) {
                    rec.status = (int)st;
                    break;
                }
                hop_feed_state(&tr, &hs->set, &o.st);
            }
            atomic_fetch_add(&hs->impacts_done, (uint_fast64_t)(n - counted));
            counted = n;
            if (rec.status)
                break;
            if (job_cancelled(hs->job))
                return;                          /* not recorded */
        }
    }
    hop_summary(&tr, c->lyapunov ? &o.lyap : 0, &rec.st);
    /* record, pool and done flag change together under the lock, so a
     * reader holding it sees the pool of exactly the runs marked done */
    pthread_mutex_lock(&hs->lock);
    hs->runs[i] = rec;
    hop_merge(&hs->pool[j], &tr);
    if (rec.status)
        hs->failed[j]++;
    atomic_store_explicit(&hs->done[i], 1, memory_order_release);
    pthread_mutex_unlock(&hs->lock);
    atomic_fetch_add(&hs->ndone, 1);
}

static int hopsweep_work(struct job *job, void *arg, int threads)
{
    struct hopsweep *hs = arg;
    int rc = job_for(job, (uint64_t)hs->nruns, threads, run_item, hs);
    return rc == 0 && atomic_load(&hs->ndone) == hs->nruns ? 0 : -1;
}

int hopsweep_run(struct hopsweep *hs, const struct job_sink *sink, atomic_int *cancel)
{
    return job_run(hs->job, hs->cfg.threads, sink, cancel);
}

struct job *hopsweep_lifecycle(const struct hopsweep *hs) { return hs->job; }

int hopsweep_get_run(const struct hopsweep *hs, int i, struct hopsweep_run *out)
{
    if (i < 0 || i >= hs->nruns)
        return 0;
    struct hopsweep *m = (struct hopsweep *)(uintptr_t)hs; /* atomics need non-const */
    if (!atomic_load_explicit(&m->done[i], memory_order_acquire))
        return 0;
    if (out)
        *out = hs->runs[i];
    return 1;
}

int hopsweep_point(const struct hopsweep *hs, int j, struct hopsweep_point *out)
{
    memset(out, 0, sizeof *out);
    if (j < 0 || j >= hs->cfg.nsigma)
        return 0;
    struct hopsweep *m = (struct hopsweep *)(uintptr_t)hs;
    out->sigma = hs->sigma[j];
    out->seeds = hs->cfg.seeds;
    double sum = 0, sumsq = 0;
    int nl = 0, done = 0;
    pthread_mutex_lock(&m->lock);
    for (int k = 0; k < hs->cfg.seeds; k++) {
        struct hopsweep_run r;
        if (!hopsweep_get_run(hs, k * hs->cfg.nsigma + j, &r))
            continue;
        done++;
        if (isfinite(r.st.lyapunov_max)) {
            sum += r.st.lyapunov_max;
            sumsq += r.st.lyapunov_max * r.st.lyapunov_max;
            nl++;
        }
    }
    out->pool = hs->pool[j];
    out->failed = hs->failed[j];
    pthread_mutex_unlock(&m->lock);
    out->seeds_done = done;
    hop_summary(&out->pool, 0, &out->st);
    out->lyapunov_mean = nl ? sum / nl : (double)NAN;
    out->lyapunov_err = (double)NAN;
    if (nl > 1) {
        double mean = sum / nl, var = (sumsq - nl * mean * mean) / (nl - 1);
        out->lyapunov_err = sqrt(var > 0 ? var / nl : 0);
    }
    out->st.lyapunov_max = out->lyapunov_mean;
    return out->seeds_done;
}

double hopsweep_onset(const struct hopsweep *hs)
{
    double best = (double)NAN;
    for (int i = 0; i < hs->nruns; i++) {
        struct hopsweep_run r;
        if (hopsweep_get_run(hs, i, &r) && r.st.hops > 0 && !(r.sigma >= best))
            best = r.sigma;
    }
    return best;
}

int hopsweep_runs_done(const struct hopsweep *hs)
{
    struct hopsweep *m = (struct hopsweep *)(uintptr_t)hs;
    return atomic_load(&m->ndone);
}

uint64_t hopsweep_impacts_done(const struct hopsweep *hs)
{
    struct hopsweep *m = (struct hopsweep *)(uintptr_t)hs;
    return (uint64_t)atomic_load(&m->impacts_done);
}
