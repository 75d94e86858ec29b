/* test_cont.c: periodic-orbit continuation (cont.h), checked against
 * independent computations: finite differences of the map, direct
 * iteration, a closed-form periodic orbit with a dense sampler of its
 * flight, and the determinant identity of the monodromy matrix. */
#include <math.h>
#include <string.h>

#include "attr.h"
#include "cont.h"
#include "cycle.h"
#include "map.h"
#include "orbit.h"
#include "testlib.h"

/* A or B of the paper at alpha 1.985, solved by cont's Newton. */
static int paper_orbit(const char *label, struct cont_orbit *o)
{
    struct model_params p = model_paper_params();
    static struct attr_set set;
    struct attr_config ac = attr_default_config();
    if (attr_find(&p, &ac, &set) != 0)
        return -1;
    int i = attr_by_label(&set, label);
    if (i < 0)
        return -1;
    return cont_orbit_solve(&p, &set.a[i].cyc.pts[0], set.a[i].cyc.q, o);
}

/* The q-fold map of map_step alone (no derivatives): (v_q, tau_q - tau). */
static int qmap(const struct model_params *p, double v, double tau, int wall, int q,
                double out[2])
{
    struct map_state x = {0}, nx;
    x.v = v;
    x.phase = model_reduce_phase(tau, 0);
    x.s = wall;
    double t0 = x.phase;
    struct map_step_info info;
    for (int i = 0; i < q; i++) {
        if (map_step(p, p->alpha, &x, &nx, &info) != MAP_OK)
            return -1;
        x = nx;
    }
    out[0] = x.v;
    out[1] = map_tau(&x) - t0 + tau;
    return 0;
}

/* Eigenvalues of a 2x2 matrix as (re0, im0, re1, im1), real ones sorted. */
static void eig2(const double M[2][2], double ev[4])
{
    double tr = M[0][0] + M[1][1], det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    double disc = 0.25 * tr * tr - det;
    if (disc >= 0) {
        double a = 0.5 * tr + sqrt(disc), b = 0.5 * tr - sqrt(disc);
        ev[0] = a; ev[1] = 0; ev[2] = b; ev[3] = 0;
    } else {
        ev[0] = ev[2] = 0.5 * tr;
        ev[1] = sqrt(-disc);
        ev[3] = -ev[1];
    }
}

/* The monodromy matrix by central differences of map_step, step h. */
static int fd_monodromy(const struct model_params *p, const struct map_state *x, int q, double h,
                        double M[2][2])
{
    int wall = map_wall_of(x->v);
    double a[2], b[2];
    if (qmap(p, x->v + h, x->phase, wall, q, a) || qmap(p, x->v - h, x->phase, wall, q, b))
        return -1;
    M[0][0] = (a[0] - b[0]) / (2 * h);
    M[1][0] = (a[1] - b[1]) / (2 * h);
    if (qmap(p, x->v, x->phase + h, wall, q, a) || qmap(p, x->v, x->phase - h, wall, q, b))
        return -1;
    M[0][1] = (a[0] - b[0]) / (2 * h);
    M[1][1] = (a[1] - b[1]) / (2 * h);
    return 0;
}

/* Both blocks of the analytic derivative (the monodromy matrix and the
 * parameter column, for each of the four parameters) against central
 * differences of the plain map on A and on B. */
TEST(cont_derivatives_match_finite_differences)
{
    const char *labels[] = {"A", "B"};
    for (int l = 0; l < 2; l++) {
        struct cont_orbit o;
        CHECK(paper_orbit(labels[l], &o) == 0);
        for (int k = 0; k < 4; k++) {
            struct map_state end;
            double M[2][2], dp[2];
            CHECK(cont_return_map(&o.p, (enum cont_param)k, &o.pts[0], o.q, &end, M, dp, 0) ==
                  MAP_OK);
            double Mf[2][2];
            CHECK(fd_monodromy(&o.p, &o.pts[0], o.q, 1e-6, Mf) == 0);
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++)
                    CHECK_NEAR(M[i][j], Mf[i][j], 1e-6 * (1 + fabs(Mf[i][j])));
            const double h = 1e-6;
            struct model_params pp = o.p, pm = o.p;
            double lam = cont_param_get(&o.p, (enum cont_param)k);
            cont_param_set(&pp, (enum cont_param)k, lam + h);
            cont_param_set(&pm, (enum cont_param)k, lam - h);
            double a[2], b[2];
            int wall = map_wall_of(o.pts[0].v);
            CHECK(qmap(&pp, o.pts[0].v, o.pts[0].phase, wall, o.q, a) == 0);
            CHECK(qmap(&pm, o.pts[0].v, o.pts[0].phase, wall, o.q, b) == 0);
            for (int i = 0; i < 2; i++) {
                double fd = (a[i] - b[i]) / (2 * h);
                CHECK_MSG(fabs(dp[i] - fd) <= 1e-5 * (1 + fabs(fd)),
                          "%s, parameter %s, component %d: analytic %.10g, finite difference %.10g",
                          labels[l], cont_param_name((enum cont_param)k), i, dp[i], fd);
            }
        }
    }
}

