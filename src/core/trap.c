/* trap.c: certified trapping neighbourhoods of stable cycles; the argument
 * and what it assumes are in include/trap.h. */
#include "trap.h"

#include <math.h>
#include <string.h>

#include "enclose.h"
#include "interval.h"
#include "map.h"

/* e^x, increasing (libm's exp within 4 ulp, covered by the widening) */
static iv ivexp(iv x) { return iv_make(exp(x.lo), exp(x.hi)); }
static double mag(iv a) { return fmax(fabs(a.lo), fabs(a.hi)); }
/* A failed condition of the certificate (why: for a reader of the code). */
#define FAIL(why) return -1
static iv widen(iv a, double e) { return iv_make(a.lo - e, a.hi + e); }

typedef struct {
    iv m[2][2];
} imat;

static imat imat_point(const double a[2][2])
{
    imat r;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            r.m[i][j] = iv_point(a[i][j]);
    return r;
}

static imat imat_id(void)
{
    const double I[2][2] = {{1, 0}, {0, 1}};
    return imat_point(I);
}

static imat imat_mul(const imat *a, const imat *b)
{
    imat r;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            r.m[i][j] = iv_add(iv_mul(a->m[i][0], b->m[0][j]), iv_mul(a->m[i][1], b->m[1][j]));
    return r;
}

/* An upper bound of the 2-norm of every matrix in a: |mid|_2 + |rad|_2,
 * the midpoint's largest singular value sqrt((F + sqrt(F^2 - 4 det^2))/2)
 * (F the sum of its squared entries; each operation rounded up, det^2
 * rounded down) plus sqrt(|rad|_1 |rad|_inf) for the radii. */
static double imat_norm2(const imat *a)
{
    double c[2][2], d[2][2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            c[i][j] = 0.5 * (a->m[i][j].lo + a->m[i][j].hi);
            d[i][j] = iv_up(fmax(c[i][j] - a->m[i][j].lo, a->m[i][j].hi - c[i][j]));
        }
    double F = iv_up(iv_up(iv_up(c[0][0] * c[0][0]) + iv_up(c[0][1] * c[0][1])) +
                  iv_up(iv_up(c[1][0] * c[1][0]) + iv_up(c[1][1] * c[1][1])));
    double det = fabs(c[0][0] * c[1][1] - c[0][1] * c[1][0]);
    det = iv_down(det - (iv_up(fabs(c[0][0] * c[1][1])) + iv_up(fabs(c[0][1] * c[1][0]))) * IV_REL);
    double det2 = det > 0 ? iv_down(4.0 * iv_down(det * det)) : 0.0;
    double inner = iv_up(iv_up(F * F) - det2);
    double smax = iv_up(sqrt(iv_up(0.5 * iv_up(F + iv_up(sqrt(inner > 0 ? inner : 0.0))))));
    double n1 = iv_up(fmax(d[0][0] + d[1][0], d[0][1] + d[1][1]));
    double ninf = iv_up(fmax(d[0][0] + d[0][1], d[1][0] + d[1][1]));
    return iv_up(smax + iv_up(sqrt(iv_up(n1 * ninf))));
}

/* The step Jacobian (map_jacobian's formula) over every pre-impact state
 * with v in V, phase in PH whose image has v in V1, phase in PH1
 * (unreduced, so Delta lies in PH1 - PH).  V1 must not contain 0. */
