/* SPDX-License-Identifier: MIT */
/* Small dense linear algebra against independently constructed cases. */
#include <string.h>

#include "test_util.h"
#include "ccal_linalg.h"

#define NMAX 10

/* C = A B for n x n */
static void matmul(double *C, const double *A, const double *B, int n, int tb)
{
    int i, j, k;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            double s = 0;
            for (k = 0; k < n; k++) {
                s += A[n * i + k] * (tb ? B[n * j + k] : B[n * k + j]);
            }
            C[n * i + j] = s;
        }
    }
}

/* A = B B^T + shift I with B random: symmetric positive definite. */
static void random_spd(double *A, int n, test_rng *rng, double shift)
{
    double B[NMAX * NMAX];
    int i;
    for (i = 0; i < n * n; i++) {
        B[i] = test_range(rng, -1, 1);
    }
    matmul(A, B, B, n, 1);
    for (i = 0; i < n; i++) {
        A[n * i + i] += shift;
    }
}

static void to_real(ccal_real *dst, const double *src, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        dst[i] = (ccal_real)src[i];
    }
}

static void test_chol_known_factor(void **state)
{
    /* L chosen by hand; A = L L^T computed here, factor must come back. */
    static const double L[16] = {2, 0, 0, 0, -1, 3, 0, 0, 0.5, 0.25, 1.5, 0, 4, -2, 1, 0.5};
    double A[16];
    ccal_real a[16];
    int rank, i;
    (void)state;
    matmul(A, L, L, 4, 1);
    to_real(a, A, 16);
    assert_status(ccal_chol_(a, 4, &rank), CCAL_OK);
    assert_int_equal(rank, 4);
    for (i = 0; i < 16; i++) {
        assert_near(a[i], L[i], TOLK(64) /* entries < 8 */);
    }
}

static void test_chol_random_spd_solve_and_inverse(void **state)
{
    test_rng rng = {UINT64_C(0x9e3779b97f4a7c15)};
    int n, trial;
    (void)state;
    for (n = 1; n <= NMAX; n++) {
        for (trial = 0; trial < 5; trial++) {
            double A[NMAX * NMAX], x[NMAX], b[NMAX];
            ccal_real a[NMAX * NMAX], L[NMAX * NMAX], inv[NMAX * NMAX], bb[NMAX];
            int i, j, rank;
            random_spd(A, n, &rng, 0.5);
            for (i = 0; i < n; i++) {
                x[i] = test_range(&rng, -2, 2);
            }
            for (i = 0; i < n; i++) {
                b[i] = 0;
                for (j = 0; j < n; j++) {
                    b[i] += A[n * i + j] * x[j];
                }
            }
            to_real(a, A, n * n);
            memcpy(L, a, sizeof(ccal_real) * (size_t)(n * n));
            to_real(bb, b, n);
            assert_status(ccal_chol_(L, n, &rank), CCAL_OK);
            assert_int_equal(rank, n);
            assert_status(ccal_chol_solve_(L, n, bb), CCAL_OK);
            for (i = 0; i < n; i++) {
                assert_near_rel(bb[i], x[i], TOLK(100));
            }
            assert_status(ccal_chol_inverse_(inv, L, n), CCAL_OK);
            for (i = 0; i < n; i++) { /* A * inv = I */
                for (j = 0; j < n; j++) {
                    double s = 0;
                    int k;
                    for (k = 0; k < n; k++) {
                        s += A[n * i + k] * (double)inv[n * k + j];
                    }
                    assert_near_rel(s, i == j ? 1.0 : 0.0, TOLK(50));
                }
            }
        }
    }
}

