/* SPDX-License-Identifier: MIT */
/* The lens formulas of ccal/lens.h and the camera model of ccal/camera.h
 * evaluated in double by the tests themselves (independent of src/). */
#ifndef CCAL_TEST_LENS_REF_H
#define CCAL_TEST_LENS_REF_H

#include <math.h>

#include "ccal/camera.h"

/* the formulas of lens.h evaluated in double by the test */
static inline void ref_distort(const ccal_lens *L, const double xn[2], double xd[2])
{
    const double x = xn[0], y = xn[1], r2 = x * x + y * y;
    double k[CCAL_LENS_NK];
    int i;
    for (i = 0; i < CCAL_LENS_NK; i++) {
        k[i] = (double)L->k[i];
    }
    if (L->model == CCAL_LENS_NONE) {
        xd[0] = x;
        xd[1] = y;
    } else if (L->model == CCAL_LENS_FISHEYE) {
        const double r = sqrt(r2), th = atan(r), t2 = th * th;
        const double td = th * (1 + k[0] * t2 + k[1] * t2 * t2 + k[2] * t2 * t2 * t2 + k[3] * t2 * t2 * t2 * t2);
        const double s = r > 0 ? td / r : 1;
        xd[0] = s * x;
        xd[1] = s * y;
    } else {
        const double q = (1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2) /
                         (1 + k[5] * r2 + k[6] * r2 * r2 + k[7] * r2 * r2 * r2);
        xd[0] = x * q + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
        xd[1] = y * q + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
    }
}

/* u, v of world point X through cam, all in double: Rodrigues' formula,
 * x_c = R X + t, the lens, the intrinsics */
static inline void ref_project(const ccal_camera *c, const double X[3], double uv[2])
{
    const double r0 = (double)c->r[0], r1 = (double)c->r[1], r2 = (double)c->r[2];
    const double th = sqrt(r0 * r0 + r1 * r1 + r2 * r2);
    const double a = th > 0 ? sin(th) / th : 1, b = th > 0 ? (1 - cos(th)) / (th * th) : 0.5;
    const double K[9] = {0, -r2, r1, r2, 0, -r0, -r1, r0, 0};
    double R[9], xc[3], xn[2], xd[2];
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double kk = 0;
            for (k = 0; k < 3; k++) {
                kk += K[3 * i + k] * K[3 * k + j];
            }
            R[3 * i + j] = (i == j ? 1.0 : 0.0) + a * K[3 * i + j] + b * kk;
        }
    }
    for (i = 0; i < 3; i++) {
        xc[i] = R[3 * i] * X[0] + R[3 * i + 1] * X[1] + R[3 * i + 2] * X[2] + (double)c->t[i];
    }
    xn[0] = xc[0] / xc[2];
    xn[1] = xc[1] / xc[2];
    ref_distort(&c->lens, xn, xd);
    uv[0] = (double)c->cu + (double)c->f * xd[0];
    uv[1] = (double)c->cv + (double)c->f * (double)c->p * xd[1];
}

#endif
