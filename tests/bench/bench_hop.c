/* bench_hop.c: hop tracking figures (make bench):
 *   - the `rattle hop` workload, 8 sigma x 5 seeds x 50,000 impacts, through
 *     the same job the command uses (target <= 10 s on this machine);
 *   - orbit throughput with and without hop tracking (target: tracking costs
 *     <= 20% of an impact);
 *   - robustness of the hop statistics to tol and K (MODEL.md);
 *   - the basin lookup grid: fill cost per cell and its error against exact
 *     classification on states of a noisy orbit. */
#include "benchlib.h"

#include <math.h>
#include <stdio.h>

#include "attr.h"
#include "basin.h"
#include "hop.h"
#include "hopsweep.h"
#include "orbit.h"

static const struct attr_set *paper_set(void)
{
    static struct attr_set set;
    static int done;
    if (!done) {
        struct model_params p = model_paper_params();
        struct attr_config cfg = attr_default_config();
        attr_find(&p, &cfg, &set);
        done = 1;
    }
    return &set;
}

BENCH(bench_hop_sweep_8x5x50000)
{
    double sig[8];
    for (int j = 0; j < 8; j++)
        sig[j] = 0.003 * pow(0.04 / 0.003, j / 7.0);
    for (int threads = 1; threads <= 2; threads++) {
        struct hopsweep_config cfg;
        hopsweep_default_config(&cfg);
        cfg.sigma = sig;
        cfg.nsigma = 8;
        cfg.threads = threads;
        char err[256];
        double t0 = bench_now();
        struct hopsweep *hs = hopsweep_create(&cfg, 0, err, sizeof err); /* incl. attr_find */
        if (!hs) {
            printf("  create failed: %s\n", err);
            return;
        }
        hopsweep_run(hs, 0, 0);
        double t = bench_now() - t0;
        char name[64];
        snprintf(name, sizeof name, "hop sweep 8x5x50000, %d thread%s", threads, threads > 1 ? "s" : "");
        bench_report(name, t, "s", "target <= 10 s (incl. attr_find)");
        hopsweep_destroy(hs);
    }
}

/* ns per impact of N impacts from A at sigma, with or without tracking */
static double impact_ns(double sigma, int lyapunov, int track, int N)
{
    const struct attr_set *set = paper_set();
    struct model_params p = model_paper_params();
    struct map_state x = set->a[0].cyc.pts[0];
    struct orbit o;
    orbit_init(&o, &p, sigma, 1, 0, x.s, x.v, x.phase, lyapunov);
    struct hop_tracker t;
    struct hop_rule r = {HOP_DEFAULT_TOL, HOP_DEFAULT_CONFIRM};
    hop_init(&t, &r, set->n);
    double t0 = bench_now();
    for (int n = 0; n < N; n++) {
        orbit_advance(&o, 0);
        if (track)
            hop_feed_state(&t, set, &o.st);
    }
    double dt = bench_now() - t0;
    volatile uint64_t sink = t.hops;
    (void)sink;
    return 1e9 * dt / N;
}

BENCH(bench_hop_tracking_cost)
{
    enum { REPS = 5 };
    const int N = 200000;
    const double sigmas[2] = {0.005, 0.02};
    paper_set();
    for (int s = 0; s < 2; s++)
        for (int ly = 1; ly >= 0; ly--) {
            double a[REPS], b[REPS];
            for (int k = 0; k < REPS; k++) {       /* interleaved: same machine load */
                a[k] = impact_ns(sigmas[s], ly, 0, N);
                b[k] = impact_ns(sigmas[s], ly, 1, N);
            }
            double ma = bench_median(a, REPS), mb = bench_median(b, REPS);
            char name[96], note[96];
            snprintf(name, sizeof name, "orbit%s, sigma %g: ns/impact", ly ? "+lyap" : "", sigmas[s]);
            bench_report(name, ma, "ns", "without tracking");
            snprintf(name, sizeof name, "orbit%s + hop tracker, sigma %g", ly ? "+lyap" : "",
                     sigmas[s]);
            bench_report(name, mb, "ns", "with tracking");
            snprintf(note, sizeof note, "target <= 20%%");
            snprintf(name, sizeof name, "tracking cost%s, sigma %g", ly ? " (lyap on)" : "",
                     sigmas[s]);
            bench_report(name, 100 * (mb / ma - 1), "%", note);
        }
}

