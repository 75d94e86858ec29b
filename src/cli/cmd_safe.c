/* cmd_safe.c: `rattle safe`, the safe-noise bracket sigma_safe <= sigma* <=
 * sigma_hop for every ordered pair of periodic attractors (safe.h), with
 * the witness noise sequences written as `rattle orbit` CSV files, and the
 * chart against alpha (--alpha LO:HI:N).
 *
 * Output: a table (one line per pair), or with --json
 *   {"params":{...},"pairs":[{"from":"A","to":"B","sigma_safe":..,
 *    "sigma_hop":..,"witness":"D/witness-A-B.csv","witness_impacts":N,
 *    "grid":..,"seconds":..},...]}
 * With --alpha LO:HI:N, a CSV "alpha,from,to,sigma_safe,sigma_hop,
 * sigma_rate_1e-6,sigma_rate_1e-9,witness_impacts,grid,seconds" (one row
 * per alpha and pair; an alpha where fewer than two periodic attractors
 * exist gives one row with from/to empty; the sigma_rate columns are the
 * noise levels of an AMS escape rate of 1e-6 and 1e-9 per impact, empty
 * when outside 1 .. 8 sigma_hop), or with --json {"params":{...},
 * "chart":[{"alpha":..,"pairs":[...]},...]}; --plot FILE also draws the
 * chart (safe_plot.h) into FILE (.txt, .ans or .svg by extension).
 * Progress on stderr unless --quiet. */
#include <errno.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "cli.h"
#include "jobs.h"
#include "map.h"
#include "outfile.h"
#include "rare.h"
#include "safe.h"
#include "safe_plot.h"
#include "xalloc.h"

#define CMD "safe"
#define CHART_MAX 200
#define PLOT_MAX_DIM 1000
#define MIN_PAIR_SECONDS 0.001 /* a pair started after the time is up: at once timed out */

/* --alpha: a plain value (the model's alpha) or a chart LO:HI:N. */
struct safe_alpha {
    int chart, plain_given, n;
    double lo, hi, plain;
};

struct safe_args {
    struct cli_common c;
    struct safe_alpha alpha;
    long long grid, grid_start, controls, threads;
    double time_limit, target;
    const char *witdir, *plot;
    int size[2];
    int json, quiet;
};

static int parse_chart(const char *arg, double *lo, double *hi, int *n);

static int parse_size(const char *cmd, const char *arg, void *dst)
{
    int *w = (int *)dst, *h = w + 1;
    char *end = 0;
    long a = -1, b = -1;
    if (*arg >= '0' && *arg <= '9') {
        a = strtol(arg, &end, 10);
        if (*end == 'x' && end[1] >= '0' && end[1] <= '9') {
            b = strtol(end + 1, &end, 10);
            if (*end)
                b = -1;
        }
    }
    if (a < SAFE_PLOT_MIN_W || b < SAFE_PLOT_MIN_H || a > PLOT_MAX_DIM || b > PLOT_MAX_DIM)
        return cli_bad(cmd, "--size '%s': expected WxH (allowed: %dx%d to %dx%d)", arg,
                       SAFE_PLOT_MIN_W, SAFE_PLOT_MIN_H, PLOT_MAX_DIM, PLOT_MAX_DIM);
    *w = (int)a;
    *h = (int)b;
    return 0;
}

static int parse_alpha(const char *cmd, const char *arg, void *dst)
{
    struct safe_alpha *a = dst;
    if (strchr(arg, ':')) {
        if (parse_chart(arg, &a->lo, &a->hi, &a->n))
            return 2;
        a->chart = 1;
        return 0;
    }
    if (cli_parse_double(cmd, "alpha", arg, 0, 1e6, 0, 0, "0 <= alpha <= 1e6, or LO:HI:N",
                         &a->plain))
        return 2;
    a->plain_given = 1;
    a->chart = 0;
    return 0;
}

