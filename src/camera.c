/* SPDX-License-Identifier: MIT */
/* Canonical pinhole camera with Jacobians, and the papers' adapters
 * (see ccal/camera.h). */
#include <string.h>

#include "ccal/camera.h"
#include "ccal_internal.h"
#include "ccal_camera_internal.h"

/* the pinhole's lens: every coefficient 0 (cheaper than ccal_lens_ok_ on
 * the hot path of every solver iteration) */
static int no_lens_(const ccal_lens *l)
{
    int k;
    for (k = 0; k < CCAL_LENS_NK; k++) {
        if (l->k[k] != CCAL_R(0)) {
            return 0;
        }
    }
    return 1;
}

#define CCAL_PREP_LENS_MAGIC_ 0x4c454e53u /* prep->r_valid2 belongs to prep->cam.lens */

static int same_lens_(const ccal_lens *a, const ccal_lens *b)
{
    int k;
    if (a->model != b->model) {
        return 0;
    }
    for (k = 0; k < CCAL_LENS_NK; k++) {
        if (a->k[k] != b->k[k]) {
            return 0;
        }
    }
    return 1;
}

static int cam_ok_(const ccal_camera *c)
{
    return c != NULL && isfinite(c->cu) && isfinite(c->cv) && isfinite(c->f) &&
           isfinite(c->p) && c->f > CCAL_R(0) && c->p > CCAL_R(0) && ccal_finite_n_(c->r, 3) &&
           ccal_finite_n_(c->t, 3) && c->width >= 0 && c->height >= 0 &&
           (c->lens.model == CCAL_LENS_NONE ? no_lens_(&c->lens) : ccal_lens_ok_(&c->lens));
}

ccal_status ccal_camera_prepare(ccal_camera_prep *prep, const ccal_camera *cam)
{
    return ccal_camera_prepare_(prep, cam, 1);
}

ccal_status ccal_camera_prepare_(ccal_camera_prep *prep, const ccal_camera *cam, int with_jl)
{
    CCAL_CHECK_(prep != NULL && cam_ok_(cam));
    CCAL_TRY_(ccal_rodrigues(prep->R, NULL, cam->r));
    if (with_jl) {
        ccal_rotvec_left_jac_(prep->Jl, cam->r);
    }
    if (cam->lens.model == CCAL_LENS_NONE) {
        prep->r_valid2 = CCAL_REAL_MAX_;
    } else if (!(prep->lens_magic == CCAL_PREP_LENS_MAGIC_ && same_lens_(&prep->cam.lens, &cam->lens))) {
        /* the valid-radius search, once per lens (a refinement re-prepares
         * the camera at every step, the lens unchanged unless it is free) */
        ccal_real rv;
        prep->lens_magic = 0;
        CCAL_TRY_(ccal_lens_check(&cam->lens, &rv));
        prep->r_valid2 = rv * rv;
        prep->lens_magic = CCAL_PREP_LENS_MAGIC_;
    }
    prep->cam = *cam;
    return CCAL_OK;
}

ccal_status ccal_camera_jac_lens_(const ccal_camera_prep *prep, const ccal_real xc[3],
                                  ccal_real uv[2], ccal_real J0[10],
                                  ccal_real J1[10], ccal_real K0[CCAL_LENS_NK],
                                  ccal_real K1[CCAL_LENS_NK], int local_rot)
{
    const ccal_camera *c = &prep->cam;
    const ccal_real iz = CCAL_R(1) / xc[2];
    ccal_real xn[2], xd[2], Jx[4] = {0, 0, 0, 0}, Jk[2 * CCAL_LENS_NK] = {0}, A0[10], A1[10];
    const ccal_real fp = c->f * c->p;
    int k;
    xn[0] = xc[0] * iz;
    xn[1] = xc[1] * iz;
    if (!(xn[0] * xn[0] + xn[1] * xn[1] <= prep->r_valid2)) {
        return CCAL_E_RANGE; /* beyond the valid radius: the lens folds back */
    }
    CCAL_TRY_(ccal_lens_distort_(&c->lens, xn, xd, J0 != NULL ? Jx : NULL, K0 != NULL ? Jk : NULL));
    uv[0] = c->cu + c->f * xd[0];
    uv[1] = c->cv + fp * xd[1];
    if (!(ccal_fabs_(uv[0]) <= CCAL_REAL_MAX_ && ccal_fabs_(uv[1]) <= CCAL_REAL_MAX_)) {
        return CCAL_E_BEHIND;
    }
    if (K0 != NULL) {
        for (k = 0; k < CCAL_LENS_NK; k++) {
            K0[k] = c->f * Jk[k];
            K1[k] = fp * Jk[CCAL_LENS_NK + k];
        }
    }
    if (J0 == NULL) {
        return CCAL_OK;
    }
    /* the normalised point's rows (the pinhole ones with f = p = 1), then
     * through the lens: d[u v] = diag(f, f p) J_x d[x y] */
    ccal_camera_pose_rows_(prep, xc[0], xc[1], xc[2], xn[0], xn[1], iz, iz, A0, A1, local_rot);
    J0[0] = CCAL_R(1); J0[1] = CCAL_R(0); J0[2] = xd[0]; J0[3] = CCAL_R(0);
    J1[0] = CCAL_R(0); J1[1] = CCAL_R(1); J1[2] = c->p * xd[1]; J1[3] = c->f * xd[1];
    for (k = 4; k < 10; k++) {
        J0[k] = c->f * (Jx[0] * A0[k] + Jx[1] * A1[k]);
        J1[k] = fp * (Jx[2] * A0[k] + Jx[3] * A1[k]);
    }
    return CCAL_OK;
}

