/* fuzz_prompt.c: the explorer's ':' prompt parser (ui_prompt_parse,
 * src/tui/prompt.c) on any line.  It returns 0, 1 (quit) or -1 with a
 * message; it queues at most a few commands, and every value it accepts
 * is finite. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "fuzz.h"
#include "tui.h"

const char *const fuzz_seeds[] = {
    "alpha 1.985", "beta 0.1", "gamma 0.05", "r 0.9", "sigma 0.008", "seed 7",
    "ic -0.5 0.3 1.0", "speed 200", "speed max", "view basins", "pause", "resume",
    "reset", "clear", "quit", "ramp 1e-8 0.04", "ramp off", "a 1.99", "  ic  -0.5 0.3 1 ",
    0,
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char line[UI_PROMPT_MAX + 1];
    size_t n = size < UI_PROMPT_MAX ? size : UI_PROMPT_MAX;
    memcpy(line, data, n);
    line[n] = 0;
    struct engine_config cfg;
    engine_default_config(&cfg);
    struct ui_state st;
    ui_state_init(&st, &cfg, 1);
    char err[256] = "";
    int rc = ui_prompt_parse(&st, line, err, sizeof err);
    if (rc != 0 && rc != 1 && rc != -1)
        abort();
    if (rc == -1 && !err[0])
        abort(); /* a refusal always says why */
    if (!isfinite(st.want.p.alpha) || !isfinite(st.want.sigma) || !isfinite(st.want.v0))
        abort();
    return 0;
}
