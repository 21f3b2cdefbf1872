/* SPDX-License-Identifier: MIT */
/* Shared set-up of Fukada 1991's two experiments for the corner tests. */
#ifndef CCAL_TEST_FUKADA_FIXTURE_H
#define CCAL_TEST_FUKADA_FIXTURE_H

#include "ccal/corner.h"
#include "ccal/twopoint.h"
#include "fukada1991.h"

#define FK_RAT 0.94
#define DEG (PI_D / 180.0)

typedef struct fk_exp {
    const double (*obs)[4];
    double psi, phi; /* rad */
    ccal_real X[22 * 3], uv4[22 * 2], uv3[22 * 2];
} fk_exp;

static inline void fk_exp_init(fk_exp *e, int which)
{
    int k;
    e->obs = which == 1 ? fk_exp1 : fk_exp2;
    /* §6.3: psi = -1 deg 25' (exp 1), -1 deg 20' (exp 2); phi = -1 deg 50' */
    e->psi = -(1.0 + (which == 1 ? 25.0 : 20.0) / 60.0) * DEG;
    e->phi = -(1.0 + 50.0 / 60.0) * DEG;
    for (k = 0; k < 22; k++) {
        e->X[3 * k] = (ccal_real)fk_points[k][0];
        e->X[3 * k + 1] = (ccal_real)fk_points[k][1];
        e->X[3 * k + 2] = (ccal_real)fk_points[k][2];
        e->uv4[2 * k] = (ccal_real)e->obs[k][0];
        e->uv4[2 * k + 1] = (ccal_real)e->obs[k][1];
        e->uv3[2 * k] = (ccal_real)e->obs[k][2];
        e->uv3[2 * k + 1] = (ccal_real)e->obs[k][3];
    }
}

/* Axis directions from the cube edges (1,2), (3,1), (1,4) of image 4, in
 * working coordinates (v scaled by rat). */
static inline void fk_axis_dirs(ccal_real d[6], const fk_exp *e)
{
    const double (*o)[4] = e->obs;
    d[0] = (ccal_real)(o[1][0] - o[0][0]);
    d[1] = (ccal_real)(FK_RAT * (o[1][1] - o[0][1]));
    d[2] = (ccal_real)(o[0][0] - o[2][0]);
    d[3] = (ccal_real)(FK_RAT * (o[0][1] - o[2][1]));
    d[4] = (ccal_real)(o[3][0] - o[0][0]);
    d[5] = (ccal_real)(FK_RAT * (o[3][1] - o[0][1]));
}

static inline void fk_setup(ccal_corner_setup *s, fk_exp *e, const ccal_real R4w[9])
{
    int k;
    s->n = 22;
    s->X = e->X;
    s->uv4 = e->uv4;
    s->uv3 = e->uv3;
    s->rat = (ccal_real)FK_RAT;
    s->origin4[0] = e->uv4[0]; /* image of world point 1 */
    s->origin4[1] = e->uv4[1];
    for (k = 0; k < 9; k++) {
        s->R4w[k] = R4w[k];
    }
    s->psi = (ccal_real)e->psi;
    s->phi = (ccal_real)e->phi;
    s->method = CCAL_TWOPOINT_FULL;
}

#endif
