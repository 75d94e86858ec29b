/* cmd_hop.c: `rattle hop`, basin-hopping statistics against sigma
 * (hopsweep.h for the job, hop.h for the residence rule).
 *
 * Output: a CSV table, one row per sigma pooled over the seeds, or one JSON
 * object (--json).  Messages on stderr: the rule used, what a run without
 * hops proves (rule of three) and the onset statement. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hop.h"
#include "hopsweep.h"
#include "jobs.h"
#include "xalloc.h"

#define CMD "hop"
#define SIGMA_ALLOWED "a list like 0.005,0.008 or a log range LO:HI:COUNT, 0 <= sigma < 1"
#define DEFAULT_SIGMA "0.003:0.04:8"

enum {
    OPT_SEEDS = CLI_OPT_FIRST_FREE, OPT_IMPACTS, OPT_START, OPT_THREADS, OPT_TOL,
    OPT_CONFIRM, OPT_JSON, OPT_QUIET, OPT_NO_LYAP, OPT_HELP, OPT_RARE
};

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rattle hop [options]\n"
            "Basin-hopping statistics against the noise level sigma: runs = sigma values x\n"
            "seeds, each an independent noisy orbit (rng stream = seed index), labelled\n"
            "impact by impact against the noiseless attractors (A, B, ...).\n\n"
            "  --sigma LIST|RANGE  0.005,0.008 or LO:HI:COUNT log spaced (" DEFAULT_SIGMA ")\n"
            "  --seeds K       runs per sigma (5), 1 .. %d\n"
            "  --impacts N     impacts per run (50000), >= 1\n"
            "  --start WHERE   A, B (an attractor's cycle point) or IC (--s0 --v0 --tau0) (A)\n"
            "  --threads N     worker threads (0 = one per core)\n"
            "  --tol T         proximity tolerance in v and phase (%g), 0 < T <= 1\n"
            "  --confirm K     consecutive labelled impacts that confirm a stay, and\n"
            "                  unlabelled ones that end it (%d)\n"
            "  --no-lyapunov   skip the largest Lyapunov exponent (faster)\n"
            "  --rare          also the escape rate per impact on X of leaving X for the other\n"
            "                  attractor, by adaptive multilevel splitting, with its 95%%\n"
            "                  interval (JSON escape_rate, escape_rate_ci; CSV columns)\n"
            "  --json          one JSON object instead of the CSV table\n"
            "  --quiet         no progress on stderr\n\n"
            "A stay on X: K consecutive impacts within T of X's cycle; it ends after K\n"
            "impacts away.  A hop: a stay on an attractor other than the previous stay's.\n"
            "Residence: from the first stay on X after a hop to the last before the next.\n"
            "onset_sigma: the smallest sigma with a hop within the budget; with no hop in\n"
            "N impacts the hop rate is below 3/N (95%%).\n\n%s",
            HOPSWEEP_MAX_SEEDS, HOP_DEFAULT_TOL, HOP_DEFAULT_CONFIRM, CLI_COMMON_HELP);
}

/* Parses --sigma.  Returns 0 with *out (allocated) and *n, or 2 after the
 * one-line message. */
