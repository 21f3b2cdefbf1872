/* SPDX-License-Identifier: MIT */
/* Small dense linear algebra (see ccal_linalg.h). */
#include "ccal_linalg.h"

int ccal_cov_ok_(const ccal_real *C, int n, int ld)
{
    int i, j;
    for (i = 0; i < n; i++) {
        if (!ccal_finite_n_(C + (size_t)ld * (size_t)i, (size_t)n) || !(C[ld * i + i] >= CCAL_R(0))) {
            return 0;
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) {
            /* |correlation| <= 1, with room for rounding (0.1 %) */
            ccal_real a = C[ld * i + j], b = C[ld * j + i];
            ccal_real lim = CCAL_R(1.001) * ccal_sqrt_(C[ld * i + i]) * ccal_sqrt_(C[ld * j + j]);
            if (!(ccal_fabs_(a) <= lim && ccal_fabs_(b) <= lim)) {
                return 0;
            }
        }
    }
    return 1;
}

ccal_real ccal_rank_tol_(int n)
{
    (void)n;
    return CCAL_RANK_TOL_;
}

static int sym_ok_(const ccal_real *A, int n)
{
    int i, j;
    for (i = 0; i < n; i++) {
        for (j = 0; j <= i; j++) {
            if (!isfinite(A[n * i + j])) {
                return 0;
            }
        }
    }
    return 1;
}

static ccal_real max_abs_diag_(const ccal_real *A, int n)
{
    ccal_real m = CCAL_R(0);
    int i;
    for (i = 0; i < n; i++) {
        ccal_real a = ccal_fabs_(A[n * i + i]);
        if (a > m) {
            m = a;
        }
    }
    return m;
}

int ccal_chol_core_(ccal_real *A, int n, ccal_real tol, int *rank, ccal_real *pmin, ccal_real *pmax)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        ccal_real d = A[n * j + j];
        for (k = 0; k < j; k++) {
            d -= A[n * j + k] * A[n * j + k];
        }
        if (!(d > tol)) {
            return 0;
        }
        if (pmin != NULL && (j == 0 || d < *pmin)) {
            *pmin = d;
        }
        if (pmax != NULL && (j == 0 || d > *pmax)) {
            *pmax = d;
        }
        d = ccal_sqrt_(d);
        A[n * j + j] = d;
        for (i = j + 1; i < n; i++) {
            ccal_real s = A[n * i + j];
            for (k = 0; k < j; k++) {
                s -= A[n * i + k] * A[n * j + k];
            }
            A[n * i + j] = s / d;
        }
        if (rank != NULL) {
            *rank = j + 1;
        }
    }
    return 1;
}

ccal_status ccal_chol_(ccal_real *A, int n, int *rank)
{
    int i, j;
    ccal_real scale;
    CCAL_CHECK_(A != NULL && n >= 1);
    CCAL_CHECK_(sym_ok_(A, n));
    scale = max_abs_diag_(A, n);
    if (rank != NULL) {
        *rank = 0;
    }
    if (!(scale > CCAL_R(0)) ||
        !ccal_chol_core_(A, n, ccal_rank_tol_(n) * scale, rank, NULL, NULL)) {
        return CCAL_E_DEGENERATE;
    }
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            A[n * i + j] = CCAL_R(0);
        }
    }
    return CCAL_OK;
}

ccal_status ccal_trsv_lower_(const ccal_real *L, int n, ccal_real *b)
{
    int i, k;
    CCAL_CHECK_(L != NULL && b != NULL && n >= 1);
    for (i = 0; i < n; i++) {
        ccal_real s = b[i];
        if (L[n * i + i] == CCAL_R(0)) {
            return CCAL_E_DEGENERATE;
        }
        for (k = 0; k < i; k++) {
            s -= L[n * i + k] * b[k];
        }
        b[i] = s / L[n * i + i];
    }
    return CCAL_OK;
}

