/* SPDX-License-Identifier: MIT */
/* libFuzzer target: ccal-serial's scene file (tools/scene_file.c).
 * Properties of an accepted scene: a camera that ccal_camera_prepare
 * accepts; 3..MAX_MARKS marks with unique ids in 0..65534 and finite
 * positions; projecting each mark gives OK with finite pixels, or BEHIND. */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "scene_file.h"

static scene sc;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fuzz_text(data, size);
    ccal_camera_prep prep;
    int k, m, ok;
    if (f == NULL) {
        return 0;
    }
    ok = scene_file_read(&sc, f, "fuzz");
    fclose(f);
    if (!ok) {
        return 0;
    }
    FUZZ_REQUIRE(ccal_camera_prepare(&prep, &sc.cam) == CCAL_OK);
    FUZZ_REQUIRE(sc.n >= 3 && sc.n <= MAX_MARKS);
    for (k = 0; k < sc.n; k++) {
        ccal_real uv[2];
        ccal_status st;
        FUZZ_REQUIRE(sc.id[k] >= 0 && sc.id[k] <= 65534);
        for (m = 0; m < k; m++) {
            FUZZ_REQUIRE(sc.id[m] != sc.id[k]);
        }
        FUZZ_REQUIRE(isfinite(sc.X[3 * k]) && isfinite(sc.X[3 * k + 1]) && isfinite(sc.X[3 * k + 2]));
        st = ccal_camera_project_prepared(&prep, sc.X + 3 * k, uv, NULL, NULL, NULL);
        FUZZ_REQUIRE(st == CCAL_OK || st == CCAL_E_BEHIND);
        if (st == CCAL_OK) {
            FUZZ_REQUIRE(isfinite(uv[0]) && isfinite(uv[1]));
        }
    }
    return 0;
}
