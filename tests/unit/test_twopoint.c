/* SPDX-License-Identifier: MIT */
/* Two-point translation and focal length, frame chain and pair screening
 * (Fukada 1991 §5, §7) against Tables 3-6, 9-15. */
#include <string.h>

#include "test_util.h"
#include "ccal/corner.h"
#include "ccal/geom.h"
#include "ccal/twopoint.h"
#include "fukada_fixture.h"
#include "ccal_linalg.h"

/* candidate points of §7 (1-based ids) */
static const int cand_ids[9] = {2, 3, 4, 8, 11, 12, 14, 15, 17};

static void setup_exp(ccal_corner_setup *s, fk_exp *e, int which)
{
    ccal_real d[6];
    ccal_corner_rotation_t r;
    fk_exp_init(e, which);
    fk_axis_dirs(d, e);
    assert_status(ccal_corner_rotation(&r, d), CCAL_OK);
    fk_setup(s, e, r.R);
}

/* relative closeness with a floor of 1 on the scale */
#define assert_rel(a, b, tol) assert_near_rel(a, b, tol)

/* The screening's f-ratio limit is sharp: pair (14,17) of experiment 1 is
 * accepted at a limit just above its own f4/f3 ratio and refused just below
 * it; its score is the mean |residual| over all points in u and v of both
 * images, from ccal_corner_reproject's differences. */
static void test_screening_ratio_and_score(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t p;
    ccal_corner_screen_cfg cfg;
    ccal_real diff4[44], diff3[44];
    double ratio, m[4] = {0, 0, 0, 0};
    int k;
    (void)state;
    setup_exp(&s, &e, 1);
    assert_status(ccal_corner_pair_solve(&p, &s, 13, 16, NULL), CCAL_OK);
    ratio = p.f4.f > p.f3.f ? (double)p.f4.f / (double)p.f3.f : (double)p.f3.f / (double)p.f4.f;
    memset(&cfg, 0, sizeof cfg);
    cfg.fratio_max = (ccal_real)(ratio * (1 + 1e-4));
    assert_status(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg), CCAL_OK);
    assert_true(p.accepted);
    cfg.fratio_max = (ccal_real)(ratio * (1 - 1e-3));
    if ((double)cfg.fratio_max >= 1) {
        assert_status(ccal_corner_pair_solve(&p, &s, 13, 16, &cfg), CCAL_OK);
        assert_false(p.accepted);
    }
    assert_status(ccal_corner_pair_solve(&p, &s, 13, 16, NULL), CCAL_OK);
    assert_status(ccal_corner_reproject(NULL, diff4, NULL, diff3, &s, &p), CCAL_OK);
    for (k = 0; k < s.n; k++) {
        m[0] += fabs((double)diff4[2 * k]) / s.n;
        m[1] += fabs((double)diff4[2 * k + 1]) / s.n;
        m[2] += fabs((double)diff3[2 * k]) / s.n;
        m[3] += fabs((double)diff3[2 * k + 1]) / s.n;
    }
    assert_near_rel(p.score, m[0] + m[1] + m[2] + m[3], TOLK(10));
    assert_true(m[2] > 0.1 && m[3] > 0.1); /* image 3 counts: a dropped term would show */
}

