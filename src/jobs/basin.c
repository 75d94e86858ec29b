/* basin.c: the basin grid job, counts and basin entropy; see include/basin.h. */
#include "basin.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "flight.h"
#include "xalloc.h"

struct basin_spec basin_default_spec(void)
{
    struct basin_spec s = {
        .width = 600, .height = 600, .v0_lo = -3, .v0_hi = 3,
        .tau0_lo = 0, .tau0_hi = MODEL_TWO_PI, .s0 = -0.5, .max_impacts = 20000,
    };
    return s;
}

int basin_spec_check(const struct basin_spec *s, const char **why)
{
    const char *w = 0;
    if (s->width < 1 || s->height < 1)
        w = "the grid needs at least 1 x 1 cells";
    else if (s->width > BASIN_MAX_SIDE || s->height > BASIN_MAX_SIDE)
        w = "a grid side is larger than 20000 cells";
    else if ((long long)s->width * s->height > BASIN_MAX_CELLS)
        w = "the grid has more than 4e7 cells";
    else if (!isfinite(s->v0_lo) || !isfinite(s->v0_hi) || !(s->v0_lo < s->v0_hi))
        w = "the v0 range must be finite with lo < hi";
    else if (!isfinite(s->tau0_lo) || !isfinite(s->tau0_hi) || !(s->tau0_lo < s->tau0_hi))
        w = "the tau0 range must be finite with lo < hi";
    else if (!(s->s0 >= -1 && s->s0 <= 0))
        w = "s0 must be in [-1, 0]";
    else if (s->max_impacts < 1)
        w = "max_impacts must be >= 1";
    if (why)
        *why = w;
    return w ? -1 : 0;
}

double basin_cell_v0(const struct basin_spec *s, int i)
{
    return s->v0_lo + ((double)i + 0.5) * (s->v0_hi - s->v0_lo) / (double)s->width;
}

double basin_cell_tau0(const struct basin_spec *s, int j)
{
    return s->tau0_lo + ((double)j + 0.5) * (s->tau0_hi - s->tau0_lo) / (double)s->height;
}

int basin_spec_locate(const struct basin_spec *s, double v0, double tau0, int *i, int *j)
{
    if (!(v0 >= s->v0_lo && v0 <= s->v0_hi && tau0 >= s->tau0_lo && tau0 <= s->tau0_hi))
        return -1;
    double x = (v0 - s->v0_lo) / (s->v0_hi - s->v0_lo) * s->width;
    double y = (tau0 - s->tau0_lo) / (s->tau0_hi - s->tau0_lo) * s->height;
    int a = (int)x, b = (int)y;
    *i = a < s->width ? a : s->width - 1;
    *j = b < s->height ? b : s->height - 1;
    return 0;
}

int basin_tile_rows(int height, int k, int n, int *row0, int *rows)
{
    if (height < 1 || n < 1 || n > height || k < 1 || k > n)
        return -1;
    long long a = (long long)(k - 1) * height / n, b = (long long)k * height / n;
    *row0 = (int)a;
    *rows = (int)(b - a);
    return 0;
}

int basin_attr_classify(const void *ctx, double v0, double tau0, int *impacts)
{
    const struct basin_attr_ctx *c = ctx;
    return attr_classify_ic(c->set, c->s0, v0, tau0, c->max_impacts, impacts, 0, 0);
}

/* ---- the job ------------------------------------------------------------ */

struct basin_job {
    struct basin_spec spec;
    int row0, rows;
    uint64_t total;
    struct attr_set set;              /* own copy (when classify is the attractor set) */
    struct basin_attr_ctx actx;
    basin_classify_fn classify;
    const void *ctx;

    uint32_t *order;                  /* order[k]: band-relative cell index of item k */
    uint64_t level_start[BASIN_LEVELS + 1]; /* items of level L: [start[L], start[L+1]) */
    atomic_schar *code;               /* rows * width, BASIN_PENDING until done */
    int32_t *impacts;                 /* written before the code's release store */
    atomic_uint_fast64_t level_done[BASIN_LEVELS];
    struct job *job;                  /* the lifecycle: run, cancel, progress, timing */
    int memo;                         /* basin_job_set_memo */
    int8_t *uniform;                  /* memo: label of each lattice cell whose block is
                                         uniform, else -1 (rows * width, at lattice points) */
    int uniform_stride;               /* the lattice uniform[] describes */
    atomic_uint_fast64_t memo_lookups, memo_hits; /* basin_job_memo_stats */
};

