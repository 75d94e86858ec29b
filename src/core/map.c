/* map.c: next-impact finder, chatter, sticking and the Jacobian of the
 * impact map.  The method and its no-miss argument are in include/map.h. */
#include "map.h"

#include <math.h>

#include "flight.h"

/* fmin/fmax are library calls at -O2 (NaN rules); these are not, and
 * nothing here is NaN once the inputs are checked. */
static inline double dmin(double a, double b) { return a < b ? a : b; }
static inline double dmax(double a, double b) { return a > b ? a : b; }

/* The march stops this far short of a wall, above the rounding error of the
 * distance (terms of size <= ~10, 2.2e-16 each), so that a rounded step can
 * never carry the computed path across a wall unseen. */
#define MARCH_MARGIN 8e-15
/* First trial interval of a flight, and the largest one.  Any value is
 * safe; these only set the speed (the trial doubles after a clean step). */
#define H_FIRST 0.5
#define H_MAX 4.0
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
static double first_root(double d, double w, double K)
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
static int clear_of(double d, double w, double K, double h)
{
    if (!(d - h * (w + 0.5 * K * h) > 0))
        return 0;
    if (K < 0 && w > 0 && w < -K * h)
        return 2.0 * d * -K > w * w;
    return 1;
}

/* The march of a flight from time t0 (the flight's state there must lie
 * inside the gap).  On MAP_OK: *t_imp, *v_imp, *wall of the first impact. */
/* Where the march ended: the last evaluated point and the offset from it
 * to the located impact (for the Jacobian's by-products). */
struct march_end {
    struct flight_point pt;
    double u;
};

