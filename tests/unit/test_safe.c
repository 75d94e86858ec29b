/* test_safe.c: the enclosures (enclose.h) and the safe-noise bracket
 * (safe.h), each checked against something that does not share their code:
 * images sampled densely with map_step (the impact finder of map.c), sin
 * and cos sampled on a fine mesh, and the bracket's own invariants. */
#include <math.h>
#include <stdlib.h>

#include "attr.h"
#include "enclose.h"
#include "map.h"
#include "rng.h"
#include "safe.h"
#include "fixtures.h"
#include "testlib.h"

/* Interval sin/cos contain sin/cos of every point of the interval (mesh of
 * 2001 points, the ends included) and are no wider than needed by 1e-9. */
TEST(safe_interval_trig_contains_dense_samples)
{
    struct rng g;
    rng_seed(&g, 3, 0);
    for (int k = 0; k < 2000; k++) {
        double a = 20 * rng_symmetric(&g), w = k % 2 ? 0.01 * rng_uniform(&g) : 3 * rng_uniform(&g);
        struct enc_iv x = {a, a + w};
        struct enc_iv s = enc_sin(x), c = enc_cos(x);
        double smin = 2, smax = -2, cmin = 2, cmax = -2;
        for (int i = 0; i <= 2000; i++) {
            double t = fmin(a + w * i / 2000.0, x.hi); /* never past the end */
            smin = fmin(smin, sin(t));
            smax = fmax(smax, sin(t));
            cmin = fmin(cmin, cos(t));
            cmax = fmax(cmax, cos(t));
        }
        CHECK(s.lo <= smin && s.hi >= smax && c.lo <= cmin && c.hi >= cmax);
        /* the mesh misses extremes by at most (w/2000)^2/2 */
        double slack = 1e-9 + 0.5 * (w / 2000) * (w / 2000);
        CHECK(s.lo >= smin - slack && s.hi <= smax + slack);
        CHECK(c.lo >= cmin - slack && c.hi <= cmax + slack);
    }
}

/* enc_image_box contains the images of 5000 random states and alphas of
 * each box (map_step: the certified finder, a different code path), for
 * boxes around the cycle points of A and B and random boxes in the gap;
 * and it is not grossly wider than the sampled hull (a factor 2 near the
 * cycles, 10 elsewhere).  The affine form holds too, at the very x the
 * mean-value argument uses: x_j = (p_j - c_j) / r_j, p = (-r v, phase,
 * alpha) and c, r the centre and radius of the box of p. */
