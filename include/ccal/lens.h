/* SPDX-License-Identifier: MIT */
/* cornercal lens: the distortion models of OpenCV, on normalised image
 * coordinates, with analytic Jacobians and a bounded undistortion.
 *
 * A point in the camera frame (x_c, y_c, z_c), z_c > 0, has the normalised
 * (undistorted) coordinates x = x_c / z_c, y = y_c / z_c, r^2 = x^2 + y^2.
 * The lens maps them to distorted normalised coordinates (xd, yd); the
 * pixel is then u = cu + f xd, v = cv + f p yd (ccal/camera.h). Models and
 * the coefficient order of k[] (exactly OpenCV's distCoeffs order):
 *
 *   CCAL_LENS_NONE      ideal pinhole: xd = x (k[] all 0)
 *   CCAL_LENS_RADTAN    k1 k2 p1 p2 k3 (OpenCV's default five; ROS plumb_bob)
 *   CCAL_LENS_RATIONAL  k1 k2 p1 p2 k3 k4 k5 k6 (OpenCV CALIB_RATIONAL_MODEL;
 *                       ROS rational_polynomial):
 *       q  = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
 *       xd = x q + 2 p1 x y + p2 (r^2 + 2 x^2)
 *       yd = y q + p1 (r^2 + 2 y^2) + 2 p2 x y
 *   CCAL_LENS_FISHEYE   k1 k2 k3 k4 (OpenCV cv::fisheye; ROS equidistant):
 *       theta = atan(r), theta_d = theta (1 + k1 theta^2 + k2 theta^4
 *       + k3 theta^6 + k4 theta^8), xd = (theta_d / r) x, yd = (theta_d / r) y
 *
 * Coefficients past the model's count must be 0. The valid radius r_valid
 * is where the radial map stops being one-to-one: the first r > 0 at which
 * d(r q)/dr <= 0 or the rational denominator <= 0 (radtan, rational), or
 * the first theta at which d theta_d / d theta <= 0 (fisheye); searched up
 * to CCAL_LENS_R_MAX (r = 20, 87 degrees off the axis; theta < pi/2). Points
 * beyond it are not projected and not undistorted (CCAL_E_RANGE): there the
 * polynomial folds back and one distorted point has several rays. The
 * tangential terms (p1, p2) are not part of the radius. */
#ifndef CCAL_LENS_H
#define CCAL_LENS_H

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ccal_lens_model {
    CCAL_LENS_NONE = 0,
    CCAL_LENS_RADTAN = 1,
    CCAL_LENS_RATIONAL = 2,
    CCAL_LENS_FISHEYE = 3
} ccal_lens_model;

#define CCAL_LENS_NK 8        /* the largest coefficient count (rational) */
#define CCAL_LENS_R_MAX 20.0  /* the largest normalised radius ever valid */

typedef struct ccal_lens {
    ccal_lens_model model;
    ccal_real k[CCAL_LENS_NK]; /* OpenCV order, see above; unused ones 0 */
} ccal_lens;

/* The number of coefficients of a model (0, 5, 8, 4); -1 for an unknown one. */
int ccal_lens_ncoef(ccal_lens_model model);

/* CCAL_OK when the model is known and its coefficients finite (unused ones
 * 0) and *r_valid > 0 receives the valid radius in normalised undistorted
 * coordinates (CCAL_LENS_R_MAX when the map is one-to-one that far; the
 * fisheye radius is tan(theta_valid), at most CCAL_LENS_R_MAX);
 * r_valid may be NULL. CCAL_E_INVALID otherwise; CCAL_E_RANGE when the map
 * folds before r = 1e-3 (coefficients no real lens has). Bounded work: a
 * fixed scan of 1024 steps and 64 bisections. */
ccal_status ccal_lens_check(const ccal_lens *lens, ccal_real *r_valid);

/* Distorts the normalised point xn = (x, y) into xd. Each Jacobian may be
 * NULL: J_x (2,2) d xd / d xn; J_k (2, CCAL_LENS_NK) d xd / d k in the
 * order of k[] (columns past the model's count are 0). Row-major. Does not
 * check the valid radius (ccal_lens_check gives it): CCAL_E_INVALID for
 * NULL or non-finite input, an unknown model; CCAL_E_RANGE when the
 * result overflows. */
ccal_status ccal_lens_distort(const ccal_lens *lens, const ccal_real xn[2], ccal_real xd[2],
                              ccal_real J_x[4], ccal_real J_k[2 * CCAL_LENS_NK]);

/* Inverts ccal_lens_distort: the normalised point xn whose distortion is
 * xd, inside the valid radius r_valid (from ccal_lens_check).
 * Radtan/rational: Newton's method on the 2x2 system, started at the
 * inverse of the radial part alone (a bracketed 1-D solve of at most 60
 * steps, not counted), each step halved until it stays inside r_valid and
 * lowers the residual; fisheye: a safeguarded Newton (bisection fallback)
 * on theta in [0, theta_valid]. At most max_iter steps (max_iter >= 1);
 * converged when |distort(xn) - xd| <= 8 eps (1 + |xd|) in each
 * coordinate, or when no step lowers the residual and the Newton step's
 * |dx| + |dy| is within 16 eps (1 + |x| + |y|) (the rounding floor of a
 * strong lens, whose distort has larger rounding errors than the first
 * test allows). *iterations (may be NULL) receives the steps used.
 *   CCAL_OK               xn written
 *   CCAL_E_RANGE          no point inside the valid radius distorts to xd:
 *                         fisheye, theta_d beyond theta_valid's; radtan, no
 *                         step helps with the iterate at the boundary
 *   CCAL_E_NOT_CONVERGED  the cap was reached, or no step lowers a residual
 *                         above rounding level (the map is not one-to-one
 *                         there: tangential terms as large as the radial
 *                         ones); xn holds the last iterate
 *   CCAL_E_INVALID        NULL, non-finite input, r_valid <= 0, max_iter < 1,
 *                         an unknown model or non-finite coefficients */
ccal_status ccal_lens_undistort(const ccal_lens *lens, ccal_real r_valid, const ccal_real xd[2],
                                ccal_real xn[2], int max_iter, int *iterations);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_LENS_H */
