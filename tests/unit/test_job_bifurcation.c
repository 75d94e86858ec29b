/* test_job_bifurcation.c: the bifurcation-diagram job (include/bifurcation.h).
 * Case names contain "job", so they also run under ThreadSanitizer. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bifurcation.h"
#include "map.h"
#include "testlib.h"

static struct bif *make(const struct bif_config *c)
{
    const char *err = 0;
    struct bif *b = bif_create(c, &err);
    CHECK_MSG(b != 0, "bif_create: %s", err ? err : "?");
    return b;
}

/* 1 if the two jobs' results are bit for bit the same. */
static int same_results(const struct bif *a, const struct bif *b)
{
    int n = bif_ncolumns(a), pts = bif_config_of(a)->points;
    if (n != bif_ncolumns(b))
        return 0;
    for (int i = 0; i < n; i++) {
        const struct bif_column *x = bif_column(a, i), *y = bif_column(b, i);
        if (x->alpha != y->alpha || x->q != y->q || x->m != y->m || x->lower != y->lower ||
            x->npoints != y->npoints || x->status != y->status)
            return 0;
        if (memcmp(bif_tau_mod(a, i), bif_tau_mod(b, i), sizeof(double) * (size_t)pts) ||
            memcmp(bif_v(a, i), bif_v(b, i), sizeof(double) * (size_t)pts) ||
            memcmp(bif_wall(a, i), bif_wall(b, i), (size_t)pts))
            return 0;
    }
    return 1;
}

TEST_THREADS(job_bifurcation_thread_count_independent)
{
    for (int noisy = 0; noisy < 2; noisy++) {
        struct bif_config c;
        bif_default_config(&c);
        c.columns = 48;
        c.transient = 400;
        c.points = 120;
        c.sigma = noisy ? 0.01 : 0;
        struct bif *a = make(&c), *b = make(&c);
        if (!a || !b)
            return;
        CHECK_INT(bif_run(a, 1, 0, 0), 0);
        CHECK_INT(bif_run(b, 2, 0, 0), 0);
        CHECK(same_results(a, b));
        CHECK_INT(bif_done_count(a), 48);
        for (int i = 0; i < 48; i++)
            CHECK(bif_column_done(b, i));
        CHECK(bif_column(a, 0)->alpha == 1.5);
        CHECK(bif_column(a, 47)->alpha == 2.5);
        bif_free(a);
        bif_free(b);
    }
}

static const struct bif_column *one_column(double alpha, struct bif **keep)
{
    struct bif_config c;
    bif_default_config(&c);
    c.alpha_lo = c.alpha_hi = alpha;
    c.columns = 1;
    struct bif *b = make(&c);
    *keep = b;
    if (!b)
        return 0;
    CHECK_INT(bif_run(b, 1, 0, 0), 0);
    return bif_column(b, 0);
}

TEST(job_bifurcation_period5_at_1985)
{
    struct bif *b;
    const struct bif_column *col = one_column(1.985, &b);
    if (!col)
        return;
    CHECK_INT(col->q, 5);
    CHECK_INT(col->m, 1);
    CHECK_INT(col->lower, 3); /* attractor A (attr.h's labelling rule) */
    CHECK_INT(col->npoints, BIF_POINTS);
    CHECK_INT(col->status, MAP_OK);
    /* five distinct phases, each repeated */
    const double *t = bif_tau_mod(b, 0);
    for (int k = 5; k < col->npoints; k++)
        CHECK_NEAR(t[k], t[k - 5], 1e-6);
    bif_free(b);
}

TEST(job_bifurcation_chaotic_at_195)
{
    struct bif *b;
    const struct bif_column *col = one_column(1.95, &b);
    if (!col)
        return;
    CHECK_INT(col->q, 0);
    CHECK_INT(col->m, 0);
    CHECK_INT(col->npoints, BIF_POINTS);
    /* the points spread over the section: not a handful of values */
    const double *t = bif_tau_mod(b, 0);
    double lo = t[0], hi = t[0];
    for (int k = 1; k < col->npoints; k++) {
        lo = t[k] < lo ? t[k] : lo;
        hi = t[k] > hi ? t[k] : hi;
    }
    CHECK(hi - lo > 1.0);
    bif_free(b);
}

TEST_THREADS(job_bifurcation_cancel_before_start)
{
    struct bif_config c;
    bif_default_config(&c);
    c.transient = 1000000; /* would take minutes */
    struct bif *b = make(&c);
    if (!b)
        return;
    atomic_int cancel;
    atomic_init(&cancel, 1);
    CHECK_INT(bif_run(b, 2, 0, &cancel), -1);
    CHECK_INT(bif_done_count(b), 0);
    CHECK(!bif_column_done(b, 0));
    bif_free(b);
}

TEST(job_bifurcation_coarse_first_order)
{
    struct bif_config c;
    bif_default_config(&c);
    c.points = 2;
    c.transient = 0;
    struct bif *b = make(&c);
    if (!b)
        return;
    int n = bif_ncolumns(b);
    char *seen = calloc((size_t)n, 1);
    int dup = 0;
    for (int k = 0; k < n; k++) {
        int i = bif_order(b, k);
        if (i < 0 || i >= n || seen[i]++)
            dup++;
    }
    CHECK_INT(dup, 0);
    CHECK_INT(bif_order(b, 0), 0);
    CHECK_INT(bif_order(b, 1), 256);
    CHECK_INT(bif_order(b, 2), 128);
    CHECK_INT(bif_order(b, 3), 384);
    /* after the first 16 columns, no gap in alpha wider than 1/8 of the range */
    memset(seen, 0, (size_t)n);
    for (int k = 0; k < 16; k++)
        seen[bif_order(b, k)] = 1;
    int gap = 0, run = 0;
    for (int i = 0; i < n; i++) {
        run = seen[i] ? 0 : run + 1;
        gap = run > gap ? run : gap;
    }
    CHECK(gap <= n / 8);
    free(seen);
    bif_free(b);
}

