/* SPDX-License-Identifier: MIT */
/* Internal fast path of the camera model (not installed). */
#ifndef CCAL_CAMERA_INTERNAL_H
#define CCAL_CAMERA_INTERNAL_H

#include "ccal/camera.h"
#include "ccal_internal.h"

/* Projection without input checks (the caller validated prep and X), with
 * the Jacobian rows over [cu cv f p r0 r1 r2 t0 t1 t2]: J0 for u, J1 for v
 * (both NULL for the value only) and, with a lens, K0, K1 over its
 * coefficients (may be NULL; untouched without a lens). local_rot: the
 * rotation columns are with respect to a left perturbation
 * R <- exp([d]x) R instead of r (no Jl needed). with_lens: 0 when the
 * caller knows the camera is a pinhole (the hot loops decide once, so the
 * pinhole code stays as lean as it was), else 1. CCAL_E_BEHIND when
 * z <= 0, CCAL_E_RANGE beyond the lens's valid radius. Defined below.
 * ccal_camera_jac_: the same without lens columns. */

/* ccal_camera_prepare, with_jl = 0 skipping the rotation Jacobian Jl. */
ccal_status ccal_camera_prepare_(ccal_camera_prep *prep, const ccal_camera *cam, int with_jl);

/* The lens path of ccal_camera_jack_ (src/camera.c), from the camera-frame
 * point xc (z already checked). */
ccal_status ccal_camera_jac_lens_(const ccal_camera_prep *prep, const ccal_real xc[3],
                                  ccal_real uv[2], ccal_real J0[10],
                                  ccal_real J1[10], ccal_real K0[CCAL_LENS_NK],
                                  ccal_real K1[CCAL_LENS_NK], int local_rot);

/* Pose columns 4..9 of the rows of f_u x/z (J0) and f_v y/z (J1) for the
 * camera-frame point (x, y, z), xn = x/z, yn = y/z, a = f_u / z,
 * b = f_v / z: the pinhole's with (f, f p), the normalised point's with
 * f_u = f_v = 1. */
static inline void ccal_camera_pose_rows_(const ccal_camera_prep *prep,
                                          ccal_real x, ccal_real y, ccal_real z, ccal_real xn,
                                          ccal_real yn, ccal_real a, ccal_real b, ccal_real J0[10],
                                          ccal_real J1[10], int local_rot)
{
    int k;
    if (local_rot) {
        /* R <- exp([d]x) R: d x_cam / d d_k = e_k x y with y = R X */
        const ccal_real *t = prep->cam.t;
        const ccal_real y0 = x - t[0], y1 = y - t[1], y2 = z - t[2];
        J0[4] = -a * xn * y1;
        J1[4] = -b * (y2 + yn * y1);
        J0[5] = a * (y2 + xn * y0);
        J1[5] = b * yn * y0;
        J0[6] = -a * y1;
        J1[6] = b * y0;
    } else {
        /* d x_cam / d r = -[y]x Jl: the local rows times Jl */
        const ccal_real *t = prep->cam.t, *L = prep->Jl;
        const ccal_real y0 = x - t[0], y1 = y - t[1], y2 = z - t[2];
        const ccal_real l0 = -a * xn * y1, l1 = a * (y2 + xn * y0), l2 = -a * y1;
        const ccal_real m0 = -b * (y2 + yn * y1), m1 = b * yn * y0, m2 = b * y0;
        for (k = 0; k < 3; k++) {
            J0[4 + k] = l0 * L[k] + l1 * L[3 + k] + l2 * L[6 + k];
            J1[4 + k] = m0 * L[k] + m1 * L[3 + k] + m2 * L[6 + k];
        }
    }
    /* d x_cam / d t = I */
    J0[7] = a; J0[8] = CCAL_R(0); J0[9] = -a * xn;
    J1[7] = CCAL_R(0); J1[8] = b; J1[9] = -b * yn;
}

