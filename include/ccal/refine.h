/* SPDX-License-Identifier: MIT */
/* cornercal refine: damped Gauss-Newton (Levenberg-Marquardt) refinement of
 * one canonical camera (ccal/camera.h) from points of known position, with
 * any subset of its parameters held fixed, optional per-observation
 * weights (Nomura 2005 eq 7) and the covariance of the estimate (eq 8).
 *
 * Parameter order (bit k of a mask = parameter k):
 *   0 cu, 1 cv, 2 f, 3 p, 4-6 rotation vector r, 7-9 translation t,
 *   10-17 the lens coefficients k[0..7] in OpenCV's order (radtan: k1 k2 p1
 *   p2 k3; rational: ... k4 k5 k6; fisheye: k1 k2 k3 k4 as bits 10-13).
 * A lens bit is allowed only for a coefficient the camera's lens model has
 * (ccal_lens_ncoef); the pinhole's ten are the first ten, so masks and
 * covariances of pinhole cameras read as before with stride
 * CCAL_REFINE_NPARAM.
 * Nothing is stored per point inside the library: the caller's arrays are
 * read each iteration, so n is not bounded by a compile-time limit. */
#ifndef CCAL_REFINE_H
#define CCAL_REFINE_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CCAL_REFINE_NPARAM 18 /* 10 camera parameters + CCAL_LENS_NK lens coefficients */
#define CCAL_CAM_NPARAM 10    /* the pinhole camera's: cu cv f p r t */

#define CCAL_P_CU 0x001u
#define CCAL_P_CV 0x002u
#define CCAL_P_F 0x004u
#define CCAL_P_P 0x008u
#define CCAL_P_R 0x070u
#define CCAL_P_T 0x380u
/* pose only, intrinsics known */
#define CCAL_MASK_POSE (CCAL_P_R | CCAL_P_T)
/* Nomura 2005's ten: Cu, Cv, F, P and pose */
#define CCAL_MASK_NOMURA10 (CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P | CCAL_MASK_POSE)
/* Fukada 1991's seven: f and pose (rat and image centre fixed) */
#define CCAL_MASK_FUKADA7 (CCAL_P_F | CCAL_MASK_POSE)
/* lens coefficient j (0-based index into ccal_lens.k) */
#define CCAL_P_K(j) (0x400u << (j))
/* OpenCV's default five (k1 k2 p1 p2 k3) and its usual k3 fixed */
#define CCAL_P_DIST5 (CCAL_P_K(0) | CCAL_P_K(1) | CCAL_P_K(2) | CCAL_P_K(3) | CCAL_P_K(4))
#define CCAL_P_DIST4 (CCAL_P_K(0) | CCAL_P_K(1) | CCAL_P_K(2) | CCAL_P_K(3))

/* Stopping rule and damping. A zeroed struct means the defaults. */
typedef struct ccal_refine_cfg {
    int max_iter;      /* iteration cap (0: 50); every trial step counts */
    ccal_real ftol;    /* converged when an accepted step lowers the cost by at most
                          ftol relatively (0: 1e-12 double, 1e-6 float) */
    ccal_real xtol;    /* ... or moves every free parameter by at most
                          xtol (|x_k| + xtol) (0: 1e-12 double, 1e-6 float) */
    ccal_real lambda0; /* initial damping, relative to diag(J^T W J) (0: 1e-3) */
    ccal_real sigma_px; /* the observations' noise in units of the weights: the
                           chi-square test uses e^T W e / sigma^2 (0: 1, i.e. the
                           weights are the inverse covariance, or 1 px without) */
    int loss;           /* ccal_loss: CCAL_LOSS_L2 (0), _HUBER or _CAUCHY */
    ccal_real loss_scale; /* c of the robust loss in sigma units (0: 1.345 Huber,
                             2.3849 Cauchy: 95 % efficiency on Gaussian noise) */
} ccal_refine_cfg;

