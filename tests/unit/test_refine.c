/* SPDX-License-Identifier: MIT */
/* Levenberg-Marquardt refinement and covariance (Nomura 2005 eq 7, 8):
 * recovery from noise-free scenes, Monte Carlo against eq (8), status paths. */
#include <string.h>

#include "test_util.h"
#include "ccal/refine.h"
#include "ccal/uncertainty.h"

#define MAXN 400
#define NPC CCAL_REFINE_NPARAM /* covariance stride */
#define NC2 (NPC * NPC)

static ccal_real X[MAXN * 3], UV[MAXN * 2], W[MAXN * 3];
static ccal_refine_ws ws;

/* A general (rotated, off-centre) camera looking at a two-plane target in
 * normalised units. */
static ccal_camera truth_camera(void)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)1.02;
    c.cv = (ccal_real)0.97;
    c.f = (ccal_real)1.5;
    c.p = (ccal_real)1.03;
    c.r[0] = (ccal_real)0.05; c.r[1] = (ccal_real)-0.03; c.r[2] = (ccal_real)0.02;
    c.t[0] = (ccal_real)0.1; c.t[1] = (ccal_real)-0.05; c.t[2] = (ccal_real)9.0;
    return c;
}

/* fills X, UV with the set-up's points seen by cam; returns n */
static int scene(const ccal_camera *cam, double M, double Res, int I)
{
    ccal_twoplane s;
    int l, n;
    assert_status(ccal_twoplane_make(&s, 1.5, (ccal_real)M, (ccal_real)Res, I), CCAL_OK);
    n = ccal_twoplane_count(&s);
    assert_true(n <= MAXN);
    for (l = 0; l < n; l++) {
        assert_status(ccal_twoplane_point(X + 3 * l, &s, l), CCAL_OK);
        assert_status(ccal_camera_project(cam, X + 3 * l, UV + 2 * l, NULL, NULL, NULL), CCAL_OK);
    }
    return n;
}

static void perturb(ccal_camera *c)
{
    c->cu += (ccal_real)0.03;
    c->cv -= (ccal_real)0.02;
    c->f *= (ccal_real)1.04;
    c->p *= (ccal_real)0.98;
    c->r[0] += (ccal_real)0.02;
    c->r[1] -= (ccal_real)0.015;
    c->r[2] += (ccal_real)0.01;
    c->t[0] += (ccal_real)0.05;
    c->t[1] -= (ccal_real)0.05;
    c->t[2] += (ccal_real)0.3;
}

/* every parameter within rel of the truth, relative to max(1, |truth|);
 * the callers pass TOLK(k) with k the roundoff growth of the iteration on
 * that problem (stopped by xtol, scaled by its conditioning) */
static void check_recovery(const ccal_camera *e, const ccal_camera *t, double rel)
{
    assert_near_rel(e->cu, t->cu, rel);
    assert_near_rel(e->cv, t->cv, rel);
    assert_near_rel(e->f, t->f, rel);
    assert_near_rel(e->p, t->p, rel);
    assert_near_rel(e->r[0], t->r[0], rel);
    assert_near_rel(e->r[1], t->r[1], rel);
    assert_near_rel(e->r[2], t->r[2], rel);
    assert_near_rel(e->t[0], t->t[0], rel);
    assert_near_rel(e->t[1], t->t[1], rel);
    assert_near_rel(e->t[2], t->t[2], rel);
}

static void test_nomura10_noise_free_recovery(void **state)
{
    ccal_camera t = truth_camera(), e;
    ccal_refine_result res;
    ccal_real resid[MAXN * 2];
    int n = scene(&t, 1.6, 0.2, 0), k;
    (void)state;
    e = t;
    perturb(&e);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_NOMURA10, NULL, resid), CCAL_OK);
    assert_int_equal(res.status, CCAL_OK);
    assert_int_equal(res.nfree, 10);
    assert_int_equal(res.rank, 10);
    assert_true(res.iterations >= 2 && res.iterations <= 50);
    assert_true(res.cost < res.cost0);
    check_recovery(&e, &t, TOLK(16000));
    for (k = 0; k < 2 * n; k++) {
        assert_near_rel(resid[k], 0, TOLK(500));
    }
    print_message("10 parameters, %d points: %d iterations, cost %.3e -> %.3e, |df/f| %.2e\n", n,
                  res.iterations, (double)res.cost0, (double)res.cost,
                  fabs((double)(e.f - t.f)) / (double)t.f);
}

static void test_pose_and_fukada7_recovery(void **state)
{
    ccal_camera t = truth_camera(), e;
    ccal_refine_result res;
    int n = scene(&t, 1.6, 0.2, 0);
    (void)state;
    /* pose only: intrinsics at their true values */
    e = t;
    e.r[0] += (ccal_real)0.03;
    e.t[2] -= (ccal_real)0.5;
    e.t[0] += (ccal_real)0.1;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
    assert_int_equal(res.nfree, 6);
    check_recovery(&e, &t, TOLK(100));
    /* Fukada's seven: f and pose; centre and aspect fixed (at the truth) */
    e = t;
    e.f *= (ccal_real)0.95;
    e.r[1] += (ccal_real)0.02;
    e.t[2] += (ccal_real)0.4;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_FUKADA7, NULL, NULL), CCAL_OK);
    assert_int_equal(res.nfree, 7);
    check_recovery(&e, &t, TOLK(50));
    assert_near(e.cu, t.cu, 0); /* fixed parameters untouched */
    assert_near(e.p, t.p, 0);
}

