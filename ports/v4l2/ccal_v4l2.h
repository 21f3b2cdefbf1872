/* SPDX-License-Identifier: MIT */
/* cornercal v4l2 port: grey frames from a Video4Linux2 capture device by
 * mmap streaming (Linux only); GREY, YUYV, and Motion-JPEG decoded on the host
 * by libjpeg when built with it. Every system call goes through an ops table
 * so that tests can substitute a device that serves recorded frames and
 * injects failures. It depends on the core's status codes only. */
#ifndef CCAL_V4L2_H
#define CCAL_V4L2_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CCAL_V4L2_MAX_BUFS 8

typedef struct ccal_v4l2_ops {
    int (*open)(const char *path, int flags);
    int (*close)(int fd);
    int (*ioctl)(int fd, unsigned long request, void *arg);
    void *(*mmap)(void *addr, size_t len, int prot, int flags, int fd, off_t offset);
    int (*munmap)(void *addr, size_t len);
    int (*poll)(struct pollfd *fds, nfds_t n, int timeout_ms);
} ccal_v4l2_ops;

/* The real system calls (open, close, ioctl, mmap, munmap, poll). */
extern const ccal_v4l2_ops ccal_v4l2_sys_ops;

typedef struct ccal_v4l2 {
    const ccal_v4l2_ops *ops;
    int fd;                  /* -1 when closed */
    int err;                 /* errno of the failed call (0 if none) */
    const char *failed;      /* name of the failed call ("open", "VIDIOC_S_FMT", ...) or NULL */
    uint32_t width, height;  /* as the driver set them */
    uint32_t fourcc;         /* V4L2_PIX_FMT_GREY, _YUYV or _MJPEG */
    uint32_t bytesperline, sizeimage;
    int nbufs;
    int streaming;
    void *buf[CCAL_V4L2_MAX_BUFS];
    size_t len[CCAL_V4L2_MAX_BUFS];
} ccal_v4l2;

/* 1 when the port was built with libjpeg (Debian's libjpeg62-turbo-dev), so
 * that it takes Motion-JPEG cameras (V4L2_PIX_FMT_MJPEG), else 0. */
int ccal_v4l2_has_mjpeg(void);

/* Opens path, checks that it captures video with streaming I/O, sets
 * width x height in fourcc (V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_YUYV, or
 * V4L2_PIX_FMT_MJPEG when ccal_v4l2_has_mjpeg(); the
 * driver may change the size, not the format), requests nbufs (1 ...
 * CCAL_V4L2_MAX_BUFS) mmap buffers, maps and queues them and starts
 * streaming. ops NULL means ccal_v4l2_sys_ops.
 * Statuses (c->failed names the call, c->err keeps errno):
 *   CCAL_E_INVALID  NULL, nbufs or size out of range, another fourcc
 *   CCAL_E_IO       a system call failed; also QUERYCAP without video
 *                   capture or streaming (err ENOTSUP), S_FMT answering
 *                   with another pixel format (err EINVAL), REQBUFS
 *                   granting no buffer (err ENOMEM)
 * On failure everything acquired so far is released. */
ccal_status ccal_v4l2_open(ccal_v4l2 *c, const ccal_v4l2_ops *ops, const char *path, uint32_t width,
                           uint32_t height, uint32_t fourcc, int nbufs);

/* Waits at most timeout_ms (< 0: forever) for a frame, converts it to 8-bit
 * grey into grey (width * height bytes, rows packed; YUYV keeps Y; MJPEG is
 * decoded by libjpeg to its luminance) and hands the buffer back to the
 * driver. *seq (may be NULL) is the driver's frame
 * sequence number. EINTR is retried; DQBUF EAGAIN goes back to waiting.
 * CCAL_E_TIMEOUT when no frame came in time; CCAL_E_RANGE when cap is
 * smaller than width * height; CCAL_E_FRAME when the driver reports fewer
 * bytes than the format needs, or a Motion-JPEG frame is corrupt or of
 * another size (the buffer is requeued); CCAL_E_IO (failed,
 * err) for a failed poll, DQBUF or QBUF. */
ccal_status ccal_v4l2_grab(ccal_v4l2 *c, uint8_t *grey, size_t cap, uint32_t *seq, int timeout_ms);

/* Stops streaming, unmaps the buffers, frees them in the driver and closes
 * the device; safe to call twice or after a failed open. */
void ccal_v4l2_close(ccal_v4l2 *c);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_V4L2_H */
