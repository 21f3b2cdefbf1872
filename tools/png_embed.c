/* SPDX-License-Identifier: MIT */
/* A grey frame as an embedded PNG (see png_embed.h). */
#include <png.h>
#include <stdlib.h>
#include <string.h>

#include "png_embed.h"

typedef struct membuf {
    unsigned char *p;
    size_t n, cap;
    int failed;
} membuf;

static void put_(png_structp png, png_bytep data, size_t len)
{
    membuf *m = (membuf *)png_get_io_ptr(png);
    if (m->failed) {
        return;
    }
    if (m->n + len > m->cap) {
        size_t cap = m->cap ? m->cap : 4096;
        unsigned char *q;
        while (cap < m->n + len) {
            cap *= 2;
        }
        q = (unsigned char *)realloc(m->p, cap);
        if (q == NULL) {
            m->failed = 1;
            return;
        }
        m->p = q;
        m->cap = cap;
    }
    memcpy(m->p + m->n, data, len);
    m->n += len;
}

static void flush_(png_structp png)
{
    (void)png;
}

/* the PNG of the frame into m; 0 ok */
static int encode_(membuf *m, const uint8_t *px, int w, int h)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png != NULL ? png_create_info_struct(png) : NULL;
    int y;
    if (info == NULL) {
        png_destroy_write_struct(&png, NULL);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_set_write_fn(png, m, put_, flush_);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < h; y++) {
        png_write_row(png, (png_const_bytep)(px + (size_t)y * (size_t)w));
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return m->failed ? -1 : 0;
}

int png_embed_grey(FILE *f, const uint8_t *px, int w, int h, double x, double y, double dw, double dh)
{
    static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    membuf m = {NULL, 0, 0, 0};
    size_t i;
    if (encode_(&m, px, w, h) != 0) {
        free(m.p);
        (void)fprintf(stderr, "png: encoding the frame failed\n");
        return -1;
    }
    (void)fprintf(f, "<image class='frame' x='%.1f' y='%.1f' width='%.1f' height='%.1f' "
                     "preserveAspectRatio='none' style='image-rendering:pixelated' href='data:image/png;base64,",
                  x, y, dw, dh);
    for (i = 0; i < m.n; i += 3) {
        const unsigned a = m.p[i], b = i + 1 < m.n ? m.p[i + 1] : 0u, c = i + 2 < m.n ? m.p[i + 2] : 0u;
        const unsigned v = (a << 16) | (b << 8) | c;
        (void)fputc(b64[(v >> 18) & 63u], f);
        (void)fputc(b64[(v >> 12) & 63u], f);
        (void)fputc(i + 1 < m.n ? b64[(v >> 6) & 63u] : '=', f);
        (void)fputc(i + 2 < m.n ? b64[v & 63u] : '=', f);
    }
    (void)fprintf(f, "'/>\n");
    free(m.p);
    return 0;
}