static imat step_jacobian(const struct model_params *p, iv V, iv PH, iv V1, iv PH1)
{
    const iv al = iv_point(p->alpha), be = iv_point(p->beta), r = iv_point(p->r), ga = iv_point(p->gamma);
    iv gob = iv_div(ga, be);
    iv D = iv_sub(PH1, PH);
    iv E = ivexp(iv_neg(iv_mul(be, D)));
    iv phi1 = iv_div(iv_sub(iv_point(1.0), E), be);
    iv s0, c0, s1 = enc_sin(PH1);
    enc_sincos(PH, &s0, &c0);
    iv w = iv_add(iv_add(iv_mul(r, V), iv_mul(al, c0)), gob);
    /* a0 = -alpha sin tau + alpha beta cos tau + gamma: the free
     * acceleration at launch.  map_jacobian's G_tau = -alpha c0 - gamma/beta
     * + E w + alpha phi1 s0 and H_t = -beta E w + alpha E s0 are, with
     * E - 1 = -beta phi1, E r v - phi1 a0 and -E (a0 + beta r v): the same
     * numbers without the cancelling alpha c0 terms (tighter intervals). */
    iv a0 = iv_add(iv_sub(iv_mul(al, iv_mul(be, c0)), iv_mul(al, s0)), ga);
    iv rv = iv_mul(r, V);
    iv G_tau = iv_sub(iv_mul(E, rv), iv_mul(phi1, a0));
    iv dT_dv = iv_div(iv_mul(r, phi1), V1);
    iv dT_dt = iv_div(iv_neg(G_tau), V1);
    iv H_T = iv_add(iv_neg(iv_mul(al, s1)), iv_mul(be, iv_mul(E, w)));
    iv H_v = iv_neg(iv_mul(E, r));
    iv H_t = iv_neg(iv_mul(E, iv_add(a0, iv_mul(be, rv))));
    imat J;
    J.m[0][0] = iv_add(iv_mul(H_T, dT_dv), H_v);
    J.m[0][1] = iv_add(iv_mul(H_T, dT_dt), H_t);
    J.m[1][0] = dT_dv;
    J.m[1][1] = dT_dt;
    return J;
}

/* Is some a.phase + 2 pi k within tol of [lo, hi]? */
static int phase_near(double ph, iv PH, double tol)
{
    double k = ceil((PH.lo - tol - ph) / MODEL_TWO_PI);
    return ph + k * MODEL_TWO_PI <= PH.hi + tol;
}

/* The real normal form of a 2x2 matrix m: T with T^{-1} m T a
 * rotation-scaling (complex pair) or diagonal (real pair), columns scaled
 * to a largest norm of 1.  Returns -1 if T is (nearly) singular. */
static int normal_form(const double m[2][2], double T[2][2])
{
    double tr = m[0][0] + m[1][1], det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    double disc = 0.25 * tr * tr - det, a = 0.5 * tr;
    if (disc < 0) {
        double b = sqrt(-disc);
        /* eigenvector u + i v of a + i b: m [u v] = [u v] [[a, b], [-b, a]] */
        if (fabs(m[0][1]) >= fabs(m[1][0])) {
            T[0][0] = m[0][1], T[1][0] = a - m[0][0];
            T[0][1] = 0, T[1][1] = b;
        } else {
            T[0][0] = a - m[1][1], T[1][0] = m[1][0];
            T[0][1] = b, T[1][1] = 0;
        }
    } else {
        double sq = sqrt(disc);
        for (int k = 0; k < 2; k++) {
            double mu = k == 0 ? a + sq : a - sq;
            double x0 = m[0][1], x1 = mu - m[0][0], y0 = mu - m[1][1], y1 = m[1][0];
            if (x0 * x0 + x1 * x1 >= y0 * y0 + y1 * y1)
                T[0][k] = x0, T[1][k] = x1;
            else
                T[0][k] = y0, T[1][k] = y1;
            if (T[0][k] == 0 && T[1][k] == 0) /* m = mu I in this direction */
                T[0][k] = k == 0, T[1][k] = k == 1;
        }
    }
    double n0 = hypot(T[0][0], T[1][0]), n1 = hypot(T[0][1], T[1][1]);
    double s = fmax(n0, n1);
    if (!(s > 0) || !isfinite(s))
        return -1;
    if (disc >= 0) { /* eigenvectors: each to unit length */
        for (int i = 0; i < 2; i++) {
            T[i][0] /= n0;
            T[i][1] /= n1;
        }
    } else {
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 2; k++)
                T[i][k] /= s;
    }
    double dt = T[0][0] * T[1][1] - T[0][1] * T[1][0];
    return fabs(dt) > 1e-3 ? 0 : -1;
}

