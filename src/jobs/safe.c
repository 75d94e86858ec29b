/* safe.c: the safe-noise bracket sigma_safe <= sigma* <= sigma_hop; the
 * method, what is proven and what is assumed are in include/safe.h, the
 * enclosure argument in include/enclose.h. */
#include "safe.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdarg.h>
#include <string.h>

#include "enclose.h"
#include "jobs.h"
#include "xalloc.h"

#define CYCLE_IN_CELL_SLACK 1e-9
#define EDGE_SLACK 1e-9   /* a cycle point this close to a cell edge seeds both cells */
#define BOX_WIDEN 1e-13   /* cells are mapped as boxes widened by this (corner rounding) */
#define SAFE_WITNESS_SHARE 0.4 /* of the time limit, at most, for refining the witness */
#define SAFE_COARSE_TRIES 2    /* certificate attempts on a grid that is not the finest */
#define SAFE_FLOOR (1.0 / 32)  /* the lowest sigma tried: sigma_hop times this */
#define SAFE_GOAL_ABOVE 1e-3   /* the first attempt: this far above target * sigma_hop */
#define SAFE_CAP_FACTOR 3.0    /* an attempt's region: at most this times the last closed one */
#define SAFE_CAP_MIN 20000.0   /* ... but never capped below this many cells */
#define SAFE_PROBE_EVERY 16  /* one cell in this many has its centre classified ... */
#define SAFE_PROBE_BUDGET 1500 /* ... with this impact budget (early failure only) */

/* ---- cells and a hash set of keys ----------------------------------------- */

static double cell_hv(int n) { return 2.0 * SAFE_VMAX / n; }
static double cell_hph(int n) { return MODEL_TWO_PI / n; }

static uint64_t make_key(int wall, long iv, long ip)
{
    return ((uint64_t)(wall < 0) << 62) | ((uint64_t)iv << 31) | (uint64_t)ip;
}

uint64_t safe_cell_key(int n, const struct map_state *x)
{
    int w = x->v > 0 ? 0 : -1;
    long iv = (long)floor(fabs(x->v) / cell_hv(n));
    double ph = x->phase - MODEL_TWO_PI * floor(x->phase / MODEL_TWO_PI);
    long ip = (long)floor(ph / cell_hph(n));
    if (ip >= n)
        ip = n - 1;
    if (ip < 0)
        ip = 0;
    return make_key(w, iv, ip);
}

void safe_cell_box(int n, uint64_t key, int *wall, double *vlo, double *vhi, double *plo,
                   double *phi)
{
    int w = (key >> 62) & 1 ? -1 : 0;
    long iv = (long)((key >> 31) & 0x7fffffff), ip = (long)(key & 0x7fffffff);
    double hv = cell_hv(n), hph = cell_hph(n);
    *wall = w;
    if (w == 0) {
        *vlo = iv * hv;
        *vhi = (iv + 1) * hv;
    } else {
        *vlo = -(iv + 1) * hv;
        *vhi = -iv * hv;
    }
    *plo = ip * hph;
    *phi = (ip + 1) * hph;
}

struct kset {
    uint64_t *slot; /* key + 1, 0 = empty */
    size_t cap, n;
};

static uint64_t mix(uint64_t x)
{
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    return x ^ (x >> 33);
}

static void kset_init(struct kset *s)
{
    s->cap = 1024;
    s->n = 0;
    s->slot = xcalloc(s->cap, sizeof *s->slot);
}

static void kset_free(struct kset *s) { free(s->slot); }

/* 1 if added, 0 if present */
static int kset_add(struct kset *s, uint64_t k)
{
    if (2 * (s->n + 1) > s->cap) {
        struct kset t = {xcalloc(2 * s->cap, sizeof(uint64_t)), 2 * s->cap, 0};
        for (size_t i = 0; i < s->cap; i++)
            if (s->slot[i])
                kset_add(&t, s->slot[i] - 1);
        free(s->slot);
        *s = t;
    }
    size_t m = s->cap - 1, i = mix(k) & m;
    while (s->slot[i]) {
        if (s->slot[i] == k + 1)
            return 0;
        i = (i + 1) & m;
    }
    s->slot[i] = k + 1;
    s->n++;
    return 1;
}

/* 1 if present (read-only: safe from several threads at once) */
static int kset_has(const struct kset *s, uint64_t k)
{
    size_t m = s->cap - 1, i = mix(k) & m;
    while (s->slot[i]) {
        if (s->slot[i] == k + 1)
            return 1;
        i = (i + 1) & m;
    }
    return 0;
}

/* ---- the certificate ---------------------------------------------------------- */

struct cert_item {
    int status;              /* enc_status, or -1 too wide / out of grid */
    int ncells;
    uint64_t cells[64];      /* inline up to 64; more go to extra */
    uint64_t *extra;
};

struct cert_ctx {
    const struct model_params *p;
    const struct attr_set *set;
    int to;
    int n, controls;
    double sigma;
    const uint64_t *layer;
    struct cert_item *items;
};

