/* SPDX-License-Identifier: MIT */
/* cornercal chessboard: the inner corners of a chessboard in an 8-bit grey
 * frame (the caller's buffer, any stride), ordered, to sub-pixel precision,
 * with no heap (the caller's workspace).
 *
 * Two passes find candidates; the first that yields the board decides:
 *  1a. Coarse pass: SR - DR of ChESS (Bennett and Lasenby: 16 samples on a
 *     circle, SR large where opposite samples are alike and quarter-turned
 *     ones unlike, DR large on an edge) on a circle of radius 10, which is
 *     broad about a corner, at the points of a grid 7 px apart along a row
 *     and 6 px between rows, each other row offset by 3 px (no pixel over
 *     4 px from a point: 1 pixel in 42 evaluated); its maxima over their
 *     six neighbours of at least cfg->min_response, at the parabolas'
 *     vertex through those neighbours, are the candidates, kept above a
 *     third of the middle of the strongest cols x rows. For squares of
 *     about 18 px and more (the circle inside the four squares about a
 *     corner, neighbouring corners' maxima apart), and many smaller.
 *  1b. Full pass, when the coarse one finds no board: the ChESS response
 *     (SR - DR and its local-mean term) on a circle of radius 5 at every
 *     pixel, row by row with three rows kept; its strict 3 x 3 maxima at
 *     or above cfg->min_response (the CCAL_CHESSBOARD_MAX_CAND strongest),
 *     the weaker of two within 3 px dropped, those under a tenth of the
 *     middle of the strongest cols x rows too.
 *  2. The lattice: from a seed whose four nearest candidates form two
 *     opposite pairs, grown cell by cell, each neighbour predicted from the
 *     node and the one behind it (so a lens's curvature is followed) and
 *     taken when a candidate lies within 0.4 of the step. In the coarse
 *     pass each corner of the lattice is then climbed up the full response
 *     to its maximum (at most 4 steps) and dropped under min_response;
 *     when no board results, the lattice is grown again with each cell
 *     that has no candidate filled by the full response's largest value
 *     within reach. The board: the window of cols x rows (either way
 *     round) fully taken whose weakest corner is twice as strong as any
 *     other such window's and as any corner of the lattice beside it.
 *  3. Only the board's corners refined to sub-pixel by the
 *     gradient-orthogonality condition of cv::cornerSubPix: q minimises
 *     sum_i w_i (g_i . (q - p_i))^2 / |g_i| over a (2 win + 1)^2 window
 *     resampled about q by bilinear interpolation, g_i the gradient
 *     (central differences), w_i Gaussian (cornerSubPix's g^2 weighting,
 *     divided by |g|: along an edge the estimate is the centre of the
 *     gradient profile, exact for a symmetric blur, where g^2 leaves up to
 *     0.06 px), at most 20 steps, stopped below 0.01 px and the steps left
 *     extrapolated from the last two (Aitken); a corner that leaves its
 *     window or the frame, or two that meet, fail the board.
 *  4. The order (OpenCV's for boards of one odd and one even square count,
 *     e.g. 9 x 6 inner corners): row-major, corner 0 the one whose square
 *     towards the board's inside is dark, with the row direction a
 *     quarter-turn clockwise on the screen from the column direction (u
 *     right, v down). A board whose squares are both odd or both even in
 *     number looks the same turned half round: its order is then taken
 *     with corner 0 nearest the image's origin and res.symmetric is set.
 * Pixels: u right, v down, (0, 0) the centre of the top-left pixel. */
#ifndef CCAL_CHESSBOARD_H
#define CCAL_CHESSBOARD_H

#include <stdint.h>

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef CCAL_CHESSBOARD_MAX_WIDTH
#define CCAL_CHESSBOARD_MAX_WIDTH 2048 /* widest frame: three response rows of it */
#endif
#ifndef CCAL_CHESSBOARD_MAX_CAND
#define CCAL_CHESSBOARD_MAX_CAND 1024 /* candidates kept (the strongest) */
#endif
#define CCAL_CHESSBOARD_RADIUS 5       /* the sampling circle's radius (px) */

