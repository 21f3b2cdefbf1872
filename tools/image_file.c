/* SPDX-License-Identifier: MIT */
/* Grey frames from image files (see image_file.h): binary PGM, PNG (Debian's
 * libpng) and JPEG (Debian's libjpeg-turbo), told apart by their first
 * bytes. Linux host: uses the heap. */
#define _POSIX_C_SOURCE 200809L /* fmemopen */
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_file.h"

#if CCAL_HAVE_PNG
#include <png.h>
#endif
#if CCAL_HAVE_JPEG
#include <jpeglib.h>
#endif

/* the largest frame accepted (pixels): 64 Mpx, so a header cannot ask for
 * gigabytes */
#define MAX_PIXELS_ (64L * 1024 * 1024)

#if CCAL_HAVE_PNG
static int read_png_(image *im, FILE *f, const char *prog, const char *path)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png != NULL ? png_create_info_struct(png) : NULL;
    png_bytep *rows = NULL;
    uint8_t *px = NULL;
    int ok = 0;
    if (png == NULL || info == NULL) {
        png_destroy_read_struct(&png, &info, NULL);
        (void)fprintf(stderr, "%s: out of memory\n", prog);
        return 0;
    }
    if (setjmp(png_jmpbuf(png))) {
        (void)fprintf(stderr, "%s: %s: not a readable PNG\n", prog, path);
        free(rows);
        free(px);
        png_destroy_read_struct(&png, &info, NULL);
        return 0;
    }
    png_init_io(png, f);
    png_read_info(png, info);
    {
        const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
        const int ct = png_get_color_type(png, info);
        png_uint_32 y;
        if (w == 0 || h == 0 || (long)w * (long)h > MAX_PIXELS_) {
            (void)fprintf(stderr, "%s: %s: %lux%lu pixels is out of range\n", prog, path, (unsigned long)w,
                          (unsigned long)h);
            png_destroy_read_struct(&png, &info, NULL);
            return 0;
        }
        /* to 8-bit grey: palette expanded, alpha dropped, colour weighted
         * as ITU-R BT.601 (what cv::imread's grey conversion uses) */
        png_set_strip_16(png);
        png_set_strip_alpha(png);
        if (ct == PNG_COLOR_TYPE_PALETTE) {
            png_set_palette_to_rgb(png);
        }
        if (ct == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) {
            png_set_expand_gray_1_2_4_to_8(png);
        }
        if (ct & PNG_COLOR_MASK_COLOR || ct == PNG_COLOR_TYPE_PALETTE) {
            png_set_rgb_to_gray_fixed(png, 1, 29900, 58700);
        }
        png_read_update_info(png, info);
        px = malloc((size_t)w * h);
        rows = malloc(h * sizeof *rows);
        if (px == NULL || rows == NULL) {
            (void)fprintf(stderr, "%s: out of memory\n", prog);
        } else {
            for (y = 0; y < h; y++) {
                rows[y] = px + (size_t)y * w;
            }
            png_read_image(png, rows);
            free(im->px);
            im->px = px;
            im->w = (int)w;
            im->h = (int)h;
            px = NULL;
            ok = 1;
        }
    }
    free(rows);
    free(px);
    png_destroy_read_struct(&png, &info, NULL);
    return ok;
}
#endif

#if CCAL_HAVE_JPEG
typedef struct jerr_ {
    struct jpeg_error_mgr mgr;
    jmp_buf jump;
} jerr_;

static void jpeg_fail_(j_common_ptr c)
{
    longjmp(((jerr_ *)c->err)->jump, 1);
}

static int read_jpeg_(image *im, FILE *f, const char *prog, const char *path)
{
    struct jpeg_decompress_struct d;
    jerr_ err;
    uint8_t *volatile px = NULL;
    memset(&d, 0, sizeof d);
    d.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = jpeg_fail_;
    if (setjmp(err.jump)) {
        (void)fprintf(stderr, "%s: %s: not a readable JPEG\n", prog, path);
        free(px);
        jpeg_destroy_decompress(&d);
        return 0;
    }
    jpeg_create_decompress(&d);
    jpeg_stdio_src(&d, f);
    (void)jpeg_read_header(&d, TRUE);
    d.out_color_space = JCS_GRAYSCALE; /* libjpeg's own conversion, as cv::imread's */
    if (d.image_width == 0 || d.image_height == 0 || (long)d.image_width * (long)d.image_height > MAX_PIXELS_) {
        (void)fprintf(stderr, "%s: %s: %ux%u pixels is out of range\n", prog, path, d.image_width, d.image_height);
        jpeg_destroy_decompress(&d);
        return 0;
    }
    (void)jpeg_start_decompress(&d);
    px = malloc((size_t)d.output_width * d.output_height);
    if (px == NULL) {
        (void)fprintf(stderr, "%s: out of memory\n", prog);
        jpeg_destroy_decompress(&d);
        return 0;
    }
    while (d.output_scanline < d.output_height) {
        JSAMPROW row = px + (size_t)d.output_scanline * d.output_width;
        (void)jpeg_read_scanlines(&d, &row, 1);
    }
    (void)jpeg_finish_decompress(&d);
    free(im->px);
    im->px = px;
    im->w = (int)d.output_width;
    im->h = (int)d.output_height;
    jpeg_destroy_decompress(&d);
    return 1;
}
#endif

