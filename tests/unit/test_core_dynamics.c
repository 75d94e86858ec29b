/* Tests of the Jacobian, the Lyapunov spectrum, noise determinism, cycles
 * and attractors (map.h, lyap.h, orbit.h, cycle.h, attr.h). */
#include "testlib.h"

#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "cycle.h"
#include "fixtures.h"
#include "jobs.h"
#include "lyap.h"
#include "map.h"
#include "orbit.h"
#include "rng.h"

/* Pre-impact states along an orbit at alpha (after a transient). */
static int orbit_states(double alpha, int transient, int n, struct map_state *out)
{
    struct model_params p = model_paper_params();
    p.alpha = alpha;
    struct orbit o;
    if (orbit_init(&o, &p, 0, 1, 0, -0.5, 0.3, 2.0, 0) != 0)
        return 0;
    for (int i = 0; i < transient; i++)
        orbit_advance(&o, 0);
    for (int i = 0; i < n; i++) {
        if (orbit_advance(&o, 0) != MAP_OK)
            return i;
        out[i] = o.st;
        out[i].periods = 0;
    }
    return n;
}

/* next (v, absolute tau) from a pre-impact state; 0 if the step is OK */
static int step_to(const struct model_params *p, struct map_state x, double *v, double *tau, int *wall)
{
    struct map_state nx;
    struct map_step_info info;
    x.periods = 0;
    if (map_step(p, p->alpha, &x, &nx, &info) != MAP_OK)
        return -1;
    *v = nx.v;
    *tau = map_tau(&nx);
    *wall = nx.s > -0.5 ? 0 : -1;
    return 0;
}

TEST(jacobian_matches_central_differences)
{
    struct model_params p = model_paper_params();
    p.alpha = 1.95;
    enum { N = 400 };
    struct map_state xs[N];
    int n = orbit_states(p.alpha, 500, N, xs);
    CHECK_INT(n, N);
    int compared = 0, bad = 0;
    const double h = 1e-6;
    for (int i = 0; i < n; i++) {
        struct map_state x = xs[i], nx;
        struct map_step_info info;
        map_step(&p, p.alpha, &x, &nx, &info);
        double J[2][2];
        if (map_jacobian(&p, p.alpha, &x, &nx, &info, J) != 0)
            continue;
        /* skip near-grazing arrivals, where the map is not smooth at scale h */
        if (fabs(nx.v) < 0.05)
            continue;
        double vp = 0, tp = 0, vm = 0, tm = 0;
        int wp = 0, wm = 0, w0 = nx.s > -0.5 ? 0 : -1, ok = 1;
        double fd[2][2];
        for (int c = 0; c < 2; c++) {
            struct map_state a = x, b = x;
            if (c == 0) {
                a.v += h;
                b.v -= h;
            } else {
                a.phase += h;
                b.phase -= h;
            }
            ok &= step_to(&p, a, &vp, &tp, &wp) == 0 && step_to(&p, b, &vm, &tm, &wm) == 0 &&
                  wp == w0 && wm == w0;
            fd[0][c] = (vp - vm) / (2 * h);
            fd[1][c] = (tp - tm) / (2 * h);
        }
        if (!ok)
            continue;
        compared++;
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++) {
                double scale = fmax(1.0, fabs(J[r][c]));
                if (!(fabs(fd[r][c] - J[r][c]) < 1e-5 * scale)) {
                    if (bad < 5)
                        printf("    state %d J[%d][%d] analytic %.10g fd %.10g\n", i, r, c, J[r][c], fd[r][c]);
                    bad++;
                }
            }
    }
    CHECK(compared > 300);
    CHECK_INT(bad, 0);
}

TEST(jacobian_determinant_identity_each_impact)
{
    /* |det J_n| = r^2 e^{-beta Delta} |v_n| / |v_{n+1}| (MODEL.md); in the
     * coordinates (v, tau) the signed determinant is r^2 E v_n / v_{n+1},
     * negative when the impact changes walls */
    struct model_params p = model_paper_params();
    double alphas[] = {1.6, 1.95, 1.985, 2.4};
    int checked = 0;
    for (int a = 0; a < 4; a++) {
        p.alpha = alphas[a];
        enum { N = 300 };
        struct map_state xs[N];
        int n = orbit_states(p.alpha, 100, N, xs);
        for (int i = 0; i < n; i++) {
            struct map_state nx;
            struct map_step_info info;
            map_step(&p, p.alpha, &xs[i], &nx, &info);
            double J[2][2];
            if (map_jacobian(&p, p.alpha, &xs[i], &nx, &info, J) != 0)
                continue;
            double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
            double expect = p.r * p.r * exp(-p.beta * info.delta) * xs[i].v / nx.v;
            if (!(fabs(det - expect) <= 1e-9 * fabs(expect)) && test_case_failures() > 5)
                continue; /* enough said */
            CHECK_MSG(fabs(det - expect) <= 1e-9 * fabs(expect),
                      "alpha %.3f impact %d: det %.15g, identity %.15g", p.alpha, i, det, expect);
            checked++;
        }
    }
    CHECK(checked > 1000);
}

