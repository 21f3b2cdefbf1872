/* SPDX-License-Identifier: MIT */
/* Two-point translation and focal length, frame chain, pair screening
 * (Fukada 1991 §5, §7); see ccal/twopoint.h. */
#include <string.h>

#include "ccal/twopoint.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"

/* Conditioning of a pair: eq (37)'s denominator rho1 rhoc2 - rho2 rhoc1 with
 * rho the image radius and rhoc = |(a_1, a_2)|. */
static void denom37_(ccal_real *d, ccal_real *drel, const ccal_real a[6], const ccal_real uv[4])
{
    ccal_real r1 = ccal_sqrt_(uv[0] * uv[0] + uv[1] * uv[1]);
    ccal_real r2 = ccal_sqrt_(uv[2] * uv[2] + uv[3] * uv[3]);
    ccal_real c1 = ccal_sqrt_(a[0] * a[0] + a[1] * a[1]);
    ccal_real c2 = ccal_sqrt_(a[3] * a[3] + a[4] * a[4]);
    ccal_real s = ccal_fabs_(r1 * c2) + ccal_fabs_(r2 * c1);
    *d = r1 * c2 - r2 * c1;
    *drel = (s > CCAL_R(0)) ? *d / s : CCAL_R(0);
}

/* FULL for two points (a: (2,3), uv: (2,2)): the 4 x 4 system in
 * (f, f t1, f t2, t3) with rows f a_k1 - q1 + u_k t3 = u_k a_k3 and
 * f a_k2 - q2 + v_k t3 = v_k a_k3. The q columns are -1 in both points'
 * rows, so the difference of the points' rows leaves the 2 x 2 system
 *   f (a11 - a21) + (u1 - u2) t3 = u1 a13 - u2 a23   (and with v, a_k2)
 * whose determinant D is the 4 x 4's up to sign; q1, q2 follow from point
 * 1. rcond is ccal_lstsq_'s, min/max |R_kk| of the QR of the matrix with
 * unit columns: by Gram-Schmidt R_00 = 1, R_11 and R_22 the residual norms
 * of the q columns, and |R_33| = |det| / (R_11 R_22), the scaled matrix's
 * |det| = |D| / (2 |c_0| |c_3|); below CCAL_RANK_TOL_ it is degenerate. */
