/* SPDX-License-Identifier: MIT */
/* Triangulation from calibrated cameras, the paper's quantisation
 * compensation, 3-D line fit (Kaneko & Ikemoto 2002 eq 6, 10-13); see
 * ccal/triangulate.h. */
#include <string.h>

#include "ccal/geom.h"
#include "ccal/refine.h"
#include "ccal/triangulate.h"
#include "ccal_camera_internal.h"
#include "ccal_internal.h"
#include "ccal_triangulate_internal.h"

/* undistortion steps per observation (Newton converges in < 20) */
#define CCAL_TRI_UNDISTORT_ITER_ 50
#include "ccal_linalg.h"

#if CCAL_REAL_IS_FLOAT
#define BASE_TOL_ CCAL_R(1e-5)
#else
#define BASE_TOL_ CCAL_R(1e-9)
#endif

static int views_ok_(const void *cams, const ccal_real *uv, int k)
{
    return cams != NULL && uv != NULL && k >= 2 && k <= CCAL_TRI_MAX_VIEWS &&
           ccal_finite_n_(uv, (size_t)k * 2u);
}

/* camera i: the caller's prepared one, or cams[i] prepared into *local */
static ccal_status prep_of_(const ccal_camera_prep **p, ccal_camera_prep *local, const ccal_camera *cams,
                            const ccal_camera_prep *preps, int i)
{
    if (preps != NULL) {
        *p = &preps[i];
        return CCAL_OK;
    }
    *p = local;
    local->lens_magic = 0; /* a fresh preparation: nothing on the stack is taken for a lens's */
    return ccal_camera_prepare(local, &cams[i]);
}

/* Lens centre of a prepared camera: -R^T t. */
static void centre_(ccal_real C[3], const ccal_camera_prep *p)
{
    ccal_m3_apply_t_(C, p->R, p->cam.t);
    C[0] = -C[0];
    C[1] = -C[1];
    C[2] = -C[2];
}

/* Largest angle between the rays from the cameras' centres to X (the
 * centres from preps when given, else from cams). */
static CCAL_NOINLINE_ ccal_real ray_angle_(const ccal_camera *cams, const ccal_camera_prep *preps, int k,
                                           const ccal_real X[3])
{
    ccal_real best = CCAL_R(0), d[CCAL_TRI_MAX_VIEWS][3];
    int i, j;
    for (i = 0; i < k; i++) {
        ccal_real C[3], R[9], n;
        const ccal_real *Rp = R, *t = preps != NULL ? preps[i].cam.t : cams[i].t;
        if (preps != NULL) {
            Rp = preps[i].R;
        } else {
            (void)ccal_rodrigues(R, NULL, cams[i].r);
        }
        ccal_m3_apply_t_(C, Rp, t); /* centre -R^T t */
        C[0] = -C[0];
        C[1] = -C[1];
        C[2] = -C[2];
        d[i][0] = X[0] - C[0];
        d[i][1] = X[1] - C[1];
        d[i][2] = X[2] - C[2];
        n = ccal_v3_norm_(d[i]);
        if (n > CCAL_R(0)) {
            d[i][0] /= n;
            d[i][1] /= n;
            d[i][2] /= n;
        }
    }
    for (i = 0; i < k; i++) {
        for (j = i + 1; j < k; j++) {
            ccal_real c[3], a;
            ccal_v3_cross_(c, d[i], d[j]);
            a = ccal_atan2_(ccal_v3_norm_(c), ccal_v3_dot_(d[i], d[j]));
            best = a > best ? a : best;
        }
    }
    return best;
}

/* see ccal_triangulate_internal.h */
int ccal_tri_rays_apart_(const ccal_real *C, int k, const ccal_real X[3])
{
    ccal_real d[CCAL_TRI_MAX_VIEWS][3];
    int i, j, a;
    for (i = 0; i < k; i++) {
        ccal_real n;
        for (a = 0; a < 3; a++) {
            d[i][a] = X[a] - C[3 * i + a];
        }
        n = ccal_v3_norm_(d[i]);
        if (n > CCAL_R(0)) { /* else a zero direction, apart from nothing */
            for (a = 0; a < 3; a++) {
                d[i][a] /= n;
            }
        }
    }
    for (i = 0; i < k; i++) {
        for (j = i + 1; j < k; j++) {
            ccal_real c[3], dot = ccal_v3_dot_(d[i], d[j]);
            ccal_v3_cross_(c, d[i], d[j]);
            if (dot < CCAL_R(0) || ccal_v3_dot_(c, c) > BASE_TOL_ * BASE_TOL_ * (dot * dot)) {
                return 1;
            }
        }
    }
    return 0;
}