static void test_chol_singular_indefinite_nan(void **state)
{
    /* rank 2: rows 0 and 1 identical */
    ccal_real s[9] = {1, 1, 0, 1, 1, 0, 0, 0, 2};
    ccal_real ind[4] = {1, 2, 2, 1}; /* eigenvalues 3, -1 */
    ccal_real z[4] = {0, 0, 0, 0};
    ccal_real nanm[4] = {1, 0, 0, 1};
    int rank = -1;
    (void)state;
    assert_status(ccal_chol_(s, 3, &rank), CCAL_E_DEGENERATE);
    assert_int_equal(rank, 1);
    assert_true(ccal_finite_n_(s, 9));
    assert_status(ccal_chol_(ind, 2, &rank), CCAL_E_DEGENERATE);
    assert_int_equal(rank, 1);
    assert_status(ccal_chol_(z, 2, &rank), CCAL_E_DEGENERATE);
    assert_int_equal(rank, 0);
    nanm[2] = (ccal_real)NAN;
    assert_status(ccal_chol_(nanm, 2, NULL), CCAL_E_INVALID);
    nanm[2] = (ccal_real)INFINITY;
    assert_status(ccal_chol_(nanm, 2, NULL), CCAL_E_INVALID);
    assert_status(ccal_chol_(NULL, 2, NULL), CCAL_E_INVALID);
    assert_status(ccal_chol_(z, 0, NULL), CCAL_E_INVALID);
    assert_status(ccal_chol_solve_(NULL, 2, z), CCAL_E_INVALID);
    assert_status(ccal_chol_inverse_(z, z, 2), CCAL_E_INVALID); /* aliasing */
}

static void test_triangular_solves(void **state)
{
    /* L and x fixed; b = L x, L^T x, U x computed by hand-loops here. */
    static const double Ld[9] = {2, 0, 0, 1, -3, 0, 0.5, 4, 1.25};
    static const double x[3] = {1.5, -2, 0.75};
    ccal_real L[9], U[9], b1[3], b2[3], b3[3];
    int i, j;
    (void)state;
    to_real(L, Ld, 9);
    for (i = 0; i < 3; i++) {
        double s1 = 0, s2 = 0;
        for (j = 0; j < 3; j++) {
            s1 += Ld[3 * i + j] * x[j];
            s2 += Ld[3 * j + i] * x[j];
            U[3 * i + j] = L[3 * j + i];
        }
        b1[i] = (ccal_real)s1;
        b2[i] = (ccal_real)s2;
        b3[i] = (ccal_real)s2;
    }
    assert_status(ccal_trsv_lower_(L, 3, b1), CCAL_OK);
    assert_status(ccal_trsv_lower_t_(L, 3, b2), CCAL_OK);
    assert_status(ccal_trsv_upper_(U, 3, b3), CCAL_OK);
    for (i = 0; i < 3; i++) {
        assert_near_rel(b1[i], x[i], TOLK(5));
        assert_near_rel(b2[i], x[i], TOLK(5));
        assert_near_rel(b3[i], x[i], TOLK(5));
    }
    L[4] = 0;
    assert_status(ccal_trsv_lower_(L, 3, b1), CCAL_E_DEGENERATE);
}

static void test_ldlt_indefinite_and_semidefinite(void **state)
{
    test_rng rng = {12345};
    int n, trial;
    (void)state;
    for (n = 2; n <= NMAX; n++) {
        for (trial = 0; trial < 4; trial++) {
            /* A = Q D Q^T with Q orthogonal (Householder of a random vector),
             * D with mixed signs: indefinite, non-singular. */
            double v[NMAX], Q[NMAX * NMAX], D[NMAX], A[NMAX * NMAX], x[NMAX], b[NMAX], vv = 0;
            ccal_real a[NMAX * NMAX], bb[NMAX];
            int piv[NMAX], i, j, k, rank;
            for (i = 0; i < n; i++) {
                v[i] = test_range(&rng, -1, 1);
                vv += v[i] * v[i];
                D[i] = (i % 2 ? -1.0 : 1.0) * test_range(&rng, 0.5, 3);
                x[i] = test_range(&rng, -1, 1);
            }
            for (i = 0; i < n; i++) {
                for (j = 0; j < n; j++) {
                    Q[n * i + j] = (i == j ? 1.0 : 0.0) - 2 * v[i] * v[j] / vv;
                }
            }
            for (i = 0; i < n; i++) {
                for (j = 0; j < n; j++) {
                    double s = 0;
                    for (k = 0; k < n; k++) {
                        s += Q[n * i + k] * D[k] * Q[n * j + k];
                    }
                    A[n * i + j] = s;
                }
            }
            for (i = 0; i < n; i++) {
                b[i] = 0;
                for (j = 0; j < n; j++) {
                    b[i] += A[n * i + j] * x[j];
                }
            }
            to_real(a, A, n * n);
            to_real(bb, b, n);
            assert_status(ccal_ldlt_(a, n, piv, &rank), CCAL_OK);
            assert_int_equal(rank, n);
            assert_status(ccal_ldlt_solve_(a, n, piv, bb), CCAL_OK);
            for (i = 0; i < n; i++) {
                assert_near_rel(bb[i], x[i], TOLK(100));
            }
        }
    }
    {
        /* rank 2 positive semidefinite 3x3: v1 v1^T + v2 v2^T */
        static const double v1[3] = {1, 2, 3}, v2[3] = {-1, 0.5, 2};
        ccal_real a[9];
        int piv[3], rank = -1, i, j;
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++) {
                a[3 * i + j] = (ccal_real)(v1[i] * v1[j] + v2[i] * v2[j]);
            }
        }
        assert_status(ccal_ldlt_(a, 3, piv, &rank), CCAL_E_DEGENERATE);
        assert_int_equal(rank, 2);
    }
    {
        ccal_real a[4] = {0, 1, 1, 0}; /* zero diagonal: no diagonal pivot */
        int piv[2], rank = -1;
        assert_status(ccal_ldlt_(a, 2, piv, &rank), CCAL_E_DEGENERATE);
        assert_int_equal(rank, 0);
        a[0] = (ccal_real)NAN;
        assert_status(ccal_ldlt_(a, 2, piv, &rank), CCAL_E_INVALID);
        assert_status(ccal_ldlt_(a, 2, NULL, &rank), CCAL_E_INVALID);
    }
}

