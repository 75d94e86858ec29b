/* Tests of the certified section-crossing finder (include/section.h),
 * each against something independent:
 *   - a dense brute-force sampler (sign changes of s - s_sec on a grid of
 *     40000 steps, the samples of stretches where the flight's closed-form
 *     bound on s'' proves no sign change skipped) on 3000 random flights:
 *     the same number of crossings, each inside its sampler bracket,
 *     |s - s_sec| < 1e-12 there;
 *   - built near-tangencies (the section just below / above a local
 *     maximum of s found by bisection on v): two crossings / none;
 *   - a launch on the section itself: not a crossing. */
#include <math.h>
#include <stdint.h>

#include "flight.h"
#include "model.h"
#include "section.h"
#include "testlib.h"

/* ---- a small deterministic generator ---------------------------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(double lo, double hi)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return lo + (hi - lo) * (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double g_of(const struct flight *f, double t, double s_sec)
{
    struct flight_point p;
    flight_eval(f, t, &p);
    return f->s0 + p.ds - s_sec;
}

/* Brute force: sign changes of g on a uniform grid of n steps over (0, T);
 * brackets of the changes into lo/hi (at most cap).  The sign at t = 0 is
 * taken just after 0, as the finder does.
 *
 * The grid's samples are visited in order, but a stretch of them between
 * two samples a and b is skipped where g provably keeps one sign on
 * [t_a, t_b]: by Taylor about either end, |g(t) - g(t_a)| <= |g'(t_a)| h +
 * M h^2 / 2 (h = t_b - t_a), M a bound on |s''| over the flight, and
 * |g(t_a)| exceeds that by BRUTE_MARGIN (far above the rounding of a
 * computed g, so no computed sample inside has the other sign either).  A
 * skipped sample has the sign of the one before it, so it can bring no
 * sign change and the result is the full grid's, sample for sample; the
 * stretches are halved (in grid steps) until they are skipped or one step
 * long.  M from the closed form (flight.h's comment) alone: s''(t) =
 * -alpha sin(theta0 + t) - beta c e^{-beta t}, so |s''| <= |alpha| + beta |c|
 * for t >= 0, c = v0 - alpha cos theta0 - gamma / beta; twice that here,
 * so a bound that is a little off skips nothing it should not.  With
 * skip = 0 every sample is visited (the plain sampler, which the test runs
 * on every BRUTE_FULL_EVERY-th flight as a check of the skipping). */
#define BRUTE_MARGIN 1e-9
enum { BRUTE_N = 40000, BRUTE_FULL_EVERY = 100 };
struct brute_scan {
    const struct flight *f;
    double T, s_sec, M, g0;
    int n, k, cap, skip;
    double *lo, *hi;
};

/* Sample i of the grid, in order: a sign change against the last nonzero
 * sample is a crossing between samples i - 1 and i. */
static void brute_sample(struct brute_scan *b, int i, double g)
{
    if ((g > 0) != (b->g0 > 0)) {
        if (b->k < b->cap) {
            b->lo[b->k] = b->T * (i - 1) / b->n;
            b->hi[b->k] = b->T * i / b->n;
        }
        b->k++;
    }
    if (g != 0)
        b->g0 = g;
}

static int brute_one_sign(const struct brute_scan *b, double g, double v, double h)
{
    return fabs(g) > fabs(v) * h + 0.5 * b->M * h * h + BRUTE_MARGIN;
}

/* Samples i0 + 1 .. i1 (sample i0 done, g and g' at both ends given). */
static void brute_stretch(struct brute_scan *b, int i0, double g0, double v0, int i1, double g1,
                          double v1)
{
    double h = b->T * i1 / b->n - b->T * i0 / b->n;
    if (i1 - i0 > 1 && !(b->skip && (g0 > 0) == (g1 > 0) &&
                         (brute_one_sign(b, g0, v0, h) || brute_one_sign(b, g1, v1, h)))) {
        int im = i0 + (i1 - i0) / 2;
        struct flight_point p;
        flight_eval(b->f, b->T * im / b->n, &p);
        double gm = b->f->s0 + p.ds - b->s_sec;
        brute_stretch(b, i0, g0, v0, im, gm, p.v);
        brute_stretch(b, im, gm, p.v, i1, g1, v1);
        return;
    }
    brute_sample(b, i1, g1);
}