/* N += r0 r0^T + r1 r1^T (N's upper triangle, 6) and g += r0 b0 + r1 b1:
 * two rows of a 3-unknown least-squares system */
static inline void normal_add_(ccal_real N[6], ccal_real g[3], const ccal_real r0[3], const ccal_real r1[3],
                               ccal_real b0, ccal_real b1)
{
    int a;
    N[0] += r0[0] * r0[0] + r1[0] * r1[0];
    N[1] += r0[0] * r0[1] + r1[0] * r1[1];
    N[2] += r0[0] * r0[2] + r1[0] * r1[2];
    N[3] += r0[1] * r0[1] + r1[1] * r1[1];
    N[4] += r0[1] * r0[2] + r1[1] * r1[2];
    N[5] += r0[2] * r0[2] + r1[2] * r1[2];
    for (a = 0; a < 3; a++) {
        g[a] += r0[a] * b0 + r1[a] * b1;
    }
}

/* The linear estimate through cams, or through preps when given: eq (6)'s
 * two rows per view, (u - cu) (R2.X + t2) = f (R0.X + t0) divided by f and
 * likewise v, in the normal equations N X = g (N's upper triangle, 6). */
static ccal_status linear_(ccal_real X[3], const ccal_camera *cams, const ccal_camera_prep *preps,
                           const ccal_real *uv, int k)
{
    ccal_real N[6], g[3], C[3 * CCAL_TRI_MAX_VIEWS], x[3], base2 = CCAL_R(0), dist2 = CCAL_R(0);
    ccal_camera_prep local;
    const ccal_camera_prep *p;
    int i, a;
    memset(N, 0, sizeof N);
    memset(g, 0, sizeof g);
    for (i = 0; i < k; i++) {
        const ccal_camera *c;
        const ccal_real *R;
        ccal_real du, dv, r0[3], r1[3], b0, b1, n2;
        CCAL_TRY_(prep_of_(&p, &local, cams, preps, i));
        c = &p->cam;
        R = p->R;
        centre_(C + 3 * i, p);
        if (i > 0) {
            const ccal_real e0 = C[3 * i] - C[0], e1 = C[3 * i + 1] - C[1], e2 = C[3 * i + 2] - C[2];
            n2 = e0 * e0 + e1 * e1 + e2 * e2;
            base2 = n2 > base2 ? n2 : base2;
        }
        n2 = ccal_v3_dot_(c->t, c->t);
        dist2 = n2 > dist2 ? n2 : dist2;
        if (c->lens.model != CCAL_LENS_NONE) {
            /* the ray of the undistorted pixel */
            ccal_real xn[2];
            CCAL_TRY_(ccal_camera_normalise(p, uv + 2 * i, xn, CCAL_TRI_UNDISTORT_ITER_, NULL));
            du = xn[0];
            dv = xn[1];
        } else {
            du = (uv[2 * i] - c->cu) / c->f;
            dv = (uv[2 * i + 1] - c->cv) / (c->f * c->p);
        }
        for (a = 0; a < 3; a++) {
            r0[a] = du * R[6 + a] - R[a];
            r1[a] = dv * R[6 + a] - R[3 + a];
        }
        b0 = c->t[0] - du * c->t[2];
        b1 = c->t[1] - dv * c->t[2];
        normal_add_(N, g, r0, r1, b0, b1);
    }
    if (!(ccal_sqrt_(base2) > BASE_TOL_ * (ccal_sqrt_(dist2) + CCAL_R(1)))) {
        return CCAL_E_DEGENERATE; /* one centre: depth undetermined */
    }
    if (!ccal_solve_spd3_(N, g, x)) {
        return CCAL_E_DEGENERATE; /* parallel rays */
    }
    for (i = 0; i < k; i++) {
        ccal_real uvp[2];
        CCAL_TRY_(prep_of_(&p, &local, cams, preps, i));
        CCAL_TRY_(ccal_camera_point_(p, x, uvp, NULL)); /* in front of every camera */
    }
    if (!ccal_tri_rays_apart_(C, k, x)) {
        return CCAL_E_DEGENERATE;
    }
    memcpy(X, x, sizeof x);
    return CCAL_OK;
}

