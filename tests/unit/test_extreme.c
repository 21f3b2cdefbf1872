/* SPDX-License-Identifier: MIT */
/* Finite but extreme inputs: the largest and smallest magnitudes of the
 * real type, subnormals, zero baselines, identical observations, values at
 * the edge of a fixed-point range. The rule under test: a finite input that
 * would make a result non-finite or meaningless gives a status, never
 * CCAL_OK; a merely large or small but meaningful input still works. */
#include <float.h>
#include <string.h>

#include "test_util.h"
#include "ccal/ccal.h"
#include "kaneko_fixture.h"

#if CCAL_REAL_IS_FLOAT
#define BIG ((ccal_real)1e38)
#define TINY ((ccal_real)1e-38)
#define SUBN ((ccal_real)1e-44)
#else
#define BIG ((ccal_real)1e308)
#define TINY ((ccal_real)1e-308)
#define SUBN ((ccal_real)4.9e-324)
#endif
#define R_(x) ((ccal_real)(x))

static ccal_kaneko_ws kws;

static void test_rodrigues_extremes(void **state)
{
    ccal_real R[9], dR[27], r[3] = {BIG, 0, 0};
    int i;
    (void)state;
    assert_status(ccal_rodrigues(R, NULL, r), CCAL_E_INVALID);
    r[0] = R_(CCAL_ROTVEC_MAX) * R_(1.01);
    assert_status(ccal_rodrigues(R, dR, r), CCAL_E_INVALID);
    /* just inside the bound: still a rotation */
    r[0] = R_(CCAL_ROTVEC_MAX) * R_(0.99);
    assert_status(ccal_rodrigues(R, dR, r), CCAL_OK);
    for (i = 0; i < 27; i++) {
        assert_true(isfinite(dR[i]));
    }
    assert_near_rel(R[0], 1, TOLK(5));
    assert_near_rel(R[4] * R[4] + R[5] * R[5], 1, TOLK(5));
    /* a subnormal rotation vector is the identity */
    r[0] = SUBN;
    r[1] = -SUBN;
    r[2] = TINY;
    assert_status(ccal_rodrigues(R, dR, r), CCAL_OK);
    for (i = 0; i < 9; i++) {
        assert_near(R[i], i % 4 == 0 ? 1 : 0, 4 * (double)TINY); /* of the order of |r| */
    }
}

static void test_projection_near_the_camera_plane(void **state)
{
    ccal_camera c = {R_(320), R_(240), R_(500), R_(1), {R_(0.3), R_(-0.2), R_(0.1)},
                     {R_(0.1), R_(0.2), R_(3)}, {CCAL_LENS_NONE, {0}}, 0, 0};
    ccal_real R[9], T[3], X[3], uv[2], Ji[8], Jp[12], Jx[6];
    int i;
    (void)state;
    assert_status(ccal_rodrigues(R, NULL, c.r), CCAL_OK);
    for (i = 0; i < 3; i++) {
        T[i] = -(R[i] * c.t[0] + R[3 + i] * c.t[1] + R[6 + i] * c.t[2]); /* lens centre */
    }
    /* the lens centre itself: depth is rounding noise, not a direction */
    assert_status(ccal_camera_project(&c, T, uv, NULL, NULL, NULL), CCAL_E_BEHIND);
    assert_status(ccal_camera_project(&c, T, uv, Ji, Jp, Jx), CCAL_E_BEHIND);
    /* 1e-6 of the scene's size in front of it: resolvable, finite */
    for (i = 0; i < 3; i++) {
        X[i] = T[i] + R_(1e-3) * R[6 + i] + R_(1e-3) * R[i];
    }
    assert_status(ccal_camera_project(&c, X, uv, Ji, Jp, Jx), CCAL_OK);
    assert_near_rel(uv[0], 320 + 500, TOLK(20000));
    /* the identity camera: a point at depth 1e-300 (1e-38) with x = 1
     * projects to 1e302: overflow is a status */
    memset(&c, 0, sizeof c);
    c.f = R_(500);
    c.p = R_(1);
    X[0] = R_(1);
    X[1] = R_(1);
    X[2] = TINY * R_(100);
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_E_BEHIND);
    /* the same direction at a tiny scale is fine: only the ratio matters */
    X[0] = TINY * R_(1e3);
    X[1] = TINY * R_(1e3);
    X[2] = TINY * R_(2e3);
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv[0], 250, TOLK(5));
    /* and at a huge scale */
    X[0] = BIG / R_(1e3);
    X[1] = BIG / R_(1e3);
    X[2] = BIG / R_(5e2);
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv[1], 250, TOLK(5));
    /* a finite projection whose Jacobian overflows: u = f x/z = 1e200
     * (1e30), du/dr ~ u x/z. RANGE whichever Jacobian is asked for (they
     * are formed together), OK when none is */
    c.f = R_(1);
    X[0] = TOL(1e200, 1e30); /* finite, its square is not (in either precision) */
    X[1] = 0;
    X[2] = R_(1);
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, NULL), CCAL_OK);
    assert_near_rel(uv[0], X[0], TOLK(5));
    assert_status(ccal_camera_project(&c, X, uv, Ji, NULL, NULL), CCAL_E_RANGE);
    assert_status(ccal_camera_project(&c, X, uv, NULL, Jp, NULL), CCAL_E_RANGE);
    assert_status(ccal_camera_project(&c, X, uv, NULL, NULL, Jx), CCAL_E_RANGE);
}

