/* SPDX-License-Identifier: MIT */
/* Host test helper for tests/tools/test-ccal-pose.py. Per input line of 15
 * numbers "X1 Y1 Z1 X2 Y2 Z2 X3 Y3 Z3 x1 y1 x2 y2 x3 y3" (world points,
 * normalised image points): ccal_p3p; prints "status n" and then n lines
 * "r0 r1 r2 t0 t1 t2" (%.17g). The first output line names the precision
 * ("real double"). */
#include <stdio.h>

#include "ccal/pnp.h"

int main(void)
{
    char line[1024];
    (void)printf("real %s\n", CCAL_REAL_IS_FLOAT ? "float" : "double");
    while (fgets(line, sizeof line, stdin) != NULL) {
        double v[15];
        ccal_real X[9], xn[6], rv[3 * CCAL_P3P_MAX], tv[3 * CCAL_P3P_MAX];
        int i, k, n = 0;
        ccal_status s;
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
