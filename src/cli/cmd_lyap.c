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
#include <stddef.h>
#include <stdio.h>

#include "cli.h"
#include "orbit.h"

#define LYAP_MAX_COUNT 1e9 /* impacts, transient, every */

struct lyap_args {
    struct cli_common c;
    int json, series;
    long long impacts, transient, every;
};

#define A(f) offsetof(struct lyap_args, f)
static const struct cli_opt opts[] = {
    {"json", CLI_FLAG, A(json), 0, 0, "one JSON object instead of the text table", .flags = 0},
    {"series", CLI_FLAG, A(series), 0, 0,
     "CSV n,lambda1,lambda2 of the running estimates (n: impacts after the transient)", .flags = 0},
    {"every", CLI_COUNT, A(every), "K", "100", "with --series: a row every K impacts", .lo = 1,
     .hi = LYAP_MAX_COUNT},
    {"impacts", CLI_COUNT, A(impacts), "N", "100000", "impacts counted", .lo = 1,
     .hi = LYAP_MAX_COUNT},
    {"transient", CLI_COUNT, A(transient), "N", "1000", "impacts run before counting", .lo = 0,
     .hi = LYAP_MAX_COUNT},
    {0},
};
#undef A

const struct cli_command cli_cmd_lyap = {
    .name = "lyap",
    .summary = "Lyapunov spectrum and the area identity",
    .synopsis = "[--json | --series] [options]",
    .description =
        "Lyapunov exponents per impact of one trajectory (analytic Jacobian, QR),\n"
        "after a transient: lambda1, lambda2, their sum, the identity value\n"
        "2 ln r - beta <Delta> + sticking term (<Delta>: mean flight time), the mean\n"
        "flight time and the number of steps with a sticking phase.  Those steps have\n"
        "a zero Jacobian and are left out; the sticking term (their ln|v_after/v_before|\n"
        "over N) restores the identity.  With noise (--sigma) each flight has its own\n"
        "alpha.  The sum and the identity agree up to the boundary term\n"
        "(1/N) ln|v_first / v_last|.\n",
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct lyap_args, c),
    .size = sizeof(struct lyap_args),
    .exit_status = "0 ok; 1 the orbit ended early, or no step could be counted; 2 bad input;\n"
                   "128+N signal N.",
    .examples = "  rattle lyap --alpha 1.95 --json                 (chaotic: lambda1 > 0)\n"
                "  rattle lyap --alpha 1.985 --sigma 0.02 --series --every 1000\n",
    .main = cli_lyap_main,
};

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
    const char *cmd = "lyap";
    struct lyap_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_lyap, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct cli_common c = a.c;
    long long impacts = a.impacts, transient = a.transient, every = a.every;
    int json = a.json, series = a.series;
    int every_given = cli_given(&cli_cmd_lyap, &pr, "every");
    const char *every_arg = pr.raw[2];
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
        if (cli_finish(cmd, 0) != 0)
            return 1;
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
    if (cli_finish(cmd, 0) != 0)
        return 1;
    if (o.lyap.steps == 0) {
        fprintf(stderr, "rattle %s: no step could be counted (every step stuck, or only the "
                        "first impact): the exponents are undefined\n", cmd);
        return 1;
    }
    return 0;
}
