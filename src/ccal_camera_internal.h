/* Internal fast path of the camera model (not installed). */
#ifndef CCAL_CAMERA_INTERNAL_H
#define CCAL_CAMERA_INTERNAL_H

#include "ccal/camera.h"
#include "ccal_internal.h"

/* Projection without input checks (the caller validated prep and X), with
 * the Jacobian rows over [cu cv f p r0 r1 r2 t0 t1 t2]: J0 for u, J1 for v
 * (both NULL for the value only). local_rot: the rotation columns are with
 * respect to a left perturbation R <- exp([d]x) R instead of r (no dR_dr
 * needed). CCAL_E_BEHIND when z <= 0. */
static inline ccal_status ccal_camera_jac_(const ccal_camera_prep *prep, const ccal_real X[3],
                                           ccal_real uv[2], ccal_real J0[10], ccal_real J1[10],
                                           int local_rot);

/* ccal_camera_prepare, with_dR = 0 skipping the rotation derivatives. */
ccal_status ccal_camera_prepare_(ccal_camera_prep *prep, const ccal_camera *cam, int with_dR);


/* inline: it is the inner loop of every solver */
static inline ccal_status ccal_camera_jac_(const ccal_camera_prep *prep, const ccal_real X[3],
                                           ccal_real uv[2], ccal_real J0[10], ccal_real J1[10],
                                           int local_rot)
{
    const ccal_camera *c = &prep->cam;
    const ccal_real *R = prep->R;
    const ccal_real X0 = X[0], X1 = X[1], X2 = X[2];
    ccal_real x = R[0] * X0 + R[1] * X1 + R[2] * X2 + c->t[0];
    ccal_real y = R[3] * X0 + R[4] * X1 + R[5] * X2 + c->t[1];
    ccal_real z = R[6] * X0 + R[7] * X1 + R[8] * X2 + c->t[2];
    ccal_real iz, xn, yn, fz, fpz;
    int k;
    /* z must stand above its own rounding (8 eps times the sum of the
     * magnitudes of its terms): a point at the lens centre has z of rounding
     * size and a meaningless direction */
    if (!(z > CCAL_R(8) * CCAL_EPS_ *
                  (ccal_fabs_(R[6] * X0) + ccal_fabs_(R[7] * X1) + ccal_fabs_(R[8] * X2) +
                   ccal_fabs_(c->t[2])))) {
        return CCAL_E_BEHIND;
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
    fpz = fz * c->p;
    J0[0] = CCAL_R(1); J0[1] = CCAL_R(0); J0[2] = xn; J0[3] = CCAL_R(0);
    J1[0] = CCAL_R(0); J1[1] = CCAL_R(1); J1[2] = c->p * yn; J1[3] = c->f * yn;
    if (local_rot) {
        /* R <- exp([d]x) R: d x_cam / d d_k = e_k x y with y = R X */
        const ccal_real y0 = x - c->t[0], y1 = y - c->t[1], y2 = z - c->t[2];
        J0[4] = -fz * xn * y1;
        J1[4] = -fpz * (y2 + yn * y1);
        J0[5] = fz * (y2 + xn * y0);
        J1[5] = fpz * yn * y0;
        J0[6] = -fz * y1;
        J1[6] = fpz * y0;
    } else {
        for (k = 0; k < 3; k++) {
            /* d x_cam / d r_k = (dR/dr_k) X */
            const ccal_real *D = prep->dR_dr + 9 * k;
            ccal_real dx = D[0] * X0 + D[1] * X1 + D[2] * X2;
            ccal_real dy = D[3] * X0 + D[4] * X1 + D[5] * X2;
            ccal_real dz = D[6] * X0 + D[7] * X1 + D[8] * X2;
            J0[4 + k] = fz * (dx - xn * dz);
            J1[4 + k] = fpz * (dy - yn * dz);
        }
    }
    /* d x_cam / d t = I */
    J0[7] = fz; J0[8] = CCAL_R(0); J0[9] = -fz * xn;
    J1[7] = CCAL_R(0); J1[8] = fpz; J1[9] = -fpz * yn;
    return CCAL_OK;
}

#endif
