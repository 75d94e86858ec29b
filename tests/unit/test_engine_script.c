/* test_engine_script.c: the engine's scripted noise (engine.h "SCRIPTED
 * NOISE") against a `rattle safe` witness.  The reference is independent of
 * the engine: the witness is written in the `rattle orbit` CSV format,
 * read back, and replayed with map_step from its row 0 with each row's
 * alpha_eff, as `rattle orbit --replay` does; the engine must give the same
 * impacts bit for bit, then continue at its own sigma (0 here: the
 * noiseless map at alpha, as `rattle orbit --replay --impacts` continues).
 * Every case name contains "engine" (ThreadSanitizer runs them too). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "engine.h"
#include "enginetest.h"
#include "map.h"
#include "safe.h"
#include "testlib.h"

#define CONTINUE_IMPACTS 300 /* noiseless impacts compared after the script */

struct witness {
    int n;                     /* flights */
    struct map_state x0;       /* row 0 */
    double *alpha;             /* rows 1..n */
    struct map_state *ref;     /* map_step replay: ref[k] ends flight k (ref[0] = x0) */
};

/* The A -> B witness of `rattle safe` on grid 1024 at the paper's
 * parameters, written as `rattle safe --witness-dir` writes it (the rows
 * of map_step from the start), then parsed back from the file. */
static int make_witness(struct witness *w, const struct model_params *p)
{
    struct attr_set set;
    struct attr_config ac = attr_default_config();
    if (attr_find(p, &ac, &set) != 0 || set.n < 2)
        return -1;
    struct safe_config cfg = safe_default_config();
    cfg.grid_start = cfg.grid = cfg.witness_grid = 1024;
    cfg.threads = 1;
    cfg.time_limit = 60;
    struct safe_result r;
    if (safe_run(p, &set, 0, 1, &cfg, 0, 0, &r) != 0 || r.witness_n < 1)
        return -1;
    char path[] = "/tmp/rattle_witness_XXXXXX";
    int fd = mkstemp(path);
    FILE *f = fd >= 0 ? fdopen(fd, "w+") : 0;
    if (!f)
        return -1;
    struct map_state x = r.states[0];
    fprintf(f, "n,tau,tau_mod,v,wall,alpha_eff,stuck\n");
    fprintf(f, "0,%.17g,%.17g,%.17g,%d,%.17g,0\n", map_tau(&x), x.phase, x.v, map_wall_of(x.v),
            p->alpha);
    for (int k = 0; k < r.witness_n; k++) {
        x = r.states[k + 1];
        fprintf(f, "%d,%.17g,%.17g,%.17g,%d,%.17g,0\n", k + 1, map_tau(&x), x.phase, x.v,
                map_wall_of(x.v), r.alpha_flown[k]);
    }
    safe_result_free(&r);
    rewind(f);
    char line[512];
    w->n = -1;
    w->alpha = 0;
    int cap = 0;
    while (fgets(line, sizeof line, f)) {
        long long n;
        double tau, ph, v, a;
        int wall, stuck;
        if (sscanf(line, "%lld,%lf,%lf,%lf,%d,%lf,%d", &n, &tau, &ph, &v, &wall, &a, &stuck) != 7)
            continue; /* the header */
        if (n == 0) {
            w->x0 = (struct map_state){.phase = ph, .periods = llround((tau - ph) / MODEL_TWO_PI),
                                       .s = wall, .v = v};
        } else {
            if ((int)n > cap) {
                cap = 2 * (int)n;
                w->alpha = realloc(w->alpha, sizeof(double) * (size_t)cap);
            }
            w->alpha[n - 1] = a;
        }
        w->n = (int)n;
    }
    fclose(f);
    remove(path);
    if (w->n < 1)
        return -1;
    w->ref = malloc(sizeof(struct map_state) * (size_t)(w->n + 1 + CONTINUE_IMPACTS));
    w->ref[0] = w->x0;
    for (int k = 1; k <= w->n + CONTINUE_IMPACTS; k++) {
        struct map_step_info info;
        double a = k <= w->n ? w->alpha[k - 1] : p->alpha;
        enum map_status st = map_step(p, a, &w->ref[k - 1], &w->ref[k], &info);
        if (st != MAP_OK && st != MAP_STUCK)
            return -1;
    }
    return 0;
}

static void free_witness(struct witness *w)
{
    free(w->alpha);
    free(w->ref);
}

/* A running, noisy engine: the script takes over mid-run in one new epoch;
 * impacts 1..n of that epoch are the witness replay, then the engine goes on
 * at its sigma (here 0 after the script: set before it, so the continuation
 * is the noiseless map). */
