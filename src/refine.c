/* Levenberg-Marquardt refinement of one camera and its covariance
 * (Nomura 2005 eq 7, 8); see ccal/refine.h. */
#include <string.h>

#include "ccal/refine.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"
#include "ccal_refine_internal.h"

#define NP_ CCAL_REFINE_NPARAM

int ccal_mask_indices_(int idx[10], unsigned mask)
{
    int k, n = 0;
    if (mask == 0u || (mask >> NP_) != 0u) {
        return -1;
    }
    for (k = 0; k < NP_; k++) {
        if (mask & (1u << k)) {
            idx[n++] = k;
        }
    }
    return n;
}

void ccal_cam_get_(ccal_real x[10], const ccal_camera *c)
{
    x[0] = c->cu; x[1] = c->cv; x[2] = c->f; x[3] = c->p;
    x[4] = c->r[0]; x[5] = c->r[1]; x[6] = c->r[2];
    x[7] = c->t[0]; x[8] = c->t[1]; x[9] = c->t[2];
}

void ccal_cam_set_(ccal_camera *c, const ccal_real x[10])
{
    c->cu = x[0]; c->cv = x[1]; c->f = x[2]; c->p = x[3];
    c->r[0] = x[4]; c->r[1] = x[5]; c->r[2] = x[6];
    c->t[0] = x[7]; c->t[1] = x[8]; c->t[2] = x[9];
}

ccal_status ccal_refine_accum_(ccal_real *N, ccal_real *g, ccal_real *cost, ccal_real *ssq,
                               const ccal_camera_prep *prep, const ccal_real X[3],
                               const ccal_real *uv, const ccal_real *w, const int *idx, int nf)
{
    ccal_real p[2], Ji[8], Jp[12], J0[NP_], J1[NP_], e0 = CCAL_R(0), e1 = CCAL_R(0);
    ccal_real a = CCAL_R(1), b = CCAL_R(0), c = CCAL_R(1), we0, we1;
    int k, l;
    ccal_status s = ccal_camera_project_prepared(prep, X, p, N ? Ji : NULL, N ? Jp : NULL, NULL);
    if (s != CCAL_OK) {
        return s;
    }
    if (uv != NULL) {
        e0 = p[0] - uv[0];
        e1 = p[1] - uv[1];
    }
    if (w != NULL) {
        a = w[0];
        b = w[1];
        c = w[2];
    }
    we0 = a * e0 + b * e1; /* W e */
    we1 = b * e0 + c * e1;
    *cost += e0 * we0 + e1 * we1;
    *ssq += e0 * e0 + e1 * e1;
    if (N == NULL) {
        return CCAL_OK;
    }
    for (k = 0; k < nf; k++) {
        int q = idx[k];
        J0[k] = (q < 4) ? Ji[q] : Jp[q - 4];
        J1[k] = (q < 4) ? Ji[4 + q] : Jp[6 + q - 4];
    }
    for (k = 0; k < nf; k++) {
        /* row k of J^T W = (a J0 + b J1, b J0 + c J1)_k */
        ccal_real r0 = a * J0[k] + b * J1[k], r1 = b * J0[k] + c * J1[k];
        ccal_real *Nk = N + nf * k;
        for (l = k; l < nf; l++) {
            Nk[l] += r0 * J0[l] + r1 * J1[l];
        }
        if (g != NULL) {
            g[k] += J0[k] * we0 + J1[k] * we1;
        }
    }
    return CCAL_OK;
}

/* Cost (and, with N, normal equations) of the camera over all points. */
static ccal_status eval_(ccal_real *N, ccal_real *g, ccal_real *cost, ccal_real *ssq,
                         ccal_camera_prep *prep, const ccal_camera *cam, const ccal_real *X,
                         const ccal_real *uv, const ccal_real *w, int n, const int *idx, int nf)
{
    int i;
    CCAL_TRY_(ccal_camera_prepare(prep, cam));
    *cost = CCAL_R(0);
    *ssq = CCAL_R(0);
    if (N != NULL) {
        memset(N, 0, sizeof(ccal_real) * (size_t)(nf * nf));
        memset(g, 0, sizeof(ccal_real) * (size_t)nf);
    }
    for (i = 0; i < n; i++) {
        CCAL_TRY_(ccal_refine_accum_(N, g, cost, ssq, prep, X + 3 * i, uv + 2 * i,
                                     w ? w + 3 * i : NULL, idx, nf));
    }
    if (!isfinite(*cost)) {
        return CCAL_E_DIVERGED;
    }
    return CCAL_OK;
}

