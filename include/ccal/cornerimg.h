/* SPDX-License-Identifier: MIT */
/* cornercal cornerimg: a photographed room (or box) corner in an 8-bit grey
 * frame: the vertex, the three edges meeting there and the dark round
 * marks, without heap (docs/corner-photo.md).
 *
 *  1. Marks: dark blobs by ccal_detect (ccal/detect.h) at five levels
 *     from the frame's darkest pixels up (0.25 % .. 4 % of them below the
 *     level) that pass the filters (area, roundness, off the frame's edge)
 *     and stand 12 grey levels above the level all round; the level with
 *     the most (the highest of equals) is kept, and each mark's centre
 *     taken at its own level, halfway between its darkest pixel and the
 *     face around it.
 *  2. Edge points: Sobel gradients, thinned to their maxima across the
 *     edge, above min_gradient (raised during the sweep whenever
 *     CCAL_CORNERIMG_MAX_POINTS are held, to keep the strongest half);
 *     points on or beside a mark are left out.
 *  3. Lines: RANSAC over pairs of edge points whose gradients are normal
 *     to the line through them (max_iter samples a line, a fixed seed),
 *     refined by total least squares, one line after another (at most
 *     CCAL_CORNERIMG_MAX_LINES).
 *  4. Junctions: every three lines that meet at one point with their
 *     points on one side of it (three rays), the most points first. A
 *     box shows several (its top corners, its silhouette's), a room
 *     corner often one. The eight strongest are refined and the first
 *     CCAL_CORNERIMG_MAX_JUNCTIONS of distinct vertices (3 px apart)
 *     kept. Refined: each ray's direction is
 *     ccal_corner_edge_direction (ccal/corner.h) over its points relative
 *     to the vertex, and the vertex the least-squares point of the three
 *     rays' lines, repeated (refine_iter times).
 * ccal_cornerimg_match then says which junction is the corner, which of its
 * edges is which world axis and which detected mark is which known mark
 * (below).
 * Pixels: u right, v down, (0, 0) the centre of the top-left pixel. */
#ifndef CCAL_CORNERIMG_H
#define CCAL_CORNERIMG_H

#include <stddef.h>
#include <stdint.h>

#include "ccal/config.h"
#include "ccal/corner.h"
#include "ccal/detect.h"
#include "ccal/status.h"
#include "ccal/twopoint.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef CCAL_CORNERIMG_MAX_WIDTH
#define CCAL_CORNERIMG_MAX_WIDTH 2048 /* widest frame: three gradient rows of it */
#endif
#ifndef CCAL_CORNERIMG_MAX_POINTS
#define CCAL_CORNERIMG_MAX_POINTS 2048 /* edge points kept (the strongest) */
#endif
#ifndef CCAL_CORNERIMG_MAX_MARKS
#define CCAL_CORNERIMG_MAX_MARKS 32
#endif
#define CCAL_CORNERIMG_MAX_LINES 10
#define CCAL_CORNERIMG_MAX_JUNCTIONS 4
#define CCAL_CORNERIMG_RAY_SAMPLE 256 /* a ray's points handed to ccal_corner_edge_direction, at most */

/* Zeroed: the defaults. */
typedef struct ccal_cornerimg_cfg {
    int min_gradient;            /* Sobel |gx| + |gy| at least (0: 40; a sharp step of
                                    10 grey levels gives 40) */
    int max_iter;                /* RANSAC samples a line, 1..100000 (0: 400) */
    int refine_iter;             /* vertex and ray refinements, 1..50 (0: 5) */
    uint32_t mark_min_area;      /* px (0: 12) */
    uint32_t mark_max_area;      /* px (0: a hundredth of the frame) */
    ccal_real mark_min_roundness; /* 0..1 (0: 0.25, a disc seen 75 deg off its axis) */
} ccal_cornerimg_cfg;