static ccal_status full_(ccal_real *f, ccal_real t[3], ccal_real *rcond, const ccal_real a[6],
                         const ccal_real uv[4])
{
    const ccal_real u1 = uv[0], v1 = uv[1], u2 = uv[2], v2 = uv[3];
    const ccal_real h = CCAL_R(0.70710678118654752440); /* 1 / sqrt 2: the q columns' scale */
    const ccal_real n0 = ccal_sqrt_(a[0] * a[0] + a[1] * a[1] + a[3] * a[3] + a[4] * a[4]);
    const ccal_real n3 = ccal_sqrt_(u1 * u1 + v1 * v1 + u2 * u2 + v2 * v2);
    ccal_real q[4], w1[4], w2[4], r, r11, r22, r33, lo, hi, d1, d2, e1, e2, D, fv, t3;
    int i;
    if (!(n0 > CCAL_R(0)) || !(n3 > CCAL_R(0))) {
        return CCAL_E_DEGENERATE; /* a zero column */
    }
    q[0] = a[0] / n0;
    q[1] = a[1] / n0;
    q[2] = a[3] / n0;
    q[3] = a[4] / n0;
    /* w1 = c1 - (q . c1) q with c1 = -(1, 0, 1, 0) h */
    r = -(q[0] + q[2]) * h;
    for (i = 0; i < 4; i++) {
        w1[i] = ((i % 2 == 0) ? -h : CCAL_R(0)) - r * q[i];
    }
    r11 = ccal_sqrt_(w1[0] * w1[0] + w1[1] * w1[1] + w1[2] * w1[2] + w1[3] * w1[3]);
    if (!(r11 > CCAL_RANK_TOL_)) {
        return CCAL_E_DEGENERATE;
    }
    /* w2 = c2 - (q . c2) q - (q1 . w2) q1 with c2 = -(0, 1, 0, 1) h, q1 = w1 / r11 */
    r = -(q[1] + q[3]) * h;
    for (i = 0; i < 4; i++) {
        w2[i] = ((i % 2 == 1) ? -h : CCAL_R(0)) - r * q[i];
    }
    r = (w1[0] * w2[0] + w1[1] * w2[1] + w1[2] * w2[2] + w1[3] * w2[3]) / (r11 * r11);
    for (i = 0; i < 4; i++) {
        w2[i] -= r * w1[i];
    }
    r22 = ccal_sqrt_(w2[0] * w2[0] + w2[1] * w2[1] + w2[2] * w2[2] + w2[3] * w2[3]);
    d1 = a[0] - a[3];
    d2 = a[1] - a[4];
    e1 = u1 - u2;
    e2 = v1 - v2;
    D = d1 * e2 - e1 * d2;
    r33 = ccal_fabs_(D) / (CCAL_R(2) * n0 * n3) / (r11 * r22);
    lo = r11 < r22 ? r11 : r22;
    lo = r33 < lo ? r33 : lo;
    hi = r11 > r22 ? r11 : r22;
    hi = r33 > hi ? r33 : hi;
    hi = hi > CCAL_R(1) ? hi : CCAL_R(1);
    if (!(lo > CCAL_RANK_TOL_ * hi)) {
        return CCAL_E_DEGENERATE;
    }
    {
        /* the solve, then one step of refinement on its residual (the
         * difference of two points' rows cancels; the step restores the
         * accuracy of a backward-stable solve) */
        ccal_real b1 = u1 * a[2] - u2 * a[5], b2 = v1 * a[2] - v2 * a[5], q1, q2, ru1, rv1, ru2, rv2;
        fv = (b1 * e2 - e1 * b2) / D;
        t3 = (d1 * b2 - b1 * d2) / D;
        q1 = fv * a[0] - u1 * (a[2] - t3);
        q2 = fv * a[1] - v1 * (a[2] - t3);
        ru1 = u1 * (a[2] - t3) - (fv * a[0] - q1);
        rv1 = v1 * (a[2] - t3) - (fv * a[1] - q2);
        ru2 = u2 * (a[5] - t3) - (fv * a[3] - q1);
        rv2 = v2 * (a[5] - t3) - (fv * a[4] - q2);
        b1 = ru1 - ru2;
        b2 = rv1 - rv2;
        {
            const ccal_real df = (b1 * e2 - e1 * b2) / D, dt = (d1 * b2 - b1 * d2) / D;
            fv += df;
            t3 += dt;
            q1 += df * a[0] + u1 * dt - ru1;
            q2 += df * a[1] + v1 * dt - rv1;
        }
        if (fv == CCAL_R(0)) {
            return CCAL_E_DEGENERATE;
        }
        t[0] = q1 / fv;
        t[1] = q2 / fv;
        t[2] = t3;
    }
    *f = fv;
    *rcond = lo / hi;
    if (!(isfinite(fv) && ccal_finite_n_(t, 3) && isfinite(*rcond))) {
        return CCAL_E_RANGE; /* the data's products overflow */
    }
    return CCAL_OK;
}

/* Solves u_k = f (a_k1 - t1)/(a_k3 - t3), v_k = f (a_k2 - t2)/(a_k3 - t3)
 * for two points (a: (2,3), uv: (2,2)).
 * FULL: linear in (f, f t1, f t2, t3) (full_).
 * RADIAL (eq 24): t1 = t2 = 0, f rhoc + rho t3 = rho a3. */