static void run_lyap(double alpha, int transient, int n, double l[2], double *identity)
{
    struct model_params p = model_paper_params();
    p.alpha = alpha;
    struct orbit o;
    orbit_init(&o, &p, 0, 1, 0, -0.5, 0.3, 2.0, 1);
    for (int i = 0; i < transient; i++)
        orbit_advance(&o, 0);
    lyap_init(&o.lyap);
    for (int i = 0; i < n; i++)
        orbit_advance(&o, 0);
    lyap_exponents(&o.lyap, l);
    *identity = 2 * log(p.r) - p.beta * lyap_mean_delta(&o.lyap);
}

TEST(lyapunov_sum_matches_area_identity_chaotic)
{
    double l[2], id;
    int n = 200000;
    run_lyap(1.95, 2000, n, l, &id);
    /* the identity telescopes up to (ln|v_0| - ln|v_N|)/N */
    CHECK_MSG(fabs(l[0] + l[1] - id) < 50.0 / n, "sum %.10g identity %.10g", l[0] + l[1], id);
    CHECK_MSG(l[0] > 0.1, "alpha 1.95 should be chaotic: lambda1 %.5g", l[0]);
    CHECK(l[1] < 0);
}

TEST(lyapunov_of_stable_focus_is_half_the_sum)
{
    /* A at 1.985 has a complex pair of multipliers: lambda1 = lambda2 */
    double l[2], id;
    run_lyap(1.985, 5000, 100000, l, &id);
    CHECK(l[0] < 0 && l[1] < 0);
    CHECK_NEAR(l[0], 0.5 * id, 2e-3);
    CHECK_NEAR(l[1], 0.5 * id, 2e-3);
}

TEST(noise_same_seed_same_trajectory_bit_for_bit)
{
    struct model_params p = model_paper_params();
    struct orbit a, b, c;
    orbit_init(&a, &p, 0.02, 77, 3, -0.5, 0.3, 2.0, 0);
    orbit_init(&b, &p, 0.02, 77, 3, -0.5, 0.3, 2.0, 0);
    orbit_init(&c, &p, 0.02, 78, 3, -0.5, 0.3, 2.0, 0);
    int same = 1, differs = 0;
    for (int i = 0; i < 20000; i++) {
        struct orbit_impact x, y, z;
        orbit_advance(&a, &x);
        orbit_advance(&b, &y);
        orbit_advance(&c, &z);
        if (memcmp(&x.tau, &y.tau, sizeof x.tau) || memcmp(&x.v, &y.v, sizeof x.v) ||
            x.alpha_eff != y.alpha_eff)
            same = 0;
        if (x.tau != z.tau)
            differs = 1;
    }
    CHECK(same);
    CHECK(differs);
}

TEST(noise_draws_are_uniform_on_open_interval)
{
    struct rng g;
    rng_seed(&g, 5, 0);
    double sum = 0, sum2 = 0, lo = 1, hi = -1;
    int n = 1000000;
    for (int i = 0; i < n; i++) {
        double x = rng_symmetric(&g);
        sum += x;
        sum2 += x * x;
        lo = fmin(lo, x);
        hi = fmax(hi, x);
    }
    CHECK(lo > -1 && hi < 1);
    /* mean 0 (sd 1/sqrt(3n)), variance 1/3 (sd ~ sqrt(4/45/n)) */
    CHECK_NEAR(sum / n, 0, 5 / sqrt(3.0 * n));
    CHECK_NEAR(sum2 / n, 1.0 / 3, 5 * sqrt(4.0 / 45 / n));
}

TEST(rng_xoshiro_known_answer)
{
    /* xoshiro256** output = rotl(s1 * 5, 7) * 9: from the state {1,2,3,4}
     * the first output is rotl(10, 7) * 9 = 1280 * 9 = 11520; the state then
     * becomes (by the update rule, worked by hand) s = {7, 0, 262146, 211106232532992},
     * whose output is rotl(0 * 5, 7) * 9 = 0. */
    struct rng g = {{1, 2, 3, 4}};
    CHECK(rng_next(&g) == 11520u);
    CHECK(g.s[0] == 7 && g.s[1] == 0 && g.s[2] == 262146u && g.s[3] == 211106232532992ull);
    CHECK(rng_next(&g) == 0u);
}

struct par_ctx {
    double *out;
};

