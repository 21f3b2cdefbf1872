/* SPDX-License-Identifier: MIT */
/* Host test helper for tests/tools/test-lens-opencv.py. Per input line:
 *   "model k1 .. k8 x y": ccal_lens_distort of (x, y), then
 *     ccal_lens_undistort of the result; prints
 *     "check_status r_valid xd0 xd1 Jx(4) Jk(16) undistort_status xn0 xn1 iterations"
 *   "c model k1 .. k8 cu cv f p r0 r1 r2 t0 t1 t2 X0 X1 X2": ccal_camera_project_full,
 *     then ccal_camera_normalise of the pixel; prints
 *     "status u v J_intr(8) J_pose(12) J_point(6) J_dist(16) normalise_status xn0 xn1"
 * (%.17g). The first output line names the precision ("real double"). */
#include <stdio.h>
#include <string.h>

#include "ccal/camera.h"

static void put(const ccal_real *v, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        printf(" %.17g", (double)v[i]);
    }
}

static int lens_line(const char *line)
{
    double v[11];
    ccal_lens L;
    ccal_real xn[2], xd[2] = {0, 0}, Jx[4] = {0, 0, 0, 0}, Jk[2 * CCAL_LENS_NK], back[2] = {0, 0}, rv = 0;
    int m, i, it = 0;
    ccal_status cs, us = CCAL_E_INVALID;
    if (sscanf(line, "%d %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &m, &v[0], &v[1], &v[2], &v[3], &v[4],
               &v[5], &v[6], &v[7], &v[8], &v[9]) != 11) {
        return 0;
    }
    memset(&L, 0, sizeof L);
    memset(Jk, 0, sizeof Jk);
    L.model = (ccal_lens_model)m;
    for (i = 0; i < CCAL_LENS_NK; i++) {
        L.k[i] = (ccal_real)v[i];
    }
    xn[0] = (ccal_real)v[8];
    xn[1] = (ccal_real)v[9];
    cs = ccal_lens_check(&L, &rv);
    if (cs == CCAL_OK && ccal_lens_distort(&L, xn, xd, Jx, Jk) == CCAL_OK) {
        us = ccal_lens_undistort(&L, rv, xd, back, 50, &it);
    }
    printf("%d %.17g %.17g %.17g", (int)cs, (double)rv, (double)xd[0], (double)xd[1]);
    put(Jx, 4);
    put(Jk, 2 * CCAL_LENS_NK);
    printf(" %d %.17g %.17g %d\n", (int)us, (double)back[0], (double)back[1], it);
    return 1;
}

static int camera_line(const char *line)
{
    double v[22];
    ccal_camera c;
    ccal_camera_prep prep;
    ccal_real X[3], uv[2] = {0, 0}, Ji[8], Jp[12], Jx[6], Jd[2 * CCAL_LENS_NK], xn[2] = {0, 0};
    int m, i, n = 0;
    ccal_status s, ns = CCAL_E_INVALID;
    const char *q = line + 1;
    if (sscanf(q, "%d%n", &m, &n) != 1) {
        return 0;
    }
    q += n;
    for (i = 0; i < 21; i++) {
        if (sscanf(q, "%lf%n", &v[i], &n) != 1) {
            return 0;
        }
        q += n;
    }
    memset(&c, 0, sizeof c);
    memset(Ji, 0, sizeof Ji);
    memset(Jp, 0, sizeof Jp);
    memset(Jx, 0, sizeof Jx);
    memset(Jd, 0, sizeof Jd);
    c.lens.model = (ccal_lens_model)m;
    for (i = 0; i < CCAL_LENS_NK; i++) {
        c.lens.k[i] = (ccal_real)v[i];
    }
    c.cu = (ccal_real)v[8];
    c.cv = (ccal_real)v[9];
    c.f = (ccal_real)v[10];
    c.p = (ccal_real)v[11];
    for (i = 0; i < 3; i++) {
        c.r[i] = (ccal_real)v[12 + i];
        c.t[i] = (ccal_real)v[15 + i];
        X[i] = (ccal_real)v[18 + i];
    }
    s = ccal_camera_prepare(&prep, &c);
    if (s == CCAL_OK) {
        s = ccal_camera_project_full(&prep, X, uv, Ji, Jp, Jx, Jd);
    }
    if (s == CCAL_OK) {
        ns = ccal_camera_normalise(&prep, uv, xn, 50, NULL);
    }
    printf("%d %.17g %.17g", (int)s, (double)uv[0], (double)uv[1]);
    put(Ji, 8);
    put(Jp, 12);
    put(Jx, 6);
    put(Jd, 2 * CCAL_LENS_NK);
    printf(" %d %.17g %.17g\n", (int)ns, (double)xn[0], (double)xn[1]);
    return 1;
}

int main(void)
{
    char line[2048];
    printf("real %s\n", CCAL_REAL_IS_FLOAT ? "float" : "double");
    while (fgets(line, sizeof line, stdin) != NULL) {
        if (!(line[0] == 'c' ? camera_line(line) : lens_line(line))) {
            fprintf(stderr, "lens_probe: bad line\n");
            return 2;
        }
    }
    return fflush(stdout) == 0 && !ferror(stdout) ? 0 : 1;
}
