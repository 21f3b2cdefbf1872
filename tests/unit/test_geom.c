/* SPDX-License-Identifier: MIT */
/* Rotations, Euler compositions, Rodrigues, rigid transforms, frame chain. */
#include <string.h>

#include "test_util.h"
#include "ccal/geom.h"
#include "ccal_internal.h"

#define TOL_R TOLK(32) /* entries of products of a few rotations: 12 eps seen in double, 2.3 in float */

static void m3mul(ccal_real C[9], const ccal_real A[9], const ccal_real B[9])
{
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++) {
                s += (double)A[3 * i + k] * (double)B[3 * k + j];
            }
            C[3 * i + j] = (ccal_real)s;
        }
    }
}

static void m3t(ccal_real T[9], const ccal_real A[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            T[3 * j + i] = A[3 * i + j];
        }
    }
}

static void assert_m3_near(const ccal_real A[9], const ccal_real B[9], double tol)
{
    int i;
    for (i = 0; i < 9; i++) {
        assert_near(A[i], B[i], tol);
    }
}

static void assert_orthonormal(const ccal_real R[9])
{
    ccal_real Rt[9], P[9];
    int i;
    double det;
    m3t(Rt, R);
    m3mul(P, R, Rt);
    for (i = 0; i < 9; i++) {
        assert_near(P[i], (i % 4 == 0) ? 1.0 : 0.0, TOL_R);
    }
    {
        double r[9];
        for (i = 0; i < 9; i++) {
            r[i] = (double)R[i];
        }
        det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
              r[2] * (r[3] * r[7] - r[4] * r[6]);
    }
    assert_near(det, 1.0, TOL_R);
}

/* angle difference modulo 2 pi */
static double angdiff(double a, double b)
{
    double d = fmod(a - b, 2 * PI_D);
    if (d > PI_D) {
        d -= 2 * PI_D;
    }
    if (d < -PI_D) {
        d += 2 * PI_D;
    }
    return fabs(d);
}

static void test_elementary_rotations(void **state)
{
    ccal_real R[9], v[3];
    (void)state;
    /* R_z(90 deg) maps x to y, R_x(90) maps y to z, R_y(90) maps z to x */
    assert_status(ccal_rot_z(R, (ccal_real)(PI_D / 2)), CCAL_OK);
    v[0] = R[0]; v[1] = R[3]; v[2] = R[6]; /* image of e_x = column 0 */
    assert_near(v[0], 0, TOL_R); assert_near(v[1], 1, TOL_R); assert_near(v[2], 0, TOL_R);
    assert_status(ccal_rot_x(R, (ccal_real)(PI_D / 2)), CCAL_OK);
    assert_near(R[1], 0, TOL_R); assert_near(R[4], 0, TOL_R); assert_near(R[7], 1, TOL_R);
    assert_status(ccal_rot_y(R, (ccal_real)(PI_D / 2)), CCAL_OK);
    assert_near(R[2], 1, TOL_R); assert_near(R[5], 0, TOL_R); assert_near(R[8], 0, TOL_R);
    assert_status(ccal_rot_y(R, (ccal_real)0.7), CCAL_OK);
    assert_orthonormal(R);
    assert_status(ccal_rot_x(NULL, 1), CCAL_E_INVALID);
    assert_status(ccal_rot_y(R, (ccal_real)NAN), CCAL_E_INVALID);
    assert_status(ccal_rot_z(R, (ccal_real)INFINITY), CCAL_E_INVALID);
}

/* Grid of angles including the limits. */
static const double grid_half[] = {-PI_D / 2, -1.2, -0.4, 0, 1e-7, 0.3, 1.1, PI_D / 2};
static const double grid_full[] = {-3.14159, -2.5, -1.0, -1e-3, 0, 0.2, 1.6, 2.9, PI_D};
#define NH (sizeof grid_half / sizeof grid_half[0])
#define NF (sizeof grid_full / sizeof grid_full[0])