TEST(safe_enclosure_contains_sampled_images)
{
    const struct attr_set *set = fixture_paper_set();
    struct model_params p = model_paper_params();
    struct rng g;
    rng_seed(&g, 5, 1);
    int boxes = 0, refused = 0;
    for (int b = 0; b < 60; b++) {
        struct map_state x;
        double hv = 2e-3, hp = 2e-3, sig = 0.004;
        if (b < 10) {
            x = set->a[b / 5].cyc.pts[b % 5];
        } else {
            x.v = (b % 2 ? 1 : -1) * (0.2 + 1.5 * rng_uniform(&g));
            x.phase = 6.28 * rng_uniform(&g);
            hv = 0.01;
            hp = 0.01;
            sig = 0.01;
        }
        struct enc_iv V = {x.v - hv / 2, x.v + hv / 2}, PH = {x.phase - hp / 2, x.phase + hp / 2};
        struct enc_iv AL = {p.alpha * (1 - sig), p.alpha * (1 + sig)};
        struct enc_image im;
        if (enc_image_box(&p, V, PH, AL, &im) != ENC_OK) {
            refused++;
            CHECK(b >= 10); /* the cycle boxes are far from grazing */
            continue;
        }
        boxes++;
        double vlo = 1e9, vhi = -1e9, plo = 1e9, phi = -1e9;
        int outside = 0, off_affine = 0;
        double pc[3] = {-p.r * 0.5 * (V.lo + V.hi), 0.5 * (PH.lo + PH.hi), 0.5 * (AL.lo + AL.hi)};
        double pr[3] = {p.r * 0.5 * (V.hi - V.lo), 0.5 * (PH.hi - PH.lo), 0.5 * (AL.hi - AL.lo)};
        for (int k = 0; k < 5000; k++) {
            struct map_state y = {.phase = PH.lo + (PH.hi - PH.lo) * rng_uniform(&g),
                                  .periods = 0, .s = x.v > 0 ? 0 : -1,
                                  .v = V.lo + (V.hi - V.lo) * rng_uniform(&g)};
            if (k < 8) { /* the corners, at the extreme alphas */
                y.v = k & 1 ? V.hi : V.lo;
                y.phase = k & 2 ? PH.hi : PH.lo;
            }
            double al = k < 8 ? (k & 4 ? AL.hi : AL.lo) : AL.lo + (AL.hi - AL.lo) * rng_uniform(&g);
            struct map_state z;
            struct map_step_info info;
            if (map_step(&p, al, &y, &z, &info) != MAP_OK) {
                outside++;
                continue;
            }
            double ph = y.phase + info.delta;
            int w = z.s > -0.5 ? 0 : -1;
            if (w != im.wall || z.v < im.v.lo || z.v > im.v.hi || ph < im.phase.lo ||
                ph > im.phase.hi)
                outside++;
            double pp[3] = {-p.r * y.v, y.phase, al}, img[2] = {z.v, ph};
            for (int row = 0; row < 2; row++) {
                double lin = im.centre[row];
                for (int j = 0; j < 3; j++)
                    lin += im.gen[row][j] * (pp[j] - pc[j]) / pr[j];
                if (fabs(img[row] - lin) > im.rem[row] + 1e-12)
                    off_affine++;
            }
            vlo = fmin(vlo, z.v);
            vhi = fmax(vhi, z.v);
            plo = fmin(plo, ph);
            phi = fmax(phi, ph);
        }
        CHECK_MSG(outside == 0, "box %d: %d sampled images outside the enclosure", b, outside);
        CHECK_MSG(off_affine == 0, "box %d: %d sampled images off the affine form", b,
                  off_affine);

        double f = b < 10 ? 2 : 10; /* small boxes near the cycles are near-linear */
        CHECK_MSG(im.v.hi - im.v.lo <= f * (vhi - vlo) + 1e-9, "box %d: v width %g, sampled %g",
                  b, im.v.hi - im.v.lo, vhi - vlo);
        CHECK_MSG(im.phase.hi - im.phase.lo <= f * (phi - plo) + 1e-9,
                  "box %d: phase width %g, sampled %g", b, im.phase.hi - im.phase.lo, phi - plo);
    }
    CHECK(boxes >= 30);
    CHECK(refused <= 30);
}

/* On boxes of the certificates' size (one cell of grid 32768 around each
 * cycle point, half the control range of sigma = 0.0013) the affine form
 * is near-exact: its remainder is under 10% of the image's sampled extent
 * (map_step, 2000 samples) in v and in phase, so the cells it covers are
 * those of the sliver the cell is really mapped to, and the sampled
 * images lie within it. */
