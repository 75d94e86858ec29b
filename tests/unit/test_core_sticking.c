/* Tests of sticking, release, chatter decision, grazing contacts and
 * sticking attractors (map.h, cycle.h, attr.h, lyap.h, hop.h).
 *
 * The independent reference is a plain simulator of the continuous motion
 * (ref_*): the exact flight formulas (flight.h, themselves tested against
 * Runge-Kutta in test_core_flight.c) sampled densely, crossings found by
 * bisection on the samples, every bounce of a chatter flown one by one down
 * to a speed of REF_REST, contacts ended where a sampled free acceleration
 * changes sign (bisection, not the closed form of map.c).  It shares no
 * code with the impact finder, the chatter accumulation or the release. */
#include "testlib.h"

#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "cycle.h"
#include "flight.h"
#include "hop.h"
#include "lyap.h"
#include "map.h"
#include "model.h"
#include "orbit.h"
#include "rng.h"

/* ---- the reference simulator ----------------------------------------- */

/* A bounce slower than this, pressed into its wall, is taken as the end of
 * a chatter: the tooth is then in contact. */
#define REF_REST 1e-9
/* Sampling of the free acceleration when looking for a release. */
#define REF_ACC_STEP 1e-3

/* Signed distance to the wall w of the flight f at t (> 0 inside the gap):
 * for the launch wall from ds itself (full relative precision near it). */
static double ref_dist(const struct flight *f, int w, double t)
{
    struct flight_point pt;
    flight_eval(f, t, &pt);
    double s = f->s0 + pt.ds;
    if (w == 0)
        return f->s0 == 0 ? -pt.ds : -s;
    return f->s0 == -1 ? pt.ds : s + 1;
}

/* The first crossing of the flight f out of the gap after t = 0: dense
 * samples (step h), then bisection to 1e-15.  Returns t, with *w the wall;
 * -1 if none before tmax. */
static double ref_first_crossing(const struct flight *f, double h, double tmax, int *w)
{
    double t0 = 0;
    for (double t = h; t <= tmax; t0 = t, t += h) {
        for (int k = 0; k >= -1; k--) {
            if (ref_dist(f, k, t) < 0) {
                /* the other wall may have been crossed first in (t0, t] */
                double lo = t0, hi = t;
                int kk = k;
                if (ref_dist(f, -1 - k, t) < 0)
                    kk = -1; /* both out: cannot happen in a gap of width 1 */
                for (int i = 0; i < 200 && hi - lo > 1e-15 * (1 + hi); i++) {
                    double mid = 0.5 * (lo + hi);
                    if (ref_dist(f, kk, mid) < 0)
                        hi = mid;
                    else
                        lo = mid;
                }
                *w = kk;
                return hi;
            }
        }
    }
    return -1;
}

static int ref_pushes(int w, double a) { return w == 0 ? a > 0 : a < 0; }

/* The first phase after th where the free acceleration stops pushing into
 * wall w: samples of a, then bisection.  -1 if none within 4 pi. */
static double ref_release(const struct model_params *p, int w, double th)
{
    double t0 = th;
    for (double t = th + REF_ACC_STEP; t < th + 2 * MODEL_TWO_PI; t0 = t, t += REF_ACC_STEP) {
        if (!ref_pushes(w, model_free_accel(p->alpha, p->beta, p->gamma, t))) {
            double lo = t0, hi = t;
            for (int i = 0; i < 100; i++) {
                double mid = 0.5 * (lo + hi);
                if (ref_pushes(w, model_free_accel(p->alpha, p->beta, p->gamma, mid)))
                    lo = mid;
                else
                    hi = mid;
            }
            return hi;
        }
    }
    return -1;
}

/* Counts the sticking phases of the motion from rest on wall w at phase th
 * (a release) that end (release) before time T; *ok = 0 if the reference failed.  Bounces are
 * sampled with a step of a fortieth of their expected flight. */