/* The trajectory from (s0, v0, tau0) at p iterated until a cycle repeats
 * (direct iteration, no Newton): its last state, q; 0 or -1. */
static int settle(const struct model_params *p, double v0, double tau0, int budget,
                  struct map_state *x, int *q)
{
    struct orbit ob;
    if (orbit_init(&ob, p, 0, 1, 0, -0.5, v0, tau0, 0) != 0)
        return -1;
    static struct map_state hist[128];
    int nh = 0;
    for (int k = 0; k < budget; k++) {
        enum map_status st = orbit_advance(&ob, 0);
        if (st != MAP_OK)
            return -1;
        if (nh == 128) {
            memmove(hist, hist + 1, sizeof hist[0] * 127);
            nh--;
        }
        hist[nh++] = ob.st;
        if (nh == 128 && k % 32 == 0) {
            int qq = cycle_detect(hist, nh, 40, 1e-11);
            if (qq > 0) {
                /* detection may match after two turns first near a period
                 * doubling (multiplier near -1); the refined cycle has the
                 * least period */
                struct cycle cy;
                *x = hist[nh - 1];
                *q = cycle_refine(p, x, qq, &cy) == 0 ? cy.q : qq;
                return 0;
            }
        }
    }
    return -1;
}

static double orbit_dist(const struct cont_orbit *o, const struct map_state *x)
{
    double best = HUGE_VAL;
    for (int i = 0; i < o->q; i++) {
        if (map_wall_of(o->pts[i].v) != map_wall_of(x->v))
            continue;
        double dp = fabs(o->pts[i].phase - x->phase);
        dp = fmin(dp, MODEL_TWO_PI - dp);
        best = fmin(best, fmax(fabs(o->pts[i].v - x->v), dp));
    }
    return best;
}

/* Continuation of A from 1.985 down, and of B: at parameter values along
 * the way, the continued orbit is the one direct iteration settles on, and
 * its multipliers are those of the settled orbit by finite differences of
 * the plain map (no analytic Jacobian, no Newton). */
TEST(cont_reproduces_directly_iterated_orbits)
{
    const char *labels[] = {"A", "B"};
    const double at[2][3] = {{1.98, 1.97, 1.96}, {1.984, 1.98, 1.977}};
    for (int l = 0; l < 2; l++) {
        struct cont_orbit o;
        CHECK(paper_orbit(labels[l], &o) == 0);
        struct cont_config cfg = cont_default_config(CONT_ALPHA, 1.9);
        struct cont_result r;
        CHECK(cont_run(&o, &cfg, &r) == 0);
        for (int k = 0; k < 3; k++) {
            struct cont_orbit c;
            CHECK(cont_orbit_at(&r, 0, at[l][k], 1, &c) == 0);
            CHECK(c.stable);
            struct model_params p = model_paper_params();
            p.alpha = at[l][k];
            /* start next to the continued orbit: direct iteration from there */
            struct map_state x;
            int q = 0, found = 0;
            for (int s = 0; s < 40 && !found; s++) {
                double v0 = -3 + 6 * ((s * 37) % 40) / 40.0, tau0 = 0.157 * s;
                if (settle(&p, v0, tau0, 200000, &x, &q) == 0 && q == c.q &&
                    orbit_dist(&c, &x) < 1e-8)
                    found = 1;
            }
            CHECK_MSG(found, "%s at alpha %g: direct iteration does not settle on the continued "
                             "orbit", labels[l], at[l][k]);
            if (!found)
                continue;
            double Mf[2][2], ev[4];
            CHECK(fd_monodromy(&p, &x, q, 1e-6, Mf) == 0);
            eig2(Mf, ev);
            /* compare as unordered pairs */
            double d1 = fabs(ev[0] - c.mu_re[0]) + fabs(fabs(ev[1]) - fabs(c.mu_im[0])) +
                        fabs(ev[2] - c.mu_re[1]);
            double d2 = fabs(ev[2] - c.mu_re[0]) + fabs(ev[0] - c.mu_re[1]) +
                        fabs(fabs(ev[1]) - fabs(c.mu_im[0]));
            CHECK_MSG(fmin(d1, d2) < 1e-5,
                      "%s at alpha %g: continued multipliers %.9g%+.9gi, %.9g%+.9gi; direct "
                      "iteration %.9g%+.9gi, %.9g%+.9gi",
                      labels[l], at[l][k], c.mu_re[0], c.mu_im[0], c.mu_re[1], c.mu_im[1], ev[0],
                      ev[1], ev[2], ev[3]);
        }
        cont_result_free(&r);
    }
}