/* S = tinv^{-1}, enclosed, and Ti = tinv as intervals.  Returns -1 when
 * the enclosed determinant contains 0. */
static int inverse_enclosed(const double tinv[2][2], imat *Ti, imat *S)
{
    *Ti = imat_point(tinv);
    iv det = iv_sub(iv_mul(Ti->m[0][0], Ti->m[1][1]), iv_mul(Ti->m[0][1], Ti->m[1][0]));
    if (!(det.lo > 0 || det.hi < 0))
        FAIL("det");
    S->m[0][0] = iv_div(Ti->m[1][1], det);
    S->m[0][1] = iv_div(iv_neg(Ti->m[0][1]), det);
    S->m[1][0] = iv_div(iv_neg(Ti->m[1][0]), det);
    S->m[1][1] = iv_div(Ti->m[0][0], det);
    return 0;
}

/* Does some other attractor's point lie near the pre-impact box V x PH
 * (same wall, within 2 match_tol)? */
static int meets_avoided(const struct map_state *avoid, int navoid, iv V, iv PH,
                         double match_tol)
{
    for (int k = 0; k < navoid; k++) {
        const struct map_state *y = &avoid[k];
        if ((y->s > -0.5) == (V.hi > 0) && y->v >= V.lo - 2 * match_tol &&
            y->v <= V.hi + 2 * match_tol && phase_near(y->phase, PH, 2 * match_tol))
            return 1;
    }
    return 0;
}

/* The boxes B_i along the cycle from B_0 and what the sub-boxes reuse. */
struct chain {
    imat Jb[TRAP_MAX_Q];                        /* J_i enclosed over B_i */
    imat Lall[TRAP_MAX_Q + 1];                  /* J_{i-1} .. J_0 over the boxes */
    iv Bv[TRAP_MAX_Q + 1], Bph[TRAP_MAX_Q + 1]; /* B_i */
    double eacc[TRAP_MAX_Q + 1]; /* |exact image of x_0 - cycle point|_2 after i steps */
};

/* Cuts the image box V1 x PH1 of step i down to the mean-value enclosure
 * x_{i+1} + Ln D_0 (D_0 = D0v x D0p), widened by the distance e_acc of the
 * exact images to the computed points.  Returns -1 if the cut is empty. */
static int mean_value_cut(const struct cycle *c, int i, const imat *Ln, double e_acc, iv D0v,
                          iv D0p, iv *V1, iv *PH1)
{
    const struct map_state *xn = &c->pts[(i + 1) % c->q];
    double mid = 0.5 * (PH1->lo + PH1->hi);
    double kk = nearbyint((mid - xn->phase) / MODEL_TWO_PI);
    iv xph = widen(iv_add(iv_point(xn->phase), iv_mul(iv_point(kk), iv_point(MODEL_TWO_PI))), 1e-15 * (1 + fabs(kk)));
    double ew = 2.0 * e_acc + TRAP_STEP_ERR;
    iv cv = widen(iv_add(iv_point(xn->v), iv_add(iv_mul(Ln->m[0][0], D0v), iv_mul(Ln->m[0][1], D0p))), ew);
    iv cp = widen(iv_add(xph, iv_add(iv_mul(Ln->m[1][0], D0v), iv_mul(Ln->m[1][1], D0p))), ew);
    V1->lo = fmax(V1->lo, cv.lo);
    V1->hi = fmin(V1->hi, cv.hi);
    PH1->lo = fmax(PH1->lo, cp.lo);
    PH1->hi = fmin(PH1->hi, cp.hi);
    if (!(V1->lo <= V1->hi && PH1->lo <= PH1->hi))
        FAIL("empty"); /* cannot happen for true enclosures */
    return 0;
}