static int brute(const struct flight *f, double T, double s_sec, int n, int skip, double *lo,
                 double *hi, int cap)
{
    double c = f->v0 - f->alpha * cos(f->theta0) - f->gamma / f->beta;
    struct brute_scan b = {f,  T, s_sec, 2 * (fabs(f->alpha) + f->beta * fabs(c)), 0, n, 0, cap,
                           skip, lo, hi};
    struct flight_point p0, p1;
    flight_eval(f, 0, &p0);
    flight_eval(f, T * n / n, &p1);
    double g0 = f->s0 + p0.ds - s_sec, g1 = f->s0 + p1.ds - s_sec;
    b.g0 = g0 != 0 ? g0 : f->v0 != 0 ? f->v0 : 1;
    brute_stretch(&b, 0, g0, p0.v, n, g1, p1.v);
    return b.k;
}

TEST(core_section_against_brute_force)
{
    enum { CAP = 64 };
    const int FLIGHTS = TEST_SAMPLE(3000);
    int bad_count = 0, bad_place = 0, bad_value = 0, bad_skip = 0, total = 0, full = 0;
    for (int k = 0; k < FLIGHTS; k++) {
        struct flight f;
        double beta = k % 3 ? 0.1 : urand(0.02, 1.0);
        flight_init(&f, urand(1.5, 2.5), beta, urand(0, 0.3), urand(0, MODEL_TWO_PI),
                    urand(-1, 0), urand(-3, 3));
        double T = urand(0.001, 12);
        double s_sec = k % 5 ? -0.5 : urand(-0.95, -0.05);
        double t[CAP], lo[CAP], hi[CAP];
        int n = section_crossings(&f, T, s_sec, t, CAP);
        int nb = brute(&f, T, s_sec, BRUTE_N, 1, lo, hi, CAP);
        if (k % BRUTE_FULL_EVERY == 0) {
            double lo_all[CAP], hi_all[CAP];
            int same = brute(&f, T, s_sec, BRUTE_N, 0, lo_all, hi_all, CAP) == nb;
            for (int i = 0; same && i < nb && i < CAP; i++)
                same = lo_all[i] == lo[i] && hi_all[i] == hi[i];
            full += 1;
            if (!same && bad_skip++ < 5)
                test_fail(__FILE__, __LINE__, "flight %d: the sampler skipped a sign change", k);
        }
        total += n;
        if (n != nb) {
            if (bad_count++ < 5)
                test_fail(__FILE__, __LINE__, "flight %d: %d crossings found, brute force %d", k, n,
                          nb);
            continue;
        }
        for (int i = 0; i < n && i < CAP; i++) {
            if (!(t[i] >= lo[i] && t[i] <= hi[i]) || !(t[i] > 0 && t[i] < T)) {
                if (bad_place++ < 5)
                    test_fail(__FILE__, __LINE__, "flight %d: crossing %d at %.17g not in [%g, %g]",
                              k, i, t[i], lo[i], hi[i]);
            }
            if (!(fabs(g_of(&f, t[i], s_sec)) < 1e-12) && bad_value++ < 5)
                test_fail(__FILE__, __LINE__, "flight %d: |s - s0| = %g at a crossing", k,
                          fabs(g_of(&f, t[i], s_sec)));
        }
    }
    CHECK(total > FLIGHTS / 2); /* the sample does cross the section */
    CHECK_INT(bad_count, 0);
    CHECK_INT(bad_place, 0);
    CHECK_INT(bad_value, 0);
    CHECK_INT(bad_skip, 0);
    CHECK(full > 0);
}

/* A local maximum of s (v changes sign from + to -) inside (0, T): bisection
 * on v.  Returns -1 if none is found on the sampling grid. */
static double find_max(const struct flight *f, double T)
{
    struct flight_point p;
    double a = 0;
    flight_eval(f, 0, &p);
    double va = p.v;
    for (int i = 1; i <= 2000; i++) {
        double b = T * i / 2000;
        flight_eval(f, b, &p);
        if (va > 0 && p.v <= 0) {
            for (int it = 0; it < 200; it++) {
                double c = 0.5 * (a + b);
                flight_eval(f, c, &p);
                if (p.v > 0)
                    a = c;
                else
                    b = c;
            }
            return 0.5 * (a + b);
        }
        a = b;
        va = p.v;
    }
    return -1;
}

