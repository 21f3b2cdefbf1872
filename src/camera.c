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

/* ---- the radtan lens's own path: points side by side ----
 *
 * The same formulas as the general path (ccal_camera_jac_lens_ with
 * ccal_lens_distort_), every output at once, for nl = 1 or 2 points in
 * lanes: each statement is written for every lane alike and without
 * branches, so an optimising compiler can pack a pair into vector
 * registers (gcc -O3 does, with SSE2's two doubles). The pose and point
 * columns go through the 2 x 3 derivative G = d[u v]/d x_cam: G R for the
 * point, (w x g_i)^T Jl for the rotation (d x_cam/dr = -[w]x Jl, w = R X).
 * The checks become per-lane values, turned into statuses afterwards in
 * the general path's order; o receives every lane's outputs, whatever
 * its status (radtan_store_ copies one lane out). */
/* two lanes where the target has vector registers for ccal_real (x86-64's
 * SSE2, AArch64's NEON; ARMv7's NEON for float only), else one (the
 * Cortex-M4F: lanes would only cost stack) */
#if defined(__SSE2__) || defined(__aarch64__) || (defined(__ARM_NEON) && CCAL_REAL_IS_FLOAT)
#define NL_ 2
#else
#define NL_ 1
#endif
/* the outputs of one lane: uv (0, 1), pose rows (2..13), point rows
 * (14..19), lens columns for u (20..24) and v (25..29), and J_intr's
 * xd, p yd, f yd (30..32) */
#define RT_NOUT_ 33
enum { RT_UV_ = 0, RT_POSE_ = 2, RT_POINT_ = 14, RT_DU_ = 20, RT_DV_ = 25, RT_INTR_ = 30 };

/* one to NL_ points' intermediate values, lane by lane */
typedef struct rt_lanes_ {
    ccal_real w0[NL_], w1[NL_], w2[NL_], iz[NL_], zr[NL_], xin[NL_], xn[NL_], yn[NL_], r2[NL_], xy[NL_];
    ccal_real xd[NL_], yd[NL_], J0[NL_], J1[NL_], J3[NL_], e1[NL_], ej[NL_];
} rt_lanes_;

