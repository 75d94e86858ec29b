/* opt.c: the table-driven option parser and the --help generator (cli.h).
 * One table per command says everything about an option: its name, type,
 * default, range, help line and environment variable; this file turns it
 * into getopt_long's table, applies defaults and checks values. */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "outfile.h"

#define C(field) offsetof(struct cli_common, field)
const struct cli_opt cli_common_opts[] = {
    {"alpha", CLI_REAL, C(p.alpha), "A", "1.985", "driving amplitude", .lo = 0, .hi = 1e6,
     .allowed = "0 <= alpha <= 1e6"},
    {"beta", CLI_REAL, C(p.beta), "B", "0.1", "damping", .lo = 0, .hi = 1e3,
     .flags = CLI_LO_OPEN, .allowed = "0 < beta <= 1000"},
    {"gamma", CLI_REAL, C(p.gamma), "G", "0.1", "oil-splash torque", .lo = -1e6, .hi = 1e6,
     .allowed = "-1e6 <= gamma <= 1e6"},
    {"r", CLI_REAL, C(p.r), "R", "0.95", "restitution", .lo = 0, .hi = 1,
     .flags = CLI_LO_OPEN | CLI_HI_OPEN, .allowed = "0 < r < 1"},
    {"sigma", CLI_REAL, C(sigma), "S", "0", "parametric noise level", .lo = 0, .hi = 1,
     .flags = CLI_HI_OPEN, .allowed = "0 <= sigma < 1"},
    {"seed", CLI_U64, C(seed), "N", "1", "noise seed", .flags = 0},
    {"s0", CLI_REAL, C(s0), "S", "-0.5", "initial position", .lo = -1, .hi = 0,
     .allowed = "-1 <= s0 <= 0"},
    {"v0", CLI_REAL, C(v0), "V", "0.5", "initial velocity", .lo = -1e6, .hi = 1e6,
     .allowed = "-1e6 <= v0 <= 1e6"},
    {"tau0", CLI_REAL, C(tau0), "T", "1", "initial phase", .lo = -1e9, .hi = 1e9,
     .allowed = "-1e9 <= tau0 <= 1e9"},
    {0},
};
#undef C
const struct cli_choice cli_theme_choices[] = {{"dark", 0}, {"light", 1}, {0, 0}};
const struct cli_choice cli_depth_choices[] = {
    {"auto", -1}, {"256", 256}, {"8", 8}, {"none", 0}, {"0", 0}, {0, 0}};

enum { N_COMMON = 9, VAL_OWN = 1000, VAL_COMMON = 2000 };

static int count_opts(const struct cli_opt *t)
{
    int n = 0;
    while (t && t[n].name)
        n++;
    return n;
}

static const struct cli_opt *own_named(const struct cli_command *cmd, const char *name, int *idx)
{
    for (int i = 0; cmd->opts && cmd->opts[i].name; i++)
        if (!strcmp(cmd->opts[i].name, name)) {
            if (idx)
                *idx = i;
            return &cmd->opts[i];
        }
    return 0;
}

/* 1 if common option j is taken by cmd and not replaced by an own one. */
static int common_used(const struct cli_command *cmd, int j)
{
    return (cmd->common & (1u << j)) && !own_named(cmd, cli_common_opts[j].name, 0);
}

/* A bound as a person writes it: 1e9 rather than 1000000000. */
static void nice_num(char *buf, size_t n, double x)
{
    if (x == floor(x) && fabs(x) < 1e6) {
        snprintf(buf, n, "%.0f", x);
        return;
    }
    char tmp[40];
    snprintf(tmp, sizeof tmp, "%g", x);
    char *e = strchr(tmp, 'e');
    if (e) { /* 1e+09 -> 1e9 */
        char *s = e + 1, *d = e + 1;
        if (*s == '+')
            s++;
        else if (*s == '-')
            *d++ = *s++;
        while (*s == '0' && s[1])
            s++;
        memmove(d, s, strlen(s) + 1);
    }
    snprintf(buf, n, "%s", tmp);
}

