/* SPDX-License-Identifier: MIT */
/* Direct linear transformation (Kaneko & Ikemoto 2002 §4); see ccal/dlt.h. */
#include <string.h>

#include "ccal/dlt.h"
#include "ccal/geom.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"

ccal_status ccal_normaliser_(ccal_real c[3], ccal_real *s, const ccal_real *p, int n, int d,
                            ccal_real target)
{
    ccal_real m = CCAL_R(0);
    int i, k;
    for (k = 0; k < d; k++) {
        c[k] = CCAL_R(0);
    }
    for (i = 0; i < n; i++) {
        for (k = 0; k < d; k++) {
            c[k] += p[d * i + k];
        }
    }
    for (k = 0; k < d; k++) {
        c[k] /= (ccal_real)n;
    }
    for (i = 0; i < n; i++) {
        ccal_real r = CCAL_R(0);
        for (k = 0; k < d; k++) {
            ccal_real a = p[d * i + k] - c[k];
            r += a * a;
        }
        m += ccal_sqrt_(r);
    }
    m /= (ccal_real)n;
    if (!(m > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    *s = target / m;
    return CCAL_OK;
}

ccal_status ccal_dlt_solve(ccal_real L[11], ccal_real *rms_px, ccal_dlt_ws *ws, const ccal_real *X,
                           const ccal_real *uv, int n)
{
    ccal_real cw[3], sw, ci[3], si, C[9], w[3], V[9], l[11], tol;
    ccal_real P[12];
    int i, j, k, rank;
    CCAL_CHECK_(L != NULL && ws != NULL && X != NULL && uv != NULL && n >= 6);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    CCAL_TRY_(ccal_normaliser_(cw, &sw, X, n, 3, ccal_sqrt_(CCAL_R(3))));
    CCAL_TRY_(ccal_normaliser_(ci, &si, uv, n, 2, ccal_sqrt_(CCAL_R(2))));
    /* coplanar points: the scatter of the normalised points has a null direction */
    memset(C, 0, sizeof C);
    for (i = 0; i < n; i++) {
        ccal_real a[3];
        for (k = 0; k < 3; k++) {
            a[k] = sw * (X[3 * i + k] - cw[k]);
        }
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++) {
                C[3 * j + k] += a[j] * a[k];
            }
        }
    }
    CCAL_TRY_(ccal_sym3_eig_(w, V, C));
#if CCAL_REAL_IS_FLOAT
    tol = CCAL_R(1e-3);
#else
    tol = CCAL_R(1e-6);
#endif
    if (!(w[0] > tol * w[2])) {
        return CCAL_E_DEGENERATE;
    }
    /* (14) linearised, normalised: rows [x y z 1 0 0 0 0 -u x -u y -u z] = u */
    memset(ws->N, 0, sizeof ws->N);
    memset(ws->g, 0, sizeof ws->g);
    for (i = 0; i < n; i++) {
        ccal_real x = sw * (X[3 * i] - cw[0]), y = sw * (X[3 * i + 1] - cw[1]);
        ccal_real z = sw * (X[3 * i + 2] - cw[2]);
        ccal_real u = si * (uv[2 * i] - ci[0]), v = si * (uv[2 * i + 1] - ci[1]);
        ccal_real r0[11] = {x, y, z, CCAL_R(1), CCAL_R(0), CCAL_R(0), CCAL_R(0), CCAL_R(0), -u * x, -u * y, -u * z};
        ccal_real r1[11] = {CCAL_R(0), CCAL_R(0), CCAL_R(0), CCAL_R(0), x, y, z, CCAL_R(1), -v * x, -v * y, -v * z};
        for (j = 0; j < 11; j++) {
            for (k = 0; k <= j; k++) {
                ws->N[11 * j + k] += r0[j] * r0[k] + r1[j] * r1[k];
            }
            ws->g[j] += r0[j] * u + r1[j] * v;
        }
    }
    if (ccal_chol_(ws->N, 11, &rank) != CCAL_OK) {
        return CCAL_E_DEGENERATE;
    }
    memcpy(l, ws->g, sizeof l);
    CCAL_TRY_(ccal_chol_solve_(ws->N, 11, l));
    /* denormalise: P = Ti^-1 Pn Tw, Tw = [sw I, -sw cw; 0 1], Ti = [si I, -si ci; 0 1] */
    {
        ccal_real Pn[12], T[12];
        for (k = 0; k < 11; k++) {
            Pn[k] = l[k];
        }
        Pn[11] = CCAL_R(1);
        for (j = 0; j < 3; j++) { /* T = Pn Tw */
            ccal_real s = CCAL_R(0);
            for (k = 0; k < 3; k++) {
                T[4 * j + k] = Pn[4 * j + k] * sw;
                s += Pn[4 * j + k] * sw * cw[k];
            }
            T[4 * j + 3] = Pn[4 * j + 3] - s;
        }
        for (k = 0; k < 4; k++) { /* P = Ti^-1 T: rows 0,1: T/si + c T_row2 */
            P[k] = T[k] / si + ci[0] * T[8 + k];
            P[4 + k] = T[4 + k] / si + ci[1] * T[8 + k];
            P[8 + k] = T[8 + k];
        }
        if (!(ccal_fabs_(P[11]) > CCAL_R(0))) {
            return CCAL_E_DEGENERATE;
        }
        for (k = 0; k < 12; k++) {
            P[k] /= P[11]; /* L12 = 1 */
        }
    }
    for (k = 0; k < 11; k++) {
        L[k] = P[k];
    }
    if (rms_px != NULL) {
        ccal_real ss = CCAL_R(0);
        for (i = 0; i < n; i++) {
            const ccal_real *p = X + 3 * i;
            ccal_real den = L[8] * p[0] + L[9] * p[1] + L[10] * p[2] + CCAL_R(1);
            ccal_real eu = (L[0] * p[0] + L[1] * p[1] + L[2] * p[2] + L[3]) / den - uv[2 * i];
            ccal_real ev = (L[4] * p[0] + L[5] * p[1] + L[6] * p[2] + L[7]) / den - uv[2 * i + 1];
            ss += eu * eu + ev * ev;
        }
        *rms_px = ccal_sqrt_(ss / (ccal_real)(2 * n));
    }
    return CCAL_OK;
}

