/* SPDX-License-Identifier: MIT */
/* Canonical camera: Jacobians against finite differences, the papers'
 * adapters, Kaneko Table 2 from Table 1's cameras. */
#include <string.h>

#include "test_util.h"
#include "lens_ref.h"
#include "ccal/camera.h"
#include "kaneko_fixture.h"
#include "ccal_camera_internal.h"

static ccal_camera sample_camera(void)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)320.5;
    c.cv = (ccal_real)241.25;
    c.f = (ccal_real)812.0;
    c.p = (ccal_real)1.07;
    c.r[0] = (ccal_real)0.15; c.r[1] = (ccal_real)-0.25; c.r[2] = (ccal_real)0.1;
    c.t[0] = (ccal_real)0.1; c.t[1] = (ccal_real)-0.2; c.t[2] = (ccal_real)5.0;
    return c;
}

/* parameter k of [cu cv f p r0 r1 r2 t0 t1 t2] */
static ccal_real *param(ccal_camera *c, int k)
{
    switch (k) {
    case 0: return &c->cu;
    case 1: return &c->cv;
    case 2: return &c->f;
    case 3: return &c->p;
    default: return (k < 7) ? &c->r[k - 4] : &c->t[k - 7];
    }
}

static void test_jacobians_match_central_differences(void **state)
{
    test_rng rng = {42};
    int trial;
    (void)state;
    for (trial = 0; trial < 20; trial++) {
        ccal_camera c = sample_camera();
        ccal_real X[3], uv[2], Ji[8], Jp[12], Jx[6];
        int k, row;
        c.r[0] = (ccal_real)test_range(&rng, -2, 2);
        c.r[1] = (ccal_real)test_range(&rng, -2, 2);
        c.r[2] = (ccal_real)test_range(&rng, -2, 2);
        if (trial == 0) {
            c.r[0] = c.r[1] = c.r[2] = 0; /* identity rotation */
        }
        X[0] = (ccal_real)test_range(&rng, -1, 1);
        X[1] = (ccal_real)test_range(&rng, -1, 1);
        X[2] = (ccal_real)test_range(&rng, -0.5, 0.5);
        assert_status(ccal_camera_project(&c, X, uv, Ji, Jp, Jx), CCAL_OK);
        for (k = 0; k < 10; k++) {
            ccal_camera cp = c, cm = c;
            ccal_real up[2], um[2];
            const double h = TOL(1e-6, 1e-2) * (k < 3 ? 100.0 : 1.0); /* ~EPS^(1/3): FD_TOL */
            *param(&cp, k) += (ccal_real)h;
            *param(&cm, k) -= (ccal_real)h;
            assert_status(ccal_camera_project(&cp, X, up, NULL, NULL, NULL), CCAL_OK);
            assert_status(ccal_camera_project(&cm, X, um, NULL, NULL, NULL), CCAL_OK);
            for (row = 0; row < 2; row++) {
                double fd = ((double)up[row] - (double)um[row]) / (2 * h);
                double an = (k < 4) ? Ji[4 * row + k] : Jp[6 * row + (k - 4)];
                assert_near(an, fd, FD_TOL(h, 1024, k < 4 ? 0 : 1024)); /* cu cv f p: linear */
            }
        }
        for (k = 0; k < 3; k++) {
            ccal_real Xp[3], Xm[3], up[2], um[2];
            const double h = TOL(1e-6, 1e-2); /* ~EPS^(1/3): FD_TOL */
            memcpy(Xp, X, sizeof Xp);
            memcpy(Xm, X, sizeof Xm);
            Xp[k] += (ccal_real)h;
            Xm[k] -= (ccal_real)h;
            ccal_camera_project(&c, Xp, up, NULL, NULL, NULL);
            ccal_camera_project(&c, Xm, um, NULL, NULL, NULL);
            for (row = 0; row < 2; row++) {
                double fd = ((double)up[row] - (double)um[row]) / (2 * h);
                assert_near(Jx[3 * row + k], fd, FD_TOL(h, 1024, 1024));
            }
        }
    }
}

static void test_projection_formula_and_behind(void **state)
{
    ccal_camera c = sample_camera();
    ccal_real X[3] = {(ccal_real)0.3, (ccal_real)0.78, (ccal_real)0.47}, uv[2];
    ccal_camera_prep prep;
    ccal_real xc[3];
    int i;
    (void)state;
    /* direct: x_c = R X + t, u = cu + f x/z, v = cv + f p y/z */
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    for (i = 0; i < 3; i++) {
        xc[i] = prep.R[3 * i] * X[0] + prep.R[3 * i + 1] * X[1] + prep.R[3 * i + 2] * X[2] + c.t[i];
    }
    assert_status(ccal_camera_project_prepared(&prep, X, uv, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv[0], c.cu + c.f * xc[0] / xc[2], TOLK(5));
    assert_near_rel(uv[1], c.cv + c.f * c.p * xc[1] / xc[2], TOLK(5));
    /* a point behind (and one on) the camera plane */
    c.t[2] = (ccal_real)-5.0;
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_E_BEHIND);
    c.r[0] = c.r[1] = c.r[2] = 0;
    c.t[2] = 0;
    X[2] = 0;
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_E_BEHIND);
    /* invalid cameras and inputs */
    c = sample_camera();
    X[2] = (ccal_real)NAN;
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_E_INVALID);
    X[2] = 0;
    c.f = 0;
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_E_INVALID);
    c = sample_camera();
    c.p = -1;
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_E_INVALID);
    c = sample_camera();
    c.t[0] = (ccal_real)INFINITY;
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_E_INVALID);
    assert_status(ccal_camera_prepare(NULL, &c), CCAL_E_INVALID);
    assert_status(ccal_camera_project(NULL, X, uv, NULL, NULL, NULL), CCAL_E_INVALID);
    c = sample_camera();
    assert_status(ccal_camera_project(&c, X, NULL, NULL, NULL, NULL), CCAL_E_INVALID);
}

