/* cmd_flow.c: `rattle flow`, the continuous-time path of one trajectory as
 * CSV `tau,s,v` (tau absolute), for the phase portraits (s, v) of Fig. 3.
 *
 * Each flight k (from impact k-1, or from the initial condition for k = 1,
 * to impact k) is written as:
 *   - its start at the time of impact k-1: (wall, -r v_{k-1}), after the
 *     reset (for k = 1 the initial condition (s0, v0));
 *   - if the step went through a sticking phase (map_step_info.stick_time):
 *     the contact, s = wall and v = 0, from the end of the chatter
 *     (launch_phase - stick_time) to the release (launch_phase), sampled on
 *     the same grid; the accumulated chatter before it (speeds below
 *     MAP_CHATTER_V) is not resolved;
 *   - the free flight from its launch (launch_phase, launch_s, launch_v,
 *     alpha_eff of that flight), evaluated with flight_eval at t = j h,
 *     h = 2 pi / K, for every j >= 1 with t before the impact;
 *   - the impact itself: (tau_k, wall, v_k) with s exactly 0 or -1 and the
 *     velocity just before the reset.
 * So an impact time appears twice: once with the arrival velocity (closing
 * a flight) and once with the reset one (opening the next).  Flights 1 ..
 * transient are computed but not written; then `impacts` flights are.
 * Reals use %.17g.  Bad input: exit 2, stdout empty.  An orbit that ends
 * early keeps what was written and exits 1 with a message on stderr.
 */
#include <stddef.h>
#include <stdio.h>

#include "cli.h"
#include "flight.h"
#include "orbit.h"

#define FLOW_MAX_COUNT 1e9      /* flights, transient */
#define FLOW_MAX_PER_PERIOD 1e6 /* samples per forcing period */

struct flow_args {
    struct cli_common c;
    long long impacts, transient, per_period;
};

#define A(f) offsetof(struct flow_args, f)
static const struct cli_opt opts[] = {
    {"impacts", CLI_COUNT, A(impacts), "N", "1000", "flights to write", .lo = 1, .hi = FLOW_MAX_COUNT},
    {"transient", CLI_COUNT, A(transient), "N", "0", "flights computed but not written first",
     .lo = 0, .hi = FLOW_MAX_COUNT},
    {"per-period", CLI_COUNT, A(per_period), "K", "200", "samples per forcing period 2pi",
     .lo = 1, .hi = FLOW_MAX_PER_PERIOD},
    {0},
};
#undef A

const struct cli_command cli_cmd_flow = {
    .name = "flow",
    .summary = "the continuous-time path between impacts, CSV tau,s,v",
    .synopsis = "[options]",
    .description =
        "The continuous-time path between impacts, CSV to stdout with the header\n"
        "  tau,s,v\n"
        "(tau absolute, -1 <= s <= 0).  Each flight is sampled K times per forcing\n"
        "period from its launch with the exact flight formulas; a sticking phase is\n"
        "written as s = wall, v = 0 up to the release; every impact is written with\n"
        "s exactly 0 or -1 and the arrival velocity, then the next flight opens at the\n"
        "same tau with the reset velocity -r v.  Reals are printed with %.17g.\n",
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct flow_args, c),
    .size = sizeof(struct flow_args),
    .exit_status = "0 ok; 1 the orbit ended early (what was computed is kept); 2 bad input;\n"
                   "128+N signal N.",
    .examples = "  rattle flow --alpha 1.985 --transient 2000 --impacts 5 --per-period 400\n"
                "  (the attractor A of Fig. 3, one forcing period = 5 flights)\n",
    .main = cli_flow_main,
};

static void row(double tau, double s, double v)
{
    printf("%.17g,%.17g,%.17g\n", tau, s, v);
}

/* Writes flight k: pre is the state the step started from (the initial
 * condition for the first flight), next the impact it ended at. */
static void write_flight(const struct orbit *o, int first, const struct map_state *pre,
                         const struct map_state *next, double h)
{
    const struct map_step_info *in = &o->info;
    const struct model_params *p = &o->p;
    double T0 = MODEL_TWO_PI * (double)pre->periods; /* phases below are relative to it */
    /* start of the step, just after the reset */
    if (first)
        row(T0 + pre->phase, pre->s, pre->v);
    else
        row(T0 + pre->phase, pre->s, 0.0 - p->r * pre->v);
    double t_free = pre->phase + in->delta - in->launch_phase;
    if (in->status == MAP_STUCK) {
        double t0 = in->launch_phase - in->stick_time;
        if (t0 > pre->phase)
            row(T0 + t0, in->launch_s, 0.0);
        for (double j = 1;; j++) {
            double t = j * h;
            if (!(t < in->stick_time))
                break;
            row(T0 + t0 + t, in->launch_s, 0.0);
        }
    }
    struct flight f;
    flight_init(&f, o->alpha_eff, p->beta, p->gamma, in->launch_phase, in->launch_s,
                in->launch_v);
    if (in->status == MAP_STUCK || in->launch_phase != pre->phase)
        row(T0 + in->launch_phase, in->launch_s, in->launch_v); /* the release */
    for (double j = 1;; j++) {
        double t = j * h;
        if (!(t < t_free))
            break;
        struct flight_point pt;
        flight_eval(&f, t, &pt);
        row(T0 + in->launch_phase + t, in->launch_s + pt.ds, pt.v);
    }
    row(map_tau(next), next->s, next->v);
}

int cli_flow_main(int argc, char **argv)
{
    const char *cmd = "flow";
    struct flow_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_flow, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct cli_common c = a.c;
    long long impacts = a.impacts, transient = a.transient, per_period = a.per_period;

    struct orbit o;
    const char *why = 0;
    if (model_params_check(&c.p, &why) != 0)
        return cli_bad(cmd, "bad parameters: %s", why ? why : "see rattle flow --help");
    if (orbit_init(&o, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0) != 0)
        return cli_bad(cmd, "bad initial condition (s0 %g, v0 %g, tau0 %g)", c.s0, c.v0, c.tau0);
    double h = MODEL_TWO_PI / (double)per_period;

    enum map_status st = MAP_OK;
    for (long long k = 0; k < transient; k++) {
        st = orbit_advance(&o, 0);
        if (st != MAP_OK && st != MAP_STUCK)
            break;
    }
    printf("tau,s,v\n");
    if (st == MAP_OK || st == MAP_STUCK) {
        for (long long k = 0; k < impacts; k++) {
            int first = o.n == 0;
            struct map_state pre = first ? o.ic : o.st;
            st = orbit_advance(&o, 0);
            if (st != MAP_OK && st != MAP_STUCK)
                break;
            write_flight(&o, first, &pre, &o.st, h);
        }
    }
    if (cli_finish(cmd, 0) != 0)
        return 1;
    if (st != MAP_OK && st != MAP_STUCK) {
        const char *end = st == MAP_STUCK_FOREVER
                              ? "the tooth sticks to a wall forever (gamma > alpha sqrt(1 + beta^2))"
                          : st == MAP_STALLED ? "the impact finder hit its work bound (stalled flight)"
                                              : "the map reported bad input";
        fprintf(stderr, "rattle %s: the orbit ended after impact %llu: %s\n", cmd,
                (unsigned long long)o.n, end);
        return 1;
    }
    return 0;
}