/* the lanes' values (o's uv) and what the Jacobians and checks need */
static CCAL_INLINE_ALWAYS_ void rt_value_(const ccal_camera_prep *prep, int nl, const ccal_real *const Xl[NL_],
                                          rt_lanes_ *v, ccal_real o[RT_NOUT_][NL_])
{
    const ccal_camera *c = &prep->cam;
    const ccal_real *R = prep->R, *k = c->lens.k, *t = c->t;
    const ccal_real f = c->f, fp = c->f * c->p, p1 = k[2], p2 = k[3];
    int q;
    /* the value */
    for (q = 0; q < nl; q++) {
        const ccal_real *X = Xl[q];
        const ccal_real z = R[6] * X[0] + R[7] * X[1] + R[8] * X[2] + t[2];
        ccal_real qq, dq;
        v->iz[q] = CCAL_R(1) / z;
        v->w0[q] = R[0] * X[0] + R[1] * X[1] + R[2] * X[2];
        v->w1[q] = R[3] * X[0] + R[4] * X[1] + R[5] * X[2];
        v->w2[q] = z - t[2];
        /* z above its own rounding (as ccal_camera_jack_): z - that bound */
        v->zr[q] = z - CCAL_R(8) * CCAL_EPS_ *
                        (ccal_fabs_(R[6] * X[0]) + ccal_fabs_(R[7] * X[1]) + ccal_fabs_(R[8] * X[2]) +
                         ccal_fabs_(t[2]));
        v->xin[q] = X[0] * CCAL_R(0) + X[1] * CCAL_R(0) + X[2] * CCAL_R(0); /* 0 when X is finite */
        v->xn[q] = (v->w0[q] + t[0]) * v->iz[q];
        v->yn[q] = (v->w1[q] + t[1]) * v->iz[q];
        v->r2[q] = v->xn[q] * v->xn[q] + v->yn[q] * v->yn[q];
        v->xy[q] = v->xn[q] * v->yn[q];
        qq = CCAL_R(1) + v->r2[q] * (k[0] + v->r2[q] * (k[1] + v->r2[q] * k[4]));
        dq = k[0] + v->r2[q] * (CCAL_R(2) * k[1] + CCAL_R(3) * v->r2[q] * k[4]);
        v->xd[q] = v->xn[q] * qq + CCAL_R(2) * p1 * v->xy[q] + p2 * (v->r2[q] + CCAL_R(2) * v->xn[q] * v->xn[q]);
        v->yd[q] = v->yn[q] * qq + p1 * (v->r2[q] + CCAL_R(2) * v->yn[q] * v->yn[q]) + CCAL_R(2) * p2 * v->xy[q];
        v->J0[q] = qq + CCAL_R(2) * v->xn[q] * v->xn[q] * dq + CCAL_R(2) * p1 * v->yn[q] + CCAL_R(6) * p2 * v->xn[q];
        v->J1[q] = CCAL_R(2) * v->xy[q] * dq + CCAL_R(2) * p1 * v->xn[q] + CCAL_R(2) * p2 * v->yn[q];
        v->J3[q] = qq + CCAL_R(2) * v->yn[q] * v->yn[q] * dq + CCAL_R(6) * p1 * v->yn[q] + CCAL_R(2) * p2 * v->xn[q];
        o[RT_UV_][q] = c->cu + f * v->xd[q];
        o[RT_UV_ + 1][q] = c->cv + fp * v->yd[q];
        /* 0 when the lens map and its Jacobian are finite */
        v->e1[q] = v->xd[q] * CCAL_R(0) + v->yd[q] * CCAL_R(0) + v->J0[q] * CCAL_R(0) + v->J1[q] * CCAL_R(0) +
                v->J3[q] * CCAL_R(0);
        v->ej[q] = CCAL_R(0);
    }
}