static void test_monte_carlo_matches_eq8(void **state)
{
    /* 500 trials, Gaussian noise sigma = 0.002 (normalised; ~0.5 px on a
     * 512 px image): sample std of F, Cu, Cv, P within 10 % of eq (8). */
    const int trials = 500;
    const double sigma = 0.002;
    ccal_camera t = truth_camera();
    ccal_real cov[NC2], obs[MAXN * 2];
    double sum[4] = {0, 0, 0, 0}, sum2[4] = {0, 0, 0, 0};
    test_rng rng = {0x5eed};
    int n = scene(&t, 1.6, 0.2, 0), k, tr, bad = 0;
    (void)state;
    assert_status(ccal_refine_covariance(cov, NULL, &ws, &t, X, UV, NULL, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN),
                  CCAL_OK);
    for (tr = 0; tr < trials; tr++) {
        ccal_camera e = t;
        ccal_refine_result res;
        double v[4];
        for (k = 0; k < 2 * n; k++) {
            obs[k] = UV[k] + (ccal_real)(sigma * test_gauss(&rng));
        }
        if (ccal_refine(&e, &res, &ws, X, obs, NULL, n, CCAL_MASK_NOMURA10, NULL, NULL) != CCAL_OK) {
            bad++;
            continue;
        }
        v[0] = (double)e.f; v[1] = (double)e.cu; v[2] = (double)e.cv; v[3] = (double)e.p;
        for (k = 0; k < 4; k++) {
            sum[k] += v[k];
            sum2[k] += v[k] * v[k];
        }
    }
    assert_int_equal(bad, 0);
    {
        static const int ci[4] = {2, 0, 1, 3};
        static const char *name[4] = {"F", "Cu", "Cv", "P"};
        for (k = 0; k < 4; k++) {
            double mean = sum[k] / trials, sd = sqrt((sum2[k] - trials * mean * mean) / (trials - 1));
            double pred = sigma * sqrt((double)cov[(NPC + 1) * ci[k]]);
            print_message("Monte Carlo %-2s: sample sd %.4e, eq (8) %.4e, ratio %.3f\n", name[k], sd,
                          pred, sd / pred);
            assert_true(fabs(sd / pred - 1) < 0.10);
        }
    }
}

