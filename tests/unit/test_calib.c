/* SPDX-License-Identifier: MIT */
/* Multi-view calibration on rendered chessboard views of a known camera:
 * the homography and Zhang's closed form exact on exact data, the joint
 * fit exact with a lens, its reported sigma against a Monte Carlo, a view
 * with a wrong corner order flagged, the ray error against finite
 * differences, and the statuses of bad input. */
#include <string.h>

#include "test_util.h"
#include "ccal/calib.h"
#include "ccal/geom.h"

enum { COLS = 9, ROWS = 6, NPT = COLS * ROWS, MAXV = 12 };

static ccal_calib_ws ws;
static ccal_real Xb[3 * NPT];
static ccal_real UV[MAXV][2 * NPT];
static ccal_calib_view views[MAXV];
static ccal_real poses_true[MAXV][6];

static ccal_camera truth_camera(int lens)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)322.5;
    c.cv = (ccal_real)236.25;
    c.f = (ccal_real)610.0;
    c.p = (ccal_real)1.015;
    c.width = 640;
    c.height = 480;
    if (lens) {
        c.lens.model = CCAL_LENS_RADTAN;
        c.lens.k[0] = (ccal_real)-0.21;
        c.lens.k[1] = (ccal_real)0.09;
        c.lens.k[2] = (ccal_real)0.0012;
        c.lens.k[3] = (ccal_real)-0.0007;
        c.lens.k[4] = (ccal_real)0.0;
    }
    return c;
}

/* the board: 9 x 6 inner corners 30 mm apart, centred at (120, 75) mm */
static void make_board(void)
{
    int i;
    for (i = 0; i < NPT; i++) {
        Xb[3 * i] = (ccal_real)(0.03 * (i % COLS));
        Xb[3 * i + 1] = (ccal_real)(0.03 * (i / COLS));
        Xb[3 * i + 2] = 0;
    }
}

/* nv views of the board (tilted up to 0.6 rad, 0.45-0.7 m away), every
 * corner inside the image; pixels with Gaussian noise sigma */
static void make_views(test_rng *rng, const ccal_camera *c, int nv, double sigma)
{
    int v, i, k;
    make_board();
    for (v = 0; v < nv; v++) {
        for (;;) {
            ccal_camera e = *c;
            ccal_real R[9], d[3];
            int ok = 1;
            e.r[0] = (ccal_real)(test_range(rng, 0.25, 0.6) * (v % 2 ? 1 : -1));
            e.r[1] = (ccal_real)(test_range(rng, 0.25, 0.6) * (v % 4 < 2 ? 1 : -1));
            e.r[2] = (ccal_real)test_range(rng, -0.3, 0.3);
            assert_status(ccal_rodrigues(R, NULL, e.r), CCAL_OK);
            d[0] = (ccal_real)test_range(rng, -0.05, 0.05);
            d[1] = (ccal_real)test_range(rng, -0.04, 0.04);
            d[2] = (ccal_real)test_range(rng, 0.45, 0.7);
            for (k = 0; k < 3; k++) { /* the board's centre at d */
                e.t[k] = d[k] - (R[3 * k] * (ccal_real)0.12 + R[3 * k + 1] * (ccal_real)0.075);
            }
            for (i = 0; i < NPT && ok; i++) {
                ccal_real uv[2];
                ok = ccal_camera_project(&e, Xb + 3 * i, uv, NULL, NULL, NULL) == CCAL_OK && uv[0] > 5 &&
                     uv[0] < 634 && uv[1] > 5 && uv[1] < 474;
                UV[v][2 * i] = uv[0] + (ccal_real)(sigma * test_gauss(rng));
                UV[v][2 * i + 1] = uv[1] + (ccal_real)(sigma * test_gauss(rng));
            }
            if (ok) {
                memcpy(poses_true[v], e.r, 3 * sizeof(ccal_real));
                memcpy(poses_true[v] + 3, e.t, 3 * sizeof(ccal_real));
                break;
            }
        }
        views[v].X = Xb;
        views[v].uv = UV[v];
        views[v].n = NPT;
    }
}

