/* attr.c: attractor finding, basin fractions and labels; see include/attr.h. */
#include "attr.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"
#include "lyap.h"
#include "rng.h"
#include "xalloc.h"

/* How often (in impacts) a running classification looks for a new cycle. */
#define DETECT_EVERY 16
/* States after the last releases remembered to close a sticking cycle. */
#define STICK_MEMO 8

struct attr_config attr_default_config(void)
{
    struct attr_config c = {
        .s0 = -0.5, .vmin = -3, .vmax = 3, .samples = 400, .seed = 1,
        .max_impacts = 20000, .qmax = 32, .detect_tol = 1e-7, .match_tol = 1e-5,
    };
    return c;
}

int attr_lower_wall_count(const struct cycle *c)
{
    int k = 0;
    for (int i = 0; i < c->q; i++)
        k += c->pts[i].s < -0.5;
    return k;
}

static int same_cycle(const struct cycle *a, const struct cycle *b, double tol)
{
    if (a->q != b->q || a->m != b->m)
        return 0;
    return cycle_distance(a, &b->pts[0]) <= tol;
}

int attr_proximity(const struct attr_set *set, const struct map_state *x, double tol)
{
    /* the same test as cycle_distance(...) <= tol, written for speed: it
     * runs at every impact of every classification.  Phases are both in
     * [0, 2 pi), so one wrap brings their difference into (-pi, pi]. */
    int upper = x->s > -0.5;
    for (int i = 0; i < set->n; i++) {
        const struct attractor *a = &set->a[i];
        if (a->kind != ATTR_PERIODIC)
            continue;
        for (int k = 0; k < a->cyc.q; k++) {
            const struct map_state *c = &a->cyc.pts[k];
            if ((c->s > -0.5) != upper || !(fabs(c->v - x->v) <= tol))
                continue;
            double d = fabs(c->phase - x->phase);
            if (d > 0.5 * MODEL_TWO_PI)
                d = MODEL_TWO_PI - d;
            if (d <= tol)
                return i;
        }
    }
    return -1;
}

int attr_by_label(const struct attr_set *set, const char *label)
{
    for (int i = 0; i < set->n; i++)
        if (strcmp(set->a[i].label, label) == 0)
            return i;
    return -1;
}

/* A refined cycle c: the index of the known attractor it is, or
 * ATTR_NEW_CYCLE (with *found = c). */
static int known_or_new(const struct attr_set *set, const struct cycle *c, struct cycle *found)
{
    for (int i = 0; i < set->n; i++)
        if (set->a[i].kind == ATTR_PERIODIC && same_cycle(&set->a[i].cyc, c, 1e-6))
            return i;
    if (found)
        *found = *c;
    return ATTR_NEW_CYCLE;
}

/* The cycle points a classification tests at every impact, split by wall
 * and kept in attractor order: the confirmation's proximity test
 * (attr_proximity with match_tol) and the trapping neighbourhoods'
 * membership (trap_find) in one pass, each point rejected by one
 * comparison of v when the state is farther in v than both tests reach. */
struct near_pt {
    double v, phase;
    double reach;                 /* max(match_tol, the trap box's half_v) */
    int attr, j;                  /* attractor index, point index */
    int trap;                     /* 1: the point has a certified neighbourhood */
};
/* Points per wall the table holds; a set with more (long cycles) is
 * tested point by point with attr_proximity and trap_find instead. */
#define NEAR_MAX 64
struct near_table {
    int ok;                       /* 0: too many points, use the plain tests */
    int n[2];                     /* [0]: points on s = 0, [1]: on s = -1 */
    struct near_pt pt[2][NEAR_MAX];
};

