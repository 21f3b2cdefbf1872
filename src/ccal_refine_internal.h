/* SPDX-License-Identifier: MIT */
/* Shared by refine.c and uncertainty.c (not installed). */
#ifndef CCAL_REFINE_INTERNAL_H
#define CCAL_REFINE_INTERNAL_H

#include "ccal/camera.h"
#include "ccal/refine.h"
#include "ccal_internal.h"

/* The default relative cost decrease at which a damped least-squares fit
 * stops (ccal_refine, ccal_calibrate). */
#if CCAL_REAL_IS_FLOAT
#define CCAL_LM_FTOL_ CCAL_R(1e-6)
#else
#define CCAL_LM_FTOL_ CCAL_R(1e-12)
#endif

/* A refine/kaneko configuration is valid (NULL is). */
int ccal_lm_cfg_ok_(const ccal_refine_cfg *cfg);
/* The configuration with its zero fields replaced by the defaults given
 * (lambda0: 1e-3). */
void ccal_lm_settings_(const ccal_refine_cfg *cfg, int def_iter, ccal_real def_ftol,
                       ccal_real def_xtol, int *max_iter, ccal_real *ftol, ccal_real *xtol,
                       ccal_real *lambda);
/* The cost of an exact fit at the rounding level of n observations (u, v)
 * whose largest magnitude is uvmax: 2n (8 eps (uvmax + 1))^2. */
ccal_real ccal_floor_cost_(ccal_real uvmax, int n);

/* Free parameter indices of a mask (ascending); returns their number, or -1
 * for an empty mask or bits beyond 17. */
int ccal_mask_indices_(int idx[CCAL_REFINE_NPARAM], unsigned mask);

/* Adds one observation to N (nf,nf; upper triangle), g (nf) and the costs:
 * e = project(X) - uv (uv NULL: e = 0, only N is meaningful), weighted by
 * W = [w0 w1; w1 w2] (w NULL: identity). *cost += e^T W e, *ssq += e^T e.
 * N and g are both NULL (cost only) or both given; the upper triangle of
 * N is filled. local_rot: see ccal_camera_jac_ (prep
 * then needs no dR_dr). CCAL_E_BEHIND for z <= 0. */
ccal_status ccal_refine_accum_(ccal_real *N, ccal_real *g, ccal_real *cost, ccal_real *ssq,
                               const ccal_camera_prep *prep, const ccal_real X[3],
                               const ccal_real *uv, const ccal_real *w, const int *idx, int nf,
                               int local_rot);

/* Parameter vector [cu cv f p r t k] of a camera and back. */
void ccal_cam_get_(ccal_real x[CCAL_REFINE_NPARAM], const ccal_camera *c);
void ccal_cam_set_(ccal_camera *c, const ccal_real x[CCAL_REFINE_NPARAM]);

/* Inverts the symmetric positive-definite nf x nf matrix N (upper triangle
 * filled) into inv, via a scaled Cholesky; A is scratch (nf*nf).
 * CCAL_E_DEGENERATE when singular (*rank set when not NULL). */
ccal_status ccal_spd_inverse_(ccal_real *inv, ccal_real *A, const ccal_real *N, int nf, int *rank);

#endif