static void push_cell(struct cert_item *it, uint64_t k)
{
    if (it->ncells < 64) {
        it->cells[it->ncells++] = k;
        return;
    }
    if (!it->extra)
        it->extra = xmalloc(sizeof(uint64_t) * SAFE_MAX_IMAGE_CELLS);
    it->extra[it->ncells++ - 64] = k;
}

static uint64_t item_cell(const struct cert_item *it, int i)
{
    return i < 64 ? it->cells[i] : it->extra[i - 64];
}

/* Does the cell with signed-v centre (qv, qp) meet the affine enclosure
 * (enclose.h (6)) of an image, given to zono_init with its centre (cv, cp)
 * (phase already shifted to the cells' frame) and the cells' half-sizes
 * av, ap?  The enclosure widened by
 * the cell is the zonotope of the three generators and the two axis
 * vectors (rem + half-size); a point lies in a plane zonotope iff, along
 * the normal of every generator, its offset is at most the zonotope's
 * support.  The test errs on the side of "meets": ZONO_SLACK of every
 * support and of the offset's magnitude covers the rounding. */
#define ZONO_SLACK 1e-9

/* What the test needs of one image and one cell size, computed once per
 * image: the centre, the box half-widths and, per generator, its normal
 * and the support along it (each bound already times 1 + ZONO_SLACK). */
struct zono {
    double cv, cp;
    double sv, sp;
    int nn;                  /* normals kept (a zero generator has none) */
    double nv[3], np[3], sup[3];
};

static void zono_init(struct zono *z, const struct enc_image *im, double cv, double cp,
                      double av, double ap)
{
    double rv = av + im->rem[0], rp = ap + im->rem[1];
    double sv = rv, sp = rp;
    for (int j = 0; j < 3; j++) {
        sv += fabs(im->gen[0][j]);
        sp += fabs(im->gen[1][j]);
    }
    z->cv = cv;
    z->cp = cp;
    z->sv = sv * (1 + ZONO_SLACK);
    z->sp = sp * (1 + ZONO_SLACK);
    z->nn = 0;
    for (int j = 0; j < 3; j++) {
        double nv = -im->gen[1][j], np = im->gen[0][j];
        if (nv == 0 && np == 0)
            continue;
        double sup = fabs(nv) * rv + fabs(np) * rp;
        for (int k = 0; k < 3; k++)
            sup += fabs(nv * im->gen[0][k] + np * im->gen[1][k]);
        z->nv[z->nn] = nv;
        z->np[z->nn] = np;
        z->sup[z->nn++] = sup * (1 + ZONO_SLACK);
    }
}

static int zono_meets(const struct zono *z, double qv, double qp)
{
    double dv = qv - z->cv, dp = qp - z->cp;
    if (fabs(dv) > z->sv || fabs(dp) > z->sp)
        return 0;
    for (int j = 0; j < z->nn; j++) {
        double a = z->nv[j] * dv, b = z->np[j] * dp;
        double off = fabs(a + b), mag = fabs(a) + fabs(b);
        if (off > z->sup[j] + mag * ZONO_SLACK)
            return 0;
    }
    return 1;
}

#define PHASE_SHIFT_SLACK 1e-12 /* the rounding of a phase shifted by k 2 pi */
#define SAFE_MAX_IMAGE_TESTS (1L << 20) /* cells of an image's bounding box tested */

/* The cells meeting an image: those of its box (enclose.h (5)) that meet
 * its affine enclosure (6); -1 if too many or out of the grid. */
static int image_cells(int n, const struct enc_image *im, struct cert_item *it)
{
    double hv = cell_hv(n), hph = cell_hph(n);
    /* the box, cut to the affine form's bounding box */
    double wv = im->rem[0], wp = im->rem[1];
    for (int j = 0; j < 3; j++) {
        wv += fabs(im->gen[0][j]);
        wp += fabs(im->gen[1][j]);
    }
    wv = wv * (1 + ZONO_SLACK) + PHASE_SHIFT_SLACK;
    wp = wp * (1 + ZONO_SLACK) + PHASE_SHIFT_SLACK;
    double bvlo = fmax(im->v.lo, im->centre[0] - wv), bvhi = fmin(im->v.hi, im->centre[0] + wv);
    double bplo = fmax(im->phase.lo, im->centre[1] - wp);
    double bphi = fmin(im->phase.hi, im->centre[1] + wp);
    if (!(bvlo <= bvhi && bplo <= bphi))
        return -1; /* cannot happen for a sound enclosure: refuse */
    double a0 = fabs(bvlo), a1 = fabs(bvhi);
    double vlo = fmin(a0, a1), vhi = fmax(a0, a1);
    if (vhi > SAFE_VMAX)
        return -1;
    long i0 = (long)floor(vlo / hv), i1 = (long)floor(vhi / hv);
    double k = floor(bplo / MODEL_TWO_PI);
    double plo = bplo - k * MODEL_TWO_PI, phi = bphi - k * MODEL_TWO_PI;
    if (!(phi - plo < MODEL_TWO_PI - hph))
        return -1;
    long j0 = (long)floor(plo / hph), j1 = (long)floor(phi / hph);
    if ((i1 - i0 + 1) * (j1 - j0 + 1) > SAFE_MAX_IMAGE_TESTS)
        return -1;
    double cp = im->centre[1] - k * MODEL_TWO_PI;
    double sgn = im->wall == 0 ? 1 : -1;
    double av = 0.5 * hv * (1 + ZONO_SLACK) + PHASE_SHIFT_SLACK;
    double ap = 0.5 * hph * (1 + ZONO_SLACK) + PHASE_SHIFT_SLACK;
    struct zono z;
    zono_init(&z, im, im->centre[0], cp, av, ap);
    for (long i = i0; i <= i1; i++) {
        double qv = sgn * (i + 0.5) * hv;
        for (long j = j0; j <= j1; j++) {
            if (!zono_meets(&z, qv, (j + 0.5) * hph))
                continue;
            if (it->ncells >= SAFE_MAX_IMAGE_CELLS)
                return -1;
            long jj = ((j % n) + n) % n;
            push_cell(it, make_key(im->wall, i, jj));
        }
    }
    return 0;
}

