/* SPDX-License-Identifier: MIT */
/* Lens distortion (ccal/lens.h): the models against the test's own
 * evaluation of the formulas, Jacobians against central differences, the
 * valid radius against its closed form, undistortion round trips, statuses.
 * The comparison with OpenCV itself is tests/tools/test-lens-opencv.py. */
#include <string.h>

#include "test_util.h"
#include "ccal/lens.h"
#include "lens_ref.h"

/* a random lens of a model, coefficients of real lenses' size */
static ccal_lens random_lens(test_rng *g, ccal_lens_model m)
{
    ccal_lens L;
    memset(&L, 0, sizeof L);
    L.model = m;
    if (m == CCAL_LENS_FISHEYE) {
        L.k[0] = (ccal_real)test_range(g, -0.1, 0.1);
        L.k[1] = (ccal_real)test_range(g, -0.05, 0.05);
        L.k[2] = (ccal_real)test_range(g, -0.01, 0.01);
        L.k[3] = (ccal_real)test_range(g, -0.005, 0.005);
    } else if (m != CCAL_LENS_NONE) {
        L.k[0] = (ccal_real)test_range(g, -0.4, 0.2);
        L.k[1] = (ccal_real)test_range(g, -0.1, 0.2);
        L.k[2] = (ccal_real)test_range(g, -0.002, 0.002);
        L.k[3] = (ccal_real)test_range(g, -0.002, 0.002);
        L.k[4] = (ccal_real)test_range(g, -0.05, 0.05);
        if (m == CCAL_LENS_RATIONAL) {
            L.k[5] = (ccal_real)test_range(g, -0.2, 0.2);
            L.k[6] = (ccal_real)test_range(g, -0.05, 0.05);
            L.k[7] = (ccal_real)test_range(g, -0.01, 0.01);
        }
    }
    return L;
}

static const ccal_lens_model models[4] = {CCAL_LENS_NONE, CCAL_LENS_RADTAN, CCAL_LENS_RATIONAL,
                                          CCAL_LENS_FISHEYE};

static void test_models_against_the_formulas(void **state)
{
    test_rng g = {11};
    double worst = 0;
    int m, i;
    (void)state;
    for (m = 0; m < 4; m++) {
        for (i = 0; i < 500; i++) {
            ccal_lens L = random_lens(&g, models[m]);
            ccal_real rv, xn[2], xd[2];
            double xr[2], ref[2], r;
            assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
            r = fmin((double)rv, 1.5) * sqrt(test_uniform(&g));
            xr[0] = r * cos(6.283185307179586 * test_uniform(&g));
            xr[1] = sqrt(r * r - xr[0] * xr[0]) * (test_uniform(&g) < 0.5 ? -1 : 1);
            xn[0] = (ccal_real)xr[0];
            xn[1] = (ccal_real)xr[1];
            xr[0] = (double)xn[0];
            xr[1] = (double)xn[1];
            assert_status(ccal_lens_distort(&L, xn, xd, NULL, NULL), CCAL_OK);
            ref_distort(&L, xr, ref);
            /* a few roundings of terms of size |xd| (<= 2.5 here) */
            worst = fmax(worst, fmax(fabs((double)xd[0] - ref[0]), fabs((double)xd[1] - ref[1])));
        }
    }
    print_message("distortion against the formulas: worst %.2e\n", worst);
    assert_true(worst < 64 * EPS);
}

