/* SPDX-License-Identifier: MIT */
/* cornercal triangulate: 3-D points from k >= 2 calibrated cameras with
 * their covariance, the paper's quantisation compensation (Kaneko & Ikemoto
 * 2002 eq 10-12), and the 3-D line fit of a trajectory (eq 13). */
#ifndef CCAL_TRIANGULATE_H
#define CCAL_TRIANGULATE_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"
#include "ccal/refine.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CCAL_TRI_MAX_VIEWS CCAL_MAX_CAMERAS

/* Linear estimate: each view gives two equations linear in X,
 * (u - cu) z_c = f x_c and (v - cv) z_c = f p y_c, solved by least squares.
 * cams (k), uv (k,2), 2 <= k <= CCAL_TRI_MAX_VIEWS.
 * CCAL_E_DEGENERATE when the cameras share (nearly) one centre (baseline below
 * 1e-9 of the distance, 1e-5 in float) or the rays are (nearly) parallel;
 * CCAL_E_BEHIND when the point is behind a camera. A camera with a lens
 * has its observation undistorted first (ccal_camera_normalise, at most 50
 * steps): CCAL_E_RANGE / CCAL_E_NOT_CONVERGED from there. */
ccal_status ccal_triangulate_linear(ccal_real X[3], const ccal_camera *cams, const ccal_real *uv,
                                    int k);

typedef struct ccal_tri_result {
    ccal_status status;
    int iterations;
    ccal_real rms_px;       /* reprojection residual at the estimate */
    ccal_real angle_rad;    /* the largest angle between two of the rays: near 0 = weak */
} ccal_tri_result;

/* The linear estimate refined by Gauss-Newton on the reprojection error (at
 * most max_iter iterations, 0: 20), the point's covariance cov (3,3) (may be
 * NULL) from isotropic pixel noise sigma_px and, when cam_cov is not NULL,
 * from the cameras' covariances too: cam_cov is their joint covariance
 * (np k, np k), row-major, np = cam_np parameters per camera, camera i's at
 * rows and columns np i .. np i + np - 1, in ccal_refine's order:
 *   cam_np = CCAL_REFINE_NPARAM (18): [cu cv f p r t] and the lens's
 *     CCAL_LENS_NK coefficients (a camera's ccal_refine_covariance is its
 *     diagonal block as it stands);
 *   cam_np = CCAL_CAM_NPARAM (10): [cu cv f p r t] only, the lens
 *     coefficients taken as exact.
 * Cameras estimated together (ccal_kaneko, a multi-camera calibration) are
 * correlated through the points they share: pass the off-diagonal blocks,
 * or zeros for independent cameras. First order, the calibration
 * independent of the pixel noise:
 *   (J^T J)^-1 J^T (sigma^2 I + J_c S J_c^T) J (J^T J)^-1.
 * cam_np is ignored when cam_cov is NULL. Statuses of
 * ccal_triangulate_linear, plus CCAL_E_NOT_CONVERGED; CCAL_E_INVALID when
 * cam_np is neither 10 nor 18 or cam_cov cannot be a covariance (negative
 * variance, |correlation| > 1); CCAL_E_RANGE when the result overflows. */
ccal_status ccal_triangulate(ccal_real X[3], ccal_real cov[9], ccal_tri_result *res,
                             const ccal_camera *cams, const ccal_real *uv, int k,
                             ccal_real sigma_px, const ccal_real *cam_cov, int cam_np,
                             int max_iter);

/* ccal_triangulate_linear and ccal_triangulate through cameras prepared
 * once by the caller (ccal_camera_prepare, preps (k)): the same results,
 * without preparing each camera again for every point -- for tracks of many
 * points through the same cameras. The preps are trusted as prepared. */
ccal_status ccal_triangulate_linear_prepared(ccal_real X[3], const ccal_camera_prep *preps,
                                             const ccal_real *uv, int k);
ccal_status ccal_triangulate_prepared(ccal_real X[3], ccal_real cov[9], ccal_tri_result *res,
                                      const ccal_camera_prep *preps, const ccal_real *uv, int k,
                                      ccal_real sigma_px, const ccal_real *cam_cov, int cam_np,
                                      int max_iter);

/* The paper's quantisation compensation for two Kaneko cameras A and B
 * (eq 10-12), taken literally: the image coordinates (X_A, Z_A, X_B, Z_B) and
 * depths (Y*_A, Y*_B) are the unknowns, f = p_A - p_B of eq (6) must vanish,
 * and the minimum-norm Gauss-Newton correction is iterated from the
 * measured values (which is what the paper's DFP from them does). corr (4)
 * (may be NULL) receives the image corrections (px); X = p_A. To first order
 * this is the reprojection refinement of ccal_triangulate (docs/papers.md
 * §2.4). At most max_iter iterations (0: 50). */
ccal_status ccal_triangulate_compensated(ccal_real X[3], ccal_real corr[4], int *iterations,
                                         const ccal_kaneko_camera *A, const ccal_kaneko_camera *B,
                                         const ccal_real uvA[2], const ccal_real uvB[2],
                                         ccal_real board_centre, int max_iter);

/* Eq (13): the line through n >= 2 points X (n,3) minimising the sum of
 * squared distances (total least squares): point = the centroid, dir = the
 * principal axis (oriented from the first point towards the last; towards
 * the last one not level with the first along it when the track closes), theta and
 * phi the paper's angles (may be NULL: the line's azimuth about z, atan2(dy,
 * dx), and elevation, atan2(dz, |(dx, dy)|)), rms (may be NULL) the RMS
 * distance. CCAL_E_DEGENERATE when the points coincide or the direction is
 * undetermined. */
ccal_status ccal_line_fit3(ccal_real point[3], ccal_real dir[3], ccal_real *theta, ccal_real *phi,
                           ccal_real *rms, const ccal_real *X, int n);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_TRIANGULATE_H */
