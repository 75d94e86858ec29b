/* Tests of the basin job (src/jobs/basin.c, src/cli/basin_files.c): the grid, tiles,
 * thread independence, coarse-first order, cancel, reading while running,
 * basin entropy against hand-computed values, fractions against an
 * independent random sample, and the tile file round trip.  Names contain
 * "job" so they also run under ThreadSanitizer. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "../../src/cli/basin_files.h" /* the tile file: CLI-private */
#include "testlib.h"

/* ---- synthetic classifiers ------------------------------------------------ */

/* A pure, cheap, position-dependent code with a few outcomes, and an
 * "impacts" that depends on the cell too, so any mix-up shows. */
static int synth_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    (void)ctx;
    double x = sin(3.1 * v0) + cos(2.3 * tau0) + 0.3 * sin(17 * v0 * tau0);
    int code = x > 0.6 ? 0 : x > -0.4 ? 1 : x > -1.2 ? ATTR_UNRESOLVED : ATTR_NEW_CYCLE;
    *impacts = 1 + (int)(fabs(x) * 1000);
    return code;
}

static struct basin_spec small_spec(int w, int h)
{
    struct basin_spec s = basin_default_spec();
    s.width = w;
    s.height = h;
    return s;
}

static void run_synth(const struct basin_spec *s, int row0, int rows, int threads,
                      struct basin_map *m)
{
    struct basin_job *j = basin_job_new(0, s, row0, rows, synth_classify, 0);
    CHECK(j != 0);
    if (!j)
        return;
    CHECK_INT(basin_job_run(j, threads, 0), 0);
    CHECK_INT(basin_job_map(j, m), 0);
    basin_job_free(j);
}

TEST(job_basin_spec_and_tiles)
{
    struct basin_spec s = basin_default_spec();
    CHECK_INT(s.width, 600);
    CHECK_INT(s.height, 600);
    CHECK_INT(basin_spec_check(&s, 0), 0);
    const char *why = 0;
    struct basin_spec b = s;
    b.width = 0;
    CHECK_INT(basin_spec_check(&b, &why), -1);
    CHECK(why != 0);
    b = s;
    b.v0_lo = 3, b.v0_hi = -3;
    CHECK_INT(basin_spec_check(&b, 0), -1);
    b = s;
    b.tau0_hi = b.tau0_lo;
    CHECK_INT(basin_spec_check(&b, 0), -1);
    b = s;
    b.width = b.height = 20000;
    CHECK_INT(basin_spec_check(&b, 0), -1);
    b = s;
    b.v0_hi = (double)NAN;
    CHECK_INT(basin_spec_check(&b, 0), -1);
    CHECK(basin_job_new(0, &b, 0, 0, synth_classify, 0) == 0);
    /* cell centres */
    CHECK_NEAR(basin_cell_v0(&s, 0), -3 + 0.005, 1e-15);
    CHECK_NEAR(basin_cell_v0(&s, 599), 3 - 0.005, 1e-14);
    CHECK_NEAR(basin_cell_tau0(&s, 0), MODEL_TWO_PI / 1200, 1e-15);
    /* locating a point: every cell centre is in its own cell */
    int li, lj;
    for (int i = 0; i < 600; i += 37)
        for (int jj = 0; jj < 600; jj += 41) {
            CHECK_INT(basin_spec_locate(&s, basin_cell_v0(&s, i), basin_cell_tau0(&s, jj), &li, &lj), 0);
            CHECK_INT(li, i);
            CHECK_INT(lj, jj);
        }
    CHECK_INT(basin_spec_locate(&s, 3, MODEL_TWO_PI, &li, &lj), 0);
    CHECK_INT(li, 599);
    CHECK_INT(lj, 599);
    CHECK_INT(basin_spec_locate(&s, -3.0001, 1, &li, &lj), -1);
    CHECK_INT(basin_spec_locate(&s, 0, (double)NAN, &li, &lj), -1);
    /* tiles: bad K/N, then exact cover */
    int r0, nr;
    CHECK_INT(basin_tile_rows(600, 3, 2, &r0, &nr), -1);
    CHECK_INT(basin_tile_rows(600, 0, 4, &r0, &nr), -1);
    CHECK_INT(basin_tile_rows(5, 1, 6, &r0, &nr), -1);
    for (int n = 1; n <= 7; n++) {
        int next = 0;
        for (int k = 1; k <= n; k++) {
            CHECK_INT(basin_tile_rows(20, k, n, &r0, &nr), 0);
            CHECK_INT(r0, next);
            CHECK(nr >= 1);
            next = r0 + nr;
        }
        CHECK_INT(next, 20);
    }
}