static void test_table3_and_5_pair_14_17(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t p;
    ccal_real calc4[44], calc3[44], diff4[44], diff3[44];
    double worst4 = 0, worst3 = 0;
    int k, m, n3 = 0;
    (void)state;
    setup_exp(&s, &e, 1);
    assert_status(ccal_corner_pair_solve(&p, &s, 13, 16, NULL), CCAL_OK);
    /* Table 3 (T4, f4x at 6 decimals from Table 13) */
    assert_rel(p.f4.f, 4150.030025, TOLP(1e-5, 500));
    assert_rel(p.f4.T[0], -1613.473515, TOLP(1e-5, 500));
    assert_rel(p.f4.T[1], 448.988004, TOLP(1e-5, 500));
    assert_rel(p.f4.T[2], -1931.999921, TOLP(1e-5, 500));
    /* "4th row of RT matrix for T4": -0.933 -1.242 -2556.855 */
    assert_near(p.f4.Tr[0], -0.933, TOLP(6e-4, 5000));
    assert_near(p.f4.Tr[1], -1.242, TOLP(6e-4, 50000));
    assert_near(p.f4.Tr[2], -2556.855, TOLP(2.6e-3, 2000000)); /* 1e-6 relative: single-precision original */
    /* Table 5: T3, f3x; s, t3, (t4), (t3) (3 decimals) */
    assert_rel(p.f3.f, 3441.012690, TOLP(1e-5, 1000));
    assert_rel(p.f3.T[0], -1613.010460, TOLP(1e-5, 500));
    assert_rel(p.f3.T[1], 448.851045, TOLP(1e-5, 500));
    assert_rel(p.f3.T[2], -1931.439030, TOLP(1e-5, 500));
    if (!CCAL_REAL_IS_FLOAT) {
        static const double s_ref[3] = {-6.746, 15.738, 452.452}, t3_ref[3] = {-11.188, 14.484, -0.300};
        static const double t4w[3] = {-7.423, 14.058, 9.073}, t3w[3] = {-6.960, 13.921, 9.633};
        for (k = 0; k < 3; k++) {
            assert_near(p.f3.s[k], s_ref[k], 3e-3);
            assert_near(p.f3.t3[k], t3_ref[k], 1e-3);
            assert_near(p.f3.t4w[k], t4w[k], 3e-3);
            assert_near(p.f3.t3w[k], t3w[k], 3e-3);
        }
        /* the paper's t3 does not satisfy s = t3 (I - R43): say by how much */
        assert_true((double)p.f3.t3_residual > 0.5);
    }
    assert_status(ccal_corner_reproject(calc4, diff4, calc3, diff3, &s, &p), CCAL_OK);
    {
        /* t3_residual = |t3 (I - R43) - s| / |s| by the test's own product
         * (t3 a row vector, R43 = fukada_rot(phi, psi, 0)) */
        ccal_real R43[9], c3b[44];
        double e2 = 0, s2 = 0;
        int i, j;
        assert_status(ccal_fukada_rot(R43, s.phi, s.psi, 0), CCAL_OK);
        for (j = 0; j < 3; j++) {
            double c = 0;
            for (i = 0; i < 3; i++) {
                c += (double)p.f3.t3[i] * ((i == j ? 1.0 : 0.0) - (double)R43[3 * i + j]);
            }
            e2 += (c - (double)p.f3.s[j]) * (c - (double)p.f3.s[j]);
            s2 += (double)p.f3.s[j] * (double)p.f3.s[j];
        }
        assert_near_rel(p.f3.t3_residual, sqrt(e2 / s2), TOLK(5));
        /* image-3 positions alone (no differences asked for) are the same */
        assert_status(ccal_corner_reproject(NULL, NULL, c3b, NULL, &s, &p), CCAL_OK);
        for (i = 0; i < 44; i++) {
            assert_near(c3b[i], calc3[i], 0);
        }
    }
    for (k = 0; k < 22; k++) {
        for (m = 0; m < 2; m++) {
            double w4 = fabs((double)calc4[2 * k + m] - fk_table3_calc[k][m]);
            assert_near(calc4[2 * k + m], fk_table3_calc[k][m], TOLP(2e-3, 50000));
            worst4 = w4 > worst4 ? w4 : worst4;
            if (!isnan(fk_table5_calc[k][m])) {
                double w3 = fabs((double)calc3[2 * k + m] - fk_table5_calc[k][m]);
                assert_near(calc3[2 * k + m], fk_table5_calc[k][m], TOLP(2e-3, 50000));
                worst3 = w3 > worst3 ? w3 : worst3;
                n3++;
            }
        }
        /* Table 4: per-point |difference| (image 4 u, v; image 3 u) */
        assert_near(fabs((double)diff4[2 * k]), fk_table4_absdiff[k][0], TOLP(2e-3, 5000));
        assert_near(fabs((double)diff4[2 * k + 1]), fk_table4_absdiff[k][1], TOLP(2e-3, 5000));
        assert_near(fabs((double)diff3[2 * k]), fk_table4_absdiff[k][2], TOLP(2e-3, 20000));
    }
    /* the two reference points fit exactly: to the roundoff of coordinates
     * below 512 px (8 of them) */
    assert_near(diff4[2 * 13], 0, TOLK(8 * 512));
    assert_near(diff4[2 * 16 + 1], 0, TOLK(8 * 512));
    /* Table 4's means */
    assert_near(p.mean4[0], 1.349814, TOLP(1e-5, 500));
    assert_near(p.mean4[1], 2.899297, TOLP(1e-5, 500));
    assert_near(p.mean3[0], 0.968543, TOLP(1e-5, 2000));
    assert_near(p.mean3[1], 2.484175, TOLP(1e-5, 2000));
    /* T4 - T3 of Table 4 */
    assert_near(fabs((double)(p.f4.T[0] - p.f3.T[0])), 0.463055, TOLP(1e-4, 10000));
    assert_near(fabs((double)(p.f4.T[2] - p.f3.T[2])), 0.560891, TOLP(1e-4, 2000));
    print_message("exp 1 pair (14,17): f4 %.6f T4 (%.6f %.6f %.6f); f3 %.6f; worst |calc - Table 3| "
                  "%.2e px (22 points), |calc - Table 5| %.2e px (%d values)\n",
                  (double)p.f4.f, (double)p.f4.T[0], (double)p.f4.T[1], (double)p.f4.T[2],
                  (double)p.f3.f, worst4, worst3, n3);
}

