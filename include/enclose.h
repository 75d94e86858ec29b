/* enclose: outer enclosures of the image of a box of pre-impact states
 * under the impact map, for every alpha in an interval (the noise), with
 * the argument that makes them rigorous.  Pure core: no I/O, no globals.
 *
 * THE MAP ENCLOSED.  A pre-impact state (v, phase) on wall w = wall_of(v)
 * is launched from s = w with velocity v0 = -r v at theta0 = phase and
 * flies freely (flight.h) with amplitude alpha to its FIRST wall crossing
 * t* > 0; the image is (v(t*), theta0 + t*).  This is MODEL.md's map for
 * flights that neither chatter nor stick: the enclosure refuses (returns
 * an error) whenever |v| or |v'| could be below ENC_VMIN, so every state it
 * covers is far from the chatter / sticking regime of map.h.
 *
 * THE ARGUMENT.  Let P = V0 x TH x AL be the parameter box (launch
 * velocity, launch phase, alpha), p_c its centre, dP_i = P_i - p_c,i.
 * (1) Start.  For t in [0, h0] and every p in P, s(t) - w = v0 t + R with
 *     |R| <= M t^2 / 2, M = |alpha| + beta |c| >= |s''| (flight.h), so with
 *     h0 = ENC_START_FRAC r |v|min / M and h0 (|v0|max + M) <= 1/2 the tooth
 *     is strictly inside the gap on (0, h0].
 * (2) March.  For a slab T = [t1, t2], h = t2 - t1, the mean-value
 *     theorem, from the centre at either end, gives
 *         s(T, P) in s(t1, p_c) + s_t(T x P) [0, h] + sum_i s_i(T x P) dP_i
 *         s(T, P) in s(t2, p_c) - s_t(T x P) [0, h] + sum_i s_i(T x P) dP_i,
 *     with s_t = v and the partial derivatives s_i enclosed by interval
 *     arithmetic over T x P; s(T, P) lies in their intersection (while v
 *     keeps its sign it is nearly the hull of s(t1, P) and s(t2, P), so a
 *     slab may end close to the wall the flight approaches).  A slab whose
 *     enclosure lies strictly inside (-1, 0) holds no crossing for any p.
 *     The march goes from h0 to ta = t_c - d, t_c the centre's crossing,
 *     d a spread estimate; a slab that cannot be cleared down to ENC_H_MIN
 *     is a refusal (ENC_GRAZE: a part of the box may touch a wall early,
 *     e.g. a grazing flight).
 * (3) Crossing zone Tz = [ta, tb], tb = t_c + d, crossing wall w' (the
 *     centre's), sg = +1 for w' = 0 and -1 for w' = -1.  Checked: sg v > 
 *     ENC_VMIN on Tz x P (mean-value enclosure of v with s'' = v_t); s(tb,
 *     P) strictly past w'; the far wall clear on Tz x P.  Then for every p,
 *     s(., p) - w' is strictly monotone on Tz, of sign -sg at ta and sg at
 *     tb: the first crossing t*(p) is unique in Tz and transversal, so by
 *     the implicit function theorem t* is C^1 on P with t*_i = -s_i / v.
 *     Otherwise d doubles (up to ENC_ZONE_TRIES times), then ENC_GRAZE.
 * (4) Centre.  t*(p_c) lies in [t_c - eps, t_c + eps] when the enclosures
 *     of s(t_c -+ eps, p_c) - w' have signs -sg and sg (checked).
 * (5) Image.  Mean value theorem on p -> t*(p), v(t*(p), p), theta0 + t*(p):
 *         t*  in (t_c +- eps) + sum_i (-s_i / v)(Tz x P) dP_i   (and in Tz)
 *         v'  in v(t_c +- eps, p_c) + sum_i (v_i + v_t t*_i)(Tz x P) dP_i
 *         ph' in theta_c + (t_c +- eps) + sum_i (delta_i + t*_i)(Tz x P) dP_i
 *     (delta_i = 1 for the phase, 0 otherwise), widened by ENC_MARGIN.
 *     sg v' > ENC_VMIN is required.
 * (6) Affine form.  The same mean-value step, row by row (v', ph') with
 *     the SAME dP for both rows: with J_ri the enclosures of (5) over Tz x
 *     P, m_ri their midpoints and rad_ri = max(m_ri - J_ri.lo, J_ri.hi -
 *     m_ri), f_r(p) = f_r(p_c) + sum_i J_ri(xi_r) dP_i with J_ri(xi_r) =
 *     m_ri + delta, |delta| <= rad_ri, so with x_i = dP_i / r_i in [-1, 1]
 *     (r_i the radius of P_i)
 *         f_r(p) in centre_r + sum_i gen_ri x_i + [-rem_r, rem_r],
 *         gen_ri = m_ri r_i,  rem_r >= w_r + sum_i rad_ri r_i + 2^-48 |gen_ri|
 *     (w_r the half-width of the centre's enclosure, 2^-48 |gen| the
 *     rounding of the product), plus ENC_MARGIN.  The image is thus inside a
 *     parallelogram-like zonotope (3 generators in the plane) widened by a
 *     box: much tighter than the box of (5) when the image is a thin
 *     sheared sliver, as it is for a small cell swept by the noise.  Both
 *     hold; a cell of a cover may be tested against either or both.
 *
 * ROUNDING (what is assumed).  Interval bounds are computed in IEEE-754
 * double with round-to-nearest, and every operation's result is widened
 * outward by 2^-50 relative plus 2^-1000 absolute (at least 4 ulp): this
 * covers the 1/2 ulp of +, -, *, / and the errors of libm's exp and expm1,
 * which are assumed below 4 ulp (glibc documents at most 1 ulp for these
 * on x86-64).  e^{-beta t} - 1 at a time t is one expm1 widened twice (8
 * ulp: its error and the rounding of beta t, at most 1 ulp more); over a
 * slab it is the hull of its values at the ends (it is monotone).  Sin
 * and cos are flight_sincos (flight.h), assumed below 1 ulp (measured
 * below 0.78 ulp against long double) for |x| <= 1e5, beyond which the
 * enclosure is [-1, 1]: at the ends of an interval, each widened by 4
 * ulp, or for an interval narrower than 1e-9 at its midpoint, widened by
 * the half-width (|sin'|, |cos'| <= 1) and 4 ulp.  Interval sin and cos
 * include an extremum whenever its abscissa lies within 1e-9 of the
 * interval (an overestimate, never an underestimate).
 * The wall comparisons keep ENC_MARGIN (1e-12) clear; the image box is
 * widened by ENC_MARGIN in v and phase (covers the rounding of the box's
 * corners and of a later reduction of the phase mod 2 pi).  Nothing else
 * is assumed: the centre's crossing found by the impact finder is only a
 * guess that (4) verifies.
 */