/* The fold where A is born: direct iteration finds A just above it and
 * not just below it (there the trajectories stay on the chaotic attractor). */
TEST(cont_fold_agrees_with_direct_iteration)
{
    struct cont_orbit o;
    CHECK(paper_orbit("A", &o) == 0);
    struct cont_config cfg = cont_default_config(CONT_ALPHA, 1.9);
    struct cont_result r;
    CHECK(cont_run(&o, &cfg, &r) == 0);
    int fe = -1;
    for (int i = 0; i < r.nev; i++)
        if (r.ev[i].type == CONT_EV_FOLD) {
            fe = i;
            break;
        }
    CHECK(fe >= 0);
    if (fe < 0) {
        cont_result_free(&r);
        return;
    }
    const struct cont_event *e = &r.ev[fe];
    CHECK(e->bracket < 1e-9);
    /* at a fold one multiplier is +1 */
    CHECK_NEAR(e->orb.mu_re[0], 1.0, 1e-6);
    CHECK(!e->orb.complex_pair);
    /* the stable part ends there: the branch on the far side is unstable */
    CHECK(r.seg[0].stop == CONT_STOP_WINDOW);
    const double off = 2e-5;
    struct model_params p = model_paper_params();
    p.alpha = e->param + off;
    struct cont_orbit above;
    CHECK(cont_orbit_at(&r, 0, p.alpha, 1, &above) == 0);
    int found = 0;
    for (int s = 0; s < 8 && !found; s++) {
        struct map_state x;
        int q;
        if (settle(&p, -2.5 + 0.7 * s, 0.9 * s + 0.3, 400000, &x, &q) == 0 && q == 5 &&
            orbit_dist(&above, &x) < 1e-6)
            found = 1;
    }
    CHECK_MSG(found, "no trajectory settles on A at the fold + %g", off);
    p.alpha = e->param - off;
    int settled = 0;
    /* one start in the sanitizer trees (the same code, 200000 impacts) */
    for (int s = 0; s < TEST_SAMPLE(4); s++) {
        struct map_state x;
        int q;
        if (settle(&p, -2.5 + 1.3 * s, 0.9 * s + 0.3, 200000, &x, &q) == 0)
            settled++;
    }
    CHECK_MSG(settled == 0, "%d trajectories settle on a cycle at the fold - %g", settled, off);
    cont_result_free(&r);
}

/* The first period doubling of A: direct iteration settles on a 5-cycle
 * just below it and on a 10-cycle just above; and the continuation
 * switched to that doubled branch. */
TEST(cont_period_doubling_agrees_with_direct_iteration)
{
    struct cont_orbit o;
    CHECK(paper_orbit("A", &o) == 0);
    struct cont_config cfg = cont_default_config(CONT_ALPHA, 2.0);
    struct cont_result r;
    CHECK(cont_run(&o, &cfg, &r) == 0);
    int pe = -1;
    for (int i = 0; i < r.nev; i++)
        if (r.ev[i].type == CONT_EV_PERIOD_DOUBLING && r.ev[i].segment == 0) {
            pe = i;
            break;
        }
    CHECK(pe >= 0);
    if (pe < 0) {
        cont_result_free(&r);
        return;
    }
    const struct cont_event *e = &r.ev[pe];
    CHECK(e->bracket < 1e-9);
    CHECK_NEAR(e->orb.mu_re[1], -1.0, 1e-6);
    CHECK(r.nseg >= 2 && r.seg[1].q == 10 && r.seg[1].parent_event == pe);
    const double off = 2e-3;
    int qs[2] = {0, 0};
    for (int side = 0; side < 2; side++) {
        struct model_params p = model_paper_params();
        p.alpha = e->param + (side ? off : -off);
        struct cont_orbit c;
        /* the stable orbit there: the 5-cycle below, the 10-cycle above */
        CHECK(cont_orbit_at(&r, side, p.alpha, 1, &c) == 0);
        for (int s = 0; s < 20; s++) {
            struct map_state x;
            int q;
            if (settle(&p, -2.5 + 0.25 * s, 0.31 * s, 400000, &x, &q) == 0 &&
                orbit_dist(&c, &x) < 1e-6) {
                qs[side] = q;
                break;
            }
        }
    }
    CHECK_INT(qs[0], 5);
    CHECK_INT(qs[1], 10);
    cont_result_free(&r);
}

