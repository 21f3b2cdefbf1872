/* SPDX-License-Identifier: MIT */
/* cornercal pnp: a camera's pose from points of known position with no
 * prior pose -- the three-point solution (P3P, Grunert's quartic), the two
 * poses of a planar target (IPPE), a general start from n >= 4 points
 * (EPnP), and RANSAC over P3P with MSAC scoring, a refinement of the best
 * pose on its inliers (ccal_refine), the chi-square test of the inliers'
 * residuals and the outlier flags (ccal/stats.h). The camera's intrinsics
 * and lens are known; observations with distortion are undistorted for the
 * closed forms and scored with the distorted projection. docs/pose.md. */
#ifndef CCAL_PNP_H
#define CCAL_PNP_H

#include <stdint.h>

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"
#include "ccal/refine.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CCAL_P3P_MAX 4 /* solutions of the three-point problem */

/* Every pose x_cam = R X + t that maps the three world points X (3,3)
 * onto the rays of the normalised (undistorted) image points xn (3,2),
 * each point in front of the camera: rvec, tvec (CCAL_P3P_MAX, 3), the
 * first *nsol of them set, 1 <= *nsol <= 4. The quartic's real roots are
 * bracketed by those of its derivatives, and the depths of each solution
 * polished by Newton's method on the three distance equations (at most 8
 * steps); a root whose distances do not then hold to sqrt(eps) relatively
 * is dropped. Accuracy: in double every solution of a random configuration
 * is found; in float, when the three depths are nearly equal (points far
 * away for their spread) the quartic is close to (v - 1)^4, its clustered
 * roots are good to only eps^(1/4), and about 1 % of such draws lose the
 * true solution. Returns CCAL_OK; CCAL_E_NO_SOLUTION when no real solution puts
 * all three points in front; CCAL_E_DEGENERATE when the world points are
 * (nearly) collinear or coincide (sine of the angle at a vertex below
 * sqrt(eps)) or two rays coincide; CCAL_E_INVALID for NULL or non-finite
 * input. */
ccal_status ccal_p3p(ccal_real rvec[3 * CCAL_P3P_MAX], ccal_real tvec[3 * CCAL_P3P_MAX], int *nsol,
                     const ccal_real X[9], const ccal_real xn[6]);

/* ccal_p3p from pixels uv (3,2) of the camera cam (its intrinsics and
 * lens; its pose is ignored): sol[0 .. *nsol-1] are copies of *cam with
 * each solution's pose. Statuses as ccal_p3p and ccal_camera_normalise
 * (undistortion with at most 20 steps). */
ccal_status ccal_pose_p3p(ccal_camera sol[CCAL_P3P_MAX], int *nsol, const ccal_camera *cam,
                          const ccal_real X[9], const ccal_real uv[6]);

/* RANSAC settings. A zeroed struct means the defaults. */
typedef struct ccal_ransac_cfg {
    ccal_real sigma_px;   /* noise of each pixel coordinate (0: 1 px) */
    ccal_real alpha;      /* an observation is an outlier when |e|^2 / sigma^2 exceeds
                             -2 ln(alpha), the chi-square (2 dof) quantile at 1 - alpha;
                             good observations are flagged at rate alpha or less (0:
                             1e-3, i.e. beyond 3.72 sigma) */
    ccal_real confidence; /* stop when a better consensus is this unlikely to be missed
                             (0: 0.999) */
    int max_trials;       /* hard cap on samples drawn (0: 1000) */
    uint32_t seed;        /* seed of the generator (PCG32); the same seed, the same run */
    int refine_iter;      /* iteration cap of each ccal_refine (0: 50) */
} ccal_ransac_cfg;

/* What happened. */
typedef struct ccal_ransac_result {
    ccal_status status;  /* the same as returned */
    int trials;          /* samples drawn (<= max_trials) */
    int needed;          /* samples the adaptive rule asked for when it stopped */
    int n_inliers;       /* observations not flagged */
    int rounds;          /* refinements (<= 3) */
    ccal_real rms_px;    /* of the inliers at the estimate */
    ccal_real chi2;      /* sum over the inliers of |e|^2 / sigma^2 */
    int dof;             /* 2 n_inliers - 6 */
    ccal_real chi2_p;    /* P(chi2_dof >= chi2): small (e.g. < 0.01) means the inliers
                            do not fit the stated sigma (wrong sigma, intrinsics or lens) */
    ccal_refine_result refine; /* the last ccal_refine */
} ccal_ransac_result;

/* Caller-owned workspace (about 8 KB in double, 4 KB in float). */
typedef struct ccal_pnp_ws {
    ccal_refine_ws refine;
    ccal_camera_prep prep;
    ccal_camera sol[3]; /* best model, trial, refined */
    ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM]; /* pose covariance */
} ccal_pnp_ws;

/* The two poses of a planar target (IPPE, infinitesimal plane-based pose):
 * n >= 4 points X (n,3) with Z = 0 in the target's frame (a chessboard's
 * corners) and their pixels uv (n,2) through cam's intrinsics and lens
 * (undistorted, at most 20 steps each). The homography of the plane by
 * least squares (the plane normalised at its centroid), then at the
 * centroid the two rotations that fit the homography's value and Jacobian
 * there (a plane seen at a slant has two such poses, mirror images about
 * the line of sight, hard to tell apart when the target is small or far),
 * each with its translation by least squares over all points. sol[k] are
 * copies of *cam with the poses, rms_px[k] their reprojection RMS (px,
 * through the lens), the better first; *nsol is 1 when the two coincide
 * (a fronto-parallel view) or one puts a point behind the camera, else 2.
 * Not refined: ccal_refine from each, or RANSAC, does that. Returns CCAL_OK;
 * CCAL_E_DEGENERATE when the points are collinear or coincide (the plane's
 * map is not fixed); CCAL_E_NO_SOLUTION when no pose has every point in
 * front; CCAL_E_RANGE for a pixel that cannot be undistorted; CCAL_E_INVALID
 * for NULL, n < 4, non-finite input, a point with Z != 0 or a camera
 * ccal_camera_prepare refuses. Uses ws->prep and ws->refine.A. */