static void cert_item_fn(void *vctx, uint64_t index, int worker)
{
    struct cert_ctx *c = vctx;
    struct cert_item *it = &c->items[index];
    it->status = 0;
    it->ncells = 0;
    it->extra = 0;
    int w;
    double vlo, vhi, plo, phi;
    safe_cell_box(c->n, c->layer[index], &w, &vlo, &vhi, &plo, &phi);
    struct enc_iv V = {vlo - BOX_WIDEN, vhi + BOX_WIDEN}, PH = {plo - BOX_WIDEN, phi + BOX_WIDEN};
    if (w == 0 && V.lo < 0)
        V.lo = 0;
    if (w < 0 && V.hi > 0)
        V.hi = 0;
    if (mix(c->layer[index]) % SAFE_PROBE_EVERY == 0) {
        /* an early guess, never part of a claim: a sampled cell centre in
         * Y's basin means R cannot close (see safe.h) */
        struct map_state x = {.phase = 0.5 * (plo + phi), .periods = 0, .s = w,
                              .v = 0.5 * (vlo + vhi)};
        if (attr_classify_state(c->set, &x, SAFE_PROBE_BUDGET, 0, 0, 0) == c->to) {
            it->status = -2;
            return;
        }
    }
    for (int k = 0; k < c->controls; k++) {
        double u0 = c->sigma * (-1.0 + 2.0 * k / c->controls);
        double u1 = c->sigma * (-1.0 + 2.0 * (k + 1) / c->controls);
        double a = c->p->alpha;
        /* the alpha interval, widened so that it contains alpha (1 + u) exactly */
        struct enc_iv AL = {a * (1 + u0), a * (1 + u1)};
        AL.lo -= 4e-16 * fabs(AL.lo);
        AL.hi += 4e-16 * fabs(AL.hi);
        struct enc_image im;
        int st = enc_image_box(c->p, V, PH, AL, &im);
        if (st != ENC_OK) {
            it->status = st;
            return;
        }
        if (image_cells(c->n, &im, it) != 0) {
            it->status = -1;
            return;
        }
    }
}

static const char *enc_reason(int st)
{
    switch (st) {
    case ENC_SLOW: return "a cell's flight may be slow enough to chatter or stick";
    case ENC_GRAZE: return "a cell's image may graze a wall or cross early";
    case ENC_LONG: return "a cell's flight is too long to enclose";
    case ENC_BAD: return "a cell straddles v = 0";
    case -2: return "a sampled cell centre lies in Y's basin";
    default: return "an image leaves the grid or is too wide";
    }
}

/* Does the cell hold (within slack) a point of cycle c? */
static int cell_holds_cycle(int n, uint64_t key, const struct cycle *c)
{
    int w;
    double vlo, vhi, plo, phi;
    safe_cell_box(n, key, &w, &vlo, &vhi, &plo, &phi);
    for (int i = 0; i < c->q; i++) {
        const struct map_state *x = &c->pts[i];
        int xw = x->v > 0 ? 0 : -1;
        if (xw != w)
            continue;
        if (x->v >= vlo - CYCLE_IN_CELL_SLACK && x->v <= vhi + CYCLE_IN_CELL_SLACK &&
            x->phase >= plo - CYCLE_IN_CELL_SLACK && x->phase <= phi + CYCLE_IN_CELL_SLACK)
            return 1;
    }
    return 0;
}