static void par_item(void *ctx, uint64_t i, int worker)
{
    struct par_ctx *c = ctx;
    struct model_params p = model_paper_params();
    struct orbit o;
    orbit_init(&o, &p, 0.01, 9, i, -0.5, 0.3, 2.0, 0);
    struct orbit_impact im = {0};
    for (int k = 0; k < 2000; k++)
        orbit_advance(&o, &im);
    c->out[i] = im.tau + im.v;
}

TEST_THREADS(thread_count_does_not_change_results)
{
    enum { M = 24 };
    double one[M], two[M];
    struct par_ctx a = {one}, b = {two};
    CHECK(jobs_parallel_for(M, 1, par_item, &a, 0, 0) == 0);
    CHECK(jobs_parallel_for(M, 2, par_item, &b, 0, 0) == 0);
    CHECK(memcmp(one, two, sizeof one) == 0);
}

TEST(attractors_at_paper_parameters_are_A_and_B)
{
    struct model_params p = model_paper_params();
    struct attr_config cfg = attr_default_config();
    cfg.samples = 200;
    struct attr_set s;
    CHECK(attr_find(&p, &cfg, &s) == 0);
    CHECK_INT(s.n, 2);
    if (s.n != 2)
        return;
    double total = 0;
    for (int i = 0; i < 2; i++) {
        const struct attractor *a = &s.a[i];
        CHECK_INT(a->kind, ATTR_PERIODIC);
        CHECK_INT(a->cyc.q, 5);
        CHECK_INT(a->cyc.m, 1);
        CHECK(a->cyc.stable);
        CHECK(a->lyap[0] < 0 && a->lyap[1] < 0);
        /* identity for a cycle: l1 + l2 = 2 ln r - beta 2 pi m / q */
        CHECK_NEAR(a->lyap[0] + a->lyap[1], 2 * log(p.r) - p.beta * MODEL_TWO_PI / 5, 1e-9);
        total += a->fraction;
    }
    CHECK_NEAR(total + s.unresolved_fraction, 1.0, 1e-12);
    CHECK(strcmp(s.a[0].label, "A") == 0 && strcmp(s.a[1].label, "B") == 0);
    /* the rule: A has three impacts per period on s = -1, B two */
    CHECK_INT(attr_lower_wall_count(&s.a[0].cyc), 3);
    CHECK_INT(attr_lower_wall_count(&s.a[1].cyc), 2);
}

TEST(attractor_A_is_the_orbit_born_after_the_crisis)
{
    /* Independent check of the labelling rule by continuation: at alpha =
     * 1.965 (just past the boundary crisis near 1.96) one period-1 orbit is
     * all there is; follow it by Newton in steps of 0.001 up to 1.985 and it
     * must be the attractor the rule names A. */
    struct model_params p = model_paper_params();
    p.alpha = 1.965;
    struct attr_config cfg = attr_default_config();
    cfg.samples = 60;
    struct attr_set s0;
    CHECK(attr_find(&p, &cfg, &s0) == 0);
    CHECK_INT(s0.n, 1);
    if (s0.n != 1)
        return;
    CHECK_INT(s0.a[0].cyc.q, 5);
    struct cycle c = s0.a[0].cyc;
    for (int k = 1; k <= 20; k++) {
        p.alpha = 1.965 + 0.001 * k;
        struct cycle next;
        CHECK(cycle_refine(&p, &c.pts[0], 5, &next) == 0);
        c = next;
    }
    struct attr_set s1;
    p.alpha = 1.985;
    cfg.samples = 100;
    CHECK(attr_find(&p, &cfg, &s1) == 0);
    int ia = attr_by_label(&s1, "A"), ib = attr_by_label(&s1, "B");
    CHECK(ia >= 0 && ib >= 0);
    if (ia < 0 || ib < 0)
        return;
    CHECK_MSG(cycle_distance(&s1.a[ia].cyc, &c.pts[0]) < 1e-8, "continued orbit is not A");
    CHECK(cycle_distance(&s1.a[ib].cyc, &c.pts[0]) > 1e-3);
}

