/* map.c: next-impact finder, chatter, sticking and the Jacobian of the
 * impact map.  The method and its no-miss argument are in include/map.h. */
#include "map.h"

#include <math.h>

#include "flight.h"
#include "march.h"

/* fmin/fmax are library calls at -O2 (NaN rules); these are not, and
 * nothing here is NaN once the inputs are checked. */
static inline double dmin(double a, double b) { return a < b ? a : b; }
static inline double dmax(double a, double b) { return a > b ? a : b; }

/* map_step's march written once (march_point_inline) but compiled into
 * map_step as if written there: a call per march point would cost ~5 %. */
#define INLINE_ALWAYS __attribute__((always_inline))

/* A release whose fourth-order departure step would be shorter than this is
 * a (measure-zero) tangential release: the march proceeds from it anyway. */
#define DEPART_MIN 1e-12
/* A crossing bracketed this tightly (in time) is taken as located. */
#define BRACKET_TOL 2e-15

double map_tau(const struct map_state *st)
{
    return MODEL_TWO_PI * (double)st->periods + st->phase;
}

/* Smallest u > 0 at which the comparison distance d - w u - K u^2/2 (d >= 0,
 * w: approach speed, K: bound on the approach acceleration) reaches zero;
 * HUGE_VAL if it never does.  Written in the two forms that avoid
 * cancellation. */
static inline double first_root(double d, double w, double K)
{
    double disc = w * w + 2.0 * K * d;
    if (K > 0) {
        double sq = sqrt(disc);
        return w <= 0 ? (sq - w) / K : 2.0 * d / (w + sq);
    }
    if (w <= 0 || disc < 0)
        return HUGE_VAL;
    return 2.0 * d / (w + sqrt(disc));
}

/* Does the comparison distance d - w u - K u^2/2 (d >= 0) stay positive for
 * all u in [0, h]?  If K >= 0 it is concave: check u = h; else it is
 * convex: check also its vertex u = w/|K| when that lies inside. */
static inline int clear_of(double d, double w, double K, double h)
{
    if (!(d - h * (w + 0.5 * K * h) > 0))
        return 0;
    if (K < 0 && w > 0 && w < -K * h)
        return 2.0 * d * -K > w * w;
    return 1;
}

/* sup over u in [0, h] of q(u) = b u + c u^2 (h > 0): at an end, or at
 * the vertex -b/(2c) of a concave q when that lies inside. */
static inline double sup_q(double b, double c, double h)
{
    double m = dmax(h * (b + c * h), 0.0);
    if (c < 0 && b > 0 && b < -2.0 * c * h)
        m = b * b / (-4.0 * c);
    return m;
}

/* Series for small arguments (Estrin's scheme: the march is latency-bound):
 * for |u| <= LOCAL_U, sin u with u - sin u (to u^19), and 1 - cos u (to
 * u^20): truncation below 1e-22 relative; for 0 <= x <= LOCAL_X, g2(x) =
 * (e^{-x} - 1 + x)/x^2 (to x^10: below 1e-22 relative). */
static inline double sin_small(double u, double *u_minus_sin)
{
    double z = u * u, z2 = z * z, z4 = z2 * z2;
    double p = ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040 + z * (1.0 / 362880))) +
               z4 * ((-1.0 / 39916800 + z * (1.0 / 6227020800.0)) +
                     z2 * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)) +
                     z4 * (-1.0 / 121645100408832000.0));
    double r = (u * z) * p;
    *u_minus_sin = -r;
    return u + r;
}
static inline double one_minus_cos_small(double u)
{
    double z = u * u, z2 = z * z, z4 = z2 * z2;
    double p = ((0.5 + z * (-1.0 / 24)) + z2 * (1.0 / 720 + z * (-1.0 / 40320))) +
               z4 * ((1.0 / 3628800 + z * (-1.0 / 479001600)) +
                     z2 * (1.0 / 87178291200.0 + z * (-1.0 / 20922789888000.0)) +
                     z4 * (1.0 / 6402373705728000.0 + z * (-1.0 / 2432902008176640000.0)));
    return z * p;
}
static inline double g2_small(double x)
{
    double x2 = x * x, x4 = x2 * x2;
    return ((0.5 - x * (1.0 / 6)) + x2 * (1.0 / 24 - x * (1.0 / 120))) +
           x4 * ((1.0 / 720 - x * (1.0 / 5040)) + x2 * (1.0 / 40320 - x * (1.0 / 362880)) +
                 x4 * ((1.0 / 3628800 - x * (1.0 / 39916800)) + x2 * (1.0 / 479001600)));
}

/* The flight u after an evaluated point pt (0 <= u <= LOCAL_U): the
 * cancellation-free short form of flight.h, written from the state at pt
 * (the flight from there is the flight from a launch at phase theta0 + t
 * with velocity v(t)), with sin, cos and g2 of the offset from their series
 * (g2 from flight_g2 when beta u may exceed LOCAL_X): as accurate as
 * flight_eval, and with full relative precision for short offsets.
 * incr = ds(t+u) - ds(t). */
