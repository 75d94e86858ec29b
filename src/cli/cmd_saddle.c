/* cmd_saddle.c: `rattle saddle` (the chaotic saddle between the periodic
 * attractors: escape rate, natural measure, Lyapunov exponents,
 * Kantz-Grassberger dimension) and `rattle crisis` (the birth of an orbit
 * by a fold and the divergence of the chaotic transient lifetime there, two
 * estimates of the crisis parameter).  Methods in saddle.h and cont.h.
 * The options are the tables saddle_opts and crisis_opts (cli.h);
 * parse_options adds the checks that relate two of them.
 */
#include <errno.h>
#include <math.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "cli.h"
#include "cli_progress.h"
#include "cont.h"
#include "outfile.h"
#include "saddle.h"
#include "saddlejob.h"

#define MAX_OFFSETS 32
#define BOX_SIZES 5   /* box sizes of the information dimension, eps = 0.2 / 2^k */

struct sad_opts {
    struct cli_common c;
    int crisis;                  /* which command */
    long long samples, threads;
    long long max_impacts, edge; /* into cfg after parsing */
    struct saddle_config cfg;
    long long t0;
    const char *points;          /* saddle points CSV (saddle) */
    int quiet, json;
    double vmin, vmax;
    const char *from;            /* crisis: the orbit born at the fold */
    double to;                   /* crisis: continue down to here */
    double eps_min, eps_max;
    long long eps_count;
    double lam_radius;           /* crisis: laminar phases near the ghost */
    long long lam_runs, lam_impacts, lam_min;
};

static int parse_label(const char *cmd, const char *arg, void *dst)
{
    if (strlen(arg) != 1 || arg[0] < 'A' || arg[0] >= 'A' + ATTR_MAX)
        return cli_bad(cmd, "--from '%s': not an attractor label (allowed: A .. P)", arg);
    *(const char **)dst = arg;
    return 0;
}

#define O(f) offsetof(struct sad_opts, f)
/* The options both commands share after --samples and --max-impacts. */
#define SAD_SHARED_OPTS                                                                     \
    {"far", CLI_REAL, O(cfg.far_radius), "R", "0.05", "transient radius", .lo = 1e-6,      \
     .hi = 1, .allowed = "1e-6 <= R <= 1"},                                                 \
    {"capture", CLI_REAL, O(cfg.capture_radius), "R", "1e-5", "capture radius, below --far", \
     .lo = 1e-12, .hi = 0.1, .allowed = "1e-12 <= R <= 0.1"},                               \
    {"edge", CLI_COUNT, O(edge), "N", "30", "impacts cut at both ends of a saddle window",  \
     .lo = 1, .hi = 1e6},                                                                   \
    {"t0", CLI_COUNT, O(t0), "N", "60", "escape-rate cutoff", .lo = 0, .hi = 1e8},          \
    {"vmin", CLI_REAL, O(vmin), "V", "-3", "the v0 range: lowest", .lo = -1e6, .hi = 1e6,   \
     .allowed = "-1e6 <= V <= 1e6"},                                                        \
    {"vmax", CLI_REAL, O(vmax), "V", "3", "the v0 range: highest", .lo = -1e6, .hi = 1e6,   \
     .allowed = "-1e6 <= V <= 1e6"},                                                        \
    CLI_OPT_THREADS(O(threads)),                                                            \
    CLI_OPT_QUIET(O(quiet)),                                                                \
    {"json", CLI_FLAG, O(json), 0, 0, "one JSON object instead of the text report", .flags = 0}

static const struct cli_opt saddle_opts[] = {
    {"samples", CLI_COUNT, O(samples), "N", "20000", "initial conditions", .lo = 1, .hi = 1e7},
    {"max-impacts", CLI_COUNT, O(max_impacts), "N", "100000",
     "budget per run; runs past it are censored", .lo = 100, .hi = 1e8},
    SAD_SHARED_OPTS,
    {"points", CLI_OUTPUT, O(points), "FILE", 0,
     "write the window points (saddle measure) as CSV tau,v,wall", .flags = CLI_NO_STDOUT},
    {0},
};

