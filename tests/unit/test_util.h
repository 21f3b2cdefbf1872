/* SPDX-License-Identifier: MIT */
/* Helpers shared by the unit tests: tolerances per precision, a seeded
 * generator, and closeness assertions that report the numbers. */
#ifndef CCAL_TEST_UTIL_H
#define CCAL_TEST_UTIL_H

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <setjmp.h>
#include <cmocka.h>

#include "ccal/config.h"

/* Tolerance chosen per precision: TOL(double_value, float_value); EPS is
 * the unit roundoff's double (machine epsilon) of the precision built, for
 * bounds derived as (condition number) x EPS. */
#if CCAL_REAL_IS_FLOAT
#define TOL(d, f) (f)
#define EPS ((double)FLT_EPSILON)
#else
#define TOL(d, f) (d)
#define EPS DBL_EPSILON
#endif

/* Monte Carlo runs: n, or a fifth of n where each run costs far more
 * (TEST_MC_SLOW: the emulated and the sanitized builds, tests/meson.build);
 * a test's bounds follow its count */
#ifdef TEST_MC_SLOW
#define TEST_MC_RUNS(n) ((n) / 5)
#else
#define TEST_MC_RUNS(n) (n)
#endif

/* Tolerances as bounds in units of the precision's roundoff, the same
 * expression in both precisions (the float bound follows from the double
 * one by the ratio of the epsilons):
 *   TOLK(k)    k EPS: a rounding-dominated result, k its error growth (the
 *              computation's condition number times its operation count);
 *              used relative to max(1, |expected|) (assert_near_rel);
 *   TOLP(p, k) p + k EPS: a precision-independent part p (the digits a
 *              paper printed, a truncation) plus roundoff, in the check's
 *              own scale.
 * Each k was set from the largest error the suites see in either precision
 * (scripts/tol-audit.py logs them), times 8, rounded up on the 1-2-5 scale;
 * a float k far from the double one would mean the error is not roundoff. */
#define TOLK(k) ((double)(k) * EPS)
#define TOLP(p, k) ((double)(p) + (double)(k) * EPS)

/* Central difference (f(x+h) - f(x-h)) / 2h against an analytic
 * derivative, f bounded by u and its third derivative by d3 (per unit of
 * x): rounding EPS u / h, truncation h^2 d3 / 6, times 8 for the roundoff
 * of the analytic side. The steps h used with it are near the optimum
 * EPS^(1/3) (6e-6 double, 4.9e-3 float), as TOL(1e-6, 1e-2). */
#define FD_TOL(h, u, d3) (8.0 * (EPS * (double)(u) / (h) + (h) * (h) * (double)(d3) / 6.0))

#define PI_D 3.14159265358979323846

/* With CCAL_TOL_LOG set, every closeness check appends "file line |diff|
 * tol |expected|" to that file (scripts/tol-audit.py reads it: how much of
 * each tolerance the precision uses). */
static inline void test_tol_log_(const char *file, int line, double d, double t, double b)
{
    static FILE *f;
    static int tried;
    if (!tried) {
        const char *p = getenv("CCAL_TOL_LOG");
        tried = 1;
        f = (p != NULL && *p != '\0') ? fopen(p, "a") : NULL;
        if (f != NULL) {
            (void)setvbuf(f, NULL, _IOLBF, 0); /* one append per line: test programs run in parallel */
        }
    }
    if (f != NULL) {
        (void)fprintf(f, "%s %d %.3e %.3e %.3e\n", file, line, d, t, b);
    }
}

/* |a - b| <= tol, printing both on failure. */
#define assert_near(a, b, tol)                                                          \
    do {                                                                                \
        double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                  \
        test_tol_log_(__FILE__, __LINE__, fabs(a_ - b_), t_, fabs(b_));                 \
        if (!(fabs(a_ - b_) <= t_)) {                                                   \
            fail_msg("%s = %.17g, expected %.17g (|diff| %.3g > tol %.3g)", #a, a_, b_, \
                     fabs(a_ - b_), t_);                                                \
        }                                                                               \
    } while (0)

/* |a - b| <= tol * max(1, |b|) */
#define assert_near_rel(a, b, tol)                                                      \
    do {                                                                                \
        double b0_ = (double)(b);                                                       \
        assert_near(a, b0_, (double)(tol) * (fabs(b0_) > 1.0 ? fabs(b0_) : 1.0));       \
    } while (0)

#define assert_status(expr, expected) assert_int_equal((int)(expr), (int)(expected))

/* xorshift64*: deterministic across targets. */
typedef struct test_rng {
    uint64_t s;
} test_rng;

static inline double test_uniform(test_rng *r) /* [0, 1) */
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (double)((r->s * UINT64_C(2685821657736338717)) >> 11) * (1.0 / 9007199254740992.0);
}

static inline double test_range(test_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * test_uniform(r);
}

/* standard normal deviate (Box-Muller) */
static inline double test_gauss(test_rng *r)
{
    double u1 = test_uniform(r), u2 = test_uniform(r);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

#endif /* CCAL_TEST_UTIL_H */
