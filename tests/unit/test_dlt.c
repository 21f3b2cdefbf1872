/* SPDX-License-Identifier: MIT */
/* DLT (Kaneko & Ikemoto 2002 §4, eq 14-15): recovery on a synthetic scene,
 * decomposition, coplanar and short input. */
#include <string.h>

#include "test_util.h"
#include "ccal/dlt.h"

static ccal_dlt_ws ws;

static ccal_camera scene_camera(void)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)300.5;
    c.cv = (ccal_real)251.25;
    c.f = (ccal_real)812.0;
    c.p = (ccal_real)1.03;
    c.r[0] = (ccal_real)0.3; c.r[1] = (ccal_real)-0.45; c.r[2] = (ccal_real)0.2;
    c.t[0] = (ccal_real)-0.3; c.t[1] = (ccal_real)0.2; c.t[2] = (ccal_real)6.0;
    return c;
}

static int make_points(ccal_real *X, ccal_real *uv, const ccal_camera *c, int coplanar)
{
    static const double P[10][3] = {{0, 0, 0}, {1, 0, 0.2}, {0, 1, 0.5}, {1, 1, -0.4}, {-1, 0.5, 0.9},
                                    {0.5, -1, -0.7}, {-0.8, -0.6, 0.3}, {0.3, 0.7, 1.1}, {-0.4, 1.2, -0.2},
                                    {1.3, -0.3, 0.6}};
    int i;
    for (i = 0; i < 10; i++) {
        X[3 * i] = (ccal_real)P[i][0];
        X[3 * i + 1] = (ccal_real)P[i][1];
        X[3 * i + 2] = coplanar ? 0 : (ccal_real)P[i][2];
        assert_status(ccal_camera_project(c, X + 3 * i, uv + 2 * i, NULL, NULL, NULL), CCAL_OK);
    }
    return 10;
}

static void test_dlt_recovers_camera(void **state)
{
    ccal_camera t = scene_camera(), e;
    ccal_real X[30], uv[20], L[11], rms, skew;
    int n = make_points(X, uv, &t, 0), k;
    (void)state;
    assert_status(ccal_dlt_solve(L, &rms, &ws, X, uv, n), CCAL_OK);
    assert_near_rel(rms, 0, TOLK(5000));
    /* L reprojects every point (eq 14) */
    for (k = 0; k < n; k++) {
        const double p0 = (double)X[3 * k], p1 = (double)X[3 * k + 1], p2 = (double)X[3 * k + 2];
        double den = (double)L[8] * p0 + (double)L[9] * p1 + (double)L[10] * p2 + 1;
        double u = ((double)L[0] * p0 + (double)L[1] * p1 + (double)L[2] * p2 + (double)L[3]) / den;
        assert_near_rel(u, uv[2 * k], TOLK(20));
    }
    assert_status(ccal_dlt_camera(&e, &skew, L), CCAL_OK);
    assert_near_rel(skew, 0, TOLK(10));
    assert_near_rel(e.cu, t.cu, TOLK(100));
    assert_near_rel(e.cv, t.cv, TOLK(100));
    assert_near_rel(e.f, t.f, TOLK(50));
    assert_near_rel(e.p, t.p, TOLK(20));
    for (k = 0; k < 3; k++) {
        assert_near_rel(e.r[k], t.r[k], TOLK(50));
        assert_near_rel(e.t[k], t.t[k], TOLK(500));
    }
    {
        /* the Kaneko start keeps the pose and puts B between f and f p */
        ccal_kaneko_camera kc;
        ccal_real R[9], T[3];
        assert_status(ccal_dlt_kaneko(&kc, L), CCAL_OK);
        ccal_rodrigues(R, NULL, t.r);
        for (k = 0; k < 3; k++) {
            T[k] = -(R[k] * t.t[0] + R[3 + k] * t.t[1] + R[6 + k] * t.t[2]); /* ccal_real throughout */
            assert_near_rel(kc.O[k], T[k], TOLK(100));
        }
        assert_true(kc.B > t.f && kc.B < t.f * t.p);
    }
}

