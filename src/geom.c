/* SPDX-License-Identifier: MIT */
/* Rotations, Euler compositions, rotation vectors, rigid transforms and
 * Fukada's frame chain (see ccal/geom.h). */
#include <string.h>

#include "ccal/geom.h"
#include "ccal_internal.h"

/* ---- small kernels shared with the other modules ---- */

void ccal_m3_mul_(ccal_real C[9], const ccal_real A[9], const ccal_real B[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
        }
    }
}

void ccal_m3_mul_at_b_(ccal_real C[9], const ccal_real A[9], const ccal_real B[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
        }
    }
}

void ccal_m3_transpose_(ccal_real At[9], const ccal_real A[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            At[3 * j + i] = A[3 * i + j];
        }
    }
}

int ccal_is_rotation_(const ccal_real R[9])
{
    ccal_real P[9], det;
    int i, j;
    if (R == NULL || !ccal_finite_n_(R, 9)) {
        return 0;
    }
    ccal_m3_mul_at_b_(P, R, R);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            ccal_real e = P[3 * i + j] - ((i == j) ? CCAL_R(1) : CCAL_R(0));
            if (!(ccal_fabs_(e) <= CCAL_ORTHO_TOL_)) {
                return 0;
            }
        }
    }
    det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
          R[2] * (R[3] * R[7] - R[4] * R[6]);
    return det > CCAL_R(0);
}

/* ---- elementary rotations ---- */

static void set3_(ccal_real R[9], ccal_real a, ccal_real b, ccal_real c, ccal_real d,
                  ccal_real e, ccal_real f, ccal_real g, ccal_real h, ccal_real i)
{
    R[0] = a; R[1] = b; R[2] = c;
    R[3] = d; R[4] = e; R[5] = f;
    R[6] = g; R[7] = h; R[8] = i;
}

ccal_status ccal_rot_x(ccal_real R[9], ccal_real angle_rad)
{
    ccal_real c, s;
    CCAL_CHECK_(R != NULL && isfinite(angle_rad));
    c = ccal_cos_(angle_rad);
    s = ccal_sin_(angle_rad);
    set3_(R, CCAL_R(1), CCAL_R(0), CCAL_R(0), CCAL_R(0), c, -s, CCAL_R(0), s, c);
    return CCAL_OK;
}

ccal_status ccal_rot_y(ccal_real R[9], ccal_real angle_rad)
{
    ccal_real c, s;
    CCAL_CHECK_(R != NULL && isfinite(angle_rad));
    c = ccal_cos_(angle_rad);
    s = ccal_sin_(angle_rad);
    set3_(R, c, CCAL_R(0), s, CCAL_R(0), CCAL_R(1), CCAL_R(0), -s, CCAL_R(0), c);
    return CCAL_OK;
}

ccal_status ccal_rot_z(ccal_real R[9], ccal_real angle_rad)
{
    ccal_real c, s;
    CCAL_CHECK_(R != NULL && isfinite(angle_rad));
    c = ccal_cos_(angle_rad);
    s = ccal_sin_(angle_rad);
    set3_(R, c, -s, CCAL_R(0), s, c, CCAL_R(0), CCAL_R(0), CCAL_R(0), CCAL_R(1));
    return CCAL_OK;
}

/* ---- the papers' Euler compositions ---- */

ccal_status ccal_fukada_rot(ccal_real R[9], ccal_real alpha, ccal_real beta, ccal_real gamma)
{
    ccal_real ca, sa, cb, sb, cg, sg;
    CCAL_CHECK_(R != NULL && isfinite(alpha) && isfinite(beta) && isfinite(gamma));
    ca = ccal_cos_(alpha); sa = ccal_sin_(alpha);
    cb = ccal_cos_(beta); sb = ccal_sin_(beta);
    cg = ccal_cos_(gamma); sg = ccal_sin_(gamma);
    /* Fukada §2.3, R1w as printed. */
    set3_(R,
          cb * cg + sa * sb * sg, ca * sg, -sb * cg + sa * cb * sg,
          -cb * sg + sa * sb * cg, ca * cg, sb * sg + sa * cb * cg,
          ca * sb, -sa, ca * cb);
    return CCAL_OK;
}

