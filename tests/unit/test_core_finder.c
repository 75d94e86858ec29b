/* Tests of the next-impact finder (map.h): against a brute-force dense
 * sampler, on constructed exact grazings, and on chatter and sticking. */
#include "testlib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flight.h"
#include "map.h"
#include "model.h"
#include "rng.h"

/* Brute force: does the flight leave the gap before time T?  Dense samples
 * (n per flight), and between samples the parabola through three
 * consecutive samples is checked for an extremum beyond a wall, so a graze
 * between samples is seen too.  Returns the first suspicious time or -1.
 *
 * Sample i (1 <= i < n) is checked from samples i - 1, i, i + 1 as the
 * plain loop does, but only where one of the steps (i - 1, i), (i, i + 1)
 * is not in a stretch proven to stay inside: by Taylor about the
 * stretch's first sample a, s(t) lies in s(t_a) +- (|v(t_a)| l + M2 l^2 / 2)
 * over the stretch (l its length, M2 a bound on |s''|), and a stretch whose
 * range keeps DENSE_MARGIN plus the parabola's interpolation error (at most
 * M3 h^3 / (9 sqrt 3), h the sample step, M3 a bound on the third
 * derivative) inside both walls' limits holds no sample and no parabola
 * vertex beyond them.  So the result is the plain loop's, sample for
 * sample; stretches are halved down to one step.  M2, M3 from the closed
 * form (flight.h's comment): the k-th derivative is at most |alpha| +
 * beta^(k-1) |c| for t >= 0; twice that here.  skip = 0: the plain loop
 * (run on every DENSE_FULL_EVERY-th flight as a check of the skipping). */
#define DENSE_MARGIN 1e-9
enum { DENSE_FULL_EVERY = 100 };

struct dense_scan {
    const struct flight *f;
    double h, lo, hi, M2; /* step; the limits a stretch must keep inside */
    unsigned char *open;  /* open[i]: step (i, i + 1) not proven inside */
};

static void dense_stretch(struct dense_scan *d, int i0, int i1)
{
    struct flight_point a;
    flight_eval(d->f, i0 * d->h, &a);
    double len = (i1 - i0) * d->h;
    double s = d->f->s0 + a.ds, r = fabs(a.v) * len + 0.5 * d->M2 * len * len;
    if (s + r < d->hi && s - r > d->lo)
        return;
    if (i1 - i0 == 1) {
        d->open[i0] = 1;
        return;
    }
    int im = i0 + (i1 - i0) / 2;
    dense_stretch(d, i0, im);
    dense_stretch(d, im, i1);
}

/* Sample j's displacement s - s0 at j h (the plain loop's times), from a
 * cache of the last three (the checks go up in i). */
struct dense_cache {
    int j[3];
    double ds[3];
};

static double dense_ds(const struct flight *f, double h, int j, struct dense_cache *k)
{
    for (int q = 0; q < 3; q++)
        if (k->j[q] == j)
            return k->ds[q];
    struct flight_point p;
    flight_eval(f, j * h, &p);
    int q = j % 3;
    k->j[q] = j;
    k->ds[q] = p.ds;
    return p.ds;
}

/* The plain loop's check of sample i (from i - 1, i, i + 1): the exit
 * time, or -1. */
static double dense_check(const struct flight *f, double h, int i, double slack,
                          struct dense_cache *k)
{
    double sa = f->s0 + dense_ds(f, h, i - 1, k), sb = f->s0 + dense_ds(f, h, i, k);
    double sc = f->s0 + dense_ds(f, h, i + 1, k);
    if (sb > slack || sb < -1 - slack)
        return i * h;
    /* extremum of the quadratic through (a, b, c) */
    double curv = sa - 2 * sb + sc;
    if (curv != 0) {
        double u = 0.5 * (sa - sc) / curv; /* vertex offset from b, in steps */
        if (u > -1 && u < 1) {
            double ext = sb - 0.25 * (sa - sc) * u;
            if (ext > slack || ext < -1 - slack)
                return (i + u) * h;
        }
    }
    return -1;
}