/* homography of a view from its true pose: K [r1 r2 t] (pinhole) */
static void true_h(double H[9], const ccal_camera *c, int v)
{
    ccal_real R[9];
    double K[9] = {0}, M[9];
    int i, j, k;
    assert_status(ccal_rodrigues(R, NULL, poses_true[v]), CCAL_OK);
    K[0] = (double)c->f;
    K[2] = (double)c->cu;
    K[4] = (double)(c->f * c->p);
    K[5] = (double)c->cv;
    K[8] = 1;
    for (i = 0; i < 3; i++) {
        M[3 * i] = (double)R[3 * i];
        M[3 * i + 1] = (double)R[3 * i + 1];
        M[3 * i + 2] = (double)poses_true[v][3 + i];
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            H[3 * i + j] = 0;
            for (k = 0; k < 3; k++) {
                H[3 * i + j] += K[3 * i + k] * M[3 * k + j];
            }
        }
    }
    for (i = 0; i < 9; i++) {
        H[i] /= H[8];
    }
}

static void test_homography_exact(void **state)
{
    ccal_camera c = truth_camera(0);
    test_rng rng = {11};
    int v, k;
    (void)state;
    make_views(&rng, &c, 6, 0.0);
    for (v = 0; v < 6; v++) {
        ccal_real H[9];
        double Ht[9];
        assert_status(ccal_homography(H, Xb, UV[v], NPT), CCAL_OK);
        true_h(Ht, &c, v);
        for (k = 0; k < 9; k++) {
            /* the pixels' rounding through a normalised system (seen 44
             * EPS relative in both precisions) */
            assert_near_rel((double)H[k], Ht[k], TOLK(500));
        }
    }
    {
        ccal_real H[9], Xl[3 * 6], uvl[2 * 6];
        for (k = 0; k < 6; k++) { /* collinear target points */
            Xl[3 * k] = (ccal_real)k;
            Xl[3 * k + 1] = (ccal_real)(2 * k);
            Xl[3 * k + 2] = 0;
            uvl[2 * k] = (ccal_real)(10 * k + 3);
            uvl[2 * k + 1] = (ccal_real)(5 * k + 1);
        }
        assert_status(ccal_homography(H, Xl, uvl, 6), CCAL_E_DEGENERATE);
        /* distinct target points seen at one pixel */
        {
            ccal_real uv1[2 * 6];
            for (k = 0; k < 6; k++) {
                uv1[2 * k] = (ccal_real)100;
                uv1[2 * k + 1] = (ccal_real)50;
            }
            assert_status(ccal_homography(H, Xb, uv1, 6), CCAL_E_DEGENERATE);
        }
        assert_status(ccal_homography(H, Xl, uvl, 3), CCAL_E_INVALID);
        assert_status(ccal_homography(NULL, Xl, uvl, 6), CCAL_E_INVALID);
        uvl[3] = (ccal_real)NAN;
        assert_status(ccal_homography(H, Xl, uvl, 6), CCAL_E_INVALID);
    }
}

static void test_zhang_exact(void **state)
{
    ccal_camera c = truth_camera(0), e;
    ccal_real H[9 * 6];
    test_rng rng = {12};
    int v;
    (void)state;
    make_views(&rng, &c, 6, 0.0);
    for (v = 0; v < 6; v++) {
        assert_status(ccal_homography(H + 9 * v, Xb, UV[v], NPT), CCAL_OK);
    }
    memset(&e, 0, sizeof e);
    assert_status(ccal_calib_zhang(&e, H, 6, 640, 480), CCAL_OK);
    /* the closed form is exact on exact homographies (seen 13 EPS
     * relative in both precisions) */
    assert_near_rel((double)e.f, (double)c.f, TOLK(200));
    assert_near_rel((double)e.p, (double)c.p, TOLK(200));
    assert_near_rel((double)e.cu, (double)c.cu, TOLK(200));
    assert_near_rel((double)e.cv, (double)c.cv, TOLK(200));
    /* three views of one orientation (parallel planes): B is not fixed */
    {
        ccal_real Hp[27];
        int k;
        for (v = 0; v < 3; v++) {
            memcpy(Hp + 9 * v, H, 9 * sizeof(ccal_real));
            for (k = 0; k < 3; k++) { /* another translation: columns 3 move */
                Hp[9 * v + 3 * k + 2] += (ccal_real)(v * 0.1) * H[3 * k];
            }
        }
        assert_status(ccal_calib_zhang(&e, Hp, 3, 640, 480), CCAL_E_DEGENERATE);
    }
    assert_status(ccal_calib_zhang(&e, H, 2, 640, 480), CCAL_E_INVALID);
    assert_status(ccal_calib_zhang(&e, H, 6, 0, 480), CCAL_E_INVALID);
    assert_status(ccal_calib_zhang(NULL, H, 6, 640, 480), CCAL_E_INVALID);
}