static void symmetrise_(ccal_real *N, int nf)
{
    int k, l;
    for (k = 0; k < nf; k++) {
        for (l = 0; l < k; l++) {
            N[nf * k + l] = N[nf * l + k];
        }
    }
}

/* Numerical rank of N over the free parameters, scale-free: pivoted LDL^T
 * of D^-1/2 N D^-1/2 (unit diagonal). */
static int rank_(const ccal_real *N, ccal_real *A, int *piv, int nf)
{
    int k, l, r = 0;
    for (k = 0; k < nf; k++) {
        if (!(N[nf * k + k] > CCAL_R(0))) {
            return 0; /* a parameter the data do not touch */
        }
    }
    for (k = 0; k < nf; k++) {
        for (l = 0; l < nf; l++) {
            A[nf * k + l] = N[nf * k + l] /
                            (ccal_sqrt_(N[nf * k + k]) * ccal_sqrt_(N[nf * l + l]));
        }
    }
    (void)ccal_ldlt_(A, nf, piv, &r);
    return r;
}

ccal_status ccal_spd_inverse_(ccal_real *inv, ccal_real *A, const ccal_real *N, int nf, int *rank)
{
    ccal_real d[NP_];
    int k, l, r;
    if (rank != NULL) {
        *rank = 0;
    }
    for (k = 0; k < nf; k++) {
        if (!(N[nf * k + k] > CCAL_R(0))) {
            return CCAL_E_DEGENERATE;
        }
        d[k] = CCAL_R(1) / ccal_sqrt_(N[nf * k + k]);
    }
    for (k = 0; k < nf; k++) {
        for (l = 0; l < nf; l++) {
            ccal_real v = (l >= k) ? N[nf * k + l] : N[nf * l + k];
            A[nf * k + l] = v * d[k] * d[l];
        }
    }
    if (ccal_chol_(A, nf, &r) != CCAL_OK) {
        if (rank != NULL) {
            *rank = r;
        }
        return CCAL_E_DEGENERATE;
    }
    if (rank != NULL) {
        *rank = nf;
    }
    CCAL_TRY_(ccal_chol_inverse_(inv, A, nf));
    for (k = 0; k < nf; k++) {
        for (l = 0; l < nf; l++) {
            inv[nf * k + l] *= d[k] * d[l];
        }
    }
    return CCAL_OK;
}

static int weights_ok_(const ccal_real *w, int n)
{
    int i;
    if (w == NULL) {
        return 1;
    }
    if (!ccal_finite_n_(w, (size_t)n * 3u)) {
        return 0;
    }
    for (i = 0; i < n; i++) {
        const ccal_real *q = w + 3 * i;
        if (!(q[0] > CCAL_R(0)) || !(q[0] * q[2] - q[1] * q[1] > CCAL_R(0))) {
            return 0;
        }
    }
    return 1;
}

static ccal_status finish_(ccal_refine_result *res, ccal_status s)
{
    res->status = s;
    return s;
}

