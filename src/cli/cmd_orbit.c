/* cmd_orbit.c: `rattle orbit`, one trajectory of the (noisy) impact map as
 * CSV, one row per impact:
 *
 *     n,tau,tau_mod,v,wall,alpha_eff,stuck
 *
 * n is the impact number (the first impact after the initial condition is
 * n = 1), tau the absolute impact time (2 pi periods + phase), tau_mod the
 * phase in [0, 2 pi), v the velocity just BEFORE the impact (v > 0 at the
 * wall 0, v < 0 at the wall -1), alpha_eff the noisy amplitude of the flight
 * that ended there and stuck 1 if that flight began with a sticking phase.
 * Reals are printed with %.17g, so a row reads back as the very doubles
 * the core computed (bit-for-bit reproducible).
 *
 * Everything is validated before the header is printed, so bad input
 * leaves stdout empty (exit 2).  An orbit that ends early (stuck on a wall
 * forever, or the finder's work bound hit) keeps the rows computed so far
 * and exits 1 with a one-line message on stderr.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "orbit.h"

#define ORBIT_MAX_COUNT 1000000000LL /* impacts, transient: at most 1e9 */

enum { OPT_IMPACTS = CLI_OPT_FIRST_FREE, OPT_TRANSIENT, OPT_REPLAY };

static void usage(FILE *f)
{
    fputs("usage: rattle orbit [options]\n"
          "\n"
          "One trajectory of the impact map (noise alpha -> alpha (1 + sigma p_n) per\n"
          "flight), CSV to stdout, one row per impact, with the header\n"
          "  n,tau,tau_mod,v,wall,alpha_eff,stuck\n"
          "n: impact number (1 = first impact after the initial condition); tau: absolute\n"
          "time; tau_mod: tau mod 2pi in [0, 2pi); v: velocity just before the impact;\n"
          "wall: 0 or -1; alpha_eff: alpha of the flight ending there; stuck: 1 if that\n"
          "flight began with a sticking phase.  Reals are printed with %.17g (exact).\n"
          "\n"
          "Options:\n"
          "  --impacts N    rows to print (1000), 1 .. 1e9\n"
          "  --transient N  impacts computed but not printed first (0), 0 .. 1e9\n"
          "  --replay FILE  replay a CSV of this format (e.g. a `rattle safe` witness):\n"
          "                 row 0 is the start (a pre-impact state), row k flies with its\n"
          "                 alpha_eff; every row is recomputed and must match the file\n"
          "                 (exit 1 at the first that does not), then --impacts more\n"
          "                 impacts follow without noise at --alpha\n"
          "  -h, --help     this text\n"
          "\n" CLI_COMMON_HELP
          "\n"
          "Exit status: 0 ok; 1 the orbit ended early (stuck forever, or the finder's\n"
          "work bound was hit): the rows computed are kept; 2 bad input.\n"
          "\n"
          "Example:\n"
          "  rattle orbit --alpha 1.985 --sigma 0.02 --seed 7 --transient 1000 --impacts 500\n",
          f);
}

/* One line on stderr saying why the orbit ended. */
static void report_end(const char *cmd, enum map_status st, unsigned long long n)
{
    const char *why = st == MAP_STUCK_FOREVER
                          ? "the tooth sticks to a wall forever (gamma > alpha sqrt(1 + beta^2))"
                      : st == MAP_STALLED ? "the impact finder hit its work bound (stalled flight)"
                                          : "the map reported bad input";
    fprintf(stderr, "rattle %s: the orbit ended after impact %llu: %s\n", cmd, n, why);
}


/* --replay: the rows of FILE recomputed from its row 0 with each row's
 * alpha_eff (printed, and compared bit for bit with the file), then
 * `impacts` noiseless impacts at alpha.  Returns the exit status. */