/* The cells holding a point (both cells when it lies on an edge). */
static void seed_cells(int n, const struct map_state *x, struct kset *R, uint64_t **q, long *nq,
                       long *capq)
{
    double dv[3] = {0, EDGE_SLACK, -EDGE_SLACK}, dp[3] = {0, EDGE_SLACK, -EDGE_SLACK};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            struct map_state y = *x;
            y.v += dv[a] * (x->v > 0 ? 1 : -1);
            y.phase += dp[b];
            if ((y.v > 0) != (x->v > 0))
                continue;
            uint64_t k = safe_cell_key(n, &y);
            if (kset_add(R, k)) {
                if (*nq == *capq) {
                    *capq *= 2;
                    *q = xrealloc(*q, sizeof(uint64_t) * (size_t)*capq);
                }
                (*q)[(*nq)++] = k;
            }
        }
}

/* Past the deadline (> 0), or cancelled (cancel may be NULL). */
static int stop_now(double deadline, atomic_int *cancel)
{
    return (deadline > 0 && jobs_now() > deadline) || (cancel && atomic_load(cancel));
}

/* Keys lately met in R, direct-mapped by their hash: neighbouring cells'
 * images share most of their cells (on the paper's pairs 87% of the keys
 * merged are found here), and a key found here is in R without a look-up
 * in R's table.  UINT64_MAX marks an empty slot (bit 63 of a key is never
 * set).  recent_seen: 1 if key was met (it is in R), else 0, and the key
 * is remembered (the caller adds it to R). */
#define RECENT_CELLS 4096 /* a power of two */

static uint64_t *recent_new(void)
{
    uint64_t *r = xmalloc(sizeof(uint64_t) * RECENT_CELLS);
    for (int i = 0; i < RECENT_CELLS; i++)
        r[i] = UINT64_MAX;
    return r;
}

static int recent_seen(uint64_t *recent, uint64_t key)
{
    uint64_t *slot = &recent[mix(key) & (RECENT_CELLS - 1)];
    if (*slot == key)
        return 1;
    *slot = key;
    return 0;
}

/* safe_certify, which cancel also stops (as the deadline: -1). */
static int certify(const struct model_params *p, const struct attr_set *set, int from, int to,
                   double sigma, int n, int controls, int threads, long max_cells,
                   double deadline, atomic_int *cancel, uint64_t **cells, long *ncells,
                   char *why, size_t whylen)
{
    struct kset R;
    kset_init(&R);
    uint64_t *recent = recent_new();
    long cap = 1024, nall = 0;
    uint64_t *all = xmalloc(sizeof(uint64_t) * (size_t)cap); /* R in order of addition */
    const struct cycle *X = &set->a[from].cyc, *Y = &set->a[to].cyc;
    for (int i = 0; i < X->q; i++)
        seed_cells(n, &X->pts[i], &R, &all, &nall, &cap);
    long done = 0;
    int rc = 1;
    snprintf(why, whylen, "closed");
    for (long k = 0; k < nall; k++)
        if (cell_holds_cycle(n, all[k], Y)) {
            snprintf(why, whylen, "X's cells hold a point of Y's cycle");
            rc = 0;
        }
    while (rc == 1 && done < nall) {
        if (stop_now(deadline, cancel)) {
            snprintf(why, whylen, "time limit");
            rc = -1;
            break;
        }
        long count = nall - done;
        struct cert_item *items = xmalloc(sizeof *items * (size_t)count);
        struct cert_ctx c = {p, set, to, n, controls, sigma, all + done, items};
        jobs_parallel_for((uint64_t)count, threads, cert_item_fn, &c, 0, 0);
        long layer_end = nall;
        for (long i = 0; i < count && rc == 1; i++) {
            struct cert_item *it = &items[i];
            if (it->status != 0) {
                snprintf(why, whylen, "%s (sigma %.6g, grid %d)", enc_reason(it->status), sigma, n);
                rc = 0;
                break;
            }
            for (int j = 0; j < it->ncells; j++) {
                uint64_t key = item_cell(it, j);
                if (recent_seen(recent, key) || !kset_add(&R, key))
                    continue;
                if (cell_holds_cycle(n, key, Y)) {
                    snprintf(why, whylen, "the region reaches Y's cycle (sigma %.6g, grid %d)",
                             sigma, n);
                    rc = 0;
                    break;
                }
                if (nall == cap) {
                    cap *= 2;
                    all = xrealloc(all, sizeof(uint64_t) * (size_t)cap);
                }
                all[nall++] = key;
                if (nall > max_cells) {
                    snprintf(why, whylen, "the region exceeds %ld cells (sigma %.6g, grid %d)",
                             max_cells, sigma, n);
                    rc = 0;
                    break;
                }
            }
        }
        for (long i = 0; i < count; i++)
            free(items[i].extra);
        free(items);
        done = layer_end;
    }
    kset_free(&R);
    free(recent);
    if (rc == 1 && cells) {
        *cells = all;
        *ncells = nall;
    } else {
        free(all);
        if (ncells)
            *ncells = nall;
    }
    return rc;
}

