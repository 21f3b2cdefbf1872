/* SPDX-License-Identifier: MIT */
/* Several 7-parameter cameras from known and unknown points (Kaneko &
 * Ikemoto 2002): counts, projection, joint damped Gauss-Newton with a Schur
 * complement, covariance, coarse angle search; see ccal/kaneko.h. */
#include <string.h>

#include "ccal/geom.h"
#include "ccal/kaneko.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"
#include "ccal_refine_internal.h"

#define NC_ CCAL_KANEKO_NCAM

ccal_status ccal_kaneko_feasible(ccal_kaneko_count *out, int n, int m, int k)
{
    int a;
    CCAL_CHECK_(out != NULL && n >= 0 && m >= 0 && k >= 1 && n <= 1000000 && m <= 1000000 &&
                k <= 1000000);
    /* §2.2: 2(n+m)k equations, 3m + 7k unknowns */
    out->equations = 2 * (n + m) * k;
    out->unknowns = 3 * m + 7 * k;
    out->feasible = out->equations >= out->unknowns;
    /* known points: 2(n+a+m)k >= 3m+7k */
    a = 0;
    while (2 * (n + a + m) * k < out->unknowns) {
        a++;
    }
    out->more_known = a;
    /* cameras: (2(n+m) - 7) dk >= 3m + 7k - 2(n+m)k */
    if (out->feasible) {
        out->more_cameras = 0;
    } else if (2 * (n + m) - 7 <= 0) {
        out->more_cameras = -1;
    } else {
        int need = out->unknowns - out->equations, per = 2 * (n + m) - 7;
        out->more_cameras = (need + per - 1) / per;
    }
    /* unknown points: each adds 2k equations and 3 unknowns */
    if (out->feasible) {
        out->more_unknown = 0;
    } else if (2 * k - 3 <= 0) {
        out->more_unknown = -1;
    } else {
        int need = out->unknowns - out->equations, per = 2 * k - 3;
        out->more_unknown = (need + per - 1) / per;
    }
    return CCAL_OK;
}

/* The paper's elementary matrices and their derivatives (eq 1):
 * M_X(a) = [1 0 0; 0 c s; 0 -s c], M_Y(a) = [c 0 -s; 0 1 0; s 0 c],
 * M_Z(a) = [c s 0; -s c 0; 0 0 1]. */
static void mx_(ccal_real M[9], ccal_real D[9], ccal_real a)
{
    ccal_real c = ccal_cos_(a), s = ccal_sin_(a);
    memset(M, 0, 9 * sizeof(ccal_real));
    memset(D, 0, 9 * sizeof(ccal_real));
    M[0] = CCAL_R(1); M[4] = c; M[5] = s; M[7] = -s; M[8] = c;
    D[4] = -s; D[5] = c; D[7] = -c; D[8] = -s;
}

static void my_(ccal_real M[9], ccal_real D[9], ccal_real a)
{
    ccal_real c = ccal_cos_(a), s = ccal_sin_(a);
    memset(M, 0, 9 * sizeof(ccal_real));
    memset(D, 0, 9 * sizeof(ccal_real));
    M[0] = c; M[2] = -s; M[4] = CCAL_R(1); M[6] = s; M[8] = c;
    D[0] = -s; D[2] = -c; D[6] = c; D[8] = -s;
}

static void mz_(ccal_real M[9], ccal_real D[9], ccal_real a)
{
    ccal_real c = ccal_cos_(a), s = ccal_sin_(a);
    memset(M, 0, 9 * sizeof(ccal_real));
    memset(D, 0, 9 * sizeof(ccal_real));
    M[0] = c; M[1] = s; M[3] = -s; M[4] = c; M[8] = CCAL_R(1);
    D[0] = -s; D[1] = c; D[3] = -c; D[4] = -s;
}

static int kcam_ok_(const ccal_kaneko_camera *c)
{
    return c != NULL && ccal_finite_n_(c->O, 3) && isfinite(c->theta) && isfinite(c->phi) &&
           isfinite(c->alpha) && isfinite(c->B) && c->B > CCAL_R(0);
}

/* ccal_kaneko_project's J_cam from the elementary rotations and their
 * derivatives R3 = {Mx, Dx, My, Dy, Mz, Dz} (a function of its own: dM
 * stays out of the caller's frame) */