static int replay(const char *cmd, const char *path, const struct model_params *p,
                  long long impacts)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return cli_bad(cmd, "--replay '%s': cannot open it", path);
    char line[512];
    if (!fgets(line, sizeof line, f) || strcmp(line, "n,tau,tau_mod,v,wall,alpha_eff,stuck\n")) {
        fclose(f);
        return cli_bad(cmd, "--replay '%s': not a rattle orbit CSV (header "
                       "n,tau,tau_mod,v,wall,alpha_eff,stuck)", path);
    }
    struct map_state x = {0};
    long long row = 0, n;
    double tau, ph, v, a;
    int wall, stuck, bad = 0;
    printf("n,tau,tau_mod,v,wall,alpha_eff,stuck\n");
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "%lld,%lf,%lf,%lf,%d,%lf,%d", &n, &tau, &ph, &v, &wall, &a, &stuck) != 7 ||
            n != row || !isfinite(ph) || !isfinite(v) || !isfinite(a) || (wall != 0 && wall != -1)) {
            fprintf(stderr, "rattle %s: --replay '%s': bad row %lld\n", cmd, path, row);
            bad = 1;
            break;
        }
        if (row == 0) {
            x.phase = ph;
            x.periods = llround((tau - ph) / MODEL_TWO_PI);
            x.s = wall;
            x.v = v;
            printf("0,%.17g,%.17g,%.17g,%d,%.17g,0\n", map_tau(&x), x.phase, x.v, wall, a);
        } else {
            struct map_state y;
            struct map_step_info info;
            enum map_status st = map_step(p, a, &x, &y, &info);
            if (st != MAP_OK && st != MAP_STUCK) {
                report_end(cmd, st, (unsigned long long)row - 1);
                bad = 1;
                break;
            }
            printf("%lld,%.17g,%.17g,%.17g,%d,%.17g,%d\n", row, map_tau(&y), y.phase, y.v,
                   map_wall_of(y.v), a, st == MAP_STUCK);
            if (y.phase != ph || y.v != v || map_wall_of(y.v) != wall) {
                fprintf(stderr, "rattle %s: --replay '%s': row %lld does not reproduce (file "
                        "tau_mod %.17g v %.17g, replay %.17g %.17g)\n", cmd, path, row, ph, v,
                        y.phase, y.v);
                bad = 1;
                break;
            }
            x = y;
        }
        row++;
    }
    fclose(f);
    if (!bad && row == 0) {
        fprintf(stderr, "rattle %s: --replay '%s': no rows\n", cmd, path);
        bad = 1;
    }
    for (long long k = 0; !bad && k < impacts; k++) {
        struct map_state y;
        struct map_step_info info;
        enum map_status st = map_step(p, p->alpha, &x, &y, &info);
        if (st != MAP_OK && st != MAP_STUCK) {
            report_end(cmd, st, (unsigned long long)(row + k - 1));
            bad = 1;
            break;
        }
        printf("%lld,%.17g,%.17g,%.17g,%d,%.17g,%d\n", row + k, map_tau(&y), y.phase, y.v,
               map_wall_of(y.v), p->alpha, st == MAP_STUCK);
        x = y;
    }
    if (fflush(stdout) != 0 || ferror(stdout))
        bad = 1;
    return bad;
}

int cli_orbit_main(int argc, char **argv)
{
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"impacts", required_argument, 0, OPT_IMPACTS},
        {"transient", required_argument, 0, OPT_TRANSIENT},
        {"replay", required_argument, 0, OPT_REPLAY},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct cli_common c;
    cli_common_defaults(&c);
    long long impacts = 1000, transient = 0;
    const char *replay_file = 0;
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
            if (cli_parse_count(cmd, "impacts", optarg, 1, ORBIT_MAX_COUNT, &impacts))
                return 2;
            break;
        case OPT_TRANSIENT:
            if (cli_parse_count(cmd, "transient", optarg, 0, ORBIT_MAX_COUNT, &transient))
                return 2;
            break;
        case OPT_REPLAY:
            replay_file = optarg;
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
        return cli_bad(cmd, "bad parameters: %s", why ? why : "see rattle orbit --help");
    if (replay_file)
        return replay(cmd, replay_file, &c.p, impacts);
    if (orbit_init(&o, &c.p, c.sigma, c.seed, 0, c.s0, c.v0, c.tau0, 0) != 0)
        return cli_bad(cmd, "bad initial condition (s0 %g, v0 %g, tau0 %g)", c.s0, c.v0, c.tau0);

    enum map_status st = MAP_OK;
    for (long long k = 0; k < transient; k++) {
        st = orbit_advance(&o, 0);
        if (st != MAP_OK && st != MAP_STUCK)
            break;
    }
    printf("n,tau,tau_mod,v,wall,alpha_eff,stuck\n");
    if (st == MAP_OK || st == MAP_STUCK) {
        struct orbit_impact im;
        for (long long k = 0; k < impacts; k++) {
            st = orbit_advance(&o, &im);
            if (st != MAP_OK && st != MAP_STUCK)
                break;
            printf("%llu,%.17g,%.17g,%.17g,%d,%.17g,%d\n", (unsigned long long)im.n, im.tau,
                   im.tau_mod, im.v, im.wall, im.alpha_eff, im.stuck);
        }
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rattle %s: write error on stdout\n", cmd);
        return 1;
    }
    if (st != MAP_OK && st != MAP_STUCK) {
        report_end(cmd, st, (unsigned long long)o.n);
        return 1;
    }
    return 0;
}