static int basin_work(struct job *job, void *arg, int threads);

static int load_code(const struct basin_job *J, size_t c)
{
    return atomic_load_explicit(&J->code[c], memory_order_acquire);
}

/* Level of band-relative cell (i, jr): 0 for the stride-16 lattice, ...,
 * BASIN_LEVELS-1 for cells on no coarser lattice. */
static int cell_level(int i, int jr)
{
    int s = BASIN_COARSE_STRIDE;
    for (int L = 0; L < BASIN_LEVELS - 1; L++, s >>= 1)
        if (i % s == 0 && jr % s == 0)
            return L;
    return BASIN_LEVELS - 1;
}

struct basin_job *basin_job_new(const struct attr_set *set, const struct basin_spec *spec,
                                int row0, int rows, basin_classify_fn classify,
                                const void *ctx)
{
    if (basin_spec_check(spec, 0) != 0 || row0 < 0 || row0 >= spec->height || rows < 0 ||
        rows > spec->height - row0 || (!classify && !set))
        return 0;
    if (rows == 0)
        rows = spec->height - row0;
    struct basin_job *J = xcalloc(1, sizeof *J);
    J->spec = *spec;
    J->row0 = row0;
    J->rows = rows;
    J->total = (uint64_t)rows * (uint64_t)spec->width;
    if (classify) {
        J->classify = classify;
        J->ctx = ctx;
    } else {
        J->set = *set;
        J->actx.set = &J->set;
        J->actx.s0 = spec->s0;
        J->actx.max_impacts = spec->max_impacts;
        J->classify = basin_attr_classify;
        J->ctx = &J->actx;
    }
    size_t n = (size_t)J->total;
    J->order = xmalloc(n * sizeof *J->order);
    J->code = xmalloc(n * sizeof *J->code);
    J->impacts = xcalloc(n, sizeof *J->impacts);
    for (size_t c = 0; c < n; c++)
        atomic_init(&J->code[c], (signed char)BASIN_PENDING);
    /* counting sort of the cells by level, row-major within a level */
    uint64_t count[BASIN_LEVELS] = {0};
    int W = spec->width;
    for (int jr = 0; jr < rows; jr++)
        for (int i = 0; i < W; i++)
            count[cell_level(i, jr)]++;
    J->level_start[0] = 0;
    for (int L = 0; L < BASIN_LEVELS; L++)
        J->level_start[L + 1] = J->level_start[L] + count[L];
    uint64_t fill[BASIN_LEVELS];
    memcpy(fill, J->level_start, sizeof fill);
    for (int jr = 0; jr < rows; jr++)
        for (int i = 0; i < W; i++)
            J->order[fill[cell_level(i, jr)]++] = (uint32_t)((size_t)jr * (size_t)W + (size_t)i);
    for (int L = 0; L < BASIN_LEVELS; L++)
        atomic_init(&J->level_done[L], 0);
    atomic_init(&J->memo_lookups, 0);
    atomic_init(&J->memo_hits, 0);
    J->job = job_new(basin_work, J, J->total);
    return J;
}

void basin_job_set_memo(struct basin_job *J, int on)
{
    J->memo = on && J->classify == basin_attr_classify;
}

void basin_job_memo_stats(const struct basin_job *J, struct basin_memo_stats *st)
{
    struct basin_job *m = (struct basin_job *)(uintptr_t)J; /* atomics need non-const */
    st->lookups = (uint64_t)atomic_load(&m->memo_lookups);
    st->hits = (uint64_t)atomic_load(&m->memo_hits);
}

/* ---- the memo (see basin.h) ---------------------------------------------- */

/* A crossing of the section is located to this accuracy in s: far below a
 * cell (the lookup needs only the cell), so a few Newton steps suffice. */
#define MEMO_S_TOL 1e-9
/* Iterations of the safeguarded Newton method at most: bisection alone
 * halves the bracket (a flight of at most ~10) 40 times, to ~1e-11;
 * Newton needs 2-4. */
#define MEMO_NEWTON 40
/* Impacts watched for a memo hit before the exact classification takes
 * over from where the orbit is (a cell whose crossings lie in no uniform
 * block would otherwise pay the watch for its whole budget). */
