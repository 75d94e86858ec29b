/* cont.c: pseudo-arclength continuation of periodic orbits of the impact
 * map and location of their events; method in include/cont.h. */
#include "cont.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>

#include "flight.h"
#include "xalloc.h"

#define CORR_MAX_ITERS 15      /* Newton iterations of one corrector */
#define CORR_MAX_DY 0.3        /* a wilder update means the corrector has lost the branch */
#define CORR_MAX_REL 0.5       /* ... and so does a correction above this fraction of the step */
#define SOLVE_MAX_ITERS 40     /* Newton at fixed parameters */
#define GRAZE_TOL 1e-4         /* a boundary point this close to a tangency is a grazing */
#define TANGENCY_DONE 1e-10    /* ... and is approached until this close (or no nearer point converges) */
#define MAX_APPROACH 100       /* bound on those approach steps */
#define GAP_SAMPLE_DT 0.02     /* sampling step of a flight for its turning points */
#define BISECT_MAX 200         /* bisection steps of one event location */
#define BISECT_H_TOL 1e-9      /* ... and the arclength bracket a fold needs (see locate_sign) */
#define LOOSE_TOL 1e-10        /* |F| accepted when the corrector stagnates just above the tolerance */
#define VEL_SLOPE_LOOKBACK 200 /* points searched back for the slope of a vanishing impact velocity */

int cont_param_parse(const char *name, enum cont_param *out)
{
    static const char *names[] = {"alpha", "beta", "gamma", "r"};
    for (int k = 0; k < 4; k++)
        if (name && !strcmp(name, names[k])) {
            *out = (enum cont_param)k;
            return 0;
        }
    return -1;
}

const char *cont_param_name(enum cont_param k)
{
    switch (k) {
    case CONT_ALPHA: return "alpha";
    case CONT_BETA: return "beta";
    case CONT_GAMMA: return "gamma";
    case CONT_R: return "r";
    }
    return "?";
}

double cont_param_get(const struct model_params *p, enum cont_param k)
{
    switch (k) {
    case CONT_ALPHA: return p->alpha;
    case CONT_BETA: return p->beta;
    case CONT_GAMMA: return p->gamma;
    case CONT_R: return p->r;
    }
    return ((double)NAN);
}

void cont_param_set(struct model_params *p, enum cont_param k, double value)
{
    switch (k) {
    case CONT_ALPHA: p->alpha = value; break;
    case CONT_BETA: p->beta = value; break;
    case CONT_GAMMA: p->gamma = value; break;
    case CONT_R: p->r = value; break;
    }
}

const char *cont_event_name(enum cont_event_type t)
{
    switch (t) {
    case CONT_EV_FOLD: return "fold";
    case CONT_EV_PERIOD_DOUBLING: return "period_doubling";
    case CONT_EV_NEIMARK_SACKER: return "neimark_sacker";
    case CONT_EV_GRAZING: return "grazing";
    case CONT_EV_STICKING: return "sticking";
    }
    return "?";
}

const char *cont_stop_name(enum cont_stop s)
{
    switch (s) {
    case CONT_STOP_TARGET: return "target";
    case CONT_STOP_WINDOW: return "window";
    case CONT_STOP_GRAZING: return "grazing";
    case CONT_STOP_STICKING: return "sticking";
    case CONT_STOP_FAILED: return "failed";
    case CONT_STOP_MAX_POINTS: return "max_points";
    }
    return "?";
}

struct cont_config cont_default_config(enum cont_param k, double target)
{
    struct cont_config c = {0};
    c.param = k;
    c.target = target;
    c.step = 1e-3;
    c.step_min = 1e-10;
    c.step_max = 5e-3;
    c.max_points = 5000;
    c.switch_branches = 1;
    return c;
}

/* Explicit derivative of one step (v, tau) -> (v', tau') with respect to
 * the parameter k, at fixed (v, tau).  With Delta = tau' - tau, E =
 * e^{-beta Delta}, phi1 = (1 - E)/beta, w = r v + alpha cos tau + gamma/beta,
 * the wall equation is
 *     G = s + alpha (sin tau' - sin tau) + (gamma/beta) Delta - phi1 w - wall' = 0
 * and v' = H = alpha cos tau' + gamma/beta - E w.  Since dG/dtau' = v',
 *     dtau'/dk = -G_k / v',   dv'/dk = H_T dtau'/dk + H_k,
 * H_T = -alpha sin tau' + beta E w the acceleration at arrival, and
 *   alpha: G = sin tau' - sin tau - phi1 cos tau,   H = cos tau' - E cos tau
 *   gamma: G = (Delta - phi1)/beta,                 H = phi1
 *   r:     G = -phi1 v,                             H = -E v
 *   beta:  G = -(g/b) Delta/b + phi1 w/b - Delta E w/b + phi1 (g/b)/b,
 *          H = -(g/b) phi1 + Delta E w              (g/b = gamma/beta).
 * Valid for a step without sticking (the launch is the reset of pre). */
static void step_param_derivative(const struct model_params *p, enum cont_param k,
                                  const struct map_state *pre, const struct map_state *next,
                                  const struct map_step_info *info, double b[2])
{
    const double al = p->alpha, be = p->beta, r = p->r, gob = p->gamma / be;
    double D = info->delta;
    double em = expm1(-be * D);
    double E = 1.0 + em, phi1 = -em / be;
    double s0 = sin(pre->phase), c0 = cos(pre->phase);
    double s1 = sin(next->phase), c1 = cos(next->phase);
    double v = pre->v, v1 = next->v;
    double w = r * v + al * c0 + gob;
    double HT = -al * s1 + be * E * w;
    double G = 0, H = 0;
    switch (k) {
    case CONT_ALPHA:
        G = s1 - s0 - phi1 * c0;
        H = c1 - E * c0;
        break;
    case CONT_GAMMA:
        G = (D - phi1) / be;
        H = phi1;
        break;
    case CONT_R:
        G = -phi1 * v;
        H = -E * v;
        break;
    case CONT_BETA:
        G = -gob * D / be + phi1 * w / be - D * E * w / be + phi1 * gob / be;
        H = -gob * phi1 + D * E * w;
        break;
    }
    double dT = -G / v1;
    b[1] = dT;
    b[0] = HT * dT + H;
}

enum map_status cont_return_map(const struct model_params *p, enum cont_param k,
                                const struct map_state *x, int q, struct map_state *end,
                                double M[2][2], double dp[2], int *walls)
{
    struct map_state cur = *x, nx;
    cur.periods = 0;
    struct map_step_info info;
    double P[2][2] = {{1, 0}, {0, 1}}, d[2] = {0, 0};
    for (int i = 0; i < q; i++) {
        enum map_status st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK)
            return st;
        double J[2][2], b[2];
        if (map_jacobian(p, p->alpha, &cur, &nx, &info, J) != 0)
            return MAP_STALLED;
        step_param_derivative(p, k, &cur, &nx, &info, b);
        double R[2][2];
        for (int a = 0; a < 2; a++)
            for (int c = 0; c < 2; c++)
                R[a][c] = J[a][0] * P[0][c] + J[a][1] * P[1][c];
        double nd0 = J[0][0] * d[0] + J[0][1] * d[1] + b[0];
        double nd1 = J[1][0] * d[0] + J[1][1] * d[1] + b[1];
        d[0] = nd0;
        d[1] = nd1;
        memcpy(P, R, sizeof P);
        if (walls)
            walls[i] = map_wall_of(nx.v);
        cur = nx;
    }
    *end = cur;
    memcpy(M, P, sizeof P);
    dp[0] = d[0];
    dp[1] = d[1];
    return MAP_OK;
}

/* The monodromy's eigenvalues into the orbit's fields (cycle_eigen2, the
 * cycle code's rule) and its stability. */