struct near_point {
    double incr, v, sn, cs, E;
};
static inline void near_eval(const struct flight *f, const struct flight_point *pt, double u,
                             int g2_series, struct near_point *o)
{
    double tms, su = sin_small(u, &tms), cm = one_minus_cos_small(u);
    double x = f->beta * u;
    double q = u * u * (g2_series ? g2_small(x) : flight_g2(x));
    double phi1 = u - f->beta * q;  /* (1 - e^{-beta u}) / beta */
    double em = -f->beta * phi1;    /* e^{-beta u} - 1 */
    o->incr = pt->v * phi1 + f->alpha * (pt->cs * (f->beta * q - tms) - pt->sn * cm) +
              f->gamma * q;
    o->v = pt->v * (1.0 + em) + f->alpha * (pt->cs * (-cm - em) - pt->sn * su) +
           f->gamma * phi1;
    o->sn = pt->sn + (pt->cs * su - pt->sn * cm);
    o->cs = pt->cs - (pt->sn * su + pt->cs * cm);
    o->E = pt->E + pt->E * em;
}

/* The local data of one march point (see march). */
struct local {
    double dd_up, dd_lo; /* distances to the walls less the march margin */
    double v, A;         /* s' and s'' */
    double qb, qc;       /* s''' / 3 and s'''' / 12 */
    double S60;          /* bound on |s'''''| for all later times, / 60 */
    double M;            /* bound on |s''| for all later times */
};

/* Bounds Klo <= Q(u) <= Kup for all u in [0, h] (see march). */
static inline void k_bounds(const struct local *L, double h, double *Kup, double *Klo)
{
    double r = L->S60 * h * h * h;
    *Kup = dmin(L->A + sup_q(L->qb, L->qc, h) + r, L->M);
    *Klo = dmax(L->A - sup_q(-L->qb, -L->qc, h) - r, -L->M);
}

/* The certified step for the trial interval h: h itself if both comparison
 * distances stay positive on [0, h] (returns 1), else the first root of the
 * parabola of each failing wall (below h up to rounding; HUGE_VAL for a
 * clear wall), the step the smaller (returns 0). */
static inline int cert_step(const struct local *L, double h, double Kup, double Klo,
                            double *step, double *r_up, double *r_lo)
{
    int cu = clear_of(L->dd_up, L->v, Kup, h), cl = clear_of(L->dd_lo, -L->v, -Klo, h);
    if (cu && cl) {
        *step = h;
        return 1;
    }
    *r_up = cu ? HUGE_VAL : first_root(L->dd_up, L->v, Kup);
    *r_lo = cl ? HUGE_VAL : first_root(L->dd_lo, -L->v, -Klo);
    *step = dmin(h, dmin(*r_up, *r_lo));
    return 0;
}


/* Newton's method with its second-order correction on the exact flight
 * (near_eval) for the zero of the distance d - sg incr(u) to a wall
 * (sg = +1 for s = 0, -1 for s = -1), from u: the update is dl (1 - a dl /
 * (2 V)), dl = D/V, with D the distance left at u and V, a the approach
 * speed and acceleration there; its error is about C |dl|^3 (C = J/(6
 * vmin) + (M/vmin)^2/2 with vmin a lower bound of the approach speed).  It
 * stops once that is below POLISH_TOL of the flight time t + u, or, once
 * |dl| <= POLY_DL, finishes without another evaluation: the distance left
 * at u + x is D - x (V + x (a/2 + x (j/6 + x c4/24))) (j, c4: the third
 * and fourth derivatives towards the wall, exact at u) up to C5 |x|^5 in
 * time (C5 = S / (120 vmin), S the bound on |s^(5)|; required below
 * POLISH_TOL for |x| <= 2 |dl|), and Newton's method on that quartic
 * converges from the second-order update (error after a correction dx
 * about K2 dx^2, K2 = M / (2 vmin)).  The speed, sin, cos and e^{-beta t}
 * at the zero follow from their Taylor polynomials at u to third order in
 * the last offset x (error below (|alpha| + |c|) x^4 / 24 < 1e-17).
 * Returns 1 with *u_io, *np (the flight at the zero) if it converged to a
 * zero in [lo, hi] (within LOCAL_U of pt), else 0. */
