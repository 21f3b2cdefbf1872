/* SPDX-License-Identifier: MIT */
/* Visual-line error, closed forms, two-plane set-up (Nomura 2005); see
 * ccal/uncertainty.h. */
#include <string.h>

#include "ccal/uncertainty.h"
#include "ccal_internal.h"
#include "ccal_refine_internal.h"

#define NP_ CCAL_CAM_NPARAM /* the two-plane analysis is the pinhole's ten */

ccal_status ccal_visual_line_G(ccal_real G[8], ccal_real Cu, ccal_real Cv, ccal_real F,
                               ccal_real P, ccal_real U, ccal_real V, ccal_vl_ref ref)
{
    ccal_real u, v;
    CCAL_CHECK_(G != NULL && isfinite(Cu) && isfinite(Cv) && isfinite(F) && isfinite(P) &&
                isfinite(U) && isfinite(V) && F > CCAL_R(0) && P > CCAL_R(0));
    CCAL_CHECK_(ref == CCAL_VL_CPP || ref == CCAL_VL_TPP);
    u = U - Cu;
    v = V - Cv;
    /* X/Z = (U - Cu)/F, Y/Z = (V - Cv)/(F P) (eq 4) */
    G[1] = CCAL_R(0);
    G[3] = CCAL_R(0);
    G[4] = CCAL_R(0);
    G[2] = -u / (F * F);             /* d/dF, both */
    G[6] = -v / (F * F * P);
    G[7] = -v / (F * P * P);         /* d/dP, both */
    if (ref == CCAL_VL_CPP) {
        /* eq (11)-(14): the true direction is measured from the calibrated
         * principal point, tan(a_true - a_CC), a_CC = atan(dCu / F) */
        G[0] = u * u / (F * F * F);
        G[5] = v * v / (F * F * F * P * P * P);
    } else {
        /* (A4): from the true principal point */
        G[0] = CCAL_R(-1) / F;
        G[5] = CCAL_R(-1) / (F * P);
    }
    if (!ccal_finite_n_(G, 8)) {
        return CCAL_E_RANGE; /* F or P so small, or U, V so large, that G overflows */
    }
    return CCAL_OK;
}

ccal_status ccal_visual_line_cov(ccal_real S[4], ccal_real *trace, const ccal_real G[8],
                                 const ccal_real *cov, int ld)
{
    int i, j, k, l;
    CCAL_CHECK_(S != NULL && G != NULL && cov != NULL && ld >= 4 && ccal_finite_n_(G, 8));
    CCAL_CHECK_(ccal_cov_ok_(cov, 4, ld));
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++) {
            ccal_real s = CCAL_R(0);
            for (k = 0; k < 4; k++) {
                for (l = 0; l < 4; l++) {
                    s += G[4 * i + k] * cov[ld * k + l] * G[4 * j + l];
                }
            }
            S[2 * i + j] = s; /* eq (17) */
        }
    }
    if (!(ccal_finite_n_(S, 4) && S[0] >= CCAL_R(0) && S[3] >= CCAL_R(0))) {
        return CCAL_E_RANGE;
    }
    if (trace != NULL) {
        *trace = S[0] + S[3]; /* eq (20) */
    }
    return CCAL_OK;
}

ccal_status ccal_visual_line_noncalib(ccal_real S[4], ccal_real F, ccal_real P,
                                      const ccal_real SigmaU[4])
{
    ccal_real a, b;
    CCAL_CHECK_(S != NULL && SigmaU != NULL && ccal_cov_ok_(SigmaU, 2, 2) && isfinite(F) &&
                isfinite(P) && F > CCAL_R(0) && P > CCAL_R(0));
    a = CCAL_R(1) / F;
    b = CCAL_R(1) / (F * P);
    S[0] = a * SigmaU[0] * a; /* (A1) */
    S[1] = a * SigmaU[1] * b;
    S[2] = b * SigmaU[2] * a;
    S[3] = b * SigmaU[3] * b;
    return CCAL_OK;
}

static int cf_args_ok_(ccal_real F, ccal_real M, ccal_real Res, ccal_real sigmaU2)
{
    return isfinite(F) && isfinite(M) && isfinite(Res) && isfinite(sigmaU2) && F > CCAL_R(0) &&
           M > CCAL_R(1) && Res > CCAL_R(0) && sigmaU2 >= CCAL_R(0);
}