static int ref_count_sticking(const struct model_params *p, int w, double th, double T, int *ok)
{
    int count = 0;
    double s0 = w, v0 = 0;
    *ok = 1;
    while (th < T) {
        struct flight f;
        flight_init(&f, p->alpha, p->beta, p->gamma, th, s0, v0);
        double sp = fabs(v0);
        double h = sp > 0 ? fmin(1e-2, 2 * sp / (fabs(p->alpha) + fabs(p->gamma) + 1) / 40) : 1e-2;
        if (v0 == 0) {
            /* from rest: a has just turned away; start sampling after it */
            h = 1e-3;
        }
        int wall;
        double t = ref_first_crossing(&f, h, 200.0, &wall);
        if (t < 0) {
            *ok = 0;
            return count;
        }
        struct flight_point pt;
        flight_eval(&f, t, &pt);
        th += t;
        double v = pt.v;
        if (wall != (v > 0 ? 0 : -1) && fabs(v) > 1e-12) {
            *ok = 0;
            return count;
        }
        double a = model_free_accel(p->alpha, p->beta, p->gamma, th);
        if (fabs(v) < REF_REST && ref_pushes(wall, a)) {
            double rel = ref_release(p, wall, th);
            if (rel < 0) {
                *ok = 0;
                return count;
            }
            if (rel < T)
                count++;
            th = rel;
            s0 = wall;
            v0 = 0;
        } else if (fabs(v) < REF_REST) {
            s0 = wall;
            v0 = 0;
        } else {
            s0 = wall;
            v0 = -p->r * v;
        }
    }
    return count;
}

/* ---- regressions --------------------------------------------------------- */

/* One orbit step; for a step through a sticking phase *release gets the
 * absolute release time and *flight the free flight after it (> 0 for a
 * real flight). */
static enum map_status step_orbit(struct orbit *o, struct orbit_impact *im, double *release,
                                  double *flight)
{
    struct map_state pre = o->st;
    enum map_status st = orbit_advance(o, im);
    *release = *flight = -1;
    if (st == MAP_STUCK) {
        *release = MODEL_TWO_PI * (double)pre.periods + o->info.launch_phase;
        *flight = map_tau(&o->st) - *release;
    }
    return st;
}

/* An orbit as the map gives it: counts the steps that repeat the impact
 * time before them, and the releases not followed by a real flight. */
static int run_orbit_checked(const struct model_params *p, double s0, double v0, double tau0,
                             int n, int *stuck)
{
    struct orbit o;
    CHECK(orbit_init(&o, p, 0, 1, 0, s0, v0, tau0, 0) == 0);
    struct orbit_impact prev = {0}, im;
    int bad = 0;
    *stuck = 0;
    for (int i = 0; i < n; i++) {
        double rel, fl;
        enum map_status st = step_orbit(&o, &im, &rel, &fl);
        if (st != MAP_OK && st != MAP_STUCK) {
            CHECK_MSG(0, "orbit ended at impact %d with status %d", i + 1, (int)st);
            return bad + 1;
        }
        if ((i > 0 && im.tau == prev.tau) || (st == MAP_STUCK && !(fl > 0 && im.v != 0))) {
            if (bad < 3)
                printf("    impact %d: tau %.17g (before %.17g), v %.3g, stuck %d\n", i + 1,
                       im.tau, prev.tau, im.v, im.stuck);
            bad++;
        }
        *stuck += st == MAP_STUCK;
        prev = im;
    }
    return bad;
}

TEST(sticking_release_never_freezes_an_orbit)
{
    /* rattle orbit --alpha 3 --beta 0.5 --gamma 0.3 --r 0.5 froze from
     * impact 19 on: the same tau and v = 0 at every row */
    struct model_params p = {.alpha = 3, .beta = 0.5, .gamma = 0.3, .r = 0.5};
    int stuck;
    CHECK_INT(run_orbit_checked(&p, -0.5, 0.5, 1.0, 2000, &stuck), 0);
    CHECK(stuck > 50);
    /* the paper's parameters, from a start that froze at impact 197 */
    struct model_params q = model_paper_params();
    CHECK_INT(run_orbit_checked(&q, -0.5, 2.8899999999999997, 0.24085543677521745, 3000, &stuck), 0);
}