/* The determinant identity: det M = r^(2q) e^(-2 pi m beta) on every
 * continued orbit, stable or unstable (so no Neimark-Sacker point). */
TEST(cont_monodromy_determinant_identity)
{
    struct cont_orbit o;
    CHECK(paper_orbit("A", &o) == 0);
    struct cont_config cfg = cont_default_config(CONT_ALPHA, 1.9);
    struct cont_result r;
    CHECK(cont_run(&o, &cfg, &r) == 0);
    CHECK(r.n > 10);
    int unstable = 0;
    for (int i = 0; i < r.n; i++) {
        const struct cont_orbit *c = &r.pts[i].orb;
        double det = c->M[0][0] * c->M[1][1] - c->M[0][1] * c->M[1][0];
        double want = pow(c->p.r, 2 * c->q) * exp(-MODEL_TWO_PI * c->m * c->p.beta);
        CHECK_NEAR(det, want, 1e-9);
        unstable += !c->stable;
    }
    CHECK(unstable > 0);
    for (int i = 0; i < r.nev; i++)
        CHECK(r.ev[i].type != CONT_EV_NEIMARK_SACKER);
    cont_result_free(&r);
}

/* A period-1 orbit with one impact per period on the wall s = 0 has a
 * closed form: Delta = 2 pi, v = 2 pi gamma / (1 + r), and
 * alpha cos tau = v - gamma/beta + 2 pi gamma E / (1 - E), E = e^{-2 pi beta}
 * (the fixed-point conditions of the map, MODEL.md).  As alpha grows its
 * flight swings deeper until the lowest point touches s = -1: a grazing,
 * located here independently by bisection in alpha on the closed form with
 * a dense sampler of the flight. */
static double closed_tau(const struct model_params *p, int branch)
{
    double E = exp(-MODEL_TWO_PI * p->beta);
    double v = MODEL_TWO_PI * p->gamma / (1 + p->r);
    double c = (v - p->gamma / p->beta + MODEL_TWO_PI * p->gamma * E / (1 - E)) / p->alpha;
    double t = acos(c);
    return branch ? MODEL_TWO_PI - t : t;
}

/* s(t) of the closed-form orbit's flight, t after the launch from s = 0 */
static double closed_s(const struct model_params *p, double tau, double t)
{
    double v = MODEL_TWO_PI * p->gamma / (1 + p->r), gob = p->gamma / p->beta;
    double c = -p->r * v - p->alpha * cos(tau) - gob;
    return p->alpha * (sin(tau + t) - sin(tau)) + gob * t - c / p->beta * expm1(-p->beta * t);
}

/* Smallest wall distance of an interior turning point of the closed-form
 * orbit's flight (negative when the flight crosses a wall): samples every
 * 1e-4, each local extremum refined by a parabola through its neighbours;
 * *wall the wall it approaches. */
static double closed_gap(const struct model_params *p, int branch, int *wall)
{
    double tau = closed_tau(p, branch);
    const int n = 62832;
    double best = HUGE_VAL;
    double s0 = closed_s(p, tau, 0), s1 = closed_s(p, tau, MODEL_TWO_PI / n);
    for (int i = 1; i < n; i++) {
        double s2 = closed_s(p, tau, MODEL_TWO_PI * (i + 1) / n);
        int mx = s1 >= s0 && s1 >= s2, mn = s1 <= s0 && s1 <= s2;
        if (mx || mn) {
            double den = s0 - 2 * s1 + s2, ext = s1;
            if (den != 0)
                ext = s1 - 0.125 * (s0 - s2) * (s0 - s2) / den;
            double g = mx ? -ext : ext + 1;
            if (g < best) {
                best = g;
                *wall = mx ? 0 : -1;
            }
        }
        s0 = s1;
        s1 = s2;
    }
    return best;
}