/* What an option allows, in words, for --help and the man page. */
static void allowed_text(const struct cli_opt *o, char *buf, size_t n)
{
    char a[40], b[40];
    buf[0] = 0;
    switch (o->type) {
    case CLI_REAL:
    case CLI_STRING:
    case CLI_CUSTOM:
    case CLI_OUTPUT:
    case CLI_DIR:
        snprintf(buf, n, "%s", o->allowed ? o->allowed : "");
        break;
    case CLI_COUNT:
        if (o->allowed) {
            snprintf(buf, n, "%s", o->allowed);
        } else {
            nice_num(a, sizeof a, o->lo);
            nice_num(b, sizeof b, o->hi);
            snprintf(buf, n, "%s .. %s", a, b);
        }
        break;
    case CLI_U64:
        snprintf(buf, n, "0 .. 2^64-1");
        break;
    case CLI_RANGE:
        nice_num(b, sizeof b, o->hi);
        snprintf(buf, n, "LO < HI, |LO|, |HI| <= %s", b);
        break;
    case CLI_CHOICE: {
        size_t k = 0;
        for (const struct cli_choice *c = o->choices; c && c->name && k + 1 < n; c++)
            k += (size_t)snprintf(buf + k, n - k, "%s%s", c == o->choices ? "" : ", ", c->name);
        break;
    }
    default:
        break;
    }
}

/* Stores the value of option o given as arg (label: how messages name it). */
static int set_value(const char *cmd, const struct cli_opt *o, const char *label,
                     const char *arg, char *base)
{
    void *dst = base + o->off;
    char allowed[160];
    allowed_text(o, allowed, sizeof allowed);
    switch (o->type) {
    case CLI_FLAG:
        *(int *)dst = 1;
        return 0;
    case CLI_REAL:
        return cli_parse_double(cmd, label, arg, o->lo, o->hi, !!(o->flags & CLI_LO_OPEN),
                                !!(o->flags & CLI_HI_OPEN), allowed, (double *)dst);
    case CLI_COUNT:
        return cli_parse_count(cmd, label, arg, (long long)o->lo, (long long)o->hi,
                               (long long *)dst);
    case CLI_U64:
        return cli_parse_u64(cmd, label, arg, (uint64_t *)dst);
    case CLI_RANGE: {
        double *d = dst;
        return cli_parse_range(cmd, label, arg, o->hi, &d[0], &d[1]);
    }
    case CLI_CHOICE:
        for (const struct cli_choice *c = o->choices; c && c->name; c++)
            if (!strcmp(c->name, arg)) {
                *(int *)dst = c->value;
                return 0;
            }
        return cli_bad(cmd, "--%s '%s': unknown %s (allowed: %s)", label, arg, o->name, allowed);
    case CLI_STRING:
    case CLI_OUTPUT:
        *(const char **)dst = arg;
        return 0;
    case CLI_DIR: {
        struct stat st;
        const char *why = 0;
        if (!*arg)
            why = "empty directory name";
        else if (stat(arg, &st) != 0)
            why = errno == ENOENT ? "no such directory" : strerror(errno);
        else if (!S_ISDIR(st.st_mode))
            why = "not a directory";
        else if (access(arg, W_OK | X_OK) != 0)
            why = "directory not writable";
        if (why)
            return cli_bad(cmd, "--%s '%s': %s (allowed: an existing writable directory)",
                           label, arg, why);
        *(const char **)dst = arg;
        return 0;
    }
    case CLI_CUSTOM:
        return o->parse(cmd, arg, dst);
    case CLI_REFUSE:
        return cli_bad(cmd, "--%s '%s': %s", label, arg, o->allowed ? o->allowed : "not accepted");
    default:
        return cli_bad(cmd, "--%s: bad option table", label);
    }
}

