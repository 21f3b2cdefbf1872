/* SPDX-License-Identifier: MIT */
/* The rule "finite inputs whose result would be non-finite give a status,
 * never CCAL_OK", checked function by function: each public function with
 * real-valued inputs gets a nominal call (which must succeed) and then, one
 * input at a time, every extreme value of the real type (+-largest, the
 * square root of the largest, +-smallest normal, a subnormal, 0, -1, 1e6).
 * Whatever the status, a CCAL_OK must come with every output finite.
 * Functions taking structures with counts and indices (screening, refine,
 * Kaneko estimate, detection) have their own extreme cases in test_extreme.c
 * and in their module's tests; the chessboard detector's inputs are an
 * image's bytes and sizes (test_chessboard.c: bad input, a frame of noise). */
#include <float.h>
#include <string.h>

#include "test_util.h"
#include "ccal/ccal.h"

#define R_(x) ((ccal_real)(x))
#define MAXIN 40
#define MAXOUT 64

#if CCAL_REAL_IS_FLOAT
static const double extremes[] = {FLT_MAX, -FLT_MAX, 1.8e19, FLT_MIN, -FLT_MIN, 1e-45, 0, -1, 1e6};
#else
static const double extremes[] = {DBL_MAX, -DBL_MAX, 1.3e154, DBL_MIN, -DBL_MIN, 4.9e-324, 0, -1, 1e6};
#endif
#define NEXT ((int)(sizeof extremes / sizeof extremes[0]))

typedef ccal_status (*adapter)(const ccal_real *in, ccal_real *out, int *nout);

typedef struct entry {
    const char *name;
    adapter fn;
    int nin;
    double nominal[MAXIN];
    unsigned long unused; /* bit k: input k is not passed on as a real (a selector, an unused coefficient) */
} entry;

/* The first failing status of a group whose later calls were skipped or
 * whose status was set aside (a group still returns CCAL_OK then). */
static ccal_status first_fail_;

static ccal_refine_ws ws;

/* One call of a group: a failure ends the group; the group then counts as
 * OK when earlier calls succeeded (their outputs, all finite, are checked),
 * else it returns the failure. The third argument documents the count so far. */
#define STEP_(expr, n, count)                                                  \
    do {                                                                       \
        ccal_status s_ = (expr);                                               \
        (void)(count);                                                         \
        if (s_ != CCAL_OK) {                                                   \
            first_fail_ = s_;                                                  \
            return *(n) > 0 ? CCAL_OK : s_;                                    \
        }                                                                      \
    } while (0)

static void put(ccal_real *out, int *n, const ccal_real *v, int k)
{
    memcpy(out + *n, v, sizeof(ccal_real) * (size_t)k);
    *n += k;
}

/* ---- geom ---- */
static ccal_status a_rot_x(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 9;
    return ccal_rot_x(out, in[0]);
}
static ccal_status a_fukada_rot(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 9;
    return ccal_fukada_rot(out, in[0], in[1], in[2]);
}
static ccal_status a_kaneko_rot(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 9;
    return ccal_kaneko_rot(out, in[0], in[1], in[2]);
}
static ccal_status a_nomura_rot(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 9;
    return ccal_nomura_rot(out, in[0], in[1], in[2]);
}
static ccal_status a_fukada_angles(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 3;
    return ccal_fukada_angles(out, out + 1, out + 2, in);
}
static ccal_status a_kaneko_angles(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 3;
    return ccal_kaneko_angles(out, out + 1, out + 2, in);
}
static ccal_status a_nomura_angles(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 3;
    return ccal_nomura_angles(out, out + 1, out + 2, in);
}
static ccal_status a_rodrigues(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 36;
    return ccal_rodrigues(out, out + 9, in);
}
static ccal_status a_rodrigues_inv(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 3;
    return ccal_rodrigues_inv(out, in);
}
static ccal_status a_rigid(const ccal_real *in, ccal_real *out, int *n)
{
    /* in: R (9), t (3), x (3) */
    ccal_rigid T, Ti, C;
    ccal_status s;
    memcpy(T.R, in, sizeof T.R);
    memcpy(T.t, in + 9, sizeof T.t);
    *n = 0;
    s = ccal_rigid_apply(out, &T, in + 12);
    if (s != CCAL_OK) {
        return s;
    }
    *n = 3;
    STEP_(ccal_rigid_apply_dir(out + 3, &T, in + 12), n, 6);
    STEP_(ccal_rigid_invert(&Ti, &T), n, 6);
    put(out, n, Ti.t, 3);
    STEP_(ccal_rigid_compose(&C, &T, &Ti), n, 9);
    put(out, n, C.R, 9);
    put(out, n, C.t, 3);
    return CCAL_OK;
}