static void test_kaneko_table2_from_table1(void **state)
{
    double worst = 0;
    int j, i;
    (void)state;
    for (j = 0; j < 2; j++) {
        ccal_kaneko_camera kc;
        ccal_camera cam;
        ccal_real M[9];
        memset(&cam, 0, sizeof cam);
        kx_truth_camera(&kc, j);
        assert_status(ccal_camera_from_kaneko(&cam, &kc, (ccal_real)CCAL_KANEKO_BOARD_CENTRE),
                      CCAL_OK);
        ccal_kaneko_rot(M, kc.theta, kc.phi, kc.alpha);
        for (i = 0; i < 5; i++) {
            ccal_real X[3], uv[2];
            double q[3], xgb, zgb;
            int r;
            X[0] = (ccal_real)kaneko_points[i][0];
            X[1] = (ccal_real)kaneko_points[i][1];
            X[2] = (ccal_real)kaneko_points[i][2];
            assert_status(ccal_camera_project(&cam, X, uv, NULL, NULL, NULL), CCAL_OK);
            /* eq (4)-(5) evaluated directly: q = M (p - O) */
            for (r = 0; r < 3; r++) {
                q[r] = (double)M[3 * r] * (kaneko_points[i][0] - kaneko_cameras[j][0]) +
                       (double)M[3 * r + 1] * (kaneko_points[i][1] - kaneko_cameras[j][1]) +
                       (double)M[3 * r + 2] * (kaneko_points[i][2] - kaneko_cameras[j][2]);
            }
            xgb = kaneko_cameras[j][6] * q[0] / q[1] + 255.5;
            zgb = 255.5 - kaneko_cameras[j][6] * q[2] / q[1];
            assert_near_rel(uv[0], xgb, TOLK(500));
            assert_near_rel(uv[1], zgb, TOLK(100));
            /* Table 2, 6 significant digits: within 0.001 px */
            assert_near(uv[0], kaneko_table2[i][j][0], TOLP(1e-3, 20000));
            assert_near(uv[1], kaneko_table2[i][j][1], TOLP(1e-3, 20000));
            /* "read by pixel unit" = round() of the model */
            assert_near(floor((double)uv[0] + 0.5), kaneko_table2[i][j][2], 0);
            assert_near(floor((double)uv[1] + 0.5), kaneko_table2[i][j][3], 0);
            if (fabs((double)uv[0] - kaneko_table2[i][j][0]) > worst) {
                worst = fabs((double)uv[0] - kaneko_table2[i][j][0]);
            }
            if (fabs((double)uv[1] - kaneko_table2[i][j][1]) > worst) {
                worst = fabs((double)uv[1] - kaneko_table2[i][j][1]);
            }
        }
    }
    print_message("Kaneko Table 2: worst |model - printed| = %.2e px over 20 values\n", worst);
}

static void test_kaneko_adapter_round_trip(void **state)
{
    ccal_kaneko_camera kc, back;
    ccal_camera cam;
    int j;
    memset(&cam, 0, sizeof cam);
    (void)state;
    for (j = 0; j < 2; j++) {
        kx_truth_camera(&kc, j);
        ccal_camera_from_kaneko(&cam, &kc, (ccal_real)255.5);
        assert_status(ccal_camera_to_kaneko(&back, &cam, (ccal_real)255.5), CCAL_OK);
        assert_near_rel(back.O[0], kc.O[0], TOLK(50));
        assert_near_rel(back.O[1], kc.O[1], TOLK(10));
        assert_near_rel(back.O[2], kc.O[2], TOLK(50));
        assert_near_rel(back.theta, kc.theta, TOLK(10));
        assert_near_rel(back.phi, kc.phi, TOLK(5));
        assert_near_rel(back.alpha, kc.alpha, TOLK(10));
        assert_near_rel(back.B, kc.B, TOLK(5));
    }
    cam.p = (ccal_real)1.01;
    assert_status(ccal_camera_to_kaneko(&back, &cam, (ccal_real)255.5), CCAL_E_RANGE);
    cam.p = 1;
    cam.cu = 300;
    assert_status(ccal_camera_to_kaneko(&back, &cam, (ccal_real)255.5), CCAL_E_RANGE);
    kc.B = 0;
    assert_status(ccal_camera_from_kaneko(&cam, &kc, (ccal_real)255.5), CCAL_E_INVALID);
    kx_truth_camera(&kc, 0);
    kc.O[1] = (ccal_real)NAN;
    assert_status(ccal_camera_from_kaneko(&cam, &kc, (ccal_real)255.5), CCAL_E_INVALID);
    assert_status(ccal_camera_from_kaneko(NULL, &kc, (ccal_real)255.5), CCAL_E_INVALID);
}

