/* SPDX-License-Identifier: MIT */
/* Several cameras from known and unknown points (Kaneko & Ikemoto 2002):
 * the worked example of Tables 1-2, a well-conditioned variant, counts,
 * Jacobians, status paths. */
#include <string.h>

#include "test_util.h"
#include "ccal/kaneko.h"
#include "ccal/dlt.h"
#include "kaneko_fixture.h"

static ccal_kaneko_ws ws;

/* Table 1: the paper's DFP estimates (6-digit data) */
static const double paper_cams[2][7] = {
    {1.46738, 9.80246, 1.79521, -3.11091, -0.12730, 0.08076, 796.120},
    {5.64067, 9.46842, 1.72732, 2.46142, -0.12156, 0.02166, 734.865},
};
static const char *pname[7] = {"Ox", "Oy", "Oz", "theta", "phi", "alpha", "B"};

static void test_feasibility_counts(void **state)
{
    ccal_kaneko_count c;
    (void)state;
    assert_status(ccal_kaneko_feasible(&c, 3, 2, 2), CCAL_OK); /* the example: 20 / 20 */
    assert_int_equal(c.equations, 20);
    assert_int_equal(c.unknowns, 20);
    assert_true(c.feasible);
    assert_status(ccal_kaneko_feasible(&c, 3, 0, 1), CCAL_OK); /* m = 0 needs n >= 4 */
    assert_false(c.feasible);
    assert_int_equal(c.more_known, 1);
    assert_int_equal(c.more_cameras, -1); /* 2n - 7 < 0: more cameras never help */
    assert_status(ccal_kaneko_feasible(&c, 4, 0, 3), CCAL_OK);
    assert_true(c.feasible);
    assert_status(ccal_kaneko_feasible(&c, 0, 13, 2), CCAL_OK); /* n = 0, k = 2 needs m >= 14 */
    assert_false(c.feasible);
    assert_int_equal(c.more_unknown, 1);
    assert_status(ccal_kaneko_feasible(&c, 0, 14, 2), CCAL_OK);
    assert_true(c.feasible);
    assert_int_equal(c.equations, 56);
    assert_status(ccal_kaneko_feasible(&c, 0, 3, 1), CCAL_OK);
    assert_int_equal(c.more_unknown, -1); /* one camera: 2k - 3 < 0 */
    assert_status(ccal_kaneko_feasible(&c, -1, 0, 1), CCAL_E_INVALID);
    assert_status(ccal_kaneko_feasible(&c, 1, 0, 0), CCAL_E_INVALID);
}

