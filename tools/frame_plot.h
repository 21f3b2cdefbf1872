/* SPDX-License-Identifier: MIT */
/* A grey frame as a picture's panel, shared by the tools that draw on
 * camera frames: pixel axes (u right, v down, the top-left pixel's centre
 * at 0), the frame embedded as a PNG (libpng), or a note when the tool is
 * built without libpng. Host tools only (heap). */
#ifndef CCAL_TOOLS_FRAME_PLOT_H
#define CCAL_TOOLS_FRAME_PLOT_H

#include <stdint.h>
#include <stdio.h>

#include "plot.h"

/* The size on the canvas of a w x h frame's panel: scaled down to at most
 * 640 px wide, the aspect kept (what frame_panel draws). */
void frame_panel_size(int w, int h, double *bw, double *bh);

/* Sets p to the frame's panel at (bx, by), scaled down to at most 640 px
 * wide, and draws its axes and the frame. 0 ok; -1 when the PNG cannot be
 * made (a message on stderr). */
int frame_panel(FILE *f, plot_panel *p, const uint8_t *px, int w, int h, double bx, double by);

#endif