/* a job cancelled before it starts runs nothing */
TEST(job_basin_cancel_before_start)
{
    struct basin_spec s = small_spec(70, 45);
    struct basin_job *j = basin_job_new(0, &s, 0, 0, synth_classify, 0);
    CHECK(j != 0);
    CHECK_INT(basin_job_levels_done(j), 0);
    CHECK_INT(basin_job_peek(j, 3, 3), BASIN_PENDING);
    CHECK(!job_finished(basin_lifecycle(j)));
    basin_job_cancel(j);
    CHECK_INT(basin_job_run(j, 1, 0), -1);
    uint64_t done, total;
    job_progress(basin_lifecycle(j), &done, &total);
    CHECK_INT(done, 0);
    CHECK_INT(total, 70 * 45);
    CHECK(job_finished(basin_lifecycle(j)));
    struct basin_map m;
    CHECK_INT(basin_job_map(j, &m), -1);
    basin_job_free(j);
}

/* progress sink that cancels the job after the first level */
struct level_cancel {
    struct basin_job *job;
    int levels_seen;
};

static void level_cancel_report(void *ctx, uint64_t done, uint64_t total)
{
    (void)done;
    (void)total;
    struct level_cancel *lc = ctx;
    int L = basin_job_levels_done(lc->job);
    if (L >= 1) {
        lc->levels_seen = L;
        basin_job_cancel(lc->job);
    }
}

/* a classifier slow enough that the 50 ms progress reports come often */
static int slow_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    volatile double acc = 0;
    for (int k = 0; k < 20000; k++)
        acc += sin(k * 1e-3);
    (void)acc;
    return synth_classify(ctx, v0, tau0, impacts);
}

TEST(job_basin_progressive_peek)
{
    struct basin_spec s = small_spec(70, 45);
    struct basin_job *j = basin_job_new(0, &s, 0, 0, slow_classify, 0);
    struct level_cancel lc = {j, 0};
    struct job_sink sink = {level_cancel_report, &lc};
    int rc = basin_job_run(j, 1, &sink);
    uint64_t done, total;
    job_progress(basin_lifecycle(j), &done, &total);
    if (rc == 0) {
        /* the whole grid finished between two reports (a fast machine):
         * nothing to check about partial pictures */
        CHECK_INT(done, total);
    } else {
        CHECK(done < total);
        CHECK(lc.levels_seen >= 1);
        CHECK(basin_job_levels_done(j) >= 1);
        /* the stride-16 lattice is complete ... */
        for (int jj = 0; jj < 45; jj += 16)
            for (int i = 0; i < 70; i += 16)
                CHECK(basin_job_cell(j, i, jj, 0) != BASIN_PENDING);
        /* ... so every cell has a coarse value, equal to its lattice point's */
        int pending = 0;
        for (int jj = 0; jj < 45; jj++)
            for (int i = 0; i < 70; i++) {
                int c = basin_job_peek(j, i, jj);
                if (c == BASIN_PENDING)
                    pending++;
                if (basin_job_cell(j, i, jj, 0) == BASIN_PENDING &&
                    basin_job_cell(j, i - i % 2, jj - jj % 2, 0) == BASIN_PENDING &&
                    basin_job_cell(j, i - i % 4, jj - jj % 4, 0) == BASIN_PENDING &&
                    basin_job_cell(j, i - i % 8, jj - jj % 8, 0) == BASIN_PENDING)
                    CHECK_INT(c, basin_job_cell(j, i - i % 16, jj - jj % 16, 0));
            }
        CHECK_INT(pending, 0);
        /* the cells done are those of the first levels: a fine cell is done
         * only if its whole coarse level is */
        int fine_done = 0;
        for (int jj = 0; jj < 45; jj++)
            for (int i = 0; i < 70; i++)
                if ((i % 2 || jj % 2) && basin_job_cell(j, i, jj, 0) != BASIN_PENDING)
                    fine_done++;
        if (basin_job_levels_done(j) < 4)
            CHECK_INT(fine_done, 0);
    }
    struct basin_map m;
    int got = basin_job_map(j, &m) == 0;
    CHECK_INT(got, done == total);
    if (got)
        basin_map_free(&m);
    basin_job_free(j);
}

