/* lyap: the Lyapunov spectrum of the impact map, per impact.
 *
 * Method: the tangent dynamics of the analytic step Jacobians
 * (map_jacobian) with QR re-orthonormalisation at every impact
 * (Benettin et al. 1980; Eckmann & Ruelle 1985): Q_{n+1} R_n = J_n Q_n by
 * Gram-Schmidt on the 2x2 product, lambda_i = (1/N) sum ln |R_n[i][i]|.
 * In two dimensions this is exact bookkeeping: ln|R00| + ln|R11| =
 * ln|det J_n| at every step, so the sum of exponents tests the Jacobian
 * against the identity lambda1 + lambda2 = 2 ln r - beta <Delta>, which holds
 * over N impacts up to the boundary term (1/N) ln|v_first / v_last| (the
 * product of |v_n| / |v_{n+1}| telescopes).
 * A step with sticking has J = 0 (the contact forgets the state); such
 * steps are counted and left out of the averages (lambda -> -inf there:
 * a sticking orbit is superstable).
 */
#ifndef RATTLE_LYAP_H
#define RATTLE_LYAP_H

#include <stdint.h>

struct lyap {
    double q[2][2];     /* orthonormal tangent frame, columns */
    double sum[2];      /* accumulated ln |R_ii| */
    double sum_delta;   /* accumulated flight time of the counted steps */
    uint64_t steps;     /* counted steps */
    uint64_t singular;  /* steps left out (sticking, non-finite) */
};

void lyap_init(struct lyap *l);
/* Adds one step with Jacobian J (ok = 0 from map_jacobian) and flight time
 * delta; a step with ok != 0 only increments `singular`. */
void lyap_add(struct lyap *l, const double J[2][2], int ok, double delta);
/* Current estimates; NaN before the first counted step. */
void lyap_exponents(const struct lyap *l, double out[2]);
/* Mean flight time of the counted steps (NaN if none). */
double lyap_mean_delta(const struct lyap *l);

#endif
