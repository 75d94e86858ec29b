/* test_hop.c: the residence/hop tracker (hop.h) on hand-made label
 * sequences, its summaries, the Poisson bound, and the basin grid. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "attr.h"
#include "hop.h"
#include "orbit.h"

enum { A = 0, B = 1, N_ = HOP_NONE };

static void feed_n(struct hop_tracker *t, int label, int count)
{
    for (int i = 0; i < count; i++)
        hop_feed(t, label);
}

TEST(hop_rule_rejects_bad_input)
{
    struct hop_tracker t;
    struct hop_rule bad1 = {0, 5}, bad2 = {0.1, 0}, bad3 = {(double)NAN, 5}, ok = {0.1, 5};
    CHECK(hop_init(&t, &bad1, 2) == -1);
    CHECK(hop_init(&t, &bad2, 2) == -1);
    CHECK(hop_init(&t, &bad3, 2) == -1);
    CHECK(hop_init(&t, &ok, 0) == -1);
    CHECK(hop_init(&t, &ok, HOP_MAX_ATTR + 1) == -1);
    CHECK(hop_init(&t, &ok, 2) == 0);
}

/* The sequence of the brief, K = 5:
 *   impacts  1-20  A x20   stay A confirmed at impact 5, begins at 1
 *           21-23  none x3 away from A: 3 < K, still undecided
 *           24-38  B x15   at 25 A has been away 5 impacts: stay A ends at 20
 *                          (its last A); at 28 the B run reaches 5: stay B
 *                          begins at 24 -> HOP 1 (A -> B); residence A =
 *                          1..20 = 20 impacts; transient 21..23 = 3
 *           39-40  A x2    too short to confirm: inside stay B
 *           41-50  B x10   stay B goes on (last B at 50)
 *           51-56  none x6 at 55 B away 5: stay B ends at 50 (24..50 = 27)
 *           57-64  B x8    B confirmed again at 61, begins at 57: a RETURN,
 *                          residence B goes on; transient 51..56 = 6
 *           65-71  A x7    at 69 A confirmed (run 65..69) -> HOP 2 (B -> A);
 *                          stay B ends at 64; residence B = 24..64 = 41
 *           72-74  none x3 end of the run: the open stay A counts to 71,
 *                          impacts 72..74 are transient
 * Totals: 74 impacts, 2 hops, 1 return; stays A 20 + 7 = 27, B 27 + 8 = 35,
 * transient 3 + 6 + 3 = 12 (27 + 35 + 12 = 74).  Completed residences: A one
 * (20), B one (41).  Open residence A, 65..71 = 7 impacts. */
TEST(hop_hand_counted_sequence)
{
    struct hop_tracker t;
    struct hop_rule r = {0.1, 5};
    CHECK(hop_init(&t, &r, 2) == 0);
    feed_n(&t, A, 20);
    CHECK_INT(t.stay, A);
    feed_n(&t, N_, 3);
    feed_n(&t, B, 15);
    CHECK_INT(t.hops, 1);
    CHECK_INT(t.stay, B);
    feed_n(&t, A, 2);
    feed_n(&t, B, 10);
    CHECK_INT(t.hops, 1);
    feed_n(&t, N_, 6);
    CHECK_INT(t.stay, HOP_NONE);
    feed_n(&t, B, 8);
    CHECK_INT(t.returns, 1);
    CHECK_INT(t.hops, 1);
    feed_n(&t, A, 7);
    feed_n(&t, N_, 3);

    struct hop_stats s;
    hop_summary(&t, 0, &s);
    CHECK_INT(s.impacts, 74);
    CHECK_INT(s.hops, 2);
    CHECK_INT(s.returns, 1);
    CHECK_INT(t.hop_matrix[A][B], 1);
    CHECK_INT(t.hop_matrix[B][A], 1);
    CHECK_NEAR(s.time_fraction[A], 27.0 / 74, 1e-15);
    CHECK_NEAR(s.time_fraction[B], 35.0 / 74, 1e-15);
    CHECK_NEAR(s.transient_fraction, 12.0 / 74, 1e-15);
    CHECK_INT(s.residences[A], 1);
    CHECK_INT(s.residences[B], 1);
    CHECK_NEAR(s.residence_mean[A], 20, 0);
    CHECK_NEAR(s.residence_mean[B], 41, 0);
    CHECK(isnan(s.residence_err[A]));   /* one residence: no error */
    CHECK_INT(s.open_label, A);
    CHECK_INT(s.open_length, 7);
    CHECK_INT(s.current, A);
    CHECK_NEAR(s.hop_rate, 2.0 / 74, 1e-15);
    CHECK(isnan(s.lyapunov_max));
    /* histogram: 20 in bin floor(2 log2 20) = 8, 41 in bin floor(2 log2 41) = 10 */
    CHECK_INT(t.a[A].hist[8], 1);
    CHECK_INT(t.a[B].hist[10], 1);
    CHECK_INT(t.a[A].stays, 2);
    CHECK_INT(t.a[B].stays, 2);
}