int safe_certify(const struct model_params *p, const struct attr_set *set, int from, int to,
                 double sigma, int n, int controls, int threads, long max_cells,
                 double deadline, uint64_t **cells, long *ncells, char *why, size_t whylen)
{
    return certify(p, set, from, to, sigma, n, controls, threads, max_cells, deadline, 0, cells,
                   ncells, why, whylen);
}

/* ---- the witness search ----------------------------------------------------- */

struct wnode {
    struct map_state st;
    int parent;
    double alpha;            /* alpha flown to reach it */
};

struct wit_ctx {
    const struct model_params *p;
    const struct attr_set *set;
    int from, to;
    int controls, budget;
    double sigma;
    const struct wnode *nodes;
    const int *front;        /* node indices */
    struct map_state *child; /* front * (controls + 1) */
    int *child_ok;
    const int *fresh;        /* node indices to label */
    int *label;
    const struct kset *cert; /* a closed certificate's cells (or NULL) ... */
    int cert_grid;           /* ... on this grid */
};

static double control_value(double sigma, int k, int controls)
{
    return sigma * (-1.0 + 2.0 * k / controls);
}

static void wit_step_fn(void *vctx, uint64_t index, int worker)
{
    struct wit_ctx *c = vctx;
    int nc = c->controls + 1;
    const struct wnode *nd = &c->nodes[c->front[index / (uint64_t)nc]];
    int k = (int)(index % (uint64_t)nc);
    double a = c->p->alpha * (1.0 + control_value(c->sigma, k, c->controls));
    struct map_step_info info;
    enum map_status st = map_step(c->p, a, &nd->st, &c->child[index], &info);
    c->child_ok[index] = st == MAP_OK;
    c->child[index].periods = 0;
}

/* A quick label for the search: the noiseless orbit of x comes within
 * QUICK_TOL of X's or Y's cycle for q + 1 impacts running (0 / 1), or
 * neither within the budget (-1).  A node labelled Y is confirmed by
 * attr_classify_state before it ends the search. */
#define QUICK_TOL 1e-3

static int quick_label(const struct model_params *p, const struct cycle *X,
                       const struct cycle *Y, const struct map_state *x0, int budget)
{
    struct map_state x = *x0, y;
    int sx = 0, sy = 0;
    for (int k = 0; k < budget; k++) {
        struct map_step_info info;
        if (map_step(p, p->alpha, &x, &y, &info) != MAP_OK)
            return -1;
        y.periods = 0;
        x = y;
        sx = cycle_within(X, &x, QUICK_TOL) ? sx + 1 : 0;
        sy = cycle_within(Y, &x, QUICK_TOL) ? sy + 1 : 0;
        if (sx > X->q)
            return 0;
        if (sy > Y->q)
            return 1;
    }
    return -1;
}

static void wit_label_fn(void *vctx, uint64_t index, int worker)
{
    struct wit_ctx *c = vctx;
    const struct map_state *x = &c->nodes[c->fresh[index]].st;
    /* a point of a closed certificate is proven outside Y's basin (safe.h) */
    if (c->cert && kset_has(c->cert, safe_cell_key(c->cert_grid, x))) {
        c->label[index] = 0;
        return;
    }
    int q = quick_label(c->p, &c->set->a[c->from].cyc, &c->set->a[c->to].cyc, x, c->budget);
    c->label[index] = q == 1 && attr_classify_state(c->set, x, c->budget, 0, 0, 0) == c->to;
}

