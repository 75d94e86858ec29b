/* Tests of the basin memo (basin_job_set_memo, src/jobs/basin.c) and of
 * the explorer's wall grid by levels (basin_hop_grid_fill): results do not
 * depend on the threads, the coarsest level is never touched by the memo,
 * memo maps stay close to the exact classification (each cell run to its
 * attractor, attr_classify_ic / hop_grid_fill_cell: the independent
 * reference), a fill without the memo is the exact one cell by cell, and
 * a cancelled run never claims to be complete.  Names contain "job" so
 * they also run under ThreadSanitizer. */
#include <math.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "hop.h"
#include "testlib.h"

static const struct attr_set *paper_set(void)
{
    static struct attr_set set;
    static int done;
    if (!done) {
        struct model_params p = model_paper_params();
        struct attr_config c = attr_default_config();
        c.samples = 200;
        if (attr_find(&p, &c, &set) != 0)
            return 0;
        done = 1;
    }
    return &set;
}

static void run_map(const struct attr_set *set, const struct basin_spec *s, int memo,
                    int threads, struct basin_map *m)
{
    struct basin_job *j = basin_job_new(set, s, 0, 0, 0, 0);
    CHECK(j != 0);
    if (!j) {
        basin_map_alloc(m, s, 0, s->height);
        return;
    }
    basin_job_set_memo(j, memo);
    CHECK_INT(basin_job_run(j, threads, 0), 0);
    CHECK_INT(basin_job_map(j, m), 0);
    basin_job_free(j);
}

static struct basin_spec spec_of(int w, int h)
{
    struct basin_spec s = basin_default_spec();
    s.width = w;
    s.height = h;
    return s;
}

TEST_THREADS(job_basin_memo_thread_independent)
{
    const struct attr_set *set = paper_set();
    REQUIRE(set != 0);
    struct basin_spec s = spec_of(40, 36);
    struct basin_map one, two;
    run_map(set, &s, 1, 1, &one);
    run_map(set, &s, 1, 2, &two);
    size_t n = (size_t)s.width * (size_t)s.height;
    CHECK(memcmp(one.code, two.code, n) == 0);
    CHECK(memcmp(one.impacts, two.impacts, n * sizeof *one.impacts) == 0);
    basin_map_free(&one);
    basin_map_free(&two);
}

/* Against the exact map: the stride-16 lattice (level 0) is classified
 * exactly by both, and a cell the memo did not end has the exact cell's
 * label and impacts (the rule runs as ever beside the hook); elsewhere the
 * memo may differ only where its rule is fooled by structure finer than
 * the lattice (0.4 % here, 0.5 % at 300 x 300: README; at most 2 % is
 * allowed); a broken lookup (a block taken as uniform without its
 * neighbours) shows as 39 %.  The memo never takes more impacts than the exact rule. */
TEST_THREADS(job_basin_memo_close_to_exact)
{
    const struct attr_set *set = paper_set();
    REQUIRE(set != 0);
    struct basin_spec s = spec_of(64, 64);
    struct basin_map ex, me;
    run_map(set, &s, 0, 2, &ex);
    run_map(set, &s, 1, 2, &me);
    int differ = 0, lattice_differ = 0, pending = 0, more = 0, shorter = 0;
    for (int j = 0; j < s.height; j++)
        for (int i = 0; i < s.width; i++) {
            size_t c = (size_t)j * (size_t)s.width + (size_t)i;
            pending += me.code[c] == BASIN_PENDING;
            if (me.code[c] != ex.code[c])
                differ++;
            more += me.impacts[c] > ex.impacts[c];
            shorter += me.impacts[c] < ex.impacts[c];
            if (i % BASIN_COARSE_STRIDE == 0 && j % BASIN_COARSE_STRIDE == 0 &&
                (me.code[c] != ex.code[c] || me.impacts[c] != ex.impacts[c]))
                lattice_differ++;
        }
    CHECK_INT(pending, 0);
    CHECK_INT(lattice_differ, 0);
    CHECK_INT(more, 0);
    CHECK_MSG(shorter > 0, "the memo ended no cell early");
    CHECK_MSG(differ <= 64 * 64 / 50, "memo differs from exact in %d of %d cells", differ,
              64 * 64);
    /* and the exact map is the classification, cell by cell */
    int imp = 0;
    CHECK_INT(ex.code[21 * 64 + 37],
              attr_classify_ic(set, s.s0, basin_cell_v0(&s, 37), basin_cell_tau0(&s, 21),
                               s.max_impacts, &imp, 0, 0));
    CHECK_INT(ex.impacts[21 * 64 + 37], imp);
    basin_map_free(&ex);
    basin_map_free(&me);
}