/* the fit of exact pixels against the truth, bounds about 10 times the
 * worst seen: the intrinsics relative (8.9e-16 double, 6.3e-5 float), the
 * lens coefficients absolute (1.6e-13 and 7.8e-4: k3 is the worst
 * conditioned, its column nearly that of k1 and k2 over a board that does
 * not reach the image corners), the poses (6.7e-16 and 3.2e-5). Float
 * stops where its cost no longer resolves a step (the minimum's flatness
 * times eps), hence its share far above its eps */
static void check_truth(const ccal_camera *e, const ccal_camera *c, const ccal_real *poses, int nv)
{
    int k, v;
    assert_near_rel((double)e->f / (double)c->f, 1.0, TOL(1e-14, 5e-4));
    assert_near_rel((double)e->p / (double)c->p, 1.0, TOL(1e-14, 5e-4));
    assert_near_rel((double)e->cu / (double)c->cu, 1.0, TOL(1e-14, 5e-4));
    assert_near_rel((double)e->cv / (double)c->cv, 1.0, TOL(1e-14, 5e-4));
    for (k = 0; k < CCAL_LENS_NK; k++) {
        assert_near((double)e->lens.k[k], (double)c->lens.k[k], TOL(2e-12, 8e-3));
    }
    for (v = 0; v < nv; v++) {
        for (k = 0; k < 6; k++) {
            assert_near((double)poses[6 * v + k], (double)poses_true[v][k], TOL(1e-14, 3e-4));
        }
    }
}

/* exact data through a radtan lens: the truth comes back */
static void test_calibrate_exact(void **state)
{
    ccal_camera c = truth_camera(1), e;
    ccal_real poses[6 * 8];
    ccal_calib_result res;
    test_rng rng = {13};
    (void)state;
    make_views(&rng, &c, 8, 0.0);
    memset(&e, 0, sizeof e);
    e.width = 640;
    e.height = 480;
    e.lens.model = CCAL_LENS_RADTAN;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 8, NULL), CCAL_OK);
    print_message("exact: start %d, %d iterations, rms %.3g px\n", res.start, res.iterations, (double)res.rms_px);
    assert_int_equal(res.nobs, 8 * NPT);
    assert_int_equal(res.nfree, 9 + 48);
    assert_int_equal(res.dof, 2 * 8 * NPT - 57);
    /* seen 4.5e-14 and 1.9e-4 px */
    assert_true((double)res.rms_px < TOL(5e-13, 2e-3));
    check_truth(&e, &c, poses, 8);
    assert_status(res.status, CCAL_OK);
    assert_true(res.iterations >= 1 && res.iterations <= 100);
    /* the pose of view 0 is cam's */
    assert_true(memcmp(e.r, poses, sizeof e.r) == 0 && memcmp(e.t, poses + 3, sizeof e.t) == 0);
    /* a fixed k3 (OpenCV's CALIB_FIX_K3) stays 0 and the rest still fit */
    {
        ccal_calib_cfg cfg;
        memset(&cfg, 0, sizeof cfg);
        cfg.free_mask = CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P | CCAL_P_DIST4;
        memset(&e, 0, sizeof e);
        e.width = 640;
        e.height = 480;
        e.lens.model = CCAL_LENS_RADTAN;
        assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 8, &cfg), CCAL_OK);
        assert_true(e.lens.k[4] == 0);
        assert_int_equal(res.nfree, 8 + 48);
        assert_true(res.sigma[8] == 0 && res.cov[CCAL_CALIB_NINTR * 8 + 8] == 0);
        check_truth(&e, &c, poses, 8);
    }
}

