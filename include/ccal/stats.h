/* SPDX-License-Identifier: MIT */
/* cornercal stats: is a fit consistent with the stated pixel noise, and
 * which observations are outliers. Both use the chi-square distribution of
 * squared normalised residuals e^T W e / sigma^2 (W the inverse
 * observation covariance in sigma units; W = I when no weights). */
#ifndef CCAL_STATS_H
#define CCAL_STATS_H

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest degrees of freedom ccal_chi2_sf accepts (its series needs about
 * sqrt(74 dof) terms; this keeps them under its cap of 4000). */
#define CCAL_CHI2_MAX_DOF 100000

/* *p = P(chi2_dof >= x), the upper tail of the chi-square distribution
 * with dof degrees of freedom (the regularised upper incomplete gamma
 * function Q(dof/2, x/2): for even dof <= 200 its finite sum
 * e^(-x/2) sum_(i < dof/2) (x/2)^i / i! while e^(-x/2) is a normal number,
 * otherwise its series below x/2 < dof/2 + 1 and its continued fraction
 * above, each stopped at the precision's epsilon).
 * x <= 0 gives 1. CCAL_E_INVALID for NULL, a non-finite x, dof < 1 or
 * dof > CCAL_CHI2_MAX_DOF. */
ccal_status ccal_chi2_sf(ccal_real *p, ccal_real x, int dof);

/* *p = P(F_(d1,d2) >= x), the upper tail of Fisher's F distribution with
 * d1 and d2 degrees of freedom: the ratio of two independent chi-squares
 * each over its dof, e.g. one group's residual variance over another's
 * (ccal_calibrate's test of a view against the others). Computed as
 * I_z(d2/2, d1/2), z = d2 / (d2 + d1 x), the regularised incomplete beta
 * function by its continued fraction (at most 4000 terms: CCAL_E_NOT_CONVERGED
 * beyond), stopped at the precision's epsilon. x <= 0 gives 1.
 * CCAL_E_INVALID for NULL, a non-finite x, or d1, d2 outside
 * 1..CCAL_CHI2_MAX_DOF. */
ccal_status ccal_f_sf(ccal_real *p, ccal_real x, int d1, int d2);

/* Flags the outliers among n residuals resid (n,2) (px): flag[i] = 1 when
 * s_i = e_i^T W_i e_i / sigma_px^2 > -2 ln(alpha), the chi-square (2 dof)
 * quantile at 1 - alpha, else 0. So an observation that does have the
 * stated noise is flagged with probability alpha (alpha = 1e-3: beyond
 * 3.72 sigma). w (n,3) [w_uu, w_uv, w_vv] of W_i as in ccal_refine, or
 * NULL for W_i = I; *count (may be NULL) receives the number flagged.
 * CCAL_E_INVALID for NULL, n < 0, non-finite input, sigma_px <= 0, alpha
 * outside (0, 1) or a weight matrix that is not positive definite. */
ccal_status ccal_outlier_flags(unsigned char *flag, int *count, const ccal_real *resid,
                               const ccal_real *w, int n, ccal_real sigma_px, ccal_real alpha);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_STATS_H */