ccal_status ccal_sigma_f2_eq27(ccal_real *s2, ccal_real F, ccal_real M, ccal_real Res,
                               ccal_real sigmaU2)
{
    ccal_real m2, a, mr;
    CCAL_CHECK_(s2 != NULL && cf_args_ok_(F, M, Res, sigmaU2));
    m2 = M * M;
    mr = M * Res;
    a = (m2 * m2 + CCAL_R(1)) * m2 / ((M - CCAL_R(1)) * (M - CCAL_R(1)));
    *s2 = a * F * F * Res * Res * sigmaU2 /
          (CCAL_R(4) * (CCAL_R(2) + mr) *
           (CCAL_R(1) / CCAL_R(3) + mr / CCAL_R(2) + mr * mr / CCAL_R(6))); /* eq (27) */
    return CCAL_OK;
}

ccal_status ccal_sigma_f2_eq28(ccal_real *s2, ccal_real F, ccal_real M, ccal_real Res,
                               ccal_real sigmaU2)
{
    ccal_real m2;
    CCAL_CHECK_(s2 != NULL && cf_args_ok_(F, M, Res, sigmaU2));
    m2 = M * M;
    *s2 = CCAL_R(3) / CCAL_R(8) * (m2 * m2 + CCAL_R(1)) * m2 / ((M - CCAL_R(1)) * (M - CCAL_R(1))) *
          F * F * Res * Res * sigmaU2; /* eq (28) */
    return CCAL_OK;
}

ccal_status ccal_sigma_rz2_eq31(ccal_real *s2, ccal_real sigmaF2, ccal_real F)
{
    CCAL_CHECK_(s2 != NULL && isfinite(sigmaF2) && isfinite(F) && F > CCAL_R(0) &&
                sigmaF2 >= CCAL_R(0));
    *s2 = CCAL_R(2) * sigmaF2 / (F * F * F * F); /* eq (31) */
    return CCAL_OK;
}

ccal_status ccal_optimal_depth_ratio_eq27(ccal_real *M, int *iterations, ccal_real Res)
{
    /* golden section on [1.05, 4]; F and sigma_U only scale (27) */
    const ccal_real gr = CCAL_R(0.6180339887498949);
    ccal_real a = CCAL_R(1.05), b = CCAL_R(4), c, d, fc, fd;
    int it;
    CCAL_CHECK_(M != NULL && isfinite(Res) && Res > CCAL_R(0));
    c = b - gr * (b - a);
    d = a + gr * (b - a);
    CCAL_TRY_(ccal_sigma_f2_eq27(&fc, CCAL_R(1), c, Res, CCAL_R(1)));
    CCAL_TRY_(ccal_sigma_f2_eq27(&fd, CCAL_R(1), d, Res, CCAL_R(1)));
    for (it = 0; it < 100 && (b - a) > CCAL_R(1e-6); it++) {
        if (fc < fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            CCAL_TRY_(ccal_sigma_f2_eq27(&fc, CCAL_R(1), c, Res, CCAL_R(1)));
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            CCAL_TRY_(ccal_sigma_f2_eq27(&fd, CCAL_R(1), d, Res, CCAL_R(1)));
        }
    }
    *M = CCAL_R(0.5) * (a + b);
    if (iterations != NULL) {
        *iterations = it;
    }
    return CCAL_OK;
}

ccal_status ccal_stereo_depth(ccal_real *Z1, ccal_real *X1, ccal_real *var_Z1, ccal_real *var_X1,
                              ccal_real *var_X1_full, ccal_real b, ccal_real t1, ccal_real t2,
                              ccal_real var1, ccal_real var2)
{
    ccal_real d, z, d4, r[5];
    CCAL_CHECK_(isfinite(b) && isfinite(t1) && isfinite(t2) && isfinite(var1) && isfinite(var2) &&
                var1 >= CCAL_R(0) && var2 >= CCAL_R(0));
    d = t1 - t2;
    if (d == CCAL_R(0) || b == CCAL_R(0)) {
        return CCAL_E_DEGENERATE; /* parallel lines, or no baseline */
    }
    z = b / d; /* (A2) */
    d4 = d * d * d * d;
    r[0] = z;
    r[1] = z * t1;
    r[2] = b * b * (var1 + var2) / d4; /* (A3) */
    r[3] = z * z * var1;
    r[4] = b * b * (t2 * t2 * var1 + t1 * t1 * var2) / d4;
    if (!(d4 > CCAL_R(0) && ccal_finite_n_(r, 5))) {
        return CCAL_E_RANGE;
    }
    if (Z1 != NULL) {
        *Z1 = r[0];
    }
    if (X1 != NULL) {
        *X1 = r[1];
    }
    if (var_Z1 != NULL) {
        *var_Z1 = r[2];
    }
    if (var_X1 != NULL) {
        *var_X1 = r[3];
    }
    if (var_X1_full != NULL) {
        *var_X1_full = r[4];
    }
    return CCAL_OK;
}

