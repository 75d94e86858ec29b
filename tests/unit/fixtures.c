/* fixtures.c: see fixtures.h. */
#include "fixtures.h"

#include "model.h"

const struct attr_set *fixture_paper_set(void)
{
    static struct attr_set set;
    static int state; /* 0: not yet, 1: found, -1: attr_find failed */
    if (state == 0) {
        struct model_params p = model_paper_params();
        struct attr_config cfg = attr_default_config();
        state = attr_find(&p, &cfg, &set) == 0 ? 1 : -1;
    }
    return state > 0 ? &set : 0;
}
