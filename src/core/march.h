/* march.h: map_step in three pieces, for marching several orbits in
 * lockstep (batch.c); private to src/core.
 *
 * map_step(pre) is exactly
 *     r = map_step_begin(pre, next, info, &L);
 *     if (r == MARCH_MORE) {
 *         do flight_eval(&L.f, L.t, &pt); while ((r = map_lane_point(&L, &pt)) == MARCH_MORE);
 *         r = map_step_end(&L, r, next, info);
 *     }
 * (map.c writes it so, with the same functions inlined): whoever evaluates
 * the flight at L.t with the same floating-point operations as
 * flight_eval gets the same step, bit for bit.  The method is in map.h. */
#ifndef RATTLE_MARCH_H
#define RATTLE_MARCH_H

#include "flight.h"
#include "map.h"

/* The march's constants (map.c; batch.c computes the same steps). */
/* The march stops this far short of a wall, above the rounding error of the
 * distance (terms of size <= ~10, 2.2e-16 each), so that a rounded step can
 * never carry the computed path across a wall unseen. */
#define MARCH_MARGIN 8e-15
/* First trial interval of a flight, and the largest one.  Any value is
 * safe; these only set the speed (the trial doubles after a clean step, and
 * is twice the last step after a shortened one). */
#define H_FIRST 1.25
#define H_MAX 4.0
/* The local series of the end game: sin and cos of offsets |u| <= LOCAL_U,
 * g2(x) for 0 <= x <= LOCAL_X (map.c, "Series for small arguments"). */
#define LOCAL_U 0.5
#define LOCAL_X 0.0625
/* The end game starts after a shortened step at most this long. */
#define ENDGAME_STEP (0.75 * LOCAL_U)
/* Below this shortened step the certified bracket is tried. */
#define BRACKET_STEP 1e-4
/* A Newton correction this small (in time) is finished on the local
 * Taylor polynomial instead of another evaluation (see polish). */
#define POLY_DL 1e-4
/* Convergence: the error bound of the root, relative to the flight time. */
#define POLISH_TOL 1e-17

/* map_step_begin / map_lane_point: the march goes on (L->t is next). */
#define MARCH_MORE (-1)

/* One flight being marched, and the step around it. */
struct map_lane {
    struct flight f;
    double t, h, t_max;  /* the point to evaluate next, the trial interval, the bound */
    int k;               /* finder steps so far */
    double far0, far1;   /* launch distances to the walls 0 and -1 */
    double al, b3, b1a, b2a, b4a; /* |alpha|, beta^3, beta^k |c| (k = 1, 2, 4) */
    int exp_series;      /* g2 by its series in the end game */
    /* the impact (when the march returned MAP_OK) */
    double t_imp, v_imp, end_sn, end_E;
    int wall, steps;
    /* the step: where it started and where its free flight was launched */
    double from_phase, launch_abs;
    long long from_periods;
    int normal;          /* the flight starts with the reset (not from rest) */
};

/* The part of map_step before the march.  Returns MARCH_MORE with *L
 * ready (the flight to evaluate at L->t), or the step's final status with
 * *next and *info written as map_step writes them. */
int map_step_begin(const struct model_params *p, double alpha_eff, const struct map_state *pre,
                   struct map_state *next, struct map_step_info *info, struct map_lane *L);

/* One point of the march: *pt is flight_eval(&L->f, L->t).  Returns
 * MARCH_MORE (L->t is the next point), MAP_OK (impact located) or
 * MAP_STALLED (the work bound). */
int map_lane_point(struct map_lane *L, const struct flight_point *pt);

/* The part of map_step after the march ended with status st (MAP_OK or
 * MAP_STALLED); writes *next and *info and returns the step's status. */
enum map_status map_step_end(const struct map_lane *L, int st, struct map_state *next,
                             struct map_step_info *info);

#endif
