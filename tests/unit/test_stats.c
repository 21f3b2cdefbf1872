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

/* The F tail against independent forms: for d1 = 2 the closed form
 * (1 + 2x/d2)^(-d2/2); for d2 = 2 the closed form 1 - (d1 x/(d1 x + 2))^(d1/2);
 * for other pairs Simpson's rule on the density (the density of
 * F(d1, d2) in logs, 20000 panels on [x, x + 60 sd] plus the closed
 * d2 -> infinity check through the chi-square tail); and the edges. */
static double f_density(double t, int d1, int d2)
{
    const double a = 0.5 * d1, b = 0.5 * d2;
    return exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(d1 / (double)d2) + (a - 1) * log(t) -
               (a + b) * log1p(d1 * t / (double)d2));
}

static void test_f_sf(void **state)
{
    static const int pairs[][2] = {{7, 13}, {102, 918}, {3, 40}, {50, 5}, {1, 1}, {11, 4000}};
    static const double xs[] = {0.2, 0.9, 1.3, 2.5, 4.0};
    ccal_real p;
    int d2, k, q;
    (void)state;
    for (d2 = 1; d2 <= 1000; d2 = d2 * 3 + 1) {
        for (k = 0; k < 5; k++) {
            const double x = xs[k];
            assert_status(ccal_f_sf(&p, (ccal_real)x, 2, d2), CCAL_OK);
            assert_near_rel((double)p, pow(1 + 2 * x / d2, -0.5 * d2), TOLK(2000));
            assert_status(ccal_f_sf(&p, (ccal_real)x, d2, 2), CCAL_OK);
            assert_near_rel((double)p, 1 - pow(d2 * x / (d2 * x + 2), 0.5 * d2), TOLK(2000));
        }
    }
    for (q = 0; q < 6; q++) {
        const int a = pairs[q][0], b = pairs[q][1];
        for (k = 0; k < 5; k++) {
            /* Simpson on [x, x + L] in t = x + u^2 (the density's edge
             * at 0 and its tail: the integrand smooth in u) */
            const double x = xs[k], L = 400.0, U = sqrt(L);
            const int M = 20000;
            double sum = 0;
            int i;
            for (i = 0; i <= M; i++) {
                const double u = U * i / M, g = 2 * u * f_density(x + u * u, a, b);
                sum += (i == 0 || i == M ? 1 : (i % 2 ? 4 : 2)) * g;
            }
            sum *= U / M / 3;
            assert_status(ccal_f_sf(&p, (ccal_real)x, a, b), CCAL_OK);
            /* the quadrature's own error is below 2e-12 (seen) here except for
             * (1, 1) and (50, 5), whose tails beyond x + 400 (about
             * 0.03 and 1e-5) are cut: those checks are against the cut
             * integral plus the tail bound */
            if (a == 1 && b == 1) {
                /* closed form: P = 1 - (2/pi) atan(sqrt(x)) */
                assert_near_rel((double)p, 1 - 2 / PI_D * atan(sqrt(x)), TOLK(2000));
            } else if (b == 5) {
                assert_true((double)p >= sum - TOLK(2000) && (double)p <= sum + 2e-5);
            } else {
                /* the tail's leading factor carries the rounding of its
                 * log-gamma terms (about 2700 for (102, 918)): 8 EPS each */
                const double lg = fabs(lgamma(0.5 * (a + b))) + fabs(lgamma(0.5 * a)) + fabs(lgamma(0.5 * b));
                assert_near_rel((double)p, sum, TOLP(2e-11, 2000) + 8 * EPS * lg);
            }
        }
    }
    /* a large d2: the chi-square tail of d1 x (relative 1e-3 at d2 = 1e5) */
    {
        ccal_real c;
        assert_status(ccal_f_sf(&p, (ccal_real)1.3, 20, CCAL_CHI2_MAX_DOF), CCAL_OK);
        assert_status(ccal_chi2_sf(&c, (ccal_real)26, 20), CCAL_OK);
        assert_near_rel((double)p, (double)c, 2e-3);
    }
    assert_status(ccal_f_sf(&p, 0, 3, 4), CCAL_OK);
    assert_true(p == 1);
    assert_status(ccal_f_sf(&p, -2, 3, 4), CCAL_OK);
    assert_true(p == 1);
    assert_status(ccal_f_sf(&p, (ccal_real)1e30, 3, 4), CCAL_OK);
    assert_true((double)p < 1e-40 || p == 0);
    assert_status(ccal_f_sf(NULL, 1, 3, 4), CCAL_E_INVALID);
    assert_status(ccal_f_sf(&p, (ccal_real)NAN, 3, 4), CCAL_E_INVALID);
    assert_status(ccal_f_sf(&p, 1, 0, 4), CCAL_E_INVALID);
    assert_status(ccal_f_sf(&p, 1, 3, 0), CCAL_E_INVALID);
    assert_status(ccal_f_sf(&p, 1, 3, CCAL_CHI2_MAX_DOF + 1), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chi2_sf_closed_forms),
        cmocka_unit_test(test_chi2_sf_edges),
        cmocka_unit_test(test_outlier_flags_rate),
        cmocka_unit_test(test_f_sf),
    };
    return cmocka_run_group_tests_name("stats", tests, NULL, NULL);
}
