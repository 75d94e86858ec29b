/* contjob.c: continuation across an alpha window and the orbit search on
 * the job lifecycle; see include/contjob.h. */
#include "contjob.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "seek.h"
#include "xalloc.h"

enum { SLOTS_PER_SEED = 4 };

struct found {
    int ok;                 /* within max_dist: continued */
    int near;               /* an orbit found, too far */
    struct cont_orbit orb;
    double dist;
    int candidates;
};

struct contjob {
    struct job *job;
    struct contjob_seed seed[CONTJOB_MAX_SEEDS];
    int n;
    double lo, hi;
    struct found found[CONTJOB_MAX_SEEDS];
    struct cont_result res[CONTJOB_MAX_SEEDS * SLOTS_PER_SEED];
    unsigned char used[CONTJOB_MAX_SEEDS * SLOTS_PER_SEED];
};

/* The start orbit of seed k, or NULL (a find that found nothing). */
static const struct cont_orbit *start_of(const struct contjob *j, int k)
{
    if (!j->seed[k].find)
        return &j->seed[k].orb;
    return j->found[k].ok ? &j->found[k].orb : NULL;
}

static void find_item(void *ctx, uint64_t i, int worker)
{
    (void)worker;
    struct contjob *j = ctx;
    const struct contjob_seed *sd = &j->seed[i];
    struct found *f = &j->found[i];
    memset(f, 0, sizeof *f);
    if (!sd->find)
        return;
    struct cont_orbit *orbs = xcalloc(CONTJOB_FIND_CAP, sizeof *orbs);
    int n = seek_orbits(&sd->p, CONTJOB_FIND_QMAX, orbs, CONTJOB_FIND_CAP);
    f->candidates = n > 0 ? n : 0;
    int b = n > 0 ? seek_nearest(orbs, n, sd->tau, sd->max_dist, &f->dist) : -1;
    if (b >= 0) {
        f->orb = orbs[b];
        f->ok = f->dist <= sd->max_dist;
        f->near = !f->ok;
    }
    free(orbs);
}

static void run_slot(struct contjob *j, int slot, const struct cont_orbit *start, double target)
{
    struct cont_config cfg = cont_default_config(CONT_ALPHA, target);
    cfg.step_max = CONTJOB_STEP_MAX;
    cfg.max_segments = CONTJOB_SEGMENTS;
    if (cont_run(start, &cfg, &j->res[slot]) == 0)
        j->used[slot] = 1;
}

/* Pass 2: item i = seed i / 2, down (even) or up (odd). */
static void run_item(void *ctx, uint64_t i, int worker)
{
    (void)worker;
    struct contjob *j = ctx;
    int k = (int)(i / 2), up = (int)(i % 2);
    const struct cont_orbit *o = start_of(j, k);
    if (!o)
        return;
    double a = o->p.alpha;
    if ((up && a >= j->hi) || (!up && a <= j->lo))
        return;
    run_slot(j, k * SLOTS_PER_SEED + up, o, up ? j->hi : j->lo);
}

/* Pass 3: the follow-on of run i (see the header). */
static void follow_item(void *ctx, uint64_t i, int worker)
{
    (void)worker;
    struct contjob *j = ctx;
    int k = (int)(i / 2), up = (int)(i % 2);
    int slot = k * SLOTS_PER_SEED + up;
    if (!j->used[slot])
        return;
    const struct cont_result *r = &j->res[slot];
    if (r->nseg < 1 || r->seg[0].stop != CONT_STOP_WINDOW || r->seg[0].count < 2)
        return;
    const struct cont_point *end = &r->pts[r->seg[0].first + r->seg[0].count - 1];
    double target = up ? j->lo : j->hi; /* came back: on to the other end */
    if ((target > end->param && end->param >= j->hi) || (target < end->param && end->param <= j->lo))
        return;
    run_slot(j, k * SLOTS_PER_SEED + 2 + up, &end->orb, target);
}

static int work(struct job *job, void *arg, int threads)
{
    struct contjob *j = arg;
    uint64_t n = (uint64_t)j->n;
    if (job_for(job, n, threads, find_item, j) != 0)
        return -1;
    if (job_for(job, 2 * n, threads, run_item, j) != 0)
        return -1;
    return job_for(job, 2 * n, threads, follow_item, j);
}

struct contjob *contjob_new(const struct contjob_seed *seeds, int n, double lo, double hi)
{
    if (!seeds || n < 1 || n > CONTJOB_MAX_SEEDS || !(lo < hi) || !isfinite(lo) || !isfinite(hi))
        return NULL;
    struct contjob *j = xcalloc(1, sizeof *j);
    memcpy(j->seed, seeds, (size_t)n * sizeof *seeds);
    j->n = n;
    j->lo = lo;
    j->hi = hi;
    j->job = job_new(work, j, 5 * (uint64_t)n);
    return j;
}

void contjob_free(struct contjob *j)
{
    if (!j)
        return;
    job_free(j->job); /* cancels and joins a background run */
    for (int i = 0; i < CONTJOB_MAX_SEEDS * SLOTS_PER_SEED; i++)
        if (j->used[i])
            cont_result_free(&j->res[i]);
    free(j);
}

struct job *contjob_lifecycle(struct contjob *j) { return j->job; }
int contjob_nseeds(const struct contjob *j) { return j->n; }
double contjob_lo(const struct contjob *j) { return j->lo; }
double contjob_hi(const struct contjob *j) { return j->hi; }

int contjob_found(const struct contjob *j, int k, struct cont_orbit *out, double *dist,
                  int *candidates)
{
    if (k < 0 || k >= j->n || !j->seed[k].find) {
        if (candidates)
            *candidates = 0;
        return -1;
    }
    const struct found *f = &j->found[k];
    if (candidates)
        *candidates = f->candidates;
    if (!f->ok && !f->near)
        return -1;
    if (out)
        *out = f->orb;
    if (dist)
        *dist = f->dist;
    return f->ok ? 0 : 1;
}

int contjob_nruns(const struct contjob *j) { return j->n * SLOTS_PER_SEED; }

const struct cont_result *contjob_run(const struct contjob *j, int i, int *owner)
{
    if (i < 0 || i >= j->n * SLOTS_PER_SEED || !j->used[i])
        return NULL;
    if (owner)
        *owner = j->seed[i / SLOTS_PER_SEED].owner;
    return &j->res[i];
}

