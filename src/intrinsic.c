/* SPDX-License-Identifier: MIT */
/* Image centre and aspect ratio (Fukada 1991 §3); see ccal/intrinsic.h. */
#include "ccal/intrinsic.h"
#include "ccal_internal.h"

int ccal_sym2_principal_(ccal_real *du, ccal_real *dv, ccal_real *l1, ccal_real suu, ccal_real suv,
                         ccal_real svv)
{
    ccal_real disc = ccal_sqrt_(CCAL_R(0.25) * (suu - svv) * (suu - svv) + suv * suv);
    ccal_real l = CCAL_R(0.5) * (suu + svv) + disc, a, b, nrm;
    /* eigenvector of l: (l - svv, suv) or (suv, l - suu), the better conditioned */
    if (suu >= svv) {
        a = l - svv;
        b = suv;
    } else {
        a = suv;
        b = l - suu;
    }
    nrm = ccal_sqrt_(a * a + b * b);
    if (!(nrm > CCAL_R(0))) {
        return 0;
    }
    *du = a / nrm;
    *dv = b / nrm;
    if (l1 != NULL) {
        *l1 = l;
    }
    return 1;
}

ccal_status ccal_line_fit(ccal_real point[2], ccal_real dir[2], ccal_real *rms,
                          const ccal_real *uv, int n)
{
    ccal_real mu = CCAL_R(0), mv = CCAL_R(0), suu = CCAL_R(0), svv = CCAL_R(0),
              suv = CCAL_R(0), l1, l2, disc, du, dv;
    int k;
    CCAL_CHECK_(point != NULL && dir != NULL && uv != NULL && n >= 2);
    CCAL_CHECK_(ccal_finite_n_(uv, (size_t)n * 2u));
    for (k = 0; k < n; k++) {
        mu += uv[2 * k];
        mv += uv[2 * k + 1];
    }
    mu /= (ccal_real)n;
    mv /= (ccal_real)n;
    for (k = 0; k < n; k++) {
        ccal_real a = uv[2 * k] - mu, b = uv[2 * k + 1] - mv;
        suu += a * a;
        svv += b * b;
        suv += a * b;
    }
    /* Eigen-decomposition of the 2x2 scatter [suu suv; suv svv]. */
    disc = ccal_sqrt_(CCAL_R(0.25) * (suu - svv) * (suu - svv) + suv * suv);
    l1 = CCAL_R(0.5) * (suu + svv) + disc; /* largest */
    l2 = CCAL_R(0.5) * (suu + svv) - disc;
    if (!(l1 > CCAL_R(0)) || !(disc > CCAL_EPS_ * CCAL_R(64) * l1) ||
        !ccal_sym2_principal_(&du, &dv, NULL, suu, suv, svv)) {
        return CCAL_E_DEGENERATE;
    }
    if (du * (uv[2 * (n - 1)] - uv[0]) + dv * (uv[2 * (n - 1) + 1] - uv[1]) < CCAL_R(0)) {
        du = -du;
        dv = -dv;
    }
    point[0] = mu;
    point[1] = mv;
    dir[0] = du;
    dir[1] = dv;
    if (rms != NULL) {
        *rms = ccal_sqrt_((l2 > CCAL_R(0) ? l2 : CCAL_R(0)) / (ccal_real)n);
    }
    return CCAL_OK;
}

ccal_status ccal_image_centre(ccal_real centre[2], ccal_real *rms_px, const ccal_real *uv,
                              const int *counts, int ntraj)
{
    /* min sum_k (n_k . (c - p_k))^2: (sum n n^T) c = sum n (n . p) */
    ccal_real a = CCAL_R(0), b = CCAL_R(0), d = CCAL_R(0), r0 = CCAL_R(0), r1 = CCAL_R(0);
    ccal_real det, lmax, lmin, disc, c0, c1, ss = CCAL_R(0), tol;
    int k, off = 0;
    CCAL_CHECK_(centre != NULL && uv != NULL && counts != NULL && ntraj >= 2);
    for (k = 0; k < ntraj; k++) {
        ccal_real p[2], dir[2], nu, nv, np;
        CCAL_CHECK_(counts[k] >= 2);
        CCAL_TRY_(ccal_line_fit(p, dir, NULL, uv + 2 * off, counts[k]));
        off += counts[k];
        nu = -dir[1];
        nv = dir[0];
        np = nu * p[0] + nv * p[1];
        a += nu * nu;
        b += nu * nv;
        d += nv * nv;
        r0 += nu * np;
        r1 += nv * np;
    }
    disc = ccal_sqrt_(CCAL_R(0.25) * (a - d) * (a - d) + b * b);
    lmax = CCAL_R(0.5) * (a + d) + disc;
    lmin = CCAL_R(0.5) * (a + d) - disc;
#if CCAL_REAL_IS_FLOAT
    tol = CCAL_R(1e-4);
#else
    tol = CCAL_R(1e-6);
#endif
    if (!(lmin > tol * lmax)) {
        return CCAL_E_DEGENERATE; /* (nearly) parallel trajectories */
    }
    det = a * d - b * b;
    c0 = (d * r0 - b * r1) / det;
    c1 = (a * r1 - b * r0) / det;
    if (rms_px != NULL) {
        off = 0;
        for (k = 0; k < ntraj; k++) {
            ccal_real p[2], dir[2], e;
            CCAL_TRY_(ccal_line_fit(p, dir, NULL, uv + 2 * off, counts[k])); /* succeeded above */
            off += counts[k];
            e = -dir[1] * (c0 - p[0]) + dir[0] * (c1 - p[1]);
            ss += e * e;
        }
        *rms_px = ccal_sqrt_(ss / (ccal_real)ntraj);
    }
    centre[0] = c0;
    centre[1] = c1;
    return CCAL_OK;
}