static int polish(const struct flight *f, const struct flight_point *pt, double sg, double d,
                  double t, double C, double K2, double C5, double lo, double hi, int g2_series,
                  double *u_io, struct near_point *np)
{
    double u = *u_io;
    for (int i = 0; i < 4; i++) {
        near_eval(f, pt, u, g2_series, np);
        double bcE = f->beta * f->c * np->E;
        double acc = -f->alpha * np->sn - bcE;
        double V = sg * np->v, a = sg * acc, iV = 1.0 / V;
        double D = d - sg * np->incr;
        double dl = D * iV;
        double x = dl * (1.0 - 0.5 * a * dl * iV);
        double tol = POLISH_TOL * (t + fabs(u));
        int done = C * fabs(dl * dl * dl) <= tol;
        double jerk = -f->alpha * np->cs + f->beta * bcE;
        double snap = f->alpha * np->sn - f->beta * f->beta * bcE;
        if (!done && fabs(dl) <= POLY_DL && C5 * fabs(32.0 * dl * dl * dl * dl * dl) <= tol) {
            double j = sg * jerk, c4 = sg * snap;
            for (int k = 0; k < 3 && !done; k++) {
                double r = D - x * (V + x * (0.5 * a + x * (j * (1.0 / 6) + x * c4 * (1.0 / 24))));
                /* r / g'(x), g'(x) = V + e, by 1/V (1 - e/V): relative
                 * error (e/V)^2 <= (M |x| / vmin)^2, below 1e-7 here */
                double e = x * (a + x * (0.5 * j + x * c4 * (1.0 / 6)));
                double dx = r * iV * (1.0 - e * iV);
                x += dx;
                done = K2 * dx * dx <= tol;
            }
        }
        if (done) {
            u += x;
            if (!(u >= lo && u <= hi && fabs(u) <= LOCAL_U))
                return 0;
            double bx = f->beta * x, sn = np->sn, cs = np->cs;
            np->v += x * (acc + x * (0.5 * jerk + x * snap * (1.0 / 6)));
            np->sn = sn + x * (cs - x * (0.5 * sn + x * cs * (1.0 / 6)));
            np->cs = cs - x * (sn + x * (0.5 * cs - x * sn * (1.0 / 6)));
            np->E *= 1.0 - bx * (1.0 - 0.5 * bx * (1.0 - bx * (1.0 / 3)));
            *u_io = u;
            return 1;
        }
        u += x;
    }
    return 0;
}

/* The end game of a transversal approach to wall w (map.h): from the point
 * pt (time t) after a shortened step `step`, with J the bound on |s'''|.
 * Returns 1 with *u_out (offset of the impact) and *np, 0 if a condition
 * fails (the march then steps on). */
static int endgame(const struct flight *f, const struct flight_point *pt, const struct local *L,
                   int w, double d, double t, double step, double J, int g2_series,
                   double *u_out, struct near_point *np)
{
    double sg = w == 0 ? 1.0 : -1.0;
    double V = sg * L->v, a = sg * L->A;
    double he = step * (4.0 / 3) + 1e-300;
    double vmin = V + dmin(0.0, he * (a - 0.5 * J * he));
    double d_far = w == 0 ? L->dd_lo : L->dd_up;
    /* the far wall recedes at speed V: its distance is at least d_far +
     * V u - M u^2 / 2, concave in u, so above min(d_far, d_far + V he -
     * M he^2 / 2) on [0, he] */
    if (!(vmin > 0) || !(d_far + dmin(0.0, he * (V - 0.5 * L->M * he)) > 0))
        return 0;
    double ivm = 1.0 / vmin, rv = L->M * ivm, C = J * ivm * (1.0 / 6) + 0.5 * rv * rv;
    /* start from a second-order Newton step, from the certified step, on
     * the Taylor estimate of the distance d - V u - Q(u) u^2/2, Q = A + qb
     * u + qc u^2 (not a bound: only a better first guess than the step;
     * one division, where the quadratic's root needs a square root too) */
    double b = sg * L->qb, c = sg * L->qc;
    double g0 = d - step * (V + step * (0.5 * a + step * (b * 0.5 + step * c * 0.5)));
    double g1 = V + step * (a + step * (1.5 * b + step * 2.0 * c));
    double g2 = a + step * (3.0 * b + step * 6.0 * c);
    double ig1 = 1.0 / g1, x = g0 * ig1, u = step + x * (1.0 - 0.5 * g2 * x * ig1);
    if (!(u >= 0 && u <= he))
        u = step;
    if (!polish(f, pt, sg, d, t, C, 0.5 * rv, L->S60 * 0.5 * ivm, 0.0, he, g2_series, &u, np))
        return 0;
    *u_out = u;
    return 1;
}

/* Where the march ended: sin of the phase and e^{-beta t} at the impact
 * (for the Jacobian's by-products). */
struct march_end {
    double sn, E;
};

/* One point of the march of ln's flight: the flight evaluated at ln->t (its
 * state there inside the gap).  Either the impact is located (MAP_OK, with
 * ln->t_imp, ln->v_imp, ln->wall, ln->steps and the by-products ln->end_sn,
 * ln->end_E) or the work bound is hit (MAP_STALLED), or the certified step
 * is taken: ln->t is the next point to evaluate (MARCH_MORE). */