static void test_table9_and_11_exp2_pair_4_14(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t p;
    ccal_real calc4[44], calc3[44], diff4[44], diff3[44];
    int k, m;
    (void)state;
    setup_exp(&s, &e, 2);
    assert_status(ccal_corner_pair_solve(&p, &s, 3, 13, NULL), CCAL_OK);
    assert_rel(p.f4.f, 3608.869, TOLP(1e-5, 1000));
    assert_rel(p.f4.T[0], -1408.029, TOLP(1e-5, 1000));
    assert_rel(p.f4.T[1], 401.650, TOLP(1e-5, 1000));
    assert_rel(p.f4.T[2], -1718.802, TOLP(1e-5, 1000));
    assert_near(p.f4.Tr[0], -0.580, TOLP(2e-3, 50000));
    assert_near(p.f4.Tr[1], 0.132, TOLP(2e-3, 20000));
    assert_near(p.f4.Tr[2], -2257.908, TOLP(2e-3, 5000000));
    assert_rel(p.f3.f, 4264.787, TOLP(1e-5, 2000));
    assert_rel(p.f3.T[0], -1408.442, TOLP(1e-5, 1000));
    assert_rel(p.f3.T[1], 401.791, TOLP(1e-5, 1000));
    assert_rel(p.f3.T[2], -1719.288, TOLP(1e-5, 1000));
    if (!CCAL_REAL_IS_FLOAT) {
        static const double s_ref[3] = {3.634, 2.966, -417.268}, t3_ref[3] = {9.710, -13.347, -0.337};
        for (k = 0; k < 3; k++) {
            assert_near(p.f3.s[k], s_ref[k], 3e-3);
            assert_near(p.f3.t3[k], t3_ref[k], 1e-3);
        }
        assert_near(p.f3.t3w[1], -12.845, 3e-3);
        assert_near(p.f3.t4w[2], -8.310, 3e-3);
    }
    assert_status(ccal_corner_reproject(calc4, diff4, calc3, diff3, &s, &p), CCAL_OK);
    for (k = 0; k < 22; k++) {
        for (m = 0; m < 2; m++) {
            assert_near(calc4[2 * k + m], fk_table9_calc[k][m], TOLP(2e-3, 50000));
            if (!isnan(fk_table11_calc[k][m])) {
                assert_near(calc3[2 * k + m], fk_table11_calc[k][m], TOLP(2e-3, 50000));
            }
            /* Table 10: all four per-point columns */
            assert_near(fabs((double)diff4[2 * k + m]), fk_table10_absdiff[k][m], TOLP(2e-3, 10000));
            assert_near(fabs((double)diff3[2 * k + m]), fk_table10_absdiff[k][2 + m], TOLP(2e-3, 50000));
        }
    }
    assert_near(p.mean4[0], 1.275890, TOLP(1e-5, 200));
    assert_near(p.mean4[1], 1.500937, TOLP(1e-5, 2000));
    assert_near(p.mean3[0], 1.374981, TOLP(1e-5, 5000));
    assert_near(p.mean3[1], 1.583424, TOLP(1e-5, 5000));
}

static int id_index(int id)
{
    return id - 1;
}

