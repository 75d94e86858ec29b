/* saddle.c: transient lifetimes, escape rate, saddle measure and exponents,
 * crisis power law; method in include/saddle.h. */
#include "saddle.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lyap.h"
#include "xalloc.h"

#define GOLDEN 0.6180339887498949   /* (sqrt 5 - 1)/2 */
#define PROFILE_STEPS 200           /* bisection steps of the profile error */

struct saddle_config saddle_default_config(void)
{
    struct saddle_config c;
    c.far_radius = 0.05;
    c.capture_radius = 1e-5;
    c.max_impacts = 100000;
    c.edge = 30;
    c.point_stride = 1;
    return c;
}

void saddle_scratch_init(struct saddle_scratch *s, int max_impacts)
{
    s->cap = max_impacts + 1;
    s->cum = xmalloc(sizeof *s->cum * 3 * (size_t)s->cap);
    s->st = xmalloc(sizeof *s->st * (size_t)s->cap);
}

void saddle_scratch_free(struct saddle_scratch *s)
{
    free(s->cum);
    free(s->st);
    s->cum = 0;
    s->st = 0;
    s->cap = 0;
}

static double dphase(double a, double b)
{
    double d = a - b;
    return d - MODEL_TWO_PI * floor(d / MODEL_TWO_PI + 0.5);
}

/* distance to the nearest target point on the same wall; *which the target */
static double target_distance(const struct saddle_target *tg, int ntg, const struct map_state *x,
                              int *which)
{
    double best = HUGE_VAL;
    int w = map_wall_of(x->v);
    for (int t = 0; t < ntg; t++)
        for (int i = 0; i < tg[t].q; i++) {
            const struct map_state *y = &tg[t].pts[i];
            if (map_wall_of(y->v) != w)
                continue;
            double d = fmax(fabs(y->v - x->v), fabs(dphase(y->phase, x->phase)));
            if (d < best) {
                best = d;
                *which = t;
            }
        }
    return best;
}

/* The first impact of the noiseless orbit from the initial condition
 * (s0, v0, tau0): map_first_impact with the phase reduced. */
static enum map_status first_impact(const struct model_params *p, double s0, double v0,
                                    double tau0, struct map_state *cur,
                                    struct map_step_info *info)
{
    struct map_state ic = {.phase = model_reduce_phase(tau0, 0), .periods = 0, .s = s0, .v = v0};
    return map_first_impact(p, p->alpha, &ic, cur, info);
}

