/* SPDX-License-Identifier: MIT */
/* EPnP's refinement of its kernel combination, for the unit tests
 * (internal, not installed). */
#ifndef CCAL_PNP_INTERNAL_H
#define CCAL_PNP_INTERNAL_H

#include "ccal_internal.h"

/* The betas of the kernel combination, Gauss-Newton on the six distance
 * equations L b(beta) = rho (L 6 rows of 10, b = [b11 b12 b22 b13 b23 b33
 * b14 b24 b34 b44], b_jk = beta_j beta_k): at most 5 steps, each kept only
 * if it lowers the squared residual; returns the steps kept. */
int ccal_epnp_gn_(ccal_real beta[4], const ccal_real L[60], const ccal_real rho[6]);

#endif
