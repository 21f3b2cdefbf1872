/* SPDX-License-Identifier: MIT */
/* cornercal calib: a camera's intrinsics and lens from several views of a
 * flat target (a chessboard's corners, a circle grid's centres) -- the
 * usual way a robot's camera is calibrated:
 *   1. per view, the homography from the target plane to the pixels
 *      (ccal_homography, normalised DLT);
 *   2. the intrinsics in closed form from the homographies
 *      (ccal_calib_zhang: Zhang's constraints on the image of the absolute
 *      conic, zero skew), each view's pose from its homography (IPPE);
 *   3. one Levenberg-Marquardt over the intrinsics, the lens coefficients
 *      and every view's pose (ccal_calibrate), the view blocks eliminated
 *      by the Schur complement, so memory grows linearly with the views and
 *      the points are read from the caller's arrays;
 *   4. the covariance of the intrinsics and lens (Nomura 2005 eq 8 with
 *      the views' poses as nuisance parameters), each view's RMS and a
 *      test flagging a view whose residuals do not fit the others, and the
 *      visual-line (ray direction) error of any pixel from that covariance
 *      (ccal_calib_ray_sigma).
 * Conventions are OpenCV's calibrateCamera's: target points (X, Y, 0) in
 * the target's frame, rvec/tvec per view taking them into the camera, the
 * RMS over points sqrt(sum |e|^2 / n).
 */
#ifndef CCAL_CALIB_H
#define CCAL_CALIB_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"
#include "ccal/refine.h"
#include "ccal/pnp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* the intrinsic parameters in ccal/refine.h's order: cu cv f p and the
 * lens's k[0..7] (mask bits 0-3 and CCAL_P_K(j)) */
#define CCAL_CALIB_NINTR (4 + CCAL_LENS_NK)
/* the intrinsic bits of a mask (bits 4-9, the pose, are the views') */
#define CCAL_CALIB_MASK_ALL (CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P | 0x3fc00u)

/* One view: n >= 4 target points X (n,3), Z = 0, and their pixels uv (n,2). */
typedef struct ccal_calib_view {
    const ccal_real *X;
    const ccal_real *uv;
    int n;
} ccal_calib_view;

/* Settings; a zeroed struct means the defaults. */
typedef struct ccal_calib_cfg {
    unsigned free_mask; /* intrinsic bits (CCAL_CALIB_MASK_ALL) to estimate; 0: cu cv
                           f p and every coefficient of cam's lens model (OpenCV's
                           default for radtan: k1 k2 p1 p2 k3) */
    int use_guess;      /* 1: start from *cam's intrinsics and lens (OpenCV's
                           CALIB_USE_INTRINSIC_GUESS), 0: from the closed form */
    int max_iter;       /* iteration cap (0: 100); every trial step counts */
    ccal_real ftol;     /* converged when an accepted step lowers the cost by at most
                           ftol relatively (0: 1e-12 double, 1e-6 float) */
    ccal_real alpha;    /* a view is flagged when its residuals' chi-square tail,
                           against the other views' noise, is below alpha (0: 1e-3) */
} ccal_calib_cfg;

/* What happened. */
typedef struct ccal_calib_result {
    ccal_status status; /* the same as returned */
    int iterations;     /* trial steps (<= max_iter) */
    int start;          /* 0: Zhang's closed form; 1: principal point at the image
                           centre, aspect and focal length from the homographies
                           (Zhang's form was degenerate or out of the image);
                           2: cfg->use_guess */
    int nobs;           /* points used (sum of the views' n) */
    int nfree;          /* free parameters: intrinsic ones + 6 per view */
    int dof;            /* 2 nobs - nfree */
    ccal_real rms_px;   /* sqrt(sum |e|^2 / nobs), as cv::calibrateCamera returns */
    ccal_real sigma2;   /* the noise per coordinate estimated from the fit,
                           sum |e|^2 / dof (px^2) */
    ccal_real cov[CCAL_CALIB_NINTR * CCAL_CALIB_NINTR]; /* sigma2 (J^T J)^-1 over the intrinsics
                                                           (rows and columns of fixed ones 0) */
    ccal_real sigma[CCAL_CALIB_NINTR];                  /* square roots of cov's diagonal */
    ccal_real sigma_fy; /* of f p, the focal length along v (OpenCV's fy) */
    ccal_real view_rms[CCAL_MAX_VIEWS]; /* per view, as rms_px */
    ccal_real view_p[CCAL_MAX_VIEWS];   /* the F test of the view's residual variance against
                                           the others': P(F_(d1,d2) >= (e_v^T e_v / d1) /
                                           (e_o^T e_o / d2)), d1 = 2 n_v - 6, d2 = dof - d1,
                                           e_o the other views' residuals (1: nothing to test) */
    unsigned char view_flag[CCAL_MAX_VIEWS]; /* 1 when view_p < alpha */
} ccal_calib_result;