/* the lanes' Jacobians into o, and their finiteness sums */
static CCAL_INLINE_ALWAYS_ void rt_jac_(const ccal_camera_prep *prep, int nl, rt_lanes_ *v,
                                        ccal_real o[RT_NOUT_][NL_])
{
    const ccal_camera *c = &prep->cam;
    const ccal_real *R = prep->R, *L = prep->Jl;
    const ccal_real f = c->f, fp = c->f * c->p;
    int q, j;
    /* the Jacobians */
    for (q = 0; q < nl; q++) {
        const ccal_real fz = f * v->iz[q], pz = fp * v->iz[q];
        const ccal_real g0 = fz * v->J0[q], g1 = fz * v->J1[q], g2 = -(g0 * v->xn[q] + g1 * v->yn[q]);
        const ccal_real h0 = pz * v->J1[q], h1 = pz * v->J3[q], h2 = -(h0 * v->xn[q] + h1 * v->yn[q]);
        const ccal_real a0 = v->w1[q] * g2 - v->w2[q] * g1, a1 = v->w2[q] * g0 - v->w0[q] * g2, a2 = v->w0[q] * g1 - v->w1[q] * g0;
        const ccal_real b0 = v->w1[q] * h2 - v->w2[q] * h1, b1 = v->w2[q] * h0 - v->w0[q] * h2, b2 = v->w0[q] * h1 - v->w1[q] * h0;
        const ccal_real r4 = v->r2[q] * v->r2[q], r6 = r4 * v->r2[q];
        ccal_real sum = g0 + g1 + g2 + h0 + h1 + h2;
        for (j = 0; j < 3; j++) {
            o[RT_POSE_ + j][q] = a0 * L[j] + a1 * L[3 + j] + a2 * L[6 + j];
            o[RT_POSE_ + 6 + j][q] = b0 * L[j] + b1 * L[3 + j] + b2 * L[6 + j];
            o[RT_POINT_ + j][q] = g0 * R[j] + g1 * R[3 + j] + g2 * R[6 + j];
            o[RT_POINT_ + 3 + j][q] = h0 * R[j] + h1 * R[3 + j] + h2 * R[6 + j];
            sum += o[RT_POSE_ + j][q] + o[RT_POSE_ + 6 + j][q] + o[RT_POINT_ + j][q] + o[RT_POINT_ + 3 + j][q];
        }
        o[RT_POSE_ + 3][q] = g0;
        o[RT_POSE_ + 4][q] = g1;
        o[RT_POSE_ + 5][q] = g2;
        o[RT_POSE_ + 9][q] = h0;
        o[RT_POSE_ + 10][q] = h1;
        o[RT_POSE_ + 11][q] = h2;
        o[RT_DU_][q] = f * (v->xn[q] * v->r2[q]);
        o[RT_DU_ + 1][q] = f * (v->xn[q] * r4);
        o[RT_DU_ + 2][q] = f * (CCAL_R(2) * v->xy[q]);
        o[RT_DU_ + 3][q] = f * (v->r2[q] + CCAL_R(2) * v->xn[q] * v->xn[q]);
        o[RT_DU_ + 4][q] = f * (v->xn[q] * r6);
        o[RT_DV_][q] = fp * (v->yn[q] * v->r2[q]);
        o[RT_DV_ + 1][q] = fp * (v->yn[q] * r4);
        o[RT_DV_ + 2][q] = fp * (v->r2[q] + CCAL_R(2) * v->yn[q] * v->yn[q]);
        o[RT_DV_ + 3][q] = fp * (CCAL_R(2) * v->xy[q]);
        o[RT_DV_ + 4][q] = fp * (v->yn[q] * r6);
        o[RT_INTR_][q] = v->xd[q];
        o[RT_INTR_ + 1][q] = c->p * v->yd[q];
        o[RT_INTR_ + 2][q] = f * v->yd[q];
        /* finite when the Jacobian is (a sum: finite values whose sum
         * overflows lie at the top of the range, a range failure anyway) */
        v->ej[q] = sum + o[RT_DU_][q] + o[RT_DU_ + 1][q] + o[RT_DU_ + 2][q] + o[RT_DU_ + 3][q] + o[RT_DU_ + 4][q] +
                o[RT_DV_][q] + o[RT_DV_ + 1][q] + o[RT_DV_ + 2][q] + o[RT_DV_ + 3][q] + o[RT_DV_ + 4][q] +
                o[RT_INTR_ + 1][q] + o[RT_INTR_ + 2][q];
    }
}

static CCAL_INLINE_ALWAYS_ void rt_status_(const ccal_camera_prep *prep, int nl, const rt_lanes_ *v,
                                           ccal_real o[RT_NOUT_][NL_], ccal_status st[NL_])
{
    int q;
    /* statuses, in the order of the general path */
    for (q = 0; q < nl; q++) {
        st[q] = !(v->xin[q] == CCAL_R(0))       ? CCAL_E_INVALID
                : !(v->zr[q] > CCAL_R(0))       ? CCAL_E_BEHIND
                : !(v->r2[q] <= prep->r_valid2) ? CCAL_E_RANGE /* beyond the valid radius */
                : !(v->e1[q] == CCAL_R(0))      ? CCAL_E_RANGE
                : !(o[RT_UV_][q] * CCAL_R(0) + o[RT_UV_ + 1][q] * CCAL_R(0) == CCAL_R(0)) ? CCAL_E_BEHIND
                : !(v->ej[q] * CCAL_R(0) == CCAL_R(0)) ? CCAL_E_RANGE /* the Jacobian overflows */
                                             : CCAL_OK;
    }
}

