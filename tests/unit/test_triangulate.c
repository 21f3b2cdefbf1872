/* SPDX-License-Identifier: MIT */
/* Triangulation, its covariance against Monte Carlo, the paper's
 * quantisation compensation against reprojection refinement (Kaneko &
 * Ikemoto 2002 eq 6, 10-12), and the 3-D line fit (eq 13). */
#include <string.h>

#include "test_util.h"
#include "ccal/camera.h"
#include "ccal/triangulate.h"
#include "ccal/kaneko.h"
#include "kaneko_fixture.h"
#include "ccal_triangulate_internal.h"

static void three_cameras(ccal_camera c[3])
{
    int j;
    for (j = 0; j < 3; j++) {
        memset(&c[j], 0, sizeof c[j]);
        c[j].cu = 320;
        c[j].cv = 240;
        c[j].f = 800;
        c[j].p = 1;
    }
    /* side by side, yawed towards the scene */
    c[1].r[1] = (ccal_real)-0.087266; /* 5 deg */
    c[1].t[0] = (ccal_real)-0.5;
    c[2].r[1] = (ccal_real)0.087266;
    c[2].r[0] = (ccal_real)0.05;
    c[2].t[0] = (ccal_real)0.45;
    c[2].t[1] = (ccal_real)-0.2;
}

/* the same radtan lens (k1 k2 p1 p2) on all three cameras */
static void radtan_lenses(ccal_camera c[3], double k1, double k2, double p1, double p2)
{
    int j;
    for (j = 0; j < 3; j++) {
        memset(&c[j].lens, 0, sizeof c[j].lens);
        c[j].lens.model = CCAL_LENS_RADTAN;
        c[j].lens.k[0] = (ccal_real)k1;
        c[j].lens.k[1] = (ccal_real)k2;
        c[j].lens.k[2] = (ccal_real)p1;
        c[j].lens.k[3] = (ccal_real)p2;
    }
}

/* Running sums of a Monte Carlo's 3-D points, and the sample sd of one axis. */
static void mc_add(double s[3], double s2[3], const ccal_real Z[3])
{
    int q;
    for (q = 0; q < 3; q++) {
        s[q] += (double)Z[q];
        s2[q] += (double)Z[q] * (double)Z[q];
    }
}

static double mc_sd(double s, double s2, int n)
{
    double m = s / n;
    return sqrt((s2 - n * m * m) / (n - 1));
}

/* A Monte Carlo's sample sd per axis against the predicted covariance cov
 * (within 3.5 standard errors se of a sample sd) and against an
 * alternative prediction alt; returns the alternative's worst relative
 * miss (so a test can show the two predictions apart). */
static double mc_against(const char *what, const char *name, const char *alt_name, const double s[3],
                         const double s2[3], int trials, const ccal_real cov[9], const ccal_real alt[9], double se)
{
    double worst = 0;
    int q;
    for (q = 0; q < 3; q++) {
        const double sd = mc_sd(s[q], s2[q], trials);
        const double pred = sqrt((double)cov[4 * q]), pa = sqrt((double)alt[4 * q]);
        print_message("%s: axis %d sample sd %.3e m, %s %.3e (ratio %.3f), %s %.3e (ratio %.3f)\n", what, q, sd,
                      name, pred, sd / pred, alt_name, pa, sd / pa);
        assert_true(fabs(sd / pred - 1) < 3.5 * se);
        worst = fabs(sd / pa - 1) > worst ? fabs(sd / pa - 1) : worst;
    }
    return worst;
}

static void project_all(ccal_real *uv, const ccal_camera *c, int k, const ccal_real X[3])
{
    int j;
    for (j = 0; j < k; j++) {
        assert_status(ccal_camera_project(&c[j], X, uv + 2 * j, NULL, NULL, NULL), CCAL_OK);
    }
}

/* exact data through the cameras c (k of them): the linear solution and
 * the refined one (views 0..nref-1) meet X; r and cov of the refined one */
static void exact_through(const ccal_camera *c, int k, int nref, const ccal_real X[3],
                          ccal_tri_result *r, ccal_real cov[9])
{
    ccal_real uv[6], Y[3];
    int q;
    project_all(uv, c, k, X);
    assert_status(ccal_triangulate_linear(Y, c, uv, k), CCAL_OK);
    for (q = 0; q < 3; q++) {
        assert_near_rel(Y[q], X[q], TOLK(200));
    }
    assert_status(ccal_triangulate(Y, cov, r, c, uv, nref, (ccal_real)0.5, NULL, 0, 0), CCAL_OK);
    for (q = 0; q < 3; q++) {
        assert_near_rel(Y[q], X[q], TOLK(50));
    }
}