ccal_status ccal_triangulate_linear(ccal_real X[3], const ccal_camera *cams, const ccal_real *uv,
                                    int k)
{
    CCAL_CHECK_(X != NULL && views_ok_(cams, uv, k));
    return linear_(X, cams, NULL, uv, k);
}

ccal_status ccal_triangulate_linear_prepared(ccal_real X[3], const ccal_camera_prep *preps,
                                             const ccal_real *uv, int k)
{
    CCAL_CHECK_(X != NULL && views_ok_(preps, uv, k));
    return linear_(X, NULL, preps, uv, k);
}

/* One block of M = J_x^T J_c at x: how camera cam's parameters move the
 * point's normal-equation right-hand side (J_x (2,3) of the pixel w.r.t.
 * the point, J_c w.r.t. the parameters). lens = 0: the ten [intrinsics |
 * pose] columns, M (3,10); lens = 1: the CCAL_LENS_NK lens columns,
 * M (3, CCAL_LENS_NK). One block at a time keeps the stack small. */
static CCAL_NOINLINE_ ccal_status cam_m_(ccal_real M[30], const ccal_camera *cam,
                                         const ccal_camera_prep *given, const ccal_real x[3], int lens)
{
    ccal_camera_prep prep;
    const ccal_camera_prep *pp = given;
    ccal_real p[2], Ji[8], Jp[12], Jx[6], Jd[2 * CCAL_LENS_NK];
    const int nc = lens ? CCAL_LENS_NK : 10;
    int a, d;
    if (pp == NULL) {
        prep.lens_magic = 0; /* a fresh preparation */
        CCAL_TRY_(ccal_camera_prepare(&prep, cam));
        pp = &prep;
    }
    CCAL_TRY_(ccal_camera_project_full(pp, x, p, Ji, Jp, Jx, Jd));
    for (a = 0; a < 3; a++) {
        for (d = 0; d < nc; d++) {
            ccal_real j0, j1;
            if (lens) {
                j0 = Jd[d];
                j1 = Jd[CCAL_LENS_NK + d];
            } else {
                j0 = d < 4 ? Ji[d] : Jp[d - 4];
                j1 = d < 4 ? Ji[4 + d] : Jp[6 + d - 4];
            }
            M[nc * a + d] = Jx[a] * j0 + Jx[3 + a] * j1;
        }
    }
    return CCAL_OK;
}

/* A += M_i S M_j^T for one block pair: M_i (3,ni) given, M_j (3,nj) the
 * block bj of camera cj at x, S the (ni,nj) block at S with row stride ld.
 * A function of its own so that M_j's storage is not in tri_cov_'s frame. */
static CCAL_NOINLINE_ ccal_status add_block_(ccal_real A[9], const ccal_real *Mi, int ni,
                                             const ccal_camera *cj, const ccal_camera_prep *pj,
                                             const ccal_real x[3], int bj, const ccal_real *S, size_t ld)
{
    const int nj = bj ? CCAL_LENS_NK : 10;
    ccal_real Mj[30];
    int a, b, e, f;
    CCAL_TRY_(cam_m_(Mj, cj, pj, x, bj));
    for (a = 0; a < 3; a++) {
        for (b = 0; b < 3; b++) {
            ccal_real sum = CCAL_R(0);
            for (e = 0; e < ni; e++) {
                ccal_real t = CCAL_R(0);
                for (f = 0; f < nj; f++) {
                    t += S[ld * (size_t)e + (size_t)f] * Mj[nj * b + f];
                }
                sum += Mi[ni * a + e] * t;
            }
            A[3 * a + b] += sum;
        }
    }
    return CCAL_OK;
}