static double dense_first_exit(const struct flight *f, double T, int n, double slack, int skip)
{
    double h = T / n;
    unsigned char *open = calloc((size_t)n + 1, 1);
    if (!open)
        return 0; /* counted as a disagreement */
    if (skip) {
        double c = f->v0 - f->alpha * cos(f->theta0) - f->gamma / f->beta;
        double M2 = 2 * (fabs(f->alpha) + f->beta * fabs(c));
        double M3 = 2 * (fabs(f->alpha) + f->beta * f->beta * fabs(c));
        double m = DENSE_MARGIN + M3 * h * h * h / (9 * sqrt(3.0));
        struct dense_scan d = {f, h, -1 - slack + m, slack - m, M2, open};
        dense_stretch(&d, 0, n);
    } else {
        memset(open, 1, (size_t)n + 1);
    }
    double ex = -1;
    struct dense_cache k = {{-1, -1, -1}, {0, 0, 0}};
    for (int i = 1; i < n && ex < 0; i++)
        if (open[i - 1] || open[i])
            ex = dense_check(f, h, i, slack, &k);
    free(open);
    return ex;
}

TEST(finder_agrees_with_dense_sampler_on_10000_flights)
{
    struct rng g;
    rng_seed(&g, 2024, 0);
    struct model_params p = model_paper_params();
    int disagree = 0, stalled = 0, flights = TEST_SAMPLE(10000), full = 0, bad_skip = 0;
    for (int k = 0; k < flights; k++) {
        double alpha = 1.5 + rng_uniform(&g);
        double th = MODEL_TWO_PI * rng_uniform(&g);
        double speed = pow(10, -6 + 6.5 * rng_uniform(&g)); /* 1e-6 .. 3 */
        double s0, v0;
        int kind = k % 4;
        if (kind == 0) {        /* launched from s = 0, moving away */
            s0 = 0; v0 = -speed;
        } else if (kind == 1) { /* from s = -1 */
            s0 = -1; v0 = speed;
        } else {                /* from inside, either direction */
            s0 = -rng_uniform(&g);
            v0 = rng_uniform(&g) < 0.5 ? speed : -speed;
        }
        double t, v;
        int wall, steps;
        enum map_status st = map_find_impact(&p, alpha, th, s0, v0, &t, &v, &wall, &steps);
        if (st != MAP_OK) {
            stalled++;
            continue;
        }
        struct flight f;
        flight_init(&f, alpha, p.beta, p.gamma, th, s0, v0);
        struct flight_point pt;
        flight_eval(&f, t, &pt);
        double s_end = s0 + pt.ds;
        /* the impact is on the reported wall, moving into it */
        int ok = fabs(s_end - wall) < 1e-9 && (wall == 0 ? v >= 0 : v <= 0);
        /* and nothing left the gap before it */
        double ex = dense_first_exit(&f, t * (1 - 1e-9), 3000, 1e-12, 1);
        if (ex >= 0)
            ok = 0;
        if (k % DENSE_FULL_EVERY == 0) {
            full++;
            double ex_all = dense_first_exit(&f, t * (1 - 1e-9), 3000, 1e-12, 0);
            if (!(ex_all == ex) && bad_skip++ < 5)
                test_fail(__FILE__, __LINE__, "flight %d: the sampler skipped an exit (%.17g, "
                          "every sample %.17g)", k, ex, ex_all);
        }
        if (!ok) {
            if (disagree < 5)
                printf("    flight %d: alpha %.6f th %.6f s0 %.6g v0 %.6g -> t %.9g wall %d; dense exit at %.9g, s_end %.3g\n",
                       k, alpha, th, s0, v0, t, wall, ex, s_end);
            disagree++;
        }
    }
    CHECK_INT(disagree, 0);
    CHECK_INT(stalled, 0);
    CHECK_INT(bad_skip, 0);
    CHECK(full > 0);
}

/* The crossing time of the flight (alpha, beta, gamma, th0, s0, v0) with the
 * wall, refined in long double (the formulas of MODEL.md with sinl, cosl,
 * expm1l: 11 more bits than the finder's) by Newton's method from t.
 * Returns the time and the speed there, or NAN if Newton has not settled
 * (its last correction above 1e-16) after 8 steps. */