static void test_exact_recovery(void **state)
{
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)-0.4, (ccal_real)0.3, (ccal_real)5.2}, cov[9];
    ccal_tri_result r;
    (void)state;
    three_cameras(c);
    exact_through(c, 3, 2, X, &r, cov);
    assert_near_rel(r.rms_px, 0, TOLK(2000));
    assert_true((double)r.angle_rad > 0.05);
    assert_true(cov[8] > cov[0]); /* depth is the weak direction */
}

/* Cameras correlated through a joint estimate: here every camera's t moves
 * by the same random vector (5 mm), so the joint covariance has equal
 * off-diagonal t blocks. The prediction from the joint matrix matches 2000
 * Monte Carlo trials within 3.5 standard errors of a sample sd
 * (1/sqrt(2(n-1)) = 1.6 %); the block-diagonal one (the cameras taken as
 * independent) misses by far more. */
static void test_joint_camera_covariance(void **state)
{
    const int trials = 2000;
    const double se = 1.0 / sqrt(2.0 * (trials - 1));
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)0.2, (ccal_real)-0.3, (ccal_real)4.6}, uv[6], Y[3], cov[9], cov_bd[9];
    ccal_real S[900], Sbd[900];
    ccal_tri_result r;
    test_rng rng = {4711};
    double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0}, worst_bd = 0;
    int t, i, j, q;
    (void)state;
    three_cameras(c);
    project_all(uv, c, 3, X);
    memset(S, 0, sizeof S);
    memset(Sbd, 0, sizeof Sbd);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            for (q = 7; q < 10; q++) {
                S[30 * (10 * i + q) + 10 * j + q] = (ccal_real)(0.005 * 0.005);
                if (i == j) {
                    Sbd[30 * (10 * i + q) + 10 * j + q] = (ccal_real)(0.005 * 0.005);
                }
            }
        }
    }
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, S, CCAL_CAM_NPARAM, 0), CCAL_OK);
    assert_status(ccal_triangulate(Y, cov_bd, &r, c, uv, 3, 0, Sbd, CCAL_CAM_NPARAM, 0), CCAL_OK);
    for (t = 0; t < trials; t++) {
        ccal_camera cp[3];
        ccal_real Z[3], d[3];
        memcpy(cp, c, sizeof cp);
        for (q = 0; q < 3; q++) {
            d[q] = (ccal_real)(0.005 * test_gauss(&rng));
        }
        for (j = 0; j < 3; j++) {
            for (q = 0; q < 3; q++) {
                cp[j].t[q] += d[q];
            }
        }
        assert_status(ccal_triangulate(Z, NULL, &r, cp, uv, 3, 0, NULL, 0, 0), CCAL_OK);
        mc_add(s, s2, Z);
    }
    worst_bd = mc_against("correlated cameras", "joint", "block-diagonal", s, s2, trials, cov, cov_bd, se);
    assert_true(worst_bd > 10 * se); /* the test can tell the two apart */
}

/* Cameras with a radtan lens whose calibration errors include the lens:
 * every camera moves by delta = a g1 + b g2 (g1, g2 standard normal, the
 * same for all cameras), a and b over [cu cv f p r t | k1 k2 p1 p2 k3 ...]
 * mixing camera and lens parameters, so the joint (54,54) covariance has
 * lens-lens, camera-lens and cross-camera blocks (S_ij = a a^T + b b^T).
 * Its prediction with cam_np = 18 matches 2000 Monte Carlo trials within
 * 3.5 standard errors of a sample sd; the same matrix cut to the camera
 * parameters (cam_np = 10, the lens taken as exact) misses by far more; and
 * with the lens blocks zero the two layouts give the same covariance. */
