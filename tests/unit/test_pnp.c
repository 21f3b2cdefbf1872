/* SPDX-License-Identifier: MIT */
/* P3P on random configurations (the truth among the solutions, every
 * solution exact on its three points), its degenerate inputs, and RANSAC
 * by Monte Carlo: gross outliers all flagged, the pose within its
 * covariance, false flags and the chi-square test at their stated rates. */
#include <string.h>

#include "test_util.h"
#include "ccal/pnp.h"
#include "ccal/geom.h"
#include "ccal_pnp_internal.h"

static ccal_pnp_ws ws;
static ccal_refine_ws rws;

/* a random pose looking at the origin from 4-8 units away */
static void random_pose(test_rng *rng, ccal_camera *c)
{
    int k;
    for (k = 0; k < 3; k++) {
        c->r[k] = (ccal_real)test_range(rng, -1.2, 1.2);
    }
    c->t[0] = (ccal_real)test_range(rng, -0.5, 0.5);
    c->t[1] = (ccal_real)test_range(rng, -0.5, 0.5);
    c->t[2] = (ccal_real)test_range(rng, 4.0, 8.0);
}

static ccal_camera base_camera(void)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)319.5;
    c.cv = (ccal_real)239.5;
    c.f = (ccal_real)600.0;
    c.p = (ccal_real)1.0;
    c.width = 640;
    c.height = 480;
    return c;
}

/* normalised image point of X (double arithmetic from the stored pose) */
static void project_n(double xn[2], const ccal_camera *c, const double X[3])
{
    ccal_real R[9];
    double y[3];
    int k;
    assert_status(ccal_rodrigues(R, NULL, c->r), CCAL_OK);
    for (k = 0; k < 3; k++) {
        y[k] = (double)R[3 * k] * X[0] + (double)R[3 * k + 1] * X[1] + (double)R[3 * k + 2] * X[2] +
               (double)c->t[k];
    }
    assert_true(y[2] > 0);
    xn[0] = y[0] / y[2];
    xn[1] = y[1] / y[2];
}

static void p3p_random_run(double half, double worst_bound, int miss_bound, double found_tol)
{
    test_rng rng = {0xa11ceULL};
    int trial, found = 0, total = 0, sols = 0;
    double worst_self = 0;
    for (trial = 0; trial < 2000; trial++) {
        ccal_camera c = base_camera();
        ccal_real X[9], xn[6], rv[12], tv[12];
        double Xd[9], xd[2];
        int i, k, ns = 0, hit = 0;
        ccal_status st;
        random_pose(&rng, &c);
        for (i = 0; i < 9; i++) {
            Xd[i] = test_range(&rng, -half, half);
            X[i] = (ccal_real)Xd[i];
            Xd[i] = (double)X[i];
        }
        for (i = 0; i < 3; i++) {
            project_n(xd, &c, Xd + 3 * i);
            xn[2 * i] = (ccal_real)xd[0];
            xn[2 * i + 1] = (ccal_real)xd[1];
        }
        total++;
        st = ccal_p3p(rv, tv, &ns, X, xn);
        if (st != CCAL_OK) {
            /* in float a root near a double one can miss the sqrt(eps) test */
            assert_status(st, CCAL_E_NO_SOLUTION);
            continue;
        }
        assert_in_range(ns, 1, 4);
        sols += ns;
        for (k = 0; k < ns; k++) {
            ccal_camera e = c;
            double err = 0, d = 0;
            memcpy(e.r, rv + 3 * k, sizeof e.r);
            memcpy(e.t, tv + 3 * k, sizeof e.t);
            /* every solution maps its three points onto their rays */
            for (i = 0; i < 3; i++) {
                double q[2];
                project_n(q, &e, Xd + 3 * i);
                err = fmax(err, fabs(q[0] - (double)xn[2 * i]) + fabs(q[1] - (double)xn[2 * i + 1]));
            }
            worst_self = fmax(worst_self, err);
            for (i = 0; i < 3; i++) {
                d = fmax(d, fabs((double)(e.r[i] - c.r[i])) + fabs((double)(e.t[i] - c.t[i])) / 8.0);
            }
            hit |= d < found_tol;
        }
        found += hit;
    }
    print_message("p3p (points within %.2f): truth found in %d of %d, %.2f solutions each, worst self error %.3g\n",
                  half, found, total, (double)sols / total, worst_self);
    /* double: every draw. Float: where the three depths are nearly equal
     * (points far away for their spread) Grunert's quartic is close to
     * (v - 1)^4, its coefficients carry eps and the clustered roots only
     * eps^(1/4) ~ 2e-2, so about 1 % of draws lose the true solution
     * (RANSAC then draws another sample) */
    assert_true(total - found <= miss_bound);
    assert_true(worst_self < worst_bound);
}

static void test_p3p_random(void **state)
{
    (void)state;
    /* self error: worst seen 9.1e-12 (double), 4.6e-4 (float), bound 4 times */
    p3p_random_run(1.5, TOL(4e-11, 2e-3), TOL(0, 50), TOL(1e-7, 2e-2));
}

/* a small target far away (0.1 across at 4-8): the quartic's roots cluster
 * near v = 1 and are good to only eps^(1/4) ~ 1e-4; the Newton polish of
 * the depths brings every solution to rounding (worst seen 8.8e-13, bound
 * 8 times that; a wrong Newton step leaves 3e-9 and loses 16 truths). Double only: in float the clustered roots (eps^(1/4) ~
 * 2e-2) are beyond the polish's reach and the quartic often degenerates. */
static void test_p3p_small_far(void **state)
{
    (void)state;
#if CCAL_REAL_IS_FLOAT
    skip();
#else
    /* one draw in 2000 loses the truth here too (two roots too close for
     * double's quartic): at most 2 */
    p3p_random_run(0.05, 7e-12, 2, 1e-5);
#endif
}

/* a symmetric configuration (the centre on the axis of an equilateral
 * triangle, where solutions coincide in pairs): the truth is among the
 * solutions and each one is exact on its points */
