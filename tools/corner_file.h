/* SPDX-License-Identifier: MIT */
/* Reader of the ccal-corner observation file (docs/corner-file.md).
 * Host tool code: stdio, fixed tables. */
#ifndef CCAL_TOOLS_CORNER_FILE_H
#define CCAL_TOOLS_CORNER_FILE_H

#include <stdio.h>

#define CF_MAX_POINTS 256
#define CF_VERSION 1

typedef struct corner_file {
    int version;
    double rat;
    double psi_deg, phi_deg;
    int has_psi, has_phi, has_rat;
    int axes[6];           /* point ids: X from axes[0] to axes[1], Y, Z likewise */
    int has_axes;
    int origin_id;         /* point whose image-4 position is the world origin's (origin_is_point) */
    int origin_is_point;   /* 1: 'origin ID'; 0: origin_uv (default 0 0) */
    double origin_uv[2];
    int has_origin;
    int cand[CF_MAX_POINTS];
    int ncand;
    int pair[2];           /* reported pair (ids) when has_pair; else the best-ranked */
    int has_pair;
    double sigma_px;       /* expected image noise (px, > 0; default 1) for the consistency check */
    int axes_line, origin_line, cand_line, pair_line; /* where those keys were given */
    double fratio, t_min_mm;
    int t_min_count;
    int radial;            /* method radial (eq 24) instead of full */
    int npts;
    int has_image3;
    int id[CF_MAX_POINTS];
    double X[CF_MAX_POINTS][3];
    double uv4[CF_MAX_POINTS][2];
    double uv3[CF_MAX_POINTS][2];
} corner_file;

/* Reads and checks path; on error prints "path:line: reason" to stderr
 * and returns -1. */
int corner_file_read(corner_file *cf, const char *path);
/* The same from an open stream (not closed); path names it in messages. */
int corner_file_read_stream(corner_file *cf, FILE *f, const char *path);

/* Index of point id, or -1. */
int corner_file_index(const corner_file *cf, int id);

#endif
