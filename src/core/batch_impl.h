/* batch_impl.h: the lockstep batch's state, shared by batch.c and its
 * vector rounds (batch_v2.c, batch_v4.c); private to src/core. */
#ifndef RATTLE_BATCH_IMPL_H
#define RATTLE_BATCH_IMPL_H

#include "batch.h"
#include "march.h"

#define BATCH_N MAP_BATCH_MAX

/* Each lane's march state and flight constants are kept as arrays over
 * the lanes (whole vectors load from them, unaligned); L[i] holds the
 * whole lane as map_step_begin leaves it, in step with the arrays whenever
 * map_lane_point takes a lane's step. */
struct map_batch {
    struct model_params p;
    int lanes, width;         /* lanes; doubles per vector of the round */
    /* bit masks of lanes: started but not begun; marching; marched by the
     * vector round (g2 by its series); finished, not yet reported */
    unsigned pending, running, vector, finished;
    int params_ok;            /* model_params_check(p) passed */
    int exp_series;           /* g2 by its series (march.h): beta LOCAL_U <= LOCAL_X */
    void (*round)(struct map_batch *b);
    struct map_state pre[BATCH_N]; /* the states of the pending steps */
    double aeff[BATCH_N];          /* and their alpha_eff */
    double t[BATCH_N];
    double h[BATCH_N];
    double k[BATCH_N];
    double t_max[BATCH_N];
    double al[BATCH_N];
    double b1a[BATCH_N];
    double b2a[BATCH_N];
    double b3[BATCH_N];
    double b4a[BATCH_N];
    double far0[BATCH_N];
    double far1[BATCH_N];
    double alpha[BATCH_N];
    double beta[BATCH_N];
    double gamma[BATCH_N];
    double c[BATCH_N];
    double theta0[BATCH_N];
    double sin0[BATCH_N];
    double cos0[BATCH_N];
    double gob[BATCH_N];
    double cob[BATCH_N];
    double v0[BATCH_N];
    struct map_lane L[BATCH_N];
    struct map_state next[BATCH_N];
    struct map_step_info info[BATCH_N];
    int status[BATCH_N];
};

/* Lane i's step taken by map_lane_point from the point *pt (the flight at
 * b->t[i]); the lane is finished if its march ended. */
void batch_lane_point(struct map_batch *b, int i, const struct flight_point *pt);

/* Lane i's impact, located by the vector round as the march locates it
 * (v after the march's epilogue; map_step_end follows). */
void batch_lane_impact(struct map_batch *b, int i, double t_imp, int wall, int steps, double v,
                       double sn, double E);

/* One round over the lanes of b->vector & b->running: every such lane's
 * flight at its point, then its march step; 2 or 4 doubles per vector. */
void batch_round_v2(struct map_batch *b);
void batch_round_v4(struct map_batch *b);
void batch_round_v8(struct map_batch *b);

#endif