/* ---- camera ---- */
static void cam_from(ccal_camera *c, const ccal_real *in)
{
    c->cu = in[0];
    c->cv = in[1];
    c->f = in[2];
    c->p = in[3];
    memcpy(c->r, in + 4, 3 * sizeof(ccal_real));
    memcpy(c->t, in + 7, 3 * sizeof(ccal_real));
}
static ccal_status a_project(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    cam_from(&c, in);
    *n = 28;
    return ccal_camera_project(&c, in + 10, out, out + 2, out + 10, out + 22);
}
/* in: model selector (0 radtan 1 rational 2 fisheye, rounded), 8
 * coefficients, a point x y: distortion with its Jacobians, the valid
 * radius, the undistortion of the result */
static ccal_status a_lens(const ccal_real *in, ccal_real *out, int *n)
{
    static const ccal_lens_model m[3] = {CCAL_LENS_RADTAN, CCAL_LENS_RATIONAL, CCAL_LENS_FISHEYE};
    ccal_lens L;
    ccal_real rv, xd[2];
    int k, sel = in[0] > R_(1.5) ? 2 : in[0] > R_(0.5) ? 1 : 0;
    memset(&L, 0, sizeof L);
    L.model = m[sel];
    for (k = 0; k < ccal_lens_ncoef(L.model); k++) {
        L.k[k] = in[1 + k];
    }
    *n = 0;
    STEP_(ccal_lens_check(&L, &rv), n, 0);
    out[(*n)++] = rv;
    STEP_(ccal_lens_distort(&L, in + 9, xd, out + 1, out + 5), n, *n);
    out[21] = xd[0];
    out[22] = xd[1];
    *n = 23; /* rv, J_x (4), J_k (16), xd (2) */
    STEP_(ccal_lens_undistort(&L, rv, xd, out + 23, 50, NULL), n, *n);
    *n = 25;
    return CCAL_OK;
}

/* a camera (10 numbers), a radtan lens (5), a point (3): projection with
 * every Jacobian, and the normalised ray of the pixel */
static ccal_status a_project_lens(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_camera c;
    ccal_camera_prep prep;
    memset(&c, 0, sizeof c);
    cam_from(&c, in);
    c.lens.model = CCAL_LENS_RADTAN;
    memcpy(c.lens.k, in + 10, 5 * sizeof(ccal_real));
    *n = 0;
    STEP_(ccal_camera_prepare(&prep, &c), n, 0);
    {
        /* the batch call agrees, status and bits */
        ccal_real b[44];
        ccal_status sb, s1 = ccal_camera_project_n(&prep, in + 15, 1, b, b + 2, b + 10, b + 22, b + 28, &sb);
        assert_status(s1, ccal_camera_project_full(&prep, in + 15, out, out + 2, out + 10, out + 22, out + 28));
        assert_status(sb, s1);
        if (s1 == CCAL_OK) {
            assert_memory_equal(b, out, sizeof b);
        }
    }
    STEP_(ccal_camera_project_full(&prep, in + 15, out, out + 2, out + 10, out + 22, out + 28), n, 0);
    *n = 44;
    STEP_(ccal_camera_normalise(&prep, out, out + 44, 50, NULL), n, *n);
    *n = 46;
    return CCAL_OK;
}

static ccal_status a_cam_adapters(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_camera c, c2;
    ccal_fukada_camera fk;
    ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM], covT[9];
    int k;
    memset(&c, 0, sizeof c);
    memset(&c2, 0, sizeof c2);
    cam_from(&c, in);
    *n = 0;
    STEP_(ccal_camera_to_fukada(&fk, &c), n, 0);
    put(out, n, fk.pose.R, 9);
    put(out, n, fk.pose.T, 3);
    out[(*n)++] = fk.fx;
    out[(*n)++] = fk.rat;
    STEP_(ccal_camera_from_fukada(&c2, &fk), n, *n);
    put(out, n, c2.t, 3);
    memset(cov, 0, sizeof cov);
    for (k = 0; k < 10; k++) {
        cov[(CCAL_REFINE_NPARAM + 1) * k] = R_(1e-6);
    }
    STEP_(ccal_camera_centre_cov(covT, &c, cov), n, *n);
    put(out, n, covT, 9);
    return CCAL_OK;
}

/* the papers' cameras 001 and 002: a square-pixel camera (p = 1, the
 * centre on the board centre, in[10]) and the half width (in[11]) */
static ccal_status a_cam_papers(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_camera c, c2;
    ccal_kaneko_camera kc;
    ccal_nomura_camera nc;
    memset(&c, 0, sizeof c);
    memset(&c2, 0, sizeof c2);
    cam_from(&c, in);
    *n = 0;
    STEP_(ccal_camera_to_kaneko(&kc, &c, in[10]), n, *n);
    put(out, n, kc.O, 3);
    out[(*n)++] = kc.B;
    STEP_(ccal_camera_from_kaneko(&c2, &kc, in[10]), n, *n);
    put(out, n, c2.t, 3);
    STEP_(ccal_camera_to_nomura(&nc, &c, in[11]), n, *n);
    out[(*n)++] = nc.F;
    out[(*n)++] = nc.Cu;
    STEP_(ccal_camera_from_nomura(&c2, &nc, in[11]), n, *n);
    put(out, n, c2.t, 3);
    return CCAL_OK;
}

