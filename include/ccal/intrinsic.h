/* SPDX-License-Identifier: MIT */
/* cornercal intrinsic: image centre and aspect ratio from simple
 * observations (Fukada 1991 §3, §6.1, §6.2).
 *
 * Image coordinates here are raw pixels (u', v') unless stated; point arrays
 * are (n,2) row-major: uv[2*k], uv[2*k + 1]. */
#ifndef CCAL_INTRINSIC_H
#define CCAL_INTRINSIC_H

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Total-least-squares line through n >= 2 points: the line passes through
 * point (the centroid) along the unit vector dir (principal axis of the
 * scatter; its sign points from the first point towards the last). rms (may
 * be NULL) is the RMS perpendicular distance. CCAL_E_DEGENERATE when the points
 * coincide or the direction is undetermined (isotropic scatter). */
ccal_status ccal_line_fit(ccal_real point[2], ccal_real dir[2], ccal_real *rms,
                          const ccal_real *uv, int n);

/* Image centre (§3.1, eq 8): each of ntraj >= 2 trajectories (counts[k] >= 2
 * consecutive points of uv, the image track of one target point while zoom or
 * distance changes) is fitted by ccal_line_fit; the centre is the point with
 * the least sum of squared distances to all lines. rms_px (may be NULL): RMS
 * distance of the centre from the lines. CCAL_E_DEGENERATE when the lines are
 * all (nearly) parallel: the smallest eigenvalue of sum(n n^T) below 1e-6
 * (1e-4 in float) of the largest. */
ccal_status ccal_image_centre(ccal_real centre[2], ccal_real *rms_px, const ccal_real *uv,
                              const int *counts, int ntraj);

/* Aspect ratio rat = s_y / s_x from one image (eq 12): target points P, Q
 * facing the camera with world offsets dX = X_P - X_Q, dY = Y_P - Y_Q, images
 * p, q (centred u', v'). rat = dY (u'_p - u'_q) / (dX (v'_p - v'_q)).
 * CCAL_E_DEGENERATE when dX, dY or the image differences vanish. */
/* (CCAL_E_RANGE when the result overflows or underflows to 0.) */
ccal_status ccal_rat_single(ccal_real *rat, const ccal_real p[2], const ccal_real q[2],
                            ccal_real dX, ccal_real dY);

/* f_x, f_y from two images of P, Q at distances differing by dZ = Z1 - Z2
 * with the focal length unchanged (eq 13); the same data give rat = f_x / f_y
 * (eq 14). p1, q1 in image 1, p2, q2 in image 2. Either output may be NULL.
 * CCAL_E_DEGENERATE when the image differences do not change between the
 * images, or dX, dY, dZ vanish. */
/* (CCAL_E_RANGE when a result overflows.) */
ccal_status ccal_f_two_images(ccal_real *fx, ccal_real *fy, const ccal_real p1[2],
                              const ccal_real q1[2], const ccal_real p2[2],
                              const ccal_real q2[2], ccal_real dX, ccal_real dY,
                              ccal_real dZ);

/* Pixel size and aspect ratio from sensor and digitiser data (§3.2.3,
 * §6.2.3): the sensor's active width and height (mm), the time the camera
 * takes to read one line of its cells (us) and the time window in which the
 * digitiser takes its samples_per_line samples (us), and the number of lines
 * digitised over the active height:
 *   s_x = width * (digitiser_us / camera_line_us) / samples_per_line,
 *   s_y = height / lines,  rat = s_y / s_x.
 * Any output may be NULL. CCAL_E_INVALID for non-positive inputs;
 * CCAL_E_RANGE when s_x, s_y or rat overflow or underflow to 0. */
ccal_status ccal_rat_physical(ccal_real *sx_mm, ccal_real *sy_mm, ccal_real *rat,
                              ccal_real width_mm, ccal_real height_mm,
                              ccal_real camera_line_us, ccal_real digitiser_us,
                              int samples_per_line, int lines);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_INTRINSIC_H */
