/* test_trap.c: the certified trapping neighbourhoods (trap.h) and the early
 * labels they give (attr.h).  Independent checks: the neighbourhoods are
 * sampled densely and every sample is iterated by the finder itself (not
 * by the interval bounds that certified it); the early labels are
 * compared with the full rule (the same classification without the
 * neighbourhoods) cell by cell. */
#include <math.h>
#include <string.h>

#include "attr.h"
#include "fixtures.h"
#include "testlib.h"
#include "trap.h"

/* The norm y of x about cycle point j (trap.h), with the phase difference
 * taken mod 2 pi. */
static double y_norm(const struct trap *t, const struct cycle *c, int j, const struct map_state *x)
{
    double dv = x->v - c->pts[j].v, dp = x->phase - c->pts[j].phase;
    dp -= MODEL_TWO_PI * nearbyint(dp / MODEL_TWO_PI);
    double y0 = t->tinv[j][0][0] * dv + t->tinv[j][0][1] * dp;
    double y1 = t->tinv[j][1][0] * dv + t->tinv[j][1][1] * dp;
    return sqrt(y0 * y0 + y1 * y1);
}

/* The state x_j + S y at radius rho, angle th (S = T^{-1} inverted). */
static struct map_state at_y(const struct trap *t, const struct cycle *c, int j, double rho,
                             double th)
{
    const double(*a)[2] = t->tinv[j];
    double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    double y0 = rho * cos(th), y1 = rho * sin(th);
    struct map_state x = c->pts[j];
    x.v += (a[1][1] * y0 - a[0][1] * y1) / det;
    x.phase = model_reduce_phase(x.phase + (-a[1][0] * y0 + a[0][0] * y1) / det, 0);
    return x;
}

/* Dense check of neighbourhood j at radius scale * r_j: samples on 8
 * circles (the outermost at TRAP_TEST_FRAC of the radius) x 180 angles,
 * each flown one period by map_step.  Returns the samples whose image
 * is not within kappa |y| + 1e-9 (the certificate's claim), or -1 if a
 * step fails. */
static int dense_violations(const struct model_params *p, const struct attractor *a, int j,
                            double scale, double *worst_ratio)
{
    const struct trap *t = &a->trap;
    const struct cycle *c = &a->cyc;
    int bad = 0;
    *worst_ratio = 0;
    for (int ir = 1; ir <= 8; ir++) {
        double rho = scale * t->r[j] * TRAP_TEST_FRAC * ir / 8.0;
        for (int ia = 0; ia < 180; ia++) {
            struct map_state x = at_y(t, c, j, rho, ia * MODEL_TWO_PI / 180);
            double y = y_norm(t, c, j, &x);
            for (int i = 0; i < c->q; i++) {
                struct map_state nx;
                struct map_step_info info;
                if (map_step(p, p->alpha, &x, &nx, &info) != MAP_OK)
                    return -1;
                x = nx;
            }
            x.periods = 0;
            double y1 = y_norm(t, c, j, &x);
            if (y1 / y > *worst_ratio)
                *worst_ratio = y1 / y;
            bad += !(y1 <= t->kappa[j] * y + 1e-9);
        }
    }
    return bad;
}

TEST(trap_paper_attractors_certified)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 2);
    for (int i = 0; i < 2; i++) {
        const struct attractor *a = &set->a[i];
        REQUIRE(a->kind == ATTR_PERIODIC && a->cyc.q == 5);
        CHECK(a->trap.q == 5);
        for (int j = 0; j < a->trap.q; j++) {
            /* every point has one, contracting below the Floquet bound's
             * slack and above the multipliers' modulus (|mu| = 0.565) */
            CHECK_MSG(a->trap.r[j] >= 1e-3, "%s point %d: r = %g", a->label, j, a->trap.r[j]);
            double mu = exp(5 * a->cyc.lyap[0]);
            CHECK(a->trap.kappa[j] > mu && a->trap.kappa[j] <= TRAP_KAPPA_MAX);
            CHECK(a->trap.confirm[j] > a->cyc.q && a->trap.confirm[j] < 20000);
        }
    }
}

/* Invariance and contraction, sampled: each neighbourhood maps into
 * itself, by at least the certified factor, as the finder computes it. */
TEST(trap_dense_samples_contract)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 2);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < set->a[i].trap.q; j++) {
            if (!(set->a[i].trap.r[j] > 0))
                continue;
            double worst;
            int bad = dense_violations(&set->p, &set->a[i], j, 1.0, &worst);
            CHECK_MSG(bad == 0, "%s point %d: %d of 1440 samples not contracted (worst %g)",
                      set->a[i].label, j, bad, worst);
            CHECK(worst < 1.0);
        }
}

