/* seek.c: periodic orbits from settled cycles and close returns of
 * trajectories; method and limits in include/seek.h. */
#include "seek.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cycle.h"
#include "map.h"
#include "xalloc.h"

enum {
    SEEK_COLS = 8,          /* the lattice: SEEK_COLS tau0 x SEEK_ICS / SEEK_COLS v0 */
    SEEK_PER_IC = 3,        /* close returns kept per initial condition and q */
    SEEK_CAND = 256         /* candidates held per q */
};

#define SEEK_SETTLED_TOL 1e-8   /* the record's tail repeats: settled on a cycle */
#define SEEK_APPROACH_TOL 0.02  /* ... and its approach, within this of the cycle */

/* A close return: trajectory ic, record index n, distance to n + q. */
struct cand {
    double d;
    struct map_state x;
};

static double phase_dist(double a, double b)
{
    double d = fabs(a - b);
    d = fmod(d, MODEL_TWO_PI);
    return d > 0.5 * MODEL_TWO_PI ? MODEL_TWO_PI - d : d;
}

static double state_dist(const struct map_state *a, const struct map_state *b)
{
    if (map_wall_of(a->v) != map_wall_of(b->v))
        return HUGE_VAL;
    return fmax(fabs(a->v - b->v), phase_dist(a->phase, b->phase));
}

int seek_same_orbit(const struct cont_orbit *a, const struct cont_orbit *b)
{
    if (a->q != b->q)
        return 0;
    for (int i = 0; i < a->q; i++) {
        double best = HUGE_VAL;
        for (int j = 0; j < b->q; j++)
            best = fmin(best, state_dist(&a->pts[i], &b->pts[j]));
        if (!(best < SEEK_SAME_TOL))
            return 0;
    }
    return 1;
}

/* Near a point of an orbit already found (Newton would find it again). */
static int near_found(const struct cont_orbit *found, int n, const struct map_state *x)
{
    for (int k = 0; k < n; k++)
        for (int i = 0; i < found[k].q; i++)
            if (state_dist(&found[k].pts[i], x) < 1e-3)
                return 1;
    return 0;
}

/* The least period of a converged orbit: solved again with a divisor d of q
 * whose points repeat. */
static int least_period(const struct model_params *p, struct cont_orbit *o)
{
    for (int d = 1; d < o->q; d++) {
        if (o->q % d)
            continue;
        int rep = 1;
        for (int i = 0; i + d < o->q && rep; i++)
            rep = state_dist(&o->pts[i], &o->pts[i + d]) < CYCLE_SAME_TOL;
        if (rep) {
            struct cont_orbit r;
            if (cont_orbit_solve(p, &o->pts[0], d, &r) != 0)
                return -1;
            *o = r;
            return 0;
        }
    }
    return 0;
}

static void push_cand(struct cand *c, int *n, double d, const struct map_state *x)
{
    if (*n < SEEK_CAND) {
        c[(*n)++] = (struct cand){d, *x};
        return;
    }
    int worst = 0;
    for (int i = 1; i < SEEK_CAND; i++)
        if (c[i].d > c[worst].d)
            worst = i;
    if (d < c[worst].d)
        c[worst] = (struct cand){d, *x};
}

static int cand_cmp(const void *a, const void *b)
{
    double x = ((const struct cand *)a)->d, y = ((const struct cand *)b)->d;
    return (x > y) - (x < y);
}

/* Records one trajectory of the lattice; returns the states recorded. */
static int record(const struct model_params *p, int ic, struct map_state *rec)
{
    int rows = SEEK_ICS / SEEK_COLS;
    int col = ic % SEEK_COLS, row = ic / SEEK_COLS;
    struct map_state x = {0};
    x.s = SEEK_S0;
    x.v = SEEK_V_LO + (SEEK_V_HI - SEEK_V_LO) * (row + 0.5) / rows;
    x.phase = MODEL_TWO_PI * (col + (row + 0.5) / rows) / SEEK_COLS;
    struct map_state next;
    struct map_step_info info;
    enum map_status st = map_first_impact(p, p->alpha, &x, &next, &info);
    int n = 0;
    for (int k = 0; k < SEEK_SKIP + SEEK_RECORD; k++) {
        if (st != MAP_OK && st != MAP_STUCK)
            break;
        x = next;
        x.periods = 0;
        if (k >= SEEK_SKIP)
            rec[n++] = x;
        st = map_step(p, p->alpha, &x, &next, &info);
    }
    return n;
}

