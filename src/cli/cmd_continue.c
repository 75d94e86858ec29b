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
 *        "events":[{"type","param","bracket","residual","tangency","orbit_param","segment",
 *                   "multipliers","detail","impacts"}]}.
 * The options are the table opts (cli.h); parse_options adds the checks
 * that relate two of them.
 */
#include <math.h>
#include <stddef.h>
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

struct cont_opts {
    struct cli_common c;
    const char *from;       /* "A".."P", or "IC" */
    int param;              /* enum cont_param */
    double to;
    double step, step_max;
    long long max_points, transient;
    int no_switch, json;
    struct cont_config cfg; /* filled from the above after parsing */
};

static const struct cli_choice param_choices[] = {
    {"alpha", CONT_ALPHA}, {"beta", CONT_BETA}, {"gamma", CONT_GAMMA}, {"r", CONT_R}, {0, 0}};

static int parse_from(const char *cmd, const char *arg, void *dst)
{
    if (strcmp(arg, "IC") && !(strlen(arg) == 1 && arg[0] >= 'A' && arg[0] < 'A' + ATTR_MAX))
        return cli_bad(cmd, "--from '%s': not a start orbit (allowed: A .. P, or IC)", arg);
    *(const char **)dst = arg;
    return 0;
}

#define O(f) offsetof(struct cont_opts, f)
static const struct cli_opt opts[] = {
    {"from", CLI_CUSTOM, O(from), "A|B|IC", "A",
     "the start orbit: an attractor of rattle attractors by label, or IC (--s0 --v0 --tau0)",
     .allowed = "A .. P, or IC", .parse = parse_from},
    {"param", CLI_CHOICE, O(param), "P", "alpha", "the parameter continued",
     .choices = param_choices},
    {"to", CLI_REAL, O(to), "X", 0, "the target value of the parameter (required)", .lo = -1e6,
     .hi = 1e6, .allowed = "-1e6 <= X <= 1e6"},
    {"step", CLI_REAL, O(step), "H", "1e-3", "first arclength step", .lo = 1e-9, .hi = 0.1,
     .allowed = "1e-9 <= H <= 0.1"},
    {"max-step", CLI_REAL, O(step_max), "H", "5e-3", "largest arclength step, >= --step",
     .lo = 1e-9, .hi = 0.5, .allowed = "1e-9 <= H <= 0.5"},
    {"max-points", CLI_COUNT, O(max_points), "N", "5000", "points per segment", .lo = 2,
     .hi = 1e6},
    {"no-switch", CLI_FLAG, O(no_switch), 0, 0,
     "do not follow doubled branches at period doublings", .flags = 0},
    {"transient", CLI_COUNT, O(transient), "N", "20000",
     "--from IC: impacts allowed to settle", .lo = 100, .hi = IC_TRANSIENT_MAX},
    {"json", CLI_FLAG, O(json), 0, 0, "JSON instead of CSV", .flags = 0},
    {0},
};
#undef O

const struct cli_command cli_cmd_continue = {
    .name = "continue",
    .summary = "continuation of a periodic orbit in one parameter",
    .synopsis = "--to X [--from A|B|IC] [--param alpha|beta|gamma|r] [options]",
    .description =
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
        "A grazing is then located as a tangency (the orbit cut where a flight meets\n"
        "the wall at zero speed: three smooth equations in the tangency's phase, the\n"
        "flight time to it and the parameter, solved by Newton on the closed-form\n"
        "flight), to about 1e-13; its bracket is that error bound.\n"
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
        "{\"params\",\"continued\",\"from\",\"to\",\"segments\",\"branch\",\"events\"} instead;\n"
        "an event is {\"type\",\"param\",\"bracket\",\"orbit_param\",\"segment\",\n"
        "\"stable_before\",\"multipliers\",\"impacts\",\"detail\"}, a grazing also with\n"
        "\"residual\" (largest residual of the tangency equations) and \"tangency\"\n"
        "{\"phase\",\"wall\"}.  The multipliers and impacts are those of the orbit at\n"
        "orbit_param: for a grazing the last orbit the map resolves on the branch (at a\n"
        "vanishing impact velocity a multiplier grows without bound).\n",
    .opts = opts,
    .common = CLI_COMMON_ALL,
    .common_off = offsetof(struct cont_opts, c),
    .size = sizeof(struct cont_opts),
    .exit_status = "0 ok (a grazing or sticking stop is a result, not an error);\n"
                   "1 no start orbit (no such attractor, or the IC does not settle on a cycle);\n"
                   "2 bad input; 128+N signal N.",
    .examples = "  rattle continue --from A --param alpha --to 1.9   (the birth of A, continued "
                "down)\n",
    .main = cli_continue_main,
};

/* Every option of the command: CLI_CONTINUE to run, else the exit status
 * (0 after --help, 2 bad input). */
static int parse_options(int argc, char **argv, struct cont_opts *o)
{
    const char *cmd = "continue";
    struct cli_parsed pr;
    int rc = cli_parse(&cli_cmd_continue, argc, argv, o, &pr);
    if (rc != CLI_CONTINUE)
        return rc;
    if (!cli_given(&cli_cmd_continue, &pr, "to"))
        return cli_bad(cmd, "--to: missing (allowed: the target value of --param, e.g. --to 1.9)");
    if (o->step_max < o->step)
        return cli_bad(cmd, "--max-step %.17g: below --step %.17g (allowed: max-step >= step)",
                       o->step_max, o->step);
    o->cfg = cont_default_config((enum cont_param)o->param, o->to);
    o->cfg.step = o->step;
    o->cfg.step_max = o->step_max;
    o->cfg.max_points = (int)o->max_points;
    o->cfg.switch_branches = !o->no_switch;
    o->cfg.step_min = fmin(1e-10, 0.01 * o->cfg.step);
    return CLI_CONTINUE;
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
                cmd, o->from, cont_param_name((enum cont_param)o->param), cont_param_get(&o->c.p, (enum cont_param)o->param));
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
    fprintf(f, ",\"continued\":\"%s\",\"from\":\"%s\",\"to\":", cont_param_name((enum cont_param)o->param), o->from);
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
        if (e->type == CONT_EV_GRAZING && e->residual > 0) {
            fputs(",\"residual\":", f);
            cli_json_double(f, e->residual);
            fputs(",\"tangency\":{\"phase\":", f);
            cli_json_double(f, e->tangency_phase);
            fprintf(f, ",\"wall\":%d}", e->tangency_wall);
        }
        fputs(",\"orbit_param\":", f);
        cli_json_double(f, cont_param_get(&e->orb.p, r->param));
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
    const char *cmd = "continue";
    static struct cont_opts o;
    int rc = parse_options(argc, argv, &o);
    if (rc != CLI_CONTINUE)
        return rc;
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
    return cli_finish(cmd, 0);
}