ccal_status ccal_trsv_lower_t_(const ccal_real *L, int n, ccal_real *b)
{
    int i, k;
    CCAL_CHECK_(L != NULL && b != NULL && n >= 1);
    for (i = n - 1; i >= 0; i--) {
        ccal_real s = b[i];
        if (L[n * i + i] == CCAL_R(0)) {
            return CCAL_E_DEGENERATE;
        }
        for (k = i + 1; k < n; k++) {
            s -= L[n * k + i] * b[k];
        }
        b[i] = s / L[n * i + i];
    }
    return CCAL_OK;
}

ccal_status ccal_trsv_upper_(const ccal_real *U, int n, ccal_real *b)
{
    int i, k;
    CCAL_CHECK_(U != NULL && b != NULL && n >= 1);
    for (i = n - 1; i >= 0; i--) {
        ccal_real s = b[i];
        if (U[n * i + i] == CCAL_R(0)) {
            return CCAL_E_DEGENERATE;
        }
        for (k = i + 1; k < n; k++) {
            s -= U[n * i + k] * b[k];
        }
        b[i] = s / U[n * i + i];
    }
    return CCAL_OK;
}

ccal_status ccal_chol_solve_(const ccal_real *L, int n, ccal_real *b)
{
    CCAL_TRY_(ccal_trsv_lower_(L, n, b));
    return ccal_trsv_lower_t_(L, n, b);
}

ccal_status ccal_chol_inverse_(ccal_real *Ainv, const ccal_real *L, int n)
{
    int i, j, k;
    CCAL_CHECK_(Ainv != NULL && L != NULL && Ainv != L && n >= 1);
    for (i = 0; i < n; i++) {
        if (!(L[n * i + i] != CCAL_R(0))) {
            return CCAL_E_DEGENERATE;
        }
    }
    /* Column j of the inverse: L L^T x = e_j; written as row j (symmetric). */
    for (j = 0; j < n; j++) {
        ccal_real *x = Ainv + (size_t)n * (size_t)j;
        for (k = 0; k < n; k++) {
            x[k] = (k == j) ? CCAL_R(1) : CCAL_R(0);
        }
        CCAL_TRY_(ccal_chol_solve_(L, n, x));
    }
    /* Symmetrise against rounding. */
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            ccal_real m = CCAL_R(0.5) * (Ainv[n * i + j] + Ainv[n * j + i]);
            Ainv[n * i + j] = m;
            Ainv[n * j + i] = m;
        }
    }
    return CCAL_OK;
}

/* Swaps rows/columns p and q of the symmetric matrix held in its lower
 * triangle. */
static void sym_swap_(ccal_real *A, int n, int p, int q)
{
    int k;
    ccal_real t;
    if (p == q) {
        return;
    }
    if (p > q) {
        int s = p;
        p = q;
        q = s;
    }
    for (k = 0; k < n; k++) {
        ccal_real *a, *b;
        /* element (p,k) and (q,k) in lower-triangle storage */
        if (k == p || k == q) {
            continue;
        }
        a = (k < p) ? &A[n * p + k] : &A[n * k + p];
        b = (k < q) ? &A[n * q + k] : &A[n * k + q];
        t = *a;
        *a = *b;
        *b = t;
    }
    t = A[n * p + p];
    A[n * p + p] = A[n * q + q];
    A[n * q + q] = t;
}

ccal_status ccal_ldlt_(ccal_real *A, int n, int *perm, int *rank)
{
    int i, j, k;
    ccal_real tol;
    CCAL_CHECK_(A != NULL && perm != NULL && n >= 1);
    CCAL_CHECK_(sym_ok_(A, n));
    tol = ccal_rank_tol_(n) * max_abs_diag_(A, n);
    if (rank != NULL) {
        *rank = 0;
    }
    if (!(tol > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    for (k = 0; k < n; k++) {
        /* Pivot: largest |remaining diagonal|. The trailing block holds the
         * Schur complement, updated in place below. */
        int p = k;
        ccal_real best = ccal_fabs_(A[n * k + k]);
        ccal_real d;
        for (i = k + 1; i < n; i++) {
            ccal_real a = ccal_fabs_(A[n * i + i]);
            if (a > best) {
                best = a;
                p = i;
            }
        }
        if (!(best > tol)) {
            return CCAL_E_DEGENERATE;
        }
        sym_swap_(A, n, k, p);
        perm[k] = p;
        d = A[n * k + k];
        for (i = k + 1; i < n; i++) {
            A[n * i + k] /= d; /* l_ik */
        }
        for (i = k + 1; i < n; i++) {
            ccal_real lik = A[n * i + k] * d;
            for (j = k + 1; j <= i; j++) {
                A[n * i + j] -= lik * A[n * j + k];
            }
        }
        if (rank != NULL) {
            *rank = k + 1;
        }
    }
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            A[n * i + j] = CCAL_R(0);
        }
    }
    return CCAL_OK;
}

