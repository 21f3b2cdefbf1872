/* SPDX-License-Identifier: MIT */
/* Argument validation, function by function: from a call that succeeds,
 * one argument at a time is made invalid (a required pointer NULL, a count
 * or index out of its documented range, an unknown enumerator, a structure
 * field out of its domain), and the call must return CCAL_E_INVALID
 * (status.h); an optional output set to NULL must leave the call's status
 * and its other outputs unchanged. Non-finite reals are test_catalogue.c's. */
#include <string.h>

#include "test_util.h"
#include "ccal/ccal.h"
#include "fukada_fixture.h"
#include "kaneko_fixture.h"

#define R_(x) ((ccal_real)(x))
#define BAD(call) assert_status((call), CCAL_E_INVALID)
#define OK(call) assert_status((call), CCAL_OK)

static ccal_refine_ws rws;
static ccal_kaneko_ws kws;
static ccal_dlt_ws dws;
static ccal_detect_ws detws;

static const ccal_real ROT[9] = {R_(0.93575480327791882),  R_(-0.30293271340263711), R_(-0.18054007669439776),
                                 R_(0.28316496056507373),  R_(0.95058061790609139),  R_(-0.12733457491763028),
                                 R_(0.21019170595074288),  R_(0.06803131640494002),  R_(0.97529030895304569)};

static void camera_nominal(ccal_camera *c)
{
    memset(c, 0, sizeof *c);
    c->cu = R_(320);
    c->cv = R_(240);
    c->f = R_(500);
    c->p = R_(1.01);
    c->r[0] = R_(0.1);
    c->r[1] = R_(-0.2);
    c->r[2] = R_(0.05);
    c->t[0] = R_(0.1);
    c->t[1] = R_(0.2);
    c->t[2] = R_(3);
}

static void test_geom_arguments(void **state)
{
    ccal_real R[9], dR[27], r[3] = {R_(0.1), R_(-0.2), R_(0.3)}, a, b, c, x[3] = {1, 2, 3}, y[3], t[3] = {0};
    ccal_real Rbad[9];
    ccal_rigid T, T2;
    ccal_fukada_pose p, q;
    ccal_real f = R_(4000);
    (void)state;
    BAD(ccal_rot_x(NULL, 0));
    BAD(ccal_rot_y(NULL, 0));
    BAD(ccal_rot_z(NULL, 0));
    BAD(ccal_fukada_rot(NULL, 0, 0, 0));
    BAD(ccal_kaneko_rot(NULL, 0, 0, 0));
    BAD(ccal_nomura_rot(NULL, 0, 0, 0));
    OK(ccal_fukada_angles(&a, &b, &c, ROT));
    BAD(ccal_fukada_angles(NULL, &b, &c, ROT));
    BAD(ccal_fukada_angles(&a, NULL, &c, ROT));
    BAD(ccal_fukada_angles(&a, &b, NULL, ROT));
    BAD(ccal_fukada_angles(&a, &b, &c, NULL));
    OK(ccal_kaneko_angles(&a, &b, &c, ROT));
    BAD(ccal_kaneko_angles(NULL, &b, &c, ROT));
    BAD(ccal_kaneko_angles(&a, NULL, &c, ROT));
    BAD(ccal_kaneko_angles(&a, &b, NULL, ROT));
    BAD(ccal_kaneko_angles(&a, &b, &c, NULL));
    OK(ccal_nomura_angles(&a, &b, &c, ROT));
    BAD(ccal_nomura_angles(NULL, &b, &c, ROT));
    BAD(ccal_nomura_angles(&a, NULL, &c, ROT));
    BAD(ccal_nomura_angles(&a, &b, NULL, ROT));
    BAD(ccal_nomura_angles(&a, &b, &c, NULL));
    /* not a rotation: a scaled one */
    memcpy(Rbad, ROT, sizeof Rbad);
    Rbad[0] *= R_(1.01);
    BAD(ccal_fukada_angles(&a, &b, &c, Rbad));
    BAD(ccal_rodrigues_inv(r, Rbad));
    OK(ccal_rodrigues(R, dR, r));
    OK(ccal_rodrigues(R, NULL, r));
    BAD(ccal_rodrigues(NULL, dR, r));
    BAD(ccal_rodrigues(R, dR, NULL));
    BAD(ccal_rodrigues_inv(NULL, ROT));
    BAD(ccal_rodrigues_inv(r, NULL));

    memcpy(T.R, ROT, sizeof T.R);
    T.t[0] = 1;
    T.t[1] = 2;
    T.t[2] = 3;
    OK(ccal_rigid_compose(&T2, &T, &T));
    BAD(ccal_rigid_compose(NULL, &T, &T));
    BAD(ccal_rigid_compose(&T2, NULL, &T));
    BAD(ccal_rigid_compose(&T2, &T, NULL));
    OK(ccal_rigid_invert(&T2, &T));
    BAD(ccal_rigid_invert(NULL, &T));
    BAD(ccal_rigid_invert(&T2, NULL));
    OK(ccal_rigid_apply(y, &T, x));
    BAD(ccal_rigid_apply(NULL, &T, x));
    BAD(ccal_rigid_apply(y, NULL, x));
    BAD(ccal_rigid_apply(y, &T, NULL));
    OK(ccal_rigid_apply_dir(y, &T, x));
    BAD(ccal_rigid_apply_dir(NULL, &T, x));
    BAD(ccal_rigid_apply_dir(y, NULL, x));
    BAD(ccal_rigid_apply_dir(y, &T, NULL));
    T2 = T;
    T2.R[4] *= R_(1.01);
    BAD(ccal_rigid_apply(y, &T2, x));
    BAD(ccal_rigid_compose(&T, &T, &T2));

    memcpy(p.R, ROT, sizeof p.R);
    p.T[0] = -1600;
    p.T[1] = 450;
    p.T[2] = -1900;
    OK(ccal_fukada_pan(&q, &p, t, R_(0.01), R_(0.02)));
    BAD(ccal_fukada_pan(NULL, &p, t, 0, 0));
    BAD(ccal_fukada_pan(&q, NULL, t, 0, 0));
    BAD(ccal_fukada_pan(&q, &p, NULL, 0, 0));
    OK(ccal_fukada_zoom(&q, &p, R_(50), &f, t));
    OK(ccal_fukada_zoom(&q, &p, R_(50), NULL, NULL)); /* f and t_cam optional */
    BAD(ccal_fukada_zoom(NULL, &p, R_(50), NULL, NULL));
    BAD(ccal_fukada_zoom(&q, NULL, R_(50), NULL, NULL));
    OK(ccal_fukada_pose_to_rigid(&T, &p));
    BAD(ccal_fukada_pose_to_rigid(NULL, &p));
    BAD(ccal_fukada_pose_to_rigid(&T, NULL));
    OK(ccal_fukada_pose_from_rigid(&q, &T));
    BAD(ccal_fukada_pose_from_rigid(NULL, &T));
    BAD(ccal_fukada_pose_from_rigid(&q, NULL));
    p.R[8] = -p.R[8]; /* a reflection is not a pose */
    BAD(ccal_fukada_pose_to_rigid(&T, &p));
    BAD(ccal_fukada_pan(&q, &p, t, 0, 0));
}