static void test_weights_and_covariance_modes(void **state)
{
    /* scaling every weight by 4 leaves the estimate and the ESTIMATED
     * covariance unchanged and divides the GIVEN covariance by 4 */
    ccal_camera t = truth_camera(), e1, e2;
    ccal_refine_result r1, r2;
    ccal_real c1[NC2], c2[NC2], g1[NC2], g2[NC2], s1, s2, obs[MAXN * 2];
    test_rng rng = {77};
    int n = scene(&t, 1.6, 0.2, 0), k;
    (void)state;
    for (k = 0; k < 2 * n; k++) {
        obs[k] = UV[k] + (ccal_real)(0.002 * test_gauss(&rng));
    }
    for (k = 0; k < n; k++) {
        W[3 * k] = 1;
        W[3 * k + 1] = (ccal_real)0.2;
        W[3 * k + 2] = (ccal_real)0.5;
    }
    e1 = t;
    e2 = t;
    assert_status(ccal_refine(&e1, &r1, &ws, X, obs, W, n, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_OK);
    for (k = 0; k < 3 * n; k++) {
        W[k] *= 4;
    }
    assert_status(ccal_refine(&e2, &r2, &ws, X, obs, W, n, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_OK);
    check_recovery(&e2, &e1, TOLK(4));
    assert_status(ccal_refine_covariance(g2, &s2, &ws, &e2, X, obs, W, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN), CCAL_OK);
    assert_near(s2, 1, 0);
    assert_status(ccal_refine_covariance(c2, &s2, &ws, &e2, X, obs, W, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_ESTIMATED), CCAL_OK);
    for (k = 0; k < 3 * n; k++) {
        W[k] /= 4;
    }
    assert_status(ccal_refine_covariance(g1, NULL, &ws, &e1, X, obs, W, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN), CCAL_OK);
    assert_status(ccal_refine_covariance(c1, &s1, &ws, &e1, X, obs, W, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_ESTIMATED), CCAL_OK);
    assert_near_rel(s2, 4 * (double)s1, TOLK(5));
    for (k = 0; k < NC2; k += NPC + 1) {
        assert_near_rel(g2[k] * 4, g1[k], TOLK(5));
        assert_near_rel(c2[k], c1[k], TOLK(5));
    }
    /* a weight matrix that is not positive definite is refused */
    W[1] = 2;
    assert_status(ccal_refine(&e1, &r1, &ws, X, obs, W, n, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_E_INVALID);
}

/* the ten parameters in the order of refine.h, as doubles (the test's own
 * packing, independent of src/refine.c) */
static void cam_to_x(double x[10], const ccal_camera *c)
{
    x[0] = c->cu; x[1] = c->cv; x[2] = c->f; x[3] = c->p;
    x[4] = c->r[0]; x[5] = c->r[1]; x[6] = c->r[2];
    x[7] = c->t[0]; x[8] = c->t[1]; x[9] = c->t[2];
}

static ccal_camera x_to_cam(const double x[10])
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)x[0]; c.cv = (ccal_real)x[1]; c.f = (ccal_real)x[2]; c.p = (ccal_real)x[3];
    c.r[0] = (ccal_real)x[4]; c.r[1] = (ccal_real)x[5]; c.r[2] = (ccal_real)x[6];
    c.t[0] = (ccal_real)x[7]; c.t[1] = (ccal_real)x[8]; c.t[2] = (ccal_real)x[9];
    return c;
}

/* eq (7) summed by the test: sum_k e_k^T W_k e_k, in double */
static double weighted_cost(const double x[10], const ccal_real *obs, const ccal_real *w, int n)
{
    ccal_camera c = x_to_cam(x);
    double s = 0;
    int k;
    for (k = 0; k < n; k++) {
        ccal_real uv[2];
        double eu, ev;
        assert_status(ccal_camera_project(&c, X + 3 * k, uv, NULL, NULL, NULL), CCAL_OK);
        eu = (double)uv[0] - (double)obs[2 * k];
        ev = (double)uv[1] - (double)obs[2 * k + 1];
        s += (double)w[3 * k] * eu * eu + 2 * (double)w[3 * k + 1] * eu * ev + (double)w[3 * k + 2] * ev * ev;
    }
    return s;
}

static void test_weighted_against_independent_references(void **state)
{
    /* (a) isotropic integer weights W_k = m_k I equal an unweighted solve in
     * which point k appears m_k times: same estimate, same eq (8)
     * covariance. (b) anisotropic weights with cross terms: at the
     * estimate, the test's own cost (eq 7) is stationary and its curvature
     * along d_i = cov e_i / sqrt(cov_ii) is d_i^T N d_i = 1 (N = J^T W J =
     * cov^-1), measured by central differences of that cost. */
    static ccal_real Xd[3 * MAXN * 3], UVd[3 * MAXN * 2], obs[MAXN * 2], wd[MAXN * 3];
    ccal_camera t = truth_camera(), e1, e2;
    ccal_refine_result r1, r2;
    ccal_real c1[NC2], c2[NC2];
    const double sig = 0.002;
    double x[10], worst_g = 0, worst_c = 0;
    test_rng rng = {4242};
    int n = scene(&t, 1.6, 0.2, 0), nd = 0, k, m, i;
    (void)state;
    assert_true(3 * n <= 3 * MAXN);
    for (k = 0; k < 2 * n; k++) {
        obs[k] = UV[k] + (ccal_real)(sig * test_gauss(&rng));
    }
    for (k = 0; k < n; k++) {
        const int mk = 1 + k % 3;
        W[3 * k] = (ccal_real)mk;
        W[3 * k + 1] = 0;
        W[3 * k + 2] = (ccal_real)mk;
        for (m = 0; m < mk; m++, nd++) {
            memcpy(Xd + 3 * nd, X + 3 * k, 3 * sizeof(ccal_real));
            memcpy(UVd + 2 * nd, obs + 2 * k, 2 * sizeof(ccal_real));
        }
    }
    e1 = t;
    perturb(&e1);
    e2 = e1;
    assert_status(ccal_refine(&e1, &r1, &ws, X, obs, W, n, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_OK);
    assert_status(ccal_refine(&e2, &r2, &ws, Xd, UVd, NULL, nd, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_OK);
    /* both runs stop within the stopping rule of the same minimum: the
     * estimates agree to the rule's resolution, not to eps */
    check_recovery(&e1, &e2, TOLK(200));
    assert_near_rel(r1.cost, r2.cost, TOLK(5));
    assert_status(ccal_refine_covariance(c1, NULL, &ws, &e1, X, obs, W, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN), CCAL_OK);
    assert_status(ccal_refine_covariance(c2, NULL, &ws, &e1, Xd, UVd, NULL, nd, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN), CCAL_OK);
    /* the same N summed in another order: the correlation matrix of this
     * set-up has condition number 2.2e3 (its eigenvalues 1.3e-3 .. 2.94),
     * so the inverses agree to a small multiple of 2.2e3 EPS */
    for (k = 0; k < NC2; k++) {
        assert_near(c1[k], c2[k], 10 * 2.2e3 * EPS * sqrt((double)c2[(NPC + 1) * (k / NPC)] * (double)c2[(NPC + 1) * (k % NPC)]));
    }

    /* (b): Sigma_k = sig^2 [a c; c b] with |corr| up to 0.8, W_k = Sigma_k^-1 */
    for (k = 0; k < n; k++) {
        const double a = 1 + test_uniform(&rng), b = 1 + test_uniform(&rng);
        const double c = 0.8 * sqrt(a * b) * (2 * test_uniform(&rng) - 1);
        const double det = (a * b - c * c) * sig * sig;
        wd[3 * k] = (ccal_real)(b / det);
        wd[3 * k + 1] = (ccal_real)(-c / det);
        wd[3 * k + 2] = (ccal_real)(a / det);
    }
    e1 = t;
    perturb(&e1);
    assert_status(ccal_refine(&e1, &r1, &ws, X, obs, wd, n, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_OK);
    assert_status(ccal_refine_covariance(c1, NULL, &ws, &e1, X, obs, wd, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN), CCAL_OK);
    cam_to_x(x, &e1);
    {
        const double C0 = weighted_cost(x, obs, wd, n), h = TOL(0.01, 0.3);
        assert_near_rel(C0, r1.cost, TOLK(20));
        for (i = 0; i < 10; i++) {
            double xp[10], xm[10], xq[10], xr[10], g, curv;
            const double s = sqrt((double)c1[(NPC + 1) * i]);
            for (k = 0; k < 10; k++) {
                xp[k] = x[k] + (double)c1[NPC * k + i] / s;
                xm[k] = x[k] - (double)c1[NPC * k + i] / s;
            }
            /* gradient by a step of h sigma (cubic terms scale as h^2) */
            for (k = 0; k < 10; k++) {
                xq[k] = x[k] + h * (xp[k] - x[k]);
                xr[k] = x[k] - h * (xp[k] - x[k]);
            }
            g = (weighted_cost(xq, obs, wd, n) - weighted_cost(xr, obs, wd, n)) / (2 * h);
            curv = (weighted_cost(xp, obs, wd, n) + weighted_cost(xm, obs, wd, n) - 2 * C0) / 2;
            worst_g = fmax(worst_g, fabs(g));
            worst_c = fmax(worst_c, fabs(curv - 1));
        }
    }
    print_message("weighted: stationarity |dC| %.2e per sigma step, curvature |d^T N d - 1| %.2e\n",
                  worst_g, worst_c);
    /* bounds: the gradient per sigma step is 0 at the minimum up to the
     * stopping rule and the cubic term (7e-3 h^2 here); in float the 2n
     * residuals carry EPS |uv| / sig = 3e-5 each, 1e-3 on the difference of
     * two costs, divided by 2h = 0.6. The curvature's 2.7e-3 is the
     * residual (non-Gauss-Newton) term. A 5 % covariance error gives 5e-2,
     * J^T W J without W's cross term 1e-1. */
    assert_true(worst_g < TOL(1e-4, 2e-2));
    assert_true(worst_c < TOL(1e-2, 2e-2));
}

static void test_unrolled_paths_against_the_general_one(void **state)
{
    /* w = NULL takes the unrolled accumulators (pose, seven, ten) and the
     * fused pose path; w = I takes the general weighted loop. Same start,
     * same data: the same estimate and the same full covariance (every
     * entry, not only the diagonal) to the rounding of the sums. */
    static const unsigned masks[4] = {CCAL_MASK_POSE, CCAL_MASK_FUKADA7, CCAL_MASK_NOMURA10,
                                      CCAL_P_F | CCAL_P_CU | CCAL_P_T};
    ccal_camera t = truth_camera();
    ccal_real obs[MAXN * 2], ca[NC2], cb[NC2];
    test_rng rng = {99};
    int n = scene(&t, 1.6, 0.2, 0), k, m, lens;
    (void)state;
    for (lens = 0; lens < 2; lens++) {
        /* and with a lens, whose distortion couples u to t_y and v to t_x */
        if (lens) {
            t.lens.model = CCAL_LENS_RADTAN;
            t.lens.k[0] = (ccal_real)-0.2;
            t.lens.k[2] = (ccal_real)0.004;
            t.lens.k[3] = (ccal_real)-0.003;
            n = scene(&t, 1.6, 0.2, 0);
        }
        for (k = 0; k < 2 * n; k++) {
            obs[k] = UV[k] + (ccal_real)(0.002 * test_gauss(&rng));
        }
        for (k = 0; k < n; k++) {
            W[3 * k] = 1;
            W[3 * k + 1] = 0;
            W[3 * k + 2] = 1;
        }
        for (m = 0; m < 4; m++) {
            ccal_camera ea = t, eb = t;
            ccal_refine_result ra, rb;
            ea.r[0] += (ccal_real)0.01;
            ea.t[2] += (ccal_real)0.2;
            ea.f *= (ccal_real)1.01;
            eb = ea;
            assert_status(ccal_refine(&ea, &ra, &ws, X, obs, NULL, n, masks[m], NULL, NULL), CCAL_OK);
            assert_status(ccal_refine(&eb, &rb, &ws, X, obs, W, n, masks[m], NULL, NULL), CCAL_OK);
            /* the two stop within the rule of one minimum */
            check_recovery(&ea, &eb, TOLK(4));
            assert_status(ccal_refine_covariance(ca, NULL, &ws, &ea, X, obs, NULL, n, masks[m], CCAL_COV_GIVEN),
                          CCAL_OK);
            assert_status(ccal_refine_covariance(cb, NULL, &ws, &ea, X, obs, W, n, masks[m], CCAL_COV_GIVEN),
                          CCAL_OK);
            /* same sums in another order, inverted with condition <= 2.2e3
             * (the ten-parameter set-up, see above) */
            for (k = 0; k < NC2; k++) {
                const double s = sqrt(fabs((double)cb[(NPC + 1) * (k / NPC)] * (double)cb[(NPC + 1) * (k % NPC)]));
                assert_near(ca[k], cb[k], 10 * 2.2e3 * EPS * s);
            }
        }
    }
}

static void test_lens_centre_covariance_against_differences(void **state)
{
    /* covT = J cov J^T with J = dT/d(r, t) by central differences */
    ccal_camera t = truth_camera();
    ccal_real cov[NC2], covT[9];
    double J[3][6], ref;
    const double h_fd = TOL(1e-6, 1e-2); /* about EPS^(1/3) */
    int n = scene(&t, 1.6, 0.2, 0), i, j, k, l;
    (void)state;
    assert_status(ccal_refine_covariance(cov, NULL, &ws, &t, X, UV, NULL, n, CCAL_MASK_NOMURA10,
                                         CCAL_COV_GIVEN), CCAL_OK);
    assert_status(ccal_camera_centre_cov(covT, &t, cov), CCAL_OK);
    for (k = 0; k < 6; k++) {
        ccal_camera a = t, b = t;
        ccal_real Ra[9], Rb[9];
        const double h = h_fd;
        double Ta[3], Tb[3];
        if (k < 3) {
            a.r[k] += (ccal_real)h;
            b.r[k] -= (ccal_real)h;
        } else {
            a.t[k - 3] += (ccal_real)h;
            b.t[k - 3] -= (ccal_real)h;
        }
        ccal_rodrigues(Ra, NULL, a.r);
        ccal_rodrigues(Rb, NULL, b.r);
        for (i = 0; i < 3; i++) {
            Ta[i] = -((double)Ra[i] * (double)a.t[0] + (double)Ra[3 + i] * (double)a.t[1] +
                      (double)Ra[6 + i] * (double)a.t[2]);
            Tb[i] = -((double)Rb[i] * (double)b.t[0] + (double)Rb[3 + i] * (double)b.t[1] +
                      (double)Rb[6 + i] * (double)b.t[2]);
            J[i][k] = (Ta[i] - Tb[i]) / (2 * h);
        }
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            ref = 0;
            for (k = 0; k < 6; k++) {
                for (l = 0; l < 6; l++) {
                    ref += J[i][k] * (double)cov[NPC * (4 + k) + 4 + l] * J[j][l];
                }
            }
            assert_near(covT[3 * i + j], ref, FD_TOL(h_fd, 8, 8) * (fabs(ref) + 1e-3)); /* |T| < 8 */
        }
    }
}

/* max_k |g_k| / sqrt(N_kk cost) at cam over all ten parameters, from the
 * camera's own Jacobians (independent of the solver's bookkeeping) */
static double scaled_gradient(const ccal_camera *cam, int n)
{
    double g[10] = {0}, N[10] = {0}, cost = 0, gm = 0;
    int i, q;
    for (i = 0; i < n; i++) {
        ccal_real uv[2], Ji[8], Jp[12];
        double J[2][10], e0, e1;
        assert_status(ccal_camera_project(cam, X + 3 * i, uv, Ji, Jp, NULL), CCAL_OK);
        for (q = 0; q < 4; q++) {
            J[0][q] = (double)Ji[q];
            J[1][q] = (double)Ji[4 + q];
        }
        for (q = 0; q < 6; q++) {
            J[0][4 + q] = (double)Jp[q];
            J[1][4 + q] = (double)Jp[6 + q];
        }
        e0 = (double)(uv[0] - UV[2 * i]);
        e1 = (double)(uv[1] - UV[2 * i + 1]);
        for (q = 0; q < 10; q++) {
            g[q] += J[0][q] * e0 + J[1][q] * e1;
            N[q] += J[0][q] * J[0][q] + J[1][q] * J[1][q];
        }
        cost += e0 * e0 + e1 * e1;
    }
    for (q = 0; q < 10; q++) {
        double v = fabs(g[q]) / sqrt(N[q] * (cost > 0 ? cost : 1));
        gm = v > gm ? v : gm;
    }
    return gm;
}

/* CCAL_OK must mean a stationary point: from starts up to 97 degrees and 80 %
 * off, with the damping started high (1e9 .. 1e14, float 1e2 .. 1e7; a heavily damped
 * step's tiny decrease used to pass the relative-decrease test after one
 * iteration at a gradient of 0.7), every OK has a small gradient. */
static void test_ok_means_stationary(void **state)
{
    ccal_camera t = truth_camera();
    int n = scene(&t, 1.6, 0.2, 0), trial, nok = 0, i;
    double worst = 0;
    (void)state;
    /* deterministic noise of 1e-3 (normalised units, 1/1000 of the image):
     * the minimum has a non-zero cost, so its gradient is what is tested */
    for (i = 0; i < n; i++) {
        UV[2 * i] += (ccal_real)(1e-3 * sin(7.0 * i));
        UV[2 * i + 1] += (ccal_real)(1e-3 * cos(11.0 * i));
    }
    for (trial = 0; trial < 60; trial++) {
        ccal_camera e = t;
        ccal_refine_result r;
        ccal_refine_cfg cfg;
        double a = 0.3 + 1.4 * (double)(trial % 20) / 20.0, k = 0.2 + 0.6 * (double)(trial / 20) / 3.0;
        memset(&cfg, 0, sizeof cfg);
        cfg.max_iter = 200;
        /* float: a step damped beyond ~1e8 lowers the cost by less than its
         * rounding and is rejected, so there the damping starts lower */
        cfg.lambda0 = (ccal_real)pow(10.0, TOL(9, 2) + trial % 6);
        e.r[trial % 3] += (ccal_real)a;
        e.r[(trial + 1) % 3] -= (ccal_real)(0.5 * a);
        e.f *= (ccal_real)(1 + k);
        e.p *= (ccal_real)(1 - 0.5 * k);
        e.cu += (ccal_real)k;
        e.cv -= (ccal_real)k;
        e.t[2] *= (ccal_real)(1 + k);
        if (ccal_refine(&e, &r, &ws, X, UV, NULL, n, CCAL_MASK_NOMURA10, &cfg, NULL) != CCAL_OK) {
            continue;
        }
        nok++;
        {
            /* the solver's bound is 1e-6 (1e-3 float) on its own gradient;
             * 10x for the independent evaluation's rounding */
            double gs = scaled_gradient(&e, n);
            worst = gs > worst ? gs : worst;
            assert_true(gs <= TOL(1e-5, 1e-2));
        }
    }
    print_message("far starts: %d of 60 OK, worst scaled gradient %.2e\n", nok, worst);
    assert_true(nok >= 30);
}

/* Data a little inconsistent: a 7-parameter fit (f and pose) of 14 points
 * on three walls, as ccal-corner refines a room corner, the pixels moved by
 * up to 0.4 of their rounding (8 eps (|uv| + 1)) and one of them by 1 to 29
 * roundings. Near the minimum no step lowers the cost by more than the
 * cost's own rounding, and the gradient relative to the cost stays above
 * its bound; the undamped Gauss-Newton decrease is at the level rounding
 * noise of the pixels produces, and that ends the iteration: 400 of 400 OK,
 * each at the truth to the data's inconsistency (without that rule some
 * ended CCAL_E_NOT_CONVERGED at the cap, in both precisions, and in float a
 * corner fit on undistorted points CCAL_E_DIVERGED). */
static void test_stationary_at_rounding(void **state)
{
    ccal_camera t;
    ccal_real uv[28];
    test_rng g = {99};
    double uvmax = 0, ulp;
    int i, a, trial, most = 0;
    (void)state;
    memset(&t, 0, sizeof t);
    t.f = (ccal_real)646.3;
    t.p = (ccal_real)1.046;
    t.r[0] = (ccal_real)0.5338;
    t.r[1] = (ccal_real)2.4586;
    t.r[2] = (ccal_real)-0.871;
    t.t[2] = (ccal_real)2303.8;
    for (i = 0; i < 14; i++) {
        /* the vertex, one point on each edge, then points on the walls */
        for (a = 0; a < 3; a++) {
            X[3 * i + a] = i < 4 ? (ccal_real)(i == a + 1 ? 300 : 0) : (ccal_real)test_range(&g, 50, 600);
        }
        if (i >= 4) {
            X[3 * i + i % 3] = 0;
        }
        assert_status(ccal_camera_project(&t, X + 3 * i, UV + 2 * i, NULL, NULL, NULL), CCAL_OK);
    }
    for (i = 0; i < 28; i++) {
        uvmax = fmax(uvmax, fabs((double)UV[i]));
    }
    ulp = 8 * EPS * (uvmax + 1);
    for (trial = 0; trial < 400; trial++) {
        ccal_camera e = t;
        ccal_refine_result r;
        const double amp = ulp * (1 + 2 * (trial / 28));
        for (i = 0; i < 28; i++) {
            uv[i] = UV[i] + (ccal_real)(0.4 * ulp * test_range(&g, -1, 1));
        }
        uv[trial % 28] += (ccal_real)amp;
        assert_status(ccal_refine(&e, &r, &ws, X, uv, NULL, 14, CCAL_MASK_FUKADA7, NULL, NULL), CCAL_OK);
        most = r.iterations > most ? r.iterations : most;
        /* one pixel off by amp moves f by about amp / (pixel spread) */
        assert_near_rel(e.f, t.f, 100 * amp / uvmax);
    }
    print_message("a pixel off by 1-29 roundings: 400 of 400 OK, at most %d iterations\n", most);
}

/* CCAL_COV_ESTIMATED scales by s^2 = cost / (2n - nfree), the residual
 * variance with the free parameters' degrees of freedom taken out; the
 * returned scale is checked against the residuals of the estimate. */
static void test_estimated_scale_degrees_of_freedom(void **state)
{
    ccal_camera t = truth_camera(), e;
    ccal_refine_result res;
    ccal_real resid[MAXN * 2], cov[NC2], cov1[NC2], s2 = 0;
    int n = scene(&t, 1.6, 0.2, 0), i, k;
    double ss = 0;
    (void)state;
    for (i = 0; i < n; i++) {
        UV[2 * i] += (ccal_real)(2e-3 * sin(3.0 * i));
        UV[2 * i + 1] += (ccal_real)(2e-3 * cos(5.0 * i));
    }
    e = t;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_NOMURA10, NULL, resid), CCAL_OK);
    for (k = 0; k < 2 * n; k++) {
        ss += (double)resid[k] * (double)resid[k];
    }
    assert_status(ccal_refine_covariance(cov, &s2, &ws, &e, X, UV, NULL, n, CCAL_MASK_NOMURA10, CCAL_COV_ESTIMATED),
                  CCAL_OK);
    assert_near_rel((double)s2 / (ss / (2 * n - 10)), 1, TOLK(50));
    assert_status(ccal_refine_covariance(cov1, NULL, &ws, &e, X, UV, NULL, n, CCAL_MASK_NOMURA10, CCAL_COV_GIVEN),
                  CCAL_OK);
    assert_near_rel((double)cov[(NPC + 1) * 2] / ((double)s2 * (double)cov1[(NPC + 1) * 2]), 1, TOLK(5));
}

static void test_status_paths(void **state)
{
    ccal_camera t = truth_camera(), e;
    ccal_refine_result res;
    ccal_refine_cfg cfg;
    int n, k;
    (void)state;
    /* one view of a single plane: ten parameters are not determined */
    n = scene(&t, 1.6, 0.2, 0) / 2; /* the near plane only */
    e = t;
    perturb(&e);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_NOMURA10, NULL, NULL),
                  CCAL_E_DEGENERATE);
    assert_true(res.rank < 10);
    assert_int_equal(res.status, CCAL_E_DEGENERATE);
    {
        /* the start's cost and RMS are reported even so: sum of squares
         * over the 2n coordinates, from an independent projection */
        double ss = 0;
        int i;
        for (i = 0; i < n; i++) {
            ccal_real p[2];
            assert_status(ccal_camera_project(&e, X + 3 * i, p, NULL, NULL, NULL), CCAL_OK);
            ss += pow((double)(p[0] - UV[2 * i]), 2) + pow((double)(p[1] - UV[2 * i + 1]), 2);
        }
        assert_near_rel(res.cost0, ss, TOLK(64));
        assert_near_rel(res.rms_px, sqrt(ss / (2 * n)), TOLK(64));
    }
    {
        ccal_real cov[NC2];
        assert_status(ccal_refine_covariance(cov, NULL, &ws, &t, X, UV, NULL, n, CCAL_MASK_NOMURA10,
                                             CCAL_COV_GIVEN), CCAL_E_DEGENERATE);
    }
    /* fewer observations than parameters */
    n = scene(&t, 1.6, 0.2, 0);
    e = t;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, 2, CCAL_MASK_POSE, NULL, NULL),
                  CCAL_E_DEGENERATE);
    /* the iteration cap is honoured */
    memset(&cfg, 0, sizeof cfg);
    cfg.max_iter = 1;
    e = t;
    perturb(&e);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_NOMURA10, &cfg, NULL),
                  CCAL_E_NOT_CONVERGED);
    assert_int_equal(res.iterations, 1);
    assert_true(res.cost <= res.cost0);
    /* a point behind the starting camera */
    e = t;
    e.t[2] = -20;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_E_BEHIND);
    /* NaN / bad arguments */
    e = t;
    UV[7] = (ccal_real)NAN;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_E_INVALID);
    UV[7] = 0;
    X[4] = (ccal_real)INFINITY;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_E_INVALID);
    X[4] = 0;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, 0, NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, 0x400u, NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_refine(&e, &res, NULL, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, 0, CCAL_MASK_POSE, NULL, NULL), CCAL_E_INVALID);
    cfg.max_iter = -1;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
    e.f = 0;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_E_INVALID);
    for (k = 0; k < 9; k++) {
        (void)k;
    }
}

