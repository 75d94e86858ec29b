/* hop.c: the residence/hop tracker and the basin lookup grid; the rule and
 * its definitions are in include/hop.h.
 *
 * Method: a state machine over the proximity labels, O(1) per impact.  A
 * stay's end is known only K impacts after its last labelled impact, so
 * the machine keeps the stay's first and last labelled impact and settles
 * its time when it ends; summaries add the open stay up to its last
 * labelled impact.  All lengths are integer impact counts (exact); only the
 * residence moments are doubles (exact up to 2^53 impacts).
 */
#include "hop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

int hop_rule_check(const struct hop_rule *r, const char **why)
{
    const char *w = 0;
    if (!(r->tol > 0 && r->tol <= 1))
        w = "tolerance must be in (0, 1]";
    else if (r->confirm < 1 || r->confirm > 1000000)
        w = "confirmation count must be in [1, 1000000]";
    if (why)
        *why = w;
    return w ? -1 : 0;
}

double hop_max_tol(const struct attr_set *set)
{
    double best = HUGE_VAL;
    for (int i = 0; i < set->n; i++)
        for (int j = i + 1; j < set->n; j++) {
            if (set->a[i].kind != ATTR_PERIODIC || set->a[j].kind != ATTR_PERIODIC)
                continue;
            for (int k = 0; k < set->a[j].cyc.q; k++) {
                double d = cycle_distance(&set->a[i].cyc, &set->a[j].cyc.pts[k]);
                if (d < best)
                    best = d;
            }
        }
    return 0.5 * best;
}

int hop_init(struct hop_tracker *t, const struct hop_rule *rule, int nattr)
{
    memset(t, 0, sizeof *t);
    if (hop_rule_check(rule, 0) != 0 || nattr < 1 || nattr > HOP_MAX_ATTR)
        return -1;
    t->rule = *rule;
    t->nattr = nattr;
    t->stay = HOP_NONE;
    t->cand = HOP_NONE;
    t->res = HOP_NONE;
    t->last_label = HOP_NONE;
    return 0;
}

int hop_hist_bin(uint64_t length)
{
    if (length < 1)
        length = 1;
    /* b = floor(HOP_HIST_PER_OCTAVE * log2(L)); computed from the exact
     * edges so that lengths on an edge land in the bin it opens */
    int b = (int)floor(HOP_HIST_PER_OCTAVE * log2((double)length));
    if (b > 0 && (double)length < hop_hist_edge(b))
        b--;
    else if (b + 1 < HOP_HIST_BINS && (double)length >= hop_hist_edge(b + 1))
        b++;
    if (b < 0)
        b = 0;
    if (b >= HOP_HIST_BINS)
        b = HOP_HIST_BINS - 1;
    return b;
}

double hop_hist_edge(int b)
{
    return exp2((double)b / HOP_HIST_PER_OCTAVE);
}

/* the open stay ends at its last labelled impact */
static void end_stay(struct hop_tracker *t)
{
    uint64_t len = t->stay_last - t->stay_start + 1;
    t->a[t->stay].stay_time += len;
    t->closed_stay_time += len;
    t->res_last = t->stay_last;
    t->stay = HOP_NONE;
    t->away = 0;
}

static void complete_residence(struct hop_tracker *t, int x, uint64_t len)
{
    struct hop_attr_stats *s = &t->a[x];
    s->residences++;
    s->res_sum += (double)len;
    s->res_sumsq += (double)len * (double)len;
    s->hist[hop_hist_bin(len)]++;
}

/* a stay on y is confirmed; it began at impact `start` */
static void confirm(struct hop_tracker *t, int y, uint64_t start)
{
    if (t->stay != HOP_NONE)
        end_stay(t);
    t->a[y].stays++;
    t->stay = y;
    t->stay_start = start;
    t->stay_last = t->n;
    t->away = 0;
    if (t->res == HOP_NONE) {
        t->res = y;
        t->res_start = start;
    } else if (t->res == y) {
        t->returns++;
    } else {
        complete_residence(t, t->res, t->res_last - t->res_start + 1);
        t->hops++;
        t->hop_matrix[t->res][y]++;
        t->res = y;
        t->res_start = start;
    }
}