static void test_camera_arguments(void **state)
{
    ccal_camera c, c2;
    ccal_camera_prep prep;
    ccal_real X[3] = {R_(0.3), R_(-0.2), 1}, uv[2], uv2[2], xn[2], Ji[8], Jp[12], Jx[6], Jd[2 * CCAL_LENS_NK];
    ccal_fukada_camera fk;
    ccal_kaneko_camera kc;
    ccal_nomura_camera nc;
    int it;
    (void)state;
    camera_nominal(&c);
    BAD(ccal_camera_prepare(NULL, &c));
    BAD(ccal_camera_prepare(&prep, NULL));
    c2 = c;
    c2.width = -1;
    BAD(ccal_camera_prepare(&prep, &c2));
    c2 = c;
    c2.height = -1;
    BAD(ccal_camera_prepare(&prep, &c2));
    c2 = c;
    c2.f = 0;
    BAD(ccal_camera_prepare(&prep, &c2));
    c2 = c;
    c2.p = R_(-1);
    BAD(ccal_camera_prepare(&prep, &c2));
    c2 = c;
    c2.lens.model = (ccal_lens_model)99;
    BAD(ccal_camera_prepare(&prep, &c2));
    c2 = c;
    c2.lens.k[0] = R_(0.1); /* a coefficient the pinhole does not have */
    BAD(ccal_camera_prepare(&prep, &c2));
    c2 = c;
    c2.lens.model = CCAL_LENS_FISHEYE;
    c2.lens.k[4] = R_(0.1); /* k3 of radtan, not a fisheye coefficient */
    BAD(ccal_camera_prepare(&prep, &c2));

    OK(ccal_camera_prepare(&prep, &c));
    OK(ccal_camera_project_prepared(&prep, X, uv, Ji, Jp, Jx));
    OK(ccal_camera_project_prepared(&prep, X, uv2, NULL, NULL, NULL));
    assert_true(uv2[0] == uv[0] && uv2[1] == uv[1]);
    BAD(ccal_camera_project_prepared(NULL, X, uv, NULL, NULL, NULL));
    BAD(ccal_camera_project_prepared(&prep, NULL, uv, NULL, NULL, NULL));
    BAD(ccal_camera_project_prepared(&prep, X, NULL, NULL, NULL, NULL));
    OK(ccal_camera_project_full(&prep, X, uv2, Ji, Jp, Jx, Jd));
    assert_true(uv2[0] == uv[0] && uv2[1] == uv[1]);
    OK(ccal_camera_project_full(&prep, X, uv2, NULL, NULL, NULL, NULL));
    BAD(ccal_camera_project_full(NULL, X, uv, NULL, NULL, NULL, NULL));
    BAD(ccal_camera_project_full(&prep, NULL, uv, NULL, NULL, NULL, NULL));
    BAD(ccal_camera_project_full(&prep, X, NULL, NULL, NULL, NULL, NULL));
    {
        ccal_status st1;
        OK(ccal_camera_project_n(&prep, X, 1, uv2, Ji, Jp, Jx, Jd, &st1));
        assert_true(uv2[0] == uv[0] && uv2[1] == uv[1] && st1 == CCAL_OK);
        OK(ccal_camera_project_n(&prep, X, 1, uv2, NULL, NULL, NULL, NULL, NULL));
        OK(ccal_camera_project_n(&prep, X, 0, uv2, NULL, NULL, NULL, NULL, NULL));
        BAD(ccal_camera_project_n(NULL, X, 1, uv2, NULL, NULL, NULL, NULL, NULL));
        BAD(ccal_camera_project_n(&prep, NULL, 1, uv2, NULL, NULL, NULL, NULL, NULL));
        BAD(ccal_camera_project_n(&prep, X, 1, NULL, NULL, NULL, NULL, NULL, NULL));
        BAD(ccal_camera_project_n(&prep, X, -1, uv2, NULL, NULL, NULL, NULL, NULL));
    }
    OK(ccal_camera_project(&c, X, uv2, NULL, NULL, NULL));
    BAD(ccal_camera_project(NULL, X, uv, NULL, NULL, NULL));
    BAD(ccal_camera_project(&c, NULL, uv, NULL, NULL, NULL));
    BAD(ccal_camera_project(&c, X, NULL, NULL, NULL, NULL));
    OK(ccal_camera_normalise(&prep, uv, xn, 20, &it));
    OK(ccal_camera_normalise(&prep, uv, xn, 20, NULL));
    BAD(ccal_camera_normalise(NULL, uv, xn, 20, &it));
    BAD(ccal_camera_normalise(&prep, NULL, xn, 20, &it));
    BAD(ccal_camera_normalise(&prep, uv, NULL, 20, &it));
    BAD(ccal_camera_normalise(&prep, uv, xn, 0, &it));

    OK(ccal_camera_to_fukada(&fk, &c));
    BAD(ccal_camera_to_fukada(NULL, &c));
    BAD(ccal_camera_to_fukada(&fk, NULL));
    OK(ccal_camera_from_fukada(&c2, &fk));
    BAD(ccal_camera_from_fukada(NULL, &fk));
    BAD(ccal_camera_from_fukada(&c2, NULL));
    fk.fx = 0;
    BAD(ccal_camera_from_fukada(&c2, &fk));
    OK(ccal_camera_to_fukada(&fk, &c));
    fk.rat = R_(-1);
    BAD(ccal_camera_from_fukada(&c2, &fk));
    OK(ccal_camera_to_fukada(&fk, &c));
    fk.pose.R[0] *= R_(1.01);
    BAD(ccal_camera_from_fukada(&c2, &fk));

    c.cu = c.cv = R_(255.5);
    c.p = 1;
    OK(ccal_camera_to_kaneko(&kc, &c, R_(255.5)));
    BAD(ccal_camera_to_kaneko(NULL, &c, R_(255.5)));
    BAD(ccal_camera_to_kaneko(&kc, NULL, R_(255.5)));
    OK(ccal_camera_from_kaneko(&c2, &kc, R_(255.5)));
    BAD(ccal_camera_from_kaneko(NULL, &kc, R_(255.5)));
    BAD(ccal_camera_from_kaneko(&c2, NULL, R_(255.5)));
    kc.B = 0;
    BAD(ccal_camera_from_kaneko(&c2, &kc, R_(255.5)));
    OK(ccal_camera_to_nomura(&nc, &c, R_(320)));
    BAD(ccal_camera_to_nomura(NULL, &c, R_(320)));
    BAD(ccal_camera_to_nomura(&nc, NULL, R_(320)));
    BAD(ccal_camera_to_nomura(&nc, &c, 0));
    OK(ccal_camera_from_nomura(&c2, &nc, R_(320)));
    BAD(ccal_camera_from_nomura(NULL, &nc, R_(320)));
    BAD(ccal_camera_from_nomura(&c2, NULL, R_(320)));
    BAD(ccal_camera_from_nomura(&c2, &nc, R_(-320)));
    nc.F = 0;
    BAD(ccal_camera_from_nomura(&c2, &nc, R_(320)));
    OK(ccal_camera_to_nomura(&nc, &c, R_(320)));
    nc.P = 0;
    BAD(ccal_camera_from_nomura(&c2, &nc, R_(320)));
}

static void test_lens_arguments(void **state)
{
    ccal_lens L;
    ccal_real rv, x[2] = {R_(0.3), R_(-0.2)}, xd[2], xn[2], Jx[4], Jk[2 * CCAL_LENS_NK];
    int it;
    (void)state;
    memset(&L, 0, sizeof L);
    L.model = CCAL_LENS_RADTAN;
    L.k[0] = R_(-0.25);
    L.k[1] = R_(0.08);
    assert_int_equal(ccal_lens_ncoef(CCAL_LENS_NONE), 0);
    assert_int_equal(ccal_lens_ncoef(CCAL_LENS_RADTAN), 5);
    assert_int_equal(ccal_lens_ncoef(CCAL_LENS_RATIONAL), 8);
    assert_int_equal(ccal_lens_ncoef(CCAL_LENS_FISHEYE), 4);
    assert_int_equal(ccal_lens_ncoef((ccal_lens_model)99), -1);
    OK(ccal_lens_check(&L, &rv));
    OK(ccal_lens_check(&L, NULL));
    BAD(ccal_lens_check(NULL, &rv));
    OK(ccal_lens_distort(&L, x, xd, Jx, Jk));
    OK(ccal_lens_distort(&L, x, xd, NULL, NULL));
    BAD(ccal_lens_distort(NULL, x, xd, NULL, NULL));
    BAD(ccal_lens_distort(&L, NULL, xd, NULL, NULL));
    BAD(ccal_lens_distort(&L, x, NULL, NULL, NULL));
    OK(ccal_lens_undistort(&L, rv, xd, xn, 20, &it));
    OK(ccal_lens_undistort(&L, rv, xd, xn, 20, NULL));
    BAD(ccal_lens_undistort(NULL, rv, xd, xn, 20, &it));
    BAD(ccal_lens_undistort(&L, rv, NULL, xn, 20, &it));
    BAD(ccal_lens_undistort(&L, rv, xd, NULL, 20, &it));
    BAD(ccal_lens_undistort(&L, rv, xd, xn, 0, &it));
    BAD(ccal_lens_undistort(&L, R_(-1), xd, xn, 20, &it));
    L.model = (ccal_lens_model)99;
    BAD(ccal_lens_check(&L, &rv));
    BAD(ccal_lens_distort(&L, x, xd, NULL, NULL));
}