#ifndef RATTLE_ENCLOSE_H
#define RATTLE_ENCLOSE_H

#include "model.h"

#define ENC_VMIN 1e-3          /* speeds below this (launch or arrival): refused */
#define ENC_MARGIN 1e-12       /* wall clearance and image widening */
#define ENC_H_MIN 1e-6         /* shortest marching slab before a refusal */
#define ENC_H_START 0.5        /* first marching slab */
#define ENC_H_MAX 1.0          /* longest marching slab */
#define ENC_START_FRAC 0.5     /* h0 = this * r |v|min / M (the Taylor start) */
#define ENC_ZONE_TRIES 6       /* doublings of the crossing zone's half-width */
#define ENC_T_MAX 100.0        /* longest flight enclosed (else ENC_LONG) */

/* A closed interval [lo, hi]. */
struct enc_iv {
    double lo, hi;
};

enum enc_status {
    ENC_OK = 0,
    ENC_SLOW = 1,      /* |v| or |v'| may be below ENC_VMIN (chatter / sticking regime) */
    ENC_GRAZE = 2,     /* the crossing could not be proven transversal and first */
    ENC_LONG = 3,      /* the centre's flight is longer than ENC_T_MAX or the finder failed */
    ENC_BAD = 4        /* bad input: a box with v of both signs, empty or non-finite */
};

/* The image box of a box of pre-impact states. */
struct enc_image {
    int wall;                  /* 0 or -1: the wall of every image state */
    struct enc_iv v;           /* arrival velocity (one sign) */
    struct enc_iv phase;       /* arrival phase, NOT reduced mod 2 pi */
    int slabs;                 /* marching slabs used (cost) */
    /* the affine form (6): every image (v', phase') is centre + gen x + e
     * for some x in [-1, 1]^3 and |e_r| <= rem[r] (row 0 v', row 1 phase',
     * phase NOT reduced; columns: launch velocity, launch phase, alpha) */
    double centre[2];
    double gen[2][3];
    double rem[2];
};

/* Encloses the images of every pre-impact state with v in V (one sign;
 * the wall follows from it) and phase in PH, for every alpha in AL
 * (alpha_eff, e.g. alpha (1 + [u_lo, u_hi])), at the beta, gamma, r of p
 * (p->alpha is not used).  Returns ENC_OK and fills *out, or a refusal. */
enum enc_status enc_image_box(const struct model_params *p, struct enc_iv V,
                              struct enc_iv PH, struct enc_iv AL, struct enc_image *out);

/* Interval sin and cos (outward widened as above), exported for the
 * tests: enc_sincos gives both (*s and *c), enc_sin and enc_cos one. */
void enc_sincos(struct enc_iv x, struct enc_iv *s, struct enc_iv *c);
struct enc_iv enc_sin(struct enc_iv x);
struct enc_iv enc_cos(struct enc_iv x);

#endif