static const struct cli_opt crisis_opts[] = {
    {"from", CLI_CUSTOM, O(from), "A|B..", "A", "the orbit born at the fold",
     .allowed = "A .. P", .parse = parse_label},
    {"to", CLI_REAL, O(to), "X", "1.9", "continue down to this alpha, below --alpha", .lo = 0,
     .hi = 1e6, .allowed = "0 <= X <= 1e6"},
    {"eps-min", CLI_REAL, O(eps_min), "E", "1e-8", "smallest offset", .lo = 1e-9, .hi = 1,
     .allowed = "1e-9 <= E <= 1"},
    {"eps-max", CLI_REAL, O(eps_max), "E", "1e-4", "largest offset, above --eps-min",
     .lo = 1e-9, .hi = 1, .allowed = "1e-9 <= E <= 1"},
    {"eps-count", CLI_COUNT, O(eps_count), "N", "5", "offsets", .lo = 3, .hi = MAX_OFFSETS},
    {"samples", CLI_COUNT, O(samples), "N", "2000", "initial conditions per offset", .lo = 1,
     .hi = 1e7},
    {"max-impacts", CLI_COUNT, O(max_impacts), "N", "200000", "budget per run", .lo = 100,
     .hi = 1e8},
    SAD_SHARED_OPTS,
    {"lam-radius", CLI_REAL, O(lam_radius), "R", "0.02",
     "laminar phases: within R of the orbit at the fold", .lo = 1e-6, .hi = 1,
     .allowed = "1e-6 <= R <= 1"},
    {"lam-runs", CLI_COUNT, O(lam_runs), "N", "16", "laminar phases: trajectories per offset",
     .lo = 1, .hi = 1e5},
    {"lam-impacts", CLI_COUNT, O(lam_impacts), "N", "1000000",
     "laminar phases: impacts per trajectory", .lo = 1000, .hi = 1e9},
    {"lam-min", CLI_COUNT, O(lam_min), "N", "25", "laminar phases: shortest counted (impacts)",
     .lo = 1, .hi = 1e6},
    {0},
};
#undef O

const struct cli_command cli_cmd_saddle = {
    .name = "saddle",
    .summary = "the chaotic saddle: escape rate, Lyapunov exponents, dimension",
    .synopsis = "[options]",
    .description =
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
        "            beside D1 by box counting of the window points (v, tau).\n",
    .opts = saddle_opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct sad_opts, c),
    .size = sizeof(struct sad_opts),
    .exit_status = "0 ok; 1 no periodic attractor, or no run escaped past --t0; 2 bad input;\n"
                   "128+N signal N.",
    .examples = "  rattle saddle --alpha 1.985 --samples 20000 --points saddle.csv\n",
    .main = cli_saddle_main,
};

const struct cli_command cli_cmd_crisis = {
    .name = "crisis",
    .summary = "the crisis at the birth of an orbit: fold, lifetimes, laminar phases",
    .synopsis = "[options]",
    .description =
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
        "--far, --capture, --edge, --t0, --vmin, --vmax are as in rattle saddle.\n",
    .opts = crisis_opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct sad_opts, c),
    .size = sizeof(struct sad_opts),
    .exit_status = "0 ok; 1 no fold found or a fit failed; 2 bad input; 128+N signal N.",
    .examples = "  rattle crisis --alpha 1.985 --from A --samples 2000\n",
    .main = cli_crisis_main,
};

/* Every option of both commands: CLI_CONTINUE to run, else the exit status
 * (0 after --help, 2 bad input).  Each command's table holds only its own
 * options, so one of the other command is an unknown option. */
static int parse_options(int argc, char **argv, int crisis, struct sad_opts *o)
{
    const struct cli_command *cc = crisis ? &cli_cmd_crisis : &cli_cmd_saddle;
    const char *cmd = cc->name;
    struct cli_parsed pr;
    int rc = cli_parse(cc, argc, argv, o, &pr);
    if (rc != CLI_CONTINUE)
        return rc;
    o->crisis = crisis;
    struct saddle_config def = saddle_default_config();
    o->cfg.point_stride = def.point_stride;
    o->cfg.max_impacts = (int)o->max_impacts;
    o->cfg.edge = (int)o->edge;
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
    return CLI_CONTINUE;
}

/* A signal (cli_sig_catch) cancels the running job; sad_signal says which,
 * and the command then exits 128 + N without output. */
static atomic_int sad_cancel;
static int sad_signal;

static void cancel_job(void *ctx)
{
    atomic_store((atomic_int *)ctx, 1);
}