/* Maps the box B_0 = x +- (hv, hp) once around the cycle, filling ch.
 * Returns -1 if a box comes near an avoided point, cannot be enclosed or
 * reaches the slow impacts. */
static int chain_boxes(const struct model_params *p, const struct cycle *c,
                       const struct map_state *x, double hv, double hp, double match_tol,
                       const struct map_state *avoid, int navoid, struct chain *ch)
{
    const int q = c->q;
    iv V = iv_make(x->v - hv, x->v + hv), PH = iv_make(x->phase - hp, x->phase + hp);
    iv AL = iv_point(p->alpha);
    imat L = imat_id(); /* J_{i-1} .. J_0 over the boxes so far */
    ch->Lall[0] = L;
    ch->Bv[0] = V;
    ch->Bph[0] = PH;
    ch->eacc[0] = 0;
    iv D0v = iv_make(-hv, hv), D0p = iv_make(-hp, hp);
    double e_acc = 0; /* |exact image of x_0 - cycle point|_2 so far */
    for (int i = 0; i < q; i++) {
        /* no other attractor's point near the pre-impact states on the way */
        if (meets_avoided(avoid, navoid, V, PH, match_tol))
            FAIL("avoid");
        struct enc_image im;
        if (enc_image_box(p, V, PH, AL, &im) != ENC_OK)
            FAIL("enc");
        iv V1 = widen(im.v, TRAP_STEP_ERR), PH1 = widen(im.phase, TRAP_STEP_ERR);
        if (!(V1.lo >= TRAP_VMIN || V1.hi <= -TRAP_VMIN))
            FAIL("slow");
        ch->Jb[i] = step_jacobian(p, V, PH, V1, PH1);
        /* the mean-value enclosure cuts the box down (one box wrapping
         * instead of one per impact) */
        imat Ln = imat_mul(&ch->Jb[i], &L);
        e_acc = iv_up(iv_up(imat_norm2(&ch->Jb[i]) * e_acc) + M_SQRT2 * TRAP_STEP_ERR);
        if (mean_value_cut(c, i, &Ln, e_acc, D0v, D0p, &V1, &PH1) != 0)
            return -1;
        ch->Jb[i] = step_jacobian(p, V, PH, V1, PH1);
        L = imat_mul(&ch->Jb[i], &L);
        V = V1;
        PH = PH1;
        ch->Lall[i + 1] = L;
        ch->Bv[i + 1] = V;
        ch->Bph[i + 1] = PH;
        ch->eacc[i + 1] = e_acc;
    }
    return 0;
}

/* A bound on every partial product J_{i-1} .. J_l of the q step Jacobians
 * (at least 1). */
static double partial_products_bound(const imat *Jb, int q)
{
    double G = 1.0;
    for (int l = 0; l < q; l++) {
        imat Q = imat_id();
        for (int i = l; i < q; i++) {
            Q = imat_mul(&Jb[i], &Q);
            G = fmax(G, imat_norm2(&Q));
        }
    }
    return G;
}

/* sum_i |J_{q-1} .. J_{i+1}|: the weights of the step errors (tails). */
static double tails_bound(const imat *Jb, int q)
{
    double tails = 0;
    imat Q = imat_id();
    for (int i = q - 1; i >= 0; i--) {
        tails = iv_up(tails + imat_norm2(&Q));
        Q = imat_mul(&Q, &Jb[i]);
    }
    return tails;
}

/* A sub-box of B_0: centre offset (cv, cp) from x_0, half-widths (hb, hpb). */
struct subbox {
    double cv, cp, hb, hpb;
};

/* Does y = T^{-1} dx over the sub-box (dx = centre + dbv x dbp) miss the
 * disc of radius r? */