static CCAL_NOINLINE_ void jcam_(ccal_real J_cam[14], const ccal_real *const R3[6], const ccal_real M[9],
                                 const ccal_real d[3], const ccal_real q[3], ccal_real iy,
                                 const ccal_real du_dq[3], const ccal_real dv_dq[3])
{
    ccal_real T[9], dM[3][9], dq[3];
    int k;
    ccal_m3_mul_(T, R3[0], R3[5]);
    ccal_m3_mul_(dM[0], R3[2], T); /* d/d theta */
    ccal_m3_mul_(T, R3[1], R3[4]);
    ccal_m3_mul_(dM[1], R3[2], T); /* d/d phi */
    ccal_m3_mul_(T, R3[0], R3[4]);
    ccal_m3_mul_(dM[2], R3[3], T); /* d/d alpha */
    for (k = 0; k < 3; k++) {
        /* d q / d O_k = -M e_k */
        J_cam[k] = -(du_dq[0] * M[k] + du_dq[1] * M[3 + k]);
        J_cam[7 + k] = -(dv_dq[1] * M[3 + k] + dv_dq[2] * M[6 + k]);
        ccal_m3_apply_(dq, dM[k], d);
        J_cam[3 + k] = du_dq[0] * dq[0] + du_dq[1] * dq[1];
        J_cam[10 + k] = dv_dq[1] * dq[1] + dv_dq[2] * dq[2];
    }
    J_cam[6] = q[0] * iy;
    J_cam[13] = -q[2] * iy;
}

ccal_status ccal_kaneko_project(const ccal_kaneko_camera *cam, ccal_real board_centre,
                                const ccal_real p[3], ccal_real uv[2], ccal_real J_cam[14],
                                ccal_real J_point[6])
{
    ccal_real Mx[9], Dx[9], My[9], Dy[9], Mz[9], Dz[9], T[9], M[9], d[3], q[3];
    ccal_real du_dq[3], dv_dq[3], iy;
    int k, i;
    CCAL_CHECK_(kcam_ok_(cam) && isfinite(board_centre) && p != NULL && uv != NULL &&
                ccal_finite_n_(p, 3));
    mx_(Mx, Dx, cam->phi);
    my_(My, Dy, cam->alpha);
    mz_(Mz, Dz, cam->theta);
    ccal_m3_mul_(T, Mx, Mz);
    ccal_m3_mul_(M, My, T); /* M_Y(alpha) M_X(phi) M_Z(theta) */
    for (k = 0; k < 3; k++) {
        d[k] = p[k] - cam->O[k];
    }
    ccal_m3_apply_(q, M, d);
    if (!(q[1] > CCAL_R(0))) {
        return CCAL_E_BEHIND;
    }
    iy = CCAL_R(1) / q[1];
    /* eq (4), (5): u = c + B q_x/q_y, v = c - B q_z/q_y */
    uv[0] = board_centre + cam->B * q[0] * iy;
    uv[1] = board_centre - cam->B * q[2] * iy;
    du_dq[0] = cam->B * iy;
    du_dq[1] = -cam->B * q[0] * iy * iy;
    du_dq[2] = CCAL_R(0);
    dv_dq[0] = CCAL_R(0);
    dv_dq[1] = cam->B * q[2] * iy * iy;
    dv_dq[2] = -cam->B * iy;
    if (J_cam != NULL) {
        const ccal_real *R3[6] = {Mx, Dx, My, Dy, Mz, Dz};
        jcam_(J_cam, R3, M, d, q, iy, du_dq, dv_dq);
    }
    if (J_point != NULL) {
        for (i = 0; i < 3; i++) {
            J_point[i] = du_dq[0] * M[i] + du_dq[1] * M[3 + i];
            J_point[3 + i] = dv_dq[1] * M[3 + i] + dv_dq[2] * M[6 + i];
        }
    }
    if (!(ccal_finite_n_(uv, 2) && (J_cam == NULL || ccal_finite_n_(J_cam, 14)) &&
          (J_point == NULL || ccal_finite_n_(J_point, 6)))) {
        return CCAL_E_RANGE; /* overflow: enormous coordinates or magnification */
    }
    return CCAL_OK;
}

static void cam_get_(ccal_real x[7], const ccal_kaneko_camera *c)
{
    x[0] = c->O[0]; x[1] = c->O[1]; x[2] = c->O[2];
    x[3] = c->theta; x[4] = c->phi; x[5] = c->alpha; x[6] = c->B;
}