/* ---- intrinsic ---- */
static ccal_status a_line_fit(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 5;
    return ccal_line_fit(out, out + 2, out + 4, in, 4);
}
static ccal_status a_image_centre(const ccal_real *in, ccal_real *out, int *n)
{
    static const int counts[2] = {3, 3};
    *n = 3;
    return ccal_image_centre(out, out + 2, in, counts, 2);
}
static ccal_status a_rat_single(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 1;
    return ccal_rat_single(out, in, in + 2, in[4], in[5]);
}
static ccal_status a_f_two_images(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 2;
    return ccal_f_two_images(out, out + 1, in, in + 2, in + 4, in + 6, in[8], in[9], in[10]);
}
static ccal_status a_rat_physical(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 3;
    return ccal_rat_physical(out, out + 1, out + 2, in[0], in[1], in[2], in[3], 640, 480);
}

/* ---- corner ---- */
static ccal_status a_edge_direction(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 2;
    return ccal_corner_edge_direction(out, in, 3);
}
static ccal_status a_corner_rotation(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_corner_rotation_t r;
    ccal_status s = ccal_corner_rotation(&r, in);
    *n = 0;
    if (s == CCAL_OK) {
        put(out, n, r.R, 9);
        out[(*n)++] = r.alpha;
        out[(*n)++] = r.sign_margin;
        out[(*n)++] = r.min_sine;
    }
    return s;
}
static ccal_status a_corner_rotation_known_f(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_corner_rotation_t r;
    ccal_status s = ccal_corner_rotation_known_f(&r, in, in + 2, in[8]);
    *n = 0;
    if (s == CCAL_OK) {
        put(out, n, r.R, 9);
        out[(*n)++] = r.sign_margin;
    }
    return s;
}
static ccal_status a_r1w(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 9;
    return ccal_corner_r1w(out, in, in[9], in[10], in[11], in[12]);
}
static ccal_status a_psi_trials(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_corner_psi_t r;
    ccal_status s = ccal_corner_psi_from_trials(&r, in[0], in[1], in + 2);
    *n = 0;
    if (s == CCAL_OK) {
        out[0] = r.psi;
        out[1] = r.f3;
        out[2] = r.x1;
        out[3] = r.x2;
        *n = 4;
    }
    return s;
}
static ccal_status a_phi_trials(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_corner_phi_t r;
    ccal_status s = ccal_corner_phi_from_trials(&r, in[0], in[1], in + 2);
    *n = 0;
    if (s == CCAL_OK) {
        out[0] = r.phi;
        out[1] = r.a;
        out[2] = r.b;
        *n = 3;
    }
    return s;
}
static ccal_status a_psi_phi_known_f(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 2;
    return ccal_corner_psi_phi_known_f(out, out + 1, in[0], in[1], in[2]);
}

/* ---- twopoint ---- */
static ccal_status a_frame4(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_fukada_frame4_t r;
    ccal_fukada_frame3_t r3;
    ccal_status s = ccal_twopoint_frame4(&r, in, in + 9, in + 15, CCAL_TWOPOINT_FULL);
    *n = 0;
    if (s != CCAL_OK) {
        return s;
    }
    out[(*n)++] = r.f;
    put(out, n, r.T, 3);
    out[(*n)++] = r.rcond;
    s = ccal_twopoint_frame3(&r3, &r, in, in[19], in[20], in + 9, in + 15, CCAL_TWOPOINT_FULL);
    if (s == CCAL_OK) {
        out[(*n)++] = r3.f;
        put(out, n, r3.T, 3);
        put(out, n, r3.t3, 3);
    } else {
        first_fail_ = s;
    }
    return CCAL_OK; /* frame 3's status is its own (a degenerate image 3 is fine here) */
}
static ccal_status a_twopoint_back(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_fukada_pose p3, p2, p1;
    ccal_real f2, f1;
    memcpy(p3.R, in, sizeof p3.R);
    memcpy(p3.T, in + 9, sizeof p3.T);
    *n = 0;
    STEP_(ccal_twopoint_back(&p2, &f2, &p1, &f1, &p3, in + 12, in[15], in[16], in[17], in[18]), n,
                   0);
    put(out, n, p2.T, 3);
    put(out, n, p1.T, 3);
    put(out, n, p1.R, 9);
    out[(*n)++] = f2;
    out[(*n)++] = f1;
    return CCAL_OK;
}