static void test_table13_14_all_pairs_exp1(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t pairs[36];
    ccal_corner_summary_t sum;
    int cand[9], np = 0, best = -2, k, nacc = 0;
    double worst = 0;
    /* Table 14: the accepted pairs */
    static const int accepted[9][2] = {{3, 4}, {4, 8}, {4, 11}, {4, 12}, {8, 12},
                                       {8, 14}, {8, 17}, {11, 17}, {14, 17}};
    (void)state;
    setup_exp(&s, &e, 1);
    for (k = 0; k < 9; k++) {
        cand[k] = id_index(cand_ids[k]);
    }
    assert_status(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, NULL), CCAL_OK);
    assert_int_equal(np, 36);
    for (k = 0; k < 36; k++) {
        const double *t = fk_table13[k];
        const ccal_corner_pair_t *p = &pairs[k];
        int c, a, in14 = 0;
        assert_int_equal(p->i + 1, (int)t[0]);
        assert_int_equal(p->j + 1, (int)t[1]);
        assert_status(p->status, CCAL_OK);
        if (!CCAL_REAL_IS_FLOAT) {
            /* Table 13 to 1e-4 relative (scale: the largest |component| of the row) */
            double sc4 = fabs(t[5]), sc3 = fabs(t[9]);
            for (c = 0; c < 3; c++) {
                sc4 = fabs(t[2 + c]) > sc4 ? fabs(t[2 + c]) : sc4;
                sc3 = fabs(t[6 + c]) > sc3 ? fabs(t[6 + c]) : sc3;
            }
            for (c = 0; c < 3; c++) {
                assert_near(p->f4.T[c], t[2 + c], 1e-4 * sc4);
                assert_near(p->f3.T[c], t[6 + c], 1e-4 * sc3);
            }
            assert_near(p->f4.f, t[5], 1e-4 * fabs(t[5]));
            assert_near(p->f3.f, t[9], 1e-4 * fabs(t[9]));
            for (c = 0; c < 3; c++) {
                double r4 = fabs((double)p->f4.T[c] - t[2 + c]) / sc4;
                double r3 = fabs((double)p->f3.T[c] - t[6 + c]) / sc3;
                worst = r4 > worst ? r4 : worst;
                worst = r3 > worst ? r3 : worst;
            }
        }
        for (a = 0; a < 9; a++) {
            if (accepted[a][0] == p->i + 1 && accepted[a][1] == p->j + 1) {
                in14 = 1;
            }
        }
        assert_int_equal(p->accepted, in14);
        nacc += p->accepted;
        /* conditioning flags the absurd pairs (|f4| > 2e4) and not the accepted ones */
        if (fabs(t[5]) > 2e4) {
            assert_true((double)p->f4.rcond < 1e-3);
        }
        if (in14) {
            assert_true((double)p->f4.rcond > 2e-3);
        }
    }
    assert_int_equal(nacc, 9);
    assert_true(best >= 0 && pairs[best].accepted);
    /* Table 6: means over the accepted pairs, MOST NEAR, mean |T4 - T3| */
    assert_status(ccal_corner_summarise(&sum, pairs, np), CCAL_OK);
    assert_int_equal(sum.naccepted, 9);
    assert_near(sum.mean4[0], 3.065040, TOLP(1e-5, 500));
    assert_near(sum.mean4[1], 2.300612, TOLP(1e-5, 100));
    assert_near(sum.mean3[0], 2.297002, TOLP(1e-5, 1000));
    assert_near(sum.mean3[1], 2.361375, TOLP(1e-5, 1000));
    assert_int_equal(pairs[sum.most_near].i + 1, 11);
    assert_int_equal(pairs[sum.most_near].j + 1, 17);
    assert_near(sum.most_near_ratio, 1.059577, TOLP(1e-6, 5000));
    assert_near(sum.mean_dT[0], 0.257185, TOLP(2e-5, 1000));
    assert_near(sum.mean_dT[1], 0.098137, TOLP(2e-5, 500));
    assert_near(sum.mean_dT[2], 0.302308, TOLP(2e-5, 1000));
    print_message("Table 13: 36 pairs, worst relative deviation %.2e; best-ranked accepted pair "
                  "(%d,%d) score %.3f px\n",
                  worst, pairs[best].i + 1, pairs[best].j + 1, (double)pairs[best].score);
}

static void test_exp2_accepted_list_and_table12(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t pairs[36];
    ccal_corner_summary_t sum;
    int cand[9], np, best, k, nacc = 0;
    static const int accepted[8][2] = {{2, 4}, {3, 4}, {3, 8}, {3, 12}, {4, 8}, {4, 11}, {4, 12}, {4, 14}};
    (void)state;
    setup_exp(&s, &e, 2);
    for (k = 0; k < 9; k++) {
        cand[k] = id_index(cand_ids[k]);
    }
    assert_status(ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, NULL), CCAL_OK);
    for (k = 0; k < np; k++) {
        int a, in = 0;
        for (a = 0; a < 8; a++) {
            in |= accepted[a][0] == pairs[k].i + 1 && accepted[a][1] == pairs[k].j + 1;
        }
        assert_int_equal(pairs[k].accepted, in);
        nacc += pairs[k].accepted;
    }
    assert_int_equal(nacc, 8);
    assert_status(ccal_corner_summarise(&sum, pairs, np), CCAL_OK);
    assert_near(sum.mean4[0], 1.839996, TOLP(1e-5, 500));
    assert_near(sum.mean4[1], 1.275490, TOLP(1e-5, 500));
    assert_near(sum.mean3[0], 2.006274, TOLP(1e-5, 50));
    assert_near(sum.mean3[1], 1.250850, TOLP(1e-5, 1000));
    assert_int_equal(pairs[sum.most_near].i + 1, 4);
    assert_int_equal(pairs[sum.most_near].j + 1, 12);
    assert_near(sum.most_near_ratio, 1.008963, TOLP(1e-6, 1000));
    assert_near(sum.mean_dT[0], 0.266262, TOLP(2e-5, 5000));
    assert_near(sum.mean_dT[2], 0.355961, TOLP(2e-5, 10000));
}