static void test_projection_and_jacobians(void **state)
{
    ccal_kaneko_camera c;
    ccal_camera cam;
    ccal_real p[3] = {(ccal_real)2.06250, (ccal_real)5.75781, (ccal_real)0.96875}, uv[2], uv2[2];
    ccal_real Jc[14], Jp[6];
    int k, r;
    memset(&cam, 0, sizeof cam);
    (void)state;
    kx_truth_camera(&c, 0);
    assert_status(ccal_kaneko_project(&c, (ccal_real)255.5, p, uv, Jc, Jp), CCAL_OK);
    /* equals the canonical adapter's projection and Table 2 */
    ccal_camera_from_kaneko(&cam, &c, (ccal_real)255.5);
    ccal_camera_project(&cam, p, uv2, NULL, NULL, NULL);
    assert_near_rel(uv[0], uv2[0], TOLK(200));
    assert_near_rel(uv[1], uv2[1], TOLK(100));
    assert_near(uv[0], 168.188, TOLP(1e-3, 10000));
    for (k = 0; k < 7; k++) {
        ccal_kaneko_camera a = c, b = c;
        ccal_real ua[2], ub[2];
        ccal_real *pa[7] = {&a.O[0], &a.O[1], &a.O[2], &a.theta, &a.phi, &a.alpha, &a.B};
        ccal_real *pb[7] = {&b.O[0], &b.O[1], &b.O[2], &b.theta, &b.phi, &b.alpha, &b.B};
        const double h = TOL(1e-6, 1e-3) * (k == 6 ? 100 : 1); /* ~EPS^(1/3): FD_TOL */
        *pa[k] += (ccal_real)h;
        *pb[k] -= (ccal_real)h;
        ccal_kaneko_project(&a, (ccal_real)255.5, p, ua, NULL, NULL);
        ccal_kaneko_project(&b, (ccal_real)255.5, p, ub, NULL, NULL);
        for (r = 0; r < 2; r++) {
            double fd = ((double)ua[r] - (double)ub[r]) / (2 * h);
            assert_near(Jc[7 * r + k], fd, FD_TOL(h, 1024, k == 6 ? 0 : 1024)); /* B: linear */
        }
    }
    for (k = 0; k < 3; k++) {
        ccal_real pa[3], pb[3], ua[2], ub[2];
        const double h = TOL(1e-6, 1e-3); /* ~EPS^(1/3): FD_TOL */
        memcpy(pa, p, sizeof pa);
        memcpy(pb, p, sizeof pb);
        pa[k] += (ccal_real)h;
        pb[k] -= (ccal_real)h;
        ccal_kaneko_project(&c, (ccal_real)255.5, pa, ua, NULL, NULL);
        ccal_kaneko_project(&c, (ccal_real)255.5, pb, ub, NULL, NULL);
        for (r = 0; r < 2; r++) {
            double fd = ((double)ua[r] - (double)ub[r]) / (2 * h);
            assert_near(Jp[3 * r + k], fd, FD_TOL(h, 1024, 1024));
        }
    }
    /* behind the camera */
    p[1] = (ccal_real)20;
    assert_status(ccal_kaneko_project(&c, (ccal_real)255.5, p, uv, NULL, NULL), CCAL_E_BEHIND);
    c.B = 0;
    assert_status(ccal_kaneko_project(&c, (ccal_real)255.5, p, uv, NULL, NULL), CCAL_E_INVALID);
}

static void test_table2_six_digit_exact_root(void **state)
{
    kx e;
    ccal_kaneko_result r;
    ccal_real cc[196], cp[18], s2;
    const double sigma = 0.001 / sqrt(12.0); /* rounding of the 6-digit values */
    int j, k, i;
    (void)state;
    kx_init(&e, 0);
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_OK);
#if CCAL_REAL_IS_FLOAT
    /* float resolves a board value to 2.4e-5 px, and with rcond ~3e-7 the
     * root itself is only fixed to the level of that rounding: the residual
     * ends near the 6-digit data's own rounding noise (20 sigma^2 = 1.7e-6
     * px^2; measured 1.1e-6 on x86-64, 2.4e-6 on the Cortex-M4F), not at 0 */
    print_message("float: S = %.3e px^2 after %d iterations\n", (double)r.cost, r.iterations);
    assert_true((double)r.cost < 1e-4);
#else
    assert_true((double)r.cost < 1e-18); /* the exact root */
#endif
#if CCAL_REAL_IS_FLOAT
    /* rcond ~3e-7 is below what a float factorisation resolves: the result
     * must say it is ill-conditioned, and the covariance refuses */
    assert_true(r.ill_conditioned);
    {
        /* the refusal is the documented one, never another failure; when a
         * target's rounding lets the covariance through, the 3 sigma checks
         * below run on it */
        ccal_status st = ccal_kaneko_covariance(cc, cp, &s2, &e.pb, &ws, (ccal_real)sigma);
        if (st != CCAL_OK) {
            assert_status(st, CCAL_E_DEGENERATE);
            print_message("float: the covariance is refused as degenerate (rcond %.2e)\n", (double)r.rcond);
            return;
        }
        print_message("float: the covariance is given; checking it\n");
    }
#else
    assert_status(ccal_kaneko_covariance(cc, cp, &s2, &e.pb, &ws, (ccal_real)sigma), CCAL_OK);