/* ---- uncertainty ---- */
static ccal_status a_visual_line(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_real G[8], cov[16], S[4], tr;
    int k;
    *n = 0;
    STEP_(ccal_visual_line_G(G, in[0], in[1], in[2], in[3], in[4], in[5], CCAL_VL_CPP), n, 0);
    put(out, n, G, 8);
    memset(cov, 0, sizeof cov);
    for (k = 0; k < 4; k++) {
        cov[5 * k] = in[6];
    }
    STEP_(ccal_visual_line_cov(S, &tr, G, cov, 4), n, *n);
    put(out, n, S, 4);
    out[(*n)++] = tr;
    {
        ccal_real SU[4] = {in[6], 0, 0, in[6]};
        STEP_(ccal_visual_line_noncalib(S, in[2], in[3], SU), n, *n);
        put(out, n, S, 4);
    }
    return CCAL_OK;
}
static ccal_status a_closed_forms(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 0;
    STEP_(ccal_sigma_f2_eq27(out, in[0], in[1], in[2], in[3]), n, 1);
    STEP_(ccal_sigma_f2_eq28(out + 1, in[0], in[1], in[2], in[3]), n, 2);
    STEP_(ccal_sigma_rz2_eq31(out + 2, out[0], in[0]), n, 3);
    return CCAL_OK;
}
static ccal_status a_optimal_eq27(const ccal_real *in, ccal_real *out, int *n)
{
    int it;
    *n = 1;
    return ccal_optimal_depth_ratio_eq27(out, &it, in[0]);
}
static ccal_status a_stereo(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 5;
    return ccal_stereo_depth(out, out + 1, out + 2, out + 3, out + 4, in[0], in[1], in[2], in[3], in[4]);
}
static ccal_status a_twoplane(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_twoplane s;
    ccal_camera c;
    ccal_real X[3], ext, cov[100];
    memset(&c, 0, sizeof c);
    *n = 0;
    STEP_(ccal_twoplane_make(&s, in[0], in[1], in[2], 3), n, 0);
    out[(*n)++] = s.Tz;
    out[(*n)++] = s.Tc;
    STEP_(ccal_twoplane_point(X, &s, ccal_twoplane_count(&s) - 1), n, *n);
    put(out, n, X, 3);
    STEP_(ccal_twoplane_camera(&c, &s), n, *n);
    put(out, n, c.t, 3);
    STEP_(ccal_twoplane_near_extent(&ext, &s), n, *n);
    out[(*n)++] = ext;
    STEP_(ccal_twoplane_covariance(cov, &ws, &s, in[3]), n, *n);
    put(out, n, cov, 40);
    return CCAL_OK;
}

/* ---- triangulate, dlt, kaneko ---- */
static ccal_status a_triangulate(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_camera c[2];
    ccal_tri_result r;
    ccal_real X[3], cov[9];
    memset(c, 0, sizeof c);
    cam_from(&c[0], in);
    c[1] = c[0];
    c[1].t[0] = in[10];
    *n = 0;
    STEP_(ccal_triangulate_linear(X, c, in + 11, 2), n, 0);
    put(out, n, X, 3);
    STEP_(ccal_triangulate(X, cov, &r, c, in + 11, 2, in[15], NULL, 0, 0), n, *n);
    put(out, n, X, 3);
    put(out, n, cov, 9);
    out[(*n)++] = r.rms_px;
    out[(*n)++] = r.angle_rad;
    return CCAL_OK;
}
static ccal_status a_line_fit3(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 9;
    return ccal_line_fit3(out, out + 3, out + 6, out + 7, out + 8, in, 4);
}
static ccal_status a_stats(const ccal_real *in, ccal_real *out, int *n)
{
    unsigned char flag[1];
    int count = 0;
    *n = 0;
    STEP_(ccal_chi2_sf(out, in[0], 5), n, 1);
    *n = 1;
    return ccal_outlier_flags(flag, &count, in + 1, NULL, 1, in[3], (ccal_real)0.01);
}
static ccal_status a_p3p(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_real rv[3 * CCAL_P3P_MAX], tv[3 * CCAL_P3P_MAX];
    int ns = 0;
    ccal_status s = ccal_p3p(rv, tv, &ns, in, in + 9);
    *n = 0;
    if (s == CCAL_OK) {
        put(out, n, rv, 3 * ns);
        put(out, n, tv, 3 * ns);
    }
    return s;
}
static ccal_status a_planar(const ccal_real *in, ccal_real *out, int *n)
{
    static ccal_pnp_ws pws;
    ccal_camera cam, sol[2];
    ccal_real rms[2];
    int ns = 0, k;
    ccal_status s;
    memset(&cam, 0, sizeof cam);
    cam.cu = 320;
    cam.cv = 240;
    cam.f = 500;
    cam.p = 1;
    s = ccal_pose_planar(sol, rms, &ns, &pws, &cam, in, in + 12, 4);
    *n = 0;
    for (k = 0; s == CCAL_OK && k < ns; k++) {
        put(out, n, sol[k].r, 3);
        put(out, n, sol[k].t, 3);
        out[(*n)++] = rms[k];
    }
    return s;
}
static ccal_status a_epnp(const ccal_real *in, ccal_real *out, int *n)
{
    static ccal_pnp_ws pws;
    ccal_camera cam;
    ccal_real rms = 0;
    ccal_status s;
    memset(&cam, 0, sizeof cam);
    cam.cu = 320;
    cam.cv = 240;
    cam.f = 500;
    cam.p = 1;
    s = ccal_pose_epnp(&cam, &rms, &pws, in, in + 18, 6);
    *n = 0;
    if (s == CCAL_OK) {
        put(out, n, cam.r, 3);
        put(out, n, cam.t, 3);
        out[(*n)++] = rms;
    }
    return s;
}
static ccal_status a_dlt(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_dlt_ws dws;
    ccal_real L[11], rms, skew;
    ccal_camera c;
    ccal_kaneko_camera kc;
    memset(&c, 0, sizeof c);
    *n = 0;
    STEP_(ccal_dlt_solve(L, &rms, &dws, in, in + 18, 6), n, 0);
    put(out, n, L, 11);
    out[(*n)++] = rms;
    if (ccal_dlt_camera(&c, &skew, L) == CCAL_OK) {
        out[(*n)++] = c.f;
        out[(*n)++] = skew;
        put(out, n, c.t, 3);
    } /* (a status of the decomposition is the camera's, not the input's) */
    if (ccal_dlt_kaneko(&kc, L) == CCAL_OK) {
        put(out, n, kc.O, 3);
        out[(*n)++] = kc.B;
    }
    return CCAL_OK;
}
static ccal_status a_kaneko_project(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_kaneko_camera kc;
    memcpy(kc.O, in, sizeof kc.O);
    kc.theta = in[3];
    kc.phi = in[4];
    kc.alpha = in[5];
    kc.B = in[6];
    *n = 22;
    return ccal_kaneko_project(&kc, in[7], in + 8, out, out + 2, out + 16);
}
static ccal_status a_compensated(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_kaneko_camera A, B;
    int it;
    memcpy(A.O, in, sizeof A.O);
    A.theta = in[3];
    A.phi = in[4];
    A.alpha = in[5];
    A.B = in[6];
    B = A;
    B.O[0] = in[7];
    *n = 7;
    return ccal_triangulate_compensated(out, out + 3, &it, &A, &B, in + 8, in + 10, R_(255.5), 0);
}
static ccal_status a_wire_px(const ccal_real *in, ccal_real *out, int *n)
{
    int32_t q;
    ccal_status s = ccal_wire_from_px(&q, in[0]);
    *n = 0;
    if (s == CCAL_OK) {
        out[0] = ccal_wire_to_px(q);
        *n = 1;
    }
    return s;
}
static ccal_status a_match(const ccal_real *in, ccal_real *out, int *n)
{
    int assign[3], m, amb, k;
    ccal_status s = ccal_match(assign, &m, &amb, in, 3, in + 6, 3, in[12]);
    *n = 0;
    (void)out;
    if (s == CCAL_OK) {
        for (k = 0; k < 3; k++) {
            assert_true(assign[k] >= -1 && assign[k] < 3);
        }
    }
    return s;
}