int saddle_lifetime(const struct model_params *p, const struct saddle_target *tg, int ntg,
                    double s0, double v0, double tau0, const struct saddle_config *cfg,
                    struct saddle_scratch *scratch, struct saddle_run *out,
                    struct map_state *pts, int max_pts)
{
    memset(out, 0, sizeof *out);
    out->target = -1;
    if (!p || !cfg || !scratch || ntg < 0 || cfg->max_impacts < 1 ||
        scratch->cap < cfg->max_impacts + 1 || model_params_check(p, 0) != 0 ||
        !(s0 >= -1 && s0 <= 0) || !isfinite(v0) || !isfinite(tau0))
        return -1;
    struct map_state cur, nx;
    struct map_step_info info;
    enum map_status st = first_impact(p, s0, v0, tau0, &cur, &info);
    if (st != MAP_OK && st != MAP_STUCK) {
        out->failed = 1;
        return 0;
    }
    cur.periods = 0;
    struct lyap l;
    lyap_init(&l);
    int last_far = -1, n = 0, captured = 0;
    scratch->cum[0] = scratch->cum[1] = scratch->cum[2] = 0;
    for (;;) {
        scratch->st[n] = cur;
        int which = -1;
        double d = target_distance(tg, ntg, &cur, &which);
        if (!(d <= cfg->far_radius))
            last_far = n;
        if (d <= cfg->capture_radius) {
            captured = 1;
            out->target = which;
            break;
        }
        if (n >= cfg->max_impacts)
            break;
        st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK && st != MAP_STUCK) {
            out->failed = 1;
            break;
        }
        double J[2][2];
        int ok = map_jacobian(p, p->alpha, &cur, &nx, &info, J);
        lyap_add(&l, J, ok, info.delta);
        n++;
        lyap_sums(&l, &scratch->cum[3 * n]);
        scratch->cum[3 * n + 2] = ok == 0 ? l.sum_delta : -1; /* -1 marks a singular step */
        nx.periods = 0;
        cur = nx;
    }
    out->censored = !captured && !out->failed;
    out->lifetime = out->censored ? cfg->max_impacts : last_far + 1;
    if (out->failed)
        return 0;
    int a = cfg->edge, b = out->lifetime - cfg->edge;
    if (b - a > 0 && !out->censored) {
        /* a window with a singular (sticking) step is not on a smooth saddle */
        int clean = 1;
        for (int i = a + 1; i <= b && clean; i++)
            clean = scratch->cum[3 * i + 2] >= 0;
        if (clean) {
            out->window = b - a;
            out->lsum[0] = scratch->cum[3 * b] - scratch->cum[3 * a];
            out->lsum[1] = scratch->cum[3 * b + 1] - scratch->cum[3 * a + 1];
            out->dsum = scratch->cum[3 * b + 2] - scratch->cum[3 * a + 2];
            if (pts) {
                int stride = cfg->point_stride > 0 ? cfg->point_stride : 1;
                for (int i = a; i < b && out->npts < max_pts; i += stride)
                    pts[out->npts++] = scratch->st[i];
            }
        }
    }
    return 0;
}

int saddle_escape_fit(const int *T, const unsigned char *censored, int n, int t0,
                      struct saddle_escape *out)
{
    memset(out, 0, sizeof *out);
    out->t0 = t0;
    double exposure = 0;
    for (int i = 0; i < n; i++) {
        if (T[i] < t0)
            continue;
        out->used++;
        exposure += T[i] - t0;
        if (censored && censored[i])
            out->censored++;
        else
            out->escaped++;
    }
    if (out->escaped < 1)
        return -1;
    double d = out->escaped;
    double pr = d / (d + exposure);
    out->kappa = -log1p(-pr);
    out->kappa_err = pr / sqrt(d * (1 - pr));
    return 0;
}

double saddle_kg_dimension(double lambda1, double lambda2, double kappa, double *du, double *ds)
{
    if (!(lambda1 > 0) || !(lambda2 < 0) || !(kappa >= 0))
        return ((double)NAN);
    double u = 1 - kappa / lambda1, s = (lambda1 - kappa) / -lambda2;
    if (du)
        *du = u;
    if (ds)
        *ds = s;
    return u + s;
}

/* weighted line y = c0 + c1 x; chi^2 returned, covariance of c1 in *var1 */
static double wline(const double *x, const double *y, const double *w, int n, double *c0,
                    double *c1, double *var1)
{
    double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
    for (int i = 0; i < n; i++) {
        S += w[i];
        Sx += w[i] * x[i];
        Sy += w[i] * y[i];
        Sxx += w[i] * x[i] * x[i];
        Sxy += w[i] * x[i] * y[i];
    }
    double D = S * Sxx - Sx * Sx;
    *c1 = (S * Sxy - Sx * Sy) / D;
    *c0 = (Sy - *c1 * Sx) / S;
    *var1 = S / D;
    double chi2 = 0;
    for (int i = 0; i < n; i++) {
        double r = y[i] - *c0 - *c1 * x[i];
        chi2 += w[i] * r * r;
    }
    return chi2;
}

struct pfit {
    const double *a, *tau, *err;
    int n, below;  /* below: the law holds for a > a_c */
    double *x, *y, *w;
};

