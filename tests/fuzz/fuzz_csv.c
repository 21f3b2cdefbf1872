/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the host tools' CSV reader (tools/csv.c). Properties of
 * an accepted table: a header of 1..64 named columns; every cell present,
 * without commas or surrounding blanks; source lines strictly increasing;
 * csv_double and csv_int agree with strtod/strtol on every cell and give
 * only finite numbers; csv_free leaves an empty table. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fuzz_text(data, size);
    csv_table t;
    size_t r;
    int c, rc;
    if (f == NULL) {
        return 0;
    }
    rc = csv_read_stream(&t, f, "fuzz");
    fclose(f);
    if (rc != 0) {
        FUZZ_REQUIRE(t.header == NULL && t.cells == NULL && t.path == NULL);
        return 0;
    }
    FUZZ_REQUIRE(t.header != NULL && t.ncols >= 1 && t.ncols <= 64);
    for (c = 0; c < (int)t.ncols; c++) {
        FUZZ_REQUIRE(t.header[c] != NULL && strchr(t.header[c], ',') == NULL);
    }
    for (r = 0; r < t.nrows; r++) {
        FUZZ_REQUIRE(t.lineno[r] >= 2 && (r == 0 || t.lineno[r] > t.lineno[r - 1]));
        for (c = 0; c < (int)t.ncols; c++) {
            const char *s = csv_cell(&t, r, c);
            size_t n = strlen(s);
            double v;
            int iv;
            char *e;
            FUZZ_REQUIRE(strchr(s, ',') == NULL);
            FUZZ_REQUIRE(n == 0 || (s[0] != ' ' && s[0] != '\t' && s[n - 1] != ' ' && s[n - 1] != '\t'));
            if (csv_double(&t, r, c, &v) == 0) {
                FUZZ_REQUIRE(isfinite(v) && v == strtod(s, NULL));
            }
            if (csv_int(&t, r, c, -1000, 1000, &iv) == 0) {
                errno = 0;
                FUZZ_REQUIRE(iv == strtol(s, &e, 10) && *e == '\0' && iv >= -1000 && iv <= 1000);
            }
        }
    }
    csv_free(&t);
    FUZZ_REQUIRE(t.header == NULL && t.cells == NULL && t.nrows == 0);
    return 0;
}