TEST(cont_constructed_grazing)
{
    for (int br = 0; br < 2; br++) {
        struct model_params p = model_paper_params();
        p.alpha = 0.2;
        struct map_state x = {0};
        x.s = 0;
        x.v = MODEL_TWO_PI * p.gamma / (1 + p.r);
        x.phase = closed_tau(&p, br);
        struct cont_orbit o;
        CHECK(cont_orbit_solve(&p, &x, 1, &o) == 0);
        /* Newton lands on the closed form */
        CHECK_NEAR(o.pts[0].phase, x.phase, 1e-9);
        CHECK_NEAR(o.pts[0].v, x.v, 1e-9);
        CHECK_INT(o.q, 1);
        CHECK_INT(o.m, 1);
        /* the grazing alpha of the closed form: a turning point on a wall */
        double lo = 0.2, hi = 0.3;
        int wall = 0, wlo = 0;
        {
            struct model_params t = p;
            CHECK(closed_gap(&t, br, &wall) > 0);
            t.alpha = hi;
            CHECK(closed_gap(&t, br, &wall) < 0);
        }
        for (int it = 0; it < 50; it++) {
            struct model_params t = p;
            t.alpha = 0.5 * (lo + hi);
            if (closed_gap(&t, br, &wall) > 0) {
                lo = t.alpha;
                wlo = wall;
            } else {
                hi = t.alpha;
            }
        }
        double ag = 0.5 * (lo + hi);
        struct cont_config cfg = cont_default_config(CONT_ALPHA, 1.0);
        cfg.switch_branches = 0;
        struct cont_result r;
        CHECK(cont_run(&o, &cfg, &r) == 0);
        CHECK_INT(r.seg[0].stop, CONT_STOP_GRAZING);
        CHECK(r.nev >= 1);
        const struct cont_event *e = r.nev ? &r.ev[r.nev - 1] : 0;
        if (e) {
            CHECK_INT(e->type, CONT_EV_GRAZING);
            CHECK_INT(e->orb.min_gap_wall, wlo);
            CHECK(e->residual < 1e-11);
            CHECK_INT(e->tangency_wall, wlo);
            CHECK_MSG(fabs(e->param - ag) < 1e-10,
                      "branch %d: grazing at alpha %.12f by continuation, %.12f from the closed "
                      "form", br, e->param, ag);
            CHECK(e->bracket < 1e-9);
        }
        cont_result_free(&r);
    }
}

/* The same closed-form family continued in gamma: its impact velocity is
 * v = 2 pi gamma / (1 + r), so the impact becomes tangential exactly at
 * gamma = 0; on the branch with tau near pi/2 the free acceleration there,
 * -alpha sin tau + ..., pulls the tooth away from the wall s = 0: a grazing
 * of the velocity kind, not sticking.  Continuation must stop there. */
TEST(cont_constructed_low_velocity_grazing)
{
    struct model_params p = model_paper_params();
    p.alpha = 0.2;
    struct map_state x = {0};
    x.s = 0;
    x.v = MODEL_TWO_PI * p.gamma / (1 + p.r);
    x.phase = closed_tau(&p, 0);
    struct cont_orbit o;
    CHECK(cont_orbit_solve(&p, &x, 1, &o) == 0);
    struct cont_config cfg = cont_default_config(CONT_GAMMA, -0.05);
    cfg.switch_branches = 0;
    struct cont_result r;
    CHECK(cont_run(&o, &cfg, &r) == 0);
    CHECK_INT(r.seg[0].stop, CONT_STOP_GRAZING);
    const struct cont_event *e = r.nev ? &r.ev[r.nev - 1] : 0;
    CHECK(e != 0);
    if (e) {
        CHECK_INT(e->type, CONT_EV_GRAZING);
        CHECK(e->orb.min_v <= e->orb.min_gap);
        /* located at gamma = 0 to 1e-9 (the tangency system), within its
         * error bound, and the bound is below 1e-9 */
        CHECK_MSG(fabs(e->param) < 1e-9 && fabs(e->param) <= e->bracket + 1e-15 &&
                      e->bracket < 1e-9,
                  "grazing at gamma %.3g +- %.2g, closed form 0", e->param, e->bracket);
        CHECK(e->residual < 1e-11);
        CHECK_INT(e->tangency_wall, 0);
        /* the tangency of the closed form at gamma = 0: tau = pi/2 (alpha
         * cos tau = 0), a flight s = alpha (cos t - 1) touching s = 0 */
        CHECK_NEAR(e->tangency_phase, 0.5 * M_PI, 1e-9);
        /* the orbit reported is the last one the map resolves: the closed
         * form's velocity at its gamma */
        CHECK_NEAR(e->orb.min_v, MODEL_TWO_PI * e->orb.p.gamma / (1 + p.r), 1e-10);
    }
    cont_result_free(&r);
}

