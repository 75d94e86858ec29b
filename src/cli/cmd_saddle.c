/* cmd_saddle.c: `rattle saddle` (the chaotic saddle between the periodic
 * attractors: escape rate, natural measure, Lyapunov exponents,
 * Kantz-Grassberger dimension) and `rattle crisis` (the birth of an orbit
 * by a fold and the divergence of the chaotic transient lifetime there, two
 * estimates of the crisis parameter).  Methods in saddle.h and cont.h.
 * Option handling of both is in parse_options (one table, one switch).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "cli.h"
#include "cont.h"
#include "saddle.h"
#include "saddlejob.h"

#define MAX_OFFSETS 32
#define BOX_SIZES 5   /* box sizes of the information dimension, eps = 0.2 / 2^k */

enum {
    OPT_SAMPLES = CLI_OPT_FIRST_FREE, OPT_MAX_IMPACTS, OPT_FAR, OPT_CAPTURE, OPT_EDGE, OPT_T0,
    OPT_POINTS, OPT_THREADS, OPT_QUIET, OPT_JSON, OPT_VMIN, OPT_VMAX, OPT_FROM, OPT_TO,
    OPT_EPS_MIN, OPT_EPS_MAX, OPT_EPS_COUNT, OPT_LAM_RADIUS, OPT_LAM_RUNS, OPT_LAM_IMPACTS,
    OPT_LAM_MIN
};

struct sad_opts {
    struct cli_common c;
    int crisis;                  /* which command */
    long long samples, threads;
    struct saddle_config cfg;
    long long t0;
    const char *points;          /* saddle points CSV (saddle) */
    int quiet, json;
    double vmin, vmax;
    char from[2];                /* crisis: the orbit born at the fold */
    double to;                   /* crisis: continue down to here */
    double eps_min, eps_max;
    long long eps_count;
    double lam_radius;           /* crisis: laminar phases near the ghost */
    long long lam_runs, lam_impacts, lam_min;
};

static void usage_saddle(FILE *f)
{
    fputs("usage: rattle saddle [options]\n"
          "\n"
          "The chaotic saddle of the noiseless map at the model parameters: initial\n"
          "conditions on the section s = s0 (v0 uniform in [vmin, vmax], tau0 uniform in\n"
          "[0, 2pi), sample i from stream i of --seed) are iterated until captured by a\n"
          "periodic attractor (rattle attractors); the lifetime T of each is 1 + the last\n"
          "impact farther than --far from every attractor point.  Reports:\n"
          "  kappa     escape rate, P(T > t) ~ exp(-kappa t): censored maximum likelihood\n"
          "            on the lifetimes T >= --t0, with its standard error;\n"
          "  lambda1,2 the saddle's Lyapunov exponents per impact: QR exponents over the\n"
          "            windows [edge, T - edge) of the runs (sprinkler), with the identity\n"
          "            lambda1 + lambda2 = 2 ln r - beta <Delta>;\n"
          "  D1        Kantz-Grassberger: (1 - kappa/lambda1) + (lambda1 - kappa)/|lambda2|,\n"
          "            beside D1 by box counting of the window points (v, tau).\n"
          "\n"
          "Options:\n"
          "  --samples N       initial conditions (20000), 1 .. 1e7\n"
          "  --max-impacts N   budget per run (100000), 100 .. 1e8; runs past it are censored\n"
          "  --far R           transient radius (0.05), 1e-6 .. 1\n"
          "  --capture R       capture radius (1e-5), 1e-12 .. 0.1, below --far\n"
          "  --edge N          impacts cut at both ends of a saddle window (30), 1 .. 1e6\n"
          "  --t0 N            escape-rate cutoff (60), 0 .. 1e8\n"
          "  --vmin V --vmax V the v0 range (-3, 3)\n"
          "  --points FILE     write the window points (saddle measure) as CSV tau,v,wall\n"
          "  --threads N       worker threads (0 = one per core)\n"
          "  --quiet           no progress on stderr\n"
          "  --json            one JSON object instead of the text report\n"
          "  -h, --help        this text\n"
          "\n" CLI_COMMON_HELP
          "\n"
          "Exit status: 0 ok; 1 no periodic attractor, or no run escaped past --t0; 2 bad input.\n"
          "\n"
          "Example: rattle saddle --alpha 1.985 --samples 20000 --points saddle.csv\n",
          f);
}

