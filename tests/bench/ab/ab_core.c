/* ab_core.c: the impact map of two revisions in one process (see
 * ab_core.sh): alternating batches of map_step (+ map_jacobian) on the
 * chaotic attractor (alpha 1.95) and on A (alpha 1.985); medians of
 * ns/impact per revision and of the paired ratios new/old.  Alternating
 * short batches makes the ratio robust to a shared, noisy machine.  Then
 * both step from the same states (the old revision's orbit) and the
 * arrivals are compared bit for bit: how many differ, and by how much. */
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "map.h"
#include "ab_median.h"
enum map_status old_map_step(const struct model_params *p, double alpha_eff,
                             const struct map_state *pre, struct map_state *next,
                             struct map_step_info *info);
int old_map_jacobian(const struct model_params *p, double alpha_eff,
                     const struct map_state *pre, const struct map_state *next,
                     const struct map_step_info *info, double J[2][2]);
enum map_status old_map_first_impact(const struct model_params *p, double alpha_eff,
                                 const struct map_state *ic, struct map_state *next,
                                 struct map_step_info *info);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
volatile double sink;
static double batch(int old, double alpha, int jac, struct map_state *st, int n)
{
    struct model_params p = {alpha, 0.1, 0.1, 0.95};
    struct map_state nx; struct map_step_info info; double J[2][2], acc = 0;
    double t0 = now();
    for (int i = 0; i < n; i++) {
        if (old) { old_map_step(&p, alpha, st, &nx, &info); if (jac) { old_map_jacobian(&p, alpha, st, &nx, &info, J); acc += J[0][0]; } }
        else { map_step(&p, alpha, st, &nx, &info); if (jac) { map_jacobian(&p, alpha, st, &nx, &info, J); acc += J[0][0]; } }
        *st = nx;
    }
    sink = acc + st->v;
    return (now() - t0) / n * 1e9;
}
/* An independent reference for an arrival: the flight of MODEL.md in long
 * double (sinl, cosl, expm1l) from the launch after the reset of pre, and
 * its crossing of `wall` refined by Newton's method in long double from
 * the time t (absolute, from the phase of pre): 8 steps.  Returns the
 * reference time, or NAN if the last correction exceeds 1e-16. */
static long double ref_root(const struct model_params *p, double alpha, const struct map_state *pre,
                            double wall, long double t)
{
    long double th0 = pre->phase, s0 = pre->s > -0.5 ? 0 : -1, v0 = -(long double)p->r * pre->v;
    long double be = p->beta, gob = (long double)p->gamma / be;
    long double c = v0 - alpha * cosl(th0) - gob, dt = 0;
    t -= th0;
    for (int it = 0; it < 8; it++) { /* quadratic convergence from ~1e-14 */
        long double em = expm1l(-be * t);
        long double s = s0 + alpha * (sinl(th0 + t) - sinl(th0)) + gob * t - c * em / be;
        long double v = alpha * cosl(th0 + t) + gob + c * (1 + em);
        dt = (s - wall) / v;
        t -= dt;
    }
    return fabsl(dt) <= 1e-16L ? th0 + t : NAN;
}

