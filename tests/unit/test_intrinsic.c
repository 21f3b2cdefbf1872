/* SPDX-License-Identifier: MIT */
/* Image centre and aspect ratio (Fukada 1991 §3, §6.2) on synthetic data
 * with known truth, and §6.2.3's sensor numbers. */
#include "test_util.h"
#include "ccal/intrinsic.h"

/* Pinhole with centre (cu, cv), fx, fy: raw pixel of camera point (X, Y, Z). */
static void image(ccal_real uv[2], double cu, double cv, double fx, double fy, double X, double Y,
                  double Z)
{
    uv[0] = (ccal_real)(cu + fx * X / Z);
    uv[1] = (ccal_real)(cv + fy * Y / Z);
}

static void test_line_fit(void **state)
{
    ccal_real pts[10], p[2], d[2], rms;
    int k;
    (void)state;
    for (k = 0; k < 5; k++) { /* exact line through (3, -1) along (0.6, 0.8) */
        pts[2 * k] = (ccal_real)(3 + 0.6 * (k - 2) * 10);
        pts[2 * k + 1] = (ccal_real)(-1 + 0.8 * (k - 2) * 10);
    }
    assert_status(ccal_line_fit(p, d, &rms, pts, 5), CCAL_OK);
    assert_near_rel(p[0], 3, TOLK(5));
    assert_near_rel(p[1], -1, TOLK(5));
    assert_near_rel(d[0], 0.6, TOLK(5));
    assert_near_rel(d[1], 0.8, TOLK(5));
    assert_near_rel(rms, 0, TOLK(5));
    pts[2] = pts[0]; /* still a line, two points coincide */
    pts[3] = pts[1];
    assert_status(ccal_line_fit(p, d, &rms, pts, 2), CCAL_E_DEGENERATE);
    assert_status(ccal_line_fit(p, d, &rms, pts, 1), CCAL_E_INVALID);
    pts[0] = (ccal_real)NAN;
    assert_status(ccal_line_fit(p, d, &rms, pts, 5), CCAL_E_INVALID);
}

static void test_image_centre_from_zoom_trajectories(void **state)
{
    /* Target points imaged at several focal lengths: their tracks are lines
     * through the centre (eq 8). Noise-free: exact; noisy: within noise. */
    const double cu = 282.3459, cv = 219.7091;
    const double targets[4][2] = {{-120, 80}, {150, 60}, {40, -140}, {-60, -90}};
    ccal_real uv[4 * 5 * 2], c[2], rms;
    int counts[4] = {5, 5, 5, 5}, t, k;
    test_rng rng = {99};
    (void)state;
    for (t = 0; t < 4; t++) {
        for (k = 0; k < 5; k++) {
            double f = 1500 + 500 * k;
            image(uv + 2 * (5 * t + k), cu, cv, f, f / 0.94, targets[t][0], targets[t][1], 1500);
        }
    }
    assert_status(ccal_image_centre(c, &rms, uv, counts, 4), CCAL_OK);
    assert_near_rel(c[0], cu, TOLK(20));
    assert_near_rel(c[1], cv, TOLK(5));
    assert_near_rel(rms, 0, TOLK(5000));
    for (k = 0; k < 40; k++) {
        uv[k] += (ccal_real)test_range(&rng, -0.3, 0.3);
    }
    assert_status(ccal_image_centre(c, &rms, uv, counts, 4), CCAL_OK);
    assert_near(c[0], cu, 1.0);
    assert_near(c[1], cv, 1.0);
    /* parallel tracks: degenerate */
    for (t = 0; t < 2; t++) {
        for (k = 0; k < 5; k++) {
            uv[2 * (5 * t + k)] = (ccal_real)(10 * k);
            uv[2 * (5 * t + k) + 1] = (ccal_real)(5 * k + 30 * t);
        }
    }
    assert_status(ccal_image_centre(c, &rms, uv, counts, 2), CCAL_E_DEGENERATE);
    assert_status(ccal_image_centre(c, &rms, uv, counts, 1), CCAL_E_INVALID);
    counts[0] = 1;
    assert_status(ccal_image_centre(c, &rms, uv, counts, 2), CCAL_E_INVALID);
}

static void test_aspect_ratio_single_and_two_images(void **state)
{
    /* Known fx, fy: eq (12) gives fx/fy = rat; eq (13) gives fx, fy; (14) rat. */
    const double fx = 3507.107, fy = 3741.759, cu = 0, cv = 0;
    const double P[3] = {40, 30, 0}, Q[3] = {-35, -45, 0}, Z1 = 1400, Z2 = 1100;
    ccal_real p1[2], q1[2], p2[2], q2[2], rat, gx, gy;
    (void)state;
    image(p1, cu, cv, fx, fy, P[0], P[1], Z1);
    image(q1, cu, cv, fx, fy, Q[0], Q[1], Z1);
    image(p2, cu, cv, fx, fy, P[0], P[1], Z2);
    image(q2, cu, cv, fx, fy, Q[0], Q[1], Z2);
    assert_status(ccal_rat_single(&rat, p1, q1, (ccal_real)(P[0] - Q[0]), (ccal_real)(P[1] - Q[1])),
                  CCAL_OK);
    assert_near_rel(rat, fx / fy, TOLK(5));
    assert_status(ccal_f_two_images(&gx, &gy, p1, q1, p2, q2, (ccal_real)(P[0] - Q[0]),
                                    (ccal_real)(P[1] - Q[1]), (ccal_real)(Z1 - Z2)),
                  CCAL_OK);
    assert_near_rel(gx, fx, TOLK(5));
    assert_near_rel(gy, fy, TOLK(50));
    assert_near_rel((double)gx / (double)gy, fx / fy, TOLK(50)); /* eq (14) */
    assert_status(ccal_rat_single(&rat, p1, p1, 1, 1), CCAL_E_DEGENERATE);
    assert_status(ccal_rat_single(&rat, p1, q1, 0, 1), CCAL_E_DEGENERATE);
    assert_status(ccal_f_two_images(&gx, &gy, p1, q1, p1, q1, 1, 1, 1), CCAL_E_DEGENERATE);
    assert_status(ccal_f_two_images(&gx, &gy, p1, q1, p2, q2, 1, 1, 0), CCAL_E_DEGENERATE);
    p1[0] = (ccal_real)NAN;
    assert_status(ccal_rat_single(&rat, p1, q1, 1, 1), CCAL_E_INVALID);
    assert_status(ccal_f_two_images(&gx, NULL, p1, q1, p2, q2, 1, 1, 1), CCAL_E_INVALID);
}