static void test_intrinsic_arguments(void **state)
{
    static const ccal_real uv[12] = {10, 10, 20, 20, 30, 30, -10, 10, -20, 20, -30, 30};
    static const int counts[2] = {3, 3};
    int bad_counts[2] = {3, 1};
    ccal_real pt[2], dir[2], rms, centre[2], rat, fx, fy, sx, sy;
    const ccal_real p[2] = {0, 0}, q[2] = {100, 95};
    const ccal_real p1[2] = {-50, -40}, q1[2] = {50, 40}, p2[2] = {-60, -48}, q2[2] = {60, 48};
    (void)state;
    OK(ccal_line_fit(pt, dir, &rms, uv, 3));
    OK(ccal_line_fit(pt, dir, NULL, uv, 3));
    BAD(ccal_line_fit(NULL, dir, &rms, uv, 3));
    BAD(ccal_line_fit(pt, NULL, &rms, uv, 3));
    BAD(ccal_line_fit(pt, dir, &rms, NULL, 3));
    BAD(ccal_line_fit(pt, dir, &rms, uv, 1));
    OK(ccal_image_centre(centre, &rms, uv, counts, 2));
    OK(ccal_image_centre(centre, NULL, uv, counts, 2));
    BAD(ccal_image_centre(NULL, &rms, uv, counts, 2));
    BAD(ccal_image_centre(centre, &rms, NULL, counts, 2));
    BAD(ccal_image_centre(centre, &rms, uv, NULL, 2));
    BAD(ccal_image_centre(centre, &rms, uv, counts, 1));
    BAD(ccal_image_centre(centre, &rms, uv, bad_counts, 2));
    OK(ccal_rat_single(&rat, p, q, 10, 10));
    BAD(ccal_rat_single(NULL, p, q, 10, 10));
    BAD(ccal_rat_single(&rat, NULL, q, 10, 10));
    BAD(ccal_rat_single(&rat, p, NULL, 10, 10));
    OK(ccal_f_two_images(&fx, &fy, p1, q1, p2, q2, 10, 8, 100));
    OK(ccal_f_two_images(&fx, NULL, p1, q1, p2, q2, 10, 8, 100));
    OK(ccal_f_two_images(NULL, &fy, p1, q1, p2, q2, 10, 8, 100));
    BAD(ccal_f_two_images(&fx, &fy, NULL, q1, p2, q2, 10, 8, 100));
    BAD(ccal_f_two_images(&fx, &fy, p1, NULL, p2, q2, 10, 8, 100));
    BAD(ccal_f_two_images(&fx, &fy, p1, q1, NULL, q2, 10, 8, 100));
    BAD(ccal_f_two_images(&fx, &fy, p1, q1, p2, NULL, 10, 8, 100));
    OK(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), R_(4.8), 52, 52, 640, 480));
    OK(ccal_rat_physical(NULL, NULL, &rat, R_(6.4), R_(4.8), 52, 52, 640, 480));
    OK(ccal_rat_physical(&sx, NULL, NULL, R_(6.4), R_(4.8), 52, 52, 640, 480));
    OK(ccal_rat_physical(NULL, NULL, NULL, R_(6.4), R_(4.8), 52, 52, 640, 480)); /* "any output may be NULL" */
    BAD(ccal_rat_physical(&sx, &sy, &rat, 0, R_(4.8), 52, 52, 640, 480));
    BAD(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), 0, 52, 52, 640, 480));
    BAD(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), R_(4.8), 0, 52, 640, 480));
    BAD(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), R_(4.8), 52, 0, 640, 480));
    BAD(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), R_(4.8), 52, 52, 0, 480));
    BAD(ccal_rat_physical(&sx, &sy, &rat, R_(6.4), R_(4.8), 52, 52, 640, 0));
}

static void test_corner_arguments(void **state)
{
    static const ccal_real pts[6] = {1, R_(0.1), 2, R_(0.2), 3, R_(0.31)};
    static const ccal_real dirs[6] = {R_(0.99), R_(0.12), R_(0.02), R_(0.99), R_(-0.97), R_(0.23)};
    static const ccal_real corner[2] = {5, 3};
    static const ccal_real tpsi[6] = {R_(-81.430625686024101), R_(109.17793343464449), R_(-0.087266462599716474),
                                      R_(212.06311205399524),  R_(109.31689080662362), R_(-0.20943951023931956)};
    static const ccal_real tphi[4] = {R_(3441.0000000003197), R_(0.069813170079773182), R_(344.93668566922042),
                                      R_(0.15707963267948966)};
    ccal_real dir[2], R1w[9], psi, phi;
    ccal_corner_rotation_t rot;
    ccal_corner_psi_t ps;
    ccal_corner_phi_t ph;
    (void)state;
    OK(ccal_corner_edge_direction(dir, pts, 3));
    BAD(ccal_corner_edge_direction(NULL, pts, 3));
    BAD(ccal_corner_edge_direction(dir, NULL, 3));
    OK(ccal_corner_edge_direction(dir, pts, 1));
    BAD(ccal_corner_edge_direction(dir, pts, 0));
    OK(ccal_corner_rotation(&rot, dirs));
    BAD(ccal_corner_rotation(NULL, dirs));
    BAD(ccal_corner_rotation(&rot, NULL));
    OK(ccal_corner_rotation_known_f(&rot, corner, dirs, 4000));
    BAD(ccal_corner_rotation_known_f(NULL, corner, dirs, 4000));
    BAD(ccal_corner_rotation_known_f(&rot, NULL, dirs, 4000));
    BAD(ccal_corner_rotation_known_f(&rot, corner, NULL, 4000));
    BAD(ccal_corner_rotation_known_f(&rot, corner, dirs, 0));
    OK(ccal_corner_r1w(R1w, ROT, R_(0.1), R_(0.05), R_(0.02), R_(0.01)));
    BAD(ccal_corner_r1w(NULL, ROT, 0, 0, 0, 0));
    BAD(ccal_corner_r1w(R1w, NULL, 0, 0, 0, 0));
    OK(ccal_corner_psi_from_trials(&ps, R_(-81.430625686024101), R_(109.17793343464449), tpsi));
    BAD(ccal_corner_psi_from_trials(NULL, R_(-81.43), R_(109.18), tpsi));
    BAD(ccal_corner_psi_from_trials(&ps, R_(-81.43), R_(109.18), NULL));
    OK(ccal_corner_phi_from_trials(&ph, R_(109.13504866183997), R_(3441.0000000003197), tphi));
    BAD(ccal_corner_phi_from_trials(NULL, R_(109.14), R_(3441), tphi));
    BAD(ccal_corner_phi_from_trials(&ph, R_(109.14), R_(3441), NULL));
    OK(ccal_corner_psi_phi_known_f(&psi, &phi, -90, 110, 4000));
    BAD(ccal_corner_psi_phi_known_f(&psi, NULL, -90, 110, 4000));
    BAD(ccal_corner_psi_phi_known_f(NULL, &phi, -90, 110, 4000));
    BAD(ccal_corner_psi_phi_known_f(&psi, &phi, -90, 110, 0));
}

static void setup_exp1(ccal_corner_setup *s, fk_exp *e)
{
    ccal_real d[6];
    ccal_corner_rotation_t r;
    fk_exp_init(e, 1);
    fk_axis_dirs(d, e);
    OK(ccal_corner_rotation(&r, d));
    fk_setup(s, e, r.R);
}

