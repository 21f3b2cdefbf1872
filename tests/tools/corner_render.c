/* SPDX-License-Identifier: MIT */
/* corner_render: a room corner rendered by tests/unit/corner_scene.h, for
 * the tool tests. Host test program (uses the heap).
 *   corner_render OUT.pgm MARKS.csv W H F EYE_X EYE_Y EYE_Z ROLL_DEG BLUR NOISE VIGNETTE K1 SEED [box]
 * (box: cs_box's 800 mm box seen from outside, else cs_default's room)
 * writes the frame (binary PGM), the marks (id,X,Y,Z) and prints the truth
 * as JSON: {"vertex": [u, v], "edges": {"x": [du, dv], ...}, "marks":
 * [[u, v], ...], "fx", "fy", "cx", "cy", "rvec", "tvec", "eye"}. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "corner_scene.h"

int main(int argc, char **argv)
{
    corner_scene s;
    double eye[3], v[2], d[3][2], m[2 * CS_MAX_MARKS];
    uint8_t *img, *tmp, *edge;
    int w, h, k;
    FILE *f;
    if (argc != 15 && !(argc == 16 && strcmp(argv[15], "box") == 0)) {
        (void)fprintf(stderr, "usage: corner_render OUT.pgm MARKS.csv W H F EYE_X EYE_Y EYE_Z ROLL_DEG BLUR NOISE "
                              "VIGNETTE K1 SEED [box]\n");
        return 2;
    }
    w = atoi(argv[3]);
    h = atoi(argv[4]);
    for (k = 0; k < 3; k++) {
        eye[k] = atof(argv[6 + k]);
    }
    if (w < 16 || h < 16 || w > 4096 || h > 4096) {
        return 2;
    }
    s = argc == 16 ? cs_box(w, h, atof(argv[5]), eye) : cs_default(w, h, atof(argv[5]), eye);
    cs_look_at(&s.cam, eye, s.target, atof(argv[9]) * 3.14159265358979323846 / 180);
    s.blur = atoi(argv[10]);
    s.noise = atof(argv[11]);
    s.vignette = atof(argv[12]);
    if (atof(argv[13]) != 0) {
        s.cam.lens.model = CCAL_LENS_RADTAN;
        s.cam.lens.k[0] = (ccal_real)atof(argv[13]);
    }
    s.seed = (uint64_t)atoi(argv[14]);
    img = malloc((size_t)w * (size_t)h);
    tmp = malloc((size_t)w * (size_t)h);
    edge = malloc((size_t)(w + 1) * (size_t)(h + 1));
    if (img == NULL || tmp == NULL || edge == NULL || !cs_render(&s, img, tmp, edge) || !cs_truth(&s, v, d, m)) {
        return 1;
    }
    f = fopen(argv[1], "wb");
    if (f == NULL || fprintf(f, "P5 %d %d 255\n", w, h) < 0 || fwrite(img, 1, (size_t)w * (size_t)h, f) != (size_t)w * (size_t)h ||
        fclose(f) != 0) {
        return 1;
    }
    f = fopen(argv[2], "w");
    if (f == NULL) {
        return 1;
    }
    (void)fprintf(f, "id,X,Y,Z\n");
    for (k = 0; k < s.nmarks; k++) {
        (void)fprintf(f, "%d,%.1f,%.1f,%.1f\n", 10 + k, s.mark[k][0], s.mark[k][1], s.mark[k][2]);
    }
    if (fclose(f) != 0) {
        return 1;
    }
    printf("{\"vertex\": [%.6f, %.6f], \"edges\": {\"x\": [%.6f, %.6f], \"y\": [%.6f, %.6f], \"z\": [%.6f, %.6f]}, "
           "\"marks\": [",
           v[0], v[1], d[0][0], d[0][1], d[1][0], d[1][1], d[2][0], d[2][1]);
    for (k = 0; k < s.nmarks; k++) {
        printf("%s[%.6f, %.6f]", k ? ", " : "", m[2 * k], m[2 * k + 1]);
    }
    printf("], \"fx\": %.6f, \"fy\": %.6f, \"cx\": %.6f, \"cy\": %.6f, \"rvec\": [%.9f, %.9f, %.9f], "
           "\"tvec\": [%.6f, %.6f, %.6f], \"eye\": [%.3f, %.3f, %.3f]}\n",
           (double)s.cam.f, (double)(s.cam.f * s.cam.p), (double)s.cam.cu, (double)s.cam.cv, (double)s.cam.r[0],
           (double)s.cam.r[1], (double)s.cam.r[2], (double)s.cam.t[0], (double)s.cam.t[1], (double)s.cam.t[2],
           eye[0], eye[1], eye[2]);
    free(img);
    free(tmp);
    free(edge);
    return 0;
}
