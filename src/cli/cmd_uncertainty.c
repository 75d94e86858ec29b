/* cmd_uncertainty.c: `rattle uncertainty`, the uncertainty exponent of the
 * basin boundary (Grebogi et al. 1983); the job is src/jobs/uncertainty.c. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "basin.h"
#include "basin_files.h"
#include "cli.h"
#include "cli_progress.h"
#include "jobs.h"
#include "outfile.h"
#include "uncertainty.h"
#include "xalloc.h"

static const char *const CMD = "uncertainty";

struct unc_args {
    struct cli_common c;
    long long samples, eps_count, bootstrap, max_impacts, attr_samples, threads;
    double eps_min, eps_max, v0[2], tau0[2];
    const char *csv;
    int json, quiet;
};

#define A(f) offsetof(struct unc_args, f)
static const struct cli_opt opts[] = {
    {"samples", CLI_COUNT, A(samples), "N", "3000", "initial conditions", .lo = 1,
     .hi = UNC_MAX_SAMPLES},
    {"eps-min", CLI_REAL, A(eps_min), "E", "1e-10", "smallest eps", .lo = 0, .hi = 1,
     .flags = CLI_LO_OPEN, .allowed = "0 < eps-min <= 1"},
    {"eps-max", CLI_REAL, A(eps_max), "E", "1e-2", "largest eps", .lo = 0, .hi = 1,
     .flags = CLI_LO_OPEN, .allowed = "0 < eps-max <= 1"},
    {"eps-count", CLI_COUNT, A(eps_count), "K", "12", "eps values, log-spaced, ends included",
     .lo = 1, .hi = UNC_MAX_EPS},
    {"bootstrap", CLI_COUNT, A(bootstrap), "B", "200", "bootstrap resamples, 0 = none", .lo = 0,
     .hi = 100000},
    {"v0", CLI_RANGE, A(v0), "LO:HI", "-3:3", "sampling range of v0", .hi = 1e6},
    {"tau0", CLI_RANGE, A(tau0), "LO:HI", "0:6.283185307179586", "sampling range of tau0",
     .hi = 1e9},
    {"max-impacts", CLI_COUNT, A(max_impacts), "N", "20000", "budget per classification",
     .lo = 1, .hi = BASIN_MAX_IMPACTS},
    {"attr-samples", CLI_COUNT, A(attr_samples), "N", "400", "samples of the attractor search",
     .lo = 1, .hi = BASIN_MAX_ATTR_SAMPLES},
    {"csv", CLI_OUTPUT, A(csv), "FILE", 0, "the table eps,fraction,uncertain,samples (- for stdout)", .flags = 0},
    {"json", CLI_FLAG, A(json), 0, 0, "the summary on stdout instead of the table", .flags = 0},
    CLI_OPT_THREADS(A(threads)),
    CLI_OPT_QUIET(A(quiet)),
    {0},
};
#undef A

const struct cli_command cli_cmd_uncertainty = {
    .name = "uncertainty",
    .summary = "uncertainty exponent of the basin boundary",
    .synopsis = "[options]",
    .description =
        "Final-state sensitivity (Grebogi, McDonald, Ott & Yorke 1983): N random\n"
        "initial conditions on the section s = s0; each is classified (attractor\n"
        "search at the same parameters first), and so are its copies at v0 - eps and\n"
        "v0 + eps for log-spaced eps; it is uncertain at eps when the three do not end\n"
        "on the same attractor.  f(eps) = uncertain fraction; the least-squares slope\n"
        "of ln f against ln eps (eps with f = 0 left out) is the uncertainty exponent,\n"
        "with its fit error and a bootstrap error over the initial conditions.\n"
        "Output: the table eps,fraction,uncertain,samples as CSV on stdout (or\n"
        "--csv FILE|-), and with --json the summary\n"
        "  {\"params\":{..},\"exponent\":..,\"stderr\":..,\"bootstrap_err\":..,\"eps\":[..],\n"
        "   \"fraction\":[..],\"samples\":N}\n"
        "on stdout instead (the CSV then only with --csv FILE).\n",
    .opts = opts,
    .common = CLI_COMMON_MODEL | CLI_C_SIGMA | CLI_C_SEED | CLI_C_S0,
    .common_off = offsetof(struct unc_args, c),
    .size = sizeof(struct unc_args),
    .notes = "--sigma must be 0; --seed seeds the samples, the bootstrap and the attractor\n"
             "search; --s0 is the section.\n",
    .examples = "  rattle uncertainty --samples 2000 --json\n",
    .main = cli_uncertainty_main,
};

static int write_csv(FILE *f, const struct unc_result *r)
{
    fputs("eps,fraction,uncertain,samples\n", f);
    for (int k = 0; k < r->eps_count; k++)
        fprintf(f, "%.17g,%.17g,%lld,%d\n", r->eps[k], r->fraction[k], r->uncertain[k],
                r->samples);
    return ferror(f) ? -1 : 0;
}

static void write_json(FILE *f, const struct unc_args *a, const struct unc_result *r)
{
    const struct cli_common *c = &a->c;
    fputs("{\"params\":{", f);
    cli_json_model(f, &c->p);
    fprintf(f, ",\"seed\":%llu,\"s0\":", (unsigned long long)c->seed);
    cli_json_double(f, c->s0);
    fputs(",\"v0\":[", f);
    cli_json_double(f, a->v0[0]);
    fputc(',', f);
    cli_json_double(f, a->v0[1]);
    fputs("],\"tau0\":[", f);
    cli_json_double(f, a->tau0[0]);
    fputc(',', f);
    cli_json_double(f, a->tau0[1]);
    fprintf(f, "],\"max_impacts\":%lld,\"attr_samples\":%lld,\"bootstrap\":%lld},",
            a->max_impacts, a->attr_samples, a->bootstrap);
    fputs("\"exponent\":", f);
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

/* The job's configuration; 0 or 2 after the message. */
static int make_config(const struct unc_args *a, struct unc_config *u)
{
    if (a->c.sigma != 0)
        return cli_bad(CMD, "--sigma: the basins are computed without noise (allowed: 0)");
    const char *why;
    if (model_params_check(&a->c.p, &why) != 0)
        return cli_bad(CMD, "bad parameters: %s", why);
    *u = unc_default_config();
    u->samples = (int)a->samples;
    u->eps_min = a->eps_min;
    u->eps_max = a->eps_max;
    u->eps_count = (int)a->eps_count;
    u->bootstrap = (int)a->bootstrap;
    u->v0_lo = a->v0[0];
    u->v0_hi = a->v0[1];
    u->tau0_lo = a->tau0[0];
    u->tau0_hi = a->tau0[1];
    u->seed = a->c.seed;
    if (u->eps_count > 1 && !(u->eps_max > u->eps_min))
        return cli_bad(CMD, "--eps-min %g --eps-max %g: empty or inverted range (allowed: eps-min < eps-max)",
                       u->eps_min, u->eps_max);
    if (unc_config_check(u, &why) != 0)
        return cli_bad(CMD, "bad configuration: %s", why);
    if (a->csv && a->json && strcmp(a->csv, "-") == 0)
        return cli_bad(CMD, "--csv - and --json both want stdout (choose one)");
    return 0;
}

