/* SPDX-License-Identifier: MIT */
/* Grey frames from files (see pgm.h). */
#define _POSIX_C_SOURCE 200809L
#include "pgm.h"

#include <stdlib.h>
#include <sys/stat.h>

/* One whitespace-separated PGM header number; a comment ('#' to the end of
 * the line) may stand before it or right after it. */
static int pgm_int(FILE *f, long *v)
{
    int c;
    long x = 0;
    int any = 0;
    do {
        c = fgetc(f);
        if (c == '#') {
            while (c != '\n' && c != EOF) {
                c = fgetc(f);
            }
        }
    } while (c == ' ' || c == '\t' || c == '\r' || c == '\n');
    while (c >= '0' && c <= '9') {
        x = x * 10 + (c - '0');
        any = 1;
        if (x > 1000000) {
            return 0;
        }
        c = fgetc(f);
    }
    if (c == '#') { /* a comment right after the number ends at its newline */
        while (c != '\n' && c != EOF) {
            c = fgetc(f);
        }
    }
    *v = x;
    return any; /* the single whitespace after maxval is consumed here */
}

int pgm_read(image *im, FILE *f, const char *path, int raw_w, int raw_h)
{
    long w, h, maxv;
    size_t need;
    if (raw_w > 0) {
        w = raw_w;
        h = raw_h;
        if (raw_h < 1 || raw_w > 65535 || raw_h > 65535) {
            (void)fprintf(stderr, "%s: raw frames are 1..65535 pixels on a side\n", path);
            return 0;
        }
    } else {
        char m[2];
        if (fread(m, 1, 2, f) != 2 || m[0] != 'P' || m[1] != '5' || !pgm_int(f, &w) ||
            !pgm_int(f, &h) || !pgm_int(f, &maxv) || w < 1 || h < 1 || w > 65535 || h > 65535 ||
            maxv < 1 || maxv > 255) {
            (void)fprintf(stderr, "%s: not a binary 8-bit PGM (P5, maxval <= 255)\n", path);
            return 0;
        }
    }
    need = (size_t)w * (size_t)h;
    {
        /* the header alone must not make us allocate: the pixels must be there */
        struct stat st;
        long pos = ftell(f);
        int reg = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode);
        if (reg && pos >= 0 && (st.st_size < pos || (size_t)(st.st_size - pos) < need)) {
            (void)fprintf(stderr, "%s: short file (%ld x %ld bytes expected, %ld there)\n", path, w, h,
                    (long)(st.st_size - pos));
            return 0;
        }
        if (!reg && need > ((size_t)1 << 26)) {
            (void)fprintf(stderr, "%s: frames from a pipe are limited to 64 MiB\n", path);
            return 0;
        }
    }
    if (im->px == NULL || (size_t)im->w * (size_t)im->h < need) {
        uint8_t *p = realloc(im->px, need);
        if (p == NULL) {
            (void)fprintf(stderr, "%s: out of memory\n", path);
            return 0;
        }
        im->px = p;
    }
    im->w = (int)w;
    im->h = (int)h;
    if (fread(im->px, 1, need, f) != need) {
        (void)fprintf(stderr, "%s: short file (%ld x %ld bytes expected)\n", path, w, h);
        return 0;
    }
    return 1;
}