static enum map_status march(const struct flight *f, double t0, double t_max,
                             double *t_imp, double *v_imp, int *wall, int *steps,
                             struct march_end *end)
{
    struct flight_point pt;
    double t = t0, h = H_FIRST;
    const double far0 = -f->s0, far1 = f->s0 + 1.0; /* launch distances to 0 and -1 */
    flight_eval(f, t, &pt);
    for (int k = 0; k < MAP_MAX_STEPS; k++) {
        /* distances to the walls; exact for the launch wall (far = 0) */
        double d_up = far0 - pt.ds, d_lo = far1 + pt.ds;
        double v = pt.v;
        int hit = -2; /* -2: none; else the wall hit */
        if (d_up <= MAP_WALL_TOL && v >= 0 && !(d_lo <= MAP_WALL_TOL && v <= 0))
            hit = 0;
        else if (d_lo <= MAP_WALL_TOL && v <= 0)
            hit = -1;
        if (hit != -2) {
            /* One Newton correction of the time (d/v, second order small). */
            double d = hit == 0 ? d_up : d_lo;
            double speed = fabs(v), dt = 0;
            if (speed > 1e-8 && d > 0) {
                dt = d / speed;
                t += dt;
                v += pt.acc * dt;
            }
            if (end) {
                end->pt = pt;
                end->u = dt;
            }
            *t_imp = t;
            *v_imp = v;
            *wall = hit;
            *steps = k;
            return MAP_OK;
        }
        /* Certified step (see map.h): over [t, t+h]
         *   s'' <= Kup = A + max(0,B) h/3 + S h^2/12   (and <= M)
         *   s'' >= Klo = A + min(0,B) h/3 - S h^2/12   (and >= -M)
         * in the sense of the comparison parabola, because
         * s(t+u) = s + v u + u^2/2 (A + B u/3 + R u^2/12) with |R| <= S
         * (B = s''' exact at t, S >= |s''''|).  An interval is accepted
         * whole when both comparison distances stay positive on it (a
         * test without square roots); otherwise the step is the first
         * root of the offending parabola, which is below h. */
        double M = flight_bound_acc(f, pt.E);
        double S = flight_bound_snap(f, pt.E);
        double Bp = dmax(pt.jerk, 0.0), Bm = dmin(pt.jerk, 0.0);
        double dd_up = dmax(d_up - MARCH_MARGIN, 0.0), dd_lo = dmax(d_lo - MARCH_MARGIN, 0.0);
        /* guess: not much past the linear arrival time at an approached wall */
        if (v > 0)
            h = dmin(h, 1.25 * dd_up / v + 1e-300);
        else if (v < 0)
            h = dmin(h, 1.25 * dd_lo / -v + 1e-300);
        double q = S * h * h / 12.0;
        double Kup = dmin(pt.acc + Bp * h / 3.0 + q, M);
        double Klo = dmax(pt.acc + Bm * h / 3.0 - q, -M);
        double step;
        if (clear_of(dd_up, v, Kup, h) && clear_of(dd_lo, -v, -Klo, h)) {
            step = h;
            h = dmin(2.0 * h, H_MAX);
        } else {
            double r_up = first_root(dd_up, v, Kup), r_lo = first_root(dd_lo, -v, -Klo);
            step = dmin(h, dmin(r_up, r_lo));
            /* Certified bracket: no crossing before `step`; if the opposite
             * bound (the latest possible arrival) also lands within the
             * interval and within BRACKET_TOL of the earliest (both from the
             * true distance, without the march margin), the impact is
             * located without another evaluation: a crossing lies in
             * [early, late] (up to the rounding of d, ~1e-15/|v| in time),
             * none before `step`. */
            int w_app = r_up <= r_lo ? 0 : -1;
            double early = w_app == 0 ? first_root(d_up, v, Kup) : first_root(d_lo, -v, -Klo);
            double late = w_app == 0 ? first_root(d_up, v, Klo) : first_root(d_lo, -v, -Kup);
            if (step < h && late <= h && late - early <= BRACKET_TOL) {
                double u = 0.5 * (early + late);
                *t_imp = t + u;
                *v_imp = v + u * (pt.acc + 0.5 * u * pt.jerk);
                *wall = w_app;
                if (end) {
                    end->pt = pt;
                    end->u = u;
                }
                *steps = k + 1;
                return MAP_OK;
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
        if (t > t_max || !isfinite(t)) {
            *steps = k;
            return MAP_STALLED;
        }
        flight_eval(f, t, &pt);
    }
    *steps = MAP_MAX_STEPS;
    return MAP_STALLED;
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
    *th_rel = th + ahead;
    return 0;
}

/* A flight that starts from rest at wall w at the phase th (a release):
 * the first step is certified by the fourth-order bound
 *   s(u) = A u^2/2 + B u^3/6 + R4,  |R4| <= J4 u^4/24,
 * whose cubic term points away from the wall; any u <= |B|/J4 keeps the
 * tooth off that wall (up to the rounding level of A, which is ~0 there). */
static enum map_status fly_from_rest(const struct flight *f, int w, double t_max,
                                     double *t_imp, double *v_imp, int *wall,
                                     int *steps)
{
    double B = -f->alpha * f->cos0 + f->beta * f->beta * f->c; /* s''' at 0 */
    double A = -f->alpha * f->sin0 - f->beta * f->c;            /* s'' at 0 */
    int away = w == 0 ? (A < 0 || (A <= 1e-15 && B < 0)) : (A > 0 || (A >= -1e-15 && B > 0));
    if (!away)
        return march(f, 0.0, t_max, t_imp, v_imp, wall, steps, 0);
    double u;
    if (fabs(A) > 1e-15) {
        /* accelerating away already: the second-order term leads */
        u = 2.0 * fabs(A) / flight_bound_jerk(f, 1.0);
    } else {
        u = fabs(B) / flight_bound_snap(f, 1.0);
    }
    double M = flight_bound_acc(f, 1.0);
    u = dmin(u, dmin(0.5, 1.0 / sqrt(M))); /* far wall: M u^2/2 < 1/2 */
    if (u < DEPART_MIN)
        u = DEPART_MIN;
    return march(f, u, t_max, t_imp, v_imp, wall, steps, 0);
}

static enum map_status finish(const struct map_state *from, double launch_abs,
                              double t_imp, double v_imp, int w, struct map_state *next,
                              struct map_step_info *info)
{
    long long k;
    double raw = launch_abs + t_imp;
    double ph = model_reduce_phase(raw, &k);
    next->phase = ph;
    next->periods = from->periods + k;
    next->s = w;
    next->v = v_imp;
    info->delta = raw - from->phase;
    return info->status;
}

enum map_status map_step(const struct model_params *p, double alpha_eff,
                         const struct map_state *pre, struct map_state *next,
                         struct map_step_info *info)
{
    struct map_step_info dummy;
    if (!info)
        info = &dummy;
    *info = (struct map_step_info){0};
    info->status = MAP_BAD_INPUT;
    if (!isfinite(alpha_eff) || !isfinite(pre->phase) || !isfinite(pre->v) ||
        model_params_check(p, 0) != 0)
        return MAP_BAD_INPUT;
    const double beta = p->beta, gamma = p->gamma, r = p->r;
    int w = pre->s > -0.5 ? 0 : -1;
    double vin = fabs(pre->v);
    /* chatter: slow arrival while pushed in; also when the next bounce
     * would stay within a few wall tolerances of the wall.  |a| is at most
     * alpha sqrt(1 + beta^2) + |gamma|, so a fast arrival needs no a. */
    double a_max = fabs(alpha_eff) * sqrt(1.0 + beta * beta) + fabs(gamma);
    int slow = vin < MAP_CHATTER_V || r * r * vin * vin < 2.0 * MAP_CHATTER_HEIGHT * a_max;
    double a = slow ? model_free_accel(alpha_eff, beta, gamma, pre->phase) : 0.0;
    int chatter = slow && pushes_into(w, a) &&
                  (vin < MAP_CHATTER_V || r * r * vin * vin < 2.0 * MAP_CHATTER_HEIGHT * fabs(a));
    struct flight f;
    double t_imp = 0, v_imp = 0;
    int wall = 0, steps = 0;
    enum map_status st;
    if (chatter || pre->v == 0) {
        double th_stick = pre->phase;
        if (chatter)
            th_stick += 2.0 * r * vin / (fabs(a) * (1.0 - r));
        double th_rel;
        if (pushes_into(w, a)) {
            /* first sign change after the impact; the contact starts at the
             * accumulation point unless a turns before it */
            if (release_phase(alpha_eff, beta, gamma, w, pre->phase, &th_rel) != 0) {
                next->phase = pre->phase;
                next->periods = pre->periods;
                next->s = w;
                next->v = 0;
                info->status = MAP_STUCK_FOREVER;
                info->delta = HUGE_VAL;
                return MAP_STUCK_FOREVER;
            }
            if (th_rel < th_stick)
                th_stick = th_rel;
            info->stick_time = th_rel - th_stick;
            info->status = MAP_STUCK;
        } else {
            th_rel = pre->phase; /* at rest but pulled away: leaves at once */
            info->status = MAP_OK;
        }
        flight_init(&f, alpha_eff, beta, gamma, th_rel, w, 0.0);
        info->launch_phase = th_rel;
        info->launch_v = 0;
        info->launch_s = w;
        st = fly_from_rest(&f, w, MAP_MAX_FLIGHT, &t_imp, &v_imp, &wall, &steps);
        info->steps = steps;
        if (st != MAP_OK) {
            info->status = st;
            return st;
        }
        return finish(pre, th_rel, t_imp, v_imp, wall, next, info);
    }
    double vout = -r * pre->v;
    flight_init(&f, alpha_eff, beta, gamma, pre->phase, w, vout);
    info->launch_phase = pre->phase;
    info->launch_v = vout;
    info->launch_s = w;
    info->status = MAP_OK;
    struct march_end end;
    st = march(&f, 0.0, MAP_MAX_FLIGHT, &t_imp, &v_imp, &wall, &steps, &end);
    info->steps = steps;
    if (st != MAP_OK) {
        info->status = st;
        return st;
    }
    /* sin and e^{-beta t} at the impact from the last evaluated point, by
     * Taylor over the tiny offset u (|u| <~ 1e-7: error ~u^3) */
    double u = end.u;
    info->trig_valid = 1;
    info->sin_launch = f.sin0;
    info->cos_launch = f.cos0;
    info->sin_arrival = end.pt.sn + u * (end.pt.cs - 0.5 * u * end.pt.sn);
    info->E_arrival = end.pt.E * (1.0 - p->beta * u * (1.0 - 0.5 * p->beta * u));
    return finish(pre, pre->phase, t_imp, v_imp, wall, next, info);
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
    return finish(&from, ph, t_imp, v_imp, wall, next, info);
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
