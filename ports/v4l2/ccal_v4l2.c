/* SPDX-License-Identifier: MIT */
/* V4L2 mmap streaming capture to grey frames (see ccal_v4l2.h). */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE

#include "ccal_v4l2.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <stdio.h> /* jpeglib.h needs FILE */
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#ifndef CCAL_V4L2_HAVE_JPEG
#define CCAL_V4L2_HAVE_JPEG 0 /* the build says (ports/v4l2/meson.build) */
#endif
#if CCAL_V4L2_HAVE_JPEG
#include <jpeglib.h>
#include <setjmp.h>
#endif

static int sys_open(const char *path, int flags)
{
    return open(path, flags);
}

static int sys_ioctl(int fd, unsigned long request, void *arg)
{
    return ioctl(fd, request, arg);
}

const ccal_v4l2_ops ccal_v4l2_sys_ops = {sys_open, close, sys_ioctl, mmap, munmap, poll};

int ccal_v4l2_has_mjpeg(void)
{
    return CCAL_V4L2_HAVE_JPEG;
}

/* bytes of one pixel in a row of the format (MJPEG: none, it is compressed) */
static uint32_t pixel_bytes(uint32_t fourcc)
{
    return fourcc == V4L2_PIX_FMT_YUYV ? 2u : fourcc == V4L2_PIX_FMT_GREY ? 1u : 0u;
}

static long now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long)t.tv_sec * 1000L + t.tv_nsec / 1000000L;
}

static ccal_status fail(ccal_v4l2 *c, const char *call, int e)
{
    c->failed = call;
    c->err = e;
    return CCAL_E_IO;
}

/* ioctl with EINTR retried; 0 or the errno. */
static int xioctl(ccal_v4l2 *c, unsigned long req, void *arg)
{
    int r;
    do {
        errno = 0;
        r = c->ops->ioctl(c->fd, req, arg);
    } while (r < 0 && errno == EINTR);
    return r < 0 ? (errno != 0 ? errno : EIO) : 0;
}

static void release(ccal_v4l2 *c)
{
    int i;
    if (c->fd < 0) {
        return;
    }
    if (c->streaming) {
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        (void)xioctl(c, VIDIOC_STREAMOFF, &type);
        c->streaming = 0;
    }
    for (i = 0; i < CCAL_V4L2_MAX_BUFS; i++) {
        if (c->buf[i] != NULL) {
            (void)c->ops->munmap(c->buf[i], c->len[i]);
            c->buf[i] = NULL;
            c->len[i] = 0;
        }
    }
    if (c->nbufs > 0) {
        struct v4l2_requestbuffers rb;
        memset(&rb, 0, sizeof rb);
        rb.count = 0; /* frees the driver's buffers */
        rb.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        rb.memory = V4L2_MEMORY_MMAP;
        (void)xioctl(c, VIDIOC_REQBUFS, &rb);
        c->nbufs = 0;
    }
    (void)c->ops->close(c->fd);
    c->fd = -1;
}

static ccal_status open_fail(ccal_v4l2 *c, const char *call, int e)
{
    ccal_status s = fail(c, call, e);
    release(c);
    return s;
}

