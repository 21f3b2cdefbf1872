/* SPDX-License-Identifier: MIT */
/* The README's first example, built by the plain (no Meson) recipe of the
 * README: Table 2, point 2 seen by camera A of Kaneko & Ikemoto 2002. */
#include <math.h>
#include <stdio.h>

#include <ccal/ccal.h>

int main(void)
{
    ccal_kaneko_camera kc = {{1.46, 9.72, 1.84}, -3.11, -0.133, 0.08, 790};
    ccal_camera cam;
    ccal_real X[3] = {0.75, 0.0, 1.09}, uv[2];
    if (ccal_camera_from_kaneko(&cam, &kc, CCAL_KANEKO_BOARD_CENTRE) != CCAL_OK ||
        ccal_camera_project(&cam, X, uv, NULL, NULL, NULL) != CCAL_OK) {
        (void)fprintf(stderr, "hello: the projection failed\n");
        return 1;
    }
    if (printf("cornercal %s (%s): uv = (%.3f, %.3f)\n", CCAL_VERSION_STRING,
               CCAL_REAL_IS_FLOAT ? "float" : "double", (double)uv[0], (double)uv[1]) < 0) {
        return 1;
    }
    /* Table 2 prints 334.456, 204.920 (the camera's rounded parameters give
     * these within 0.02 px) */
    return fabs((double)uv[0] - 334.456) < 0.02 && fabs((double)uv[1] - 204.920) < 0.02 ? 0 : 1;
}
