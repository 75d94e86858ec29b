/* cmd_lyap.c: `rattle lyap [--json] [--series]`, the Lyapunov spectrum of
 * one (noisy) trajectory per impact, with the area identity as a check.
 *
 * The orbit runs with its Jacobian on (orbit_init(..., lyapunov = 1));
 * after --transient impacts the accumulator is restarted (lyap_init), so
 * the spectrum, the mean flight time <Delta> and the sticking count cover
 * only the --impacts impacts that follow.  The identity value is
 * 2 ln r - beta <Delta> + S/N (MODEL.md, and lyap.h for S): steps with a
 * sticking phase have a zero Jacobian and are left out of the exponents and
 * of <Delta>, and they break the telescoping product prod |v_n| / |v_{n+1}|;
 * S/N, the "sticking_term", is the sum over them of ln |v_resume / v_break|
 * divided by the counted steps (0 without sticking).  So the identity value
 * equals lambda1 + lambda2 up to the boundary term (1/N) ln |v_first / v_last|,
 * with or without sticking: the two agree to O(1/N).
 *
 * Output: a "key value" table (text), or one JSON line
 *   {"params":{...},"impacts":N,"lyapunov":[l1,l2],"sum":..,"identity":..,
 *    "sticking_term":..,"mean_flight":..,"sticking":K}
 * or, with --series, CSV `n,lambda1,lambda2` of the running estimates every
 * --every impacts (n counts impacts after the transient; the last impact
 * is always written).  With --transient 0 the first impact (the flight from
 * the initial condition) has no Jacobian, so N - 1 steps are counted.
 * Bad input: exit 2, stdout empty.  An orbit that ends
 * early (stuck forever, stalled) exits 1 with a message on stderr.
 */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "orbit.h"

#define LYAP_MAX_COUNT 1000000000LL /* impacts, transient, every */

enum { OPT_JSON = CLI_OPT_FIRST_FREE, OPT_SERIES, OPT_IMPACTS, OPT_TRANSIENT, OPT_EVERY };

static void usage(FILE *f)
{
    fputs("usage: rattle lyap [--json | --series] [options]\n"
          "\n"
          "Lyapunov exponents per impact of one trajectory (analytic Jacobian, QR),\n"
          "after a transient: lambda1, lambda2, their sum, the identity value\n"
          "2 ln r - beta <Delta> + sticking term (<Delta>: mean flight time), the mean\n"
          "flight time and the number of steps with a sticking phase.  Those steps have\n"
          "a zero Jacobian and are left out; the sticking term (their ln|v_after/v_before|\n"
          "over N) restores the identity.  With noise (--sigma) each flight has its own\n"
          "alpha.  The sum and the identity agree up to the boundary term\n"
          "(1/N) ln|v_first / v_last|.\n"
          "\n"
          "Options:\n"
          "  --json          one JSON object instead of the text table\n"
          "  --series        CSV n,lambda1,lambda2 of the running estimates instead\n"
          "                  (n: impacts after the transient)\n"
          "  --every K       with --series: a row every K impacts (100), 1 .. 1e9\n"
          "  --impacts N     impacts counted (100000), 1 .. 1e9\n"
          "  --transient N   impacts run before counting (1000), 0 .. 1e9\n"
          "  -h, --help      this text\n"
          "\n" CLI_COMMON_HELP
          "\n"
          "Exit status: 0 ok; 1 the orbit ended early, or no step could be counted;\n"
          "2 bad input.\n"
          "\n"
          "Examples:\n"
          "  rattle lyap --alpha 1.95 --json                 (chaotic: lambda1 > 0)\n"
          "  rattle lyap --alpha 1.985 --sigma 0.02 --series --every 1000\n",
          f);
}

static void print_end(const char *cmd, enum map_status st, unsigned long long n)
{
    const char *why = st == MAP_STUCK_FOREVER
                          ? "the tooth sticks to a wall forever (gamma > alpha sqrt(1 + beta^2))"
                      : st == MAP_STALLED ? "the impact finder hit its work bound (stalled flight)"
                                          : "the map reported bad input";
    fprintf(stderr, "rattle %s: the orbit ended after impact %llu: %s\n", cmd, n, why);
}