static void test_lens_camera_recovery(void **state)
{
    /* a camera with a known lens (radtan, fisheye): pose only and all ten
     * parameters recover the truth from noise-free data, the lens held */
    static const ccal_lens_model models[2] = {CCAL_LENS_RADTAN, CCAL_LENS_FISHEYE};
    int m, n;
    (void)state;
    for (m = 0; m < 2; m++) {
        ccal_camera t = truth_camera(), e;
        ccal_refine_result res;
        t.lens.model = models[m];
        t.lens.k[0] = (ccal_real)(m ? 0.05 : -0.25);
        t.lens.k[1] = (ccal_real)(m ? -0.01 : 0.08);
        n = scene(&t, 1.6, 0.2, 0);
        e = t;
        e.r[0] += (ccal_real)0.03;
        e.t[2] -= (ccal_real)0.5;
        e.t[0] += (ccal_real)0.1;
        assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        check_recovery(&e, &t, TOLK(1000));
        e = t;
        perturb(&e);
        assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_NOMURA10, NULL, NULL), CCAL_OK);
        check_recovery(&e, &t, TOLK(16000));
        assert_near(e.lens.k[0], t.lens.k[0], 0);
    }
}

static void test_distortion_free(void **state)
{
    /* the lens coefficients as parameters: (a) noise-free recovery of the
     * ten and k1 k2 p1 p2 from a start with no distortion at all; (b) a
     * Monte Carlo of 500 trials (noise 0.002) whose sample sd of f, cu, k1,
     * k2, p1 are within 10 % of eq (8) (the sd's own standard error is
     * 1 / sqrt(2 x 500) = 3 %); (c) lens bits the model lacks are refused */
    const unsigned mask = CCAL_MASK_NOMURA10 | CCAL_P_DIST4;
    const int trials = 500;
    const double sigma = 0.002;
    static const int ci[5] = {2, 0, 10, 11, 12};
    static const char *name[5] = {"f", "cu", "k1", "k2", "p1"};
    ccal_camera t = truth_camera(), e;
    ccal_refine_result res;
    ccal_real cov[NC2], obs[MAXN * 2], x[NPC];
    double sum[5] = {0}, sum2[5] = {0};
    test_rng rng = {0xd157};
    int n, k, tr, bad = 0;
    (void)state;
    t.lens.model = CCAL_LENS_RADTAN;
    t.lens.k[0] = (ccal_real)-0.22;
    t.lens.k[1] = (ccal_real)0.07;
    t.lens.k[2] = (ccal_real)0.002;
    t.lens.k[3] = (ccal_real)-0.001;
    n = scene(&t, 1.6, 0.2, 0);
    e = t;
    perturb(&e);
    memset(e.lens.k, 0, sizeof e.lens.k);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, mask, NULL, NULL), CCAL_OK);
    assert_int_equal(res.nfree, 14);
    check_recovery(&e, &t, TOLK(16000));
    for (k = 0; k < 4; k++) {
        assert_near_rel(e.lens.k[k], t.lens.k[k], TOLK(500));
    }
    assert_near(e.lens.k[4], 0, 0); /* k3 held */
    assert_status(ccal_refine_covariance(cov, NULL, &ws, &t, X, UV, NULL, n, mask, CCAL_COV_GIVEN), CCAL_OK);
    for (tr = 0; tr < trials; tr++) {
        e = t;
        for (k = 0; k < 2 * n; k++) {
            obs[k] = UV[k] + (ccal_real)(sigma * test_gauss(&rng));
        }
        if (ccal_refine(&e, &res, &ws, X, obs, NULL, n, mask, NULL, NULL) != CCAL_OK) {
            bad++;
            continue;
        }
        x[0] = e.cu; x[2] = e.f;
        memcpy(x + 10, e.lens.k, sizeof e.lens.k);
        for (k = 0; k < 5; k++) {
            const double v = (double)x[ci[k]];
            sum[k] += v;
            sum2[k] += v * v;
        }
    }
    assert_int_equal(bad, 0);
    for (k = 0; k < 5; k++) {
        const double mean = sum[k] / trials, sd = sqrt((sum2[k] - trials * mean * mean) / (trials - 1));
        const double pred = sigma * sqrt((double)cov[(NPC + 1) * ci[k]]);
        print_message("distortion free, Monte Carlo %-2s: sample sd %.4e, eq (8) %.4e, ratio %.3f\n",
                      name[k], sd, pred, sd / pred);
        assert_true(fabs(sd / pred - 1) < 0.10);
    }
    /* k4 belongs to the rational model, k2 to no lens at all */
    e = t;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, mask | CCAL_P_K(5), NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_refine_covariance(cov, NULL, &ws, &t, X, UV, NULL, n, mask | CCAL_P_K(5),
                                         CCAL_COV_GIVEN), CCAL_E_INVALID);
    e.lens.model = CCAL_LENS_NONE;
    memset(e.lens.k, 0, sizeof e.lens.k);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, CCAL_MASK_POSE | CCAL_P_K(1), NULL, NULL),
                  CCAL_E_INVALID);
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, n, 1u << 18, NULL, NULL), CCAL_E_INVALID);
}

