/* bench_basin.c: the basin grid and the uncertainty exponent at the paper's
 * parameters (targets: 600 x 600 <= 15 s wall on 2 cores, first
 * coarse picture <= 0.5 s, grid memory <= 16 MB, `rattle uncertainty`
 * defaults <= 10 s).  Figures, not tests. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "attr.h"
#include "basin.h"
#include "benchlib.h"
#include "jobs.h"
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
