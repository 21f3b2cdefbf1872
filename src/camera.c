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
 * ccal_lens_distort_), every output at once, for NL_ = 1 or 2 points in
 * the lanes of one vector value (rt_v_): each operation acts on every
 * lane alike and without branches. The pose and point columns go through
 * the 2 x 3 derivative G = d[u v]/d x_cam: G R for the point, (w x g_i)^T Jl
 * for the rotation (d x_cam/dr = -[w]x Jl, w = R X). The checks become
 * per-lane values, turned into statuses afterwards in the general path's
 * order. ccal_camera_project_full writes nothing unless the point
 * projects; a batch writes each lane straight into the caller's arrays,
 * whatever its status. */
/* two lanes where GNU C's vector types meet vector registers for
 * ccal_real (x86-64's SSE2, AArch64's NEON; ARMv7's NEON for float
 * only), else one (the Cortex-M4F: lanes would only cost stack) */
#if defined(__GNUC__) && (defined(__SSE2__) || defined(__aarch64__) || (defined(__ARM_NEON) && CCAL_REAL_IS_FLOAT))
#define NL_ 2
#else
#define NL_ 1
#endif
/* a value of every lane: a vector of NL_ reals (GNU C's vector_size, which
 * gcc and clang map onto the vector registers), or one real */
#if NL_ == 2
typedef ccal_real rt_v_ __attribute__((vector_size(2 * sizeof(ccal_real))));
#define RT_LANE_(x, q) ((x)[q])
#define RT_LANES_(a, b) ((rt_v_){(a), (b)})
#else
typedef ccal_real rt_v_;
#define RT_LANE_(x, q) ((void)(q), (x))
#define RT_LANES_(a, b) (a)
#endif

/* the lanes' intermediate values */
typedef struct rt_lanes_ {
    rt_v_ w0, w1, w2, iz, xn, yn, r2, xy, xd, yd, J0, J1, J3, u, v, e1, ej;
    ccal_real zr[NL_], xin[NL_];
} rt_lanes_;

/* the camera's numbers as values of the kernel's own (stores into the
 * caller's arrays cannot alias them) */
typedef struct rt_cam_ {
    ccal_real R[9], L[9], t[3], k[5], f, fp, p, cu, cv;
} rt_cam_;

static CCAL_INLINE_ALWAYS_ void rt_cam_load_(rt_cam_ *m, const ccal_camera_prep *prep)
{
    const ccal_camera *c = &prep->cam;
    int j;
    for (j = 0; j < 9; j++) {
        m->R[j] = prep->R[j];
        m->L[j] = prep->Jl[j];
    }
    for (j = 0; j < 3; j++) {
        m->t[j] = c->t[j];
    }
    for (j = 0; j < 5; j++) {
        m->k[j] = c->lens.k[j];
    }
    m->f = c->f;
    m->fp = c->f * c->p;
    m->p = c->p;
    m->cu = c->cu;
    m->cv = c->cv;
}

/* the values of points Xa (lane 0) and Xb (lane 1, when there is one) and
 * what the Jacobians and checks need */