/* A 640x480 pixel camera and n random points in front of it, pixels with
 * Gaussian noise sigma; the first n_out moved by 30-80 px. */
static ccal_camera pixel_scene(test_rng *rng, int n, int n_out, double sigma)
{
    ccal_camera c;
    int i, k;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)319.5;
    c.cv = (ccal_real)239.5;
    c.f = (ccal_real)600;
    c.p = (ccal_real)1;
    c.r[0] = (ccal_real)0.3;
    c.r[1] = (ccal_real)-0.2;
    c.r[2] = (ccal_real)0.1;
    c.t[2] = (ccal_real)5;
    for (i = 0; i < n; i++) {
        ccal_real p[2];
        do {
            for (k = 0; k < 3; k++) {
                X[3 * i + k] = (ccal_real)test_range(rng, -1.5, 1.5);
            }
        } while (ccal_camera_project(&c, X + 3 * i, p, NULL, NULL, NULL) != CCAL_OK || p[0] < 0 ||
                 p[0] > 639 || p[1] < 0 || p[1] > 479);
        UV[2 * i] = (ccal_real)((double)p[0] + sigma * test_gauss(rng));
        UV[2 * i + 1] = (ccal_real)((double)p[1] + sigma * test_gauss(rng));
        if (i < n_out) {
            const double a = test_range(rng, 0, 2 * PI_D), m = test_range(rng, 30, 80);
            UV[2 * i] += (ccal_real)(m * cos(a));
            UV[2 * i + 1] += (ccal_real)(m * sin(a));
        }
    }
    return c;
}