static inline INLINE_ALWAYS int march_point_inline(struct map_lane *ln, const struct flight_point *pt)
{
    const struct flight *f = &ln->f;
    struct near_point np;
    double t = ln->t, h = ln->h;
    const int k = ln->k;
    const double far0 = ln->far0, far1 = ln->far1, al = ln->al, b3 = ln->b3;
    const double b1a = ln->b1a, b2a = ln->b2a, b4a = ln->b4a;
    const int exp_series = ln->exp_series;
    /* distances to the walls; exact for the launch wall (far = 0) */
    double d_up = far0 - pt->ds, d_lo = far1 + pt->ds;
    double v = pt->v;
    int hit = -2; /* -2: none; else the wall hit */
    if (d_up <= MAP_WALL_TOL && v >= 0 && !(d_lo <= MAP_WALL_TOL && v <= 0))
        hit = 0;
    else if (d_lo <= MAP_WALL_TOL && v <= 0)
        hit = -1;
    if (hit != -2) {
        /* The crossing within MAP_WALL_TOL of here, polished on the
         * exact flight (d may be slightly negative: a rounded step
         * onto the wall); a slower arrival keeps this point. */
        double d = hit == 0 ? d_up : d_lo, speed = fabs(v), dt = 0;
        double sg = hit == 0 ? 1.0 : -1.0;
        int done = 0;
        np = (struct near_point){0, v, pt->sn, pt->cs, pt->E};
        if (speed > 1e-8) {
            double M = al + b1a * pt->E, J = al + b2a * pt->E;
            double vmin = speed - 2.0 * M * MAP_WALL_TOL / speed; /* on |u| <= 2 tol/speed */
            double S = al + b4a * pt->E;
            double rv = M / vmin, C = J / (6.0 * vmin) + 0.5 * rv * rv;
            double lim = 2.0 * MAP_WALL_TOL / speed;
            dt = d / speed;
            done = vmin > 0 &&
                   polish(f, pt, sg, d, t, C, 0.5 * rv, S / (120.0 * vmin), -lim, lim,
                          exp_series, &dt, &np) &&
                   sg * np.v >= 0;
        }
        if (!done && d > 0) {
            /* the parabola d - speed u - ap u^2/2 with the exact
             * acceleration ap towards the wall: if it turns before
             * reaching the wall (speed^2 < 2 |ap| d, a touch within the
             * tolerance) the contact is its apex, with speed 0; else
             * its root, with the speed it has there (never the
             * extrapolation d / speed, whose velocity may point away) */
            double ap = sg * pt->acc, disc = speed * speed + 2.0 * ap * d;
            if (disc <= 0) {
                dt = ap < 0 ? speed / -ap : 0;
                near_eval(f, pt, dt, exp_series, &np);
                np.v = 0;
            } else {
                double sq = sqrt(disc);
                dt = 2.0 * d / (speed + sq);
                near_eval(f, pt, dt, exp_series, &np);
                if (!(sg * np.v >= 0))
                    np.v = sg * sq;
            }
        } else if (!done) {
            dt = 0;
            np = (struct near_point){0, v, pt->sn, pt->cs, pt->E};
        }
        ln->t_imp = t + dt;
        ln->wall = hit;
        ln->steps = k;
        goto located;
    }
    /* Certified step (see map.h). */
    struct local L;
    L.dd_up = dmax(d_up - MARCH_MARGIN, 0.0);
    L.dd_lo = dmax(d_lo - MARCH_MARGIN, 0.0);
    L.v = v;
    L.A = pt->acc;
    L.qb = pt->jerk * (1.0 / 3);
    L.qc = (f->alpha * pt->sn - b3 * f->c * pt->E) * (1.0 / 12);
    L.S60 = (al + b4a * pt->E) * (1.0 / 60);
    L.M = al + b1a * pt->E;
    double Kup, Klo, step, r_up = HUGE_VAL, r_lo = HUGE_VAL;
    k_bounds(&L, h, &Kup, &Klo);
    int whole = cert_step(&L, h, Kup, Klo, &step, &r_up, &r_lo);
    if (whole) {
        h = dmin(2.0 * h, H_MAX);
    } else {
        int w_app = r_up <= r_lo ? 0 : -1;
        if (step <= ENDGAME_STEP) {
            double u;
            if (endgame(f, pt, &L, w_app, w_app == 0 ? d_up : d_lo, t, step, al + b2a * pt->E,
                        exp_series, &u, &np)) {
                ln->t_imp = t + u;
                ln->wall = w_app;
                ln->steps = k + 1;
                goto located;
            }
        }
        if (step < BRACKET_STEP) {
            /* Certified bracket: no crossing before `step`; if the
             * opposite bound (the latest possible arrival) also lands
             * within the interval and within BRACKET_TOL of the earliest
             * (both from the true distance, without the march margin),
             * a crossing lies in [early, late] (up to the rounding of d,
             * ~1e-15/|v| in time), none before `step`. */
            double early = w_app == 0 ? first_root(d_up, v, Kup) : first_root(d_lo, -v, -Klo);
            double late = w_app == 0 ? first_root(d_up, v, Klo) : first_root(d_lo, -v, -Kup);
            if (step < h && late <= h && late - early <= BRACKET_TOL) {
                double u = 0.5 * (early + late);
                near_eval(f, pt, u, exp_series, &np);
                ln->t_imp = t + u;
                ln->wall = w_app;
                ln->steps = k + 1;
                goto located;
            }
        }
        h = dmax(2.0 * step, 1e-300);
    }
    double tn = t + step;
    if (!(tn > t)) {
        /* a step below the resolution of t: nudge by one ulp so the
         * march cannot freeze; the work bound still applies. */
        tn = nextafter(t, HUGE_VAL);
    }
    t = tn;
    if (t > ln->t_max || !isfinite(t)) {
        ln->steps = k;
        ln->t = t;
        return MAP_STALLED;
    }
    ln->t = t;
    ln->h = h;
    if (++ln->k >= MAP_MAX_STEPS) {
        ln->steps = MAP_MAX_STEPS;
        return MAP_STALLED;
    }
    return MARCH_MORE;
located:
    /* an arrival never points away from its wall: a velocity of the wrong
     * sign can only be the rounding of a touch (speed ~0), reported as 0 */
    if (ln->wall == 0 ? np.v < 0 : np.v > 0)
        np.v = 0;
    ln->v_imp = np.v;
    ln->end_sn = np.sn;
    ln->end_E = np.E;
    return MAP_OK;
}

