/* test_job_hop.c: the sigma x seeds sweep (hopsweep.h): thread-count
 * independence, reading while running, cancel, the physics checks of the
 * brief that are properties rather than numbers (no hop without noise,
 * leaving A with strong noise, robustness to tol and K).  Also run under
 * ThreadSanitizer (the name contains "job"); sizes are kept small. */
#include "fixtures.h"
#include "testlib.h"

#include <pthread.h>
#include <string.h>
#include <time.h>

#include "attr.h"
#include "basin.h"
#include "hopsweep.h"

/* one attractor set for all tests (attr_find costs ~0.1 s) */
static struct hopsweep *make(const double *sig, int nsig, int seeds, uint64_t impacts,
                             double tol, int K, int threads)
{
    struct hopsweep_config cfg;
    hopsweep_default_config(&cfg);
    cfg.sigma = sig;
    cfg.nsigma = nsig;
    cfg.seeds = seeds;
    cfg.impacts = impacts;
    cfg.rule.tol = tol;
    cfg.rule.confirm = K;
    cfg.threads = threads;
    char err[256];
    struct hopsweep *hs = hopsweep_create(&cfg, fixture_paper_set(), err, sizeof err);
    CHECK_MSG(hs != 0, "hopsweep_create: %s", err);
    return hs;
}

static int same_stats(const struct hop_stats *a, const struct hop_stats *b)
{
    if (a->impacts != b->impacts || a->hops != b->hops || a->returns != b->returns ||
        a->open_label != b->open_label || a->open_length != b->open_length)
        return 0;
    if (memcmp(&a->transient_fraction, &b->transient_fraction, sizeof(double)) ||
        memcmp(&a->lyapunov_max, &b->lyapunov_max, sizeof(double)))
        return 0;
    for (int i = 0; i < HOP_MAX_ATTR; i++)
        if (a->residences[i] != b->residences[i] ||
            memcmp(&a->residence_mean[i], &b->residence_mean[i], sizeof(double)) ||
            memcmp(&a->residence_err[i], &b->residence_err[i], sizeof(double)) ||
            memcmp(&a->time_fraction[i], &b->time_fraction[i], sizeof(double)))
            return 0;
    return 1;
}

TEST_THREADS(job_hop_same_on_1_and_2_threads)
{
    const double sig[] = {0.008, 0.02, 0.05};
    struct hopsweep *h1 = make(sig, 3, 3, 8000, 0.1, 10, 1);
    struct hopsweep *h2 = make(sig, 3, 3, 8000, 0.1, 10, 2);
    if (!h1 || !h2)
        return;
    CHECK(hopsweep_run(h1, 0, 0) == 0);
    CHECK(hopsweep_run(h2, 0, 0) == 0);
    for (int i = 0; i < hopsweep_nruns(h1); i++) {
        struct hopsweep_run r1, r2;
        CHECK(hopsweep_get_run(h1, i, &r1) && hopsweep_get_run(h2, i, &r2));
        CHECK_MSG(same_stats(&r1.st, &r2.st), "run %d differs between 1 and 2 threads", i);
    }
    int hops = 0;
    for (int j = 0; j < 3; j++) {
        struct hopsweep_point p1, p2;
        CHECK_INT(hopsweep_point(h1, j, &p1), 3);
        CHECK_INT(hopsweep_point(h2, j, &p2), 3);
        CHECK_MSG(same_stats(&p1.st, &p2.st), "sigma %g differs", sig[j]);
        CHECK(memcmp(&p1.lyapunov_mean, &p2.lyapunov_mean, sizeof(double)) == 0);
        CHECK(memcmp(p1.pool.a, p2.pool.a, sizeof p1.pool.a) == 0);  /* histograms */
        hops += (int)p1.st.hops;
    }
    CHECK(hops > 0);      /* the comparison saw something happen */
    CHECK(memcmp(&(double){hopsweep_onset(h1)}, &(double){hopsweep_onset(h2)}, sizeof(double)) == 0);
    hopsweep_destroy(h1);
    hopsweep_destroy(h2);
}