static int subbox_misses_disc(const imat *Ti, const struct subbox *sb, iv dbv, iv dbp, double r)
{
    iv dxv = iv_add(iv_point(sb->cv), dbv), dxp = iv_add(iv_point(sb->cp), dbp);
    iv y0 = iv_add(iv_mul(Ti->m[0][0], dxv), iv_mul(Ti->m[0][1], dxp));
    iv y1 = iv_add(iv_mul(Ti->m[1][0], dxv), iv_mul(Ti->m[1][1], dxp));
    double m0 = y0.lo > 0 ? y0.lo : y0.hi < 0 ? -y0.hi : 0;
    double m1 = y1.lo > 0 ? y1.lo : y1.hi < 0 ? -y1.hi : 0;
    return iv_down(iv_down(m0 * m0) + iv_down(m1 * m1)) > iv_up(r * r);
}

/* The derivative of the return map enclosed over the sub-box: the sub-box's
 * centre mapped point by point, its boxes cut by the mean-value enclosure
 * around each mapped centre and by the chain's boxes.  Returns -1 if a
 * centre cannot be mapped or a cut is empty. */
static int subbox_derivative(const struct model_params *p, const struct map_state *x, int q,
                             const struct chain *ch, const struct subbox *sb, iv dbv, iv dbp,
                             imat *Pb)
{
    struct map_state z = *x;
    z.v = x->v + sb->cv;
    z.phase = model_reduce_phase(x->phase + sb->cp, 0);
    iv bv = widen(iv_add(iv_point(x->v), iv_point(sb->cv)), sb->hb);
    iv bp = widen(iv_add(iv_point(x->phase), iv_point(sb->cp)), sb->hpb);
    *Pb = imat_id();
    for (int i = 0; i < q; i++) {
        struct map_state zn;
        struct map_step_info info;
        if (map_step(p, p->alpha, &z, &zn, &info) != MAP_OK)
            FAIL("centre");
        double kk =
            nearbyint((0.5 * (ch->Bph[i + 1].lo + ch->Bph[i + 1].hi) - zn.phase) / MODEL_TWO_PI);
        iv zph = widen(iv_add(iv_point(zn.phase), iv_mul(iv_point(kk), iv_point(MODEL_TWO_PI))), 1e-15 * (1 + fabs(kk)));
        double ew = 2.0 * ch->eacc[i + 1] + TRAP_STEP_ERR;
        const imat *Li = &ch->Lall[i + 1];
        iv nv = widen(iv_add(iv_point(zn.v), iv_add(iv_mul(Li->m[0][0], dbv), iv_mul(Li->m[0][1], dbp))), ew);
        iv np = widen(iv_add(zph, iv_add(iv_mul(Li->m[1][0], dbv), iv_mul(Li->m[1][1], dbp))), ew);
        nv.lo = fmax(nv.lo, ch->Bv[i + 1].lo);
        nv.hi = fmin(nv.hi, ch->Bv[i + 1].hi);
        np.lo = fmax(np.lo, ch->Bph[i + 1].lo);
        np.hi = fmin(np.hi, ch->Bph[i + 1].hi);
        if (!(nv.lo <= nv.hi && np.lo <= np.hi))
            FAIL("empty sub"); /* cannot happen for true enclosures */
        imat Jsub = step_jacobian(p, bv, bp, nv, np);
        *Pb = imat_mul(&Jsub, Pb);
        bv = nv;
        bp = np;
        z = zn;
    }
    return 0;
}

/* The derivative of the return map, enclosed on sub-boxes b of B_0
 * (the excess of an interval enclosure grows with the width of its
 * box), split in four while their bound exceeds TRAP_KAPPA_SPLIT, down
 * to TRAP_SUB_MIN (where up to TRAP_KAPPA_MAX is accepted).  kappa is
 * the largest bound over the sub-boxes: along a segment in B_0 the
 * mean of DP is a convex combination of matrices of the sub-boxes'
 * enclosures, and the norm is convex.
 * Sub-boxes whose image under T^{-1} misses the disc of radius r are
 * left out (no segment from x_j to R_j passes through them).
 * Returns 0 and *kappa, or -1. */