static void test_jacobians_against_central_differences(void **state)
{
    test_rng g = {12};
    /* central differences: truncation h^2 |f'''| / 6 plus rounding
     * EPS |f| / h; h = EPS^(1/3) balances them at EPS^(2/3) (4e-11 double,
     * 2e-5 float) times |f'''| / 6 + |f|. Inside r = 1, |f| < 2 and the
     * third derivatives (largest for k4..k6: 6 |x| N r^18 / D^4) < 10, so
     * the bound is 8 EPS^(2/3), relative to 1 + |J| */
    const double h = cbrt(EPS);
    double worst_x = 0, worst_k = 0;
    int m, i, c, j;
    (void)state;
    for (m = 1; m < 4; m++) {
        for (i = 0; i < 300; i++) {
            ccal_lens L = random_lens(&g, models[m]);
            ccal_real rv, xn[2], xd[2], Jx[4], Jk[2 * CCAL_LENS_NK];
            const int nk = ccal_lens_ncoef(L.model);
            double r;
            assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
            r = fmin((double)rv, 1.0) * test_range(&g, 0.05, 0.95);
            xn[0] = (ccal_real)(r * 0.6);
            xn[1] = (ccal_real)(-r * 0.8);
            assert_status(ccal_lens_distort(&L, xn, xd, Jx, Jk), CCAL_OK);
            for (c = 0; c < 2; c++) {
                double a[2], b[2], p[2];
                p[0] = (double)xn[0];
                p[1] = (double)xn[1];
                p[c] += h;
                ref_distort(&L, p, a);
                p[c] -= 2 * h;
                ref_distort(&L, p, b);
                for (j = 0; j < 2; j++) {
                    worst_x = fmax(worst_x, fabs((double)Jx[2 * j + c] - (a[j] - b[j]) / (2 * h)) /
                                                (1 + fabs((double)Jx[2 * j + c])));
                }
            }
            for (c = 0; c < CCAL_LENS_NK; c++) {
                ccal_lens La = L, Lb = L;
                double a[2], b[2], p[2];
                if (c >= nk) {
                    assert_near(Jk[c], 0, 0);
                    assert_near(Jk[CCAL_LENS_NK + c], 0, 0);
                    continue;
                }
                p[0] = (double)xn[0];
                p[1] = (double)xn[1];
                La.k[c] += (ccal_real)h;
                Lb.k[c] -= (ccal_real)h;
                ref_distort(&La, p, a);
                ref_distort(&Lb, p, b);
                for (j = 0; j < 2; j++) {
                    const double fd = (a[j] - b[j]) / ((double)La.k[c] - (double)Lb.k[c]);
                    worst_k = fmax(worst_k, fabs((double)Jk[CCAL_LENS_NK * j + c] - fd) / (1 + fabs(fd)));
                }
            }
        }
    }
    print_message("Jacobians against central differences: point %.2e, coefficients %.2e\n", worst_x,
                  worst_k);
    assert_true(worst_x < 8 * pow(EPS, 2.0 / 3.0));
    assert_true(worst_k < 8 * pow(EPS, 2.0 / 3.0));
}

static void test_fisheye_near_the_axis(void **state)
{
    /* s = 1 + (k1 - 1/3) r^2 below r^2 = sqrt(EPS): value and Jacobian
     * continuous across the switch, and exact at r = 0 */
    ccal_lens L;
    ccal_real xn[2], xd[2], J[4], Jk[2 * CCAL_LENS_NK], xd2[2], J2[4];
    const double r2s = sqrt(EPS);
    (void)state;
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_FISHEYE;
    L.k[0] = (ccal_real)-0.05;
    L.k[1] = (ccal_real)0.01;
    xn[0] = 0;
    xn[1] = 0;
    assert_status(ccal_lens_distort(&L, xn, xd, J, Jk), CCAL_OK);
    assert_near(xd[0], 0, 0);
    assert_near(J[0], 1, 0);
    assert_near(J[1], 0, 0);
    assert_near(Jk[0], 0, 0);
    xn[0] = (ccal_real)1e-30;
    assert_status(ccal_lens_distort(&L, xn, xd, J, NULL), CCAL_OK);
    assert_near(J[0], 1, EPS);
    xn[0] = (ccal_real)sqrt(r2s * 0.999);
    assert_status(ccal_lens_distort(&L, xn, xd, J, NULL), CCAL_OK);
    xn[0] = (ccal_real)sqrt(r2s * 1.001);
    assert_status(ccal_lens_distort(&L, xn, xd2, J2, NULL), CCAL_OK);
    /* across 0.1 % of r^2 the slope changes by 2 (k1 - 1/3) 3 r^2 1e-3 */
    assert_near(J2[0], J[0], 16 * sqrt(EPS));
    assert_near_rel(xd2[0] / xn[0], xd[0] / ((ccal_real)sqrt(r2s * 0.999)), 8 * EPS + 1e-3 * r2s);
}

/* A fisheye lens with every coefficient 0 (theta_d = theta, e.g. a camera
 * file not yet calibrated): the undistortion is xn = tan(rd) / rd xd in
 * closed form. Newton lands on the root in one step there; the bracket
 * test once refused that step (the root became the bracket's end) and
 * bisected away from it, so most points did not converge. */
static void test_fisheye_zero_lens(void **state)
{
    ccal_lens L;
    ccal_real rv;
    int i, j;
    (void)state;
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_FISHEYE;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    for (i = 0; i <= 40; i++) {
        for (j = 0; j < 8; j++) {
            /* radii up to 1.4 rad (80 degrees off the axis), 8 directions */
            const double rd = 1.4 * i / 40, a = 2 * PI_D * j / 8;
            ccal_real xd[2], xn[2];
            int it;
            double s;
            xd[0] = (ccal_real)(rd * cos(a));
            xd[1] = (ccal_real)(rd * sin(a));
            assert_status(ccal_lens_undistort(&L, rv, xd, xn, 20, &it), CCAL_OK);
            assert_true(it <= 2);
            s = rd > 0 ? tan(rd) / rd : 1;
            /* tan's condition 2 theta / sin(2 theta) (7 at 1.4 rad) on the
             * radius's rounding */
            assert_near_rel(xn[0], s * (double)xd[0], TOLK(64));
            assert_near_rel(xn[1], s * (double)xd[1], TOLK(64));
        }
    }
}