ccal_status ccal_fukada_angles(ccal_real *alpha, ccal_real *beta, ccal_real *gamma,
                               const ccal_real R[9])
{
    ccal_real sa, ca;
    CCAL_CHECK_(alpha != NULL && beta != NULL && gamma != NULL);
    CCAL_CHECK_(ccal_is_rotation_(R));
    /* R[2][1] = -sin(alpha); cos(alpha) >= 0 on [-pi/2, pi/2]. */
    sa = -R[7];
    ca = ccal_sqrt_(R[6] * R[6] + R[8] * R[8]);
    *alpha = ccal_atan2_(sa, ca);
    if (ca > CCAL_GIMBAL_TOL_) {
        *beta = ccal_atan2_(R[6], R[8]);
        *gamma = ccal_atan2_(R[1], R[4]);
    } else {
        /* gimbal lock: gamma := 0, then row 0 = (cos b, 0, -sin b) */
        *gamma = CCAL_R(0);
        *beta = ccal_atan2_(-R[2], R[0]);
    }
    return CCAL_OK;
}

ccal_status ccal_kaneko_rot(ccal_real M[9], ccal_real theta, ccal_real phi, ccal_real alpha)
{
    ccal_real ct, st, cp, sp, ca, sa;
    CCAL_CHECK_(M != NULL && isfinite(theta) && isfinite(phi) && isfinite(alpha));
    ct = ccal_cos_(theta); st = ccal_sin_(theta);
    cp = ccal_cos_(phi); sp = ccal_sin_(phi);
    ca = ccal_cos_(alpha); sa = ccal_sin_(alpha);
    /* Kaneko eq (1) / App. eq (2): M_Y(alpha) M_X(phi) M_Z(theta). */
    set3_(M,
          ca * ct - sa * sp * st, ca * st + sa * sp * ct, -sa * cp,
          -cp * st, cp * ct, sp,
          sa * ct + ca * sp * st, sa * st - ca * sp * ct, ca * cp);
    return CCAL_OK;
}

ccal_status ccal_kaneko_angles(ccal_real *theta, ccal_real *phi, ccal_real *alpha,
                               const ccal_real M[9])
{
    ccal_real cp;
    CCAL_CHECK_(theta != NULL && phi != NULL && alpha != NULL);
    CCAL_CHECK_(ccal_is_rotation_(M));
    cp = ccal_sqrt_(M[3] * M[3] + M[4] * M[4]);
    *phi = ccal_atan2_(M[5], cp);
    if (cp > CCAL_GIMBAL_TOL_) {
        *theta = ccal_atan2_(-M[3], M[4]);
        *alpha = ccal_atan2_(-M[2], M[8]);
    } else {
        /* gimbal lock: alpha := 0, then row 0 = (cos t, sin t, 0) */
        *alpha = CCAL_R(0);
        *theta = ccal_atan2_(M[1], M[0]);
    }
    return CCAL_OK;
}

ccal_status ccal_nomura_rot(ccal_real R[9], ccal_real phi, ccal_real theta, ccal_real psi)
{
    ccal_real cf, sf, ct, st, cs, ss;
    CCAL_CHECK_(R != NULL && isfinite(phi) && isfinite(theta) && isfinite(psi));
    cf = ccal_cos_(phi); sf = ccal_sin_(phi);
    ct = ccal_cos_(theta); st = ccal_sin_(theta);
    cs = ccal_cos_(psi); ss = ccal_sin_(psi);
    /* R_z(psi) R_y(theta) R_x(phi) */
    set3_(R,
          cs * ct, cs * st * sf - ss * cf, cs * st * cf + ss * sf,
          ss * ct, ss * st * sf + cs * cf, ss * st * cf - cs * sf,
          -st, ct * sf, ct * cf);
    return CCAL_OK;
}

