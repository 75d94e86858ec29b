/* saddle: chaotic transients of the noiseless map and the chaotic saddle
 * that carries them: transient lifetimes, the escape rate, the saddle's
 * natural measure and Lyapunov exponents, the Kantz-Grassberger relation,
 * and the power law of the lifetime at a crisis.
 *
 * LIFETIME of one initial condition (saddle_lifetime).  The targets are the
 * periodic attractors (their points).  The trajectory is iterated until it
 * comes within capture_radius of a target point (on the same wall; the
 * distance is max(|dv|, |dphase| mod 2 pi), as in cycle.h); its lifetime T
 * is 1 + the last impact at which it was farther than far_radius from every
 * target point (0 if never), so the final approach to the attractor, slow
 * next to a fold, is not counted as transient.  A run that hits the budget
 * is censored (T = the budget).
 *
 * ESCAPE RATE (saddle_escape_fit).  On a chaotic saddle P(T > t) ~ e^{-kappa t}
 * (Kadanoff & Tang 1984; Lai & Tel, "Transient Chaos", 2011, ch. 2).  From
 * the lifetimes T >= t0, with excess X = T - t0 the geometric law
 * P(X = k) = (1 - p)^k p gives the maximum-likelihood estimate with right
 * censoring p = d / (d + sum X) (d escapes, censored runs count their whole
 * exposure), kappa = -ln(1 - p), standard error p / sqrt(d (1 - p)) (Fisher
 * information).  The estimate is exact in law for a geometric tail, so the
 * test on a linear open map (survival (2/3)^t) has a closed-form answer.
 *
 * NATURAL MEASURE AND EXPONENTS (long-lived trajectories, the "sprinkler":
 * Kantz & Grassberger 1985; Hsu, Ott & Grebogi 1988).  Points of a
 * trajectory with lifetime T at times t with t >= edge and T - t >= edge
 * lie, up to e^{-(lambda1 - kappa) edge}, on the saddle with its natural
 * measure; the Lyapunov exponents of the saddle are the QR exponents
 * (lyap.h) summed over those windows divided by their total length.
 * Kantz-Grassberger: the partial dimensions along the unstable and stable
 * directions are d_u = 1 - kappa / lambda1 and d_s = (lambda1 - kappa) /
 * |lambda2|, the information dimension of the saddle D1 = d_u + d_s.
 *
 * CRISIS LAW (saddle_power_fit).  tau = C (a - a_c)^(-g): for each trial a_c
 * below every a, weighted least squares of ln tau on ln(a - a_c); a_c
 * minimises chi^2 (golden section), its error where chi^2 rises by 1
 * (profile), g and its error from the linear fit at the best a_c; both
 * errors are widened by sqrt(chi^2 / (n - 3)) when that exceeds 1 (the
 * law is then only approximate over the range fitted).
 *
 * All functions are pure (no globals, no I/O, no threads).
 */
#ifndef RATTLE_SADDLE_H
#define RATTLE_SADDLE_H

#include "cycle.h"
#include "map.h"
#include "model.h"

/* A periodic attractor as its impact points. */
struct saddle_target {
    int q;
    struct map_state pts[CYCLE_MAX_Q];
};

struct saddle_config {
    double far_radius;      /* farther than this from every target: transient (0.05) */
    double capture_radius;  /* this close to a target point: the run ends (1e-5) */
    int max_impacts;        /* budget per run (100000) */
    int edge;               /* impacts cut at both ends of a saddle window (30) */
    int point_stride;       /* keep every stride-th window point (1) */
};

struct saddle_config saddle_default_config(void);

struct saddle_run {
    int lifetime;           /* T (the budget if censored) */
    int censored;           /* 1: the budget ran out first */
    int failed;             /* 1: the map stalled or stuck forever */
    int target;             /* captured by this target (-1 if censored or failed) */
    int window;             /* impacts in the saddle window [edge, T - edge) (0 if T < 2 edge) */
    double lsum[2];         /* QR log-stretches summed over the window */
    double dsum;            /* flight times summed over the window */
    int npts;               /* window points stored */
};

