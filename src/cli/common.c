/* common.c: number parsing, messages, the final flush and the JSON writers
 * shared by the subcommands. */
#include "cli.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void cli_common_defaults(struct cli_common *c)
{
    c->p = model_paper_params();
    c->sigma = 0;
    c->seed = 1;
    c->s0 = MODEL_DEFAULT_S0;
    c->v0 = MODEL_DEFAULT_V0;
    c->tau0 = MODEL_DEFAULT_TAU0;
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

int cli_finish(const char *cmd, int status)
{
    errno = 0;
    if (fflush(stdout) != 0 || ferror(stdout)) {
        int e = errno ? errno : EIO;
        clearerr(stdout);
        if (status != 0)
            return status; /* the failure was reported already */
        fprintf(stderr, "rattle%s%s: cannot write to stdout: %s\n", cmd ? " " : "",
                cmd ? cmd : "", strerror(e));
        return 1;
    }
    return status;
}

/* Number syntax shared by the command line and the files we read: strtod's
 * syntax without leading blanks (strtod skips them, strtoll must agree),
 * finite, and no underflow (strtod sets ERANGE for a result that rounds to
 * zero or to a subnormal: 1e-999 is not silently 0). */
static int real_syntax(const char *s, double *out, int *underflow)
{
    char *end = 0;
    *underflow = 0;
    if (!s || !*s || (*s != '-' && *s != '+' && *s != '.' && (*s < '0' || *s > '9')))
        return -1;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0')
        return -1;
    if (errno == ERANGE && fabs(x) < DBL_MIN) {
        *underflow = 1;
        return -1;
    }
    *out = x;
    return 0;
}

int cli_num_real(const char *s, double *out)
{
    double x;
    int uf;
    if (real_syntax(s, &x, &uf) != 0 || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

int cli_num_count(const char *s, long long lo, long long hi, long long *out)
{
    if (!s || !((*s >= '0' && *s <= '9') || (*s == '-' && s[1] >= '0' && s[1] <= '9')))
        return -1;
    char *end = 0;
    errno = 0;
    long long x = strtoll(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || x < lo || x > hi)
        return -1;
    *out = x;
    return 0;
}

int cli_num_u64(const char *s, uint64_t *out)
{
    if (!s || *s < '0' || *s > '9')
        return -1;
    char *end = 0;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return -1;
    *out = (uint64_t)x;
    return 0;
}

int cli_parse_double(const char *cmd, const char *opt, const char *arg, double lo,
                     double hi, int lo_open, int hi_open, const char *allowed,
                     double *out)
{
    double x = 0;
    int uf = 0;
    if (real_syntax(arg, &x, &uf) != 0) {
        if (uf)
            return cli_bad(cmd, "--%s '%s': too close to 0, below the smallest normal double "
                           "(allowed: %s)", opt, arg, allowed);
        return cli_bad(cmd, "--%s '%s': not a number (allowed: %s)", opt, arg ? arg : "", allowed);
    }
    if (!isfinite(x))
        return cli_bad(cmd, "--%s '%s': not a finite number (allowed: %s)", opt, arg, allowed);
    if ((lo_open ? !(x > lo) : !(x >= lo)) || (hi_open ? !(x < hi) : !(x <= hi)))
        return cli_bad(cmd, "--%s '%s': out of range (allowed: %s)", opt, arg, allowed);
    *out = x;
    return 0;
}

int cli_parse_count_allowed(const char *cmd, const char *opt, const char *arg, long long min,
                            long long max, const char *allowed, long long *out)
{
    char range[64];
    if (!allowed) {
        snprintf(range, sizeof range, "%lld to %lld", min, max);
        allowed = range;
    }
    char *end = 0;
    errno = 0;
    long long x = 0;
    int ok = arg && *arg && (arg[0] == '-' || arg[0] == '+' || (arg[0] >= '0' && arg[0] <= '9'));
    if (ok) {
        x = strtoll(arg, &end, 10);
        ok = end != arg && *end == '\0';
        if (ok && errno == ERANGE)
            return cli_bad(cmd, "--%s '%s': out of range (allowed: %s)", opt, arg, allowed);
    }
    if (!ok)
        return cli_bad(cmd, "--%s '%s': not a whole number (allowed: %s)", opt, arg ? arg : "",
                       allowed);
    if (x < min || x > max)
        return cli_bad(cmd, "--%s '%s': out of range (allowed: %s)", opt, arg, allowed);
    *out = x;
    return 0;
}

int cli_parse_count(const char *cmd, const char *opt, const char *arg, long long min,
                    long long max, long long *out)
{
    return cli_parse_count_allowed(cmd, opt, arg, min, max, 0, out);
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
    if (!colon)
        return cli_bad(cmd, "--%s '%s': not a range (allowed: LO:HI with LO < HI)", opt,
                       arg ? arg : "");
    char left[64];
    size_t l = (size_t)(colon - arg);
    double a = 0, b = 0;
    int uf = 0, ok = l > 0 && l < sizeof left;
    if (ok) {
        memcpy(left, arg, l);
        left[l] = 0;
        ok = real_syntax(left, &a, &uf) == 0 && real_syntax(colon + 1, &b, &uf) == 0;
    }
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

/* Shortest round trip.  %.17g always reads back as the same double (IEEE
 * binary64 needs at most 17 significant digits).  If some shorter decimal
 * d of at most 15 digits reads back as x, then %.15g prints d: x is within
 * half an ulp (a relative 1.1e-16) of d, well inside half a unit of the
 * 15th digit, so rounding x to 15 digits gives d again and %g drops the
 * trailing zeros.  So the first of 15, 16, 17 digits that reads back is the
 * shortest text. */
const char *cli_shortest(char *buf, size_t n, double x)
{
    for (int prec = 15; prec < 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, 0) == x)
            return buf;
    }
    snprintf(buf, n, "%.17g", x);
    return buf;
}

void cli_json_double(FILE *f, double x)
{
    char buf[40];
    if (isfinite(x))
        fputs(cli_shortest(buf, sizeof buf, x), f);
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
        else if (ch < 0x20 || ch == 0x7f)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

void cli_json_model(FILE *f, const struct model_params *p)
{
    fputs("\"alpha\":", f);
    cli_json_double(f, p->alpha);
    fputs(",\"beta\":", f);
    cli_json_double(f, p->beta);
    fputs(",\"gamma\":", f);
    cli_json_double(f, p->gamma);
    fputs(",\"r\":", f);
    cli_json_double(f, p->r);
}

void cli_json_params(FILE *f, const struct cli_common *c)
{
    fputs("\"params\":{", f);
    cli_json_model(f, &c->p);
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