/* Defaults, then the environment. */
static int apply_defaults(const struct cli_command *cmd, char *base)
{
    char label[96];
    for (int pass = 0; pass < 2; pass++)
        for (int j = 0; j < N_COMMON + (cmd->opts ? count_opts(cmd->opts) : 0); j++) {
            const struct cli_opt *o;
            char *b = base;
            if (j < N_COMMON) {
                if (!common_used(cmd, j))
                    continue;
                o = &cli_common_opts[j];
                b = base + cmd->common_off;
            } else {
                o = &cmd->opts[j - N_COMMON];
            }
            const char *v = pass == 0 ? o->def : (o->env ? getenv(o->env) : 0);
            if (!v || o->type == CLI_REFUSE)
                continue;
            if (o->type == CLI_FLAG) {
                if (pass == 1 && *v && strcmp(v, "0"))
                    *(int *)(b + o->off) = 1;
                continue;
            }
            if (pass == 1 && !*v)
                continue; /* an empty variable is unset */
            if (pass == 1)
                snprintf(label, sizeof label, "%s (from %s)", o->name, o->env);
            else
                snprintf(label, sizeof label, "%s", o->name);
            if (set_value(cmd->name, o, label, v, b) != 0)
                return 2;
        }
    return 0;
}

static int unknown_option(const char *cmd, int argc, char **argv)
{
    /* optind has moved past the offending word */
    const char *w = (optind - 1 >= 0 && optind - 1 < argc) ? argv[optind - 1] : "?";
    if (optopt && optopt < 256)
        return cli_bad(cmd, "unknown or incomplete option '-%c' (see rattle %s --help)", optopt, cmd);
    return cli_bad(cmd, "unknown option or missing value: '%s' (see rattle %s --help)", w, cmd);
}

/* Output paths: writable, and no file named by two options. */
static int check_outputs(const struct cli_command *cmd, const struct cli_parsed *pr)
{
    int n = count_opts(cmd->opts);
    for (int i = 0; i < n; i++) {
        const struct cli_opt *o = &cmd->opts[i];
        const char *v = pr->raw[i];
        if (o->type != CLI_OUTPUT || !v)
            continue;
        const char *why = 0;
        if ((o->flags & CLI_NO_STDOUT) && !strcmp(v, "-"))
            return cli_bad(cmd->name, "--%s '-': written to a file, not to stdout (allowed: "
                           "a file path)", o->name);
        if (outfile_check(v, &why) != 0)
            return cli_bad(cmd->name, "--%s '%s': %s (allowed: %s)", o->name, v, why,
                           o->flags & CLI_NO_STDOUT ? "a writable file path"
                                                    : "a writable file path, or - for stdout");
        for (int k = 0; k < i; k++)
            if (cmd->opts[k].type == CLI_OUTPUT && pr->raw[k] && outfile_same(pr->raw[k], v))
                return cli_bad(cmd->name, "--%s '%s' and --%s '%s': the same file (allowed: "
                               "one file per output)", cmd->opts[k].name, pr->raw[k], o->name, v);
    }
    return 0;
}

int cli_parse(const struct cli_command *cmd, int argc, char **argv, void *args,
              struct cli_parsed *pr)
{
    char *base = args;
    int nown = count_opts(cmd->opts);
    memset(pr, 0, sizeof *pr);
    if (cmd->size)
        memset(args, 0, cmd->size);
    if (nown > CLI_MAX_OPTS)
        return cli_bad(cmd->name, "too many options in the table");
    if (cmd->common)
        cli_common_defaults((struct cli_common *)(void *)(base + cmd->common_off));
    if (apply_defaults(cmd, base) != 0)
        return 2;

    struct option lo[CLI_MAX_OPTS + N_COMMON + 2];
    int k = 0;
    for (int j = 0; j < N_COMMON; j++)
        if (common_used(cmd, j))
            lo[k++] = (struct option){cli_common_opts[j].name, required_argument, 0, VAL_COMMON + j};
    for (int i = 0; i < nown; i++)
        lo[k++] = (struct option){cmd->opts[i].name,
                                  cmd->opts[i].type == CLI_FLAG ? no_argument : required_argument,
                                  0, VAL_OWN + i};
    lo[k++] = (struct option){"help", no_argument, 0, 'h'};
    lo[k] = (struct option){0, 0, 0, 0};

