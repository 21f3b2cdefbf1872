/* SPDX-License-Identifier: MIT */
/* Levenberg-Marquardt refinement of one camera and its covariance
 * (Nomura 2005 eq 7, 8); see ccal/refine.h. */
#include <string.h>

#include "ccal/refine.h"
#include "ccal/stats.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"
#include "ccal_refine_internal.h"
#include "ccal_camera_internal.h"

#define NP_ CCAL_REFINE_NPARAM

int ccal_lm_cfg_ok_(const ccal_refine_cfg *cfg)
{
    return cfg == NULL || (cfg->max_iter >= 0 && isfinite(cfg->ftol) && cfg->ftol >= CCAL_R(0) &&
                           isfinite(cfg->xtol) && cfg->xtol >= CCAL_R(0) && isfinite(cfg->lambda0) &&
                           cfg->lambda0 >= CCAL_R(0) && isfinite(cfg->sigma_px) &&
                           cfg->sigma_px >= CCAL_R(0) && cfg->loss >= CCAL_LOSS_L2 &&
                           cfg->loss <= CCAL_LOSS_CAUCHY && isfinite(cfg->loss_scale) &&
                           cfg->loss_scale >= CCAL_R(0));
}

void ccal_lm_settings_(const ccal_refine_cfg *cfg, int def_iter, ccal_real def_ftol,
                       ccal_real def_xtol, int *max_iter, ccal_real *ftol, ccal_real *xtol,
                       ccal_real *lambda)
{
    *max_iter = (cfg != NULL && cfg->max_iter > 0) ? cfg->max_iter : def_iter;
    *ftol = (cfg != NULL && cfg->ftol > CCAL_R(0)) ? cfg->ftol : def_ftol;
    *xtol = (cfg != NULL && cfg->xtol > CCAL_R(0)) ? cfg->xtol : def_xtol;
    *lambda = (cfg != NULL && cfg->lambda0 > CCAL_R(0)) ? cfg->lambda0 : CCAL_R(1e-3);
}

ccal_real ccal_floor_cost_(ccal_real uvmax, int n)
{
    ccal_real f = CCAL_R(8) * CCAL_EPS_ * (uvmax + CCAL_R(1));
    return (ccal_real)(2 * n) * f * f;
}

int ccal_mask_indices_(int idx[CCAL_REFINE_NPARAM], unsigned mask)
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

void ccal_cam_get_(ccal_real x[CCAL_REFINE_NPARAM], const ccal_camera *c)
{
    x[0] = c->cu; x[1] = c->cv; x[2] = c->f; x[3] = c->p;
    x[4] = c->r[0]; x[5] = c->r[1]; x[6] = c->r[2];
    x[7] = c->t[0]; x[8] = c->t[1]; x[9] = c->t[2];
    memcpy(x + CCAL_CAM_NPARAM, c->lens.k, sizeof c->lens.k);
}

void ccal_cam_set_(ccal_camera *c, const ccal_real x[CCAL_REFINE_NPARAM])
{
    c->cu = x[0]; c->cv = x[1]; c->f = x[2]; c->p = x[3];
    c->r[0] = x[4]; c->r[1] = x[5]; c->r[2] = x[6];
    c->t[0] = x[7]; c->t[1] = x[8]; c->t[2] = x[9];
    memcpy(c->lens.k, x + CCAL_CAM_NPARAM, sizeof c->lens.k);
}

/* the mask's lens bits name coefficients the camera's lens has */
static int lens_bits_ok_(unsigned mask, const ccal_camera *cam)
{
    const int nk = ccal_lens_ncoef(cam->lens.model);
    return nk >= 0 && (mask >> (CCAL_CAM_NPARAM + nk)) == 0u;
}

/* N += A0^T A0 + A1^T A1 (upper triangle), g += A0^T e0 + A1^T e1 for 6
 * parameters, written out so that no loop overhead remains. */
static void accum6_(ccal_real *N, ccal_real *g, const ccal_real *A0, const ccal_real *A1,
                    ccal_real e0, ccal_real e1)
{
    const ccal_real a0 = A0[0], b0 = A1[0];
    const ccal_real a1 = A0[1], b1 = A1[1];
    const ccal_real a2 = A0[2], b2 = A1[2];
    const ccal_real a3 = A0[3], b3 = A1[3];
    const ccal_real a4 = A0[4], b4 = A1[4];
    const ccal_real a5 = A0[5], b5 = A1[5];
    N[0] += a0 * a0 + b0 * b0;
    N[1] += a0 * a1 + b0 * b1;
    N[2] += a0 * a2 + b0 * b2;
    N[3] += a0 * a3 + b0 * b3;
    N[4] += a0 * a4 + b0 * b4;
    N[5] += a0 * a5 + b0 * b5;
    N[7] += a1 * a1 + b1 * b1;
    N[8] += a1 * a2 + b1 * b2;
    N[9] += a1 * a3 + b1 * b3;
    N[10] += a1 * a4 + b1 * b4;
    N[11] += a1 * a5 + b1 * b5;
    N[14] += a2 * a2 + b2 * b2;
    N[15] += a2 * a3 + b2 * b3;
    N[16] += a2 * a4 + b2 * b4;
    N[17] += a2 * a5 + b2 * b5;
    N[21] += a3 * a3 + b3 * b3;
    N[22] += a3 * a4 + b3 * b4;
    N[23] += a3 * a5 + b3 * b5;
    N[28] += a4 * a4 + b4 * b4;
    N[29] += a4 * a5 + b4 * b5;
    N[35] += a5 * a5 + b5 * b5;
    g[0] += a0 * e0 + b0 * e1;
    g[1] += a1 * e0 + b1 * e1;
    g[2] += a2 * e0 + b2 * e1;
    g[3] += a3 * e0 + b3 * e1;
    g[4] += a4 * e0 + b4 * e1;
    g[5] += a5 * e0 + b5 * e1;
}