/* n steps of the old orbit from st; the new map from the same states */
static void same(double alpha, struct map_state st, int n)
{
    struct model_params p = {alpha, 0.1, 0.1, 0.95};
    long ndiff = 0, njdiff = 0, nwall = 0, nref = 0;
    double dph = 0, dv = 0, dj = 0, eo = 0, en = 0, so = 0, sn = 0;
    for (int i = 0; i < n; i++) {
        struct map_state a, b;
        struct map_step_info ia, ib;
        double Ja[2][2], Jb[2][2];
        old_map_step(&p, alpha, &st, &a, &ia);
        map_step(&p, alpha, &st, &b, &ib);
        int ja = old_map_jacobian(&p, alpha, &st, &a, &ia, Ja);
        int jb = map_jacobian(&p, alpha, &st, &b, &ib, Jb);
        if (a.phase != b.phase || a.v != b.v || a.periods != b.periods || a.s != b.s) {
            ndiff++;
            double d = a.periods == b.periods ? fabs(a.phase - b.phase) : fabs(map_tau(&a) - map_tau(&b));
            if (d > dph) dph = d;
            if (fabs(a.v - b.v) > dv) dv = fabs(a.v - b.v);
            if (a.s != b.s || a.periods != b.periods) {
                nwall++;
            } else {
                /* the time of each arrival from the launch phase, and the
                 * long-double root of the same crossing */
                double to = (double)(a.periods - st.periods) * 6.283185307179586 + a.phase;
                double tn = (double)(b.periods - st.periods) * 6.283185307179586 + b.phase;
                long double tr = ref_root(&p, alpha, &st, a.s, tn);
                if (isnan((double)tr) && nref++ < 3)
                    printf("    no long-double root near the arrival from phase %.17g v %.17g\n", st.phase, st.v);
                double e1 = (double)fabsl(to - tr) * fabs(a.v), e2 = (double)fabsl(tn - tr) * fabs(a.v);
                if (!isnan((double)tr)) {
                    if (e1 > eo) eo = e1;
                    if (e2 > en) en = e2;
                    so += e1;
                    sn += e2;
                }
            }
        }
        if (ja != jb || memcmp(Ja, Jb, sizeof Ja)) {
            njdiff++;
            for (int k = 0; k < 4; k++) {
                double d = fabs(Ja[k / 2][k % 2] - Jb[k / 2][k % 2]) / (1 + fabs(Ja[k / 2][k % 2]));
                if (d > dj) dj = d;
            }
        }
        st = a;
    }
    printf("alpha %.3f same states: %ld of %d arrivals differ (max |dtau| %.3g, |dv| %.3g; %ld on "
           "another wall), %ld Jacobians (max rel %.3g)\n", alpha, ndiff, n, dph, dv, nwall, njdiff, dj);
    printf("    where they differ, |t - t_ref| |v| (t_ref: the long-double root): old max %.3g mean %.3g, "
           "new max %.3g mean %.3g\n", eo, so / (double)(ndiff - nwall - nref + !(ndiff - nwall - nref)), en,
           sn / (double)(ndiff - nwall - nref + !(ndiff - nwall - nref)));
}

int main(int argc, char **argv)
{
    int B = argc > 1 ? atoi(argv[1]) : 101, N = argc > 2 ? atoi(argv[2]) : 20000;
    double alphas[2] = {1.95, 1.985};
    for (int a = 0; a < 2; a++)
        for (int jac = 0; jac < 2; jac++) {
            struct model_params p = {alphas[a], 0.1, 0.1, 0.95};
            struct map_state ic = {.phase = alphas[a] > 1.96 ? 2.0 : 1.0, .s = -0.5, .v = alphas[a] > 1.96 ? 0.3 : 0.5}, s0, so, sn;
            struct map_step_info info;
            map_first_impact(&p, alphas[a], &ic, &s0, &info);
            so = sn = s0;
            batch(0, alphas[a], jac, &sn, 10000); batch(1, alphas[a], jac, &so, 10000);
            double *o = malloc(B * sizeof *o), *n = malloc(B * sizeof *n), *r = malloc(B * sizeof *r);
            for (int b = 0; b < B; b++) {
                if (b % 2) { o[b] = batch(1, alphas[a], jac, &so, N); n[b] = batch(0, alphas[a], jac, &sn, N); }
                else { n[b] = batch(0, alphas[a], jac, &sn, N); o[b] = batch(1, alphas[a], jac, &so, N); }
                r[b] = n[b] / o[b];
            }
            double mo = ab_median(o, B), mn = ab_median(n, B), mr = ab_median(r, B);
            printf("alpha %.3f %-13s old %7.1f ns/impact  new %7.1f ns/impact  median ratio new/old %.4f  (%d paired batches of %d impacts)\n",
                   alphas[a], jac ? "with Jacobian" : "map only", mo, mn, mr, B, N);
            free(o); free(n); free(r);
            if (jac)
                same(alphas[a], s0, 200000);
        }
    return 0;
}
