/* Tests of the Lyapunov estimate (lyap.h) against independent references:
 * per-step Gram-Schmidt QR in long double on the same Jacobians, products of
 * matrices whose exponents are known in closed form, and the closed-form
 * Floquet exponent of the period-1 cycles A and B at the paper's
 * parameters. */
#include <math.h>
#include <string.h>

#include "lyap.h"
#include "map.h"
#include "model.h"
#include "orbit.h"
#include "testlib.h"

/* The reference: Q R = J Q by classical Gram-Schmidt on both columns, in
 * long double, with ln |R_ii| summed at every step (Benettin et al. 1980). */
struct gs_ref {
    long double q[2][2], sum[2];
    long n;
};

static void gs_init(struct gs_ref *g)
{
    memset(g, 0, sizeof *g);
    g->q[0][0] = g->q[1][1] = 1;
}

static void gs_add(struct gs_ref *g, const double J[2][2])
{
    long double j00 = (long double)J[0][0], j01 = (long double)J[0][1];
    long double j10 = (long double)J[1][0], j11 = (long double)J[1][1];
    long double a0 = j00 * g->q[0][0] + j01 * g->q[1][0];
    long double a1 = j10 * g->q[0][0] + j11 * g->q[1][0];
    long double b0 = j00 * g->q[0][1] + j01 * g->q[1][1];
    long double b1 = j10 * g->q[0][1] + j11 * g->q[1][1];
    long double r00 = sqrtl(a0 * a0 + a1 * a1);
    long double e0 = a0 / r00, e1 = a1 / r00;
    long double r01 = e0 * b0 + e1 * b1;
    long double c0 = b0 - r01 * e0, c1 = b1 - r01 * e1;
    long double r11 = sqrtl(c0 * c0 + c1 * c1);
    g->q[0][0] = e0;
    g->q[1][0] = e1;
    g->q[0][1] = c0 / r11;
    g->q[1][1] = c1 / r11;
    g->sum[0] += logl(r00);
    g->sum[1] += logl(r11);
    g->n++;
}

/* The chaotic attractor at alpha 1.95: the estimate from the same
 * Jacobians agrees with the long double reference to a few ulps (measured:
 * 1.3e-16 relative after 2e5 steps; summing N rounded logs in double, as
 * per-step Gram-Schmidt does, drifts to 2e-14 there and 2e-13 at 3e6). */
TEST(lyap_matches_long_double_gram_schmidt_chaotic)
{
    struct model_params p = model_paper_params();
    p.alpha = 1.95;
    struct map_state ic = {.phase = 1.0, .s = -0.5, .v = 0.5}, st, nx;
    struct map_step_info info;
    REQUIRE(map_first_impact(&p, p.alpha, &ic, &st, &info) == MAP_OK);
    struct lyap l;
    struct gs_ref g;
    lyap_init(&l);
    gs_init(&g);
    int n = TEST_SAMPLE(200000), counted = 0;
    for (int i = 0; i < n; i++) {
        enum map_status s = map_step(&p, p.alpha, &st, &nx, &info);
        REQUIRE(s == MAP_OK || s == MAP_STUCK);
        double J[2][2];
        int ok = map_jacobian(&p, p.alpha, &st, &nx, &info, J);
        lyap_add(&l, J, ok, info.delta);
        if (ok == 0) {
            gs_add(&g, J);
            counted++;
        }
        st = nx;
    }
    CHECK_INT((int)l.steps, counted);
    CHECK(counted > n / 2);
    double e[2];
    lyap_exponents(&l, e);
    double r0 = (double)(g.sum[0] / g.n), r1 = (double)(g.sum[1] / g.n);
    CHECK_MSG(fabs(e[0] - r0) <= 2e-15 * fabs(r0), "lambda1 %.17g, reference %.17g", e[0], r0);
    CHECK_MSG(fabs(e[1] - r1) <= 2e-15 * fabs(r1), "lambda2 %.17g, reference %.17g", e[1], r1);
    CHECK(e[0] > 0.4 && e[1] < -0.6);
}

/* Upper triangular steps: the exponents are the logs of the diagonal
 * exactly (from e0 = (1, 0) the vector stays on the first axis), here far
 * outside the range in which the vector and the determinant product are
 * kept, so that every rescaling path runs. */
TEST(lyap_triangular_products_closed_form)
{
    const double big[2][2] = {{0x1p50, 3.0}, {0, 0x1p-61}};
    const double small[2][2] = {{0x1p-70, -1.0}, {0, 0x1p-3}};
    const double grow[2][2] = {{0x1p90, 0}, {0, 0x1p80}};
    const double (*Js[3])[2] = {big, small, grow};
    const double l1[3] = {50, -70, 90}, l2[3] = {-61, -3, 80};
    for (int k = 0; k < 3; k++) {
        struct lyap l;
        lyap_init(&l);
        for (int i = 0; i < 1000; i++)
            lyap_add(&l, Js[k], 0, 1.0);
        double e[2];
        lyap_exponents(&l, e);
        CHECK_INT((int)l.steps, 1000);
        CHECK_INT((int)l.singular, 0);
        CHECK_MSG(fabs(e[0] - l1[k] * log(2.0)) <= 1e-13 * fabs(l1[k]), "case %d: %.17g", k, e[0]);
        CHECK_MSG(fabs(e[1] - l2[k] * log(2.0)) <= 1e-13 * fabs(l2[k]), "case %d: %.17g", k, e[1]);
    }
}

/* A matrix with real eigenvalues 3 and 0.25 in a sheared basis: the
 * exponents converge to ln 3 and ln 0.25 (the closed form) with the
 * boundary term O(1/N); a complex pair of modulus rho (a rotation scaled
 * by rho) gives ln rho twice, against the long double reference too. */
