/* test_enclose.c: the interval sine and cosine of the enclosures
 * (enc_sincos, enclose.h) against long-double sinl and cosl sampled
 * densely (a reference 11 bits more precise than the double flight_sincos
 * it encloses), and the march of enc_image_box against map_step (the
 * impact finder of map.c, a different code path) on boxes whose flights
 * graze a wall. */
#include <math.h>

#include "enclose.h"
#include "map.h"
#include "rng.h"
#include "testlib.h"

#define PI_L 3.14159265358979323846264338327950288L

struct trig_check {
    int outside;    /* samples outside the enclosure */
    int missed_ext; /* an extremum inside the interval, not in the enclosure */
    int too_wide;   /* wider than the samples by more than the slack */
};

/* One interval x: every sample t (its ends, their neighbours, a mesh of
 * 401 points, 41 on an interval below 1e-6) has sinl(t), cosl(t) inside
 * enc_sincos(x); every multiple
 * k pi/2 inside x (by long-double pi) puts its extremum in; and neither
 * bound lies beyond the sampled extremes by more than 1e-9 plus the mesh's
 * miss (step^2 / 2). */
static void check_trig(struct enc_iv x, struct trig_check *c)
{
    struct enc_iv s, co;
    enc_sincos(x, &s, &co);
    struct enc_iv s1 = enc_sin(x), c1 = enc_cos(x);
    if (s1.lo != s.lo || s1.hi != s.hi || c1.lo != co.lo || c1.hi != co.hi)
        c->outside++; /* enc_sin and enc_cos are enc_sincos's halves */
    long double smin = 2, smax = -2, cmin = 2, cmax = -2;
    double w = x.hi - x.lo;
    const int mesh = w > 1e-6 ? 400 : 40; /* a few ulp wide: 40 points reach them all */
    for (int i = -4; i <= mesh; i++) {
        double t;
        if (i == -4)
            t = x.lo;
        else if (i == -3)
            t = x.hi;
        else if (i == -2)
            t = fmin(nextafter(x.lo, HUGE_VAL), x.hi);
        else if (i == -1)
            t = fmax(nextafter(x.hi, -HUGE_VAL), x.lo);
        else
            t = fmin(x.lo + w * i / mesh, x.hi);
        long double st = sinl((long double)t), ct = cosl((long double)t);
        if (st < (long double)s.lo || st > (long double)s.hi || ct < (long double)co.lo ||
            ct > (long double)co.hi)
            c->outside++;
        smin = fminl(smin, st);
        smax = fmaxl(smax, st);
        cmin = fminl(cmin, ct);
        cmax = fmaxl(cmax, ct);
    }
    long k0 = (long)ceill((long double)x.lo / (PI_L / 2));
    long k1 = (long)floorl((long double)x.hi / (PI_L / 2));
    for (long k = k0; k <= k1 && k1 - k0 < 8; k++) {
        long m = ((k % 4) + 4) % 4;
        if ((m == 0 && co.hi != 1) || (m == 1 && s.hi != 1) || (m == 2 && co.lo != -1) ||
            (m == 3 && s.lo != -1))
            c->missed_ext++;
    }
    long double step = (long double)w / mesh, slack = 1e-9L + 0.5L * step * step;
    if ((long double)s.hi > smax + slack || (long double)s.lo < smin - slack ||
        (long double)co.hi > cmax + slack || (long double)co.lo < cmin - slack)
        c->too_wide++;
}

/* Random intervals over the range the enclosures use (phases plus flight
 * times up to ENC_T_MAX, and below 0), every width class from a point to
 * nearly 2 pi (each side of the narrow form's 1e-9); and intervals at,
 * around and just beside every multiple of pi/2 in that range, from a
 * point to 1e-3 wide. */