/* Monte Carlo: 1000 noisy renderings (sigma 0.3 px) of 10 views (200
 * where each costs far more: TEST_MC_RUNS, tests/meson.build); the spread
 * of each estimate against the sigma reported (root mean square over the
 * runs) within 3 % plus 3 standard errors -- 9.7 % for 1000 runs, 18 % for
 * 200 -- and the noise estimate sigma2 against 0.3^2. With R runs an
 * estimated standard deviation has a relative standard error of
 * 1/sqrt(2R), 2.2 % for 1000; the linearisation adds a few per cent
 * (seen: ratios 0.976 .. 1.047 over 1000 runs; the same draws on every
 * target). */
static void test_calibrate_montecarlo(void **state)
{
    enum { RUNS = TEST_MC_RUNS(1000), NV = 10 };
    const double sigma = 0.3;
    ccal_camera c = truth_camera(1);
    double sum[9] = {0}, sq[9] = {0}, rep[9] = {0}, s2 = 0;
    test_rng rng = {14};
    int run, k, flagged = 0;
    (void)state;
    for (run = 0; run < RUNS; run++) {
        ccal_camera e;
        ccal_real poses[6 * NV];
        ccal_calib_result res;
        double x[9];
        make_views(&rng, &c, NV, sigma);
        /* the views change per run: the truth's sigma differs a little
         * between runs; the mean reported sigma is compared */
        memset(&e, 0, sizeof e);
        e.width = 640;
        e.height = 480;
        e.lens.model = CCAL_LENS_RADTAN;
        assert_status(ccal_calibrate(&e, poses, &res, &ws, views, NV, NULL), CCAL_OK);
        x[0] = (double)e.cu - (double)c.cu;
        x[1] = (double)e.cv - (double)c.cv;
        x[2] = (double)e.f - (double)c.f;
        x[3] = (double)e.p - (double)c.p;
        for (k = 0; k < 5; k++) {
            x[4 + k] = (double)e.lens.k[k] - (double)c.lens.k[k];
        }
        for (k = 0; k < 9; k++) {
            sum[k] += x[k];
            sq[k] += x[k] * x[k];
            rep[k] += (double)res.sigma[k] * (double)res.sigma[k];
        }
        s2 += (double)res.sigma2;
        for (k = 0; k < NV; k++) {
            flagged += res.view_flag[k];
        }
    }
    for (k = 0; k < 9; k++) {
        const double mc = sqrt(sq[k] / RUNS), r = sqrt(rep[k] / RUNS), bias = sum[k] / RUNS;
        print_message("param %d: Monte Carlo sigma %.4g, reported %.4g (ratio %.3f), bias %.3g\n", k, mc, r, mc / r,
                      bias);
        assert_near(mc / r, 1, 0.03 + 3 / sqrt(2.0 * RUNS));
        /* unbiased to within 3 standard errors of the mean (plus the
         * second-order bias, a few per cent of sigma) */
        assert_true(fabs(bias) < 3.5 * mc / sqrt((double)RUNS));
    }
    print_message("sigma2 mean %.5f (noise %.5f); %d of %d views flagged\n", s2 / RUNS, sigma * sigma, flagged,
                  RUNS * NV);
    /* sigma2 is unbiased: its mean within 1 % (sd of one run's estimate
     * sqrt(2 / dof) ~ 4.4 %, of the mean 0.14 % over 1000 runs, 0.31 %
     * over 200) */
    assert_near(s2 / RUNS, sigma * sigma, 0.01 * sigma * sigma);
    /* good views are flagged at rate alpha = 1e-3 (10000 views: 10
     * expected, Poisson, and 25 or more has probability 1e-4; 2000 views:
     * 2, and 10 or more 5e-5) */
    assert_true(flagged < (RUNS >= 1000 ? 25 : 10));
}

