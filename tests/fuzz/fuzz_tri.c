/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the ccal-triangulate input file (tools/tri_file.c).
 * Properties of an accepted file: counts within the tables; every number
 * finite; camera, point and track references resolved; no two observations
 * of one point by one camera and no two track observations of one (track,
 * camera, frame); names unique; the library's feasibility count accepts it. */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "tri_file.h"

static tri_input in;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fuzz_text(data, size);
    ccal_kaneko_count cnt;
    int k, m, rc;
    if (f == NULL) {
        return 0;
    }
    rc = tri_file_read(&in, f, "fuzz");
    fclose(f);
    if (rc != 0) {
        return 0;
    }
    FUZZ_REQUIRE(in.ncam >= 0 && in.ncam <= MAXCAM && in.nknown >= 0 && in.nknown <= MAXKNOWN);
    FUZZ_REQUIRE(in.nunk >= 0 && in.nunk <= MAXUNK && in.nobs >= 0 && in.nobs <= MAXOBS);
    FUZZ_REQUIRE(in.ntrk >= 0 && in.ntrk <= MAXTRK && in.ntobs >= 0 && in.ntobs <= MAXTOBS);
    FUZZ_REQUIRE(isfinite(in.board_centre) && isfinite(in.sigma_px));
    for (k = 0; k < in.ncam; k++) {
        FUZZ_REQUIRE(memchr(in.cam_name[k], '\0', NAMELEN) != NULL);
        for (m = 0; m < k; m++) {
            FUZZ_REQUIRE(strcmp(in.cam_name[m], in.cam_name[k]) != 0);
        }
    }
    for (k = 0; k < 3 * in.nknown; k++) {
        FUZZ_REQUIRE(isfinite(in.Xk[k]));
    }
    for (k = 0; k < 3 * in.nunk; k++) {
        FUZZ_REQUIRE(isfinite(in.Xu[k]));
    }
    for (k = 0; k < in.nobs; k++) {
        const ccal_kaneko_obs *o = &in.obs[k];
        FUZZ_REQUIRE(o->cam >= 0 && o->cam < in.ncam);
        FUZZ_REQUIRE(o->point >= 0 && o->point < in.nknown + in.nunk);
        FUZZ_REQUIRE(isfinite(o->uv[0]) && isfinite(o->uv[1]));
        for (m = 0; m < k; m++) {
            FUZZ_REQUIRE(!(in.obs[m].cam == o->cam && in.obs[m].point == o->point));
        }
    }
    for (k = 0; k < in.ntobs; k++) {
        const tobs *o = &in.to[k];
        FUZZ_REQUIRE(o->track >= 0 && o->track < in.ntrk && o->cam >= 0 && o->cam < in.ncam);
        FUZZ_REQUIRE(isfinite(o->uv[0]) && isfinite(o->uv[1]));
        for (m = 0; m < k; m++) {
            FUZZ_REQUIRE(!(in.to[m].track == o->track && in.to[m].cam == o->cam && in.to[m].frame == o->frame));
        }
    }
    if (in.ncam >= 1) {
        FUZZ_REQUIRE(ccal_kaneko_feasible(&cnt, in.nknown, in.nunk, in.ncam) == CCAL_OK);
    }
    return 0;
}