ccal_status ccal_refine(ccal_camera *cam, ccal_refine_result *res, ccal_refine_ws *ws,
                        const ccal_real *X, const ccal_real *uv, const ccal_real *w, int n,
                        unsigned free_mask, const ccal_refine_cfg *cfg, ccal_real *resid)
{
    int idx[NP_], nf, k, it, max_iter, rank;
    ccal_real x[NP_], *xt = ws != NULL ? ws->xt : NULL, cost, ssq, ct, st, lambda, ftol, xtol;
    ccal_real floor_cost, uvmax = CCAL_R(0);
    ccal_status s;
    CCAL_CHECK_(cam != NULL && res != NULL && ws != NULL && X != NULL && uv != NULL && n >= 1);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    CCAL_CHECK_(weights_ok_(w, n));
    nf = ccal_mask_indices_(idx, free_mask);
    CCAL_CHECK_(nf > 0);
    CCAL_CHECK_(cfg == NULL || (cfg->max_iter >= 0 && isfinite(cfg->ftol) && cfg->ftol >= CCAL_R(0) &&
                                isfinite(cfg->xtol) && cfg->xtol >= CCAL_R(0) &&
                                isfinite(cfg->lambda0) && cfg->lambda0 >= CCAL_R(0)));
    memset(res, 0, sizeof *res);
    res->nfree = nf;
    max_iter = (cfg != NULL && cfg->max_iter > 0) ? cfg->max_iter : 50;
#if CCAL_REAL_IS_FLOAT
    ftol = CCAL_R(1e-6);
    xtol = CCAL_R(1e-6);
#else
    ftol = CCAL_R(1e-12);
    xtol = CCAL_R(1e-12);
#endif
    lambda = CCAL_R(1e-3);
    if (cfg != NULL) {
        ftol = cfg->ftol > CCAL_R(0) ? cfg->ftol : ftol;
        xtol = cfg->xtol > CCAL_R(0) ? cfg->xtol : xtol;
        lambda = cfg->lambda0 > CCAL_R(0) ? cfg->lambda0 : lambda;
    }
    s = eval_(ws->N, ws->g, &cost, &ssq, &ws->prep, cam, X, uv, w, n, idx, nf);
    if (s != CCAL_OK) {
        return finish_(res, s == CCAL_E_DIVERGED ? CCAL_E_INVALID : s);
    }
    res->cost0 = cost;
    res->cost = cost;
    res->rms_px = ccal_sqrt_(ssq / (ccal_real)(2 * n));
    /* rank-deficient problems give a status, not a number (eq 8 undefined) */
    if (2 * n < nf) {
        res->rank = 2 * n;
        return finish_(res, CCAL_E_DEGENERATE);
    }
    symmetrise_(ws->N, nf);
    rank = rank_(ws->N, ws->A, ws->piv, nf);
    res->rank = rank;
    if (rank < nf) {
        return finish_(res, CCAL_E_DEGENERATE);
    }
    /* a cost at the rounding level of the observations is an exact fit */
    for (k = 0; k < 2 * n; k++) {
        ccal_real a = ccal_fabs_(uv[k]);
        uvmax = a > uvmax ? a : uvmax;
    }
    floor_cost = CCAL_R(8) * CCAL_EPS_ * (uvmax + CCAL_R(1));
    floor_cost = (ccal_real)(2 * n) * floor_cost * floor_cost;
    ccal_cam_get_(x, cam);
    s = CCAL_E_NOT_CONVERGED;
    for (it = 0; it < max_iter; it++) {
        int accepted = 0;
        ccal_status se;
        /* (N + lambda diag N) dx = -g, solved with Jacobi scaling
         * D = diag(N)^-1/2 so that parameters of any units (px, rad, mm)
         * meet the Cholesky's relative pivot test on equal terms */
        for (k = 0; k < nf; k++) {
            int l;
            ccal_real dk = CCAL_R(1) / ccal_sqrt_(ws->N[nf * k + k]);
            ws->xt[k] = dk; /* scratch: the scale */
            for (l = 0; l < nf; l++) {
                ws->A[nf * k + l] = ws->N[nf * k + l] * dk / ccal_sqrt_(ws->N[nf * l + l]);
            }
            ws->A[nf * k + k] += lambda;
            ws->dx[k] = -ws->g[k] * dk;
        }
        res->iterations = it + 1;
        if (ccal_chol_(ws->A, nf, NULL) == CCAL_OK && ccal_chol_solve_(ws->A, nf, ws->dx) == CCAL_OK) {
            for (k = 0; k < nf; k++) {
                ws->dx[k] *= ws->xt[k];
            }
            memcpy(xt, x, sizeof x);
            for (k = 0; k < nf; k++) {
                xt[idx[k]] += ws->dx[k];
            }
            ws->trial = *cam;
            ccal_cam_set_(&ws->trial, xt);
            se = eval_(NULL, NULL, &ct, &st, &ws->prep, &ws->trial, X, uv, w, n, idx, nf);
            accepted = (se == CCAL_OK && ct < cost);
        }
        if (accepted) {
            int small = 1;
            ccal_real decrease = cost - ct;
            for (k = 0; k < nf; k++) {
                ccal_real xa = ccal_fabs_(xt[idx[k]]);
                if (!(ccal_fabs_(ws->dx[k]) <= xtol * (xa + xtol))) {
                    small = 0;
                }
            }
            memcpy(x, xt, sizeof x);
            *cam = ws->trial;
            cost = ct;
            lambda = (lambda > CCAL_R(1e-12)) ? lambda / CCAL_R(10) : lambda;
            se = eval_(ws->N, ws->g, &cost, &ssq, &ws->prep, cam, X, uv, w, n, idx, nf);
            if (se != CCAL_OK) {
                s = CCAL_E_DIVERGED;
                break;
            }
            symmetrise_(ws->N, nf);
            if (cost <= floor_cost || decrease <= ftol * (cost + decrease) || small) {
                s = CCAL_OK;
                break;
            }
        } else {
            lambda *= CCAL_R(10);
            if (lambda > CCAL_R(1e12)) {
                /* no step lowers the cost: stationary, or stuck */
                ccal_real gmax = CCAL_R(0);
#if CCAL_REAL_IS_FLOAT
                const ccal_real gtol = CCAL_R(1e-3);
#else
                const ccal_real gtol = CCAL_R(1e-6);
#endif
                for (k = 0; k < nf; k++) {
                    ccal_real gs = ccal_fabs_(ws->g[k]) /
                                   ccal_sqrt_(ws->N[nf * k + k] * (cost > CCAL_R(0) ? cost : CCAL_R(1)));
                    gmax = gs > gmax ? gs : gmax;
                }
                s = (gmax <= gtol || cost <= floor_cost) ? CCAL_OK : CCAL_E_DIVERGED;
                break;
            }
        }
    }
    res->cost = cost;
    res->rms_px = ccal_sqrt_(ssq / (ccal_real)(2 * n));
    if (resid != NULL) {
        int i;
        if (ccal_camera_prepare(&ws->prep, cam) == CCAL_OK) {
            for (i = 0; i < n; i++) {
                ccal_real p[2];
                if (ccal_camera_project_prepared(&ws->prep, X + 3 * i, p, NULL, NULL, NULL) == CCAL_OK) {
                    resid[2 * i] = p[0] - uv[2 * i];
                    resid[2 * i + 1] = p[1] - uv[2 * i + 1];
                }
            }
        }
    }
    return finish_(res, s);
}

