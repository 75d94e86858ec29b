/* publish.c: what the engine publishes and how a view copies it
 * (include/engine.h "PUBLISHING"): the shared ring of impacts, the density
 * histogram, the status, the attractors, the wake pipe, engine_sync.
 *
 * The hop summary is not computed by the engine thread: a publication
 * carries the tracker (a plain copy) and engine_sync summarises it after
 * unlocking, once per sync.  hop_summary costs up to ~1 ms (its Poisson
 * bound sums k terms a hundred times for k <= 1000 hops), so at one
 * publication per ENGINE_PUBLISH_INTERVAL it would cost the trajectory
 * that share of its time; per sync it costs the UI thread one summary per
 * frame. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "internal.h"
#include "xalloc.h"

static int set_nonblock(int fd)
{
    int fl = fcntl(fd, F_GETFL);
    int fd_fl = fcntl(fd, F_GETFD);
    if (fl < 0 || fd_fl < 0)
        return -1;
    if (fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0 || fcntl(fd, F_SETFD, fd_fl | FD_CLOEXEC) < 0)
        return -1;
    return 0;
}

int engine_pub_init(struct engine_pub *p, int cap, double hist_vmin, double hist_vmax)
{
    memset(p, 0, sizeof *p);
    pthread_mutex_init(&p->lock, 0);
    p->wake_rd = p->wake_wr = -1;
    p->cap = cap;
    p->ring = xcalloc((size_t)cap, sizeof *p->ring);
    p->hist = xcalloc(HIST_CELLS, sizeof *p->hist);
    p->hist_vmin = hist_vmin;
    p->hist_vmax = hist_vmax;
    p->attrs = xcalloc(1, sizeof *p->attrs);
    int fds[2];
    if (pipe(fds) != 0)
        return -1;
    p->wake_rd = fds[0];
    p->wake_wr = fds[1];
    return set_nonblock(fds[0]) != 0 || set_nonblock(fds[1]) != 0 ? -1 : 0;
}

void engine_pub_free(struct engine_pub *p)
{
    pthread_mutex_destroy(&p->lock);
    if (p->wake_rd >= 0)
        close(p->wake_rd);
    if (p->wake_wr >= 0)
        close(p->wake_wr);
    free(p->ring);
    free(p->hist);
    free(p->attrs);
}

static void wake_ui(struct engine_pub *p)
{
    char b = 1;
    ssize_t w;
    do
        w = write(p->wake_wr, &b, 1);
    while (w < 0 && errno == EINTR);
    /* EAGAIN: the pipe is full, the UI is woken anyway */
}

/* Counts k impacts' bins into a histogram. */
static void hist_count(uint32_t *hist, const uint32_t *bins, int k, uint64_t *total,
                       uint64_t *outside, uint32_t *max)
{
    uint32_t hmax = *max;
    uint64_t out = 0, skipped = 0;
    for (int i = 0; i < k; i++) {
        uint32_t b = bins[i];
        if (b == ENGINE_BIN_OUTSIDE) {
            out++;
        } else if (b == ENGINE_BIN_TRANSIENT) {
            skipped++; /* counted nowhere (engine.h TRANSIENT) */
        } else {
            uint32_t c = ++hist[b];
            if (c > hmax)
                hmax = c;
        }
    }
    *outside += out;
    *total += (uint64_t)k - out - skipped;
    *max = hmax;
}

void engine_pub_publish(struct engine_pub *p, const struct engine_status *s,
                        const struct hop_tracker *hop, const struct engine_impact *stage,
                        const uint32_t *bins, int k)
{
    int first = k > p->cap ? k - p->cap : 0;
    pthread_mutex_lock(&p->lock);
    /* ring: only the newest cap of the staged impacts can survive */
    int slot = (int)((p->seq + (uint64_t)first) % (uint64_t)p->cap);
    for (int i = first; i < k; i++) {
        p->ring[slot] = stage[i];
        if (++slot == p->cap)
            slot = 0;
    }
    p->seq += (uint64_t)k;
    p->count = p->count + k > p->cap ? p->cap : p->count + k;
    /* histogram: every staged impact after its epoch's transient counts */
    if (k) {
        hist_count(p->hist, bins, k, &p->hist_total, &p->hist_outside, &p->hist_max);
        p->hist_gen++;
    }
    p->status = *s;
    if (s->hop_ready)
        p->hop = *hop;
    p->gen++;
    int need_wake = !p->wake_pending;
    p->wake_pending = 1;
    pthread_mutex_unlock(&p->lock);
    if (need_wake)
        wake_ui(p);
}

void engine_pub_reset_hist(struct engine_pub *p, double vmin, double vmax)
{
    pthread_mutex_lock(&p->lock);
    memset(p->hist, 0, sizeof p->hist[0] * HIST_CELLS);
    p->hist_total = p->hist_outside = 0;
    p->hist_max = 0;
    p->hist_vmin = vmin;
    p->hist_vmax = vmax;
    p->hist_gen++;
    pthread_mutex_unlock(&p->lock);
}

