/* step.c: engine_step, the only per-impact path, and the trajectory it
 * advances (include/engine.h "the per-impact path").  The engine thread
 * and the TUI's replay (src/tui/feed.c) both run it, so a view fed by
 * either gets the same impacts, labels, bins and estimates. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

int engine_traj_init(struct engine_traj *t, const struct engine_config *c)
{
    memset(t, 0, sizeof *t);
    if (orbit_init(&t->o, &c->p, c->sigma, c->seed, 0, c->s0, c->v0, c->tau0, 1) != 0)
        return -1;
    t->seed = c->seed;
    t->s0 = c->s0;
    t->v0 = c->v0;
    t->tau0 = c->tau0;
    t->alive = 1;
    t->label_tol = t->tol = c->label_tol;
    t->last_label = ENGINE_LABEL_UNKNOWN;
    t->hop_on = !c->hop_off;
    t->hop_confirm = c->hop_confirm;
    t->transient = c->transient > 0 ? (uint64_t)c->transient : 0;
    engine_traj_hist_range(t, c->hist_vmin, c->hist_vmax);
    return 0;
}

/* A fresh hop tracker for the current attractors. */
static void hop_start(struct engine_traj *t)
{
    struct hop_rule rule = {.tol = t->tol, .confirm = t->hop_confirm};
    hop_init(&t->hop, &rule, t->attrs->n > 0 ? t->attrs->n : 1);
}

void engine_traj_change(struct engine_traj *t, int begin)
{
    t->in_change = begin;
    t->change_epoch = 0;
}

/* Within a change that has begun its epoch already, no impact ran since:
 * the same epoch starts again from here (counts, frame, tracker). */
void engine_traj_epoch(struct engine_traj *t)
{
    t->ramp_on = 0; /* a ramp's own start re-arms it */
    if (!(t->in_change && t->change_epoch))
        t->epoch++;
    t->change_epoch = t->in_change;
    t->epoch_start = t->o.n;
    lyap_init(&t->o.lyap);
    if (t->attrs)
        hop_start(t);
}

void engine_traj_restart(struct engine_traj *t)
{
    engine_traj_free_script(t);
    struct model_params p = t->o.p;
    orbit_init(&t->o, &p, t->o.sigma, t->seed, 0, t->s0, t->v0, t->tau0, 1);
    t->alive = 1;
    t->last_label = t->attrs ? ENGINE_LABEL_NONE : ENGINE_LABEL_UNKNOWN;
    engine_traj_epoch(t);
}

void engine_traj_set_attrs(struct engine_traj *t, const struct attr_set *set)
{
    t->attrs = set;
    t->grid = 0;
    if (!set) {
        t->last_label = ENGINE_LABEL_UNKNOWN;
        return;
    }
    /* below half the distance between attractors (hop.h) */
    double lim = ENGINE_TOL_MARGIN * hop_max_tol(set);
    t->tol = t->label_tol < lim ? t->label_tol : lim;
    hop_start(t);
}

void engine_traj_set_grid(struct engine_traj *t, const struct hop_grid *g) { t->grid = g; }

int engine_traj_ramp(struct engine_traj *t, double rate, double ceiling)
{
    if (!(rate > 0)) {
        t->ramp_on = 0; /* stop: sigma stays, same epoch */
        return 0;
    }
    double top = ceiling > 0 ? ceiling : ENGINE_RAMP_CEILING;
    t->ramp_starts++; /* counted even when it does nothing (the UI matches them) */
    if (!(t->o.sigma < top))
        return 0;
    engine_traj_epoch(t);
    t->ramp_on = 1;
    t->ramp_rate = rate;
    t->ramp_ceiling = top;
    t->ramp_sigma0 = t->o.sigma;
    t->ramp_n0 = t->o.n;
    t->ramp_epoch = t->epoch;
    return 1;
}

void engine_traj_free_script(struct engine_traj *t)
{
    free(t->script);
    t->script = 0;
    t->script_n = t->script_i = 0;
}

void engine_traj_script(struct engine_traj *t, const struct map_state *start, double *alpha_eff,
                        int n)
{
    engine_traj_free_script(t);
    t->script = alpha_eff;
    t->script_n = n;
    struct orbit *o = &t->o;
    o->st = *start;
    o->status = MAP_OK;
    if (o->n == 0)
        o->n = 1; /* orbit_advance flies from o->st only after a first impact */
    t->alive = 1;
    engine_traj_epoch(t);
}

/* One flight with alpha_eff = a exactly: orbit_advance with alpha = a and
 * sigma = 0 (a (1 + 0 p) = a in floating point for every finite p), so the
 * flight, its Jacobian and the rng draw are orbit_advance's own. */
static enum map_status scripted_advance(struct orbit *o, double a, struct orbit_impact *im)
{
    double alpha = o->p.alpha, sigma = o->sigma;
    o->p.alpha = a;
    o->sigma = 0;
    enum map_status st = orbit_advance(o, im);
    o->p.alpha = alpha;
    o->sigma = sigma;
    return st;
}

void engine_traj_hist_range(struct engine_traj *t, double vmin, double vmax)
{
    t->hist_vmin = vmin;
    t->hist_vmax = vmax;
    t->hist_scale = ENGINE_HIST_H / (vmax - vmin);
}