static void usage_crisis(FILE *f)
{
    fputs("usage: rattle crisis [options]\n"
          "\n"
          "Locates the crisis at which the birth of a periodic orbit destroys a chaotic\n"
          "attractor, by three methods:\n"
          "  fold       the orbit --from (an attractor at the model parameters) is\n"
          "             continued down to --to (rattle continue); its first fold is\n"
          "             where it is born (bracket 1e-11);\n"
          "  lifetimes  at alpha_fold + eps for --eps-count offsets eps log-spaced in\n"
          "             [--eps-min, --eps-max], the mean chaotic transient lifetime <T>\n"
          "             of --samples initial conditions (as in rattle saddle, the\n"
          "             targets the continued orbit at that alpha) is fitted by\n"
          "             <T> = C (alpha - alpha_c)^(-g) with alpha_c free (chi^2 profile\n"
          "             error); 1/kappa is printed beside <T>;\n"
          "  laminar    at alpha_fold - eps, the mean length <L> of the laminar phases of\n"
          "             the chaotic attractor near the ghost of the orbit (type-I\n"
          "             intermittency) is fitted by <L> = C (alpha_c - alpha)^(-g).\n"
          "A fit whose chi^2 exceeds its degrees of freedom has its errors widened by\n"
          "sqrt(chi^2/dof).  The defaults take a few minutes on two cores.\n"
          "The crisis is located when the alpha_c agree within their errors.\n"
          "\n"
          "Options:\n"
          "  --from A|B..      the orbit (A)\n"
          "  --to X            continue down to this alpha (1.9)\n"
          "  --eps-min E       smallest offset (1e-8), 1e-9 .. 1\n"
          "  --eps-max E       largest offset (1e-4), 1e-9 .. 1, above --eps-min\n"
          "  --eps-count N     offsets (5), 3 .. 32\n"
          "  --samples N       initial conditions per offset (2000), 1 .. 1e7\n"
          "  --max-impacts N   budget per run (200000), 100 .. 1e8\n"
          "  --far R --capture R --edge N --t0 N --vmin V --vmax V  as in rattle saddle\n"
          "  --lam-radius R    laminar phases: within R of the orbit at the fold (0.02)\n"
          "  --lam-runs N      laminar phases: trajectories per offset (16), 1 .. 1e5\n"
          "  --lam-impacts N   laminar phases: impacts per trajectory (1e6), 1000 .. 1e9\n"
          "  --lam-min N       laminar phases: shortest counted (25 impacts), 1 .. 1e6\n"
          "  --threads N       worker threads (0 = one per core)\n"
          "  --quiet           no progress on stderr\n"
          "  --json            one JSON object instead of the text report\n"
          "  -h, --help        this text\n"
          "\n" CLI_COMMON_HELP
          "\n"
          "Exit status: 0 ok; 1 no fold found or a fit failed; 2 bad input.\n"
          "\n"
          "Example: rattle crisis --alpha 1.985 --from A --samples 2000\n",
          f);
}

