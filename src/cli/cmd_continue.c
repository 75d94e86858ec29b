/* cmd_continue.c: `rattle continue`, pseudo-arclength continuation of a
 * periodic orbit in one parameter (cont.h), CSV or JSON.
 *
 * CSV, one row per branch point:
 *     segment,param,q,m,stable,mu1_re,mu1_im,mu2_re,mu2_im,min_v,min_gap,tau_1,v_1,...,tau_Q,v_Q
 * (Q the largest q of any segment; shorter orbits leave their last cells
 * empty; the wall of impact i is the sign of v_i: 0 if v_i > 0, else -1).
 * Events and the reason each segment stopped go to stderr, one line each.
 * JSON: {"params":{...},"continued":"alpha","from":"A","to":..,
 *        "segments":[{"q":..,"stop":..,"detail":..}],
 *        "branch":[{"segment","param","q","m","stable","multipliers":[[re,im],[re,im]],
 *                   "min_v","min_gap","impacts":[{"tau","v","wall"}]}],
 *        "events":[{"type","param","bracket","segment","multipliers","detail","impacts"}]}.
 * All option handling is in parse_options (one table, one switch).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "attr.h"
#include "cli.h"
#include "cont.h"
#include "cycle.h"
#include "orbit.h"

#define IC_TRANSIENT_MAX 100000000LL
#define IC_DETECT_TOL 1e-8   /* cycle detection on the settled trajectory */
#define IC_HIST 128          /* states kept for detection (2 CYCLE_MAX_Q) */

enum {
    OPT_FROM = CLI_OPT_FIRST_FREE, OPT_PARAM, OPT_TO, OPT_STEP, OPT_MAX_STEP, OPT_MAX_POINTS,
    OPT_NO_SWITCH, OPT_JSON, OPT_TRANSIENT
};

struct cont_opts {
    struct cli_common c;
    char from[4];           /* "A".."P", or "IC" */
    enum cont_param param;
    double to;
    int have_to;
    struct cont_config cfg;
    long long transient;
    int json;
};

static void usage(FILE *f)
{
    fputs("usage: rattle continue --to X [--from A|B|IC] [--param alpha|beta|gamma|r] [options]\n"
          "\n"
          "Follows a periodic orbit of the noiseless map in one parameter by\n"
          "pseudo-arclength continuation (Newton on the analytic Jacobian), stable and\n"
          "unstable parts alike, from the start parameters (the model options) towards\n"
          "--to, and locates on the way (parameter bracketed within 1e-11):\n"
          "  fold             a multiplier crosses +1 (the branch turns back);\n"
          "  period_doubling  a multiplier crosses -1; the doubled orbit is then\n"
          "                   continued as a new segment (unless --no-switch);\n"
          "  neimark_sacker   a complex pair crosses the unit circle (impossible here:\n"
          "                   det M = r^(2q) exp(-2 pi m beta) < 1 on every orbit);\n"
          "  grazing          an impact velocity reaches 0, or a flight touches a wall;\n"
          "  sticking         an impact velocity reaches 0 where the tooth then sticks.\n"
          "Grazing and sticking end smooth continuation: the segment stops and says why.\n"
          "A segment also stops at --to, or when it leaves the interval between the\n"
          "start value and --to (after a fold the unstable half is followed back).\n"
          "\n"
          "CSV to stdout, one row per branch point:\n"
          "  segment,param,q,m,stable,mu1_re,mu1_im,mu2_re,mu2_im,min_v,min_gap,\n"
          "  tau_1,v_1,...,tau_Q,v_Q\n"
          "(min_v: smallest |impact velocity|; min_gap: smallest distance of a flight's\n"
          "turning point to a wall, -1 if no flight turns; impacts in orbit order, tau mod\n"
          "2pi, wall = sign of v).\n"
          "Events and stop reasons go to stderr, one line each.  --json prints\n"
          "{\"params\",\"continued\",\"from\",\"to\",\"segments\",\"branch\",\"events\"} instead.\n"
          "\n"
          "Options:\n"
          "  --from A|B|IC   the start orbit (A): an attractor of rattle attractors at the\n"
          "                  start parameters, by label (A .. P), or IC: the cycle the\n"
          "                  trajectory from --s0 --v0 --tau0 settles on\n"
          "  --param P       alpha (default), beta, gamma or r\n"
          "  --to X          the target value of the parameter (required)\n"
          "  --step H        first arclength step (1e-3), 1e-9 .. 0.1\n"
          "  --max-step H    largest arclength step (5e-3), 1e-9 .. 0.5, >= --step\n"
          "  --max-points N  points per segment (5000), 2 .. 1e6\n"
          "  --no-switch     do not follow doubled branches at period doublings\n"
          "  --transient N   --from IC: impacts allowed to settle (20000), 100 .. 1e8\n"
          "  --json          JSON instead of CSV\n"
          "  -h, --help      this text\n"
          "\n" CLI_COMMON_HELP
          "\n"
          "Exit status: 0 ok (a grazing or sticking stop is a result, not an error);\n"
          "1 no start orbit (no such attractor, or the IC does not settle on a cycle);\n"
          "2 bad input.\n"
          "\n"
          "Example (the birth of A, continued down from the paper's alpha):\n"
          "  rattle continue --from A --param alpha --to 1.9\n",
          f);
}

