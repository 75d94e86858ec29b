/* feed.c: the engine's view of a trajectory, computed on the caller's
 * thread with the engine's own per-impact path (include/tui_feed.h). */
#include "tui_feed.h"

#include <string.h>

int ui_feed_run(const struct engine_config *cfg, uint64_t impacts, struct engine_view *v,
                const char **err)
{
    struct engine_config c = *cfg;
    struct engine_traj t;
    if (engine_config_check(&c, err) != 0)
        return -1;
    if (engine_traj_init(&t, &c) != 0) {
        *err = "bad initial condition";
        return -1;
    }
    v->attr_ready = 0;
    if (c.find_attractors) {
        struct attr_config ac = engine_attr_config(&c);
        v->attr_ready = attr_find(&c.p, &ac, &v->attrs) == 0;
    }
    engine_traj_set_attrs(&t, v->attr_ready ? &v->attrs : 0);
    memset(v->hist, 0, sizeof *v->hist * ENGINE_HIST_W * ENGINE_HIST_H);
    v->hist_total = v->hist_outside = 0;
    v->hist_max = 0;
    v->hist_vmin = c.hist_vmin;
    v->hist_vmax = c.hist_vmax;
    v->count = v->head = 0;
    for (uint64_t n = 0; n < impacts; n++) {
        struct engine_impact x;
        uint32_t bin;
        if (!engine_step(&t, &x, &bin))
            break;
        engine_view_add(v, &x, bin);
    }
    engine_traj_status(&t, &v->status);
    v->status.total = t.o.n;
    v->status.paused = 1;
    v->status.speed = c.speed;
    v->status.ips = 0;
    v->generation++;
    v->hist_generation++;
    v->attr_generation++;
    return 0;
}