static void test_stereo_and_plan_overflow(void **state)
{
    ccal_real Z = 0, X = 0, vz = 0, sx, sy, rat;
    ccal_twoplane tp;
    (void)state;
    /* zero baseline: no depth (was Z = 0 with CCAL_OK) */
    assert_status(ccal_stereo_depth(&Z, &X, &vz, NULL, NULL, R_(0), R_(0.1), R_(0.05), R_(1e-6),
                                    R_(1e-6)),
                  CCAL_E_DEGENERATE);
    /* nearly parallel lines: Z overflows */
    assert_status(ccal_stereo_depth(&Z, NULL, NULL, NULL, NULL, BIG, TINY * R_(2e10),
                                    TINY * R_(1e10), R_(0), R_(0)),
                  CCAL_E_RANGE);
    assert_status(ccal_stereo_depth(&Z, &X, &vz, NULL, NULL, R_(0.1), R_(0.1), R_(-0.1), R_(1e-6),
                                    R_(1e-6)),
                  CCAL_OK);
    assert_near_rel(Z, 0.5, TOLK(5));
    assert_true(vz > 0);
    assert_status(ccal_twoplane_make(&tp, BIG, R_(2), R_(1) / BIG * R_(1e3), 10), CCAL_E_RANGE);
    assert_status(ccal_twoplane_make(&tp, TINY, R_(2), BIG, 10), CCAL_E_RANGE); /* Tz -> 0 */
    assert_status(ccal_twoplane_make(&tp, R_(1), R_(2), R_(0.01), 0), CCAL_OK);
    assert_near_rel(tp.Tz, 50, TOLK(5));
    assert_status(ccal_rat_physical(&sx, &sy, &rat, BIG, TINY, TINY, BIG, 1, 1), CCAL_E_RANGE);
    assert_status(ccal_rat_physical(&sx, &sy, &rat, TINY, BIG, BIG, TINY, 1, 1), CCAL_E_RANGE);
    assert_status(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), R_(4.8), R_(52), R_(52), 640, 480),
                  CCAL_OK);
    assert_near_rel(rat, 1, TOLK(5));
}