#define MEMO_WINDOW 100
/* The first Newton step's estimate of the crossing is screened: farther
 * than this (in cells, beyond the half cell) from every lattice cell with
 * a uniform block, the search ends there without a label.  Newton's error
 * after one step is of the order of the square of the straight-line
 * guess's, far below a quarter cell for a flight that crosses the section
 * transversally; a crossing the screen drops is a lookup missed, never a
 * wrong label. */
#define MEMO_SCREEN 0.25

/* The lattice of the levels before L, in cells: stride 16 for L = 1, ...,
 * 2 for the last level. */
static int memo_stride(int L) { return (2 * BASIN_COARSE_STRIDE) >> L; }

/* Fills J->uniform for the lattice of the levels before L (all complete):
 * at each lattice point (i, jr), the cell's label if it is an attractor
 * and its 8 neighbours on the lattice carry it too, else -1 (also where a
 * neighbour would lie outside the band). */
static void memo_prepare(struct basin_job *J, int L)
{
    int s = memo_stride(L), W = J->spec.width;
    J->uniform_stride = s;
    for (int jr = 0; jr < J->rows; jr += s)
        for (int i = 0; i < W; i += s) {
            int code = -1;
            if (i - s >= 0 && i + s < W && jr - s >= 0 && jr + s < J->rows) {
                code = load_code(J, (size_t)jr * (size_t)W + (size_t)i);
                for (int dj = -s; dj <= s && code >= 0; dj += s)
                    for (int di = -s; di <= s; di += s)
                        if (load_code(J, (size_t)(jr + dj) * (size_t)W + (size_t)(i + di)) != code) {
                            code = -1;
                            break;
                        }
            }
            J->uniform[(size_t)jr * (size_t)W + (size_t)i] = (int8_t)(code >= 0 ? code : -1);
        }
}

/* The lattice cell nearest to the crossing (v, ph), in fractional cell
 * coordinates x (column) and y (band row): its uniform label, or -1 if it
 * has none or the crossing lies farther than 0.5 + slack cells from it (in
 * either direction). */
static int memo_at(const struct basin_job *J, double x, double y, double slack)
{
    int s = J->uniform_stride;
    double fi = s * floor(x / s + 0.5), fj = s * floor(y / s + 0.5);
    if (!(fabs(x - fi) <= 0.5 + slack && fabs(y - fj) <= 0.5 + slack))
        return -1;
    if (fi < 0 || fi >= J->spec.width || fj < 0 || fj >= J->rows)
        return -1;
    return J->uniform[(size_t)fj * (size_t)J->spec.width + (size_t)fi];
}

/* Fractional cell coordinates of the point (v, absolute phase ph) of the
 * section: 0 and *x, *y (cell (i, jr) has its centre at (i, jr)), or -1
 * outside the grid's ranges. */
static int memo_coords(const struct basin_job *J, double v, double ph, double *x, double *y)
{
    const struct basin_spec *sp = &J->spec;
    double span = sp->tau0_hi - sp->tau0_lo;
    double rel = model_reduce_phase(ph - sp->tau0_lo, 0);
    if (!(rel <= span) || !(v >= sp->v0_lo && v <= sp->v0_hi))
        return -1;
    *x = (v - sp->v0_lo) / (sp->v0_hi - sp->v0_lo) * sp->width - 0.5;
    *y = rel / span * sp->height - 0.5 - J->row0;
    return 0;
}

/* The memo label of the flight launched at (phase, s_l, v_l), arriving at
 * the other wall after t_end: where it crosses s = s0 (the safeguarded
 * Newton method on the exact flight, flight.h, in the bracket [0, t_end]
 * where s - s0 changes sign; a step leaving the bracket falls back to
 * bisection), the uniform label of the lattice cell holding the crossing,
 * or -1.  After the first step the estimate is screened (MEMO_SCREEN):
 * far from every uniform cell it ends the search with -1. */
