/* SPDX-License-Identifier: MIT */
/* Corner rotation (Fukada 1991 §4, App. B-D) against Tables 2 and 8,
 * independent constructions and synthetic pan/tilt scenes. */
#include <string.h>

#include "test_util.h"
#include "ccal/corner.h"
#include "ccal/geom.h"
#include "fukada_fixture.h"

static double deg(ccal_real r)
{
    return (double)r / DEG;
}

/* Tables 2 and 8: chosen angles (frames 4 and 3, 6 decimals), the eight
 * candidates (3 decimals) and the image / projected unit vectors. */
typedef struct table2_ref {
    double a4[3], a3[3];
    double cand_alpha, cand_beta, cand_gamma; /* A1's, the others follow by sign */
    double img[3][2];
    double axis[3][2]; /* "AXIS UNIT VECTORS (X,Y)" of A1: (R[0][i], R[1][i]) */
} table2_ref;

static const table2_ref table2 = {{10.141976, 39.845717, 1.293135},
                                  {11.938960, 41.335626, 1.601175},
                                  10.142, 39.846, 1.293,
                                  {{0.992404, 0.123023}, {0.022568, 0.999745}, {-0.973547, 0.228487}},
                                  {{0.770123, 0.095468}, {0.022215, 0.984124}, {-0.637508, 0.149621}}};
static const table2_ref table8 = {{10.243452, 39.309080, 0.532271},
                                  {12.060923, 40.689870, 0.820718},
                                  10.243, 39.309, 0.532,
                                  {{0.990862, 0.134882}, {0.009290, 0.999957}, {-0.975202, 0.221317}},
                                  {{0.774753, 0.105464}, {0.009142, 0.984019}, {-0.632198, 0.143474}}};

static void check_table2(int which, const table2_ref *t)
{
    fk_exp e;
    ccal_real d[6], R3[9], a, b, g;
    ccal_corner_rotation_t r;
    int k, i;
    /* the eight candidates in App. B's order: (a, b, g) sign patterns */
    const double ca[8] = {1, 1, -1, -1, 1, 1, -1, -1};
    const double cb[8] = {39.846, -140.154, -39.846, 140.154, 39.846, -140.154, -39.846, 140.154};
    fk_exp_init(&e, which);
    fk_axis_dirs(d, &e);
    assert_status(ccal_corner_rotation(&r, d), CCAL_OK);
    assert_int_equal(r.ncand, 8);
    assert_int_equal(r.chosen, 0); /* A1, as in both experiments */
    assert_near(deg(r.alpha), t->a4[0], TOLP(1e-5, 100));
    assert_near(deg(r.beta), t->a4[1], TOLP(1e-5, 200));
    assert_near(deg(r.gamma), t->a4[2], TOLP(1e-5, 50));
    for (k = 0; k < 8; k++) {
        double beta0 = t->cand_beta, bk = cb[k] > 0 ? (cb[k] < 90 ? beta0 : 180 - beta0)
                                                      : (cb[k] > -90 ? -beta0 : beta0 - 180);
        double gk = k < 4 ? t->cand_gamma : t->cand_gamma - 180;
        assert_near(deg(r.cand[k].alpha), ca[k] * t->cand_alpha, 6e-4);
        assert_near(deg(r.cand[k].beta), bk, 6e-4);
        assert_near(deg(r.cand[k].gamma), gk, 6e-4);
        if (k != 0) {
            assert_true(r.cand[k].min_cos < 0); /* only A1 matches all signs */
        }
    }
    for (i = 0; i < 3; i++) {
        assert_near(r.dirs[2 * i], t->img[i][0], TOLP(6e-7, 12));
        assert_near(r.dirs[2 * i + 1], t->img[i][1], TOLP(6e-7, 12));
        assert_near(r.cand[0].R[i], t->axis[i][0], TOLP(6e-7, 50));
        assert_near(r.cand[0].R[3 + i], t->axis[i][1], TOLP(6e-7, 50));
        /* projected unit vectors of A1 equal the image unit vectors (B1-B3) */
        assert_near(r.cand[0].proj[2 * i], t->img[i][0], TOLP(6e-7, 50));
        assert_near(r.cand[0].proj[2 * i + 1], t->img[i][1], TOLP(6e-7, 50));
    }
    assert_near_rel(r.sign_margin, 1.0, TOLK(5));
    assert_true(r.runner_up < 0);
    /* frame 3: R3w = R43^-1 R4w */
    assert_status(ccal_corner_r1w(R3, r.R, (ccal_real)e.psi, (ccal_real)e.phi, 0, 0), CCAL_OK);
    assert_status(ccal_fukada_angles(&a, &b, &g, R3), CCAL_OK);
    assert_near(deg(a), t->a3[0], TOLP(1e-5, 100));
    assert_near(deg(b), t->a3[1], TOLP(1e-5, 200));
    assert_near(deg(g), t->a3[2], TOLP(1e-5, 50));
    print_message("exp %d: alpha' beta' gamma' = %.6f %.6f %.6f (paper %.6f %.6f %.6f)\n", which,
                  deg(r.alpha), deg(r.beta), deg(r.gamma), t->a4[0], t->a4[1], t->a4[2]);
}