static void test_lens_camera_covariance(void **state)
{
    const int trials = 2000, np = CCAL_REFINE_NPARAM;
    const double se = 1.0 / sqrt(2.0 * (trials - 1));
    static const double a[CCAL_REFINE_NPARAM] = {0, 0, 0, 0, 0, 0, 0, 0.003, 0, 0, 0.02, 0, 0.001, 0, 0, 0, 0, 0};
    static const double b[CCAL_REFINE_NPARAM] = {0, 1.0, 2.0, 0, 0, 0, 0, 0, 0, 0, 0, 0.05, 0, 0, 0, 0, 0, 0};
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)1.0, (ccal_real)-0.7, (ccal_real)3.2}, uv[6], Y[3], cov[9], cov10[9];
    static ccal_real S[54 * 54], S10[30 * 30];
    ccal_tri_result r;
    test_rng rng = {2718};
    double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0}, worst10 = 0;
    int t, i, j, e, f, q;
    (void)state;
    three_cameras(c);
    radtan_lenses(c, -0.22, 0.06, 0.0008, -0.0004);
    project_all(uv, c, 3, X);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            for (e = 0; e < np; e++) {
                for (f = 0; f < np; f++) {
                    const double v = a[e] * a[f] + b[e] * b[f];
                    S[3 * np * (np * i + e) + np * j + f] = (ccal_real)v;
                    if (e < 10 && f < 10) {
                        S10[30 * (10 * i + e) + 10 * j + f] = (ccal_real)v;
                    }
                }
            }
        }
    }
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, S, np, 0), CCAL_OK);
    assert_status(ccal_triangulate(Y, cov10, &r, c, uv, 3, 0, S10, CCAL_CAM_NPARAM, 0), CCAL_OK);
    for (t = 0; t < trials; t++) {
        ccal_camera cp[3];
        ccal_real Z[3];
        const double g1 = test_gauss(&rng), g2 = test_gauss(&rng);
        memcpy(cp, c, sizeof cp);
        for (j = 0; j < 3; j++) {
            cp[j].cv += (ccal_real)(b[1] * g2);
            cp[j].f += (ccal_real)(b[2] * g2);
            cp[j].t[0] += (ccal_real)(a[7] * g1);
            cp[j].lens.k[0] += (ccal_real)(a[10] * g1);
            cp[j].lens.k[1] += (ccal_real)(b[11] * g2);
            cp[j].lens.k[2] += (ccal_real)(a[12] * g1);
        }
        assert_status(ccal_triangulate(Z, NULL, &r, cp, uv, 3, 0, NULL, 0, 0), CCAL_OK);
        mc_add(s, s2, Z);
    }
    worst10 = mc_against("lens errors", "with the lens", "lens exact", s, s2, trials, cov, cov10, se);
    assert_true(worst10 > 10 * se); /* the lens's share is visible */
    /* the lens blocks zero: the two layouts agree (the same sums, in another
     * order: rounding of the largest term) */
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            for (e = 0; e < np; e++) {
                for (f = 0; f < np; f++) {
                    if (e >= 10 || f >= 10) {
                        S[3 * np * (np * i + e) + np * j + f] = 0;
                    }
                }
            }
        }
    }
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, S, np, 0), CCAL_OK);
    for (q = 0; q < 9; q++) {
        assert_near(cov[q], cov10[q], TOLK(64) * (double)cov10[0]);
    }
    /* pinhole cameras in the 18 layout: their (zero) lens columns are
     * skipped, the result is the 10 layout's */
    for (j = 0; j < 3; j++) {
        memset(&c[j].lens, 0, sizeof c[j].lens);
    }
    project_all(uv, c, 3, X);
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, S, np, 0), CCAL_OK);
    assert_status(ccal_triangulate(Y, cov10, &r, c, uv, 3, 0, S10, CCAL_CAM_NPARAM, 0), CCAL_OK);
    for (q = 0; q < 9; q++) {
        assert_near(cov[q], cov10[q], TOLK(64) * (double)cov10[0]);
    }
    /* the layout must be one of the two */
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, S, 11, 0), CCAL_E_INVALID);
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, S, 0, 0), CCAL_E_INVALID);
    assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, 0, NULL, 11, 0), CCAL_OK);
}

static void test_covariance_predicts_scatter(void **state)
{
    /* 2000 trials of Gaussian pixel noise (0.5 px), then of independent
     * camera translation noise (5 mm) with exact pixels: the sample standard
     * deviations agree with the predicted ones within 15 % */
    const int trials = 2000;
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)0.2, (ccal_real)-0.3, (ccal_real)4.6}, uv[6], obs[6], Y[3], cov[9];
    ccal_real ccov[900]; /* joint (30,30) */
    ccal_tri_result r;
    test_rng rng = {31337};
    int mode, t, k;
    (void)state;
    three_cameras(c);
    project_all(uv, c, 3, X);
    memset(ccov, 0, sizeof ccov);
    for (k = 0; k < 3; k++) {
        int q;
        for (q = 7; q < 10; q++) {
            ccov[30 * (10 * k + q) + 10 * k + q] = (ccal_real)(0.005 * 0.005);
        }
    }
    for (mode = 0; mode < 2; mode++) {
        double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
        const double sig = mode ? 0 : 0.5;
        assert_status(ccal_triangulate(Y, cov, &r, c, uv, 3, (ccal_real)sig, mode ? ccov : NULL, CCAL_CAM_NPARAM, 0), CCAL_OK);
        for (t = 0; t < trials; t++) {
            ccal_camera cp[3];
            ccal_real Z[3];
            memcpy(cp, c, sizeof cp);
            for (k = 0; k < 6; k++) {
                obs[k] = uv[k] + (ccal_real)(sig * test_gauss(&rng));
            }
            if (mode) {
                int j;
                for (j = 0; j < 3; j++) {
                    for (k = 0; k < 3; k++) {
                        cp[j].t[k] += (ccal_real)(0.005 * test_gauss(&rng));
                    }
                }
            }
            assert_status(ccal_triangulate(Z, NULL, &r, cp, obs, 3, 0, NULL, 0, 0), CCAL_OK);
            mc_add(s, s2, Z);
        }
        for (k = 0; k < 3; k++) {
            double sd = mc_sd(s[k], s2[k], trials);
            double pred = sqrt((double)cov[4 * k]);
            print_message("%s: axis %d sample sd %.3e m, predicted %.3e m (ratio %.3f)\n",
                          mode ? "camera translation noise" : "pixel noise", k, sd, pred, sd / pred);
            /* 3.5 standard errors of a sample sd at 2000 trials (1.6 %) */
            assert_true(fabs(sd / pred - 1) < 3.5 / sqrt(2.0 * (trials - 1)));
        }
    }
}