#define A(f) offsetof(struct safe_args, f)
static const struct cli_opt opts[] = {
    {"alpha", CLI_CUSTOM, A(alpha), "A|LO:HI:N", 0,
     "driving amplitude (1.985), or a chart: the brackets at N alpha values from LO to HI",
     .allowed = "0 <= alpha <= 1e6, or LO:HI:N", .parse = parse_alpha},
    {"grid", CLI_COUNT, A(grid), "N", "32768", "finest grid, cells per 2 pi in phase",
     .lo = 64, .hi = 262144},
    {"grid-start", CLI_COUNT, A(grid_start), "N", 0, "coarsest grid (4096, or --grid if smaller)",
     .lo = 64, .hi = 262144},
    {"controls", CLI_COUNT, A(controls), "K", "2", "control values / subintervals per step",
     .lo = 1, .hi = 64},
    CLI_OPT_THREADS(A(threads)),
    {"time-limit", CLI_REAL, A(time_limit), "S", "50", "seconds for the whole run, shared by the pairs",
     .lo = 0, .hi = 1e6, .flags = CLI_LO_OPEN, .allowed = "0 < seconds <= 1e6"},
    {"target", CLI_REAL, A(target), "R", "0.7", "stop refining at sigma_safe / sigma_hop >= R",
     .lo = 0, .hi = 1, .flags = CLI_LO_OPEN, .allowed = "0 < R <= 1"},
    {"witness-dir", CLI_DIR, A(witdir), "D", 0, "write D/witness-X-Y.csv (D must exist)",
     .flags = 0},
    {"json", CLI_FLAG, A(json), 0, 0, "JSON instead of the table / CSV", .flags = 0},
    {"plot", CLI_OUTPUT, A(plot), "FILE", 0,
     "with --alpha LO:HI:N: also draw the chart into FILE (.txt, .ans or .svg)",
     .flags = CLI_NO_STDOUT},
    {"size", CLI_CUSTOM, A(size), "WxH", "100x30", "size of the --plot chart in cells",
     .allowed = "40x12 to 1000x1000", .parse = parse_size},
    CLI_OPT_QUIET(A(quiet)),
    {0},
};
#undef A

const struct cli_command cli_cmd_safe = {
    .name = "safe",
    .summary = "the safe-noise limit: sigma_safe <= sigma* <= sigma_hop per pair",
    .synopsis = "[--json] [--alpha LO:HI:N] [options]",
    .description =
        "The safe-noise limit: for every ordered pair of attractors X -> Y a bracket\n"
        "sigma_safe <= sigma* <= sigma_hop, sigma* the smallest noise level at which\n"
        "some noise sequence |u_n| <= sigma (alpha -> alpha (1 + u_n)) carries an orbit\n"
        "from X's cycle into Y's basin.\n"
        "  sigma_hop: a real witness sequence (written with --witness-dir D as\n"
        "             D/witness-X-Y.csv, `rattle orbit` CSV, replay it with\n"
        "             rattle orbit --replay FILE).\n"
        "  sigma_safe: certified: a union of grid cells holding X's cycle, mapped into\n"
        "             itself for every |u| <= sigma_safe by rigorous outer enclosures of\n"
        "             the cells' images, holding no point of Y's basin.\n"
        "With --alpha LO:HI:N, a CSV chart against alpha, drawn with --plot FILE (a\n"
        "single --alpha A is the usual parameter).\n",
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct safe_args, c),
    .size = sizeof(struct safe_args),
    .examples = "  rattle safe --witness-dir . --json\n"
                "  rattle safe --alpha 1.98:1.99:3 --grid 4096\n"
                "  rattle safe --alpha 1.98:1.99:3 --grid 4096 --plot chart.svg\n",
    .main = cli_safe_main,
};

/* The witness rows, replayed from its start with the flown alphas: the
 * exact rows `rattle orbit --replay` prints (0 on success, -1 if the replay
 * leaves the stored path, which would be a bug). */
static int write_witness(FILE *f, const struct model_params *p, const struct safe_result *r)
{
    struct map_state x = r->states[0];
    x.periods = 0;
    fprintf(f, "n,tau,tau_mod,v,wall,alpha_eff,stuck\n");
    fprintf(f, "0,%.17g,%.17g,%.17g,%d,%.17g,0\n", map_tau(&x), x.phase, x.v,
            map_wall_of(x.v), p->alpha);
    for (int k = 0; k < r->witness_n; k++) {
        struct map_state y;
        struct map_step_info info;
        enum map_status st = map_step(p, r->alpha_flown[k], &x, &y, &info);
        if ((st != MAP_OK && st != MAP_STUCK) || y.phase != r->states[k + 1].phase ||
            y.v != r->states[k + 1].v)
            return -1;
        fprintf(f, "%d,%.17g,%.17g,%.17g,%d,%.17g,%d\n", k + 1, map_tau(&y), y.phase, y.v,
                map_wall_of(y.v), r->alpha_flown[k], st == MAP_STUCK);
        x = y;
    }
    return 0;
}