static void test_table2_exp1(void **state)
{
    (void)state;
    check_table2(1, &table2);
}

static void test_table8_exp2(void **state)
{
    (void)state;
    check_table2(2, &table8);
}

/* §4.1 (eq 16) with the corner at the origin needs no f: it must give the
 * same rotation as App. B from an independent construction. */
static void test_known_f_solver_agrees_with_app_b(void **state)
{
    int which;
    (void)state;
    for (which = 1; which <= 2; which++) {
        fk_exp e;
        ccal_real d[6], origin[2] = {0, 0};
        ccal_corner_rotation_t rb, rf;
        int k;
        fk_exp_init(&e, which);
        fk_axis_dirs(d, &e);
        assert_status(ccal_corner_rotation(&rb, d), CCAL_OK);
        assert_status(ccal_corner_rotation_known_f(&rf, origin, d, (ccal_real)4000), CCAL_OK);
        for (k = 0; k < 9; k++) {
            assert_near_rel(rf.R[k], rb.R[k], TOLK(10));
        }
    }
}

/* A synthetic corner off the image origin with a known f: eq (16) recovers
 * the rotation exactly; App. B (which assumes the origin) would not apply. */
static void test_known_f_off_origin_synthetic(void **state)
{
    ccal_real R[9], T[3] = {-1500, 400, -1900}, f = (ccal_real)3500;
    ccal_real img[4][2], corner[2], d[6];
    ccal_corner_rotation_t r;
    int i, k;
    (void)state;
    ccal_fukada_rot(R, (ccal_real)(12 * DEG), (ccal_real)(38 * DEG), (ccal_real)(3 * DEG));
    for (i = 0; i < 4; i++) {
        /* corner (0,0,0) and a point 150 mm along each axis */
        double X[3] = {0, 0, 0}, xc[3];
        if (i > 0) {
            X[i - 1] = 150;
        }
        for (k = 0; k < 3; k++) {
            xc[k] = (double)R[3 * k] * (X[0] - (double)T[0]) + (double)R[3 * k + 1] * (X[1] - (double)T[1]) +
                    (double)R[3 * k + 2] * (X[2] - (double)T[2]);
        }
        img[i][0] = (ccal_real)((double)f * xc[0] / xc[2]);
        img[i][1] = (ccal_real)((double)f * xc[1] / xc[2]);
    }
    corner[0] = img[0][0];
    corner[1] = img[0][1];
    assert_true(fabs((double)corner[0]) > 10); /* really off the origin */
    for (i = 0; i < 3; i++) {
        d[2 * i] = img[i + 1][0] - img[0][0];
        d[2 * i + 1] = img[i + 1][1] - img[0][1];
    }
    assert_status(ccal_corner_rotation_known_f(&r, corner, d, f), CCAL_OK);
    for (k = 0; k < 9; k++) {
        assert_near_rel(r.R[k], R[k], TOLK(20));
    }
    /* exact data: the chosen candidate predicts every measured direction,
     * min_cos = cos(angle error) = 1 to rounding */
    assert_near_rel(r.sign_margin, 1, TOLK(5));
    {
        /* every candidate's min_cos and the runner-up, from the test's own
         * prediction: world axis i images along (R_xi - u0 R_zi / f,
         * R_yi - v0 R_zi / f) at the corner (u0, v0) */
        double runner = -2, smin = 2, dn[3][2];
        int c, j;
        for (i = 0; i < 3; i++) {
            const double l = hypot((double)d[2 * i], (double)d[2 * i + 1]);
            dn[i][0] = (double)d[2 * i] / l;
            dn[i][1] = (double)d[2 * i + 1] / l;
        }
        for (i = 0; i < 3; i++) {
            for (j = i + 1; j < 3; j++) {
                smin = fmin(smin, fabs(dn[i][0] * dn[j][1] - dn[i][1] * dn[j][0]));
            }
        }
        assert_near_rel(r.min_sine, smin, TOLK(5));
        for (c = 0; c < r.ncand; c++) {
            const ccal_real *Rc = r.cand[c].R;
            double mc = 2;
            for (i = 0; i < 3; i++) {
                const double px = (double)Rc[i] - (double)corner[0] * (double)Rc[6 + i] / (double)f;
                const double py = (double)Rc[3 + i] - (double)corner[1] * (double)Rc[6 + i] / (double)f;
                mc = fmin(mc, (px * dn[i][0] + py * dn[i][1]) / hypot(px, py));
            }
            assert_near_rel(r.cand[c].min_cos, mc, TOLK(10));
            if (c != r.chosen) {
                runner = fmax(runner, mc);
            }
        }
        assert_near_rel(r.runner_up, runner, TOLK(10));
        assert_true(runner < 0.5); /* the other seven are far from matching */
    }
    assert_status(ccal_corner_rotation_known_f(&r, corner, d, 0), CCAL_E_INVALID);
}