static int stable_first(const void *a, const void *b)
{
    const struct cont_orbit *x = a, *y = b;
    if (x->stable != y->stable)
        return y->stable - x->stable;
    return x->q - y->q;
}

int seek_orbits(const struct model_params *p, int qmax, struct cont_orbit *out, int cap)
{
    if (!p || !out || cap < 1 || qmax < 1 || qmax > SEEK_MAX_Q || model_params_check(p, 0) != 0)
        return -1;
    struct map_state *rec = xcalloc(SEEK_RECORD, sizeof *rec);
    struct cand *cand = xcalloc((size_t)(qmax + 1) * SEEK_CAND, sizeof *cand);
    int ncand[SEEK_MAX_Q + 1] = {0};
    for (int ic = 0; ic < SEEK_ICS; ic++) {
        int n = record(p, ic, rec);
        /* a trajectory that settled on a cycle: the cycle is one candidate,
         * and the returns of its approach (all close to the cycle, the
         * closest ones) are left out, so they do not crowd out the returns
         * of the transient */
        int qs = n >= 2 * qmax ? cycle_detect(rec, n, qmax, SEEK_SETTLED_TOL) : 0;
        if (qs > 0) {
            push_cand(cand + (size_t)qs * SEEK_CAND, &ncand[qs], 0, &rec[n - 1]);
            while (n > qs && state_dist(&rec[n - 1 - qs], &rec[n - 1]) < SEEK_APPROACH_TOL)
                n--;
            n -= qs;
        }
        for (int q = 1; q <= qmax; q++) {
            /* the SEEK_PER_IC closest returns of this trajectory, apart */
            int kept[SEEK_PER_IC];
            double kd[SEEK_PER_IC];
            int nk = 0;
            for (int i = 0; i + q < n; i++) {
                double d = state_dist(&rec[i], &rec[i + q]);
                if (!(d < SEEK_RETURN_TOL))
                    continue;
                int clash = -1;
                for (int k = 0; k < nk; k++)
                    if (abs(kept[k] - i) <= q)
                        clash = k;
                if (clash >= 0) {
                    if (d < kd[clash]) {
                        kept[clash] = i;
                        kd[clash] = d;
                    }
                    continue;
                }
                if (nk < SEEK_PER_IC) {
                    kept[nk] = i;
                    kd[nk++] = d;
                    continue;
                }
                int worst = 0;
                for (int k = 1; k < nk; k++)
                    if (kd[k] > kd[worst])
                        worst = k;
                if (d < kd[worst]) {
                    kept[worst] = i;
                    kd[worst] = d;
                }
            }
            for (int k = 0; k < nk; k++)
                push_cand(cand + (size_t)q * SEEK_CAND, &ncand[q], kd[k], &rec[kept[k]]);
        }
    }
    int nout = 0;
    for (int q = 1; q <= qmax && nout < cap; q++) {
        struct cand *c = cand + (size_t)q * SEEK_CAND;
        qsort(c, (size_t)ncand[q], sizeof *c, cand_cmp);
        for (int i = 0, tries = 0; i < ncand[q] && tries < SEEK_TRIES && nout < cap; i++) {
            if (near_found(out, nout, &c[i].x))
                continue;
            tries++;
            struct cont_orbit o;
            if (cont_orbit_solve(p, &c[i].x, q, &o) != 0 || least_period(p, &o) != 0)
                continue;
            int dup = 0;
            for (int k = 0; k < nout && !dup; k++)
                dup = seek_same_orbit(&out[k], &o);
            if (!dup)
                out[nout++] = o;
        }
    }
    free(rec);
    free(cand);
    qsort(out, (size_t)nout, sizeof *out, stable_first);
    return nout;
}

int seek_nearest(const struct cont_orbit *orbits, int n, double tau, double tol, double *dist)
{
    int best = -1;
    double bd = HUGE_VAL;
    int best_in = 0;
    for (int k = 0; k < n; k++) {
        double d = HUGE_VAL;
        for (int i = 0; i < orbits[k].q; i++)
            d = fmin(d, phase_dist(orbits[k].pts[i].phase, tau));
        int in = d <= tol;
        int better;
        if (best < 0 || in != best_in)
            better = best < 0 || in;
        else if (in && orbits[k].stable != orbits[best].stable)
            better = orbits[k].stable;
        else if (in && orbits[k].q != orbits[best].q)
            better = orbits[k].q < orbits[best].q;
        else
            better = d < bd;
        if (better) {
            best = k;
            bd = d;
            best_in = in;
        }
    }
    if (dist)
        *dist = bd;
    return best;
}