ccal_status ccal_camera_project_prepared(const ccal_camera_prep *prep, const ccal_real X[3],
                                         ccal_real uv[2], ccal_real J_intr[8], ccal_real J_pose[12],
                                         ccal_real J_point[6])
{
    return ccal_camera_project_full(prep, X, uv, J_intr, J_pose, J_point, NULL);
}

/* 1 when the n values are all finite, by one sum: an infinity or NaN
 * makes the sum non-finite; so does a sum of finite values that overflows,
 * which only values near the top of the range can do (those are a range
 * failure anyway) */
static CCAL_INLINE_ALWAYS_ int all_finite_(const ccal_real *x, int n)
{
    ccal_real z = CCAL_R(0);
    int i;
    for (i = 0; i < n; i++) {
        z += x[i];
    }
    return isfinite(z);
}

/* ccal_camera_project_full for the radtan lens, every output at once: the
 * same formulas as the general path (ccal_camera_jac_lens_ with
 * ccal_lens_distort_), without its intermediate copies and per-value
 * checks, and with the pose and point columns through the 2 x 3 derivative
 * G = d[u v]/d x_cam: G R for the point, (w x g_i)^T Jl for the rotation
 * (d x_cam/dr = -[w]x Jl, w = R X) */
static ccal_status project_radtan_(const ccal_camera_prep *prep, const ccal_real X[3], ccal_real uv[2],
                                   ccal_real J_intr[8], ccal_real J_pose[12], ccal_real J_point[6],
                                   ccal_real J_dist[2 * CCAL_LENS_NK])
{
    const ccal_camera *c = &prep->cam;
    const ccal_real *R = prep->R, *k = c->lens.k, *L = prep->Jl;
    const ccal_real X0 = X[0], X1 = X[1], X2 = X[2];
    const ccal_real w0 = R[0] * X0 + R[1] * X1 + R[2] * X2;
    const ccal_real w1 = R[3] * X0 + R[4] * X1 + R[5] * X2;
    const ccal_real w2 = R[6] * X0 + R[7] * X1 + R[8] * X2;
    const ccal_real x = w0 + c->t[0], y = w1 + c->t[1], z = w2 + c->t[2];
    const ccal_real fp = c->f * c->p, p1 = k[2], p2 = k[3];
    ccal_real iz, xn, yn, r2, xy, q, dq, xd, yd, Jx0, Jx1, Jx3, g[3], h[3], o[18 + 2 * CCAL_LENS_NK], *P, *Q, *D;
    int j;
    /* as ccal_camera_jack_: z above its own rounding */
    if (!(z > CCAL_R(8) * CCAL_EPS_ *
                  (ccal_fabs_(R[6] * X0) + ccal_fabs_(R[7] * X1) + ccal_fabs_(R[8] * X2) +
                   ccal_fabs_(c->t[2])))) {
        return CCAL_E_BEHIND;
    }
    iz = CCAL_R(1) / z;
    xn = x * iz;
    yn = y * iz;
    r2 = xn * xn + yn * yn;
    if (!(r2 <= prep->r_valid2)) {
        return CCAL_E_RANGE; /* beyond the valid radius */
    }
    /* the radtan map and its Jacobians (ccal_lens_distort_ with D = 1) */
    xy = xn * yn;
    q = CCAL_R(1) + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    dq = k[0] + r2 * (CCAL_R(2) * k[1] + CCAL_R(3) * r2 * k[4]);
    xd = xn * q + CCAL_R(2) * p1 * xy + p2 * (r2 + CCAL_R(2) * xn * xn);
    yd = yn * q + p1 * (r2 + CCAL_R(2) * yn * yn) + CCAL_R(2) * p2 * xy;
    Jx0 = q + CCAL_R(2) * xn * xn * dq + CCAL_R(2) * p1 * yn + CCAL_R(6) * p2 * xn;
    Jx1 = CCAL_R(2) * xy * dq + CCAL_R(2) * p1 * xn + CCAL_R(2) * p2 * yn;
    Jx3 = q + CCAL_R(2) * yn * yn * dq + CCAL_R(6) * p1 * yn + CCAL_R(2) * p2 * xn;
    uv[0] = c->cu + c->f * xd;
    uv[1] = c->cv + fp * yd;
    o[0] = xd;
    o[1] = yd;
    o[2] = Jx0;
    o[3] = Jx1;
    o[4] = Jx3;
    if (!all_finite_(o, 5)) {
        return CCAL_E_RANGE;
    }
    if (!(ccal_fabs_(uv[0]) <= CCAL_REAL_MAX_ && ccal_fabs_(uv[1]) <= CCAL_REAL_MAX_)) {
        return CCAL_E_BEHIND;
    }
    if (J_intr == NULL && J_pose == NULL && J_point == NULL && J_dist == NULL) {
        return CCAL_OK;
    }
    /* G = diag(f, f p) J_x [1 0 -xn; 0 1 -yn] / z, rows g and h */
    {
        const ccal_real fz = c->f * iz, pz = fp * iz;
        g[0] = fz * Jx0;
        g[1] = fz * Jx1;
        g[2] = -(g[0] * xn + g[1] * yn);
        h[0] = pz * Jx1;
        h[1] = pz * Jx3;
        h[2] = -(h[0] * xn + h[1] * yn);
    }
    /* the outputs asked for, or scratch rows for those that are not */
    P = J_pose != NULL ? J_pose : o;
    Q = J_point != NULL ? J_point : o + 12;
    D = J_dist != NULL ? J_dist : o + 18;
    {
        const ccal_real a0 = w1 * g[2] - w2 * g[1], a1 = w2 * g[0] - w0 * g[2], a2 = w0 * g[1] - w1 * g[0];
        const ccal_real b0 = w1 * h[2] - w2 * h[1], b1 = w2 * h[0] - w0 * h[2], b2 = w0 * h[1] - w1 * h[0];
        for (j = 0; j < 3; j++) {
            P[j] = a0 * L[j] + a1 * L[3 + j] + a2 * L[6 + j];
            P[3 + j] = g[j];
            P[6 + j] = b0 * L[j] + b1 * L[3 + j] + b2 * L[6 + j];
            P[9 + j] = h[j];
            Q[j] = g[0] * R[j] + g[1] * R[3 + j] + g[2] * R[6 + j];
            Q[3 + j] = h[0] * R[j] + h[1] * R[3 + j] + h[2] * R[6 + j];
        }
    }
    {
        const ccal_real r4 = r2 * r2, r6 = r4 * r2, f = c->f;
        D[0] = f * (xn * r2);
        D[1] = f * (xn * r4);
        D[2] = f * (CCAL_R(2) * xy);
        D[3] = f * (r2 + CCAL_R(2) * xn * xn);
        D[4] = f * (xn * r6);
        D[8] = fp * (yn * r2);
        D[9] = fp * (yn * r4);
        D[10] = fp * (r2 + CCAL_R(2) * yn * yn);
        D[11] = fp * (CCAL_R(2) * xy);
        D[12] = fp * (yn * r6);
        for (j = 5; j < CCAL_LENS_NK; j++) {
            D[j] = CCAL_R(0);
            D[CCAL_LENS_NK + j] = CCAL_R(0);
        }
    }
    if (!(all_finite_(P, 12) && all_finite_(Q, 6) && all_finite_(D, 2 * CCAL_LENS_NK))) {
        return CCAL_E_RANGE; /* the Jacobian overflows (a point of enormous coordinates) */
    }
    if (J_intr != NULL) {
        J_intr[0] = CCAL_R(1); J_intr[1] = CCAL_R(0); J_intr[2] = xd; J_intr[3] = CCAL_R(0);
        J_intr[4] = CCAL_R(0); J_intr[5] = CCAL_R(1); J_intr[6] = c->p * yd; J_intr[7] = c->f * yd;
    }
    return CCAL_OK;
}