TEST(floquet_multipliers_match_finite_difference_return_map)
{
    struct model_params p = model_paper_params();
    struct attr_config cfg = attr_default_config();
    cfg.samples = 50;
    struct attr_set s;
    attr_find(&p, &cfg, &s);
    for (int i = 0; i < s.n; i++) {
        const struct cycle *c = &s.a[i].cyc;
        double h = 1e-7, M[2][2];
        for (int col = 0; col < 2; col++) {
            double vals[2][2];
            for (int sg = 0; sg < 2; sg++) {
                struct map_state x = c->pts[0], nx;
                struct map_step_info info;
                double d = sg ? -h : h;
                if (col == 0)
                    x.v += d;
                else
                    x.phase += d;
                for (int k = 0; k < c->q; k++) {
                    map_step(&p, p.alpha, &x, &nx, &info);
                    x = nx;
                }
                vals[sg][0] = x.v;
                vals[sg][1] = map_tau(&x); /* absolute tau after q impacts */
            }
            M[0][col] = (vals[0][0] - vals[1][0]) / (2 * h);
            M[1][col] = (vals[0][1] - vals[1][1]) / (2 * h);
        }
        /* eigenvalues of the FD return-map Jacobian in (v, tau) */
        double tr = M[0][0] + M[1][1], det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
        CHECK_NEAR(tr, c->mu_re[0] + c->mu_re[1], 1e-5);
        double prod = c->mu_re[0] * c->mu_re[1] - c->mu_im[0] * c->mu_im[1];
        CHECK_NEAR(det, prod, 1e-5);
    }
}

TEST(labels_of_cycle_points)
{
    struct model_params p = model_paper_params();
    struct attr_config cfg = attr_default_config();
    cfg.samples = 100;
    struct attr_set s;
    attr_find(&p, &cfg, &s);
    for (int i = 0; i < s.n; i++)
        for (int k = 0; k < s.a[i].cyc.q; k++) {
            const struct map_state *x = &s.a[i].cyc.pts[k];
            CHECK_INT(attr_proximity(&s, x, 1e-6), i);
            CHECK_INT(attr_classify_state(&s, x, 1000, 0, 0, 0), i);
        }
    /* a state far from both cycles has no proximity label */
    struct map_state far = {.phase = 0.1, .s = 0, .v = 2.9};
    CHECK_INT(attr_proximity(&s, &far, 1e-3), -1);
}

TEST(cycle_reported_with_its_least_period)
{
    /* refining A as a 10-impact cycle (two turns) must give back q = 5 */
    struct model_params p = model_paper_params();
    struct attr_config cfg = attr_default_config();
    cfg.samples = 40;
    struct attr_set s;
    attr_find(&p, &cfg, &s);
    CHECK(s.n >= 1);
    if (s.n < 1)
        return;
    struct cycle c;
    CHECK(cycle_refine(&p, &s.a[0].cyc.pts[0], 10, &c) == 0);
    CHECK_INT(c.q, 5);
    CHECK_INT(c.m, 1);
    CHECK(cycle_distance(&s.a[0].cyc, &c.pts[0]) < 1e-9);
}

TEST(attractors_do_not_depend_on_a_narrow_sampling_range)
{
    /* sampling only v0 in [0.2, 1.4] must still find A and B with q = 5 and
     * the same labels as over [-3, 3] */
    struct model_params p = model_paper_params();
    struct attr_config wide = attr_default_config(), narrow = attr_default_config();
    wide.samples = 100;
    narrow.samples = 100;
    narrow.vmin = 0.2;
    narrow.vmax = 1.4;
    struct attr_set a, b;
    attr_find(&p, &wide, &a);
    attr_find(&p, &narrow, &b);
    CHECK_INT(a.n, 2);
    CHECK_INT(b.n, 2);
    if (a.n != 2 || b.n != 2)
        return;
    for (int i = 0; i < 2; i++) {
        CHECK_INT(b.a[i].cyc.q, 5);
        CHECK(strcmp(a.a[i].label, b.a[i].label) == 0);
        CHECK(cycle_distance(&a.a[i].cyc, &b.a[i].cyc.pts[0]) < 1e-8);
    }
}

/* cycle_within is its definition, cycle_distance < tol, on states near and
 * far from A's points: both walls, phases across the 2 pi seam, distances
 * around tol. */
TEST(cycle_within_is_cycle_distance_below_tol)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set != 0 && set->n >= 1);
    const struct cycle *c = &set->a[0].cyc;
    struct rng g;
    rng_seed(&g, 5, 0);
    int bad = 0, near = 0;
    const double tol = 0.01;
    for (int i = 0; i < TEST_SAMPLE(100000); i++) {
        struct map_state x = c->pts[i % c->q];
        double scale = i % 3 == 0 ? 3 * tol : i % 3 == 1 ? 0.3 : 4;
        x.v += scale * (2 * rng_uniform(&g) - 1);
        x.phase += scale * (2 * rng_uniform(&g) - 1);
        x.phase = x.phase < 0 ? x.phase + MODEL_TWO_PI
                              : x.phase >= MODEL_TWO_PI ? x.phase - MODEL_TWO_PI : x.phase;
        if (i % 7 == 0)
            x.s = x.s > -0.5 ? -1 : 0; /* the other wall */
        int want = cycle_distance(c, &x) < tol;
        near += want;
        bad += cycle_within(c, &x, tol) != want;
    }
    CHECK_INT(bad, 0);
    CHECK_MSG(near > 100, "only %d states near the cycle", near);
}