TEST(lyap_known_spectra)
{
    /* S diag(3, 0.25) S^-1 with S = [[1, 2], [1, 3]], S^-1 = [[3, -2], [-1, 1]] */
    const double J[2][2] = {{1 * 3 * 3 - 2 * 0.25, -1 * 3 * 2 + 2 * 0.25},
                            {1 * 3 * 3 - 3 * 0.25, -1 * 3 * 2 + 3 * 0.25}};
    double rho = 0.9, th = 1.0;
    const double R[2][2] = {{rho * cos(th), -rho * sin(th)}, {rho * sin(th), rho * cos(th)}};
    struct lyap a, b;
    struct gs_ref gb;
    lyap_init(&a);
    lyap_init(&b);
    gs_init(&gb);
    int n = 100000;
    for (int i = 0; i < n; i++) {
        lyap_add(&a, J, 0, 0.5);
        lyap_add(&b, R, 0, 0.5);
        gs_add(&gb, R);
    }
    double e[2];
    lyap_exponents(&a, e);
    CHECK_NEAR(e[0], log(3.0), 10.0 / n);
    CHECK_NEAR(e[1], log(0.25), 10.0 / n);
    CHECK_NEAR(e[0] + e[1], log(0.75), 1e-12);
    lyap_exponents(&b, e);
    CHECK_NEAR(e[0], log(rho), 1e-12);
    CHECK_NEAR(e[1], log(rho), 1e-12);
    CHECK_NEAR(e[0], (double)(gb.sum[0] / n), 1e-13);
    CHECK_NEAR(lyap_mean_delta(&a), 0.5, 1e-15);
}

/* Steps that cannot be counted (ok != 0 from map_jacobian, a zero or
 * non-finite action, a zero determinant) leave the estimate as it was. */
TEST(lyap_left_out_steps_change_nothing)
{
    const double J[2][2] = {{2, 1}, {1, 1}};
    const double zero[2][2] = {{0, 0}, {0, 0}};
    const double kernel[2][2] = {{0, 1}, {0, 1}}; /* J (1, 0) = 0 */
    const double inf[2][2] = {{(double)INFINITY, 0}, {0, 1}};
    const double flat[2][2] = {{1, 1}, {1, 1}};   /* det 0 */
    struct lyap a, b;
    lyap_init(&a);
    lyap_init(&b);
    for (int i = 0; i < 50; i++) {
        lyap_add(&a, J, 0, 1.0);
        lyap_add(&b, J, 0, 1.0);
    }
    lyap_add(&b, J, -1, 1.0);
    lyap_add(&b, zero, 0, 1.0);
    lyap_add(&b, inf, 0, 1.0);
    lyap_add(&b, flat, 0, 1.0);
    double ea[2], eb[2];
    lyap_exponents(&a, ea);
    lyap_exponents(&b, eb);
    CHECK_INT((int)b.steps, 50);
    CHECK_INT((int)b.singular, 4);
    CHECK(ea[0] == eb[0] && ea[1] == eb[1]);
    lyap_init(&b);
    lyap_add(&b, kernel, 0, 1.0);
    CHECK_INT((int)b.singular, 1);
    lyap_exponents(&b, eb);
    CHECK(isnan(eb[0]) && isnan(eb[1]));
    /* the golden-mean cat map's exponents, +-ln phi */
    double phi = 0.5 * (1 + sqrt(5.0));
    CHECK_NEAR(ea[0], 2 * log(phi), 1.0 / 50);
    CHECK_NEAR(ea[0] + ea[1], 0.0, 1e-13);
}

/* The attractors A and B at the paper's parameters are period-5 cycles
 * (q = 5, m = 1) with a complex pair of Floquet multipliers, so both
 * exponents equal half the area identity's value per impact:
 *     lambda = (2 ln r - 2 pi beta / 5) / 2 = -0.114125...
 * (closed form; the cycle's flight times sum to 2 pi).  The running
 * estimate approaches it as 1/N (the frame's rotation and the transient's
 * boundary term). */
TEST(lyap_cycle_A_B_closed_form_floquet)
{
    struct model_params p = model_paper_params();
    double closed = (2 * log(p.r) - MODEL_TWO_PI * p.beta / 5) / 2;
    CHECK_NEAR(closed, -0.114125, 1e-6);
    /* A from the default initial condition, B from (s0, v0, tau0) = (-0.5, 0.3, 2) */
    const double v0[2] = {MODEL_DEFAULT_V0, 0.3}, tau0[2] = {MODEL_DEFAULT_TAU0, 2.0};
    double lam[2][2];
    for (int k = 0; k < 2; k++) {
        struct orbit o;
        REQUIRE(orbit_init(&o, &p, 0, 1, 0, -0.5, v0[k], tau0[k], 1) == 0);
        for (int i = 0; i < 5000; i++)
            orbit_advance(&o, 0);
        lyap_init(&o.lyap);
        int n = 100000;
        for (int i = 0; i < n; i++)
            orbit_advance(&o, 0);
        lyap_exponents(&o.lyap, lam[k]);
        CHECK_MSG(fabs(lam[k][0] - closed) < 50.0 / n && fabs(lam[k][1] - closed) < 50.0 / n,
                  "start %d: %.10g %.10g, closed form %.10g", k, lam[k][0], lam[k][1], closed);
        CHECK_NEAR(lam[k][0] + lam[k][1], 2 * closed, 1e-9);
        CHECK_NEAR(lyap_identity(&o.lyap, p.r, p.beta), 2 * closed, 1e-9);
    }
    /* the two starts reach different cycles (A and B): not one run twice */
    CHECK(lam[0][0] != lam[1][0]);
}