/* Runs one job with a progress bar; 0 or -1 (also when interrupted). */
static int run_job(const struct sad_opts *o, struct saddle_job *j, const char *label)
{
    struct cli_progress prog;
    cli_progress_init(&prog, label, o->quiet);
    struct job_sink sink = {cli_progress_report, &prog};
    cli_sig_catch(cancel_job, &sad_cancel);
    int rc = saddle_job_run(j, (int)o->threads, &sink, &sad_cancel);
    sad_signal = cli_sig_uncatch();
    cli_progress_done(&prog);
    if (sad_signal)
        return -1;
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

/* Window points kept per saddle run (every POINT_STRIDE-th window point),
 * for the box counting and --points. */
#define POINTS_PER_RUN 64
#define POINT_STRIDE 4

/* What rattle saddle reports, from a finished job. */
struct saddle_report {
    int ntg;                         /* periodic attractors used as targets */
    double mean;                     /* mean lifetime (censored runs at their bound) */
    int cens;                        /* censored runs */
    struct saddle_escape esc;
    double lam[2];                   /* saddle Lyapunov exponents */
    long long wimp;                  /* window impacts behind them */
    double ident;                    /* 2 ln r - beta <Delta>, their sum by the identity */
    double du, ds, D1;               /* Kantz-Grassberger */
    double eps[BOX_SIZES];           /* box sizes, and D1 by box counting */
    double Dbox, derr;
    long long np;                    /* window points */
};

/* The periodic attractors at the model parameters as targets tg[0 .. *ntg-1].
 * 0, or the exit status after a message (none: a chaotic attractor has no
 * escape to measure). */
static int periodic_targets(const char *cmd, const struct sad_opts *o, struct saddle_target *tg,
                            int *ntg)
{
    static struct attr_set set;
    struct attr_config ac = attr_default_config();
    if (attr_find(&o->c.p, &ac, &set) != 0)
        return cli_bad(cmd, "parameters refused by attr_find");
    *ntg = 0;
    for (int i = 0; i < set.n; i++)
        if (set.a[i].kind == ATTR_PERIODIC) {
            tg[*ntg].q = set.a[i].cyc.q;
            memcpy(tg[*ntg].pts, set.a[i].cyc.pts, sizeof tg[*ntg].pts);
            (*ntg)++;
        }
    if (*ntg == 0) {
        fprintf(stderr, "rattle %s: no periodic attractor at these parameters (a chaotic "
                        "attractor has no escape)\n", cmd);
        return 1;
    }
    return 0;
}

/* The window points of all runs in sample order, in one array of *np
 * (the caller frees it); NULL if out of memory. */
static struct map_state *gather_window_points(const struct saddle_job *j, long long *np)
{
    *np = 0;
    for (int i = 0; i < j->samples; i++)
        *np += j->runs[i].npts;
    struct map_state *all = malloc(sizeof *all * (size_t)(*np > 0 ? *np : 1));
    if (!all)
        return 0;
    long long k = 0;
    for (int i = 0; i < j->samples; i++)
        for (int m = 0; m < j->runs[i].npts; m++)
            all[k++] = j->pts[(size_t)i * (size_t)j->pts_per_run + (size_t)m];
    return all;
}

/* --points: the window points as CSV tau,v,wall, written whole or not at
 * all (outfile), with signals held meanwhile.  0, or 1 after a message. */
static int write_points_csv(const char *cmd, const char *path, const struct map_state *all,
                            long long np)
{
    struct outfile of;
    cli_sig_hold();
    int bad = outfile_open(&of, path) != 0;
    if (bad) {
        fprintf(stderr, "rattle %s: cannot write %s: %s\n", cmd, path, strerror(errno));
    } else {
        fprintf(of.f, "tau,v,wall\n");
        for (long long i = 0; i < np; i++)
            fprintf(of.f, "%.17g,%.17g,%d\n", all[i].phase, all[i].v, map_wall_of(all[i].v));
        if (outfile_commit(&of) != 0) {
            fprintf(stderr, "rattle %s: write error on %s: %s\n", cmd, path, strerror(errno));
            bad = 1;
        }
    }
    cli_sig_release();
    return bad;
}

/* The window points' information dimension by box counting (NaN with
 * fewer than two points), and --points. 0, or 1 after a message. */
static int saddle_points(const char *cmd, const struct sad_opts *o, const struct saddle_job *j,
                         struct saddle_report *rep)
{
    struct map_state *all = gather_window_points(j, &rep->np);
    if (!all) {
        fprintf(stderr, "rattle %s: out of memory\n", cmd);
        return 1;
    }
    rep->derr = (double)NAN;
    for (int b = 0; b < BOX_SIZES; b++)
        rep->eps[b] = 0.2 / (double)(1 << b);
    rep->Dbox = rep->np > 1 ? saddle_info_dimension(all, (int)rep->np, rep->eps, BOX_SIZES,
                                                    &rep->derr)
                            : (double)NAN;
    int rc = o->points ? write_points_csv(cmd, o->points, all, rep->np) : 0;
    free(all);
    return rc;
}

/* The report from a finished job: escape rate, exponents, dimensions and
 * the lifetime summary.  0, or 1 after a message (no run escaped past
 * --t0, out of memory, --points not written). */
static int saddle_analyse(const char *cmd, const struct sad_opts *o, const struct saddle_job *j,
                          struct saddle_report *rep)
{
    if (saddle_escape_fit(j->T, j->censored, j->samples, (int)o->t0, &rep->esc) != 0) {
        fprintf(stderr, "rattle %s: no run escaped after t0 = %lld impacts\n", cmd, o->t0);
        return 1;
    }
    double mdelta;
    saddle_job_exponents(j, rep->lam, &rep->wimp, &mdelta);
    rep->du = rep->ds = (double)NAN;
    rep->D1 = saddle_kg_dimension(rep->lam[0], rep->lam[1], rep->esc.kappa, &rep->du, &rep->ds);
    if (saddle_points(cmd, o, j, rep) != 0)
        return 1;
    rep->mean = 0;
    rep->cens = 0;
    for (int i = 0; i < j->samples; i++) {
        rep->mean += j->T[i];
        rep->cens += j->censored[i];
    }
    rep->mean /= j->samples;
    rep->ident = 2 * log(o->c.p.r) - o->c.p.beta * mdelta;
    return 0;
}

static void print_saddle_json(const struct sad_opts *o, const struct saddle_job *j,
                              const struct saddle_report *rep)
{
    printf("{");
    cli_json_params(stdout, &o->c);
    printf(",\"samples\":%d,\"attractors\":%d,\"mean_lifetime\":", j->samples, rep->ntg);
    cli_json_double(stdout, rep->mean);
    printf(",\"censored\":%d,\"failed\":%d,\"t0\":%lld,\"kappa\":", rep->cens, j->failed, o->t0);
    cli_json_double(stdout, rep->esc.kappa);
    printf(",\"kappa_err\":");
    cli_json_double(stdout, rep->esc.kappa_err);
    printf(",\"escaped_after_t0\":%d,\"lambda\":[", rep->esc.escaped);
    cli_json_double(stdout, rep->lam[0]);
    printf(",");
    cli_json_double(stdout, rep->lam[1]);
    printf("],\"window_impacts\":%lld,\"lambda_sum_identity\":", rep->wimp);
    cli_json_double(stdout, rep->ident);
    printf(",\"kg\":{\"d_u\":");
    cli_json_double(stdout, rep->du);
    printf(",\"d_s\":");
    cli_json_double(stdout, rep->ds);
    printf(",\"D1\":");
    cli_json_double(stdout, rep->D1);
    printf("},\"box_D1\":");
    cli_json_double(stdout, rep->Dbox);
    printf(",\"box_D1_err\":");
    cli_json_double(stdout, rep->derr);
    printf(",\"points\":%lld}\n", rep->np);
}

static void print_saddle_text(const struct sad_opts *o, const struct saddle_job *j,
                              const struct saddle_report *rep)
{
    const struct saddle_escape *esc = &rep->esc;
    printf("# chaotic saddle at alpha %.10g, beta %.10g, gamma %.10g, r %.10g; %d periodic "
           "attractors as targets\n",
           o->c.p.alpha, o->c.p.beta, o->c.p.gamma, o->c.p.r, rep->ntg);
    printf("# %d initial conditions on s0 = %g, v0 in [%g, %g]; far %g, capture %g, "
           "budget %d, edge %d\n",
           j->samples, o->c.s0, o->vmin, o->vmax, o->cfg.far_radius, o->cfg.capture_radius,
           o->cfg.max_impacts, o->cfg.edge);
    printf("mean lifetime      %.6g impacts (%d censored, %d failed)\n", rep->mean, rep->cens,
           j->failed);
    printf("escape rate kappa  %.6g +- %.2g per impact (T >= %lld: %d escaped, %d censored)\n",
           esc->kappa, esc->kappa_err, o->t0, esc->escaped, esc->censored);
    printf("1/kappa            %.6g impacts\n", 1 / esc->kappa);
    printf("lambda1, lambda2   %.6f, %.6f per impact (%lld window impacts)\n", rep->lam[0],
           rep->lam[1], rep->wimp);
    printf("sum check          lambda1 + lambda2 = %.6f, 2 ln r - beta <Delta> = %.6f\n",
           rep->lam[0] + rep->lam[1], rep->ident);
    printf("Kantz-Grassberger  d_u = 1 - kappa/lambda1 = %.4f, d_s = (lambda1 - kappa)/|lambda2| "
           "= %.4f, D1 = %.4f\n",
           rep->du, rep->ds, rep->D1);
    printf("box counting       D1 = %.3f +- %.3f (%lld points, eps 0.2 .. %.4g)\n", rep->Dbox,
           rep->derr, rep->np, rep->eps[BOX_SIZES - 1]);
}

/* The saddle between the periodic attractors: the transients of --samples
 * initial conditions, then the report. */
static int saddle_main(const char *cmd, const struct sad_opts *o)
{
    static struct saddle_target tg[ATTR_MAX];
    struct saddle_report rep;
    int rc = periodic_targets(cmd, o, tg, &rep.ntg);
    if (rc != 0)
        return rc;
    struct saddle_job j;
    job_setup(o, &o->c.p, tg, rep.ntg, POINTS_PER_RUN, &j);
    j.cfg.point_stride = POINT_STRIDE;
    if (run_job(o, &j, "saddle") != 0)
        return 1;
    rc = saddle_analyse(cmd, o, &j, &rep);
    if (rc == 0) {
        if (o->json)
            print_saddle_json(o, &j, &rep);
        else
            print_saddle_text(o, &j, &rep);
    }
    saddle_job_free(&j);
    return rc;
}

/* A power-law fit as JSON ({"alpha_c",..,"exponent_err"[,"chi2","dof"]}),
 * or null when it failed. */
static void json_power_fit(int ok, const struct saddle_power *f, int with_chi2)
{
    if (!ok) {
        printf("null");
        return;
    }
    printf("{\"alpha_c\":");
    cli_json_double(stdout, f->ac);
    printf(",\"alpha_c_err\":");
    cli_json_double(stdout, f->ac_err);
    printf(",\"exponent\":");
    cli_json_double(stdout, f->g);
    printf(",\"exponent_err\":");
    cli_json_double(stdout, f->g_err);
    if (with_chi2) {
        printf(",\"chi2\":");
        cli_json_double(stdout, f->chi2);
        printf(",\"dof\":%d", f->n - 3);
    }
    printf("}");
}

/* What rattle crisis measures, filled stage by stage by crisis_main. */
struct crisis_data {
    const struct cont_event *fold;   /* the first fold of segment 0 (in the cont_result) */
    double af, afb;                  /* its alpha and bracket */
    int ne;                          /* offsets eps_0 < .. < eps_{ne-1} */
    /* lifetimes above the fold, at al[e] = af + eps_e; 1/kappa beside <T> */
    double al[MAX_OFFSETS], tau[MAX_OFFSETS], terr[MAX_OFFSETS];
    double kap[MAX_OFFSETS], kerr[MAX_OFFSETS], ik[MAX_OFFSETS], ikerr[MAX_OFFSETS];
    int cens[MAX_OFFSETS];
    /* laminar phases below the fold, at la[e] = af - eps_e (the first
     * offsets up to the one that failed when !lam_ok) */
    double la[MAX_OFFSETS], lm[MAX_OFFSETS], lerr[MAX_OFFSETS];
    long long lph[MAX_OFFSETS];
    int lam_ok;
    struct saddle_power pf, pk, pl;  /* the laws of <T>, 1/kappa, <L> */
    int fit_ok, kfit_ok, lfit_ok;
};

/* Offset e of ne, log-spaced from --eps-min to --eps-max. */
static double crisis_offset(const struct sad_opts *o, int e, int ne)
{
    return o->eps_min * pow(o->eps_max / o->eps_min, (double)e / (ne - 1));
}

/* The periodic attractor --from at the model parameters, refined by
 * Newton into *start.  0, or the exit status after a message. */
static int solve_start_orbit(const char *cmd, const struct sad_opts *o, struct cont_orbit *start)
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
    if (cont_orbit_solve(&o->c.p, &set.a[ai].cyc.pts[0], set.a[ai].cyc.q, start) != 0) {
        fprintf(stderr, "rattle %s: Newton failed on %s\n", cmd, o->from);
        return 1;
    }
    return 0;
}