/* §7.1 and Table 15: the radial form of eq (24) for pair (2,3). */
static void test_sec71_and_table15(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t p, pf;
    ccal_real calc4[44], uv4[44];
    ccal_real du, dv, r2;
    int k, m;
    (void)state;
    setup_exp(&s, &e, 1);
    s.method = CCAL_TWOPOINT_RADIAL;
    s.uv3 = NULL;
    assert_status(ccal_corner_pair_solve(&p, &s, 1, 2, NULL), CCAL_OK);
    /* 27052.8481 - 26589.4712 = 463.3769 -> f4x = -6159.0865 */
    assert_near(p.f4.denom37, 463.3769, TOLP(3e-3, 5000));
    assert_rel(p.f4.f, -6159.0865, TOLP(1e-5, 5));
    assert_true(fabs((double)p.f4.denom37_rel) < 0.01); /* flagged as weak */
    /* the 4-unknown form coincides for this pair (points on the axis images) */
    s.method = CCAL_TWOPOINT_FULL;
    assert_status(ccal_corner_pair_solve(&pf, &s, 1, 2, NULL), CCAL_OK);
    assert_rel(pf.f4.f, p.f4.f, TOLK(2000));
    assert_rel(pf.f4.f, -6159.086353, TOLP(1e-5, 500)); /* Table 13, first row */
    /* "debugger": |uv| of point 2 set to 175.0, same direction */
    memcpy(uv4, e.uv4, sizeof uv4);
    du = uv4[2] - uv4[0];
    dv = (ccal_real)FK_RAT * (uv4[3] - uv4[1]);
    r2 = (ccal_real)sqrt((double)(du * du + dv * dv));
    assert_near(r2, 183.2152, TOLP(1e-4, 5000));
    uv4[2] = uv4[0] + du * (ccal_real)175.0 / r2;
    uv4[3] = uv4[1] + dv * (ccal_real)175.0 / r2 / (ccal_real)FK_RAT;
    s.uv4 = uv4;
    s.method = CCAL_TWOPOINT_RADIAL;
    assert_status(ccal_corner_pair_solve(&p, &s, 1, 2, NULL), CCAL_OK);
    assert_near(p.f4.denom37, -749.6422, TOLP(3e-3, 500000));
    assert_rel(p.f4.f, 3636.4138, TOLP(1e-5, 500));
    assert_near(p.f4.Tr[0], 0, 0);
    assert_near(p.f4.Tr[2], -2324.184, TOLP(6e-4, 1000000));
    assert_rel(p.f4.T[0], -1465.888, TOLP(1e-5, 500));
    assert_rel(p.f4.T[1], 409.261, TOLP(1e-5, 500));
    assert_rel(p.f4.T[2], -1756.562, TOLP(1e-5, 500));
    /* Table 15's calculated coordinates (against the true measurements) */
    s.uv4 = e.uv4;
    assert_status(ccal_corner_reproject(calc4, NULL, NULL, NULL, &s, &p), CCAL_OK);
    for (k = 0; k < 22; k++) {
        for (m = 0; m < 2; m++) {
            if (!isnan(fk_table15_calc[k][m])) {
                assert_near(calc4[2 * k + m], fk_table15_calc[k][m], TOLP(2e-3, 50000));
            }
        }
    }
}

static void test_frame_chain_back(void **state)
{
    /* forward: frame 1 -> pan (nu, mu) -> zoom dz -> frame 3; back must
     * return frame 1 (eq 32-34) */
    ccal_fukada_pose p1, p2, p3, b2, b1;
    ccal_real t[3] = {(ccal_real)-11.0, (ccal_real)14.0, (ccal_real)-30.0}, t3[3], f = 3000, f3;
    ccal_real f2b, f1b;
    int k;
    (void)state;
    ccal_fukada_rot(p1.R, (ccal_real)0.2, (ccal_real)0.7, (ccal_real)0.02);
    p1.T[0] = -1600; p1.T[1] = 450; p1.T[2] = -1900;
    ccal_fukada_pan(&p2, &p1, t, (ccal_real)0.1, (ccal_real)-0.05);
    memcpy(t3, t, sizeof t3);
    f3 = f;
    ccal_fukada_zoom(&p3, &p2, (ccal_real)40, &f3, t3);
    assert_status(ccal_twopoint_back(&b2, &f2b, &b1, &f1b, &p3, t3, f3, (ccal_real)40,
                                     (ccal_real)0.1, (ccal_real)-0.05),
                  CCAL_OK);
    for (k = 0; k < 3; k++) {
        assert_near_rel(b2.T[k], p2.T[k], TOLK(5));
        assert_near_rel(b1.T[k], p1.T[k], TOLK(5));
    }
    for (k = 0; k < 9; k++) {
        assert_near_rel(b1.R[k], p1.R[k], TOLK(5));
    }
    assert_near_rel(f2b, f, TOLK(5));
    assert_near_rel(f1b, f, TOLK(5));
    assert_status(ccal_twopoint_back(NULL, NULL, NULL, NULL, NULL, t3, f3, 0, 0, 0), CCAL_E_INVALID);
}

