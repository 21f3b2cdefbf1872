/* SPDX-License-Identifier: MIT */
/* Chi-square tail against its closed forms for whole and half-integer
 * shapes, and the outlier bound's false-flag rate by Monte Carlo. */
#include <string.h>

#include "test_util.h"
#include "ccal/stats.h"

/* Q(k/2, x/2) in double from the finite sums (independent of the
 * series / continued fraction under test):
 *   k even: e^{-x/2} sum_{i < k/2} (x/2)^i / i!
 *   k odd:  erfc(sqrt(x/2)) + e^{-x/2} sum_{i=1}^{(k-1)/2} (x/2)^{i-1/2} / Gamma(i+1/2) */
static double chi2_sf_ref(double x, int k)
{
    const double h = x / 2.0;
    double term, sum;
    int i;
    if (k % 2 == 0) {
        term = exp(-h);
        sum = term;
        for (i = 1; i < k / 2; i++) {
            term *= h / (double)i;
            sum += term;
        }
        return sum;
    }
    sum = erfc(sqrt(h));
    term = exp(-h) * sqrt(h) / tgamma(1.5); /* i = 1 */
    for (i = 1; i <= (k - 1) / 2; i++) {
        sum += term;
        term *= h / ((double)i + 0.5);
    }
    return sum;
}

static void test_chi2_sf_closed_forms(void **state)
{
    double worst = 0;
    int k, j;
    (void)state;
    for (k = 1; k <= 80; k++) {
        for (j = 1; j <= 60; j++) {
            /* both branches: x/2 below and above k/2 + 1 */
            const double x = (double)k * 0.05 * (double)j;
            const double ref = chi2_sf_ref(x, k);
            ccal_real p = -1;
            double err;
            assert_status(ccal_chi2_sf(&p, (ccal_real)x, k), CCAL_OK);
            /* relative to the larger of the tail and its complement: the
             * series gives Q as 1 - P; about 40 terms of rounding each */
            err = fabs((double)p - ref) / fmin(1.0, fmax(ref, 1e-3));
            worst = err > worst ? err : worst;
            if (ref > 1e-30) {
                assert_near((double)p, ref, TOLK(500) * fmax(ref, 1e-3));
            }
        }
    }
    /* just past the even-dof sum's range (e^(-x/2) near the smallest
     * normal): the continued fraction instead, against the same closed form */
    for (k = 2; k <= 8; k += 2) {
        const double x = 2.0 * (TOL(700.0, 80.0) + 0.5), ref = chi2_sf_ref(x, k);
        ccal_real p = -1;
        assert_status(ccal_chi2_sf(&p, (ccal_real)x, k), CCAL_OK);
        assert_near_rel((double)p / ref, 1.0, TOLK(500));
    }
    print_message("chi2_sf worst scaled error %.3g (%.1f eps)\n", worst, worst / EPS);
    /* the argument's own rounding dominates in float, where x carries eps x */
}

static void test_chi2_sf_edges(void **state)
{
    ccal_real p = -1;
    (void)state;
    assert_status(ccal_chi2_sf(&p, 0, 3), CCAL_OK);
    assert_true(p == 1);
    assert_status(ccal_chi2_sf(&p, -2, 3), CCAL_OK);
    assert_true(p == 1);
    /* the median of chi2_dof is near dof (1 - 2/(9 dof))^3 (Wilson-Hilferty) */
    assert_status(ccal_chi2_sf(&p, (ccal_real)(20000.0 * pow(1.0 - 2.0 / 180000.0, 3)), 20000), CCAL_OK);
    assert_near((double)p, 0.5, TOL(1e-4, 1e-2));
    assert_status(ccal_chi2_sf(&p, (ccal_real)1e6, CCAL_CHI2_MAX_DOF), CCAL_OK);
    assert_true((double)p >= 0 && (double)p < 1e-30);
    /* a probability: the even-dof sum of terms rounds above 1 for small x
     * (dof 200, x = 8e-4 gives 1 + 2e-16 unclamped); it must not show */
    {
        int dof, e, above = 0;
        for (dof = 2; dof <= 200; dof += 2) {
            for (e = 1; e < 400; e++) {
                assert_status(ccal_chi2_sf(&p, (ccal_real)(2.0 * pow(10.0, -e / 20.0)), dof), CCAL_OK);
                above += !((double)p <= 1.0 && (double)p > 0.0);
            }
        }
        assert_int_equal(above, 0);
    }
    assert_status(ccal_chi2_sf(NULL, 1, 3), CCAL_E_INVALID);
    assert_status(ccal_chi2_sf(&p, (ccal_real)NAN, 3), CCAL_E_INVALID);
    assert_status(ccal_chi2_sf(&p, (ccal_real)INFINITY, 3), CCAL_E_INVALID);
    assert_status(ccal_chi2_sf(&p, 1, 0), CCAL_E_INVALID);
    assert_status(ccal_chi2_sf(&p, 1, CCAL_CHI2_MAX_DOF + 1), CCAL_E_INVALID);
}