/* one view with two rows of corners swapped is flagged, the others not */
static void test_calibrate_bad_view(void **state)
{
    enum { NV = 8 };
    ccal_camera c = truth_camera(1), e;
    ccal_real poses[6 * NV];
    ccal_calib_result res;
    test_rng rng = {15};
    int i, v;
    (void)state;
    make_views(&rng, &c, NV, 0.2);
    for (i = 0; i < 2 * COLS; i++) { /* view 5: rows 2 and 3 swapped */
        ccal_real t = UV[5][2 * 2 * COLS + i];
        UV[5][2 * 2 * COLS + i] = UV[5][2 * 3 * COLS + i];
        UV[5][2 * 3 * COLS + i] = t;
    }
    memset(&e, 0, sizeof e);
    e.width = 640;
    e.height = 480;
    e.lens.model = CCAL_LENS_RADTAN;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, NV, NULL), CCAL_OK);
    for (v = 0; v < NV; v++) {
        print_message("view %d: rms %.3f px, p %.3g\n", v, (double)res.view_rms[v], (double)res.view_p[v]);
        assert_int_equal(res.view_flag[v], v == 5);
    }
    assert_true(res.view_rms[5] > 5 * res.view_rms[0]);
}

/* the ray's direction error against central differences of the ray
 * through ccal_camera_normalise, under a covariance of the nine */
static void test_ray_sigma(void **state)
{
    ccal_camera c = truth_camera(1);
    ccal_real C[CCAL_CALIB_NINTR * CCAL_CALIB_NINTR];
    static const double sd[9] = {0.4, 0.35, 0.8, 4e-4, 2e-3, 5e-3, 1e-4, 1e-4, 8e-3};
    static const ccal_real pix[4][2] = {{322, 236}, {10, 12}, {630, 470}, {100, 400}};
    int a, b, q;
    (void)state;
    memset(C, 0, sizeof C);
    for (a = 0; a < 9; a++) {
        for (b = 0; b < 9; b++) { /* correlation 0.3 between neighbours */
            const double r = a == b ? 1.0 : (abs(a - b) == 1 ? 0.3 : 0.0);
            C[CCAL_CALIB_NINTR * a + b] = (ccal_real)(r * sd[a] * sd[b]);
        }
    }
    for (q = 0; q < 4; q++) {
        double J[3][9], var = 0;
        ccal_real s;
        for (a = 0; a < 9; a++) {
            double d[2][3];
            int sg, k;
            const double h = TOL(1e-5, 3e-2) * sd[a] * 10;
            for (sg = 0; sg < 2; sg++) {
                ccal_camera e = c;
                ccal_camera_prep prep;
                ccal_real xn[2];
                double n;
                ccal_real *par = a == 0 ? &e.cu : a == 1 ? &e.cv : a == 2 ? &e.f : a == 3 ? &e.p : &e.lens.k[a - 4];
                *par += (ccal_real)(sg ? h : -h);
                assert_status(ccal_camera_prepare(&prep, &e), CCAL_OK);
                assert_status(ccal_camera_normalise(&prep, pix[q], xn, 50, NULL), CCAL_OK);
                n = sqrt((double)xn[0] * (double)xn[0] + (double)xn[1] * (double)xn[1] + 1.0);
                d[sg][0] = (double)xn[0] / n;
                d[sg][1] = (double)xn[1] / n;
                d[sg][2] = 1.0 / n;
            }
            for (k = 0; k < 3; k++) {
                J[k][a] = (d[1][k] - d[0][k]) / (2 * h);
            }
        }
        for (a = 0; a < 9; a++) {
            for (b = 0; b < 9; b++) {
                var += (J[0][a] * J[0][b] + J[1][a] * J[1][b] + J[2][a] * J[2][b]) *
                       (double)C[CCAL_CALIB_NINTR * a + b];
            }
        }
        assert_status(ccal_calib_ray_sigma(&s, &c, C, pix[q]), CCAL_OK);
        print_message("pixel (%g, %g): ray sigma %.4g mrad, finite differences %.4g\n", (double)pix[q][0],
                      (double)pix[q][1], 1e3 * (double)s, 1e3 * sqrt(var));
        /* central differences: double's steps of 1e-4 sigma leave
         * truncation and rounding of 4.8e-13 (seen), float's 0.3 sigma
         * 2.2e-7 (its rounding averaged by the large step); 10 times */
        assert_near_rel((double)s, sqrt(var), TOL(5e-12, 2e-6));
    }
    {
        ccal_real s;
        C[0] = -1;
        assert_status(ccal_calib_ray_sigma(&s, &c, C, pix[0]), CCAL_E_INVALID);
        C[0] = 0;
        assert_status(ccal_calib_ray_sigma(NULL, &c, C, pix[0]), CCAL_E_INVALID);
    }
}