static int memo_flight(const struct basin_job *J, const struct model_params *p, double phase,
                       double s_l, double v_l, double t_end, double s0)
{
    struct flight f;
    struct flight_point pt;
    flight_init(&f, p->alpha, p->beta, p->gamma, phase, s_l, v_l);
    double target = s0 - s_l;                /* ds at the crossing */
    double sg = target < 0 ? -1.0 : 1.0;     /* g = sg (target - ds): > 0 at 0, < 0 at t_end */
    double a = 0, b = t_end, t = 0.5 * t_end;
    if (v_l != 0 && target / v_l > 0 && target / v_l < t_end)
        t = target / v_l;                    /* the straight line of the launch velocity */
    for (int it = 0; it < MEMO_NEWTON; it++) {
        flight_eval(&f, t, &pt);
        double g = sg * (target - pt.ds);
        double x, y;
        if (fabs(g) < MEMO_S_TOL) {
            if (memo_coords(J, pt.v, phase + t, &x, &y) != 0)
                return -1;
            return memo_at(J, x, y, 0.0);
        }
        if (g > 0)
            a = t;
        else
            b = t;
        double tn = t + g / (sg * pt.v);
        if (it == 0 && tn > a && tn < b) {
            /* the estimate after one step: (v, phase) to first order */
            double vn = pt.v + pt.acc * (tn - t);
            if (memo_coords(J, vn, phase + tn, &x, &y) != 0 || memo_at(J, x, y, MEMO_SCREEN) < 0)
                return -1;
        }
        t = (tn > a && tn < b) ? tn : 0.5 * (a + b);
    }
    return -1;
}

/* The memo's hook on the classification (attr_hook): a flight from wall
 * to wall that crosses the section inside a uniform lattice cell ends it
 * with that label. */
struct memo_ctx {
    const struct basin_job *J;
    uint64_t looks;
    int hit;
};

static int memo_hook(void *ctx, const struct map_state *next, const struct map_step_info *info,
                     enum map_status st)
{
    struct memo_ctx *m = ctx;
    const struct basin_job *J = m->J;
    if (st != MAP_OK || next->s == info->launch_s)
        return -1;
    m->looks++;
    int code = memo_flight(J, &J->set.p, info->launch_phase, info->launch_s, info->launch_v,
                           info->delta, J->spec.s0);
    m->hit = code >= 0;
    return code;
}

/* Classification of a cell of level L >= 1 by the memo: the exact rule
 * (attr_classify_ic), with the memo's hook for the first MEMO_WINDOW
 * impacts (a flight between the two walls crosses s0 when -1 < s0 < 0). */
static int memo_classify(struct basin_job *J, double v0, double tau0, int *used)
{
    double s0 = J->spec.s0;
    struct memo_ctx m = {J, 0, 0};
    struct attr_hook hook = {memo_hook, &m, s0 < 0 && s0 > -1 ? MEMO_WINDOW : 0};
    int code = attr_classify_ic_hook(&J->set, s0, v0, tau0, J->spec.max_impacts, used, &hook);
    atomic_fetch_add_explicit(&J->memo_lookups, m.looks, memory_order_relaxed);
    if (m.hit)
        atomic_fetch_add_explicit(&J->memo_hits, 1, memory_order_relaxed);
    return code;
}

/* Cell k of the order, of level L: classified, stored, counted. */
static void basin_cell(struct basin_job *J, uint64_t k, int L)
{
    uint32_t c = J->order[k];
    int W = J->spec.width;
    int i = (int)(c % (uint32_t)W), jr = (int)(c / (uint32_t)W);
    double v0 = basin_cell_v0(&J->spec, i);
    double tau0 = basin_cell_tau0(&J->spec, J->row0 + jr);
    int used = 0, code;
    if (J->memo && L > 0)
        code = memo_classify(J, v0, tau0, &used);
    else
        code = J->classify(J->ctx, v0, tau0, &used);
    if (code < -127 || code > 127)
        code = ATTR_FAILED;
    J->impacts[c] = used;
    atomic_store_explicit(&J->code[c], (signed char)code, memory_order_release);
    atomic_fetch_add_explicit(&J->level_done[L], 1, memory_order_release);
}

/* Level of item k of the order. */
static int item_level(const struct basin_job *J, uint64_t k)
{
    int L = 0;
    while (L < BASIN_LEVELS - 1 && k >= J->level_start[L + 1])
        L++;
    return L;
}