TEST(sticking_releases_from_rest_at_any_phase_fly)
{
    /* a tooth at rest on a wall (v = 0), at 4000 phases, both walls, at the
     * paper's parameters and two sticking sets: the step either sticks and
     * releases, or leaves at once; either way it ends on an impact later
     * in time, with a non-zero speed or on the other wall, and the next
     * step moves on (14.5% of the releases from s = -1 froze before) */
    struct model_params ps[3] = {model_paper_params(),
                                 {.alpha = 3, .beta = 0.5, .gamma = 0.3, .r = 0.5},
                                 {.alpha = 2.5, .beta = 0.5, .gamma = 0.3, .r = 0.5}};
    int bad = 0, n = 0;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 4000; i++) {
            int w = i % 2 ? 0 : -1;
            struct map_state pre = {.phase = MODEL_TWO_PI * (i / 2) / 2000.0, .s = w, .v = 0}, nx,
                             nx2;
            struct map_step_info info;
            enum map_status st = map_step(&ps[k], ps[k].alpha, &pre, &nx, &info);
            if (st != MAP_OK && st != MAP_STUCK) {
                bad++;
                continue;
            }
            n++;
            double flight = info.delta - info.stick_time;
            int ok = flight > 1e-9 && (nx.v != 0 || nx.s != w);
            st = map_step(&ps[k], ps[k].alpha, &nx, &nx2, &info);
            ok = ok && (st == MAP_OK || st == MAP_STUCK) && info.delta > 0 &&
                 !(nx2.phase == nx.phase && nx2.v == nx.v);
            if (!ok) {
                if (bad < 4)
                    printf("    set %d phase %.17g wall %d: flight %.3g, next v %.3g\n", k,
                           pre.phase, w, flight, nx.v);
                bad++;
            }
        }
    CHECK(n == 12000);
    CHECK_INT(bad, 0);
}

TEST(sticking_count_matches_dense_reference_alpha_2_5)
{
    /* rattle orbit --alpha 2.5 --beta 0.5 --gamma 0.3 --r 0.5 wrote a
     * spurious v = 0 row at each release, doubling the count of sticking
     * phases (954 up to tau = 3000 for 477) */
    struct model_params p = {.alpha = 2.5, .beta = 0.5, .gamma = 0.3, .r = 0.5};
    struct orbit o;
    orbit_init(&o, &p, 0, 1, 0, -0.5, 0.5, 1.0, 0);
    struct orbit_impact im;
    int zero_rows = 0, count = 0, w_first = 0;
    double first_release = -1;
    for (;;) {
        double rel, fl;
        enum map_status st = step_orbit(&o, &im, &rel, &fl);
        CHECK(st == MAP_OK || st == MAP_STUCK);
        if (im.tau >= 3000 || (st != MAP_OK && st != MAP_STUCK))
            break;
        zero_rows += im.v == 0;
        if (st == MAP_STUCK) {
            if (first_release < 0) {
                first_release = rel;
                w_first = (int)o.info.launch_s;
            } else {
                count++;
            }
        }
    }
    CHECK_INT(zero_rows, 0);
    int ok;
    int ref = ref_count_sticking(&p, w_first, first_release, 3000, &ok);
    CHECK(ok);
    CHECK_MSG(count == ref, "sticking phases after the first: map %d, dense reference %d", count, ref);
    CHECK(count > 400);
}

/* ---- the property test --------------------------------------------------- */

