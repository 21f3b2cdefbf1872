/* SPDX-License-Identifier: MIT */
/* cornercal uncertainty: how calibration error propagates into the
 * direction of a visual line (Nomura, Fujimoto & Zhang 2005): the CPP and
 * TPP error matrices, the paper's closed forms, the two-plane set-up and its
 * full covariance, the optimal depth ratio, stereo depth error.
 *
 * Units: Nomura's normalised ones unless said otherwise -- image coordinates
 * divided by n_u/2 (the image spans 0..2, F = 1 is a 90 degree field of
 * view), 3-D coordinates divided by the grid spacing. Internal parameters are
 * ordered [Cu Cv F P].
 *
 * Every closed form here, and the two-plane covariance, assume the papers'
 * ideal pinhole (no lens): for a camera with distortion, ccal_refine_covariance
 * over its lens coefficients (ccal/refine.h) is the error estimate. */
#ifndef CCAL_UNCERTAINTY_H
#define CCAL_UNCERTAINTY_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/camera.h"
#include "ccal/refine.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reference direction of the visual-line error. */
typedef enum ccal_vl_ref {
    CCAL_VL_CPP = 0, /* relative to the calibrated principal point (§3.3, eq 15-18) */
    CCAL_VL_TPP = 1  /* relative to the true principal point (App. III, eq A4-A8) */
} ccal_vl_ref;

/* G (2,4) = d(R/Z) / d[Cu Cv F P] at the image point (U, V), u = U - Cu,
 * v = V - Cv, derived from eq (11)-(14) / (A4) to first order (the printed
 * signs of (18) and (A5)-(A8) are not consistent; docs/papers.md §3.2):
 *   CPP: [ u^2/F^3, 0, -u/F^2, 0 ;  0, v^2/(F^3 P^3), -v/(F^2 P), -v/(F P^2) ]
 *   TPP: [ -1/F, 0, -u/F^2, 0 ;  0, -1/(F P), -v/(F^2 P), -v/(F P^2) ]
 * Valid for any set-up (any C, F, P, point). CCAL_E_INVALID for F <= 0 or
 * P <= 0 or non-finite input. */
ccal_status ccal_visual_line_G(ccal_real G[8], ccal_real Cu, ccal_real Cv, ccal_real F,
                               ccal_real P, ccal_real U, ccal_real V, ccal_vl_ref ref);

/* Sigma_RZ = G Sigma_in G^T (eq 17, A7) with Sigma_in the 4x4 internal block
 * found at cov with leading dimension ld (4 for a 4x4 matrix, 10 for the
 * top-left block of a ccal_refine_covariance result). trace (may be NULL)
 * receives sigma_RZ^2 (eq 20). CCAL_E_INVALID when the block cannot be a
 * covariance (negative variance, |correlation| > 1); CCAL_E_RANGE when S
 * overflows. */
ccal_status ccal_visual_line_cov(ccal_real S[4], ccal_real *trace, const ccal_real G[8],
                                 const ccal_real *cov, int ld);

/* The calibration-independent part (A1): diag(1/F, 1/(FP)) Sigma_U diag(...),
 * Sigma_U (2,2) the image-point covariance (CCAL_E_INVALID when it cannot
 * be one). */
ccal_status ccal_visual_line_noncalib(ccal_real S[4], ccal_real F, ccal_real P,
                                      const ccal_real SigmaU[4]);

/* Eq (27): sigma_F^2 of the two-plane calibration from the (F, Tz) analysis
 * of §5.1. Assumes the standard set-up of §4.1 (P = 1, the near grid fills
 * the image, the far grid's image spacing is Res, isotropic noise sigmaU2,
 * grid sizes from eq 19 taken as continuous). M > 1, Res > 0. */
ccal_status ccal_sigma_f2_eq27(ccal_real *s2, ccal_real F, ccal_real M, ccal_real Res,
                               ccal_real sigmaU2);
/* Eq (28): its limit for M Res << 2: 3/8 (M^4+1) M^2/(M-1)^2 F^2 Res^2 sigmaU2. */
ccal_status ccal_sigma_f2_eq28(ccal_real *s2, ccal_real F, ccal_real M, ccal_real Res,
                               ccal_real sigmaU2);
/* Eq (31): sigma_RZ^2 (CPP, at a corner with U - Cu = V - Cv = 1, P = 1)
 * ~ 2 sigma_F^2 / F^4; neglects the C and P terms of (30) and all
 * correlations (at F = 1 the C term is 40 % of the F term: docs/papers.md §3.2). */
ccal_status ccal_sigma_rz2_eq31(ccal_real *s2, ccal_real sigmaF2, ccal_real F);

/* The depth ratio M in [1.05, 4] that minimises eq (27) at fixed Res, by
 * golden-section search (the function is unimodal there) to 1e-6; at most
 * 100 iterations, *iterations (may be NULL) says how many were used. */
ccal_status ccal_optimal_depth_ratio_eq27(ccal_real *M, int *iterations, ccal_real Res);

