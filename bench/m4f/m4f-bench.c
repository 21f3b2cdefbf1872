/* SPDX-License-Identifier: MIT */
/* Instructions on the Cortex-M4F (QEMU's MPS2-AN386 run with -icount
 * shift=6: every instruction advances the virtual clock by 64 ns, and
 * SysTick, on the 25 MHz processor clock, ticks every 40 ns, so an
 * instruction is 1.6 ticks; SysTick's interrupt counts its 24-bit wraps)
 * of the hot paths on the benchmark data, as bench/ccal-bench runs them on
 * the host:
 *   corner_pairs  Fukada's exp. 1: the rotation from the corner's three
 *                 edges and all 36 two-point pairs of the 9 candidate
 *                 points (ccal_corner_rotation, ccal_corner_screen);
 *   pose6, pose22, pose100
 *                 ccal_refine of the pose on pnp_N from the true pose
 *                 moved as ccal-bench moves it (6 parameters);
 *   calib         ccal_refine of 10 parameters on the two-plane view from
 *                 ccal-bench's start;
 *   calib10       ccal_calibrate on the 10 planar views from nothing;
 *   project       100 points through a radtan camera with every Jacobian
 *                 (ccal_camera_project_n);
 *   epnp, ransac  pose from nothing on pnp_100 (ccal_pose_epnp; and
 *                 ccal_pose_ransac with 30 % of the points moved);
 *   tri_linear, tri_refined
 *                 the 100 points of triangulate_100 through two prepared
 *                 cameras (ccal_triangulate_linear_prepared,
 *                 ccal_triangulate_prepared).
 * Prints "RESULT m4f_<case>_instr N" lines (scripts/bench.sh) and each
 * case's figures; exits 1 when a case's answer is wrong. Without -icount
 * the counts are not instructions (the program says so when the clock
 * looks free-running). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ccal/ccal.h"
#include "m4f_clock.h"
#define PI_D 3.14159265358979323846 /* as the unit tests' test_util.h */
#include "fukada_fixture.h"
#include "calib1.h"
#include "calib10.h"
#include "pnp100.h"
#include "pnp22.h"
#include "pnp6.h"
#include "tri100.h"

static ccal_refine_ws ws;

static int corner_pairs(long *n)
{
    static const int cand_ids[9] = {2, 3, 4, 8, 11, 12, 14, 15, 17};
    static fk_exp e;
    ccal_corner_setup s;
    ccal_corner_rotation_t r;
    ccal_corner_pair_t pairs[36];
    ccal_real d[6];
    int cand[9], np = 0, best = -1, k;
    uint64_t a, b;
    fk_exp_init(&e, 1);
    for (k = 0; k < 9; k++) {
        cand[k] = cand_ids[k] - 1;
    }
    a = ticks_();
    fk_axis_dirs(d, &e);
    if (ccal_corner_rotation(&r, d) != CCAL_OK) {
        return 1;
    }
    fk_setup(&s, &e, r.R);
    if (ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, NULL) != CCAL_OK || np != 36) {
        return 1;
    }
    b = ticks_();
    *n = instr_(a, b);
    printf("corner_pairs: %d pairs, best pair %d\n", np, best);
    return 0;
}

/* a pnp_N or two-plane set: X (n,3) and the noisy pixels (n,2) from the
 * generated rows (ncol columns, X at column x0, u at x0 + 3) */
static void load_(ccal_real *X, ccal_real *uv, const double *pts, int n, int ncol, int x0)
{
    int k, j;
    for (k = 0; k < n; k++) {
        for (j = 0; j < 3; j++) {
            X[3 * k + j] = (ccal_real)pts[ncol * k + x0 + j];
        }
        uv[2 * k] = (ccal_real)pts[ncol * k + x0 + 3];
        uv[2 * k + 1] = (ccal_real)pts[ncol * k + x0 + 4];
    }
}

