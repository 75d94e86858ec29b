/* cont: numerical continuation of periodic orbits of the noiseless impact
 * map in one parameter (alpha, beta, gamma or r), with location of their
 * bifurcations and of the non-smooth events that end a smooth branch.
 *
 * THE ZERO PROBLEM.  A periodic orbit of q impacts and m forcing periods
 * through the pre-impact state x = (v, tau) is a zero of
 *     F(x, lambda) = (v_q - v, tau_q - tau - 2 pi m),
 * (v_q, tau_q) the q-fold impact map at parameter lambda, with a fixed wall
 * sequence.  Its derivative is [M - I | dF/dlambda], M the product of the q
 * analytic step Jacobians (map_jacobian, the monodromy matrix whose
 * eigenvalues are the Floquet multipliers) and dF/dlambda from the chain
 * rule d_{k+1} = J_k d_k + b_k, b_k the explicit parameter derivative of
 * one step by the implicit function theorem on the wall equation
 * G(tau'; v, tau, lambda) = 0 (dtau'/dlambda = -G_lambda / v', and
 * dv'/dlambda = s''(tau') dtau'/dlambda + H_lambda; formulas in cont.c).
 * No finite differences: the tests check both blocks against them.
 *
 * PSEUDO-ARCLENGTH (Keller 1977; Allgower & Georg, "Numerical Continuation
 * Methods", 1990, ch. 2).  In y = (v, tau, lambda) the branch is followed
 * by a tangent predictor y0 + h t0 (t0 the unit null vector of DF at y0,
 * oriented along the previous tangent) and Newton's method on the bordered
 * system F(y) = 0, t0 . (y - y0) = h, so folds are passed without change
 * of coordinates and stable and unstable parts are followed alike.  A
 * corrector fails when Newton does not reach CONT_NEWTON_TOL in 15
 * iterations, when the map's wall sequence changes or a step sticks, or
 * when the corrected point lies farther than h/2 from the predictor (a
 * jump to another solution: past a grazing on the launch wall the first
 * impact moves discontinuously but the walls stay the same), or when the
 * new tangent turns by more than 60 degrees.  The step h adapts: halved
 * after a failed corrector, grown by 1.5 after a good one, within
 * [step_min, step_max].
 *
 * EVENTS, each located by bisection along the arclength between the last
 * two branch points until the parameter is bracketed within
 * CONT_EVENT_TOL (the event's parameter is then known to better than
 * 1e-9), and reported with the multipliers there:
 *   fold             the parameter component of the tangent changes sign
 *                    (a real multiplier crosses +1; det(M - I) = 0);
 *   period doubling  det(M + I) = (1 + mu1)(1 + mu2) changes sign (a real
 *                    multiplier crosses -1); the doubled branch (2q
 *                    impacts) is then found from the PD point displaced
 *                    along the eigenvector of -1 and continued as a new
 *                    segment (branch switching, at most CONT_MAX_SEGMENTS);
 *   Neimark-Sacker   a complex pair with det M - 1 changing sign.  In this
 *                    model det M = r^(2q) e^(-2 pi m beta) < 1 on every
 *                    orbit (the one-step determinants telescope, map.h),
 *                    so a complex pair always lies strictly inside the unit
 *                    circle: the test is kept, and can never fire while
 *                    beta > 0 and r < 1;
 *   grazing          the smooth branch ends because the orbit touches a
 *                    wall tangentially: the smallest impact velocity on
 *                    the orbit reaches 0 (the wall is then left at zero
 *                    speed and the free acceleration pulls away), or a
 *                    flight's turning point reaches a wall (min_gap -> 0,
 *                    a new impact appears);
 *   sticking         an impact velocity reaches 0 while the free
 *                    acceleration pushes into the wall, or the map starts
 *                    to chatter and stick on the orbit (MAP_STUCK).
 * Grazing and sticking are the end of smooth continuation: the point where
 * the branch's predicate (corrector converges on the same wall sequence,
 * every step MAP_OK) stops holding is bracketed the same way (arclength
 * bracket 1e-13); if that point is not yet within 1e-10 of the tangency
 * (min_v or min_gap) the continuation steps on from it, up to 100 times,
 * and the segment stops with the reason (stop, stop_detail) once no nearer
 * point converges.  The map resolves a flight's turning point near a wall
 * to ~1e-13, but an impact velocity only down to ~3e-7 (below that its
 * wall tolerance turns the arrival into a touch, map.h), so that bracket
 * says little of a vanishing impact velocity.  A grazing is therefore
 * located last by cont_grazing_solve from the last resolved orbit: the
 * orbit cut at the tangency (a point on the wall at zero relative
 * velocity), n transversal impacts by the map and the closed-form flight
 * back to the tangency, three smooth equations in (tangency phase, flight
 * time, parameter) solved by Newton on their exact Jacobian (cont.c).  Its
 * parameter is the event's (error bound in bracket, ~1e-13, and residual);
 * if it fails, or lands farther than 10 map brackets away, the map's
 * bracket stands (widened to the linear extrapolation of min_v to 0 from
 * an earlier point, residual 0).  The event's orbit is the last resolved
 * one (at a vanishing impact velocity one multiplier grows like 1/v).
 *
 * WINDOW.  A segment stops when the parameter reaches the target (the
 * last point is solved at the target exactly), or leaves the interval
 * between the start and the target (so after a fold the other half of the
 * branch is followed back to the start value), or after max_points.
 *
 * All functions are pure (no globals, no I/O); the result owns its arrays
 * (cont_result_free).
 */
