/* SPDX-License-Identifier: MIT */
/* The photo -> camera path on the Cortex-M4F (QEMU's MPS2-AN386 with
 * -icount shift=6, counted as m4f-bench.c counts): a 320 x 240 room corner
 * rendered here by tests/unit/corner_scene.h (not counted), then, counted,
 * ccal_cornerimg_find (vertex, edges, marks), ccal_cornerimg_match (which
 * edge is which axis, which mark which), ccal_corner_rotation on the
 * matched axes, ccal_corner_screen over every pair of matched marks and
 * ccal_corner_refine of the best over all of them: the camera. Built
 * against the library compiled for 320 x 240 frames
 * (CCAL_CORNERIMG_MAX_WIDTH 320, CCAL_CORNERIMG_MAX_POINTS 768,
 * CCAL_DETECT_MAX_RUNS 256, CCAL_DETECT_MAX_BLOBS 32; bench/m4f/meson.build).
 * Prints "RESULT m4f_corner_photo_instr N" and "RESULT
 * m4f_corner_photo_bytes N" (the workspaces and arrays the path needs
 * beyond the frame, stack not included: docs/embedded.md has the stack);
 * exits 1 when the camera is more than 1 % off the rendering camera. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ccal/ccal.h"
#include "m4f_clock.h"
#include "corner_scene.h"

enum { W = 320, H = 240 };

/* the path's memory: the refinement comes after the image work, so their
 * workspaces share it */
static union {
    ccal_cornerimg_ws img;
    ccal_refine_ws ref;
} mem;
#define ws mem.img
#define rws mem.ref
static ccal_corner_pair_t pairs[6 * 5 / 2]; /* the scene's 6 marks */
static ccal_real Xm[3 * CS_MAX_MARKS], uv4[2 * CS_MAX_MARKS];
/* the frame, and the renderer's scratch */
static uint8_t img[W * H], tmp[W * H], edge[(W + 1) * (H + 1)];


int main(void)
{
    static ccal_cornerimg_result res;
    static ccal_cornerimg_match_t m;
    const double eye[3] = {2600, 2000, 1500}, target[3] = {300, 300, 500};
    corner_scene s = cs_default(W, H, 280, eye);
    ccal_real X[3 * CS_MAX_MARKS];
    ccal_corner_setup setup;
    ccal_corner_screen_cfg cfg;
    ccal_corner_refined_t ref;
    int k, n = 0, cand[CS_MAX_MARKS], np = 0, best = -1, bad = 0;
    long cnt, idle;
    uint64_t a, b;
    double dC = 0, dist = 0;
    cs_look_at(&s.cam, eye, target, 5 * 3.14159265358979323846 / 180);
    s.blur = 1;
    s.noise = 2;
    s.vignette = 0.3;
    if (!cs_render(&s, img, tmp, edge)) {
        return 1;
    }
    for (k = 0; k < 3 * s.nmarks; k++) {
        X[k] = (ccal_real)s.mark[k / 3][k % 3];
    }
    clock_start_();
    a = ticks_();
    b = ticks_();
    idle = instr_(a, b);
    a = ticks_();
    if (ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL) != CCAL_OK ||
        ccal_cornerimg_match(&m, &ws, &res, X, s.nmarks, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0) != CCAL_OK) {
        printf("corner_photo: not found (%d lines, %d marks)\n", res.lines, res.nmarks);
        return 1;
    }
    n = cs_setup(&setup, Xm, uv4, cand, &res, &m, X, s.nmarks, 159.5, 119.5);
    memset(&cfg, 0, sizeof cfg);
    cfg.t_min_mm = (ccal_real)1e-3;
    if (ccal_corner_screen(pairs, (int)(sizeof pairs / sizeof pairs[0]), &np, &best, &setup, cand, n, &cfg) !=
            CCAL_OK ||
        ccal_corner_refine(&ref, &rws, &setup, &pairs[best], 4, NULL) != CCAL_OK) {
        printf("corner_photo: no camera\n");
        return 1;
    }
    b = ticks_();
    cnt = instr_(a, b) - idle;
    for (k = 0; k < 3; k++) {
        dC += ((double)ref.fk.pose.T[k] - eye[k]) * ((double)ref.fk.pose.T[k] - eye[k]);
        dist += eye[k] * eye[k];
    }
    dC = sqrt(dC / dist);
    bad = !(fabs((double)ref.fk.fx / 280 - 1) <= 0.01 && dC <= 0.01);
    printf("corner_photo: vertex (%.2f, %.2f), %d edge points, %d marks, %d matched, %d pairs; f %.2f (280), "
           "lens centre (%.1f, %.1f, %.1f) mm (%.3f %% off)%s\n",
           (double)res.junction[m.junction].vertex[0], (double)res.junction[m.junction].vertex[1], res.points,
           res.nmarks, m.matched, np, (double)ref.fk.fx,
           (double)ref.fk.pose.T[0], (double)ref.fk.pose.T[1], (double)ref.fk.pose.T[2], 100 * dC,
           bad ? ": WRONG" : "");
    printf("RESULT m4f_corner_photo_instr %ld\n", cnt);
    printf("RESULT m4f_corner_photo_bytes %ld\n",
           (long)(sizeof mem + sizeof pairs + sizeof Xm + sizeof uv4 + sizeof res + sizeof m));
    printf("(%ld B: ccal_cornerimg_ws %ld sharing with ccal_refine_ws %ld, the pairs %ld, the result and the "
           "match %ld, the marks' arrays %ld)\n",
           (long)(sizeof mem + sizeof pairs + sizeof Xm + sizeof uv4 + sizeof res + sizeof m), (long)sizeof ws,
           (long)sizeof rws, (long)sizeof pairs, (long)(sizeof res + sizeof m), (long)(sizeof Xm + sizeof uv4));
    return bad;
}