static void multipliers(struct cont_orbit *o)
{
    double det;
    o->complex_pair = cycle_eigen2(o->M, o->mu_re, o->mu_im, &det);
    o->stable = o->complex_pair ? det < 1 : fabs(o->mu_re[0]) < 1 && fabs(o->mu_re[1]) < 1;
}

/* Smallest wall distance of an interior turning point (v = 0) of the free
 * flight launched at (s0, v0, theta0) and lasting D, by sampling v every
 * GAP_SAMPLE_DT and bisecting each sign change to full precision; a pair
 * of turning points closer than the sampling step is not seen (the
 * s-excursion between them is then below ~|s'''| dt^3, 1e-5).  *wall gets
 * the wall nearest to the closest one, *t_turn its time after the launch.
 * INFINITY if the flight has none. */
static double flight_gap(const struct model_params *p, double theta0, double s0, double v0,
                         double D, int *wall, double *t_turn)
{
    struct flight f;
    flight_init(&f, p->alpha, p->beta, p->gamma, theta0, s0, v0);
    int n = (int)ceil(D / GAP_SAMPLE_DT);
    if (n < 8)
        n = 8;
    double best = HUGE_VAL;
    struct flight_point a, b, c;
    flight_eval(&f, 0, &a);
    double ta = 0;
    for (int i = 1; i <= n; i++) {
        double tb = D * i / n;
        flight_eval(&f, tb, &b);
        if (i < n && ((a.v < 0 && b.v > 0) || (a.v > 0 && b.v < 0))) {
            double lo = ta, hi = tb, vlo = a.v;
            for (int it = 0; it < 60 && hi - lo > 1e-15 * (1 + hi); it++) {
                double mid = 0.5 * (lo + hi);
                flight_eval(&f, mid, &c);
                if ((c.v < 0) == (vlo < 0)) {
                    lo = mid;
                    vlo = c.v;
                } else {
                    hi = mid;
                }
            }
            flight_eval(&f, 0.5 * (lo + hi), &c);
            double s = s0 + c.ds;
            double d0 = -s, d1 = s + 1;
            double dd = d0 < d1 ? d0 : d1;
            if (dd < best) {
                best = dd;
                *wall = d0 < d1 ? 0 : -1;
                *t_turn = 0.5 * (lo + hi);
            }
        }
        a = b;
        ta = tb;
    }
    return best;
}

/* The q points from x, monodromy, multipliers and tangency measures; 0 or
 * -1 (a step not MAP_OK).  The caller sets m and residual. */
static int orbit_fill(const struct model_params *p, const struct map_state *x, int q,
                      struct cont_orbit *o)
{
    struct map_state cur = *x, nx;
    cur.periods = 0;
    struct map_step_info info;
    double P[2][2] = {{1, 0}, {0, 1}};
    o->p = *p;
    o->q = q;
    o->min_v = HUGE_VAL;
    o->min_v_index = 0;
    o->min_gap = HUGE_VAL;
    o->min_gap_index = -1;
    o->min_gap_wall = 0;
    o->min_gap_time = 0;
    for (int i = 0; i < q; i++) {
        o->pts[i] = cur;
        o->pts[i].periods = 0;
        if (fabs(cur.v) < o->min_v) {
            o->min_v = fabs(cur.v);
            o->min_v_index = i;
        }
        if (map_step(p, p->alpha, &cur, &nx, &info) != MAP_OK)
            return -1;
        double J[2][2];
        if (map_jacobian(p, p->alpha, &cur, &nx, &info, J) != 0)
            return -1;
        double R[2][2];
        for (int a = 0; a < 2; a++)
            for (int c = 0; c < 2; c++)
                R[a][c] = J[a][0] * P[0][c] + J[a][1] * P[1][c];
        memcpy(P, R, sizeof P);
        int w = 0;
        double tt = 0;
        double g = flight_gap(p, info.launch_phase, info.launch_s, info.launch_v, info.delta, &w,
                              &tt);
        if (g < o->min_gap) {
            o->min_gap = g;
            o->min_gap_index = (i + 1) % q;
            o->min_gap_wall = w;
            o->min_gap_time = tt;
        }
        nx.periods = cur.periods + nx.periods;
        cur = nx;
        cur.periods = 0;
    }
    memcpy(o->M, P, sizeof P);
    multipliers(o);
    return 0;
}

/* ---- the continuation problem ------------------------------------------ */

enum eval_rc { EV_OK = 0, EV_MAP = 1, EV_NUMERIC = 2 };

struct seg {
    struct model_params p;     /* base parameters (the continued one overwritten) */
    enum cont_param k;
    int q, m;
    int walls[CYCLE_MAX_Q];    /* wall of pts[i] */
    double lo, hi;             /* the window */
    enum map_status last_map;  /* status of the last map failure */
};

static struct map_state state_of(const struct seg *s, const double y[3])
{
    struct map_state x;
    x.v = y[0];
    long long k;
    x.phase = model_reduce_phase(y[1], &k);
    x.periods = 0;
    x.s = s->walls[0];
    return x;
}

/* F and DF = [M - I | dF/dlambda] at y. */
static enum eval_rc eval(struct seg *s, const double y[3], double F[2], double DF[2][3])
{
    struct model_params p = s->p;
    cont_param_set(&p, s->k, y[2]);
    if (model_params_check(&p, 0) != 0)
        return EV_MAP;
    struct map_state x = state_of(s, y), end;
    if (map_wall_of(x.v) != s->walls[0] || x.v == 0)
        return EV_MAP;
    double M[2][2], dp[2];
    int walls[CYCLE_MAX_Q];
    enum map_status st = cont_return_map(&p, s->k, &x, s->q, &end, M, dp, walls);
    if (st != MAP_OK) {
        s->last_map = st;
        return EV_MAP;
    }
    for (int i = 0; i < s->q; i++)
        if (walls[i] != s->walls[(i + 1) % s->q]) {
            s->last_map = MAP_OK;
            return EV_MAP;
        }
    F[0] = end.v - x.v;
    F[1] = map_tau(&end) - x.phase - MODEL_TWO_PI * s->m;
    DF[0][0] = M[0][0] - 1;
    DF[0][1] = M[0][1];
    DF[1][0] = M[1][0];
    DF[1][1] = M[1][1] - 1;
    DF[0][2] = dp[0];
    DF[1][2] = dp[1];
    return EV_OK;
}

/* Solves the 3x3 system A x = b by Gaussian elimination with partial
 * pivoting; -1 if singular. */
static int solve3(double A[3][3], double b[3], double x[3])
{
    int idx[3] = {0, 1, 2};
    for (int c = 0; c < 3; c++) {
        int piv = c;
        for (int r = c + 1; r < 3; r++)
            if (fabs(A[idx[r]][c]) > fabs(A[idx[piv]][c]))
                piv = r;
        int t = idx[c];
        idx[c] = idx[piv];
        idx[piv] = t;
        double d = A[idx[c]][c];
        if (!(fabs(d) > 1e-300))
            return -1;
        for (int r = c + 1; r < 3; r++) {
            double f = A[idx[r]][c] / d;
            for (int j = c; j < 3; j++)
                A[idx[r]][j] -= f * A[idx[c]][j];
            b[idx[r]] -= f * b[idx[c]];
        }
    }
    for (int c = 2; c >= 0; c--) {
        double acc = b[idx[c]];
        for (int j = c + 1; j < 3; j++)
            acc -= A[idx[c]][j] * x[j];
        x[c] = acc / A[idx[c]][c];
    }
    for (int c = 0; c < 3; c++)
        if (!isfinite(x[c]))
            return -1;
    return 0;
}

/* Unit null vector of the 2x3 DF (the cross product of its rows), with a
 * positive component along ref (or along +lambda when ref is NULL). */
