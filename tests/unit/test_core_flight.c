/* Tests of the exact flight (flight.h) against independent computations:
 * a Runge-Kutta integration of the ODE, and a Taylor series of the solution
 * built from the ODE's derivative recursion (for very short flights). */
#include "testlib.h"

#include "flight.h"
#include "model.h"
#include "rng.h"

/* s'' = -beta s' + f(tau), f = -alpha sin + alpha beta cos + gamma */
static void rhs(double a, double b, double g, double tau, double s, double v,
                double *ds, double *dv)
{
    *ds = v;
    *dv = -b * v + model_free_accel(a, b, g, tau);
}

static void rk4(double a, double b, double g, double tau0, double s0, double v0,
                double T, int n, double *s, double *v)
{
    double h = T / n, S = s0, V = v0, t = tau0;
    for (int i = 0; i < n; i++) {
        double k1s, k1v, k2s, k2v, k3s, k3v, k4s, k4v;
        rhs(a, b, g, t, S, V, &k1s, &k1v);
        rhs(a, b, g, t + h / 2, S + h / 2 * k1s, V + h / 2 * k1v, &k2s, &k2v);
        rhs(a, b, g, t + h / 2, S + h / 2 * k2s, V + h / 2 * k2v, &k3s, &k3v);
        rhs(a, b, g, t + h, S + h * k3s, V + h * k3v, &k4s, &k4v);
        S += h / 6 * (k1s + 2 * k2s + 2 * k3s + k4s);
        V += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        t += h;
    }
    *s = S;
    *v = V;
}

TEST(flight_matches_rk4_integration)
{
    struct rng g;
    rng_seed(&g, 42, 0);
    double worst = 0;
    for (int k = 0; k < 200; k++) {
        double a = 1.5 + rng_uniform(&g), b = 0.05 + 0.3 * rng_uniform(&g);
        double gm = 0.2 * rng_uniform(&g);
        double th = MODEL_TWO_PI * rng_uniform(&g), s0 = -rng_uniform(&g);
        double v0 = 6 * rng_uniform(&g) - 3, T = 0.01 + 3 * rng_uniform(&g);
        struct flight f;
        struct flight_point pt;
        flight_init(&f, a, b, gm, th, s0, v0);
        flight_eval(&f, T, &pt);
        double s, v;
        rk4(a, b, gm, th, s0, v0, T, 4000, &s, &v);
        double e = fmax(fabs(s0 + pt.ds - s), fabs(pt.v - v));
        if (e > worst)
            worst = e;
        /* acceleration is the ODE's right-hand side at the end point */
        CHECK_NEAR(pt.acc, -b * pt.v + model_free_accel(a, b, gm, th + T), 1e-12);
    }
    /* RK4 with h <= 1e-3 has global error ~1e-13 here */
    CHECK_MSG(worst < 1e-10, "flight vs RK4: worst %.3g", worst);
}

/* Taylor series of the solution from the ODE itself:
 * s^(k+2) = -beta s^(k+1) + f^(k)(tau0), f^(k) the derivatives of
 * -alpha sin + alpha beta cos + gamma.  In long double. */
static void taylor(double a_, double b_, double g_, double th, double v0_, double t_,
                   long double *ds, long double *v)
{
    long double a = (long double)a_, b = (long double)b_, g = (long double)g_;
    long double v0 = (long double)v0_, t = (long double)t_;
    long double d[12];
    long double sn = sinl((long double)th), cs = cosl((long double)th);
    /* f^(k): derivatives cycle through sin/cos */
    long double fk[10];
    for (int k = 0; k < 10; k++) {
        /* d^k/dtau^k of sin = sin(tau + k pi/2), of cos = cos(tau + k pi/2) */
        long double sk, ck;
        switch (k % 4) {
        case 0: sk = sn; ck = cs; break;
        case 1: sk = cs; ck = -sn; break;
        case 2: sk = -sn; ck = -cs; break;
        default: sk = -cs; ck = sn; break;
        }
        fk[k] = -a * sk + a * b * ck + (k == 0 ? g : 0);
    }
    d[1] = v0;
    for (int k = 0; k < 10; k++)
        d[k + 2] = -b * d[k + 1] + fk[k];
    long double S = 0, V = 0, term = 1;
    for (int k = 1; k < 12; k++) {
        term *= t / k;             /* t^k / k! */
        S += d[k] * term;
        if (k < 11)
            V += d[k + 1] * term;  /* v = sum d[k+1] t^k/k! */
    }
    *ds = S;
    *v = V + d[1];
}