int engine_step(struct engine_traj *t, struct engine_impact *x, uint32_t *bin)
{
    struct orbit *o = &t->o;
    if (!t->alive)
        return 0;
    if (t->ramp_on) {
        /* impact k of the ramp: sigma0 + rate k, computed afresh (no
         * accumulated rounding), capped at the ceiling */
        double sg = t->ramp_sigma0 + t->ramp_rate * (double)(o->n + 1 - t->ramp_n0);
        if (sg >= t->ramp_ceiling) {
            sg = t->ramp_ceiling;
            t->ramp_on = 0;
        }
        orbit_set_sigma(o, sg);
    }
    double sigma = o->sigma;
    struct orbit_impact im;
    enum map_status st;
    if (t->script_i < t->script_n) {
        st = scripted_advance(o, t->script[t->script_i++], &im);
        if (t->script_i == t->script_n)
            engine_traj_free_script(t);
    } else {
        st = orbit_advance(o, &im);
    }
    if (st != MAP_OK && st != MAP_STUCK) {
        t->alive = 0;
        return 0;
    }
    struct map_state ms = {.phase = im.tau_mod, .periods = 0, .s = (double)im.wall, .v = im.v};
    int label = t->attrs ? attr_proximity(t->attrs, &ms, t->tol) : ENGINE_LABEL_UNKNOWN;
    t->last_label = label;
    int residence = ENGINE_LABEL_UNKNOWN, basin = ENGINE_BASIN_UNKNOWN;
    if (t->attrs && t->hop_on) {
        hop_feed(&t->hop, label);
        residence = t->hop.stay;
        if (t->grid)
            basin = hop_grid_lookup(t->grid, &ms);
    }
    x->n = o->n - t->epoch_start;
    /* the transient: no statistics; the Lyapunov frame starts afresh
     * after its last impact, so the estimates are those of the orbit
     * from there (as `rattle lyap --transient`) */
    int transient = x->n <= t->transient;
    if (x->n == t->transient)
        lyap_init(&o->lyap);
    x->transient = (int8_t)transient;
    x->epoch = t->epoch;
    x->wall = (int8_t)im.wall;
    x->stuck = (int8_t)im.stuck;
    x->label = (int16_t)label;
    x->basin = (int16_t)basin;
    x->residence = (int8_t)residence;
    x->tau_mod = im.tau_mod;
    x->v = im.v;
    x->alpha_eff = im.alpha_eff;
    x->sigma = sigma;
    x->launch_phase = o->info.launch_phase;
    x->launch_s = o->info.launch_s;
    x->launch_v = o->info.launch_v;
    x->delta = im.delta;
    if (o->lyap.steps && !transient) {
        double sums[2], inv = 1.0 / (double)o->lyap.steps;
        lyap_sums(&o->lyap, sums);
        x->lyap[0] = sums[0] * inv;
        x->lyap[1] = sums[1] * inv;
    } else {
        x->lyap[0] = x->lyap[1] = (double)NAN;
    }
    double fy = (im.v - t->hist_vmin) * t->hist_scale;
    *bin = transient ? ENGINE_BIN_TRANSIENT : ENGINE_BIN_OUTSIDE;
    if (!transient && fy >= 0 && fy < ENGINE_HIST_H) {
        int ix = (int)(im.tau_mod * (ENGINE_HIST_W / MODEL_TWO_PI));
        if (ix >= ENGINE_HIST_W)
            ix = ENGINE_HIST_W - 1;
        *bin = (uint32_t)((int)fy * ENGINE_HIST_W + ix);
    }
    return 1;
}

void engine_status_base(const struct engine_traj *t, struct engine_status *s)
{
    const struct orbit *o = &t->o;
    s->p = o->p;
    s->sigma = o->sigma;
    s->seed = t->seed;
    s->s0 = t->s0;
    s->v0 = t->v0;
    s->tau0 = t->tau0;
    s->epoch = t->epoch;
    s->n = o->n - t->epoch_start;
    s->stick_count = o->stick_count;
    s->map_status = (int)o->status;
    s->transient = t->transient;
    s->transient_over = s->n >= t->transient;
    /* the area identity lambda1 + lambda2 = 2 ln r - beta <Delta> + the
     * sticking term (lyap.h); both of the impacts after the transient
     * (the frame restarts at its last impact) */
    if (s->transient_over) {
        lyap_exponents(&o->lyap, s->lyap);
        s->identity = lyap_identity(&o->lyap, o->p.r, o->p.beta);
    } else {
        s->lyap[0] = s->lyap[1] = s->identity = (double)NAN;
    }
    s->label_tol = t->tol;
    s->current_label = t->last_label;
    s->hop_ready = t->attrs != 0;
    s->ramp_active = t->ramp_on;
    s->ramp_rate = t->ramp_rate;
    s->ramp_ceiling = t->ramp_ceiling;
    s->ramp_sigma0 = t->ramp_sigma0;
    s->ramp_epoch = t->ramp_epoch;
    s->ramp_starts = t->ramp_starts;
}

void engine_status_hops(struct engine_status *s, const struct hop_tracker *h)
{
    if (!s->hop_ready) {
        memset(&s->hop, 0, sizeof s->hop);
        memset(s->hop_hist, 0, sizeof s->hop_hist);
        return;
    }
    /* lyapunov_max is this epoch's lambda1, already in s */
    hop_summary(h, 0, &s->hop);
    s->hop.lyapunov_max = s->lyap[0];
    for (int k = 0; k < HOP_MAX_ATTR; k++)
        if (k < h->nattr)
            memcpy(s->hop_hist[k], h->a[k].hist, sizeof s->hop_hist[k]);
        else
            memset(s->hop_hist[k], 0, sizeof s->hop_hist[k]);
}

void engine_traj_status(const struct engine_traj *t, struct engine_status *s)
{
    engine_status_base(t, s);
    engine_status_hops(s, &t->hop);
}