/* More points per edge improve the direction (TLS through the origin). */
static void test_edge_direction_uses_all_points(void **state)
{
    test_rng rng = {2024};
    const double ang = 0.6, sigma = 0.8;
    double err2 = 0, err10 = 0;
    int trial;
    (void)state;
    for (trial = 0; trial < 400; trial++) {
        ccal_real pts[20], dir[2];
        int k;
        for (k = 0; k < 10; k++) {
            double s = 20.0 * (k + 1);
            /* Box-Muller noise */
            double u1 = test_uniform(&rng) + 1e-12, u2 = test_uniform(&rng);
            double r = sigma * sqrt(-2 * log(u1));
            pts[2 * k] = (ccal_real)(s * cos(ang) + r * cos(2 * PI_D * u2));
            pts[2 * k + 1] = (ccal_real)(s * sin(ang) + r * sin(2 * PI_D * u2));
        }
        /* two points on the edge: the corner (exact) and the far end */
        {
            ccal_real two[2] = {pts[18], pts[19]};
            assert_status(ccal_corner_edge_direction(dir, two, 1), CCAL_OK);
            err2 += pow(atan2((double)dir[1], (double)dir[0]) - ang, 2);
        }
        assert_status(ccal_corner_edge_direction(dir, pts, 10), CCAL_OK);
        err10 += pow(atan2((double)dir[1], (double)dir[0]) - ang, 2);
    }
    print_message("edge direction RMS error: 1 point %.3e rad, 10 points %.3e rad\n",
                  sqrt(err2 / 400), sqrt(err10 / 400));
    assert_true(err10 < 0.8 * err2);
    {
        ccal_real zero[4] = {0, 0, 0, 0}, dir[2];
        assert_status(ccal_corner_edge_direction(dir, zero, 2), CCAL_E_DEGENERATE);
        assert_status(ccal_corner_edge_direction(dir, zero, 0), CCAL_E_INVALID);
    }
}