static void test_fukada_rot_product_and_round_trip(void **state)
{
    size_t i, j, k;
    (void)state;
    for (i = 0; i < NH; i++) {
        for (j = 0; j < NF; j++) {
            for (k = 0; k < NF; k++) {
                double al = grid_half[i], be = grid_full[j], ga = grid_full[k];
                ccal_real R[9], Rx[9], Ry[9], Rz[9], T1[9], T2[9], P[9], R2[9];
                ccal_real a, b, g;
                /* R1w = R_z(g)^T R_x(a)^T R_y(b)^T (§2.3) */
                assert_status(ccal_fukada_rot(R, (ccal_real)al, (ccal_real)be, (ccal_real)ga),
                              CCAL_OK);
                ccal_rot_x(Rx, (ccal_real)al);
                ccal_rot_y(Ry, (ccal_real)be);
                ccal_rot_z(Rz, (ccal_real)ga);
                m3t(T1, Rz);
                m3t(T2, Rx);
                m3mul(P, T1, T2);
                m3t(T1, Ry);
                m3mul(T2, P, T1);
                assert_m3_near(R, T2, TOL_R);
                assert_orthonormal(R);
                assert_status(ccal_fukada_angles(&a, &b, &g, R), CCAL_OK);
                assert_true((double)a >= -PI_D / 2 - 1e-6 && (double)a <= PI_D / 2 + 1e-6);
                ccal_fukada_rot(R2, a, b, g);
                assert_m3_near(R2, R, TOL_R);
                if (fabs(cos(al)) > 1e-3) {
                    assert_near_rel(a, al, TOLK(10));
                    assert_near_rel(angdiff(b, be), 0, TOLK(20));
                    assert_near_rel(angdiff(g, ga), 0, TOLK(20));
                } else if (fabs(cos(al)) < 1e-15) {
                    assert_near(g, 0, 0); /* documented gimbal choice (exact lock) */
                }
            }
        }
    }
}

static void test_kaneko_rot_product_and_round_trip(void **state)
{
    size_t i, j, k;
    (void)state;
    for (i = 0; i < NH; i++) {
        for (j = 0; j < NF; j++) {
            for (k = 0; k < NF; k++) {
                double ph = grid_half[i], th = grid_full[j], al = grid_full[k];
                ccal_real M[9], My[9], Mx[9], Mz[9], P[9], Q[9], M2[9], t, p, a;
                /* the paper's M_X(a) = R_x(-a), M_Y(a) = R_y(-a), M_Z(a) = R_z(-a) */
                assert_status(ccal_kaneko_rot(M, (ccal_real)th, (ccal_real)ph, (ccal_real)al),
                              CCAL_OK);
                ccal_rot_y(My, (ccal_real)-al);
                ccal_rot_x(Mx, (ccal_real)-ph);
                ccal_rot_z(Mz, (ccal_real)-th);
                m3mul(P, My, Mx);
                m3mul(Q, P, Mz);
                assert_m3_near(M, Q, TOL_R);
                assert_near(M[5], sin(ph), TOL_R); /* the (2,3) entry sin(phi) of eq (1) */
                assert_status(ccal_kaneko_angles(&t, &p, &a, M), CCAL_OK);
                ccal_kaneko_rot(M2, t, p, a);
                assert_m3_near(M2, M, TOL_R);
                if (fabs(cos(ph)) > 1e-3) {
                    assert_near_rel(p, ph, TOLK(10));
                    assert_near_rel(angdiff(t, th), 0, TOLK(20));
                    assert_near_rel(angdiff(a, al), 0, TOLK(20));
                }
            }
        }
    }
}

static void test_nomura_rot_product_and_round_trip(void **state)
{
    size_t i, j, k;
    (void)state;
    for (i = 0; i < NH; i++) {
        for (j = 0; j < NF; j++) {
            for (k = 0; k < NF; k++) {
                double th = grid_half[i], ph = grid_full[j], ps = grid_full[k];
                ccal_real R[9], Rx[9], Ry[9], Rz[9], P[9], Q[9], R2[9], f, t, s;
                assert_status(ccal_nomura_rot(R, (ccal_real)ph, (ccal_real)th, (ccal_real)ps),
                              CCAL_OK);
                ccal_rot_x(Rx, (ccal_real)ph);
                ccal_rot_y(Ry, (ccal_real)th);
                ccal_rot_z(Rz, (ccal_real)ps);
                m3mul(P, Rz, Ry);
                m3mul(Q, P, Rx);
                assert_m3_near(R, Q, TOL_R);
                assert_status(ccal_nomura_angles(&f, &t, &s, R), CCAL_OK);
                ccal_nomura_rot(R2, f, t, s);
                assert_m3_near(R2, R, TOL_R);
                if (fabs(cos(th)) > 1e-3) {
                    assert_near_rel(t, th, TOLK(10));
                    assert_near_rel(angdiff(f, ph), 0, TOLK(20));
                    assert_near_rel(angdiff(s, ps), 0, TOLK(20));
                }
            }
        }
    }
}