/* Robust losses rho(s) of the squared normalised residual s = e^T W e /
 * sigma^2 (ccal_refine minimises sigma^2 sum rho(s_k), by iteratively
 * reweighted least squares inside the same damped iteration: W_k scaled
 * by rho'(s_k) at each evaluation). */
typedef enum ccal_loss {
    CCAL_LOSS_L2 = 0,     /* rho(s) = s */
    CCAL_LOSS_HUBER = 1,  /* s for s <= c^2, else 2 c sqrt(s) - c^2 */
    CCAL_LOSS_CAUCHY = 2  /* c^2 ln(1 + s / c^2) */
} ccal_loss;

/* What happened. */
typedef struct ccal_refine_result {
    ccal_status status;  /* the same as returned */
    int iterations;      /* trial steps made (<= max_iter) */
    int nfree;           /* free parameters */
    int rank;            /* numerical rank of J^T W J over the free parameters */
    ccal_real cost0;     /* sum of weighted squared residuals at the start */
    ccal_real cost;      /* ... at the estimate */
    ccal_real rms_px;    /* sqrt(unweighted sum of squared residuals / (2 n)) at the estimate */
    ccal_real chi2;      /* sum_k e_k^T W_k e_k / sigma^2 at the estimate (whatever the loss) */
    int dof;             /* 2 n - nfree */
    ccal_real chi2_p;    /* P(chi2_dof >= chi2) (1 when dof < 1): below e.g. 0.01 the
                            residuals do not fit the stated noise -- an outlier, a wrong
                            sigma or a wrong model (ccal_outlier_flags says which
                            observations); the status does not say it */
} ccal_refine_result;

/* Caller-owned workspace (about 4.5 KB in double, 2.3 KB in float). */
typedef struct ccal_refine_ws {
    ccal_real N[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM];  /* J^T W J */
    ccal_real A[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM];  /* damped copy / factor */
    ccal_real C[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM];  /* inverse */
    ccal_real N2[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM]; /* J^T W J at the trial */
    ccal_real g[CCAL_REFINE_NPARAM];                       /* J^T W e */
    ccal_real g2[CCAL_REFINE_NPARAM];
    ccal_real dx[CCAL_REFINE_NPARAM];
    ccal_real xt[CCAL_REFINE_NPARAM];
    ccal_real R[9];          /* rotation of the current estimate */
    ccal_real xc[CCAL_REFINE_NPARAM]; /* parameters of the current estimate */
    int piv[CCAL_REFINE_NPARAM];
    ccal_camera trial;       /* trial step */
    ccal_camera_prep prep;   /* the camera being evaluated */
} ccal_refine_ws;