static void cancel_job(void *ctx)
{
    unc_job_cancel(ctx);
}

/* The attractor search and the job: 0 with *res, 1 after a message, or
 * 128 + the signal that stopped it. */
static int compute(const struct unc_args *a, const struct unc_config *u, struct unc_result *res)
{
    struct attr_config acfg = attr_default_config();
    acfg.samples = (int)a->attr_samples;
    acfg.max_impacts = (int)a->max_impacts;
    acfg.s0 = a->c.s0;
    acfg.vmin = u->v0_lo;
    acfg.vmax = u->v0_hi;
    acfg.seed = a->c.seed;
    struct attr_set *set = xcalloc(1, sizeof *set);
    struct basin_attr_ctx actx = {.set = set, .s0 = a->c.s0, .max_impacts = acfg.max_impacts};
    struct unc_job *job = 0;
    if (attr_find(&a->c.p, &acfg, set) == 0)
        job = unc_job_new(u, basin_attr_classify, &actx);
    if (!job) {
        free(set);
        cli_bad(CMD, "the attractor search failed for these parameters");
        return 1;
    }
    struct cli_progress prog;
    cli_progress_init(&prog, "uncertainty", a->quiet);
    struct job_sink sink = {cli_progress_report, &prog};
    cli_sig_catch(cancel_job, job);
    int rc = unc_job_run(job, (int)a->threads, &sink);
    int sig = cli_sig_uncatch();
    cli_progress_done(&prog);
    if (rc != 0 || sig) {
        unc_job_free(job);
        free(set);
        fprintf(stderr, "rattle %s: interrupted; no output written\n", CMD);
        return 128 + (sig ? sig : 2);
    }
    unc_job_result(job, res);
    unc_job_free(job);
    free(set);
    return 0;
}

int cli_uncertainty_main(int argc, char **argv)
{
    struct unc_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_uncertainty, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct unc_config ucfg;
    if (make_config(&a, &ucfg))
        return 2;
    const char *csv = a.csv;
    if (!a.json && !csv)
        csv = "-";

    cli_sig_hold(); /* as in cmd_basin.c */
    int status = 0;
    struct outfile csv_o = {0};
    if (csv && outfile_open(&csv_o, csv) != 0) {
        status = cli_bad(CMD, "--csv '%s': cannot write: %s", csv, strerror(errno));
        goto release;
    }
    struct unc_result res;
    status = compute(&a, &ucfg, &res);
    if (status != 0) {
        outfile_abort(&csv_o);
        goto release;
    }
    if (res.fit.skipped)
        fprintf(stderr, "rattle %s: %d of %d eps values have f = 0 and are left out of the fit\n",
                CMD, res.fit.skipped, res.eps_count);
    if (res.fit.points < 2)
        fprintf(stderr, "rattle %s: fewer than 2 eps values with f > 0: no exponent\n", CMD);
    if (csv && (write_csv(csv_o.f, &res) != 0 || outfile_commit(&csv_o) != 0)) {
        fprintf(stderr, "rattle %s: cannot write '%s': %s\n", CMD, csv, strerror(errno));
        outfile_abort(&csv_o);
        status = 1;
    }
    if (status == 0 && a.json)
        write_json(stdout, &a, &res);
release:
    cli_sig_release();
    return cli_finish(CMD, status);
}