/* The exact classification by the attractor set runs in groups of this
 * many consecutive items, classified together in a lockstep batch
 * (attr_classify_ic_batch: each cell's code and impacts are exactly
 * attr_classify_ic's, so the grid does not depend on the grouping or the
 * thread count; job_for_ranges hands out the groups): enough cells per
 * group that the batch's lanes are seldom idle at its end (a
 * cell may take up to max_impacts), few enough that cancel stays prompt
 * (256 cells of ~245 impacts: about 15 ms). */
#define BASIN_GROUP 256

static void basin_group(void *ctx, uint64_t k0, uint64_t k1, int worker)
{
    (void)worker;
    struct basin_job *J = ctx;
    int n = (int)(k1 - k0), W = J->spec.width;
    double v0[BASIN_GROUP] = {0}, tau0[BASIN_GROUP] = {0};
    int code[BASIN_GROUP], used[BASIN_GROUP];
    for (int g = 0; g < n; g++) {
        uint32_t c = J->order[k0 + (uint64_t)g];
        v0[g] = basin_cell_v0(&J->spec, (int)(c % (uint32_t)W));
        tau0[g] = basin_cell_tau0(&J->spec, J->row0 + (int)(c / (uint32_t)W));
    }
    attr_classify_ic_batch(J->actx.set, J->actx.s0, v0, tau0, n, J->actx.max_impacts, code, used);
    for (int g = 0; g < n; g++) {
        uint32_t c = J->order[k0 + (uint64_t)g];
        int cd = code[g] < -127 || code[g] > 127 ? ATTR_FAILED : code[g];
        J->impacts[c] = used[g];
        atomic_store_explicit(&J->code[c], (signed char)cd, memory_order_release);
        atomic_fetch_add_explicit(&J->level_done[item_level(J, k0 + (uint64_t)g)], 1,
                                  memory_order_release);
    }
}

static void basin_item(void *ctx, uint64_t k, int worker)
{
    (void)worker;
    struct basin_job *J = ctx;
    basin_cell(J, k, item_level(J, k));
}

/* The memo's run: one level at a time, so a level sees only complete
 * coarser ones (index k of level L is item level_start[L] + k). */
struct level_run {
    struct basin_job *J;
    int L;
};

static void level_item(void *ctx, uint64_t k, int worker)
{
    (void)worker;
    const struct level_run *lr = ctx;
    basin_cell(lr->J, lr->J->level_start[lr->L] + k, lr->L);
}

static int basin_work(struct job *job, void *arg, int threads)
{
    struct basin_job *J = arg;
    if (!J->memo && J->classify == basin_attr_classify)
        return job_for_ranges(job, J->total, BASIN_GROUP, threads, basin_group, J);
    if (!J->memo)
        return job_for(job, J->total, threads, basin_item, J);
    if (!J->uniform)
        J->uniform = xmalloc((size_t)J->total);
    for (int L = 0; L < BASIN_LEVELS; L++) {
        uint64_t n = J->level_start[L + 1] - J->level_start[L];
        if (L > 0)
            memo_prepare(J, L);
        struct level_run lr = {J, L};
        if (n && job_for(job, n, threads, level_item, &lr) != 0)
            return -1;
    }
    return 0;
}

int basin_job_run(struct basin_job *J, int threads, const struct job_sink *sink)
{
    return job_run(J->job, threads, sink, 0);
}

void basin_job_cancel(struct basin_job *J) { job_cancel(J->job); }

struct job *basin_lifecycle(const struct basin_job *J) { return J->job; }

int basin_job_levels_done(const struct basin_job *J)
{
    int L = 0;
    while (L < BASIN_LEVELS &&
           atomic_load_explicit(&J->level_done[L], memory_order_acquire) ==
               J->level_start[L + 1] - J->level_start[L])
        L++;
    return L;
}

const struct basin_spec *basin_job_spec(const struct basin_job *J) { return &J->spec; }

void basin_job_band(const struct basin_job *J, int *row0, int *rows)
{
    if (row0)
        *row0 = J->row0;
    if (rows)
        *rows = J->rows;
}

int basin_job_cell(const struct basin_job *J, int i, int j, int *impacts)
{
    if (impacts)
        *impacts = 0;
    int jr = j - J->row0;
    if (i < 0 || i >= J->spec.width || jr < 0 || jr >= J->rows)
        return BASIN_PENDING;
    size_t c = (size_t)jr * (size_t)J->spec.width + (size_t)i;
    int code = load_code(J, c);
    if (code != BASIN_PENDING && impacts)
        *impacts = J->impacts[c];
    return code;
}