    optind = 1;
    opterr = 0;
    optopt = 0;
    int opt;
    while ((opt = getopt_long(argc, argv, ":h", lo, 0)) != -1) {
        if (opt == 'h') {
            cli_usage(stdout, cmd);
            return cli_finish(cmd->name, 0);
        }
        if (opt >= VAL_COMMON && opt < VAL_COMMON + N_COMMON) {
            int j = opt - VAL_COMMON;
            pr->craw[j] = optarg;
            if (set_value(cmd->name, &cli_common_opts[j], cli_common_opts[j].name, optarg,
                          base + cmd->common_off))
                return 2;
            continue;
        }
        if (opt >= VAL_OWN && opt < VAL_OWN + nown) {
            const struct cli_opt *o = &cmd->opts[opt - VAL_OWN];
            pr->raw[opt - VAL_OWN] = optarg ? optarg : "";
            if (set_value(cmd->name, o, o->name, optarg ? optarg : "", base))
                return 2;
            continue;
        }
        return unknown_option(cmd->name, argc, argv);
    }
    pr->operands = argv + optind;
    pr->noperands = argc - optind;
    if (cmd->operands_max >= 0 && pr->noperands > cmd->operands_max)
        return cli_bad(cmd->name, "unexpected argument '%s' (see rattle %s --help)",
                       argv[optind + cmd->operands_max], cmd->name);
    return check_outputs(cmd, pr) ? 2 : CLI_CONTINUE;
}

int cli_given(const struct cli_command *cmd, const struct cli_parsed *pr, const char *name)
{
    int i;
    if (own_named(cmd, name, &i))
        return pr->raw[i] != 0;
    for (int j = 0; j < N_COMMON; j++)
        if (!strcmp(cli_common_opts[j].name, name))
            return pr->craw[j] != 0;
    return 0;
}

/* ------------------------------------------------------------- --help */

/* "  --name ARG" padded, then the help, default and range. */
static void usage_line(FILE *f, const struct cli_opt *o)
{
    char head[64], allowed[160], tail[320];
    snprintf(head, sizeof head, "  --%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
    allowed_text(o, allowed, sizeof allowed);
    size_t k = (size_t)snprintf(tail, sizeof tail, "%s", o->help ? o->help : "");
    if (o->def && o->type != CLI_FLAG)
        k += (size_t)snprintf(tail + k, sizeof tail - k, " (%s)", o->def);
    if (*allowed && k < sizeof tail)
        snprintf(tail + k, sizeof tail - k, ", %s", allowed);
    if (strlen(head) < 20)
        fprintf(f, "%-20s%s\n", head, tail);
    else
        fprintf(f, "%s\n%-20s%s\n", head, "", tail);
}

void cli_usage(FILE *f, const struct cli_command *cmd)
{
    int main_cmd = !strcmp(cmd->name, "explore");
    if (main_cmd)
        fprintf(f, "usage: rattle %s   (or: rattle explore %s)\n", cmd->synopsis, cmd->synopsis);
    else
        fprintf(f, "usage: rattle %s %s\n", cmd->name, cmd->synopsis);
    if (cmd->description)
        fprintf(f, "\n%s", cmd->description);
    if (cmd->more)
        cmd->more(f);
    fputs("\nOptions:\n", f);
    for (int i = 0; cmd->opts && cmd->opts[i].name; i++)
        if (!(cmd->opts[i].flags & CLI_HIDDEN) && cmd->opts[i].type != CLI_REFUSE)
            usage_line(f, &cmd->opts[i]);
    fputs("  -h, --help        this text\n", f);
    int any = 0;
    for (int j = 0; j < N_COMMON; j++)
        if (common_used(cmd, j)) {
            if (!any++)
                fputs("\nModel options (defaults: the paper's):\n", f);
            usage_line(f, &cli_common_opts[j]);
        }
    if (cmd->notes)
        fprintf(f, "\n%s", cmd->notes);
    any = 0;
    for (int i = 0; cmd->opts && cmd->opts[i].name; i++)
        if (cmd->opts[i].env) {
            if (!any++)
                fputs("\nEnvironment (the options override it):\n", f);
            fprintf(f, "  %-18s as --%s\n", cmd->opts[i].env, cmd->opts[i].name);
        }
    if (main_cmd)
        fputs("  NO_COLOR          set: no colour (as --depth none)\n", f);
    fprintf(f, "\nExit status: %s\n",
            cmd->exit_status ? cmd->exit_status
                             : "0 ok; 1 a run-time failure (message on stderr); 2 bad input; "
                               "128+N ended by signal N.");
    if (cmd->examples)
        fprintf(f, "\nExamples:\n%s", cmd->examples);
}
