/* cmd_attractors.c: `rattle attractors [--json]`, the attractors of the
 * noiseless map at given parameters (attr_find, attr.h): label, kind,
 * period in impacts and in forcing periods, the refined cycle's impacts
 * (phase mod 2 pi, velocity just before the impact, wall), its Floquet
 * multipliers, Lyapunov exponents, and the basin fraction with its
 * binomial standard error, from --samples initial conditions on the
 * section s = s0 (v0 in [vmin, vmax], tau0 in [0, 2 pi), sample i from rng
 * stream i of --seed).
 *
 * JSON (one line):
 *   {"params":{...},"samples":N,"attractors":[{"label":"A","kind":"periodic",
 *    "period_impacts":5,"period_forcing":1,"impacts":[{"tau":..,"v":..,
 *    "wall":-1},...],"floquet":[{"re":..,"im":..},..],"sticking":false,
 *    "lyapunov":[l1,l2],"basin_fraction":..,"basin_fraction_err":..},...],
 *    "unresolved_fraction":..,"unresolved_fraction_err":..}
 * A chaotic attractor has "kind":"chaotic", "label":"chaotic", null periods
 * and empty "impacts" and "floquet".  "sticking" is true for a periodic
 * orbit through a sticking phase (cycle.h): its multipliers are 0 and its
 * exponents -inf, written null.  unresolved_fraction counts the
 * samples that reached neither a periodic nor a chaotic verdict within
 * --max-impacts (and those whose orbit failed).
 *
 * The attractors are those of the noiseless map, so --sigma must be 0;
 * --v0 and --tau0 do not apply (the initial conditions are sampled) and are
 * refused rather than silently ignored.
 */
#include <stdio.h>

#include "attr.h"
#include "cli.h"

#define ATTRS_MAX_SAMPLES 10000000LL   /* 1e7 initial conditions */
#define ATTRS_MAX_IMPACTS 100000000LL  /* 1e8 impacts per sample */
/* Below this budget no cycle can be detected (cycle_detect needs a history of
 * 2 qmax = 64 impacts) and the tail exponent is meaningless. */
#define ATTRS_MIN_IMPACTS 100LL
#define ATTRS_MAX_V 1e6                /* |vmin|, |vmax| */

enum { OPT_JSON = CLI_OPT_FIRST_FREE, OPT_SAMPLES, OPT_VMIN, OPT_VMAX, OPT_MAX_IMPACTS };

static void usage(FILE *f)
{
    fputs("usage: rattle attractors [--json] [options]\n"
          "\n"
          "The attractors of the noiseless map: initial conditions on the section\n"
          "s = s0 (v0 uniform in [vmin, vmax], tau0 uniform in [0, 2pi), sample i from\n"
          "noise stream i of --seed) are iterated until they settle on a periodic\n"
          "orbit (refined by Newton; Floquet multipliers), or run out of impacts\n"
          "(then chaotic if the largest Lyapunov exponent of the tail is > 0.005,\n"
          "else unresolved).  Basin fractions f come with the standard error\n"
          "sqrt(f (1 - f) / samples).  Labels A, B, ... follow the rule of attr.h:\n"
          "impacts per period, then forcing periods (ascending), then impacts on the\n"
          "wall -1 (descending), then the smallest impact phase.  An orbit through a\n"
          "sticking phase is periodic too, marked sticking (multipliers 0, exponents\n"
          "-inf, null in JSON).\n"
          "\n"
          "Options:\n"
          "  --json            one JSON object instead of the text table\n"
          "  --samples N       initial conditions (400), 1 .. 1e7\n"
          "  --vmin V          lowest v0 (-3), -1e6 .. 1e6, below --vmax\n"
          "  --vmax V          highest v0 (3), -1e6 .. 1e6, above --vmin\n"
          "  --max-impacts N   impact budget per sample (20000), 100 .. 1e8\n"
          "  --s0 S            the section (-0.5), -1 <= s0 <= 0\n"
          "  --seed N          seed of the sampled initial conditions (1)\n"
          "  -h, --help        this text\n"
          "\n" CLI_COMMON_HELP
          "  (--sigma must be 0 here, and --v0/--tau0 do not apply: the map is\n"
          "  noiseless and the initial conditions are sampled.)\n"
          "\n"
          "Exit status: 0 ok; 2 bad input.\n"
          "\n"
          "Example (the paper's A and B):\n"
          "  rattle attractors --alpha 1.985 --samples 400 --json\n",
          f);
}