static void test_rotation_degenerate_inputs(void **state)
{
    fk_exp e;
    ccal_real d[6], bad[6];
    ccal_corner_rotation_t r;
    (void)state;
    fk_exp_init(&e, 1);
    fk_axis_dirs(d, &e);
    memcpy(bad, d, sizeof bad);
    bad[2] = d[0] * 3; /* Y image parallel to X image */
    bad[3] = d[1] * 3;
    assert_status(ccal_corner_rotation(&r, bad), CCAL_E_DEGENERATE);
    memcpy(bad, d, sizeof bad);
    bad[4] = 0; /* zero-length Z axis */
    bad[5] = 0;
    assert_status(ccal_corner_rotation(&r, bad), CCAL_E_DEGENERATE);
    memcpy(bad, d, sizeof bad);
    bad[1] = (ccal_real)NAN;
    assert_status(ccal_corner_rotation(&r, bad), CCAL_E_INVALID);
    bad[1] = (ccal_real)INFINITY;
    assert_status(ccal_corner_rotation(&r, bad), CCAL_E_INVALID);
    assert_status(ccal_corner_rotation(NULL, d), CCAL_E_INVALID);
    assert_status(ccal_corner_rotation(&r, NULL), CCAL_E_INVALID);
    /* axis images at 0, 170, 185 degrees: (B5) has no real root;
     * at 0, 10, 20 degrees: |sin alpha'| > 1 in (B6) */
    {
        ccal_real d1[6], d2[6];
        const double a1[3] = {0, 170, 185}, a2[3] = {0, 10, 20};
        int i;
        for (i = 0; i < 3; i++) {
            d1[2 * i] = (ccal_real)cos(a1[i] * DEG);
            d1[2 * i + 1] = (ccal_real)sin(a1[i] * DEG);
            d2[2 * i] = (ccal_real)cos(a2[i] * DEG);
            d2[2 * i + 1] = (ccal_real)sin(a2[i] * DEG);
        }
        assert_status(ccal_corner_rotation(&r, d1), CCAL_E_NO_SOLUTION);
        assert_status(ccal_corner_rotation(&r, d2), CCAL_E_NO_SOLUTION);
    }
}

/* Pan/tilt scene for App. C/D: frame 3 with a rotation-centre offset; the
 * world origin seen in image 3 and after two trial pans and two trial tilts,
 * generated with ccal_fukada_pan (eq 6). */
static void project_origin(ccal_real uv[2], const ccal_fukada_pose *p, double f)
{
    ccal_real xc[3];
    int k;
    for (k = 0; k < 3; k++) {
        xc[k] = -(p->R[3 * k] * p->T[0] + p->R[3 * k + 1] * p->T[1] + p->R[3 * k + 2] * p->T[2]);
    }
    uv[0] = (ccal_real)(f * (double)xc[0] / (double)xc[2]);
    uv[1] = (ccal_real)(f * (double)xc[1] / (double)xc[2]);
}