int map_lane_point(struct map_lane *L, const struct flight_point *pt)
{
    return march_point_inline(L, pt);
}

/* The lane of a march of flight *f from time t0. */
static inline void lane_init(struct map_lane *L, const struct flight *f, double t0, double t_max)
{
    L->f = *f;
    L->t = t0;
    L->h = H_FIRST;
    L->t_max = t_max;
    L->k = 0;
    L->far0 = -f->s0; /* launch distances to 0 and -1 */
    L->far1 = f->s0 + 1.0;
    /* derivative bounds (flight.h): |s^(k)| <= |alpha| + beta^(k-1) |c| E */
    L->al = fabs(f->alpha);
    L->b3 = f->beta * f->beta * f->beta;
    L->b1a = f->beta * fabs(f->c);
    L->b2a = f->beta * L->b1a;
    L->b4a = L->b3 * L->b1a;
    L->exp_series = f->beta * LOCAL_U <= LOCAL_X; /* g2 by its series */
}

/* The march of a flight from time t0 (the flight's state there must lie
 * inside the gap).  On MAP_OK: *t_imp, *v_imp, *wall of the first impact. */
static enum map_status march(const struct flight *f, double t0, double t_max,
                             double *t_imp, double *v_imp, int *wall, int *steps,
                             struct march_end *end)
{
    struct map_lane L;
    struct flight_point pt;
    lane_init(&L, f, t0, t_max);
    int r;
    for (;;) {
        flight_eval_inline(&L.f, L.t, &pt);
        if ((r = march_point_inline(&L, &pt)) != MARCH_MORE)
            break;
    }
    *steps = L.steps;
    if (r == MAP_OK) {
        *t_imp = L.t_imp;
        *v_imp = L.v_imp;
        *wall = L.wall;
        if (end) {
            end->sn = L.end_sn;
            end->E = L.end_E;
        }
    }
    return (enum map_status)r;
}

enum map_status map_find_impact(const struct model_params *p, double alpha_eff,
                                double phase, double s0, double v0,
                                double *t_impact, double *v_impact, int *wall,
                                int *steps)
{
    int dummy;
    if (!steps)
        steps = &dummy;
    *steps = 0;
    if (!isfinite(alpha_eff) || !isfinite(phase) || !isfinite(s0) || !isfinite(v0) ||
        s0 < -1 || s0 > 0 || model_params_check(p, 0) != 0)
        return MAP_BAD_INPUT;
    struct flight f;
    flight_init(&f, alpha_eff, p->beta, p->gamma, phase, s0, v0);
    return march(&f, 0.0, MAP_MAX_FLIGHT, t_impact, v_impact, wall, steps, 0);
}

/* Does the free acceleration a push a tooth at rest into wall w? */
static int pushes_into(int w, double a) { return w == 0 ? a > 0 : a < 0; }

/* A contact that would end less than this before a whole period after it
 * began is taken as ending at once: the phase lies on the release point up
 * to the rounding of a(tau) (see release_phase). */
#define RELEASE_SLACK 1e-9
/* The release phase is moved on by at most this many ulps until the
 * acceleration of a tooth at rest there, as the flight formulas compute
 * it, no longer points into the wall (see settle_release). */
#define RELEASE_NUDGES 64

/* Release from contact at wall w, from phase th (absolute, may exceed 2 pi):
 * the first th_rel >= th where a(tau) stops pushing into the wall.
 * a = gamma + alpha R cos(tau + phi), R = sqrt(1 + beta^2), phi = atan2(1, beta).
 * Returns 0, or -1 if the contact lasts forever. */