static void near_build(const struct attr_set *set, double tol, struct near_table *t)
{
    t->n[0] = t->n[1] = 0;
    t->ok = 1;
    for (int i = 0; i < set->n && t->ok; i++) {
        const struct attractor *a = &set->a[i];
        if (a->kind != ATTR_PERIODIC)
            continue;
        for (int k = 0; k < a->cyc.q; k++) {
            const struct map_state *c = &a->cyc.pts[k];
            int w = c->s > -0.5 ? 0 : 1;
            if (t->n[w] == NEAR_MAX) {
                t->ok = 0;
                break;
            }
            struct near_pt *e = &t->pt[w][t->n[w]++];
            e->v = c->v;
            e->phase = c->phase;
            e->attr = i;
            e->j = k;
            e->trap = a->trap.q > 0 && k < a->trap.q && a->trap.r[k] > 0;
            e->reach = e->trap && a->trap.half_v[k] > tol ? a->trap.half_v[k] : tol;
        }
    }
}

/* 1 if x lies in the certified neighbourhood of point j of attractor a:
 * trap_find's test for that point, the same floating-point operations. */
static int in_trap(const struct attractor *a, int j, double dv, double phase)
{
    const struct trap *t = &a->trap;
    if (!(fabs(dv) <= t->half_v[j]))
        return 0;
    double dp = phase - a->cyc.pts[j].phase;
    if (dp > 0.5 * MODEL_TWO_PI)
        dp -= MODEL_TWO_PI;
    else if (dp < -0.5 * MODEL_TWO_PI)
        dp += MODEL_TWO_PI;
    if (!(fabs(dp) <= t->half_ph[j]))
        return 0;
    double y0 = t->tinv[j][0][0] * dv + t->tinv[j][0][1] * dp;
    double y1 = t->tinv[j][1][0] * dv + t->tinv[j][1][1] * dp;
    double rr = TRAP_TEST_FRAC * t->r[j];
    return y0 * y0 + y1 * y1 <= rr * rr;
}

/* The two tests at impact n of a classification with budget max_impacts,
 * as the rule orders them: the first attractor (in index order) whose
 * neighbourhood holds x, at its first point that does (trap_find), with
 * the confirmation certain within the budget: *trapped = that index.
 * Else *trapped = -1 and the return value is attr_proximity(set, x, tol). */
static int near_test(const struct attr_set *set, const struct near_table *t,
                     const struct map_state *x, double tol, int n, int max_impacts,
                     int *trapped)
{
    *trapped = -1;
    if (!t->ok) {
        for (int i = 0; i < set->n; i++) {
            const struct attractor *a = &set->a[i];
            if (a->kind != ATTR_PERIODIC || a->trap.q == 0)
                continue;
            int j = trap_find(&a->trap, &a->cyc, x);
            if (j >= 0 && n + a->trap.confirm[j] < max_impacts) {
                *trapped = i;
                return -1;
            }
        }
        return attr_proximity(set, x, tol);
    }
    int w = x->s > -0.5 ? 0 : 1;
    int prox = -1, spent = -1;    /* spent: attractor whose trap_find was answered */
    for (int k = 0; k < t->n[w]; k++) {
        const struct near_pt *e = &t->pt[w][k];
        double dv = x->v - e->v;
        if (!(fabs(dv) <= e->reach))
            continue;
        const struct attractor *a = &set->a[e->attr];
        if (e->trap && e->attr != spent && in_trap(a, e->j, dv, x->phase)) {
            if (n + a->trap.confirm[e->j] < max_impacts) {
                *trapped = e->attr;
                return prox;
            }
            spent = e->attr;
        }
        if (prox < 0 && fabs(dv) <= tol) {
            double d = fabs(e->phase - x->phase);
            if (d > 0.5 * MODEL_TWO_PI)
                d = MODEL_TWO_PI - d;
            if (d <= tol)
                prox = e->attr;
        }
    }
    return prox;
}

/* 0 if no period q <= qmax can repeat in the last states of the ring
 * (the newest, at ring[newest], against the one q before it: a necessary
 * condition of cycle_detect's test, max(|dv|, |dphase|) <= tol on the
 * same wall, checked on v alone), else 1. */