static void test_degenerate_pairs_and_bad_input(void **state)
{
    fk_exp e;
    ccal_corner_setup s;
    ccal_corner_pair_t p, pairs[3];
    ccal_fukada_frame4_t f4;
    ccal_real X[6] = {50, -50, 0, 50, -50, 0}, uv[4] = {10, 20, 10, 20};
    int cand[3] = {1, 2, 1}, np, best;
    (void)state;
    setup_exp(&s, &e, 1);
    /* two coincident points: singular system */
    assert_status(ccal_twopoint_frame4(&f4, s.R4w, X, uv, CCAL_TWOPOINT_FULL), CCAL_E_DEGENERATE);
    assert_status(ccal_twopoint_frame4(&f4, s.R4w, X, uv, CCAL_TWOPOINT_RADIAL), CCAL_E_DEGENERATE);
    /* radial form with a point at the world origin: (37)'s denominator is 0 */
    {
        ccal_real X0[6] = {0, 0, 0, 150, 0, 0}, uv0[4] = {0, 0, 180, 20};
        assert_status(ccal_twopoint_frame4(&f4, s.R4w, X0, uv0, CCAL_TWOPOINT_RADIAL),
                      CCAL_E_DEGENERATE);
    }
    uv[1] = (ccal_real)NAN;
    assert_status(ccal_twopoint_frame4(&f4, s.R4w, X, uv, CCAL_TWOPOINT_FULL), CCAL_E_INVALID);
    assert_status(ccal_twopoint_frame4(&f4, s.R4w, X, uv, (ccal_twopoint_method)7), CCAL_E_INVALID);
    assert_status(ccal_corner_pair_solve(&p, &s, 3, 3, NULL), CCAL_E_INVALID);
    assert_status(ccal_corner_pair_solve(&p, &s, 0, 22, NULL), CCAL_E_INVALID);
    assert_status(ccal_corner_screen(pairs, 3, &np, &best, &s, cand, 3, NULL), CCAL_E_INVALID);
    cand[2] = 3;
    assert_status(ccal_corner_screen(pairs, 2, &np, &best, &s, cand, 3, NULL), CCAL_E_RANGE);
    s.rat = 0;
    assert_status(ccal_corner_pair_solve(&p, &s, 1, 2, NULL), CCAL_E_INVALID);
    s.rat = (ccal_real)FK_RAT;
    e.uv4[5] = (ccal_real)INFINITY;
    assert_status(ccal_corner_pair_solve(&p, &s, 1, 2, NULL), CCAL_E_INVALID);
    e.uv4[5] = (ccal_real)fk_exp1[2][1];
    {
        /* thresholds: a zeroed config is the paper's; an impossible one
         * accepts nothing and says so */
        ccal_corner_screen_cfg strict;
        int c9[9], k;
        ccal_corner_pair_t all[36];
        memset(&strict, 0, sizeof strict);
        strict.fratio_max = (ccal_real)1.0001;
        for (k = 0; k < 9; k++) {
            c9[k] = cand_ids[k] - 1;
        }
        assert_status(ccal_corner_screen(all, 36, &np, &best, &s, c9, 9, &strict),
                      CCAL_E_NO_SOLUTION);
        assert_int_equal(best, -1);
        strict.fratio_max = -1;
        assert_status(ccal_corner_screen(all, 36, &np, &best, &s, c9, 9, &strict), CCAL_E_INVALID);
    }
}

/* Issue: refining the 7 Fukada parameters over all 22 points must do no
 * worse than the pair's closed form (Tables 4 and 10). */
