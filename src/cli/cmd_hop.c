/* cmd_hop.c: `rattle hop`, basin-hopping statistics against sigma
 * (hopsweep.h for the job, hop.h for the residence rule).
 *
 * Output: a CSV table, one row per sigma pooled over the seeds, or one JSON
 * object (--json).  Messages on stderr: the rule used, what a run without
 * hops proves (rule of three) and the onset statement. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hop.h"
#include "hopsweep.h"
#include "cli_progress.h"
#include "jobs.h"
#include "xalloc.h"

#define CMD "hop"
#define SIGMA_ALLOWED "a list like 0.005,0.008 or a log range LO:HI:COUNT, 0 <= sigma < 1"

struct hop_args {
    struct cli_common c;
    const char *sigma, *start;
    long long seeds, impacts, threads, confirm;
    double tol;
    int json, quiet, no_lyapunov, rare;
};

static int parse_start(const char *cmd, const char *arg, void *dst)
{
    if (strcmp(arg, "IC") && strcmp(arg, "ic")) {
        size_t len = strlen(arg);
        int ok = len >= 1 && len <= 2;
        for (size_t i = 0; i < len; i++)
            ok = ok && arg[i] >= 'A' && arg[i] <= 'Z';
        if (!ok)
            return cli_bad(cmd, "--start '%s': not an attractor label or IC (allowed: A, "
                           "B, ... or IC)", arg);
    }
    *(const char **)dst = arg;
    return 0;
}

#define A(f) offsetof(struct hop_args, f)
static const struct cli_opt opts[] = {
    {"sigma", CLI_STRING, A(sigma), "LIST|RANGE", "0.003:0.04:8",
     "sigma values: 0.005,0.008 or LO:HI:COUNT log spaced", .allowed = SIGMA_ALLOWED},
    {"seeds", CLI_COUNT, A(seeds), "K", "5", "runs per sigma", .lo = 1, .hi = HOPSWEEP_MAX_SEEDS},
    {"impacts", CLI_COUNT, A(impacts), "N", "50000", "impacts per run", .lo = 1, .hi = 1e10},
    {"start", CLI_CUSTOM, A(start), "WHERE", "A",
     "A, B (an attractor's cycle point) or IC (--s0 --v0 --tau0)", .allowed = "A, B, ... or IC",
     .parse = parse_start},
    CLI_OPT_THREADS(A(threads)),
    {"tol", CLI_REAL, A(tol), "T", "0.1", "proximity tolerance in v and phase", .lo = 0, .hi = 1,
     .flags = CLI_LO_OPEN, .allowed = "0 < tol <= 1"},
    {"confirm", CLI_COUNT, A(confirm), "K", "10",
     "consecutive labelled impacts that confirm a stay, and unlabelled ones that end it",
     .lo = 1, .hi = 1e6},
    {"no-lyapunov", CLI_FLAG, A(no_lyapunov), 0, 0, "skip the largest Lyapunov exponent (faster)", .flags = 0},
    {"rare", CLI_FLAG, A(rare), 0, 0,
     "also the escape rate per impact of each attractor, by adaptive multilevel splitting",
     .flags = 0},
    {"json", CLI_FLAG, A(json), 0, 0, "one JSON object instead of the CSV table", .flags = 0},
    CLI_OPT_QUIET(A(quiet)),
    {0},
};
#undef A

const struct cli_command cli_cmd_hop = {
    .name = "hop",
    .summary = "basin-hopping statistics against sigma",
    .synopsis = "[options]",
    .description =
        "Basin-hopping statistics against the noise level sigma: runs = sigma values x\n"
        "seeds, each an independent noisy orbit (rng stream = seed index), labelled\n"
        "impact by impact against the noiseless attractors (A, B, ...).\n",
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct hop_args, c),
    .size = sizeof(struct hop_args),
    .notes =
        "A stay on X: K consecutive impacts within T of X's cycle; it ends after K\n"
        "impacts away.  A hop: a stay on an attractor other than the previous stay's.\n"
        "Residence: from the first stay on X after a hop to the last before the next.\n"
        "onset_sigma: the smallest sigma with a hop within the budget; with no hop in\n"
        "N impacts the hop rate is below 3/N (95%).\n"
        "--rare: also the escape rate per impact on X of leaving X for the other\n"
        "attractor, by adaptive multilevel splitting, with its 95% interval (JSON\n"
        "escape_rate, escape_rate_ci; CSV columns escape_rate_X, escape_rate_X_lo,\n"
        "escape_rate_X_hi).\n",
    .examples = "  rattle hop --sigma 0.003:0.04:12 --seeds 5 --impacts 50000\n"
                "  rattle hop --sigma 0.005,0.008 --json\n",
    .main = cli_hop_main,
};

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

/* Everything the outputs need after the sweep. */
struct hop_result {
    const struct cli_common *c;
    const struct hopsweep_config *cfg;
    const struct attr_set *set;
    const double *sig;
    int nsig;
    const char *start;           /* "A", "B", ... or "IC" */
    struct hopsweep_point *pt;   /* nsig points */
    double onset;
    int quiet_above;             /* sigma values above the onset without a hop */
    double *rare;                /* --rare: 3 set->n doubles per sigma (cli_hop_rare), or NULL */
    char statement[320];
};