TEST(job_bifurcation_follow_keeps_the_attractor)
{
    /* follow A down from alpha 1.985 (the default ic lands on A there):
     * it stays on the period-5 orbit with three impacts on s = -1 */
    struct bif_config c;
    bif_default_config(&c);
    c.alpha_lo = 1.965;
    c.alpha_hi = 1.985;
    c.columns = 6;
    c.transient = 500;
    c.points = 60;
    c.mode = BIF_FOLLOW_DOWN;
    struct bif *a = make(&c), *b = make(&c);
    if (!a || !b)
        return;
    CHECK_INT(bif_run(a, 1, 0, 0), 0);
    CHECK_INT(bif_run(b, 2, 0, 0), 0); /* following runs on one thread anyway */
    CHECK(same_results(a, b));
    for (int i = 0; i < c.columns; i++) {
        CHECK_INT(bif_column(a, i)->q, 5);
        CHECK_INT(bif_column(a, i)->lower, 3);
    }
    CHECK_INT(bif_order(a, 0), c.columns - 1);
    bif_free(a);
    bif_free(b);
    /* following up from the same start continues the upper column's state */
    c.mode = BIF_FOLLOW_UP;
    a = make(&c);
    if (!a)
        return;
    CHECK_INT(bif_run(a, 1, 0, 0), 0);
    CHECK_INT(bif_order(a, 0), 0);
    CHECK_INT(bif_done_count(a), c.columns);
    bif_free(a);
}

struct progress_log {
    uint64_t last_done, total;
    int calls;
};

static void log_progress(void *ctx, uint64_t done, uint64_t total)
{
    struct progress_log *p = ctx; /* the pool serialises calls */
    p->last_done = done;
    p->total = total;
    p->calls++;
}

TEST_THREADS(job_bifurcation_progress_and_background_run)
{
    struct bif_config c;
    bif_default_config(&c);
    c.columns = 40;
    c.transient = 300;
    c.points = 50;
    struct bif *b = make(&c);
    if (!b)
        return;
    struct progress_log log = {0};
    struct job_sink sink = {log_progress, &log};
    CHECK_INT(bif_run(b, 2, &sink, 0), 0);
    CHECK(log.calls >= 1);
    CHECK_INT(log.last_done, 40);
    CHECK_INT(log.total, 40);
    /* in the background, read columns as they complete (release/acquire) */
    struct bif *d = make(&c);
    if (!d)
        return;
    CHECK_INT(job_start(bif_lifecycle(d), 2, 0), 0);
    double sum = 0;
    int seen = 0;
    char *got = calloc(40, 1);
    while (seen < 40) {
        for (int i = 0; i < 40; i++)
            if (!got[i] && bif_column_done(d, i)) {
                got[i] = 1;
                seen++;
                const double *t = bif_tau_mod(d, i);
                for (int k = 0; k < bif_column(d, i)->npoints; k++)
                    sum += t[k];
            }
        if (!job_running(bif_lifecycle(d)) && seen < 40) {
            for (int i = 0; i < 40; i++)
                if (!got[i])
                    CHECK_MSG(bif_column_done(d, i), "column %d not done after the run", i);
            break;
        }
        struct timespec ts = {0, 1000000L};
        nanosleep(&ts, 0);
    }
    CHECK_INT(job_wait(bif_lifecycle(d)), 0);
    CHECK(sum > 0);
    CHECK(same_results(b, d));
    free(got);
    bif_free(d);
    /* cancel in flight: returns, and what is done is done */
    c.columns = 400;
    c.transient = 200000;
    d = make(&c);
    if (!d)
        return;
    CHECK_INT(job_start(bif_lifecycle(d), 2, 0), 0);
    CHECK_INT(job_start(bif_lifecycle(d), 2, 0), -1); /* one run at a time (minutes of work) */
    CHECK_INT(bif_run(d, 2, 0, 0), -1);
    job_cancel(bif_lifecycle(d));
    int rc = job_wait(bif_lifecycle(d));
    CHECK(rc == -1 || rc == 0);
    CHECK(bif_done_count(d) <= 400);
    bif_free(d);
    /* bif_free of a running job cancels and joins it */
    d = make(&c);
    if (d && job_start(bif_lifecycle(d), 2, 0) == 0)
        bif_free(d);
    bif_free(b);
}

TEST(job_bifurcation_refuses_bad_config)
{
    struct bif_config c;
    bif_default_config(&c);
    const char *err = 0;
    c.alpha_lo = 2.5;
    c.alpha_hi = 1.5;
    CHECK(bif_create(&c, &err) == 0);
    CHECK(err != 0);
    bif_default_config(&c);
    c.columns = 0;
    CHECK(bif_config_check(&c) != 0);
    bif_default_config(&c);
    c.columns = 100000;
    c.points = 1000;
    CHECK(bif_config_check(&c) != 0);
    bif_default_config(&c);
    c.p.r = 1;
    CHECK(bif_config_check(&c) != 0);
    bif_default_config(&c);
    c.sigma = -0.1;
    CHECK(bif_config_check(&c) != 0);
    bif_default_config(&c);
    CHECK(bif_config_check(&c) == 0);
    CHECK_NEAR(bif_alpha(&c, 200), 1.5 + 200.0 / 399.0, 1e-15);
}