void hop_feed(struct hop_tracker *t, int l)
{
    if (l < 0 || l >= t->nattr)
        l = HOP_NONE;
    uint64_t n = ++t->n;
    uint64_t K = (uint64_t)t->rule.confirm;
    t->label_count[l == HOP_NONE ? t->nattr : l]++;
    t->last_label = l;
    if (l == t->cand) {
        t->cand_len++;
    } else {
        t->cand = l;
        t->cand_len = 1;
    }
    if (t->stay != HOP_NONE) {
        if (l == t->stay) {
            t->stay_last = n;
            t->away = 0;
            return;
        }
        t->away++;
        if (l != HOP_NONE && t->cand_len >= K) {
            confirm(t, l, n - K + 1);   /* ends the current stay first */
            return;
        }
        if (t->away >= K)
            end_stay(t);
    }
    if (t->stay == HOP_NONE && l != HOP_NONE && t->cand_len >= K)
        confirm(t, l, n - K + 1);
}

int hop_feed_state(struct hop_tracker *t, const struct attr_set *set,
                   const struct map_state *x)
{
    int l = attr_proximity(set, x, t->rule.tol);
    hop_feed(t, l);
    return l < t->nattr ? l : HOP_NONE;
}

double hop_poisson_upper95(uint64_t k)
{
    /* mu with P(X <= k; mu) = 0.05.  k = 0: -ln 0.05.  k <= 1000: bisection
     * on the exact CDF (terms summed in log space).  Larger k: the
     * Wilson-Hilferty cube-root approximation (relative error < 1e-4 there). */
    const double alpha = 0.05, z = 1.6448536269514722;
    if (k == 0)
        return -log(alpha);
    if (k > 1000) {
        double m = (double)k + 1;
        double c = 1 - 1 / (9 * m) + z / (3 * sqrt(m));
        return m * c * c * c;
    }
    double lo = (double)k, hi = (double)k + 10 * sqrt((double)k + 1) + 10;
    for (int it = 0; it < 100; it++) {
        /* terms e^-mu mu^j / j! by recurrence in log space (not lgamma,
         * which writes the global signgam: not thread-safe) */
        double mu = 0.5 * (lo + hi), lmu = log(mu), lt = -mu, cdf = exp(lt);
        for (uint64_t j = 1; j <= k; j++) {
            lt += lmu - log((double)j);
            cdf += exp(lt);
        }
        if (cdf > alpha)
            lo = mu;
        else
            hi = mu;
    }
    return 0.5 * (lo + hi);
}

void hop_summary(const struct hop_tracker *t, const struct lyap *lyap,
                 struct hop_stats *out)
{
    memset(out, 0, sizeof *out);
    out->rule = t->rule;
    out->nattr = t->nattr;
    out->impacts = t->n;
    out->hops = t->hops;
    out->returns = t->returns;
    double N = (double)t->n;
    out->hop_rate = t->n ? (double)t->hops / N : (double)NAN;
    out->hop_rate_upper95 = t->n ? hop_poisson_upper95(t->hops) / N : (double)NAN;
    uint64_t open = t->stay != HOP_NONE ? t->stay_last - t->stay_start + 1 : 0;
    for (int x = 0; x < HOP_MAX_ATTR; x++) {
        const struct hop_attr_stats *s = &t->a[x];
        out->residences[x] = s->residences;
        double c = (double)s->residences;
        out->residence_mean[x] = c > 0 ? s->res_sum / c : (double)NAN;
        if (c > 1) {
            double m = s->res_sum / c;
            double var = (s->res_sumsq - c * m * m) / (c - 1);
            out->residence_err[x] = sqrt(var > 0 ? var / c : 0);
        } else {
            out->residence_err[x] = (double)NAN;
        }
        uint64_t st = s->stay_time + (x == t->stay ? open : 0);
        out->time_fraction[x] = t->n ? (double)st / N : (double)NAN;
    }
    out->transient_fraction =
        t->n ? (double)(t->n - t->closed_stay_time - open) / N : (double)NAN;
    out->open_label = t->res;
    if (t->res != HOP_NONE) {
        uint64_t last = t->stay != HOP_NONE ? t->stay_last : t->res_last;
        out->open_length = last - t->res_start + 1;
    }
    out->current = t->stay;
    out->lyapunov_max = (double)NAN;
    if (lyap) {
        double e[2];
        lyap_exponents(lyap, e);
        out->lyapunov_max = e[0];
    }
}

