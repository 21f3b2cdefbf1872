/* SPDX-License-Identifier: MIT */
/* Calibration from several views of a flat target: homographies, Zhang's
 * closed form, joint Levenberg-Marquardt with the views eliminated (Schur
 * complement) and the covariance (Nomura 2005 eq 8); see ccal/calib.h. */
#include <string.h>

#include "ccal/calib.h"
#include "ccal/stats.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"
#include "ccal_refine_internal.h"

#define NI_ CCAL_CALIB_NINTR

ccal_status ccal_homography(ccal_real H[9], const ccal_real *X, const ccal_real *uv, int n)
{
    ccal_real cx[3], cu[3], sx, su, N[64], h[8], M[9];
    int i, k, l, rank;
    CCAL_CHECK_(H != NULL && X != NULL && uv != NULL && n >= 4);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    /* both sides centred and scaled to a mean distance sqrt(2) (Hartley);
     * Z is ignored, so the plane's normaliser takes X with Z replaced */
    if (ccal_normaliser_(cu, &su, uv, n, 2, ccal_sqrt_(CCAL_R(2))) != CCAL_OK) {
        return CCAL_E_DEGENERATE;
    }
    cx[0] = cx[1] = CCAL_R(0);
    for (i = 0; i < n; i++) {
        cx[0] += X[3 * i];
        cx[1] += X[3 * i + 1];
    }
    cx[0] /= (ccal_real)n;
    cx[1] /= (ccal_real)n;
    sx = CCAL_R(0);
    for (i = 0; i < n; i++) {
        const ccal_real a = X[3 * i] - cx[0], b = X[3 * i + 1] - cx[1];
        sx += ccal_sqrt_(a * a + b * b);
    }
    if (!(sx > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    sx = ccal_sqrt_(CCAL_R(2)) * (ccal_real)n / sx;
    /* [p 1 0 0 0 -p q0] h = q0, [0 0 0 p 1 -p q1] h = q1 with h33 = 1:
     * the plane's centroid maps to a finite point */
    memset(N, 0, sizeof N);
    memset(h, 0, sizeof h);
    for (i = 0; i < n; i++) {
        const ccal_real px = sx * (X[3 * i] - cx[0]), py = sx * (X[3 * i + 1] - cx[1]);
        const ccal_real q0 = su * (uv[2 * i] - cu[0]), q1 = su * (uv[2 * i + 1] - cu[1]);
        const ccal_real r0[8] = {px, py, CCAL_R(1), CCAL_R(0), CCAL_R(0), CCAL_R(0), -px * q0, -py * q0};
        const ccal_real r1[8] = {CCAL_R(0), CCAL_R(0), CCAL_R(0), px, py, CCAL_R(1), -px * q1, -py * q1};
        for (k = 0; k < 8; k++) {
            for (l = 0; l <= k; l++) {
                N[8 * k + l] += r0[k] * r0[l] + r1[k] * r1[l];
            }
            h[k] += r0[k] * q0 + r1[k] * q1;
        }
    }
    for (k = 0; k < 8; k++) {
        for (l = k + 1; l < 8; l++) {
            N[8 * k + l] = N[8 * l + k];
        }
    }
    if (ccal_chol_(N, 8, &rank) != CCAL_OK) {
        return CCAL_E_DEGENERATE; /* collinear points: the plane's map is not fixed */
    }
    CCAL_TRY_(ccal_chol_solve_(N, 8, h));
    /* H = Tu^-1 Hn Tx: Tx p = sx (p - cx), Tu^-1 q = q / su + cu */
    for (k = 0; k < 3; k++) {
        const ccal_real a = h[3 * k], b = k < 2 ? h[3 * k + 1] : h[7], c = k < 2 ? h[3 * k + 2] : CCAL_R(1);
        M[3 * k] = a * sx;
        M[3 * k + 1] = b * sx;
        M[3 * k + 2] = c - sx * (a * cx[0] + b * cx[1]);
    }
    M[6] = h[6] * sx;
    M[7] = h[7] * sx;
    for (l = 0; l < 3; l++) {
        const ccal_real m2 = M[6 + l];
        H[l] = M[l] / su + cu[0] * m2;
        H[3 + l] = M[3 + l] / su + cu[1] * m2;
        H[6 + l] = m2;
    }
    if (!ccal_finite_n_(H, 9) || !(ccal_fabs_(H[8]) > CCAL_R(0))) {
        return CCAL_E_DEGENERATE; /* the plane's origin maps to infinity */
    }
    {
        const ccal_real s = CCAL_R(1) / H[8];
        for (k = 0; k < 9; k++) {
            H[k] *= s;
        }
    }
    return ccal_finite_n_(H, 9) ? CCAL_OK : CCAL_E_DEGENERATE;
}

/* Zhang's v_ij of h (3,3; columns h_i) for b = [B11 B22 B13 B23 B33] with
 * B12 = 0 (zero skew): h_i^T B h_j = v_ij . b */
static void zhang_v_(ccal_real v[5], const ccal_real *h, int i, int j)
{
    const ccal_real a0 = h[i], a1 = h[3 + i], a2 = h[6 + i];
    const ccal_real b0 = h[j], b1 = h[3 + j], b2 = h[6 + j];
    v[0] = a0 * b0;
    v[1] = a1 * b1;
    v[2] = a0 * b2 + a2 * b0;
    v[3] = a1 * b2 + a2 * b1;
    v[4] = a2 * b2;
}

/* the homography k in centred and scaled pixels (T H), each column of
 * unit length (the constraints are homogeneous in each column pair) */
static void zhang_h_(ccal_real Hn[9], const ccal_real *H, ccal_real u0, ccal_real v0, ccal_real s)
{
    int j;
    for (j = 0; j < 3; j++) {
        Hn[j] = (H[j] - u0 * H[6 + j]) / s;
        Hn[3 + j] = (H[3 + j] - v0 * H[6 + j]) / s;
        Hn[6 + j] = H[6 + j];
    }
    {
        const ccal_real n0 = ccal_sqrt_(Hn[0] * Hn[0] + Hn[3] * Hn[3] + Hn[6] * Hn[6]);
        const ccal_real n1 = ccal_sqrt_(Hn[1] * Hn[1] + Hn[4] * Hn[4] + Hn[7] * Hn[7]);
        const ccal_real n = CCAL_R(0.5) * (n0 + n1);
        for (j = 0; j < 9; j++) {
            Hn[j] /= n;
        }
    }
}

/* Zhang's two constraints of homography H (in pixels centred at (u0, v0)
 * and scaled by s): v12 . b = 0 (h1^T B h2) and v11 . b = 0 (h1^T B h1 -
 * h2^T B h2) */
static void zhang_rows_(ccal_real v12[5], ccal_real v11[5], const ccal_real *H, ccal_real u0, ccal_real v0,
                        ccal_real s)
{
    ccal_real Hn[9], v22[5];
    int k;
    zhang_h_(Hn, H, u0, v0, s);
    zhang_v_(v12, Hn, 0, 1);
    zhang_v_(v11, Hn, 0, 0);
    zhang_v_(v22, Hn, 1, 1);
    for (k = 0; k < 5; k++) {
        v11[k] -= v22[k];
    }
}

/* the views' orientations differ enough to fix the principal point when
 * the constraint system's second-smallest eigenvalue is above this share
 * of its largest (about (1 degree)^2 on a 640 x 480 image; noise alone
 * leaves about 1e-5 with 0.2 px on a 9 x 6 board, good views 1e-2) */
#define SPREAD_MIN_ CCAL_R(1e-4)

/* Zhang's form (ccal_calib_zhang without its checks); *spread the
 * second-smallest eigenvalue over the largest */
static CCAL_NOINLINE_ ccal_status zhang_(ccal_camera *cam, ccal_real *spread, const ccal_real *H, int nh, int width,
                                         int height)
{
    ccal_real A[25], V[25], w[5], b[5], u0, v0, s, lam, wmax, w2;
    int i, k, l, imin = 0;
    *spread = CCAL_R(0);
    u0 = CCAL_R(0.5) * (ccal_real)(width - 1);
    v0 = CCAL_R(0.5) * (ccal_real)(height - 1);
    s = CCAL_R(0.5) * (ccal_real)(width + height);
    memset(A, 0, sizeof A);
    for (i = 0; i < nh; i++) {
        ccal_real v12[5], v11[5];
        zhang_rows_(v12, v11, H + 9 * i, u0, v0, s);
        for (k = 0; k < 5; k++) {
            for (l = 0; l < 5; l++) {
                A[5 * k + l] += v12[k] * v12[l] + v11[k] * v11[l];
            }
        }
    }
    if (!ccal_finite_n_(A, 25)) {
        return CCAL_E_DEGENERATE;
    }
    ccal_sym_eig_(A, V, w, 5);
    wmax = CCAL_R(0);
    for (k = 0; k < 5; k++) {
        wmax = w[k] > wmax ? w[k] : wmax;
        imin = w[k] < w[imin] ? k : imin;
    }
    /* b spans the null space only when the next eigenvalue stands clear */
    w2 = wmax;
    for (k = 0; k < 5; k++) {
        w2 = (k != imin && w[k] < w2) ? w[k] : w2;
    }
    *spread = wmax > CCAL_R(0) ? w2 / wmax : CCAL_R(0);
    if (!(*spread >= SPREAD_MIN_)) {
        return CCAL_E_DEGENERATE;
    }
    for (k = 0; k < 5; k++) {
        b[k] = V[5 * k + imin];
    }
    if (!(b[0] * b[1] > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    /* B ~ K^-T K^-1: cu = -B13/B11, cv = -B23/B22, l = B33 - cu^2 B11 - cv^2 B22 */
    {
        const ccal_real cx = -b[2] / b[0], cy = -b[3] / b[1];
        lam = b[4] - cx * cx * b[0] - cy * cy * b[1];
        if (!(lam / b[0] > CCAL_R(0)) || !(lam / b[1] > CCAL_R(0))) {
            return CCAL_E_DEGENERATE;
        }
        {
            const ccal_real fx = ccal_sqrt_(lam / b[0]), fy = ccal_sqrt_(lam / b[1]);
            const ccal_real out[4] = {s * cx + u0, s * cy + v0, s * fx, fy / fx};
            if (!ccal_finite_n_(out, 4) || !(out[2] > CCAL_R(0))) {
                return CCAL_E_DEGENERATE;
            }
            cam->cu = out[0];
            cam->cv = out[1];
            cam->f = out[2];
            cam->p = out[3];
        }
    }
    return CCAL_OK;
}

ccal_status ccal_calib_zhang(ccal_camera *cam, const ccal_real *H, int nh, int width, int height)
{
    ccal_real spread;
    CCAL_CHECK_(cam != NULL && H != NULL && nh >= 3 && width > 0 && height > 0);
    CCAL_CHECK_(ccal_finite_n_(H, (size_t)nh * 9u));
    return zhang_(cam, &spread, H, nh, width, height);
}

/* The fallback start: the principal point at the image centre, 1/fx^2 and
 * 1/fy^2 by least squares from the same two constraints per view (the
 * vanishing points of the target's axes: OpenCV's start) */
static ccal_status centre_start_(ccal_camera *cam, const ccal_real *H, int nh, int width, int height)
{
    const ccal_real u0 = CCAL_R(0.5) * (ccal_real)(width - 1), v0 = CCAL_R(0.5) * (ccal_real)(height - 1);
    const ccal_real s = CCAL_R(0.5) * (ccal_real)(width + height);
    ccal_real a00 = CCAL_R(0), a01 = CCAL_R(0), a11 = CCAL_R(0), r0 = CCAL_R(0), r1 = CCAL_R(0), rr[2], x[2], x0, x1;
    int i;
    for (i = 0; i < nh; i++) {
        ccal_real v12[5], v11[5];
        zhang_rows_(v12, v11, H + 9 * i, u0, v0, s);
        /* B13 = B23 = 0, B33 = 1: [v0 v1] (1/fx^2, 1/fy^2) = -v4 */
        a00 += v12[0] * v12[0] + v11[0] * v11[0];
        a01 += v12[0] * v12[1] + v11[0] * v11[1];
        a11 += v12[1] * v12[1] + v11[1] * v11[1];
        r0 -= v12[0] * v12[4] + v11[0] * v11[4];
        r1 -= v12[1] * v12[4] + v11[1] * v11[4];
    }
    rr[0] = r0;
    rr[1] = r1;
    if (!ccal_solve_sym2_(a00, a01, a11, rr, x, CCAL_R(1e3))) {
        return CCAL_E_DEGENERATE;
    }
    x0 = x[0];
    x1 = x[1];
    if (!(x0 > CCAL_R(0)) || !(x1 > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    cam->cu = u0;
    cam->cv = v0;
    cam->f = s / ccal_sqrt_(x0);
    cam->p = ccal_sqrt_(x0 / x1);
    return isfinite(cam->f) && isfinite(cam->p) ? CCAL_OK : CCAL_E_DEGENERATE;
}

/* the intrinsic vector [cu cv f p k0..k7] of a camera and back */
static void intr_get_(ccal_real x[NI_], const ccal_camera *c)
{
    x[0] = c->cu;
    x[1] = c->cv;
    x[2] = c->f;
    x[3] = c->p;
    memcpy(x + 4, c->lens.k, sizeof c->lens.k);
}

static void intr_set_(ccal_camera *c, const ccal_real x[NI_])
{
    c->cu = x[0];
    c->cv = x[1];
    c->f = x[2];
    c->p = x[3];
    memcpy(c->lens.k, x + 4, sizeof c->lens.k);
}

/* The sum of squared residuals of every view at intrinsics cam and poses P;
 * with jac, each view's sum in ws->ssq and J^T J and J^T e in blocks: U, gc
 * (the nfc free intrinsics, positions pos), V, W, gp per view. A trial
 * (jac 0) leaves all of these as they were, so they stay the estimate's. */
static CCAL_NOINLINE_ ccal_status eval_(ccal_calib_ws *ws, ccal_real *total, const ccal_camera *intr,
                                        ccal_real (*P)[6], const ccal_calib_view *views, int nv,
                                        const int *pos, int nfc, int jac)
{
    ccal_camera *c = &ws->eval;
    int v, i, a, b, j;
    *c = *intr;
    *total = CCAL_R(0);
    if (jac) {
        memset(ws->U, 0, sizeof ws->U);
        memset(ws->gc, 0, sizeof ws->gc);
    }
    for (v = 0; v < nv; v++) {
        const ccal_calib_view *vw = &views[v];
        ccal_real ssq = CCAL_R(0);
        memcpy(c->r, P[v], 3 * sizeof(ccal_real));
        memcpy(c->t, P[v] + 3, 3 * sizeof(ccal_real));
        if (ccal_camera_prepare(&ws->prep, c) != CCAL_OK) {
            return CCAL_E_RANGE; /* a trial outside the model (f <= 0, a folding lens) */
        }
        if (jac) {
            memset(ws->u.lm.V[v], 0, sizeof ws->u.lm.V[v]);
            memset(ws->u.lm.W[v], 0, sizeof ws->u.lm.W[v]);
            memset(ws->gp[v], 0, sizeof ws->gp[v]);
        }
        for (i = 0; i < vw->n; i++) {
            ccal_real p[2], e[2], Ji[8], Jp[12], Jd[2 * CCAL_LENS_NK];
            ccal_real(*jc)[NI_] = ws->jc;
            ccal_status s = ccal_camera_project_full(&ws->prep, vw->X + 3 * i, p, jac ? Ji : NULL,
                                                     jac ? Jp : NULL, NULL, jac ? Jd : NULL);
            if (s != CCAL_OK) {
                return s;
            }
            e[0] = p[0] - vw->uv[2 * i];
            e[1] = p[1] - vw->uv[2 * i + 1];
            ssq += e[0] * e[0] + e[1] * e[1];
            if (!jac) {
                continue;
            }
            for (a = 0; a < nfc; a++) {
                const int k = pos[a];
                jc[0][a] = k < 4 ? Ji[k] : Jd[k - 4];
                jc[1][a] = k < 4 ? Ji[4 + k] : Jd[CCAL_LENS_NK + k - 4];
            }
            for (a = 0; a < nfc; a++) {
                for (b = 0; b <= a; b++) {
                    ws->U[nfc * a + b] += jc[0][a] * jc[0][b] + jc[1][a] * jc[1][b];
                }
                for (j = 0; j < 6; j++) {
                    ws->u.lm.W[v][6 * a + j] += jc[0][a] * Jp[j] + jc[1][a] * Jp[6 + j];
                }
                ws->gc[a] += jc[0][a] * e[0] + jc[1][a] * e[1];
            }
            for (j = 0; j < 6; j++) {
                for (b = 0; b <= j; b++) {
                    ws->u.lm.V[v][6 * j + b] += Jp[j] * Jp[b] + Jp[6 + j] * Jp[6 + b];
                }
                ws->gp[v][j] += Jp[j] * e[0] + Jp[6 + j] * e[1];
            }
        }
        if (jac) {
            ws->ssq[v] = ssq;
        }
        *total += ssq;
    }
    if (!isfinite(*total)) {
        return CCAL_E_RANGE;
    }
    if (jac) { /* the upper triangles */
        for (a = 0; a < nfc; a++) {
            for (b = a + 1; b < nfc; b++) {
                ws->U[nfc * a + b] = ws->U[nfc * b + a];
            }
        }
        for (v = 0; v < nv; v++) {
            for (j = 0; j < 6; j++) {
                for (b = j + 1; b < 6; b++) {
                    ws->u.lm.V[v][6 * j + b] = ws->u.lm.V[v][6 * b + j];
                }
            }
        }
    }
    return CCAL_OK;
}

/* Cholesky of the n x n symmetric matrix A (full) into L with Jacobi
 * scaling: L L^T = D A D, D = diag(A)^-1/2 in sc; a pivot below tol of the
 * scaled diagonal (1) fails */
static int scaled_chol_(ccal_real *L, ccal_real *sc, const ccal_real *A, int n, ccal_real tol)
{
    int i, j;
    for (i = 0; i < n; i++) {
        if (!(A[n * i + i] > CCAL_R(0))) {
            return 0;
        }
        sc[i] = CCAL_R(1) / ccal_sqrt_(A[n * i + i]);
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            L[n * i + j] = A[n * i + j] * sc[i] * sc[j];
        }
    }
    if (!ccal_chol_core_(L, n, tol, NULL, NULL, NULL)) {
        return 0;
    }
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            L[n * i + j] = CCAL_R(0);
        }
    }
    return 1;
}

/* x = A^-1 x from scaled_chol_'s L and sc */
static void scaled_solve_(const ccal_real *L, const ccal_real *sc, int n, ccal_real *x)
{
    int i;
    for (i = 0; i < n; i++) {
        x[i] *= sc[i];
    }
    (void)ccal_chol_solve_(L, n, x);
    for (i = 0; i < n; i++) {
        x[i] *= sc[i];
    }
}

/* The damped step (lambda relative to the diagonals): each view's block
 * factored, the reduced system S dc = -gc + sum W V^-1 gp over the
 * intrinsics (Schur complement), then dp_v = V^-1 (-gp_v - W_v^T dc).
 * Returns 0 when a block or S is not positive definite to tol; *pred is
 * the decrease the linear model predicts, lambda d^T diag d - g^T d. */
static CCAL_NOINLINE_ int step_(ccal_calib_ws *ws, ccal_real *pred, int nv, int nfc, ccal_real lambda,
                                ccal_real tol)
{
    ccal_real sv[6], A[36];
    int v, a, b, j, k;
    memcpy(ws->S, ws->U, sizeof(ccal_real) * (size_t)(nfc * nfc));
    for (a = 0; a < nfc; a++) {
        ws->S[nfc * a + a] += lambda * ws->U[nfc * a + a];
        ws->dc[a] = -ws->gc[a];
    }
    for (v = 0; v < nv; v++) {
        memcpy(A, ws->u.lm.V[v], sizeof A);
        for (j = 0; j < 6; j++) {
            A[7 * j] += lambda * ws->u.lm.V[v][7 * j];
        }
        if (!scaled_chol_(ws->u.lm.Vf[v], sv, A, 6, tol)) {
            return 0;
        }
        memcpy(ws->u.lm.Vs[v], sv, sizeof sv); /* the block's scaling, for the back-substitution */
        for (a = 0; a < nfc; a++) { /* Y = W V^-1, row by row */
            memcpy(ws->Y + 6 * a, ws->u.lm.W[v] + 6 * a, 6 * sizeof(ccal_real));
            scaled_solve_(ws->u.lm.Vf[v], sv, 6, ws->Y + 6 * a);
        }
        for (a = 0; a < nfc; a++) {
            for (b = 0; b < nfc; b++) {
                ccal_real d = CCAL_R(0);
                for (j = 0; j < 6; j++) {
                    d += ws->Y[6 * a + j] * ws->u.lm.W[v][6 * b + j];
                }
                ws->S[nfc * a + b] -= d;
            }
            for (j = 0; j < 6; j++) {
                ws->dc[a] += ws->Y[6 * a + j] * ws->gp[v][j];
            }
        }
    }
    for (a = 0; a < nfc; a++) { /* symmetric to rounding: use one triangle */
        for (b = a + 1; b < nfc; b++) {
            ws->S[nfc * b + a] = ws->S[nfc * a + b];
        }
    }
    /* nfc >= 1: a mask always frees an intrinsic (0 means the default) */
    if (!scaled_chol_(ws->S, ws->sc, ws->S, nfc, tol)) {
        return 0;
    }
    scaled_solve_(ws->S, ws->sc, nfc, ws->dc);
    *pred = CCAL_R(0);
    for (a = 0; a < nfc; a++) {
        *pred += lambda * ws->U[nfc * a + a] * ws->dc[a] * ws->dc[a] - ws->gc[a] * ws->dc[a];
    }
    for (v = 0; v < nv; v++) {
        ccal_real r[6];
        for (j = 0; j < 6; j++) {
            r[j] = -ws->gp[v][j];
            for (a = 0; a < nfc; a++) {
                r[j] -= ws->u.lm.W[v][6 * a + j] * ws->dc[a];
            }
        }
        scaled_solve_(ws->u.lm.Vf[v], ws->u.lm.Vs[v], 6, r);
        for (k = 0; k < 6; k++) {
            ws->dp[v][k] = r[k];
            *pred += lambda * ws->u.lm.V[v][7 * k] * r[k] * r[k] - ws->gp[v][k] * r[k];
        }
    }
    return isfinite(*pred);
}

static ccal_status finish_(ccal_calib_result *res, ccal_status s)
{
    res->status = s;
    return s;
}

/* the start's intrinsics (not use_guess): Zhang's form from the views'
 * homographies, else the centre start; the fixed ones as OpenCV fixes them
 * without a guess (principal point at the centre, aspect from cam) */
static CCAL_NOINLINE_ ccal_status start_(ccal_camera *c, int *how, ccal_calib_ws *ws, const ccal_calib_view *views,
                                         int nv, unsigned mask, ccal_real p_in)
{
    const unsigned pp = CCAL_P_CU | CCAL_P_CV;
    const ccal_real w = (ccal_real)(c->width - 1), h = (ccal_real)(c->height - 1);
    ccal_status s = CCAL_E_DEGENERATE;
    int v;
    for (v = 0; v < nv; v++) {
        CCAL_TRY_(ccal_homography(ws->u.st.H + 9 * v, views[v].X, views[v].uv, views[v].n));
    }
    *how = 0;
    if ((mask & pp) == pp) {
        ccal_real spread;
        s = zhang_(c, &spread, ws->u.st.H, nv, c->width, c->height);
        if (!(spread >= SPREAD_MIN_)) {
            return CCAL_E_DEGENERATE; /* one orientation: the principal point is not fixed */
        }
    }
    if (s != CCAL_OK || !(c->cu >= CCAL_R(0) && c->cu <= w && c->cv >= CCAL_R(0) && c->cv <= h)) {
        *how = 1;
        CCAL_TRY_(centre_start_(c, ws->u.st.H, nv, c->width, c->height));
    }
    if (!(mask & CCAL_P_P)) {
        c->p = p_in > CCAL_R(0) ? p_in : CCAL_R(1);
    }
    return CCAL_OK;
}

/* covariance, sigma2 and the views' figures at the estimate (U, V, W,
 * ssq evaluated there) */
static CCAL_NOINLINE_ ccal_status stats_(ccal_calib_result *res, ccal_calib_ws *ws, const ccal_camera *c,
                                         const ccal_calib_view *views, int nv, const int *pos, int nfc,
                                         ccal_real cost, ccal_real alpha)
{
    ccal_real pred;
    int a, b, v;
    if (!step_(ws, &pred, nv, nfc, CCAL_R(0), ccal_rank_tol_(res->nfree))) {
        return CCAL_E_DEGENERATE;
    }
    res->sigma2 = cost / (ccal_real)res->dof;
    res->rms_px = ccal_sqrt_(cost / (ccal_real)res->nobs);
    memset(res->cov, 0, sizeof res->cov);
    memset(res->sigma, 0, sizeof res->sigma);
    CCAL_TRY_(ccal_chol_inverse_(ws->U, ws->S, nfc)); /* U is free now */
    for (a = 0; a < nfc; a++) {
        for (b = 0; b < nfc; b++) {
            res->cov[NI_ * pos[a] + pos[b]] = res->sigma2 * ws->sc[a] * ws->sc[b] * ws->U[nfc * a + b];
        }
    }
    for (a = 0; a < NI_; a++) {
        res->sigma[a] = ccal_sqrt_(res->cov[NI_ * a + a]);
    }
    {
        const ccal_real vfy = c->p * c->p * res->cov[NI_ * 2 + 2] + c->f * c->f * res->cov[NI_ * 3 + 3] +
                              CCAL_R(2) * c->f * c->p * res->cov[NI_ * 2 + 3];
        res->sigma_fy = ccal_sqrt_(vfy > CCAL_R(0) ? vfy : CCAL_R(0));
    }
    for (v = 0; v < nv; v++) {
        /* F test: the view's residual variance over its 2 n - 6 against
         * the others' over the rest of the fit's dof */
        const int d1 = 2 * views[v].n - 6, d2 = res->dof - d1;
        const ccal_real s2 = (cost - ws->ssq[v]) / (ccal_real)(d2 > 0 ? d2 : 1);
        res->view_rms[v] = ccal_sqrt_(ws->ssq[v] / (ccal_real)views[v].n);
        if (d2 < 1 || !(s2 > CCAL_R(0)) ||
            ccal_f_sf(&res->view_p[v], ws->ssq[v] / (ccal_real)d1 / s2, d1, d2 < CCAL_CHI2_MAX_DOF ? d2 : CCAL_CHI2_MAX_DOF) != CCAL_OK) {
            res->view_p[v] = CCAL_R(1); /* the others fit exactly, or no dof left: nothing to test */
        }
        res->view_flag[v] = res->view_p[v] < alpha;
    }
    return CCAL_OK;
}

/* each view's pose through the start c (the better IPPE pose) */
static CCAL_NOINLINE_ ccal_status start_poses_(ccal_calib_ws *ws, const ccal_camera *c, const ccal_calib_view *views,
                                               int nv)
{
    int v;
    for (v = 0; v < nv; v++) {
        ccal_real rms[2];
        int ns;
        const ccal_status s = ccal_pose_planar(ws->sol, rms, &ns, &ws->u.st.pnp, c, views[v].X, views[v].uv, views[v].n);
        if (s != CCAL_OK) {
            /* a pixel the start's lens cannot undistort is out of its range */
            return s == CCAL_E_NOT_CONVERGED ? CCAL_E_RANGE : s;
        }
        memcpy(ws->pose[v], ws->sol[0].r, 3 * sizeof(ccal_real));
        memcpy(ws->pose[v] + 3, ws->sol[0].t, 3 * sizeof(ccal_real));
    }
    return CCAL_OK;
}

/* 1 when the undamped Gauss-Newton decrease g^T N^-1 g is no more than
 * residuals of rounding size produce, nfree ulp^2 (ulp^2 = floor_cost /
 * 2 nobs), plus the cost's own rounding 2 sqrt(floor_cost cost) (ccal_refine's
 * test): no step's decrease can be told from rounding there, whatever ftol
 * asks. Overwrites the step. */
static int gn_at_rounding_(ccal_calib_ws *ws, const ccal_calib_result *res, int nv, int nfc, ccal_real floor_cost,
                           ccal_real cost)
{
    ccal_real dec;
    if (!step_(ws, &dec, nv, nfc, CCAL_R(0), CCAL_R(16) * CCAL_EPS_)) {
        return 0;
    }
    /* undamped, the predicted decrease -g^T dx is g^T N^-1 g */
    return dec <= (ccal_real)res->nfree * floor_cost / (ccal_real)(2 * res->nobs) +
                      CCAL_R(2) * ccal_sqrt_(floor_cost * cost);
}

ccal_status ccal_calibrate(ccal_camera *cam, ccal_real *poses, ccal_calib_result *res, ccal_calib_ws *ws,
                           const ccal_calib_view *views, int nviews, const ccal_calib_cfg *cfg)
{
    ccal_camera *c, *ctr;
    ccal_real *x, *xt, cost, ct, pred, lambda = CCAL_R(1e-3), ftol, alpha, uvmax = CCAL_R(0), floor_cost;
    int pos[NI_], nfc = 0, v, i, k, it, max_iter, nk, how = 2;
    unsigned mask;
    ccal_status s;
    CCAL_CHECK_(cam != NULL && poses != NULL && res != NULL && ws != NULL && views != NULL);
    c = &ws->cam[0];
    ctr = &ws->cam[1];
    x = ws->x;
    xt = ws->xt;
    memset(res, 0, sizeof *res);
    res->status = CCAL_E_INVALID;
    CCAL_CHECK_(nviews >= 3 && nviews <= CCAL_MAX_VIEWS);
    CCAL_CHECK_(cfg == NULL || (cfg->max_iter >= 0 && isfinite(cfg->ftol) && cfg->ftol >= CCAL_R(0) &&
                                isfinite(cfg->alpha) && cfg->alpha >= CCAL_R(0) && cfg->alpha < CCAL_R(1) &&
                                (cfg->use_guess == 0 || cfg->use_guess == 1)));
    CCAL_CHECK_(cam->width > 0 && cam->height > 0);
    nk = ccal_lens_ncoef(cam->lens.model);
    CCAL_CHECK_(nk >= 0);
    mask = (cfg != NULL && cfg->free_mask != 0u) ? cfg->free_mask
                                                 : (CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P |
                                                    (((1u << nk) - 1u) << CCAL_CAM_NPARAM));
    CCAL_CHECK_((mask & ~CCAL_CALIB_MASK_ALL) == 0u && (mask >> (CCAL_CAM_NPARAM + nk)) == 0u);
    res->nobs = 0;
    for (v = 0; v < nviews; v++) {
        const ccal_calib_view *vw = &views[v];
        CCAL_CHECK_(vw->X != NULL && vw->uv != NULL && vw->n >= 4);
        CCAL_CHECK_(ccal_finite_n_(vw->X, (size_t)vw->n * 3u) && ccal_finite_n_(vw->uv, (size_t)vw->n * 2u));
        for (i = 0; i < vw->n; i++) {
            CCAL_CHECK_(vw->X[3 * i + 2] == CCAL_R(0));
            uvmax = ccal_fabs_(vw->uv[2 * i]) > uvmax ? ccal_fabs_(vw->uv[2 * i]) : uvmax;
            uvmax = ccal_fabs_(vw->uv[2 * i + 1]) > uvmax ? ccal_fabs_(vw->uv[2 * i + 1]) : uvmax;
        }
        res->nobs += vw->n;
    }
    for (k = 0; k < 4; k++) {
        if (mask & (1u << k)) {
            pos[nfc++] = k;
        }
    }
    for (k = 0; k < CCAL_LENS_NK; k++) {
        if (mask & CCAL_P_K(k)) {
            pos[nfc++] = 4 + k;
        }
    }
    res->nfree = nfc + 6 * nviews;
    res->dof = 2 * res->nobs - res->nfree;
    ftol = (cfg != NULL && cfg->ftol > CCAL_R(0)) ? cfg->ftol : CCAL_LM_FTOL_;
    alpha = (cfg != NULL && cfg->alpha > CCAL_R(0)) ? cfg->alpha : CCAL_R(1e-3);
    max_iter = (cfg != NULL && cfg->max_iter > 0) ? cfg->max_iter : 100;
    *c = *cam;
    memset(c->r, 0, sizeof c->r);
    memset(c->t, 0, sizeof c->t);
    if (cfg == NULL || !cfg->use_guess) {
        memset(c->lens.k, 0, sizeof c->lens.k);
        CCAL_TRY_(finish_(res, start_(c, &how, ws, views, nviews, mask, cam->p)));
    }
    res->start = how;
    CCAL_TRY_(finish_(res, ccal_camera_prepare(&ws->prep, c) == CCAL_OK ? CCAL_OK : CCAL_E_INVALID));
    if (res->dof < 1) {
        return finish_(res, CCAL_E_DEGENERATE);
    }
    CCAL_TRY_(finish_(res, start_poses_(ws, c, views, nviews)));
    intr_get_(x, c);
    /* no rank test here: the rational model's k4..k6 columns are those of
     * k1..k3 negated at a zero lens, singular until the damped steps move
     * off it; the test is made at the estimate (stats_) */
    CCAL_TRY_(finish_(res, eval_(ws, &cost, c, ws->pose, views, nviews, pos, nfc, 1)));
    floor_cost = ccal_floor_cost_(uvmax, res->nobs);
    s = CCAL_E_NOT_CONVERGED;
    for (it = 0; it < max_iter; it++) {
        *ctr = *c;
        if (cost <= floor_cost) {
            s = CCAL_OK;
            break;
        }
        res->iterations = it + 1;
        if (!step_(ws, &pred, nviews, nfc, lambda, CCAL_R(16) * CCAL_EPS_)) {
            lambda *= CCAL_R(10);
            continue;
        }
        memcpy(xt, x, NI_ * sizeof(ccal_real));
        for (k = 0; k < nfc; k++) {
            xt[pos[k]] += ws->dc[k];
        }
        intr_set_(ctr, xt);
        for (v = 0; v < nviews; v++) {
            for (k = 0; k < 6; k++) {
                ws->trial[v][k] = ws->pose[v][k] + ws->dp[v][k];
            }
        }
        if (eval_(ws, &ct, ctr, ws->trial, views, nviews, pos, nfc, 0) == CCAL_OK && ct < cost) {
            const ccal_real gain = cost - ct;
            memcpy(x, xt, NI_ * sizeof(ccal_real));
            memcpy(ws->pose, ws->trial, sizeof ws->pose);
            *c = *ctr;
            cost = ct;
            CCAL_TRY_(finish_(res, eval_(ws, &cost, c, ws->pose, views, nviews, pos, nfc, 1)));
            lambda = lambda / CCAL_R(10) > CCAL_R(1e-15) ? lambda / CCAL_R(10) : CCAL_R(1e-15);
            if (gain <= ftol * (cost + gain)) {
                s = CCAL_OK;
                break;
            }
        } else {
            if (pred <= ftol * cost && lambda <= CCAL_R(1e-3)) {
                /* the model promises no gain the cost could show, and not
                 * because the step was damped to nothing (a damped one goes
                 * on: the rounding test below, or more damping) */
                s = CCAL_OK;
                break;
            }
            if (gn_at_rounding_(ws, res, nviews, nfc, floor_cost, cost)) {
                s = CCAL_OK; /* the step failed at the rounding floor */
                break;
            }
            lambda *= CCAL_R(10);
            if (lambda > CCAL_R(1e12)) {
                s = CCAL_E_DIVERGED;
                break;
            }
        }
    }
    /* the figures at the estimate: its blocks and per-view sums are those of
     * its last evaluation with jac (trials leave them) */
    CCAL_TRY_(finish_(res, stats_(res, ws, c, views, nviews, pos, nfc, cost, alpha)));
    for (v = 0; v < nviews; v++) {
        memcpy(poses + 6 * v, ws->pose[v], 6 * sizeof(ccal_real));
    }
    memcpy(c->r, ws->pose[0], 3 * sizeof(ccal_real));
    memcpy(c->t, ws->pose[0] + 3, 3 * sizeof(ccal_real));
    *cam = *c;
    return finish_(res, s);
}

/* A = -J_x^-1 J_c at pixel uv (2 x CCAL_CALIB_NINTR): how the ray's
 * normalised point moves with the intrinsics (a function of its own: the
 * camera and its preparation stay out of the caller's frame); X the
 * ray's point (x, y, 1) */
static CCAL_NOINLINE_ ccal_status ray_jac_(ccal_real A[2][NI_], ccal_real X[3], const ccal_camera *cam,
                                           const ccal_real uv[2])
{
    ccal_camera_prep prep;
    ccal_camera c = *cam;
    ccal_real xn[2], p[2], Ji[8], Jx[6], Jd[2 * CCAL_LENS_NK], det;
    int a;
    memset(c.r, 0, sizeof c.r);
    memset(c.t, 0, sizeof c.t);
    prep.lens_magic = 0; /* a fresh preparation */
    CCAL_TRY_(ccal_camera_prepare(&prep, &c));
    CCAL_TRY_(ccal_camera_normalise(&prep, uv, xn, 50, NULL));
    /* the camera at the identity: u(x) for the ray's point (x, y, 1) */
    X[0] = xn[0];
    X[1] = xn[1];
    X[2] = CCAL_R(1);
    CCAL_TRY_(ccal_camera_project_full(&prep, X, p, Ji, NULL, Jx, Jd));
    /* dx = -J_x^-1 J_c dc, J_x the point's first two columns */
    det = Jx[0] * Jx[4] - Jx[1] * Jx[3];
    if (!(ccal_fabs_(det) > CCAL_R(0))) {
        return CCAL_E_RANGE;
    }
    for (a = 0; a < NI_; a++) {
        const ccal_real j0 = a < 4 ? Ji[a] : Jd[a - 4], j1 = a < 4 ? Ji[4 + a] : Jd[CCAL_LENS_NK + a - 4];
        A[0][a] = -(Jx[4] * j0 - Jx[1] * j1) / det;
        A[1][a] = -(-Jx[3] * j0 + Jx[0] * j1) / det;
    }
    return CCAL_OK;
}

ccal_status ccal_calib_ray_sigma(ccal_real *sigma_rad, const ccal_camera *cam, const ccal_real *C,
                                 const ccal_real uv[2])
{
    ccal_real A[2][NI_], X[3], M[3], rho2, tr, dMd;
    int a, b;
    CCAL_CHECK_(sigma_rad != NULL && cam != NULL && C != NULL && uv != NULL);
    CCAL_CHECK_(ccal_finite_n_(C, (size_t)NI_ * NI_) && ccal_finite_n_(uv, 2));
    for (a = 0; a < NI_; a++) {
        CCAL_CHECK_(C[NI_ * a + a] >= CCAL_R(0));
    }
    CCAL_TRY_(ray_jac_(A, X, cam, uv));
    /* M = A C A^T (2 x 2: M[0], M[1] off-diagonal, M[2]) */
    M[0] = M[1] = M[2] = CCAL_R(0);
    for (a = 0; a < NI_; a++) {
        for (b = 0; b < NI_; b++) {
            const ccal_real cab = C[NI_ * a + b];
            M[0] += A[0][a] * cab * A[0][b];
            M[1] += A[0][a] * cab * A[1][b];
            M[2] += A[1][a] * cab * A[1][b];
        }
    }
    /* the unit ray d = X / |X| moves by (I - d d^T) dX / |X|: its covariance's
     * trace is (tr M - d^T M d) / |X|^2 */
    rho2 = X[0] * X[0] + X[1] * X[1] + CCAL_R(1);
    tr = M[0] + M[2];
    dMd = (X[0] * X[0] * M[0] + CCAL_R(2) * X[0] * X[1] * M[1] + X[1] * X[1] * M[2]) / rho2;
    *sigma_rad = ccal_sqrt_((tr - dMd > CCAL_R(0) ? tr - dMd : CCAL_R(0)) / rho2);
    return isfinite(*sigma_rad) ? CCAL_OK : CCAL_E_RANGE;
}
