/* SPDX-License-Identifier: MIT */
/* Lens distortion models of OpenCV on normalised coordinates (see
 * ccal/lens.h for the formulas and the coefficient order). */
#include <string.h>

#include "ccal/lens.h"
#include "ccal_internal.h"

#define SCAN_N_ 1024
#define BISECT_N_ 64

int ccal_lens_ncoef(ccal_lens_model model)
{
    switch (model) {
    case CCAL_LENS_NONE: return 0;
    case CCAL_LENS_RADTAN: return 5;
    case CCAL_LENS_RATIONAL: return 8;
    case CCAL_LENS_FISHEYE: return 4;
    default: return -1;
    }
}

/* known model, finite coefficients, the unused ones 0 */
int ccal_lens_ok_(const ccal_lens *lens)
{
    int k, nk;
    if (lens == NULL || !ccal_finite_n_(lens->k, CCAL_LENS_NK)) {
        return 0;
    }
    nk = ccal_lens_ncoef(lens->model);
    if (nk < 0) {
        return 0;
    }
    for (k = nk; k < CCAL_LENS_NK; k++) {
        if (lens->k[k] != CCAL_R(0)) {
            return 0;
        }
    }
    return 1;
}

/* radtan/rational radial factor q(r2) = N/D with dq/dr2; *D the denominator */
static void radial_(const ccal_real *k, ccal_real r2, ccal_real *q, ccal_real *dq, ccal_real *D)
{
    const ccal_real N = CCAL_R(1) + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    const ccal_real Dn = CCAL_R(1) + r2 * (k[5] + r2 * (k[6] + r2 * k[7]));
    const ccal_real dN = k[0] + r2 * (CCAL_R(2) * k[1] + CCAL_R(3) * r2 * k[4]);
    const ccal_real dD = k[5] + r2 * (CCAL_R(2) * k[6] + CCAL_R(3) * r2 * k[7]);
    *q = N / Dn;
    *dq = (dN - *q * dD) / Dn;
    *D = Dn;
}