ccal_status ccal_twoplane_make(ccal_twoplane *s, ccal_real F, ccal_real M, ccal_real Res, int I)
{
    ccal_twoplane o;
    CCAL_CHECK_(s != NULL && cf_args_ok_(F, M, Res, CCAL_R(0)) && (I == 0 || I >= 2));
    o.F = F;
    o.P = CCAL_R(1);
    o.Cu = CCAL_R(1);
    o.Cv = CCAL_R(1);
    o.M = M;
    o.Res = Res;
    if (I == 0) {
        ccal_real Ic = CCAL_R(1) + CCAL_R(2) / (M * Res); /* eq (19) */
        if (!(Ic <= CCAL_R(4096))) {
            return CCAL_E_RANGE;
        }
        I = (int)(Ic + CCAL_R(0.5));
        if (I < 2) {
            I = 2;
        }
    }
    if (I > 4096) {
        return CCAL_E_RANGE;
    }
    o.I = I;
    o.Tz = F / (M * Res);
    o.Tc = (M - CCAL_R(1)) * o.Tz;
    if (!(isfinite(o.Tz) && isfinite(o.Tc) && o.Tz > CCAL_R(0) && o.Tc > CCAL_R(0))) {
        return CCAL_E_RANGE;
    }
    *s = o;
    return CCAL_OK;
}

int ccal_twoplane_count(const ccal_twoplane *s)
{
    return (s == NULL || s->I < 2) ? 0 : 2 * s->I * s->I;
}

ccal_status ccal_twoplane_point(ccal_real X[3], const ccal_twoplane *s, int l)
{
    int I, i, j, k;
    CCAL_CHECK_(X != NULL && s != NULL && s->I >= 2 && l >= 0 && l < ccal_twoplane_count(s));
    I = s->I;
    k = l / (I * I);
    j = (l - k * I * I) / I;
    i = l - k * I * I - j * I;
    /* eq (3): [i - (I-1)/2, j - (J-1)/2, k Tc] */
    X[0] = (ccal_real)i - CCAL_R(0.5) * (ccal_real)(I - 1);
    X[1] = (ccal_real)j - CCAL_R(0.5) * (ccal_real)(I - 1);
    X[2] = (ccal_real)k * s->Tc;
    return CCAL_OK;
}

ccal_status ccal_twoplane_camera(ccal_camera *cam, const ccal_twoplane *s)
{
    CCAL_CHECK_(cam != NULL && s != NULL && s->I >= 2);
    memset(cam, 0, sizeof *cam);
    cam->cu = s->Cu;
    cam->cv = s->Cv;
    cam->f = s->F;
    cam->p = s->P;
    cam->t[2] = s->Tz;
    return CCAL_OK;
}

/* (A^T A)^-1 of the set-up with unit noise into ws->C. */
static ccal_status twoplane_inverse_(ccal_refine_ws *ws, const ccal_twoplane *s)
{
    ccal_real cost = CCAL_R(0), ssq = CCAL_R(0);
    int idx[CCAL_REFINE_NPARAM], l, n;
    CCAL_TRY_(ccal_twoplane_camera(&ws->trial, s));
    CCAL_TRY_(ccal_camera_prepare(&ws->prep, &ws->trial));
    (void)ccal_mask_indices_(idx, CCAL_MASK_NOMURA10);
    memset(ws->N, 0, sizeof ws->N);
    memset(ws->g, 0, sizeof ws->g);
    n = ccal_twoplane_count(s);
    for (l = 0; l < n; l++) {
        ccal_real X[3];
        CCAL_TRY_(ccal_twoplane_point(X, s, l));
        CCAL_TRY_(ccal_refine_accum_(ws->N, ws->g, &cost, &ssq, &ws->prep, X, NULL, NULL, idx, NP_, 0));
    }
    return ccal_spd_inverse_(ws->C, ws->A, ws->N, NP_, NULL);
}

ccal_status ccal_twoplane_covariance(ccal_real cov[CCAL_CAM_NPARAM * CCAL_CAM_NPARAM],
                                     ccal_refine_ws *ws, const ccal_twoplane *s, ccal_real sigmaU2)
{
    int k;
    CCAL_CHECK_(cov != NULL && ws != NULL && s != NULL && s->I >= 2 && isfinite(sigmaU2) &&
                sigmaU2 > CCAL_R(0));
    CCAL_TRY_(twoplane_inverse_(ws, s));
    /* eq (8) with Sigma_U = sigmaU2 I */
    for (k = 0; k < NP_ * NP_; k++) {
        cov[k] = sigmaU2 * ws->C[k];
    }
    if (!ccal_finite_n_(cov, (size_t)(NP_ * NP_))) {
        return CCAL_E_RANGE;
    }
    return CCAL_OK;
}