static int kappa_over_subboxes(const struct model_params *p, const struct map_state *x, int q,
                               const struct chain *ch, const imat *Ti, const imat *S,
                               double hv, double hp, double r, double *kappa_out)
{
    struct subbox stack[4 * 64];
    int ns = 0;
    stack[ns++] = (struct subbox){0, 0, hv, hp};
    double kappa = 0;
    int boxes = 0;
    while (ns > 0) {
        struct subbox sb = stack[--ns];
        if (++boxes > TRAP_SUB_BOXES)
            FAIL("boxes");
        iv dbv = iv_make(-sb.hb, sb.hb), dbp = iv_make(-sb.hpb, sb.hpb);
        if (subbox_misses_disc(Ti, &sb, dbv, dbp, r))
            continue;
        imat Pb;
        if (subbox_derivative(p, x, q, ch, &sb, dbv, dbp, &Pb) != 0)
            return -1;
        imat TPb = imat_mul(Ti, &Pb);
        imat Kb = imat_mul(&TPb, S);
        double kb = imat_norm2(&Kb);
        int smallest = sb.hb < TRAP_SUB_MIN * 2 && sb.hpb < TRAP_SUB_MIN * 2;
        if (kb <= TRAP_KAPPA_SPLIT || (smallest && kb <= TRAP_KAPPA_MAX)) {
            kappa = fmax(kappa, kb);
            continue;
        }
        if (smallest)
            FAIL("kappa sub");
        if (ns + 4 > (int)(sizeof stack / sizeof stack[0]))
            FAIL("stack");
        double h2 = 0.5 * sb.hb, p2 = 0.5 * sb.hpb;
        for (int u = -1; u <= 1; u += 2)
            for (int w = -1; w <= 1; w += 2)
                stack[ns++] = (struct subbox){sb.cv + u * h2, sb.cp + w * p2, h2, p2};
    }
    *kappa_out = kappa;
    return 0;
}

/* Certifies the neighbourhood of radius r at cycle point j (trap.h).
 * Returns 0 and fills the box half-widths, kappa and the
 * confirmation bound, or -1. */
static int certify(const struct model_params *p, const struct cycle *c, int j,
                   const double tinv[2][2], double r, double match_tol,
                   const struct map_state *avoid, int navoid, double *hv, double *hp,
                   double *kappa_out, int *confirm)
{
    const int q = c->q;
    imat Ti, S;
    if (inverse_enclosed(tinv, &Ti, &S) != 0)
        return -1;
    /* the box B_0 around the ellipse: |dx_i| <= r |row i of S|_2 */
    double a0 = mag(S.m[0][0]), a1 = mag(S.m[0][1]), b0 = mag(S.m[1][0]), b1 = mag(S.m[1][1]);
    *hv = iv_up(r * iv_up(sqrt(iv_up(a0 * a0 + a1 * a1))));
    *hp = iv_up(r * iv_up(sqrt(iv_up(b0 * b0 + b1 * b1))));
    const struct map_state *x = &c->pts[j];
    struct chain ch;
    if (chain_boxes(p, c, x, *hv, *hp, match_tol, avoid, navoid, &ch) != 0)
        return -1;
    /* bounds over the whole box: partial products and tails (errors) */
    double G = partial_products_bound(ch.Jb, q);
    double tails = tails_bound(ch.Jb, q);
    double kappa;
    if (kappa_over_subboxes(p, x, q, &ch, &Ti, &S, *hv, *hp, r, &kappa) != 0)
        return -1;
    double e = iv_up(2.0 * M_SQRT2 * TRAP_STEP_ERR + M_SQRT2 * iv_up(G * c->residual));
    double nT = imat_norm2(&Ti), nS = imat_norm2(&S);
    double eta = iv_up(nT * iv_up(tails * e));
    if (!(kappa <= TRAP_KAPPA_MAX) || !(iv_up(kappa * r) + eta <= r))
        FAIL("kappa");
    /* confirmation: after k periods y <= kappa^k r + eta / (1 - kappa);
     * every impact is then within G |S| y + q G e of its cycle point */
    double floor_y = eta / (1.0 - kappa);
    double want = (0.5 * match_tol - q * G * e) / (G * nS) - floor_y;
    if (!(want > 0))
        FAIL("want");
    double k = want >= r ? 0 : ceil(log(want / r) / log(kappa));
    if (!(k >= 0 && k < 1e4))
        return -1;
    *kappa_out = kappa;
    *confirm = q * ((int)k + 1) + 1;
    return 0;
}