ccal_status ccal_refine_covariance(ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM],
                                   ccal_real *scale, ccal_refine_ws *ws, const ccal_camera *cam,
                                   const ccal_real *X, const ccal_real *uv, const ccal_real *w,
                                   int n, unsigned free_mask, ccal_cov_mode mode)
{
    int idx[NP_], nf, k, l;
    ccal_real cost, ssq, s2 = CCAL_R(1);
    ccal_real *inv = ws->C;
    CCAL_CHECK_(cov != NULL && ws != NULL && cam != NULL && X != NULL && uv != NULL && n >= 1);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    CCAL_CHECK_(weights_ok_(w, n) && (mode == CCAL_COV_GIVEN || mode == CCAL_COV_ESTIMATED));
    nf = ccal_mask_indices_(idx, free_mask);
    CCAL_CHECK_(nf > 0);
    CCAL_TRY_(eval_(ws->N, ws->g, &cost, &ssq, &ws->prep, cam, X, uv, w, n, idx, nf));
    if (mode == CCAL_COV_ESTIMATED) {
        if (2 * n <= nf) {
            return CCAL_E_DEGENERATE;
        }
        s2 = cost / (ccal_real)(2 * n - nf);
    }
    CCAL_TRY_(ccal_spd_inverse_(inv, ws->A, ws->N, nf, NULL));
    memset(cov, 0, sizeof(ccal_real) * NP_ * NP_);
    for (k = 0; k < nf; k++) {
        for (l = 0; l < nf; l++) {
            cov[NP_ * idx[k] + idx[l]] = s2 * inv[nf * k + l];
        }
    }
    if (scale != NULL) {
        *scale = s2;
    }
    return CCAL_OK;
}

ccal_status ccal_camera_centre_cov(ccal_real covT[9], const ccal_camera *cam,
                                   const ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM])
{
    /* T = -R^T t: dT/dt = -R^T, dT/dr_k = -(dR/dr_k)^T t */
    ccal_real R[9], dR[27], J[3 * 6];
    int i, j, k, l;
    CCAL_CHECK_(covT != NULL && cam != NULL && cov != NULL);
    CCAL_CHECK_(ccal_finite_n_(cov, NP_ * NP_) && ccal_finite_n_(cam->r, 3) &&
                ccal_finite_n_(cam->t, 3));
    CCAL_TRY_(ccal_rodrigues(R, dR, cam->r));
    for (i = 0; i < 3; i++) {
        for (k = 0; k < 3; k++) {
            ccal_real s = CCAL_R(0);
            for (j = 0; j < 3; j++) {
                s += dR[9 * k + 3 * j + i] * cam->t[j];
            }
            J[6 * i + k] = -s;
            J[6 * i + 3 + k] = -R[3 * k + i];
        }
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            ccal_real s = CCAL_R(0);
            for (k = 0; k < 6; k++) {
                for (l = 0; l < 6; l++) {
                    s += J[6 * i + k] * cov[NP_ * (4 + k) + (4 + l)] * J[6 * j + l];
                }
            }
            covT[3 * i + j] = s;
        }
    }
    return CCAL_OK;
}
