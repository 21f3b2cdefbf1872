/* Helpers shared by the unit tests: tolerances per precision, a seeded
 * generator, and closeness assertions that report the numbers. */
#ifndef CCAL_TEST_UTIL_H
#define CCAL_TEST_UTIL_H

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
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

#define PI_D 3.14159265358979323846

/* |a - b| <= tol, printing both on failure. */
#define assert_near(a, b, tol)                                                          \
    do {                                                                                \
        double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                  \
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