/* Sign changes of g on a grid of WINDOW_SAMPLES steps over [a, b]. */
enum { WINDOW_SAMPLES = 20000 };
static int window_crossings(const struct flight *f, double a, double b, double s_sec,
                            double *lo, double *hi)
{
    int k = 0;
    double t0 = a, g0 = g_of(f, a, s_sec);
    for (int i = 1; i <= WINDOW_SAMPLES; i++) {
        double t = a + (b - a) * i / WINDOW_SAMPLES;
        double g = g_of(f, t, s_sec);
        if (g != 0 && g0 != 0 && (g > 0) != (g0 > 0)) {
            if (k < 8) {
                lo[k] = t0;
                hi[k] = t;
            }
            k++;
        }
        if (g != 0)
            g0 = g;
        t0 = t;
    }
    return k;
}

TEST(core_section_near_tangencies)
{
    int tried = 0, bad = 0, checked = 0, parabola = 0;
    for (int k = 0; k < 400 && tried < 100; k++) {
        struct flight f;
        flight_init(&f, urand(1.5, 2.5), 0.1, 0.1, urand(0, MODEL_TWO_PI), urand(-1, 0),
                    urand(-3, 3));
        double T = urand(2, 10);
        double tm = find_max(&f, T);
        if (tm < 0.01 || tm > T - 0.01)
            continue;
        struct flight_point p;
        flight_eval(&f, tm, &p);
        double smax = f.s0 + p.ds, curv = fabs(p.acc);
        if (curv < 1e-3)
            continue;
        tried++;
        static const double deltas[] = {1e-4, 1e-7, 1e-9};
        for (size_t d = 0; d < sizeof deltas / sizeof deltas[0]; d++) {
            double t[64];
            /* just below the maximum: two crossings near tm; above: none */
            for (int side = -1; side <= 1; side += 2) {
                double s_sec = smax + side * deltas[d];
                int n = section_crossings(&f, T, s_sec, t, 64);
                /* the two roots are ~sqrt(2 delta / |s''|) from the maximum */
                double win = 3 * sqrt(2 * deltas[d] / curv) + 1e-6;
                if (tm - win <= 0 || tm + win >= T)
                    continue; /* a root would fall outside the flight */
                int near = 0;
                for (int i = 0; i < n && i < 64; i++)
                    if (fabs(t[i] - tm) < win)
                        near++;
                /* the reference: the parabola's 2 and 0; where the finder
                 * says otherwise, a dense sampler over the window decides
                 * (another extremum of a weakly curved flight may fall
                 * inside the window) */
                int want = side < 0 ? 2 : 0;
                checked++;
                if (near == want) {
                    parabola++;
                } else {
                    double lo[8], hi[8];
                    want = window_crossings(&f, tm - win, tm + win, s_sec, lo, hi);
                }
                if (near != want && bad++ < 5)
                    test_fail(__FILE__, __LINE__,
                              "tangency %d, delta %c%g: %d crossings near the maximum %.6g "
                              "(T %.6g, s'' %.3g), want %d",
                              k, side < 0 ? '-' : '+', deltas[d], near, tm, T, curv, want);
            }
        }
    }
    CHECK(tried >= 50);
    CHECK_INT(bad, 0);
    /* and the cases are tangencies: nearly all have the parabola's counts */
    CHECK_MSG(parabola >= checked * 9 / 10, "%d of %d windows as the parabola says", parabola,
              checked);
}

TEST(core_section_start_on_the_section)
{
    /* a flight launched on the section itself: t = 0 is not a crossing */
    struct flight f;
    flight_init(&f, 1.985, 0.1, 0.1, 1.0, -0.5, 0.5);
    double t[8];
    int n = section_crossings(&f, 0.3, -0.5, t, 8);
    CHECK_INT(n, 0);
    flight_init(&f, 1.985, 0.1, 0.1, 1.0, -0.5, -0.5);
    n = section_crossings(&f, 0.3, -0.5, t, 8);
    CHECK_INT(n, 0);
    CHECK_INT(section_crossings(&f, 0, -0.5, t, 8), 0);
    CHECK_INT(section_crossings(&f, (double)NAN, -0.5, t, 8), 0);
}