static void json_attractor(FILE *o, const struct attractor *a)
{
    fputs("{\"label\":", o);
    cli_json_string(o, a->label);
    if (a->kind == ATTR_PERIODIC) {
        const struct cycle *c = &a->cyc;
        fprintf(o, ",\"kind\":\"periodic\",\"period_impacts\":%d,\"period_forcing\":%d", c->q,
                c->m);
        fputs(",\"impacts\":[", o);
        for (int i = 0; i < c->q; i++) {
            fputs(i ? ",{\"tau\":" : "{\"tau\":", o);
            cli_json_double(o, c->pts[i].phase);
            fputs(",\"v\":", o);
            cli_json_double(o, c->pts[i].v);
            fprintf(o, ",\"wall\":%d}", c->pts[i].s > -0.5 ? 0 : -1);
        }
        fputs("],\"floquet\":[", o);
        for (int i = 0; i < 2; i++) {
            fputs(i ? ",{\"re\":" : "{\"re\":", o);
            cli_json_double(o, c->mu_re[i]);
            fputs(",\"im\":", o);
            cli_json_double(o, c->mu_im[i]);
            fputc('}', o);
        }
        fprintf(o, "],\"sticking\":%s", c->sticking ? "true" : "false");
    } else {
        fputs(",\"kind\":\"chaotic\",\"period_impacts\":null,\"period_forcing\":null"
              ",\"impacts\":[],\"floquet\":[],\"sticking\":false",
              o);
    }
    fputs(",\"lyapunov\":[", o);
    cli_json_double(o, a->lyap[0]);
    fputc(',', o);
    cli_json_double(o, a->lyap[1]);
    fputs("],\"basin_fraction\":", o);
    cli_json_double(o, a->fraction);
    fputs(",\"basin_fraction_err\":", o);
    cli_json_double(o, a->fraction_err);
    fputc('}', o);
}

static void print_json(const struct cli_common *c, const struct attr_set *s)
{
    FILE *o = stdout;
    fputc('{', o);
    cli_json_params(o, c);
    fprintf(o, ",\"samples\":%d,\"attractors\":[", s->samples);
    for (int i = 0; i < s->n; i++) {
        if (i)
            fputc(',', o);
        json_attractor(o, &s->a[i]);
    }
    fputs("],\"unresolved_fraction\":", o);
    cli_json_double(o, s->unresolved_fraction);
    fputs(",\"unresolved_fraction_err\":", o);
    cli_json_double(o, s->unresolved_err);
    fputs("}\n", o);
}

static void print_text(const struct cli_common *c, const struct attr_set *s)
{
    const struct attr_config *g = &s->cfg;
    printf("# attractors at alpha %.10g, beta %.10g, gamma %.10g, r %.10g\n", c->p.alpha,
           c->p.beta, c->p.gamma, c->p.r);
    printf("# %d samples on s0 = %.10g, v0 in [%.10g, %.10g], tau0 in [0, 2pi), seed %llu, "
           "budget %d impacts\n",
           s->samples, g->s0, g->vmin, g->vmax, (unsigned long long)g->seed, g->max_impacts);
    printf("%-8s %-9s %3s %3s  %-19s %-13s %-13s %s\n", "label", "kind", "q", "m",
           "basin fraction", "lambda1", "lambda2", "floquet multipliers");
    for (int i = 0; i < s->n; i++) {
        const struct attractor *a = &s->a[i];
        char basin[40];
        snprintf(basin, sizeof basin, "%.4f +- %.4f", a->fraction, a->fraction_err);
        if (a->kind == ATTR_PERIODIC) {
            const struct cycle *cy = &a->cyc;
            printf("%-8s %-9s %3d %3d  %-19s %-13.6g %-13.6g %.6g%+.6gi, %.6g%+.6gi\n", a->label,
                   "periodic", cy->q, cy->m, basin, a->lyap[0], a->lyap[1], cy->mu_re[0],
                   cy->mu_im[0], cy->mu_re[1], cy->mu_im[1]);
            printf("    impacts (tau mod 2pi, v, wall):");
            for (int k = 0; k < cy->q; k++)
                printf("%s (%.6f, %.6f, %d)", k ? "," : "", cy->pts[k].phase, cy->pts[k].v,
                       cy->pts[k].s > -0.5 ? 0 : -1);
            printf("\n");
            if (cy->sticking)
                printf("    sticking: %d contact phase%s per period (multipliers 0: the contact "
                       "forgets the arrival; exponents -inf)\n",
                       cy->sticking, cy->sticking == 1 ? "" : "s");
        } else {
            printf("%-8s %-9s %3s %3s  %-19s %-13.6g %-13.6g %s\n", a->label, "chaotic", "-",
                   "-", basin, a->lyap[0], a->lyap[1], "-");
        }
    }
    if (s->n == 0)
        printf("(no attractor found)\n");
    printf("unresolved: %.4f +- %.4f (%d samples without a verdict, %d failed)\n",
           s->unresolved_fraction, s->unresolved_err, s->unresolved, s->failed);
}