/* Every option of both commands: 0 ok, 1 help printed, 2 bad input. */
static int parse_options(int argc, char **argv, int crisis, struct sad_opts *o)
{
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"samples", required_argument, 0, OPT_SAMPLES},
        {"max-impacts", required_argument, 0, OPT_MAX_IMPACTS},
        {"far", required_argument, 0, OPT_FAR},
        {"capture", required_argument, 0, OPT_CAPTURE},
        {"edge", required_argument, 0, OPT_EDGE},
        {"t0", required_argument, 0, OPT_T0},
        {"points", required_argument, 0, OPT_POINTS},
        {"threads", required_argument, 0, OPT_THREADS},
        {"quiet", no_argument, 0, OPT_QUIET},
        {"json", no_argument, 0, OPT_JSON},
        {"vmin", required_argument, 0, OPT_VMIN},
        {"vmax", required_argument, 0, OPT_VMAX},
        {"from", required_argument, 0, OPT_FROM},
        {"to", required_argument, 0, OPT_TO},
        {"eps-min", required_argument, 0, OPT_EPS_MIN},
        {"eps-max", required_argument, 0, OPT_EPS_MAX},
        {"eps-count", required_argument, 0, OPT_EPS_COUNT},
        {"lam-radius", required_argument, 0, OPT_LAM_RADIUS},
        {"lam-runs", required_argument, 0, OPT_LAM_RUNS},
        {"lam-impacts", required_argument, 0, OPT_LAM_IMPACTS},
        {"lam-min", required_argument, 0, OPT_LAM_MIN},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    memset(o, 0, sizeof *o);
    cli_common_defaults(&o->c);
    o->crisis = crisis;
    o->cfg = saddle_default_config();
    o->samples = crisis ? 2000 : 20000;
    o->cfg.max_impacts = crisis ? 200000 : 100000;
    o->t0 = 60;
    o->vmin = -3;
    o->vmax = 3;
    strcpy(o->from, "A");
    o->to = 1.9;
    o->eps_min = 1e-8;
    o->eps_max = 1e-4;
    o->eps_count = 5;
    o->lam_radius = 0.02;
    o->lam_runs = 16;
    o->lam_impacts = 1000000;
    o->lam_min = 25;
    long long n;
    int opt;
    while ((opt = getopt_long(argc, argv, ":h", longopts, 0)) != -1) {
        int rc = cli_common_option(cmd, &o->c, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1)
            continue;
        /* options of the other command are refused */
        int crisis_only = opt == OPT_FROM || opt == OPT_TO || opt == OPT_EPS_MIN ||
                          opt == OPT_EPS_MAX || opt == OPT_EPS_COUNT || opt == OPT_LAM_RADIUS ||
                          opt == OPT_LAM_RUNS || opt == OPT_LAM_IMPACTS || opt == OPT_LAM_MIN;
        if ((crisis_only && !crisis) || (opt == OPT_POINTS && crisis))
            return cli_bad(cmd, "unknown option '%s' (see rattle %s --help)", argv[optind - 1],
                           cmd);
        switch (opt) {
        case 'h':
            (crisis ? usage_crisis : usage_saddle)(stdout);
            return 1;
        case OPT_SAMPLES:
            if (cli_parse_count(cmd, "samples", optarg, 1, 10000000, &o->samples))
                return 2;
            break;
        case OPT_MAX_IMPACTS:
            if (cli_parse_count(cmd, "max-impacts", optarg, 100, 100000000, &n))
                return 2;
            o->cfg.max_impacts = (int)n;
            break;
        case OPT_FAR:
            if (cli_parse_double(cmd, "far", optarg, 1e-6, 1, 0, 0, "1e-6 <= R <= 1",
                                 &o->cfg.far_radius))
                return 2;
            break;
        case OPT_CAPTURE:
            if (cli_parse_double(cmd, "capture", optarg, 1e-12, 0.1, 0, 0, "1e-12 <= R <= 0.1",
                                 &o->cfg.capture_radius))
                return 2;
            break;
        case OPT_EDGE:
            if (cli_parse_count(cmd, "edge", optarg, 1, 1000000, &n))
                return 2;
            o->cfg.edge = (int)n;
            break;
        case OPT_T0:
            if (cli_parse_count(cmd, "t0", optarg, 0, 100000000, &o->t0))
                return 2;
            break;
        case OPT_POINTS:
            o->points = optarg;
            break;
        case OPT_THREADS:
            if (cli_parse_count(cmd, "threads", optarg, 0, 256, &o->threads))
                return 2;
            break;
        case OPT_QUIET:
            o->quiet = 1;
            break;
        case OPT_JSON:
            o->json = 1;
            break;
        case OPT_VMIN:
            if (cli_parse_double(cmd, "vmin", optarg, -1e6, 1e6, 0, 0, "-1e6 <= V <= 1e6", &o->vmin))
                return 2;
            break;
        case OPT_VMAX:
            if (cli_parse_double(cmd, "vmax", optarg, -1e6, 1e6, 0, 0, "-1e6 <= V <= 1e6", &o->vmax))
                return 2;
            break;
        case OPT_FROM:
            if (strlen(optarg) != 1 || optarg[0] < 'A' || optarg[0] >= 'A' + ATTR_MAX)
                return cli_bad(cmd, "--from '%s': not an attractor label (allowed: A .. P)", optarg);
            o->from[0] = optarg[0];
            o->from[1] = 0;
            break;
        case OPT_TO:
            if (cli_parse_double(cmd, "to", optarg, 0, 1e6, 0, 0, "0 <= X <= 1e6", &o->to))
                return 2;
            break;
        case OPT_EPS_MIN:
            if (cli_parse_double(cmd, "eps-min", optarg, 1e-9, 1, 0, 0, "1e-9 <= E <= 1", &o->eps_min))
                return 2;
            break;
        case OPT_EPS_MAX:
            if (cli_parse_double(cmd, "eps-max", optarg, 1e-9, 1, 0, 0, "1e-9 <= E <= 1", &o->eps_max))
                return 2;
            break;
        case OPT_EPS_COUNT:
            if (cli_parse_count(cmd, "eps-count", optarg, 3, MAX_OFFSETS, &o->eps_count))
                return 2;
            break;
        case OPT_LAM_RADIUS:
            if (cli_parse_double(cmd, "lam-radius", optarg, 1e-6, 1, 0, 0, "1e-6 <= R <= 1",
                                 &o->lam_radius))
                return 2;
            break;
        case OPT_LAM_RUNS:
            if (cli_parse_count(cmd, "lam-runs", optarg, 1, 100000, &o->lam_runs))
                return 2;
            break;
        case OPT_LAM_IMPACTS:
            if (cli_parse_count(cmd, "lam-impacts", optarg, 1000, 1000000000, &o->lam_impacts))
                return 2;
            break;
        case OPT_LAM_MIN:
            if (cli_parse_count(cmd, "lam-min", optarg, 1, 1000000, &o->lam_min))
                return 2;
            break;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);
    if (!(o->vmin < o->vmax))
        return cli_bad(cmd, "--vmin %.17g, --vmax %.17g: empty range (allowed: vmin < vmax)",
                       o->vmin, o->vmax);
    if (!(o->cfg.capture_radius < o->cfg.far_radius))
        return cli_bad(cmd, "--capture %.17g: not below --far %.17g (allowed: capture < far)",
                       o->cfg.capture_radius, o->cfg.far_radius);
    if (crisis && !(o->eps_min < o->eps_max))
        return cli_bad(cmd, "--eps-min %.17g: not below --eps-max %.17g (allowed: eps-min < eps-max)",
                       o->eps_min, o->eps_max);
    if (crisis && !(o->to < o->c.p.alpha))
        return cli_bad(cmd, "--to %.17g: not below --alpha %.17g (allowed: to < alpha)", o->to,
                       o->c.p.alpha);
    return 0;
}

