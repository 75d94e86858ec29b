/* trap: certified trapping neighbourhoods of a stable periodic orbit of
 * the noiseless impact map, so that a classification may stop as soon as
 * an orbit enters one (attr.h).
 *
 * THE NEIGHBOURHOOD.  For each point x_j of a cycle of q impacts (q <=
 * TRAP_MAX_Q, no sticking), with M_j its Floquet matrix (the product of
 * the q step Jacobians starting at x_j), a matrix T_j brings M_j to real
 * normal form: a rotation-scaling rho R(theta) for a complex pair, the
 * diagonal of the multipliers for a real pair.  The neighbourhood is the
 * ellipse
 *     R_j = { x : |T_j^{-1} (x - x_j)|_2 <= r_j }    (x = (v, phase), phase
 *                                                   difference mod 2 pi)
 * on the wall of x_j, in which the linear part of the return map P
 * contracts the norm y = |T_j^{-1} (x - x_j)|_2 by max |mu|.
 *
 * THE CERTIFICATE (trap_build).  B_0 is a box containing R_j (from the
 * rows of S = (T_j^{-1})^{-1}, enclosed in interval arithmetic).  It is
 * carried through the q impacts by enc_image_box (enclose.h: rigorous
 * outer enclosures, and a proof that every flight from the box crosses
 * first and transversally, with speeds above ENC_VMIN, so the map is C^1
 * there and neither chatters nor sticks; arrival speeds are required to be
 * at least TRAP_VMIN), each image box widened by TRAP_STEP_ERR and cut
 * down to the mean-value enclosure x_{i+1} + [J_i .. J_0] (B_0 - x_0)
 * (widened by the distance of the exact images of x_0 to the computed
 * cycle points), which wraps the box once instead of at every impact.
 * Over each pair of boxes (B_i, B_{i+1}) the step Jacobian (the formula
 * of map_jacobian: the implicit function theorem on the exact flight) is
 * enclosed in interval arithmetic, with Delta in PH_{i+1} - PH_i.  For
 * the derivative of P itself, B_0 is cut into sub-boxes b (split in four
 * while their bound exceeds TRAP_KAPPA_SPLIT, down to TRAP_SUB_MIN; those
 * whose image under T_j^{-1} misses the disc are left out), whose images
 * are enclosed as z_i + [J_{i-1} .. J_0] (b - z) around the computed
 * orbit z_i of b's centre, cut down to the B_i; the product of the step
 * Jacobians over them encloses DP on b, and
 *     K_b = T_j^{-1} [DP on b] S
 * is an interval matrix with |K|_2 <= kappa_b for each of its matrices
 * (the midpoint's largest singular value, rounded up, plus
 * sqrt(|rad|_1 |rad|_inf) of the radii).  kappa = max_b kappa_b: along a
 * segment from x_j the mean of DP is a convex combination of matrices of
 * the K_b, and the norm is convex.  An orbit computed by the finder
 * is a pseudo-orbit: each impact off the exact one by at most
 * TRAP_STEP_ERR in v and in phase (map.h locates a crossing to
 * MAP_WALL_TOL in distance, so to 1e-11 in time at speeds >= TRAP_VMIN,
 * and the velocity to that times |s''| <= |alpha| + beta |c| (~3 here)
 * plus rounding: 3e-11, a third of the bound), and the cycle points
 * repeat under the exact map to that plus the cycle's Newton residual.
 * For a computed state z in R_j, after q computed impacts z_q:
 * |z_q - P(z)| <= sum_i |J_{q-1} .. J_{i+1}|_2 sqrt(2) TRAP_STEP_ERR (the
 * pseudo-orbit stays in the widened boxes, where the whole-box Jacobians
 * bound the growth of each impact's error), P(z) - P(x_j) is the mean of
 * DP along the segment from x_j to z (inside the convex R_j) times
 * z - x_j, so kappa bounds it in the norm y, and |P(x_j) - x_j| is at most
 * the same sum plus sqrt(2) G times the residual (the closing defect of
 * the computed cycle, carried through at most the partial products G); so
 * one period takes y to
 * at most
 *     kappa y + eta,   eta = |T_j^{-1}|_2 sum_i |J_{q-1} .. J_{i+1}|_2 e,
 * e = sqrt(2) (2 TRAP_STEP_ERR + G residual).  R_j is certified when kappa <=
 * TRAP_KAPPA_MAX and kappa r_j + eta <= r_j: then every computed orbit that
 * enters R_j stays in it, period after period, and its distance to the
 * cycle falls geometrically to eta / (1 - kappa) (in y), so it is confirmed
 * on the cycle by attr's rule (q + 1 impacts in a row within match_tol)
 * within trap.confirm[j] impacts (an upper bound from kappa, r_j and the
 * partial products, which bound the intermediate impacts).  The radius
 * tried first is TRAP_R_FIRST, halved until certified (at most
 * TRAP_TRIES times); a point that cannot be certified gets r_j = 0 (no
 * neighbourhood).
 *
 * What it assumes: enclose.h's (IEEE round-to-nearest, libm's sin, cos,
 * exp, expm1 within 4 ulp; every interval operation widened outward), and
 * the finder's accuracy stated above.  The membership test (trap_find) is
 * done in floating point against TRAP_TEST_FRAC r_j, far inside R_j
 * against its rounding (~1e-15 absolute).
 *
 * Pure functions: no globals, no I/O.
 */