static int tangent_of(const double DF[2][3], const double *ref, double t[3])
{
    t[0] = DF[0][1] * DF[1][2] - DF[0][2] * DF[1][1];
    t[1] = DF[0][2] * DF[1][0] - DF[0][0] * DF[1][2];
    t[2] = DF[0][0] * DF[1][1] - DF[0][1] * DF[1][0];
    double n = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (!(n > 0) || !isfinite(n))
        return -1;
    double dot = ref ? t[0] * ref[0] + t[1] * ref[1] + t[2] * ref[2] : t[2];
    double sg = dot < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; i++)
        t[i] *= sg / n;
    return 0;
}

/* Corrector: Newton on F(y) = 0, t0 . (y - y0) = h from y0 + h t0. */
static enum eval_rc correct(struct seg *s, const double y0[3], const double t0[3], double h,
                            double y[3], double *res_out)
{
    for (int i = 0; i < 3; i++)
        y[i] = y0[i] + h * t0[i];
    double res = HUGE_VAL;
    for (int it = 0; it < CORR_MAX_ITERS; it++) {
        double F[2], DF[2][3];
        enum eval_rc rc = eval(s, y, F, DF);
        if (rc != EV_OK)
            return rc;
        double N = t0[0] * (y[0] - y0[0]) + t0[1] * (y[1] - y0[1]) + t0[2] * (y[2] - y0[2]) - h;
        res = fmax(fmax(fabs(F[0]), fabs(F[1])), fabs(N));
        if (res < CONT_NEWTON_TOL) {
            *res_out = res;
            return EV_OK;
        }
        double A[3][3] = {{DF[0][0], DF[0][1], DF[0][2]},
                          {DF[1][0], DF[1][1], DF[1][2]},
                          {t0[0], t0[1], t0[2]}};
        double b[3] = {-F[0], -F[1], -N}, dy[3];
        if (solve3(A, b, dy) != 0)
            return EV_NUMERIC;
        double sz = fmax(fmax(fabs(dy[0]), fabs(dy[1])), fabs(dy[2]));
        if (sz > CORR_MAX_DY)
            return EV_NUMERIC;
        for (int i = 0; i < 3; i++)
            y[i] += dy[i];
        /* the correction of a step h is O(h^2) on a smooth branch: a larger
         * one is a jump to another solution (past a grazing on the same wall
         * the map's first impact moves discontinuously) */
        double dist = 0;
        for (int i = 0; i < 3; i++)
            dist = fmax(dist, fabs(y[i] - y0[i] - h * t0[i]));
        if (dist > CORR_MAX_REL * h + 1e-12)
            return EV_NUMERIC;
        if (sz < 1e-15 * (1 + fabs(y[1])) && res < LOOSE_TOL) {
            *res_out = res;
            return EV_OK; /* stagnated at rounding level */
        }
    }
    if (res < LOOSE_TOL) {
        *res_out = res;
        return EV_OK;
    }
    return EV_NUMERIC;
}

/* A branch point at the corrected y: orbit, tangent (oriented along ref). */
static int make_point(struct seg *s, const double y[3], const double *ref, double res,
                      int segment, struct cont_point *pt)
{
    double F[2], DF[2][3];
    if (eval(s, y, F, DF) != EV_OK)
        return -1;
    if (tangent_of(DF, ref, pt->tangent) != 0)
        return -1;
    struct model_params p = s->p;
    cont_param_set(&p, s->k, y[2]);
    struct map_state x = state_of(s, y);
    if (orbit_fill(&p, &x, s->q, &pt->orb) != 0)
        return -1;
    pt->orb.m = s->m;
    pt->orb.residual = res;
    pt->param = y[2];
    pt->segment = segment;
    return 0;
}

static void point_y(const struct cont_point *pt, double y[3])
{
    y[0] = pt->orb.pts[0].v;
    y[1] = pt->orb.pts[0].phase;
    y[2] = pt->param;
}

static double test_fold(const struct cont_point *pt) { return pt->tangent[2]; }

static double test_pd(const struct cont_point *pt)
{
    const double(*M)[2] = pt->orb.M;
    return 1 + M[0][0] + M[1][1] + (M[0][0] * M[1][1] - M[0][1] * M[1][0]);
}

static double test_ns(const struct cont_point *pt)
{
    if (!pt->orb.complex_pair)
        return ((double)NAN);
    const double(*M)[2] = pt->orb.M;
    return M[0][0] * M[1][1] - M[0][1] * M[1][0] - 1;
}

static int sign_change(double a, double b)
{
    return isfinite(a) && isfinite(b) && ((a < 0 && b >= 0) || (a >= 0 && b < 0));
}

/* Bisection along the arclength from the point a (h = 0) to the point at
 * h1 for a sign change of test.  Stops when the parameter is bracketed
 * within CONT_EVENT_TOL and the arclength within BISECT_H_TOL (near a fold
 * the parameter is quadratic in the arclength, so both ends of a short
 * parameter bracket can still sit a finite distance from the fold).
 * *out gets the bracket end with the smaller |test|. */
static int locate_sign(struct seg *s, const struct cont_point *a, double h1,
                       double (*test)(const struct cont_point *), int segment,
                       struct cont_point *out, double *bracket)
{
    double y0[3], t0[3];
    point_y(a, y0);
    memcpy(t0, a->tangent, sizeof t0);
    double lo = 0, hi = h1;
    struct cont_point plo = *a, phi;
    double y[3], res;
    if (correct(s, y0, t0, hi, y, &res) != EV_OK || make_point(s, y, t0, res, segment, &phi) != 0)
        return -1;
    double flo = test(&plo);
    for (int it = 0; it < BISECT_MAX; it++) {
        if (fabs(phi.param - plo.param) < CONT_EVENT_TOL && hi - lo < BISECT_H_TOL)
            break;
        double mid = 0.5 * (lo + hi);
        struct cont_point pm;
        if (correct(s, y0, t0, mid, y, &res) != EV_OK ||
            make_point(s, y, t0, res, segment, &pm) != 0)
            return -1;
        double fm = test(&pm);
        if (sign_change(flo, fm)) {
            hi = mid;
            phi = pm;
        } else {
            lo = mid;
            plo = pm;
            flo = fm;
        }
    }
    *bracket = fabs(phi.param - plo.param);
    *out = fabs(test(&plo)) <= fabs(test(&phi)) ? plo : phi;
    return 0;
}

/* Bisection for the end of the smooth branch between the point a (h = 0,
 * valid) and h1 (the corrector fails there with a map event).  *out gets
 * the last valid point; *why the status of the map at the failing end. */
static int locate_end(struct seg *s, const struct cont_point *a, double h1, int segment,
                      struct cont_point *out, double *bracket, enum map_status *why,
                      double *h_valid)
{
    double y0[3], t0[3];
    point_y(a, y0);
    memcpy(t0, a->tangent, sizeof t0);
    double lo = 0, hi = h1;
    struct cont_point plo = *a;
    double y[3], res;
    *why = s->last_map;
    for (int it = 0; it < BISECT_MAX && hi - lo > 1e-13; it++) {
        double mid = 0.5 * (lo + hi);
        struct cont_point pm;
        enum eval_rc rc = correct(s, y0, t0, mid, y, &res);
        if (rc == EV_OK && make_point(s, y, t0, res, segment, &pm) == 0) {
            lo = mid;
            plo = pm;
        } else {
            hi = mid;
            if (rc == EV_MAP)
                *why = s->last_map;
        }
    }
    *out = plo;
    *bracket = fabs(hi - lo) * fmax(fabs(t0[2]), 1e-300);
    *h_valid = lo;
    return 0;
}

/* ---- the result --------------------------------------------------------- */

static void push_point(struct cont_result *r, const struct cont_point *pt)
{
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 256;
        r->pts = xrealloc(r->pts, sizeof *r->pts * (size_t)r->cap);
    }
    r->pts[r->n++] = *pt;
}