static int may_repeat(const struct map_state *ring, int H, int newest, int qmax, double tol)
{
    const struct map_state *x = &ring[newest];
    int upper = x->s > -0.5;
    for (int q = 1; q <= qmax; q++) {
        int at = newest - q;
        const struct map_state *y = &ring[at < 0 ? at + H : at];
        if ((y->s > -0.5) == upper && fabs(x->v - y->v) <= tol)
            return 1;
    }
    return 0;
}

/* Sticking cycles.  The state after a release depends only on the
 * release: the same state after an earlier release closes a sticking cycle
 * of the impacts in between (any q <= CYCLE_MAX_Q, whatever qmax), found at
 * once.  nx is the state after the release of impact n1 (counted from 1).
 * Returns a verdict for classify (an attractor index, ATTR_NEW_CYCLE, or
 * ATTR_UNRESOLVED with *lyap1 = -inf for a cycle longer than a cycle can
 * hold: periodic, never "chaotic") or NO_VERDICT, having remembered nx. */
#define NO_VERDICT (-1000)
struct stick_memo {
    struct map_state x[STICK_MEMO]; /* states after recent releases */
    int n[STICK_MEMO];              /* their impact numbers */
    int count;                      /* slots in use, at most STICK_MEMO; once all
                                     * are, the newest state takes slot 0 */
};

static int stick_verdict(const struct attr_set *set, struct stick_memo *m,
                         const struct map_state *nx, int n1, struct cycle *found, double *lyap1)
{
    int q = 0;
    for (int i = 0; i < m->count && !q; i++)
        if (cycle_state_distance(&m->x[i], nx) <= set->cfg.detect_tol)
            q = n1 - m->n[i];
    if (q > CYCLE_MAX_Q) {
        if (lyap1)
            *lyap1 = -HUGE_VAL;
        return ATTR_UNRESOLVED;
    }
    struct cycle c;
    if (q > 0 && cycle_refine(&set->p, nx, q, &c) == 0 && c.stable)
        return known_or_new(set, &c, found);
    m->x[m->count % STICK_MEMO] = *nx;
    m->n[m->count % STICK_MEMO] = n1;
    if (m->count < STICK_MEMO)
        m->count++;
    return NO_VERDICT;
}

/* One running classification (the rule of attr.h), as a state: impact n
 * of the walk from x0 is walk_before (the tests on cur), the step of cur,
 * then walk_after (the tests on the new state), so that several walks can
 * share one lockstep batch of steps (attr_classify_ic_batch) and still run
 * exactly as classify runs one. */
#define WALK_STEP (-2000) /* no verdict yet: step w->cur */
struct walk {
    const struct attr_set *set;
    int max_impacts, qmax, H;
    struct map_state hist[2 * CYCLE_MAX_Q], ring[2 * CYCLE_MAX_Q];
    int nring, pos;               /* states written; next slot of the ring */
    struct near_table near;
    struct map_state cur;
    int candidate, run;           /* known attractor being confirmed */
    struct stick_memo sticks;
    struct lyap ly;
    int tail_start, n;
    int used;                     /* impacts used, with the verdict */
    struct cycle *found;
    double *lyap1;
    const struct attr_hook *hook;
};

static void walk_init(struct walk *w, const struct attr_set *set, const struct map_state *x0,
                      int max_impacts, struct cycle *found, double *lyap1,
                      const struct attr_hook *hook)
{
    const struct attr_config *cfg = &set->cfg;
    w->set = set;
    w->max_impacts = max_impacts;
    w->qmax = cfg->qmax < CYCLE_MAX_Q ? cfg->qmax : CYCLE_MAX_Q;
    w->H = 2 * w->qmax;           /* history window for detection */
    w->nring = w->pos = 0;
    near_build(set, cfg->match_tol, &w->near);
    w->cur = *x0;
    w->candidate = -1;
    w->run = 0;
    w->sticks.count = 0;
    lyap_init(&w->ly);
    w->tail_start = max_impacts - ATTR_LYAP_TAIL;
    if (w->tail_start < max_impacts / 2)
        w->tail_start = max_impacts / 2;
    w->n = 0;
    w->used = 0;
    w->found = found;
    w->lyap1 = lyap1;
    w->hook = hook;
}