TEST(cont_param_names_round_trip)
{
    for (int k = 0; k < 4; k++) {
        enum cont_param x;
        CHECK(cont_param_parse(cont_param_name((enum cont_param)k), &x) == 0);
        CHECK_INT(x, k);
    }
    enum cont_param x;
    CHECK(cont_param_parse("delta", &x) == -1);
    struct cont_orbit o;
    memset(&o, 0, sizeof o);
    struct cont_config cfg = cont_default_config(CONT_ALPHA, 1.9);
    struct cont_result r;
    CHECK(cont_run(&o, &cfg, &r) == -1); /* q = 0: refused */
}

/* ---- grazing located as a tangency ------------------------------------- */

/* An independent dense sampler of a free flight: the closed form of
 * MODEL.md in long double (its own rounding, no flight.c), launched at
 * phase th0 from (s0, v0). */
static long double ld_s(const struct model_params *p, double th0, double s0, double v0,
                        long double t)
{
    long double al = (long double)p->alpha, be = (long double)p->beta;
    long double gob = (long double)p->gamma / be, th = (long double)th0;
    long double c = (long double)v0 - al * cosl(th) - gob;
    return (long double)s0 + al * (sinl(th + t) - sinl(th)) + gob * t - c / be * expm1l(-be * t);
}

/* The extreme displacement of that flight beyond the wall `wall` (positive:
 * the flight crosses the wall line, negative: it stays inside by that
 * much) over its turning point nearest to t0: samples every 1e-3 over
 * t0 +- 0.2 to find the extreme sample, then every 1e-6 around it, and a
 * parabola through the extreme fine sample and its neighbours. */
static double sampled_excess(const struct model_params *p, double th0, double s0, double v0,
                             double t0, int wall)
{
    long double sg = wall == 0 ? 1 : -1; /* towards the wall */
    long double best = -HUGE_VALL, tb = (long double)t0;
    for (int i = -200; i <= 200; i++) {
        long double t = (long double)t0 + 1e-3L * i;
        if (t <= 0)
            continue;
        long double u = sg * ld_s(p, th0, s0, v0, t);
        if (u > best) {
            best = u;
            tb = t;
        }
    }
    const long double h = 1e-6L;
    long double bt = tb;
    best = -HUGE_VALL;
    for (int i = -2000; i <= 2000; i++) {
        long double t = tb + h * i;
        long double u = sg * ld_s(p, th0, s0, v0, t);
        if (u > best) {
            best = u;
            bt = t;
        }
    }
    long double a = sg * ld_s(p, th0, s0, v0, bt - h), b = best,
                c = sg * ld_s(p, th0, s0, v0, bt + h);
    long double den = a - 2 * b + c, ext = b;
    if (den != 0)
        ext = b - 0.125L * (a - c) * (a - c) / den;
    return (double)(ext - sg * (long double)wall);
}

/* The velocity of the long-double flight of ld_s. */
static long double ld_v(const struct model_params *p, double th0, double v0, long double t)
{
    long double al = (long double)p->alpha, be = (long double)p->beta;
    long double gob = (long double)p->gamma / be, th = (long double)th0;
    long double c = (long double)v0 - al * cosl(th) - gob;
    return al * cosl(th + t) + gob + c * expl(-be * t);
}

/* An orbit through a grazing, made smooth: the flight through the
 * tangency is one closed-form flight that ignores the wall within 0.05 of
 * the tangency time t_tan (for a vanishing impact velocity that impact is
 * left out: its two flights are one), so this orbit exists on both sides
 * of the grazing.  One iteration from the pre-impact state x: that flight
 * by dense sampling (step 1e-3) and bisection for its first wall crossing
 * after t_tan + 0.05, then nsteps ordinary map steps.  out = (v, tau -
 * tau_x); 0 or -1. */