/* Caller-owned workspace, linear in CCAL_MAX_VIEWS: 49 KB in double and
 * 25 KB in float for the default 32 views (175 reals per view, the start's
 * storage overlaid on the iteration's); a firmware calibrating from 8 views
 * builds with -Dmax_views=8: 11 KB in float. */
typedef struct ccal_calib_ws {
    ccal_real U[CCAL_CALIB_NINTR * CCAL_CALIB_NINTR]; /* J_c^T J_c */
    ccal_real S[CCAL_CALIB_NINTR * CCAL_CALIB_NINTR]; /* the reduced system, its factor */
    ccal_real gc[CCAL_CALIB_NINTR], dc[CCAL_CALIB_NINTR], sc[CCAL_CALIB_NINTR];
    ccal_real gp[CCAL_MAX_VIEWS][6], dp[CCAL_MAX_VIEWS][6];
    ccal_real pose[CCAL_MAX_VIEWS][6], trial[CCAL_MAX_VIEWS][6];
    ccal_real ssq[CCAL_MAX_VIEWS];
    ccal_real Y[CCAL_CALIB_NINTR * 6];                 /* W V^-1 of one view */
    ccal_real x[CCAL_CALIB_NINTR], xt[CCAL_CALIB_NINTR]; /* the intrinsics, a trial's */
    ccal_real jc[2][CCAL_CALIB_NINTR];                 /* one point's intrinsic Jacobian */
    ccal_camera cam[2];                                /* the estimate, a trial */
    ccal_camera eval;                                  /* the camera being evaluated */
    ccal_camera sol[2];                                /* a view's IPPE poses */
    ccal_camera_prep prep;
    union { /* the start's storage, then the iteration's */
        struct {
            ccal_real H[9 * CCAL_MAX_VIEWS]; /* the views' homographies */
            ccal_pnp_ws pnp;
        } st;
        struct {
            ccal_real V[CCAL_MAX_VIEWS][36];                   /* J_v^T J_v per view */
            ccal_real Vf[CCAL_MAX_VIEWS][36];                  /* its damped factor */
            ccal_real Vs[CCAL_MAX_VIEWS][6];                   /* ... and its scaling */
            ccal_real W[CCAL_MAX_VIEWS][CCAL_CALIB_NINTR * 6]; /* J_c^T J_v */
        } lm;
    } u;
} ccal_calib_ws;

/* The homography H (3,3, row-major, H[8] = 1) with uv ~ H [X Y 1]^T from
 * n >= 4 target points X (n,3; Z ignored) to pixels uv (n,2), by least
 * squares on the DLT rows with both sides centred and scaled (Hartley).
 * CCAL_E_DEGENERATE for points with fewer than four in general position
 * (three collinear and the rest on the line) or a plane whose centroid
 * maps to infinity; CCAL_E_INVALID for NULL, n < 4 or non-finite input. */
ccal_status ccal_homography(ccal_real H[9], const ccal_real *X, const ccal_real *uv, int n);

/* The intrinsics from nh >= 3 homographies H (nh,9) of one camera's views
 * of planes (Zhang 2000 with zero skew): the image of the absolute conic
 * B ~ K^-T K^-1 from h1^T B h2 = 0 and h1^T B h1 = h2^T B h2 per view (in
 * pixels centred and scaled by the image size), then cu = -B13/B11,
 * cv = -B23/B22, f = sqrt(l/B11), f p = sqrt(l/B22). Sets cam's cu, cv, f,
 * p (the rest untouched); width and height > 0 are the image's.
 * CCAL_E_DEGENERATE when the constraints do not fix B -- the second-smallest
 * eigenvalue of their 5 x 5 normal matrix (each homography's columns
 * scaled to unit mean length) below 1e-4 of its largest, i.e. the views'
 * orientations differ by about a degree or less (parallel views,
 * fronto-parallel only) -- or give no camera (l/B11 or l/B22 <= 0); CCAL_E_INVALID for NULL, nh < 3,
 * a size <= 0 or non-finite input. */