static long double ld_root(double alpha, double beta, double gamma, double th0, double s0,
                           double v0, int wall, double t, long double *v_out)
{
    long double a = (long double)alpha, b = (long double)beta, th = (long double)th0;
    long double gob = (long double)gamma / b, S0 = (long double)s0, W = (long double)wall;
    long double c = (long double)v0 - a * cosl(th) - gob, T = (long double)t, dt = 0;
    for (int it = 0; it < 8; it++) { /* quadratic convergence from ~1e-14 */
        long double em = expm1l(-b * T);
        long double s = S0 + a * (sinl(th + T) - sinl(th)) + gob * T - c * em / b;
        long double v = a * cosl(th + T) + gob + c * (1 + em);
        dt = (s - W) / v;
        T -= dt;
        *v_out = v;
    }
    return fabsl(dt) <= 1e-16L ? T : (long double)NAN;
}

TEST(finder_roots_agree_with_long_double_newton)
{
    /* The finder's crossing times against Newton's method in long double
     * on the exact flight (a second implementation of the formulas, at
     * higher precision): on 20000 flights of the chaotic attractor's
     * range, every root within 1e-14 / |v| of the reference (a distance of
     * 1e-14 at the wall: a few roundings of terms of size ~1; transversal
     * arrivals, |v| > 1e-3, where that bound is meaningful). */
    struct rng g;
    rng_seed(&g, 4711, 0);
    struct model_params p = model_paper_params();
    int bad = 0, checked = 0, flights = TEST_SAMPLE(20000);
    double worst = 0;
    for (int k = 0; k < flights; k++) {
        double alpha = 1.5 + rng_uniform(&g);
        double th = MODEL_TWO_PI * rng_uniform(&g);
        double speed = 0.05 + 2.0 * rng_uniform(&g);
        double s0 = k % 2 ? 0.0 : -1.0, v0 = k % 2 ? -speed : speed;
        double t, v;
        int wall, steps;
        if (map_find_impact(&p, alpha, th, s0, v0, &t, &v, &wall, &steps) != MAP_OK || fabs(v) < 1e-3)
            continue;
        long double vr;
        long double tr = ld_root(alpha, p.beta, p.gamma, th, s0, v0, wall, t, &vr);
        double e = (double)(fabsl((long double)t - tr) * fabsl(vr));
        checked++;
        if (!(e <= 1e-14)) {
            if (bad++ < 5)
                printf("    alpha %.17g th %.17g s0 %g v0 %.17g: t %.17g, reference %.17Lg\n", alpha, th,
                       s0, v0, t, tr);
        } else if (e > worst) {
            worst = e;
        }
    }
    printf("    %d roots, worst |t - t_ref| |v| = %.3g\n", checked, worst);
    CHECK(checked > flights * 9 / 10);
    CHECK_INT(bad, 0);
}

/* An exact graze: the flight through (tau_g, s = -delta, v = 0) with
 * a(tau_g) < 0, so s has a maximum -delta at tau_g (delta > 0: it misses
 * the wall s = 0 by delta; delta < 0: it crosses by |delta|).  The launch
 * is the state T earlier on the same exact solution, obtained by flying
 * the ODE backwards: the solution formula holds for negative t too. */
static void graze_launch(double alpha, double beta, double gamma, double tau_g,
                         double delta, double T, double *th0, double *s0, double *v0)
{
    /* v(t) = alpha cos(tau) + g/b + c e^{-b (tau - tau_g)}, c = -alpha cos tau_g - g/b */
    double gob = gamma / beta;
    double c = 0 - alpha * cos(tau_g) - gob;
    double tau = tau_g - T, e = exp(beta * T); /* e^{-beta (tau - tau_g)} */
    *v0 = alpha * cos(tau) + gob + c * e;
    *s0 = -delta + alpha * (sin(tau) - sin(tau_g)) + gob * (tau - tau_g) + c * (1 - e) / beta;
    *th0 = model_reduce_phase(tau, 0);
}