static int release_phase(double alpha, double beta, double gamma, int w, double th,
                         double *th_rel)
{
    double R = sqrt(1.0 + beta * beta);
    double aR = alpha * R;
    if (!(aR > 0))
        return pushes_into(w, gamma) ? -1 : (*th_rel = th, 0);
    double kappa = -gamma / aR;
    if (w == 0 ? kappa <= -1.0 : kappa >= 1.0)
        return -1; /* a never changes sign the right way */
    if (w == 0 ? kappa >= 1.0 : kappa <= -1.0) {
        *th_rel = th; /* never pushes in: released at once */
        return 0;
    }
    double psi = acos(kappa);
    double phi = atan2(1.0, beta);
    /* wall 0: cos(tau+phi) falls through kappa at tau + phi = psi;
     * wall -1: it rises through kappa at tau + phi = -psi. */
    double target = (w == 0 ? psi : -psi) - phi;
    double ahead = model_reduce_phase(target - th, 0);
    if (ahead > MODEL_TWO_PI - RELEASE_SLACK)
        ahead = 0; /* th is the release point, up to rounding */
    *th_rel = th + ahead;
    return 0;
}

/* The acceleration s''(0) of a tooth at rest at the launch of flight f
 * (v0 = 0): the free acceleration, written as the flight formulas write it. */
static double rest_accel(const struct flight *f)
{
    return -f->alpha * f->sin0 - f->beta * f->c;
}

/* The computed release phase is exact only to a few ulps of tau, and a(tau)
 * is off zero by about its slope times that: on the early side the tooth
 * would still be pressed in at its launch.  The release is moved on ulp by
 * ulp (at most RELEASE_NUDGES, ~1e-13 in tau) until the launch acceleration
 * no longer points into the wall; *f is the flight from rest there. */
static double settle_release(const struct model_params *p, double alpha, int w, double th,
                             struct flight *f)
{
    for (int i = 0;; i++) {
        flight_init(f, alpha, p->beta, p->gamma, th, w, 0.0);
        if (!pushes_into(w, rest_accel(f)) || i == RELEASE_NUDGES)
            return th;
        th = nextafter(th, HUGE_VAL);
    }
}

/* Rounding level of the free acceleration, in ulps of its largest terms
 * |alpha| (1 + beta) + |gamma|: below it, its sign at a release is noise. */
#define REST_ACC_ULPS 16.0

/* A flight that starts from rest at wall w (a release, or a touch that
 * leaves at once).  The first step is certified by the fourth-order bound
 *   s(u) = A u^2/2 + B u^3/6 + R4,  |R4| <= J4 u^4/24:
 * if A points away from the wall by more than its rounding level, the
 * second-order term leads (u = 2|A|/J3); at a release A is 0 up to rounding
 * and the cubic term, pointing away, leads (u = |B|/J4 keeps B u^3/6 above
 * the remainder).  Either way the march starts strictly after the launch,
 * inside the gap, so it cannot report the launch point itself as an impact
 * (a zero-length flight).  A tangential release (B ~ 0 too, measure zero)
 * starts from DEPART_MIN. */
static double depart_time(const struct flight *f, int w)
{
    double sg = w == 0 ? 1.0 : -1.0; /* into the wall */
    double B = -f->alpha * f->cos0 + f->beta * f->beta * f->c; /* third derivative at 0 */
    double A = rest_accel(f);
    double atol = REST_ACC_ULPS * 2.220446049250313e-16 *
                  (fabs(f->alpha) * (1.0 + f->beta) + fabs(f->gamma));
    double u;
    if (sg * A < -atol)
        u = 2.0 * fabs(A) / flight_bound_jerk(f, 1.0);
    else if (sg * B < 0)
        u = fabs(B) / flight_bound_snap(f, 1.0);
    else
        u = DEPART_MIN;
    double M = flight_bound_acc(f, 1.0);
    u = dmin(u, dmin(0.5, 1.0 / sqrt(M))); /* far wall: M u^2/2 < 1/2 */
    if (!(u >= DEPART_MIN))
        u = DEPART_MIN;
    return u;
}

static enum map_status finish(double from_phase, long long from_periods, double launch_abs,
                              double t_imp, double v_imp, int w, struct map_state *next,
                              struct map_step_info *info)
{
    long long k;
    double raw = launch_abs + t_imp;
    double ph = model_reduce_phase(raw, &k);
    next->phase = ph;
    next->periods = from_periods + k;
    next->s = w;
    next->v = v_imp;
    info->delta = raw - from_phase;
    return info->status;
}

/* *info = {0} field by field: compilers write the compound literal with a
 * string instruction (rep stos), whose start-up costs more than the stores. */
static inline void info_clear(struct map_step_info *info)
{
    info->delta = info->stick_time = info->launch_phase = info->launch_v = info->launch_s = 0;
    info->steps = 0;
    info->status = MAP_OK;
    info->trig_valid = 0;
    info->sin_launch = info->cos_launch = info->sin_arrival = info->E_arrival = 0;
}