static CCAL_INLINE_ALWAYS_ void rt_value_(const rt_cam_ *m, const ccal_real *Xa, const ccal_real *Xb, rt_lanes_ *v)
{
    const ccal_real *R = m->R, *k = m->k, *t = m->t;
    const ccal_real p1 = k[2], p2 = k[3];
    const ccal_real *Xl[2];
    const rt_v_ x0 = RT_LANES_(Xa[0], Xb[0]), x1 = RT_LANES_(Xa[1], Xb[1]), x2 = RT_LANES_(Xa[2], Xb[2]);
    const rt_v_ z = R[6] * x0 + R[7] * x1 + R[8] * x2 + t[2];
    rt_v_ qq, dq;
    int q;
    Xl[0] = Xa;
    Xl[1] = Xb;
    v->iz = CCAL_R(1) / z;
    v->w0 = R[0] * x0 + R[1] * x1 + R[2] * x2;
    v->w1 = R[3] * x0 + R[4] * x1 + R[5] * x2;
    v->w2 = z - t[2];
    for (q = 0; q < NL_; q++) {
        const ccal_real *X = Xl[q];
        /* z above its own rounding (as ccal_camera_jack_): z - that bound */
        v->zr[q] = RT_LANE_(z, q) - CCAL_R(8) * CCAL_EPS_ *
                                        (ccal_fabs_(R[6] * X[0]) + ccal_fabs_(R[7] * X[1]) +
                                         ccal_fabs_(R[8] * X[2]) + ccal_fabs_(t[2]));
        v->xin[q] = X[0] * CCAL_R(0) + X[1] * CCAL_R(0) + X[2] * CCAL_R(0); /* 0 when X is finite */
    }
    v->xn = (v->w0 + t[0]) * v->iz;
    v->yn = (v->w1 + t[1]) * v->iz;
    v->r2 = v->xn * v->xn + v->yn * v->yn;
    v->xy = v->xn * v->yn;
    qq = CCAL_R(1) + v->r2 * (k[0] + v->r2 * (k[1] + v->r2 * k[4]));
    dq = k[0] + v->r2 * (CCAL_R(2) * k[1] + CCAL_R(3) * v->r2 * k[4]);
    v->xd = v->xn * qq + CCAL_R(2) * p1 * v->xy + p2 * (v->r2 + CCAL_R(2) * v->xn * v->xn);
    v->yd = v->yn * qq + p1 * (v->r2 + CCAL_R(2) * v->yn * v->yn) + CCAL_R(2) * p2 * v->xy;
    v->J0 = qq + CCAL_R(2) * v->xn * v->xn * dq + CCAL_R(2) * p1 * v->yn + CCAL_R(6) * p2 * v->xn;
    v->J1 = CCAL_R(2) * v->xy * dq + CCAL_R(2) * p1 * v->xn + CCAL_R(2) * p2 * v->yn;
    v->J3 = qq + CCAL_R(2) * v->yn * v->yn * dq + CCAL_R(6) * p1 * v->yn + CCAL_R(2) * p2 * v->xn;
    v->u = m->cu + m->f * v->xd;
    v->v = m->cv + m->fp * v->yd;
    /* 0 when the lens map and its Jacobian are finite */
    v->e1 = v->xd * CCAL_R(0) + v->yd * CCAL_R(0) + v->J0 * CCAL_R(0) + v->J1 * CCAL_R(0) + v->J3 * CCAL_R(0);
    v->ej = v->e1; /* (set by rt_jac_ where the Jacobians are formed) */
}

/* the lanes' Jacobians */
typedef struct rt_jac_v_ {
    rt_v_ pa[3], pb[3], qa[3], qb[3], g[3], h[3], du[5], dv[5], i6, i7;
} rt_jac_v_;

/* the lanes' Jacobians into J, their finiteness sum into v */
static CCAL_INLINE_ALWAYS_ void rt_jac_(const rt_cam_ *m, rt_lanes_ *v, rt_jac_v_ *J)
{
    const ccal_real *R = m->R, *L = m->L;
    const ccal_real f = m->f, fp = m->fp;
    const rt_v_ fz = f * v->iz, pz = fp * v->iz;
    const rt_v_ g0 = fz * v->J0, g1 = fz * v->J1, g2 = -(g0 * v->xn + g1 * v->yn);
    const rt_v_ h0 = pz * v->J1, h1 = pz * v->J3, h2 = -(h0 * v->xn + h1 * v->yn);
    const rt_v_ a0 = v->w1 * g2 - v->w2 * g1, a1 = v->w2 * g0 - v->w0 * g2, a2 = v->w0 * g1 - v->w1 * g0;
    const rt_v_ b0 = v->w1 * h2 - v->w2 * h1, b1 = v->w2 * h0 - v->w0 * h2, b2 = v->w0 * h1 - v->w1 * h0;
    const rt_v_ r4 = v->r2 * v->r2, r6 = r4 * v->r2;
    rt_v_ sum = g0 + g1 + g2 + h0 + h1 + h2;
    int j;
    J->g[0] = g0;
    J->g[1] = g1;
    J->g[2] = g2;
    J->h[0] = h0;
    J->h[1] = h1;
    J->h[2] = h2;
    for (j = 0; j < 3; j++) {
        J->pa[j] = a0 * L[j] + a1 * L[3 + j] + a2 * L[6 + j];
        J->pb[j] = b0 * L[j] + b1 * L[3 + j] + b2 * L[6 + j];
        J->qa[j] = g0 * R[j] + g1 * R[3 + j] + g2 * R[6 + j];
        J->qb[j] = h0 * R[j] + h1 * R[3 + j] + h2 * R[6 + j];
        sum += J->pa[j] + J->pb[j] + J->qa[j] + J->qb[j];
    }
    J->du[0] = f * (v->xn * v->r2);
    J->du[1] = f * (v->xn * r4);
    J->du[2] = f * (CCAL_R(2) * v->xy);
    J->du[3] = f * (v->r2 + CCAL_R(2) * v->xn * v->xn);
    J->du[4] = f * (v->xn * r6);
    J->dv[0] = fp * (v->yn * v->r2);
    J->dv[1] = fp * (v->yn * r4);
    J->dv[2] = fp * (v->r2 + CCAL_R(2) * v->yn * v->yn);
    J->dv[3] = fp * (CCAL_R(2) * v->xy);
    J->dv[4] = fp * (v->yn * r6);
    J->i6 = m->p * v->yd;
    J->i7 = f * v->yd;
    /* finite when the Jacobian is (a sum: finite values whose sum
     * overflows lie at the top of the range, a range failure anyway) */
    v->ej = sum + J->du[0] + J->du[1] + J->du[2] + J->du[3] + J->du[4] + J->dv[0] + J->dv[1] + J->dv[2] +
            J->dv[3] + J->dv[4] + J->i6 + J->i7;
}

