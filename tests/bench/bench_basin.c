/* bench_basin.c: the basin grid and the uncertainty exponent at the paper's
 * parameters (targets: 600 x 600 <= 15 s wall on 2 cores, first
 * coarse picture <= 0.5 s, grid memory <= 16 MB, `rattle uncertainty`
 * defaults <= 10 s).  Figures, not tests. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "attr.h"
#include "basin.h"
#include "benchlib.h"
#include "hop.h"
#include "jobs.h"
#include "orbit.h"
#include "uncertainty.h"

/* CPU seconds of the whole process (all threads): the machine is shared,
 * so wall time alone says little; CPU / threads is the idle-machine wall. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double rss_mb(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, rss = 0;
    if (f) {
        if (fscanf(f, "%ld %ld", &pages, &rss) != 2)
            rss = 0;
        fclose(f);
    }
    return (double)rss * (double)sysconf(_SC_PAGESIZE) / 1048576.0;
}

BENCH(basin_600x600_paper)
{
    struct model_params p = model_paper_params();
    struct attr_config c = attr_default_config();
    static struct attr_set set;
    double t0 = bench_now();
    attr_find(&p, &c, &set);
    double t_find = bench_now() - t0;
    struct basin_spec s = basin_default_spec();
    double rss0 = rss_mb();
    struct basin_job *j = basin_job_new(&set, &s, 0, 0, 0, 0);
    int threads = jobs_default_threads();
    double t1 = bench_now(), c1 = cpu_now();
    job_start(basin_lifecycle(j), threads, 0);
    double t_coarse = -1;
    while (!job_finished(basin_lifecycle(j))) {
        if (t_coarse < 0 && basin_job_levels_done(j) >= 1)
            t_coarse = bench_now() - t1;
        usleep(1000);
    }
    job_wait(basin_lifecycle(j));
    double t_grid = bench_now() - t1, c_grid = cpu_now() - c1;
    if (t_coarse < 0)
        t_coarse = t_grid;
    double rss1 = rss_mb();
    struct basin_map m;
    basin_job_map(j, &m);
    basin_job_free(j);
    basin_meta_from_set(&m.meta, &set);
    struct basin_counts n;
    basin_map_count(&m, &n);
    double sb, sbb;
    basin_entropy(m.code, s.width, s.height, BASIN_DEFAULT_BOX, &sb, &sbb);
    char note[160];
    snprintf(note, sizeof note, "%d threads; target <= 15 s", threads);
    bench_report("600x600 grid, wall", t_grid, "s", note);
    bench_report("600x600 grid, CPU (all threads)", c_grid, "s", 0);
    snprintf(note, sizeof note, "CPU / %d: the wall on an idle machine", threads);
    bench_report("600x600 grid, CPU / threads", c_grid / threads, "s", note);
    bench_report("CPU per impact", c_grid / (double)n.impacts * 1e6, "us", 0);
    bench_report("attractor search first (400 samples)", t_find, "s", 0);
    bench_report("first coarse picture (level 0, 38x38)", t_coarse, "s", "target <= 0.5 s (+ search)");
    bench_report("impacts per second", (double)n.impacts / t_grid / 1e6, "M/s", "all threads");
    bench_report("mean impacts per initial condition", (double)n.impacts / (double)n.cells,
                 "impacts", 0);
    bench_report("job memory per cell (code+impacts+order)", 9, "bytes", 0);
    bench_report("job grid memory, computed", 9.0 * 360000 / 1048576.0, "MB", "target <= 16 MB");
    bench_report("RSS growth during the job", rss1 - rss0, "MB", 0);
    snprintf(note, sizeof note, "A %.4f  B %.4f  Sb %.4f  Sbb %.4f",
             (double)n.attr[0] / (double)n.cells, (double)n.attr[1] / (double)n.cells, sb, sbb);
    bench_report("fractions and entropy", 0, "", note);
    basin_map_free(&m);
}

BENCH(uncertainty_defaults_paper)
{
    struct model_params p = model_paper_params();
    struct attr_config c = attr_default_config();
    static struct attr_set set;
    double t0 = bench_now(), c0 = cpu_now();
    attr_find(&p, &c, &set);
    struct basin_attr_ctx ctx = {.set = &set, .s0 = -0.5, .max_impacts = c.max_impacts};
    struct unc_config u = unc_default_config();
    struct unc_job *j = unc_job_new(&u, basin_attr_classify, &ctx);
    unc_job_run(j, 0, 0);
    struct unc_result r;
    unc_job_result(j, &r);
    unc_job_free(j);
    double t = bench_now() - t0, cpu = cpu_now() - c0;
    char note[160];
    snprintf(note, sizeof note, "3000 ICs x 25, bootstrap 200; target <= 10 s");
    bench_report("rattle uncertainty defaults, wall", t, "s", note);
    bench_report("rattle uncertainty defaults, CPU / threads", cpu / jobs_default_threads(), "s",
                 "the wall on an idle machine");
    bench_report("impacts per second", (double)r.impacts / r.seconds / 1e6, "M/s", 0);
    bench_report("mean impacts per classification", (double)r.impacts / (3000.0 * 25), "impacts", 0);
    snprintf(note, sizeof note, "fit err %.4f, bootstrap err %.4f", r.fit.slope_err, r.bootstrap_err);
    bench_report("uncertainty exponent", r.fit.slope, "", note);
}

/* Rounds of the A/B benchmarks below (BENCH_ROUNDS in the environment,
 * default 5): exact and memo alternate, medians reported. */