static void test_dlt_bad_geometry(void **state)
{
    ccal_camera t = scene_camera();
    ccal_real X[30], uv[20], L[11];
    int n;
    (void)state;
    n = make_points(X, uv, &t, 1);
    assert_status(ccal_dlt_solve(L, NULL, &ws, X, uv, n), CCAL_E_DEGENERATE); /* coplanar */
    n = make_points(X, uv, &t, 0);
    assert_status(ccal_dlt_solve(L, NULL, &ws, X, uv, 5), CCAL_E_INVALID); /* fewer than 6 */
    uv[3] = (ccal_real)NAN;
    assert_status(ccal_dlt_solve(L, NULL, &ws, X, uv, n), CCAL_E_INVALID);
    memset(L, 0, sizeof L);
    assert_status(ccal_dlt_camera(&t, NULL, L), CCAL_E_DEGENERATE); /* singular left 3x3 */
    assert_status(ccal_dlt_solve(NULL, NULL, &ws, X, uv, n), CCAL_E_INVALID);
}

static void test_dlt_camera_either_sign_of_P(void **state)
{
    /* L = P / P_34 from the test's own P = K [R | t]: with the world origin
     * behind the camera (t_z < 0) L is -P up to scale and det of its left
     * 3x3 is negative; the decomposition must give the camera either way */
    test_rng g = {31};
    int i, k, negative = 0;
    (void)state;
    for (i = 0; i < 200; i++) {
        ccal_camera t, e;
        ccal_real R[9], L[11], skew;
        double P[12], K[9] = {0};
        memset(&t, 0, sizeof t);
        memset(&e, 0, sizeof e);
        t.cu = (ccal_real)test_range(&g, 200, 400);
        t.cv = (ccal_real)test_range(&g, 150, 300);
        t.f = (ccal_real)test_range(&g, 300, 1500);
        t.p = (ccal_real)test_range(&g, 0.9, 1.1);
        for (k = 0; k < 3; k++) {
            t.r[k] = (ccal_real)test_range(&g, -1, 1);
            t.t[k] = (ccal_real)test_range(&g, -1, 1);
        }
        t.t[2] = (ccal_real)((test_uniform(&g) < 0.5 ? -1 : 1) * test_range(&g, 2, 10));
        negative += t.t[2] < 0;
        assert_status(ccal_rodrigues(R, NULL, t.r), CCAL_OK);
        K[0] = (double)t.f;
        K[2] = (double)t.cu;
        K[4] = (double)t.f * (double)t.p;
        K[5] = (double)t.cv;
        K[8] = 1;
        for (k = 0; k < 3; k++) {
            int j;
            for (j = 0; j < 4; j++) {
                double s = 0;
                int m;
                for (m = 0; m < 3; m++) {
                    s += K[3 * k + m] * (j < 3 ? (double)R[3 * m + j] : (double)t.t[m]);
                }
                P[4 * k + j] = s;
            }
        }
        for (k = 0; k < 11; k++) {
            L[k] = (ccal_real)(P[k] / P[11]);
        }
        assert_status(ccal_dlt_camera(&e, &skew, L), CCAL_OK);
        assert_near_rel(skew, 0, TOLK(20));
        assert_near_rel(e.f, t.f, TOLK(20));
        assert_near_rel(e.p, t.p, TOLK(20));
        assert_near_rel(e.cu, t.cu, TOLK(100));
        for (k = 0; k < 3; k++) {
            assert_near_rel(e.t[k], t.t[k], TOLK(200));
        }
    }
    assert_true(negative > 50 && negative < 150);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dlt_camera_either_sign_of_P),
        cmocka_unit_test(test_dlt_recovers_camera),
        cmocka_unit_test(test_dlt_bad_geometry),
    };
    return cmocka_run_group_tests_name("dlt", tests, NULL, NULL);
}