ccal_status ccal_camera_project_full(const ccal_camera_prep *prep, const ccal_real X[3],
                                     ccal_real uv[2], ccal_real J_intr[8], ccal_real J_pose[12],
                                     ccal_real J_point[6], ccal_real J_dist[2 * CCAL_LENS_NK])
{
    ccal_real J0[10], J1[10], K[2 * CCAL_LENS_NK];
    int k;
    /* X finite: x * 0 is 0 for finite x and NaN for an infinity or NaN (a
     * quarter of isfinite's instructions on this hot path) */
    CCAL_CHECK_(prep != NULL && X != NULL && uv != NULL &&
                X[0] * CCAL_R(0) + X[1] * CCAL_R(0) + X[2] * CCAL_R(0) == CCAL_R(0));
    if (prep->cam.lens.model == CCAL_LENS_RADTAN) {
        return project_radtan_(prep, X, uv, J_intr, J_pose, J_point, J_dist);
    }
    if (J_dist != NULL) {
        memset(K, 0, sizeof K);
        if (prep->cam.lens.model != CCAL_LENS_NONE) {
            CCAL_TRY_(ccal_camera_jack_(prep, X, uv, J0, J1, K, K + CCAL_LENS_NK, 0, 1));
        } else {
            CCAL_TRY_(ccal_camera_jac_(prep, X, uv, J0, J1, 0));
        }
    } else {
        CCAL_TRY_(ccal_camera_jac_(prep, X, uv, J0, J1, 0));
    }
    if ((J_intr != NULL || J_pose != NULL || J_point != NULL || J_dist != NULL) &&
        !(ccal_finite_n_(J0, 10) && ccal_finite_n_(J1, 10))) {
        return CCAL_E_RANGE; /* the Jacobian overflows (a point of enormous coordinates) */
    }
    if (J_dist != NULL) {
        memcpy(J_dist, K, sizeof K);
    }
    if (J_intr != NULL) {
        for (k = 0; k < 4; k++) {
            J_intr[k] = J0[k];
            J_intr[4 + k] = J1[k];
        }
    }
    if (J_pose != NULL) {
        for (k = 0; k < 6; k++) {
            J_pose[k] = J0[4 + k];
            J_pose[6 + k] = J1[4 + k];
        }
    }
    if (J_point != NULL) {
        /* d x_cam / d X = R: the translation columns times R */
        const ccal_real *R = prep->R;
        for (k = 0; k < 3; k++) {
            J_point[k] = J0[7] * R[k] + J0[8] * R[3 + k] + J0[9] * R[6 + k];
            J_point[3 + k] = J1[7] * R[k] + J1[8] * R[3 + k] + J1[9] * R[6 + k];
        }
    }
    return CCAL_OK;
}