static ccal_status solve_(ccal_real *f, ccal_real t[3], ccal_real *rcond, const ccal_real a[6],
                          const ccal_real uv[4], ccal_twopoint_method method)
{
    if (method == CCAL_TWOPOINT_FULL) {
        return full_(f, t, rcond, a, uv);
    }
    if (method == CCAL_TWOPOINT_RADIAL) {
        ccal_real r1 = ccal_sqrt_(uv[0] * uv[0] + uv[1] * uv[1]);
        ccal_real r2 = ccal_sqrt_(uv[2] * uv[2] + uv[3] * uv[3]);
        ccal_real c1 = ccal_sqrt_(a[0] * a[0] + a[1] * a[1]);
        ccal_real c2 = ccal_sqrt_(a[3] * a[3] + a[4] * a[4]);
        ccal_real det = r1 * c2 - r2 * c1;
        ccal_real scale = ccal_fabs_(c1 * r2) + ccal_fabs_(r1 * c2);
        ccal_real fv;
        if (!(scale > CCAL_R(0)) || !(ccal_fabs_(det) > CCAL_EPS_ * CCAL_R(16) * scale)) {
            return CCAL_E_DEGENERATE;
        }
        /* (37): f = rho1 rho2 (a23 - a13) / (rho1 rhoc2 - rho2 rhoc1) */
        fv = r1 * r2 * (a[5] - a[2]) / det;
        *rcond = ccal_fabs_(det) / scale;
        if (fv == CCAL_R(0)) {
            return CCAL_E_DEGENERATE;
        }
        *f = fv;
        t[0] = CCAL_R(0);
        t[1] = CCAL_R(0);
        /* t3 from the first point: rho1 (a13 - t3) = f rhoc1 */
        t[2] = a[2] - fv * c1 / r1;
        return CCAL_OK;
    }
    return CCAL_E_INVALID;
}

/* ccal_twopoint_frame4 on checked arguments */
static ccal_status frame4_(ccal_fukada_frame4_t *out, const ccal_real R4w[9], const ccal_real X[6],
                           const ccal_real uv[4], ccal_twopoint_method method)
{
    ccal_fukada_frame4_t r;
    ccal_real a[6];
    /* a_k = X.r_k (eq 23), r_k = row k of R4w */
    ccal_m3_apply_(a, R4w, X);
    ccal_m3_apply_(a + 3, R4w, X + 3);
    CCAL_TRY_(solve_(&r.f, r.Tr, &r.rcond, a, uv, method));
    /* eq (25) generalised: T4 = (T.r1, T.r2, T.r3) R4w */
    ccal_m3_apply_t_(r.T, R4w, r.Tr);
    denom37_(&r.denom37, &r.denom37_rel, a, uv);
    *out = r;
    return CCAL_OK;
}

ccal_status ccal_twopoint_frame4(ccal_fukada_frame4_t *out, const ccal_real R4w[9],
                                 const ccal_real X[6], const ccal_real uv[4],
                                 ccal_twopoint_method method)
{
    CCAL_CHECK_(out != NULL && X != NULL && uv != NULL && ccal_is_rotation_(R4w));
    CCAL_CHECK_(ccal_finite_n_(X, 6) && ccal_finite_n_(uv, 4));
    CCAL_CHECK_(method == CCAL_TWOPOINT_FULL || method == CCAL_TWOPOINT_RADIAL);
    return frame4_(out, R4w, X, uv, method);
}

static int frame4_ok_(const ccal_fukada_frame4_t *f4)
{
    return f4 != NULL && isfinite(f4->f) && f4->f != CCAL_R(0) && ccal_finite_n_(f4->Tr, 3) &&
           ccal_finite_n_(f4->T, 3);
}

/* ccal_twopoint_frame3 on checked arguments, R43 the rotation from frame 4
 * to frame 3 (ccal_fukada_rot of phi, psi) */
static ccal_status frame3_(ccal_fukada_frame3_t *out, const ccal_fukada_frame4_t *f4, const ccal_real R4w[9],
                           const ccal_real R43[9], const ccal_real X[6], const ccal_real uv3[4],
                           ccal_twopoint_method method)
{
    ccal_fukada_frame3_t r;
    ccal_real IR[9], a[6], x4[3], chk[3], sn, e;
    int k, i;
    for (k = 0; k < 2; k++) {
        /* camera-4 coordinates X4 = X.r_k - T4.r_k (eq 22), then X4 R43 (eq 27) */
        ccal_m3_apply_(x4, R4w, X + 3 * k);
        for (i = 0; i < 3; i++) {
            x4[i] -= f4->Tr[i];
        }
        ccal_m3_apply_t_(a + 3 * k, R43, x4);
    }
    CCAL_TRY_(solve_(&r.f, r.s, &r.rcond, a, uv3, method));
    /* t3 = s (I - R43)^T: the paper's program (see the header) */
    for (i = 0; i < 9; i++) {
        IR[i] = ((i % 4 == 0) ? CCAL_R(1) : CCAL_R(0)) - R43[i];
    }
    ccal_m3_apply_(r.t3, IR, r.s);
    ccal_m3_apply_t_(chk, IR, r.t3); /* t3 (I - R43) as a row vector */
    sn = ccal_v3_norm_(r.s);
    e = ccal_sqrt_((chk[0] - r.s[0]) * (chk[0] - r.s[0]) + (chk[1] - r.s[1]) * (chk[1] - r.s[1]) +
                   (chk[2] - r.s[2]) * (chk[2] - r.s[2]));
    r.t3_residual = (sn > CCAL_R(0)) ? e / sn : CCAL_R(0);
    /* eq (30), (31): (t4) = t3 R4w, (t3) = t3 R43^-1 R4w */
    ccal_m3_apply_t_(r.t4w, R4w, r.t3);
    ccal_m3_apply_(x4, R43, r.t3); /* t3 R43^T as a row vector */
    ccal_m3_apply_t_(r.t3w, R4w, x4);
    for (i = 0; i < 3; i++) {
        r.T[i] = f4->T[i] + r.t3w[i] - r.t4w[i]; /* eq (26) */
    }
    denom37_(&r.denom37, &r.denom37_rel, a, uv3);
    *out = r;
    return CCAL_OK;
}

