/* SPDX-License-Identifier: MIT */
/* Host test helper for tests/tools/test-ccal-pose.py. Per input line:
 *   15 numbers "X1 Y1 Z1 X2 Y2 Z2 X3 Y3 Z3 x1 y1 x2 y2 x3 y3" (world
 *     points, normalised image points): ccal_p3p; prints "status n" and
 *     then n lines "r0 r1 r2 t0 t1 t2";
 *   "P n fx fy cx cy k1 k2 p1 p2 k3" then n points "X Y Z u v" (Z = 0):
 *     ccal_pose_planar through that radtan camera; prints "status n" and
 *     then n lines "r0 r1 r2 t0 t1 t2 rms_px";
 *   "E ..." the same for ccal_pose_epnp (one pose)
 * (%.17g). The first output line names the precision ("real double"). Host
 * helper: reads with stdio, the planar points on the heap. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/pnp.h"

static ccal_pnp_ws ws;

static int planar_line(char *line)
{
    double v[9];
    int n, i, k, ns = 0, off = 0;
    ccal_camera cam, sol[2];
    ccal_real rms[2], *X, *uv;
    ccal_status s;
    char *p = line + 1;
    if (sscanf(p, "%d %lf %lf %lf %lf %lf %lf %lf %lf %lf%n", &n, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
               &v[6], &v[7], &v[8], &off) != 10 || n < 1 || n > 100000) {
        return 0;
    }
    p += off;
    memset(&cam, 0, sizeof cam);
    cam.f = (ccal_real)v[0];
    cam.p = (ccal_real)(v[1] / v[0]);
    cam.cu = (ccal_real)v[2];
    cam.cv = (ccal_real)v[3];
    cam.lens.model = CCAL_LENS_RADTAN;
    for (k = 0; k < 5; k++) {
        cam.lens.k[k] = (ccal_real)v[4 + k];
    }
    X = malloc((size_t)n * 3 * sizeof *X);
    uv = malloc((size_t)n * 2 * sizeof *uv);
    if (X == NULL || uv == NULL) {
        free(X);
        free(uv);
        return 0;
    }
    for (i = 0; i < n; i++) {
        double q[5];
        if (sscanf(p, "%lf %lf %lf %lf %lf%n", &q[0], &q[1], &q[2], &q[3], &q[4], &off) != 5) {
            free(X);
            free(uv);
            return 0;
        }
        p += off;
        for (k = 0; k < 3; k++) {
            X[3 * i + k] = (ccal_real)q[k];
        }
        uv[2 * i] = (ccal_real)q[3];
        uv[2 * i + 1] = (ccal_real)q[4];
    }
    if (line[0] == 'E') {
        sol[0] = cam;
        s = ccal_pose_epnp(&sol[0], &rms[0], &ws, X, uv, n);
        ns = 1;
    } else {
        s = ccal_pose_planar(sol, rms, &ns, &ws, &cam, X, uv, n);
    }
    (void)printf("%d %d\n", (int)s, s == CCAL_OK ? ns : 0);
    for (k = 0; s == CCAL_OK && k < ns; k++) {
        (void)printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", (double)sol[k].r[0], (double)sol[k].r[1],
                     (double)sol[k].r[2], (double)sol[k].t[0], (double)sol[k].t[1], (double)sol[k].t[2],
                     (double)rms[k]);
    }
    free(X);
    free(uv);
    return 1;
}

int main(void)
{
    static char line[1 << 16];
    (void)printf("real %s\n", CCAL_REAL_IS_FLOAT ? "float" : "double");
    while (fgets(line, sizeof line, stdin) != NULL) {
        double v[15];
        ccal_real X[9], xn[6], rv[3 * CCAL_P3P_MAX], tv[3 * CCAL_P3P_MAX];
        int i, k, n = 0;
        ccal_status s;
        if (line[0] == 'P' || line[0] == 'E') {
            if (!planar_line(line)) {
                (void)fprintf(stderr, "p3p_probe: a bad planar line\n");
                return 2;
            }
            continue;
        }
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2],
                   &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12], &v[13],
                   &v[14]) != 15) {
            (void)fprintf(stderr, "p3p_probe: a line of 15 numbers expected\n");
            return 2;
        }
        for (i = 0; i < 9; i++) {
            X[i] = (ccal_real)v[i];
        }
        for (i = 0; i < 6; i++) {
            xn[i] = (ccal_real)v[9 + i];
        }
        s = ccal_p3p(rv, tv, &n, X, xn);
        (void)printf("%d %d\n", (int)s, s == CCAL_OK ? n : 0);
        for (k = 0; s == CCAL_OK && k < n; k++) {
            for (i = 0; i < 3; i++) {
                (void)printf("%.17g ", (double)rv[3 * k + i]);
            }
            (void)printf("%.17g %.17g %.17g\n", (double)tv[3 * k], (double)tv[3 * k + 1], (double)tv[3 * k + 2]);
        }
    }
    return 0;
}