#endif
    print_message("6-digit data: %d iterations, S = %.3e px^2, rcond %.2e%s\n", r.iterations,
                  (double)r.cost, (double)r.rcond, r.ill_conditioned ? " (ill-conditioned)" : "");
    print_message("  param     camera  root        truth       paper       root-truth  3 sigma\n");
    for (j = 0; j < 2; j++) {
        double x[7];
        kx_params(x, &e.cams[j]);
        for (k = 0; k < 7; k++) {
            double sd = sqrt((double)cc[14 * (7 * j + k) + 7 * j + k]);
            double dev = x[k] - kaneko_cameras[j][k];
            print_message("  %-6s    %c      %10.5f  %10.5f  %10.5f  %+.2e  %.2e\n", pname[k], 'A' + j,
                          x[k], kaneko_cameras[j][k], paper_cams[j][k], dev, 3 * sd);
            /* the covariance accounts for the root's deviation from the truth */
            assert_true(fabs(dev) <= 3 * sd);
        }
    }
    for (i = 0; i < 2; i++) {
        for (k = 0; k < 3; k++) {
            double dev = (double)e.Xu[3 * i + k] - kaneko_points[3 + i][k];
            double sd = sqrt((double)cp[9 * i + 4 * k]);
            assert_true(fabs(dev) <= 3 * sd);
        }
    }
#if !CCAL_REAL_IS_FLOAT
    /* docs/papers.md §2.3: up to ~2.4 cm, 0.13 deg, 0.24 % from the truth */
    assert_near((double)e.cams[0].O[1] - 9.72, -0.0235, 0.002);
    assert_near((double)e.cams[0].B / 790 - 1, -0.0024, 0.0003);
    assert_near(((double)e.cams[1].theta - 2.46) * 180 / PI_D, -0.133, 0.01);
#endif
}

static void test_table2_pixel_data_flags_itself(void **state)
{
    /* from whole pixels the exact root is absurd (B_A ~ 250): the status or
     * the uncertainty must show it */
    kx e;
    ccal_kaneko_result r;
    ccal_refine_cfg cfg;
    ccal_real cc[196], s2;
    int j, k, within = 1;
    (void)state;
    kx_init(&e, 1);
    memset(&cfg, 0, sizeof cfg);
    cfg.max_iter = 1000;
    ccal_status s = ccal_kaneko_estimate(&e.pb, &r, &ws, &cfg);
    assert_true(s == CCAL_OK || s == CCAL_E_NOT_CONVERGED);
    assert_status(ccal_kaneko_covariance(cc, NULL, &s2, &e.pb, &ws, (ccal_real)(1 / sqrt(12.0))), CCAL_OK);
    for (j = 0; j < 2; j++) {
        double x[7];
        kx_params(x, &e.cams[j]);
        for (k = 0; k < 7; k++) {
            double sd = sqrt((double)cc[14 * (7 * j + k) + 7 * j + k]);
            if (fabs(x[k] - kaneko_cameras[j][k]) > 3 * sd) {
                within = 0;
            }
        }
    }
    print_message("pixel data: %s after %d iterations, S = %.3e, B_A = %.1f +- %.1f (truth 790), "
                  "rcond %.2e, ill-conditioned %d, truth within 3 sigma %d\n",
                  ccal_status_str(s), r.iterations, (double)r.cost, (double)e.cams[0].B,
                  sqrt((double)cc[6 * 14 + 6]), (double)r.rcond, r.ill_conditioned, within);
    assert_true(within || r.ill_conditioned);
}

/* A well-conditioned variant: the same two cameras, 10 known points spread
 * through the scene, 6 unknown points, pixel-rounded observations. */