/* The orbit --from continued down to --to in alpha into *r (no branch
 * switching: the fold of the orbit itself is wanted), and its first fold
 * into d.  0, or the exit status after a message (*r freed then). */
static int continue_to_fold(const char *cmd, const struct sad_opts *o, struct cont_result *r,
                            struct crisis_data *d)
{
    static struct cont_orbit start;
    int rc = solve_start_orbit(cmd, o, &start);
    if (rc != 0)
        return rc;
    struct cont_config cc = cont_default_config(CONT_ALPHA, o->to);
    cc.switch_branches = 0;
    if (cont_run(&start, &cc, r) != 0)
        return 1;
    for (int i = 0; i < r->nev; i++)
        if (r->ev[i].segment == 0 && r->ev[i].type == CONT_EV_FOLD) {
            d->fold = &r->ev[i];
            d->af = r->ev[i].param;
            d->afb = r->ev[i].bracket;
            return 0;
        }
    fprintf(stderr, "rattle %s: %s has no fold between alpha %.10g and %.10g\n", cmd, o->from,
            o->c.p.alpha, o->to);
    cont_result_free(r);
    return 1;
}

/* Offset e's row of the lifetime table from a finished job: the mean
 * lifetime and its standard error (1 where the spread is zero, so that the
 * fit can weigh it), the censored runs, and kappa (NaN if no run escaped
 * past --t0). */