static void test_p3p_symmetric(void **state)
{
    const double s3 = sqrt(3.0);
    ccal_real X[9] = {1, 0, 0, (ccal_real)-0.5, (ccal_real)(s3 / 2), 0, (ccal_real)-0.5,
                      (ccal_real)(-s3 / 2), 0};
    ccal_real xn[6], rv[12], tv[12];
    int i, ns;
    (void)state;
    for (i = 0; i < 6; i++) {
        const double h = 0.2 + 0.6 * i;
        int k, hit = 0;
        for (k = 0; k < 3; k++) {
            /* camera at (0, 0, -h) looking along +Z: x = X / h */
            xn[2 * k] = (ccal_real)((double)X[3 * k] / h);
            xn[2 * k + 1] = (ccal_real)((double)X[3 * k + 1] / h);
        }
        assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_OK);
        for (k = 0; k < ns; k++) {
            ccal_camera e;
            double err = 0;
            int m;
            memset(&e, 0, sizeof e);
            memcpy(e.r, rv + 3 * k, sizeof e.r);
            memcpy(e.t, tv + 3 * k, sizeof e.t);
            for (m = 0; m < 3; m++) {
                double q[2], Xd[3] = {(double)X[3 * m], (double)X[3 * m + 1], 0};
                project_n(q, &e, Xd);
                err = fmax(err, fabs(q[0] - (double)xn[2 * m]) + fabs(q[1] - (double)xn[2 * m + 1]));
            }
            assert_true(err < TOL(1e-9, 1e-3));
            hit |= fabs((double)tv[3 * k + 2] - h) + fabs((double)tv[3 * k]) + fabs((double)tv[3 * k + 1]) +
                       fabs((double)rv[3 * k]) + fabs((double)rv[3 * k + 1]) + fabs((double)rv[3 * k + 2]) <
                   TOL(1e-9, 1e-3);
        }
        assert_true(hit);
    }
}

static void test_p3p_degenerate(void **state)
{
    ccal_real X[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    ccal_real xn[6] = {0, 0, (ccal_real)0.1, 0, 0, (ccal_real)0.1};
    ccal_real rv[12], tv[12];
    int ns = -1;
    (void)state;
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_E_DEGENERATE); /* collinear */
    X[7] = (ccal_real)1;
    memcpy(X + 3, X, 3 * sizeof X[0]);
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_E_DEGENERATE); /* coincident */
    X[3] = 1;
    xn[2] = 0;
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_E_DEGENERATE); /* rays 1 and 2 coincide */
    xn[2] = (ccal_real)0.1;
    xn[4] = (ccal_real)0.1;
    xn[5] = 0;
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_E_DEGENERATE); /* rays 2 and 3 */
    xn[4] = 0;
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_E_DEGENERATE); /* rays 1 and 3 */
    xn[5] = (ccal_real)0.1;
    xn[5] = (ccal_real)NAN;
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_E_INVALID);
    xn[5] = (ccal_real)0.1;
    assert_status(ccal_p3p(NULL, tv, &ns, X, xn), CCAL_E_INVALID);
    assert_status(ccal_p3p(rv, tv, NULL, X, xn), CCAL_E_INVALID);
    assert_status(ccal_p3p(rv, tv, &ns, X, xn), CCAL_OK);
}

/* ccal_pose_p3p through a lens: the pixels undistorted first */
static void test_pose_p3p_lens(void **state)
{
    ccal_camera c = base_camera(), sol[4];
    ccal_real X[9] = {-1, -0.5, 0.3, 1.2, -0.2, -0.4, 0.1, 1.1, 0.2}, uv[6];
    test_rng rng = {77};
    int i, k, ns, hit = 0;
    (void)state;
    c.lens.model = CCAL_LENS_RADTAN;
    c.lens.k[0] = (ccal_real)-0.25;
    c.lens.k[1] = (ccal_real)0.08;
    c.lens.k[2] = (ccal_real)0.001;
    c.lens.k[3] = (ccal_real)-0.0005;
    random_pose(&rng, &c);
    for (i = 0; i < 3; i++) {
        assert_status(ccal_camera_project(&c, X + 3 * i, uv + 2 * i, NULL, NULL, NULL), CCAL_OK);
    }
    assert_status(ccal_pose_p3p(sol, &ns, &c, X, uv), CCAL_OK);
    for (k = 0; k < ns; k++) {
        double d = 0;
        assert_true(sol[k].lens.model == CCAL_LENS_RADTAN && sol[k].f == c.f);
        for (i = 0; i < 3; i++) {
            d = fmax(d, fabs((double)(sol[k].r[i] - c.r[i])) + fabs((double)(sol[k].t[i] - c.t[i])));
        }
        hit |= d < TOL(1e-8, 1e-2);
    }
    assert_true(hit);
    c.f = -1;
    assert_status(ccal_pose_p3p(sol, &ns, &c, X, uv), CCAL_E_INVALID);
}

/* n points in front of camera c, pixels with Gaussian noise sigma; the
 * first n_out moved by 20-100 px in a random direction */
static void make_scene(test_rng *rng, const ccal_camera *c, ccal_real *X, ccal_real *uv, int n,
                       int n_out, double sigma, double out_min)
{
    int i, k;
    for (i = 0; i < n; i++) {
        ccal_real p[2];
        do {
            for (k = 0; k < 3; k++) {
                X[3 * i + k] = (ccal_real)test_range(rng, -1.5, 1.5);
            }
        } while (ccal_camera_project(c, X + 3 * i, p, NULL, NULL, NULL) != CCAL_OK || p[0] < 0 ||
                 p[0] > 639 || p[1] < 0 || p[1] > 479);
        uv[2 * i] = (ccal_real)((double)p[0] + sigma * test_gauss(rng));
        uv[2 * i + 1] = (ccal_real)((double)p[1] + sigma * test_gauss(rng));
        if (i < n_out) {
            const double a = test_range(rng, 0, 2 * PI_D), m = test_range(rng, out_min, 100);
            uv[2 * i] += (ccal_real)(m * cos(a));
            uv[2 * i + 1] += (ccal_real)(m * sin(a));
        }
    }
}