/* A memo run cancelled while it runs returns -1, or 0 only with every
 * cell done. */
TEST_THREADS(job_basin_memo_cancel_never_claims_complete)
{
    const struct attr_set *set = paper_set();
    REQUIRE(set != 0);
    struct basin_spec s = spec_of(48, 48);
    struct basin_job *j = basin_job_new(set, &s, 0, 0, 0, 0);
    REQUIRE(j != 0);
    basin_job_set_memo(j, 1);
    struct job *lc = basin_lifecycle(j);
    CHECK_INT(job_start(lc, 2, 0), 0);
    basin_job_cancel(j);
    int rc = job_wait(lc);
    uint64_t done, total;
    job_progress(lc, &done, &total);
    CHECK(rc == -1 || (rc == 0 && done == total));
    basin_job_free(j);
}

/* Progress as a sink sees it: the whole fill's, never going back. */
struct progress {
    uint64_t calls, last, total;
    int monotone;
};

static void on_report(void *ctx, uint64_t done, uint64_t total)
{
    struct progress *p = ctx;
    if (done < p->last)
        p->monotone = 0;
    p->calls++;
    p->last = done;
    p->total = total;
}

/* The wall grid: without the memo, basin_hop_grid_fill gives exactly the
 * grid of hop_grid_fill_cell on every cell; with it, the same on 1 and 2
 * threads, exact at the lattice of level 0, close to exact elsewhere (3.5 %
 * of the cells of this coarse grid differ, at most 15 % allowed; a lookup
 * that ignores where in the block the state lies: 30 %).  In the
 * sanitizer trees the grid is 32 x 32 per wall (the same levels of the
 * memo, a quarter of the cells; 0.7 % differ): the four fills run the
 * same code on both threads there, and the 64 x 64 figure, which carries
 * the statistical claim, runs in the plain tree. */
TEST_THREADS(job_basin_hop_grid_levels_and_memo)
{
    const struct attr_set *set = paper_set();
    REQUIRE(set != 0);
    const int N = TEST_SANITIZED ? 32 : 64;
    struct hop_grid ref, ex, m1, m2;
    REQUIRE(hop_grid_init(&ref, N, N, 2.5, 3000) == 0);
    for (uint64_t i = 0; i < hop_grid_cells(&ref); i++)
        hop_grid_fill_cell(&ref, set, i);
    hop_grid_init(&ex, N, N, 2.5, 3000);
    hop_grid_init(&m1, N, N, 2.5, 3000);
    hop_grid_init(&m2, N, N, 2.5, 3000);
    struct progress pr = {0, 0, 0, 1};
    struct job_sink sink = {on_report, &pr};
    CHECK_INT(basin_hop_grid_fill(&ex, set, 0, 2, &sink, 0, 0), 0);
    struct basin_memo_stats st;
    CHECK_INT(basin_hop_grid_fill(&m1, set, 1, 1, 0, 0, &st), 0);
    CHECK_INT(basin_hop_grid_fill(&m2, set, 1, 2, 0, 0, 0), 0);
    uint64_t cells = hop_grid_cells(&ref);
    CHECK(memcmp(ref.cell, ex.cell, (size_t)cells) == 0);
    CHECK(memcmp(m1.cell, m2.cell, (size_t)cells) == 0);
    CHECK(st.hits > 0 && st.lookups >= st.hits);
    int differ = 0, lattice = 0;
    for (uint64_t i = 0; i < cells; i++) {
        int iv = (int)(i % ((uint64_t)N * N) / (uint64_t)N), ip = (int)(i % (uint64_t)N);
        differ += m1.cell[i] != ref.cell[i];
        if (iv % BASIN_COARSE_STRIDE == 0 && ip % BASIN_COARSE_STRIDE == 0)
            lattice += m1.cell[i] != ref.cell[i];
    }
    CHECK_INT(lattice, 0);
    CHECK_MSG(differ <= (int)cells * 3 / 20, "memo grid differs in %d of %d cells", differ, (int)cells);
    CHECK(pr.calls > 0 && pr.monotone);
    CHECK(pr.last == cells && pr.total == cells);
    hop_grid_free(&ref);
    hop_grid_free(&ex);
    hop_grid_free(&m1);
    hop_grid_free(&m2);
}