ccal_status ccal_nomura_angles(ccal_real *phi, ccal_real *theta, ccal_real *psi,
                               const ccal_real R[9])
{
    ccal_real ct;
    CCAL_CHECK_(phi != NULL && theta != NULL && psi != NULL);
    CCAL_CHECK_(ccal_is_rotation_(R));
    ct = ccal_sqrt_(R[7] * R[7] + R[8] * R[8]);
    *theta = ccal_atan2_(-R[6], ct);
    if (ct > CCAL_GIMBAL_TOL_) {
        *phi = ccal_atan2_(R[7], R[8]);
        *psi = ccal_atan2_(R[3], R[0]);
    } else {
        /* gimbal lock: psi := 0, then row 1 = (0, cos f, -sin f) */
        *psi = CCAL_R(0);
        *phi = ccal_atan2_(-R[5], R[4]);
    }
    return CCAL_OK;
}

/* ---- rotation vectors ---- */

/* [v]x, the cross-product matrix. */
static void skew_(ccal_real S[9], const ccal_real v[3])
{
    set3_(S, CCAL_R(0), -v[2], v[1], v[2], CCAL_R(0), -v[0], -v[1], v[0], CCAL_R(0));
}

ccal_status ccal_rodrigues(ccal_real R[9], ccal_real dR_dr[27], const ccal_real r[3])
{
    /* R = I + a [r]x + b [r]x^2, a = sin t / t, b = (1 - cos t) / t^2.
     * d/dr_k: c r_k [r]x + a [e_k]x + d r_k [r]x^2 + b ([e_k]x [r]x + [r]x [e_k]x)
     * with c = a'(t)/t = (t cos t - sin t)/t^3, d = b'(t)/t =
     * (t sin t - 2(1 - cos t))/t^4; series below t = 0.1 (terms to t^8:
     * the first one left out is below 3e-18 there). */
    ccal_real t2, t, a, b, c, d, K[9], K2[9];
    int i, k;
    CCAL_CHECK_(R != NULL && r != NULL && ccal_finite_n_(r, 3));
    t2 = ccal_v3_dot_(r, r);
    t = ccal_sqrt_(t2);
    /* beyond CCAL_ROTVEC_MAX the angle is lost to rounding (t eps) or t2
     * overflows */
    CCAL_CHECK_(t2 <= CCAL_R(CCAL_ROTVEC_MAX) * CCAL_R(CCAL_ROTVEC_MAX));
    if (t < CCAL_R(0.1)) {
        ccal_real t4 = t2 * t2, t6 = t4 * t2, t8 = t4 * t4;
        a = CCAL_R(1) - t2 / CCAL_R(6) + t4 / CCAL_R(120) - t6 / CCAL_R(5040) +
            t8 / CCAL_R(362880);
        b = CCAL_R(0.5) - t2 / CCAL_R(24) + t4 / CCAL_R(720) - t6 / CCAL_R(40320) +
            t8 / CCAL_R(3628800);
        c = -CCAL_R(1) / CCAL_R(3) + t2 / CCAL_R(30) - t4 / CCAL_R(840) + t6 / CCAL_R(45360) -
            t8 / CCAL_R(3991680);
        d = -CCAL_R(1) / CCAL_R(12) + t2 / CCAL_R(180) - t4 / CCAL_R(6720) +
            t6 / CCAL_R(453600) - t8 / CCAL_R(47900160);
    } else {
        ccal_real s = ccal_sin_(t), co = ccal_cos_(t);
        a = s / t;
        b = (CCAL_R(1) - co) / t2;
        c = (t * co - s) / (t2 * t);
        d = (t * s - CCAL_R(2) * (CCAL_R(1) - co)) / (t2 * t2);
    }
    skew_(K, r);
    /* [r]x^2 = r r^T - |r|^2 I */
    for (i = 0; i < 3; i++) {
        for (k = 0; k < 3; k++) {
            K2[3 * i + k] = r[i] * r[k] - ((i == k) ? t2 : CCAL_R(0));
        }
    }
    for (i = 0; i < 9; i++) {
        R[i] = a * K[i] + b * K2[i] + ((i % 4 == 0) ? CCAL_R(1) : CCAL_R(0));
    }
    if (dR_dr != NULL) {
        /* [e_k]x [r]x + [r]x [e_k]x = e_k r^T + r e_k^T - 2 r_k I */
        for (k = 0; k < 3; k++) {
            ccal_real *D = dR_dr + 9 * k;
            ccal_real crk = c * r[k], drk = d * r[k];
            int j;
            for (i = 0; i < 3; i++) {
                for (j = 0; j < 3; j++) {
                    ccal_real sym = ((i == k) ? r[j] : CCAL_R(0)) + ((j == k) ? r[i] : CCAL_R(0)) -
                                    ((i == j) ? CCAL_R(2) * r[k] : CCAL_R(0));
                    D[3 * i + j] = crk * K[3 * i + j] + drk * K2[3 * i + j] + b * sym;
                }
            }
            /* + a [e_k]x */
            if (k == 0) {
                D[5] -= a;
                D[7] += a;
            } else if (k == 1) {
                D[2] += a;
                D[6] -= a;
            } else {
                D[1] -= a;
                D[3] += a;
            }
        }
    }
    return CCAL_OK;
}