/* The chi-square test of the residuals: uniform p with the right sigma
 * (mean chi2 = dof), given as sigma_px or as weights 1/sigma^2 alike;
 * small p with the wrong sigma. */
static void test_chi2_of_the_fit(void **state)
{
    enum { N = 20, TRIALS = 1000 };
    const double sigma = 0.7;
    test_rng rng = {0xc41ULL};
    double sum = 0;
    int trial, low = 0, low_wrong = 0, i;
    (void)state;
    for (trial = 0; trial < TRIALS; trial++) {
        ccal_camera t = pixel_scene(&rng, N, 0, sigma), e = t, e2;
        ccal_refine_cfg cfg;
        ccal_refine_result res, res2;
        memset(&cfg, 0, sizeof cfg);
        cfg.sigma_px = (ccal_real)sigma;
        e.t[0] += (ccal_real)0.05;
        e.r[1] += (ccal_real)0.01;
        e2 = e;
        assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_OK);
        assert_int_equal(res.dof, 2 * N - 6);
        sum += (double)res.chi2;
        low += (double)res.chi2_p < 0.05;
        /* the same noise as weights: W = I / sigma^2 */
        for (i = 0; i < N; i++) {
            W[3 * i] = (ccal_real)(1 / (sigma * sigma));
            W[3 * i + 1] = 0;
            W[3 * i + 2] = W[3 * i];
        }
        assert_status(ccal_refine(&e2, &res2, &ws, X, UV, W, N, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        assert_near_rel(res2.chi2, res.chi2, TOL(1e-9, 1e-3));
        assert_near_rel(res2.chi2_p, res.chi2_p, TOL(1e-8, 1e-2));
        /* claimed half the noise it has */
        cfg.sigma_px = (ccal_real)(sigma / 2);
        e = t;
        assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_OK);
        low_wrong += (double)res.chi2_p < 0.01;
    }
    print_message("chi2: mean %.3f (dof %d), p < 0.05 in %d of %d, wrong sigma p < 0.01 in %d\n",
                  sum / TRIALS, 2 * N - 6, low, TRIALS, low_wrong);
    /* mean of chi2(34) over 1000: sd sqrt(68 / 1000) = 0.26 */
    assert_true(fabs(sum / TRIALS - (2 * N - 6)) < 4 * 0.26);
    assert_in_range(low, 50 - 28, 50 + 28); /* binomial(1000, 0.05): sd 6.9 */
    assert_true(low_wrong >= 990);
    /* three points for six parameters: no degrees of freedom, no test (p = 1) */
    {
        ccal_camera t = pixel_scene(&rng, 3, 0, 0.0), e = t;
        ccal_refine_result res;
        e.t[0] += (ccal_real)0.01;
        assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, 3, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        assert_int_equal(res.dof, 0);
        assert_true(res.chi2_p == 1);
    }
}

