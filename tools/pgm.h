/* SPDX-License-Identifier: MIT */
/* Grey frames from files for the host tools: binary PGM (P5, maxval <= 255,
 * comments anywhere in the header) or headerless 8-bit raw. Linux host:
 * uses the heap. */
#ifndef CCAL_TOOLS_PGM_H
#define CCAL_TOOLS_PGM_H

#include <stdint.h>
#include <stdio.h>

typedef struct image {
    int w, h;
    uint8_t *px; /* w * h bytes, row-major; reused and grown by pgm_read */
} image;

/* Reads one frame from f (raw_w > 0: raw_w x raw_h bytes, no header). The
 * pixels must be there before anything is allocated for them (a regular
 * file's size is checked; a pipe is limited to 64 MiB). path names the
 * source in messages. 1 ok; 0 with a message on stderr. */
int pgm_read(image *im, FILE *f, const char *path, int raw_w, int raw_h);

#endif
