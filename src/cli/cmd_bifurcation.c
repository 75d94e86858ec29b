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
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bifurcation.h"
#include "cli.h"
#include "cli_progress.h"
#include "jobs.h"
#include "map.h"

struct bifurcation_args {
    struct cli_common c;
    double alpha_lo, alpha_hi, cycle_tol;
    long long columns, transient, points, threads;
    int follow, follow_down, summary, quiet;
};

#define A(f) offsetof(struct bifurcation_args, f)
static const struct cli_opt opts[] = {
    {"alpha-min", CLI_REAL, A(alpha_lo), "A", "1.5", "first alpha", .lo = 0, .hi = 1e6,
     .allowed = "0 <= alpha <= 1e6"},
    {"alpha-max", CLI_REAL, A(alpha_hi), "A", "2.5", "last alpha, >= --alpha-min", .lo = 0,
     .hi = 1e6, .allowed = "0 <= alpha <= 1e6"},
    {"columns", CLI_COUNT, A(columns), "N", "400", "alpha values", .lo = 1, .hi = BIF_MAX_COLUMNS},
    {"transient", CLI_COUNT, A(transient), "N", "2000", "impacts discarded per column", .lo = 0,
     .hi = BIF_MAX_TRANSIENT},
    {"points", CLI_COUNT, A(points), "N", "300",
     "impacts recorded per column (columns x points at most 2e7)", .lo = 1, .hi = BIF_MAX_POINTS},
    {"follow", CLI_FLAG, A(follow), 0, 0,
     "follow the attractor: each column starts from the last state of the previous one, "
     "alpha increasing (sequential)", .flags = 0},
    {"follow-down", CLI_FLAG, A(follow_down), 0, 0, "the same with alpha decreasing", .flags = 0},
    {"cycle-tol", CLI_REAL, A(cycle_tol), "X", "1e-6", "tolerance of the period detection",
     .lo = 0, .hi = 1, .flags = CLI_LO_OPEN, .allowed = "0 < tol <= 1"},
    {"summary", CLI_FLAG, A(summary), 0, 0, "one row per column: the period, not the points", .flags = 0},
    CLI_OPT_THREADS(A(threads)),
    CLI_OPT_QUIET(A(quiet)),
    {"alpha", CLI_REFUSE, 0, "A", 0, 0,
     .allowed = "not used by bifurcation: give the range with --alpha-min and --alpha-max"},
    {0},
};
#undef A

const struct cli_command cli_cmd_bifurcation = {
    .name = "bifurcation",
    .summary = "bifurcation diagram: tau mod 2pi against alpha",
    .synopsis = "[options]",
    .description =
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
        "stream of the seed.  Numbers are printed exactly (shortest round trip).\n",
    .opts = opts,
    .common = CLI_COMMON_ALL & ~CLI_C_ALPHA,
    .common_off = offsetof(struct bifurcation_args, c),
    .size = sizeof(struct bifurcation_args),
    .notes = "(--alpha is not used here: the range is --alpha-min .. --alpha-max.)\n",
    .exit_status = "0 ok (columns whose orbit ended early, stuck on a wall or at the\n"
                   "finder's work bound, keep the points computed and are named on stderr);\n"
                   "2 bad input; 128+N signal N.",
    .examples = "  rattle bifurcation > fig2.csv\n"
                "  rattle bifurcation --alpha-min 1.94 --alpha-max 2.0 --columns 600 --summary\n"
                "  rattle bifurcation --follow-down --alpha-min 1.95 --alpha-max 1.985\n",
    .main = cli_bifurcation_main,
};

int cli_bifurcation_main(int argc, char **argv)
{
    const char *cmd = "bifurcation";
    struct bifurcation_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_bifurcation, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    if (a.follow && a.follow_down)
        return cli_bad(cmd, "--follow and --follow-down: choose one direction (allowed: "
                            "either, or neither)");
    struct cli_common com = a.c;
    struct bif_config bc;
    bif_default_config(&bc);
    bc.alpha_lo = a.alpha_lo;
    bc.alpha_hi = a.alpha_hi;
    bc.columns = (int)a.columns;
    bc.transient = (int)a.transient;
    bc.points = (int)a.points;
    bc.cycle_tol = a.cycle_tol;
    if (a.follow)
        bc.mode = BIF_FOLLOW_UP;
    if (a.follow_down)
        bc.mode = BIF_FOLLOW_DOWN;
    int quiet = a.quiet, summary = a.summary;
    long long threads = a.threads;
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

    struct cli_progress prog;
    cli_progress_init(&prog, "bifurcation", quiet);
    struct job_sink sink = {cli_progress_report, &prog};
    int rc = bif_run(b, (int)threads, &sink, 0);
    cli_progress_done(&prog);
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
        char al[32], tb[32], vb[32];
        cli_shortest(al, sizeof al, col->alpha);
        if (summary) {
            printf("%s,%d,%d\n", al, col->q, col->m);
            continue;
        }
        const double *t = bif_tau_mod(b, i), *v = bif_v(b, i);
        const int8_t *w = bif_wall(b, i);
        for (int k = 0; k < col->npoints; k++)
            printf("%s,%s,%s,%d\n", al, cli_shortest(tb, sizeof tb, t[k]), cli_shortest(vb, sizeof vb, v[k]),
                   (int)w[k]);
    }
    if (cli_finish(cmd, 0) != 0) {
        bif_free(b);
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