#ifndef RATTLE_TRAP_H
#define RATTLE_TRAP_H

#include "cycle.h"
#include "model.h"

#define TRAP_MAX_Q 32          /* longest cycle given neighbourhoods */
#define TRAP_R_FIRST 0.02      /* first radius tried (in the norm y) */
#define TRAP_TRIES 10          /* halvings of the radius at most */
#define TRAP_KAPPA_MAX 0.98    /* largest contraction bound accepted */
#define TRAP_KAPPA_SPLIT 0.9   /* sub-boxes with a larger bound are split (see trap.c) */
#define TRAP_STEP_ERR 1e-10    /* finder's error per impact, v and phase (see above) */
#define TRAP_VMIN 0.01         /* arrival speeds in a neighbourhood's chain at least this */
#define TRAP_SUB_MIN 2e-5      /* sub-boxes split down to this half-width at most */
#define TRAP_SUB_BOXES 20000   /* sub-boxes per certificate at most (its cost) */
#define TRAP_TEST_FRAC 0.999   /* membership is tested against this fraction of r_j */

struct trap {
    int q;                     /* points with a neighbourhood slot (0: none) */
    double tinv[TRAP_MAX_Q][2][2]; /* T_j^{-1}: (dv, dphase) -> y */
    double r[TRAP_MAX_Q];      /* certified radius (0: none at this point) */
    double half_v[TRAP_MAX_Q], half_ph[TRAP_MAX_Q]; /* half-widths of the box B_0 */
    double kappa[TRAP_MAX_Q];  /* the contraction bound certified */
    int confirm[TRAP_MAX_Q];   /* impacts after entry within which attr confirms */
};

/* Certifies the neighbourhoods of the stable cycle c at the parameters p
 * (alpha of p, no noise); match_tol is attr's confirmation tolerance.  A
 * neighbourhood is refused if an orbit from it could pass within
 * 2 match_tol (in v or phase) of one of the navoid states avoid[] (the
 * other attractors' cycle points: attr's rule must not be able to confirm
 * another attractor on the way in).  Always fills *t (t->q = 0 for a
 * cycle that gets none: unstable, sticking, longer than TRAP_MAX_Q);
 * returns the number of points certified. */
int trap_build(const struct model_params *p, const struct cycle *c, double match_tol,
               const struct map_state *avoid, int navoid, struct trap *t);

/* Index j of a certified neighbourhood of c holding the pre-impact state x
 * (same wall as x_j), or -1. */
int trap_find(const struct trap *t, const struct cycle *c, const struct map_state *x);

#endif