/* Table 3's situation (its point sequences are not given): three straight
 * sequences of 20 points seen by the paper's two cameras (Table 1's values),
 * image coordinates rounded to whole pixels; mean 3-D error of the linear
 * solution ("no compensation") against the compensated ones. */
static void test_compensation_against_reprojection(void **state)
{
    static const double ends[3][2][3] = {{{0.5, 1.0, 1.0}, {2.5, 5.0, 1.2}},
                                         {{1.0, 4.5, 0.6}, {2.8, 2.0, 1.6}},
                                         {{0.2, 2.5, 2.0}, {2.2, 2.8, 0.4}}};
    ccal_kaneko_camera kc[2];
    ccal_camera c[2];
    double e_lin = 0, e_rep = 0, e_cmp = 0, dmax = 0;
    int l, i, j, k, n = 0;
    (void)state;
    for (j = 0; j < 2; j++) {
        kx_truth_camera(&kc[j], j);
        assert_status(ccal_camera_from_kaneko(&c[j], &kc[j], (ccal_real)255.5), CCAL_OK);
    }
    for (l = 0; l < 3; l++) {
        for (i = 0; i < 20; i++) {
            ccal_real X[3], uv[4], Y[3], Z[3], W[3], corr[4];
            ccal_tri_result r;
            int it;
            double a = i / 19.0, d1 = 0, d2 = 0, d3 = 0, d4 = 0;
            for (k = 0; k < 3; k++) {
                X[k] = (ccal_real)(ends[l][0][k] + a * (ends[l][1][k] - ends[l][0][k]));
            }
            project_all(uv, c, 2, X);
            for (k = 0; k < 4; k++) {
                uv[k] = (ccal_real)floor((double)uv[k] + 0.5);
            }
            assert_status(ccal_triangulate_linear(Y, c, uv, 2), CCAL_OK);
            assert_status(ccal_triangulate(Z, NULL, &r, c, uv, 2, 0, NULL, 0, 0), CCAL_OK);
            assert_status(ccal_triangulate_compensated(W, corr, &it, &kc[0], &kc[1], uv, uv + 2,
                                                       (ccal_real)255.5, 0),
                          CCAL_OK);
            for (k = 0; k < 3; k++) {
                d1 += pow((double)Y[k] - (double)X[k], 2);
                d2 += pow((double)Z[k] - (double)X[k], 2);
                d3 += pow((double)W[k] - (double)X[k], 2);
                d4 += pow((double)W[k] - (double)Z[k], 2);
            }
            e_lin += sqrt(d1);
            e_rep += sqrt(d2);
            e_cmp += sqrt(d3);
            dmax = sqrt(d4) > dmax ? sqrt(d4) : dmax;
            for (k = 0; k < 4; k++) {
                assert_true(fabs((double)corr[k]) < 1.0); /* corrections within the quantisation */
            }
            n++;
        }
    }
    print_message("Table 3 analogue (60 points, whole pixels, true cameras): mean 3-D error linear %.2f mm, "
                  "reprojection %.2f mm, compensated (eq 10-12) %.2f mm; largest |compensated - "
                  "reprojection| %.1e m\n",
                  1000 * e_lin / n, 1000 * e_rep / n, 1000 * e_cmp / n, dmax);
    /* to first order the literal compensation is the reprojection refinement */
    assert_true(dmax < 1e-4); /* second order in the noise: 2.5e-5 m, in float too */
    assert_true(e_rep / n < 0.01 && e_cmp / n < 0.01); /* millimetres, not centimetres */
}

/* The reported numbers against independent derivations: the ray angle
 * from the lens centres, the RMS from the residuals of the estimate, the
 * compensated corrections from reprojecting the compensated point, and the
 * line fit's RMS from the points' distances to the fitted line. */