static void test_fukada_adapter(void **state)
{
    /* Row-vector camera coordinates Xc_i = (X - T) . r_i and image (1):
     * u' = fx Xc/Zc, v' = (fx/rat) Yc/Zc, offset by the image centre. */
    ccal_fukada_camera fk, back;
    ccal_camera cam;
    const double X[3] = {100, -50, 0};
    ccal_real Xr[3], uv[2];
    double xc[3];
    int i;
    memset(&cam, 0, sizeof cam);
    (void)state;
    ccal_fukada_rot(fk.pose.R, (ccal_real)0.177, (ccal_real)0.6954, (ccal_real)0.0226);
    fk.pose.T[0] = (ccal_real)-1613.473;
    fk.pose.T[1] = (ccal_real)448.988;
    fk.pose.T[2] = (ccal_real)-1931.999;
    fk.fx = (ccal_real)4150.03;
    fk.rat = (ccal_real)0.94;
    fk.uc = (ccal_real)282.3459;
    fk.vc = (ccal_real)219.7091;
    assert_status(ccal_camera_from_fukada(&cam, &fk), CCAL_OK);
    for (i = 0; i < 3; i++) {
        xc[i] = (X[0] - (double)fk.pose.T[0]) * (double)fk.pose.R[3 * i] +
                (X[1] - (double)fk.pose.T[1]) * (double)fk.pose.R[3 * i + 1] +
                (X[2] - (double)fk.pose.T[2]) * (double)fk.pose.R[3 * i + 2];
        Xr[i] = (ccal_real)X[i];
    }
    assert_status(ccal_camera_project(&cam, Xr, uv, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv[0], 282.3459 + 4150.03 * xc[0] / xc[2], TOLK(10));
    assert_near_rel(uv[1], 219.7091 + 4150.03 / 0.94 * xc[1] / xc[2], TOLK(20));
    assert_status(ccal_camera_to_fukada(&back, &cam), CCAL_OK);
    for (i = 0; i < 3; i++) {
        assert_near_rel(back.pose.T[i], fk.pose.T[i], TOLK(10));
    }
    for (i = 0; i < 9; i++) {
        assert_near_rel(back.pose.R[i], fk.pose.R[i], TOLK(10));
    }
    assert_near_rel(back.fx, fk.fx, TOLK(5));
    assert_near_rel(back.rat, fk.rat, TOLK(5));
    fk.rat = 0;
    assert_status(ccal_camera_from_fukada(&cam, &fk), CCAL_E_INVALID);
    fk.rat = (ccal_real)0.94;
    fk.pose.R[0] = 2;
    assert_status(ccal_camera_from_fukada(&cam, &fk), CCAL_E_INVALID);
    assert_status(ccal_camera_to_fukada(&back, NULL), CCAL_E_INVALID);
}

static void test_nomura_adapter(void **state)
{
    /* U = C + F [X/Z, P Y/Z] with c = cRw w + T (eq 4-5), normalised;
     * pixels = half_width * U. */
    ccal_nomura_camera nc, back;
    ccal_camera cam;
    ccal_real R[9], w[3] = {(ccal_real)1.5, (ccal_real)-2.0, (ccal_real)0.0}, uv[2];
    double c[3];
    const double h = 256.0;
    int i;
    memset(&cam, 0, sizeof cam);
    (void)state;
    nc.Cu = (ccal_real)1.01; nc.Cv = (ccal_real)0.98; nc.F = (ccal_real)4.8; nc.P = (ccal_real)1.02;
    nc.T[0] = (ccal_real)0.2; nc.T[1] = (ccal_real)-0.1; nc.T[2] = (ccal_real)34.0;
    nc.phi = (ccal_real)0.01; nc.theta = (ccal_real)-0.02; nc.psi = (ccal_real)0.03;
    assert_status(ccal_camera_from_nomura(&cam, &nc, (ccal_real)h), CCAL_OK);
    ccal_nomura_rot(R, nc.phi, nc.theta, nc.psi);
    for (i = 0; i < 3; i++) {
        c[i] = (double)R[3 * i] * (double)w[0] + (double)R[3 * i + 1] * (double)w[1] +
               (double)R[3 * i + 2] * (double)w[2] + (double)nc.T[i];
    }
    assert_status(ccal_camera_project(&cam, w, uv, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel((double)uv[0] / h, 1.01 + 4.8 * c[0] / c[2], TOLK(5));
    assert_near_rel((double)uv[1] / h, 0.98 + 4.8 * 1.02 * c[1] / c[2], TOLK(5));
    assert_status(ccal_camera_to_nomura(&back, &cam, (ccal_real)h), CCAL_OK);
    assert_near_rel(back.F, nc.F, TOLK(5));
    assert_near_rel(back.Cu, nc.Cu, TOLK(5));
    assert_near_rel(back.Cv, nc.Cv, TOLK(5)); /* Cu != Cv: each from its own */
    assert_near_rel(back.P, nc.P, TOLK(5));
    assert_near_rel(back.T[0], nc.T[0], TOLK(5));
    assert_near_rel(back.T[1], nc.T[1], TOLK(5));
    assert_near_rel(back.phi, nc.phi, TOLK(5));
    assert_near_rel(back.theta, nc.theta, TOLK(5));
    assert_near_rel(back.psi, nc.psi, TOLK(5));
    assert_near_rel(back.T[2], nc.T[2], TOLK(5));
    assert_status(ccal_camera_from_nomura(&cam, &nc, 0), CCAL_E_INVALID);
    nc.F = -1;
    assert_status(ccal_camera_from_nomura(&cam, &nc, 1), CCAL_E_INVALID);
    assert_status(ccal_camera_to_nomura(NULL, &cam, 1), CCAL_E_INVALID);
}

static void test_to_kaneko_tolerance_edge(void **state)
{
    /* the principal point must sit within tol (1 + |c|) of the board centre
     * c (tol 1e-6, 1e-4 in float): at c = 0, 0.5 % inside and outside */
    ccal_kaneko_camera kc, back;
    ccal_camera cam;
    const double tol = TOL(1e-6, 1e-4); /* camera.c's own acceptance, per precision */
    memset(&cam, 0, sizeof cam);
    (void)state;
    kx_truth_camera(&kc, 0);
    assert_status(ccal_camera_from_kaneko(&cam, &kc, 0), CCAL_OK);
    cam.cu = (ccal_real)(0.995 * tol);
    assert_status(ccal_camera_to_kaneko(&back, &cam, 0), CCAL_OK);
    cam.cu = (ccal_real)(1.005 * tol);
    assert_status(ccal_camera_to_kaneko(&back, &cam, 0), CCAL_E_RANGE);
    cam.cu = 0;
    cam.cv = (ccal_real)(-1.005 * tol);
    assert_status(ccal_camera_to_kaneko(&back, &cam, 0), CCAL_E_RANGE);
}

/* a camera of each lens model: radtan, rational, fisheye */
static ccal_camera lens_camera(ccal_lens_model m)
{
    ccal_camera c = sample_camera();
    c.lens.model = m;
    if (m == CCAL_LENS_FISHEYE) {
        c.lens.k[0] = (ccal_real)0.08;
        c.lens.k[1] = (ccal_real)-0.02;
        c.lens.k[2] = (ccal_real)0.004;
        c.lens.k[3] = (ccal_real)-0.001;
    } else {
        c.lens.k[0] = (ccal_real)-0.28;
        c.lens.k[1] = (ccal_real)0.09;
        c.lens.k[2] = (ccal_real)0.0012;
        c.lens.k[3] = (ccal_real)-0.0007;
        c.lens.k[4] = (ccal_real)-0.015;
        if (m == CCAL_LENS_RATIONAL) {
            c.lens.k[5] = (ccal_real)0.1;
            c.lens.k[6] = (ccal_real)-0.02;
            c.lens.k[7] = (ccal_real)0.003;
        }
    }
    return c;
}

static void test_lens_camera_against_double_differences(void **state)
{
    /* every Jacobian of ccal_camera_project_full against central
     * differences of the test's own double projection (lens_ref.h), step
     * 1e-6 relative: the truncation h^2 |f'''| / 6 reaches 5e-8 relative
     * here, so the double bound is 1e-6; in float the analytic values carry a few roundings
     * per term with cancellation (60 EPS seen), bound 256 EPS */
    static const ccal_lens_model models[3] = {CCAL_LENS_RADTAN, CCAL_LENS_RATIONAL, CCAL_LENS_FISHEYE};
    test_rng rng = {7};
    double worst = 0;
    int m, trial, k, row;
    (void)state;
    for (m = 0; m < 3; m++) {
        for (trial = 0; trial < 50; trial++) {
            ccal_camera c = lens_camera(models[m]);
            ccal_camera_prep prep;
            ccal_real X[3], uv[2], Ji[8], Jp[12], Jx[6], Jd[2 * CCAL_LENS_NK];
            double Xd[3], ref[2];
            for (k = 0; k < 3; k++) {
                c.r[k] = (ccal_real)test_range(&rng, -1, 1);
                X[k] = (ccal_real)test_range(&rng, -1.5, 1.5);
                Xd[k] = (double)X[k];
            }
            assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
            if (ccal_camera_project_full(&prep, X, uv, Ji, Jp, Jx, Jd) == CCAL_E_RANGE) {
                continue; /* beyond the valid radius (checked below) */
            }
            ref_project(&c, Xd, ref);
            for (row = 0; row < 2; row++) {
                /* u = cu + f xd cancels: the scale is |cu| + |f xd| */
                assert_near(uv[row], ref[row], 64 * EPS * (1 + fabs((double)c.cu) + fabs((double)c.cv) +
                                                          fabs(ref[0]) + fabs(ref[1])));
            }
            /* the 10 camera parameters, the 8 coefficients, the 3 point coordinates */
            for (k = 0; k < 21; k++) {
                ccal_camera cp = c, cm = c;
                double Xp[3], Xm[3], up[2], um[2], h;
                memcpy(Xp, Xd, sizeof Xp);
                memcpy(Xm, Xd, sizeof Xm);
                if (k < 10) {
                    h = 1e-6 * (1 + fabs((double)*param(&c, k)));
                } else if (k < 18) {
                    if (k - 10 >= ccal_lens_ncoef(c.lens.model)) {
                        assert_near(Jd[k - 10], 0, 0);
                        assert_near(Jd[CCAL_LENS_NK + k - 10], 0, 0);
                        continue;
                    }
                    h = 1e-6;
                } else {
                    h = 1e-6 * (1 + fabs(Xd[k - 18]));
                }
                if (k < 18) {
                    /* perturb the camera's own (ccal_real) values and
                     * divide by the step actually taken */
                    ccal_real *qp = k < 10 ? param(&cp, k) : &cp.lens.k[k - 10];
                    ccal_real *qm = k < 10 ? param(&cm, k) : &cm.lens.k[k - 10];
                    *qp += (ccal_real)h;
                    *qm -= (ccal_real)h;
                    h = 0.5 * ((double)*qp - (double)*qm);
                } else {
                    Xp[k - 18] += h;
                    Xm[k - 18] -= h;
                }
                ref_project(&cp, Xp, up);
                ref_project(&cm, Xm, um);
                for (row = 0; row < 2; row++) {
                    const double fd = (up[row] - um[row]) / (2 * h);
                    const double an = k < 4 ? (double)Ji[4 * row + k]
                                    : k < 10 ? (double)Jp[6 * row + k - 4]
                                    : k < 18 ? (double)Jd[CCAL_LENS_NK * row + k - 10]
                                             : (double)Jx[3 * row + k - 18];
                    const double e = fabs(an - fd) / (1 + fabs(fd));
                    worst = fmax(worst, e);
                    /* double: the difference's own error EPS |uv| / h ~ 1e-7 (|uv| < 500,
                     * h = 1e-6); float: the float Jacobian's roundoff
                     * against the double difference */
                    assert_true(e < TOL(1e-6, 256 * EPS));
                }
            }
        }
    }
    print_message("lens cameras: worst Jacobian error %.2e relative\n", worst);
}

static void test_lens_camera_range_and_normalise(void **state)
{
    /* a point just inside and just outside the valid radius (radtan with
     * k1 = -0.5 only: r_valid = sqrt(2/3)); ccal_camera_normalise inverts
     * the projection; a pinhole's J_dist is zero */
    ccal_camera c = sample_camera();
    ccal_camera_prep prep;
    const double rv = sqrt(2.0 / 3.0);
    ccal_real X[3], uv[2], xn[2], Jd[2 * CCAL_LENS_NK];
    int it, k;
    (void)state;
    memset(c.r, 0, sizeof c.r);
    memset(c.t, 0, sizeof c.t);
    c.lens.model = CCAL_LENS_RADTAN;
    c.lens.k[0] = (ccal_real)-0.5;
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    X[0] = (ccal_real)(0.999 * rv * 2);
    X[1] = 0;
    X[2] = 2;
    assert_status(ccal_camera_project_full(&prep, X, uv, NULL, NULL, NULL, NULL), CCAL_OK);
    assert_status(ccal_camera_normalise(&prep, uv, xn, 50, &it), CCAL_OK);
    /* near the fold the map's slope 1 - 1.5 r^2 is 0.002: the inverse
     * amplifies the pixel's rounding by its reciprocal */
    assert_near(xn[0], 0.999 * rv, 16 * EPS * (1 + fabs((double)uv[0] / (double)c.f)) /
                                       (1 - 1.5 * 0.999 * 0.999 * rv * rv));
    assert_near_rel(xn[1], 0, TOLK(5));
    X[0] = (ccal_real)(1.001 * rv * 2);
    assert_status(ccal_camera_project_full(&prep, X, uv, NULL, NULL, NULL, NULL), CCAL_E_RANGE);
    /* a pixel beyond the image of the valid disc */
    uv[0] = c.cu + c.f * (ccal_real)0.6;
    uv[1] = c.cv;
    assert_status(ccal_camera_normalise(&prep, uv, xn, 50, &it), CCAL_E_RANGE);
    /* a lens the camera refuses */
    c.lens.k[6] = (ccal_real)0.1; /* k5 is the rational model's */
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_E_INVALID);
    c.lens.k[6] = 0;
    c.width = -1;
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_E_INVALID);
    /* the pinhole */
    c = sample_camera();
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    X[0] = (ccal_real)0.3;
    X[1] = (ccal_real)-0.2;
    X[2] = (ccal_real)1.0;
    memset(Jd, 0x55, sizeof Jd);
    assert_status(ccal_camera_project_full(&prep, X, uv, NULL, NULL, NULL, Jd), CCAL_OK);
    for (k = 0; k < 2 * CCAL_LENS_NK; k++) {
        assert_near(Jd[k], 0, 0);
    }
    assert_status(ccal_camera_normalise(&prep, uv, xn, 1, &it), CCAL_OK);
    assert_int_equal(it, 0);
}

static void test_adapters_refuse_a_lens(void **state)
{
    /* the papers' parameterisations have no lens: converting a camera with
     * one is RANGE, not a silently pinhole answer */
    ccal_camera c = sample_camera();
    ccal_fukada_camera fk;
    ccal_kaneko_camera kc;
    ccal_nomura_camera nc;
    (void)state;
    c.p = 1;
    c.cu = c.cv = (ccal_real)CCAL_KANEKO_BOARD_CENTRE;
    assert_status(ccal_camera_to_fukada(&fk, &c), CCAL_OK);
    assert_status(ccal_camera_to_kaneko(&kc, &c, (ccal_real)CCAL_KANEKO_BOARD_CENTRE), CCAL_OK);
    assert_status(ccal_camera_to_nomura(&nc, &c, 256), CCAL_OK);
    c.lens.model = CCAL_LENS_FISHEYE;
    c.lens.k[0] = (ccal_real)0.01;
    assert_status(ccal_camera_to_fukada(&fk, &c), CCAL_E_RANGE);
    assert_status(ccal_camera_to_kaneko(&kc, &c, (ccal_real)CCAL_KANEKO_BOARD_CENTRE), CCAL_E_RANGE);
    assert_status(ccal_camera_to_nomura(&nc, &c, 256), CCAL_E_RANGE);
}

static void test_prepare_reuses_the_valid_radius_only_for_the_same_lens(void **state)
{
    /* radtan with k1 only folds at r^2 = -1 / (3 k1): one prep re-prepared
     * with another lens (or from garbage) must search again */
    ccal_camera c = sample_camera();
    ccal_camera_prep prep;
    (void)state;
    memset(&prep, 0x55, sizeof prep);
    c.lens.model = CCAL_LENS_RADTAN;
    c.lens.k[0] = (ccal_real)-0.5;
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    assert_near(prep.r_valid2, 2.0 / 3.0, 16 * EPS);
    c.t[2] += 1; /* the pose changes, the lens does not */
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    assert_near(prep.r_valid2, 2.0 / 3.0, 16 * EPS);
    c.lens.k[0] = (ccal_real)-0.2;
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    assert_near(prep.r_valid2, 5.0 / 3.0, 16 * EPS);
    c.lens.model = CCAL_LENS_RATIONAL; /* same numbers, another model: the denominator 1 */
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    assert_near(prep.r_valid2, 5.0 / 3.0, 16 * EPS);
    c.lens.k[5] = (ccal_real)-1; /* now the denominator 1 - r^2 vanishes first */
    assert_status(ccal_camera_prepare(&prep, &c), CCAL_OK);
    assert_near(prep.r_valid2, 1, 16 * EPS);
}

/* The radtan model has a path of its own in ccal_camera_project_full (every
 * output at once); the rational model with k4 = k5 = k6 = 0 is the same map
 * through the general path. Both must give the same pixel and Jacobians
 * over random cameras and points, and the same statuses at the edges. */
/* a random pinhole camera looking along +z at points about 2 units away */
static void random_pinhole(ccal_camera *a, test_rng *rng)
{
    int i;
    memset(a, 0, sizeof *a);
    a->cu = (ccal_real)test_range(rng, 200, 400);
    a->cv = (ccal_real)test_range(rng, 150, 300);
    a->f = (ccal_real)test_range(rng, 300, 1500);
    a->p = (ccal_real)test_range(rng, 0.9, 1.1);
    for (i = 0; i < 3; i++) {
        a->r[i] = (ccal_real)test_range(rng, -0.5, 0.5);
        a->t[i] = (ccal_real)test_range(rng, -0.2, 0.2);
    }
    a->t[2] = (ccal_real)test_range(rng, 1, 3);
}

/* ccal_camera_project_n against ccal_camera_project_full point by point:
 * 300 random cameras of every model, 1 to 9 points each (odd counts leave a
 * lone last point), some behind, some beyond the valid radius, one
 * non-finite; every Jacobian, or some, or none. The same values bit for
 * bit (the lanes compute in the same order), the same statuses, the first
 * failure returned, and a failing point's neighbours written. */
static void test_project_n_matches_per_point(void **state)
{
    static const ccal_lens_model models[4] = {CCAL_LENS_RADTAN, CCAL_LENS_NONE, CCAL_LENS_RATIONAL,
                                              CCAL_LENS_FISHEYE};
    test_rng rng = {1234};
    int trial, nfail = 0;
    (void)state;
    for (trial = 0; trial < 300; trial++) {
        enum { NMAX = 9 };
        ccal_camera a;
        ccal_camera_prep pa;
        ccal_real X[3 * NMAX], uv[2 * NMAX], Ji[8 * NMAX], Jp[12 * NMAX], Jx[6 * NMAX];
        ccal_real Jd[2 * CCAL_LENS_NK * NMAX];
        ccal_status st[NMAX], ret, first = CCAL_OK;
        const int n = 1 + trial % NMAX, nul = trial % 16; /* bit j: Jacobian j NULL */
        int i, q;
        random_pinhole(&a, &rng);
        a.lens.model = models[(trial / NMAX) % 4];
        if (a.lens.model == CCAL_LENS_FISHEYE) {
            a.lens.k[0] = (ccal_real)test_range(&rng, -0.1, 0.1);
        } else if (a.lens.model != CCAL_LENS_NONE) {
            a.lens.k[0] = (ccal_real)test_range(&rng, -0.4, 0.2);
            a.lens.k[1] = (ccal_real)test_range(&rng, -0.1, 0.2);
            a.lens.k[2] = (ccal_real)test_range(&rng, -2e-3, 2e-3);
            a.lens.k[3] = (ccal_real)test_range(&rng, -2e-3, 2e-3);
        }
        assert_status(ccal_camera_prepare(&pa, &a), CCAL_OK);
        for (i = 0; i < 3 * n; i++) {
            X[i] = (ccal_real)test_range(&rng, -1.5, 1.5);
        }
        if (trial % 7 == 3) {
            X[3 * (n - 1) + 1] = (ccal_real)INFINITY;
        }
        memset(uv, 0, sizeof uv);
        ret = ccal_camera_project_n(&pa, X, n, uv, (nul & 1) ? NULL : Ji, (nul & 2) ? NULL : Jp,
                                    (nul & 4) ? NULL : Jx, (nul & 8) ? NULL : Jd, st);
        for (i = 0; i < n; i++) {
            ccal_real uv1[2], Ji1[8], Jp1[12], Jx1[6], Jd1[2 * CCAL_LENS_NK];
            const ccal_status s1 = ccal_camera_project_full(&pa, X + 3 * i, uv1, (nul & 1) ? NULL : Ji1,
                                                           (nul & 2) ? NULL : Jp1, (nul & 4) ? NULL : Jx1,
                                                           (nul & 8) ? NULL : Jd1);
            assert_status(st[i], s1);
            if (first == CCAL_OK) {
                first = s1;
            }
            if (s1 != CCAL_OK) {
                nfail++;
                continue;
            }
            assert_memory_equal(uv + 2 * i, uv1, sizeof uv1);
            if (!(nul & 1)) {
                assert_memory_equal(Ji + 8 * i, Ji1, sizeof Ji1);
            }
            if (!(nul & 2)) {
                assert_memory_equal(Jp + 12 * i, Jp1, sizeof Jp1);
            }
            if (!(nul & 4)) {
                assert_memory_equal(Jx + 6 * i, Jx1, sizeof Jx1);
            }
            if (!(nul & 8)) {
                for (q = 0; q < 2 * CCAL_LENS_NK; q++) {
                    assert_true(Jd[2 * CCAL_LENS_NK * i + q] == Jd1[q]);
                }
            }
        }
        assert_status(ret, first);
        /* the value alone */
        assert_status(ccal_camera_project_n(&pa, X, n, uv, NULL, NULL, NULL, NULL, NULL), first);
    }
    print_message("project_n: 300 batches, %d failing points\n", nfail);
    assert_true(nfail > 30);
    {
        ccal_camera_prep p0;
        ccal_camera c0;
        ccal_real X0[3] = {0, 0, 1}, uv0[2];
        memset(&c0, 0, sizeof c0);
        c0.f = 500;
        c0.p = 1;
        assert_status(ccal_camera_prepare(&p0, &c0), CCAL_OK);
        assert_status(ccal_camera_project_n(&p0, X0, 0, uv0, NULL, NULL, NULL, NULL, NULL), CCAL_OK);
        assert_status(ccal_camera_project_n(&p0, X0, -1, uv0, NULL, NULL, NULL, NULL, NULL), CCAL_E_INVALID);
        assert_status(ccal_camera_project_n(NULL, X0, 1, uv0, NULL, NULL, NULL, NULL, NULL), CCAL_E_INVALID);
        assert_status(ccal_camera_project_n(&p0, NULL, 1, uv0, NULL, NULL, NULL, NULL, NULL), CCAL_E_INVALID);
        assert_status(ccal_camera_project_n(&p0, X0, 1, NULL, NULL, NULL, NULL, NULL, NULL), CCAL_E_INVALID);
    }
}

/* ccal_camera_point_ (the triangulation's inline projection) is
 * ccal_camera_project_prepared with J_point alone: the same status, uv and
 * J_point bit for bit, for pinholes and lenses, with and without J_point,
 * for points in front, behind, at the lens centre and non-finite. */
static void test_point_path_equals_project(void **state)
{
    test_rng rng = {4321};
    int trial, nfail = 0, nok = 0;
    (void)state;
    for (trial = 0; trial < 400; trial++) {
        ccal_camera a;
        ccal_camera_prep pa;
        ccal_real X[3], uv[2] = {0, 0}, uv1[2] = {0, 0}, J[6] = {0}, J1[6] = {0};
        ccal_status s, s1;
        const int with_j = trial % 3 != 0;
        int i;
        random_pinhole(&a, &rng);
        if (trial % 4 == 1) {
            a.lens.model = CCAL_LENS_RADTAN;
            a.lens.k[0] = (ccal_real)test_range(&rng, -0.4, 0.2);
            a.lens.k[1] = (ccal_real)test_range(&rng, -0.1, 0.2);
        }
        assert_status(ccal_camera_prepare(&pa, &a), CCAL_OK);
        for (i = 0; i < 3; i++) {
            X[i] = (ccal_real)test_range(&rng, -1.5, 1.5);
        }
        if (trial % 11 == 5) { /* the lens centre -R^T t */
            for (i = 0; i < 3; i++) {
                X[i] = -(pa.R[i] * a.t[0] + pa.R[3 + i] * a.t[1] + pa.R[6 + i] * a.t[2]);
            }
        } else if (trial % 13 == 7) {
            X[trial % 3] = (ccal_real)NAN;
        }
        s = ccal_camera_point_(&pa, X, uv, with_j ? J : NULL);
        s1 = ccal_camera_project_prepared(&pa, X, uv1, NULL, NULL, with_j ? J1 : NULL);
        assert_status(s, s1);
        if (s != CCAL_OK) {
            nfail++;
            continue;
        }
        nok++;
        assert_memory_equal(uv, uv1, sizeof uv);
        assert_memory_equal(J, J1, sizeof J);
    }
    print_message("point path: %d projected, %d refused\n", nok, nfail);
    assert_true(nok > 200 && nfail > 40);
    {
        /* turned 45 degrees about y, f a twelfth of the largest real, the
         * camera-frame point (0.1, 0, 0.1): u, f/z x/z and every pose and
         * intrinsic column are finite (at most 0.83 of the largest), but
         * J_point's (f/z) (cos + sin) is 1.18 of it; both paths refuse it */
        ccal_camera a;
        ccal_camera_prep pa;
        ccal_real uv[2], J[6];
        const double th = 0.25 * PI_D;
        ccal_real X[3];
        memset(&a, 0, sizeof a);
#if CCAL_REAL_IS_FLOAT
        a.f = (ccal_real)(3.4028234663852886e38 / 12);
#else
        a.f = (ccal_real)(1.7976931348623157e308 / 12);
#endif
        a.p = 1;
        a.r[1] = (ccal_real)th;
        assert_status(ccal_camera_prepare(&pa, &a), CCAL_OK);
        /* camera frame (0.1, 0, 0.1) -> world R^T (0.1, 0, 0.1) */
        X[0] = (ccal_real)0.1 * (pa.R[0] + pa.R[6]);
        X[1] = (ccal_real)0.1 * (pa.R[1] + pa.R[7]);
        X[2] = (ccal_real)0.1 * (pa.R[2] + pa.R[8]);
        assert_status(ccal_camera_project_prepared(&pa, X, uv, NULL, NULL, NULL), CCAL_OK);
        {
            ccal_real Ji[8], Jp[12];
            assert_status(ccal_camera_project_prepared(&pa, X, uv, Ji, Jp, NULL), CCAL_OK);
        }
        assert_status(ccal_camera_point_(&pa, X, uv, NULL), CCAL_OK);
        assert_status(ccal_camera_project_prepared(&pa, X, uv, NULL, NULL, J), CCAL_E_RANGE);
        assert_status(ccal_camera_point_(&pa, X, uv, J), CCAL_E_RANGE);
    }
}

static void test_radtan_path_equals_the_general_one(void **state)
{
    test_rng rng = {99};
    ccal_camera a, b;
    ccal_camera_prep pa, pb;
    int trial, i, nbehind = 0, nrange = 0;
    (void)state;
    for (trial = 0; trial < 2000; trial++) {
        ccal_real X[3], uva[2], uvb[2], Ia[8], Ib[8], Pa[12], Pb[12], Xa[6], Xb[6];
        ccal_real Da[2 * CCAL_LENS_NK], Db[2 * CCAL_LENS_NK];
        ccal_status sa, sb;
        random_pinhole(&a, &rng);
        a.lens.model = CCAL_LENS_RADTAN;
        a.lens.k[0] = (ccal_real)test_range(&rng, -0.4, 0.2);
        a.lens.k[1] = (ccal_real)test_range(&rng, -0.1, 0.2);
        a.lens.k[2] = (ccal_real)test_range(&rng, -2e-3, 2e-3);
        a.lens.k[3] = (ccal_real)test_range(&rng, -2e-3, 2e-3);
        a.lens.k[4] = (ccal_real)test_range(&rng, -0.05, 0.05);
        b = a;
        b.lens.model = CCAL_LENS_RATIONAL;
        assert_status(ccal_camera_prepare(&pa, &a), CCAL_OK);
        assert_status(ccal_camera_prepare(&pb, &b), CCAL_OK);
        for (i = 0; i < 3; i++) {
            X[i] = (ccal_real)test_range(&rng, -1.5, 1.5); /* some beyond the valid radius or behind */
        }
        sa = ccal_camera_project_full(&pa, X, uva, Ia, Pa, Xa, Da);
        sb = ccal_camera_project_full(&pb, X, uvb, Ib, Pb, Xb, Db);
        assert_status(sa, sb);
        nbehind += sa == CCAL_E_BEHIND;
        nrange += sa == CCAL_E_RANGE;
        if (sa != CCAL_OK) {
            continue;
        }
        for (i = 0; i < 2; i++) {
            assert_near_rel(uva[i], uvb[i], TOLK(8));
        }
        for (i = 0; i < 8; i++) {
            assert_near_rel(Ia[i], Ib[i], TOLK(8));
        }
        for (i = 0; i < 12; i++) {
            assert_near_rel(Pa[i], Pb[i], TOLK(64) * (1 + fabs((double)uvb[0]) + fabs((double)uvb[1])));
        }
        for (i = 0; i < 6; i++) {
            assert_near_rel(Xa[i], Xb[i], TOLK(64) * (1 + fabs((double)uvb[0]) + fabs((double)uvb[1])));
        }
        for (i = 0; i < 2 * CCAL_LENS_NK; i++) {
            /* k4..k6 are the rational model's own columns: radtan has none */
            if (i % CCAL_LENS_NK < 5) {
                assert_near_rel(Da[i], Db[i], TOLK(16));
            } else {
                assert_true(Da[i] == 0);
            }
        }
        /* and without the Jacobians, or with one of them only: the same values */
        assert_status(ccal_camera_project_full(&pa, X, uvb, NULL, NULL, NULL, NULL), CCAL_OK);
        assert_true(uvb[0] == uva[0] && uvb[1] == uva[1]);
        assert_status(ccal_camera_project_full(&pa, X, uvb, NULL, Pb, NULL, NULL), CCAL_OK);
        assert_memory_equal(Pb, Pa, sizeof Pa);
        assert_status(ccal_camera_project_full(&pa, X, uvb, NULL, NULL, Xb, NULL), CCAL_OK);
        assert_memory_equal(Xb, Xa, sizeof Xa);
        assert_status(ccal_camera_project_full(&pa, X, uvb, NULL, NULL, NULL, Db), CCAL_OK);
        assert_memory_equal(Db, Da, sizeof Da);
    }
    print_message("2000 random radtan cameras: %d points behind, %d beyond the valid radius\n", nbehind, nrange);
    assert_true(nbehind > 0 && nrange > 0 && nbehind + nrange < 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_prepare_reuses_the_valid_radius_only_for_the_same_lens),
        cmocka_unit_test(test_radtan_path_equals_the_general_one),
        cmocka_unit_test(test_project_n_matches_per_point),
        cmocka_unit_test(test_point_path_equals_project),
        cmocka_unit_test(test_adapters_refuse_a_lens),
        cmocka_unit_test(test_lens_camera_range_and_normalise),
        cmocka_unit_test(test_lens_camera_against_double_differences),
        cmocka_unit_test(test_to_kaneko_tolerance_edge),
        cmocka_unit_test(test_jacobians_match_central_differences),
        cmocka_unit_test(test_projection_formula_and_behind),
        cmocka_unit_test(test_kaneko_table2_from_table1),
        cmocka_unit_test(test_kaneko_adapter_round_trip),
        cmocka_unit_test(test_fukada_adapter),
        cmocka_unit_test(test_nomura_adapter),
    };
    return cmocka_run_group_tests_name("camera", tests, NULL, NULL);
}
