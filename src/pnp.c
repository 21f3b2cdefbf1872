/* SPDX-License-Identifier: MIT */
/* Pose from three points (Grunert's quartic) and RANSAC over it; see
 * ccal/pnp.h. */
#include <string.h>

#include "ccal/pnp.h"
#include "ccal/geom.h"
#include "ccal/stats.h"
#include "ccal_camera_internal.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"
#include "ccal_pnp_internal.h"

/* c[0] + c[1] x + ... + c[d] x^d by Horner, *err a bound on its rounding */
static ccal_real horner_(const ccal_real *c, int d, ccal_real x, ccal_real *err)
{
    ccal_real p = c[d], a = ccal_fabs_(c[d]), ax = ccal_fabs_(x);
    int i;
    for (i = d - 1; i >= 0; i--) {
        p = p * x + c[i];
        a = a * ax + ccal_fabs_(c[i]);
    }
    if (err != NULL) {
        *err = CCAL_R(4) * (ccal_real)(2 * d + 1) * CCAL_EPS_ * a;
    }
    return p;
}

/* The root of the polynomial c (degree d) in [lo, hi], where it is
 * monotone and changes sign: Newton steps kept inside the bracket, else
 * bisection; at most 200 steps (bisection alone halves a bracket of
 * 2^200 times the root to rounding). dc: its derivative. */
static ccal_real bracketed_root_(const ccal_real *c, const ccal_real *dc, int d, ccal_real lo,
                                 ccal_real hi, ccal_real flo)
{
    ccal_real x = CCAL_R(0.5) * (lo + hi);
    int it;
    for (it = 0; it < 200; it++) {
        const ccal_real f = horner_(c, d, x, NULL), df = horner_(dc, d - 1, x, NULL);
        ccal_real xn;
        if (f == CCAL_R(0)) {
            break;
        }
        if ((f < CCAL_R(0)) == (flo < CCAL_R(0))) {
            lo = x;
        } else {
            hi = x;
        }
        xn = df != CCAL_R(0) ? x - f / df : lo;
        if (!(xn > lo && xn < hi)) {
            xn = CCAL_R(0.5) * (lo + hi);
        }
        if (ccal_fabs_(xn - x) <= CCAL_R(2) * CCAL_EPS_ * ccal_fabs_(x) || xn == lo || xn == hi) {
            x = xn;
            break;
        }
        x = xn;
    }
    return x;
}

/* The roots of the polynomial c (degree d) where it changes sign, one per
 * interval of [-bound, bound] between its ascending critical points crit
 * (nc of them), on each of which it is monotone; a critical point where it
 * is exactly zero counts once. dc: its derivative. */
static CCAL_NOINLINE_ int level_roots_(ccal_real r[4], const ccal_real *c, const ccal_real *dc, int d,
                                       const ccal_real *crit, int nc, ccal_real bound)
{
    ccal_real lo = -bound, flo = horner_(c, d, lo, NULL);
    int k, nr = 0;
    for (k = 0; k <= nc; k++) {
        const ccal_real hi = k < nc ? crit[k] : bound;
        const ccal_real fhi = horner_(c, d, hi, NULL);
        if (fhi == CCAL_R(0) && k < nc) {
            r[nr++] = hi;
        } else if (flo != CCAL_R(0) && fhi != CCAL_R(0) && (flo < CCAL_R(0)) != (fhi < CCAL_R(0))) {
            r[nr++] = bracketed_root_(c, dc, d, lo, hi, flo);
        }
        lo = hi;
        flo = fhi;
    }
    return nr;
}

/* Candidates for the real roots of c (degree d, 1 <= d <= 4, c[d] != 0):
 * the roots of each derivative bracket those of the one below, from the
 * linear (d-1)-th down (no recursion); at the last level a critical point
 * where the polynomial is zero to rounding is added too (a double root, or
 * two roots too close to tell apart; the caller's test decides). Up to
 * 2 d - 1 values, ascending within each kind. */
static CCAL_NOINLINE_ int real_roots_(ccal_real roots[7], const ccal_real *c, int d)
{
    /* zeroed for the analysers (crit is read only below nc) */
    ccal_real D[5][5] = {{0}}, crit[4] = {0}, r[4], bound = CCAL_R(0);
    int j, i, k, nc = 0, nr;
    for (i = 0; i < d; i++) {
        const ccal_real q = ccal_fabs_(c[i] / c[d]);
        bound = q > bound ? q : bound;
    }
    bound += CCAL_R(1); /* Cauchy: every root, and by Gauss-Lucas every
                           derivative's, lies within it */
    for (i = 0; i <= d; i++) {
        D[0][i] = c[i];
    }
    for (j = 1; j <= d; j++) {
        for (i = 0; i <= d - j; i++) {
            D[j][i] = D[j - 1][i + 1] * (ccal_real)(i + 1);
        }
    }
    for (j = d - 1; j > 0; j--) { /* none: the next one is monotone on [-bound, bound] */
        nr = level_roots_(r, D[j], D[j + 1], d - j, crit, nc, bound);
        for (k = 0; k < nr; k++) {
            crit[k] = r[k];
        }
        nc = nr;
    }
    nr = level_roots_(roots, D[0], D[1], d, crit, nc, bound);
    for (k = 0; k < nc; k++) { /* critical points at zero to rounding */
        ccal_real err, f = horner_(D[0], d, crit[k], &err);
        if (f != CCAL_R(0) && ccal_fabs_(f) <= err) {
            roots[nr++] = crit[k];
        }
    }
    return nr;
}

/* |F(s)|^2 of the three distance equations (law of cosines) */
static ccal_real dist_resid_(ccal_real F[3], const ccal_real s[3], const ccal_real cs[3],
                             const ccal_real d2[3])
{
    F[0] = s[1] * s[1] + s[2] * s[2] - CCAL_R(2) * s[1] * s[2] * cs[0] - d2[0];
    F[1] = s[0] * s[0] + s[2] * s[2] - CCAL_R(2) * s[0] * s[2] * cs[1] - d2[1];
    F[2] = s[0] * s[0] + s[1] * s[1] - CCAL_R(2) * s[0] * s[1] * cs[2] - d2[2];
    return F[0] * F[0] + F[1] * F[1] + F[2] * F[2];
}

/* Newton on the depths s (at most 8 steps, each halved at most 11 times
 * and kept only if it lowers |F|); returns |F| at the end */
static CCAL_NOINLINE_ ccal_real polish_(ccal_real s[3], const ccal_real cs[3], const ccal_real d2[3])
{
    ccal_real F[3], Fn[3], sn[3], e = dist_resid_(F, s, cs, d2);
    int it, k, h;
    for (it = 0; it < 8 && e > CCAL_R(0); it++) {
        /* J rows: dF_k / ds */
        const ccal_real J[9] = {
            CCAL_R(0), CCAL_R(2) * (s[1] - s[2] * cs[0]), CCAL_R(2) * (s[2] - s[1] * cs[0]),
            CCAL_R(2) * (s[0] - s[2] * cs[1]), CCAL_R(0), CCAL_R(2) * (s[2] - s[0] * cs[1]),
            CCAL_R(2) * (s[0] - s[1] * cs[2]), CCAL_R(2) * (s[1] - s[0] * cs[2]), CCAL_R(0)};
        ccal_real adj[9], det, en;
        adj[0] = J[4] * J[8] - J[5] * J[7];
        adj[1] = J[2] * J[7] - J[1] * J[8];
        adj[2] = J[1] * J[5] - J[2] * J[4];
        adj[3] = J[5] * J[6] - J[3] * J[8];
        adj[4] = J[0] * J[8] - J[2] * J[6];
        adj[5] = J[2] * J[3] - J[0] * J[5];
        adj[6] = J[3] * J[7] - J[4] * J[6];
        adj[7] = J[1] * J[6] - J[0] * J[7];
        adj[8] = J[0] * J[4] - J[1] * J[3];
        det = J[0] * adj[0] + J[1] * adj[3] + J[2] * adj[6];
        if (!(ccal_fabs_(det) > CCAL_R(0))) {
            break;
        }
        /* the Newton step, halved up to 11 times until |F| decreases (near a
         * double root J is nearly singular and the full step overshoots) */
        for (h = 0, en = e; h < 12; h++) {
            const ccal_real scale = CCAL_R(1) / (ccal_real)(1 << h);
            for (k = 0; k < 3; k++) {
                sn[k] = s[k] - scale * (adj[3 * k] * F[0] + adj[3 * k + 1] * F[1] + adj[3 * k + 2] * F[2]) / det;
            }
            en = dist_resid_(Fn, sn, cs, d2);
            if (en < e) {
                break;
            }
        }
        if (!(en < e)) {
            break;
        }
        memcpy(s, sn, sizeof sn);
        memcpy(F, Fn, sizeof Fn);
        e = en;
    }
    return ccal_sqrt_(e);
}