static int push_event(struct cont_result *r, enum cont_event_type type, int segment,
                      const struct cont_point *at, double bracket, const char *detail)
{
    if (r->nev >= CONT_MAX_EVENTS)
        return -1;
    struct cont_event *e = &r->ev[r->nev];
    memset(e, 0, sizeof *e);
    e->type = type;
    e->segment = segment;
    e->param = at->param;
    e->bracket = bracket;
    e->orb = at->orb;
    snprintf(e->detail, sizeof e->detail, "%s", detail ? detail : "");
    return r->nev++;
}

void cont_result_free(struct cont_result *r)
{
    free(r->pts);
    r->pts = 0;
    r->n = r->cap = 0;
}

/* ---- fixed-parameter Newton --------------------------------------------- */

int cont_orbit_solve(const struct model_params *p, const struct map_state *x0, int q,
                     struct cont_orbit *out)
{
    if (q < 1 || q > CYCLE_MAX_Q || model_params_check(p, 0) != 0)
        return -1;
    struct seg s;
    memset(&s, 0, sizeof s);
    s.p = *p;
    s.k = CONT_ALPHA;
    s.q = q;
    struct map_state x = *x0, end;
    x.periods = 0;
    double M[2][2], dp[2];
    int walls[CYCLE_MAX_Q];
    if (cont_return_map(p, CONT_ALPHA, &x, q, &end, M, dp, walls) != MAP_OK)
        return -1;
    s.walls[0] = map_wall_of(x.v);
    for (int i = 1; i < q; i++)
        s.walls[i] = walls[i - 1];
    if (walls[q - 1] != s.walls[0])
        return -1;
    s.m = (int)lround((map_tau(&end) - x.phase) / MODEL_TWO_PI);
    if (s.m < 1)
        return -1;
    double y[3] = {x.v, x.phase, p->alpha};
    double res = HUGE_VAL;
    for (int it = 0; it < SOLVE_MAX_ITERS; it++) {
        double F[2], DF[2][3];
        if (eval(&s, y, F, DF) != EV_OK)
            return -1;
        res = fmax(fabs(F[0]), fabs(F[1]));
        if (res < CONT_NEWTON_TOL)
            break;
        double det = DF[0][0] * DF[1][1] - DF[0][1] * DF[1][0];
        if (!(fabs(det) > 1e-300))
            return -1;
        double dv = (-F[0] * DF[1][1] + F[1] * DF[0][1]) / det;
        double dt = (-F[1] * DF[0][0] + F[0] * DF[1][0]) / det;
        double sz = fmax(fabs(dv), fabs(dt));
        if (sz > 0.1) { /* damped: stay on one branch */
            dv *= 0.1 / sz;
            dt *= 0.1 / sz;
        }
        y[0] += dv;
        y[1] += dt;
        if (sz < 1e-15 && res < LOOSE_TOL)
            break;
    }
    if (!(res < LOOSE_TOL))
        return -1;
    struct map_state xs = state_of(&s, y);
    if (orbit_fill(p, &xs, q, out) != 0)
        return -1;
    out->m = s.m;
    out->residual = res;
    return 0;
}

int cont_orbit_at(const struct cont_result *r, int seg, double lambda, int stable,
                  struct cont_orbit *out)
{
    int best = -1;
    for (int i = 0; i < r->n; i++) {
        const struct cont_point *pt = &r->pts[i];
        if (pt->segment != seg || (stable >= 0 && pt->orb.stable != stable))
            continue;
        if (best < 0 || fabs(pt->param - lambda) < fabs(r->pts[best].param - lambda))
            best = i;
    }
    if (best < 0)
        return -1;
    struct model_params p = r->pts[best].orb.p;
    cont_param_set(&p, r->param, lambda);
    /* Newton at fixed lambda needs the continued parameter fixed: the
     * alpha-Newton of cont_orbit_solve works for any parameter, since the
     * state block M - I is what it inverts */
    return cont_orbit_solve(&p, &r->pts[best].orb.pts[0], r->pts[best].orb.q, out);
}

/* ---- grazing: the tangency as a smooth system --------------------------- */

/* cont_grazing_solve.  At a grazing the orbit contains a point where the
 * tooth is on a wall with zero relative velocity, the free acceleration
 * pulling it away: either an impact whose arrival velocity has gone to 0
 * (the flight arrives tangentially) or a flight whose turning point has
 * reached a wall.  The impact map itself is singular there (its wall
 * equation has a double root, dtau'/dv ~ 1/v'), so bisection on the map
 * resolves an arrival speed only down to ~3e-7 and the parameter only to
 * about the square of that.  Instead the orbit is cut at the tangency:
 *   - start at the tangency, phase tau_g, as a state at rest on the wall w
 *     (not pressed in: map_step launches it at once, the free flight
 *     through a turning point on the wall);
 *   - n ordinary impacts by the map (all transversal: n = q - 1 for a
 *     vanishing impact velocity, that impact being the tangency itself;
 *     n = q for a turning point), with their analytic derivatives
 *     (map_jacobian, step_param_derivative) in tau_g and lambda;
 *   - from the last of them the closed-form flight (flight.h, MODEL.md),
 *     no impact detection, must come back to the tangency after a time t:
 *         R1 = v(t) = 0,  R2 = s(t) - w = 0,
 *         R3 = tau_e + t - tau_g - 2 pi m = 0    (tau_e the last impact).
 * Three smooth equations in (tau_g, t, lambda), solved by Newton with the
 * exact Jacobian (partials of the closed form below, chained with the
 * map's).  Convergence is quadratic; the floor is the map's accuracy on
 * tau_e and v_e (its root finder locates an impact to ~1e-15, walls within
 * MAP_WALL_TOL), so the error bound reported is GRAZE_RES_FLOOR + |R|
 * propagated through the inverse Jacobian (row lambda): ~1e-12 here.
 * The guess comes from the last orbit the branch resolves: its slow
 * impact (phase, and the flight time into it), or its turning point. */
#define GRAZE_MAX_ITERS 30
#define GRAZE_RES_FLOOR 1e-13  /* accuracy of one residual (MAP_WALL_TOL) */
#define GRAZE_ACCEPT 1e-11     /* largest residual of an accepted solution */
#define GRAZE_MAX_DY 0.05      /* larger Newton updates are damped to this */
#define GRAZE_DONE_DY 1e-13    /* ... and one this small at the floor ends the iteration */
#define GRAZE_TINY_V 1e-300    /* arrival speed of the rest state for map_jacobian */
#define GRAZE_BRACKET_SLACK 10.0 /* a solution this many map brackets away is refused */

struct graze_problem {
    struct model_params p;     /* base parameters (the continued one overwritten) */
    enum cont_param k;
    int wall;                  /* wall of the tangency */
    int n;                     /* map steps from the tangency to the closing flight */
    int walls[CYCLE_MAX_Q];    /* expected wall of arrival 1 .. n */
    int m;                     /* forcing periods of the whole loop */
};

/* The map from the tangency to the launch of the closing flight: where the
 * closing flight leaves from, with its derivatives in the state at the
 * tangency and the parameter. */
struct graze_leg {
    double M[2][2];            /* d(v_e, ph_e) / d(v, tau) at the tangency */
    double dp[2];              /* d(v_e, ph_e) / dlambda */
    double v_e, tau_e, ph_e;   /* the last impact: velocity, time, phase */
    int wall_e;                /* and its wall */
};

/* The g->n map steps at p from the tangency state st0 to the last impact
 * before the closing flight (none when n = 0: the flight leaves from the
 * tangency itself), arriving at the walls g->walls.  0, or -1 if a step
 * failed or the walls changed. */