/* lane q's value and Jacobians into uv and the four arrays */
static CCAL_INLINE_ALWAYS_ void rt_store_(const rt_lanes_ *v, const rt_jac_v_ *J, int q, ccal_real uv[2],
                                          ccal_real J_intr[8], ccal_real J_pose[12], ccal_real J_point[6],
                                          ccal_real J_dist[2 * CCAL_LENS_NK])
{
    int j;
    uv[0] = RT_LANE_(v->u, q);
    uv[1] = RT_LANE_(v->v, q);
    J_intr[0] = CCAL_R(1); J_intr[1] = CCAL_R(0); J_intr[2] = RT_LANE_(v->xd, q); J_intr[3] = CCAL_R(0);
    J_intr[4] = CCAL_R(0); J_intr[5] = CCAL_R(1); J_intr[6] = RT_LANE_(J->i6, q);
    J_intr[7] = RT_LANE_(J->i7, q);
    for (j = 0; j < 3; j++) {
        J_pose[j] = RT_LANE_(J->pa[j], q);
        J_pose[3 + j] = RT_LANE_(J->g[j], q);
        J_pose[6 + j] = RT_LANE_(J->pb[j], q);
        J_pose[9 + j] = RT_LANE_(J->h[j], q);
        J_point[j] = RT_LANE_(J->qa[j], q);
        J_point[3 + j] = RT_LANE_(J->qb[j], q);
    }
    for (j = 0; j < 5; j++) {
        J_dist[j] = RT_LANE_(J->du[j], q);
        J_dist[CCAL_LENS_NK + j] = RT_LANE_(J->dv[j], q);
    }
    for (j = 5; j < CCAL_LENS_NK; j++) {
        J_dist[j] = CCAL_R(0);
        J_dist[CCAL_LENS_NK + j] = CCAL_R(0);
    }
}

static CCAL_INLINE_ALWAYS_ void rt_status_(const ccal_camera_prep *prep, const rt_lanes_ *v, ccal_status st[NL_])
{
    int q;
    /* statuses, in the order of the general path */
    for (q = 0; q < NL_; q++) {
        st[q] = !(v->xin[q] == CCAL_R(0))       ? CCAL_E_INVALID
                : !(v->zr[q] > CCAL_R(0))       ? CCAL_E_BEHIND
                : !(RT_LANE_(v->r2, q) <= prep->r_valid2) ? CCAL_E_RANGE /* beyond the valid radius */
                : !(RT_LANE_(v->e1, q) == CCAL_R(0))      ? CCAL_E_RANGE
                : !(RT_LANE_(v->u, q) * CCAL_R(0) + RT_LANE_(v->v, q) * CCAL_R(0) == CCAL_R(0)) ? CCAL_E_BEHIND
                : !(RT_LANE_(v->ej, q) * CCAL_R(0) == CCAL_R(0)) ? CCAL_E_RANGE /* the Jacobian overflows */
                                             : CCAL_OK;
    }
}

/* ccal_camera_project_full for the radtan lens: one lane; nothing is
 * written unless the point projects; with jac every output array is given
 * (the caller's scratch for those not asked for), without it only uv (a
 * function of its own: its lane values stay out of the caller's frame) */