#ifndef RATTLE_CONT_H
#define RATTLE_CONT_H

#include "cycle.h"
#include "map.h"
#include "model.h"

#define CONT_EVENT_TOL 1e-11     /* bracket of an event's parameter */
#define CONT_NEWTON_TOL 1e-12    /* |F| at a converged orbit */
#define CONT_MAX_EVENTS 64
#define CONT_MAX_SEGMENTS 4      /* the primary branch and up to 3 doubled ones */

enum cont_param { CONT_ALPHA = 0, CONT_BETA, CONT_GAMMA, CONT_R };

/* "alpha", "beta", "gamma", "r" <-> enum: 0 or -1 for an unknown name. */
int cont_param_parse(const char *name, enum cont_param *out);
const char *cont_param_name(enum cont_param k);
double cont_param_get(const struct model_params *p, enum cont_param k);
void cont_param_set(struct model_params *p, enum cont_param k, double value);

/* One periodic orbit at one parameter value. */
struct cont_orbit {
    struct model_params p;       /* the parameters (the continued one set) */
    int q, m;                    /* impacts, forcing periods */
    struct map_state pts[CYCLE_MAX_Q]; /* orbit order from the continued point; periods 0 */
    double M[2][2];              /* monodromy matrix in (v, tau) */
    double mu_re[2], mu_im[2];   /* multipliers (real: mu_re[0] >= mu_re[1]) */
    int complex_pair;
    int stable;                  /* both |mu| < 1 */
    double min_v;                /* smallest |impact velocity| ... */
    int min_v_index;             /* ... at this point */
    double min_gap;              /* smallest wall distance of a flight's turning point ... */
    int min_gap_index;           /* ... in the flight that ends at this point (-1 if none) */
    int min_gap_wall;            /* ... the wall it approaches */
    double min_gap_time;         /* ... and the time of that turning point after the flight's launch */
    double residual;             /* |F| */
};

enum cont_event_type {
    CONT_EV_FOLD = 0, CONT_EV_PERIOD_DOUBLING, CONT_EV_NEIMARK_SACKER, CONT_EV_GRAZING,
    CONT_EV_STICKING
};
/* "fold", "period_doubling", "neimark_sacker", "grazing", "sticking" */
const char *cont_event_name(enum cont_event_type t);

enum cont_stop {
    CONT_STOP_TARGET = 0,    /* the target was reached */
    CONT_STOP_WINDOW,        /* the branch left [start, target] */
    CONT_STOP_GRAZING,       /* smooth continuation ends at a grazing */
    CONT_STOP_STICKING,      /* ... at the sticking boundary */
    CONT_STOP_FAILED,        /* the corrector failed at step_min for another reason */
    CONT_STOP_MAX_POINTS
};
const char *cont_stop_name(enum cont_stop s);

struct cont_point {
    int segment;             /* 0 the start branch, 1.. doubled branches */
    double param;
    double tangent[3];       /* unit (dv, dtau, dlambda) */
    struct cont_orbit orb;
};

struct cont_event {
    enum cont_event_type type;
    int segment;
    double param;
    double bracket;          /* width of the final parameter bracket (grazing: error bound) */
    struct cont_orbit orb;   /* the orbit at the event (grazing: the last one the map resolves) */
    char detail[112];        /* which impact / wall, for grazing and sticking */
    /* grazing, located by the tangency system (cont_grazing_solve): its
     * largest residual (0 for other events or when it was not solved),
     * and the tangency's phase (tau mod 2 pi) and wall */
    double residual;
    double tangency_phase;
    int tangency_wall;
};