/* 1 found (witness stored in out), 0 exhausted / limit, -1 time-out. */
static int witness_search(const struct model_params *p, const struct attr_set *set, int from,
                          int to, double sigma, int n, const struct safe_config *cfg,
                          const struct kset *cert, int cert_grid, double deadline,
                          atomic_int *cancel, struct safe_result *out)
{
    const struct cycle *X = &set->a[from].cyc;
    int ncap = 4096, nn = 0;
    struct wnode *nodes = xmalloc(sizeof *nodes * (size_t)ncap);
    struct kset seen;
    kset_init(&seen);
    int *front = xmalloc(sizeof(int) * (size_t)X->q), nfront = 0;
    for (int i = 0; i < X->q; i++) {
        nodes[nn] = (struct wnode){X->pts[i], -1, p->alpha};
        nodes[nn].st.periods = 0;
        kset_add(&seen, safe_cell_key(n, &nodes[nn].st));
        front[nfront++] = nn++;
    }
    int nc = cfg->controls + 1, found = -1, rc = 0;
    while (nfront > 0 && found < 0) {
        if (stop_now(deadline, cancel)) {
            rc = -1;
            break;
        }
        size_t nchild = (size_t)nfront * (size_t)nc;
        struct wit_ctx c = {p, set, from, to, cfg->controls, cfg->classify_budget, sigma, nodes, front,
                            xmalloc(sizeof(struct map_state) * nchild),
                            xmalloc(sizeof(int) * nchild), 0, 0, cert, cert_grid};
        jobs_parallel_for(nchild, cfg->threads, wit_step_fn, &c, 0, 0);
        int *fresh = xmalloc(sizeof(int) * nchild), nfresh = 0;
        for (size_t i = 0; i < nchild && nn < SAFE_MAX_NODES; i++) {
            if (!c.child_ok[i])
                continue;
            if (fabs(c.child[i].v) > SAFE_VMAX)
                continue;
            if (!kset_add(&seen, safe_cell_key(n, &c.child[i])))
                continue;
            if (nn == ncap) {
                ncap *= 2;
                nodes = xrealloc(nodes, sizeof *nodes * (size_t)ncap);
            }
            int par = front[i / (size_t)nc];
            int k = (int)(i % (size_t)nc);
            nodes[nn] = (struct wnode){c.child[i], par,
                                       p->alpha * (1.0 + control_value(sigma, k, cfg->controls))};
            fresh[nfresh++] = nn++;
        }
        free(c.child);
        free(c.child_ok);
        c.nodes = nodes;
        c.fresh = fresh;
        c.label = xmalloc(sizeof(int) * (size_t)(nfresh ? nfresh : 1));
        jobs_parallel_for((uint64_t)nfresh, cfg->threads, wit_label_fn, &c, 0, 0);
        for (int i = 0; i < nfresh; i++)
            if (c.label[i]) {
                found = fresh[i];
                break;
            }
        free(c.label);
        free(front);
        front = fresh;
        nfront = nfresh;
        if (nn >= SAFE_MAX_NODES)
            break;
    }
    if (found >= 0) {
        int len = 0;
        for (int k = found; nodes[k].parent >= 0; k = nodes[k].parent)
            len++;
        free(out->states);
        free(out->alpha_flown);
        out->witness_n = len;
        out->states = xmalloc(sizeof(struct map_state) * (size_t)(len + 1));
        out->alpha_flown = xmalloc(sizeof(double) * (size_t)(len ? len : 1));
        int k = found;
        for (int i = len; i >= 0; i--) {
            out->states[i] = nodes[k].st;
            if (i > 0)
                out->alpha_flown[i - 1] = nodes[k].alpha;
            k = nodes[k].parent;
        }
        out->witness_grid = n;
        rc = 1;
    }
    free(front);
    free(nodes);
    kset_free(&seen);
    return rc;
}

/* ---- polishing a witness ------------------------------------------------------ */

/* The witness's noise scaled by lambda (u_k -> lambda u_k) from the same
 * start, into xs (n + 1 states) and as (n alphas): 1 if the scaled orbit
 * still ends in Y's basin, else 0.  w is not changed. */
static int try_scaled(const struct model_params *p, const struct attr_set *set, int to,
                      const struct safe_config *cfg, double lambda, const struct safe_result *w,
                      struct map_state *xs, double *as)
{
    xs[0] = w->states[0];
    for (int k = 0; k < w->witness_n; k++) {
        double u = w->alpha_flown[k] / p->alpha - 1.0;
        as[k] = p->alpha * (1.0 + lambda * u);
        struct map_step_info info;
        if (map_step(p, as[k], &xs[k], &xs[k + 1], &info) != MAP_OK)
            return 0;
        xs[k + 1].periods = 0;
    }
    return attr_classify_state(set, &xs[w->witness_n], cfg->classify_budget, 0, 0, 0) == to;
}

/* The largest |u| of the witness, as its rows will show it. */
static double witness_sigma(const struct model_params *p, const struct safe_result *w)
{
    double m = 0;
    for (int k = 0; k < w->witness_n; k++)
        m = fmax(m, fabs(w->alpha_flown[k] / p->alpha - 1.0));
    return m;
}

/* Scans lambda = 1 - POLISH_STEP, 1 - 2 POLISH_STEP, ... down to POLISH_MIN
 * (the set of working lambda is not an interval: the basins interleave),
 * keeps the smallest that still ends in Y's basin as the witness, and
 * returns the witness's sigma. */
#define POLISH_STEP 0.005
#define POLISH_MIN 0.6
static double polish_witness(const struct model_params *p, const struct attr_set *set, int to,
                             const struct safe_config *cfg, struct safe_result *w)
{
    size_t ns = sizeof(struct map_state) * (size_t)(w->witness_n + 1);
    size_t na = sizeof(double) * (size_t)(w->witness_n ? w->witness_n : 1);
    struct map_state *xs = xmalloc(ns), *bx = 0;
    double *as = xmalloc(na), *ba = 0;
    for (double lam = 1 - POLISH_STEP; lam >= POLISH_MIN - 1e-12; lam -= POLISH_STEP)
        if (try_scaled(p, set, to, cfg, lam, w, xs, as)) {
            if (!bx) {
                bx = xmalloc(ns);
                ba = xmalloc(na);
            }
            memcpy(bx, xs, ns);
            memcpy(ba, as, na);
        }
    free(xs);
    free(as);
    if (bx) {
        free(w->states);
        free(w->alpha_flown);
        w->states = bx;
        w->alpha_flown = ba;
    }
    return witness_sigma(p, w);
}