/* Without noise a start on A stays on A; distinct seeds change nothing. */
TEST_THREADS(job_hop_no_noise_no_hop)
{
    const double sig[] = {0.0};
    struct hopsweep *hs = make(sig, 1, 2, 20000, 0.1, 10, 2);
    if (!hs)
        return;
    CHECK(hopsweep_run(hs, 0, 0) == 0);
    struct hopsweep_point p;
    hopsweep_point(hs, 0, &p);
    int a = attr_by_label(hopsweep_attrs(hs), "A");
    CHECK_INT(p.st.hops, 0);
    CHECK_INT(p.st.impacts, 40000);
    CHECK_NEAR(p.st.time_fraction[a], 1, 0);
    CHECK(p.lyapunov_mean < 0);
    CHECK(isnan(hopsweep_onset(hs)));
    CHECK_NEAR(p.st.hop_rate_upper95 * 40000, 2.995732273553991, 1e-9);
    hopsweep_destroy(hs);
}

/* Strong noise (5%): the orbit leaves A within the budget. */
TEST(job_hop_strong_noise_leaves_A)
{
    const double sig[] = {0.05};
    struct hopsweep *hs = make(sig, 1, 1, 20000, 0.1, 10, 1);
    if (!hs)
        return;
    CHECK(hopsweep_run(hs, 0, 0) == 0);
    struct hopsweep_run r;
    CHECK(hopsweep_get_run(hs, 0, &r));
    int a = attr_by_label(hopsweep_attrs(hs), "A");
    CHECK(r.st.hops >= 1);
    CHECK(r.st.time_fraction[a] < 0.9);
    CHECK_NEAR(hopsweep_onset(hs), 0.05, 0);
    hopsweep_destroy(hs);
}

/* Robustness of the statistics to the rule (MODEL.md): in the alternation
 * regime (sigma = 0.01) the hop count moves by less than 25% when tol
 * halves or K doubles, and the time on A by less than 0.05. */
TEST_THREADS(job_hop_robust_to_tol_and_confirm)
{
    const double sig[] = {0.01};
    struct { double tol; int K; } rule[3] = {{0.1, 10}, {0.05, 10}, {0.1, 20}};
    double hops[3], ta[3];
    for (int k = 0; k < 3; k++) {
        struct hopsweep *hs = make(sig, 1, 2, 40000, rule[k].tol, rule[k].K, 2);
        if (!hs)
            return;
        CHECK(hopsweep_run(hs, 0, 0) == 0);
        struct hopsweep_point p;
        hopsweep_point(hs, 0, &p);
        hops[k] = (double)p.st.hops;
        ta[k] = p.st.time_fraction[attr_by_label(hopsweep_attrs(hs), "A")];
        hopsweep_destroy(hs);
    }
    CHECK(hops[0] >= 20);
    for (int k = 1; k < 3; k++) {
        CHECK_MSG(fabs(hops[k] / hops[0] - 1) < 0.25, "hops %g (tol %g, K %d) vs %g", hops[k],
                  rule[k].tol, rule[k].K, hops[0]);
        CHECK_NEAR(ta[k], ta[0], 0.05);
    }
}

struct bg {
    struct hopsweep *hs;
    atomic_int *cancel;
    int rc;
};

static void *bg_main(void *arg)
{
    struct bg *b = arg;
    b->rc = hopsweep_run(b->hs, 0, b->cancel);
    return 0;
}