TEST(enclose_sincos_contains_long_double_samples)
{
    struct rng g;
    rng_seed(&g, 17, 0);
    struct trig_check c = {0, 0, 0};
    const double widths[] = {0, 1e-15, 1e-12, 5e-10, 0.999e-9, 1.001e-9, 1e-7, 1e-4, 1e-2,
                             0.3, 2, 6};
    const int nw = (int)(sizeof widths / sizeof widths[0]);
    int n = 0;
    for (int k = 0; k < TEST_SAMPLE(1200); k++, n++) {
        double a = -10 + 120 * rng_uniform(&g);
        double w = widths[k % nw] * (k % (2 * nw) < nw ? 1 : rng_uniform(&g));
        check_trig((struct enc_iv){a, a + w}, &c);
    }
    const double around[] = {0, 1e-15, 1e-12, 1e-10, 1e-9, 1e-6, 1e-3};
    for (int k = -8; k <= 72; k++) {
        double x0 = (double)(k * (PI_L / 2)); /* the double nearest k pi/2 */
        for (int j = 0; j < (int)(sizeof around / sizeof around[0]); j++, n += 4) {
            double w = around[j];
            check_trig((struct enc_iv){x0 - w, x0 + w}, &c);
            check_trig((struct enc_iv){x0, x0 + w}, &c);
            check_trig((struct enc_iv){x0 - w, x0}, &c);
            /* beside it: the extremum just outside, within the slack */
            double b = nextafter(nextafter(x0, HUGE_VAL), HUGE_VAL);
            check_trig((struct enc_iv){b, b + w}, &c);
        }
    }
    CHECK_MSG(c.outside == 0, "%d of %d intervals: a long-double sample outside", c.outside, n);
    CHECK_MSG(c.missed_ext == 0, "%d extrema inside an interval missing from its enclosure",
              c.missed_ext);
    CHECK_MSG(c.too_wide == 0, "%d of %d enclosures wider than the samples by > 1e-9",
              c.too_wide, n);
    /* NaN, width >= 2 pi and arguments beyond 1e5 give [-1, 1] */
    struct enc_iv s, co;
    enc_sincos((struct enc_iv){(double)NAN, 1}, &s, &co);
    CHECK(s.lo == -1 && s.hi == 1 && co.lo == -1 && co.hi == 1);
    enc_sincos((struct enc_iv){1, 1 + 6.3}, &s, &co);
    CHECK(s.lo == -1 && s.hi == 1 && co.lo == -1 && co.hi == 1);
    enc_sincos((struct enc_iv){2e5, 2e5 + 1e-3}, &s, &co);
    CHECK(s.lo == -1 && s.hi == 1 && co.lo == -1 && co.hi == 1);
}

/* The wall an impact from (phase, v) on its wall lands on (map_step), or 1
 * when the step is not an ordinary impact. */
static int image_wall(const struct model_params *p, double alpha, double phase, double v)
{
    struct map_state x = {.phase = phase, .periods = 0, .s = v > 0 ? 0 : -1, .v = v}, y;
    struct map_step_info info;
    if (map_step(p, alpha, &x, &y, &info) != MAP_OK)
        return 1;
    return y.s > -0.5 ? 0 : -1;
}

/* Does every sampled image (corners and 400 random points of the box, at
 * the box's alpha) lie in the enclosure, on its wall? */
static int samples_inside(const struct model_params *p, struct enc_iv V, struct enc_iv PH,
                          double alpha, const struct enc_image *im, struct rng *g)
{
    for (int k = 0; k < 404; k++) {
        struct map_state x = {.phase = PH.lo + (PH.hi - PH.lo) * rng_uniform(g), .periods = 0,
                              .s = V.hi > 0 ? 0 : -1,
                              .v = V.lo + (V.hi - V.lo) * rng_uniform(g)};
        if (k < 4) {
            x.v = k & 1 ? V.hi : V.lo;
            x.phase = k & 2 ? PH.hi : PH.lo;
        }
        struct map_state y;
        struct map_step_info info;
        if (map_step(p, alpha, &x, &y, &info) != MAP_OK)
            return 0;
        double ph = x.phase + info.delta;
        int w = y.s > -0.5 ? 0 : -1;
        if (w != im->wall || y.v < im->v.lo || y.v > im->v.hi || ph < im->phase.lo ||
            ph > im->phase.hi)
            return 0;
    }
    return 1;
}