static double pchi2(struct pfit *f, double ac, double *c0, double *c1, double *var1)
{
    for (int i = 0; i < f->n; i++) {
        double da = f->below ? f->a[i] - ac : ac - f->a[i];
        f->x[i] = log(da);
        f->y[i] = log(f->tau[i]);
        double rel = f->err[i] / f->tau[i];
        f->w[i] = 1 / (rel * rel);
    }
    return wline(f->x, f->y, f->w, f->n, c0, c1, var1);
}

int saddle_power_fit(const double *a, const double *tau, const double *err, int n, double lo,
                     double hi, struct saddle_power *out)
{
    memset(out, 0, sizeof *out);
    if (n < 3 || !(lo < hi))
        return -1;
    double amin = HUGE_VAL, amax = -HUGE_VAL;
    for (int i = 0; i < n; i++) {
        if (!(tau[i] > 0) || !(err[i] > 0))
            return -1;
        amin = fmin(amin, a[i]);
        amax = fmax(amax, a[i]);
    }
    struct pfit f = {a, tau, err, n, hi < amin, 0, 0, 0};
    if (!f.below && !(lo > amax))
        return -1;
    double buf[3 * 256];
    if (n > 256)
        return -1;
    f.x = buf;
    f.y = buf + 256;
    f.w = buf + 512;
    double c0, c1, v1;
    /* golden section on chi^2(a_c) over (lo, hi); a coarse scan first so a
     * non-unimodal profile does not trap it */
    const int scan = 400;
    double bestx = lo, bestc = HUGE_VAL;
    for (int i = 1; i < scan; i++) {
        double x = lo + (hi - lo) * i / scan;
        double c = pchi2(&f, x, &c0, &c1, &v1);
        if (c < bestc) {
            bestc = c;
            bestx = x;
        }
    }
    double xa = fmax(lo, bestx - (hi - lo) / scan), xb = fmin(hi, bestx + (hi - lo) / scan);
    double x1 = xb - GOLDEN * (xb - xa), x2 = xa + GOLDEN * (xb - xa);
    double f1 = pchi2(&f, x1, &c0, &c1, &v1), f2 = pchi2(&f, x2, &c0, &c1, &v1);
    for (int it = 0; it < 200 && xb - xa > 1e-15 * (1 + fabs(xa)); it++) {
        if (f1 < f2) {
            xb = x2;
            x2 = x1;
            f2 = f1;
            x1 = xb - GOLDEN * (xb - xa);
            f1 = pchi2(&f, x1, &c0, &c1, &v1);
        } else {
            xa = x1;
            x1 = x2;
            f1 = f2;
            x2 = xa + GOLDEN * (xb - xa);
            f2 = pchi2(&f, x2, &c0, &c1, &v1);
        }
    }
    double ac = 0.5 * (xa + xb);
    double cmin = pchi2(&f, ac, &c0, &c1, &v1);
    out->ac = ac;
    out->chi2 = cmin;
    out->lnC = c0;
    out->g = -c1;
    out->g_err = sqrt(v1);
    out->n = n;
    /* profile: where chi^2 = cmin + 1 on each side (or the search edge) */
    double e[2];
    for (int side = 0; side < 2; side++) {
        double lo2 = ac, hi2 = side ? hi : lo;
        double ch = pchi2(&f, hi2 - (hi2 - ac) * 1e-12, &c0, &c1, &v1);
        if (ch < cmin + 1) {
            e[side] = fabs(hi2 - ac);
            continue;
        }
        for (int it = 0; it < PROFILE_STEPS && fabs(hi2 - lo2) > 1e-16; it++) {
            double mid = 0.5 * (lo2 + hi2);
            if (pchi2(&f, mid, &c0, &c1, &v1) < cmin + 1)
                lo2 = mid;
            else
                hi2 = mid;
        }
        e[side] = fabs(0.5 * (lo2 + hi2) - ac);
    }
    out->ac_err = fmax(e[0], e[1]);
    /* a poor fit (chi^2 above its degrees of freedom) widens both errors by
     * the scale factor sqrt(chi^2 / dof) */
    if (n > 3 && cmin > n - 3) {
        double sf = sqrt(cmin / (n - 3));
        out->ac_err *= sf;
        out->g_err *= sf;
    }
    pchi2(&f, ac, &c0, &c1, &v1); /* leave the fit at the minimum */
    return 0;
}