struct note_ctx {
    int quiet;
};

static void note_line(void *ctx, const char *line)
{
    const struct note_ctx *n = ctx;
    if (!n->quiet)
        fprintf(stderr, "rattle safe: %s\n", line);
}

struct pair_out {
    char from[12], to[12];
    struct safe_result r;
    char witness[4096];
    double sigma_rate[2];  /* noise levels of rate 1e-6 and 1e-9 per impact (chart) */
};

/* The noise levels at which the AMS escape rate (rare.h) is 1e-6 and 1e-9
 * per impact: rates at RATE_POINTS sigma values from RATE_LO to RATE_HI
 * times sigma_hop (log spaced), log rate interpolated linearly in log
 * sigma between the two points that bracket the level; NaN if none do. */
#define RATE_POINTS 5
#define RATE_LO 1.0
#define RATE_HI 8.0
static void rate_levels(const struct model_params *p, const struct attr_set *set, int x, int y,
                        double sigma_hop, int threads, double out[2])
{
    double ls[RATE_POINTS], lr[RATE_POINTS];
    const double level[2] = {1e-6, 1e-9};
    out[0] = out[1] = (double)NAN;
    if (!isfinite(sigma_hop))
        return;
    for (int k = 0; k < RATE_POINTS; k++) {
        double s = sigma_hop * RATE_LO * pow(RATE_HI / RATE_LO, (double)k / (RATE_POINTS - 1));
        struct rare_gear g = {*p, s, &set->a[x].cyc, &set->a[y].cyc, 0.1, 10};
        struct rare_gear_state st;
        struct rare_system sys;
        rare_gear_system(&g, &st, &sys);
        struct rare_config cfg = rare_default_config();
        cfg.threads = threads;
        struct rare_result r;
        ls[k] = log(s);
        lr[k] = rare_estimate(&sys, &cfg, &r) == 0 && r.rate > 0 ? log(r.rate) : (double)NAN;
    }
    for (int m = 0; m < 2; m++) {
        double L = log(level[m]);
        for (int k = 0; k + 1 < RATE_POINTS; k++)
            if (isfinite(lr[k]) && isfinite(lr[k + 1]) && (lr[k] - L) * (lr[k + 1] - L) <= 0 &&
                lr[k] != lr[k + 1]) {
                out[m] = exp(ls[k] + (L - lr[k]) * (ls[k + 1] - ls[k]) / (lr[k + 1] - lr[k]));
                break;
            }
    }
}

/* Set by a signal (cli_sig_catch): safe_run stops as at its time limit,
 * and no further pair or alpha is started. */
static atomic_int safe_cancel;

static void cancel_safe(void *ctx)
{
    atomic_store((atomic_int *)ctx, 1);
}

/* A signal ended the run: the handlers restored, the message, 128 + N. */
static int interrupted(void)
{
    int sig = cli_sig_uncatch();
    fprintf(stderr, "rattle %s: interrupted\n", CMD);
    return 128 + (sig ? sig : 2);
}

/* All ordered pairs at p; returns the count (0 if fewer than two periodic
 * attractors), -1 on a failure to write a witness (message printed). */