int hop_merge(struct hop_tracker *acc, const struct hop_tracker *b)
{
    if (acc->nattr != b->nattr)
        return -1;
    uint64_t open = b->stay != HOP_NONE ? b->stay_last - b->stay_start + 1 : 0;
    acc->n += b->n;
    acc->hops += b->hops;
    acc->returns += b->returns;
    for (int i = 0; i < HOP_MAX_ATTR; i++)
        for (int j = 0; j < HOP_MAX_ATTR; j++)
            acc->hop_matrix[i][j] += b->hop_matrix[i][j];
    for (int x = 0; x < HOP_MAX_ATTR; x++) {
        struct hop_attr_stats *s = &acc->a[x];
        const struct hop_attr_stats *u = &b->a[x];
        uint64_t st = u->stay_time + (x == b->stay ? open : 0);
        s->stay_time += st;
        acc->closed_stay_time += st;
        s->stays += u->stays;
        s->residences += u->residences;
        s->res_sum += u->res_sum;
        s->res_sumsq += u->res_sumsq;
        for (int k = 0; k < HOP_HIST_BINS; k++)
            s->hist[k] += u->hist[k];
    }
    for (int x = 0; x <= HOP_MAX_ATTR; x++)
        acc->label_count[x] += b->label_count[x];
    return 0;
}

/* ---- basin grid ------------------------------------------------------------ */

#define GRID_UNFILLED (-6)

int hop_grid_init(struct hop_grid *g, int nv, int nphase, double vmax, int max_impacts)
{
    memset(g, 0, sizeof *g);
    if (nv < 2 || nv > 4096 || nphase < 2 || nphase > 4096 || !(vmax > 0) ||
        !isfinite(vmax) || max_impacts < 1)
        return -1;
    g->nv = nv;
    g->nphase = nphase;
    g->vmax = vmax;
    g->max_impacts = max_impacts;
    size_t cells = 2 * (size_t)nv * (size_t)nphase;
    g->cell = xmalloc(cells);
    memset(g->cell, GRID_UNFILLED, cells);
    return 0;
}

void hop_grid_free(struct hop_grid *g)
{
    free(g->cell);
    free(g->sure);
    g->cell = 0;
    g->sure = 0;
}

uint64_t hop_grid_cells(const struct hop_grid *g)
{
    return 2 * (uint64_t)g->nv * (uint64_t)g->nphase;
}

/* cell i -> wall index w (0: s = 0, 1: s = -1), iv, ip */
static void cell_coords(const struct hop_grid *g, uint64_t i, int *w, int *iv, int *ip)
{
    uint64_t per = (uint64_t)g->nv * (uint64_t)g->nphase;
    *w = (int)(i / per);
    uint64_t r = i % per;
    *iv = (int)(r / (uint64_t)g->nphase);
    *ip = (int)(r % (uint64_t)g->nphase);
}

struct map_state hop_grid_cell_state(const struct hop_grid *g, uint64_t i)
{
    int w, iv, ip;
    cell_coords(g, i, &w, &iv, &ip);
    double v = ((double)iv + 0.5) / g->nv * g->vmax;
    return (struct map_state){
        .phase = ((double)ip + 0.5) / g->nphase * MODEL_TWO_PI,
        .periods = 0,
        .s = w == 0 ? 0.0 : -1.0,
        .v = w == 0 ? v : -v,
    };
}

void hop_grid_fill_cell_hook(struct hop_grid *g, const struct attr_set *set, uint64_t i,
                             const struct attr_hook *hook)
{
    if (i >= hop_grid_cells(g))
        return;
    struct map_state x = hop_grid_cell_state(g, i);
    int r = attr_classify_state_hook(set, &x, g->max_impacts, 0, hook);
    g->cell[i] = (int8_t)(r >= 0 && r < HOP_MAX_ATTR ? r : HOP_BASIN_UNCERTAIN);
}