/* The dense check is not vacuous: far outside the certified radius the
 * same check finds samples that are not contracted by kappa. */
TEST(trap_dense_check_finds_uncertified_region)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 1);
    const struct attractor *a = &set->a[0];
    REQUIRE(a->trap.q > 0 && a->trap.r[0] > 0);
    double worst;
    int bad = dense_violations(&set->p, a, 0, 0.15 / a->trap.r[0], &worst);
    CHECK_MSG(bad > 0, "radius 0.15: no violation (worst ratio %g)", worst);
}

/* Every sample of a neighbourhood is labelled by the full rule (no
 * neighbourhoods) as the cycle's attractor, within trap.confirm impacts. */
TEST(trap_samples_confirmed_within_bound)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 2);
    static struct attr_set plain;
    plain = *set;
    for (int i = 0; i < plain.n; i++)
        plain.a[i].trap.q = 0;
    for (int i = 0; i < 2; i++) {
        const struct attractor *a = &set->a[i];
        for (int j = 0; j < a->trap.q; j++) {
            int wrong = 0, late = 0;
            for (int ia = 0; ia < 64; ia++) {
                double rho = a->trap.r[j] * TRAP_TEST_FRAC;
                struct map_state x = at_y(&a->trap, &a->cyc, j, rho, ia * MODEL_TWO_PI / 64);
                int used = 0;
                int k = attr_classify_state(&plain, &x, 20000, &used, 0, 0);
                wrong += k != i;
                late += used > a->trap.confirm[j];
            }
            CHECK_MSG(wrong == 0 && late == 0, "%s point %d: %d wrong, %d later than %d",
                      a->label, j, wrong, late, a->trap.confirm[j]);
        }
    }
}

/* The early labels are the full rule's: a grid of initial conditions
 * labelled with and without the neighbourhoods, cell by cell. */
static void grid_same_labels(const struct attr_set *set, int n, int *early)
{
    static struct attr_set plain;
    plain = *set;
    for (int i = 0; i < plain.n; i++)
        plain.a[i].trap.q = 0;
    int differ = 0;
    long long with = 0, without = 0;
    *early = 0;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) {
            double v0 = -3 + 6 * (a + 0.5) / n, tau0 = MODEL_TWO_PI * (b + 0.5) / n;
            int u1 = 0, u2 = 0;
            int k1 = attr_classify_ic(set, -0.5, v0, tau0, 20000, &u1, 0, 0);
            int k2 = attr_classify_ic(&plain, -0.5, v0, tau0, 20000, &u2, 0, 0);
            differ += k1 != k2;
            *early += u1 < u2;
            with += u1;
            without += u2;
            CHECK(u1 <= u2);
        }
    CHECK_MSG(differ == 0, "%d of %d cells labelled differently", differ, n * n);
    CHECK(with < without);
}

TEST(trap_grid_labels_identical_paper)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 2);
    int early;
    grid_same_labels(set, 48, &early);
    CHECK(early > 48 * 48 / 2); /* most cells stop early */
}

/* After the crisis (alpha 1.97, A alone, long chaotic transients). */
TEST(trap_grid_labels_identical_after_crisis)
{
    static struct attr_set set;
    struct model_params p = model_paper_params();
    p.alpha = 1.97;
    struct attr_config cfg = attr_default_config();
    cfg.samples = 100;
    REQUIRE(attr_find(&p, &cfg, &set) == 0);
    REQUIRE(set.n >= 1 && set.a[0].kind == ATTR_PERIODIC);
    CHECK(set.a[0].trap.q > 0);
    int early;
    grid_same_labels(&set, 24, &early);
    CHECK(early > 0);
}

/* No neighbourhood where none can be certified: an unstable or sticking
 * cycle, or a bad tolerance. */
TEST(trap_refuses_bad_cycles)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 1);
    struct trap t;
    static struct cycle c;
    c = set->a[0].cyc;
    c.stable = 0;
    CHECK(trap_build(&set->p, &c, 1e-5, 0, 0, &t) == 0 && t.q == 0);
    c = set->a[0].cyc;
    c.sticking = 1;
    CHECK(trap_build(&set->p, &c, 1e-5, 0, 0, &t) == 0 && t.q == 0);
    c = set->a[0].cyc;
    CHECK(trap_build(&set->p, &c, 0.0, 0, 0, &t) == 0 && t.q == 0);
    /* a state far from the cycle is in none */
    struct map_state far = c.pts[0];
    far.v += 0.5;
    CHECK(trap_find(&set->a[0].trap, &c, &far) == -1);
    /* another attractor's point inside the way: refused there */
    CHECK(trap_build(&set->p, &c, 1e-5, &c.pts[1], 1, &t) < c.q);
}