/* sigma_F^2 (sigmaU2 = 1) of the set-up at M: with I = 0 the grid follows
 * eq (19) at fixed Res; with I >= 2 the grid is fixed and fills the near
 * image, Res = 2 / (M (I - 1)). */
static ccal_status sf2_cov_(ccal_real *s2, ccal_refine_ws *ws, ccal_real F, ccal_real M, ccal_real Res,
                            int I)
{
    ccal_twoplane s;
    ccal_real ext;
    if (I >= 2) {
        Res = CCAL_R(2) / (M * (ccal_real)(I - 1));
    }
    CCAL_TRY_(ccal_twoplane_make(&s, F, M, Res, I));
    CCAL_TRY_(ccal_twoplane_near_extent(&ext, &s));
    if (ext > CCAL_R(1) + CCAL_R(64) * CCAL_EPS_) {
        return CCAL_E_NO_SOLUTION; /* the near grid leaves the image: not a set-up */
    }
    CCAL_TRY_(twoplane_inverse_(ws, &s));
    *s2 = ws->C[NP_ * 2 + 2];
    return CCAL_OK;
}

/* Evaluates M and keeps it in *best / *bestM when lower; a set-up whose near
 * grid leaves the image is skipped (CCAL_OK, nothing kept). */
static ccal_status try_m_(ccal_real *best, ccal_real *bestM, int *found, ccal_refine_ws *ws, ccal_real F,
                          ccal_real m, ccal_real Res, int I)
{
    ccal_real v;
    ccal_status st = sf2_cov_(&v, ws, F, m, Res, I);
    if (st == CCAL_E_NO_SOLUTION) {
        return CCAL_OK;
    }
    CCAL_TRY_(st);
    if (!*found || v < *best) {
        *best = v;
        *bestM = m;
        *found = 1;
    }
    return CCAL_OK;
}

/* Grid search of M in [lo, lo + 0.02 steps] then steps of 0.002 around the
 * best. */
static ccal_status search_m_(ccal_real *M, ccal_real *s2, ccal_refine_ws *ws, ccal_real F, ccal_real Res,
                             int I, ccal_real lo, int steps)
{
    ccal_real best = CCAL_R(0), bestM = CCAL_R(0), m, centre;
    int k, found = 0;
    for (k = 0; k <= steps; k++) {
        CCAL_TRY_(try_m_(&best, &bestM, &found, ws, F, lo + CCAL_R(0.02) * (ccal_real)k, Res, I));
    }
    if (!found) {
        return CCAL_E_NO_SOLUTION;
    }
    centre = bestM;
    for (k = -10; k <= 10; k++) {
        m = centre + CCAL_R(0.002) * (ccal_real)k;
        if (k != 0 && m > CCAL_R(1)) {
            CCAL_TRY_(try_m_(&best, &bestM, &found, ws, F, m, Res, I));
        }
    }
    *M = bestM;
    if (s2 != NULL) {
        *s2 = best;
    }
    return CCAL_OK;
}

ccal_status ccal_optimal_depth_ratio_cov(ccal_real *M, ccal_real *s2, ccal_refine_ws *ws,
                                         ccal_real F, ccal_real Res)
{
    CCAL_CHECK_(M != NULL && ws != NULL && isfinite(F) && F > CCAL_R(0) && isfinite(Res) &&
                Res > CCAL_R(0));
    return search_m_(M, s2, ws, F, Res, 0, CCAL_R(1.2), 60); /* M = 1.2 .. 2.4 */
}

ccal_status ccal_optimal_depth_ratio_grid(ccal_real *M, ccal_real *s2, ccal_refine_ws *ws,
                                          ccal_real F, int I)
{
    CCAL_CHECK_(M != NULL && ws != NULL && isfinite(F) && F > CCAL_R(0) && I >= 2 && I <= 4096);
    return search_m_(M, s2, ws, F, CCAL_R(0), I, CCAL_R(1.1), 145); /* M = 1.1 .. 4.0 */
}

ccal_status ccal_twoplane_near_extent(ccal_real *extent, const ccal_twoplane *s)
{
    CCAL_CHECK_(extent != NULL && s != NULL && s->I >= 2 && isfinite(s->Tz) && s->Tz > CCAL_R(0) &&
                isfinite(s->F) && s->F > CCAL_R(0));
    /* the near grid's outermost mark at (I-1)/2 from the axis, imaged at F X / Tz */
    *extent = s->F * (ccal_real)(s->I - 1) / (CCAL_R(2) * s->Tz);
    return CCAL_OK;
}
