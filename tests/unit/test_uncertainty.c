/* SPDX-License-Identifier: MIT */
/* Visual-line error, closed forms and the two-plane set-up against
 * Nomura 2005's stated characteristics (§4.2, §5) and independent checks. */
#include <string.h>
#include "test_util.h"
#include "ccal/uncertainty.h"

static ccal_refine_ws ws;
static const double Fs[5] = {1, 2, 4, 8, 16};

static void setup_cov(ccal_real cov[100], double F, double M, double Res)
{
    ccal_twoplane s;
    assert_status(ccal_twoplane_make(&s, (ccal_real)F, (ccal_real)M, (ccal_real)Res, 0), CCAL_OK);
    assert_status(ccal_twoplane_covariance(cov, &ws, &s, 1), CCAL_OK);
}

static void test_twoplane_geometry_eq19(void **state)
{
    /* near grid fills the normalised image (|U - C| = 1 at the edge), far grid
     * image spacing = Res */
    ccal_twoplane s;
    ccal_camera cam;
    ccal_real X[3], uv0[2], uv1[2];
    memset(&cam, 0, sizeof cam);
    (void)state;
    assert_status(ccal_twoplane_make(&s, 2, (ccal_real)1.6, (ccal_real)0.125, 0), CCAL_OK);
    assert_int_equal(s.I, 11); /* 1 + 2/(1.6 * 0.125) = 11 */
    assert_int_equal(ccal_twoplane_count(&s), 242);
    assert_status(ccal_twoplane_camera(&cam, &s), CCAL_OK);
    assert_status(ccal_twoplane_point(X, &s, 0), CCAL_OK); /* near corner */
    assert_status(ccal_camera_project(&cam, X, uv0, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv0[0], 0, TOLK(5));
    assert_near_rel(uv0[1], 0, TOLK(5));
    assert_status(ccal_twoplane_point(X, &s, 121), CCAL_OK); /* far plane, i = j = 0 */
    assert_near(X[2], s.Tc, 0);
    assert_status(ccal_camera_project(&cam, X, uv0, NULL, NULL, NULL), CCAL_OK);
    assert_status(ccal_twoplane_point(X, &s, 122), CCAL_OK); /* its neighbour */
    assert_status(ccal_camera_project(&cam, X, uv1, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv1[0] - uv0[0], 0.125, TOLK(5));
    assert_near_rel((double)((s.Tz + s.Tc) / s.Tz), 1.6, TOLK(5));
    assert_status(ccal_twoplane_make(&s, 1, 1, (ccal_real)0.1, 0), CCAL_E_INVALID);
    assert_status(ccal_twoplane_make(&s, 1, 2, (ccal_real)1e-7, 0), CCAL_E_RANGE);
    assert_status(ccal_twoplane_point(X, &s, -1), CCAL_E_INVALID);
}

static void test_characteristics_sec42(void **state)
{
    /* §4.1 set-up: M = 1.6, Res = 0.04, sigma_U^2 = 1 */
    ccal_real cov[100];
    double f2[5], p2[5], c2[5], cpp[5], tpp[5];
    int k;
    (void)state;
#if CCAL_REAL_IS_FLOAT
    /* In single precision the normal matrix of the ten parameters cannot be
     * factored for F >= 8: Cu, Cv and the rotations become collinear as
     * 1/F^4 (the pivot falls below float's 1e-5 rank tolerance), and the
     * library says so instead of returning a number. The characteristics are
     * checked for F = 1, 2, 4 only. */
    {
        ccal_twoplane s;
        int j;
        for (j = 3; j < 5; j++) {
            assert_status(ccal_twoplane_make(&s, (ccal_real)Fs[j], (ccal_real)1.6, (ccal_real)0.04, 0),
                          CCAL_OK);
            assert_status(ccal_twoplane_covariance(cov, &ws, &s, 1), CCAL_E_DEGENERATE);
        }
    }
#define NF_ 3
#else
#define NF_ 5
#endif
    for (k = 0; k < NF_; k++) {
        double F = Fs[k];
        ccal_real G[8], S[4], tr;
        setup_cov(cov, F, 1.6, 0.04);
        f2[k] = (double)cov[22] / (F * F);
        p2[k] = (double)cov[33];
        c2[k] = (double)cov[0] / (F * F * F * F);
        /* sigma_Cu = sigma_Cv: the two-plane normal matrix is ill-conditioned
         * (its inverse loses ~2e6 eps, the double error), so float resolves
         * the equality to ~1e-3 only; the float bound is twice what float
         * reaches here, the double one twice the double error */
        assert_near_rel(cov[0], cov[11], TOL(1e-9, 2e-3));
        ccal_visual_line_G(G, 1, 1, (ccal_real)F, 1, 0, 0, CCAL_VL_CPP);
        ccal_visual_line_cov(S, &tr, G, cov, 10);
        cpp[k] = (double)tr * F * F;
        ccal_visual_line_G(G, 1, 1, (ccal_real)F, 1, 0, 0, CCAL_VL_TPP);
        ccal_visual_line_cov(S, &tr, G, cov, 10);
        tpp[k] = (double)tr / (F * F);
        print_message("F = %4.0f: sF2/F2 %.5e  sP2 %.5e  sC2/F4 %.4e  CPP sRZ2 F2 %.4f  TPP sRZ2/F2 %.4e\n",
                      F, f2[k], p2[k], c2[k], cpp[k], tpp[k]);
    }
    for (k = 1; k < NF_; k++) {
        /* characteristics 2 and 4: exactly constant */
        assert_near_rel(f2[k], f2[0], TOLK(5));
        assert_near_rel(p2[k], p2[0], TOLK(5));
    }
    /* the values of docs/papers.md §3.3 */
    assert_near_rel(f2[0], 3.0346e-2, TOLP(1e-4, 500));
    assert_near_rel(p2[0], 4.0222e-3, TOLP(1e-4, 5));
#if !CCAL_REAL_IS_FLOAT
    /* characteristic 1: sigma_C^2 / F^4 approaches a constant; ~3x at F = 1 */
    assert_true(fabs(c2[4] / c2[3] - 1) < 0.05);
    assert_true(c2[0] / c2[4] > 2.5 && c2[0] / c2[4] < 3.5);
    /* CPP sigma_RZ^2 F^2 and TPP sigma_RZ^2 / F^2 approach constants */
    assert_true(fabs(cpp[4] / cpp[3] - 1) < 0.02);
    assert_true(fabs(tpp[4] / tpp[3] - 1) < 0.02);
    assert_true(tpp[4] * Fs[4] * Fs[4] > 100 * cpp[4] / (Fs[4] * Fs[4])); /* TPP over-states */
#endif
#undef NF_
}

static void test_optimal_depth_ratio(void **state)
{
    ccal_real M, s2;
    int it, k;
    (void)state;
    for (k = 0; k < 2; k++) {
        double F = k ? 4 : 1;
        assert_status(ccal_optimal_depth_ratio_cov(&M, &s2, &ws, (ccal_real)F, (ccal_real)0.04), CCAL_OK);
        print_message("full covariance: sigma_F^2-minimising M = %.3f at F = %.0f\n", (double)M, F);
        assert_true(M >= (ccal_real)1.5 && M <= (ccal_real)1.7);
    }
    assert_status(ccal_optimal_depth_ratio_eq27(&M, &it, (ccal_real)0.04), CCAL_OK);
    assert_near(M, 1.598, 2e-3); /* docs/papers.md §3.3 */
    assert_true(it > 10 && it <= 100);
    assert_status(ccal_optimal_depth_ratio_eq27(&M, &it, 0), CCAL_E_INVALID);
}

/* sigma_F^2 from the full covariance of an explicit set-up (sigmaU2 = 1). */
static double sf2_at(double F, double M, double Res, int I)
{
    ccal_twoplane s;
    ccal_real cov[100];
    assert_status(ccal_twoplane_make(&s, (ccal_real)F, (ccal_real)M, (ccal_real)Res, I), CCAL_OK);
    assert_status(ccal_twoplane_covariance(cov, &ws, &s, 1), CCAL_OK);
    return (double)cov[22];
}

/* The near grid must stay in the image: its image half-width is
 * M Res (I - 1) / 2 (eq 19's rounding of I can exceed 1); the optimum at a
 * fixed target keeps it at exactly 1 and beats its neighbours; the paper's
 * fixed-Res optimum only counts set-ups inside the image. */
static void test_depth_ratio_inside_the_image(void **state)
{
    const double F = 16 / 0.013 / 256, Res = 2.0 / (1.6 * 9);
    ccal_twoplane s;
    ccal_real ext, M, s2, mc;
    double lo, hi;
    (void)state;
    assert_status(ccal_twoplane_make(&s, (ccal_real)F, (ccal_real)1.6, (ccal_real)Res, 0), CCAL_OK);
    assert_status(ccal_twoplane_near_extent(&ext, &s), CCAL_OK);
    assert_int_equal(s.I, 10);
    assert_near_rel(ext, 1.0, TOLK(10)); /* §5.3: the grid fills the image */
    assert_status(ccal_twoplane_make(&s, (ccal_real)F, (ccal_real)1.69, (ccal_real)Res, 0), CCAL_OK);
    assert_status(ccal_twoplane_near_extent(&ext, &s), CCAL_OK);
    assert_near_rel(ext, 1.69 * Res * 4.5, TOLK(10)); /* I rounds up to 10: outside */
    assert_true(ext > 1);
    assert_status(ccal_optimal_depth_ratio_grid(&M, &s2, &ws, (ccal_real)F, 10), CCAL_OK);
    lo = sf2_at(F, (double)M - 0.01, 2.0 / (((double)M - 0.01) * 9), 10);
    hi = sf2_at(F, (double)M + 0.01, 2.0 / (((double)M + 0.01) * 9), 10);
    print_message("10 x 10 target: optimal M %.3f, sigma_F %.4e (neighbours %.4e, %.4e)\n", (double)M,
                  sqrt((double)s2), sqrt(lo), sqrt(hi));
    assert_near(s2, sf2_at(F, (double)M, 2.0 / ((double)M * 9), 10), TOLK(8) * (double)s2);
    assert_true((double)s2 <= lo && (double)s2 <= hi);
    assert_true(M > (ccal_real)1.6); /* a fixed target wants more depth than eq (27)'s 1.6 */
    assert_status(ccal_optimal_depth_ratio_cov(&mc, NULL, &ws, (ccal_real)F, (ccal_real)Res), CCAL_OK);
    assert_status(ccal_twoplane_make(&s, (ccal_real)F, mc, (ccal_real)Res, 0), CCAL_OK);
    assert_status(ccal_twoplane_near_extent(&ext, &s), CCAL_OK);
    assert_true((double)ext <= 1 + TOLK(16));
    assert_status(ccal_optimal_depth_ratio_grid(&M, &s2, &ws, (ccal_real)F, 1), CCAL_E_INVALID);
}

static void test_eq27_against_eq8(void **state)
{
    /* eq (27) below eq (8) by 2-8 % at M = 1.6 (the paper: ~5 %) */
    ccal_real cov[100], e27, e28;
    double below;
    (void)state;
    setup_cov(cov, 1, 1.6, 0.04);
    assert_status(ccal_sigma_f2_eq27(&e27, 1, (ccal_real)1.6, (ccal_real)0.04, 1), CCAL_OK);
    below = 1 - (double)e27 / (double)cov[22];
    print_message("eq (27) %.5e, eq (8) %.5e: %.1f %% below\n", (double)e27, (double)cov[22], 100 * below);
    assert_true(below > 0.02 && below < 0.08);
    /* eq (28) is the small-M Res limit of (27) */
    assert_status(ccal_sigma_f2_eq28(&e28, 1, (ccal_real)1.6, (ccal_real)1e-4, 1), CCAL_OK);
    assert_status(ccal_sigma_f2_eq27(&e27, 1, (ccal_real)1.6, (ccal_real)1e-4, 1), CCAL_OK);
    /* relative: the values are ~1e-8, so an absolute band would pass anything;
     * (27) and (28) differ at first order in M Res (measured 2 M Res): 3 M Res */
    assert_near((double)e27 / (double)e28, 1, 3 * 1.6 * 1e-4);
    /* and eq (28) itself: 3/8 (M^4 + 1) M^2 / (M - 1)^2 F^2 Res^2 sigma^2 */
    assert_near_rel((double)e28 / (3.0 / 8 * (pow(1.6, 4) + 1) * 1.6 * 1.6 / (0.6 * 0.6) * 1e-8), 1, TOLK(10));
    assert_status(ccal_sigma_f2_eq27(&e27, 1, 1, (ccal_real)0.04, 1), CCAL_E_INVALID);
}

static void test_sec53_example(void **state)
{
    /* F = 4.8, Res = 0.14, M = 1.6, sigma_U^2 = 1 px^2 = 1/256^2 */
    ccal_real s2, rz2;
    (void)state;
    assert_status(ccal_sigma_f2_eq27(&s2, (ccal_real)4.8, (ccal_real)1.6, (ccal_real)0.14,
                                     (ccal_real)(1.0 / 65536.0)),
                  CCAL_OK);
    assert_status(ccal_sigma_rz2_eq31(&rz2, s2, (ccal_real)4.8), CCAL_OK);
    /* the paper prints 3 digits: 9.58e-3 is [9.575, 9.585], 5.88e-4 is
     * [5.875, 5.885]; the half-widths 0.052 % and 0.085 % are the bands */
    assert_near(sqrt((double)s2) / 9.58e-3, 1, TOLP(0.00053, 64));
    assert_near(sqrt((double)rz2) / 5.88e-4, 1, TOLP(0.00086, 64));
    assert_near_rel((double)rz2 / (2 * (double)s2 / pow(4.8, 4)), 1, TOLK(10)); /* eq (31) */
    assert_status(ccal_sigma_rz2_eq31(&rz2, s2, 0), CCAL_E_INVALID);
}

static void test_G_against_exact_equations(void **state)
{
    /* central differences of the exact eq (11)-(14) (CPP) and (11)/(A4) (TPP)
     * at a non-symmetric point and parameters */
    const double Cu = 1.03, Cv = 0.96, F = 2.2, P = 1.05, U = 0.3, V = 1.7;
    ccal_real G[8];
    const double h = 1e-6;
    int k;
    (void)state;
    for (k = 0; k < 4; k++) {
        double d[4] = {0, 0, 0, 0}, ecpp[2][2], etpp[2][2];
        int s;
        for (s = 0; s < 2; s++) {
            double sg = s ? -h : h;
            double dCu, dCv, dF, dP, xe, ye, xt, yt;
            d[k] = sg;
            dCu = d[0]; dCv = d[1]; dF = d[2]; dP = d[3];
            xe = (U - (Cu + dCu)) / (F + dF);                 /* (11) */
            ye = (V - (Cv + dCv)) / ((F + dF) * (P + dP));
            xt = tan(atan((U - Cu) / F) - atan(dCu / F));     /* (12)-(14) */
            yt = tan(atan((V - Cv) / (F * P)) - atan(dCv / (F * P)));
            ecpp[s][0] = xe - xt;
            ecpp[s][1] = ye - yt;
            etpp[s][0] = xe - (U - Cu) / F;                   /* (A4) */
            etpp[s][1] = ye - (V - Cv) / (F * P);
        }
        assert_status(ccal_visual_line_G(G, (ccal_real)Cu, (ccal_real)Cv, (ccal_real)F, (ccal_real)P,
                                         (ccal_real)U, (ccal_real)V, CCAL_VL_CPP),
                      CCAL_OK);
        assert_near(G[k], (ecpp[0][0] - ecpp[1][0]) / (2 * h), TOLP(1e-8, 5));
        assert_near(G[4 + k], (ecpp[0][1] - ecpp[1][1]) / (2 * h), TOLP(1e-8, 5));
        assert_status(ccal_visual_line_G(G, (ccal_real)Cu, (ccal_real)Cv, (ccal_real)F, (ccal_real)P,
                                         (ccal_real)U, (ccal_real)V, CCAL_VL_TPP),
                      CCAL_OK);
        assert_near(G[k], (etpp[0][0] - etpp[1][0]) / (2 * h), TOLP(1e-8, 5));
        assert_near(G[4 + k], (etpp[0][1] - etpp[1][1]) / (2 * h), TOLP(1e-8, 5));
    }
    assert_status(ccal_visual_line_G(G, 1, 1, 0, 1, 0, 0, CCAL_VL_CPP), CCAL_E_INVALID);
    assert_status(ccal_visual_line_G(G, 1, 1, 1, 1, 0, 0, (ccal_vl_ref)5), CCAL_E_INVALID);
}

static void test_noncalib_and_stereo(void **state)
{
    ccal_real S[4], SU[4] = {4, 1, 1, 9}, Z, X1, vz, vx, vxf;
    const double b = 0.5, t1 = 0.12, t2 = 0.02, v1 = 1e-6, v2 = 2e-6;
    double dz1, dz2, dx1, dx2;
    (void)state;
    assert_status(ccal_visual_line_noncalib(S, 2, (ccal_real)0.5, SU), CCAL_OK);
    assert_near_rel(S[0], 1, TOLK(5));       /* 4 / 2^2 */
    assert_near_rel(S[1], 0.5, TOLK(5));     /* 1 / (2 * 1) */
    assert_near_rel(S[3], 9, TOLK(5));       /* 9 / 1^2 */
    assert_status(ccal_stereo_depth(&Z, &X1, &vz, &vx, &vxf, (ccal_real)b, (ccal_real)t1,
                                    (ccal_real)t2, (ccal_real)v1, (ccal_real)v2),
                  CCAL_OK);
    assert_near_rel(Z, b / (t1 - t2), TOLK(10));
    /* first-order propagation by central differences of (A2) */
    dz1 = (b / (t1 + 1e-7 - t2) - b / (t1 - 1e-7 - t2)) / 2e-7;
    dz2 = (b / (t1 - t2 - 1e-7) - b / (t1 - t2 + 1e-7)) / 2e-7;
    assert_near_rel(vz, dz1 * dz1 * v1 + dz2 * dz2 * v2, TOLK(8000));
    dx1 = (b * (t1 + 1e-7) / (t1 + 1e-7 - t2) - b * (t1 - 1e-7) / (t1 - 1e-7 - t2)) / 2e-7;
    dx2 = (b * t1 / (t1 - t2 - 1e-7) - b * t1 / (t1 - t2 + 1e-7)) / 2e-7;
    assert_near_rel(vxf, dx1 * dx1 * v1 + dx2 * dx2 * v2, TOLK(200));
    assert_near_rel(vx, (double)Z * (double)Z * v1, TOLK(5));
    assert_status(ccal_stereo_depth(&Z, NULL, NULL, NULL, NULL, 1, (ccal_real)0.1, (ccal_real)0.1, 0, 0),
                  CCAL_E_DEGENERATE);
    SU[0] = (ccal_real)NAN;
    assert_status(ccal_visual_line_noncalib(S, 2, 1, SU), CCAL_E_INVALID);
}

static void test_eq27_optimum_against_a_grid(void **state)
{
    /* the minimiser of eq (27) by the test's own search: the best of a grid
     * of step 1e-3 on [1.05, 4], then the vertex of the parabola through it
     * and its neighbours (error ~ step^2 |f3 / f2|, well below 1e-6) */
    static const double Res[3] = {0.01, 0.04, 0.14};
    int r;
    (void)state;
    for (r = 0; r < 3; r++) {
        double best = 1e300, Mb = 0, y[3], Mv;
        ccal_real M, v;
        int i, it;
        for (i = 0; i <= 2950; i++) {
            const double m = 1.05 + 1e-3 * i;
            assert_status(ccal_sigma_f2_eq27(&v, 1, (ccal_real)m, (ccal_real)Res[r], 1), CCAL_OK);
            if ((double)v < best) {
                best = (double)v;
                Mb = m;
            }
        }
        for (i = 0; i < 3; i++) {
            assert_status(ccal_sigma_f2_eq27(&v, 1, (ccal_real)(Mb + 1e-3 * (i - 1)), (ccal_real)Res[r], 1),
                          CCAL_OK);
            y[i] = (double)v;
        }
        Mv = Mb + 1e-3 * 0.5 * (y[0] - y[2]) / (y[0] - 2 * y[1] + y[2]);
        assert_status(ccal_optimal_depth_ratio_eq27(&M, &it, (ccal_real)Res[r]), CCAL_OK);
        print_message("eq (27) optimum at Res %.2f: %.7f (grid %.7f)\n", Res[r], (double)M, Mv);
        /* golden section to 1e-6; in float eq (27) is flat to its rounding
         * over sqrt(2 EPS |f / f2|) ~ 1e-3 around the minimum */
        assert_near(M, Mv, TOLP(3e-6, 20000));
    }
}

static void test_twoplane_covariance_smallest_grid(void **state)
{
    /* I = 2, the smallest grid allowed: 8 points, 16 observations for ten
     * parameters; the covariance exists and is larger than with I = 3 (in
     * double) */
    ccal_twoplane s2, s3;
    ccal_real c2[100], c3[100];
    int k;
    (void)state;
    assert_status(ccal_twoplane_make(&s2, 1, (ccal_real)1.6, (ccal_real)0.04, 2), CCAL_OK);
    assert_int_equal(s2.I, 2);
#if CCAL_REAL_IS_FLOAT
    /* the double build's correlation matrix here has condition 8.4e6, about
     * 1 / FLT_EPSILON: in float the normal matrix has no trustworthy inverse
     * and the library says so */
    assert_status(ccal_twoplane_covariance(c2, &ws, &s2, 1), CCAL_E_DEGENERATE);
    (void)s3;
    (void)c3;
    (void)k;
#else
    assert_status(ccal_twoplane_covariance(c2, &ws, &s2, 1), CCAL_OK);
    assert_status(ccal_twoplane_make(&s3, 1, (ccal_real)1.6, (ccal_real)0.04, 3), CCAL_OK);
    assert_status(ccal_twoplane_covariance(c3, &ws, &s3, 1), CCAL_OK);
    for (k = 0; k < 10; k++) {
        assert_true(c2[11 * k] > c3[11 * k]);
    }
#endif
    assert_status(ccal_twoplane_make(&s2, 1, (ccal_real)1.6, (ccal_real)0.04, 1), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_twoplane_covariance_smallest_grid),
        cmocka_unit_test(test_eq27_optimum_against_a_grid),
        cmocka_unit_test(test_twoplane_geometry_eq19),
        cmocka_unit_test(test_characteristics_sec42),
        cmocka_unit_test(test_optimal_depth_ratio),
        cmocka_unit_test(test_eq27_against_eq8),
        cmocka_unit_test(test_sec53_example),
        cmocka_unit_test(test_G_against_exact_equations),
        cmocka_unit_test(test_noncalib_and_stereo),
        cmocka_unit_test(test_depth_ratio_inside_the_image),
    };
    return cmocka_run_group_tests_name("uncertainty", tests, NULL, NULL);
}
