/* SPDX-License-Identifier: MIT */
/* cornercal dlt: the classic 11-parameter direct linear transformation
 * (Kaneko & Ikemoto 2002 §4, eq 14-15) and its decomposition into a camera,
 * to start the refinement.
 *   u = (L1 x + L2 y + L3 z + L4) / (L9 x + L10 y + L11 z + 1)
 *   v = (L5 x + L6 y + L7 z + L8) / (L9 x + L10 y + L11 z + 1) */
#ifndef CCAL_DLT_H
#define CCAL_DLT_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Caller-owned workspace (the 11 x 11 normal equations). */
typedef struct ccal_dlt_ws {
    ccal_real N[121], g[11];
} ccal_dlt_ws;

/* L (11) from n >= 6 known, non-coplanar points X (n,3) and their images uv
 * (n,2), by the normal equations of the linearised (14) (as printed: X =
 * (D^T D)^-1 D^T C) after Hartley normalisation of both point sets (centroid
 * at 0, mean distance sqrt(3) resp. sqrt(2)) for conditioning. rms_px (may be
 * NULL): RMS reprojection residual of the result.
 * CCAL_E_INVALID for n < 6 or NaN/Inf input; CCAL_E_DEGENERATE when the
 * points are (nearly) coplanar (the smallest spread below 1e-6 of the largest,
 * 1e-3 in float) or the system is singular. */
ccal_status ccal_dlt_solve(ccal_real L[11], ccal_real *rms_px, ccal_dlt_ws *ws, const ccal_real *X,
                           const ccal_real *uv, int n);

/* The camera of L: P = [L1 L2 L3 L4; L5 L6 L7 L8; L9 L10 L11 1] = K R [I | -O]
 * by an RQ decomposition of P's left 3x3 (sign fixed so that the points are in
 * front and det R = +1): cu, cv, f, p from K, the rotation and translation
 * from R and O. *skew (may be NULL) receives K's skew term over f, which the
 * canonical camera does not model (near 0 for a real camera).
 * CCAL_E_DEGENERATE when P's left 3x3 is singular. */
ccal_status ccal_dlt_camera(ccal_camera *cam, ccal_real *skew, const ccal_real L[11]);

/* A Kaneko start from L: R and O of the decomposition, B = f (1 + p) / 2
 * (the Kaneko model has unit aspect and the board centre as principal
 * point; the refinement absorbs the rest). */
ccal_status ccal_dlt_kaneko(ccal_kaneko_camera *kc, const ccal_real L[11]);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_DLT_H */
