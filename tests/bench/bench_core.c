/* Core benchmarks: ns per impact of the impact map on the chaotic attractor
 * (alpha 1.95) and on A (alpha 1.985), with and without the Jacobian, on a
 * sticking attractor (alpha 2.5, beta 0.5, gamma 0.3, r 0.5: chatter,
 * contact and release every 21 impacts), and the cost of one evaluation of
 * the flight formulas in the same run (the baseline that makes the figures
 * comparable on a shared, noisy machine).  To compare two revisions of the
 * map in one run, see tests/bench/ab/ab_core.sh. */
#include "benchlib.h"

#include <stdio.h>

#include "flight.h"
#include "map.h"
#include "orbit.h"

enum { RUNS = 7, IMPACTS = 1000000 };

static volatile double sink;

static double flight_eval_ns(void)
{
    struct flight f;
    flight_init(&f, 1.95, 0.1, 0.1, 1.0, -1, 1.2);
    struct flight_point pt;
    double acc = 0, t0 = bench_now();
    int n = 2000000;
    for (int i = 0; i < n; i++) {
        flight_eval(&f, 0.1 + 1e-6 * (i & 1023), &pt);
        acc += pt.ds + pt.v;
    }
    sink = acc;
    return (bench_now() - t0) / n * 1e9;
}

static double impacts_ns_at(const struct model_params *pp, int jacobian, double *steps);

static double impacts_ns(double alpha, int jacobian, double *steps)
{
    struct model_params p = model_paper_params();
    p.alpha = alpha;
    return impacts_ns_at(&p, jacobian, steps);
}

static double impacts_ns_at(const struct model_params *pp, int jacobian, double *steps)
{
    struct model_params p = *pp;
    double alpha = p.alpha;
    struct orbit o;
    orbit_init(&o, &p, 0, 1, 0, -0.5, alpha > 1.96 ? 0.3 : 0.5, alpha > 1.96 ? 2.0 : 1.0, jacobian);
    for (int i = 0; i < 10000; i++)
        orbit_advance(&o, 0);
    long long st = 0;
    double t0 = bench_now();
    for (int i = 0; i < IMPACTS; i++) {
        orbit_advance(&o, 0);
        st += o.info.steps;
    }
    double dt = bench_now() - t0;
    *steps = (double)st / IMPACTS;
    sink = o.st.v;
    return dt / IMPACTS * 1e9;
}

BENCH(bench_core_impacts)
{
    double base[RUNS], c0[RUNS], c1[RUNS], a0[RUNS], a1[RUNS], s0[RUNS], steps_c = 0,
           steps_a = 0, steps_s = 0;
    const struct model_params stick = {.alpha = 2.5, .beta = 0.5, .gamma = 0.3, .r = 0.5};
    for (int r = 0; r < RUNS; r++) {
        base[r] = flight_eval_ns();
        c0[r] = impacts_ns(1.95, 0, &steps_c);
        c1[r] = impacts_ns(1.95, 1, &steps_c);
        a0[r] = impacts_ns(1.985, 0, &steps_a);
        a1[r] = impacts_ns(1.985, 1, &steps_a);
        s0[r] = impacts_ns_at(&stick, 0, &steps_s);
    }
    double b = bench_median(base, RUNS);
    double mc0 = bench_median(c0, RUNS), mc1 = bench_median(c1, RUNS);
    double ma0 = bench_median(a0, RUNS), ma1 = bench_median(a1, RUNS);
    char note[96];
    bench_report("flight formula evaluation (baseline)", b, "ns", "median of 7");
    snprintf(note, sizeof note, "= %.1f evaluations; %.2f finder steps/impact (target <= 120 ns)",
             mc0 / b, steps_c);
    bench_report("chaotic attractor alpha=1.95, map only", mc0, "ns/impact", note);
    snprintf(note, sizeof note, "= %.1f evaluations (target <= 150 ns)", mc1 / b);
    bench_report("chaotic attractor alpha=1.95, with Jacobian", mc1, "ns/impact", note);
    snprintf(note, sizeof note, "= %.1f evaluations; %.2f finder steps/impact", ma0 / b, steps_a);
    bench_report("attractor A alpha=1.985, map only", ma0, "ns/impact", note);
    snprintf(note, sizeof note, "= %.1f evaluations", ma1 / b);
    bench_report("attractor A alpha=1.985, with Jacobian", ma1, "ns/impact", note);
    double ms0 = bench_median(s0, RUNS);
    snprintf(note, sizeof note, "= %.1f evaluations; %.2f finder steps/impact", ms0 / b, steps_s);
    bench_report("sticking attractor alpha=2.5 b=.5 g=.3 r=.5, map only", ms0, "ns/impact", note);
}
