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
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "orbit.h"

#define ORBIT_MAX_COUNT 1e9 /* impacts, transient: at most 1e9 */

struct orbit_args {
    struct cli_common c;
    long long impacts, transient;
    const char *replay;
};

#define A(f) offsetof(struct orbit_args, f)
static const struct cli_opt opts[] = {
    {"impacts", CLI_COUNT, A(impacts), "N", "1000", "rows to print", .lo = 1, .hi = ORBIT_MAX_COUNT},
    {"transient", CLI_COUNT, A(transient), "N", "0", "impacts computed but not printed first",
     .lo = 0, .hi = ORBIT_MAX_COUNT},
    {"replay", CLI_STRING, A(replay), "FILE", 0,
     "replay a CSV of this format (e.g. a rattle safe witness), then --impacts noiseless",
     .allowed = "a readable orbit CSV"},
    {0},
};
#undef A

const struct cli_command cli_cmd_orbit = {
    .name = "orbit",
    .summary = "one trajectory, CSV per impact",
    .synopsis = "[options]",
    .description =
        "One trajectory of the impact map (noise alpha -> alpha (1 + sigma p_n) per\n"
        "flight), CSV to stdout, one row per impact, with the header\n"
        "  n,tau,tau_mod,v,wall,alpha_eff,stuck\n"
        "n: impact number (1 = first impact after the initial condition); tau: absolute\n"
        "time; tau_mod: tau mod 2pi in [0, 2pi); v: velocity just before the impact;\n"
        "wall: 0 or -1; alpha_eff: alpha of the flight ending there; stuck: 1 if that\n"
        "flight began with a sticking phase.  Reals are printed with %.17g (exact).\n"
        "\n"
        "With --replay FILE (a CSV of this format, e.g. a `rattle safe` witness): row 0\n"
        "is the start (a pre-impact state), row k flies with its alpha_eff; every row\n"
        "is recomputed and must match the file (exit 1 at the first that does not),\n"
        "then --impacts more impacts follow without noise at --alpha.\n",
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct orbit_args, c),
    .size = sizeof(struct orbit_args),
    .exit_status = "0 ok; 1 the orbit ended early (stuck forever, or the finder's work\n"
                   "bound was hit): the rows computed are kept; 2 bad input; 128+N signal N.",
    .examples = "  rattle orbit --alpha 1.985 --sigma 0.02 --seed 7 --transient 1000 --impacts 500\n"
                "  rattle orbit --replay witness-A-B.csv --impacts 6000\n",
    .main = cli_orbit_main,
};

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
        return cli_bad(cmd, "--replay '%s': cannot open it (allowed: a readable orbit CSV)", path);
    char line[512];
    if (!fgets(line, sizeof line, f) || strcmp(line, "n,tau,tau_mod,v,wall,alpha_eff,stuck\n")) {
        fclose(f);
        return cli_bad(cmd, "--replay '%s': not a rattle orbit CSV (allowed: the header "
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
    return cli_finish(cmd, bad);
}

int cli_orbit_main(int argc, char **argv)
{
    const char *cmd = "orbit";
    struct orbit_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_orbit, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct cli_common c = a.c;
    long long impacts = a.impacts, transient = a.transient;

    struct orbit o;
    const char *why = 0;
    if (model_params_check(&c.p, &why) != 0)
        return cli_bad(cmd, "bad parameters: %s", why ? why : "see rattle orbit --help");
    if (a.replay)
        return replay(cmd, a.replay, &c.p, impacts);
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
    if (cli_finish(cmd, 0) != 0)
        return 1;
    if (st != MAP_OK && st != MAP_STUCK) {
        report_end(cmd, st, (unsigned long long)o.n);
        return 1;
    }
    return 0;
}
