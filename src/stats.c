/* SPDX-License-Identifier: MIT */
/* Chi-square tail and outlier flags; see ccal/stats.h. */
#include "ccal/stats.h"
#include "ccal_internal.h"

#define GAMMA_CAP_ 4000

/* Q(a, x), the regularised upper incomplete gamma function, x > 0. */
static ccal_status gamma_q_(ccal_real *q, ccal_real a, ccal_real x)
{
    /* the common factor x^a e^-x / Gamma(a), in logs so large a cannot overflow */
    const ccal_real lead = ccal_exp_(a * ccal_log_(x) - x - ccal_lgamma_(a));
    int i;
    if (x < a + CCAL_R(1)) {
        /* P(a, x) = lead sum_k x^k / (a (a+1) ... (a+k)) */
        ccal_real term = CCAL_R(1) / a, sum = term, ap = a;
        for (i = 0; i < GAMMA_CAP_; i++) {
            ap += CCAL_R(1);
            term *= x / ap;
            sum += term;
            if (term <= sum * CCAL_EPS_) {
                ccal_real p = sum * lead;
                *q = p < CCAL_R(1) ? CCAL_R(1) - p : CCAL_R(0);
                return CCAL_OK;
            }
        }
    } else {
        /* Q(a, x) = lead / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...)),
         * evaluated by the modified Lentz method */
        const ccal_real tiny = CCAL_REAL_MIN_ / CCAL_EPS_;
        ccal_real b = x + CCAL_R(1) - a, c = CCAL_R(1) / tiny, d = CCAL_R(1) / b, h = d;
        for (i = 1; i <= GAMMA_CAP_; i++) {
            const ccal_real an = -(ccal_real)i * ((ccal_real)i - a);
            ccal_real del;
            b += CCAL_R(2);
            d = an * d + b;
            d = ccal_fabs_(d) < tiny ? tiny : d;
            c = b + an / c;
            c = ccal_fabs_(c) < tiny ? tiny : c;
            d = CCAL_R(1) / d;
            del = d * c;
            h *= del;
            if (ccal_fabs_(del - CCAL_R(1)) <= CCAL_EPS_) {
                *q = lead * h;
                return CCAL_OK;
            }
        }
    }
    return CCAL_E_NOT_CONVERGED;
}

#if CCAL_REAL_IS_FLOAT
#define EXP_ARG_MAX_ CCAL_R(80) /* e^-80 is still a normal float */
#else
#define EXP_ARG_MAX_ CCAL_R(700)
#endif

ccal_status ccal_chi2_sf(ccal_real *p, ccal_real x, int dof)
{
    const ccal_real h = CCAL_R(0.5) * x;
    CCAL_CHECK_(p != NULL && isfinite(x) && dof >= 1 && dof <= CCAL_CHI2_MAX_DOF);
    if (x <= CCAL_R(0)) {
        *p = CCAL_R(1);
        return CCAL_OK;
    }
    if ((dof & 1) == 0 && dof <= 200 && h <= EXP_ARG_MAX_) {
        /* even dof (every pose or camera fit of 2n pixels minus an even
         * parameter count): the finite sum e^-h sum_{i < dof/2} h^i / i!,
         * each term from the last, none above 1 */
        ccal_real term = ccal_exp_(-h), sum = term;
        int i;
        for (i = 1; i < dof / 2; i++) {
            term *= h / (ccal_real)i;
            sum += term;
        }
        *p = sum < CCAL_R(1) ? sum : CCAL_R(1);
        return CCAL_OK;
    }
    return gamma_q_(p, CCAL_R(0.5) * (ccal_real)dof, h);
}

/* I_x(a, b), the regularised incomplete beta function, 0 < x < 1, by its
 * continued fraction (DLMF 8.17.22) where that converges fast,
 * x < (a + 1) / (a + b + 2), else by 1 - I_(1-x)(b, a) */
