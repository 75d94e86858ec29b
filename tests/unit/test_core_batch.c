/* Tests of the lockstep batch (batch.h) and the batched classification
 * (attr_classify_ic_batch): every lane's step must be map_step's from the
 * same state bit for bit (the batch's vector round is a second
 * implementation of the march; map_step itself is checked against dense
 * samplers and long-double roots in test_core_finder.c), on long orbits
 * (chaotic, periodic, sticking, noisy, beta large enough that the end game
 * takes g2 from flight_g2), on random single states (slow arrivals,
 * touches, chatter candidates), for every lane count and vector width; and
 * the batched classification must give attr_classify_ic's code and impact
 * count for every cell of a grid. */
#include "testlib.h"

#include <string.h>

#include "attr.h"
#include "batch.h"
#include "fixtures.h"
#include "map.h"
#include "model.h"
#include "rng.h"

static int same_state(const struct map_state *a, const struct map_state *b)
{
    return memcmp(&a->phase, &b->phase, sizeof a->phase) == 0 && a->periods == b->periods &&
           memcmp(&a->s, &b->s, sizeof a->s) == 0 && memcmp(&a->v, &b->v, sizeof a->v) == 0;
}

/* The fields of map_step_info, bit for bit. */
static int same_info(const struct map_step_info *a, const struct map_step_info *b)
{
    return memcmp(&a->delta, &b->delta, sizeof(double)) == 0 &&
           memcmp(&a->stick_time, &b->stick_time, sizeof(double)) == 0 &&
           memcmp(&a->launch_phase, &b->launch_phase, sizeof(double)) == 0 &&
           memcmp(&a->launch_v, &b->launch_v, sizeof(double)) == 0 &&
           memcmp(&a->launch_s, &b->launch_s, sizeof(double)) == 0 && a->steps == b->steps &&
           a->status == b->status && a->trig_valid == b->trig_valid &&
           (!a->trig_valid ||
            (memcmp(&a->sin_launch, &b->sin_launch, sizeof(double)) == 0 &&
             memcmp(&a->cos_launch, &b->cos_launch, sizeof(double)) == 0 &&
             memcmp(&a->sin_arrival, &b->sin_arrival, sizeof(double)) == 0 &&
             memcmp(&a->E_arrival, &b->E_arrival, sizeof(double)) == 0));
}

/* `lanes` orbits of n impacts each from states near the section, stepped
 * by map_step and by a batch of the given width; sigma > 0 draws each
 * step's alpha_eff = alpha (1 + sigma xi), xi uniform in [-1, 1], the same
 * draws for both.  Returns the number of steps that differ. */