static int virtual_map(const struct model_params *p, const struct map_state *x, int nsteps,
                       double t_tan, double out[2])
{
    int w0 = map_wall_of(x->v);
    double v0 = -p->r * x->v;
    long double t = (long double)t_tan + 0.05L, dt = 1e-3L;
    int wall = 0;
    for (;; t += dt) {
        if (t > 50)
            return -1;
        long double s = ld_s(p, x->phase, w0, v0, t + dt);
        if (s > 0 || s < -1) {
            wall = s > 0 ? 0 : -1;
            break;
        }
    }
    long double lo = t, hi = t + dt;
    for (int it = 0; it < 80; it++) {
        long double mid = 0.5L * (lo + hi);
        long double s = ld_s(p, x->phase, w0, v0, mid);
        if ((wall == 0 && s > 0) || (wall == -1 && s < -1))
            hi = mid;
        else
            lo = mid;
    }
    long double ta = 0.5L * (lo + hi);
    struct map_state y = {0}, ny;
    long long k;
    y.phase = model_reduce_phase((double)((long double)x->phase + ta), &k);
    y.periods = k;
    y.s = wall;
    y.v = (double)ld_v(p, x->phase, v0, ta);
    if (map_wall_of(y.v) != wall)
        return -1;
    struct map_step_info info;
    for (int i = 0; i < nsteps; i++) {
        if (map_step(p, p->alpha, &y, &ny, &info) != MAP_OK)
            return -1;
        y = ny;
    }
    out[0] = y.v;
    out[1] = map_tau(&y) - x->phase;
    return 0;
}

/* Newton with central differences on virtual_map at fixed parameters
 * (m forcing periods): the smooth orbit through x; returns 0 and *x. */
static int virtual_orbit(const struct model_params *p, struct map_state *x, int nsteps, int m,
                         double t_tan)
{
    const double h = 1e-7;
    for (int it = 0; it < 30; it++) {
        double f[2], a[2], b[2], J[2][2];
        if (virtual_map(p, x, nsteps, t_tan, f) != 0)
            return -1;
        double F0 = f[0] - x->v, F1 = f[1] - MODEL_TWO_PI * m;
        if (fabs(F0) < 1e-14 && fabs(F1) < 1e-13)
            return 0;
        struct map_state xa = *x, xb = *x;
        xa.v += h;
        xb.v -= h;
        if (virtual_map(p, &xa, nsteps, t_tan, a) || virtual_map(p, &xb, nsteps, t_tan, b))
            return -1;
        J[0][0] = (a[0] - b[0]) / (2 * h) - 1;
        J[1][0] = (a[1] - b[1]) / (2 * h);
        xa = *x;
        xb = *x;
        xa.phase += h;
        xb.phase -= h;
        if (virtual_map(p, &xa, nsteps, t_tan, a) || virtual_map(p, &xb, nsteps, t_tan, b))
            return -1;
        /* out[1] is tau - tau_x: its derivative in tau_x already has the -1 */
        J[0][1] = (a[0] - b[0]) / (2 * h);
        J[1][1] = (a[1] - b[1]) / (2 * h);
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        double dv = (-F0 * J[1][1] + F1 * J[0][1]) / det;
        double dp = (-F1 * J[0][0] + F0 * J[1][0]) / det;
        x->v += dv;
        x->phase += dp;
    }
    return -1;
}

/* The paper's A and B continued down in r end at grazings: for A impact 2
 * arrives at s = -1 ever slower (a vanishing impact velocity), for B a
 * flight's highest point rises to s = 0.  Independent check of each located
 * r_g: the smooth orbit through the tangency (virtual_orbit: closed-form
 * flight and dense sampling, no impact finder for the grazing flight) is
 * solved at r_g - 1e-9 and r_g + 1e-9, and the dense sampler of its
 * grazing flight must show the wall touched (crossed) on one side and not
 * on the other; the zero of that excess, by the secant through the two
 * samples, lies within 1e-10 of r_g.  On the branch's side the flight stays
 * inside: for B that is the branch itself; for A it is the orbit of q - 1
 * impacts that coexists with the q-impact branch there and merges with it
 * at r_g (where the slow impact's speed reaches 0). */