static void cam_set_(ccal_kaneko_camera *c, const ccal_real x[7])
{
    c->O[0] = x[0]; c->O[1] = x[1]; c->O[2] = x[2];
    c->theta = x[3]; c->phi = x[4]; c->alpha = x[5]; c->B = x[6];
}

static const ccal_real *point_(const ccal_kaneko_problem *pb, const ccal_real *Xu, int p)
{
    return (p < pb->nknown) ? pb->Xk + 3 * p : Xu + 3 * (p - pb->nknown);
}

static int problem_ok_(const ccal_kaneko_problem *pb)
{
    int i;
    if (pb == NULL || pb->ncam < 1 || pb->ncam > CCAL_MAX_CAMERAS || pb->cams == NULL ||
        pb->nknown < 0 || pb->nunknown < 0 || pb->nunknown > CCAL_MAX_UNKNOWN_POINTS ||
        pb->nobs < 1 || pb->obs == NULL || !isfinite(pb->board_centre)) {
        return 0;
    }
    if ((pb->nknown > 0 && (pb->Xk == NULL || !ccal_finite_n_(pb->Xk, (size_t)pb->nknown * 3u))) ||
        (pb->nunknown > 0 && (pb->Xu == NULL || !ccal_finite_n_(pb->Xu, (size_t)pb->nunknown * 3u)))) {
        return 0;
    }
    for (i = 0; i < pb->ncam; i++) {
        if (!kcam_ok_(&pb->cams[i])) {
            return 0;
        }
    }
    for (i = 0; i < pb->nobs; i++) {
        const ccal_kaneko_obs *o = &pb->obs[i];
        if (o->cam < 0 || o->cam >= pb->ncam || o->point < 0 ||
            o->point >= pb->nknown + pb->nunknown || !ccal_finite_n_(o->uv, 2)) {
            return 0;
        }
    }
    return 1;
}

/* Cost of the given parameters; CCAL_E_BEHIND when a point is behind a camera. */
static ccal_status cost_(ccal_real *cost, const ccal_kaneko_problem *pb,
                         const ccal_kaneko_camera *cams, const ccal_real *Xu)
{
    int i;
    *cost = CCAL_R(0);
    for (i = 0; i < pb->nobs; i++) {
        const ccal_kaneko_obs *o = &pb->obs[i];
        ccal_real uv[2], e0, e1;
        CCAL_TRY_(ccal_kaneko_project(&cams[o->cam], pb->board_centre, point_(pb, Xu, o->point), uv,
                                      NULL, NULL));
        e0 = uv[0] - o->uv[0];
        e1 = uv[1] - o->uv[1];
        *cost += e0 * e0 + e1 * e1;
    }
    return isfinite(*cost) ? CCAL_OK : CCAL_E_DIVERGED;
}

/* Normal equations in block form at the problem's current parameters. */
static ccal_status build_(ccal_kaneko_ws *ws, ccal_real *cost, const ccal_kaneko_problem *pb)
{
    const int nc = pb->ncam, nu = pb->nunknown;
    int i, a, b;
    memset(ws->U, 0, sizeof(ccal_real) * (size_t)(nc * NC_ * NC_));
    memset(ws->gc, 0, sizeof(ccal_real) * (size_t)(nc * NC_));
    memset(ws->W, 0, sizeof(ccal_real) * (size_t)(nu * CCAL_MAX_CAMERAS * 21));
    memset(ws->V, 0, sizeof(ccal_real) * (size_t)(nu * 9));
    memset(ws->gp, 0, sizeof(ccal_real) * (size_t)(nu * 3));
    *cost = CCAL_R(0);
    for (i = 0; i < pb->nobs; i++) {
        const ccal_kaneko_obs *o = &pb->obs[i];
        const int unk = o->point >= pb->nknown, pi = o->point - pb->nknown;
        ccal_real uv[2], Jc[14], Jp[6], e[2];
        ccal_real *U = ws->U + NC_ * NC_ * o->cam, *g = ws->gc + NC_ * o->cam;
        /* cppcheck-suppress legacyUninitvar ; Jp is an output, written when passed */
        CCAL_TRY_(ccal_kaneko_project(&pb->cams[o->cam], pb->board_centre,
                                      point_(pb, pb->Xu, o->point), uv, Jc, unk ? Jp : NULL));
        e[0] = uv[0] - o->uv[0];
        e[1] = uv[1] - o->uv[1];
        *cost += e[0] * e[0] + e[1] * e[1];
        for (a = 0; a < NC_; a++) {
            for (b = 0; b < NC_; b++) {
                U[NC_ * a + b] += Jc[a] * Jc[b] + Jc[7 + a] * Jc[7 + b];
            }
            g[a] += Jc[a] * e[0] + Jc[7 + a] * e[1];
        }
        if (unk) {
            ccal_real *V = ws->V + 9 * pi, *gp = ws->gp + 3 * pi;
            ccal_real *W = ws->W + 21 * (CCAL_MAX_CAMERAS * pi + o->cam);
            for (a = 0; a < 3; a++) {
                for (b = 0; b < 3; b++) {
                    V[3 * a + b] += Jp[a] * Jp[b] + Jp[3 + a] * Jp[3 + b];
                }
                gp[a] += Jp[a] * e[0] + Jp[3 + a] * e[1];
            }
            for (a = 0; a < NC_; a++) {
                for (b = 0; b < 3; b++) {
                    W[3 * a + b] += Jc[a] * Jp[b] + Jc[7 + a] * Jp[3 + b];
                }
            }
        }
    }
    return isfinite(*cost) ? CCAL_OK : CCAL_E_DIVERGED;
}

