/* Host test helper for tests/tools/test-lens-opencv.py: per input line
 * "model k1 .. k8 x y" it distorts (x, y) with ccal_lens_distort and
 * undistorts the result with ccal_lens_undistort, and prints
 * "check_status r_valid xd0 xd1 Jx(4) Jk(16) undistort_status xn0 xn1 iterations"
 * (%.17g). The first output line names the precision ("real double"). */
#include <stdio.h>
#include <string.h>

#include "ccal/lens.h"

int main(void)
{
    char line[1024];
    printf("real %s\n", CCAL_REAL_IS_FLOAT ? "float" : "double");
    while (fgets(line, sizeof line, stdin) != NULL) {
        double v[11];
        ccal_lens L;
        ccal_real xn[2], xd[2] = {0, 0}, Jx[4] = {0, 0, 0, 0}, Jk[2 * CCAL_LENS_NK], back[2] = {0, 0}, rv = 0;
        int m, i, it = 0;
        ccal_status cs, us = CCAL_E_INVALID;
        if (sscanf(line, "%d %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &m, &v[0], &v[1], &v[2], &v[3], &v[4],
                   &v[5], &v[6], &v[7], &v[8], &v[9]) != 11) {
            fprintf(stderr, "lens_probe: bad line\n");
            return 2;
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
        for (i = 0; i < 4; i++) {
            printf(" %.17g", (double)Jx[i]);
        }
        for (i = 0; i < 2 * CCAL_LENS_NK; i++) {
            printf(" %.17g", (double)Jk[i]);
        }
        printf(" %d %.17g %.17g %d\n", (int)us, (double)back[0], (double)back[1], it);
    }
    return fflush(stdout) == 0 && !ferror(stdout) ? 0 : 1;
}