/* K = 3, three residences on A of lengths 4, 6, 8 between B stays:
 *   A x4, B x3, A x6, B x3, A x8, B x3.
 * Step by step: A 1-4 (stay A from 1); B 5-7: at 7 B run = 3 -> stay A ends
 * at 4, HOP 1, residence A = 4; A 8-13: at 10 A confirmed from 8, HOP 2,
 * residence B = 5..7 = 3; B 14-16: HOP 3 at 16, residence A = 8..13 = 6;
 * A 17-24: HOP 4 at 19, residence B = 3; B 25-27: HOP 5, residence A = 8.
 * Completed residences A: 4, 6, 8 -> mean 6, sd 2, err 2/sqrt(3);
 * B: 3, 3 -> mean 3, err 0.  Open: B, 25..27 = 3. */
TEST(hop_residence_mean_and_error)
{
    struct hop_tracker t;
    struct hop_rule r = {0.1, 3};
    hop_init(&t, &r, 2);
    feed_n(&t, A, 4);
    feed_n(&t, B, 3);
    feed_n(&t, A, 6);
    feed_n(&t, B, 3);
    feed_n(&t, A, 8);
    feed_n(&t, B, 3);
    struct hop_stats s;
    hop_summary(&t, 0, &s);
    CHECK_INT(s.hops, 5);
    CHECK_INT(s.residences[A], 3);
    CHECK_INT(s.residences[B], 2);
    CHECK_NEAR(s.residence_mean[A], 6, 1e-12);
    CHECK_NEAR(s.residence_err[A], 2 / sqrt(3.0), 1e-12);
    CHECK_NEAR(s.residence_mean[B], 3, 1e-12);
    CHECK_NEAR(s.residence_err[B], 0, 1e-12);
    CHECK_INT(s.open_label, B);
    CHECK_INT(s.open_length, 3);
    CHECK_NEAR(s.transient_fraction, 0, 0);
}

/* Edge cases: labels never confirmed are all transient; K = 1 makes every
 * label change a hop; out-of-range labels count as none. */