/* a classifier a tenth as slow: the job of 64 x 40 cells still runs for
 * hundreds of rounds of reads (under TSan; thousands in the plain tree) */
static int brisk_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    volatile double acc = 0;
    for (int k = 0; k < 2000; k++)
        acc += sin(k * 1e-3);
    (void)acc;
    return synth_classify(ctx, v0, tau0, impacts);
}

/* reading cells from another thread while the job runs (TSan checks the
 * publication protocol) */
TEST_THREADS(job_basin_background_read_while_running)
{
    struct basin_spec s = small_spec(64, 40);
    struct basin_job *j = basin_job_new(0, &s, 0, 0, brisk_classify, 0);
    CHECK_INT(job_start(basin_lifecycle(j), 2, 0), 0);
    int seen_partial = 0;
    while (!job_finished(basin_lifecycle(j))) {
        uint64_t done, total;
        job_progress(basin_lifecycle(j), &done, &total);
        if (done > 0 && done < total)
            seen_partial = 1;
        for (int jj = 0; jj < 40; jj += 3)
            for (int i = 0; i < 64; i += 5) {
                int imp;
                int c = basin_job_cell(j, i, jj, &imp);
                if (c != BASIN_PENDING) {
                    int want_imp;
                    int want = synth_classify(0, basin_cell_v0(&s, i), basin_cell_tau0(&s, jj),
                                              &want_imp);
                    CHECK_INT(c, want);
                    CHECK_INT(imp, want_imp);
                }
                (void)basin_job_peek(j, i, jj);
            }
        (void)job_seconds(basin_lifecycle(j));
        (void)basin_job_levels_done(j);
    }
    CHECK_INT(job_wait(basin_lifecycle(j)), 0);
    CHECK_INT(basin_job_levels_done(j), BASIN_LEVELS);
    (void)seen_partial;
    basin_job_free(j);
    /* freeing a running background job cancels and joins it */
    j = basin_job_new(0, &s, 0, 0, brisk_classify, 0);
    CHECK_INT(job_start(basin_lifecycle(j), 2, 0), 0);
    basin_job_free(j);
}

static int maps_equal(const struct basin_map *a, const struct basin_map *b)
{
    size_t n = (size_t)a->rows * (size_t)a->spec.width;
    return a->rows == b->rows && a->spec.width == b->spec.width &&
           memcmp(a->code, b->code, n) == 0 &&
           memcmp(a->impacts, b->impacts, n * sizeof *a->impacts) == 0;
}

TEST_THREADS(job_basin_tiles_equal_single_run)
{
    struct basin_spec s = small_spec(37, 29);
    struct basin_map full;
    run_synth(&s, 0, 0, 2, &full);
    struct basin_map joined;
    basin_map_alloc(&joined, &s, 0, s.height);
    for (int k = 1; k <= 3; k++) {
        int r0, nr;
        basin_tile_rows(s.height, k, 3, &r0, &nr);
        struct basin_map t;
        run_synth(&s, r0, nr, 1 + k % 2, &t);
        CHECK_INT(t.row0, r0);
        CHECK_INT(t.rows, nr);
        memcpy(joined.code + (size_t)r0 * 37, t.code, (size_t)nr * 37);
        memcpy(joined.impacts + (size_t)r0 * 37, t.impacts, (size_t)nr * 37 * sizeof(int32_t));
        basin_map_free(&t);
    }
    CHECK(maps_equal(&full, &joined));
    int pending = 0;
    for (int c = 0; c < 37 * 29; c++)
        pending += full.code[c] == BASIN_PENDING;
    CHECK_INT(pending, 0);
    basin_map_free(&full);
    basin_map_free(&joined);
}