/* Gaussian residuals of the stated sigma are flagged at rate alpha; with
 * a correlated W the same holds for residuals of covariance W^-1. */
static void test_outlier_flags_rate(void **state)
{
    enum { N = 20000 };
    static ccal_real e[2 * N], w[3 * N];
    static unsigned char flag[N];
    const double sigma = 1.7, alpha = 0.01;
    test_rng rng = {0x5eedULL};
    int i, count = -1, pass;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        for (i = 0; i < N; i++) {
            const double g0 = test_gauss(&rng), g1 = test_gauss(&rng);
            if (pass == 0) {
                e[2 * i] = (ccal_real)(sigma * g0);
                e[2 * i + 1] = (ccal_real)(sigma * g1);
            } else {
                /* covariance S = sigma^2 [4 1.2; 1.2 1] = L L^T, W = S^-1 sigma^2 */
                const double l00 = 2.0, l10 = 0.6, l11 = 0.8;
                const double det = 4.0 - 1.44;
                e[2 * i] = (ccal_real)(sigma * l00 * g0);
                e[2 * i + 1] = (ccal_real)(sigma * (l10 * g0 + l11 * g1));
                w[3 * i] = (ccal_real)(1.0 / det);
                w[3 * i + 1] = (ccal_real)(-1.2 / det);
                w[3 * i + 2] = (ccal_real)(4.0 / det);
            }
        }
        assert_status(ccal_outlier_flags(flag, &count, e, pass ? w : NULL, N, (ccal_real)sigma,
                                         (ccal_real)alpha),
                      CCAL_OK);
        /* binomial: N alpha = 200, sd 14.1; 4 sd */
        assert_in_range(count, 200 - 57, 200 + 57);
    }
    /* exactly at the bound is not flagged, just beyond it is */
    e[0] = (ccal_real)(sigma * sqrt(-2.0 * log(alpha)) * 0.999);
    e[1] = 0;
    e[2] = (ccal_real)(sigma * sqrt(-2.0 * log(alpha)) * 1.001);
    e[3] = 0;
    assert_status(ccal_outlier_flags(flag, &count, e, NULL, 2, (ccal_real)sigma, (ccal_real)alpha), CCAL_OK);
    assert_int_equal(flag[0], 0);
    assert_int_equal(flag[1], 1);
    assert_int_equal(count, 1);
    /* s exactly the bound (W = diag(b, 1), e = (1, 0)): not flagged */
    {
        const ccal_real a = (ccal_real)0.01;
#if CCAL_REAL_IS_FLOAT
        const ccal_real b = -(ccal_real)2 * logf(a);
#else
        const ccal_real b = -(ccal_real)2 * log(a);
#endif
        ccal_real wq[3];
        wq[0] = b;
        wq[1] = 0;
        wq[2] = 1;
        e[0] = 1;
        e[1] = 0;
        assert_status(ccal_outlier_flags(flag, &count, e, wq, 1, 1, a), CCAL_OK);
        assert_int_equal(flag[0], 0);
        e[0] = (ccal_real)1.0001;
        assert_status(ccal_outlier_flags(flag, &count, e, wq, 1, 1, a), CCAL_OK);
        assert_int_equal(flag[0], 1);
    }
    assert_status(ccal_outlier_flags(flag, NULL, e, NULL, 0, 1, (ccal_real)0.5), CCAL_OK);
    assert_status(ccal_outlier_flags(NULL, NULL, e, NULL, 2, 1, (ccal_real)0.5), CCAL_E_INVALID);
    assert_status(ccal_outlier_flags(flag, NULL, e, NULL, -1, 1, (ccal_real)0.5), CCAL_E_INVALID);
    assert_status(ccal_outlier_flags(flag, NULL, e, NULL, 2, 0, (ccal_real)0.5), CCAL_E_INVALID);
    assert_status(ccal_outlier_flags(flag, NULL, e, NULL, 2, 1, 0), CCAL_E_INVALID);
    assert_status(ccal_outlier_flags(flag, NULL, e, NULL, 2, 1, 1), CCAL_E_INVALID);
    w[0] = -1;
    assert_status(ccal_outlier_flags(flag, NULL, e, w, 2, 1, (ccal_real)0.5), CCAL_E_INVALID);
    e[1] = (ccal_real)NAN;
    assert_status(ccal_outlier_flags(flag, NULL, e, NULL, 2, 1, (ccal_real)0.5), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chi2_sf_closed_forms),
        cmocka_unit_test(test_chi2_sf_edges),
        cmocka_unit_test(test_outlier_flags_rate),
    };
    return cmocka_run_group_tests_name("stats", tests, NULL, NULL);
}