/* 3x3 inverse by cofactors; 0 when not positive definite. */
static int inv3_(ccal_real I[9], const ccal_real A[9])
{
    ccal_real c0 = A[4] * A[8] - A[5] * A[7];
    ccal_real c1 = A[5] * A[6] - A[3] * A[8];
    ccal_real c2 = A[3] * A[7] - A[4] * A[6];
    ccal_real det = A[0] * c0 + A[1] * c1 + A[2] * c2, id;
    ccal_real scale = A[0] * A[4] * A[8];
    if (!(A[0] > CCAL_R(0)) || !(det > ccal_rank_tol_(3) * scale)) {
        return 0;
    }
    id = CCAL_R(1) / det;
    I[0] = c0 * id;
    I[1] = (A[2] * A[7] - A[1] * A[8]) * id;
    I[2] = (A[1] * A[5] - A[2] * A[4]) * id;
    I[3] = c1 * id;
    I[4] = (A[0] * A[8] - A[2] * A[6]) * id;
    I[5] = (A[2] * A[3] - A[0] * A[5]) * id;
    I[6] = c2 * id;
    I[7] = (A[1] * A[6] - A[0] * A[7]) * id;
    I[8] = (A[0] * A[4] - A[1] * A[3]) * id;
    return 1;
}

/* The reduced camera system S = U' - sum_i W_i V_i'^-1 W_i^T (primes: with
 * damping lambda diag) and its right-hand side -gc + sum_i W_i V_i'^-1 gp_i;
 * Vi receives the damped inverses. 0 when a point block is singular. */
static int reduce_(ccal_kaneko_ws *ws, const ccal_kaneko_problem *pb, ccal_real lambda)
{
    const int nc = pb->ncam, n = NC_ * nc;
    int i, j, l, a, b, c;
    memset(ws->S, 0, sizeof(ccal_real) * (size_t)(n * n));
    for (j = 0; j < nc; j++) {
        const ccal_real *U = ws->U + NC_ * NC_ * j;
        for (a = 0; a < NC_; a++) {
            for (b = 0; b < NC_; b++) {
                ws->S[n * (NC_ * j + a) + NC_ * j + b] = U[NC_ * a + b];
            }
            ws->S[n * (NC_ * j + a) + NC_ * j + a] += lambda * U[NC_ * a + a];
            ws->rhs[NC_ * j + a] = -ws->gc[NC_ * j + a];
        }
    }
    for (i = 0; i < pb->nunknown; i++) {
        ccal_real Vd[9], *Vi = ws->Vi + 9 * i;
        for (a = 0; a < 9; a++) {
            Vd[a] = ws->V[9 * i + a];
        }
        for (a = 0; a < 3; a++) {
            Vd[4 * a] += lambda * ws->V[9 * i + 4 * a];
        }
        if (!inv3_(Vi, Vd)) {
            return 0;
        }
        for (j = 0; j < nc; j++) {
            const ccal_real *Wj = ws->W + 21 * (CCAL_MAX_CAMERAS * i + j);
            ccal_real T[21], t3[3];
            /* T = W_ij Vi */
            for (a = 0; a < NC_; a++) {
                for (b = 0; b < 3; b++) {
                    T[3 * a + b] = Wj[3 * a] * Vi[b] + Wj[3 * a + 1] * Vi[3 + b] + Wj[3 * a + 2] * Vi[6 + b];
                }
            }
            for (b = 0; b < 3; b++) {
                t3[b] = ws->gp[3 * i + b];
            }
            for (a = 0; a < NC_; a++) {
                ws->rhs[NC_ * j + a] += T[3 * a] * t3[0] + T[3 * a + 1] * t3[1] + T[3 * a + 2] * t3[2];
            }
            for (l = 0; l < nc; l++) {
                const ccal_real *Wl = ws->W + 21 * (CCAL_MAX_CAMERAS * i + l);
                for (a = 0; a < NC_; a++) {
                    for (c = 0; c < NC_; c++) {
                        ws->S[n * (NC_ * j + a) + NC_ * l + c] -=
                            T[3 * a] * Wl[3 * c] + T[3 * a + 1] * Wl[3 * c + 1] + T[3 * a + 2] * Wl[3 * c + 2];
                    }
                }
            }
        }
    }
    return 1;
}