ccal_status ccal_rat_single(ccal_real *rat, const ccal_real p[2], const ccal_real q[2],
                            ccal_real dX, ccal_real dY)
{
    ccal_real du, dv;
    CCAL_CHECK_(rat != NULL && p != NULL && q != NULL && ccal_finite_n_(p, 2) &&
                ccal_finite_n_(q, 2) && isfinite(dX) && isfinite(dY));
    du = p[0] - q[0];
    dv = p[1] - q[1];
    if (dX == CCAL_R(0) || dY == CCAL_R(0) || du == CCAL_R(0) || dv == CCAL_R(0)) {
        return CCAL_E_DEGENERATE;
    }
    {
        ccal_real r = dY * du / (dX * dv); /* eq (12) */
        if (!(isfinite(r) && r != CCAL_R(0))) {
            return CCAL_E_RANGE; /* overflow or underflow */
        }
        *rat = r;
    }
    return CCAL_OK;
}

ccal_status ccal_f_two_images(ccal_real *fx, ccal_real *fy, const ccal_real p1[2],
                              const ccal_real q1[2], const ccal_real p2[2],
                              const ccal_real q2[2], ccal_real dX, ccal_real dY, ccal_real dZ)
{
    ccal_real du1, du2, dv1, dv2;
    CCAL_CHECK_(p1 != NULL && q1 != NULL && p2 != NULL && q2 != NULL);
    CCAL_CHECK_(ccal_finite_n_(p1, 2) && ccal_finite_n_(q1, 2) && ccal_finite_n_(p2, 2) &&
                ccal_finite_n_(q2, 2) && isfinite(dX) && isfinite(dY) && isfinite(dZ));
    if (dZ == CCAL_R(0)) {
        return CCAL_E_DEGENERATE;
    }
    du1 = p1[0] - q1[0];
    du2 = p2[0] - q2[0];
    dv1 = p1[1] - q1[1];
    dv2 = p2[1] - q2[1];
    /* eq (13): f = dZ d1 d2 / (dX (d2 - d1)) */
    if (fx != NULL) {
        if (dX == CCAL_R(0) || du2 == du1) {
            return CCAL_E_DEGENERATE;
        }
        *fx = dZ * du1 * du2 / (dX * (du2 - du1));
        if (!isfinite(*fx) || !isfinite(du2 - du1)) {
            return CCAL_E_RANGE;
        }
    }
    if (fy != NULL) {
        if (dY == CCAL_R(0) || dv2 == dv1) {
            return CCAL_E_DEGENERATE;
        }
        *fy = dZ * dv1 * dv2 / (dY * (dv2 - dv1));
        if (!isfinite(*fy) || !isfinite(dv2 - dv1)) {
            return CCAL_E_RANGE;
        }
    }
    return CCAL_OK;
}

ccal_status ccal_rat_physical(ccal_real *sx_mm, ccal_real *sy_mm, ccal_real *rat,
                              ccal_real width_mm, ccal_real height_mm, ccal_real camera_line_us,
                              ccal_real digitiser_us, int samples_per_line, int lines)
{
    ccal_real sx, sy;
    CCAL_CHECK_(isfinite(width_mm) && isfinite(height_mm) && isfinite(camera_line_us) &&
                isfinite(digitiser_us));
    CCAL_CHECK_(width_mm > CCAL_R(0) && height_mm > CCAL_R(0) && camera_line_us > CCAL_R(0) &&
                digitiser_us > CCAL_R(0) && samples_per_line > 0 && lines > 0);
    /* §6.2.3: the digitiser's window covers digitiser/camera of the line */
    sx = width_mm * (digitiser_us / camera_line_us) / (ccal_real)samples_per_line;
    sy = height_mm / (ccal_real)lines;
    if (!(isfinite(sx) && isfinite(sy) && sx > CCAL_R(0) && sy > CCAL_R(0) && isfinite(sy / sx) &&
          sy / sx > CCAL_R(0))) {
        return CCAL_E_RANGE; /* overflow or underflow */
    }
    if (sx_mm != NULL) {
        *sx_mm = sx;
    }
    if (sy_mm != NULL) {
        *sy_mm = sy;
    }
    if (rat != NULL) {
        *rat = sy / sx;
    }
    return CCAL_OK;
}