static void test_well_conditioned_synthetic(void **state)
{
    static const double known[10][3] = {{0, 0, 1.09}, {-0.5, -0.5, 0}, {0, 4, 2.5}, {3, 4, 0},
                                        {1.5, 2.5, 2.5}, {2.5, 2.5, 0}, {0.5, 5.5, 0}, {3, 2.5, 1.25},
                                        {1.5, 5.5, 2.5}, {1, -0.5, 2.5}};
    static const double unknown[6][3] = {{2.0625, 5.75781, 0.96875}, {2.58333, 5.82292, 0.70833},
                                         {1.0, 2.0, 1.5}, {2.5, 4.0, 1.0}, {1.5, 1.0, 0.5}, {1.2, 5.0, 1.8}};
    ccal_kaneko_camera cams[2], truth[2];
    ccal_real Xk[30], Xu[18], cc[196], cp[54];
    ccal_kaneko_obs obs[32];
    ccal_kaneko_problem pb;
    ccal_kaneko_result r;
    int i, j, k, n = 0;
    double worst_pt_3sd = 0;
    (void)state;
    for (j = 0; j < 2; j++) {
        kx_truth_camera(&truth[j], j);
    }
    for (i = 0; i < 16; i++) {
        const double *p = i < 10 ? known[i] : unknown[i - 10];
        for (j = 0; j < 2; j++) {
            ccal_real X[3] = {(ccal_real)p[0], (ccal_real)p[1], (ccal_real)p[2]}, uv[2];
            assert_status(ccal_kaneko_project(&truth[j], (ccal_real)255.5, X, uv, NULL, NULL), CCAL_OK);
            assert_true(uv[0] > 0 && uv[0] < 511 && uv[1] > 0 && uv[1] < 511);
            obs[n].cam = j;
            obs[n].point = i;
            obs[n].uv[0] = (ccal_real)floor((double)uv[0] + 0.5);
            obs[n].uv[1] = (ccal_real)floor((double)uv[1] + 0.5);
            n++;
        }
        for (k = 0; k < 3; k++) {
            if (i < 10) {
                Xk[3 * i + k] = (ccal_real)p[k];
            } else {
                Xu[3 * (i - 10) + k] = (ccal_real)(p[k] + 0.1); /* start 10 cm off */
            }
        }
    }
    /* start: DLT from the known points of each camera */
    for (j = 0; j < 2; j++) {
        ccal_dlt_ws dws;
        ccal_real L[11], X10[30], uv10[20];
        for (i = 0; i < 10; i++) {
            for (k = 0; k < 3; k++) {
                X10[3 * i + k] = Xk[3 * i + k];
            }
            uv10[2 * i] = obs[2 * i + j].uv[0];
            uv10[2 * i + 1] = obs[2 * i + j].uv[1];
        }
        assert_status(ccal_dlt_solve(L, NULL, &dws, X10, uv10, 10), CCAL_OK);
        assert_status(ccal_dlt_kaneko(&cams[j], L), CCAL_OK);
    }
    pb.ncam = 2;
    pb.cams = cams;
    pb.nknown = 10;
    pb.Xk = Xk;
    pb.nunknown = 6;
    pb.Xu = Xu;
    pb.nobs = n;
    pb.obs = obs;
    pb.board_centre = (ccal_real)255.5;
    assert_status(ccal_kaneko_estimate(&pb, &r, &ws, NULL), CCAL_OK);
    assert_false(r.ill_conditioned);
    assert_status(ccal_kaneko_covariance(cc, cp, NULL, &pb, &ws, (ccal_real)(1 / sqrt(12.0))), CCAL_OK);
    for (j = 0; j < 2; j++) {
        double x[7];
        kx_params(x, &cams[j]);
        for (k = 0; k < 7; k++) {
            double sd = sqrt((double)cc[14 * (7 * j + k) + 7 * j + k]);
            assert_true(fabs(x[k] - kaneko_cameras[j][k]) <= 3 * sd);
        }
        print_message("camera %c: 3 sigma of O (%.1f, %.1f, %.1f) mm, of B %.2f px\n", 'A' + j,
                      3000 * sqrt((double)cc[14 * (7 * j) + 7 * j]),
                      3000 * sqrt((double)cc[14 * (7 * j + 1) + 7 * j + 1]),
                      3000 * sqrt((double)cc[14 * (7 * j + 2) + 7 * j + 2]),
                      3 * sqrt((double)cc[14 * (7 * j + 6) + 7 * j + 6]));
    }
    for (i = 0; i < 6; i++) {
        for (k = 0; k < 3; k++) {
            double sd = sqrt((double)cp[9 * i + 4 * k]);
            assert_true(fabs((double)Xu[3 * i + k] - unknown[i][k]) <= 3 * sd);
            worst_pt_3sd = 3 * sd > worst_pt_3sd ? 3 * sd : worst_pt_3sd;
        }
    }
    print_message("well-conditioned variant: %d iterations, RMS %.3f px, rcond %.2e, worst 3 sigma of an "
                  "unknown point %.1f mm\n",
                  r.iterations, (double)r.rms_px, (double)r.rcond, 1000 * worst_pt_3sd);
    assert_true(worst_pt_3sd < 0.05); /* centimetre level for a 10 m scene */
}