static void test_psi_phi_from_trials_synthetic(void **state)
{
    const double f3 = 3441.0;
    ccal_real t[3] = {(ccal_real)-11.2, (ccal_real)14.5, (ccal_real)-60.0};
    ccal_fukada_pose p3, pA, pB, pM, pC, pD, p4;
    ccal_real uv3[2], uvA[2], uvB[2], uvM[2], uvC[2], uvD[2], uv4[2], trial[6], trial2[4];
    ccal_corner_psi_t ps;
    ccal_corner_phi_t ph;
    (void)state;
    ccal_fukada_rot(p3.R, (ccal_real)(11.9 * DEG), (ccal_real)(41.3 * DEG), (ccal_real)(1.6 * DEG));
    p3.T[0] = -1613; p3.T[1] = 449; p3.T[2] = -1931;
    project_origin(uv3, &p3, f3);
    /* two trial pans about Y (App. C) */
    ccal_fukada_pan(&pA, &p3, t, (ccal_real)(-5.0 * DEG), 0);
    ccal_fukada_pan(&pB, &p3, t, (ccal_real)(-12.0 * DEG), 0);
    project_origin(uvA, &pA, f3);
    project_origin(uvB, &pB, f3);
    trial[0] = (ccal_real)(-5.0 * DEG); trial[1] = uvA[0]; trial[2] = uvA[1];
    trial[3] = (ccal_real)(-12.0 * DEG); trial[4] = uvB[0]; trial[5] = uvB[1];
    assert_status(ccal_corner_psi_from_trials(&ps, uv3[0], uv3[1], trial), CCAL_OK);
    assert_near_rel(ps.f3, f3, TOLK(5000));
    /* x1 = t_x'/Y3 */
    {
        ccal_real xc[3];
        int k;
        for (k = 0; k < 3; k++) {
            xc[k] = -(p3.R[3 * k] * p3.T[0] + p3.R[3 * k + 1] * p3.T[1] + p3.R[3 * k + 2] * p3.T[2]);
        }
        assert_near_rel(ps.x1, (double)t[0] / (double)xc[1], TOLK(8000));
        assert_near_rel(ps.x2, ((double)xc[2] + (double)t[2]) / (double)xc[1], TOLK(100));
    }
    /* the pan by psi puts the origin on the V axis */
    ccal_fukada_pan(&pM, &p3, t, ps.psi, 0);
    project_origin(uvM, &pM, f3);
    assert_near_rel(uvM[0], 0, TOLK(20000));
    assert_true(ps.nmatch >= 1);
    assert_true((ps.psi < 0) == (uv3[0] < 0));
    /* two trial tilts about X (App. D) */
    ccal_fukada_pan(&pC, &pM, t, 0, (ccal_real)(4.0 * DEG));
    ccal_fukada_pan(&pD, &pM, t, 0, (ccal_real)(9.0 * DEG));
    project_origin(uvC, &pC, f3);
    project_origin(uvD, &pD, f3);
    trial2[0] = (ccal_real)(4.0 * DEG); trial2[1] = uvC[1];
    trial2[2] = (ccal_real)(9.0 * DEG); trial2[3] = uvD[1];
    assert_status(ccal_corner_phi_from_trials(&ph, uvM[1], ps.f3, trial2), CCAL_OK);
    ccal_fukada_pan(&p4, &pM, t, 0, ph.phi);
    project_origin(uv4, &p4, f3);
    assert_near_rel(uv4[0], 0, TOLK(20000));
    assert_near_rel(uv4[1], 0, TOLK(50000));
    print_message("App. C/D: psi %.6f deg, phi %.6f deg, f3 %.6f (true %.1f)\n", deg(ps.psi),
                  deg(ph.phi), (double)ps.f3, f3);
    /* degenerate trials */
    trial[3] = trial[0];
    assert_status(ccal_corner_psi_from_trials(&ps, uv3[0], uv3[1], trial), CCAL_E_DEGENERATE);
    assert_status(ccal_corner_psi_from_trials(&ps, uv3[0], 0, trial), CCAL_E_DEGENERATE);
    trial[3] = (ccal_real)NAN;
    assert_status(ccal_corner_psi_from_trials(&ps, uv3[0], uv3[1], trial), CCAL_E_INVALID);
    trial2[2] = trial2[0];
    assert_status(ccal_corner_phi_from_trials(&ph, uvM[1], ps.f3, trial2), CCAL_E_DEGENERATE);
    assert_status(ccal_corner_phi_from_trials(&ph, uvM[1], -1, trial2), CCAL_E_INVALID);
}