static void test_angles_reject_non_rotations(void **state)
{
    ccal_real R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, a, b, c;
    (void)state;
    R[8] = -1; /* reflection */
    assert_status(ccal_fukada_angles(&a, &b, &c, R), CCAL_E_INVALID);
    assert_status(ccal_kaneko_angles(&a, &b, &c, R), CCAL_E_INVALID);
    assert_status(ccal_nomura_angles(&a, &b, &c, R), CCAL_E_INVALID);
    R[8] = (ccal_real)1.01; /* not orthonormal */
    assert_status(ccal_fukada_angles(&a, &b, &c, R), CCAL_E_INVALID);
    R[8] = (ccal_real)NAN;
    assert_status(ccal_nomura_angles(&a, &b, &c, R), CCAL_E_INVALID);
    R[8] = 1;
    assert_status(ccal_fukada_angles(NULL, &b, &c, R), CCAL_E_INVALID);
    assert_status(ccal_kaneko_angles(&a, &b, NULL, R), CCAL_E_INVALID);
    assert_status(ccal_fukada_angles(&a, &b, &c, NULL), CCAL_E_INVALID);
    assert_status(ccal_fukada_rot(R, 0, (ccal_real)NAN, 0), CCAL_E_INVALID);
    assert_status(ccal_kaneko_rot(R, 0, 0, (ccal_real)INFINITY), CCAL_E_INVALID);
    assert_status(ccal_nomura_rot(NULL, 0, 0, 0), CCAL_E_INVALID);
}

/* Axis-angle matrix by an independent route: R = R_y(b) R_z(c) R_x(t) R_z(-c) R_y(-b)
 * for the axis with spherical angles (b, c) aligned onto x. */
static void axis_angle_independent(ccal_real R[9], const double axis[3], double t)
{
    double ax = axis[0], ay = axis[1], az = axis[2];
    double c = asin(ay);            /* elevation out of the x-z plane */
    double b = atan2(-az, ax);      /* azimuth about y */
    ccal_real A[9], B[9], C[9], D[9], E[9], P[9], Q[9];
    ccal_rot_y(A, (ccal_real)b);
    ccal_rot_z(B, (ccal_real)c);
    ccal_rot_x(C, (ccal_real)t);
    ccal_rot_z(D, (ccal_real)-c);
    ccal_rot_y(E, (ccal_real)-b);
    m3mul(P, A, B);
    m3mul(Q, P, C);
    m3mul(P, Q, D);
    m3mul(R, P, E);
}

static void test_rodrigues_against_independent_and_round_trip(void **state)
{
    static const double mags[] = {1e-300, 1e-12, 1e-6, 0.05, 0.0999999, 0.1, 0.1000001,
                                  1.0, 2.0, 3.0, PI_D - 1e-3, PI_D - 1e-6, PI_D};
    static const double dirs[][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 2, 3},
                                     {-0.3, 0.8, -0.52}, {0.6, -0.6, 0.529}};
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++) {
        for (j = 0; j < sizeof dirs / sizeof dirs[0]; j++) {
            const double *d = dirs[j];
            double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), rd[3], axis[3];
            ccal_real r[3], R[9], Ri[9], r2[3];
            int k;
            for (k = 0; k < 3; k++) {
                axis[k] = d[k] / n;
                rd[k] = axis[k] * mags[i];
                r[k] = (ccal_real)rd[k];
            }
#if CCAL_REAL_IS_FLOAT
            if (mags[i] < 1e-30) {
                continue; /* not representable in float */
            }
#endif
            assert_status(ccal_rodrigues(R, NULL, r), CCAL_OK);
            assert_orthonormal(R);
            axis_angle_independent(Ri, axis, mags[i]);
            assert_m3_near(R, Ri, TOL_R);
            assert_status(ccal_rodrigues_inv(r2, R), CCAL_OK);
            if (mags[i] > PI_D - 1e-4) {
                /* near pi both r and the opposite vector 2 pi - |r| close: the
                 * matrix must round-trip */
                ccal_real R2[9];
                ccal_rodrigues(R2, NULL, r2);
                assert_m3_near(R2, R, TOL_R);
                if (mags[i] < PI_D) {
                    for (k = 0; k < 3; k++) {
                        assert_near_rel(r2[k], rd[k], TOLK(10));
                    }
                }
            } else {
                for (k = 0; k < 3; k++) {
                    assert_near(r2[k], rd[k], TOLK(32) * (1 + mags[i]));
                }
            }
        }
    }
}