/* The rule and the attractors found, and what they allow, on stderr. */
static void report_attractors(const struct cli_common *c, const struct hopsweep_config *cfg,
                              const struct attr_set *set, const char *start)
{
    int nper = 0;
    for (int i = 0; i < set->n; i++)
        nper += set->a[i].kind == ATTR_PERIODIC;
    char list[160] = "";
    size_t k = 0;
    for (int i = 0; i < set->n && k + 20 < sizeof list; i++)
        k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", k ? ", " : "", set->a[i].label);
    fprintf(stderr, "rattle hop: attractors at alpha %g: %s; rule: tol %g, confirm/leave "
            "after %d impacts; start %s\n", c->p.alpha, set->n ? list : "none",
            cfg->rule.tol, cfg->rule.confirm, start);
    if (nper == 0)
        fprintf(stderr, "rattle hop: note: no periodic attractor at alpha %g (found: %s): "
                "every impact counts as transient and no hop is possible\n", c->p.alpha,
                set->n ? list : "none");
    else if (nper == 1)
        fprintf(stderr, "rattle hop: note: only one periodic attractor at alpha %g (%s): "
                "no hop is possible; residence and transient times are still measured\n",
                c->p.alpha, list);
    else if (periodic_index(set, "A") < 0 || periodic_index(set, "B") < 0)
        fprintf(stderr, "rattle hop: note: %s at alpha %g; hops are counted between the "
                "%d periodic attractors that exist (%s)\n",
                periodic_index(set, "A") < 0 ? "no attractor A" : "no attractor B",
                c->p.alpha, nper, list);
    double mt = hop_max_tol(set);
    if (cfg->rule.tol >= mt)
        fprintf(stderr, "rattle hop: warning: tol %g is not below half the smallest "
                "distance between attractors (%.3g): labels may be ambiguous\n",
                cfg->rule.tol, mt);
}