/* Left Jacobian of the rotation vector, Jl = I + b [r]x + e [r]x^2 with
 * b = (1 - cos t)/t^2, e = (t - sin t)/t^3 (series below t = 0.1, terms to
 * t^8, as ccal_rodrigues): exp([r + dr]x) = exp([Jl dr]x) exp([r]x) to first order, so
 * d(R X)/dr = -[R X]x Jl. r is finite and within CCAL_ROTVEC_MAX (the
 * caller ran ccal_rodrigues on it). */
void ccal_rotvec_left_jac_(ccal_real Jl[9], const ccal_real r[3])
{
    const ccal_real t2 = ccal_v3_dot_(r, r), t = ccal_sqrt_(t2);
    ccal_real b, e, K[9];
    int i, k;
    if (t < CCAL_R(0.1)) {
        ccal_real t4 = t2 * t2, t6 = t4 * t2, t8 = t4 * t4;
        b = CCAL_R(0.5) - t2 / CCAL_R(24) + t4 / CCAL_R(720) - t6 / CCAL_R(40320) +
            t8 / CCAL_R(3628800);
        e = CCAL_R(1) / CCAL_R(6) - t2 / CCAL_R(120) + t4 / CCAL_R(5040) - t6 / CCAL_R(362880) +
            t8 / CCAL_R(39916800);
    } else {
        b = (CCAL_R(1) - ccal_cos_(t)) / t2;
        e = (t - ccal_sin_(t)) / (t2 * t);
    }
    skew_(K, r);
    for (i = 0; i < 3; i++) {
        for (k = 0; k < 3; k++) {
            /* [r]x^2 = r r^T - |r|^2 I */
            const ccal_real K2 = r[i] * r[k] - ((i == k) ? t2 : CCAL_R(0));
            Jl[3 * i + k] = b * K[3 * i + k] + e * K2 + ((i == k) ? CCAL_R(1) : CCAL_R(0));
        }
    }
}

