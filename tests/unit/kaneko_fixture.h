/* SPDX-License-Identifier: MIT */
/* Kaneko & Ikemoto 2002's worked example set up for the tests. */
#ifndef CCAL_TEST_KANEKO_FIXTURE_H
#define CCAL_TEST_KANEKO_FIXTURE_H

#include "ccal/kaneko.h"
#include "kaneko2002.h"

typedef struct kx {
    ccal_kaneko_camera cams[2];
    ccal_real Xk[9], Xu[6];
    ccal_kaneko_obs obs[10];
    ccal_kaneko_problem pb;
} kx;

static inline void kx_truth_camera(ccal_kaneko_camera *c, int j)
{
    c->O[0] = (ccal_real)kaneko_cameras[j][0];
    c->O[1] = (ccal_real)kaneko_cameras[j][1];
    c->O[2] = (ccal_real)kaneko_cameras[j][2];
    c->theta = (ccal_real)kaneko_cameras[j][3];
    c->phi = (ccal_real)kaneko_cameras[j][4];
    c->alpha = (ccal_real)kaneko_cameras[j][5];
    c->B = (ccal_real)kaneko_cameras[j][6];
}

/* The start: the truth moved by 5 cm, 3 cm in position, 0.01 rad in each
 * angle, +1 % in B; the unknown points by 5 cm in each coordinate.
 * pixel: 0 the 6-digit data, 1 the whole-pixel data of Table 2. */
static inline void kx_init(kx *e, int pixel)
{
    int i, j, k, n = 0;
    for (j = 0; j < 2; j++) {
        kx_truth_camera(&e->cams[j], j);
        e->cams[j].O[0] += (ccal_real)0.05;
        e->cams[j].O[1] -= (ccal_real)0.05;
        e->cams[j].O[2] += (ccal_real)0.03;
        e->cams[j].theta += (ccal_real)0.01;
        e->cams[j].phi -= (ccal_real)0.01;
        e->cams[j].alpha += (ccal_real)0.01;
        e->cams[j].B *= (ccal_real)1.01;
    }
    for (i = 0; i < 3; i++) {
        for (k = 0; k < 3; k++) {
            e->Xk[3 * i + k] = (ccal_real)kaneko_points[i][k];
        }
    }
    for (i = 0; i < 2; i++) {
        for (k = 0; k < 3; k++) {
            e->Xu[3 * i + k] = (ccal_real)(kaneko_points[3 + i][k] + 0.05);
        }
    }
    for (i = 0; i < 5; i++) {
        for (j = 0; j < 2; j++) {
            e->obs[n].cam = j;
            e->obs[n].point = i;
            e->obs[n].uv[0] = (ccal_real)kaneko_table2[i][j][pixel ? 2 : 0];
            e->obs[n].uv[1] = (ccal_real)kaneko_table2[i][j][pixel ? 3 : 1];
            n++;
        }
    }
    e->pb.ncam = 2;
    e->pb.cams = e->cams;
    e->pb.nknown = 3;
    e->pb.Xk = e->Xk;
    e->pb.nunknown = 2;
    e->pb.Xu = e->Xu;
    e->pb.nobs = 10;
    e->pb.obs = e->obs;
    e->pb.board_centre = (ccal_real)CCAL_KANEKO_BOARD_CENTRE;
}

static inline void kx_params(double x[7], const ccal_kaneko_camera *c)
{
    x[0] = (double)c->O[0];
    x[1] = (double)c->O[1];
    x[2] = (double)c->O[2];
    x[3] = (double)c->theta;
    x[4] = (double)c->phi;
    x[5] = (double)c->alpha;
    x[6] = (double)c->B;
}

#endif