static void test_valid_radius_closed_forms(void **state)
{
    ccal_lens L;
    ccal_real rv;
    (void)state;
    memset(&L, 0, sizeof L);
    /* radtan k1 = -0.5: d/dr r (1 - r^2 / 2) = 1 - 1.5 r^2 = 0 at sqrt(2/3) */
    L.model = CCAL_LENS_RADTAN;
    L.k[0] = (ccal_real)-0.5;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    assert_near(rv, sqrt(2.0 / 3.0), 8 * EPS);
    /* rational k4 = -1: the denominator 1 - r^2 vanishes at r = 1 */
    L.model = CCAL_LENS_RATIONAL;
    L.k[0] = 0;
    L.k[5] = -1;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    assert_near(rv, 1, 8 * EPS);
    /* fisheye k1 = -0.2: 1 - 0.6 theta^2 = 0 at theta = sqrt(1/0.6) */
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_FISHEYE;
    L.k[0] = (ccal_real)-0.2;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    assert_near_rel(rv, tan(sqrt(1 / 0.6)), 64 * EPS);
    /* no fold: the search's end (pinhole and a mild barrel) */
    L.k[0] = 0;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    assert_near(rv, CCAL_LENS_R_MAX, 0);
    L.model = CCAL_LENS_NONE;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    assert_near(rv, CCAL_LENS_R_MAX, 0);
    /* folding at once */
    L.model = CCAL_LENS_RADTAN;
    L.k[0] = (ccal_real)-1e8;
    assert_status(ccal_lens_check(&L, &rv), CCAL_E_RANGE);
}

static void test_undistort_round_trip(void **state)
{
    test_rng g = {13};
    double worst = 0;
    int m, i, most = 0;
    (void)state;
    for (m = 0; m < 4; m++) {
        for (i = 0; i < 1000; i++) {
            ccal_lens L = random_lens(&g, models[m]);
            ccal_real rv, xn[2], xd[2], back[2], J[4];
            double r, a, cond;
            int it;
            assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
            r = fmin((double)rv, 2.0) * 0.98 * sqrt(test_uniform(&g));
            a = 6.283185307179586 * test_uniform(&g);
            xn[0] = (ccal_real)(r * cos(a));
            xn[1] = (ccal_real)(r * sin(a));
            assert_status(ccal_lens_distort(&L, xn, xd, J, NULL), CCAL_OK);
            if (ccal_lens_undistort(&L, rv, xd, back, 50, &it) != CCAL_OK) {
                print_message("model %d, r_valid %g: (%g, %g) not recovered\n", (int)L.model, (double)rv,
                              (double)xn[0], (double)xn[1]);
                fail();
            }
            most = it > most ? it : most;
            /* the inverse is good to its residual (8 EPS (1 + |xd|)) times
             * the inverse Jacobian's norm */
            cond = (fabs((double)J[0]) + fabs((double)J[1]) + fabs((double)J[2]) + fabs((double)J[3])) /
                   fabs((double)J[0] * (double)J[3] - (double)J[1] * (double)J[2]);
            worst = fmax(worst, fmax(fabs((double)(back[0] - xn[0])), fabs((double)(back[1] - xn[1]))) /
                                    (cond * (1 + r)));
        }
    }
    print_message("undistortion: worst error %.2e of the bound's scale, at most %d iterations\n",
                  worst, most);
    assert_true(worst < 32 * EPS);
    assert_true(most <= 20);
}

/* Strong lenses (coefficients up to several times a real lens's): a
 * random sweep inside the valid radius, and four cases a search over 2
 * million such lenses found where Newton from xd itself, or a Newton
 * iteration that insists on the residual test, got stuck: there distort's
 * own rounding errors are above the residual test's 8 eps (1 + |xd|) (|xd|
 * up to 300 next to the rational model's pole), and the iteration ends when
 * the Newton step is at rounding level instead. Every answer is checked by
 * distorting it again. The few failures of the sweep are lenses whose
 * tangential terms rival the radial ones, where the map is not one-to-one
 * although its radial part is (the valid radius looks at that only). */
