/* SPDX-License-Identifier: MIT */
/* ccal-bench: instructions and time per call of pose refinement and of the
 * 10-parameter two-plane calibration on the benchmark data (bench/data).
 * Host program (stdio, heap via the CSV reader). Run it under
 * scripts/bench.sh for instruction counts, beside OpenCV's (bench/ccal-peer). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ccal/ccal.h"
#include "csv.h"
#include "image_file.h"

#define MAXN 256

typedef struct problem {
    int n;
    ccal_real X[MAXN * 3], uv[MAXN * 2];
    ccal_camera start, truth;
    unsigned mask;
} problem;

static ccal_refine_ws WS;

/* "# ... rvec=a,b,c tvec=d,e,f" from the file's comment lines */
static int pose_from_comments(const char *path, double r[3], double t[3])
{
    FILE *f = fopen(path, "r");
    char line[1024];
    int got = 0;
    if (f == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL && line[0] == '#') {
        char *pr = strstr(line, "rvec="), *pt = strstr(line, "tvec=");
        if (pr != NULL && pt != NULL &&
            sscanf(pr, "rvec=%lf,%lf,%lf", &r[0], &r[1], &r[2]) == 3 &&
            sscanf(pt, "tvec=%lf,%lf,%lf", &t[0], &t[1], &t[2]) == 3) {
            got = 1;
            break;
        }
    }
    fclose(f);
    return got ? 0 : -1;
}

static int load(problem *p, const char *dir, const char *name, int calib)
{
    char path[1024];
    csv_table t;
    double r[3], tv[3];
    int cx, cy, cz, cu, cv;
    size_t k;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (pose_from_comments(path, r, tv) != 0) {
        fprintf(stderr, "%s: no 'rvec=... tvec=...' comment\n", path);
        return -1;
    }
    if (csv_read(&t, path) != 0) {
        return -1;
    }
    cx = csv_col(&t, "X");
    cy = csv_col(&t, "Y");
    cz = csv_col(&t, "Z");
    cu = csv_col(&t, "u_noisy");
    cv = csv_col(&t, "v_noisy");
    if (cx < 0 || cy < 0 || cz < 0 || cu < 0 || cv < 0 || t.nrows > MAXN) {
        csv_free(&t);
        return -1;
    }
    p->n = (int)t.nrows;
    for (k = 0; k < t.nrows; k++) {
        double v[5];
        if (csv_double(&t, k, cx, &v[0]) || csv_double(&t, k, cy, &v[1]) || csv_double(&t, k, cz, &v[2]) ||
            csv_double(&t, k, cu, &v[3]) || csv_double(&t, k, cv, &v[4])) {
            csv_free(&t);
            return -1;
        }
        p->X[3 * k] = (ccal_real)v[0];
        p->X[3 * k + 1] = (ccal_real)v[1];
        p->X[3 * k + 2] = (ccal_real)v[2];
        p->uv[2 * k] = (ccal_real)v[3];
        p->uv[2 * k + 1] = (ccal_real)v[4];
    }
    csv_free(&t);
    memset(&p->truth, 0, sizeof p->truth);
    p->truth.cu = 320;
    p->truth.cv = 240;
    p->truth.f = 800;
    p->truth.p = 1;
    for (k = 0; k < 3; k++) {
        p->truth.r[k] = (ccal_real)r[k];
        p->truth.t[k] = (ccal_real)tv[k];
    }
    /* the reference runs' perturbation of the pose */
    p->start = p->truth;
    p->start.r[0] += (ccal_real)0.02;
    p->start.r[1] -= (ccal_real)0.015;
    p->start.r[2] += (ccal_real)0.01;
    p->start.t[0] += (ccal_real)0.05;
    p->start.t[1] -= (ccal_real)0.05;
    p->start.t[2] += (ccal_real)0.2;
    if (calib) {
        p->start.f = 760; /* K_guess: fx = fy = 760, cx = 330, cy = 232 */
        p->start.p = 1;
        p->start.cu = 330;
        p->start.cv = 232;
        p->mask = CCAL_MASK_NOMURA10;
    } else {
        p->mask = CCAL_MASK_POSE;
    }
    return 0;
}

