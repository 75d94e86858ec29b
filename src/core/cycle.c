/* cycle.c: detection, Newton refinement and Floquet multipliers of periodic
 * orbits; method in include/cycle.h. */
#include "cycle.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* phase difference folded into (-pi, pi] */
static double dphase(double a, double b)
{
    double d = a - b;
    d -= MODEL_TWO_PI * floor(d / MODEL_TWO_PI + 0.5);
    return d;
}

static double state_dist(const struct map_state *a, const struct map_state *b)
{
    if ((a->s > -0.5) != (b->s > -0.5))
        return HUGE_VAL;
    double dv = fabs(a->v - b->v), dp = fabs(dphase(a->phase, b->phase));
    return dv > dp ? dv : dp;
}

int cycle_detect(const struct map_state *hist, int n, int qmax, double tol)
{
    if (qmax > CYCLE_MAX_Q)
        qmax = CYCLE_MAX_Q;
    for (int q = 1; q <= qmax && 2 * q <= n; q++) {
        int ok = 1;
        for (int i = n - q; i < n && ok; i++)
            if (!(state_dist(&hist[i], &hist[i - q]) <= tol))
                ok = 0;
        if (!ok)
            continue;
        /* A focus whose multiplier per turn is near -|mu| repeats more
         * closely after two turns than after one (|mu^2 - 1| < |mu - 1|),
         * so q may be a multiple of the least period: a divisor d of q that
         * repeats within CYCLE_DIVISOR_SLACK * tol is the period. */
        for (int d = 1; d < q; d++) {
            if (q % d)
                continue;
            int rep = 1;
            for (int i = n - q; i < n && rep; i++)
                if (!(state_dist(&hist[i], &hist[i - d]) <= CYCLE_DIVISOR_SLACK * tol))
                    rep = 0;
            if (rep)
                return d;
        }
        return q;
    }
    return 0;
}

/* q steps from x, product Jacobian P (left-multiplied) and end state;
 * walls[] gets the sequence of walls, as 2 wall - 1 for a step that sticks
 * and 2 wall otherwise, *stuck the number of steps with a sticking phase
 * (their Jacobian is 0: the contact forgets the arrival state, map.h).
 * 0 or -1. */
static int return_map(const struct model_params *p, const struct map_state *x, int q,
                      struct map_state *end, double P[2][2], int *walls, int *stuck)
{
    struct map_state cur = *x, nx;
    struct map_step_info info;
    P[0][0] = 1; P[0][1] = 0; P[1][0] = 0; P[1][1] = 1;
    *stuck = 0;
    for (int k = 0; k < q; k++) {
        enum map_status st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK && st != MAP_STUCK)
            return -1;
        double J[2][2] = {{0, 0}, {0, 0}};
        if (st == MAP_STUCK)
            ++*stuck;
        else if (map_jacobian(p, p->alpha, &cur, &nx, &info, J) != 0)
            return -1;
        double R[2][2];
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                R[i][j] = J[i][0] * P[0][j] + J[i][1] * P[1][j];
        memcpy(P, R, sizeof R);
        walls[k] = (nx.s > -0.5 ? 0 : -1) * 2 - (st == MAP_STUCK);
        cur = nx;
    }
    *end = cur;
    return 0;
}

/* The residual F of the return map at x: |F| in the max norm. */
static double residual(const struct map_state *x, const struct map_state *end, int m,
                       double *F0, double *F1)
{
    *F0 = end->v - x->v;
    *F1 = map_tau(end) - map_tau(x) - MODEL_TWO_PI * m;
    return fmax(fabs(*F0), fabs(*F1));
}

/* The best iterate of Newton's method on the return map (newton_refine). */
struct newton_best {
    struct map_state x;
    double res;                  /* its residual, max norm (HUGE_VAL: none) */
    double P[2][2];              /* the return map's Jacobian there */
    int stuck;                   /* its steps with a sticking phase */
    int iters;                   /* iterations done */
};

/* The Newton step (dv, dt) of (P - I) dx = -F in coordinates (v, tau),
 * damped to a max-norm length of at most 0.1: Newton must stay in the
 * basin of one branch.  0, or -1 if P - I is singular. */
static int newton_correction(const double P[2][2], double F0, double F1, double *dv, double *dt)
{
    double a = P[0][0] - 1, b = P[0][1], c = P[1][0], d = P[1][1] - 1;
    double det = a * d - b * c;
    if (!(fabs(det) > 1e-300))
        return -1;
    *dv = (-F0 * d + F1 * b) / det;
    *dt = (-F1 * a + F0 * c) / det;
    double scale = fmax(fabs(*dv), fabs(*dt));
    if (scale > 0.1) {
        *dv *= 0.1 / scale;
        *dt *= 0.1 / scale;
    }
    return 0;
}