ccal_status ccal_dlt_camera(ccal_camera *cam, ccal_real *skew, const ccal_real L[11])
{
    ccal_real M[9], p4[3], K[9], R[9], r3[3], r2[3], r1[3], a, b, e, s, c, d, det, O[3], sg;
    ccal_camera o;
    int k;
    memset(&o, 0, sizeof o); /* CCAL_LENS_NONE, size not known */
    CCAL_CHECK_(cam != NULL && L != NULL && ccal_finite_n_(L, 11));
    for (k = 0; k < 3; k++) {
        M[k] = L[k];
        M[3 + k] = L[4 + k];
        M[6 + k] = L[8 + k];
    }
    p4[0] = L[3];
    p4[1] = L[7];
    p4[2] = CCAL_R(1);
    det = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
          M[2] * (M[3] * M[7] - M[4] * M[6]);
    if (!(ccal_fabs_(det) > CCAL_R(0)) || !isfinite(det)) {
        return CCAL_E_DEGENERATE;
    }
    /* P is known up to scale: take det(M) > 0 so that det R = +1 */
    sg = det > CCAL_R(0) ? CCAL_R(1) : CCAL_R(-1);
    for (k = 0; k < 9; k++) {
        M[k] *= sg;
    }
    for (k = 0; k < 3; k++) {
        p4[k] *= sg;
    }
    /* RQ: row 3 = e r3; row 2 = b r2 + d r3; row 1 = a r1 + s r2 + c r3 */
    e = ccal_v3_norm_(M + 6);
    for (k = 0; k < 3; k++) {
        r3[k] = M[6 + k] / e;
    }
    d = ccal_v3_dot_(M + 3, r3);
    for (k = 0; k < 3; k++) {
        r2[k] = M[3 + k] - d * r3[k];
    }
    b = ccal_v3_norm_(r2);
    for (k = 0; k < 3; k++) {
        r2[k] /= b;
    }
    c = ccal_v3_dot_(M, r3);
    s = ccal_v3_dot_(M, r2);
    for (k = 0; k < 3; k++) {
        r1[k] = M[k] - s * r2[k] - c * r3[k];
    }
    a = ccal_v3_norm_(r1);
    for (k = 0; k < 3; k++) {
        r1[k] /= a;
    }
    if (!(a > CCAL_R(0)) || !(b > CCAL_R(0)) || !(e > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    for (k = 0; k < 3; k++) {
        R[k] = r1[k];
        R[3 + k] = r2[k];
        R[6 + k] = r3[k];
    }
    /* O = -M^-1 p4: solve M O = -p4 via R^T and the triangular K */
    K[0] = a; K[1] = s; K[2] = c; K[3] = CCAL_R(0); K[4] = b; K[5] = d;
    K[6] = CCAL_R(0); K[7] = CCAL_R(0); K[8] = e;
    {
        ccal_real y[3];
        y[2] = -p4[2] / e;
        y[1] = (-p4[1] - d * y[2]) / b;
        y[0] = (-p4[0] - s * y[1] - c * y[2]) / a;
        ccal_m3_apply_t_(O, R, y); /* R O = y */
    }
    o.cu = c / e;
    o.cv = d / e;
    o.f = a / e;
    o.p = b / a;
    CCAL_TRY_(ccal_rodrigues_inv(o.r, R));
    ccal_m3_apply_(o.t, R, O);
    o.t[0] = -o.t[0];
    o.t[1] = -o.t[1];
    o.t[2] = -o.t[2];
    if (skew != NULL) {
        *skew = s / a;
    }
    (void)K;
    *cam = o;
    return CCAL_OK;
}

ccal_status ccal_dlt_kaneko(ccal_kaneko_camera *kc, const ccal_real L[11])
{
    ccal_camera cam;
    ccal_real c;
    CCAL_CHECK_(kc != NULL);
    CCAL_TRY_(ccal_dlt_camera(&cam, NULL, L));
    /* the Kaneko model: unit aspect, principal point at the board centre */
    c = CCAL_R(0.5) * (cam.cu + cam.cv);
    cam.f = cam.f * (CCAL_R(1) + cam.p) * CCAL_R(0.5);
    cam.p = CCAL_R(1);
    cam.cu = c;
    cam.cv = c;
    return ccal_camera_to_kaneko(kc, &cam, c);
}