static int run_pairs(const struct model_params *p, const struct safe_config *cfg0,
                     const char *witdir, int quiet, int rates, struct pair_out **outp)
{
    struct attr_set set;
    struct attr_config ac = attr_default_config();
    *outp = 0;
    if (attr_find(p, &ac, &set) != 0)
        return 0;
    int per[ATTR_MAX], np = 0;
    for (int i = 0; i < set.n; i++)
        if (set.a[i].kind == ATTR_PERIODIC)
            per[np++] = i;
    if (np < 2)
        return 0;
    int npairs = np * (np - 1);
    struct pair_out *out = xcalloc((size_t)npairs, sizeof *out);
    /* each pair gets the time left (the limit less the seconds of the
     * pairs before) shared by the pairs left, so a pair that stops early
     * (at the target ratio) leaves its time to the rest */
    struct safe_config cfg = *cfg0;
    struct note_ctx nc = {quiet};
    struct safe_sink sink = {note_line, &nc};
    double used = 0;
    int k = 0;
    for (int a = 0; a < np; a++)
        for (int b = 0; b < np; b++) {
            if (a == b)
                continue;
            double left = cfg0->time_limit - used;
            cfg.time_limit = fmax(left, MIN_PAIR_SECONDS) / (npairs - k);
            struct pair_out *o = &out[k++];
            snprintf(o->from, sizeof o->from, "%s", set.a[per[a]].label);
            snprintf(o->to, sizeof o->to, "%s", set.a[per[b]].label);
            if (atomic_load(&safe_cancel))
                continue; /* interrupted: the caller frees and reports */
            safe_run(p, &set, per[a], per[b], &cfg, &sink, &safe_cancel, &o->r);
            used += o->r.seconds;
            o->sigma_rate[0] = o->sigma_rate[1] = (double)NAN;
            if (rates)
                rate_levels(p, &set, per[a], per[b], o->r.sigma_hop, cfg.threads, o->sigma_rate);
            if (witdir && o->r.witness_n > 0 && !atomic_load(&safe_cancel)) {
                snprintf(o->witness, sizeof o->witness, "%s/witness-%s-%s.csv", witdir, o->from,
                         o->to);
                struct outfile of;
                cli_sig_hold();
                int opened = outfile_open(&of, o->witness) == 0;
                int err = errno, bad = !opened, mismatch = 0;
                if (opened) {
                    mismatch = write_witness(of.f, p, &o->r) != 0;
                    if (mismatch) {
                        outfile_abort(&of);
                        bad = 1;
                    } else if (outfile_commit(&of) != 0) {
                        err = errno;
                        bad = 1;
                    }
                }
                cli_sig_release();
                if (bad) {
                    fprintf(stderr, "rattle safe: cannot write %s: %s\n", o->witness,
                            mismatch ? "the replay left the stored path" : strerror(err));
                    for (int i = 0; i < k; i++)
                        safe_result_free(&out[i].r);
                    free(out);
                    return -1;
                }
            }
        }
    *outp = out;
    return npairs;
}

static void json_pairs(FILE *f, const struct pair_out *o, int n, int chart)
{
    fputs("\"pairs\":[", f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s{\"from\":", i ? "," : "");
        cli_json_string(f, o[i].from);
        fputs(",\"to\":", f);
        cli_json_string(f, o[i].to);
        fputs(",\"sigma_safe\":", f);
        cli_json_double(f, o[i].r.sigma_safe);
        fputs(",\"sigma_hop\":", f);
        cli_json_double(f, o[i].r.sigma_hop);
        if (chart) {
            fputs(",\"sigma_rate_1e-6\":", f);
            cli_json_double(f, o[i].sigma_rate[0]);
            fputs(",\"sigma_rate_1e-9\":", f);
            cli_json_double(f, o[i].sigma_rate[1]);
        }
        fputs(",\"witness\":", f);
        if (o[i].witness[0])
            cli_json_string(f, o[i].witness);
        else
            fputs("null", f);
        fprintf(f, ",\"witness_impacts\":%d,\"grid\":%d,\"seconds\":", o[i].r.witness_n,
                o[i].r.grid);
        cli_json_double(f, o[i].r.seconds);
        fprintf(f, ",\"certificate_cells\":%ld,\"certificate_grid\":%d,\"certificate_limit\":",
                o[i].r.cert_cells, o[i].r.cert_grid);
        cli_json_string(f, o[i].r.cert_fail);
        fputs(",\"stop\":", f);
        cli_json_string(f, o[i].r.stop);
        fputc('}', f);
    }
    fputc(']', f);
}

static int parse_chart(const char *arg, double *lo, double *hi, int *n)
{
    char buf[128];
    const char *c1 = strchr(arg, ':');
    const char *c2 = c1 ? strchr(c1 + 1, ':') : 0;
    if (!c2 || strchr(c2 + 1, ':') || strlen(arg) >= sizeof buf)
        return cli_bad(CMD, "--alpha '%s': a chart is LO:HI:N (allowed: 0 <= LO < HI <= 1e6, "
                       "2 <= N <= %d)", arg, CHART_MAX);
    memcpy(buf, arg, (size_t)(c2 - arg));
    buf[c2 - arg] = 0;
    char *e1, *e2;
    *lo = strtod(buf, &e1);
    int ok = e1 != buf && *e1 == ':';
    if (ok) {
        *hi = strtod(e1 + 1, &e2);
        ok = e2 != e1 + 1 && *e2 == 0;
    }
    char *e3;
    long long k = strtoll(c2 + 1, &e3, 10);
    ok = ok && c2[1] && *e3 == 0 && isfinite(*lo) && isfinite(*hi) && *lo >= 0 && *lo < *hi &&
         *hi <= 1e6 && k >= 2 && k <= CHART_MAX;
    if (!ok)
        return cli_bad(CMD, "--alpha '%s': a chart is LO:HI:N (allowed: 0 <= LO < HI <= 1e6, "
                       "2 <= N <= %d)", arg, CHART_MAX);
    *n = (int)k;
    return 0;
}