TEST(sticking_property_random_sets_match_dense_reference)
{
    /* random parameter sets with sticking (small r, large gamma, low
     * alpha): every release is followed by a real flight and a new state,
     * and the number of sticking phases up to tau = T (from the first
     * release on) is the reference simulator's */
    struct rng g;
    rng_seed(&g, 4242, 0);
    int sets = 0, with_sticking = 0, mismatch = 0, releases = 0;
    const double T = 150;
    const int nsets = TEST_SAMPLE(60);
    for (int k = 0; k < nsets; k++) {
        struct model_params p;
        p.r = 0.2 + 0.45 * rng_uniform(&g);
        p.beta = 0.1 + 0.6 * rng_uniform(&g);
        p.alpha = 0.4 + 2.6 * rng_uniform(&g);
        p.gamma = (0.15 + 0.6 * rng_uniform(&g)) * p.alpha; /* < alpha: releases exist */
        struct orbit o;
        orbit_init(&o, &p, 0, 1, 0, -0.5, 2 * rng_uniform(&g) - 1, MODEL_TWO_PI * rng_uniform(&g), 0);
        struct orbit_impact im, prev = {0};
        double start = -1;
        int w0 = 0, count = 0, bad = 0;
        for (int i = 0; i < 200000; i++) {
            double rel, fl;
            enum map_status st = step_orbit(&o, &im, &rel, &fl);
            if (st != MAP_OK && st != MAP_STUCK) {
                bad++;
                break;
            }
            if (im.tau >= T)
                break;
            if (i > 0 && im.tau == prev.tau && im.v == prev.v)
                bad++;
            if (st == MAP_STUCK) {
                releases++;
                if (!(fl > 0) || im.v == 0)
                    bad++;
                if (start < 0) {
                    start = rel;
                    w0 = (int)o.info.launch_s;
                } else if (rel < T) {
                    count++;
                }
            }
            prev = im;
        }
        sets++;
        CHECK_MSG(bad == 0, "set %d (alpha %.4f beta %.4f gamma %.4f r %.4f): %d bad steps", k,
                  p.alpha, p.beta, p.gamma, p.r, bad);
        if (start < 0)
            continue;
        with_sticking++;
        int ok;
        int ref = ref_count_sticking(&p, w0, start, T, &ok);
        if (!ok || ref != count) {
            if (mismatch < 5)
                printf("    set %d (alpha %.17g beta %.17g gamma %.17g r %.17g): map %d, reference %d%s\n",
                       k, p.alpha, p.beta, p.gamma, p.r, count, ref, ok ? "" : " (reference failed)");
            mismatch++;
        }
    }
    CHECK(with_sticking >= nsets / 2);
    CHECK(releases > 1000 * nsets / 60);
    CHECK_INT(mismatch, 0);
}

/* ---- grazing contacts ---------------------------------------------------- */

/* The exact flight through (tau_g, s = wall - sg delta, v = 0) (an apex
 * delta from wall w, sg = +1 for s = 0), launched T earlier on the same
 * solution (the formulas hold backwards in time). */
static void graze_launch(const struct model_params *p, double alpha, int w, double tau_g,
                         double delta, double T, double *th0, double *s0, double *v0)
{
    double gob = p->gamma / p->beta, sg = w == 0 ? 1.0 : -1.0;
    double c = 0 - alpha * cos(tau_g) - gob;
    double tau = tau_g - T, e = exp(p->beta * T);
    *v0 = alpha * cos(tau) + gob + c * e;
    *s0 = w - sg * delta + alpha * (sin(tau) - sin(tau_g)) + gob * (tau - tau_g) +
          c * (1 - e) / p->beta;
    *th0 = model_reduce_phase(tau, 0);
}

