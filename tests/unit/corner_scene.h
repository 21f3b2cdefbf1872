/* SPDX-License-Identifier: MIT */
/* A room corner rendered by ray casting, for the tests of the corner photo
 * path (tests/unit/test_cornerimg.c, tests/tools/corner_render.c): the
 * floor z = 0, the wall y = 0 and the wall x = 0 meeting at the world
 * origin (mm), seen from inside the room (x, y, z > 0) by a known camera
 * (ccal_camera: OpenCV's pose and lens), each face its own grey with a
 * smooth texture, dark round marks on the faces, then blur, vignetting and
 * noise. Each face is a square of size_mm from the vertex; beyond it is a
 * plain background. Or (box[2] > 0) a box [0, box[0]] x [0, box[1]] x
 * [0, box[2]] standing on the floor z = 0, seen from outside: its sides
 * y = 0 and x = 0 and its top, the floor around it out to size_mm. A
 * pixel whose four corners see the same surface (a face, a mark, the
 * background) is sampled at its centre; any other gets 16 samples. Pixel
 * centres are at integers. */
#ifndef CORNER_SCENE_H
#define CORNER_SCENE_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ccal/camera.h"
#include "ccal/cornerimg.h"
#include "ccal/geom.h"
#include "ray_cast.h"

#define CS_MAX_MARKS 16

typedef struct corner_scene {
    ccal_camera cam;
    double size_mm;          /* each face's extent from the vertex */
    double face[4];          /* grey of the floor (z = 0), wall (side) y = 0, x = 0, the box's top */
    double box[3];           /* the box's extents (mm); box[2] 0: a room */
    double bg;               /* beyond the faces */
    double target[3];        /* the point looked at (mm) */
    double texture;          /* amplitude (grey) of the faces' texture */
    int nmarks;
    double mark[CS_MAX_MARKS][3]; /* centres, each on a face (one coordinate 0) */
    double mark_r;           /* radius (mm) */
    double mark_grey;
    int blur;                /* 3 x 3 box blurs */
    double noise;            /* grey levels, sd */
    double vignette;         /* brightness falls by this at the frame's corners */
    uint64_t seed;
} corner_scene;

/* pose looking from eye (mm) at target, the camera's x axis level (z_w = 0
 * component of the image's u direction), u right and v down */
static inline void cs_look_at(ccal_camera *c, const double eye[3], const double target[3], double roll)
{
    double z[3], x[3], y[3], n, R[9];
    ccal_real Rr[9];
    int k;
    for (k = 0; k < 3; k++) {
        z[k] = target[k] - eye[k];
    }
    n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (k = 0; k < 3; k++) {
        z[k] /= n;
    }
    /* x = z x up (up = +Z): level, to the right */
    x[0] = z[1];
    x[1] = -z[0];
    x[2] = 0;
    n = sqrt(x[0] * x[0] + x[1] * x[1]);
    x[0] /= n;
    x[1] /= n;
    /* y = z x x: down in the image */
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (k = 0; k < 3; k++) { /* rolled about z by roll */
        const double xr = cos(roll) * x[k] + sin(roll) * y[k], yr = -sin(roll) * x[k] + cos(roll) * y[k];
        R[k] = xr;
        R[3 + k] = yr;
        R[6 + k] = z[k];
    }
    for (k = 0; k < 9; k++) {
        Rr[k] = (ccal_real)R[k];
    }
    (void)ccal_rodrigues_inv(c->r, Rr);
    for (k = 0; k < 3; k++) {
        c->t[k] = (ccal_real)(-(R[3 * k] * eye[0] + R[3 * k + 1] * eye[1] + R[3 * k + 2] * eye[2]));
    }
}

/* the box's face a ray from C along d meets first (0 floor... as face[]:
 * 1 the side y = 0, 2 the side x = 0, 3 the top, 4 a far side), its
 * distance in *t; -1 when it misses the box (slabs) */
static inline int cs_box_hit_(const double box[3], const double C[3], const double d[3], double *t)
{
    double t0 = -1e300, t1 = 1e300;
    int k, ax = -1, low = 0;
    for (k = 0; k < 3; k++) {
        double a, b;
        if (fabs(d[k]) < 1e-12) {
            if (C[k] < 0 || C[k] > box[k]) {
                return -1;
            }
            continue;
        }
        a = (0 - C[k]) / d[k];
        b = (box[k] - C[k]) / d[k];
        if (a > b) {
            const double c = a;
            a = b;
            b = c;
        }
        if (a > t0) {
            t0 = a;
            ax = k;
            low = d[k] > 0; /* entering through the plane at 0 */
        }
        t1 = b < t1 ? b : t1;
    }
    if (ax < 0 || t0 > t1 || t0 <= 0) {
        return -1;
    }
    *t = t0;
    return ax == 2 ? (low ? 0 : 3) : low ? (ax == 1 ? 1 : 2) : 4;
}

/* the grey seen at pixel (x, y); *id the surface: face * 2 (+ 1 on a
 * mark), 15 the background */