static void test_undistort_strong_lenses(void **state)
{
    static const double cases[4][10] = {
        {0.68521471586321225, 0.83018822028776085, 0.024349061422678203, 0.016576565658476466,
         0.075551192893437646, -0.42102642307105775, -0.41586318049387222, 0.18162610879243635,
         127.49819069729804, -269.62749479787186},
        {0.11476609907800617, -0.06758149483594178, 0.02033776896788635, -0.01527261118882923,
         0.066716060422694345, 0.018198936021979417, 0.035398398775327244, -0.15056396352619117,
         5.4020886937908266, 77.413208329497579},
        {-0.10961239836626335, -0.29013243843341829, 0.0056649012168240257, 0.015483092232832264,
         0.11599744407739371, -0.40018665879042198, -0.20097448849164623, 0.012212237116048241,
         12.942102279783121, 25.782465989265177},
        {-0.34985762524877562, 0.90873182188194801, 0.019345714964133554, 0.021909475883892495,
         -0.085377546183475095, 0.13611998019559313, 0.27615500370792812, -0.42484915904926562,
         11.80786003938001, -58.452299348704209}};
    test_rng g = {14};
    int c, i, m, fails = 0, tried = 0;
    double worst = 0;
    (void)state;
    for (c = 0; c < 4; c++) {
        ccal_lens L;
        ccal_real rv, xd[2], xn[2], back[2];
        double e;
        int it, j;
        memset(&L, 0, sizeof L);
        L.model = CCAL_LENS_RATIONAL;
        for (j = 0; j < 8; j++) {
            L.k[j] = (ccal_real)cases[c][j];
        }
        xd[0] = (ccal_real)cases[c][8];
        xd[1] = (ccal_real)cases[c][9];
        assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
        assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_OK);
        assert_true(it < 50);
        assert_status(ccal_lens_distort(&L, xn, back, NULL, NULL), CCAL_OK);
        e = fmax(fabs((double)(back[0] - xd[0])), fabs((double)(back[1] - xd[1]))) /
            (EPS * (1 + hypot((double)xd[0], (double)xd[1])));
        print_message("strong lens %d: |xd| %.1f, %d iterations, residual %.1f eps (1 + |xd|)\n", c,
                      hypot((double)xd[0], (double)xd[1]), it, e);
        assert_true(e < 256); /* above the 8 of the residual test, at distort's rounding */
    }
    for (m = 1; m <= 2; m++) {
        for (i = 0; i < 20000; i++) {
            ccal_lens L;
            ccal_real rv, xs[2], xd[2], xn[2], back[2];
            double r, a, e;
            int it, j;
            memset(&L, 0, sizeof L);
            L.model = m == 1 ? CCAL_LENS_RADTAN : CCAL_LENS_RATIONAL;
            for (j = 0; j < 5; j++) {
                L.k[j] = (ccal_real)test_range(&g, -1, 1) * (ccal_real)(j < 2 ? 1.0 : (j < 4 ? 0.025 : 0.25));
            }
            for (j = 5; m == 2 && j < 8; j++) {
                L.k[j] = (ccal_real)test_range(&g, -0.5, 0.5);
            }
            if (ccal_lens_check(&L, &rv) != CCAL_OK) {
                continue;
            }
            r = 0.98 * (double)rv * sqrt(test_uniform(&g));
            a = 6.283185307179586 * test_uniform(&g);
            xs[0] = (ccal_real)(r * cos(a));
            xs[1] = (ccal_real)(r * sin(a));
            if (ccal_lens_distort(&L, xs, xd, NULL, NULL) != CCAL_OK) {
                continue;
            }
            tried++;
            if (ccal_lens_undistort(&L, rv, xd, xn, 50, &it) != CCAL_OK) {
                fails++;
                continue;
            }
            assert_status(ccal_lens_distort(&L, xn, back, NULL, NULL), CCAL_OK);
            e = fmax(fabs((double)(back[0] - xd[0])), fabs((double)(back[1] - xd[1])));
            worst = fmax(worst, e / (1 + hypot((double)xd[0], (double)xd[1])));
        }
    }
    print_message("strong lenses: %d of %d not undistorted; worst residual of the rest %.1f eps (1 + |xd|)\n",
                  fails, tried, worst / EPS);
    assert_true(tried > 30000);
    assert_true(fails <= tried / 2000); /* 0.05 % */
    /* as the four cases */
    assert_true(worst < 256 * EPS);
}