static void test_reported_numbers_independently(void **state)
{
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)-0.4, (ccal_real)0.3, (ccal_real)5.2}, uv[6], Y[3];
    ccal_tri_result r;
    double C[3][3], best = 0, ss = 0;
    int i, j, k;
    (void)state;
    three_cameras(c);
    project_all(uv, c, 3, X);
    uv[0] += (ccal_real)0.7; /* residuals to measure */
    uv[3] -= (ccal_real)0.4;
    uv[4] += (ccal_real)0.3;
    assert_status(ccal_triangulate(Y, NULL, &r, c, uv, 3, (ccal_real)0.5, NULL, 0, 0), CCAL_OK);
    for (j = 0; j < 3; j++) {
        /* lens centre -R^T t by ccal_rodrigues */
        ccal_real R[9];
        assert_status(ccal_rodrigues(R, NULL, c[j].r), CCAL_OK);
        for (k = 0; k < 3; k++) {
            C[j][k] = -((double)R[k] * (double)c[j].t[0] + (double)R[3 + k] * (double)c[j].t[1] +
                        (double)R[6 + k] * (double)c[j].t[2]);
        }
    }
    for (i = 0; i < 3; i++) {
        for (j = i + 1; j < 3; j++) {
            double a[3], b[3], na = 0, nb = 0, d = 0;
            for (k = 0; k < 3; k++) {
                a[k] = (double)Y[k] - C[i][k];
                b[k] = (double)Y[k] - C[j][k];
                na += a[k] * a[k];
                nb += b[k] * b[k];
                d += a[k] * b[k];
            }
            d = acos(fmin(1.0, d / sqrt(na * nb)));
            best = d > best ? d : best;
        }
    }
    assert_near_rel(r.angle_rad, best, TOLK(10));
    for (j = 0; j < 3; j++) {
        ccal_real p[2];
        assert_status(ccal_camera_project(&c[j], Y, p, NULL, NULL, NULL), CCAL_OK);
        ss += pow((double)(p[0] - uv[2 * j]), 2) + pow((double)(p[1] - uv[2 * j + 1]), 2);
    }
    assert_near_rel(r.rms_px, sqrt(ss / 6), TOLK(5)); /* per coordinate: 2k values */
    {
        /* compensation: the corrected observations are the projections of
         * the compensated point (u + du, v + dv on the image board) */
        ccal_kaneko_camera kc[2];
        ccal_real uvk[4], W[3], corr[4], q[2];
        int it;
        for (j = 0; j < 2; j++) {
            kx_truth_camera(&kc[j], j);
        }
        X[0] = (ccal_real)1.2;
        X[1] = (ccal_real)3.0;
        X[2] = (ccal_real)1.1;
        for (j = 0; j < 2; j++) {
            assert_status(ccal_kaneko_project(&kc[j], (ccal_real)255.5, X, uvk + 2 * j, NULL, NULL), CCAL_OK);
            uvk[2 * j] = (ccal_real)floor((double)uvk[2 * j] + 0.5);
            uvk[2 * j + 1] = (ccal_real)floor((double)uvk[2 * j + 1] + 0.5);
        }
        assert_status(ccal_triangulate_compensated(W, corr, &it, &kc[0], &kc[1], uvk, uvk + 2,
                                                   (ccal_real)255.5, 0),
                      CCAL_OK);
        for (j = 0; j < 2; j++) {
            assert_status(ccal_kaneko_project(&kc[j], (ccal_real)255.5, W, q, NULL, NULL), CCAL_OK);
            assert_near_rel(q[0], uvk[2 * j] + corr[2 * j], TOLK(50));
            assert_near_rel(q[1], uvk[2 * j + 1] + corr[2 * j + 1], TOLK(5));
        }
    }
    {
        /* line fit: rms = sqrt(mean squared distance to the fitted line) */
        ccal_real P[15], point[3], dir[3], th, ph, rms;
        static const double pts[5][3] = {{0, 0, 0}, {1, 0.1, 0}, {2, -0.1, 0.05}, {3, 0.05, -0.1}, {4, 0, 0.1}};
        double s2 = 0;
        for (i = 0; i < 5; i++) {
            for (k = 0; k < 3; k++) {
                P[3 * i + k] = (ccal_real)pts[i][k];
            }
        }
        assert_status(ccal_line_fit3(point, dir, &th, &ph, &rms, P, 5), CCAL_OK);
        for (i = 0; i < 5; i++) {
            double v[3], along = 0, d2 = 0;
            for (k = 0; k < 3; k++) {
                v[k] = pts[i][k] - (double)point[k];
                along += v[k] * (double)dir[k];
            }
            for (k = 0; k < 3; k++) {
                d2 += pow(v[k] - along * (double)dir[k], 2);
            }
            s2 += d2;
        }
        assert_near_rel(rms, sqrt(s2 / 5), TOLK(5));
    }
}