static void record_lifetimes(const struct sad_opts *o, const struct saddle_job *j,
                             struct crisis_data *d, int e)
{
    double s = 0, s2 = 0;
    d->cens[e] = 0;
    for (int i = 0; i < j->samples; i++) {
        s += j->T[i];
        s2 += (double)j->T[i] * j->T[i];
        d->cens[e] += j->censored[i];
    }
    d->tau[e] = s / j->samples;
    d->terr[e] = sqrt(fmax(s2 / j->samples - d->tau[e] * d->tau[e], 0) / j->samples);
    if (!(d->terr[e] > 0))
        d->terr[e] = 1;
    struct saddle_escape esc;
    if (saddle_escape_fit(j->T, j->censored, j->samples, (int)o->t0, &esc) == 0) {
        d->kap[e] = esc.kappa;
        d->kerr[e] = esc.kappa_err;
    } else {
        d->kap[e] = d->kerr[e] = (double)NAN;
    }
}

/* The transient lifetimes at alpha_fold + eps for each offset, the
 * continued orbit there as the only target.  0, or 1 (after a message, or
 * interrupted). */
static int measure_lifetimes(const char *cmd, const struct sad_opts *o,
                             const struct cont_result *r, struct crisis_data *d)
{
    for (int e = 0; e < d->ne; e++) {
        d->al[e] = d->af + crisis_offset(o, e, d->ne);
        struct cont_orbit orb;
        if (cont_orbit_at(r, 0, d->al[e], 1, &orb) != 0) {
            fprintf(stderr, "rattle %s: no stable orbit %s at alpha %.12g\n", cmd, o->from,
                    d->al[e]);
            return 1;
        }
        struct saddle_target tg;
        tg.q = orb.q;
        memcpy(tg.pts, orb.pts, sizeof tg.pts);
        struct model_params p = o->c.p;
        p.alpha = d->al[e];
        struct saddle_job j;
        job_setup(o, &p, &tg, 1, 0, &j);
        char label[48];
        snprintf(label, sizeof label, "crisis %d/%d", e + 1, d->ne);
        if (run_job(o, &j, label) != 0)
            return 1;
        record_lifetimes(o, &j, d, e);
        saddle_job_free(&j);
    }
    return 0;
}