/* cov = N^-1 (sigma^2 N + sum_i sum_j M_i S_ij M_j^T) N^-1 at x, with S the
 * cameras' joint covariance (np k, np k) and M_i = J_xi^T J_ci, block by
 * block (the ten camera columns, then the lens's when np includes them and
 * the camera has a lens; a pinhole's lens columns are zero). The M are
 * recomputed per pair of blocks (projections, not storage: the stack stays
 * small). */
static CCAL_NOINLINE_ ccal_status tri_cov_(ccal_real cov[9], const ccal_real N[9],
                                           const ccal_camera *cams, const ccal_camera_prep *preps, int k,
                                           const ccal_real x[3], ccal_real sigma_px,
                                           const ccal_real *cam_cov, int np)
{
    const int nblk = np == CCAL_REFINE_NPARAM ? 2 : 1;
    const size_t ld = (size_t)np * (size_t)k;
    int i, j, a, b, bi, bj;
    ccal_real L[9], Ni[9], A[9], Mi[30];
    memcpy(L, N, sizeof L);
    if (ccal_chol_(L, 3, NULL) != CCAL_OK || ccal_chol_inverse_(Ni, L, 3) != CCAL_OK) {
        return CCAL_E_DEGENERATE;
    }
    for (a = 0; a < 9; a++) {
        A[a] = sigma_px * sigma_px * N[a];
    }
    for (i = 0; cam_cov != NULL && i < k; i++) {
        const ccal_camera *ci = preps != NULL ? &preps[i].cam : &cams[i];
        for (bi = 0; bi < nblk; bi++) {
            if (bi == 1 && ci->lens.model == CCAL_LENS_NONE) {
                continue;
            }
            CCAL_TRY_(cam_m_(Mi, ci, preps != NULL ? &preps[i] : NULL, x, bi));
            for (j = 0; j < k; j++) {
                const ccal_camera *cj = preps != NULL ? &preps[j].cam : &cams[j];
                for (bj = 0; bj < nblk; bj++) {
                    if (bj == 1 && cj->lens.model == CCAL_LENS_NONE) {
                        continue;
                    }
                    const ccal_camera_prep *pj = preps != NULL ? &preps[j] : NULL;
                    CCAL_TRY_(add_block_(A, Mi, bi ? CCAL_LENS_NK : 10, cj, pj, x, bj,
                                         cam_cov + ld * ((size_t)np * (size_t)i + (size_t)(10 * bi)) +
                                             (size_t)np * (size_t)j + (size_t)(10 * bj),
                                         ld));
                }
            }
        }
    }
    for (a = 0; a < 3; a++) {
        for (b = 0; b < 3; b++) {
            ccal_real sum = CCAL_R(0);
            int c, d;
            for (c = 0; c < 3; c++) {
                for (d = 0; d < 3; d++) {
                    sum += Ni[3 * a + c] * A[3 * c + d] * Ni[3 * d + b];
                }
            }
            cov[3 * a + b] = sum;
        }
    }
    if (!(ccal_finite_n_(cov, 9) && cov[0] >= CCAL_R(0) && cov[4] >= CCAL_R(0) && cov[8] >= CCAL_R(0))) {
        return CCAL_E_RANGE;
    }
    return CCAL_OK;
}