/* Impact n (w->n) up to its step: a verdict (w->used set) or WALK_STEP. */
static int walk_before(struct walk *w)
{
    const struct attr_set *set = w->set;
    const struct model_params *p = &set->p;
    const struct attr_config *cfg = &set->cfg;
    int n = w->n, H = w->H;
    if (n >= w->max_impacts) {
        w->used = n;
        double l[2];
        lyap_exponents(&w->ly, l);
        if (w->lyap1)
            *w->lyap1 = l[0];
        return l[0] > ATTR_CHAOS_LYAP ? ATTR_CHAOS : ATTR_UNRESOLVED;
    }
    /* inside a certified neighbourhood: the confirmation below is
     * certain within trap.confirm impacts (attr.h, trap.h) */
    int trapped;
    int k = near_test(set, &w->near, &w->cur, cfg->match_tol, n, w->max_impacts, &trapped);
    if (trapped >= 0) {
        w->used = n;
        return trapped;
    }
    /* confirmation against known cycles */
    if (k >= 0 && k == w->candidate) {
        if (++w->run > set->a[k].cyc.q) {
            w->used = n;
            return k;
        }
    } else {
        w->candidate = k;
        w->run = k >= 0;
    }
    /* history ring of the last H states; put in time order only when
     * a detection is due */
    int newest = w->pos;
    w->ring[w->pos] = w->cur;
    w->pos = w->pos + 1 == H ? 0 : w->pos + 1;
    w->nring++;
    if (w->nring >= H && n % DETECT_EVERY == 0 && w->candidate < 0 &&
        may_repeat(w->ring, H, newest, w->qmax, cfg->detect_tol)) {
        for (int i = 0; i < H; i++)
            w->hist[i] = w->ring[(w->pos + i) % H];
        int q = cycle_detect(w->hist, H, w->qmax, cfg->detect_tol);
        if (q > 0) {
            struct cycle c;
            if (cycle_refine(p, &w->cur, q, &c) == 0 && c.stable) {
                w->used = n;
                return known_or_new(set, &c, w->found);
            }
        }
    }
    return WALK_STEP;
}

/* Impact n after its step (status st, to *nx): a verdict or WALK_STEP
 * (then impact n + 1 is next). */
static int walk_after(struct walk *w, enum map_status st, const struct map_state *nx,
                      const struct map_step_info *info)
{
    const struct attr_set *set = w->set;
    int n = w->n;
    if (st != MAP_OK && st != MAP_STUCK) {
        w->used = n;
        return ATTR_FAILED;
    }
    if (w->hook && n < w->hook->window) {
        int h = w->hook->fn(w->hook->ctx, nx, info, st);
        if (h >= 0) {
            w->used = n + 1;
            return h;
        }
    }
    if (st == MAP_STUCK && w->candidate < 0) {
        int r = stick_verdict(set, &w->sticks, nx, n + 1, w->found, w->lyap1);
        if (r != NO_VERDICT) {
            w->used = n + 1;
            return r;
        }
    }
    if (n >= w->tail_start) {
        double J[2][2];
        int ok = map_jacobian(&set->p, set->p.alpha, &w->cur, nx, info, J);
        lyap_add(&w->ly, J, ok, info->delta);
    }
    w->cur = *nx;
    w->n = n + 1;
    return WALK_STEP;
}

static int classify(const struct attr_set *set, const struct map_state *x0, int max_impacts,
                    int *impacts, struct cycle *found, double *lyap1,
                    const struct attr_hook *hook)
{
    struct walk w;
    walk_init(&w, set, x0, max_impacts, found, lyap1, hook);
    int r;
    while ((r = walk_before(&w)) == WALK_STEP) {
        struct map_state nx;
        struct map_step_info info;
        enum map_status st = map_step(&set->p, set->p.alpha, &w.cur, &nx, &info);
        if ((r = walk_after(&w, st, &nx, &info)) != WALK_STEP)
            break;
    }
    if (impacts)
        *impacts = w.used;
    return r;
}