/* Newton on the residual of the q-fold return map with m periods, from x:
 * iterate until it reaches the rounding floor of the return map
 * (CYCLE_FLOOR_ULPS ulps of the larger of |v| and 2 pi m) or stops
 * decreasing, or an iterate changes the wall sequence walls0 or leaves
 * its wall; the best iterate goes to *nb. */
static void newton_refine(const struct model_params *p, struct map_state x, int q, int m,
                          const int *walls0, struct newton_best *nb)
{
    struct map_state end;
    double P[2][2];
    int walls[CYCLE_MAX_Q], stuck = 0;
    nb->x = x;
    nb->res = HUGE_VAL;
    memset(nb->P, 0, sizeof nb->P);
    nb->stuck = 0;
    int it;
    for (it = 0; it < CYCLE_NEWTON_MAX; it++) {
        if (return_map(p, &x, q, &end, P, walls, &stuck) != 0 ||
            memcmp(walls, walls0, sizeof(int) * (size_t)q) != 0)
            break;
        double F0, F1, res = residual(&x, &end, m, &F0, &F1);
        if (res < nb->res) {
            int stalled = res > 0.5 * nb->res && nb->res < CYCLE_NEWTON_TOL;
            nb->x = x;
            nb->res = res;
            nb->stuck = stuck;
            memcpy(nb->P, P, sizeof P);
            if (stalled)
                break;
        } else if (nb->res < CYCLE_NEWTON_TOL) {
            break; /* no progress at the rounding level */
        }
        double floor_ = CYCLE_FLOOR_ULPS * DBL_EPSILON *
                        fmax(fmax(fabs(x.v), fabs(end.v)), MODEL_TWO_PI * (m + 1));
        if (nb->res <= floor_)
            break;
        double dv, dt;
        if (newton_correction(P, F0, F1, &dv, &dt) != 0)
            break;
        x.v += dv;
        x.phase = model_reduce_phase(x.phase + dt, 0);
        x.periods = 0;
        if ((x.s == 0 && !(x.v > 0)) || (x.s == -1 && !(x.v < 0)))
            break;
    }
    nb->iters = it;
}

/* The q points of the orbit from x (periods 0) into pts[0 .. q-1], and in
 * *start the index of the one with the smallest phase.  0, or -1 if a
 * step fails. */
static int orbit_points(const struct model_params *p, const struct map_state *x, int q,
                        struct map_state *pts, int *start)
{
    struct map_state cur = *x, nx;
    struct map_step_info info;
    *start = 0;
    for (int k = 0; k < q; k++) {
        pts[k] = cur;
        pts[k].periods = 0;
        if (pts[k].phase < pts[*start].phase)
            *start = k;
        enum map_status st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK && st != MAP_STUCK)
            return -1;
        cur = nx;
    }
    return 0;
}

/* The minimal period of the refined orbit pts[0 .. q-1]: the smallest
 * divisor d of q with which it repeats within CYCLE_SAME_TOL, else q.
 * Detection may report a multiple of it (a focus with multipliers near
 * -|mu| matches after two turns before one). */
static int least_period(const struct map_state *pts, int q)
{
    for (int d = 1; d < q; d++) {
        if (q % d)
            continue;
        int repeats = 1;
        for (int k = 0; k < q && repeats; k++)
            repeats = state_dist(&pts[k], &pts[(k + d) % q]) < CYCLE_SAME_TOL;
        if (repeats)
            return d;
    }
    return q;
}

/* The Floquet multipliers of a q-cycle with monodromy matrix P (the roots
 * of mu^2 - tr mu + det, real ones in decreasing order, the smaller by
 * the stable form det / m1), its Lyapunov exponents ln|mu| / q in
 * decreasing order and its stability, into c.  A cycle with a sticking
 * phase (c->sticking) has P exactly 0: both multipliers 0, superstable. */
int cycle_eigen2(const double M[2][2], double re[2], double im[2], double *det_out)
{
    double tr = M[0][0] + M[1][1], det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    double disc = 0.25 * tr * tr - det;
    *det_out = det;
    if (disc >= 0) {
        double sq = sqrt(disc);
        double m1 = 0.5 * tr + (tr >= 0 ? sq : -sq);
        double m2 = m1 != 0 ? det / m1 : 0.5 * tr - sq;
        if (m1 < m2) {
            double t = m1;
            m1 = m2;
            m2 = t;
        }
        re[0] = m1;
        re[1] = m2;
        im[0] = im[1] = 0;
        return 0;
    }
    double s = sqrt(-disc);
    re[0] = re[1] = 0.5 * tr;
    im[0] = s;
    im[1] = -s;
    return 1;
}