static void test_corner_refinement_exp1_exp2(void **state)
{
    static ccal_refine_ws ws;
    int which;
    (void)state;
    for (which = 1; which <= 2; which++) {
        fk_exp e;
        ccal_corner_setup s;
        ccal_corner_pair_t p;
        ccal_corner_refined_t r4, r3;
        double before4, after4, before3, after3;
        setup_exp(&s, &e, which);
        if (which == 1) {
            assert_status(ccal_corner_pair_solve(&p, &s, 13, 16, NULL), CCAL_OK);
        } else {
            assert_status(ccal_corner_pair_solve(&p, &s, 3, 13, NULL), CCAL_OK);
        }
        assert_status(ccal_corner_refine(&r4, &ws, &s, &p, 4, NULL), CCAL_OK);
        assert_status(ccal_corner_refine(&r3, &ws, &s, &p, 3, NULL), CCAL_OK);
        before4 = 0.5 * ((double)p.mean4[0] + (double)p.mean4[1]);
        after4 = 0.5 * ((double)r4.mean_abs[0] + (double)r4.mean_abs[1]);
        before3 = 0.5 * ((double)p.mean3[0] + (double)p.mean3[1]);
        after3 = 0.5 * ((double)r3.mean_abs[0] + (double)r3.mean_abs[1]);
        print_message("exp %d: mean |residual| image 4: pair %.4f px -> refined %.4f px "
                      "(f %.2f +- %.2f, T (%.1f, %.1f, %.1f) +- (%.1f, %.1f, %.1f) mm); "
                      "image 3: %.4f -> %.4f px\n",
                      which, before4, after4, (double)r4.fk.fx, (double)r4.sigma_f,
                      (double)r4.fk.pose.T[0], (double)r4.fk.pose.T[1], (double)r4.fk.pose.T[2],
                      sqrt((double)r4.covT[0]), sqrt((double)r4.covT[4]), sqrt((double)r4.covT[8]),
                      before3, after3);
        assert_true(after4 <= before4);
        assert_true(after3 <= before3);
        assert_int_equal(r4.res.nfree, 7);
        assert_true(r4.sigma_f > 0 && r4.covT[0] > 0 && r4.covT[4] > 0 && r4.covT[8] > 0);
        /* the refined camera keeps the fixed centre and aspect */
        assert_near(r4.cam.cu, 0, 0);
        assert_near_rel(r4.fk.rat, FK_RAT, TOLK(5));
    }
}

/* The FULL two-point solve (elimination of the q columns, one refinement
 * step, rcond by Gram-Schmidt) against ccal_lstsq_ on the same 4 x 4
 * system over 1000 random pairs: f and T agree to 100 eps / rcond, rcond
 * to 100 eps / rcond relative, both recover the true f and T, and every
 * row's residual is within 8 eps of its terms; coincident points, an
 * all-zero image, a pair whose f column is its q1 column and a nearly
 * singular pair are degenerate. */