int attr_classify_state(const struct attr_set *set, const struct map_state *x0,
                        int max_impacts, int *impacts, struct cycle *found,
                        double *lyap1)
{
    return classify(set, x0, max_impacts, impacts, found, lyap1, 0);
}

int attr_classify_state_hook(const struct attr_set *set, const struct map_state *x0,
                             int max_impacts, int *impacts, const struct attr_hook *hook)
{
    return classify(set, x0, max_impacts, impacts, 0, 0, hook);
}

int attr_classify_ic_hook(const struct attr_set *set, double s0, double v0, double tau0,
                          int max_impacts, int *impacts, const struct attr_hook *hook)
{
    struct map_state ic = {.phase = model_reduce_phase(tau0, 0), .periods = 0, .s = s0, .v = v0};
    struct map_state first;
    struct map_step_info info;
    if (map_first_impact(&set->p, set->p.alpha, &ic, &first, &info) != MAP_OK) {
        if (impacts)
            *impacts = 0;
        return ATTR_FAILED;
    }
    first.periods = 0;
    int r = classify(set, &first, max_impacts, impacts, 0, 0, hook);
    if (impacts)
        (*impacts)++;
    return r;
}

int attr_classify_ic(const struct attr_set *set, double s0, double v0, double tau0,
                     int max_impacts, int *impacts, struct cycle *found, double *lyap1)
{
    struct map_state ic = {.phase = model_reduce_phase(tau0, 0), .periods = 0, .s = s0, .v = v0};
    struct map_state first;
    struct map_step_info info;
    enum map_status st = map_first_impact(&set->p, set->p.alpha, &ic, &first, &info);
    if (st != MAP_OK) {
        if (impacts)
            *impacts = 0;
        return ATTR_FAILED;
    }
    first.periods = 0;
    int r = attr_classify_state(set, &first, max_impacts, impacts, found, lyap1);
    if (impacts)
        (*impacts)++;
    return r;
}

/* Impacts over which the spectrum of a chaotic attractor is measured. */
#define CHAOS_RUN 100000

/* The initial conditions of attr_classify_ic_batch, one per lane of a
 * lockstep batch of map_batch_preferred_lanes() lanes (8 with AVX-512F, 4
 * with AVX2), on vectors of as many doubles: each lane walks its own
 * classification, and a lane whose verdict is in takes the next initial
 * condition. */

/* The first impact of initial condition k and its walk: 0 with *w ready
 * (and its first step wanted), or 1 with the verdict in codes[k] and
 * impacts[k] (attr_classify_ic's). */
static int ic_begin(const struct attr_set *set, double s0, double v0, double tau0,
                    int max_impacts, struct walk *w, int *code, int *used)
{
    struct map_state ic = {.phase = model_reduce_phase(tau0, 0), .periods = 0, .s = s0, .v = v0};
    struct map_state first;
    struct map_step_info info;
    if (map_first_impact(&set->p, set->p.alpha, &ic, &first, &info) != MAP_OK) {
        *code = ATTR_FAILED;
        *used = 0;
        return 1;
    }
    first.periods = 0;
    walk_init(w, set, &first, max_impacts, 0, 0, 0);
    int r = walk_before(w);
    if (r == WALK_STEP)
        return 0;
    *code = r;
    *used = w->used + 1;
    return 1;
}