#define R_(x) ((ccal_real)(x))
#if CCAL_REAL_IS_FLOAT
#define RAY_TOL_ 1e-5
#define RAY_FAR_ 1e12 /* |X - C|^4 overflows float */
#else
#define RAY_TOL_ 1e-9
#define RAY_FAR_ 1e100
#endif

/* The linear triangulation's ray test on hand-placed rays meeting at X:
 * two rays 2x the bound apart are apart, at half the bound not; opposite
 * rays are apart (atan2 gives pi); a centre at X gives no direction; a
 * third view's pair counts; rays of length 1e12 (float) or 1e100 (double)
 * at 0.1 rad are apart (the directions are made unit before squaring). */
static void test_rays_apart(void **state)
{
    const ccal_real X[3] = {R_(0.25), R_(-0.5), R_(2)};
    ccal_real C[9];
    int q, a;
    (void)state;
    for (q = 0; q < 2; q++) {
        const double th = q ? 0.5 * RAY_TOL_ : 2 * RAY_TOL_;
        const double d0[3] = {0, 0, 1}, d1[3] = {sin(th), 0, cos(th)};
        for (a = 0; a < 3; a++) {
            C[a] = X[a] - (ccal_real)(3 * d0[a]);
            C[3 + a] = X[a] - (ccal_real)(3 * d1[a]);
        }
        /* the centres hold the rays' directions to rounding: use their own */
        assert_int_equal(ccal_tri_rays_apart_(C, 2, X), q ? 0 : 1);
    }
    for (a = 0; a < 3; a++) { /* opposite */
        C[a] = X[a] + (a == 2 ? R_(1) : R_(0));
        C[3 + a] = X[a] - (a == 2 ? R_(1) : R_(0));
    }
    assert_int_equal(ccal_tri_rays_apart_(C, 2, X), 1);
    memcpy(C, X, sizeof X); /* centre 0 at X */
    assert_int_equal(ccal_tri_rays_apart_(C, 2, X), 0);
    for (a = 0; a < 3; a++) { /* views 0 and 1 one ray, view 2 apart from them */
        C[a] = X[a] - (a == 2 ? R_(1) : R_(0));
        C[3 + a] = X[a] - (a == 2 ? R_(2) : R_(0));
        C[6 + a] = X[a] - (a == 0 ? R_(1) : R_(0));
    }
    assert_int_equal(ccal_tri_rays_apart_(C, 2, X), 0);
    assert_int_equal(ccal_tri_rays_apart_(C, 3, X), 1);
    {
        const ccal_real far = (ccal_real)RAY_FAR_;
        const ccal_real O[3] = {0, 0, 0};
        C[0] = 0, C[1] = 0, C[2] = -far;
        C[3] = -far * (ccal_real)sin(0.1), C[4] = 0, C[5] = -far * (ccal_real)cos(0.1);
        assert_int_equal(ccal_tri_rays_apart_(C, 2, O), 1);
    }
}

/* A short baseline is a baseline: centres 1e3 times the bound's scale apart
 * (1e-6 in double, 1e-2 in float, cameras 1 unit from the origin) see a
 * point ten baselines away, and the linear estimate finds it. */
static void test_short_baseline(void **state)
{
    const double b = 1000 * RAY_TOL_;
    ccal_camera c[3];
    ccal_real X[3], uv[4], Y[3];
    int j;
    (void)state;
    three_cameras(c); /* camera 0: K and no pose, taken for both */
    c[0].t[2] = R_(1);
    c[1] = c[0];
    c[1].t[0] = (ccal_real)-b; /* centre (b, 0, -1) */
    X[0] = (ccal_real)(0.5 * b);
    X[1] = (ccal_real)(0.2 * b);
    X[2] = (ccal_real)(10 * b - 1);
    project_all(uv, c, 2, X);
    assert_status(ccal_triangulate_linear(Y, c, uv, 2), CCAL_OK);
    for (j = 0; j < 3; j++) {
        assert_near(Y[j], X[j], 1e-3 * b);
    }
}