/* lane q of o into the outputs asked for */
static CCAL_INLINE_ALWAYS_ void radtan_store_(ccal_real o[RT_NOUT_][NL_], int q, ccal_real uv[2],
                                              ccal_real J_intr[8], ccal_real J_pose[12], ccal_real J_point[6],
                                              ccal_real J_dist[2 * CCAL_LENS_NK])
{
    int j;
    uv[0] = o[RT_UV_][q];
    uv[1] = o[RT_UV_ + 1][q];
    if (J_intr != NULL) {
        J_intr[0] = CCAL_R(1); J_intr[1] = CCAL_R(0); J_intr[2] = o[RT_INTR_][q]; J_intr[3] = CCAL_R(0);
        J_intr[4] = CCAL_R(0); J_intr[5] = CCAL_R(1); J_intr[6] = o[RT_INTR_ + 1][q];
        J_intr[7] = o[RT_INTR_ + 2][q];
    }
    if (J_pose != NULL) {
        for (j = 0; j < 12; j++) {
            J_pose[j] = o[RT_POSE_ + j][q];
        }
    }
    if (J_point != NULL) {
        for (j = 0; j < 6; j++) {
            J_point[j] = o[RT_POINT_ + j][q];
        }
    }
    if (J_dist != NULL) {
        for (j = 0; j < 5; j++) {
            J_dist[j] = o[RT_DU_ + j][q];
            J_dist[CCAL_LENS_NK + j] = o[RT_DV_ + j][q];
        }
        for (j = 5; j < CCAL_LENS_NK; j++) {
            J_dist[j] = CCAL_R(0);
            J_dist[CCAL_LENS_NK + j] = CCAL_R(0);
        }
    }
}

/* ccal_camera_project_full for the radtan lens: one lane; nothing is
 * written unless the point projects (a function of its own: its lane
 * arrays stay out of the caller's frame) */
static CCAL_NOINLINE_ ccal_status radtan_one_(const ccal_camera_prep *prep, const ccal_real X[3],
                                              ccal_real uv[2], ccal_real J_intr[8], ccal_real J_pose[12],
                                              ccal_real J_point[6], ccal_real J_dist[2 * CCAL_LENS_NK])
{
    const ccal_real *Xl[NL_];
    ccal_real o[RT_NOUT_][NL_];
    ccal_status st[NL_];
    rt_lanes_ v;
    int q;
    for (q = 0; q < NL_; q++) {
        Xl[q] = X;
    }
    /* each variant its own copy of the arithmetic (no dead one) */
    if (J_intr != NULL || J_pose != NULL || J_point != NULL || J_dist != NULL) {
        rt_value_(prep, 1, Xl, &v, o);
        rt_jac_(prep, 1, &v, o);
        rt_status_(prep, 1, &v, o, st);
        if (st[0] == CCAL_OK) {
            radtan_store_(o, 0, uv, J_intr, J_pose, J_point, J_dist);
        }
    } else {
        rt_value_(prep, 1, Xl, &v, o);
        rt_status_(prep, 1, &v, o, st);
        if (st[0] == CCAL_OK) {
            uv[0] = o[RT_UV_][0];
            uv[1] = o[RT_UV_ + 1][0];
        }
    }
    return st[0];
}

/* the NL_ points from i of ccal_camera_project_n, m <= NL_ of them real
 * (a lone last point twice) */
static CCAL_INLINE_ALWAYS_ void rt_points_(const ccal_real *Xl[NL_], const ccal_real *X, int i, int m)
{
    int q;
    for (q = 0; q < NL_; q++) {
        Xl[q] = X + 3 * (i + (q < m ? q : m - 1));
    }
}

/* ccal_camera_project_n for the radtan lens: NL_ points at a time;
 * statuses into status (may be NULL), the first failure returned */
