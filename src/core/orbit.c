/* orbit.c: a noisy trajectory of the impact map; see include/orbit.h. */
#include "orbit.h"

#include <math.h>

int orbit_init(struct orbit *o, const struct model_params *p, double sigma,
               uint64_t seed, uint64_t stream, double s0, double v0, double tau0,
               int lyapunov)
{
    if (model_params_check(p, 0) != 0 || !(sigma >= 0 && sigma < 1) ||
        !isfinite(s0) || !isfinite(v0) || !isfinite(tau0) || s0 < -1 || s0 > 0)
        return -1;
    *o = (struct orbit){0};
    o->p = *p;
    o->sigma = sigma;
    rng_seed(&o->rng, seed, stream);
    long long k;
    double ph = model_reduce_phase(tau0, &k);
    o->ic = (struct map_state){.phase = ph, .periods = k, .s = s0, .v = v0};
    o->lyapunov = lyapunov;
    lyap_init(&o->lyap);
    o->status = MAP_OK;
    return 0;
}

void orbit_set_alpha(struct orbit *o, double alpha) { o->p.alpha = alpha; }
void orbit_set_sigma(struct orbit *o, double sigma) { o->sigma = sigma; }

enum map_status orbit_advance(struct orbit *o, struct orbit_impact *out)
{
    if (o->status != MAP_OK && o->status != MAP_STUCK)
        return o->status;
    double pn = rng_symmetric(&o->rng);
    double alpha_eff = o->p.alpha * (1.0 + o->sigma * pn);
    struct map_state next;
    enum map_status st;
    if (o->n == 0) {
        st = map_first_impact(&o->p, alpha_eff, &o->ic, &next, &o->info);
    } else {
        st = map_step(&o->p, alpha_eff, &o->st, &next, &o->info);
        if (o->lyapunov && (st == MAP_OK || st == MAP_STUCK)) {
            double J[2][2];
            int ok = map_jacobian(&o->p, alpha_eff, &o->st, &next, &o->info, J);
            lyap_add_step(&o->lyap, J, ok, o->info.delta, o->st.v, next.v);
        }
    }
    o->status = st;
    if (st != MAP_OK && st != MAP_STUCK)
        return st;
    if (st == MAP_STUCK)
        o->stick_count++;
    o->st = next;
    o->n++;
    o->alpha_eff = alpha_eff;
    o->last_delta = o->info.delta;
    if (out) {
        out->n = o->n;
        out->tau = map_tau(&next);
        out->tau_mod = next.phase;
        out->v = next.v;
        out->wall = next.s > -0.5 ? 0 : -1;
        out->alpha_eff = alpha_eff;
        out->stuck = st == MAP_STUCK;
        out->delta = o->info.delta;
    }
    return st;
}