/* K = [800 0 320; 0 800 240] and the pose (r, t) */
static ccal_camera camera_(const double r[3], const double t[3])
{
    ccal_camera c;
    int k;
    memset(&c, 0, sizeof c);
    c.cu = 320;
    c.cv = 240;
    c.f = 800;
    c.p = 1;
    for (k = 0; k < 3; k++) {
        c.r[k] = (ccal_real)r[k];
        c.t[k] = (ccal_real)t[k];
    }
    return c;
}

/* ccal_refine from the true pose moved as ccal-bench moves it; calib: the
 * 10 parameters from ccal-bench's K_guess (760, 760, 330, 232) */
static int refine_case(long *n, const char *name, const double *pts, int np, int ncol, int x0,
                       const double r[3], const double t[3], int calib)
{
    static ccal_real X[3 * 256], uv[2 * 256];
    static const ccal_real moved[6] = {0.02f, -0.015f, 0.01f, 0.05f, -0.05f, 0.2f};
    ccal_camera c = camera_(r, t);
    ccal_refine_result res;
    ccal_status st;
    uint64_t a, b;
    int k;
    load_(X, uv, pts, np, ncol, x0);
    for (k = 0; k < 3; k++) {
        c.r[k] += moved[k];
        c.t[k] += moved[3 + k];
    }
    if (calib) {
        c.f = 760;
        c.cu = 330;
        c.cv = 232;
    }
    a = ticks_();
    st = ccal_refine(&c, &res, &ws, X, uv, NULL, np, calib ? CCAL_MASK_NOMURA10 : CCAL_MASK_POSE, NULL, NULL);
    b = ticks_();
    *n = instr_(a, b);
    printf("%s: %s, %d trial steps, cost %.6g from %.6g, rms %.4f px, f %.3f r (%.6f %.6f %.6f) t (%.6f %.6f %.6f)\n",
           name, ccal_status_str(st), res.iterations, (double)res.cost, (double)res.cost0, (double)res.rms_px,
           (double)c.f, (double)c.r[0], (double)c.r[1], (double)c.r[2], (double)c.t[0], (double)c.t[1],
           (double)c.t[2]);
    return st != CCAL_OK;
}

/* ccal_calibrate on the 10 planar views (flags 232: no lens), from the
 * closed-form start */