/* Jacobi-scaled Cholesky of S into Sf (sc: the scales). Returns 0 when a
 * pivot falls below tol; *rcond (may be NULL): min/max pivot. */
static int factor_(ccal_kaneko_ws *ws, int n, ccal_real tol, ccal_real *rcond)
{
    int i, j;
    ccal_real pmin = CCAL_R(0), pmax = CCAL_R(0);
    for (i = 0; i < n; i++) {
        if (!(ws->S[n * i + i] > CCAL_R(0))) {
            return 0;
        }
        ws->sc[i] = CCAL_R(1) / ccal_sqrt_(ws->S[n * i + i]);
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            ws->Sf[n * i + j] = ws->S[n * i + j] * ws->sc[i] * ws->sc[j];
        }
    }
    if (!ccal_chol_core_(ws->Sf, n, tol, NULL, &pmin, &pmax)) {
        return 0;
    }
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            ws->Sf[n * i + j] = CCAL_R(0);
        }
    }
    if (rcond != NULL) {
        *rcond = pmin / pmax;
    }
    return 1;
}

/* Solves for the step: dc from the factor, then dp_i = Vi_i (-gp_i - W_i^T dc). */
static void solve_(ccal_kaneko_ws *ws, const ccal_kaneko_problem *pb)
{
    const int nc = pb->ncam, n = NC_ * nc;
    int i, j, a, b;
    for (i = 0; i < n; i++) {
        ws->dc[i] = ws->rhs[i] * ws->sc[i];
    }
    (void)ccal_chol_solve_(ws->Sf, n, ws->dc);
    for (i = 0; i < n; i++) {
        ws->dc[i] *= ws->sc[i];
    }
    for (i = 0; i < pb->nunknown; i++) {
        ccal_real r[3];
        for (b = 0; b < 3; b++) {
            r[b] = -ws->gp[3 * i + b];
        }
        for (j = 0; j < nc; j++) {
            const ccal_real *Wj = ws->W + 21 * (CCAL_MAX_CAMERAS * i + j);
            for (a = 0; a < NC_; a++) {
                for (b = 0; b < 3; b++) {
                    r[b] -= Wj[3 * a + b] * ws->dc[NC_ * j + a];
                }
            }
        }
        for (b = 0; b < 3; b++) {
            const ccal_real *Vi = ws->Vi + 9 * i;
            ws->dp[3 * i + b] = Vi[3 * b] * r[0] + Vi[3 * b + 1] * r[1] + Vi[3 * b + 2] * r[2];
        }
    }
}

static ccal_status done_(ccal_kaneko_result *res, ccal_status s)
{
    res->status = s;
    return s;
}

