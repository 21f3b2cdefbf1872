/* SPDX-License-Identifier: MIT */
/* A grey frame as an SVG <image> (PNG through Debian's libpng, base64 in a
 * data: URI). Host tools only (heap). */
#ifndef CCAL_TOOLS_PNG_EMBED_H
#define CCAL_TOOLS_PNG_EMBED_H

#include <stdint.h>
#include <stdio.h>

/* Writes <image class='frame' x y width height href='data:image/png;...'/>
 * of the w x h grey pixels (row-major, w bytes a row) drawn at (x, y) with
 * size dw x dh. 0 ok; -1 when libpng fails or memory runs out (a message
 * on stderr, nothing written). */
int png_embed_grey(FILE *f, const uint8_t *px, int w, int h, double x, double y, double dw, double dh);

#endif