static void test_rodrigues_derivative_matches_finite_differences(void **state)
{
    static const double rs[][3] = {{0, 0, 0}, {1e-5, -2e-5, 3e-5}, {0.05, 0.03, -0.07},
                                   {0.06, -0.06, 0.06}, {0.3, -0.2, 0.9}, {1.5, 1.0, -2.0},
                                   {0, 3.0, 0.1}};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof rs / sizeof rs[0]; i++) {
        ccal_real r[3], R[9], dR[27];
        int k, e;
        const double h = TOL(1e-6, 1e-2); /* ~EPS^(1/3): FD_TOL */
        for (k = 0; k < 3; k++) {
            r[k] = (ccal_real)rs[i][k];
        }
        assert_status(ccal_rodrigues(R, dR, r), CCAL_OK);
        for (k = 0; k < 3; k++) {
            ccal_real rp[3], rm[3], Rp[9], Rm[9];
            memcpy(rp, r, sizeof rp);
            memcpy(rm, r, sizeof rm);
            rp[k] = (ccal_real)(rs[i][k] + h);
            rm[k] = (ccal_real)(rs[i][k] - h);
            ccal_rodrigues(Rp, NULL, rp);
            ccal_rodrigues(Rm, NULL, rm);
            for (e = 0; e < 9; e++) {
                double fd = ((double)Rp[e] - (double)Rm[e]) / (2 * h);
                assert_near(dR[9 * k + e], fd, TOLP(1e-8, 2000));
            }
        }
    }
    {
        ccal_real r[3] = {0, (ccal_real)NAN, 0}, R[9];
        assert_status(ccal_rodrigues(R, NULL, r), CCAL_E_INVALID);
        assert_status(ccal_rodrigues(NULL, NULL, r), CCAL_E_INVALID);
        assert_status(ccal_rodrigues_inv(NULL, R), CCAL_E_INVALID);
    }
}

/* The left Jacobian against ccal_rodrigues's derivative (checked above by
 * central differences): dR/dr_k = [Jl e_k]x R, so dR/dr_k R^T is the cross
 * matrix of column k of Jl; either side of the series switch at t = 0.1. */
static void test_left_jacobian_matches_rodrigues_derivative(void **state)
{
    static const double rs[][3] = {{0, 0, 0},          {1e-5, -2e-5, 3e-5}, {0.05, 0.03, -0.07},
                                   {0.0577, -0.0577, 0.0577}, {0.0578, -0.0578, 0.0578},
                                   {0.3, -0.2, 0.9},   {1.5, 1.0, -2.0},   {0, 3.1, 0.1}};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof rs / sizeof rs[0]; i++) {
        ccal_real r[3], R[9], dR[27], Jl[9];
        int k, a, b;
        for (k = 0; k < 3; k++) {
            r[k] = (ccal_real)rs[i][k];
        }
        assert_status(ccal_rodrigues(R, dR, r), CCAL_OK);
        ccal_rotvec_left_jac_(Jl, r);
        for (k = 0; k < 3; k++) {
            double S[9];
            for (a = 0; a < 3; a++) {
                for (b = 0; b < 3; b++) {
                    int m;
                    S[3 * a + b] = 0;
                    for (m = 0; m < 3; m++) {
                        S[3 * a + b] += (double)dR[9 * k + 3 * a + m] * (double)R[3 * b + m];
                    }
                }
            }
            /* 3-term sums of O(1) products, |Jl| <= 1 + t: a few eps */
            assert_near(S[7], Jl[k], TOLK(16));
            assert_near(S[2], Jl[3 + k], TOLK(16));
            assert_near(S[3], Jl[6 + k], TOLK(16));
            assert_near(S[0], 0, TOLK(16));
            assert_near(S[5], -S[7], TOLK(16));
        }
    }
}

static void make_rigid(ccal_rigid *T, double a, double b, double c, double x, double y, double z)
{
    ccal_nomura_rot(T->R, (ccal_real)a, (ccal_real)b, (ccal_real)c);
    T->t[0] = (ccal_real)x;
    T->t[1] = (ccal_real)y;
    T->t[2] = (ccal_real)z;
}