static void test_twopoint_arguments(void **state)
{
    static const int cand[9] = {1, 2, 3, 7, 10, 11, 13, 14, 16}; /* §7's points, 0-based */
    static fk_exp e;
    ccal_corner_setup s, s2;
    ccal_corner_pair_t pairs[36], p;
    ccal_corner_screen_cfg cfg;
    ccal_corner_summary_t sum;
    ccal_corner_refined_t ref;
    ccal_fukada_frame4_t f4, f4b;
    ccal_fukada_frame3_t f3;
    ccal_fukada_pose p2, p1, pose3;
    ccal_real t3[3] = {10, 20, 30};
    ccal_real f2, f1, c4[44], d4[44], c3[44], d3[44];
    int np, best, bad_cand[9];
    (void)state;
    setup_exp1(&s, &e);
    OK(ccal_twopoint_frame4(&f4, s.R4w, s.X + 3 * 13, s.uv4 + 2 * 13, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame4(NULL, s.R4w, s.X, s.uv4, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame4(&f4b, NULL, s.X, s.uv4, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame4(&f4b, s.R4w, NULL, s.uv4, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame4(&f4b, s.R4w, s.X, NULL, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame4(&f4b, s.R4w, s.X, s.uv4, (ccal_twopoint_method)7));
    OK(ccal_twopoint_frame3(&f3, &f4, s.R4w, s.psi, s.phi, s.X + 3 * 13, s.uv3 + 2 * 13, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame3(NULL, &f4, s.R4w, s.psi, s.phi, s.X, s.uv3, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame3(&f3, NULL, s.R4w, s.psi, s.phi, s.X, s.uv3, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame3(&f3, &f4, NULL, s.psi, s.phi, s.X, s.uv3, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame3(&f3, &f4, s.R4w, s.psi, s.phi, NULL, s.uv3, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame3(&f3, &f4, s.R4w, s.psi, s.phi, s.X, NULL, CCAL_TWOPOINT_FULL));
    BAD(ccal_twopoint_frame3(&f3, &f4, s.R4w, s.psi, s.phi, s.X, s.uv3, (ccal_twopoint_method)7));
    f4b = f4;
    f4b.f = 0;
    BAD(ccal_twopoint_frame3(&f3, &f4b, s.R4w, s.psi, s.phi, s.X, s.uv3, CCAL_TWOPOINT_FULL));

    memcpy(pose3.R, ROT, sizeof pose3.R);
    pose3.T[0] = -1600;
    pose3.T[1] = 450;
    pose3.T[2] = -1900;
    OK(ccal_twopoint_back(&p2, &f2, &p1, &f1, &pose3, t3, 4000, 50, R_(0.01), R_(0.02)));
    OK(ccal_twopoint_back(NULL, NULL, &p1, NULL, &pose3, t3, 4000, 50, R_(0.01), R_(0.02)));
    OK(ccal_twopoint_back(&p2, &f2, NULL, &f1, &pose3, t3, 4000, 50, R_(0.01), R_(0.02)));
    BAD(ccal_twopoint_back(&p2, &f2, &p1, &f1, NULL, t3, 4000, 50, 0, 0));
    BAD(ccal_twopoint_back(&p2, &f2, &p1, &f1, &pose3, NULL, 4000, 50, 0, 0));
    pose3.R[0] *= R_(1.01);
    BAD(ccal_twopoint_back(&p2, &f2, &p1, &f1, &pose3, t3, 4000, 50, 0, 0));

    BAD(ccal_corner_pair_solve(NULL, &s, 13, 16, NULL));
    BAD(ccal_corner_pair_solve(&p, NULL, 13, 16, NULL));
    BAD(ccal_corner_pair_solve(&p, &s, -1, 16, NULL));
    BAD(ccal_corner_pair_solve(&p, &s, 13, -1, NULL));
    BAD(ccal_corner_pair_solve(&p, &s, 22, 16, NULL));
    BAD(ccal_corner_pair_solve(&p, &s, 13, 22, NULL));
    BAD(ccal_corner_pair_solve(&p, &s, 13, 13, NULL));
    memset(&cfg, 0, sizeof cfg);
    cfg.fratio_max = R_(-1);
    BAD(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg));
    memset(&cfg, 0, sizeof cfg);
    cfg.t_min_mm = R_(-1);
    BAD(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg));
    memset(&cfg, 0, sizeof cfg);
    cfg.t_min_count = 3; /* all three components: the largest count there is */
    OK(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg));
    cfg.t_min_count = 4;
    BAD(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg));
    cfg.t_min_count = -1;
    BAD(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg));
    memset(&cfg, 0, sizeof cfg);
    cfg.rcond_min = R_(-1);
    BAD(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg));
    /* each field of the set-up out of its domain */
    s2 = s;
    s2.n = 1;
    BAD(ccal_corner_pair_solve(&p, &s2, 0, 1, NULL));
    s2 = s;
    s2.n = CCAL_MAX_POINTS + 1;
    BAD(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));
    s2 = s;
    s2.X = NULL;
    BAD(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));
    s2 = s;
    s2.uv4 = NULL;
    BAD(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));
    s2 = s;
    s2.rat = 0;
    BAD(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));
    s2 = s;
    s2.R4w[0] *= R_(1.01);
    BAD(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));
    s2 = s;
    s2.method = (ccal_twopoint_method)7;
    BAD(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));
    s2 = s;
    s2.method = CCAL_TWOPOINT_RADIAL;
    OK(ccal_corner_pair_solve(&p, &s2, 13, 16, NULL));

    OK(ccal_corner_pair_solve(&p, &s, 13, 16, NULL));
    OK(ccal_corner_reproject(c4, d4, c3, d3, &s, &p));
    OK(ccal_corner_reproject(NULL, d4, NULL, NULL, &s, &p)); /* every output optional */
    BAD(ccal_corner_reproject(c4, d4, c3, d3, NULL, &p));
    BAD(ccal_corner_reproject(c4, d4, c3, d3, &s, NULL));
    s2 = s;
    s2.uv3 = NULL; /* image-3 outputs asked for without image 3 */
    BAD(ccal_corner_reproject(c4, d4, c3, d3, &s2, &p));

    OK(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, NULL));
    BAD(ccal_corner_screen(NULL, 36, &np, &best, &s, cand, 9, NULL));
    BAD(ccal_corner_screen(pairs, 36, NULL, &best, &s, cand, 9, NULL));
    BAD(ccal_corner_screen(pairs, 36, &np, NULL, &s, cand, 9, NULL));
    BAD(ccal_corner_screen(pairs, 36, &np, &best, NULL, cand, 9, NULL));
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, NULL, 9, NULL));
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 1, NULL));
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 23, NULL));
    memcpy(bad_cand, cand, sizeof bad_cand);
    bad_cand[8] = 22;
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, bad_cand, 9, NULL));
    bad_cand[8] = -1;
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, bad_cand, 9, NULL));
    /* the settings, checked once for all pairs */
    memset(&cfg, 0, sizeof cfg);
    cfg.t_min_count = -1;
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, &cfg));
    memset(&cfg, 0, sizeof cfg);
    cfg.rcond_min = R_(1);
    BAD(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, &cfg));

    OK(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, NULL));
    OK(ccal_corner_summarise(&sum, pairs, np));
    BAD(ccal_corner_summarise(NULL, pairs, np));
    BAD(ccal_corner_summarise(&sum, NULL, np));
    BAD(ccal_corner_summarise(&sum, pairs, -1));

    OK(ccal_corner_refine(&ref, &rws, &s, &pairs[best], 4, NULL));
    BAD(ccal_corner_refine(NULL, &rws, &s, &pairs[best], 4, NULL));
    BAD(ccal_corner_refine(&ref, NULL, &s, &pairs[best], 4, NULL));
    BAD(ccal_corner_refine(&ref, &rws, NULL, &pairs[best], 4, NULL));
    BAD(ccal_corner_refine(&ref, &rws, &s, NULL, 4, NULL));
    BAD(ccal_corner_refine(&ref, &rws, &s, &pairs[best], 5, NULL));
    s2 = s;
    s2.uv3 = NULL;
    BAD(ccal_corner_refine(&ref, &rws, &s2, &pairs[best], 3, NULL));
    p = pairs[best];
    p.status = CCAL_E_DEGENERATE; /* a pair that did not solve */
    BAD(ccal_corner_refine(&ref, &rws, &s, &p, 4, NULL));
    BAD(ccal_corner_reproject(c4, d4, c3, d3, &s, &p));
}