/* Grazing flights.  At each of several launch phases, on each wall, the
 * pre-impact speed at which the flight switches from returning to its own
 * wall to reaching the other is found by bisection on map_step's image
 * wall: there the flight touches the other wall tangentially.  A box
 * around it, its centre on the returning side (so the centre's own
 * flight clears the other wall), holds flights that touch the other wall
 * first: enc_image_box must refuse it.  Boxes on the returning side at
 * 1e-3 .. 3e-2 from the graze (apex just below the other wall) must be
 * refused or enclose map_step's images, and the farthest must be enclosed
 * (the march then passes close to the wall without touching it). */
TEST(enclose_march_refuses_grazing_boxes)
{
    struct model_params p = model_paper_params();
    struct rng g;
    rng_seed(&g, 19, 1);
    int pairs = 0, straddle_ok = 0, near_bad = 0, far_refused = 0, near_boxes = 0;
    const double alpha = p.alpha, hw = 1e-4, hp = 1e-5;
    for (int wall = -1; wall <= 0; wall++) {
        double sgn = wall == 0 ? 1 : -1; /* the sign of v on this wall */
        for (int j = 0; j < 12; j++) {
            double th = 0.25 + 0.5 * j;
            /* |v| from slow (returns) upwards until the image wall changes */
            double slow = 0, fast = 0;
            int found = 0;
            for (double a = 0.05; a < 4 && !found; a += 0.01) {
                int w0 = image_wall(&p, alpha, th, sgn * a);
                int w1 = image_wall(&p, alpha, th, sgn * (a + 0.01));
                if (w0 == wall && w1 == -1 - wall) {
                    slow = a;
                    fast = a + 0.01;
                    found = 1;
                }
            }
            if (!found)
                continue;
            for (int it = 0; it < 60; it++) {
                double m = 0.5 * (slow + fast);
                int w = image_wall(&p, alpha, th, sgn * m);
                if (w == wall)
                    slow = m;
                else if (w == -1 - wall)
                    fast = m;
                else
                    break;
            }
            double a0 = 0.5 * (slow + fast); /* the grazing speed */
            struct enc_iv PH = {th - hp, th + hp}, AL = {alpha, alpha};
            /* the box: centre 0.3 hw on the returning (slower) side */
            double ac = a0 - 0.3 * hw;
            struct enc_iv V = sgn > 0 ? (struct enc_iv){ac - hw, ac + hw}
                                      : (struct enc_iv){-(ac + hw), -(ac - hw)};
            int wlo = image_wall(&p, alpha, th, sgn * (ac - hw));
            int whi = image_wall(&p, alpha, th, sgn * (ac + hw));
            if (!(wlo == wall && whi == -1 - wall))
                continue; /* not a clean graze here */
            pairs++;
            struct enc_image im;
            if (enc_image_box(&p, V, PH, AL, &im) == ENC_OK)
                straddle_ok++;
            const double offs[] = {1e-3, 3e-3, 1e-2, 3e-2};
            for (int o = 0; o < 4; o++) {
                double an = a0 - offs[o];
                struct enc_iv Vn = sgn > 0 ? (struct enc_iv){an - hw, an + hw}
                                           : (struct enc_iv){-(an + hw), -(an - hw)};
                near_boxes++;
                if (enc_image_box(&p, Vn, PH, AL, &im) == ENC_OK) {
                    if (im.wall != wall || !samples_inside(&p, Vn, PH, alpha, &im, &g))
                        near_bad++;
                } else if (o == 3) {
                    far_refused++;
                }
            }
        }
    }
    CHECK_MSG(pairs >= 8, "only %d grazing boxes found", pairs);
    CHECK_MSG(straddle_ok == 0, "%d of %d boxes straddling a graze enclosed", straddle_ok, pairs);
    CHECK_MSG(near_bad == 0, "%d of %d near-graze enclosures miss a sampled image", near_bad,
              near_boxes);
    CHECK_MSG(far_refused == 0, "%d of %d boxes 3e-2 from a graze refused", far_refused, pairs);
}
