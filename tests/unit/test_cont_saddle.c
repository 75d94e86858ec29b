/* test_cont_saddle.c: the escape-rate estimator on open linear maps with a
 * closed-form rate, the crisis power-law fit on exact data, the
 * Kantz-Grassberger formula against Kaplan-Yorke, box counting on sets of
 * known dimension, and the saddle's exponents against the area identity. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "rng.h"
#include "saddle.h"
#include "saddlejob.h"
#include "testlib.h"

/* Lifetimes of x -> b x mod 1 with the hole [h0, h1): for x0 uniform the
 * survival is exactly (1 - (h1 - h0))^t, so kappa = -ln(1 - (h1 - h0)). */
static void open_map_lifetimes(int b, double h0, double h1, int n, int cap, int *T,
                               unsigned char *cens)
{
    struct rng g;
    rng_seed(&g, 11, (uint64_t)b);
    for (int i = 0; i < n; i++) {
        double x = rng_uniform(&g);
        int t = 0;
        while (!(x >= h0 && x < h1) && t < cap) {
            x = b * x;
            x -= floor(x);
            /* re-randomise the lowest bits the multiplication has pushed out */
            x += (rng_uniform(&g) - 0.5) * 1e-12;
            x -= floor(x);
            t++;
        }
        T[i] = t;
        cens[i] = t >= cap;
    }
}

TEST(saddle_escape_rate_of_linear_open_maps)
{
    const int n = 200000;
    int *T = malloc(sizeof *T * n);
    unsigned char *c = malloc((size_t)n);
    struct { int b; double h0, h1; int cap, t0; } cases[] = {
        {3, 1.0 / 3, 2.0 / 3, 1000, 0},   /* kappa = ln 1.5 */
        {3, 1.0 / 3, 2.0 / 3, 1000, 5},   /* the tail alone */
        {3, 1.0 / 3, 2.0 / 3, 4, 0},      /* heavy censoring */
        {5, 0.2, 0.6, 1000, 3},           /* kappa = ln(5/3) */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        open_map_lifetimes(cases[k].b, cases[k].h0, cases[k].h1, n, cases[k].cap, T, c);
        struct saddle_escape e;
        CHECK(saddle_escape_fit(T, c, n, cases[k].t0, &e) == 0);
        double want = -log(1 - (cases[k].h1 - cases[k].h0));
        CHECK_MSG(fabs(e.kappa - want) < 4 * e.kappa_err,
                  "case %zu: kappa %.6f +- %.6f, exact %.6f", k, e.kappa, e.kappa_err, want);
        CHECK(e.kappa_err < 0.01);
        if (cases[k].cap == 4)
            CHECK(e.censored > 0);
    }
    /* nothing escaped past t0: refused */
    for (int i = 0; i < 10; i++) {
        T[i] = 3;
        c[i] = 0;
    }
    struct saddle_escape e;
    CHECK(saddle_escape_fit(T, c, 10, 5, &e) == -1);
    free(T);
    free(c);
}

TEST(saddle_power_fit_recovers_an_exact_law)
{
    double a[8], tau[8], err[8];
    /* above a_c */
    for (int i = 0; i < 8; i++) {
        double eps = 1e-7 * pow(10, i * 0.5);
        a[i] = 1.5 + eps;
        tau[i] = 3.0 * pow(eps, -0.5);
        err[i] = 0.01 * tau[i];
    }
    struct saddle_power f;
    CHECK(saddle_power_fit(a, tau, err, 8, 1.49, a[0] - 1e-12, &f) == 0);
    CHECK_NEAR(f.ac, 1.5, 1e-12);
    CHECK_NEAR(f.g, 0.5, 1e-6);
    CHECK_NEAR(exp(f.lnC), 3.0, 1e-5);
    CHECK(f.ac_err > 0 && f.ac_err < 1e-7);
    /* below a_c */
    for (int i = 0; i < 8; i++) {
        double eps = 1e-6 * pow(10, i * 0.4);
        a[i] = 2.0 - eps;
        tau[i] = 0.7 * pow(eps, -1.25);
        err[i] = 0.02 * tau[i];
    }
    CHECK(saddle_power_fit(a, tau, err, 8, a[0] + 1e-12, 2.1, &f) == 0);
    CHECK_NEAR(f.ac, 2.0, 1e-11);
    CHECK_NEAR(f.g, 1.25, 1e-6);
    CHECK(saddle_power_fit(a, tau, err, 2, a[0] + 1e-12, 2.1, &f) == -1);
}