int basin_job_peek(const struct basin_job *J, int i, int j)
{
    int jr = j - J->row0;
    if (i < 0 || i >= J->spec.width || jr < 0 || jr >= J->rows)
        return BASIN_PENDING;
    for (int s = 1; s <= BASIN_COARSE_STRIDE; s <<= 1) {
        int ci = i - i % s, cj = jr - jr % s;
        int code = load_code(J, (size_t)cj * (size_t)J->spec.width + (size_t)ci);
        if (code != BASIN_PENDING)
            return code;
    }
    return BASIN_PENDING;
}

void basin_job_free(struct basin_job *J)
{
    if (!J)
        return;
    job_free(J->job); /* cancels and joins a background run */
    free(J->order);
    free(J->code);
    free(J->impacts);
    free(J->uniform);
    free(J);
}

/* ---- results ---------------------------------------------------------- */

void basin_meta_from_set(struct basin_meta *m, const struct attr_set *set)
{
    memset(m, 0, sizeof *m);
    m->p = set->p;
    m->attr_samples = set->cfg.samples;
    m->attr_seed = set->cfg.seed;
    for (int k = 0; k < set->n && k < ATTR_MAX; k++) {
        if (set->a[k].kind != ATTR_PERIODIC)
            continue;
        const struct cycle *c = &set->a[k].cyc;
        snprintf(m->attr_label[m->nattr], sizeof m->attr_label[0], "%s", set->a[k].label);
        snprintf(m->attr_id[m->nattr], sizeof m->attr_id[0], "q=%d m=%d v=%.17g phase=%.17g s=%g",
                 c->q, c->m, c->pts[0].v, c->pts[0].phase, c->pts[0].s);
        m->nattr++;
    }
}

void basin_map_alloc(struct basin_map *m, const struct basin_spec *spec, int row0, int rows)
{
    memset(m, 0, sizeof *m);
    m->spec = *spec;
    m->row0 = row0;
    m->rows = rows;
    size_t n = (size_t)rows * (size_t)spec->width;
    m->code = xmalloc(n ? n : 1);
    memset(m->code, (unsigned char)(signed char)BASIN_PENDING, n);
    m->impacts = xcalloc(n ? n : 1, sizeof *m->impacts);
}

void basin_map_free(struct basin_map *m)
{
    free(m->code);
    free(m->impacts);
    m->code = 0;
    m->impacts = 0;
}

int basin_job_map(const struct basin_job *J, struct basin_map *out)
{
    uint64_t done, total;
    job_progress(J->job, &done, &total);
    if (done != total)
        return -1;
    basin_map_alloc(out, &J->spec, J->row0, J->rows);
    for (size_t c = 0; c < (size_t)total; c++) {
        out->code[c] = (int8_t)load_code(J, c);
        out->impacts[c] = J->impacts[c];
    }
    out->seconds = job_seconds(J->job);
    return 0;
}

void basin_map_count(const struct basin_map *m, struct basin_counts *c)
{
    memset(c, 0, sizeof *c);
    size_t n = (size_t)m->rows * (size_t)m->spec.width;
    c->cells = (long long)n;
    for (size_t k = 0; k < n; k++) {
        int code = m->code[k];
        if (code >= 0 && code < ATTR_MAX)
            c->attr[code]++;
        else if (code == ATTR_NEW_CYCLE)
            c->other++;
        else if (code == ATTR_CHAOS)
            c->chaotic++;
        else if (code == ATTR_UNRESOLVED)
            c->unresolved++;
        else if (code == BASIN_PENDING)
            c->pending++;
        else
            c->failed++;
        c->impacts += (uint64_t)(m->impacts[k] > 0 ? m->impacts[k] : 0);
    }
}

/* Gibbs entropy of each n x n box (Daza et al. 2016; see basin.h):
 * histogram of the codes in the box (256 bins by the code's byte value),
 * S = sum_j p_j ln(1/p_j).  Summed in box order, so a grid gives the same
 * value whatever produced it. */