/* Orthonormal frame (columns) of a triangle: e1 along p1 - p0, e3 normal. */
static CCAL_NOINLINE_ int frame_(ccal_real F[9], const ccal_real p0[3], const ccal_real p1[3],
                  const ccal_real p2[3])
{
    ccal_real a[3], b[3], e3[3], e2[3], na, n3;
    int k;
    for (k = 0; k < 3; k++) {
        a[k] = p1[k] - p0[k];
        b[k] = p2[k] - p0[k];
    }
    ccal_v3_cross_(e3, a, b);
    na = ccal_v3_norm_(a);
    n3 = ccal_v3_norm_(e3);
    if (!(na > CCAL_R(0) && n3 > CCAL_R(0))) {
        return 0;
    }
    for (k = 0; k < 3; k++) {
        a[k] /= na;
        e3[k] /= n3;
    }
    ccal_v3_cross_(e2, e3, a);
    for (k = 0; k < 3; k++) {
        F[3 * k] = a[k];
        F[3 * k + 1] = e2[k];
        F[3 * k + 2] = e3[k];
    }
    return 1;
}

/* The pose taking the world points X (3,3) to depths s along the unit
 * rays j (3,3): R Fw = Fc for the triangles' frames, t = mean(Q) - R mean(X). */
static CCAL_NOINLINE_ int pose_of_depths_(ccal_real rv[3], ccal_real t[3], const ccal_real s[3],
                                          const ccal_real j[9], const ccal_real Fw[9],
                                          const ccal_real X[9])
{
    ccal_real Q[9], Fc[9], R[9], cq[3], cp[3];
    int k;
    for (k = 0; k < 9; k++) {
        Q[k] = s[k / 3] * j[k];
    }
    if (!frame_(Fc, Q, Q + 3, Q + 6)) {
        return 0;
    }
    for (k = 0; k < 9; k++) {
        const int r0 = k / 3, c0 = k % 3;
        R[k] = Fc[3 * r0] * Fw[3 * c0] + Fc[3 * r0 + 1] * Fw[3 * c0 + 1] + Fc[3 * r0 + 2] * Fw[3 * c0 + 2];
    }
    for (k = 0; k < 3; k++) {
        cq[k] = (Q[k] + Q[3 + k] + Q[6 + k]) / CCAL_R(3);
        cp[k] = (X[k] + X[3 + k] + X[6 + k]) / CCAL_R(3);
    }
    ccal_m3_apply_(t, R, cp);
    for (k = 0; k < 3; k++) {
        t[k] = cq[k] - t[k];
    }
    return ccal_rodrigues_inv(rv, R) == CCAL_OK && ccal_finite_n_(t, 3);
}

/* one more P3P solution: ccal_pnp_internal.h */
int ccal_p3p_keep_(ccal_real rvec[3 * CCAL_P3P_MAX], ccal_real tvec[3 * CCAL_P3P_MAX], int count,
                   const ccal_real rv[3], const ccal_real t[3])
{
    int k, dup = 0;
    for (k = 0; k < count && !dup; k++) { /* one solution reached from two roots */
        ccal_real dd = CCAL_R(0), tt = CCAL_R(0);
        int l;
        for (l = 0; l < 3; l++) {
            dd += ccal_fabs_(rvec[3 * k + l] - rv[l]) + ccal_fabs_(tvec[3 * k + l] - t[l]);
            tt += ccal_fabs_(t[l]);
        }
        dup = dd <= ccal_sqrt_(CCAL_EPS_) * (CCAL_R(1) + tt);
    }
    if (!dup && count < CCAL_P3P_MAX) {
        memcpy(rvec + 3 * count, rv, 3 * sizeof *rv);
        memcpy(tvec + 3 * count, t, 3 * sizeof *t);
        count++;
    }
    return count;
}