/* N += A0^T A0 + A1^T A1 (upper triangle), g += A0^T e0 + A1^T e1 for 7
 * parameters, written out so that no loop overhead remains. */
static void accum7_(ccal_real *N, ccal_real *g, const ccal_real *A0, const ccal_real *A1,
                    ccal_real e0, ccal_real e1)
{
    const ccal_real a0 = A0[0], b0 = A1[0];
    const ccal_real a1 = A0[1], b1 = A1[1];
    const ccal_real a2 = A0[2], b2 = A1[2];
    const ccal_real a3 = A0[3], b3 = A1[3];
    const ccal_real a4 = A0[4], b4 = A1[4];
    const ccal_real a5 = A0[5], b5 = A1[5];
    const ccal_real a6 = A0[6], b6 = A1[6];
    N[0] += a0 * a0 + b0 * b0;
    N[1] += a0 * a1 + b0 * b1;
    N[2] += a0 * a2 + b0 * b2;
    N[3] += a0 * a3 + b0 * b3;
    N[4] += a0 * a4 + b0 * b4;
    N[5] += a0 * a5 + b0 * b5;
    N[6] += a0 * a6 + b0 * b6;
    N[8] += a1 * a1 + b1 * b1;
    N[9] += a1 * a2 + b1 * b2;
    N[10] += a1 * a3 + b1 * b3;
    N[11] += a1 * a4 + b1 * b4;
    N[12] += a1 * a5 + b1 * b5;
    N[13] += a1 * a6 + b1 * b6;
    N[16] += a2 * a2 + b2 * b2;
    N[17] += a2 * a3 + b2 * b3;
    N[18] += a2 * a4 + b2 * b4;
    N[19] += a2 * a5 + b2 * b5;
    N[20] += a2 * a6 + b2 * b6;
    N[24] += a3 * a3 + b3 * b3;
    N[25] += a3 * a4 + b3 * b4;
    N[26] += a3 * a5 + b3 * b5;
    N[27] += a3 * a6 + b3 * b6;
    N[32] += a4 * a4 + b4 * b4;
    N[33] += a4 * a5 + b4 * b5;
    N[34] += a4 * a6 + b4 * b6;
    N[40] += a5 * a5 + b5 * b5;
    N[41] += a5 * a6 + b5 * b6;
    N[48] += a6 * a6 + b6 * b6;
    g[0] += a0 * e0 + b0 * e1;
    g[1] += a1 * e0 + b1 * e1;
    g[2] += a2 * e0 + b2 * e1;
    g[3] += a3 * e0 + b3 * e1;
    g[4] += a4 * e0 + b4 * e1;
    g[5] += a5 * e0 + b5 * e1;
    g[6] += a6 * e0 + b6 * e1;
}

/* N += A0^T A0 + A1^T A1 (upper triangle), g += A0^T e0 + A1^T e1 for 10
 * parameters, written out so that no loop overhead remains. */