ccal_status ccal_camera_normalise(const ccal_camera_prep *prep, const ccal_real uv[2],
                                  ccal_real xn[2], int max_iter, int *iterations)
{
    const ccal_camera *c;
    ccal_real xd[2];
    CCAL_CHECK_(prep != NULL && uv != NULL && xn != NULL && ccal_finite_n_(uv, 2) && max_iter >= 1);
    c = &prep->cam;
    xd[0] = (uv[0] - c->cu) / c->f;
    xd[1] = (uv[1] - c->cv) / (c->f * c->p);
    if (!ccal_finite_n_(xd, 2)) {
        return CCAL_E_RANGE;
    }
    return ccal_lens_undistort(&c->lens, ccal_sqrt_(prep->r_valid2), xd, xn, max_iter, iterations);
}

ccal_status ccal_camera_project(const ccal_camera *cam, const ccal_real X[3], ccal_real uv[2],
                                ccal_real J_intr[8], ccal_real J_pose[12], ccal_real J_point[6])
{
    ccal_camera_prep prep;
    CCAL_TRY_(ccal_camera_prepare(&prep, cam));
    return ccal_camera_project_prepared(&prep, X, uv, J_intr, J_pose, J_point);
}

/* Sets pose (r, t) of cam from R_cam_world and the lens centre T: t = -R T. */
static ccal_status set_pose_(ccal_camera *cam, const ccal_real R[9], const ccal_real T[3])
{
    ccal_real t[3];
    CCAL_TRY_(ccal_rodrigues_inv(cam->r, R));
    ccal_m3_apply_(t, R, T);
    cam->t[0] = -t[0];
    cam->t[1] = -t[1];
    cam->t[2] = -t[2];
    return CCAL_OK;
}