/* ccal_triangulate through cams, or through preps when given */
static ccal_status refined_(ccal_real X[3], ccal_real cov[9], ccal_tri_result *res, const ccal_camera *cams,
                            const ccal_camera_prep *preps, const ccal_real *uv, int k, ccal_real sigma_px,
                            const ccal_real *cam_cov, int cam_np, int max_iter)
{
    ccal_real x[3], N[6], g[3], ss = CCAL_R(0); /* N: the upper triangle */
    ccal_tri_result r;
    int it, i, a;
    ccal_status s = CCAL_E_NOT_CONVERGED;
    CCAL_CHECK_(isfinite(sigma_px) && sigma_px >= CCAL_R(0) && max_iter >= 0);
    CCAL_CHECK_(cam_cov == NULL ||
                ((cam_np == CCAL_CAM_NPARAM || cam_np == CCAL_REFINE_NPARAM) &&
                 ccal_cov_ok_(cam_cov, cam_np * k, cam_np * k)));
    memset(&r, 0, sizeof r);
    CCAL_TRY_(linear_(x, cams, preps, uv, k));
    if (max_iter == 0) {
        max_iter = 20;
    }
    for (it = 0;; it++) {
        ccal_real step[3], sn, xn;
        int converged = (s == CCAL_OK);
        memset(N, 0, sizeof N);
        memset(g, 0, sizeof g);
        ss = CCAL_R(0);
        for (i = 0; i < k; i++) {
            ccal_real p[2], J[6], e0, e1;
            CCAL_TRY_(preps != NULL ? ccal_camera_point_(&preps[i], x, p, J)
                                    : ccal_camera_project(&cams[i], x, p, NULL, NULL, J));
            e0 = p[0] - uv[2 * i];
            e1 = p[1] - uv[2 * i + 1];
            ss += e0 * e0 + e1 * e1;
            normal_add_(N, g, J, J + 3, e0, e1);
        }
        if (converged || it == max_iter) {
            break; /* N, g and ss are those of the estimate */
        }
        /* Gauss-Newton step on the reprojection error */
        if (!ccal_solve_spd3_(N, g, step)) {
            return CCAL_E_DEGENERATE;
        }
        sn = ccal_v3_norm_(step);
        xn = ccal_v3_norm_(x);
        for (a = 0; a < 3; a++) {
            x[a] -= step[a];
        }
        r.iterations = it + 1;
        if (sn <= CCAL_R(16) * CCAL_EPS_ * (xn + CCAL_R(1))) {
            s = CCAL_OK;
        }
    }
    r.status = s;
    r.rms_px = ccal_sqrt_(ss / (ccal_real)(2 * k));
    r.angle_rad = ray_angle_(cams, preps, k, x);
    if (cov != NULL) {
        const ccal_real Nf[9] = {N[0], N[1], N[2], N[1], N[3], N[4], N[2], N[4], N[5]};
        CCAL_TRY_(tri_cov_(cov, Nf, cams, preps, k, x, sigma_px, cam_cov, cam_np));
    }
    memcpy(X, x, sizeof x);
    *res = r;
    return s;
}

ccal_status ccal_triangulate(ccal_real X[3], ccal_real cov[9], ccal_tri_result *res,
                             const ccal_camera *cams, const ccal_real *uv, int k,
                             ccal_real sigma_px, const ccal_real *cam_cov, int cam_np, int max_iter)
{
    CCAL_CHECK_(X != NULL && res != NULL && views_ok_(cams, uv, k));
    return refined_(X, cov, res, cams, NULL, uv, k, sigma_px, cam_cov, cam_np, max_iter);
}

ccal_status ccal_triangulate_prepared(ccal_real X[3], ccal_real cov[9], ccal_tri_result *res,
                                      const ccal_camera_prep *preps, const ccal_real *uv, int k,
                                      ccal_real sigma_px, const ccal_real *cam_cov, int cam_np,
                                      int max_iter)
{
    CCAL_CHECK_(X != NULL && res != NULL && views_ok_(preps, uv, k));
    return refined_(X, cov, res, NULL, preps, uv, k, sigma_px, cam_cov, cam_np, max_iter);
}

/* eq (6): p = M^T (Y X/B, Y, Y Z/B) + O for image coordinates (X, Z)
 * (X = u - c, Z = c - v) and depth Y; with the derivatives d p / d(X, Z, Y). */
static void ray_point_(ccal_real p[3], ccal_real D[9], const ccal_kaneko_camera *c, ccal_real Xi,
                       ccal_real Zi, ccal_real Y)
{
    ccal_real M[9], q[3], e[3];
    int a;
    (void)ccal_kaneko_rot(M, c->theta, c->phi, c->alpha);
    q[0] = Y * Xi / c->B;
    q[1] = Y;
    q[2] = Y * Zi / c->B;
    ccal_m3_apply_t_(p, M, q);
    for (a = 0; a < 3; a++) {
        p[a] += c->O[a];
    }
    /* columns: d/dX = (Y/B) M^T e_x, d/dZ = (Y/B) M^T e_z, d/dY = M^T (X/B, 1, Z/B) */
    for (a = 0; a < 3; a++) {
        D[3 * a] = Y / c->B * M[a];
        D[3 * a + 1] = Y / c->B * M[6 + a];
    }
    e[0] = Xi / c->B;
    e[1] = CCAL_R(1);
    e[2] = Zi / c->B;
    ccal_m3_apply_t_(q, M, e);
    for (a = 0; a < 3; a++) {
        D[3 * a + 2] = q[a];
    }
}

