/* SPDX-License-Identifier: MIT */
/* cornercal geom: rotations, the three papers' Euler compositions,
 * rotation vectors, rigid transforms and Fukada's pan/tilt/zoom frame chain.
 *
 * Conventions
 * - A 3x3 matrix is a row-major array: M[3*i + j] is row i, column j.
 * - Unless a function says otherwise, matrices act on column vectors: y = M x.
 * - A rigid transform T_a_b maps coordinates in frame b to frame a:
 *   x_a = R x_b + t.
 * - Angles are in radians. All functions return CCAL_OK or CCAL_E_INVALID
 *   (NULL pointer, NaN/Inf input) unless listed otherwise; outputs are only
 *   written on success.
 */
#ifndef CCAL_GEOM_H
#define CCAL_GEOM_H

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Active right-handed rotations about the X, Y, Z axes:
 * R_x(a) = [1 0 0; 0 c -s; 0 s c], R_y(a) = [c 0 s; 0 1 0; -s 0 c],
 * R_z(a) = [c -s 0; s c 0; 0 0 1]. */
ccal_status ccal_rot_x(ccal_real R[9], ccal_real angle_rad);
ccal_status ccal_rot_y(ccal_real R[9], ccal_real angle_rad);
ccal_status ccal_rot_z(ccal_real R[9], ccal_real angle_rad);

/* Fukada 1991 §2.3: R1w(alpha, beta, gamma) exactly as printed, used with
 * row vectors: (P) = <P> R1w T1w, so row i of R is camera axis i in world
 * coordinates. R1w = R_z(gamma)^T R_x(alpha)^T R_y(beta)^T, i.e. the camera is
 * turned about Y by beta, then X by alpha, then Z by gamma. As a column-vector
 * matrix the same array maps world directions into the camera frame.
 * Rmn (eq 3) is ccal_fukada_rot(R, mu, nu, 0); R43 (eq 6) is
 * ccal_fukada_rot(R, phi, psi, 0). */
ccal_status ccal_fukada_rot(ccal_real R[9], ccal_real alpha, ccal_real beta,
                            ccal_real gamma);

/* Inverse of ccal_fukada_rot: alpha in [-pi/2, pi/2], beta and gamma in
 * (-pi, pi]. At gimbal lock (|cos alpha| < 1e-6 in float, 1e-12 in double)
 * gamma is set to 0 and beta carries the whole turn about the common axis.
 * R must be a rotation (orthonormal to 1e-4 in float, 1e-9 in double, det +1),
 * else CCAL_E_INVALID. */
ccal_status ccal_fukada_angles(ccal_real *alpha, ccal_real *beta,
                               ccal_real *gamma, const ccal_real R[9]);

/* Kaneko & Ikemoto 2002 eq (1): M = M_Y(alpha) M_X(phi) M_Z(theta) with the
 * paper's matrices M_X(a) = [1 0 0; 0 c s; 0 -s c], M_Y(a) = [c 0 -s; 0 1 0;
 * s 0 c], M_Z(a) = [c s 0; -s c 0; 0 0 1]; q = M (p - O*) in the camera
 * frame whose Y axis is the optical axis. */
ccal_status ccal_kaneko_rot(ccal_real M[9], ccal_real theta, ccal_real phi,
                            ccal_real alpha);

/* Inverse: phi in [-pi/2, pi/2], theta and alpha in (-pi, pi]. At gimbal lock
 * (|cos phi| tiny, thresholds as above) alpha is set to 0. */
ccal_status ccal_kaneko_angles(ccal_real *theta, ccal_real *phi,
                               ccal_real *alpha, const ccal_real M[9]);

/* Nomura 2005: cRw = R_z(psi) R_y(theta) R_x(phi) (c = cRw w + T). The paper
 * does not print its Euler order; this is the project's documented choice.
 * At the zero angles of the paper's standard set-up nothing depends on it. */
ccal_status ccal_nomura_rot(ccal_real R[9], ccal_real phi, ccal_real theta,
                            ccal_real psi);

/* Inverse: theta in [-pi/2, pi/2], phi and psi in (-pi, pi]. At gimbal lock
 * psi is set to 0. */
ccal_status ccal_nomura_angles(ccal_real *phi, ccal_real *theta,
                               ccal_real *psi, const ccal_real R[9]);

/* Largest rotation-vector length (rad) accepted: beyond it the angle's
 * rounding (|r| eps) is no longer small, and |r|^2 may overflow. */