static void test_degenerate_views(void **state)
{
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)0.1, 0, 5}, uv[6], Y[3];
    ccal_tri_result r;
    (void)state;
    three_cameras(c);
    project_all(uv, c, 3, X);
    /* two cameras at one centre (only turned) */
    c[1].t[0] = 0;
    c[1].t[1] = 0;
    c[1].t[2] = 0;
    c[0].r[1] = (ccal_real)0.02;
    project_all(uv, c, 2, X);
    assert_status(ccal_triangulate_linear(Y, c, uv, 2), CCAL_E_DEGENERATE);
    /* a point behind a camera: camera 1 sits 10 m further along the same
     * direction, so the point at z = 5 is behind it; its "observation" is
     * the algebraic projection through the lens centre */
    three_cameras(c);
    c[1].r[1] = 0;
    c[1].t[0] = (ccal_real)-0.3;
    c[1].t[2] = (ccal_real)-10; /* centre at z = +10 */
    project_all(uv, c, 1, X);
    {
        ccal_real xc[3] = {X[0] + c[1].t[0], X[1] + c[1].t[1], X[2] + c[1].t[2]};
        uv[2] = c[1].cu + c[1].f * xc[0] / xc[2];
        uv[3] = c[1].cv + c[1].f * xc[1] / xc[2];
    }
    assert_status(ccal_triangulate_linear(Y, c, uv, 2), CCAL_E_BEHIND);
    three_cameras(c);
    assert_status(ccal_triangulate_linear(Y, c, uv, 1), CCAL_E_INVALID);
    uv[0] = (ccal_real)NAN;
    assert_status(ccal_triangulate_linear(Y, c, uv, 2), CCAL_E_INVALID);
    assert_status(ccal_triangulate(Y, NULL, &r, c, uv, 2, -1, NULL, 0, 0), CCAL_E_INVALID);
}

static void test_line_fit3(void **state)
{
    /* 30 points on the line p + s d (d at azimuth 30 deg, elevation 10 deg)
     * with 1 mm noise */
    const double th = 30 * PI_D / 180, ph = 10 * PI_D / 180;
    const double d[3] = {cos(ph) * cos(th), cos(ph) * sin(th), sin(ph)}, p0[3] = {1, 2, 0.5};
    ccal_real X[90], point[3], dir[3], theta, phi, rms;
    test_rng rng = {5};
    int i, k;
    (void)state;
    for (i = 0; i < 30; i++) {
        for (k = 0; k < 3; k++) {
            X[3 * i + k] = (ccal_real)(p0[k] + 0.1 * i * d[k] + 0.001 * test_gauss(&rng));
        }
    }
    assert_status(ccal_line_fit3(point, dir, &theta, &phi, &rms, X, 30), CCAL_OK);
    assert_near(theta, th, 2e-3);
    assert_near(phi, ph, 2e-3);
    assert_near(rms, 0.001 * sqrt(2.0), 5e-4); /* two perpendicular noise components */
    for (k = 0; k < 3; k++) {
        assert_near(dir[k], d[k], 2e-3);
    }
    /* the centroid lies on the line */
    {
        double v[3], c[3], along = 0, off = 0;
        for (k = 0; k < 3; k++) {
            v[k] = (double)point[k] - p0[k];
            along += v[k] * d[k];
        }
        for (k = 0; k < 3; k++) {
            c[k] = v[k] - along * d[k];
            off += c[k] * c[k];
        }
        assert_true(sqrt(off) < 2e-3);
    }
    for (i = 0; i < 30; i++) {
        X[3 * i] = 1;
        X[3 * i + 1] = 2;
        X[3 * i + 2] = 3;
    }
    assert_status(ccal_line_fit3(point, dir, NULL, NULL, NULL, X, 30), CCAL_E_DEGENERATE);
    assert_status(ccal_line_fit3(point, dir, NULL, NULL, NULL, X, 1), CCAL_E_INVALID);
    /* a closed track (out along x and back): the last point is level with
     * the first, so the direction points towards the last one that is not;
     * the mirrored track has the same scatter and the opposite direction */
    for (k = -1; k <= 1; k += 2) {
        static const double out_back[5] = {0, 1, 2, 1, 0};
        for (i = 0; i < 5; i++) {
            X[3 * i] = (ccal_real)(k * out_back[i]);
            X[3 * i + 1] = (ccal_real)(0.01 * (i % 2));
            X[3 * i + 2] = 0;
        }
        assert_status(ccal_line_fit3(point, dir, NULL, NULL, NULL, X, 5), CCAL_OK);
        assert_true(k * (double)dir[0] > 0.999);
    }
}

static void test_linear_with_aspect(void **state)
{
    /* cameras whose v focal length differs from u's (p = 1.25, 0.8): the
     * linear solution still meets the exact point */
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)0.3, (ccal_real)-0.45, (ccal_real)4.6}, uv[6], Y[3];
    int k;
    (void)state;
    three_cameras(c);
    c[0].p = (ccal_real)1.25;
    c[1].p = (ccal_real)0.8;
    c[2].p = (ccal_real)1.1;
    project_all(uv, c, 3, X);
    assert_status(ccal_triangulate_linear(Y, c, uv, 3), CCAL_OK);
    for (k = 0; k < 3; k++) {
        assert_near_rel(Y[k], X[k], TOLK(50));
    }
}