/* The onset statement: sigma values below the onset all saw no hop. */
static void onset_statement(struct hop_result *r)
{
    const double *sig = r->sig;
    int nsig = r->nsig;
    uint64_t total = r->cfg->impacts * (uint64_t)r->cfg->seeds;
    double upper0 = hop_poisson_upper95(0) / (double)total;
    double below_max = (double)NAN, onset = r->onset;
    int nbelow = 0;
    r->quiet_above = 0;
    for (int j = 0; j < nsig; j++) {
        if (isfinite(onset) && sig[j] < onset) {
            nbelow++;
            if (!(sig[j] <= below_max))
                below_max = sig[j];
        }
        if (isfinite(onset) && sig[j] > onset && r->pt[j].st.hops == 0)
            r->quiet_above++;
    }
    double smax = sig[0], smin = sig[0];
    for (int j = 1; j < nsig; j++) {
        smax = sig[j] > smax ? sig[j] : smax;
        smin = sig[j] < smin ? sig[j] : smin;
    }
    if (!isfinite(onset))
        snprintf(r->statement, sizeof r->statement,
                 "no hop at any sigma up to %g in %llu impacts each; rate < %.2g per impact, 95%%",
                 smax, (unsigned long long)total, upper0);
    else if (nbelow == 0)
        snprintf(r->statement, sizeof r->statement,
                 "hops already at the smallest sigma tried (%g): the onset is below the range", smin);
    else
        snprintf(r->statement, sizeof r->statement,
                 "no hop below sigma = %g in %llu impacts (at each of %d sigma values up to %g); "
                 "rate < %.2g per impact, 95%%", onset, (unsigned long long)total, nbelow,
                 below_max, upper0);
}

static void json_params(FILE *f, const struct hop_result *r)
{
    const struct cli_common *c = r->c;
    fputs("{\"params\":{", f);
    cli_json_model(f, &c->p);
    fputs(",\"sigma\":[", f);
    for (int j = 0; j < r->nsig; j++) {
        if (j)
            fputc(',', f);
        cli_json_double(f, r->sig[j]);
    }
    fprintf(f, "],\"seed\":%llu,\"seeds\":%d,\"impacts\":%llu,\"start\":",
            (unsigned long long)c->seed, r->cfg->seeds, (unsigned long long)r->cfg->impacts);
    cli_json_string(f, r->start);
    fputs(",\"s0\":", f);
    cli_json_double(f, c->s0);
    fputs(",\"v0\":", f);
    cli_json_double(f, c->v0);
    fputs(",\"tau0\":", f);
    cli_json_double(f, c->tau0);
    fputs(",\"tol\":", f);
    cli_json_double(f, r->cfg->rule.tol);
    fprintf(f, ",\"confirm\":%d,\"attractors\":[", r->cfg->rule.confirm);
    for (int i = 0; i < r->set->n; i++) {
        if (i)
            fputc(',', f);
        cli_json_string(f, r->set->a[i].label);
    }
    fputs("]}", f);
}

static void json_run(FILE *f, const struct hop_result *r, int j)
{
    const struct attr_set *set = r->set;
    const struct hop_stats *s = &r->pt[j].st;
    double cnt[HOP_MAX_ATTR];
    for (int i = 0; i < HOP_MAX_ATTR; i++)
        cnt[i] = (double)s->residences[i];
    fprintf(f, "%s{\"sigma\":", j ? "," : "");
    cli_json_double(f, r->sig[j]);
    fprintf(f, ",\"seeds\":%d,\"impacts\":%llu,\"hops\":%llu,\"hop_rate\":", r->pt[j].seeds_done,
            (unsigned long long)r->cfg->impacts, (unsigned long long)s->hops);
    cli_json_double(f, s->hop_rate);
    fputs(",\"hop_rate_upper95\":", f);
    cli_json_double(f, s->hop_rate_upper95);
    fputs(",\"residence_mean\":", f);
    json_by_label(f, set, s->residence_mean, 1);
    fputs(",\"residence_err\":", f);
    json_by_label(f, set, s->residence_err, 1);
    fputs(",\"residences\":", f);
    json_by_label(f, set, cnt, 1);
    fputs(",\"time_fraction\":{", f);
    int first = 1;
    const char *must[2] = {"A", "B"};
    for (int m = 0; m < 2; m++)
        if (periodic_index(set, must[m]) < 0) {
            fprintf(f, "%s\"%s\":0", first ? "" : ",", must[m]);
            first = 0;
        }
    for (int i = 0; i < set->n; i++) {
        if (set->a[i].kind != ATTR_PERIODIC)
            continue;
        fputs(first ? "" : ",", f);
        cli_json_string(f, set->a[i].label);
        fputc(':', f);
        cli_json_double(f, s->time_fraction[i]);
        first = 0;
    }
    fprintf(f, "%s\"transient\":", first ? "" : ",");
    cli_json_double(f, s->transient_fraction);
    fputs("},\"lyapunov_max\":", f);
    cli_json_double(f, r->pt[j].lyapunov_mean);
    fputs(",\"lyapunov_err\":", f);
    cli_json_double(f, r->pt[j].lyapunov_err);
    fprintf(f, ",\"failed\":%d", r->pt[j].failed);
    if (r->rare)
        cli_hop_rare_json(f, r->set, r->rare + 3 * j * r->set->n);
    fputc('}', f);
}