/* Three edges meeting at a vertex. */
typedef struct ccal_cornerimg_junction {
    ccal_real vertex[2];       /* px */
    ccal_real edge[3][2];      /* unit image directions away from the vertex, by angle
                                  atan2(v, u) from -pi */
    int edge_points[3];        /* points on each ray */
    ccal_real edge_rms[3];     /* their rms distance from the ray (px) */
} ccal_cornerimg_junction;

typedef struct ccal_cornerimg_result {
    ccal_status status;
    int njunctions;            /* 1..CCAL_CORNERIMG_MAX_JUNCTIONS when found */
    ccal_cornerimg_junction junction[CCAL_CORNERIMG_MAX_JUNCTIONS]; /* the most edge points first */
    int points;                /* edge points kept */
    int gradient;              /* the level they passed */
    int lines;                 /* lines found */
    int iterations;            /* RANSAC samples drawn, all lines */
    int nmarks;
    ccal_real mark[CCAL_CORNERIMG_MAX_MARKS][2]; /* centres (px), by area, largest first */
    uint32_t mark_area[CCAL_CORNERIMG_MAX_MARKS];
    int mark_level;            /* the grey level the marks are below */
} ccal_cornerimg_result;

typedef struct ccal_cornerimg_pt_ {
    int16_t x, y, gx, gy;
} ccal_cornerimg_pt_;

typedef struct ccal_cornerimg_line_ {
    ccal_real cu, cv, du, dv; /* a point on it and its unit direction */
    int n;
} ccal_cornerimg_line_;

typedef struct ccal_cornerimg_cand_ {
    ccal_real v[2], d[3][2]; /* where three lines meet, their directions from there */
    int score;               /* their points */
} ccal_cornerimg_cand_;

/* Caller-owned workspace (sizeof tells; with the defaults the blob
 * detector's runs are most of it, CCAL_DETECT_MAX_RUNS in ccal/detect.h). */
typedef struct ccal_cornerimg_ws {
    union {
        ccal_detect_ws det;                           /* the marks' levels, */
        int16_t grad[3][2][CCAL_CORNERIMG_MAX_WIDTH]; /* then gx, gy of three rows */
    } scratch;
    ccal_cornerimg_pt_ pt[CCAL_CORNERIMG_MAX_POINTS];
    uint8_t line[CCAL_CORNERIMG_MAX_POINTS];      /* the point's line, 255 none */
    ccal_cornerimg_line_ lines[CCAL_CORNERIMG_MAX_LINES];
    ccal_cornerimg_cand_ cand[2 * CCAL_CORNERIMG_MAX_JUNCTIONS]; /* junctions to refine */
    uint32_t hist[256];
    ccal_real ray[2 * CCAL_CORNERIMG_RAY_SAMPLE];
    ccal_blob blob[CCAL_DETECT_MAX_BLOBS];        /* a level's blobs */
    ccal_blob mark[CCAL_CORNERIMG_MAX_MARKS];     /* the kept level's, largest first */
    /* ccal_cornerimg_match's */
    ccal_corner_rotation_t rot;
    ccal_corner_pair_t pair;
    ccal_real uv4[2 * CCAL_CORNERIMG_MAX_MARKS], calc[2 * CCAL_CORNERIMG_MAX_MARKS];
    ccal_real mk[2 * CCAL_CORNERIMG_MAX_MARKS]; /* the detections, raw (centred) px */
    ccal_real pbest[CCAL_CORNERIMG_MAX_JUNCTIONS][6], pother[CCAL_CORNERIMG_MAX_JUNCTIONS][6]; /* costs */
} ccal_cornerimg_ws;

/* Finds the corner in img (width x height, 16..CCAL_CORNERIMG_MAX_WIDTH
 * wide, 16..65535 high, row y at img + y stride). Returns (and stores in
 * res->status):
 *   CCAL_OK             one junction at least, and the marks (perhaps
 *                       none)
 *   CCAL_E_NO_SOLUTION  no three edge lines meeting at one point: no
 *                       corner, too little contrast between the faces, or
 *                       the vertex out of the frame (one of its rays at
 *                       least then leaves the frame at once); res->lines
 *                       says how many lines were found
 *   CCAL_E_INVALID      NULL, sizes or cfg out of range */