TEST(safe_affine_form_is_tight_on_certificate_cells)
{
    const struct attr_set *set = fixture_paper_set();
    struct model_params p = model_paper_params();
    const double hv = 8.0 / 32768, hp = MODEL_TWO_PI / 32768, sig = 0.0013;
    struct rng g;
    rng_seed(&g, 9, 2);
    for (int b = 0; b < 10; b++) {
        struct map_state x = set->a[b / 5].cyc.pts[b % 5];
        struct enc_iv V = {x.v - hv / 2, x.v + hv / 2}, PH = {x.phase - hp / 2, x.phase + hp / 2};
        struct enc_iv AL = {p.alpha * (1 - sig), p.alpha};
        struct enc_image im;
        CHECK(enc_image_box(&p, V, PH, AL, &im) == ENC_OK);
        double pc[3] = {-p.r * x.v, x.phase, 0.5 * (AL.lo + AL.hi)};
        double pr[3] = {p.r * hv / 2, hp / 2, 0.5 * (AL.hi - AL.lo)};
        double vlo = 1e9, vhi = -1e9, plo = 1e9, phi = -1e9;
        int off = 0;
        for (int k = 0; k < 2000; k++) {
            struct map_state y = {.phase = PH.lo + (PH.hi - PH.lo) * rng_uniform(&g), .periods = 0,
                                  .s = x.v > 0 ? 0 : -1,
                                  .v = V.lo + (V.hi - V.lo) * rng_uniform(&g)};
            double al = AL.lo + (AL.hi - AL.lo) * rng_uniform(&g);
            struct map_state z;
            struct map_step_info info;
            CHECK(map_step(&p, al, &y, &z, &info) == MAP_OK);
            double ph = y.phase + info.delta;
            vlo = fmin(vlo, z.v);
            vhi = fmax(vhi, z.v);
            plo = fmin(plo, ph);
            phi = fmax(phi, ph);
            double pp[3] = {-p.r * y.v, y.phase, al}, img[2] = {z.v, ph};
            for (int row = 0; row < 2; row++) {
                double lin = im.centre[row];
                for (int j = 0; j < 3; j++)
                    lin += im.gen[row][j] * (pp[j] - pc[j]) / pr[j];
                off += fabs(img[row] - lin) > im.rem[row] + 1e-12;
            }
        }
        CHECK_MSG(off == 0, "cell %d: %d sampled images off the affine form", b, off);
        CHECK_MSG(im.rem[0] < 0.1 * (vhi - vlo) && im.rem[1] < 0.1 * (phi - plo),
                  "cell %d: remainder %g, %g against sampled extents %g, %g", b, im.rem[0],
                  im.rem[1], vhi - vlo, phi - plo);
    }
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* The certificate re-checked independently of the code that built it:
 * every cell of R is sampled (its 4 corners and 12 interior points, each
 * with u = -sigma, 0, +sigma and a random u) and mapped by map_step; every
 * image must land in a cell of R.  R must hold X's cycle and not Y's.
 * The levels are those a default run certifies on these grids (A -> B at
 * 0.0009 on 16384, B -> A at 0.001 on 8192), where the cover of each image
 * is its thin affine sliver, not its box: a cover that missed a cell the
 * map really reaches would show here.  On one thread: the region does not
 * depend on the thread count (safe_job_threads_give_the_same_result, which
 * also runs the threaded growth under TSan). */
TEST(safe_certificate_invariant_under_dense_sampling)
{
    const struct attr_set *set = fixture_paper_set();
    struct model_params p = model_paper_params();
    for (int from = 0; from < 2; from++) {
        const int n = from == 0 ? 16384 : 8192;
        const double sigma = from == 0 ? 9e-4 : 1e-3;
        uint64_t *cells = 0;
        long nc = 0;
        char why[96];
        int rc = safe_certify(&p, set, from, 1 - from, sigma, n, 2, 1, 300000, 0, &cells, &nc,
                              why, sizeof why);
        CHECK_MSG(rc == 1, "certificate %d at sigma %g on grid %d: %s", from, sigma, n, why);
        if (rc != 1)
            continue;
        qsort(cells, (size_t)nc, sizeof *cells, cmp_u64);
        for (int i = 0; i < 5; i++) {
            uint64_t kx = safe_cell_key(n, &set->a[from].cyc.pts[i]);
            uint64_t ky = safe_cell_key(n, &set->a[1 - from].cyc.pts[i]);
            CHECK(bsearch(&kx, cells, (size_t)nc, sizeof *cells, cmp_u64) != 0);
            CHECK(bsearch(&ky, cells, (size_t)nc, sizeof *cells, cmp_u64) == 0);
        }
        struct rng g;
        rng_seed(&g, 11, (uint64_t)from);
        long escapes = 0, samples = 0;
        for (long c = 0; c < nc; c++) {
            int w;
            double vlo, vhi, plo, phi;
            safe_cell_box(n, cells[c], &w, &vlo, &vhi, &plo, &phi);
            for (int k = 0; k < 16; k++) {
                double v = vlo + (vhi - vlo) * rng_uniform(&g);
                double ph = plo + (phi - plo) * rng_uniform(&g);
                if (k < 4) {
                    v = k & 1 ? vhi : vlo;
                    ph = k & 2 ? phi : plo;
                }
                if (v == 0)
                    continue;
                struct map_state y = {.phase = ph, .periods = 0, .s = w, .v = v};
                double us[4] = {-sigma, 0, sigma, sigma * rng_symmetric(&g)};
                for (int j = 0; j < 4; j++) {
                    struct map_state z;
                    struct map_step_info info;
                    samples++;
                    if (map_step(&p, p.alpha * (1 + us[j]), &y, &z, &info) != MAP_OK) {
                        escapes++;
                        continue;
                    }
                    uint64_t kz = safe_cell_key(n, &z);
                    if (!bsearch(&kz, cells, (size_t)nc, sizeof *cells, cmp_u64))
                        escapes++;
                }
            }
        }
        CHECK_MSG(escapes == 0, "pair %d: %ld of %ld sampled images leave R (%ld cells)", from,
                  escapes, samples, nc);
        CHECK(nc > 100);
        free(cells);
    }
}

/* A finer grid never widens the bracket, and the bracket is ordered: the
 * run on grids 1024..2048 against the run on 1024 alone.  On one thread, as
 * above. */
TEST(safe_finer_grid_never_widens_the_bracket)
{
    const struct attr_set *set = fixture_paper_set();
    struct model_params p = model_paper_params();
    struct safe_config cfg = safe_default_config();
    cfg.grid_start = 1024;
    cfg.grid = 1024;
    cfg.time_limit = 60;
    cfg.target_ratio = 1; /* refine through every grid */
    cfg.threads = 1;
    struct safe_result coarse, fine;
    CHECK(safe_run(&p, set, 1, 0, &cfg, 0, 0, &coarse) == 0);
    cfg.grid = 2048;
    CHECK(safe_run(&p, set, 1, 0, &cfg, 0, 0, &fine) == 0);
    CHECK(isfinite(coarse.sigma_hop) && isfinite(fine.sigma_hop));
    CHECK(fine.sigma_hop <= coarse.sigma_hop);
    CHECK(fine.sigma_safe >= coarse.sigma_safe);
    CHECK(fine.sigma_safe <= fine.sigma_hop);
    CHECK(fine.witness_n >= 1 && fine.states != 0);
    /* the witness: a real noise sequence from a point of B's cycle */
    CHECK(cycle_distance(&set->a[1].cyc, &fine.states[0]) < 1e-12);
    for (int k = 0; k < fine.witness_n; k++)
        CHECK(fabs(fine.alpha_flown[k] / p.alpha - 1) <= fine.sigma_hop * (1 + 1e-12));
    safe_result_free(&coarse);
    safe_result_free(&fine);
}

/* Thread-count independence (and, under TSan, data-race freedom) of the
 * certificate growth and the witness search: 1 and 2 threads give the same
 * region, cell for cell, and the same witness. */
TEST_THREADS(safe_job_threads_give_the_same_result)
{
    const struct attr_set *set = fixture_paper_set();
    struct model_params p = model_paper_params();
    uint64_t *c1 = 0, *c2 = 0;
    long n1 = 0, n2 = 0;
    char why[96];
    int r1 = safe_certify(&p, set, 1, 0, 1e-4, 8192, 2, 1, 100000, 0, &c1, &n1, why, sizeof why);
    int r2 = safe_certify(&p, set, 1, 0, 1e-4, 8192, 2, 2, 100000, 0, &c2, &n2, why, sizeof why);
    CHECK(r1 == 1 && r2 == 1 && n1 == n2);
    if (r1 == 1 && r2 == 1 && n1 == n2) {
        qsort(c1, (size_t)n1, sizeof *c1, cmp_u64);
        qsort(c2, (size_t)n2, sizeof *c2, cmp_u64);
        long diff = 0;
        for (long i = 0; i < n1; i++)
            diff += c1[i] != c2[i];
        CHECK(diff == 0);
    }
    free(c1);
    free(c2);
    struct safe_config cfg = safe_default_config();
    cfg.grid_start = cfg.grid = 512;
    cfg.time_limit = 60;
    struct safe_result a, b;
    cfg.threads = 1;
    safe_run(&p, set, 1, 0, &cfg, 0, 0, &a);
    cfg.threads = 2;
    safe_run(&p, set, 1, 0, &cfg, 0, 0, &b);
    CHECK(a.sigma_hop == b.sigma_hop && a.sigma_safe == b.sigma_safe);
    CHECK(a.witness_n == b.witness_n && a.witness_n > 0);
    for (int k = 0; k < a.witness_n && k < b.witness_n; k++)
        CHECK(a.alpha_flown[k] == b.alpha_flown[k]);
    safe_result_free(&a);
    safe_result_free(&b);
}