/* fisheye theta_d(theta) and its derivative */
static void theta_d_(const ccal_real *k, ccal_real th, ccal_real *td, ccal_real *dtd)
{
    const ccal_real t2 = th * th;
    *td = th * (CCAL_R(1) + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
    *dtd = CCAL_R(1) + t2 * (CCAL_R(3) * k[0] + t2 * (CCAL_R(5) * k[1] + t2 * (CCAL_R(7) * k[2] +
                                                                             t2 * CCAL_R(9) * k[3])));
}

/* the slope of the radial map at r (radtan, rational) or theta (fisheye);
 * <= 0 where the map folds (or the rational denominator vanishes) */
static ccal_real slope_(const ccal_lens *lens, ccal_real s)
{
    ccal_real a, b, D;
    if (lens->model == CCAL_LENS_FISHEYE) {
        theta_d_(lens->k, s, &a, &b);
        return b;
    }
    radial_(lens->k, s * s, &a, &b, &D);
    if (!(D > CCAL_R(0))) {
        return CCAL_R(-1);
    }
    return a + CCAL_R(2) * s * s * b; /* d(r q)/dr */
}

ccal_status ccal_lens_check(const ccal_lens *lens, ccal_real *r_valid)
{
    ccal_real smax, lo = CCAL_R(0), hi, rv;
    int i;
    CCAL_CHECK_(ccal_lens_ok_(lens));
    if (lens->model == CCAL_LENS_NONE) {
        if (r_valid != NULL) {
            *r_valid = CCAL_R(CCAL_LENS_R_MAX);
        }
        return CCAL_OK;
    }
    /* the fisheye searches theta up to atan(R_MAX) < pi/2 */
    smax = lens->model == CCAL_LENS_FISHEYE ? ccal_atan2_(CCAL_R(CCAL_LENS_R_MAX), CCAL_R(1))
                                            : CCAL_R(CCAL_LENS_R_MAX);
    hi = smax;
    for (i = 1; i <= SCAN_N_; i++) {
        const ccal_real s = smax * (ccal_real)i / (ccal_real)SCAN_N_;
        if (!(slope_(lens, s) > CCAL_R(0))) {
            hi = s;
            break;
        }
        lo = s;
    }
    if (i <= SCAN_N_) {
        for (i = 0; i < BISECT_N_; i++) {
            const ccal_real m = CCAL_R(0.5) * (lo + hi);
            if (!(m > lo && m < hi)) {
                break;
            }
            if (slope_(lens, m) > CCAL_R(0)) {
                lo = m;
            } else {
                hi = m;
            }
        }
        rv = lens->model == CCAL_LENS_FISHEYE ? ccal_tan_(lo) : lo;
    } else {
        rv = CCAL_R(CCAL_LENS_R_MAX); /* one-to-one as far as searched */
    }
    if (rv > CCAL_R(CCAL_LENS_R_MAX)) {
        rv = CCAL_R(CCAL_LENS_R_MAX);
    }
    if (!(rv >= CCAL_R(1e-3))) {
        return CCAL_E_RANGE;
    }
    if (r_valid != NULL) {
        *r_valid = rv;
    }
    return CCAL_OK;
}

ccal_status ccal_lens_distort(const ccal_lens *lens, const ccal_real xn[2], ccal_real xd[2],
                              ccal_real J_x[4], ccal_real J_k[2 * CCAL_LENS_NK])
{
    CCAL_CHECK_(ccal_lens_ok_(lens) && xn != NULL && xd != NULL && ccal_finite_n_(xn, 2));
    return ccal_lens_distort_(lens, xn, xd, J_x, J_k);
}

ccal_status ccal_lens_distort_(const ccal_lens *lens, const ccal_real xn[2], ccal_real xd[2],
                               ccal_real J_x[4], ccal_real J_k[2 * CCAL_LENS_NK])
{
    const ccal_real *k;
    ccal_real x, y, r2, o[2], Jx[4], Jk[2 * CCAL_LENS_NK];
    k = lens->k;
    x = xn[0];
    y = xn[1];
    r2 = x * x + y * y;
    memset(Jk, 0, sizeof Jk);
    if (lens->model == CCAL_LENS_NONE) {
        o[0] = x;
        o[1] = y;
        Jx[0] = CCAL_R(1); Jx[1] = CCAL_R(0); Jx[2] = CCAL_R(0); Jx[3] = CCAL_R(1);
    } else if (lens->model == CCAL_LENS_FISHEYE) {
        const ccal_real r = ccal_sqrt_(r2);
        ccal_real s, ds_r, th = CCAL_R(0), td, dtd;
        int j;
        if (r > CCAL_R(0)) {
            th = ccal_atan2_(r, CCAL_R(1));
        }
        if (r2 < ccal_sqrt_(CCAL_EPS_)) {
            /* s = 1 + (k1 - 1/3) r^2 + O(r^4): the closed form below cancels */
            s = CCAL_R(1) + (k[0] - CCAL_R(1) / CCAL_R(3)) * r2;
            ds_r = CCAL_R(2) * (k[0] - CCAL_R(1) / CCAL_R(3));
        } else {
            /* s = theta_d / r; ds_r = (ds/dr) / r */
            theta_d_(k, th, &td, &dtd);
            s = td / r;
            ds_r = (dtd / (CCAL_R(1) + r2) - s) / r2;
        }
        o[0] = s * x;
        o[1] = s * y;
        Jx[0] = s + ds_r * x * x;
        Jx[1] = ds_r * x * y;
        Jx[2] = Jx[1];
        Jx[3] = s + ds_r * y * y;
        if (r > CCAL_R(0)) {
            /* d theta_d / d k_j = theta^(2j+3) */
            ccal_real tp = th * th * th / r;
            for (j = 0; j < 4; j++) {
                Jk[j] = tp * x;
                Jk[CCAL_LENS_NK + j] = tp * y;
                tp *= th * th;
            }
        }
    } else {
        const ccal_real p1 = k[2], p2 = k[3], xy = x * y;
        ccal_real q, dq, D, r4, r6;
        radial_(k, r2, &q, &dq, &D);
        if (!(D > CCAL_R(0))) {
            return CCAL_E_RANGE; /* beyond the rational model's pole */
        }
        o[0] = x * q + CCAL_R(2) * p1 * xy + p2 * (r2 + CCAL_R(2) * x * x);
        o[1] = y * q + p1 * (r2 + CCAL_R(2) * y * y) + CCAL_R(2) * p2 * xy;
        Jx[0] = q + CCAL_R(2) * x * x * dq + CCAL_R(2) * p1 * y + CCAL_R(6) * p2 * x;
        Jx[1] = CCAL_R(2) * xy * dq + CCAL_R(2) * p1 * x + CCAL_R(2) * p2 * y;
        Jx[2] = Jx[1];
        Jx[3] = q + CCAL_R(2) * y * y * dq + CCAL_R(6) * p1 * y + CCAL_R(2) * p2 * x;
        r4 = r2 * r2;
        r6 = r4 * r2;
        /* dq/dk1,k2,k3 = r^2, r^4, r^6 over D; dq/dk4,k5,k6 = -q r^2, r^4, r^6 over D */
        Jk[0] = x * r2 / D;              Jk[CCAL_LENS_NK + 0] = y * r2 / D;
        Jk[1] = x * r4 / D;              Jk[CCAL_LENS_NK + 1] = y * r4 / D;
        Jk[2] = CCAL_R(2) * xy;          Jk[CCAL_LENS_NK + 2] = r2 + CCAL_R(2) * y * y;
        Jk[3] = r2 + CCAL_R(2) * x * x;  Jk[CCAL_LENS_NK + 3] = CCAL_R(2) * xy;
        Jk[4] = x * r6 / D;              Jk[CCAL_LENS_NK + 4] = y * r6 / D;
        if (lens->model == CCAL_LENS_RATIONAL) {
            Jk[5] = -x * q * r2 / D;     Jk[CCAL_LENS_NK + 5] = -y * q * r2 / D;
            Jk[6] = -x * q * r4 / D;     Jk[CCAL_LENS_NK + 6] = -y * q * r4 / D;
            Jk[7] = -x * q * r6 / D;     Jk[CCAL_LENS_NK + 7] = -y * q * r6 / D;
        }
    }
    /* only what is asked for must be finite */
    if (!(isfinite(o[0]) && isfinite(o[1])) || (J_x != NULL && !ccal_finite_n_(Jx, 4)) ||
        (J_k != NULL && !ccal_finite_n_(Jk, 2 * CCAL_LENS_NK))) {
        return CCAL_E_RANGE;
    }
    xd[0] = o[0];
    xd[1] = o[1];
    if (J_x != NULL) {
        memcpy(J_x, Jx, sizeof Jx);
    }
    if (J_k != NULL) {
        memcpy(J_k, Jk, sizeof Jk);
    }
    return CCAL_OK;
}

/* the convergence test of ccal_lens_undistort */
static int close_(const ccal_real a[2], const ccal_real b[2])
{
    const ccal_real tol = CCAL_R(8) * CCAL_EPS_ *
                          (CCAL_R(1) + ccal_sqrt_(b[0] * b[0] + b[1] * b[1]));
    return ccal_fabs_(a[0] - b[0]) <= tol && ccal_fabs_(a[1] - b[1]) <= tol;
}

/* fisheye: theta in [0, theta_valid] with theta_d(theta) = |xd| */
static ccal_status undistort_fisheye_(const ccal_lens *lens, ccal_real r_valid, const ccal_real xd[2],
                                      ccal_real xn[2], int max_iter, int *used)
{
    const ccal_real rd = ccal_sqrt_(xd[0] * xd[0] + xd[1] * xd[1]);
    const ccal_real tv = ccal_atan2_(r_valid, CCAL_R(1));
    ccal_real lo = CCAL_R(0), hi = tv, th, td, dtd, tdv, s, chk[2];
    int it;
    *used = 0;
    if (rd == CCAL_R(0)) {
        xn[0] = xd[0];
        xn[1] = xd[1];
        return CCAL_OK;
    }
    theta_d_(lens->k, tv, &tdv, &dtd);
    if (rd > tdv) {
        return CCAL_E_RANGE;
    }
    th = rd < tv ? rd : tv;
    for (it = 1; it <= max_iter; it++) {
        ccal_real nt;
        theta_d_(lens->k, th, &td, &dtd);
        if (td > rd) {
            hi = th;
        } else {
            lo = th;
        }
        nt = th - (td - rd) / dtd;
        /* closed bracket: a step landing on the root (where td = rd makes
         * th the new lo, e.g. every step of a zero lens) must stay there */
        if (!(nt >= lo && nt <= hi)) {
            nt = CCAL_R(0.5) * (lo + hi); /* Newton left the bracket */
        }
        th = nt;
        *used = it;
        s = ccal_tan_(th) / rd;
        xn[0] = s * xd[0];
        xn[1] = s * xd[1];
        if (ccal_lens_distort(lens, xn, chk, NULL, NULL) == CCAL_OK && close_(chk, xd)) {
            return CCAL_OK;
        }
    }
    return CCAL_E_NOT_CONVERGED;
}

/* radtan / rational: the radial part's inverse, r in [0, r_valid] with
 * r q(r^2) = rd (r q rises on [0, r_valid], ccal_lens_check), by Newton
 * steps kept inside a shrinking bracket (bisection when one leaves it), at
 * most 60; r_valid when rd lies beyond the valid radius's image. The start
 * of the 2-D iteration: without the tangential terms it is the answer. */
static ccal_real radial_inverse_(const ccal_real *k, ccal_real r_valid, ccal_real rd)
{
    ccal_real lo = CCAL_R(0), hi = r_valid, r, q, dq, D;
    int i;
    /* (r q rises on [0, r_valid] and r_valid lies below a rational
     * model's pole: D > 0 there) */
    radial_(k, hi * hi, &q, &dq, &D);
    if (!(hi * q > rd)) {
        return hi;
    }
    r = rd < hi ? rd : CCAL_R(0.5) * hi;
    for (i = 0; i < 60; i++) {
        ccal_real g, sl, rn;
        radial_(k, r * r, &q, &dq, &D);
        g = r * q - rd;
        if (g > CCAL_R(0)) {
            hi = r;
        } else {
            lo = r;
        }
        sl = q + CCAL_R(2) * r * r * dq; /* d(r q)/dr */
        rn = sl > CCAL_R(0) ? r - g / sl : lo;
        if (!(rn > lo && rn < hi)) {
            rn = CCAL_R(0.5) * (lo + hi);
        }
        if (ccal_fabs_(rn - r) <= CCAL_R(4) * CCAL_EPS_ * r) {
            return rn;
        }
        r = rn;
    }
    return r;
}

ccal_status ccal_lens_undistort(const ccal_lens *lens, ccal_real r_valid, const ccal_real xd[2],
                                ccal_real xn[2], int max_iter, int *iterations)
{
    ccal_real x[2], f[2], J[4];
    ccal_status st = CCAL_E_NOT_CONVERGED;
    int it, used = 0;
    CCAL_CHECK_(ccal_lens_ok_(lens) && xd != NULL && xn != NULL && ccal_finite_n_(xd, 2) &&
                isfinite(r_valid) && r_valid > CCAL_R(0) && max_iter >= 1);
    if (lens->model == CCAL_LENS_NONE) {
        xn[0] = xd[0];
        xn[1] = xd[1];
        if (iterations != NULL) {
            *iterations = 0;
        }
        return CCAL_OK;
    }
    if (lens->model == CCAL_LENS_FISHEYE) {
        st = undistort_fisheye_(lens, r_valid, xd, xn, max_iter, &used);
        if (iterations != NULL) {
            *iterations = used;
        }
        return st;
    }
    /* start at the radial part's inverse (xd when that has no solution
     * inside), inside the disc: a strong lens can leave Newton from xd
     * itself stuck where the residual has no descent */
    x[0] = xd[0];
    x[1] = xd[1];
    {
        const ccal_real rd = ccal_sqrt_(xd[0] * xd[0] + xd[1] * xd[1]);
        ccal_real r0 = rd;
        if (rd > CCAL_R(0)) {
            const ccal_real ri = radial_inverse_(lens->k, r_valid, rd);
            if (ri < r_valid) {
                x[0] = xd[0] * (ri / rd);
                x[1] = xd[1] * (ri / rd);
                r0 = ri;
            }
        }
        if (r0 > CCAL_R(0.99) * r_valid) {
            x[0] *= CCAL_R(0.99) * r_valid / r0;
            x[1] *= CCAL_R(0.99) * r_valid / r0;
        }
    }
    if (iterations != NULL) {
        *iterations = 0;
    }
    if (ccal_lens_distort(lens, x, f, J, NULL) != CCAL_OK) {
        return CCAL_E_NOT_CONVERGED;
    }
    for (it = 0;; it++) {
        ccal_real det, dx, dy, e0, t = CCAL_R(1);
        int ls;
        if (close_(f, xd)) {
            st = CCAL_OK;
            break;
        }
        if (it == max_iter) {
            break;
        }
        /* Newton step J dx = xd - f, halved until it stays inside r_valid
         * and lowers |f - xd| (at most 40 halvings) */
        det = J[0] * J[3] - J[1] * J[2];
        if (!(ccal_fabs_(det) > CCAL_R(0))) {
            break;
        }
        dx = (J[3] * (xd[0] - f[0]) - J[1] * (xd[1] - f[1])) / det;
        dy = (J[0] * (xd[1] - f[1]) - J[2] * (xd[0] - f[0])) / det;
        e0 = (f[0] - xd[0]) * (f[0] - xd[0]) + (f[1] - xd[1]) * (f[1] - xd[1]);
        used = it + 1;
        for (ls = 0; ls < 40; ls++, t *= CCAL_R(0.5)) {
            ccal_real y[2], fy[2], Jy[4];
            y[0] = x[0] + t * dx;
            y[1] = x[1] + t * dy;
            if (ccal_sqrt_(y[0] * y[0] + y[1] * y[1]) > r_valid ||
                ccal_lens_distort(lens, y, fy, Jy, NULL) != CCAL_OK) {
                continue;
            }
            if ((fy[0] - xd[0]) * (fy[0] - xd[0]) + (fy[1] - xd[1]) * (fy[1] - xd[1]) < e0 ||
                close_(fy, xd)) {
                memcpy(x, y, sizeof x);
                memcpy(f, fy, sizeof f);
                memcpy(J, Jy, sizeof J);
                break;
            }
        }
        if (ls == 40) {
            /* no step inside the disc helps: the solution lies outside it
             * when the iterate is at the boundary; x is the root to
             * rounding when the Newton step itself is (a strong lens's
             * distort(x) has rounding errors above the residual test's) */
            if (ccal_sqrt_(x[0] * x[0] + x[1] * x[1]) > CCAL_R(0.999) * r_valid) {
                st = CCAL_E_RANGE;
            } else if (ccal_fabs_(dx) + ccal_fabs_(dy) <=
                       CCAL_R(16) * CCAL_EPS_ * (CCAL_R(1) + ccal_fabs_(x[0]) + ccal_fabs_(x[1]))) {
                st = CCAL_OK;
            }
            break;
        }
    }
    if (iterations != NULL) {
        *iterations = used;
    }
    if (st == CCAL_E_RANGE) {
        return st;
    }
    if (ccal_finite_n_(x, 2)) {
        xn[0] = x[0];
        xn[1] = x[1];
    }
    return st;
}