int basin_entropy(const int8_t *code, int width, int height, int box, double *sb, double *sbb)
{
    *sb = *sbb = (double)NAN;
    if (box < 1 || width < box || height < box)
        return -1;
    int bx = width / box, by = height / box;
    double total = 0, boundary = 0;
    long long nbound = 0;
    int hist[256];
    unsigned char seen[256];
    int nseen;
    double cells = (double)box * (double)box;
    for (int b = 0; b < by; b++)
        for (int a = 0; a < bx; a++) {
            memset(hist, 0, sizeof hist);
            nseen = 0;
            for (int y = b * box; y < (b + 1) * box; y++)
                for (int x = a * box; x < (a + 1) * box; x++) {
                    unsigned char u = (unsigned char)code[(size_t)y * (size_t)width + (size_t)x];
                    if (hist[u]++ == 0)
                        seen[nseen++] = u;
                }
            double S = 0;
            for (int k = 0; k < nseen; k++) {
                double p = hist[seen[k]] / cells;
                S -= p * log(p);
            }
            total += S;
            if (nseen > 1) {
                boundary += S;
                nbound++;
            }
        }
    *sb = total / ((double)bx * (double)by);
    *sbb = nbound ? boundary / (double)nbound : 0.0;
    return 0;
}

const char *basin_code_name(const struct basin_meta *meta, int code)
{
    if (code >= 0)
        return meta && code < meta->nattr ? meta->attr_label[code] : "?";
    switch (code) {
    case ATTR_NEW_CYCLE: return "other";
    case ATTR_CHAOS: return "chaotic";
    case ATTR_UNRESOLVED: return "unresolved";
    case ATTR_FAILED: return "failed";
    case BASIN_PENDING: return "pending";
    default: return "?";
    }
}

/* ---- the explorer's basin grid of the walls (hop.h) by levels ------------- */

/* Cells of the hop grid in levels (as the basin grid's): per wall, the
 * lattice of stride BASIN_COARSE_STRIDE >> L in (iv, iphase). */
struct hop_fill {
    struct hop_grid *g;
    const struct attr_set *set;
    uint32_t *order;                  /* cell indices, level by level */
    uint64_t level_start[BASIN_LEVELS + 1];
    int8_t *uniform;                  /* at lattice points: a uniform block's label, else -1 */
    int stride;                       /* lattice of uniform[] (0: no memo for this level) */
    const struct job_sink *sink;      /* the caller's, fed the whole fill's progress */
    uint64_t base, total;             /* items before this level, all items */
    atomic_uint_fast64_t lookups, hits;
};

/* The uniform label at the lattice point (w, iv, ip) of stride s: the
 * cell's label if it is an attractor and its 8 lattice neighbours carry it
 * too (the phase wraps around; a neighbour beyond the v range: -1). */
static int hop_uniform_at(const struct hop_grid *g, int w, int iv, int ip, int s)
{
    if (iv - s < 0 || iv + s >= g->nv)
        return -1;
    const int8_t *c = g->cell + (size_t)w * (size_t)g->nv * (size_t)g->nphase;
    int code = c[(size_t)iv * (size_t)g->nphase + (size_t)ip];
    if (code < 0)
        return -1;
    for (int dv = -s; dv <= s; dv += s)
        for (int dp = -s; dp <= s; dp += s) {
            int jp = ((ip + dp) % g->nphase + g->nphase) % g->nphase;
            if (c[(size_t)(iv + dv) * (size_t)g->nphase + (size_t)jp] != code)
                return -1;
        }
    return code;
}

static void hop_prepare(struct hop_fill *F, int s)
{
    const struct hop_grid *g = F->g;
    F->stride = g->nphase % s == 0 ? s : 0; /* the wrap must keep the lattice */
    if (!F->stride)
        return;
    for (int w = 0; w < 2; w++)
        for (int iv = 0; iv < g->nv; iv += s)
            for (int ip = 0; ip < g->nphase; ip += s)
                F->uniform[((size_t)w * (size_t)g->nv + (size_t)iv) * (size_t)g->nphase +
                           (size_t)ip] = (int8_t)hop_uniform_at(g, w, iv, ip, s);
}

/* The memo's hook: a pre-impact state inside a lattice cell with a
 * uniform block ends the classification with its label. */
struct hop_memo {
    const struct hop_fill *F;
    uint64_t looks;
    int hit;
};