/* The start of ccal_triangulate_compensated: the linear point of the two
 * Kaneko cameras and its depths Y* along each (z[4], z[5]); its own frame,
 * so the cameras do not sit on the iteration's stack. */
static CCAL_NOINLINE_ ccal_status compensated_start_(ccal_real p0[3], ccal_real z[6],
                                                     const ccal_kaneko_camera *A,
                                                     const ccal_kaneko_camera *B,
                                                     const ccal_real uvA[2], const ccal_real uvB[2],
                                                     ccal_real board_centre)
{
    ccal_camera cams[2];
    ccal_real uv[4], M[9], d[3], q[3];
    const ccal_kaneko_camera *cc[2];
    int a, b;
    CCAL_TRY_(ccal_camera_from_kaneko(&cams[0], A, board_centre));
    CCAL_TRY_(ccal_camera_from_kaneko(&cams[1], B, board_centre));
    uv[0] = uvA[0];
    uv[1] = uvA[1];
    uv[2] = uvB[0];
    uv[3] = uvB[1];
    CCAL_TRY_(ccal_triangulate_linear(p0, cams, uv, 2));
    cc[0] = A;
    cc[1] = B;
    for (b = 0; b < 2; b++) {
        (void)ccal_kaneko_rot(M, cc[b]->theta, cc[b]->phi, cc[b]->alpha);
        for (a = 0; a < 3; a++) {
            d[a] = p0[a] - cc[b]->O[a];
        }
        ccal_m3_apply_(q, M, d);
        z[4 + b] = q[1]; /* depth Y* */
    }
    return CCAL_OK;
}

ccal_status ccal_triangulate_compensated(ccal_real X[3], ccal_real corr[4], int *iterations,
                                         const ccal_kaneko_camera *A, const ccal_kaneko_camera *B,
                                         const ccal_real uvA[2], const ccal_real uvB[2],
                                         ccal_real board_centre, int max_iter)
{
    ccal_real p0[3], z[6], z0[6];
    int it, a, b, done = 0;
    CCAL_CHECK_(X != NULL && A != NULL && B != NULL && uvA != NULL && uvB != NULL);
    CCAL_CHECK_(ccal_finite_n_(uvA, 2) && ccal_finite_n_(uvB, 2) && isfinite(board_centre) &&
                max_iter >= 0);
    /* start: the measured image coordinates (eq 5) and the linear depths */
    CCAL_TRY_(compensated_start_(p0, z, A, B, uvA, uvB, board_centre));
    z[0] = uvA[0] - board_centre;
    z[1] = board_centre - uvA[1];
    z[2] = uvB[0] - board_centre;
    z[3] = board_centre - uvB[1];
    memcpy(z0, z, sizeof z0);
    if (max_iter == 0) {
        max_iter = 50;
    }
    for (it = 0; it < max_iter && !done; it++) {
        /* f = p_A - p_B (eq 10-11); F = df/dz (3,6); min-norm step -F^T (F F^T)^-1 f */
        ccal_real pa[3], pb[3], Da[9], Db[9], F[18], f[3], G[9], y[3], fn;
        ray_point_(pa, Da, A, z[0], z[1], z[4]);
        ray_point_(pb, Db, B, z[2], z[3], z[5]);
        for (a = 0; a < 3; a++) {
            f[a] = pa[a] - pb[a];
            F[6 * a + 0] = Da[3 * a];
            F[6 * a + 1] = Da[3 * a + 1];
            F[6 * a + 2] = -Db[3 * a];
            F[6 * a + 3] = -Db[3 * a + 1];
            F[6 * a + 4] = Da[3 * a + 2];
            F[6 * a + 5] = -Db[3 * a + 2];
        }
        fn = ccal_v3_norm_(f);
        if (fn <= CCAL_R(16) * CCAL_EPS_ * (ccal_v3_norm_(pa) + CCAL_R(1))) {
            done = 1;
            break;
        }
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++) {
                int c;
                G[3 * a + b] = CCAL_R(0);
                for (c = 0; c < 6; c++) {
                    G[3 * a + b] += F[6 * a + c] * F[6 * b + c];
                }
            }
        }
        memcpy(y, f, sizeof y);
        if (ccal_chol_(G, 3, NULL) != CCAL_OK) {
            return CCAL_E_DEGENERATE;
        }
        CCAL_TRY_(ccal_chol_solve_(G, 3, y));
        for (b = 0; b < 6; b++) {
            z[b] -= F[b] * y[0] + F[6 + b] * y[1] + F[12 + b] * y[2];
        }
    }
    {
        ccal_real pa[3], Da[9];
        ray_point_(pa, Da, A, z[0], z[1], z[4]);
        memcpy(X, pa, sizeof pa);
    }
    if (corr != NULL) {
        corr[0] = z[0] - z0[0];       /* u_A */
        corr[1] = -(z[1] - z0[1]);    /* v_A = c - Z */
        corr[2] = z[2] - z0[2];
        corr[3] = -(z[3] - z0[3]);
    }
    if (iterations != NULL) {
        *iterations = it;
    }
    return done ? CCAL_OK : CCAL_E_NOT_CONVERGED;
}