/* a stream that cannot seek (a pipe: standard input) read whole into memory
 * and reopened there, so that its first bytes can be read twice; NULL
 * with a message when memory runs out or the read fails */
static FILE *in_memory_(FILE *f, char **buf, const char *prog, const char *path)
{
    size_t n = 0, cap = 1 << 16;
    FILE *m = NULL;
    *buf = malloc(cap);
    while (*buf != NULL) {
        n += fread(*buf + n, 1, cap - n, f);
        if (n < cap) {
            break;
        }
        if (cap > (size_t)MAX_PIXELS_ * 2) {
            (void)fprintf(stderr, "%s: %s: larger than %ld bytes\n", prog, path, MAX_PIXELS_ * 2);
            free(*buf);
            *buf = NULL;
            return NULL;
        }
        {
            char *q = realloc(*buf, cap * 2);
            if (q == NULL) {
                free(*buf);
                *buf = NULL;
            } else {
                *buf = q;
                cap *= 2;
            }
        }
    }
    if (*buf != NULL && !ferror(f) && n > 0) {
        m = fmemopen(*buf, n, "rb");
    }
    if (m == NULL) {
        (void)fprintf(stderr, "%s: %s: %s\n", prog, path,
                      *buf == NULL ? "out of memory" : n == 0 ? "too short for an image" : "read error");
        free(*buf);
        *buf = NULL;
    }
    return m;
}

int image_load(image *im, const char *prog, const char *path)
{
    unsigned char magic[4] = {0, 0, 0, 0};
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    int ok = 0;
    if (f == NULL) {
        (void)fprintf(stderr, "%s: %s: cannot open\n", prog, path);
        return 0;
    }
    if (fseek(f, 0, SEEK_SET) != 0) {
        FILE *m = in_memory_(f, &buf, prog, path);
        (void)fclose(f); /* read only */
        if (m == NULL) {
            return 0;
        }
        f = m;
    }
    if (fread(magic, 1, 4, f) != 4 || fseek(f, 0, SEEK_SET) != 0) {
        (void)fprintf(stderr, "%s: %s: too short for an image\n", prog, path);
    } else if (magic[0] == 'P' && magic[1] == '5') {
        ok = pgm_read(im, f, path, 0, 0);
    } else if (magic[0] == 0x89 && magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G') {
#if CCAL_HAVE_PNG
        ok = read_png_(im, f, prog, path);
#else
        (void)fprintf(stderr, "%s: %s: PNG support was not built (libpng)\n", prog, path);
#endif
    } else if (magic[0] == 0xff && magic[1] == 0xd8) {
#if CCAL_HAVE_JPEG
        ok = read_jpeg_(im, f, prog, path);
#else
        (void)fprintf(stderr, "%s: %s: JPEG support was not built (libjpeg)\n", prog, path);
#endif
    } else {
        (void)fprintf(stderr, "%s: %s: not a PGM (P5), PNG or JPEG file\n", prog, path);
    }
    (void)fclose(f);
    free(buf);
    return ok;
}

int image_save(const char *prog, const char *path, const uint8_t *px, int w, int h)
{
    const size_t n = strlen(path);
    FILE *f;
    if (n > 4 && strcmp(path + n - 4, ".png") == 0) {
#if CCAL_HAVE_PNG
        png_image pi;
        memset(&pi, 0, sizeof pi);
        pi.version = PNG_IMAGE_VERSION;
        pi.width = (png_uint_32)w;
        pi.height = (png_uint_32)h;
        pi.format = PNG_FORMAT_GRAY;
        if (!png_image_write_to_file(&pi, path, 0, px, (png_int_32)w, NULL)) {
            (void)fprintf(stderr, "%s: %s: %s\n", prog, path, pi.message);
            return 0;
        }
        return 1;
#else
        (void)fprintf(stderr, "%s: %s: PNG support was not built (libpng)\n", prog, path);
        return 0;
#endif
    }
    f = fopen(path, "wb");
    if (f == NULL) {
        (void)fprintf(stderr, "%s: %s: cannot write\n", prog, path);
        return 0;
    }
    if (fprintf(f, "P5\n%d %d\n255\n", w, h) < 0 || fwrite(px, 1, (size_t)w * (size_t)h, f) != (size_t)w * (size_t)h) {
        (void)fprintf(stderr, "%s: %s: write error\n", prog, path);
        (void)fclose(f);
        return 0;
    }
    if (fclose(f) != 0) {
        (void)fprintf(stderr, "%s: %s: write error\n", prog, path);
        return 0;
    }
    return 1;
}
