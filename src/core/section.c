/* section.c: the certified section-crossing finder; method, the no-miss
 * argument and accuracy in include/section.h. */
#include "section.h"

#include <math.h>

/* Newton steps before giving up on a bracket (bisection halves it each
 * time Newton fails, so 60 steps reach 4 ulp from any double bracket). */
enum { NEWTON_ITERS = 60 };

struct cross_ctx {
    const struct flight *f;
    double s_sec, M;
    double *out;
    int cap, n;
};

struct gpt {
    double t, g, v;
    int sign; /* sign of g just after t (g = 0: that of v, then of s'') */
};

static struct gpt eval_at(const struct cross_ctx *x, double t)
{
    struct flight_point p;
    flight_eval(x->f, t, &p);
    struct gpt q = {t, x->f->s0 + p.ds - x->s_sec, p.v, 0};
    double s = q.g != 0 ? q.g : (p.v != 0 ? p.v : p.acc);
    q.sign = s > 0 ? 1 : -1;
    return q;
}

static void emit(struct cross_ctx *x, double t)
{
    if (x->n < x->cap)
        x->out[x->n] = t;
    x->n++;
}

/* The root of g on [a.t, b.t], where g is strictly monotone and a.sign !=
 * b.sign: bracketed Newton, bisection whenever Newton leaves the bracket or
 * stalls. */
static double refine(const struct cross_ctx *x, struct gpt a, struct gpt b)
{
    const double ulp = 2.220446049250313e-16;
    double lo = a.t, hi = b.t;
    int slo = a.sign;
    /* Newton from the end with the smaller |g| */
    const struct gpt *e = fabs(a.g) < fabs(b.g) ? &a : &b;
    double t = e->v != 0 ? e->t - e->g / e->v : 0.5 * (lo + hi);
    double dold = hi - lo;
    for (int it = 0; it < NEWTON_ITERS; it++) {
        if (!(t > lo && t < hi))
            t = 0.5 * (lo + hi);
        struct gpt q = eval_at(x, t);
        if (q.g == 0)
            return t;
        if (q.sign == slo)
            lo = t;
        else
            hi = t;
        if (hi - lo <= 4 * ulp * fmax(1.0, fabs(t)))
            return 0.5 * (lo + hi);
        double tn = q.v != 0 ? t - q.g / q.v : (double)NAN;
        double step = fabs(tn - t);
        if (!(tn > lo && tn < hi) || !(step <= 0.5 * dold)) {
            /* Newton left the bracket or does not converge fast: bisect */
            tn = 0.5 * (lo + hi);
            dold = hi - lo;
        } else {
            dold = step;
            if (step <= ulp * fmax(1.0, fabs(t)))
                return tn;
        }
        t = tn;
    }
    return 0.5 * (lo + hi);
}

static void search(struct cross_ctx *x, struct gpt a, struct gpt b, int depth)
{
    double h = 0.5 * (b.t - a.t);
    struct gpt c = eval_at(x, a.t + h);
    double rem = 0.5 * x->M * h * h;
    /* no zero: |g(t)| >= |g(c)| - |g'(c)| h - M h^2 / 2 > 0 on the interval */
    if (fabs(c.g) > fabs(c.v) * h + rem)
        return;
    /* strictly monotone: |g'(t)| >= |g'(c)| - M h > 0 */
    if (fabs(c.v) > x->M * h) {
        if (a.sign != b.sign)
            emit(x, refine(x, a, b));
        return;
    }
    if (h < 0.5 * SECTION_TINY || depth >= SECTION_MAX_DEPTH) {
        /* a near-tangency: one crossing if the sign changes across it */
        if (a.sign != b.sign)
            emit(x, c.t);
        return;
    }
    search(x, a, c, depth + 1);
    search(x, c, b, depth + 1);
}

int section_crossings(const struct flight *f, double T, double s_sec, double *t_out, int cap)
{
    if (!(T > 0) || !isfinite(T) || !isfinite(s_sec))
        return 0;
    struct cross_ctx x = {f, s_sec, flight_bound_acc(f, 1.0), t_out, cap < 0 ? 0 : cap, 0};
    if (!isfinite(x.M))
        return 0;
    search(&x, eval_at(&x, 0), eval_at(&x, T), 0);
    return x.n;
}
