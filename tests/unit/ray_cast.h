/* SPDX-License-Identifier: MIT */
/* Pixel rays of a known camera in world coordinates, for the tests'
 * renderers (test_chessboard.c, test_circles.c, corner_scene.h): the lens
 * centre C = -R^T t, and a pixel's ray R^T (xn, 1) through the camera's
 * lens (ccal_camera_normalise); and their 3 x 3 box blur and sensor
 * noise. */
#ifndef TEST_RAY_CAST_H
#define TEST_RAY_CAST_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "ccal/camera.h"
#include "ccal/geom.h"

typedef struct test_rays {
    ccal_camera_prep prep;
    double Rt[9], C[3];
} test_rays;

/* 0 when the camera is unusable */
static inline int test_rays_init(test_rays *r, const ccal_camera *cam)
{
    ccal_real R[9];
    int i, j;
    if (ccal_camera_prepare(&r->prep, cam) != CCAL_OK || ccal_rodrigues(R, NULL, cam->r) != CCAL_OK) {
        return 0;
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            r->Rt[3 * i + j] = (double)R[3 * j + i];
        }
    }
    for (i = 0; i < 3; i++) {
        r->C[i] = -(r->Rt[3 * i] * (double)cam->t[0] + r->Rt[3 * i + 1] * (double)cam->t[1] +
                    r->Rt[3 * i + 2] * (double)cam->t[2]);
    }
    return 1;
}

/* the world direction d of pixel (x, y)'s ray; 0 when it cannot be
 * undistorted */
static inline int test_ray(const test_rays *r, double x, double y, double d[3])
{
    ccal_real px[2], xn[2];
    int k;
    px[0] = (ccal_real)x;
    px[1] = (ccal_real)y;
    if (ccal_camera_normalise(&r->prep, px, xn, 50, NULL) != CCAL_OK) {
        return 0;
    }
    for (k = 0; k < 3; k++) {
        d[k] = r->Rt[3 * k] * (double)xn[0] + r->Rt[3 * k + 1] * (double)xn[1] + r->Rt[3 * k + 2];
    }
    return 1;
}

/* the point (X, Y) where pixel (x, y)'s ray meets the plane Z = 0 ahead of
 * the camera; 0 when it misses */
static inline int test_ray_z0(const test_rays *r, double x, double y, double *X, double *Y)
{
    double d[3], t;
    if (!test_ray(r, x, y, d) || !(fabs(d[2]) > 1e-12)) {
        return 0;
    }
    t = -r->C[2] / d[2];
    if (!(t > 0)) {
        return 0;
    }
    *X = r->C[0] + t * d[0];
    *Y = r->C[1] + t * d[1];
    return 1;
}

/* passes 3 x 3 box blurs of img (w x h, stride w; the border rows and
 * columns kept), each through scratch (stride sstride >= w) */
static inline void test_box_blur(uint8_t *img, uint8_t *scratch, size_t sstride, int w, int h, int passes)
{
    int b, x, y, dx, dy;
    for (b = 0; b < passes; b++) {
        for (y = 0; y < h; y++) {
            memcpy(scratch + sstride * (size_t)y, img + (size_t)w * (size_t)y, (size_t)w);
        }
        for (y = 1; y < h - 1; y++) {
            for (x = 1; x < w - 1; x++) {
                int sum = 0;
                for (dy = -1; dy <= 1; dy++) {
                    for (dx = -1; dx <= 1; dx++) {
                        sum += scratch[sstride * (size_t)(y + dy) + (size_t)(x + dx)];
                    }
                }
                img[(size_t)w * (size_t)y + (size_t)x] = (uint8_t)((sum + 4) / 9);
            }
        }
    }
}

/* img (stride istride) = src (w x h, stride w) plus noise of sd grey
 * levels, rounded and clamped to 0..255. The noise is the sum of four
 * uniform 16-bit numbers from a xorshift64 state *st (Irwin-Hall: near
 * enough a Gaussian for a sensor's, and in single precision: cheap on a
 * Cortex-M4F); sd 0 copies. */
static inline void test_image_noise(uint8_t *img, size_t istride, const uint8_t *src, int w, int h, double sd,
                                    uint64_t *st)
{
    const float k = (float)(sd * 1.7320508075688772 / 65536.0); /* the sum's sd is 65536 / sqrt(3) */
    int x, y;
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            float g = (float)src[(size_t)w * (size_t)y + (size_t)x];
            if (sd > 0) {
                uint64_t r;
                *st ^= *st << 13;
                *st ^= *st >> 7;
                *st ^= *st << 17;
                r = *st;
                g += k * (float)((int32_t)((r & 0xffffu) + ((r >> 16) & 0xffffu) + ((r >> 32) & 0xffffu) +
                                           (r >> 48)) - 131070);
            }
            img[istride * (size_t)y + (size_t)x] = (uint8_t)(g < 0 ? 0 : g > 255 ? 255 : g + 0.5f);
        }
    }
}

#endif /* TEST_RAY_CAST_H */