TEST_THREADS(job_basin_tile_file_round_trip)
{
    struct basin_spec s = small_spec(23, 17);
    int r0, nr;
    basin_tile_rows(s.height, 2, 3, &r0, &nr);
    struct basin_map t;
    run_synth(&s, r0, nr, 2, &t);
    t.meta.p = model_paper_params();
    t.meta.attr_samples = 400;
    t.meta.attr_seed = 12345678901234ULL;
    t.meta.nattr = 2;
    strcpy(t.meta.attr_label[0], "A");
    strcpy(t.meta.attr_label[1], "B");
    strcpy(t.meta.attr_id[0], "q=5 m=1 v=-0.5 phase=0.25 s=-1");
    strcpy(t.meta.attr_id[1], "q=5 m=1 v=0.75 phase=1.5 s=0");
    t.seconds = 1.25;
    FILE *f = tmpfile();
    CHECK(f != 0);
    if (!f)
        return;
    CHECK_INT(basin_tile_write(f, &t, 2, 3), 0);
    rewind(f);
    struct basin_map u;
    int k = 0, n = 0;
    char err[200] = "";
    CHECK_INT(basin_tile_read(f, &u, &k, &n, err, sizeof err), 0);
    CHECK_MSG(err[0] == 0, "tile read: %s", err);
    CHECK_INT(k, 2);
    CHECK_INT(n, 3);
    CHECK(maps_equal(&t, &u));
    CHECK_INT(u.row0, r0);
    CHECK(u.spec.width == t.spec.width && u.spec.height == t.spec.height);
    CHECK(u.spec.v0_lo == t.spec.v0_lo && u.spec.v0_hi == t.spec.v0_hi);
    CHECK(u.spec.tau0_lo == t.spec.tau0_lo && u.spec.tau0_hi == t.spec.tau0_hi);
    CHECK(u.spec.s0 == t.spec.s0 && u.spec.max_impacts == t.spec.max_impacts);
    CHECK(u.meta.p.alpha == t.meta.p.alpha && u.meta.p.r == t.meta.p.r);
    CHECK(u.meta.attr_seed == t.meta.attr_seed);
    CHECK(strcmp(u.meta.attr_id[1], t.meta.attr_id[1]) == 0);
    CHECK(u.seconds == 1.25);
    basin_map_free(&u);
    /* a truncated tile is refused with a reason */
    long len = ftell(f);
    rewind(f);
    char *buf = malloc((size_t)len);
    CHECK(fread(buf, 1, (size_t)len, f) == (size_t)len);
    fclose(f);
    FILE *g = tmpfile();
    fwrite(buf, 1, (size_t)len - 40, g);
    rewind(g);
    err[0] = 0;
    CHECK_INT(basin_tile_read(g, &u, &k, &n, err, sizeof err), -1);
    CHECK(err[0] != 0);
    fclose(g);
    /* a corrupted header too */
    g = tmpfile();
    buf[0] = 'X';
    fwrite(buf, 1, (size_t)len, g);
    rewind(g);
    CHECK_INT(basin_tile_read(g, &u, &k, &n, err, sizeof err), -1);
    fclose(g);
    free(buf);
    basin_map_free(&t);
}

/* ---- basin entropy against hand-computed values ------------------------------- */

TEST(job_basin_entropy_hand_values)
{
    enum { W = 22, H = 10 };
    int8_t g[W * H];
    double sb, sbb;
    /* all one label: no uncertainty */
    memset(g, 0, sizeof g);
    CHECK_INT(basin_entropy(g, W, H, 5, &sb, &sbb), 0);
    CHECK_NEAR(sb, 0, 0);
    CHECK_NEAR(sbb, 0, 0);
    /* checkerboard of single cells: every 2 x 2 box holds 2 + 2 -> ln 2 */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            g[y * W + x] = (int8_t)((x + y) % 2);
    CHECK_INT(basin_entropy(g, W, H, 2, &sb, &sbb), 0);
    CHECK_NEAR(sb, log(2.0), 1e-15);
    CHECK_NEAR(sbb, log(2.0), 1e-15);
    /* ... and every 5 x 5 box 13 + 12 (aligned boxes start on colour 0) */
    double p = 13.0 / 25, q = 12.0 / 25, s5 = -(p * log(p) + q * log(q));
    CHECK_INT(basin_entropy(g, W, H, 5, &sb, &sbb), 0);
    CHECK_NEAR(sb, s5, 1e-15);
    CHECK_NEAR(sbb, s5, 1e-15);
    /* a straight vertical boundary at column 12: boxes of 5 are columns
     * 0-4, 5-9, 10-14, 15-19 (20, 21 left over), two rows of boxes; only the
     * third column of boxes is mixed, 2/5 label 0 and 3/5 label 1 */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            g[y * W + x] = (int8_t)(x < 12 ? 0 : 1);
    double a = 2.0 / 5, b = 3.0 / 5, sm = -(a * log(a) + b * log(b));
    CHECK_INT(basin_entropy(g, W, H, 5, &sb, &sbb), 0);
    CHECK_NEAR(sb, sm * 2 / 8, 1e-15);
    CHECK_NEAR(sbb, sm, 1e-15);
    /* three labels equally in each box of 3 x 1 stripes: ln 3 */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            g[y * W + x] = (int8_t)(x % 3 == 0 ? 0 : x % 3 == 1 ? 1 : ATTR_UNRESOLVED);
    /* (a packed 21 x 9 copy: 7 x 3 boxes) */
    int8_t h[21 * 9];
    for (int y = 0; y < 9; y++)
        for (int x = 0; x < 21; x++)
            h[y * 21 + x] = g[y * W + x];
    CHECK_INT(basin_entropy(h, 21, 9, 3, &sb, &sbb), 0);
    CHECK_NEAR(sb, log(3.0), 1e-15);
    /* no whole box fits */
    CHECK_INT(basin_entropy(h, 21, 9, 10, &sb, &sbb), -1);
    CHECK(isnan(sb) && isnan(sbb));
    CHECK_INT(basin_entropy(h, 21, 9, 0, &sb, &sbb), -1);
}

