/* map: the impact map of the gear-rattling model, with its next-impact
 * finder, chatter detection and sticking (shared/MODEL.md).
 *
 * STATES.  A map state is the tooth just BEFORE an impact: phase tau mod 2pi,
 * whole periods elapsed, wall s (exactly 0 or -1) and the arrival velocity v
 * (v > 0 at s = 0, v < 0 at s = -1; 0 after a touch, see below).  map_step applies Newton's reset
 * v -> -r v and flies to the next impact.  map_first_impact starts from an
 * arbitrary initial condition (s0, v0, tau0) inside the gap instead.
 *
 * THE FINDER AND ITS NO-MISS GUARANTEE.  The flight is marched in steps that
 * are certified never to reach a wall.  At a point t of the flight the
 * derivatives s', s'', s''', s'''' = v, A, B, C are exact (flight.h), and
 * |s'''''| <= S = |alpha| + beta^4 |c| e^{-beta t} and |s''| <= M = |alpha|
 * + beta |c| e^{-beta t} for all later times (flight.h), so by Taylor's
 * theorem with remainder, for u in a trial interval [0, h]
 *     s(t+u) = s(t) + v u + Q(u) u^2/2,
 *     Q(u) = A + B u/3 + C u^2/12 + R u^3/60,  |R| <= S,  and |Q| <= M;
 * hence Klo <= Q(u) <= Kup on [0, h] with
 *     Kup = min(M, A + sup q + S h^3/60),  Klo = max(-M, A + inf q - S h^3/60),
 * q(u) = B u/3 + C u^2/12 and sup/inf its exact extremes on [0, h] (the
 * ends, or the vertex when it lies inside).  With K = Kup for the wall s = 0
 * (-Klo for s = -1) and d the distance to the wall less a rounding margin,
 * the comparison parabola d - v u - K u^2/2 bounds the true distance from
 * below on the whole interval, so no crossing can occur before its first
 * root u*: the step taken is min(h, u*) for both walls.  Since every step
 * ends strictly inside the gap, the first crossing is never jumped over:
 * not a grazing one, not one of two close crossings, not one right after a
 * start on the wall.  The march ends at an impact when a wall is within
 * MAP_WALL_TOL and the velocity points into it (located by one Newton
 * correction), or when the two comparison parabolas (from Kup and Klo)
 * bracket the crossing within 2e-15, or by the end game below.  An
 * interval on which the bounds show no root is certified whole, so free
 * stretches of flight are crossed in one step (the trial h doubles after
 * each); as the remainder term is of fifth order, approaching steps
 * converge fast.
 *   End game (transversal approach).  When a shortened step u* <= 3/8
 * ends short of a wall w approached at speed V > 0 with exact acceleration
 * a towards it, the approach speed on [0, he], he = (4/3) u*, is at least
 * vmin = V + min(0, he (a - J he/2)) (J = |alpha| + beta^2 |c| e^{-beta t}
 * bounds |s'''| for all later times); if vmin > 0 the distance to w
 * decreases strictly on [0, he], so it has at most one zero there, and the
 * far wall, which recedes at speed V, is certified clear on [0, he] if its
 * distance d_far satisfies d_far + min(0, V he - M he^2/2) > 0 (its
 * distance is at least d_far + V u - M u^2/2, concave in u).  Then that
 * zero, if it lies in [0, he], is the first crossing; it is located by
 * Newton's method (with its second-order correction) on the exact flight,
 * evaluated from the point t by the addition formulas with sin, cos, exp
 * of the offset from their series (truncation below 1e-22 relative), and
 * accepted once the error bound of the last update (below C dl^3, C =
 * J/(6 vmin) + (M/vmin)^2/2, dl = D/V the Newton correction) is below
 * 1e-17 of the flight time and the zero lies in [0, he].  A correction
 * |dl| <= 1e-4 is finished without another evaluation: by Newton's method
 * on the Taylor quartic of the distance at the last point (its derivatives
 * there are exact; the remainder, below S |2 dl|^5 / 120 with S the bound
 * on |s'''''|, must be below the same 1e-17 in time), with the speed at
 * the zero from its Taylor polynomial to third order.  Otherwise the march
 * steps on.  Grazing approaches (vmin <= 0) are thus always left to the
 * certified steps.
 *
 * CHATTER AND STICKING (the sticking rule, the release, the chatter
 * decision, and their accuracy).
 *   Candidates.  An impact arriving with |v| < MAP_CHATTER_V, or whose
 * next bounce would rise less than MAP_CHATTER_HEIGHT off the wall
 * (r^2 v^2 / 2|a| < MAP_CHATTER_HEIGHT, too close to the wall tolerance to
 * resolve), while the free acceleration a(tau) pushes into the wall, may
 * start an accumulating sequence: bounces of speeds r|v|, r^2|v|, ... whose
 * flights (2 r^k |v| / |a| each, for a constant a) sum to
 * t_acc = 2 r |v| / (|a| (1 - r)).
 *   The chatter decision.  The sequence is accumulated only if it
 * converges before the tooth can leave: a must change by less than half
 * over twice t_acc, MAP_CHATTER_SAFETY alpha R t_acc < |a| (|a'| <=
 * alpha R, R = sqrt(1 + beta^2)); then a keeps pushing in, with at least
 * half its strength, until well after the accumulation point, and the
 * release below is the first sign change after the impact.  Otherwise
 * (a slow arrival just before a turns) the bounce is flown like any other
 * flight, by the finder, and the decision is taken again at its end.  A
 * speed threshold alone is never enough.
 *   The sticking rule.  An accumulated sequence puts the tooth in contact
 * (s = wall, v = 0) from tau + t_acc until a(tau) stops pushing into the
 * wall: at s = 0 while a > 0, at s = -1 while a < 0 (MODEL.md); a state at
 * rest on a wall (v = 0) pressed in is in contact at once.  The step
 * reports it (MAP_STUCK) with the contact time; the accumulation point
 * itself is an estimate (first order in |a'| t_acc / |a|, <= 1/2 by the
 * decision) and affects only stick_time, never the state after the
 * release.  If a(tau) never changes sign (gamma > alpha sqrt(1 + beta^2))
 * the tooth stays forever (MAP_STUCK_FOREVER).
 *   The release.  a = gamma + alpha R cos(tau + phi), phi = atan2(1, beta),
 * so the release phase is solved in closed form (acos); it is exact to a
 * few ulps of tau, where a is its slope times that off zero.  It is then
 * moved on ulp by ulp (at most 64) to the first phase at which the
 * acceleration of a tooth at rest, as the flight formulas compute it, no
 * longer points into the wall: the release is at most ~1e-13 late, never
 * early.  The flight from rest starts with a step certified by the
 * fourth-order bound (a(tau) is 0 there up to rounding, and the cubic term
 * points away), so it can never end on the release point itself: every
 * release is followed by a real flight.  A step through a sticking phase
 * forgets its arrival state: its Jacobian is 0 (map_jacobian).
 *   Touches.  A wall within MAP_WALL_TOL reached by a path that turns
 * before it (v^2 < 2 |a| d, a grazing within the tolerance) is a contact at
 * the apex with v = 0 (then the tooth, pulled away, leaves at once); the
 * contact time is never extrapolated as d / v.  So every arrival velocity
 * points into its wall or is 0: v >= 0 at s = 0, v <= 0 at s = -1.
 *
 * WORK BOUND.  A flight takes at most MAP_MAX_STEPS steps and at most
 * MAP_MAX_FLIGHT time units; past either the step fails with MAP_STALLED, so
 * no input can hang a caller.
 *
 * Thread safety: all functions are pure functions of their arguments.
 */