TEST(grazing_arrivals_never_point_away_from_the_wall)
{
    /* rattle orbit --s0 -0.5 --v0 1.3344549762402445 --tau0 1: the first
     * impact was at s = 0 with v = -1.04e-6, the true path missing the wall
     * by ~9e-15 */
    struct model_params p = model_paper_params();
    struct map_state ic = {.phase = 1.0, .s = -0.5, .v = 1.3344549762402445}, st, nx;
    struct map_step_info info;
    CHECK(map_first_impact(&p, p.alpha, &ic, &st, &info) == MAP_OK);
    CHECK_MSG(st.s == 0 ? st.v >= 0 : st.v <= 0, "arrival at %g with v %.3g", st.s, st.v);
    CHECK(map_step(&p, p.alpha, &st, &nx, &info) == MAP_OK);
    CHECK_MSG(map_tau(&nx) > map_tau(&st) + 0.1, "second impact after %.3g",
              map_tau(&nx) - map_tau(&st));
    /* constructed apexes 1e-16 .. 1e-12 from either wall (both sides of
     * the tolerance), 4000 of them: the finder may report a touch or a
     * miss, never an arrival moving away from its wall */
    struct rng g;
    rng_seed(&g, 31, 0);
    int n = 0, wrong = 0, touches = 0;
    for (int k = 0; k < 4000; k++) {
        int w = k % 2 ? 0 : -1;
        double tau_g = MODEL_TWO_PI * rng_uniform(&g);
        double acc = model_free_accel(p.alpha, p.beta, p.gamma, tau_g);
        if (w == 0 ? acc > -0.05 : acc < 0.05)
            continue; /* an apex needs the acceleration away from the wall */
        double delta = pow(10, -16 + 4 * rng_uniform(&g));
        double T = 0.05 + 0.5 * rng_uniform(&g), th0, s0, v0;
        graze_launch(&p, p.alpha, w, tau_g, delta, T, &th0, &s0, &v0);
        if (!(s0 < -0.01 && s0 > -0.99))
            continue;
        struct map_state x = {.phase = th0, .s = s0, .v = v0}, y;
        if (map_first_impact(&p, p.alpha, &x, &y, &info) != MAP_OK)
            continue;
        n++;
        if (y.s == 0 ? y.v < 0 : y.v > 0) {
            if (wrong < 5)
                printf("    apex %.2g from wall %d: arrival at %g with v %.3g\n", delta, w, y.s, y.v);
            wrong++;
        }
        touches += fabs(map_tau(&y) - (th0 + T)) < 1e-3 && y.s == w;
    }
    CHECK(n > 1500);
    CHECK_INT(wrong, 0);
    CHECK(touches > 0);
}

TEST(grazing_arrival_sign_on_long_noisy_orbits)
{
    struct model_params ps[4] = {model_paper_params(),
                                 {.alpha = 1.95, .beta = 0.1, .gamma = 0.1, .r = 0.95},
                                 {.alpha = 2.5, .beta = 0.5, .gamma = 0.3, .r = 0.5},
                                 {.alpha = 0.8, .beta = 0.2, .gamma = 0.15, .r = 0.6}};
    int wrong = 0;
    long long n = 0;
    for (int k = 0; k < 4; k++) {
        struct orbit o;
        orbit_init(&o, &ps[k], 0.03, 11 + k, 0, -0.5, 0.5, 1.0, 0);
        for (int i = 0; i < 100000; i++) {
            enum map_status st = orbit_advance(&o, 0);
            if (st != MAP_OK && st != MAP_STUCK)
                break;
            n++;
            if (o.st.s == 0 ? o.st.v < 0 : o.st.v > 0) {
                if (wrong < 5)
                    printf("    set %d impact %d: wall %g, v %.3g\n", k, i, o.st.s, o.st.v);
                wrong++;
            }
        }
    }
    CHECK(n > 390000);
    CHECK_INT(wrong, 0);
}

/* ---- the chatter decision ------------------------------------------------ */

TEST(chatter_not_assumed_when_the_tooth_leaves_first)
{
    /* a slow arrival (6e-7) where the free acceleration is about to turn:
     * the bounce does not accumulate, it is a flight of ~1.79 (the exact
     * flight, by the dense reference, reaches s = 0 at 5.2924827557; the
     * old rule stuck and reported 5.2924831849) */
    struct model_params p = {.alpha = 1.3462232178870095, .beta = 0.41746243265852268,
                             .gamma = 0.049424278508192622, .r = 0.79648368717927176};
    struct map_state ic = {.phase = 3.503097640673444, .s = -1, .v = -6.0265204690270035e-07};
    struct map_state st, nx;
    struct map_step_info info;
    CHECK(map_first_impact(&p, p.alpha, &ic, &st, &info) == MAP_OK);
    enum map_status s = map_step(&p, p.alpha, &st, &nx, &info);
    CHECK_INT(s, MAP_OK);
    struct flight f;
    flight_init(&f, p.alpha, p.beta, p.gamma, st.phase, -1, -p.r * st.v);
    int w;
    double t = ref_first_crossing(&f, 1e-4, 100, &w);
    CHECK(t > 1);
    CHECK_INT(nx.s, w);
    CHECK_MSG(fabs(map_tau(&nx) - (st.phase + t)) < 1e-12, "map %.13g, reference %.13g",
              map_tau(&nx), st.phase + t);
}