ccal_status ccal_calib_zhang(ccal_camera *cam, const ccal_real *H, int nh, int width, int height);

/* Calibrates a camera from nviews (3 .. CCAL_MAX_VIEWS) views of a flat
 * target. On entry cam gives the image size (width, height > 0), the lens
 * model to fit and, with cfg->use_guess, the start; the lens coefficients
 * not free keep their values (zero unless use_guess; a fixed p is cam's,
 * 1 when cam's is not positive). The start: the closed form
 * (ccal_calib_zhang on the views' homographies; when its l/B11 or l/B22 is
 * not positive, it puts the principal point outside the image, or the
 * principal point is fixed: the principal point at the image centre,
 * ((w - 1)/2, (h - 1)/2), with f and p by least squares from the same
 * constraints), then each view's pose by IPPE (ccal_pose_planar) through
 * it; then Levenberg-Marquardt over the free intrinsics and all poses
 * (damping x10 / x0.1 relative to the diagonal, the views eliminated by
 * the Schur complement, ftol as ccal_refine's; converged also when the
 * cost is at the rounding level). poses (nviews,6) receives each view's
 * rvec and tvec; cam receives the intrinsics and lens (its pose set to
 * view 0's); res the fit's figures (may not be NULL).
 * Returns (and stores in res->status):
 *   CCAL_OK              converged
 *   CCAL_E_NOT_CONVERGED the cap was reached; the outputs are the best so far
 *   CCAL_E_DEGENERATE    the views do not fix the free parameters: with the
 *                        principal point free, orientations as ccal_calib_zhang
 *                        refuses them (all views parallel); a view's points
 *                        collinear; J^T J singular; fewer observations than
 *                        parameters
 *   CCAL_E_NO_SOLUTION   a view's pose cannot be started (no IPPE pose in front)
 *   CCAL_E_BEHIND        a point behind its view's camera at the start
 *   CCAL_E_RANGE         a pixel beyond the lens's valid radius at the start
 *   CCAL_E_DIVERGED      no step lowered the cost (the outputs are the start)
 *   CCAL_E_INVALID       NULL, nviews outside 3..CCAL_MAX_VIEWS, a view with
 *                        n < 4 or a point with Z != 0, non-finite input, a
 *                        size <= 0, a mask with bits outside the intrinsics or
 *                        for coefficients the model lacks, a setting < 0 or
 *                        alpha >= 1.
 * On a failure before the iteration the outputs are unspecified. */
ccal_status ccal_calibrate(ccal_camera *cam, ccal_real *poses, ccal_calib_result *res, ccal_calib_ws *ws,
                           const ccal_calib_view *views, int nviews, const ccal_calib_cfg *cfg);

/* The visual-line error of pixel uv: the standard deviation (radians) of
 * the direction of its ray, from the covariance C (CCAL_CALIB_NINTR
 * square, e.g. ccal_calib_result.cov) of cam's intrinsics and lens -- the
 * total of both directions across the ray, sqrt(trace) of the ray
 * direction's covariance, linearised (Nomura 2005's visual-line error for
 * this model). The ray's normalised point x solves distort(x) = ((u - cu)/f,
 * (v - cv)/(f p)); its change is dx = -J_x^-1 J_c dc, J_x and J_c the
 * projection's derivatives by x and by the intrinsics. Statuses of
 * ccal_camera_normalise (at most 50 steps); CCAL_E_INVALID also for a C
 * with a negative diagonal or non-finite values. */
ccal_status ccal_calib_ray_sigma(ccal_real *sigma_rad, const ccal_camera *cam, const ccal_real *C,
                                 const ccal_real uv[2]);

#ifdef __cplusplus
}
#endif

#endif