ccal_status ccal_v4l2_open(ccal_v4l2 *c, const ccal_v4l2_ops *ops, const char *path, uint32_t width,
                           uint32_t height, uint32_t fourcc, int nbufs)
{
    struct v4l2_capability cap;
    struct v4l2_format fmt;
    struct v4l2_requestbuffers rb;
    uint32_t caps;
    int i, e;
    if (c == NULL) {
        return CCAL_E_INVALID;
    }
    memset(c, 0, sizeof *c);
    c->fd = -1;
    c->ops = ops != NULL ? ops : &ccal_v4l2_sys_ops;
    if (path == NULL || nbufs < 1 || nbufs > CCAL_V4L2_MAX_BUFS || width < 1 || height < 1 || width > 16384 ||
        height > 16384 ||
        (fourcc != V4L2_PIX_FMT_GREY && fourcc != V4L2_PIX_FMT_YUYV &&
         !(fourcc == V4L2_PIX_FMT_MJPEG && ccal_v4l2_has_mjpeg()))) {
        return CCAL_E_INVALID;
    }
    do {
        errno = 0;
        c->fd = c->ops->open(path, O_RDWR | O_NONBLOCK);
    } while (c->fd < 0 && errno == EINTR);
    if (c->fd < 0) {
        c->fd = -1;
        return fail(c, "open", errno != 0 ? errno : EIO);
    }
    memset(&cap, 0, sizeof cap);
    if ((e = xioctl(c, VIDIOC_QUERYCAP, &cap)) != 0) {
        return open_fail(c, "VIDIOC_QUERYCAP", e);
    }
    caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
    if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0 || (caps & V4L2_CAP_STREAMING) == 0) {
        return open_fail(c, "VIDIOC_QUERYCAP", ENOTSUP);
    }
    memset(&fmt, 0, sizeof fmt);
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = width;
    fmt.fmt.pix.height = height;
    fmt.fmt.pix.pixelformat = fourcc;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if ((e = xioctl(c, VIDIOC_S_FMT, &fmt)) != 0) {
        return open_fail(c, "VIDIOC_S_FMT", e);
    }
    if (fmt.fmt.pix.pixelformat != fourcc || fmt.fmt.pix.width < 1 || fmt.fmt.pix.height < 1 ||
        fmt.fmt.pix.width > 16384 || fmt.fmt.pix.height > 16384) {
        return open_fail(c, "VIDIOC_S_FMT", EINVAL);
    }
    c->width = fmt.fmt.pix.width;
    c->height = fmt.fmt.pix.height;
    c->fourcc = fourcc;
    c->bytesperline = fmt.fmt.pix.bytesperline;
    if (c->bytesperline < c->width * pixel_bytes(fourcc)) {
        c->bytesperline = c->width * pixel_bytes(fourcc);
    }
    c->sizeimage = fmt.fmt.pix.sizeimage;
    memset(&rb, 0, sizeof rb);
    rb.count = (uint32_t)nbufs;
    rb.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    rb.memory = V4L2_MEMORY_MMAP;
    if ((e = xioctl(c, VIDIOC_REQBUFS, &rb)) != 0) {
        return open_fail(c, "VIDIOC_REQBUFS", e);
    }
    if (rb.count == 0) {
        return open_fail(c, "VIDIOC_REQBUFS", ENOMEM);
    }
    c->nbufs = rb.count < CCAL_V4L2_MAX_BUFS ? (int)rb.count : CCAL_V4L2_MAX_BUFS;
    for (i = 0; i < c->nbufs; i++) {
        struct v4l2_buffer b;
        void *p;
        memset(&b, 0, sizeof b);
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        b.index = (uint32_t)i;
        if ((e = xioctl(c, VIDIOC_QUERYBUF, &b)) != 0) {
            return open_fail(c, "VIDIOC_QUERYBUF", e);
        }
        errno = 0;
        p = c->ops->mmap(NULL, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, c->fd, (off_t)b.m.offset);
        if (p == MAP_FAILED || p == NULL) {
            return open_fail(c, "mmap", errno != 0 ? errno : ENOMEM);
        }
        c->buf[i] = p;
        c->len[i] = b.length;
        if ((e = xioctl(c, VIDIOC_QBUF, &b)) != 0) {
            return open_fail(c, "VIDIOC_QBUF", e);
        }
    }
    {
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if ((e = xioctl(c, VIDIOC_STREAMON, &type)) != 0) {
            return open_fail(c, "VIDIOC_STREAMON", e);
        }
    }
    c->streaming = 1;
    c->failed = NULL;
    c->err = 0;
    return CCAL_OK;
}

#if CCAL_V4L2_HAVE_JPEG
typedef struct jpeg_fail_ {
    struct jpeg_error_mgr pub;
    jmp_buf jb;
} jpeg_fail_;

static void jpeg_exit_(j_common_ptr j)
{
    longjmp(((jpeg_fail_ *)(void *)j->err)->jb, 1);
}

static void jpeg_quiet_(j_common_ptr j)
{
    (void)j; /* a corrupt frame is a status, not a message */
}

/* A Motion-JPEG frame (n bytes; libjpeg-turbo supplies the standard Huffman
 * tables that many webcams leave out) decoded to grey, libjpeg's own
 * luminance: 0 when it is corrupt (an error, or a warning such as data
 * ending early) or not the negotiated size. The heap:
 * libjpeg's own working memory (a Linux host port). */