/* ---- the real map ------------------------------------------------------------- */

static int find_paper_set(struct attr_set *set, uint64_t seed, int samples)
{
    struct model_params p = model_paper_params();
    struct attr_config c = attr_default_config();
    c.seed = seed;
    c.samples = samples;
    return attr_find(&p, &c, set);
}

static void run_real(const struct attr_set *set, const struct basin_spec *s, int threads,
                     struct basin_map *m)
{
    struct basin_job *j = basin_job_new(set, s, 0, 0, 0, 0);
    CHECK(j != 0);
    if (!j)
        return;
    CHECK_INT(basin_job_run(j, threads, 0), 0);
    CHECK_INT(basin_job_map(j, m), 0);
    basin_job_free(j);
}

TEST_THREADS(job_basin_real_threads_identical)
{
    static struct attr_set set;
    CHECK_INT(find_paper_set(&set, 1, 200), 0);
    struct basin_spec s = small_spec(24, 20);
    struct basin_map one, two;
    run_real(&set, &s, 1, &one);
    run_real(&set, &s, 2, &two);
    CHECK(maps_equal(&one, &two));
    /* and a cell agrees with attr_classify_ic called directly */
    int imp = 0;
    int c = attr_classify_ic(&set, s.s0, basin_cell_v0(&s, 7), basin_cell_tau0(&s, 11),
                             s.max_impacts, &imp, 0, 0);
    CHECK_INT(one.code[11 * 24 + 7], c);
    CHECK_INT(one.impacts[11 * 24 + 7], imp);
    basin_map_free(&one);
    basin_map_free(&two);
}

/* The basin fractions of a grid against an independent estimate: attr_find's
 * fractions from a random sample of the same section with another seed.
 * They must agree within 3 combined standard errors (the grid counted as a
 * sample of its cells). */
TEST_THREADS(job_basin_fractions_vs_random_sample)
{
    static struct attr_set set, indep;
    CHECK_INT(find_paper_set(&set, 1, 200), 0);
    CHECK_INT(find_paper_set(&indep, 97, 1000), 0);
    CHECK_INT(set.n, 2);
    CHECK_INT(indep.n, 2);
    struct basin_spec s = small_spec(48, 48);
    struct basin_map m;
    run_real(&set, &s, 0, &m);
    struct basin_counts c;
    basin_map_count(&m, &c);
    CHECK_INT(c.cells, 48 * 48);
    CHECK_INT(c.pending, 0);
    for (int k = 0; k < 2; k++) {
        int ki = attr_by_label(&indep, set.a[k].label);
        CHECK(ki >= 0);
        if (ki < 0)
            continue;
        double fg = (double)c.attr[k] / (double)c.cells;
        double fs = indep.a[ki].fraction;
        double se = sqrt(fg * (1 - fg) / (double)c.cells + indep.a[ki].fraction_err * indep.a[ki].fraction_err);
        CHECK_MSG(fabs(fg - fs) <= 3 * se, "basin %s: grid %.4f, sample %.4f, 3 se %.4f",
                  set.a[k].label, fg, fs, 3 * se);
    }
    /* the mean impacts per IC is of the order the issue quotes (~265) */
    double mean = (double)c.impacts / (double)c.cells;
    CHECK_MSG(mean > 50 && mean < 2000, "mean impacts per cell %.1f", mean);
    basin_map_free(&m);
}