static int parse_sigma(const char *arg, double **out, int *n)
{
    char buf[64];
    if (!arg || !*arg)
        return cli_bad(CMD, "--sigma '': empty (allowed: %s)", SIGMA_ALLOWED);
    if (strchr(arg, ':')) {
        const char *p1 = strchr(arg, ':');
        const char *p2 = strchr(p1 + 1, ':');
        if (!p2 || strchr(p2 + 1, ':'))
            return cli_bad(CMD, "--sigma '%s': a range is LO:HI:COUNT (allowed: %s)", arg,
                           SIGMA_ALLOWED);
        size_t l1 = (size_t)(p1 - arg), l2 = (size_t)(p2 - p1 - 1);
        if (l1 == 0 || l1 >= sizeof buf || l2 == 0 || l2 >= sizeof buf || !p2[1])
            return cli_bad(CMD, "--sigma '%s': a range is LO:HI:COUNT (allowed: %s)", arg,
                           SIGMA_ALLOWED);
        double lo, hi;
        char *end;
        memcpy(buf, arg, l1);
        buf[l1] = 0;
        lo = strtod(buf, &end);
        if (end == buf || *end || !isfinite(lo))
            return cli_bad(CMD, "--sigma '%s': range start '%s' is not a number (allowed: %s)",
                           arg, buf, SIGMA_ALLOWED);
        memcpy(buf, p1 + 1, l2);
        buf[l2] = 0;
        hi = strtod(buf, &end);
        if (end == buf || *end || !isfinite(hi))
            return cli_bad(CMD, "--sigma '%s': range end '%s' is not a number (allowed: %s)",
                           arg, buf, SIGMA_ALLOWED);
        const char *cs = p2 + 1;
        long long cnt = 0;
        int ok = *cs >= '0' && *cs <= '9';
        if (ok) {
            cnt = strtoll(cs, &end, 10);
            ok = *end == '\0';
        }
        if (!ok)
            return cli_bad(CMD, "--sigma '%s': range count '%s' is not a whole number", arg, cs);
        if (!(lo > 0 && lo < 1 && hi > 0 && hi < 1))
            return cli_bad(CMD, "--sigma '%s': range ends must be in (0, 1) (log spacing; use a "
                           "list to include 0)", arg);
        if (!(lo < hi))
            return cli_bad(CMD, "--sigma '%s': range start must be below its end", arg);
        if (cnt < 2 || cnt > HOPSWEEP_MAX_SIGMA)
            return cli_bad(CMD, "--sigma '%s': range count must be 2 to %d", arg,
                           HOPSWEEP_MAX_SIGMA);
        double *v = xmalloc(sizeof(double) * (size_t)cnt);
        for (long long i = 0; i < cnt; i++)
            v[i] = lo * pow(hi / lo, (double)i / (double)(cnt - 1));
        v[0] = lo;
        v[cnt - 1] = hi;
        *out = v;
        *n = (int)cnt;
        return 0;
    }
    int cap = 1;
    for (const char *p = arg; *p; p++)
        cap += *p == ',';
    if (cap > HOPSWEEP_MAX_SIGMA)
        return cli_bad(CMD, "--sigma '%.40s...': more than %d values", arg, HOPSWEEP_MAX_SIGMA);
    double *v = xmalloc(sizeof(double) * (size_t)cap);
    int k = 0;
    const char *p = arg;
    for (;;) {
        const char *q = strchr(p, ',');
        size_t len = q ? (size_t)(q - p) : strlen(p);
        if (len == 0) {
            free(v);
            return cli_bad(CMD, "--sigma '%s': empty item %d (allowed: %s)", arg, k + 1,
                           SIGMA_ALLOWED);
        }
        if (len >= sizeof buf) {
            free(v);
            return cli_bad(CMD, "--sigma '%s': item %d is too long", arg, k + 1);
        }
        memcpy(buf, p, len);
        buf[len] = 0;
        char *end;
        double x = strtod(buf, &end);
        if (end == buf || *end || !isfinite(x)) {
            free(v);
            return cli_bad(CMD, "--sigma '%s': item '%s' is not a number (allowed: %s)", arg, buf,
                           SIGMA_ALLOWED);
        }
        if (!(x >= 0 && x < 1)) {
            free(v);
            return cli_bad(CMD, "--sigma '%s': %s is out of range (allowed: 0 <= sigma < 1)", arg,
                           buf);
        }
        v[k++] = x;
        if (!q)
            break;
        p = q + 1;
    }
    *out = v;
    *n = k;
    return 0;
}

/* label of periodic attractor `name` in set, or -1 */
static int periodic_index(const struct attr_set *set, const char *name)
{
    int k = attr_by_label(set, name);
    return k >= 0 && set->a[k].kind == ATTR_PERIODIC ? k : -1;
}