#ifndef RATTLE_MAP_H
#define RATTLE_MAP_H

#include "model.h"

#define MAP_WALL_TOL  1e-13   /* an impact: a wall within this distance */
#define MAP_CHATTER_V 1e-6    /* chatter candidates: arrivals slower than this, */
#define MAP_CHATTER_HEIGHT (100 * MAP_WALL_TOL) /* ... or bouncing lower than this */
#define MAP_CHATTER_SAFETY 4.0 /* accumulated if this * alpha R t_acc < |a| (see above) */
#define MAP_MAX_STEPS 20000   /* hard bound on finder steps per flight */
#define MAP_MAX_FLIGHT 1.0e4  /* hard bound on one flight's duration */

enum map_status {
    MAP_OK = 0,          /* an ordinary impact */
    MAP_STUCK = 1,       /* the step went through a sticking phase, then flew to an impact */
    MAP_STUCK_FOREVER = 2, /* stuck and never released: *next is the contact state, v = 0 */
    MAP_STALLED = 3,     /* the work bound was hit: *next is unspecified */
    MAP_BAD_INPUT = 4    /* a non-finite state or parameter */
};

struct map_state {
    double phase;        /* tau mod 2 pi, in [0, 2 pi) */
    long long periods;   /* tau = 2 pi * periods + phase */
    double s;            /* 0 or -1 at an impact (anything in [-1, 0] for an initial condition) */
    double v;            /* arrival velocity (initial velocity for an initial condition) */
};