ccal_status ccal_twopoint_frame3(ccal_fukada_frame3_t *out, const ccal_fukada_frame4_t *f4,
                                 const ccal_real R4w[9], ccal_real psi, ccal_real phi,
                                 const ccal_real X[6], const ccal_real uv3[4],
                                 ccal_twopoint_method method)
{
    ccal_real R43[9];
    CCAL_CHECK_(out != NULL && frame4_ok_(f4) && ccal_is_rotation_(R4w));
    CCAL_CHECK_(X != NULL && uv3 != NULL && ccal_finite_n_(X, 6) && ccal_finite_n_(uv3, 4));
    CCAL_CHECK_(method == CCAL_TWOPOINT_FULL || method == CCAL_TWOPOINT_RADIAL);
    CCAL_TRY_(ccal_fukada_rot(R43, phi, psi, CCAL_R(0)));
    return frame3_(out, f4, R4w, R43, X, uv3, method);
}

ccal_status ccal_twopoint_back(ccal_fukada_pose *pose2, ccal_real *f2, ccal_fukada_pose *pose1,
                               ccal_real *f1, const ccal_fukada_pose *pose3, const ccal_real t3[3],
                               ccal_real f3, ccal_real dz, ccal_real nu, ccal_real mu)
{
    ccal_fukada_pose p2, p1;
    ccal_real t2[3], Rmn[9], a[3], b[3];
    int i;
    CCAL_CHECK_(pose3 != NULL && ccal_is_rotation_(pose3->R) && ccal_finite_n_(pose3->T, 3));
    CCAL_CHECK_(t3 != NULL && ccal_finite_n_(t3, 3) && isfinite(f3) && isfinite(dz));
    CCAL_CHECK_(isfinite(nu) && isfinite(mu));
    /* frame 2 (eq 32): T2 = T3 - (t23), (t23) = (0, 0, dz) R3w */
    p2 = *pose3;
    for (i = 0; i < 3; i++) {
        p2.T[i] = pose3->T[i] - dz * pose3->R[6 + i];
    }
    t2[0] = t3[0];
    t2[1] = t3[1];
    t2[2] = t3[2] - dz; /* eq (5) */
    /* frame 1 (eq 33-34): R1w = Rmn^-1 R2w, T1 = T2 + <t1> R1w - <<t2>> R2w */
    CCAL_TRY_(ccal_fukada_rot(Rmn, mu, nu, CCAL_R(0)));
    ccal_m3_mul_at_b_(p1.R, Rmn, p2.R);
    ccal_m3_apply_t_(a, p1.R, t2);
    ccal_m3_apply_t_(b, p2.R, t2);
    for (i = 0; i < 3; i++) {
        p1.T[i] = p2.T[i] + a[i] - b[i];
    }
    if (!(ccal_finite_n_(p2.T, 3) && ccal_finite_n_(p1.T, 3) && isfinite(f3 - dz))) {
        return CCAL_E_RANGE;
    }
    if (pose2 != NULL) {
        *pose2 = p2;
    }
    if (f2 != NULL) {
        *f2 = f3 - dz;
    }
    if (pose1 != NULL) {
        *pose1 = p1;
    }
    if (f1 != NULL) {
        *f1 = f3 - dz;
    }
    return CCAL_OK;
}