static CCAL_NOINLINE_ ccal_status radtan_one_(const ccal_camera_prep *prep, const ccal_real X[3],
                                              ccal_real uv[2], ccal_real J_intr[8], ccal_real J_pose[12],
                                              ccal_real J_point[6], ccal_real J_dist[2 * CCAL_LENS_NK], int jac)
{
    ccal_status st[NL_];
    rt_lanes_ v;
    rt_jac_v_ J;
    rt_cam_ m;
    rt_cam_load_(&m, prep);
    rt_value_(&m, X, X, &v);
    /* each variant its own copy of the arithmetic (no dead one) */
    if (jac) {
        rt_jac_(&m, &v, &J);
        rt_status_(prep, &v, st);
        if (st[0] == CCAL_OK) {
            rt_store_(&v, &J, 0, uv, J_intr, J_pose, J_point, J_dist);
        }
    } else {
        rt_status_(prep, &v, st);
        if (st[0] == CCAL_OK) {
            uv[0] = RT_LANE_(v.u, 0);
            uv[1] = RT_LANE_(v.v, 0);
        }
    }
    return st[0];
}

/* ccal_camera_project_n for the radtan lens: NL_ points at a time (a
 * lone last point through radtan_one_), each lane's outputs stored
 * whatever its status, a Jacobian not asked for into sink (every
 * Jacobian asked for, the usual case, is a copy of its own without the
 * choice); statuses into status (may be NULL), the first failure
 * returned */
static CCAL_NOINLINE_ ccal_status radtan_batch_(const ccal_camera_prep *prep, const ccal_real *X, int n,
                                                ccal_real *uv, ccal_real *J_intr, ccal_real *J_pose,
                                                ccal_real *J_point, ccal_real *J_dist, ccal_status *status)
{
    const int all = J_intr != NULL && J_pose != NULL && J_point != NULL && J_dist != NULL;
    const int jac = J_intr != NULL || J_pose != NULL || J_point != NULL || J_dist != NULL;
    ccal_real sink[2 * CCAL_LENS_NK];
    ccal_status first = CCAL_OK;
    rt_cam_ m;
    int i, q;
    rt_cam_load_(&m, prep);
    for (i = 0; i + NL_ <= n; i += NL_) {
        const size_t i0 = (size_t)i;
        ccal_status st[NL_];
        rt_lanes_ v;
        rt_jac_v_ J;
        rt_value_(&m, X + 3 * i0, X + 3 * (i0 + NL_ - 1), &v);
        /* each variant its own copy of the arithmetic (no dead one) */
        if (all) {
            rt_jac_(&m, &v, &J);
            rt_status_(prep, &v, st);
            for (q = 0; q < NL_; q++) {
                const size_t a = i0 + (size_t)q;
                rt_store_(&v, &J, q, uv + 2 * a, J_intr + 8 * a, J_pose + 12 * a, J_point + 6 * a,
                          J_dist + 2 * CCAL_LENS_NK * a);
            }
        } else if (jac) {
            rt_jac_(&m, &v, &J);
            rt_status_(prep, &v, st);
            for (q = 0; q < NL_; q++) {
                const size_t a = i0 + (size_t)q;
                /* cppcheck-suppress legacyUninitvar ; sink is only written (the Jacobians not asked for) */
                rt_store_(&v, &J, q, uv + 2 * a, J_intr ? J_intr + 8 * a : sink, J_pose ? J_pose + 12 * a : sink,
                          J_point ? J_point + 6 * a : sink, J_dist ? J_dist + 2 * CCAL_LENS_NK * a : sink);
            }
        } else {
            rt_status_(prep, &v, st);
            for (q = 0; q < NL_; q++) {
                const size_t a = i0 + (size_t)q;
                uv[2 * a] = RT_LANE_(v.u, q);
                uv[2 * a + 1] = RT_LANE_(v.v, q);
            }
        }
        for (q = 0; q < NL_; q++) {
            if (status != NULL) {
                status[i0 + (size_t)q] = st[q];
            }
            if (first == CCAL_OK) {
                first = st[q];
            }
        }
    }
    for (; i < n; i++) {
        const size_t a = (size_t)i;
        const ccal_status s = radtan_one_(prep, X + 3 * a, uv + 2 * a, J_intr ? J_intr + 8 * a : sink,
                                          J_pose ? J_pose + 12 * a : sink, J_point ? J_point + 6 * a : sink,
                                          J_dist ? J_dist + 2 * CCAL_LENS_NK * a : sink, jac);
        if (status != NULL) {
            status[a] = s;
        }
        if (first == CCAL_OK) {
            first = s;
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
        /* K, 2 CCAL_LENS_NK long, the scratch for the Jacobians not asked for */
        return radtan_one_(prep, X, uv, J_intr ? J_intr : K, J_pose ? J_pose : K, J_point ? J_point : K,
                           J_dist ? J_dist : K,
                           J_intr != NULL || J_pose != NULL || J_point != NULL || J_dist != NULL);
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
        return ccal_camera_point_rows_(J_point, J0, J1, prep->R);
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
