/* SPDX-License-Identifier: MIT */
/* Reader of the ccal-triangulate input file (docs/triangulate-file.md).
 * Host tool code: stdio, fixed tables. */
#ifndef CCAL_TOOLS_TRI_FILE_H
#define CCAL_TOOLS_TRI_FILE_H

#include <stdio.h>

#include "ccal/ccal.h"

#define MAXTOK 16
#define MAXCAM CCAL_MAX_CAMERAS
#define MAXKNOWN 256
#define MAXUNK CCAL_MAX_UNKNOWN_POINTS
#define MAXOBS 2048
#define MAXTRK 16
#define MAXTOBS 4096
#define NAMELEN 32

typedef struct tobs {
    int track, cam, frame;
    double uv[2];
} tobs;

typedef struct tri_input {
    double board_centre, sigma_px;
    int has_board, calibrate, camera_coords;
    char unit[NAMELEN]; /* the length unit of the positions ("" when not given) */
    int ncam;
    char cam_name[MAXCAM][NAMELEN];
    int cam_dlt[MAXCAM];
    ccal_kaneko_camera cam[MAXCAM];
    int nknown, nunk;
    int known_id[MAXKNOWN], unk_id[MAXUNK > 0 ? MAXUNK : 1];
    ccal_real Xk[MAXKNOWN * 3], Xu[(MAXUNK > 0 ? MAXUNK : 1) * 3];
    int nobs;
    ccal_kaneko_obs obs[MAXOBS];
    int ntrk;
    char trk_name[MAXTRK][NAMELEN];
    int trk_line[MAXTRK];
    int ntobs;
    tobs to[MAXTOBS];
} tri_input;

/* Reads the file from f (the caller opens and closes it); path names it in
 * messages. On error prints "path:line: reason" and returns -1. Every
 * accepted input has finite numbers, unique names and ids, resolved point
 * and camera indices and no duplicate observation. */
int tri_file_read(tri_input *in, FILE *f, const char *path);

#endif