/* Parallel stereo (App. II, eq A2-A3): baseline b, visual-line gradients
 * t1 = X1/Z1, t2 = X2/Z2 with variances var1, var2:
 *   Z1 = b / (t1 - t2), X1 = Z1 t1,
 *   var_Z1 = b^2 (var1 + var2) / (t1 - t2)^4          (A3)
 *   var_X1 = Z1^2 var1                                (A3, neglects Z1's error)
 *   var_X1_full = b^2 (t2^2 var1 + t1^2 var2) / (t1 - t2)^4 (first order, both).
 * Any output may be NULL. CCAL_E_DEGENERATE for t1 = t2 (parallel lines) or
 * b = 0; CCAL_E_RANGE when a result overflows. */
ccal_status ccal_stereo_depth(ccal_real *Z1, ccal_real *X1, ccal_real *var_Z1,
                              ccal_real *var_X1, ccal_real *var_X1_full, ccal_real b,
                              ccal_real t1, ccal_real t2, ccal_real var1, ccal_real var2);

/* The two-plane target (§2.1, eq 1-3) in the standard set-up (§4.1, eq 19):
 * an I x I grid of unit spacing centred on the world origin at z = 0 (near)
 * and the same grid at z = Tc (far), seen by a camera with R = identity and
 * T = (0, 0, Tz), Tz = F / (M Res), Tc = (M - 1) Tz (docs/papers.md §3.1's
 * reading of the misprinted eq 19). */
typedef struct ccal_twoplane {
    ccal_real F, P, Cu, Cv; /* normalised intrinsics (standard: P = Cu = Cv = 1) */
    ccal_real M, Res;       /* depth ratio, far-plane image spacing */
    int I;                  /* points per row and column, both planes */
    ccal_real Tz, Tc;
} ccal_twoplane;

/* Fills s for F, M, Res; I = 0 takes eq (19)'s I = round(1 + 2/(M Res)),
 * I >= 2 is used as given. CCAL_E_INVALID for F <= 0, M <= 1, Res <= 0;
 * CCAL_E_RANGE when I exceeds 4096 or Tz, Tc overflow (or underflow to 0). */
ccal_status ccal_twoplane_make(ccal_twoplane *s, ccal_real F, ccal_real M, ccal_real Res, int I);

/* Number of points (2 I^2), and point l = i + j I + k I^2 (eq 2, 3). */
int ccal_twoplane_count(const ccal_twoplane *s);
ccal_status ccal_twoplane_point(ccal_real X[3], const ccal_twoplane *s, int l);

/* The set-up's camera in normalised units (cu = Cu, cv = Cv, f = F, p = P,
 * r = 0, t = (0, 0, Tz)). */
ccal_status ccal_twoplane_camera(ccal_camera *cam, const ccal_twoplane *s);

/* Eq (8) for the set-up: the 10 x 10 covariance of [Cu Cv F P r t] from all
 * 2 I^2 points with isotropic image noise sigmaU2 (normalised units^2),
 * accumulated point by point (no point storage). The internal 4x4 block is
 * Nomura's Sigma_x(in) of the full 10-parameter problem. */
ccal_status ccal_twoplane_covariance(ccal_real cov[CCAL_CAM_NPARAM * CCAL_CAM_NPARAM],
                                     ccal_refine_ws *ws, const ccal_twoplane *s,
                                     ccal_real sigmaU2);

/* The depth ratio minimising sigma_F^2 from the full covariance at fixed
 * Res, F (grid size following eq 19 for each M): a grid over [1.2, 2.4] in
 * steps of 0.02, then steps of 0.002 around the best; 82 covariance
 * evaluations. Only set-ups whose near grid stays inside the image count
 * (eq 19's rounding can push it out, see ccal_twoplane_near_extent);
 * CCAL_E_NO_SOLUTION when none does. *s2 (may be NULL) is sigma_F^2 there
 * (sigmaU2 = 1). */
ccal_status ccal_optimal_depth_ratio_cov(ccal_real *M, ccal_real *s2, ccal_refine_ws *ws,
                                         ccal_real F, ccal_real Res);

/* The same at a fixed grid of I x I marks that fills the near image
 * (Res = 2 / (M (I - 1)) for each M, so the near grid never leaves the
 * image): M in [1.1, 4] in steps of 0.02, then 0.002 around the best (166
 * covariance evaluations). This is the question a user with a given target
 * asks; ccal_optimal_depth_ratio_cov is the paper's (fixed Res).
 * CCAL_E_INVALID for NULL, F <= 0 or I outside 2 .. 4096. */
ccal_status ccal_optimal_depth_ratio_grid(ccal_real *M, ccal_real *s2, ccal_refine_ws *ws,
                                          ccal_real F, int I);

/* Half-width of the near grid's image, normalised (F (I - 1) / (2 Tz)):
 * above 1 its outer marks fall outside the image. Eq (19)'s rounding of I
 * can put them up to a quarter spacing outside. CCAL_E_INVALID for NULL or a
 * set-up not made by ccal_twoplane_make. */
ccal_status ccal_twoplane_near_extent(ccal_real *extent, const ccal_twoplane *s);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_UNCERTAINTY_H */