/* R_cam_world and lens centre T = -R^T t of cam. */
static ccal_status get_pose_(ccal_real R[9], ccal_real T[3], const ccal_camera *cam)
{
    CCAL_TRY_(ccal_rodrigues(R, NULL, cam->r));
    ccal_m3_apply_t_(T, R, cam->t);
    T[0] = -T[0];
    T[1] = -T[1];
    T[2] = -T[2];
    return CCAL_OK;
}

ccal_status ccal_camera_from_fukada(ccal_camera *cam, const ccal_fukada_camera *fk)
{
    ccal_camera c;
    memset(&c, 0, sizeof c); /* CCAL_LENS_NONE, size not known */
    CCAL_CHECK_(cam != NULL && fk != NULL);
    CCAL_CHECK_(isfinite(fk->fx) && isfinite(fk->rat) && isfinite(fk->uc) && isfinite(fk->vc));
    CCAL_CHECK_(fk->fx > CCAL_R(0) && fk->rat > CCAL_R(0));
    CCAL_CHECK_(ccal_is_rotation_(fk->pose.R) && ccal_finite_n_(fk->pose.T, 3));
    /* (1): u' = fx X/Z, v' = fy Y/Z, fy = fx / rat. R_kw is R_cam_world. */
    c.cu = fk->uc;
    c.cv = fk->vc;
    c.f = fk->fx;
    c.p = CCAL_R(1) / fk->rat;
    CCAL_TRY_(set_pose_(&c, fk->pose.R, fk->pose.T));
    if (!cam_ok_(&c)) {
        return CCAL_E_RANGE; /* 1 / rat or t overflowed */
    }
    *cam = c;
    return CCAL_OK;
}

ccal_status ccal_camera_to_fukada(ccal_fukada_camera *fk, const ccal_camera *cam)
{
    ccal_fukada_camera o;
    CCAL_CHECK_(fk != NULL && cam_ok_(cam));
    if (cam->lens.model != CCAL_LENS_NONE) {
        return CCAL_E_RANGE; /* the paper's model has no lens */
    }
    /* cppcheck-suppress uninitvar ; get_pose_ writes o.pose.R and o.pose.T, reads neither */
    CCAL_TRY_(get_pose_(o.pose.R, o.pose.T, cam));
    o.fx = cam->f;
    o.rat = CCAL_R(1) / cam->p;
    o.uc = cam->cu;
    o.vc = cam->cv;
    if (!(isfinite(o.rat) && o.rat > CCAL_R(0) && ccal_finite_n_(o.pose.T, 3))) {
        return CCAL_E_RANGE; /* 1 / p or the lens centre overflowed */
    }
    *fk = o;
    return CCAL_OK;
}

ccal_status ccal_camera_from_kaneko(ccal_camera *cam, const ccal_kaneko_camera *kc,
                                    ccal_real board_centre)
{
    ccal_camera c;
    ccal_real M[9], R[9];
    memset(&c, 0, sizeof c); /* CCAL_LENS_NONE, size not known */
    CCAL_CHECK_(cam != NULL && kc != NULL && isfinite(board_centre));
    CCAL_CHECK_(ccal_finite_n_(kc->O, 3) && isfinite(kc->B) && kc->B > CCAL_R(0));
    CCAL_TRY_(ccal_kaneko_rot(M, kc->theta, kc->phi, kc->alpha));
    /* canonical (x, y, z) = (X*, -Z*, Y*): eq (4)-(5) give u = XGB, v = ZGB */
    R[0] = M[0]; R[1] = M[1]; R[2] = M[2];
    R[3] = -M[6]; R[4] = -M[7]; R[5] = -M[8];
    R[6] = M[3]; R[7] = M[4]; R[8] = M[5];
    c.cu = board_centre;
    c.cv = board_centre;
    c.f = kc->B;
    c.p = CCAL_R(1);
    CCAL_TRY_(set_pose_(&c, R, kc->O));
    if (!cam_ok_(&c)) {
        return CCAL_E_RANGE;
    }
    *cam = c;
    return CCAL_OK;
}