static int orbits_differ(const struct model_params *p, double sigma, int lanes, int width, int n)
{
    struct map_batch *b = map_batch_new(p, lanes);
    if (!b || map_batch_set_width(b, width) != 0) {
        map_batch_free(b);
        return -1;
    }
    struct map_state xs[MAP_BATCH_MAX], xb[MAP_BATCH_MAX];
    struct rng gs[MAP_BATCH_MAX], gb[MAP_BATCH_MAX];
    int left[MAP_BATCH_MAX];
    double ab[MAP_BATCH_MAX];
    for (int k = 0; k < lanes; k++) {
        struct map_state ic = {.phase = 0.4 + 0.77 * k, .periods = 0, .s = -0.5,
                               .v = -1.5 + 0.45 * k};
        if (map_first_impact(p, p->alpha, &ic, &xs[k], 0) != MAP_OK)
            xs[k] = (struct map_state){.phase = 1.0 + k, .periods = 0, .s = 0, .v = 0.5};
        xb[k] = xs[k];
        rng_seed(&gs[k], 7, (uint64_t)k);
        rng_seed(&gb[k], 7, (uint64_t)k);
        left[k] = n;
    }
    int bad = 0;
    /* the reference, one orbit after another */
    struct map_state ref[MAP_BATCH_MAX][64];
    struct map_step_info rinfo[MAP_BATCH_MAX][64];
    enum map_status rst[MAP_BATCH_MAX][64];
    int chunk = n < 64 ? n : 64;
    for (int done = 0; done < n; done += chunk) {
        int m = n - done < chunk ? n - done : chunk;
        for (int k = 0; k < lanes; k++)
            for (int i = 0; i < m; i++) {
                double a = p->alpha * (sigma > 0 ? 1 + sigma * rng_symmetric(&gs[k]) : 1);
                rst[k][i] = map_step(p, a, &xs[k], &ref[k][i], &rinfo[k][i]);
                xs[k] = rst[k][i] == MAP_OK || rst[k][i] == MAP_STUCK ? ref[k][i] : xs[k];
                if (rst[k][i] == MAP_STUCK_FOREVER || rst[k][i] == MAP_STALLED ||
                    rst[k][i] == MAP_BAD_INPUT)
                    xs[k].v = 0.25, xs[k].s = 0; /* move on from a dead end, both sides */
            }
        int pos[MAP_BATCH_MAX];
        for (int k = 0; k < lanes; k++) {
            pos[k] = 0;
            left[k] = m;
            ab[k] = p->alpha * (sigma > 0 ? 1 + sigma * rng_symmetric(&gb[k]) : 1);
            map_batch_start(b, k, ab[k], &xb[k]);
        }
        unsigned fin;
        while ((fin = map_batch_run(b)) != 0)
            for (int k = 0; k < lanes; k++) {
                if (!(fin >> k & 1))
                    continue;
                struct map_state nx;
                struct map_step_info info;
                enum map_status st = map_batch_result(b, k, &nx, &info);
                int i = pos[k]++;
                int ok = st == rst[k][i] && same_info(&info, &rinfo[k][i]) &&
                         (st == MAP_STALLED || same_state(&nx, &ref[k][i]));
                bad += !ok;
                xb[k] = st == MAP_OK || st == MAP_STUCK ? nx : xb[k];
                if (st == MAP_STUCK_FOREVER || st == MAP_STALLED || st == MAP_BAD_INPUT)
                    xb[k].v = 0.25, xb[k].s = 0;
                if (--left[k] > 0) {
                    ab[k] = p->alpha * (sigma > 0 ? 1 + sigma * rng_symmetric(&gb[k]) : 1);
                    map_batch_start(b, k, ab[k], &xb[k]);
                }
            }
    }
    map_batch_free(b);
    return bad;
}

static const int widths[] = {2, 4, 8};

/* Every case with every lane count and width (width 4 where the processor
 * has AVX2). */
static void check_orbits(const struct model_params *p, double sigma, int n)
{
    static const int lane_counts[] = {1, 3, 4, 8};
    for (int w = 0; w < 2; w++)
        for (int l = 0; l < 4; l++) {
            int d = orbits_differ(p, sigma, lane_counts[l], widths[w], n);
            if (d == -1 && widths[w] >= 4)
                continue; /* no AVX2 here */
            CHECK_MSG(d == 0, "alpha %g beta %g sigma %g: %d lanes, width %d: %d steps differ",
                      p->alpha, p->beta, sigma, lane_counts[l], widths[w], d);
        }
}

TEST(batch_chaotic_orbits_are_map_step_bit_for_bit)
{
    struct model_params p = model_paper_params();
    p.alpha = 1.95;
    check_orbits(&p, 0, TEST_SAMPLE(4000));
}

TEST(batch_periodic_orbits_A_and_B_are_map_step_bit_for_bit)
{
    /* at 1.985 the starts of orbits_differ reach both A and B */
    struct model_params p = model_paper_params();
    check_orbits(&p, 0, TEST_SAMPLE(2000));
}

TEST(batch_noisy_orbits_are_map_step_bit_for_bit)
{
    struct model_params p = model_paper_params();
    check_orbits(&p, 0.03, TEST_SAMPLE(3000));
}

TEST(batch_sticking_orbits_are_map_step_bit_for_bit)
{
    /* chatter, contact and release every ~21 impacts; short flights; beta
     * 0.5 > 8 LOCAL_X: g2 of the end game from flight_g2, so these lanes
     * are stepped by map_lane_point */
    const struct model_params p = {.alpha = 2.5, .beta = 0.5, .gamma = 0.3, .r = 0.5};
    check_orbits(&p, 0, TEST_SAMPLE(3000));
    /* the paper's beta (the vector round) with sticking at a large alpha */
    const struct model_params q = {.alpha = 3.0, .beta = 0.1, .gamma = 0.1, .r = 0.8};
    check_orbits(&q, 0, TEST_SAMPLE(3000));
}