/* 30 % gross outliers among 40 points, 500 trials */
static void test_ransac_outliers_montecarlo(void **state)
{
    enum { N = 40, NOUT = 12, TRIALS = 500 };
    ccal_real X[3 * N], uv[2 * N], scratch[5 * N], cov[18 * 18];
    unsigned char in[N];
    const double sigma = 0.5;
    test_rng rng = {0xfeedULL};
    int trial, missed = 0, false_flags = 0, within = 0, k;
    double d2sum = 0, trials_sum = 0;
    (void)state;
    for (trial = 0; trial < TRIALS; trial++) {
        ccal_camera c = base_camera(), e = base_camera();
        ccal_ransac_cfg cfg;
        ccal_ransac_result res;
        ccal_real dx[6];
        double d2 = 0;
        int i, ok3 = 1;
        memset(&cfg, 0, sizeof cfg);
        cfg.sigma_px = (ccal_real)sigma;
        cfg.seed = (uint32_t)trial;
        random_pose(&rng, &c);
        make_scene(&rng, &c, X, uv, N, NOUT, sigma, 20);
        assert_status(ccal_pose_ransac(&e, &res, &ws, X, uv, N, &cfg, in, scratch), CCAL_OK);
        for (i = 0; i < NOUT; i++) {
            missed += in[i];
        }
        for (i = NOUT; i < N; i++) {
            false_flags += !in[i];
        }
        trials_sum += res.trials;
        assert_int_equal(res.dof, 2 * res.n_inliers - 6);
        {
            /* chi2 and rms: the inliers' residuals at the estimate, summed here */
            double c2 = 0;
            int m = 0;
            for (i = 0; i < N; i++) {
                ccal_real p[2];
                if (in[i]) {
                    assert_status(ccal_camera_project(&e, X + 3 * i, p, NULL, NULL, NULL), CCAL_OK);
                    c2 += (pow((double)p[0] - (double)uv[2 * i], 2) + pow((double)p[1] - (double)uv[2 * i + 1], 2)) /
                          (sigma * sigma);
                    m++;
                }
            }
            assert_int_equal(m, res.n_inliers);
            assert_near_rel(res.chi2, c2, TOL(1e-9, 1e-3));
            assert_near_rel(res.rms_px, sigma * sqrt(c2 / (2 * m)), TOL(1e-9, 1e-3));
        }
        /* the pose error against the covariance of the inliers' fit */
        assert_status(ccal_refine_covariance(cov, NULL, &rws, &e, scratch, scratch + 3 * N, NULL,
                                             res.n_inliers, CCAL_MASK_POSE, CCAL_COV_GIVEN),
                      CCAL_OK);
        {
            /* the rotation error as a left perturbation, exp(d) R_true = R_est */
            ccal_real Re[9], Rt[9], D[9];
            assert_status(ccal_rodrigues(Re, NULL, e.r), CCAL_OK);
            assert_status(ccal_rodrigues(Rt, NULL, c.r), CCAL_OK);
            for (k = 0; k < 9; k++) {
                int a = k / 3, b = k % 3, m;
                D[k] = 0;
                for (m = 0; m < 3; m++) {
                    D[k] += Re[3 * a + m] * Rt[3 * b + m];
                }
            }
            assert_status(ccal_rodrigues_inv(dx, D), CCAL_OK);
        }
        for (k = 0; k < 3; k++) {
            dx[3 + k] = e.t[k] - c.t[k];
        }
        /* the covariance is in the global r parameters; ccal_refine's left
         * perturbation and r agree to first order at small rotations only,
         * so compare each t component and the rotation angle's size */
        for (k = 0; k < 3; k++) {
            const double s = sigma * sqrt((double)cov[18 * (7 + k) + 7 + k]);
            const double z = (double)dx[3 + k] / s;
            d2 += z * z;
            ok3 &= fabs(z) <= 3;
        }
        d2sum += d2;
        within += ok3;
    }
    print_message("ransac: %d outliers missed, %d false flags, mean t chi2 %.3f, %d/%d within 3 sigma, "
                  "%.1f samples each\n",
                  missed, false_flags, d2sum / TRIALS, within, TRIALS, trials_sum / TRIALS);
    assert_int_equal(missed, 0);
    /* 28 x 500 good points at alpha = 1e-3: 14 expected (fewer: the fit
     * shrinks residuals); Poisson 4 sd above */
    assert_true(false_flags <= 14 + 15);
    /* the translation error is chi2(3) in the covariance: mean 3, sd of the
     * mean sqrt(6 / 500) = 0.11 */
    assert_true(fabs(d2sum / TRIALS - 3.0) < 4 * 0.11 + TOL(0, 0.3));
    /* all three within 3 sigma: 0.9973^3 = 0.992 */
    assert_true(within >= (int)(0.992 * TRIALS) - 16);
}

/* one 20 px mismatch among 20 points is always flagged; with none, the
 * false flags stay at the stated rate, and the chi-square test is
 * uniform (5 % below p = 0.05) with the right sigma and fails with a
 * wrong one */
