/* Tests of model.h: the phase reduction against the library's correctly
 * rounded fma (the remainder rounded once, as C17 7.12.13.1 specifies fma),
 * and the parameter check's fast path against its explaining form. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "model.h"
#include "rng.h"
#include "testlib.h"

/* The reference reduction: k = floor(tau / 2pi), fma for the remainder,
 * one correction step. */
static double ref_reduce(double tau, long long *periods)
{
    double k = floor(tau / MODEL_TWO_PI);
    double ph = fma(-k, MODEL_TWO_PI, tau);
    if (ph < 0) {
        ph += MODEL_TWO_PI;
        k -= 1;
    } else if (ph >= MODEL_TWO_PI) {
        ph -= MODEL_TWO_PI;
        k += 1;
    }
    if (ph < 0 || ph >= MODEL_TWO_PI)
        ph = 0;
    *periods = (long long)k;
    return ph;
}

static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* Bit for bit with the fma reference: uniform phases, phases within a few
 * ulps of whole periods (where the division rounds across), both ends of
 * the split's range 2^30, and negative phases (the fma branch). */
TEST(model_reduce_phase_bitwise_fma)
{
    volatile double hi = MODEL_TWO_PI_HI, lo = MODEL_TWO_PI_LO;
    CHECK(hi + lo == MODEL_TWO_PI && floor(hi * 0x1p22) == hi * 0x1p22 &&
          floor(lo * 0x1p47) == lo * 0x1p47); /* the split, and its bit counts */
    struct rng g;
    rng_seed(&g, 2026, 0);
    int n = TEST_SAMPLE(2000000), bad = 0;
    for (int i = 0; i < n; i++) {
        double u = rng_symmetric(&g), tau;
        switch (i % 5) {
        case 0: tau = 500.0 * (u + 1); break;              /* flights */
        case 1: tau = ldexp(u + 1, (int)(i % 41)); break;  /* up to 2^41 */
        case 2: {
            /* a few ulps from k 2pi, k up to 2^27 */
            double k = floor(ldexp(u + 1, (int)(i % 27)));
            tau = k * MODEL_TWO_PI;
            int steps = (int)(i % 7) - 3;
            for (int s = 0; s < (steps < 0 ? -steps : steps); s++)
                tau = nextafter(tau, steps < 0 ? -HUGE_VAL : HUGE_VAL);
            break;
        }
        case 3: tau = nextafter(0x1p30, (i & 8) ? HUGE_VAL : 0) - 1e3 * (u + 1) * (i & 1); break;
        default: tau = -ldexp(u + 1, (int)(i % 40) - 20); break; /* negative */
        }
        long long k1, k2;
        double a = model_reduce_phase(tau, &k1), b = ref_reduce(tau, &k2);
        if (!same_bits(a, b) || k1 != k2) {
            if (bad++ < 5)
                CHECK_MSG(0, "tau %a: %a %lld, reference %a %lld", tau, a, k1, b, k2);
        }
        if (!(a >= 0 && a < MODEL_TWO_PI))
            CHECK_MSG(0, "tau %a: phase %a out of [0, 2pi)", tau, a);
    }
    CHECK_INT(bad, 0);
    long long k;
    CHECK(same_bits(model_reduce_phase(0.0, &k), 0.0) && k == 0);
    CHECK(model_reduce_phase(MODEL_TWO_PI, &k) == 0.0 && k == 1);
    CHECK(model_reduce_phase(-1e-300, &k) == 0.0 || k == -1);
}

TEST(model_params_check_fast_path_and_reasons)
{
    struct model_params ok = model_paper_params();
    const char *why = "unset";
    CHECK_INT(model_params_check(&ok, &why), 0);
    CHECK(why == NULL);
    const double nan = (double)NAN, inf = (double)INFINITY;
    const struct model_params bad[] = {
        {nan, 0.1, 0.1, 0.95}, {1, inf, 0.1, 0.95}, {1, 0.1, nan, 0.95},
        {1, 0.1, 0.1, nan},   {-1, 0.1, 0.1, 0.95},     {1, 0, 0.1, 0.95},
        {1, 0.1, 0.1, 1.0},   {1, 0.1, 0.1, 0.0},       {1, 0.1, 0.1, inf}};
    const char *reason[] = {"finite", "finite", "finite", "finite", "alpha", "beta",
                            "r must", "r must", "finite"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        why = 0;
        CHECK_INT(model_params_check(&bad[i], &why), -1);
        CHECK_MSG(why && strstr(why, reason[i]), "case %zu: %s", i, why ? why : "(null)");
        CHECK_INT(model_params_check(&bad[i], 0), -1);
    }
    struct model_params edge = {0, 1e-300, -5, 0.5}; /* alpha 0, tiny beta: usable */
    CHECK_INT(model_params_check(&edge, 0), 0);
}