static void test_sym3_eig(void **state)
{
    /* A = V diag(w) V^T with V a rotation from fixed angles. */
    static const double w_true[3] = {-1.5, 0.25, 4};
    double V[9], c1 = cos(0.3), s1 = sin(0.3), c2 = cos(-1.1), s2 = sin(-1.1);
    double Rz[9] = {c1, -s1, 0, s1, c1, 0, 0, 0, 1}, Rx[9] = {1, 0, 0, 0, c2, -s2, 0, s2, c2};
    ccal_real A[9], w[3], E[9];
    int i, j, k;
    (void)state;
    matmul(V, Rz, Rx, 3, 0);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++) {
                s += V[3 * i + k] * w_true[k] * V[3 * j + k];
            }
            A[3 * i + j] = (ccal_real)s;
        }
    }
    assert_status(ccal_sym3_eig_(w, E, A), CCAL_OK);
    for (k = 0; k < 3; k++) {
        double dot = 0;
        assert_near_rel(w[k], w_true[k], TOLK(10));
        for (i = 0; i < 3; i++) {
            dot += (double)E[3 * i + k] * V[3 * i + k];
        }
        assert_near_rel(fabs(dot), 1.0, TOLK(5)); /* same direction up to sign */
    }
    {
        /* repeated eigenvalue: diag(2, 2, 5) rotated; eigenvectors must stay
         * orthonormal */
        ccal_real B[9] = {3.5, 1.5, 0, 1.5, 3.5, 0, 0, 0, 2};
        assert_status(ccal_sym3_eig_(w, E, B), CCAL_OK);
        assert_near_rel(w[0], 2, TOLK(5));
        assert_near_rel(w[1], 2, TOLK(5));
        assert_near_rel(w[2], 5, TOLK(5));
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++) {
                double s = 0;
                for (k = 0; k < 3; k++) {
                    s += (double)E[3 * k + i] * (double)E[3 * k + j];
                }
                assert_near_rel(s, i == j ? 1.0 : 0.0, TOLK(10));
            }
        }
        B[4] = (ccal_real)NAN;
        assert_status(ccal_sym3_eig_(w, E, B), CCAL_E_INVALID);
        assert_status(ccal_sym3_eig_(NULL, E, B), CCAL_E_INVALID);
    }
}