static void test_ransac_single_outlier(void **state)
{
    enum { N = 20, TRIALS = 1000 };
    ccal_real X[3 * N], uv[2 * N], scratch[5 * N];
    unsigned char in[N];
    test_rng rng = {0xb0bULL};
    int trial, missed = 0, false_flags = 0, low_p = 0, wrong_sigma_low = 0;
    (void)state;
    for (trial = 0; trial < TRIALS; trial++) {
        ccal_camera c = base_camera(), e = base_camera();
        ccal_ransac_cfg cfg;
        ccal_ransac_result res;
        int i;
        memset(&cfg, 0, sizeof cfg);
        cfg.sigma_px = 1;
        cfg.seed = (uint32_t)(trial * 7 + 1);
        random_pose(&rng, &c);
        make_scene(&rng, &c, X, uv, N, 1, 1.0, 20);
        /* exactly 20 px */
        {
            ccal_real p[2];
            double a = test_range(&rng, 0, 2 * PI_D);
            assert_status(ccal_camera_project(&c, X, p, NULL, NULL, NULL), CCAL_OK);
            uv[0] = (ccal_real)((double)p[0] + 20 * cos(a));
            uv[1] = (ccal_real)((double)p[1] + 20 * sin(a));
        }
        assert_status(ccal_pose_ransac(&e, &res, &ws, X, uv, N, &cfg, in, scratch), CCAL_OK);
        missed += in[0];
        /* the same scene with the mismatch corrected */
        assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_OK);
        uv[0] += (ccal_real)test_gauss(&rng);
        uv[1] += (ccal_real)test_gauss(&rng);
        assert_status(ccal_pose_ransac(&e, &res, &ws, X, uv, N, &cfg, in, scratch), CCAL_OK);
        for (i = 0; i < N; i++) {
            false_flags += !in[i];
        }
        low_p += (double)res.chi2_p < 0.05;
        /* the observations are twice as noisy as stated */
        for (i = 0; i < 2 * N; i++) {
            uv[i] += (ccal_real)(sqrt(3.0) * test_gauss(&rng));
        }
        cfg.alpha = (ccal_real)1e-9; /* keep the points, test the fit */
        assert_status(ccal_pose_ransac(&e, &res, &ws, X, uv, N, &cfg, in, scratch), CCAL_OK);
        wrong_sigma_low += (double)res.chi2_p < 0.01;
    }
    print_message("single outlier: missed %d, false flags %d of %d, p < 0.05 in %d, "
                  "wrong sigma p < 0.01 in %d\n", missed, false_flags, N * TRIALS, low_p,
                  wrong_sigma_low);
    assert_int_equal(missed, 0);
    assert_true(false_flags <= 20 + 18); /* rate 1e-3 of 20000: 20, Poisson 4 sd */
    /* binomial(1000, 0.05): 50, sd 6.9 */
    assert_in_range(low_p, 50 - 28, 50 + 28);
    assert_true(wrong_sigma_low >= 950);
}

static void test_ransac_repeatable_and_bad_input(void **state)
{
    enum { N = 12 };
    ccal_real X[3 * N], uv[2 * N], scratch[5 * N];
    unsigned char in[N], in2[N];
    ccal_camera c = base_camera(), e1 = base_camera(), e2 = base_camera();
    ccal_ransac_cfg cfg;
    ccal_ransac_result r1, r2;
    test_rng rng = {5};
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.seed = 42;
    random_pose(&rng, &c);
    make_scene(&rng, &c, X, uv, N, 3, 0.3, 20);
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_OK);
    assert_status(ccal_pose_ransac(&e2, &r2, &ws, X, uv, N, &cfg, in2, scratch), CCAL_OK);
    assert_memory_equal(&e1, &e2, sizeof e1);
    assert_memory_equal(in, in2, sizeof in);
    assert_int_equal(r1.trials, r2.trials);
    assert_true(r1.trials <= r1.needed && r1.trials <= 1000);
    /* the cap holds */
    cfg.max_trials = 2;
    cfg.confidence = (ccal_real)0.999999;
    (void)ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch);
    assert_true(r1.trials <= 2);
    memset(&cfg, 0, sizeof cfg);
    /* all points mismatched: no consensus */
    {
        int i;
        for (i = 0; i < N; i++) {
            uv[2 * i] = (ccal_real)test_range(&rng, 0, 640);
            uv[2 * i + 1] = (ccal_real)test_range(&rng, 0, 480);
        }
        cfg.sigma_px = (ccal_real)0.01;
        cfg.alpha = (ccal_real)0.5;
        assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_NO_SOLUTION);
        assert_int_equal(r1.status, CCAL_E_NO_SOLUTION);
    }
    memset(&cfg, 0, sizeof cfg);
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, 3, &cfg, in, scratch), CCAL_E_INVALID);
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, NULL, scratch), CCAL_E_INVALID);
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, NULL), CCAL_E_INVALID);
    cfg.sigma_px = -1;
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_INVALID);
    cfg.sigma_px = 0;
    cfg.alpha = 1;
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_INVALID);
    cfg.alpha = 0;
    cfg.confidence = -0.5;
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_INVALID);
    cfg.confidence = 0;
    cfg.max_trials = -1;
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_INVALID);
    cfg.max_trials = 0;
    e1.f = 0;
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_INVALID);
    e1.f = 600;
    uv[3] = (ccal_real)INFINITY;
    assert_status(ccal_pose_ransac(&e1, &r1, &ws, X, uv, N, &cfg, in, scratch), CCAL_E_INVALID);
}

/* a planar target (Z = 0) of n points, a 7 x 5 grid of 0.1 squares */
static int planar_scene(ccal_real *X, ccal_real *uv, const ccal_camera *c, double sigma, test_rng *rng)
{
    int i, j, n = 0;
    for (j = 0; j < 5; j++) {
        for (i = 0; i < 7; i++) {
            X[3 * n] = (ccal_real)(0.1 * i - 0.3);
            X[3 * n + 1] = (ccal_real)(0.1 * j - 0.2);
            X[3 * n + 2] = 0;
            assert_status(ccal_camera_project(c, X + 3 * n, uv + 2 * n, NULL, NULL, NULL), CCAL_OK);
            uv[2 * n] += (ccal_real)(sigma * test_gauss(rng));
            uv[2 * n + 1] += (ccal_real)(sigma * test_gauss(rng));
            n++;
        }
    }
    return n;
}

/* IPPE on noise-free views through a lens: the truth is the first pose,
 * to rounding; the second is the mirror pose (a slant view: a clearly
 * larger residual, yet a pose with the target in front); with noise both
 * are starts ccal_refine takes to the minimum. */