static int setup_ok_(const ccal_corner_setup *s)
{
    return s != NULL && s->n >= 2 && s->n <= CCAL_MAX_POINTS && s->X != NULL && s->uv4 != NULL &&
           ccal_finite_n_(s->X, (size_t)s->n * 3u) && ccal_finite_n_(s->uv4, (size_t)s->n * 2u) &&
           (s->uv3 == NULL || ccal_finite_n_(s->uv3, (size_t)s->n * 2u)) && isfinite(s->rat) &&
           s->rat > CCAL_R(0) && ccal_finite_n_(s->origin4, 2) && ccal_is_rotation_(s->R4w) &&
           isfinite(s->psi) && isfinite(s->phi) &&
           (s->method == CCAL_TWOPOINT_FULL || s->method == CCAL_TWOPOINT_RADIAL);
}

/* Calculated raw coordinates of point k for a solved pair (inline: the
 * screening calls it for every point of every pair). */
static CCAL_INLINE_ALWAYS_ ccal_status project_(ccal_real c4[2], ccal_real c3[2],
                                                const ccal_corner_setup *s, const ccal_corner_pair_t *p,
                                                const ccal_real R43[9], int k)
{
    ccal_real x4[3], x3[3];
    int i;
    ccal_m3_apply_(x4, s->R4w, s->X + 3 * k);
    for (i = 0; i < 3; i++) {
        x4[i] -= p->f4.Tr[i];
    }
    /* the camera may face away from the world (f < 0 flips the sign of z):
     * the projection is the algebraic one of eq (23) either way, as in the
     * paper's tables; only z = 0 is refused */
    if (x4[2] == CCAL_R(0)) {
        return CCAL_E_BEHIND;
    }
    c4[0] = s->origin4[0] + p->f4.f * x4[0] / x4[2];
    c4[1] = s->origin4[1] + p->f4.f * x4[1] / (s->rat * x4[2]);
    if (c3 != NULL) {
        ccal_m3_apply_t_(x3, R43, x4); /* X4 R43 - s */
        for (i = 0; i < 3; i++) {
            x3[i] -= p->f3.s[i];
        }
        if (x3[2] == CCAL_R(0)) {
            return CCAL_E_BEHIND;
        }
        c3[0] = p->f3.f * x3[0] / x3[2];
        c3[1] = p->f3.f * x3[1] / (s->rat * x3[2]);
    }
    return CCAL_OK;
}

ccal_status ccal_corner_reproject(ccal_real *calc4, ccal_real *diff4, ccal_real *calc3,
                                  ccal_real *diff3, const ccal_corner_setup *s,
                                  const ccal_corner_pair_t *p)
{
    ccal_real R43[9];
    int k, with3;
    CCAL_CHECK_(setup_ok_(s) && p != NULL && p->status == CCAL_OK && frame4_ok_(&p->f4));
    with3 = (calc3 != NULL || diff3 != NULL);
    CCAL_CHECK_(!with3 || (s->uv3 != NULL && isfinite(p->f3.f) && ccal_finite_n_(p->f3.s, 3)));
    CCAL_TRY_(ccal_fukada_rot(R43, s->phi, s->psi, CCAL_R(0)));
    for (k = 0; k < s->n; k++) {
        ccal_real c4[2], c3[2];
        /* cppcheck-suppress legacyUninitvar ; c3 is an output of project_ */
        CCAL_TRY_(project_(c4, with3 ? c3 : NULL, s, p, R43, k));
        if (calc4 != NULL) {
            calc4[2 * k] = c4[0];
            calc4[2 * k + 1] = c4[1];
        }
        if (diff4 != NULL) {
            diff4[2 * k] = c4[0] - s->uv4[2 * k];
            diff4[2 * k + 1] = c4[1] - s->uv4[2 * k + 1];
        }
        if (with3 && calc3 != NULL) {
            calc3[2 * k] = c3[0];
            calc3[2 * k + 1] = c3[1];
        }
        if (with3 && diff3 != NULL) {
            diff3[2 * k] = c3[0] - s->uv3[2 * k];
            diff3[2 * k + 1] = c3[1] - s->uv3[2 * k + 1];
        }
    }
    return CCAL_OK;
}