/* Every option of the command: 0 ok, 1 --help printed, 2 bad input. */
static int parse_options(int argc, char **argv, struct cont_opts *o)
{
    const char *cmd = argv[0];
    static const struct option longopts[] = {
        CLI_COMMON_LONGOPTS,
        {"from", required_argument, 0, OPT_FROM},
        {"param", required_argument, 0, OPT_PARAM},
        {"to", required_argument, 0, OPT_TO},
        {"step", required_argument, 0, OPT_STEP},
        {"max-step", required_argument, 0, OPT_MAX_STEP},
        {"max-points", required_argument, 0, OPT_MAX_POINTS},
        {"no-switch", no_argument, 0, OPT_NO_SWITCH},
        {"transient", required_argument, 0, OPT_TRANSIENT},
        {"json", no_argument, 0, OPT_JSON},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    memset(o, 0, sizeof *o);
    cli_common_defaults(&o->c);
    strcpy(o->from, "A");
    o->param = CONT_ALPHA;
    o->cfg = cont_default_config(CONT_ALPHA, 0);
    o->transient = 20000;
    long long n;
    int opt;
    while ((opt = getopt_long(argc, argv, ":h", longopts, 0)) != -1) {
        int rc = cli_common_option(cmd, &o->c, opt, optarg);
        if (rc == 2)
            return 2;
        if (rc == 1)
            continue;
        switch (opt) {
        case 'h':
            usage(stdout);
            return 1;
        case OPT_FROM:
            if (!strcmp(optarg, "IC") || (strlen(optarg) == 1 && optarg[0] >= 'A' &&
                                          optarg[0] < 'A' + ATTR_MAX))
                snprintf(o->from, sizeof o->from, "%s", optarg);
            else
                return cli_bad(cmd, "--from '%s': not a start orbit (allowed: A .. P, or IC)",
                               optarg);
            break;
        case OPT_PARAM:
            if (cont_param_parse(optarg, &o->param) != 0)
                return cli_bad(cmd, "--param '%s': not a parameter (allowed: alpha, beta, gamma, r)",
                               optarg);
            break;
        case OPT_TO:
            if (cli_parse_double(cmd, "to", optarg, -1e6, 1e6, 0, 0, "-1e6 <= X <= 1e6", &o->to))
                return 2;
            o->have_to = 1;
            break;
        case OPT_STEP:
            if (cli_parse_double(cmd, "step", optarg, 1e-9, 0.1, 0, 0, "1e-9 <= H <= 0.1",
                                 &o->cfg.step))
                return 2;
            break;
        case OPT_MAX_STEP:
            if (cli_parse_double(cmd, "max-step", optarg, 1e-9, 0.5, 0, 0, "1e-9 <= H <= 0.5",
                                 &o->cfg.step_max))
                return 2;
            break;
        case OPT_MAX_POINTS:
            if (cli_parse_count(cmd, "max-points", optarg, 2, 1000000, &n))
                return 2;
            o->cfg.max_points = (int)n;
            break;
        case OPT_NO_SWITCH:
            o->cfg.switch_branches = 0;
            break;
        case OPT_TRANSIENT:
            if (cli_parse_count(cmd, "transient", optarg, 100, IC_TRANSIENT_MAX, &o->transient))
                return 2;
            break;
        case OPT_JSON:
            o->json = 1;
            break;
        default:
            return cli_unknown_option(cmd, argc, argv);
        }
    }
    if (optind < argc)
        return cli_stray_argument(cmd, argv[optind]);
    if (!o->have_to)
        return cli_bad(cmd, "--to: missing (allowed: the target value of --param, e.g. --to 1.9)");
    if (o->cfg.step_max < o->cfg.step)
        return cli_bad(cmd, "--max-step %.17g: below --step %.17g (allowed: max-step >= step)",
                       o->cfg.step_max, o->cfg.step);
    o->cfg.param = o->param;
    o->cfg.target = o->to;
    o->cfg.step_min = fmin(1e-10, 0.01 * o->cfg.step);
    return 0;
}

/* The start orbit: 0, or 1 with a message. */
static int start_orbit(const struct cont_opts *o, struct cont_orbit *out)
{
    const char *cmd = "continue";
    if (!strcmp(o->from, "IC")) {
        struct orbit ob;
        if (orbit_init(&ob, &o->c.p, 0, o->c.seed, 0, o->c.s0, o->c.v0, o->c.tau0, 0) != 0)
            return 1;
        static struct map_state hist[IC_HIST];
        int nh = 0;
        for (long long k = 0; k < o->transient; k++) {
            enum map_status st = orbit_advance(&ob, 0);
            if (st != MAP_OK && st != MAP_STUCK)
                break;
            if (nh == IC_HIST) {
                memmove(hist, hist + 1, sizeof hist[0] * (IC_HIST - 1));
                nh--;
            }
            hist[nh++] = ob.st;
            if (nh == IC_HIST && k % 64 == 0) {
                int q = cycle_detect(hist, nh, CYCLE_MAX_Q, IC_DETECT_TOL);
                if (q > 0 && cont_orbit_solve(&o->c.p, &hist[nh - 1], q, out) == 0)
                    return 0;
            }
        }
        fprintf(stderr, "rattle %s: the trajectory from (s0 %g, v0 %g, tau0 %g) did not settle "
                        "on a regular cycle within %lld impacts\n",
                cmd, o->c.s0, o->c.v0, o->c.tau0, o->transient);
        return 1;
    }
    static struct attr_set set;
    struct attr_config ac = attr_default_config();
    if (attr_find(&o->c.p, &ac, &set) != 0) {
        fprintf(stderr, "rattle %s: attr_find refused the parameters\n", cmd);
        return 1;
    }
    int i = attr_by_label(&set, o->from);
    if (i < 0 || set.a[i].kind != ATTR_PERIODIC) {
        fprintf(stderr, "rattle %s: no periodic attractor %s at %s = %.10g (see rattle attractors)\n",
                cmd, o->from, cont_param_name(o->param), cont_param_get(&o->c.p, o->param));
        return 1;
    }
    if (cont_orbit_solve(&o->c.p, &set.a[i].cyc.pts[0], set.a[i].cyc.q, out) != 0) {
        fprintf(stderr, "rattle %s: Newton failed on attractor %s\n", cmd, o->from);
        return 1;
    }
    return 0;
}

static void json_orbit_fields(FILE *f, const struct cont_orbit *o)
{
    fputs("\"multipliers\":[[", f);
    cli_json_double(f, o->mu_re[0]);
    fputc(',', f);
    cli_json_double(f, o->mu_im[0]);
    fputs("],[", f);
    cli_json_double(f, o->mu_re[1]);
    fputc(',', f);
    cli_json_double(f, o->mu_im[1]);
    fputs("]],\"impacts\":[", f);
    for (int i = 0; i < o->q; i++) {
        fputs(i ? ",{\"tau\":" : "{\"tau\":", f);
        cli_json_double(f, o->pts[i].phase);
        fputs(",\"v\":", f);
        cli_json_double(f, o->pts[i].v);
        fprintf(f, ",\"wall\":%d}", map_wall_of(o->pts[i].v));
    }
    fputc(']', f);
}

static void print_json(const struct cont_opts *o, const struct cont_result *r)
{
    FILE *f = stdout;
    fputc('{', f);
    cli_json_params(f, &o->c);
    fprintf(f, ",\"continued\":\"%s\",\"from\":\"%s\",\"to\":", cont_param_name(o->param), o->from);
    cli_json_double(f, o->to);
    fputs(",\"segments\":[", f);
    for (int s = 0; s < r->nseg; s++) {
        fprintf(f, "%s{\"q\":%d,\"stop\":\"%s\",\"detail\":", s ? "," : "", r->seg[s].q,
                cont_stop_name(r->seg[s].stop));
        cli_json_string(f, r->seg[s].stop_detail);
        fputc('}', f);
    }
    fputs("],\"branch\":[", f);
    for (int i = 0; i < r->n; i++) {
        const struct cont_point *p = &r->pts[i];
        fprintf(f, "%s{\"segment\":%d,\"param\":", i ? "," : "", p->segment);
        cli_json_double(f, p->param);
        fprintf(f, ",\"q\":%d,\"m\":%d,\"stable\":%s,", p->orb.q, p->orb.m,
                p->orb.stable ? "true" : "false");
        json_orbit_fields(f, &p->orb);
        fputs(",\"min_v\":", f);
        cli_json_double(f, p->orb.min_v);
        fputs(",\"min_gap\":", f);
        cli_json_double(f, p->orb.min_gap);
        fputc('}', f);
    }
    fputs("],\"events\":[", f);
    for (int i = 0; i < r->nev; i++) {
        const struct cont_event *e = &r->ev[i];
        fprintf(f, "%s{\"type\":\"%s\",\"param\":", i ? "," : "", cont_event_name(e->type));
        cli_json_double(f, e->param);
        fputs(",\"bracket\":", f);
        cli_json_double(f, e->bracket);
        fprintf(f, ",\"segment\":%d,\"stable_before\":%s,", e->segment,
                e->orb.stable ? "true" : "false");
        json_orbit_fields(f, &e->orb);
        fputs(",\"detail\":", f);
        cli_json_string(f, e->detail);
        fputc('}', f);
    }
    fputs("]}\n", f);
}

static void print_csv(const struct cont_result *r)
{
    int Q = 1;
    for (int s = 0; s < r->nseg; s++)
        if (r->seg[s].q > Q)
            Q = r->seg[s].q;
    printf("segment,param,q,m,stable,mu1_re,mu1_im,mu2_re,mu2_im,min_v,min_gap");
    for (int i = 1; i <= Q; i++)
        printf(",tau_%d,v_%d", i, i);
    putchar('\n');
    for (int i = 0; i < r->n; i++) {
        const struct cont_point *p = &r->pts[i];
        const struct cont_orbit *o = &p->orb;
        printf("%d,%.17g,%d,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", p->segment, p->param, o->q,
               o->m, o->stable, o->mu_re[0], o->mu_im[0], o->mu_re[1], o->mu_im[1], o->min_v,
               isfinite(o->min_gap) ? o->min_gap : -1.0);
        for (int k = 0; k < Q; k++) {
            if (k < o->q)
                printf(",%.17g,%.17g", o->pts[k].phase, o->pts[k].v);
            else
                fputs(",,", stdout);
        }
        putchar('\n');
    }
}

static void print_events(const char *cmd, const struct cont_result *r)
{
    for (int i = 0; i < r->nev; i++) {
        const struct cont_event *e = &r->ev[i];
        fprintf(stderr, "rattle %s: %s at %s = %.12f (+- %.1e), segment %d, multipliers "
                        "%.9g%+.9gi, %.9g%+.9gi%s%s\n",
                cmd, cont_event_name(e->type), cont_param_name(r->param), e->param, e->bracket,
                e->segment, e->orb.mu_re[0], e->orb.mu_im[0], e->orb.mu_re[1], e->orb.mu_im[1],
                e->detail[0] ? ": " : "", e->detail);
    }
    for (int s = 0; s < r->nseg; s++)
        fprintf(stderr, "rattle %s: segment %d (q = %d) stopped: %s: %s\n", cmd, s, r->seg[s].q,
                cont_stop_name(r->seg[s].stop), r->seg[s].stop_detail);
}

int cli_continue_main(int argc, char **argv)
{
    const char *cmd = argv[0];
    static struct cont_opts o;
    int rc = parse_options(argc, argv, &o);
    if (rc == 1)
        return 0;
    if (rc)
        return 2;
    const char *why = 0;
    if (model_params_check(&o.c.p, &why) != 0)
        return cli_bad(cmd, "bad parameters: %s", why ? why : "see rattle continue --help");
    static struct cont_orbit start;
    if (start_orbit(&o, &start) != 0)
        return 1;
    struct cont_result r;
    if (cont_run(&start, &o.cfg, &r) != 0) {
        fprintf(stderr, "rattle %s: the continuation refused its configuration\n", cmd);
        return 1;
    }
    if (o.json)
        print_json(&o, &r);
    else
        print_csv(&r);
    print_events(cmd, &r);
    cont_result_free(&r);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rattle %s: write error on stdout\n", cmd);
        return 1;
    }
    return 0;
}