void hop_grid_fill_cell(struct hop_grid *g, const struct attr_set *set, uint64_t i)
{
    hop_grid_fill_cell_hook(g, set, i, 0);
}

/* The label of cell (w, iv, ip) if it and its neighbours share it, else
 * HOP_BASIN_UNCERTAIN (hop.h). */
static int neighbourhood_label(const struct hop_grid *g, int w, int iv, int ip)
{
    const int np = g->nphase;
    const int8_t *c = g->cell + (size_t)w * (size_t)g->nv * (size_t)np;
    int lab = c[(size_t)iv * (size_t)np + (size_t)ip];
    if (lab < 0)
        return HOP_BASIN_UNCERTAIN;
    /* the neighbours' phase columns, wrapped (ip is in [0, np)) */
    int jp[3] = {ip == 0 ? np - 1 : ip - 1, ip, ip == np - 1 ? 0 : ip + 1};
    for (int dv = -1; dv <= 1; dv++) {
        int jv = iv + dv;
        if (jv < 0 || jv >= g->nv)
            continue;
        const int8_t *row = c + (size_t)jv * (size_t)np;
        if (row[jp[0]] != lab || row[jp[1]] != lab || row[jp[2]] != lab)
            return HOP_BASIN_UNCERTAIN;
    }
    return lab;
}

void hop_grid_settle(struct hop_grid *g)
{
    if (!g->cell)
        return;
    free(g->sure);
    g->sure = xmalloc((size_t)hop_grid_cells(g));
    g->v_scale = g->nv / g->vmax;
    g->p_scale = g->nphase / MODEL_TWO_PI;
    size_t i = 0;
    for (int w = 0; w < 2; w++)
        for (int iv = 0; iv < g->nv; iv++)
            for (int ip = 0; ip < g->nphase; ip++)
                g->sure[i++] = (int8_t)neighbourhood_label(g, w, iv, ip);
}

/* (int) y for y >= 0 if y lies more than 2^-30 from a whole number (so
 * that a result a few ulps off, y < 2^22, truncates the same), else -1. */
static inline int trunc_clear(double y)
{
    int i = (int)y;
    double f = y - i;
    return y < 0x1p22 && f > 0x1p-30 && f < 1 - 0x1p-30 ? i : -1;
}

int hop_grid_lookup(const struct hop_grid *g, const struct map_state *x)
{
    if (!g->cell || !isfinite(x->v) || !isfinite(x->phase))
        return HOP_BASIN_UNCERTAIN;
    int w = x->s > -0.5 ? 0 : 1;
    double av = w == 0 ? x->v : -x->v;
    if (!(av > 0) || av > g->vmax)
        return HOP_BASIN_UNCERTAIN;
    int iv = -1, ip = -1;
    if (g->sure) {
        /* the cell by products with the settled scales: the same as by the
         * divisions below unless a coordinate lies within 2^-30 of a cell
         * edge (both are within a few ulps of the exact quotient), where
         * the divisions decide */
        iv = trunc_clear(av * g->v_scale);
        if (x->phase >= 0 && x->phase < MODEL_TWO_PI)
            ip = trunc_clear(x->phase * g->p_scale);
    }
    if (iv < 0)
        iv = (int)(av / g->vmax * g->nv);
    if (iv >= g->nv)
        iv = g->nv - 1;
    if (ip < 0) {
        /* the phase of a map state is in [0, 2 pi) already: then the
         * reduction below is the identity and its quotient gives the cell */
        double q = x->phase / MODEL_TWO_PI;
        if (q >= 0 && q < 1) {
            ip = (int)(q * g->nphase);
        } else {
            double ph = x->phase - MODEL_TWO_PI * floor(q);
            ip = (int)(ph / MODEL_TWO_PI * g->nphase);
        }
    }
    if (ip >= g->nphase)
        ip = g->nphase - 1;
    if (g->sure)
        return g->sure[((size_t)w * (size_t)g->nv + (size_t)iv) * (size_t)g->nphase +
                       (size_t)ip];
    return neighbourhood_label(g, w, iv, ip);
}