ccal_status ccal_rodrigues_inv(ccal_real r[3], const ccal_real R[9])
{
    ccal_real v[3], s, c, t;
    CCAL_CHECK_(r != NULL);
    CCAL_CHECK_(ccal_is_rotation_(R));
    /* R - R^T = 2 sin t [axis]x; trace = 1 + 2 cos t */
    v[0] = CCAL_R(0.5) * (R[7] - R[5]);
    v[1] = CCAL_R(0.5) * (R[2] - R[6]);
    v[2] = CCAL_R(0.5) * (R[3] - R[1]);
    s = ccal_v3_norm_(v);
    c = CCAL_R(0.5) * (R[0] + R[4] + R[8] - CCAL_R(1));
    t = ccal_atan2_(s, c);
    if (c >= CCAL_R(0)) {
        /* t <= pi/2: r = v t / sin t, with t / sin t -> 1 + t^2/6 near 0 */
        ccal_real f = (s < CCAL_R(1e-4)) ? CCAL_R(1) + s * s / CCAL_R(6) : t / s;
        r[0] = v[0] * f;
        r[1] = v[1] * f;
        r[2] = v[2] * f;
    } else {
        /* t > pi/2: axis from the symmetric part (R + R^T)/2 - c I = (1 - c) a a^T */
        ccal_real S[9], n2;
        int i, k = 0;
        for (i = 0; i < 3; i++) {
            int j;
            for (j = 0; j < 3; j++) {
                S[3 * i + j] = CCAL_R(0.5) * (R[3 * i + j] + R[3 * j + i]) -
                               ((i == j) ? c : CCAL_R(0));
            }
        }
        if (S[4] > S[3 * k + k]) {
            k = 1;
        }
        if (S[8] > S[3 * k + k]) {
            k = 2;
        }
        n2 = ccal_sqrt_(S[k] * S[k] + S[3 + k] * S[3 + k] + S[6 + k] * S[6 + k]);
        r[0] = S[k] / n2;
        r[1] = S[3 + k] / n2;
        r[2] = S[6 + k] / n2;
        if (ccal_v3_dot_(r, v) < CCAL_R(0)) {
            t = -t;
        }
        r[0] *= t;
        r[1] *= t;
        r[2] *= t;
    }
    return CCAL_OK;
}

/* ---- rigid transforms ---- */

static int rigid_ok_(const ccal_rigid *T)
{
    return T != NULL && ccal_is_rotation_(T->R) && ccal_finite_n_(T->t, 3);
}

ccal_status ccal_rigid_compose(ccal_rigid *T_a_c, const ccal_rigid *T_a_b,
                               const ccal_rigid *T_b_c)
{
    ccal_rigid out;
    CCAL_CHECK_(T_a_c != NULL && rigid_ok_(T_a_b) && rigid_ok_(T_b_c));
    /* x_a = Rab (Rbc x_c + tbc) + tab */
    ccal_m3_mul_(out.R, T_a_b->R, T_b_c->R);
    ccal_m3_apply_(out.t, T_a_b->R, T_b_c->t);
    out.t[0] += T_a_b->t[0];
    out.t[1] += T_a_b->t[1];
    out.t[2] += T_a_b->t[2];
    if (!ccal_finite_n_(out.t, 3)) {
        return CCAL_E_RANGE;
    }
    *T_a_c = out;
    return CCAL_OK;
}

ccal_status ccal_rigid_invert(ccal_rigid *T_b_a, const ccal_rigid *T_a_b)
{
    ccal_rigid out;
    CCAL_CHECK_(T_b_a != NULL && rigid_ok_(T_a_b));
    /* x_b = R^T (x_a - t) */
    ccal_m3_transpose_(out.R, T_a_b->R);
    ccal_m3_apply_(out.t, out.R, T_a_b->t);
    /* cppcheck-suppress uninitvar ; out.t was written by ccal_m3_apply_ just above */
    out.t[0] = -out.t[0];
    out.t[1] = -out.t[1];
    out.t[2] = -out.t[2];
    *T_b_a = out;
    return CCAL_OK;
}

ccal_status ccal_rigid_apply(ccal_real x_a[3], const ccal_rigid *T_a_b, const ccal_real x_b[3])
{
    CCAL_CHECK_(x_a != NULL && x_b != NULL && rigid_ok_(T_a_b) && ccal_finite_n_(x_b, 3));
    {
        ccal_real y[3];
        ccal_m3_apply_(y, T_a_b->R, x_b);
        y[0] += T_a_b->t[0];
        y[1] += T_a_b->t[1];
        y[2] += T_a_b->t[2];
        if (!ccal_finite_n_(y, 3)) {
            return CCAL_E_RANGE;
        }
        memcpy(x_a, y, sizeof y);
    }
    return CCAL_OK;
}

