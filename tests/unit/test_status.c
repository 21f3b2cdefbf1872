/* SPDX-License-Identifier: MIT */
#include <string.h>

#include "test_util.h"
#include "ccal/status.h"

static void test_every_status_has_distinct_name(void **state)
{
    static const ccal_status all[] = {CCAL_OK, CCAL_E_INVALID, CCAL_E_DEGENERATE,
                                      CCAL_E_NOT_CONVERGED, CCAL_E_RANGE, CCAL_E_NO_SOLUTION,
                                      CCAL_E_IO, CCAL_E_TIMEOUT, CCAL_E_FRAME,
                                      CCAL_E_DIVERGED, CCAL_E_BEHIND};
    size_t n = sizeof all / sizeof all[0], i, j;
    (void)state;
    assert_int_equal(CCAL_OK, 0);
    for (i = 0; i < n; i++) {
        const char *s = ccal_status_str(all[i]);
        assert_non_null(s);
        assert_string_not_equal(s, "unknown status");
        if (i > 0) {
            assert_true(all[i] < 0);
        }
        for (j = 0; j < i; j++) {
            assert_string_not_equal(s, ccal_status_str(all[j]));
        }
    }
    assert_string_equal(ccal_status_str(CCAL_OK), "ok");
    assert_string_equal(ccal_status_str(CCAL_E_DEGENERATE), "degenerate geometry");
}

static void test_unknown_status(void **state)
{
    (void)state;
    assert_string_equal(ccal_status_str((ccal_status)1), "unknown status");
    assert_string_equal(ccal_status_str((ccal_status)-1000), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_status_has_distinct_name),
        cmocka_unit_test(test_unknown_status),
    };
    return cmocka_run_group_tests_name("status", tests, NULL, NULL);
}