int cli_lyap_main(int argc, char **argv)
{
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"json", no_argument, 0, OPT_JSON},
        {"series", no_argument, 0, OPT_SERIES},
        {"impacts", required_argument, 0, OPT_IMPACTS},
        {"transient", required_argument, 0, OPT_TRANSIENT},
        {"every", required_argument, 0, OPT_EVERY},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct cli_common c;
    cli_common_defaults(&c);
    long long impacts = 100000, transient = 1000, every = 100;
    int json = 0, series = 0, every_given = 0;
    const char *every_arg = 0;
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
        case OPT_JSON:
            json = 1;
            break;
        case OPT_SERIES:
            series = 1;
            break;
        case OPT_IMPACTS:
            if (cli_parse_count(cmd, "impacts", optarg, 1, LYAP_MAX_COUNT, &impacts))
                return 2;
            break;
        case OPT_TRANSIENT:
            if (cli_parse_count(cmd, "transient", optarg, 0, LYAP_MAX_COUNT, &transient))
                return 2;
            break;
        case OPT_EVERY:
            if (cli_parse_count(cmd, "every", optarg, 1, LYAP_MAX_COUNT, &every))
                return 2;
            every_given = 1;
            every_arg = optarg;
            break;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);
    if (json && series)
        return cli_bad(cmd, "--json and --series: choose one output (allowed: either, or neither)");
    if (every_given && !series)
        return cli_bad(cmd, "--every '%s': only with --series (allowed: add --series)", every_arg);

    struct orbit o;
    const char *why = 0;
    if (model_params_check(&c.p, &why) != 0)
        return cli_bad(cmd, "bad parameters: %s", why ? why : "see rattle lyap --help");
    if (orbit_init(&o, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 1) != 0)
        return cli_bad(cmd, "bad initial condition (s0 %g, v0 %g, tau0 %g)", c.s0, c.v0, c.tau0);

    enum map_status st = MAP_OK;
    for (long long k = 0; k < transient && (st == MAP_OK || st == MAP_STUCK); k++)
        st = orbit_advance(&o, 0);
    lyap_init(&o.lyap);
    uint64_t stick0 = o.stick_count;
    double l[2];
    if (series)
        printf("n,lambda1,lambda2\n");
    for (long long k = 1; k <= impacts && (st == MAP_OK || st == MAP_STUCK); k++) {
        st = orbit_advance(&o, 0);
        if (series && (st == MAP_OK || st == MAP_STUCK) && (k % every == 0 || k == impacts)) {
            lyap_exponents(&o.lyap, l);
            printf("%lld,%.17g,%.17g\n", k, l[0], l[1]);
        }
    }
    if (st != MAP_OK && st != MAP_STUCK) {
        fflush(stdout);
        print_end(cmd, st, (unsigned long long)o.n);
        return 1;
    }
    lyap_exponents(&o.lyap, l);
    double mean = lyap_mean_delta(&o.lyap);
    double sum = l[0] + l[1];
    double stick_term = lyap_sticking_term(&o.lyap);
    double identity = lyap_identity(&o.lyap, c.p.r, c.p.beta);
    unsigned long long sticking = (unsigned long long)(o.stick_count - stick0);
    if (json) {
        fputc('{', stdout);
        cli_json_params(stdout, &c);
        printf(",\"impacts\":%lld,\"lyapunov\":[", impacts);
        cli_json_double(stdout, l[0]);
        fputc(',', stdout);
        cli_json_double(stdout, l[1]);
        fputs("],\"sum\":", stdout);
        cli_json_double(stdout, sum);
        fputs(",\"identity\":", stdout);
        cli_json_double(stdout, identity);
        fputs(",\"sticking_term\":", stdout);
        cli_json_double(stdout, stick_term);
        fputs(",\"mean_flight\":", stdout);
        cli_json_double(stdout, mean);
        printf(",\"sticking\":%llu}\n", sticking);
    } else if (!series) {
        printf("impacts      %lld (after a transient of %lld)\n", impacts, transient);
        printf("lambda1      %.12g\n", l[0]);
        printf("lambda2      %.12g\n", l[1]);
        printf("sum          %.12g\n", sum);
        printf("identity     %.12g   (2 ln r - beta <Delta> + sticking term)\n", identity);
        printf("sticking_term %.12g  (sum over sticking steps of ln|v_after / v_before|, / N)\n",
               stick_term);
        printf("mean_flight  %.12g\n", mean);
        printf("sticking     %llu\n", sticking);
        if (sticking)
            printf("note         the %llu sticking steps have a zero Jacobian (the contact forgets "
                   "the arrival): they are left out of lambda1, lambda2 and <Delta>\n",
                   sticking);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rattle %s: write error on stdout\n", cmd);
        return 1;
    }
    if (o.lyap.steps == 0) {
        fprintf(stderr, "rattle %s: no step could be counted (every step stuck, or only the "
                        "first impact): the exponents are undefined\n", cmd);
        return 1;
    }
    return 0;
}
