/* common.c: option parsing and JSON helpers shared by the subcommands. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void cli_common_defaults(struct cli_common *c)
{
    c->p = model_paper_params();
    c->sigma = 0;
    c->seed = 1;
    c->s0 = -0.5;
    c->v0 = 0.5;
    c->tau0 = 1.0;
}

int cli_bad(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "rattle %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 2;
}

int cli_parse_double(const char *cmd, const char *opt, const char *arg, double lo,
                     double hi, int lo_open, int hi_open, const char *allowed,
                     double *out)
{
    char *end = 0;
    errno = 0;
    double x = arg && *arg ? strtod(arg, &end) : ((double)NAN);
    if (!arg || !*arg || end == arg || *end != '\0')
        return cli_bad(cmd, "--%s '%s': not a number (allowed: %s)", opt, arg ? arg : "", allowed);
    if (!isfinite(x))
        return cli_bad(cmd, "--%s '%s': not a finite number (allowed: %s)", opt, arg, allowed);
    if ((lo_open ? !(x > lo) : !(x >= lo)) || (hi_open ? !(x < hi) : !(x <= hi)))
        return cli_bad(cmd, "--%s '%s': out of range (allowed: %s)", opt, arg, allowed);
    *out = x;
    return 0;
}

int cli_parse_count(const char *cmd, const char *opt, const char *arg, long long min,
                    long long max, long long *out)
{
    char *end = 0;
    errno = 0;
    long long x = 0;
    int ok = arg && *arg && (arg[0] == '-' || arg[0] == '+' || (arg[0] >= '0' && arg[0] <= '9'));
    if (ok) {
        x = strtoll(arg, &end, 10);
        ok = end != arg && *end == '\0';
        if (ok && errno == ERANGE)
            return cli_bad(cmd, "--%s '%s': out of range (allowed: %lld to %lld)", opt, arg, min, max);
    }
    if (!ok)
        return cli_bad(cmd, "--%s '%s': not a whole number (allowed: %lld to %lld)", opt,
                       arg ? arg : "", min, max);
    if (x < min || x > max)
        return cli_bad(cmd, "--%s '%s': out of range (allowed: %lld to %lld)", opt, arg, min, max);
    *out = x;
    return 0;
}

int cli_parse_u64(const char *cmd, const char *opt, const char *arg, uint64_t *out)
{
    char *end = 0;
    errno = 0;
    int ok = arg && arg[0] >= '0' && arg[0] <= '9';
    unsigned long long x = 0;
    if (ok) {
        x = strtoull(arg, &end, 10);
        ok = *end == '\0';
        if (ok && errno == ERANGE)
            return cli_bad(cmd, "--%s '%s': out of range (allowed: 0 to 18446744073709551615)", opt, arg);
    }
    if (!ok)
        return cli_bad(cmd, "--%s '%s': not a whole number (allowed: 0 to 18446744073709551615)",
                       opt, arg ? arg : "");
    *out = (uint64_t)x;
    return 0;
}

/* "LO:HI" with finite LO < HI and |LO|, |HI| <= lim. */
int cli_parse_range(const char *cmd, const char *opt, const char *arg, double lim, double *lo, double *hi)
{
    const char *colon = arg ? strchr(arg, ':') : 0;
    char *end;
    if (!colon)
        return cli_bad(cmd, "--%s '%s': not a range (allowed: LO:HI with LO < HI)", opt,
                       arg ? arg : "");
    errno = 0;
    double a = strtod(arg, &end);
    int ok = end != arg && end == colon;
    double b = ok ? strtod(colon + 1, &end) : 0;
    ok = ok && end != colon + 1 && *end == '\0';
    if (!ok)
        return cli_bad(cmd, "--%s '%s': not a range of two numbers (allowed: LO:HI with LO < HI)",
                       opt, arg);
    if (!isfinite(a) || !isfinite(b) || fabs(a) > lim || fabs(b) > lim)
        return cli_bad(cmd, "--%s '%s': out of range (allowed: |LO|, |HI| <= %g)", opt, arg, lim);
    if (!(a < b))
        return cli_bad(cmd, "--%s '%s': empty or inverted range (allowed: LO:HI with LO < HI)",
                       opt, arg);
    *lo = a;
    *hi = b;
    return 0;
}

