/* test_attr_rule.c: attr_classify_state (attr.c), which merges the
 * per-impact tests of its rule into one pass and skips cycle detections
 * that cannot succeed, against a plain transcription of the rule of
 * attr.h written here: at every impact trap_find for each attractor, then
 * attr_proximity, the history in time order and cycle_detect every
 * DETECT_EVERY impacts, the sticking memo.  Label and impacts must agree
 * exactly, over grid cells, states near the cycle points (where the
 * neighbourhoods and the confirmation decide) and a set whose
 * neighbourhoods are removed (where detection and confirmation decide). */
#include <math.h>
#include <string.h>

#include "attr.h"
#include "lyap.h"
#include "rng.h"
#include "fixtures.h"
#include "testlib.h"

#define REF_DETECT_EVERY 16 /* attr.c's DETECT_EVERY */
#define REF_STICK_MEMO 8    /* attr.c's STICK_MEMO */

static int ref_known(const struct attr_set *set, const struct cycle *c)
{
    for (int i = 0; i < set->n; i++)
        if (set->a[i].kind == ATTR_PERIODIC && set->a[i].cyc.q == c->q &&
            set->a[i].cyc.m == c->m && cycle_distance(&set->a[i].cyc, &c->pts[0]) <= 1e-6)
            return i;
    return ATTR_NEW_CYCLE;
}

/* The rule of attr.h, step by step, with no shortcut. */
static int ref_classify(const struct attr_set *set, const struct map_state *x0, int max_impacts,
                        int *impacts)
{
    const struct model_params *p = &set->p;
    const struct attr_config *cfg = &set->cfg;
    int qmax = cfg->qmax < CYCLE_MAX_Q ? cfg->qmax : CYCLE_MAX_Q;
    int H = 2 * qmax;
    static struct map_state past[100000]; /* one thread: the tests run in turn */
    struct map_state cur = *x0, nx, stick[REF_STICK_MEMO];
    struct map_step_info info;
    int stick_n[REF_STICK_MEMO], nstick = 0, candidate = -1, run = 0;
    struct lyap ly;
    lyap_init(&ly);
    int tail_start = max_impacts - ATTR_LYAP_TAIL;
    if (tail_start < max_impacts / 2)
        tail_start = max_impacts / 2;
    int n;
    for (n = 0; n < max_impacts && n < 100000; n++) {
        for (int i = 0; i < set->n; i++) {
            const struct attractor *a = &set->a[i];
            if (a->kind != ATTR_PERIODIC || a->trap.q == 0)
                continue;
            int j = trap_find(&a->trap, &a->cyc, &cur);
            if (j >= 0 && n + a->trap.confirm[j] < max_impacts) {
                *impacts = n;
                return i;
            }
        }
        int k = attr_proximity(set, &cur, cfg->match_tol);
        if (k >= 0 && k == candidate) {
            if (++run > set->a[k].cyc.q) {
                *impacts = n;
                return k;
            }
        } else {
            candidate = k;
            run = k >= 0;
        }
        past[n] = cur;
        if (n + 1 >= H && n % REF_DETECT_EVERY == 0 && candidate < 0) {
            int q = cycle_detect(&past[n + 1 - H], H, qmax, cfg->detect_tol);
            struct cycle c;
            if (q > 0 && cycle_refine(p, &cur, q, &c) == 0 && c.stable) {
                *impacts = n;
                return ref_known(set, &c);
            }
        }
        enum map_status st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK && st != MAP_STUCK) {
            *impacts = n;
            return ATTR_FAILED;
        }
        if (st == MAP_STUCK && candidate < 0) {
            int q = 0;
            for (int i = 0; i < nstick && !q; i++)
                if (cycle_state_distance(&stick[i], &nx) <= cfg->detect_tol)
                    q = n + 1 - stick_n[i];
            if (q > CYCLE_MAX_Q) {
                *impacts = n + 1;
                return ATTR_UNRESOLVED;
            }
            struct cycle c;
            if (q > 0 && cycle_refine(p, &nx, q, &c) == 0 && c.stable) {
                *impacts = n + 1;
                return ref_known(set, &c);
            }
            stick[nstick % REF_STICK_MEMO] = nx;
            stick_n[nstick % REF_STICK_MEMO] = n + 1;
            if (nstick < REF_STICK_MEMO)
                nstick++;
        }
        if (n >= tail_start) {
            double J[2][2];
            int ok = map_jacobian(p, p->alpha, &cur, &nx, &info, J);
            lyap_add(&ly, J, ok, info.delta);
        }
        cur = nx;
    }
    *impacts = n;
    double l[2];
    lyap_exponents(&ly, l);
    return l[0] > ATTR_CHAOS_LYAP ? ATTR_CHAOS : ATTR_UNRESOLVED;
}