ccal_status ccal_p3p(ccal_real rvec[3 * CCAL_P3P_MAX], ccal_real tvec[3 * CCAL_P3P_MAX], int *nsol,
                     const ccal_real X[9], const ccal_real xn[6])
{
    ccal_real j[9], cs[3], d2[3], A[5], v[7], Fw[9], cr[3], amax = CCAL_R(0);
    const ccal_real *P1, *P2, *P3;
    ccal_real d12[3], d13[3], K1, K2, ca, cb, cg, a2, b2, c2;
    int i, k, nv, deg, count = 0;
    CCAL_CHECK_(rvec != NULL && tvec != NULL && nsol != NULL && X != NULL && xn != NULL);
    CCAL_CHECK_(ccal_finite_n_(X, 9) && ccal_finite_n_(xn, 6));
    P1 = X;
    P2 = X + 3;
    P3 = X + 6;
    *nsol = 0;
    for (i = 0; i < 3; i++) { /* unit rays */
        const ccal_real nn = ccal_sqrt_(xn[2 * i] * xn[2 * i] + xn[2 * i + 1] * xn[2 * i + 1] + CCAL_R(1));
        if (!isfinite(nn)) {
            return CCAL_E_RANGE;
        }
        j[3 * i] = xn[2 * i] / nn;
        j[3 * i + 1] = xn[2 * i + 1] / nn;
        j[3 * i + 2] = CCAL_R(1) / nn;
    }
    ca = ccal_v3_dot_(j + 3, j + 6); /* the angles between the rays */
    cb = ccal_v3_dot_(j, j + 6);
    cg = ccal_v3_dot_(j, j + 3);
    for (k = 0; k < 3; k++) {
        d12[k] = P2[k] - P1[k];
        d13[k] = P3[k] - P1[k];
        d2[k] = P3[k] - P2[k]; /* d23 for now */
    }
    a2 = ccal_v3_dot_(d2, d2);
    b2 = ccal_v3_dot_(d13, d13);
    c2 = ccal_v3_dot_(d12, d12);
    ccal_v3_cross_(cr, d12, d13);
    /* collinear or coincident points: sin^2 of the angle at P1 below eps;
     * then it is the smallest-angle vertex or P1 lies between the others,
     * and either way some angle is below sqrt(eps) */
    if (!(ccal_v3_dot_(cr, cr) > CCAL_EPS_ * b2 * c2) || !(a2 > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    if (ca > CCAL_R(1) - CCAL_R(16) * CCAL_EPS_ || cb > CCAL_R(1) - CCAL_R(16) * CCAL_EPS_ ||
        cg > CCAL_R(1) - CCAL_R(16) * CCAL_EPS_) {
        return CCAL_E_DEGENERATE; /* two rays coincide */
    }
    cs[0] = ca;
    cs[1] = cb;
    cs[2] = cg;
    d2[0] = a2;
    d2[1] = b2;
    d2[2] = c2;
    /* Grunert: s2 = u s1, s3 = v s1 and the quartic in v */
    K1 = (a2 - c2) / b2;
    K2 = (a2 + c2) / b2;
    A[4] = (K1 - CCAL_R(1)) * (K1 - CCAL_R(1)) - CCAL_R(4) * c2 / b2 * ca * ca;
    A[3] = CCAL_R(4) * (K1 * (CCAL_R(1) - K1) * cb - (CCAL_R(1) - K2) * ca * cg +
                        CCAL_R(2) * c2 / b2 * ca * ca * cb);
    A[2] = CCAL_R(2) * (K1 * K1 - CCAL_R(1) + CCAL_R(2) * K1 * K1 * cb * cb +
                        CCAL_R(2) * (b2 - c2) / b2 * ca * ca - CCAL_R(4) * K2 * ca * cb * cg +
                        CCAL_R(2) * (b2 - a2) / b2 * cg * cg);
    A[1] = CCAL_R(4) * (-K1 * (CCAL_R(1) + K1) * cb + CCAL_R(2) * a2 / b2 * cg * cg * cb -
                        (CCAL_R(1) - K2) * ca * cg);
    A[0] = (CCAL_R(1) + K1) * (CCAL_R(1) + K1) - CCAL_R(4) * a2 / b2 * cg * cg;
    for (k = 0; k < 5; k++) {
        amax = ccal_fabs_(A[k]) > amax ? ccal_fabs_(A[k]) : amax;
    }
    if (!isfinite(amax) || !(amax > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    deg = 4;
    while (deg > 0 && !(ccal_fabs_(A[deg]) > CCAL_R(16) * CCAL_EPS_ * amax)) {
        deg--; /* a vanishing leading coefficient: the lost root is at infinity */
    }
    nv = deg > 0 ? real_roots_(v, A, deg) : 0;
    if (!frame_(Fw, P1, P2, P3)) {
        return CCAL_E_DEGENERATE;
    }
    for (i = 0; i < nv; i++) {
        ccal_real s[3], q1 = CCAL_R(1) + v[i] * v[i] - CCAL_R(2) * v[i] * cb, disc, best = -CCAL_R(1);
        ccal_real t[3], rv[3];
        int sgn;
        if (!(v[i] > CCAL_R(0)) || !(q1 > CCAL_R(0))) {
            continue;
        }
        /* s1^2 (1 + u^2 - 2 u cg) = c^2 and s1^2 q1 = b^2: u from a quadratic;
         * of its two roots, the one meeting the a^2 equation */
        disc = cg * cg - CCAL_R(1) + c2 / b2 * q1;
        disc = disc > CCAL_R(0) ? ccal_sqrt_(disc) : CCAL_R(0);
        s[0] = ccal_sqrt_(b2 / q1);
        s[1] = -CCAL_R(1);
        for (sgn = -1; sgn <= 1; sgn += 2) {
            const ccal_real u = cg + (ccal_real)sgn * disc;
            const ccal_real r = ccal_fabs_(a2 * q1 - b2 * (u * u + v[i] * v[i] - CCAL_R(2) * u * v[i] * ca));
            if (u > CCAL_R(0) && (best < CCAL_R(0) || r < best)) {
                best = r;
                s[1] = u * s[0];
            }
        }
        s[2] = v[i] * s[0];
        if (!(s[1] > CCAL_R(0))) {
            continue;
        }
        /* a root whose u meets the a^2 equation only roughly is spurious:
         * kept when the distances hold to sqrt(eps) after polishing */
        if (!(polish_(s, cs, d2) <= ccal_sqrt_(CCAL_EPS_) * (a2 + b2 + c2)) ||
            !(s[0] > CCAL_R(0) && s[1] > CCAL_R(0) && s[2] > CCAL_R(0))) {
            continue;
        }
        if (!pose_of_depths_(rv, t, s, j, Fw, X)) {
            continue;
        }
        count = ccal_p3p_keep_(rvec, tvec, count, rv, t);
    }
    *nsol = count;
    return count > 0 ? CCAL_OK : CCAL_E_NO_SOLUTION;
}

ccal_status ccal_pose_p3p(ccal_camera sol[CCAL_P3P_MAX], int *nsol, const ccal_camera *cam,
                          const ccal_real X[9], const ccal_real uv[6])
{
    ccal_camera_prep prep;
    ccal_real xn[6], rv[3 * CCAL_P3P_MAX], tv[3 * CCAL_P3P_MAX];
    int i, m;
    CCAL_CHECK_(sol != NULL && nsol != NULL && cam != NULL && X != NULL && uv != NULL);
    *nsol = 0;
    prep.lens_magic = 0; /* a fresh preparation */
    CCAL_TRY_(ccal_camera_prepare(&prep, cam));
    for (i = 0; i < 3; i++) {
        CCAL_TRY_(ccal_camera_normalise(&prep, uv + 2 * i, xn + 2 * i, 20, NULL));
    }
    CCAL_TRY_(ccal_p3p(rv, tv, &m, X, xn));
    for (i = 0; i < m; i++) {
        sol[i] = *cam;
        memcpy(sol[i].r, rv + 3 * i, sizeof sol[i].r);
        memcpy(sol[i].t, tv + 3 * i, sizeof sol[i].t);
    }
    *nsol = m;
    return CCAL_OK;
}

/* PCG32 (O'Neill's XSH RR output on a 64-bit LCG) */
static uint32_t pcg_next_(uint64_t *st)
{
    const uint64_t old = *st;
    uint32_t xs, rot;
    *st = old * 6364136223846793005u + 1442695040888963407u;
    xs = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    rot = (uint32_t)(old >> 59u);
    return (xs >> rot) | (xs << ((32u - rot) & 31u));
}

/* uniform in [0, m), 1 <= m, by rejection (at most 16 draws: each is
 * rejected with probability below m / 2^32) */
static int pcg_below_(uint64_t *st, int m)
{
    const uint32_t um = (uint32_t)m, lim = (uint32_t)(0u - um) % um;
    uint32_t r = pcg_next_(st);
    int k;
    for (k = 0; k < 16 && r < lim; k++) {
        r = pcg_next_(st);
    }
    return (int)(r % um);
}

/* MSAC cost of the prepared camera over all points, squared normalised
 * residuals truncated at b; *m inliers (s <= b); with flag, flags the
 * inliers. */
static ccal_real msac_(const ccal_camera_prep *prep, const ccal_real *X, const ccal_real *uv, int n,
                       ccal_real inv_s2, ccal_real b, int *m, unsigned char *flag)
{
    ccal_real cost = CCAL_R(0);
    int i, in = 0;
    for (i = 0; i < n; i++) {
        ccal_real p[2], s = b;
        int ok = 0;
        if (ccal_camera_project_prepared(prep, X + 3 * i, p, NULL, NULL, NULL) == CCAL_OK) {
            const ccal_real e0 = p[0] - uv[2 * i], e1 = p[1] - uv[2 * i + 1];
            s = (e0 * e0 + e1 * e1) * inv_s2;
            ok = s <= b; /* NaN: not an inlier */
        }
        /* behind the camera or beyond the lens: an outlier, scored b */
        if (ok) {
            in++;
            cost += s;
        } else {
            cost += b;
        }
        if (flag != NULL) {
            flag[i] = (unsigned char)ok;
        }
    }
    *m = in;
    return cost;
}

/* Re-classifies every point at the prepared estimate, fitted on the
 * points flagged in flag: a point of the fit is an inlier when
 * |e|^2 / sigma^2 <= b; a point left out is tested by its predictive
 * residual, e^T (sigma^2 I + J C J^T)^-1 e <= b with C the pose's
 * covariance (cov, unit pixel variance), which is chi-square (2 dof) for a
 * good point, where |e|^2 / sigma^2 is not (the fit did not see it, so it
 * misses it by more). Counts the flags changed. */
static int classify_(const ccal_camera_prep *prep, const ccal_real *cov, const ccal_real *X,
                     const ccal_real *uv, int n, ccal_real inv_s2, ccal_real b,
                     unsigned char *flag, int *changed)
{
    int i, in = 0, ch = 0;
    for (i = 0; i < n; i++) {
        ccal_real p[2], J[12], s = b + CCAL_R(1);
        int ok;
        if (ccal_camera_project_prepared(prep, X + 3 * i, p, NULL, J, NULL) == CCAL_OK) {
            const ccal_real e0 = p[0] - uv[2 * i], e1 = p[1] - uv[2 * i + 1];
            s = (e0 * e0 + e1 * e1) * inv_s2;
            if (!flag[i]) {
                /* M = I + J C J^T (in sigma^2 units), s = e^T M^-1 e / sigma^2 */
                ccal_real JC[12], m00, m01, m11, det;
                int r, k, l;
                for (r = 0; r < 2; r++) {
                    for (k = 0; k < 6; k++) {
                        ccal_real a = CCAL_R(0);
                        for (l = 0; l < 6; l++) {
                            a += J[6 * r + l] * cov[CCAL_REFINE_NPARAM * (4 + l) + 4 + k];
                        }
                        JC[6 * r + k] = a;
                    }
                }
                m00 = CCAL_R(1) / inv_s2;
                m01 = CCAL_R(0);
                m11 = m00;
                for (k = 0; k < 6; k++) {
                    m00 += JC[k] * J[k];
                    m01 += JC[k] * J[6 + k];
                    m11 += JC[6 + k] * J[6 + k];
                }
                det = m00 * m11 - m01 * m01;
                s = (m11 * e0 * e0 - CCAL_R(2) * m01 * e0 * e1 + m00 * e1 * e1) / det;
            }
        }
        ok = s <= b; /* NaN: not an inlier */
        in += ok;
        ch += flag[i] != (unsigned char)ok;
        flag[i] = (unsigned char)ok;
    }
    *changed = ch;
    return in;
}

/* *ssq = the sum of squared pixel residuals of the n points (X, uv) at the
 * prepared camera, through its lens; 0 when a point is behind it or beyond
 * the lens */
static int ssq_(ccal_real *ssq, const ccal_camera_prep *prep, const ccal_real *X, const ccal_real *uv, int n)
{
    int i;
    *ssq = CCAL_R(0);
    for (i = 0; i < n; i++) {
        ccal_real p[2];
        if (ccal_camera_project_prepared(prep, X + 3 * i, p, NULL, NULL, NULL) != CCAL_OK) {
            return 0;
        }
        *ssq += (p[0] - uv[2 * i]) * (p[0] - uv[2 * i]) + (p[1] - uv[2 * i + 1]) * (p[1] - uv[2 * i + 1]);
    }
    return 1;
}

/* samples the adaptive rule asks for with m of n inliers */
static int needed_(int m, int n, ccal_real conf, int cap)
{
    const ccal_real w = (ccal_real)m / (ccal_real)n, w3 = w * w * w;
    ccal_real k;
    if (w3 >= CCAL_R(1)) {
        return 1;
    }
    k = ccal_log_(CCAL_R(1) - conf) / ccal_log_(CCAL_R(1) - w3);
    if (!(k < (ccal_real)cap)) { /* also a w3 too small for log(1 - w3) */
        return cap;
    }
    return (int)k + 1;
}

/* the flagged points, in order, to Xs (3 per point) and uvs (2) */
static void compact_(ccal_real *Xs, ccal_real *uvs, const ccal_real *X, const ccal_real *uv, int n,
                     const unsigned char *flag)
{
    int i, k;
    for (i = 0, k = 0; i < n; i++) {
        if (flag[i]) {
            memcpy(Xs + 3 * k, X + 3 * i, 3 * sizeof(ccal_real));
            memcpy(uvs + 2 * k, uv + 2 * i, 2 * sizeof(ccal_real));
            k++;
        }
    }
}

/* The P3P solutions of the sample id, each scored by MSAC over all
 * points; a better one than *best goes to ws->sol[0] (ws->sol[1] is the
 * trial). Returns its inliers, or -1 when none was better. */
static CCAL_NOINLINE_ int hypotheses_(ccal_pnp_ws *ws, const ccal_real *X, const ccal_real *uv,
                                      const ccal_real *xn, int n, const int id[3], ccal_real inv_s2,
                                      ccal_real b, ccal_real *best)
{
    /* zeroed: gcc's -fanalyzer does not follow the copy loop below */
    ccal_real Xt[9] = {0}, xt[6] = {0}, rv[3 * CCAL_P3P_MAX], tv[3 * CCAL_P3P_MAX];
    ccal_camera *cur = &ws->sol[1];
    int k, ns, m, found = -1;
    for (k = 0; k < 3; k++) {
        memcpy(Xt + 3 * k, X + 3 * id[k], 3 * sizeof(ccal_real));
        memcpy(xt + 2 * k, xn + 2 * id[k], 2 * sizeof(ccal_real));
    }
    if (!ccal_finite_n_(xt, 6) || ccal_p3p(rv, tv, &ns, Xt, xt) != CCAL_OK) {
        return -1;
    }
    for (k = 0; k < ns; k++) {
        ccal_real cost;
        memcpy(cur->r, rv + 3 * k, sizeof cur->r);
        memcpy(cur->t, tv + 3 * k, sizeof cur->t);
        if (ccal_camera_prepare(&ws->prep, cur) != CCAL_OK) {
            continue;
        }
        cost = msac_(&ws->prep, X, uv, n, inv_s2, b, &m, NULL);
        if (cost < *best) {
            *best = cost;
            ws->sol[0] = *cur;
            found = m;
        }
    }
    return found;
}

static ccal_status ransac_finish_(ccal_ransac_result *res, ccal_status s)
{
    res->status = s;
    return s;
}

ccal_status ccal_pose_ransac(ccal_camera *cam, ccal_ransac_result *res, ccal_pnp_ws *ws,
                             const ccal_real *X, const ccal_real *uv, int n,
                             const ccal_ransac_cfg *cfg, unsigned char *inlier,
                             ccal_real *scratch)
{
    ccal_real sigma = CCAL_R(1), alpha = CCAL_R(1e-3), conf = CCAL_R(0.999), b, inv_s2;
    ccal_real best = CCAL_REAL_MAX_, *xn, *Xs, *uvs;
    ccal_camera *cur, *trial;
    ccal_refine_cfg rcfg;
    uint64_t st;
    int max_trials = 1000, i, m, best_m = 0, needed, round;
    ccal_status s;
    CCAL_CHECK_(cam != NULL && res != NULL && ws != NULL && X != NULL && uv != NULL &&
                inlier != NULL && scratch != NULL && n >= 4);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    memset(&rcfg, 0, sizeof rcfg);
    st = 0x853c49e6748fea9bu;
    if (cfg != NULL) {
        CCAL_CHECK_(isfinite(cfg->sigma_px) && cfg->sigma_px >= CCAL_R(0));
        CCAL_CHECK_(cfg->alpha >= CCAL_R(0) && cfg->alpha < CCAL_R(1));
        CCAL_CHECK_(cfg->confidence >= CCAL_R(0) && cfg->confidence < CCAL_R(1));
        CCAL_CHECK_(cfg->max_trials >= 0 && cfg->refine_iter >= 0);
        sigma = cfg->sigma_px > CCAL_R(0) ? cfg->sigma_px : sigma;
        alpha = cfg->alpha > CCAL_R(0) ? cfg->alpha : alpha;
        conf = cfg->confidence > CCAL_R(0) ? cfg->confidence : conf;
        max_trials = cfg->max_trials > 0 ? cfg->max_trials : max_trials;
        rcfg.max_iter = cfg->refine_iter;
        st += (uint64_t)cfg->seed;
    }
    (void)pcg_next_(&st);
    memset(res, 0, sizeof *res);
    cur = &ws->sol[1];
    *cur = *cam;
    memset(cur->r, 0, sizeof cur->r);
    memset(cur->t, 0, sizeof cur->t);
    cur->t[2] = CCAL_R(1);
    s = ccal_camera_prepare(&ws->prep, cur);
    if (s != CCAL_OK) {
        return ransac_finish_(res, CCAL_E_INVALID);
    }
    inv_s2 = CCAL_R(1) / (sigma * sigma);
    b = -CCAL_R(2) * ccal_log_(alpha); /* chi-square (2 dof) quantile at 1 - alpha */
    if (!isfinite(inv_s2)) {
        return ransac_finish_(res, CCAL_E_INVALID);
    }
    /* the normalised rays once (NaN where undistortion fails) */
    xn = scratch + 3 * n;
    for (i = 0; i < n; i++) {
        if (ccal_camera_normalise(&ws->prep, uv + 2 * i, xn + 2 * i, 20, NULL) != CCAL_OK) {
            xn[2 * i] = (ccal_real)NAN;
            xn[2 * i + 1] = xn[2 * i];
        }
    }
    needed = max_trials;
    for (res->trials = 0; res->trials < needed;) {
        int id[3];
        res->trials++;
        /* three distinct indices */
        id[0] = pcg_below_(&st, n);
        id[1] = pcg_below_(&st, n - 1);
        id[1] += id[1] >= id[0];
        id[2] = pcg_below_(&st, n - 2);
        /* skip the two taken, the lower first */
        id[2] += id[2] >= (id[0] < id[1] ? id[0] : id[1]);
        id[2] += id[2] >= (id[0] < id[1] ? id[1] : id[0]);
        m = hypotheses_(ws, X, uv, xn, n, id, inv_s2, b, &best);
        if (m >= 0) {
            best_m = m;
            needed = needed_(m, n, conf, max_trials);
        }
    }
    res->needed = needed;
    if (best_m < 4) {
        return ransac_finish_(res, CCAL_E_NO_SOLUTION);
    }
    /* refine on the consensus, re-classify, until the set is stable */
    cur = &ws->sol[0];
    trial = &ws->sol[2];
    CCAL_TRY_(ccal_camera_prepare(&ws->prep, cur));
    (void)msac_(&ws->prep, X, uv, n, inv_s2, b, &m, inlier);
    Xs = scratch;
    uvs = scratch + 3 * n;
    s = CCAL_E_NO_SOLUTION;
    for (round = 0; m >= 4; round++) { /* m >= 4 on entry: best_m */
        int changed;
        *trial = *cur;
        compact_(Xs, uvs, X, uv, n, inlier);
        res->rounds = round + 1;
        s = ccal_refine(trial, &res->refine, &ws->refine, Xs, uvs, NULL, m, CCAL_MASK_POSE,
                        &rcfg, NULL);
        if (s != CCAL_OK && s != CCAL_E_NOT_CONVERGED && s != CCAL_E_DIVERGED) {
            return ransac_finish_(res, s); /* no estimate (e.g. degenerate inliers) */
        }
        *cur = *trial;
        if (ccal_camera_prepare(&ws->prep, cur) != CCAL_OK) {
            return ransac_finish_(res, CCAL_E_RANGE);
        }
        if (round == 2) {
            break; /* the set of the last refinement is the one reported */
        }
        if (ccal_refine_covariance(ws->cov, NULL, &ws->refine, cur, Xs, uvs, NULL, m,
                                   CCAL_MASK_POSE, CCAL_COV_GIVEN) != CCAL_OK) {
            return ransac_finish_(res, CCAL_E_DEGENERATE);
        }
        m = classify_(&ws->prep, ws->cov, X, uv, n, inv_s2, b, inlier, &changed);
        if (changed == 0) {
            break;
        }
    }
    res->n_inliers = m;
    if (m < 4) {
        return ransac_finish_(res, CCAL_E_NO_SOLUTION);
    }
    /* the fitted set compacted for the caller, and its chi-square (every
     * point of the fit projects: it was just fitted) */
    compact_(Xs, uvs, X, uv, n, inlier);
    (void)ssq_(&res->chi2, &ws->prep, Xs, uvs, m);
    res->chi2 *= inv_s2;
    res->dof = 2 * m - 6;
    res->rms_px = sigma * ccal_sqrt_(res->chi2 / (ccal_real)(2 * m));
    if (ccal_chi2_sf(&res->chi2_p, res->chi2, res->dof < CCAL_CHI2_MAX_DOF ? res->dof : CCAL_CHI2_MAX_DOF) != CCAL_OK) {
        res->chi2_p = CCAL_R(0); /* beyond the cap's dof: the tail is 0 to rounding */
    }
    *cam = *cur;
    return ransac_finish_(res, s);
}

/* The homography h (8, h33 = 1) from the normalised plane p = sp (X - c)
 * to the undistorted normalised image, by least squares on the DLT rows
 * (normal equations in N (8, 8)). */
static CCAL_NOINLINE_ ccal_status planar_h_(ccal_real h[8], ccal_real *N, const ccal_camera_prep *prep,
                                            const ccal_real *X, const ccal_real *uv, int n,
                                            const ccal_real c[3], ccal_real sp)
{
    int i, k, l, rank;
    memset(N, 0, 64 * sizeof(ccal_real));
    memset(h, 0, 8 * sizeof(ccal_real));
    for (i = 0; i < n; i++) {
        ccal_real q[2], r0[8], r1[8];
        const ccal_real px = sp * (X[3 * i] - c[0]), py = sp * (X[3 * i + 1] - c[1]);
        CCAL_TRY_(ccal_camera_normalise(prep, uv + 2 * i, q, 20, NULL));
        /* [p 1 0 0 0 -p qx] h = qx, [0 0 0 p 1 -p qy] h = qy */
        r0[0] = px; r0[1] = py; r0[2] = CCAL_R(1); r0[3] = r0[4] = r0[5] = CCAL_R(0);
        r0[6] = -px * q[0]; r0[7] = -py * q[0];
        r1[0] = r1[1] = r1[2] = CCAL_R(0); r1[3] = px; r1[4] = py; r1[5] = CCAL_R(1);
        r1[6] = -px * q[1]; r1[7] = -py * q[1];
        for (k = 0; k < 8; k++) {
            for (l = 0; l <= k; l++) {
                N[8 * k + l] += r0[k] * r0[l] + r1[k] * r1[l];
            }
            h[k] += r0[k] * q[0] + r1[k] * q[1];
        }
    }
    if (ccal_chol_(N, 8, &rank) != CCAL_OK) {
        return CCAL_E_DEGENERATE; /* collinear points: the plane's map is not fixed */
    }
    return ccal_chol_solve_(N, 8, h);
}

/* The two rotations of IPPE from the homography h of the normalised plane
 * (origin at the centroid): v = the centroid's image, J the map's Jacobian
 * there; with R = R_v Q (R_v taking the optical axis to v's ray),
 * [I | -v] R_v Q_(:,1:2) = t_z J, so Q's top-left block is A / sigma_max(A),
 * A = B^-1 J, B = [I | -v] R_v(:, 1:2); its third row is +-b with
 * b b^T = I - Q22^T Q22. Returns 0 when J is singular. */
static CCAL_NOINLINE_ int ippe_rotations_(ccal_real R[2][9], const ccal_real h[8])
{
    const ccal_real v0 = h[2], v1 = h[5];
    const ccal_real J00 = h[0] - v0 * h[6], J01 = h[1] - v0 * h[7];
    const ccal_real J10 = h[3] - v1 * h[6], J11 = h[4] - v1 * h[7];
    ccal_real Rv[9], nv, B00, B01, B10, B11, detB, A00, A01, A10, A11, fro, dA, smax, M00, M01, M11;
    ccal_real b0, b1, Q[9];
    int s, k;
    /* R_v: rotation about (-n_y, n_x, 0) by the angle between e_z and n */
    {
        const ccal_real nn = ccal_sqrt_(v0 * v0 + v1 * v1 + CCAL_R(1));
        const ccal_real nx = v0 / nn, ny = v1 / nn, nz = CCAL_R(1) / nn, sxy = ccal_sqrt_(nx * nx + ny * ny);
        ccal_real r[3] = {CCAL_R(0), CCAL_R(0), CCAL_R(0)};
        if (sxy > CCAL_R(0)) {
            const ccal_real ang = ccal_atan2_(sxy, nz);
            r[0] = -ny / sxy * ang;
            r[1] = nx / sxy * ang;
        }
        if (ccal_rodrigues(Rv, NULL, r) != CCAL_OK) {
            return 0;
        }
        nv = nn;
    }
    (void)nv;
    B00 = Rv[0] - v0 * Rv[6];
    B01 = Rv[1] - v0 * Rv[7];
    B10 = Rv[3] - v1 * Rv[6];
    B11 = Rv[4] - v1 * Rv[7];
    detB = B00 * B11 - B01 * B10;
    if (!(ccal_fabs_(detB) > CCAL_R(0))) {
        return 0;
    }
    A00 = (B11 * J00 - B01 * J10) / detB;
    A01 = (B11 * J01 - B01 * J11) / detB;
    A10 = (B00 * J10 - B10 * J00) / detB;
    A11 = (B00 * J11 - B10 * J01) / detB;
    fro = A00 * A00 + A01 * A01 + A10 * A10 + A11 * A11;
    dA = A00 * A11 - A01 * A10;
    smax = ccal_sqrt_(CCAL_R(0.5) * (fro + ccal_sqrt_(ccal_fabs_(fro * fro - CCAL_R(4) * dA * dA))));
    if (!(smax > CCAL_R(0)) || !isfinite(smax)) {
        return 0;
    }
    A00 /= smax;
    A01 /= smax;
    A10 /= smax;
    A11 /= smax;
    M00 = CCAL_R(1) - A00 * A00 - A10 * A10;
    M01 = -A00 * A01 - A10 * A11;
    M11 = CCAL_R(1) - A01 * A01 - A11 * A11;
    /* M = b b^T: b from the larger diagonal and the off-diagonal */
    if (M00 >= M11) {
        b0 = ccal_sqrt_(M00 > CCAL_R(0) ? M00 : CCAL_R(0));
        b1 = b0 > CCAL_R(0) ? M01 / b0 : CCAL_R(0);
    } else {
        b1 = ccal_sqrt_(M11);
        b0 = M01 / b1;
    }
    for (s = 0; s < 2; s++) {
        const ccal_real sg = s == 0 ? CCAL_R(1) : -CCAL_R(1);
        ccal_real c1[3] = {A00, A10, sg * b0}, c2[3] = {A01, A11, sg * b1};
        ccal_real c3[3], n1, d12, n2;
        /* orthonormal to rounding (Gram-Schmidt; exact arithmetic needs none) */
        n1 = ccal_v3_norm_(c1);
        for (k = 0; k < 3; k++) {
            c1[k] /= n1;
        }
        d12 = ccal_v3_dot_(c1, c2);
        for (k = 0; k < 3; k++) {
            c2[k] -= d12 * c1[k];
        }
        n2 = ccal_v3_norm_(c2);
        if (!(n1 > CCAL_R(0)) || !(n2 > CCAL_R(0))) {
            return 0;
        }
        for (k = 0; k < 3; k++) {
            c2[k] /= n2;
        }
        ccal_v3_cross_(c3, c1, c2);
        for (k = 0; k < 3; k++) { /* Q = [c1 c2 c3] */
            Q[3 * k] = c1[k];
            Q[3 * k + 1] = c2[k];
            Q[3 * k + 2] = c3[k];
        }
        ccal_m3_mul_(R[s], Rv, Q);
    }
    return 1;
}

/* *e = *cam with the pose (R, t); *ssq its sum of squared pixel residuals
 * over the n points through the lens. 0 when the pose is not a rotation,
 * t is not finite, or a point is behind it or beyond the lens. */
static CCAL_NOINLINE_ int pose_ssq_(ccal_camera *e, ccal_real *ssq, ccal_pnp_ws *ws, const ccal_camera *cam,
                                    const ccal_real R[9], const ccal_real t[3], const ccal_real *X,
                                    const ccal_real *uv, int n)
{
    *e = *cam;
    if (ccal_rodrigues_inv(e->r, R) != CCAL_OK || !ccal_finite_n_(t, 3)) {
        return 0;
    }
    memcpy(e->t, t, 3 * sizeof(ccal_real));
    return ccal_camera_prepare(&ws->prep, e) == CCAL_OK && ssq_(ssq, &ws->prep, X, uv, n);
}

ccal_status ccal_pose_planar(ccal_camera sol[2], ccal_real rms_px[2], int *nsol, ccal_pnp_ws *ws,
                             const ccal_camera *cam, const ccal_real *X, const ccal_real *uv, int n)
{
    ccal_real c[3], sp, h[8], R[2][9], M[2][12];
    int i, k, s, m = 0;
    CCAL_CHECK_(sol != NULL && rms_px != NULL && nsol != NULL && ws != NULL && cam != NULL &&
                X != NULL && uv != NULL && n >= 4);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    *nsol = 0;
    for (i = 0; i < n; i++) {
        CCAL_CHECK_(X[3 * i + 2] == CCAL_R(0));
    }
    CCAL_TRY_(ccal_camera_prepare(&ws->prep, cam));
    /* the plane centred and scaled (Z = 0: the 3-D normalisation is the plane's) */
    if (ccal_normaliser_(c, &sp, X, n, 3, ccal_sqrt_(CCAL_R(2))) != CCAL_OK || !(sp > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    CCAL_TRY_(planar_h_(h, ws->refine.A, &ws->prep, X, uv, n, c, sp));
    if (!ccal_finite_n_(h, 8) || !ippe_rotations_(R, h)) {
        return CCAL_E_DEGENERATE;
    }
    /* t of each rotation by least squares: q x (R X + t) = 0, two rows per
     * point, [-1 0 qx] t = (RX)_x - qx (RX)_z and likewise for y */
    memset(M, 0, sizeof M);
    for (i = 0; i < n; i++) {
        ccal_real q[2];
        CCAL_TRY_(ccal_camera_normalise(&ws->prep, uv + 2 * i, q, 20, NULL));
        for (s = 0; s < 2; s++) {
            ccal_real y[3], *A = M[s];
            const ccal_real a0[3] = {-CCAL_R(1), CCAL_R(0), q[0]}, a1[3] = {CCAL_R(0), -CCAL_R(1), q[1]};
            ccal_m3_apply_(y, R[s], X + 3 * i);
            for (k = 0; k < 3; k++) {
                int l;
                for (l = 0; l < 3; l++) {
                    A[3 * k + l] += a0[k] * a0[l] + a1[k] * a1[l];
                }
                A[9 + k] += a0[k] * (y[0] - q[0] * y[2]) + a1[k] * (y[1] - q[1] * y[2]);
            }
        }
    }
    for (s = 0; s < 2; s++) {
        ccal_real t[3], ssq;
        int rank;
        if (ccal_chol_(M[s], 3, &rank) != CCAL_OK) {
            continue;
        }
        memcpy(t, M[s] + 9, sizeof t);
        if (ccal_chol_solve_(M[s], 3, t) != CCAL_OK || !(t[2] > CCAL_R(0)) ||
            !pose_ssq_(&sol[m], &ssq, ws, cam, R[s], t, X, uv, n)) {
            continue; /* a point behind this pose */
        }
        rms_px[m] = ccal_sqrt_(ssq / (ccal_real)(2 * n));
        m++;
    }
    /* the better first; a fronto-parallel view gives one pose twice */
    if (m == 2) {
        ccal_real d = CCAL_R(0);
        for (k = 0; k < 3; k++) {
            d += ccal_fabs_(sol[0].r[k] - sol[1].r[k]);
        }
        if (d <= ccal_sqrt_(CCAL_EPS_)) {
            m = rms_px[1] < rms_px[0] ? (sol[0] = sol[1], rms_px[0] = rms_px[1], 1) : 1;
        } else if (rms_px[1] < rms_px[0]) {
            ccal_camera tmp = sol[0];
            ccal_real tr = rms_px[0];
            sol[0] = sol[1];
            sol[1] = tmp;
            rms_px[0] = rms_px[1];
            rms_px[1] = tr;
        }
    }
    *nsol = m;
    return m > 0 ? CCAL_OK : CCAL_E_NO_SOLUTION;
}

/* EPnP's world control points: the centroid and the principal axes scaled
 * by the points' spread; alpha = the barycentric map (3 x 3, applied to
 * X - c0). Returns 0 for points that do not span 3-D. */
static CCAL_NOINLINE_ int epnp_control_(ccal_real cw[12], ccal_real amap[9], const ccal_real *X, int n)
{
    ccal_real S[9] = {0}, w[3], E[9];
    int i, k, l;
    for (k = 0; k < 3; k++) {
        cw[k] = CCAL_R(0);
        for (i = 0; i < n; i++) {
            cw[k] += X[3 * i + k];
        }
        cw[k] /= (ccal_real)n;
    }
    for (i = 0; i < n; i++) {
        for (k = 0; k < 3; k++) {
            for (l = 0; l < 3; l++) {
                S[3 * k + l] += (X[3 * i + k] - cw[k]) * (X[3 * i + l] - cw[l]);
            }
        }
    }
    for (k = 0; k < 9; k++) {
        S[k] /= (ccal_real)n;
    }
    if (ccal_sym3_eig_(w, E, S) != CCAL_OK || !(w[0] > CCAL_R(1e3) * CCAL_EPS_ * w[2])) {
        return 0; /* planar or collinear: ccal_pose_planar, or nothing */
    }
    for (k = 0; k < 3; k++) {
        const ccal_real sk = ccal_sqrt_(w[k]);
        for (l = 0; l < 3; l++) {
            cw[3 + 3 * k + l] = cw[l] + sk * E[3 * l + k];
            amap[3 * k + l] = E[3 * l + k] / sk; /* row k: e_k^T / sqrt(w_k) */
        }
    }
    return 1;
}

/* barycentric coordinates of X: a[0] = 1 - a1 - a2 - a3 */
static void epnp_alpha_(ccal_real a[4], const ccal_real amap[9], const ccal_real cw[3], const ccal_real X[3])
{
    const ccal_real d[3] = {X[0] - cw[0], X[1] - cw[1], X[2] - cw[2]};
    int k;
    a[0] = CCAL_R(1);
    for (k = 0; k < 3; k++) {
        a[1 + k] = amap[3 * k] * d[0] + amap[3 * k + 1] * d[1] + amap[3 * k + 2] * d[2];
        a[0] -= a[1 + k];
    }
}

/* L_i b(beta) for one row L_i (10) of the distance equations:
 * b = [b11 b12 b22 b13 b23 b33 b14 b24 b34 b44], b_jk = beta_j beta_k */
static ccal_real lb_(const ccal_real *Li, const ccal_real b[4])
{
    return Li[0] * b[0] * b[0] + Li[1] * b[0] * b[1] + Li[2] * b[1] * b[1] + Li[3] * b[0] * b[2] +
           Li[4] * b[1] * b[2] + Li[5] * b[2] * b[2] + Li[6] * b[0] * b[3] + Li[7] * b[1] * b[3] +
           Li[8] * b[2] * b[3] + Li[9] * b[3] * b[3];
}

/* The betas of the kernel combination, Gauss-Newton on the six distance
 * equations L b(beta) = rho (at most 5 steps, each kept only if it helps);
 * returns the steps kept */
CCAL_NOINLINE_ int ccal_epnp_gn_(ccal_real beta[4], const ccal_real L[60], const ccal_real rho[6])
{
    int it, i, k;
    for (it = 0; it < 5; it++) {
        ccal_real A[24], r[6], x[4], work[8], nb[4], e0 = CCAL_R(0), e1 = CCAL_R(0);
        const ccal_real *b = beta;
        for (i = 0; i < 6; i++) {
            const ccal_real *Li = L + 10 * i;
            r[i] = rho[i] - lb_(Li, b);
            e0 += r[i] * r[i];
            A[4 * i] = CCAL_R(2) * Li[0] * b[0] + Li[1] * b[1] + Li[3] * b[2] + Li[6] * b[3];
            A[4 * i + 1] = Li[1] * b[0] + CCAL_R(2) * Li[2] * b[1] + Li[4] * b[2] + Li[7] * b[3];
            A[4 * i + 2] = Li[3] * b[0] + Li[4] * b[1] + CCAL_R(2) * Li[5] * b[2] + Li[8] * b[3];
            A[4 * i + 3] = Li[6] * b[0] + Li[7] * b[1] + Li[8] * b[2] + CCAL_R(2) * Li[9] * b[3];
        }
        if (ccal_lstsq_(A, 6, 4, r, x, work, NULL) != CCAL_OK) {
            return it;
        }
        for (k = 0; k < 4; k++) {
            nb[k] = beta[k] + x[k];
        }
        for (i = 0; i < 6; i++) {
            const ccal_real d = rho[i] - lb_(L + 10 * i, nb);
            e1 += d * d;
        }
        if (!(e1 < e0)) {
            return it;
        }
        memcpy(beta, nb, sizeof nb);
    }
    return it;
}

/* R, t with R p + t = q in the least-squares sense over the points whose
 * cross-covariance H = sum (p - pbar)(q - qbar)^T is given (Horn's unit
 * quaternion: the eigenvector of the largest eigenvalue of his 4 x 4). */
static CCAL_NOINLINE_ int abs_orient_(ccal_real R[9], ccal_real t[3], const ccal_real H[9], const ccal_real pbar[3],
                       const ccal_real qbar[3])
{
    const ccal_real Sxx = H[0], Sxy = H[1], Sxz = H[2], Syx = H[3], Syy = H[4], Syz = H[5], Szx = H[6],
                    Szy = H[7], Szz = H[8];
    ccal_real N[16] = {Sxx + Syy + Szz, Syz - Szy, Szx - Sxz, Sxy - Syx,
                       Syz - Szy, Sxx - Syy - Szz, Sxy + Syx, Szx + Sxz,
                       Szx - Sxz, Sxy + Syx, -Sxx + Syy - Szz, Syz + Szy,
                       Sxy - Syx, Szx + Sxz, Syz + Szy, -Sxx - Syy + Szz};
    ccal_real V[16], w[4], q[4], nq;
    int k, best = 0;
    ccal_sym_eig_(N, V, w, 4);
    for (k = 1; k < 4; k++) {
        best = w[k] > w[best] ? k : best;
    }
    for (k = 0; k < 4; k++) {
        q[k] = V[4 * k + best];
    }
    nq = ccal_sqrt_(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(nq > CCAL_R(0))) {
        return 0;
    }
    for (k = 0; k < 4; k++) {
        q[k] /= nq;
    }
    R[0] = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
    R[1] = CCAL_R(2) * (q[1] * q[2] - q[0] * q[3]);
    R[2] = CCAL_R(2) * (q[1] * q[3] + q[0] * q[2]);
    R[3] = CCAL_R(2) * (q[1] * q[2] + q[0] * q[3]);
    R[4] = q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3];
    R[5] = CCAL_R(2) * (q[2] * q[3] - q[0] * q[1]);
    R[6] = CCAL_R(2) * (q[1] * q[3] - q[0] * q[2]);
    R[7] = CCAL_R(2) * (q[2] * q[3] + q[0] * q[1]);
    R[8] = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
    ccal_m3_apply_(t, R, pbar);
    for (k = 0; k < 3; k++) {
        t[k] = qbar[k] - t[k];
    }
    return 1;
}

/* L (6 x 10) and rho of the six control-point distances for kernel
 * vectors v (4 of 12, columns of V at the given indices) */
CCAL_NOINLINE_ void ccal_epnp_l_(ccal_real L[60], ccal_real rho[6], const ccal_real *V, const int col[4],
                                 const ccal_real cw[12])
{
    static const int pa[6] = {0, 0, 0, 1, 1, 2}, pb[6] = {1, 2, 3, 2, 3, 3};
    int i, k, m;
    for (i = 0; i < 6; i++) {
        ccal_real dv[4][3], d2 = CCAL_R(0);
        for (k = 0; k < 4; k++) {
            for (m = 0; m < 3; m++) {
                dv[k][m] = V[12 * (3 * pa[i] + m) + col[k]] - V[12 * (3 * pb[i] + m) + col[k]];
            }
        }
        for (m = 0; m < 3; m++) {
            const ccal_real d = cw[3 * pa[i] + m] - cw[3 * pb[i] + m];
            d2 += d * d;
        }
        rho[i] = d2;
        /* b = [b11 b12 b22 b13 b23 b33 b14 b24 b34 b44] */
        L[10 * i] = ccal_v3_dot_(dv[0], dv[0]);
        L[10 * i + 1] = CCAL_R(2) * ccal_v3_dot_(dv[0], dv[1]);
        L[10 * i + 2] = ccal_v3_dot_(dv[1], dv[1]);
        L[10 * i + 3] = CCAL_R(2) * ccal_v3_dot_(dv[0], dv[2]);
        L[10 * i + 4] = CCAL_R(2) * ccal_v3_dot_(dv[1], dv[2]);
        L[10 * i + 5] = ccal_v3_dot_(dv[2], dv[2]);
        L[10 * i + 6] = CCAL_R(2) * ccal_v3_dot_(dv[0], dv[3]);
        L[10 * i + 7] = CCAL_R(2) * ccal_v3_dot_(dv[1], dv[3]);
        L[10 * i + 8] = CCAL_R(2) * ccal_v3_dot_(dv[2], dv[3]);
        L[10 * i + 9] = ccal_v3_dot_(dv[3], dv[3]);
    }
}

/* the betas' starts from three linearisations (kernel dimension 4, 2, 3),
 * each then refined by ccal_epnp_gn_: beta[3][4] */
static CCAL_NOINLINE_ void epnp_betas_(ccal_real *beta, const ccal_real L[60], const ccal_real rho[6])
{
    static const int c4[4] = {0, 1, 3, 6}, c2[3] = {0, 1, 2}, c3[5] = {0, 1, 2, 3, 4};
    ccal_real A[30], r[6], x[5], work[10];
    int i, k, s;
    for (s = 0; s < 3; s++) {
        const int nc = s == 0 ? 4 : s == 1 ? 3 : 5;
        const int *cols = s == 0 ? c4 : s == 1 ? c2 : c3;
        for (i = 0; i < 6; i++) {
            for (k = 0; k < nc; k++) {
                A[nc * i + k] = L[10 * i + cols[k]];
            }
            r[i] = rho[i];
        }
        memset(beta + 4 * s, 0, 4 * sizeof(ccal_real));
        if (ccal_lstsq_(A, 6, nc, r, x, work, NULL) != CCAL_OK) {
            continue;
        }
        if (s == 0) { /* [b11 b12 b13 b14] */
            const ccal_real b0 = ccal_sqrt_(ccal_fabs_(x[0]));
            if (b0 > CCAL_R(0)) {
                beta[4 * s + 0] = b0;
                for (k = 1; k < 4; k++) {
                    beta[4 * s + k] = (x[0] < CCAL_R(0) ? -x[k] : x[k]) / b0;
                }
            }
        } else { /* [b11 b12 b22 (b13 b23)] */
            const int neg = x[0] < CCAL_R(0);
            beta[4 * s + 0] = ccal_sqrt_(ccal_fabs_(x[0]));
            beta[4 * s + 1] = (neg ? x[2] < CCAL_R(0) : x[2] > CCAL_R(0)) ? ccal_sqrt_(ccal_fabs_(x[2])) : CCAL_R(0);
            if ((neg ? -x[1] : x[1]) < CCAL_R(0)) {
                beta[4 * s + 0] = -beta[4 * s + 0];
            }
            if (s == 2 && beta[4 * s + 0] != CCAL_R(0)) {
                beta[4 * s + 2] = (neg ? -x[3] : x[3]) / beta[4 * s + 0];
            }
        }
        (void)ccal_epnp_gn_(beta + 4 * s, L, rho);
    }
}

ccal_status ccal_pose_epnp(ccal_camera *cam, ccal_real *rms_px, ccal_pnp_ws *ws, const ccal_real *X,
                           const ccal_real *uv, int n)
{
    /* the 12 x 12 system, its vectors and the starts in the workspace (the
     * Cortex-M4F's 512-byte frame bound) */
    ccal_real cw[12], amap[9], pbar[3], best = CCAL_REAL_MAX_;
    ccal_real *M, *V, *A, *L, *rho, *beta, *cc, *H, *qbar, *w;
    int col[4], i, j, k, s, l, found = 0;
    ccal_camera *e;
    CCAL_CHECK_(cam != NULL && rms_px != NULL && ws != NULL && X != NULL && uv != NULL && n >= 4);
    M = ws->refine.N;
    V = ws->refine.C;
    A = ws->refine.A;
    L = A;
    rho = A + 60;
    beta = A + 66;
    cc = A + 78;
    H = A + 114;
    qbar = A + 141;
    w = A + 150;
    e = &ws->sol[1];
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    CCAL_TRY_(ccal_camera_prepare(&ws->prep, cam));
    if (!epnp_control_(cw, amap, X, n)) {
        return CCAL_E_DEGENERATE;
    }
    /* M^T M of the 2n x 12 system: per point, sum_j a_j (c_j,x - u c_j,z) = 0, likewise v */
    memset(M, 0, 144 * sizeof(ccal_real));
    for (i = 0; i < n; i++) {
        ccal_real a[4], q[2], r0[12], r1[12];
        CCAL_TRY_(ccal_camera_normalise(&ws->prep, uv + 2 * i, q, 20, NULL));
        epnp_alpha_(a, amap, cw, X + 3 * i);
        for (j = 0; j < 4; j++) {
            r0[3 * j] = a[j];
            r0[3 * j + 1] = CCAL_R(0);
            r0[3 * j + 2] = -a[j] * q[0];
            r1[3 * j] = CCAL_R(0);
            r1[3 * j + 1] = a[j];
            r1[3 * j + 2] = -a[j] * q[1];
        }
        for (k = 0; k < 12; k++) {
            for (l = k; l < 12; l++) {
                M[12 * k + l] += r0[k] * r0[l] + r1[k] * r1[l];
            }
        }
    }
    for (k = 0; k < 12; k++) {
        for (l = 0; l < k; l++) {
            M[12 * k + l] = M[12 * l + k];
        }
    }
    ccal_sym_eig_(M, V, w, 12);
    /* the four smallest eigenvalues' vectors, smallest first */
    for (k = 0; k < 4; k++) {
        int m = -1;
        for (l = 0; l < 12; l++) {
            int used = 0, q2;
            for (q2 = 0; q2 < k; q2++) {
                used |= col[q2] == l;
            }
            if (!used && (m < 0 || w[l] < w[m])) {
                m = l;
            }
        }
        col[k] = m;
    }
    ccal_epnp_l_(L, rho, V, col, cw);
    epnp_betas_(beta, L, rho);
    /* camera control points of each start, in front of the camera */
    for (s = 0; s < 3; s++) {
        for (j = 0; j < 12; j++) {
            cc[12 * s + j] = CCAL_R(0);
            for (k = 0; k < 4; k++) {
                cc[12 * s + j] += beta[4 * s + k] * V[12 * j + col[k]];
            }
        }
    }
    memset(H, 0, 27 * sizeof(ccal_real));
    memset(qbar, 0, 9 * sizeof(ccal_real));
    memset(pbar, 0, sizeof pbar);
    /* the first control point is the points' centroid: in front unless the
     * start is the mirror image, every depth negated */
    for (s = 0; s < 3; s++) {
        if (cc[12 * s + 2] < CCAL_R(0)) {
            for (j = 0; j < 12; j++) {
                cc[12 * s + j] = -cc[12 * s + j];
            }
        }
    }
    for (i = 0; i < n; i++) {
        for (k = 0; k < 3; k++) {
            pbar[k] += X[3 * i + k] / (ccal_real)n;
        }
    }
    /* each start's camera points: their centroid and H against the world's */
    for (i = 0; i < n; i++) {
        ccal_real a[4];
        epnp_alpha_(a, amap, cw, X + 3 * i);
        for (s = 0; s < 3; s++) {
            ccal_real pc[3];
            for (k = 0; k < 3; k++) {
                pc[k] = a[0] * cc[12 * s + k] + a[1] * cc[12 * s + 3 + k] + a[2] * cc[12 * s + 6 + k] + a[3] * cc[12 * s + 9 + k];
                qbar[3 * s + k] += pc[k] / (ccal_real)n;
            }
            for (k = 0; k < 3; k++) {
                for (l = 0; l < 3; l++) {
                    H[9 * s + 3 * k + l] += (X[3 * i + k] - pbar[k]) * pc[l];
                }
            }
        }
    }
    for (s = 0; s < 3; s++) {
        ccal_real R[9], t[3], ssq;
        /* sum (p - pbar) q^T = sum (p - pbar)(q - qbar)^T */
        if (abs_orient_(R, t, H + 9 * s, pbar, qbar + 3 * s) && pose_ssq_(e, &ssq, ws, cam, R, t, X, uv, n) &&
            ssq < best) {
            best = ssq;
            ws->sol[0] = *e;
            found = 1;
        }
    }
    if (!found) {
        return CCAL_E_NO_SOLUTION;
    }
    *cam = ws->sol[0];
    *rms_px = ccal_sqrt_(best / (ccal_real)(2 * n));
    return CCAL_OK;
}