ccal_status ccal_line_fit3(ccal_real point[3], ccal_real dir[3], ccal_real *theta, ccal_real *phi,
                           ccal_real *rms, const ccal_real *X, int n)
{
    ccal_real c[3] = {CCAL_R(0), CCAL_R(0), CCAL_R(0)}, C[9], w[3], V[9], d[3], lev = CCAL_R(0);
    int i, a, b;
    CCAL_CHECK_(point != NULL && dir != NULL && X != NULL && n >= 2 &&
                ccal_finite_n_(X, (size_t)n * 3u));
    for (i = 0; i < n; i++) {
        for (a = 0; a < 3; a++) {
            c[a] += X[3 * i + a];
        }
    }
    for (a = 0; a < 3; a++) {
        c[a] /= (ccal_real)n;
    }
    memset(C, 0, sizeof C);
    for (i = 0; i < n; i++) {
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++) {
                C[3 * a + b] += (X[3 * i + a] - c[a]) * (X[3 * i + b] - c[b]);
            }
        }
    }
    CCAL_TRY_(ccal_sym3_eig_(w, V, C));
    /* eq (13): J = sum (Y^2 + Z^2) is smallest along the largest axis */
    if (!(w[2] > CCAL_R(0)) || !(w[2] - w[1] > CCAL_R(64) * CCAL_EPS_ * w[2])) {
        return CCAL_E_DEGENERATE;
    }
    d[0] = V[2];
    d[1] = V[5];
    d[2] = V[8];
    /* oriented from the first point towards the last that is not level
     * with it along d (a closed track ends where it began) */
    for (i = n - 1; i > 0; i--) {
        lev = (X[3 * i] - X[0]) * d[0] + (X[3 * i + 1] - X[1]) * d[1] + (X[3 * i + 2] - X[2]) * d[2];
        if (lev != CCAL_R(0)) {
            break;
        }
    }
    if (lev < CCAL_R(0)) {
        d[0] = -d[0];
        d[1] = -d[1];
        d[2] = -d[2];
    }
    memcpy(point, c, sizeof c);
    memcpy(dir, d, sizeof d);
    if (theta != NULL) {
        *theta = ccal_atan2_(d[1], d[0]);
    }
    if (phi != NULL) {
        *phi = ccal_atan2_(d[2], ccal_sqrt_(d[0] * d[0] + d[1] * d[1]));
    }
    if (rms != NULL) {
        ccal_real s = w[0] + w[1];
        *rms = ccal_sqrt_((s > CCAL_R(0) ? s : CCAL_R(0)) / (ccal_real)n);
    }
    return CCAL_OK;
}