static int hop_memo_hook(void *ctx, const struct map_state *x, const struct map_step_info *info,
                         enum map_status st)
{
    (void)info;
    (void)st;
    struct hop_memo *m = ctx;
    const struct hop_fill *F = m->F;
    const struct hop_grid *g = F->g;
    int w = x->s > -0.5 ? 0 : 1;
    double av = w == 0 ? x->v : -x->v;
    if (!(av > 0) || av > g->vmax)
        return -1;
    m->looks++;
    int s = F->stride;
    double fx = av / g->vmax * g->nv - 0.5;
    double fy = x->phase / MODEL_TWO_PI * g->nphase - 0.5;
    double ci = s * floor(fx / s + 0.5), cj = s * floor(fy / s + 0.5);
    if (!(fabs(fx - ci) <= 0.5 && fabs(fy - cj) <= 0.5) || ci < 0 || ci >= g->nv)
        return -1;
    int ip = (int)cj;
    if (ip >= g->nphase)
        ip -= g->nphase;
    if (ip < 0)
        ip += g->nphase;
    int code = F->uniform[((size_t)w * (size_t)g->nv + (size_t)ci) * (size_t)g->nphase +
                          (size_t)ip];
    m->hit = code >= 0;
    return code;
}

static void hop_item(void *ctx, uint64_t k, int worker)
{
    (void)worker;
    struct hop_fill *F = ctx;
    struct hop_grid *g = F->g;
    uint64_t i = F->order[F->base + k];
    if (!F->stride) {
        hop_grid_fill_cell(g, F->set, i);
        return;
    }
    struct hop_memo m = {F, 0, 0};
    struct attr_hook hook = {hop_memo_hook, &m, MEMO_WINDOW};
    hop_grid_fill_cell_hook(g, F->set, i, &hook);
    atomic_fetch_add_explicit(&F->lookups, m.looks, memory_order_relaxed);
    if (m.hit)
        atomic_fetch_add_explicit(&F->hits, 1, memory_order_relaxed);
}

/* The caller's sink, told the whole fill's progress. */
static void hop_report(void *ctx, uint64_t done, uint64_t total)
{
    (void)total;
    const struct hop_fill *F = ctx;
    if (F->sink && F->sink->report)
        F->sink->report(F->sink->ctx, F->base + done, F->total);
}

int basin_hop_grid_fill(struct hop_grid *g, const struct attr_set *set, int memo, int threads,
                        const struct job_sink *sink, atomic_int *cancel,
                        struct basin_memo_stats *stats)
{
    uint64_t n = hop_grid_cells(g);
    struct hop_fill F = {.g = g, .set = set, .sink = sink, .total = n};
    atomic_init(&F.lookups, 0);
    atomic_init(&F.hits, 0);
    F.order = xmalloc((size_t)n * sizeof *F.order);
    F.uniform = xmalloc((size_t)n);
    uint64_t count[BASIN_LEVELS] = {0};
    for (uint64_t i = 0; i < n; i++)
        count[cell_level((int)(i % ((uint64_t)g->nv * (uint64_t)g->nphase) /
                                   (uint64_t)g->nphase),
                             (int)(i % (uint64_t)g->nphase))]++;
    F.level_start[0] = 0;
    for (int L = 0; L < BASIN_LEVELS; L++)
        F.level_start[L + 1] = F.level_start[L] + count[L];
    uint64_t fill[BASIN_LEVELS];
    memcpy(fill, F.level_start, sizeof fill);
    for (uint64_t i = 0; i < n; i++) {
        int L = cell_level((int)(i % ((uint64_t)g->nv * (uint64_t)g->nphase) /
                                     (uint64_t)g->nphase),
                               (int)(i % (uint64_t)g->nphase));
        F.order[fill[L]++] = (uint32_t)i;
    }
    struct job_sink level_sink = {hop_report, &F};
    int rc = 0;
    for (int L = 0; L < BASIN_LEVELS && rc == 0; L++) {
        F.base = F.level_start[L];
        if (memo && L >= memo)
            hop_prepare(&F, memo_stride(L));
        else
            F.stride = 0;
        uint64_t c = F.level_start[L + 1] - F.level_start[L];
        if (c)
            rc = jobs_parallel_for(c, threads, hop_item, &F, &level_sink, cancel);
    }
    if (stats) {
        stats->lookups = (uint64_t)atomic_load(&F.lookups);
        stats->hits = (uint64_t)atomic_load(&F.hits);
    }
    free(F.order);
    free(F.uniform);
    return rc;
}