/* What happened during one step. */
struct map_step_info {
    double delta;        /* tau_{n+1} - tau_n: flight time, including any sticking */
    double stick_time;   /* time spent in contact (0 unless MAP_STUCK) */
    double launch_phase; /* phase at which the last free flight started */
    double launch_v;     /* its launch velocity (-r v_n, or 0 after a release) */
    double launch_s;     /* its launch position */
    int steps;           /* finder steps used */
    enum map_status status;
    /* by-products for map_jacobian (valid when trig_valid): sin and cos of
     * the launch phase, sin of the arrival phase, e^{-beta Delta} */
    int trig_valid;
    double sin_launch, cos_launch, sin_arrival, E_arrival;
};

/* Impact n -> impact n+1 with effective amplitude alpha_eff (alpha of p is
 * ignored: the caller applies noise).  Returns the status (also in info). */
enum map_status map_step(const struct model_params *p, double alpha_eff,
                         const struct map_state *pre, struct map_state *next,
                         struct map_step_info *info);

/* From an initial condition (s0 in [-1, 0], v0, phase): the first impact.
 * A start on a wall with velocity into it (or zero) is an impact at once. */
enum map_status map_first_impact(const struct model_params *p, double alpha_eff,
                                 const struct map_state *ic, struct map_state *next,
                                 struct map_step_info *info);

/* The free flight from a launch (s, v, phase) to the first impact, with no
 * reset and no chatter handling: the finder alone, for tests and for the
 * continuous-time views.  Returns MAP_OK, MAP_STALLED or MAP_BAD_INPUT. */
enum map_status map_find_impact(const struct model_params *p, double alpha_eff,
                                double phase, double s0, double v0,
                                double *t_impact, double *v_impact, int *wall,
                                int *steps);

/* Wall of an arrival velocity: 0 if v > 0, -1 otherwise. */
static inline int map_wall_of(double v) { return v > 0 ? 0 : -1; }

/* Analytic Jacobian of the step pre -> next in coordinates (v, tau), for a
 * step without sticking (MODEL.md, implicit function theorem):
 *     J = [[dv'/dv, dv'/dtau], [dtau'/dv, dtau'/dtau]].
 * Its determinant is r^2 e^{-beta Delta} v_n / v_{n+1} (MODEL.md gives the
 * magnitude; the sign is negative when the impact changes walls).  For a step with
 * sticking the map is locally constant and J is set to zero (that is its
 * true derivative: cycle.h uses it so); returns -1 then (and for a touch,
 * v = 0, or a non-finite result), 0 otherwise. */
int map_jacobian(const struct model_params *p, double alpha_eff,
                 const struct map_state *pre, const struct map_state *next,
                 const struct map_step_info *info, double J[2][2]);

/* Absolute tau of a state: 2 pi periods + phase. */
double map_tau(const struct map_state *st);

#endif