static void test_sensor_data_sec623(void **state)
{
    /* 552 x 496 cells of 16 x 13.3 um (8.832 x 6.597 mm), the camera reads a
     * line in 51.40 us, the digitiser takes 512 samples in 41.80 us */
    ccal_real sx, sy, rat;
    (void)state;
    assert_status(ccal_rat_physical(&sx, &sy, &rat, (ccal_real)8.832, (ccal_real)6.597,
                                    (ccal_real)51.40, (ccal_real)41.80, 512, 496),
                  CCAL_OK);
    assert_near(sx, 0.014028, TOLP(1e-6, 20));
    assert_near(sy, 0.013301, TOLP(1e-6, 50));
    assert_near(rat, 0.948, TOLP(1e-3, 16)); /* the paper prints 3 digits */
    assert_near(rat, 0.95, 0.005); /* the paper's rounded figure */
    assert_status(ccal_rat_physical(&sx, &sy, &rat, 0, 1, 1, 1, 1, 1), CCAL_E_INVALID);
    assert_status(ccal_rat_physical(&sx, &sy, &rat, 1, 1, 1, 1, 0, 1), CCAL_E_INVALID);
    assert_status(ccal_rat_physical(NULL, NULL, NULL, 1, 1, (ccal_real)NAN, 1, 1, 1), CCAL_E_INVALID);
}

static void test_line_fit_orientation_first_to_last(void **state)
{
    /* n = 5 points on a line through (10, -4) at angle a, listed from one
     * end to the other: dir points from the first towards the last, for
     * both listing orders and every quadrant */
    int a, k, rev;
    (void)state;
    for (a = 0; a < 12; a++) {
        const double ang = (a * 30.0 + 7.0) * PI_D / 180.0;
        for (rev = 0; rev < 2; rev++) {
            ccal_real uv[10], point[2], dir[2], rms;
            const double sg = rev ? -1 : 1;
            for (k = 0; k < 5; k++) {
                const double s = sg * (k - 2) * 3.0 + (k == 1 ? 0.5 : 0);
                uv[2 * k] = (ccal_real)(10 + s * cos(ang));
                uv[2 * k + 1] = (ccal_real)(-4 + s * sin(ang));
            }
            assert_status(ccal_line_fit(point, dir, &rms, uv, 5), CCAL_OK);
            assert_near_rel(dir[0], sg * cos(ang), TOLK(10));
            assert_near_rel(dir[1], sg * sin(ang), TOLK(10));
        }
    }
    {
        /* noisy: slope -0.005 while the last point sits above the first, so
         * only the whole first-to-last vector (40, 0.1) orients the line */
        const ccal_real uv[10] = {0, 0, 10, (ccal_real)0.3, 20, (ccal_real)0.1, 30, (ccal_real)-0.4,
                                  40, (ccal_real)0.1};
        ccal_real point[2], dir[2];
        assert_status(ccal_line_fit(point, dir, NULL, uv, 5), CCAL_OK);
        double mu = 0, mv = 0, suu = 0, suv = 0, svv = 0, th;
        int j;
        assert_true((double)dir[0] > 0.99);
        /* total least squares: the principal axis, 1/2 atan2(2 suv, suu - svv) */
        for (j = 0; j < 5; j++) {
            mu += (double)uv[2 * j] / 5;
            mv += (double)uv[2 * j + 1] / 5;
        }
        for (j = 0; j < 5; j++) {
            const double du = (double)uv[2 * j] - mu, dv = (double)uv[2 * j + 1] - mv;
            suu += du * du;
            suv += du * dv;
            svv += dv * dv;
        }
        th = 0.5 * atan2(2 * suv, suu - svv);
        assert_near_rel(dir[0], cos(th), TOLK(5));
        assert_near_rel(dir[1], sin(th), TOLK(5));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_fit_orientation_first_to_last),
        cmocka_unit_test(test_line_fit),
        cmocka_unit_test(test_image_centre_from_zoom_trajectories),
        cmocka_unit_test(test_aspect_ratio_single_and_two_images),
        cmocka_unit_test(test_sensor_data_sec623),
    };
    return cmocka_run_group_tests_name("intrinsic", tests, NULL, NULL);
}
