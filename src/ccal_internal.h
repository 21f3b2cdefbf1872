/* SPDX-License-Identifier: MIT */
/* Internal helpers shared by the library's modules (not installed). */
#ifndef CCAL_INTERNAL_H
#define CCAL_INTERNAL_H

#include <float.h>
#include <math.h>
#include <stddef.h>

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/lens.h"

/* A literal of type ccal_real: no double arithmetic in float builds. */
#define CCAL_R(x) ((ccal_real)(x))

#if CCAL_REAL_IS_FLOAT
#define ccal_sqrt_ sqrtf
#define ccal_sin_ sinf
#define ccal_cos_ cosf
#define ccal_atan2_ atan2f
#define ccal_tan_ tanf
#define ccal_asin_ asinf
#define ccal_fabs_ fabsf
#define ccal_log_ logf
#define ccal_exp_ expf
#define ccal_lgamma_ lgammaf
#define CCAL_REAL_MIN_ FLT_MIN
#define CCAL_EPS_ FLT_EPSILON
#define CCAL_REAL_MAX_ FLT_MAX
#define CCAL_ORTHO_TOL_ CCAL_R(1e-4)
#define CCAL_GIMBAL_TOL_ CCAL_R(1e-6)
#else
#define ccal_sqrt_ sqrt
#define ccal_sin_ sin
#define ccal_cos_ cos
#define ccal_atan2_ atan2
#define ccal_tan_ tan
#define ccal_asin_ asin
#define ccal_fabs_ fabs
#define ccal_log_ log
#define ccal_exp_ exp
#define ccal_lgamma_ lgamma
#define CCAL_REAL_MIN_ DBL_MIN
#define CCAL_EPS_ DBL_EPSILON
#define CCAL_REAL_MAX_ DBL_MAX
#define CCAL_ORTHO_TOL_ CCAL_R(1e-9)
#define CCAL_GIMBAL_TOL_ CCAL_R(1e-12)
#endif

#define CCAL_PI_ CCAL_R(3.14159265358979323846)

/* Keeps a helper's locals out of its caller's stack frame (the
 * -Wstack-usage bound is per function, inlined callees included). */
#if defined(__GNUC__)
#define CCAL_NOINLINE_ __attribute__((noinline))
#else
#define CCAL_NOINLINE_
#endif

/* Inlines a helper whatever its size, so a constant argument (e.g. "no
 * lens") specialises it. */
#if defined(__GNUC__)
#define CCAL_INLINE_ALWAYS_ __inline__ __attribute__((always_inline))
#else
#define CCAL_INLINE_ALWAYS_ inline
#endif

/* Returns from the calling function with CCAL_E_INVALID when cond fails. */
#define CCAL_CHECK_(cond)                                                      \
    do {                                                                       \
        if (!(cond)) {                                                         \
            return CCAL_E_INVALID;                                             \
        }                                                                      \
    } while (0)

/* Propagates a failing status. */
#define CCAL_TRY_(expr)                                                        \
    do {                                                                       \
        ccal_status ccal_try_s_ = (expr);                                      \
        if (ccal_try_s_ != CCAL_OK) {                                          \
            return ccal_try_s_;                                                \
        }                                                                      \
    } while (0)

/* 1 when all n values are finite: x * 0 is (+-)0 for finite x and NaN for
 * an infinity or NaN, and a sum of zeros cannot overflow (one multiply-add
 * per value, no branch; inline, so the short checks of every call cost a
 * few instructions). */
static inline int ccal_finite_n_(const ccal_real *x, size_t n)
{
    ccal_real z0 = CCAL_R(0), z1 = CCAL_R(0);
    size_t i;
    for (i = 0; i + 1 < n; i += 2) {
        z0 += x[i] * CCAL_R(0);
        z1 += x[i + 1] * CCAL_R(0);
    }
    if (i < n) {
        z0 += x[i] * CCAL_R(0);
    }
    return z0 + z1 == CCAL_R(0);
}

/* A lens of a known model with finite coefficients, the unused ones 0
 * (cheap: no valid-radius search; src/lens.c). */