/* Zeroed: the defaults. */
typedef struct ccal_chessboard_cfg {
    int32_t min_response; /* candidates below it are not kept (0: 64, in grey
                             levels: a clear saddle of 25 % contrast is ~1000) */
    int win;              /* half-size of the refinement window (0: 5) */
} ccal_chessboard_cfg;

typedef struct ccal_chessboard_result {
    ccal_status status;
    int candidates;   /* candidates kept above the strength bar (the larger pass's) */
    int found;        /* corners in the largest lattice grown (either pass) */
    int symmetric;    /* 1: the board looks the same turned half round; the order
                         is one of two */
    int pass;         /* found by the coarse pass (1) or the full pass (2); 0: not found */
} ccal_chessboard_result;

typedef struct ccal_chessboard_cand_ {
    ccal_real u, v;
    int32_t score;
    int16_t gi, gj; /* lattice cell; INT16_MIN when none */
} ccal_chessboard_cand_;

/* Caller-owned workspace (sizeof tells): 72 KB in double with the default
 * sizes, 59 KB in float, 35 KB in float with CCAL_CHESSBOARD_MAX_WIDTH
 * 320; each of the CCAL_CHESSBOARD_MAX_CAND candidates takes 32 bytes of
 * it in double, 24 in float. */
typedef struct ccal_chessboard_ws {
    int32_t resp[3][CCAL_CHESSBOARD_MAX_WIDTH];
    uint8_t strip[16][CCAL_CHESSBOARD_MAX_WIDTH / 7 + 1]; /* the coarse pass's ring samples along a row */
    uint16_t hist[160];                                    /* and its scores' histogram */
    ccal_chessboard_cand_ cand[CCAL_CHESSBOARD_MAX_CAND];
    int16_t queue[CCAL_CHESSBOARD_MAX_CAND];
    int16_t cell[2 * CCAL_CHESSBOARD_MAX_CAND]; /* lattice cell -> candidate, hashed */
    int16_t bucket[256];                        /* candidates by place, hashed: the first */
    int16_t next[CCAL_CHESSBOARD_MAX_CAND];     /* and the next in its bucket */
    ccal_real side;                             /* the buckets' side (px) */
    ccal_real patch[34 * 33]; /* the refinement's resampled window */
    ccal_real gauss[31];      /* and its weights */
    int n;
} ccal_chessboard_ws;

/* Finds a chessboard of cols x rows inner corners (each >= 3: a seed is a
 * corner with neighbours on all four sides; cols * rows
 * <= CCAL_CHESSBOARD_MAX_CAND / 2) in img (width x height pixels, row y at
 * img + y stride, 8-bit grey; width <= CCAL_CHESSBOARD_MAX_WIDTH, both >=
 * 4 CCAL_CHESSBOARD_RADIUS). uv (cols rows, 2) receives the corners in the
 * order above. Returns (and stores in res->status, res may be NULL):
 *   CCAL_OK             found
 *   CCAL_E_NO_SOLUTION  no lattice of cols x rows corners: the board is not
 *                       in the frame, partly visible (res->found says how
 *                       much), too blurred or too small (squares under about
 *                       2 CCAL_CHESSBOARD_RADIUS px); or a corner within
 *                       win + 2 px of the frame's edge, where its
 *                       refinement's window does not fit
 *   CCAL_E_INVALID      NULL, sizes out of range, stride < width, cfg out of
 *                       range (min_response < 0, win outside 0..15) */
ccal_status ccal_chessboard_find(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws,
                                 const uint8_t *img, int width, int height, int stride, int cols, int rows,
                                 const ccal_chessboard_cfg *cfg);

#ifdef __cplusplus
}
#endif

#endif
