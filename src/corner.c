/* SPDX-License-Identifier: MIT */
/* Camera rotation from a corner's three edges, and psi / phi (Fukada 1991
 * §4, App. B-D); see ccal/corner.h. */
#include <string.h>

#include "ccal/corner.h"
#include "ccal/geom.h"
#include "ccal_internal.h"

#if CCAL_REAL_IS_FLOAT
#define PARALLEL_TOL_ CCAL_R(1e-5)
#else
#define PARALLEL_TOL_ CCAL_R(1e-9)
#endif

/* angle wrapped to (-pi, pi] */
static ccal_real wrap_pi_(ccal_real a)
{
    while (a > CCAL_PI_) {
        a -= CCAL_R(2) * CCAL_PI_;
    }
    while (a <= -CCAL_PI_) {
        a += CCAL_R(2) * CCAL_PI_;
    }
    return a;
}

ccal_status ccal_corner_edge_direction(ccal_real dir[2], const ccal_real *uv, int n)
{
    /* TLS line through the origin: principal eigenvector of sum p p^T. */
    ccal_real suu = CCAL_R(0), svv = CCAL_R(0), suv = CCAL_R(0), su = CCAL_R(0), sv = CCAL_R(0);
    ccal_real l1, du, dv;
    int k;
    ccal_real scale = CCAL_R(0);
    CCAL_CHECK_(dir != NULL && uv != NULL && n >= 1 && ccal_finite_n_(uv, (size_t)n * 2u));
    for (k = 0; k < 2 * n; k++) {
        scale = ccal_fabs_(uv[k]) > scale ? ccal_fabs_(uv[k]) : scale;
    }
    if (!(scale > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    /* moments of the points scaled to at most 1: no overflow, the same line */
    for (k = 0; k < n; k++) {
        ccal_real a = uv[2 * k] / scale, b = uv[2 * k + 1] / scale;
        suu += a * a;
        svv += b * b;
        suv += a * b;
        su += a;
        sv += b;
    }
    if (!ccal_sym2_principal_(&du, &dv, &l1, suu, suv, svv) || !(l1 > CCAL_R(0))) {
        return CCAL_E_DEGENERATE;
    }
    /* orient towards the points (their sum; the projection on the line) */
    if (du * su + dv * sv < CCAL_R(0)) {
        du = -du;
        dv = -dv;
    }
    dir[0] = du;
    dir[1] = dv;
    return CCAL_OK;
}

/* Unit measured directions and the smallest |sin| between two of them. */
static ccal_status unit_dirs_(ccal_real d[6], ccal_real *min_sine, const ccal_real dirs[6])
{
    int i, j;
    ccal_real m = CCAL_R(1);
    CCAL_CHECK_(dirs != NULL && ccal_finite_n_(dirs, 6));
    for (i = 0; i < 3; i++) {
        ccal_real n = ccal_sqrt_(dirs[2 * i] * dirs[2 * i] + dirs[2 * i + 1] * dirs[2 * i + 1]);
        ccal_real scale = ccal_fabs_(dirs[2 * i]) + ccal_fabs_(dirs[2 * i + 1]);
        if (!(n > CCAL_R(0)) || !(scale > CCAL_R(0))) {
            return CCAL_E_DEGENERATE; /* an axis of zero length */
        }
        d[2 * i] = dirs[2 * i] / n;
        d[2 * i + 1] = dirs[2 * i + 1] / n;
    }
    for (i = 0; i < 3; i++) {
        for (j = i + 1; j < 3; j++) {
            ccal_real s = ccal_fabs_(d[2 * i] * d[2 * j + 1] - d[2 * i + 1] * d[2 * j]);
            if (s < m) {
                m = s;
            }
        }
    }
    *min_sine = m;
    if (m < PARALLEL_TOL_) {
        return CCAL_E_DEGENERATE; /* two axis images parallel */
    }
    return CCAL_OK;
}

/* Fills a candidate's predicted directions (at an image point (u0, v0),
 * focal f; u0 = v0 = 0 for image 4) and its min_cos against d. */
static void score_candidate_(ccal_corner_candidate *c, const ccal_real d[6], ccal_real u0,
                             ccal_real v0, ccal_real f)
{
    int i;
    c->min_cos = CCAL_R(2);
    for (i = 0; i < 3; i++) {
        /* world axis i in camera coordinates: column i of R; its image
         * direction at the corner is (c_x - u0 c_z/f, c_y - v0 c_z/f) */
        ccal_real px = c->R[i], py = c->R[3 + i], pz = c->R[6 + i], n, cs;
        if (f > CCAL_R(0)) {
            px -= u0 * pz / f;
            py -= v0 * pz / f;
        }
        n = ccal_sqrt_(px * px + py * py);
        if (n > CCAL_R(0)) {
            px /= n;
            py /= n;
        }
        c->proj[2 * i] = px;
        c->proj[2 * i + 1] = py;
        cs = px * d[2 * i] + py * d[2 * i + 1];
        if (cs < c->min_cos) {
            c->min_cos = cs;
        }
    }
}

/* Picks the candidate whose predicted directions all match. */
static ccal_status choose_(ccal_corner_rotation_t *out)
{
    int k, best = -1;
    ccal_real runner = CCAL_R(-2);
    for (k = 0; k < out->ncand; k++) {
        if (best < 0 || out->cand[k].min_cos > out->cand[best].min_cos) {
            best = k;
        }
    }
    if (best < 0 || !(out->cand[best].min_cos > CCAL_R(0))) {
        return CCAL_E_NO_SOLUTION;
    }
    for (k = 0; k < out->ncand; k++) {
        if (k != best && out->cand[k].min_cos > runner) {
            runner = out->cand[k].min_cos;
        }
    }
    out->chosen = best;
    memcpy(out->R, out->cand[best].R, sizeof out->R);
    out->alpha = out->cand[best].alpha;
    out->beta = out->cand[best].beta;
    out->gamma = out->cand[best].gamma;
    out->sign_margin = out->cand[best].min_cos;
    out->runner_up = runner;
    return CCAL_OK;
}

ccal_status ccal_corner_rotation(ccal_corner_rotation_t *out, const ccal_real dirs[6])
{
    ccal_corner_rotation_t *r = out; /* written in place: it is large */
    ccal_real a[3], b[3], K1, K2, K3, K4, t2, tb, sa, a0, b0, g0, g1, bs[4], as[4];
    int i, k;
    CCAL_CHECK_(out != NULL);
    memset(r, 0, sizeof *r);
    CCAL_TRY_(unit_dirs_(r->dirs, &r->min_sine, dirs));
    /* line through the origin along d: a u + b v = 0 with (a, b) = (d_v, -d_u) */
    for (i = 0; i < 3; i++) {
        a[i] = r->dirs[2 * i + 1];
        b[i] = -r->dirs[2 * i];
    }
    K1 = a[0] * a[1] + b[0] * b[1];
    K2 = a[1] * b[2] - a[2] * b[1];
    K3 = a[1] * a[2] + b[1] * b[2];
    K4 = a[0] * b[1] - a[1] * b[0];
    /* (B5), denominator corrected: tan^2 b = K1 K2 / (K3 K4) */
    if (ccal_fabs_(K3) < PARALLEL_TOL_) {
        return CCAL_E_DEGENERATE; /* beta = +-90 deg: (B6) undefined */
    }
    t2 = (K1 * K2) / (K3 * K4);
    if (!(t2 >= CCAL_R(0)) || !isfinite(t2)) {
        return CCAL_E_NO_SOLUTION;
    }
    tb = ccal_sqrt_(t2);
    /* (B6) sin a = tan b (a2 a3 + b2 b3) / (a2 b3 - a3 b2) */
    sa = tb * K3 / K2;
    if (!(ccal_fabs_(sa) <= CCAL_R(1))) {
        return CCAL_E_NO_SOLUTION;
    }
    a0 = ccal_asin_(sa);
    b0 = ccal_atan2_(tb, CCAL_R(1));
    /* (B4) tan g = -b2 / a2, principal value in (-pi/2, pi/2] */
    g0 = ccal_atan2_(-b[1], a[1]);
    if (g0 > CCAL_PI_ / CCAL_R(2)) {
        g0 -= CCAL_PI_;
    } else if (g0 <= -CCAL_PI_ / CCAL_R(2)) {
        g0 += CCAL_PI_;
    }
    g1 = wrap_pi_(g0 - CCAL_PI_);
    /* A1..A4 with g0, A5..A8 with g0 - pi (App. B) */
    bs[0] = b0;
    bs[1] = wrap_pi_(b0 - CCAL_PI_);
    bs[2] = -b0;
    bs[3] = wrap_pi_(-b0 + CCAL_PI_);
    as[0] = a0;
    as[1] = a0;
    as[2] = -a0;
    as[3] = -a0;
    r->ncand = 8;
    for (k = 0; k < 8; k++) {
        ccal_corner_candidate *c = &r->cand[k];
        c->alpha = as[k % 4];
        c->beta = bs[k % 4];
        c->gamma = (k < 4) ? g0 : g1;
        CCAL_TRY_(ccal_fukada_rot(c->R, c->alpha, c->beta, c->gamma));
        score_candidate_(c, r->dirs, CCAL_R(0), CCAL_R(0), CCAL_R(0));
    }
    CCAL_TRY_(choose_(r));
    return CCAL_OK;
}

static void normalise3_(ccal_real v[3])
{
    ccal_real n = ccal_sqrt_(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
}

ccal_status ccal_corner_rotation_known_f(ccal_corner_rotation_t *out, const ccal_real corner_uv[2],
                                         const ccal_real dirs[6], ccal_real f)
{
    ccal_corner_rotation_t *r = out; /* written in place: it is large */
    ccal_real N[9], e1[3], e2[3], p2, q2, p3, q3, g, A, B, C, R, x0, dx;
    int i, k, s;
    CCAL_CHECK_(out != NULL && corner_uv != NULL && ccal_finite_n_(corner_uv, 2));
    CCAL_CHECK_(isfinite(f) && f > CCAL_R(0));
    memset(r, 0, sizeof *r);
    CCAL_TRY_(unit_dirs_(r->dirs, &r->min_sine, dirs));
    /* eq (15): N_i = [a, b, c/f] for the line a u + b v + c = 0 through the
     * corner along d_i */
    for (i = 0; i < 3; i++) {
        ccal_real a = r->dirs[2 * i + 1], b = -r->dirs[2 * i];
        N[3 * i] = a;
        N[3 * i + 1] = b;
        N[3 * i + 2] = -(a * corner_uv[0] + b * corner_uv[1]) / f;
        normalise3_(N + 3 * i);
    }
    /* basis (e1, e2) of the plane perpendicular to N1 */
    if (ccal_fabs_(N[0]) < CCAL_R(0.9)) {
        ccal_real x[3] = {CCAL_R(1), CCAL_R(0), CCAL_R(0)};
        ccal_v3_cross_(e1, N, x);
    } else {
        ccal_real y[3] = {CCAL_R(0), CCAL_R(1), CCAL_R(0)};
        ccal_v3_cross_(e1, N, y);
    }
    normalise3_(e1);
    ccal_v3_cross_(e2, N, e1);
    normalise3_(e2);
    p2 = ccal_v3_dot_(e1, N + 3);
    q2 = ccal_v3_dot_(e2, N + 3);
    p3 = ccal_v3_dot_(e1, N + 6);
    q3 = ccal_v3_dot_(e2, N + 6);
    g = ccal_v3_dot_(N + 3, N + 6);
    /* (p2 cos t + q2 sin t)(p3 cos t + q3 sin t) = g  <=>
     * A cos 2t + B sin 2t + C = 0 */
    A = CCAL_R(0.5) * (p2 * p3 - q2 * q3);
    B = CCAL_R(0.5) * (p2 * q3 + q2 * p3);
    C = CCAL_R(0.5) * (p2 * p3 + q2 * q3) - g;
    R = ccal_sqrt_(A * A + B * B);
    if (!(R > CCAL_R(0)) || ccal_fabs_(C) > R) {
        return CCAL_E_NO_SOLUTION;
    }
    x0 = ccal_atan2_(B, A);
    dx = ccal_atan2_(ccal_sqrt_((CCAL_R(1) - (C / R) * (C / R)) > CCAL_R(0)
                                    ? CCAL_R(1) - (C / R) * (C / R)
                                    : CCAL_R(0)),
                     -C / R); /* acos(-C/R) */
    r->ncand = 0;
    for (k = 0; k < 4; k++) {
        /* 2t = x0 +- dx; t and t + pi */
        ccal_real t = CCAL_R(0.5) * (x0 + ((k & 1) ? -dx : dx)) + ((k & 2) ? CCAL_PI_ : CCAL_R(0));
        ccal_real c1[3], c2r[3], n2;
        for (i = 0; i < 3; i++) {
            c1[i] = ccal_cos_(t) * e1[i] + ccal_sin_(t) * e2[i];
        }
        ccal_v3_cross_(c2r, N + 3, c1); /* perpendicular to N2 and c1 */
        n2 = ccal_v3_norm_(c2r);
        if (!(n2 > PARALLEL_TOL_)) {
            return CCAL_E_DEGENERATE;
        }
        for (s = 0; s < 2; s++) {
            ccal_corner_candidate *c = &r->cand[r->ncand];
            ccal_real sg = s ? CCAL_R(-1) : CCAL_R(1), c2[3], c3[3];
            for (i = 0; i < 3; i++) {
                c2[i] = sg * c2r[i] / n2;
            }
            ccal_v3_cross_(c3, c1, c2);
            /* columns: world axes in camera coordinates */
            for (i = 0; i < 3; i++) {
                c->R[3 * i] = c1[i];
                c->R[3 * i + 1] = c2[i];
                c->R[3 * i + 2] = c3[i];
            }
            CCAL_TRY_(ccal_fukada_angles(&c->alpha, &c->beta, &c->gamma, c->R));
            score_candidate_(c, r->dirs, corner_uv[0], corner_uv[1], f);
            r->ncand++;
        }
    }
    CCAL_TRY_(choose_(r));
    return CCAL_OK;
}

ccal_status ccal_corner_r1w(ccal_real R1w[9], const ccal_real R4w[9], ccal_real psi, ccal_real phi,
                            ccal_real nu, ccal_real mu)
{
    ccal_real R43[9], Rmn[9], T[9];
    CCAL_CHECK_(R1w != NULL && R4w != NULL && ccal_finite_n_(R4w, 9));
    CCAL_TRY_(ccal_fukada_rot(R43, phi, psi, CCAL_R(0)));
    CCAL_TRY_(ccal_fukada_rot(Rmn, mu, nu, CCAL_R(0)));
    /* eq (20): inverses of rotations are transposes */
    ccal_m3_mul_at_b_(T, R43, R4w);
    ccal_m3_mul_at_b_(R1w, Rmn, T);
    return CCAL_OK;
}

/* Roots of P cos x + Q sin x = S in (-pi, pi]: x = d +- acos(S/R),
 * d = atan2(Q, P). Returns 0 when there is none. */
static int trig_roots_(ccal_real roots[2], ccal_real P, ccal_real Q, ccal_real S)
{
    ccal_real R = ccal_sqrt_(P * P + Q * Q), c, d, w;
    if (!(R > CCAL_R(0))) {
        return 0;
    }
    c = S / R;
    if (c > CCAL_R(1) || c < CCAL_R(-1)) {
        return 0;
    }
    d = ccal_atan2_(Q, P);
    w = ccal_atan2_(ccal_sqrt_(CCAL_R(1) - c * c), c);
    roots[0] = wrap_pi_(d + w);
    roots[1] = wrap_pi_(d - w);
    return 2;
}

ccal_status ccal_corner_psi_from_trials(ccal_corner_psi_t *out, ccal_real u3, ccal_real v3,
                                        const ccal_real trial[6])
{
    ccal_corner_psi_t r;
    ccal_real cA, sA, cB, sB, aA, aB, det, P, roots[2], lhs;
    int k;
    CCAL_CHECK_(out != NULL && trial != NULL && isfinite(u3) && isfinite(v3));
    CCAL_CHECK_(ccal_finite_n_(trial, 6));
    if (v3 == CCAL_R(0) || trial[2] == CCAL_R(0) || trial[5] == CCAL_R(0) ||
        trial[0] == CCAL_R(0) || trial[3] == CCAL_R(0) || trial[0] == trial[3]) {
        return CCAL_E_DEGENERATE;
    }
    memset(&r, 0, sizeof r);
    cA = ccal_cos_(trial[0]);
    sA = ccal_sin_(trial[0]);
    cB = ccal_cos_(trial[3]);
    sB = ccal_sin_(trial[3]);
    /* (C6): (1 - cos d) x1 + sin d x2 = cos d u3/v3 - u/v, for d = A, B */
    aA = cA * u3 / v3 - trial[1] / trial[2];
    aB = cB * u3 / v3 - trial[4] / trial[5];
    det = (CCAL_R(1) - cA) * sB - (CCAL_R(1) - cB) * sA;
    if (!(ccal_fabs_(det) > CCAL_EPS_ * CCAL_R(16))) {
        return CCAL_E_DEGENERATE;
    }
    r.x1 = (aA * sB - aB * sA) / det; /* (C7) */
    r.x2 = ((CCAL_R(1) - cA) * aB - (CCAL_R(1) - cB) * aA) / det;
    /* (C9) */
    lhs = CCAL_R(1) / trial[2] - CCAL_R(1) / trial[5];
    if (lhs == CCAL_R(0)) {
        return CCAL_E_DEGENERATE;
    }
    P = u3 / v3 + r.x1;
    r.f3 = (P * (sA - sB) + r.x2 * (cA - cB)) / lhs;
    /* X_A = 0 for the pan psi: P cos psi - x2 sin psi = x1 */
    if (trig_roots_(roots, P, -r.x2, r.x1) == 0) {
        return CCAL_E_NO_SOLUTION;
    }
    r.roots[0] = roots[0];
    r.roots[1] = roots[1];
    r.nmatch = 0;
    r.psi = CCAL_R(0);
    for (k = 0; k < 2; k++) {
        int match = (u3 == CCAL_R(0)) || ((roots[k] < CCAL_R(0)) == (u3 < CCAL_R(0)));
        if (match) {
            if (r.nmatch == 0 || ccal_fabs_(roots[k]) < ccal_fabs_(r.psi)) {
                r.psi = roots[k];
            }
            r.nmatch++;
        }
    }
    if (r.nmatch == 0) {
        return CCAL_E_NO_SOLUTION;
    }
    if (!(isfinite(r.psi) && isfinite(r.f3) && isfinite(r.x1) && isfinite(r.x2) && ccal_finite_n_(r.roots, 2))) {
        return CCAL_E_RANGE; /* the trial data overflow the solve */
    }
    *out = r;
    return CCAL_OK;
}

ccal_status ccal_corner_phi_from_trials(ccal_corner_phi_t *out, ccal_real vM, ccal_real f3,
                                        const ccal_real trial[4])
{
    ccal_corner_phi_t r;
    ccal_real y, m[2][3], det, roots[2];
    int k;
    CCAL_CHECK_(out != NULL && trial != NULL && isfinite(vM) && isfinite(f3) && f3 > CCAL_R(0));
    CCAL_CHECK_(ccal_finite_n_(trial, 4));
    if (trial[0] == CCAL_R(0) || trial[2] == CCAL_R(0) || trial[0] == trial[2]) {
        return CCAL_E_DEGENERATE;
    }
    memset(&r, 0, sizeof r);
    y = vM / f3; /* (D2): Y_M / Z_M */
    for (k = 0; k < 2; k++) {
        /* (D3)-(D4), derived: a [f(1-c) - v s] + b [-f s - v(1-c)]
         *                     = f (y c + s) + v (y s - c) */
        ccal_real c = ccal_cos_(trial[2 * k]), s = ccal_sin_(trial[2 * k]), v = trial[2 * k + 1];
        m[k][0] = f3 * (CCAL_R(1) - c) - v * s;
        m[k][1] = -f3 * s - v * (CCAL_R(1) - c);
        m[k][2] = f3 * (y * c + s) + v * (y * s - c);
    }
    det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if (!(ccal_fabs_(det) > CCAL_EPS_ * CCAL_R(16) * (ccal_fabs_(m[0][0] * m[1][1]) +
                                                        ccal_fabs_(m[0][1] * m[1][0])))) {
        return CCAL_E_DEGENERATE;
    }
    r.a = (m[0][2] * m[1][1] - m[1][2] * m[0][1]) / det;
    r.b = (m[0][0] * m[1][2] - m[1][0] * m[0][2]) / det;
    /* Y_C = 0 for the tilt phi: (y + a) cos phi + (1 + b) sin phi = a */
    if (trig_roots_(roots, y + r.a, CCAL_R(1) + r.b, r.a) == 0) {
        return CCAL_E_NO_SOLUTION;
    }
    r.nroots = 0;
    r.nmatch = 0;
    for (k = 0; k < 2; k++) {
        ccal_real ph = roots[k];
        if (ccal_fabs_(ph) > CCAL_PI_ / CCAL_R(2)) {
            continue; /* phi in [-pi/2, pi/2] */
        }
        r.roots[r.nroots++] = ph;
        if (vM == CCAL_R(0) || ((ph < CCAL_R(0)) != (vM < CCAL_R(0)))) {
            if (r.nmatch == 0 || ccal_fabs_(ph) < ccal_fabs_(r.phi)) {
                r.phi = ph;
            }
            r.nmatch++;
        }
    }
    if (r.nmatch == 0) {
        return CCAL_E_NO_SOLUTION;
    }
    *out = r;
    return CCAL_OK;
}

ccal_status ccal_corner_psi_phi_known_f(ccal_real *psi, ccal_real *phi, ccal_real u3, ccal_real v3,
                                        ccal_real f3)
{
    ccal_real ps, vM, den;
    CCAL_CHECK_(psi != NULL && phi != NULL && isfinite(u3) && isfinite(v3) && isfinite(f3) &&
                f3 > CCAL_R(0));
    ps = ccal_atan2_(u3, f3); /* X cos psi - Z sin psi = 0 */
    den = u3 * ccal_sin_(ps) + f3 * ccal_cos_(ps);
    vM = f3 * v3 / den;
    *psi = ps;
    *phi = ccal_atan2_(-vM, f3); /* eq (21) */
    return CCAL_OK;
}