/* inline: it is the inner loop of every solver */
static CCAL_INLINE_ALWAYS_ ccal_status ccal_camera_jack_(const ccal_camera_prep *prep, const ccal_real X[3],
                                            ccal_real uv[2], ccal_real J0[10], ccal_real J1[10],
                                            ccal_real K0[CCAL_LENS_NK], ccal_real K1[CCAL_LENS_NK],
                                            int local_rot, int with_lens)
{
    const ccal_camera *c = &prep->cam;
    const ccal_real *R = prep->R;
    const ccal_real X0 = X[0], X1 = X[1], X2 = X[2];
    const ccal_real x = R[0] * X0 + R[1] * X1 + R[2] * X2 + c->t[0];
    const ccal_real y = R[3] * X0 + R[4] * X1 + R[5] * X2 + c->t[1];
    const ccal_real z = R[6] * X0 + R[7] * X1 + R[8] * X2 + c->t[2];
    ccal_real iz, xn, yn, fz;
    /* z must stand above its own rounding (8 eps times the sum of the
     * magnitudes of its terms): a point at the lens centre has z of rounding
     * size and a meaningless direction */
    if (!(z > CCAL_R(8) * CCAL_EPS_ *
                  (ccal_fabs_(R[6] * X0) + ccal_fabs_(R[7] * X1) + ccal_fabs_(R[8] * X2) +
                   ccal_fabs_(c->t[2])))) {
        return CCAL_E_BEHIND;
    }
    if (with_lens && c->lens.model != CCAL_LENS_NONE) {
        const ccal_real xc[3] = {x, y, z};
        return ccal_camera_jac_lens_(prep, xc, uv, J0, J1, K0, K1, local_rot);
    }
    iz = CCAL_R(1) / z;
    xn = x * iz;
    yn = y * iz;
    fz = c->f * iz;
    uv[0] = c->cu + c->f * xn;
    uv[1] = c->cv + c->f * c->p * yn;
    if (!(ccal_fabs_(uv[0]) <= CCAL_REAL_MAX_ && ccal_fabs_(uv[1]) <= CCAL_REAL_MAX_ &&
          ccal_fabs_(fz * xn) <= CCAL_REAL_MAX_ && ccal_fabs_(fz * yn) <= CCAL_REAL_MAX_)) {
        return CCAL_E_BEHIND; /* so close to the camera plane that u, v or d/dz overflow */
    }
    if (J0 == NULL) {
        return CCAL_OK;
    }
    /* d[u v]/d x_cam = [f/z, 0, -f x/z^2; 0, f p/z, -f p y/z^2] */
    J0[0] = CCAL_R(1); J0[1] = CCAL_R(0); J0[2] = xn; J0[3] = CCAL_R(0);
    J1[0] = CCAL_R(0); J1[1] = CCAL_R(1); J1[2] = c->p * yn; J1[3] = c->f * yn;
    ccal_camera_pose_rows_(prep, x, y, z, xn, yn, fz, fz * c->p, J0, J1, local_rot);
    return CCAL_OK;
}

static inline ccal_status ccal_camera_jac_(const ccal_camera_prep *prep, const ccal_real X[3],
                                           ccal_real uv[2], ccal_real J0[10], ccal_real J1[10],
                                           int local_rot)
{
    return ccal_camera_jack_(prep, X, uv, J0, J1, NULL, NULL, local_rot, 1);
}

/* J_point (2,3) from the rows J0, J1 over [cu cv f p r t]: d x_cam / d X
 * = R, the translation columns times R; CCAL_E_RANGE when its sums
 * overflow (every column finite) */
static inline ccal_status ccal_camera_point_rows_(ccal_real Jx[6], const ccal_real J0[10], const ccal_real J1[10],
                                                  const ccal_real R[9])
{
    Jx[0] = J0[7] * R[0] + J0[8] * R[3] + J0[9] * R[6];
    Jx[1] = J0[7] * R[1] + J0[8] * R[4] + J0[9] * R[7];
    Jx[2] = J0[7] * R[2] + J0[8] * R[5] + J0[9] * R[8];
    Jx[3] = J1[7] * R[0] + J1[8] * R[3] + J1[9] * R[6];
    Jx[4] = J1[7] * R[1] + J1[8] * R[4] + J1[9] * R[7];
    Jx[5] = J1[7] * R[2] + J1[8] * R[5] + J1[9] * R[8];
    return ccal_finite_n_(Jx, 6) ? CCAL_OK : CCAL_E_RANGE;
}

/* ccal_camera_project_prepared(prep, X, uv, NULL, NULL, Jx) for a prep
 * ccal_camera_prepare accepted (Jx may be NULL), inline for a pinhole: the
 * triangulation's inner loop. A lens, or a non-finite X, goes through
 * ccal_camera_project_full. The pinhole's overflow test is on uv and Jx
 * (project_full's is on every Jacobian column it forms). */
static CCAL_INLINE_ALWAYS_ ccal_status ccal_camera_point_(const ccal_camera_prep *prep, const ccal_real X[3],
                                                          ccal_real uv[2], ccal_real Jx[6])
{
    ccal_real J0[10], J1[10];
    if (prep->cam.lens.model != CCAL_LENS_NONE || !ccal_finite_n_(X, 3)) {
        return ccal_camera_project_full(prep, X, uv, NULL, NULL, Jx, NULL);
    }
    if (Jx == NULL) {
        return ccal_camera_jack_(prep, X, uv, NULL, NULL, NULL, NULL, 1, 0);
    }
    CCAL_TRY_(ccal_camera_jack_(prep, X, uv, J0, J1, NULL, NULL, 1, 0));
    return ccal_camera_point_rows_(Jx, J0, J1, prep->R);
}

#endif