static void test_lens_cameras(void **state)
{
    /* three cameras with barrel distortion (k1 = -0.3, k2 = 0.1; up to 20 px
     * at the corners here): the linear solution undistorts and meets the
     * exact point, and the refined one keeps it */
    ccal_camera c[3];
    ccal_real X[3] = {(ccal_real)0.9, (ccal_real)-0.6, (ccal_real)4.0}, cov[9];
    ccal_tri_result r;
    (void)state;
    three_cameras(c);
    radtan_lenses(c, -0.3, 0.1, 0, 0);
    exact_through(c, 3, 3, X, &r, cov);
    assert_near_rel(r.rms_px, 0, TOLK(2000));
}

/* the prepared path gives bit for bit what the per-call one gives: noisy
 * pixels through radtan cameras, with the joint camera covariance (18
 * parameters each) */
static void test_prepared_same_bits(void **state)
{
    ccal_camera c[3];
    ccal_camera_prep p[3];
    static ccal_real S[54 * 54];
    ccal_real uv[6], X1[3], X2[3], c1[9], c2[9], L1[3], L2[3];
    ccal_tri_result r1, r2;
    test_rng rng = {0x9e9ULL};
    int t, i, j;
    (void)state;
    three_cameras(c);
    radtan_lenses(c, -0.22, 0.06, 0.0008, -0.0004);
    for (i = 0; i < 54; i++) {
        for (j = 0; j < 54; j++) {
            S[54 * i + j] = (ccal_real)(i == j ? 1e-6 : 0);
        }
    }
    for (i = 0; i < 3; i++) {
        assert_status(ccal_camera_prepare(&p[i], &c[i]), CCAL_OK);
    }
    for (t = 0; t < 50; t++) {
        ccal_real X[3];
        X[0] = (ccal_real)test_range(&rng, -1, 1);
        X[1] = (ccal_real)test_range(&rng, -1, 1);
        X[2] = (ccal_real)test_range(&rng, 3, 6);
        project_all(uv, c, 3, X);
        for (i = 0; i < 6; i++) {
            uv[i] += (ccal_real)(0.3 * test_gauss(&rng));
        }
        assert_status(ccal_triangulate_linear(L1, c, uv, 3), CCAL_OK);
        assert_status(ccal_triangulate_linear_prepared(L2, p, uv, 3), CCAL_OK);
        assert_memory_equal(L1, L2, sizeof L1);
        assert_status(ccal_triangulate(X1, c1, &r1, c, uv, 3, (ccal_real)0.3, S, 18, 0), CCAL_OK);
        assert_status(ccal_triangulate_prepared(X2, c2, &r2, p, uv, 3, (ccal_real)0.3, S, 18, 0), CCAL_OK);
        assert_memory_equal(X1, X2, sizeof X1);
        assert_memory_equal(c1, c2, sizeof c1);
        assert_int_equal(r1.iterations, r2.iterations);
        assert_true(r1.rms_px == r2.rms_px && r1.angle_rad == r2.angle_rad);
    }
    assert_status(ccal_triangulate_linear_prepared(NULL, p, uv, 3), CCAL_E_INVALID);
    assert_status(ccal_triangulate_linear_prepared(L2, NULL, uv, 3), CCAL_E_INVALID);
    assert_status(ccal_triangulate_linear_prepared(L2, p, uv, 1), CCAL_E_INVALID);
    assert_status(ccal_triangulate_prepared(X2, c2, NULL, p, uv, 3, 1, NULL, 0, 0), CCAL_E_INVALID);
    assert_status(ccal_triangulate_prepared(X2, c2, &r2, NULL, uv, 3, 1, NULL, 0, 0), CCAL_E_INVALID);
    assert_status(ccal_triangulate_prepared(X2, c2, &r2, p, uv, 3, -1, NULL, 0, 0), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lens_cameras),
        cmocka_unit_test(test_linear_with_aspect),
        cmocka_unit_test(test_exact_recovery),
        cmocka_unit_test(test_covariance_predicts_scatter),
        cmocka_unit_test(test_joint_camera_covariance),
        cmocka_unit_test(test_lens_camera_covariance),
        cmocka_unit_test(test_compensation_against_reprojection),
        cmocka_unit_test(test_reported_numbers_independently),
        cmocka_unit_test(test_degenerate_views),
        cmocka_unit_test(test_rays_apart),
        cmocka_unit_test(test_short_baseline),
        cmocka_unit_test(test_line_fit3),
        cmocka_unit_test(test_prepared_same_bits),
    };
    return cmocka_run_group_tests_name("triangulate", tests, NULL, NULL);
}