ccal_status ccal_kaneko_estimate(ccal_kaneko_problem *pb, ccal_kaneko_result *res,
                                 ccal_kaneko_ws *ws, const ccal_refine_cfg *cfg)
{
    ccal_kaneko_count cnt;
    ccal_real cost, ct, lambda, nu = CCAL_R(2), ftol, xtol, floor_cost, rc;
    int max_iter, it, i, j, n, ok;
    ccal_status s;
    CCAL_CHECK_(res != NULL && ws != NULL && problem_ok_(pb));
    CCAL_CHECK_(ccal_lm_cfg_ok_(cfg) && (cfg == NULL || cfg->loss == CCAL_LOSS_L2));
    memset(res, 0, sizeof *res);
    n = NC_ * pb->ncam;
    /* equations against unknowns (§2.2), and every unknown point in two views */
    if (2 * pb->nobs < n + 3 * pb->nunknown) {
        return done_(res, CCAL_E_DEGENERATE);
    }
    (void)ccal_kaneko_feasible(&cnt, pb->nknown, pb->nunknown, pb->ncam);
    if (!cnt.feasible) {
        return done_(res, CCAL_E_DEGENERATE);
    }
    for (i = 0; i < pb->nunknown; i++) {
        unsigned long long seen = 0; /* cameras that observe point i */
        int views = 0;
        for (j = 0; j < pb->nobs; j++) {
            if (pb->obs[j].point == pb->nknown + i) {
                seen |= 1ull << pb->obs[j].cam;
            }
        }
        for (; seen != 0; seen &= seen - 1) {
            views++;
        }
        if (views < 2) {
            return done_(res, CCAL_E_DEGENERATE);
        }
    }
    /* a camera whose observations all fall on one pixel is undetermined
     * (only a camera at infinity fits them) */
    for (j = 0; j < pb->ncam; j++) {
        const ccal_real *first = NULL;
        int differs = 0;
        for (i = 0; i < pb->nobs && !differs; i++) {
            if (pb->obs[i].cam != j) {
                continue;
            }
            if (first == NULL) {
                first = pb->obs[i].uv;
            } else {
                differs = pb->obs[i].uv[0] != first[0] || pb->obs[i].uv[1] != first[1];
            }
        }
        if (!differs) {
            return done_(res, CCAL_E_DEGENERATE);
        }
    }
#if CCAL_REAL_IS_FLOAT
    ccal_lm_settings_(cfg, 200, CCAL_R(1e-6), CCAL_R(1e-6), &max_iter, &ftol, &xtol, &lambda);
#else
    ccal_lm_settings_(cfg, 200, CCAL_R(1e-15), CCAL_R(1e-14), &max_iter, &ftol, &xtol, &lambda);
#endif
    s = build_(ws, &cost, pb);
    if (s != CCAL_OK) {
        return done_(res, s == CCAL_E_DIVERGED ? CCAL_E_INVALID : s);
    }
    res->cost0 = cost;
    if (!reduce_(ws, pb, CCAL_R(0)) || !factor_(ws, n, ccal_rank_tol_(n) * CCAL_R(1e-3), NULL)) {
        res->cost = cost;
        return done_(res, CCAL_E_DEGENERATE);
    }
    floor_cost = CCAL_R(0);
    for (i = 0; i < pb->nobs; i++) {
        ccal_real a = ccal_fabs_(pb->obs[i].uv[0]), b = ccal_fabs_(pb->obs[i].uv[1]);
        floor_cost = a > floor_cost ? a : floor_cost;
        floor_cost = b > floor_cost ? b : floor_cost;
    }
    floor_cost = ccal_floor_cost_(floor_cost, pb->nobs);
    s = CCAL_E_NOT_CONVERGED;
    for (it = 0; it < max_iter; it++) {
        int accepted = 0, small = 1;
        ccal_real pred = CCAL_R(0);
        if (cost <= floor_cost) {
            s = CCAL_OK;
            break;
        }
        res->iterations = it + 1;
        /* damped, the reduced system is positive definite: a factor with
         * a pivot at the rounding gives a wild step, which the cost test
         * refuses like any other */
        ok = reduce_(ws, pb, lambda) && factor_(ws, n, CCAL_R(0), NULL);
        if (ok) {
            ccal_real x[NC_];
            solve_(ws, pb);
            /* predicted decrease of the Gauss-Newton model for the damped
             * step: lambda dx^T diag(N) dx - g^T dx */
            pred = CCAL_R(0);
            for (j = 0; j < pb->ncam; j++) {
                int a;
                const ccal_real *U = ws->U + NC_ * NC_ * j;
                cam_get_(x, &pb->cams[j]);
                for (a = 0; a < NC_; a++) {
                    ccal_real d = ws->dc[NC_ * j + a];
                    pred += lambda * U[NC_ * a + a] * d * d - ws->gc[NC_ * j + a] * d;
                    if (!(ccal_fabs_(d) <= xtol * (ccal_fabs_(x[a]) + xtol))) {
                        small = 0;
                    }
                    x[a] += d;
                }
                cam_set_(&ws->cams_t[j], x);
            }
            for (i = 0; i < 3 * pb->nunknown; i++) {
                ccal_real d = ws->dp[i];
                pred += lambda * ws->V[9 * (i / 3) + 4 * (i % 3)] * d * d - ws->gp[i] * d;
                if (!(ccal_fabs_(d) <= xtol * (ccal_fabs_(pb->Xu[i]) + xtol))) {
                    small = 0;
                }
                ws->Xu_t[i] = pb->Xu[i] + d;
            }
            accepted = cost_(&ct, pb, ws->cams_t, ws->Xu_t) == CCAL_OK && ct < cost;
        }
        if (accepted) {
            /* Nielsen's damping update from the gain ratio */
            ccal_real decrease = cost - ct, rho = (pred > CCAL_R(0)) ? decrease / pred : CCAL_R(1);
            ccal_real t = CCAL_R(2) * rho - CCAL_R(1), f = CCAL_R(1) - t * t * t;
            memcpy(pb->cams, ws->cams_t, sizeof(ccal_kaneko_camera) * (size_t)pb->ncam);
            memcpy(pb->Xu, ws->Xu_t, sizeof(ccal_real) * (size_t)(3 * pb->nunknown));
            lambda *= (f > CCAL_R(1) / CCAL_R(3)) ? f : CCAL_R(1) / CCAL_R(3);
            lambda = (lambda < CCAL_R(1e-15)) ? CCAL_R(1e-15) : lambda;
            nu = CCAL_R(2);
            if (build_(ws, &cost, pb) != CCAL_OK) {
                s = CCAL_E_DIVERGED;
                break;
            }
            if (cost <= floor_cost || decrease <= ftol * (cost + decrease) || small) {
                s = CCAL_OK;
                break;
            }
        } else {
            lambda *= nu;
            nu *= CCAL_R(2);
            if (lambda > CCAL_R(1e12)) {
                s = small ? CCAL_OK : CCAL_E_DIVERGED;
                break;
            }
        }
    }
    res->cost = cost;
    res->rms_px = ccal_sqrt_(cost / (ccal_real)(2 * pb->nobs));
    /* conditioning at the estimate */
    if (reduce_(ws, pb, CCAL_R(0)) && factor_(ws, n, CCAL_R(0), &rc)) {
        res->rcond = rc;
    } else {
        res->rcond = CCAL_R(0);
    }
#if CCAL_REAL_IS_FLOAT
    res->ill_conditioned = res->rcond < CCAL_R(1e-4);
#else
    res->ill_conditioned = res->rcond < CCAL_R(1e-6);
#endif
    return done_(res, s);
}