static void test_refine_arguments(void **state)
{
    ccal_camera c, c2;
    ccal_refine_result res;
    ccal_refine_cfg cfg;
    ccal_real X[3 * 8], uv[2 * 8], w[3 * 8], cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM], covT[9], scale;
    int i;
    (void)state;
    camera_nominal(&c);
    for (i = 0; i < 8; i++) {
        X[3 * i] = R_(0.2) * (ccal_real)(i % 3) - R_(0.2);
        X[3 * i + 1] = R_(0.15) * (ccal_real)(i / 3) - R_(0.15);
        X[3 * i + 2] = R_(0.1) * (ccal_real)(i % 2);
        OK(ccal_camera_project(&c, X + 3 * i, uv + 2 * i, NULL, NULL, NULL));
        w[3 * i] = 1;
        w[3 * i + 1] = 0;
        w[3 * i + 2] = 1;
    }
    c2 = c;
    OK(ccal_refine(&c2, &res, &rws, X, uv, w, 8, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(NULL, &res, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(&c2, NULL, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(&c2, &res, NULL, X, uv, NULL, 8, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(&c2, &res, &rws, NULL, uv, NULL, 8, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(&c2, &res, &rws, X, NULL, NULL, 8, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 0, CCAL_MASK_POSE, NULL, NULL));
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, 0u, NULL, NULL));
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, CCAL_P_K(0), NULL, NULL)); /* pinhole: no k */
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, 1u << 20, NULL, NULL));
    w[4] = R_(-1); /* a weight matrix that is not positive definite */
    BAD(ccal_refine(&c2, &res, &rws, X, uv, w, 8, CCAL_MASK_POSE, NULL, NULL));
    w[4] = 0;
    memset(&cfg, 0, sizeof cfg);
    cfg.max_iter = -1;
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, &cfg, NULL));
    memset(&cfg, 0, sizeof cfg);
    cfg.ftol = R_(-1);
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, &cfg, NULL));
    memset(&cfg, 0, sizeof cfg);
    cfg.xtol = R_(-1);
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, &cfg, NULL));
    memset(&cfg, 0, sizeof cfg);
    cfg.lambda0 = R_(-1);
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, &cfg, NULL));
    c2.f = 0;
    BAD(ccal_refine(&c2, &res, &rws, X, uv, NULL, 8, CCAL_MASK_POSE, NULL, NULL));

    OK(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    OK(ccal_refine_covariance(cov, NULL, &rws, &c, X, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_ESTIMATED));
    BAD(ccal_refine_covariance(NULL, &scale, &rws, &c, X, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, NULL, &c, X, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, NULL, X, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, NULL, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, X, NULL, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, NULL, 0, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, NULL, 8, 0u, CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, NULL, 8, CCAL_P_K(0), CCAL_COV_GIVEN));
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, NULL, 8, CCAL_MASK_POSE, (ccal_cov_mode)9));
    w[4] = R_(-1);
    BAD(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, w, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    w[4] = 0;

    OK(ccal_refine_covariance(cov, &scale, &rws, &c, X, uv, NULL, 8, CCAL_MASK_POSE, CCAL_COV_GIVEN));
    OK(ccal_camera_centre_cov(covT, &c, cov));
    BAD(ccal_camera_centre_cov(NULL, &c, cov));
    BAD(ccal_camera_centre_cov(covT, NULL, cov));
    BAD(ccal_camera_centre_cov(covT, &c, NULL));
    cov[(CCAL_REFINE_NPARAM + 1) * 7] = R_(-1e-9); /* a negative variance of t_x */
    BAD(ccal_camera_centre_cov(covT, &c, cov));
}

static void test_uncertainty_arguments(void **state)
{
    ccal_real G[8], cov[16] = {0}, S[4], tr, s2, M, SU[4] = {R_(1e-6), 0, 0, R_(1e-6)}, SUbad[4];
    ccal_real Z, X1, vZ, vX, vXf, X[3], ext, cov10[CCAL_CAM_NPARAM * CCAL_CAM_NPARAM];
    ccal_twoplane tp, tp2;
    ccal_camera c;
    int k, it;
    (void)state;
    for (k = 0; k < 4; k++) {
        cov[5 * k] = R_(1e-6);
    }
    OK(ccal_visual_line_G(G, 1, 1, R_(4.8), 1, 0, 0, CCAL_VL_CPP));
    OK(ccal_visual_line_G(G, 1, 1, R_(4.8), 1, 0, 0, CCAL_VL_TPP));
    BAD(ccal_visual_line_G(NULL, 1, 1, R_(4.8), 1, 0, 0, CCAL_VL_CPP));
    BAD(ccal_visual_line_G(G, 1, 1, 0, 1, 0, 0, CCAL_VL_CPP));
    BAD(ccal_visual_line_G(G, 1, 1, R_(4.8), 0, 0, 0, CCAL_VL_CPP));
    BAD(ccal_visual_line_G(G, 1, 1, R_(4.8), 1, 0, 0, (ccal_vl_ref)9));
    OK(ccal_visual_line_cov(S, &tr, G, cov, 4));
    OK(ccal_visual_line_cov(S, NULL, G, cov, 4));
    BAD(ccal_visual_line_cov(NULL, &tr, G, cov, 4));
    BAD(ccal_visual_line_cov(S, &tr, NULL, cov, 4));
    BAD(ccal_visual_line_cov(S, &tr, G, NULL, 4));
    BAD(ccal_visual_line_cov(S, &tr, G, cov, 3));
    cov[5] = R_(-1e-6);
    BAD(ccal_visual_line_cov(S, &tr, G, cov, 4));
    OK(ccal_visual_line_noncalib(S, R_(4.8), 1, SU));
    BAD(ccal_visual_line_noncalib(NULL, R_(4.8), 1, SU));
    BAD(ccal_visual_line_noncalib(S, R_(4.8), 1, NULL));
    BAD(ccal_visual_line_noncalib(S, 0, 1, SU));
    BAD(ccal_visual_line_noncalib(S, R_(4.8), 0, SU));
    memcpy(SUbad, SU, sizeof SUbad);
    SUbad[1] = SUbad[2] = R_(2e-6); /* |correlation| 2 */
    BAD(ccal_visual_line_noncalib(S, R_(4.8), 1, SUbad));

    OK(ccal_sigma_f2_eq27(&s2, R_(4.8), R_(1.6), R_(0.14), R_(1.5e-5)));
    BAD(ccal_sigma_f2_eq27(NULL, R_(4.8), R_(1.6), R_(0.14), R_(1.5e-5)));
    BAD(ccal_sigma_f2_eq27(&s2, 0, R_(1.6), R_(0.14), R_(1.5e-5)));
    BAD(ccal_sigma_f2_eq27(&s2, R_(4.8), R_(0.5), R_(0.14), R_(1.5e-5))); /* M <= 1 */
    BAD(ccal_sigma_f2_eq27(&s2, R_(4.8), R_(1.6), 0, R_(1.5e-5)));
    BAD(ccal_sigma_f2_eq27(&s2, R_(4.8), R_(1.6), R_(0.14), R_(-1)));
    OK(ccal_sigma_f2_eq28(&s2, R_(4.8), R_(1.6), R_(0.14), R_(1.5e-5)));
    BAD(ccal_sigma_f2_eq28(NULL, R_(4.8), R_(1.6), R_(0.14), R_(1.5e-5)));
    BAD(ccal_sigma_f2_eq28(&s2, R_(4.8), R_(1.6), R_(0.14), R_(-1)));
    OK(ccal_sigma_rz2_eq31(&s2, R_(1e-4), R_(4.8)));
    BAD(ccal_sigma_rz2_eq31(NULL, R_(1e-4), R_(4.8)));
    BAD(ccal_sigma_rz2_eq31(&s2, R_(-1e-4), R_(4.8)));
    BAD(ccal_sigma_rz2_eq31(&s2, R_(1e-4), 0));
    OK(ccal_optimal_depth_ratio_eq27(&M, &it, R_(0.14)));
    OK(ccal_optimal_depth_ratio_eq27(&M, NULL, R_(0.14)));
    BAD(ccal_optimal_depth_ratio_eq27(NULL, &it, R_(0.14)));
    BAD(ccal_optimal_depth_ratio_eq27(&M, &it, 0));

    OK(ccal_stereo_depth(&Z, &X1, &vZ, &vX, &vXf, R_(0.1), R_(0.1), R_(-0.1), R_(1e-6), R_(1e-6)));
    OK(ccal_stereo_depth(&Z, NULL, NULL, NULL, NULL, R_(0.1), R_(0.1), R_(-0.1), R_(1e-6), R_(1e-6)));
    OK(ccal_stereo_depth(NULL, NULL, NULL, NULL, &vXf, R_(0.1), R_(0.1), R_(-0.1), R_(1e-6), R_(1e-6)));
    OK(ccal_stereo_depth(NULL, NULL, NULL, NULL, NULL, R_(0.1), R_(0.1), R_(-0.1), R_(1e-6), R_(1e-6)));
    BAD(ccal_stereo_depth(&Z, &X1, &vZ, &vX, &vXf, R_(0.1), R_(0.1), R_(-0.1), R_(-1e-6), R_(1e-6)));
    BAD(ccal_stereo_depth(&Z, &X1, &vZ, &vX, &vXf, R_(0.1), R_(0.1), R_(-0.1), R_(1e-6), R_(-1e-6)));

    OK(ccal_twoplane_make(&tp, R_(1.5), R_(1.6), R_(0.2), 3));
    BAD(ccal_twoplane_make(NULL, R_(1.5), R_(1.6), R_(0.2), 3));
    BAD(ccal_twoplane_make(&tp2, R_(1.5), R_(1.6), R_(0.2), 1));
    BAD(ccal_twoplane_make(&tp2, R_(1.5), R_(1.6), R_(0.2), -3));
    BAD(ccal_twoplane_make(&tp2, 0, R_(1.6), R_(0.2), 3));
    assert_int_equal(ccal_twoplane_count(&tp), 18);
    assert_int_equal(ccal_twoplane_count(NULL), 0);
    OK(ccal_twoplane_point(X, &tp, 17));
    BAD(ccal_twoplane_point(NULL, &tp, 0));
    BAD(ccal_twoplane_point(X, NULL, 0));
    BAD(ccal_twoplane_point(X, &tp, -1));
    BAD(ccal_twoplane_point(X, &tp, 18));
    memset(&c, 0, sizeof c);
    OK(ccal_twoplane_camera(&c, &tp));
    BAD(ccal_twoplane_camera(NULL, &tp));
    BAD(ccal_twoplane_camera(&c, NULL));
    OK(ccal_twoplane_near_extent(&ext, &tp));
    BAD(ccal_twoplane_near_extent(NULL, &tp));
    BAD(ccal_twoplane_near_extent(&ext, NULL));
    OK(ccal_twoplane_covariance(cov10, &rws, &tp, R_(1e-6)));
    BAD(ccal_twoplane_covariance(NULL, &rws, &tp, R_(1e-6)));
    BAD(ccal_twoplane_covariance(cov10, NULL, &tp, R_(1e-6)));
    BAD(ccal_twoplane_covariance(cov10, &rws, NULL, R_(1e-6)));
    BAD(ccal_twoplane_covariance(cov10, &rws, &tp, R_(-1e-6)));
    tp2 = tp;
    tp2.I = 1; /* a grid of one point per side */
    BAD(ccal_twoplane_point(X, &tp2, 0));
    BAD(ccal_twoplane_camera(&c, &tp2));
    BAD(ccal_twoplane_near_extent(&ext, &tp2));
    BAD(ccal_twoplane_covariance(cov10, &rws, &tp2, R_(1e-6)));
    assert_int_equal(ccal_twoplane_count(&tp2), 0);
    OK(ccal_optimal_depth_ratio_cov(&M, &s2, &rws, R_(1.5), R_(0.2)));
    OK(ccal_optimal_depth_ratio_cov(&M, NULL, &rws, R_(1.5), R_(0.2)));
    BAD(ccal_optimal_depth_ratio_cov(NULL, &s2, &rws, R_(1.5), R_(0.2)));
    BAD(ccal_optimal_depth_ratio_cov(&M, &s2, NULL, R_(1.5), R_(0.2)));
    BAD(ccal_optimal_depth_ratio_cov(&M, &s2, &rws, 0, R_(0.2)));
    BAD(ccal_optimal_depth_ratio_cov(&M, &s2, &rws, R_(1.5), 0));
    OK(ccal_optimal_depth_ratio_grid(&M, &s2, &rws, R_(1.5), 3));
    OK(ccal_optimal_depth_ratio_grid(&M, NULL, &rws, R_(1.5), 3));
    BAD(ccal_optimal_depth_ratio_grid(NULL, &s2, &rws, R_(1.5), 3));
    BAD(ccal_optimal_depth_ratio_grid(&M, &s2, NULL, R_(1.5), 3));
    BAD(ccal_optimal_depth_ratio_grid(&M, &s2, &rws, 0, 3));
    BAD(ccal_optimal_depth_ratio_grid(&M, &s2, &rws, R_(1.5), 1));
    BAD(ccal_optimal_depth_ratio_grid(&M, &s2, &rws, R_(1.5), 4097));
}