/* The power law of <T>, and the same law through 1/kappa (a second
 * estimate of the time scale, fitted only if every kappa is usable).
 * alpha_c is searched between 10 eps_max below the fold and just below the
 * smallest alpha measured. */
static void fit_lifetimes(const struct sad_opts *o, struct crisis_data *d)
{
    double lo = d->af - 10 * o->eps_max, hi = d->al[0] - 1e-3 * o->eps_min;
    d->fit_ok = saddle_power_fit(d->al, d->tau, d->terr, d->ne, lo, hi, &d->pf) == 0;
    int kok = 1;
    for (int e = 0; e < d->ne; e++) {
        d->ik[e] = 1 / d->kap[e];
        d->ikerr[e] = d->kerr[e] / (d->kap[e] * d->kap[e]);
        kok = kok && isfinite(d->ik[e]) && d->ikerr[e] > 0;
    }
    d->kfit_ok = kok && saddle_power_fit(d->al, d->ik, d->ikerr, d->ne, lo, hi, &d->pk) == 0;
}

/* The laminar phases of lr[0 .. --lam-runs - 1] at alpha, near the ghost,
 * with a progress bar.  0, or nonzero if the job failed or was
 * interrupted (sad_signal says which). */
static int run_laminar(const struct sad_opts *o, const struct saddle_target *ghost, double alpha,
                       const char *label, struct saddle_laminar *lr)
{
    struct model_params p = o->c.p;
    p.alpha = alpha;
    struct cli_progress prog;
    cli_progress_init(&prog, label, o->quiet);
    struct job_sink sink = {cli_progress_report, &prog};
    cli_sig_catch(cancel_job, &sad_cancel);
    int rc = saddle_job_laminar(&p, ghost, o->lam_radius, (int)o->lam_min, (int)o->lam_runs,
                                o->c.seed, o->c.s0, o->vmin, o->vmax, 1000, o->lam_impacts,
                                (int)o->threads, &sink, &sad_cancel, lr);
    sad_signal = cli_sig_uncatch();
    cli_progress_done(&prog);
    return rc != 0 || sad_signal;
}

/* Offset e's row of the laminar table: the mean phase length over all
 * runs and its standard error (NaN without two phases).  0, or -1 if fewer
 * than two phases were counted (no fit then). */