static inline double cs_sample_(const corner_scene *s, const test_rays *r, double x, double y, int *id)
{
    double d[3], P[3], best = 1e300, g;
    int k, face = -1, m;
    *id = 15;
    if (!test_ray(r, x, y, d)) {
        return s->bg;
    }
    if (s->box[2] > 0) { /* the box, else the floor around it */
        face = cs_box_hit_(s->box, r->C, d, &best);
        if (face == 4) {
            *id = 8;
            return 0.5 * (s->face[1] + s->face[2]);
        }
        if (face < 0 && d[2] < 0) {
            best = -r->C[2] / d[2];
            face = 0;
        }
    } else { /* leaving the octant through the first plane crossed: floor
              * z = 0 (face 0), wall y = 0 (1), wall x = 0 (2) */
        for (k = 0; k < 3; k++) {
            const int ax = k == 0 ? 2 : k == 1 ? 1 : 0;
            if (d[ax] < 0) {
                const double t = -r->C[ax] / d[ax];
                if (t > 0 && t < best) {
                    best = t;
                    face = k;
                }
            }
        }
    }
    if (face < 0) {
        return s->bg;
    }
    for (k = 0; k < 3; k++) {
        P[k] = r->C[k] + best * d[k];
    }
    P[face == 1 ? 1 : face == 2 ? 0 : 2] = face == 3 ? s->box[2] : 0; /* on the plane exactly */
    for (k = 0; k < 3; k++) { /* within the faces' extent */
        if (s->box[2] > 0 ? k < 2 && fabs(P[k]) > s->size_mm : P[k] < -1e-9 || P[k] > s->size_mm) {
            return s->bg;
        }
    }
    *id = 2 * face;
    for (m = 0; m < s->nmarks; m++) {
        const double dx = P[0] - s->mark[m][0], dy = P[1] - s->mark[m][1], dz = P[2] - s->mark[m][2];
        if (dx * dx + dy * dy + dz * dz < s->mark_r * s->mark_r) {
            *id = 2 * face + 1;
            return s->mark_grey;
        }
    }
    g = s->face[face] +
        s->texture * sin(P[0] / 61.0 + 0.7 * sin(P[1] / 83.0)) * cos(P[2] / 71.0 - P[1] / 97.0 + 0.3 * face);
    return g;
}

static inline double cs_gauss_(uint64_t *st)
{
    double a = 0;
    int k;
    for (k = 0; k < 12; k++) { /* Irwin-Hall: near enough a Gaussian for image noise */
        *st ^= *st >> 12;
        *st ^= *st << 25;
        *st ^= *st >> 27;
        a += (double)((*st * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
    }
    return a - 6;
}

/* renders into img (w x h, stride w); tmp and edge are caller's scratch:
 * w h and (w + 1)(h + 1) bytes (the surface seen at each pixel corner).
 * Returns 0 when the camera is unusable. */
static inline int cs_render(const corner_scene *s, uint8_t *img, uint8_t *tmp, uint8_t *edge)
{
    const int w = (int)s->cam.width, h = (int)s->cam.height;
    test_rays r;
    uint64_t st = s->seed ? s->seed : 1;
    int x, y, k;
    if (!test_rays_init(&r, &s->cam)) {
        return 0;
    }
    for (y = 0; y <= h; y++) {
        for (x = 0; x <= w; x++) {
            int id;
            (void)cs_sample_(s, &r, x - 0.5, y - 0.5, &id);
            edge[(w + 1) * y + x] = (uint8_t)id;
        }
    }
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            const uint8_t *e = edge + (w + 1) * y + x;
            int id;
            double acc;
            if (e[0] != e[1] || e[0] != e[w + 1] || e[0] != e[w + 2]) {
                acc = 0;
                for (k = 0; k < 16; k++) {
                    const double ox = (k + 0.5) / 16 - 0.5, oy = ((5 * k + 3) % 16 + 0.5) / 16 - 0.5;
                    acc += cs_sample_(s, &r, x + ox, y + oy, &id) / 16;
                }
            } else {
                acc = cs_sample_(s, &r, x, y, &id);
            }
            {
                const double dx = (x - 0.5 * (w - 1)) / (0.5 * w), dy = (y - 0.5 * (h - 1)) / (0.5 * w);
                acc *= 1 - s->vignette * (dx * dx + dy * dy) / (1 + (double)h * h / ((double)w * w));
            }
            tmp[w * y + x] = (uint8_t)(acc < 0 ? 0 : acc > 255 ? 255 : acc + 0.5);
        }
    }
    test_box_blur(tmp, img, (size_t)w, w, h, s->blur);
    for (k = 0; k < w * h; k++) {
        const double g = tmp[k] + s->noise * cs_gauss_(&st);
        img[k] = (uint8_t)(g < 0 ? 0 : g > 255 ? 255 : g + 0.5);
    }
    return 1;
}

/* the truth: the vertex's pixel, each axis's unit image direction at the
 * vertex (X, Y, Z; from a step of 1 mm along it) and the marks' centres
 * projected. Returns 0 when a point does not project. */