static void test_status_paths(void **state)
{
    kx e;
    ccal_kaneko_result r;
    ccal_kaneko_obs one[10];
    ccal_real cost;
    ccal_kaneko_camera c;
    (void)state;
    /* an unknown point seen by one camera only */
    kx_init(&e, 0);
    memcpy(one, e.obs, sizeof one);
    one[7].cam = 0; /* point 4's camera-B view becomes a second camera-A view */
    e.pb.obs = one;
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_E_DEGENERATE);
    /* infeasible by count: drop a known point's two views */
    kx_init(&e, 0);
    e.pb.obs = e.obs + 2;
    e.pb.nobs = 8;
    e.pb.nknown = 3;
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_E_DEGENERATE);
    /* bad input */
    kx_init(&e, 0);
    e.obs[3].uv[1] = (ccal_real)NAN;
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_E_INVALID);
    kx_init(&e, 0);
    e.obs[3].point = 9;
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_E_INVALID);
    kx_init(&e, 0);
    e.pb.ncam = CCAL_MAX_CAMERAS + 1;
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_E_INVALID);
    kx_init(&e, 0);
    e.cams[1].O[1] = (ccal_real)-20; /* the points behind camera B */
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_E_BEHIND);
    assert_status(ccal_kaneko_estimate(NULL, &r, &ws, NULL), CCAL_E_INVALID);
    /* exactly determined: no residual to estimate the noise from */
    kx_init(&e, 0);
    assert_status(ccal_kaneko_covariance(NULL, NULL, NULL, &e.pb, &ws, 0), CCAL_E_DEGENERATE);
    /* coarse angle search from a rough start (position and B at the truth) */
    kx_init(&e, 0);
    kx_truth_camera(&e.cams[0], 0);
    e.cams[0].theta = 0;
    e.cams[0].phi = 0;
    e.cams[0].alpha = 0;
    assert_status(ccal_kaneko_coarse_angles(&c, &cost, &e.pb, 0, 360, 13, (ccal_real)0.3), CCAL_OK);
    /* pan and tilt within two grid steps (1 deg, 0.05 rad) of the truth; the
     * roll alpha is poorly fixed by three nearly collinear known points, so
     * it is judged by where the joint estimate goes from here */
    print_message("coarse angles: theta %.4f phi %.4f alpha %.4f (truth -3.11 -0.133 0.08)\n",
                  (double)c.theta, (double)c.phi, (double)c.alpha);
    assert_near(c.theta, -3.11, 0.035);
    assert_near(c.phi, -0.133, 0.1);
    {
        /* and the joint estimate goes on from there to the same root */
        kx ref;
        ccal_kaneko_result r2;
        kx_init(&ref, 0);
        assert_status(ccal_kaneko_estimate(&ref.pb, &r2, &ws, NULL), CCAL_OK);
        e.cams[0] = c;
        assert_status(ccal_kaneko_estimate(&e.pb, &r, &ws, NULL), CCAL_OK);
        assert_near(e.cams[0].B, ref.cams[0].B, TOLP(1e-5, 2000000));
        assert_near(e.cams[1].O[0], ref.cams[1].O[0], TOLP(1e-7, 20000)); /* float: ill-conditioned */
    }
    assert_status(ccal_kaneko_coarse_angles(&c, &cost, &e.pb, 0, 1000, 1000, 1), CCAL_E_RANGE);
}