/* The chart's values at one alpha appended to *rows (grown as needed). */
static void add_plot_rows(struct safe_plot_row **rows, int *n, int *cap, double alpha,
                          const struct pair_out *o, int npairs)
{
    for (int i = 0; i < npairs; i++) {
        if (*n == *cap) {
            *cap = *cap ? 2 * *cap : 16;
            *rows = xrealloc(*rows, (size_t)*cap * sizeof **rows);
        }
        struct safe_plot_row *r = &(*rows)[(*n)++];
        r->alpha = alpha;
        snprintf(r->from, sizeof r->from, "%s", o[i].from);
        snprintf(r->to, sizeof r->to, "%s", o[i].to);
        r->s[0] = o[i].r.sigma_safe;
        r->s[1] = o[i].r.sigma_hop;
        r->s[2] = o[i].sigma_rate[0];
        r->s[3] = o[i].sigma_rate[1];
    }
}

/* The chart against alpha (CSV or JSON, and the picture with --plot): each
 * alpha gets time_limit / N.  The exit status. */
static int run_chart(const struct cli_common *cc, const struct safe_config *cfg0,
                     const struct safe_args *a, int plot_fmt)
{
    struct cli_common c = *cc;
    struct safe_config cfg = *cfg0;
    int json = a->json, quiet = a->quiet, chart_n = a->alpha.n;
    double chart_lo = a->alpha.lo, chart_hi = a->alpha.hi;
    const char *plot = a->plot;
    struct safe_plot_row *prow = 0;
    int nprow = 0, capprow = 0;
    struct safe_config ccfg = cfg;
    ccfg.time_limit = cfg.time_limit / chart_n;
    if (json) {
        fputc('{', stdout);
        cli_json_params(stdout, &c);
        fputs(",\"chart\":[", stdout);
    } else {
        printf("alpha,from,to,sigma_safe,sigma_hop,sigma_rate_1e-6,sigma_rate_1e-9,"
               "witness_impacts,grid,seconds\n");
    }
    for (int k = 0; k < chart_n; k++) {
        struct model_params p = c.p;
        p.alpha = chart_lo + (chart_hi - chart_lo) * k / (chart_n - 1);
        if (!quiet)
            fprintf(stderr, "rattle safe: alpha %.6g (%d of %d)\n", p.alpha, k + 1, chart_n);
        struct pair_out *o;
        cli_sig_catch(cancel_safe, &safe_cancel);
        int n = run_pairs(&p, &ccfg, 0, quiet, 1, &o);
        if (n < 0) {
            cli_sig_uncatch();
            free(prow);
            return 1;
        }
        if (atomic_load(&safe_cancel)) {
            for (int i = 0; i < n; i++)
                safe_result_free(&o[i].r);
            free(o);
            free(prow);
            return interrupted();
        }
        cli_sig_uncatch();
        if (plot)
            add_plot_rows(&prow, &nprow, &capprow, p.alpha, o, n);
        if (json) {
            fprintf(stdout, "%s{\"alpha\":", k ? "," : "");
            cli_json_double(stdout, p.alpha);
            fputc(',', stdout);
            json_pairs(stdout, o, n, 1);
            fputc('}', stdout);
        } else if (n == 0) {
            printf("%.17g,,,,,,,,,\n", p.alpha);
        } else {
            for (int i = 0; i < n; i++) {
                printf("%.17g,%s,%s,%.17g,%.17g,", p.alpha, o[i].from, o[i].to,
                       o[i].r.sigma_safe, o[i].r.sigma_hop);
                for (int m = 0; m < 2; m++)
                    if (isfinite(o[i].sigma_rate[m]))
                        printf("%.6g,", o[i].sigma_rate[m]);
                    else
                        printf(",");
                printf("%d,%d,%.3f\n", o[i].r.witness_n, o[i].r.grid, o[i].r.seconds);
            }
        }
        fflush(stdout);
        for (int i = 0; i < n; i++)
            safe_result_free(&o[i].r);
        free(o);
    }
    if (json)
        fputs("]}\n", stdout);
    int rc = 0;
    if (plot) {
        struct canvas *cv = safe_plot_render(prow, nprow, chart_lo, chart_hi, a->size[0],
                                             a->size[1], plot_fmt == CANVAS_FMT_TXT
                                                            ? CANVAS_ASCII : CANVAS_BRAILLE);
        rc = cli_write_picture(CMD, "--plot", cv, plot, plot_fmt);
        canvas_free(cv);
    }
    free(prow);
    return cli_finish(CMD, rc);
}