void attr_classify_ic_batch(const struct attr_set *set, double s0, const double *v0,
                            const double *tau0, int n, int max_impacts, int *codes, int *impacts)
{
    const int lanes = map_batch_preferred_lanes();
    if (lanes < 4) {
        /* without AVX2 the batch is slower than map_step (README,
         * Performance): one orbit at a time, the same results */
        for (int k = 0; k < n; k++)
            codes[k] = attr_classify_ic(set, s0, v0[k], tau0[k], max_impacts, &impacts[k], 0, 0);
        return;
    }
    struct map_batch *b = map_batch_new(&set->p, lanes);
    struct walk *w = xmalloc((size_t)lanes * sizeof *w);
    int cell[MAP_BATCH_MAX], next = 0;
    /* lane i takes initial conditions until one needs a step */
    for (int i = 0; i < lanes; i++) {
        cell[i] = -1;
        while (next < n) {
            int k = next++;
            if (ic_begin(set, s0, v0[k], tau0[k], max_impacts, &w[i], &codes[k], &impacts[k]) == 0) {
                cell[i] = k;
                map_batch_start(b, i, set->p.alpha, &w[i].cur);
                break;
            }
        }
    }
    unsigned done;
    while ((done = map_batch_run(b)) != 0) {
        for (int i = 0; i < lanes; i++) {
            if (!(done >> i & 1))
                continue;
            struct map_state nx;
            struct map_step_info info;
            enum map_status st = map_batch_result(b, i, &nx, &info);
            int r = walk_after(&w[i], st, &nx, &info);
            if (r == WALK_STEP)
                r = walk_before(&w[i]);
            if (r == WALK_STEP) {
                map_batch_start(b, i, set->p.alpha, &w[i].cur);
                continue;
            }
            int k = cell[i];
            codes[k] = r;
            impacts[k] = w[i].used + 1;
            cell[i] = -1;
            while (next < n) {
                k = next++;
                if (ic_begin(set, s0, v0[k], tau0[k], max_impacts, &w[i], &codes[k],
                             &impacts[k]) == 0) {
                    cell[i] = k;
                    map_batch_start(b, i, set->p.alpha, &w[i].cur);
                    break;
                }
            }
        }
    }
    free(w);
    map_batch_free(b);
}

static void chaos_spectrum(const struct model_params *p, double s0, double v0,
                           double tau0, int transient, double out[2])
{
    struct map_state ic = {.phase = model_reduce_phase(tau0, 0), .s = s0, .v = v0};
    struct map_state cur, nx;
    struct map_step_info info;
    out[0] = out[1] = ((double)NAN);
    if (map_first_impact(p, p->alpha, &ic, &cur, &info) != MAP_OK)
        return;
    struct lyap ly;
    lyap_init(&ly);
    for (int n = 0; n < transient + CHAOS_RUN; n++) {
        enum map_status st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK && st != MAP_STUCK)
            break;
        if (n >= transient) {
            double J[2][2];
            int ok = map_jacobian(p, p->alpha, &cur, &nx, &info, J);
            lyap_add(&ly, J, ok, info.delta);
        }
        cur = nx;
    }
    lyap_exponents(&ly, out);
}

/* sort key of the labelling rule (attr.h) */
static int label_cmp(const struct attractor *x, const struct attractor *y)
{
    const struct cycle *a = &x->cyc, *b = &y->cyc;
    if (a->q != b->q)
        return a->q < b->q ? -1 : 1;
    if (a->m != b->m)
        return a->m < b->m ? -1 : 1;
    int la = attr_lower_wall_count(a), lb = attr_lower_wall_count(b);
    if (la != lb)
        return la > lb ? -1 : 1;
    if (a->pts[0].phase != b->pts[0].phase)
        return a->pts[0].phase < b->pts[0].phase ? -1 : 1;
    return 0;
}