/* ---- sticking attractors ------------------------------------------------- */

static const struct model_params STICK_A = {.alpha = 2.5, .beta = 0.5, .gamma = 0.3, .r = 0.5};
static const struct model_params STICK_B = {.alpha = 3, .beta = 0.5, .gamma = 0.3, .r = 0.5};

static void check_sticking_attractor(const struct model_params *p)
{
    static struct attr_set s;
    struct attr_config cfg = attr_default_config();
    cfg.samples = 100;
    CHECK(attr_find(p, &cfg, &s) == 0);
    CHECK_INT(s.n, 1);
    CHECK_INT(s.unresolved + s.failed, 0);
    if (s.n < 1)
        return;
    const struct attractor *a = &s.a[0];
    CHECK_INT(a->kind, ATTR_PERIODIC);
    CHECK(a->cyc.sticking >= 1);
    CHECK(a->cyc.stable);
    CHECK(a->cyc.mu_re[0] == 0 && a->cyc.mu_re[1] == 0 && a->cyc.mu_im[0] == 0);
    CHECK(a->lyap[0] == -HUGE_VAL && a->lyap[1] == -HUGE_VAL);
    CHECK(a->mean_impacts < 300); /* found, then confirmed, fast */
    /* independent of the finder's cycle machinery: a long orbit passes
     * through every cycle point (to rounding), and has period q */
    struct orbit o;
    orbit_init(&o, p, 0, 1, 0, -0.5, 0.1, 2.0, 0);
    for (int i = 0; i < 3000; i++)
        orbit_advance(&o, 0);
    int hits = 0;
    struct map_state first = o.st;
    int back = -1;
    for (int i = 0; i < a->cyc.q; i++) {
        hits += cycle_distance(&a->cyc, &o.st) < 1e-12;
        orbit_advance(&o, 0);
        if (back < 0 && cycle_state_distance(&o.st, &first) < 1e-12)
            back = i + 1;
    }
    CHECK_INT(hits, a->cyc.q);
    CHECK_INT(back, a->cyc.q);
    /* the basin of the attractor: classified fast, every cell */
    int slow = 0;
    for (int i = 0; i < 200; i++) {
        int used = 0;
        int k = attr_classify_ic(&s, -0.5, -3 + 6 * (i % 20) / 19.0, MODEL_TWO_PI * (i / 20) / 10.0,
                                 cfg.max_impacts, &used, 0, 0);
        CHECK_INT(k, 0);
        slow += used > 500;
    }
    CHECK_INT(slow, 0);
    /* the hop tracker: a noiseless orbit on it is one stay on A */
    struct hop_tracker t;
    struct hop_rule rule = {HOP_DEFAULT_TOL, HOP_DEFAULT_CONFIRM};
    CHECK(hop_init(&t, &rule, s.n) == 0);
    for (int i = 0; i < 2000; i++) {
        orbit_advance(&o, 0);
        hop_feed_state(&t, &s, &o.st);
    }
    struct hop_stats hs;
    hop_summary(&t, 0, &hs);
    CHECK_INT(hs.current, 0);
    CHECK(hs.time_fraction[0] > 0.99);
}

TEST(sticking_attractor_found_alpha_2_5)
{
    check_sticking_attractor(&STICK_A);
}

TEST(sticking_attractor_found_alpha_3)
{
    /* 35 impacts per period: longer than the default qmax of detection */
    check_sticking_attractor(&STICK_B);
}