static void floquet(const double P[2][2], int q, struct cycle *c)
{
    double re[2], im[2], det;
    if (!cycle_eigen2(P, re, im, &det)) {
        double m1 = re[0], m2 = re[1];
        c->mu_re[0] = m1;
        c->mu_re[1] = m2;
        c->lyap[0] = log(fabs(m1)) / q;
        c->lyap[1] = log(fabs(m2)) / q;
        if (c->lyap[0] < c->lyap[1]) {
            double t = c->lyap[0];
            c->lyap[0] = c->lyap[1];
            c->lyap[1] = t;
        }
        c->stable = fabs(m1) < 1 && fabs(m2) < 1;
    } else {
        c->complex_pair = 1;
        c->mu_re[0] = re[0];
        c->mu_re[1] = re[1];
        c->mu_im[0] = im[0];
        c->mu_im[1] = im[1];
        c->lyap[0] = c->lyap[1] = 0.5 * log(fabs(det)) / q;
        c->stable = det < 1;
    }
    if (c->sticking) {
        c->mu_re[0] = c->mu_re[1] = c->mu_im[0] = c->mu_im[1] = 0;
        c->complex_pair = 0;
        c->lyap[0] = c->lyap[1] = -HUGE_VAL;
        c->stable = 1;
    }
}

/* Newton from x0 with the wall sequence and period count of its first
 * return; the points from the one of smallest phase; refined again at the
 * least period if the orbit repeats sooner; then the multipliers. */
int cycle_refine(const struct model_params *p, const struct map_state *x0, int q,
                 struct cycle *out)
{
    if (q < 1 || q > CYCLE_MAX_Q)
        return -1;
    struct map_state x = *x0, end;
    x.periods = 0;
    double P[2][2];
    int walls0[CYCLE_MAX_Q], stuck = 0;
    if (return_map(p, &x, q, &end, P, walls0, &stuck) != 0)
        return -1;
    int m = (int)lround((map_tau(&end) - map_tau(&x)) / MODEL_TWO_PI);
    if (m < 1)
        return -1;
    struct newton_best nb;
    newton_refine(p, x, q, m, walls0, &nb);
    if (!(nb.res < CYCLE_NEWTON_TOL))
        return -1;
    struct map_state pts[CYCLE_MAX_Q];
    int start;
    if (orbit_points(p, &nb.x, q, pts, &start) != 0)
        return -1;
    int d = least_period(pts, q);
    if (d < q)
        return cycle_refine(p, &pts[0], d, out);
    struct cycle c = {0};
    c.q = q;
    c.m = m;
    c.newton_iters = nb.iters;
    c.residual = nb.res;
    c.sticking = nb.stuck;
    for (int k = 0; k < q; k++)
        c.pts[k] = pts[(start + k) % q];
    floquet(nb.P, q, &c);
    c.mean_delta = MODEL_TWO_PI * m / q;
    *out = c;
    return 0;
}

double cycle_state_distance(const struct map_state *a, const struct map_state *b)
{
    return state_dist(a, b);
}

int cycle_nearest(const struct cycle *c, const struct map_state *x)
{
    int best = -1;
    double bd = HUGE_VAL;
    for (int k = 0; k < c->q; k++) {
        double d = state_dist(&c->pts[k], x);
        if (d < bd) {
            bd = d;
            best = k;
        }
    }
    return best;
}

double cycle_distance(const struct cycle *c, const struct map_state *x)
{
    /* the nearest point's distance: the least of them (cycle_nearest's
     * point, without computing its distance twice) */
    double bd = HUGE_VAL;
    for (int k = 0; k < c->q; k++) {
        double d = state_dist(&c->pts[k], x);
        if (d < bd)
            bd = d;
    }
    return bd;
}

int cycle_within(const struct cycle *c, const struct map_state *x, double tol)
{
    int upper = x->s > -0.5;
    for (int k = 0; k < c->q; k++) {
        const struct map_state *y = &c->pts[k];
        if ((y->s > -0.5) != upper || !(fabs(y->v - x->v) < tol))
            continue;
        if (fabs(dphase(y->phase, x->phase)) < tol)
            return 1;
    }
    return 0;
}