ccal_status ccal_rigid_apply_dir(ccal_real d_a[3], const ccal_rigid *T_a_b, const ccal_real d_b[3])
{
    CCAL_CHECK_(d_a != NULL && d_b != NULL && rigid_ok_(T_a_b) && ccal_finite_n_(d_b, 3));
    {
        ccal_real y[3];
        ccal_m3_apply_(y, T_a_b->R, d_b);
        if (!ccal_finite_n_(y, 3)) {
            return CCAL_E_RANGE;
        }
        memcpy(d_a, y, sizeof y);
    }
    return CCAL_OK;
}

/* ---- Fukada's frame chain ---- */

static int fpose_ok_(const ccal_fukada_pose *p)
{
    return p != NULL && ccal_is_rotation_(p->R) && ccal_finite_n_(p->T, 3);
}

ccal_status ccal_fukada_pan(ccal_fukada_pose *out, const ccal_fukada_pose *in,
                            const ccal_real t_cam[3], ccal_real angle_y, ccal_real angle_x)
{
    ccal_real P[9], Rn[9], a[3], b[3];
    int i;
    CCAL_CHECK_(out != NULL && fpose_ok_(in) && t_cam != NULL && ccal_finite_n_(t_cam, 3));
    CCAL_TRY_(ccal_fukada_rot(P, angle_x, angle_y, CCAL_R(0))); /* Rmn / R43 form */
    /* eq (3)/(6): R_{k+1,w} = Rpan R_kw; T_{k+1} = T_k + t R_{k+1,w} - t R_kw */
    ccal_m3_mul_(Rn, P, in->R);
    ccal_m3_apply_t_(a, Rn, t_cam);
    ccal_m3_apply_t_(b, in->R, t_cam);
    for (i = 0; i < 3; i++) {
        out->T[i] = in->T[i] + a[i] - b[i];
    }
    memcpy(out->R, Rn, sizeof Rn);
    return CCAL_OK;
}

ccal_status ccal_fukada_zoom(ccal_fukada_pose *out, const ccal_fukada_pose *in,
                             ccal_real dz, ccal_real *f, ccal_real t_cam[3])
{
    ccal_fukada_pose o;
    int i;
    CCAL_CHECK_(out != NULL && fpose_ok_(in) && isfinite(dz));
    CCAL_CHECK_(f == NULL || isfinite(*f));
    CCAL_CHECK_(t_cam == NULL || ccal_finite_n_(t_cam, 3));
    /* eq (4): <<P>> = [P] + (0, 0, dz), so T3 = T2 + dz (row 3 of R2w) */
    o = *in;
    for (i = 0; i < 3; i++) {
        o.T[i] = in->T[i] + dz * in->R[6 + i];
    }
    *out = o;
    if (f != NULL) {
        *f += dz; /* f3 = f2 + dz */
    }
    if (t_cam != NULL) {
        t_cam[2] += dz; /* eq (5) */
    }
    return CCAL_OK;
}

ccal_status ccal_fukada_pose_to_rigid(ccal_rigid *T_cam_world, const ccal_fukada_pose *pose)
{
    CCAL_CHECK_(T_cam_world != NULL && fpose_ok_(pose));
    /* x_cam = R (X - T) */
    memcpy(T_cam_world->R, pose->R, sizeof pose->R);
    ccal_m3_apply_(T_cam_world->t, pose->R, pose->T);
    T_cam_world->t[0] = -T_cam_world->t[0];
    T_cam_world->t[1] = -T_cam_world->t[1];
    T_cam_world->t[2] = -T_cam_world->t[2];
    return CCAL_OK;
}

ccal_status ccal_fukada_pose_from_rigid(ccal_fukada_pose *pose, const ccal_rigid *T_cam_world)
{
    ccal_real T[3];
    CCAL_CHECK_(pose != NULL && T_cam_world != NULL && ccal_is_rotation_(T_cam_world->R) &&
                ccal_finite_n_(T_cam_world->t, 3));
    /* T = -R^T t */
    ccal_m3_apply_t_(T, T_cam_world->R, T_cam_world->t);
    memcpy(pose->R, T_cam_world->R, sizeof pose->R);
    pose->T[0] = -T[0];
    pose->T[1] = -T[1];
    pose->T[2] = -T[2];
    return CCAL_OK;
}