TEST(cont_paper_grazing_changes_sides_within_1e_9)
{
    const char *labels[] = {"A", "B"};
    for (int a = 0; a < 2; a++) {
        struct cont_orbit o;
        REQUIRE(paper_orbit(labels[a], &o) == 0);
        struct cont_config cfg = cont_default_config(CONT_R, 0.3);
        cfg.switch_branches = 0;
        struct cont_result r;
        REQUIRE(cont_run(&o, &cfg, &r) == 0);
        CHECK_INT(r.seg[0].stop, CONT_STOP_GRAZING);
        const struct cont_event *e = r.nev ? &r.ev[r.nev - 1] : 0;
        REQUIRE(e != 0 && e->type == CONT_EV_GRAZING);
        int velocity = e->orb.min_v <= e->orb.min_gap;
        CHECK_INT(velocity, a == 0); /* A: a vanishing impact velocity; B: a turning point */
        CHECK(e->bracket < 1e-9);
        CHECK(e->residual < 1e-11);
        const int q = e->orb.q;
        int j = velocity ? e->orb.min_v_index : e->orb.min_gap_index; /* the flight's end */
        int wall = velocity ? map_wall_of(e->orb.pts[j].v) : e->orb.min_gap_wall;
        CHECK_INT(e->tangency_wall, wall);
        double rg = e->param;
        double side = e->orb.p.r > rg ? 1 : -1; /* the branch's side */
        /* the grazing flight starts at the impact before j */
        struct map_state x0 = e->orb.pts[(j + q - 1) % q], nx;
        struct map_step_info info;
        REQUIRE(map_step(&e->orb.p, e->orb.p.alpha, &x0, &nx, &info) == MAP_OK);
        double t_tan = velocity ? info.delta : e->orb.min_gap_time;
        int nsteps = velocity ? q - 2 : q - 1;
        double ex[2];
        for (int k = 0; k < 2; k++) {
            struct model_params p = e->orb.p;
            p.r = rg + (k ? 1 : -1) * side * 1e-9;
            struct map_state x = x0;
            REQUIRE(virtual_orbit(&p, &x, nsteps, e->orb.m, t_tan) == 0);
            ex[k] = sampled_excess(&p, x.phase, map_wall_of(x.v), -p.r * x.v, t_tan, wall);
        }
        CHECK_MSG(ex[0] > 0 && ex[1] < 0,
                  "%s: grazing flight's excess over the wall %.3e off the branch, %.3e on its "
                  "side (want > 0, < 0)", labels[a], ex[0], ex[1]);
        double rz = rg - side * 1e-9 + 2e-9 * side * ex[0] / (ex[0] - ex[1]);
        CHECK_MSG(fabs(rz - rg) < 1e-10, "%s: zero of the sampled excess at r = %.15f, located "
                  "%.15f", labels[a], rz, rg);
        cont_result_free(&r);
    }
}

/* cont_grazing_solve in each of the four parameters, from the closed-form
 * orbit of cont_constructed_grazing near its tangency (alpha = 0.258, the
 * lowest point 1.7e-4 above s = -1): the parameter it returns must make the
 * closed form's flight touch the wall, by the dense sampler of closed_gap
 * (sampling step 1e-4 with a parabola at the extreme: ~1e-12), and Newton
 * on the exact Jacobian converges quadratically, in few iterations. */
TEST(cont_grazing_solve_each_parameter_against_the_closed_form)
{
    for (int k = 0; k < 4; k++) {
        struct model_params p = model_paper_params();
        p.alpha = 0.258;
        struct map_state x = {0};
        x.s = 0;
        x.v = MODEL_TWO_PI * p.gamma / (1 + p.r);
        x.phase = closed_tau(&p, 0);
        struct cont_orbit o;
        REQUIRE(cont_orbit_solve(&p, &x, 1, &o) == 0);
        CHECK(o.min_gap > 1e-4 && o.min_gap < 1e-3);
        struct cont_grazing gz;
        int rc = cont_grazing_solve(&o, (enum cont_param)k, CONT_GRAZE_TURNING, &gz);
        CHECK_MSG(rc == 0, "%s: no solution", cont_param_name((enum cont_param)k));
        if (rc != 0)
            continue;
        struct model_params t = p;
        cont_param_set(&t, (enum cont_param)k, gz.param);
        int wall = 0;
        double gap = closed_gap(&t, 0, &wall);
        CHECK_MSG(fabs(gap) < 1e-11, "%s = %.15f: closed-form gap %.2e (error bound %.1e, %d "
                  "iterations)", cont_param_name((enum cont_param)k), gz.param, gap, gz.error,
                  gz.iterations);
        CHECK_INT(wall, -1);
        CHECK_INT(gz.wall, -1);
        CHECK(gz.accel > 0); /* a lowest point: pulled back up from s = -1 */
        CHECK(gz.residual < 1e-12);
        CHECK(gz.error < 1e-11);
        CHECK_MSG(gz.iterations <= 8, "%s: %d iterations", cont_param_name((enum cont_param)k),
                  gz.iterations);
    }
}