static int record_laminar(const struct sad_opts *o, const struct saddle_laminar *lr,
                          struct crisis_data *d, int e)
{
    double S = 0, S2 = 0;
    long long P = 0;
    for (int i = 0; i < o->lam_runs; i++) {
        S += lr[i].sum;
        S2 += lr[i].sum2;
        P += lr[i].phases;
    }
    d->lph[e] = P;
    d->lm[e] = P ? S / (double)P : (double)NAN;
    d->lerr[e] = P > 1 ? sqrt(fmax(S2 / (double)P - d->lm[e] * d->lm[e], 0) / (double)P)
                       : (double)NAN;
    return P > 1 ? 0 : -1;
}

/* The laminar phases at alpha_fold - eps for each offset, near the ghost
 * of the orbit at the fold; d->lam_ok cleared at the first offset that
 * fails (the later ones are not run). */
static void measure_laminar(const struct sad_opts *o, struct crisis_data *d)
{
    struct saddle_target ghost;
    ghost.q = d->fold->orb.q;
    memcpy(ghost.pts, d->fold->orb.pts, sizeof ghost.pts);
    struct saddle_laminar *lr = calloc((size_t)o->lam_runs, sizeof *lr);
    d->lam_ok = lr != 0;
    for (int e = 0; e < d->ne && d->lam_ok; e++) {
        d->la[e] = d->af - crisis_offset(o, e, d->ne);
        char label[48];
        snprintf(label, sizeof label, "laminar %d/%d", e + 1, d->ne);
        if (run_laminar(o, &ghost, d->la[e], label, lr) != 0 || record_laminar(o, lr, d, e) != 0)
            d->lam_ok = 0;
    }
    free(lr);
}

/* The power law of <L> below the fold, alpha_c searched between just above
 * the largest alpha measured and 10 eps_max above the fold. */
static void fit_laminar(const struct sad_opts *o, struct crisis_data *d)
{
    d->lfit_ok = d->lam_ok && saddle_power_fit(d->la, d->lm, d->lerr, d->ne,
                                               d->af - o->eps_min * (1 - 1e-3),
                                               d->af + 10 * o->eps_max, &d->pl) == 0;
}

static void print_crisis_json(const struct sad_opts *o, const struct crisis_data *d)
{
    printf("{");
    cli_json_params(stdout, &o->c);
    printf(",\"from\":\"%s\",\"fold\":{\"alpha\":", o->from);
    cli_json_double(stdout, d->af);
    printf(",\"bracket\":");
    cli_json_double(stdout, d->afb);
    printf(",\"multipliers\":[");
    cli_json_double(stdout, d->fold->orb.mu_re[0]);
    printf(",");
    cli_json_double(stdout, d->fold->orb.mu_re[1]);
    printf("]},\"lifetimes\":[");
    for (int e = 0; e < d->ne; e++) {
        printf("%s{\"alpha\":", e ? "," : "");
        cli_json_double(stdout, d->al[e]);
        printf(",\"mean\":");
        cli_json_double(stdout, d->tau[e]);
        printf(",\"mean_err\":");
        cli_json_double(stdout, d->terr[e]);
        printf(",\"kappa\":");
        cli_json_double(stdout, d->kap[e]);
        printf(",\"kappa_err\":");
        cli_json_double(stdout, d->kerr[e]);
        printf(",\"censored\":%d}", d->cens[e]);
    }
    printf("],\"fit\":");
    json_power_fit(d->fit_ok, &d->pf, 1);
    printf(",\"laminar\":[");
    for (int e = 0; e < d->ne && d->lam_ok; e++) {
        printf("%s{\"alpha\":", e ? "," : "");
        cli_json_double(stdout, d->la[e]);
        printf(",\"mean\":");
        cli_json_double(stdout, d->lm[e]);
        printf(",\"mean_err\":");
        cli_json_double(stdout, d->lerr[e]);
        printf(",\"phases\":%lld}", d->lph[e]);
    }
    printf("],\"laminar_fit\":");
    json_power_fit(d->lfit_ok, &d->pl, 1);
    printf(",\"fit_inverse_kappa\":");
    json_power_fit(d->kfit_ok, &d->pk, 0);
    printf("}\n");
}