static void accum10_(ccal_real *N, ccal_real *g, const ccal_real *A0, const ccal_real *A1,
                     ccal_real e0, ccal_real e1)
{
    const ccal_real a0 = A0[0], b0 = A1[0];
    const ccal_real a1 = A0[1], b1 = A1[1];
    const ccal_real a2 = A0[2], b2 = A1[2];
    const ccal_real a3 = A0[3], b3 = A1[3];
    const ccal_real a4 = A0[4], b4 = A1[4];
    const ccal_real a5 = A0[5], b5 = A1[5];
    const ccal_real a6 = A0[6], b6 = A1[6];
    const ccal_real a7 = A0[7], b7 = A1[7];
    const ccal_real a8 = A0[8], b8 = A1[8];
    const ccal_real a9 = A0[9], b9 = A1[9];
    N[0] += a0 * a0 + b0 * b0;
    N[1] += a0 * a1 + b0 * b1;
    N[2] += a0 * a2 + b0 * b2;
    N[3] += a0 * a3 + b0 * b3;
    N[4] += a0 * a4 + b0 * b4;
    N[5] += a0 * a5 + b0 * b5;
    N[6] += a0 * a6 + b0 * b6;
    N[7] += a0 * a7 + b0 * b7;
    N[8] += a0 * a8 + b0 * b8;
    N[9] += a0 * a9 + b0 * b9;
    N[11] += a1 * a1 + b1 * b1;
    N[12] += a1 * a2 + b1 * b2;
    N[13] += a1 * a3 + b1 * b3;
    N[14] += a1 * a4 + b1 * b4;
    N[15] += a1 * a5 + b1 * b5;
    N[16] += a1 * a6 + b1 * b6;
    N[17] += a1 * a7 + b1 * b7;
    N[18] += a1 * a8 + b1 * b8;
    N[19] += a1 * a9 + b1 * b9;
    N[22] += a2 * a2 + b2 * b2;
    N[23] += a2 * a3 + b2 * b3;
    N[24] += a2 * a4 + b2 * b4;
    N[25] += a2 * a5 + b2 * b5;
    N[26] += a2 * a6 + b2 * b6;
    N[27] += a2 * a7 + b2 * b7;
    N[28] += a2 * a8 + b2 * b8;
    N[29] += a2 * a9 + b2 * b9;
    N[33] += a3 * a3 + b3 * b3;
    N[34] += a3 * a4 + b3 * b4;
    N[35] += a3 * a5 + b3 * b5;
    N[36] += a3 * a6 + b3 * b6;
    N[37] += a3 * a7 + b3 * b7;
    N[38] += a3 * a8 + b3 * b8;
    N[39] += a3 * a9 + b3 * b9;
    N[44] += a4 * a4 + b4 * b4;
    N[45] += a4 * a5 + b4 * b5;
    N[46] += a4 * a6 + b4 * b6;
    N[47] += a4 * a7 + b4 * b7;
    N[48] += a4 * a8 + b4 * b8;
    N[49] += a4 * a9 + b4 * b9;
    N[55] += a5 * a5 + b5 * b5;
    N[56] += a5 * a6 + b5 * b6;
    N[57] += a5 * a7 + b5 * b7;
    N[58] += a5 * a8 + b5 * b8;
    N[59] += a5 * a9 + b5 * b9;
    N[66] += a6 * a6 + b6 * b6;
    N[67] += a6 * a7 + b6 * b7;
    N[68] += a6 * a8 + b6 * b8;
    N[69] += a6 * a9 + b6 * b9;
    N[77] += a7 * a7 + b7 * b7;
    N[78] += a7 * a8 + b7 * b8;
    N[79] += a7 * a9 + b7 * b9;
    N[88] += a8 * a8 + b8 * b8;
    N[89] += a8 * a9 + b8 * b9;
    N[99] += a9 * a9 + b9 * b9;
    g[0] += a0 * e0 + b0 * e1;
    g[1] += a1 * e0 + b1 * e1;
    g[2] += a2 * e0 + b2 * e1;
    g[3] += a3 * e0 + b3 * e1;
    g[4] += a4 * e0 + b4 * e1;
    g[5] += a5 * e0 + b5 * e1;
    g[6] += a6 * e0 + b6 * e1;
    g[7] += a7 * e0 + b7 * e1;
    g[8] += a8 * e0 + b8 * e1;
    g[9] += a9 * e0 + b9 * e1;
}

/* N += J^T J (upper triangle), g += J^T e for n_ free parameters with the
 * Jacobian rows A0 (u) and A1 (v) */
#define ACCUM_(n_, A0, A1)                                                                         \
    for (k = 0; k < (n_); k++) {                                                                   \
        const ccal_real a0 = (A0)[k], a1 = (A1)[k];                                                \
        ccal_real *Nk = N + (n_) * k;                                                              \
        for (l = k; l < (n_); l++) {                                                               \
            Nk[l] += a0 * (A0)[l] + a1 * (A1)[l];                                                  \
        }                                                                                          \
        g[k] += a0 * e0 + a1 * e1;                                                                 \
    }

static CCAL_INLINE_ALWAYS_ ccal_status accum_(ccal_real *N, ccal_real *g, ccal_real *cost, ccal_real *ssq,
                                 const ccal_camera_prep *prep, const ccal_real X[3],
                                 const ccal_real *uv, const ccal_real *w, const int *idx, int nf,
                                 int local_rot, int with_lens)
{
    ccal_real p[2], F0[NP_], F1[NP_], J0[NP_], J1[NP_], e0 = CCAL_R(0), e1 = CCAL_R(0);
    int k, l;
    ccal_status s;
    /* with a lens its coefficients' columns follow the camera's ten (a
     * pinhole leaves them alone) */
    s = ccal_camera_jack_(prep, X, p, N ? F0 : NULL, N ? F1 : NULL, N ? F0 + CCAL_CAM_NPARAM : NULL,
                          N ? F1 + CCAL_CAM_NPARAM : NULL, local_rot, with_lens);
    if (s != CCAL_OK) {
        return s;
    }
    if (uv != NULL) {
        e0 = p[0] - uv[0];
        e1 = p[1] - uv[1];
    }
    *ssq += e0 * e0 + e1 * e1;
    if (w == NULL) {
        *cost += e0 * e0 + e1 * e1;
        if (N == NULL) {
            return CCAL_OK;
        }
        /* the common sizes with a constant bound, so the compiler unrolls;
         * contiguous free parameters need no gather */
        if (nf == 6 && idx[0] == 4) { /* pose */
            accum6_(N, g, F0 + 4, F1 + 4, e0, e1);
        } else if (nf == 10 && idx[9] == 9) { /* the camera's ten */
            accum10_(N, g, F0, F1, e0, e1);
        } else {
            for (k = 0; k < nf; k++) {
                J0[k] = F0[idx[k]];
                J1[k] = F1[idx[k]];
            }
            if (nf == 7) {
                accum7_(N, g, J0, J1, e0, e1);
            } else {
                ACCUM_(nf, J0, J1);
            }
        }
    } else {
        /* W = [a b; b c]: J^T W J and J^T W e */
        const ccal_real a = w[0], b = w[1], c = w[2];
        const ccal_real we0 = a * e0 + b * e1, we1 = b * e0 + c * e1;
        *cost += e0 * we0 + e1 * we1;
        if (N == NULL) {
            return CCAL_OK;
        }
        for (k = 0; k < nf; k++) {
            J0[k] = F0[idx[k]];
            J1[k] = F1[idx[k]];
        }
        for (k = 0; k < nf; k++) {
            const ccal_real r0 = a * J0[k] + b * J1[k], r1 = b * J0[k] + c * J1[k];
            ccal_real *Nk = N + nf * k;
            for (l = k; l < nf; l++) {
                Nk[l] += r0 * J0[l] + r1 * J1[l];
            }
            g[k] += J0[k] * we0 + J1[k] * we1;
        }
    }
    return CCAL_OK;
}