static ccal_corner_screen_cfg cfg_defaults_(const ccal_corner_screen_cfg *cfg)
{
    ccal_corner_screen_cfg c;
    memset(&c, 0, sizeof c);
    if (cfg != NULL) {
        c = *cfg;
    }
    if (c.fratio_max == CCAL_R(0)) {
        c.fratio_max = CCAL_R(1.5);
    }
    if (c.t_min_mm == CCAL_R(0)) {
        c.t_min_mm = CCAL_R(500);
    }
    if (c.t_min_count == 0) {
        c.t_min_count = 2;
    }
    if (c.rcond_min == CCAL_R(0)) {
#if CCAL_REAL_IS_FLOAT
        c.rcond_min = CCAL_R(3e-5);
#else
        c.rcond_min = CCAL_R(1e-6);
#endif
    }
    return c;
}

static int big_enough_(const ccal_real T[3], const ccal_corner_screen_cfg *c)
{
    int k, m = 0;
    for (k = 0; k < 3; k++) {
        if (ccal_fabs_(T[k]) >= c->t_min_mm) {
            m++;
        }
    }
    return m >= c->t_min_count;
}

static int cfg_ok_(const ccal_corner_screen_cfg *cfg)
{
    return cfg == NULL || (isfinite(cfg->fratio_max) && isfinite(cfg->t_min_mm) && cfg->fratio_max >= CCAL_R(0) &&
                           cfg->t_min_mm >= CCAL_R(0) && cfg->t_min_count >= 0 && cfg->t_min_count <= 3 &&
                           isfinite(cfg->rcond_min) && cfg->rcond_min >= CCAL_R(0) && cfg->rcond_min < CCAL_R(1));
}

/* ccal_corner_pair_solve on a checked setup and settings (c with its
 * defaults), R43 the setup's rotation from frame 4 to frame 3: what the
 * screening repeats for every pair, checked once */
static ccal_status pair_solve_(ccal_corner_pair_t *p, const ccal_corner_setup *s, int i, int j,
                               const ccal_corner_screen_cfg *c, const ccal_real R43[9])
{
    ccal_real X[6], uv[4], uv3[4];
    int k, m;
    memset(p, 0, sizeof *p);
    p->i = i;
    p->j = j;
    for (k = 0; k < 2; k++) {
        int idx = k ? j : i;
        memcpy(X + 3 * k, s->X + 3 * idx, 3 * sizeof(ccal_real));
        /* §6.3: image 4 as if observed at (u' - ua', v' - va'); v scaled by rat */
        uv[2 * k] = s->uv4[2 * idx] - s->origin4[0];
        uv[2 * k + 1] = s->rat * (s->uv4[2 * idx + 1] - s->origin4[1]);
        if (s->uv3 != NULL) {
            uv3[2 * k] = s->uv3[2 * idx]; /* image 3 raw */
            uv3[2 * k + 1] = s->rat * s->uv3[2 * idx + 1];
        }
    }
    p->status = frame4_(&p->f4, s->R4w, X, uv, s->method);
    if (p->status == CCAL_OK && !(p->f4.rcond >= c->rcond_min)) {
        p->status = CCAL_E_DEGENERATE; /* f4 and T4 are rounding noise */
    }
    if (p->status == CCAL_OK && s->uv3 != NULL) {
        /* (ccal_twopoint_frame3 refuses an f4 that overflowed) */
        p->status = frame4_ok_(&p->f4) ? frame3_(&p->f3, &p->f4, s->R4w, R43, X, uv3, s->method) : CCAL_E_INVALID;
        if (p->status == CCAL_OK && !(p->f3.rcond >= c->rcond_min)) {
            p->status = CCAL_E_DEGENERATE;
        }
    }
    if (p->status == CCAL_OK) {
        /* the sums in locals: a store into *p could alias the setup's arrays */
        ccal_real m4[2] = {CCAL_R(0), CCAL_R(0)}, m3[2] = {CCAL_R(0), CCAL_R(0)};
        for (k = 0; k < s->n; k++) {
            ccal_real c4[2], c3[2];
            p->status = project_(c4, s->uv3 != NULL ? c3 : NULL, s, p, R43, k);
            if (p->status != CCAL_OK) {
                break;
            }
            for (m = 0; m < 2; m++) {
                m4[m] += ccal_fabs_(c4[m] - s->uv4[2 * k + m]);
                if (s->uv3 != NULL) {
                    m3[m] += ccal_fabs_(c3[m] - s->uv3[2 * k + m]);
                }
            }
        }
        for (m = 0; m < 2; m++) {
            p->mean4[m] = m4[m] / (ccal_real)s->n;
            p->mean3[m] = m3[m] / (ccal_real)s->n;
        }
        p->score = p->mean4[0] + p->mean4[1] + p->mean3[0] + p->mean3[1];
    }
    if (p->status == CCAL_OK) {
        /* §7.3: both f positive, ratio bounded, translation large enough */
        int ok = p->f4.f > CCAL_R(0) && big_enough_(p->f4.T, c);
        if (s->uv3 != NULL) {
            ccal_real hi = p->f4.f > p->f3.f ? p->f4.f : p->f3.f;
            ccal_real lo = p->f4.f > p->f3.f ? p->f3.f : p->f4.f;
            ok = ok && p->f3.f > CCAL_R(0) && hi <= c->fratio_max * lo && big_enough_(p->f3.T, c);
        }
        p->accepted = ok;
    }
    return p->status;
}

