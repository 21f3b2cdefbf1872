/* SPDX-License-Identifier: MIT */
/* cornercal kaneko: several 7-parameter cameras estimated jointly from points
 * of known and of unknown position (Kaneko & Ikemoto 2002).
 *
 * Camera j: lens centre O*, angles theta, phi, alpha of eq (1), magnification
 * B (ccal_kaneko_camera in ccal/camera.h); image-board coordinates
 * u = c + B q_x/q_y, v = c - B q_z/q_y with q = M (p - O*) (eq 4, 5), c the
 * board centre (CCAL_KANEKO_BOARD_CENTRE for the paper's 512 x 512 board).
 * Parameter order per camera: [Ox Oy Oz theta phi alpha B]. */
#ifndef CCAL_KANEKO_H
#define CCAL_KANEKO_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"
#include "ccal/refine.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CCAL_KANEKO_NCAM 7 /* parameters per camera */

/* §2.2: n known points, m unknown points, k cameras give 2(n+m)k equations
 * for 3m + 7k unknowns. The count is necessary, not sufficient (collinear
 * known points, or the free similarity gauge when n = 0, still fail). */
typedef struct ccal_kaneko_count {
    int equations, unknowns;
    int feasible;        /* equations >= unknowns */
    int more_known;      /* known points to add (same m, k) to become feasible */
    int more_cameras;    /* cameras to add (same n, m); -1: adding cameras never suffices */
    int more_unknown;    /* unknown points to add (same n, k); -1: never suffices */
} ccal_kaneko_count;

/* CCAL_E_INVALID for negative counts or k < 1. */
ccal_status ccal_kaneko_feasible(ccal_kaneko_count *out, int n, int m, int k);

/* Image-board projection of world point p by a Kaneko camera, with the
 * Jacobians (may be NULL): J_cam (2,7) over [Ox Oy Oz theta phi alpha B],
 * J_point (2,3). CCAL_E_BEHIND when q_y <= 0. */
ccal_status ccal_kaneko_project(const ccal_kaneko_camera *cam, ccal_real board_centre,
                                const ccal_real p[3], ccal_real uv[2], ccal_real J_cam[14],
                                ccal_real J_point[6]);

/* One image measurement: camera index, point index (0 .. nknown-1: a known
 * point; nknown .. nknown+nunknown-1: an unknown point) and its board
 * coordinates. */
typedef struct ccal_kaneko_obs {
    int cam;
    int point;
    ccal_real uv[2];
} ccal_kaneko_obs;

/* The joint problem; the arrays are the caller's. */
typedef struct ccal_kaneko_problem {
    int ncam;                      /* 1 .. CCAL_MAX_CAMERAS */
    ccal_kaneko_camera *cams;      /* (ncam) in: start values; out: estimate */
    int nknown;
    const ccal_real *Xk;           /* (nknown,3) known points */
    int nunknown;                  /* 0 .. CCAL_MAX_UNKNOWN_POINTS */
    ccal_real *Xu;                 /* (nunknown,3) in: start values; out: estimate */
    int nobs;
    const ccal_kaneko_obs *obs;    /* (nobs) */
    ccal_real board_centre;
} ccal_kaneko_problem;

#define CCAL_KANEKO_NC_ (CCAL_KANEKO_NCAM * CCAL_MAX_CAMERAS)
#define CCAL_KANEKO_MU_ (CCAL_MAX_UNKNOWN_POINTS > 0 ? CCAL_MAX_UNKNOWN_POINTS : 1)

/* Caller-owned workspace, sized by CCAL_MAX_CAMERAS and
 * CCAL_MAX_UNKNOWN_POINTS (with the defaults 4 and 64: about 72 KB in double,
 * 36 KB in float; sizeof tells). */
