/* cmd_uncertainty.c: `rattle uncertainty`, the uncertainty exponent of the
 * basin boundary (Grebogi et al. 1983); the job is src/jobs/uncertainty.c. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "cli.h"
#include "jobs.h"
#include "uncertainty.h"
#include "xalloc.h"

static const char *const CMD = "uncertainty";

static void usage(void)
{
    printf("usage: rattle uncertainty [options]\n"
           "Final-state sensitivity (Grebogi, McDonald, Ott & Yorke 1983): N random\n"
           "initial conditions on the section s = s0; each is classified (attractor\n"
           "search at the same parameters first), and so are its copies at v0 - eps and\n"
           "v0 + eps for log-spaced eps; it is uncertain at eps when the three do not end\n"
           "on the same attractor.  f(eps) = uncertain fraction; the least-squares slope\n"
           "of ln f against ln eps (eps with f = 0 left out) is the uncertainty exponent,\n"
           "with its fit error and a bootstrap error over the initial conditions.\n\n"
           "  --samples N       initial conditions (3000)\n"
           "  --eps-min E       smallest eps (1e-10)\n"
           "  --eps-max E       largest eps (1e-2)\n"
           "  --eps-count K     eps values, log-spaced, ends included (12), 1 .. 64\n"
           "  --bootstrap B     bootstrap resamples (200), 0 = none\n"
           "  --seed N          seeds the samples, the bootstrap and the attractor search (1)\n"
           "  --v0 LO:HI        sampling range of v0 (-3:3)\n"
           "  --tau0 LO:HI      sampling range of tau0 (0:6.283185307179586)\n"
           "  --s0 S            the section (-0.5)\n"
           "  --max-impacts N   budget per classification (20000)\n"
           "  --attr-samples N  samples of the attractor search (400)\n"
           "Output: the table eps,fraction,uncertain,samples as CSV on stdout (or\n"
           "  --csv FILE|-), and with --json the summary\n"
           "  {\"exponent\":..,\"stderr\":..,\"bootstrap_err\":..,\"eps\":[..],\"fraction\":[..],\"samples\":N}\n"
           "  on stdout instead (the CSV then only with --csv FILE).\n"
           "  --threads N       worker threads (0 = one per core)\n"
           "  --quiet           no progress on stderr\n"
           "Model (defaults: the paper's): --alpha (1.985) --beta (0.1) --gamma (0.1)\n"
           "  --r (0.95); --sigma must be 0.\n");
}


static struct unc_job *volatile g_job;

static void on_signal(int sig)
{
    (void)sig;
    struct unc_job *j = g_job;
    if (j)
        unc_job_cancel(j);
}

static int write_csv(FILE *f, const struct unc_result *r)
{
    fputs("eps,fraction,uncertain,samples\n", f);
    for (int k = 0; k < r->eps_count; k++)
        fprintf(f, "%.17g,%.17g,%lld,%d\n", r->eps[k], r->fraction[k], r->uncertain[k],
                r->samples);
    return ferror(f) ? -1 : 0;
}

static void write_json(FILE *f, const struct unc_result *r)
{
    fputs("{\"exponent\":", f);
    cli_json_double(f, r->fit.slope);
    fputs(",\"stderr\":", f);
    cli_json_double(f, r->fit.slope_err);
    fputs(",\"bootstrap_err\":", f);
    cli_json_double(f, r->bootstrap_err);
    fputs(",\"eps\":[", f);
    for (int k = 0; k < r->eps_count; k++) {
        if (k)
            fputc(',', f);
        cli_json_double(f, r->eps[k]);
    }
    fputs("],\"fraction\":[", f);
    for (int k = 0; k < r->eps_count; k++) {
        if (k)
            fputc(',', f);
        cli_json_double(f, r->fraction[k]);
    }
    fprintf(f, "],\"samples\":%d}\n", r->samples);
}

enum {
    OPT_SAMPLES = CLI_OPT_FIRST_FREE, OPT_EPS_MIN, OPT_EPS_MAX, OPT_EPS_COUNT, OPT_BOOTSTRAP,
    OPT_MAX_IMPACTS, OPT_ATTR_SAMPLES, OPT_CSV, OPT_JSON, OPT_THREADS, OPT_QUIET, OPT_HELP
};

int cli_uncertainty_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"samples", required_argument, 0, OPT_SAMPLES},
        {"eps-min", required_argument, 0, OPT_EPS_MIN},
        {"eps-max", required_argument, 0, OPT_EPS_MAX},
        {"eps-count", required_argument, 0, OPT_EPS_COUNT},
        {"bootstrap", required_argument, 0, OPT_BOOTSTRAP},
        {"max-impacts", required_argument, 0, OPT_MAX_IMPACTS},
        {"attr-samples", required_argument, 0, OPT_ATTR_SAMPLES},
        {"csv", required_argument, 0, OPT_CSV},
        {"json", no_argument, 0, OPT_JSON},
        {"threads", required_argument, 0, OPT_THREADS},
        {"quiet", no_argument, 0, OPT_QUIET},
        {"help", no_argument, 0, OPT_HELP},
        {0, 0, 0, 0},
    };
    struct cli_common com;
    cli_common_defaults(&com);
    struct unc_config ucfg = unc_default_config();
    struct attr_config acfg = attr_default_config();
    const char *csv = 0;
    int json = 0, quiet = 0;
    long long threads = 0, x;
    int opt;
    while ((opt = getopt_long(argc, argv, ":", longopts, 0)) != -1) {
        int rc = 0;
        switch (opt) {
        case CLI_OPT_V0: rc = cli_parse_range(CMD, "v0", optarg, 1e6, &ucfg.v0_lo, &ucfg.v0_hi); break;
        case CLI_OPT_TAU0: rc = cli_parse_range(CMD, "tau0", optarg, 1e9, &ucfg.tau0_lo, &ucfg.tau0_hi); break;
        case OPT_SAMPLES:
            rc = cli_parse_count(CMD, "samples", optarg, 1, UNC_MAX_SAMPLES, &x);
            ucfg.samples = (int)x;
            break;
        case OPT_EPS_MIN:
            rc = cli_parse_double(CMD, "eps-min", optarg, 0, 1, 1, 0, "0 < eps-min <= 1", &ucfg.eps_min);
            break;
        case OPT_EPS_MAX:
            rc = cli_parse_double(CMD, "eps-max", optarg, 0, 1, 1, 0, "0 < eps-max <= 1", &ucfg.eps_max);
            break;
        case OPT_EPS_COUNT:
            rc = cli_parse_count(CMD, "eps-count", optarg, 1, UNC_MAX_EPS, &x);
            ucfg.eps_count = (int)x;
            break;
        case OPT_BOOTSTRAP:
            rc = cli_parse_count(CMD, "bootstrap", optarg, 0, 100000, &x);
            ucfg.bootstrap = (int)x;
            break;
        case OPT_MAX_IMPACTS:
            rc = cli_parse_count(CMD, "max-impacts", optarg, 1, 100000000, &x);
            acfg.max_impacts = (int)x;
            break;
        case OPT_ATTR_SAMPLES:
            rc = cli_parse_count(CMD, "attr-samples", optarg, 1, 1000000, &x);
            acfg.samples = (int)x;
            break;
        case OPT_CSV: csv = optarg; break;
        case OPT_JSON: json = 1; break;
        case OPT_THREADS: rc = cli_parse_count(CMD, "threads", optarg, 0, 256, &threads); break;
        case OPT_QUIET: quiet = 1; break;
        case OPT_HELP: usage(); return 0;
        case '?':
        case ':': return cli_unknown_option(CMD, argc, argv);
        default: {
            int c = cli_common_option(CMD, &com, opt, optarg);
            if (c == 2)
                return 2;
            if (c == 0)
                return cli_unknown_option(CMD, argc, argv);
        }
        }
        if (rc)
            return 2;
    }
    if (optind < argc)
        return cli_stray_argument(CMD, argv[optind]);
    if (com.sigma != 0)
        return cli_bad(CMD, "--sigma: the basins are computed without noise (allowed: 0)");
    const char *why;
    if (model_params_check(&com.p, &why) != 0)
        return cli_bad(CMD, "bad parameters: %s", why);
    if (ucfg.eps_count > 1 && !(ucfg.eps_max > ucfg.eps_min))
        return cli_bad(CMD, "--eps-min %g --eps-max %g: empty or inverted range (allowed: eps-min < eps-max)",
                       ucfg.eps_min, ucfg.eps_max);
    ucfg.seed = com.seed;
    if (unc_config_check(&ucfg, &why) != 0)
        return cli_bad(CMD, "bad configuration: %s", why);
    if (csv && json && strcmp(csv, "-") == 0)
        return cli_bad(CMD, "--csv - and --json both want stdout (choose one)");
    if (!json && !csv)
        csv = "-";

    sigset_t stop, oldmask; /* as in cmd_basin.c */
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigprocmask(SIG_BLOCK, &stop, &oldmask);
    int status = 0;
    struct basin_out csv_o = {0};
    if (csv && basin_out_open(&csv_o, csv) != 0) {
        status = cli_bad(CMD, "cannot write '%s': %s", csv, strerror(errno));
        goto unmask;
    }

    acfg.s0 = com.s0;
    acfg.vmin = ucfg.v0_lo;
    acfg.vmax = ucfg.v0_hi;
    acfg.seed = com.seed;
    struct attr_set *set = xcalloc(1, sizeof *set);
    struct basin_attr_ctx actx = {.set = set, .s0 = com.s0, .max_impacts = acfg.max_impacts};
    struct unc_job *job = 0;
    if (attr_find(&com.p, &acfg, set) == 0)
        job = unc_job_new(&ucfg, basin_attr_classify, &actx);
    if (!job) {
        free(set);
        basin_out_abort(&csv_o);
        status = cli_bad(CMD, "the attractor search failed for these parameters");
        goto unmask;
    }
    struct jobs_cli_progress prog;
    jobs_cli_progress_init(&prog, "uncertainty", quiet);
    struct job_sink sink = {jobs_cli_progress_report, &prog};
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    g_job = job;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    sigprocmask(SIG_SETMASK, &oldmask, 0);
    int rc = unc_job_run(job, (int)threads, &sink);
    sigprocmask(SIG_BLOCK, &stop, 0);
    sigaction(SIGINT, &old_int, 0);
    sigaction(SIGTERM, &old_term, 0);
    g_job = 0;
    jobs_cli_progress_done(&prog);
    if (rc != 0) {
        unc_job_free(job);
        free(set);
        basin_out_abort(&csv_o);
        fprintf(stderr, "rattle %s: interrupted; no output written\n", CMD);
        status = 130;
        goto unmask;
    }
    struct unc_result res;
    unc_job_result(job, &res);
    unc_job_free(job);
    free(set);
    if (res.fit.skipped)
        fprintf(stderr, "rattle %s: %d of %d eps values have f = 0 and are left out of the fit\n",
                CMD, res.fit.skipped, res.eps_count);
    if (res.fit.points < 2)
        fprintf(stderr, "rattle %s: fewer than 2 eps values with f > 0: no exponent\n", CMD);
    if (csv) {
        if (write_csv(csv_o.f, &res) != 0 || basin_out_commit(&csv_o) != 0) {
            fprintf(stderr, "rattle %s: cannot write '%s': %s\n", CMD, csv, strerror(errno));
            basin_out_abort(&csv_o);
            status = 1;
        }
    }
    if (status == 0 && json) {
        write_json(stdout, &res);
        if (fflush(stdout) != 0)
            status = 1;
    }
unmask:
    sigprocmask(SIG_SETMASK, &oldmask, 0);
    return status;
}