/* ---- calib, stats ---- */
/* in: 4 target points (x, y) then their pixels */
static ccal_status a_homography(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_real X[12];
    int k;
    for (k = 0; k < 4; k++) {
        X[3 * k] = in[2 * k];
        X[3 * k + 1] = in[2 * k + 1];
        X[3 * k + 2] = 0;
    }
    *n = 9;
    return ccal_homography(out, X, in + 8, 4);
}
/* in: 3 homographies of a 640 x 480 camera */
static ccal_status a_zhang(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_camera c;
    ccal_status s;
    memset(&c, 0, sizeof c);
    s = ccal_calib_zhang(&c, in, 3, 640, 480);
    out[0] = c.cu;
    out[1] = c.cv;
    out[2] = c.f;
    out[3] = c.p;
    *n = 4;
    return s;
}
static ccal_status a_f_sf(const ccal_real *in, ccal_real *out, int *n)
{
    *n = 1;
    return ccal_f_sf(out, in[0], 5, 20);
}
/* in: the pixels of a 3 x 2 grid of 0.1 m in three views (no lens, 640 x
 * 480): the intrinsics, the poses, the RMS, the intrinsics' sigmas, then
 * the ray error at the image centre */
static ccal_status a_calibrate(const ccal_real *in, ccal_real *out, int *n)
{
    static ccal_calib_ws cws;
    static ccal_calib_result res;
    ccal_real X[18], poses[18];
    ccal_calib_view v[3];
    const ccal_real mid[2] = {320, 240};
    ccal_camera c;
    int k;
    for (k = 0; k < 6; k++) {
        X[3 * k] = R_(0.1) * (ccal_real)(k % 3);
        X[3 * k + 1] = R_(0.1) * (ccal_real)(k / 3);
        X[3 * k + 2] = 0;
    }
    for (k = 0; k < 3; k++) {
        v[k].X = X;
        v[k].uv = in + 12 * k;
        v[k].n = 6;
    }
    memset(&c, 0, sizeof c);
    c.width = 640;
    c.height = 480;
    *n = 0;
    STEP_(ccal_calibrate(&c, poses, &res, &cws, v, 3, NULL), n, 0);
    out[0] = c.cu;
    out[1] = c.cv;
    out[2] = c.f;
    out[3] = c.p;
    *n = 4;
    put(out, n, poses, 18);
    put(out, n, &res.rms_px, 1);
    put(out, n, res.sigma, 4);
    STEP_(ccal_calib_ray_sigma(out + *n, &c, res.cov, mid), n, *n);
    *n += 1;
    return CCAL_OK;
}
/* in: a pixel, a camera's cu cv f p (no lens) and the diagonal of their
 * covariance */