ccal_status ccal_ldlt_solve_(const ccal_real *LD, int n, const int *piv, ccal_real *b)
{
    int i, k;
    CCAL_CHECK_(LD != NULL && piv != NULL && b != NULL && n >= 1);
    for (i = 0; i < n; i++) {
        CCAL_CHECK_(piv[i] >= i && piv[i] < n);
        if (LD[n * i + i] == CCAL_R(0)) {
            return CCAL_E_DEGENERATE;
        }
    }
    /* y = P b: replay the swaps in order. */
    for (k = 0; k < n; k++) {
        ccal_real t = b[k];
        b[k] = b[piv[k]];
        b[piv[k]] = t;
    }
    for (i = 0; i < n; i++) { /* L z = y */
        for (k = 0; k < i; k++) {
            b[i] -= LD[n * i + k] * b[k];
        }
    }
    for (i = 0; i < n; i++) { /* D w = z */
        b[i] /= LD[n * i + i];
    }
    for (i = n - 1; i >= 0; i--) { /* L^T v = w */
        for (k = i + 1; k < n; k++) {
            b[i] -= LD[n * k + i] * b[k];
        }
    }
    for (k = n - 1; k >= 0; k--) { /* x = P^T v */
        ccal_real t = b[k];
        b[k] = b[piv[k]];
        b[piv[k]] = t;
    }
    return CCAL_OK;
}