TEST(hop_edge_cases)
{
    struct hop_tracker t;
    struct hop_rule r5 = {0.1, 5}, r1 = {0.1, 1};
    hop_init(&t, &r5, 2);
    for (int i = 0; i < 100; i++)
        hop_feed(&t, i % 4 == 0 ? A : (i % 4 == 1 ? B : N_));
    struct hop_stats s;
    hop_summary(&t, 0, &s);
    CHECK_INT(s.hops, 0);
    CHECK_NEAR(s.transient_fraction, 1, 0);
    CHECK_INT(s.open_label, HOP_NONE);
    CHECK(isnan(s.residence_mean[A]));

    hop_init(&t, &r1, 2);
    int seq[] = {A, A, B, N_, B, A, 7, -3, A};
    /* A A: stay A; B: hop 1; none: B ends; B: return; A: hop 2; 7 and -3
     * are none: A ends; A: return.  Stays: A 1-2, B 3, B 5, A 6, A 9 ->
     * A 4, B 2, transient impacts 4, 7, 8 = 3 */
    for (size_t i = 0; i < sizeof seq / sizeof seq[0]; i++)
        hop_feed(&t, seq[i]);
    hop_summary(&t, 0, &s);
    CHECK_INT(s.hops, 2);
    CHECK_INT(s.returns, 2);
    CHECK_NEAR(s.time_fraction[A], 4.0 / 9, 1e-15);
    CHECK_NEAR(s.time_fraction[B], 2.0 / 9, 1e-15);
    CHECK_NEAR(s.transient_fraction, 3.0 / 9, 1e-15);
    CHECK_INT(t.label_count[2], 3);
}

/* Pooling two runs adds counts; the open residences are dropped. */
TEST(hop_merge_pools_runs)
{
    struct hop_tracker t1, t2, acc;
    struct hop_rule r = {0.1, 5};
    hop_init(&t1, &r, 2);
    hop_init(&t2, &r, 2);
    hop_init(&acc, &r, 2);
    feed_n(&t1, A, 20);
    feed_n(&t1, B, 10);          /* hop; residence A 20; open B 10 */
    feed_n(&t2, A, 30);
    feed_n(&t2, N_, 10);         /* no hop; A stay 30, transient 10 */
    CHECK(hop_merge(&acc, &t1) == 0);
    CHECK(hop_merge(&acc, &t2) == 0);
    struct hop_stats s;
    hop_summary(&acc, 0, &s);
    CHECK_INT(s.impacts, 70);
    CHECK_INT(s.hops, 1);
    CHECK_INT(s.residences[A], 1);
    CHECK_NEAR(s.time_fraction[A], 50.0 / 70, 1e-15);
    CHECK_NEAR(s.time_fraction[B], 10.0 / 70, 1e-15);
    CHECK_NEAR(s.transient_fraction, 10.0 / 70, 1e-15);
    struct hop_tracker t3;
    hop_init(&t3, &r, 3);
    CHECK(hop_merge(&acc, &t3) == -1);
}

TEST(hop_poisson_bound_and_bins)
{
    CHECK_NEAR(hop_poisson_upper95(0), 2.995732273553991, 1e-12);
    /* tabulated one-sided 95% upper limits (Gehrels 1986): 1 -> 4.744, 2 -> 6.296, 10 -> 17.0 */
    CHECK_NEAR(hop_poisson_upper95(1), 4.7439, 1e-3);
    CHECK_NEAR(hop_poisson_upper95(2), 6.2958, 1e-3);
    CHECK_NEAR(hop_poisson_upper95(10), 16.962, 2e-2);
    /* continuity across the switch to the approximation */
    double a = hop_poisson_upper95(1000), b = hop_poisson_upper95(1001);
    CHECK(b > a && b - a < 1.2);
    CHECK_INT(hop_hist_bin(1), 0);
    CHECK_INT(hop_hist_bin(2), 2);
    CHECK_INT(hop_hist_bin(3), 3);     /* 2^1.5 = 2.83 <= 3 < 4 */
    CHECK_INT(hop_hist_bin(4), 4);
    CHECK_INT(hop_hist_bin(0), 0);
    CHECK(hop_hist_bin(UINT64_MAX) == HOP_HIST_BINS - 1);
    for (uint64_t L = 1; L < 5000; L++) {
        int bin = hop_hist_bin(L);
        if (!CHECK_MSG(hop_hist_edge(bin) <= (double)L && (double)L < hop_hist_edge(bin + 1),
                       "length %llu in bin %d", (unsigned long long)L, bin))
            break;
    }
}