TEST(saddle_kantz_grassberger_limits)
{
    /* kappa = 0: an attractor, D1 = the Kaplan-Yorke dimension 1 + l1/|l2| */
    double du, ds;
    CHECK_NEAR(saddle_kg_dimension(0.4, -0.8, 0, &du, &ds), 1.5, 1e-15);
    CHECK_NEAR(du, 1.0, 1e-15);
    /* kappa = lambda1: nothing is left, D1 = 0 */
    CHECK_NEAR(saddle_kg_dimension(0.4, -0.8, 0.4, 0, 0), 0.0, 1e-15);
    CHECK(isnan(saddle_kg_dimension(-0.1, -0.8, 0.01, 0, 0)));
}

TEST(saddle_box_counting_dimension)
{
    const int n = 200000;
    struct map_state *pts = calloc((size_t)n, sizeof *pts);
    struct rng g;
    rng_seed(&g, 3, 0);
    double eps[4] = {0.1, 0.05, 0.025, 0.0125};
    /* a segment: D = 1 */
    for (int i = 0; i < n; i++) {
        double u = rng_uniform(&g);
        pts[i].v = 0.1 + 2 * u;
        pts[i].phase = 1 + 3 * u;
    }
    double err;
    double D = saddle_info_dimension(pts, n, eps, 4, &err);
    CHECK_NEAR(D, 1.0, 0.03);
    /* a square on both walls (v of both signs): D = 2 */
    for (int i = 0; i < n; i++) {
        pts[i].v = -2 + 4 * rng_uniform(&g);
        pts[i].phase = 3.2 * rng_uniform(&g);
    }
    D = saddle_info_dimension(pts, n, eps, 4, &err);
    CHECK_NEAR(D, 2.0, 0.05);
    free(pts);
}

/* The saddle between A and B at the paper's alpha: escape happens, and the
 * exponents over the saddle windows satisfy the area identity
 * lambda1 + lambda2 = 2 ln r - beta <Delta> (MODEL.md) up to the boundary
 * term of each window, and lambda1 > 0 > lambda2. */
TEST_THREADS(saddle_windows_satisfy_the_area_identity)
{
    struct model_params p = model_paper_params();
    static struct attr_set set;
    struct attr_config ac = attr_default_config();
    CHECK(attr_find(&p, &ac, &set) == 0);
    struct saddle_target tg[2];
    int ntg = 0;
    for (int i = 0; i < set.n && ntg < 2; i++)
        if (set.a[i].kind == ATTR_PERIODIC) {
            tg[ntg].q = set.a[i].cyc.q;
            memcpy(tg[ntg].pts, set.a[i].cyc.pts, sizeof tg[ntg].pts);
            ntg++;
        }
    CHECK_INT(ntg, 2);
    struct saddle_job j;
    memset(&j, 0, sizeof j);
    j.p = p;
    j.tg = tg;
    j.ntg = ntg;
    j.cfg = saddle_default_config();
    j.samples = 400;
    j.seed = 5;
    j.s0 = -0.5;
    j.vmin = -3;
    j.vmax = 3;
    CHECK(saddle_job_run(&j, 2, 0, 0) == 0);
    double lam[2], md;
    long long w;
    saddle_job_exponents(&j, lam, &w, &md);
    CHECK(w > 10000);
    CHECK(lam[0] > 0.2 && lam[1] < -0.3);
    CHECK_NEAR(lam[0] + lam[1], 2 * log(p.r) - p.beta * md, 2e-3);
    int cap[2] = {0, 0};
    for (int i = 0; i < j.samples; i++) {
        CHECK(!j.censored[i]);
        if (j.target[i] >= 0 && j.target[i] < 2)
            cap[j.target[i]]++;
    }
    CHECK(cap[0] > 0 && cap[1] > 0);
    saddle_job_free(&j);
}