static int graze_leg(const struct graze_problem *g, const struct model_params *p,
                     const struct map_state *st0, struct graze_leg *L)
{
    const double al = p->alpha;
    L->M[0][0] = L->M[1][1] = 1;
    L->M[0][1] = L->M[1][0] = 0;
    L->dp[0] = L->dp[1] = 0;
    L->v_e = 0;
    L->tau_e = L->ph_e = st0->phase;
    L->wall_e = g->wall;
    if (g->n < 1)
        return 0;
    struct map_state x1;
    struct map_step_info info;
    if (map_step(p, al, st0, &x1, &info) != MAP_OK || map_wall_of(x1.v) != g->walls[0])
        return -1;
    struct map_state pre = *st0;
    pre.v = g->wall == 0 ? GRAZE_TINY_V : -GRAZE_TINY_V; /* map_jacobian refuses v = 0 */
    double J1[2][2], b1[2];
    if (map_jacobian(p, al, &pre, &x1, &info, J1) != 0)
        return -1;
    step_param_derivative(p, g->k, &pre, &x1, &info, b1);
    memcpy(L->M, J1, sizeof L->M);
    L->dp[0] = b1[0];
    L->dp[1] = b1[1];
    struct map_state end = x1;
    double tau1 = map_tau(&x1);
    L->tau_e = tau1;
    if (g->n >= 2) {
        struct map_state x = x1;
        x.periods = 0;
        double Mr[2][2], dr[2];
        int walls[CYCLE_MAX_Q];
        if (cont_return_map(p, g->k, &x, g->n - 1, &end, Mr, dr, walls) != MAP_OK)
            return -1;
        for (int i = 0; i < g->n - 1; i++)
            if (walls[i] != g->walls[i + 1])
                return -1;
        for (int a = 0; a < 2; a++) {
            for (int c = 0; c < 2; c++)
                L->M[a][c] = Mr[a][0] * J1[0][c] + Mr[a][1] * J1[1][c];
            L->dp[a] = Mr[a][0] * b1[0] + Mr[a][1] * b1[1] + dr[a];
        }
        L->tau_e = tau1 - x1.phase + map_tau(&end);
    }
    L->v_e = end.v;
    L->ph_e = end.phase;
    L->wall_e = map_wall_of(L->v_e);
    return 0;
}

/* Partials of the closing flight's (v(t), s(t)) in its launch phase
 * theta0 = ph_e (_th), the velocity v_e of the impact it leaves (_ve), its
 * duration t (_t) and the parameter lambda (_l). */
struct closing_partials {
    double v_th, s_th, v_ve, s_ve, v_t, s_t, v_l, s_l;
};

/* The partials from the closed form of the flight f at p (flight.h),
 * evaluated at t into fp, launched from an impact of velocity v_e. */
static void closing_partials(const struct model_params *p, enum cont_param k,
                             const struct flight *f, const struct flight_point *fp, double t,
                             double v_e, struct closing_partials *d)
{
    const double al = p->alpha, be = p->beta, r = p->r, gob = p->gamma / be;
    double s0 = f->sin0, c0 = f->cos0, st = fp->sn, ct = fp->cs, E = fp->E;
    double phi1 = -expm1(-be * t) / be;
    double c = f->c;
    d->v_th = -al * st + al * s0 * E;
    d->s_th = al * (ct - c0) + al * s0 * phi1;
    d->v_ve = -r * E;
    d->s_ve = -r * phi1;
    d->v_t = fp->acc;
    d->s_t = fp->v;
    d->v_l = 0;
    d->s_l = 0;
    switch (k) {
    case CONT_ALPHA:
        d->v_l = ct - c0 * E;
        d->s_l = st - s0 - c0 * phi1;
        break;
    case CONT_GAMMA:
        d->v_l = phi1;
        d->s_l = (t - phi1) / be;
        break;
    case CONT_R:
        d->v_l = -v_e * E;
        d->s_l = -v_e * phi1;
        break;
    case CONT_BETA:
        d->v_l = -gob / be * (1 - E) - c * t * E;
        d->s_l = -gob / be * (t - phi1) + c * (t * E - phi1) / be;
        break;
    }
}

/* R(y) and DR(y), y = (tau_g, t, lambda); *accel (if non-NULL) the
 * acceleration at the end of the closing flight.  0 or -1 (a map step
 * failed, walls changed, or the tangency is pressed into its wall). */
static int graze_eval(const struct graze_problem *g, const double y[3], double R[3],
                      double D[3][3], double *accel)
{
    struct model_params p = g->p;
    cont_param_set(&p, g->k, y[2]);
    if (model_params_check(&p, 0) != 0 || !(y[1] > 0))
        return -1;
    struct map_state st0 = {0};
    st0.phase = model_reduce_phase(y[0], 0);
    st0.s = g->wall;
    st0.v = 0;
    double a0 = model_free_accel(p.alpha, p.beta, p.gamma, st0.phase);
    if (g->wall == 0 ? a0 >= 0 : a0 <= 0)
        return -1; /* pressed in (or neutral): sticking, not a grazing */
    struct graze_leg L;
    if (graze_leg(g, &p, &st0, &L) != 0)
        return -1;
    /* the closing flight, launched from wall_e with -r v_e at ph_e */
    const double t = y[1];
    struct flight f;
    flight_init(&f, p.alpha, p.beta, p.gamma, L.ph_e, L.wall_e, -p.r * L.v_e);
    struct flight_point fp;
    flight_eval(&f, t, &fp);
    R[0] = fp.v;
    R[1] = L.wall_e + fp.ds - g->wall;
    R[2] = L.tau_e + t - st0.phase - MODEL_TWO_PI * g->m;
    if (accel)
        *accel = fp.acc;
    struct closing_partials d;
    closing_partials(&p, g->k, &f, &fp, t, L.v_e, &d);
    /* chain: (v_e, theta0) depend on (tau_g, lambda) through M and dp */
    D[0][0] = d.v_ve * L.M[0][1] + d.v_th * L.M[1][1];
    D[0][1] = d.v_t;
    D[0][2] = d.v_ve * L.dp[0] + d.v_th * L.dp[1] + d.v_l;
    D[1][0] = d.s_ve * L.M[0][1] + d.s_th * L.M[1][1];
    D[1][1] = d.s_t;
    D[1][2] = d.s_ve * L.dp[0] + d.s_th * L.dp[1] + d.s_l;
    D[2][0] = L.M[1][1] - 1;
    D[2][1] = 1;
    D[2][2] = L.dp[1];
    for (int i = 0; i < 3; i++)
        if (!isfinite(R[i]) || !isfinite(D[i][0]) || !isfinite(D[i][1]) || !isfinite(D[i][2]))
            return -1;
    return 0;
}

/* A solution of the three equations is a grazing of the orbit only if
 * the closing flight stays in the gap before the tangency: it is sampled
 * every GAP_SAMPLE_DT (a crossing of depth below ~|s''| dt^2 / 8 between
 * samples is not seen: this guards against distant solutions of the
 * system, not against tangencies).  0 if it stays, -1 if it leaves. */
static int closing_leaves_gap(const struct graze_problem *g, const double y[3])
{
    struct model_params p = g->p;
    cont_param_set(&p, g->k, y[2]);
    struct map_state st0 = {0};
    st0.phase = model_reduce_phase(y[0], 0);
    st0.s = g->wall;
    struct map_state x = st0, nx;
    struct map_step_info info;
    for (int i = 0; i < g->n; i++) {
        if (map_step(&p, p.alpha, &x, &nx, &info) != MAP_OK)
            return -1;
        x = nx;
    }
    double v0 = g->n ? -p.r * x.v : 0.0;
    int w0 = g->n ? map_wall_of(x.v) : g->wall;
    struct flight f;
    flight_init(&f, p.alpha, p.beta, p.gamma, x.phase, w0, v0);
    int n = (int)ceil(y[1] / GAP_SAMPLE_DT);
    for (int i = 1; i < n; i++) {
        struct flight_point fp;
        flight_eval(&f, y[1] * i / n, &fp);
        double s = w0 + fp.ds;
        if (s > 1e-9 || s < -1 - 1e-9)
            return -1;
    }
    return 0;
}

/* The problem *g and the guess y for the grazing of kind `kind` of the
 * orbit o in parameter k: a vanishing impact velocity starts at that
 * impact (its phase, and the flight time into it), a turning point at the
 * touching flight's extremum.  0, or -1 if o has no such point. */