static void test_psi_phi_known_f(void **state)
{
    /* rotation centre at the lens centre: pan and tilt about the origin */
    const double f = 3000.0;
    ccal_real zero[3] = {0, 0, 0}, uv3[2], uv4[2], psi, phi;
    ccal_fukada_pose p3, pM, p4;
    (void)state;
    ccal_fukada_rot(p3.R, (ccal_real)(10 * DEG), (ccal_real)(40 * DEG), (ccal_real)(1 * DEG));
    p3.T[0] = -1500; p3.T[1] = 420; p3.T[2] = -1800;
    project_origin(uv3, &p3, f);
    assert_status(ccal_corner_psi_phi_known_f(&psi, &phi, uv3[0], uv3[1], (ccal_real)f), CCAL_OK);
    ccal_fukada_pan(&pM, &p3, zero, psi, 0);
    ccal_fukada_pan(&p4, &pM, zero, 0, phi);
    project_origin(uv4, &p4, f);
    assert_near_rel(uv4[0], 0, TOLK(50000));
    assert_near_rel(uv4[1], 0, TOLK(10000));
    assert_status(ccal_corner_psi_phi_known_f(&psi, &phi, uv3[0], uv3[1], 0), CCAL_E_INVALID);
    assert_status(ccal_corner_psi_phi_known_f(NULL, &phi, uv3[0], uv3[1], 1), CCAL_E_INVALID);
}

static void test_r1w_eq20(void **state)
{
    /* R1w = Rmn^-1 R43^-1 R4w; and R4w = R43 Rmn R1w (eq 2-7) */
    ccal_real R1[9], R4[9], Rmn[9], R43[9], P[9], Q[9], back[9];
    int k, i, j, m;
    (void)state;
    ccal_fukada_rot(R1, (ccal_real)0.2, (ccal_real)0.7, (ccal_real)-0.1);
    ccal_fukada_rot(Rmn, (ccal_real)-0.05, (ccal_real)0.12, 0);
    ccal_fukada_rot(R43, (ccal_real)0.03, (ccal_real)-0.02, 0);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (m = 0; m < 3; m++) {
                s += (double)Rmn[3 * i + m] * (double)R1[3 * m + j];
            }
            P[3 * i + j] = (ccal_real)s;
        }
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (m = 0; m < 3; m++) {
                s += (double)R43[3 * i + m] * (double)P[3 * m + j];
            }
            Q[3 * i + j] = (ccal_real)s;
        }
    }
    memcpy(R4, Q, sizeof R4);
    assert_status(ccal_corner_r1w(back, R4, (ccal_real)-0.02, (ccal_real)0.03, (ccal_real)0.12,
                                  (ccal_real)-0.05),
                  CCAL_OK);
    for (k = 0; k < 9; k++) {
        assert_near_rel(back[k], R1[k], TOLK(5));
    }
    R4[0] = (ccal_real)NAN;
    assert_status(ccal_corner_r1w(back, R4, 0, 0, 0, 0), CCAL_E_INVALID);
}

static void test_edge_direction_steep_and_flat(void **state)
{
    /* points on one side of the corner along angles from 0 to 350 degrees:
     * the direction is the angle's, oriented towards the points, whichever
     * component dominates */
    int a, k;
    (void)state;
    for (a = 0; a < 36; a++) {
        const double ang = a * 10.0 * PI_D / 180.0;
        ccal_real uv[8], dir[2];
        for (k = 0; k < 4; k++) {
            uv[2 * k] = (ccal_real)((20.0 + 15 * k) * cos(ang));
            uv[2 * k + 1] = (ccal_real)((20.0 + 15 * k) * sin(ang));
        }
        assert_status(ccal_corner_edge_direction(dir, uv, 4), CCAL_OK);
        assert_near_rel(dir[0], cos(ang), TOLK(5));
        assert_near_rel(dir[1], sin(ang), TOLK(5));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_direction_steep_and_flat),
        cmocka_unit_test(test_table2_exp1),
        cmocka_unit_test(test_table8_exp2),
        cmocka_unit_test(test_known_f_solver_agrees_with_app_b),
        cmocka_unit_test(test_known_f_off_origin_synthetic),
        cmocka_unit_test(test_edge_direction_uses_all_points),
        cmocka_unit_test(test_rotation_degenerate_inputs),
        cmocka_unit_test(test_psi_phi_from_trials_synthetic),
        cmocka_unit_test(test_psi_phi_known_f),
        cmocka_unit_test(test_r1w_eq20),
    };
    return cmocka_run_group_tests_name("corner", tests, NULL, NULL);
}