static ccal_status solve(const problem *p, ccal_camera *out, ccal_refine_result *res)
{
    *out = p->start;
    return ccal_refine(out, res, &WS, p->X, p->uv, NULL, p->n, p->mask, NULL, NULL);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 0 when the run converged to the same minimum as a tight solve from the
 * truth, else 1 (the benchmark then fails: a fast wrong answer is not a
 * result). */
static int report(const char *key, const char *name, const problem *p, int calls, int timing)
{
    int bad = 0;
    ccal_camera c;
    ccal_refine_result res;
    ccal_status s = CCAL_OK;
    int k;
    memset(&c, 0, sizeof c);
    for (k = 0; k < calls; k++) {
        s = solve(p, &c, &res);
    }
    printf("%s: n = %d, %d free parameters, status %s, %d iterations, RMS %.4f px per coordinate"
           " (%.4f px per point)\n", name, p->n, res.nfree, ccal_status_str(s), res.iterations,
           (double)res.rms_px, (double)res.rms_px * sqrt(2.0));
    printf("RESULT %s %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g\n", key, (double)c.f, (double)c.p,
           (double)c.cu, (double)c.cv, (double)c.r[0], (double)c.r[1], (double)c.r[2], (double)c.t[0],
           (double)c.t[1], (double)c.t[2]);
    printf("  f %.4f p %.6f cu %.4f cv %.4f  r (%.6f %.6f %.6f)  t (%.6f %.6f %.6f)\n", (double)c.f,
           (double)c.p, (double)c.cu, (double)c.cv, (double)c.r[0], (double)c.r[1], (double)c.r[2],
           (double)c.t[0], (double)c.t[1], (double)c.t[2]);
    {
        /* the same minimum? an independent solve from the true pose with
         * tight tolerances */
        ccal_camera ref = p->truth;
        ccal_refine_result rr;
        ccal_refine_cfg cfg;
        double x[10], y[10], worst = 0;
        memset(&cfg, 0, sizeof cfg);
        cfg.ftol = (ccal_real)1e-15;
        cfg.xtol = (ccal_real)1e-15;
        cfg.max_iter = 200;
        (void)ccal_refine(&ref, &rr, &WS, p->X, p->uv, NULL, p->n, p->mask, &cfg, NULL);
        x[0] = (double)c.cu; x[1] = (double)c.cv; x[2] = (double)c.f; x[3] = (double)c.p;
        y[0] = (double)ref.cu; y[1] = (double)ref.cv; y[2] = (double)ref.f; y[3] = (double)ref.p;
        for (k = 0; k < 3; k++) {
            x[4 + k] = (double)c.r[k]; y[4 + k] = (double)ref.r[k];
            x[7 + k] = (double)c.t[k]; y[7 + k] = (double)ref.t[k];
        }
        for (k = 0; k < 10; k++) {
            double d = fabs(x[k] - y[k]) / (fabs(y[k]) > 1e-3 ? fabs(y[k]) : 1e-3);
            worst = d > worst ? d : worst;
        }
        {
            /* the parameters agree to 4 digits; in float, where a flat valley
             * (f against t_z, or six points' pose) lets them wander by the
             * rounding of the cost, the costs must agree to 1e-4 instead
             * (the cost of pixels near 400 px carries float's rounding of
             * each residual, 2 sum |e| 3e-5 px: about 2e-4 of it for six
             * points of 0.3 px) */
            double dc = fabs((double)res.cost - (double)rr.cost) / (double)rr.cost;
            int same = worst < 5e-5 || (CCAL_REAL_IS_FLOAT && dc < 1e-4);
            printf("  largest relative difference from a tight solve started at the truth: %.1e, cost %.1e (%s)\n",
                   worst, dc, same ? "the same minimum" : "NOT the same minimum");
            bad = !same || s != CCAL_OK || rr.status != CCAL_OK;
        }
    }
    if (timing) {
        int reps = 0;
        double t0 = now_s(), t1;
        do {
            for (k = 0; k < 100; k++) {
                (void)solve(p, &c, &res);
            }
            reps += 100;
            t1 = now_s();
        } while (t1 - t0 < 0.5);
        printf("  time per call: %.2f us (%d calls)\n", 1e6 * (t1 - t0) / reps, reps);
    }
    return bad;
}

/* projection of 100 points (a 10 x 10 grid) through a radtan camera with
 * every Jacobian (intrinsics, pose, point, lens), K times, in one batch call
 * (batch = 1, ccal_camera_project_n, as cv::projectPoints) or one call per
 * point; prints a checksum so the work cannot be optimised away */
static int project100(int calls, int batch)
{
    static ccal_real X[300], out[100 * 46], uv[200], Ji[800], Jp[1200], Jx[600], Jd[100 * 2 * CCAL_LENS_NK];
    ccal_camera c;
    ccal_camera_prep prep;
    double sum = 0;
    int k, call;
    memset(&c, 0, sizeof c);
    c.cu = 320;
    c.cv = 240;
    c.f = 800;
    c.p = 1;
    c.r[0] = (ccal_real)0.1;
    c.r[1] = (ccal_real)-0.2;
    c.r[2] = (ccal_real)0.05;
    c.t[2] = 2;
    c.lens.model = CCAL_LENS_RADTAN;
    c.lens.k[0] = (ccal_real)-0.25;
    c.lens.k[1] = (ccal_real)0.08;
    c.lens.k[2] = (ccal_real)0.001;
    c.lens.k[3] = (ccal_real)-0.0005;
    for (k = 0; k < 100; k++) {
        X[3 * k] = (ccal_real)(-0.45 + 0.1 * (k % 10));
        X[3 * k + 1] = (ccal_real)(-0.45 + 0.1 * (k / 10));
        X[3 * k + 2] = (ccal_real)(0.05 * (k % 3));
    }
    for (call = 0; call < calls; call++) {
        if (ccal_camera_prepare(&prep, &c) != CCAL_OK) {
            return 1;
        }
        if (batch) {
            if (ccal_camera_project_n(&prep, X, 100, uv, Ji, Jp, Jx, Jd, NULL) != CCAL_OK) {
                return 1;
            }
            continue;
        }
        for (k = 0; k < 100; k++) {
            ccal_real *o = out + 46 * k;
            if (ccal_camera_project_full(&prep, X + 3 * k, o, o + 2, o + 10, o + 22, o + 28) != CCAL_OK) {
                return 1;
            }
        }
    }
    if (batch) {
        /* the same layout as the per-point case's, for the same checksum */
        for (k = 0; k < 100; k++) {
            memcpy(out + 46 * k, uv + 2 * k, 2 * sizeof(ccal_real));
            memcpy(out + 46 * k + 2, Ji + 8 * k, 8 * sizeof(ccal_real));
            memcpy(out + 46 * k + 10, Jp + 12 * k, 12 * sizeof(ccal_real));
            memcpy(out + 46 * k + 22, Jx + 6 * k, 6 * sizeof(ccal_real));
            memcpy(out + 46 * k + 28, Jd + 2 * CCAL_LENS_NK * k, 2 * CCAL_LENS_NK * sizeof(ccal_real));
        }
    }
    for (k = 0; k < 100 * 46; k++) {
        sum += (double)out[k];
    }
    printf("projection, 100 points, radtan, every Jacobian, %s: checksum %.6f\n",
           batch ? "one batch call" : "one call per point", sum);
    return 0;
}

/* pose from nothing on pnp_100 (0.5 px noise): EPnP on the clean set
 * (epnp), and RANSAC with 30 % of the points moved (ransac): point k with
 * k % 10 < 3 by 40 + k px in the direction 2.4 k rad, sigma 0.5 px, seed 1.
 * Fails unless RANSAC flags exactly the moved points and EPnP lands within
 * 1e-2 of the truth. */
static ccal_pnp_ws PWS;
static int pose_from_nothing(const problem *p, int calls, int ransac)
{
    static ccal_real uv[MAXN * 2], scratch[MAXN * 5];
    static unsigned char in[MAXN];
    ccal_camera c = p->truth;
    ccal_ransac_result rr;
    ccal_real rms = 0;
    ccal_status s = CCAL_OK;
    int k, call, wrong = 0;
    double d = 0;
    memcpy(uv, p->uv, sizeof(ccal_real) * (size_t)(2 * p->n));
    if (ransac) {
        for (k = 0; k < p->n; k++) {
            if (k % 10 < 3) {
                uv[2 * k] += (ccal_real)((40.0 + k) * cos(2.4 * k));
                uv[2 * k + 1] += (ccal_real)((40.0 + k) * sin(2.4 * k));
            }
        }
    }
    for (call = 0; call < calls; call++) {
        ccal_ransac_cfg cfg;
        c = p->truth;
        memset(c.r, 0, sizeof c.r);
        memset(c.t, 0, sizeof c.t);
        if (ransac) {
            memset(&cfg, 0, sizeof cfg);
            cfg.sigma_px = (ccal_real)0.5;
            cfg.seed = 1;
            s = ccal_pose_ransac(&c, &rr, &PWS, p->X, uv, p->n, &cfg, in, scratch);
        } else {
            s = ccal_pose_epnp(&c, &rms, &PWS, p->X, uv, p->n);
        }
    }
    for (k = 0; k < 3; k++) {
        d = fmax(d, fabs((double)(c.r[k] - p->truth.r[k])));
        d = fmax(d, fabs((double)(c.t[k] - p->truth.t[k])) / 5);
    }
    if (ransac) {
        for (k = 0; k < p->n; k++) {
            wrong += in[k] != (k % 10 >= 3);
        }
        printf("pose from nothing, RANSAC, pnp_100 with 30 %% moved: status %s, %d samples, %d inliers, "
               "%d misclassified, chi2 %.2f / %d, |pose - truth| %.1e\n", ccal_status_str(s), rr.trials,
               rr.n_inliers, wrong, (double)rr.chi2, rr.dof, d);
    } else {
        printf("pose from nothing, EPnP, pnp_100: status %s, rms %.4f px, |pose - truth| %.1e\n",
               ccal_status_str(s), (double)rms, d);
    }
    return s != CCAL_OK || wrong != 0 || d > 1e-2;
}

/* triangulate_100.csv: 100 points seen by two cameras (P1 = K [I | 0], the
 * second from the file's comment), K = [800 0 320; 0 800 240]; the cameras
 * prepared once per call and every point triangulated, linear or refined
 * (Gauss-Newton on the reprojection error, no covariance), or the same
 * through the per-call functions (each camera prepared for every point).
 * Prints a checksum and the largest distance from the true points. */
/* Multi-view calibration on calib_planar_10views.csv (10 views of a 9 x 6
 * board, 0.5 px noise, no lens: OpenCV's flags 232 fix k1 k2 k3 and zero
 * the tangential terms), from the closed-form start, as cv::calibrateCamera
 * is run on it by bench/ccal-peer */
static int calib10(const char *dir, int calls)
{
    static ccal_real X[10][54 * 3], uv[10][54 * 2], poses[60];
    static ccal_calib_ws cws;
    ccal_calib_view views[10];
    ccal_calib_result res;
    ccal_calib_cfg cfg;
    char path[1024];
    csv_table t;
    int col[6], n[10] = {0}, k, call;
    static const char *names[6] = {"view", "X", "Y", "Z", "u_noisy", "v_noisy"};
    ccal_camera c;
    snprintf(path, sizeof path, "%s/calib_planar_10views.csv", dir);
    if (csv_read(&t, path) != 0) {
        return 1;
    }
    for (k = 0; k < 6; k++) {
        col[k] = csv_col(&t, names[k]);
    }
    for (k = 0; k < (int)t.nrows; k++) {
        double v[6];
        int j, q;
        for (j = 0; j < 6; j++) {
            if (col[j] < 0 || csv_double(&t, (size_t)k, col[j], &v[j]) != 0) {
                csv_free(&t);
                return 1;
            }
        }
        q = (int)v[0];
        if (q < 0 || q > 9 || n[q] >= 54) {
            csv_free(&t);
            return 1;
        }
        for (j = 0; j < 3; j++) {
            X[q][3 * n[q] + j] = (ccal_real)v[1 + j];
        }
        uv[q][2 * n[q]] = (ccal_real)v[4];
        uv[q][2 * n[q] + 1] = (ccal_real)v[5];
        n[q]++;
    }
    csv_free(&t);
    for (k = 0; k < 10; k++) {
        views[k].X = X[k];
        views[k].uv = uv[k];
        views[k].n = n[k];
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.free_mask = CCAL_P_CU | CCAL_P_CV | CCAL_P_F | CCAL_P_P;
    for (call = 0; call < calls; call++) {
        memset(&c, 0, sizeof c);
        c.width = 640;
        c.height = 480;
        if (ccal_calibrate(&c, poses, &res, &cws, views, 10, &cfg) != CCAL_OK) {
            fprintf(stderr, "calib10: %s\n", ccal_status_str(res.status));
            return 1;
        }
    }
    printf("multi-view calibration, 10 views: fx %.6f fy %.6f cx %.6f cy %.6f rms %.9f px, %d iterations\n",
           (double)c.f, (double)(c.f * c.p), (double)c.cu, (double)c.cv, (double)res.rms_px, res.iterations);
    printf("RESULT calib10 %.10g %.10g %.10g %.10g\n", (double)c.f, (double)(c.f * c.p), (double)c.cu, (double)c.cv);
    return 0;
}

/* the chessboard (9 x 6) in opencv-doc's left01.jpg, 640 x 480, as
 * bench/ccal-peer runs cv::findChessboardCorners and
 * cv::cornerSubPix on it; the corners' mean printed */
static int chessboard640(int calls)
{
    static ccal_chessboard_ws cws;
    static ccal_real uv[2 * 54];
    image im;
    double mu = 0, mv = 0;
    int k, call;
    memset(&im, 0, sizeof im);
    if (!image_load(&im, "ccal-bench", "/usr/share/doc/opencv-doc/examples/data/left01.jpg")) {
        return 1;
    }
    for (call = 0; call < calls; call++) {
        if (ccal_chessboard_find(uv, NULL, &cws, im.px, im.w, im.h, im.w, 9, 6, NULL) != CCAL_OK) {
            free(im.px);
            fprintf(stderr, "chessboard640: not found\n");
            return 1;
        }
    }
    for (k = 0; k < 54; k++) {
        mu += (double)uv[2 * k] / 54;
        mv += (double)uv[2 * k + 1] / 54;
    }
    printf("chessboard 9 x 6 in left01.jpg: corners' mean (%.4f, %.4f)\n", mu, mv);
    printf("RESULT cb %.6f %.6f\n", mu, mv);
    free(im.px);
    return 0;
}

static int triangulate100(const char *dir, int calls, int refined, int prepared)
{
    static ccal_real X[300], uv[400], out[300];
    char path[1024];
    csv_table t;
    ccal_camera c[2];
    ccal_camera_prep p[2];
    double r2[3], t2[3], sum = 0, worst = 0;
    int k, call, n, col[7];
    static const char *names[7] = {"X", "Y", "Z", "u1_noisy", "v1_noisy", "u2_noisy", "v2_noisy"};
    FILE *f;
    char line[1024];
    snprintf(path, sizeof path, "%s/triangulate_100.csv", dir);
    f = fopen(path, "r");
    if (f == NULL || fgets(line, sizeof line, f) == NULL ||
        sscanf(strstr(line, "rvec=") ? strstr(line, "rvec=") : "", "rvec=%lf,%lf,%lf", &r2[0], &r2[1], &r2[2]) != 3 ||
        sscanf(strstr(line, "tvec=") ? strstr(line, "tvec=") : "", "tvec=%lf,%lf,%lf", &t2[0], &t2[1], &t2[2]) != 3) {
        if (f != NULL) {
            fclose(f);
        }
        fprintf(stderr, "%s: no camera 2 in the first line\n", path);
        return 1;
    }
    fclose(f);
    if (csv_read(&t, path) != 0) {
        return 1;
    }
    for (k = 0; k < 7; k++) {
        col[k] = csv_col(&t, names[k]);
    }
    n = (int)t.nrows;
    for (k = 0; k < n && k < 100; k++) {
        double v[7];
        int q;
        for (q = 0; q < 7; q++) {
            if (col[q] < 0 || csv_double(&t, (size_t)k, col[q], &v[q]) != 0) {
                csv_free(&t);
                return 1;
            }
        }
        for (q = 0; q < 3; q++) {
            X[3 * k + q] = (ccal_real)v[q];
        }
        uv[4 * k] = (ccal_real)v[3];
        uv[4 * k + 1] = (ccal_real)v[4];
        uv[4 * k + 2] = (ccal_real)v[5];
        uv[4 * k + 3] = (ccal_real)v[6];
    }
    csv_free(&t);
    n = n < 100 ? n : 100;
    memset(c, 0, sizeof c);
    for (k = 0; k < 2; k++) {
        c[k].cu = 320;
        c[k].cv = 240;
        c[k].f = 800;
        c[k].p = 1;
    }
    for (k = 0; k < 3; k++) {
        c[1].r[k] = (ccal_real)r2[k];
        c[1].t[k] = (ccal_real)t2[k];
    }
    for (call = 0; call < calls; call++) {
        if (prepared && (ccal_camera_prepare(&p[0], &c[0]) != CCAL_OK || ccal_camera_prepare(&p[1], &c[1]) != CCAL_OK)) {
            return 1;
        }
        for (k = 0; k < n; k++) {
            ccal_tri_result r;
            ccal_status st;
            if (refined) {
                st = prepared ? ccal_triangulate_prepared(out + 3 * k, NULL, &r, p, uv + 4 * k, 2, (ccal_real)0.5, NULL, 0, 0)
                              : ccal_triangulate(out + 3 * k, NULL, &r, c, uv + 4 * k, 2, (ccal_real)0.5, NULL, 0, 0);
            } else {
                st = prepared ? ccal_triangulate_linear_prepared(out + 3 * k, p, uv + 4 * k, 2)
                              : ccal_triangulate_linear(out + 3 * k, c, uv + 4 * k, 2);
            }
            if (st != CCAL_OK) {
                return 1;
            }
        }
    }
    for (k = 0; k < 3 * n; k++) {
        double d = fabs((double)out[k] - (double)X[k]);
        sum += (double)out[k];
        worst = d > worst ? d : worst;
    }
    printf("triangulation, %d points, two cameras, %s, %s: checksum %.9f, largest |X - truth| %.4f\n", n,
           refined ? "refined" : "linear", prepared ? "cameras prepared once" : "per-call functions", sum, worst);
    return worst > 0.5;
}

int main(int argc, char **argv)
{
    const char *dir = "bench/data", *which = "all";
    int calls = 1, timing = 0, i, bad = 0;
    static problem pose22, calib, pose100;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--data") == 0 && i + 1 < argc) {
            dir = argv[++i];
        } else if (strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
            calls = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc) {
            which = argv[++i];
        } else if (strcmp(argv[i], "--time") == 0) {
            timing = 1;
        } else if (strcmp(argv[i], "--help") == 0) {
            printf("usage: ccal-bench [--data DIR] [--case pose6|pose|pose100|calib|calib10|cb|project|project-1|epnp|ransac|tri-linear|tri-refined|tri-linear-1|tri-refined-1|all] [--calls K] [--time]\n"
                   "Runs pose refinement (pnp_22.csv) and the 10-parameter two-plane calibration\n"
                   "(calib_twoplane_1view.csv) K times each and prints the estimate; project:\n"
                   "100 points through a radtan camera with every Jacobian in one batch call\n"
                   "(ccal_camera_project_n), project-1: the same one call per point; --time also\n"
                   "measures the time per call; epnp and ransac: the pose of pnp_100.csv from\n"
                   "nothing (ccal_pose_epnp; ccal_pose_ransac with 30 %% of the points moved);\n"
                   "tri-linear, tri-refined: the 100 points of triangulate_100.csv through two\n"
                   "cameras prepared once (-1: the per-call functions).\n"
                   "Instruction counts: scripts/bench.sh.\n");
            return 0;
        } else {
            fprintf(stderr, "ccal-bench: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (calls < 1) {
        calls = 1;
    }
    {
        static const char *keys[3] = {"pose6", "pose", "pose100"}, *files[3] = {"pnp_6.csv", "pnp_22.csv", "pnp_100.csv"};
        int q;
        for (q = 0; q < 3; q++) {
            if (strcmp(which, "all") == 0 || strcmp(which, keys[q]) == 0) {
                char name[64];
                if (load(&pose22, dir, files[q], 0) != 0) {
                    return 2;
                }
                snprintf(name, sizeof name, "pose refinement, %s", files[q]);
                bad |= report(q == 1 ? "pose22" : keys[q], name, &pose22, calls, timing);
            }
        }
    }
    if (strcmp(which, "all") == 0 || strcmp(which, "cb") == 0) {
        bad |= chessboard640(calls);
    }
    if (strcmp(which, "all") == 0 || strcmp(which, "calib") == 0) {
        if (load(&calib, dir, "calib_twoplane_1view.csv", 1) != 0) {
            return 2;
        }
        bad |= report("calib", "two-plane calibration, 10 parameters", &calib, calls, timing);
    }
    if (strcmp(which, "all") == 0 || strcmp(which, "calib10") == 0) {
        bad |= calib10(dir, calls);
    }
    if (strcmp(which, "all") == 0 || strcmp(which, "project") == 0) {
        bad |= project100(calls, 1);
    }
    if (strcmp(which, "all") == 0 || strcmp(which, "project-1") == 0) {
        bad |= project100(calls, 0);
    }
    {
        static const char *tri[4] = {"tri-linear", "tri-refined", "tri-linear-1", "tri-refined-1"};
        int q;
        for (q = 0; q < 4; q++) {
            if (strcmp(which, "all") == 0 || strcmp(which, tri[q]) == 0) {
                bad |= triangulate100(dir, calls, q % 2, q < 2);
            }
        }
    }
    if (strcmp(which, "all") == 0 || strcmp(which, "epnp") == 0 || strcmp(which, "ransac") == 0) {
        if (load(&pose100, dir, "pnp_100.csv", 0) != 0) {
            return 2;
        }
        if (strcmp(which, "ransac") != 0) {
            bad |= pose_from_nothing(&pose100, calls, 0);
        }
        if (strcmp(which, "epnp") != 0) {
            bad |= pose_from_nothing(&pose100, calls, 1);
        }
    }
    return bad;
}