static void test_lstsq(void **state)
{
    /* Overdetermined, consistent, badly scaled columns: exact recovery. */
    test_rng rng = {777};
    enum { M = 12, N = 4 };
    static const double x_true[N] = {3e5, -2e-3, 0.5, 17};
    static const double colscale[N] = {1e-6, 1e3, 1, 1e-2};
    double Ad[M * N], bd[M];
    ccal_real A[M * N], b[M], x[N], work[2 * N];
    int i, j;
    (void)state;
    for (i = 0; i < M; i++) {
        bd[i] = 0;
        for (j = 0; j < N; j++) {
            Ad[N * i + j] = test_range(&rng, -1, 1) * colscale[j];
            bd[i] += Ad[N * i + j] * x_true[j];
        }
    }
    to_real(A, Ad, M * N);
    to_real(b, bd, M);
    assert_status(ccal_lstsq_(A, M, N, b, x, work, NULL), CCAL_OK);
    for (j = 0; j < N; j++) {
        assert_near_rel(x[j], x_true[j], TOLK(50));
    }
    /* Inconsistent: compare with the normal equations solved independently
     * (here in double with Cramer-free elimination via ccal_chol_ in double
     * builds; in float builds against a double Gauss-Jordan). */
    for (i = 0; i < M; i++) {
        bd[i] += test_range(&rng, -0.1, 0.1);
    }
    {
        double G[N * N], g[N], aug[N][N + 1];
        int k, r;
        for (j = 0; j < N; j++) {
            for (k = 0; k < N; k++) {
                G[N * j + k] = 0;
                for (i = 0; i < M; i++) {
                    G[N * j + k] += Ad[N * i + j] * Ad[N * i + k];
                }
            }
            g[j] = 0;
            for (i = 0; i < M; i++) {
                g[j] += Ad[N * i + j] * bd[i];
            }
        }
        /* Gauss-Jordan with partial pivoting on the scaled system
         * D G D y = D g, x = D y with D = 1/colscale. */
        for (j = 0; j < N; j++) {
            for (k = 0; k < N; k++) {
                aug[j][k] = G[N * j + k] / (colscale[j] * colscale[k]);
            }
            aug[j][N] = g[j] / colscale[j];
        }
        for (k = 0; k < N; k++) {
            int p = k;
            for (r = k + 1; r < N; r++) {
                if (fabs(aug[r][k]) > fabs(aug[p][k])) {
                    p = r;
                }
            }
            for (j = 0; j <= N; j++) {
                double t = aug[k][j];
                aug[k][j] = aug[p][j];
                aug[p][j] = t;
            }
            for (r = 0; r < N; r++) {
                double f;
                if (r == k) {
                    continue;
                }
                f = aug[r][k] / aug[k][k];
                for (j = k; j <= N; j++) {
                    aug[r][j] -= f * aug[k][j];
                }
            }
        }
        to_real(A, Ad, M * N);
        to_real(b, bd, M);
        assert_status(ccal_lstsq_(A, M, N, b, x, work, NULL), CCAL_OK);
        for (j = 0; j < N; j++) {
            double xj = aug[j][N] / aug[j][j] / colscale[j];
            assert_near_rel(x[j], xj, TOLK(50));
        }
    }
    /* rcond: 1 for orthogonal columns, small for nearly dependent ones */
    {
        ccal_real Q[12] = {2, 0, 0, 0, 3, 0, 0, 0, 4, 0, 0, 0}, q[4] = {2, 3, 4, 1}, xq[3], wq[6], rc;
        assert_status(ccal_lstsq_(Q, 4, 3, q, xq, wq, &rc), CCAL_OK);
        assert_near_rel(rc, 1, TOLK(5));
        assert_near_rel(xq[0], 1, TOLK(5));
        Q[0] = 1; Q[1] = 1; Q[3] = 1; Q[4] = (ccal_real)1.001; Q[8] = 1;
        Q[2] = Q[5] = Q[6] = Q[7] = Q[9] = Q[10] = Q[11] = 0;
        q[0] = 1; q[1] = 1; q[2] = 1; q[3] = 0;
        assert_status(ccal_lstsq_(Q, 4, 3, q, xq, wq, &rc), CCAL_OK);
        assert_true((double)rc < 1e-3 && (double)rc > 1e-5);
    }
    /* Rank-deficient: column 2 = 2 * column 0. */
    to_real(A, Ad, M * N);
    for (i = 0; i < M; i++) {
        A[N * i + 2] = 2 * A[N * i + 0];
    }
    to_real(b, bd, M);
    assert_status(ccal_lstsq_(A, M, N, b, x, work, NULL), CCAL_E_DEGENERATE);
    /* nearly: column 2 = 2 * column 0, each entry moved by 0.05 of the rank
     * bound (relative), so R's third diagonal is below the bound but not
     * zero */
    to_real(A, Ad, M * N);
    for (i = 0; i < M; i++) {
        A[N * i + 2] = 2 * A[N * i + 0] * (1 + CCAL_R(0.05) * CCAL_RANK_TOL_ * (ccal_real)(i % 3 - 1));
    }
    assert_status(ccal_lstsq_(A, M, N, b, x, work, NULL), CCAL_E_DEGENERATE);
    to_real(A, Ad, M * N);
    for (i = 0; i < M; i++) {
        A[N * i + 1] = 0;
    }
    assert_status(ccal_lstsq_(A, M, N, b, x, work, NULL), CCAL_E_DEGENERATE);
    assert_status(ccal_lstsq_(A, 3, N, b, x, work, NULL), CCAL_E_INVALID);
    to_real(A, Ad, M * N);
    b[5] = (ccal_real)NAN;
    assert_status(ccal_lstsq_(A, M, N, b, x, work, NULL), CCAL_E_INVALID);
    assert_status(ccal_lstsq_(A, M, N, b, x, NULL, NULL), CCAL_E_INVALID);
}