static void test_covariance_inputs(void **state)
{
    ccal_real G[8], S[4], cov[16], tr;
    int i;
    (void)state;
    assert_status(ccal_visual_line_G(G, R_(1), R_(1), R_(1), R_(1), R_(10), R_(10), CCAL_VL_CPP),
                  CCAL_OK);
    memset(cov, 0, sizeof cov);
    for (i = 0; i < 4; i++) {
        cov[5 * i] = R_(1e-4);
    }
    assert_status(ccal_visual_line_cov(S, &tr, G, cov, 4), CCAL_OK);
    assert_true(S[0] > 0 && S[3] > 0);
    cov[5] = R_(-1e-4); /* a negative variance */
    assert_status(ccal_visual_line_cov(S, &tr, G, cov, 4), CCAL_E_INVALID);
    cov[5] = R_(1e-4);
    cov[1] = cov[4] = R_(2e-4); /* correlation 2 */
    assert_status(ccal_visual_line_cov(S, &tr, G, cov, 4), CCAL_E_INVALID);
    cov[1] = cov[4] = R_(0);
    cov[0] = BIG; /* S overflows */
    assert_status(ccal_visual_line_cov(S, &tr, G, cov, 4), CCAL_E_RANGE);
    {
        ccal_real SU[4] = {R_(-1), R_(0), R_(0), R_(1)};
        assert_status(ccal_visual_line_noncalib(S, R_(1), R_(1), SU), CCAL_E_INVALID);
    }
}

static void test_triangulate_camera_covariance(void **state)
{
    ccal_camera cams[2] = {{R_(320), R_(240), R_(500), R_(1), {0, 0, 0}, {R_(0.2), 0, R_(2)}, {CCAL_LENS_NONE, {0}}, 0, 0},
                           {R_(320), R_(240), R_(500), R_(1), {0, 0, 0}, {R_(-0.2), 0, R_(2)}, {CCAL_LENS_NONE, {0}}, 0, 0}};
    ccal_real X[3] = {R_(0.1), R_(0.05), R_(0.3)}, uv[4], Xe[3], cov[9], cc[400]; /* (20,20) */
    ccal_tri_result res;
    int i;
    (void)state;
    assert_status(ccal_camera_project(&cams[0], X, uv, NULL, NULL, NULL), CCAL_OK);
    assert_status(ccal_camera_project(&cams[1], X, uv + 2, NULL, NULL, NULL), CCAL_OK);
    memset(cc, 0, sizeof cc);
    for (i = 0; i < 20; i++) {
        cc[21 * i] = R_(1e-6);
    }
    assert_status(ccal_triangulate(Xe, cov, &res, cams, uv, 2, R_(0.5), cc, CCAL_CAM_NPARAM, 0), CCAL_OK);
    assert_true(cov[0] > 0 && cov[4] > 0 && cov[8] > 0);
    cc[21 * 13] = R_(-1e-6); /* camera 2's variance of p negative */
    assert_status(ccal_triangulate(Xe, cov, &res, cams, uv, 2, R_(0.5), cc, CCAL_CAM_NPARAM, 0), CCAL_E_INVALID);
}

static void test_kaneko_identical_observations(void **state)
{
    kx e;
    ccal_kaneko_result r;
    int i;
    (void)state;
    kx_init(&e, 0);
    for (i = 0; i < e.pb.nobs; i++) {
        e.obs[i].uv[0] = R_(100);
        e.obs[i].uv[1] = R_(100);
    }
    /* every point at one pixel: only a camera at infinity fits (was CCAL_OK
     * with the camera 9e9 m away); refused before iterating */
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &kws, NULL), CCAL_E_DEGENERATE);
    assert_int_equal(r.iterations, 0);
    /* one camera's observations on one pixel is enough to refuse */
    kx_init(&e, 0);
    for (i = 0; i < e.pb.nobs; i++) {
        if (e.obs[i].cam == 1) {
            e.obs[i].uv[0] = R_(100);
            e.obs[i].uv[1] = R_(100);
        }
    }
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &kws, NULL), CCAL_E_DEGENERATE);
    kx_init(&e, 0);
    assert_status(ccal_kaneko_estimate(&e.pb, &r, &kws, NULL), CCAL_OK);
}