static CCAL_NOINLINE_ ccal_status radtan_batch_(const ccal_camera_prep *prep, const ccal_real *X, int n,
                                                ccal_real *uv, ccal_real *J_intr, ccal_real *J_pose,
                                                ccal_real *J_point, ccal_real *J_dist, ccal_status *status)
{
    const int jac = J_intr != NULL || J_pose != NULL || J_point != NULL || J_dist != NULL;
    ccal_status first = CCAL_OK;
    int i, q;
    for (i = 0; i < n; i += NL_) {
        const int m = n - i < NL_ ? n - i : NL_;
        const ccal_real *Xl[NL_];
        ccal_real o[RT_NOUT_][NL_];
        ccal_status st[NL_];
        rt_lanes_ v;
        rt_points_(Xl, X, i, m);
        /* each variant its own copy of the arithmetic (no dead one) */
        if (jac) {
            rt_value_(prep, NL_, Xl, &v, o);
            rt_jac_(prep, NL_, &v, o);
            rt_status_(prep, NL_, &v, o, st);
        } else {
            rt_value_(prep, NL_, Xl, &v, o);
            rt_status_(prep, NL_, &v, o, st);
        }
        for (q = 0; q < m; q++) {
            const size_t a = (size_t)i + (size_t)q;
            if (st[q] == CCAL_OK && jac) {
                radtan_store_(o, q, uv + 2 * a, J_intr ? J_intr + 8 * a : NULL, J_pose ? J_pose + 12 * a : NULL,
                              J_point ? J_point + 6 * a : NULL, J_dist ? J_dist + 2 * CCAL_LENS_NK * a : NULL);
            } else if (st[q] == CCAL_OK) {
                uv[2 * a] = o[RT_UV_][q];
                uv[2 * a + 1] = o[RT_UV_ + 1][q];
            }
            if (status != NULL) {
                status[a] = st[q];
            }
            if (first == CCAL_OK) {
                first = st[q];
            }
        }
    }
    return first;
}

ccal_status ccal_camera_project_full(const ccal_camera_prep *prep, const ccal_real X[3],
                                     ccal_real uv[2], ccal_real J_intr[8], ccal_real J_pose[12],
                                     ccal_real J_point[6], ccal_real J_dist[2 * CCAL_LENS_NK])
{
    ccal_real J0[10], J1[10], K[2 * CCAL_LENS_NK];
    int k;
    CCAL_CHECK_(prep != NULL && X != NULL && uv != NULL && ccal_finite_n_(X, 3));
    if (prep->cam.lens.model == CCAL_LENS_RADTAN) {
        return radtan_one_(prep, X, uv, J_intr, J_pose, J_point, J_dist);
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

ccal_status ccal_camera_project_n(const ccal_camera_prep *prep, const ccal_real *X, int n, ccal_real *uv,
                                  ccal_real *J_intr, ccal_real *J_pose, ccal_real *J_point,
                                  ccal_real *J_dist, ccal_status *status)
{
    ccal_status first = CCAL_OK;
    int i;
    CCAL_CHECK_(prep != NULL && X != NULL && uv != NULL && n >= 0);
    if (prep->cam.lens.model == CCAL_LENS_RADTAN) {
        return radtan_batch_(prep, X, n, uv, J_intr, J_pose, J_point, J_dist, status);
    }
    for (i = 0; i < n; i++) {
        const size_t a = (size_t)i;
        const ccal_status s = ccal_camera_project_full(prep, X + 3 * a, uv + 2 * a, J_intr ? J_intr + 8 * a : NULL,
                                                       J_pose ? J_pose + 12 * a : NULL,
                                                       J_point ? J_point + 6 * a : NULL,
                                                       J_dist ? J_dist + 2 * CCAL_LENS_NK * a : NULL);
        if (status != NULL) {
            status[i] = s;
        }
        if (first == CCAL_OK) {
            first = s;
        }
    }
    return first;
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
    prep.lens_magic = 0; /* a fresh preparation: nothing on the stack is taken for a lens's */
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