ccal_status ccal_corner_pair_solve(ccal_corner_pair_t *out, const ccal_corner_setup *s, int i,
                                   int j, const ccal_corner_screen_cfg *cfg)
{
    ccal_corner_screen_cfg c;
    ccal_real R43[9];
    CCAL_CHECK_(out != NULL && setup_ok_(s));
    CCAL_CHECK_(i >= 0 && j >= 0 && i < s->n && j < s->n && i != j);
    CCAL_CHECK_(cfg_ok_(cfg));
    c = cfg_defaults_(cfg);
    CCAL_TRY_(ccal_fukada_rot(R43, s->phi, s->psi, CCAL_R(0)));
    return pair_solve_(out, s, i, j, &c, R43);
}

ccal_status ccal_corner_screen(ccal_corner_pair_t *pairs, int max_pairs, int *npairs, int *best,
                               const ccal_corner_setup *s, const int *cand, int ncand,
                               const ccal_corner_screen_cfg *cfg)
{
    ccal_corner_screen_cfg c;
    ccal_real R43[9];
    int a, b, n = 0, bi = -1;
    CCAL_CHECK_(pairs != NULL && npairs != NULL && best != NULL && setup_ok_(s));
    CCAL_CHECK_(cand != NULL && ncand >= 2 && ncand <= s->n && cfg_ok_(cfg));
    for (a = 0; a < ncand; a++) {
        CCAL_CHECK_(cand[a] >= 0 && cand[a] < s->n);
        for (b = 0; b < a; b++) {
            CCAL_CHECK_(cand[a] != cand[b]);
        }
    }
    if ((long)ncand * (long)(ncand - 1) / 2 > (long)max_pairs) {
        return CCAL_E_RANGE;
    }
    c = cfg_defaults_(cfg);
    CCAL_TRY_(ccal_fukada_rot(R43, s->phi, s->psi, CCAL_R(0)));
    for (a = 0; a < ncand; a++) {
        for (b = a + 1; b < ncand; b++) {
            ccal_status st = pair_solve_(&pairs[n], s, cand[a], cand[b], &c, R43);
            if (st == CCAL_E_INVALID) {
                return st;
            }
            if (pairs[n].accepted && (bi < 0 || pairs[n].score < pairs[bi].score)) {
                bi = n;
            }
            n++;
        }
    }
    *npairs = n;
    *best = bi;
    return (bi < 0) ? CCAL_E_NO_SOLUTION : CCAL_OK;
}

