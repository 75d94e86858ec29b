/* attr: the attractors of the noiseless map at given parameters, their
 * basin fractions, their labels, and the labels of single states.
 *
 * FINDING (attr_find).  Initial conditions are drawn on the section
 * s = s0 (default -0.5): v0 uniform in [vmin, vmax] (default [-3, 3]), tau0
 * uniform in [0, 2 pi), sample i from rng stream i of the seed.  Each is
 * iterated without noise (attr_classify_state) until it is confirmed on a
 * known periodic attractor, or settles on a new cycle (cycle_detect, then
 * Newton, cycle.h: kept if stable), or the impact budget runs out; then it
 * is "chaotic" if the largest Lyapunov exponent over the last
 * ATTR_LYAP_TAIL impacts exceeds ATTR_CHAOS_LYAP, else "unresolved".
 * A sticking cycle (cycle.h) is closed as soon as the state after a
 * release repeats the state after an earlier one (within detect_tol): the
 * impacts in between are the period, up to CYCLE_MAX_Q whatever qmax is;
 * a longer one is "unresolved" at once (periodic, but too long to hold).
 * Basin fractions are counts / samples with the binomial standard error
 * sqrt(f (1 - f) / samples).
 *
 * LABELLING RULE (deterministic, documented in README).  Periodic attractors
 * are sorted by: impacts per period q (ascending), forcing periods m
 * (ascending), number of impacts per period on the wall s = -1
 * (descending), then the smallest impact phase (ascending); they are named
 * A, B, C, ... in that order.  A chaotic attractor is named "chaotic".  At
 * the paper's parameters (alpha 1.985) both attractors have q = 5, m = 1;
 * the one with three impacts per period on s = -1 comes first and is A: it
 * is the orbit that continues down to the boundary crisis near alpha = 1.96
 * (the test suite checks this by continuation), and B, with two impacts on
 * s = -1, is born near alpha = 1.98.
 *
 * EARLY LABELS.  Once the attractors are labelled, attr_find certifies a
 * trapping neighbourhood of each point of each periodic cycle (trap.h): a
 * region proven to be mapped into itself by the cycle's return map and to
 * converge to the cycle, with no other attractor's point near the way.  A
 * classification whose state enters one is labelled at once (with
 * *impacts the impact of entry), when the confirmation it would otherwise
 * wait for is certain to come within the budget: the label is the one the
 * full rule gives, only reached sooner.  The samples of attr_find itself
 * run before the neighbourhoods exist, so its counts are the full rule's.
 *
 * STATE LABELS.  The proximity label of a pre-impact state is the
 * attractor whose cycle has a point within tol of it (attr_proximity); the
 * basin label is where the noiseless map takes it (attr_classify_state).
 * All functions are pure (no globals, no I/O): threads may share a const
 * attr_set.
 */
#ifndef RATTLE_ATTR_H
#define RATTLE_ATTR_H

#include <stdint.h>

#include "cycle.h"
#include "map.h"
#include "model.h"
#include "trap.h"

#define ATTR_MAX 16
#define ATTR_LYAP_TAIL 2000
#define ATTR_CHAOS_LYAP 0.005

enum attr_kind { ATTR_PERIODIC = 0, ATTR_CHAOTIC = 1 };

/* Outcome of one classification: an attractor index >= 0, or one of: */
#define ATTR_NEW_CYCLE (-1)   /* settled on a stable cycle not in the set */
#define ATTR_CHAOS (-2)       /* no cycle within the budget, lambda1 > threshold */
#define ATTR_UNRESOLVED (-3)  /* no cycle within the budget, not clearly chaotic */
#define ATTR_FAILED (-4)      /* the map failed (stalled, stuck forever) */

struct attr_config {
    double s0, vmin, vmax;    /* the section and the v0 range */
    int samples;              /* initial conditions (default 400) */
    uint64_t seed;            /* sample i uses rng stream i of this seed */
    int max_impacts;          /* budget per sample (default 20000) */
    int qmax;                 /* longest cycle looked for (default 32) */
    double detect_tol;        /* cycle detection tolerance (default 1e-7) */
    double match_tol;         /* on a known cycle: this close, q+1 impacts running (1e-5) */
};