/* The noiseless orbit started on A's cycle point stays on A: every impact
 * labelled A, no hop, no transient. */
TEST(hop_no_noise_stays_on_A)
{
    struct model_params p = model_paper_params();
    struct attr_config cfg = attr_default_config();
    struct attr_set set;
    CHECK(attr_find(&p, &cfg, &set) == 0);
    int a = attr_by_label(&set, "A");
    if (!CHECK(a >= 0))
        return;
    CHECK(hop_max_tol(&set) > HOP_DEFAULT_TOL);
    struct map_state x = set.a[a].cyc.pts[0];
    struct orbit o;
    CHECK(orbit_init(&o, &p, 0.0, 7, 0, x.s, x.v, x.phase, 1) == 0);
    struct hop_tracker t;
    struct hop_rule r = {HOP_DEFAULT_TOL, HOP_DEFAULT_CONFIRM};
    hop_init(&t, &r, set.n);
    for (int n = 0; n < 5000; n++) {
        CHECK(orbit_advance(&o, 0) == MAP_OK);
        int l = hop_feed_state(&t, &set, &o.st);
        if (!CHECK_MSG(l == a, "impact %d labelled %d, not A", n + 1, l))
            break;
    }
    struct hop_stats s;
    hop_summary(&t, &o.lyap, &s);
    CHECK_INT(s.hops, 0);
    CHECK_INT(s.current, a);
    CHECK_NEAR(s.time_fraction[a], 1, 0);
    CHECK_NEAR(s.transient_fraction, 0, 0);
    CHECK(s.lyapunov_max < 0);
    CHECK_NEAR(s.hop_rate_upper95, 2.995732273553991 / 5000, 1e-12);
}

/* The basin grid: a coarse grid agrees with exact classification wherever
 * it is confident, and its boundary cells say so. */
TEST(hop_basin_grid_lookup)
{
    struct model_params p = model_paper_params();
    struct attr_config cfg = attr_default_config();
    struct attr_set set;
    attr_find(&p, &cfg, &set);
    struct hop_grid g;
    CHECK(hop_grid_init(&g, 1, 8, 3.0, 100) == -1);
    CHECK(hop_grid_init(&g, 24, 24, 3.0, 3000) == 0);
    struct map_state far = {.phase = 1, .s = 0, .v = 5};
    CHECK_INT(hop_grid_lookup(&g, &far), HOP_BASIN_UNCERTAIN);   /* unfilled, outside */
    for (uint64_t i = 0; i < hop_grid_cells(&g); i++)
        hop_grid_fill_cell(&g, &set, i);
    CHECK_INT(hop_grid_lookup(&g, &far), HOP_BASIN_UNCERTAIN);
    /* the cycle points of A sit in A's basin: where the grid is confident
     * there it must say A */
    int a = attr_by_label(&set, "A"), confident = 0, wrong = 0;
    for (int k = 0; k < set.a[a].cyc.q; k++) {
        int l = hop_grid_lookup(&g, &set.a[a].cyc.pts[k]);
        if (l != HOP_BASIN_UNCERTAIN) {
            confident++;
            wrong += l != a;
        }
    }
    CHECK_INT(wrong, 0);
    /* cell centres: lookup equals the stored classification when confident */
    int agree = 0, conf = 0;
    for (int iv = 0; iv < 24; iv++)
        for (int ip = 0; ip < 24; ip++) {
            struct map_state x = {.phase = (ip + 0.5) / 24 * MODEL_TWO_PI, .s = -1,
                                  .v = -(iv + 0.5) / 24 * 3.0};
            int l = hop_grid_lookup(&g, &x);
            if (l != HOP_BASIN_UNCERTAIN) {
                conf++;
                agree += l == attr_classify_state(&set, &x, 3000, 0, 0, 0);
            }
        }
    CHECK_INT(agree, conf);
    CHECK(conf > 0);
    hop_grid_free(&g);
}
