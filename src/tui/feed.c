/* feed.c: the engine's view of a trajectory, computed on the caller's
 * thread (include/tui_feed.h). */
#include "tui_feed.h"

#include <math.h>
#include <string.h>

#include "attr.h"
#include "hop.h"
#include "orbit.h"

int ui_feed_run(const struct engine_config *cfg, uint64_t impacts, struct engine_view *v,
                const char **err)
{
    struct orbit o;
    const char *why = 0;
    if (model_params_check(&cfg->p, &why)) {
        *err = why ? why : "bad parameters";
        return -1;
    }
    if (orbit_init(&o, &cfg->p, cfg->sigma, cfg->seed, 0, cfg->s0, cfg->v0, cfg->tau0, 1)) {
        *err = "bad initial condition";
        return -1;
    }
    v->attr_ready = 0;
    if (cfg->find_attractors) {
        struct attr_config ac = attr_default_config();
        ac.samples = cfg->attr_samples > 0 ? cfg->attr_samples : ENGINE_ATTR_SAMPLES;
        ac.max_impacts = cfg->attr_max_impacts > 0 ? cfg->attr_max_impacts : ENGINE_ATTR_MAX_IMPACTS;
        if (attr_find(&cfg->p, &ac, &v->attrs) == 0)
            v->attr_ready = 1;
    }
    double tol = cfg->label_tol > 0 ? cfg->label_tol : ENGINE_LABEL_TOL;
    double vmin = cfg->hist_vmin, vmax = cfg->hist_vmax;
    if (!(vmin < vmax)) {
        vmin = ENGINE_HIST_VMIN;
        vmax = ENGINE_HIST_VMAX;
    }
    double scale = ENGINE_HIST_H / (vmax - vmin);
    if (v->hist)
        memset(v->hist, 0, sizeof *v->hist * ENGINE_HIST_W * ENGINE_HIST_H);
    v->hist_total = v->hist_outside = 0;
    v->hist_max = 0;
    v->count = 0;
    v->head = 0;
    int label = v->attr_ready ? ENGINE_LABEL_NONE : ENGINE_LABEL_UNKNOWN;
    /* hop tracker as the engine's (engine.h "HOP STATISTICS"; no basin grid) */
    struct hop_tracker hop;
    if (v->attr_ready) {
        double lim = ENGINE_TOL_MARGIN * hop_max_tol(&v->attrs);
        if (tol > lim)
            tol = lim;
        struct hop_rule rule = {.tol = tol,
                                .confirm = cfg->hop_confirm > 0 ? cfg->hop_confirm : HOP_DEFAULT_CONFIRM};
        hop_init(&hop, &rule, v->attrs.n > 0 ? v->attrs.n : 1);
    }
    uint64_t n;
    for (n = 0; n < impacts; n++) {
        struct orbit_impact im;
        enum map_status st = orbit_advance(&o, &im);
        if (st != MAP_OK && st != MAP_STUCK)
            break;
        struct map_state ms = {.phase = im.tau_mod, .periods = 0, .s = (double)im.wall, .v = im.v};
        if (v->attr_ready)
            label = attr_proximity(&v->attrs, &ms, tol);
        struct engine_impact *x;
        if (v->count < v->cap) {
            x = &v->ring[(v->head + v->count) % v->cap];
            v->count++;
        } else {
            x = &v->ring[v->head];
            v->head = (v->head + 1) % v->cap;
        }
        x->n = o.n;
        x->epoch = 0;
        x->wall = (int8_t)im.wall;
        x->stuck = (int8_t)im.stuck;
        x->label = (int16_t)label;
        x->tau_mod = im.tau_mod;
        x->v = im.v;
        x->alpha_eff = im.alpha_eff;
        x->launch_phase = o.info.launch_phase;
        x->launch_s = o.info.launch_s;
        x->launch_v = o.info.launch_v;
        x->delta = im.delta;
        x->basin = ENGINE_BASIN_UNKNOWN;
        x->sigma = cfg->sigma;
        x->residence = ENGINE_LABEL_UNKNOWN;
        if (v->attr_ready) {
            hop_feed(&hop, label);
            x->residence = (int8_t)hop.stay;
        }
        if (o.lyap.steps) {
            double inv = 1.0 / (double)o.lyap.steps;
            x->lyap[0] = o.lyap.sum[0] * inv;
            x->lyap[1] = o.lyap.sum[1] * inv;
        } else {
            x->lyap[0] = x->lyap[1] = (double)NAN;
        }
        double fy = (im.v - vmin) * scale;
        if (v->hist && fy >= 0 && fy < ENGINE_HIST_H) {
            int ix = (int)(im.tau_mod * (ENGINE_HIST_W / MODEL_TWO_PI));
            if (ix >= ENGINE_HIST_W)
                ix = ENGINE_HIST_W - 1;
            uint32_t k = ++v->hist[(int)fy * ENGINE_HIST_W + ix];
            if (k > v->hist_max)
                v->hist_max = k;
            v->hist_total++;
        } else {
            v->hist_outside++;
        }
    }
    v->generation++;
    v->hist_generation++;
    v->attr_generation++;
    v->hist_vmin = vmin;
    v->hist_vmax = vmax;
    v->p = cfg->p;
    v->sigma = cfg->sigma;
    v->seed = cfg->seed;
    v->s0 = cfg->s0;
    v->v0 = cfg->v0;
    v->tau0 = cfg->tau0;
    v->paused = 1;
    v->speed = cfg->speed;
    v->epoch = 0;
    v->n = o.n;
    v->total = o.n;
    v->stick_count = o.stick_count;
    v->ips = 0;
    lyap_exponents(&o.lyap, v->lyap);
    double md = lyap_mean_delta(&o.lyap);
    v->identity = isfinite(md) ? 2 * log(cfg->p.r) - cfg->p.beta * md : (double)NAN;
    v->status = (int)o.status;
    v->current_label = v->count > 0 ? label : ENGINE_LABEL_UNKNOWN;
    v->label_tol = tol;
    v->hop_ready = v->attr_ready;
    if (v->attr_ready) {
        hop_summary(&hop, &o.lyap, &v->hop);
        for (int k = 0; k < HOP_MAX_ATTR && k < hop.nattr; k++)
            memcpy(v->hop_hist[k], hop.a[k].hist, sizeof v->hop_hist[k]);
    }
    return 0;
}