int cli_attractors_main(int argc, char **argv)
{
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"json", no_argument, 0, OPT_JSON},
        {"samples", required_argument, 0, OPT_SAMPLES},
        {"vmin", required_argument, 0, OPT_VMIN},
        {"vmax", required_argument, 0, OPT_VMAX},
        {"max-impacts", required_argument, 0, OPT_MAX_IMPACTS},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct cli_common c;
    cli_common_defaults(&c);
    struct attr_config cfg = attr_default_config();
    int json = 0;
    long long n;
    int opt;
    while ((opt = getopt_long(argc, argv, ":h", longopts, 0)) != -1) {
        if (opt == CLI_OPT_V0 || opt == CLI_OPT_TAU0)
            return cli_bad(cmd,
                           "--%s '%s': does not apply (initial conditions are sampled on "
                           "s = s0 with --vmin/--vmax and --samples)",
                           opt == CLI_OPT_V0 ? "v0" : "tau0", optarg ? optarg : "");
        int rc = cli_common_option(cmd, &c, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1) {
            if (opt == CLI_OPT_SIGMA && c.sigma != 0)
                return cli_bad(cmd, "--sigma '%s': attractors are those of the noiseless map "
                                    "(allowed: 0)",
                               optarg);
            continue;
        }
        switch (opt) {
        case 'h':
            usage(stdout);
            return 0;
        case OPT_JSON:
            json = 1;
            break;
        case OPT_SAMPLES:
            if (cli_parse_count(cmd, "samples", optarg, 1, ATTRS_MAX_SAMPLES, &n))
                return 2;
            cfg.samples = (int)n;
            break;
        case OPT_VMIN:
            if (cli_parse_double(cmd, "vmin", optarg, -ATTRS_MAX_V, ATTRS_MAX_V, 0, 0,
                                 "-1e6 <= vmin <= 1e6", &cfg.vmin))
                return 2;
            break;
        case OPT_VMAX:
            if (cli_parse_double(cmd, "vmax", optarg, -ATTRS_MAX_V, ATTRS_MAX_V, 0, 0,
                                 "-1e6 <= vmax <= 1e6", &cfg.vmax))
                return 2;
            break;
        case OPT_MAX_IMPACTS:
            if (cli_parse_count(cmd, "max-impacts", optarg, ATTRS_MIN_IMPACTS, ATTRS_MAX_IMPACTS,
                                &n))
                return 2;
            cfg.max_impacts = (int)n;
            break;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);
    if (!(cfg.vmin < cfg.vmax))
        return cli_bad(cmd, "--vmin %.17g, --vmax %.17g: empty range (allowed: vmin < vmax)",
                       cfg.vmin, cfg.vmax);
    cfg.s0 = c.s0;
    cfg.seed = c.seed;

    const char *why = 0;
    if (model_params_check(&c.p, &why) != 0)
        return cli_bad(cmd, "bad parameters: %s", why ? why : "see rattle attractors --help");
    static struct attr_set set; /* ~ATTR_MAX cycles of CYCLE_MAX_Q points: keep off the stack */
    if (attr_find(&c.p, &cfg, &set) != 0)
        return cli_bad(cmd, "parameters or sampling refused by attr_find");
    if (json)
        print_json(&c, &set);
    else
        print_text(&c, &set);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rattle %s: write error on stdout\n", cmd);
        return 1;
    }
    return 0;
}