/* ---- the driver ------------------------------------------------------------- */

struct safe_config safe_default_config(void)
{
    return (struct safe_config){.grid_start = 4096, .grid = 32768, .controls = 2, .threads = 0,
                                .time_limit = 25, .target_ratio = 0.7, .max_cells = 1500000,
                                .classify_budget = 3000, .witness_grid = 8192};
}

void safe_result_free(struct safe_result *r)
{
    free(r->states);
    free(r->alpha_flown);
    r->states = 0;
    r->alpha_flown = 0;
}

static void note(const struct safe_sink *s, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void note(const struct safe_sink *s, const char *fmt, ...)
{
    if (!s || !s->note)
        return;
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    s->note(s->ctx, buf);
}

static double mid(double lo, double hi) { return lo > 0 ? sqrt(lo * hi) : 0.5 * hi; }

/* One safe_run: its inputs, its clock and what the grids so far have
 * established. */
struct run {
    const struct model_params *p;
    const struct attr_set *set;
    int from, to;
    const struct safe_config *cfg;
    const struct safe_sink *sink;
    atomic_int *cancel;
    struct safe_result *out;
    const char *xl, *yl;
    double t0, deadline, wit_deadline;
    int timed_out;
    int fail_grid; /* the grid of the last certificate failure */
    /* the last closed certificate's cells: the witness search need not
     * label a node inside it (it is proven outside Y's basin) */
    struct kset cert;
    int cert_ok;
};

static int run_witness(struct run *r, double s, int n, double deadline)
{
    return witness_search(r->p, r->set, r->from, r->to, s, n, r->cfg, r->cert_ok ? &r->cert : 0,
                          r->out->cert_grid, deadline, r->cancel, r->out);
}

/* Doubles sigma from 0.002 up to SAFE_SIGMA_MAX until a witness hops, which
 * sets sigma_hop and *hi; each sigma without one raises *lo.  A time out or
 * a cancel sets timed_out. */
static void hop_scan_up(struct run *r, int n, double *lo, double *hi)
{
    for (double s = 0.002; s <= SAFE_SIGMA_MAX; s *= 2) {
        int rc = run_witness(r, s, n, r->deadline);
        if (rc < 0 || (r->cancel && *r->cancel)) {
            r->timed_out = 1;
            return;
        }
        if (rc == 1) {
            *hi = r->out->sigma_hop = s;
            return;
        }
        *lo = s;
    }
}

/* Bisects (lo, hi] for the lowest sigma with a witness, lowering sigma_hop;
 * only on grids up to witness_grid and within the witness share of the time. */
static void hop_bisect(struct run *r, int n, double lo, double hi)
{
    int wit_more = n <= r->cfg->witness_grid && jobs_now() < r->wit_deadline;
    while (wit_more && !r->timed_out && hi > lo * (1 + SAFE_BISECT_REL)) {
        double s = mid(lo, hi);
        int rc = run_witness(r, s, n, r->wit_deadline);
        if (r->cancel && *r->cancel)
            r->timed_out = 1;
        else if (rc < 0)
            break; /* the witness share of the time is used up */
        else if (rc == 1)
            hi = r->out->sigma_hop = s;
        else
            lo = s;
    }
}

/* The witness on grid n: first an upper sigma (when none is known yet),
 * then bisection from sigma_safe, then the witness found last with its noise
 * scaled down.  Returns 0 when no sigma up to SAFE_SIGMA_MAX gave a witness. */
static int hop_on_grid(struct run *r, int n)
{
    struct safe_result *out = r->out;
    double lo = out->sigma_safe, hi = out->sigma_hop;
    if (!isfinite(hi)) {
        hop_scan_up(r, n, &lo, &hi);
        if (!isfinite(hi))
            return 0;
    }
    hop_bisect(r, n, lo, hi);
    if (out->witness_n > 0 && out->witness_grid == n)
        out->sigma_hop = fmin(out->sigma_hop, polish_witness(r->p, r->set, r->to, r->cfg, out));
    note(r->sink, "%s->%s grid %d: sigma_hop <= %.6g (witness of %d impacts), %.1f s", r->xl,
         r->yl, n, out->sigma_hop, out->witness_n, jobs_now() - r->t0);
    return 1;
}

/* The region cap of a certificate attempt on grid n: max_cells, or
 * SAFE_CAP_FACTOR times the last closed certificate scaled to this grid
 * (never below SAFE_CAP_MIN) when that is smaller. */
static long cert_cap(const struct run *r, int n)
{
    long cap = r->cfg->max_cells;
    if (r->out->cert_cells > 0) {
        double scale = (double)n / r->out->cert_grid;
        double c = SAFE_CAP_FACTOR * scale * scale * (double)r->out->cert_cells;
        cap = (long)fmin((double)cap, fmax(SAFE_CAP_MIN, c));
    }
    return cap;
}

/* Replaces the kept certificate with the nc cells of a closed one. */
static void keep_cert(struct run *r, const uint64_t *cells, long nc)
{
    kset_free(&r->cert);
    kset_init(&r->cert);
    for (long i = 0; i < nc; i++)
        kset_add(&r->cert, cells[i]);
    r->cert_ok = 1;
}

/* One certificate attempt at sigma s on grid n.  A closed one raises
 * sigma_safe and *clo, a failed one lowers *chi and records why; a time
 * out or a cancel sets timed_out. */
static void cert_try(struct run *r, int n, double s, double *clo, double *chi)
{
    struct safe_result *out = r->out;
    long nc = 0, cap = cert_cap(r, n);
    char why[96];
    uint64_t *cells = 0;
    int rc = certify(r->p, r->set, r->from, r->to, s, n, r->cfg->controls, r->cfg->threads, cap,
                     r->deadline, r->cancel, &cells, &nc, why, sizeof why);
    if (rc == 1)
        keep_cert(r, cells, nc);
    free(cells);
    note(r->sink, "%s->%s grid %d: certificate at sigma %.6g: %s (%ld cells), %.1f s", r->xl,
         r->yl, n, s, rc == 1 ? "closed" : rc < 0 ? "time out" : why, nc, jobs_now() - r->t0);
    if (rc < 0 || (r->cancel && *r->cancel)) {
        r->timed_out = 1;
    } else if (rc == 1) {
        *clo = out->sigma_safe = s;
        out->cert_cells = nc;
        out->cert_grid = n;
        if (r->fail_grid != n) /* a failure on a coarser grid says nothing here */
            snprintf(out->cert_fail, sizeof out->cert_fail, "none tried on grid %d", n);
    } else {
        *chi = s;
        r->fail_grid = n;
        snprintf(out->cert_fail, sizeof out->cert_fail, "%s", why);
    }
}

/* The certificate on grid n: first the sigma that reaches the target ratio,
 * then bisection between sigma_safe (or a floor) and the lowest failure; a
 * coarse grid (not the last) gets SAFE_COARSE_TRIES attempts.  An attempt
 * whose region outgrows SAFE_CAP_FACTOR times the last closed one (scaled to
 * this grid) is counted as failed. */
static void cert_on_grid(struct run *r, int n, int last)
{
    struct safe_result *out = r->out;
    double clo = out->sigma_safe > 0 ? out->sigma_safe : out->sigma_hop * SAFE_FLOOR;
    double chi = out->sigma_hop;
    double goal = r->cfg->target_ratio * out->sigma_hop * (1 + SAFE_GOAL_ABOVE);
    int tries = 0, first = clo < goal && goal < chi;
    while (!r->timed_out && clo < goal && chi > clo * (1 + SAFE_BISECT_REL) &&
           (last || tries < SAFE_COARSE_TRIES)) {
        double s = first ? goal : sqrt(clo * chi);
        first = 0;
        tries++;
        cert_try(r, n, s, &clo, &chi);
    }
    note(r->sink, "%s->%s grid %d: sigma_safe >= %.6g (%ld cells), %.1f s", r->xl, r->yl, n,
         out->sigma_safe, out->cert_cells, jobs_now() - r->t0);
}

int safe_run(const struct model_params *p, const struct attr_set *set, int from, int to,
             const struct safe_config *cfg, const struct safe_sink *sink,
             atomic_int *cancel, struct safe_result *out)
{
    memset(out, 0, sizeof *out);
    out->sigma_hop = (double)INFINITY;
    if (!set || from < 0 || to < 0 || from >= set->n || to >= set->n || from == to ||
        set->a[from].kind != ATTR_PERIODIC || set->a[to].kind != ATTR_PERIODIC ||
        cfg->grid_start < 8 || cfg->grid < cfg->grid_start || cfg->controls < 1)
        return -1;
    struct run r = {.p = p, .set = set, .from = from, .to = to, .cfg = cfg, .sink = sink,
                    .cancel = cancel, .out = out};
    r.t0 = jobs_now();
    r.deadline = r.t0 + cfg->time_limit;
    snprintf(out->stop, sizeof out->stop, "grid");
    snprintf(out->cert_fail, sizeof out->cert_fail, "none tried");
    r.xl = set->a[from].label;
    r.yl = set->a[to].label;
    kset_init(&r.cert);
    r.wit_deadline = r.t0 + SAFE_WITNESS_SHARE * cfg->time_limit;
    for (int n = cfg->grid_start; n <= cfg->grid && !r.timed_out; n *= 2) {
        out->grid = n;
        int last = 2 * n > cfg->grid;
        if (!hop_on_grid(&r, n))
            break;
        cert_on_grid(&r, n, last);
        if (out->sigma_safe >= cfg->target_ratio * out->sigma_hop) {
            snprintf(out->stop, sizeof out->stop, "ratio");
            break;
        }
    }
    if (r.timed_out)
        snprintf(out->stop, sizeof out->stop, "time");
    kset_free(&r.cert);
    out->seconds = jobs_now() - r.t0;
    return 0;
}