/* sigma^2 rho(s), s = |e|^2 / sigma^2, written here from the definitions */
static double rho_ref(int loss, double q, double c, double s2)
{
    const double t = q / s2;
    if (loss == CCAL_LOSS_L2) {
        return q;
    }
    if (loss == CCAL_LOSS_HUBER) {
        return s2 * (t <= c * c ? t : 2 * c * sqrt(t) - c * c);
    }
    return s2 * c * c * log1p(t / (c * c));
}

static double robust_cost_ref(const ccal_camera *c, int n, int loss, double cc, double s2)
{
    double sum = 0;
    int k;
    for (k = 0; k < n; k++) {
        ccal_real p[2];
        double e0, e1;
        assert_status(ccal_camera_project(c, X + 3 * k, p, NULL, NULL, NULL), CCAL_OK);
        e0 = (double)p[0] - (double)UV[2 * k];
        e1 = (double)p[1] - (double)UV[2 * k + 1];
        sum += rho_ref(loss, e0 * e0 + e1 * e1, cc, s2);
    }
    return sum;
}

/* Huber and Cauchy with 20 % gross outliers: each estimate is a
 * stationary point of the robust cost written independently here
 * (central differences), its reported cost that cost, and it lies near the
 * least-squares fit of the good points alone where plain least squares
 * does not. */