/* A view reads points and runs while the sweep runs on another thread. */
TEST_THREADS(job_hop_read_while_running)
{
    const double sig[] = {0.005, 0.01, 0.02, 0.04};
    struct hopsweep *hs = make(sig, 4, 3, 6000, 0.1, 10, 2);
    if (!hs)
        return;
    struct bg b = {hs, 0, -2};
    pthread_t th;
    pthread_create(&th, 0, bg_main, &b);
    int last = 0, monotone = 1;
    for (;;) {
        int d = hopsweep_runs_done(hs);
        monotone &= d >= last;
        last = d;
        uint64_t imp = 0;
        for (int j = 0; j < 4; j++) {
            struct hopsweep_point p;
            int sd = hopsweep_point(hs, j, &p);
            imp += p.st.impacts;
            CHECK(p.st.impacts == (uint64_t)sd * 6000);
        }
        (void)hopsweep_onset(hs);
        (void)hopsweep_impacts_done(hs);
        CHECK(imp <= 12 * 6000);
        if (d == hopsweep_nruns(hs))
            break;
        nanosleep(&(struct timespec){0, 1000000}, 0);   /* a view's frame, not a spin */
    }
    pthread_join(th, 0);
    CHECK_INT(b.rc, 0);
    CHECK(monotone);
    CHECK_INT(hopsweep_impacts_done(hs), 12 * 6000);
    hopsweep_destroy(hs);
}

/* Cancel stops the sweep with nothing half recorded; a second call resumes. */
TEST_THREADS(job_hop_cancel_and_resume)
{
    const double sig[] = {0.01, 0.02};
    struct hopsweep *hs = make(sig, 2, 2, 5000, 0.1, 10, 2);
    if (!hs)
        return;
    atomic_int cancel;
    atomic_init(&cancel, 1);
    CHECK(hopsweep_run(hs, 0, &cancel) == -1);
    CHECK_INT(hopsweep_runs_done(hs), 0);
    atomic_store(&cancel, 0);
    CHECK(hopsweep_run(hs, 0, &cancel) == 0);
    CHECK_INT(hopsweep_runs_done(hs), 4);
    hopsweep_destroy(hs);
}

TEST(job_hop_bad_config)
{
    const double sig[] = {0.01}, badsig[] = {1.0};
    struct hopsweep_config cfg;
    char err[256];
    hopsweep_default_config(&cfg);
    cfg.sigma = sig;
    cfg.nsigma = 1;
    cfg.start = "C";
    CHECK(hopsweep_create(&cfg, fixture_paper_set(), err, sizeof err) == 0);
    CHECK_MSG(strstr(err, "no periodic attractor C") != 0, "err: %s", err);
    cfg.start = "A";
    cfg.seeds = 0;
    CHECK(hopsweep_create(&cfg, fixture_paper_set(), err, sizeof err) == 0);
    cfg.seeds = 1;
    cfg.impacts = 0;
    CHECK(hopsweep_create(&cfg, fixture_paper_set(), err, sizeof err) == 0);
    cfg.impacts = 10;
    cfg.sigma = badsig;
    CHECK(hopsweep_create(&cfg, fixture_paper_set(), err, sizeof err) == 0);
    cfg.sigma = sig;
    cfg.rule.tol = 0;
    CHECK(hopsweep_create(&cfg, fixture_paper_set(), err, sizeof err) == 0);
}

/* The grid job gives the same cells on 1 and 2 threads. */
TEST_THREADS(job_hop_grid_fill_threads)
{
    struct hop_grid g1, g2;
    hop_grid_init(&g1, 6, 10, 3.0, 2000);
    hop_grid_init(&g2, 6, 10, 3.0, 2000);
    CHECK(basin_hop_grid_fill(&g1, fixture_paper_set(), 0, 1, 0, 0, 0) == 0);
    CHECK(basin_hop_grid_fill(&g2, fixture_paper_set(), 0, 2, 0, 0, 0) == 0);
    CHECK(memcmp(g1.cell, g2.cell, (size_t)hop_grid_cells(&g1)) == 0);
    int known = 0;
    for (uint64_t i = 0; i < hop_grid_cells(&g1); i++)
        known += g1.cell[i] >= 0;
    CHECK(known > 0);
    hop_grid_free(&g1);
    hop_grid_free(&g2);
}
