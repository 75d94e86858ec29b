/* section: where an exact free flight (flight.h) crosses a section
 * s = s_sec of the gap, certified: every transversal crossing is found and
 * none is spurious.  Pure (no I/O, no globals), for the basin view's
 * overlay of a live trajectory and for anything else that needs the
 * crossings of a Poincare section placed inside the gap.
 *
 * THE PROBLEM.  g(t) = s(t) - s_sec on [0, T], with s(t) the flight's
 * position t after launch (s(0) = f->s0).  g is smooth, and for all t >= 0
 *     |g''(t)| = |s''(t)| <= M = |alpha| + beta |c|
 * (flight_bound_acc at t = 0: s'' = -alpha sin(theta0 + t) - beta c e^{-beta t}).
 *
 * METHOD: subdivision with a Taylor remainder.  An interval [m - h, m + h]
 * is examined at its centre m, with g(m) and g'(m) = v(m).  By Taylor's
 * theorem with remainder, for t in the interval
 *     |g(t) - g(m) - g'(m)(t - m)| <= M h^2 / 2,
 *     |g'(t) - g'(m)| <= M h.
 *   (a) If |g(m)| > |g'(m)| h + M h^2 / 2 then |g(t)| > 0 on the whole
 *       interval: it holds no root and is dropped.
 *   (b) Else if |g'(m)| > M h then g' has one sign on the interval, g is
 *       strictly monotone there and has a root exactly when the signs at the
 *       ends differ; the root is then unique and is refined by Newton's
 *       method kept inside the bracket (bisection whenever a Newton step
 *       would leave it or fails to halve the step), to a bracket of 4 ulp or
 *       a Newton step under 1 ulp.
 *   (c) Else the interval is halved and both halves examined.
 * NO-MISS ARGUMENT.  Every interval ends in (a), (b) or the tangency rule
 * below.  (a) drops only intervals proven free of roots.  (b) reports a
 * root exactly when one exists (monotone g and a sign change), once.  The
 * intervals partition [0, T] (halving keeps the union), so a transversal
 * crossing (g = 0, g' != 0) lies in some interval that ends in (b): as
 * h -> 0 near it, |g'(m)| -> |g'(root)| > 0 = lim M h, so (b) is reached
 * after finitely many halvings.  Hence every transversal crossing is found
 * and no reported time is spurious, up to the rounding of g (a few ulp of
 * the flight's terms, ~1e-15 relative: flight.h).
 * TANGENCIES.  Near a double root (g and g' both ~0) (b) is never reached;
 * when an interval gets shorter than SECTION_TINY (or after SECTION_MAX_DEPTH
 * halvings) it reports one crossing at its centre if g changes sign across
 * it, else none: a touch is not a crossing.
 * ENDS.  A launch exactly on the section (g(0) = 0, e.g. an initial
 * condition placed on it) is not a crossing: the sign at t = 0 is that of g
 * just after 0 (the sign of v(0), or of s''(0) when v(0) = 0).  With
 * -1 < s_sec < 0 the impact at T (on a wall) is never on the section.
 * ACCURACY.  Reported times have |g(t)| within a few ulp of the flight's
 * terms (the test asserts |g| < 1e-12 at the paper's parameters).
 * COST.  ~10-20 flight evaluations per flight at the paper's parameters.
 */
#ifndef RATTLE_SECTION_H
#define RATTLE_SECTION_H

#include "flight.h"

#define SECTION_TINY 1e-12     /* shortest interval examined (tangencies) */
#define SECTION_MAX_DEPTH 64   /* deepest halving (2^-64 T < SECTION_TINY for T < 1e7) */

/* Times t in (0, T) at which the flight f has s(t) = s_sec, ascending, into
 * t_out (at most cap; cap < 0 counts as 0).  Returns how many were found,
 * which may exceed cap: only the first cap are stored.  Returns 0 for T not
 * finite or T <= 0, s_sec not finite, or a flight whose bound M is not
 * finite. */
int section_crossings(const struct flight *f, double T, double s_sec, double *t_out, int cap);

#endif