static int bench_rounds(void)
{
    const char *r = getenv("BENCH_ROUNDS");
    int n = r ? atoi(r) : 5;
    return n < 1 ? 1 : n > 50 ? 50 : n;
}

/* The basin memo (basin_job_set_memo) against the exact map, alternated in
 * one process: CPU seconds (all threads) of each, impacts, cells whose
 * labels differ, the memo's lookups and hits.  Grid side from
 * BENCH_BASIN_SIDE (default 300). */
static double memo_run(const struct attr_set *set, const struct basin_spec *s, int memo,
                       struct basin_map *m, struct basin_memo_stats *st)
{
    struct basin_job *j = basin_job_new(set, s, 0, 0, 0, 0);
    basin_job_set_memo(j, memo);
    double c0 = cpu_now();
    basin_job_run(j, jobs_default_threads(), 0);
    double c = cpu_now() - c0;
    basin_job_map(j, m);
    basin_job_memo_stats(j, st);
    basin_job_free(j);
    return c;
}

BENCH(basin_memo_vs_exact)
{
    struct model_params p = model_paper_params();
    struct attr_config c = attr_default_config();
    static struct attr_set set;
    attr_find(&p, &c, &set);
    struct basin_spec s = basin_default_spec();
    const char *side = getenv("BENCH_BASIN_SIDE");
    s.width = s.height = side && atoi(side) >= 16 ? atoi(side) : 300;
    int R = bench_rounds();
    double ce[50], cm[50], ratio[50];
    struct basin_map ex, me;
    struct basin_memo_stats st = {0, 0}, st0;
    for (int k = 0; k < R; k++) {
        if (k)
            basin_map_free(&ex), basin_map_free(&me);
        if (k % 2 == 0) {
            ce[k] = memo_run(&set, &s, 0, &ex, &st0);
            cm[k] = memo_run(&set, &s, 1, &me, &st);
        } else {
            cm[k] = memo_run(&set, &s, 1, &me, &st);
            ce[k] = memo_run(&set, &s, 0, &ex, &st0);
        }
        ratio[k] = cm[k] / ce[k];
    }
    struct basin_counts ne, nm;
    basin_map_count(&ex, &ne);
    basin_map_count(&me, &nm);
    long long differ = 0, cells = (long long)s.width * s.height;
    for (long long k = 0; k < cells; k++)
        differ += ex.code[k] != me.code[k];
    char name[96], note[160];
    snprintf(name, sizeof name, "%dx%d exact, CPU (median of %d)", s.width, s.height, R);
    bench_report(name, bench_median(ce, R), "s", 0);
    snprintf(name, sizeof name, "%dx%d memo, CPU (median of %d)", s.width, s.height, R);
    snprintf(note, sizeof note, "median ratio memo/exact %.3f; impacts %.3f (%llu / %llu)",
             bench_median(ratio, R), (double)nm.impacts / (double)ne.impacts,
             (unsigned long long)nm.impacts, (unsigned long long)ne.impacts);
    bench_report(name, bench_median(cm, R), "s", note);
    snprintf(note, sizeof note, "%lld of %lld cells; A %.4f (exact %.4f)", differ, cells,
             (double)nm.attr[0] / (double)cells, (double)ne.attr[0] / (double)cells);
    bench_report("  memo, cells differing from exact", 100.0 * (double)differ / (double)cells, "%",
                 note);
    snprintf(note, sizeof note, "%llu lookups, %llu cells ended by a hit",
                 (unsigned long long)st.lookups, (unsigned long long)st.hits);
    bench_report("  memo, lookups that hit",
                 st.lookups ? 100.0 * (double)st.hits / (double)st.lookups : 0, "%", note);
    /* what a lookup costs: the memo's CPU beyond the exact map's per impact */
    double extra = bench_median(cm, R) -
                   bench_median(ce, R) * (double)nm.impacts / (double)ne.impacts;
    snprintf(note, sizeof note, "(memo CPU - exact CPU x impacts ratio) / lookups; a hit saves %.0f impacts",
             st.hits ? ((double)ne.impacts - (double)nm.impacts) / (double)st.hits : 0.0);
    bench_report("  memo, CPU per lookup", st.lookups ? 1e9 * extra / (double)st.lookups : 0, "ns",
                 note);
    basin_map_free(&ex);
    basin_map_free(&me);
}