ccal_status ccal_camera_to_kaneko(ccal_kaneko_camera *kc, const ccal_camera *cam,
                                  ccal_real board_centre)
{
    ccal_kaneko_camera o;
    ccal_real R[9], M[9], tol;
    CCAL_CHECK_(kc != NULL && cam_ok_(cam) && isfinite(board_centre));
    if (cam->lens.model != CCAL_LENS_NONE) {
        return CCAL_E_RANGE; /* the paper's model has no lens */
    }
#if CCAL_REAL_IS_FLOAT
    tol = CCAL_R(1e-4);
#else
    tol = CCAL_R(1e-6);
#endif
    if (ccal_fabs_(cam->p - CCAL_R(1)) > tol ||
        ccal_fabs_(cam->cu - board_centre) > tol * (CCAL_R(1) + ccal_fabs_(board_centre)) ||
        ccal_fabs_(cam->cv - board_centre) > tol * (CCAL_R(1) + ccal_fabs_(board_centre))) {
        return CCAL_E_RANGE;
    }
    CCAL_TRY_(get_pose_(R, o.O, cam));
    M[0] = R[0]; M[1] = R[1]; M[2] = R[2];
    M[3] = R[6]; M[4] = R[7]; M[5] = R[8];
    M[6] = -R[3]; M[7] = -R[4]; M[8] = -R[5];
    CCAL_TRY_(ccal_kaneko_angles(&o.theta, &o.phi, &o.alpha, M));
    o.B = cam->f;
    if (!ccal_finite_n_(o.O, 3)) {
        return CCAL_E_RANGE; /* the lens centre overflowed */
    }
    *kc = o;
    return CCAL_OK;
}

ccal_status ccal_camera_from_nomura(ccal_camera *cam, const ccal_nomura_camera *nc,
                                    ccal_real half_width)
{
    ccal_camera c;
    ccal_real R[9];
    memset(&c, 0, sizeof c); /* CCAL_LENS_NONE, size not known */
    CCAL_CHECK_(cam != NULL && nc != NULL && isfinite(half_width) && half_width > CCAL_R(0));
    CCAL_CHECK_(isfinite(nc->Cu) && isfinite(nc->Cv) && isfinite(nc->F) && isfinite(nc->P));
    CCAL_CHECK_(nc->F > CCAL_R(0) && nc->P > CCAL_R(0) && ccal_finite_n_(nc->T, 3));
    CCAL_TRY_(ccal_nomura_rot(R, nc->phi, nc->theta, nc->psi));
    /* eq (4)-(5): U = C + F [X/Z, P Y/Z], pixels = half_width * U */
    c.cu = nc->Cu * half_width;
    c.cv = nc->Cv * half_width;
    c.f = nc->F * half_width;
    c.p = nc->P;
    CCAL_TRY_(ccal_rodrigues_inv(c.r, R));
    memcpy(c.t, nc->T, sizeof c.t);
    if (!cam_ok_(&c)) {
        return CCAL_E_RANGE; /* the pixel scaling overflowed */
    }
    *cam = c;
    return CCAL_OK;
}

ccal_status ccal_camera_to_nomura(ccal_nomura_camera *nc, const ccal_camera *cam,
                                  ccal_real half_width)
{
    ccal_nomura_camera o;
    ccal_real R[9];
    CCAL_CHECK_(nc != NULL && cam_ok_(cam) && isfinite(half_width) && half_width > CCAL_R(0));
    if (cam->lens.model != CCAL_LENS_NONE) {
        return CCAL_E_RANGE; /* the paper's model has no lens */
    }
    CCAL_TRY_(ccal_rodrigues(R, NULL, cam->r));
    CCAL_TRY_(ccal_nomura_angles(&o.phi, &o.theta, &o.psi, R));
    o.Cu = cam->cu / half_width;
    o.Cv = cam->cv / half_width;
    o.F = cam->f / half_width;
    o.P = cam->p;
    memcpy(o.T, cam->t, sizeof o.T);
    if (!(isfinite(o.Cu) && isfinite(o.Cv) && isfinite(o.F) && o.F > CCAL_R(0))) {
        return CCAL_E_RANGE; /* the normalisation overflowed or underflowed */
    }
    *nc = o;
    return CCAL_OK;
}
