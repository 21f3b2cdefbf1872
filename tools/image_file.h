/* SPDX-License-Identifier: MIT */
/* Grey frames from image files for the host tools: binary PGM, PNG (libpng)
 * and JPEG (libjpeg-turbo), the format told by the file's first bytes;
 * colour converted to 8-bit grey as cv::imread(..., IMREAD_GRAYSCALE)
 * does (JPEG: libjpeg's own grey output; PNG: libpng's weights 0.299,
 * 0.587, 0.114). Linux host: uses the heap. */
#ifndef CCAL_TOOLS_IMAGE_FILE_H
#define CCAL_TOOLS_IMAGE_FILE_H

#include "pgm.h"

/* Loads path into im (its pixels replaced; im zeroed before the first
 * call, free(im->px) after the last); path may be a pipe (/dev/stdin),
 * which is read whole into memory first. 1 ok; 0 with a message "prog:
 * path: ..." on stderr. */
int image_load(image *im, const char *prog, const char *path);

/* Writes the w x h grey pixels (rows packed) to path: PNG (libpng) when
 * the name ends in ".png", else binary PGM (P5). 1 ok; 0 with a message
 * "prog: path: ..." on stderr (also for PNG when built without libpng). */
int image_save(const char *prog, const char *path, const uint8_t *px, int w, int h);

#endif