static ccal_status a_ray_sigma(const ccal_real *in, ccal_real *out, int *n)
{
    ccal_real C[CCAL_CALIB_NINTR * CCAL_CALIB_NINTR];
    ccal_camera c;
    int k;
    memset(&c, 0, sizeof c);
    memset(C, 0, sizeof C);
    c.cu = in[2];
    c.cv = in[3];
    c.f = in[4];
    c.p = in[5];
    for (k = 0; k < 4; k++) {
        C[k * (CCAL_CALIB_NINTR + 1)] = in[6 + k];
    }
    *n = 1;
    return ccal_calib_ray_sigma(out, &c, C, in);
}

/* nominal values: rotations from angles written out, cameras in front */
#define ROT_A 0.93575480327791882, -0.30293271340263711, -0.18054007669439776, 0.28316496056507373, 0.95058061790609139, -0.12733457491763028, 0.21019170595074288, 0.06803131640494002, 0.97529030895304569 /* Rodrigues of (0.1, -0.2, 0.3) */
static const entry table[] = {
    {"ccal_rot_x", a_rot_x, 1, {0.3}, 0},
    {"ccal_fukada_rot", a_fukada_rot, 3, {0.1, 0.2, 0.3}, 0},
    {"ccal_kaneko_rot", a_kaneko_rot, 3, {-3.11, -0.133, 0.08}, 0},
    {"ccal_nomura_rot", a_nomura_rot, 3, {0.1, 0.2, 0.3}, 0},
    {"ccal_fukada_angles", a_fukada_angles, 9, {ROT_A}, 0},
    {"ccal_kaneko_angles", a_kaneko_angles, 9, {ROT_A}, 0},
    {"ccal_nomura_angles", a_nomura_angles, 9, {ROT_A}, 0},
    {"ccal_rodrigues", a_rodrigues, 3, {0.1, -0.2, 0.3}, 0},
    {"ccal_rodrigues_inv", a_rodrigues_inv, 9, {ROT_A}, 0},
    {"ccal_rigid_*", a_rigid, 15, {ROT_A, 0.1, 0.2, 3, 1, 2, 3}, 0},
    {"ccal_camera_project", a_project, 13, {320, 240, 500, 1.01, 0.1, -0.2, 0.05, 0.1, 0.2, 3, 0.3, -0.2, 1}, 0},
    {"ccal_lens_*", a_lens, 11, {0, -0.25, 0.08, 0.001, -0.0005, 0.01, 0, 0, 0, 0.3, -0.2}, 0x1C1ul},
    {"ccal_lens_* (rational)", a_lens, 11, {1, -0.2, 0.05, 0.001, 0.001, 0, 0.1, 0.01, 0.001, 0.3, -0.2}, 0x1ul},
    {"ccal_lens_* (fisheye)", a_lens, 11, {2, 0.05, -0.01, 0.002, -0.0005, 0, 0, 0, 0, 0.3, -0.2}, 0x1E1ul},
    {"ccal_camera_project_full/normalise", a_project_lens, 18,
     {320, 240, 500, 1.01, 0.1, -0.2, 0.05, 0.1, 0.2, 3, -0.25, 0.08, 0.001, -0.0005, 0.01, 0.3, -0.2, 1}, 0},
    {"ccal_camera_to/from_fukada, centre_cov", a_cam_adapters, 10, {320, 240, 500, 1.01, 0.1, -0.2, 0.05, 0.1, 0.2, 3}, 0},
    {"ccal_camera_to/from_kaneko/nomura", a_cam_papers, 12,
     {255.5, 255.5, 790, 1, 0.1, -0.2, 0.05, 0.1, 0.2, 3, 255.5, 320}, 0},
    {"ccal_line_fit", a_line_fit, 8, {0, 0, 1, 1.1, 2, 1.9, 3, 3.05}, 0},
    {"ccal_image_centre", a_image_centre, 12, {10, 10, 20, 20, 30, 30, -10, 10, -20, 20, -30, 30}, 0},
    {"ccal_rat_single", a_rat_single, 6, {0, 0, 100, 95, 10, 10}, 0},
    {"ccal_f_two_images", a_f_two_images, 11, {-50, -40, 50, 40, -60, -48, 60, 48, 10, 8, 100}, 0},
    {"ccal_rat_physical", a_rat_physical, 4, {6.4, 4.8, 52, 52}, 0},
    {"ccal_corner_edge_direction", a_edge_direction, 6, {1, 0.1, 2, 0.2, 3, 0.31}, 0},
    {"ccal_corner_rotation", a_corner_rotation, 6, {0.99, 0.12, 0.02, 0.99, -0.97, 0.23}, 0},
    {"ccal_corner_rotation_known_f", a_corner_rotation_known_f, 9, {5, 3, 0.99, 0.12, 0.02, 0.99, -0.97, 0.23, 4000}, 0},
    {"ccal_corner_r1w", a_r1w, 13, {ROT_A, 0.1, 0.05, 0.02, 0.01}, 0},
    /* from the synthetic pan/tilt scene of test_corner.c */
    {"ccal_corner_psi_from_trials", a_psi_trials, 8, {-81.430625686024101, 109.17793343464449, -0.087266462599716474,
                                                      212.06311205399524, 109.31689080662362, -0.20943951023931956,
                                                      629.04894081919997, 110.89762048095761}, 0},
    {"ccal_corner_phi_from_trials", a_phi_trials, 6, {109.13504866183997, 3441.0000000003197, 0.069813170079773182,
                                                      344.93668566922042, 0.15707963267948966, 644.72252064335953}, 0},
    {"ccal_corner_psi_phi_known_f", a_psi_phi_known_f, 3, {-90, 110, 4000}, 0},
    {"ccal_twopoint_frame4/3", a_frame4, 21, {ROT_A, 150, -50, 0, 0, -50, 150, 57, -70, -150, -60, 0.02, 0.03}, 0},
    {"ccal_twopoint_back", a_twopoint_back, 19, {ROT_A, -1600, 450, -1900, 10, 20, 30, 4000, 50, 0.01, 0.02}, 0},
    {"ccal_visual_line_*", a_visual_line, 7, {1, 1, 4.8, 1, 0, 0, 1e-6}, 0},
    {"ccal_sigma_*", a_closed_forms, 4, {4.8, 1.6, 0.14, 1.5e-5}, 0},
    {"ccal_optimal_depth_ratio_eq27", a_optimal_eq27, 1, {0.14}, 0},
    {"ccal_stereo_depth", a_stereo, 5, {0.1, 0.1, -0.1, 1e-6, 1e-6}, 0},
    {"ccal_twoplane_*", a_twoplane, 4, {1.5, 1.6, 0.2, 1e-6}, 0},
    {"ccal_triangulate*", a_triangulate, 16, {320, 240, 500, 1, 0, 0, 0, 0.2, 0, 2, -0.2, 352, 245, 302, 245, 0.5}, 0},
    {"ccal_line_fit3", a_line_fit3, 12, {0, 0, 0, 1, 1.1, 0.9, 2, 1.9, 2.1, 3, 3.05, 2.95}, 0},
    {"ccal_dlt_*", a_dlt, 30, {0, 0, 1, 1, 0, 0, 0, 1, 0, 1, 1, 1, 0.5, 0.2, 2, 0.3, 0.8, 0.4,
                               100, 120, 180, 115, 110, 60, 190, 50, 140, 95, 150, 30}, 0},
    {"ccal_kaneko_project", a_kaneko_project, 11, {1.46, 9.72, 1.84, -3.11, -0.133, 0.08, 790, 255.5, 0.75, 0, 1.09}, 0},
    {"ccal_triangulate_compensated", a_compensated, 12, {1.46, 9.72, 1.84, -3.11, -0.133, 0.08, 790, 1.9, 334.4557, 204.9195, 370.3090, 202.1329}, 0},
    {"ccal_wire_from_px/to_px", a_wire_px, 1, {123.456}, 0},
    {"ccal_chi2_sf, ccal_outlier_flags", a_stats, 4, {7.5, 0.3, -0.2, 0.5}, 0},
    {"ccal_pose_planar", a_planar, 20, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 257.5, 177.5, 382.5, 177.5, 257.5, 302.5,
                                        382.5, 302.5}, 0},
    {"ccal_pose_epnp", a_epnp, 30, {0.0, 0.0, 0.0, 1.0, 0.0, 0.2, 0.0, 1.0, 0.5, 1.0, 1.0, -0.4, -1.0, 0.5, 0.9, 0.5, -1.0, -0.7, 320.0, 240.0, 416.15384615384613, 240.0, 320.0, 330.9090909090909, 428.69565217391306, 348.69565217391306, 235.25423728813558, 282.3728813559322, 378.13953488372096, 123.72093023255813}, 0},
    {"ccal_p3p", a_p3p, 15, {0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0, 0, 0.2, 0, 0, 0.18181818181818182}, 0},
    {"ccal_match", a_match, 13, {10, 10, 50, 50, 90, 90, 11, 10, 50, 51, 89, 90, 5}, 0},
    {"ccal_homography", a_homography, 16, {0, 0, 1, 0, 0, 1, 1, 1, 100, 100, 200, 110, 95, 190, 210, 205}, 0},
    /* K = (800, 800, 320, 240) viewing z = 0 turned by (0.3, 0, 0), (0, 0.35, 0), (0.2, -0.25, 0.1) */
    {"ccal_calib_zhang", a_zhang, 27, {800, 94.566466131628658, 240, 0, 835.19404089920624, 200, 0, 0.29552020666133955, 1,
                                       583.42806535650777, 0, 232.72727272727272, -74.814067081189378, 727.27272727272725,
                                       210.90909090909088, -0.31172527950495577, 0, 1, 897.84145760364845,
                                       -41.555289520052256, 252.63157894736844, 126.26748276571136, 867.70512314687028,
                                       189.47368421052633, 0.26867936581943586, 0.19356609080597798, 1}, 0},
    {"ccal_f_sf", a_f_sf, 1, {1.7}, 0},
    /* the same camera and views, the grid's pixels */
    {"ccal_calibrate, ccal_calib_ray_sigma", a_calibrate, 36,
     {240, 200, 320, 200, 400, 200, 242.29630130953564, 275.38132935378997, 320, 275.38132935378997, 397.70369869046436,
      275.38132935378997, 232.72727272727275, 210.90909090909091, 300.43541049386204, 209.97307577440102,
      372.64548968418717, 208.97482461539997, 232.72727272727275, 283.63636363636363, 300.43541049386204,
      285.04038633839849, 372.64548968418717, 286.53776307690003, 252.63157894736844, 189.47368421052633,
      333.45643827141606, 196.81248706607164, 410.15958692798364, 203.77704340551776, 243.75772696414316,
      270.99858289472417, 323.31510205729154, 276.10797892229868, 398.8885847199241, 280.96151829126762}, 0},
    {"ccal_calib_ray_sigma", a_ray_sigma, 10, {100, 50, 320, 240, 800, 1, 0.25, 0.25, 1, 1e-6}, 0},
};