static void print_json(FILE *f, const struct hop_result *r)
{
    json_params(f, r);
    fputs(",\"runs\":[", f);
    for (int j = 0; j < r->nsig; j++)
        json_run(f, r, j);
    fputs("],\"onset_sigma\":", f);
    cli_json_double(f, r->onset);
    fputs(",\"onset_statement\":", f);
    cli_json_string(f, r->statement);
    fputs("}\n", f);
}

/* The CSV table on f, then the rule-of-three lines and the onset on stderr. */
static void print_csv(FILE *f, const struct hop_result *r)
{
    const struct attr_set *set = r->set;
    int ia = periodic_index(set, "A"), ib = periodic_index(set, "B");
    fputs("sigma,seeds,impacts,hops,hop_rate,hop_rate_upper95,residences_A,residence_mean_A,"
          "residence_err_A,residences_B,residence_mean_B,residence_err_B,time_A,time_B,"
          "time_transient,lyapunov_max,lyapunov_err", f);
    if (r->rare)
        cli_hop_rare_csv_header(f, set);
    fputc('\n', f);
    for (int j = 0; j < r->nsig; j++) {
        const struct hop_stats *s = &r->pt[j].st;
        fprintf(f, "%.6g,%d,%llu,%llu,", r->sig[j], r->pt[j].seeds_done,
                (unsigned long long)r->cfg->impacts, (unsigned long long)s->hops);
        fmt_g(f, s->hop_rate);
        fputc(',', f);
        fmt_g(f, s->hop_rate_upper95);
        for (int m = 0; m < 2; m++) {
            int k = m == 0 ? ia : ib;
            if (k < 0) {
                fputs(",0,,", f);
                continue;
            }
            fprintf(f, ",%llu,", (unsigned long long)s->residences[k]);
            fmt_g(f, s->residence_mean[k]);
            fputc(',', f);
            fmt_g(f, s->residence_err[k]);
        }
        fputc(',', f);
        fmt_g(f, ia >= 0 ? s->time_fraction[ia] : 0.0);
        fputc(',', f);
        fmt_g(f, ib >= 0 ? s->time_fraction[ib] : 0.0);
        fputc(',', f);
        fmt_g(f, s->transient_fraction);
        fputc(',', f);
        fmt_g(f, r->pt[j].lyapunov_mean);
        fputc(',', f);
        fmt_g(f, r->pt[j].lyapunov_err);
        if (r->rare)
            cli_hop_rare_csv(f, set, r->rare + 3 * j * set->n);
        fputc('\n', f);
    }
    for (int j = 0; j < r->nsig; j++)
        if (r->pt[j].st.hops == 0)
            fprintf(stderr, "rattle hop: sigma %g: no hop in %llu impacts (%d seeds x %llu); "
                    "hop rate < %.2g per impact (95%%, rule of three)\n", r->sig[j],
                    (unsigned long long)r->pt[j].st.impacts, r->pt[j].seeds_done,
                    (unsigned long long)r->cfg->impacts, r->pt[j].st.hop_rate_upper95);
    fprintf(stderr, "rattle hop: %s\n", r->statement);
    if (r->quiet_above)
        fprintf(stderr, "rattle hop: note: %d sigma value(s) above the onset saw no hop "
                "either: the budget is short for those rates\n", r->quiet_above);
}

/* The sweep configuration from the arguments: 0, or 2 after the message
 * (*sig then freed). */