static void test_kaneko_arguments(void **state)
{
    static kx e;
    ccal_kaneko_count cnt;
    ccal_kaneko_result res;
    ccal_kaneko_problem pb;
    ccal_kaneko_obs obs[10];
    ccal_kaneko_camera kc, cams[2];
    ccal_real uv[2], Jc[14], Jp[6], p[3] = {R_(1.5), R_(0.1), R_(0.75)}, s2, cost;
    ccal_real cov_cam[14 * 14], cov_pts[6 * 6];
    ccal_status st;
    (void)state;
    OK(ccal_kaneko_feasible(&cnt, 3, 2, 2));
    BAD(ccal_kaneko_feasible(NULL, 3, 2, 2));
    BAD(ccal_kaneko_feasible(&cnt, -1, 2, 2));
    BAD(ccal_kaneko_feasible(&cnt, 3, -1, 2));
    BAD(ccal_kaneko_feasible(&cnt, 3, 2, 0));
    BAD(ccal_kaneko_feasible(&cnt, 1000001, 2, 2));

    kx_init(&e, 0);
    kx_truth_camera(&kc, 0);
    OK(ccal_kaneko_project(&kc, e.pb.board_centre, p, uv, Jc, Jp));
    OK(ccal_kaneko_project(&kc, e.pb.board_centre, p, uv, NULL, NULL));
    BAD(ccal_kaneko_project(NULL, e.pb.board_centre, p, uv, NULL, NULL));
    BAD(ccal_kaneko_project(&kc, e.pb.board_centre, NULL, uv, NULL, NULL));
    BAD(ccal_kaneko_project(&kc, e.pb.board_centre, p, NULL, NULL, NULL));
    kc.B = 0;
    BAD(ccal_kaneko_project(&kc, e.pb.board_centre, p, uv, NULL, NULL));

    OK(ccal_kaneko_estimate(&e.pb, &res, &kws, NULL));
    st = ccal_kaneko_covariance(cov_cam, cov_pts, &s2, &e.pb, &kws, R_(0.5));
#if CCAL_REAL_IS_FLOAT
    /* rcond ~3e-7: float may refuse it (test_kaneko.c) */
    assert_true(st == CCAL_OK || st == CCAL_E_DEGENERATE);
#else
    OK(st);
#endif
    assert_status(ccal_kaneko_covariance(NULL, NULL, NULL, &e.pb, &kws, R_(0.5)), st); /* every output optional */
    BAD(ccal_kaneko_covariance(cov_cam, cov_pts, &s2, NULL, &kws, R_(0.5)));
    BAD(ccal_kaneko_covariance(cov_cam, cov_pts, &s2, &e.pb, NULL, R_(0.5)));
    BAD(ccal_kaneko_covariance(cov_cam, cov_pts, &s2, &e.pb, &kws, R_(-0.5)));
    kx_init(&e, 0);
    BAD(ccal_kaneko_estimate(NULL, &res, &kws, NULL));
    BAD(ccal_kaneko_estimate(&e.pb, NULL, &kws, NULL));
    BAD(ccal_kaneko_estimate(&e.pb, &res, NULL, NULL));
    {
        ccal_refine_cfg rc;
        memset(&rc, 0, sizeof rc);
        rc.loss = CCAL_LOSS_HUBER; /* robust losses are ccal_refine's only */
        BAD(ccal_kaneko_estimate(&e.pb, &res, &kws, &rc));
    }
    /* each field of the problem out of its domain */
    pb = e.pb;
    pb.ncam = 0;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.ncam = CCAL_MAX_CAMERAS + 1;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.cams = NULL;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.nknown = -1;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.nunknown = -1;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.nunknown = CCAL_MAX_UNKNOWN_POINTS + 1;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.nobs = 0;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.obs = NULL;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.Xk = NULL;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    pb.Xu = NULL;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    pb = e.pb;
    memcpy(cams, e.cams, sizeof cams);
    cams[1].B = R_(-1);
    pb.cams = cams;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    BAD(ccal_kaneko_covariance(cov_cam, cov_pts, &s2, &pb, &kws, R_(0.5)));
    pb = e.pb;
    memcpy(obs, e.obs, sizeof obs);
    pb.obs = obs;
    obs[9].cam = 2;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    obs[9].cam = -1;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    obs[9].cam = 1;
    obs[9].point = 5; /* 3 known + 2 unknown */
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));
    obs[9].point = -1;
    BAD(ccal_kaneko_estimate(&pb, &res, &kws, NULL));

    kx_init(&e, 0);
    memcpy(&kc, &e.cams[0], sizeof kc);
    OK(ccal_kaneko_coarse_angles(&kc, &cost, &e.pb, 0, 8, 8, R_(0.2)));
    OK(ccal_kaneko_coarse_angles(&kc, NULL, &e.pb, 0, 8, 8, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(NULL, &cost, &e.pb, 0, 8, 8, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(&kc, &cost, NULL, 0, 8, 8, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(&kc, &cost, &e.pb, -1, 8, 8, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(&kc, &cost, &e.pb, 2, 8, 8, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(&kc, &cost, &e.pb, 0, 0, 8, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(&kc, &cost, &e.pb, 0, 8, 0, R_(0.2)));
    BAD(ccal_kaneko_coarse_angles(&kc, &cost, &e.pb, 0, 8, 8, R_(-0.2)));
}

static void test_dlt_triangulate_arguments(void **state)
{
    static const ccal_real X[18] = {0, 0, 1, 1, 0, 0, 0, 1, 0, 1, 1, 1, R_(0.5), R_(0.2), 2, R_(0.3), R_(0.8), R_(0.4)};
    static const ccal_real uvd[12] = {100, 120, 180, 115, 110, 60, 190, 50, 140, 95, 150, 30};
    static const ccal_real P3[12] = {0, 0, 0, 1, R_(1.1), R_(0.9), 2, R_(1.9), R_(2.1), 3, R_(3.05), R_(2.95)};
    ccal_real L[11], rms, skew, Xt[3], cov[9], corr[4], pt[3], dir[3], th, ph, uv[4];
    ccal_camera c, cams[2];
    ccal_kaneko_camera kc, A, B;
    ccal_tri_result tr;
    int it;
    (void)state;
    OK(ccal_dlt_solve(L, &rms, &dws, X, uvd, 6));
    OK(ccal_dlt_solve(L, NULL, &dws, X, uvd, 6));
    BAD(ccal_dlt_solve(NULL, &rms, &dws, X, uvd, 6));
    BAD(ccal_dlt_solve(L, &rms, NULL, X, uvd, 6));
    BAD(ccal_dlt_solve(L, &rms, &dws, NULL, uvd, 6));
    BAD(ccal_dlt_solve(L, &rms, &dws, X, NULL, 6));
    BAD(ccal_dlt_solve(L, &rms, &dws, X, uvd, 5));
    memset(&c, 0, sizeof c);
    BAD(ccal_dlt_camera(NULL, &skew, L));
    BAD(ccal_dlt_camera(&c, &skew, NULL));
    BAD(ccal_dlt_kaneko(NULL, L));
    BAD(ccal_dlt_kaneko(&kc, NULL));

    camera_nominal(&cams[0]);
    cams[0].p = 1;
    cams[1] = cams[0];
    cams[1].t[0] = R_(-0.2);
    Xt[0] = R_(0.1);
    Xt[1] = R_(0.05);
    Xt[2] = R_(0.3);
    OK(ccal_camera_project(&cams[0], Xt, uv, NULL, NULL, NULL));
    OK(ccal_camera_project(&cams[1], Xt, uv + 2, NULL, NULL, NULL));
    OK(ccal_triangulate_linear(Xt, cams, uv, 2));
    BAD(ccal_triangulate_linear(NULL, cams, uv, 2));
    BAD(ccal_triangulate_linear(Xt, NULL, uv, 2));
    BAD(ccal_triangulate_linear(Xt, cams, NULL, 2));
    BAD(ccal_triangulate_linear(Xt, cams, uv, 1));
    BAD(ccal_triangulate_linear(Xt, cams, uv, CCAL_MAX_CAMERAS + 1));
    OK(ccal_triangulate(Xt, cov, &tr, cams, uv, 2, R_(0.5), NULL, 0, 0));
    OK(ccal_triangulate(Xt, NULL, &tr, cams, uv, 2, R_(0.5), NULL, 0, 0));
    BAD(ccal_triangulate(Xt, cov, NULL, cams, uv, 2, R_(0.5), NULL, 0, 0));
    BAD(ccal_triangulate(NULL, cov, &tr, cams, uv, 2, R_(0.5), NULL, 0, 0));
    BAD(ccal_triangulate(Xt, cov, &tr, NULL, uv, 2, R_(0.5), NULL, 0, 0));
    BAD(ccal_triangulate(Xt, cov, &tr, cams, NULL, 2, R_(0.5), NULL, 0, 0));
    BAD(ccal_triangulate(Xt, cov, &tr, cams, uv, 1, R_(0.5), NULL, 0, 0));
    BAD(ccal_triangulate(Xt, cov, &tr, cams, uv, 2, R_(-0.5), NULL, 0, 0));
    BAD(ccal_triangulate(Xt, cov, &tr, cams, uv, 2, R_(0.5), NULL, 0, -1));

    kx_truth_camera(&A, 0);
    kx_truth_camera(&B, 1);
    uv[0] = R_(334.4557);
    uv[1] = R_(204.9195);
    uv[2] = R_(370.3090);
    uv[3] = R_(202.1329);
    OK(ccal_triangulate_compensated(Xt, corr, &it, &A, &B, uv, uv + 2, R_(255.5), 0));
    OK(ccal_triangulate_compensated(Xt, NULL, NULL, &A, &B, uv, uv + 2, R_(255.5), 0));
    BAD(ccal_triangulate_compensated(NULL, corr, &it, &A, &B, uv, uv + 2, R_(255.5), 0));
    BAD(ccal_triangulate_compensated(Xt, corr, &it, NULL, &B, uv, uv + 2, R_(255.5), 0));
    BAD(ccal_triangulate_compensated(Xt, corr, &it, &A, NULL, uv, uv + 2, R_(255.5), 0));
    BAD(ccal_triangulate_compensated(Xt, corr, &it, &A, &B, NULL, uv + 2, R_(255.5), 0));
    BAD(ccal_triangulate_compensated(Xt, corr, &it, &A, &B, uv, NULL, R_(255.5), 0));
    BAD(ccal_triangulate_compensated(Xt, corr, &it, &A, &B, uv, uv + 2, R_(255.5), -1));

    OK(ccal_line_fit3(pt, dir, &th, &ph, &rms, P3, 4));
    OK(ccal_line_fit3(pt, dir, NULL, NULL, NULL, P3, 4));
    BAD(ccal_line_fit3(NULL, dir, &th, &ph, &rms, P3, 4));
    BAD(ccal_line_fit3(pt, NULL, &th, &ph, &rms, P3, 4));
    BAD(ccal_line_fit3(pt, dir, &th, &ph, &rms, NULL, 4));
    BAD(ccal_line_fit3(pt, dir, &th, &ph, &rms, P3, 1));
}

static void test_detect_wire_arguments(void **state)
{
    static uint8_t frame[16 * 16];
    ccal_blob blobs[4];
    ccal_detect_cfg cfg;
    ccal_wire_decoder d;
    ccal_wire_frame f;
    uint8_t buf[64];
    size_t len;
    int32_t q;
    int nb, thr, assign[2], m, amb;
    const ccal_real pred[4] = {1, 1, 5, 5}, det[4] = {1, R_(1.2), 5, 5};
    (void)state;
    memset(frame, 0, sizeof frame);
    frame[16 * 8 + 8] = 255;
    frame[16 * 8 + 9] = 255;
    memset(&cfg, 0, sizeof cfg);
    OK(ccal_detect(blobs, 4, &nb, &thr, &detws, frame, 16, 16, 16, NULL));
    OK(ccal_detect(blobs, 4, &nb, NULL, &detws, frame, 16, 16, 16, &cfg));
    BAD(ccal_detect(NULL, 4, &nb, &thr, &detws, frame, 16, 16, 16, NULL));
    assert_status(ccal_detect(blobs, 0, &nb, &thr, &detws, frame, 16, 16, 16, NULL), CCAL_E_RANGE); /* one blob, no room */
    BAD(ccal_detect(blobs, 4, &nb, &thr, &detws, frame, 65536, 1, 65536, NULL));
    BAD(ccal_detect(blobs, 4, NULL, &thr, &detws, frame, 16, 16, 16, NULL));
    BAD(ccal_detect(blobs, 4, &nb, &thr, NULL, frame, 16, 16, 16, NULL));
    BAD(ccal_detect(blobs, 4, &nb, &thr, &detws, NULL, 16, 16, 16, NULL));
    BAD(ccal_detect(blobs, 4, &nb, &thr, &detws, frame, 0, 16, 16, NULL));
    BAD(ccal_detect(blobs, 4, &nb, &thr, &detws, frame, 16, 0, 16, NULL));
    BAD(ccal_detect(blobs, 4, &nb, &thr, &detws, frame, 16, 16, 15, NULL)); /* stride < width */
    OK(ccal_match(assign, &m, &amb, pred, 2, det, 2, 1));
    OK(ccal_match(assign, NULL, NULL, pred, 2, det, 2, 1));
    BAD(ccal_match(NULL, &m, &amb, pred, 2, det, 2, 1));
    BAD(ccal_match(assign, &m, &amb, NULL, 2, det, 2, 1));
    BAD(ccal_match(assign, &m, &amb, pred, 2, NULL, 2, 1));
    BAD(ccal_match(assign, &m, &amb, pred, -1, det, 2, 1));
    BAD(ccal_match(assign, &m, &amb, pred, 2, det, -1, 1));
    BAD(ccal_match(assign, &m, &amb, pred, 2, det, 2, 0));

    OK(ccal_wire_decoder_init(&d));
    BAD(ccal_wire_decoder_init(NULL));
    assert_true(ccal_wire_push(NULL, 0) < 0);
    assert_true(ccal_wire_end(NULL) < 0);
    BAD(ccal_wire_take(NULL, &f));
    BAD(ccal_wire_take(&d, NULL));
    memset(&f, 0, sizeof f);
    f.n = 1;
    OK(ccal_wire_encode(buf, sizeof buf, &len, &f));
    BAD(ccal_wire_encode(NULL, sizeof buf, &len, &f));
    BAD(ccal_wire_encode(buf, sizeof buf, NULL, &f));
    BAD(ccal_wire_encode(buf, sizeof buf, &len, NULL));
    f.n = CCAL_WIRE_MAX_OBS + 1;
    assert_status(ccal_wire_encode(buf, sizeof buf, &len, &f), CCAL_E_RANGE);
    f.n = 1;
    assert_status(ccal_wire_encode(buf, 4, &len, &f), CCAL_E_RANGE);
    OK(ccal_wire_from_px(&q, R_(1.5)));
    BAD(ccal_wire_from_px(NULL, R_(1.5)));
}

static ccal_pnp_ws pws;

static void test_pnp_stats_arguments(void **state)
{
    const ccal_real X3[9] = {0, 0, 0, 1, 0, 0, 0, 1, R_(0.5)};
    const ccal_real xn3[6] = {0, 0, R_(0.2), 0, 0, R_(0.18181818181818182)};
    ccal_real rv[12], tv[12], uv3[6], p = 0, e[2] = {R_(0.1), R_(0.2)};
    ccal_real X[3 * 8], uv[2 * 8], scratch[5 * 8];
    unsigned char in[8], flag[1];
    ccal_camera cam, sol[CCAL_P3P_MAX], c;
    ccal_ransac_result res;
    ccal_ransac_cfg cfg;
    int ns, i, count;
    (void)state;
    memset(&cam, 0, sizeof cam);
    cam.cu = 320;
    cam.cv = 240;
    cam.f = 500;
    cam.p = 1;
    cam.t[2] = 5;
    for (i = 0; i < 3; i++) {
        uv3[2 * i] = 320 + 500 * xn3[2 * i];
        uv3[2 * i + 1] = 240 + 500 * xn3[2 * i + 1];
    }
    OK(ccal_p3p(rv, tv, &ns, X3, xn3));
    BAD(ccal_p3p(NULL, tv, &ns, X3, xn3));
    BAD(ccal_p3p(rv, NULL, &ns, X3, xn3));
    BAD(ccal_p3p(rv, tv, NULL, X3, xn3));
    BAD(ccal_p3p(rv, tv, &ns, NULL, xn3));
    BAD(ccal_p3p(rv, tv, &ns, X3, NULL));
    OK(ccal_pose_p3p(sol, &ns, &cam, X3, uv3));
    BAD(ccal_pose_p3p(NULL, &ns, &cam, X3, uv3));
    BAD(ccal_pose_p3p(sol, NULL, &cam, X3, uv3));
    BAD(ccal_pose_p3p(sol, &ns, NULL, X3, uv3));
    BAD(ccal_pose_p3p(sol, &ns, &cam, NULL, uv3));
    BAD(ccal_pose_p3p(sol, &ns, &cam, X3, NULL));
    for (i = 0; i < 8; i++) {
        X[3 * i] = R_(0.3 * (i % 3));
        X[3 * i + 1] = R_(0.25 * (i / 3));
        X[3 * i + 2] = R_(0.1 * (i % 2));
        assert_status(ccal_camera_project(&cam, X + 3 * i, uv + 2 * i, NULL, NULL, NULL), CCAL_OK);
    }
    memset(&cfg, 0, sizeof cfg);
    c = cam;
    OK(ccal_pose_ransac(&c, &res, &pws, X, uv, 8, NULL, in, scratch));
    OK(ccal_pose_ransac(&c, &res, &pws, X, uv, 8, &cfg, in, scratch));
    BAD(ccal_pose_ransac(NULL, &res, &pws, X, uv, 8, &cfg, in, scratch));
    BAD(ccal_pose_ransac(&c, NULL, &pws, X, uv, 8, &cfg, in, scratch));
    BAD(ccal_pose_ransac(&c, &res, NULL, X, uv, 8, &cfg, in, scratch));
    BAD(ccal_pose_ransac(&c, &res, &pws, NULL, uv, 8, &cfg, in, scratch));
    BAD(ccal_pose_ransac(&c, &res, &pws, X, NULL, 8, &cfg, in, scratch));
    BAD(ccal_pose_ransac(&c, &res, &pws, X, uv, 8, &cfg, NULL, scratch));
    BAD(ccal_pose_ransac(&c, &res, &pws, X, uv, 8, &cfg, in, NULL));
    BAD(ccal_pose_ransac(&c, &res, &pws, X, uv, 3, &cfg, in, scratch));
    cfg.refine_iter = -1;
    BAD(ccal_pose_ransac(&c, &res, &pws, X, uv, 8, &cfg, in, scratch));
    cfg.refine_iter = 0;
    cfg.sigma_px = (ccal_real)INFINITY;
    BAD(ccal_pose_ransac(&c, &res, &pws, X, uv, 8, &cfg, in, scratch));
    OK(ccal_chi2_sf(&p, 3, 2));
    BAD(ccal_chi2_sf(NULL, 3, 2));
    OK(ccal_outlier_flags(flag, &count, e, NULL, 1, 1, R_(0.01)));
    BAD(ccal_outlier_flags(NULL, &count, e, NULL, 1, 1, R_(0.01)));
    BAD(ccal_outlier_flags(flag, &count, NULL, NULL, 1, 1, R_(0.01)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_geom_arguments),      cmocka_unit_test(test_camera_arguments),
        cmocka_unit_test(test_lens_arguments),      cmocka_unit_test(test_intrinsic_arguments),
        cmocka_unit_test(test_corner_arguments),    cmocka_unit_test(test_twopoint_arguments),
        cmocka_unit_test(test_refine_arguments),    cmocka_unit_test(test_uncertainty_arguments),
        cmocka_unit_test(test_kaneko_arguments),    cmocka_unit_test(test_dlt_triangulate_arguments),
        cmocka_unit_test(test_detect_wire_arguments),
        cmocka_unit_test(test_pnp_stats_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