static void test_rigid_compose_invert_apply(void **state)
{
    ccal_rigid Tab, Tbc, Tac, Tba, I;
    ccal_real x_c[3] = {(ccal_real)0.3, (ccal_real)-1.2, (ccal_real)2.5}, x_b[3], x_a[3],
              y_a[3], back[3], d[3];
    int k;
    (void)state;
    make_rigid(&Tab, 0.1, -0.4, 1.3, 1, 2, -3);
    make_rigid(&Tbc, -0.7, 0.2, 0.05, -0.5, 0.25, 4);
    assert_status(ccal_rigid_compose(&Tac, &Tab, &Tbc), CCAL_OK);
    ccal_rigid_apply(x_b, &Tbc, x_c);
    ccal_rigid_apply(x_a, &Tab, x_b);
    ccal_rigid_apply(y_a, &Tac, x_c);
    for (k = 0; k < 3; k++) {
        assert_near(y_a[k], x_a[k], TOLK(64) /* |x| < 8: 8 roundoffs */);
    }
    assert_status(ccal_rigid_invert(&Tba, &Tab), CCAL_OK);
    ccal_rigid_apply(back, &Tba, x_a);
    for (k = 0; k < 3; k++) {
        assert_near(back[k], x_b[k], TOLK(64) /* |x| < 8: 8 roundoffs */);
    }
    ccal_rigid_compose(&I, &Tab, &Tba);
    for (k = 0; k < 9; k++) {
        assert_near(I.R[k], (k % 4 == 0) ? 1 : 0, TOL_R);
    }
    for (k = 0; k < 3; k++) {
        assert_near(I.t[k], 0, TOLK(64) /* |x| < 8: 8 roundoffs */);
    }
    /* directions ignore t */
    assert_status(ccal_rigid_apply_dir(d, &Tab, x_c), CCAL_OK);
    ccal_rigid_apply(y_a, &Tab, x_c);
    for (k = 0; k < 3; k++) {
        assert_near(d[k], y_a[k] - Tab.t[k], TOLK(64) /* |x| < 8: 8 roundoffs */);
    }
    /* aliasing is allowed */
    Tac = Tab;
    assert_status(ccal_rigid_compose(&Tac, &Tac, &Tbc), CCAL_OK);
    ccal_rigid_apply(y_a, &Tac, x_c);
    for (k = 0; k < 3; k++) {
        assert_near(y_a[k], x_a[k], TOLK(64) /* |x| < 8: 8 roundoffs */);
    }
    Tbc.t[1] = (ccal_real)NAN;
    assert_status(ccal_rigid_compose(&Tac, &Tab, &Tbc), CCAL_E_INVALID);
    assert_status(ccal_rigid_invert(&Tac, &Tbc), CCAL_E_INVALID);
    assert_status(ccal_rigid_invert(&Tac, NULL), CCAL_E_INVALID);
    assert_status(ccal_rigid_apply(y_a, &Tbc, x_c), CCAL_E_INVALID);
    assert_status(ccal_rigid_apply_dir(NULL, &Tab, x_c), CCAL_E_INVALID);
}

/* World coordinates of a point given in camera-k coordinates:
 * (P) = [P] R_kw + T_k (row vectors). */
static void cam_to_world(ccal_real w[3], const ccal_fukada_pose *p, const double c[3])
{
    int j;
    for (j = 0; j < 3; j++) {
        w[j] = (ccal_real)(c[0] * (double)p->R[j] + c[1] * (double)p->R[3 + j] +
                           c[2] * (double)p->R[6 + j] + (double)p->T[j]);
    }
}