/* The stopping rules: an ftol no step can meet still ends at the minimum
 * (the rounding test of a rejected step) with OK and the same estimate;
 * the start from a guess (use_guess) and its failure on a view of
 * collinear points; the degrees of freedom at their bound (3 views of the
 * board's 4 outer corners: 24 observations for 23 parameters fit, 24 do
 * not). */
static void test_calibrate_stopping(void **state)
{
    enum { NV = 8 };
    ccal_camera c = truth_camera(1), e, ref;
    ccal_real poses[6 * NV], pref[6 * NV];
    ccal_calib_result res, rref;
    ccal_calib_cfg cfg;
    test_rng rng = {17};
    int k, it_ref;
    (void)state;
    make_views(&rng, &c, NV, 0.3);
    memset(&ref, 0, sizeof ref);
    ref.width = 640;
    ref.height = 480;
    ref.lens.model = CCAL_LENS_RADTAN;
    assert_status(ccal_calibrate(&ref, pref, &rref, &ws, views, NV, NULL), CCAL_OK);
    it_ref = rref.iterations;
    memset(&cfg, 0, sizeof cfg);
    cfg.ftol = (ccal_real)1e-30;
    e = ref;
    memset(&e.lens.k, 0, sizeof e.lens.k);
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, NV, &cfg), CCAL_OK);
    print_message("stopping: %d iterations with the default ftol, %d with 1e-30\n", it_ref, res.iterations);
    assert_true(res.iterations < 60);
    /* the same minimum: the default stop leaves a cost excess of at most
     * about ftol cost = ftol dof sigma^2, i.e. each parameter within
     * sqrt(ftol dof) of its sigma (2.8e-5 double, 0.028 float; seen 4e-6
     * in double); twice that */
    {
        const double b = 2 * sqrt(TOL(1e-12, 1e-6) * rref.dof);
        assert_near((double)e.f, (double)ref.f, b * (double)rref.sigma[2]);
        assert_near((double)e.cu, (double)ref.cu, b * (double)rref.sigma[0]);
        assert_near((double)e.lens.k[0], (double)ref.lens.k[0], b * (double)rref.sigma[4]);
    }
    /* from a guess: the estimate again, in fewer steps */
    memset(&cfg, 0, sizeof cfg);
    cfg.use_guess = 1;
    e = ref;
    e.f += 5;
    e.cu -= 3;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, NV, &cfg), CCAL_OK);
    assert_int_equal(res.start, 2);
    assert_near((double)e.f, (double)ref.f, 2 * sqrt(TOL(1e-12, 1e-6) * rref.dof) * (double)rref.sigma[2]);
    /* ... but a view of one row of corners has no pose */
    views[4].uv = UV[4] + 2 * COLS;
    views[4].X = Xb + 3 * COLS;
    views[4].n = COLS; /* row 1 only: nine collinear points */
    e = ref;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, NV, &cfg), CCAL_E_DEGENERATE);
    assert_status(res.status, CCAL_E_DEGENERATE);
    /* the degrees of freedom at their bound */
    {
        static const int corner[4] = {0, COLS - 1, NPT - COLS, NPT - 1};
        static ccal_real X4[3][12], uv4[3][8];
        ccal_calib_view v4[3];
        int v, q;
        for (v = 0; v < 3; v++) {
            for (q = 0; q < 4; q++) {
                memcpy(X4[v] + 3 * q, Xb + 3 * corner[q], 3 * sizeof(ccal_real));
                memcpy(uv4[v] + 2 * q, UV[v] + 2 * corner[q], 2 * sizeof(ccal_real));
            }
            v4[v].X = X4[v];
            v4[v].uv = uv4[v];
            v4[v].n = 4;
        }
        memset(&cfg, 0, sizeof cfg);
        cfg.free_mask = CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P | CCAL_P_K(0);
        e = ref;
        k = (int)ccal_calibrate(&e, poses, &res, &ws, v4, 3, &cfg);
        assert_int_equal(res.dof, 1);
        assert_true(k != (int)CCAL_E_DEGENERATE && k != (int)CCAL_E_INVALID);
        cfg.free_mask |= CCAL_P_K(1);
        assert_status(ccal_calibrate(&e, poses, &res, &ws, v4, 3, &cfg), CCAL_E_DEGENERATE);
        assert_int_equal(res.dof, 0);
    }
}