static void test_pose_planar(void **state)
{
    ccal_real X[3 * 35], uv[2 * 35], rms[2];
    double worst_rms = 0;
    ccal_camera sol[2];
    test_rng rng = {0x1bbeULL};
    int trial, ns, k, two = 0;
    (void)state;
    for (trial = 0; trial < 200; trial++) {
        ccal_camera c = base_camera();
        int n;
        c.lens.model = CCAL_LENS_RADTAN;
        c.lens.k[0] = (ccal_real)-0.2;
        c.lens.k[1] = (ccal_real)0.05;
        c.r[0] = (ccal_real)test_range(&rng, -0.7, 0.7);
        c.r[1] = (ccal_real)test_range(&rng, -0.7, 0.7);
        c.r[2] = (ccal_real)test_range(&rng, -3, 3);
        c.t[0] = (ccal_real)test_range(&rng, -0.1, 0.1);
        c.t[1] = (ccal_real)test_range(&rng, -0.1, 0.1);
        c.t[2] = (ccal_real)test_range(&rng, 1.0, 2.5);
        n = planar_scene(X, uv, &c, 0, &rng);
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, &c, X, uv, n), CCAL_OK);
        assert_in_range(ns, 1, 2);
        for (k = 0; k < 3; k++) {
            assert_near((double)sol[0].r[k], (double)c.r[k], TOL(1e-9, 1e-3));
            assert_near((double)sol[0].t[k], (double)c.t[k], TOL(1e-9, 1e-3));
        }
        worst_rms = fmax(worst_rms, (double)rms[0]);
        if (ns == 2) {
            two++;
            assert_true(rms[1] > rms[0]);
            assert_true(sol[1].t[2] > 0);
        }
    }
    print_message("planar: %d of 200 slant views with two poses, worst rms of the first %.3g px\n", two, worst_rms);
    /* worst seen 6.2e-11 px (double), 0.010 px (float: the homography's normal
     * equations square its conditioning); bound 8 times */
    assert_true(worst_rms < TOL(5e-10, 0.1));
    assert_true(two > 150);
    /* with 0.5 px noise: ccal_refine from the first pose reaches the
     * minimum it reaches from the truth (to its stopping tolerance, well
     * below the pose's sd of about 1e-3) */
    {
        ccal_camera c = base_camera(), e;
        ccal_refine_result res;
        int n;
        c.r[0] = (ccal_real)0.5;
        c.r[1] = (ccal_real)-0.3;
        c.t[2] = (ccal_real)1.5;
        n = planar_scene(X, uv, &c, 0.5, &rng);
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, &c, X, uv, n), CCAL_OK);
        assert_status(ccal_refine(&sol[0], &res, &rws, X, uv, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        e = c;
        assert_status(ccal_refine(&e, &res, &rws, X, uv, NULL, n, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        for (k = 0; k < 3; k++) {
            assert_near((double)sol[0].r[k], (double)e.r[k], TOL(1e-7, 1e-4));
            assert_near((double)sol[0].t[k], (double)e.t[k], TOL(1e-7, 1e-4));
        }
    }
    /* bad input */
    {
        ccal_camera c = base_camera();
        int n;
        c.t[2] = 2;
        n = planar_scene(X, uv, &c, 0, &rng);
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, &c, X, uv, 3), CCAL_E_INVALID);
        assert_status(ccal_pose_planar(NULL, rms, &ns, &ws, &c, X, uv, n), CCAL_E_INVALID);
        assert_status(ccal_pose_planar(sol, NULL, &ns, &ws, &c, X, uv, n), CCAL_E_INVALID);
        assert_status(ccal_pose_planar(sol, rms, NULL, &ws, &c, X, uv, n), CCAL_E_INVALID);
        assert_status(ccal_pose_planar(sol, rms, &ns, NULL, &c, X, uv, n), CCAL_E_INVALID);
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, NULL, X, uv, n), CCAL_E_INVALID);
        X[5] = (ccal_real)0.01; /* one point off the plane */
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, &c, X, uv, n), CCAL_E_INVALID);
        X[5] = 0;
        /* one row of the grid: collinear */
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, &c, X, uv, 7), CCAL_E_DEGENERATE);
        uv[3] = (ccal_real)NAN;
        assert_status(ccal_pose_planar(sol, rms, &ns, &ws, &c, X, uv, n), CCAL_E_INVALID);
    }
}

/* EPnP on random non-planar scenes through a lens: exact on noise-free
 * pixels (to a bound from the worst seen), and with 0.5 px noise a start
 * from which ccal_refine reaches the minimum it reaches from the truth;
 * coplanar points are refused. */