static int calib10(long *n)
{
    static ccal_real X[10][54 * 3], uv[10][54 * 2], poses[60];
    static ccal_calib_ws cws;
    ccal_calib_view views[10];
    ccal_calib_result res;
    ccal_calib_cfg cfg;
    ccal_camera c;
    ccal_status st;
    int cnt[10] = {0}, k;
    uint64_t a, b;
    for (k = 0; k < CALIB10_N; k++) {
        const int q = (int)calib10_pts[k][0];
        if (q < 0 || q > 9 || cnt[q] >= 54) {
            return 1;
        }
        load_(X[q] + 3 * cnt[q], uv[q] + 2 * cnt[q], calib10_pts[k], 1, CALIB10_NCOL, 1);
        cnt[q]++;
    }
    for (k = 0; k < 10; k++) {
        views[k].X = X[k];
        views[k].uv = uv[k];
        views[k].n = cnt[k];
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.free_mask = CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P;
    memset(&c, 0, sizeof c);
    c.width = 640;
    c.height = 480;
    a = ticks_();
    st = ccal_calibrate(&c, poses, &res, &cws, views, 10, &cfg);
    b = ticks_();
    *n = instr_(a, b);
    printf("calib10: %s, %d iterations, rms %.4f px, fx %.3f fy %.3f cx %.3f cy %.3f\n", ccal_status_str(st),
           res.iterations, (double)res.rms_px, (double)c.f, (double)(c.f * c.p), (double)c.cu, (double)c.cv);
    return st != CCAL_OK;
}

/* 100 points (a 10 x 10 grid) through ccal-bench's radtan camera, every
 * Jacobian, one batch call */
static int project(long *n)
{
    static ccal_real X[300], uv[200], Ji[800], Jp[1200], Jx[600], Jd[100 * 2 * CCAL_LENS_NK];
    static const double r[3] = {0.1, -0.2, 0.05}, t[3] = {0, 0, 2};
    ccal_camera c = camera_(r, t);
    ccal_camera_prep prep;
    ccal_status st;
    double sum = 0;
    int k;
    uint64_t a, b;
    c.lens.model = CCAL_LENS_RADTAN;
    c.lens.k[0] = -0.25f;
    c.lens.k[1] = 0.08f;
    c.lens.k[2] = 0.001f;
    c.lens.k[3] = -0.0005f;
    for (k = 0; k < 100; k++) {
        X[3 * k] = (ccal_real)(-0.45 + 0.1 * (k % 10));
        X[3 * k + 1] = (ccal_real)(-0.45 + 0.1 * (k / 10));
        X[3 * k + 2] = (ccal_real)(0.05 * (k % 3));
    }
    memset(&prep, 0, sizeof prep);
    a = ticks_();
    st = ccal_camera_prepare(&prep, &c);
    if (st == CCAL_OK) {
        st = ccal_camera_project_n(&prep, X, 100, uv, Ji, Jp, Jx, Jd, NULL);
    }
    b = ticks_();
    *n = instr_(a, b);
    for (k = 0; k < 200; k++) {
        sum += (double)uv[k];
    }
    printf("project: %s, 100 points, every Jacobian, sum of the pixels %.3f\n", ccal_status_str(st), sum);
    return st != CCAL_OK;
}

/* pose from nothing on pnp_100: EPnP on the set, or RANSAC with point k,
 * k % 10 < 3, moved by 40 + k px in the direction 2.4 k rad (sigma 0.5 px,
 * seed 1); wrong unless RANSAC flags exactly the moved points and the pose
 * is within 1e-2 of the truth */
static int pose_from_nothing(long *n, int ransac)
{
    static ccal_real X[300], uv[200], scratch[100 * 5];
    static unsigned char in[100];
    static ccal_pnp_ws pws;
    ccal_camera c = camera_(pnp100_rvec, pnp100_tvec);
    ccal_ransac_result rr;
    ccal_real rms = 0;
    ccal_status st;
    double d = 0;
    int k, wrong = 0;
    uint64_t a, b;
    load_(X, uv, &pnp100_pts[0][0], PNP100_N, PNP100_NCOL, 0);
    if (ransac) {
        for (k = 0; k < PNP100_N; k++) {
            if (k % 10 < 3) {
                uv[2 * k] += (ccal_real)((40.0 + k) * cos(2.4 * k));
                uv[2 * k + 1] += (ccal_real)((40.0 + k) * sin(2.4 * k));
            }
        }
    }
    memset(c.r, 0, sizeof c.r);
    memset(c.t, 0, sizeof c.t);
    a = ticks_();
    if (ransac) {
        ccal_ransac_cfg cfg;
        memset(&cfg, 0, sizeof cfg);
        cfg.sigma_px = 0.5f;
        cfg.seed = 1;
        st = ccal_pose_ransac(&c, &rr, &pws, X, uv, PNP100_N, &cfg, in, scratch);
    } else {
        st = ccal_pose_epnp(&c, &rms, &pws, X, uv, PNP100_N);
    }
    b = ticks_();
    *n = instr_(a, b);
    for (k = 0; k < 3; k++) {
        const double dr = fabs((double)c.r[k] - pnp100_rvec[k]), dt = fabs((double)c.t[k] - pnp100_tvec[k]) / 5;
        d = dr > d ? dr : d;
        d = dt > d ? dt : d;
    }
    if (ransac) {
        for (k = 0; k < PNP100_N; k++) {
            wrong += in[k] != (k % 10 >= 3);
        }
        printf("ransac: %s, %d samples, %d inliers, %d misclassified, |pose - truth| %.1e\n", ccal_status_str(st),
               rr.trials, rr.n_inliers, wrong, d);
    } else {
        printf("epnp: %s, rms %.4f px, |pose - truth| %.1e\n", ccal_status_str(st), (double)rms, d);
    }
    return st != CCAL_OK || wrong != 0 || d > 1e-2;
}

/* the 100 points of triangulate_100 through its two cameras (P1 = K [I|0],
 * camera 2 from the file's comment), prepared once; linear or refined
 * (Gauss-Newton, no covariance); wrong beyond 0.5 from the truth */
static int triangulate(long *n, int refined)
{
    static ccal_real uv[400], out[300];
    static const double zero[3] = {0, 0, 0};
    ccal_camera c[2];
    ccal_camera_prep p[2];
    ccal_status st = CCAL_OK;
    double worst = 0;
    int k, j;
    uint64_t a, b;
    c[0] = camera_(zero, zero);
    c[1] = camera_(tri100_rvec, tri100_tvec);
    for (k = 0; k < TRI100_N; k++) {
        for (j = 0; j < 4; j++) {
            uv[4 * k + j] = (ccal_real)tri100_pts[k][3 + j];
        }
    }
    memset(p, 0, sizeof p);
    a = ticks_();
    for (j = 0; j < 2 && st == CCAL_OK; j++) {
        st = ccal_camera_prepare(&p[j], &c[j]);
    }
    for (k = 0; k < TRI100_N && st == CCAL_OK; k++) {
        ccal_tri_result r;
        st = refined ? ccal_triangulate_prepared(out + 3 * k, NULL, &r, p, uv + 4 * k, 2, 0.5f, NULL, 0, 0)
                     : ccal_triangulate_linear_prepared(out + 3 * k, p, uv + 4 * k, 2);
    }
    b = ticks_();
    *n = instr_(a, b);
    for (k = 0; k < 3 * TRI100_N; k++) {
        const double d = fabs((double)out[k] - tri100_pts[k / 3][k % 3]);
        worst = d > worst ? d : worst;
    }
    printf("tri_%s: %s, 100 points, largest |X - truth| %.4f\n", refined ? "refined" : "linear",
           ccal_status_str(st), worst);
    return st != CCAL_OK || worst > 0.5;
}

int main(void)
{
    static const char *names[] = {"corner_pairs", "pose6", "pose22", "pose100", "calib", "calib10",
                                  "project", "epnp", "ransac", "tri_linear", "tri_refined"};
    enum { NC = sizeof names / sizeof names[0] };
    long cnt[NC], idle;
    uint64_t a, b;
    int bad = 0, q;
    clock_start_();
    a = ticks_();
    b = ticks_();
    idle = instr_(a, b); /* the reading itself: a few instructions */
    bad |= corner_pairs(&cnt[0]);
    bad |= refine_case(&cnt[1], "pose6", &pnp6_pts[0][0], PNP6_N, PNP6_NCOL, 0, pnp6_rvec, pnp6_tvec, 0);
    bad |= refine_case(&cnt[2], "pose22", &pnp22_pts[0][0], PNP22_N, PNP22_NCOL, 0, pnp22_rvec, pnp22_tvec, 0);
    bad |= refine_case(&cnt[3], "pose100", &pnp100_pts[0][0], PNP100_N, PNP100_NCOL, 0, pnp100_rvec, pnp100_tvec, 0);
    bad |= refine_case(&cnt[4], "calib", &calib1_pts[0][0], CALIB1_N, CALIB1_NCOL, 1, calib1_rvec, calib1_tvec, 1);
    bad |= calib10(&cnt[5]);
    bad |= project(&cnt[6]);
    bad |= pose_from_nothing(&cnt[7], 0);
    bad |= pose_from_nothing(&cnt[8], 1);
    bad |= triangulate(&cnt[9], 0);
    bad |= triangulate(&cnt[10], 1);
    for (q = 0; q < NC; q++) {
        printf("RESULT m4f_%s_instr %ld\n", names[q], cnt[q] - idle);
    }
    printf("(two back-to-back clock readings: %ld instructions%s)\n", idle,
           idle > 40 || idle < 1 ? " -- not run with -icount shift=6: the counts are not instructions" : "");
    return bad;
}