static void json_by_label(FILE *f, const struct attr_set *set, const double *x, int with_ab)
{
    /* every periodic attractor by label; "A" and "B" always present */
    fputc('{', f);
    int first = 1;
    const char *must[2] = {"A", "B"};
    for (int m = 0; m < 2 && with_ab; m++)
        if (periodic_index(set, must[m]) < 0) {
            fprintf(f, "%s\"%s\":null", first ? "" : ",", must[m]);
            first = 0;
        }
    for (int i = 0; i < set->n; i++) {
        if (set->a[i].kind != ATTR_PERIODIC)
            continue;
        fprintf(f, "%s", first ? "" : ",");
        cli_json_string(f, set->a[i].label);
        fputc(':', f);
        cli_json_double(f, x[i]);
        first = 0;
    }
    fputc('}', f);
}

static void fmt_g(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.6g", x);
}

int cli_hop_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"seeds", required_argument, 0, OPT_SEEDS},
        {"impacts", required_argument, 0, OPT_IMPACTS},
        {"start", required_argument, 0, OPT_START},
        {"threads", required_argument, 0, OPT_THREADS},
        {"tol", required_argument, 0, OPT_TOL},
        {"confirm", required_argument, 0, OPT_CONFIRM},
        {"json", no_argument, 0, OPT_JSON},
        {"quiet", no_argument, 0, OPT_QUIET},
        {"no-lyapunov", no_argument, 0, OPT_NO_LYAP},
        {"rare", no_argument, 0, OPT_RARE},
        {"help", no_argument, 0, OPT_HELP},
        {0, 0, 0, 0},
    };
    struct cli_common c;
    cli_common_defaults(&c);
    struct hopsweep_config cfg;
    hopsweep_default_config(&cfg);
    const char *sigma_arg = DEFAULT_SIGMA;
    char start[12] = "A";
    int json = 0, quiet = 0, rare = 0;
    double *rare_rows = 0;
    long long ll;
    int opt;
    while ((opt = getopt_long(argc, argv, "h", longopts, 0)) != -1) {
        switch (opt) {
        case CLI_OPT_SIGMA:      /* a list or a range here, not the common scalar */
            sigma_arg = optarg;
            continue;
        case OPT_SEEDS:
            if (cli_parse_count(CMD, "seeds", optarg, 1, HOPSWEEP_MAX_SEEDS, &ll))
                return 2;
            cfg.seeds = (int)ll;
            continue;
        case OPT_IMPACTS:
            if (cli_parse_count(CMD, "impacts", optarg, 1, 10000000000LL, &ll))
                return 2;
            cfg.impacts = (uint64_t)ll;
            continue;
        case OPT_START:
            if (!strcmp(optarg, "IC") || !strcmp(optarg, "ic")) {
                start[0] = 0;
            } else {
                size_t len = strlen(optarg);
                int ok = len >= 1 && len <= 2;
                for (size_t i = 0; i < len; i++)
                    ok = ok && optarg[i] >= 'A' && optarg[i] <= 'Z';
                if (!ok)
                    return cli_bad(CMD, "--start '%s': not an attractor label or IC (allowed: A, "
                                   "B, ... or IC)", optarg);
                snprintf(start, sizeof start, "%s", optarg);
            }
            continue;
        case OPT_THREADS:
            if (cli_parse_count(CMD, "threads", optarg, 0, 256, &ll))
                return 2;
            cfg.threads = (int)ll;
            continue;
        case OPT_TOL:
            if (cli_parse_double(CMD, "tol", optarg, 0, 1, 1, 0, "0 < tol <= 1", &cfg.rule.tol))
                return 2;
            continue;
        case OPT_CONFIRM:
            if (cli_parse_count(CMD, "confirm", optarg, 1, 1000000, &ll))
                return 2;
            cfg.rule.confirm = (int)ll;
            continue;
        case OPT_JSON:
            json = 1;
            continue;
        case OPT_QUIET:
            quiet = 1;
            continue;
        case OPT_NO_LYAP:
            cfg.lyapunov = 0;
            continue;
        case OPT_RARE:
            rare = 1;
            continue;
        case 'h':
        case OPT_HELP:
            usage(stdout);
            return 0;
        case '?':
        case ':':
            return cli_unknown_option(CMD, argc, argv);
        default:
            break;
        }
        int rc = cli_common_option(CMD, &c, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 0)
            return cli_unknown_option(CMD, argc, argv);
    }
    if (optind < argc)
        return cli_stray_argument(CMD, argv[optind]);
    double *sig = 0;
    int nsig = 0;
    if (parse_sigma(sigma_arg, &sig, &nsig))
        return 2;
    long long nruns = (long long)nsig * cfg.seeds;
    if (nruns > HOPSWEEP_MAX_RUNS || (double)nruns * (double)cfg.impacts > HOPSWEEP_MAX_WORK) {
        free(sig);
        return cli_bad(CMD, "--seeds %d x --impacts %llu x %d sigma values: too much work "
                       "(allowed: at most %d runs and %.0e impacts in all)", cfg.seeds,
                       (unsigned long long)cfg.impacts, nsig, HOPSWEEP_MAX_RUNS,
                       HOPSWEEP_MAX_WORK);
    }
    cfg.p = c.p;
    cfg.seed = c.seed;
    cfg.s0 = c.s0;
    cfg.v0 = c.v0;
    cfg.tau0 = c.tau0;
    cfg.sigma = sig;
    cfg.nsigma = nsig;
    cfg.start = start[0] ? start : 0;
    char err[256];
    struct hopsweep *hs = hopsweep_create(&cfg, 0, err, sizeof err);
    if (!hs) {
        free(sig);
        if (cfg.start && strstr(err, "no periodic attractor"))
            return cli_bad(CMD, "--start %s: %s", start, err);
        return cli_bad(CMD, "%s", err);
    }
    const struct attr_set *set = hopsweep_attrs(hs);
    int nper = 0;
    for (int i = 0; i < set->n; i++)
        nper += set->a[i].kind == ATTR_PERIODIC;
    {
        char list[160] = "";
        size_t k = 0;
        for (int i = 0; i < set->n && k + 20 < sizeof list; i++)
            k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", k ? ", " : "",
                                  set->a[i].label);
        fprintf(stderr, "rattle hop: attractors at alpha %g: %s; rule: tol %g, confirm/leave "
                "after %d impacts; start %s\n", c.p.alpha, set->n ? list : "none",
                cfg.rule.tol, cfg.rule.confirm, start[0] ? start : "IC");
        if (nper == 0)
            fprintf(stderr, "rattle hop: note: no periodic attractor at alpha %g (found: %s): "
                    "every impact counts as transient and no hop is possible\n", c.p.alpha,
                    set->n ? list : "none");
        else if (nper == 1)
            fprintf(stderr, "rattle hop: note: only one periodic attractor at alpha %g (%s): "
                    "no hop is possible; residence and transient times are still measured\n",
                    c.p.alpha, list);
        else if (periodic_index(set, "A") < 0 || periodic_index(set, "B") < 0)
            fprintf(stderr, "rattle hop: note: %s at alpha %g; hops are counted between the "
                    "%d periodic attractors that exist (%s)\n",
                    periodic_index(set, "A") < 0 ? "no attractor A" : "no attractor B",
                    c.p.alpha, nper, list);
        double mt = hop_max_tol(set);
        if (cfg.rule.tol >= mt)
            fprintf(stderr, "rattle hop: warning: tol %g is not below half the smallest "
                    "distance between attractors (%.3g): labels may be ambiguous\n",
                    cfg.rule.tol, mt);
    }
    struct jobs_cli_progress prog;
    jobs_cli_progress_init(&prog, "hop", quiet);
    struct job_sink sink = {jobs_cli_progress_report, &prog};
    int rc = hopsweep_run(hs, &sink, 0);
    jobs_cli_progress_done(&prog);
    if (rc != 0) {
        hopsweep_destroy(hs);
        free(sig);
        fprintf(stderr, "rattle hop: the sweep did not finish\n");
        return 1;
    }
    struct hopsweep_point *pt = xcalloc((size_t)nsig, sizeof *pt);
    int failed = 0;
    for (int j = 0; j < nsig; j++) {
        hopsweep_point(hs, j, &pt[j]);
        failed += pt[j].failed;
    }
    double onset = hopsweep_onset(hs);
    if (rare)
        rare_rows = cli_hop_rare(set, &c.p, sig, nsig, cfg.rule.tol, cfg.rule.confirm, c.seed,
                                 cfg.threads, quiet);
    uint64_t total = cfg.impacts * (uint64_t)cfg.seeds;
    double upper0 = hop_poisson_upper95(0) / (double)total;
    int ia = periodic_index(set, "A"), ib = periodic_index(set, "B");
    /* the onset statement: sigma values below the onset all saw no hop */
    double below_max = (double)NAN;
    int nbelow = 0, quiet_above = 0;
    for (int j = 0; j < nsig; j++) {
        if (isfinite(onset) && sig[j] < onset) {
            nbelow++;
            if (!(sig[j] <= below_max))
                below_max = sig[j];
        }
        if (isfinite(onset) && sig[j] > onset && pt[j].st.hops == 0)
            quiet_above++;
    }
    char statement[320];
    double smax = sig[0], smin = sig[0];
    for (int j = 1; j < nsig; j++) {
        smax = sig[j] > smax ? sig[j] : smax;
        smin = sig[j] < smin ? sig[j] : smin;
    }
    if (!isfinite(onset))
        snprintf(statement, sizeof statement,
                 "no hop at any sigma up to %g in %llu impacts each; rate < %.2g per impact, 95%%",
                 smax, (unsigned long long)total, upper0);
    else if (nbelow == 0)
        snprintf(statement, sizeof statement,
                 "hops already at the smallest sigma tried (%g): the onset is below the range", smin);
    else
        snprintf(statement, sizeof statement,
                 "no hop below sigma = %g in %llu impacts (at each of %d sigma values up to %g); "
                 "rate < %.2g per impact, 95%%", onset, (unsigned long long)total, nbelow,
                 below_max, upper0);
    if (json) {
        printf("{\"params\":{\"alpha\":");
        cli_json_double(stdout, c.p.alpha);
        printf(",\"beta\":");
        cli_json_double(stdout, c.p.beta);
        printf(",\"gamma\":");
        cli_json_double(stdout, c.p.gamma);
        printf(",\"r\":");
        cli_json_double(stdout, c.p.r);
        printf(",\"sigma\":[");
        for (int j = 0; j < nsig; j++) {
            if (j)
                putchar(',');
            cli_json_double(stdout, sig[j]);
        }
        printf("],\"seed\":%llu,\"seeds\":%d,\"impacts\":%llu,\"start\":",
               (unsigned long long)c.seed, cfg.seeds, (unsigned long long)cfg.impacts);
        cli_json_string(stdout, start[0] ? start : "IC");
        printf(",\"s0\":");
        cli_json_double(stdout, c.s0);
        printf(",\"v0\":");
        cli_json_double(stdout, c.v0);
        printf(",\"tau0\":");
        cli_json_double(stdout, c.tau0);
        printf(",\"tol\":");
        cli_json_double(stdout, cfg.rule.tol);
        printf(",\"confirm\":%d,\"attractors\":[", cfg.rule.confirm);
        for (int i = 0; i < set->n; i++) {
            if (i)
                putchar(',');
            cli_json_string(stdout, set->a[i].label);
        }
        printf("]},\"runs\":[");
        for (int j = 0; j < nsig; j++) {
            const struct hop_stats *s = &pt[j].st;
            double cnt[HOP_MAX_ATTR];
            for (int i = 0; i < HOP_MAX_ATTR; i++)
                cnt[i] = (double)s->residences[i];
            printf("%s{\"sigma\":", j ? "," : "");
            cli_json_double(stdout, sig[j]);
            printf(",\"seeds\":%d,\"impacts\":%llu,\"hops\":%llu,\"hop_rate\":", pt[j].seeds_done,
                   (unsigned long long)cfg.impacts, (unsigned long long)s->hops);
            cli_json_double(stdout, s->hop_rate);
            printf(",\"hop_rate_upper95\":");
            cli_json_double(stdout, s->hop_rate_upper95);
            printf(",\"residence_mean\":");
            json_by_label(stdout, set, s->residence_mean, 1);
            printf(",\"residence_err\":");
            json_by_label(stdout, set, s->residence_err, 1);
            printf(",\"residences\":");
            json_by_label(stdout, set, cnt, 1);
            printf(",\"time_fraction\":{");
            int first = 1;
            const char *must[2] = {"A", "B"};
            for (int m = 0; m < 2; m++)
                if (periodic_index(set, must[m]) < 0) {
                    printf("%s\"%s\":0", first ? "" : ",", must[m]);
                    first = 0;
                }
            for (int i = 0; i < set->n; i++) {
                if (set->a[i].kind != ATTR_PERIODIC)
                    continue;
                printf("%s", first ? "" : ",");
                cli_json_string(stdout, set->a[i].label);
                putchar(':');
                cli_json_double(stdout, s->time_fraction[i]);
                first = 0;
            }
            printf("%s\"transient\":", first ? "" : ",");
            cli_json_double(stdout, s->transient_fraction);
            printf("},\"lyapunov_max\":");
            cli_json_double(stdout, pt[j].lyapunov_mean);
            printf(",\"lyapunov_err\":");
            cli_json_double(stdout, pt[j].lyapunov_err);
            printf(",\"failed\":%d", pt[j].failed);
            if (rare_rows)
                cli_hop_rare_json(stdout, set, rare_rows + 3 * j * set->n);
            putchar('}');
        }
        printf("],\"onset_sigma\":");
        cli_json_double(stdout, onset);
        printf(",\"onset_statement\":");
        cli_json_string(stdout, statement);
        printf("}\n");
    } else {
        printf("sigma,seeds,impacts,hops,hop_rate,hop_rate_upper95,residences_A,residence_mean_A,"
               "residence_err_A,residences_B,residence_mean_B,residence_err_B,time_A,time_B,"
               "time_transient,lyapunov_max,lyapunov_err");
        if (rare_rows)
            cli_hop_rare_csv_header(stdout, set);
        putchar('\n');
        for (int j = 0; j < nsig; j++) {
            const struct hop_stats *s = &pt[j].st;
            printf("%.6g,%d,%llu,%llu,", sig[j], pt[j].seeds_done,
                   (unsigned long long)cfg.impacts, (unsigned long long)s->hops);
            fmt_g(stdout, s->hop_rate);
            putchar(',');
            fmt_g(stdout, s->hop_rate_upper95);
            for (int m = 0; m < 2; m++) {
                int k = m == 0 ? ia : ib;
                if (k < 0) {
                    printf(",0,,");
                    continue;
                }
                printf(",%llu,", (unsigned long long)s->residences[k]);
                fmt_g(stdout, s->residence_mean[k]);
                putchar(',');
                fmt_g(stdout, s->residence_err[k]);
            }
            putchar(',');
            fmt_g(stdout, ia >= 0 ? s->time_fraction[ia] : 0.0);
            putchar(',');
            fmt_g(stdout, ib >= 0 ? s->time_fraction[ib] : 0.0);
            putchar(',');
            fmt_g(stdout, s->transient_fraction);
            putchar(',');
            fmt_g(stdout, pt[j].lyapunov_mean);
            putchar(',');
            fmt_g(stdout, pt[j].lyapunov_err);
            if (rare_rows)
                cli_hop_rare_csv(stdout, set, rare_rows + 3 * j * set->n);
            putchar('\n');
        }
        for (int j = 0; j < nsig; j++)
            if (pt[j].st.hops == 0)
                fprintf(stderr, "rattle hop: sigma %g: no hop in %llu impacts (%d seeds x %llu); "
                        "hop rate < %.2g per impact (95%%, rule of three)\n", sig[j],
                        (unsigned long long)pt[j].st.impacts, pt[j].seeds_done,
                        (unsigned long long)cfg.impacts, pt[j].st.hop_rate_upper95);
        fprintf(stderr, "rattle hop: %s\n", statement);
        if (quiet_above)
            fprintf(stderr, "rattle hop: note: %d sigma value(s) above the onset saw no hop "
                    "either: the budget is short for those rates\n", quiet_above);
    }
    if (failed)
        fprintf(stderr, "rattle hop: warning: %d run(s) ended early (the orbit stalled or "
                "stuck); their statistics cover the impacts before\n", failed);
    fflush(stdout);
    free(pt);
    free(sig);
    free(rare_rows);
    hopsweep_destroy(hs);
    return ferror(stdout) ? 1 : 0;
}