/* The explorer's basin grid (2 x 256 x 256 over |v| <= 2.5, budget 3000:
 * engine.h) filled exactly and with the memo (basin_hop_grid_fill),
 * alternated; then the labels of noisy orbits' states (the engine's
 * hop_grid_lookup) from each grid, against each other and against the
 * exact classification of the state; and what a lazy fill would cost: the
 * distinct cells those lookups read (each state's cell and its 8
 * neighbours), times the exact fill's CPU per cell. */
BENCH(basin_hop_grid_memo)
{
    struct model_params p = model_paper_params();
    struct attr_config c = attr_default_config();
    static struct attr_set set;
    attr_find(&p, &c, &set);
    const int N = 256;
    const double VMAX = 2.5;
    int R = bench_rounds();
    double ce[50], cm[50], ratio[50];
    struct hop_grid ge, gm;
    struct basin_memo_stats st = {0, 0};
    for (int k = 0; k < R; k++) {
        if (k)
            hop_grid_free(&ge), hop_grid_free(&gm);
        hop_grid_init(&ge, N, N, VMAX, 3000);
        hop_grid_init(&gm, N, N, VMAX, 3000);
        for (int o = 0; o < 2; o++) {
            double c0 = cpu_now();
            if ((o == 0) == (k % 2 == 0)) {
                basin_hop_grid_fill(&ge, &set, 0, jobs_default_threads(), 0, 0, 0);
                ce[k] = cpu_now() - c0;
            } else {
                basin_hop_grid_fill(&gm, &set, 1, jobs_default_threads(), 0, 0, &st);
                cm[k] = cpu_now() - c0;
            }
        }
        ratio[k] = cm[k] / ce[k];
    }
    uint64_t cells = hop_grid_cells(&ge), differ = 0;
    for (uint64_t i = 0; i < cells; i++)
        differ += ge.cell[i] != gm.cell[i];
    char name[128], note[192];
    snprintf(name, sizeof name, "2x%dx%d grid exact, CPU (median of %d)", N, N, R);
    bench_report(name, bench_median(ce, R), "s", 0);
    snprintf(name, sizeof name, "2x%dx%d grid memo, CPU (median of %d)", N, N, R);
    snprintf(note, sizeof note, "median ratio memo/exact %.3f", bench_median(ratio, R));
    bench_report(name, bench_median(cm, R), "s", note);
    snprintf(note, sizeof note, "%llu of %llu; %llu lookups, %llu cells ended by a hit",
             (unsigned long long)differ, (unsigned long long)cells,
             (unsigned long long)st.lookups, (unsigned long long)st.hits);
    bench_report("  memo grid, cells differing", 100.0 * (double)differ / (double)cells, "%", note);
    double per_cell = bench_median(ce, R) / (double)cells;
    const double sigmas[3] = {0.005, 0.01, 0.02};
    uint8_t *touched = calloc((size_t)cells, 1);
    for (int si = 0; si < 3; si++) {
        memset(touched, 0, (size_t)cells);
        long total = 0, conf_e = 0, conf_m = 0, disagree = 0, wrong_e = 0, wrong_m = 0;
        long ntouched = 0;
        for (int a = 0; a < 2; a++) {
            struct map_state x = set.a[a].cyc.pts[0];
            struct orbit o;
            orbit_init(&o, &p, sigmas[si], 3, (uint64_t)a, x.s, x.v, x.phase, 0);
            for (int n = 0; n < 100000; n++) {
                enum map_status r = orbit_advance(&o, 0);
                if (r != MAP_OK && r != MAP_STUCK)
                    break;
                /* the cells a lookup reads */
                int w = o.st.s > -0.5 ? 0 : 1;
                double av = w == 0 ? o.st.v : -o.st.v;
                if (av > 0 && av <= VMAX) {
                    int iv = (int)(av / VMAX * N), ip;
                    if (iv >= N)
                        iv = N - 1;
                    ip = (int)(o.st.phase / MODEL_TWO_PI * N);
                    if (ip >= N)
                        ip = N - 1;
                    for (int dv = -1; dv <= 1; dv++)
                        for (int dp = -1; dp <= 1; dp++) {
                            int jv = iv + dv, jp = (ip + dp + N) % N;
                            if (jv < 0 || jv >= N)
                                continue;
                            size_t ci = ((size_t)w * N + (size_t)jv) * N + (size_t)jp;
                            ntouched += !touched[ci];
                            touched[ci] = 1;
                        }
                }
                if (n % 20)
                    continue;
                total++;
                int le = hop_grid_lookup(&ge, &o.st), lm = hop_grid_lookup(&gm, &o.st);
                disagree += le != lm;
                if (le == HOP_BASIN_UNCERTAIN && lm == HOP_BASIN_UNCERTAIN)
                    continue;
                int truth = attr_classify_state(&set, &o.st, 3000, 0, 0, 0);
                if (le != HOP_BASIN_UNCERTAIN) {
                    conf_e++;
                    wrong_e += le != truth;
                }
                if (lm != HOP_BASIN_UNCERTAIN) {
                    conf_m++;
                    wrong_m += lm != truth;
                }
            }
        }
        snprintf(name, sizeof name, "  sigma %g: labels memo grid != exact grid", sigmas[si]);
        snprintf(note, sizeof note, "of %ld states of orbits from A and B, 1e5 impacts each", total);
        bench_report(name, 100.0 * (double)disagree / (double)total, "%", note);
        snprintf(name, sizeof name, "  sigma %g: confident exact / memo", sigmas[si]);
        snprintf(note, sizeof note, "memo %.1f %%; wrong vs classification: exact %.2f %%, memo %.2f %%",
                 100.0 * (double)conf_m / (double)total,
                 conf_e ? 100.0 * (double)wrong_e / (double)conf_e : 0.0,
                 conf_m ? 100.0 * (double)wrong_m / (double)conf_m : 0.0);
        bench_report(name, 100.0 * (double)conf_e / (double)total, "%", note);
        snprintf(name, sizeof name, "  sigma %g: lazy fill, cells read", sigmas[si]);
        snprintf(note, sizeof note, "%.1f %% of the grid; ~%.2f CPU-s at the exact fill's %.0f us per cell",
                 100.0 * (double)ntouched / (double)cells, per_cell * (double)ntouched, 1e6 * per_cell);
        bench_report(name, (double)ntouched, "cells", note);
    }
    free(touched);
    hop_grid_free(&ge);
    hop_grid_free(&gm);
}