static void test_one_observation(void **state)
{
    /* a problem of one camera with one observation of one known point is
     * well-formed: the estimate is infeasible by count (DEGENERATE), the
     * coarse search can score it */
    ccal_kaneko_camera cam;
    ccal_real X[3] = {(ccal_real)1.5, (ccal_real)2.5, (ccal_real)2.5}, cost = -1;
    ccal_kaneko_obs o;
    ccal_kaneko_problem pb;
    ccal_kaneko_result r;
    (void)state;
    kx_truth_camera(&cam, 0);
    assert_status(ccal_kaneko_project(&cam, (ccal_real)255.5, X, o.uv, NULL, NULL), CCAL_OK);
    o.cam = 0;
    o.point = 0;
    memset(&pb, 0, sizeof pb);
    pb.ncam = 1;
    pb.cams = &cam;
    pb.nknown = 1;
    pb.Xk = X;
    pb.nobs = 1;
    pb.obs = &o;
    pb.board_centre = (ccal_real)255.5;
    assert_status(ccal_kaneko_coarse_angles(&cam, &cost, &pb, 0, 8, 3, (ccal_real)0.1), CCAL_OK);
    assert_true(isfinite(cost) && cost >= 0);
    assert_status(ccal_kaneko_estimate(&pb, &r, &ws, NULL), CCAL_E_DEGENERATE);
    pb.nobs = 0;
    assert_status(ccal_kaneko_estimate(&pb, &r, &ws, NULL), CCAL_E_INVALID);
}

#if !CCAL_REAL_IS_FLOAT
/* An independent, dense implementation of the documented iteration
 * (kaneko.h: damped Gauss-Newton, Marquardt's diag(N) damping, Nielsen's
 * update, ccal_refine's stopping rule and defaults), without the Schur
 * complement: all 7 ncam + 3 nunknown parameters in one system, solved by
 * plain Cholesky. Returns the iterations and the status; pb's parameters
 * are updated as the library updates them. */
#define RP_ 20
typedef struct ref_lm {
    double N[RP_ * RP_], g[RP_], x[RP_], xt[RP_], d[RP_];
} ref_lm;

static void ref_unpack(ccal_kaneko_camera *cams, ccal_real *Xu, const double *x, int nc, int nu)
{
    int j, i;
    for (j = 0; j < nc; j++) {
        const double *c = x + 7 * j;
        cams[j].O[0] = (ccal_real)c[0];
        cams[j].O[1] = (ccal_real)c[1];
        cams[j].O[2] = (ccal_real)c[2];
        cams[j].theta = (ccal_real)c[3];
        cams[j].phi = (ccal_real)c[4];
        cams[j].alpha = (ccal_real)c[5];
        cams[j].B = (ccal_real)c[6];
    }
    for (i = 0; i < 3 * nu; i++) {
        Xu[i] = (ccal_real)x[7 * nc + i];
    }
}

/* cost (sum of squares), and N = J^T J, g = J^T e when N != NULL; -1 when a
 * point is behind a camera */
