/* hop_rare.c: the `rattle hop --rare` part: escape rates by adaptive
 * multilevel splitting (rare.h) for each sigma and each periodic attractor,
 * and their JSON / CSV fields. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "rare.h"
#include "xalloc.h"

/* The target of X: the next periodic attractor in label order (with A and
 * B only, the other one). */
static int other_of(const struct attr_set *set, int x)
{
    for (int k = 1; k < set->n; k++) {
        int y = (x + k) % set->n;
        if (set->a[y].kind == ATTR_PERIODIC)
            return y;
    }
    return -1;
}

double *cli_hop_rare(const struct attr_set *set, const struct model_params *p,
                     const double *sig, int nsig, double tol, int confirm, uint64_t seed,
                     int threads, int quiet)
{
    double *out = xmalloc(sizeof(double) * 3 * (size_t)(nsig * (set->n ? set->n : 1)));
    for (int j = 0; j < nsig; j++)
        for (int i = 0; i < set->n; i++) {
            double *c = out + 3 * (j * set->n + i);
            c[0] = c[1] = c[2] = (double)NAN;
            int y = set->a[i].kind == ATTR_PERIODIC ? other_of(set, i) : -1;
            if (y < 0)
                continue;
            struct rare_gear g = {*p, sig[j], &set->a[i].cyc, &set->a[y].cyc, tol, confirm};
            struct rare_gear_state st;
            struct rare_system sys;
            rare_gear_system(&g, &st, &sys);
            struct rare_config cfg = rare_default_config();
            cfg.seed = seed;
            cfg.threads = threads;
            struct rare_result r;
            double t0 = jobs_now();
            if (rare_estimate(&sys, &cfg, &r) != 0)
                continue;
            c[0] = r.rate;
            c[1] = r.rate_lo;
            c[2] = r.rate_hi;
            if (!quiet)
                fprintf(stderr, "rattle hop: rare: sigma %g, %s -> %s: %.3g per impact "
                        "[%.3g, %.3g] (flux %.3g x p %.3g +- %.2g; %d replicas x %d particles, "
                        "%d died out; %.1f s)\n", sig[j], set->a[i].label, set->a[y].label,
                        r.rate, r.rate_lo, r.rate_hi, r.flux, r.p, r.p_se, r.replicas,
                        r.particles, r.extinct, jobs_now() - t0);
        }
    return out;
}

void cli_hop_rare_json(FILE *f, const struct attr_set *set, const double *row)
{
    const char *key[2] = {"escape_rate", "escape_rate_ci"};
    for (int m = 0; m < 2; m++) {
        fprintf(f, ",\"%s\":{", key[m]);
        int first = 1;
        for (int i = 0; i < set->n; i++) {
            if (set->a[i].kind != ATTR_PERIODIC)
                continue;
            fputs(first ? "" : ",", f);
            cli_json_string(f, set->a[i].label);
            fputc(':', f);
            const double *c = row + 3 * i;
            if (m == 0) {
                cli_json_double(f, c[0]);
            } else {
                fputc('[', f);
                cli_json_double(f, c[1]);
                fputc(',', f);
                cli_json_double(f, c[2]);
                fputc(']', f);
            }
            first = 0;
        }
        fputc('}', f);
    }
}

void cli_hop_rare_csv(FILE *f, const struct attr_set *set, const double *row)
{
    for (int i = 0; i < set->n; i++) {
        if (set->a[i].kind != ATTR_PERIODIC)
            continue;
        for (int k = 0; k < 3; k++) {
            fputc(',', f);
            if (row && isfinite(row[3 * i + k]))
                fprintf(f, "%.6g", row[3 * i + k]);
        }
    }
}

void cli_hop_rare_csv_header(FILE *f, const struct attr_set *set)
{
    for (int i = 0; i < set->n; i++)
        if (set->a[i].kind == ATTR_PERIODIC)
            fprintf(f, ",escape_rate_%s,escape_rate_%s_lo,escape_rate_%s_hi", set->a[i].label,
                    set->a[i].label, set->a[i].label);
}