int saddle_laminar_run(const struct model_params *p, const struct saddle_target *ghost,
                       double radius, int min_len, double s0, double v0, double tau0,
                       long long transient, long long impacts, struct saddle_laminar *out)
{
    memset(out, 0, sizeof *out);
    if (!p || !ghost || !(radius > 0) || transient < 0 || impacts < 1 ||
        model_params_check(p, 0) != 0 || !(s0 >= -1 && s0 <= 0) || !isfinite(v0) ||
        !isfinite(tau0))
        return -1;
    struct map_state cur, nx;
    struct map_step_info info;
    enum map_status st = first_impact(p, s0, v0, tau0, &cur, &info);
    if (st != MAP_OK && st != MAP_STUCK) {
        out->failed = 1;
        return 0;
    }
    long long run = 0;
    int open = 0; /* the current run started inside the record */
    for (long long n = 0; n < transient + impacts; n++) {
        cur.periods = 0;
        if (n >= transient) {
            int which;
            out->impacts++;
            if (target_distance(ghost, 1, &cur, &which) <= radius) {
                if (run == 0)
                    open = n > transient;
                run++;
            } else {
                if (run >= min_len && open) {
                    out->phases++;
                    out->sum += (double)run;
                    out->sum2 += (double)run * (double)run;
                }
                run = 0;
            }
        }
        st = map_step(p, p->alpha, &cur, &nx, &info);
        if (st != MAP_OK && st != MAP_STUCK) {
            out->failed = 1;
            break;
        }
        cur = nx;
    }
    return 0;
}

static int cmp_u64(const void *a, const void *b)
{
    unsigned long long x = *(const unsigned long long *)a, y = *(const unsigned long long *)b;
    return x < y ? -1 : x > y;
}

double saddle_info_dimension(const struct map_state *pts, int n, const double *eps, int ne,
                             double *err)
{
    if (n < 2 || ne < 2)
        return ((double)NAN);
    unsigned long long *keys = xmalloc(sizeof *keys * (size_t)n);
    double *x = xmalloc(sizeof *x * (size_t)ne), *y = xmalloc(sizeof *y * (size_t)ne);
    for (int k = 0; k < ne; k++) {
        for (int i = 0; i < n; i++) {
            /* box index: v offset by 1e4 boxes keeps both walls' signs apart */
            long long bv = (long long)floor(pts[i].v / eps[k]) + (1LL << 30);
            long long bt = (long long)floor(pts[i].phase / eps[k]);
            keys[i] = ((unsigned long long)bv << 32) | (unsigned long long)(bt & 0xffffffffLL);
        }
        qsort(keys, (size_t)n, sizeof *keys, cmp_u64);
        double S = 0;
        int boxes = 0;
        for (int i = 0; i < n;) {
            int j = i;
            while (j < n && keys[j] == keys[i])
                j++;
            double pr = (double)(j - i) / n;
            S += pr * log(pr);
            boxes++;
            i = j;
        }
        /* Miller-Madow: the plug-in entropy is low by (boxes - 1)/(2n) */
        S -= (boxes - 1) / (2.0 * n);
        x[k] = log(eps[k]);
        y[k] = S;
    }
    double *w = xmalloc(sizeof *w * (size_t)ne);
    for (int k = 0; k < ne; k++)
        w[k] = 1;
    double c0, c1, v1;
    double chi2 = wline(x, y, w, ne, &c0, &c1, &v1);
    if (err)
        *err = ne > 2 ? sqrt(chi2 / (ne - 2) * v1) : ((double)NAN);
    free(keys);
    free(x);
    free(y);
    free(w);
    return c1;
}