/* accum_ specialised: the pinhole's copy has no lens code in its way */
static CCAL_NOINLINE_ ccal_status accum_pin_(ccal_real *N, ccal_real *g, ccal_real *cost,
                                             ccal_real *ssq, const ccal_camera_prep *prep,
                                             const ccal_real X[3], const ccal_real *uv,
                                             const ccal_real *w, const int *idx, int nf,
                                             int local_rot)
{
    return accum_(N, g, cost, ssq, prep, X, uv, w, idx, nf, local_rot, 0);
}

static CCAL_NOINLINE_ ccal_status accum_lens_(ccal_real *N, ccal_real *g, ccal_real *cost,
                                              ccal_real *ssq, const ccal_camera_prep *prep,
                                              const ccal_real X[3], const ccal_real *uv,
                                              const ccal_real *w, const int *idx, int nf,
                                              int local_rot)
{
    return accum_(N, g, cost, ssq, prep, X, uv, w, idx, nf, local_rot, 1);
}

ccal_status ccal_refine_accum_(ccal_real *N, ccal_real *g, ccal_real *cost, ccal_real *ssq,
                               const ccal_camera_prep *prep, const ccal_real X[3],
                               const ccal_real *uv, const ccal_real *w, const int *idx, int nf,
                               int local_rot)
{
    return prep->cam.lens.model == CCAL_LENS_NONE
               ? accum_pin_(N, g, cost, ssq, prep, X, uv, w, idx, nf, local_rot)
               : accum_lens_(N, g, cost, ssq, prep, X, uv, w, idx, nf, local_rot);
}

/* The pose-only, unweighted, local-rotation case fused (the hot path of
 * re-localising a calibrated camera): projection, the 2x6 Jacobian with its
 * known zeros (u does not depend on t_y, v not on t_x), and the upper
 * triangle of J^T J and J^T e, with no intermediate arrays. */
static ccal_status accum_pose_(ccal_real *N, ccal_real *g, ccal_real *cost,
                               const ccal_camera_prep *prep, const ccal_real X[3],
                               const ccal_real uv[2])
{
    const ccal_camera *c = &prep->cam;
    const ccal_real *R = prep->R;
    const ccal_real y0 = R[0] * X[0] + R[1] * X[1] + R[2] * X[2];
    const ccal_real y1 = R[3] * X[0] + R[4] * X[1] + R[5] * X[2];
    const ccal_real y2 = R[6] * X[0] + R[7] * X[1] + R[8] * X[2];
    const ccal_real z = y2 + c->t[2];
    ccal_real iz, xn, yn, e0, e1, fz, fpz, a0, a1, a2, a3, a5, b0, b1, b2, b4, b5;
    if (!(z > CCAL_R(0))) {
        return CCAL_E_BEHIND;
    }
    iz = CCAL_R(1) / z;
    xn = (y0 + c->t[0]) * iz;
    yn = (y1 + c->t[1]) * iz;
    e0 = c->cu + c->f * xn - uv[0];
    e1 = c->cv + c->f * c->p * yn - uv[1];
    *cost += e0 * e0 + e1 * e1;
    fz = c->f * iz;
    fpz = fz * c->p;
    /* u row [a0 a1 a2 a3 0 a5], v row [b0 b1 b2 0 b4 b5] (ccal_camera_jac_) */
    a0 = -fz * xn * y1;
    a1 = fz * (y2 + xn * y0);
    a2 = -fz * y1;
    a3 = fz;
    a5 = -fz * xn;
    b0 = -fpz * (y2 + yn * y1);
    b1 = fpz * yn * y0;
    b2 = fpz * y0;
    b4 = fpz;
    b5 = -fpz * yn;
    N[0] += a0 * a0 + b0 * b0;
    N[1] += a0 * a1 + b0 * b1;
    N[2] += a0 * a2 + b0 * b2;
    N[3] += a0 * a3;
    N[4] += b0 * b4;
    N[5] += a0 * a5 + b0 * b5;
    N[7] += a1 * a1 + b1 * b1;
    N[8] += a1 * a2 + b1 * b2;
    N[9] += a1 * a3;
    N[10] += b1 * b4;
    N[11] += a1 * a5 + b1 * b5;
    N[14] += a2 * a2 + b2 * b2;
    N[15] += a2 * a3;
    N[16] += b2 * b4;
    N[17] += a2 * a5 + b2 * b5;
    N[21] += a3 * a3;
    N[23] += a3 * a5;
    N[28] += b4 * b4;
    N[29] += b4 * b5;
    N[35] += a5 * a5 + b5 * b5;
    g[0] += a0 * e0 + b0 * e1;
    g[1] += a1 * e0 + b1 * e1;
    g[2] += a2 * e0 + b2 * e1;
    g[3] += a3 * e0;
    g[4] += b4 * e1;
    g[5] += a5 * e0 + b5 * e1;
    return CCAL_OK;
}