static void test_pose_epnp(void **state)
{
    enum { N = 30 };
    ccal_real X[3 * N], uv[2 * N], rms;
    test_rng rng = {0xe9e9ULL};
    double worst = 0, worst_rms = 0, rms_start_sum = 0, rms_min_sum = 0;
    int trial, k, far = 0;
    (void)state;
    for (trial = 0; trial < 300; trial++) {
        ccal_camera c = base_camera(), e = base_camera();
        const int n = 6 + trial % (N - 6);
        c.lens.model = CCAL_LENS_RADTAN;
        c.lens.k[0] = (ccal_real)-0.2;
        c.lens.k[1] = (ccal_real)0.05;
        e.lens = c.lens;
        random_pose(&rng, &c);
        make_scene(&rng, &c, X, uv, n, 0, 0.0, 20);
        assert_status(ccal_pose_epnp(&e, &rms, &ws, X, uv, n), CCAL_OK);
        for (k = 0; k < 3; k++) {
            worst = fmax(worst, fabs((double)(e.r[k] - c.r[k])));
            worst = fmax(worst, fabs((double)(e.t[k] - c.t[k])) / 8);
        }
        worst_rms = fmax(worst_rms, (double)rms);
        assert_true(e.lens.model == CCAL_LENS_RADTAN && e.f == c.f);
    }
    print_message("epnp: noise-free worst |pose - truth| %.3g, rms %.3g px\n", worst, worst_rms);
    /* worst seen 5.8e-15 / 5.1e-13 px (double), 1.1e-5 / 1.3e-3 px (float):
     * bounds 8 times, rounded up */
    assert_true(worst < TOL(5e-14, 1e-4));
    assert_true(worst_rms < TOL(5e-12, 1e-2));
    /* with noise: refine from EPnP = refine from the truth */
    for (trial = 0; trial < 50; trial++) {
        ccal_camera c = base_camera(), e = base_camera(), t;
        ccal_refine_result res;
        random_pose(&rng, &c);
        make_scene(&rng, &c, X, uv, N, 0, 0.5, 20);
        assert_status(ccal_pose_epnp(&e, &rms, &ws, X, uv, N), CCAL_OK);
        rms_start_sum += (double)rms;
        t = c;
        assert_status(ccal_refine(&e, &res, &rws, X, uv, NULL, N, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        assert_status(ccal_refine(&t, &res, &rws, X, uv, NULL, N, CCAL_MASK_POSE, NULL, NULL), CCAL_OK);
        rms_min_sum += (double)res.rms_px;
        for (k = 0; k < 3; k++) {
            far += fabs((double)(e.r[k] - t.r[k])) > TOL(1e-7, 1e-3);
        }
    }
    assert_int_equal(far, 0);
    /* the start's residual near the minimum's (seen 1.5 % above) */
    print_message("epnp noisy: mean rms %.6f, at the minimum %.6f\n", rms_start_sum / 50, rms_min_sum / 50);
    assert_true(rms_start_sum < 1.05 * rms_min_sum);
    /* coplanar and collinear points; bad arguments */
    {
        ccal_camera c = base_camera(), e = base_camera();
        random_pose(&rng, &c);
        make_scene(&rng, &c, X, uv, N, 0, 0.0, 20);
        for (k = 0; k < N; k++) {
            X[3 * k + 2] = 0;
            assert_status(ccal_camera_project(&c, X + 3 * k, uv + 2 * k, NULL, NULL, NULL), CCAL_OK);
        }
        assert_status(ccal_pose_epnp(&e, &rms, &ws, X, uv, N), CCAL_E_DEGENERATE);
        assert_status(ccal_pose_epnp(&e, &rms, &ws, X, uv, 3), CCAL_E_INVALID);
        assert_status(ccal_pose_epnp(NULL, &rms, &ws, X, uv, N), CCAL_E_INVALID);
        assert_status(ccal_pose_epnp(&e, NULL, &ws, X, uv, N), CCAL_E_INVALID);
        assert_status(ccal_pose_epnp(&e, &rms, NULL, X, uv, N), CCAL_E_INVALID);
        uv[1] = (ccal_real)NAN;
        assert_status(ccal_pose_epnp(&e, &rms, &ws, X, uv, N), CCAL_E_INVALID);
    }
}

/* PCG32 as ccal/pnp.h states it, written here: the first sample of a seed */
static uint32_t ref_pcg(uint64_t *st)
{
    uint64_t old = *st;
    uint32_t xs, rot;
    *st = old * 6364136223846793005ULL + 1442695040888963407ULL;
    xs = (uint32_t)(((old >> 18) ^ old) >> 27);
    rot = (uint32_t)(old >> 59);
    return (xs >> rot) | (xs << ((32u - rot) & 31u));
}

static int ref_below(uint64_t *st, int m)
{
    uint32_t r = ref_pcg(st), lim = (uint32_t)(0u - (uint32_t)m) % (uint32_t)m;
    int k;
    for (k = 0; k < 16 && r < lim; k++) {
        r = ref_pcg(st);
    }
    return (int)(r % (uint32_t)m);
}

/* the first sample of n points for seed, by the stated rule */
static void ref_sample(int id[3], uint32_t seed, int n)
{
    uint64_t st = 0x853c49e6748fea9bULL + (uint64_t)seed;
    int lo, hi;
    (void)ref_pcg(&st);
    id[0] = ref_below(&st, n);
    id[1] = ref_below(&st, n - 1);
    id[1] += id[1] >= id[0];
    id[2] = ref_below(&st, n - 2);
    lo = id[0] < id[1] ? id[0] : id[1];
    hi = id[0] < id[1] ? id[1] : id[0];
    id[2] += id[2] >= lo;
    id[2] += id[2] >= hi;
}

/* Five points, one of them 60 px off, one trial: RANSAC succeeds exactly
 * for the seeds whose first sample (drawn by the stated generator, three
 * distinct points) leaves the bad point out. */
static void test_ransac_sampling(void **state)
{
    enum { N = 5 };
    ccal_real X[3 * N], uv[2 * N], scratch[5 * N];
    unsigned char in[N];
    ccal_camera c = base_camera();
    test_rng rng = {31};
    int seed, ok_count = 0, i;
    (void)state;
    random_pose(&rng, &c);
    make_scene(&rng, &c, X, uv, N, 0, 0.0, 20);
    uv[2 * 3] += 60; /* point 3 */
    for (seed = 0; seed < 60; seed++) {
        ccal_camera e = c;
        ccal_ransac_cfg cfg;
        ccal_ransac_result res;
        int id[3], expect;
        ccal_status s;
        ref_sample(id, (uint32_t)seed, N);
        assert_true(id[0] != id[1] && id[0] != id[2] && id[1] != id[2]);
        for (i = 0; i < 3; i++) {
            assert_in_range(id[i], 0, N - 1);
        }
        expect = id[0] != 3 && id[1] != 3 && id[2] != 3;
        memset(&cfg, 0, sizeof cfg);
        cfg.seed = (uint32_t)seed;
        cfg.max_trials = 1;
        cfg.sigma_px = (ccal_real)0.5;
        s = ccal_pose_ransac(&e, &res, &ws, X, uv, N, &cfg, in, scratch);
        assert_int_equal(res.trials, 1);
        assert_status(s, expect ? CCAL_OK : CCAL_E_NO_SOLUTION);
        if (expect) {
            for (i = 0; i < N; i++) {
                assert_int_equal(in[i], i != 3);
            }
        }
        ok_count += expect;
    }
    /* 4 of 10 samples leave point 3 out: 24 of 60 expected */
    print_message("sampling: %d of 60 seeds drew the good three\n", ok_count);
    assert_in_range(ok_count, 10, 40);
}

/* The index rule's rejection: seed 84983613's first draw for 100 points is
 * below 2^32 mod 100 = 96 (found by a search over seeds with the stated
 * generator; the test checks it), so the first index comes from the next
 * draw. Among 100 points only the sample's three and one more are good (the
 * rest 40-100 px off); one trial must find exactly those four. */
static void test_ransac_sampling_rejection(void **state)
{
    enum { N = 100 };
    static ccal_real X[3 * N], uv[2 * N], scratch[5 * N];
    static unsigned char in[N];
    const uint32_t seed = 84983613u;
    ccal_camera c = base_camera(), e;
    ccal_ransac_cfg cfg;
    ccal_ransac_result res;
    test_rng rng = {77};
    uint64_t st = 0x853c49e6748fea9bULL + (uint64_t)seed;
    int id[3], good[N], i, extra;
    (void)state;
    (void)ref_pcg(&st);
    assert_true(ref_pcg(&st) < (uint32_t)(0u - 100u) % 100u); /* the first draw is rejected */
    ref_sample(id, seed, N);
    random_pose(&rng, &c);
    make_scene(&rng, &c, X, uv, N, N, 0.0, 40);
    memset(good, 0, sizeof good);
    for (i = 0; i < 3; i++) {
        good[id[i]] = 1;
    }
    for (extra = 0; good[extra]; extra++) {
    }
    good[extra] = 1;
    for (i = 0; i < N; i++) {
        if (good[i]) {
            assert_status(ccal_camera_project(&c, X + 3 * i, uv + 2 * i, NULL, NULL, NULL), CCAL_OK);
        }
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.seed = seed;
    cfg.max_trials = 1;
    cfg.sigma_px = (ccal_real)0.5;
    e = c;
    assert_status(ccal_pose_ransac(&e, &res, &ws, X, uv, N, &cfg, in, scratch), CCAL_OK);
    assert_int_equal(res.trials, 1);
    assert_int_equal(res.n_inliers, 4);
    for (i = 0; i < N; i++) {
        assert_int_equal(in[i], good[i]);
    }
    for (i = 0; i < 3; i++) {
        /* exact pixels: the pose to the rounding of a four-point fit */
        assert_true(fabs((double)(e.r[i] - c.r[i])) < TOL(1e-9, 2e-3));
        assert_true(fabs((double)(e.t[i] - c.t[i])) < TOL(1e-9, 2e-3));
    }
}

/* a radtan lens: RANSAC scores with the distorted projection */
/* EPnP's Gauss-Newton on its distance equations converges quadratically:
 * 200 random consistent systems (L uniform in [-1, 1], rho = L b(beta*)
 * for beta* in [0.5, 1.5]^4), each started 5 % off: every run keeps at
 * least one step, and after its at most 5 the betas equal beta* to the
 * rounding (the error squares each step, 5e-2 -> ~1e-3 -> ~1e-6 ->
 * ~1e-12; the bound allows the conditioning of a random 6 x 4 Jacobian,
 * up to ~1e3, times eps) -- a wrong Jacobian converges only linearly and
 * stays far above it. */
static void test_epnp_gauss_newton(void **state)
{
    test_rng rng = {8128};
    double worst = 0;
    int trial, k, i;
    (void)state;
    for (trial = 0; trial < 200; trial++) {
        ccal_real L[60], rho[6], bt[4], beta[4];
        double err = 0, nb = 0;
        for (k = 0; k < 60; k++) {
            L[k] = (ccal_real)test_range(&rng, -1, 1);
        }
        for (k = 0; k < 4; k++) {
            bt[k] = (ccal_real)test_range(&rng, 0.5, 1.5);
            beta[k] = bt[k] * (ccal_real)(1 + 0.05 * test_range(&rng, -1, 1));
        }
        for (i = 0; i < 6; i++) {
            const ccal_real *Li = L + 10 * i;
            const ccal_real b[10] = {bt[0] * bt[0], bt[0] * bt[1], bt[1] * bt[1], bt[0] * bt[2], bt[1] * bt[2],
                                     bt[2] * bt[2], bt[0] * bt[3], bt[1] * bt[3], bt[2] * bt[3], bt[3] * bt[3]};
            rho[i] = 0;
            for (k = 0; k < 10; k++) {
                rho[i] += Li[k] * b[k];
            }
        }
        assert_true(ccal_epnp_gn_(beta, L, rho) >= 1);
        for (k = 0; k < 4; k++) {
            err = fmax(err, fabs((double)(beta[k] - bt[k])));
            nb = fmax(nb, fabs((double)bt[k]));
        }
        worst = fmax(worst, err / nb);
    }
    print_message("EPnP Gauss-Newton: worst relative error after its steps %.3g\n", worst);
    assert_true(worst <= TOLK(1e3));
}

/* P3P's solution list: a pose within sqrt(eps) (1 + |t|_1) of a kept one,
 * in the sum of absolute differences, is the same solution reached from
 * another root and not added; one twice that far is; and at most
 * CCAL_P3P_MAX are kept: a fifth distinct pose is dropped and nothing is
 * written past the caller's arrays. */
static void test_p3p_solution_list(void **state)
{
    ccal_real rvec[3 * CCAL_P3P_MAX + 3], tvec[3 * CCAL_P3P_MAX + 3], rv[3], t[3];
    const double tol = sqrt(EPS) * 3; /* t = (0, 0, 2): 1 + |t|_1 = 3 */
    int k, count = 0;
    (void)state;
    for (k = 0; k < 3 * CCAL_P3P_MAX + 3; k++) {
        rvec[k] = tvec[k] = 7;
    }
    for (k = 0; k <= CCAL_P3P_MAX; k++) {
        rv[0] = (ccal_real)(0.1 * k);
        rv[1] = rv[2] = 0;
        t[0] = t[1] = 0;
        t[2] = 2;
        count = ccal_p3p_keep_(rvec, tvec, count, rv, t);
        assert_int_equal(count, k < CCAL_P3P_MAX ? k + 1 : CCAL_P3P_MAX);
    }
    for (k = 3 * CCAL_P3P_MAX; k < 3 * CCAL_P3P_MAX + 3; k++) {
        assert_true(rvec[k] == 7 && tvec[k] == 7);
    }
    assert_true(rvec[9] == (ccal_real)(0.1 * 3) && tvec[11] == 2);
    /* the same solution to the rounding, and one just apart */
    count = 1;
    rv[0] = 0;
    t[2] = 2;
    rv[1] = (ccal_real)(0.25 * tol);
    t[0] = (ccal_real)(0.25 * tol);
    assert_int_equal(ccal_p3p_keep_(rvec, tvec, count, rv, t), 1);
    rv[1] = (ccal_real)(tol);
    t[0] = (ccal_real)(tol);
    assert_int_equal(ccal_p3p_keep_(rvec, tvec, count, rv, t), 2);
    assert_true(rvec[4] == rv[1] && tvec[3] == t[0]);
}

/* EPnP's distance equations from their definition: for random kernels,
 * column choices, control points and betas, L_i b(beta) equals the squared
 * distance between the combined control points of pair i, and rho_i the
 * world pair's, to the rounding of sums of a few dozen products. */
static void test_epnp_distance_equations(void **state)
{
    static const int pa[6] = {0, 0, 0, 1, 1, 2}, pb[6] = {1, 2, 3, 2, 3, 3};
    test_rng rng = {496};
    double worst = 0;
    int trial, i, k, m;
    (void)state;
    for (trial = 0; trial < 100; trial++) {
        ccal_real V[144], cw[12], L[60], rho[6], beta[4];
        int col[4];
        for (k = 0; k < 144; k++) {
            V[k] = (ccal_real)test_range(&rng, -1, 1);
        }
        for (k = 0; k < 12; k++) {
            cw[k] = (ccal_real)test_range(&rng, -2, 2);
        }
        for (k = 0; k < 4; k++) {
            col[k] = (trial + 5 * k) % 12;
            beta[k] = (ccal_real)test_range(&rng, -1, 1);
        }
        ccal_epnp_l_(L, rho, V, col, cw);
        for (i = 0; i < 6; i++) {
            const double b0 = (double)beta[0], b1 = (double)beta[1], b2 = (double)beta[2], b3 = (double)beta[3];
            const double b[10] = {b0 * b0, b0 * b1, b1 * b1, b0 * b2, b1 * b2, b2 * b2, b0 * b3, b1 * b3, b2 * b3, b3 * b3};
            double lb = 0, d2 = 0, w2 = 0;
            for (k = 0; k < 10; k++) {
                lb += (double)L[10 * i + k] * b[k];
            }
            for (m = 0; m < 3; m++) {
                double d = 0;
                for (k = 0; k < 4; k++) {
                    d += (double)beta[k] * ((double)V[12 * (3 * pa[i] + m) + col[k]] -
                                            (double)V[12 * (3 * pb[i] + m) + col[k]]);
                }
                d2 += d * d;
                {
                    const double w = (double)cw[3 * pa[i] + m] - (double)cw[3 * pb[i] + m];
                    w2 += w * w;
                }
            }
            /* both sides are at most 4 x 4 x 4 x (2 x 1)^2 = 256 in size */
            worst = fmax(worst, fabs(lb - d2) / 256);
            assert_true(fabs((double)rho[i] - w2) <= TOLK(8) * 48);
        }
    }
    print_message("EPnP distance equations: worst |L b - d^2| / 256 = %.3g\n", worst);
    assert_true(worst <= TOLK(64));
}

static void test_ransac_lens(void **state)
{
    enum { N = 30 };
    ccal_real X[3 * N], uv[2 * N], scratch[5 * N];
    unsigned char in[N];
    ccal_camera c = base_camera(), e;
    ccal_ransac_result res;
    test_rng rng = {99};
    int i, k;
    (void)state;
    c.lens.model = CCAL_LENS_RADTAN;
    c.lens.k[0] = (ccal_real)-0.25; /* with k2 = 0 it folds at r = 1.15 (distorted 0.77) */
    c.lens.k[2] = (ccal_real)0.001;
    c.lens.k[3] = (ccal_real)-0.0005;
    random_pose(&rng, &c);
    make_scene(&rng, &c, X, uv, N, 6, 0.0, 20);
    /* point 0 behind the camera at every pose near the truth, point 1's
     * pixel beyond the lens's valid radius (cannot be undistorted) */
    {
        ccal_real R[9], y[3];
        assert_status(ccal_rodrigues(R, NULL, c.r), CCAL_OK);
        for (k = 0; k < 3; k++) { /* X0 = R^T ((0, 0, -3) - t) */
            y[k] = (k == 2 ? (ccal_real)-3 : 0) - c.t[k];
        }
        for (k = 0; k < 3; k++) {
            X[k] = R[k] * y[0] + R[3 + k] * y[1] + R[6 + k] * y[2];
        }
        uv[2] = (ccal_real)-20000;
        uv[3] = (ccal_real)-20000;
    }
    e = c;
    memset(e.r, 0, sizeof e.r);
    assert_status(ccal_pose_ransac(&e, &res, &ws, X, uv, N, NULL, in, scratch), CCAL_OK);
    for (i = 0; i < N; i++) {
        assert_int_equal(in[i], i >= 6);
    }
    for (k = 0; k < 3; k++) {
        assert_near((double)e.r[k], (double)c.r[k], TOL(1e-9, 2e-3));
        assert_near((double)e.t[k], (double)c.t[k], TOL(1e-8, 2e-2));
    }
    assert_true((double)res.rms_px < TOL(1e-6, 1e-2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p3p_random),
        cmocka_unit_test(test_p3p_small_far),
        cmocka_unit_test(test_p3p_symmetric),
        cmocka_unit_test(test_p3p_degenerate),
        cmocka_unit_test(test_pose_p3p_lens),
        cmocka_unit_test(test_ransac_outliers_montecarlo),
        cmocka_unit_test(test_ransac_single_outlier),
        cmocka_unit_test(test_ransac_repeatable_and_bad_input),
        cmocka_unit_test(test_pose_planar),
        cmocka_unit_test(test_pose_epnp),
        cmocka_unit_test(test_ransac_sampling),
        cmocka_unit_test(test_ransac_sampling_rejection),
        cmocka_unit_test(test_ransac_lens),
        cmocka_unit_test(test_epnp_gauss_newton),
        cmocka_unit_test(test_p3p_solution_list),
        cmocka_unit_test(test_epnp_distance_equations),
    };
    return cmocka_run_group_tests_name("pnp", tests, NULL, NULL);
}