static int ref_build(double *cost, double *N, double *g, const ccal_kaneko_problem *pb, const double *x)
{
    ccal_kaneko_camera cams[CCAL_MAX_CAMERAS];
    ccal_real Xu[6], uv[2], Jc[14], Jp[6];
    const int nc = pb->ncam, np = 7 * nc + 3 * pb->nunknown;
    int i, a, b;
    ref_unpack(cams, Xu, x, nc, pb->nunknown);
    *cost = 0;
    if (N != NULL) {
        memset(N, 0, sizeof(double) * RP_ * RP_);
        memset(g, 0, sizeof(double) * RP_);
    }
    for (i = 0; i < pb->nobs; i++) {
        const ccal_kaneko_obs *o = &pb->obs[i];
        const int unk = o->point >= pb->nknown;
        const ccal_real *P = unk ? Xu + 3 * (o->point - pb->nknown) : pb->Xk + 3 * o->point;
        double J[2][RP_], e[2];
        if (ccal_kaneko_project(&cams[o->cam], pb->board_centre, P, uv, Jc, unk ? Jp : NULL) != CCAL_OK) {
            return -1;
        }
        e[0] = (double)uv[0] - (double)o->uv[0];
        e[1] = (double)uv[1] - (double)o->uv[1];
        *cost += e[0] * e[0] + e[1] * e[1];
        if (N == NULL) {
            continue;
        }
        memset(J, 0, sizeof J);
        for (a = 0; a < 7; a++) {
            J[0][7 * o->cam + a] = (double)Jc[a];
            J[1][7 * o->cam + a] = (double)Jc[7 + a];
        }
        if (unk) {
            for (a = 0; a < 3; a++) {
                J[0][7 * nc + 3 * (o->point - pb->nknown) + a] = (double)Jp[a];
                J[1][7 * nc + 3 * (o->point - pb->nknown) + a] = (double)Jp[3 + a];
            }
        }
        for (a = 0; a < np; a++) {
            for (b = 0; b < np; b++) {
                N[RP_ * a + b] += J[0][a] * J[0][b] + J[1][a] * J[1][b];
            }
            g[a] += J[0][a] * e[0] + J[1][a] * e[1];
        }
    }
    return 0;
}

/* (N + lambda diag N) d = -g by Cholesky; 0 when not positive definite */
static int ref_solve(double *d, const double *N, const double *g, double lambda, int np)
{
    double L[RP_ * RP_], y[RP_];
    int i, j, k;
    for (i = 0; i < np; i++) {
        for (j = 0; j <= i; j++) {
            double s = N[RP_ * i + j] + (i == j ? lambda * N[RP_ * i + i] : 0.0);
            for (k = 0; k < j; k++) {
                s -= L[RP_ * i + k] * L[RP_ * j + k];
            }
            if (i == j) {
                if (!(s > 0)) {
                    return 0;
                }
                L[RP_ * i + i] = sqrt(s);
            } else {
                L[RP_ * i + j] = s / L[RP_ * j + j];
            }
        }
    }
    for (i = 0; i < np; i++) {
        double s = -g[i];
        for (k = 0; k < i; k++) {
            s -= L[RP_ * i + k] * y[k];
        }
        y[i] = s / L[RP_ * i + i];
    }
    for (i = np - 1; i >= 0; i--) {
        double s = y[i];
        for (k = i + 1; k < np; k++) {
            s -= L[RP_ * k + i] * d[k];
        }
        d[i] = s / L[RP_ * i + i];
    }
    return 1;
}

static ccal_status ref_estimate(int *iterations, ccal_kaneko_problem *pb, ref_lm *w)
{
    const int nc = pb->ncam, np = 7 * nc + 3 * pb->nunknown;
    const double ftol = 1e-15, xtol = 1e-14, eps = DBL_EPSILON;
    double cost, ct, lambda = 1e-3, nu = 2, uvmax = 0, fl;
    int i, it;
    ccal_status s = CCAL_E_NOT_CONVERGED;
    for (i = 0; i < nc; i++) {
        double *c = w->x + 7 * i;
        c[0] = pb->cams[i].O[0];
        c[1] = pb->cams[i].O[1];
        c[2] = pb->cams[i].O[2];
        c[3] = pb->cams[i].theta;
        c[4] = pb->cams[i].phi;
        c[5] = pb->cams[i].alpha;
        c[6] = pb->cams[i].B;
    }
    for (i = 0; i < 3 * pb->nunknown; i++) {
        w->x[7 * nc + i] = pb->Xu[i];
    }
    for (i = 0; i < pb->nobs; i++) {
        uvmax = fmax(uvmax, fmax(fabs((double)pb->obs[i].uv[0]), fabs((double)pb->obs[i].uv[1])));
    }
    /* the residual floor: 8 eps of the largest coordinate in every residual */
    fl = 2.0 * pb->nobs * (8 * eps * (uvmax + 1)) * (8 * eps * (uvmax + 1));
    assert_int_equal(ref_build(&cost, w->N, w->g, pb, w->x), 0);
    *iterations = 0;
    for (it = 0; it < 200; it++) {
        int small = 1, accepted = 0;
        double pred = 0;
        if (cost <= fl) {
            s = CCAL_OK;
            break;
        }
        *iterations = it + 1;
        if (ref_solve(w->d, w->N, w->g, lambda, np)) {
            for (i = 0; i < np; i++) {
                pred += lambda * w->N[RP_ * i + i] * w->d[i] * w->d[i] - w->g[i] * w->d[i];
                small = small && fabs(w->d[i]) <= xtol * (fabs(w->x[i]) + xtol);
                w->xt[i] = w->x[i] + w->d[i];
            }
            accepted = ref_build(&ct, NULL, NULL, pb, w->xt) == 0 && ct < cost;
        }
        if (accepted) {
            double dec = cost - ct, rho = pred > 0 ? dec / pred : 1, t = 2 * rho - 1;
            lambda *= fmax(1 - t * t * t, 1.0 / 3.0);
            lambda = fmax(lambda, 1e-15);
            nu = 2;
            memcpy(w->x, w->xt, sizeof w->x);
            assert_int_equal(ref_build(&cost, w->N, w->g, pb, w->x), 0);
            if (cost <= fl || dec <= ftol * (cost + dec) || small) {
                s = CCAL_OK;
                break;
            }
        } else {
            lambda *= nu;
            nu *= 2;
            if (lambda > 1e12) {
                s = small ? CCAL_OK : CCAL_E_DIVERGED;
                break;
            }
        }
    }
    ref_unpack(pb->cams, pb->Xu, w->x, nc, pb->nunknown);
    return s;
}