/* Runs one job with a progress bar; 0 or -1. */
static int run_job(const struct sad_opts *o, struct saddle_job *j, const char *label)
{
    struct jobs_cli_progress prog;
    jobs_cli_progress_init(&prog, label, o->quiet);
    struct job_sink sink = {jobs_cli_progress_report, &prog};
    int rc = saddle_job_run(j, (int)o->threads, &sink, 0);
    jobs_cli_progress_done(&prog);
    return rc;
}

static void job_setup(const struct sad_opts *o, const struct model_params *p,
                      const struct saddle_target *tg, int ntg, int pts_per_run,
                      struct saddle_job *j)
{
    memset(j, 0, sizeof *j);
    j->p = *p;
    j->tg = tg;
    j->ntg = ntg;
    j->cfg = o->cfg;
    j->samples = (int)o->samples;
    j->seed = o->c.seed;
    j->s0 = o->c.s0;
    j->vmin = o->vmin;
    j->vmax = o->vmax;
    j->pts_per_run = pts_per_run;
}

static int saddle_main(const char *cmd, const struct sad_opts *o)
{
    static struct attr_set set;
    struct attr_config ac = attr_default_config();
    if (attr_find(&o->c.p, &ac, &set) != 0)
        return cli_bad(cmd, "parameters refused by attr_find");
    static struct saddle_target tg[ATTR_MAX];
    int ntg = 0;
    for (int i = 0; i < set.n; i++)
        if (set.a[i].kind == ATTR_PERIODIC) {
            tg[ntg].q = set.a[i].cyc.q;
            memcpy(tg[ntg].pts, set.a[i].cyc.pts, sizeof tg[ntg].pts);
            ntg++;
        }
    if (ntg == 0) {
        fprintf(stderr, "rattle %s: no periodic attractor at these parameters (a chaotic "
                        "attractor has no escape)\n", cmd);
        return 1;
    }
    const int per_run = 64;
    struct saddle_job j;
    job_setup(o, &o->c.p, tg, ntg, per_run, &j);
    j.cfg.point_stride = 4;
    if (run_job(o, &j, "saddle") != 0)
        return 1;
    struct saddle_escape esc;
    if (saddle_escape_fit(j.T, j.censored, j.samples, (int)o->t0, &esc) != 0) {
        fprintf(stderr, "rattle %s: no run escaped after t0 = %lld impacts\n", cmd, o->t0);
        saddle_job_free(&j);
        return 1;
    }
    double lam[2], mdelta;
    long long wimp;
    saddle_job_exponents(&j, lam, &wimp, &mdelta);
    double du = (double)NAN, ds = (double)NAN;
    double D1 = saddle_kg_dimension(lam[0], lam[1], esc.kappa, &du, &ds);
    /* gather the window points */
    long long np = 0;
    for (int i = 0; i < j.samples; i++)
        np += j.runs[i].npts;
    struct map_state *all = malloc(sizeof *all * (size_t)(np > 0 ? np : 1));
    if (!all) {
        saddle_job_free(&j);
        fprintf(stderr, "rattle %s: out of memory\n", cmd);
        return 1;
    }
    long long k = 0;
    for (int i = 0; i < j.samples; i++)
        for (int m = 0; m < j.runs[i].npts; m++)
            all[k++] = j.pts[(size_t)i * per_run + (size_t)m];
    double eps[BOX_SIZES], derr = (double)NAN;
    for (int b = 0; b < BOX_SIZES; b++)
        eps[b] = 0.2 / (double)(1 << b);
    double Dbox = np > 1 ? saddle_info_dimension(all, (int)np, eps, BOX_SIZES, &derr) : (double)NAN;
    if (o->points) {
        FILE *f = fopen(o->points, "w");
        if (!f) {
            fprintf(stderr, "rattle %s: cannot write %s\n", cmd, o->points);
            free(all);
            saddle_job_free(&j);
            return 1;
        }
        fprintf(f, "tau,v,wall\n");
        for (long long i = 0; i < np; i++)
            fprintf(f, "%.17g,%.17g,%d\n", all[i].phase, all[i].v, map_wall_of(all[i].v));
        if (fclose(f) != 0) {
            fprintf(stderr, "rattle %s: write error on %s\n", cmd, o->points);
            free(all);
            saddle_job_free(&j);
            return 1;
        }
    }
    double mean = 0;
    int cens = 0;
    for (int i = 0; i < j.samples; i++) {
        mean += j.T[i];
        cens += j.censored[i];
    }
    mean /= j.samples;
    double ident = 2 * log(o->c.p.r) - o->c.p.beta * mdelta;
    if (o->json) {
        printf("{");
        cli_json_params(stdout, &o->c);
        printf(",\"samples\":%d,\"attractors\":%d,\"mean_lifetime\":", j.samples, ntg);
        cli_json_double(stdout, mean);
        printf(",\"censored\":%d,\"failed\":%d,\"t0\":%lld,\"kappa\":", cens, j.failed, o->t0);
        cli_json_double(stdout, esc.kappa);
        printf(",\"kappa_err\":");
        cli_json_double(stdout, esc.kappa_err);
        printf(",\"escaped_after_t0\":%d,\"lambda\":[", esc.escaped);
        cli_json_double(stdout, lam[0]);
        printf(",");
        cli_json_double(stdout, lam[1]);
        printf("],\"window_impacts\":%lld,\"lambda_sum_identity\":", wimp);
        cli_json_double(stdout, ident);
        printf(",\"kg\":{\"d_u\":");
        cli_json_double(stdout, du);
        printf(",\"d_s\":");
        cli_json_double(stdout, ds);
        printf(",\"D1\":");
        cli_json_double(stdout, D1);
        printf("},\"box_D1\":");
        cli_json_double(stdout, Dbox);
        printf(",\"box_D1_err\":");
        cli_json_double(stdout, derr);
        printf(",\"points\":%lld}\n", np);
    } else {
        printf("# chaotic saddle at alpha %.10g, beta %.10g, gamma %.10g, r %.10g; %d periodic "
               "attractors as targets\n",
               o->c.p.alpha, o->c.p.beta, o->c.p.gamma, o->c.p.r, ntg);
        printf("# %d initial conditions on s0 = %g, v0 in [%g, %g]; far %g, capture %g, "
               "budget %d, edge %d\n",
               j.samples, o->c.s0, o->vmin, o->vmax, o->cfg.far_radius, o->cfg.capture_radius,
               o->cfg.max_impacts, o->cfg.edge);
        printf("mean lifetime      %.6g impacts (%d censored, %d failed)\n", mean, cens, j.failed);
        printf("escape rate kappa  %.6g +- %.2g per impact (T >= %lld: %d escaped, %d censored)\n",
               esc.kappa, esc.kappa_err, o->t0, esc.escaped, esc.censored);
        printf("1/kappa            %.6g impacts\n", 1 / esc.kappa);
        printf("lambda1, lambda2   %.6f, %.6f per impact (%lld window impacts)\n", lam[0], lam[1],
               wimp);
        printf("sum check          lambda1 + lambda2 = %.6f, 2 ln r - beta <Delta> = %.6f\n",
               lam[0] + lam[1], ident);
        printf("Kantz-Grassberger  d_u = 1 - kappa/lambda1 = %.4f, d_s = (lambda1 - kappa)/|lambda2| "
               "= %.4f, D1 = %.4f\n",
               du, ds, D1);
        printf("box counting       D1 = %.3f +- %.3f (%lld points, eps 0.2 .. %.4g)\n", Dbox, derr,
               np, eps[BOX_SIZES - 1]);
    }
    free(all);
    saddle_job_free(&j);
    return 0;
}

