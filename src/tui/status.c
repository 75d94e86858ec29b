/* status.c: the status line (include/tui.h).
 *
 * Fields, in display order, each with a priority (lower = dropped last):
 *   α β γ r σ seed | v0 τ0 (the initial condition) | n=<impacts this epoch>
 *   transient=<k>/<T> (while the epoch is in its transient: the λ are
 *   "-" until it is over, engine.h TRANSIENT) |
 *   total=<impacts since the start> impacts/s | label hops λ1 λ2 | stick |
 *   epoch | state
 * They are packed left to right into rows of the terminal width, at most
 * UI_MAX_STATUS_ROWS rows; while they do not fit, the field with the worst
 * priority is dropped.  n=, α and σ are never dropped (tests and users read
 * them).  In ASCII mode the Greek names are spelt out. */
#include "tui.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

enum { N_FIELDS = 20, FIELD_MAX = 64 };

struct field {
    char text[FIELD_MAX];
    int prio;     /* 0 never dropped, larger dropped first */
    int on;
};

/* %.6g with a trailing-zero free look: 0.1, 1.985, -0.0114. */
static void num(char *buf, size_t cap, double x)
{
    if (!isfinite(x))
        snprintf(buf, cap, "-");
    else
        snprintf(buf, cap, "%.6g", x);
}

static void lyapnum(char *buf, size_t cap, double x)
{
    if (!isfinite(x))
        snprintf(buf, cap, "-");
    else
        snprintf(buf, cap, "%+.4f", x);
}

static void rate(char *buf, size_t cap, double ips)
{
    if (!(ips >= 0) || !isfinite(ips))
        snprintf(buf, cap, "-");
    else if (ips >= 1e6)
        snprintf(buf, cap, "%.2fM", ips / 1e6);
    else if (ips >= 1e3)
        snprintf(buf, cap, "%.1fk", ips / 1e3);
    else
        snprintf(buf, cap, "%.0f", ips);
}

const char *ui_label_name(const struct engine_view *ev, int label)
{
    if (label == ENGINE_LABEL_UNKNOWN || !ev->attr_ready)
        return "?";
    if (label == ENGINE_LABEL_NONE || label < 0)
        return "none";
    if (label < ev->attrs.n)
        return ev->attrs.a[label].label;
    return "?";
}

static void add(struct field *f, int *n, int prio, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static void add(struct field *f, int *n, int prio, const char *fmt, ...)
{
    if (*n >= N_FIELDS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(f[*n].text, FIELD_MAX, fmt, ap);
    va_end(ap);
    f[*n].prio = prio;
    f[*n].on = 1;
    (*n)++;
}

static int pack(const struct field *f, int n, int w, char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX],
                int max_rows)
{
    int row = 0, used = 0;
    rows[0][0] = '\0';
    size_t bytes = 0;
    for (int i = 0; i < n; i++) {
        if (!f[i].on)
            continue;
        int len = canvas_utf8_len(f[i].text);
        int need = used ? len + 1 : len;
        if (used && used + need > w) {
            row++;
            if (row >= max_rows)
                return max_rows + 1;
            rows[row][0] = '\0';
            used = 0;
            bytes = 0;
            need = len;
        }
        size_t tl = strlen(f[i].text);
        if (bytes + tl + 2 >= UI_STATUS_ROW_MAX)
            return max_rows + 1;
        if (used)
            rows[row][bytes++] = ' ';
        memcpy(rows[row] + bytes, f[i].text, tl + 1);
        bytes += tl;
        used += need;
    }
    return row + 1;
}

int ui_status_format(const struct engine_view *ev, const struct ui_state *st, int w,
                     char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX])
{
    struct field f[N_FIELDS];
    int n = 0;
    char a[32], b[32], g[32], r[32], s[32], l1[32], l2[32], ips[32], spd[32];
    int ascii = st ? st->ascii : 0;
    num(a, sizeof a, ev->status.p.alpha);
    num(b, sizeof b, ev->status.p.beta);
    num(g, sizeof g, ev->status.p.gamma);
    num(r, sizeof r, ev->status.p.r);
    num(s, sizeof s, ev->status.sigma);
    lyapnum(l1, sizeof l1, ev->status.lyap[0]);
    lyapnum(l2, sizeof l2, ev->status.lyap[1]);
    rate(ips, sizeof ips, ev->status.ips);
    ui_speed_format(ev->status.speed, spd, sizeof spd);

    add(f, &n, 0, ascii ? "alpha=%s" : "α=%s", a);
    add(f, &n, 5, ascii ? "beta=%s" : "β=%s", b);
    add(f, &n, 5, ascii ? "gamma=%s" : "γ=%s", g);
    add(f, &n, 5, "r=%s", r);
    add(f, &n, 0, ascii ? "sigma=%s" : "σ=%s", s);
    if (ev->status.ramp_active) /* the sigma ramp (engine.h "SIGMA RAMP") */
        add(f, &n, 0, ascii ? "RAMP->%g(+%.2g/impact)" : "RAMP→%g(+%.2g/impact)", ev->status.ramp_ceiling,
            ev->status.ramp_rate);
    add(f, &n, 4, "seed=%llu", (unsigned long long)ev->status.seed);
    char v0[32], t0[32];
    num(v0, sizeof v0, ev->status.v0);
    num(t0, sizeof t0, ev->status.tau0);
    add(f, &n, 2, ascii ? "v0=%s tau0=%s" : "v0=%s τ0=%s", v0, t0);
    add(f, &n, 0, "n=%llu", (unsigned long long)ev->status.n);
    if (ev->status.transient > 0 && !ev->status.transient_over)
        add(f, &n, 1, "transient=%llu/%llu", (unsigned long long)ev->status.n,
            (unsigned long long)ev->status.transient);
    add(f, &n, 3, "total=%llu", (unsigned long long)ev->status.total);
    add(f, &n, 3, "%s/s", ips);
    add(f, &n, 1, "label=%s", ui_label_name(ev, ev->count > 0 ? ev->status.current_label
                                                              : ENGINE_LABEL_UNKNOWN));
    if (ev->status.hop_ready) /* this epoch's hops (the hop view has the rest) */
        add(f, &n, 1, "hops=%llu", (unsigned long long)ev->status.hop.hops);
    add(f, &n, 2, ascii ? "l1=%s" : "λ1=%s", l1);
    add(f, &n, 2, ascii ? "l2=%s" : "λ2=%s", l2);
    add(f, &n, 4, "stick=%llu", (unsigned long long)ev->status.stick_count);
    add(f, &n, 3, "epoch=%u", (unsigned)ev->status.epoch);
    if (ev->status.paused)
        add(f, &n, 0, "PAUSED");
    else
        add(f, &n, 1, "speed=%s", spd);
    if (ev->status.map_status >= 2) /* stuck forever, stalled, bad input: the orbit ended */
        add(f, &n, 0, "%s", ev->status.map_status == 2 ? "STUCK" : "ENDED");

    if (w < 1)
        w = 1;
    for (;;) {
        int got = pack(f, n, w, rows, UI_MAX_STATUS_ROWS);
        if (got <= UI_MAX_STATUS_ROWS)
            return got;
        /* drop the worst-priority field still on (the last one of it) */
        int worst = -1;
        for (int i = 0; i < n; i++)
            if (f[i].on && f[i].prio > 0 && (worst < 0 || f[i].prio >= f[worst].prio))
                worst = i;
        if (worst < 0) {
            /* only the essential ones left and still too wide: cut */
            pack(f, n, 1 << 20, rows, 1);
            return 1;
        }
        f[worst].on = 0;
    }
}
