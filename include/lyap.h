/* lyap: the Lyapunov spectrum of the impact map, per impact.
 *
 * Method: the tangent dynamics of the analytic step Jacobians
 * (map_jacobian) with QR re-orthonormalisation (Benettin et al. 1980;
 * Eckmann & Ruelle 1985): Q_{n+1} R_n = J_n Q_n by Gram-Schmidt on the 2x2
 * product, lambda_i = (1/N) sum ln |R_n[i][i]|.  In two dimensions the
 * recursion closes on its first column: e_{n+1} = J_n e_n / |J_n e_n| and
 * R00 = |J_n e_n|, so sum ln R00 = ln |J_N ... J_1 e_0| (the norms
 * telescope), and R11 = |det J_n| / R00 (|det Q| = 1, exact where
 * Gram-Schmidt on a nearly parallel pair would cancel), so sum ln R11 =
 * sum ln |det J_n| - sum ln R00.  The estimate therefore carries the
 * unnormalised vector u = J_N ... J_1 e_0 and the product of |det J_n|,
 * each rescaled by an exact power of two whenever it leaves
 * [2^-LYAP_RANGE, 2^LYAP_RANGE] (the scale counted as an integer
 * exponent): a step costs one 2x2 product, a determinant and two range
 * checks, and the logs are taken only when the exponents are read.
 * Accuracy: each step rounds J u as Gram-Schmidt rounds J e (a relative
 * 2^-53 per component; the direction error contracts onto the unstable
 * direction, it does not accumulate), and each sum is one log instead of N
 * rounded additions, so over N steps the estimate agrees with per-step
 * Gram-Schmidt to about sqrt(N) 1e-16 of the sums, far below the
 * estimate's own statistical error (~1/sqrt(N)).
 * In two dimensions this is exact bookkeeping: ln|R00| + ln|R11| =
 * ln|det J_n| at every step, so the sum of exponents tests the Jacobian
 * against the identity lambda1 + lambda2 = 2 ln r - beta <Delta>, which holds
 * over N impacts up to the boundary term (1/N) ln|v_first / v_last| (the
 * product of |v_n| / |v_{n+1}| telescopes).
 * A step with sticking has J = 0 (the contact forgets the state); such
 * steps are counted and left out of the averages (lambda -> -inf there:
 * a sticking orbit is superstable).
 *
 * The identity with sticking.  Left-out steps break the telescoping
 * product: over the counted steps C the sum of ln(|v_n| / |v_{n+1}|) is
 * ln|v_first / v_last| plus, for every stretch of left-out steps, the log
 * of the speed at which the orbit resumes over the speed at which it left
 * (ln |v_resume| / |v_break|: an arrival at ~1e-6 that sticks, a release
 * flown to an arrival at ~1, adds ~ln 1e6).  So over the counted steps
 *     lambda1 + lambda2 = 2 ln r - beta <Delta>_C + S / N_C
 *                         + (1/N_C) ln |v_first / v_last|,
 * S the sum of those logs (lyap_sticking_term gives S / N_C), and
 * lyap_identity(l, r, beta) = 2 ln r - beta <Delta>_C + S / N_C agrees with
 * the sum up to the boundary term, with or without sticking.  S needs the
 * velocities: steps added with lyap_add_step (lyap_add knows none, and its
 * steps add nothing to S).
 */
#ifndef RATTLE_LYAP_H
#define RATTLE_LYAP_H

#include <math.h>
#include <stdint.h>

/* The vector and the determinant product are rescaled by a power of two
 * once their magnitude leaves [2^-LYAP_RANGE, 2^LYAP_RANGE] (squares and
 * one step's growth stay far from overflow and underflow). */
#define LYAP_RANGE 200

struct lyap {
    double u[2];        /* J_N ... J_1 (1, 0) over the counted steps, / 2^u_exp */
    double det;         /* prod |det J_n| over the counted steps, / 2^det_exp */
    int64_t u_exp, det_exp;
    double sum_delta;   /* accumulated flight time of the counted steps */
    uint64_t steps;     /* counted steps */
    uint64_t singular;  /* steps left out (sticking, non-finite) */
    double stick_sum;   /* S above: sum of ln |v_resume / v_break| over left-out stretches */
    double v_break;     /* |v_{n+1}| of the last counted step (0: none, or unknown) */
    int gap;            /* a step was left out since that step */
};

void lyap_init(struct lyap *l);
/* Adds one step with Jacobian J (ok = 0 from map_jacobian) and flight time
 * delta; a step with ok != 0 only increments `singular`. */
void lyap_add(struct lyap *l, const double J[2][2], int ok, double delta);
/* lyap_add, with the arrival speeds before and after the step (v_n and
 * v_{n+1}), which the identity with sticking needs. */
void lyap_add_step(struct lyap *l, const double J[2][2], int ok, double delta, double v_in,
                   double v_out);
/* S / N_C (0 without left-out steps; NaN before the first counted step). */
double lyap_sticking_term(const struct lyap *l);
/* 2 ln r - beta <Delta>_C + S / N_C (NaN before the first counted step). */
double lyap_identity(const struct lyap *l, double r, double beta);
/* The sums sum ln |R00| and sum ln |R11| over the counted steps (0 and 0
 * before the first): ln |J_N ... J_1 e_0| and ln prod |det J_n| less it,
 * from the scaled values and their power-of-two exponents.  Two logs;
 * inline, as the engine reads the estimates after every impact. */
#define LYAP_LN2 0.693147180559945309417232121458176568
static inline void lyap_sums(const struct lyap *l, double out[2])
{
    double s0 = 0.5 * log(l->u[0] * l->u[0] + l->u[1] * l->u[1]) + (double)l->u_exp * LYAP_LN2;
    double sd = log(l->det) + (double)l->det_exp * LYAP_LN2;
    out[0] = s0;
    out[1] = sd - s0;
}
/* Current estimates, the sums / steps; NaN before the first counted step. */
static inline void lyap_exponents(const struct lyap *l, double out[2])
{
    if (l->steps == 0) {
        out[0] = out[1] = ((double)NAN);
        return;
    }
    double s[2];
    lyap_sums(l, s);
    out[0] = s[0] / (double)l->steps;
    out[1] = s[1] / (double)l->steps;
}
/* Mean flight time of the counted steps (NaN if none). */
double lyap_mean_delta(const struct lyap *l);

#endif
