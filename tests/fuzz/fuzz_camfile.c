/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the tools' camera files (tools/camera_file.c, OpenCV
 * and ROS YAML through libyaml). Properties of an accepted file: a camera
 * that ccal_camera_prepare accepts, a known lens model, an image size in
 * 0..1000000; with a pose, the world origin projects to finite pixels or
 * gets BEHIND / RANGE. */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "camera_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    camfile cf;
    ccal_camera_prep prep;
    char *buf = malloc(size + 1);
    int ok;
    if (buf == NULL) {
        return 0;
    }
    memcpy(buf, data, size);
    buf[size] = '\0';
    ok = camfile_parse(&cf, "fuzz", "fuzz", buf, size) == 0;
    free(buf);
    if (!ok) {
        return 0;
    }
    FUZZ_REQUIRE(ccal_camera_prepare(&prep, &cf.cam) == CCAL_OK);
    FUZZ_REQUIRE(ccal_lens_ncoef(cf.cam.lens.model) >= 0);
    FUZZ_REQUIRE(cf.cam.width >= 0 && cf.cam.width <= 1000000 && cf.cam.height >= 0 &&
                 cf.cam.height <= 1000000);
    if (cf.has_pose) {
        const ccal_real X[3] = {0, 0, 0};
        ccal_real uv[2];
        ccal_status st = ccal_camera_project_prepared(&prep, X, uv, NULL, NULL, NULL);
        FUZZ_REQUIRE(st == CCAL_OK || st == CCAL_E_BEHIND || st == CCAL_E_RANGE);
        if (st == CCAL_OK) {
            FUZZ_REQUIRE(isfinite(uv[0]) && isfinite(uv[1]));
        }
    }
    return 0;
}