ccal_status ccal_pose_planar(ccal_camera sol[2], ccal_real rms_px[2], int *nsol, ccal_pnp_ws *ws,
                             const ccal_camera *cam, const ccal_real *X, const ccal_real *uv, int n);

/* The pose of cam from n >= 4 points in general position, not coplanar
 * (EPnP: each point a barycentric combination of four control points --
 * the centroid and the principal axes scaled by the points' spread --
 * whose camera coordinates span the 4-dimensional kernel of the 2n x 12
 * projection system; the kernel's coefficients from the six control-point
 * distances by three linearisations, each refined by Gauss-Newton (at most
 * 5 steps), the camera points' pose by Horn's quaternion). The pixels are
 * undistorted first (at most 20 steps each); of the three starts the one
 * with the least reprojection error through the lens is kept: *cam's pose
 * is set, its intrinsics and lens kept, *rms_px its reprojection RMS. Not
 * refined. Uses ws->prep, ws->refine.N, .A and .C and ws->sol[0], [1]. Returns
 * CCAL_OK; CCAL_E_DEGENERATE when the points are (nearly) coplanar or
 * collinear (smallest spread below 1e3 eps of the largest: for a plane use
 * ccal_pose_planar); CCAL_E_NO_SOLUTION when no start has every point in
 * front; CCAL_E_RANGE for a pixel that cannot be undistorted;
 * CCAL_E_INVALID for NULL, n < 4, non-finite input or a camera
 * ccal_camera_prepare refuses. */
ccal_status ccal_pose_epnp(ccal_camera *cam, ccal_real *rms_px, ccal_pnp_ws *ws, const ccal_real *X,
                           const ccal_real *uv, int n);

/* The pose of cam (its intrinsics and lens known and kept) from n >= 4
 * world points X (n,3) and their pixels uv (n,2), some of which may be
 * mismatched:
 *  1. samples of 3 distinct points drawn by PCG32 from cfg->seed (state
 *     0x853c49e6748fea9b + seed, increment 1442695040888963407, XSH-RR
 *     output, the first output discarded; an index below m by rejecting
 *     draws under 2^32 mod m (at most 16 times) and taking the draw mod m;
 *     a sample is i0 below n, i1 below n - 1 then past i0, i2 below n - 2
 *     then past the lower and the higher of i0, i1), so a seed gives the
 *     same samples on every target and in every version; each
 *     P3P solution scored by MSAC, sum min(|e|^2/sigma^2, b) with b the
 *     outlier bound (cfg->alpha), over all points (a point behind the
 *     camera scores b); stops after max_trials or once trials >=
 *     log(1 - confidence) / log(1 - (m/n)^3) for the best consensus m;
 *  2. ccal_refine of the pose on the best model's inliers, every point
 *     re-classified at the refined pose, repeated until the set is stable
 *     (at most 3 refinements; the set of the last one is reported, so the
 *     pose is always the least-squares fit of the reported inliers): a
 *     point of the fit stays when |e|^2 / sigma^2 <= b,
 *     a point left out comes back when its predictive residual
 *     e^T (sigma^2 I + J C J^T)^-1 e <= b (C the pose covariance, J its
 *     pixel Jacobian) -- the left-out point's own chi-square (2 dof) test,
 *     so a good point is flagged at rate alpha or less;
 *  3. inlier[i] = 1 for the inliers of the result, 0 for the outliers;
 *     the chi-square test of the inliers' residuals in res.
 * scratch (5 n reals) holds, on return, the inliers' points and pixels:
 * X at scratch[0 .. 3m), uv at scratch[3n .. 3n + 2m), m = n_inliers, for
 * ccal_refine_covariance (weights NULL; multiply its covariance by
 * sigma^2). On entry cam's pose is ignored.
 * Returns (and stores in res->status):
 *   CCAL_OK               *cam holds the refined pose; OK says the pose is the
 *                         refinement's minimum on a consensus of >= 4 points,
 *                         not that the residuals fit sigma: read res->chi2_p
 *   CCAL_E_NO_SOLUTION    no sample gave a pose with 4 or more inliers
 *   CCAL_E_NOT_CONVERGED  the last refinement hit its cap; *cam is its best
 *   CCAL_E_DIVERGED       the last refinement found no lower cost; *cam is its best
 *   CCAL_E_DEGENERATE     the inliers do not fix the pose (ccal_refine's rank
 *                         test, e.g. collinear points); *cam unchanged
 *   CCAL_E_BEHIND         as ccal_refine; *cam unchanged
 *   CCAL_E_RANGE          the refined pose cannot be prepared (overflow); *cam unchanged
 *   CCAL_E_INVALID        NULL, n < 4, non-finite input, a camera
 *                         ccal_camera_prepare refuses, a setting out of range
 *                         (sigma_px < 0, alpha or confidence outside [0, 1),
 *                         max_trials or refine_iter < 0). */
ccal_status ccal_pose_ransac(ccal_camera *cam, ccal_ransac_result *res, ccal_pnp_ws *ws,
                             const ccal_real *X, const ccal_real *uv, int n,
                             const ccal_ransac_cfg *cfg, unsigned char *inlier,
                             ccal_real *scratch);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_PNP_H */