static int graze_setup(const struct cont_orbit *o, enum cont_param k, enum cont_graze_kind kind,
                       struct graze_problem *g, double y[3])
{
    const int q = o->q;
    memset(g, 0, sizeof *g);
    g->p = o->p;
    g->k = k;
    g->m = o->m;
    y[2] = cont_param_get(&o->p, k);
    int first; /* orbit index of arrival 1 */
    if (kind == CONT_GRAZE_VELOCITY) {
        int i = o->min_v_index;
        if (i < 0 || i >= q)
            return -1;
        const struct map_state *x = &o->pts[i], *xp = &o->pts[(i + q - 1) % q];
        struct map_state nx;
        struct map_step_info info;
        if (map_step(&o->p, o->p.alpha, xp, &nx, &info) != MAP_OK)
            return -1;
        g->wall = map_wall_of(x->v);
        g->n = q - 1;
        first = (i + 1) % q;
        y[0] = x->phase;
        y[1] = info.delta;
    } else {
        int j = o->min_gap_index;
        if (j < 0 || j >= q || !isfinite(o->min_gap))
            return -1;
        const struct map_state *xp = &o->pts[(j + q - 1) % q];
        g->wall = o->min_gap_wall;
        g->n = q;
        first = j;
        y[0] = model_reduce_phase(xp->phase + o->min_gap_time, 0);
        y[1] = o->min_gap_time;
    }
    for (int i = 0; i < g->n; i++)
        g->walls[i] = map_wall_of(o->pts[(first + i) % q].v);
    return 0;
}

/* Newton on R(y) = 0 from y, updates damped to GRAZE_MAX_DY, until the
 * residual is at the floor and the update at the level of its rounding
 * noise (quadratic convergence gets there in one step from |R| ~ 1e-6),
 * or GRAZE_MAX_ITERS; *iters the iterations done.  0, or -1 if an
 * evaluation failed or the Jacobian is singular. */
static int graze_newton(const struct graze_problem *g, double y[3], int *iters)
{
    double R[3], D[3][3], acc = 0, res = HUGE_VAL;
    int it, done = 0;
    for (it = 0; it < GRAZE_MAX_ITERS && !done; it++) {
        if (graze_eval(g, y, R, D, &acc) != 0)
            return -1;
        res = fmax(fmax(fabs(R[0]), fabs(R[1])), fabs(R[2]));
        double A[3][3], b[3] = {-R[0], -R[1], -R[2]}, dy[3];
        memcpy(A, D, sizeof A);
        if (solve3(A, b, dy) != 0)
            return -1;
        double sz = fmax(fmax(fabs(dy[0]), fabs(dy[1])), fabs(dy[2]));
        if (sz > GRAZE_MAX_DY)
            for (int c = 0; c < 3; c++)
                dy[c] *= GRAZE_MAX_DY / sz;
        for (int c = 0; c < 3; c++)
            y[c] += dy[c];
        done = res < GRAZE_RES_FLOOR && sz < GRAZE_DONE_DY;
    }
    *iters = it;
    return 0;
}

/* The error bound on lambda: row lambda of D^-1 against |R| + the floor.
 * 0, or -1 if D is singular. */
static int graze_error_bound(const double D[3][3], const double R[3], double *err)
{
    *err = 0;
    for (int c = 0; c < 3; c++) {
        double A[3][3], b[3] = {0, 0, 0}, z[3];
        memcpy(A, D, sizeof A);
        b[c] = 1;
        if (solve3(A, b, z) != 0)
            return -1;
        *err += fabs(z[2]) * (fabs(R[c]) + GRAZE_RES_FLOOR);
    }
    return 0;
}

int cont_grazing_solve(const struct cont_orbit *o, enum cont_param k, enum cont_graze_kind kind,
                       struct cont_grazing *out)
{
    if (!o || !out || o->q < 1 || o->q > CYCLE_MAX_Q || (int)k < 0 || (int)k > 3)
        return -1;
    struct graze_problem g;
    double y[3];
    int it;
    if (graze_setup(o, k, kind, &g, y) != 0 || graze_newton(&g, y, &it) != 0)
        return -1;
    double R[3], D[3][3], acc = 0;
    if (graze_eval(&g, y, R, D, &acc) != 0)
        return -1;
    double res = fmax(fmax(fabs(R[0]), fabs(R[1])), fabs(R[2]));
    if (!(res < GRAZE_ACCEPT) || closing_leaves_gap(&g, y) != 0)
        return -1;
    double err;
    if (graze_error_bound(D, R, &err) != 0)
        return -1;
    memset(out, 0, sizeof *out);
    out->kind = kind;
    out->param = y[2];
    out->error = err;
    out->residual = res;
    out->phase = model_reduce_phase(y[0], 0);
    out->flight_time = y[1];
    out->accel = acc;
    out->wall = g.wall;
    out->iterations = it;
    return 0;
}

/* ---- the continuation loop ---------------------------------------------- */

/* Is lambda outside the window (with a rounding slack)? */
static int outside(const struct seg *s, double lam)
{
    double slack = 1e-14 * (1 + fabs(s->hi));
    return lam < s->lo - slack || lam > s->hi + slack;
}

/* Solves at the window edge lam_edge from the point pt, pushes it. */
static void finish_at(struct cont_result *r, struct seg *s, const struct cont_point *pt,
                      double lam_edge, int segment)
{
    struct model_params p = pt->orb.p;
    cont_param_set(&p, s->k, lam_edge);
    struct cont_point e = *pt;
    if (cont_orbit_solve(&p, &pt->orb.pts[0], s->q, &e.orb) == 0) {
        double y[3] = {e.orb.pts[0].v, e.orb.pts[0].phase, lam_edge};
        struct cont_point full;
        if (make_point(s, y, pt->tangent, e.orb.residual, segment, &full) == 0)
            push_point(r, &full);
    }
}

/* The doubled orbit next to a period doubling: Newton for 2q impacts from
 * the PD point displaced along the eigenvector of the multiplier -1, at
 * parameters just either side; 0 and *out, *dir (the side) or -1. */
static int find_doubled(const struct seg *s, const struct cont_orbit *pd, double lam,
                        struct cont_orbit *out, double *dir)
{
    if (2 * pd->q > CYCLE_MAX_Q)
        return -1;
    const double(*M)[2] = pd->M;
    /* (M + I) e = 0: e orthogonal to the larger row of M + I */
    double a = M[0][0] + 1, b = M[0][1], c = M[1][0], d = M[1][1] + 1;
    double e0, e1;
    if (a * a + b * b >= c * c + d * d) {
        e0 = -b;
        e1 = a;
    } else {
        e0 = -d;
        e1 = c;
    }
    double n = sqrt(e0 * e0 + e1 * e1);
    if (!(n > 0))
        return -1;
    e0 /= n;
    e1 /= n;
    static const double dl[] = {1e-5, 1e-4, 1e-3};
    static const double eps[] = {1e-3, 1e-2, 3e-2, 1e-1};
    for (size_t i = 0; i < sizeof dl / sizeof dl[0]; i++)
        for (int side = -1; side <= 1; side += 2) {
            double l2 = lam + side * dl[i];
            if (outside(s, l2))
                continue;
            struct model_params p = pd->p;
            cont_param_set(&p, s->k, l2);
            for (size_t j = 0; j < sizeof eps / sizeof eps[0]; j++)
                for (int sg = -1; sg <= 1; sg += 2) {
                    struct map_state x = pd->pts[0];
                    x.v += sg * eps[j] * e0;
                    long long k;
                    x.phase = model_reduce_phase(x.phase + sg * eps[j] * e1, &k);
                    struct cont_orbit o;
                    if (map_wall_of(x.v) != map_wall_of(pd->pts[0].v))
                        continue;
                    if (cont_orbit_solve(&p, &x, 2 * pd->q, &o) != 0)
                        continue;
                    /* a genuine doubled orbit: its two halves differ */
                    double dv = fabs(o.pts[0].v - o.pts[pd->q].v);
                    double dp = fabs(o.pts[0].phase - o.pts[pd->q].phase);
                    if (dv + dp < 1e-7)
                        continue;
                    *out = o;
                    *dir = side;
                    return 0;
                }
        }
    return -1;
}