static int crisis_main(const char *cmd, const struct sad_opts *o)
{
    static struct attr_set set;
    struct attr_config ac = attr_default_config();
    if (attr_find(&o->c.p, &ac, &set) != 0)
        return cli_bad(cmd, "parameters refused by attr_find");
    int ai = attr_by_label(&set, o->from);
    if (ai < 0 || set.a[ai].kind != ATTR_PERIODIC) {
        fprintf(stderr, "rattle %s: no periodic attractor %s at alpha %.10g\n", cmd, o->from,
                o->c.p.alpha);
        return 1;
    }
    static struct cont_orbit start;
    if (cont_orbit_solve(&o->c.p, &set.a[ai].cyc.pts[0], set.a[ai].cyc.q, &start) != 0) {
        fprintf(stderr, "rattle %s: Newton failed on %s\n", cmd, o->from);
        return 1;
    }
    struct cont_config cc = cont_default_config(CONT_ALPHA, o->to);
    cc.switch_branches = 0;
    struct cont_result r;
    if (cont_run(&start, &cc, &r) != 0)
        return 1;
    int fe = -1;
    for (int i = 0; i < r.nev; i++)
        if (r.ev[i].segment == 0 && r.ev[i].type == CONT_EV_FOLD) {
            fe = i;
            break;
        }
    if (fe < 0) {
        fprintf(stderr, "rattle %s: %s has no fold between alpha %.10g and %.10g\n", cmd,
                o->from, o->c.p.alpha, o->to);
        cont_result_free(&r);
        return 1;
    }
    double af = r.ev[fe].param, afb = r.ev[fe].bracket;
    int ne = (int)o->eps_count;
    double al[MAX_OFFSETS], tau[MAX_OFFSETS], terr[MAX_OFFSETS], kap[MAX_OFFSETS],
        kerr[MAX_OFFSETS];
    int cens[MAX_OFFSETS];
    for (int e = 0; e < ne; e++) {
        double eps = o->eps_min * pow(o->eps_max / o->eps_min, (double)e / (ne - 1));
        al[e] = af + eps;
        struct cont_orbit orb;
        if (cont_orbit_at(&r, 0, al[e], 1, &orb) != 0) {
            fprintf(stderr, "rattle %s: no stable orbit %s at alpha %.12g\n", cmd, o->from, al[e]);
            cont_result_free(&r);
            return 1;
        }
        struct saddle_target tg;
        tg.q = orb.q;
        memcpy(tg.pts, orb.pts, sizeof tg.pts);
        struct model_params p = o->c.p;
        p.alpha = al[e];
        struct saddle_job j;
        job_setup(o, &p, &tg, 1, 0, &j);
        char label[48];
        snprintf(label, sizeof label, "crisis %d/%d", e + 1, ne);
        if (run_job(o, &j, label) != 0) {
            cont_result_free(&r);
            return 1;
        }
        double s = 0, s2 = 0;
        cens[e] = 0;
        for (int i = 0; i < j.samples; i++) {
            s += j.T[i];
            s2 += (double)j.T[i] * j.T[i];
            cens[e] += j.censored[i];
        }
        tau[e] = s / j.samples;
        terr[e] = sqrt(fmax(s2 / j.samples - tau[e] * tau[e], 0) / j.samples);
        if (!(terr[e] > 0))
            terr[e] = 1;
        struct saddle_escape esc;
        if (saddle_escape_fit(j.T, j.censored, j.samples, (int)o->t0, &esc) == 0) {
            kap[e] = esc.kappa;
            kerr[e] = esc.kappa_err;
        } else {
            kap[e] = kerr[e] = (double)NAN;
        }
        saddle_job_free(&j);
    }
    struct saddle_power pf;
    double lo = af - 10 * o->eps_max, hi = al[0] - 1e-3 * o->eps_min;
    int fit_ok = saddle_power_fit(al, tau, terr, ne, lo, hi, &pf) == 0;
    /* the same law through 1/kappa, a second estimate of the time scale */
    double ik[MAX_OFFSETS], ikerr[MAX_OFFSETS];
    int kok = 1;
    for (int e = 0; e < ne; e++) {
        ik[e] = 1 / kap[e];
        ikerr[e] = kerr[e] / (kap[e] * kap[e]);
        kok = kok && isfinite(ik[e]) && ikerr[e] > 0;
    }
    struct saddle_power pk;
    int kfit_ok = kok && saddle_power_fit(al, ik, ikerr, ne, lo, hi, &pk) == 0;
    /* laminar phases below the fold, near the ghost of the orbit there */
    double la[MAX_OFFSETS], lm[MAX_OFFSETS], lerr[MAX_OFFSETS];
    long long lph[MAX_OFFSETS];
    struct saddle_target ghost;
    ghost.q = r.ev[fe].orb.q;
    memcpy(ghost.pts, r.ev[fe].orb.pts, sizeof ghost.pts);
    struct saddle_laminar *lr = calloc((size_t)o->lam_runs, sizeof *lr);
    int lam_ok = lr != 0;
    for (int e = 0; e < ne && lam_ok; e++) {
        double eps = o->eps_min * pow(o->eps_max / o->eps_min, (double)e / (ne - 1));
        la[e] = af - eps;
        struct model_params p = o->c.p;
        p.alpha = la[e];
        struct jobs_cli_progress prog;
        char label[48];
        snprintf(label, sizeof label, "laminar %d/%d", e + 1, ne);
        jobs_cli_progress_init(&prog, label, o->quiet);
        struct job_sink sink = {jobs_cli_progress_report, &prog};
        int rc = saddle_job_laminar(&p, &ghost, o->lam_radius, (int)o->lam_min, (int)o->lam_runs,
                                    o->c.seed, o->c.s0, o->vmin, o->vmax, 1000, o->lam_impacts,
                                    (int)o->threads, &sink, 0, lr);
        jobs_cli_progress_done(&prog);
        if (rc != 0) {
            lam_ok = 0;
            break;
        }
        double S = 0, S2 = 0;
        long long P = 0;
        for (int i = 0; i < o->lam_runs; i++) {
            S += lr[i].sum;
            S2 += lr[i].sum2;
            P += lr[i].phases;
        }
        lph[e] = P;
        lm[e] = P ? S / (double)P : (double)NAN;
        lerr[e] = P > 1 ? sqrt(fmax(S2 / (double)P - lm[e] * lm[e], 0) / (double)P) : (double)NAN;
        if (!(P > 1))
            lam_ok = 0;
    }
    free(lr);
    struct saddle_power pl;
    int lfit_ok = lam_ok && saddle_power_fit(la, lm, lerr, ne, af - o->eps_min * (1 - 1e-3),
                                             af + 10 * o->eps_max, &pl) == 0;
    if (o->json) {
        printf("{");
        cli_json_params(stdout, &o->c);
        printf(",\"from\":\"%s\",\"fold\":{\"alpha\":", o->from);
        cli_json_double(stdout, af);
        printf(",\"bracket\":");
        cli_json_double(stdout, afb);
        printf(",\"multipliers\":[");
        cli_json_double(stdout, r.ev[fe].orb.mu_re[0]);
        printf(",");
        cli_json_double(stdout, r.ev[fe].orb.mu_re[1]);
        printf("]},\"lifetimes\":[");
        for (int e = 0; e < ne; e++) {
            printf("%s{\"alpha\":", e ? "," : "");
            cli_json_double(stdout, al[e]);
            printf(",\"mean\":");
            cli_json_double(stdout, tau[e]);
            printf(",\"mean_err\":");
            cli_json_double(stdout, terr[e]);
            printf(",\"kappa\":");
            cli_json_double(stdout, kap[e]);
            printf(",\"kappa_err\":");
            cli_json_double(stdout, kerr[e]);
            printf(",\"censored\":%d}", cens[e]);
        }
        printf("],\"fit\":");
        if (fit_ok) {
            printf("{\"alpha_c\":");
            cli_json_double(stdout, pf.ac);
            printf(",\"alpha_c_err\":");
            cli_json_double(stdout, pf.ac_err);
            printf(",\"exponent\":");
            cli_json_double(stdout, pf.g);
            printf(",\"exponent_err\":");
            cli_json_double(stdout, pf.g_err);
            printf(",\"chi2\":");
            cli_json_double(stdout, pf.chi2);
            printf(",\"dof\":%d}", pf.n - 3);
        } else {
            printf("null");
        }
        printf(",\"laminar\":[");
        for (int e = 0; e < ne && lam_ok; e++) {
            printf("%s{\"alpha\":", e ? "," : "");
            cli_json_double(stdout, la[e]);
            printf(",\"mean\":");
            cli_json_double(stdout, lm[e]);
            printf(",\"mean_err\":");
            cli_json_double(stdout, lerr[e]);
            printf(",\"phases\":%lld}", lph[e]);
        }
        printf("],\"laminar_fit\":");
        if (lfit_ok) {
            printf("{\"alpha_c\":");
            cli_json_double(stdout, pl.ac);
            printf(",\"alpha_c_err\":");
            cli_json_double(stdout, pl.ac_err);
            printf(",\"exponent\":");
            cli_json_double(stdout, pl.g);
            printf(",\"exponent_err\":");
            cli_json_double(stdout, pl.g_err);
            printf(",\"chi2\":");
            cli_json_double(stdout, pl.chi2);
            printf(",\"dof\":%d}", pl.n - 3);
        } else {
            printf("null");
        }
        printf(",\"fit_inverse_kappa\":");
        if (kfit_ok) {
            printf("{\"alpha_c\":");
            cli_json_double(stdout, pk.ac);
            printf(",\"alpha_c_err\":");
            cli_json_double(stdout, pk.ac_err);
            printf(",\"exponent\":");
            cli_json_double(stdout, pk.g);
            printf(",\"exponent_err\":");
            cli_json_double(stdout, pk.g_err);
            printf("}");
        } else {
            printf("null");
        }
        printf("}\n");
    } else {
        printf("# crisis: the birth of %s (continued from alpha %.10g), beta %.10g, gamma %.10g, "
               "r %.10g\n",
               o->from, o->c.p.alpha, o->c.p.beta, o->c.p.gamma, o->c.p.r);
        printf("fold of %s          alpha_c = %.12f +- %.1e (multipliers %.9f, %.9f)\n", o->from,
               af, afb, r.ev[fe].orb.mu_re[0], r.ev[fe].orb.mu_re[1]);
        printf("# %lld initial conditions per alpha on s0 = %g, v0 in [%g, %g]; far %g, capture %g, "
               "budget %d\n",
               o->samples, o->c.s0, o->vmin, o->vmax, o->cfg.far_radius, o->cfg.capture_radius,
               o->cfg.max_impacts);
        printf("%-18s %-14s %-22s %-22s %s\n", "alpha", "alpha-fold", "<T>", "1/kappa",
               "censored");
        for (int e = 0; e < ne; e++)
            printf("%-18.12f %-14.6g %10.2f +- %-8.2f %10.2f +- %-8.2f %d\n", al[e], al[e] - af,
                   tau[e], terr[e], ik[e], ikerr[e], cens[e]);
        if (fit_ok)
            printf("lifetime law       <T> = %.4g (alpha - alpha_c)^(-%.4f +- %.4f), alpha_c = "
                   "%.9f +- %.2g (chi2 %.3g, %d dof)\n",
                   exp(pf.lnC), pf.g, pf.g_err, pf.ac, pf.ac_err, pf.chi2, pf.n - 3);
        else
            printf("lifetime law       fit failed\n");
        if (kfit_ok)
            printf("via 1/kappa        exponent %.4f +- %.4f, alpha_c = %.9f +- %.2g\n", pk.g,
                   pk.g_err, pk.ac, pk.ac_err);
        if (fit_ok)
            printf("agreement          alpha_c(lifetimes) - alpha_c(fold) = %.3g (%.2f sigma)\n",
                   pf.ac - af, fabs(pf.ac - af) / fmax(pf.ac_err, afb));
        printf("# laminar phases below the fold: %lld runs of %lld impacts, within %g of the "
               "orbit at the fold, at least %lld impacts long\n",
               o->lam_runs, o->lam_impacts, o->lam_radius, o->lam_min);
        printf("%-18s %-14s %-22s %s\n", "alpha", "fold-alpha", "<L>", "phases");
        for (int e = 0; e < ne && lam_ok; e++)
            printf("%-18.12f %-14.6g %10.2f +- %-8.2f %lld\n", la[e], af - la[e], lm[e], lerr[e],
                   lph[e]);
        if (lfit_ok) {
            printf("laminar law        <L> = %.4g (alpha_c - alpha)^(-%.4f +- %.4f), alpha_c = "
                   "%.9f +- %.2g (chi2 %.3g, %d dof)\n",
                   exp(pl.lnC), pl.g, pl.g_err, pl.ac, pl.ac_err, pl.chi2, pl.n - 3);
            printf("agreement          alpha_c(laminar) - alpha_c(fold) = %.3g (%.2f sigma)\n",
                   pl.ac - af, fabs(pl.ac - af) / fmax(pl.ac_err, afb));
        } else {
            printf("laminar law        fit failed\n");
        }
    }
    cont_result_free(&r);
    return fit_ok ? 0 : 1;
}

static int common_main(int argc, char **argv, int crisis)
{
    static struct sad_opts o;
    int rc = parse_options(argc, argv, crisis, &o);
    if (rc == 1)
        return 0;
    if (rc)
        return 2;
    const char *why = 0;
    if (model_params_check(&o.c.p, &why) != 0)
        return cli_bad(argv[0], "bad parameters: %s", why ? why : "see --help");
    rc = crisis ? crisis_main(argv[0], &o) : saddle_main(argv[0], &o);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rattle %s: write error on stdout\n", argv[0]);
        return 1;
    }
    return rc;
}

int cli_saddle_main(int argc, char **argv) { return common_main(argc, argv, 0); }
int cli_crisis_main(int argc, char **argv) { return common_main(argc, argv, 1); }
