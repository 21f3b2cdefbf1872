/* SPDX-License-Identifier: MIT */
/* libFuzzer target: grey frames (tools/pgm.c), then marker detection on
 * what was accepted. Properties: an accepted frame is 1..65535 pixels on a
 * side and its pixels were in the input (w h <= input size: nothing is
 * allocated from the header alone); detection returns OK or RANGE, and
 * every blob has a finite centroid inside the frame and a box that holds it.
 * Then a 3 x 3 circle grid, symmetric or asymmetric by the first byte's
 * lowest bit: OK or NO_SOLUTION within the level and seed caps, every
 * centre found finite and inside the frame. Then, on frames of 16 px a
 * side and more, the corner finder: OK or NO_SOLUTION within its sample
 * cap, the marks inside the frame, and when found 1..MAX_JUNCTIONS
 * junctions, each vertex finite and its edges unit vectors.
 * The first input byte chooses PGM or raw (then its width). */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "ccal/ccal.h"
#include "pgm.h"

static image im;
static ccal_detect_ws ws;
static ccal_blob blobs[CCAL_DETECT_MAX_BLOBS];
static ccal_circles_ws cws;
static ccal_cornerimg_ws kws;
static ccal_real uv[2 * 9];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f;
    int raw_w = 0, raw_h = 0, ok, nb = 0, thr = 0, k, j;
    ccal_status st;
    ccal_circles_cfg cc;
    ccal_circles_result cr;
    ccal_cornerimg_cfg kc;
    ccal_cornerimg_result kr;
    if (size < 2) {
        return 0;
    }
    if (data[0] >= 0xF0) { /* raw: width 1..16 from the low bits, height from the size */
        raw_w = 1 + (data[0] & 0x0F);
        raw_h = (int)((size - 1) / (size_t)raw_w);
        if (raw_h < 1) {
            return 0;
        }
    }
    f = fuzz_file(data + 1, size - 1);
    if (f == NULL) {
        return 0;
    }
    ok = pgm_read(&im, f, "fuzz", raw_w, raw_h);
    fclose(f);
    if (!ok) {
        return 0;
    }
    FUZZ_REQUIRE(im.w >= 1 && im.h >= 1 && im.w <= 65535 && im.h <= 65535 && im.px != NULL);
    FUZZ_REQUIRE((size_t)im.w * (size_t)im.h <= size - 1);
    st = ccal_detect(blobs, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, im.px, im.w, im.h, (size_t)im.w, NULL);
    FUZZ_REQUIRE(st == CCAL_OK || st == CCAL_E_RANGE);
    FUZZ_REQUIRE(nb >= 0 && nb <= CCAL_DETECT_MAX_BLOBS && thr >= 0 && thr <= 255);
    for (k = 0; k < nb; k++) {
        const ccal_blob *b = &blobs[k];
        FUZZ_REQUIRE(isfinite(b->cx) && isfinite(b->cy));
        FUZZ_REQUIRE(b->x0 <= b->x1 && b->y0 <= b->y1 && b->x1 < im.w && b->y1 < im.h);
        FUZZ_REQUIRE(b->cx >= (ccal_real)b->x0 - (ccal_real)0.5 && b->cx <= (ccal_real)b->x1 + (ccal_real)0.5);
        FUZZ_REQUIRE(b->cy >= (ccal_real)b->y0 - (ccal_real)0.5 && b->cy <= (ccal_real)b->y1 + (ccal_real)0.5);
    }
    memset(&cc, 0, sizeof cc);
    cc.asymmetric = data[0] & 1;
    cc.max_thresholds = 3;
    cc.max_seeds = 4;
    st = ccal_circles_find(uv, &cr, &cws, im.px, im.w, im.h, (size_t)im.w, 3, 3, &cc);
    FUZZ_REQUIRE((st == CCAL_OK || st == CCAL_E_NO_SOLUTION) && cr.status == st);
    FUZZ_REQUIRE(cr.levels >= 1 && cr.levels <= 3 && cr.seeds >= 0 && cr.seeds <= 3 * 4);
    for (k = 0; st == CCAL_OK && k < 9; k++) {
        FUZZ_REQUIRE(isfinite(uv[2 * k]) && isfinite(uv[2 * k + 1]));
        FUZZ_REQUIRE(uv[2 * k] >= 0 && uv[2 * k] <= (ccal_real)(im.w - 1) && uv[2 * k + 1] >= 0 &&
                     uv[2 * k + 1] <= (ccal_real)(im.h - 1));
    }
    if (im.w < 16 || im.h < 16 || im.w > CCAL_CORNERIMG_MAX_WIDTH) {
        return 0;
    }
    memset(&kc, 0, sizeof kc);
    kc.max_iter = 50;
    st = ccal_cornerimg_find(&kr, &kws, im.px, im.w, im.h, (size_t)im.w, &kc);
    FUZZ_REQUIRE((st == CCAL_OK || st == CCAL_E_NO_SOLUTION) && kr.status == st);
    FUZZ_REQUIRE(kr.iterations <= CCAL_CORNERIMG_MAX_LINES * 50 && kr.lines <= CCAL_CORNERIMG_MAX_LINES);
    FUZZ_REQUIRE(kr.nmarks >= 0 && kr.nmarks <= CCAL_CORNERIMG_MAX_MARKS);
    for (k = 0; k < kr.nmarks; k++) {
        FUZZ_REQUIRE(kr.mark[k][0] >= 0 && kr.mark[k][0] <= (ccal_real)(im.w - 1) && kr.mark[k][1] >= 0 &&
                     kr.mark[k][1] <= (ccal_real)(im.h - 1));
    }
    FUZZ_REQUIRE(st == CCAL_OK ? kr.njunctions >= 1 && kr.njunctions <= CCAL_CORNERIMG_MAX_JUNCTIONS
                               : kr.njunctions == 0);
    for (j = 0; j < kr.njunctions; j++) {
        const ccal_cornerimg_junction *J = &kr.junction[j];
        FUZZ_REQUIRE(isfinite(J->vertex[0]) && isfinite(J->vertex[1]));
        for (k = 0; k < 3; k++) {
            const ccal_real n = J->edge[k][0] * J->edge[k][0] + J->edge[k][1] * J->edge[k][1];
            FUZZ_REQUIRE(n > (ccal_real)0.99 && n < (ccal_real)1.01 && J->edge_points[k] >= 24);
        }
    }
    return 0;
}