ccal_status ccal_sym3_eig_(ccal_real w[3], ccal_real V[9], const ccal_real A[9])
{
    ccal_real a[9];
    int i, j, sweep;
    CCAL_CHECK_(w != NULL && V != NULL && A != NULL);
    CCAL_CHECK_(ccal_finite_n_(A, 9));
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            /* symmetric part, so a slightly asymmetric input is tolerated */
            a[3 * i + j] = CCAL_R(0.5) * (A[3 * i + j] + A[3 * j + i]);
            V[3 * i + j] = (i == j) ? CCAL_R(1) : CCAL_R(0);
        }
    }
    for (sweep = 0; sweep < 32; sweep++) {
        ccal_real off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
        ccal_real diag = a[0] * a[0] + a[4] * a[4] + a[8] * a[8];
        int p, q;
        if (off <= CCAL_EPS_ * CCAL_EPS_ * diag || off == CCAL_R(0)) {
            break;
        }
        for (p = 0; p < 2; p++) {
            for (q = p + 1; q < 3; q++) {
                ccal_real apq = a[3 * p + q];
                ccal_real theta, t, c, s;
                int k;
                if (apq == CCAL_R(0)) {
                    continue;
                }
                /* Jacobi rotation that zeroes a_pq (Golub & Van Loan 8.4). */
                theta = (a[3 * q + q] - a[3 * p + p]) / (CCAL_R(2) * apq);
                t = CCAL_R(1) / (ccal_fabs_(theta) + ccal_sqrt_(theta * theta + CCAL_R(1)));
                if (theta < CCAL_R(0)) {
                    t = -t;
                }
                c = CCAL_R(1) / ccal_sqrt_(t * t + CCAL_R(1));
                s = t * c;
                for (k = 0; k < 3; k++) { /* A <- A J */
                    ccal_real akp = a[3 * k + p], akq = a[3 * k + q];
                    a[3 * k + p] = c * akp - s * akq;
                    a[3 * k + q] = s * akp + c * akq;
                }
                for (k = 0; k < 3; k++) { /* A <- J^T A */
                    ccal_real apk = a[3 * p + k], aqk = a[3 * q + k];
                    a[3 * p + k] = c * apk - s * aqk;
                    a[3 * q + k] = s * apk + c * aqk;
                }
                for (k = 0; k < 3; k++) { /* V <- V J */
                    ccal_real vkp = V[3 * k + p], vkq = V[3 * k + q];
                    V[3 * k + p] = c * vkp - s * vkq;
                    V[3 * k + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    if (sweep == 32) {
        return CCAL_E_NOT_CONVERGED;
    }
    for (i = 0; i < 3; i++) {
        w[i] = a[3 * i + i];
    }
    /* Sort ascending (three elements: simple exchange sort). */
    for (i = 0; i < 2; i++) {
        for (j = i + 1; j < 3; j++) {
            if (w[j] < w[i]) {
                int k;
                ccal_real t = w[i];
                w[i] = w[j];
                w[j] = t;
                for (k = 0; k < 3; k++) {
                    t = V[3 * k + i];
                    V[3 * k + i] = V[3 * k + j];
                    V[3 * k + j] = t;
                }
            }
        }
    }
    return CCAL_OK;
}

ccal_status ccal_lstsq_(ccal_real *A, int m, int n, ccal_real *b, ccal_real *x,
                        ccal_real *work, ccal_real *rcond)
{
    ccal_real *scale, *rdiag;
    ccal_real rmax = CCAL_R(0), tol;
    int i, j, k;
    CCAL_CHECK_(A != NULL && b != NULL && x != NULL && work != NULL);
    CCAL_CHECK_(n >= 1 && m >= n);
    scale = work;    /* n column scales (no arithmetic on work before the NULL check) */
    rdiag = work + n; /* n diagonal entries of R */
    CCAL_CHECK_(ccal_finite_n_(A, (size_t)m * (size_t)n) && ccal_finite_n_(b, (size_t)m));
    /* Column scaling: unit-norm columns (conditioning, and a scale-free rank
     * decision). */
    for (j = 0; j < n; j++) {
        ccal_real s = CCAL_R(0), cmax = CCAL_R(0);
        for (i = 0; i < m; i++) {
            ccal_real a = ccal_fabs_(A[n * i + j]);
            if (a > cmax) {
                cmax = a;
            }
        }
        if (!(cmax > CCAL_R(0))) {
            return CCAL_E_DEGENERATE;
        }
        for (i = 0; i < m; i++) {
            ccal_real a = A[n * i + j] / cmax;
            s += a * a;
        }
        s = cmax * ccal_sqrt_(s);
        scale[j] = s;
        for (i = 0; i < m; i++) {
            A[n * i + j] /= s;
        }
    }
    /* Householder QR: column k reflected onto e_k; Q^T applied to b. */
    for (k = 0; k < n; k++) {
        ccal_real norm = CCAL_R(0), vmax = CCAL_R(0), alpha, vtv, dot;
        for (i = k; i < m; i++) {
            ccal_real a = ccal_fabs_(A[n * i + k]);
            if (a > vmax) {
                vmax = a;
            }
        }
        if (!(vmax > CCAL_R(0))) {
            return CCAL_E_DEGENERATE;
        }
        for (i = k; i < m; i++) {
            ccal_real a = A[n * i + k] / vmax;
            norm += a * a;
        }
        norm = vmax * ccal_sqrt_(norm);
        alpha = (A[n * k + k] > CCAL_R(0)) ? -norm : norm;
        /* v = a - alpha e_k, stored in place of column k */
        A[n * k + k] -= alpha;
        vtv = CCAL_R(0);
        for (i = k; i < m; i++) {
            vtv += A[n * i + k] * A[n * i + k];
        }
        rdiag[k] = alpha;
        if (ccal_fabs_(alpha) > rmax) {
            rmax = ccal_fabs_(alpha);
        }
        for (j = k + 1; j < n; j++) {
            dot = CCAL_R(0);
            for (i = k; i < m; i++) {
                dot += A[n * i + k] * A[n * i + j];
            }
            dot = CCAL_R(2) * dot / vtv;
            for (i = k; i < m; i++) {
                A[n * i + j] -= dot * A[n * i + k];
            }
        }
        dot = CCAL_R(0);
        for (i = k; i < m; i++) {
            dot += A[n * i + k] * b[i];
        }
        dot = CCAL_R(2) * dot / vtv;
        for (i = k; i < m; i++) {
            b[i] -= dot * A[n * i + k];
        }
    }
    tol = ccal_rank_tol_(n) * rmax;
    {
        ccal_real rmin = rmax;
        for (k = 0; k < n; k++) {
            if (!(ccal_fabs_(rdiag[k]) > tol)) {
                return CCAL_E_DEGENERATE;
            }
            if (ccal_fabs_(rdiag[k]) < rmin) {
                rmin = ccal_fabs_(rdiag[k]);
            }
        }
        if (rcond != NULL) {
            *rcond = rmin / rmax;
        }
    }
    /* Back substitution with R (upper part of A, diagonal in rdiag). */
    for (k = n - 1; k >= 0; k--) {
        ccal_real s = b[k];
        for (j = k + 1; j < n; j++) {
            s -= A[n * k + j] * x[j];
        }
        x[k] = s / rdiag[k];
    }
    for (j = 0; j < n; j++) {
        x[j] /= scale[j];
    }
    return CCAL_OK;
}

/* Cyclic Jacobi eigen-decomposition of the symmetric n x n matrix A (full
 * storage, destroyed: its diagonal ends as the eigenvalues) into V's
 * columns; at most 50 sweeps. The eigenvalues in w, unsorted. */
void ccal_sym_eig_(ccal_real *A, ccal_real *V, ccal_real *w, int n)
{
    int sweep, p, q, k;
    for (p = 0; p < n * n; p++) {
        V[p] = CCAL_R(0);
    }
    for (p = 0; p < n; p++) {
        V[n * p + p] = CCAL_R(1);
    }
    for (sweep = 0; sweep < 50; sweep++) {
        ccal_real off = CCAL_R(0), diag = CCAL_R(0);
        for (p = 0; p < n; p++) {
            diag += A[n * p + p] * A[n * p + p];
            for (q = p + 1; q < n; q++) {
                off += A[n * p + q] * A[n * p + q];
            }
        }
        if (!(off > CCAL_EPS_ * CCAL_EPS_ * diag)) {
            break;
        }
        for (p = 0; p < n; p++) {
            for (q = p + 1; q < n; q++) {
                const ccal_real apq = A[n * p + q];
                ccal_real th, t, c, s;
                if (apq == CCAL_R(0)) {
                    continue;
                }
                /* the rotation that zeroes A[p][q] */
                th = (A[n * q + q] - A[n * p + p]) / (CCAL_R(2) * apq);
                t = (th >= CCAL_R(0) ? CCAL_R(1) : -CCAL_R(1)) / (ccal_fabs_(th) + ccal_sqrt_(th * th + CCAL_R(1)));
                c = CCAL_R(1) / ccal_sqrt_(t * t + CCAL_R(1));
                s = t * c;
                for (k = 0; k < n; k++) { /* A <- A G (columns p, q) */
                    const ccal_real akp = A[n * k + p], akq = A[n * k + q];
                    A[n * k + p] = c * akp - s * akq;
                    A[n * k + q] = s * akp + c * akq;
                }
                for (k = 0; k < n; k++) { /* A <- G^T A (rows p, q) */
                    const ccal_real apk = A[n * p + k], aqk = A[n * q + k];
                    A[n * p + k] = c * apk - s * aqk;
                    A[n * q + k] = s * apk + c * aqk;
                }
                for (k = 0; k < n; k++) {
                    const ccal_real vkp = V[n * k + p], vkq = V[n * k + q];
                    V[n * k + p] = c * vkp - s * vkq;
                    V[n * k + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    for (p = 0; p < n; p++) {
        w[p] = A[n * p + p];
    }
}
