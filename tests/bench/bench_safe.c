/* bench_safe.c: the seconds of `rattle safe` at the paper's parameters
 * (both pairs, the command's defaults: 50 s shared by the pairs as the
 * command shares them, the time left by the pairs left; grids 4096 ..
 * 32768, 2 controls, one thread per core) with the bracket it reached and
 * its ratio; of the grid-8192 one-thread run and of enc_image_box alone
 * (CPU); and of an AMS escape rate at sigma = 0.005 (rare.h defaults).
 * Wall and CPU seconds: on a loaded machine the wall time limit leaves
 * less CPU to the refinement, and the bracket may be wider.  The command
 * itself is timed by bench_safe.sh. */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "attr.h"
#include "benchlib.h"
#include "enclose.h"
#include "rare.h"
#include "safe.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The attractor set at p (attr_find's defaults); 0 when it holds the two
 * attractors A and B the safe benchmarks need. */
static int paper_attractors(const struct model_params *p, struct attr_set *set)
{
    struct attr_config ac = attr_default_config();
    return attr_find(p, &ac, set) == 0 && set->n >= 2 ? 0 : -1;
}

BENCH(bench_safe_paper)
{
    struct model_params p = model_paper_params();
    struct attr_set set;
    if (paper_attractors(&p, &set) != 0)
        return;
    struct safe_config cfg = safe_default_config();
    const double total = 50; /* the command's --time-limit */
    double used = 0;
    double w0 = bench_now(), c0 = cpu_now();
    for (int from = 0; from < 2; from++) {
        struct safe_result r;
        double w1 = bench_now(), c1 = cpu_now();
        cfg.time_limit = (total - used) / (2 - from);
        safe_run(&p, &set, from, 1 - from, &cfg, 0, 0, &r);
        used += r.seconds;
        char note[200];
        snprintf(note, sizeof note, "%s->%s: sigma_safe %.3g, sigma_hop %.3g (ratio %.2f), "
                 "witness %d impacts, grid %d, %.1f CPU-s, stop %s", set.a[from].label,
                 set.a[1 - from].label, r.sigma_safe, r.sigma_hop, r.sigma_safe / r.sigma_hop,
                 r.witness_n, r.grid, cpu_now() - c1, r.stop);
        bench_report(from == 0 ? "safe A->B (paper)" : "safe B->A (paper)", bench_now() - w1,
                     "s", note);
        safe_result_free(&r);
    }
    char note[80];
    snprintf(note, sizeof note, "%.1f CPU-s (target: under 60 s on 2 cores)", cpu_now() - c0);
    bench_report("safe both pairs (paper)", bench_now() - w0, "s", note);
}

/* `rattle safe --grid 8192 --threads 1` as a function: both pairs on grids
 * 4096 and 8192, one thread, no time limit in the way (200 s), in CPU
 * seconds, with the bracket it reached (the same on every machine). */
BENCH(bench_safe_grid8192_one_thread)
{
    struct model_params p = model_paper_params();
    struct attr_set set;
    if (paper_attractors(&p, &set) != 0)
        return;
    struct safe_config cfg = safe_default_config();
    cfg.grid = 8192;
    cfg.threads = 1;
    cfg.time_limit = 200;
    double w0 = bench_now(), c0 = cpu_now();
    char note[240];
    int len = 0;
    for (int from = 0; from < 2; from++) {
        struct safe_result r;
        safe_run(&p, &set, from, 1 - from, &cfg, 0, 0, &r);
        len += snprintf(note + len, sizeof note - (size_t)len, "%s->%s [%.4g, %.4g]; ",
                        set.a[from].label, set.a[1 - from].label, r.sigma_safe, r.sigma_hop);
        safe_result_free(&r);
    }
    snprintf(note + len, sizeof note - (size_t)len, "%.2f wall s", bench_now() - w0);
    bench_report("safe --grid 8192 --threads 1 (CPU)", cpu_now() - c0, "s", note);
}

/* enc_image_box alone: cells of grid 8192 near the cycle points of A and
 * B (within 20 cells), half the control range of sigma = 0.001 (the
 * certificate's calls), in CPU microseconds per call. */
BENCH(bench_enc_image_box_cells)
{
    struct model_params p = model_paper_params();
    struct attr_set set;
    if (paper_attractors(&p, &set) != 0)
        return;
    const int n = 8192, per_point = 2000;
    const double hv = 8.0 / n, hp = MODEL_TWO_PI / n, sig = 0.001;
    long calls = 0, ok = 0, slabs = 0;
    double c0 = cpu_now();
    for (int a = 0; a < 2; a++)
        for (int q = 0; q < set.a[a].cyc.q; q++) {
            const struct map_state *x = &set.a[a].cyc.pts[q];
            for (int k = 0; k < per_point; k++) {
                double dv = hv * (k % 41 - 20), dp = hp * (k / 41 % 41 - 20);
                struct enc_iv V = {x->v + dv - hv / 2, x->v + dv + hv / 2};
                struct enc_iv PH = {x->phase + dp - hp / 2, x->phase + dp + hp / 2};
                struct enc_iv AL = {p.alpha * (1 - sig), p.alpha};
                struct enc_image im;
                calls++;
                if (enc_image_box(&p, V, PH, AL, &im) == ENC_OK) {
                    ok++;
                    slabs += im.slabs;
                }
            }
        }
    double us = 1e6 * (cpu_now() - c0) / (double)calls;
    char note[120];
    snprintf(note, sizeof note, "%ld calls, %ld enclosed, %.2f march slabs per enclosure", calls,
             ok, ok ? (double)slabs / (double)ok : 0.0);
    bench_report("enc_image_box, a grid-8192 cell (CPU)", us, "us", note);
}

BENCH(bench_rare_sigma_0005)
{
    struct model_params p = model_paper_params();
    struct attr_set set;
    if (paper_attractors(&p, &set) != 0)
        return;
    for (int from = 0; from < 2; from++) {
        struct rare_gear g = {p, 0.005, &set.a[from].cyc, &set.a[1 - from].cyc, 0.1, 10};
        struct rare_gear_state st;
        struct rare_system sys;
        rare_gear_system(&g, &st, &sys);
        struct rare_config cfg = rare_default_config();
        struct rare_result r;
        double w = bench_now(), c = cpu_now();
        rare_estimate(&sys, &cfg, &r);
        char note[200];
        snprintf(note, sizeof note, "rate %.3g [%.3g, %.3g] per impact, %d x %d particles "
                 "(%d died out), %.1f CPU-s, %.3g impacts", r.rate, r.rate_lo, r.rate_hi,
                 r.replicas, r.particles, r.extinct, cpu_now() - c, (double)r.steps);
        bench_report(from == 0 ? "AMS rate A->B at sigma 0.005" : "AMS rate B->A at sigma 0.005",
                     bench_now() - w, "s", note);
    }
}