/* The part of map_step before the march: the reset, the chatter decision,
 * sticking and the release.  Returns MARCH_MORE with *L ready to march
 * (from L->t), or the step's final status with *next and *info written. */
static inline INLINE_ALWAYS int step_begin(const struct model_params *p, double alpha_eff,
                                           const struct map_state *pre, struct map_state *next,
                                           struct map_step_info *info, struct map_lane *L)
{
    info_clear(info);
    info->status = MAP_BAD_INPUT;
    if (!isfinite(alpha_eff) || !isfinite(pre->phase) || !isfinite(pre->v) ||
        model_params_check(p, 0) != 0)
        return MAP_BAD_INPUT;
    const double beta = p->beta, gamma = p->gamma, r = p->r;
    int w = pre->s > -0.5 ? 0 : -1;
    double vin = fabs(pre->v);
    /* chatter candidates: a slow arrival, or one whose next bounce would
     * stay within a few wall tolerances of the wall.  |a| is at most
     * a_max = alpha sqrt(1 + beta^2) + |gamma|, so a fast arrival needs no
     * a; the test is first made with the larger alpha (1 + beta) in place
     * of alpha sqrt(1 + beta^2), which needs no square root, and repeated
     * exactly for the few arrivals it lets through. */
    double r2v2 = r * r * vin * vin, aR = 0;
    int slow = pre->v == 0 || vin < MAP_CHATTER_V ||
               r2v2 < 2.0 * MAP_CHATTER_HEIGHT * (fabs(alpha_eff) * (1.0 + beta) + fabs(gamma));
    if (slow) {
        aR = fabs(alpha_eff) * sqrt(1.0 + beta * beta);
        slow = pre->v == 0 || vin < MAP_CHATTER_V ||
               r2v2 < 2.0 * MAP_CHATTER_HEIGHT * (aR + fabs(gamma));
    }
    int chatter = 0, forever = 0;
    double th_rel = 0, t_acc = 0;
    if (slow) {
        double a = model_free_accel(alpha_eff, beta, gamma, pre->phase);
        if (pushes_into(w, a)) {
            /* the accumulation decision (map.h): the bounces sum to t_acc;
             * they are accumulated when a changes by less than half over
             * twice that time, so they converge before the tooth can
             * leave; else they are flown one by one */
            forever = release_phase(alpha_eff, beta, gamma, w, pre->phase, &th_rel) != 0;
            t_acc = 2.0 * r * vin / (fabs(a) * (1.0 - r));
            chatter = pre->v == 0 || MAP_CHATTER_SAFETY * aR * t_acc < fabs(a);
        }
    }
    struct flight f;
    L->from_phase = pre->phase;
    L->from_periods = pre->periods;
    if (chatter || pre->v == 0) {
        if (chatter) {
            if (forever) {
                next->phase = pre->phase;
                next->periods = pre->periods;
                next->s = w;
                next->v = 0;
                info->status = MAP_STUCK_FOREVER;
                info->delta = HUGE_VAL;
                return MAP_STUCK_FOREVER;
            }
            /* in contact from the accumulation point to the release */
            double th_stick = pre->phase + t_acc;
            th_rel = settle_release(p, alpha_eff, w, th_rel, &f);
            if (th_rel < th_stick)
                th_stick = th_rel; /* at rest (t_acc = 0), up to rounding */
            info->stick_time = th_rel - th_stick;
            info->status = MAP_STUCK;
        } else {
            /* at rest but not pressed in (a touch): leaves at once */
            th_rel = pre->phase;
            flight_init(&f, alpha_eff, beta, gamma, th_rel, w, 0.0);
            info->status = MAP_OK;
        }
        info->launch_phase = th_rel;
        info->launch_v = 0;
        info->launch_s = w;
        lane_init(L, &f, depart_time(&f, w), MAP_MAX_FLIGHT);
        L->launch_abs = th_rel;
        L->normal = 0;
        return MARCH_MORE;
    }
    double vout = -r * pre->v;
    flight_init(&f, alpha_eff, beta, gamma, pre->phase, w, vout);
    info->launch_phase = pre->phase;
    info->launch_v = vout;
    info->launch_s = w;
    info->status = MAP_OK;
    lane_init(L, &f, 0.0, MAP_MAX_FLIGHT);
    L->launch_abs = pre->phase;
    L->normal = 1;
    return MARCH_MORE;
}

/* The part of map_step after the march of L ended with status st. */
static inline enum map_status step_end(const struct map_lane *L, int st, struct map_state *next,
                                       struct map_step_info *info)
{
    info->steps = L->steps;
    if (st != MAP_OK) {
        info->status = (enum map_status)st;
        return (enum map_status)st;
    }
    if (L->normal) {
        info->trig_valid = 1;
        info->sin_launch = L->f.sin0;
        info->cos_launch = L->f.cos0;
        info->sin_arrival = L->end_sn;
        info->E_arrival = L->end_E;
    }
    return finish(L->from_phase, L->from_periods, L->launch_abs, L->t_imp, L->v_imp, L->wall,
                  next, info);
}