void engine_pub_clear_ring(struct engine_pub *p)
{
    pthread_mutex_lock(&p->lock);
    p->count = 0;
    p->clears++;
    pthread_mutex_unlock(&p->lock);
}

void engine_pub_attrs(struct engine_pub *p, const struct attr_set *set)
{
    pthread_mutex_lock(&p->lock);
    p->attr_ready = set != 0;
    if (set)
        *p->attrs = *set;
    p->attr_gen++;
    pthread_mutex_unlock(&p->lock);
}

int engine_wake_fd(const struct engine *e) { return e->pub.wake_rd; }

void engine_view_init(struct engine_view *v, int cap)
{
    memset(v, 0, sizeof *v);
    if (cap < 1)
        cap = 1;
    v->ring = xcalloc((size_t)cap, sizeof *v->ring);
    v->cap = cap;
    v->hist = xcalloc(HIST_CELLS, sizeof *v->hist);
    v->sync = xcalloc(1, sizeof *v->sync);
    v->status.current_label = ENGINE_LABEL_UNKNOWN;
    /* no step yet: the exponents and the identity are undefined, as in the
     * engine's own status before its first step (lyap.h) */
    v->status.lyap[0] = v->status.lyap[1] = (double)NAN;
    v->status.identity = (double)NAN;
}

void engine_view_free(struct engine_view *v)
{
    free(v->ring);
    free(v->hist);
    free(v->sync);
    v->ring = 0;
    v->hist = 0;
    v->sync = 0;
    v->cap = v->count = v->head = 0;
}

/* Copies the newest k impacts of the shared ring after v's newest. */
static void copy_ring(const struct engine_pub *p, struct engine_view *v, uint64_t k)
{
    int src = (int)((p->seq - k) % (uint64_t)p->cap);
    int dst = (v->head + v->count) % v->cap;
    for (uint64_t i = 0; i < k; i++) {
        v->ring[dst] = p->ring[src];
        if (++src == p->cap)
            src = 0;
        if (++dst == v->cap)
            dst = 0;
    }
    int over = v->count + (int)k - v->cap;
    if (over > 0) {
        v->head = (v->head + over) % v->cap;
        v->count = v->cap;
    } else {
        v->count += (int)k;
    }
}

int engine_sync(struct engine *e, struct engine_view *v)
{
    struct engine_pub *p = &e->pub;
    struct engine_view_sync *vs = v->sync;
    /* drain first: a publication after our copy below finds wake_pending
     * clear and writes a fresh byte, so no wake-up is lost */
    char buf[64];
    while (read(p->wake_rd, buf, sizeof buf) > 0)
        ;
    pthread_mutex_lock(&p->lock);
    p->wake_pending = 0;
    if (v->generation == p->gen) {
        pthread_mutex_unlock(&p->lock);
        return 0;
    }
    v->generation = p->gen;
    v->status = p->status;
    if (p->status.hop_ready)
        vs->hop = p->hop;
    if (v->attr_generation != p->attr_gen) {
        v->attr_generation = p->attr_gen;
        v->attr_ready = p->attr_ready;
        if (p->attr_ready)
            v->attrs = *p->attrs;
    }
    /* the ring: a clear empties it, then the newest impacts are appended */
    if (vs->clears != p->clears) {
        vs->clears = p->clears;
        v->count = v->head = 0;
    }
    uint64_t fresh = p->seq - vs->seq;
    uint64_t k = fresh;
    if (k > (uint64_t)p->count)
        k = (uint64_t)p->count;
    if (k > (uint64_t)v->cap)
        k = (uint64_t)v->cap;
    v->missed += fresh - k;
    if (k)
        copy_ring(p, v, k);
    vs->seq = p->seq;
    if (v->hist_generation != p->hist_gen) {
        v->hist_generation = p->hist_gen;
        memcpy(v->hist, p->hist, sizeof v->hist[0] * HIST_CELLS);
        v->hist_vmin = p->hist_vmin;
        v->hist_vmax = p->hist_vmax;
        v->hist_total = p->hist_total;
        v->hist_outside = p->hist_outside;
        v->hist_max = p->hist_max;
    }
    pthread_mutex_unlock(&p->lock);
    engine_status_hops(&v->status, &vs->hop);
    return 1;
}

void engine_view_add(struct engine_view *v, const struct engine_impact *x, uint32_t bin)
{
    if (v->count < v->cap) {
        v->ring[(v->head + v->count) % v->cap] = *x;
        v->count++;
    } else {
        v->ring[v->head] = *x;
        v->head = (v->head + 1) % v->cap;
    }
    hist_count(v->hist, &bin, 1, &v->hist_total, &v->hist_outside, &v->hist_max);
}
