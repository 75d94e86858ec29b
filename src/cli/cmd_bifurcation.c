/* cmd_bifurcation.c: `rattle bifurcation`, the bifurcation diagram tau_n
 * mod 2pi against alpha (the paper's Fig. 2) as CSV:
 *
 *     alpha,tau_mod,v,wall            one row per recorded impact
 *     alpha,period_impacts,period_forcing   with --summary, one row per column
 *
 * Columns are printed in increasing alpha whatever order they were computed
 * in, and the output does not depend on --threads (bifurcation.h).  Reals
 * are printed in the shortest form that reads back as the same double
 * (%.15g, %.16g or %.17g), so alpha 1.985 prints as 1.985 and every value is
 * exact.  Everything is validated before any work
 * starts, so bad input leaves stdout empty (exit 2).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bifurcation.h"
#include "cli.h"
#include "jobs.h"
#include "map.h"

enum {
    OPT_ALPHA_MIN = CLI_OPT_FIRST_FREE, OPT_ALPHA_MAX, OPT_COLUMNS, OPT_TRANSIENT,
    OPT_POINTS, OPT_THREADS, OPT_QUIET, OPT_SUMMARY, OPT_FOLLOW, OPT_FOLLOW_DOWN,
    OPT_CYCLE_TOL
};

static void usage(FILE *f)
{
    fputs("usage: rattle bifurcation [options]\n"
          "\n"
          "The bifurcation diagram of the impact map: tau_n mod 2pi against alpha\n"
          "(the paper's Fig. 2).  For each of --columns values of alpha, evenly spaced\n"
          "from --alpha-min to --alpha-max (both included), one orbit starts from the\n"
          "initial condition (s0, v0, tau0), discards --transient impacts and records\n"
          "--points impacts.  CSV to stdout, one row per recorded impact:\n"
          "  alpha,tau_mod,v,wall\n"
          "tau_mod: impact phase in [0, 2pi); v: velocity just before the impact;\n"
          "wall: 0 or -1.  With --summary, one row per column instead:\n"
          "  alpha,period_impacts,period_forcing\n"
          "the impacts and the forcing periods of the cycle the recorded points repeat\n"
          "(to within --cycle-tol), or 0,0 when they do not (chaos, noise, a long\n"
          "transient).  Rows are in increasing alpha; the output is the same for any\n"
          "--threads.  Noise (--sigma) is allowed: each column draws its own noise\n"
          "stream of the seed.  Numbers are printed exactly (shortest round trip).\n"
          "\n"
          "Options:\n"
          "  --alpha-min A   first alpha (1.5), >= 0\n"
          "  --alpha-max A   last alpha (2.5), >= --alpha-min\n"
          "  --columns N     alpha values (400), 1 .. 100000\n"
          "  --transient N   impacts discarded per column (2000), 0 .. 1e9\n"
          "  --points N      impacts recorded per column (300), 1 .. 1000000\n"
          "                  (columns x points at most 2e7)\n"
          "  --follow        follow the attractor: each column starts from the last\n"
          "                  state of the previous one, alpha increasing (sequential)\n"
          "  --follow-down   the same with alpha decreasing\n"
          "  --cycle-tol X   tolerance of the period detection (1e-6), > 0\n"
          "  --summary       one row per column: the period, not the points\n"
          "  --threads N     worker threads (one per core), 1 .. 256\n"
          "  --quiet         no progress on stderr\n"
          "  -h, --help      this text\n"
          "\n" CLI_COMMON_HELP
          "  (--alpha is not used here: the range is --alpha-min .. --alpha-max.)\n"
          "\n"
          "Exit status: 0 ok (columns whose orbit ended early, stuck on a wall or at\n"
          "the finder's work bound, keep the points computed and are named on\n"
          "stderr); 2 bad input.\n"
          "\n"
          "Examples:\n"
          "  rattle bifurcation > fig2.csv\n"
          "  rattle bifurcation --alpha-min 1.94 --alpha-max 2.0 --columns 600 --summary\n"
          "  rattle bifurcation --follow-down --alpha-min 1.95 --alpha-max 1.985\n",
          f);
}

/* The shortest of %.15g, %.16g, %.17g that reads back as x. */
static const char *num(char *buf, size_t n, double x)
{
    for (int prec = 15; prec < 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, 0) == x)
            return buf;
    }
    snprintf(buf, n, "%.17g", x);
    return buf;
}