ccal_status ccal_kaneko_covariance(ccal_real *cov_cam, ccal_real *cov_pts, ccal_real *sigma2,
                                   const ccal_kaneko_problem *pb, ccal_kaneko_ws *ws,
                                   ccal_real sigma_px)
{
    ccal_real cost, s2;
    int n, i, j, l, a, b, c, d;
    CCAL_CHECK_(ws != NULL && problem_ok_(pb) && isfinite(sigma_px) && sigma_px >= CCAL_R(0));
    n = NC_ * pb->ncam;
    CCAL_TRY_(build_(ws, &cost, pb));
    if (sigma_px > CCAL_R(0)) {
        s2 = sigma_px * sigma_px;
    } else {
        int dof = 2 * pb->nobs - n - 3 * pb->nunknown;
        if (dof <= 0) {
            return CCAL_E_DEGENERATE;
        }
        s2 = cost / (ccal_real)dof;
    }
    if (!reduce_(ws, pb, CCAL_R(0)) || !factor_(ws, n, CCAL_R(0), NULL)) {
        return CCAL_E_DEGENERATE;
    }
    /* Sigma_c = S^-1 (into S), scaled back */
    CCAL_TRY_(ccal_chol_inverse_(ws->S, ws->Sf, n));
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            ws->S[n * i + j] *= ws->sc[i] * ws->sc[j];
        }
    }
    if (cov_cam != NULL) {
        for (i = 0; i < n * n; i++) {
            cov_cam[i] = s2 * ws->S[i];
        }
    }
    if (cov_pts != NULL) {
        /* Sigma_p = Vi + Vi W^T Sigma_c W Vi, W = [W_i1; ...; W_ik] (7k x 3) */
        for (i = 0; i < pb->nunknown; i++) {
            const ccal_real *Vi = ws->Vi + 9 * i;
            ccal_real A[9];
            memset(A, 0, sizeof A);
            for (j = 0; j < pb->ncam; j++) {
                const ccal_real *Wj = ws->W + 21 * (CCAL_MAX_CAMERAS * i + j);
                for (l = 0; l < pb->ncam; l++) {
                    const ccal_real *Wl = ws->W + 21 * (CCAL_MAX_CAMERAS * i + l);
                    for (a = 0; a < NC_; a++) {
                        for (b = 0; b < NC_; b++) {
                            ccal_real sab = ws->S[n * (NC_ * j + a) + NC_ * l + b];
                            for (c = 0; c < 3; c++) {
                                for (d = 0; d < 3; d++) {
                                    A[3 * c + d] += Wj[3 * a + c] * sab * Wl[3 * b + d];
                                }
                            }
                        }
                    }
                }
            }
            for (c = 0; c < 3; c++) {
                for (d = 0; d < 3; d++) {
                    ccal_real v = Vi[3 * c + d];
                    int e, f;
                    for (e = 0; e < 3; e++) {
                        for (f = 0; f < 3; f++) {
                            v += Vi[3 * c + e] * A[3 * e + f] * Vi[3 * f + d];
                        }
                    }
                    cov_pts[9 * i + 3 * c + d] = s2 * v;
                }
            }
        }
    }
    if (sigma2 != NULL) {
        *sigma2 = s2;
    }
    return CCAL_OK;
}