/* The robust loss of an evaluation: rho and rho' of s = q / sigma^2 */
typedef struct loss_ {
    int kind;     /* ccal_loss */
    ccal_real c2; /* c^2 */
    ccal_real s2; /* sigma^2 */
} loss_;

/* sigma^2 rho(q / sigma^2) into *rho, rho' into *drho */
static void rho_(const loss_ *L, ccal_real q, ccal_real *rho, ccal_real *drho)
{
    const ccal_real t = q / L->s2;
    if (L->kind == CCAL_LOSS_HUBER) {
        if (t <= L->c2) {
            *rho = q;
            *drho = CCAL_R(1);
        } else {
            const ccal_real c = ccal_sqrt_(L->c2), rt = ccal_sqrt_(t);
            *rho = L->s2 * (CCAL_R(2) * c * rt - L->c2);
            *drho = c / rt;
        }
    } else { /* Cauchy */
        const ccal_real a = CCAL_R(1) + t / L->c2;
        *rho = L->s2 * L->c2 * ccal_log_(a);
        *drho = CCAL_R(1) / a;
    }
}

/* Cost (and, with N, normal equations) of the camera over all points;
 * local_rot: rotation columns for a left perturbation (see ccal_camera_jac_).
 * *qsum: the plain sum of e^T W e (the cost itself without a robust loss). */