TEST(finder_constructed_grazings_hit_or_miss_as_they_must)
{
    struct model_params p = model_paper_params();
    double alpha = 1.985;
    int checked = 0;
    struct rng g;
    rng_seed(&g, 99, 0);
    for (int k = 0; k < 40; k++) {
        /* tau_g where the free acceleration pulls away from s = 0 strongly */
        double tau_g = 0.6 + 2.0 * rng_uniform(&g);
        double acc = model_free_accel(alpha, p.beta, p.gamma, tau_g);
        if (acc > -0.5)
            continue;
        for (int e = -11; e <= -6; e++) {
            for (int sign = -1; sign <= 1; sign += 2) {
                double delta = sign * pow(10, e);
                double th0, s0, v0;
                double T = 0.25;
                graze_launch(alpha, p.beta, p.gamma, tau_g, delta, T, &th0, &s0, &v0);
                if (!(s0 < -0.01 && s0 > -0.99))
                    continue;
                double t, v;
                int wall, steps;
                enum map_status st = map_find_impact(&p, alpha, th0, s0, v0, &t, &v, &wall, &steps);
                CHECK(st == MAP_OK);
                checked++;
                /* the crossing time of the parabola -delta + acc u^2/2 */
                if (delta < 0) {
                    double u = sqrt(2 * -delta / -acc);
                    CHECK_MSG(wall == 0 && fabs(t - (T - u)) < 1e-3 * u + 1e-9,
                              "graze delta %.0e: expected hit at %.12g, got wall %d t %.12g",
                              delta, T - u, wall, t);
                } else {
                    CHECK_MSG(!(wall == 0 && fabs(t - T) < 1e-2),
                              "graze delta %.0e: expected a miss, got wall %d at t %.12g",
                              delta, wall, t);
                }
            }
        }
    }
    CHECK(checked >= 60);
}

/* Pre-impact state at wall w with arrival speed v, at a phase where the
 * free acceleration pushes into w hardest. */
static struct map_state chatter_start(const struct model_params *p, int w, double vin)
{
    double phi = atan2(1.0, p->beta);
    /* a = gamma + alpha R cos(tau + phi): max at tau = -phi, min at pi - phi */
    double tau = w == 0 ? -phi : M_PI - phi;
    struct map_state st = {.phase = model_reduce_phase(tau, 0), .periods = 0, .s = w,
                           .v = w == 0 ? vin : -vin};
    return st;
}

static void check_chatter(int w)
{
    struct model_params p = model_paper_params();
    double v0 = 1e-3;
    struct map_state st = chatter_start(&p, w, v0), nx;
    double a = model_free_accel(p.alpha, p.beta, p.gamma, st.phase);
    double t_acc = 2 * p.r * v0 / (fabs(a) * (1 - p.r));
    double elapsed = 0;
    struct map_step_info info;
    int n;
    for (n = 0; n < 10000; n++) {
        enum map_status s = map_step(&p, p.alpha, &st, &nx, &info);
        CHECK(s == MAP_OK || s == MAP_STUCK);
        if (s == MAP_STUCK)
            break;
        CHECK_INT(nx.s, w); /* chatter stays on its wall */
        elapsed += info.delta;
        st = nx;
    }
    CHECK_MSG(n < 10000, "no sticking after %d impacts", n);
    /* impacts before the switch (map.h): arrival speeds fall by r per
     * impact from v0 until below MAP_CHATTER_V or until the bounce height
     * r^2 v^2 / 2|a| is within MAP_CHATTER_HEIGHT of the wall */
    double v_switch = fmax(MAP_CHATTER_V, sqrt(2 * MAP_CHATTER_HEIGHT * fabs(a)) / p.r);
    int expect_n = (int)ceil(log(v_switch / v0) / log(p.r));
    CHECK_MSG(abs(n - expect_n) <= 3, "chatter impacts %d, expected about %d", n, expect_n);
    /* contact begins at about the accumulation time 2 r v0 / (a (1 - r)) */
    double stick_start = elapsed + (info.launch_phase - info.stick_time - st.phase);
    CHECK_MSG(fabs(stick_start - t_acc) < 0.03 * t_acc,
              "sticking after %.6g, accumulation time %.6g", stick_start, t_acc);
    /* release: where a(tau) changes sign, pulling away from the wall */
    double ar = model_free_accel(p.alpha, p.beta, p.gamma, info.launch_phase);
    CHECK_NEAR(ar, 0, 1e-9);
    double after = model_free_accel(p.alpha, p.beta, p.gamma, info.launch_phase + 1e-3);
    CHECK(w == 0 ? after < 0 : after > 0);
    double before = model_free_accel(p.alpha, p.beta, p.gamma, info.launch_phase - 1e-3);
    CHECK(w == 0 ? before > 0 : before < 0);
    CHECK(info.stick_time > 0);
    /* and the flight after the release leaves the wall and ends on an impact */
    CHECK(fabs(nx.v) > 0);
}