/* Minimises sum_k e_k^T W_k e_k, e_k = project(cam, X_k) - uv_k, over the
 * parameters in free_mask, starting from *cam.
 *   X (n,3) world points; uv (n,2) observations (px);
 *   w (n,3) per point [w_uu, w_uv, w_vv] of W_k = the inverse of the
 *     observation covariance (eq 7), or NULL for W_k = I;
 *   resid (n,2), may be NULL: residuals e_k at the estimate.
 * Stopping rule: converged when the cost is at the rounding level of the
 * observations (2n (8 eps (max|uv| + 1))^2), or when the relative cost
 * decrease of an accepted step is <= ftol, or the step is <= xtol relative,
 * or the predicted decrease is <= ftol relative, provided that step was
 * (nearly) undamped (damping <= 1e-3) or the scaled gradient
 * max_k |g_k| / sqrt(N_kk cost) is below 1e-6 (1e-3 in float): a heavily
 * damped step is small whatever the gradient, so it proves nothing. A
 * rejected step multiplies the damping by 10 (accepted: / 10); if the
 * damping exceeds 1e12 without a lower cost, converged when the scaled
 * gradient is below that bound or the cost is at the rounding level, else
 * diverged. A rejected step also ends the iteration, converged, when the
 * undamped Gauss-Newton decrease g^T N^-1 g is at most nfree ulp^2 plus
 * the cost's own rounding 2 ulp sqrt(2n cost), ulp = 8 eps (max|uv| + 1)
 * the rounding of one observation: the estimate is then within the
 * rounding noise's own covariance of the minimum, or closer to it than
 * the cost can resolve, and no decrease can be told from rounding (data a
 * little inconsistent, e.g. undistorted pixels, leave the cost above the
 * exact-fit level and the gradient test blind). So CCAL_OK always means a
 * small gradient or a small undamped step. The damped
 * system is solved with Jacobi scaling, so mixed units are fine.
 * With a robust loss (cfg->loss) the cost is sigma^2 sum rho(s_k) and each
 * evaluation reweights W_k by rho'(s_k); cost0 and cost are then robust
 * costs, chi2 stays the plain sum of squares.
 * Returns (and stores in res->status):
 *   CCAL_OK               converged; *cam is the estimate. OK is about the
 *                         iteration, not the fit: read res->chi2_p
 *   CCAL_E_NOT_CONVERGED  the cap was reached; *cam is the best estimate so far
 *   CCAL_E_DEGENERATE     rank-deficient: fewer observations than free
 *                         parameters, or J^T W J singular over the free
 *                         parameters at the start (e.g. ten parameters from one
 *                         view of one plane); *cam unchanged, res->rank says how much
 *   CCAL_E_DIVERGED       no step lowered the cost although the gradient is not
 *                         small (e.g. every step puts a point behind the camera);
 *                         *cam is the best estimate so far
 *   CCAL_E_BEHIND         a point is behind the starting camera; *cam unchanged
 *   CCAL_E_INVALID        NULL, n < 1, NaN/Inf input, a weight matrix that is
 *                         not positive definite, free_mask 0, beyond bit 17,
 *                         a lens bit the lens model does not have, or a cfg
 *                         value out of range (negative, non-finite, unknown loss). */
ccal_status ccal_refine(ccal_camera *cam, ccal_refine_result *res, ccal_refine_ws *ws,
                        const ccal_real *X, const ccal_real *uv, const ccal_real *w, int n,
                        unsigned free_mask, const ccal_refine_cfg *cfg, ccal_real *resid);

/* How the observation covariance enters ccal_refine_covariance. */
typedef enum ccal_cov_mode {
    /* the weights are the inverse observation covariance (w = NULL: the
     * observations have unit variance, 1 px^2): Sigma_x = (J^T W J)^-1 (eq 8) */
    CCAL_COV_GIVEN = 0,
    /* the weights are only relative: Sigma_x = s^2 (J^T W J)^-1 with
     * s^2 = cost / (2n - nfree) estimated from the residuals */
    CCAL_COV_ESTIMATED = 1
} ccal_cov_mode;

/* Covariance of the estimate at *cam (eq 8), cov (CCAL_REFINE_NPARAM,
 * CCAL_REFINE_NPARAM) in the parameter order above with zero rows and
 * columns for the fixed parameters; *scale
 * (may be NULL) receives the factor applied (1 for CCAL_COV_GIVEN, s^2 for
 * CCAL_COV_ESTIMATED). CCAL_E_DEGENERATE when J^T W J is singular over the
 * free parameters or 2n <= nfree with CCAL_COV_ESTIMATED. */
ccal_status ccal_refine_covariance(ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM],
                                   ccal_real *scale, ccal_refine_ws *ws, const ccal_camera *cam,
                                   const ccal_real *X, const ccal_real *uv, const ccal_real *w,
                                   int n, unsigned free_mask, ccal_cov_mode mode);

/* Covariance (3,3) of the lens centre T = -R^T t in world coordinates from a
 * covariance of ccal_refine_covariance's layout (first-order propagation
 * through r and t). CCAL_E_INVALID when the pose block of cov is not a
 * covariance (a non-finite entry, a negative variance, |correlation| > 1);
 * CCAL_E_RANGE when the propagation overflows. */
ccal_status ccal_camera_centre_cov(ccal_real covT[9], const ccal_camera *cam,
                                   const ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM]);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_REFINE_H */