struct pending {
    struct cont_orbit start;
    double dir;          /* initial sign of dlambda */
    int parent_event;
};

static void classify_end(const struct cont_point *b, enum map_status why,
                         enum cont_event_type *type, char *detail, size_t n)
{
    const struct cont_orbit *o = &b->orb;
    const struct map_state *x = &o->pts[o->min_v_index];
    double vrel = o->min_v, grel = o->min_gap;
    if (vrel <= grel) {
        double a = model_free_accel(o->p.alpha, o->p.beta, o->p.gamma, x->phase);
        int wall = map_wall_of(x->v);
        int pushes = wall == 0 ? a > 0 : a < 0;
        *type = pushes || why == MAP_STUCK ? CONT_EV_STICKING : CONT_EV_GRAZING;
        snprintf(detail, n, "impact %d at wall %d arrives with velocity %.3g -> 0 (%s)",
                 o->min_v_index, wall, x->v,
                 pushes ? "the free acceleration pushes into the wall: sticking"
                        : "the tooth leaves the wall tangentially");
    } else {
        *type = why == MAP_STUCK ? CONT_EV_STICKING : CONT_EV_GRAZING;
        snprintf(detail, n, "the flight ending at impact %d touches the wall %d (gap %.3g -> 0)",
                 o->min_gap_index, o->min_gap_wall, o->min_gap);
    }
}

/* Segments allowed by cfg (its max_segments, 0 or out of range: all). */
static int seg_limit(const struct cont_config *cfg)
{
    int m = cfg->max_segments;
    return m >= 1 && m <= CONT_MAX_SEGMENTS ? m : CONT_MAX_SEGMENTS;
}

/* The grazing event *e, bracketed by the map at the branch point *b (to
 * within br): solved as the tangency system (cont_grazing_solve) and kept
 * if the solution lies within the map's bracket (a generous multiple of
 * it: the bracket of a vanishing impact velocity is an extrapolation);
 * else the map's bracket stands (residual 0). */
static void refine_grazing(struct cont_event *e, const struct cont_point *b, enum cont_param k,
                           double br)
{
    enum cont_graze_kind kind =
        b->orb.min_v <= b->orb.min_gap ? CONT_GRAZE_VELOCITY : CONT_GRAZE_TURNING;
    struct cont_grazing gz;
    if (cont_grazing_solve(&b->orb, k, kind, &gz) != 0)
        return;
    if (!(fabs(gz.param - b->param) <= GRAZE_BRACKET_SLACK * br + 1e-9))
        return;
    e->param = gz.param;
    e->bracket = gz.error;
    e->residual = gz.residual;
    e->tangency_phase = gz.phase;
    e->tangency_wall = gz.wall;
}

/* One segment's walk along its branch: where it writes, and its state
 * between steps. */
struct walk {
    struct cont_result *r;
    const struct cont_config *cfg;
    struct cont_segment *sg;     /* r->seg[segment] */
    int segment;
    double lam_start;            /* the parameter where the whole run started */
    struct seg s;
    struct cont_point cur;       /* the last point accepted */
    double h;                    /* the next arclength step */
    int count;                   /* points of the segment so far */
    int approach;                /* steps taken towards a tangency (at most MAX_APPROACH) */
};

/* What follows a step that failed (walk_end). */
enum end_action {
    END_RETRY,                   /* nothing at the end of the branch: retry with a shorter step */
    END_APPROACH,                /* stepped on towards a tangency from a nearer point */
    END_STOP,                    /* the segment stops at a grazing or sticking */
};

/* The segment record and the walk from pd: the walls of the start orbit
 * fixed, the window between lam_start and the target, the start orbit as
 * the first point.  0, or -1 with the segment stopped (the start orbit is
 * not regular). */
static int walk_start(struct walk *w, struct cont_result *r, const struct cont_config *cfg,
                      const struct pending *pd, int segment, double lam_start)
{
    w->r = r;
    w->cfg = cfg;
    w->segment = segment;
    w->lam_start = lam_start;
    struct cont_segment *sg = w->sg = &r->seg[segment];
    memset(sg, 0, sizeof *sg);
    sg->q = pd->start.q;
    sg->first = r->n;
    sg->parent_event = pd->parent_event;

    struct seg *s = &w->s;
    memset(s, 0, sizeof *s);
    s->p = pd->start.p;
    s->k = cfg->param;
    s->q = pd->start.q;
    s->m = pd->start.m;
    for (int i = 0; i < s->q; i++)
        s->walls[i] = map_wall_of(pd->start.pts[i].v);
    s->lo = fmin(lam_start, cfg->target);
    s->hi = fmax(lam_start, cfg->target);

    double y[3] = {pd->start.pts[0].v, pd->start.pts[0].phase,
                   cont_param_get(&pd->start.p, cfg->param)};
    double ref[3] = {0, 0, pd->dir};
    if (make_point(s, y, ref, pd->start.residual, segment, &w->cur) != 0) {
        sg->stop = CONT_STOP_FAILED;
        snprintf(sg->stop_detail, sizeof sg->stop_detail, "the start orbit is not regular");
        return -1;
    }
    push_point(r, &w->cur);
    w->h = cfg->step;
    w->count = 1;
    w->approach = 0;
    return 0;
}

/* One predictor-corrector step of w->h from w->cur into *next (corrector
 * residual *res).  EV_OK; EV_MAP when the map failed or the walls changed;
 * EV_NUMERIC when the corrector failed or the step jumped across a sharp
 * turn of the branch (then a shorter one is needed). */
static enum eval_rc walk_step(struct walk *w, struct cont_point *next, double *res)
{
    double y0[3], yn[3];
    point_y(&w->cur, y0);
    enum eval_rc rc = correct(&w->s, y0, w->cur.tangent, w->h, yn, res);
    if (rc == EV_OK && make_point(&w->s, yn, w->cur.tangent, *res, w->segment, next) != 0)
        rc = EV_MAP;
    if (rc == EV_OK) {
        double dot = 0;
        for (int i = 0; i < 3; i++)
            dot += next->tangent[i] * w->cur.tangent[i];
        if (dot < 0.5)
            rc = EV_NUMERIC;
    }
    return rc;
}

/* The bracket br of a tangency of the impact velocity at b, widened to
 * the distance to where the velocity would reach 0: the map stops
 * resolving an impact velocity before it is 0 (chatter thresholds, map.h),
 * so the tangency lies about g / |dg/dlambda| further on, the slope from b
 * and the last point of the segment (at most VEL_SLOPE_LOOKBACK back) whose
 * velocity is clearly larger. */
static double velocity_tangency_bracket(const struct walk *w, const struct cont_point *b,
                                        double g, double br)
{
    const struct cont_result *r = w->r;
    for (int i = r->n - 1; b->orb.min_v <= b->orb.min_gap && i >= w->sg->first &&
                           i >= r->n - VEL_SLOPE_LOOKBACK;
         i--) {
        const struct cont_point *pp = &r->pts[i];
        double gp = pp->orb.min_v;
        if (gp > 1.5 * g && pp->param != b->param) {
            br = fmax(br, fabs(g * (b->param - pp->param) / (g - gp)));
            break;
        }
    }
    return br;
}

/* The segment ends at b, within br, at a grazing or sticking (as
 * classify_end finds from the map status why): b and the event recorded,
 * a grazing refined by the tangency system, the segment stopped. */