static void print_crisis_text(const struct sad_opts *o, const struct crisis_data *d)
{
    const struct saddle_power *pf = &d->pf, *pk = &d->pk, *pl = &d->pl;
    double af = d->af, afb = d->afb;
    printf("# crisis: the birth of %s (continued from alpha %.10g), beta %.10g, gamma %.10g, "
           "r %.10g\n",
           o->from, o->c.p.alpha, o->c.p.beta, o->c.p.gamma, o->c.p.r);
    printf("fold of %s          alpha_c = %.12f +- %.1e (multipliers %.9f, %.9f)\n", o->from, af,
           afb, d->fold->orb.mu_re[0], d->fold->orb.mu_re[1]);
    printf("# %lld initial conditions per alpha on s0 = %g, v0 in [%g, %g]; far %g, capture %g, "
           "budget %d\n",
           o->samples, o->c.s0, o->vmin, o->vmax, o->cfg.far_radius, o->cfg.capture_radius,
           o->cfg.max_impacts);
    printf("%-18s %-14s %-22s %-22s %s\n", "alpha", "alpha-fold", "<T>", "1/kappa", "censored");
    for (int e = 0; e < d->ne; e++)
        printf("%-18.12f %-14.6g %10.2f +- %-8.2f %10.2f +- %-8.2f %d\n", d->al[e], d->al[e] - af,
               d->tau[e], d->terr[e], d->ik[e], d->ikerr[e], d->cens[e]);
    if (d->fit_ok)
        printf("lifetime law       <T> = %.4g (alpha - alpha_c)^(-%.4f +- %.4f), alpha_c = "
               "%.9f +- %.2g (chi2 %.3g, %d dof)\n",
               exp(pf->lnC), pf->g, pf->g_err, pf->ac, pf->ac_err, pf->chi2, pf->n - 3);
    else
        printf("lifetime law       fit failed\n");
    if (d->kfit_ok)
        printf("via 1/kappa        exponent %.4f +- %.4f, alpha_c = %.9f +- %.2g\n", pk->g,
               pk->g_err, pk->ac, pk->ac_err);
    if (d->fit_ok)
        printf("agreement          alpha_c(lifetimes) - alpha_c(fold) = %.3g (%.2f sigma)\n",
               pf->ac - af, fabs(pf->ac - af) / fmax(pf->ac_err, afb));
    printf("# laminar phases below the fold: %lld runs of %lld impacts, within %g of the "
           "orbit at the fold, at least %lld impacts long\n",
           o->lam_runs, o->lam_impacts, o->lam_radius, o->lam_min);
    printf("%-18s %-14s %-22s %s\n", "alpha", "fold-alpha", "<L>", "phases");
    for (int e = 0; e < d->ne && d->lam_ok; e++)
        printf("%-18.12f %-14.6g %10.2f +- %-8.2f %lld\n", d->la[e], af - d->la[e], d->lm[e],
               d->lerr[e], d->lph[e]);
    if (d->lfit_ok) {
        printf("laminar law        <L> = %.4g (alpha_c - alpha)^(-%.4f +- %.4f), alpha_c = "
               "%.9f +- %.2g (chi2 %.3g, %d dof)\n",
               exp(pl->lnC), pl->g, pl->g_err, pl->ac, pl->ac_err, pl->chi2, pl->n - 3);
        printf("agreement          alpha_c(laminar) - alpha_c(fold) = %.3g (%.2f sigma)\n",
               pl->ac - af, fabs(pl->ac - af) / fmax(pl->ac_err, afb));
    } else {
        printf("laminar law        fit failed\n");
    }
}

/* The three estimates of the crisis in order: the fold, the lifetimes
 * above it, the laminar phases below it; then the report.  Exits 1 when
 * the lifetime law could not be fitted. */
static int crisis_main(const char *cmd, const struct sad_opts *o)
{
    static struct crisis_data d;
    d.ne = (int)o->eps_count;
    struct cont_result r;
    int rc = continue_to_fold(cmd, o, &r, &d);
    if (rc != 0)
        return rc;
    rc = 1;
    if (measure_lifetimes(cmd, o, &r, &d) == 0) {
        fit_lifetimes(o, &d);
        measure_laminar(o, &d);
        if (!sad_signal) {
            fit_laminar(o, &d);
            if (o->json)
                print_crisis_json(o, &d);
            else
                print_crisis_text(o, &d);
            rc = d.fit_ok ? 0 : 1;
        }
    }
    cont_result_free(&r);
    return rc;
}

static int common_main(int argc, char **argv, int crisis)
{
    static struct sad_opts o;
    int rc = parse_options(argc, argv, crisis, &o);
    if (rc != CLI_CONTINUE)
        return rc;
    const char *why = 0;
    if (model_params_check(&o.c.p, &why) != 0)
        return cli_bad(crisis ? "crisis" : "saddle", "bad parameters: %s", why ? why : "see --help");
    const char *cmd = crisis ? "crisis" : "saddle";
    rc = crisis ? crisis_main(cmd, &o) : saddle_main(cmd, &o);
    if (sad_signal) {
        fprintf(stderr, "rattle %s: interrupted\n", cmd);
        return 128 + sad_signal;
    }
    return cli_finish(cmd, rc);
}

int cli_saddle_main(int argc, char **argv) { return common_main(argc, argv, 0); }
int cli_crisis_main(int argc, char **argv) { return common_main(argc, argv, 1); }