/* Per-run scratch of max_impacts + 1 entries (one per worker). */
struct saddle_scratch {
    int cap;
    double *cum;            /* cumulative QR sums, 3 per impact */
    struct map_state *st;
};
void saddle_scratch_init(struct saddle_scratch *s, int max_impacts);
void saddle_scratch_free(struct saddle_scratch *s);

/* The lifetime of the initial condition (s0, v0, tau0) in the gap at p
 * (noiseless), with window statistics; the window points (pre-impact
 * states, periods 0), every point_stride-th, go to pts[0 .. max_pts-1]
 * when pts is non-NULL (out->npts of them).  Returns 0, or -1 for bad
 * input (then *out is unspecified). */
int saddle_lifetime(const struct model_params *p, const struct saddle_target *tg, int ntg,
                    double s0, double v0, double tau0, const struct saddle_config *cfg,
                    struct saddle_scratch *scratch, struct saddle_run *out,
                    struct map_state *pts, int max_pts);

struct saddle_escape {
    double kappa, kappa_err;
    double t0;              /* the cutoff used */
    int used;               /* runs with T >= t0 */
    int escaped, censored;  /* among them */
};

/* Escape rate from lifetimes T[0..n-1] (censored[i] != 0: T[i] is a lower
 * bound) using those with T >= t0.  Returns 0, or -1 if no run escaped
 * past t0. */
int saddle_escape_fit(const int *T, const unsigned char *censored, int n, int t0,
                      struct saddle_escape *out);

/* Kantz-Grassberger: D1 from lambda1 > 0 > lambda2 and kappa (NaN if the
 * exponents do not have those signs); *du, *ds (if non-NULL) the partial
 * dimensions. */
double saddle_kg_dimension(double lambda1, double lambda2, double kappa, double *du,
                           double *ds);

struct saddle_power {
    double ac, ac_err;      /* critical parameter and its 1-sigma error */
    double g, g_err;        /* exponent */
    double lnC;             /* ln C */
    double chi2;            /* at the minimum, with n - 3 degrees of freedom */
    int n;
};

/* Fits tau = C (a - a_c)^(-g) to points (a[i], tau[i] +- err[i]), all
 * a[i] on the same side of a_c, which is searched in (lo, hi) with
 * hi < min a (or lo > max a for a law below a_c: then |a - a_c|).
 * Returns 0, or -1 (fewer than 3 points, bad errors, a bad search range). */
int saddle_power_fit(const double *a, const double *tau, const double *err, int n, double lo,
                     double hi, struct saddle_power *out);

/* LAMINAR PHASES (saddle_laminar_run).  Below a fold at which an orbit is
 * born on a chaotic attractor (type-I intermittency, Pomeau & Manneville
 * 1980), the attractor lingers near the ghost of the orbit for laminar
 * phases whose mean length diverges as (alpha_c - alpha)^(-1/2).  A laminar
 * phase is a maximal run of impacts within radius of the ghost's points (on
 * the same wall); runs shorter than min_len (chance passes) and the runs cut
 * by the ends of the record are not counted. */
struct saddle_laminar {
    long long impacts;      /* impacts examined (after the transient) */
    long long phases;       /* laminar phases counted */
    double sum, sum2;       /* sum of their lengths, and of the squares */
    int failed;             /* the map stalled or stuck forever */
};

/* One trajectory from (s0, v0, tau0): transient impacts skipped, then
 * impacts examined.  Returns 0, or -1 for bad input. */
int saddle_laminar_run(const struct model_params *p, const struct saddle_target *ghost,
                       double radius, int min_len, double s0, double v0, double tau0,
                       long long transient, long long impacts, struct saddle_laminar *out);

/* Information dimension of a point set in the plane by box counting:
 * the slope of sum p ln p against ln eps over the box sizes eps[0..ne-1]
 * (a least-squares line; the entropy with the Miller-Madow correction
 * (boxes - 1)/(2n) of its sampling bias, still low where boxes are nearly
 * as many as points, so use sizes with many points per box); coordinates
 * (v, phase): the edges of the boxes sit on multiples of eps.  *err gets the standard
 * error of the slope.  NaN if fewer than two sizes or points. */
double saddle_info_dimension(const struct map_state *pts, int n, const double *eps, int ne,
                             double *err);

#endif