ccal_status ccal_cornerimg_find(ccal_cornerimg_result *res, ccal_cornerimg_ws *ws, const uint8_t *img, int width,
                                int height, size_t stride, const ccal_cornerimg_cfg *cfg);

/* Which junction is the corner, which edge which axis, which mark which. */
typedef struct ccal_cornerimg_match_t {
    ccal_status status;
    int junction;       /* the corner: index into res->junction */
    int axis_edge[3];   /* the edge (index into its edge[]) of world X, Y, Z */
    /* Costs: the rms over the known marks of the distance (px) from each
     * predicted mark to its nearest detection, each capped at the gate. */
    ccal_real cost;      /* the chosen hypothesis's */
    ccal_real cost_axes; /* the best with the edges given to the axes another way (the
                            gate when no other way gives a rotation): near cost is unclear */
    ccal_real cost_marks; /* the best with the same axes and another pair of marks
                             matched otherwise: near cost is unclear */
    ccal_real cost_junction; /* the best with another junction (the gate when there is
                                none): near cost is unclear */
    int det[CCAL_CORNERIMG_MAX_MARKS];         /* known mark k's detection, -1: none in the gate */
    ccal_real err[CCAL_CORNERIMG_MAX_MARKS];   /* its distance from k's prediction (px) */
    ccal_real next[CCAL_CORNERIMG_MAX_MARKS];  /* the nearest other detection's distance from
                                                  its prediction (px; 4 gates when none): clarity */
    int matched;         /* known marks with a detection */
    ccal_real f;         /* the chosen hypothesis's focal length (px, rough) */
    ccal_real R[9];      /* its rotation R_4w (ccal/corner.h) */
    int hypotheses;      /* two-point solves tried */
} ccal_cornerimg_match_t;

/* Matches a found corner (res, from ccal_cornerimg_find) to n known marks X
 * (n,3; mm, world frame at the vertex: X along the floor edge of the wall
 * y = 0, Y along the floor edge of the wall x = 0, Z up the vertical edge;
 * 3 <= n <= CCAL_CORNERIMG_MAX_MARKS). The image centre (cu, cv) and rat
 * (s_y / s_x, Fukada's; 1 for square pixels) give the working
 * coordinates. For each junction, every assignment of its three edges to
 * the axes whose rotation (ccal_corner_rotation, the vertex taken for the
 * image origin) passes the sign test is tried; with each, every ordered pair of
 * detections for each of the max_pairs known pairs farthest apart (0: 3),
 * solved by ccal_corner_pair_solve (frame 4, the vertex's image
 * subtracted as the origin's) and scored by every known mark's predicted
 * image (ccal_corner_reproject). Detections are then given to known marks
 * nearest first, each once, within gate_px. Returns (and stores in
 * out->status):
 *   CCAL_OK             a hypothesis with at least 3 marks matched (its
 *                       pair, which it fits exactly, and one more)
 *   CCAL_E_NO_SOLUTION  none: no assignment of any junction's edges
 *                       gives a rotation, or fewer than 3 detections, or
 *                       no hypothesis matches 3 marks
 *   CCAL_E_INVALID      NULL, n or max_pairs out of range, a non-finite
 *                       input (res's junctions and marks as well), rat
 *                       or gate_px <= 0, res not found (its status not
 *                       CCAL_OK, njunctions out of range) */
ccal_status ccal_cornerimg_match(ccal_cornerimg_match_t *out, ccal_cornerimg_ws *ws,
                                 const ccal_cornerimg_result *res, const ccal_real *X, int n, ccal_real cu,
                                 ccal_real cv, ccal_real rat, ccal_real gate_px, int max_pairs);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_CORNERIMG_H */