ccal_status ccal_kaneko_coarse_angles(ccal_kaneko_camera *cam, ccal_real *cost,
                                      const ccal_kaneko_problem *pb, int camera, int n_theta,
                                      int n_tilt, ccal_real range)
{
    ccal_kaneko_camera best, c;
    ccal_real bestc = CCAL_R(-1);
    int a, b, k, i, used = 0;
    CCAL_CHECK_(cam != NULL && problem_ok_(pb) && camera >= 0 && camera < pb->ncam);
    CCAL_CHECK_(n_theta >= 1 && n_tilt >= 1 && isfinite(range) && range >= CCAL_R(0));
    if ((double)n_theta * (double)n_tilt * (double)n_tilt > 1e6) {
        return CCAL_E_RANGE;
    }
    for (i = 0; i < pb->nobs; i++) {
        used += (pb->obs[i].cam == camera && pb->obs[i].point < pb->nknown);
    }
    if (used == 0) {
        return CCAL_E_DEGENERATE;
    }
    c = pb->cams[camera];
    best = c;
    for (a = 0; a < n_theta; a++) {
        c.theta = -CCAL_PI_ + CCAL_R(2) * CCAL_PI_ * (ccal_real)a / (ccal_real)n_theta;
        for (b = 0; b < n_tilt; b++) {
            c.phi = (n_tilt == 1) ? CCAL_R(0)
                                  : -range + CCAL_R(2) * range * (ccal_real)b / (ccal_real)(n_tilt - 1);
            for (k = 0; k < n_tilt; k++) {
                ccal_real s = CCAL_R(0);
                int behind = 0;
                c.alpha = (n_tilt == 1) ? CCAL_R(0)
                                        : -range + CCAL_R(2) * range * (ccal_real)k / (ccal_real)(n_tilt - 1);
                for (i = 0; i < pb->nobs && !behind; i++) {
                    const ccal_kaneko_obs *o = &pb->obs[i];
                    ccal_real uv[2];
                    if (o->cam != camera || o->point >= pb->nknown) {
                        continue;
                    }
                    if (ccal_kaneko_project(&c, pb->board_centre, pb->Xk + 3 * o->point, uv, NULL,
                                            NULL) != CCAL_OK) {
                        behind = 1;
                        break;
                    }
                    s += (uv[0] - o->uv[0]) * (uv[0] - o->uv[0]) + (uv[1] - o->uv[1]) * (uv[1] - o->uv[1]);
                }
                if (!behind && (bestc < CCAL_R(0) || s < bestc)) {
                    bestc = s;
                    best = c;
                }
            }
        }
    }
    if (bestc < CCAL_R(0)) {
        return CCAL_E_NO_SOLUTION; /* every orientation puts a point behind the camera */
    }
    *cam = best;
    if (cost != NULL) {
        *cost = bestc;
    }
    return CCAL_OK;
}