int ccal_lens_ok_(const ccal_lens *lens);
/* ccal_lens_distort without its input checks (the camera validated the lens
 * when it was prepared and the point is finite) */
ccal_status ccal_lens_distort_(const ccal_lens *lens, const ccal_real xn[2], ccal_real xd[2],
                               ccal_real J_x[4], ccal_real J_k[2 * CCAL_LENS_NK]);

/* 1 when the n x n matrix at C (leading dimension ld) can be a covariance:
 * finite, diagonal >= 0, every |correlation| <= 1 (0.1 % slack for
 * rounding). Not a full positive-semidefiniteness test. */
int ccal_cov_ok_(const ccal_real *C, int n, int ld);

/* Centroid c (d) and scale s of n points p (n,d), d <= 3: s takes their
 * mean distance from c to target (Hartley's normalisation; src/dlt.c).
 * CCAL_E_DEGENERATE when the points coincide. */
ccal_status ccal_normaliser_(ccal_real c[3], ccal_real *s, const ccal_real *p, int n, int d,
                            ccal_real target);

/* 1 when w (n,3) [w_uu, w_uv, w_vv] are finite positive-definite 2 x 2
 * weight matrices, or w is NULL (src/refine.c) */
int ccal_weights_ok_(const ccal_real *w, int n);

/* 3-vector and 3x3 (row-major) kernels; outputs may not alias inputs
 * unless stated. */
void ccal_m3_mul_(ccal_real C[9], const ccal_real A[9], const ccal_real B[9]);
void ccal_m3_mul_at_b_(ccal_real C[9], const ccal_real A[9], const ccal_real B[9]);
void ccal_m3_transpose_(ccal_real At[9], const ccal_real A[9]);
/* y = A x and y = A^T x (y may alias x), the dot and cross products and
 * the length: inline, the inner loops of the closed forms call them per
 * point. */
static inline void ccal_m3_apply_(ccal_real y[3], const ccal_real A[9], const ccal_real x[3])
{
    const ccal_real x0 = x[0], x1 = x[1], x2 = x[2];
    y[0] = A[0] * x0 + A[1] * x1 + A[2] * x2;
    y[1] = A[3] * x0 + A[4] * x1 + A[5] * x2;
    y[2] = A[6] * x0 + A[7] * x1 + A[8] * x2;
}
static inline void ccal_m3_apply_t_(ccal_real y[3], const ccal_real A[9], const ccal_real x[3])
{
    const ccal_real x0 = x[0], x1 = x[1], x2 = x[2];
    y[0] = A[0] * x0 + A[3] * x1 + A[6] * x2;
    y[1] = A[1] * x0 + A[4] * x1 + A[7] * x2;
    y[2] = A[2] * x0 + A[5] * x1 + A[8] * x2;
}
static inline ccal_real ccal_v3_dot_(const ccal_real a[3], const ccal_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void ccal_v3_cross_(ccal_real c[3], const ccal_real a[3], const ccal_real b[3])
{
    const ccal_real c0 = a[1] * b[2] - a[2] * b[1];
    const ccal_real c1 = a[2] * b[0] - a[0] * b[2];
    const ccal_real c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0;
    c[1] = c1;
    c[2] = c2;
}
static inline ccal_real ccal_v3_norm_(const ccal_real a[3])
{
    return ccal_sqrt_(ccal_v3_dot_(a, a));
}
/* Unit eigenvector (du, dv) of the largest eigenvalue of the symmetric 2x2
 * [suu suv; suv svv]; *l1 (may be NULL) receives that eigenvalue. Returns 0
 * when the matrix is zero. */
int ccal_sym2_principal_(ccal_real *du, ccal_real *dv, ccal_real *l1, ccal_real suu, ccal_real suv,
                         ccal_real svv);
/* Left Jacobian of a rotation vector (src/geom.c): d(R X)/dr = -[R X]x Jl. */
void ccal_rotvec_left_jac_(ccal_real Jl[9], const ccal_real r[3]);
/* 1 when R is finite, orthonormal to CCAL_ORTHO_TOL_ and det(R) > 0. */
int ccal_is_rotation_(const ccal_real R[9]);

#endif /* CCAL_INTERNAL_H */