static void test_chol_core_pivot_extremes(void **state)
{
    /* pivots by hand: [4 2 0; 2 2 0; 0 0 3] gives d = 4, 2 - 2^2/4 = 1, 3:
     * the smallest is in the middle, the largest first */
    ccal_real A[9] = {4, 2, 0, 2, 2, 0, 0, 0, 3}, B[9] = {3, 0, 0, 0, 1, 0, 0, 0, 4};
    ccal_real pmin = -1, pmax = -1;
    int rank = -1;
    (void)state;
    assert_int_equal(ccal_chol_core_(A, 3, (ccal_real)1e-6, &rank, &pmin, &pmax), 1);
    assert_int_equal(rank, 3);
    assert_near(pmin, 1, 8 * EPS);
    assert_near(pmax, 4, 8 * EPS);
    /* diag(3, 1, 4): the largest last */
    assert_int_equal(ccal_chol_core_(B, 3, (ccal_real)1e-6, &rank, &pmin, &pmax), 1);
    assert_near(pmin, 1, 0);
    assert_near(pmax, 4, 0);
}

/* The 2 x 2 symmetric solve: Cramer's values for a conditioned system;
 * the conditioning bound det > k eps a c strict, met exactly by a = c = 1,
 * b = 1 - (k/2) eps (b^2 rounds to 1 - k eps, det is then exactly k eps:
 * refused, x untouched) and taken one rounding further (x then to 1e-3:
 * det ~ k eps carries the rounding of b^2, eps / 4, in double arithmetic
 * as in the reference); a singular, an indefinite and a non-finite system
 * refused. */
static void test_solve_sym2(void **state)
{
    const ccal_real r[2] = {3, -1};
    ccal_real x[2];
    int q;
    (void)state;
    assert_int_equal(ccal_solve_sym2_(4, 1, 2, r, x, 1), 1); /* det 7 */
    assert_near((double)x[0], 7.0 / 7, TOLK(4));
    assert_near((double)x[1], -7.0 / 7, TOLK(4));
    for (q = 0; q < 2; q++) {
        const ccal_real k = q ? CCAL_R(1e3) : CCAL_R(1);
        const ccal_real eps = (ccal_real)EPS;
        volatile ccal_real b0 = CCAL_R(1) - CCAL_R(0.5) * k * eps, b1 = CCAL_R(1) - (CCAL_R(0.5) * k + 1) * eps;
        x[0] = x[1] = 42;
        assert_true(CCAL_R(1) - b0 * b0 == k * eps);
        assert_int_equal(ccal_solve_sym2_(1, b0, 1, r, x, k), 0);
        assert_true(x[0] == 42 && x[1] == 42);
        assert_int_equal(ccal_solve_sym2_(1, b1, 1, r, x, k), 1);
        assert_near((double)x[0], (3.0 + (double)b1) / (1.0 - (double)b1 * (double)b1),
                    1e-3 * fabs((3.0 + (double)b1) / (1.0 - (double)b1 * (double)b1)));
    }
    assert_int_equal(ccal_solve_sym2_(1, 1, 1, r, x, 1), 0);
    assert_int_equal(ccal_solve_sym2_(1, 2, 1, r, x, 1), 0);
    assert_int_equal(ccal_solve_sym2_((ccal_real)NAN, 0, 1, r, x, 1), 0);
}