static void stop_at_tangency(struct walk *w, const struct cont_point *b, double br,
                             enum map_status why)
{
    struct cont_result *r = w->r;
    struct cont_segment *sg = w->sg;
    enum cont_event_type type;
    char detail[112];
    classify_end(b, why, &type, detail, sizeof detail);
    push_point(r, b);
    int ei = push_event(r, type, w->segment, b, br, detail);
    if (type == CONT_EV_GRAZING && ei >= 0)
        refine_grazing(&r->ev[ei], b, w->s.k, br);
    double at = ei >= 0 ? r->ev[ei].param : b->param;
    sg->stop = type == CONT_EV_STICKING ? CONT_STOP_STICKING : CONT_STOP_GRAZING;
    snprintf(sg->stop_detail, sizeof sg->stop_detail, "%s at %s = %.12g: %s",
             cont_event_name(type), cont_param_name(w->s.k), at, detail);
}

/* After a step that failed with a map event, or any failure next to a
 * tangency: the smooth branch may end here.  The last regular point b
 * before the end is located; if b is near a tangency but not yet at it,
 * the corrector gave up where the branch bends sharply next to it, and the
 * walk steps on from b (END_APPROACH); at a tangency the segment stops
 * there (END_STOP); else END_RETRY. */
static enum end_action walk_end(struct walk *w)
{
    struct cont_point b;
    double br, hv;
    enum map_status why;
    locate_end(&w->s, &w->cur, w->h, w->segment, &b, &br, &why, &hv);
    double g = fmin(b.orb.min_v, b.orb.min_gap);
    if (g < GRAZE_TOL && g > TANGENCY_DONE && hv > 1e-12 && w->approach < MAX_APPROACH) {
        push_point(w->r, &b);
        w->count++;
        w->cur = b;
        w->h = fmax(w->cfg->step_min, hv);
        w->approach++;
        return END_APPROACH;
    }
    if (g < GRAZE_TOL) {
        br = velocity_tangency_bracket(w, &b, g, br);
        stop_at_tangency(w, &b, br, why);
        return END_STOP;
    }
    return END_RETRY;
}

/* Halves the step after a failure.  0, or 1 with the segment stopped when
 * it falls below the smallest step. */
static int walk_shorten(struct walk *w)
{
    w->h *= 0.5;
    if (w->h >= w->cfg->step_min)
        return 0;
    w->sg->stop = CONT_STOP_FAILED;
    snprintf(w->sg->stop_detail, sizeof w->sg->stop_detail,
             "the corrector failed at %s = %.12g with the smallest step", cont_param_name(w->s.k),
             w->cur.param);
    return 1;
}

/* The folds, period doublings and Neimark-Sacker points between w->cur
 * and next, in arclength order, located and recorded (inside the window);
 * at a period doubling, when branches are switched and there is room, the
 * doubled branch is queued as a later segment. */
static void walk_events(struct walk *w, const struct cont_point *next, struct pending *queue,
                        int *nqueue)
{
    static const struct {
        double (*test)(const struct cont_point *);
        enum cont_event_type type;
    } tests[] = {
        {test_fold, CONT_EV_FOLD},
        {test_pd, CONT_EV_PERIOD_DOUBLING},
        {test_ns, CONT_EV_NEIMARK_SACKER},
    };
    for (size_t t = 0; t < sizeof tests / sizeof tests[0]; t++) {
        if (!sign_change(tests[t].test(&w->cur), tests[t].test(next)))
            continue;
        struct cont_point e;
        double br;
        if (locate_sign(&w->s, &w->cur, w->h, tests[t].test, w->segment, &e, &br) != 0)
            continue;
        if (outside(&w->s, e.param))
            continue;
        int ei = push_event(w->r, tests[t].type, w->segment, &e, br, "");
        if (tests[t].type == CONT_EV_PERIOD_DOUBLING && w->cfg->switch_branches && ei >= 0 &&
            1 + *nqueue < seg_limit(w->cfg)) {
            struct pending np;
            if (find_doubled(&w->s, &e.orb, e.param, &np.start, &np.dir) == 0) {
                np.parent_event = ei;
                queue[(*nqueue)++] = np;
            }
        }
    }
}

/* If next lies outside the window, the segment ends on its edge (at the
 * target, or at the other end when the branch turned back): 1, else 0. */
static int walk_window(struct walk *w, const struct cont_point *next)
{
    const struct seg *s = &w->s;
    if (!outside(s, next->param))
        return 0;
    int past_target =
        (w->cfg->target >= w->lam_start) ? next->param > s->hi : next->param < s->lo;
    double edge = next->param > s->hi ? s->hi : s->lo;
    finish_at(w->r, &w->s, &w->cur, edge, w->segment);
    w->sg->stop = past_target ? CONT_STOP_TARGET : CONT_STOP_WINDOW;
    snprintf(w->sg->stop_detail, sizeof w->sg->stop_detail, "%s = %.12g reached",
             cont_param_name(s->k), edge);
    return 1;
}

/* next becomes the current point; the step grows by 1.5 (up to step_max)
 * after an easy correction or while it is below step_max. */
static void walk_accept(struct walk *w, const struct cont_point *next, double res)
{
    push_point(w->r, next);
    w->count++;
    w->cur = *next;
    w->cur.orb.pts[0].phase = model_reduce_phase(w->cur.orb.pts[0].phase, 0);
    if (res < 1e-3 * CONT_NEWTON_TOL || w->h < w->cfg->step_max)
        w->h = fmin(w->cfg->step_max, w->h * 1.5);
}

/* One segment: the branch through pd->start walked step by step, with its
 * events, until it leaves the window, ends at a tangency, reaches
 * max_points or the corrector fails.  Period doublings found on the way
 * may queue new segments in queue[*nqueue]. */
static void run_segment(struct cont_result *r, const struct cont_config *cfg,
                        const struct pending *pd, int segment, double lam_start,
                        struct pending *queue, int *nqueue)
{
    struct walk w;
    if (walk_start(&w, r, cfg, pd, segment, lam_start) != 0)
        return;
    for (;;) {
        if (w.count >= cfg->max_points) {
            w.sg->stop = CONT_STOP_MAX_POINTS;
            snprintf(w.sg->stop_detail, sizeof w.sg->stop_detail, "%d points", w.count);
            break;
        }
        struct cont_point next;
        double res;
        enum eval_rc rc = walk_step(&w, &next, &res);
        if (rc != EV_OK) {
            enum end_action a = END_RETRY;
            if (rc == EV_MAP || fmin(w.cur.orb.min_v, w.cur.orb.min_gap) < GRAZE_TOL)
                a = walk_end(&w);
            if (a == END_APPROACH)
                continue;
            if (a == END_STOP || walk_shorten(&w))
                break;
            continue;
        }
        walk_events(&w, &next, queue, nqueue);
        if (walk_window(&w, &next))
            break;
        walk_accept(&w, &next, res);
    }
    w.sg->count = r->n - w.sg->first;
}

int cont_run(const struct cont_orbit *start, const struct cont_config *cfg,
             struct cont_result *out)
{
    memset(out, 0, sizeof *out);
    if (!start || !cfg || start->q < 1 || start->q > CYCLE_MAX_Q || !(cfg->step > 0) ||
        !(cfg->step_min > 0) || !(cfg->step_max >= cfg->step) || cfg->max_points < 2 ||
        !isfinite(cfg->target) || (int)cfg->param < 0 || (int)cfg->param > 3)
        return -1;
    out->param = cfg->param;
    double lam0 = cont_param_get(&start->p, cfg->param);
    struct pending queue[CONT_MAX_SEGMENTS];
    int nq = 0;
    struct pending first = {*start, cfg->target >= lam0 ? 1.0 : -1.0, -1};
    run_segment(out, cfg, &first, 0, lam0, queue, &nq);
    out->nseg = 1;
    for (int i = 0; i < nq && out->nseg < seg_limit(cfg); i++) {
        run_segment(out, cfg, &queue[i], out->nseg, lam0, queue, &nq);
        out->nseg++;
    }
    return 0;
}
