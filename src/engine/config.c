/* config.c: the engine's defaults and the checks of configs and commands
 * (include/engine.h). */
#include <math.h>
#include <string.h>

#include "internal.h"

void engine_default_config(struct engine_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->p = model_paper_params();
    cfg->sigma = 0;
    cfg->seed = 1;
    cfg->s0 = MODEL_DEFAULT_S0;
    cfg->v0 = MODEL_DEFAULT_V0;
    cfg->tau0 = MODEL_DEFAULT_TAU0;
    cfg->speed = ENGINE_SPEED_MAX;
    cfg->paused = 0;
    cfg->ring_capacity = ENGINE_RING_DEFAULT;
    cfg->find_attractors = 1;
    cfg->attr_samples = ENGINE_ATTR_SAMPLES;
    cfg->attr_max_impacts = ENGINE_ATTR_MAX_IMPACTS;
    cfg->label_tol = ENGINE_LABEL_TOL;
    cfg->hop_confirm = HOP_DEFAULT_CONFIRM;
    cfg->hist_vmin = ENGINE_HIST_VMIN;
    cfg->hist_vmax = ENGINE_HIST_VMAX;
    cfg->transient = ENGINE_TRANSIENT;
}

static int ic_ok(double s0, double v0, double tau0)
{
    return isfinite(s0) && isfinite(v0) && isfinite(tau0) && s0 >= -1 && s0 <= 0;
}

static int speed_ok(double x) { return isfinite(x) && x >= 0; }

int engine_range_ok(double lo, double hi) { return isfinite(lo) && isfinite(hi) && lo < hi; }

int engine_ring_capacity(const struct engine_config *cfg)
{
    return cfg->ring_capacity != 0 ? cfg->ring_capacity : ENGINE_RING_DEFAULT;
}

struct attr_config engine_attr_config(const struct engine_config *cfg)
{
    struct attr_config ac = attr_default_config();
    ac.samples = cfg->attr_samples > 0 ? cfg->attr_samples : ENGINE_ATTR_SAMPLES;
    ac.max_impacts = cfg->attr_max_impacts > 0 ? cfg->attr_max_impacts : ENGINE_ATTR_MAX_IMPACTS;
    return ac;
}

int engine_config_check(struct engine_config *c, const char **why_out)
{
    const char *why = 0;
    c->ring_capacity = engine_ring_capacity(c);
    if (c->label_tol == 0)
        c->label_tol = ENGINE_LABEL_TOL;
    if (c->hop_confirm == 0)
        c->hop_confirm = HOP_DEFAULT_CONFIRM;
    if (c->hist_vmin == 0 && c->hist_vmax == 0) {
        c->hist_vmin = ENGINE_HIST_VMIN;
        c->hist_vmax = ENGINE_HIST_VMAX;
    }
    if (c->attr_samples == 0)
        c->attr_samples = ENGINE_ATTR_SAMPLES;
    if (c->attr_max_impacts == 0)
        c->attr_max_impacts = ENGINE_ATTR_MAX_IMPACTS;
    if (c->basin_grid == 0)
        c->basin_grid = ENGINE_BASIN_GRID;
    if (c->basin_threads == 0)
        c->basin_threads = 1;
    if (c->transient == 0)
        c->transient = ENGINE_TRANSIENT;
    if (model_params_check(&c->p, &why) != 0)
        ;
    else if (!(c->sigma >= 0 && c->sigma < 1))
        why = "sigma must be in [0, 1)";
    else if (!ic_ok(c->s0, c->v0, c->tau0))
        why = "the initial condition needs -1 <= s0 <= 0 and finite v0, tau0";
    else if (!speed_ok(c->speed))
        why = "speed must be >= 0 (0: flat out)";
    else if (c->ring_capacity < 1 || c->ring_capacity > (1 << 26))
        why = "ring_capacity must be in 1 .. 2^26";
    else if (!(c->label_tol > 0 && c->label_tol <= 1))
        why = "label_tol must be in (0, 1]";
    else if (c->hop_confirm < 1 || c->hop_confirm > 1000000)
        why = "hop_confirm must be in 1 .. 1e6";
    else if (!engine_range_ok(c->hist_vmin, c->hist_vmax))
        why = "the histogram range needs hist_vmin < hist_vmax";
    else if (c->attr_samples < 1 || c->attr_max_impacts < 1)
        why = "attr_samples and attr_max_impacts must be >= 1";
    else if (c->basin_grid != -1 && (c->basin_grid < 2 || c->basin_grid > 4096))
        why = "basin_grid must be in 2 .. 4096 (or -1: no grid)";
    else if (c->basin_threads < 0 || c->basin_threads > 1024)
        why = "basin_threads must be in 0 .. 1024";
    else if (c->transient != -1 && (c->transient < 1 || c->transient > ENGINE_TRANSIENT_MAX))
        why = "transient must be in 1 .. 1e9 (or -1: none)";
    if (why && why_out)
        *why_out = why;
    return why ? -1 : 0;
}

int engine_cmd_ok(const struct engine_cmd *c)
{
    double x = c->x[0];
    switch (c->kind) {
    case ENGINE_SET_ALPHA: return isfinite(x) && x >= 0;
    case ENGINE_SET_BETA: return isfinite(x) && x > 0;
    case ENGINE_SET_GAMMA: return isfinite(x);
    case ENGINE_SET_R: return isfinite(x) && x > 0 && x < 1;
    case ENGINE_SET_SIGMA: return isfinite(x) && x >= 0 && x < 1;
    case ENGINE_SET_IC: return ic_ok(c->x[0], c->x[1], c->x[2]);
    case ENGINE_SET_SPEED: return speed_ok(x);
    case ENGINE_SET_RAMP:
        return isfinite(x) && x >= 0 && x <= ENGINE_RAMP_RATE_MAX && isfinite(c->x[1]) &&
               c->x[1] >= 0 && c->x[1] < 1;
    case ENGINE_STEP: return c->u <= STEP_MAX;
    case ENGINE_SET_TRANSIENT: return c->u <= ENGINE_TRANSIENT_MAX;
    case ENGINE_SET_SEED:
    case ENGINE_RESET:
    case ENGINE_PAUSE:
    case ENGINE_RESUME:
    case ENGINE_TOGGLE_PAUSE:
    case ENGINE_CLEAR:
    case ENGINE_QUIT:
        return 1;
    }
    return 0;
}