ccal_status ccal_corner_summarise(ccal_corner_summary_t *out, const ccal_corner_pair_t *pairs,
                                  int npairs)
{
    ccal_corner_summary_t r;
    int k, m;
    CCAL_CHECK_(out != NULL && pairs != NULL && npairs >= 0);
    memset(&r, 0, sizeof r);
    r.most_near = -1;
    for (k = 0; k < npairs; k++) {
        const ccal_corner_pair_t *p = &pairs[k];
        ccal_real hi, lo, ratio;
        if (!p->accepted) {
            continue;
        }
        r.naccepted++;
        for (m = 0; m < 2; m++) {
            r.mean4[m] += p->mean4[m];
            r.mean3[m] += p->mean3[m];
        }
        for (m = 0; m < 3; m++) {
            r.mean_dT[m] += ccal_fabs_(p->f4.T[m] - p->f3.T[m]);
        }
        hi = p->f4.f > p->f3.f ? p->f4.f : p->f3.f;
        lo = p->f4.f > p->f3.f ? p->f3.f : p->f4.f;
        ratio = (lo > CCAL_R(0)) ? hi / lo : CCAL_R(0);
        if (ratio > CCAL_R(0) && (r.most_near < 0 || ratio < r.most_near_ratio)) {
            r.most_near = k;
            r.most_near_ratio = ratio;
        }
    }
    if (r.naccepted == 0) {
        return CCAL_E_NO_SOLUTION;
    }
    for (m = 0; m < 2; m++) {
        r.mean4[m] /= (ccal_real)r.naccepted;
        r.mean3[m] /= (ccal_real)r.naccepted;
    }
    for (m = 0; m < 3; m++) {
        r.mean_dT[m] /= (ccal_real)r.naccepted;
    }
    *out = r;
    return CCAL_OK;
}

ccal_status ccal_corner_refine(ccal_corner_refined_t *out, ccal_refine_ws *ws,
                               const ccal_corner_setup *s, const ccal_corner_pair_t *p, int image,
                               ccal_real *resid)
{
    ccal_fukada_camera fk;
    ccal_status st;
    const ccal_real *uv;
    int k;
    CCAL_CHECK_(out != NULL && ws != NULL && setup_ok_(s) && p != NULL && p->status == CCAL_OK);
    CCAL_CHECK_(image == 4 || (image == 3 && s->uv3 != NULL));
    memset(out, 0, sizeof *out);
    /* the closed-form start: Fukada's row-vector pose of that frame */
    if (image == 4) {
        memcpy(fk.pose.R, s->R4w, sizeof fk.pose.R);
        memcpy(fk.pose.T, p->f4.T, sizeof fk.pose.T);
        fk.fx = p->f4.f;
        uv = s->uv4;
    } else {
        ccal_real R43[9];
        CCAL_TRY_(ccal_fukada_rot(R43, s->phi, s->psi, CCAL_R(0)));
        ccal_m3_mul_at_b_(fk.pose.R, R43, s->R4w); /* R3w = R43^-1 R4w */
        memcpy(fk.pose.T, p->f3.T, sizeof fk.pose.T);
        fk.fx = p->f3.f;
        uv = s->uv3;
    }
    if (!(fk.fx > CCAL_R(0))) {
        return CCAL_E_NO_SOLUTION; /* an f <= 0 pair is no camera to start from */
    }
    fk.rat = s->rat;
    fk.uc = CCAL_R(0);
    fk.vc = CCAL_R(0);
    CCAL_TRY_(ccal_camera_from_fukada(&out->cam, &fk));
    st = ccal_refine(&out->cam, &out->res, ws, s->X, uv, NULL, s->n, CCAL_MASK_FUKADA7, NULL, resid);
    if (st != CCAL_OK && st != CCAL_E_NOT_CONVERGED) {
        return st;
    }
    CCAL_TRY_(ccal_camera_to_fukada(&out->fk, &out->cam));
    /* mean |residual| in raw pixels */
    {
        ccal_real r[2];
        int m;
        for (k = 0; k < s->n; k++) {
            CCAL_TRY_(ccal_camera_project(&out->cam, s->X + 3 * k, r, NULL, NULL, NULL));
            for (m = 0; m < 2; m++) {
                out->mean_abs[m] += ccal_fabs_(r[m] - uv[2 * k + m]);
            }
        }
        out->mean_abs[0] /= (ccal_real)s->n;
        out->mean_abs[1] /= (ccal_real)s->n;
    }
    if (st == CCAL_OK) {
        CCAL_TRY_(ccal_refine_covariance(out->cov, &out->s2, ws, &out->cam, s->X, uv, NULL, s->n,
                                         CCAL_MASK_FUKADA7, CCAL_COV_ESTIMATED));
        out->sigma_f = ccal_sqrt_(out->cov[2 * CCAL_REFINE_NPARAM + 2]);
        CCAL_TRY_(ccal_camera_centre_cov(out->covT, &out->cam, out->cov));
    }
    return st;
}