static void test_calibrate_bad_input(void **state)
{
    ccal_camera c = truth_camera(1), e;
    ccal_real poses[6 * MAXV];
    ccal_calib_result res;
    ccal_calib_cfg cfg;
    test_rng rng = {16};
    int v;
    (void)state;
    make_views(&rng, &c, 6, 0.2);
    memset(&e, 0, sizeof e);
    e.width = 640;
    e.height = 480;
    e.lens.model = CCAL_LENS_RADTAN;
    memset(&cfg, 0, sizeof cfg);
    /* fewer than three views */
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 2, NULL), CCAL_E_INVALID);
    assert_status(res.status, CCAL_E_INVALID);
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, CCAL_MAX_VIEWS + 1, NULL), CCAL_E_INVALID);
    assert_status(ccal_calibrate(NULL, poses, &res, &ws, views, 6, NULL), CCAL_E_INVALID);
    assert_status(ccal_calibrate(&e, poses, NULL, &ws, views, 6, NULL), CCAL_E_INVALID);
    /* no image size */
    e.width = 0;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, NULL), CCAL_E_INVALID);
    e.width = 640;
    /* a lens bit the model lacks (k4 of the rational model on radtan) */
    cfg.free_mask = CCAL_P_F | CCAL_P_K(5);
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, &cfg), CCAL_E_INVALID);
    cfg.free_mask = CCAL_P_F | CCAL_P_R;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, &cfg), CCAL_E_INVALID);
    cfg.free_mask = 0;
    cfg.alpha = 1;
    assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, &cfg), CCAL_E_INVALID);
    cfg.alpha = 0;
    /* a target point off the plane, a view of three points, a NaN */
    {
        ccal_real Xo[3 * NPT];
        memcpy(Xo, Xb, sizeof Xo);
        Xo[3 * 7 + 2] = (ccal_real)0.01;
        views[2].X = Xo;
        assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, NULL), CCAL_E_INVALID);
        views[2].X = Xb;
        views[2].n = 3;
        assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, NULL), CCAL_E_INVALID);
        views[2].n = NPT;
        UV[3][5] = (ccal_real)NAN;
        assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, NULL), CCAL_E_INVALID);
    }
    /* every view of one orientation (the board moved, not turned): the
     * joint fit's J^T J is singular */
    make_views(&rng, &c, 6, 0.2);
    {
        ccal_camera p = c;
        for (v = 0; v < 6; v++) {
            int i;
            memcpy(p.r, poses_true[0], 3 * sizeof(ccal_real));
            memcpy(p.t, poses_true[0] + 3, 3 * sizeof(ccal_real));
            p.t[0] += (ccal_real)(0.01 * v);
            p.t[2] += (ccal_real)(0.02 * v);
            for (i = 0; i < NPT; i++) {
                assert_status(ccal_camera_project(&p, Xb + 3 * i, UV[v] + 2 * i, NULL, NULL, NULL), CCAL_OK);
                UV[v][2 * i] += (ccal_real)(0.2 * test_gauss(&rng));
                UV[v][2 * i + 1] += (ccal_real)(0.2 * test_gauss(&rng));
            }
        }
        assert_status(ccal_calibrate(&e, poses, &res, &ws, views, 6, NULL), CCAL_E_DEGENERATE);
        assert_status(res.status, CCAL_E_DEGENERATE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_homography_exact),
        cmocka_unit_test(test_zhang_exact),
        cmocka_unit_test(test_calibrate_exact),
        cmocka_unit_test(test_calibrate_montecarlo),
        cmocka_unit_test(test_calibrate_bad_view),
        cmocka_unit_test(test_ray_sigma),
        cmocka_unit_test(test_calibrate_stopping),
        cmocka_unit_test(test_calibrate_bad_input),
    };
    return cmocka_run_group_tests_name("calib", tests, NULL, NULL);
}