int cli_common_option(const char *cmd, struct cli_common *c, int opt, const char *arg)
{
    int rc;
    switch (opt) {
    case CLI_OPT_ALPHA:
        rc = cli_parse_double(cmd, "alpha", arg, 0, 1e6, 0, 0, "0 <= alpha <= 1e6", &c->p.alpha);
        break;
    case CLI_OPT_BETA:
        rc = cli_parse_double(cmd, "beta", arg, 0, 1e3, 1, 0, "0 < beta <= 1000", &c->p.beta);
        break;
    case CLI_OPT_GAMMA:
        rc = cli_parse_double(cmd, "gamma", arg, -1e6, 1e6, 0, 0, "-1e6 <= gamma <= 1e6", &c->p.gamma);
        break;
    case CLI_OPT_R:
        rc = cli_parse_double(cmd, "r", arg, 0, 1, 1, 1, "0 < r < 1", &c->p.r);
        break;
    case CLI_OPT_SIGMA:
        rc = cli_parse_double(cmd, "sigma", arg, 0, 1, 0, 1, "0 <= sigma < 1", &c->sigma);
        break;
    case CLI_OPT_SEED:
        rc = cli_parse_u64(cmd, "seed", arg, &c->seed);
        break;
    case CLI_OPT_S0:
        rc = cli_parse_double(cmd, "s0", arg, -1, 0, 0, 0, "-1 <= s0 <= 0", &c->s0);
        break;
    case CLI_OPT_V0:
        rc = cli_parse_double(cmd, "v0", arg, -1e6, 1e6, 0, 0, "-1e6 <= v0 <= 1e6", &c->v0);
        break;
    case CLI_OPT_TAU0:
        rc = cli_parse_double(cmd, "tau0", arg, -1e9, 1e9, 0, 0, "-1e9 <= tau0 <= 1e9", &c->tau0);
        break;
    default:
        return 0;
    }
    return rc ? 2 : 1;
}

int cli_unknown_option(const char *cmd, int argc, char **argv)
{
    /* optind has moved past the offending word */
    const char *w = (optind - 1 >= 0 && optind - 1 < argc) ? argv[optind - 1] : "?";
    if (optopt && optopt < 256)
        return cli_bad(cmd, "unknown or incomplete option '-%c' (see rattle %s --help)", optopt, cmd);
    return cli_bad(cmd, "unknown option or missing value: '%s' (see rattle %s --help)", w, cmd);
}

int cli_stray_argument(const char *cmd, const char *arg)
{
    return cli_bad(cmd, "unexpected argument '%s' (see rattle %s --help)", arg, cmd);
}

void cli_json_double(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.17g", x);
    else
        fputs("null", f);
}

void cli_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

void cli_json_params(FILE *f, const struct cli_common *c)
{
    fputs("\"params\":{\"alpha\":", f);
    cli_json_double(f, c->p.alpha);
    fputs(",\"beta\":", f);
    cli_json_double(f, c->p.beta);
    fputs(",\"gamma\":", f);
    cli_json_double(f, c->p.gamma);
    fputs(",\"r\":", f);
    cli_json_double(f, c->p.r);
    fputs(",\"sigma\":", f);
    cli_json_double(f, c->sigma);
    fprintf(f, ",\"seed\":%llu", (unsigned long long)c->seed);
    fputs(",\"s0\":", f);
    cli_json_double(f, c->s0);
    fputs(",\"v0\":", f);
    cli_json_double(f, c->v0);
    fputs(",\"tau0\":", f);
    cli_json_double(f, c->tau0);
    fputc('}', f);
}

void cli_getopt_reset(void)
{
    optind = 1;
    opterr = 0;
    optopt = 0;
}