#define CCAL_ROTVEC_MAX 1000

/* Rotation vector (axis * angle) to matrix (Rodrigues). dR_dr, if not NULL,
 * receives the derivatives: dR_dr[9*k + 3*i + j] = d R[i][j] / d r[k]
 * (shape (3,3,3)); exact for every r, including r = 0. CCAL_E_INVALID for
 * |r| > CCAL_ROTVEC_MAX. */
ccal_status ccal_rodrigues(ccal_real R[9], ccal_real dR_dr[27],
                           const ccal_real r[3]);

/* Matrix to rotation vector, |r| in [0, pi]; accurate near 0 and near pi
 * (near pi the axis comes from the symmetric part, and the sign is fixed so
 * that r . (R - R^T) >= 0; at exactly pi either sign is a valid answer).
 * R must be a rotation (tolerances as for ccal_fukada_angles). */
ccal_status ccal_rodrigues_inv(ccal_real r[3], const ccal_real R[9]);

/* x_a = R x_b + t: the transform T_a_b. */
typedef struct ccal_rigid {
    ccal_real R[9]; /* (3,3) rotation */
    ccal_real t[3]; /* (3) translation */
} ccal_rigid;

/* The rigid functions: CCAL_E_INVALID when R is not a rotation (as for
 * ccal_fukada_angles) or a value is not finite, CCAL_E_RANGE when a result
 * overflows; the outputs are then untouched.
 * T_a_c = T_a_b * T_b_c. The output may alias either input. */
ccal_status ccal_rigid_compose(ccal_rigid *T_a_c, const ccal_rigid *T_a_b,
                               const ccal_rigid *T_b_c);
/* T_b_a = inverse of T_a_b. The output may alias the input. */
ccal_status ccal_rigid_invert(ccal_rigid *T_b_a, const ccal_rigid *T_a_b);
/* x_a = R x_b + t. x_a may alias x_b. */
ccal_status ccal_rigid_apply(ccal_real x_a[3], const ccal_rigid *T_a_b,
                             const ccal_real x_b[3]);
/* d_a = R d_b (directions ignore the translation). d_a may alias d_b. */
ccal_status ccal_rigid_apply_dir(ccal_real d_a[3], const ccal_rigid *T_a_b,
                                 const ccal_real d_b[3]);

/* Fukada 1991 §2: a camera frame k in the paper's row-vector form,
 * (P) = [P] R_kw + T_k: rows of R are the camera axes in world coordinates and
 * T is the lens centre in world coordinates. */
typedef struct ccal_fukada_pose {
    ccal_real R[9]; /* (3,3) R_kw */
    ccal_real T[3]; /* (3) lens centre, world */
} ccal_fukada_pose;

/* Camera frame k+1 from frame k by a pan about the rotation centre: turned
 * about the camera Y axis by angle_y, then about X by angle_x (eq 3 with
 * Rmn(nu, mu), eq 6 with R43(psi, phi)). t_cam is the rotation-centre vector
 * t_k (from the rotation centre to the lens centre) in camera-k coordinates;
 * its components are the same in frame k+1. Derived from eq (3):
 * R_{k+1,w} = Rpan R_kw, T_{k+1} = T_k + t R_{k+1,w} - t R_kw. */
ccal_status ccal_fukada_pan(ccal_fukada_pose *out, const ccal_fukada_pose *in,
                            const ccal_real t_cam[3], ccal_real angle_y,
                            ccal_real angle_x);

/* Camera frame 3 from frame 2 by zooming (eq 4, 5): the lens centre moves dz
 * along the optical axis. out->R = in->R, out->T = in->T + dz * (row 3 of R).
 * If f is not NULL, *f += dz (f3 = f2 + dz); if t_cam is not NULL it is the
 * rotation-centre vector, updated by eq (5): t_z' = t_z + dz. */
ccal_status ccal_fukada_zoom(ccal_fukada_pose *out, const ccal_fukada_pose *in,
                             ccal_real dz, ccal_real *f, ccal_real t_cam[3]);

/* The same frame as a rigid transform T_cam_world: x_cam = R (X - T). */
ccal_status ccal_fukada_pose_to_rigid(ccal_rigid *T_cam_world,
                                      const ccal_fukada_pose *pose);
ccal_status ccal_fukada_pose_from_rigid(ccal_fukada_pose *pose,
                                        const ccal_rigid *T_cam_world);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_GEOM_H */