int cli_safe_main(int argc, char **argv)
{
    struct safe_args a;
    struct cli_parsed pr;
    int prc = cli_parse(&cli_cmd_safe, argc, argv, &a, &pr);
    if (prc != CLI_CONTINUE)
        return prc;
    struct cli_common c = a.c;
    if (a.alpha.plain_given && !a.alpha.chart)
        c.p.alpha = a.alpha.plain;
    struct safe_config cfg = safe_default_config();
    cfg.grid = (int)a.grid;
    cfg.controls = (int)a.controls;
    cfg.threads = (int)a.threads;
    cfg.time_limit = a.time_limit;
    cfg.target_ratio = a.target;
    int json = a.json, quiet = a.quiet, chart = a.alpha.chart;
    int grid_start = (int)a.grid_start;
    const char *witdir = a.witdir;
    const char *why = 0;
    if (model_params_check(&c.p, &why) != 0)
        return cli_bad(CMD, "bad parameters: %s", why ? why : "see rattle safe --help");
    cfg.grid_start = grid_start ? grid_start : (cfg.grid < 4096 ? cfg.grid : 4096);
    if (cfg.grid_start > cfg.grid)
        return cli_bad(CMD, "--grid-start %d: above --grid %d (allowed: grid-start <= grid)",
                       cfg.grid_start, cfg.grid);
    const char *plot = a.plot;
    int plot_fmt = plot ? canvas_format_from_path(plot) : 0;
    if (plot && !chart)
        return cli_bad(CMD, "--plot '%s': the chart needs --alpha LO:HI:N (allowed: --plot "
                       "only with --alpha LO:HI:N)", plot);
    if (plot_fmt < 0)
        return cli_bad(CMD, "--plot '%s': unknown format (allowed: .txt, .ans, .svg)", plot);

    if (!chart) {
        struct pair_out *o;
        cli_sig_catch(cancel_safe, &safe_cancel);
        int n = run_pairs(&c.p, &cfg, witdir, quiet, 0, &o);
        if (n < 0) {
            cli_sig_uncatch();
            return 1;
        }
        if (atomic_load(&safe_cancel)) {
            for (int i = 0; i < n; i++)
                safe_result_free(&o[i].r);
            free(o);
            return interrupted();
        }
        cli_sig_uncatch();
        if (n == 0)
            fprintf(stderr, "rattle safe: fewer than two periodic attractors at alpha %g: no "
                    "pair to bound\n", c.p.alpha);
        if (json) {
            fputc('{', stdout);
            cli_json_params(stdout, &c);
            fputc(',', stdout);
            json_pairs(stdout, o, n, 0);
            fputs("}\n", stdout);
        } else {
            printf("from to  sigma_safe    sigma_hop     ratio  witness_impacts  grid    seconds\n");
            for (int i = 0; i < n; i++)
                printf("%-4s %-3s %-13.6g %-13.6g %-6.3f %-16d %-7d %.1f\n", o[i].from, o[i].to,
                       o[i].r.sigma_safe, o[i].r.sigma_hop,
                       o[i].r.sigma_safe / o[i].r.sigma_hop, o[i].r.witness_n, o[i].r.grid,
                       o[i].r.seconds);
        }
        for (int i = 0; i < n; i++) {
            if (!quiet)
                fprintf(stderr, "rattle safe: %s->%s: certificate %ld cells on grid %d; above "
                        "it: %s; stopped: %s\n", o[i].from, o[i].to, o[i].r.cert_cells,
                        o[i].r.cert_grid, o[i].r.cert_fail, o[i].r.stop);
            safe_result_free(&o[i].r);
        }
        free(o);
        return cli_finish(CMD, 0);
    }

    return run_chart(&c, &cfg, &a, plot_fmt);
}