/* ccal_solve_spd3_ is ccal_chol_ + ccal_chol_solve_ unrolled: the same x
 * bit for bit on random SPD systems (and x solves them); each pivot refused
 * where it meets CCAL_RANK_TOL_ times the largest diagonal exactly, taken
 * one rounding above (both as ccal_chol_ decides); a zero, an indefinite and
 * every non-finite entry refused with x untouched. */
static void test_solve_spd3(void **state)
{
    test_rng rng = {UINT64_C(0x2545f4914f6cdd1d)};
    const ccal_real b[3] = {1, -2, 0.5};
    ccal_real x[3];
    int trial, q, i, ok, taken = 0;
    (void)state;
    for (trial = 0; trial < 200; trial++) {
        double A[9], xt[3], bt[3];
        ccal_real a[6], L[9], bb[3];
        random_spd(A, 3, &rng, trial % 2 ? 1e-4 : 0.5);
        for (i = 0; i < 3; i++) {
            xt[i] = test_range(&rng, -2, 2);
        }
        for (i = 0; i < 3; i++) {
            bt[i] = A[3 * i] * xt[0] + A[3 * i + 1] * xt[1] + A[3 * i + 2] * xt[2];
        }
        to_real(L, A, 9);
        to_real(bb, bt, 3);
        a[0] = L[0], a[1] = L[1], a[2] = L[2], a[3] = L[4], a[4] = L[5], a[5] = L[8];
        ok = ccal_solve_spd3_(a, bb, x);
        assert_int_equal(ok, ccal_chol_(L, 3, NULL) == CCAL_OK); /* the same decision */
        if (!ok) {
            continue; /* a near-singular draw (float) */
        }
        taken++;
        assert_status(ccal_chol_solve_(L, 3, bb), CCAL_OK);
        for (i = 0; i < 3; i++) {
            assert_true(x[i] == bb[i]);
        }
        if (trial % 2 == 0) { /* conditioned: x is the solution */
            for (i = 0; i < 3; i++) {
                assert_near_rel(x[i], xt[i], TOLK(100));
            }
        }
    }
    assert_true(taken >= 150);
    for (q = 0; q < 3; q++) { /* pivot q of diag(1, 1, 1) with entry q at the bound */
        const ccal_real tol = CCAL_RANK_TOL_;
        const ccal_real above = tol + tol * (ccal_real)EPS;
        ccal_real a[6] = {1, 0, 0, 1, 0, 1}, F[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        const int di[3] = {0, 3, 5};
        a[di[q]] = tol;
        F[4 * q] = tol;
        x[0] = x[1] = x[2] = 42;
        assert_int_equal(ccal_solve_spd3_(a, b, x), 0);
        assert_true(x[0] == 42 && x[1] == 42 && x[2] == 42);
        assert_status(ccal_chol_(F, 3, NULL), CCAL_E_DEGENERATE);
        assert_true(above > tol);
        a[di[q]] = above;
        assert_int_equal(ccal_solve_spd3_(a, b, x), 1);
        assert_near_rel(x[q], (double)b[q] / (double)above, TOLK(4));
    }
    {
        const ccal_real zero[6] = {0, 0, 0, 0, 0, 0}, indef[6] = {1, 2, 0, 1, 0, 1};
        assert_int_equal(ccal_solve_spd3_(zero, b, x), 0);
        assert_int_equal(ccal_solve_spd3_(indef, b, x), 0);
    }
    for (q = 0; q < 12; q++) {
        ccal_real a[6] = {4, 1, 0.5, 3, 0.25, 2};
        a[q % 6] = q < 6 ? (ccal_real)NAN : (ccal_real)INFINITY;
        x[0] = x[1] = x[2] = 42;
        assert_int_equal(ccal_solve_spd3_(a, b, x), 0);
        assert_true(x[0] == 42 && x[1] == 42 && x[2] == 42);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chol_core_pivot_extremes),
        cmocka_unit_test(test_chol_known_factor),
        cmocka_unit_test(test_chol_random_spd_solve_and_inverse),
        cmocka_unit_test(test_chol_singular_indefinite_nan),
        cmocka_unit_test(test_triangular_solves),
        cmocka_unit_test(test_ldlt_indefinite_and_semidefinite),
        cmocka_unit_test(test_sym3_eig),
        cmocka_unit_test(test_lstsq),
        cmocka_unit_test(test_solve_sym2),
        cmocka_unit_test(test_solve_spd3),
    };
    return cmocka_run_group_tests_name("linalg", tests, NULL, NULL);
}