static void test_every_function_every_extreme(void **state)
{
    size_t e;
    int total_ok = 0, total = 0, bad = 0;
    (void)state;
    for (e = 0; e < sizeof table / sizeof table[0]; e++) {
        const entry *t = &table[e];
        ccal_real in[MAXIN], out[MAXOUT];
        int k, v, n = 0, nok = 0, q;
        ccal_status s;
        for (k = 0; k < t->nin; k++) {
            in[k] = (ccal_real)t->nominal[k];
        }
        first_fail_ = CCAL_OK;
        s = t->fn(in, out, &n);
        if (s != CCAL_OK || first_fail_ != CCAL_OK) {
            fail_msg("%s: the nominal call gives %s", t->name, ccal_status_str(s != CCAL_OK ? s : first_fail_));
        }
        for (k = 0; k < t->nin; k++) {
            for (v = 0; v < NEXT; v++) {
                for (q = 0; q < t->nin; q++) {
                    in[q] = (ccal_real)t->nominal[q];
                }
                in[k] = (ccal_real)extremes[v];
                n = 0;
                s = t->fn(in, out, &n);
                total++;
                if (s != CCAL_OK) {
                    continue;
                }
                nok++;
                for (q = 0; q < n; q++) {
                    if (!isfinite(out[q])) {
                        print_message("VIOLATION %s: input %d = %g gives CCAL_OK with output %d = %g\n", t->name,
                                      k, extremes[v], q, (double)out[q]);
                        bad++;
                        break;
                    }
                }
            }
        }
        total_ok += nok;
    }
    print_message("%d functions' groups, %d extreme calls, %d of them OK with finite outputs\n",
                  (int)(sizeof table / sizeof table[0]), total, total_ok);
    assert_int_equal(bad, 0);
}