static inline int cs_truth(const corner_scene *s, double vertex[2], double dirs[3][2], double *marks)
{
    ccal_real X[3] = {0, 0, 0}, uv[2];
    int k, m;
    if (ccal_camera_project(&s->cam, X, uv, NULL, NULL, NULL) != CCAL_OK) {
        return 0;
    }
    vertex[0] = (double)uv[0];
    vertex[1] = (double)uv[1];
    for (k = 0; k < 3; k++) {
        double n;
        X[0] = X[1] = X[2] = 0;
        X[k] = 1;
        if (ccal_camera_project(&s->cam, X, uv, NULL, NULL, NULL) != CCAL_OK) {
            return 0;
        }
        dirs[k][0] = (double)uv[0] - vertex[0];
        dirs[k][1] = (double)uv[1] - vertex[1];
        n = hypot(dirs[k][0], dirs[k][1]);
        dirs[k][0] /= n;
        dirs[k][1] /= n;
    }
    for (m = 0; marks != NULL && m < s->nmarks; m++) {
        for (k = 0; k < 3; k++) {
            X[k] = (ccal_real)s->mark[m][k];
        }
        if (ccal_camera_project(&s->cam, X, uv, NULL, NULL, NULL) != CCAL_OK) {
            return 0;
        }
        marks[2 * m] = (double)uv[0];
        marks[2 * m + 1] = (double)uv[1];
    }
    return 1;
}

/* a scene for the tests: w x h, f px, the eye at eye (mm) looking at a
 * point 0.3 m above the vertex along the room's diagonal, 6 marks */
static inline corner_scene cs_default(int w, int h, double f, const double eye[3])
{
    static const double marks[6][3] = {{600, 0, 500},  {1300, 0, 1100}, {0, 700, 400},
                                       {0, 1400, 1000}, {700, 900, 0},   {1400, 500, 0}};
    corner_scene s;
    memset(&s, 0, sizeof s);
    s.target[0] = s.target[1] = 300;
    s.target[2] = 500;
    s.cam.width = w;
    s.cam.height = h;
    s.cam.f = (ccal_real)f;
    s.cam.p = 1;
    s.cam.cu = (ccal_real)(0.5 * (w - 1));
    s.cam.cv = (ccal_real)(0.5 * (h - 1));
    cs_look_at(&s.cam, eye, s.target, 0);
    s.size_mm = 4000;
    s.face[0] = 120;
    s.face[1] = 200;
    s.face[2] = 160;
    s.bg = 90;
    s.texture = 6;
    s.nmarks = 6;
    memcpy(s.mark, marks, sizeof marks);
    s.mark_r = 60;
    s.mark_grey = 25;
    s.seed = 7;
    return s;
}

/* a box for the tests: an 800 mm cube, the eye at eye (x, y < 0) looking
 * at (150, 150, 250), two marks of 50 mm radius on each side and two on the floor
 * in front of them (docs/corner-photo.md's box frame) */
static inline corner_scene cs_box(int w, int h, double f, const double eye[3])
{
    static const double marks[6][3] = {{250, 0, 550}, {600, 0, 250},  {0, 300, 300},
                                       {0, 650, 600}, {1100, -450, 0}, {-450, 1100, 0}};
    corner_scene s = cs_default(w, h, f, eye);
    s.target[0] = s.target[1] = 150;
    s.target[2] = 250;
    cs_look_at(&s.cam, eye, s.target, 0);
    s.box[0] = s.box[1] = s.box[2] = 800;
    s.size_mm = 3000;
    s.face[0] = 110;
    s.face[1] = 180;
    s.face[2] = 150;
    s.face[3] = 215;
    s.mark_r = 50;
    memcpy(s.mark, marks, sizeof marks);
    return s;
}

/* Today's path set up on a matched corner (ccal/cornerimg.h): every
 * matched mark a point (X, uv4 raw, centred on (cu, cv)), cand[] them all,
 * the matched junction's vertex the origin's image, the match's rotation, square pixels.
 * Returns the number of points. */
static inline int cs_setup(ccal_corner_setup *setup, ccal_real *Xm, ccal_real *uv4, int *cand,
                           const ccal_cornerimg_result *res, const ccal_cornerimg_match_t *m, const ccal_real *X,
                           int nknown, double cu, double cv)
{
    int k, n = 0;
    for (k = 0; k < nknown; k++) {
        if (m->det[k] >= 0) {
            uv4[2 * n] = res->mark[m->det[k]][0] - (ccal_real)cu;
            uv4[2 * n + 1] = res->mark[m->det[k]][1] - (ccal_real)cv;
            memcpy(Xm + 3 * n, X + 3 * k, 3 * sizeof(ccal_real));
            cand[n] = n;
            n++;
        }
    }
    memset(setup, 0, sizeof *setup);
    setup->n = n;
    setup->X = Xm;
    setup->uv4 = uv4;
    setup->rat = 1;
    setup->origin4[0] = res->junction[m->junction].vertex[0] - (ccal_real)cu;
    setup->origin4[1] = res->junction[m->junction].vertex[1] - (ccal_real)cv;
    memcpy(setup->R4w, m->R, sizeof setup->R4w);
    setup->method = CCAL_TWOPOINT_FULL;
    return n;
}

#endif /* CORNER_SCENE_H */