BENCH(bench_hop_robustness)
{
    const double sig[4] = {0.008, 0.01, 0.02, 0.035};
    const double tols[3] = {0.05, 0.1, 0.2};
    const int Ks[3] = {5, 10, 20};
    printf("  hops (5 seeds x 50000 from A) by tol x K; columns sigma");
    for (int j = 0; j < 4; j++)
        printf(" %8g", sig[j]);
    printf("   | time on A\n");
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            struct hopsweep_config cfg;
            hopsweep_default_config(&cfg);
            cfg.sigma = sig;
            cfg.nsigma = 4;
            cfg.rule.tol = tols[a];
            cfg.rule.confirm = Ks[b];
            cfg.lyapunov = 0;
            char err[256];
            struct hopsweep *hs = hopsweep_create(&cfg, paper_set(), err, sizeof err);
            if (!hs)
                return;
            hopsweep_run(hs, 0, 0);
            printf("  tol %-5g K %-3d%s", tols[a], Ks[b],
                   a == 1 && b == 1 ? " (default)              " : "                        ");
            struct hopsweep_point p[4];
            for (int j = 0; j < 4; j++) {
                hopsweep_point(hs, j, &p[j]);
                printf(" %8llu", (unsigned long long)p[j].st.hops);
            }
            printf("   |");
            for (int j = 0; j < 4; j++)
                printf(" %.3f", p[j].st.time_fraction[0]);
            printf("\n");
            hopsweep_destroy(hs);
        }
    fflush(stdout);
}

BENCH(bench_hop_basin_grid)
{
    const struct attr_set *set = paper_set();
    const int NV = 128, NP = 128;
    const double VMAX = 2.5;
    struct hop_grid g;
    hop_grid_init(&g, NV, NP, VMAX, 3000);
    double t0 = bench_now();
    basin_hop_grid_fill(&g, set, 0, 0, 0, 0, 0);
    double t = bench_now() - t0;
    uint64_t cells = hop_grid_cells(&g);
    bench_report("basin grid 2x128x128 fill, all cores", t, "s", "");
    bench_report("  per cell (wall time / cells)", 1e6 * t / (double)cells, "us",
                 "a 2x256x256 grid: 4x the cells");
    /* error on the states of noisy orbits from A */
    struct model_params p = model_paper_params();
    const double sigmas[3] = {0.005, 0.01, 0.02};
    for (int s = 0; s < 3; s++) {
        struct map_state x = set->a[0].cyc.pts[0];
        struct orbit o;
        orbit_init(&o, &p, sigmas[s], 3, 0, x.s, x.v, x.phase, 0);
        int confident = 0, wrong = 0, total = 0, outside = 0;
        for (int n = 0; n < 40000; n++) {
            orbit_advance(&o, 0);
            if (n % 20)
                continue;
            total++;
            if (fabs(o.st.v) > VMAX)
                outside++;
            int l = hop_grid_lookup(&g, &o.st);
            if (l == HOP_BASIN_UNCERTAIN)
                continue;
            confident++;
            wrong += l != attr_classify_state(set, &o.st, 3000, 0, 0, 0);
        }
        char name[96], note[96];
        snprintf(name, sizeof name, "  sigma %g: lookups confident", sigmas[s]);
        snprintf(note, sizeof note, "of %d states (%d outside |v| <= %g)", total, outside, VMAX);
        bench_report(name, 100.0 * confident / total, "%", note);
        snprintf(name, sizeof name, "  sigma %g: confident but wrong", sigmas[s]);
        bench_report(name, confident ? 100.0 * wrong / confident : 0.0, "%", "vs exact classification");
    }
    hop_grid_free(&g);
}