static int mjpeg_to_grey(const ccal_v4l2 *c, const uint8_t *p, size_t n, uint8_t *grey)
{
    struct jpeg_decompress_struct d;
    jpeg_fail_ err;
    volatile int ok = 0; /* set after the setjmp */
    d.err = jpeg_std_error(&err.pub);
    err.pub.error_exit = jpeg_exit_;
    err.pub.output_message = jpeg_quiet_;
    if (setjmp(err.jb) != 0) {
        jpeg_destroy_decompress(&d);
        return 0;
    }
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, p, (unsigned long)n);
    if (jpeg_read_header(&d, TRUE) == JPEG_HEADER_OK) {
        d.out_color_space = JCS_GRAYSCALE;
        (void)jpeg_start_decompress(&d);
        if (d.output_width == c->width && d.output_height == c->height && d.output_components == 1) {
            while (d.output_scanline < d.output_height) {
                JSAMPROW row = grey + (size_t)c->width * d.output_scanline;
                (void)jpeg_read_scanlines(&d, &row, 1);
            }
            (void)jpeg_finish_decompress(&d);
            ok = err.pub.num_warnings == 0; /* e.g. data ending early, which libjpeg pads */
        }
    }
    jpeg_destroy_decompress(&d);
    return ok;
}
#endif

/* Frame in buffer p (used bytes n) to packed grey. 0 if too short. */
static int to_grey(const ccal_v4l2 *c, const uint8_t *p, size_t n, uint8_t *grey)
{
    uint32_t x, y;
    size_t need;
#if CCAL_V4L2_HAVE_JPEG
    if (c->fourcc == V4L2_PIX_FMT_MJPEG) {
        return mjpeg_to_grey(c, p, n, grey);
    }
#endif
    need = (size_t)c->bytesperline * (c->height - 1u) + (size_t)c->width * pixel_bytes(c->fourcc);
    if (n < need) {
        return 0;
    }
    for (y = 0; y < c->height; y++) {
        const uint8_t *row = p + (size_t)c->bytesperline * y;
        uint8_t *out = grey + (size_t)c->width * y;
        if (c->fourcc == V4L2_PIX_FMT_GREY) {
            memcpy(out, row, c->width);
        } else {
            for (x = 0; x < c->width; x++) {
                out[x] = row[2u * x]; /* Y0 U Y1 V: luma at the even bytes */
            }
        }
    }
    return 1;
}

ccal_status ccal_v4l2_grab(ccal_v4l2 *c, uint8_t *grey, size_t cap, uint32_t *seq, int timeout_ms)
{
    long t0;
    if (c == NULL || grey == NULL || c->fd < 0 || !c->streaming) {
        return CCAL_E_INVALID;
    }
    if (cap < (size_t)c->width * c->height) {
        return CCAL_E_RANGE;
    }
    t0 = now_ms();
    for (;;) {
        struct pollfd pfd;
        struct v4l2_buffer b;
        int pr, e, left = -1, ok;
        if (timeout_ms >= 0) {
            long l = (long)timeout_ms - (now_ms() - t0);
            left = l > 0 ? (int)l : 0;
        }
        pfd.fd = c->fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        errno = 0;
        pr = c->ops->poll(&pfd, 1, left);
        if (pr < 0) {
            if (errno == EINTR) {
                continue;
            }
            return fail(c, "poll", errno != 0 ? errno : EIO);
        }
        if (pr == 0) {
            return CCAL_E_TIMEOUT;
        }
        if ((pfd.revents & (POLLERR | POLLNVAL)) != 0 && (pfd.revents & POLLIN) == 0) {
            return fail(c, "poll", EIO);
        }
        memset(&b, 0, sizeof b);
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        e = xioctl(c, VIDIOC_DQBUF, &b);
        if (e == EAGAIN) {
            if (timeout_ms >= 0 && now_ms() - t0 >= timeout_ms) {
                return CCAL_E_TIMEOUT;
            }
            continue;
        }
        if (e != 0) {
            return fail(c, "VIDIOC_DQBUF", e);
        }
        if (b.index >= (uint32_t)c->nbufs) {
            return fail(c, "VIDIOC_DQBUF", EINVAL);
        }
        ok = to_grey(c, (const uint8_t *)c->buf[b.index],
                     b.bytesused != 0 && b.bytesused <= c->len[b.index] ? b.bytesused : c->len[b.index], grey);
        if (seq != NULL) {
            *seq = b.sequence;
        }
        if ((e = xioctl(c, VIDIOC_QBUF, &b)) != 0) {
            return fail(c, "VIDIOC_QBUF", e);
        }
        return ok ? CCAL_OK : CCAL_E_FRAME;
    }
}

void ccal_v4l2_close(ccal_v4l2 *c)
{
    if (c != NULL && c->ops != NULL) {
        release(c);
    }
}
