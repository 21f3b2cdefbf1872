/* SPDX-License-Identifier: MIT */
/* Reader of ccal-serial's scene file: the marks' 3-D positions and the
 * starting camera. Host tool code (stdio, getline). */
#ifndef CCAL_TOOLS_SCENE_FILE_H
#define CCAL_TOOLS_SCENE_FILE_H

#include <stdio.h>

#include "ccal/ccal.h"

#define MAX_MARKS CCAL_DETECT_MAX_BLOBS

typedef struct scene {
    ccal_camera cam;
    int n;
    int id[MAX_MARKS];
    ccal_real X[MAX_MARKS * 3];
} scene;

/* Lines 'camera CU CV F P R0 R1 R2 T0 T1 T2' (once) and 'mark ID X Y Z'
 * (ids 0..65534, unique, at most MAX_MARKS), '#' comments, any line length.
 * Every field is checked whole and the camera must pass
 * ccal_camera_prepare. f is not closed; path names it in messages.
 * 1 ok; 0 with "ccal-serial: path:line: reason" on stderr. */
int scene_file_read(scene *sc, FILE *f, const char *path);

#endif