int trap_build(const struct model_params *p, const struct cycle *c, double match_tol,
               const struct map_state *avoid, int navoid, struct trap *t)
{
    memset(t, 0, sizeof *t);
    const int q = c->q;
    if (q < 1 || q > TRAP_MAX_Q || c->sticking || !c->stable || !(match_tol > 0) ||
        model_params_check(p, 0) != 0)
        return 0;
    double J[TRAP_MAX_Q][2][2];
    for (int i = 0; i < q; i++) {
        struct map_state nx;
        struct map_step_info info;
        if (map_step(p, p->alpha, &c->pts[i], &nx, &info) != MAP_OK ||
            map_jacobian(p, p->alpha, &c->pts[i], &nx, &info, J[i]) != 0)
            return 0;
    }
    t->q = q;
    int n = 0;
    for (int j = 0; j < q; j++) {
        /* Floquet matrix at x_j: J_{j+q-1} ... J_j */
        double M[2][2] = {{1, 0}, {0, 1}};
        for (int i = 0; i < q; i++) {
            const double(*A)[2] = J[(j + i) % q];
            double R[2][2];
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    R[a][b] = A[a][0] * M[0][b] + A[a][1] * M[1][b];
            memcpy(M, R, sizeof M);
        }
        double T[2][2];
        if (normal_form(M, T) != 0)
            continue;
        double dt = T[0][0] * T[1][1] - T[0][1] * T[1][0];
        double ti[2][2] = {{T[1][1] / dt, -T[0][1] / dt}, {-T[1][0] / dt, T[0][0] / dt}};
        /* the chain starts at x_j: rotate the cycle so that pts[j] is its start */
        struct cycle cj = *c;
        for (int i = 0; i < q; i++)
            cj.pts[i] = c->pts[(j + i) % q];
        double r = TRAP_R_FIRST;
        for (int tries = 0; tries < TRAP_TRIES; tries++, r *= 0.5) {
            double hv, hp, kappa;
            int confirm;
            if (certify(p, &cj, 0, ti, r, match_tol, avoid, navoid, &hv, &hp, &kappa,
                        &confirm) == 0) {
                memcpy(t->tinv[j], ti, sizeof ti);
                t->r[j] = r;
                t->half_v[j] = hv;
                t->half_ph[j] = hp;
                t->kappa[j] = kappa;
                t->confirm[j] = confirm;
                n++;
                break;
            }
        }
    }
    return n;
}

int trap_find(const struct trap *t, const struct cycle *c, const struct map_state *x)
{
    int upper = x->s > -0.5;
    for (int j = 0; j < t->q; j++) {
        const struct map_state *y = &c->pts[j];
        if (!(t->r[j] > 0) || (y->s > -0.5) != upper)
            continue;
        double dv = x->v - y->v;
        if (!(fabs(dv) <= t->half_v[j]))
            continue;
        double dp = x->phase - y->phase;
        if (dp > 0.5 * MODEL_TWO_PI)
            dp -= MODEL_TWO_PI;
        else if (dp < -0.5 * MODEL_TWO_PI)
            dp += MODEL_TWO_PI;
        if (!(fabs(dp) <= t->half_ph[j]))
            continue;
        double y0 = t->tinv[j][0][0] * dv + t->tinv[j][0][1] * dp;
        double y1 = t->tinv[j][1][0] * dv + t->tinv[j][1][1] * dp;
        double rr = TRAP_TEST_FRAC * t->r[j];
        if (y0 * y0 + y1 * y1 <= rr * rr)
            return j;
    }
    return -1;
}