static ccal_status eval_(ccal_real *N, ccal_real *g, ccal_real *cost, ccal_real *ssq,
                         ccal_real *qsum, ccal_camera_prep *prep, const ccal_camera *cam,
                         const ccal_real *X, const ccal_real *uv, const ccal_real *w, int n,
                         const int *idx, int nf, int local_rot, const loss_ *L)
{
    int i;
    CCAL_TRY_(ccal_camera_prepare_(prep, cam, N != NULL && !local_rot));
    *cost = CCAL_R(0);
    *ssq = CCAL_R(0);
    *qsum = CCAL_R(0);
    if (N != NULL) {
        memset(N, 0, sizeof(ccal_real) * (size_t)(nf * nf));
        memset(g, 0, sizeof(ccal_real) * (size_t)nf);
    }
    if (L->kind != CCAL_LOSS_L2) {
        /* IRLS: each point's q first, then its normal equations with W
         * scaled by rho'(q / sigma^2) */
        for (i = 0; i < n; i++) {
            const ccal_real *wi = w ? w + 3 * i : NULL;
            ccal_real q = CCAL_R(0), sq = CCAL_R(0), rho, drho, wr[3], dummy = CCAL_R(0), gd[NP_];
            /* the cost only (N NULL; gd is not written) */
            CCAL_TRY_(ccal_refine_accum_(NULL, gd, &q, &sq, prep, X + 3 * i, uv + 2 * i, wi, idx,
                                         nf, local_rot));
            rho_(L, q, &rho, &drho);
            *cost += rho;
            *ssq += sq;
            *qsum += q;
            if (N != NULL) {
                wr[0] = drho * (wi ? wi[0] : CCAL_R(1));
                wr[1] = drho * (wi ? wi[1] : CCAL_R(0));
                wr[2] = drho * (wi ? wi[2] : CCAL_R(1));
                sq = CCAL_R(0);
                CCAL_TRY_(ccal_refine_accum_(N, g, &dummy, &sq, prep, X + 3 * i, uv + 2 * i, wr, idx,
                                             nf, local_rot));
            }
        }
    } else if (N != NULL && local_rot && w == NULL && nf == 6 && idx[0] == 4 &&
               cam->lens.model == CCAL_LENS_NONE) { /* the fused path is the pinhole's */
        for (i = 0; i < n; i++) {
            CCAL_TRY_(accum_pose_(N, g, cost, prep, X + 3 * i, uv + 2 * i));
        }
        *ssq = *cost; /* unweighted */
        *qsum = *cost;
    } else {
        /* the pinhole's loop without any lens code in its way */
        const int with_lens = cam->lens.model != CCAL_LENS_NONE;
        for (i = 0; i < n; i++) {
            CCAL_TRY_(with_lens ? accum_lens_(N, g, cost, ssq, prep, X + 3 * i, uv + 2 * i,
                                              w ? w + 3 * i : NULL, idx, nf, local_rot)
                                : accum_pin_(N, g, cost, ssq, prep, X + 3 * i, uv + 2 * i,
                                             w ? w + 3 * i : NULL, idx, nf, local_rot));
        }
        *qsum = *cost;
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
    ccal_real d[NP_];
    int k, l, r = 0;
    for (k = 0; k < nf; k++) {
        if (!(N[nf * k + k] > CCAL_R(0))) {
            return 0; /* a parameter the data do not touch */
        }
        d[k] = CCAL_R(1) / ccal_sqrt_(N[nf * k + k]);
    }
    for (k = 0; k < nf; k++) {
        for (l = 0; l < nf; l++) {
            A[nf * k + l] = N[nf * k + l] * d[k] * d[l];
        }
    }
    /* full rank when the unpivoted Cholesky's pivots all clear the rank
     * tolerance; otherwise the pivoted LDL^T counts the rank */
    if (ccal_chol_core_(A, nf, ccal_rank_tol_(nf), NULL, NULL, NULL)) {
        return nf;
    }
    for (k = 0; k < nf; k++) {
        for (l = 0; l < nf; l++) {
            A[nf * k + l] = N[nf * k + l] * d[k] * d[l];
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

int ccal_weights_ok_(const ccal_real *w, int n)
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

/* The trial camera x + dx; with local_rot the rotation block of dx is a
 * left perturbation: R <- exp([d]x) R. */
static ccal_status step_(ccal_refine_ws *ws, const ccal_camera *cam, int nf, const int *idx,
                         int local_rot)
{
    ccal_camera *trial = &ws->trial;
    const ccal_real *dx = ws->dx;
    ccal_real *x = ws->xc;
    int k;
    ccal_cam_get_(x, cam);
    for (k = 0; k < nf; k++) {
        if (!(local_rot && idx[k] >= 4 && idx[k] <= 6)) {
            x[idx[k]] += dx[k];
        }
    }
    ccal_cam_set_(trial, x); /* the parameters, lens coefficients included */
    trial->lens.model = cam->lens.model;
    trial->width = cam->width;
    trial->height = cam->height;
    if (local_rot) {
        ccal_real d[3], *E = ws->A, *Rn = ws->A + 9; /* A is free here */
        for (k = 0; k < nf; k++) {
            if (idx[k] >= 4 && idx[k] <= 6) {
                d[idx[k] - 4] = dx[k];
            }
        }
        CCAL_TRY_(ccal_rodrigues(E, NULL, d));
        ccal_m3_mul_(Rn, E, ws->R);
        CCAL_TRY_(ccal_rodrigues_inv(trial->r, Rn));
    }
    return CCAL_OK;
}

/* Solves (N + lambda diag N) dx = -g with Jacobi scaling D = diag(N)^-1/2
 * (so that parameters of any units -- px, rad, mm -- meet the pivot test on
 * equal terms): (D N D + lambda I) y = -D g, dx = D y, by an in-place
 * Cholesky of the nf <= CCAL_REFINE_NPARAM system. Returns 0 when a pivot is not positive. */
static int solve_damped_(ccal_refine_ws *ws, int nf, ccal_real lambda)
{
    ccal_real *A = ws->A, *d = ws->xt, *y = ws->dx;
    int i, j, k;
    for (k = 0; k < nf; k++) {
        d[k] = CCAL_R(1) / ccal_sqrt_(ws->N[nf * k + k]);
    }
    for (i = 0; i < nf; i++) {
        for (j = 0; j <= i; j++) {
            A[nf * i + j] = ws->N[nf * j + i] * d[i] * d[j]; /* upper triangle of N */
        }
        A[nf * i + i] = CCAL_R(1) + lambda;
        y[i] = -ws->g[i] * d[i];
    }
    if (!ccal_chol_core_(A, nf, CCAL_EPS_ * (CCAL_R(1) + lambda), NULL, NULL, NULL)) {
        return 0;
    }
    for (i = 0; i < nf; i++) { /* L z = y */
        ccal_real s = y[i];
        for (k = 0; k < i; k++) {
            s -= A[nf * i + k] * y[k];
        }
        y[i] = s / A[nf * i + i];
    }
    for (i = nf - 1; i >= 0; i--) { /* L^T y = z */
        ccal_real s = y[i];
        for (k = i + 1; k < nf; k++) {
            s -= A[nf * k + i] * y[k];
        }
        y[i] = s / A[nf * i + i];
    }
    for (k = 0; k < nf; k++) {
        y[k] *= d[k];
    }
    return 1;
}

/* 1 when the undamped Gauss-Newton decrease g^T N^-1 g is no more than
 * residuals of rounding size produce: nf ulp^2, ulp^2 = floor_cost / 2n
 * (the step N^-1 g then lies within the rounding noise's own covariance
 * ulp^2 N^-1), or than the cost's own rounding, 2 ulp sum |e_k| <=
 * 2 sqrt(floor_cost cost). Near such a point no step's decrease can be
 * told from the cost's rounding, whatever the residual, so the iteration
 * stops there
 * (data a little inconsistent, e.g. pixels undistorted in float, leave the
 * cost above floor_cost and the gradient test blind). Overwrites ws->dx. */
static int gn_at_rounding_(ccal_refine_ws *ws, int nf, int n, ccal_real floor_cost, ccal_real cost)
{
    ccal_real dec = CCAL_R(0);
    int k;
    if (!solve_damped_(ws, nf, CCAL_R(0))) {
        return 0;
    }
    for (k = 0; k < nf; k++) {
        dec -= ws->dx[k] * ws->g[k];
    }
    /* plus the cost's own rounding, sum 2 |e_k| ulp <= 2 sqrt(floor_cost cost) */
    return dec <= (ccal_real)nf * floor_cost / (ccal_real)(2 * n) +
                      CCAL_R(2) * ccal_sqrt_(floor_cost * cost);
}

/* Largest gradient component scaled by its curvature and the cost,
 * |g_k| / sqrt(N_kk cost): near 0 at a stationary point, whatever the
 * parameters' units. */
static ccal_real grad_scaled_(const ccal_real *g, const ccal_real *N, int nf, ccal_real cost)
{
    ccal_real gmax = CCAL_R(0);
    int k;
    for (k = 0; k < nf; k++) {
        ccal_real gs = ccal_fabs_(g[k]) / ccal_sqrt_(N[nf * k + k] * (cost > CCAL_R(0) ? cost : CCAL_R(1)));
        gmax = gs > gmax ? gs : gmax;
    }
    return gmax;
}

#if CCAL_REAL_IS_FLOAT
#define GTOL_ CCAL_R(1e-3)
#else
#define GTOL_ CCAL_R(1e-6)
#endif
/* damping below which a step is (nearly) the Gauss-Newton step */
#define LAMBDA_GN_ CCAL_R(1e-3)

ccal_status ccal_refine(ccal_camera *cam, ccal_refine_result *res, ccal_refine_ws *ws,
                        const ccal_real *X, const ccal_real *uv, const ccal_real *w, int n,
                        unsigned free_mask, const ccal_refine_cfg *cfg, ccal_real *resid)
{
    int idx[NP_], nf, k, it, max_iter, rank, local_rot;
    ccal_real cost, ssq, qsum, ct, st, qt, lambda, ftol, xtol, floor_cost;
    loss_ L;
    ccal_status s;
    CCAL_CHECK_(cam != NULL && res != NULL && ws != NULL && X != NULL && uv != NULL && n >= 1);
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    CCAL_CHECK_(ccal_weights_ok_(w, n));
    nf = ccal_mask_indices_(idx, free_mask);
    CCAL_CHECK_(nf > 0 && lens_bits_ok_(free_mask, cam));
    CCAL_CHECK_(ccal_lm_cfg_ok_(cfg));
    memset(res, 0, sizeof *res);
    res->nfree = nf;
    res->dof = 2 * n - nf;
    L.kind = cfg != NULL ? cfg->loss : CCAL_LOSS_L2;
    L.s2 = (cfg != NULL && cfg->sigma_px > CCAL_R(0)) ? cfg->sigma_px * cfg->sigma_px : CCAL_R(1);
    L.c2 = (cfg != NULL && cfg->loss_scale > CCAL_R(0))
               ? cfg->loss_scale
               : (L.kind == CCAL_LOSS_HUBER ? CCAL_R(1.345) : CCAL_R(2.3849));
    L.c2 *= L.c2;
    if (!isfinite(L.s2) || !(L.s2 > CCAL_R(0)) || !isfinite(L.c2)) {
        return finish_(res, CCAL_E_INVALID);
    }
    /* with the whole rotation free, iterate on a left perturbation of R:
     * the same minimum, a cheaper Jacobian */
    local_rot = (free_mask & CCAL_P_R) == CCAL_P_R;
#if CCAL_REAL_IS_FLOAT
    ccal_lm_settings_(cfg, 50, CCAL_LM_FTOL_, CCAL_R(1e-6), &max_iter, &ftol, &xtol, &lambda);
#else
    ccal_lm_settings_(cfg, 50, CCAL_LM_FTOL_, CCAL_R(1e-12), &max_iter, &ftol, &xtol, &lambda);
#endif
    s = eval_(ws->N, ws->g, &cost, &ssq, &qsum, &ws->prep, cam, X, uv, w, n, idx, nf, local_rot, &L);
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
    memcpy(ws->R, ws->prep.R, sizeof ws->R); /* the start's rotation */
    symmetrise_(ws->N, nf);
    rank = rank_(ws->N, ws->A, ws->piv, nf);
    res->rank = rank;
    if (rank < nf) {
        return finish_(res, CCAL_E_DEGENERATE);
    }
    /* a cost at the rounding level of the observations is an exact fit */
    floor_cost = CCAL_R(0);
    for (k = 0; k < 2 * n; k++) {
        floor_cost = ccal_fabs_(uv[k]) > floor_cost ? ccal_fabs_(uv[k]) : floor_cost;
    }
    floor_cost = ccal_floor_cost_(floor_cost, n);
    s = CCAL_E_NOT_CONVERGED;
    for (it = 0; it < max_iter; it++) {
        int accepted = 0, solved;
        ccal_real pred = CCAL_R(0);
        if (cost <= floor_cost) {
            s = CCAL_OK;
            break;
        }
        res->iterations = it + 1;
        solved = solve_damped_(ws, nf, lambda);
        if (solved) {
            int small = 1;
            ccal_real *x = ws->xc;
            ccal_cam_get_(x, cam);
            for (k = 0; k < nf; k++) {
                /* the decrease the Gauss-Newton model predicts:
                 * -(2 g.dx + dx^T N dx) */
                int l, q = idx[k];
                ccal_real Nd = CCAL_R(0);
                ccal_real xa = (local_rot && q >= 4 && q <= 6) ? CCAL_R(1) : ccal_fabs_(x[q]);
                for (l = 0; l < nf; l++) {
                    Nd += ws->N[nf * k + l] * ws->dx[l];
                }
                pred -= ws->dx[k] * (CCAL_R(2) * ws->g[k] + Nd);
                if (!(ccal_fabs_(ws->dx[k]) <= xtol * (xa + xtol))) {
                    small = 0;
                }
            }
            /* converged: a small or unpromising step that is (nearly) the
             * undamped one, or a small gradient; a heavily damped step is
             * small whatever the gradient */
            if ((small || pred <= ftol * cost) &&
                (lambda <= LAMBDA_GN_ || grad_scaled_(ws->g, ws->N, nf, cost) <= GTOL_)) {
                s = CCAL_OK;
                break;
            }
            if (step_(ws, cam, nf, idx, local_rot) == CCAL_OK) {
                ccal_status se = eval_(ws->N2, ws->g2, &ct, &st, &qt, &ws->prep, &ws->trial, X, uv,
                                       w, n, idx, nf, local_rot, &L);
                accepted = (se == CCAL_OK && ct < cost);
            }
        }
        if (accepted) {
            ccal_real decrease = cost - ct, lambda_step = lambda;
            *cam = ws->trial;
            memcpy(ws->R, ws->prep.R, sizeof ws->R); /* the trial's rotation */
            memcpy(ws->N, ws->N2, sizeof(ccal_real) * (size_t)(nf * nf));
            memcpy(ws->g, ws->g2, sizeof(ccal_real) * (size_t)nf);
            symmetrise_(ws->N, nf);
            cost = ct;
            ssq = st;
            qsum = qt;
            lambda = (lambda > CCAL_R(1e-12)) ? lambda / CCAL_R(10) : lambda;
            if (cost <= floor_cost ||
                (decrease <= ftol * (cost + decrease) &&
                 (lambda_step <= LAMBDA_GN_ || grad_scaled_(ws->g, ws->N, nf, cost) <= GTOL_))) {
                s = CCAL_OK;
                break;
            }
        } else {
            if (gn_at_rounding_(ws, nf, n, floor_cost, cost)) {
                s = CCAL_OK; /* the step failed at the rounding floor */
                break;
            }
            lambda *= CCAL_R(10);
            if (lambda > CCAL_R(1e12)) {
                /* no step lowers the cost: stationary, or stuck */
                s = (grad_scaled_(ws->g, ws->N, nf, cost) <= GTOL_ || cost <= floor_cost)
                        ? CCAL_OK
                        : CCAL_E_DIVERGED;
                break;
            }
        }
    }
    res->cost = cost;
    res->rms_px = ccal_sqrt_(ssq / (ccal_real)(2 * n));
    res->chi2 = qsum / L.s2;
    res->chi2_p = CCAL_R(1);
    if (res->dof >= 1) {
        const int dof = res->dof < CCAL_CHI2_MAX_DOF ? res->dof : CCAL_CHI2_MAX_DOF;
        if (ccal_chi2_sf(&res->chi2_p, res->chi2, dof) != CCAL_OK) {
            res->chi2_p = CCAL_R(0); /* a non-finite chi2 */
        }
    }
    if (resid != NULL) {
        int i;
        if (ccal_camera_prepare_(&ws->prep, cam, 0) == CCAL_OK) {
            for (i = 0; i < n; i++) {
                ccal_real p[2];
                if (ccal_camera_jac_(&ws->prep, X + 3 * i, p, NULL, NULL, 0) == CCAL_OK) {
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
    static const loss_ l2 = {CCAL_LOSS_L2, CCAL_R(1), CCAL_R(1)};
    int idx[NP_], nf, k, l;
    ccal_real cost, ssq, qsum, s2 = CCAL_R(1);
    ccal_real *inv;
    CCAL_CHECK_(cov != NULL && ws != NULL && cam != NULL && X != NULL && uv != NULL && n >= 1);
    inv = ws->C;
    CCAL_CHECK_(ccal_finite_n_(X, (size_t)n * 3u) && ccal_finite_n_(uv, (size_t)n * 2u));
    CCAL_CHECK_(ccal_weights_ok_(w, n) && (mode == CCAL_COV_GIVEN || mode == CCAL_COV_ESTIMATED));
    nf = ccal_mask_indices_(idx, free_mask);
    CCAL_CHECK_(nf > 0 && lens_bits_ok_(free_mask, cam));
    CCAL_TRY_(eval_(ws->N, ws->g, &cost, &ssq, &qsum, &ws->prep, cam, X, uv, w, n, idx, nf, 0, &l2));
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
    CCAL_CHECK_(ccal_cov_ok_(cov + NP_ * 4 + 4, 6, NP_)); /* the pose block */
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
    if (!(ccal_finite_n_(covT, 9) && covT[0] >= CCAL_R(0) && covT[4] >= CCAL_R(0) && covT[8] >= CCAL_R(0))) {
        return CCAL_E_RANGE; /* |t| so large that the propagation overflowed */
    }
    return CCAL_OK;
}