static int make_config(const struct hop_args *a, struct hopsweep_config *cfg, double **sig,
                       int *nsig)
{
    hopsweep_default_config(cfg);
    cfg->seeds = (int)a->seeds;
    cfg->impacts = (uint64_t)a->impacts;
    cfg->threads = (int)a->threads;
    cfg->rule.tol = a->tol;
    cfg->rule.confirm = (int)a->confirm;
    cfg->lyapunov = !a->no_lyapunov;
    if (parse_sigma(a->sigma, sig, nsig))
        return 2;
    long long nruns = (long long)*nsig * cfg->seeds;
    if (nruns > HOPSWEEP_MAX_RUNS || (double)nruns * (double)cfg->impacts > HOPSWEEP_MAX_WORK) {
        free(*sig);
        return cli_bad(CMD, "--seeds %d x --impacts %llu x %d sigma values: too much work "
                       "(allowed: at most %d runs and %.0e impacts in all)", cfg->seeds,
                       (unsigned long long)cfg->impacts, *nsig, HOPSWEEP_MAX_RUNS,
                       HOPSWEEP_MAX_WORK);
    }
    cfg->p = a->c.p;
    cfg->seed = a->c.seed;
    cfg->s0 = a->c.s0;
    cfg->v0 = a->c.v0;
    cfg->tau0 = a->c.tau0;
    cfg->sigma = *sig;
    cfg->nsigma = *nsig;
    int ic = !strcmp(a->start, "IC") || !strcmp(a->start, "ic");
    cfg->start = ic ? 0 : a->start;
    return 0;
}

int cli_hop_main(int argc, char **argv)
{
    struct hop_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_hop, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct hopsweep_config cfg;
    double *sig = 0;
    int nsig = 0;
    if (make_config(&a, &cfg, &sig, &nsig))
        return 2;
    const char *start = cfg.start ? cfg.start : "IC";
    char err[256];
    struct hopsweep *hs = hopsweep_create(&cfg, 0, err, sizeof err);
    if (!hs) {
        free(sig);
        if (cfg.start && strstr(err, "no periodic attractor")) {
            if (cli_given(&cli_cmd_hop, &pr, "start"))
                return cli_bad(CMD, "--start %s: %s", start, err);
            return cli_bad(CMD, "the default start %s: %s (allowed: --start IC or another "
                           "label)", start, err);
        }
        return cli_bad(CMD, "%s", err);
    }
    const struct attr_set *set = hopsweep_attrs(hs);
    report_attractors(&a.c, &cfg, set, start);
    struct cli_progress prog;
    cli_progress_init(&prog, "hop", a.quiet);
    struct job_sink sink = {cli_progress_report, &prog};
    int rc = hopsweep_run(hs, &sink, 0);
    cli_progress_done(&prog);
    if (rc != 0) {
        hopsweep_destroy(hs);
        free(sig);
        fprintf(stderr, "rattle hop: the sweep did not finish\n");
        return 1;
    }
    struct hop_result r = {.c = &a.c, .cfg = &cfg, .set = set, .sig = sig, .nsig = nsig,
                           .start = start};
    r.pt = xcalloc((size_t)nsig, sizeof *r.pt);
    int failed = 0;
    for (int j = 0; j < nsig; j++) {
        hopsweep_point(hs, j, &r.pt[j]);
        failed += r.pt[j].failed;
    }
    r.onset = hopsweep_onset(hs);
    if (a.rare)
        r.rare = cli_hop_rare(set, &a.c.p, sig, nsig, cfg.rule.tol, cfg.rule.confirm, a.c.seed,
                              cfg.threads, a.quiet);
    onset_statement(&r);
    if (a.json)
        print_json(stdout, &r);
    else
        print_csv(stdout, &r);
    if (failed)
        fprintf(stderr, "rattle hop: warning: %d run(s) ended early (the orbit stalled or "
                "stuck); their statistics cover the impacts before\n", failed);
    free(r.pt);
    free(r.rare);
    free(sig);
    hopsweep_destroy(hs);
    return cli_finish(CMD, 0);
}
