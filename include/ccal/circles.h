/* SPDX-License-Identifier: MIT */
/* cornercal circles: symmetric and asymmetric circle grids in an 8-bit grey
 * frame (the caller's buffer, any stride), ordered, without heap.
 *
 * The method (docs/chessboard.md, "Circle grids"):
 *  1. Blobs by ccal_detect (ccal/detect.h) at Otsu's threshold, then at
 *     further levels spread over the frame's grey range until a grid is
 *     found (at most max_thresholds levels in all).
 *  2. A lattice grown from a seed blob: its two nearest neighbours that are
 *     not in line give the steps; each cell's neighbours are predicted from
 *     the step beside it and taken when one blob of similar area lies
 *     within a third of a step. Seeds are tried in order of how near their
 *     area is to the blobs' median (at most max_seeds per level).
 *  3. The lattice must be exactly the pattern: cols x rows cells for a
 *     symmetric grid; for an asymmetric grid (OpenCV's: row i holds cols
 *     circles at x = (2 j + i % 2) s, y = i s) the nearest neighbours are
 *     the diagonals, and the lattice, read in those, must hold the rows of
 *     alternating offset. A lattice with more or fewer circles is refused.
 *  4. The order, OpenCV's (cv::findCirclesGrid): row-major, cols circles a
 *     row. For an asymmetric grid with an odd number of rows the pattern
 *     has one reading and this is it (circle 0 the pattern's (0, 0)). A
 *     symmetric grid, or an asymmetric one with an even number of rows,
 *     looks the same turned half round (a square one also a quarter
 *     round): its order is taken by the image: of the readings, the one
 *     whose rows run most nearly to the right (+u), the columns then
 *     turning clockwise from them (+v for an upright grid), as OpenCV
 *     does for symmetric grids; res.symmetric is 1. (For asymmetric grids
 *     of even rows OpenCV's order may be mirrored; compare those as sets.)
 * Centres are the blobs' centroids weighted by their depth below (above)
 * the threshold, in pixels with (0, 0) the centre of the top-left pixel. */
#ifndef CCAL_CIRCLES_H
#define CCAL_CIRCLES_H

#include <stddef.h>
#include <stdint.h>

#include "ccal/config.h"
#include "ccal/detect.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Zeroed: dark circles on a light ground, a symmetric grid, the defaults. */
typedef struct ccal_circles_cfg {
    int asymmetric;           /* 0: symmetric grid; 1: asymmetric (rows offset by half) */
    int bright;               /* 0: dark circles (OpenCV's default); 1: light on dark */
    int threshold;            /* 1..255: this level only; 0: automatic (above) */
    int max_thresholds;       /* levels tried, 1..32 (0: 8) */
    int max_seeds;            /* seeds tried per level, 1..CCAL_DETECT_MAX_BLOBS (0: 16) */
    uint32_t min_area;        /* smallest circle (px; 0: 9) */
    ccal_real min_roundness;  /* minor / major axis, 0..1 (0: 0.3, a circle seen at 72 deg) */
} ccal_circles_cfg;

typedef struct ccal_circles_result {
    ccal_status status;
    int found;      /* circles in the largest lattice grown */
    int symmetric;  /* 1: the pattern looks the same turned; the order is the image's (above) */
    int threshold;  /* the level of the last blobs detected (the grid's when found) */
    int blobs;      /* blobs at that level */
    int levels;     /* levels tried */
    int seeds;      /* seeds tried, over all levels */
} ccal_circles_result;

/* Caller-owned workspace (sizeof tells; the blob detector's runs are most
 * of it: CCAL_DETECT_MAX_RUNS, ccal/detect.h). */
typedef struct ccal_circles_ws {
    ccal_detect_ws det;
    ccal_blob blob[CCAL_DETECT_MAX_BLOBS];
    int16_t gp[CCAL_DETECT_MAX_BLOBS], gq[CCAL_DETECT_MAX_BLOBS];  /* a blob's lattice cell */
    int16_t member[CCAL_DETECT_MAX_BLOBS];                           /* the lattice, in growth order */
    int16_t idx[CCAL_DETECT_MAX_BLOBS], pick[CCAL_DETECT_MAX_BLOBS]; /* a reading, the one kept */
    uint8_t used[CCAL_DETECT_MAX_BLOBS];                             /* tried as a seed */
} ccal_circles_ws;

/* Finds a grid of cols x rows circles (each >= 3, cols * rows <=
 * CCAL_DETECT_MAX_BLOBS; cols is the count along a row, as OpenCV's
 * patternSize.width) in img (width x height, 1..65535 each, row y at img +
 * y stride, stride >= width). uv (cols rows, 2) receives the centres in the
 * order above. Returns (and stores in res->status, res may be NULL):
 *   CCAL_OK             found
 *   CCAL_E_NO_SOLUTION  no lattice of exactly the pattern at any level tried:
 *                       not in the frame, partly visible or touching its
 *                       edge, a larger grid, or circles merged by blur
 *                       (res->found: the largest lattice)
 *   CCAL_E_INVALID      NULL, sizes out of range, cfg out of range */
ccal_status ccal_circles_find(ccal_real *uv, ccal_circles_result *res, ccal_circles_ws *ws, const uint8_t *img,
                              int width, int height, size_t stride, int cols, int rows,
                              const ccal_circles_cfg *cfg);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_CIRCLES_H */