TEST(flight_short_flights_keep_relative_precision)
{
    struct rng g;
    rng_seed(&g, 7, 0);
    double worst_s = 0, worst_v = 0;
    for (int k = 0; k < 2000; k++) {
        double a = 1.5 + rng_uniform(&g), b = 0.1, gm = 0.1;
        double th = MODEL_TWO_PI * rng_uniform(&g);
        /* tiny launch speeds, as in chatter; t from 1e-12 to 1e-2 */
        double v0 = -pow(10, -1 - 8 * rng_uniform(&g));
        double t = pow(10, -12 + 10 * rng_uniform(&g));
        struct flight f;
        struct flight_point pt;
        flight_init(&f, a, b, gm, th, 0, v0);
        flight_eval(&f, t, &pt);
        long double ds, v;
        taylor(a, b, gm, th, v0, t, &ds, &v);
        if (ds != 0) {
            double e = (double)fabsl(((long double)pt.ds - ds) / ds);
            if (e > worst_s)
                worst_s = e;
        }
        /* v may pass through zero: measure its error against |v0| + |a t| */
        double scale = fabs(v0) + 3 * t;
        double ev = (double)fabsl((long double)pt.v - v) / scale;
        if (ev > worst_v)
            worst_v = ev;
    }
    /* a flight of 1e-9 keeps full relative precision: a few ulp, far from
     * the 1e-7 that the plain formulas give for such flights */
    CHECK_MSG(worst_s < 1e-12, "short flight ds relative error %.3g", worst_s);
    CHECK_MSG(worst_v < 1e-13, "short flight v error %.3g", worst_v);
}

TEST(flight_forms_agree_at_switch_time)
{
    /* both forms at t just below/above FLIGHT_SHORT_T must agree */
    struct flight f;
    flight_init(&f, 1.985, 0.1, 0.1, 2.0, -0.3, 0.7);
    struct flight_point a, b;
    flight_eval(&f, FLIGHT_SHORT_T * (1 - 1e-12), &a);
    flight_eval(&f, FLIGHT_SHORT_T * (1 + 1e-12), &b);
    CHECK_NEAR(a.ds, b.ds, 1e-13);
    CHECK_NEAR(a.v, b.v, 1e-12);
}

TEST(model_reduce_phase_range)
{
    long long k;
    double x[] = {0, 1e-300, MODEL_TWO_PI, -MODEL_TWO_PI, 1e8, -1e8, 3 * MODEL_TWO_PI - 1e-15};
    for (size_t i = 0; i < sizeof x / sizeof x[0]; i++) {
        double p = model_reduce_phase(x[i], &k);
        CHECK(p >= 0 && p < MODEL_TWO_PI);
        CHECK_NEAR(MODEL_TWO_PI * (double)k + p, x[i], 1e-7);
    }
}

/* flight_sincos against long-double sinl/cosl (an independent
 * implementation, 11 more bits): within 1 ulp of the double result on
 * random arguments up to FLIGHT_SINCOS_MAX, on arguments within 1e-6 of
 * multiples of pi/2 (where the reduction cancels), and through the libm
 * fallback beyond the range. */
static double ulps_off(double got, long double ref)
{
    double r = (double)ref;
    double u = nextafter(fabs(r), (double)INFINITY) - fabs(r);
    return (double)(fabsl((long double)got - ref) / (long double)u);
}

TEST(flight_sincos_within_one_ulp_of_long_double)
{
    struct rng g;
    rng_seed(&g, 77, 0);
    double worst = 0;
    int n = TEST_SAMPLE(400000);
    for (int i = 0; i < n; i++) {
        double u = rng_uniform(&g), x;
        switch (i % 4) {
        case 0: x = 7.0 * u; break;
        case 1: x = 2e4 * u; break;
        case 2: x = (2 * u - 1) * FLIGHT_SINCOS_MAX; break;
        default: x = floor(6000 * u) * (MODEL_TWO_PI / 4) + 1e-6 * (rng_uniform(&g) - 0.5); break;
        }
        double s, c;
        flight_sincos(x, &s, &c);
        double e = fmax(ulps_off(s, sinl((long double)x)), ulps_off(c, cosl((long double)x)));
        if (e > worst)
            worst = e;
    }
    printf("    worst error %.3f ulp\n", worst);
    CHECK(worst < 1.0);
    double s, c;
    flight_sincos(3e5, &s, &c); /* beyond the range: libm */
    CHECK(s == sin(3e5) && c == cos(3e5));
    flight_sincos((double)NAN, &s, &c);
    CHECK(isnan(s) && isnan(c));
    flight_sincos(0.0, &s, &c);
    CHECK(s == 0 && c == 1);
}