#endif

/* The library's Schur-complement iteration follows the documented one step
 * for step: the same status, the same number of iterations (the damping
 * schedule decides it: a gain ratio or damping factor off by a sign or 1 %
 * changes it) and the same estimate, on both data sets of Table 2 (the
 * 6-digit data converge in tens of iterations, the whole-pixel data crawl
 * along a narrow valley for nearly two hundred). Double only: the path is
 * compared step by step, and on this problem (rcond 3e-7) float rounding
 * changes accept/reject decisions, so float builds compare the end point
 * in the Table-2 tests above instead. */
static void test_iteration_matches_dense_reference(void **state)
{
#if CCAL_REAL_IS_FLOAT
    (void)state;
    skip();
#else
    static kx e, r;
    static ref_lm w;
    ccal_kaneko_result res;
    int px, it_ref, j, k;
    (void)state;
    for (px = 0; px < 2; px++) {
        ccal_status s_ref;
        kx_init(&e, px);
        kx_init(&r, px);
        assert_status(ccal_kaneko_estimate(&e.pb, &res, &ws, NULL), CCAL_OK);
        s_ref = ref_estimate(&it_ref, &r.pb, &w);
        print_message("data %d: %d iterations (reference %d, %s)\n", px, res.iterations, it_ref,
                      ccal_status_str(s_ref));
        assert_status(s_ref, CCAL_OK);
        assert_int_equal(res.iterations, it_ref);
        for (j = 0; j < 2; j++) {
            assert_near_rel(e.cams[j].B, r.cams[j].B, 1e-9);
            assert_near(e.cams[j].theta, r.cams[j].theta, 1e-9);
            for (k = 0; k < 3; k++) {
                assert_near(e.cams[j].O[k], r.cams[j].O[k], 1e-9);
            }
        }
        for (k = 0; k < 6; k++) {
            assert_near(e.Xu[k], r.Xu[k], 1e-9);
        }
    }
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_observation),
        cmocka_unit_test(test_iteration_matches_dense_reference),
        cmocka_unit_test(test_feasibility_counts),
        cmocka_unit_test(test_projection_and_jacobians),
        cmocka_unit_test(test_table2_six_digit_exact_root),
        cmocka_unit_test(test_table2_pixel_data_flags_itself),
        cmocka_unit_test(test_well_conditioned_synthetic),
        cmocka_unit_test(test_status_paths),
    };
    return cmocka_run_group_tests_name("kaneko", tests, NULL, NULL);
}
