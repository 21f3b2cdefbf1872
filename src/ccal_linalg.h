/* SPDX-License-Identifier: MIT */
/* Small dense linear algebra for the solvers (internal, not installed).
 * Matrices are row-major with leading dimension n (A[n*i + j]); nothing
 * allocates, the caller owns every buffer. Failures: CCAL_E_INVALID for NULL,
 * bad sizes or non-finite input, CCAL_E_DEGENERATE for singular /
 * rank-deficient / (for Cholesky) non-positive-definite input. No routine
 * writes NaN into its outputs on a failure path it detects. */
#ifndef CCAL_LINALG_H
#define CCAL_LINALG_H

#include "ccal_internal.h"

/* Relative pivot tolerance for rank decisions: a pivot below
 * ccal_rank_tol_(n) * (largest diagonal of the input) counts as zero.
 * About n^2 eps for a product of n pivots: CCAL_RANK_TOL_, 1e-12 in
 * double, 1e-5 in float, for the sizes used here. */
#if CCAL_REAL_IS_FLOAT
#define CCAL_RANK_TOL_ CCAL_R(1e-5)
#else
#define CCAL_RANK_TOL_ CCAL_R(1e-12)
#endif
ccal_real ccal_rank_tol_(int n);

/* Cholesky A = L L^T of the symmetric n x n matrix (lower triangle read),
 * in place: L replaces the lower triangle, the strict upper triangle is set
 * to 0. *rank (may be NULL) receives the number of pivots accepted. */
ccal_status ccal_chol_(ccal_real *A, int n, int *rank);
/* The factorisation itself, without input checks: pivots must exceed tol
 * (absolute); the strict upper triangle is left as it was. rank, pmin and
 * pmax (may be NULL) receive the pivots accepted and the smallest and
 * largest pivot (before the square root). Returns 0 on a failed pivot. */
int ccal_chol_core_(ccal_real *A, int n, ccal_real tol, int *rank, ccal_real *pmin, ccal_real *pmax);
/* Solves L L^T x = b in place (b becomes x). */
ccal_status ccal_chol_solve_(const ccal_real *L, int n, ccal_real *b);
/* Ainv = (L L^T)^-1 from the factor (Ainv may not alias L). */
ccal_status ccal_chol_inverse_(ccal_real *Ainv, const ccal_real *L, int n);

/* Triangular solves in place: L y = b (lower), L^T x = b, U x = b (upper). */
ccal_status ccal_trsv_lower_(const ccal_real *L, int n, ccal_real *b);
ccal_status ccal_trsv_lower_t_(const ccal_real *L, int n, ccal_real *b);
ccal_status ccal_trsv_upper_(const ccal_real *U, int n, ccal_real *b);

/* Pivoted LDL^T of the symmetric n x n matrix (lower triangle read):
 * P A P^T = L D L^T with the largest remaining |diagonal| as pivot. Unit L is
 * stored strictly below the diagonal, D on it; perm[k] (>= k) is the row
 * swapped with row k at step k (LAPACK "ipiv" style). Works for definite, semidefinite and for indefinite matrices
 * whose diagonal pivots do not vanish; *rank (may be NULL) is the number of
 * pivots accepted; a smaller rank gives CCAL_E_DEGENERATE. */
ccal_status ccal_ldlt_(ccal_real *A, int n, int *perm, int *rank);
/* Solves A x = b in place from the ccal_ldlt_ factors. */
ccal_status ccal_ldlt_solve_(const ccal_real *LD, int n, const int *perm, ccal_real *b);

/* Symmetric 3 x 3 eigen-decomposition by cyclic Jacobi (at most 32 sweeps):
 * w ascending, V's columns the unit eigenvectors (A = V diag(w) V^T). */
ccal_status ccal_sym3_eig_(ccal_real w[3], ccal_real V[9], const ccal_real A[9]);

/* Cyclic Jacobi eigen-decomposition of the symmetric n x n matrix A (full
 * storage, destroyed: its diagonal ends as the eigenvalues) into V's
 * columns (n x n); at most 50 sweeps. The eigenvalues in w, unsorted. */
void ccal_sym_eig_(ccal_real *A, ccal_real *V, ccal_real *w, int n);

/* Least squares min |A x - b| for the m x n matrix A (m >= n >= 1) by
 * Householder QR after scaling each column to unit norm. A and b are
 * overwritten; work holds 2n values. Rank-deficient A (a zero column, or an
 * R diagonal below ccal_rank_tol_) gives CCAL_E_DEGENERATE. rcond (may be
 * NULL) receives min|R_kk| / max|R_kk| of the column-scaled problem, a cheap
 * reciprocal-condition estimate (1: orthogonal columns; near 0: ill-posed). */
ccal_status ccal_lstsq_(ccal_real *A, int m, int n, ccal_real *b, ccal_real *x,
                        ccal_real *work, ccal_real *rcond);

/* Solves the symmetric 2 x 2 system [a b; b c] x = r by Cramer's rule when
 * it is conditioned, det = a c - b^2 > k eps a c (k >= 1: det is then
 * positive and a c finite); returns 0 otherwise, x untouched. Inline: the
 * chessboard's sub-pixel loop calls it per iteration (optimising builds
 * inline it). */
static inline int ccal_solve_sym2_(ccal_real a, ccal_real b, ccal_real c, const ccal_real r[2], ccal_real x[2],
                                   ccal_real k)
{
    const ccal_real det = a * c - b * b;
    if (!(det > k * CCAL_EPS_ * (a * c))) {
        return 0;
    }
    x[0] = (c * r[0] - b * r[1]) / det;
    x[1] = (a * r[1] - b * r[0]) / det;
    return 1;
}

/* Solves the symmetric 3 x 3 system A x = b, A's upper triangle given as
 * a = {A00, A01, A02, A11, A12, A22}, by ccal_chol_ and ccal_chol_solve_'s
 * arithmetic unrolled (each pivot above CCAL_RANK_TOL_ times the largest
 * diagonal entry). Returns 0 when a pivot fails, x untouched: also for a
 * non-finite entry, which reaches a pivot test as inf or NaN (a diagonal
 * one through the bound). Inline: the triangulation's per-point solve. */
static inline int ccal_solve_spd3_(const ccal_real a[6], const ccal_real b[3], ccal_real x[3])
{
    ccal_real m = ccal_fabs_(a[0]), l00, l10, l20, l11, l21, l22, d, y0, y1, y2;
    m = ccal_fabs_(a[3]) > m ? ccal_fabs_(a[3]) : m;
    m = ccal_fabs_(a[5]) > m ? ccal_fabs_(a[5]) : m;
    if (!(m > CCAL_R(0))) {
        return 0;
    }
    m *= CCAL_RANK_TOL_;
    if (!(a[0] > m)) {
        return 0;
    }
    l00 = ccal_sqrt_(a[0]);
    l10 = a[1] / l00;
    l20 = a[2] / l00;
    d = a[3] - l10 * l10;
    if (!(d > m)) {
        return 0;
    }
    l11 = ccal_sqrt_(d);
    l21 = (a[4] - l20 * l10) / l11;
    d = a[5] - l20 * l20 - l21 * l21;
    if (!(d > m)) {
        return 0;
    }
    l22 = ccal_sqrt_(d);
    y0 = b[0] / l00;
    y1 = (b[1] - l10 * y0) / l11;
    y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
    x[2] = y2 / l22;
    x[1] = (y1 - l21 * x[2]) / l11;
    x[0] = (y0 - l10 * x[1] - l20 * x[2]) / l00;
    return 1;
}

#endif /* CCAL_LINALG_H */