typedef struct ccal_kaneko_ws {
    ccal_real U[CCAL_KANEKO_NC_ * CCAL_KANEKO_NCAM];           /* per camera 7x7 blocks */
    ccal_real gc[CCAL_KANEKO_NC_];
    ccal_real W[CCAL_KANEKO_MU_ * CCAL_MAX_CAMERAS * 21];     /* per (point, camera) 7x3 */
    ccal_real V[CCAL_KANEKO_MU_ * 9];                          /* per point 3x3 */
    ccal_real Vi[CCAL_KANEKO_MU_ * 9];                         /* (V + damping)^-1 */
    ccal_real gp[CCAL_KANEKO_MU_ * 3];
    ccal_real S[CCAL_KANEKO_NC_ * CCAL_KANEKO_NC_];            /* reduced camera system */
    ccal_real Sf[CCAL_KANEKO_NC_ * CCAL_KANEKO_NC_];           /* its factor */
    ccal_real rhs[CCAL_KANEKO_NC_], dc[CCAL_KANEKO_NC_], sc[CCAL_KANEKO_NC_];
    ccal_real dp[CCAL_KANEKO_MU_ * 3];
    ccal_kaneko_camera cams_t[CCAL_MAX_CAMERAS];               /* trial */
    ccal_real Xu_t[CCAL_KANEKO_MU_ * 3];
} ccal_kaneko_ws;

typedef struct ccal_kaneko_result {
    ccal_status status;
    int iterations;
    ccal_real cost0, cost;   /* sum of squared residuals (px^2), eq (8) */
    ccal_real rms_px;
    /* Reciprocal condition estimate of the Jacobi-scaled reduced camera
     * system at the estimate (the ratio of the smallest to the largest
     * squared Cholesky pivot). The paper's worked example, exactly
     * determined with three nearly collinear known points, has 3e-7. */
    ccal_real rcond;
    int ill_conditioned;     /* rcond < 1e-6 (1e-4 in float): trust the covariance, not the digits */
} ccal_kaneko_result;

/* Minimises eq (8), the sum of squared board-coordinate residuals, over all
 * cameras' parameters and the unknown points, by damped Gauss-Newton with
 * the unknown points eliminated through the Schur complement (one 3x3 block
 * per point), Nielsen's damping update. Stopping rule and statuses as
 * ccal_refine (a zeroed cfg means its defaults, here with at most 200
 * iterations, ftol 1e-15 and xtol 1e-14 in double; its sigma_px and
 * loss_scale are not used and its loss must be CCAL_LOSS_L2, else
 * CCAL_E_INVALID); CCAL_E_DEGENERATE when the problem is infeasible by count,
 * an unknown point is seen by fewer than two cameras, all of a camera's
 * observations are the same pixel (only a camera at infinity fits them), or
 * the reduced system is singular at the start. On CCAL_OK /
 * CCAL_E_NOT_CONVERGED the problem's cams and Xu hold the estimate; check
 * the result's ill_conditioned flag before trusting them. */
ccal_status ccal_kaneko_estimate(ccal_kaneko_problem *pb, ccal_kaneko_result *res,
                                 ccal_kaneko_ws *ws, const ccal_refine_cfg *cfg);

/* Covariance of the estimate for image noise of standard deviation sigma_px
 * in each coordinate (sigma_px = 0: estimated from the residuals, which needs
 * more equations than unknowns): cov_cam (7 ncam, 7 ncam) and cov_pts
 * (nunknown, 3, 3), the marginal 3x3 of each unknown point; either may be
 * NULL. *sigma2 (may be NULL) receives the variance used. */
ccal_status ccal_kaneko_covariance(ccal_real *cov_cam, ccal_real *cov_pts, ccal_real *sigma2,
                                   const ccal_kaneko_problem *pb, ccal_kaneko_ws *ws,
                                   ccal_real sigma_px);

/* Coarse start for one camera in the spirit of the paper's grid search: the
 * angles on a grid (theta over a full turn in n_theta steps, phi and alpha
 * over [-range, range] in n_tilt steps each) minimising the residual of the
 * known points' observations by that camera, position and B held at their
 * given values; at most 1e6 evaluations (else CCAL_E_RANGE). */
ccal_status ccal_kaneko_coarse_angles(ccal_kaneko_camera *cam, ccal_real *cost,
                                      const ccal_kaneko_problem *pb, int camera, int n_theta,
                                      int n_tilt, ccal_real range);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_KANEKO_H */