TEST_THREADS(engine_script_replays_the_witness)
{
    struct model_params p = model_paper_params();
    struct witness w;
    REQUIRE(make_witness(&w, &p) == 0);
    struct engine_config c;
    et_base_config(&c);
    c.sigma = 0.02;
    c.paused = 1;
    c.ring_capacity = 4096;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 4096);
    et_steps(e, &v, 500); /* somewhere on the noisy orbit */
    REQUIRE(et_send(e, ENGINE_SET_SIGMA, 0, 0, 0, 0) == 0);
    et_apply(e, &v);
    uint32_t epoch0 = v.status.epoch;
    REQUIRE(engine_script(e, &w.x0, w.alpha, w.n) == 0);
    int total = w.n + CONTINUE_IMPACTS;
    et_steps(e, &v, (uint64_t)total);
    CHECK_INT(v.status.epoch, epoch0 + 1);
    CHECK_INT(v.status.n, total);
    int bad = 0, seen = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
        if (x->epoch != epoch0 + 1)
            continue;
        seen++;
        int k = (int)x->n;
        REQUIRE(k >= 1 && k <= total);
        double a = k <= w.n ? w.alpha[k - 1] : p.alpha;
        if (x->tau_mod != w.ref[k].phase || x->v != w.ref[k].v ||
            x->wall != map_wall_of(w.ref[k].v) || x->alpha_eff != a) {
            if (!bad)
                CHECK_MSG(0, "impact %d: engine %.17g %.17g alpha %.17g, replay %.17g %.17g "
                          "alpha %.17g", k, x->tau_mod, x->v, x->alpha_eff, w.ref[k].phase,
                          w.ref[k].v, a);
            bad++;
        }
    }
    CHECK_INT(seen, total);
    CHECK_INT(bad, 0);
    engine_view_free(&v);
    engine_destroy(e);
    free_witness(&w);
}

/* After the list the normal noise comes back: with sigma > 0 the flights
 * past the script have alpha_eff != alpha and within alpha (1 +- sigma);
 * a second script replaces what is left of a first one; bad input is
 * refused with -2 and queues nothing. */
TEST_THREADS(engine_script_then_noise_and_refusals)
{
    struct model_params p = model_paper_params();
    struct witness w;
    REQUIRE(make_witness(&w, &p) == 0);
    struct engine_config c;
    et_base_config(&c);
    c.sigma = 0.01;
    c.paused = 1;
    struct engine *e = et_start(&c);
    REQUIRE(e);
    struct engine_view v;
    engine_view_init(&v, 4096);
    /* a first, longer script cut short by the second */
    double *junk = malloc(sizeof(double) * 1000);
    for (int k = 0; k < 1000; k++)
        junk[k] = p.alpha * 1.001;
    REQUIRE(engine_script(e, &w.x0, junk, 1000) == 0);
    et_steps(e, &v, 3);
    REQUIRE(engine_script(e, &w.x0, w.alpha, w.n) == 0);
    free(junk);
    et_steps(e, &v, (uint64_t)w.n + 50);
    int bad = 0, noisy = 0;
    for (int i = 0; i < v.count; i++) {
        const struct engine_impact *x = et_at(&v, i);
        if (x->epoch != v.status.epoch)
            continue;
        int k = (int)x->n;
        if (k <= w.n) {
            bad += x->alpha_eff != w.alpha[k - 1] || x->v != w.ref[k].v;
        } else {
            noisy += x->alpha_eff != p.alpha;
            bad += fabs(x->alpha_eff / p.alpha - 1) > c.sigma;
        }
    }
    CHECK_INT(bad, 0);
    CHECK_INT(noisy, 50);
    /* refusals */
    struct map_state s = w.x0;
    double one = p.alpha;
    s.s = -0.5;
    CHECK_INT(engine_script(e, &s, &one, 1), -2);
    s = w.x0;
    s.phase = 7;
    CHECK_INT(engine_script(e, &s, &one, 1), -2);
    s = w.x0;
    s.v = (double)NAN;
    CHECK_INT(engine_script(e, &s, &one, 1), -2);
    double neg = -1;
    CHECK_INT(engine_script(e, &w.x0, &neg, 1), -2);
    CHECK_INT(engine_script(e, &w.x0, &one, -1), -2);
    CHECK_INT(engine_script(e, 0, &one, 1), -2);
    uint32_t ep = v.status.epoch;
    et_apply(e, &v);
    CHECK_INT(v.status.epoch, ep);
    engine_view_free(&v);
    engine_destroy(e);
    free_witness(&w);
}