static void test_undistort_statuses(void **state)
{
    ccal_lens L;
    ccal_real rv, xd[2], xn[2];
    int it = -1;
    (void)state;
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_RADTAN;
    L.k[0] = (ccal_real)-0.5;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    /* the image of the valid disc ends at rho = sqrt(2/3) (1 - 1/3) = 0.544 */
    xd[0] = (ccal_real)0.6;
    xd[1] = 0;
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_E_RANGE);
    xd[0] = (ccal_real)0.54;
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_OK);
    assert_near(xn[0] * (1 - xn[0] * xn[0] / 2), 0.54, 16 * EPS);
    /* the radial part's inverse is the answer without tangential terms
     * (no step needed); with them, one Newton step from it is not enough */
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 1, &it), CCAL_OK);
    assert_int_equal(it, 0);
    L.k[2] = (ccal_real)0.01;
    xd[0] = (ccal_real)0.4;
    xd[1] = (ccal_real)0.1;
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 1, &it), CCAL_E_NOT_CONVERGED);
    assert_int_equal(it, 1);
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_OK);
    assert_true(it >= 2 && it <= 5);
    /* fisheye: theta_d beyond theta_valid's */
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_FISHEYE;
    L.k[0] = (ccal_real)-0.2;
    assert_status(ccal_lens_check(&L, &rv), CCAL_OK);
    xd[0] = (ccal_real)(sqrt(1 / 0.6) * (1 - 0.2 / 0.6) * 1.01);
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_E_RANGE);
    xd[0] = (ccal_real)(sqrt(1 / 0.6) * (1 - 0.2 / 0.6) * 0.9);
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_OK);
    /* bad input */
    assert_status(ccal_lens_undistort(NULL, rv, xd, xn, 50, &it), CCAL_E_INVALID);
    assert_status(ccal_lens_undistort(&L, 0, xd, xn, 50, &it), CCAL_E_INVALID);
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 0, &it), CCAL_E_INVALID);
    xd[1] = (ccal_real)NAN;
    assert_status(ccal_lens_undistort(&L, rv, xd, xn, 50, &it), CCAL_E_INVALID);
}

static void test_bad_lenses(void **state)
{
    ccal_lens L;
    ccal_real xn[2] = {(ccal_real)0.1, (ccal_real)0.2}, xd[2];
    (void)state;
    memset(&L, 0, sizeof L);
    L.model = (ccal_lens_model)7;
    assert_int_equal(ccal_lens_ncoef(L.model), -1);
    assert_status(ccal_lens_check(&L, NULL), CCAL_E_INVALID);
    assert_status(ccal_lens_distort(&L, xn, xd, NULL, NULL), CCAL_E_INVALID);
    L.model = CCAL_LENS_RADTAN;
    L.k[5] = (ccal_real)0.1; /* k4 belongs to the rational model */
    assert_status(ccal_lens_check(&L, NULL), CCAL_E_INVALID);
    L.k[5] = 0;
    L.k[1] = (ccal_real)INFINITY;
    assert_status(ccal_lens_check(&L, NULL), CCAL_E_INVALID);
    assert_status(ccal_lens_distort(&L, xn, xd, NULL, NULL), CCAL_E_INVALID);
    L.model = CCAL_LENS_FISHEYE;
    L.k[1] = 0;
    L.k[4] = (ccal_real)0.1; /* the fisheye has four */
    assert_status(ccal_lens_check(&L, NULL), CCAL_E_INVALID);
    L.k[4] = 0;
    assert_status(ccal_lens_check(NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_lens_distort(&L, NULL, xd, NULL, NULL), CCAL_E_INVALID);
    /* finite but absurd: the polynomial overflows */
    L.model = CCAL_LENS_RADTAN;
    L.k[4] = (ccal_real)TOL(1e300, 1e30); /* finite, near the top of each precision */
    xn[0] = (ccal_real)1e3;
    assert_status(ccal_lens_distort(&L, xn, xd, NULL, NULL), CCAL_E_RANGE);
    /* the rational model at its pole */
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_RATIONAL;
    L.k[5] = -1;
    xn[0] = 1;
    xn[1] = 0;
    assert_status(ccal_lens_distort(&L, xn, xd, NULL, NULL), CCAL_E_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_models_against_the_formulas),
        cmocka_unit_test(test_jacobians_against_central_differences),
        cmocka_unit_test(test_fisheye_near_the_axis),
        cmocka_unit_test(test_fisheye_zero_lens),
        cmocka_unit_test(test_valid_radius_closed_forms),
        cmocka_unit_test(test_undistort_round_trip),
        cmocka_unit_test(test_undistort_strong_lenses),
        cmocka_unit_test(test_undistort_statuses),
        cmocka_unit_test(test_bad_lenses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