TEST(finder_chatter_at_upper_wall_ends_in_sticking)
{
    check_chatter(0);
}

TEST(finder_chatter_at_lower_wall_ends_in_sticking)
{
    check_chatter(-1);
}

TEST(finder_sticks_forever_when_gamma_dominates)
{
    /* gamma > alpha sqrt(1 + beta^2): a(tau) > 0 always, the tooth ends
     * pressed on s = 0 for good, and the map must say so, not spin */
    struct model_params p = model_paper_params();
    p.alpha = 0.05;
    struct map_state ic = {.phase = 1.0, .s = -0.5, .v = 0.0}, st, nx;
    struct map_step_info info;
    CHECK(map_first_impact(&p, p.alpha, &ic, &st, &info) == MAP_OK);
    enum map_status s = MAP_OK;
    int n;
    for (n = 0; n < 100000 && (s == MAP_OK || s == MAP_STUCK); n++) {
        s = map_step(&p, p.alpha, &st, &nx, &info);
        st = nx;
    }
    CHECK_INT(s, MAP_STUCK_FOREVER);
    CHECK_INT(st.s, 0);
}

TEST(finder_work_is_bounded_on_extreme_inputs)
{
    /* none of these may hang: each returns some status promptly */
    struct model_params p = model_paper_params();
    double alphas[] = {0, 1e-9, 1e3, 1e6};
    double betas[] = {1e-9, 1e-3, 10, 1000};
    double gammas[] = {0, -5, 5, 1e3};
    int n = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++) {
                p.alpha = alphas[i];
                p.beta = betas[j];
                p.gamma = gammas[k];
                struct map_state ic = {.phase = 0.3, .s = -0.5, .v = 0.1}, st, nx;
                struct map_step_info info;
                if (map_first_impact(&p, p.alpha, &ic, &st, &info) != MAP_OK)
                    continue;
                for (int m = 0; m < 50; m++) {
                    enum map_status s = map_step(&p, p.alpha, &st, &nx, &info);
                    CHECK(info.steps <= MAP_MAX_STEPS);
                    if (s != MAP_OK && s != MAP_STUCK)
                        break;
                    st = nx;
                }
                n++;
            }
    CHECK(n > 0);
}

TEST(finder_start_on_wall_moving_in_is_an_immediate_impact)
{
    struct model_params p = model_paper_params();
    struct map_state ic = {.phase = 2.0, .s = 0, .v = 1e-7}, nx;
    struct map_step_info info;
    CHECK(map_first_impact(&p, p.alpha, &ic, &nx, &info) == MAP_OK);
    CHECK_NEAR(nx.phase, 2.0, 0);
    CHECK_INT(nx.s, 0);
    /* a start on the wall moving away with a tiny speed is a short flight
     * back to the same wall when the acceleration pushes in */
    double phi = atan2(1.0, p.beta);
    double tau = model_reduce_phase(-phi, 0);
    double a = model_free_accel(p.alpha, p.beta, p.gamma, tau);
    double t, v;
    int wall, steps;
    CHECK(map_find_impact(&p, p.alpha, tau, 0, -1e-6, &t, &v, &wall, &steps) == MAP_OK);
    CHECK_INT(wall, 0);
    CHECK_MSG(fabs(t - 2e-6 / a) < 1e-3 * 2e-6 / a, "return after %.6g, expected %.6g", t, 2e-6 / a);
    CHECK_NEAR(v, 1e-6, 1e-9);
}