int map_step_begin(const struct model_params *p, double alpha_eff, const struct map_state *pre,
                   struct map_state *next, struct map_step_info *info, struct map_lane *L)
{
    return step_begin(p, alpha_eff, pre, next, info, L);
}

enum map_status map_step_end(const struct map_lane *L, int st, struct map_state *next,
                             struct map_step_info *info)
{
    return step_end(L, st, next, info);
}

enum map_status map_step(const struct model_params *p, double alpha_eff,
                         const struct map_state *pre, struct map_state *next,
                         struct map_step_info *info)
{
    struct map_step_info dummy;
    if (!info)
        info = &dummy;
    struct map_lane L;
    int r = step_begin(p, alpha_eff, pre, next, info, &L);
    if (r != MARCH_MORE)
        return (enum map_status)r;
    struct flight_point pt;
    for (;;) {
        flight_eval_inline(&L.f, L.t, &pt);
        if ((r = march_point_inline(&L, &pt)) != MARCH_MORE)
            break;
    }
    return step_end(&L, r, next, info);
}


enum map_status map_first_impact(const struct model_params *p, double alpha_eff,
                                 const struct map_state *ic, struct map_state *next,
                                 struct map_step_info *info)
{
    struct map_step_info dummy;
    if (!info)
        info = &dummy;
    *info = (struct map_step_info){0};
    info->status = MAP_BAD_INPUT;
    if (!isfinite(alpha_eff) || !isfinite(ic->phase) || !isfinite(ic->v) ||
        !isfinite(ic->s) || ic->s < -1 || ic->s > 0 || model_params_check(p, 0) != 0)
        return MAP_BAD_INPUT;
    double ph = model_reduce_phase(ic->phase, 0);
    struct map_state from = {.phase = ph, .periods = ic->periods, .s = ic->s, .v = ic->v};
    info->launch_phase = ph;
    info->launch_v = ic->v;
    info->launch_s = ic->s;
    if ((ic->s == 0 && ic->v >= 0) || (ic->s == -1 && ic->v <= 0)) {
        *next = from;
        info->status = MAP_OK;
        return MAP_OK; /* on a wall, moving into it: an impact now */
    }
    struct flight f;
    double t_imp, v_imp;
    int wall, steps;
    flight_init(&f, alpha_eff, p->beta, p->gamma, ph, ic->s, ic->v);
    enum map_status st = march(&f, 0.0, MAP_MAX_FLIGHT, &t_imp, &v_imp, &wall, &steps, 0);
    info->steps = steps;
    info->status = st;
    if (st != MAP_OK)
        return st;
    return finish(from.phase, from.periods, ph, t_imp, v_imp, wall, next, info);
}

int map_jacobian(const struct model_params *p, double alpha_eff,
                 const struct map_state *pre, const struct map_state *next,
                 const struct map_step_info *info, double J[2][2])
{
    if (info->status != MAP_OK || pre->v == 0 || info->launch_phase != pre->phase) {
        J[0][0] = J[0][1] = J[1][0] = J[1][1] = 0;
        return -1;
    }
    const double al = alpha_eff, be = p->beta, r = p->r;
    const double gob = p->gamma / be;
    double D = info->delta;
    double E, phi1, s0, c0, s1;
    if (info->trig_valid) {
        E = info->E_arrival;
        phi1 = (1.0 - E) / be; /* Delta is not short here: no cancellation */
        s0 = info->sin_launch;
        c0 = info->cos_launch;
        s1 = info->sin_arrival;
        if (be * D < 1e-3) {
            double em = expm1(-be * D);
            phi1 = -em / be;
        }
    } else {
        double em = expm1(-be * D);
        E = 1.0 + em;
        phi1 = -em / be;
        s0 = sin(pre->phase);
        c0 = cos(pre->phase);
        s1 = sin(next->phase);
    }
    double w = r * pre->v + al * c0 + gob;
    double v1 = next->v;
    /* implicit function theorem on G(tau'; v, tau) = s(tau') - wall = 0 */
    double G_tau = -al * c0 - gob + E * w + al * phi1 * s0;
    double dT_dv = r * phi1 / v1;
    double dT_dt = -G_tau / v1;
    /* v' = H(tau'; v, tau) = alpha cos tau' + gamma/beta - E w */
    double H_T = -al * s1 + be * E * w; /* s'' at arrival */
    double H_v = -E * r;
    double H_t = -be * E * w + al * E * s0;
    J[0][0] = H_T * dT_dv + H_v;
    J[0][1] = H_T * dT_dt + H_t;
    J[1][0] = dT_dv;
    J[1][1] = dT_dt;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            if (!isfinite(J[i][j]))
                return -1;
    return 0;
}