static void test_frame4_full_against_lstsq(void **state)
{
    test_rng rng = {UINT64_C(0x5bd1e995)};
    const ccal_real R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    ccal_fukada_frame4_t r;
    ccal_real X[6], uv[4];
    double worst = 0;
    int trial, k, used = 0;
    (void)state;
    for (trial = 0; trial < 1000; trial++) {
        const double f = test_range(&rng, 500, 5000);
        double T[3];
        ccal_real M[16], rhs[4], x[4], work[8], rc;
        ccal_status st;
        for (k = 0; k < 3; k++) {
            T[k] = test_range(&rng, -2000, 2000);
        }
        T[2] = test_range(&rng, -8000, -3000);
        for (k = 0; k < 2; k++) {
            double P[3];
            int c;
            for (c = 0; c < 3; c++) {
                P[c] = test_range(&rng, -1500, 1500);
                X[3 * k + c] = (ccal_real)P[c];
            }
            uv[2 * k] = (ccal_real)(f * ((double)X[3 * k] - T[0]) / ((double)X[3 * k + 2] - T[2]));
            uv[2 * k + 1] = (ccal_real)(f * ((double)X[3 * k + 1] - T[1]) / ((double)X[3 * k + 2] - T[2]));
        }
        for (k = 0; k < 2; k++) { /* the system as ccal_lstsq_ takes it */
            ccal_real *ru = M + 8 * k, *rv = M + 8 * k + 4;
            ru[0] = X[3 * k]; ru[1] = -1; ru[2] = 0; ru[3] = uv[2 * k];
            rv[0] = X[3 * k + 1]; rv[1] = 0; rv[2] = -1; rv[3] = uv[2 * k + 1];
            rhs[2 * k] = uv[2 * k] * X[3 * k + 2];
            rhs[2 * k + 1] = uv[2 * k + 1] * X[3 * k + 2];
        }
        st = ccal_twopoint_frame4(&r, R, X, uv, CCAL_TWOPOINT_FULL);
        if (ccal_lstsq_(M, 4, 4, rhs, x, work, &rc) != CCAL_OK) {
            assert_status(st, CCAL_E_DEGENERATE);
            continue;
        }
        if (!((double)rc > 1e3 * EPS)) {
            continue; /* decided by rounding: nothing to compare */
        }
        used++;
        assert_status(st, CCAL_OK);
        {
            const double tol = 100 * EPS / (double)rc;
            assert_near_rel(r.rcond, rc, tol);
            assert_near_rel(r.f, x[0], tol);
            assert_near_rel(r.f, f, tol);
            assert_near(r.Tr[0], (double)x[1] / (double)x[0], tol * 2000);
            assert_near(r.Tr[1], (double)x[2] / (double)x[0], tol * 2000);
            assert_near(r.Tr[2], x[3], tol * 8000);
            for (k = 0; k < 3; k++) {
                assert_near(r.Tr[k], T[k], tol * 8000);
            }
        }
        for (k = 0; k < 2; k++) {
            /* backward stable: each row's residual at (f, f t1, f t2, t3), in
             * long double, within 8 eps of the row's terms (the elimination
             * alone, without its refinement step, leaves up to 6000 eps) */
            const long double F = (long double)r.f, q1 = F * (long double)r.Tr[0], q2 = F * (long double)r.Tr[1];
            const long double t3 = (long double)r.Tr[2], a3 = (long double)X[3 * k + 2];
            const long double a1 = (long double)X[3 * k], a2 = (long double)X[3 * k + 1];
            const long double u = (long double)uv[2 * k], v = (long double)uv[2 * k + 1];
            const long double eu = F * a1 - q1 + u * t3 - u * a3, ev = F * a2 - q2 + v * t3 - v * a3;
            const long double su = fabsl(F * a1) + fabsl(q1) + fabsl(u * t3) + fabsl(u * a3);
            const long double sv = fabsl(F * a2) + fabsl(q2) + fabsl(v * t3) + fabsl(v * a3);
            const double e = (double)(fabsl(eu) / su > fabsl(ev) / sv ? fabsl(eu) / su : fabsl(ev) / sv) / EPS;
            worst = e > worst ? e : worst;
        }
    }
    print_message("frame 4 FULL: %d of 1000 pairs conditioned, largest row residual %.2f eps\n", used, worst);
    assert_true(used > 900);
    assert_true(worst <= 8);
    memcpy(X + 3, X, 3 * sizeof(ccal_real)); /* coincident points */
    uv[2] = uv[0];
    uv[3] = uv[1];
    assert_status(ccal_twopoint_frame4(&r, R, X, uv, CCAL_TWOPOINT_FULL), CCAL_E_DEGENERATE);
    memset(uv, 0, sizeof uv);
    X[3] = 100;
    assert_status(ccal_twopoint_frame4(&r, R, X, uv, CCAL_TWOPOINT_FULL), CCAL_E_DEGENERATE);
    /* X.r1 equal and X.r2 = 0 for both: the f column is the q1 column's */
    X[0] = X[3] = 100;
    X[1] = X[4] = 0;
    X[2] = 500;
    X[5] = 900;
    uv[0] = 20, uv[1] = 5, uv[2] = -30, uv[3] = 8;
    assert_status(ccal_twopoint_frame4(&r, R, X, uv, CCAL_TWOPOINT_FULL), CCAL_E_DEGENERATE);
    /* the image differences parallel to the points' to 0.05 of the rank
     * bound: |det| is not zero but R_33 is below the bound */
    X[0] = 100, X[1] = 50, X[2] = 500, X[3] = 300, X[4] = 150, X[5] = 900;
    uv[0] = 10, uv[1] = 20, uv[2] = 30;
    uv[3] = 30 + 10 * CCAL_R(0.05) * CCAL_RANK_TOL_;
    assert_true(uv[3] != 30);
    assert_status(ccal_twopoint_frame4(&r, R, X, uv, CCAL_TWOPOINT_FULL), CCAL_E_DEGENERATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table3_and_5_pair_14_17),
        cmocka_unit_test(test_frame4_full_against_lstsq),
        cmocka_unit_test(test_table9_and_11_exp2_pair_4_14),
        cmocka_unit_test(test_table13_14_all_pairs_exp1),
        cmocka_unit_test(test_exp2_accepted_list_and_table12),
        cmocka_unit_test(test_sec71_and_table15),
        cmocka_unit_test(test_frame_chain_back),
        cmocka_unit_test(test_degenerate_pairs_and_bad_input),
        cmocka_unit_test(test_corner_refinement_exp1_exp2),
        cmocka_unit_test(test_screening_ratio_and_score),
    };
    return cmocka_run_group_tests_name("twopoint", tests, NULL, NULL);
}