struct attractor {
    char label[12];
    enum attr_kind kind;
    struct cycle cyc;         /* periodic: the refined cycle */
    double lyap[2];           /* periodic: from Floquet; chaotic: QR on the tail */
    int count;                /* samples that ended here */
    double fraction, fraction_err;
    double mean_impacts;      /* mean impacts to reach it */
    struct trap trap;         /* periodic: certified trapping neighbourhoods (trap.h;
                                 trap.q = 0: none, e.g. a set built by hand) */
};

struct attr_set {
    struct model_params p;
    struct attr_config cfg;
    int n;                    /* attractors, periodic first (in label order) */
    struct attractor a[ATTR_MAX];
    int samples;
    int unresolved, failed;   /* counts */
    double unresolved_fraction, unresolved_err;
    int chaotic_index;        /* index of the chaotic attractor, or -1 */
};

/* Defaults listed above. */
struct attr_config attr_default_config(void);

/* Finds the attractors of p (alpha of p, no noise) and their basin
 * fractions.  Returns 0, or -1 for bad parameters/config. */
int attr_find(const struct model_params *p, const struct attr_config *cfg,
              struct attr_set *out);

/* Classifies a pre-impact state (or, with attr_classify_ic, an initial
 * condition in the gap) against the set's periodic attractors.  Returns an
 * attractor index or ATTR_NEW_CYCLE / ATTR_CHAOS / ATTR_UNRESOLVED /
 * ATTR_FAILED; *impacts (if non-NULL) gets the impacts used; for
 * ATTR_NEW_CYCLE *found (if non-NULL) gets the cycle; for chaos/unresolved
 * *lyap1 (if non-NULL) gets the tail exponent. */
int attr_classify_state(const struct attr_set *set, const struct map_state *x,
                        int max_impacts, int *impacts, struct cycle *found,
                        double *lyap1);
int attr_classify_ic(const struct attr_set *set, double s0, double v0, double tau0,
                     int max_impacts, int *impacts, struct cycle *found,
                     double *lyap1);

/* attr_classify_ic for n initial conditions (s0, v0[k], tau0[k]): codes[k]
 * and impacts[k] are exactly attr_classify_ic's for each (found and lyap1
 * not reported).  Where the processor has AVX2 the orbits are stepped
 * four at a time in a lockstep batch (batch.h), whose steps are map_step's
 * bit for bit; elsewhere one at a time. */
void attr_classify_ic_batch(const struct attr_set *set, double s0, const double *v0,
                            const double *tau0, int n, int max_impacts, int *codes, int *impacts);

/* The same with a hook (found and lyap1 not reported): after each step
 * n < hook->window that did not fail (st MAP_OK or MAP_STUCK), before the
 * rule looks at the new state, fn(ctx, next, info, st) may end the
 * classification by returning a label >= 0 (then *impacts counts that
 * step); -1 lets the rule go on.  The basin memo uses it (basin.h): its
 * verdicts come on top of the rule's, which stops as early as ever.  fn
 * must be as thread-safe as its caller needs. */
struct attr_hook {
    int (*fn)(void *ctx, const struct map_state *next, const struct map_step_info *info,
              enum map_status st);
    void *ctx;
    int window;
};
int attr_classify_state_hook(const struct attr_set *set, const struct map_state *x0,
                             int max_impacts, int *impacts, const struct attr_hook *hook);
int attr_classify_ic_hook(const struct attr_set *set, double s0, double v0, double tau0,
                          int max_impacts, int *impacts, const struct attr_hook *hook);

/* Index of the periodic attractor with a cycle point within tol of x, or -1. */
int attr_proximity(const struct attr_set *set, const struct map_state *x, double tol);

/* Index of the attractor labelled `label` (e.g. "A"), or -1. */
int attr_by_label(const struct attr_set *set, const char *label);

/* Impacts per period on the wall s = -1. */
int attr_lower_wall_count(const struct cycle *c);

#endif
