/* saddleview.c: the saddle's measure and orbits as background jobs; see
 * include/saddleview.h. */
#include "saddleview.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "flight.h"
#include "saddlejob.h"
#include "section.h"
#include "seek.h"
#include "xalloc.h"

enum { SV_MEASURE, SV_ORBITS };

struct saddleview {
    int kind;
    struct job *job;
    atomic_int cancel;           /* saddle_job_run's flag, set with the job's */
    struct model_params p;
    double s0;
    uint64_t seed;
    struct saddle_target tg[8];
    int ntg;
    /* measure */
    struct map_state *pts;
    int npts;
    double kappa, lambda[2];
    int runs;
    /* orbits */
    int norb;
    double *cross;
    int ncross;
};

static int measure_work(struct job *job, void *arg, int threads)
{
    (void)job;
    struct saddleview *sv = arg;
    struct saddle_job j;
    memset(&j, 0, sizeof j);
    j.p = sv->p;
    j.tg = sv->tg;
    j.ntg = sv->ntg;
    j.cfg = saddle_default_config();
    j.cfg.max_impacts = SADDLEVIEW_MAX_IMPACTS;
    j.samples = SADDLEVIEW_SAMPLES;
    j.seed = sv->seed;
    j.s0 = sv->s0;
    j.vmin = -3;
    j.vmax = 3;
    j.pts_per_run = SADDLEVIEW_PTS_PER_RUN;
    int rc = saddle_job_run(&j, threads, NULL, &sv->cancel);
    if (rc == 0) {
        int n = 0;
        for (int i = 0; i < j.samples; i++)
            n += j.runs[i].npts;
        sv->pts = xcalloc((size_t)(n > 0 ? n : 1), sizeof *sv->pts);
        for (int i = 0; i < j.samples; i++) {
            memcpy(sv->pts + sv->npts, j.pts + (size_t)i * SADDLEVIEW_PTS_PER_RUN,
                   (size_t)j.runs[i].npts * sizeof *sv->pts);
            sv->npts += j.runs[i].npts;
        }
        struct saddle_escape e;
        sv->kappa = saddle_escape_fit(j.T, j.censored, j.samples, SADDLEVIEW_T0, &e) == 0
                        ? e.kappa
                        : (double)NAN;
        saddle_job_exponents(&j, sv->lambda, NULL, NULL);
        sv->runs = j.samples;
    }
    saddle_job_free(&j);
    return rc;
}

/* The crossings of s = s0 by the flight after impact x of an orbit. */
static void orbit_crossings(struct saddleview *sv, const struct map_state *x)
{
    struct map_state next;
    struct map_step_info info;
    enum map_status st = map_step(&sv->p, sv->p.alpha, x, &next, &info);
    if (st != MAP_OK && st != MAP_STUCK)
        return;
    struct flight f;
    flight_init(&f, sv->p.alpha, sv->p.beta, sv->p.gamma, info.launch_phase, info.launch_s,
                info.launch_v);
    enum { LOCAL = 16 };
    double t[LOCAL];
    int n = section_crossings(&f, info.delta - info.stick_time, sv->s0, t, LOCAL);
    for (int i = 0; i < n && i < LOCAL && sv->ncross < SADDLEVIEW_MAX_CROSS; i++) {
        struct flight_point q;
        flight_eval(&f, t[i], &q);
        double ph = fmod(info.launch_phase + t[i], MODEL_TWO_PI);
        sv->cross[2 * sv->ncross] = q.v;
        sv->cross[2 * sv->ncross + 1] = ph < 0 ? ph + MODEL_TWO_PI : ph;
        sv->ncross++;
    }
}

static void orbits_item(void *ctx, uint64_t i, int worker)
{
    (void)i;
    (void)worker;
    struct saddleview *sv = ctx;
    struct cont_orbit *o = xcalloc(SADDLEVIEW_MAX_ORBITS, sizeof *o);
    int n = seek_orbits(&sv->p, SADDLEVIEW_ORBIT_QMAX, o, SADDLEVIEW_MAX_ORBITS);
    sv->cross = xcalloc(2 * SADDLEVIEW_MAX_CROSS, sizeof *sv->cross);
    for (int k = 0; k < n; k++) {
        if (o[k].stable)
            continue;
        sv->norb++;
        for (int j = 0; j < o[k].q; j++)
            orbit_crossings(sv, &o[k].pts[j]);
    }
    free(o);
}

static int orbits_work(struct job *job, void *arg, int threads)
{
    (void)threads;
    return job_for(job, 1, 1, orbits_item, arg);
}

static struct saddleview *sv_new(int kind, const struct model_params *p, double s0)
{
    if (!p || model_params_check(p, 0) != 0 || !(s0 > -1 && s0 < 0))
        return NULL;
    struct saddleview *sv = xcalloc(1, sizeof *sv);
    sv->kind = kind;
    sv->p = *p;
    sv->s0 = s0;
    sv->kappa = (double)NAN;
    sv->lambda[0] = sv->lambda[1] = (double)NAN;
    atomic_init(&sv->cancel, 0);
    sv->job = job_new(kind == SV_MEASURE ? measure_work : orbits_work, sv, 1);
    return sv;
}

struct saddleview *saddleview_measure_new(const struct model_params *p,
                                          const struct saddle_target *tg, int ntg, double s0,
                                          uint64_t seed)
{
    if (ntg < 0 || ntg > 8 || (ntg > 0 && !tg))
        return NULL;
    struct saddleview *sv = sv_new(SV_MEASURE, p, s0);
    if (!sv)
        return NULL;
    if (ntg > 0)
        memcpy(sv->tg, tg, (size_t)ntg * sizeof *tg);
    sv->ntg = ntg;
    sv->seed = seed;
    return sv;
}

struct saddleview *saddleview_orbits_new(const struct model_params *p, double s0)
{
    return sv_new(SV_ORBITS, p, s0);
}

void saddleview_free(struct saddleview *sv)
{
    if (!sv)
        return;
    atomic_store(&sv->cancel, 1);
    job_free(sv->job); /* cancels and joins */
    free(sv->pts);
    free(sv->cross);
    free(sv);
}

struct job *saddleview_lifecycle(struct saddleview *sv) { return sv->job; }
const struct model_params *saddleview_params(const struct saddleview *sv) { return &sv->p; }

int saddleview_ready(const struct saddleview *sv)
{
    return job_finished(sv->job) && !job_cancelled(sv->job) && job_wait(sv->job) == 0;
}

const struct map_state *saddleview_points(const struct saddleview *sv, int *n)
{
    int ok = sv->kind == SV_MEASURE && saddleview_ready(sv);
    *n = ok ? sv->npts : 0;
    return ok ? sv->pts : NULL;
}

void saddleview_stats(const struct saddleview *sv, double *kappa, double lambda[2], int *runs)
{
    int ok = sv->kind == SV_MEASURE && saddleview_ready(sv);
    if (kappa)
        *kappa = ok ? sv->kappa : (double)NAN;
    if (lambda) {
        lambda[0] = ok ? sv->lambda[0] : (double)NAN;
        lambda[1] = ok ? sv->lambda[1] : (double)NAN;
    }
    if (runs)
        *runs = ok ? sv->runs : 0;
}

int saddleview_orbit_count(const struct saddleview *sv)
{
    return sv->kind == SV_ORBITS && saddleview_ready(sv) ? sv->norb : 0;
}

const double *saddleview_crossings(const struct saddleview *sv, int *nx)
{
    int ok = sv->kind == SV_ORBITS && saddleview_ready(sv);
    *nx = ok ? sv->ncross : 0;
    return ok ? sv->cross : NULL;
}
