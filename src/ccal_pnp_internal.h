/* SPDX-License-Identifier: MIT */
/* P3P's solution list and EPnP's refinement of its kernel combination,
 * for the unit tests (internal, not installed). */
#ifndef CCAL_PNP_INTERNAL_H
#define CCAL_PNP_INTERNAL_H

#include "ccal/pnp.h"
#include "ccal_internal.h"

/* Adds the pose (rv, t) to the count solutions in rvec, tvec unless one of
 * them is the same to sqrt(eps) (the sum of the absolute differences
 * against sqrt(eps) (1 + |t|_1): one solution reached from two roots) or
 * CCAL_P3P_MAX are kept already; returns the new count. */
int ccal_p3p_keep_(ccal_real rvec[3 * CCAL_P3P_MAX], ccal_real tvec[3 * CCAL_P3P_MAX], int count,
                   const ccal_real rv[3], const ccal_real t[3]);

/* L (6 x 10) and rho (6) of EPnP's distance equations L b(beta) = rho
 * over the control-point pairs (0 1) (0 2) (0 3) (1 2) (1 3) (2 3): for
 * the camera-frame control points c_j = sum_k beta_k v_k[j], v_k the
 * columns col[k] of V (12 x 12, row-major; rows 3 j .. 3 j + 2 are point
 * j), L_i b(beta) = |c_a - c_b|^2, and rho_i = |cw_a - cw_b|^2 for the
 * world control points cw (4 x 3). */
void ccal_epnp_l_(ccal_real L[60], ccal_real rho[6], const ccal_real *V, const int col[4], const ccal_real cw[12]);

/* The betas of the kernel combination, Gauss-Newton on the six distance
 * equations L b(beta) = rho (L 6 rows of 10, b = [b11 b12 b22 b13 b23 b33
 * b14 b24 b34 b44], b_jk = beta_j beta_k): at most 5 steps, each kept only
 * if it lowers the squared residual; returns the steps kept. */
int ccal_epnp_gn_(ccal_real beta[4], const ccal_real L[60], const ccal_real rho[6]);

#endif