TEST(batch_random_states_step_as_map_step)
{
    /* single steps from random states on either wall: fast and slow
     * arrivals, v = 0 (touches, rest), near-grazing velocities */
    struct model_params p = model_paper_params();
    struct rng g;
    rng_seed(&g, 11, 0);
    int n = TEST_SAMPLE(4000), bad = 0, tested = 0;
    for (int w = 0; w < 3; w++) {
        struct map_batch *b = map_batch_new(&p, 4);
        REQUIRE(b);
        if (map_batch_set_width(b, widths[w]) != 0) {
            map_batch_free(b);
            continue;
        }
        for (int i = 0; i < n; i += 4) {
            struct map_state pre[4], ref[4];
            struct map_step_info ri[4];
            enum map_status rs[4];
            double a[4];
            for (int k = 0; k < 4; k++) {
                int upper = rng_uniform(&g) < 0.5;
                double u = rng_uniform(&g), mag = u < 0.2 ? 0 : u < 0.4 ? 1e-7 * rng_uniform(&g)
                                                   : u < 0.6 ? 1e-3 * rng_uniform(&g)
                                                             : 3 * rng_uniform(&g);
                pre[k] = (struct map_state){.phase = MODEL_TWO_PI * rng_uniform(&g), .periods = 0,
                                            .s = upper ? 0 : -1, .v = upper ? mag : -mag};
                a[k] = 1.9 + 0.2 * rng_uniform(&g);
                rs[k] = map_step(&p, a[k], &pre[k], &ref[k], &ri[k]);
                map_batch_start(b, k, a[k], &pre[k]);
            }
            unsigned fin;
            while ((fin = map_batch_run(b)) != 0)
                for (int k = 0; k < 4; k++)
                    if (fin >> k & 1) {
                        struct map_state nx;
                        struct map_step_info info;
                        enum map_status st = map_batch_result(b, k, &nx, &info);
                        tested++;
                        bad += !(st == rs[k] && same_info(&info, &ri[k]) &&
                                 (st == MAP_STALLED || same_state(&nx, &ref[k])));
                    }
        }
        map_batch_free(b);
    }
    CHECK_INT(bad, 0);
    CHECK(tested >= n);
}

TEST(batch_rejects_bad_lane_counts_and_widths)
{
    struct model_params p = model_paper_params();
    CHECK(map_batch_new(&p, 0) == 0);
    CHECK(map_batch_new(&p, MAP_BATCH_MAX + 1) == 0);
    struct map_batch *b = map_batch_new(&p, 2);
    REQUIRE(b);
    CHECK(map_batch_set_width(b, 3) == -1);
    CHECK(map_batch_set_width(b, 16) == -1);
    CHECK(map_batch_set_width(b, 2) == 0);
    CHECK_INT(map_batch_width(b), 2);
    CHECK_INT(map_batch_run(b), 0); /* nothing started */
    /* a bad state finishes at once, with map_step's status */
    struct map_state bad = {.phase = (double)NAN, .periods = 0, .s = 0, .v = 1}, nx;
    map_batch_start(b, 1, p.alpha, &bad);
    CHECK_INT(map_batch_run(b), 2);
    CHECK_INT(map_batch_result(b, 1, &nx, 0), MAP_BAD_INPUT);
    map_batch_free(b);
}

TEST(batch_classification_is_attr_classify_ic_cell_for_cell)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set);
    enum { SIDE = 24 };
    int n = TEST_SANITIZED ? 40 : SIDE * SIDE;
    double v0[SIDE * SIDE], tau0[SIDE * SIDE];
    int code[SIDE * SIDE], used[SIDE * SIDE];
    for (int k = 0; k < n; k++) {
        v0[k] = -3 + 6 * (k % SIDE + 0.5) / SIDE;
        tau0[k] = MODEL_TWO_PI * (k / SIDE + 0.5) / SIDE;
    }
    /* the default budget, and a small one (verdicts at the budget's end:
     * chaos or unresolved by the Lyapunov tail) */
    static const int budgets[] = {20000, 60};
    for (int bi = 0; bi < 2; bi++) {
        attr_classify_ic_batch(set, -0.5, v0, tau0, n, budgets[bi], code, used);
        int differ = 0;
        for (int k = 0; k < n; k++) {
            int u = 0;
            int c = attr_classify_ic(set, -0.5, v0[k], tau0[k], budgets[bi], &u, 0, 0);
            differ += c != code[k] || u != used[k];
        }
        CHECK_MSG(differ == 0, "budget %d: %d of %d cells differ", budgets[bi], differ, n);
    }
}