static void test_fukada_frame_chain_pointwise(void **state)
{
    /* Independent check through the point relations of eq (3), (4), (6):
     * <P> + t = (<<P>> + t) Rmn; <<P>> = [P] + (0,0,dz); with the same point
     * expressed in each frame, its world position must agree. */
    ccal_fukada_pose p1, p2, p3, p4;
    const double t[3] = {12.5, -8.0, -40.0}, nu = 0.2, mu = -0.15, dz = 35.0;
    const double psi = -0.025, phi = 0.032;
    ccal_real tc[3], f = (ccal_real)1000, Rmn[9], R43[9];
    double P4[3] = {30.0, -20.0, 900.0}, P3[3], P2[3], P1[3];
    ccal_real w1[3], w2[3], w3[3], w4[3];
    int i, j;
    (void)state;
    ccal_fukada_rot(p1.R, (ccal_real)0.17, (ccal_real)0.69, (ccal_real)0.02);
    p1.T[0] = -1600; p1.T[1] = 450; p1.T[2] = -1900;
    for (i = 0; i < 3; i++) {
        tc[i] = (ccal_real)t[i];
    }
    assert_status(ccal_fukada_pan(&p2, &p1, tc, (ccal_real)nu, (ccal_real)mu), CCAL_OK);
    assert_status(ccal_fukada_zoom(&p3, &p2, (ccal_real)dz, &f, tc), CCAL_OK);
    assert_near_rel(f, 1035, TOLK(5));
    assert_near_rel(tc[2], t[2] + dz, TOLK(5)); /* eq (5) */
    assert_status(ccal_fukada_pan(&p4, &p3, tc, (ccal_real)psi, (ccal_real)phi), CCAL_OK);
    ccal_fukada_rot(Rmn, (ccal_real)mu, (ccal_real)nu, 0);
    ccal_fukada_rot(R43, (ccal_real)phi, (ccal_real)psi, 0);
    /* frame 4 -> 3: [P]3 + t' = ([P]4 + t') R43 */
    for (j = 0; j < 3; j++) {
        P3[j] = -(double)tc[j];
        for (i = 0; i < 3; i++) {
            P3[j] += (P4[i] + (double)tc[i]) * (double)R43[3 * i + j];
        }
    }
    /* frame 3 -> 2: <<P>> = [P] + (0, 0, dz) */
    P2[0] = P3[0]; P2[1] = P3[1]; P2[2] = P3[2] + dz;
    /* frame 2 -> 1: <P> + t = (<<P>> + t) Rmn */
    for (j = 0; j < 3; j++) {
        P1[j] = -t[j];
        for (i = 0; i < 3; i++) {
            P1[j] += (P2[i] + t[i]) * (double)Rmn[3 * i + j];
        }
    }
    cam_to_world(w1, &p1, P1);
    cam_to_world(w2, &p2, P2);
    cam_to_world(w3, &p3, P3);
    cam_to_world(w4, &p4, P4);
    for (j = 0; j < 3; j++) {
        assert_near_rel(w2[j], w1[j], TOLK(10));
        assert_near_rel(w3[j], w1[j], TOLK(10));
        assert_near_rel(w4[j], w1[j], TOLK(10));
    }
    /* rigid round trip */
    {
        ccal_rigid T;
        ccal_fukada_pose back;
        assert_status(ccal_fukada_pose_to_rigid(&T, &p4), CCAL_OK);
        assert_status(ccal_fukada_pose_from_rigid(&back, &T), CCAL_OK);
        for (j = 0; j < 3; j++) {
            assert_near_rel(back.T[j], p4.T[j], TOLK(20));
        }
    }
    p1.T[1] = (ccal_real)NAN;
    assert_status(ccal_fukada_pan(&p2, &p1, tc, 0, 0), CCAL_E_INVALID);
    assert_status(ccal_fukada_zoom(&p3, &p1, 1, NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_fukada_zoom(&p3, &p2, (ccal_real)NAN, NULL, NULL), CCAL_E_INVALID);
    assert_status(ccal_fukada_pan(&p2, &p3, NULL, 0, 0), CCAL_E_INVALID);
    assert_status(ccal_fukada_pose_to_rigid(NULL, &p3), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_elementary_rotations),
        cmocka_unit_test(test_fukada_rot_product_and_round_trip),
        cmocka_unit_test(test_kaneko_rot_product_and_round_trip),
        cmocka_unit_test(test_nomura_rot_product_and_round_trip),
        cmocka_unit_test(test_angles_reject_non_rotations),
        cmocka_unit_test(test_rodrigues_against_independent_and_round_trip),
        cmocka_unit_test(test_rodrigues_derivative_matches_finite_differences),
        cmocka_unit_test(test_left_jacobian_matches_rodrigues_derivative),
        cmocka_unit_test(test_rigid_compose_invert_apply),
        cmocka_unit_test(test_fukada_frame_chain_pointwise),
    };
    return cmocka_run_group_tests_name("geom", tests, NULL, NULL);
}