TEST(sticking_lyapunov_sum_matches_identity_with_sticking_term)
{
    /* the exponents leave the sticking steps out; the identity value with
     * its sticking term agrees with their sum up to the boundary term */
    const struct model_params *ps[2] = {&STICK_A, &STICK_B};
    for (int k = 0; k < 2; k++) {
        struct orbit o;
        orbit_init(&o, ps[k], 0.01, 3, 0, -0.5, 0.5, 1.0, 1);
        for (int i = 0; i < 1000; i++)
            orbit_advance(&o, 0);
        lyap_init(&o.lyap);
        int n = 200000;
        for (int i = 0; i < n; i++)
            orbit_advance(&o, 0);
        double l[2];
        lyap_exponents(&o.lyap, l);
        double id = lyap_identity(&o.lyap, ps[k]->r, ps[k]->beta);
        double plain = 2 * log(ps[k]->r) - ps[k]->beta * lyap_mean_delta(&o.lyap);
        CHECK(o.lyap.singular > 1000);
        /* boundary term: ln of a speed ratio (1e-6 .. 10) over N */
        CHECK_MSG(fabs(l[0] + l[1] - id) < 20.0 / n, "set %d: sum %.10g identity %.10g", k,
                  l[0] + l[1], id);
        CHECK(fabs(l[0] + l[1] - plain) > 0.1); /* the plain form does not apply */
    }
}

/* ---- refined cycles to the last bits ------------------------------------- */

TEST(cycle_points_repeat_to_a_few_ulps)
{
    /* rattle attractors --alpha 0.8 --beta 0.2 --gamma 0.15 --r 0.6: orbit
     * B, multiplier 0.944, had points off by 6e-11.  Reference: the
     * attracting cycle as a long forward iteration converges to it
     * (0.944^3000 ~ 1e-75), independent of Newton. */
    struct model_params p = {.alpha = 0.8, .beta = 0.2, .gamma = 0.15, .r = 0.6};
    static struct attr_set s;
    struct attr_config cfg = attr_default_config();
    cfg.samples = 200;
    CHECK(attr_find(&p, &cfg, &s) == 0);
    int checked = 0;
    for (int i = 0; i < s.n; i++) {
        if (s.a[i].kind != ATTR_PERIODIC)
            continue;
        const struct cycle *c = &s.a[i].cyc;
        /* q steps from each point come back to it to a few ulps */
        for (int k = 0; k < c->q; k++) {
            struct map_state x = c->pts[k], y;
            struct map_step_info info;
            for (int j = 0; j < c->q; j++) {
                map_step(&p, p.alpha, &x, &y, &info);
                x = y;
            }
            /* 16 ulps of the map's scale (terms of size ~1, q steps) */
            CHECK_MSG(fabs(x.v - c->pts[k].v) <= 16 * 2.2e-16 * fmax(1, fabs(x.v)) &&
                          fabs(x.phase - c->pts[k].phase) <= 16 * 8.9e-16,
                      "attractor %s point %d: returns off by %.3g in v, %.3g in phase", s.a[i].label,
                      k, x.v - c->pts[k].v, x.phase - c->pts[k].phase);
        }
        /* and the forward limit from a point near it is that cycle */
        struct map_state x = c->pts[0], y;
        x.v *= 1 + 1e-4;
        struct map_step_info info;
        for (int j = 0; j < 3000 * c->q; j++) {
            map_step(&p, p.alpha, &x, &y, &info);
            x = y;
        }
        /* the computed map is exact only to its rounding: B's phase
         * rounding (up to 1.4e-14 at one of its points, the scatter of
         * F(x + j h) about a line) is amplified by 1/(1 - 0.944) ~ 18 on
         * the way to the limit, which scatters up to 1.0e-13 over starting
         * points (for the finder of 9439a8b as for today's) */
        double d = cycle_distance(c, &x);
        CHECK_MSG(d < 2.5e-13, "attractor %s: the forward limit is %.3g from the refined cycle",
                  s.a[i].label, d);
        checked++;
    }
    CHECK(checked >= 2);
}

TEST(sticking_attractor_found_with_71_impacts_per_period)
{
    /* a long chatter (r = 0.85): 71 impacts per period, more than any
     * detection window; it was reported "chaotic" (lambda1 +0.017) */
    struct model_params p = {.alpha = 4, .beta = 0.3, .gamma = 2.4, .r = 0.85};
    check_sticking_attractor(&p);
}
