/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the ccal-corner observation file (tools/corner_file.c),
 * then the library on what it accepted. Properties:
 *  - an accepted file has 2..256 points, finite numbers, unique ids, and
 *    every id it refers to (axes, origin, candidates, pair) resolves;
 *  - the rotation from its axis points is OK with a finite orthonormal R,
 *    or a documented failure status;
 *  - the pair screening returns OK or NO_SOLUTION (never INVALID or RANGE
 *    on parsed input) and every accepted pair has finite f and T, f > 0 and
 *    a reciprocal condition at least the floor. */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "ccal/ccal.h"
#include "corner_file.h"

static corner_file cf;
static ccal_corner_pair_t pairs[CF_MAX_POINTS * (CF_MAX_POINTS - 1) / 2];
static ccal_real X[CF_MAX_POINTS * 3], uv4[CF_MAX_POINTS * 2], uv3[CF_MAX_POINTS * 2];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fuzz_text(data, size);
    ccal_corner_rotation_t rot;
    ccal_corner_setup s;
    ccal_real d[6];
    int k, m, cand[CF_MAX_POINTS], npairs = 0, best = -1, rc;
    ccal_status st;
    if (f == NULL) {
        return 0;
    }
    rc = corner_file_read_stream(&cf, f, "fuzz");
    fclose(f);
    if (rc != 0) {
        return 0;
    }
    FUZZ_REQUIRE(cf.npts >= 2 && cf.npts <= CF_MAX_POINTS && cf.rat > 0 && isfinite(cf.rat));
    FUZZ_REQUIRE(cf.ncand >= 2 && cf.ncand <= cf.npts);
    for (k = 0; k < cf.npts; k++) {
        for (m = 0; m < k; m++) {
            FUZZ_REQUIRE(cf.id[m] != cf.id[k]);
        }
        for (m = 0; m < 3; m++) {
            FUZZ_REQUIRE(isfinite(cf.X[k][m]));
        }
        FUZZ_REQUIRE(isfinite(cf.uv4[k][0]) && isfinite(cf.uv4[k][1]));
        FUZZ_REQUIRE(isfinite(cf.uv3[k][0]) && isfinite(cf.uv3[k][1]));
        X[3 * k] = (ccal_real)cf.X[k][0];
        X[3 * k + 1] = (ccal_real)cf.X[k][1];
        X[3 * k + 2] = (ccal_real)cf.X[k][2];
        uv4[2 * k] = (ccal_real)cf.uv4[k][0];
        uv4[2 * k + 1] = (ccal_real)cf.uv4[k][1];
        uv3[2 * k] = (ccal_real)cf.uv3[k][0];
        uv3[2 * k + 1] = (ccal_real)cf.uv3[k][1];
    }
    for (k = 0; k < 6; k++) {
        FUZZ_REQUIRE(corner_file_index(&cf, cf.axes[k]) >= 0);
    }
    FUZZ_REQUIRE(!cf.has_origin || !cf.origin_is_point || corner_file_index(&cf, cf.origin_id) >= 0);
    FUZZ_REQUIRE(!cf.has_pair || (corner_file_index(&cf, cf.pair[0]) >= 0 &&
                                  corner_file_index(&cf, cf.pair[1]) >= 0 && cf.pair[0] != cf.pair[1]));
    for (k = 0; k < cf.ncand; k++) {
        cand[k] = corner_file_index(&cf, cf.cand[k]);
        FUZZ_REQUIRE(cand[k] >= 0);
        for (m = 0; m < k; m++) {
            FUZZ_REQUIRE(cand[m] != cand[k]);
        }
    }
    /* the library on it, as ccal-corner does */
    for (k = 0; k < 3; k++) {
        int a = corner_file_index(&cf, cf.axes[2 * k]), b = corner_file_index(&cf, cf.axes[2 * k + 1]);
        d[2 * k] = (ccal_real)(cf.uv4[b][0] - cf.uv4[a][0]);
        d[2 * k + 1] = (ccal_real)(cf.rat * (cf.uv4[b][1] - cf.uv4[a][1]));
    }
    st = ccal_corner_rotation(&rot, d);
    if (st != CCAL_OK) {
        FUZZ_REQUIRE(st == CCAL_E_DEGENERATE || st == CCAL_E_NO_SOLUTION || st == CCAL_E_INVALID);
        return 0;
    }
    for (k = 0; k < 3; k++) {
        double n = 0;
        for (m = 0; m < 3; m++) {
            FUZZ_REQUIRE(isfinite(rot.R[3 * k + m]));
            n += (double)rot.R[3 * k + m] * (double)rot.R[3 * k + m];
        }
        FUZZ_REQUIRE(fabs(n - 1) < 1e-6);
    }
    memset(&s, 0, sizeof s);
    s.n = cf.npts;
    s.X = X;
    s.uv4 = uv4;
    s.uv3 = cf.has_image3 ? uv3 : NULL;
    s.rat = (ccal_real)cf.rat;
    memcpy(s.R4w, rot.R, sizeof s.R4w);
    s.psi = (ccal_real)(cf.psi_deg * (3.14159265358979323846 / 180));
    s.phi = (ccal_real)(cf.phi_deg * (3.14159265358979323846 / 180));
    s.method = cf.radial ? CCAL_TWOPOINT_RADIAL : CCAL_TWOPOINT_FULL;
    if (!isfinite(s.psi) || !isfinite(s.phi)) {
        return 0;
    }
    st = ccal_corner_screen(pairs, (int)(sizeof pairs / sizeof pairs[0]), &npairs, &best, &s, cand, cf.ncand, NULL);
    FUZZ_REQUIRE(st == CCAL_OK || st == CCAL_E_NO_SOLUTION);
    FUZZ_REQUIRE(npairs == cf.ncand * (cf.ncand - 1) / 2);
    FUZZ_REQUIRE((st == CCAL_OK) == (best >= 0));
    for (k = 0; k < npairs; k++) {
        const ccal_corner_pair_t *p = &pairs[k];
        if (!p->accepted) {
            continue;
        }
        FUZZ_REQUIRE(p->status == CCAL_OK && p->f4.f > 0 && isfinite(p->f4.f) && isfinite(p->score));
        for (m = 0; m < 3; m++) {
            FUZZ_REQUIRE(isfinite(p->f4.T[m]));
        }
        FUZZ_REQUIRE(p->f4.rcond >= (ccal_real)(CCAL_REAL_IS_FLOAT ? 3e-5 : 1e-6));
    }
    return 0;
}
