/* SPDX-License-Identifier: MIT */
/* cornercal detect: marker centroids in an 8-bit grey frame (no heap), and
 * the correspondence of detections to predicted projections.
 *
 * Connected components are found on runs: each row's runs of pixels beyond
 * the threshold are linked to the overlapping runs of the row above
 * (8-connectivity) with a union-find over run labels. The caller's workspace
 * holds CCAL_DETECT_MAX_RUNS runs with their statistics (sizeof tells;
 * about 80 bytes a run in double, 44 in float) and the 256-bin histogram of
 * the automatic threshold.
 *
 * For corner edges given as many edge points, the total-least-squares line
 * fit is ccal_line_fit (ccal/intrinsic.h). */
#ifndef CCAL_DETECT_H
#define CCAL_DETECT_H

#include <stddef.h>
#include <stdint.h>

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef CCAL_DETECT_MAX_RUNS
#define CCAL_DETECT_MAX_RUNS 8192
#endif
#ifndef CCAL_DETECT_MAX_BLOBS
#define CCAL_DETECT_MAX_BLOBS 64
#endif

typedef struct ccal_blob {
    ccal_real cx, cy;          /* intensity-weighted centroid (px; pixel centres at integers) */
    uint32_t area;             /* pixels */
    uint16_t x0, y0, x1, y1;   /* bounding box, inclusive */
    ccal_real roundness;       /* minor / major axis of the weighted second moments (1: a disc) */
    ccal_real mass;            /* sum of the weights |I - threshold| */
    uint8_t on_border;         /* touches the frame's edge */
} ccal_blob;

/* Zeroed: automatic threshold, bright blobs, no filters. */
typedef struct ccal_detect_cfg {
    int threshold;             /* 1..255; 0: automatic (Otsu) */
    int dark;                  /* 0: blobs brighter than the threshold; 1: darker */
    uint32_t min_area;         /* 0: 1 */
    uint32_t max_area;         /* 0: no limit */
    ccal_real min_roundness;   /* 0: no limit */
    int reject_border;         /* drop blobs touching the edge */
} ccal_detect_cfg;

typedef struct ccal_detect_run_ {
    uint16_t y, x0, x1;
    int32_t parent;
    ccal_real w, wx, wy, wxx, wyy, wxy; /* weight sums, coordinates relative to the run's start */
    uint32_t n;
    uint16_t bx0, by0, bx1, by1;
    uint8_t border;
} ccal_detect_run_;

typedef struct ccal_detect_ws {
    ccal_detect_run_ run[CCAL_DETECT_MAX_RUNS];
    uint32_t hist[256];
} ccal_detect_ws;

/* Finds the blobs of frame (width w, height h, stride bytes between rows)
 * that pass the filters, at most CCAL_DETECT_MAX_BLOBS (and max_blobs) of
 * them into blobs[], their number in *nblobs; *threshold_used (may be NULL)
 * is the threshold applied.
 * Statuses: CCAL_E_RANGE when more blobs pass than fit (the first ones are
 * returned) or the frame has more runs than CCAL_DETECT_MAX_RUNS (nothing
 * is returned); CCAL_E_INVALID for NULL, w or h of 0 or above 65535, stride
 * < w, a threshold outside 0..255. An automatic threshold on a frame
 * without contrast (all pixels equal) finds no blobs (CCAL_OK, 0). */
ccal_status ccal_detect(ccal_blob *blobs, int max_blobs, int *nblobs, int *threshold_used,
                        ccal_detect_ws *ws, const uint8_t *frame, int w, int h, size_t stride,
                        const ccal_detect_cfg *cfg);

/* Assigns detections det (ndet,2) to predictions pred (npred,2), nearest
 * pairs first, within gate_px: assign[i] is the detection of prediction i,
 * or -1. A prediction with two or more detections within the gate, or a
 * detection within the gate of two or more predictions, is ambiguous and
 * left unassigned (both sides), so that a small motion never swaps two
 * marks. *nmatched and *nambiguous (may be NULL) count them.
 * CCAL_E_INVALID for NULL, negative counts, NaN/Inf or gate_px <= 0;
 * CCAL_E_RANGE above CCAL_DETECT_MAX_BLOBS (either count). */
ccal_status ccal_match(int *assign, int *nmatched, int *nambiguous, const ccal_real *pred, int npred,
                       const ccal_real *det, int ndet, ccal_real gate_px);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_DETECT_H */