/* Non-finite inputs are CCAL_E_INVALID (status.h), one input at a time:
 * NaN, +Inf and -Inf in each real input of each group, every element of
 * every array (a check over too short a length fails here). */
static void test_every_function_non_finite(void **state)
{
    static const double nonfinite[3] = {NAN, INFINITY, -INFINITY};
    size_t e;
    int total = 0, bad = 0;
    (void)state;
    for (e = 0; e < sizeof table / sizeof table[0]; e++) {
        const entry *t = &table[e];
        ccal_real in[MAXIN], out[MAXOUT];
        int k, v, q, n;
        for (k = 0; k < t->nin; k++) {
            if ((t->unused >> k) & 1ul) {
                continue;
            }
            for (v = 0; v < 3; v++) {
                ccal_status s;
                for (q = 0; q < t->nin; q++) {
                    in[q] = (ccal_real)t->nominal[q];
                }
                in[k] = (ccal_real)nonfinite[v];
                first_fail_ = CCAL_OK;
                n = 0;
                s = t->fn(in, out, &n);
                if (s == CCAL_OK) {
                    s = first_fail_;
                }
                total++;
                if (s != CCAL_E_INVALID) {
                    print_message("VIOLATION %s: input %d = %g gives %s\n", t->name, k, nonfinite[v],
                                  ccal_status_str(s));
                    bad++;
                }
            }
        }
    }
    print_message("%d non-finite calls\n", total);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_function_every_extreme),
        cmocka_unit_test(test_every_function_non_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
