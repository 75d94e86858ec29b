/* basin.c: the basin grid job, counts and basin entropy; see include/basin.h. */
#include "basin.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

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
};

static int basin_work(struct job *job, void *arg, int threads);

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
    J->job = job_new(basin_work, J, J->total);
    return J;
}

static void basin_item(void *ctx, uint64_t k, int worker)
{
    (void)worker;
    struct basin_job *J = ctx;
    uint32_t c = J->order[k];
    int W = J->spec.width;
    int i = (int)(c % (uint32_t)W), jr = (int)(c / (uint32_t)W);
    double v0 = basin_cell_v0(&J->spec, i);
    double tau0 = basin_cell_tau0(&J->spec, J->row0 + jr);
    int used = 0;
    int code = J->classify(J->ctx, v0, tau0, &used);
    if (code < -127 || code > 127)
        code = ATTR_FAILED;
    J->impacts[c] = used;
    atomic_store_explicit(&J->code[c], (signed char)code, memory_order_release);
    int L = 0;
    while (L < BASIN_LEVELS - 1 && k >= J->level_start[L + 1])
        L++;
    atomic_fetch_add_explicit(&J->level_done[L], 1, memory_order_release);
}

static int basin_work(struct job *job, void *arg, int threads)
{
    struct basin_job *J = arg;
    return job_for(job, J->total, threads, basin_item, J);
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

static int load_code(const struct basin_job *J, size_t c)
{
    return atomic_load_explicit(&J->code[c], memory_order_acquire);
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