int attr_find(const struct model_params *p, const struct attr_config *cfg,
              struct attr_set *out)
{
    if (model_params_check(p, 0) != 0 || cfg->samples < 1 || cfg->max_impacts < 1 ||
        !(cfg->s0 >= -1 && cfg->s0 <= 0) || !(cfg->vmax > cfg->vmin) ||
        !isfinite(cfg->vmin) || !isfinite(cfg->vmax) || cfg->qmax < 1)
        return -1;
    memset(out, 0, sizeof *out);
    out->p = *p;
    out->cfg = *cfg;
    out->chaotic_index = -1;
    double chaos_v0 = 0, chaos_tau0 = 0;
    long long sum_impacts[ATTR_MAX] = {0};
    int outcome_chaos = 0;
    for (int i = 0; i < cfg->samples; i++) {
        struct rng g;
        rng_seed(&g, cfg->seed, (uint64_t)i);
        double v0 = cfg->vmin + (cfg->vmax - cfg->vmin) * rng_uniform(&g);
        double tau0 = MODEL_TWO_PI * rng_uniform(&g);
        struct cycle c;
        int used = 0;
        double l1 = ((double)NAN);
        int k = attr_classify_ic(out, cfg->s0, v0, tau0, cfg->max_impacts, &used, &c, &l1);
        if (k == ATTR_NEW_CYCLE) {
            if (out->n < ATTR_MAX - 1) {
                struct attractor *a = &out->a[out->n];
                a->kind = ATTR_PERIODIC;
                a->cyc = c;
                a->lyap[0] = c.lyap[0];
                a->lyap[1] = c.lyap[1];
                k = out->n++;
            } else {
                k = ATTR_UNRESOLVED;
            }
        }
        if (k >= 0) {
            out->a[k].count++;
            sum_impacts[k] += used;
        } else if (k == ATTR_CHAOS) {
            outcome_chaos++;
            if (outcome_chaos == 1) {
                chaos_v0 = v0;
                chaos_tau0 = tau0;
            }
        } else if (k == ATTR_FAILED) {
            out->failed++;
        } else {
            out->unresolved++;
        }
    }
    for (int k = 0; k < out->n; k++)
        out->a[k].mean_impacts = out->a[k].count ? (double)sum_impacts[k] / out->a[k].count : 0;
    /* label: insertion sort of the periodic attractors by the rule */
    for (int i = 1; i < out->n; i++)
        for (int j = i; j > 0 && label_cmp(&out->a[j], &out->a[j - 1]) < 0; j--) {
            struct attractor t = out->a[j];
            out->a[j] = out->a[j - 1];
            out->a[j - 1] = t;
        }
    for (int i = 0; i < out->n; i++)
        snprintf(out->a[i].label, sizeof out->a[i].label, "%c", 'A' + i);
    /* trapping neighbourhoods, each kept clear of the other cycles */
    for (int i = 0; i < out->n; i++) {
        struct map_state avoid[ATTR_MAX * TRAP_MAX_Q];
        int navoid = 0, fits = 1;
        for (int k = 0; k < out->n; k++)
            for (int m = 0; k != i && m < out->a[k].cyc.q; m++) {
                if (navoid == ATTR_MAX * TRAP_MAX_Q)
                    fits = 0; /* too many points to check: no neighbourhood */
                else
                    avoid[navoid++] = out->a[k].cyc.pts[m];
            }
        if (fits)
            trap_build(p, &out->a[i].cyc, cfg->match_tol, avoid, navoid, &out->a[i].trap);
    }
    if (outcome_chaos) {
        /* the spectrum of the chaotic attractor: a run of CHAOS_RUN impacts
         * from the first sample that ended there, after its transient */
        struct attractor *a = &out->a[out->n];
        a->kind = ATTR_CHAOTIC;
        snprintf(a->label, sizeof a->label, "chaotic");
        a->count = outcome_chaos;
        chaos_spectrum(p, cfg->s0, chaos_v0, chaos_tau0, cfg->max_impacts, a->lyap);
        if (!(a->lyap[0] > ATTR_CHAOS_LYAP)) {
            /* the long run settled after all: not a chaotic attractor; its
             * samples count as unresolved (a larger budget would tell) */
            out->unresolved += outcome_chaos;
            outcome_chaos = 0;
            memset(a, 0, sizeof *a);
        } else {
            out->chaotic_index = out->n++;
        }
    }
    out->samples = cfg->samples;
    for (int k = 0; k < out->n; k++) {
        double f = (double)out->a[k].count / cfg->samples;
        out->a[k].fraction = f;
        out->a[k].fraction_err = sqrt(f * (1 - f) / cfg->samples);
    }
    double fu = (double)(out->unresolved + out->failed) / cfg->samples;
    out->unresolved_fraction = fu;
    out->unresolved_err = sqrt(fu * (1 - fu) / cfg->samples);
    return 0;
}