/* Compares both on n states; returns the disagreements (each printed). */
static int compare_states(const struct attr_set *set, const struct map_state *xs, int n,
                          int budget)
{
    int bad = 0;
    for (int k = 0; k < n; k++) {
        int i1 = -1, i2 = -1;
        int a = attr_classify_state(set, &xs[k], budget, &i1, 0, 0);
        int b = ref_classify(set, &xs[k], budget, &i2);
        if (a != b || i1 != i2) {
            if (bad++ < 5)
                test_fail(__FILE__, __LINE__, "state %d (v %.17g phase %.17g s %g): %d after %d, rule %d after %d",
                          k, xs[k].v, xs[k].phase, xs[k].s, a, i1, b, i2);
        }
    }
    return bad;
}

/* States on both walls: uniform over |v| <= 2.5 and the phase, and close
 * to each cycle point (inside and around the neighbourhoods and the
 * confirmation tolerance), from rng stream 7. */
static int draw_states(const struct attr_set *set, struct map_state *xs, int n)
{
    struct rng g;
    rng_seed(&g, 7, 0);
    int k = 0;
    while (k < n) {
        double u = rng_uniform(&g);
        struct map_state x = {.periods = 0};
        if (u < 0.5) {
            x.s = rng_uniform(&g) < 0.5 ? 0.0 : -1.0;
            x.v = 2.5 * rng_uniform(&g) * (x.s == 0 ? 1 : -1);
            x.phase = MODEL_TWO_PI * rng_uniform(&g);
        } else {
            const struct cycle *c = &set->a[rng_uniform(&g) < 0.5 ? 0 : 1].cyc;
            const struct map_state *y = &c->pts[(int)(rng_uniform(&g) * c->q) % c->q];
            double r = pow(10.0, -6 + 5 * rng_uniform(&g)); /* 1e-6 .. 0.1 */
            x = *y;
            x.v += r * (2 * rng_uniform(&g) - 1);
            x.phase = model_reduce_phase(y->phase + r * (2 * rng_uniform(&g) - 1), 0);
        }
        xs[k++] = x;
    }
    return k;
}

TEST(attr_rule_fast_tests_match_plain_rule)
{
    const struct attr_set *set = fixture_paper_set();
    REQUIRE(set && set->n >= 2 && set->a[0].trap.q > 0);
    enum { N = 600 };
    static struct map_state xs[N];
    int n = draw_states(set, xs, TEST_SAMPLE(N));
    CHECK_INT(compare_states(set, xs, n, 20000), 0);
    /* a tight budget: the neighbourhoods' confirmation bound decides */
    CHECK_INT(compare_states(set, xs, n < 100 ? n : 100, 60), 0);
}

TEST(attr_rule_without_traps_match_plain_rule)
{
    const struct attr_set *paper = fixture_paper_set();
    REQUIRE(paper != 0);
    static struct attr_set set;
    set = *paper;
    for (int i = 0; i < set.n; i++)
        set.a[i].trap.q = 0;
    enum { N = 200 };
    static struct map_state xs[N];
    int n = draw_states(&set, xs, TEST_SAMPLE(N));
    CHECK_INT(compare_states(&set, xs, n, 20000), 0);
}

/* A set holding A only: orbits that go to B end by cycle detection (a new
 * cycle), at the impact the detection first succeeds. */
TEST(attr_rule_new_cycle_detected_as_plain_rule)
{
    const struct attr_set *paper = fixture_paper_set();
    REQUIRE(paper != 0 && paper->n >= 2 && paper->a[1].kind == ATTR_PERIODIC);
    static struct attr_set set;
    set = *paper;
    set.n = 1;
    enum { N = 200 };
    static struct map_state xs[N];
    int n = draw_states(paper, xs, TEST_SAMPLE(N));
    int news = 0;
    for (int k = 0; k < n; k++) {
        int used;
        news += attr_classify_state(&set, &xs[k], 20000, &used, 0, 0) == ATTR_NEW_CYCLE;
    }
    CHECK_MSG(news > n / 10, "only %d of %d states went to the missing attractor", news, n);
    CHECK_INT(compare_states(&set, xs, n, 20000), 0);
}
