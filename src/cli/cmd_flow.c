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
#include <stdio.h>

#include "cli.h"
#include "flight.h"
#include "orbit.h"

#define FLOW_MAX_COUNT 1000000000LL   /* flights, transient */
#define FLOW_MAX_PER_PERIOD 1000000LL /* samples per forcing period */

enum { OPT_IMPACTS = CLI_OPT_FIRST_FREE, OPT_TRANSIENT, OPT_PER_PERIOD };

static void usage(FILE *f)
{
    fputs("usage: rattle flow [options]\n"
          "\n"
          "The continuous-time path between impacts, CSV to stdout with the header\n"
          "  tau,s,v\n"
          "(tau absolute, -1 <= s <= 0).  Each flight is sampled K times per forcing\n"
          "period from its launch with the exact flight formulas; a sticking phase is\n"
          "written as s = wall, v = 0 up to the release; every impact is written with\n"
          "s exactly 0 or -1 and the arrival velocity, then the next flight opens at the\n"
          "same tau with the reset velocity -r v.  Reals are printed with %.17g.\n"
          "\n"
          "Options:\n"
          "  --impacts N     flights to write (1000), 1 .. 1e9\n"
          "  --transient N   flights computed but not written first (0), 0 .. 1e9\n"
          "  --per-period K  samples per forcing period 2pi (200), 1 .. 1e6\n"
          "  -h, --help      this text\n"
          "\n" CLI_COMMON_HELP
          "\n"
          "Exit status: 0 ok; 1 the orbit ended early (what was computed is kept);\n"
          "2 bad input.\n"
          "\n"
          "Example (the attractor A of Fig. 3, one forcing period = 5 flights):\n"
          "  rattle flow --alpha 1.985 --transient 2000 --impacts 5 --per-period 400\n",
          f);
}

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
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"impacts", required_argument, 0, OPT_IMPACTS},
        {"transient", required_argument, 0, OPT_TRANSIENT},
        {"per-period", required_argument, 0, OPT_PER_PERIOD},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct cli_common c;
    cli_common_defaults(&c);
    long long impacts = 1000, transient = 0, per_period = 200;
    int opt;
    while ((opt = getopt_long(argc, argv, ":h", longopts, 0)) != -1) {
        int rc = cli_common_option(cmd, &c, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1)
            continue;
        switch (opt) {
        case 'h':
            usage(stdout);
            return 0;
        case OPT_IMPACTS:
            if (cli_parse_count(cmd, "impacts", optarg, 1, FLOW_MAX_COUNT, &impacts))
                return 2;
            break;
        case OPT_TRANSIENT:
            if (cli_parse_count(cmd, "transient", optarg, 0, FLOW_MAX_COUNT, &transient))
                return 2;
            break;
        case OPT_PER_PERIOD:
            if (cli_parse_count(cmd, "per-period", optarg, 1, FLOW_MAX_PER_PERIOD, &per_period))
                return 2;
            break;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);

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
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rattle %s: write error on stdout\n", cmd);
        return 1;
    }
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