static void test_robust_losses(void **state)
{
    enum { N = 60, NOUT = 12 };
    const double sigma = 0.5;
    static ccal_real cov[NC2];
    test_rng rng = {0x20b5ULL};
    ccal_camera t = pixel_scene(&rng, N, NOUT, sigma), oracle = t, e;
    ccal_refine_cfg cfg;
    ccal_refine_result res;
    double sd[6], worst[3] = {0, 0, 0};
    int loss, k;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.sigma_px = (ccal_real)sigma;
    /* the reference: least squares on the good points only */
    assert_status(ccal_refine(&oracle, &res, &ws, X + 3 * NOUT, UV + 2 * NOUT, NULL, N - NOUT,
                              CCAL_MASK_POSE, &cfg, NULL), CCAL_OK);
    assert_status(ccal_refine_covariance(cov, NULL, &ws, &oracle, X + 3 * NOUT, UV + 2 * NOUT, NULL,
                                         N - NOUT, CCAL_MASK_POSE, CCAL_COV_GIVEN), CCAL_OK);
    for (k = 0; k < 6; k++) {
        sd[k] = sigma * sqrt((double)cov[NPC * (4 + k) + 4 + k]);
    }
    for (loss = CCAL_LOSS_L2; loss <= CCAL_LOSS_CAUCHY; loss++) {
        const double cc = loss == CCAL_LOSS_HUBER ? 1.345 : 2.3849;
        double x0[6], h[6];
        e = t;
        e.r[0] += (ccal_real)0.01;
        e.t[1] += (ccal_real)0.03;
        cfg.loss = loss;
        assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_OK);
        for (k = 0; k < 6; k++) {
            const double d = fabs(k < 3 ? (double)e.r[k % 3] - (double)oracle.r[k % 3]
                                        : (double)e.t[k % 3] - (double)oracle.t[k % 3]) / sd[k];
            worst[loss] = fmax(worst[loss], d);
        }
        if (loss == CCAL_LOSS_L2) {
            continue;
        }
        assert_near_rel(res.cost, robust_cost_ref(&e, N, loss, cc, sigma * sigma), TOL(1e-10, 1e-4));
        /* chi2 is the plain sum of squares over sigma^2 whatever the loss */
        assert_near_rel(res.chi2, robust_cost_ref(&e, N, CCAL_LOSS_L2, 0, sigma * sigma) / (sigma * sigma),
                        TOL(1e-10, 1e-4));
        /* stationary: d cost / d x_k ~ 0 against the cost's curvature */
        for (k = 0; k < 3; k++) {
            x0[k] = (double)e.r[k];
            x0[3 + k] = (double)e.t[k];
        }
        for (k = 0; k < 6; k++) {
            h[k] = TOL(1e-5, 1) * sd[k]; /* float: the cost's rounding needs a long step */
        }
        for (k = 0; k < 6; k++) {
            ccal_camera a = e, b = e;
            double fa, fb, f0 = (double)res.cost, g, curv;
            if (k < 3) {
                a.r[k % 3] = (ccal_real)(x0[k] + h[k]);
                b.r[k % 3] = (ccal_real)(x0[k] - h[k]);
            } else {
                a.t[k % 3] = (ccal_real)(x0[k] + h[k]);
                b.t[k % 3] = (ccal_real)(x0[k] - h[k]);
            }
            fa = robust_cost_ref(&a, N, loss, cc, sigma * sigma);
            fb = robust_cost_ref(&b, N, loss, cc, sigma * sigma);
            g = (fa - fb) / (2 * h[k]);
            curv = (fa + fb - 2 * f0) / (h[k] * h[k]);
            /* the step to the minimum along k, -g / curv, is a small part of sd */
            assert_true(curv > 0);
            assert_true(fabs(g / curv) < TOL(1e-3, 0.3) * sd[k]);
        }
    }
    print_message("robust: worst |estimate - good-points fit| / sd: L2 %.2f, Huber %.2f, Cauchy %.2f\n",
                  worst[0], worst[1], worst[2]);
    /* 12 outliers of 30-80 px pull least squares by many sd */
    assert_true(worst[CCAL_LOSS_L2] > 10);
    /* Huber's influence is bounded (c sigma per outlier), Cauchy's
     * redescends: then only its 95 % efficiency separates it from the
     * good points' fit, sqrt(1 / 0.95 - 1) = 0.23 sd per parameter */
    assert_true(worst[CCAL_LOSS_HUBER] < 3);
    assert_true(worst[CCAL_LOSS_CAUCHY] < 1);
    /* settings out of range */
    cfg.loss = 3;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
    cfg.loss = -1;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
    cfg.loss = CCAL_LOSS_HUBER;
    cfg.loss_scale = -1;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
    cfg.loss_scale = (ccal_real)INFINITY;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
    cfg.loss_scale = 0;
    cfg.sigma_px = (ccal_real)NAN;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
    cfg.sigma_px = -1;
    assert_status(ccal_refine(&e, &res, &ws, X, UV, NULL, N, CCAL_MASK_POSE, &cfg, NULL), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distortion_free),
        cmocka_unit_test(test_lens_camera_recovery),
        cmocka_unit_test(test_nomura10_noise_free_recovery),
        cmocka_unit_test(test_pose_and_fukada7_recovery),
        cmocka_unit_test(test_monte_carlo_matches_eq8),
        cmocka_unit_test(test_weights_and_covariance_modes),
        cmocka_unit_test(test_weighted_against_independent_references),
        cmocka_unit_test(test_unrolled_paths_against_the_general_one),
        cmocka_unit_test(test_lens_centre_covariance_against_differences),
        cmocka_unit_test(test_ok_means_stationary),
        cmocka_unit_test(test_stationary_at_rounding),
        cmocka_unit_test(test_estimated_scale_degrees_of_freedom),
        cmocka_unit_test(test_status_paths),
        cmocka_unit_test(test_chi2_of_the_fit),
        cmocka_unit_test(test_robust_losses),
    };
    return cmocka_run_group_tests_name("refine", tests, NULL, NULL);
}