static void test_wire_fixed_point_edges(void **state)
{
    int32_t q = 0;
    (void)state;
    /* rounds to 2^31: does not fit (was q = -2^31 with CCAL_OK) */
    assert_status(ccal_wire_from_px(&q, R_(2097151.9999)), CCAL_E_RANGE);
    assert_status(ccal_wire_from_px(&q, R_(-2097152.0)), CCAL_E_RANGE);
    assert_status(ccal_wire_from_px(&q, BIG), CCAL_E_RANGE);
#if !CCAL_REAL_IS_FLOAT
    assert_status(ccal_wire_from_px(&q, R_(2097151.999)), CCAL_OK);
    assert_int_equal(q, 2147483647);
    assert_status(ccal_wire_from_px(&q, R_(-2097151.9999)), CCAL_OK);
    assert_int_equal(q, INT32_MIN);
#else
    /* float has 24 bits: 2097151.75 is the largest representable below 2^21 - 1/2048 */
    assert_status(ccal_wire_from_px(&q, R_(2097151.75)), CCAL_OK);
    assert_int_equal(q, 2147483392);
#endif
    assert_status(ccal_wire_from_px(&q, SUBN), CCAL_OK);
    assert_int_equal(q, 0);
}

/* Frame 4 puts the world origin on the optical axis, so a pair through it
 * is singular in exact arithmetic; with the origin's image rounded (1e-9 px)
 * the solve is rounding noise and must be DEGENERATE, not an answer. */
static void test_twopoint_pair_through_the_origin(void **state)
{
    ccal_corner_setup s;
    ccal_corner_pair_t p;
    ccal_real X[9] = {0, 0, 0, R_(150), 0, 0, 0, R_(150), R_(100)}, uv[6], Rm[9], T[3];
    const ccal_real f = R_(1200), D = R_(2500);
    int i, k;
    (void)state;
    assert_status(ccal_fukada_rot(Rm, R_(0.3), R_(0.7), R_(0.1)), CCAL_OK);
    for (k = 0; k < 3; k++) {
        T[k] = -D * Rm[6 + k]; /* lens centre on the optical axis through the origin */
    }
    for (i = 0; i < 3; i++) {
        ccal_real d[3], xc[3];
        for (k = 0; k < 3; k++) {
            d[k] = X[3 * i + k] - T[k];
        }
        for (k = 0; k < 3; k++) {
            xc[k] = Rm[3 * k] * d[0] + Rm[3 * k + 1] * d[1] + Rm[3 * k + 2] * d[2];
        }
        uv[2 * i] = f * xc[0] / xc[2];
        uv[2 * i + 1] = f * xc[1] / xc[2];
    }
    uv[0] = R_(1e-9);
    uv[1] = R_(-1e-9);
    memset(&s, 0, sizeof s);
    s.n = 3;
    s.X = X;
    s.uv4 = uv;
    s.rat = R_(1);
    memcpy(s.R4w, Rm, sizeof Rm);
    s.method = CCAL_TWOPOINT_FULL;
    assert_status(ccal_corner_pair_solve(&p, &s, 0, 1, NULL), CCAL_E_DEGENERATE);
    assert_false(p.accepted);
    assert_status(ccal_corner_pair_solve(&p, &s, 1, 2, NULL), CCAL_OK);
    assert_near_rel(p.f4.f, f, TOLK(2000));
    {
        ccal_corner_screen_cfg cfg;
        memset(&cfg, 0, sizeof cfg);
        cfg.rcond_min = R_(-1);
        assert_status(ccal_corner_pair_solve(&p, &s, 1, 2, &cfg), CCAL_E_INVALID);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rodrigues_extremes),
        cmocka_unit_test(test_projection_near_the_camera_plane),
        cmocka_unit_test(test_stereo_and_plan_overflow),
        cmocka_unit_test(test_covariance_inputs),
        cmocka_unit_test(test_triangulate_camera_covariance),
        cmocka_unit_test(test_kaneko_identical_observations),
        cmocka_unit_test(test_wire_fixed_point_edges),
        cmocka_unit_test(test_twopoint_pair_through_the_origin),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