static ccal_status beta_i_(ccal_real *out, ccal_real a, ccal_real b, ccal_real x)
{
    const ccal_real tiny = CCAL_REAL_MIN_ / CCAL_EPS_;
    const int flip = x >= (a + CCAL_R(1)) / (a + b + CCAL_R(2));
    ccal_real c = CCAL_R(1), d, h, lead;
    int m;
    if (flip) {
        const ccal_real t = a;
        a = b;
        b = t;
        x = CCAL_R(1) - x;
    }
    /* x^a (1 - x)^b / (a B(a, b)), in logs */
    lead = ccal_exp_(a * ccal_log_(x) + b * ccal_log_(CCAL_R(1) - x) + ccal_lgamma_(a + b) - ccal_lgamma_(a) -
                     ccal_lgamma_(b)) / a;
    d = CCAL_R(1) - (a + b) * x / (a + CCAL_R(1));
    d = CCAL_R(1) / (ccal_fabs_(d) < tiny ? tiny : d);
    h = d;
    for (m = 1; m <= GAMMA_CAP_; m++) {
        const ccal_real rm = (ccal_real)m, m2 = CCAL_R(2) * rm;
        ccal_real an = rm * (b - rm) * x / ((a + m2 - CCAL_R(1)) * (a + m2)), del;
        d = CCAL_R(1) + an * d;
        d = CCAL_R(1) / (ccal_fabs_(d) < tiny ? tiny : d);
        c = CCAL_R(1) + an / c;
        c = ccal_fabs_(c) < tiny ? tiny : c;
        h *= d * c;
        an = -(a + rm) * (a + b + rm) * x / ((a + m2) * (a + m2 + CCAL_R(1)));
        d = CCAL_R(1) + an * d;
        d = CCAL_R(1) / (ccal_fabs_(d) < tiny ? tiny : d);
        c = CCAL_R(1) + an / c;
        c = ccal_fabs_(c) < tiny ? tiny : c;
        del = d * c;
        h *= del;
        if (ccal_fabs_(del - CCAL_R(1)) <= CCAL_EPS_) {
            const ccal_real v = lead * h;
            *out = flip ? (v < CCAL_R(1) ? CCAL_R(1) - v : CCAL_R(0)) : (v < CCAL_R(1) ? v : CCAL_R(1));
            return CCAL_OK;
        }
    }
    return CCAL_E_NOT_CONVERGED;
}

ccal_status ccal_f_sf(ccal_real *p, ccal_real x, int d1, int d2)
{
    CCAL_CHECK_(p != NULL && isfinite(x) && d1 >= 1 && d2 >= 1 && d1 <= CCAL_CHI2_MAX_DOF &&
                d2 <= CCAL_CHI2_MAX_DOF);
    if (x <= CCAL_R(0)) {
        *p = CCAL_R(1);
        return CCAL_OK;
    }
    {
        /* P(F >= x) = I_z(d2/2, d1/2), z = d2 / (d2 + d1 x) */
        const ccal_real r1 = (ccal_real)d1, r2 = (ccal_real)d2, z = r2 / (r2 + r1 * x);
        if (!(z > CCAL_R(0))) {
            *p = CCAL_R(0); /* x beyond the range: the tail is 0 to rounding */
            return CCAL_OK;
        }
        return beta_i_(p, CCAL_R(0.5) * r2, CCAL_R(0.5) * r1, z);
    }
}

ccal_status ccal_outlier_flags(unsigned char *flag, int *count, const ccal_real *resid,
                               const ccal_real *w, int n, ccal_real sigma_px, ccal_real alpha)
{
    ccal_real bound;
    int i, m = 0;
    CCAL_CHECK_(flag != NULL && resid != NULL && n >= 0 && isfinite(sigma_px) &&
                sigma_px > CCAL_R(0) && alpha > CCAL_R(0) && alpha < CCAL_R(1));
    CCAL_CHECK_(ccal_finite_n_(resid, (size_t)n * 2u) && ccal_weights_ok_(w, n));
    /* chi-square with 2 dof: P(s > b) = exp(-b / 2) */
    bound = -CCAL_R(2) * ccal_log_(alpha) * sigma_px * sigma_px;
    for (i = 0; i < n; i++) {
        const ccal_real e0 = resid[2 * i], e1 = resid[2 * i + 1];
        const ccal_real s = w == NULL ? e0 * e0 + e1 * e1
                                      : w[3 * i] * e0 * e0 + CCAL_R(2) * w[3 * i + 1] * e0 * e1 +
                                            w[3 * i + 2] * e1 * e1;
        flag[i] = (unsigned char)(s > bound);
        m += flag[i];
    }
    if (count != NULL) {
        *count = m;
    }
    return CCAL_OK;
}