int cli_bifurcation_main(int argc, char **argv)
{
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"alpha-min", required_argument, 0, OPT_ALPHA_MIN},
        {"alpha-max", required_argument, 0, OPT_ALPHA_MAX},
        {"columns", required_argument, 0, OPT_COLUMNS},
        {"transient", required_argument, 0, OPT_TRANSIENT},
        {"points", required_argument, 0, OPT_POINTS},
        {"threads", required_argument, 0, OPT_THREADS},
        {"quiet", no_argument, 0, OPT_QUIET},
        {"summary", no_argument, 0, OPT_SUMMARY},
        {"follow", no_argument, 0, OPT_FOLLOW},
        {"follow-down", no_argument, 0, OPT_FOLLOW_DOWN},
        {"cycle-tol", required_argument, 0, OPT_CYCLE_TOL},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct cli_common com;
    cli_common_defaults(&com);
    struct bif_config bc;
    bif_default_config(&bc);
    int quiet = 0, summary = 0, alpha_given = 0;
    long long threads = jobs_default_threads(), x;
    int opt;
    while ((opt = getopt_long(argc, argv, ":h", longopts, 0)) != -1) {
        int rc = cli_common_option(cmd, &com, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1) {
            if (opt == CLI_OPT_ALPHA)
                alpha_given = 1;
            continue;
        }
        switch (opt) {
        case 'h':
            usage(stdout);
            return 0;
        case OPT_ALPHA_MIN:
            if (cli_parse_double(cmd, "alpha-min", optarg, 0, 1e6, 0, 0, "0 <= alpha <= 1e6",
                                 &bc.alpha_lo))
                return 2;
            break;
        case OPT_ALPHA_MAX:
            if (cli_parse_double(cmd, "alpha-max", optarg, 0, 1e6, 0, 0, "0 <= alpha <= 1e6",
                                 &bc.alpha_hi))
                return 2;
            break;
        case OPT_COLUMNS:
            if (cli_parse_count(cmd, "columns", optarg, 1, BIF_MAX_COLUMNS, &x))
                return 2;
            bc.columns = (int)x;
            break;
        case OPT_TRANSIENT:
            if (cli_parse_count(cmd, "transient", optarg, 0, BIF_MAX_TRANSIENT, &x))
                return 2;
            bc.transient = (int)x;
            break;
        case OPT_POINTS:
            if (cli_parse_count(cmd, "points", optarg, 1, BIF_MAX_POINTS, &x))
                return 2;
            bc.points = (int)x;
            break;
        case OPT_THREADS:
            if (cli_parse_count(cmd, "threads", optarg, 1, 256, &threads))
                return 2;
            break;
        case OPT_CYCLE_TOL:
            if (cli_parse_double(cmd, "cycle-tol", optarg, 0, 1, 1, 0, "0 < tol <= 1",
                                 &bc.cycle_tol))
                return 2;
            break;
        case OPT_QUIET:
            quiet = 1;
            break;
        case OPT_SUMMARY:
            summary = 1;
            break;
        case OPT_FOLLOW:
            bc.mode = BIF_FOLLOW_UP;
            break;
        case OPT_FOLLOW_DOWN:
            bc.mode = BIF_FOLLOW_DOWN;
            break;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);
    if (alpha_given)
        return cli_bad(cmd, "--alpha is not used by bifurcation: give the range with "
                            "--alpha-min and --alpha-max");
    if (bc.alpha_hi < bc.alpha_lo)
        return cli_bad(cmd, "--alpha-max %.15g is below --alpha-min %.15g (allowed: "
                            "alpha-min <= alpha-max)", bc.alpha_hi, bc.alpha_lo);
    if ((double)bc.columns * (double)bc.points > BIF_MAX_TOTAL)
        return cli_bad(cmd, "--columns %d x --points %d is too much (allowed: at most 2e7 "
                            "points in all)", bc.columns, bc.points);
    bc.p = com.p;
    bc.sigma = com.sigma;
    bc.seed = com.seed;
    bc.s0 = com.s0;
    bc.v0 = com.v0;
    bc.tau0 = com.tau0;
    const char *why = 0;
    struct bif *b = bif_create(&bc, &why);
    if (!b)
        return cli_bad(cmd, "%s", why ? why : "bad configuration");

    struct jobs_cli_progress prog;
    jobs_cli_progress_init(&prog, "bifurcation", quiet);
    struct job_sink sink = {jobs_cli_progress_report, &prog};
    int rc = bif_run(b, (int)threads, &sink, 0);
    jobs_cli_progress_done(&prog);
    if (rc != 0) {
        bif_free(b);
        fprintf(stderr, "rattle %s: the job did not complete\n", cmd);
        return 1;
    }

    int ended = 0;
    double first_ended = 0;
    if (summary)
        fputs("alpha,period_impacts,period_forcing\n", stdout);
    else
        fputs("alpha,tau_mod,v,wall\n", stdout);
    for (int i = 0; i < bif_ncolumns(b); i++) {
        const struct bif_column *col = bif_column(b, i);
        if (col->status != MAP_OK && ended++ == 0)
            first_ended = col->alpha;
        char a[32], tb[32], vb[32];
        num(a, sizeof a, col->alpha);
        if (summary) {
            printf("%s,%d,%d\n", a, col->q, col->m);
            continue;
        }
        const double *t = bif_tau_mod(b, i), *v = bif_v(b, i);
        const int8_t *w = bif_wall(b, i);
        for (int k = 0; k < col->npoints; k++)
            printf("%s,%s,%s,%d\n", a, num(tb, sizeof tb, t[k]), num(vb, sizeof vb, v[k]),
                   (int)w[k]);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        bif_free(b);
        fprintf(stderr, "rattle %s: error writing the output\n", cmd);
        return 1;
    }
    if (ended)
        fprintf(stderr,
                "rattle %s: %d column(s) ended early (stuck on a wall forever or the "
                "finder's work bound), the first at alpha %.15g; their points so far are kept\n",
                cmd, ended, first_ended);
    bif_free(b);
    return 0;
}