struct cont_segment {
    int q;
    enum cont_stop stop;
    char stop_detail[256];
    int first, count;        /* its points in cont_result.pts */
    int parent_event;        /* the period doubling it switched from (-1 for segment 0) */
};

struct cont_result {
    enum cont_param param;
    struct cont_point *pts;
    int n, cap;
    struct cont_event ev[CONT_MAX_EVENTS];
    int nev;
    struct cont_segment seg[CONT_MAX_SEGMENTS];
    int nseg;
};

struct cont_config {
    enum cont_param param;
    double target;           /* continue towards this parameter value */
    double step;             /* first arclength step (default 1e-3) */
    double step_min;         /* give up below this (default 1e-10) */
    double step_max;         /* (default 5e-3) */
    int max_points;          /* per segment (default 5000) */
    int switch_branches;     /* follow doubled branches at period doublings (default 1) */
    int max_segments;        /* segments at most, the start one included
                                (1 .. CONT_MAX_SEGMENTS; 0 counts as CONT_MAX_SEGMENTS) */
};

/* Defaults above, towards target for parameter k. */
struct cont_config cont_default_config(enum cont_param k, double target);

/* The q-fold map from x (periods ignored) at p with its derivatives:
 * *end the state after q impacts (periods counted from x), M[2][2] the
 * monodromy matrix d(v_q, tau_q)/d(v, tau), dp[2] = d(v_q, tau_q)/dlambda
 * for the parameter k, walls[q] the wall of each arrival (may be NULL).
 * Returns MAP_OK, or the status of the first step that was not MAP_OK (no
 * derivatives then). */
enum map_status cont_return_map(const struct model_params *p, enum cont_param k,
                                const struct map_state *x, int q, struct map_state *end,
                                double M[2][2], double dp[2], int *walls);

/* Newton's method at fixed parameters for the orbit of q impacts through
 * (near) x; fills *out (multipliers, min_v, min_gap).  Returns 0, or -1
 * (no convergence in 40 iterations, sticking, change of walls). */
int cont_orbit_solve(const struct model_params *p, const struct map_state *x, int q,
                     struct cont_orbit *out);

/* A grazing solved as a smooth system (method in cont.c's header comment
 * of cont_grazing_solve; summary in EVENTS above). */
enum cont_graze_kind {
    CONT_GRAZE_VELOCITY = 0, /* impact o->min_v_index arrives with velocity -> 0 */
    CONT_GRAZE_TURNING = 1   /* the flight ending at o->min_gap_index turns on its wall */
};

struct cont_grazing {
    enum cont_graze_kind kind;
    double param;            /* the parameter of the tangency */
    double error;            /* error bound on param (residual floor through the inverse Jacobian) */
    double residual;         /* largest |residual| of the three equations at the solution */
    double phase;            /* tau mod 2 pi of the tangency */
    double flight_time;      /* time from the last impact before the tangency to it */
    double accel;            /* s'' there (points away from the wall at a grazing) */
    int wall;                /* the wall touched */
    int iterations;
};

/* Locates the grazing of `kind` next to the orbit *o (an orbit on the
 * smooth side of it, from cont_orbit_solve or a branch point), continuing
 * parameter k.  Returns 0 and *out, or -1 (Newton did not converge, a map
 * step failed or changed walls, the acceleration at the tangency pushes
 * into the wall: sticking, not grazing). */
int cont_grazing_solve(const struct cont_orbit *o, enum cont_param k, enum cont_graze_kind kind,
                       struct cont_grazing *out);

/* Continues the orbit *start (from cont_orbit_solve) as configured and
 * fills *out (caller frees with cont_result_free).  Returns 0 (see the
 * segments' stop reasons), -1 for a bad configuration. */
int cont_run(const struct cont_orbit *start, const struct cont_config *cfg,
             struct cont_result *out);

void cont_result_free(struct cont_result *r);

/* The orbit of segment seg at parameter value lambda, solved by Newton
 * from the branch point of that segment nearest in the parameter among
 * those with stability `stable` (1 stable, 0 unstable, -1 either: a branch
 * with a fold has two orbits at one value).  Returns 0, or -1 if the
 * segment has no such point or Newton fails. */
int cont_orbit_at(const struct cont_result *r, int seg, double lambda, int stable,
                  struct cont_orbit *out);

#endif
